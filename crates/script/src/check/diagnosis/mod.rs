//! What is most likely wrong with a law, from its own torques.
//!
//! Every call of the script is kept with what it was given (q, qd, the reference, wn) and what
//! it returned. At each call the grader computes what computed torque gives at the same inputs,
//! u* = M aq* + C qd + B qd + phi with aq* = qdd_d + K0 (q_d - q) + K1 (qd_d - qd), K0 = wn^2,
//! K1 = 2 wn, from the same model the script reads, and the difference du = u - u*. A right
//! law, however written, has du at round-off. A wrong one leaves a signature:
//!
//! - where du vanishes: at the sheet's condition only (the law is keyed to its numbers, or to
//!   the set point), until Change Ref only (it keeps what it read at the first call), before
//!   or after some time in every run (it reads `s.t`);
//! - what du is: each classic mistake predicts du exactly (phi left out: du = -phi; C
//!   transposed: du = (C^T - C) qd; M left out: du = aq* - M aq*; ...), and a law whose only
//!   mistake is in its gains gives du = M (dK0 (q_d - q) + dK1 (qd_d - qd)), whose fitted dK0,
//!   dK1 per joint and per condition say which gains it used (K1 = wn, K0 = 2 wn, 25 and 10
//!   whatever wn is, joint 1's wn for every joint, ...).
//!
//! The cause named is the one whose prediction explains du best (least squares over every
//! call, each joint weighted by the size of its torques), when it explains nearly all of it.

use idlab_core::control::CommandKind;
use idlab_core::lab::scenario::RobotPreset;
use idlab_core::{all_terms, presets, Orientation, Robot, Workspace};

use super::conditions::Condition;
use super::experiments::{Outcome, Purpose, TrialSpec};
use crate::runner::CallRecord;

mod algebra;
mod cause;

use algebra::{add, scale, sub, Sq, V};
pub use cause::Cause;

/// The diagnosis of one law in one orientation: the cause and what was measured for it.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// The most likely mistake.
    pub cause: Cause,
    /// Numbers behind it (fitted gains, the time it changes), possibly empty.
    pub detail: String,
    /// How much of du the cause leaves unexplained (0: all of it explained).
    pub residual: f64,
    /// True for step 4's gravity-only law (its advice is about u = phi alone).
    pub gravity_only: bool,
}

impl Diagnosis {
    /// The hint's text: the advice, with the numbers.
    pub fn text(&self) -> String {
        let advice = match (self.gravity_only, self.cause) {
            (true, Cause::ZeroTorque) => "the gravity-only law commands no torque: step 4's law is u = phi(q) (s.phi), which holds the arm against gravity",
            (true, Cause::GravitySign) => "gravity is pushed the wrong way: step 4's law is u = +phi(q), not -phi(q)",
            (_, cause) => cause.advice(),
        };
        if self.detail.is_empty() {
            advice.to_string()
        } else {
            format!("{advice} ({})", self.detail)
        }
    }
}

/// A cause must explain all but this share of du (weighted sum of squares).
const EXPLAINED: f64 = 0.05;

/// du below this share of u* (sum of squares) is round-off: the law is computed torque.
const ROUND_OFF: f64 = 1e-16;

/// A call whose du is below this share of its u* is right.
const CALL_RIGHT: f64 = 1e-12;

/// Which condition a call was under.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Stretch {
    /// wn is the sheet's.
    sheet_wn: bool,
    /// The set point is the sheet's.
    sheet_target: bool,
    /// After Change Ref.
    after_change: bool,
}

/// One call, with the model's terms at its state.
struct Row {
    trial: usize,
    t_s: f64,
    stretch: Stretch,
    wn: Vec<f64>,
    du: V,
    u_star: V,
    m: Sq,
    c: Sq,
    b: Sq,
    phi: V,
    phi_other: V,
    qd: V,
    ep: V,
    ev: V,
    aq: V,
    /// The diagonal of M at the trial's first call (PD + gravity's gains).
    m0: V,
}

fn other(o: Orientation) -> Orientation {
    match o {
        Orientation::Horizontal => Orientation::Vertical,
        Orientation::Vertical => Orientation::Horizontal,
    }
}

fn stretch_of(spec: &TrialSpec, t_s: f64) -> Stretch {
    let seg = spec
        .segments
        .iter()
        .rev()
        .find(|s| t_s + 1e-9 >= s.start_s)
        .unwrap_or(&spec.segments[0]);
    Stretch {
        sheet_wn: seg.condition.wn == Condition::SHEET.wn,
        sheet_target: seg.condition.target == Condition::SHEET.target,
        after_change: seg.after_change,
    }
}

