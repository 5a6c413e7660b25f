//! The mass matrix's square-root-free Cholesky factorisations, in place, for the forward
//! dynamics solve: L D L^T from the first joint, and U D U^T from the last (the step's later
//! RK4 stages, whose factor nothing reads again).

use super::error::DynamicsError;
use super::small::{with_len, Len};

/// Smallest pivot accepted, relative to its own diagonal entry: D_j / a_jj, the part of joint
/// j's inertia that the earlier joints' do not explain (1 for a joint independent of them, 0
/// for one that moves with them). Unlike a bound relative to the largest diagonal entry it
/// does not change when a joint's unit does (a slide's kg beside a turn's kg m^2, a light
/// wrist beside a heavy base), and it needs no pass over the diagonal first.
const PIVOT_RTOL: f64 = 1e-14;

/// Overwrites the column-major n x n `a` (n = `len`; only its lower triangle is read) with its
/// L D L^T factors: L unit lower triangular below the diagonal, 1 / D on the diagonal, and
/// L D (the scaled column, L_ij D_j) mirrored above it. No square roots, and one division per
/// pivot: each column's entries are products by its pivot's reciprocal, and the solve
/// multiplies by them too (a Cholesky L L^T puts a square root and a division per pivot on
/// the chain; dividing each entry puts n (n + 1) / 2 divisions in the factor and n more in each
/// solve).
#[inline(always)]
pub(super) fn cholesky_in_place_len<L: Len>(len: L, a: &mut [f64]) -> Result<(), DynamicsError> {
    let n = len.get();
    // Column-major: (i, j) at i + j n.
    let a = &mut a[..n * n];
    for j in 0..n {
        // D_j = a_jj - sum_k L_jk (L_jk D_k), with L_jk D_k at (k, j) above the diagonal.
        let a_jj = a[j + j * n];
        let mut diag = a_jj;
        for k in 0..j {
            diag -= a[j + k * n] * a[k + j * n];
        }
        let inv = reciprocal_pivot(diag, a_jj, j)?;
        a[j + j * n] = inv;
        for i in (j + 1)..n {
            // L_ij D_j = a_ij - sum_k L_ik (L_jk D_k).
            let mut s = a[i + j * n];
            for k in 0..j {
                s -= a[i + k * n] * a[k + j * n];
            }
            a[j + i * n] = s;
            a[i + j * n] = s * inv;
        }
    }
    Ok(())
}

/// 1 / D_j for the pivot D_j = `diag` of joint j (0-based) whose diagonal entry is `a_jj`, or
/// why there is none: one test on the way (a NaN fails it); with the earlier pivots positive
/// D_j <= a_jj, so an a_jj <= 0 fails it too.
#[inline(always)]
fn reciprocal_pivot(diag: f64, a_jj: f64, j: usize) -> Result<f64, DynamicsError> {
    if diag > PIVOT_RTOL * a_jj && diag < f64::INFINITY {
        Ok(1.0 / diag)
    } else if diag.is_finite() {
        Err(DynamicsError::SingularMassMatrix { joint: j + 1 })
    } else {
        Err(DynamicsError::NonFinite { joint: j + 1 })
    }
}

/// [`cholesky_in_place_len`] the other way round: M = U D U^T with U unit upper triangular,
/// from the last joint to the first (Featherstone's L^T D L). The composite rigid body
/// algorithm finds M's columns from the tip, the last joint's first: so each pivot can start
/// as soon as its column is there, while the algorithm still works on the ones nearer the
/// base, and only the first joint's pivot is left when D_00 arrives (from the first joint,
/// every pivot waits for D_00, the last entry found, and then for the pivot before it). The
/// same pivot test. Reads the upper triangle; leaves 1 / D on the diagonal, U above it and
/// U D mirrored below it.
#[inline(always)]
pub(super) fn udu_in_place_len<L: Len>(len: L, a: &mut [f64]) -> Result<(), DynamicsError> {
    let n = len.get();
    let a = &mut a[..n * n];
    for j in (0..n).rev() {
        // D_j = a_jj - sum_k U_jk (U_jk D_k), k > j, with U_jk D_k at (k, j) below the
        // diagonal; the sum first, a_jj last (the latest entry to arrive).
        let a_jj = a[j + j * n];
        let mut done = 0.0;
        for k in (j + 1)..n {
            done += a[j + k * n] * a[k + j * n];
        }
        let inv = reciprocal_pivot(a_jj - done, a_jj, j)?;
        a[j + j * n] = inv;
        for i in 0..j {
            // U_ij D_j = a_ij - sum_k U_ik (U_jk D_k), k > j.
            let mut done = 0.0;
            for k in (j + 1)..n {
                done += a[i + k * n] * a[k + j * n];
            }
            let s = a[i + j * n] - done;
            a[j + i * n] = s;
            a[i + j * n] = s * inv;
        }
    }
    Ok(())
}

