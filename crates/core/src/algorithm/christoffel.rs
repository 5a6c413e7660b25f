//! Christoffel symbols of the first kind and the Coriolis matrix (seed eq. 19-22; Spong 6.3).

use super::small::{with_len, Len};
use nalgebra::{Matrix3, Vector3};

use super::small::{cross, dot, mat_vec};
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
    with_len!(robot.dof(), len => christoffel_len(len, robot, ws))
}

#[inline(always)]
fn christoffel_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let n = len.get();
    for m in ws.dd[..n].iter_mut() {
        m.as_mut_slice()[..n * n].fill(0.0);
    }
    for (i, link) in robot.links()[..n].iter().enumerate() {
        let base = i * n;
        let inertia: Matrix3<f64> = ws.inertia_world[i];
        let (jv, jw) = (&ws.jv[base..base + i + 1], &ws.jw[base..base + i + 1]);
        let iw = &mut ws.scratch_a[..=i];
        for b in 0..=i {
            iw[b] = mat_vec(&inertia, &jw[b]);
        }
        for k in 0..=i {
            let wk = jw[k];
            let (dv, dw) = (&mut ws.scratch_dv[..=i], &mut ws.scratch_dw[..=i]);
            let (wk_iw, wk_w) = (&mut ws.scratch_wk_iw[..=i], &mut ws.scratch_wk_w[..=i]);
            for a in 0..=i {
                (dv[a], dw[a]) = column_derivative(jv, jw, a, k);
                wk_iw[a] = cross(&wk, &iw[a]);
                wk_w[a] = cross(&wk, &jw[a]);
            }
            let ddk = &mut ws.dd[k].as_mut_slice()[..n * n];
            for a in 0..=i {
                let (va, wa, dva, dwa, iwa) = (jv[a], jw[a], dv[a], dw[a], iw[a]);
                for b in a..=i {
                    let (vb, dvb, dwb, iwb) = (jv[b], dv[b], dw[b], iw[b]);
                    // wa . ([wk]x RIR^T - RIR^T [wk]x) wb, RIR^T symmetric.
                    let d_inertia = dot(&wa, &wk_iw[b]) - dot(&iwa, &wk_w[b]);
                    let v = link.mass * (dot(&dva, &vb) + dot(&va, &dvb))
                        + dot(&dwa, &iwb)
                        + dot(&iwa, &dwb)
                        + d_inertia;
                    // Column-major: (a, b) at a + b n.
                    ddk[a + b * n] += v;
                    if a != b {
                        ddk[b + a * n] += v;
                    }
                }
            }
        }
    }
    let dd = &ws.dd[..n];
    let symbols = &mut ws.christoffel[..n * n * n];
    for i in 0..n {
        let ddi = &dd[i].as_slice()[..n * n];
        for j in 0..n {
            let ddj = &dd[j].as_slice()[..n * n];
            for k in 0..n {
                let ddk = &dd[k].as_slice()[..n * n];
                // dd_kj/dq_i + dd_ki/dq_j - dd_ij/dq_k, (r, c) at r + c n.
                symbols[(i * n + j) * n + k] =
                    0.5 * (ddi[k + j * n] + ddj[k + i * n] - ddk[i + j * n]);
            }
        }
    }
}

/// d/dq_k of column a of link i's (Jv, Jw) (the link's columns `jv`, `jw`).
#[inline(always)]
fn column_derivative(
    jv: &[Vector3<f64>],
    jw: &[Vector3<f64>],
    a: usize,
    k: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let wk = jw[k];
    let wa = jw[a];
    if k <= a {
        let dw = if k < a {
            cross(&wk, &wa)
        } else {
            Vector3::zeros()
        };
        (cross(&wk, &jv[a]), dw)
    } else {
        (cross(&wa, &jv[k]), Vector3::zeros())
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
    with_len!(n, len => coriolis_matrix_len(len, ws, qd))
}

#[inline(always)]
fn coriolis_matrix_len<L: Len>(len: L, ws: &mut Workspace, qd: &[f64]) {
    let n = len.get();
    let qd = &qd[..n];
    let (christoffel, c) = (
        &ws.christoffel[..n * n * n],
        &mut ws.c.as_mut_slice()[..n * n],
    );
    for k in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += christoffel[(i * n + j) * n + k] * qd[i];
            }
            c[k + j * n] = s;
        }
    }
}
