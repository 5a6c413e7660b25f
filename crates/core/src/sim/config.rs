//! A session's timing and bounds, the one copy of their rules, and why a session stops.

use alloc::string::String;

use crate::algorithm::DynamicsError;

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

impl SessionConfig {
    /// Checks every value: the one copy of the session's timing rules (the scenario builder and
    /// the sheet's control-period cell call it).
    pub fn validate(&self) -> Result<(), SessionError> {
        let c = self;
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
}
