//! `idlab simulate`: one run of the lab (robot, plant, controller, reference) and its metrics.

use std::io::Write;

use clap::builder::PossibleValuesParser;
use clap::Args;
use idlab_core::lab::scenario::{
    CircleSpec, ControllerKind, GainSet, PathSpec, ReferenceSpec, RobotPreset, Scenario,
    ScenarioError,
};
use idlab_core::presets;
use idlab_core::scara_ik::{Elbow, Scara};
use idlab_core::sim::metrics::metrics;
use serde::Serialize;

use crate::{args, InputError, Report};

/// Arguments of `idlab simulate`.
#[derive(Args, Debug)]
#[command(after_help = "\
Every flag is optional; without --scenario the defaults are the lab's headline run: the \
vertical SCARA on SimTwo's plant (g = 9.81, Coulomb friction 0.03 N m) under computed torque \
(wn = 5) from the script's model (g = 9.8, no friction), set point (0.6, 0.4, 0) m from q = 0, \
1 ms physics, 40 ms control, 5 s.

With --scenario FILE the file gives the starting values and every flag given alongside it \
overrides the file's value (a reference flag replaces the file's whole reference).

Prints one JSON object: per joint final_error, rms_error, max_abs_error (q - q_d, rad or m), \
settling_time_s (null if never settled), max_abs_u (N m or N), saturated_s; path_rms_error_m \
for a trajectory (second half of the run); steps. Exit status 2 for bad input (one line on \
stderr, before the run), 1 when the run diverges (the JSON is still printed, with \"error\").")]
pub struct SimulateArgs {
    /// A scenario file (JSON) holding any of the settings; flags given with it override them.
    #[arg(long, value_name = "FILE")]
    scenario: Option<String>,
    /// The robot [default: scara-vertical].
    #[arg(long, value_parser = PossibleValuesParser::new(["scara-horizontal", "scara-vertical"]))]
    robot: Option<String>,
    /// The controller [default: computed-torque].
    #[arg(long, value_parser = PossibleValuesParser::new(["pid", "computed-torque", "gravity", "pd-gravity", "task-space"]))]
    controller: Option<String>,
    /// Natural frequencies, rad/s: per joint (computed torque, PD + gravity) or per task axis
    /// x,y,z (task space) [default: 5,5,5].
    #[arg(long, allow_hyphen_values = true, value_name = "W1,W2,W3")]
    wn: Option<String>,
    /// The PID's gain set: the scene's Kp with critically damped Kd, or the scene's own
    /// Kd (25, 50, 1), unstable at 10 ms [default: default].
    #[arg(long, value_parser = PossibleValuesParser::new(["default", "simtwo"]))]
    gains: Option<String>,
    /// PID proportional gains, V/rad or V/m (with the default set, Kd follows them).
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    kp: Option<String>,
    /// PID integral gains, V/(rad s) [default: 0,0,0].
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    ki: Option<String>,
    /// PID derivative gains, V s/rad.
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    kd: Option<String>,
    /// The PID's derivative: over its 10 ms period, or over the 1 ms physics step (SimTwo's
    /// quirk) [default: textbook].
    #[arg(long, value_parser = PossibleValuesParser::new(["textbook", "simtwo"]))]
    derivative: Option<String>,
    /// Set point of the pen tip, m [default: 0.6,0.4,0].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "X,Y,Z",
        group = "reference"
    )]
    target: Option<String>,
    /// Set point in joint space, rad and m.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "Q1,Q2,Q3",
        group = "reference"
    )]
    joint_target: Option<String>,
    /// A circle of the pen tip: circle:cx,cy,r,period_s (and optionally ,z), m and s.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "circle:CX,CY,R,PERIOD",
        group = "reference"
    )]
    trajectory: Option<String>,
    /// A polyline of pen-tip points: a CSV file with x,y,z per line (m), an optional header
    /// line, blank lines and # comments ignored.
    #[arg(long, value_name = "FILE", group = "reference")]
    path: Option<String>,
    /// Mean speed along the --path, m/s [default: 0.1].
    #[arg(long, allow_hyphen_values = true, value_name = "M_PER_S")]
    speed: Option<f64>,
    /// Arm solution of task-space references (sign of q2) [default: negative].
    #[arg(long, value_parser = PossibleValuesParser::new(["positive", "negative"]))]
    elbow: Option<String>,
    /// Initial joint values, at rest [default: 0,0,0].
    #[arg(long, allow_hyphen_values = true, value_name = "Q1,Q2,Q3")]
    q0: Option<String>,
    /// Length of the run, s [default: 5].
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    duration: Option<f64>,
    /// Control period of every controller but the PID (which runs every 10 ms, as SimTwo's
    /// pidposition), s [default: 0.04, SimTwo's script].
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    control_period: Option<f64>,
    /// Physics step, s [default: 0.001].
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    dt: Option<f64>,
    /// A payload at the pen tip, kg (in the plant only).
    #[arg(long, allow_hyphen_values = true, value_name = "KG")]
    payload: Option<f64>,
    /// The plant's gravity, m/s^2 [default: 9.81, SimTwo's engine].
    #[arg(long, allow_hyphen_values = true, value_name = "M_PER_S2")]
    g: Option<f64>,
    /// No Coulomb friction in the plant.
    #[arg(long)]
    no_friction: bool,
    /// Makes the plant the controller's model: g = 9.8, no friction, no payload.
    #[arg(long)]
    exact_model: bool,
    /// Writes the log (one row per control sample) to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<String>,
    /// Prints the scenario the flags make (JSON, for --scenario) instead of running it.
    #[arg(long)]
    print_scenario: bool,
}

