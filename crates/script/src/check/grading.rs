//! One grade of a script on a guide: the trials its checks need, run a bounded number of
//! steps at a time ([`Grading::advance`]: the page grades between frames, the CLI all at
//! once), then each check's reading, graded against its threshold, with the diagnosis of the
//! orientation it ran in as its hint.

use idlab_core::lab::scenario::RobotPreset;
use idlab_core::Robot;

use super::catalogue::{Kind, Measure};
use super::conditions::Conditions;
use super::diagnosis::{self, Cause, Diagnosis};
use super::experiments::{
    gravity_trials, inverse_dynamics_trials, Drivers, Outcome, Purpose, TrialSpec, Trials,
    BAND_HELD_S, HOLD_S, MOVED, PUSH_S, SET_POINT_S, WINDOW_WN,
};
use super::measure::{
    joint_name, largest_error, sheet_unit, short, transient_window, JointTransient,
};
use super::reading::{self, transient_readings, Reading};
use super::{CheckResult, GuideScripts};
use crate::error::ScriptError;
use crate::guide::Guide;
use crate::script::Script;

/// What a failed check tells the student: the likely mistake (its stable id) and the words.
#[derive(Debug, Clone, PartialEq)]
pub struct Hint {
    /// The mistake named, if the diagnosis found one.
    pub cause: Option<Cause>,
    /// What was seen and what to check.
    pub text: String,
}

/// A whole grade: the seed, the conditions drawn from it and every check's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The conditions (and their seed).
    pub conditions: Conditions,
    /// One result per check, in the guide's order.
    pub results: Vec<CheckResult>,
}

/// A grade under way.
#[derive(Debug)]
pub struct Grading {
    guide: Guide,
    conditions: Conditions,
    trials: Trials,
    control_name: String,
}

fn horizontal(m: &Measure) -> RobotPreset {
    match m.orientation {
        idlab_core::Orientation::Horizontal => RobotPreset::ScaraHorizontal,
        idlab_core::Orientation::Vertical => RobotPreset::ScaraVertical,
    }
}

impl Grading {
    /// Compiles the scripts (an error before any run) and plans the trials the guide's checks
    /// need, at the conditions of `seed`.
    pub fn new(guide: &Guide, scripts: &GuideScripts, seed: u64) -> Result<Grading, ScriptError> {
        let limits = &guide.limits;
        let control = Script::compile_with_limits(
            scripts.control.name,
            scripts.control.text,
            limits.clone(),
        )?;
        let gravity = scripts
            .gravity
            .map(|g| Script::compile_with_limits(g.name, g.text, limits.clone()))
            .transpose()?;
        let conditions = Conditions::draw(seed);
        let wanted: Vec<&Measure> = guide.checks().map(|(_, c)| c.measure()).collect();
        let mut specs = Vec::new();
        if wanted.iter().any(|m| !m.kind.gravity_only()) {
            specs.extend(inverse_dynamics_trials(&conditions));
        }
        if gravity.is_some() && wanted.iter().any(|m| m.kind.gravity_only()) {
            specs.extend(gravity_trials());
        }
        Ok(Grading {
            guide: guide.clone(),
            conditions,
            trials: Trials::new(
                specs,
                Drivers {
                    control: Some(control),
                    gravity,
                },
            ),
            control_name: scripts.control.name.to_string(),
        })
    }

    /// Runs at most `budget` physics steps; true when every trial has run.
    pub fn advance(&mut self, budget: u64) -> bool {
        self.trials.advance(budget)
    }

    /// (physics steps run, physics steps planned).
    pub fn progress(&self) -> (u64, u64) {
        (self.trials.steps_done(), self.trials.total_steps())
    }

    /// The conditions drawn.
    pub fn conditions(&self) -> &Conditions {
        &self.conditions
    }

    /// The script graded for steps 2 and 3.
    pub fn control_name(&self) -> &str {
        &self.control_name
    }

