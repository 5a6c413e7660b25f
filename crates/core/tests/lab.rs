//! The sheet's semantics and checks, natively: what the page's buttons and cells do.
#![allow(clippy::unwrap_used)]

use idlab_core::control::CommandKind;
use idlab_core::lab::{Button, Cell, Lab, Mode, Switch};
use idlab_core::presets::{Orientation, PlantOptions};
use idlab_core::SessionConfig;

/// Page ids parse at the boundary; the lab takes the typed controls.
fn cell(id: &str) -> Cell {
    id.parse().unwrap()
}

fn button(id: &str) -> Button {
    id.parse().unwrap()
}

const TENTH_DEGREE: f64 = 0.1;

/// The vertical SCARA: RotUp at 90 deg and the Vertical cell on, at rest at q = 0.
fn vertical_lab(friction: bool) -> Lab {
    let options = PlantOptions {
        coulomb: friction,
        ..PlantOptions::default()
    };
    let lab = Lab::configured(Orientation::Vertical, options, SessionConfig::default()).unwrap();
    assert_eq!(lab.rot_up_rad(), std::f64::consts::FRAC_PI_2);
    lab
}

#[test]
fn id_on_brings_the_errors_below_a_tenth_of_a_degree_in_vertical_orientation() {
    let mut lab = vertical_lab(false);
    lab.press(button("id-toggle")).unwrap();
    assert_eq!(lab.mode(), Mode::InverseDynamics);
    lab.advance(10.0).unwrap();
    let r = lab.readouts();
    assert!(r.id_on);
    assert!(
        r.error[0].abs() < TENTH_DEGREE
            && r.error[1].abs() < TENTH_DEGREE
            && r.error[2].abs() < 1e-4,
        "{:?}",
        r.error
    );
    assert!(
        (r.pen[0] - 0.6).abs() < 1e-3 && (r.pen[1] - 0.4).abs() < 1e-3,
        "{:?}",
        r.pen
    );
}

#[test]
fn pid_alone_droops_under_gravity_and_rot_up_turns_it_away() {
    // Was: Change Ref with ID off sent the set point to the PIDs, and Vertical turned the
    // robot. In the seed's Control procedure Change Ref does nothing while ID is off and IK
    // is what drives the PIDs to a point; RotUp turns the robot, Vertical only picks phi.
    let mut lab = vertical_lab(true);
    for (id, v) in [("ik-x", "0.6"), ("ik-y", "0.4"), ("ik-z", "0")] {
        lab.set_cell(cell(id), v).unwrap();
    }
    lab.press(button("ik-go")).unwrap();
    assert_eq!(lab.mode(), Mode::Pid);
    lab.advance(10.0).unwrap();
    let target = lab.pid_target();
    let q = lab.session().q();
    let droop = (target[0] - q[0]).to_degrees();
    assert!((7.0..8.5).contains(&droop), "joint 1 droops {droop} deg");
    // Horizontal (RotUp 0): no gravity on the revolute joints, the PID gets there (within
    // friction).
    lab.set_cell(cell("rotup"), "0").unwrap();
    lab.press(button("rotup-set")).unwrap();
    lab.advance(10.0).unwrap();
    let q = lab.session().q();
    let e = [target[0] - q[0], target[1] - q[1]].map(f64::to_degrees);
    assert!(e[0].abs() < 0.5 && e[1].abs() < 0.5, "{e:?}");
}

#[test]
fn bad_cells_are_refused_and_the_old_value_stays() {
    let mut lab = Lab::new();
    for (id, text, says) in [
        ("wn-1", "abc", "not a number"),
        ("wn-2", "-3", "wn must be"),
        ("wn-3", "1e9", "wn must be"),
        ("wn-1", "NaN", "finite"),
        ("setpoint-x", "1.5", "out of reach"),
        ("setpoint-y", "", "not a number"),
        ("volt-1", "1000", "voltage"),
        ("payload", "-1", "payload"),
        ("control-period", "0", "control period"),
    ] {
        let before = lab.cells().clone();
        let err = lab.set_cell(cell(id), text).unwrap_err();
        assert_eq!(err.cell, id);
        assert!(err.to_string().contains(says), "{id} {text:?}: {err}");
        assert_eq!(lab.cells(), &before, "{id}: the old value must stay");
    }
    let unknown = "nonsense".parse::<Cell>().unwrap_err();
    assert!(unknown.to_string().contains("no cell"), "{unknown}");
    lab.set_cell(cell("wn-2"), " 7.5 ").unwrap();
    assert_eq!(lab.cells().wn[1], 7.5);
    // wn only takes effect at ID on or at Change Ref while ID is on (the seed's
    // `if InvDynON AND RCButtonPressed(10, 9)`).
    assert_eq!(lab.active().wn[1], 5.0);
    lab.press(button("change-ref")).unwrap();
    assert_eq!(
        lab.active().wn[1],
        5.0,
        "Change Ref does nothing while ID is off"
    );
    lab.press(button("id-toggle")).unwrap();
    assert_eq!(lab.active().wn[1], 7.5);
    assert!("no-such-button".parse::<Button>().is_err());
}

