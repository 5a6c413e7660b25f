//! The gravity vector phi(q) = dP/dq (seed eq. 18; Spong eq. 6.60).

use super::small::{cross, dot};
use super::small::{with_len, Len};
use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// phi_j = -g . d/dq_j (sum_i m_i o_ci), summed from the tip: for a revolute joint through o_{j-1}
/// about z_{j-1}, -g . (z x (h_j - M_j o_{j-1})), for a prismatic one -M_j g . z, where M_j and h_j
/// are the mass and first moment of links j..n.
///
/// Needs [`crate::algorithm::forward_kinematics`]. Lands in `ws.phi`.
pub fn gravity_torque(robot: &Robot, ws: &mut Workspace) {
    with_len!(robot.dof(), len => gravity_torque_len(len, robot, ws))
}

#[inline(always)]
fn gravity_torque_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let g = robot.gravity();
    let n = len.get();
    let links = &robot.links()[..n];
    let (com, rot, pos, phi) = (
        &ws.com[..n],
        &ws.rot[..n],
        &ws.pos[..n],
        &mut ws.phi.as_mut_slice()[..n],
    );
    let mut mass = 0.0;
    let mut moment = nalgebra::Vector3::zeros();
    for j in (0..n).rev() {
        mass += links[j].mass;
        moment += links[j].mass * com[j];
        let z = rot[j].column(2).into_owned();
        phi[j] = match links[j].joint {
            JointKind::Revolute => -dot(&g, &cross(&z, &(moment - mass * pos[j]))),
            JointKind::Prismatic => -mass * dot(&g, &z),
        };
    }
}
