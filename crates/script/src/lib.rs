//! # idlab-script
//!
//! Students' control scripts for idlab, in [Rhai](https://rhai.rs): a script defines
//! `fn control(s)`, which is called once per control period with the measured state, the
//! reference and the controller model's M, C, B, phi, and returns the joint torques (or
//! `#{ voltage: [...] }`). The contract, with a complete example, is in the book,
//! docs/scripts.md; the CLI (`idlab simulate --script`, `idlab check --script`) and the page
//! use this crate alike. It lives outside idlab-core so that the core stays `no_std`.
//!
//! - [`Script`]: compiled and checked once when applied (syntax, `fn control(s)`, every called
//!   function exists), in a sandbox: no file, network or clock access, and [`Limits`] on
//!   operations per call, call depth, string, array and map sizes, so that `loop {}` or a
//!   runaway recursion stops with a message.
//! - [`ScriptRunner`]: drives a [`idlab_core::Session`] with the script as its controller, at
//!   the built-in controllers' timing (a sample at t = 0, then every control period,
//!   zero-order hold), so that the log and the metrics are those of a built-in run.
//! - [`check`]: the lab guide's experiments graded on a script, from the sessions' own logs;
//!   [`guide`]: the guide itself (its steps, texts and checks with thresholds), from a file.
//!
//! ```
//! use idlab_core::lab::scenario::Scenario;
//! use idlab_script::{Script, ScriptRunner};
//!
//! let script = Script::compile("gravity.rhai", "fn control(s) { s.phi }").unwrap();
//! let mut session = Scenario::default().build().unwrap();
//! let mut runner = ScriptRunner::new(script, &session, &[5.0, 5.0, 5.0]);
//! runner.run_for(&mut session, 0.2).unwrap();
//! assert_eq!(session.log().len(), 5); // t = 0, 0.04, ..., 0.16
//! ```

mod api;
pub mod budget;
mod calls;
pub mod check;
mod error;
pub mod guide;
pub mod linalg;
mod runner;
mod script;
mod state;

pub use api::watch::{watch_columns, Watch, WatchRow, WatchValue};
pub use error::{Exceeded, Failure, ScriptError, ScriptWarning};
pub use linalg::{Matrix, Vector};
pub use runner::{is_vertical, RunError, ScriptRunner};
pub use script::{Script, CONTROL_FN};
pub use state::{StateInput, STATE_FIELDS};

/// What a script may use: per call of `control` (Rhai's operations, call depth and sizes, and
/// the budget's flops and bytes), per run (compute) and per submission (wall-clock time). A
/// call past a limit stops the run with a message that names it; `docs/limits.md` lists them
/// all with their defaults and hard maxima ([`Limits::MAX`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Limits {
    /// Operations per call (Rhai counts each expression, statement and loop turn).
    pub operations: u64,
    /// Depth of nested function calls.
    pub call_depth: usize,
    /// Depth of nested expressions (parse time).
    pub expression_depth: usize,
    /// Characters in a string.
    pub string_size: usize,
    /// Elements in an array.
    pub array_size: usize,
    /// Entries in a map.
    pub map_size: usize,
    /// Floating-point operations of Vector and Matrix arithmetic per call (an n x n product
    /// counts n^3, a copy of n numbers n).
    pub flops: u64,
    /// Compute per run: every call's operations and flops added up.
    pub work_per_run: u64,
    /// Bytes of Vectors and Matrices made or copied in one call.
    pub bytes_per_call: u64,
    /// Bytes `s.memory` may hold, everything in it counted.
    pub memory_bytes: u64,
    /// Wall-clock time the calls of one compiled script may take in all (every run of it and
    /// its clones: a submission), ms.
    pub wall_ms: u64,
}

impl Default for Limits {
    /// 200 000 operations per call (the computed-torque script takes about 100), 16 nested
    /// calls, expressions 64 deep, 10 000 characters in a string or elements in an array,
    /// 1 000 entries in a map; 10 million flops and 64 MiB of Vectors and Matrices per call,
    /// 10^9 operations and flops per run, 16 MiB in `s.memory`, 60 s of calls per submission.
    fn default() -> Limits {
        Limits {
            operations: 200_000,
            call_depth: 16,
            expression_depth: 64,
            string_size: 10_000,
            array_size: 10_000,
            map_size: 1_000,
            flops: 10_000_000,
            work_per_run: 1_000_000_000,
            bytes_per_call: 64 << 20,
            memory_bytes: 16 << 20,
            wall_ms: 60_000,
        }
    }
}

impl Limits {
    /// The hard maxima: what a guide file may raise the budget's limits to, no more.
    pub const MAX: Limits = Limits {
        operations: 10_000_000,
        call_depth: 64,
        expression_depth: 128,
        string_size: 1_000_000,
        array_size: 1_000_000,
        map_size: 100_000,
        flops: 1_000_000_000,
        work_per_run: 100_000_000_000,
        bytes_per_call: 1 << 30,
        memory_bytes: 256 << 20,
        wall_ms: 600_000,
    };
}
