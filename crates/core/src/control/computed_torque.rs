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

/// u = M(q) aq + C(q, qd) qd + B qd + phi(q) = (D aq + C qd + phi) + J aq + B qd: Newton-Euler
/// at qdd = aq ([`crate::algorithm::inverse_dynamics`]) and the motors' diagonal J and B, the
/// same u as the sheet's terms give ([`inner_loop_torque`] after
/// [`crate::algorithm::all_terms`]) up to rounding, without forming C or its Christoffel
/// symbols (the sheet's readouts compute those for themselves). Leaves D aq + C qd + phi in
/// `ws.tau`.
pub(crate) fn inner_loop(
    model: &Robot,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    aq: &[f64],
    u: &mut [f64],
) {
    crate::algorithm::inverse_dynamics_one_copy(model, ws, q, qd, aq);
    let n = model.dof();
    let (terms, tau) = (&model.motor_terms()[..n], &ws.tau.as_slice()[..n]);
    for (k, [j, b]) in terms.iter().enumerate() {
        u[k] = tau[k] + j * aq[k] + b * qd[k];
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::all_terms;
    use crate::model::{presets, Orientation};

    #[test]
    fn the_inner_loop_by_newton_euler_equals_the_sheets_terms() {
        // u by Newton-Euler at qdd = aq against u = M aq + C qd + B qd + phi from the
        // Christoffel symbols and the Jacobians (the lab's own way).
        for robot in [
            presets::scara(Orientation::Vertical),
            presets::scara(Orientation::Horizontal),
            presets::puma560(),
        ] {
            let n = robot.dof();
            let (mut fast, mut sheet) = (Workspace::new(&robot), Workspace::new(&robot));
            for s in 0..50 {
                let x = |k: usize, f: f64| ((s * n + k) as f64 * f).sin();
                let q: Vec<f64> = (0..n).map(|k| 1.5 * x(k, 0.71)).collect();
                let qd: Vec<f64> = (0..n).map(|k| 3.0 * x(k, 1.37)).collect();
                let aq: Vec<f64> = (0..n).map(|k| 20.0 * x(k, 0.53)).collect();
                let (mut u, mut expected) = (vec![0.0; n], vec![0.0; n]);
                inner_loop(&robot, &mut fast, &q, &qd, &aq, &mut u);
                all_terms(&robot, &mut sheet, &q, &qd);
                inner_loop_torque(&sheet, &qd, &aq, &mut expected);
                let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for k in 0..n {
                    assert!(
                        (u[k] - expected[k]).abs() <= 1e-12 * scale,
                        "joint {k} at {q:?}: {} against {}",
                        u[k],
                        expected[k]
                    );
                }
            }
        }
    }
}
