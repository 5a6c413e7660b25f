//! From `idlab simulate`'s flags to a scenario: points, circles and path files parsed, each
//! value remembered with the flag it came from so that errors name the flag.

use idlab_core::lab::scenario::{
    CircleSpec, ControllerKind, GainSet, PathSpec, ReferenceSpec, RobotPreset, Scenario,
    ScenarioError,
};
use idlab_core::presets;
use idlab_core::scara_ik::{Elbow, Scara};

use super::SimulateArgs;
use crate::{args, InputError};

/// Where each scenario field came from, to name it in an error message.
pub(super) struct Provenance {
    /// (field prefix, the flag and its value as given).
    flags: Vec<(&'static str, String)>,
    /// The scenario file, if any.
    file: Option<String>,
}

impl Provenance {
    fn note(&mut self, field: &'static str, flag: &str, value: &str) {
        self.flags.push((field, format!("{flag} {value}")));
    }

    /// The error's message, prefixed with the flag that set the field (or the scenario file).
    pub(super) fn explain(&self, e: &ScenarioError) -> InputError {
        let message = e.to_string();
        let from_flag = e.field().and_then(|field| {
            self.flags
                .iter()
                .filter(|(prefix, _)| field.starts_with(prefix))
                .max_by_key(|(prefix, _)| prefix.len())
                .map(|(_, flag)| flag.clone())
        });
        match (from_flag, &self.file) {
            (Some(flag), _) => InputError(format!("{flag}: {message}")),
            (None, Some(file)) => InputError(format!("--scenario {file}: {message}")),
            (None, None) => InputError(message),
        }
    }
}

/// A point x,y,z for flag `flag`.
fn point(flag: &str, text: &str) -> Result<[f64; 3], InputError> {
    let v = args::numbers(flag, text)?;
    match v[..] {
        [x, y, z] => Ok([x, y, z]),
        _ => Err(InputError(format!(
            "{flag} {text}: expected 3 comma-separated values x,y,z, got {}",
            v.len()
        ))),
    }
}

/// `circle:cx,cy,r,period_s[,z]`.
fn trajectory(text: &str) -> Result<CircleSpec, InputError> {
    let flag = "--trajectory";
    let Some(values) = text.strip_prefix("circle:") else {
        return Err(InputError(format!(
            "{flag} {text}: expected circle:cx,cy,r,period_s (the only trajectory kind; use --path for polylines)"
        )));
    };
    let v = args::numbers(flag, values)?;
    let (cx, cy, radius, period_s, z) = match v[..] {
        [cx, cy, r, p] => (cx, cy, r, p, 0.0),
        [cx, cy, r, p, z] => (cx, cy, r, p, z),
        _ => {
            return Err(InputError(format!(
                "{flag} {text}: expected circle:cx,cy,r,period_s (4 numbers, or 5 with z), got {} numbers",
                v.len()
            )))
        }
    };
    Ok(CircleSpec {
        center: [cx, cy],
        z,
        radius,
        period_s,
    })
}

/// The points of a path file and the line each came from.
fn path_file(file: &str) -> Result<(Vec<[f64; 3]>, Vec<usize>), InputError> {
    let text = args::read_file("--path", file)?;
    let mut points = Vec::new();
    let mut lines = Vec::new();
    let mut first = true;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        let header = first && parsed.iter().all(Option::is_none);
        first = false;
        if header {
            continue;
        }
        let bad = |why: String| InputError(format!("--path {file} line {}: {why}: {raw:?}", i + 1));
        if fields.len() != 3 {
            return Err(bad(format!(
                "expected 3 comma-separated numbers x,y,z, got {} fields",
                fields.len()
            )));
        }
        let mut p = [0.0; 3];
        for (a, (f, v)) in fields.iter().zip(&parsed).enumerate() {
            match v {
                Some(v) if v.is_finite() => p[a] = *v,
                Some(_) => return Err(bad(format!("value {} ({f}) is not finite", a + 1))),
                None => return Err(bad(format!("value {} ({f:?}) is not a number", a + 1))),
            }
        }
        points.push(p);
        lines.push(i + 1);
    }
    if points.len() < 2 {
        return Err(InputError(format!(
            "--path {file}: a path needs at least 2 points, the file has {}",
            points.len()
        )));
    }
    Ok((points, lines))
}

