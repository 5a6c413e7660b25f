//! Runs 20,000 physics steps of the SCARA under computed torque (for profilers).
use idlab_core::control::{ComputedTorque, Controller};
use idlab_core::presets::{self, PlantOptions};
use idlab_core::reference::{Reference, TaskPath};
use idlab_core::scara_ik::Elbow;
use idlab_core::{Orientation, Session, SessionConfig};

fn main() {
    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let plant = presets::scara_plant(v, PlantOptions::default()).expect("plant");
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).expect("reachable");
    let config = SessionConfig {
        control_period_s: 0.01,
        ..SessionConfig::default()
    };
    let ct = Controller::ComputedTorque(ComputedTorque::new(&[5.0; 3]));
    let mut s =
        Session::new(plant, model, ct, reference, config, &[0.3, -0.6, 0.0]).expect("session");
    s.run_for(20.0).expect("runs");
    println!("{:?}", s.q());
}
