//! Math beyond Rhai's float package: `atan2(y, x)`, and the common functions on INT too (a
//! script that writes `sqrt(2)` means `sqrt(2.0)`).

use rhai::{Engine, INT};

/// A named float function.
type Unary = (&'static str, fn(f64) -> f64);

/// Registers the extra math functions.
pub(crate) fn register(engine: &mut Engine) {
    engine
        .register_fn("atan2", |y: f64, x: f64| y.atan2(x))
        .register_fn("atan2", |y: INT, x: INT| (y as f64).atan2(x as f64))
        .register_fn("atan2", |y: f64, x: INT| y.atan2(x as f64))
        .register_fn("atan2", |y: INT, x: f64| (y as f64).atan2(x))
        .register_fn("sign", |x: f64| {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        })
        .register_fn("clamp", |x: f64, lo: f64, hi: f64| x.max(lo).min(hi));
    let unary: [Unary; 10] = [
        ("sin", f64::sin),
        ("cos", f64::cos),
        ("tan", f64::tan),
        ("asin", f64::asin),
        ("acos", f64::acos),
        ("atan", f64::atan),
        ("sqrt", f64::sqrt),
        ("exp", f64::exp),
        ("ln", f64::ln),
        ("to_radians", f64::to_radians),
    ];
    for (name, f) in unary {
        engine.register_fn(name, move |x: INT| f(x as f64));
    }
    engine.register_fn("to_degrees", |x: INT| (x as f64).to_degrees());
}
