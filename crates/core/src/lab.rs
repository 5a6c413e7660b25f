//! The lab's sheet: SimTwo's cells and buttons over a [`Session`], with their semantics and
//! their checks, so that the page (and any other front end) only binds widgets to it.
//!
//! A cell edit is checked at once: a non-number, an out-of-range value or an unreachable point
//! is refused with a [`CellError`] that names the cell and says why, and the last good value
//! stays in force. Buttons keep SimTwo's meaning: ID on switches the joint PIDs off; Change Ref
//! re-reads wn and the set point; Zero, Up, Down and DK put the PIDs back on towards a joint
//! target; the manual [Set] buttons switch the PIDs off and give a one-period pulse.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::control::{
    CommandKind, ComputedTorque, Controller, GravityCompensation, Manual, Pid, PidGains,
};
use crate::ik::{Elbow, Scara};
use crate::presets::{self, Orientation, PlantOptions};
use crate::reference::{Reference, TaskPath};
use crate::robot::Robot;
use crate::session::{Session, SessionConfig, SessionError};
use crate::workspace::Workspace;

/// Largest accepted natural frequency, rad/s.
pub const WN_MAX: f64 = 40.0;
/// Largest accepted manual voltage magnitude, V (the supply clamps at 24 V anyway).
pub const VOLT_MAX: f64 = 100.0;
/// Largest accepted manual torque magnitude, N m or N.
pub const TORQUE_MAX: f64 = 100.0;
/// Largest payload, kg.
pub const PAYLOAD_MAX_KG: f64 = 5.0;
/// Control samples the lab's log keeps (at 40 ms, over 13 minutes).
pub const LOG_CAPACITY: usize = 20_000;
/// SimTwo's Kp for the joint PIDs (V/rad, V/m).
pub const PID_KP: [f64; 3] = [3.0, 4.0, 5.0];

/// A refused cell edit or button press: which cell and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{cell}: {message}")]
pub struct CellError {
    /// The cell's id on the page (e.g. `wn-2`).
    pub cell: String,
    /// Why it was refused.
    pub message: String,
}

fn cell_error(cell: &str, message: impl Into<String>) -> CellError {
    CellError {
        cell: String::from(cell),
        message: message.into(),
    }
}

/// Who drives the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Independent joint PIDs towards a joint target.
    Pid,
    /// Inverse dynamics (computed torque, or gravity only).
    InverseDynamics,
    /// PIDs off after a manual pulse: the motors sit at 0 V.
    Manual,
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
}

impl Default for Cells {
    /// SimTwo's sheet defaults.
    fn default() -> Cells {
        Cells {
            setpoint: [0.6, 0.4, 0.0],
            wn: [5.0; 3],
            dk: [50.0, -20.0, 0.12],
            ik: [0.6, 0.2, 0.0],
            volt: [20.0, 20.0, -30.0],
            torque: [20.0, 20.0, -30.0],
            pen_up: 0.0,
            pen_down: 0.075,
        }
    }
}

/// What the sheet shows, refreshed every control period.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Readouts {
    /// Simulated time, s.
    pub t_s: f64,
    /// Measured q1, q2 (deg) and q3 (m).
    pub q: [f64; 3],
    /// Measured pen position, m.
    pub pen: [f64; 3],
    /// q - q_d: deg, deg, m.
    pub error: [f64; 3],
    /// r = qdd_d + K0 q_d + K1 qd_d of inverse dynamics (towards the set point in force).
    pub r: [f64; 3],
    /// aq of inverse dynamics.
    pub aq: [f64; 3],
    /// u of inverse dynamics (what ID applies, or would apply while it is off).
    pub u: [f64; 3],
    /// M(q), rows.
    pub m: [[f64; 3]; 3],
    /// C(q, qd), rows.
    pub c: [[f64; 3]; 3],
    /// B, rows.
    pub b: [[f64; 3]; 3],
    /// phi(q).
    pub phi: [f64; 3],
    /// Motor voltages, V.
    pub voltage: [f64; 3],
    /// Motor currents, A.
    pub current: [f64; 3],
    /// True while inverse dynamics is on.
    pub id_on: bool,
    /// True while the pen touches the table.
    pub pen_touching: bool,
}

/// DK's answer: the pen's pose for the DK joints.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DkResult {
    /// Pen position, m.
    pub pen: [f64; 3],
    /// R03, rows.
    pub r03: [[f64; 3]; 3],
}

