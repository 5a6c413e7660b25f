//! What can go wrong with a script: before the run (it does not compile, has no `fn control`,
//! calls a function that does not exist) or during it (one call of `control` fails).

use core::fmt;

/// Why a script was refused or stopped. Every message starts with `FILE:LINE:COL:`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScriptError {
    /// The text does not parse (or uses a variable it never declared).
    #[error("{file}:{line}:{col}: {message}")]
    Syntax {
        /// The script's name (its file).
        file: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// What the parser says.
        message: String,
    },
    /// No `fn control(s)` with one parameter.
    #[error("{file}:{line}:{col}: {message}")]
    NoControl {
        /// The script's name.
        file: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// What is missing.
        message: String,
    },
    /// A call to a function that neither the script nor the lab defines (found before the run).
    #[error("{file}:{line}:{col}: {message}")]
    UnknownFunction {
        /// The script's name.
        file: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// The function's name.
        name: String,
        /// Which function, and what exists under that name.
        message: String,
    },
    /// A read of a field that the state `s` does not hold, in `fn control(s)` (found before
    /// the run).
    #[error("{file}:{line}:{col}: {message}")]
    UnknownField {
        /// The script's name.
        file: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// The field's name.
        name: String,
        /// The fields `s` holds, and the closest one.
        message: String,
    },
    /// The script's top-level statements failed when it was applied (before the run).
    #[error("{file}:{line}:{col}: {message}")]
    Load {
        /// The script's name.
        file: String,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// What failed.
        message: String,
    },
    /// One call of `control` failed; the run stops at that call.
    #[error("{file}:{line}:{col}: at t = {t_s:.3} s, control(s): {failure}")]
    Run {
        /// The script's name.
        file: String,
        /// Line, 1-based (for a bad result: the line of control's last statement).
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// Simulated time of the call, s.
        t_s: f64,
        /// What went wrong.
        failure: Failure,
    },
}

impl ScriptError {
    /// True for the errors found before the run (the CLI exits 2 for them, 1 for a run error).
    pub fn is_before_run(&self) -> bool {
        !matches!(self, ScriptError::Run { .. })
    }

    /// (line, col) of the error.
    pub fn position(&self) -> (usize, usize) {
        match self {
            ScriptError::Syntax { line, col, .. }
            | ScriptError::NoControl { line, col, .. }
            | ScriptError::UnknownFunction { line, col, .. }
            | ScriptError::UnknownField { line, col, .. }
            | ScriptError::Load { line, col, .. }
            | ScriptError::Run { line, col, .. } => (*line, *col),
        }
    }
}

/// What compiles and runs but is most likely a mistake (`7/10` is 0 in integer arithmetic),
/// found when the script is compiled: [`crate::Script::warnings`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptWarning {
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based.
    pub col: usize,
    /// What is wrong and what to write instead.
    pub message: String,
}

/// `LINE:COL: warning: MESSAGE` (the caller puts the file's name before it).
impl fmt::Display for ScriptWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: warning: {}", self.line, self.col, self.message)
    }
}

