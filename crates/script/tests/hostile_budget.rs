//! Hostile scripts against the budget (issue 24): memory held inside Vectors, Matrices and
//! closures, a matrix product that is a million flops in one operation, compute over a run,
//! the wall clock, `s.memory` copied before every call, and texts whose compilation grows as
//! the square of their size. Each case stops with its line, the simulated time and the limit's
//! name; none of them is handled by Rhai's own limits alone (the code before the budget let
//! each of them through).
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use idlab_core::lab::scenario::Scenario;
use idlab_script::budget::copies_on_this_thread;
use idlab_script::{Exceeded, Failure, Limits, RunError, Script, ScriptError, ScriptRunner};

/// Runs `source` under `limits` on the default scenario for `duration_s`: the error it stops
/// with, the calls made and the wall time taken.
fn run_error(source: &str, limits: Limits, duration_s: f64) -> (ScriptError, u64, Duration) {
    let script = Script::compile_with_limits("student.rhai", source, limits).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let start = Instant::now();
    let e = runner.run_for(&mut session, duration_s).unwrap_err();
    let took = start.elapsed();
    match e {
        RunError::Script(e) => (e, runner.calls(), took),
        other => panic!("the session stopped instead: {other}"),
    }
}

fn exceeded(e: &ScriptError) -> Exceeded {
    match e {
        ScriptError::Run {
            failure: Failure::OverBudget(x),
            ..
        } => *x,
        other => panic!("not stopped by the budget: {other}"),
    }
}

fn line(e: &ScriptError) -> usize {
    e.position().0
}

#[test]
fn ten_thousand_big_vectors_in_an_array_stop_at_the_memory_limit_per_call() {
    // The four lines: 10 000 zeros(10000) held at once took 1.5 GB.
    let source = "fn control(s) {\n    let a = [];\n    for i in 0..10000 {\n        a.push(zeros(10000));\n    }\n    s.phi\n}\n";
    let (e, calls, _) = run_error(source, Limits::default(), 1.0);
    assert_eq!(calls, 1);
    assert_eq!(
        exceeded(&e),
        Exceeded::BytesPerCall {
            limit: Limits::default().bytes_per_call
        }
    );
    assert!(matches!(line(&e), 3 | 4), "{e}");
    let text = e.to_string();
    assert!(text.starts_with("student.rhai:"), "{text}");
    assert!(text.contains("at t = 0.000 s"), "{text}");
    assert!(
        text.contains("64 MiB") && text.contains("memory limit"),
        "{text}"
    );
}

#[test]
fn a_closure_carrying_copies_of_a_matrix_is_counted() {
    // Curried values are invisible to Rhai's size limits.
    let source = "fn keep(m, x) { x }\nfn control(s) {\n    let big = zeros(100, 100);\n    let fs = [];\n    for i in 0..5000 {\n        fs.push(Fn(\"keep\").curry(big));\n    }\n    s.phi\n}\n";
    let (e, _, _) = run_error(source, Limits::default(), 1.0);
    assert!(matches!(exceeded(&e), Exceeded::BytesPerCall { .. }), "{e}");
    assert!(matches!(line(&e), 5 | 6), "{e}");
}

#[test]
fn s_memory_growing_call_after_call_stops_at_its_limit() {
    let source = "fn control(s) {\n    let k = \"x\" + s.memory.len();\n    s.memory[k] = zeros(10000);\n    s.phi\n}\n";
    let limits = Limits::default();
    let (e, calls, _) = run_error(source, limits.clone(), 20.0);
    let text = e.to_string();
    assert!(
        text.contains("s.memory would hold more than 16 MiB"),
        "{text}"
    );
    assert_eq!(line(&e), 3, "{e}");
    // 80 kB a call: the 16 MiB are full after about 200 calls, long before the 1000 entries.
    assert!((190..=215).contains(&calls), "{calls} calls");
}

#[test]
fn s_memory_cannot_hold_itself() {
    let source =
        "fn control(s) {\n    s.memory.me = [s.memory];\n    print(s.memory);\n    s.phi\n}\n";
    let (e, _, _) = run_error(source, Limits::default(), 1.0);
    assert!(e.to_string().contains("cannot hold s.memory itself"), "{e}");
    assert_eq!(line(&e), 2);
}

#[test]
fn a_loop_of_matrix_products_stops_at_the_flops_limit() {
    // One operation to Rhai, a million flops each: 20 000 of them ran for minutes.
    let source = "fn control(s) {\n    let m = identity(100);\n    for i in 0..20000 {\n        m = m * m;\n    }\n    s.phi\n}\n";
    let (e, calls, took) = run_error(source, Limits::default(), 1.0);
    assert_eq!(calls, 1);
    assert_eq!(
        exceeded(&e),
        Exceeded::FlopsPerCall {
            limit: Limits::default().flops
        }
    );
    assert!(matches!(line(&e), 3 | 4), "{e}");
    assert!(
        e.to_string().contains("n x n matrix product counts n^3"),
        "{e}"
    );
    // About ten products, and the replay's ten.
    assert!(took < Duration::from_secs(5), "{took:?}");
}

