//! The student's control script on the page, without the DOM (the "Control script" panel's
//! logic, tested natively): Apply compiles the editor's text once; once applied, the sheet's ID
//! button switches between the joint PIDs and the script (as ID did in SimTwo), and Stop
//! un-applies it, so that ID runs the built-in computed torque again (the reference, one click
//! away).
//!
//! A script that fails, when applied or during the run, never stops the simulation: its line
//! and message go to the status ([`ScriptStatus`]), the joint PIDs hold the arm where it is
//! ([`Lab::hold_here`]) and the clock runs on. The text is the editor's and is never touched.

use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
use std::rc::Rc;

use idlab_core::lab::{Lab, Mode};
use idlab_core::SessionError;
use idlab_script::budget::Duration;
use idlab_script::{RunError, Script, ScriptError, ScriptRunner, ScriptWarning, Watch};

/// The script's calls in one frame's advance may take this long together: past it the call
/// under way stops (its line in the status) and the PIDs take the arm, so that the page stays
/// responsive whatever the script (the budget's other limits apply as in the command line).
pub const FRAME_SCRIPT_BUDGET: Duration = Duration::from_millis(250);

/// Wall-clock seconds the script's calls may take per simulated second asked of one advance,
/// beyond [`FRAME_SCRIPT_BUDGET`]: real time. A frame at 1x asks a few ms, so its budget is
/// the frame's; `idlab.step(10.5)` asks 10.5 s at once and may take that long, as a script
/// that keeps up with real time needs; one slower than real time is stopped either way.
pub const SCRIPT_WALL_PER_SIM_S: f64 = 1.0;

/// The budget of one advance of `duration_s` simulated seconds.
pub fn advance_budget(duration_s: f64) -> Duration {
    let extra = duration_s * SCRIPT_WALL_PER_SIM_S;
    // NaN and negative times ask nothing beyond the frame's.
    let extra = if extra > 0.0 { extra.min(3600.0) } else { 0.0 };
    FRAME_SCRIPT_BUDGET + Duration::from_secs_f64(extra)
}

use crate::script::console::Console;

/// The name the page's script goes by in its messages (`script.rhai:LINE:COL: ...`).
pub const SCRIPT_NAME: &str = "script.rhai";

/// Whether the script drives the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// It does not (none applied, or applied with ID off).
    Off,
    /// It drives the joints (applied, ID on).
    Running,
    /// It failed when applied or during the run; the PIDs hold the arm.
    Error,
}

impl Status {
    /// `"off"`, `"running"` or `"error"`, as `idlab.state().script.status` says it.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Off => "off",
            Status::Running => "running",
            Status::Error => "error",
        }
    }
}

/// What the panel's status line (and `idlab.state().script`) shows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptStatus {
    /// Off, running or error.
    pub status: Status,
    /// What happened (for an error: `script.rhai:LINE:COL: what`).
    pub message: String,
    /// The error's line, 1-based.
    pub line: Option<usize>,
    /// The error's column, 1-based.
    pub col: Option<usize>,
}

impl ScriptStatus {
    fn note(status: Status, message: &str) -> ScriptStatus {
        ScriptStatus {
            status,
            message: message.to_string(),
            line: None,
            col: None,
        }
    }

    fn error(e: &ScriptError) -> ScriptStatus {
        let (line, col) = e.position();
        ScriptStatus {
            status: Status::Error,
            message: e.to_string(),
            line: Some(line),
            col: Some(col),
        }
    }
}

/// Before any Apply.
pub const NONE_APPLIED: &str = "No script applied: ID runs the built-in computed torque.";
/// Applied with ID off.
pub const APPLIED: &str = "Applied: ID on runs your script (Stop: back to the built-in).";
/// Applied with ID on.
pub const RUNNING: &str =
    "Running: your script drives the joints (ID off: the PIDs; Stop: the built-in).";
/// After Stop.
pub const STOPPED: &str = "Stopped: ID runs the built-in computed torque.";