#[test]
fn dk_and_ik_fill_their_outputs() {
    let mut lab = Lab::new();
    lab.press(button("dk-go")).unwrap();
    let dk = lab.dk().unwrap().clone();
    // q = (50 deg, -20 deg, 0.12 m): the pen at l1 (c1, s1) + l2 (c12, s12), z = -0.12.
    let (a, b) = (50f64.to_radians(), 30f64.to_radians());
    assert!((dk.pen[0] - (0.6 * a.cos() + 0.4 * b.cos())).abs() < 1e-12);
    assert!((dk.pen[1] - (0.6 * a.sin() + 0.4 * b.sin())).abs() < 1e-12);
    assert!((dk.pen[2] + 0.12).abs() < 1e-12);
    assert!(
        (dk.r03[2][2] + 1.0).abs() < 1e-12,
        "the pen axis points down"
    );
    // DK also drives the joints there by PID.
    lab.advance(6.0).unwrap();
    let q = lab.readouts().q;
    // DK's q3 = 0.12 m is below the table top: the table stops the pen at the end of its
    // travel, pressed down by the PID.
    let stop = idlab_core::presets::PEN_TRAVEL.max;
    assert!(
        (q[0] - 50.0).abs() < 1.0 && (q[1] + 20.0).abs() < 1.0 && (q[2] - stop).abs() < 1e-9,
        "{q:?}"
    );
    assert!(lab.readouts().pen_touching);
    lab.press(button("ik-go")).unwrap();
    let ik = lab.ik().unwrap();
    let x = 0.6 * ik[0].cos() + 0.4 * (ik[0] + ik[1]).cos();
    let y = 0.6 * ik[0].sin() + 0.4 * (ik[0] + ik[1]).sin();
    assert!((x - 0.6).abs() < 1e-12 && (y - 0.2).abs() < 1e-12);
    lab.set_cell(cell("ik-x"), "2").unwrap();
    assert!(lab
        .press(button("ik-go"))
        .unwrap_err()
        .to_string()
        .contains("out of reach"));
    assert!(lab.ik().is_none());
}

#[test]
fn the_trace_grows_while_the_pen_is_down() {
    let mut lab = Lab::new();
    lab.set_cell(cell("control-period"), "10").unwrap();
    lab.press(button("pen-down")).unwrap();
    lab.advance(2.0).unwrap();
    assert!(lab.readouts().pen_touching);
    let before = lab.session().trace().len();
    lab.press(button("dk-go")).unwrap();
    lab.advance(3.0).unwrap();
    let after = lab.session().trace().len();
    assert!(after > before + 100, "trace {before} -> {after}");
    lab.press(button("pen-up")).unwrap();
    lab.advance(2.0).unwrap();
    assert!(!lab.readouts().pen_touching);
    let lifted = lab.session().trace().len();
    lab.press(button("zero")).unwrap();
    lab.advance(2.0).unwrap();
    assert_eq!(
        lab.session().trace().len(),
        lifted,
        "no trace with the pen up"
    );
    lab.press(button("trace-clear")).unwrap();
    assert!(lab.session().trace().is_empty());
}

#[test]
fn a_manual_set_switches_the_pids_off_for_one_pulse() {
    let mut lab = Lab::new();
    lab.press(button("volt-set-2")).unwrap();
    assert_eq!(lab.mode(), Mode::Manual);
    lab.advance(0.04).unwrap();
    assert!(lab.readouts().voltage[1] > 19.0);
    lab.advance(0.08).unwrap();
    assert_eq!(lab.readouts().voltage, [0.0; 3]);
    assert!(lab.readouts().q[1].abs() > 1.0, "the pulse moved joint 2");
    lab.press(button("zero")).unwrap();
    assert_eq!(lab.mode(), Mode::Pid);
}

