//! The lab guide's live checks, without the DOM (tested natively): the guide, the current step,
//! and each check's state, measured on the student's own run in the page session's log with
//! the same readings `idlab check` uses ([`idlab_script::check::reading`]).
//!
//! A *run* is a stretch of the log under one regime: who drives the joints (the student's
//! script with ID on, the built-in gravity only, the joint PIDs), the robot's orientation, the
//! reference, wn and the control period. Any change starts a new run at that time; a check is
//! read on the current run while its step is the current step, in its own orientation (RotUp's
//! reference and the Vertical cell agreeing):
//!
//! - set point, overshoot, critical damping (steps 2, 3): a script run, 10 s / 2 s after ID on;
//! - beats the PIDs (3e): a script run's |e1| after 5 s against the joint PIDs' on a PID run
//!   towards the same joints (IK Go to the set point), whichever came first;
//! - holds, gives way, stays (step 4): a gravity-only run (a script, or the built-in with
//!   `#gravity-only`), its pose held 1 s, then a push (the drag), then 2.5 s left alone.
//!
//! A check that passed stays passed (its value is the passing one); one that has not keeps the
//! latest value measured. [`LiveGuide::save`] and [`LiveGuide::restore`] carry the progress
//! over a reload.

use idlab_core::lab::{Lab, Mode};
use idlab_core::Orientation;
use idlab_script::check::catalogue::Kind;
use idlab_script::check::measure::{samples, short, Sample};
use idlab_script::check::reading::{self, Push, Reading};
use idlab_script::check::{HOLD_S, PID_RUN_S, SETTLE_S, SET_POINT_S, STAY_S};
use idlab_script::guide::Guide;

use crate::script::scripted::Scripted;

/// Who drives the joints during a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// The student's script, ID on, the PIDs off.
    Script,
    /// The built-in gravity only (`#gravity-only`, ID on, no script applied).
    Gravity,
    /// The joint PIDs alone (ID off).
    Pid,
    /// Anything else (the built-in computed torque, manual pulses, PIDs beside ID).
    Other,
}

/// What a run is: a change of any of it starts a new one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Regime {
    /// Who drives.
    pub drive: Drive,
    /// The orientation, when RotUp's reference and the Vertical cell agree.
    pub orientation: Option<Orientation>,
    /// The joints it drives towards (ID's q_desired, or the PIDs' references), rad and m.
    pub target: [f64; 3],
    /// wn, rad/s.
    pub wn: [f64; 3],
    /// The control period, s.
    pub period_s: f64,
}

impl Regime {
    /// The lab's regime now.
    pub fn of(lab: &Lab, script: &Scripted) -> Regime {
        let drive = if script.driving() && !lab.pids_on() {
            Drive::Script
        } else if lab.id_on() && lab.gravity_only() && !script.applied() && !lab.pids_on() {
            Drive::Gravity
        } else if lab.mode() == Mode::Pid {
            Drive::Pid
        } else {
            Drive::Other
        };
        // RotUp's reference, not its angle: with ID on the table may sag off it (measured
        // 71.7 deg of 90 on the page's plant), and a run must not restart for that.
        let plant = lab.plant_orientation();
        let orientation = (plant == lab.orientation()).then_some(plant);
        let target = if drive == Drive::Pid {
            lab.pid_target()
        } else {
            lab.q_desired()
        };
        Regime {
            drive,
            orientation,
            target,
            wn: lab.active().wn,
            period_s: lab.session().config().control_period_s,
        }
    }
}

/// One check's state, as the panel and `idlab.state().guide` show it.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckState {
    /// Passed on the student's run (kept once passed).
    pub passed: bool,
    /// The value measured (the passing one once passed), `None` until measured.
    pub value: Option<f64>,
    /// The threshold in force (`None` for 3e until the PIDs' run measured it).
    pub threshold: Option<f64>,
    /// What else the run showed, or what to do to measure it.
    pub note: String,
}

