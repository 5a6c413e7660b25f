//! `idlab check`: the lab guide's experiments run on a student's script, as a pass/fail table
//! (markdown), JSON for graders, or Gradescope's autograder `results.json`, with the measured
//! number beside each threshold.

use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use idlab_script::check::measure::short_with_unit;
use idlab_script::check::{
    grade, CheckResult, GuideScripts, Report as Grade, Source, DEFAULT_SEED,
};
use idlab_script::guide::Guide;
use idlab_script::{Script, ScriptWarning};

use crate::{InputError, Report};

pub mod gradescope;
mod json;
mod markdown;

/// What `idlab check` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A markdown table, one row per check.
    Markdown,
    /// One JSON object (`checks`: one object per check).
    Json,
    /// Gradescope's autograder results.json (`score`, `tests`: one per check).
    Gradescope,
}

/// Arguments of `idlab check`.
#[derive(Args, Debug)]
#[command(after_help = "\
Runs the guide's experiments with the script as the controller (wn = 5) and grades each one: \
2c/3c the horizontal/vertical set point (0.6, 0.4, 0) m from q = 0 on the exact model at 40 ms \
(|e| < 0.1 deg within 10 s), 2d/3d the same at 1 ms (critically damped: no overshoot beyond 2 %, \
e(0.5 s)/e(0) within 0.03 of (1 + wn t) e^(-wn t)), 3e the vertical SCARA on SimTwo's plant \
against the joint PIDs (joint 1), and with --gravity-script step 4 (gravity only: holds a pose, \
gives way to a push, stays where pushed, in both orientations). Prints a markdown table, JSON \
with --format json (or --json), or Gradescope's autograder results.json with --format gradescope \
(score: the passed checks' points; tests: one per check, its tag the check's id). --guide FILE \
grades with a guide file's checks, order, thresholds and points instead of the shipped guide's \
(assets/guides/simtwo-lab.json). Exit status 0 when every check passes, 1 when one fails, 2 when \
a script does not compile (FILE:LINE:COL: what) or the guide file is refused (the field's path \
and what is wrong).")]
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
    /// What to print: the markdown table, one JSON object, or Gradescope's results.json.
    #[arg(long, value_enum, default_value_t = Format::Markdown)]
    format: Format,
    /// The same as --format json.
    #[arg(long, conflicts_with = "format")]
    json: bool,
    /// The seed the second condition and Change Ref are drawn from (a class's own makes a law
    /// keyed to the default numbers fail).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// Limits this process's address space to this many MiB before anything else (set by
    /// `idlab grade` on each of its children; unix only).
    #[arg(long, value_name = "MIB", hide = true)]
    memory_limit_mb: Option<u64>,
}

/// A grade and what it was made of, which every format prints.
pub(crate) struct Graded<'a> {
    /// The control script's file.
    script: &'a str,
    /// The gravity-only script's file, if given.
    gravity_script: Option<&'a str>,
    /// The seed, the conditions and the results.
    grade: Grade,
    /// What compiles but is most likely a mistake, per script file (`7/10` is 0), in the
    /// order of the text.
    warnings: Vec<(&'a str, ScriptWarning)>,
    /// How long reading, compiling and grading took.
    elapsed: Duration,
}

impl Graded<'_> {
    fn results(&self) -> &[CheckResult] {
        &self.grade.results
    }

    /// The ids of the checks that failed, in the guide's order.
    fn failed(&self) -> Vec<&'static str> {
        self.results()
            .iter()
            .filter(|r| !r.passed)
            .map(|r| r.id)
            .collect()
    }
}

/// A script's warnings ([`Script::warnings`]): none when it does not compile (the grade said
/// why already).
fn warnings_of<'a>(file: &'a str, text: &str) -> Vec<(&'a str, ScriptWarning)> {
    Script::compile(file, text)
        .map(|s| s.warnings().into_iter().map(|w| (file, w)).collect())
        .unwrap_or_default()
}

/// `FILE:LINE:COL: warning: MESSAGE`, as a compiler writes it.
fn warning_text((file, w): &(&str, ScriptWarning)) -> String {
    format!("{file}:{w}")
}

/// The measured number with its unit, or "-" when there is none.
fn measured_text(r: &CheckResult) -> String {
    r.measured
        .map_or_else(|| String::from("-"), |m| short_with_unit(m, r.unit))
}

/// The threshold with its comparison and unit (`< 0.100 deg`).
fn threshold_text(r: &CheckResult) -> String {
    format!(
        "{} {}",
        r.comparison.symbol(),
        short_with_unit(r.threshold, r.unit)
    )
}

/// Reads a guide file, or the shipped guide without one.
pub(crate) fn load_guide(file: Option<&str>) -> Result<Guide, InputError> {
    match file {
        Some(file) => Guide::from_json(&crate::args::read_file("--guide", file)?)
            .map_err(|e| InputError(format!("--guide {file}: {e}"))),
        None => Ok(Guide::lab()),
    }
}

/// Limits the address space of this process (a child of `idlab grade`) to `mib` MiB.
#[cfg(unix)]
fn limit_memory(mib: u64) -> Result<(), InputError> {
    let bytes = mib.saturating_mul(1024 * 1024);
    rlimit::setrlimit(rlimit::Resource::AS, bytes, bytes).map_err(|e| {
        InputError(format!(
            "--memory-limit-mb {mib}: cannot set the limit: {e}"
        ))
    })
}

/// Limits the address space of this process: not available off unix, where it is ignored.
#[cfg(not(unix))]
fn limit_memory(_mib: u64) -> Result<(), InputError> {
    Ok(())
}

/// Runs the command: the table (or JSON), and which checks failed (exit status 1).
pub fn run(a: &CheckArgs) -> Result<Report, InputError> {
    if let Some(mib) = a.memory_limit_mb {
        limit_memory(mib)?;
    }
    let start = Instant::now();
    let control = crate::args::read_file("--script", &a.script)?;
    let gravity = a
        .gravity_script
        .as_deref()
        .map(|f| crate::args::read_file("--gravity-script", f).map(|text| (f, text)))
        .transpose()?;
    let scripts = GuideScripts {
        control: Source {
            name: &a.script,
            text: &control,
        },
        gravity: gravity.as_ref().map(|(name, text)| Source { name, text }),
    };
    let guide = load_guide(a.guide.as_deref())?;
    let grade = grade(&guide, &scripts, a.seed).map_err(|e| InputError(e.to_string()))?;
    let mut warnings = warnings_of(&a.script, &control);
    if let Some((file, text)) = &gravity {
        warnings.extend(warnings_of(file, text));
    }
    let graded = Graded {
        script: &a.script,
        gravity_script: a.gravity_script.as_deref(),
        grade,
        warnings,
        elapsed: start.elapsed(),
    };
    let format = if a.json { Format::Json } else { a.format };
    let stdout = match format {
        Format::Markdown => markdown::render(&graded),
        Format::Json => json::render(&graded)?,
        Format::Gradescope => gradescope::render(&graded)?,
    };
    let failed = graded.failed();
    Ok(Report {
        stdout,
        failure: (!failed.is_empty()).then(|| {
            format!(
                "{} of {} checks failed: {}",
                failed.len(),
                graded.results().len(),
                failed.join(", ")
            )
        }),
    })
}