/// The scenario the file and the flags make, and where each value came from.
pub(super) fn scenario(a: &SimulateArgs) -> Result<(Scenario, Provenance), InputError> {
    let mut s = match &a.scenario {
        Some(file) => {
            let text = args::read_file("--scenario", file)?;
            Scenario::from_json(&text).map_err(|e| InputError(format!("--scenario {file}: {e}")))?
        }
        None => Scenario::default(),
    };
    let mut p = Provenance {
        flags: Vec::new(),
        file: a.scenario.clone(),
    };
    let from_name = |e: ScenarioError| InputError(e.to_string());
    if let Some(r) = &a.robot {
        s.robot = r.parse::<RobotPreset>().map_err(from_name)?;
    }
    if let Some(c) = &a.controller {
        s.controller.kind = c.parse::<ControllerKind>().map_err(from_name)?;
    }
    if let Some(g) = &a.gains {
        s.controller.gains = g.parse::<GainSet>().map_err(from_name)?;
    }
    for (flag, field, text, slot) in [
        ("--wn", "controller.wn", &a.wn, &mut s.controller.wn),
        ("--kp", "controller.kp", &a.kp, &mut s.controller.kp),
        ("--ki", "controller.ki", &a.ki, &mut s.controller.ki),
        ("--kd", "controller.kd", &a.kd, &mut s.controller.kd),
    ] {
        if let Some(text) = text {
            *slot = Some(args::numbers(flag, text)?);
            p.note(field, flag, text);
        }
    }
    if let Some(d) = &a.derivative {
        // The parser took only the names the core knows.
        if let Some(form) = idlab_core::control::Derivative::from_name(d) {
            s.controller.derivative = Some(form);
        }
    }
    if let Some(e) = &a.elbow {
        s.elbow = if e == "positive" {
            Elbow::Positive
        } else {
            Elbow::Negative
        };
    }
    if let Some(text) = &a.q0 {
        s.q0 = args::numbers("--q0", text)?;
        p.note("q0", "--q0", text);
    }
    for (flag, field, value, slot) in [
        ("--duration", "duration_s", a.duration, &mut s.duration_s),
        (
            "--control-period",
            "control_period_s",
            a.control_period,
            &mut s.control_period_s,
        ),
        ("--dt", "dt_s", a.dt, &mut s.dt_s),
        (
            "--payload",
            "plant.payload_kg",
            a.payload,
            &mut s.plant.payload_kg,
        ),
        ("--g", "plant.g", a.g, &mut s.plant.g),
    ] {
        if let Some(v) = value {
            *slot = v;
            p.note(field, flag, &v.to_string());
        }
    }
    if a.no_friction {
        s.plant.coulomb = false;
    }
    if a.exact_model {
        s.exact_model = true;
        p.note("exact_model", "--exact-model", "");
    }
    if let Some(text) = &a.target {
        s.reference = ReferenceSpec::Target(point("--target", text)?);
        p.note("reference", "--target", text);
    }
    if let Some(text) = &a.joint_target {
        s.reference = ReferenceSpec::Joint(args::numbers("--joint-target", text)?);
        p.note("reference", "--joint-target", text);
    }
    if let Some(text) = &a.trajectory {
        s.reference = ReferenceSpec::Circle(trajectory(text)?);
        p.note("reference", "--trajectory", text);
    }
    match (&a.path, a.speed) {
        (Some(file), speed) => {
            let (points, lines) = path_file(file)?;
            check_path_points(&s, file, &points, &lines)?;
            let speed = speed.unwrap_or(idlab_core::lab::scenario::DEFAULT_PATH_SPEED);
            s.reference = ReferenceSpec::Path(PathSpec { points, speed });
            p.note("reference", "--path", file);
            if let Some(v) = a.speed {
                p.note("reference.path.speed", "--speed", &v.to_string());
            }
        }
        (None, Some(v)) => match &mut s.reference {
            ReferenceSpec::Path(path) => {
                path.speed = v;
                p.note("reference.path.speed", "--speed", &v.to_string());
            }
            _ => {
                return Err(InputError(format!(
                    "--speed {v}: only a path (--path, or a scenario's reference.path) has a speed"
                )))
            }
        },
        (None, None) => {}
    }
    Ok((s, p))
}

/// Each point of a path file within reach, or an error naming its line.
fn check_path_points(
    s: &Scenario,
    file: &str,
    points: &[[f64; 3]],
    lines: &[usize],
) -> Result<(), InputError> {
    let model = presets::scara_model(s.robot.orientation());
    let Some(scara) = Scara::from_robot(&model) else {
        return Ok(());
    };
    for (p, line) in points.iter().zip(lines) {
        if let Err(e) = scara.inverse(p[0], p[1], p[2], s.elbow) {
            return Err(InputError(format!(
                "--path {file} line {line}: point ({}, {}, {}) m is unreachable: {e}",
                p[0], p[1], p[2]
            )));
        }
    }
    Ok(())
}

pub(super) fn reference_name(r: &ReferenceSpec) -> &'static str {
    match r {
        ReferenceSpec::Target(_) => "set point",
        ReferenceSpec::Joint(_) => "joint set point",
        ReferenceSpec::Circle(_) => "circle",
        ReferenceSpec::Path(_) => "path",
    }
}
