//! Christoffel symbols of the first kind and the Coriolis matrix (seed eq. 19-22; Spong 6.3).

use nalgebra::{DVectorView, Matrix3, Vector3};

use crate::model::Robot;
use crate::model::Workspace;

/// Every c_ijk = 1/2 (dd_kj/dq_i + dd_ki/dq_j - dd_ij/dq_k) (eq. 20), from the exact partial
/// derivatives of D(q).
///
/// dD/dq_k differentiates the textbook sum (eq. 14) with the Jacobian derivatives of a serial
/// chain: for link i and columns a, k <= i, dJv_a/dq_k = Jw_k x Jv_a when k <= a and Jw_a x Jv_k
/// when k > a; dJw_a/dq_k = Jw_k x Jw_a when k < a, else 0; d(R I R^T)/dq_k = [Jw_k]x RIR^T -
/// RIR^T [Jw_k]x. Needs [`crate::algorithm::forward_kinematics`] and [`crate::algorithm::jacobians`]. Lands in
/// `ws.dd` and `ws.christoffel`.
pub fn christoffel(robot: &Robot, ws: &mut Workspace) {
    let n = robot.dof();
    for m in ws.dd.iter_mut() {
        m.fill(0.0);
    }
    for (i, link) in robot.links().iter().enumerate() {
        let base = i * n;
        let inertia: Matrix3<f64> = ws.inertia_world[i];
        for b in 0..=i {
            ws.scratch_a[b] = inertia * ws.jw[base + b];
        }
        for k in 0..=i {
            let wk = ws.jw[base + k];
            for a in 0..=i {
                let (dv, dw) = column_derivative(ws, base, a, k);
                ws.scratch_dv[a] = dv;
                ws.scratch_dw[a] = dw;
            }
            for a in 0..=i {
                let (va, wa, dva, dwa) = (
                    ws.jv[base + a],
                    ws.jw[base + a],
                    ws.scratch_dv[a],
                    ws.scratch_dw[a],
                );
                let iwa = ws.scratch_a[a];
                for b in a..=i {
                    let (vb, wb, dvb, dwb) = (
                        ws.jv[base + b],
                        ws.jw[base + b],
                        ws.scratch_dv[b],
                        ws.scratch_dw[b],
                    );
                    let iwb = ws.scratch_a[b];
                    // wa . ([wk]x RIR^T - RIR^T [wk]x) wb, RIR^T symmetric.
                    let d_inertia = wa.dot(&wk.cross(&iwb)) - iwa.dot(&wk.cross(&wb));
                    let v = link.mass * (dva.dot(&vb) + va.dot(&dvb))
                        + dwa.dot(&iwb)
                        + iwa.dot(&dwb)
                        + d_inertia;
                    ws.dd[k][(a, b)] += v;
                    if a != b {
                        ws.dd[k][(b, a)] += v;
                    }
                }
            }
        }
    }
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                ws.christoffel[(i * n + j) * n + k] =
                    0.5 * (ws.dd[i][(k, j)] + ws.dd[j][(k, i)] - ws.dd[k][(i, j)]);
            }
        }
    }
}

/// d/dq_k of column a of link i's (Jv, Jw), `base` = i * n.
#[inline]
fn column_derivative(
    ws: &Workspace,
    base: usize,
    a: usize,
    k: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let wk = ws.jw[base + k];
    let wa = ws.jw[base + a];
    if k <= a {
        let dw = if k < a {
            wk.cross(&wa)
        } else {
            Vector3::zeros()
        };
        (wk.cross(&ws.jv[base + a]), dw)
    } else {
        (wa.cross(&ws.jv[base + k]), Vector3::zeros())
    }
}

/// C(q, qd) with C_kj = sum_i c_ijk qd_i (eq. 22).
///
/// Needs [`christoffel`] at the same q. Lands in `ws.c`.
///
/// # Panics
/// If `qd.len()` differs from the workspace's number of joints.
pub fn coriolis_matrix(ws: &mut Workspace, qd: &[f64]) {
    let n = ws.dof();
    assert_eq!(qd.len(), n, "qd has {} values for {} joints", qd.len(), n);
    let qd = DVectorView::from_slice(qd, n);
    for k in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += ws.christoffel[(i * n + j) * n + k] * qd[i];
            }
            ws.c[(k, j)] = s;
        }
    }
}