#[test]
fn gravity_only_floats_the_arm_where_it_is() {
    let mut lab = vertical_lab(true);
    lab.set_gravity_only(true);
    lab.press(button("id-toggle")).unwrap();
    lab.advance(3.0).unwrap();
    let q = lab.readouts().q;
    assert!(q[0].abs() < 0.1 && q[1].abs() < 0.1, "{q:?}");
    // What the session applies (not what the sheet shows) is phi(q) at the held state.
    let phi = lab.readouts().phi;
    let command = lab.session().command();
    assert_eq!(command.kind, CommandKind::Torque);
    for k in 0..3 {
        assert!(
            (command.values[k] - phi[k]).abs() <= 1e-9 * (1.0 + phi[k].abs()),
            "joint {}: u = {} but phi = {}",
            k + 1,
            command.values[k],
            phi[k]
        );
    }
    assert!(phi[0].abs() > 1.0, "vertical: gravity loads joint 1");
}

#[test]
fn a_scenario_replaces_the_run_and_a_bad_one_keeps_it() {
    use idlab_core::lab::scenario::Scenario;
    let mut lab = Lab::new();
    let scenario = Scenario::from_json(
        r#"{ "robot": "scara-vertical", "controller": { "kind": "computed-torque", "wn": [6, 6, 6] },
             "reference": { "target": [0.5, 0.5, 0] }, "exact_model": true }"#,
    )
    .unwrap();
    lab.load_scenario(&scenario).unwrap();
    assert_eq!(lab.mode(), Mode::InverseDynamics);
    assert_eq!(lab.active().wn, [6.0; 3]);
    assert_eq!(lab.active().setpoint, [0.5, 0.5, 0.0]);
    lab.advance(10.0).unwrap();
    let pen = lab.readouts().pen;
    assert!(
        (pen[0] - 0.5).abs() < 1e-3 && (pen[1] - 0.5).abs() < 1e-3,
        "{pen:?}"
    );
    let unreachable = Scenario::from_json(r#"{ "reference": { "target": [2, 0, 0] } }"#).unwrap();
    assert!(lab.load_scenario(&unreachable).is_err());
    assert!(lab.session().t_s() > 9.9, "the old run stays");
}

#[test]
fn after_a_pid_scenario_vertical_and_pen_keep_its_joint_target() {
    use idlab_core::lab::scenario::Scenario;
    let mut lab = Lab::new();
    let scenario = Scenario::from_json(
        r#"{ "controller": { "kind": "pid" }, "reference": { "target": [0.5, 0.5, 0] } }"#,
    )
    .unwrap();
    lab.load_scenario(&scenario).unwrap();
    let target = lab.pid_target();
    assert!(
        target[0].abs() > 0.1 && target[1].abs() > 0.1,
        "the PIDs hold the scenario's joints, not q = 0: {target:?}"
    );
    lab.set_switch(Switch::Vertical, true).unwrap();
    assert_eq!(lab.pid_target(), target);
    lab.press(button("pen-up")).unwrap();
    assert_eq!(lab.pid_target()[..2], target[..2]);
}

#[test]
fn switches_read_back_what_was_set() {
    let mut lab = Lab::new();
    for s in Switch::ALL {
        let before = lab.switch(s);
        lab.set_switch(s, !before).unwrap();
        assert_eq!(lab.switch(s), !before, "{s}");
    }
}

#[test]
fn dk_and_pen_cells_outside_reason_are_refused_and_the_defaults_are_accepted() {
    let mut lab = Lab::new();
    for (id, text) in [
        ("dk-q1", "1e308"),
        ("dk-q3", "5"),
        ("pen-down-value", "0.2"),
    ] {
        let before = lab.cells().clone();
        assert!(lab.set_cell(cell(id), text).is_err(), "{id} = {text}");
        assert_eq!(lab.cells(), &before);
    }
    // Retyping what the sheet shows at start is always accepted.
    let defaults = lab.cells().clone();
    for c in Cell::ALL {
        let text = format!("{}", defaults.value(c));
        lab.set_cell(c, &text)
            .unwrap_or_else(|e| panic!("{c} = {text}: {e}"));
    }
    assert_eq!(lab.cells(), &defaults);
}
