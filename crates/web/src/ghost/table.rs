//! The ghost's metrics table (`#compare-metrics`) as text: one row per metric, the page's run
//! and the ghost's side by side, per joint in the sheet's units (deg, deg, mm for the errors).
//! The numbers' wording is the core's ([`idlab_core::sim::metrics_text`], as `idlab compare`
//! prints them). Pure, tested natively.

pub use idlab_core::sim::metrics_text::num;

use idlab_core::sim::metrics_text::{cells, ROWS};
use idlab_core::JointKind;

use crate::ghost::run::Compared;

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
    use crate::ghost::run::{Ghost, GhostController};
    use idlab_core::lab::{Button, Lab};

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
        let max_u: Vec<Option<f64>> = c.main.max_abs_u.iter().copied().map(Some).collect();
        assert_eq!(
            rows[4][1],
            idlab_core::sim::metrics_text::joint_values(&kinds, &max_u, false)
        );
    }
}
