//! Hints that name the fix, each with its line and column: `^` for a power, `Vector * Vector`,
//! a field `s` does not hold, an integer division, a top-level constant inside control; and
//! numbers, Vectors and Matrices joined to strings and printed readably.
#![allow(clippy::unwrap_used)]

use std::cell::RefCell;
use std::rc::Rc;

use idlab_core::lab::scenario::Scenario;
use idlab_script::{RunError, Script, ScriptError, ScriptRunner, ScriptWarning};

fn compile_error(source: &str) -> ScriptError {
    Script::compile("student.rhai", source).unwrap_err()
}

/// The first call's error of a script that compiles.
fn run_error(source: &str) -> String {
    let script = Script::compile("student.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    match runner.step(&mut session).unwrap_err() {
        RunError::Script(e) => e.to_string(),
        other => panic!("the session stopped instead: {other}"),
    }
}

/// What one call of control prints, line by line.
fn printed(source: &str) -> Vec<String> {
    let lines = Rc::new(RefCell::new(Vec::new()));
    let sink = lines.clone();
    let mut script = Script::compile("p.rhai", source).unwrap();
    script.on_print(move |text| sink.borrow_mut().push(text.to_string()));
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0, 6.0, 7.0]);
    runner.step(&mut session).unwrap();
    let out = lines.borrow().clone();
    out
}

#[test]
fn numbers_vectors_and_matrices_join_strings() {
    let out = printed(
        "fn control(s) {\n\
         print(\"t = \" + s.t);\n\
         print(\"n = \" + s.n);\n\
         print(\"wn = \" + s.wn);\n\
         print(2.5 + \" m\");\n\
         print(s.wn + \" rad/s\");\n\
         print(\"vertical: \" + s.vertical);\n\
         let x = \"aq = \";\n\
         x += vector(1.0 / 3.0, -2.5e-7, 1234567.0);\n\
         print(x);\n\
         print(`wn = ${s.wn}, t = ${s.t}`);\n\
         s.phi\n\
         }\n",
    );
    assert_eq!(
        out,
        [
            "t = 0.0",
            "n = 3",
            "wn = [5, 6, 7]",
            "2.5 m",
            "[5, 6, 7] rad/s",
            "vertical: true",
            "aq = [0.333333, -2.5e-7, 1.23457e6]",
            "wn = [5, 6, 7], t = 0.0",
        ]
        .map(String::from)
    );
}

#[test]
fn a_matrix_prints_a_row_a_line_its_columns_aligned() {
    let out = printed(
        "fn control(s) {\n\
         let m = matrix([[1, -0.25, 100], [2.5, 3, 0.001]]);\n\
         print(m);\n\
         debug(m);\n\
         print(\"K = \" + m);\n\
         print(`K = ${m}`);\n\
         print(m + \"!\");\n\
         debug(vector(0.1, 2));\n\
         s.phi\n\
         }\n",
    );
    assert_eq!(
        out,
        [
            "[[  1, -0.25,   100],\n [2.5,     3, 0.001]]",
            "matrix([[  1, -0.25,   100],\n        [2.5,     3, 0.001]])",
            "K = [[  1, -0.25,   100],\n     [2.5,     3, 0.001]]",
            "K = [[  1, -0.25,   100],\n [2.5,     3, 0.001]]",
            "[[  1, -0.25,   100],\n [2.5,     3, 0.001]]!",
            "vector([0.1, 2])",
        ]
        .map(String::from)
    );
}

#[test]
fn a_caret_on_numbers_says_to_use_two_stars() {
    let e = run_error("fn control(s) {\n    let k = s.wn[0]^2;\n    s.phi * k\n}\n");
    assert_eq!(
        e,
        "student.rhai:2:20: at t = 0.000 s, control(s): `^` is not a power in Rhai (it is \
         XOR, on integers): use `**` for powers, as in x ** 2"
    );
    let e = run_error("fn control(s) {\n    let x = 2.0;\n    s.phi * (x ^ 2.0)\n}\n");
    assert!(e.starts_with("student.rhai:3:16: "), "{e}");
    assert!(e.ends_with("use `**` for powers, as in x ** 2"), "{e}");
    // And before the run, a warning at the `^` (XOR on integers runs, silently).
    let script = Script::compile("s.rhai", "fn control(s) {\n    s.phi * (3 ^ 2)\n}\n").unwrap();
    assert_eq!(
        script.warnings(),
        [ScriptWarning {
            line: 2,
            col: 16,
            message: String::from(
                "`^` is XOR in Rhai (integers only), not a power: use `**` for powers, as in \
                 x ** 2"
            ),
        }]
    );
    // `**` is the power.
    let out = printed("fn control(s) { print(\"\" + s.wn[0] ** 2); s.phi }");
    assert_eq!(out, ["25.0"]);
}

#[test]
fn vector_times_vector_names_hadamard_and_dot() {
    let e = run_error("fn control(s) {\n    let k0 = s.wn * s.wn;\n    s.phi + k0\n}\n");
    assert_eq!(
        e,
        "student.rhai:2:19: at t = 0.000 s, control(s): Vector * Vector is not defined: \
         element-wise: use hadamard(a, b) or diag(a) * b; dot product: dot(a, b)"
    );
    let out = printed(
        "fn control(s) { print(\"\" + hadamard(s.wn, s.wn)); print(\"\" + dot(s.wn, s.wn)); \
         s.phi }",
    );
    assert_eq!(out, ["[25, 36, 49]", "110.0"]);
    let e = run_error("fn control(s) {\n    hadamard(s.wn, vector(1, 2))\n}\n");
    assert_eq!(
        e,
        "student.rhai:2:5: at t = 0.000 s, control(s): hadamard(a, b): the vectors have 3 and \
         2 elements"
    );
}

