//! The ghost run ("compare with"), without the DOM: a second session of the page's plant, from
//! the main arm's state, towards the set point and wn in force, under another controller (the
//! joint PIDs, the built-in computed torque, or a second script), stepped in step with the main
//! run (the same physics steps). It is the [`Scenario`] `idlab simulate` runs for the same
//! settings ([`Ghost::scenario`]), so its metrics are simulate's.
//!
//! It restarts whenever the main run does (Reset) or changes what it runs (ID on or off, a new
//! set point, wn, orientation, plant or control period): from the main arm's state at that
//! moment (its pose and its joint speeds), on the main run's clock from then on. A ghost script that fails stops the ghost alone;
//! its message is kept and the main run goes on.

use idlab_core::lab::scenario::{
    ControllerKind, ControllerSpec, GainSet, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::lab::{Lab, Mode, PidSetting, LOG_CAPACITY};
use idlab_core::scara_ik::Elbow;
use idlab_core::sim::metrics::{metrics, metrics_since, Metrics};
use idlab_core::{Orientation, Session};
use idlab_script::{RunError, Script, ScriptRunner};

use crate::script::examples;

/// The name a ghost script goes by in its messages.
pub const GHOST_SCRIPT_NAME: &str = "ghost.rhai";

/// Who drives the ghost.
#[derive(Debug, Clone, PartialEq)]
pub enum GhostController {
    /// The joint PIDs (SimTwo's pidposition, every 10 ms).
    Pid,
    /// The built-in computed torque (the model's, wn in force).
    ComputedTorque,
    /// A control script: a shipped example's id or an uploaded file's name, and its text.
    Script {
        /// A shipped example's id or the file's name.
        name: String,
        /// The script.
        text: String,
    },
}

impl GhostController {
    /// The `#compare-with` value: `pid`, `computed-torque`, `example:<id>` or `file`.
    pub fn value(&self) -> String {
        match self {
            GhostController::Pid => String::from("pid"),
            GhostController::ComputedTorque => String::from("computed-torque"),
            GhostController::Script { name, .. } if examples::find(name, false).is_some() => {
                format!("example:{name}")
            }
            GhostController::Script { .. } => String::from("file"),
        }
    }

    /// What the metrics table's column says.
    pub fn label(&self) -> String {
        match self {
            GhostController::Pid => String::from("joint PIDs"),
            GhostController::ComputedTorque => String::from("built-in computed torque"),
            GhostController::Script { name, .. } => format!("script {name}"),
        }
    }

    /// The controller of a `#compare-with` value (`file` is the upload's, not made here).
    pub fn from_value(value: &str, hide_solution: bool) -> Option<GhostController> {
        match value {
            "pid" => Some(GhostController::Pid),
            "computed-torque" => Some(GhostController::ComputedTorque),
            other => {
                let id = other.strip_prefix("example:")?;
                let e = examples::find(id, hide_solution)?;
                Some(GhostController::Script {
                    name: e.id.to_string(),
                    text: e.text.to_string(),
                })
            }
        }
    }
}

/// What the main run runs, as far as the ghost follows it: a change restarts the ghost.
#[derive(Debug, Clone, PartialEq)]
struct Settings {
    scenario: Scenario,
    mode: Mode,
}

/// One ghost run, from its start.
#[derive(Debug)]
struct Run {
    session: Session,
    script: Option<ScriptRunner>,
    settings: Settings,
    /// The main run's clock, steps and saturated time when the ghost started.
    t0_s: f64,
    main_steps0: u64,
    main_saturated0: Vec<f64>,
    stopped: Option<String>,
}

/// The ghost: its controller (none: no ghost) and its run.
#[derive(Debug, Default)]
pub struct Ghost {
    controller: Option<GhostController>,
    run: Option<Run>,
    /// Why the ghost cannot run (a script that does not compile); shown in its table.
    error: Option<String>,
    /// Counts restarts, so that the view clears the ghost's trace.
    generation: u64,
}

/// The main run's and the ghost's metrics over the same window (the ghost's run).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(target_arch = "wasm32", derive(serde::Serialize))]
pub struct Compared {
    /// The main run's, from the ghost's start.
    pub main: Metrics,
    /// The ghost's.
    pub ghost: Metrics,
    /// Simulated time since the ghost started, s.
    pub t_s: f64,
}

impl Ghost {
    /// Who drives the ghost (none: no ghost).
    pub fn controller(&self) -> Option<&GhostController> {
        self.controller.as_ref()
    }

    /// Why the ghost cannot run or stopped (a script's `ghost.rhai:LINE:COL: what`).
    pub fn error(&self) -> Option<&str> {
        self.error
            .as_deref()
            .or_else(|| self.run.as_ref().and_then(|r| r.stopped.as_deref()))
    }

    /// Bumped at every (re)start.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The ghost's session, while it runs.
    pub fn session(&self) -> Option<&Session> {
        self.run.as_ref().map(|r| &r.session)
    }

    /// The main run's clock when the ghost started, s.
    pub fn t0_s(&self) -> Option<f64> {
        self.run.as_ref().map(|r| r.t0_s)
    }

    /// Chooses the ghost's controller (None: no ghost) and starts it from the main run's
    /// state. A script that does not compile leaves no ghost and its message in [`Ghost::error`].
    pub fn choose(&mut self, controller: Option<GhostController>, lab: &Lab) {
        self.controller = controller;
        self.restart(lab);
    }

    /// The scenario `idlab simulate` would run for the main run's settings under the ghost's
    /// controller (script runs use the scenario with `--script`), from joint values `q0`.
    pub fn scenario(lab: &Lab, kind: ControllerKind, q0: &[f64]) -> Scenario {
        let config = lab.session().config();
        Scenario {
            robot: match lab.orientation() {
                Orientation::Horizontal => RobotPreset::ScaraHorizontal,
                Orientation::Vertical => RobotPreset::ScaraVertical,
            },
            plant: lab.plant_options(),
            exact_model: false,
            controller: ControllerSpec {
                kind,
                wn: Some(lab.active().wn.to_vec()),
                gains: match lab.pid_setting() {
                    PidSetting::Simtwo => GainSet::Simtwo,
                    PidSetting::CriticallyDamped => GainSet::CriticallyDamped,
                },
                ..Default::default()
            },
            reference: ReferenceSpec::Target(lab.active().setpoint),
            elbow: Elbow::Negative,
            dt_s: config.dt_s,
            control_period_s: config.control_period_s,
            duration_s: idlab_core::lab::scenario::MAX_DURATION_S,
            q0: q0.to_vec(),
            description: None,
        }
    }

    fn settings(lab: &Lab, kind: ControllerKind) -> Settings {
        // q0 is the start, not a setting: a moving main arm does not restart the ghost.
        Settings {
            scenario: Ghost::scenario(lab, kind, &[0.0; 3]),
            mode: lab.mode(),
        }
    }

    /// Starts the ghost again from the main run's state now (Reset does this).
    pub fn restart(&mut self, lab: &Lab) {
        self.run = None;
        self.error = None;
        self.generation += 1;
        let Some(controller) = &self.controller else {
            return;
        };
        let kind = match controller {
            GhostController::Pid => ControllerKind::Pid,
            _ => ControllerKind::ComputedTorque,
        };
        let main = lab.session();
        let q0: Vec<f64> = main.q().to_vec();
        let scenario = Ghost::scenario(lab, kind, &q0);
        // From the main arm's state: its pose and its speeds (at rest after Reset; moving when
        // ID is switched or a setting changes mid-run).
        let built = scenario
            .build_with_log(LOG_CAPACITY)
            .map_err(|e| e.to_string())
            .and_then(|mut s| match s.set_joint_speeds(main.qd()) {
                Ok(()) => Ok(s),
                Err(e) => Err(e.to_string()),
            });
        let session = match built {
            Ok(s) => s,
            Err(e) => {
                self.error = Some(format!("the ghost cannot start: {e}"));
                return;
            }
        };
        let script = match controller {
            GhostController::Script { text, .. } => {
                match Script::compile(GHOST_SCRIPT_NAME, text) {
                    Ok(script) => Some(ScriptRunner::new(script, &session, &lab.active().wn)),
                    Err(e) => {
                        self.error = Some(e.to_string());
                        return;
                    }
                }
            }
            _ => None,
        };
        self.run = Some(Run {
            session,
            script,
            settings: Ghost::settings(lab, kind),
            t0_s: main.t_s(),
            main_steps0: main.steps(),
            main_saturated0: main.saturated_s().to_vec(),
            stopped: None,
        });
    }

    /// After the main run advanced (or changed): restarts the ghost if the main run's settings
    /// changed or its clock went back, else steps it to the main run's physics step.
    pub fn follow(&mut self, lab: &Lab) {
        let Some(run) = &self.run else {
            return;
        };
        let kind = run.settings.scenario.controller.kind;
        let main = lab.session();
        if Ghost::settings(lab, kind) != run.settings || main.steps() < run.main_steps0 {
            self.restart(lab);
            return;
        }
        let Some(run) = &mut self.run else {
            return;
        };
        let target = main.steps() - run.main_steps0;
        while run.stopped.is_none() && run.session.steps() < target {
            let result = match &mut run.script {
                Some(script) => script.step(&mut run.session).map_err(|e| match e {
                    RunError::Session(e) => e.to_string(),
                    other => other.to_string(),
                }),
                None => run.session.step().map_err(|e| e.to_string()),
            };
            if let Err(e) = result {
                run.stopped = Some(format!("the ghost stopped: {e}"));
            }
        }
    }

    /// The two runs' metrics over the ghost's run, while there is one.
    pub fn compared(&self, lab: &Lab) -> Option<Compared> {
        let run = self.run.as_ref()?;
        let mut main = metrics_since(lab.session(), run.t0_s - 1e-9);
        for (s, s0) in main.saturated_s.iter_mut().zip(&run.main_saturated0) {
            *s -= s0;
        }
        for t in main.settling_time_s.iter_mut().flatten() {
            *t = (*t - run.t0_s).max(0.0);
        }
        main.steps = main.steps.saturating_sub(run.main_steps0);
        Some(Compared {
            main,
            ghost: metrics(&run.session),
            t_s: run.session.t_s(),
        })
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "run_tests.rs"]
mod tests;
