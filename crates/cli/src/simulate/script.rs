//! `idlab simulate --script FILE`: the student's script as the controller of the run the other
//! flags describe.

use idlab_core::lab::scenario::{Scenario, DEFAULT_WN};
use idlab_core::Session;
use idlab_script::{RunError, Script, ScriptRunner, WatchRow};

use crate::InputError;

/// Most lines of a script's `print` and `debug` written per run (then one line says the rest
/// was dropped).
pub const MAX_PRINT_LINES: usize = 1000;
/// Most bytes of a script's `print` and `debug` written per run, its `FILE: ` prefixes and
/// newlines included.
pub const MAX_PRINT_BYTES: usize = 100_000;

/// A character that must not reach the terminal raw: a control character (ESC, a newline, a
/// carriage return) or one that reorders or hides text (bidirectional overrides, zero widths).
fn hidden(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

/// `text` with every [`hidden`] character escaped as Rust writes it (`\u{1b}`, `\n`), so that
/// a print is one line that cannot clear the terminal or fake another line.
pub(crate) fn escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if hidden(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Where a script's prints go: stderr, `FILE: text` one line each, escaped, at most
/// [`MAX_PRINT_LINES`] lines and [`MAX_PRINT_BYTES`] bytes per run. A closed stderr drops them
/// (never an abort: the run and its JSON go on).
struct PrintSink {
    prefix: String,
    lines: std::cell::Cell<usize>,
    bytes: std::cell::Cell<usize>,
    /// Set once the cap is reached or stderr is gone.
    done: std::cell::Cell<bool>,
}

impl PrintSink {
    fn new(file: &str) -> PrintSink {
        PrintSink {
            prefix: format!("{}: ", escaped(file)),
            lines: std::cell::Cell::new(0),
            bytes: std::cell::Cell::new(0),
            done: std::cell::Cell::new(false),
        }
    }

    fn print(&self, text: &str) {
        if self.done.get() {
            return;
        }
        let room = MAX_PRINT_BYTES.saturating_sub(self.bytes.get());
        // Escaping only lengthens: a text already past the room is not escaped at all.
        let line = (self.prefix.len() + text.len() < room)
            .then(|| format!("{}{}\n", self.prefix, escaped(text)))
            .filter(|line| line.len() <= room && self.lines.get() < MAX_PRINT_LINES);
        let Some(line) = line else {
            self.done.set(true);
            self.write(&format!(
                "idlab: script output truncated after {} lines ({} bytes): at most \
                 {MAX_PRINT_LINES} lines and {MAX_PRINT_BYTES} bytes of print and debug per run\n",
                self.lines.get(),
                self.bytes.get()
            ));
            return;
        };
        if self.write(&line) {
            self.lines.set(self.lines.get() + 1);
            self.bytes.set(self.bytes.get() + line.len());
        } else {
            self.done.set(true);
        }
    }

    /// Writes `text` on stderr: false if stderr is gone.
    fn write(&self, text: &str) -> bool {
        use std::io::Write;
        std::io::stderr().lock().write_all(text.as_bytes()).is_ok()
    }
}

/// The script in `file`, compiled and checked before the run (an error is exit status 2, the
/// message `FILE:LINE:COL: what`). What the script prints goes to stderr, one line each, capped
/// and escaped (see [`PrintSink`]).
pub(crate) fn load(file: &str) -> Result<Script, InputError> {
    let text = crate::args::read_file("--script", file)?;
    let mut script = Script::compile(file, &text).map_err(|e| InputError(e.to_string()))?;
    let sink = PrintSink::new(file);
    script.on_print(move |text| sink.print(text));
    Ok(script)
}

/// Runs the scenario's length with the script as the controller (wn from the scenario's
/// controller, as the sheet's): the run's error, if it stopped, and each call's watched values
/// when `watch` asks for them (for the CSV log).
pub(crate) fn run(
    script: Script,
    s: &Scenario,
    session: &mut Session,
    watch: bool,
) -> (Option<String>, Vec<WatchRow>) {
    let wn = s
        .controller
        .wn
        .clone()
        .unwrap_or_else(|| vec![DEFAULT_WN; session.model().dof()]);
    let mut runner = ScriptRunner::new(script, session, &wn);
    runner.record_watches(watch);
    let error = match runner.run_for(session, s.duration_s) {
        Ok(()) => None,
        Err(RunError::Session(e)) => Some(e.to_string()),
        Err(e) => Some(e.to_string()),
    };
    (error, runner.watch_log().to_vec())
}
