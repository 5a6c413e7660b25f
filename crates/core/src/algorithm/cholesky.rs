//! Cholesky factorisation of the mass matrix, in place, for the forward dynamics solve.

use super::error::DynamicsError;
use crate::math::sqrt;

/// Smallest pivot accepted, relative to the largest diagonal entry.
const PIVOT_RTOL: f64 = 1e-14;

/// Overwrites the lower triangle of `a` with L, a = L L^T.
pub(super) fn cholesky_in_place(a: &mut nalgebra::DMatrix<f64>) -> Result<(), DynamicsError> {
    let n = a.nrows();
    let scale = (0..n).map(|k| a[(k, k)].abs()).fold(0.0, f64::max);
    for j in 0..n {
        let mut diag = a[(j, j)];
        for k in 0..j {
            diag -= a[(j, k)] * a[(j, k)];
        }
        if !diag.is_finite() || !scale.is_finite() {
            return Err(DynamicsError::NonFinite { joint: j + 1 });
        }
        if diag <= PIVOT_RTOL * scale {
            return Err(DynamicsError::SingularMassMatrix { joint: j + 1 });
        }
        let l = sqrt(diag);
        a[(j, j)] = l;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l;
        }
    }
    Ok(())
}

/// Solves L L^T x = b in place (b becomes x), L in the lower triangle.
pub(super) fn cholesky_solve(l: &nalgebra::DMatrix<f64>, b: &mut [f64]) {
    let n = b.len();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}
