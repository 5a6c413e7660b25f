//! The guide's experiments: the trials (each a session run under its conditions, the script
//! or the joint PIDs driving), run one after the other a bounded number of steps at a time
//! ([`Trials::advance`]), so that the page can grade between its frames; what each check
//! reads from them is in [`super::grade`].

use idlab_core::control::{ComputedTorque, Controller};
use idlab_core::lab::scenario::{
    ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::reference::{Reference, TaskPath};
use idlab_core::sim::{ForceKind, PointForce};
use idlab_core::{Robot, Session};
use nalgebra::Vector3;

use super::conditions::{Condition, Conditions};
use super::measure::{samples, Sample};
use crate::runner::{CallRecord, ScriptRunner};
use crate::script::Script;

/// Length of each set point's stretch of a 40 ms run, s.
pub const SET_POINT_S: f64 = 10.0;
/// The set point's band, deg for the revolute joints and mm for the pen axis.
pub const BAND: f64 = 0.1;
/// The band must hold over each stretch's last this many seconds.
pub const BAND_HELD_S: f64 = 1.0;
/// The transient runs' control period, s.
pub const FAST_PERIOD_S: f64 = 0.001;
/// A transient is judged over this many time constants, t in [0, WINDOW_WN / wn].
pub const WINDOW_WN: f64 = 6.0;
/// The largest overshoot allowed, % of the step.
pub const OVERSHOOT_PCT: f64 = 2.0;
/// The largest |e(t) - e*(t)| / |e(0)| allowed over a transient, e* the critically damped
/// response with the joint's own wn.
pub const RATIO_TOLERANCE: f64 = 0.03;
/// A joint counts as stepped in a transient when |e(0)| exceeds this, rad or m.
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
/// The sheet's wn, rad/s (the page's live checks read the student's own).
pub const DEFAULT_WN: f64 = super::conditions::SHEET_WN;

/// What a trial is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A 40 ms set-point run at the sheet's condition.
    SetPointSheet,
    /// A 40 ms set-point run at the second condition.
    SetPointSecond,
    /// A 40 ms run at the sheet's condition, then Change Ref.
    SetPointChange,
    /// A 1 ms transient at the sheet's condition, then Change Ref.
    TransientChange,
    /// A 1 ms transient at the second condition.
    TransientSecond,
    /// The joint PIDs on SimTwo's plant (3e's threshold).
    Pid,
    /// The script on SimTwo's plant against the PIDs (3e).
    AgainstPid,
    /// The gravity-only script holding a pose, pushed (step 4).
    Gravity,
}

/// Who drives a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Driver {
    Control,
    Gravity,
    /// The scenario's own controller: the joint PIDs, or the built-in computed torque whose
    /// run is what a right law gives.
    BuiltIn,
}

/// One segment of a trial under one condition: from `start_s` to `end_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// The condition in force.
    pub condition: Condition,
    /// Its start, s.
    pub start_s: f64,
    /// Its end, s.
    pub end_s: f64,
    /// True after a Change Ref.
    pub after_change: bool,
}

/// One trial's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    /// What it is for.
    pub purpose: Purpose,
    /// The robot.
    pub robot: RobotPreset,
    /// True for the built-in computed torque's run beside a script's (what a right law gives
    /// under the same sampling) or the joint PIDs'.
    pub built_in: bool,
    driver: Driver,
    scenario: Scenario,
    /// The conditions in force, in order (a Change Ref starts the second).
    pub segments: Vec<Segment>,
    push: Option<(f64, f64, PointForce)>,
}

impl TrialSpec {
    /// Length of the run, s.
    pub fn duration_s(&self) -> f64 {
        self.scenario.duration_s
    }

    /// The control period, s.
    pub fn period_s(&self) -> f64 {
        self.scenario.control_period_s
    }

    /// The log's sample period, s (the PIDs' 10 ms, else the control period).
    pub fn sample_period_s(&self) -> f64 {
        self.scenario.sample_period_s()
    }

    /// Physics steps in the whole run.
    pub fn steps(&self) -> u64 {
        (self.scenario.duration_s / self.scenario.dt_s).round() as u64
    }
}

