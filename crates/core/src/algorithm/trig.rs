//! Each joint's theta, d and one sine-cosine pair (`Workspace::joint_trig`), the kinematics of
//! the joint-frame recursions (`chain.rs`): from the library, or for the later stages of an
//! integration step from the step's start by the sum formulas.

use super::small::{with_len, Len};
use crate::math::sin_cos;
use crate::model::{JointKind, Robot};

/// theta_i, d_i and one sine-cosine pair per joint for `q`, into `out` (`[theta, sin, cos,
/// d]`); a joint whose theta is the one already there (a prismatic joint always, a revolute one
/// at the same q) keeps its pair, so each q costs its sines and cosines once.
pub(crate) fn joint_trig(robot: &Robot, q: &[f64], out: &mut [[f64; 4]]) {
    with_len!(robot.dof(), len => joint_trig_len(len, robot, q, out))
}

/// [`joint_trig`] for n = `len` joints.
#[inline(always)]
pub(crate) fn joint_trig_len<L: Len>(len: L, robot: &Robot, q: &[f64], out: &mut [[f64; 4]]) {
    let n = len.get();
    let links = &robot.links()[..n];
    let (q, out) = (&q[..n], &mut out[..n]);
    for (i, link) in links.iter().enumerate() {
        set_joint(link, q[i], &mut out[i], sin_cos);
    }
}

/// One joint's `[theta, sin, cos, d]` at its coordinate `q` into `t`: its pair from `pair` of
/// theta, unless theta is the one already there (bitwise: -0.0 and 0.0 have different sines),
/// which keeps its pair.
#[inline(always)]
fn set_joint(
    link: &crate::model::Link,
    q: f64,
    t: &mut [f64; 4],
    pair: impl FnOnce(f64) -> (f64, f64),
) {
    let (theta, d) = theta_and_d(link, q);
    if theta.to_bits() == t[0].to_bits() {
        t[3] = d;
        return;
    }
    let (st, ct) = pair(theta);
    *t = [theta, st, ct, d];
}

/// Largest |theta - theta_0| whose sine and cosine [`joint_trig_near_len`] finds by the sum
/// formulas; its series then leave a truncation error below 1e-20.
const NEAR: f64 = 1.0 / 32.0;

/// [`joint_trig_near_len`] for any number of joints.
pub(crate) fn joint_trig_near(robot: &Robot, q: &[f64], from: &[[f64; 4]], out: &mut [[f64; 4]]) {
    with_len!(robot.dof(), len => joint_trig_near_len(len, robot, q, from, out))
}

/// [`joint_trig`] for n = `len` joints and a q near the one of `from` (its `[theta, sin, cos,
/// d]`, as [`joint_trig`] leaves them): where theta moved by delta = theta - theta_0 with
/// |delta| <= 1/32, sin and cos of theta come from the sum formulas with the series of sin
/// delta and cos delta (a few products instead of a library call, within two units in the last
/// place); a theta already in `out` keeps its pair, a farther one gets [`crate::math::sin_cos`]. For the stages of an
/// integration step, `from` its start: each value is one short series away from the library's,
/// never a chain of them.
#[inline(always)]
pub(crate) fn joint_trig_near_len<L: Len>(
    len: L,
    robot: &Robot,
    q: &[f64],
    from: &[[f64; 4]],
    out: &mut [[f64; 4]],
) {
    let n = len.get();
    let links = &robot.links()[..n];
    let (q, from, out) = (&q[..n], &from[..n], &mut out[..n]);
    for (i, link) in links.iter().enumerate() {
        set_joint(link, q[i], &mut out[i], |theta| {
            near(theta, &from[i]).unwrap_or_else(|| sin_cos(theta))
        });
    }
}

