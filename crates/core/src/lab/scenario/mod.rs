//! Scenarios: everything one run of the lab takes (robot, plant, controller, reference, timing,
//! initial state), as a serde value that instructors keep in JSON files and `idlab simulate`
//! builds from its flags.
//!
//! ```
//! use idlab_core::lab::scenario::Scenario;
//! let s = Scenario::from_json(r#"{
//!     "robot": "scara-vertical",
//!     "controller": { "kind": "computed-torque", "wn": [5, 5, 5] },
//!     "reference": { "circle": { "center": [0.6, 0.2], "radius": 0.15, "period_s": 4 } },
//!     "control_period_s": 0.01,
//!     "duration_s": 0.5
//! }"#).unwrap();
//! let session = s.run().unwrap();
//! assert!(session.error().is_none());
//! assert_eq!(session.log().len(), 50);
//! ```
//!
//! Every field has a default ([`Scenario::default`]: the lab's vertical SCARA on SimTwo's plant,
//! computed torque with wn = 5, the set point (0.6, 0.4, 0) m from q = 0, 1 ms physics, 40 ms
//! control, 5 s); unknown keys are an error that names them. [`Scenario::build`] checks every
//! value and names the one that is wrong, e.g. `reference.circle.radius must be a finite number
//! > 0, got -1`; unreachable points are found before the run and named.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;
use core::str::FromStr;

use crate::algorithm::scara_ik::Elbow;
use crate::control::{
    ComputedTorque, Controller, Derivative, GravityCompensation, PdGravity, Pid, PidGains,
    TaskSpace,
};
use crate::model::presets::{self, Orientation, PlantOptions};
use crate::model::ModelError;
use crate::model::Robot;
use crate::reference::ReferenceError;
use crate::reference::{Reference, TaskPath};
use crate::sim::{Session, SessionConfig, SessionError};

/// The longest run a scenario may ask for, s (the log keeps every control sample of it).
pub const MAX_DURATION_S: f64 = 600.0;
/// Default natural frequency of the model-based controllers, rad/s.
pub const DEFAULT_WN: f64 = 5.0;
/// Default speed along a path, m/s.
pub const DEFAULT_PATH_SPEED: f64 = 0.1;

/// Why a scenario cannot be run. Each message names the field, as written in the JSON.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The JSON text is not a scenario (syntax, wrong type, unknown key: serde's message names
    /// it, with line and column).
    #[error("scenario: {message}")]
    Json {
        /// serde's message.
        message: String,
    },
    /// A name that is not one of the accepted ones.
    #[error("{field} must be one of {expected}, got {got:?}")]
    UnknownName {
        /// Which field.
        field: &'static str,
        /// The accepted names.
        expected: &'static str,
        /// The name given.
        got: String,
    },
    /// A number out of its range.
    #[error("{field} must be {rule}, got {value}")]
    BadValue {
        /// Which field, e.g. `reference.circle.radius`.
        field: String,
        /// What it must be.
        rule: &'static str,
        /// The value given.
        value: f64,
    },
    /// A vector of the wrong length.
    #[error("{field} has {got} values, expected {expected} ({per})")]
    WrongLength {
        /// Which field.
        field: &'static str,
        /// What one value is for, e.g. "one per joint".
        per: &'static str,
        /// Values needed.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// Two settings that do not go together.
    #[error("{field}: {message}")]
    Conflict {
        /// Which field.
        field: &'static str,
        /// Why.
        message: &'static str,
    },
    /// The reference cannot be followed (an unreachable point, named).
    #[error("{field}: {source}")]
    Reference {
        /// Which field, e.g. `reference.path`.
        field: &'static str,
        /// Why.
        source: ReferenceError,
    },
    /// The plant robot could not be made.
    #[error("plant: {0}")]
    Model(ModelError),
    /// The session refused its configuration.
    #[error("{0}")]
    Session(SessionError),
}

