//! What each check reads from a run's samples ([`Sample`], times from the run's start): the one
//! place a check's number is computed. `idlab check`'s experiments read their whole run; the
//! page reads the student's run in its log as it goes. `None`: the run is not long enough yet
//! (the page waits; an experiment that ran to its end reports it as stopped early).

use idlab_core::Robot;

use super::experiments::{BAND, BAND_HELD_S, MOVED, PID_RUN_S, SETTLE_S, SET_POINT_S, STAY_S};
use super::measure::{
    at, band_entry, drift_note, joint_name, joints, largest_drift, largest_error, revolute_move,
    sheet_unit, short, JointTransient, Sample,
};

/// One check's number, or why there is none, and what else the run showed.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// The measured value, or why it could not be measured.
    pub measured: Result<f64, String>,
    /// Per joint values, times, or what the student should do.
    pub note: String,
}

impl Reading {
    /// A reading with a value.
    pub fn value(v: f64, note: String) -> Reading {
        Reading {
            measured: Ok(v),
            note,
        }
    }

    /// A reading without a value.
    pub fn failed(why: String) -> Reading {
        Reading {
            measured: Err(why),
            note: String::new(),
        }
    }
}

/// The last sample at or before `t_s`, if the run has reached `t_s` (its last sample within a
/// control period `period_s` of it).
pub fn reached(samples: &[Sample], t_s: f64, period_s: f64) -> Option<&Sample> {
    let last = samples.last()?;
    if last.t + period_s < t_s - 1e-9 {
        return None;
    }
    samples.iter().rev().find(|s| s.t <= t_s + 1e-9)
}

/// 2c / 3c on the student's own run: the largest |e| of every joint (deg, mm for the pen
/// axis, each less its `allowance`) over the last [`BAND_HELD_S`] of the first
/// [`SET_POINT_S`].
pub fn set_point(
    robot: &Robot,
    samples: &[Sample],
    period_s: f64,
    allowance: &[f64],
) -> Option<Reading> {
    reached(samples, SET_POINT_S, period_s)?;
    let run: Vec<Sample> = samples
        .iter()
        .filter(|s| s.t <= SET_POINT_S + 1e-9)
        .cloned()
        .collect();
    let (tail, k, e) = largest_error(
        robot,
        &run,
        (SET_POINT_S - BAND_HELD_S, SET_POINT_S),
        allowance,
    );
    let (entry, last) = band_entry(robot, &run, BAND, allowance);
    let since = match entry {
        Some(t) => format!("in the band from t = {} s", short(t)),
        None => String::from("outside the band at the end"),
    };
    Some(Reading::value(
        tail,
        format!(
            "{since}; the largest is {} at {} {}; e at the end {}",
            joint_name(robot, k),
            short(e),
            sheet_unit(robot, k),
            joints(robot, &last)
        ),
    ))
}

/// How long the page's live transient reading waits after ID on, s.
pub const LIVE_TRANSIENT_S: f64 = 2.0;
/// When the live reading compares e(t)/e(0) with (1 + wn t) e^(-wn t), s.
pub const LIVE_TRANSIENT_T_S: f64 = 0.5;

/// 2d / 3d on the student's own run in the page (SimTwo's plant, with its g = 9.81 and motor
/// limits that the model lacks): the overshoot beyond zero over the first
/// [`LIVE_TRANSIENT_S`], and the largest |e(t)/e(0) - (1 + wn t) e^(-wn t)| at
/// [`LIVE_TRANSIENT_T_S`], both over the joints that start away from their set point, as
/// SimTwo's plots show a transient. `idlab check` (and the page's grade of the applied
/// script) judge the whole transient against computed torque's own run instead
/// ([`super::measure::transient_window`]), which this plant's offsets would fail.
pub fn transient_pair(samples: &[Sample], wn: &[f64], period_s: f64) -> Option<(Reading, Reading)> {
    reached(samples, LIVE_TRANSIENT_S, period_s)?;
    let first = samples.first()?;
    if first.t.abs() > 1e-9 {
        let e = format!("the log starts at t = {} s, not 0", first.t);
        return Some((Reading::failed(e.clone()), Reading::failed(e)));
    }
    let e0 = &first.e;
    let moved: Vec<usize> = (0..e0.len()).filter(|&k| e0[k].abs() > MOVED).collect();
    let Some(at) = super::measure::at(samples, LIVE_TRANSIENT_T_S, period_s / 2.0) else {
        let e = format!("no sample at t = {LIVE_TRANSIENT_T_S} s");
        return Some((Reading::failed(e.clone()), Reading::failed(e)));
    };
    if moved.is_empty() {
        let e = String::from("no joint starts away from its set point");
        return Some((Reading::failed(e.clone()), Reading::failed(e)));
    }
    let mut overshoot: f64 = 0.0;
    for s in samples.iter().filter(|s| s.t <= LIVE_TRANSIENT_S + 1e-9) {
        for &k in &moved {
            overshoot = overshoot.max(-s.e[k] / e0[k] * 100.0);
        }
    }
    let mut deviation: f64 = 0.0;
    let mut ratios = Vec::new();
    for &k in &moved {
        let w = wn[k] * at.t;
        let ratio = at.e[k] / e0[k];
        deviation = deviation.max((ratio - (1.0 + w) * (-w).exp()).abs());
        ratios.push(format!("joint {}: {}", k + 1, short(ratio)));
    }
    Some((
        Reading::value(
            overshoot,
            String::from("largest -e(t)/e(0) over the joints that move"),
        ),
        Reading::value(
            deviation,
            format!("e({LIVE_TRANSIENT_T_S} s)/e(0): {}", ratios.join(", ")),
        ),
    ))
}