/// [`joint_trig_len`] by way of an `anchor` per joint (its `[theta, sin, cos, _]` from the
/// library) that follows q: a theta within 1/32 of its anchor's gets its sine and cosine from
/// the anchor's by the sum formulas (as [`joint_trig_near_len`]), a farther one the library's
/// pair, which becomes its anchor (a NaN anchor, as at the start, is always far). A theta
/// already in `out` keeps its pair. Each value is so one short series away from the library's,
/// never a chain of them, however many steps share an anchor: a joint turning at 1 rad/s with
/// 1 ms steps calls the library once in 31 steps instead of every step.
#[inline(always)]
pub(crate) fn joint_trig_anchored_len<L: Len>(
    len: L,
    robot: &Robot,
    q: &[f64],
    anchor: &mut [[f64; 4]],
    out: &mut [[f64; 4]],
) {
    let n = len.get();
    let links = &robot.links()[..n];
    let (q, anchor, out) = (&q[..n], &mut anchor[..n], &mut out[..n]);
    for (i, link) in links.iter().enumerate() {
        let anchor = &mut anchor[i];
        set_joint(link, q[i], &mut out[i], |theta| {
            near(theta, anchor).unwrap_or_else(|| {
                let (st, ct) = sin_cos(theta);
                // (The anchor's d is never read.)
                *anchor = [theta, st, ct, 0.0];
                (st, ct)
            })
        });
    }
}

/// A joint's DH theta and d at its coordinate `q`.
#[inline(always)]
fn theta_and_d(link: &crate::model::Link, q: f64) -> (f64, f64) {
    match link.joint {
        JointKind::Revolute => (link.theta + q, link.d),
        JointKind::Prismatic => (link.theta, link.d + q),
    }
}

/// sin and cos of `theta` from those of `from` (`[theta_0, sin, cos, _]`) by the sum formulas
/// when |theta - theta_0| <= [`NEAR`]; None when it is farther (or either is NaN).
#[inline(always)]
fn near(theta: f64, from: &[f64; 4]) -> Option<(f64, f64)> {
    let [theta_0, s0, c0, _] = *from;
    let delta = theta - theta_0;
    if delta.abs() <= NEAR {
        let (sd, cd) = small_sin_cos(delta);
        Some((s0 * cd + c0 * sd, c0 * cd - s0 * sd))
    } else {
        None
    }
}