    /// The report, once every trial has run.
    pub fn report(&self) -> Option<Report> {
        if !self.trials.done() {
            return None;
        }
        let specs = self.trials.specs();
        let find = |robot: RobotPreset, purpose: Purpose, built_in: bool| {
            specs
                .iter()
                .position(|s| s.robot == robot && s.purpose == purpose && s.built_in == built_in)
                .and_then(|i| self.trials.outcome(i).map(|o| (&specs[i], o)))
        };
        let diagnose = |robot: RobotPreset, gravity: bool| {
            let trials = diagnosis::of_robot(specs, |i| self.trials.outcome(i), robot, gravity);
            if gravity {
                diagnosis::gravity_law(&trials)
            } else {
                diagnosis::control_law(&trials)
            }
        };
        let diagnoses: Vec<(RobotPreset, bool, Option<Diagnosis>)> =
            [RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical]
                .into_iter()
                .flat_map(|r| [(r, false), (r, true)])
                .map(|(r, g)| (r, g, diagnose(r, g)))
                .collect();
        let diagnosis_of = |m: &Measure| {
            diagnoses
                .iter()
                .find(|(r, g, _)| *r == horizontal(m) && *g == m.kind.gravity_only())
                .and_then(|(_, _, d)| d.clone())
        };
        let mut results = Vec::new();
        for (_, check) in self.guide.checks() {
            let measure = check.measure();
            let robot = horizontal(measure);
            let (reading, measured_threshold) = match measure.kind {
                Kind::SetPoint => (set_point(&find, robot), None),
                Kind::Overshoot => (transients(&find, robot).0, None),
                Kind::CriticalDamping => (transients(&find, robot).1, None),
                Kind::BeatsPid => against_pid(&find),
                Kind::Holds | Kind::GivesWay | Kind::Stays => {
                    let Some((spec, outcome)) = find(robot, Purpose::Gravity, false) else {
                        continue;
                    };
                    let i = match measure.kind {
                        Kind::Holds => 0,
                        Kind::GivesWay => 1,
                        _ => 2,
                    };
                    (gravity(spec, outcome)[i].clone(), None)
                }
            };
            let threshold = check
                .threshold
                .or(measured_threshold)
                .or(measure.threshold)
                .unwrap_or(f64::NAN);
            let mut result = CheckResult::grade(measure, check.name.as_deref(), threshold, reading);
            result.points = check.points;
            if !result.passed {
                let law = if measure.kind.gravity_only() {
                    "u = phi(q)"
                } else {
                    "u = M aq + C qd + B qd + phi"
                };
                result.hint = Some(hint(&result, diagnosis_of(measure), law));
            }
            results.push(result);
        }
        Some(Report {
            conditions: self.conditions,
            results,
        })
    }
}

/// The hint of a failed check: what its reading saw, and the diagnosis' cause.
fn hint(result: &CheckResult, d: Option<Diagnosis>, law: &str) -> Hint {
    let seen = if result.note.is_empty() {
        String::new()
    } else {
        format!("{}: ", result.note)
    };
    match d {
        Some(d) => Hint {
            cause: Some(d.cause),
            text: format!("{seen}{}", d.text()),
        },
        None => Hint {
            cause: None,
            text: format!(
                "{seen}the law's torques differ from {law} in no way the grader knows; compare your law with the guide's equations term by term"
            ),
        },
    }
}

type Found<'a> = Option<(&'a TrialSpec, &'a Outcome)>;
/// Finds a trial of the grade by robot and purpose.
type Find<'a> = dyn Fn(RobotPreset, Purpose, bool) -> Found<'a> + 'a;

fn stopped(outcome: &Outcome) -> Option<String> {
    outcome
        .stopped
        .as_ref()
        .map(|e| format!("the run stopped: {e}"))
}

/// Where each condition's set point is graded: the last second of its 10 s.
fn set_point<'a>(find: &Find<'a>, robot: RobotPreset) -> Reading {
    let mut worst: Option<(f64, String)> = None;
    let mut parts = Vec::new();
    for (purpose, name) in [
        (Purpose::SetPointSheet, "at the sheet's condition"),
        (Purpose::SetPointSecond, "at the second condition"),
        (Purpose::SetPointChange, "after Change Ref"),
    ] {
        let Some((spec, outcome)) = find(robot, purpose, false) else {
            continue;
        };
        if let Some(e) = stopped(outcome) {
            return Reading::failed(format!("{name}, {e}"));
        }
        let seg = spec.segments.last().copied().unwrap_or(spec.segments[0]);
        let end = seg.start_s + SET_POINT_S;
        let window = (end - BAND_HELD_S, end);
        // What computed torque itself leaves there at this period, per joint.
        let allowance: Vec<f64> = match find(robot, purpose, true) {
            Some((_, built)) if built.stopped.is_none() => (0..outcome.model.dof())
                .map(|k| {
                    built
                        .samples
                        .iter()
                        .filter(|s| s.t >= window.0 - 1e-9 && s.t <= window.1 + 1e-9)
                        .map(|s| super::measure::sheet(&built.model, k, s.e[k]).abs())
                        .fold(0.0, f64::max)
                })
                .collect(),
            _ => {
                return Reading::failed(String::from("the built-in computed torque's run stopped"))
            }
        };
        let (value, k, e) = largest_error(&outcome.model, &outcome.samples, window, &allowance);
        let m: &Robot = &outcome.model;
        let unit = sheet_unit(m, k);
        let how = if unit == "mm" {
            format!(
                "{} mm {} its set point",
                short(e.abs()),
                if e > 0.0 { "below" } else { "above" }
            )
        } else {
            format!("{} deg off its set point", short(e))
        };
        let text = format!(
            "{} settles {how} {name} ({} {unit} beyond computed torque's own {} {unit} at 40 ms)",
            joint_name(m, k),
            short(value),
            short(allowance[k])
        );
        parts.push(format!("{name} {} {unit}", short(value)));
        if worst.as_ref().is_none_or(|w| value.is_nan() || value > w.0) {
            worst = Some((value, text));
        }
    }
    match worst {
        Some((value, text)) => Reading::value(
            value,
            format!(
                "{text}; largest |e| beyond computed torque's over each condition's last {BAND_HELD_S} s: {}",
                parts.join("; ")
            ),
        ),
        None => Reading::failed(String::from("no set-point run")),
    }
}