impl ScenarioError {
    /// The field the error is about (`duration_s`, `controller.wn`, `reference.circle.radius`,
    /// ...), if it is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::UnknownName { field, .. }
            | ScenarioError::WrongLength { field, .. }
            | ScenarioError::Conflict { field, .. }
            | ScenarioError::Reference { field, .. } => Some(field),
            ScenarioError::BadValue { field, .. } => Some(field),
            ScenarioError::Json { .. } | ScenarioError::Model(_) | ScenarioError::Session(_) => {
                None
            }
        }
    }
}

/// Which preset robot (the lab's SCARA, standing horizontal or vertical).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum RobotPreset {
    /// `scara-horizontal`: gravity along -z0.
    #[serde(rename = "scara-horizontal")]
    ScaraHorizontal,
    /// `scara-vertical`: gravity along -y0 (SimTwo's RotUp 90 deg).
    #[default]
    #[serde(rename = "scara-vertical")]
    ScaraVertical,
}

impl RobotPreset {
    /// The accepted names.
    pub const NAMES: &'static str = "scara-horizontal, scara-vertical";

    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            RobotPreset::ScaraHorizontal => "scara-horizontal",
            RobotPreset::ScaraVertical => "scara-vertical",
        }
    }

    /// How the SCARA stands.
    pub fn orientation(self) -> Orientation {
        match self {
            RobotPreset::ScaraHorizontal => Orientation::Horizontal,
            RobotPreset::ScaraVertical => Orientation::Vertical,
        }
    }
}

impl FromStr for RobotPreset {
    type Err = ScenarioError;
    fn from_str(s: &str) -> Result<RobotPreset, ScenarioError> {
        match s {
            "scara-horizontal" => Ok(RobotPreset::ScaraHorizontal),
            "scara-vertical" => Ok(RobotPreset::ScaraVertical),
            _ => Err(unknown("robot", RobotPreset::NAMES, s)),
        }
    }
}

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Independent joint PID on voltage (SimTwo's pidposition, every 10 ms).
    Pid,
    /// Computed torque with K0 = diag(wn^2), K1 = diag(2 wn).
    #[default]
    ComputedTorque,
    /// u = phi(q) only.
    Gravity,
    /// PD on the joint error plus phi(q), gains from wn at q0.
    PdGravity,
    /// Inverse dynamics with the outer loop in task space, wn per axis.
    TaskSpace,
}

impl ControllerKind {
    /// The accepted names.
    pub const NAMES: &'static str = "pid, computed-torque, gravity, pd-gravity, task-space";

    /// The controller's name as the command line writes it.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Pid => "pid",
            ControllerKind::ComputedTorque => "computed-torque",
            ControllerKind::Gravity => "gravity",
            ControllerKind::PdGravity => "pd-gravity",
            ControllerKind::TaskSpace => "task-space",
        }
    }
}

impl FromStr for ControllerKind {
    type Err = ScenarioError;
    fn from_str(s: &str) -> Result<ControllerKind, ScenarioError> {
        match s {
            "pid" => Ok(ControllerKind::Pid),
            "computed-torque" => Ok(ControllerKind::ComputedTorque),
            "gravity" => Ok(ControllerKind::Gravity),
            "pd-gravity" => Ok(ControllerKind::PdGravity),
            "task-space" => Ok(ControllerKind::TaskSpace),
            _ => Err(unknown("controller.kind", ControllerKind::NAMES, s)),
        }
    }
}

/// The PID's gain set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GainSet {
    /// The scene's Kp (3, 4, 5), Ki = 0 and the Kd that damps each joint's nominal model
    /// critically at q0 ([`PidGains::critically_damped`]).
    #[default]
    Default,
    /// The scene's own gains, Kd = (25, 50, 1) ([`PidGains::simtwo`]): unstable on joints 1
    /// and 2 at 10 ms in the faithful motor model.
    Simtwo,
}

impl GainSet {
    /// The accepted names.
    pub const NAMES: &'static str = "default, simtwo";
}

impl FromStr for GainSet {
    type Err = ScenarioError;
    fn from_str(s: &str) -> Result<GainSet, ScenarioError> {
        match s {
            "default" => Ok(GainSet::Default),
            "simtwo" => Ok(GainSet::Simtwo),
            _ => Err(unknown("controller.gains", GainSet::NAMES, s)),
        }
    }
}

