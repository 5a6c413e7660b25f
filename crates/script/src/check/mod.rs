//! The lab guide's experiments, graded on a student's script: each check runs a session with
//! the script as its controller and measures the result from the session's own log, so that the
//! CLI (`idlab check`) and the page show the same numbers.
//!
//! | step | experiment | passes when |
//! |---|---|---|
//! | 2c, 3c | horizontal / vertical SCARA, exact model, 40 ms, set point (0.6, 0.4, 0) m from q = 0 | every \|e\| < 0.1 deg (0.1 mm) from some time within 10 s on |
//! | 2d, 3d | the same at a 1 ms period | overshoot <= 2 % of e(0); \|e(0.5 s)/e(0) - (1 + wn t) e^(-wn t)\| <= 0.03 |
//! | 3e | vertical, SimTwo's plant (g = 9.81, friction), 40 ms, 5 s | \|e1\| at the end below the joint PIDs' |
//! | 4 | gravity-only script, both orientations, SimTwo's plant, 40 ms | holds a pose 1 s (drift < 0.5 deg); a 0.5 s push moves it >= 2 deg; from 0.5 s to 2.5 s after the push it drifts < 0.5 deg |
//!
//! The gravity-only checks (step 4) take a script of their own ([`GuideScripts::gravity`]): the
//! guide's step 4 changes the inner loop to u = phi(q).

mod experiments;
mod measure;

use crate::error::ScriptError;
use crate::script::Script;

pub use experiments::{
    BAND, BAND_HELD_S, DEFAULT_WN, DRIFT, FAST_PERIOD_S, GIVES_WAY_DEG, HOLD_S, MOVED,
    OVERSHOOT_PCT, PID_RUN_S, POSE, PUSH_FORCE_N, PUSH_S, RATIO_TOLERANCE, SETTLE_S, SET_POINT_S,
    STAY_S, TRANSIENT_RUN_S, TRANSIENT_T_S,
};

/// A script to grade: its name (file) and text.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// The file name, for messages.
    pub name: &'a str,
    /// The Rhai text.
    pub text: &'a str,
}

/// The scripts the guide grades.
#[derive(Debug, Clone, Copy)]
pub struct GuideScripts<'a> {
    /// The inverse-dynamics script (steps 2 and 3).
    pub control: Source<'a>,
    /// The gravity-only script (step 4), if it is to be graded.
    pub gravity: Option<Source<'a>>,
}

/// How the measured value must compare with the threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    /// measured < threshold.
    Below,
    /// measured <= threshold.
    AtMost,
    /// measured >= threshold.
    AtLeast,
}

impl Comparison {
    /// The sign as the table writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Below => "<",
            Comparison::AtMost => "<=",
            Comparison::AtLeast => ">=",
        }
    }

    fn holds(self, measured: f64, threshold: f64) -> bool {
        match self {
            Comparison::Below => measured < threshold,
            Comparison::AtMost => measured <= threshold,
            Comparison::AtLeast => measured >= threshold,
        }
    }
}

/// One graded check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    /// The guide step it grades: `2c`, `2d`, `3c`, `3d`, `3e`, `4`.
    pub step: &'static str,
    /// A stable id for graders, e.g. `3d-overshoot`.
    pub id: &'static str,
    /// What it checks.
    pub name: String,
    /// The measured value (`None` when the run stopped before it could be measured).
    pub measured: Option<f64>,
    /// The threshold it is compared with.
    pub threshold: f64,
    /// How they compare.
    pub comparison: Comparison,
    /// The unit of both.
    pub unit: &'static str,
    /// True when it passed.
    pub passed: bool,
    /// What else the run showed (per joint values, or why it stopped).
    pub note: String,
}

impl CheckResult {
    fn new(
        step: &'static str,
        id: &'static str,
        name: String,
        measured: Result<f64, String>,
        (comparison, threshold, unit): (Comparison, f64, &'static str),
        note: String,
    ) -> CheckResult {
        let (measured, note) = match measured {
            Ok(v) => (Some(v), note),
            Err(why) => (None, why),
        };
        CheckResult {
            step,
            id,
            name,
            passed: measured.is_some_and(|m| m.is_finite() && comparison.holds(m, threshold)),
            measured,
            threshold,
            comparison,
            unit,
            note,
        }
    }
}

/// Runs the guide's experiments on the scripts: one result per check, in the guide's order.
/// A script that does not compile is an error before any run; a run that stops (a script error
/// or a divergence) fails the checks it feeds, with the error as their note.
pub fn run_guide(scripts: &GuideScripts) -> Result<Vec<CheckResult>, ScriptError> {
    let control = scripts.control;
    Script::compile(control.name, control.text)?;
    if let Some(g) = scripts.gravity {
        Script::compile(g.name, g.text)?;
    }
    let mut results = experiments::inverse_dynamics(&control);
    if let Some(g) = scripts.gravity {
        results.extend(experiments::gravity_only(&g));
    }
    Ok(results)
}

/// True when every check passed.
pub fn all_passed(results: &[CheckResult]) -> bool {
    results.iter().all(|r| r.passed)
}
