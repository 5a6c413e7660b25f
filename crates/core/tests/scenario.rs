//! Scenario files: defaults, JSON shapes and round trips, errors that name their field, and
//! what a built session holds.
#![allow(clippy::unwrap_used)]

use idlab_core::algorithm::scara_ik::Elbow;
use idlab_core::control::{Controller, Derivative, PidGains};
use idlab_core::lab::scenario::*;
use idlab_core::presets::{self, Orientation, PlantOptions};

fn error_of(s: &Scenario) -> ScenarioError {
    match s.build() {
        Ok(_) => panic!("{s:?} should not build"),
        Err(e) => e,
    }
}

#[test]
fn the_default_builds_the_lab_set_point() {
    let s = Scenario::default();
    let session = s.build().unwrap();
    assert_eq!(session.plant().name(), "scara-vertical");
    assert!(matches!(session.controller(), Controller::ComputedTorque(c) if c.wn == [5.0; 3]));
    assert_eq!(session.config().control_period_s, 0.04);
    // SimTwo's plant: g = 9.81 with friction; the model: the script's 9.8.
    assert!((session.plant().gravity().norm() - 9.81).abs() < 1e-12);
    assert!((session.model().gravity().norm() - 9.8).abs() < 1e-12);
    assert_eq!(session.plant().links()[0].motor.coulomb, 0.03);
}

#[test]
fn an_empty_object_is_the_default_and_json_round_trips() {
    assert_eq!(Scenario::from_json("{}").unwrap(), Scenario::default());
    let s = Scenario {
        description: Some("circle".into()),
        robot: RobotPreset::ScaraHorizontal,
        exact_model: true,
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            gains: GainSet::CriticallyDamped,
            kd: Some(vec![1.0, 2.0, 0.5]),
            derivative: Some(Derivative::PhysicsStep),
            ..ControllerSpec::default()
        },
        reference: ReferenceSpec::Circle(CircleSpec {
            center: [0.6, 0.2],
            z: 0.0,
            radius: 0.15,
            period_s: 4.0,
        }),
        elbow: Elbow::Positive,
        ..Scenario::default()
    };
    assert_eq!(Scenario::from_json(&s.to_json().unwrap()).unwrap(), s);
}

#[test]
fn json_names_and_shapes() {
    let s = Scenario::from_json(
        r#"{"robot": "scara-horizontal", "plant": {"payload_kg": 0.1},
            "controller": {"kind": "pd-gravity", "wn": [2, 3, 4]},
            "reference": {"path": {"points": [[0.6, 0.4, 0], [0.7, 0.3, 0]]}},
            "elbow": "positive", "q0": [0.1, -0.2, 0]}"#,
    )
    .unwrap();
    assert_eq!(s.robot, RobotPreset::ScaraHorizontal);
    assert_eq!(s.plant.payload_kg, 0.1);
    assert_eq!(s.plant.g, 9.81, "the rest of plant keeps its defaults");
    assert_eq!(s.controller.kind, ControllerKind::PdGravity);
    assert!(matches!(&s.reference, ReferenceSpec::Path(p) if p.speed == DEFAULT_PATH_SPEED));
    let session = s.build().unwrap();
    assert!((session.plant().links()[2].mass - 0.2).abs() < 1e-12);
    assert!((session.model().links()[2].mass - 0.1).abs() < 1e-12);
}

