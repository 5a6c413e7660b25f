//! Measures read from a session's log (its rows are the control samples: t, q, q_d, ...).

use idlab_core::sim::LogColumn;
use idlab_core::{JointKind, Robot, Session};

/// A joint value in the sheet's units: degrees for a revolute joint, mm for a prismatic one.
pub(super) fn sheet(robot: &Robot, k: usize, value: f64) -> f64 {
    match robot.links()[k].joint {
        JointKind::Revolute => value.to_degrees(),
        JointKind::Prismatic => value * 1e3,
    }
}

/// The unit [`sheet`] gives joint `k`.
pub(super) fn sheet_unit(robot: &Robot, k: usize) -> &'static str {
    match robot.links()[k].joint {
        JointKind::Revolute => "deg",
        JointKind::Prismatic => "mm",
    }
}

/// Per joint values (rad or m) in the sheet's units, e.g. "(0.012 deg, -0.3 deg, 0 mm)".
pub(super) fn joints(robot: &Robot, values: &[f64]) -> String {
    let parts: Vec<String> = values
        .iter()
        .enumerate()
        .map(|(k, v)| format!("{} {}", short(sheet(robot, k, *v)), sheet_unit(robot, k)))
        .collect();
    format!("({})", parts.join(", "))
}

/// A number with about three significant digits.
pub(super) fn short(x: f64) -> String {
    let a = x.abs();
    if a < 1e-9 || !x.is_finite() {
        // Round-off (the pen axis that a set point at z = 0 never moves) reads as 0.
        return if x.is_finite() {
            String::from("0")
        } else {
            format!("{x}")
        };
    }
    if !(1e-3..1e4).contains(&a) {
        return format!("{x:.2e}");
    }
    let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The logged rows as (t, q - q_d per joint, q per joint).
pub(super) fn errors(session: &Session) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    let log = session.log();
    let n = session.plant().dof();
    let (cq, cqd) = (log.column(LogColumn::Q), log.column(LogColumn::QDesired));
    log.rows()
        .map(|r| {
            let e = (0..n).map(|k| r[cq + k] - r[cqd + k]).collect();
            (r[0], e, r[cq..cq + n].to_vec())
        })
        .collect()
}

/// The logged q nearest to time `t_s` (within half a period), if any.
pub(super) fn q_at(session: &Session, t_s: f64) -> Option<Vec<f64>> {
    let half = session.config().control_period_s / 2.0;
    errors(session)
        .into_iter()
        .find(|(t, ..)| (t - t_s).abs() <= half)
        .map(|(.., q)| q)
}

/// The time from which every joint's |e| stays below `band` (sheet units) to the end of the
/// log, or `None` when the last sample is outside; with e at the end (rad or m).
pub(super) fn band_entry(session: &Session, band: f64) -> (Option<f64>, Vec<f64>) {
    let robot = session.model();
    let rows = errors(session);
    let outside = |e: &[f64]| (0..e.len()).any(|k| sheet(robot, k, e[k]).abs() >= band);
    let mut entry = None;
    for (t, e, _) in rows.iter().rev() {
        if outside(e) {
            break;
        }
        entry = Some(*t);
    }
    let last = rows.last().map(|(_, e, _)| e.clone()).unwrap_or_default();
    (entry, last)
}

/// The transient of a set-point run against the critically damped e(t) = (1 + wn t) e^(-wn t)
/// e(0), over the joints that start away from their set point (|e(0)| > `moved`): the largest
/// overshoot beyond zero as % of e(0), and the largest |e(t)/e(0) - (1 + wn t) e^(-wn t)| at
/// `t_s`, with the per-joint ratios.
pub(super) fn transient(
    session: &Session,
    wn: &[f64],
    t_s: f64,
    moved: f64,
) -> Result<(f64, f64, Vec<f64>), String> {
    let rows = errors(session);
    let Some((t0, e0, _)) = rows.first() else {
        return Err(String::from("the run logged nothing"));
    };
    if t0.abs() > 1e-9 {
        return Err(format!("the log starts at t = {t0} s, not 0"));
    }
    let half = session.config().control_period_s / 2.0;
    let Some((_, e_t, _)) = rows.iter().find(|(t, ..)| (t - t_s).abs() <= half) else {
        return Err(format!("the run stopped before t = {t_s} s"));
    };
    let joints: Vec<usize> = (0..e0.len()).filter(|&k| e0[k].abs() > moved).collect();
    if joints.is_empty() {
        return Err(String::from("no joint starts away from its set point"));
    }
    let mut overshoot: f64 = 0.0;
    for (_, e, _) in &rows {
        for &k in &joints {
            overshoot = overshoot.max(-e[k] / e0[k] * 100.0);
        }
    }
    let mut deviation: f64 = 0.0;
    let mut ratios = vec![f64::NAN; e0.len()];
    for &k in &joints {
        let w = wn[k] * t_s;
        let expected = (1.0 + w) * (-w).exp();
        ratios[k] = e_t[k] / e0[k];
        deviation = deviation.max((ratios[k] - expected).abs());
    }
    Ok((overshoot, deviation, ratios))
}
