//! SCARA inverse kinematics: round trips with the forward kinematics, both elbows, and clear
//! errors (never NaN) outside the workspace.
#![allow(clippy::unwrap_used)]

mod common;

use common::Rng;
use idlab_core::scara_ik::{Elbow, Scara};
use idlab_core::{forward_kinematics, presets, IkError, Orientation, Workspace};

const ROUND_TRIP_TOL_M: f64 = 1e-12;

#[test]
fn inverse_then_forward_returns_the_point_for_both_elbows() {
    let robot = presets::scara(Orientation::Horizontal);
    let scara = Scara::from_robot(&robot).unwrap();
    let mut ws = Workspace::new(&robot);
    let mut rng = Rng::new(11);
    for _ in 0..500 {
        // Points inside the annulus 0.2 m < r < 1.0 m.
        let r = rng.uniform(0.2 + 1e-6, 1.0 - 1e-6);
        let a = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let (x, y, z) = (r * a.cos(), r * a.sin(), rng.uniform(-0.075, 0.0));
        for elbow in [Elbow::Positive, Elbow::Negative] {
            let q = scara.inverse(x, y, z, elbow).unwrap();
            match elbow {
                Elbow::Positive => assert!(q[1] >= 0.0),
                Elbow::Negative => assert!(q[1] <= 0.0),
            }
            // Check against the general DH forward kinematics, not the SCARA's own.
            forward_kinematics(&robot, &mut ws, &q);
            let p = ws.tool_position();
            let err = ((p.x - x).powi(2) + (p.y - y).powi(2) + (p.z - z).powi(2)).sqrt();
            assert!(err < ROUND_TRIP_TOL_M, "IK({x}, {y}, {z}) -> {q:?} -> {p}");
        }
    }
}

#[test]
fn forward_then_inverse_returns_the_joints() {
    let scara = Scara::from_robot(&presets::scara(Orientation::Vertical)).unwrap();
    let mut rng = Rng::new(12);
    for _ in 0..500 {
        let q = [
            rng.uniform(-3.1, 3.1),
            rng.uniform(0.05, 3.1),
            rng.uniform(0.0, 0.075),
        ];
        let p = scara.forward(q);
        let back = scara.inverse(p[0], p[1], p[2], Elbow::Positive).unwrap();
        for k in 0..3 {
            assert!((back[k] - q[k]).abs() < 1e-9, "{q:?} -> {p:?} -> {back:?}");
        }
        let mirrored = scara.inverse(p[0], p[1], p[2], Elbow::Negative).unwrap();
        assert!(
            (mirrored[1] + q[1]).abs() < 1e-9,
            "the other elbow mirrors q2"
        );
    }
}

#[test]
fn the_sheets_set_point_is_reachable_and_far_points_are_not() {
    let scara = Scara::from_robot(&presets::scara(Orientation::Vertical)).unwrap();
    let q = scara.inverse(0.6, 0.4, 0.0, Elbow::Negative).unwrap();
    let p = scara.forward(q);
    assert!((p[0] - 0.6).abs() < 1e-12 && (p[1] - 0.4).abs() < 1e-12);
    for (x, y) in [(1.2, 0.0), (0.0, 0.1), (0.0, 0.0), (0.8, 0.8)] {
        match scara.inverse(x, y, 0.0, Elbow::Negative) {
            Err(IkError::Unreachable {
                r_m, min_m, max_m, ..
            }) => {
                assert!(r_m < min_m || r_m > max_m);
                assert!((min_m - 0.2).abs() < 1e-12 && (max_m - 1.0).abs() < 1e-12);
                let msg = scara
                    .inverse(x, y, 0.0, Elbow::Negative)
                    .unwrap_err()
                    .to_string();
                assert!(msg.contains("out of reach"), "{msg}");
            }
            other => panic!("({x}, {y}) should be unreachable, got {other:?}"),
        }
    }
    assert_eq!(
        scara.inverse(f64::NAN, 0.4, 0.0, Elbow::Negative),
        Err(IkError::NonFinite)
    );
    // On the boundary itself: a straight arm, no NaN.
    let q = scara.inverse(1.0, 0.0, 0.0, Elbow::Negative).unwrap();
    assert!(q.iter().all(|v| v.is_finite()) && q[1].abs() < 1e-6);
}

#[test]
fn only_scara_chains_have_a_scara_geometry() {
    assert!(Scara::from_robot(&presets::puma560()).is_none());
    assert!(Scara::from_robot(&presets::planar_2r()).is_none());
}
