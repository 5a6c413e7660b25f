//! The ghost run natively: its metrics are those of the scenario `idlab simulate` runs for the
//! same settings (run here in one piece, not in the page's chunks), it restarts with the main
//! run, and a broken script leaves no ghost and names its line.

use super::*;
use idlab_core::lab::{Button, Cell, Joint};

/// The main run: the sheet's default set point, ID on (computed torque), horizontal SCARA.
fn lab_with_id_on() -> Lab {
    let mut lab = Lab::new();
    lab.set_cell(Cell::Wn(Joint::J1), "6").unwrap();
    lab.press(Button::IdToggle).unwrap();
    assert_eq!(lab.mode(), Mode::InverseDynamics);
    lab
}

/// Advances the main run in the page's uneven chunks, the ghost following after each.
fn advance(lab: &mut Lab, ghost: &mut Ghost, total_steps: u64) {
    let dt = lab.session().config().dt_s;
    let mut done = 0;
    for chunk in [17u64, 1, 40, 3, 250].iter().cycle() {
        let n = (*chunk).min(total_steps - done);
        lab.advance(n as f64 * dt).unwrap();
        ghost.follow(lab);
        done += n;
        if done == total_steps {
            break;
        }
    }
}

/// What `idlab simulate --robot scara-horizontal --wn 6,5,5 --control-period 0.04 --duration D`
/// (and `--controller`) runs: the settings of [`lab_with_id_on`], written out here, not read
/// back through [`Ghost::scenario`].
fn simulate(_lab: &Lab, kind: ControllerKind, q0: &[f64], duration_s: f64) -> Scenario {
    use idlab_core::lab::scenario::ControllerSpec;
    Scenario {
        robot: RobotPreset::ScaraHorizontal,
        controller: ControllerSpec {
            kind,
            wn: Some(vec![6.0, 5.0, 5.0]),
            ..ControllerSpec::default()
        },
        reference: ReferenceSpec::Target([0.6, 0.4, 0.0]),
        control_period_s: 0.04,
        q0: q0.to_vec(),
        duration_s,
        ..Scenario::default()
    }
}

#[test]
fn the_ghosts_metrics_are_simulates_for_the_built_in_controllers() {
    for (controller, kind) in [
        (GhostController::Pid, ControllerKind::Pid),
        (
            GhostController::ComputedTorque,
            ControllerKind::ComputedTorque,
        ),
    ] {
        let mut lab = lab_with_id_on();
        let mut ghost = Ghost::default();
        ghost.choose(Some(controller.clone()), &lab);
        advance(&mut lab, &mut ghost, 2000);
        let got = ghost.compared(&lab).unwrap();
        let want = simulate(&lab, kind, &[0.0; 3], 2.0).run().unwrap();
        assert_eq!(got.ghost, metrics(&want), "{controller:?}");
        assert_eq!(got.ghost.steps, 2000);
        assert!((got.t_s - 2.0).abs() < 1e-9);
    }
}

#[test]
fn a_ghost_script_is_simulates_script_run_and_the_built_in_it_mirrors() {
    let mut lab = lab_with_id_on();
    let mut ghost = Ghost::default();
    let controller = GhostController::from_value("example:computed_torque", false).unwrap();
    assert_eq!(controller.value(), "example:computed_torque");
    ghost.choose(Some(controller), &lab);
    assert!(ghost.error().is_none(), "{:?}", ghost.error());
    advance(&mut lab, &mut ghost, 1500);
    let got = ghost.compared(&lab).unwrap().ghost;
    // `idlab simulate --script`: the scenario built, the script run for its length.
    let s = simulate(&lab, ControllerKind::ComputedTorque, &[0.0; 3], 1.5);
    let mut session = s.build().unwrap();
    let text = examples::find("computed_torque", false).unwrap().text;
    let script = Script::compile("x.rhai", text).unwrap();
    let mut runner = ScriptRunner::new(script, &session, &lab.active().wn);
    runner.run_for(&mut session, 1.5).unwrap();
    assert_eq!(got, metrics(&session));
    // And the built-in computed torque's, to round-off: the script is the solution.
    let built_in = metrics(&s.run().unwrap());
    for (a, b) in got.rms_error.iter().zip(&built_in.rms_error) {
        assert!((a - b).abs() < 1e-9, "script {a}, built-in {b}");
    }
}