/// sin x and cos x for |x| <= 1/32 by their Taylor series to x^7 and x^8 (the next terms are
/// below 1e-20 of the result).
#[inline(always)]
fn small_sin_cos(x: f64) -> (f64, f64) {
    let x2 = x * x;
    // Horner in x^2 with the coefficients as constants (no divisions, one product and one sum
    // per term); x^3 is formed beside the sine's polynomial, off its chain.
    let x3 = x * x2;
    let s = x + x3 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0)));
    let c = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0))));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::small::Fixed;
    use crate::model::{presets, Orientation};

    #[test]
    fn nearby_sines_and_cosines_match_the_library_within_two_units_in_the_last_place() {
        let robot = presets::puma560();
        let n = robot.dof();
        let mut from = alloc::vec![[0.0; 4]; n];
        let mut near = alloc::vec![[0.0; 4]; n];
        let mut exact = alloc::vec![[0.0; 4]; n];
        let (mut series, mut far) = (0, 0);
        for s in 0..400 {
            let q0: alloc::vec::Vec<f64> =
                (0..n).map(|k| 0.173 * (s * n + k) as f64 - 3.0).collect();
            // Steps from tiny to past the series' range, both signs.
            let step = 1e-9 * 1.13f64.powi(s as i32 % 200) * if s % 2 == 0 { 1.0 } else { -1.0 };
            let q: alloc::vec::Vec<f64> = q0
                .iter()
                .enumerate()
                .map(|(k, v)| v + step * (k as f64 + 1.0))
                .collect();
            joint_trig(&robot, &q0, &mut from);
            near.copy_from_slice(&from);
            joint_trig_near(&robot, &q, &from, &mut near);
            joint_trig(&robot, &q, &mut exact);
            for k in 0..n {
                let delta = (near[k][0] - from[k][0]).abs();
                if delta <= NEAR {
                    series += 1
                } else {
                    far += 1
                }
                assert_eq!(near[k][0].to_bits(), exact[k][0].to_bits());
                for c in 1..3 {
                    let (a, b) = (near[k][c], exact[k][c]);
                    // Two units in the last place of a number of magnitude up to 1.
                    assert!(
                        (a - b).abs() <= 2.0 * f64::EPSILON * b.abs().max(0.5),
                        "joint {k} at {q:?}: {a} against {b}"
                    );
                }
                assert_eq!(near[k][3], exact[k][3]);
            }
        }
        assert!(series > 1000 && far > 100, "{series} series, {far} far");
        // The lab's SCARA too (a prismatic joint's theta never moves).
        let robot = presets::scara(Orientation::Horizontal);
        let mut from = alloc::vec![[0.0; 4]; 3];
        joint_trig(&robot, &[0.3, -0.6, 0.01], &mut from);
        let mut near = from.clone();
        joint_trig_near(&robot, &[0.3 + 1e-3, -0.6 - 2e-3, 0.02], &from, &mut near);
        let mut exact = from.clone();
        joint_trig(&robot, &[0.3 + 1e-3, -0.6 - 2e-3, 0.02], &mut exact);
        for k in 0..3 {
            for c in [0, 3] {
                assert_eq!(near[k][c], exact[k][c]);
            }
            for c in 1..3 {
                assert!((near[k][c] - exact[k][c]).abs() <= 2.0 * f64::EPSILON);
            }
        }
    }

    #[test]
    fn anchored_sines_and_cosines_stay_within_two_units_of_the_library_along_a_walk() {
        // A walk of small steps (a joint turning at up to 5 rad/s with 1 ms steps) and a few
        // jumps: every value stays one series away from the library's, never drifting, and
        // the library is called only when a joint leaves its anchor's range.
        let robot = presets::scara(Orientation::Vertical);
        let n = robot.dof();
        let mut anchor = alloc::vec![[f64::NAN; 4]; n];
        let mut out = alloc::vec![[0.0; 4]; n];
        let mut exact = alloc::vec![[0.0; 4]; n];
        let mut q = alloc::vec![0.4, -1.1, 0.02];
        let (mut moves, mut anchored, mut path, mut jumps) = (0, 0, 0.0, 0);
        for s in 0..20_000 {
            let t = s as f64 * 1e-3;
            let step = [5e-3 * (0.7 * t).sin(), -3e-3 * (1.3 * t).cos()];
            path += step[0].abs() + step[1].abs();
            q[0] += step[0];
            q[1] += step[1];
            q[2] = 0.02 + 0.01 * (t).sin();
            if s % 5000 == 4999 {
                q[0] += 0.5;
                jumps += 1;
            }
            let before = anchor.clone();
            joint_trig_anchored_len(Fixed::<3>, &robot, &q, &mut anchor, &mut out);
            joint_trig(&robot, &q, &mut exact);
            for k in 0..n {
                assert_eq!(out[k][0].to_bits(), exact[k][0].to_bits());
                assert_eq!(out[k][3], exact[k][3]);
                for c in 1..3 {
                    let (a, b) = (out[k][c], exact[k][c]);
                    assert!(
                        (a - b).abs() <= 2.0 * f64::EPSILON * b.abs().max(0.5),
                        "step {s}, joint {k}: {a} against {b}"
                    );
                }
                // An anchor holds the library's own pair at its theta.
                if anchor[k][0].to_bits() != before[k][0].to_bits() {
                    anchored += 1;
                    assert_eq!(anchor[k][1..3], exact[k][1..3]);
                }
                if robot.links()[k].joint == JointKind::Revolute {
                    moves += 1;
                }
            }
        }
        // Two revolute joints moving every step; the library only when a joint has gone
        // farther than 1/32 from its anchor (or jumped), and at the start.
        let most = (path / NEAR).ceil() as usize + jumps + 2;
        assert!(moves == 40_000, "{moves}");
        assert!(
            anchored <= most && anchored > jumps + 2,
            "{anchored} anchors, {most} at most"
        );
        assert!(most < moves / 10, "{most} of {moves}");
    }
}