/// The current run.
#[derive(Debug, Clone, PartialEq)]
struct Run {
    regime: Regime,
    start_s: f64,
    /// Pushes (the drag's force) seen during the run, s from its start.
    pushes: Vec<Push>,
    /// When it was last read, s from its start (NEG_INFINITY before).
    read_at: f64,
}

/// The guide on the page, with its live checks.
#[derive(Debug, Clone)]
pub struct LiveGuide {
    guide: Guide,
    step: usize,
    /// One per check of the guide, in [`Guide::checks`] order.
    states: Vec<CheckState>,
    run: Option<Run>,
    /// The joint PIDs' |e1| after 5 s on a vertical PID run, with its target.
    pid_e1: Option<([f64; 3], f64)>,
    /// The script's |e1| after 5 s on a vertical script run, with its target.
    script_e1: Option<([f64; 3], f64)>,
    /// Force on at the start of the current advance, s of session time.
    force_since: Option<f64>,
    version: u64,
}

impl Default for LiveGuide {
    fn default() -> LiveGuide {
        LiveGuide::new(Guide::lab())
    }
}

/// A run is read this long past the last time a check needs, s (a frame or an advance may
/// overshoot it).
const LATE_S: f64 = 1.0;

/// What the plant's gravity leaves on each prismatic joint under computed torque when the
/// model's differs (the page's plant has g = 9.81, the model 9.8): |dg| / wn^2, in mm; the
/// revolute joints get none. The live set point allows it; `idlab check` runs on the exact
/// model and allows nothing.
fn model_offset(lab: &Lab, wn: &[f64; 3]) -> Vec<f64> {
    let session = lab.session();
    let dg = (session.plant().gravity() - session.model().gravity()).norm();
    (0..3)
        .map(|k| match session.model().links()[k].joint {
            idlab_core::JointKind::Prismatic => dg / (wn[k] * wn[k]) * 1e3,
            idlab_core::JointKind::Revolute => 0.0,
        })
        .collect()
}

/// How close two targets must be to count as the same, rad or m.
const SAME_TARGET: f64 = 1e-6;

fn same_target(a: &[f64; 3], b: &[f64; 3]) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() <= SAME_TARGET)
}

impl LiveGuide {
    /// `guide` at its first step, nothing measured.
    pub fn new(guide: Guide) -> LiveGuide {
        let states = guide
            .checks()
            .map(|(_, c)| CheckState {
                passed: false,
                value: None,
                threshold: c.threshold(),
                note: String::new(),
            })
            .collect();
        LiveGuide {
            guide,
            step: 0,
            states,
            run: None,
            pid_e1: None,
            script_e1: None,
            force_since: None,
            version: 0,
        }
    }

    /// The guide.
    pub fn guide(&self) -> &Guide {
        &self.guide
    }

    /// Every check's state, in [`Guide::checks`] order.
    pub fn states(&self) -> &[CheckState] {
        &self.states
    }

    /// The current step, 0-based.
    pub fn step(&self) -> usize {
        self.step
    }

    /// Counts changes, so the panel redraws only when something changed.
    pub fn version(&self) -> u64 {
        self.version
    }

    fn changed(&mut self) {
        self.version += 1;
    }

    /// Makes step `n` (0-based) the current one; refused past the last step.
    pub fn set_step(&mut self, n: usize) -> Result<(), String> {
        if n >= self.guide.steps.len() {
            return Err(format!(
                "the guide has steps 1 to {}, not {}",
                self.guide.steps.len(),
                n.saturating_add(1)
            ));
        }
        if n != self.step {
            self.step = n;
            self.run = None;
            self.changed();
        }
        Ok(())
    }

    /// Replaces the guide (an instructor's): its first step, nothing measured.
    pub fn set_guide(&mut self, guide: Guide) {
        let version = self.version;
        *self = LiveGuide::new(guide);
        self.version = version + 1;
    }