#[test]
fn the_main_columns_window_starts_with_the_ghost() {
    let mut lab = lab_with_id_on();
    lab.advance(0.5).unwrap();
    let mut ghost = Ghost::default();
    ghost.choose(Some(GhostController::Pid), &lab);
    advance(&mut lab, &mut ghost, 1000);
    let c = ghost.compared(&lab).unwrap();
    assert_eq!(
        c.main.steps, 1000,
        "the main run's steps since the ghost started"
    );
    assert_eq!(c.ghost.steps, 1000);
    // The main run's window holds only its rows from t = 0.5 s: its largest error is below the
    // whole run's (the set-point step was at t = 0).
    let whole = metrics(lab.session());
    assert!(c.main.max_abs_error[0] < whole.max_abs_error[0]);
}

#[test]
fn reset_and_a_new_setting_restart_the_ghost_from_the_main_arm() {
    let mut lab = lab_with_id_on();
    let mut ghost = Ghost::default();
    ghost.choose(Some(GhostController::ComputedTorque), &lab);
    advance(&mut lab, &mut ghost, 800);
    let g0 = ghost.generation();
    lab.reset();
    ghost.follow(&lab);
    assert_eq!(ghost.generation(), g0 + 1, "the main clock went back");
    assert_eq!(ghost.session().unwrap().steps(), 0);
    // ID on again: a new mode restarts it, from the main arm's pose.
    advance(&mut lab, &mut ghost, 300);
    let g1 = ghost.generation();
    lab.press(Button::IdToggle).unwrap();
    ghost.follow(&lab);
    assert_eq!(ghost.generation(), g1 + 1);
    assert_eq!(ghost.session().unwrap().q(), lab.session().q());
    assert_eq!(ghost.t0_s(), Some(lab.session().t_s()));
    // ... and from its speeds: the arm was moving under the PIDs' step towards the new
    // reference, and the ghost starts with the same joint speeds.
    let moving = lab.session().qd().iter().any(|v| v.abs() > 1e-3);
    assert!(moving, "the main arm moves: {:?}", lab.session().qd());
    assert_eq!(ghost.session().unwrap().qd(), lab.session().qd());
    // A moving main arm alone does not restart it.
    advance(&mut lab, &mut ghost, 300);
    assert_eq!(ghost.generation(), g1 + 1);
    // None: no ghost.
    ghost.choose(None, &lab);
    assert!(ghost.session().is_none() && ghost.compared(&lab).is_none());
}

#[test]
fn a_broken_ghost_script_leaves_no_ghost_and_names_its_line() {
    let mut lab = lab_with_id_on();
    let mut ghost = Ghost::default();
    ghost.choose(
        Some(GhostController::Script {
            name: String::from("mine.rhai"),
            text: String::from("fn control(s) {\n    s.phi +\n}\n"),
        }),
        &lab,
    );
    let e = ghost.error().unwrap_or_default().to_string();
    assert!(e.starts_with("ghost.rhai:3:"), "{e}");
    assert!(ghost.session().is_none());
    lab.advance(0.1).unwrap();
    ghost.follow(&lab);
    assert!(ghost.session().is_none());
    // A script that fails during the run stops the ghost alone, with its message.
    ghost.choose(
        Some(GhostController::Script {
            name: String::from("late.rhai"),
            text: String::from("fn control(s) {\n    if s.t > 0.2 { [1.0] } else { s.phi }\n}\n"),
        }),
        &lab,
    );
    assert!(ghost.error().is_none(), "{:?}", ghost.error());
    advance(&mut lab, &mut ghost, 500);
    let e = ghost.error().unwrap_or_default().to_string();
    assert!(
        e.contains("ghost stopped") && e.contains("ghost.rhai:2:"),
        "{e}"
    );
    assert!(ghost.session().unwrap().steps() < 500);
}

#[test]
fn the_select_values_round_trip() {
    assert_eq!(
        GhostController::from_value("pid", false),
        Some(GhostController::Pid)
    );
    assert_eq!(GhostController::Pid.value(), "pid");
    assert_eq!(GhostController::ComputedTorque.value(), "computed-torque");
    assert!(GhostController::from_value("none", false).is_none());
    assert!(GhostController::from_value("example:nope", false).is_none());
    assert!(
        GhostController::from_value("example:computed_torque", true).is_none(),
        "the hidden solution is not offered"
    );
    let file = GhostController::Script {
        name: String::from("a.rhai"),
        text: String::new(),
    };
    assert_eq!(file.value(), "file");
}