fn rows(trials: &[(&TrialSpec, &Outcome)], gravity_only: bool) -> Vec<Row> {
    let mut out = Vec::new();
    for (i, (spec, outcome)) in trials.iter().enumerate() {
        let model: &Robot = &outcome.model;
        let other_model = presets::scara_model(other(spec.robot.orientation()));
        let mut ws = Workspace::new(model);
        let mut ws_other = Workspace::new(&other_model);
        let mut m0: Option<V> = None;
        for call in &outcome.calls {
            if call.kind != CommandKind::Torque {
                continue;
            }
            out.push(row(
                i,
                spec,
                call,
                model,
                (&mut ws, &mut ws_other),
                &other_model,
                &mut m0,
                gravity_only,
            ));
        }
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn row(
    trial: usize,
    spec: &TrialSpec,
    call: &CallRecord,
    model: &Robot,
    (ws, ws_other): (&mut Workspace, &mut Workspace),
    other_model: &Robot,
    m0: &mut Option<V>,
    gravity_only: bool,
) -> Row {
    let n = call.q.len();
    all_terms(model, ws, &call.q, &call.qd);
    all_terms(other_model, ws_other, &call.q, &call.qd);
    let [q_d, qd_d, qdd_d] = &call.reference;
    let ep = sub(q_d, &call.q);
    let ev = sub(qd_d, &call.qd);
    let aq: V = (0..n)
        .map(|k| {
            let w = call.wn.get(k).copied().unwrap_or(0.0);
            qdd_d[k] + w * w * ep[k] + 2.0 * w * ev[k]
        })
        .collect();
    let (m, c, b) = (Sq::of(&ws.m), Sq::of(&ws.c), Sq::of(&ws.b));
    let phi = ws.phi.as_slice().to_vec();
    let qd = call.qd.clone();
    let u_star = if gravity_only {
        phi.clone()
    } else {
        add(&add(&m.mul(&aq), &add(&c.mul(&qd), &b.mul(&qd))), &phi)
    };
    let m0 = m0.get_or_insert_with(|| m.diagonal()).clone();
    Row {
        trial,
        t_s: call.t_s,
        stretch: stretch_of(spec, call.t_s),
        wn: call.wn.clone(),
        du: sub(&call.values, &u_star),
        u_star,
        m,
        c,
        b,
        phi,
        phi_other: ws_other.phi.as_slice().to_vec(),
        qd,
        ep,
        ev,
        aq,
        m0,
    }
}

/// A predicted du at a call.
type Predict = fn(&Row) -> V;

fn control_candidates() -> Vec<(Cause, Predict)> {
    vec![
        (Cause::ZeroTorque, |r| scale(-1.0, &r.u_star)),
        (Cause::OuterLoopMissing, |r| {
            scale(
                -1.0,
                &add(&r.m.mul(&r.aq), &add(&r.c.mul(&r.qd), &r.b.mul(&r.qd))),
            )
        }),
        (Cause::OuterLoopMissing, |r| scale(-1.0, &r.m.mul(&r.aq))),
        (Cause::GravityMissing, |r| scale(-1.0, &r.phi)),
        (Cause::GravitySign, |r| scale(-2.0, &r.phi)),
        (Cause::GravityOrientation, |r| sub(&r.phi_other, &r.phi)),
        (Cause::InertiaMissing, |r| sub(&r.aq, &r.m.mul(&r.aq))),
        (Cause::InertiaInverse, |r| {
            let inv = r.m.solve(&r.aq).unwrap_or_else(|| r.m.mul(&r.aq));
            sub(&inv, &r.m.mul(&r.aq))
        }),
        (Cause::CoriolisMissing, |r| scale(-1.0, &r.c.mul(&r.qd))),
        (Cause::CoriolisSign, |r| scale(-2.0, &r.c.mul(&r.qd))),
        (Cause::CoriolisTransposed, |r| {
            sub(&r.c.tmul(&r.qd), &r.c.mul(&r.qd))
        }),
        (Cause::DampingMissing, |r| scale(-1.0, &r.b.mul(&r.qd))),
        (Cause::DampingSign, |r| scale(-2.0, &r.b.mul(&r.qd))),
        (Cause::PdGravity, |r| pd(r, false, true)),
        (Cause::PdGravity, |r| pd(r, false, false)),
        (Cause::PdGravity, |r| pd(r, true, true)),
        (Cause::PdGravity, |r| pd(r, true, false)),
    ]
}

/// PD plus gravity's du: u = D (K0 ep + K1 ev) + phi (+ B qd), D = I or diag(M(q0)).
fn pd(r: &Row, frozen: bool, with_b: bool) -> V {
    let n = r.ep.len();
    let mut u: V = (0..n)
        .map(|k| {
            let w = r.wn.get(k).copied().unwrap_or(0.0);
            let d = if frozen { r.m0[k] } else { 1.0 };
            d * (w * w * r.ep[k] + 2.0 * w * r.ev[k]) + r.phi[k]
        })
        .collect();
    if with_b {
        u = add(&u, &r.b.mul(&r.qd));
    }
    sub(&u, &r.u_star)
}

fn gravity_candidates() -> Vec<(Cause, Predict)> {
    vec![
        (Cause::ZeroTorque, |r| scale(-1.0, &r.phi)),
        (Cause::GravitySign, |r| scale(-2.0, &r.phi)),
        (Cause::GravityOrientation, |r| sub(&r.phi_other, &r.phi)),
        // u = the whole computed torque, or u = M aq + phi, or PD plus gravity: each pulls
        // the arm back to the reference.
        (Cause::PullsBack, |r| {
            add(&r.m.mul(&r.aq), &add(&r.c.mul(&r.qd), &r.b.mul(&r.qd)))
        }),
        (Cause::PullsBack, |r| r.m.mul(&r.aq)),
        (Cause::PullsBack, |r| pd(r, true, true)),
        (Cause::PullsBack, |r| pd(r, true, false)),
        (Cause::PullsBack, |r| {
            let n = r.ep.len();
            (0..n)
                .map(|k| {
                    let w = r.wn.get(k).copied().unwrap_or(0.0);
                    w * w * r.ep[k] + 2.0 * w * r.ev[k]
                })
                .collect()
        }),
    ]
}

/// Per-joint weights: one over each joint's RMS of u* (N m and N alike).
fn weights(rows: &[Row]) -> V {
    let n = rows.first().map_or(0, |r| r.du.len());
    (0..n)
        .map(|k| {
            let ms =
                rows.iter().map(|r| r.u_star[k] * r.u_star[k]).sum::<f64>() / rows.len() as f64;
            1.0 / ms.sqrt().max(1e-6)
        })
        .collect()
}

fn wnorm2(w: &[f64], x: &[f64]) -> f64 {
    x.iter().zip(w.iter()).map(|(a, b)| (a * b) * (a * b)).sum()
}

/// The share of du that `predict` leaves unexplained over `rows`.
fn residual(rows: &[&Row], w: &[f64], predict: &dyn Fn(&Row) -> V) -> f64 {
    let total: f64 = rows.iter().map(|r| wnorm2(w, &r.du)).sum();
    if total <= 0.0 {
        return 0.0;
    }
    let left: f64 = rows
        .iter()
        .map(|r| wnorm2(w, &sub(&r.du, &predict(r))))
        .sum();
    left / total
}

/// The gains fitted for one wn the script was given (before or after Change Ref).
struct GainGroup {
    after_change: bool,
    wn: Vec<f64>,
    k0: Vec<f64>,
    k1: Vec<f64>,
    /// Per joint: its errors moved enough for its gains to show.
    excited: Vec<bool>,
}

/// Gains fitted per wn: du = M (dK0 ep + dK1 ev), per joint; the effective K0, K1.
struct GainFit {
    residual: f64,
    stretches: Vec<GainGroup>,
}

/// A test of one joint's fitted gains: (joint, wn of every joint, K0, K1).
type GainTest<'a> = dyn Fn(usize, &[f64], f64, f64) -> bool + 'a;

fn fit_gains(rows: &[&Row], w: &[f64]) -> GainFit {
    let n = w.len();
    let mut stretches = Vec::new();
    let mut left = 0.0;
    let total: f64 = rows.iter().map(|r| wnorm2(w, &r.du)).sum();
    let mut groups: Vec<(Vec<f64>, bool)> = Vec::new();
    for r in rows {
        let key = (r.wn.clone(), r.stretch.after_change);
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    for (wn, after_change) in groups {
        let these: Vec<&&Row> = rows
            .iter()
            .filter(|r| r.wn == wn && r.stretch.after_change == after_change)
            .collect();
        // The normal equations of the 2n gains, row by row: a_i = w_i (M_ik ep_k | M_ik ev_k).
        let m2 = 2 * n;
        let mut ata = vec![0.0; m2 * m2];
        let mut atb = vec![0.0; m2];
        let mut excitation = vec![0.0; m2];
        for r in &these {
            for i in 0..n {
                let a: V = (0..m2)
                    .map(|j| {
                        let k = j % n;
                        let e = if j < n { r.ep[k] } else { r.ev[k] };
                        w[i] * r.m.at(i, k) * e
                    })
                    .collect();
                let b = w[i] * r.du[i];
                for j in 0..m2 {
                    atb[j] += a[j] * b;
                    for l in 0..m2 {
                        ata[j * m2 + l] += a[j] * a[l];
                    }
                }
            }
            for k in 0..n {
                excitation[k] += r.ep[k].abs();
                excitation[n + k] += r.ev[k].abs();
            }
        }
        let big = (0..m2)
            .map(|i| ata[i * m2 + i])
            .fold(0.0, f64::max)
            .max(1e-300);
        for i in 0..m2 {
            ata[i * m2 + i] += 1e-12 * big;
        }
        let x = Sq { n: m2, a: ata }
            .solve(&atb)
            .unwrap_or_else(|| vec![0.0; m2]);
        for r in &these {
            let pred: V = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|k| r.m.at(i, k) * (x[k] * r.ep[k] + x[n + k] * r.ev[k]))
                        .sum()
                })
                .collect();
            left += wnorm2(w, &sub(&r.du, &pred));
        }
        let k0 = (0..n).map(|k| wn[k] * wn[k] + x[k]).collect();
        let k1 = (0..n).map(|k| 2.0 * wn[k] + x[n + k]).collect();
        let count = these.len() as f64;
        let excited = (0..n)
            .map(|k| excitation[k] / count > 1e-3 && excitation[n + k] / count > 1e-4)
            .collect();
        stretches.push(GainGroup {
            after_change,
            wn,
            k0,
            k1,
            excited,
        });
    }
    GainFit {
        residual: if total > 0.0 { left / total } else { 0.0 },
        stretches,
    }
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= 0.08 * b.abs().max(1.0)
}

