//! The guide file (JSON, `docs/file-formats.md`): read strictly, every message naming the field
//! as the file writes it (`steps[1].checks[0].threshold`), never a panic.

use idlab_core::bounds::MAX_INPUT_BYTES;
use idlab_core::model::json::json_path;
use serde::Deserialize;
use serde_json::Value;

use super::{Guide, GuideCheck, Step};
use crate::check::catalogue;
use crate::Limits;

/// Most steps a guide may have.
pub const MAX_STEPS: usize = 50;
/// Most checks one step may have.
pub const MAX_CHECKS: usize = 50;
/// Longest text (a title, what to do, what to watch, a check's name), characters.
pub const MAX_TEXT: usize = 4000;
/// Most points one check may be worth.
pub const MAX_POINTS: f64 = 1000.0;
/// Largest threshold accepted (any unit).
pub const MAX_THRESHOLD: f64 = 1e6;

/// Why a guide file was refused: the field (as a JSON path) and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("guide file: {}{message}", if path.is_empty() { String::new() } else { format!("{path}: ") })]
pub struct GuideError {
    /// The field, e.g. `steps[1].checks[0].threshold`; empty for the whole file.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

fn refuse(path: impl Into<String>, message: impl Into<String>) -> GuideError {
    GuideError {
        path: path.into(),
        message: message.into(),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GuideFile {
    title: String,
    #[serde(default)]
    description: Option<String>,
    steps: Vec<StepFile>,
    /// The scripts' budget, where the instructor changes it (each within [`Limits::MAX`]).
    #[serde(default)]
    limits: Option<LimitsFile>,
}

/// The limits a guide file may set; each left out keeps its default ([`Limits::default`]).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    operations: Option<u64>,
    flops: Option<u64>,
    work_per_run: Option<u64>,
    bytes_per_call: Option<u64>,
    memory_bytes: Option<u64>,
    wall_ms: Option<u64>,
    call_depth: Option<u64>,
    string_size: Option<u64>,
    array_size: Option<u64>,
    map_size: Option<u64>,
}

/// The guide's limits over the defaults, each checked against its hard maximum.
fn limits(file: Option<LimitsFile>) -> Result<Limits, GuideError> {
    let file = file.unwrap_or_default();
    let mut limits = Limits::default();
    let max = Limits::MAX;
    let field = |name: &str, value: Option<u64>, max: u64| -> Result<Option<u64>, GuideError> {
        match value {
            None => Ok(None),
            Some(v) if (1..=max).contains(&v) => Ok(Some(v)),
            Some(v) => Err(refuse(
                format!("limits.{name}"),
                format!("must be a whole number from 1 to {max} (the hard maximum), got {v}"),
            )),
        }
    };
    let size = |v: u64| usize::try_from(v).unwrap_or(usize::MAX);
    if let Some(v) = field("operations", file.operations, max.operations)? {
        limits.operations = v;
    }
    if let Some(v) = field("flops", file.flops, max.flops)? {
        limits.flops = v;
    }
    if let Some(v) = field("work_per_run", file.work_per_run, max.work_per_run)? {
        limits.work_per_run = v;
    }
    if let Some(v) = field("bytes_per_call", file.bytes_per_call, max.bytes_per_call)? {
        limits.bytes_per_call = v;
    }
    if let Some(v) = field("memory_bytes", file.memory_bytes, max.memory_bytes)? {
        limits.memory_bytes = v;
    }
    if let Some(v) = field("wall_ms", file.wall_ms, max.wall_ms)? {
        limits.wall_ms = v;
    }
    if let Some(v) = field("call_depth", file.call_depth, max.call_depth as u64)? {
        limits.call_depth = size(v);
    }
    if let Some(v) = field("string_size", file.string_size, max.string_size as u64)? {
        limits.string_size = size(v);
    }
    if let Some(v) = field("array_size", file.array_size, max.array_size as u64)? {
        limits.array_size = size(v);
    }
    if let Some(v) = field("map_size", file.map_size, max.map_size as u64)? {
        limits.map_size = size(v);
    }
    Ok(limits)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    title: String,
    #[serde(rename = "do")]
    todo: String,
    watch: String,
    #[serde(default)]
    checks: Vec<CheckFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckFile {
    check: String,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    threshold: Option<f64>,
    #[serde(default)]
    points: Option<f64>,
}

/// Where the format has objects: an array there (fields by position) is refused by path.
fn objects_where_expected(root: &Value) -> Result<(), GuideError> {
    let object = |v: &Value, path: &str| match v {
        Value::Array(_) if path.is_empty() => Err(refuse(
            "",
            "the file is a JSON array; it must be an object { ... }",
        )),
        Value::Array(_) => Err(refuse(
            path,
            "an array where an object { ... } with named keys belongs",
        )),
        _ => Ok(()),
    };
    object(root, "")?;
    let Some(steps) = root.get("steps").and_then(Value::as_array) else {
        return Ok(());
    };
    for (i, step) in steps.iter().enumerate() {
        object(step, &format!("steps[{i}]"))?;
        if let Some(checks) = step.get("checks").and_then(Value::as_array) {
            for (j, check) in checks.iter().enumerate() {
                object(check, &format!("steps[{i}].checks[{j}]"))?;
            }
        }
    }
    Ok(())
}

fn text(path: &str, value: &str, may_be_empty: bool) -> Result<(), GuideError> {
    if !may_be_empty && value.trim().is_empty() {
        return Err(refuse(path, "must not be empty"));
    }
    let n = value.chars().count();
    if n > MAX_TEXT {
        return Err(refuse(
            path,
            format!("{n} characters is more than the {MAX_TEXT} allowed"),
        ));
    }
    Ok(())
}

fn check(path: &str, c: CheckFile, seen: &[(String, &str)]) -> Result<GuideCheck, GuideError> {
    let Some(measure) = catalogue::find(&c.check) else {
        return Err(refuse(
            format!("{path}.check"),
            format!(
                "{:?} is not a check idlab measures; one of {}",
                c.check,
                catalogue::ids()
            ),
        ));
    };
    if let Some((at, _)) = seen.iter().find(|(_, id)| *id == measure.id) {
        return Err(refuse(
            format!("{path}.check"),
            format!("{} is already graded at {at}", measure.id),
        ));
    }
    if let Some(name) = &c.name {
        text(&format!("{path}.name"), name, false)?;
    }
    if let Some(t) = c.threshold {
        if measure.threshold.is_none() {
            return Err(refuse(
                format!("{path}.threshold"),
                format!(
                    "{} compares with a threshold it measures (the joint PIDs' own |e1|); it takes none",
                    measure.id
                ),
            ));
        }
        if !(t.is_finite() && t > 0.0 && t <= MAX_THRESHOLD) {
            return Err(refuse(
                format!("{path}.threshold"),
                format!("must be a finite number > 0 and <= {MAX_THRESHOLD}, got {t}"),
            ));
        }
    }
    let points = c.points.unwrap_or(1.0);
    if !(points.is_finite() && (0.0..=MAX_POINTS).contains(&points)) {
        return Err(refuse(
            format!("{path}.points"),
            format!("must be a finite number from 0 to {MAX_POINTS}, got {points}"),
        ));
    }
    Ok(GuideCheck {
        measure,
        name: c.name,
        threshold: c.threshold,
        points,
    })
}

impl Guide {
    /// A guide from its JSON text. The message names the field where the text goes wrong, as
    /// `guide file: steps[1].checks[0].threshold: must be a finite number > 0 ..., got -1`.
    pub fn from_json(text: &str) -> Result<Guide, GuideError> {
        if text.len() as u64 > MAX_INPUT_BYTES {
            return Err(refuse(
                "",
                format!(
                    "{} bytes is more than the {MAX_INPUT_BYTES} bytes allowed",
                    text.len()
                ),
            ));
        }
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let serde_error =
            |e: serde_json::Error| refuse(json_path(text, e.line(), e.column()), e.to_string());
        let root: Value = serde_json::from_str(text).map_err(serde_error)?;
        objects_where_expected(&root)?;
        let file: GuideFile = serde_json::from_str(text).map_err(serde_error)?;
        text_fields(&file)?;
        if file.steps.is_empty() {
            return Err(refuse("steps", "a guide needs at least one step"));
        }
        if file.steps.len() > MAX_STEPS {
            return Err(refuse(
                "steps",
                format!(
                    "{} steps is more than the {MAX_STEPS} allowed",
                    file.steps.len()
                ),
            ));
        }
        let mut seen: Vec<(String, &str)> = Vec::new();
        let mut steps = Vec::new();
        for (i, s) in file.steps.into_iter().enumerate() {
            if s.checks.len() > MAX_CHECKS {
                return Err(refuse(
                    format!("steps[{i}].checks"),
                    format!(
                        "{} checks is more than the {MAX_CHECKS} allowed",
                        s.checks.len()
                    ),
                ));
            }
            let mut checks = Vec::new();
            for (j, c) in s.checks.into_iter().enumerate() {
                let path = format!("steps[{i}].checks[{j}]");
                let c = check(&path, c, &seen)?;
                seen.push((path, c.measure.id));
                checks.push(c);
            }
            steps.push(Step {
                title: s.title,
                todo: s.todo,
                watch: s.watch,
                checks,
            });
        }
        let limits = limits(file.limits)?;
        Ok(Guide {
            limits,
            title: file.title,
            description: file.description.unwrap_or_default(),
            steps,
        })
    }
}

fn text_fields(file: &GuideFile) -> Result<(), GuideError> {
    text("title", &file.title, false)?;
    if let Some(d) = &file.description {
        text("description", d, true)?;
    }
    for (i, s) in file.steps.iter().enumerate() {
        text(&format!("steps[{i}].title"), &s.title, false)?;
        text(&format!("steps[{i}].do"), &s.todo, false)?;
        text(&format!("steps[{i}].watch"), &s.watch, true)?;
    }
    Ok(())
}
