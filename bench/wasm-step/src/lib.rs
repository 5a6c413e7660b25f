//! The lab step for timing: `setup(run)` builds a session, `run(n)` steps it n times. Runs:
//! 0 the native bench's lab row (`cargo bench -p idlab-core --bench dynamics -- lab`, computed
//! torque: SCARA, SimTwo's plant with friction, the pen down on a circle, 40 ms, 1 ms steps);
//! 1 the same with the joint PIDs; 2 the page as it opens (`Lab::new()`: the PIDs holding
//! q = 0 on RotUp's hinge); 3 run 0 as the page runs it (`Lab::load_scenario`, on the hinge),
//! which is the page bench's "lab run" row. Plain `extern "C"` exports: no wasm-bindgen.

use std::cell::RefCell;
use std::hint::black_box;

use idlab_core::control::{ComputedTorque, Controller, Pid, PidGains};
use idlab_core::lab::scenario::Scenario;
use idlab_core::lab::Lab;
use idlab_core::presets::{PlantOptions, PEN_DOWN_M};
use idlab_core::reference::{Reference, TaskPath};
use idlab_core::scara_ik::Elbow;
use idlab_core::{presets, Orientation, Session, SessionConfig};

thread_local! {
    static SESSION: RefCell<Option<Session>> = const { RefCell::new(None) };
}

const Q0: [f64; 3] = [0.3, -0.6, PEN_DOWN_M];

/// Run 0 as a scenario (xtask's `LAB_RUN`, the page bench's).
const LAB_RUN: &str = r#"{"robot":"scara-horizontal","controller":{"kind":"computed-torque","wn":[5,5,5]},"reference":{"circle":{"center":[0.6,0.2],"z":-0.075,"radius":0.15,"period_s":4}},"q0":[0.3,-0.6,0.075],"duration_s":600}"#;

fn bench_session(computed_torque: bool) -> Session {
    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let plant = presets::scara_plant(h, PlantOptions::default()).expect("plant");
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: -PEN_DOWN_M,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).expect("reachable");
    let controller = if computed_torque {
        Controller::ComputedTorque(ComputedTorque::new(&[5.0; 3]))
    } else {
        let gains = PidGains::critically_damped(&model, &[3.0, 4.0, 5.0], &Q0);
        Controller::Pid(Pid::new(gains))
    };
    let config = SessionConfig {
        trace_capacity: 20_000,
        ..SessionConfig::default()
    };
    Session::new(plant, model, controller, reference, config, &Q0).expect("session")
}

/// Builds run `which` (see the crate's doc) and settles it for 2 s; 1 for an unknown run.
#[no_mangle]
pub extern "C" fn setup(which: u32) -> u32 {
    let mut session = match which {
        0 | 1 => bench_session(which == 0),
        2 => Lab::new().session().clone(),
        3 => {
            let scenario: Scenario = serde_json::from_str(LAB_RUN).expect("scenario");
            let mut lab = Lab::new();
            lab.load_scenario(&scenario).expect("the lab takes it");
            lab.session().clone()
        }
        _ => return 1,
    };
    if which != 2 {
        let _ = session.run_for(2.0);
    }
    SESSION.with(|s| *s.borrow_mut() = Some(session));
    0
}

/// `n` steps of the run set up (restarted, as the native bench does, if it stops or passes
/// 60 s); the number of restarts.
#[no_mangle]
pub extern "C" fn run(n: u32) -> u32 {
    SESSION.with(|s| {
        let mut s = s.borrow_mut();
        let Some(s) = s.as_mut() else { return u32::MAX };
        let mut restarts = 0;
        for _ in 0..n {
            if s.step().is_err() || s.t_s() > 60.0 {
                let _ = s.reset(&Q0);
                restarts += 1;
            }
        }
        restarts
    })
}

/// `n` calls of std's `f64::sin_cos` (on wasm32: `sin` and `cos`, two reductions).
#[no_mangle]
pub extern "C" fn std_sin_cos(n: u32) -> f64 {
    let mut acc = 0.0;
    let mut x: f64 = 0.1;
    for _ in 0..n {
        let (s, c) = black_box(x).sin_cos();
        acc += s + c;
        x += 0.001;
    }
    acc
}

/// `n` calls of the `libm` crate's `sincos` (one reduction for both).
#[no_mangle]
pub extern "C" fn libm_sincos(n: u32) -> f64 {
    let mut acc = 0.0;
    let mut x: f64 = 0.1;
    for _ in 0..n {
        let (s, c) = libm::sincos(black_box(x));
        acc += s + c;
        x += 0.001;
    }
    acc
}