    /// Before the lab moves (and after any change of the sheet): a new run if the regime
    /// changed, and whether a push acts now.
    pub fn observe(&mut self, lab: &Lab, script: &Scripted) {
        let regime = Regime::of(lab, script);
        let t = lab.session().t_s();
        if self
            .run
            .as_ref()
            .is_none_or(|r| r.regime != regime || t < r.start_s)
        {
            self.run = Some(Run {
                regime,
                start_s: t,
                pushes: Vec::new(),
                read_at: f64::NEG_INFINITY,
            });
            self.force_since = None;
        }
        let force = lab.session().force().is_some();
        match (force, self.force_since) {
            (true, None) => self.force_since = Some(t),
            (false, Some(from)) => {
                self.end_push(from, t);
                self.force_since = None;
            }
            _ => {}
        }
    }

    fn end_push(&mut self, from: f64, to: f64) {
        if let Some(run) = &mut self.run {
            let (a, b) = (from - run.start_s, to - run.start_s);
            // A drag in several frames is one push.
            match run.pushes.last_mut() {
                Some(last) if a - last.1 < 1e-9 => last.1 = b,
                _ => run.pushes.push((a.max(0.0), b)),
            }
        }
    }

    /// After the lab moved: reads the current step's checks on the current run (if its regime
    /// held through the advance).
    pub fn after(&mut self, lab: &Lab, script: &Scripted) {
        let regime = Regime::of(lab, script);
        let Some(run) = self.run.clone() else {
            return;
        };
        if run.regime != regime {
            // Changed during the advance (a script error): that run is over, unread.
            self.observe(lab, script);
            return;
        }
        if let Some(from) = self.force_since {
            // A push still on: count it up to now.
            let t = lab.session().t_s();
            self.end_push(from, t);
            self.force_since = Some(t);
        }
        self.read(lab, &run);
    }

    fn read(&mut self, lab: &Lab, run: &Run) {
        let Some(orientation) = run.regime.orientation else {
            return;
        };
        // Past the times any check reads, a run has nothing new to say (the log is not
        // copied again every frame).
        let Some(current) = self.run.as_mut() else {
            return;
        };
        let last_read = current.read_at;
        current.read_at = lab.session().t_s() - run.start_s;
        let push = current.pushes.last().copied();
        let pushed_lately =
            push.is_some_and(|(_, end)| last_read <= end + SETTLE_S + STAY_S + LATE_S);
        let wanted = match run.regime.drive {
            Drive::Script => last_read <= SET_POINT_S + LATE_S || pushed_lately,
            Drive::Pid => last_read <= PID_RUN_S + LATE_S,
            Drive::Gravity => last_read <= HOLD_S + LATE_S || pushed_lately,
            Drive::Other => false,
        };
        if !wanted {
            return;
        }
        let all = samples(lab.session(), run.start_s);
        let robot = lab.session().model();
        let period = run.regime.period_s;
        let mut pid_measured = false;
        if run.regime.drive == Drive::Pid && orientation == Orientation::Vertical {
            if let Some(e1) = pid_e1(&all, &run.regime.target) {
                pid_measured = self.pid_e1 != Some((run.regime.target, e1));
                self.pid_e1 = Some((run.regime.target, e1));
            }
        }
        let step = self.step;
        let checks: Vec<(usize, Kind, Orientation)> = self
            .guide
            .checks()
            .enumerate()
            .filter(|(_, (s, _))| *s == step)
            .map(|(k, (_, c))| (k, c.measure.kind, c.measure.orientation))
            .collect();
        for (k, kind, o) in checks {
            if o != orientation {
                continue;
            }
            let found = match (kind, run.regime.drive) {
                (Kind::SetPoint, Drive::Script) => {
                    let allowance = model_offset(lab, &run.regime.wn);
                    reading::set_point(robot, &all, period, &allowance)
                }
                (Kind::Overshoot | Kind::CriticalDamping, Drive::Script) => {
                    reading::transient_pair(&all, &run.regime.wn, period).map(|(o, d)| {
                        if kind == Kind::Overshoot {
                            o
                        } else {
                            d
                        }
                    })
                }
                (Kind::BeatsPid, Drive::Script) => {
                    reading::e1_after_run(&all, period).and_then(|e1| {
                        self.script_e1 = Some((run.regime.target, e1));
                        self.beats_pid(k)
                    })
                }
                (Kind::BeatsPid, Drive::Pid) if pid_measured => self.beats_pid(k),
                (Kind::Holds | Kind::GivesWay | Kind::Stays, Drive::Script | Drive::Gravity) => {
                    let [h, g, s] = reading::gravity_only(robot, &all, (HOLD_S, push), period);
                    match kind {
                        Kind::Holds => h,
                        Kind::GivesWay => g,
                        _ => s,
                    }
                }
                _ => None,
            };
            if let Some(r) = found {
                self.record(k, r);
            }
        }
    }

