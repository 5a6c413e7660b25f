//! The budget that counts a script's real work, beside Rhai's own limits (which see one
//! operation in `a * b` however large the matrices, and nothing inside a `Vector`, a `Matrix`
//! or a closure's curried values):
//!
//! - compute: every Vector and Matrix operation charges its floating-point operations (an
//!   n x n product n^3, a copy n), per call ([`crate::Limits::flops`]) and, with Rhai's
//!   operations, per run ([`crate::Limits::work_per_run`]);
//! - memory: every Vector and Matrix made or copied in a call charges its bytes
//!   ([`crate::Limits::bytes_per_call`], which bounds what a call can hold), and `s.memory`,
//!   which outlives the call, is measured whole ([`held_bytes`], [`crate::Limits::memory_bytes`]);
//! - time: the calls of one compiled script (a submission: every run of its clones) may take
//!   [`crate::Limits::wall_ms`] of wall-clock time in all, the last line of defence; the page
//!   adds a time budget per frame ([`crate::Script::set_frame_budget`]).
//!
//! The meter of the call under way is reached through a thread-local, so that the linear
//! algebra (and `Clone` of its values, which Rhai calls to pass arguments) charges it without
//! a handle; outside a call nothing is charged. Rhai's progress callback, called at every
//! operation, stops the script at the first operation after a charge went over.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::sync::OnceLock;

use rhai::{Dynamic, FnPtr, Map};
/// The budget's clock: std::time natively, the browser's clock in wasm (for
/// [`crate::Script::set_frame_budget`]).
pub use web_time::{Duration, Instant};

use crate::error::Exceeded;
use crate::linalg::{Matrix, Vector};
use crate::Limits;

/// The wall clock is read every this many operations (a read costs about as much as 20 of
/// them).
const CLOCK_EVERY: u32 = 256;

/// A replay (which finds the line of a call stopped by a limit) may take ten times the call
/// it replays (it is stepped, so slower), within these bounds.
const REPLAY_WALL: (Duration, Duration) = (Duration::from_millis(20), Duration::from_secs(2));

/// The bytes the process holds, when the program counts its allocations
/// ([`set_heap_probe`]).
static HEAP: OnceLock<fn() -> usize> = OnceLock::new();

/// Gives the budget the bytes the process holds (a counting global allocator's count): then a
/// call whose values, of any kind (Rhai's arrays and strings as well as Vectors and Matrices),
/// hold more than [`crate::Limits::bytes_per_call`] more than when it started is stopped at
/// its next operation. The command line sets it; without it the budget counts what Vectors
/// and Matrices make.
pub fn set_heap_probe(probe: fn() -> usize) {
    let _ = HEAP.set(probe);
}

thread_local! {
    static CURRENT: RefCell<Option<Rc<Meter>>> = const { RefCell::new(None) };
    static COPIES: Cell<u64> = const { Cell::new(0) };
}

/// What one script has spent: this call, this run, and its submission's wall-clock time.
#[derive(Debug)]
pub(crate) struct Meter {
    flops_limit: u64,
    work_limit: u64,
    bytes_limit: u64,
    wall_limit: Duration,
    /// Rhai's operations in the call under way (its progress count).
    call_ops: Cell<u64>,
    call_flops: Cell<u64>,
    call_bytes: Cell<u64>,
    /// Operations and flops of the run's finished calls.
    run_work: Cell<u64>,
    /// `run_work` when the call under way (or the last one) started.
    run_work_at_call: Cell<u64>,
    /// Wall-clock time spent in calls, shared by every clone of the script.
    wall: Rc<Cell<Duration>>,
    /// When the call under way must end (its share of the wall budget, or the frame's
    /// deadline if sooner).
    call_deadline: Cell<Option<Instant>>,
    call_started: Cell<Option<Instant>>,
    /// The process's bytes when the call started (with a heap probe).
    heap_base: Cell<usize>,
    /// How long the last call took.
    last_call: Cell<Duration>,
    /// The time the calls may take until the front end sets it again (the page's frame).
    frame_budget: Cell<Option<Duration>>,
    /// What the calls took since.
    frame_spent: Cell<Duration>,
    ticks: Cell<u32>,
    exceeded: Cell<Option<Exceeded>>,
    /// The call's operation count when a limit went over.
    stopped_at: Cell<u64>,
    /// A replay stops at this operation, where the call it replays was stopped (a stop by
    /// the clock is found at the same line, however fast the replay runs).
    stop_at: Cell<Option<u64>>,
}

impl Meter {
    /// A meter for a newly compiled script.
    pub(crate) fn new(limits: &Limits) -> Meter {
        Meter::with_wall(limits, Rc::default())
    }

