//! The guide's experiments: the scenarios, the runs and what each check reads from them.

use idlab_core::lab::scenario::{
    ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::sim::metrics::metrics;
use idlab_core::sim::{ForceKind, PointForce};
use idlab_core::Session;
use nalgebra::Vector3;

use super::measure::{band_entry, errors, joints, q_at, sheet, short, transient};
use super::{CheckResult, Comparison, Source};
use crate::runner::{RunError, ScriptRunner};
use crate::script::Script;

/// The sheet's wn for every check, rad/s.
pub const DEFAULT_WN: f64 = 5.0;
/// Length of the set-point runs at 40 ms, s.
pub const SET_POINT_S: f64 = 10.0;
/// The set point's band, deg for the revolute joints (mm for the pen axis).
pub const BAND: f64 = 0.1;
/// The band must hold over the run's last this many seconds.
pub const BAND_HELD_S: f64 = 1.0;
/// The transient runs' control period, s.
pub const FAST_PERIOD_S: f64 = 0.001;
/// Length of the transient runs, s.
pub const TRANSIENT_RUN_S: f64 = 2.0;
/// When the transient's e(t)/e(0) is compared with (1 + wn t) e^(-wn t), s.
pub const TRANSIENT_T_S: f64 = 0.5;
/// The largest overshoot allowed, % of e(0).
pub const OVERSHOOT_PCT: f64 = 2.0;
/// The largest |e(t)/e(0) - (1 + wn t) e^(-wn t)| allowed.
pub const RATIO_TOLERANCE: f64 = 0.03;
/// A joint counts in the transient when |e(0)| exceeds this, rad or m.
pub const MOVED: f64 = 1e-3;
/// Length of the runs against the PID on SimTwo's plant, s.
pub const PID_RUN_S: f64 = 5.0;
/// The pose the gravity-only checks start from, rad and m.
pub const POSE: [f64; 3] = [0.5, -1.0, 0.02];
/// How long the pose must hold before the push, s.
pub const HOLD_S: f64 = 1.0;
/// How long the push lasts, s.
pub const PUSH_S: f64 = 0.5;
/// The push at link 2's end, N, across link 2 in the arm's plane.
pub const PUSH_FORCE_N: f64 = 1.5;
/// Time after the push for the arm to come to rest, s.
pub const SETTLE_S: f64 = 0.5;
/// Time after that over which it must stay, s.
pub const STAY_S: f64 = 2.0;
/// Largest drift of a held pose, deg (mm for the pen axis).
pub const DRIFT: f64 = 0.5;
/// The push must move the arm at least this far, deg.
pub const GIVES_WAY_DEG: f64 = 2.0;

fn scenario(robot: RobotPreset, exact_model: bool, period_s: f64, duration_s: f64) -> Scenario {
    Scenario {
        robot,
        exact_model,
        control_period_s: period_s,
        duration_s,
        controller: ControllerSpec {
            wn: Some(vec![DEFAULT_WN; 3]),
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    }
}

/// Builds `s`, runs `drive` with the script as its controller; the session and, if the run
/// stopped, why.
fn run(
    source: &Source,
    s: &Scenario,
    drive: impl FnOnce(&mut ScriptRunner, &mut Session) -> Result<(), RunError>,
) -> Result<(Session, Option<String>), String> {
    let script = Script::compile(source.name, source.text).map_err(|e| e.to_string())?;
    let mut session = s.build().map_err(|e| e.to_string())?;
    let mut runner = ScriptRunner::new(script, &session, &[DEFAULT_WN; 3]);
    let stopped = drive(&mut runner, &mut session)
        .err()
        .map(|e| e.to_string());
    Ok((session, stopped))
}

/// A run for its full length.
fn run_scenario(source: &Source, s: &Scenario) -> Result<(Session, Option<String>), String> {
    run(source, s, |runner, session| {
        runner.run_for(session, s.duration_s)
    })
}

/// The run's error as the measure's error: a stopped run measures nothing.
fn completed(run: &Result<(Session, Option<String>), String>) -> Result<&Session, String> {
    match run {
        Ok((session, None)) => Ok(session),
        Ok((_, Some(e))) => Err(format!("the run stopped: {e}")),
        Err(e) => Err(e.clone()),
    }
}

fn orientation_name(robot: RobotPreset) -> &'static str {
    match robot {
        RobotPreset::ScaraHorizontal => "horizontal",
        RobotPreset::ScaraVertical => "vertical",
    }
}

/// Steps 2 and 3: the set point at 40 ms, the transient at 1 ms, the PID comparison.
pub(super) fn inverse_dynamics(source: &Source) -> Vec<CheckResult> {
    let mut out = Vec::new();
    for (robot, band_step, transient_step) in [
        (RobotPreset::ScaraHorizontal, ("2c", "2c-set-point"), "2d"),
        (RobotPreset::ScaraVertical, ("3c", "3c-set-point"), "3d"),
    ] {
        let name = orientation_name(robot);
        let s = scenario(robot, true, 0.04, SET_POINT_S);
        let r = run_scenario(source, &s);
        let (measured, note) = match completed(&r) {
            Ok(session) => {
                let model = session.model();
                let tail = errors(session)
                    .into_iter()
                    .filter(|(t, ..)| *t >= SET_POINT_S - BAND_HELD_S - 1e-9)
                    .flat_map(|(_, e, _)| {
                        (0..e.len())
                            .map(|k| sheet(model, k, e[k]).abs())
                            .collect::<Vec<_>>()
                    })
                    .fold(0.0, f64::max);
                let (entry, last) = band_entry(session, BAND);
                let since = match entry {
                    Some(t) => format!("below {BAND} from t = {} s", short(t)),
                    None => String::from("outside the band at the end"),
                };
                (
                    Ok(tail),
                    format!("{since}; e at the end {}", joints(model, &last)),
                )
            }
            Err(e) => (Err(e), String::new()),
        };
        out.push(CheckResult::new(
            band_step.0,
            band_step.1,
            format!(
                "{name} set point, exact model, 40 ms: |e| < {BAND} deg within {SET_POINT_S} s \
                 (largest |e| over its last {BAND_HELD_S} s)"
            ),
            measured,
            (Comparison::Below, BAND, "deg"),
            note,
        ));
        out.extend(transient_checks(source, robot, transient_step));
    }
    out.push(against_pid(source));
    out
}

/// 2d / 3d: critically damped at a 1 ms period.
fn transient_checks(source: &Source, robot: RobotPreset, step: &'static str) -> Vec<CheckResult> {
    let name = orientation_name(robot);
    let s = scenario(robot, true, FAST_PERIOD_S, TRANSIENT_RUN_S);
    let r = run_scenario(source, &s);
    let measured = completed(&r)
        .and_then(|session| transient(session, &[DEFAULT_WN; 3], TRANSIENT_T_S, MOVED));
    let w = DEFAULT_WN * TRANSIENT_T_S;
    let expected = (1.0 + w) * (-w).exp();
    let (overshoot, deviation, note) = match measured {
        Ok((o, d, ratios)) => {
            let shown: Vec<String> = ratios
                .iter()
                .enumerate()
                .filter(|(_, r)| r.is_finite())
                .map(|(k, r)| format!("joint {}: {}", k + 1, short(*r)))
                .collect();
            (
                Ok(o),
                Ok(d),
                format!("e({TRANSIENT_T_S} s)/e(0): {}", shown.join(", ")),
            )
        }
        Err(e) => (Err(e.clone()), Err(e), String::new()),
    };
    let (overshoot_id, ratio_id) = match step {
        "2d" => ("2d-overshoot", "2d-critical-damping"),
        _ => ("3d-overshoot", "3d-critical-damping"),
    };
    vec![
        CheckResult::new(
            step,
            overshoot_id,
            format!("{name}, exact model, 1 ms: no overshoot beyond {OVERSHOOT_PCT} % of e(0)"),
            overshoot,
            (Comparison::AtMost, OVERSHOOT_PCT, "%"),
            String::from("largest -e(t)/e(0) over the joints that move"),
        ),
        CheckResult::new(
            step,
            ratio_id,
            format!(
                "{name}, exact model, 1 ms: e({TRANSIENT_T_S} s)/e(0) within {RATIO_TOLERANCE} \
                 of (1 + wn t) e^(-wn t) = {} (wn = {DEFAULT_WN})",
                short(expected)
            ),
            deviation,
            (Comparison::AtMost, RATIO_TOLERANCE, ""),
            note,
        ),
    ]
}

/// 3e: on SimTwo's plant, vertical, the script's joint 1 ends nearer its set point than the
/// joint PIDs' (which gravity pulls off it).
fn against_pid(source: &Source) -> CheckResult {
    let s = scenario(RobotPreset::ScaraVertical, false, 0.04, PID_RUN_S);
    let pid = Scenario {
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            ..ControllerSpec::default()
        },
        ..s.clone()
    };
    let pid_e1 = pid
        .run()
        .map_err(|e| e.to_string())
        .and_then(|session| match session.error() {
            Some(e) => Err(format!("the PID run stopped: {e}")),
            None => Ok(metrics(&session).final_error[0].to_degrees().abs()),
        });
    let r = run_scenario(source, &s);
    let script_e1 = completed(&r).map(|session| metrics(session).final_error[0].to_degrees().abs());
    let (threshold, note) = match &pid_e1 {
        Ok(p) => (
            *p,
            format!("the joint PIDs end at |e1| = {} deg", short(*p)),
        ),
        Err(e) => (f64::NAN, e.clone()),
    };
    CheckResult::new(
        "3e",
        "3e-beats-pid",
        format!(
            "vertical, SimTwo's plant (g = 9.81, friction), 40 ms: |e1| after {PID_RUN_S} s \
             below the joint PIDs'"
        ),
        script_e1,
        (Comparison::Below, threshold, "deg"),
        note,
    )
}

