//! Float functions that work with and without std (the platform's libm when std is on, the
//! `libm` crate on bare metal).

#[cfg(feature = "std")]
mod imp {
    /// std's `sin_cos` is `(sin, cos)`: natively LLVM joins the pair into one `sincos` call,
    /// but wasm32 has no such call and pays two argument reductions; the `libm` crate's
    /// `sincos` shares one (38 against 65 ns per pair in V8, same results bit for bit).
    #[cfg(target_arch = "wasm32")]
    #[inline]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    #[cfg(not(target_arch = "wasm32"))]
    #[inline]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub(crate) fn round(x: f64) -> f64 {
        x.round()
    }
    #[inline]
    pub(crate) fn ceil(x: f64) -> f64 {
        x.ceil()
    }
}

#[cfg(not(feature = "std"))]
mod imp {
    #[inline]
    pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
        libm::sincos(x)
    }
    #[inline]
    pub(crate) fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    #[inline]
    pub(crate) fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    #[inline]
    pub(crate) fn round(x: f64) -> f64 {
        libm::round(x)
    }
    #[inline]
    pub(crate) fn ceil(x: f64) -> f64 {
        libm::ceil(x)
    }
}

pub(crate) use imp::{atan2, ceil, round, sin_cos, sqrt};
