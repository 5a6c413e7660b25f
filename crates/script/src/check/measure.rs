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
    /// qd per joint, rad/s or m/s (the error's rate at a set point, where qd_d = 0).
    pub qd: Vec<f64>,
}

/// The logged rows from time `from_s` on (to a physics step's round-off), their times made
/// relative to `from_s`.
pub fn samples(session: &Session, from_s: f64) -> Vec<Sample> {
    let log = session.log();
    let n = session.plant().dof();
    let (cq, cqd) = (log.column(LogColumn::Q), log.column(LogColumn::QDesired));
    let cv = log.column(LogColumn::Qd);
    log.rows()
        .filter(|r| r[0] >= from_s - 1e-9)
        .map(|r| Sample {
            t: r[0] - from_s,
            e: (0..n).map(|k| r[cq + k] - r[cqd + k]).collect(),
            q: r[cq..cq + n].to_vec(),
            qd: r[cv..cv + n].to_vec(),
        })
        .collect()
}

/// The first sample within `half` s of time `t_s` (half a control period: the one nearest),
/// if any.
pub fn at(samples: &[Sample], t_s: f64, half: f64) -> Option<&Sample> {
    samples.iter().find(|s| (s.t - t_s).abs() <= half + 1e-9)
}

/// The time from which every joint's |e| stays below `band` (deg, mm for the pen axis, each
/// plus its `allowance`) to the last sample, or `None` when the last sample is outside; with e
/// at the last sample (rad or m).
pub fn band_entry(
    robot: &Robot,
    samples: &[Sample],
    band: f64,
    allowance: &[f64],
) -> (Option<f64>, Vec<f64>) {
    let limit = |k: usize| band + allowance.get(k).copied().unwrap_or(0.0);
    let outside = |e: &[f64]| (0..e.len()).any(|k| sheet(robot, k, e[k]).abs() >= limit(k));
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

/// The largest |e| of every joint in the sheet's units (deg, mm for the pen axis), less its
/// `allowance` (sheet units), over the samples with `from_s <= t <= to_s`: (the value, the
/// joint, its signed e there in sheet units).
pub fn largest_error(
    robot: &Robot,
    samples: &[Sample],
    (from_s, to_s): (f64, f64),
    allowance: &[f64],
) -> (f64, usize, f64) {
    let mut worst = (0.0, 0, 0.0);
    for s in samples
        .iter()
        .filter(|s| s.t >= from_s - 1e-9 && s.t <= to_s + 1e-9)
    {
        for k in 0..s.e.len() {
            let e = sheet(robot, k, s.e[k]);
            let over = (e.abs() - allowance.get(k).copied().unwrap_or(0.0)).max(0.0);
            if over.is_nan() || over > worst.0 {
                worst = (over, k, e);
            }
        }
    }
    worst
}

/// The largest |q - `from`| of any joint (sheet units: deg, mm for the pen axis) over the
/// samples with `from_s <= t <= to_s`, and the joint.
pub fn largest_drift(
    robot: &Robot,
    samples: &[Sample],
    from: &[f64],
    (from_s, to_s): (f64, f64),
) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for s in samples
        .iter()
        .filter(|s| s.t >= from_s - 1e-9 && s.t <= to_s + 1e-9)
    {
        for k in 0..s.q.len() {
            let d = sheet(robot, k, s.q[k] - from[k]).abs();
            if d.is_nan() || d > worst.0 {
                worst = (d, k);
            }
        }
    }
    worst
}

/// "joint 3 (pen axis) drifts 60.0 mm": a drift in its joint's own unit.
pub fn drift_note(robot: &Robot, (value, k): (f64, usize), what: &str) -> String {
    format!(
        "{} {what} {} {} (the largest of any joint)",
        joint_name(robot, k),
        short(value),
        sheet_unit(robot, k)
    )
}

/// The largest |q - `from`| of the revolute joints, deg.
pub fn revolute_move(robot: &Robot, q: &[f64], from: &[f64]) -> f64 {
    (0..q.len())
        .filter(|&k| robot.links()[k].joint == JointKind::Revolute)
        .map(|k| (q[k] - from[k]).to_degrees().abs())
        .fold(0.0, f64::max)
}

