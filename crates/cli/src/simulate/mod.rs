//! `idlab simulate`: one run of the lab (robot, plant, controller, reference) and its metrics.

use clap::builder::PossibleValuesParser;
use clap::Args;
use idlab_core::sim::metrics::metrics;
use serde::Serialize;

use crate::{InputError, Report};

mod csv;
mod input;
mod script;

use input::{reference_name, scenario};
pub(crate) use script::load as load_script;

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
stderr, before the run), 1 when the run diverges (the JSON is still printed, with \"error\").

With --script FILE a control script is the controller (\"controller\": \"script\"), called at t = 0 \
and every --control-period with the measured state; --wn is its s.wn. A script that does not \
compile, defines no fn control(s) or calls an unknown function exits 2 with FILE:LINE:COL: what; \
one that fails at a call (a wrong-sized or non-finite command, a type error, its operation \
limit) stops the run there: the JSON is printed with \"error\" (FILE:LINE:COL: at t = .. s, \
what) and the exit status is 1. What the script prints goes to stderr. With --csv, the values \
the script watches (watch(name, value), MatrixToRangeF) follow the log's columns: name for a \
number, name[0], name[1], ... for a Vector, name[0][0], name[0][1], ... (row by row) for a \
Matrix, indexed from 0 as the script indexes; a cell is empty where that call did not watch \
the name (docs/scripts.md).")]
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
    /// The PID's gain set: the scene's own, Kp (3, 4, 5) and Kd (25, 50, 1), the PID the lab
    /// ran; or idlab's critically damped Kd (V s/rad, meant for --derivative textbook)
    /// [default: simtwo].
    #[arg(long, value_parser = PossibleValuesParser::new(["simtwo", "critically-damped"]))]
    gains: Option<String>,
    /// PID proportional gains, V/rad or V/m (with critically-damped, Kd follows them).
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    kp: Option<String>,
    /// PID integral gains, per sample (V/(rad s) with the textbook derivative) [default: 0,0,0].
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    ki: Option<String>,
    /// PID derivative gains: per sample, V per rad of error change over one 10 ms sample (V s/rad
    /// with the textbook derivative).
    #[arg(long, allow_hyphen_values = true, value_name = "K1,K2,K3")]
    kd: Option<String>,
    /// The PID's derivative: per-sample, Kd (e_k - e_k-1) as SimTwo's CalcPID in the lab's
    /// 2021 build; textbook, over the 10 ms period; physics-step, over the 1 ms physics step
    /// (SimTwo's 2022 change) [default: per-sample].
    #[arg(long, value_parser = PossibleValuesParser::new(["per-sample", "textbook", "physics-step"]))]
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
    /// A control script (Rhai, `fn control(s)`; see docs/scripts.md) as the
    /// controller, every --control-period, with --wn as its s.wn; the other flags as without.
    #[arg(long, value_name = "FILE", conflicts_with = "print_scenario")]
    script: Option<String>,
}

/// The JSON summary.
#[derive(Serialize)]
struct Output {
    robot: String,
    controller: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    script: Option<String>,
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

/// Runs a session built from `s` under the script (if any) or `s`'s own controller: the
/// control period and the error that stopped the run, if one did. `idlab compare --script`
/// runs through here too, so that its numbers are `simulate`'s.
pub(crate) fn run_session(
    s: &idlab_core::lab::scenario::Scenario,
    script: Option<idlab_script::Script>,
    session: &mut idlab_core::Session,
) -> (f64, Option<String>) {
    let (period, error, _) = run_watched(s, script, session, false);
    (period, error)
}

/// [`run_session`], with the script's watched values of every call when `watch` is set.
fn run_watched(
    s: &idlab_core::lab::scenario::Scenario,
    script: Option<idlab_script::Script>,
    session: &mut idlab_core::Session,
    watch: bool,
) -> (f64, Option<String>, Vec<idlab_script::WatchRow>) {
    match script {
        Some(script) => {
            let (error, watches) = script::run(script, s, session, watch);
            (s.control_period_s, error, watches)
        }
        None => {
            s.run_built(session);
            (
                s.sample_period_s(),
                session.error().map(|e| e.to_string()),
                Vec::new(),
            )
        }
    }
}

/// Runs the command: the JSON summary, and the divergence error if the run stopped early.
pub fn run(a: &SimulateArgs) -> Result<Report, InputError> {
    // The log never takes the place of an input (a student's script overwritten by its run).
    if let Some(csv) = a.csv.as_deref() {
        crate::output::refuse_inputs(
            "--csv",
            csv,
            &[
                ("--script", a.script.as_deref()),
                ("--scenario", a.scenario.as_deref()),
                ("--path", a.path.as_deref()),
            ],
        )?;
    }
    let (s, provenance) = scenario(a)?;
    let mut session = s.build().map_err(|e| provenance.explain(&e))?;
    if a.print_scenario {
        return Ok(Report::ok(
            s.to_json().map_err(|e| InputError(e.to_string()))?,
        ));
    }
    // The script is compiled and checked before anything is written.
    let script = a.script.as_deref().map(script::load).transpose()?;
    // Start the CSV before the run, so that a bad path fails fast; it is put in place whole
    // after the run.
    let csv = a
        .csv
        .as_deref()
        .map(|file| {
            crate::output::OutputFile::create(std::path::Path::new(file))
                .map(|f| (file, f))
                .map_err(|e| InputError(format!("--csv {file}: cannot create the file: {e}")))
        })
        .transpose()?;
    let controller = match &script {
        Some(_) => String::from("script"),
        None => s.controller.kind.name().to_string(),
    };
    let (control_period_s, error, watches) = run_watched(&s, script, &mut session, csv.is_some());
    let m = metrics(&session);
    let written = csv.and_then(|(file, f)| {
        f.commit(csv::text(session.log(), &watches).as_bytes())
            .err()
            .map(|e| format!("cannot write --csv {file}: {e}"))
    });
    let out = Output {
        robot: s.robot.name().to_string(),
        controller,
        script: a.script.clone(),
        reference: reference_name(&s.reference),
        exact_model: s.exact_model,
        duration_s: s.duration_s,
        t_end_s: session.t_s(),
        control_period_s,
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
    let failure = match (error, written) {
        (Some(e), Some(w)) => Some(format!("{e}; {w}")),
        (e, w) => e.or(w),
    };
    Ok(Report {
        stdout: json,
        failure,
    })
}
