//! The sheet's editable values and their checks: a refused edit names the cell and says why,
//! and the last good value stays in force.

use alloc::format;
use alloc::string::{String, ToString};

use super::ids::{Cell, Joint};
use super::Lab;
use crate::algorithm::scara_ik::Elbow;
use crate::model::presets::{self, PlantOptions};

pub use crate::model::bounds::{PAYLOAD_MAX_KG, WN_MAX};
/// Largest accepted manual voltage magnitude, V (the supply clamps at 24 V anyway).
pub const VOLT_MAX: f64 = 100.0;
/// Largest accepted manual torque magnitude, N m or N.
pub const TORQUE_MAX: f64 = 100.0;
/// Largest DK angle magnitude, degrees (about 16 turns: within
/// [`crate::model::bounds::JOINT_ANGLE_MAX_RAD`]).
pub const DK_ANGLE_MAX_DEG: f64 = 5729.0;
/// Largest DK pen-joint magnitude, m (the table stops the pen at the end of its travel).
pub const DK_PEN_MAX_M: f64 = 0.2;
/// The control period cell's range, ms.
pub const CONTROL_PERIOD_MS: (f64, f64) = (1.0, 100.0);

/// A refused cell edit or button press: which control and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{cell}: {message}")]
pub struct CellError {
    /// The control's id on the page (e.g. `wn-2`, `ik-go`).
    pub cell: String,
    /// Why it was refused.
    pub message: String,
}

impl CellError {
    pub(super) fn new(id: &str, message: impl Into<String>) -> CellError {
        CellError {
            cell: String::from(id),
            message: message.into(),
        }
    }
}

/// The sheet's editable values (SI units inside; DK joints as the sheet shows them).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Cells {
    /// Set point X, Y, Z, m.
    pub setpoint: [f64; 3],
    /// Natural frequencies, rad/s.
    pub wn: [f64; 3],
    /// DK inputs: q1, q2 in degrees, q3 in m.
    pub dk: [f64; 3],
    /// IK inputs: x, y, z in m.
    pub ik: [f64; 3],
    /// Manual voltages, V.
    pub volt: [f64; 3],
    /// Manual torques, N m (N for the pen axis).
    pub torque: [f64; 3],
    /// Pen joint value of Up, m.
    pub pen_up: f64,
    /// Pen joint value of Down, m.
    pub pen_down: f64,
    /// Payload at the pen, kg.
    pub payload_kg: f64,
    /// Control period, ms.
    pub control_period_ms: f64,
    /// RotUp's angle for its SetRef, deg (0: horizontal, 90: vertical).
    pub rot_up_deg: f64,
}

impl Default for Cells {
    /// SimTwo's sheet defaults: the one place they are written (the page fills its inputs
    /// from here).
    fn default() -> Cells {
        Cells {
            setpoint: presets::LAB_SET_POINT,
            wn: [5.0; 3],
            dk: [50.0, -20.0, 0.12],
            ik: [0.6, 0.2, 0.0],
            volt: [20.0, 20.0, -30.0],
            torque: [20.0, 20.0, -30.0],
            pen_up: presets::PEN_UP_M,
            pen_down: presets::PEN_DOWN_M,
            payload_kg: 0.0,
            control_period_ms: 40.0,
            rot_up_deg: 0.0,
        }
    }
}

impl Cells {
    /// The value of one cell, in the unit the sheet shows.
    pub fn value(&self, cell: Cell) -> f64 {
        match cell {
            Cell::SetPoint(a) => self.setpoint[a.index()],
            Cell::Wn(j) => self.wn[j.index()],
            Cell::Dk(j) => self.dk[j.index()],
            Cell::Ik(a) => self.ik[a.index()],
            Cell::Volt(j) => self.volt[j.index()],
            Cell::Torque(j) => self.torque[j.index()],
            Cell::PenUp => self.pen_up,
            Cell::PenDown => self.pen_down,
            Cell::Payload => self.payload_kg,
            Cell::ControlPeriod => self.control_period_ms,
            Cell::RotUp => self.rot_up_deg,
        }
    }
}

fn parse(cell: Cell, text: &str) -> Result<f64, CellError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| CellError::new(cell.id(), format!("{:?} is not a number", text.trim())))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CellError::new(cell.id(), "must be a finite number"))
    }
}