/// Solves U D U^T x = b in place (b becomes x), the factors as [`udu_in_place_len`] leaves
/// them.
#[inline(always)]
pub(super) fn udu_solve_len<L: Len>(len: L, u: &[f64], b: &mut [f64]) {
    let n = len.get();
    let (u, b) = (&u[..n * n], &mut b[..n]);
    // U y = b from the last row: y_i = b_i - sum_k U_ik y_k, k > i.
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= u[i + k * n] * b[k];
        }
        b[i] = s;
    }
    for i in 0..n {
        b[i] *= u[i + i * n];
    }
    // U^T x = z from the first: x_i = z_i - sum_k U_ki x_k, k < i.
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= u[k + i * n] * b[k];
        }
        b[i] = s;
    }
}

/// Solves L D L^T x = b in place (b becomes x), the factors as [`cholesky_in_place_len`]
/// leaves them.
pub(super) fn cholesky_solve(l: &nalgebra::DMatrix<f64>, b: &mut [f64]) {
    with_len!(b.len(), len => cholesky_solve_len(len, l.as_slice(), b))
}

/// [`cholesky_solve`] with the column-major factors `l`, n = `len`: the whole matrix as its own
/// leading block.
#[inline(always)]
pub(super) fn cholesky_solve_len<L: Len>(len: L, l: &[f64], b: &mut [f64]) {
    cholesky_solve_leading_len(len, l, &mut b[..len.get()]);
}