/// One joint's transient over one window, against the critically damped response from the
/// window's first sample: e*(t) = (e0 + (ed0 + wn e0) t) e^(-wn t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTransient {
    /// The joint, 0-based.
    pub joint: usize,
    /// e at the window's start, rad or m.
    pub step: f64,
    /// Largest -e(t)/e(0) beyond zero, % (0 for a joint that was not stepped).
    pub overshoot_pct: f64,
    /// Largest |e(t) - e*(t)| over the window, over max(|e(0)|, the joint's floor).
    pub deviation: f64,
    /// When the largest deviation was, s from the window's start.
    pub worst_s: f64,
    /// True when |e(0)| exceeded the step that counts ([`MOVED_REVOLUTE_RAD`]...).
    pub stepped: bool,
}

/// A revolute joint's error is measured against at least this step, rad (one that does not
/// move is judged by how far it strays, over this).
pub const FLOOR_REVOLUTE_RAD: f64 = 0.05;
/// The pen axis' floor, m.
pub const FLOOR_PRISMATIC_M: f64 = 0.005;

/// Every joint's transient from the sample at `start_s` to `start_s + window_wn / wn[k]` (and
/// no later than `end_s`): e(0) and ed(0) are that sample's (ed = qd at a set point). A joint
/// with |e(0)| > `moved` is stepped; the others are judged on how far they stray. Against
/// e*(t) = (e0 + (ed0 + wn e0) t) e^(-wn t), or against the samples of `against` at the same
/// times (the built-in computed torque's run under the same conditions) when given.
pub fn transient_window(
    robot: &Robot,
    samples: &[Sample],
    (start_s, end_s): (f64, f64),
    wn: &[f64],
    (window_wn, moved): (f64, f64),
    against: Option<&[Sample]>,
) -> Result<Vec<JointTransient>, String> {
    let Some(i0) = samples.iter().position(|s| s.t >= start_s - 1e-9) else {
        return Err(format!("the run stopped before t = {} s", short(start_s)));
    };
    let first = &samples[i0];
    if (first.t - start_s).abs() > 1e-6 {
        return Err(format!("no sample at t = {} s", short(start_s)));
    }
    let n = first.e.len();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let (e0, ed0, w) = (first.e[k], first.qd[k], wn[k]);
        let floor = match robot.links()[k].joint {
            JointKind::Revolute => FLOOR_REVOLUTE_RAD,
            JointKind::Prismatic => FLOOR_PRISMATIC_M,
        };
        let scale = e0.abs().max(floor);
        let stepped = e0.abs() > moved;
        let until = (start_s + window_wn / w).min(end_s);
        let mut j = JointTransient {
            joint: k,
            step: e0,
            overshoot_pct: 0.0,
            deviation: 0.0,
            worst_s: 0.0,
            stepped,
        };
        for (i, s) in samples
            .iter()
            .enumerate()
            .skip(i0)
            .take_while(|(_, s)| s.t <= until + 1e-9)
        {
            let tau = s.t - start_s;
            let ideal = match against.and_then(|a| a.get(i)) {
                Some(a) if (a.t - s.t).abs() <= 1e-9 => a.e[k],
                Some(_) | None if against.is_some() => {
                    return Err(format!(
                        "computed torque's run has no sample at t = {} s",
                        short(s.t)
                    ))
                }
                _ => (e0 + (ed0 + w * e0) * tau) * (-w * tau).exp(),
            };
            let d = (s.e[k] - ideal).abs() / scale;
            if d.is_nan() || d > j.deviation {
                j.deviation = d;
                j.worst_s = tau;
            }
            if stepped {
                j.overshoot_pct = j.overshoot_pct.max(-s.e[k] / e0 * 100.0);
            }
        }
        out.push(j);
    }
    Ok(out)
}

/// A joint as the notes name it: "joint 1", "joint 3 (pen axis)".
pub fn joint_name(robot: &Robot, k: usize) -> String {
    match robot.links()[k].joint {
        JointKind::Revolute => format!("joint {}", k + 1),
        JointKind::Prismatic => format!("joint {} (pen axis)", k + 1),
    }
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
