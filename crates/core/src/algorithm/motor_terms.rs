//! Motor and gear terms of the joint model (seed section 4.1, eq. 23-24).

use crate::model::Robot;
use crate::model::Workspace;

/// M(q) = D(q) + J with J = diag(r_k^2 Jm_k), and B = diag(r_k^2 (Bm_k + Kb_k Km_k / R_k)).
///
/// Needs `ws.d` ([`crate::algorithm::crba`] or [`crate::algorithm::inertia_sum`]). Lands in `ws.m` and `ws.b`.
pub fn motor_terms(robot: &Robot, ws: &mut Workspace) {
    let n = robot.dof();
    let m = &mut ws.m.as_mut_slice()[..n * n];
    let b = &mut ws.b.as_mut_slice()[..n * n];
    m.copy_from_slice(&ws.d.as_slice()[..n * n]);
    b.fill(0.0);
    for (k, link) in robot.links().iter().enumerate() {
        m[k + k * n] += link.motor.reflected_inertia();
        b[k + k * n] = link.motor.damping();
    }
}
