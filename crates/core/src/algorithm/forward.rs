//! Forward dynamics: joint accelerations from joint forces (seed eq. 24 solved for qdd).

use super::cholesky::{cholesky_in_place, cholesky_solve};
use super::crba::crba;
use super::error::DynamicsError;
use super::kinematics::forward_kinematics;
use super::motor_terms::motor_terms;
use super::rnea::rnea;
use crate::model::{Robot, Workspace};

/// Whether the motors' damping B qd is part of the solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorDamping {
    /// M qdd = u - C qd - B qd - phi: `u` is the motors' torque before their damping.
    Included,
    /// (D + J) qdd = tau - C qd - phi: `tau` is the net joint force (damping already in it).
    Excluded,
}

/// Solves M(q) qdd = u - C(q, qd) qd - B qd - phi(q) for qdd by Cholesky factorisation, with
/// M from [`crba`] plus the rotor inertias and C qd + phi from [`rnea`] at qdd = 0.
///
/// `u` is the joint-side generalised force of the actuators (N m or N). Lands in `ws.qdd` (and
/// leaves `ws.m`, `ws.b` and, in `ws.tau`, C qd + phi at this state).
///
/// # Panics
/// If a slice has the wrong length.
pub fn forward_dynamics(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<(), DynamicsError> {
    solve(robot, ws, q, qd, u, MotorDamping::Included)
}

/// Solves (D(q) + J) qdd = tau - C(q, qd) qd - phi(q): [`forward_dynamics`] without the motor
/// damping B (the rotor inertias J stay), for a plant whose motor model produces the net joint force `tau` itself
/// (electrical braking and viscous friction included). Lands in `ws.qdd`.
///
/// # Panics
/// If a slice has the wrong length.
pub fn forward_dynamics_undamped(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(), DynamicsError> {
    solve(robot, ws, q, qd, tau, MotorDamping::Excluded)
}

fn solve(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
    damping: MotorDamping,
) -> Result<(), DynamicsError> {
    forward_kinematics(robot, ws, q);
    solve_after_kinematics(robot, ws, qd, u, damping)
}

/// The solve of [`forward_dynamics`] ([`MotorDamping::Included`]) or
/// [`forward_dynamics_undamped`] ([`MotorDamping::Excluded`]) with the kinematics of q already in
/// `ws` (the simulation's RK4 stages have them). Lands in `ws.qdd`.
pub fn solve_after_kinematics(
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    u: &[f64],
    damping: MotorDamping,
) -> Result<(), DynamicsError> {
    let n = robot.dof();
    assert_eq!(u.len(), n, "u has {} values for {} joints", u.len(), n);
    crba(robot, ws);
    motor_terms(robot, ws);
    // Reuse qdd as the zero acceleration of the bias computation, then as the solution.
    ws.qdd.fill(0.0);
    let mut zeros = core::mem::replace(&mut ws.qdd, nalgebra::DVector::zeros(0));
    rnea(robot, ws, qd, zeros.as_slice());
    let (qdd, tau) = (&mut zeros.as_mut_slice()[..n], &ws.tau.as_slice()[..n]);
    let (u, qd) = (&u[..n], &qd[..n]);
    for k in 0..n {
        let b_qd = match damping {
            MotorDamping::Included => ws.b[(k, k)] * qd[k],
            MotorDamping::Excluded => 0.0,
        };
        qdd[k] = u[k] - tau[k] - b_qd;
    }
    ws.qdd = zeros;
    ws.chol.copy_from(&ws.m);
    cholesky_in_place(&mut ws.chol)?;
    cholesky_solve(&ws.chol, ws.qdd.as_mut_slice());
    Ok(())
}

/// Solves M x = b in place with the factor of the last forward dynamics call (b becomes x).
///
/// Needs a successful [`solve_after_kinematics`] (or forward dynamics) call on `ws`.
pub fn solve_last_mass_matrix(ws: &Workspace, b: &mut [f64]) {
    cholesky_solve(&ws.chol, b);
}
