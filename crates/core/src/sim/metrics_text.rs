//! [`Metrics`] as a lab report shows them: one row per metric, each number to about three
//! significant digits, per joint in the sheet's units (errors in deg for a revolute joint, mm
//! for a prismatic one). One wording for `idlab compare`'s table and the page's
//! `#compare-metrics`.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::model::JointKind;
use crate::sim::metrics::Metrics;

/// The rows' names, in the order of [`cells`].
pub const ROWS: [&str; 6] = [
    "final error",
    "RMS error",
    "max error",
    "settling (s)",
    "max |u|",
    "saturated (s)",
];

/// A number with about three significant digits: "-" for none (not finite), "0" below 1e-9
/// (round-off, e.g. the torque on a pen axis gravity does not load), scientific outside
/// [1e-3, 1e4).
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return String::from("-");
    }
    let a = x.abs();
    if a < 1e-9 {
        return String::from("0");
    }
    if !(1e-3..1e4).contains(&a) {
        return format!("{x:.1e}");
    }
    // Three significant digits: 2 - floor(log10 a) decimals, at least none.
    let decimals = [100.0, 10.0, 1.0, 0.1, 0.01]
        .iter()
        .position(|&p| a >= p)
        .unwrap_or(5);
    format!("{x:.decimals$}")
}

/// Per-joint values joined by ", ": when `error`, in deg (revolute) or mm (prismatic), else as
/// they are; `None` as "-".
pub fn joint_values(kinds: &[JointKind], values: &[Option<f64>], error: bool) -> String {
    kinds
        .iter()
        .zip(values)
        .map(|(kind, v)| match (v, kind, error) {
            (None, _, _) => String::from("-"),
            (Some(v), JointKind::Revolute, true) => num(v.to_degrees()),
            (Some(v), JointKind::Prismatic, true) => num(v * 1e3),
            (Some(v), _, false) => num(*v),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn some(values: &[f64]) -> Vec<Option<f64>> {
    values.iter().copied().map(Some).collect()
}

/// The run's cell of each of [`ROWS`].
pub fn cells(m: &Metrics, kinds: &[JointKind]) -> [String; 6] {
    [
        joint_values(kinds, &some(&m.final_error), true),
        joint_values(kinds, &some(&m.rms_error), true),
        joint_values(kinds, &some(&m.max_abs_error), true),
        joint_values(kinds, &m.settling_time_s, false),
        joint_values(kinds, &some(&m.max_abs_u), false),
        joint_values(kinds, &some(&m.saturated_s), false),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn three_significant_digits_at_every_decade() {
        let cases = [
            (1234.5, "1234"),
            (123.45, "123"),
            (12.345, "12.3"),
            (1.2345, "1.23"),
            (0.12345, "0.123"),
            (0.012345, "0.0123"),
            (0.0012345, "0.00123"),
            (100.0, "100"),
            (0.1, "0.100"),
            (-2.5, "-2.50"),
            (5e-4, "5.0e-4"),
            (2.5e5, "2.5e5"),
            (1e-12, "0"),
            (f64::NAN, "-"),
            (f64::INFINITY, "-"),
        ];
        for (x, want) in cases {
            assert_eq!(num(x), want, "{x}");
        }
    }

    #[test]
    fn the_decimals_follow_log10_across_each_decade() {
        // Against the formula it stands for: 2 - floor(log10 a) decimals.
        let mut a: f64 = 1e-3;
        while a < 1e4 {
            let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
            assert_eq!(num(a), format!("{a:.decimals$}"), "{a}");
            a *= 1.0137;
        }
    }

    #[test]
    fn errors_are_in_degrees_and_millimetres_the_rest_as_they_are() {
        let kinds = [JointKind::Revolute, JointKind::Prismatic];
        let v = [Some(core::f64::consts::PI), Some(0.0123)];
        assert_eq!(joint_values(&kinds, &v, true), "180, 12.3");
        assert_eq!(joint_values(&kinds, &v, false), "3.14, 0.0123");
        assert_eq!(joint_values(&kinds, &[None, Some(1.0)], false), "-, 1.00");
        let m = Metrics {
            final_error: vec![0.0, 0.001],
            rms_error: vec![1.0, 0.0],
            max_abs_error: vec![1.0, 0.0],
            settling_time_s: vec![Some(1.5), None],
            max_abs_u: vec![2.0, 3.0],
            saturated_s: vec![0.0, 0.25],
            path_rms_error_m: None,
            steps: 10,
        };
        let c = cells(&m, &kinds);
        assert_eq!(c.len(), ROWS.len());
        assert_eq!(c[0], "0, 1.00");
        assert_eq!(c[1], "57.3, 0");
        assert_eq!(c[3], "1.50, -");
        assert_eq!(c[5], "0, 0.250");
    }
}
