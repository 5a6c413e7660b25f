//! `idlab check`: the lab guide's experiments run on a student's script, as a pass/fail table
//! (markdown, or JSON for graders), with the measured number beside each threshold.

use std::fmt::Write;

use clap::Args;
use idlab_script::check::measure::short_with_unit;
use idlab_script::check::{all_passed, run_guide_with, CheckResult, GuideScripts, Source};
use idlab_script::guide::Guide;
use serde::Serialize;

use crate::{InputError, Report};

/// Arguments of `idlab check`.
#[derive(Args, Debug)]
#[command(after_help = "\
Runs the guide's experiments with the script as the controller (wn = 5) and grades each one: \
2c/3c the horizontal/vertical set point (0.6, 0.4, 0) m from q = 0 on the exact model at 40 ms \
(|e| < 0.1 deg within 10 s), 2d/3d the same at 1 ms (critically damped: no overshoot beyond 2 %, \
e(0.5 s)/e(0) within 0.03 of (1 + wn t) e^(-wn t)), 3e the vertical SCARA on SimTwo's plant \
against the joint PIDs (joint 1), and with --gravity-script step 4 (gravity only: holds a pose, \
gives way to a push, stays where pushed, in both orientations). Prints a markdown table, or JSON \
with --json. --guide FILE grades with a guide file's checks, order and thresholds instead of the \
shipped guide's (assets/guides/simtwo-lab.json). Exit status 0 when every check passes, 1 when \
one fails, 2 when a script does not compile (FILE:LINE:COL: what) or the guide file is refused \
(the field's path and what is wrong).")]
pub struct CheckArgs {
    /// The student's inverse-dynamics script (steps 2 and 3).
    #[arg(long, value_name = "FILE")]
    script: String,
    /// The student's gravity-only script (step 4); without it step 4 is not graded.
    #[arg(long, value_name = "FILE")]
    gravity_script: Option<String>,
    /// A guide file (docs/file-formats.md): which checks, in which order, with which
    /// thresholds; without it, the shipped guide (the seed's Appendix C).
    #[arg(long, value_name = "FILE")]
    guide: Option<String>,
    /// Prints JSON (one object) instead of the markdown table.
    #[arg(long)]
    json: bool,
}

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
}

/// The whole report as JSON.
#[derive(Serialize)]
struct Output<'a> {
    script: &'a str,
    gravity_script: Option<&'a str>,
    passed: bool,
    checks: Vec<CheckJson<'a>>,
}

fn read(flag: &str, file: &str) -> Result<String, InputError> {
    std::fs::read_to_string(file)
        .map_err(|e| InputError(format!("{flag} {file}: cannot read the file: {e}")))
}

fn markdown(script: &str, gravity: Option<&str>, results: &[CheckResult]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# idlab check: {script}\n");
    let _ = writeln!(
        out,
        "| step | check | measured | threshold | result | note |\n|---|---|---:|---|---|---|"
    );
    for r in results {
        let measured = r
            .measured
            .map_or_else(|| String::from("-"), |m| short_with_unit(m, r.unit));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} {} | {} | {} |",
            r.step,
            r.name.replace('|', "\\|"),
            measured,
            r.comparison.symbol(),
            short_with_unit(r.threshold, r.unit),
            if r.passed { "pass" } else { "FAIL" },
            r.note.replace('|', "\\|"),
        );
    }
    let failed: Vec<&str> = results.iter().filter(|r| !r.passed).map(|r| r.id).collect();
    let _ = writeln!(
        out,
        "\n{} of {} checks passed{}",
        results.len() - failed.len(),
        results.len(),
        if failed.is_empty() {
            String::from(".")
        } else {
            format!("; failed: {}.", failed.join(", "))
        }
    );
    match gravity {
        _ if !results.iter().any(|r| r.step == "4") && gravity.is_some() => {
            let _ = writeln!(out, "Step 4 (gravity only): the guide has no such check.");
        }
        Some(g) => {
            let _ = writeln!(out, "Step 4 (gravity only) graded on {g}.");
        }
        None => {
            let _ = writeln!(
                out,
                "Step 4 (gravity only) not graded: give its script with --gravity-script FILE."
            );
        }
    }
    out
}

/// Runs the command: the table (or JSON), and which checks failed (exit status 1).
pub fn run(a: &CheckArgs) -> Result<Report, InputError> {
    let control = read("--script", &a.script)?;
    let gravity = a
        .gravity_script
        .as_deref()
        .map(|f| read("--gravity-script", f).map(|text| (f, text)))
        .transpose()?;
    let scripts = GuideScripts {
        control: Source {
            name: &a.script,
            text: &control,
        },
        gravity: gravity.as_ref().map(|(name, text)| Source { name, text }),
    };
    let guide = match &a.guide {
        Some(file) => Guide::from_json(&read("--guide", file)?)
            .map_err(|e| InputError(format!("--guide {file}: {e}")))?,
        None => Guide::lab(),
    };
    let results = run_guide_with(&guide, &scripts).map_err(|e| InputError(e.to_string()))?;
    let stdout = if a.json {
        let out = Output {
            script: &a.script,
            gravity_script: a.gravity_script.as_deref(),
            passed: all_passed(&results),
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
                })
                .collect(),
        };
        serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))?
    } else {
        markdown(&a.script, a.gravity_script.as_deref(), &results)
    };
    let failed: Vec<&str> = results.iter().filter(|r| !r.passed).map(|r| r.id).collect();
    Ok(Report {
        stdout,
        failure: (!failed.is_empty()).then(|| {
            format!(
                "{} of {} checks failed: {}",
                failed.len(),
                results.len(),
                failed.join(", ")
            )
        }),
    })
}