    /// A meter sharing `wall` (the submission's clock) with others.
    pub(crate) fn with_wall(limits: &Limits, wall: Rc<Cell<Duration>>) -> Meter {
        Meter {
            flops_limit: limits.flops,
            work_limit: limits.work_per_run,
            bytes_limit: limits.bytes_per_call,
            wall_limit: Duration::from_millis(limits.wall_ms),
            call_ops: Cell::new(0),
            call_flops: Cell::new(0),
            call_bytes: Cell::new(0),
            run_work: Cell::new(0),
            run_work_at_call: Cell::new(0),
            wall,
            call_deadline: Cell::new(None),
            call_started: Cell::new(None),
            heap_base: Cell::new(0),
            last_call: Cell::new(Duration::ZERO),
            frame_budget: Cell::new(None),
            frame_spent: Cell::new(Duration::ZERO),
            ticks: Cell::new(0),
            exceeded: Cell::new(None),
            stopped_at: Cell::new(0),
            stop_at: Cell::new(None),
        }
    }

    /// The submission's clock, for a clone of the script.
    pub(crate) fn wall(&self) -> Rc<Cell<Duration>> {
        self.wall.clone()
    }

    /// A meter for replaying the last call from its start: the run's work as it was then,
    /// and ten times the call's time ([`REPLAY_WALL`]'s bounds) on the clock.
    pub(crate) fn for_replay(&self, limits: &Limits) -> Rc<Meter> {
        let m = Meter::new(limits);
        m.run_work.set(self.run_work_at_call.get());
        let allowance = (self.last_call.get() * 10).clamp(REPLAY_WALL.0, REPLAY_WALL.1);
        m.wall.set(m.wall_limit.saturating_sub(allowance));
        if self.exceeded.get().is_some() {
            m.stop_at.set(Some(self.stopped_at.get()));
        }
        Rc::new(m)
    }

    /// A new run: its work back to zero (the submission's clock goes on).
    pub(crate) fn reset_run(&self) {
        self.run_work.set(0);
        self.run_work_at_call.set(0);
    }

    /// Sets (or clears) the time the calls may take together from now on.
    pub(crate) fn set_frame_budget(&self, budget: Option<Duration>) {
        self.frame_budget.set(budget);
        self.frame_spent.set(Duration::ZERO);
    }

    /// What went over in the last call, if anything did.
    pub(crate) fn exceeded(&self) -> Option<Exceeded> {
        self.exceeded.get()
    }

    /// Wall-clock time spent in calls so far (by every clone of the script).
    pub(crate) fn wall_spent(&self) -> Duration {
        self.wall.get()
    }

    fn over(&self, what: Exceeded) -> bool {
        if self.exceeded.get().is_none() {
            self.exceeded.set(Some(what));
            self.stopped_at.set(self.call_ops.get());
        }
        true
    }

    /// Rhai's progress callback: `Some` stops the script.
    pub(crate) fn progress(&self, ops: u64) -> Option<Dynamic> {
        self.call_ops.set(ops);
        if self.stop_at.get().is_some_and(|n| ops >= n) {
            return Some(Dynamic::UNIT);
        }
        if self.exceeded.get().is_some()
            || self.check_work()
            || self.check_heap()
            || self.check_clock()
        {
            Some(Dynamic::UNIT)
        } else {
            None
        }
    }

    fn check_work(&self) -> bool {
        let work = self
            .run_work
            .get()
            .saturating_add(self.call_ops.get())
            .saturating_add(self.call_flops.get());
        work > self.work_limit
            && self.over(Exceeded::WorkPerRun {
                limit: self.work_limit,
            })
    }

    fn check_heap(&self) -> bool {
        let Some(probe) = HEAP.get() else {
            return false;
        };
        let grown = probe().saturating_sub(self.heap_base.get()) as u64;
        grown > self.bytes_limit
            && self.over(Exceeded::BytesPerCall {
                limit: self.bytes_limit,
            })
    }

    fn check_clock(&self) -> bool {
        let t = self.ticks.get().wrapping_add(1);
        self.ticks.set(t);
        if t % CLOCK_EVERY != 0 {
            return false;
        }
        self.check_clock_now()
    }

    fn check_clock_now(&self) -> bool {
        let Some(deadline) = self.call_deadline.get() else {
            return false;
        };
        if Instant::now() < deadline {
            return false;
        }
        let frame = self.frame_budget.get().is_some_and(|b| {
            b.saturating_sub(self.frame_spent.get())
                < self.wall_limit.saturating_sub(self.wall.get())
        });
        self.over(if frame {
            Exceeded::Frame
        } else {
            Exceeded::Wall {
                limit_ms: self.wall_limit.as_millis() as u64,
            }
        })
    }

    fn charge(&self, flops: u64, bytes: u64) {
        let f = self.call_flops.get().saturating_add(flops);
        self.call_flops.set(f);
        let b = self.call_bytes.get().saturating_add(bytes);
        self.call_bytes.set(b);
        if f > self.flops_limit {
            self.over(Exceeded::FlopsPerCall {
                limit: self.flops_limit,
            });
        } else if b > self.bytes_limit {
            self.over(Exceeded::BytesPerCall {
                limit: self.bytes_limit,
            });
        } else {
            self.check_work();
        }
    }

