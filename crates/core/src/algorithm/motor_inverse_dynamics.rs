//! Inverse dynamics with the motor terms: the joint-side torque that gives an acceleration.

use super::rnea::rnea;
use crate::model::{Robot, Workspace};

/// u = M(q) qdd + C(q, qd) qd + B qd + phi(q) (seed eq. 24): [`rnea`] plus the rotor inertias
/// J qdd and the motor damping B qd.
///
/// Needs [`super::forward_kinematics`] at q. Lands in `ws.tau`.
///
/// # Panics
/// If `qd` or `qdd` has the wrong length.
pub fn motor_inverse_dynamics(robot: &Robot, ws: &mut Workspace, qd: &[f64], qdd: &[f64]) {
    rnea(robot, ws, qd, qdd);
    for (k, link) in robot.links().iter().enumerate() {
        ws.tau[k] =
            ws.tau[k] + link.motor.reflected_inertia() * qdd[k] + link.motor.damping() * qd[k];
    }
}