/// The page's script: the applied one (if any), whether it drives the joints, its status.
#[derive(Debug)]
pub struct Scripted {
    runner: Option<ScriptRunner>,
    /// The applied script's text (Some exactly while `runner` is).
    applied_text: Option<String>,
    driving: bool,
    status: ScriptStatus,
    version: u64,
    /// The applied script's warnings (`7/10`, `^`), for the editor's marks.
    warnings: Vec<ScriptWarning>,
    /// What the script printed, stamped with the simulated time of its call.
    console: Rc<RefCell<Console>>,
    /// The simulated time of the step about to run (the prints' stamp).
    now_s: Rc<Cell<f64>>,
    /// The watched name plotted (a number or a Vector), and its last [`PLOT_SAMPLES`] calls.
    plot: Option<String>,
    plot_history: VecDeque<(f64, Vec<f64>)>,
    plot_version: u64,
}

/// Calls of `control` a plotted watched value keeps (the charts' window at 40 ms: 16 s).
pub const PLOT_SAMPLES: usize = 400;

impl Default for Scripted {
    fn default() -> Scripted {
        Scripted {
            runner: None,
            applied_text: None,
            driving: false,
            status: ScriptStatus::note(Status::Off, NONE_APPLIED),
            version: 0,
            warnings: Vec::new(),
            console: Rc::default(),
            now_s: Rc::default(),
            plot: None,
            plot_history: VecDeque::new(),
            plot_version: 0,
        }
    }
}

impl Scripted {
    /// The status line.
    pub fn status(&self) -> &ScriptStatus {
        &self.status
    }

    /// Counts status changes, so that the page redraws the status (and the editor's mark) only
    /// when it changed.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// True while the script drives the joints.
    pub fn driving(&self) -> bool {
        self.driving
    }

    /// True once a script has been applied (and not stopped or refused since).
    pub fn applied(&self) -> bool {
        self.runner.is_some()
    }

    /// The applied script's text (what a link carries), while one is applied.
    pub fn applied_text(&self) -> Option<&str> {
        self.applied_text.as_deref()
    }

    /// The applied script's warnings (none when none is applied).
    pub fn warnings(&self) -> &[ScriptWarning] {
        &self.warnings
    }