#[test]
fn one_product_of_two_n_by_n_matrices_counts_n_cubed() {
    // 50^3 = 125 000 flops a product: under a limit of 1 000 000, seven pass and the eighth
    // (plus the zeros and copies around them) goes over.
    let limits = Limits {
        flops: 1_000_000,
        ..Limits::default()
    };
    let source = "fn control(s) {\n    let m = identity(50);\n    let k = 0;\n    for i in 0..100 {\n        let p = m * m;\n        k += 1;\n        s.memory.k = k;\n    }\n    s.phi\n}\n";
    let script = Script::compile_with_limits("student.rhai", source, limits).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let e = runner.run_for(&mut session, 0.1).unwrap_err();
    assert!(e.to_string().contains("flops"), "{e}");
    let k = runner.memory().get("k").unwrap().as_int().unwrap();
    // Each turn: the product's 125 000 and its result's 2 500 zeros; 1e6 / 127 500 = 7.8.
    assert_eq!(k, 7, "{k} products before the limit");
}

#[test]
fn a_plain_loop_within_every_call_limit_stops_at_the_run_limit() {
    // 60 000 turns (about 180 000 operations, under the 200 000 per call) every call.
    let limits = Limits {
        work_per_run: 20_000_000,
        ..Limits::default()
    };
    let source = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";
    let (e, calls, _) = run_error(source, limits, 60.0);
    assert_eq!(exceeded(&e), Exceeded::WorkPerRun { limit: 20_000_000 });
    assert!((100..=115).contains(&calls), "{calls} calls");
    assert!(matches!(line(&e), 3 | 4), "{e}");
    assert!(e.to_string().contains("compute limit"), "{e}");
}

#[test]
fn the_wall_clock_is_the_last_line_of_defence() {
    // Within every count (the per-run limit raised): only the clock stops it.
    let limits = Limits {
        work_per_run: Limits::MAX.work_per_run,
        wall_ms: 300,
        ..Limits::default()
    };
    let source = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";
    let (e, _, took) = run_error(source, limits, 600.0);
    assert_eq!(exceeded(&e), Exceeded::Wall { limit_ms: 300 });
    assert!(e.to_string().contains("0.3 s of wall-clock time"), "{e}");
    // The clock, then the replay that finds the line (at most 2 s).
    assert!(took >= Duration::from_millis(300), "{took:?}");
    assert!(took < Duration::from_millis(300 + 2000 + 300), "{took:?}");
}

#[test]
fn the_clock_is_shared_by_every_clone_of_a_submission() {
    let limits = Limits {
        work_per_run: Limits::MAX.work_per_run,
        wall_ms: 300,
        ..Limits::default()
    };
    let source = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";
    let script = Script::compile_with_limits("student.rhai", source, limits).unwrap();
    let mut spent = 0;
    // Each clone runs 0.2 s of simulated time (a few calls); together they use up the clock.
    for _ in 0..1000 {
        let mut session = Scenario::default().build().unwrap();
        let mut runner = ScriptRunner::new(script.clone(), &session, &[5.0; 3]);
        if let Err(e) = runner.run_for(&mut session, 0.2) {
            assert!(e.to_string().contains("wall-clock"), "{e}");
            assert!(script.wall_spent() >= Duration::from_millis(300));
            return;
        }
        spent += 1;
    }
    panic!("{spent} runs and the clock never stopped one");
}

#[test]
fn a_frame_budget_stops_the_calls_that_spend_it() {
    let source = "fn control(s) {\n    let x = 0;\n    for i in 0..60000 {\n        x += 1;\n    }\n    s.phi\n}\n";
    let script = Script::compile("student.rhai", source).unwrap();
    script.set_frame_budget(Some(Duration::from_millis(30)));
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    // Time outside the calls (here a sleep, in the page the physics) does not count.
    std::thread::sleep(Duration::from_millis(50));
    let start = Instant::now();
    let e = runner.run_for(&mut session, 1.0).unwrap_err();
    assert!(start.elapsed() < Duration::from_millis(30 + 300 + 500));
    let RunError::Script(e) = e else {
        panic!("{e}")
    };
    assert_eq!(exceeded(&e), Exceeded::Frame);
    assert!(matches!(line(&e), 3 | 4), "{e}");
    assert!(e.to_string().contains("frame"), "{e}");
}

