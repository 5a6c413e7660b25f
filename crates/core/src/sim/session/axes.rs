//! SimTwo's joint controllers in the engine: the scene's `pidposition` controller of every axis
//! (`SetMotorControllerState`, `SetAxisPosRef`, `SetAxisVoltageRef` of the lab's script), apart
//! from the script-like controller of the session.
//!
//! In SimTwo each axis's motor always runs under a voltage reference: its PID's output every
//! 10 ms while the PID is on, otherwise what the script set (zeroed before every script cycle,
//! so a [Set] is one pulse), and the script's torque reference is added on top
//! ([`crate::sim::torque_drive`]). So the PIDs and inverse dynamics can act at once: the lab's
//! script switches the PIDs on in Zero, Up, Down, DK and IK without switching ID off.

use alloc::vec;
use alloc::vec::Vec;

use super::Session;
use crate::control::Pid;
use crate::sim::SAMPLE_TOLERANCE_S;

/// The axes' PIDs, their references and their held voltages.
#[derive(Debug, Clone)]
pub struct AxisControllers {
    pid: Pid,
    active: bool,
    reference: Vec<f64>,
    volts: Vec<f64>,
    next_s: f64,
    pulse: Vec<f64>,
    pulse_until_s: f64,
}

impl AxisControllers {
    /// The PIDs (gains, derivative form, previous errors).
    pub fn pid(&self) -> &Pid {
        &self.pid
    }
    /// True while the PIDs drive the motors.
    pub fn active(&self) -> bool {
        self.active
    }
    /// The position references (SetAxisPosRef), rad and m.
    pub fn reference(&self) -> &[f64] {
        &self.reference
    }
    /// The PIDs' held voltages, V.
    pub fn volts(&self) -> &[f64] {
        &self.volts
    }
}

impl Session {
    /// Installs SimTwo's axis PIDs (active, references at the current q) or removes them.
    pub fn set_axis_controllers(&mut self, pid: Option<Pid>) {
        let n = self.plant.dof();
        self.axes = pid.map(|pid| AxisControllers {
            pid,
            active: true,
            reference: self.q.clone(),
            volts: vec![0.0; n],
            next_s: self.t_s,
            pulse: vec![0.0; n],
            pulse_until_s: 0.0,
        });
    }

    /// The axis PIDs, if installed.
    pub fn axis_controllers(&self) -> Option<&AxisControllers> {
        self.axes.as_ref()
    }

    /// The axis PIDs, to change gains or the derivative form in place.
    pub fn axis_pid_mut(&mut self) -> Option<&mut Pid> {
        self.axes.as_mut().map(|a| &mut a.pid)
    }

    /// SetMotorControllerState: the axis PIDs on (they take over at the next physics step) or
    /// off (the motors go to 0 V). They keep their references and previous errors.
    pub fn set_axis_pid_active(&mut self, active: bool) {
        if let Some(a) = &mut self.axes {
            if !active {
                a.volts.fill(0.0);
            } else if !a.active {
                // Back on: the first sample at the next step (SimTwo resumes its tick count,
                // within 10 ms).
                a.next_s = a.next_s.min(self.t_s);
            }
            a.active = active;
        }
    }

    /// SetAxisPosRef of one joint; an index past the joints is ignored.
    pub fn set_axis_reference(&mut self, joint: usize, value: f64) {
        if let Some(r) = self.axes.as_mut().and_then(|a| a.reference.get_mut(joint)) {
            *r = value;
        }
    }

    /// SetAxisVoltageRef with the PIDs off: these voltages for one control period, then 0 V
    /// (SimTwo zeroes the references before every script cycle). Extra values are ignored.
    pub fn axis_voltage_pulse(&mut self, volts: &[f64]) {
        let until = self.t_s + self.config.control_period_s;
        if let Some(a) = &mut self.axes {
            for (p, v) in a.pulse.iter_mut().zip(volts) {
                *p = *v;
            }
            a.pulse_until_s = until;
        }
    }

    /// A PID sample when one is due (every PID period while active).
    pub(super) fn axis_sample(&mut self) {
        let t = self.t_s;
        if let Some(a) = &mut self.axes {
            if a.active && t + SAMPLE_TOLERANCE_S >= a.next_s {
                a.pid
                    .voltages(&self.plant, &a.reference, &self.q, &mut a.volts);
                a.next_s += a.pid.period_s;
                if a.next_s <= t {
                    a.next_s = t + a.pid.period_s;
                }
            }
        }
    }

    /// The voltages the axes put on the joints now, if they decide them (PID on, or a pulse):
    /// [`Session::axis_voltage`] for every joint at once, from the session's `axes` at `t_s`.
    #[inline]
    pub(super) fn axis_voltages(axes: &Option<AxisControllers>, t_s: f64) -> Option<&[f64]> {
        let a = axes.as_ref()?;
        if a.active {
            Some(&a.volts)
        } else if t_s + SAMPLE_TOLERANCE_S < a.pulse_until_s {
            Some(&a.pulse)
        } else {
            None
        }
    }

    /// The voltage the axes put on joint k now, if they decide it (PID on, or a pulse).
    #[inline]
    pub(super) fn axis_voltage(&self, k: usize) -> Option<f64> {
        let a = self.axes.as_ref()?;
        if a.active {
            Some(a.volts[k])
        } else if self.t_s + SAMPLE_TOLERANCE_S < a.pulse_until_s {
            Some(a.pulse[k])
        } else {
            None
        }
    }

    pub(super) fn reset_axes(&mut self) {
        if let Some(a) = &mut self.axes {
            a.pid.reset();
            a.volts.fill(0.0);
            a.next_s = 0.0;
            a.pulse_until_s = 0.0;
        }
    }
}
