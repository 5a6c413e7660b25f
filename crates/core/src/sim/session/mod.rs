//! The simulation session: plant, controller model, controller, reference, clock, log, pen.
//!
//! Each physics step (1 ms by default) turns the held command into joint torque through the
//! motor model, adds external forces, solves the forward dynamics of the plant and integrates
//! with classical RK4 ([`integrator`]); Coulomb friction is a bounded impulse found at the
//! start of each step ([`super::friction`]). At each control sample (40 ms by default, the PID
//! every 10 ms) the controller reads the sampled state and reference and writes the command,
//! held until the next sample.

mod axes;
mod base;
mod changes;
mod integrator;
mod limits;
mod read;

use alloc::vec;
use alloc::vec::Vec;

use super::friction::CoulombFriction;
use super::log::{Log, LogColumn};
use super::motor_drive::{torque_drive, voltage_drive, MotorOutput};
use super::pen::PenTrace;
use super::{PointForce, SessionConfig, SessionError, SAMPLE_TOLERANCE_S};
use crate::algorithm::frames;
use crate::control::{Command, CommandKind, ControlInput, Controller};
use crate::model::bounds;
use crate::model::{Robot, Workspace};
use crate::reference::{Reference, ReferenceSample};
pub use axes::AxisControllers;
pub use base::{BaseHinge, TurningBase, TURNING_BASE_ARM_JOINTS};
use integrator::Rk4;

/// A running simulation of one robot under one controller.
#[derive(Debug, Clone)]
pub struct Session {
    plant: Robot,
    model: Robot,
    plant_ws: Workspace,
    model_ws: Workspace,
    reference_ws: Workspace,
    controller: Controller,
    reference: Reference,
    sample: ReferenceSample,
    config: SessionConfig,
    command: Command,
    t_s: f64,
    steps: u64,
    next_sample_s: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    motor: Vec<MotorOutput>,
    saturated_s: Vec<f64>,
    force: Option<PointForce>,
    rk4: Rk4,
    /// The plant's joints' `[theta, sin, cos, d]` from the library that the step's sines and
    /// cosines are found from (`joint_trig_anchored_len`).
    trig_anchor: Vec<[f64; 4]>,
    friction: CoulombFriction,
    pen: PenTrace,
    log: Log,
    error: Option<SessionError>,
    axes: Option<AxisControllers>,
    base: Option<TurningBase>,
}

impl Session {
    /// A session at rest at `q0`. `plant` is the simulated robot (with its friction and any
    /// payload), `model` the controller's idea of it; both must have the same joints.
    pub fn new(
        plant: Robot,
        model: Robot,
        controller: Controller,
        reference: Reference,
        config: SessionConfig,
        q0: &[f64],
    ) -> Result<Session, SessionError> {
        let n = plant.dof();
        if model.dof() != n {
            return Err(SessionError::JointCount {
                what: "the controller's model",
                expected: n,
                got: model.dof(),
            });
        }
        if q0.len() != n {
            return Err(SessionError::JointCount {
                what: "the initial state",
                expected: n,
                got: q0.len(),
            });
        }
        config.validate()?;
        let zeros = vec![0.0; n];
        let log = Log::new(n, config.log_capacity);
        let pen = PenTrace::new(config.trace_capacity);
        let s = Session {
            plant_ws: Workspace::new(&plant),
            model_ws: Workspace::new(&model),
            reference_ws: Workspace::new(&model),
            plant,
            model,
            controller,
            reference,
            sample: ReferenceSample::new(n),
            config,
            command: Command::zero(n),
            t_s: 0.0,
            steps: 0,
            next_sample_s: 0.0,
            q: q0.to_vec(),
            qd: zeros.clone(),
            motor: vec![MotorOutput::default(); n],
            saturated_s: zeros,
            force: None,
            rk4: Rk4::new(n),
            trig_anchor: vec![[f64::NAN; 4]; n],
            pen,
            friction: CoulombFriction::new(n),
            log,
            error: None,
            axes: None,
            base: None,
        };
        s.check_state()?;
        Ok(s)
    }