/// (overshoot, critical damping) from the joints' transients of one or more windows, each
/// named (e.g. "after Change Ref") in the notes.
pub fn transient_readings(
    robot: &Robot,
    joints: &[JointTransient],
    window: &str,
    against: &str,
) -> (Reading, Reading) {
    let at = if window.is_empty() {
        String::new()
    } else {
        format!(" {window}")
    };
    let overshoot = joints
        .iter()
        .filter(|j| j.stepped)
        .map(|j| j.overshoot_pct)
        .fold(0.0, f64::max);
    let worst = joints
        .iter()
        .copied()
        .max_by(|a, b| a.deviation.total_cmp(&b.deviation));
    let over_note = match joints
        .iter()
        .filter(|j| j.stepped)
        .max_by(|a, b| a.overshoot_pct.total_cmp(&b.overshoot_pct))
    {
        Some(j) if j.overshoot_pct > 0.0 => format!(
            "{} overshoots by {} % of its step{at}",
            joint_name(robot, j.joint),
            short(j.overshoot_pct)
        ),
        _ => format!("no joint overshoots{at}"),
    };
    let dev_note = match worst {
        Some(j) => format!(
            "{} is {} of its step off {against} at t = {} s{at}",
            joint_name(robot, j.joint),
            short(j.deviation),
            short(j.worst_s)
        ),
        None => String::from("no joint"),
    };
    (
        Reading::value(overshoot, over_note),
        Reading::value(worst.map_or(0.0, |j| j.deviation), dev_note),
    )
}

/// 3e: |e1| after [`PID_RUN_S`], deg (the last sample at or before it).
pub fn e1_after_run(samples: &[Sample], period_s: f64) -> Option<f64> {
    reached(samples, PID_RUN_S, period_s).map(|s| s.e[0].to_degrees().abs())
}

/// When a push acted on the arm, s from the run's start: (start, end).
pub type Push = (f64, f64);

/// Step 4 on a gravity-only run from the pose of its first sample: (holds, gives way, stays).
/// Holds: the largest drift over the first `hold_s` (no push in it). Gives way: how far the
/// push moved the revolute joints, [`SETTLE_S`] after it ended. Stays: the drift from then
/// to [`STAY_S`] later (the last sample by then).
pub fn gravity_only(
    robot: &Robot,
    samples: &[Sample],
    (hold_s, push): (f64, Option<Push>),
    period_s: f64,
) -> [Option<Reading>; 3] {
    let Some(first) = samples.first() else {
        return [None, None, None];
    };
    let pose = first.q.clone();
    let half = period_s / 2.0;
    let hold = reached(samples, hold_s, period_s).map(|_| match push {
        Some((p0, _)) if p0 < hold_s - 1e-9 => Reading::failed(format!(
            "pushed at t = {} s, before the pose had held {hold_s} s",
            short(p0)
        )),
        _ => {
            let drift = largest_drift(robot, samples, &pose, (0.0, hold_s));
            Reading::value(drift.0, drift_note(robot, drift, "drifts"))
        }
    });
    let Some((_, p1)) = push else {
        return [hold, None, None];
    };
    let t_settled = p1 + SETTLE_S;
    let settled = reached(samples, t_settled, period_s).map(|_| {
        at(samples, t_settled, half)
            .map(|s| s.q.clone())
            .ok_or_else(|| format!("no sample at t = {} s", short(t_settled)))
    });
    let gives_way = settled.as_ref().map(|q| match q {
        Ok(q) => {
            let delta: Vec<f64> = (0..q.len()).map(|k| q[k] - pose[k]).collect();
            Reading::value(
                revolute_move(robot, q, &pose),
                format!(
                    "moved by {}, {SETTLE_S} s after the push",
                    joints(robot, &delta)
                ),
            )
        }
        Err(e) => Reading::failed(e.clone()),
    });
    let stays = match settled {
        Some(Ok(q)) => reached(samples, t_settled + STAY_S, period_s).map(|end| {
            let drift = (0..end.q.len())
                .map(|k| (super::measure::sheet(robot, k, end.q[k] - q[k]).abs(), k))
                .fold(
                    (0.0, 0),
                    |a, b| if b.0.is_nan() || b.0 > a.0 { b } else { a },
                );
            Reading::value(
                drift.0,
                drift_note(robot, drift, &format!("moves {STAY_S} s after settling by")),
            )
        }),
        Some(Err(e)) => Some(Reading::failed(e)),
        None => None,
    };
    [hold, gives_way, stays]
}