/// What went wrong in one call of `control`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Failure {
    /// The script ran past its operation limit in one call (an endless loop?).
    TooManyOperations {
        /// The limit.
        limit: u64,
    },
    /// Functions called each other deeper than the limit (a runaway recursion?).
    TooDeep {
        /// The limit.
        limit: usize,
    },
    /// A string, array or map grew past its limit.
    TooLarge(String),
    /// The script's budget of compute, memory or time ran out.
    OverBudget(Exceeded),
    /// An error the script raised or ran into (a type error, a size mismatch, ...).
    Error(String),
    /// The result is not a command.
    NotACommand(String),
    /// The command has the wrong number of values.
    WrongLength {
        /// One per joint.
        expected: usize,
        /// What the script returned.
        got: usize,
    },
    /// A value of the command is NaN or infinite, and a division made a non-finite number from
    /// finite ones at the error's position.
    NotFiniteFromDivision {
        /// Joint, 1-based.
        joint: usize,
        /// The value.
        value: f64,
        /// The division: `2 / 0 = inf`.
        division: String,
    },
    /// A value of the command is NaN or infinite.
    NotFinite {
        /// Joint, 1-based.
        joint: usize,
        /// The value.
        value: f64,
    },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::TooManyOperations { limit } => write!(
                f,
                "stopped after {limit} operations in one call (an endless loop?)"
            ),
            Failure::TooDeep { limit } => write!(
                f,
                "stopped: functions called {limit} levels deep (a runaway recursion?)"
            ),
            Failure::TooLarge(what) => write!(f, "stopped: {what} grew past its limit"),
            Failure::OverBudget(what) => write!(f, "stopped: {what}"),
            Failure::Error(message) => f.write_str(message),
            Failure::NotACommand(what) => write!(
                f,
                "returned {what}; it must return a Vector or an array of joint torques, or \
                 #{{ voltage: [...] }}"
            ),
            Failure::WrongLength { expected, got } => {
                write!(f, "returned {got} values; the robot has {expected} joints")
            }
            Failure::NotFiniteFromDivision {
                joint,
                value,
                division,
            } => write!(
                f,
                "the command of joint {joint} is {value}; this division made the first \
                 non-finite number: {division}"
            ),
            Failure::NotFinite { joint, value } => {
                write!(f, "the command of joint {joint} is {value}")
            }
        }
    }
}

/// Which of the budget's limits ran out ([`crate::Limits`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Exceeded {
    /// Floating-point operations of Vector and Matrix arithmetic in one call.
    FlopsPerCall {
        /// The limit.
        limit: u64,
    },
    /// Operations and flops over the whole run.
    WorkPerRun {
        /// The limit.
        limit: u64,
    },
    /// Bytes of values made or copied in one call (with the command line's heap count: held
    /// beyond what the process held when the call started).
    BytesPerCall {
        /// The limit.
        limit: u64,
    },
    /// Bytes `s.memory` would hold.
    MemoryBytes {
        /// The limit.
        limit: u64,
    },
    /// Wall-clock time of the script's calls over the submission.
    Wall {
        /// The limit, ms.
        limit_ms: u64,
    },
    /// The front end's time budget (the page's frame) ran out during a call.
    Frame,
}

impl fmt::Display for Exceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Exceeded::FlopsPerCall { limit } => write!(
                f,
                "more than {limit} flops of Vector and Matrix arithmetic in one call, the flops \
                 limit (an n x n matrix product counts n^3)"
            ),
            Exceeded::WorkPerRun { limit } => write!(
                f,
                "more than {limit} operations and flops over the run, the run's compute limit"
            ),
            Exceeded::BytesPerCall { limit } => write!(
                f,
                "more than {} of values made in one call, the memory limit per call",
                bytes(*limit)
            ),
            Exceeded::MemoryBytes { limit } => write!(
                f,
                "s.memory would hold more than {}, its memory limit",
                bytes(*limit)
            ),
            Exceeded::Wall { limit_ms } => write!(
                f,
                "the script's calls took {} s of wall-clock time, the time limit (a loop too \
                 slow?)",
                *limit_ms as f64 / 1e3
            ),
            Exceeded::Frame => f.write_str(
                "the call took longer than the page's frame allows (a loop too slow for the \
                 page?)",
            ),
        }
    }
}

/// A size in bytes, in the largest binary unit that keeps it whole or readable.
pub(crate) fn bytes(n: u64) -> String {
    const MIB: u64 = 1 << 20;
    const KIB: u64 = 1 << 10;
    if n >= MIB && n % MIB == 0 {
        format!("{} MiB", n / MIB)
    } else if n >= KIB && n % KIB == 0 {
        format!("{} KiB", n / KIB)
    } else {
        format!("{n} bytes")
    }
}
