//! Forward kinematics in standard DH (Spong ch. 3; seed eq. 30-33 and 39-41).

use nalgebra::{Matrix3, Vector3};

use crate::math::sin_cos;
use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// Places every link frame and centre of mass in frame 0 for joint values `q`.
///
/// A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), H_i^0 = A_1 ... A_i, where a revolute joint's
/// q_i adds to theta_i and a prismatic joint's to d_i. Lands in `ws.rot`, `ws.pos` (frames 0..n),
/// `ws.com` and `ws.inertia_world` (links 1..n).
///
/// # Panics
/// If `q.len()` differs from the robot's number of joints.
pub fn forward_kinematics(robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    let n = robot.dof();
    assert_eq!(q.len(), n, "q has {} values for {} joints", q.len(), n);
    ws.rot[0] = Matrix3::identity();
    ws.pos[0] = Vector3::zeros();
    for (i, link) in robot.links().iter().enumerate() {
        let (theta, d) = match link.joint {
            JointKind::Revolute => (link.theta + q[i], link.d),
            JointKind::Prismatic => (link.theta, link.d + q[i]),
        };
        let (st, ct) = sin_cos(theta);
        let (sa, ca) = robot.alpha_trig(i);
        #[rustfmt::skip]
        let r_local = Matrix3::new(
            ct, -st * ca,  st * sa,
            st,  ct * ca, -ct * sa,
            0.0,      sa,       ca,
        );
        let p_local = Vector3::new(link.a * ct, link.a * st, d);
        let rot_prev = ws.rot[i];
        ws.pos[i + 1] = ws.pos[i] + rot_prev * p_local;
        let rot = rot_prev * r_local;
        ws.rot[i + 1] = rot;
        ws.com[i] = ws.pos[i + 1] + rot * link.com;
        ws.inertia_world[i] = rot * link.inertia * rot.transpose();
    }
}