    /// 3e's reading from the script's last run, its threshold from the PIDs' run towards the
    /// same joints when there is one (in either order).
    fn beats_pid(&mut self, k: usize) -> Option<Reading> {
        let (script_target, e1) = self.script_e1?;
        match self.pid_e1 {
            Some((target, p)) if same_target(&target, &script_target) => {
                self.states[k].threshold = Some(p);
                Some(Reading::value(
                    e1,
                    format!("the joint PIDs ended at |e1| = {} deg", short(p)),
                ))
            }
            _ => Some(Reading::value(
                e1,
                String::from("now the joint PIDs: ID off, IK Go to the set point, 5 s (vertical)"),
            )),
        }
    }

    fn record(&mut self, k: usize, r: Reading) {
        let Some(measure) = self.guide.checks().nth(k).map(|(_, c)| c.measure) else {
            return;
        };
        let state = &mut self.states[k];
        if state.passed {
            return;
        }
        let before = state.clone();
        let (value, note) = match r.measured {
            Ok(v) => (Some(v), r.note),
            Err(why) => (None, why),
        };
        let passed = match (value, state.threshold) {
            (Some(v), Some(t)) => measure.comparison.holds(v, t),
            _ => false,
        };
        if value.is_some() {
            state.value = value;
        }
        state.note = note;
        state.passed = passed;
        if *state != before {
            self.changed();
        }
    }

    /// The progress as text for `localStorage`: the guide's title, the step, and each passed
    /// check's id and value.
    pub fn save(&self) -> String {
        let mut out = format!("{PROGRESS_HEADER}\n{}\n{}\n", self.guide.title, self.step);
        for ((_, c), s) in self.guide.checks().zip(&self.states) {
            if let (true, Some(v)) = (s.passed, s.value) {
                out.push_str(&format!("{} {v}\n", c.measure.id));
            }
        }
        out
    }

    /// Takes back progress [`LiveGuide::save`] wrote for this same guide; anything else (an
    /// older format, another guide, a damaged text) is ignored.
    pub fn restore(&mut self, text: &str) {
        let mut lines = text.lines();
        if lines.next() != Some(PROGRESS_HEADER) || lines.next() != Some(&self.guide.title) {
            return;
        }
        let Some(step) = lines.next().and_then(|l| l.parse::<usize>().ok()) else {
            return;
        };
        if self.set_step(step).is_err() {
            return;
        }
        for line in lines {
            let Some((id, v)) = line.split_once(' ') else {
                continue;
            };
            let Ok(v) = v.parse::<f64>() else { continue };
            let k = self.guide.checks().position(|(_, c)| c.measure.id == id);
            if let Some(k) = k.filter(|_| v.is_finite()) {
                self.states[k].passed = true;
                self.states[k].value = Some(v);
                self.states[k].note = String::from("passed before the reload");
            }
        }
        self.changed();
    }
}

/// The first line of saved progress (its format's name and version).
const PROGRESS_HEADER: &str = "idlab guide progress 1";

/// The PIDs' |e1| after [`PID_RUN_S`] on a run towards `target`, deg (from q, as the log's
/// q_d is inverse dynamics').
fn pid_e1(all: &[Sample], target: &[f64; 3]) -> Option<f64> {
    let at = all.iter().rev().find(|s| s.t <= PID_RUN_S + 1e-9)?;
    let reached = all.last().is_some_and(|s| s.t >= PID_RUN_S - 0.011);
    reached.then(|| (at.q[0] - target[0]).to_degrees().abs())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "live_tests.rs"]
mod tests;
