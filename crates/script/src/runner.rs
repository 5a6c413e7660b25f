//! A script driving a session: at each control sample the script's command becomes the
//! session's held manual command, so the session samples, holds and logs it exactly as it does
//! for its built-in controllers.

use idlab_core::control::{Command, CommandKind, Controller, Manual};
use idlab_core::reference::{Reference, ReferenceSample};
use idlab_core::scara_ik::Elbow;
use idlab_core::{all_terms, Robot, Session, SessionError, Workspace};
use rhai::Map;

use crate::api::memory::Memory;
use crate::api::watch::{Watch, WatchRow};

use crate::error::{Failure, ScriptError};
use crate::script::{line_col, Script};
use crate::state::{command, state_map, StateInput};

/// The session's own tolerance on "a sample is due" (`t + 1e-9 >= next sample`), mirrored so
/// that the script is called at exactly the steps the session samples at.
const SAMPLE_TOLERANCE_S: f64 = 1e-9;

/// Why a scripted run stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The script failed at a call.
    #[error(transparent)]
    Script(#[from] ScriptError),
    /// The simulation stopped (diverged).
    #[error(transparent)]
    Session(#[from] SessionError),
}

/// Runs a [`Script`] as a session's controller: call [`ScriptRunner::step`] instead of
/// [`Session::step`].
///
/// At t = 0 and then every `config().control_period_s` (the built-in controllers' timing),
/// it samples the reference at the measured time, computes the controller model's M, C, B, phi
/// at the measured state, calls `control(s)` and sets the result as a held
/// [`Manual`] command; the session's next step samples it (the log gets its row, with the same
/// look-ahead of u, V, I as for any controller) and holds it until the next period.
#[derive(Debug)]
pub struct ScriptRunner {
    script: Script,
    wn: Vec<f64>,
    memory: Memory,
    model_ws: Workspace,
    reference_ws: Workspace,
    sample: ReferenceSample,
    next_sample_s: f64,
    last_t_s: f64,
    calls: u64,
    error: Option<ScriptError>,
    /// Every call's inputs and command, when asked for ([`ScriptRunner::record_calls`]).
    records: Option<Vec<CallRecord>>,
    /// What the last call watched.
    watched: Vec<Watch>,
    /// Every call's watches, when asked for ([`ScriptRunner::record_watches`]).
    watch_log: Option<Vec<WatchRow>>,
}

/// One call of `control` as the grader reads it back: what the script was given and what it
/// returned.
#[derive(Debug, Clone, PartialEq)]
pub struct CallRecord {
    /// Time of the call, s.
    pub t_s: f64,
    /// Measured q.
    pub q: Vec<f64>,
    /// Measured qd.
    pub qd: Vec<f64>,
    /// The reference: q_d, qd_d, qdd_d.
    pub reference: [Vec<f64>; 3],
    /// `s.wn`.
    pub wn: Vec<f64>,
    /// Torque or voltage.
    pub kind: CommandKind,
    /// The command's values, one per joint.
    pub values: Vec<f64>,
}

/// True when gravity lies in the arm's plane (the vertical SCARA, SimTwo's RotUp 90 deg).
pub fn is_vertical(model: &Robot) -> bool {
    let g = model.gravity();
    g.y.abs() > g.z.abs()
}

fn elbow_of(reference: &Reference) -> Elbow {
    match reference {
        Reference::Task { elbow, .. } => *elbow,
        _ => Elbow::default(),
    }
}

impl ScriptRunner {
    /// A runner for `session` from its current time; `wn` is what the script sees as `s.wn`
    /// (the sheet's natural frequencies).
    pub fn new(script: Script, session: &Session, wn: &[f64]) -> ScriptRunner {
        let model = session.model();
        script.ctx.borrow_mut().bind(model);
        let memory = Memory::new(script.limits().map_size, script.limits().memory_bytes);
        script.meter.reset_run();
        ScriptRunner {
            model_ws: Workspace::new(model),
            reference_ws: Workspace::new(model),
            sample: ReferenceSample::new(model.dof()),
            script,
            wn: wn.to_vec(),
            memory,
            next_sample_s: session.t_s(),
            last_t_s: session.t_s(),
            calls: 0,
            error: None,
            records: None,
            watched: Vec::new(),
            watch_log: None,
        }
    }

    /// The script.
    pub fn script(&self) -> &Script {
        &self.script
    }

    /// Calls of `control` so far.
    pub fn calls(&self) -> u64 {
        self.calls
    }

    /// The error that stopped the script, if any.
    pub fn error(&self) -> Option<&ScriptError> {
        self.error.as_ref()
    }

    /// What the script keeps in `s.memory`.
    pub fn memory(&self) -> Map {
        self.memory.snapshot()
    }

    /// Keeps (or stops keeping) every call's inputs and command, for the grader's diagnosis.
    pub fn record_calls(&mut self, on: bool) {
        self.records = on.then(Vec::new);
    }

    /// The calls kept since [`ScriptRunner::record_calls`].
    pub fn records(&self) -> &[CallRecord] {
        self.records.as_deref().unwrap_or(&[])
    }

    /// The calls kept so far, taken out (recording goes on if it was on).
    pub fn take_records(&mut self) -> Vec<CallRecord> {
        self.records
            .as_mut()
            .map(core::mem::take)
            .unwrap_or_default()
    }

    /// What the last call of `control` watched (`watch(name, value)`, `MatrixToRangeF`), in
    /// the order of its first watch of each name; a call that failed keeps what it watched
    /// before the failure.
    pub fn watched(&self) -> &[Watch] {
        &self.watched
    }

    /// Keeps (or stops keeping) every call's watches, with its time, for a log.
    pub fn record_watches(&mut self, on: bool) {
        self.watch_log = on.then(Vec::new);
    }

    /// The calls' watches kept since [`ScriptRunner::record_watches`], one row per call.
    pub fn watch_log(&self) -> &[WatchRow] {
        self.watch_log.as_deref().unwrap_or(&[])
    }

    /// Changes `s.wn`.
    pub fn set_wn(&mut self, wn: &[f64]) {
        self.wn = wn.to_vec();
    }

    /// A call of `control` at the next step, whatever the period (after the front end changed
    /// the session's controller or reference under the script); `s.memory` is kept.
    pub fn sample_now(&mut self, session: &Session) {
        self.next_sample_s = session.t_s();
        self.last_t_s = session.t_s();
    }

    /// Starts over at the session's time: empty memory, the error cleared, a call at the next
    /// step.
    pub fn reset(&mut self, session: &Session) {
        self.memory = Memory::new(
            self.script.limits().map_size,
            self.script.limits().memory_bytes,
        );
        self.script.meter.reset_run();
        self.sample = ReferenceSample::new(session.model().dof());
        self.next_sample_s = session.t_s();
        self.last_t_s = session.t_s();
        self.error = None;
        self.watched.clear();
        self.script.ctx.borrow_mut().watches.reset();
    }

    /// One physics step of `session`, calling the script first when a control sample is due.
    /// After an error the runner stays stopped (until [`ScriptRunner::reset`]) and returns it
    /// again.
    pub fn step(&mut self, session: &mut Session) -> Result<(), RunError> {
        if let Some(e) = &self.error {
            return Err(e.clone().into());
        }
        let t = session.t_s();
        if t < self.last_t_s {
            // The session was reset under us: start over with it.
            self.reset(session);
        }
        self.last_t_s = t;
        if let Some(e) = session.error() {
            return Err(e.clone().into());
        }
        if t + SAMPLE_TOLERANCE_S >= self.next_sample_s {
            match self.command(session) {
                Ok(c) => {
                    session.set_controller(Controller::Manual(Manual::hold(c.kind, &c.values)))
                }
                Err(e) => {
                    self.error = Some(e.clone());
                    return Err(e.into());
                }
            }
            // As the session computes it after set_controller: its next sample is t + period.
            self.next_sample_s = t + session.config().control_period_s;
        }
        session.step().map_err(RunError::from)
    }

    /// Runs for `duration_s` of simulated time (a whole number of physics steps, as
    /// [`Session::run_for`]).
    pub fn run_for(&mut self, session: &mut Session, duration_s: f64) -> Result<(), RunError> {
        let steps = (duration_s / session.config().dt_s).round() as u64;
        for _ in 0..steps {
            self.step(session)?;
        }
        Ok(())
    }

    /// One call of `control` at the session's current state: the command it returns (what
    /// [`ScriptRunner::step`] holds for the next period; the page can show it without
    /// stepping). The call counts in [`ScriptRunner::calls`] and may change `s.memory`.
    pub fn command(&mut self, session: &Session) -> Result<Command, ScriptError> {
        let model = session.model();
        if self.model_ws.dof() != model.dof() {
            self.model_ws = Workspace::new(model);
            self.reference_ws = Workspace::new(model);
            self.sample = ReferenceSample::new(model.dof());
        }
        {
            let mut ctx = self.script.ctx.borrow_mut();
            ctx.bind(model);
            ctx.elbow = elbow_of(session.reference());
        }
        let t = session.t_s();
        session
            .reference()
            .sample(model, &mut self.reference_ws, t, &mut self.sample);
        all_terms(model, &mut self.model_ws, session.q(), session.qd());
        let input = StateInput {
            t_s: t,
            dt_s: session.config().control_period_s,
            q: session.q(),
            qd: session.qd(),
            reference: &self.sample,
            wn: &self.wn,
            vertical: is_vertical(model),
            model: &self.model_ws,
        };
        {
            let mut ctx = self.script.ctx.borrow_mut();
            ctx.watches.begin_call();
            ctx.sheet.fill(model, &input);
        }
        // What the call changes in the memory can be undone, for a replay of a call that
        // fails (`before.rollback()` gives the memory as it was; nothing is copied).
        let before = self.memory.begin();
        let s = state_map(&input, &self.memory);
        self.calls += 1;
        let fail = |position, failure| {
            let (line, col) = line_col(position);
            ScriptError::Run {
                file: self.script.name().to_string(),
                line,
                col,
                t_s: t,
                failure,
            }
        };
        let result = self
            .script
            .call_control(s, || state_map(&input, before.rollback()));
        self.watched = self.script.ctx.borrow_mut().watches.take();
        if let Some(log) = &mut self.watch_log {
            log.push(WatchRow {
                t_s: t,
                watches: self.watched.clone(),
            });
        }
        let result = result.map_err(|(p, failure)| fail(p, failure))?;
        let (kind, values) = command(result, model.dof()).map_err(|failure| {
            // A NaN or infinity: the division that made it, if one did.
            if let Failure::NotFinite { joint, value } = failure {
                if let Some((position, division)) = self
                    .script
                    .non_finite_division(state_map(&input, before.rollback()))
                {
                    let failure = Failure::NotFiniteFromDivision {
                        joint,
                        value,
                        division,
                    };
                    return fail(position, failure);
                }
            }
            let position = self
                .script
                .result_position(state_map(&input, before.rollback()));
            fail(position, failure)
        })?;
        if let Some(records) = &mut self.records {
            records.push(CallRecord {
                t_s: t,
                q: input.q.to_vec(),
                qd: input.qd.to_vec(),
                reference: [
                    self.sample.q.clone(),
                    self.sample.qd.clone(),
                    self.sample.qdd.clone(),
                ],
                wn: self.wn.clone(),
                kind,
                values: values.clone(),
            });
        }
        Ok(Command { kind, values })
    }
}