/// (overshoot, critical damping) over the transients of both 1 ms runs.
fn transients<'a>(find: &Find<'a>, robot: RobotPreset) -> (Reading, Reading) {
    let mut all: Vec<(JointTransient, &'static str)> = Vec::new();
    let mut model = None;
    for purpose in [Purpose::TransientChange, Purpose::TransientSecond] {
        let Some((spec, outcome)) = find(robot, purpose, false) else {
            continue;
        };
        if let Some(e) = stopped(outcome) {
            return (Reading::failed(e.clone()), Reading::failed(e));
        }
        model = Some(&outcome.model);
        let built = match find(robot, purpose, true) {
            Some((_, b)) if b.stopped.is_none() => b,
            _ => {
                let e = String::from("the built-in computed torque's run stopped");
                return (Reading::failed(e.clone()), Reading::failed(e));
            }
        };
        for seg in &spec.segments {
            let name = if seg.after_change {
                "after Change Ref"
            } else if purpose == Purpose::TransientSecond {
                "at the second condition"
            } else {
                "at the sheet's condition"
            };
            match transient_window(
                &outcome.model,
                &outcome.samples,
                (seg.start_s, seg.end_s),
                &seg.condition.wn,
                (WINDOW_WN, MOVED),
                Some(&built.samples),
            ) {
                Ok(joints) => all.extend(joints.into_iter().map(|j| (j, name))),
                Err(e) => return (Reading::failed(e.clone()), Reading::failed(e)),
            }
        }
    }
    let Some(model) = model else {
        let e = String::from("no transient run");
        return (Reading::failed(e.clone()), Reading::failed(e));
    };
    // Each reading's note names the window of its worst joint.
    let worst_by = |f: fn(&JointTransient) -> f64| {
        all.iter()
            .max_by(|a, b| f(&a.0).total_cmp(&f(&b.0)))
            .map(|(j, name)| (*j, *name))
    };
    let joints: Vec<JointTransient> = all.iter().map(|(j, _)| *j).collect();
    let over_at = worst_by(|j| if j.stepped { j.overshoot_pct } else { 0.0 }).map_or("", |w| w.1);
    let dev_at = worst_by(|j| j.deviation).map_or("", |w| w.1);
    let against = "computed torque's own transient (which follows (1 + wn t) e^(-wn t) as the motors' limits allow)";
    let (o, _) = transient_readings(model, &joints, over_at, against);
    let (_, d) = transient_readings(model, &joints, dev_at, against);
    (o, d)
}

/// 3e: the script's |e1| after 5 s against the joint PIDs' (the threshold).
fn against_pid<'a>(find: &Find<'a>) -> (Reading, Option<f64>) {
    let robot = RobotPreset::ScaraVertical;
    let e1 = |purpose, built_in| -> Result<f64, String> {
        let (spec, outcome) =
            find(robot, purpose, built_in).ok_or_else(|| String::from("no run"))?;
        if let Some(e) = stopped(outcome) {
            return Err(e);
        }
        reading::e1_after_run(&outcome.samples, spec.sample_period_s())
            .ok_or_else(|| String::from("the run ended before its time"))
    };
    let pid = e1(Purpose::Pid, true);
    let script = e1(Purpose::AgainstPid, false);
    match (pid, script) {
        (Ok(p), Ok(s)) => (
            Reading::value(s, format!("the joint PIDs end at |e1| = {} deg", short(p))),
            Some(p),
        ),
        (Err(e), _) => (
            Reading::failed(format!("the PIDs' run: {e}")),
            Some(f64::NAN),
        ),
        (_, Err(e)) => (Reading::failed(e), None),
    }
}

/// Step 4's three readings on the gravity-only run.
fn gravity(spec: &TrialSpec, outcome: &Outcome) -> [Reading; 3] {
    if let Some(e) = stopped(outcome) {
        return core::array::from_fn(|_| Reading::failed(e.clone()));
    }
    let push = (HOLD_S, HOLD_S + PUSH_S);
    reading::gravity_only(
        &outcome.model,
        &outcome.samples,
        (HOLD_S, Some(push)),
        spec.period_s(),
    )
    .map(|r| r.unwrap_or_else(|| Reading::failed(String::from("the run ended before its time"))))
}
