//! Coulomb friction as a time-stepping stick-slip impulse, found by projected Gauss-Seidel at
//! the start of each physics step.

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::DMatrix;

use crate::algorithm::{solve_last_leading_block, solve_last_mass_matrix, solve_spd, Len};
use crate::model::{Robot, Workspace};

/// Most projected Gauss-Seidel sweeps of the Coulomb friction impulse.
const SWEEPS: usize = 100;
/// The sweeps stop when no impulse changes by more than this fraction of its bound.
const TOLERANCE: f64 = 1e-12;

/// The friction solver's buffers (reserved once) and the force it found for the step.
#[derive(Debug, Clone)]
pub(super) struct CoulombFriction {
    minv: DMatrix<f64>,
    impulse: Vec<f64>,
    column: Vec<f64>,
    /// The friction force lambda / dt of the coming step, per joint.
    pub(super) force: Vec<f64>,
    /// The joints that stick in this step (`solve` leaves them; the step's end settles them, and
    /// they are the next step's first guess, `stick_as_before`).
    stuck: Vec<bool>,
    /// The joints that do not stick in that guess, for a long chain (a short chain keeps them
    /// on the stack).
    free: Vec<usize>,
    /// M^-1 lambda.
    delta: Vec<f64>,
    rhs: Vec<f64>,
}

impl CoulombFriction {
    pub(super) fn new(n: usize) -> CoulombFriction {
        CoulombFriction {
            minv: DMatrix::zeros(n, n),
            impulse: vec![0.0; n],
            column: vec![0.0; n],
            force: vec![0.0; n],
            stuck: vec![false; n],
            free: vec![0; n],
            delta: vec![0.0; n],
            rhs: vec![0.0; n],
        }
    }

    /// Coulomb friction for the coming step, from the first RK4 stage: the impulse lambda with
    /// |lambda_k| <= Fc_k dt that stops each joint if it can (stick) and otherwise opposes its
    /// motion (slip), found by projected Gauss-Seidel on qd + dt qdd_0 + M^-1 lambda = 0. Its
    /// force lambda / dt then acts, constant, through the whole step (added to `qdd_0` here
    /// and to the later stages by the integrator), so that a sticking joint sees no speed,
    /// hence no back-EMF braking, and holds exactly.
    ///
    /// Needs the plant's forward dynamics of the first stage in `ws` (its mass matrix factor).
    /// When every joint can stick, M^-1 is not formed (one solve gives M^-1 lambda); nor when
    /// the joints that stuck in the last step stick again and the others slip (one solve of
    /// the slipping joints' block of M, `stick_as_before`); the sweeps are for the rest.
    ///
    /// For the plant's n = `len` joints (the step's own length: no dispatch on it here).
    #[inline(never)]
    pub(super) fn solve<L: Len>(
        &mut self,
        len: L,
        plant: &Robot,
        ws: &Workspace,
        qd: &[f64],
        qdd_0: &mut [f64],
        dt: f64,
    ) {
        self.find(len, plant, ws, qd, qdd_0, dt);
        // The next step's first guess (`stick_as_before`).
        let n = len.get();
        let (links, impulse, stuck) = (
            &plant.links()[..n],
            &self.impulse[..n],
            &mut self.stuck[..n],
        );
        for k in 0..n {
            stuck[k] = sticks(impulse[k], links[k].motor.coulomb * dt);
        }
    }

