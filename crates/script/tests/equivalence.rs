//! Scripts against the built-in controllers: the same scenario run by the built-in controller
//! and by the script gives the same log, so the same metrics (to 1e-9).
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::{
    CircleSpec, ControllerKind, ControllerSpec, ReferenceSpec, RobotPreset, Scenario,
};
use idlab_core::sim::metrics::{metrics, Metrics};
use idlab_script::{Script, ScriptRunner};

/// How close the script's run must be to the built-in's (final and RMS errors, rad or m).
const SAME_RUN: f64 = 1e-9;

/// The issue's example, as written.
const EXAMPLE: &str = r#"
fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
"#;

fn shipped(name: &str) -> String {
    let path = format!("{}/../../assets/scripts/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap()
}

fn wn_of(s: &Scenario) -> Vec<f64> {
    s.controller.wn.clone().unwrap_or_else(|| vec![5.0; 3])
}

fn built_in(s: &Scenario) -> Metrics {
    let session = s.run().unwrap();
    assert!(session.error().is_none(), "{:?}", session.error());
    metrics(&session)
}

fn scripted(s: &Scenario, source: &str) -> Metrics {
    let script = Script::compile("test.rhai", source).unwrap();
    let mut session = s.build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &wn_of(s));
    runner.run_for(&mut session, s.duration_s).unwrap();
    metrics(&session)
}

fn assert_same(a: &Metrics, b: &Metrics, what: &str) {
    assert_eq!(a.steps, b.steps, "{what}: steps");
    for (name, x, y) in [
        ("final error", &a.final_error, &b.final_error),
        ("RMS error", &a.rms_error, &b.rms_error),
        ("max |error|", &a.max_abs_error, &b.max_abs_error),
        ("max |u|", &a.max_abs_u, &b.max_abs_u),
    ] {
        for k in 0..x.len() {
            assert!(
                (x[k] - y[k]).abs() <= SAME_RUN,
                "{what}: {name} of joint {}: built-in {} script {}",
                k + 1,
                x[k],
                y[k]
            );
        }
    }
    match (a.path_rms_error_m, b.path_rms_error_m) {
        (Some(x), Some(y)) => assert!((x - y).abs() <= SAME_RUN, "{what}: path {x} {y}"),
        (None, None) => {}
        other => panic!("{what}: path error {other:?}"),
    }
}

fn with(kind: ControllerKind, robot: RobotPreset, reference: ReferenceSpec) -> Scenario {
    Scenario {
        robot,
        reference,
        controller: ControllerSpec {
            kind,
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    }
}

fn circle() -> ReferenceSpec {
    ReferenceSpec::Circle(CircleSpec {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    })
}

#[test]
fn the_issues_example_gives_the_built_in_computed_torque_run() {
    let s = Scenario::default();
    assert_same(&built_in(&s), &scripted(&s, EXAMPLE), "default scenario");
}

#[test]
fn the_shipped_solution_gives_the_built_in_computed_torque_run_on_both_robots() {
    let source = shipped("computed_torque.rhai");
    for robot in [RobotPreset::ScaraHorizontal, RobotPreset::ScaraVertical] {
        for reference in [ReferenceSpec::default(), circle()] {
            let s = Scenario {
                duration_s: 3.0,
                ..with(ControllerKind::ComputedTorque, robot, reference)
            };
            assert_same(&built_in(&s), &scripted(&s, &source), robot.name());
        }
    }
}

#[test]
fn the_shipped_solution_matches_at_a_1_ms_period_and_another_wn() {
    let mut s = Scenario {
        control_period_s: 0.001,
        duration_s: 1.0,
        ..Scenario::default()
    };
    s.controller.wn = Some(vec![8.0, 3.0, 5.0]);
    assert_same(
        &built_in(&s),
        &scripted(&s, &shipped("computed_torque.rhai")),
        "1 ms",
    );
}

#[test]
fn the_shipped_gravity_pd_and_task_space_scripts_give_their_built_in_runs() {
    for (file, kind) in [
        ("gravity.rhai", ControllerKind::Gravity),
        ("pd_gravity.rhai", ControllerKind::PdGravity),
        ("task_space.rhai", ControllerKind::TaskSpace),
    ] {
        for reference in [ReferenceSpec::default(), circle()] {
            let s = Scenario {
                duration_s: 3.0,
                ..with(kind, RobotPreset::ScaraVertical, reference)
            };
            assert_same(&built_in(&s), &scripted(&s, &shipped(file)), file);
        }
    }
}

#[test]
fn the_comparison_sees_a_slightly_different_law() {
    // K1 = 2.02 wn instead of 2 wn: damping 1% off must not pass for the built-in's run.
    let s = Scenario::default();
    let off = EXAMPLE.replace("2.0 * diag", "2.02 * diag");
    let (a, b) = (built_in(&s), scripted(&s, &off));
    let worst = (0..3)
        .map(|k| (a.rms_error[k] - b.rms_error[k]).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1e3 * SAME_RUN, "RMS errors differ by only {worst}");
}
