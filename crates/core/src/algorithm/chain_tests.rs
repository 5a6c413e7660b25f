//! The joint-frame recursions' short form for parallel joint axes against the general one.

use super::*;
use crate::algorithm::small::Fixed;
use crate::algorithm::spatial::ParallelAxes;
use crate::model::{presets, Link, Orientation};

/// Newton-Euler and D(q) of `robot` at a state, compiled for `axes`.
fn terms<A: Axes>(robot: &Robot, axes: A, q: &[f64], qd: &[f64], qdd: &[f64]) -> [f64; 12] {
    let mut ws = Workspace::new(robot);
    joint_trig(robot, q, &mut ws.joint_trig);
    let (len, g) = (Fixed::<3>, robot.gravity());
    inverse_dynamics_and_mass(
        len,
        axes,
        robot,
        &mut ws,
        qd,
        Some(qdd),
        &g,
        Some(MassInto::D),
    );
    let mut out = [0.0; 12];
    out[..3].copy_from_slice(&ws.tau.as_slice()[..3]);
    out[3..].copy_from_slice(&ws.d.as_slice()[..9]);
    out
}

#[test]
fn parallel_axes_short_form_equals_the_general_one() {
    let scara = presets::scara(Orientation::Vertical);
    let pi = core::f64::consts::PI;
    // Revolute and prismatic joints, twists 0, pi and -pi, offsets along every axis.
    let variants: alloc::vec::Vec<Robot> = [(0.0, pi, 0.0), (pi, -pi, pi), (-pi, 0.0, pi)]
        .iter()
        .enumerate()
        .map(|(v, &(a0, a1, a2))| {
            let mut links: alloc::vec::Vec<Link> = scara.links().to_vec();
            for (k, alpha) in [a0, a1, a2].into_iter().enumerate() {
                links[k].alpha = alpha;
                links[k].d = 0.05 * (v + k) as f64;
                links[k].com += nalgebra::Vector3::new(0.01, -0.02 * k as f64, 0.03);
            }
            links.swap(v % 2, 2);
            Robot::new("parallel", scara.gravity(), links).expect("a valid arm")
        })
        .collect();
    for robot in &variants {
        assert!(robot.parallel_axes());
        for s in 0..50 {
            let x = |k: usize| (0.37 * (s * 9 + k) as f64).sin();
            let (q, qd, qdd) = ([x(0), x(1), x(2)], [x(3), x(4), x(5)], [x(6), x(7), x(8)]);
            let short = terms(robot, ParallelAxes, &q, &qd, &qdd);
            let general = terms(robot, AnyAxes, &q, &qd, &qdd);
            // Equal but for the general form's rounding (its products with sin alpha
            // add exact zeros; its inertia rotation rounds zz = yy + zz - yy').
            let scale = general.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in short.iter().zip(&general) {
                assert!(
                    (a - b).abs() <= 4.0 * f64::EPSILON * scale,
                    "{a} vs {b} at {q:?}"
                );
            }
            assert!(short.iter().any(|v| *v != 0.0));
        }
    }
    // A twist a hair from pi is not parallel.
    let mut links = scara.links().to_vec();
    links[0].alpha = pi + 1e-9;
    assert!(!Robot::new("near", scara.gravity(), links)
        .expect("a valid arm")
        .parallel_axes());
    assert!(!presets::puma560().parallel_axes());
}
