//! Joint and task rates of a reference sample, through the kinematics and the tool Jacobian.

use nalgebra::{Matrix3, Vector3};

use super::ReferenceSample;
use crate::model::{Robot, Workspace};

/// X = FK(q), Xd = J qd, Xdd = J qdd + Jdot qd for a joint-space reference.
pub(super) fn joint_to_task(model: &Robot, ws: &mut Workspace, out: &mut ReferenceSample) {
    let n = model.dof();
    crate::algorithm::forward_kinematics(model, ws, &out.q);
    let acc = crate::algorithm::tool_acceleration(model, ws, &out.qd, &out.qdd);
    crate::algorithm::jacobians(model, ws);
    let x = ws.tool_position();
    for a in 0..3 {
        out.x[a] = x[a];
        out.xd[a] = (0..n).map(|k| ws.jacobian[(a, k)] * out.qd[k]).sum();
        out.xdd[a] = acc[a];
    }
}

/// qd = J^-1 Xd and qdd = J^-1 (Xdd - Jdot qd) at q for a 3-joint task reference.
pub(super) fn task_to_joint_rates(model: &Robot, ws: &mut Workspace, out: &mut ReferenceSample) {
    crate::algorithm::forward_kinematics(model, ws, &out.q);
    crate::algorithm::jacobians(model, ws);
    let j: Matrix3<f64> = ws.jacobian.fixed_view::<3, 3>(0, 0).into_owned();
    // At a singular pose the rates are left at zero (the reference path avoids them).
    let inv = j.try_inverse().unwrap_or_else(Matrix3::zeros);
    let qd = inv * Vector3::from(out.xd);
    out.qd.copy_from_slice(qd.as_slice());
    out.qdd.fill(0.0);
    let jdot_qd = crate::algorithm::tool_acceleration(model, ws, &out.qd, &out.qdd);
    let qdd = inv * (Vector3::from(out.xdd) - jdot_qd);
    out.qdd.copy_from_slice(qdd.as_slice());
}