/// The JSON summary.
#[derive(Serialize)]
struct Output {
    robot: String,
    controller: String,
    reference: &'static str,
    exact_model: bool,
    duration_s: f64,
    t_end_s: f64,
    control_period_s: f64,
    dt_s: f64,
    final_error: Vec<f64>,
    rms_error: Vec<f64>,
    max_abs_error: Vec<f64>,
    settling_time_s: Vec<Option<f64>>,
    max_abs_u: Vec<f64>,
    saturated_s: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    path_rms_error_m: Option<f64>,
    steps: u64,
    log_rows: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// Where each scenario field came from, to name it in an error message.
struct Provenance {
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
    fn explain(&self, e: &ScenarioError) -> InputError {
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
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError(format!("--path {file}: cannot read the file: {e}")))?;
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
fn scenario(a: &SimulateArgs) -> Result<(Scenario, Provenance), InputError> {
    let mut s = match &a.scenario {
        Some(file) => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| InputError(format!("--scenario {file}: cannot read the file: {e}")))?;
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
        s.controller.derivative = match d.as_str() {
            "simtwo" => idlab_core::control::Derivative::Simtwo,
            _ => idlab_core::control::Derivative::Textbook,
        };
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

fn reference_name(r: &ReferenceSpec) -> &'static str {
    match r {
        ReferenceSpec::Target(_) => "set point",
        ReferenceSpec::Joint(_) => "joint set point",
        ReferenceSpec::Circle(_) => "circle",
        ReferenceSpec::Path(_) => "path",
    }
}

/// Runs the command: the JSON summary, and the divergence error if the run stopped early.
pub fn run(a: &SimulateArgs) -> Result<Report, InputError> {
    let (s, provenance) = scenario(a)?;
    let mut session = s.build().map_err(|e| provenance.explain(&e))?;
    if a.print_scenario {
        return Ok(Report::ok(
            s.to_json().map_err(|e| InputError(e.to_string()))?,
        ));
    }
    // Open the CSV before the run, so that a bad path fails fast.
    let mut csv = a
        .csv
        .as_deref()
        .map(|file| {
            std::fs::File::create(file)
                .map(|f| (file, std::io::BufWriter::new(f)))
                .map_err(|e| InputError(format!("--csv {file}: cannot create the file: {e}")))
        })
        .transpose()?;
    s.run_built(&mut session);
    let m = metrics(&session);
    let error = session.error().map(|e| e.to_string());
    if let Some((file, w)) = csv.as_mut() {
        w.write_all(session.log().to_csv().as_bytes())
            .and_then(|()| w.flush())
            .map_err(|e| InputError(format!("--csv {file}: cannot write the file: {e}")))?;
    }
    let out = Output {
        robot: s.robot.name().to_string(),
        controller: s.controller.kind.name().to_string(),
        reference: reference_name(&s.reference),
        exact_model: s.exact_model,
        duration_s: s.duration_s,
        t_end_s: session.t_s(),
        control_period_s: s.sample_period_s(),
        dt_s: s.dt_s,
        final_error: m.final_error,
        rms_error: m.rms_error,
        max_abs_error: m.max_abs_error,
        settling_time_s: m.settling_time_s,
        max_abs_u: m.max_abs_u,
        saturated_s: m.saturated_s,
        path_rms_error_m: m.path_rms_error_m,
        steps: m.steps,
        log_rows: session.log().len(),
        error: error.clone(),
    };
    let json =
        serde_json::to_string(&out).map_err(|e| InputError(format!("cannot write JSON: {e}")))?;
    Ok(Report {
        stdout: json,
        failure: error,
    })
}
