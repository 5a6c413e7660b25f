//! Centre-of-mass Jacobians and the tool's geometric Jacobian (Spong ch. 4; seed eq. 12-13, 38,
//! 42-44).

use super::small::{with_len, Len};
use nalgebra::Vector3;

use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// Jacobian columns of link i's centre of mass (and of the tool point).
///
/// Column j (j <= i) of Jv_ci is z_{j-1} x (o_ci - o_{j-1}) for a revolute joint and z_{j-1}
/// for a prismatic one; column j of Jw_ci is z_{j-1} or 0. Columns j > i are zero. The tool
/// Jacobian uses the last frame's origin o_n. Needs [`crate::algorithm::forward_kinematics`] first. Lands in
/// `ws.jv`, `ws.jw` and `ws.jacobian`.
pub fn jacobians(robot: &Robot, ws: &mut Workspace) {
    with_len!(robot.dof(), len => jacobians_len(len, robot, ws))
}

#[inline(always)]
fn jacobians_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let n = len.get();
    let tool = ws.pos[n];
    for (j, link) in robot.links()[..n].iter().enumerate() {
        let z = ws.rot[j].column(2).into_owned();
        let o = ws.pos[j];
        for i in 0..n {
            let (lin, ang) = if j > i {
                (Vector3::zeros(), Vector3::zeros())
            } else {
                axis_column(link.joint, z, ws.com[i] - o)
            };
            ws.jv[i * n + j] = lin;
            ws.jw[i * n + j] = ang;
        }
        let (lin, ang) = axis_column(link.joint, z, tool - o);
        ws.jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
        ws.jacobian.fixed_view_mut::<3, 1>(3, j).copy_from(&ang);
    }
}

#[inline]
fn axis_column(kind: JointKind, z: Vector3<f64>, r: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    match kind {
        JointKind::Revolute => (z.cross(&r), z),
        JointKind::Prismatic => (z, Vector3::zeros()),
    }
}
