//! The guide's experiments: the scenarios, the runs and what each check reads from them.

use idlab_core::lab::scenario::{
    ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::sim::{ForceKind, PointForce};
use idlab_core::Session;
use nalgebra::Vector3;

use super::measure::{samples, short};
use super::reading::{self, Reading};
use super::{Measured, Source};
use crate::runner::{RunError, ScriptRunner};
use crate::script::Script;

/// The sheet's wn for every check, rad/s.
pub const DEFAULT_WN: f64 = 5.0;
/// Length of the set-point runs at 40 ms, s.
pub const SET_POINT_S: f64 = 10.0;
/// The set point's band, deg, for the revolute joints.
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

/// The readings of a run that went to its end, or the run's error for each.
fn read<const N: usize>(
    run: &Result<(Session, Option<String>), String>,
    f: impl FnOnce(&Session) -> [Option<Reading>; N],
) -> [Reading; N] {
    match completed(run) {
        Ok(session) => f(session).map(|r| {
            r.unwrap_or_else(|| Reading::failed(String::from("the run ended before its time")))
        }),
        Err(e) => core::array::from_fn(|_| Reading::failed(e.clone())),
    }
}

/// Steps 2 and 3: the set point at 40 ms, the transient at 1 ms, the PID comparison.
pub(super) fn inverse_dynamics(source: &Source) -> Vec<Measured> {
    let mut out = Vec::new();
    for (robot, ids) in [
        (
            RobotPreset::ScaraHorizontal,
            ["2c-set-point", "2d-overshoot", "2d-critical-damping"],
        ),
        (
            RobotPreset::ScaraVertical,
            ["3c-set-point", "3d-overshoot", "3d-critical-damping"],
        ),
    ] {
        let s = scenario(robot, true, 0.04, SET_POINT_S);
        let r = run_scenario(source, &s);
        let [band] = read(&r, |session| {
            [reading::set_point(
                session.model(),
                &samples(session, 0.0),
                0.04,
            )]
        });
        out.push(Measured::new(ids[0], band));
        let s = scenario(robot, true, FAST_PERIOD_S, TRANSIENT_RUN_S);
        let r = run_scenario(source, &s);
        let [overshoot, damping] = read(&r, |session| {
            let pair =
                reading::transient_pair(&samples(session, 0.0), &[DEFAULT_WN; 3], FAST_PERIOD_S);
            match pair {
                Some((o, d)) => [Some(o), Some(d)],
                None => [None, None],
            }
        });
        out.push(Measured::new(ids[1], overshoot));
        out.push(Measured::new(ids[2], damping));
    }
    out.push(against_pid(source));
    out
}

/// 3e: on SimTwo's plant, vertical, the script's joint 1 ends nearer its set point than the
/// joint PIDs' (which gravity pulls off it).
fn against_pid(source: &Source) -> Measured {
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
            None => reading::e1_after_run(&samples(&session, 0.0), pid.sample_period_s())
                .ok_or_else(|| String::from("the PID run ended before its time")),
        });
    let r = run_scenario(source, &s);
    let [script_e1] = read(&r, |session| {
        [reading::e1_after_run(&samples(session, 0.0), 0.04)
            .map(|e1| Reading::value(e1, String::new()))]
    });
    let (threshold, note) = match &pid_e1 {
        Ok(p) => (
            *p,
            format!("the joint PIDs end at |e1| = {} deg", short(*p)),
        ),
        Err(e) => (f64::NAN, e.clone()),
    };
    let reading = Reading {
        note: if script_e1.measured.is_ok() {
            note
        } else {
            script_e1.note.clone()
        },
        ..script_e1
    };
    Measured {
        threshold: Some(threshold),
        ..Measured::new("3e-beats-pid", reading)
    }
}

/// Step 4: the gravity-only script holds a pose, gives way to a push and stays there.
pub(super) fn gravity_only(source: &Source) -> Vec<Measured> {
    let mut out = Vec::new();
    for (robot, ids) in [
        (
            RobotPreset::ScaraHorizontal,
            [
                "4-horizontal-holds",
                "4-horizontal-gives-way",
                "4-horizontal-stays",
            ],
        ),
        (
            RobotPreset::ScaraVertical,
            [
                "4-vertical-holds",
                "4-vertical-gives-way",
                "4-vertical-stays",
            ],
        ),
    ] {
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
        let readings = read(&r, |session| {
            let push = (HOLD_S, HOLD_S + PUSH_S);
            reading::gravity_only(
                session.model(),
                &samples(session, 0.0),
                (HOLD_S, Some(push)),
                0.04,
            )
        });
        for (id, reading) in ids.into_iter().zip(readings) {
            out.push(Measured::new(id, reading));
        }
    }
    out
}