fn scenario(
    robot: RobotPreset,
    exact: bool,
    period_s: f64,
    duration_s: f64,
    c: &Condition,
) -> Scenario {
    Scenario {
        robot,
        exact_model: exact,
        control_period_s: period_s,
        duration_s,
        reference: ReferenceSpec::Target(c.target),
        controller: ControllerSpec {
            wn: Some(c.wn.to_vec()),
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    }
}

fn slowest(c: &Condition) -> f64 {
    c.wn.iter().copied().fold(f64::INFINITY, f64::min)
}

/// A stretch long enough for every joint's window, to the next whole millisecond.
fn window_s(c: &Condition) -> f64 {
    ((WINDOW_WN / slowest(c)) * 1e3).ceil() / 1e3 + 0.01
}

fn segments(first: Condition, change: Option<(f64, Condition)>, end_s: f64) -> Vec<Segment> {
    match change {
        None => vec![Segment {
            condition: first,
            start_s: 0.0,
            end_s,
            after_change: false,
        }],
        Some((at, then)) => vec![
            Segment {
                condition: first,
                start_s: 0.0,
                end_s: at,
                after_change: false,
            },
            Segment {
                condition: then,
                start_s: at,
                end_s,
                after_change: true,
            },
        ],
    }
}

/// Every trial of the inverse-dynamics steps (2 and 3), in the order they run.
pub fn inverse_dynamics_trials(c: &Conditions) -> Vec<TrialSpec> {
    let mut out = Vec::new();
    for robot in [RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical] {
        let control =
            |purpose, period, first: Condition, change: Option<(f64, Condition)>, end_s| {
                TrialSpec {
                    purpose,
                    robot,
                    built_in: false,
                    driver: Driver::Control,
                    scenario: scenario(robot, true, period, end_s, &first),
                    segments: segments(first, change, end_s),
                    push: None,
                }
            };
        let slow = c.slow_change_s;
        let fast = c.fast_change_s;
        // At 40 ms every set point is held with the sheet's wn: sampled that slowly, a higher
        // or lower wn leaves computed torque itself far from its continuous response (the
        // transients at 1 ms grade the drawn wn). Each runs beside the built-in computed
        // torque, whose own error there is what the sampling leaves.
        let at_sheet_wn = |target: [f64; 3]| Condition {
            wn: c.sheet.wn,
            target,
        };
        for (purpose, first, change, end_s) in [
            (Purpose::SetPointSheet, c.sheet, None, SET_POINT_S),
            (
                Purpose::SetPointSecond,
                at_sheet_wn(c.second.target),
                None,
                SET_POINT_S,
            ),
            (
                Purpose::SetPointChange,
                c.sheet,
                Some((slow, at_sheet_wn(c.changed.target))),
                slow + SET_POINT_S,
            ),
        ] {
            let trial = control(purpose, 0.04, first, change, end_s);
            out.push(TrialSpec {
                built_in: true,
                driver: Driver::BuiltIn,
                ..trial.clone()
            });
            out.push(trial);
        }
        for trial in [
            control(
                Purpose::TransientChange,
                FAST_PERIOD_S,
                c.sheet,
                Some((fast, c.changed)),
                fast + window_s(&c.changed),
            ),
            control(
                Purpose::TransientSecond,
                FAST_PERIOD_S,
                c.second,
                None,
                window_s(&c.second),
            ),
        ] {
            out.push(TrialSpec {
                built_in: true,
                driver: Driver::BuiltIn,
                ..trial.clone()
            });
            out.push(trial);
        }
    }
    // 3e: vertical, SimTwo's plant, the sheet's condition; the PIDs' run first.
    let robot = RobotPreset::ScaraVertical;
    let s = scenario(robot, false, 0.04, PID_RUN_S, &c.sheet);
    let pid = Scenario {
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            ..ControllerSpec::default()
        },
        ..s.clone()
    };
    for (purpose, driver, scenario) in [
        (Purpose::Pid, Driver::BuiltIn, pid),
        (Purpose::AgainstPid, Driver::Control, s),
    ] {
        out.push(TrialSpec {
            purpose,
            robot,
            built_in: driver == Driver::BuiltIn,
            driver,
            scenario,
            segments: segments(c.sheet, None, PID_RUN_S),
            push: None,
        });
    }
    out
}

