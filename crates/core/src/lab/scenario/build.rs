//! Building a session from a scenario: each part made once and checked once (the timing by
//! [`SessionConfig::validate`], the reference by [`Reference::task`]), errors named by field.

use alloc::format;
use alloc::string::ToString;
use alloc::vec;
use alloc::vec::Vec;

use super::{
    ControllerKind, GainSet, ReferenceSpec, Scenario, ScenarioError, DEFAULT_WN, DURATION_RULE,
    MAX_DURATION_S,
};
use crate::control::{
    ComputedTorque, Controller, GravityCompensation, PdGravity, Pid, PidGains, TaskSpace,
};
use crate::model::presets::{self, Orientation};
use crate::model::{bounds, JointKind, Robot};
use crate::reference::{Reference, ReferenceError, TaskPath};
use crate::sim::{Session, SessionConfig, SessionError};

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

/// The shortest circle period, s: faster than this no arm of the lab follows.
pub const CIRCLE_PERIOD_MIN_S: f64 = 0.1;
/// The accepted path speeds, m/s.
pub const PATH_SPEED_M_S: (f64, f64) = (1e-4, 10.0);
/// The rule of the run's length in physics steps, as its error states it.
pub const STEPS_RULE: &str = "at most 1e7 physics steps (duration_s / dt_s)";
/// The rule of the run's length in log rows, as its error states it.
pub const ROWS_RULE: &str = "at most 600000 control samples (duration_s / control period)";

/// Joint values inside each link's limits, and revolute ones within
/// [`bounds::JOINT_ANGLE_MAX_RAD`].
fn check_joints(field: &str, model: &Robot, q: &[f64]) -> Result<(), ScenarioError> {
    for (k, (link, &v)) in model.links().iter().zip(q).enumerate() {
        let (lo, hi) = match (link.limits, link.joint) {
            (Some(l), _) => (l.min, l.max),
            (None, JointKind::Revolute) => {
                (-bounds::JOINT_ANGLE_MAX_RAD, bounds::JOINT_ANGLE_MAX_RAD)
            }
            (None, JointKind::Prismatic) => (-bounds::LENGTH_MAX_M, bounds::LENGTH_MAX_M),
        };
        if !bounds::within(v, lo, hi) {
            return Err(ScenarioError::BadValue {
                field: format!("{field}[{k}] (joint limits [{lo}, {hi}])"),
                rule: "within the joint's limits",
                value: v,
            });
        }
    }
    Ok(())
}

impl Scenario {
    /// The controller's model, the plant, the controller, the reference and the configuration,
    /// all checked, as a session at rest at `q0`.
    pub fn build(&self) -> Result<Session, ScenarioError> {
        self.check_timing()?;
        // Bounded by check_timing: at most bounds::MAX_LOG_ROWS.
        let samples = crate::math::ceil(self.duration_s / self.sample_period_s()) as usize;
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
        check_joints("q0", &model, &self.q0)?;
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
        self.run_built(&mut session);
        Ok(session)
    }

    /// Runs a session built from this scenario for `duration_s`. A divergence stops it early;
    /// its error stays in [`Session::error`] (and is returned again by every later step).
    pub fn run_built(&self, session: &mut Session) {
        if let Err(e) = session.run_for(self.duration_s) {
            debug_assert_eq!(session.error(), Some(&e));
        }
    }

    /// The timing, by the session's own rules ([`SessionConfig::validate`]), named by the
    /// scenario's fields; then the run's length.
    fn check_timing(&self) -> Result<(), ScenarioError> {
        let config = SessionConfig {
            dt_s: self.dt_s,
            control_period_s: self.control_period_s,
            ..SessionConfig::default()
        };
        if let Err(SessionError::BadConfig { name, rule, value }) = config.validate() {
            let field = match name {
                "dt" => "dt_s",
                "control period" => "control_period_s",
                other => other,
            };
            return Err(bad(field, rule, value));
        }
        if !(self.duration_s.is_finite()
            && self.duration_s > 0.0
            && self.duration_s <= MAX_DURATION_S)
        {
            return Err(bad("duration_s", DURATION_RULE, self.duration_s));
        }
        if self.duration_s / self.dt_s > bounds::MAX_STEPS_PER_RUN {
            return Err(bad("duration_s", STEPS_RULE, self.duration_s));
        }
        if self.duration_s / self.sample_period_s() + 2.0 > bounds::MAX_LOG_ROWS as f64 {
            return Err(bad("duration_s", ROWS_RULE, self.duration_s));
        }
        Ok(())
    }

    fn make_plant(&self, orientation: Orientation) -> Result<Robot, ScenarioError> {
        let p = self.plant;
        if !bounds::within(p.g, 0.0, bounds::G_MAX) {
            return Err(bad("plant.g", "in [0, 100] m/s^2", p.g));
        }
        if !bounds::within(p.payload_kg, 0.0, bounds::PAYLOAD_MAX_KG) {
            return Err(bad("plant.payload_kg", "in [0, 5] kg", p.payload_kg));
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
                    if w > bounds::WN_MAX {
                        return Err(bad("controller.wn", "at most 100 rad/s", w));
                    }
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
                if let Some(&v) = g.iter().find(|v| **v > bounds::GAIN_MAX) {
                    return Err(bad(field, "at most 1e4", v));
                }
            }
        }
        Ok(match c.kind {
            ControllerKind::Pid => {
                let mut gains = match (c.gains, &c.kp) {
                    (GainSet::CriticallyDamped, Some(kp)) => {
                        PidGains::critically_damped(model, kp, &self.q0)
                    }
                    (GainSet::CriticallyDamped, None) => {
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
                pid.derivative = c.derivative.unwrap_or(c.gains.derivative());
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
                check_joints("reference.joint", model, q)?;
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
                if c.period_s < CIRCLE_PERIOD_MIN_S {
                    return Err(bad(
                        "reference.circle.period_s",
                        "at least 0.1 s",
                        c.period_s,
                    ));
                }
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
                if p.points.len() > bounds::MAX_PATH_POINTS {
                    return Err(bad(
                        "reference.path.points",
                        "at most 100000 points",
                        p.points.len() as f64,
                    ));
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
                if !(PATH_SPEED_M_S.0..=PATH_SPEED_M_S.1).contains(&p.speed) {
                    return Err(bad("reference.path.speed", "in [1e-4, 10] m/s", p.speed));
                }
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