    /// Starts a call: its counts at zero, its deadline set, this meter the thread's current
    /// one until the guard is dropped.
    pub(crate) fn begin(self: &Rc<Meter>) -> CallGuard {
        self.run_work_at_call.set(self.run_work.get());
        self.call_ops.set(0);
        self.call_flops.set(0);
        self.call_bytes.set(0);
        self.ticks.set(0);
        self.exceeded.set(None);
        let now = Instant::now();
        let left = self.wall_limit.saturating_sub(self.wall.get());
        let frame_left = self
            .frame_budget
            .get()
            .map(|b| b.saturating_sub(self.frame_spent.get()));
        let allowed = frame_left.map_or(left, |f| f.min(left));
        self.call_deadline.set(now.checked_add(allowed));
        self.call_started.set(Some(now));
        if let Some(probe) = HEAP.get() {
            self.heap_base.set(probe());
        }
        let previous = CURRENT.with(|c| c.replace(Some(self.clone())));
        // The clock may be spent before the call starts: then its first operation stops it.
        if allowed.is_zero() {
            self.check_clock_now();
        }
        CallGuard {
            meter: self.clone(),
            previous,
        }
    }
}

/// The call under way; dropping it ends the call (its work added to the run's, its time to
/// the submission's).
pub(crate) struct CallGuard {
    meter: Rc<Meter>,
    previous: Option<Rc<Meter>>,
}

impl Drop for CallGuard {
    fn drop(&mut self) {
        let m = &self.meter;
        m.run_work.set(
            m.run_work
                .get()
                .saturating_add(m.call_ops.get())
                .saturating_add(m.call_flops.get()),
        );
        if let Some(start) = m.call_started.take() {
            let took = start.elapsed();
            m.last_call.set(took);
            m.wall.set(m.wall.get().saturating_add(took));
            m.frame_spent.set(m.frame_spent.get().saturating_add(took));
        }
        m.call_deadline.set(None);
        let previous = self.previous.take();
        CURRENT.with(|c| *c.borrow_mut() = previous);
    }
}

/// Charges the call under way (if any) for `flops` floating-point operations and `bytes` of
/// new values.
pub(crate) fn charge(flops: usize, bytes: usize) {
    CURRENT.with(|c| {
        if let Some(m) = &*c.borrow() {
            m.charge(flops as u64, bytes as u64);
        }
    });
}

/// A copy of a Vector or Matrix of `len` numbers: counted, and charged to the call under way.
pub(crate) fn copied(len: usize) {
    COPIES.with(|c| c.set(c.get() + 1));
    charge(len, len * 8);
}

/// Vectors and Matrices copied on this thread so far (for tests that count copies rather
/// than time them).
pub fn copies_on_this_thread() -> u64 {
    COPIES.with(Cell::get)
}

/// Most values [`held_bytes`] visits before it gives up (a value with more parts than this is
/// too large for `s.memory` whatever its bytes).
const MAX_PARTS: usize = 200_000;

/// Why a value cannot be measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Unmeasured {
    /// It holds `s.memory` itself (a cycle).
    HoldsMemory,
    /// It has more than [`MAX_PARTS`] parts (or refers to itself through a closure).
    TooManyParts,
}

/// Bytes a value holds, everything it reaches included: arrays, maps, strings, Vectors,
/// Matrices and a function pointer's curried values.
pub(crate) fn held_bytes(d: &Dynamic) -> Result<u64, Unmeasured> {
    let mut parts = 0;
    walk(d, &mut parts)
}

fn walk(d: &Dynamic, parts: &mut usize) -> Result<u64, Unmeasured> {
    *parts += 1;
    if *parts > MAX_PARTS {
        return Err(Unmeasured::TooManyParts);
    }
    const SLOT: u64 = core::mem::size_of::<Dynamic>() as u64;
    if d.is_shared() {
        // A closure's captured variable: measured through its lock (a value that reaches
        // itself again runs into MAX_PARTS).
        let Some(inner) = d.read_lock::<Dynamic>() else {
            return Ok(SLOT);
        };
        return walk(&inner, parts).map(|b| b + SLOT);
    }
    if let Some(v) = d.read_lock::<Vector>() {
        return Ok(SLOT + 24 + 8 * v.len() as u64);
    }
    if let Some(m) = d.read_lock::<Matrix>() {
        return Ok(SLOT + 40 + 8 * (m.rows() * m.cols()) as u64);
    }
    if d.is::<crate::api::memory::Memory>() {
        return Err(Unmeasured::HoldsMemory);
    }
    if let Some(a) = d.read_lock::<rhai::Array>() {
        let mut sum = SLOT + 24;
        for x in a.iter() {
            sum += walk(x, parts)?;
        }
        return Ok(sum);
    }
    if let Some(m) = d.read_lock::<Map>() {
        let mut sum = SLOT + 48;
        for (k, x) in m.iter() {
            sum += k.len() as u64 + 24 + walk(x, parts)?;
        }
        return Ok(sum);
    }
    if let Some(s) = d.read_lock::<rhai::ImmutableString>() {
        return Ok(SLOT + 16 + s.len() as u64);
    }
    if let Some(f) = d.read_lock::<FnPtr>() {
        let mut sum = SLOT + 32 + f.fn_name().len() as u64;
        for x in f.iter_curry() {
            sum += walk(x, parts)?;
        }
        return Ok(sum);
    }
    Ok(SLOT)
}
