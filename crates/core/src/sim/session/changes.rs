//! Changes to a running session: reset, controller, reference, plant, model, timing, forces,
//! pen and log.

use super::{Session, TurningBase};
use crate::control::{Command, Controller};
use crate::model::Robot;
use crate::reference::{Reference, ReferenceSample};
use crate::sim::{MotorOutput, PointForce, SessionError};

impl Session {
    /// Puts the robot at rest at `q0`, time 0, with an empty log and the error cleared.
    pub fn reset(&mut self, q0: &[f64]) -> Result<(), SessionError> {
        let n = self.plant.dof();
        if q0.len() != n {
            return Err(SessionError::JointCount {
                what: "the initial state",
                expected: n,
                got: q0.len(),
            });
        }
        self.q.copy_from_slice(q0);
        self.qd.fill(0.0);
        self.motor.fill(MotorOutput::default());
        self.saturated_s.fill(0.0);
        self.t_s = 0.0;
        self.steps = 0;
        self.next_sample_s = 0.0;
        self.command = Command::zero(n);
        self.sample = ReferenceSample::new(n);
        self.log.clear();
        self.pen.down = false;
        self.error = None;
        if let Controller::Pid(p) = &mut self.controller {
            p.reset();
        }
        self.reset_axes();
        if let Some(b) = &mut self.base {
            b.stop();
        }
        self.check_state()
    }

    /// Sets the joint speeds (rad/s or m/s), keeping the positions: a session started at `q0`
    /// (at rest) then starts from the state (q0, qd), as a second run started beside a moving
    /// arm does. Refused, the speeds unchanged, for a wrong count or a speed that is not finite
    /// or beyond [`crate::sim::DIVERGED_SPEED`].
    pub fn set_joint_speeds(&mut self, qd: &[f64]) -> Result<(), SessionError> {
        let n = self.plant.dof();
        if qd.len() != n {
            return Err(SessionError::JointCount {
                what: "the joint speeds",
                expected: n,
                got: qd.len(),
            });
        }
        let before = self.qd.clone();
        self.qd.copy_from_slice(qd);
        let checked = self.check_state();
        if checked.is_err() {
            self.qd = before;
        }
        checked
    }

    /// Switches controller; it takes over at the next physics step.
    pub fn set_controller(&mut self, controller: Controller) {
        self.controller = controller;
        self.next_sample_s = self.t_s;
    }

    /// Changes the reference; it is read at the next control sample.
    pub fn set_reference(&mut self, reference: Reference) {
        self.reference = reference;
    }

    /// Replaces the plant (orientation, friction, payload), keeping the state.
    pub fn set_plant(&mut self, plant: Robot) -> Result<(), SessionError> {
        if plant.dof() != self.plant.dof() {
            return Err(SessionError::JointCount {
                what: "the new plant",
                expected: self.plant.dof(),
                got: plant.dof(),
            });
        }
        if let Some(b) = &self.base {
            let rebuilt = b
                .with_arm(&plant)
                .map_err(|source| SessionError::Plant { source })?;
            self.base = Some(rebuilt);
        }
        self.plant = plant;
        Ok(())
    }

    /// Puts the plant's robot on a turning base (or takes it off), keeping the arm's state.
    pub fn set_turning_base(&mut self, base: Option<TurningBase>) {
        self.base = base;
    }

    /// The turning base, to move its reference.
    pub fn turning_base_mut(&mut self) -> Option<&mut TurningBase> {
        self.base.as_mut()
    }

    /// Replaces the controller's model (e.g. the Vertical flag), keeping the state.
    pub fn set_model(&mut self, model: Robot) -> Result<(), SessionError> {
        if model.dof() != self.plant.dof() {
            return Err(SessionError::JointCount {
                what: "the new model",
                expected: self.plant.dof(),
                got: model.dof(),
            });
        }
        self.model = model;
        Ok(())
    }

    /// Changes the control period of the script-like controllers, s.
    pub fn set_control_period(&mut self, period_s: f64) -> Result<(), SessionError> {
        let mut c = self.config.clone();
        c.control_period_s = period_s;
        c.validate()?;
        self.config = c;
        Ok(())
    }

    /// Applies (or removes) an external force on the plant.
    pub fn set_force(&mut self, force: Option<PointForce>) {
        self.force = force.filter(|f| f.link < self.plant.dof());
    }

    /// The pen's colour for new trace points.
    pub fn set_pen_color(&mut self, rgb: [u8; 3]) {
        self.pen.color = rgb;
    }

    /// Empties the pen trace.
    pub fn clear_trace(&mut self) {
        self.pen.clear();
    }

    /// Empties the log.
    pub fn clear_log(&mut self) {
        self.log.clear();
    }
}
