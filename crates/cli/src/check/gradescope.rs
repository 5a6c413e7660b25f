//! `idlab check --format gradescope`: Gradescope's autograder `results.json` (its "Autograder
//! Specifications": top-level `score`, `execution_time` in seconds, `output`, `visibility`,
//! `tests`; each test its `name`, `number` (a string, which orders them), `score`,
//! `max_score`, `status` ("passed" or "failed"), `output`, `visibility` and `tags`). `idlab
//! grade` reads its children's with the same types and writes one of its own for a student who
//! could not be graded.

use std::fmt::Write;

use idlab_script::check::CheckResult;
use serde::{Deserialize, Serialize};

use super::{measured_text, threshold_text, warning_text, Graded};
use crate::InputError;

/// Every test and the whole submission are shown to the student at once.
pub const VISIBLE: &str = "visible";

/// A whole `results.json`.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Results {
    /// The passed tests' points.
    pub score: f64,
    /// Seconds the grading took.
    pub execution_time: f64,
    /// The seed, the conditions and a summary (or what stopped the grading).
    pub output: String,
    /// Who sees the results: [`VISIBLE`].
    pub visibility: String,
    /// One test per check.
    #[serde(default)]
    pub tests: Vec<Test>,
    /// `idlab grade`'s status of a student it could not grade (absent when graded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_data: Option<Ungraded>,
}

/// One check as a Gradescope test.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Test {
    /// The step and the check's name.
    pub name: String,
    /// "2c.1": the step, and the check's place among the step's.
    pub number: String,
    /// `max_score` when passed, else 0.
    pub score: f64,
    /// The check's points (the guide file's `points`, 1 by default).
    pub max_score: f64,
    /// "passed" or "failed".
    pub status: String,
    /// Measured against the threshold, the note and, when failed, the hint.
    pub output: String,
    /// Who sees the test: [`VISIBLE`].
    pub visibility: String,
    /// The check's id.
    pub tags: Vec<String>,
    /// The numbers behind the test, for a gradebook.
    pub extra_data: TestData,
}

/// What a gradebook needs of a test besides its score.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct TestData {
    /// The check's id.
    pub id: String,
    /// The measured number (none when the run stopped before it could be read).
    pub measured: Option<f64>,
    /// The threshold (none when it is measured and the run stopped before it could be).
    pub threshold: Option<f64>,
    /// The unit of both.
    pub unit: String,
}

/// Why a student has no grade.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Ungraded {
    /// compile-error, timed-out or crashed.
    pub status: String,
    /// What went wrong, in one line.
    pub error: String,
}

impl Results {
    /// The results of a student who could not be graded: score 0, no tests, the error as the
    /// output.
    pub fn ungraded(status: &str, error: &str, execution_time: f64) -> Results {
        Results {
            score: 0.0,
            execution_time,
            output: format!("Not graded ({status}): {error}"),
            visibility: VISIBLE.to_string(),
            tests: Vec::new(),
            extra_data: Some(Ungraded {
                status: status.to_string(),
                error: error.to_string(),
            }),
        }
    }

    /// The largest score the tests allow.
    pub fn max_score(&self) -> f64 {
        self.tests.iter().map(|t| t.max_score).sum()
    }
}

/// The test of one check; `number` is its place among its step's checks (from 1).
fn test(r: &CheckResult, number: usize) -> Test {
    let mut output = format!(
        "measured {}, needs {}: {}",
        measured_text(r),
        threshold_text(r),
        if r.passed { "passed" } else { "failed" }
    );
    let hint = r
        .hint
        .as_ref()
        .filter(|_| !r.passed)
        .map(|h| h.text.as_str());
    match hint {
        // The hint names the note it was drawn from; both would say it twice.
        Some(h) if h.contains(r.note.as_str()) => {
            let _ = write!(output, "\n{h}");
        }
        Some(h) => {
            let _ = write!(output, "\n{}\nHint: {h}", r.note);
        }
        None if !r.note.is_empty() => {
            let _ = write!(output, "\n{}", r.note);
        }
        None => {}
    }
    Test {
        name: format!("{}: {}", r.step, r.name),
        number: format!("{}.{number}", r.step),
        score: if r.passed { r.points } else { 0.0 },
        max_score: r.points,
        status: String::from(if r.passed { "passed" } else { "failed" }),
        output,
        visibility: VISIBLE.to_string(),
        tags: vec![r.id.to_string()],
        extra_data: TestData {
            id: r.id.to_string(),
            measured: r.measured,
            threshold: r.threshold.is_finite().then_some(r.threshold),
            unit: r.unit.to_string(),
        },
    }
}

/// The grade as Gradescope's results.json.
pub(super) fn render(g: &Graded) -> Result<String, InputError> {
    let results = g.results();
    let mut tests = Vec::with_capacity(results.len());
    for (i, r) in results.iter().enumerate() {
        let place = results[..i].iter().filter(|p| p.step == r.step).count() + 1;
        tests.push(test(r, place));
    }
    let failed = g.failed();
    let score: f64 = tests.iter().map(|t| t.score).sum();
    let max: f64 = tests.iter().map(|t| t.max_score).sum();
    let mut output = format!(
        "idlab check: {}{}\nSeed {}. Conditions: {}\n{} of {} checks passed ({} of {} points){}",
        g.script,
        g.gravity_script
            .map_or_else(String::new, |f| format!(" (gravity only: {f})")),
        g.grade.conditions.seed,
        g.grade.conditions.describe(),
        results.len() - failed.len(),
        results.len(),
        score,
        max,
        if failed.is_empty() {
            String::from(".")
        } else {
            format!("; failed: {}.", failed.join(", "))
        }
    );
    if g.gravity_script.is_none() {
        output.push_str("\nStep 4 (gravity only) not graded: no gravity-only script.");
    }
    if !g.warnings.is_empty() {
        output.push_str("\nWarnings (the script runs, but these are most likely mistakes):");
        for w in &g.warnings {
            let _ = write!(output, "\n{}", warning_text(w));
        }
    }
    let out = Results {
        score,
        execution_time: (g.elapsed.as_secs_f64() * 1000.0).round() / 1000.0,
        output,
        visibility: VISIBLE.to_string(),
        tests,
        extra_data: None,
    };
    serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))
}