/// Step 4: the gravity-only script holds a pose, gives way to a push and stays there.
pub(super) fn gravity_only(source: &Source) -> Vec<CheckResult> {
    let mut out = Vec::new();
    for robot in [RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical] {
        let name = orientation_name(robot);
        let s = Scenario {
            reference: ReferenceSpec::Joint(POSE.to_vec()),
            q0: POSE.to_vec(),
            ..scenario(robot, false, 0.04, HOLD_S + PUSH_S + SETTLE_S + STAY_S)
        };
        // Across link 2, in the arm's plane, at its end (frame 2's origin).
        let a = POSE[0] + POSE[1];
        let force = PointForce {
            link: 1,
            point: Vector3::zeros(),
            kind: ForceKind::Constant(Vector3::new(-a.sin(), a.cos(), 0.0) * PUSH_FORCE_N),
        };
        let r = run(source, &s, |runner, session| {
            runner.run_for(session, HOLD_S)?;
            session.set_force(Some(force));
            runner.run_for(session, PUSH_S)?;
            session.set_force(None);
            runner.run_for(session, SETTLE_S + STAY_S)
        });
        let measures = completed(&r).and_then(|session| {
            let model = session.model();
            let hold = errors(session)
                .into_iter()
                .filter(|(t, ..)| *t <= HOLD_S + 1e-9)
                .flat_map(|(_, _, q)| {
                    (0..q.len())
                        .map(|k| sheet(model, k, q[k] - POSE[k]).abs())
                        .collect::<Vec<_>>()
                })
                .fold(0.0, f64::max);
            let t_settled = HOLD_S + PUSH_S + SETTLE_S;
            let settled = q_at(session, t_settled)
                .ok_or_else(|| format!("no sample at t = {t_settled} s"))?;
            let end = errors(session)
                .last()
                .map(|(.., q)| q.clone())
                .ok_or_else(|| String::from("the run logged nothing"))?;
            let revolute = |q: &[f64], from: &[f64]| {
                (0..q.len())
                    .filter(|&k| model.links()[k].joint == idlab_core::JointKind::Revolute)
                    .map(|k| (q[k] - from[k]).to_degrees().abs())
                    .fold(0.0, f64::max)
            };
            let moved = revolute(&settled, &POSE);
            let drift = (0..end.len())
                .map(|k| sheet(model, k, end[k] - settled[k]).abs())
                .fold(0.0, f64::max);
            let delta: Vec<f64> = (0..end.len()).map(|k| settled[k] - POSE[k]).collect();
            Ok((hold, moved, drift, joints(model, &delta)))
        });
        let (hold, moved, drift, pushed) = match measures {
            Ok((h, m, d, p)) => (Ok(h), Ok(m), Ok(d), p),
            Err(e) => (Err(e.clone()), Err(e.clone()), Err(e), String::new()),
        };
        let ids = match robot {
            RobotPreset::ScaraHorizontal => [
                "4-horizontal-holds",
                "4-horizontal-gives-way",
                "4-horizontal-stays",
            ],
            RobotPreset::ScaraVertical => [
                "4-vertical-holds",
                "4-vertical-gives-way",
                "4-vertical-stays",
            ],
        };
        out.push(CheckResult::new(
            "4",
            ids[0],
            format!("gravity only, {name}, SimTwo's plant: holds its pose for {HOLD_S} s"),
            hold,
            (Comparison::Below, DRIFT, "deg"),
            String::from("largest |q - q0| (mm for the pen axis)"),
        ));
        out.push(CheckResult::new(
            "4",
            ids[1],
            format!(
                "gravity only, {name}: a {PUSH_FORCE_N} N push on link 2 for {PUSH_S} s moves it"
            ),
            moved,
            (Comparison::AtLeast, GIVES_WAY_DEG, "deg"),
            format!("moved by {pushed}, {SETTLE_S} s after the push"),
        ));
        out.push(CheckResult::new(
            "4",
            ids[2],
            format!(
                "gravity only, {name}: stays where it was pushed to (drift over the next \
                 {STAY_S} s)"
            ),
            drift,
            (Comparison::Below, DRIFT, "deg"),
            String::from("largest change of q (mm for the pen axis)"),
        ));
    }
    out
}
