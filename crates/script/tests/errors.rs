//! Errors: before the run (`FILE:LINE:COL: what`) and during it (`FILE:LINE:COL: at t = ..`),
//! each stopping at once, without a panic or a hang.
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use idlab_core::lab::scenario::Scenario;
use idlab_script::{Failure, RunError, Script, ScriptError, ScriptRunner};

/// A runaway script must be stopped well within this (it takes milliseconds).
const NO_HANG: Duration = Duration::from_secs(20);

fn compile_error(source: &str) -> ScriptError {
    Script::compile("student.rhai", source).unwrap_err()
}

/// Runs `source` on the default scenario for 1 s; the error it stops with and the time taken.
fn run_error(source: &str) -> (ScriptError, u64, Duration) {
    let script = Script::compile("student.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let start = Instant::now();
    let e = runner.run_for(&mut session, 1.0).unwrap_err();
    let took = start.elapsed();
    // The runner stays stopped and says so again (as text: a NaN is not equal to itself).
    assert_eq!(
        runner.step(&mut session).unwrap_err().to_string(),
        e.to_string()
    );
    match e {
        RunError::Script(e) => (e, runner.calls(), took),
        other => panic!("the session stopped instead: {other}"),
    }
}

#[test]
fn a_syntax_error_names_file_line_and_column() {
    let e = compile_error("fn control(s) {\n    let u = s.phi +;\n    u\n}\n");
    assert!(e.is_before_run());
    let text = e.to_string();
    assert!(text.starts_with("student.rhai:2:"), "{text}");
    assert!(matches!(e, ScriptError::Syntax { line: 2, .. }), "{e:?}");
}

#[test]
fn an_undeclared_variable_is_found_before_the_run() {
    let e = compile_error("fn control(s) {\n    s.phi + gravity\n}\n");
    assert!(matches!(e, ScriptError::Syntax { line: 2, .. }), "{e:?}");
    assert!(e.to_string().contains("gravity"), "{e}");
}

#[test]
fn a_script_without_control_is_refused() {
    let e = compile_error("fn controller(s) { s.phi }");
    assert!(matches!(e, ScriptError::NoControl { .. }), "{e:?}");
    assert!(e.to_string().starts_with("student.rhai:1:1: "), "{e}");
    assert!(e.to_string().contains("fn control(s)"), "{e}");
    let e = compile_error("fn control(s, t) { s.phi }");
    assert!(e.to_string().contains("one parameter"), "{e}");
}

#[test]
fn an_unknown_function_is_found_before_the_run_even_in_a_branch_not_taken() {
    let e = compile_error(
        "fn control(s) {\n    if s.t > 100.0 {\n        return gravity_torque(s.q);\n    }\n    s.phi\n}\n",
    );
    match &e {
        ScriptError::UnknownFunction {
            name, line, col, ..
        } => {
            assert_eq!(name, "gravity_torque");
            assert_eq!((*line, *col), (3, 16));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .starts_with("student.rhai:3:16: unknown function gravity_torque"),
        "{e}"
    );
    // A known function with the wrong number of arguments.
    let e = compile_error("fn control(s) {\n    diag(s.wn, 2) * s.q\n}\n");
    assert!(
        e.to_string().contains("diag takes 1 argument(s), not 2"),
        "{e}"
    );
    // The script's own functions, methods and function pointers are known.
    Script::compile(
        "ok.rhai",
        "fn twice(v) { 2.0 * v }\nfn control(s) { let f = Fn(\"twice\"); f.call(s.phi) + twice(s.q).len() * zeros(3) }",
    )
    .unwrap();
}

#[test]
fn top_level_statements_run_once_and_their_errors_come_before_the_run() {
    let e = compile_error("let k = 1 / 0;\nfn control(s) { s.phi }\n");
    assert!(matches!(e, ScriptError::Load { line: 1, .. }), "{e:?}");
    assert!(e.is_before_run());
}

#[test]
fn an_endless_loop_is_stopped_at_its_line_with_the_operation_limit() {
    let (e, calls, took) = run_error("fn control(s) {\n    loop {}\n    s.phi\n}\n");
    assert!(took < NO_HANG, "took {took:?}");
    assert_eq!(calls, 1);
    match &e {
        ScriptError::Run {
            failure: Failure::TooManyOperations { limit },
            line,
            t_s,
            ..
        } => {
            assert_eq!(*limit, 200_000);
            assert_eq!(*line, 2);
            assert_eq!(*t_s, 0.0);
        }
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(text.starts_with("student.rhai:2:"), "{text}");
    assert!(text.contains("at t = 0.000 s"), "{text}");
    assert!(text.contains("endless loop"), "{text}");
    assert!(!e.is_before_run());
}

#[test]
fn an_infinite_recursion_is_stopped_with_the_call_depth_limit() {
    let (e, _, took) = run_error(
        "fn down(k) {\n    down(k + 1)\n}\nfn control(s) {\n    down(0);\n    s.phi\n}\n",
    );
    assert!(took < NO_HANG, "took {took:?}");
    assert!(
        matches!(
            e,
            ScriptError::Run {
                failure: Failure::TooDeep { limit: 16 },
                line: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("runaway recursion"), "{e}");
}

#[test]
fn a_nan_in_the_command_stops_the_run_at_that_call() {
    // NaN from t = 0.12 s on (the fourth call).
    let (e, calls, _) = run_error(
        "fn control(s) {\n    let u = s.phi;\n    if s.t > 0.1 { u[1] = 0.0 / 0.0; }\n    u\n}\n",
    );
    assert_eq!(calls, 4);
    match &e {
        ScriptError::Run {
            failure:
                Failure::NotFiniteFromDivision {
                    joint: 2,
                    value,
                    division,
                },
            line,
            t_s,
            ..
        } => {
            assert!(value.is_nan());
            assert_eq!(*line, 3, "the division's line");
            assert_eq!(division, "0 / 0 = NaN");
            assert!((t_s - 0.12).abs() < 1e-9, "{t_s}");
        }
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(text.starts_with("student.rhai:3:31:"), "{text}");
    assert!(
        text.contains("at t = 0.120 s") && text.contains("joint 2 is NaN"),
        "{text}"
    );
}

#[test]
fn an_infinite_voltage_is_refused_too() {
    let (e, _, _) = run_error("fn control(s) { #{ voltage: [1.0 / 0.0, 0, 0] } }");
    assert!(
        matches!(
            e,
            ScriptError::Run {
                failure: Failure::NotFiniteFromDivision { joint: 1, .. },
                col: 34,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn a_wrong_length_result_names_both_lengths() {
    let (e, _, _) = run_error("fn control(s) {\n    vector(1.0, 2.0)\n}\n");
    assert!(
        matches!(
            e,
            ScriptError::Run {
                failure: Failure::WrongLength {
                    expected: 3,
                    got: 2
                },
                line: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("returned 2 values; the robot has 3 joints"),
        "{e}"
    );
}

#[test]
fn a_result_that_is_no_command_says_what_it_was() {
    let (e, _, _) = run_error("fn control(s) {\n    s.M\n}\n");
    assert!(
        e.to_string().contains("returned the result: a Matrix"),
        "{e}"
    );
    let (e, _, _) = run_error("fn control(s) {\n    let u = s.phi;\n}\n");
    assert!(e.to_string().contains("semicolon"), "{e}");
    let (e, _, _) = run_error("fn control(s) { #{ volts: [0, 0, 0] } }");
    assert!(e.to_string().contains("[volts]"), "{e}");
}

#[test]
fn a_type_error_in_the_script_stops_at_its_line() {
    // Matrix times a vector of the wrong size, then a string where a number goes.
    let (e, _, _) = run_error("fn control(s) {\n    let u = s.M * vector(1.0, 2.0);\n    u\n}\n");
    match &e {
        ScriptError::Run {
            failure: Failure::Error(m),
            line: 2,
            ..
        } => assert!(m.contains("3x3") && m.contains("2 elements"), "{m}"),
        other => panic!("{other:?}"),
    }
    let (e, _, _) = run_error("fn control(s) {\n    s.phi + \"x\"\n}\n");
    assert!(matches!(e, ScriptError::Run { line: 2, .. }), "{e:?}");
    // A field s does not hold is found before the run (tests/hints.rs).
    let e = compile_error("fn control(s) {\n    s.phi + s.torque\n}\n");
    assert!(
        matches!(e, ScriptError::UnknownField { line: 2, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("torque"), "{e}");
}

#[test]
fn huge_allocations_are_refused() {
    let (e, _, _) = run_error("fn control(s) { let z = zeros(100000000); s.phi }");
    assert!(e.to_string().contains("more than the 10000"), "{e}");
    let (e, _, took) = run_error("fn control(s) { let a = []; loop { a.push(1.0); } }");
    assert!(took < NO_HANG);
    assert!(matches!(e, ScriptError::Run { .. }), "{e:?}");
    let (e, _, _) = run_error("fn control(s) { let t = \"ab\"; loop { t += t; } }");
    assert!(matches!(e, ScriptError::Run { .. }), "{e:?}");
}

#[test]
fn the_sandbox_has_no_files_clock_or_eval() {
    for source in [
        "import \"os\" as os;\nfn control(s) { s.phi }",
        "fn control(s) { eval(\"1\"); s.phi }",
    ] {
        assert!(Script::compile("x.rhai", source).is_err(), "{source}");
    }
    for f in [
        "timestamp()",
        "sleep(1)",
        "open_file(\"x\")",
        "read_file(\"x\")",
    ] {
        let e = compile_error(&format!("fn control(s) {{ {f}; s.phi }}"));
        assert!(
            matches!(e, ScriptError::UnknownFunction { .. }),
            "{f}: {e:?}"
        );
    }
}

#[test]
fn a_bad_result_is_reported_at_the_return_it_came_from() {
    let (e, calls, _) = run_error(
        "fn helper(s) {\n    return s.q;\n}\nfn control(s) {\n    let u = helper(s);\n    if s.t > 0.1 {\n        return vector(1.0, 2.0);\n    }\n    u\n}\n",
    );
    assert_eq!(calls, 4);
    assert!(
        e.to_string()
            .starts_with("student.rhai:7:9: at t = 0.120 s"),
        "{e}"
    );
    // Without a return, the last statement: its line.
    let (e, _, _) = run_error("fn control(s) {\n    let u = s.phi;\n    [u[0], u[1]]\n}\n");
    assert!(matches!(e, ScriptError::Run { line: 3, .. }), "{e:?}");
}

#[test]
fn the_limits_are_the_scripts_own_and_the_solution_is_far_below_them() {
    use idlab_script::Limits;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scripts/computed_torque.rhai"
    );
    let solution = std::fs::read_to_string(path).unwrap();
    // The solution runs under a hundredth of the default operation limit...
    let tight = Limits {
        operations: Limits::default().operations / 100,
        ..Limits::default()
    };
    let script = Script::compile_with_limits("ct.rhai", &solution, tight.clone()).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    runner.run_for(&mut session, 0.5).unwrap();
    // ... and a loop of a thousand turns does not.
    let looping = "fn control(s) {\n    let k = 0;\n    while k < 1000 { k += 1; }\n    s.phi\n}\n";
    let script = Script::compile_with_limits("loop.rhai", looping, tight.clone()).unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let e = runner.step(&mut session).unwrap_err();
    let limit = tight.operations;
    assert!(
        matches!(e, RunError::Script(ScriptError::Run { failure: Failure::TooManyOperations { limit: l }, line: 3, .. }) if l == limit),
        "{e:?}"
    );
}
