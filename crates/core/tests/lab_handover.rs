//! A front end that drives the lab's session with a controller of its own (the page's control
//! script) hands it back: `hold_here` puts the joint PIDs (the engine's axis controllers) on
//! where the arm is and the script's torque off, `restore_controller` the sheet's own
//! controller for its mode.
#![allow(clippy::unwrap_used)]

use idlab_core::control::{CommandKind, Controller, Manual};
use idlab_core::lab::{Button, Lab, Mode, Switch};

#[test]
fn hold_here_puts_the_pids_on_where_the_arm_is() {
    for vertical in [false, true] {
        let mut lab = Lab::new();
        lab.set_switch(Switch::Vertical, vertical).unwrap();
        lab.press(Button::IdToggle).unwrap();
        lab.advance(0.7).unwrap();
        // Someone else's controller, then a failure: the PIDs take the arm where it is.
        lab.session_mut()
            .set_controller(Controller::Manual(Manual::hold(
                CommandKind::Torque,
                &[0.0; 3],
            )));
        lab.hold_here();
        let q = lab.session().q().to_vec();
        assert_eq!(lab.mode(), Mode::Pid);
        assert_eq!(lab.pid_target().to_vec(), q);
        assert!(lab.pids_on());
        assert!(
            matches!(lab.session().controller(), Controller::Manual(_)),
            "no script torque: the PIDs alone hold the arm"
        );
        lab.advance(2.0).unwrap();
        let after = lab.session().q();
        // The revolute joints stay (they were moving, so they coast a little), but SimTwo's
        // PIDs let a joint that carries gravity sag: joint 1 when vertical (7.6 deg at rest,
        // the README), the pen axis when horizontal (a few cm), no further.
        let bound = if vertical {
            [0.25, 0.1, 0.05]
        } else {
            [0.05, 0.05, 0.05]
        };
        for k in 0..3 {
            assert!(
                (after[k] - q[k]).abs() < bound[k],
                "vertical {vertical}, joint {k}: {q:?} -> {after:?}"
            );
        }
    }
}

#[test]
fn restore_controller_gives_back_the_sheets_own_controller() {
    let mut lab = Lab::new();
    let foreign = || Controller::Manual(Manual::hold(CommandKind::Torque, &[0.0; 3]));
    lab.press(Button::IdToggle).unwrap();
    lab.session_mut().set_controller(foreign());
    lab.restore_controller();
    assert!(matches!(
        lab.session().controller(),
        Controller::ComputedTorque(_)
    ));
    lab.set_switch(Switch::GravityOnly, true).unwrap();
    lab.session_mut().set_controller(foreign());
    lab.restore_controller();
    assert!(matches!(lab.session().controller(), Controller::Gravity(_)));
    // ID off: the script applies no torque; the PIDs are the axis controllers, as they were.
    lab.press(Button::IdToggle).unwrap();
    assert_eq!(lab.mode(), Mode::Pid);
    let foreign_torque = Controller::Manual(Manual::hold(CommandKind::Torque, &[1.0; 3]));
    lab.session_mut().set_controller(foreign_torque.clone());
    lab.restore_controller();
    assert!(lab.pids_on());
    assert_ne!(
        format!("{:?}", lab.session().controller()),
        format!("{foreign_torque:?}"),
        "the foreign torque is gone"
    );
}
