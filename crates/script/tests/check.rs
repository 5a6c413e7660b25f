//! The guide's checks: the shipped solution passes them all, the starting point fails the
//! ones that need inverse dynamics, a computed-torque script fails gravity-only's step 4.
#![allow(clippy::unwrap_used)]

use idlab_script::check::{all_passed, run_guide, CheckResult, GuideScripts, Source};
use idlab_script::ScriptError;

fn shipped(name: &str) -> String {
    let path = format!("{}/../../assets/scripts/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

fn grade(control: &str, gravity: Option<&str>) -> Vec<CheckResult> {
    let (c, g) = (shipped(control), gravity.map(shipped));
    run_guide(&GuideScripts {
        control: Source {
            name: control,
            text: &c,
        },
        gravity: gravity
            .zip(g.as_deref())
            .map(|(name, text)| Source { name, text }),
    })
    .unwrap()
}

fn failed(results: &[CheckResult]) -> Vec<&'static str> {
    results.iter().filter(|r| !r.passed).map(|r| r.id).collect()
}

#[test]
fn the_shipped_solution_and_gravity_script_pass_every_check() {
    let results = grade("computed_torque.rhai", Some("gravity.rhai"));
    assert!(
        all_passed(&results),
        "failed: {:?}\n{results:#?}",
        failed(&results)
    );
    let steps: Vec<&str> = results.iter().map(|r| r.step).collect();
    for step in ["2c", "2d", "3c", "3d", "3e", "4"] {
        assert!(steps.contains(&step), "no check of step {step}");
    }
    // Every check shows its measured number beside its threshold.
    for r in &results {
        let m = r.measured.unwrap();
        assert!(m.is_finite() && r.threshold.is_finite(), "{r:?}");
    }
}

#[test]
fn the_starting_point_fails_the_inverse_dynamics_and_gravity_checks() {
    let results = grade("starting_point.rhai", Some("starting_point.rhai"));
    let failed = failed(&results);
    for id in [
        "2c-set-point",
        "2d-critical-damping",
        "3c-set-point",
        "3d-critical-damping",
        "3e-beats-pid",
        "4-horizontal-holds",
        "4-vertical-holds",
        "4-vertical-stays",
    ] {
        assert!(failed.contains(&id), "{id} passed: {results:#?}");
    }
    assert!(!all_passed(&results));
}

#[test]
fn a_script_that_pulls_back_to_the_set_point_fails_stays_where_pushed() {
    let results = grade("computed_torque.rhai", Some("computed_torque.rhai"));
    let failed = failed(&results);
    assert_eq!(
        failed,
        ["4-horizontal-stays", "4-vertical-stays"],
        "{results:#?}"
    );
    // Its hint says so, and so does PD plus gravity's.
    for law in ["computed_torque.rhai", "pd_gravity.rhai"] {
        let results = grade("computed_torque.rhai", Some(law));
        for r in results.iter().filter(|r| !r.passed) {
            let hint = r.hint.as_ref().unwrap();
            assert_eq!(
                hint.cause.map(|c| c.id()),
                Some("pulls-back"),
                "{law}: {r:#?}"
            );
            assert!(hint.text.contains("u = phi(q) alone"), "{}", hint.text);
        }
    }
}

/// Step 4's hints speak of u = phi: a gravity-only law that commands nothing is told so, with
/// the pen axis' drift in mm (not deg).
#[test]
fn a_gravity_script_with_no_torque_is_told_what_step_4_wants() {
    let results = grade("computed_torque.rhai", Some("starting_point.rhai"));
    let holds = results
        .iter()
        .find(|r| r.id == "4-horizontal-holds")
        .unwrap();
    assert!(!holds.passed);
    assert!(
        holds.note.starts_with("joint 3 (pen axis) drifts"),
        "{}",
        holds.note
    );
    assert!(holds.note.contains(" mm "), "{}", holds.note);
    let hint = holds.hint.as_ref().unwrap();
    assert_eq!(hint.cause.map(|c| c.id()), Some("zero-torque"));
    assert!(
        hint.text.contains("step 4's law is u = phi(q)"),
        "{}",
        hint.text
    );
}

#[test]
fn without_a_gravity_script_step_4_is_not_graded() {
    let results = grade("computed_torque.rhai", None);
    assert!(results.iter().all(|r| r.step != "4"));
    assert!(all_passed(&results), "{results:#?}");
}

#[test]
fn a_script_that_does_not_compile_is_an_error_before_any_run() {
    let e = run_guide(&GuideScripts {
        control: Source {
            name: "bad.rhai",
            text: "fn control(s) { s.phi + }",
        },
        gravity: None,
    })
    .unwrap_err();
    assert!(matches!(e, ScriptError::Syntax { .. }), "{e:?}");
}

#[test]
fn a_run_that_stops_fails_its_checks_with_the_error_as_note() {
    let text = "fn control(s) { if s.t > 1.0 { loop {} } s.phi }";
    let results = run_guide(&GuideScripts {
        control: Source {
            name: "late.rhai",
            text,
        },
        gravity: None,
    })
    .unwrap();
    let set_point = results.iter().find(|r| r.id == "2c-set-point").unwrap();
    assert!(!set_point.passed && set_point.measured.is_none());
    assert!(
        set_point.note.contains("late.rhai:1:"),
        "{}",
        set_point.note
    );
    assert!(
        set_point.note.contains("endless loop"),
        "{}",
        set_point.note
    );
}
