//! Putting a lab back as a front end saved it (the page's links): the whole set point at once,
//! checked as the typed cells are, and the RotUp hinge standing at rest at any angle of its
//! travel. Everything else a saved lab holds goes through the sheet's own calls (cells,
//! switches, buttons), so that a saved value is refused exactly as a typed one.

use super::ids::{Axis, Cell};
use super::rot_up::rot_up_hinge;
use super::{CellError, Lab};
use crate::sim::TurningBase;

impl Lab {
    /// The set point cells (12..14, 9) all at once: refused, with the cell's message, when the
    /// point is out of reach or not finite; the last good point stays. Typing the three cells
    /// one by one can pass through an unreachable point; a saved point must not.
    pub fn set_setpoint(&mut self, point: [f64; 3]) -> Result<(), CellError> {
        let id = Cell::SetPoint(Axis::X).id();
        if point.iter().any(|v| !v.is_finite()) {
            return Err(CellError::new(id, "must be a finite number"));
        }
        self.check_reachable(id, point)?;
        self.cells.setpoint = point;
        Ok(())
    }

    /// Stands the plant at rest on RotUp at `deg` (its reference too) and writes the RotUp
    /// cell, as if the hinge had long settled there; refused, with the RotUp cell's message,
    /// outside the hinge's travel [0, 90] deg.
    pub fn stand_at_rot_up(&mut self, deg: f64) -> Result<(), CellError> {
        if !(deg.is_finite() && (0.0..=90.0).contains(&deg)) {
            return Err(CellError::new(
                Cell::RotUp.id(),
                alloc::format!("RotUp must be within its travel [0, 90] deg, got {deg}"),
            ));
        }
        let g = self.session.plant().gravity().norm();
        let base = TurningBase::new(rot_up_hinge(g), self.session.plant(), deg.to_radians())
            .map_err(|e| {
                CellError::new(Cell::RotUp.id(), alloc::string::ToString::to_string(&e))
            })?;
        self.session.set_turning_base(Some(base));
        self.cells.rot_up_deg = deg;
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_whole_set_point_is_taken_or_refused_at_once() {
        let mut lab = Lab::new();
        // From the default (0.6, 0.4, 0) to (-0.3, -0.5, 0): through (-0.3, 0.4, 0) one cell at
        // a time would be fine, but a point out of reach is refused whole.
        lab.set_setpoint([-0.3, -0.5, 0.0]).unwrap();
        assert_eq!(lab.cells().setpoint, [-0.3, -0.5, 0.0]);
        let e = lab.set_setpoint([3.0, 0.0, 0.0]).unwrap_err();
        assert_eq!(e.cell, "setpoint-x");
        assert!(e.message.contains("set point (3, 0, 0) m"), "{e}");
        assert_eq!(lab.cells().setpoint, [-0.3, -0.5, 0.0]);
        assert!(lab.set_setpoint([f64::NAN, 0.0, 0.0]).is_err());
    }

    #[test]
    fn rot_up_stands_at_rest_at_any_angle_of_its_travel() {
        let mut lab = Lab::new();
        lab.stand_at_rot_up(30.0).unwrap();
        assert!((lab.rot_up_rad() - 30f64.to_radians()).abs() < 1e-12);
        assert!((lab.rot_up_reference_rad() - 30f64.to_radians()).abs() < 1e-12);
        assert_eq!(lab.cells().rot_up_deg, 30.0);
        // At rest there: held by its PID, it hardly moves in a second.
        lab.advance(1.0).unwrap();
        assert!(
            (lab.rot_up_rad() - 30f64.to_radians()).abs() < 0.01,
            "{}",
            lab.rot_up_rad()
        );
        let e = lab.stand_at_rot_up(91.0).unwrap_err();
        assert_eq!(e.cell, "rotup");
        assert_eq!(lab.cells().rot_up_deg, 30.0);
    }
}
