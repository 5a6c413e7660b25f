//! The simulation session: plant, controller model, controller, reference, clock, log, pen.
//!
//! Each physics step (1 ms by default) turns the held command into joint torque through the
//! motor model, adds external forces, solves the forward dynamics of the plant and integrates
//! with classical RK4; Coulomb friction is a bounded impulse found at the start of each step
//! (a time-stepping stick-slip model that holds a joint exactly at rest while the other torques
//! on it stay below Fc, so it never chatters). At each control sample (40 ms by default, the PID
//! every 10 ms) the controller reads the sampled state and reference and writes the command,
//! held until the next sample.

use alloc::collections::VecDeque;
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, Vector3};

use crate::algorithm::forward_kinematics;
use crate::algorithm::DynamicsError;
use crate::algorithm::{solve_after_kinematics, solve_last_mass_matrix, MotorDamping};
use crate::control::{Command, CommandKind, ControlInput, Controller};
use crate::model::Workspace;
use crate::model::{JointKind, Robot};
use crate::reference::{Reference, ReferenceSample};
use crate::sim::{torque_drive, voltage_drive, MotorOutput};

/// Timing and bounds of a session.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SessionConfig {
    /// Physics step, s.
    pub dt_s: f64,
    /// Control period of the script-like controllers, s (the PID keeps its own 10 ms).
    pub control_period_s: f64,
    /// Control samples the log keeps (the oldest go first).
    pub log_capacity: usize,
    /// Trace points kept (the oldest go first).
    pub trace_capacity: usize,
    /// A new trace point is recorded when the pen has moved this far, m.
    pub trace_spacing_m: f64,
    /// The pen touches the table when the pen joint is at least this far down, m. The sheet's
    /// Down (0.075 m) touches, its Up (0 m) does not.
    pub pen_contact_m: f64,
}

impl Default for SessionConfig {
    fn default() -> SessionConfig {
        SessionConfig {
            dt_s: 1e-3,
            control_period_s: 0.04,
            log_capacity: 20_000,
            trace_capacity: 100_000,
            trace_spacing_m: 5e-4,
            pen_contact_m: 0.07,
        }
    }
}

/// A joint speed beyond which the state is taken as diverged, rad/s or m/s.
pub const DIVERGED_SPEED: f64 = 1e3;
/// A joint position beyond which the state is taken as diverged, rad or m.
pub const DIVERGED_POSITION: f64 = 1e6;
/// Most projected Gauss-Seidel sweeps of the Coulomb friction impulse.
const FRICTION_SWEEPS: usize = 100;
/// The sweeps stop when no impulse changes by more than this fraction of its bound.
const FRICTION_TOLERANCE: f64 = 1e-12;

/// Why a session stopped or could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// The state left the physical range.
    #[error("the simulation diverged at t = {t_s:.3} s: joint {joint} {what}")]
    Diverged {
        /// Joint number (1-based).
        joint: usize,
        /// Time, s.
        t_s: f64,
        /// What was wrong, e.g. "speed 1.2e4 is beyond 1e3".
        what: String,
    },
    /// The plant's dynamics could not be solved.
    #[error("at t = {t_s:.3} s: {source}")]
    Dynamics {
        /// Time, s.
        t_s: f64,
        /// Why.
        source: DynamicsError,
    },
    /// A configuration value out of range.
    #[error("{name} must be {rule}, got {value}")]
    BadConfig {
        /// Which value.
        name: &'static str,
        /// What it must be.
        rule: &'static str,
        /// The value given.
        value: f64,
    },
    /// Plant, model, controller or initial state disagree on the number of joints.
    #[error("{what} has {got} joints, the plant {expected}")]
    JointCount {
        /// Which part.
        what: &'static str,
        /// The plant's joints.
        expected: usize,
        /// The part's joints.
        got: usize,
    },
}

/// A force on a point of a plant link (never in the controller's model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce {
    /// Link, 0-based.
    pub link: usize,
    /// The point in the link's frame, m.
    pub point: Vector3<f64>,
    /// How the force is made.
    pub kind: ForceKind,
}

