//! Forward dynamics: joint accelerations from joint forces (seed eq. 24 solved for qdd).

use super::chain::joint_trig;
use super::chain::{inverse_dynamics_and_mass, MassInto};
use super::cholesky::{
    cholesky_in_place_len, cholesky_solve, cholesky_solve_leading_len, cholesky_solve_len,
    udu_in_place_len, udu_solve_len,
};
use super::error::DynamicsError;
use super::small::{with_len, Len};
use super::spatial::with_axes;
use crate::model::{Robot, Workspace};
use nalgebra::Vector3;

/// Whether the motors' damping B qd is part of the solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorDamping {
    /// M qdd = u - C qd - B qd - phi: `u` is the motors' torque before their damping.
    Included,
    /// (D + J) qdd = tau - C qd - phi: `tau` is the net joint force (damping already in it).
    Excluded,
}

pub(crate) use crate::model::MassFactor;

/// Solves M(q) qdd = u - C(q, qd) qd - B qd - phi(q) for qdd by Cholesky factorisation, with
/// M = D + J, D by the composite rigid body algorithm and C qd + phi by Newton-Euler at qdd = 0,
/// both in joint frames (the same D and tau as [`super::crba`] and [`super::rnea`] up to
/// rounding).
///
/// `u` is the joint-side generalised force of the actuators (N m or N). Lands in `ws.qdd` (and
/// leaves `ws.m`, `ws.b` and, in `ws.tau`, C qd + phi at this state). Its kinematics are the
/// joint frames' alone: the frame-0 ones in `ws` are not updated
/// ([`super::forward_kinematics`] places them).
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
    assert_eq!(
        q.len(),
        robot.dof(),
        "q has {} values for {} joints",
        q.len(),
        robot.dof()
    );
    joint_trig(robot, q, &mut ws.joint_trig);
    solve_after_kinematics(robot, ws, qd, u, damping)
}

/// The solve of [`forward_dynamics`] ([`MotorDamping::Included`]) or
/// [`forward_dynamics_undamped`] ([`MotorDamping::Excluded`]) with the kinematics of q already in
/// `ws` (the simulation's RK4 stages have them): it needs only the joints' sines and cosines
/// at q ([`super::joint_trig`] or the kinematics).
///
/// D(q) by the composite rigid body algorithm and C qd + phi by Newton-Euler at qdd = 0, both
/// in joint frames (`chain.rs`), M = D + J, then Cholesky. Lands in `ws.qdd` (and leaves
/// `ws.d`, `ws.m`, `ws.b`, `ws.chol` and, in `ws.tau`, C qd + phi).
pub fn solve_after_kinematics(
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    u: &[f64],
    damping: MotorDamping,
) -> Result<(), DynamicsError> {
    let n = robot.dof();
    assert_eq!(u.len(), n, "u has {} values for {} joints", u.len(), n);
    assert_eq!(qd.len(), n, "qd has {} values for {} joints", qd.len(), n);
    with_len!(n, len => solve_len(len, robot, ws, qd, u, damping))
}

#[inline(always)]
fn solve_len<L: Len>(
    len: L,
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    u: &[f64],
    damping: MotorDamping,
) -> Result<(), DynamicsError> {
    let n = len.get();
    with_axes!(robot, n, axes => inverse_dynamics_and_mass(
        len,
        axes,
        robot,
        ws,
        qd,
        None,
        &robot.gravity(),
        Some(MassInto::D),
    ));
    let (d, b) = (&ws.d.as_slice()[..n * n], &mut ws.b.as_mut_slice()[..n * n]);
    // B (motor_terms); M = D + J is formed by the solve.
    b.fill(0.0);
    for (k, t) in robot.motor_terms()[..n].iter().enumerate() {
        b[k + k * n] = t[1];
    }
    let chol = &mut ws.chol.as_mut_slice()[..n * n];
    chol.copy_from_slice(d);
    factor_and_solve(len, robot, ws, qd, u, damping, MassFactor::Ldlt)
}