fn unknown(field: &'static str, expected: &'static str, got: &str) -> ScenarioError {
    ScenarioError::UnknownName {
        field,
        expected,
        got: got.to_string(),
    }
}

/// The controller and its gains.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerSpec {
    /// Which controller (default computed torque).
    pub kind: ControllerKind,
    /// Natural frequencies, rad/s: per joint for computed torque and PD + gravity, per task
    /// axis (x, y, z) for task space; default 5 each. Not used by the PID and gravity-only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wn: Option<Vec<f64>>,
    /// The PID's gain set (default: the scene's Kp with critically damped Kd).
    pub gains: GainSet,
    /// PID proportional gains, V/rad or V/m, replacing the set's; with the default set, Kd is
    /// then the critically damped one for these Kp unless `kd` is given too.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<Vec<f64>>,
    /// PID integral gains, V/(rad s) (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ki: Option<Vec<f64>>,
    /// PID derivative gains, V s/rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<Vec<f64>>,
    /// The PID's derivative: `textbook` (difference over the 10 ms period, default) or
    /// `simtwo` (over the 1 ms physics step, SimTwo's quirk: ten times the nominal Kd).
    pub derivative: Derivative,
}

/// A circle in a plane of constant z.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Centre (x, y), m.
    pub center: [f64; 2],
    /// Height of the pen tip, m (default 0: pen up).
    #[serde(default)]
    pub z: f64,
    /// Radius, m.
    pub radius: f64,
    /// Time of one turn, s.
    pub period_s: f64,
}

/// A polyline of tool points followed at a mean speed (what a drawing is).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// The vertices (x, y, z), m.
    pub points: Vec<[f64; 3]>,
    /// Mean speed along each segment, m/s (default 0.1).
    #[serde(default = "default_speed")]
    pub speed: f64,
}

fn default_speed() -> f64 {
    DEFAULT_PATH_SPEED
}

/// The desired motion. In JSON, one key: `{"target": [x, y, z]}`, `{"joint": [q1, q2, q3]}`,
/// `{"circle": {...}}` or `{"path": {...}}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceSpec {
    /// Hold a tool position (through the analytic IK with the scenario's elbow), m.
    Target([f64; 3]),
    /// Hold joint values, rad or m.
    Joint(Vec<f64>),
    /// Trace a circle.
    Circle(CircleSpec),
    /// Follow a polyline.
    Path(PathSpec),
}

impl Default for ReferenceSpec {
    /// The lab's set point (0.6, 0.4, 0) m.
    fn default() -> ReferenceSpec {
        ReferenceSpec::Target([0.6, 0.4, 0.0])
    }
}

/// Everything one run takes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Free text for the instructor's notes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The robot (default `scara-vertical`).
    pub robot: RobotPreset,
    /// The plant's unmodelled effects (default SimTwo's scene: g = 9.81, Coulomb friction on,
    /// no payload). Ignored with `exact_model`.
    pub plant: PlantOptions,
    /// Makes the plant the controller's own model: g = 9.8, no friction, no payload.
    pub exact_model: bool,
    /// The controller.
    pub controller: ControllerSpec,
    /// The desired motion (default the set point (0.6, 0.4, 0) m).
    pub reference: ReferenceSpec,
    /// Arm solution of the task-space references (default `negative`, the lab script's).
    pub elbow: Elbow,
    /// Physics step, s (default 0.001).
    pub dt_s: f64,
    /// Control period of every controller but the PID (which runs every 10 ms), s
    /// (default 0.04, SimTwo's script).
    pub control_period_s: f64,
    /// Length of the run, s (default 5).
    pub duration_s: f64,
    /// Initial joint values, at rest (default zero).
    pub q0: Vec<f64>,
}

impl Default for Scenario {
    fn default() -> Scenario {
        Scenario {
            description: None,
            robot: RobotPreset::ScaraVertical,
            plant: PlantOptions::default(),
            exact_model: false,
            controller: ControllerSpec::default(),
            reference: ReferenceSpec::default(),
            elbow: Elbow::Negative,
            dt_s: 1e-3,
            control_period_s: 0.04,
            duration_s: 5.0,
            q0: vec![0.0; 3],
        }
    }
}

