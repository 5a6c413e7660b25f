//! The reliability review's latent panics in the core's public API (L6), one regression test
//! each: a value the CLI and the page never pass, handed in by an engineer who reuses the core,
//! gives an error or a defined result, never a panic.
#![allow(clippy::unwrap_used)]

use idlab_core::model::bounds;
use idlab_core::presets::{self, Orientation, PlantOptions};
use idlab_core::reference::{Reference, ReferenceSample, TaskPath};
use idlab_core::scara_ik::{Elbow, Scara};
use idlab_core::{voltage_drive, Motor, Workspace};

#[test]
fn a_plant_with_a_gravity_that_is_not_a_number_is_an_error() {
    for g in [f64::NAN, f64::INFINITY, 1e308, bounds::G_MAX * 2.0] {
        let options = PlantOptions {
            g,
            ..PlantOptions::default()
        };
        let e = presets::scara_plant(Orientation::Vertical, options).unwrap_err();
        assert!(e.to_string().contains("gravity"), "g = {g}: {e}");
    }
    let fine = PlantOptions::default();
    assert!(presets::scara_plant(Orientation::Vertical, fine).is_ok());
}

#[test]
fn the_motor_drive_passes_a_bad_previous_current_or_step_through_without_a_panic() {
    let m = Motor::SIMTWO;
    // Finite inputs: the limits hold (24 V, 20 A, 0.5 A per 1 ms from the previous current).
    let out = voltage_drive(&m, 100.0, 0.0, 0.0, 1e-3);
    assert_eq!(out.voltage, m.v_max);
    assert!((out.current - 0.5).abs() < 1e-12, "{}", out.current);
    // An unknown previous current leaves the slew limit out; the supply and current limits
    // still hold.
    let out = voltage_drive(&m, 100.0, 0.0, f64::NAN, 1e-3);
    assert_eq!(out.current, m.i_max, "{out:?}");
    // A NaN speed gives a NaN torque, which the session's state check reports.
    assert!(voltage_drive(&m, 1.0, f64::NAN, 0.0, 1e-3).torque.is_nan());
    // A negative step (a time going backwards) is not a panic either.
    let out = voltage_drive(&m, 1.0, 0.0, 0.0, -1e-3);
    assert!(out.current.is_finite(), "{out:?}");
    // An inconsistent hand-made motor (negative limits) neither.
    let odd = Motor {
        v_max: -1.0,
        i_max: f64::NAN,
        ..m
    };
    let _ = voltage_drive(&odd, 1.0, 0.0, 0.0, 1e-3);
}

#[test]
fn a_hand_built_polyline_too_short_for_its_segments_holds_its_first_point() {
    let model = presets::scara_model(Orientation::Horizontal);
    let scara = Scara::from_robot(&model).unwrap();
    let mut ws = Workspace::new(&model);
    let mut out = ReferenceSample::new(3);
    for (points, times) in [
        (vec![], vec![]),
        (vec![[0.6, 0.2, 0.0]], vec![0.0]),
        (vec![[0.6, 0.2, 0.0], [0.5, 0.3, 0.0]], vec![0.0]),
        (vec![[0.6, 0.2, 0.0], [0.5, 0.3, 0.0]], vec![]),
    ] {
        let first = points.first().copied();
        let reference = Reference::Task {
            path: TaskPath::Polyline {
                points,
                speed: 0.1,
                times,
            },
            elbow: Elbow::Positive,
            scara,
        };
        for t in [0.0, 1.0, 100.0] {
            reference.sample(&model, &mut ws, t, &mut out);
            if let Some(p) = first {
                assert_eq!(reference.task_point(t), Some(p));
            }
        }
    }
    // A whole polyline still moves: the checked constructor's path reaches its end.
    let path = TaskPath::Polyline {
        points: vec![[0.6, 0.2, 0.0], [0.5, 0.3, 0.0]],
        speed: 0.1,
        times: vec![],
    };
    let reference = Reference::task(&model, path, Elbow::Positive).unwrap();
    let end = reference.task_point(reference.end_s() + 1.0).unwrap();
    assert!(
        (end[0] - 0.5).abs() < 1e-12 && (end[1] - 0.3).abs() < 1e-12,
        "{end:?}"
    );
}