#[test]
fn a_field_s_does_not_hold_is_found_before_the_run_with_the_closest_one() {
    let e = compile_error(
        "fn control(s) {\n    let aq = s.qdd_d;\n    if s.t > 100.0 {\n        return s.M * s.qdd;\n    }\n    s.phi\n}\n",
    );
    assert!(e.is_before_run());
    assert_eq!(
        e.to_string(),
        "student.rhai:4:24: s has no field qdd: did you mean `s.qd`? s holds t, dt, q, qd, q_d, \
         qd_d, qdd_d, wn, vertical, target, x_d, xd_d, xdd_d, pen, M, C, B, phi, memory, n"
    );
    assert!(
        matches!(&e, ScriptError::UnknownField { name, line: 4, col: 24, .. } if name == "qdd"),
        "{e:?}"
    );
    // Another letter case, and another name for the parameter.
    let e = compile_error("fn control(state) {\n    state.Phi\n}\n");
    assert!(
        e.to_string()
            .starts_with("student.rhai:2:11: state has no field Phi: did you mean `state.phi`? state holds t, dt,"),
        "{e}"
    );
    // Far from every field: the list alone.
    let e = compile_error("fn control(s) {\n    s.gravity_torque\n}\n");
    assert!(
        e.to_string()
            .starts_with("student.rhai:2:7: s has no field gravity_torque: s holds t, dt,"),
        "{e}"
    );
    // A field the script stores into s itself, and s.memory's own entries, are fine.
    Script::compile(
        "ok.rhai",
        "fn control(s) {\n    s.u = s.phi;\n    s.memory.qdd = 1.0;\n    s.memory.qdd + s.u\n}\n",
    )
    .unwrap();
}

#[test]
fn a_field_s_does_not_hold_read_elsewhere_is_found_at_run_time_with_the_list() {
    let e = run_error("fn gains(st) {\n    st.qdd\n}\nfn control(s) {\n    gains(s)\n}\n");
    assert_eq!(
        e,
        "student.rhai:2:8: at t = 0.000 s, control(s): Property not found: qdd (did you mean \
         `s.qd`? s holds t, dt, q, qd, q_d, qd_d, qdd_d, wn, vertical, target, x_d, xd_d, \
         xdd_d, pen, M, C, B, phi, memory, n)"
    );
}

#[test]
fn an_integer_division_that_is_not_exact_is_a_warning_at_its_line() {
    let script = Script::compile(
        "s.rhai",
        "const HALF = 1/2;\nfn control(s) {\n    let zeta = 7/10;\n    let two = 10/5;\n    let k = 7.0/10.0;\n    s.phi * (zeta + two + k)\n}\n",
    )
    .unwrap();
    assert_eq!(
        script.warnings(),
        [
            ScriptWarning {
                line: 1,
                col: 14,
                message: String::from("1/2 is 0 in integer arithmetic; write 1.0/2.0"),
            },
            ScriptWarning {
                line: 3,
                col: 16,
                message: String::from("7/10 is 0 in integer arithmetic; write 7.0/10.0"),
            },
        ]
    );
    assert_eq!(
        script.warnings()[1].to_string(),
        "3:16: warning: 7/10 is 0 in integer arithmetic; write 7.0/10.0"
    );
    // A clean script has none.
    let clean = Script::compile("c.rhai", "fn control(s) { s.phi * (7.0 / 10.0) }").unwrap();
    assert!(clean.warnings().is_empty());
}

#[test]
fn a_top_level_constant_used_in_control_says_how() {
    let e = compile_error("const ZETA = 1.0;\nfn control(s) {\n    s.phi * ZETA\n}\n");
    assert_eq!(
        e.to_string(),
        "student.rhai:3:13: ZETA is declared at the top level: a top-level constant is not \
         visible inside fn control; write it inside control, or keep it in s.memory"
    );
    assert!(
        matches!(
            e,
            ScriptError::Syntax {
                line: 3,
                col: 13,
                ..
            }
        ),
        "{e:?}"
    );
    let e = compile_error(
        "let k = 2.0;\nfn gain() {\n    k\n}\nfn control(s) {\n    s.phi * gain()\n}\n",
    );
    assert_eq!(
        e.to_string(),
        "student.rhai:3:5: k is declared at the top level: a top-level variable is not visible \
         inside fn gain; write it inside that function, or pass it as a parameter"
    );
    // A name declared nowhere keeps Rhai's message.
    let e = compile_error("fn control(s) {\n    s.phi * ZETA\n}\n");
    assert_eq!(e.to_string(), "student.rhai:2:13: Undefined variable: ZETA");
}

#[test]
fn an_unknown_function_in_another_letter_case_names_the_right_one() {
    let e = compile_error("fn control(s) {\n    let m = MZEROs(3, 1);\n    s.phi\n}\n");
    assert_eq!(
        e.to_string(),
        "student.rhai:2:13: unknown function MZEROs (with 2 argument(s)); did you mean MZEROS? \
         (Rhai minds letter case)"
    );
}

#[test]
fn extreme_integer_literals_divide_without_a_panic() {
    let script = Script::compile(
        "x.rhai",
        "fn control(s) {\n    let a = -9223372036854775807 / -1;\n    let b = 5 / 0;\n    s.phi\n}\n",
    )
    .unwrap();
    assert!(script.warnings().is_empty());
    // -7/2 rounds toward zero.
    let script = Script::compile("y.rhai", "fn control(s) { s.phi * (-7/2) }").unwrap();
    assert_eq!(
        script.warnings()[0].message,
        "-7/2 is -3 in integer arithmetic; write -7.0/2.0"
    );
}
