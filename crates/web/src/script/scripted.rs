//! The student's control script on the page, without the DOM (the "Control script" panel's
//! logic, tested natively): Apply compiles the editor's text once; once applied, the sheet's ID
//! button switches between the joint PIDs and the script (as ID did in SimTwo), and Stop
//! un-applies it, so that ID runs the built-in computed torque again (the reference, one click
//! away).
//!
//! A script that fails, when applied or during the run, never stops the simulation: its line
//! and message go to the status ([`ScriptStatus`]), the joint PIDs hold the arm where it is
//! ([`Lab::hold_here`]) and the clock runs on. The text is the editor's and is never touched.

use idlab_core::lab::{Lab, Mode};
use idlab_core::SessionError;
use idlab_script::{RunError, Script, ScriptError, ScriptRunner};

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
}

impl Default for Scripted {
    fn default() -> Scripted {
        Scripted {
            runner: None,
            applied_text: None,
            driving: false,
            status: ScriptStatus::note(Status::Off, NONE_APPLIED),
            version: 0,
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
            Ok(script) => {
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
        for done in 0..steps {
            let failure = match runner.step(lab.session_mut()) {
                Ok(()) => continue,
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