/// The step-4 trials: the gravity-only script holds a pose, gives way to a push and stays.
pub fn gravity_trials() -> Vec<TrialSpec> {
    [RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical]
        .into_iter()
        .map(|robot| {
            let end_s = HOLD_S + PUSH_S + SETTLE_S + STAY_S;
            let sheet = Condition::SHEET;
            let scenario = Scenario {
                reference: ReferenceSpec::Joint(POSE.to_vec()),
                q0: POSE.to_vec(),
                ..scenario(robot, false, 0.04, end_s, &sheet)
            };
            // Across link 2, in the arm's plane, at its end (frame 2's origin).
            let a = POSE[0] + POSE[1];
            let force = PointForce {
                link: 1,
                point: Vector3::zeros(),
                kind: ForceKind::Constant(Vector3::new(-a.sin(), a.cos(), 0.0) * PUSH_FORCE_N),
            };
            TrialSpec {
                purpose: Purpose::Gravity,
                robot,
                built_in: false,
                driver: Driver::Gravity,
                scenario,
                segments: segments(sheet, None, end_s),
                push: Some((HOLD_S, HOLD_S + PUSH_S, force)),
            }
        })
        .collect()
}

/// A finished trial: its samples, the script's calls, and why it stopped early, if it did.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The logged control samples, from t = 0.
    pub samples: Vec<Sample>,
    /// Every call of the script with its inputs and command (none for the PIDs' run).
    pub calls: Vec<CallRecord>,
    /// Why the run stopped before its end (a script error or a divergence).
    pub stopped: Option<String>,
    /// The controller's model.
    pub model: Robot,
}

/// A trial being run.
#[derive(Debug)]
struct Running {
    session: Session,
    runner: Option<ScriptRunner>,
    steps_done: u64,
    next_segment: usize,
    pushed: bool,
    released: bool,
}

#[derive(Debug)]
enum State {
    Waiting,
    Running(Box<Running>),
    Done(Box<Outcome>),
}

/// The scripts, compiled, that the trials run.
#[derive(Debug, Clone)]
pub struct Drivers {
    /// The inverse-dynamics script.
    pub control: Option<Script>,
    /// The gravity-only script.
    pub gravity: Option<Script>,
}

/// The trials of one grade, run in order, each built when it starts (memory follows the trial
/// in flight, not the trials planned).
#[derive(Debug)]
pub struct Trials {
    specs: Vec<TrialSpec>,
    states: Vec<State>,
    drivers: Drivers,
    current: usize,
}

/// Two times within a physics step's round-off.
const SAME_TIME_S: f64 = 1e-9;

impl Trials {
    /// The plan, nothing run yet.
    pub fn new(specs: Vec<TrialSpec>, drivers: Drivers) -> Trials {
        let states = specs.iter().map(|_| State::Waiting).collect();
        Trials {
            specs,
            states,
            drivers,
            current: 0,
        }
    }

    /// The plan.
    pub fn specs(&self) -> &[TrialSpec] {
        &self.specs
    }

    /// Physics steps in the whole plan.
    pub fn total_steps(&self) -> u64 {
        self.specs.iter().map(TrialSpec::steps).sum()
    }

    /// Physics steps run so far.
    pub fn steps_done(&self) -> u64 {
        self.specs
            .iter()
            .zip(&self.states)
            .map(|(spec, state)| match state {
                State::Waiting => 0,
                State::Running(r) => r.steps_done,
                State::Done(_) => spec.steps(),
            })
            .sum()
    }

    /// True when every trial has run.
    pub fn done(&self) -> bool {
        self.current >= self.specs.len()
    }

    /// The outcome of trial `i`, once it has run.
    pub fn outcome(&self, i: usize) -> Option<&Outcome> {
        match self.states.get(i) {
            Some(State::Done(o)) => Some(o.as_ref()),
            _ => None,
        }
    }