/// The integrator's solve: [`solve_after_kinematics`] with [`MotorDamping::Excluded`] for a
/// chain of `len` joints, leaving `ws.qdd` and the `factor` asked for in `ws.chol` (with
/// [`MassFactor::Ldlt`] also M in `ws.m`: what the step and its friction solve read; `ws.d`,
/// `ws.b` and `ws.tau` are scratch).
/// One copy per chain length, called by the integrator's copy for that length, so the call
/// has no dispatch on the length.
///
/// # Panics
/// If a slice is shorter than the chain.
#[inline(always)]
pub(crate) fn solve_for_step<L: Len>(
    len: L,
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    tau: &[f64],
    factor: MassFactor,
) -> Result<(), DynamicsError> {
    solve_for_step_in_gravity(len, robot, &robot.gravity(), ws, qd, tau, factor)
}

/// [`solve_for_step`] with gravity `g` in the robot's base frame instead of its own (the one
/// copy per chain length both call).
#[inline(never)]
pub(crate) fn solve_for_step_in_gravity<L: Len>(
    len: L,
    robot: &Robot,
    g: &Vector3<f64>,
    ws: &mut Workspace,
    qd: &[f64],
    tau: &[f64],
    factor: MassFactor,
) -> Result<(), DynamicsError> {
    let n = len.get();
    let (g, mass) = (*g, Some(MassInto::Factor));
    with_axes!(robot, n, axes => inverse_dynamics_and_mass(len, axes, robot, ws, qd, None, &g, mass));
    factor_and_solve(len, robot, ws, qd, tau, MotorDamping::Excluded, factor)
}

/// With D in `ws.chol` and C qd + phi in `ws.tau`: M = D + J (also into `ws.m` for
/// [`MassFactor::Ldlt`]), its `factor` into `ws.chol` (recorded in `ws.chol_factor`), qdd into
/// `ws.qdd`.
#[inline(always)]
fn factor_and_solve<L: Len>(
    len: L,
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    u: &[f64],
    damping: MotorDamping,
    factor: MassFactor,
) -> Result<(), DynamicsError> {
    let n = len.get();
    let terms = &robot.motor_terms()[..n];
    let chol = &mut ws.chol.as_mut_slice()[..n * n];
    for (k, t) in terms.iter().enumerate() {
        chol[k + k * n] += t[0];
    }
    if factor == MassFactor::Ldlt {
        ws.m.as_mut_slice()[..n * n].copy_from_slice(chol);
    }
    let (qdd, tau) = (&mut ws.qdd.as_mut_slice()[..n], &ws.tau.as_slice()[..n]);
    let (u, qd) = (&u[..n], &qd[..n]);
    for (k, t) in terms.iter().enumerate() {
        let b_qd = match damping {
            MotorDamping::Included => t[1] * qd[k],
            MotorDamping::Excluded => 0.0,
        };
        qdd[k] = u[k] - tau[k] - b_qd;
    }
    let chol = &mut ws.chol.as_mut_slice()[..n * n];
    ws.chol_factor = factor;
    match factor {
        MassFactor::Ldlt => {
            cholesky_in_place_len(len, chol)?;
            cholesky_solve_len(len, chol, qdd);
        }
        MassFactor::Udut => {
            udu_in_place_len(len, chol)?;
            udu_solve_len(len, chol, qdd);
        }
    }
    Ok(())
}

/// Solves M x = b in place with the factor of the last forward dynamics call (b becomes x),
/// whichever factor that call left.
///
/// Needs a successful [`solve_after_kinematics`] (or forward dynamics) call on `ws`.
pub fn solve_last_mass_matrix(ws: &Workspace, b: &mut [f64]) {
    match ws.chol_factor {
        MassFactor::Ldlt => cholesky_solve(&ws.chol, b),
        MassFactor::Udut => with_len!(b.len(), len => udu_solve_len(len, ws.chol.as_slice(), b)),
    }
}

/// Solves M_AA x = b in place for the leading block of the last factored M, A the first m =
/// `b.len()` joints of a chain of `len` (the friction solve's slipping joints, when the stuck
/// ones are the last), with that factor (see [`solve_last_mass_matrix`]): no factor of its own.
#[inline(always)]
pub(crate) fn solve_last_leading_block<L: Len>(len: L, ws: &Workspace, b: &mut [f64]) {
    debug_assert_eq!(
        ws.chol_factor,
        MassFactor::Ldlt,
        "a U D U^T factor has no leading blocks"
    );
    cholesky_solve_leading_len(len, ws.chol.as_slice(), b);
}
