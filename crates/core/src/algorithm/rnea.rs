//! Recursive Newton-Euler inverse dynamics (Spong 6.5; Featherstone ch. 5), in frame 0.

use super::small::{with_len, Dynamic, Len};
use nalgebra::Vector3;

use super::chain::{inverse_dynamics_and_mass, joint_trig_len};
use super::small::{cross, dot, mat_vec};
use super::spatial::AnyAxes;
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
    with_len!(robot.dof(), len => rnea_len(len, robot, ws, qd, qdd, gravity))
}

#[inline(always)]
fn rnea_len<L: Len>(
    len: L,
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: &[f64],
    gravity: Vector3<f64>,
) {
    let n = len.get();
    assert_eq!(qd.len(), n, "qd has {} values for {} joints", qd.len(), n);
    assert_eq!(
        qdd.len(),
        n,
        "qdd has {} values for {} joints",
        qdd.len(),
        n
    );
    let links = &robot.links()[..n];
    let (qd, qdd) = (&qd[..n], &qdd[..n]);
    let rot = &ws.rot[..=n];
    let pos = &ws.pos[..=n];
    let com = &ws.com[..n];
    let inertia_world = &ws.inertia_world[..n];
    let omega = &mut ws.omega[..=n];
    let omega_dot = &mut ws.omega_dot[..=n];
    let acc = &mut ws.acc[..=n];
    let (mut w0, mut wd0, mut a0) = (Vector3::zeros(), Vector3::zeros(), -gravity);
    omega[0] = w0;
    omega_dot[0] = wd0;
    acc[0] = a0;
    for i in 0..n {
        let z = rot[i].column(2).into_owned();
        let r = pos[i + 1] - pos[i];
        let (w, wd, a) = match links[i].joint {
            JointKind::Revolute => {
                let w = w0 + z * qd[i];
                let wd = wd0 + z * qdd[i] + cross(&w0, &z) * qd[i];
                (w, wd, a0 + cross(&wd, &r) + cross(&w, &cross(&w, &r)))
            }
            JointKind::Prismatic => {
                let a = a0
                    + cross(&wd0, &r)
                    + cross(&w0, &cross(&w0, &r))
                    + 2.0 * cross(&w0, &z) * qd[i]
                    + z * qdd[i];
                (w0, wd0, a)
            }
        };
        omega[i + 1] = w;
        omega_dot[i + 1] = wd;
        acc[i + 1] = a;
        (w0, wd0, a0) = (w, wd, a);
    }
    let force = &mut ws.force[..=n];
    let moment_out = &mut ws.moment[..=n];
    let tau = &mut ws.tau.as_mut_slice()[..n];
    let mut f_next = Vector3::zeros();
    let mut n_next = Vector3::zeros();
    for i in (0..n).rev() {
        let (w, wd, a) = (omega[i + 1], omega_dot[i + 1], acc[i + 1]);
        let rc = com[i] - pos[i + 1];
        let a_c = a + cross(&wd, &rc) + cross(&w, &cross(&w, &rc));
        let inertia = &inertia_world[i];
        let m_a = links[i].mass * a_c;
        let f = f_next + m_a;
        let joint = pos[i];
        let moment = n_next
            + cross(&(pos[i + 1] - joint), &f_next)
            + cross(&(com[i] - joint), &m_a)
            + mat_vec(inertia, &wd)
            + cross(&w, &mat_vec(inertia, &w));
        let z = rot[i].column(2).into_owned();
        tau[i] = match links[i].joint {
            JointKind::Revolute => dot(&z, &moment),
            JointKind::Prismatic => dot(&z, &f),
        };
        force[i] = f;
        moment_out[i] = moment;
        f_next = f;
        n_next = moment;
    }
}

/// tau = D(q) qdd + C(q, qd) qd + phi(q) from (q, qd, qdd) alone: Newton-Euler in joint frames
/// (`chain.rs`), where each link's inertia is constant and the kinematics are one sine-cosine
/// pair and one plane-rotation transform per joint. The same tau as
/// [`forward_kinematics`](super::forward_kinematics) then [`rnea`], up to rounding. Lands in
/// `ws.tau` (and leaves the joints' sines and cosines in `ws`, not the frame-0 kinematics).
///
/// # Panics
/// If `q`, `qd` or `qdd` has the wrong length.
pub fn inverse_dynamics(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64], qdd: &[f64]) {
    with_len!(robot.dof(), len => {
        let n = len.get();
        assert_eq!(q.len(), n, "q has {} values for {} joints", q.len(), n);
        assert_eq!(qd.len(), n, "qd has {} values for {} joints", qd.len(), n);
        assert_eq!(qdd.len(), n, "qdd has {} values for {} joints", qdd.len(), n);
        joint_trig_len(len, robot, q, &mut ws.joint_trig);
        inverse_dynamics_and_mass(len, AnyAxes, robot, ws, qd, Some(qdd), &robot.gravity(), None);
    })
}

/// [`inverse_dynamics`] in one copy for any number of joints (no unrolled copy per length): for
/// callers that run once per control sample, where the page's size counts more than the
/// unrolling.
pub(crate) fn inverse_dynamics_one_copy(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) {
    let len = Dynamic(robot.dof());
    let n = len.get();
    assert!(
        q.len() == n && qd.len() == n && qdd.len() == n,
        "{n} joints"
    );
    joint_trig_len(len, robot, q, &mut ws.joint_trig);
    inverse_dynamics_and_mass(
        len,
        AnyAxes,
        robot,
        ws,
        qd,
        Some(qdd),
        &robot.gravity(),
        None,
    );
}
