//! The mass matrix's L D L^T factorisation (a square-root-free Cholesky), in place, for the
//! forward dynamics solve.

use super::error::DynamicsError;
use super::small::{with_len, Len};

/// Smallest pivot accepted, relative to the largest diagonal entry.
const PIVOT_RTOL: f64 = 1e-14;

/// Overwrites the lower triangle of the column-major n x n `a` (n = `len`) with its
/// L D L^T factors: L unit lower triangular below the diagonal, D on the diagonal. No square
/// roots, and the solve's divisions by D are independent of each other (a Cholesky L L^T
/// puts a square root and a division per pivot on the chain).
#[inline(always)]
pub(super) fn cholesky_in_place_len<L: Len>(len: L, a: &mut [f64]) -> Result<(), DynamicsError> {
    let n = len.get();
    // Column-major: (i, j) at i + j n.
    let a = &mut a[..n * n];
    // The largest |a_kk| by comparisons (as f64::max, a NaN passed over), not f64::max's
    // library call on wasm32.
    let scale = (0..n)
        .map(|k| a[k + k * n].abs())
        .fold(0.0, |m, x| if x > m { x } else { m });
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let col_j = &mut rest[..n];
        // L_jk D_k for the columns k < j done.
        let mut diag = col_j[j];
        for k in 0..j {
            let l_jk = done[j + k * n];
            diag -= l_jk * l_jk * done[k + k * n];
        }
        if !diag.is_finite() || !scale.is_finite() {
            return Err(DynamicsError::NonFinite { joint: j + 1 });
        }
        if diag <= PIVOT_RTOL * scale {
            return Err(DynamicsError::SingularMassMatrix { joint: j + 1 });
        }
        col_j[j] = diag;
        for i in (j + 1)..n {
            let mut s = col_j[i];
            for k in 0..j {
                s -= done[i + k * n] * done[j + k * n] * done[k + k * n];
            }
            col_j[i] = s / diag;
        }
    }
    Ok(())
}

/// Solves L D L^T x = b in place (b becomes x), the factors as [`cholesky_in_place_len`]
/// leaves them.
pub(super) fn cholesky_solve(l: &nalgebra::DMatrix<f64>, b: &mut [f64]) {
    with_len!(b.len(), len => cholesky_solve_len(len, l.as_slice(), b))
}

/// [`cholesky_solve`] with the column-major factors `l`, n = `len`.
#[inline(always)]
pub(super) fn cholesky_solve_len<L: Len>(len: L, l: &[f64], b: &mut [f64]) {
    let n = len.get();
    let (l, b) = (&l[..n * n], &mut b[..n]);
    // Forward: L y = b, row i of L is l[i + k n], k < i (unit diagonal).
    for i in 0..n {
        let mut s = b[i];
        for (k, bk) in b[..i].iter().enumerate() {
            s -= l[i + k * n] * bk;
        }
        b[i] = s;
    }
    // D z = y.
    for i in 0..n {
        b[i] /= l[i + i * n];
    }
    // Back: L^T x = z, column i of L below the diagonal is l[i n + k], k > i.
    for i in (0..n).rev() {
        let col = &l[i * n..(i + 1) * n];
        let (head, tail) = b.split_at_mut(i + 1);
        let mut s = head[i];
        for (lk, bk) in col[i + 1..].iter().zip(tail.iter()) {
            s -= lk * bk;
        }
        head[i] = s;
    }
}

/// Solves the symmetric positive definite m x m system a x = b in place (b becomes x, a its
/// factor), a column-major; false (b then unspecified) when a is not positive definite.
pub(crate) fn solve_spd(a: &mut [f64], b: &mut [f64]) -> bool {
    with_len!(b.len(), len => {
        let m = len.get();
        if cholesky_in_place_len(len, &mut a[..m * m]).is_err() {
            return false;
        }
        cholesky_solve_len(len, a, b);
        true
    })
}
