//! Robots without motor data (every URDF, a robot file without `motor`) run on ideal torque
//! actuators: the joint torque is the command, and computed torque on the exact model brings
//! the UR5 from its URDF to a set point as the textbook says it must.
#![allow(clippy::unwrap_used)]

use idlab_core::control::{ComputedTorque, Controller};
use idlab_core::reference::Reference;
use idlab_core::{torque_drive, voltage_drive, Motor, Session, SessionConfig};
use idlab_urdf::robot_from_urdf;

#[test]
fn an_ideal_actuator_gives_the_command_as_torque() {
    let m = Motor::IDEAL;
    for (command, speed, last_current) in [(3.5, 0.0, 0.0), (-120.0, 7.0, 40.0), (1e-4, -2.0, 0.0)]
    {
        let t = torque_drive(&m, command, 0.0, speed, last_current, 1e-3);
        assert_eq!(
            t.torque, command,
            "torque command {command} at {speed} rad/s"
        );
        // A voltage command: 1 V is 1 N m, whatever the speed (no back-EMF).
        let v = voltage_drive(&m, command, speed, last_current, 1e-3);
        assert_eq!(
            v.torque, command,
            "voltage command {command} at {speed} rad/s"
        );
        assert!(!v.saturated);
    }
    assert_eq!(m.damping(), 0.0);
    assert_eq!(m.reflected_inertia(), 0.0);
}

#[test]
fn computed_torque_brings_the_ur5_urdf_to_a_set_point() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/ur5.urdf"
    ))
    .unwrap();
    let robot = robot_from_urdf(&text).unwrap().robot;
    let target = [0.4, -0.8, 0.9, -0.5, 0.7, 0.3];
    let reference = Reference::joint_set_point(&robot, &target).unwrap();
    let mut s = Session::new(
        robot.clone(),
        robot,
        Controller::ComputedTorque(ComputedTorque::new(&[5.0; 6])),
        reference,
        SessionConfig::default(),
        &[0.0; 6],
    )
    .unwrap();
    s.run_for(5.0).unwrap();
    let worst = (0..6)
        .map(|k| (s.q()[k] - target[k]).abs())
        .fold(0.0, f64::max);
    // The bound for every shipped robot: |e| < 0.01 deg within 5 s at wn 5.
    assert!(
        worst.to_degrees() < 0.01,
        "error {} deg",
        worst.to_degrees()
    );
}

#[test]
fn computed_torque_brings_the_shipped_ur5_and_stanford_arm_to_a_set_point() {
    for (name, q0, target) in [
        ("ur5", [0.0; 6], [0.4, -0.8, 0.9, -0.5, 0.7, 0.3]),
        (
            "stanford",
            [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
            [0.3, -0.4, 0.8, 0.5, 0.4, -0.3],
        ),
    ] {
        let robot = idlab_core::presets::by_name(name).unwrap();
        let reference = Reference::joint_set_point(&robot, &target).unwrap();
        let mut s = Session::new(
            robot.clone(),
            robot,
            Controller::ComputedTorque(ComputedTorque::new(&[5.0; 6])),
            reference,
            SessionConfig::default(),
            &q0,
        )
        .unwrap();
        s.run_for(5.0).unwrap();
        let worst = (0..6)
            .map(|k| (s.q()[k] - target[k]).abs())
            .fold(0.0, f64::max);
        // 0.01 deg is 1.7e-4 rad; the Stanford arm's prismatic joint is held to 1.7e-4 m.
        assert!(worst.to_degrees() < 0.01, "{name}: error {worst:e}");
    }
}