    /// Runs at most `budget` physics steps (at least one trial's start); true when done.
    pub fn advance(&mut self, budget: u64) -> bool {
        let mut left = budget;
        while self.current < self.specs.len() {
            let i = self.current;
            if matches!(self.states[i], State::Waiting) {
                self.states[i] = self.start(i);
            }
            if let State::Running(run) = &mut self.states[i] {
                let spec = &self.specs[i];
                let total = spec.steps();
                let mut stopped = None;
                while run.steps_done < total && left > 0 {
                    if let Err(e) = step(spec, run) {
                        stopped = Some(e);
                        break;
                    }
                    run.steps_done += 1;
                    left -= 1;
                }
                if run.steps_done < total && stopped.is_none() {
                    return false;
                }
                let State::Running(run) = core::mem::replace(&mut self.states[i], State::Waiting)
                else {
                    unreachable!("the state was Running just above")
                };
                self.states[i] = State::Done(Box::new(finish(*run, stopped)));
            }
            self.current += 1;
            if left == 0 {
                break;
            }
        }
        self.done()
    }

    fn start(&self, i: usize) -> State {
        let spec = &self.specs[i];
        let session = match spec.scenario.build() {
            Ok(s) => s,
            Err(e) => return failed(spec, e.to_string()),
        };
        let script = match spec.driver {
            Driver::Control => self.drivers.control.clone(),
            Driver::Gravity => self.drivers.gravity.clone(),
            Driver::BuiltIn => None,
        };
        let runner = match (spec.driver, script) {
            (Driver::BuiltIn, _) => None,
            (_, Some(script)) => {
                let mut r = ScriptRunner::new(script, &session, &spec.segments[0].condition.wn);
                r.record_calls(true);
                Some(r)
            }
            (_, None) => return failed(spec, String::from("no script to run")),
        };
        State::Running(Box::new(Running {
            session,
            runner,
            steps_done: 0,
            next_segment: 1,
            pushed: false,
            released: false,
        }))
    }
}

fn failed(spec: &TrialSpec, why: String) -> State {
    State::Done(Box::new(Outcome {
        samples: Vec::new(),
        calls: Vec::new(),
        stopped: Some(why),
        model: idlab_core::presets::scara_model(spec.robot.orientation()),
    }))
}

/// One physics step of a trial, with its Change Ref and push at their times.
fn step(spec: &TrialSpec, run: &mut Running) -> Result<(), String> {
    let t = run.session.t_s();
    if let Some(seg) = spec.segments.get(run.next_segment) {
        if t + SAME_TIME_S >= seg.start_s {
            run.next_segment += 1;
            // Change Ref: the new set point through the IK, and the new wn, as SimTwo's
            // button re-read them; the script is called at once.
            let model = run.session.model();
            let reference = Reference::task(
                model,
                TaskPath::SetPoint(seg.condition.target),
                spec.scenario.elbow,
            )
            .map_err(|e| e.to_string())?;
            run.session.set_reference(reference);
            match &mut run.runner {
                Some(r) => {
                    r.set_wn(&seg.condition.wn);
                    r.sample_now(&run.session);
                }
                None => {
                    if matches!(run.session.controller(), Controller::ComputedTorque(_)) {
                        let ct = ComputedTorque::new(&seg.condition.wn);
                        run.session.set_controller(Controller::ComputedTorque(ct));
                    }
                }
            }
        }
    }
    if let Some((from, to, force)) = spec.push {
        if !run.pushed && t + SAME_TIME_S >= from {
            run.pushed = true;
            run.session.set_force(Some(force));
        }
        if !run.released && t + SAME_TIME_S >= to {
            run.released = true;
            run.session.set_force(None);
        }
    }
    match &mut run.runner {
        Some(r) => r.step(&mut run.session).map_err(|e| e.to_string()),
        None => run.session.step().map_err(|e| e.to_string()),
    }
}

fn finish(run: Running, stopped: Option<String>) -> Outcome {
    let mut run = run;
    let calls = run
        .runner
        .as_mut()
        .map(ScriptRunner::take_records)
        .unwrap_or_default();
    Outcome {
        samples: samples(&run.session, 0.0),
        calls,
        stopped,
        model: run.session.model().clone(),
    }
}