fn fmt_gains(fit: &GainFit) -> String {
    let mut parts = Vec::new();
    for GainGroup {
        after_change,
        wn,
        k0,
        k1,
        excited,
    } in &fit.stretches
    {
        let wns: Vec<String> = wn.iter().map(|w| format!("{w}")).collect();
        let name = format!(
            "{}wn ({})",
            if *after_change {
                "after Change Ref, "
            } else {
                ""
            },
            wns.join(", ")
        );
        let joints: Vec<String> = (0..wn.len())
            .filter(|&k| excited[k])
            .map(|k| {
                format!(
                    "joint {}: K0 {:.3} for wn^2 = {:.3}, K1 {:.3} for 2 wn = {:.3}",
                    k + 1,
                    k0[k],
                    wn[k] * wn[k],
                    k1[k],
                    2.0 * wn[k]
                )
            })
            .collect();
        if !joints.is_empty() {
            parts.push(format!("{name}, {}", joints.join("; ")));
        }
    }
    format!("fitted gains {}", parts.join(" | "))
}

/// True when `test` holds for every joint whose gains showed (and at least one did): every
/// such joint, or with `off_sheet` only those whose wn differs from the sheet's and from joint
/// 1's (where gains keyed to the sheet or to joint 1 show).
fn every(fit: &GainFit, off_sheet: bool, test: &GainTest) -> bool {
    let mut any = false;
    for g in &fit.stretches {
        if off_sheet && g.wn.iter().all(|w| *w == Condition::SHEET.wn[0]) {
            continue;
        }
        for k in 0..g.wn.len() {
            let counts = g.excited[k] && (!off_sheet || (g.wn[k] - g.wn[0]).abs() > 0.5);
            if counts {
                any = true;
                if !test(k, &g.wn, g.k0[k], g.k1[k]) {
                    return false;
                }
            }
        }
    }
    any
}

