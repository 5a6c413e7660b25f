//! Nanoseconds per call of the dynamics algorithms, natively (`cargo xtask bench`).
//!
//! A plain harness: each routine runs in batches sized to about 20 ms; the median batch gives
//! ns per call. Prerequisites (kinematics, Jacobians) are computed once outside the timed loop
//! unless the row says "incl. FK".

use std::hint::black_box;
use std::time::Instant;

use idlab_core::{
    all_terms, christoffel, coriolis_matrix, crba, forward_dynamics, forward_kinematics,
    gravity_torque, inertia_sum, jacobians, presets, rnea, Orientation, Robot, Workspace,
};

const BATCHES: usize = 15;
const BATCH_TARGET_S: f64 = 0.02;

fn time(mut f: impl FnMut()) -> f64 {
    // Size a batch.
    let mut iters = 16usize;
    loop {
        let t = Instant::now();
        for _ in 0..iters {
            f();
        }
        let dt = t.elapsed().as_secs_f64();
        if dt > BATCH_TARGET_S / 4.0 {
            iters = ((iters as f64) * BATCH_TARGET_S / dt).max(1.0) as usize;
            break;
        }
        iters *= 4;
    }
    let mut per_call: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..iters {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .collect();
    per_call.sort_by(|a, b| a.total_cmp(b));
    per_call[BATCHES / 2]
}

/// One timed routine, writing into the workspace.
type Routine<'a> = Box<dyn FnMut(&mut Workspace) + 'a>;

fn bench_robot(robot: &Robot, filter: Option<&str>) {
    let n = robot.dof();
    let q: Vec<f64> = (0..n).map(|i| 0.3 - 0.2 * i as f64).collect();
    let qd: Vec<f64> = (0..n).map(|i| 1.0 - 0.5 * i as f64).collect();
    let qdd: Vec<f64> = (0..n).map(|i| 0.2 * i as f64).collect();
    let u = vec![0.5; n];
    let mut ws = Workspace::new(robot);
    forward_kinematics(robot, &mut ws, &q);
    jacobians(robot, &mut ws);
    let rows: Vec<(&str, Routine)> = vec![
        (
            "forward kinematics",
            Box::new(|ws| forward_kinematics(robot, ws, black_box(&q))),
        ),
        ("jacobians", Box::new(|ws| jacobians(robot, ws))),
        (
            "D by textbook sum (eq. 14)",
            Box::new(|ws| inertia_sum(robot, ws)),
        ),
        ("D by CRBA", Box::new(|ws| crba(robot, ws))),
        (
            "D by CRBA incl. FK",
            Box::new(|ws| {
                forward_kinematics(robot, ws, black_box(&q));
                crba(robot, ws)
            }),
        ),
        (
            "Christoffel symbols + C",
            Box::new(|ws| {
                christoffel(robot, ws);
                coriolis_matrix(ws, black_box(&qd))
            }),
        ),
        ("phi", Box::new(|ws| gravity_torque(robot, ws))),
        (
            "rnea",
            Box::new(|ws| rnea(robot, ws, black_box(&qd), black_box(&qdd))),
        ),
        (
            "rnea incl. FK",
            Box::new(|ws| {
                forward_kinematics(robot, ws, black_box(&q));
                rnea(robot, ws, black_box(&qd), black_box(&qdd))
            }),
        ),
        (
            "forward dynamics incl. FK",
            Box::new(|ws| {
                let _ = forward_dynamics(robot, ws, black_box(&q), black_box(&qd), black_box(&u));
            }),
        ),
        (
            "all sheet matrices (all_terms)",
            Box::new(|ws| all_terms(robot, ws, black_box(&q), black_box(&qd))),
        ),
    ];
    for (name, mut f) in rows {
        if filter.is_some_and(|p| !name.contains(p) && !robot.name().contains(p)) {
            continue;
        }
        let ns = time(|| f(&mut ws));
        black_box(&ws.d);
        println!("{:<18} {:<32} {:>10.1} ns", robot.name(), name, ns);
    }
}

/// Physics steps per second of the SCARA lab with each controller (1 ms steps, 10 ms control
/// period, a circle reference, SimTwo's plant with Coulomb friction).
fn bench_simulation(filter: Option<&str>) {
    use idlab_core::control::{
        ComputedTorque, Controller, GravityCompensation, PdGravity, Pid, PidGains, TaskSpace,
    };
    use idlab_core::presets::PlantOptions;
    use idlab_core::reference::{Reference, TaskPath};
    use idlab_core::scara_ik::Elbow;
    use idlab_core::{Session, SessionConfig};

    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let plant = presets::scara_plant(v, PlantOptions::default()).expect("plant");
    let q0 = [0.3, -0.6, 0.0];
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).expect("reachable");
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
    ];
    for controller in controllers {
        let label = format!("session step, {}", controller.name());
        if filter.is_some_and(|p| !label.contains(p)) {
            continue;
        }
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
        .expect("session");
        let ns = time(|| {
            if s.step().is_err() || s.t_s() > 60.0 {
                let _ = s.reset(&q0);
            }
        });
        println!(
            "{:<18} {:<32} {:>10.1} ns  {:>6.2} M steps/s  {:>6.0}x real time",
            "scara-vertical",
            label,
            ns,
            1e3 / ns,
            1e6 / ns
        );
    }
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument filters rows.
    let filter = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    println!("{:<18} {:<32} {:>13}", "robot", "routine", "per call");
    for robot in [presets::scara(Orientation::Vertical), presets::puma560()] {
        bench_robot(&robot, filter.as_deref());
    }
    bench_simulation(filter.as_deref());
}
