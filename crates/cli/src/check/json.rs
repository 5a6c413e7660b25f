//! `idlab check --format json`: one object, one entry per check with its measured number,
//! threshold, points and, when it failed, the likely cause and the hint.

use idlab_script::check::all_passed;
use serde::Serialize;

use super::Graded;
use crate::InputError;

/// One check as JSON.
#[derive(Serialize)]
struct CheckJson<'a> {
    step: &'a str,
    id: &'a str,
    name: &'a str,
    measured: Option<f64>,
    comparison: &'a str,
    threshold: f64,
    unit: &'a str,
    passed: bool,
    note: &'a str,
    points: f64,
    cause: Option<&'a str>,
    hint: Option<&'a str>,
}

/// A warning of a script's as JSON.
#[derive(Serialize)]
struct WarningJson<'a> {
    file: &'a str,
    line: usize,
    col: usize,
    message: &'a str,
}

/// The whole report as JSON.
#[derive(Serialize)]
struct Output<'a> {
    script: &'a str,
    gravity_script: Option<&'a str>,
    seed: u64,
    conditions: String,
    passed: bool,
    checks: Vec<CheckJson<'a>>,
    /// What compiles but is most likely a mistake (`7/10` is 0), in each script's text order.
    warnings: Vec<WarningJson<'a>>,
}

/// The report as one line of JSON.
pub(super) fn render(g: &Graded) -> Result<String, InputError> {
    let results = g.results();
    let out = Output {
        script: g.script,
        gravity_script: g.gravity_script,
        seed: g.grade.conditions.seed,
        conditions: g.grade.conditions.describe(),
        passed: all_passed(results),
        checks: results
            .iter()
            .map(|r| CheckJson {
                step: r.step,
                id: r.id,
                name: &r.name,
                measured: r.measured,
                comparison: r.comparison.symbol(),
                threshold: r.threshold,
                unit: r.unit,
                passed: r.passed,
                note: &r.note,
                points: r.points,
                cause: r.hint.as_ref().and_then(|h| h.cause).map(|c| c.id()),
                hint: r.hint.as_ref().map(|h| h.text.as_str()),
            })
            .collect(),
        warnings: g
            .warnings
            .iter()
            .map(|(file, w)| WarningJson {
                file,
                line: w.line,
                col: w.col,
                message: &w.message,
            })
            .collect(),
    };
    serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))
}
