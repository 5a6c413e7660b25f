//! Kinetic and potential energy (seed eq. 11, 14, 18).

use nalgebra::Vector3;

use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// K = 1/2 sum_i (m_i |v_ci|^2 + w_i . R_i I_i R_i^T w_i) + 1/2 sum_k r_k^2 Jm_k qd_k^2, with the
/// link velocities propagated from the base (not through D, so that it can check D).
///
/// Needs [`crate::algorithm::forward_kinematics`] at q.
pub fn kinetic_energy(robot: &Robot, ws: &Workspace, qd: &[f64]) -> f64 {
    let mut w = Vector3::zeros();
    let mut v = Vector3::zeros(); // velocity of the current frame origin
    let mut k = 0.0;
    for (i, link) in robot.links().iter().enumerate() {
        let z = ws.rot[i].column(2).into_owned();
        let r = ws.pos[i + 1] - ws.pos[i];
        match link.joint {
            JointKind::Revolute => {
                w += z * qd[i];
                v += w.cross(&r);
            }
            JointKind::Prismatic => {
                v += w.cross(&r) + z * qd[i];
            }
        }
        let vc = v + w.cross(&(ws.com[i] - ws.pos[i + 1]));
        k += 0.5 * (link.mass * vc.norm_squared() + w.dot(&(ws.inertia_world[i] * w)));
        k += 0.5 * link.motor.reflected_inertia() * qd[i] * qd[i];
    }
    k
}

/// P = -sum_i m_i g . o_ci (eq. 18), zero at the frame-0 origin.
///
/// Needs [`crate::algorithm::forward_kinematics`] at q.
pub fn potential_energy(robot: &Robot, ws: &Workspace) -> f64 {
    let g = robot.gravity();
    robot
        .links()
        .iter()
        .zip(ws.com.iter())
        .map(|(link, c)| -link.mass * g.dot(c))
        .sum()
}
