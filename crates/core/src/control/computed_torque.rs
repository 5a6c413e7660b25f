//! Computed torque (inverse dynamics) control: the lab's two loops (seed eq. 25-29).

use alloc::vec;
use alloc::vec::Vec;

use super::{Command, CommandKind, ControlInput};
use crate::model::Robot;
use crate::model::Workspace;

/// Outer loop aq = qdd_d + K0 (q_d - q) + K1 (qd_d - qd), K0 = diag(wn^2), K1 = diag(2 wn)
/// (eq. 26, 28), written as aq = -K0 q - K1 qd + r with r = qdd_d + K0 q_d + K1 qd_d (eq. 27);
/// inner loop u = M(q) aq + C(q, qd) qd + B qd + phi(q) (eq. 29) from the controller's model.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    /// Natural frequency per joint, rad/s.
    pub wn: Vec<f64>,
    /// r of the last sample.
    pub r: Vec<f64>,
    /// aq of the last sample.
    pub aq: Vec<f64>,
    /// u of the last sample.
    pub u: Vec<f64>,
}

impl ComputedTorque {
    /// A controller with natural frequencies `wn` (rad/s), one per joint.
    pub fn new(wn: &[f64]) -> ComputedTorque {
        let n = wn.len();
        ComputedTorque {
            wn: wn.to_vec(),
            r: vec![0.0; n],
            aq: vec![0.0; n],
            u: vec![0.0; n],
        }
    }

    pub(crate) fn update(
        &mut self,
        model: &Robot,
        ws: &mut Workspace,
        input: &ControlInput,
        out: &mut Command,
    ) {
        let reference = input.reference;
        outer_loop(
            &self.wn,
            [&reference.q, &reference.qd, &reference.qdd],
            input.q,
            input.qd,
            &mut self.r,
            &mut self.aq,
        );
        inner_loop(model, ws, input.q, input.qd, &self.aq, &mut self.u);
        out.kind = CommandKind::Torque;
        out.values.copy_from_slice(&self.u);
    }
}

/// The outer loop (eq. 26-28): r = qdd_d + K0 q_d + K1 qd_d and aq = -K0 q - K1 qd + r with
/// K0 = diag(wn^2), K1 = diag(2 wn), for the reference `[q_d, qd_d, qdd_d]` and the measured
/// `q`, `qd`. Lands in `r` and `aq`.
///
/// # Panics
/// If a slice is shorter than `wn`.
pub fn outer_loop(
    wn: &[f64],
    [q_d, qd_d, qdd_d]: [&[f64]; 3],
    q: &[f64],
    qd: &[f64],
    r: &mut [f64],
    aq: &mut [f64],
) {
    for k in 0..wn.len() {
        let (k0, k1) = (wn[k] * wn[k], 2.0 * wn[k]);
        r[k] = qdd_d[k] + k0 * q_d[k] + k1 * qd_d[k];
        aq[k] = -k0 * q[k] - k1 * qd[k] + r[k];
    }
}

/// u = M(q) aq + C(q, qd) qd + B qd + phi(q); leaves M, C, B, phi of (q, qd) in `ws`.
pub(crate) fn inner_loop(
    model: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    aq: &[f64],
    u: &mut [f64],
) {
    crate::algorithm::all_terms(model, ws, q, qd);
    inner_loop_torque(ws, qd, aq, u);
}

/// The inner loop's u = M aq + C qd + B qd + phi from the matrices already in `ws`
/// ([`crate::algorithm::all_terms`] at the same state).
pub fn inner_loop_torque(ws: &Workspace, qd: &[f64], aq: &[f64], u: &mut [f64]) {
    let n = ws.dof();
    for k in 0..n {
        let mut s = ws.cqd[k] + ws.b[(k, k)] * qd[k] + ws.phi[k];
        for j in 0..n {
            s += ws.m[(k, j)] * aq[j];
        }
        u[k] = s;
    }
}
