//! Motor and gear terms of the joint model (seed section 4.1, eq. 23-24).

use crate::model::Robot;
use crate::model::Workspace;

/// M(q) = D(q) + J with J = diag(r_k^2 Jm_k), and B = diag(r_k^2 (Bm_k + Kb_k Km_k / R_k)).
///
/// Needs `ws.d` ([`crate::algorithm::crba`] or [`crate::algorithm::inertia_sum`]). Lands in `ws.m` and `ws.b`.
pub fn motor_terms(robot: &Robot, ws: &mut Workspace) {
    ws.m.copy_from(&ws.d);
    ws.b.fill(0.0);
    for (k, link) in robot.links().iter().enumerate() {
        ws.m[(k, k)] += link.motor.reflected_inertia();
        ws.b[(k, k)] = link.motor.damping();
    }
}