impl Lab {
    /// Edits a cell with the text typed. Refused edits leave the old value in force.
    pub fn set_cell(&mut self, cell: Cell, text: &str) -> Result<(), CellError> {
        let v = parse(cell, text)?;
        let id = cell.id();
        let bad = |message: String| Err(CellError::new(id, message));
        match cell {
            Cell::SetPoint(a) => {
                let mut p = self.cells.setpoint;
                p[a.index()] = v;
                self.check_reachable(id, p)?;
                self.cells.setpoint = p;
            }
            Cell::Wn(j) => {
                if !(v > 0.0 && v <= WN_MAX) {
                    return bad(format!("wn must be in (0, {WN_MAX}] rad/s, got {v}"));
                }
                self.cells.wn[j.index()] = v;
            }
            Cell::Dk(Joint::J3) => {
                // SimTwo's own default (0.12 m) asks for more than the travel: the table
                // stops the pen at its end, so DK targets may reach past it, within reason.
                if !(-DK_PEN_MAX_M..=DK_PEN_MAX_M).contains(&v) {
                    return bad(format!(
                        "q3 must be within +-{DK_PEN_MAX_M} m (the pen travels [{}, {}] m), got {v}",
                        presets::PEN_TRAVEL.min,
                        presets::PEN_TRAVEL.max
                    ));
                }
                self.cells.dk[2] = v;
            }
            Cell::Dk(j) => {
                if v.abs() > DK_ANGLE_MAX_DEG {
                    return bad(format!(
                        "the angle must be within +-{DK_ANGLE_MAX_DEG} deg, got {v}"
                    ));
                }
                self.cells.dk[j.index()] = v;
            }
            Cell::Ik(a) => self.cells.ik[a.index()] = v,
            Cell::Volt(j) => {
                if v.abs() > VOLT_MAX {
                    return bad(format!("voltage must be within +-{VOLT_MAX} V, got {v}"));
                }
                self.cells.volt[j.index()] = v;
            }
            Cell::Torque(j) => {
                if v.abs() > TORQUE_MAX {
                    return bad(format!("torque must be within +-{TORQUE_MAX} N m, got {v}"));
                }
                self.cells.torque[j.index()] = v;
            }
            Cell::PenUp | Cell::PenDown => {
                let travel = presets::PEN_TRAVEL;
                if !(travel.min..=travel.max).contains(&v) {
                    return bad(format!(
                        "the pen joint must be within its travel [{}, {}] m, got {v}",
                        travel.min, travel.max
                    ));
                }
                if cell == Cell::PenUp {
                    self.cells.pen_up = v;
                } else {
                    self.cells.pen_down = v;
                }
            }
            Cell::Payload => {
                if !(0.0..=PAYLOAD_MAX_KG).contains(&v) {
                    return bad(format!(
                        "payload must be in [0, {PAYLOAD_MAX_KG}] kg, got {v}"
                    ));
                }
                let options = PlantOptions {
                    payload_kg: v,
                    ..self.plant_options
                };
                self.apply_plant(options)
                    .map_err(|e| CellError::new(id, e.to_string()))?;
                self.cells.payload_kg = v;
            }
            Cell::RotUp => {
                if !(0.0..=90.0).contains(&v) {
                    return bad(format!(
                        "RotUp must be within its travel [0, 90] deg, got {v}"
                    ));
                }
                self.cells.rot_up_deg = v;
            }
            Cell::ControlPeriod => {
                let (lo, hi) = CONTROL_PERIOD_MS;
                if !(lo..=hi).contains(&v) {
                    return bad(format!(
                        "control period must be in [{lo}, {hi}] ms, got {v}"
                    ));
                }
                self.session
                    .set_control_period(v / 1000.0)
                    .map_err(|e| CellError::new(id, e.to_string()))?;
                self.cells.control_period_ms = v;
            }
        }
        Ok(())
    }

    pub(super) fn check_reachable(&self, id: &str, p: [f64; 3]) -> Result<(), CellError> {
        self.scara
            .inverse(p[0], p[1], p[2], Elbow::Negative)
            .map(|_| ())
            .map_err(|e| {
                CellError::new(
                    id,
                    format!("set point ({}, {}, {}) m: {e}", p[0], p[1], p[2]),
                )
            })
    }
}