fn bad(field: &str, rule: &'static str, value: f64) -> ScenarioError {
    ScenarioError::BadValue {
        field: field.to_string(),
        rule,
        value,
    }
}

fn check_positive(field: &str, value: f64) -> Result<(), ScenarioError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(bad(field, "a finite number > 0", value))
    }
}

fn check_finite(field: &str, values: &[f64]) -> Result<(), ScenarioError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(bad(field, "finite", v)),
        None => Ok(()),
    }
}

fn check_len(
    field: &'static str,
    per: &'static str,
    values: &[f64],
    n: usize,
) -> Result<(), ScenarioError> {
    if values.len() == n {
        Ok(())
    } else {
        Err(ScenarioError::WrongLength {
            field,
            per,
            expected: n,
            got: values.len(),
        })
    }
}

impl Scenario {
    /// A scenario from its JSON text.
    pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
        serde_json::from_str(text).map_err(|e| ScenarioError::Json {
            message: e.to_string(),
        })
    }

    /// The scenario as JSON text.
    pub fn to_json(&self) -> String {
        // A struct of plain values always serialises.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The plant's options after `exact_model`.
    pub fn plant_options(&self) -> PlantOptions {
        if self.exact_model {
            PlantOptions::exact()
        } else {
            self.plant
        }
    }

    /// The period at which the controller samples (and the log records), s: 10 ms for the PID,
    /// `control_period_s` for the others.
    pub fn sample_period_s(&self) -> f64 {
        match self.controller.kind {
            ControllerKind::Pid => Pid::new(PidGains::simtwo()).period_s,
            _ => self.control_period_s,
        }
    }

    /// The controller's model, the plant, the controller, the reference and the configuration,
    /// all checked, as a session at rest at `q0`.
    pub fn build(&self) -> Result<Session, ScenarioError> {
        self.check_timing()?;
        let samples = libm::ceil(self.duration_s / self.sample_period_s()) as usize;
        self.build_with_log(samples + 2)
    }

    /// [`Scenario::build`] with a log of `log_capacity` control samples (a ring: the oldest
    /// go first), for front ends that run on past `duration_s`.
    pub fn build_with_log(&self, log_capacity: usize) -> Result<Session, ScenarioError> {
        self.check_timing()?;
        let orientation = self.robot.orientation();
        let model = presets::scara_model(orientation);
        let n = model.dof();
        check_len("q0", "one per joint", &self.q0, n)?;
        check_finite("q0", &self.q0)?;
        let plant = self.make_plant(orientation)?;
        let controller = self.make_controller(&model)?;
        let reference = self.make_reference(&model)?;
        let config = SessionConfig {
            dt_s: self.dt_s,
            control_period_s: self.control_period_s,
            log_capacity,
            ..SessionConfig::default()
        };
        Session::new(plant, model, controller, reference, config, &self.q0)
            .map_err(ScenarioError::Session)
    }

    /// [`Scenario::build`], then runs for `duration_s`. A run that diverges stops early and
    /// keeps its error in [`Session::error`]; the log holds every control sample up to then.
    pub fn run(&self) -> Result<Session, ScenarioError> {
        let mut session = self.build()?;
        // The error stays in the session.
        let _ = session.run_for(self.duration_s);
        Ok(session)
    }

    fn check_timing(&self) -> Result<(), ScenarioError> {
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= 0.01) {
            return Err(bad("dt_s", "in (0, 0.01] s", self.dt_s));
        }
        let p = self.control_period_s;
        if !(p.is_finite() && p >= self.dt_s * 0.999 && p <= 1.0) {
            return Err(bad("control_period_s", "between dt_s and 1 s", p));
        }
        if !(self.duration_s.is_finite()
            && self.duration_s > 0.0
            && self.duration_s <= MAX_DURATION_S)
        {
            return Err(bad("duration_s", "in (0, 600] s", self.duration_s));
        }
        Ok(())
    }

    fn make_plant(&self, orientation: Orientation) -> Result<Robot, ScenarioError> {
        let p = self.plant;
        if !(p.g.is_finite() && p.g >= 0.0) {
            return Err(bad("plant.g", "a finite number >= 0", p.g));
        }
        if !(p.payload_kg.is_finite() && p.payload_kg >= 0.0) {
            return Err(bad(
                "plant.payload_kg",
                "a finite number >= 0",
                p.payload_kg,
            ));
        }
        if self.exact_model && p.payload_kg != 0.0 {
            return Err(ScenarioError::Conflict {
                field: "plant.payload_kg",
                message: "exact_model makes the plant the controller's model, which has no payload",
            });
        }
        presets::scara_plant(orientation, self.plant_options()).map_err(ScenarioError::Model)
    }

    fn make_controller(&self, model: &Robot) -> Result<Controller, ScenarioError> {
        let c = &self.controller;
        let n = model.dof();
        let wn = match &c.wn {
            Some(wn) => {
                if matches!(c.kind, ControllerKind::TaskSpace) {
                    check_len("controller.wn", "one per task axis x, y, z", wn, 3)?;
                } else {
                    check_len("controller.wn", "one per joint", wn, n)?;
                }
                for &w in wn {
                    check_positive("controller.wn", w)?;
                }
                wn.clone()
            }
            None => vec![DEFAULT_WN; n],
        };
        for (field, gains) in [
            ("controller.kp", &c.kp),
            ("controller.ki", &c.ki),
            ("controller.kd", &c.kd),
        ] {
            if let Some(g) = gains {
                check_len(field, "one per joint", g, n)?;
                if let Some(&v) = g.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                    return Err(bad(field, "a finite number >= 0", v));
                }
            }
        }
        Ok(match c.kind {
            ControllerKind::Pid => {
                let mut gains = match (c.gains, &c.kp) {
                    (GainSet::Default, Some(kp)) => {
                        PidGains::critically_damped(model, kp, &self.q0)
                    }
                    (GainSet::Default, None) => {
                        PidGains::critically_damped(model, &PidGains::simtwo().kp, &self.q0)
                    }
                    (GainSet::Simtwo, kp) => {
                        let mut g = PidGains::simtwo();
                        if let Some(kp) = kp {
                            g.kp.clone_from(kp);
                        }
                        g
                    }
                };
                if let Some(ki) = &c.ki {
                    gains.ki.clone_from(ki);
                }
                if let Some(kd) = &c.kd {
                    gains.kd.clone_from(kd);
                }
                let mut pid = Pid::new(gains);
                pid.derivative = c.derivative;
                pid.physics_dt_s = self.dt_s;
                Controller::Pid(pid)
            }
            ControllerKind::ComputedTorque => Controller::ComputedTorque(ComputedTorque::new(&wn)),
            ControllerKind::Gravity => Controller::Gravity(GravityCompensation),
            ControllerKind::PdGravity => {
                Controller::PdGravity(PdGravity::from_wn(model, &wn, &self.q0))
            }
            ControllerKind::TaskSpace => {
                Controller::TaskSpace(TaskSpace::new([wn[0], wn[1], wn[2]], n))
            }
        })
    }

    fn make_reference(&self, model: &Robot) -> Result<Reference, ScenarioError> {
        let n = model.dof();
        match &self.reference {
            ReferenceSpec::Target(p) => {
                check_finite("reference.target", p)?;
                Reference::task(model, TaskPath::SetPoint(*p), self.elbow).map_err(|source| {
                    ScenarioError::Reference {
                        field: "reference.target",
                        source,
                    }
                })
            }
            ReferenceSpec::Joint(q) => {
                check_len("reference.joint", "one per joint", q, n)?;
                check_finite("reference.joint", q)?;
                Reference::joint_set_point(model, q).map_err(|source| ScenarioError::Reference {
                    field: "reference.joint",
                    source,
                })
            }
            ReferenceSpec::Circle(c) => {
                check_finite("reference.circle.center", &c.center)?;
                check_finite("reference.circle.z", &[c.z])?;
                check_positive("reference.circle.radius", c.radius)?;
                check_positive("reference.circle.period_s", c.period_s)?;
                let path = TaskPath::Circle {
                    center: c.center,
                    z: c.z,
                    radius: c.radius,
                    period_s: c.period_s,
                };
                Reference::task(model, path, self.elbow).map_err(|source| {
                    ScenarioError::Reference {
                        field: "reference.circle",
                        source,
                    }
                })
            }
            ReferenceSpec::Path(p) => {
                if p.points.len() < 2 {
                    return Err(ScenarioError::Reference {
                        field: "reference.path.points",
                        source: ReferenceError::TooFewPoints {
                            got: p.points.len(),
                        },
                    });
                }
                for (i, point) in p.points.iter().enumerate() {
                    if point.iter().any(|v| !v.is_finite()) {
                        return Err(ScenarioError::BadValue {
                            field: format!("reference.path.points[{}]", i + 1),
                            rule: "finite",
                            value: point
                                .iter()
                                .copied()
                                .find(|v| !v.is_finite())
                                .unwrap_or(f64::NAN),
                        });
                    }
                }
                check_positive("reference.path.speed", p.speed)?;
                let path = TaskPath::Polyline {
                    points: p.points.clone(),
                    speed: p.speed,
                    times: Vec::new(),
                };
                Reference::task(model, path, self.elbow).map_err(|source| {
                    ScenarioError::Reference {
                        field: "reference.path",
                        source,
                    }
                })
            }
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::control::Controller;

    fn error_of(s: &Scenario) -> ScenarioError {
        match s.build() {
            Ok(_) => panic!("{s:?} should not build"),
            Err(e) => e,
        }
    }

    #[test]
    fn the_default_builds_the_lab_set_point() {
        let s = Scenario::default();
        let session = s.build().unwrap();
        assert_eq!(session.plant().name(), "scara-vertical");
        assert!(matches!(session.controller(), Controller::ComputedTorque(c) if c.wn == [5.0; 3]));
        assert_eq!(session.config().control_period_s, 0.04);
        assert_eq!(session.config().log_capacity, 125 + 2);
        // SimTwo's plant: g = 9.81 with friction; the model: the script's 9.8.
        assert!((session.plant().gravity().norm() - 9.81).abs() < 1e-12);
        assert!((session.model().gravity().norm() - 9.8).abs() < 1e-12);
        assert_eq!(session.plant().links()[0].motor.coulomb, 0.03);
    }

    #[test]
    fn an_empty_object_is_the_default_and_json_round_trips() {
        assert_eq!(Scenario::from_json("{}").unwrap(), Scenario::default());
        let s = Scenario {
            description: Some("circle".into()),
            robot: RobotPreset::ScaraHorizontal,
            exact_model: true,
            controller: ControllerSpec {
                kind: ControllerKind::Pid,
                gains: GainSet::Simtwo,
                kd: Some(vec![1.0, 2.0, 0.5]),
                derivative: Derivative::Simtwo,
                ..ControllerSpec::default()
            },
            reference: ReferenceSpec::Circle(CircleSpec {
                center: [0.6, 0.2],
                z: 0.0,
                radius: 0.15,
                period_s: 4.0,
            }),
            elbow: Elbow::Positive,
            ..Scenario::default()
        };
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }

    #[test]
    fn json_names_and_shapes() {
        let s = Scenario::from_json(
            r#"{"robot": "scara-horizontal", "plant": {"payload_kg": 0.1},
                "controller": {"kind": "pd-gravity", "wn": [2, 3, 4]},
                "reference": {"path": {"points": [[0.6, 0.4, 0], [0.7, 0.3, 0]]}},
                "elbow": "positive", "q0": [0.1, -0.2, 0]}"#,
        )
        .unwrap();
        assert_eq!(s.robot, RobotPreset::ScaraHorizontal);
        assert_eq!(s.plant.payload_kg, 0.1);
        assert_eq!(s.plant.g, 9.81, "the rest of plant keeps its defaults");
        assert_eq!(s.controller.kind, ControllerKind::PdGravity);
        assert!(matches!(&s.reference, ReferenceSpec::Path(p) if p.speed == DEFAULT_PATH_SPEED));
        let session = s.build().unwrap();
        assert!((session.plant().links()[2].mass - 0.2).abs() < 1e-12);
        assert!((session.model().links()[2].mass - 0.1).abs() < 1e-12);
    }

    #[test]
    fn unknown_keys_are_named() {
        for (text, key) in [
            (r#"{"durtion_s": 3}"#, "durtion_s"),
            (
                r#"{"controller": {"kind": "pid", "gain": "simtwo"}}"#,
                "gain",
            ),
            (r#"{"plant": {"friction": true}}"#, "friction"),
            (
                r#"{"reference": {"circle": {"center": [0.6, 0.2], "radius": 0.1, "period_s": 4, "r": 1}}}"#,
                "r",
            ),
        ] {
            let e = Scenario::from_json(text).unwrap_err().to_string();
            assert!(
                e.contains(key) && e.contains("unknown field"),
                "{text}: {e}"
            );
        }
        let e = Scenario::from_json(r#"{"reference": {"square": 1}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("square"), "{e}");
        let e = Scenario::from_json(r#"{"controller": {"kind": "lqr"}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lqr"), "{e}");
    }

    #[test]
    fn bad_values_name_their_field() {
        let circle = |radius, period_s| {
            ReferenceSpec::Circle(CircleSpec {
                center: [0.6, 0.2],
                z: 0.0,
                radius,
                period_s,
            })
        };
        let cases: Vec<(Scenario, &str)> = vec![
            (
                Scenario {
                    duration_s: -1.0,
                    ..Scenario::default()
                },
                "duration_s must be",
            ),
            (
                Scenario {
                    duration_s: 1e4,
                    ..Scenario::default()
                },
                "duration_s must be",
            ),
            (
                Scenario {
                    control_period_s: 0.0,
                    ..Scenario::default()
                },
                "control_period_s must be",
            ),
            (
                Scenario {
                    dt_s: f64::NAN,
                    ..Scenario::default()
                },
                "dt_s must be",
            ),
            (
                Scenario {
                    q0: vec![0.0; 2],
                    ..Scenario::default()
                },
                "q0 has 2 values, expected 3",
            ),
            (
                Scenario {
                    reference: circle(-0.1, 4.0),
                    ..Scenario::default()
                },
                "reference.circle.radius must be a finite number > 0, got -0.1",
            ),
            (
                Scenario {
                    reference: circle(0.1, 0.0),
                    ..Scenario::default()
                },
                "reference.circle.period_s must be",
            ),
            (
                Scenario {
                    reference: circle(0.5, 4.0),
                    ..Scenario::default()
                },
                "reference.circle: circle point",
            ),
            (
                Scenario {
                    reference: ReferenceSpec::Target([1.2, 0.0, 0.0]),
                    ..Scenario::default()
                },
                "reference.target: set point (1.2, 0, 0) m is unreachable",
            ),
            (
                Scenario {
                    reference: ReferenceSpec::Joint(vec![0.0]),
                    ..Scenario::default()
                },
                "reference.joint has 1 values",
            ),
            (
                Scenario {
                    reference: ReferenceSpec::Path(PathSpec {
                        points: vec![[0.6, 0.4, 0.0], [0.1, 0.0, 0.0]],
                        speed: 0.1,
                    }),
                    ..Scenario::default()
                },
                "reference.path: point 2 (0.1, 0, 0) m is unreachable",
            ),
            (
                Scenario {
                    reference: ReferenceSpec::Path(PathSpec {
                        points: vec![[0.6, 0.4, 0.0]],
                        speed: 0.1,
                    }),
                    ..Scenario::default()
                },
                "reference.path.points: a path needs at least 2 points",
            ),
            (
                Scenario {
                    reference: ReferenceSpec::Path(PathSpec {
                        points: vec![[0.6, 0.4, 0.0], [0.7, 0.3, 0.0]],
                        speed: 0.0,
                    }),
                    ..Scenario::default()
                },
                "reference.path.speed must be",
            ),
            (
                Scenario {
                    controller: ControllerSpec {
                        wn: Some(vec![5.0, 5.0]),
                        ..ControllerSpec::default()
                    },
                    ..Scenario::default()
                },
                "controller.wn has 2 values, expected 3",
            ),
            (
                Scenario {
                    controller: ControllerSpec {
                        wn: Some(vec![5.0, -5.0, 5.0]),
                        ..ControllerSpec::default()
                    },
                    ..Scenario::default()
                },
                "controller.wn must be a finite number > 0, got -5",
            ),
            (
                Scenario {
                    controller: ControllerSpec {
                        kind: ControllerKind::Pid,
                        kp: Some(vec![1.0, f64::INFINITY, 1.0]),
                        ..ControllerSpec::default()
                    },
                    ..Scenario::default()
                },
                "controller.kp must be",
            ),
            (
                Scenario {
                    plant: PlantOptions {
                        payload_kg: -0.1,
                        ..PlantOptions::default()
                    },
                    ..Scenario::default()
                },
                "plant.payload_kg must be",
            ),
            (
                Scenario {
                    exact_model: true,
                    plant: PlantOptions {
                        payload_kg: 0.1,
                        ..PlantOptions::default()
                    },
                    ..Scenario::default()
                },
                "plant.payload_kg: exact_model",
            ),
        ];
        for (s, expected) in cases {
            let e = error_of(&s).to_string();
            assert!(
                e.starts_with(expected),
                "{e:?} should start with {expected:?}"
            );
        }
    }

    #[test]
    fn pid_gains_and_options() {
        let s = Scenario {
            controller: ControllerSpec {
                kind: ControllerKind::Pid,
                ..ControllerSpec::default()
            },
            ..Scenario::default()
        };
        let session = s.build().unwrap();
        let model = presets::scara_model(Orientation::Vertical);
        let expected = PidGains::critically_damped(&model, &[3.0, 4.0, 5.0], &[0.0; 3]);
        assert!(
            matches!(session.controller(), Controller::Pid(p) if p.gains == expected && p.derivative == Derivative::Textbook)
        );
        // 10 ms samples over 5 s.
        assert_eq!(session.config().log_capacity, 502);

        let s = Scenario {
            controller: ControllerSpec {
                kind: ControllerKind::Pid,
                gains: GainSet::Simtwo,
                ki: Some(vec![0.5, 0.5, 0.5]),
                derivative: Derivative::Simtwo,
                ..ControllerSpec::default()
            },
            ..Scenario::default()
        };
        let session = s.build().unwrap();
        match session.controller() {
            Controller::Pid(p) => {
                assert_eq!(p.gains.kd, [25.0, 50.0, 1.0]);
                assert_eq!(p.gains.ki, [0.5; 3]);
                assert_eq!(p.derivative, Derivative::Simtwo);
            }
            other => panic!("{other:?}"),
        }
        // Explicit Kp with the default set: Kd follows it.
        let s = Scenario {
            controller: ControllerSpec {
                kind: ControllerKind::Pid,
                kp: Some(vec![6.0, 8.0, 10.0]),
                ..ControllerSpec::default()
            },
            ..Scenario::default()
        };
        let expected = PidGains::critically_damped(&model, &[6.0, 8.0, 10.0], &[0.0; 3]);
        assert!(
            matches!(s.build().unwrap().controller(), Controller::Pid(p) if p.gains == expected)
        );
    }

    #[test]
    fn exact_model_plant_equals_the_model() {
        let s = Scenario {
            exact_model: true,
            ..Scenario::default()
        };
        let session = s.build().unwrap();
        assert_eq!(session.plant().gravity(), session.model().gravity());
        assert!(session
            .plant()
            .links()
            .iter()
            .all(|l| l.motor.coulomb == 0.0));
    }

    #[test]
    fn the_log_holds_the_whole_run() {
        let s = Scenario {
            duration_s: 0.4,
            control_period_s: 0.01,
            ..Scenario::default()
        };
        let session = s.run().unwrap();
        assert!(session.error().is_none());
        assert_eq!(session.log().len(), 40);
        assert_eq!(session.steps(), 400);
        assert_eq!(session.log().row(0)[0], 0.0);
    }
}
