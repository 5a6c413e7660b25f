//! The gravity vector phi(q) = dP/dq (seed eq. 18; Spong eq. 6.60).

use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// phi_j = -g . d/dq_j (sum_i m_i o_ci), summed from the tip: for a revolute joint through o_{j-1}
/// about z_{j-1}, -g . (z x (h_j - M_j o_{j-1})), for a prismatic one -M_j g . z, where M_j and h_j
/// are the mass and first moment of links j..n.
///
/// Needs [`crate::algorithm::forward_kinematics`]. Lands in `ws.phi`.
pub fn gravity_torque(robot: &Robot, ws: &mut Workspace) {
    let g = robot.gravity();
    let links = robot.links();
    let mut mass = 0.0;
    let mut moment = nalgebra::Vector3::zeros();
    for j in (0..links.len()).rev() {
        mass += links[j].mass;
        moment += links[j].mass * ws.com[j];
        let z = ws.rot[j].column(2).into_owned();
        ws.phi[j] = match links[j].joint {
            JointKind::Revolute => -g.dot(&z.cross(&(moment - mass * ws.pos[j]))),
            JointKind::Prismatic => -mass * g.dot(&z),
        };
    }
}
