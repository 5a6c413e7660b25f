//! `idlab compare`: the lab's experiments, run headlessly, as a student's lab report would show
//! them (one markdown table and the findings under it).

use std::fmt::Write;

use clap::builder::PossibleValuesParser;
use clap::Args;
use idlab_core::lab::scenario::{
    CircleSpec, ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::presets::{self, PlantOptions};
use idlab_core::reference::ReferenceSample;
use idlab_core::sim::metrics::{metrics, Metrics};
use idlab_core::sim::metrics_text::num;
use idlab_core::{JointKind, Robot, Workspace};

use crate::{InputError, Report};

mod findings;
mod scripts;

use findings::findings;

/// Arguments of `idlab compare`.
#[derive(Args, Debug)]
#[command(after_help = "\
Runs, for each robot: PID, computed torque (wn = 5), gravity compensation only and PD + gravity \
(wn = 5) on the set point (0.6, 0.4, 0) m from q = 0 and on the circle of centre (0.6, 0.2) m, \
radius 0.15 m, period 4 s; then computed torque on the circle at control periods 1, 10 and \
40 ms, with wn = 2, 5 and 10, and PID against computed torque with a 0.02 kg payload the model \
does not know (20% of the pen's 0.1 kg). The plant is SimTwo's (g = 9.81, Coulomb friction \
0.03 N m), the controllers' model the script's (g = 9.8, no friction); the model-based \
controllers run every 10 ms, the PID's own period, unless the row says otherwise. Prints a \
markdown report.

With --script FILE (repeatable) and/or --controller NAME (repeatable) it runs instead one \
scenario (--scenario FILE, as idlab simulate's, or simulate's defaults; --robot and --duration \
over it) under each script and each built-in controller, and prints their metrics side by side: \
final, RMS and max error, settling time, max |u| and saturated time per joint (--json: the \
runs' metrics as one JSON object). Each run is idlab simulate's with the same settings. A \
script that does not compile exits 2 with FILE:LINE:COL: what.")]
pub struct CompareArgs {
    /// Only this robot [default: both].
    #[arg(long, value_parser = PossibleValuesParser::new(["scara-horizontal", "scara-vertical"]))]
    robot: Option<String>,
    /// Length of every run, s [default: 5 for the set point, 8 for the circle].
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    duration: Option<f64>,
    /// A control script to compare (repeatable): one column of the side-by-side table.
    #[arg(long, value_name = "FILE")]
    script: Vec<String>,
    /// A built-in controller to compare (repeatable): one column of the side-by-side table.
    #[arg(long, value_name = "NAME", value_parser = PossibleValuesParser::new(["pid", "computed-torque", "gravity", "pd-gravity", "task-space"]))]
    controller: Vec<String>,
    /// The scenario of the side-by-side runs (JSON, as idlab simulate's --scenario).
    #[arg(long, value_name = "FILE")]
    scenario: Option<String>,
    /// Prints the side-by-side runs' metrics as one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Default length of the set-point runs, s.
pub const SET_POINT_S: f64 = 5.0;
/// Default length of the circle runs (two turns), s.
pub const CIRCLE_S: f64 = 8.0;
/// The control period of the comparison (the PID's own), s.
pub const PERIOD_S: f64 = 0.01;
/// The payload of the model-error experiment, kg: a 20% error on the pen's 0.1 kg.
pub const PAYLOAD_KG: f64 = 0.02;

/// The experiments, as the table's first column names them.
pub const SET_POINT: &str = "set point";
/// The circle on SimTwo's plant.
pub const CIRCLE: &str = "circle";
/// The circle with the plant equal to the controllers' model.
pub const CIRCLE_EXACT: &str = "circle, exact model";
/// The circle with the exact model's plant carrying the payload.
pub const CIRCLE_PAYLOAD: &str = "circle, exact model + 0.02 kg payload";
/// Computed torque's control period on the exact model's circle.
pub const CIRCLE_PERIOD: &str = "circle, exact model, control period";
/// Computed torque's wn on the exact model's circle.
pub const CIRCLE_WN: &str = "circle, exact model, wn";

/// The circle of the lab's experiments.
fn circle() -> ReferenceSpec {
    ReferenceSpec::Circle(CircleSpec {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    })
}

fn set_point() -> ReferenceSpec {
    ReferenceSpec::Target([0.6, 0.4, 0.0])
}

/// One row of the table.
struct Row {
    experiment: &'static str,
    robot: RobotPreset,
    kind: ControllerKind,
    label: String,
    period_s: f64,
    metrics: Metrics,
    error: Option<String>,
}

/// The runs of one robot.
fn experiments(robot: RobotPreset, duration: Option<f64>) -> Vec<(&'static str, String, Scenario)> {
    let base = |reference: ReferenceSpec, default_s: f64| Scenario {
        robot,
        reference,
        control_period_s: PERIOD_S,
        duration_s: duration.unwrap_or(default_s),
        ..Scenario::default()
    };
    let with = |s: &Scenario, kind: ControllerKind, wn: Option<f64>| Scenario {
        controller: ControllerSpec {
            kind,
            wn: wn.map(|w| vec![w; 3]),
            ..ControllerSpec::default()
        },
        ..s.clone()
    };
    let four = [
        (ControllerKind::Pid, "PID"),
        (ControllerKind::ComputedTorque, "computed torque, wn 5"),
        (ControllerKind::Gravity, "gravity only"),
        (ControllerKind::PdGravity, "PD + gravity, wn 5"),
    ];
    let mut runs = Vec::new();
    for (experiment, reference, default_s) in [
        (SET_POINT, set_point(), SET_POINT_S),
        (CIRCLE, circle(), CIRCLE_S),
    ] {
        let s = base(reference, default_s);
        for (kind, label) in four {
            runs.push((experiment, label.to_string(), with(&s, kind, None)));
        }
    }
    let exact = Scenario {
        exact_model: true,
        ..base(circle(), CIRCLE_S)
    };
    for (kind, label) in four {
        runs.push((CIRCLE_EXACT, label.to_string(), with(&exact, kind, None)));
    }
    // The exact model's plant with a payload the model does not know.
    let mut loaded = base(circle(), CIRCLE_S);
    loaded.plant = PlantOptions {
        payload_kg: PAYLOAD_KG,
        ..PlantOptions::exact()
    };
    for (kind, label) in &four[..2] {
        runs.push((
            CIRCLE_PAYLOAD,
            label.to_string(),
            with(&loaded, *kind, None),
        ));
    }
    for period in [0.001, 0.01, 0.04] {
        let s = Scenario {
            control_period_s: period,
            ..with(&exact, ControllerKind::ComputedTorque, Some(5.0))
        };
        runs.push((CIRCLE_PERIOD, "computed torque, wn 5".to_string(), s));
    }
    for wn in [2.0, 5.0, 10.0] {
        runs.push((
            CIRCLE_WN,
            format!("computed torque, wn {wn}"),
            with(&exact, ControllerKind::ComputedTorque, Some(wn)),
        ));
    }
    runs
}

/// Joint values in the sheet's units: degrees for revolute joints, mm for prismatic ones.
fn joint_values(robot: &Robot, values: &[f64]) -> String {
    robot
        .links()
        .iter()
        .zip(values)
        .map(|(link, v)| match link.joint {
            JointKind::Revolute => num(v.to_degrees()),
            JointKind::Prismatic => num(v * 1e3),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn plain(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| num(*v))
        .collect::<Vec<_>>()
        .join(", ")
}

fn path_mm(row: &Row) -> Option<f64> {
    row.metrics.path_rms_error_m.map(|m| m * 1e3)
}

/// Runs the experiments and returns the report.
pub fn run(a: &CompareArgs) -> Result<Report, InputError> {
    if scripts::wanted(a) {
        return scripts::run(a);
    }
    let robots = match a.robot.as_deref() {
        Some(name) => vec![name
            .parse::<RobotPreset>()
            .map_err(|e| InputError(e.to_string()))?],
        None => vec![RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical],
    };
    let mut rows = Vec::new();
    for &robot in &robots {
        for (experiment, label, s) in experiments(robot, a.duration) {
            let session = s.run().map_err(|e| match (e.field(), a.duration) {
                (Some("duration_s"), Some(d)) => InputError(format!("--duration {d}: {e}")),
                _ => InputError(format!("{experiment}, {label}: {e}")),
            })?;
            rows.push(Row {
                experiment,
                robot,
                kind: s.controller.kind,
                label,
                period_s: s.sample_period_s(),
                metrics: metrics(&session),
                error: session.error().map(|e| e.to_string()),
            });
        }
    }
    let mut out = String::new();
    let durations = match a.duration {
        Some(d) => format!("{d} s runs"),
        None => format!("{SET_POINT_S} s set-point runs, {CIRCLE_S} s circle runs"),
    };
    let _ = writeln!(
        out,
        "# idlab compare: independent joint against multivariable control\n"
    );
    let _ = writeln!(
        out,
        "SimTwo's plant (g = 9.81 m/s^2, Coulomb friction 0.03 N m) under the script's model \
         (g = 9.8, no friction); set point (0.6, 0.4, 0) m and circle centre (0.6, 0.2) m, \
         radius 0.15 m, period 4 s, from q = 0; {durations}, 1 ms physics. Errors are \
         q - q_d (deg, deg, mm); the path error is the pen's RMS distance from the circle over \
         the second half of each run; settling is the slowest joint's (- if one never settles).\n"
    );
    let _ = writeln!(
        out,
        "| experiment | robot | controller | T (ms) | final error (deg, deg, mm) | RMS error (deg, deg, mm) | settling (s) | path RMS (mm) | max \\|u\\| (N m, N m, N) |"
    );
    let _ = writeln!(out, "|---|---|---|---:|---|---|---:|---:|---|");
    for row in &rows {
        let model = presets::scara_model(row.robot.orientation());
        let m = &row.metrics;
        let settling = if m.settling_time_s.iter().all(Option::is_some) {
            num(m
                .settling_time_s
                .iter()
                .flatten()
                .fold(0.0, |a: f64, b| a.max(*b)))
        } else {
            String::from("-")
        };
        let final_error = match &row.error {
            Some(e) => format!("stopped: {e}"),
            None => joint_values(&model, &m.final_error),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            row.experiment,
            row.robot.name(),
            row.label,
            ms(row.period_s),
            final_error,
            joint_values(&model, &m.rms_error),
            settling,
            path_mm(row).map(num).unwrap_or_else(|| String::from("-")),
            plain(&m.max_abs_u),
        );
    }
    let _ = writeln!(out, "\n## Findings\n");
    for &robot in &robots {
        findings(&mut out, robot, &rows);
    }
    Ok(Report::ok(out))
}

/// A period in ms: 1, 10, 40.
fn ms(period_s: f64) -> String {
    format!("{}", (period_s * 1e6).round() / 1e3)
}
