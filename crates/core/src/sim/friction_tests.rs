//! The friction solve's short cuts against the leading block's own factor and the sweeps.

use super::*;
use crate::algorithm::{forward_dynamics_undamped, with_len};
use crate::model::presets::{puma560, scara_plant, PlantOptions};
use crate::model::Orientation;

/// The lab's plant and the PUMA 560, each with a deterministic spread of states: (robot,
/// workspace after the undamped forward dynamics at (q, qd, tau), qd, qdd).
fn cases() -> alloc::vec::Vec<(Robot, Workspace, Vec<f64>, Vec<f64>)> {
    let robots = [
        scara_plant(Orientation::Horizontal, PlantOptions::default()).expect("plant"),
        scara_plant(Orientation::Vertical, PlantOptions::default()).expect("plant"),
        puma560(),
    ];
    let mut out = Vec::new();
    for robot in robots {
        let n = robot.dof();
        for s in 0..12 {
            let wave = |k: usize, f: f64| ((s * 7 + k * 3) as f64 * f).sin();
            let q: Vec<f64> = (0..n).map(|k| 0.9 * wave(k, 0.61)).collect();
            // Some joints near rest (they can stick), the others moving (they slip).
            let speed = |k: usize| if (s + k) % 3 == 0 { 1e-5 } else { 0.02 };
            let qd: Vec<f64> = (0..n).map(|k| speed(k) * wave(k, 1.37)).collect();
            let tau: Vec<f64> = (0..n).map(|k| 0.5 * wave(k, 0.23)).collect();
            let mut ws = Workspace::new(&robot);
            forward_dynamics_undamped(&robot, &mut ws, &q, &qd, &tau).expect("solve");
            let qdd = ws.qdd.as_slice()[..n].to_vec();
            out.push((robot.clone(), ws, qd, qdd));
        }
    }
    out
}

#[test]
fn the_step_factors_leading_block_solves_the_slipping_joints_as_their_own_factor_does() {
    for (robot, ws, _, _) in cases() {
        let n = robot.dof();
        let mm = ws.m.as_slice()[..n * n].to_vec();
        let mut scratch = DMatrix::zeros(n, n);
        for m in 1..=n {
            let free: Vec<usize> = (0..m).collect();
            let rhs: Vec<f64> = (0..m).map(|r| (r as f64 * 0.7 + 0.3).cos()).collect();
            let (mut lead, mut packed) = (rhs.clone(), rhs.clone());
            assert!(
                with_len!(n, len => solve_free_block(len, &ws, &mm, &free, &mut scratch, &mut lead))
            );
            // M's leading block packed and factored on its own.
            let mut block: Vec<f64> = (0..m * m).map(|e| mm[e % m + (e / m) * n]).collect();
            assert!(solve_spd(&mut block, &mut packed));
            assert_eq!(lead, packed, "{}: the first {m} joints", robot.name());
        }
    }
}

#[test]
fn the_short_cuts_find_the_impulse_the_sweeps_find() {
    let dt = 1e-3;
    let (mut short_cut, mut swept) = (0, 0);
    for (robot, ws, qd, qdd) in cases() {
        let n = robot.dof();
        // Every guess of the last step's stuck joints, as bits of g.
        for g in 0..(1usize << n) {
            let mut fr = CoulombFriction::new(n);
            for k in 0..n {
                fr.stuck[k] = g & (1 << k) != 0;
            }
            // Which way it goes: the guess holds (one solve, no sweeps) or not.
            let mut probe = fr.clone();
            let mut scratch_qdd = qdd.clone();
            let held = with_len!(n, len => probe.stick_as_before(len, &robot, &qd, &mut scratch_qdd, &ws, dt));
            if held {
                short_cut += 1
            } else {
                swept += 1
            }
            let mut found = qdd.clone();
            with_len!(n, len => fr.solve(len, &robot, &ws, &qd, &mut found, dt));
            // The sweeps alone, from M^-1.
            let mut by_sweeps = CoulombFriction::new(n);
            for j in 0..n {
                let mut column = alloc::vec![0.0; n];
                column[j] = 1.0;
                solve_last_mass_matrix(&ws, &mut column);
                for i in 0..n {
                    by_sweeps.minv[(i, j)] = column[i];
                }
            }
            by_sweeps.sweep(&robot, &qd, &qdd, dt);
            for k in 0..n {
                let bound = robot.links()[k].motor.coulomb * dt;
                let (a, b) = (fr.impulse[k], by_sweeps.impulse[k]);
                assert!(
                    (a - b).abs() <= 1e-8 * bound.max(1e-300),
                    "{} guess {g:b} joint {k}: {a} against the sweeps' {b}",
                    robot.name()
                );
                // And the accelerations: qdd_0 + M^-1 lambda / dt.
                let mut want = qdd[k];
                for j in 0..n {
                    want += by_sweeps.minv[(k, j)] * by_sweeps.impulse[j] / dt;
                }
                assert!(
                    (found[k] - want).abs() <= 1e-7 * (want.abs() + 1.0),
                    "{} guess {g:b} joint {k}: qdd {} against the sweeps' {want}",
                    robot.name(),
                    found[k]
                );
            }
        }
    }
    assert!(
        short_cut > 20 && swept > 20,
        "{short_cut} short cuts, {swept} sweeps"
    );
}
