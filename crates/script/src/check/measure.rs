//! Measures read from a session's log (its rows are the control samples: t, q, q_d, ...), from
//! a time on: the experiments of `idlab check` read their whole run (from t = 0), the page reads
//! the student's run from the moment it started. Times in a [`Sample`] are from that start.

use idlab_core::sim::LogColumn;
use idlab_core::{JointKind, Robot, Session};

/// A joint value in the sheet's units: degrees for a revolute joint, mm for a prismatic one.
pub fn sheet(robot: &Robot, k: usize, value: f64) -> f64 {
    match robot.links()[k].joint {
        JointKind::Revolute => value.to_degrees(),
        JointKind::Prismatic => value * 1e3,
    }
}

/// The unit [`sheet`] gives joint `k`.
pub fn sheet_unit(robot: &Robot, k: usize) -> &'static str {
    match robot.links()[k].joint {
        JointKind::Revolute => "deg",
        JointKind::Prismatic => "mm",
    }
}

/// Per joint values (rad or m) in the sheet's units, e.g. "(0.012 deg, -0.3 deg, 0 mm)".
pub fn joints(robot: &Robot, values: &[f64]) -> String {
    let parts: Vec<String> = values
        .iter()
        .enumerate()
        .map(|(k, v)| format!("{} {}", short(sheet(robot, k, *v)), sheet_unit(robot, k)))
        .collect();
    format!("({})", parts.join(", "))
}

/// A number with about three significant digits.
pub fn short(x: f64) -> String {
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

/// [`short`] followed by `unit` (none when it is empty): a check's reading and threshold as
/// the page's guide panel and `idlab check` show them.
pub fn short_with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        short(x)
    } else {
        format!("{} {unit}", short(x))
    }
}

/// One logged control sample, its time taken from the start of the run it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time since the run's start, s.
    pub t: f64,
    /// q - q_d per joint, rad or m.
    pub e: Vec<f64>,
    /// q per joint, rad or m.
    pub q: Vec<f64>,
}

/// The logged rows from time `from_s` on (to a physics step's round-off), their times made
/// relative to `from_s`.
pub fn samples(session: &Session, from_s: f64) -> Vec<Sample> {
    let log = session.log();
    let n = session.plant().dof();
    let (cq, cqd) = (log.column(LogColumn::Q), log.column(LogColumn::QDesired));
    log.rows()
        .filter(|r| r[0] >= from_s - 1e-9)
        .map(|r| Sample {
            t: r[0] - from_s,
            e: (0..n).map(|k| r[cq + k] - r[cqd + k]).collect(),
            q: r[cq..cq + n].to_vec(),
        })
        .collect()
}

/// The first sample within `half` s of time `t_s` (half a control period: the one nearest),
/// if any.
pub fn at(samples: &[Sample], t_s: f64, half: f64) -> Option<&Sample> {
    samples.iter().find(|s| (s.t - t_s).abs() <= half + 1e-9)
}

/// The time from which every revolute joint's |e| stays below `band` (deg) to the last sample,
/// or `None` when the last sample is outside; with e at the last sample (rad or m).
pub fn band_entry(robot: &Robot, samples: &[Sample], band: f64) -> (Option<f64>, Vec<f64>) {
    let revolute = |k: usize| robot.links()[k].joint == JointKind::Revolute;
    let outside =
        |e: &[f64]| (0..e.len()).any(|k| revolute(k) && sheet(robot, k, e[k]).abs() >= band);
    let mut entry = None;
    for s in samples.iter().rev() {
        if outside(&s.e) {
            break;
        }
        entry = Some(s.t);
    }
    let last = samples.last().map(|s| s.e.clone()).unwrap_or_default();
    (entry, last)
}

/// The largest |e| of the revolute joints, deg, over the samples with `from_s <= t <= to_s`
/// (the pen axis is left out: on SimTwo's plant, g = 9.81 against the model's 9.8 holds it
/// 0.4 mm off, which says nothing about the inverse dynamics of links 1 and 2).
pub fn largest_error(robot: &Robot, samples: &[Sample], from_s: f64, to_s: f64) -> f64 {
    let revolute: Vec<usize> = (0..robot.dof())
        .filter(|&k| robot.links()[k].joint == JointKind::Revolute)
        .collect();
    samples
        .iter()
        .filter(|s| s.t >= from_s - 1e-9 && s.t <= to_s + 1e-9)
        .flat_map(|s| revolute.iter().map(|&k| s.e[k].to_degrees().abs()))
        .fold(0.0, f64::max)
}