/// Copies of Vectors and Matrices made by `calls` calls of a script that keeps one Vector
/// per call in `s.memory`, under its own key.
fn copies_keeping_a_history(calls: u64) -> u64 {
    let source = "fn control(s) {\n    s.memory[\"q\" + s.memory.len()] = s.q;\n    s.phi\n}\n";
    let script = Script::compile("history.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let before = copies_on_this_thread();
    let period = session.config().control_period_s;
    runner
        .run_for(&mut session, calls as f64 * period - 1e-6)
        .unwrap();
    assert_eq!(runner.calls(), calls);
    copies_on_this_thread() - before
}

#[test]
fn s_memory_is_not_copied_before_each_call() {
    // Before, the whole memory was copied before every call, for a replay if the call
    // failed: a history of n entries cost n copies a call, n^2 / 2 over n calls.
    let c100 = copies_keeping_a_history(100);
    let c200 = copies_keeping_a_history(200);
    let c400 = copies_keeping_a_history(400);
    // Linear: the same copies per call whatever the memory holds.
    assert_eq!(c200, 2 * c100, "{c100}, {c200}, {c400}");
    assert_eq!(c400, 2 * c200, "{c100}, {c200}, {c400}");
}

#[test]
fn a_failed_call_replays_from_the_memory_as_it_was() {
    // The call changes s.memory, then fails: the line is found by running it again from the
    // memory before the call (the undo of its changes), so the replay fails at the same
    // place and not one turn later.
    let source = "fn control(s) {\n    let n = s.memory.n ?? 0;\n    s.memory.n = n + 1;\n    if n == 3 {\n        let m = identity(100);\n        for i in 0..100 { m = m * m; }\n    }\n    s.phi\n}\n";
    let script = Script::compile("student.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let e = runner.run_for(&mut session, 1.0).unwrap_err();
    let RunError::Script(e) = e else {
        panic!("{e}")
    };
    assert_eq!(runner.calls(), 4);
    assert_eq!(line(&e), 6, "{e}");
    assert!(e.to_string().contains("at t = 0.120 s"), "{e}");
}

#[test]
fn top_level_statements_are_metered_too() {
    let e = Script::compile(
        "student.rhai",
        "let m = identity(100);\nfor i in 0..100 { m = m * m; }\nfn control(s) { s.phi }\n",
    )
    .unwrap_err();
    assert!(e.is_before_run());
    assert!(e.to_string().contains("flops"), "{e}");
    assert_eq!(line(&e), 2, "{e}");
}

fn many_functions(n: usize) -> String {
    let mut text = String::from("fn control(s) { s.phi }\n");
    for i in 0..n {
        text.push_str(&format!("fn f{i}(x){{x}}\n"));
    }
    text
}

#[test]
fn a_script_of_too_many_functions_is_refused_before_parsing() {
    // Rhai's parser is quadratic in the number of functions: a megabyte of them took 24 s.
    let text = many_functions(30_000);
    assert!(text.len() < idlab_core::bounds::MAX_SCRIPT_BYTES);
    let start = Instant::now();
    let e = Script::compile("many.rhai", &text).unwrap_err();
    assert!(start.elapsed() < Duration::from_secs(1));
    let message = e.to_string();
    assert!(
        message
            .starts_with("many.rhai:1:1: the script defines 30001 functions, more than the 1000"),
        "{message}"
    );
    // At the cap it compiles, quickly.
    let text = many_functions(999);
    let start = Instant::now();
    Script::compile("many.rhai", &text).unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn a_script_over_the_size_limit_is_refused_before_parsing() {
    let max = idlab_core::bounds::MAX_SCRIPT_BYTES;
    let mut text = String::from("fn control(s) { s.phi }\n");
    while text.len() <= max {
        text.push_str("// padding padding padding padding padding padding padding\n");
    }
    let e = Script::compile("big.rhai", &text).unwrap_err();
    assert!(
        e.to_string()
            .contains(&format!("more than the {max} a script may have")),
        "{e}"
    );
}

#[test]
fn fn_in_names_and_strings_is_not_a_function() {
    // `fnord`, `my_fn` and "fn" are no definitions: 2 000 of them compile.
    let mut text = String::from("fn control(s) {\n    let fnord = 1; let my_fn = 2;\n");
    for _ in 0..2000 {
        text.push_str("    fnord += my_fn;\n");
    }
    text.push_str("    s.phi\n}\n");
    Script::compile("names.rhai", &text).unwrap();
}

#[test]
fn a_script_of_too_many_variables_is_refused_before_parsing() {
    // 30 000 `let`s took 7 s to parse (the parser searches the names declared so far).
    let mut text = String::from("fn control(s) {\n");
    for i in 0..30_000 {
        text.push_str(&format!("let a{i} = 1;\n"));
    }
    text.push_str("s.phi\n}\n");
    let start = Instant::now();
    let e = Script::compile("lets.rhai", &text).unwrap_err();
    assert!(start.elapsed() < Duration::from_secs(1));
    assert!(
        e.to_string()
            .contains("declares 30000 variables (let, const), more than the 2000"),
        "{e}"
    );
    // A script at the cap compiles within a second.
    let mut text = String::from("fn control(s) {\n");
    for i in 0..1999 {
        text.push_str(&format!("let a{i} = 1;\n"));
    }
    text.push_str("s.phi\n}\n");
    let start = Instant::now();
    Script::compile("lets.rhai", &text).unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
}
