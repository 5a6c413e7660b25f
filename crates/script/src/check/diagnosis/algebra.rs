//! The few sums the diagnosis needs, in plain loops (smaller in the page than a matrix
//! library's generic code).

/// A vector of joint values (the diagnosis' few sums need no matrix library: plain loops
/// keep the page's code small).
pub(super) type V = Vec<f64>;

/// A square matrix, row by row.
#[derive(Debug, Clone)]
pub(super) struct Sq {
    pub(super) n: usize,
    pub(super) a: V,
}

impl Sq {
    pub(super) fn of(m: &nalgebra::DMatrix<f64>) -> Sq {
        let n = m.nrows();
        Sq {
            n,
            a: (0..n * n).map(|k| m[(k / n, k % n)]).collect(),
        }
    }

    pub(super) fn at(&self, i: usize, k: usize) -> f64 {
        self.a[i * self.n + k]
    }

    /// self x.
    pub(super) fn mul(&self, x: &[f64]) -> V {
        (0..self.n)
            .map(|i| (0..self.n).map(|k| self.at(i, k) * x[k]).sum())
            .collect()
    }

    /// self^T x.
    pub(super) fn tmul(&self, x: &[f64]) -> V {
        (0..self.n)
            .map(|i| (0..self.n).map(|k| self.at(k, i) * x[k]).sum())
            .collect()
    }

    pub(super) fn diagonal(&self) -> V {
        (0..self.n).map(|i| self.at(i, i)).collect()
    }

    /// x with self x = b, by Gaussian elimination with partial pivoting; None when singular.
    pub(super) fn solve(&self, b: &[f64]) -> Option<V> {
        let n = self.n;
        let mut a = self.a.clone();
        let mut x = b.to_vec();
        for col in 0..n {
            let pivot =
                (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
            let p = a[pivot * n + col].abs();
            if p.is_nan() || p <= 1e-300 {
                return None;
            }
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            x.swap(col, pivot);
            for row in col + 1..n {
                let f = a[row * n + col] / a[col * n + col];
                for k in col..n {
                    a[row * n + k] -= f * a[col * n + k];
                }
                x[row] -= f * x[col];
            }
        }
        for col in (0..n).rev() {
            let s: f64 = (col + 1..n).map(|k| a[col * n + k] * x[k]).sum();
            x[col] = (x[col] - s) / a[col * n + col];
        }
        Some(x)
    }
}

pub(super) fn add(a: &[f64], b: &[f64]) -> V {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

pub(super) fn sub(a: &[f64], b: &[f64]) -> V {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

pub(super) fn scale(k: f64, a: &[f64]) -> V {
    a.iter().map(|x| k * x).collect()
}
