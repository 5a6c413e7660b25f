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
    // Forward: L y = b, row i of L is l[i + k n], k < i.
    for i in 0..n {
        let mut s = b[i];
        for (k, bk) in b[..i].iter().enumerate() {
            s -= l[i + k * n] * bk;
        }
        b[i] = s / l[i + i * n];
    }
    // Back: L^T x = y, column i of L below the diagonal is l[i n + k], k > i.
    for i in (0..n).rev() {
        let col = &l[i * n..(i + 1) * n];
        let (head, tail) = b.split_at_mut(i + 1);
        let mut s = head[i];
        for (lk, bk) in col[i + 1..].iter().zip(tail.iter()) {
            s -= lk * bk;
        }
        head[i] = s / col[i];
    }
}
