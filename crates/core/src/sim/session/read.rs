//! What a session has to read: state, motors, command, controller, reference, robots, log,
//! trace, errors.

use alloc::collections::VecDeque;
use nalgebra::Vector3;

use super::Session;
use crate::algorithm::forward_kinematics;
use crate::control::{Command, Controller};
use crate::model::{Robot, Workspace};
use crate::reference::{Reference, ReferenceSample};
use crate::sim::{Log, MotorOutput, PointForce, SessionConfig, SessionError, TracePoint};

impl Session {
    /// Simulated time, s.
    pub fn t_s(&self) -> f64 {
        self.t_s
    }
    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Joint positions.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    /// Joint velocities.
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }
    /// The motor of each joint over the last step (voltage, current, torque).
    pub fn motors(&self) -> &[MotorOutput] {
        &self.motor
    }
    /// Time each joint's voltage or current sat at its limit, s.
    pub fn saturated_s(&self) -> &[f64] {
        &self.saturated_s
    }
    /// The held command.
    pub fn command(&self) -> &Command {
        &self.command
    }
    /// The controller (for the sheet's live values: r, aq, u).
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
    /// The controller, to change gains in place.
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }
    /// The reference.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }
    /// The reference at the last control sample.
    pub fn reference_sample(&self) -> &ReferenceSample {
        &self.sample
    }
    /// The controller's workspace, as its last sample left it (the computed-torque laws leave
    /// D aq + C qd + phi in `tau`; [`crate::algorithm::all_terms`] gives the sheet's terms).
    pub fn model_workspace(&self) -> &Workspace {
        &self.model_ws
    }
    /// The plant robot.
    pub fn plant(&self) -> &Robot {
        &self.plant
    }
    /// The controller's model.
    pub fn model(&self) -> &Robot {
        &self.model
    }
    /// The configuration.
    pub fn config(&self) -> &SessionConfig {
        &self.config
    }
    /// The control-sample log.
    pub fn log(&self) -> &Log {
        &self.log
    }
    /// The pen trace, oldest first.
    pub fn trace(&self) -> &VecDeque<TracePoint> {
        &self.pen.points
    }
    /// Trace points recorded since the start (dropped ones included), for incremental readers.
    pub fn trace_added(&self) -> u64 {
        self.pen.added
    }
    /// The pen's colour for new trace points.
    pub fn pen_color(&self) -> [u8; 3] {
        self.pen.color
    }
    /// How many times the trace was cleared, for incremental readers.
    pub fn trace_clears(&self) -> u64 {
        self.pen.clears
    }
    /// The external force, if any.
    pub fn force(&self) -> Option<PointForce> {
        self.force
    }
    /// The error that stopped the session, if any.
    pub fn error(&self) -> Option<&SessionError> {
        self.error.as_ref()
    }
    /// The pen point (the last frame's origin) in frame 0, m, computed now.
    pub fn pen_position(&mut self) -> Vector3<f64> {
        forward_kinematics(&self.plant, &mut self.plant_ws, &self.q);
        self.plant_ws.tool_position()
    }
    /// The turning base under the plant, if any.
    pub fn turning_base(&self) -> Option<&super::TurningBase> {
        self.base.as_ref()
    }
    /// True while the pen touches the table.
    pub fn pen_touching(&self) -> bool {
        self.pen.down
    }
}