/// Which gain mistake the fitted gains show, if any one does.
fn classify_gains(fit: &GainFit) -> Cause {
    let all =
        |f: &dyn Fn(f64, f64, f64) -> bool| every(fit, false, &|k, wn, k0, k1| f(wn[k], k0, k1));
    if all(&|w, k0, k1| near(k0, -w * w) || near(k1, -2.0 * w)) {
        return Cause::ErrorSign;
    }
    if all(&|w, k0, k1| near(k0, w * w) && near(k1, w)) {
        return Cause::K1Wn;
    }
    if all(&|w, _, k1| k1.abs() <= 0.08 * 2.0 * w) {
        return Cause::K1Zero;
    }
    if all(&|w, k0, _| near(k0, w)) {
        return Cause::K0Wn;
    }
    if all(&|w, k0, _| near(k0, 2.0 * w)) {
        return Cause::K02Wn;
    }
    if every(fit, true, &|_, _, k0, k1| near(k0, 25.0) && near(k1, 10.0)) {
        return Cause::GainsFixed;
    }
    if every(fit, true, &|_, wn, k0, k1| {
        near(k0, wn[0] * wn[0]) && near(k1, 2.0 * wn[0])
    }) {
        return Cause::GainsJoint1;
    }
    Cause::GainsOther
}

