//! The ghost's metrics table (`#compare-metrics`) as text: one row per metric, the page's run
//! and the ghost's side by side, per joint in the sheet's units (deg, deg, mm for the errors).
//! Pure, tested natively.

use idlab_core::sim::metrics::Metrics;
use idlab_core::JointKind;

use crate::ghost::Compared;

/// A number with about three significant digits ("-" for none).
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
    let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// Per-joint values: errors in deg (revolute) or mm (prismatic) when `error`, else as they are.
fn joints(kinds: &[JointKind], values: &[Option<f64>], error: bool) -> String {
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

/// The metric rows' names, in order.
pub const ROWS: [&str; 6] = [
    "final error",
    "RMS error",
    "max error",
    "settling (s)",
    "max |u|",
    "saturated (s)",
];

fn cells(m: &Metrics, kinds: &[JointKind]) -> [String; 6] {
    [
        joints(kinds, &some(&m.final_error), true),
        joints(kinds, &some(&m.rms_error), true),
        joints(kinds, &some(&m.max_abs_error), true),
        joints(kinds, &m.settling_time_s, false),
        joints(kinds, &some(&m.max_abs_u), false),
        joints(kinds, &some(&m.saturated_s), false),
    ]
}

/// The table's rows: (metric, this run's cell, the ghost's cell).
pub fn rows(c: &Compared, kinds: &[JointKind]) -> Vec<[String; 3]> {
    let (main, ghost) = (cells(&c.main, kinds), cells(&c.ghost, kinds));
    ROWS.iter()
        .zip(main.into_iter().zip(ghost))
        .map(|(name, (a, b))| [name.to_string(), a, b])
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::ghost::{Ghost, GhostController};
    use idlab_core::lab::{Button, Lab};

    #[test]
    fn numbers_keep_three_significant_digits() {
        assert_eq!(num(1.23456), "1.23");
        assert_eq!(num(-0.0123456), "-0.0123");
        assert_eq!(num(123.456), "123");
        assert_eq!(num(2.5e-5), "2.5e-5");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "-");
    }

    #[test]
    fn the_rows_are_the_metrics_in_the_sheets_units() {
        let mut lab = Lab::new();
        lab.press(Button::IdToggle).unwrap();
        let mut ghost = Ghost::default();
        ghost.choose(Some(GhostController::Pid), &lab);
        lab.advance(1.0).unwrap();
        ghost.follow(&lab);
        let c = ghost.compared(&lab).unwrap();
        let kinds = [
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
        ];
        let rows = rows(&c, &kinds);
        assert_eq!(rows.len(), ROWS.len());
        let rms: Vec<f64> = rows[1][2].split(", ").map(|s| s.parse().unwrap()).collect();
        let want = [
            c.ghost.rms_error[0].to_degrees(),
            c.ghost.rms_error[1].to_degrees(),
            c.ghost.rms_error[2] * 1e3,
        ];
        for (got, want) in rms.iter().zip(want) {
            assert!(
                (got - want).abs() <= 0.005 * want.abs() + 1e-9,
                "{got} {want}"
            );
        }
        assert_eq!(rows[4][1], joints(&kinds, &some(&c.main.max_abs_u), false));
    }
}
