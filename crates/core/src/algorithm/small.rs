//! 3-vector and 3x3 products written out, for the hot loops: straight-line code that sums in
//! the order nalgebra's own products do (left to right over the inner index), so results are
//! the same bits.

use nalgebra::{Matrix3, Vector3};

/// a x b.
#[inline(always)]
pub(crate) fn cross(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )
}

/// a . b.
#[inline(always)]
pub(crate) fn dot(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// m v.
#[inline(always)]
pub(crate) fn mat_vec(m: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        m[(0, 0)] * v[0] + m[(0, 1)] * v[1] + m[(0, 2)] * v[2],
        m[(1, 0)] * v[0] + m[(1, 1)] * v[1] + m[(1, 2)] * v[2],
        m[(2, 0)] * v[0] + m[(2, 1)] * v[1] + m[(2, 2)] * v[2],
    )
}

/// a b.
#[inline(always)]
pub(crate) fn mat_mul(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let e =
        |r: usize, c: usize| a[(r, 0)] * b[(0, c)] + a[(r, 1)] * b[(1, c)] + a[(r, 2)] * b[(2, c)];
    #[rustfmt::skip]
    let m = Matrix3::new(
        e(0, 0), e(0, 1), e(0, 2),
        e(1, 0), e(1, 1), e(1, 2),
        e(2, 0), e(2, 1), e(2, 2),
    );
    m
}

/// a b^T.
#[inline(always)]
pub(crate) fn mat_mul_transpose(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let e =
        |r: usize, c: usize| a[(r, 0)] * b[(c, 0)] + a[(r, 1)] * b[(c, 1)] + a[(r, 2)] * b[(c, 2)];
    #[rustfmt::skip]
    let m = Matrix3::new(
        e(0, 0), e(0, 1), e(0, 2),
        e(1, 0), e(1, 1), e(1, 2),
        e(2, 0), e(2, 1), e(2, 2),
    );
    m
}

/// A chain's number of joints, known at compile time ([`Fixed`]) or not ([`Dynamic`]): the
/// hot kernels are written once, generic over it, and [`with_len!`] instantiates them for small
/// chains (fully unrolled, no bounds checks) and for any other length.
pub(crate) trait Len: Copy {
    /// Per-joint storage on the stack: n values for a [`Fixed`] length, none for [`Dynamic`]
    /// (whose kernels use the workspace's buffers instead).
    type Array<T: Copy>: AsMut<[T]> + AsRef<[T]> + Copy;
    fn get(self) -> usize;
    /// An [`Len::Array`] filled with `v`.
    fn array<T: Copy>(self, v: T) -> Self::Array<T>;
}

/// A length known at compile time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fixed<const N: usize>;

impl<const N: usize> Len for Fixed<N> {
    type Array<T: Copy> = [T; N];
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
    #[inline(always)]
    fn array<T: Copy>(self, v: T) -> [T; N] {
        [v; N]
    }
}

/// A length known at run time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dynamic(pub(crate) usize);

impl Len for Dynamic {
    type Array<T: Copy> = [T; 0];
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
    #[inline(always)]
    fn array<T: Copy>(self, _: T) -> [T; 0] {
        []
    }
}

/// `with_len!(n, len => body)`: runs `body` with `len` a [`Fixed`] for n = 1..=6 and a
/// [`Dynamic`] otherwise; one source, so one code path for every chain.
macro_rules! with_len {
    ($n:expr, $len:ident => $body:expr) => {
        match $n {
            1 => {
                let $len = $crate::algorithm::small::Fixed::<1>;
                $body
            }
            2 => {
                let $len = $crate::algorithm::small::Fixed::<2>;
                $body
            }
            3 => {
                let $len = $crate::algorithm::small::Fixed::<3>;
                $body
            }
            4 => {
                let $len = $crate::algorithm::small::Fixed::<4>;
                $body
            }
            5 => {
                let $len = $crate::algorithm::small::Fixed::<5>;
                $body
            }
            6 => {
                let $len = $crate::algorithm::small::Fixed::<6>;
                $body
            }
            n => {
                let $len = $crate::algorithm::small::Dynamic(n);
                $body
            }
        }
    };
}
pub(crate) use with_len;
