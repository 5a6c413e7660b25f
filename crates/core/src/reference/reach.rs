//! Reachability of a task path, checked before the run: every point, and points along each
//! straight segment, through the SCARA's IK.

use alloc::format;
use alloc::string::String;

use super::ReferenceError;
use crate::algorithm::scara_ik::{Elbow, Scara};
use crate::math::sqrt;

pub(super) fn check_point(
    scara: &Scara,
    what: String,
    p: [f64; 3],
    elbow: Elbow,
) -> Result<(), ReferenceError> {
    scara
        .inverse(p[0], p[1], p[2], elbow)
        .map(|_| ())
        .map_err(|source| ReferenceError::Unreachable {
            what,
            x_m: p[0],
            y_m: p[1],
            z_m: p[2],
            source,
        })
}

/// Points checked along each straight segment of a path.
pub(super) const SEGMENT_CHECKS: usize = 64;

pub(super) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
}

pub(super) fn check_segment(
    scara: &Scara,
    index: usize,
    a: [f64; 3],
    b: [f64; 3],
    elbow: Elbow,
) -> Result<(), ReferenceError> {
    for k in 0..=SEGMENT_CHECKS {
        let s = k as f64 / SEGMENT_CHECKS as f64;
        let p = [
            a[0] + s * (b[0] - a[0]),
            a[1] + s * (b[1] - a[1]),
            a[2] + s * (b[2] - a[2]),
        ];
        check_point(scara, format!("a point of segment {index}"), p, elbow)?;
    }
    Ok(())
}
