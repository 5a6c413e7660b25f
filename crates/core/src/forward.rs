//! Forward dynamics: joint accelerations from joint forces (seed eq. 24 solved for qdd).

use crate::crba::crba;
use crate::error::DynamicsError;
use crate::kinematics::forward_kinematics;
use crate::math::sqrt;
use crate::motor::motor_terms;
use crate::rnea::rnea;
use crate::robot::Robot;
use crate::workspace::Workspace;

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
    solve(robot, ws, q, qd, u, true)
}

/// Solves (D(q) + J) qdd = tau - C(q, qd) qd - phi(q): [`forward_dynamics`] without the motor
/// damping B, for a plant whose motor model produces the net joint force `tau` itself
/// (electrical braking and viscous friction included). Lands in `ws.qdd`.
///
/// # Panics
/// If a slice has the wrong length.
pub fn rigid_forward_dynamics(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(), DynamicsError> {
    solve(robot, ws, q, qd, tau, false)
}

fn solve(
    robot: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
    damped: bool,
) -> Result<(), DynamicsError> {
    forward_kinematics(robot, ws, q);
    solve_after_kinematics(robot, ws, qd, u, damped)
}

/// The solve of [`forward_dynamics`] (`damped`) or [`rigid_forward_dynamics`] with the
/// kinematics of q already in `ws`.
pub(crate) fn solve_after_kinematics(
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    u: &[f64],
    damped: bool,
) -> Result<(), DynamicsError> {
    let n = robot.dof();
    assert_eq!(u.len(), n, "u has {} values for {} joints", u.len(), n);
    crba(robot, ws);
    motor_terms(robot, ws);
    // Reuse qdd as the zero acceleration of the bias computation, then as the solution.
    ws.qdd.fill(0.0);
    let zeros = core::mem::replace(&mut ws.qdd, nalgebra::DVector::zeros(0));
    rnea(robot, ws, qd, zeros.as_slice());
    ws.qdd = zeros;
    for k in 0..n {
        let damping = if damped { ws.b[(k, k)] * qd[k] } else { 0.0 };
        ws.qdd[k] = u[k] - ws.tau[k] - damping;
    }
    ws.chol.copy_from(&ws.m);
    cholesky_in_place(&mut ws.chol)?;
    cholesky_solve(&ws.chol, ws.qdd.as_mut_slice());
    Ok(())
}

/// Solves M x = b in place with the factor of the last forward dynamics call (b becomes x).
pub(crate) fn solve_last_mass_matrix(ws: &Workspace, b: &mut [f64]) {
    cholesky_solve(&ws.chol, b);
}

/// Smallest pivot accepted, relative to the largest diagonal entry.
const PIVOT_RTOL: f64 = 1e-14;

/// Overwrites the lower triangle of `a` with L, a = L L^T.
fn cholesky_in_place(a: &mut nalgebra::DMatrix<f64>) -> Result<(), DynamicsError> {
    let n = a.nrows();
    let scale = (0..n).map(|k| a[(k, k)].abs()).fold(0.0, f64::max);
    for j in 0..n {
        let mut diag = a[(j, j)];
        for k in 0..j {
            diag -= a[(j, k)] * a[(j, k)];
        }
        if diag.is_nan() || diag <= PIVOT_RTOL * scale {
            return Err(DynamicsError::SingularMassMatrix { joint: j + 1 });
        }
        let l = sqrt(diag);
        a[(j, j)] = l;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l;
        }
    }
    Ok(())
}

/// Solves L L^T x = b in place (b becomes x), L in the lower triangle.
fn cholesky_solve(l: &nalgebra::DMatrix<f64>, b: &mut [f64]) {
    let n = b.len();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}
