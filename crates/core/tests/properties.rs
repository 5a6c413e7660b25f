//! Property tests of hostile input: mutated robot files and scenarios, random sheet sessions.
//! Nothing panics; what is accepted runs to a finite state or stops with an error that says
//! why; a refused edit changes nothing. `cargo xtask test` runs the default number of cases;
//! `cargo xtask fuzz` runs many more (PROPTEST_CASES). Failing inputs are kept by proptest in
//! `tests/properties.proptest-regressions` and replayed first.
#![allow(clippy::unwrap_used)]

use idlab_core::json::robot_from_json;
use idlab_core::lab::scenario::Scenario;
use idlab_core::lab::{Button, Cell, Lab, Switch};
use idlab_core::{all_terms, forward_dynamics, forward_kinematics, rnea, Workspace};
use proptest::prelude::*;

const SCARA: &str = include_str!("../../../assets/robots/scara-vertical.json");
const PUMA: &str = include_str!("../../../assets/robots/puma560.json");

/// Numbers a hostile file writes: extremes, tiny, negative, and ordinary ones.
fn hostile_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e-300".to_string()),
        Just("5e-324".to_string()),
        Just("1e309".to_string()),
        Just("\"3\"".to_string()),
        Just("null".to_string()),
        Just("[]".to_string()),
        (-1e3f64..1e3).prop_map(|v| format!("{v}")),
    ]
}

/// The text with its `k`-th number replaced.
fn replace_number(text: &str, k: usize, with: &str) -> String {
    let bytes = text.as_bytes();
    let mut starts = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let prev = if i == 0 { b' ' } else { bytes[i - 1] };
        if (c.is_ascii_digit() || c == b'-') && matches!(prev, b' ' | b':' | b'[' | b',') {
            let mut j = i + 1;
            while j < bytes.len()
                && matches!(bytes[j], b'0'..=b'9' | b'.' | b'e' | b'E' | b'-' | b'+')
            {
                j += 1;
            }
            starts.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    if starts.is_empty() {
        return text.to_string();
    }
    let (a, b) = starts[k % starts.len()];
    format!("{}{}{}", &text[..a], with, &text[b..])
}

fn check_robot_text(text: &str, state: f64) {
    let Ok(robot) = robot_from_json(text) else {
        return;
    };
    let n = robot.dof();
    let q: Vec<f64> = (0..n).map(|k| state * (k as f64 + 1.0)).collect();
    let mut ws = Workspace::new(&robot);
    all_terms(&robot, &mut ws, &q, &q);
    // Accepted numbers keep the model finite at a bounded state.
    assert!(
        ws.m.iter().all(|v| v.is_finite()),
        "M not finite for {text}"
    );
    assert!(ws.phi.iter().all(|v| v.is_finite()), "phi not finite");
    forward_kinematics(&robot, &mut ws, &q);
    rnea(&robot, &mut ws, &q, &q);
    assert!(ws.tau.iter().all(|v| v.is_finite()), "tau not finite");
    // Forward dynamics answers or says why; it never panics.
    let _answer = forward_dynamics(&robot, &mut ws, &q, &q, &q);
}

proptest! {
    #[test]
    fn mutated_robot_files_are_refused_or_stay_finite(
        k in 0usize..400,
        with in hostile_number(),
        puma in any::<bool>(),
        state in -3.0f64..3.0,
    ) {
        let base = if puma { PUMA } else { SCARA };
        check_robot_text(&replace_number(base, k, &with), state);
    }

    #[test]
    fn mutated_scenarios_build_and_run_or_say_why(
        dt in prop_oneof![Just(1e-9), Just(1e-5), Just(1e-3), Just(0.02), Just(-1.0)],
        period in prop_oneof![Just(1e-9), Just(0.01), Just(0.04), Just(2.0)],
        duration in prop_oneof![Just(0.2), Just(1e12), Just(0.0)],
        wn in prop_oneof![Just(5.0), Just(1e200), Just(-1.0), Just(1e-300)],
        kind in prop_oneof![Just("pid"), Just("computed-torque"), Just("gravity"), Just("pd-gravity"), Just("task-space")],
        payload in prop_oneof![Just(0.0), Just(1e308), Just(0.5)],
        target in prop_oneof![Just("[0.6, 0.4, 0]"), Just("[1e300, 0, 0]"), Just("[0.6, 0.2, -0.075]")],
    ) {
        let text = format!(
            r#"{{"dt_s": {dt}, "control_period_s": {period}, "duration_s": {duration},
                 "controller": {{"kind": "{kind}", "wn": [{wn}, {wn}, {wn}]}},
                 "plant": {{"payload_kg": {payload}}}, "reference": {{"target": {target}}}}}"#
        );
        let Ok(s) = Scenario::from_json(&text) else { return Ok(()); };
        if let Ok(mut session) = s.build() {
            let run = session.run_for(s.duration_s.min(0.2));
            prop_assert!(
                run.is_err() || session.q().iter().all(|v| v.is_finite()),
                "a run that says nothing ends finite"
            );
        }
    }

    #[test]
    fn a_student_at_random_never_breaks_the_sheet(
        actions in prop::collection::vec((0usize..1000, 0usize..12, -1e6f64..1e6), 1..40),
    ) {
        let mut lab = Lab::new();
        let texts = ["abc", "", "NaN", "inf", "1e308", "-0", " 7.5 ", "0x10"];
        for (what, pick, number) in actions {
            match what % 5 {
                0 => {
                    let cell = Cell::ALL[pick % Cell::ALL.len()];
                    let text = if pick < 8 { texts[pick].to_string() } else { format!("{number}") };
                    let before = lab.cells().clone();
                    if lab.set_cell(cell, &text).is_err() {
                        prop_assert_eq!(lab.cells(), &before, "a refused edit changes nothing");
                    }
                }
                1 => {
                    let _answer = lab.press(Button::ALL[(pick + what) % Button::ALL.len()]);
                }
                2 => {
                    let _answer = lab.set_switch(Switch::ALL[pick % 3], number > 0.0);
                }
                3 => {
                    if lab.advance(0.05).is_err() {
                        lab.reset();
                    }
                }
                _ => {
                    let r = lab.readouts();
                    if lab.session().error().is_none() {
                        prop_assert!(r.q.iter().all(|v| v.is_finite()));
                        prop_assert!(r.m.iter().flatten().all(|v| v.is_finite()));
                    }
                }
            }
        }
    }
}
