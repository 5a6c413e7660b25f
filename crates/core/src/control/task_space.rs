//! Inverse dynamics with the outer loop in task space (seed section 5.5, eq. 45-46).

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{Matrix3, Vector3};

use super::computed_torque::inner_loop;
use super::{Command, CommandKind, ControlInput};
use crate::model::Robot;
use crate::model::Workspace;

/// Largest damping of the pseudo-inverse J^+ = J^T (J J^T + lambda^2 I)^-1, m.
pub const DLS_DAMPING_MAX_M: f64 = 0.05;
/// Below this smallest singular value of J (m) the damping turns on:
/// lambda^2 = lambda_max^2 (1 - (sigma_min / eps)^2), zero farther from the singularity, so
/// that aq stays bounded at a stretched or folded arm and is exact elsewhere.
pub const DLS_SINGULAR_M: f64 = 0.05;

/// aX = Xdd_d + Kp (X_d - X) + Kd (Xd_d - Xd) on the tool position, Kp = wn^2, Kd = 2 wn per
/// axis (eq. 45); aq = J^+ (aX - Jdot qd) with the damped pseudo-inverse (eq. 46); then the same
/// inner loop as [`super::ComputedTorque`].
#[derive(Debug, Clone)]
pub struct TaskSpace {
    /// Natural frequency per task axis (x, y, z), rad/s.
    pub wn: [f64; 3],
    /// aX of the last sample, m/s^2.
    pub ax: [f64; 3],
    /// aq of the last sample.
    pub aq: Vec<f64>,
    /// u of the last sample.
    pub u: Vec<f64>,
    zeros: Vec<f64>,
}

impl TaskSpace {
    /// A controller for an `n`-joint arm.
    pub fn new(wn: [f64; 3], n: usize) -> TaskSpace {
        TaskSpace {
            wn,
            ax: [0.0; 3],
            aq: vec![0.0; n],
            u: vec![0.0; n],
            zeros: vec![0.0; n],
        }
    }

    pub(crate) fn update(
        &mut self,
        model: &Robot,
        ws: &mut Workspace,
        input: &ControlInput,
        out: &mut Command,
    ) {
        let n = model.dof();
        crate::algorithm::forward_kinematics(model, ws, input.q);
        let jdot_qd = crate::algorithm::tool_acceleration(model, ws, input.qd, &self.zeros);
        crate::algorithm::jacobians(model, ws);
        let x = ws.tool_position();
        let column =
            |k: usize| -> Vector3<f64> { ws.jacobian.fixed_view::<3, 1>(0, k).into_owned() };
        let mut xd = Vector3::zeros();
        let mut jjt = Matrix3::zeros();
        for k in 0..n {
            let c = column(k);
            xd += c * input.qd[k];
            jjt += c * c.transpose();
        }
        let sigma_min2 = jjt.symmetric_eigenvalues().min().max(0.0);
        let ratio2 = sigma_min2 / (DLS_SINGULAR_M * DLS_SINGULAR_M);
        let lambda2 = if ratio2 < 1.0 {
            DLS_DAMPING_MAX_M * DLS_DAMPING_MAX_M * (1.0 - ratio2)
        } else {
            0.0
        };
        jjt += Matrix3::identity() * lambda2;
        let r = input.reference;
        let mut rhs = Vector3::zeros();
        for a in 0..3 {
            let (kp, kd) = (self.wn[a] * self.wn[a], 2.0 * self.wn[a]);
            self.ax[a] = r.xdd[a] + kp * (r.x[a] - x[a]) + kd * (r.xd[a] - xd[a]);
            rhs[a] = self.ax[a] - jdot_qd[a];
        }
        let y = jjt.try_inverse().unwrap_or_else(Matrix3::zeros) * rhs;
        for k in 0..n {
            self.aq[k] = column(k).dot(&y);
        }
        inner_loop(model, ws, input.q, input.qd, &self.aq, &mut self.u);
        out.kind = CommandKind::Torque;
        out.values.copy_from_slice(&self.u);
    }
}
