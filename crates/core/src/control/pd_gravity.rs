//! PD control plus gravity compensation: u = Kp (q_d - q) + Kd (qd_d - qd) + B qd + phi(q).

use alloc::vec::Vec;

use super::{Command, CommandKind, ControlInput};
use crate::model::Robot;
use crate::model::Workspace;

/// PD on the joint error (torque units: N m/rad, N m s/rad) plus the model's B qd and phi(q).
///
/// B qd cancels the motors' back-EMF braking (B = 2.71 N m s on the SCARA, a hundred times
/// what joint 2's inertia needs for critical damping at 5 rad/s), so that the PD gains set the
/// response as they do on a bare mechanism; the inertia is not compensated, which is what sets
/// PD plus gravity apart from computed torque.
#[derive(Debug, Clone)]
pub struct PdGravity {
    /// Proportional gains.
    pub kp: Vec<f64>,
    /// Derivative gains.
    pub kd: Vec<f64>,
}

impl PdGravity {
    /// Gains that give each joint of the model, frozen at q0, the natural frequency wn_k with
    /// critical damping: Kp = M_kk(q0) wn^2, Kd = 2 M_kk(q0) wn.
    pub fn from_wn(model: &Robot, wn: &[f64], q0: &[f64]) -> PdGravity {
        let m = super::mass_diagonal_at(model, q0);
        PdGravity {
            kp: m.iter().zip(wn).map(|(m, w)| m * w * w).collect(),
            kd: m.iter().zip(wn).map(|(m, w)| 2.0 * m * w).collect(),
        }
    }

    pub(crate) fn update(
        &mut self,
        model: &Robot,
        ws: &mut Workspace,
        input: &ControlInput,
        out: &mut Command,
    ) {
        crate::algorithm::all_terms(model, ws, input.q, input.qd);
        out.kind = CommandKind::Torque;
        let r = input.reference;
        for k in 0..model.dof() {
            out.values[k] = self.kp[k] * (r.q[k] - input.q[k])
                + self.kd[k] * (r.qd[k] - input.qd[k])
                + ws.b[(k, k)] * input.qd[k]
                + ws.phi[k];
        }
    }
}