/// A constant force or a spring-damper pulling the point to a target (the page's mouse drag).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceKind {
    /// A fixed force in frame 0, N.
    Constant(Vector3<f64>),
    /// F = k (target - p) - c v_p in frame 0.
    Spring {
        /// Where the point is pulled, frame 0, m.
        target: Vector3<f64>,
        /// k, N/m.
        stiffness: f64,
        /// c, N s/m.
        damping: f64,
    },
}

/// One point of the pen's trace, in table (frame 0) coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TracePoint {
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Pen colour, RGB.
    pub color: [u8; 3],
    /// True for the first point after the pen touched down.
    pub stroke_start: bool,
}

/// The control-sample log: a ring of fixed-width rows, the CSV's columns.
#[derive(Debug, Clone)]
pub struct Log {
    n: usize,
    width: usize,
    capacity: usize,
    data: Vec<f64>,
    start: usize,
    len: usize,
}

impl Log {
    fn new(n: usize, capacity: usize) -> Log {
        let width = 1 + 6 * n + 3;
        Log {
            n,
            width,
            capacity: capacity.max(1),
            // Reserved once, so that logging never allocates while the session runs.
            data: Vec::with_capacity(capacity.max(1) * width),
            start: 0,
            len: 0,
        }
    }

    /// The CSV header: `t,q1..qn,q_d1..q_dn,qd1..qdn,u1..un,V1..Vn,I1..In,pen_x,pen_y,pen_z`.
    pub fn header(&self) -> String {
        let mut h = String::from("t");
        for group in ["q", "q_d", "qd", "u", "V", "I"] {
            for k in 1..=self.n {
                h.push_str(&format!(",{group}{k}"));
            }
        }
        h.push_str(",pen_x,pen_y,pen_z");
        h
    }

    /// Values per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows kept.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is logged.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Row `i` (0 = oldest kept).
    pub fn row(&self, i: usize) -> &[f64] {
        let slot = (self.start + i) % self.capacity;
        &self.data[slot * self.width..(slot + 1) * self.width]
    }

    /// The rows, oldest first.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        (0..self.len).map(move |i| self.row(i))
    }

    /// Forgets every row.
    pub fn clear(&mut self) {
        self.start = 0;
        self.len = 0;
    }

    /// Column index of a group's first joint: `q` 1, `q_d` 1 + n, `qd` 1 + 2n, `u` 1 + 3n,
    /// `V` 1 + 4n, `I` 1 + 5n, pen at 1 + 6n.
    pub fn column(&self, group: LogColumn) -> usize {
        let n = self.n;
        match group {
            LogColumn::Time => 0,
            LogColumn::Q => 1,
            LogColumn::QDesired => 1 + n,
            LogColumn::Qd => 1 + 2 * n,
            LogColumn::U => 1 + 3 * n,
            LogColumn::Voltage => 1 + 4 * n,
            LogColumn::Current => 1 + 5 * n,
            LogColumn::Pen => 1 + 6 * n,
        }
    }

    /// Claims the next row (the oldest one once full) and returns its slot.
    fn push_index(&mut self) -> usize {
        let slot = if self.len < self.capacity {
            let slot = (self.start + self.len) % self.capacity;
            self.len += 1;
            slot
        } else {
            let slot = self.start;
            self.start = (self.start + 1) % self.capacity;
            slot
        };
        let end = (slot + 1) * self.width;
        if self.data.len() < end {
            self.data.resize(end, 0.0);
        }
        slot
    }

    fn row_mut(&mut self, slot: usize) -> &mut [f64] {
        &mut self.data[slot * self.width..(slot + 1) * self.width]
    }

    /// The log as CSV text (header and one line per row).
    pub fn to_csv(&self) -> String {
        use core::fmt::Write;
        let mut s = self.header();
        s.push('\n');
        for row in self.rows() {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{v}");
            }
            s.push('\n');
        }
        s
    }
}

