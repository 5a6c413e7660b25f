//! Float functions that work with and without std (the platform's libm when std is on, the
//! `libm` crate on bare metal).

#[cfg(feature = "std")]
mod imp {
    /// std's `sin_cos` is `(sin, cos)`, two argument reductions; on wasm32 (where std's `sin`
    /// and `cos` are the `libm` code anyway) the `libm` crate's `sincos` shares one: about
    /// 20-38 against 30-65 ns per pair in V8, the lab step 2-3 % faster (docs/performance.md, "The step in
    /// the browser, alone").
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