/// The inverse-dynamics law's diagnosis in one orientation, from its trials (those driven by
/// the script); `None` when its torques are computed torque's (or it commanded voltages).
pub fn control_law(trials: &[(&TrialSpec, &Outcome)]) -> Option<Diagnosis> {
    let rows = rows(trials, false);
    diagnose(&rows, &control_candidates(), true)
}

/// The gravity-only law's diagnosis (step 4: u* = phi).
pub fn gravity_law(trials: &[(&TrialSpec, &Outcome)]) -> Option<Diagnosis> {
    let rows = rows(trials, true);
    diagnose(&rows, &gravity_candidates(), false).map(|d| Diagnosis {
        gravity_only: true,
        ..d
    })
}

fn diagnose(rows: &[Row], candidates: &[(Cause, Predict)], control: bool) -> Option<Diagnosis> {
    if rows.is_empty() {
        return None;
    }
    let w = weights(rows);
    let du2: f64 = rows.iter().map(|r| wnorm2(&w, &r.du)).sum();
    let u2: f64 = rows.iter().map(|r| wnorm2(&w, &r.u_star)).sum();
    if du2 <= ROUND_OFF * u2.max(1e-300) {
        return None;
    }
    let mean_u2 = u2 / rows.len() as f64;
    let right = |r: &Row| wnorm2(&w, &r.du) <= CALL_RIGHT * (wnorm2(&w, &r.u_star) + mean_u2);
    let wrong: Vec<&Row> = rows.iter().filter(|r| !right(r)).collect();
    if control {
        if let Some(d) = pattern(rows, &wrong, &right, &w) {
            return Some(d);
        }
    }
    best_fit(&wrong, candidates, &w, control)
}

/// Where du vanishes tells a law keyed to the sheet, to the first call or to the time.
fn pattern(
    rows: &[Row],
    wrong: &[&Row],
    right: &dyn Fn(&Row) -> bool,
    w: &[f64],
) -> Option<Diagnosis> {
    if wrong.len() == rows.len() {
        return None;
    }
    let all_right = |f: &dyn Fn(&Stretch) -> bool| {
        let these: Vec<&Row> = rows.iter().filter(|r| f(&r.stretch)).collect();
        !these.is_empty() && these.iter().all(|r| right(r))
    };
    // Right until Change Ref in every trial, wrong only after it.
    if all_right(&|s| !s.after_change) && wrong.iter().all(|r| r.stretch.after_change) {
        let fit = fit_gains(wrong, w);
        return Some(Diagnosis {
            cause: Cause::GainsCached,
            detail: if fit.residual < EXPLAINED {
                fmt_gains(&fit)
            } else {
                String::new()
            },
            residual: fit.residual,
            gravity_only: false,
        });
    }
    // Right at the sheet's numbers only.
    if all_right(&|s| s.sheet_wn && s.sheet_target && !s.after_change) {
        let fit = fit_gains(wrong, w);
        if wrong.iter().all(|r| !r.stretch.sheet_wn) && fit.residual < EXPLAINED {
            let cause = match classify_gains(&fit) {
                Cause::GainsOther => Cause::GainsFixed,
                c => c,
            };
            return Some(Diagnosis {
                cause,
                detail: fmt_gains(&fit),
                residual: fit.residual,
                gravity_only: false,
            });
        }
        if wrong.iter().any(|r| !r.stretch.sheet_target) {
            return Some(Diagnosis {
                cause: Cause::ReferenceSpecialCased,
                detail: String::from("right at the sheet's set point, wrong at the others"),
                residual: 0.0,
                gravity_only: false,
            });
        }
    }
    // Right before (or from) one time in every trial.
    let mut trials: Vec<usize> = rows.iter().map(|r| r.trial).collect();
    trials.dedup();
    let mut switch: Option<(f64, f64)> = None;
    let mut switched = 0;
    for &i in &trials {
        let these: Vec<&Row> = rows.iter().filter(|r| r.trial == i).collect();
        let (Some(fw), Some(fr)) = (
            these.iter().position(|r| !right(r)),
            these.iter().position(|r| right(r)),
        ) else {
            continue;
        };
        let at = fw.max(fr);
        // A mistake that vanishes at rest (B qd, K1) is right at the first call alone: a
        // switch needs a few calls on its first side.
        if at < 3 {
            return None;
        }
        let after = right(these[at]);
        if these[at..].iter().any(|r| right(r) != after) {
            return None;
        }
        let t = these[at].t_s;
        let (lo, hi) = switch.unwrap_or((t, t));
        switch = Some((lo.min(t), hi.max(t)));
        switched += 1;
    }
    // One trial alone is no pattern: a wrong gain is right too once its run has settled (its
    // error, and so its du, all but gone), which can happen in a single long run.
    match switch {
        Some((lo, hi)) if hi - lo <= 0.041 && switched >= 2 => Some(Diagnosis {
            cause: Cause::TimeSpecialCased,
            detail: format!("its torque changes at t = {lo:.3} s in every run"),
            residual: 0.0,
            gravity_only: false,
        }),
        _ => None,
    }
}