/// The largest |q - `from`| of any joint (sheet units) over the samples with
/// `from_s <= t <= to_s`.
pub fn largest_drift(
    robot: &Robot,
    samples: &[Sample],
    from: &[f64],
    (from_s, to_s): (f64, f64),
) -> f64 {
    samples
        .iter()
        .filter(|s| s.t >= from_s - 1e-9 && s.t <= to_s + 1e-9)
        .flat_map(|s| (0..s.q.len()).map(|k| sheet(robot, k, s.q[k] - from[k]).abs()))
        .fold(0.0, f64::max)
}

/// The largest |q - `from`| of the revolute joints, deg.
pub fn revolute_move(robot: &Robot, q: &[f64], from: &[f64]) -> f64 {
    (0..q.len())
        .filter(|&k| robot.links()[k].joint == JointKind::Revolute)
        .map(|k| (q[k] - from[k]).to_degrees().abs())
        .fold(0.0, f64::max)
}

/// The transient of a set-point run against the critically damped e(t) = (1 + wn t) e^(-wn t)
/// e(0), over the joints that start away from their set point (|e(0)| > `moved`): the largest
/// overshoot beyond zero as % of e(0) over the samples up to `until_s`, and the largest
/// |e(t)/e(0) - (1 + wn t) e^(-wn t)| at `t_s` (at the time of the sample within `half` of it), with the
/// per-joint ratios. e(0) is the first sample's, which must be at the run's start.
pub fn transient(
    samples: &[Sample],
    wn: &[f64],
    (t_s, until_s, half): (f64, f64, f64),
    moved: f64,
) -> Result<(f64, f64, Vec<f64>), String> {
    let Some(first) = samples.first() else {
        return Err(String::from("the run logged nothing"));
    };
    if first.t.abs() > 1e-9 {
        return Err(format!("the log starts at t = {} s, not 0", first.t));
    }
    let e0 = &first.e;
    let Some((t_k, e_t)) = at(samples, t_s, half).map(|s| (s.t, &s.e)) else {
        return Err(format!("the run stopped before t = {t_s} s"));
    };
    let joints: Vec<usize> = (0..e0.len()).filter(|&k| e0[k].abs() > moved).collect();
    if joints.is_empty() {
        return Err(String::from("no joint starts away from its set point"));
    }
    let mut overshoot: f64 = 0.0;
    for s in samples.iter().filter(|s| s.t <= until_s + 1e-9) {
        for &k in &joints {
            overshoot = overshoot.max(-s.e[k] / e0[k] * 100.0);
        }
    }
    let mut deviation: f64 = 0.0;
    let mut ratios = vec![f64::NAN; e0.len()];
    for &k in &joints {
        // At the sample's own time (t_s itself at a period that divides it).
        let w = wn[k] * t_k;
        let expected = (1.0 + w) * (-w).exp();
        ratios[k] = e_t[k] / e0[k];
        deviation = deviation.max((ratios[k] - expected).abs());
    }
    Ok((overshoot, deviation, ratios))
}

/// e(0.5 s)/e(0) per joint as the note shows it: "joint 1: 0.287, joint 2: 0.291".
pub fn ratios_note(t_s: f64, ratios: &[f64]) -> String {
    let shown: Vec<String> = ratios
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .map(|(k, r)| format!("joint {}: {}", k + 1, short(*r)))
        .collect();
    format!("e({t_s} s)/e(0): {}", shown.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three significant digits in plain notation within [1e-3, 1e4), scientific outside,
    /// round-off as 0, and a number that is not finite as itself; the unit after a space.
    #[test]
    fn short_numbers_keep_three_significant_digits() {
        for (x, text) in [
            (0.0, "0"),
            (-4e-10, "0"),
            (5e-4, "5.00e-4"),
            (-0.0012345, "-0.00123"),
            (0.5, "0.500"),
            (1.0, "1.00"),
            (12.345, "12.3"),
            (-123.45, "-123"),
            (9999.0, "9999"),
            (12345.0, "1.23e4"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(short(x), text, "{x}");
        }
        assert_eq!(short_with_unit(0.0125, "rad"), "0.0125 rad");
        assert_eq!(short_with_unit(2.0, ""), "2.00");
    }
}
