//! Free motion: with no input and no friction the total energy is conserved; with viscous
//! friction it never increases.
#![allow(clippy::unwrap_used)]

mod common;

use idlab_core::{
    forward_dynamics, forward_kinematics, kinetic_energy, potential_energy, presets, Motor,
    Orientation, Robot, Workspace,
};

/// Integration step and duration of the free-motion runs.
const DT_S: f64 = 1e-3;
const DURATION_S: f64 = 10.0;
/// Largest relative energy drift of RK4 at 1 ms over 10 s.
const CONSERVATION_RTOL: f64 = 1e-6;
/// Round-off allowed on "never increases", J.
const DISSIPATION_SLACK_J: f64 = 1e-10;

fn undamped(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for i in 0..robot.dof() {
        let mut link = r.links()[i].clone();
        link.motor = Motor {
            km: 0.0,
            kb: 0.0,
            bm: 0.0,
            ..link.motor
        };
        r = r.with_link(i, link).unwrap();
    }
    r
}

fn energy(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> f64 {
    forward_kinematics(robot, ws, q);
    kinetic_energy(robot, ws, qd) + potential_energy(robot, ws)
}

/// One classical RK4 step of qdd = forward_dynamics(q, qd, 0).
fn rk4(robot: &Robot, ws: &mut Workspace, q: &mut [f64], qd: &mut [f64], dt: f64) {
    let n = q.len();
    let zero = vec![0.0; n];
    let mut eval = |q: &[f64], qd: &[f64]| -> Vec<f64> {
        forward_dynamics(robot, ws, q, qd, &zero).unwrap();
        ws.qdd.as_slice().to_vec()
    };
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * y).collect()
    };
    let k1v = qd.to_vec();
    let k1a = eval(q, qd);
    let k2v = add(qd, &k1a, dt / 2.0);
    let k2a = eval(&add(q, &k1v, dt / 2.0), &k2v);
    let k3v = add(qd, &k2a, dt / 2.0);
    let k3a = eval(&add(q, &k2v, dt / 2.0), &k3v);
    let k4v = add(qd, &k3a, dt);
    let k4a = eval(&add(q, &k3v, dt), &k4v);
    for i in 0..n {
        q[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        qd[i] += dt / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
    }
}

fn run(robot: &Robot, q0: &[f64], qd0: &[f64], mut check: impl FnMut(f64, f64)) {
    let mut ws = Workspace::new(robot);
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let steps = (DURATION_S / DT_S).round() as usize;
    let mut previous = energy(robot, &mut ws, &q, &qd);
    for _ in 0..steps {
        rk4(robot, &mut ws, &mut q, &mut qd, DT_S);
        let e = energy(robot, &mut ws, &q, &qd);
        assert!(e.is_finite());
        check(previous, e);
        previous = e;
    }
}

fn free_motion_cases() -> Vec<(Robot, Vec<f64>, Vec<f64>)> {
    vec![
        (
            presets::scara(Orientation::Vertical),
            vec![0.3, -0.7, 0.05],
            vec![1.0, -2.0, 0.3],
        ),
        (
            presets::scara(Orientation::Horizontal),
            vec![0.0, 1.0, 0.0],
            vec![2.0, -1.0, 0.0],
        ),
        (presets::planar_2r(), vec![0.5, 0.5], vec![0.0, 0.0]),
        (
            presets::puma560(),
            vec![0.1, -0.5, 0.3, 0.2, 0.4, 0.0],
            vec![0.5, 0.2, -0.3, 1.0, 0.5, 2.0],
        ),
    ]
}

#[test]
fn free_motion_without_friction_conserves_energy() {
    for (robot, q0, qd0) in free_motion_cases() {
        let robot = undamped(&robot);
        let mut ws = Workspace::new(&robot);
        let e0 = energy(&robot, &mut ws, &q0, &qd0);
        // Scale: the energy that moves between kinetic and potential (at least 1 J).
        forward_kinematics(&robot, &mut ws, &q0);
        let scale =
            1.0 + kinetic_energy(&robot, &ws, &qd0).abs() + potential_energy(&robot, &ws).abs();
        let mut worst: f64 = 0.0;
        run(&robot, &q0, &qd0, |_, e| worst = worst.max((e - e0).abs()));
        assert!(
            worst <= CONSERVATION_RTOL * scale,
            "{}: energy drifted by {worst:e} J over {DURATION_S} s (scale {scale} J)",
            robot.name()
        );
    }
}

#[test]
fn free_motion_with_viscous_friction_never_gains_energy() {
    for (robot, q0, qd0) in free_motion_cases() {
        let mut ws = Workspace::new(&robot);
        let e0 = energy(&robot, &mut ws, &q0, &qd0);
        let mut last = e0;
        run(&robot, &q0, &qd0, |before, after| {
            assert!(
                after <= before + DISSIPATION_SLACK_J,
                "{}: energy rose from {before} to {after}",
                robot.name()
            );
            last = after;
        });
        assert!(
            last < e0,
            "{}: friction must dissipate something",
            robot.name()
        );
    }
}
