//! Every term the sheet shows at one state, in one call (Pinocchio's `computeAllTerms`).

use super::christoffel::{christoffel, coriolis_matrix};
use super::crba::crba;
use super::gravity_torque::gravity_torque;
use super::jacobian::jacobians;
use super::kinematics::forward_kinematics;
use super::motor_terms::motor_terms;
use crate::model::{Robot, Workspace};

/// Forward kinematics, the Jacobians, D (CRBA), the Christoffel symbols and C(q, qd), phi(q),
/// M = D + J and B (eq. 23-24), and C qd.
///
/// Lands in `ws.d`, `ws.c`, `ws.phi`, `ws.m`, `ws.b` and `ws.cqd` (and everything its parts
/// write: `ws.rot`, `ws.pos`, `ws.com`, `ws.jv`, `ws.jw`, `ws.jacobian`, `ws.christoffel`).
///
/// ```
/// use idlab_core::{all_terms, presets, Orientation, Workspace};
/// let robot = presets::scara(Orientation::Vertical);
/// let mut ws = Workspace::new(&robot);
/// all_terms(&robot, &mut ws, &[0.3, -0.7, 0.05], &[1.0, -2.0, 0.3]);
/// assert!(ws.m[(0, 0)] > ws.m[(1, 1)]);
/// ```
///
/// # Panics
/// If `q` or `qd` has the wrong length.
pub fn all_terms(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64]) {
    forward_kinematics(robot, ws, q);
    jacobians(robot, ws);
    crba(robot, ws);
    christoffel(robot, ws);
    coriolis_matrix(ws, qd);
    gravity_torque(robot, ws);
    motor_terms(robot, ws);
    let qd = nalgebra::DVectorView::from_slice(qd, robot.dof());
    ws.c.mul_to(&qd, &mut ws.cqd);
}
