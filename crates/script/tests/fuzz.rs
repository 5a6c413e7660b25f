//! Random scripts: the shipped scripts cut, spliced and sprinkled with tokens, and scripts
//! written from a soup of the contract's own words. Whatever the text, compiling it gives a
//! script or an error with a line and column inside the text, and running a compiled one for
//! a simulated second ends (in a bounded time) with the session intact or an error naming a
//! position, never a panic. `cargo xtask fuzz` runs many more cases (`PROPTEST_CASES`).
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use idlab_core::lab::scenario::Scenario;
use idlab_script::{RunError, Script, ScriptError, ScriptRunner};
use proptest::prelude::*;

/// Far above what a second of any script takes under the operation limit.
const TIME_BOUND: Duration = Duration::from_secs(30);

const SHIPPED: [&str; 5] = [
    include_str!("../../../assets/scripts/starting_point.rhai"),
    include_str!("../../../assets/scripts/computed_torque.rhai"),
    include_str!("../../../assets/scripts/gravity.rhai"),
    include_str!("../../../assets/scripts/pd_gravity.rhai"),
    include_str!("../../../assets/scripts/task_space.rhai"),
];

/// Words of the contract and of Rhai, with numbers and punctuation that break things.
const WORDS: &[&str] = &[
    "fn",
    "control",
    "(s)",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ";",
    ",",
    ".",
    "let",
    "=",
    "+",
    "-",
    "*",
    "/",
    "%",
    "**",
    "==",
    "if",
    "else",
    "while",
    "loop",
    "break",
    "return",
    "for",
    "in",
    "s",
    "s.q",
    "s.qd",
    "s.q_d",
    "s.qd_d",
    "s.qdd_d",
    "s.wn",
    "s.M",
    "s.C",
    "s.B",
    "s.phi",
    "s.t",
    "s.dt",
    "s.memory",
    "s.memory.x",
    "s.target",
    "s.vertical",
    "s.pen",
    "diag",
    "transpose",
    "inverse",
    "dot",
    "norm",
    "vector",
    "zeros",
    "identity",
    "MAdd",
    "MSub",
    "MMult",
    "DK",
    "IK",
    "dynamics",
    "sin",
    "cos",
    "sqrt",
    "atan2",
    "len",
    "0",
    "1",
    "2",
    "3",
    "-1",
    "0.0",
    "1e308",
    "1e-308",
    "NaN",
    "#{",
    "voltage:",
    "[1.0, 2.0, 3.0]",
    "[0.0, 0.0]",
    "\"x\"",
    "'c'",
    "//",
    "/*",
    "*/",
    "\n",
    " ",
    "u",
    "aq",
    "K0",
    "K1",
    "x",
    "true",
    "false",
    "()",
    "|x|",
    "eval",
    "import",
    "print",
    "debug",
    "throw",
    "try",
    "catch",
    "Fn(\"control\")",
    "call",
];

/// A shipped script with a few edits: a span cut out, a span of another pasted in, or words
/// inserted at random places.
fn mutated() -> impl Strategy<Value = String> {
    let edit = (
        0u8..3,
        any::<prop::sample::Index>(),
        any::<prop::sample::Index>(),
        0usize..40,
        0..WORDS.len(),
    );
    (
        0..SHIPPED.len(),
        0..SHIPPED.len(),
        prop::collection::vec(edit, 1..5),
    )
        .prop_map(|(a, b, edits)| {
            let mut text: Vec<char> = SHIPPED[a].chars().collect();
            let other: Vec<char> = SHIPPED[b].chars().collect();
            for (kind, at, from, len, word) in edits {
                let at = at.index(text.len() + 1);
                match kind {
                    0 => {
                        let end = (at + len).min(text.len());
                        text.drain(at..end);
                    }
                    1 => {
                        let from = from.index(other.len() + 1);
                        let end = (from + len).min(other.len());
                        text.splice(at..at, other[from..end].iter().copied());
                    }
                    _ => {
                        let w: Vec<char> = format!(" {} ", WORDS[word]).chars().collect();
                        text.splice(at..at, w);
                    }
                }
            }
            text.into_iter().collect()
        })
}

/// `fn control(s) { ... }` around a soup of the words (rarely compiles, never makes sense).
fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(WORDS), 0..40)
        .prop_map(|w| format!("fn control(s) {{\n{}\n}}\n", w.join(" ")))
}

/// An expression of the contract's values, functions and operators, well formed but of any
/// type and size: what a student's half-right law looks like.
fn expression() -> impl Strategy<Value = String> {
    let atom = prop::sample::select(vec![
        "s.q",
        "s.qd",
        "s.q_d",
        "s.qd_d",
        "s.qdd_d",
        "s.wn",
        "s.M",
        "s.C",
        "s.B",
        "s.phi",
        "s.t",
        "s.dt",
        "s.target",
        "s.pen",
        "s.vertical",
        "0.0",
        "1.0",
        "-2.5",
        "1e308",
        "3",
        "x",
        "s.memory",
        "[1.0, 2.0, 3.0]",
        "[0.0, 0.0]",
        "zeros(3)",
        "identity(3)",
        "vector(1.0, 2.0, 3.0)",
        "DK(s.q)",
        "IK(0.6, 0.2, 0.0)",
        "IK(5.0, 0.0, 0.0)",
        "dynamics(s.q, s.qd)",
        "()",
    ])
    .prop_map(String::from);
    atom.prop_recursive(4, 24, 3, |inner| {
        let unary = prop::sample::select(vec![
            "diag",
            "transpose",
            "inverse",
            "norm",
            "len",
            "sin",
            "cos",
            "sqrt",
            "-",
        ]);
        let binary = prop::sample::select(vec!["+", "-", "*", "/"]);
        let named = prop::sample::select(vec!["MAdd", "MSub", "MMult", "dot", "atan2"]);
        prop_oneof![
            (unary, inner.clone()).prop_map(|(f, e)| format!("{f}({e})")),
            (inner.clone(), binary, inner.clone()).prop_map(|(a, op, b)| format!("({a} {op} {b})")),
            (named, inner.clone(), inner.clone()).prop_map(|(f, a, b)| format!("{f}({a}, {b})")),
            (inner.clone(), 0i64..4).prop_map(|(e, i)| format!("{e}[{i}]")),
            (inner.clone(), inner).prop_map(|(e, i)| format!("#{{ voltage: {e}, x: {i} }}")),
        ]
    })
}