    /// What the script printed (`print`, `debug`).
    pub fn console(&self) -> std::cell::Ref<'_, Console> {
        self.console.borrow()
    }

    /// Forgets what the script printed (the console's Clear).
    pub fn clear_console(&self) {
        self.console.borrow_mut().clear();
    }

    /// What the last call watched (`watch`, `MatrixToRangeF`), while the script drives.
    pub fn watched(&self) -> &[Watch] {
        match &self.runner {
            Some(r) if self.driving => r.watched(),
            _ => &[],
        }
    }

    /// The watched Vector `name` of the last call, when the script drives and watched one of
    /// `n` values under that name (`watch("aq", aq)`: the sheet's aq shows it).
    pub fn watched_vector(&self, name: &str, n: usize) -> Option<&[f64]> {
        self.watched()
            .iter()
            .find(|w| w.name == name)
            .and_then(|w| match &w.value {
                idlab_script::WatchValue::Vector(v) if v.len() == n => Some(v.as_slice()),
                _ => None,
            })
    }

    /// Plots the watched number or Vector `name` from the next call on (None: nothing).
    pub fn set_plot(&mut self, name: Option<&str>) {
        self.plot = name.map(String::from);
        self.plot_history.clear();
        self.plot_version += 1;
    }

    /// The watched name plotted.
    pub fn plot(&self) -> Option<&str> {
        self.plot.as_deref()
    }

    /// The plotted value's calls, oldest first: (t, its numbers).
    pub fn plot_history(&self) -> impl Iterator<Item = &(f64, Vec<f64>)> {
        self.plot_history.iter()
    }

    /// Counts changes of the plot, so that the chart redraws only when there is something new.
    pub fn plot_version(&self) -> u64 {
        self.plot_version
    }

    fn set_status(&mut self, status: ScriptStatus) {
        if status != self.status {
            self.status = status;
            self.version += 1;
        }
    }

    /// A failure: the status says where, and if the script was driving, the PIDs take the arm
    /// where it is.
    fn fail(&mut self, lab: &mut Lab, status: ScriptStatus) {
        if self.driving {
            lab.hold_here();
        }
        self.driving = false;
        self.set_status(status);
    }

    /// Apply: compiles `text` once. A good script replaces the applied one (and takes the
    /// joints at once if ID is on); a refused one is no longer applied, with its line and
    /// message in the status, and the PIDs hold the arm if a script was driving.
    pub fn apply(&mut self, lab: &mut Lab, text: &str) -> Result<(), ScriptError> {
        match Script::compile(SCRIPT_NAME, text) {
            Ok(mut script) => {
                self.warnings = script.warnings();
                {
                    let mut console = self.console.borrow_mut();
                    for w in &self.warnings {
                        console.note(&format!("{SCRIPT_NAME}:{w}"));
                    }
                }
                let (console, now) = (self.console.clone(), self.now_s.clone());
                script.on_print(move |text| console.borrow_mut().print(now.get(), text));
                self.runner = Some(ScriptRunner::new(script, lab.session(), &lab.active().wn));
                self.applied_text = Some(text.to_string());
                self.driving = false;
                self.set_status(ScriptStatus::note(Status::Off, APPLIED));
                self.sync(lab);
                Ok(())
            }
            Err(e) => {
                self.runner = None;
                self.applied_text = None;
                self.warnings.clear();
                self.fail(lab, ScriptStatus::error(&e));
                Err(e)
            }
        }
    }

    /// Stop: the script is no longer applied; if it was driving, the built-in computed torque
    /// (or gravity only) takes over, as ID without a script.
    pub fn stop(&mut self, lab: &mut Lab) {
        if self.driving {
            lab.restore_controller();
        }
        self.runner = None;
        self.applied_text = None;
        self.warnings.clear();
        self.driving = false;
        self.set_status(ScriptStatus::note(Status::Off, STOPPED));
    }

    /// After anything on the sheet changed the lab (a button, a switch, a scenario, a reset):
    /// with ID on, an applied script drives the joints (from a fresh start when it takes over,
    /// at once with the new wn and reference when it already drove); otherwise it does not.
    pub fn sync(&mut self, lab: &mut Lab) {
        let id_on = lab.mode() == Mode::InverseDynamics;
        let wn = lab.active().wn;
        let Some(runner) = &mut self.runner else {
            self.driving = false;
            return;
        };
        runner.set_wn(&wn);
        if id_on && self.driving {
            runner.sample_now(lab.session());
        } else if id_on {
            runner.reset(lab.session());
            self.driving = true;
            self.set_status(ScriptStatus::note(Status::Running, RUNNING));
        } else if self.driving {
            self.driving = false;
            self.set_status(ScriptStatus::note(Status::Off, APPLIED));
        }
    }

    /// Runs `duration_s` of simulated time: through the script while it drives, else as the
    /// lab does. A script error mid-way hands the rest of the time to the PIDs holding the arm;
    /// only a diverged simulation is an `Err`.
    pub fn advance(&mut self, lab: &mut Lab, duration_s: f64) -> Result<(), SessionError> {
        let Some(runner) = self.runner.as_mut().filter(|_| self.driving) else {
            return lab.advance(duration_s);
        };
        let dt = lab.session().config().dt_s;
        let steps = (duration_s / dt).round().max(0.0) as u64;
        // The calls of one advance share a time budget (a frame's, and real time for the
        // simulated time asked): a script that would hang the page is stopped with its line,
        // and the PIDs take over.
        runner
            .script()
            .set_frame_budget(Some(advance_budget(duration_s)));
        for done in 0..steps {
            let t = lab.session().t_s();
            self.now_s.set(t);
            let calls = runner.calls();
            let failure = match runner.step(lab.session_mut()) {
                Ok(()) if runner.calls() == calls => continue,
                Ok(()) => {
                    // A call: the plotted value's numbers at its time.
                    let plotted = self
                        .plot
                        .as_deref()
                        .and_then(|name| runner.watched().iter().find(|w| w.name == name));
                    if let Some(w) = plotted {
                        if matches!(
                            w.value,
                            idlab_script::WatchValue::Number(_)
                                | idlab_script::WatchValue::Vector(_)
                        ) {
                            if self.plot_history.len() == PLOT_SAMPLES {
                                self.plot_history.pop_front();
                            }
                            self.plot_history.push_back((t, w.value.values().to_vec()));
                            self.plot_version += 1;
                        }
                    }
                    continue;
                }
                Err(RunError::Session(e)) => return Err(e),
                Err(RunError::Script(e)) => ScriptStatus::error(&e),
                Err(other) => ScriptStatus::note(Status::Error, &other.to_string()),
            };
            self.fail(lab, failure);
            return lab.advance((steps - done) as f64 * dt);
        }
        Ok(())
    }
}
