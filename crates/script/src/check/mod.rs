//! The lab guide's experiments, graded on a student's script: each check runs sessions with
//! the script as their controller, at several conditions drawn from a seed
//! ([`conditions::Conditions`]), and measures the result from the sessions' own logs; a
//! failed check carries a hint, the likely mistake read from the script's own torques
//! ([`diagnosis`]). The CLI (`idlab check`) and the page grade with the same code.
//!
//! | step | experiment | passes when |
//! |---|---|---|
//! | 2c, 3c | horizontal / vertical SCARA, exact model, 40 ms, from q = 0: the sheet's wn = 5 and set point (0.6, 0.4, 0); the second condition (unequal wn, the pen lowered elsewhere); the sheet's, then Change Ref to a third | every joint's \|e\| < 0.1 deg (0.1 mm for the pen axis) over the last 1 s of each condition's 10 s |
//! | 2d, 3d | the same conditions at a 1 ms period | over each joint's t in [0, 6/wn] (its own wn), no overshoot beyond 2 % of the step, and \|e(t) - e*(t)\| / \|e(0)\| <= 0.02, e*(t) = (e0 + (ed0 + wn e0) t) e^(-wn t) |
//! | 3e | vertical, SimTwo's plant (g = 9.81, friction), 40 ms, 5 s | \|e1\| at the end below the joint PIDs' |
//! | 4 | gravity-only script, both orientations, SimTwo's plant, 40 ms | holds a pose 1 s (drift < 0.5 deg); a 0.5 s push moves it >= 2 deg; from 0.5 s to 2.5 s after the push it drifts < 0.5 deg |
//!
//! The gravity-only checks (step 4) take a script of their own ([`GuideScripts::gravity`]): the
//! guide's step 4 changes the inner loop to u = phi(q).
//!
//! Which checks, in which order, with which thresholds and points: a [`Guide`] (a guide file,
//! or [`Guide::lab`], the seed's). The page reads its live checks on the student's own run with
//! [`reading`].

pub mod catalogue;
pub mod conditions;
pub mod diagnosis;
mod experiments;
mod grading;
pub mod measure;
pub mod reading;

use crate::error::ScriptError;
use crate::guide::Guide;
use catalogue::Measure;
use reading::Reading;

pub use conditions::{Condition, Conditions, DEFAULT_SEED};
pub use diagnosis::Cause;
pub use experiments::{
    BAND, BAND_HELD_S, DEFAULT_WN, DRIFT, FAST_PERIOD_S, GIVES_WAY_DEG, HOLD_S, MOVED,
    OVERSHOOT_PCT, PID_RUN_S, POSE, PUSH_FORCE_N, PUSH_S, RATIO_TOLERANCE, SETTLE_S, SET_POINT_S,
    STAY_S, WINDOW_WN,
};
pub use grading::{Grading, Hint, Report};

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

    /// True when `measured` passes against `threshold` (a non-finite value never does).
    pub fn holds(self, measured: f64, threshold: f64) -> bool {
        if !(measured.is_finite() && threshold.is_finite()) {
            return false;
        }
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
    /// For a failed check: what is most likely wrong, in the guide's terms.
    pub hint: Option<Hint>,
    /// Points the check is worth (the guide's; 1 by default).
    pub points: f64,
}

impl CheckResult {
    /// Grades a reading: `threshold` (the guide's, else the measured one, else the check's
    /// default) and `name` (the guide's, else the check's own for that threshold).
    pub fn grade(
        measure: &Measure,
        name: Option<&str>,
        threshold: f64,
        reading: Reading,
    ) -> CheckResult {
        let (measured, note) = match reading.measured {
            Ok(v) => (Some(v), reading.note),
            Err(why) => (None, why),
        };
        CheckResult {
            step: measure.step,
            id: measure.id,
            name: name.map_or_else(|| measure.name(threshold), str::to_string),
            passed: measured.is_some_and(|m| measure.comparison.holds(m, threshold)),
            measured,
            threshold,
            comparison: measure.comparison,
            unit: measure.unit,
            note,
            hint: None,
            points: 1.0,
        }
    }
}

/// Runs the seed's guide ([`Guide::lab`]) on the scripts at the default seed: one result per
/// check, in the guide's order. A script that does not compile is an error before any run; a
/// run that stops (a script error or a divergence) fails the checks it feeds, with the error as
/// their note.
pub fn run_guide(scripts: &GuideScripts) -> Result<Vec<CheckResult>, ScriptError> {
    run_guide_with(&Guide::lab(), scripts)
}

/// Runs `guide`'s checks on the scripts at the default seed, with its thresholds and names, in
/// its order. The gravity-only checks are left out without a gravity script.
pub fn run_guide_with(
    guide: &Guide,
    scripts: &GuideScripts,
) -> Result<Vec<CheckResult>, ScriptError> {
    Ok(grade(guide, scripts, DEFAULT_SEED)?.results)
}

/// Grades the scripts on `guide` at the conditions of `seed`, every trial at once.
pub fn grade(guide: &Guide, scripts: &GuideScripts, seed: u64) -> Result<Report, ScriptError> {
    let mut g = Grading::new(guide, scripts, seed)?;
    while !g.advance(u64::MAX) {}
    // Every trial has run: the report is there.
    Ok(g.report().unwrap_or(Report {
        conditions: *g.conditions(),
        results: Vec::new(),
    }))
}

/// True when every check passed.
pub fn all_passed(results: &[CheckResult]) -> bool {
    results.iter().all(|r| r.passed)
}
