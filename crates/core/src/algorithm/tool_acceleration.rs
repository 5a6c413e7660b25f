//! The tool's linear acceleration J qdd + Jdot qd, from the forward pass of Newton-Euler.

use nalgebra::Vector3;

use super::rnea::rnea_with_gravity;
use crate::model::{Robot, Workspace};

/// J(q) qdd + Jdot(q, qd) qd: the acceleration of the last frame's origin in frame 0 for joint
/// rates `qd` and accelerations `qdd`, without gravity. With `qdd = 0` it is the bias term
/// Jdot qd of task-space control (Spong eq. 8.30; seed eq. 46).
///
/// Needs [`super::forward_kinematics`] at q. Returned; runs [`super::rnea`] without gravity, so
/// it overwrites `ws.tau`.
///
/// # Panics
/// If `qd` or `qdd` has the wrong length.
pub fn tool_acceleration(
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: &[f64],
) -> Vector3<f64> {
    rnea_with_gravity(robot, ws, qd, qdd, Vector3::zeros());
    ws.acc[robot.dof()]
}
