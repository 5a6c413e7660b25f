//! Recursive Newton-Euler inverse dynamics (Spong 6.5; Featherstone ch. 5), in frame 0.

use nalgebra::Vector3;

use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// tau = D(q) qdd + C(q, qd) qd + phi(q): the rigid-body joint forces that give `qdd` at (q, qd).
///
/// Forward pass from the base (which accelerates at -g, so that gravity is included): angular
/// velocity and acceleration of each link, acceleration of each frame origin and centre of mass.
/// Backward pass from the tip: force f_i = f_{i+1} + m_i a_ci and moment about o_{i-1}
/// n_i = n_{i+1} + (o_i - o_{i-1}) x f_{i+1} + (o_ci - o_{i-1}) x m_i a_ci + I w' + w x I w;
/// tau_i = z_{i-1} . n_i (revolute) or z_{i-1} . f_i (prismatic). Motor terms (J, B) are not
/// included. Needs [`crate::algorithm::forward_kinematics`] at q. Lands in `ws.tau`.
///
/// # Panics
/// If `qd` or `qdd` has the wrong length.
pub fn rnea(robot: &Robot, ws: &mut Workspace, qd: &[f64], qdd: &[f64]) {
    rnea_with_gravity(robot, ws, qd, qdd, robot.gravity());
}

/// [`rnea`] with another gravity vector (zero gives D qdd + C qd alone).
pub(crate) fn rnea_with_gravity(
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: &[f64],
    gravity: Vector3<f64>,
) {
    let n = robot.dof();
    assert_eq!(qd.len(), n, "qd has {} values for {} joints", qd.len(), n);
    assert_eq!(
        qdd.len(),
        n,
        "qdd has {} values for {} joints",
        qdd.len(),
        n
    );
    let links = robot.links();
    ws.omega[0] = Vector3::zeros();
    ws.omega_dot[0] = Vector3::zeros();
    ws.acc[0] = -gravity;
    for i in 0..n {
        let z = ws.rot[i].column(2).into_owned();
        let r = ws.pos[i + 1] - ws.pos[i];
        let (w0, wd0, a0) = (ws.omega[i], ws.omega_dot[i], ws.acc[i]);
        let (w, wd, a) = match links[i].joint {
            JointKind::Revolute => {
                let w = w0 + z * qd[i];
                let wd = wd0 + z * qdd[i] + w0.cross(&z) * qd[i];
                (w, wd, a0 + wd.cross(&r) + w.cross(&w.cross(&r)))
            }
            JointKind::Prismatic => {
                let a = a0
                    + wd0.cross(&r)
                    + w0.cross(&w0.cross(&r))
                    + 2.0 * w0.cross(&z) * qd[i]
                    + z * qdd[i];
                (w0, wd0, a)
            }
        };
        ws.omega[i + 1] = w;
        ws.omega_dot[i + 1] = wd;
        ws.acc[i + 1] = a;
    }
    let mut f_next = Vector3::zeros();
    let mut n_next = Vector3::zeros();
    for i in (0..n).rev() {
        let (w, wd, a) = (ws.omega[i + 1], ws.omega_dot[i + 1], ws.acc[i + 1]);
        let rc = ws.com[i] - ws.pos[i + 1];
        let a_c = a + wd.cross(&rc) + w.cross(&w.cross(&rc));
        let inertia = &ws.inertia_world[i];
        let m_a = links[i].mass * a_c;
        let f = f_next + m_a;
        let joint = ws.pos[i];
        let moment = n_next
            + (ws.pos[i + 1] - joint).cross(&f_next)
            + (ws.com[i] - joint).cross(&m_a)
            + inertia * wd
            + w.cross(&(inertia * w));
        let z = ws.rot[i].column(2).into_owned();
        ws.tau[i] = match links[i].joint {
            JointKind::Revolute => z.dot(&moment),
            JointKind::Prismatic => z.dot(&f),
        };
        ws.force[i] = f;
        ws.moment[i] = moment;
        f_next = f;
        n_next = moment;
    }
}