/// The column groups of the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogColumn {
    /// t, s.
    Time,
    /// Measured q.
    Q,
    /// q_d.
    QDesired,
    /// Measured qd.
    Qd,
    /// Joint-side actuator torque.
    U,
    /// Motor voltage.
    Voltage,
    /// Motor current.
    Current,
    /// Pen tip x, y, z.
    Pen,
}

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
    stage_q: Vec<f64>,
    stage_v: Vec<f64>,
    k_v: [Vec<f64>; 4],
    k_a: [Vec<f64>; 4],
    tau: Vec<f64>,
    minv: DMatrix<f64>,
    impulse: Vec<f64>,
    column: Vec<f64>,
    start_q: Vec<f64>,
    start_v: Vec<f64>,
    friction: Vec<f64>,
    pen_color: [u8; 3],
    pen_down: bool,
    trace: VecDeque<TracePoint>,
    trace_added: u64,
    trace_clears: u64,
    log: Log,
    error: Option<SessionError>,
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
        validate_config(&config)?;
        let zeros = vec![0.0; n];
        let log = Log::new(n, config.log_capacity);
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
            saturated_s: zeros.clone(),
            force: None,
            stage_q: zeros.clone(),
            stage_v: zeros.clone(),
            k_v: [zeros.clone(), zeros.clone(), zeros.clone(), zeros.clone()],
            k_a: [zeros.clone(), zeros.clone(), zeros.clone(), zeros.clone()],
            tau: zeros.clone(),
            minv: DMatrix::zeros(n, n),
            impulse: zeros.clone(),
            start_q: zeros.clone(),
            start_v: zeros.clone(),
            friction: zeros.clone(),
            column: zeros,
            pen_color: [128, 0, 0],
            pen_down: false,
            trace: VecDeque::new(),
            trace_added: 0,
            trace_clears: 0,
            log,
            error: None,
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
        if self.t_s + 1e-9 >= self.next_sample_s {
            self.control_sample();
        }
        let result = self.integrate().and_then(|()| self.check_state());
        if let Err(e) = &result {
            self.error = Some(e.clone());
        }
        result
    }

    /// Runs for `duration_s` of simulated time (a whole number of physics steps).
    pub fn run_for(&mut self, duration_s: f64) -> Result<(), SessionError> {
        let steps = libm::round(duration_s / self.config.dt_s) as u64;
        for _ in 0..steps {
            self.step()?;
        }
        Ok(())
    }

    fn control_sample(&mut self) {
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
        for v in self.command.values.iter_mut() {
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        self.next_sample_s += period;
        if self.next_sample_s <= self.t_s {
            self.next_sample_s = self.t_s + period;
        }
        self.log_sample();
    }

    fn log_sample(&mut self) {
        let n = self.plant.dof();
        let dt = self.config.dt_s;
        forward_kinematics(&self.plant, &mut self.plant_ws, &self.q);
        let pen = self.plant_ws.tool_position();
        let row_index = self.log.push_index();
        for k in 0..n {
            // u, V, I as the new command makes them at this instant (a look ahead: the motor's
            // current, and so its slew, moves only in the physics step).
            let motor = self.drive(k, self.qd[k], dt);
            let row = self.log.row_mut(row_index);
            row[1 + k] = self.q[k];
            row[1 + n + k] = self.sample.q[k];
            row[1 + 2 * n + k] = self.qd[k];
            row[1 + 3 * n + k] = motor.torque;
            row[1 + 4 * n + k] = motor.voltage;
            row[1 + 5 * n + k] = motor.current;
        }
        let row = self.log.row_mut(row_index);
        row[0] = self.t_s;
        row[1 + 6 * n..].copy_from_slice(pen.as_slice());
    }

    /// The motor of joint k under the held command at joint speed w.
    #[inline]
    fn drive(&self, k: usize, w: f64, dt: f64) -> MotorOutput {
        let motor = &self.plant.links()[k].motor;
        let i_prev = self.motor[k].current;
        match self.command.kind {
            CommandKind::Voltage => voltage_drive(motor, self.command.values[k], w, i_prev, dt),
            CommandKind::Torque => torque_drive(motor, self.command.values[k], w),
        }
    }

    /// Joint accelerations at (stage_q, stage_v) into k_a[stage].
    fn acceleration(&mut self, stage: usize) -> Result<(), DynamicsError> {
        let n = self.plant.dof();
        let dt = self.config.dt_s;
        forward_kinematics(&self.plant, &mut self.plant_ws, &self.stage_q);
        for k in 0..n {
            self.tau[k] = self.drive(k, self.stage_v[k], dt).torque;
        }
        if let Some(f) = self.force {
            add_point_force(
                &self.plant,
                &self.plant_ws,
                &f,
                &self.stage_v,
                &mut self.tau,
            );
        }
        if stage > 0 {
            for k in 0..n {
                self.tau[k] += self.friction[k];
            }
        }
        solve_after_kinematics(
            &self.plant,
            &mut self.plant_ws,
            &self.stage_v,
            &self.tau,
            MotorDamping::Excluded,
        )?;
        self.k_a[stage].copy_from_slice(self.plant_ws.qdd.as_slice());
        self.k_v[stage].copy_from_slice(&self.stage_v);
        Ok(())
    }

    fn integrate(&mut self) -> Result<(), SessionError> {
        let n = self.plant.dof();
        let dt = self.config.dt_s;
        let t_s = self.t_s;
        let wrap = |source| SessionError::Dynamics { t_s, source };
        self.start_q.copy_from_slice(&self.q);
        self.start_v.copy_from_slice(&self.qd);
        // Classical RK4 on (q, qd) with the command held over the step.
        for stage in 0..4 {
            let h = match stage {
                0 => 0.0,
                3 => dt,
                _ => dt / 2.0,
            };
            for k in 0..n {
                let (dq, dv) = if stage == 0 {
                    (0.0, 0.0)
                } else {
                    (self.k_v[stage - 1][k], self.k_a[stage - 1][k])
                };
                self.stage_q[k] = self.q[k] + h * dq;
                self.stage_v[k] = self.qd[k] + h * dv;
            }
            self.acceleration(stage).map_err(wrap)?;
            if stage == 0 {
                self.coulomb_friction();
            }
        }
        for k in 0..n {
            self.q[k] += dt / 6.0
                * (self.k_v[0][k] + 2.0 * self.k_v[1][k] + 2.0 * self.k_v[2][k] + self.k_v[3][k]);
            self.qd[k] += dt / 6.0
                * (self.k_a[0][k] + 2.0 * self.k_a[1][k] + 2.0 * self.k_a[2][k] + self.k_a[3][k]);
        }
        self.settle_stuck_joints();
        self.stop_at_limits();
        for k in 0..n {
            let out = self.drive(k, self.qd[k], dt);
            if out.saturated {
                self.saturated_s[k] += dt;
            }
            self.motor[k] = out;
        }
        self.t_s = (self.steps + 1) as f64 * dt;
        self.steps += 1;
        self.update_pen();
        Ok(())
    }

    /// Coulomb friction for the coming step, from the first RK4 stage: the impulse lambda with
    /// |lambda_k| <= Fc_k dt that stops each joint if it can (stick) and otherwise opposes its
    /// motion (slip), found by projected Gauss-Seidel on qd + dt qdd_0 + M^-1 lambda = 0. Its
    /// force lambda / dt then acts, constant, through the whole step (added to stage 1 here and
    /// to the later stages in [`Session::acceleration`]), so that a sticking joint sees no speed,
    /// hence no back-EMF braking, and holds exactly.
    fn coulomb_friction(&mut self) {
        let n = self.plant.dof();
        let dt = self.config.dt_s;
        let links = self.plant.links();
        self.friction.fill(0.0);
        if links.iter().all(|l| l.motor.coulomb == 0.0) {
            return;
        }
        for j in 0..n {
            self.column.fill(0.0);
            self.column[j] = 1.0;
            solve_last_mass_matrix(&self.plant_ws, &mut self.column);
            for i in 0..n {
                self.minv[(i, j)] = self.column[i];
            }
        }
        // The common case at rest: every joint can stick, lambda = -M (qd + dt qdd_0).
        let all_stick = (0..n).all(|k| {
            let mut lambda = 0.0;
            for j in 0..n {
                lambda -= self.plant_ws.m[(k, j)] * (self.qd[j] + dt * self.k_a[0][j]);
            }
            self.impulse[k] = lambda;
            lambda.abs() < links[k].motor.coulomb * dt * (1.0 - FRICTION_TOLERANCE)
        });
        if !all_stick {
            self.impulse.fill(0.0);
        }
        for _ in 0..if all_stick { 0 } else { FRICTION_SWEEPS } {
            let mut change: f64 = 0.0;
            for k in 0..n {
                let bound = links[k].motor.coulomb * dt;
                if bound == 0.0 {
                    continue;
                }
                let mut v = self.qd[k] + dt * self.k_a[0][k];
                for j in 0..n {
                    v += self.minv[(k, j)] * self.impulse[j];
                }
                let updated = (self.impulse[k] - v / self.minv[(k, k)]).clamp(-bound, bound);
                change = change.max((updated - self.impulse[k]).abs() / bound);
                self.impulse[k] = updated;
            }
            if change < FRICTION_TOLERANCE {
                break;
            }
        }
        for k in 0..n {
            self.friction[k] = self.impulse[k] / dt;
        }
        for k in 0..n {
            for j in 0..n {
                self.k_a[0][k] += self.minv[(k, j)] * self.friction[j];
            }
        }
    }

    /// A joint that friction stopped ends the step at rest, its position on the trapezoid of
    /// its start and end speeds (the round-off of the coupled stages would otherwise creep).
    fn settle_stuck_joints(&mut self) {
        let dt = self.config.dt_s;
        for (k, link) in self.plant.links().iter().enumerate() {
            let bound = link.motor.coulomb * dt;
            if bound > 0.0 && self.impulse[k].abs() < bound * (1.0 - FRICTION_TOLERANCE) {
                self.qd[k] = 0.0;
                self.q[k] = self.start_q[k] + 0.5 * dt * self.start_v[k];
            }
        }
    }

    /// Joint limits are hard, inelastic stops (the table under the pen, for one): a joint past
    /// a limit is put back on it and loses the speed that pushed it there.
    fn stop_at_limits(&mut self) {
        for (k, link) in self.plant.links().iter().enumerate() {
            if let Some(lim) = link.limits {
                if self.q[k] > lim.max {
                    self.q[k] = lim.max;
                    self.qd[k] = self.qd[k].min(0.0);
                } else if self.q[k] < lim.min {
                    self.q[k] = lim.min;
                    self.qd[k] = self.qd[k].max(0.0);
                }
            }
        }
    }

    fn update_pen(&mut self) {
        let n = self.plant.dof();
        let last = &self.plant.links()[n - 1];
        let touching =
            last.joint == JointKind::Prismatic && self.q[n - 1] >= self.config.pen_contact_m;
        if !touching {
            self.pen_down = false;
            return;
        }
        forward_kinematics(&self.plant, &mut self.plant_ws, &self.q);
        let p = self.plant_ws.tool_position();
        let far_enough = match self.trace.back() {
            Some(b) if self.pen_down => {
                let (dx, dy) = (p.x - b.x_m, p.y - b.y_m);
                dx * dx + dy * dy >= self.config.trace_spacing_m * self.config.trace_spacing_m
            }
            _ => true,
        };
        if far_enough {
            if self.trace.len() >= self.config.trace_capacity {
                self.trace.pop_front();
            }
            self.trace.push_back(TracePoint {
                x_m: p.x,
                y_m: p.y,
                color: self.pen_color,
                stroke_start: !self.pen_down,
            });
            self.trace_added += 1;
        }
        self.pen_down = true;
    }

    fn check_state(&self) -> Result<(), SessionError> {
        for k in 0..self.q.len() {
            let (q, v) = (self.q[k], self.qd[k]);
            let what = if !q.is_finite() {
                Some(format!("position is {q}"))
            } else if !v.is_finite() {
                Some(format!("speed is {v}"))
            } else if v.abs() > DIVERGED_SPEED {
                Some(format!("speed {v:.3e} is beyond {DIVERGED_SPEED:e}"))
            } else if q.abs() > DIVERGED_POSITION {
                Some(format!("position {q:.3e} is beyond {DIVERGED_POSITION:e}"))
            } else {
                None
            };
            if let Some(what) = what {
                return Err(SessionError::Diverged {
                    joint: k + 1,
                    t_s: self.t_s,
                    what,
                });
            }
        }
        Ok(())
    }

    // ----- changes while running -----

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
        self.pen_down = false;
        self.error = None;
        if let Controller::Pid(p) = &mut self.controller {
            p.reset();
        }
        self.check_state()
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
        self.plant = plant;
        Ok(())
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
        validate_config(&c)?;
        self.config = c;
        Ok(())
    }

    /// Applies (or removes) an external force on the plant.
    pub fn set_force(&mut self, force: Option<PointForce>) {
        self.force = force.filter(|f| f.link < self.plant.dof());
    }

    /// The pen's colour for new trace points.
    pub fn set_pen_color(&mut self, rgb: [u8; 3]) {
        self.pen_color = rgb;
    }

    /// Empties the pen trace.
    pub fn clear_trace(&mut self) {
        self.trace.clear();
        self.trace_clears += 1;
        self.pen_down = false;
    }

    /// Empties the log.
    pub fn clear_log(&mut self) {
        self.log.clear();
    }

    // ----- what there is to read -----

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
    /// The controller's workspace: M, C, B, phi of the last sample.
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
        &self.trace
    }
    /// Trace points recorded since the start (dropped ones included), for incremental readers.
    pub fn trace_added(&self) -> u64 {
        self.trace_added
    }
    /// The pen's colour for new trace points.
    pub fn pen_color(&self) -> [u8; 3] {
        self.pen_color
    }
    /// How many times the trace was cleared, for incremental readers.
    pub fn trace_clears(&self) -> u64 {
        self.trace_clears
    }
    /// The external force, if any.
    pub fn force(&self) -> Option<PointForce> {
        self.force
    }
    /// The error that stopped the session, if any.
    pub fn error(&self) -> Option<&SessionError> {
        self.error.as_ref()
    }
    /// Pen tip (last frame origin) in frame 0, m.
    pub fn pen_position(&mut self) -> Vector3<f64> {
        forward_kinematics(&self.plant, &mut self.plant_ws, &self.q);
        self.plant_ws.tool_position()
    }
    /// True while the pen touches the table.
    pub fn pen_touching(&self) -> bool {
        self.pen_down
    }
}

