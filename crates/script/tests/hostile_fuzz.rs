//! Random scripts that grow memory and compute (issue 24), not only random syntax: loops nested
//! to random depths with random bounds around an operation that allocates or computes (big
//! Vectors and Matrices, products and inverses, arrays of them, strings doubled, arrays nested,
//! maps filled, closures carrying matrices, recursion, `s.memory` filled call after call). Under
//! a small budget, every run ends in bounded time, the bytes the process holds never grow past
//! the budget's memory limits by more than a margin (the test counts every allocation, as the
//! command line does), and a stop names its limit. `cargo xtask fuzz` runs many more cases
//! (`PROPTEST_CASES`).
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use idlab_core::lab::scenario::Scenario;
use idlab_script::{Limits, RunError, Script, ScriptRunner};
use proptest::prelude::*;

/// Every allocation counted, as in the command line.
#[global_allocator]
static ALLOCATOR: cap::Cap<std::alloc::System> = cap::Cap::new(std::alloc::System, usize::MAX);

/// The small budget the cases run under.
fn limits() -> Limits {
    Limits {
        flops: 2_000_000,
        work_per_run: 20_000_000,
        bytes_per_call: 8 << 20,
        memory_bytes: 4 << 20,
        wall_ms: 1_500,
        ..Limits::default()
    }
}

/// What the process may hold beyond its start: a call's limit, the memory's, a replay's call
/// and the session's own buffers, with room for the allocator's rounding.
const HELD_MARGIN: usize = (8 << 20) * 2 + (4 << 20) + (64 << 20);

/// Far above the budget's wall time (1.5 s) and a replay's (at most 2 s).
const TIME_BOUND: Duration = Duration::from_secs(10);

/// An operation that allocates or computes, with a size `n`.
fn growth() -> impl Strategy<Value = String> {
    let n = prop_oneof![Just(3usize), Just(30), Just(100), 1usize..120];
    (0usize..14, n).prop_map(|(kind, n)| {
        let k = n * n;
        match kind {
            0 => format!("acc.push(zeros({}));", k.min(10_000)),
            1 => format!("let m = identity({n}); acc.push(m * m);"),
            2 => format!("let m = identity({n}); acc.push(inverse(m + m));"),
            3 => "t += t;".to_string(),
            4 => "acc = [acc, acc];".to_string(),
            5 => format!("mp[\"k\" + acc.len()] = zeros({n}); acc.push(1);"),
            6 => format!("acc.push(Fn(\"keep\").curry(zeros({n}, {n})));"),
            7 => format!(
                "s.memory[\"k\" + s.memory.len()] = zeros({});",
                k.min(10_000)
            ),
            8 => format!("acc.pad({}, zeros({n}));", k.min(10_000)),
            9 => format!("acc.push(deep({}, {n}));", n % 17),
            10 => format!("let m = zeros({n}, {n}); acc.push(\"\" + m);"),
            11 => "acc.push(s.memory.keys());".to_string(),
            12 => format!(
                "let h = s.memory.h ?? []; h.push(identity({})); s.memory.h = h;",
                n.min(100)
            ),
            _ => format!("let v = zeros({}); acc.push(dot(v, v));", k.min(10_000)),
        }
    })
}

/// A control function: `depth` nested loops of `bounds` turns around the growth.
fn script() -> impl Strategy<Value = String> {
    (
        proptest::collection::vec(prop_oneof![Just(2usize), Just(100), Just(10_000), 1usize..50], 1..4),
        proptest::collection::vec(growth(), 1..3),
        any::<bool>(),
    )
        .prop_map(|(bounds, body, top)| {
            let mut text = String::from(
                "fn keep(m) { m }\nfn deep(d, n) { if d <= 0 { return zeros(n); } [deep(d - 1, n), deep(d - 1, n)] }\n",
            );
            let inner: String = body.join("\n");
            let mut code = inner;
            for (i, b) in bounds.iter().enumerate().rev() {
                code = format!("for i{i} in 0..{b} {{\n{code}\n}}");
            }
            if top {
                // The same growth at the top level, once, when the script is applied.
                text.push_str("let acc = []; let t = \"x\"; let mp = #{};\n");
                text.push_str(&code.replace("s.memory", "mp"));
                text.push('\n');
            }
            text.push_str("fn control(s) {\nlet acc = []; let t = \"x\"; let mp = #{};\n");
            text.push_str(&code);
            text.push_str("\ns.phi\n}\n");
            text
        })
}

fn check(text: &str) -> Result<(), TestCaseError> {
    idlab_script::budget::set_heap_probe(|| ALLOCATOR.allocated());
    let base = ALLOCATOR.allocated();
    let start = Instant::now();
    let script = match Script::compile_with_limits("grow.rhai", text, limits()) {
        Ok(s) => s,
        Err(e) => {
            let (line, _) = e.position();
            prop_assert!(line >= 1, "{e}");
            prop_assert!(start.elapsed() < TIME_BOUND, "took {:?}", start.elapsed());
            return Ok(());
        }
    };
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let mut held = 0;
    let mut outcome = Ok(());
    // 2 s of simulated time, a step at a time, the heap read after each.
    for _ in 0..2000 {
        if let Err(e) = runner.step(&mut session) {
            outcome = Err(e);
            break;
        }
        held = held.max(ALLOCATOR.allocated().saturating_sub(base));
    }
    prop_assert!(
        held < HELD_MARGIN,
        "held {} MiB beyond the start",
        held >> 20
    );
    prop_assert!(start.elapsed() < TIME_BOUND, "took {:?}", start.elapsed());
    match outcome {
        Ok(()) => {}
        Err(RunError::Script(e)) => {
            let text = e.to_string();
            prop_assert!(text.starts_with("grow.rhai:"), "{text}");
            prop_assert!(text.contains("at t = "), "{text}");
        }
        Err(other) => prop_assert!(!other.to_string().is_empty()),
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn a_script_that_grows_memory_or_compute_stops_within_its_budget(text in script()) {
        check(&text)?;
    }
}