#[test]
fn unknown_keys_are_named() {
    for (text, key) in [
        (r#"{"durtion_s": 3}"#, "durtion_s"),
        (
            r#"{"controller": {"kind": "pid", "gain": "simtwo"}}"#,
            "gain",
        ),
        (r#"{"plant": {"friction": true}}"#, "friction"),
        (
            r#"{"reference": {"circle": {"center": [0.6, 0.2], "radius": 0.1, "period_s": 4, "r": 1}}}"#,
            "r",
        ),
    ] {
        let e = Scenario::from_json(text).unwrap_err().to_string();
        assert!(
            e.contains(key) && e.contains("unknown field"),
            "{text}: {e}"
        );
    }
    let e = Scenario::from_json(r#"{"reference": {"square": 1}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("square"), "{e}");
    let e = Scenario::from_json(r#"{"controller": {"kind": "lqr"}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lqr"), "{e}");
}

#[test]
fn bad_values_name_their_field() {
    let circle = |radius, period_s| {
        ReferenceSpec::Circle(CircleSpec {
            center: [0.6, 0.2],
            z: 0.0,
            radius,
            period_s,
        })
    };
    let cases: Vec<(Scenario, &str)> = vec![
        (
            Scenario {
                duration_s: -1.0,
                ..Scenario::default()
            },
            "duration_s must be",
        ),
        (
            Scenario {
                duration_s: 1e4,
                ..Scenario::default()
            },
            "duration_s must be",
        ),
        (
            Scenario {
                control_period_s: 0.0,
                ..Scenario::default()
            },
            "control_period_s must be",
        ),
        (
            Scenario {
                dt_s: f64::NAN,
                ..Scenario::default()
            },
            "dt_s must be",
        ),
        (
            Scenario {
                q0: vec![0.0; 2],
                ..Scenario::default()
            },
            "q0 has 2 values, expected 3",
        ),
        (
            Scenario {
                reference: circle(-0.1, 4.0),
                ..Scenario::default()
            },
            "reference.circle.radius must be a finite number > 0, got -0.1",
        ),
        (
            Scenario {
                reference: circle(0.1, 0.0),
                ..Scenario::default()
            },
            "reference.circle.period_s must be",
        ),
        (
            Scenario {
                reference: circle(0.5, 4.0),
                ..Scenario::default()
            },
            "reference.circle: circle point",
        ),
        (
            Scenario {
                reference: ReferenceSpec::Target([1.2, 0.0, 0.0]),
                ..Scenario::default()
            },
            "reference.target: set point (1.2, 0, 0) m is unreachable",
        ),
        (
            Scenario {
                reference: ReferenceSpec::Joint(vec![0.0]),
                ..Scenario::default()
            },
            "reference.joint has 1 values",
        ),
        (
            Scenario {
                reference: ReferenceSpec::Path(PathSpec {
                    points: vec![[0.6, 0.4, 0.0], [0.1, 0.0, 0.0]],
                    speed: 0.1,
                }),
                ..Scenario::default()
            },
            "reference.path: point 2 (0.1, 0, 0) m is unreachable",
        ),
        (
            Scenario {
                reference: ReferenceSpec::Path(PathSpec {
                    points: vec![[0.6, 0.4, 0.0]],
                    speed: 0.1,
                }),
                ..Scenario::default()
            },
            "reference.path.points: a path needs at least 2 points",
        ),
        (
            Scenario {
                reference: ReferenceSpec::Path(PathSpec {
                    points: vec![[0.6, 0.4, 0.0], [0.7, 0.3, 0.0]],
                    speed: 0.0,
                }),
                ..Scenario::default()
            },
            "reference.path.speed must be",
        ),
        (
            Scenario {
                controller: ControllerSpec {
                    wn: Some(vec![5.0, 5.0]),
                    ..ControllerSpec::default()
                },
                ..Scenario::default()
            },
            "controller.wn has 2 values, expected 3",
        ),
        (
            Scenario {
                controller: ControllerSpec {
                    wn: Some(vec![5.0, -5.0, 5.0]),
                    ..ControllerSpec::default()
                },
                ..Scenario::default()
            },
            "controller.wn must be a finite number > 0, got -5",
        ),
        (
            Scenario {
                controller: ControllerSpec {
                    kind: ControllerKind::Pid,
                    kp: Some(vec![1.0, f64::INFINITY, 1.0]),
                    ..ControllerSpec::default()
                },
                ..Scenario::default()
            },
            "controller.kp must be",
        ),
        (
            Scenario {
                plant: PlantOptions {
                    payload_kg: -0.1,
                    ..PlantOptions::default()
                },
                ..Scenario::default()
            },
            "plant.payload_kg must be",
        ),
        (
            Scenario {
                exact_model: true,
                plant: PlantOptions {
                    payload_kg: 0.1,
                    ..PlantOptions::default()
                },
                ..Scenario::default()
            },
            "plant.payload_kg: exact_model",
        ),
    ];
    for (s, expected) in cases {
        let e = error_of(&s).to_string();
        assert!(
            e.starts_with(expected),
            "{e:?} should start with {expected:?}"
        );
    }
}

#[test]
fn pid_gains_and_options() {
    let s = Scenario {
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    };
    // The default PID is the scene's as the lab ran it: Kd (25, 50, 1) per sample.
    let session = s.build().unwrap();
    let model = presets::scara_model(Orientation::Vertical);
    assert!(
        matches!(session.controller(), Controller::Pid(p) if p.gains == PidGains::simtwo() && p.derivative == Derivative::PerSample)
    );
    // The PID samples (and the log records) every 10 ms, and the log keeps the whole run.
    let run = s.run().unwrap();
    assert_eq!(run.log().len(), 500);
    assert_eq!(run.log().row(0)[0], 0.0, "the first sample is still there");
    let last = run.log().row(run.log().len() - 1)[0];
    assert!((last - 4.99).abs() < 1e-9, "last sample at {last} s");

    let s = Scenario {
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            gains: GainSet::Simtwo,
            ki: Some(vec![0.5, 0.5, 0.5]),
            derivative: Some(Derivative::PhysicsStep),
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    };
    let session = s.build().unwrap();
    match session.controller() {
        Controller::Pid(p) => {
            assert_eq!(p.gains.kd, [25.0, 50.0, 1.0]);
            assert_eq!(p.gains.ki, [0.5; 3]);
            assert_eq!(p.derivative, Derivative::PhysicsStep);
        }
        other => panic!("{other:?}"),
    }
    // Explicit Kp with the critically damped set: Kd follows it, and the set's derivative is
    // the textbook one unless the file names another.
    let s = Scenario {
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            gains: GainSet::CriticallyDamped,
            kp: Some(vec![6.0, 8.0, 10.0]),
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    };
    let expected = PidGains::critically_damped(&model, &[6.0, 8.0, 10.0], &[0.0; 3]);
    assert!(
        matches!(s.build().unwrap().controller(), Controller::Pid(p) if p.gains == expected && p.derivative == Derivative::Textbook)
    );
}

#[test]
fn exact_model_plant_equals_the_model() {
    let s = Scenario {
        exact_model: true,
        ..Scenario::default()
    };
    let session = s.build().unwrap();
    assert_eq!(session.plant().gravity(), session.model().gravity());
    assert!(session
        .plant()
        .links()
        .iter()
        .all(|l| l.motor.coulomb == 0.0));
}

#[test]
fn the_log_holds_the_whole_run() {
    let s = Scenario {
        duration_s: 0.4,
        control_period_s: 0.01,
        ..Scenario::default()
    };
    let session = s.run().unwrap();
    assert!(session.error().is_none());
    assert_eq!(session.log().len(), 40);
    assert_eq!(session.steps(), 400);
    assert_eq!(session.log().row(0)[0], 0.0);
}

#[test]
fn the_default_run_keeps_every_control_sample() {
    let session = Scenario::default().run().unwrap();
    // 5 s at 40 ms: 125 samples, the first at t = 0.
    assert_eq!(session.log().len(), 125);
    assert_eq!(session.log().row(0)[0], 0.0);
}

#[test]
fn the_duration_rule_states_the_bound_in_force() {
    assert_eq!(DURATION_RULE, format!("in (0, {MAX_DURATION_S}] s"));
    let s = Scenario {
        duration_s: MAX_DURATION_S * 1.01,
        ..Scenario::default()
    };
    let e = s.build().unwrap_err();
    assert_eq!(e.field(), Some("duration_s"));
}

#[test]
fn names_parse_back_and_unknown_ones_list_the_accepted() {
    for k in ControllerKind::ALL {
        assert_eq!(k.name().parse::<ControllerKind>().unwrap(), *k);
        assert!(ControllerKind::NAMES.contains(k.name()));
    }
    for r in RobotPreset::ALL {
        assert_eq!(r.name().parse::<RobotPreset>().unwrap(), *r);
    }
    let e = "pd".parse::<ControllerKind>().unwrap_err();
    assert_eq!(e.field(), Some("controller.kind"));
    assert!(e.to_string().contains("computed-torque"), "{e}");
}

#[test]
fn the_documented_scenario_runs_as_described() {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/file-formats.md");
    let text = std::fs::read_to_string(path).unwrap();
    let fence = "```json scenario\n";
    let start = text.find(fence).expect("a scenario example") + fence.len();
    let len = text[start..].find("```").unwrap();
    let s = Scenario::from_json(&text[start..start + len]).unwrap();
    assert_eq!(s.robot, RobotPreset::ScaraVertical);
    assert_eq!(s.plant.payload_kg, 0.02);
    assert_eq!(s.plant.g, PlantOptions::default().g, "g keeps its default");
    let session = s.run().unwrap();
    assert!(session.error().is_none());
    // 2 s at 10 ms.
    assert_eq!(session.log().len(), 200);
}

#[test]
fn json_errors_name_the_field_where_the_text_goes_wrong() {
    for (text, field) in [
        (r#"{"duration_s":"3"}"#, "duration_s"),
        (r#"{"controller": {"wn": [5, "x", 5]}}"#, "controller.wn[1]"),
        (
            r#"{"reference": {"circle": {"center": [0.6, 0.2], "radius": "big", "period_s": 4}}}"#,
            "reference.circle.radius",
        ),
    ] {
        let e = Scenario::from_json(text).unwrap_err();
        assert!(e.to_string().contains(field), "{text}: {e}");
    }
}

#[test]
fn values_past_the_bounds_are_refused_by_field() {
    use idlab_core::bounds;
    for (text, field) in [
        (r#"{"dt_s": 1e-9, "control_period_s": 1e-9}"#, "dt_s"),
        (
            r#"{"dt_s": 1e-5, "control_period_s": 1e-5, "duration_s": 600}"#,
            "duration_s",
        ),
        (r#"{"controller": {"wn": [1e200, 5, 5]}}"#, "controller.wn"),
        (
            r#"{"controller": {"kind": "pid", "kp": [1e9, 4, 5]}}"#,
            "controller.kp",
        ),
        (r#"{"plant": {"payload_kg": 1e308}}"#, "plant.payload_kg"),
        (r#"{"plant": {"g": 1e308}}"#, "plant.g"),
        (
            r#"{"reference": {"joint": [1e300, 0, 0]}}"#,
            "reference.joint[0]",
        ),
        (
            r#"{"reference": {"joint": [0, 0, 5]}}"#,
            "reference.joint[2]",
        ),
        (r#"{"q0": [0, 0, 5]}"#, "q0[2]"),
        (
            r#"{"reference": {"circle": {"center": [0.6, 0.2], "radius": 0.1, "period_s": 1e-300}}}"#,
            "reference.circle.period_s",
        ),
    ] {
        let e = Scenario::from_json(text).unwrap().build().unwrap_err();
        assert!(
            e.field().is_some_and(|f| f.starts_with(field)),
            "{text}: field {:?}, {e}",
            e.field()
        );
    }
    // The bounds themselves are in force, not only the examples.
    let ok = Scenario {
        controller: ControllerSpec {
            wn: Some(vec![bounds::WN_MAX; 3]),
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    };
    assert!(ok.build().is_ok(), "wn = WN_MAX is allowed");
}

#[test]
fn a_session_given_joint_speeds_starts_moving_with_them_and_bad_speeds_are_refused() {
    // Under the joint PIDs (computed torque feeds B qd forward, which the plant's braking
    // current, slew-limited from 0 A, does not yet meet in the first millisecond: see
    // docs/simtwo-engine.md).
    let s = Scenario {
        robot: RobotPreset::ScaraHorizontal,
        q0: vec![0.3, -0.5, 0.05],
        controller: ControllerSpec {
            kind: ControllerKind::Pid,
            ..ControllerSpec::default()
        },
        ..Scenario::default()
    };
    let mut session = s.build().unwrap();
    let qd = [0.8, -1.2, 0.01];
    session.set_joint_speeds(&qd).unwrap();
    assert_eq!(session.qd(), qd);
    assert_eq!(session.q(), [0.3, -0.5, 0.05]);
    // Refused, the speeds kept: a wrong count, a NaN, a speed past the divergence bound.
    let e = session.set_joint_speeds(&[1.0, 2.0]).unwrap_err();
    assert!(e.to_string().contains("speeds"), "{e}");
    for bad in [f64::NAN, f64::INFINITY, 1e12] {
        assert!(session.set_joint_speeds(&[0.0, bad, 0.0]).is_err(), "{bad}");
        assert_eq!(session.qd(), qd);
    }
    // One millisecond on, each joint has moved qd dt (within 2 %) more than the same session's
    // joints at rest.
    let mut at_rest = s.build().unwrap();
    let dt = session.config().dt_s;
    session.step().unwrap();
    at_rest.step().unwrap();
    for k in 0..3 {
        let moved = session.q()[k] - at_rest.q()[k];
        assert!(
            (moved - qd[k] * dt).abs() < 0.02 * (qd[k] * dt).abs(),
            "joint {}: moved {moved} more, qd dt {}",
            k + 1,
            qd[k] * dt
        );
    }
}
