//! What the script prints (`print`, `debug`) on the page, without the DOM: each line stamped
//! with the simulated time of its call, at most [`LINES_PER_CALL`] a call (then one line says
//! the rest of that call was left out) and the last [`KEPT_LINES`] kept, so that a print every
//! millisecond costs a bounded amount of memory and of drawing. The panel draws it in
//! `#script-console` ([`crate::script::panel`]).

use std::collections::VecDeque;

/// Lines kept (the oldest go first).
pub const KEPT_LINES: usize = 500;
/// Lines shown of one call of `control`; the rest of that call's are counted, not kept.
pub const LINES_PER_CALL: usize = 5;
/// Characters kept of one line (a longer one is cut, with `...`).
pub const LINE_CHARS: usize = 300;

/// The console's lines.
#[derive(Debug, Default)]
pub struct Console {
    lines: VecDeque<String>,
    /// The time of the call printing now, s (a new time is a new call).
    call_t_s: Option<f64>,
    /// Lines this call has printed.
    this_call: usize,
    /// Counts changes, so that the panel redraws only when there is something new.
    version: u64,
}

impl Console {
    /// A line printed by the call at `t_s`.
    pub fn print(&mut self, t_s: f64, text: &str) {
        if self.call_t_s != Some(t_s) {
            self.call_t_s = Some(t_s);
            self.this_call = 0;
        }
        self.this_call += 1;
        if self.this_call > LINES_PER_CALL + 1 {
            return;
        }
        let line = if self.this_call == LINES_PER_CALL + 1 {
            format!(
                "t = {t_s:.3} s  (the rest of this call's lines are left out: at most \
                 {LINES_PER_CALL} a call)"
            )
        } else {
            let mut cut: String = text.chars().take(LINE_CHARS).collect();
            if cut.len() < text.len() {
                cut.push_str("...");
            }
            format!("t = {t_s:.3} s  {}", cut.replace(['\n', '\r'], " "))
        };
        self.push(line);
    }

    /// A line of the page's own (a warning when the script is applied), unstamped.
    pub fn note(&mut self, text: &str) {
        self.push(text.to_string());
    }

    fn push(&mut self, line: String) {
        if self.lines.len() == KEPT_LINES {
            self.lines.pop_front();
        }
        self.lines.push_back(line);
        self.version += 1;
    }

    /// Forgets every line (the Clear button).
    pub fn clear(&mut self) {
        self.lines.clear();
        self.call_t_s = None;
        self.version += 1;
    }

    /// The lines, oldest first.
    pub fn lines(&self) -> impl Iterator<Item = &str> {
        self.lines.iter().map(String::as_str)
    }

    /// The lines as one text, a line each.
    pub fn text(&self) -> String {
        self.lines().collect::<Vec<_>>().join("\n")
    }

    /// Changes so far.
    pub fn version(&self) -> u64 {
        self.version
    }
}