/// `fn control(s)` of a few `let`s, a memory update and a result, each a random expression.
fn law() -> impl Strategy<Value = String> {
    // The result: any expression, or one of the right size and type (so that the run goes on
    // past the first call).
    let result = prop_oneof![
        expression(),
        prop::sample::select(vec![
            "s.phi",
            "s.M * s.qdd_d + s.phi",
            "MAdd(s.phi, s.B * s.qd)",
            "#{ voltage: [0.0, 0.0, 0.0] }",
            "[0.0, 0.0, 0.0]",
        ])
        .prop_map(String::from),
    ];
    let fine = || {
        prop_oneof![
            expression(),
            prop::sample::select(vec!["s.q", "s.M * s.qd", "0.0", "DK(s.q)", "s.memory"])
                .prop_map(String::from),
        ]
    };
    (fine(), fine(), result, any::<bool>()).prop_map(|(a, b, c, memo)| {
        let memory = if memo { "    s.memory.x = x;\n" } else { "" };
        format!("fn control(s) {{\n    let x = {a};\n    let y = {b};\n{memory}    {c}\n}}\n")
    })
}

/// Line and column of an error must point into the text (a column one past a line's end is
/// where Rhai reports an unexpected end).
fn assert_inside(text: &str, line: usize, col: usize) -> Result<(), TestCaseError> {
    let lines: Vec<&str> = text.split('\n').collect();
    prop_assert!(
        line >= 1 && line <= lines.len().max(1),
        "line {line} of {}",
        lines.len()
    );
    let width = lines.get(line - 1).map_or(0, |l| l.chars().count());
    prop_assert!(
        col >= 1 && col <= width + 2,
        "column {col} of a line of {width}"
    );
    Ok(())
}

fn check(text: &str) -> Result<(), TestCaseError> {
    let start = Instant::now();
    let script = match Script::compile("fuzz.rhai", text) {
        Ok(script) => script,
        Err(e) => {
            prop_assert!(e.is_before_run(), "{e:?}");
            prop_assert!(e.to_string().starts_with("fuzz.rhai:"), "{e}");
            if let ScriptError::Syntax { line, col, .. } = e {
                assert_inside(text, line, col)?;
            }
            return Ok(());
        }
    };
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    match runner.run_for(&mut session, 1.0) {
        Ok(()) => {
            prop_assert!(session.error().is_none());
            prop_assert!(
                session.q().iter().all(|x| x.is_finite()),
                "{:?}",
                session.q()
            );
        }
        Err(RunError::Script(e)) => {
            prop_assert!(!e.is_before_run(), "{e:?}");
            let message = e.to_string();
            prop_assert!(message.starts_with("fuzz.rhai:"), "{message}");
            prop_assert!(message.contains("at t = "), "{message}");
        }
        // A script may drive the plant somewhere the session refuses to go; it says so.
        Err(other) => prop_assert!(!other.to_string().is_empty()),
    }
    prop_assert!(start.elapsed() < TIME_BOUND, "took {:?}", start.elapsed());
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(96)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn a_mutated_shipped_script_compiles_or_says_where_and_runs_or_stops_cleanly(text in mutated()) {
        check(&text)?;
    }

    #[test]
    fn a_law_of_random_expressions_compiles_or_says_where_and_runs_or_stops_cleanly(text in law()) {
        check(&text)?;
    }

    #[test]
    fn a_soup_of_the_contract_s_words_compiles_or_says_where_and_runs_or_stops_cleanly(text in soup()) {
        check(&text)?;
    }
}

/// The generators reach every side: some texts compile and some do not; of the random laws
/// some run and many stop at a call.
#[test]
fn the_mutations_leave_some_scripts_whole_and_break_others() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (mut compiled, mut refused) = (0, 0);
    for _ in 0..200 {
        let text = mutated().new_tree(&mut runner).unwrap().current();
        match Script::compile("fuzz.rhai", &text) {
            Ok(_) => compiled += 1,
            Err(_) => refused += 1,
        }
    }
    assert!(
        compiled >= 10 && refused >= 10,
        "compiled {compiled}, refused {refused}"
    );
    // The random laws compile and then either run or stop at a call.
    let (mut ran, mut stopped) = (0, 0);
    for _ in 0..100 {
        let text = law().new_tree(&mut runner).unwrap().current();
        let Ok(script) = Script::compile("fuzz.rhai", &text) else {
            continue;
        };
        let mut session = Scenario::default().build().unwrap();
        match ScriptRunner::new(script, &session, &[5.0; 3]).run_for(&mut session, 0.1) {
            Ok(()) => ran += 1,
            Err(_) => stopped += 1,
        }
    }
    assert!(
        ran >= 10 && stopped >= 20,
        "compiled {compiled}, refused {refused}; ran {ran}, stopped {stopped}"
    );
}