/// The lab: a session of the SCARA and the sheet that drives it.
#[derive(Debug, Clone)]
pub struct Lab {
    session: Session,
    orientation: Orientation,
    plant_options: PlantOptions,
    mode: Mode,
    gravity_only: bool,
    cells: Cells,
    /// wn and set point in force (read at ID on and Change Ref).
    active_wn: [f64; 3],
    active_setpoint: [f64; 3],
    pid_target: [f64; 3],
    dk: Option<DkResult>,
    ik: Option<[f64; 3]>,
    scara: Scara,
    sheet_ws: Workspace,
}

fn deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

fn parse(cell: &str, text: &str) -> Result<f64, CellError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| cell_error(cell, format!("{:?} is not a number", text.trim())))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(cell_error(cell, "must be a finite number"))
    }
}

impl Lab {
    /// The lab as SimTwo opens it: horizontal SCARA at q = 0, joint PIDs on, SimTwo's plant
    /// (Coulomb friction on), 40 ms control period.
    pub fn new() -> Lab {
        Lab::with(
            Orientation::Horizontal,
            PlantOptions::default(),
            SessionConfig::default(),
        )
    }

    /// A lab with another orientation, plant or timing.
    pub fn with(
        orientation: Orientation,
        plant_options: PlantOptions,
        config: SessionConfig,
    ) -> Lab {
        let model = presets::scara_model(orientation);
        let plant =
            presets::scara_plant(orientation, plant_options).unwrap_or_else(|_| model.clone());
        let scara = Scara::from_robot(&model).expect("the lab's robot is a SCARA");
        let q0 = [0.0; 3];
        let pid = Controller::Pid(Pid::new(PidGains::critically_damped(&model, &PID_KP, &q0)));
        let reference = Reference::JointSetPoint(q0.to_vec());
        let config = SessionConfig {
            log_capacity: LOG_CAPACITY,
            ..config
        };
        let session = Session::new(plant, model.clone(), pid, reference, config, &q0)
            .expect("the lab's session is valid");
        let cells = Cells::default();
        Lab {
            session,
            orientation,
            plant_options,
            mode: Mode::Pid,
            gravity_only: false,
            active_wn: cells.wn,
            active_setpoint: cells.setpoint,
            cells,
            pid_target: q0,
            dk: None,
            ik: None,
            scara,
            sheet_ws: Workspace::new(&model),
        }
    }

    // ----- cells -----

    /// Edits a cell by its page id (`setpoint-x`, `wn-1`, `dk-q2`, `ik-z`, `volt-3`,
    /// `torque-1`, `pen-up-value`, `pen-down-value`, `payload`, `control-period`) with the text
    /// typed. Refused edits leave the old value in force.
    pub fn set_cell(&mut self, id: &str, text: &str) -> Result<(), CellError> {
        let v = parse(id, text)?;
        let index = |prefix: &str| -> Option<usize> {
            id.strip_prefix(prefix)
                .and_then(|k| k.parse::<usize>().ok())
                .filter(|k| (1..=3).contains(k))
                .map(|k| k - 1)
        };
        let axis = |prefix: &str| -> Option<usize> {
            match id.strip_prefix(prefix) {
                Some("x") => Some(0),
                Some("y") => Some(1),
                Some("z") => Some(2),
                _ => None,
            }
        };
        if let Some(a) = axis("setpoint-") {
            let mut p = self.cells.setpoint;
            p[a] = v;
            self.check_reachable(id, p)?;
            self.cells.setpoint = p;
        } else if let Some(k) = index("wn-") {
            if !(v > 0.0 && v <= WN_MAX) {
                return Err(cell_error(
                    id,
                    format!("wn must be in (0, {WN_MAX}] rad/s, got {v}"),
                ));
            }
            self.cells.wn[k] = v;
        } else if let Some(k) = index("dk-q") {
            self.cells.dk[k] = v;
        } else if let Some(a) = axis("ik-") {
            self.cells.ik[a] = v;
        } else if let Some(k) = index("volt-") {
            if v.abs() > VOLT_MAX {
                return Err(cell_error(
                    id,
                    format!("voltage must be within +-{VOLT_MAX} V, got {v}"),
                ));
            }
            self.cells.volt[k] = v;
        } else if let Some(k) = index("torque-") {
            if v.abs() > TORQUE_MAX {
                return Err(cell_error(
                    id,
                    format!("torque must be within +-{TORQUE_MAX} N m, got {v}"),
                ));
            }
            self.cells.torque[k] = v;
        } else if id == "pen-up-value" || id == "pen-down-value" {
            if !(-0.2..=0.2).contains(&v) {
                return Err(cell_error(
                    id,
                    format!("pen travel must be within +-0.2 m, got {v}"),
                ));
            }
            if id == "pen-up-value" {
                self.cells.pen_up = v;
            } else {
                self.cells.pen_down = v;
            }
        } else if id == "payload" {
            if !(0.0..=PAYLOAD_MAX_KG).contains(&v) {
                return Err(cell_error(
                    id,
                    format!("payload must be in [0, {PAYLOAD_MAX_KG}] kg, got {v}"),
                ));
            }
            let options = PlantOptions {
                payload_kg: v,
                ..self.plant_options
            };
            self.apply_plant(options).map_err(|e| cell_error(id, e))?;
        } else if id == "control-period" {
            // Typed in milliseconds.
            if !(1.0..=100.0).contains(&v) {
                return Err(cell_error(
                    id,
                    format!("control period must be in [1, 100] ms, got {v}"),
                ));
            }
            self.session
                .set_control_period(v / 1000.0)
                .map_err(|e| cell_error(id, alloc::string::ToString::to_string(&e)))?;
        } else {
            return Err(cell_error(id, "no such cell"));
        }
        Ok(())
    }

