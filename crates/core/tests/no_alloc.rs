//! The per-step algorithms never touch the heap once a Workspace exists: a counting global
//! allocator sees zero allocations over 10,000 evaluations of each.
#![allow(unsafe_code, clippy::unwrap_used)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use idlab_core::{
    all_terms, christoffel, coriolis_matrix, crba, forward_dynamics, forward_kinematics,
    gravity_torque, inertia_sum, inverse_dynamics, jacobians, kinetic_energy, mass_matrix,
    motor_terms, potential_energy, presets, rnea, Orientation, Workspace,
};

struct Counting;

thread_local! {
    // Per thread, so that tests running side by side do not count each other.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const EVALUATIONS: usize = 10_000;

#[test]
fn algorithms_do_not_allocate() {
    for robot in [presets::scara(Orientation::Vertical), presets::puma560()] {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.2).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.5 * i as f64).collect();
        let u: Vec<f64> = vec![0.1; n];
        let mut sink = 0.0;
        let before = allocations();
        for k in 0..EVALUATIONS {
            let mut stack = [0.0; 8];
            stack[..n].copy_from_slice(&q);
            stack[0] += k as f64 * 1e-6;
            let qk = &stack[..n];
            forward_kinematics(&robot, &mut ws, qk);
            jacobians(&robot, &mut ws);
            inertia_sum(&robot, &mut ws);
            crba(&robot, &mut ws);
            christoffel(&robot, &mut ws);
            coriolis_matrix(&mut ws, &qd);
            gravity_torque(&robot, &mut ws);
            motor_terms(&robot, &mut ws);
            rnea(&robot, &mut ws, &qd, &qdd);
            sink += kinetic_energy(&robot, &ws, &qd) + potential_energy(&robot, &ws);
            forward_dynamics(&robot, &mut ws, qk, &qd, &u).unwrap();
            mass_matrix(&robot, &mut ws, qk);
            inverse_dynamics(&robot, &mut ws, qk, &qd, &qdd);
            sink += ws.d[0] + ws.tau[0];
            all_terms(&robot, &mut ws, qk, &qd);
            sink += ws.qdd[0] + ws.cqd[0];
        }
        let after = allocations();
        assert!(sink.is_finite());
        assert_eq!(
            after - before,
            0,
            "{}: {} allocations",
            robot.name(),
            after - before
        );
    }
}

#[test]
fn simulation_steps_do_not_allocate() {
    use idlab_core::control::{
        CommandKind, ComputedTorque, Controller, GravityCompensation, Manual, PdGravity, Pid,
        PidGains, TaskSpace,
    };
    use idlab_core::presets::PlantOptions;
    use idlab_core::reference::{Reference, TaskPath};
    use idlab_core::scara_ik::Elbow;
    use idlab_core::{Session, SessionConfig};

    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
    let q0 = [0.3, -0.6, 0.0];
    let controllers = [
        Controller::Pid(Pid::new(PidGains::critically_damped(
            &model,
            &[3.0, 4.0, 5.0],
            &q0,
        ))),
        Controller::ComputedTorque(ComputedTorque::new(&[5.0; 3])),
        Controller::Gravity(GravityCompensation),
        Controller::PdGravity(PdGravity::from_wn(&model, &[5.0; 3], &q0)),
        Controller::TaskSpace(TaskSpace::new([5.0; 3], 3)),
        Controller::Manual(Manual::pulse(CommandKind::Voltage, &[1.0, 1.0, 0.0])),
    ];
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).unwrap();
    for controller in controllers {
        let name = controller.name();
        let config = SessionConfig {
            control_period_s: 0.01,
            ..SessionConfig::default()
        };
        let mut s = Session::new(
            plant.clone(),
            model.clone(),
            controller,
            reference.clone(),
            config,
            &q0,
        )
        .unwrap();
        let before = allocations();
        for _ in 0..EVALUATIONS {
            s.step().unwrap();
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "{name}: {} allocations in {EVALUATIONS} steps",
            after - before
        );
    }
}

#[test]
fn drawing_with_the_pen_down_does_not_allocate() {
    use idlab_core::control::{ComputedTorque, Controller};
    use idlab_core::presets::{PlantOptions, PEN_DOWN_M};
    use idlab_core::reference::{Reference, TaskPath};
    use idlab_core::scara_ik::Elbow;
    use idlab_core::{Session, SessionConfig};

    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let plant = presets::scara_plant(h, PlantOptions::default()).unwrap();
    // The circle at the pen's down height: the pen touches the table all the way round.
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: -PEN_DOWN_M,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).unwrap();
    let config = SessionConfig {
        trace_capacity: 2_000,
        ..SessionConfig::default()
    };
    let start = [0.0, 0.0, PEN_DOWN_M];
    let mut s = Session::new(
        plant,
        model,
        Controller::ComputedTorque(ComputedTorque::new(&[10.0; 3])),
        reference,
        config,
        &start,
    )
    .unwrap();
    // Settle onto the circle first, then count: long enough to fill the trace ring and wrap.
    for _ in 0..2_000 {
        s.step().unwrap();
    }
    let before = allocations();
    for _ in 0..8_000 {
        s.step().unwrap();
    }
    let after = allocations();
    assert!(s.pen_touching(), "the pen draws");
    assert!(
        s.trace_added() > 2_000,
        "the trace wrapped its ring ({} points drawn)",
        s.trace_added()
    );
    assert_eq!(
        after - before,
        0,
        "{} allocations while drawing",
        after - before
    );
}

/// One hour of lab time at 1 kHz with the pen drawing and the log and trace rings full: once
/// they are full nothing is allocated, and after Reset the lab runs exactly as a fresh one.
#[test]
fn an_hour_of_lab_time_is_bounded_and_leaves_nothing_behind() {
    use idlab_core::lab::scenario::Scenario;
    use idlab_core::lab::Lab;

    let scenario = Scenario::from_json(
        r#"{ "robot": "scara-horizontal", "exact_model": true,
             "controller": { "kind": "computed-torque", "wn": [10, 10, 10] },
             "reference": { "circle": { "center": [0.6, 0.2], "z": -0.075, "radius": 0.15, "period_s": 4 } } }"#,
    )
    .unwrap();
    let mut lab = Lab::new();
    lab.load_scenario(&scenario).unwrap();
    // Ten minutes fill the log (20,000 samples at 40 ms = 800 s) and the trace ring.
    lab.advance(900.0).unwrap();
    let session = lab.session();
    assert_eq!(
        session.log().len(),
        idlab_core::lab::LOG_CAPACITY,
        "the log is full"
    );
    assert_eq!(
        session.trace().len(),
        session.config().trace_capacity,
        "the trace ring is full"
    );
    let before = allocations();
    for _ in 0..45 {
        lab.advance(60.0).unwrap();
    }
    let after = allocations();
    assert!(
        lab.session().t_s() >= 3599.0,
        "an hour: {}",
        lab.session().t_s()
    );
    assert_eq!(
        after - before,
        0,
        "{} allocations in the last 45 minutes",
        after - before
    );

    // Reset leaves nothing of the hour behind: the same next minute as a fresh lab's.
    lab.reset();
    let mut fresh = Lab::new();
    fresh.load_scenario(&scenario).unwrap();
    fresh.reset();
    lab.advance(10.0).unwrap();
    fresh.advance(10.0).unwrap();
    assert_eq!(lab.session().q(), fresh.session().q());
    assert_eq!(lab.session().qd(), fresh.session().qd());
    let rows = |l: &Lab| {
        l.session()
            .log()
            .rows()
            .map(<[f64]>::to_vec)
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&lab), rows(&fresh));
}
