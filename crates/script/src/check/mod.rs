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
//!
//! Which checks, in which order, with which thresholds: a [`Guide`] (a guide file, or
//! [`Guide::lab`], the seed's). Every number comes from [`reading`], which the page also runs on
//! the student's own run in its log.

pub mod catalogue;
mod experiments;
pub mod measure;
pub mod reading;

use crate::error::ScriptError;
use crate::guide::Guide;
use crate::script::Script;
use catalogue::Measure;
use reading::Reading;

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
}

/// One check's reading from an experiment, with the threshold it measured (3e: the joint
/// PIDs' |e1|), before grading.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The check's id ([`catalogue::MEASURES`]).
    pub id: &'static str,
    /// Its number and note.
    pub reading: Reading,
    /// A threshold measured by the experiment itself, if the check has one.
    pub threshold: Option<f64>,
}

impl Measured {
    fn new(id: &'static str, reading: Reading) -> Measured {
        Measured {
            id,
            reading,
            threshold: None,
        }
    }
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
        }
    }
}

/// Runs the seed's guide ([`Guide::lab`]) on the scripts: one result per check, in the guide's
/// order. A script that does not compile is an error before any run; a run that stops (a
/// script error or a divergence) fails the checks it feeds, with the error as their note.
pub fn run_guide(scripts: &GuideScripts) -> Result<Vec<CheckResult>, ScriptError> {
    run_guide_with(&Guide::lab(), scripts)
}

/// Runs `guide`'s checks on the scripts, with its thresholds and names, in its order. The
/// gravity-only checks are left out without a gravity script.
pub fn run_guide_with(
    guide: &Guide,
    scripts: &GuideScripts,
) -> Result<Vec<CheckResult>, ScriptError> {
    let control = scripts.control;
    Script::compile(control.name, control.text)?;
    if let Some(g) = scripts.gravity {
        Script::compile(g.name, g.text)?;
    }
    let wanted: Vec<&Measure> = guide.checks().map(|(_, c)| c.measure()).collect();
    let mut measured = Vec::new();
    if wanted.iter().any(|m| !m.kind.gravity_only()) {
        measured.extend(experiments::inverse_dynamics(&control));
    }
    if let Some(g) = scripts
        .gravity
        .filter(|_| wanted.iter().any(|m| m.kind.gravity_only()))
    {
        measured.extend(experiments::gravity_only(&g));
    }
    let mut results = Vec::new();
    for (_, check) in guide.checks() {
        let measure = check.measure();
        let Some(m) = measured.iter().find(|m| m.id == measure.id) else {
            continue;
        };
        let threshold = check
            .threshold
            .or(m.threshold)
            .or(measure.threshold)
            .unwrap_or(f64::NAN);
        results.push(CheckResult::grade(
            measure,
            check.name.as_deref(),
            threshold,
            m.reading.clone(),
        ));
    }
    Ok(results)
}

/// True when every check passed.
pub fn all_passed(results: &[CheckResult]) -> bool {
    results.iter().all(|r| r.passed)
}
