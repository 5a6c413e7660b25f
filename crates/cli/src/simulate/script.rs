//! `idlab simulate --script FILE`: the student's script as the controller of the run the other
//! flags describe.

use idlab_core::lab::scenario::{Scenario, DEFAULT_WN};
use idlab_core::Session;
use idlab_script::{RunError, Script, ScriptRunner};

use crate::InputError;

/// The script in `file`, compiled and checked before the run (an error is exit status 2, the
/// message `FILE:LINE:COL: what`). What the script prints goes to stderr, one line each.
pub(crate) fn load(file: &str) -> Result<Script, InputError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError(format!("--script {file}: cannot read the file: {e}")))?;
    let mut script = Script::compile(file, &text).map_err(|e| InputError(e.to_string()))?;
    let name = file.to_string();
    script.on_print(move |line| eprintln!("{name}: {line}"));
    Ok(script)
}

/// Runs the scenario's length with the script as the controller (wn from the scenario's
/// controller, as the sheet's): the run's error, if it stopped.
pub(crate) fn run(script: Script, s: &Scenario, session: &mut Session) -> Option<String> {
    let wn = s
        .controller
        .wn
        .clone()
        .unwrap_or_else(|| vec![DEFAULT_WN; session.model().dof()]);
    let mut runner = ScriptRunner::new(script, session, &wn);
    match runner.run_for(session, s.duration_s) {
        Ok(()) => None,
        Err(RunError::Session(e)) => Some(e.to_string()),
        Err(e) => Some(e.to_string()),
    }
}