/// Solves the leading m x m block of the factored n x n matrix (n = `len`, m = `b.len()` <= n)
/// in place (b becomes x), the factors as [`cholesky_in_place_len`] leaves them: an L D L^T
/// factor's leading block is the factor of the matrix's leading block (its entries are the same
/// operations on the same entries), so a system in the first m unknowns alone needs no factor
/// of its own. The same bits as [`solve_spd`] on that block.
#[inline(always)]
pub(super) fn cholesky_solve_leading_len<L: Len>(len: L, l: &[f64], b: &mut [f64]) {
    let (n, m) = (len.get(), b.len());
    let l = &l[..n * n];
    assert!(m <= n, "a block of {m} in a factor of {n}");
    // Forward: L y = b, row i of L is l[i + k n], k < i (unit diagonal).
    for i in 0..m {
        let mut s = b[i];
        for (k, bk) in b[..i].iter().enumerate() {
            s -= l[i + k * n] * bk;
        }
        b[i] = s;
    }
    // D z = y, by the reciprocals on the diagonal.
    for i in 0..m {
        b[i] *= l[i + i * n];
    }
    // Back: L^T x = z, column i of L below the diagonal is l[i n + k], k > i.
    for i in (0..m).rev() {
        let col = &l[i * n..i * n + m];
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::small::Fixed;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn both_factors_solve_as_nalgebras_cholesky_and_refuse_a_singular_matrix() {
        for n in 1..=7 {
            for s in 0..20 {
                // A = B B^T + n I / 10, from a deterministic B.
                let b = DMatrix::from_fn(n, n, |i, j| ((s * 31 + i * 7 + j * 3) as f64).sin());
                let a = &b * b.transpose() + DMatrix::identity(n, n) * (0.1 * n as f64);
                let rhs = DVector::from_fn(n, |i, _| ((s + i) as f64 * 0.37).cos());
                let want = a.clone().cholesky().expect("SPD").solve(&rhs);
                let mut factor = a.as_slice().to_vec();
                with_len!(n, len => cholesky_in_place_len(len, &mut factor)).expect("factor");
                let mut x = rhs.as_slice().to_vec();
                with_len!(n, len => cholesky_solve_len(len, &factor, &mut x));
                // And the other way round, from the last joint.
                let mut factor_udu = a.as_slice().to_vec();
                with_len!(n, len => udu_in_place_len(len, &mut factor_udu)).expect("factor");
                let mut x_udu = rhs.as_slice().to_vec();
                with_len!(n, len => udu_solve_len(len, &factor_udu, &mut x_udu));
                let scale = want.amax().max(1.0);
                for i in 0..n {
                    for (name, x) in [("L D L^T", &x), ("U D U^T", &x_udu)] {
                        assert!(
                            (x[i] - want[i]).abs() <= 1e-11 * scale,
                            "{name}, n {n}: {x:?} against {want}"
                        );
                    }
                }
                // Every leading block through the whole factor, bit for bit as its own.
                for m in 1..=n {
                    let block: alloc::vec::Vec<f64> =
                        (0..m * m).map(|e| a[(e % m, e / m)]).collect();
                    let (mut own, mut x_own) = (block, rhs.as_slice()[..m].to_vec());
                    assert!(solve_spd(&mut own, &mut x_own));
                    let mut x_lead = rhs.as_slice()[..m].to_vec();
                    with_len!(n, len => cholesky_solve_leading_len(len, &factor, &mut x_lead));
                    assert_eq!(x_lead, x_own, "n {n}, block {m}");
                }
                // The same through solve_spd, which leaves the factor in `a`.
                let (mut a2, mut x2) = (a.as_slice().to_vec(), rhs.as_slice().to_vec());
                assert!(solve_spd(&mut a2, &mut x2));
                assert_eq!(x2, x);
            }
            // Rank n - 1: refused at the last pivot, not divided by.
            let v = DVector::from_fn(n, |i, _| 1.0 + i as f64);
            let mut singular = (&v * v.transpose()).as_slice().to_vec();
            let got = with_len!(n, len => cholesky_in_place_len(len, &mut singular.clone()));
            // From the last joint: refused at the second pivot from the last.
            let got_udu = with_len!(n, len => udu_in_place_len(len, &mut singular));
            if n > 1 {
                assert!(
                    matches!(got, Err(DynamicsError::SingularMassMatrix { joint: 2 })),
                    "{got:?}"
                );
                assert!(
                    matches!(got_udu, Err(DynamicsError::SingularMassMatrix { joint }) if joint == n - 1),
                    "n {n}: {got_udu:?}"
                );
            }
        }
    }

    #[test]
    fn the_pivot_test_does_not_depend_on_the_joints_units_and_names_what_is_not_finite() {
        // Both factors: the nearly dependent pair (joints 1 and 2) is refused at the pair's
        // second pivot in each one's order, and a NaN or an infinity in the triangle each
        // reads is named at the first pivot it reaches.
        type Factor = fn(Fixed<3>, &mut [f64]) -> Result<(), DynamicsError>;
        // (name, factor, joint refused at, (entry, joint named) for a bad entry).
        type Case = (&'static str, Factor, usize, [(usize, usize); 5]);
        let factors: [Case; 2] = [
            (
                "L D L^T",
                cholesky_in_place_len::<Fixed<3>>,
                2,
                // Lower triangle: (i, j) at i + 3 j with i >= j.
                [(0, 1), (4, 2), (5, 3), (8, 3), (2, 3)],
            ),
            (
                "U D U^T",
                udu_in_place_len::<Fixed<3>>,
                1,
                // Upper triangle: i <= j.
                [(8, 3), (4, 2), (7, 2), (0, 1), (6, 1)],
            ),
        ];
        let m = [2.0, 0.3, 0.1, 0.3, 1.5, 0.2, 0.1, 0.2, 0.9];
        let near_singular = [1.0, 1.0, 0.0, 1.0, 1.0 + 1e-15, 0.0, 0.0, 0.0, 1.0];
        for (name, factor, refused_at, bad_entries) in factors {
            // Joints in very different units (S M S, S diagonal): accepted or refused alike,
            // and the factor's reciprocal pivots scale as 1 / s_j^2.
            let mut own = m;
            factor(Fixed::<3>, &mut own).expect("positive definite");
            for s in [[1.0, 1.0, 1.0], [1e-9, 1.0, 1e6], [1e8, 1e-7, 1.0]] {
                let scaled = |a: &[f64; 9]| -> [f64; 9] {
                    core::array::from_fn(|e| a[e] * s[e % 3] * s[e / 3])
                };
                let mut f = scaled(&m);
                factor(Fixed::<3>, &mut f).expect("positive definite in any units");
                for j in 0..3 {
                    let want = own[j * 4] / (s[j] * s[j]);
                    assert!(
                        (f[j * 4] - want).abs() <= 1e-12 * want.abs(),
                        "{name}, {s:?}: {f:?}"
                    );
                }
                let mut f = scaled(&near_singular);
                let got = factor(Fixed::<3>, &mut f);
                assert!(
                    matches!(got, Err(DynamicsError::SingularMassMatrix { joint }) if joint == refused_at),
                    "{name}, {s:?}: {got:?}"
                );
            }
            for (e, joint) in bad_entries {
                for bad in [f64::NAN, f64::INFINITY] {
                    let mut a = m;
                    a[e] = bad;
                    let got = factor(Fixed::<3>, &mut a);
                    assert!(
                        matches!(got, Err(DynamicsError::NonFinite { joint: j }) if j == joint),
                        "{name}, entry {e} = {bad}: {got:?}"
                    );
                }
            }
        }
    }
}