fn best_fit(
    wrong: &[&Row],
    candidates: &[(Cause, Predict)],
    w: &[f64],
    control: bool,
) -> Option<Diagnosis> {
    let mut best: Option<(f64, Cause, String)> = None;
    fn consider(best: &mut Option<(f64, Cause, String)>, r: f64, cause: Cause, detail: String) {
        if best.as_ref().is_none_or(|b| r < b.0) {
            *best = Some((r, cause, detail));
        }
    }
    for (cause, f) in candidates {
        consider(&mut best, residual(wrong, w, f), *cause, String::new());
    }
    let single = best
        .as_ref()
        .map_or(f64::INFINITY, |b: &(f64, Cause, String)| b.0);
    // Two mistakes at once, when no single one explains du.
    if single > EXPLAINED {
        for (i, (ca, fa)) in candidates.iter().enumerate() {
            for (cb, fb) in &candidates[i + 1..] {
                if ca == cb {
                    continue;
                }
                let r = residual(wrong, w, &|row: &Row| add(&fa(row), &fb(row)));
                let (da, db) = (
                    wrong.iter().map(|row| wnorm2(w, &fa(row))).sum::<f64>(),
                    wrong.iter().map(|row| wnorm2(w, &fb(row))).sum::<f64>(),
                );
                let (main, second) = if da >= db { (*ca, *cb) } else { (*cb, *ca) };
                consider(&mut best, r, main, format!("and {}", second.id()));
            }
        }
    }
    let fit = fit_gains(wrong, w);
    let structural = best.as_ref().map_or(f64::INFINITY, |b| b.0);
    if fit.residual < EXPLAINED && fit.residual < structural && structural > 1e-6 {
        let cause = if control {
            classify_gains(&fit)
        } else {
            Cause::PullsBack
        };
        return Some(Diagnosis {
            cause,
            detail: fmt_gains(&fit),
            residual: fit.residual,
            gravity_only: false,
        });
    }
    match best {
        Some((r, cause, detail)) if r < EXPLAINED => Some(Diagnosis {
            cause,
            detail: if detail.starts_with("and ") {
                format!("also {}", detail.trim_start_matches("and "))
            } else {
                detail
            },
            residual: r,
            gravity_only: false,
        }),
        _ => None,
    }
}

/// The trials of one orientation that the script drove (the diagnosis reads their calls).
pub fn of_robot<'a>(
    specs: &'a [TrialSpec],
    outcome: impl Fn(usize) -> Option<&'a Outcome>,
    robot: RobotPreset,
    gravity: bool,
) -> Vec<(&'a TrialSpec, &'a Outcome)> {
    specs
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            s.robot == robot && (s.purpose == Purpose::Gravity) == gravity && !s.built_in
        })
        .filter_map(|(i, s)| outcome(i).map(|o| (s, o)))
        .collect()
}