    fn check_reachable(&self, id: &str, p: [f64; 3]) -> Result<(), CellError> {
        self.scara
            .inverse(p[0], p[1], p[2], Elbow::Negative)
            .map(|_| ())
            .map_err(|e| {
                cell_error(
                    id,
                    format!("set point ({}, {}, {}) m: {e}", p[0], p[1], p[2]),
                )
            })
    }

    // ----- buttons -----

    /// Presses a button by its page id: `id-toggle`, `change-ref`, `zero`, `pen-up`,
    /// `pen-down`, `dk-go`, `ik-go`, `volt-set-1..3`, `volt-stop`, `torque-set-1..3`,
    /// `torque-stop`, `trace-clear`.
    pub fn press(&mut self, id: &str) -> Result<(), CellError> {
        match id {
            "id-toggle" => {
                if self.mode == Mode::InverseDynamics {
                    self.pid_towards(self.setpoint_joints());
                } else {
                    self.read_reference();
                    self.inverse_dynamics_on();
                }
            }
            "change-ref" => {
                self.read_reference();
                match self.mode {
                    Mode::InverseDynamics => self.inverse_dynamics_on(),
                    _ => self.pid_towards(self.setpoint_joints()),
                }
            }
            "zero" => self.pid_towards([0.0; 3]),
            "pen-up" | "pen-down" => {
                let mut target = self.pid_target;
                if self.mode != Mode::Pid {
                    target = [
                        self.session.q()[0],
                        self.session.q()[1],
                        self.session.q()[2],
                    ];
                }
                target[2] = if id == "pen-up" {
                    self.cells.pen_up
                } else {
                    self.cells.pen_down
                };
                self.pid_towards(target);
            }
            "dk-go" => {
                let d = self.cells.dk;
                let q = [d[0] * PI / 180.0, d[1] * PI / 180.0, d[2]];
                crate::forward_kinematics(self.session.model(), &mut self.sheet_ws, &q);
                let r = self.sheet_ws.rot[3];
                let p = self.sheet_ws.pos[3];
                self.dk = Some(DkResult {
                    pen: [p.x, p.y, p.z],
                    r03: [
                        [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
                        [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
                        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
                    ],
                });
                self.pid_towards(q);
            }
            "ik-go" => {
                let p = self.cells.ik;
                match self.scara.inverse(p[0], p[1], p[2], Elbow::Negative) {
                    Ok(q) => self.ik = Some(q),
                    Err(e) => {
                        self.ik = None;
                        return Err(cell_error(
                            "ik",
                            format!("({}, {}, {}) m: {e}", p[0], p[1], p[2]),
                        ));
                    }
                }
            }
            "volt-stop" | "torque-stop" => {
                let kind = if id == "volt-stop" {
                    CommandKind::Voltage
                } else {
                    CommandKind::Torque
                };
                self.mode = Mode::Manual;
                self.session
                    .set_controller(Controller::Manual(Manual::hold(kind, &[0.0; 3])));
            }
            "trace-clear" => self.session.clear_trace(),
            _ => {
                let (kind, values, k) = if let Some(k) = id.strip_prefix("volt-set-") {
                    (CommandKind::Voltage, self.cells.volt, k)
                } else if let Some(k) = id.strip_prefix("torque-set-") {
                    (CommandKind::Torque, self.cells.torque, k)
                } else {
                    return Err(cell_error(id, "no such button"));
                };
                let k = k
                    .parse::<usize>()
                    .ok()
                    .filter(|k| (1..=3).contains(k))
                    .ok_or_else(|| cell_error(id, "no such button"))?;
                let mut pulse = [0.0; 3];
                pulse[k - 1] = values[k - 1];
                self.mode = Mode::Manual;
                self.session
                    .set_controller(Controller::Manual(Manual::pulse(kind, &pulse)));
            }
        }
        Ok(())
    }

    fn read_reference(&mut self) {
        self.active_wn = self.cells.wn;
        self.active_setpoint = self.cells.setpoint;
    }

    fn setpoint_joints(&self) -> [f64; 3] {
        let p = self.active_setpoint;
        // The set point was checked when it was typed.
        self.scara
            .inverse(p[0], p[1], p[2], Elbow::Negative)
            .unwrap_or([0.0; 3])
    }

    fn inverse_dynamics_on(&mut self) {
        let model = self.session.model().clone();
        if let Ok(r) = Reference::task(
            &model,
            TaskPath::SetPoint(self.active_setpoint),
            Elbow::Negative,
        ) {
            self.session.set_reference(r);
        }
        let controller = if self.gravity_only {
            Controller::Gravity(GravityCompensation)
        } else {
            Controller::ComputedTorque(ComputedTorque::new(&self.active_wn))
        };
        self.mode = Mode::InverseDynamics;
        self.session.set_controller(controller);
    }

    fn pid_towards(&mut self, target: [f64; 3]) {
        self.pid_target = target;
        self.session
            .set_reference(Reference::JointSetPoint(target.to_vec()));
        let model = self.session.model().clone();
        let gains = PidGains::critically_damped(&model, &PID_KP, &[0.0; 3]);
        self.mode = Mode::Pid;
        self.session
            .set_controller(Controller::Pid(Pid::new(gains)));
    }

    // ----- switches -----

    /// The Vertical switch: the robot and table turn about the base x axis (RotUp 90 deg) and
    /// the controller's phi(q) follows.
    pub fn set_vertical(&mut self, vertical: bool) {
        self.orientation = if vertical {
            Orientation::Vertical
        } else {
            Orientation::Horizontal
        };
        let model = presets::scara_model(self.orientation);
        let _ = self.session.set_model(model.clone());
        let _ = self.apply_plant(self.plant_options);
        // The current controller keeps running with the new model.
        match self.mode {
            Mode::InverseDynamics => self.inverse_dynamics_on(),
            Mode::Pid => self.pid_towards(self.pid_target),
            Mode::Manual => {}
        }
    }

    /// Gravity compensation only (u = phi(q)) while inverse dynamics is on.
    pub fn set_gravity_only(&mut self, on: bool) {
        self.gravity_only = on;
        if self.mode == Mode::InverseDynamics {
            self.inverse_dynamics_on();
        }
    }

    /// The plant's Coulomb friction on or off (the controller's model never has it).
    pub fn set_friction(&mut self, on: bool) {
        let options = PlantOptions {
            coulomb: on,
            ..self.plant_options
        };
        let _ = self.apply_plant(options);
    }

    fn apply_plant(&mut self, options: PlantOptions) -> Result<(), String> {
        let plant = presets::scara_plant(self.orientation, options)
            .map_err(|e| alloc::string::ToString::to_string(&e))?;
        self.session
            .set_plant(plant)
            .map_err(|e| alloc::string::ToString::to_string(&e))?;
        self.plant_options = options;
        Ok(())
    }

    /// The pen colour of new trace points.
    pub fn set_pen_color(&mut self, rgb: [u8; 3]) {
        self.session.set_pen_color(rgb);
    }

    /// Back to rest at q = 0 with the PIDs on; the cells and switches stay.
    pub fn reset(&mut self) {
        let _ = self.session.reset(&[0.0; 3]);
        self.session.set_force(None);
        self.pid_towards([0.0; 3]);
    }

    // ----- running -----

    /// Advances the simulation by `duration_s` of simulated time (whole physics steps). On
    /// divergence the session stops and the error is returned (and kept until [`Lab::reset`]).
    pub fn advance(&mut self, duration_s: f64) -> Result<(), SessionError> {
        self.session.run_for(duration_s)
    }

    /// The live values of the sheet at the current state.
    pub fn readouts(&mut self) -> Readouts {
        let q: Vec<f64> = self.session.q().to_vec();
        let qd: Vec<f64> = self.session.qd().to_vec();
        let q_d = self.session.reference_sample().q.clone();
        let model: Robot = self.session.model().clone();
        crate::dynamics(&model, &mut self.sheet_ws, &q, &qd);
        let ws = &self.sheet_ws;
        let rows = |m: &nalgebra::DMatrix<f64>| -> [[f64; 3]; 3] {
            [
                [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
            ]
        };
        let (m, c, b) = (rows(&ws.m), rows(&ws.c), rows(&ws.b));
        let phi = [ws.phi[0], ws.phi[1], ws.phi[2]];
        // Inverse dynamics' r, aq, u towards the set point in force, live or shadowed.
        let (r, aq, u) = match (self.mode, self.session.controller()) {
            (Mode::InverseDynamics, Controller::ComputedTorque(ct)) => {
                (to3(&ct.r), to3(&ct.aq), to3(&ct.u))
            }
            _ => {
                let sp = self.setpoint_joints();
                let mut r = [0.0; 3];
                let mut aq = [0.0; 3];
                for k in 0..3 {
                    let w = self.active_wn[k];
                    r[k] = w * w * sp[k];
                    aq[k] = -w * w * q[k] - 2.0 * w * qd[k] + r[k];
                }
                let mut u = [0.0; 3];
                crate::control::inner_loop_torque(ws, &qd, &aq, &mut u);
                if self.gravity_only {
                    u = phi;
                }
                (r, aq, u)
            }
        };
        let pen = self.session.pen_position();
        let motors = self.session.motors();
        Readouts {
            t_s: self.session.t_s(),
            q: [deg(q[0]), deg(q[1]), q[2]],
            pen: [pen.x, pen.y, pen.z],
            error: [deg(q[0] - q_d[0]), deg(q[1] - q_d[1]), q[2] - q_d[2]],
            r,
            aq,
            u,
            m,
            c,
            b,
            phi,
            voltage: [motors[0].voltage, motors[1].voltage, motors[2].voltage],
            current: [motors[0].current, motors[1].current, motors[2].current],
            id_on: self.mode == Mode::InverseDynamics,
            pen_touching: self.session.pen_touching(),
        }
    }

    /// Replaces the run with a scenario's (robot orientation, plant, controller, reference,
    /// timing, initial state); the sheet's mode follows the scenario's controller. On error the
    /// current run stays.
    #[cfg(feature = "serde")]
    pub fn load_scenario(
        &mut self,
        scenario: &crate::scenario::Scenario,
    ) -> Result<(), crate::scenario::ScenarioError> {
        use crate::scenario::ControllerKind;
        let session = scenario.build_with_log(LOG_CAPACITY)?;
        self.orientation = scenario.robot.orientation();
        self.plant_options = scenario.plant_options();
        self.mode = match scenario.controller.kind {
            ControllerKind::Pid => Mode::Pid,
            _ => Mode::InverseDynamics,
        };
        self.gravity_only = scenario.controller.kind == ControllerKind::Gravity;
        if let Some(wn) = scenario.controller.wn.as_deref().filter(|w| w.len() == 3) {
            self.active_wn = [wn[0], wn[1], wn[2]];
            self.cells.wn = self.active_wn;
        }
        if let Some(p) = session.reference().task_point(0.0) {
            self.active_setpoint = p;
            self.cells.setpoint = p;
        }
        self.pid_target = to3(&session.reference_sample().q);
        self.sheet_ws = Workspace::new(session.model());
        self.session = session;
        Ok(())
    }

    /// The session (log, trace, state).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The session, for external forces (the page's drag) and direct changes.
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// The cells as they stand.
    pub fn cells(&self) -> &Cells {
        &self.cells
    }

    /// Who drives the joints.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The orientation.
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// The plant's unmodelled effects.
    pub fn plant_options(&self) -> PlantOptions {
        self.plant_options
    }

    /// True while only gravity is compensated.
    pub fn gravity_only(&self) -> bool {
        self.gravity_only
    }

    /// The last DK answer.
    pub fn dk(&self) -> Option<&DkResult> {
        self.dk.as_ref()
    }

    /// The last IK answer (q1, q2 in rad, q3 in m).
    pub fn ik(&self) -> Option<[f64; 3]> {
        self.ik
    }

    /// The wn and set point in force.
    pub fn active(&self) -> ([f64; 3], [f64; 3]) {
        (self.active_wn, self.active_setpoint)
    }
}

impl Default for Lab {
    fn default() -> Lab {
        Lab::new()
    }
}

fn to3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}