    /// Advances one physics step; samples the controller first when its period is due.
    /// After an error the session stays stopped (until [`Session::reset`]) and returns it again.
    pub fn step(&mut self) -> Result<(), SessionError> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        self.axis_sample();
        if let Some(b) = &mut self.base {
            b.sample(self.t_s);
        }
        let sampled = if self.t_s + SAMPLE_TOLERANCE_S >= self.next_sample_s {
            self.control_sample()
        } else {
            Ok(())
        };
        // The step checks its state at its end.
        let result = sampled.and_then(|()| self.integrate());
        if let Err(e) = &result {
            self.error = Some(e.clone());
        }
        result
    }

    /// Runs for `duration_s` of simulated time (a whole number of physics steps). A duration
    /// that is negative, not finite, or more than [`crate::model::bounds::MAX_STEPS_PER_RUN`]
    /// steps is refused before any step.
    pub fn run_for(&mut self, duration_s: f64) -> Result<(), SessionError> {
        let steps = duration_s / self.config.dt_s;
        if !bounds::within(steps, 0.0, bounds::MAX_STEPS_PER_RUN) {
            return Err(SessionError::BadConfig {
                name: "run length",
                rule: super::config::RUN_RULE,
                value: duration_s,
            });
        }
        let steps = crate::math::round(steps) as u64;
        for _ in 0..steps {
            self.step()?;
        }
        Ok(())
    }

    /// Samples the reference and the controller; a command that is not finite stops the
    /// session with an error naming the controller, the joint and the time (never zeroed).
    fn control_sample(&mut self) -> Result<(), SessionError> {
        let period = self
            .controller
            .own_period_s()
            .unwrap_or(self.config.control_period_s);
        self.reference.sample(
            &self.model,
            &mut self.reference_ws,
            self.t_s,
            &mut self.sample,
        );
        let input = ControlInput {
            t_s: self.t_s,
            period_s: period,
            q: &self.q,
            qd: &self.qd,
            reference: &self.sample,
        };
        self.controller
            .update(&self.model, &mut self.model_ws, &input, &mut self.command);
        if let Some(k) = self.command.values.iter().position(|v| !v.is_finite()) {
            return Err(SessionError::NonFiniteCommand {
                controller: self.controller.name(),
                joint: k + 1,
                t_s: self.t_s,
                value: self.command.values[k],
            });
        }
        self.next_sample_s += period;
        if self.next_sample_s <= self.t_s {
            self.next_sample_s = self.t_s + period;
        }
        self.log_sample();
        Ok(())
    }

    fn log_sample(&mut self) {
        let n = self.plant.dof();
        let dt = self.config.dt_s;
        frames(&self.plant, &mut self.plant_ws, &self.q);
        let pen = self.plant_ws.tool_position();
        let row_index = self.log.push_index();
        let log = &self.log;
        let column = |c| log.column(c);
        let (q, q_d, qd, u, v, i, p) = (
            column(LogColumn::Q),
            column(LogColumn::QDesired),
            column(LogColumn::Qd),
            column(LogColumn::U),
            column(LogColumn::Voltage),
            column(LogColumn::Current),
            column(LogColumn::Pen),
        );
        for k in 0..n {
            // u, V, I as the new command makes them at this instant (a look ahead: the motor's
            // current, and so its slew, moves only in the physics step).
            let motor = self.drive(k, self.qd[k], dt);
            let row = self.log.row_mut(row_index);
            row[q + k] = self.q[k];
            row[q_d + k] = self.sample.q[k];
            row[qd + k] = self.qd[k];
            row[u + k] = motor.torque;
            row[v + k] = motor.voltage;
            row[i + k] = motor.current;
        }
        let row = self.log.row_mut(row_index);
        row[0] = self.t_s;
        row[p..p + 3].copy_from_slice(pen.as_slice());
    }

    /// The motor of joint k under the held command at joint speed w: a voltage command goes
    /// through the motor; a torque command is added to the motor's torque, the motor then at
    /// 0 V or at the axis PID's voltage ([`torque_drive`]).
    #[inline(always)]
    fn drive(&self, k: usize, w: f64, dt: f64) -> MotorOutput {
        let motor = &self.plant.links()[k].motor;
        let i_prev = self.motor[k].current;
        let value = self.command.values[k];
        let (v, torque) = match self.command.kind {
            CommandKind::Voltage => (value, 0.0),
            CommandKind::Torque => (0.0, value),
        };
        let v = self.axis_voltage(k).unwrap_or(v);
        if torque == 0.0 {
            voltage_drive(motor, v, w, i_prev, dt)
        } else {
            torque_drive(motor, torque, v, w, i_prev, dt)
        }
    }
}
