//! `idlab compare --script A --script B` (and `--controller NAME`): a few runs of one scenario
//! under different controllers, their metrics side by side in one table (or as JSON with
//! `--json`). Each run is exactly `idlab simulate`'s for the same settings.

use std::fmt::Write;

use idlab_core::lab::scenario::{ControllerKind, RobotPreset, Scenario};
use idlab_core::presets;
use idlab_core::sim::metrics::{metrics, Metrics};
use idlab_core::sim::metrics_text;
use idlab_core::{JointKind, Session};
use serde::Serialize;

use super::{num, CompareArgs};
use crate::simulate::{load_script, run_session};
use crate::{args, InputError, Report};

/// What one column of the table ran.
enum Runner {
    Script(String),
    BuiltIn(ControllerKind),
}

/// One run: its label and its metrics as `idlab simulate` reports them.
#[derive(Serialize)]
struct Run {
    label: String,
    controller: String,
    control_period_s: f64,
    #[serde(flatten)]
    metrics: Metrics,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// The JSON of `--json`.
#[derive(Serialize)]
struct Output<'a> {
    robot: &'static str,
    duration_s: f64,
    runs: &'a [Run],
}

/// Whether the arguments ask for the side-by-side form.
pub(super) fn wanted(a: &CompareArgs) -> bool {
    !a.script.is_empty() || !a.controller.is_empty() || a.scenario.is_some() || a.json
}

/// The scenario of every run: `--scenario`'s (or the defaults, as `idlab simulate`'s), with
/// `--robot` and `--duration` over it.
fn scenario(a: &CompareArgs) -> Result<Scenario, InputError> {
    let mut s = match &a.scenario {
        Some(file) => {
            let text = args::read_file("--scenario", file)?;
            Scenario::from_json(&text).map_err(|e| InputError(format!("--scenario {file}: {e}")))?
        }
        None => Scenario::default(),
    };
    if let Some(r) = &a.robot {
        s.robot = r
            .parse::<RobotPreset>()
            .map_err(|e| InputError(e.to_string()))?;
    }
    if let Some(d) = a.duration {
        s.duration_s = d;
    }
    Ok(s)
}

/// Runs every `--script` and `--controller` on the scenario; the table (or JSON).
pub(super) fn run(a: &CompareArgs) -> Result<Report, InputError> {
    if a.script.is_empty() && a.controller.is_empty() {
        return Err(InputError(String::from(
            "--scenario and --json compare runs: give at least one --script FILE or --controller NAME",
        )));
    }
    let base = scenario(a)?;
    let mut runners: Vec<Runner> = a.script.iter().cloned().map(Runner::Script).collect();
    for name in &a.controller {
        let kind = name
            .parse::<ControllerKind>()
            .map_err(|e| InputError(format!("--controller {name}: {e}")))?;
        runners.push(Runner::BuiltIn(kind));
    }
    // Every script is compiled and checked, and every scenario built, before any run; then
    // each run is built again when it starts and dropped when it ends (its metrics kept), so
    // that memory follows the run in flight, not the runs asked for.
    let mut plans = Vec::new();
    for runner in runners {
        let (label, s, script) = match runner {
            Runner::Script(file) => (file.clone(), base.clone(), Some(file)),
            Runner::BuiltIn(kind) => {
                let mut s = base.clone();
                s.controller.kind = kind;
                (kind.name().to_string(), s, None)
            }
        };
        if let Some(file) = &script {
            drop(load_script(file)?);
        }
        drop(build(a, &label, &s)?);
        plans.push((label, s, script));
    }
    let mut runs = Vec::new();
    let mut failures = Vec::new();
    for (label, s, script) in plans {
        let controller = match script {
            Some(_) => String::from("script"),
            None => s.controller.kind.name().to_string(),
        };
        let script = script.as_deref().map(load_script).transpose()?;
        let mut session = build(a, &label, &s)?;
        let (control_period_s, error) = run_session(&s, script, &mut session);
        if let Some(e) = &error {
            failures.push(format!("{label}: {e}"));
        }
        runs.push(Run {
            label,
            controller,
            control_period_s,
            metrics: metrics(&session),
            error,
        });
    }
    let stdout = if a.json {
        let out = Output {
            robot: base.robot.name(),
            duration_s: base.duration_s,
            runs: &runs,
        };
        serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))?
    } else {
        table(&base, &runs)
    };
    Ok(Report {
        stdout,
        failure: (!failures.is_empty()).then(|| failures.join("; ")),
    })
}

/// The session of one run, or the scenario's error as `idlab simulate` words it.
fn build(a: &CompareArgs, label: &str, s: &Scenario) -> Result<Session, InputError> {
    s.build().map_err(|e| match &a.scenario {
        Some(file) => InputError(format!("--scenario {file}: {label}: {e}")),
        None if e.field() == Some("duration_s") => {
            InputError(format!("--duration {}: {e}", s.duration_s))
        }
        None => InputError(format!("{label}: {e}")),
    })
}

/// The metrics table: one row per metric, one column per run.
fn table(s: &Scenario, runs: &[Run]) -> String {
    let model = presets::scara_model(s.robot.orientation());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# idlab compare: {} runs of {} s on the {}\n",
        runs.len(),
        s.duration_s,
        s.robot.name()
    );
    let _ = writeln!(
        out,
        "Errors are q - q_d (deg, deg, mm); settling per joint (- if it never settles); \
         max |u| in N m, N m, N; saturated time in s.\n"
    );
    let head: Vec<String> = runs
        .iter()
        .map(|r| format!("{} ({})", r.label.replace('|', "\\|"), r.controller))
        .collect();
    let _ = writeln!(out, "| metric | {} |", head.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(runs.len()));
    let kinds: Vec<JointKind> = model.links().iter().map(|l| l.joint).collect();
    let per_run: Vec<[String; 6]> = runs
        .iter()
        .map(|r| metrics_text::cells(&r.metrics, &kinds))
        .collect();
    for (row, name) in metrics_text::ROWS.iter().enumerate() {
        let cells: Vec<&str> = per_run.iter().map(|c| c[row].as_str()).collect();
        let name = name.replace('|', "\\|");
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    }
    if runs.iter().any(|r| r.metrics.path_rms_error_m.is_some()) {
        let cells: Vec<String> = runs
            .iter()
            .map(|r| {
                r.metrics
                    .path_rms_error_m
                    .map_or("-".into(), |m| num(m * 1e3))
            })
            .collect();
        let _ = writeln!(out, "| path RMS (mm) | {} |", cells.join(" | "));
    }
    for r in runs.iter().filter(|r| r.error.is_some()) {
        let _ = writeln!(
            out,
            "\n{} stopped: {}",
            r.label,
            r.error.as_deref().unwrap_or("")
        );
    }
    out
}
