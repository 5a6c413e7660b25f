//! Timing of the task paths: quintic time scaling, straight lines, circles and polylines.

use core::f64::consts::PI;

use super::TaskPath;
use crate::math::sin_cos;

/// Quintic time scaling s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its first two derivatives
/// with respect to time, for a move of `duration_s` started at `start_s`.
pub(super) fn quintic(t: f64, start_s: f64, duration_s: f64) -> (f64, f64, f64) {
    let tau = ((t - start_s) / duration_s).clamp(0.0, 1.0);
    if tau <= 0.0 || tau >= 1.0 {
        return (tau, 0.0, 0.0);
    }
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let s = 10.0 * t3 - 15.0 * t2 * t2 + 6.0 * t3 * t2;
    let ds = (30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2) / duration_s;
    let dds = (60.0 * tau - 180.0 * t2 + 120.0 * t3) / (duration_s * duration_s);
    (s, ds, dds)
}

pub(super) type Motion = ([f64; 3], [f64; 3], [f64; 3]);

fn line(from: [f64; 3], to: [f64; 3], (s, ds, dds): (f64, f64, f64)) -> Motion {
    let mut m = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for a in 0..3 {
        let d = to[a] - from[a];
        m.0[a] = from[a] + d * s;
        m.1[a] = d * ds;
        m.2[a] = d * dds;
    }
    m
}

pub(super) fn task_motion(path: &TaskPath, t: f64) -> Motion {
    match path {
        TaskPath::SetPoint(p) => (*p, [0.0; 3], [0.0; 3]),
        TaskPath::Quintic {
            from,
            to,
            start_s,
            duration_s,
        } => line(*from, *to, quintic(t, *start_s, *duration_s)),
        TaskPath::Circle {
            center,
            z,
            radius,
            period_s,
        } => {
            let w = 2.0 * PI / period_s;
            let (s, c) = sin_cos(w * t);
            (
                [center[0] + radius * c, center[1] + radius * s, *z],
                [-radius * w * s, radius * w * c, 0.0],
                [-radius * w * w * c, -radius * w * w * s, 0.0],
            )
        }
        TaskPath::Polyline { points, times, .. } => {
            // `Reference::task` builds n >= 2 points with n times; a hand-built path that is
            // shorter holds its first point (or the origin) instead of indexing past its end.
            let n = points.len().min(times.len());
            if n < 2 {
                return (
                    points.first().copied().unwrap_or([0.0; 3]),
                    [0.0; 3],
                    [0.0; 3],
                );
            }
            let seg = times[..n]
                .iter()
                .rposition(|&start| t >= start)
                .unwrap_or(0)
                .min(n - 2);
            let (t0, t1) = (times[seg], times[seg + 1]);
            line(points[seg], points[seg + 1], quintic(t, t0, t1 - t0))
        }
    }
}
