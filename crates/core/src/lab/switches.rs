//! The sheet's switches and the plant's settings: Vertical (the controller's phi only), gravity
//! only, the plant's friction, the joint PIDs' setting.

use super::{Lab, LabError};
use crate::control::{Derivative, Pid, PidGains, SIMTWO_KP};
use crate::model::presets::{self, Orientation, PlantOptions};
use crate::model::Robot;

use super::ids::Switch;

/// The joint PIDs of the lab: the scene's as the lab ran them, or idlab's option.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PidSetting {
    /// The scene's Kp (3, 4, 5) and Kd (25, 50, 1) with SimTwo's per-sample derivative.
    #[default]
    Simtwo,
    /// The scene's Kp, the textbook derivative and idlab's critically damped Kd.
    CriticallyDamped,
}

impl PidSetting {
    /// The gains and derivative form of this setting for `model` at q = 0.
    pub fn pid(self, model: &Robot) -> Pid {
        match self {
            PidSetting::Simtwo => Pid::new(PidGains::simtwo()),
            PidSetting::CriticallyDamped => {
                let mut pid = Pid::new(PidGains::critically_damped(model, &SIMTWO_KP, &[0.0; 3]));
                pid.derivative = Derivative::Textbook;
                pid
            }
        }
    }
}

impl Lab {
    /// Sets a switch of the sheet.
    pub fn set_switch(&mut self, switch: Switch, on: bool) -> Result<(), LabError> {
        match switch {
            Switch::Vertical => self.set_vertical(on),
            Switch::GravityOnly => {
                self.set_gravity_only(on);
                Ok(())
            }
            Switch::Friction => self.set_friction(on),
            Switch::PidCriticallyDamped => {
                self.set_pid_setting(if on {
                    PidSetting::CriticallyDamped
                } else {
                    PidSetting::Simtwo
                });
                Ok(())
            }
        }
    }

    /// The state of a switch.
    pub fn switch(&self, switch: Switch) -> bool {
        match switch {
            Switch::Vertical => self.orientation == Orientation::Vertical,
            Switch::GravityOnly => self.gravity_only,
            Switch::Friction => self.plant_options.coulomb,
            Switch::PidCriticallyDamped => self.pid_setting == PidSetting::CriticallyDamped,
        }
    }

    /// The sheet's Vertical cell (10, 2): which phi(q) the controller's model uses, and only
    /// that (the seed's `if GetRCValue(10, 2) = 0`); the robot turns with RotUp. A vertical
    /// robot with the horizontal phi (or the reverse) is allowed: [`Lab::phi_mismatch`].
    pub fn set_vertical(&mut self, vertical: bool) -> Result<(), LabError> {
        let orientation = if vertical {
            Orientation::Vertical
        } else {
            Orientation::Horizontal
        };
        self.session.set_model(presets::scara_model(orientation))?;
        self.orientation = orientation;
        if self.id_on {
            self.start_inverse_dynamics();
        }
        Ok(())
    }

    /// The joint PIDs' gains and derivative; the PIDs keep their references and previous
    /// errors.
    pub fn set_pid_setting(&mut self, setting: PidSetting) {
        let fresh = setting.pid(self.session.model());
        if let Some(pid) = self.session.axis_pid_mut() {
            pid.gains = fresh.gains;
            pid.derivative = fresh.derivative;
        }
        self.pid_setting = setting;
    }

    /// The joint PIDs' setting.
    pub fn pid_setting(&self) -> PidSetting {
        self.pid_setting
    }

    /// Gravity compensation only (u = phi(q)) while inverse dynamics is on.
    pub fn set_gravity_only(&mut self, on: bool) {
        self.gravity_only = on;
        if self.id_on {
            self.start_inverse_dynamics();
        }
    }

    /// The plant's Coulomb friction on or off (the controller's model never has it).
    pub fn set_friction(&mut self, on: bool) -> Result<(), LabError> {
        let options = PlantOptions {
            coulomb: on,
            ..self.plant_options
        };
        self.apply_plant(options)
    }

    pub(super) fn apply_plant(&mut self, options: PlantOptions) -> Result<(), LabError> {
        let plant = presets::scara_plant(self.plant_orientation(), options)?;
        self.session.set_plant(plant)?;
        self.plant_options = options;
        Ok(())
    }

    /// The pen colour of new trace points.
    pub fn set_pen_color(&mut self, rgb: [u8; 3]) {
        self.session.set_pen_color(rgb);
    }
}
