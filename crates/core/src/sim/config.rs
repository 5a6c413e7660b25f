//! A session's timing and bounds, the one copy of their rules, and why a session stops.

use alloc::string::String;

use crate::algorithm::DynamicsError;
use crate::model::bounds;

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
/// How early a periodic event (a controller's or a PID's sample) may fall due, s: one is due at
/// `t + SAMPLE_TOLERANCE_S >= next_s`, and a pulse lasts while `t + SAMPLE_TOLERANCE_S <
/// until_s`, so that an event falls on the step whose time is its due time even when the
/// clock's sum of steps rounds a little below it. Far below any physics step.
pub const SAMPLE_TOLERANCE_S: f64 = 1e-9;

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
    /// A controller gave a command that is not a finite number.
    #[error(
        "at t = {t_s:.3} s: the {controller} controller's command for joint {joint} is {value}"
    )]
    NonFiniteCommand {
        /// The controller's name (`computed-torque`, `pid`, ...).
        controller: &'static str,
        /// Joint number (1-based).
        joint: usize,
        /// Time, s.
        t_s: f64,
        /// The value.
        value: f64,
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
    /// The plant on its turning base is not a valid robot.
    #[error("the plant on its turning base: {source}")]
    Plant {
        /// Why.
        source: crate::model::ModelError,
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

/// The rules as the errors state them (a test keeps them equal to [`bounds`]).
pub const DT_RULE: &str = "in [1e-5, 0.01] s";
/// See [`DT_RULE`].
pub const CONTROL_PERIOD_RULE: &str = "between the physics step and 1 s";
/// See [`DT_RULE`].
pub const LOG_RULE: &str = "at most 600002 rows";
/// See [`DT_RULE`].
pub const TRACE_RULE: &str = "at most 1000000 points";
/// See [`DT_RULE`].
pub const RUN_RULE: &str = "at most 1e7 physics steps per run";

impl SessionConfig {
    /// Checks every value: the one copy of the session's timing rules (the scenario builder and
    /// the sheet's control-period cell call it).
    pub fn validate(&self) -> Result<(), SessionError> {
        let c = self;
        let bad = |name, rule, value| Err(SessionError::BadConfig { name, rule, value });
        if !bounds::within(c.dt_s, bounds::DT_MIN_S, bounds::DT_MAX_S) {
            return bad("dt", DT_RULE, c.dt_s);
        }
        if !(c.control_period_s.is_finite()
            && c.control_period_s >= c.dt_s * 0.999
            && c.control_period_s <= bounds::CONTROL_PERIOD_MAX_S)
        {
            return bad("control period", CONTROL_PERIOD_RULE, c.control_period_s);
        }
        if c.log_capacity > bounds::MAX_LOG_ROWS {
            return bad("log capacity", LOG_RULE, c.log_capacity as f64);
        }
        if c.trace_capacity > bounds::MAX_TRACE_POINTS {
            return bad("trace capacity", TRACE_RULE, c.trace_capacity as f64);
        }
        if !(c.trace_spacing_m.is_finite() && c.trace_spacing_m >= 0.0) {
            return bad("trace spacing", "a finite number >= 0", c.trace_spacing_m);
        }
        if !c.pen_contact_m.is_finite() {
            return bad("pen contact", "finite", c.pen_contact_m);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::format;

    #[test]
    fn the_rules_state_the_bounds_in_force() {
        assert_eq!(
            DT_RULE,
            format!("in [{:e}, {}] s", bounds::DT_MIN_S, bounds::DT_MAX_S)
        );
        assert_eq!(
            CONTROL_PERIOD_RULE,
            format!(
                "between the physics step and {} s",
                bounds::CONTROL_PERIOD_MAX_S
            )
        );
        assert_eq!(LOG_RULE, format!("at most {} rows", bounds::MAX_LOG_ROWS));
        assert_eq!(
            TRACE_RULE,
            format!("at most {} points", bounds::MAX_TRACE_POINTS)
        );
        assert_eq!(
            RUN_RULE,
            format!(
                "at most {:e} physics steps per run",
                bounds::MAX_STEPS_PER_RUN
            )
        );
    }

    #[test]
    fn timing_outside_the_bounds_is_refused_by_name() {
        for (config, name) in [
            (
                SessionConfig {
                    dt_s: 1e-9,
                    control_period_s: 1e-9,
                    ..SessionConfig::default()
                },
                "dt",
            ),
            (
                SessionConfig {
                    dt_s: 0.02,
                    ..SessionConfig::default()
                },
                "dt",
            ),
            (
                SessionConfig {
                    control_period_s: 2.0,
                    ..SessionConfig::default()
                },
                "control period",
            ),
            (
                SessionConfig {
                    log_capacity: usize::MAX,
                    ..SessionConfig::default()
                },
                "log capacity",
            ),
            (
                SessionConfig {
                    trace_capacity: usize::MAX,
                    ..SessionConfig::default()
                },
                "trace capacity",
            ),
        ] {
            match config.validate() {
                Err(SessionError::BadConfig { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(SessionConfig::default().validate().is_ok());
    }
}
