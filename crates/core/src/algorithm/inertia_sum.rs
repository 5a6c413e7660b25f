//! The inertia matrix by the textbook sum over links (seed eq. 14-15; Spong eq. 6.54).

use crate::model::Robot;
use crate::model::Workspace;

/// D(q) = sum_i m_i Jv_ci^T Jv_ci + Jw_ci^T R_i I_i R_i^T Jw_ci.
///
/// Needs [`crate::algorithm::forward_kinematics`] and [`crate::algorithm::jacobians`]. Lands in `ws.d`.
pub fn inertia_sum(robot: &Robot, ws: &mut Workspace) {
    let n = robot.dof();
    ws.d.fill(0.0);
    for (i, link) in robot.links().iter().enumerate() {
        let jv = &ws.jv[i * n..(i + 1) * n];
        let jw = &ws.jw[i * n..(i + 1) * n];
        let inertia = &ws.inertia_world[i];
        // Only columns 0..=i are non-zero.
        for a in 0..=i {
            let ia = inertia * jw[a];
            for b in a..=i {
                let v = link.mass * jv[a].dot(&jv[b]) + jw[b].dot(&ia);
                ws.d[(a, b)] += v;
                if a != b {
                    ws.d[(b, a)] += v;
                }
            }
        }
    }
}
