//! Coulomb friction as a time-stepping stick-slip impulse, found by projected Gauss-Seidel at
//! the start of each physics step.

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::DMatrix;

use crate::algorithm::solve_last_mass_matrix;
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
}

impl CoulombFriction {
    pub(super) fn new(n: usize) -> CoulombFriction {
        CoulombFriction {
            minv: DMatrix::zeros(n, n),
            impulse: vec![0.0; n],
            column: vec![0.0; n],
            force: vec![0.0; n],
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
    /// When every joint can stick, M^-1 is not formed (one solve gives M^-1 lambda).
    pub(super) fn solve(
        &mut self,
        plant: &Robot,
        ws: &Workspace,
        qd: &[f64],
        qdd_0: &mut [f64],
        dt: f64,
    ) {
        let n = plant.dof();
        let links = plant.links();
        self.force.fill(0.0);
        if links.iter().all(|l| l.motor.coulomb == 0.0) {
            return;
        }
        // The common case at rest: every joint can stick, lambda = -M (qd + dt qdd_0).
        let mut all_stick = true;
        for k in 0..n {
            let mut lambda = 0.0;
            for j in 0..n {
                lambda -= ws.m[(k, j)] * (qd[j] + dt * qdd_0[j]);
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
                self.force[k] = self.impulse[k] / dt;
            }
            self.column.copy_from_slice(&self.force);
            solve_last_mass_matrix(ws, &mut self.column);
            for k in 0..n {
                qdd_0[k] += self.column[k];
            }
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
            self.force[k] = self.impulse[k] / dt;
        }
        for k in 0..n {
            for j in 0..n {
                qdd_0[k] += self.minv[(k, j)] * self.force[j];
            }
        }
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
    pub(super) fn settle_stuck_joints(
        &self,
        plant: &Robot,
        dt: f64,
        (start_q, start_v): (&[f64], &[f64]),
        q: &mut [f64],
        qd: &mut [f64],
    ) {
        for (k, link) in plant.links().iter().enumerate() {
            let bound = link.motor.coulomb * dt;
            if bound > 0.0 && self.impulse[k].abs() < bound * (1.0 - TOLERANCE) {
                qd[k] = 0.0;
                q[k] = start_q[k] + 0.5 * dt * start_v[k];
            }
        }
    }
}
