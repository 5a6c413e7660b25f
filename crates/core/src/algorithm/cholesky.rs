//! Cholesky factorisation of the mass matrix, in place, for the forward dynamics solve.

use super::error::DynamicsError;
use crate::math::sqrt;

/// Smallest pivot accepted, relative to the largest diagonal entry.
const PIVOT_RTOL: f64 = 1e-14;

/// Overwrites the lower triangle of `a` with L, a = L L^T.
pub(super) fn cholesky_in_place(a: &mut nalgebra::DMatrix<f64>) -> Result<(), DynamicsError> {
    let n = a.nrows();
    // Column-major: (i, j) at i + j n.
    let a = &mut a.as_mut_slice()[..n * n];
    let scale = (0..n).map(|k| a[k + k * n].abs()).fold(0.0, f64::max);
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let col_j = &mut rest[..n];
        let mut diag = col_j[j];
        for k in 0..j {
            let l_jk = done[j + k * n];
            diag -= l_jk * l_jk;
        }
        if diag.is_nan() || diag <= PIVOT_RTOL * scale {
            return Err(DynamicsError::SingularMassMatrix { joint: j + 1 });
        }
        let l = sqrt(diag);
        col_j[j] = l;
        for i in (j + 1)..n {
            let mut s = col_j[i];
            for k in 0..j {
                s -= done[i + k * n] * done[j + k * n];
            }
            col_j[i] = s / l;
        }
    }
    Ok(())
}

/// Solves L L^T x = b in place (b becomes x), L in the lower triangle.
pub(super) fn cholesky_solve(l: &nalgebra::DMatrix<f64>, b: &mut [f64]) {
    let n = b.len();
    let l = &l.as_slice()[..n * n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i + k * n] * b[k];
        }
        b[i] = s / l[i + i * n];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        let col_i = &l[i * n..(i + 1) * n];
        for k in (i + 1)..n {
            s -= col_i[k] * b[k];
        }
        b[i] = s / col_i[i];
    }
}