fn validate_config(c: &SessionConfig) -> Result<(), SessionError> {
    let bad = |name, rule, value| Err(SessionError::BadConfig { name, rule, value });
    if !(c.dt_s.is_finite() && c.dt_s > 0.0 && c.dt_s <= 0.01) {
        return bad("dt", "in (0, 0.01] s", c.dt_s);
    }
    if !(c.control_period_s.is_finite()
        && c.control_period_s >= c.dt_s * 0.999
        && c.control_period_s <= 1.0)
    {
        return bad(
            "control period",
            "between the physics step and 1 s",
            c.control_period_s,
        );
    }
    if !(c.trace_spacing_m.is_finite() && c.trace_spacing_m >= 0.0) {
        return bad("trace spacing", "a finite number >= 0", c.trace_spacing_m);
    }
    if !c.pen_contact_m.is_finite() {
        return bad("pen contact", "finite", c.pen_contact_m);
    }
    Ok(())
}

/// tau += Jp^T F for a force F at a body point p of link `f.link`.
fn add_point_force(robot: &Robot, ws: &Workspace, f: &PointForce, qd: &[f64], tau: &mut [f64]) {
    let i = f.link;
    let p = ws.pos[i + 1] + ws.rot[i + 1] * f.point;
    let column = |j: usize| -> Vector3<f64> {
        let z = ws.rot[j].column(2).into_owned();
        match robot.links()[j].joint {
            JointKind::Revolute => z.cross(&(p - ws.pos[j])),
            JointKind::Prismatic => z,
        }
    };
    let force = match f.kind {
        ForceKind::Constant(force) => force,
        ForceKind::Spring {
            target,
            stiffness,
            damping,
        } => {
            let mut v = Vector3::zeros();
            for j in 0..=i {
                v += column(j) * qd[j];
            }
            stiffness * (target - p) - damping * v
        }
    };
    for j in 0..=i {
        tau[j] += column(j).dot(&force);
    }
}
