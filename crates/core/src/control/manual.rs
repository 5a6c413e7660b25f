//! Manual voltages or torques (the sheet's [Set] buttons).

use alloc::vec::Vec;

use super::{Command, CommandKind};

/// A fixed command, held or as SimTwo's pulse: SimTwo zeroes the references before every
/// script cycle, so a [Set] lasts one control period.
#[derive(Debug, Clone)]
pub struct Manual {
    /// Voltage or torque.
    pub kind: CommandKind,
    /// One value per joint.
    pub values: Vec<f64>,
    /// True for a one-period pulse, false to hold.
    pub pulse: bool,
    fired: bool,
}

impl Manual {
    /// A held command.
    pub fn hold(kind: CommandKind, values: &[f64]) -> Manual {
        Manual {
            kind,
            values: values.to_vec(),
            pulse: false,
            fired: false,
        }
    }

    /// A one-period pulse, then zero.
    pub fn pulse(kind: CommandKind, values: &[f64]) -> Manual {
        Manual {
            pulse: true,
            ..Manual::hold(kind, values)
        }
    }

    pub(crate) fn update(&mut self, out: &mut Command) {
        out.kind = self.kind;
        if self.pulse && self.fired {
            out.values.fill(0.0);
        } else {
            out.values.copy_from_slice(&self.values);
        }
        self.fired = true;
    }
}