    /// [`CoulombFriction::solve`] but for the guess it leaves.
    #[inline(always)]
    fn find<L: Len>(
        &mut self,
        len: L,
        plant: &Robot,
        ws: &Workspace,
        qd: &[f64],
        qdd_0: &mut [f64],
        dt: f64,
    ) {
        let n = len.get();
        let mm = &ws.m.as_slice()[..n * n];
        let links = &plant.links()[..n];
        // Forces are impulses times 1 / dt (one division, not one per joint on the chain).
        let per_dt = 1.0 / dt;
        // (n known: stores, not a call.)
        self.force[..n].fill(0.0);
        if (0..n).all(|k| links[k].motor.coulomb == 0.0) {
            return;
        }
        // The common case at rest: every joint can stick, lambda = -M (qd + dt qdd_0).
        let mut all_stick = true;
        for k in 0..n {
            let mut lambda = 0.0;
            for j in 0..n {
                lambda -= mm[k + j * n] * (qd[j] + dt * qdd_0[j]);
            }
            self.impulse[k] = lambda;
            if lambda.abs() >= links[k].motor.coulomb * dt * (1.0 - TOLERANCE) {
                all_stick = false;
                break;
            }
        }
        if all_stick {
            // qdd_0 += M^-1 lambda / dt by one solve: the sweeps, and so M^-1, are not needed.
            for k in 0..n {
                self.force[k] = self.impulse[k] * per_dt;
            }
            self.column.copy_from_slice(&self.force);
            solve_last_mass_matrix(ws, &mut self.column);
            for k in 0..n {
                qdd_0[k] += self.column[k];
            }
            return;
        }
        if self.stick_as_before(len, plant, qd, qdd_0, ws, dt) {
            return;
        }
        for j in 0..n {
            self.column.fill(0.0);
            self.column[j] = 1.0;
            solve_last_mass_matrix(ws, &mut self.column);
            for i in 0..n {
                self.minv[(i, j)] = self.column[i];
            }
        }
        self.impulse.fill(0.0);
        self.sweep(plant, qd, qdd_0, dt);
        for k in 0..n {
            self.force[k] = self.impulse[k] * per_dt;
        }
        for k in 0..n {
            for j in 0..n {
                qdd_0[k] += self.minv[(k, j)] * self.force[j];
            }
        }
    }

    /// The common case in motion: the joints that stuck in the last step stick again and the
    /// others slip. With S those, K the rest (lambda_K = -Fc_K dt sign(w_K), w = qd + dt qdd_0
    /// the speeds without friction; 0 where Fc = 0) and delta = M^-1 lambda the speed change,
    /// delta_S = -w_S, M_KK delta_K = lambda_K - M_KS delta_S and lambda_S = M_SS delta_S +
    /// M_SK delta_K. When every |lambda_S| is inside its bound and every slipping joint keeps
    /// moving the way it was (against its impulse), that is the solution of the box-constrained
    /// problem the sweeps solve, which has only one (M^-1 is positive definite): one small solve
    /// instead of forming M^-1 and sweeping. Then `impulse`, `force` and `qdd_0` are as
    /// [`CoulombFriction::solve`] leaves them and true is returned; otherwise `force` and
    /// `qdd_0` are untouched.
    #[inline(always)]
    fn stick_as_before<L: Len>(
        &mut self,
        len: L,
        plant: &Robot,
        qd: &[f64],
        qdd_0: &mut [f64],
        ws: &Workspace,
        dt: f64,
    ) -> bool {
        let n = len.get();
        let links = &plant.links()[..n];
        let mm = &ws.m.as_slice()[..n * n];
        let per_dt = 1.0 / dt;
        let (qd, qdd_0) = (&qd[..n], &mut qdd_0[..n]);
        let (w, delta) = (&mut self.column[..n], &mut self.delta[..n]);
        let (impulse, stuck) = (&mut self.impulse[..n], &self.stuck[..n]);
        let mut local_free = len.array(0usize);
        let free = if local_free.as_ref().len() == n {
            local_free.as_mut()
        } else {
            &mut self.free[..n]
        };
        let mut m = 0;
        for k in 0..n {
            w[k] = qd[k] + dt * qdd_0[k];
            let bound = links[k].motor.coulomb * dt;
            if stuck[k] {
                delta[k] = -w[k];
                continue;
            }
            impulse[k] = if bound == 0.0 {
                0.0
            } else if w[k] > 0.0 {
                -bound
            } else if w[k] < 0.0 {
                bound
            } else {
                return false;
            };
            free[m] = k;
            m += 1;
        }
        // M_KK delta_K = lambda_K - M_KS delta_S.
        let free = &free[..m];
        let rhs = &mut self.rhs[..m];
        for (r, &k) in free.iter().enumerate() {
            let mut s = impulse[k];
            for j in 0..n {
                if stuck[j] {
                    s -= mm[k + j * n] * delta[j];
                }
            }
            rhs[r] = s;
        }
        if !solve_free_block(len, ws, mm, free, &mut self.minv, rhs) {
            return false;
        }
        for (r, &k) in free.iter().enumerate() {
            delta[k] = rhs[r];
            let (before, after) = (w[k], w[k] + rhs[r]);
            // A slipping joint still moving the way it was, by a margin.
            if impulse[k] != 0.0
                && (after * before <= 0.0 || after.abs() <= TOLERANCE * before.abs())
            {
                return false;
            }
        }
        for k in 0..n {
            if !stuck[k] {
                continue;
            }
            let mut lambda = 0.0;
            for j in 0..n {
                lambda += mm[k + j * n] * delta[j];
            }
            if lambda.abs() >= links[k].motor.coulomb * dt * (1.0 - TOLERANCE) {
                return false;
            }
            impulse[k] = lambda;
        }
        let force = &mut self.force[..n];
        for k in 0..n {
            force[k] = impulse[k] * per_dt;
            qdd_0[k] += delta[k] * per_dt;
        }
        true
    }

