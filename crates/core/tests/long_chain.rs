//! The session's step on a chain longer than the unrolled lengths (7 joints: the run-time
//! length path, whose RK4 stage vectors live in the session's buffers, not on the stack)
//! against the same arm with 6 joints (the unrolled path).
#![allow(clippy::unwrap_used)]

use idlab_core::control::{Controller, PdGravity};
use idlab_core::presets;
use idlab_core::reference::Reference;
use idlab_core::{Robot, Session, SessionConfig};
use nalgebra::{Matrix3, Vector3};

/// PD + gravity towards `target` from rest at `q0`.
fn session(robot: &Robot, q0: &[f64], target: &[f64]) -> Session {
    let reference = Reference::joint_set_point(robot, target).unwrap();
    let wn = vec![4.0; robot.dof()];
    let controller = Controller::PdGravity(PdGravity::from_wn(robot, &wn, q0));
    let config = SessionConfig::default();
    Session::new(
        robot.clone(),
        robot.clone(),
        controller,
        reference,
        config,
        q0,
    )
    .unwrap()
}

#[test]
fn a_seventh_joint_with_a_speck_of_mass_leaves_the_six_joint_arm_moving_as_alone() {
    let six = presets::puma560();
    let mut links = six.links().to_vec();
    // A seventh joint whose link is a speck at its joint's origin: no inertia about it and no
    // first moment, so nothing couples it to the arm but 1e-9 kg carried by the wrist; its
    // motor's rotor gives the joint its own inertia and friction holds it.
    let mut speck = links[5].clone();
    speck.a = 0.0;
    speck.d = 0.0;
    speck.mass = 1e-9;
    speck.com = Vector3::zeros();
    speck.inertia = Matrix3::zeros();
    speck.limits = None;
    links.push(speck);
    let seven = Robot::new("puma560 + speck", six.gravity(), links).unwrap();
    let q6 = [0.3, -0.5, 0.4, 0.2, -0.3, 0.1];
    let q7 = [0.3, -0.5, 0.4, 0.2, -0.3, 0.1, 0.25];
    // The arm to a set point 0.2 rad away on every joint; the seventh stays where it is.
    let t6: Vec<f64> = q6.iter().map(|q| q + 0.2).collect();
    let mut t7 = t6.clone();
    t7.push(q7[6]);
    let (mut a, mut b) = (session(&six, &q6, &t6), session(&seven, &q7, &t7));
    let mut moved: f64 = 0.0;
    for _ in 0..1500 {
        a.step().unwrap();
        b.step().unwrap();
        for k in 0..6 {
            let (qa, qb) = (a.q()[k], b.q()[k]);
            assert!(
                (qa - qb).abs() <= 1e-7,
                "joint {} at t = {}: {qa} vs {qb}",
                k + 1,
                a.t_s()
            );
            let (va, vb) = (a.qd()[k], b.qd()[k]);
            assert!(
                (va - vb).abs() <= 1e-6,
                "joint {} speed at t = {}: {va} vs {vb}",
                k + 1,
                a.t_s()
            );
            moved = moved.max((qa - q6[k]).abs());
        }
        // The seventh joint is held by its friction (no error, no torque).
        assert!(
            (b.q()[6] - 0.25).abs() < 1e-9,
            "joint 7 moved to {}",
            b.q()[6]
        );
    }
    // The comparison means something only if the arm moved.
    assert!(moved > 1e-4, "the arm moved only {moved} rad");
}