    /// Projected Gauss-Seidel sweeps until no impulse changes by more than [`TOLERANCE`] of
    /// its bound.
    fn sweep(&mut self, plant: &Robot, qd: &[f64], qdd_0: &[f64], dt: f64) {
        let n = plant.dof();
        let links = plant.links();
        for _ in 0..SWEEPS {
            let mut change: f64 = 0.0;
            for k in 0..n {
                let bound = links[k].motor.coulomb * dt;
                if bound == 0.0 {
                    continue;
                }
                let mut v = qd[k] + dt * qdd_0[k];
                for j in 0..n {
                    v += self.minv[(k, j)] * self.impulse[j];
                }
                let updated = (self.impulse[k] - v / self.minv[(k, k)]).clamp(-bound, bound);
                change = change.max((updated - self.impulse[k]).abs() / bound);
                self.impulse[k] = updated;
            }
            if change < TOLERANCE {
                break;
            }
        }
    }

    /// A joint that friction stopped ends the step at rest, its position on the trapezoid of
    /// its start and end speeds (the round-off of the coupled stages would otherwise creep).
    /// The joints are those [`CoulombFriction::solve`] found stuck for this step.
    /// For n = `len` joints.
    #[inline(always)]
    pub(super) fn settle_stuck_joints<L: Len>(
        &self,
        len: L,
        dt: f64,
        (start_q, start_v): (&[f64], &[f64]),
        q: &mut [f64],
        qd: &mut [f64],
    ) {
        let n = len.get();
        let stuck = &self.stuck[..n];
        let (start_q, start_v, q, qd) = (&start_q[..n], &start_v[..n], &mut q[..n], &mut qd[..n]);
        for k in 0..n {
            if stuck[k] {
                qd[k] = 0.0;
                q[k] = start_q[k] + 0.5 * dt * start_v[k];
            }
        }
    }
}

/// Solves M_KK x = `rhs` in place for the joints K = `free` (ascending), M in `mm` and its
/// factor in `ws`; false when M_KK is not positive definite. Where K is the first m joints (the
/// lab's case: the pen's joint, the last, stuck while the arm slips) the leading block of the
/// step's factor is M_KK's own factor, the same bits as factoring it anew; otherwise M_KK is
/// packed into `scratch` and factored.
#[inline(always)]
fn solve_free_block<L: Len>(
    len: L,
    ws: &Workspace,
    mm: &[f64],
    free: &[usize],
    scratch: &mut DMatrix<f64>,
    rhs: &mut [f64],
) -> bool {
    let m = free.len();
    if m == 0 {
        return true;
    }
    if free[m - 1] == m - 1 {
        solve_last_leading_block(len, ws, rhs);
        return true;
    }
    // Otherwise M_KK packed into the scratch matrix and factored.
    let n = len.get();
    let a = &mut scratch.as_mut_slice()[..m * m];
    for (r, &k) in free.iter().enumerate() {
        for (c, &j) in free.iter().enumerate() {
            a[r + c * m] = mm[k + j * n];
        }
    }
    solve_spd(a, rhs)
}

/// Whether a joint with the friction bound `bound` (Fc dt) and the step's `impulse` sticks: the
/// impulse is inside its bound.
fn sticks(impulse: f64, bound: f64) -> bool {
    bound > 0.0 && impulse.abs() < bound * (1.0 - TOLERANCE)
}

#[cfg(test)]
#[path = "friction_tests.rs"]
mod tests;
