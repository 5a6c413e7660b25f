//! Nanoseconds per call of the dynamics algorithms, and physics steps per second of the lab,
//! natively (`cargo xtask bench`).
//!
//! A plain harness: each routine runs in batches sized to about 20 ms; the median batch gives
//! ns per call. The routines of the comparison with Pinocchio (`fk`, `crba`, `coriolis`,
//! `gravity`, `rnea`, `forward_dynamics`) each include the forward kinematics and cycle over
//! the same 1024 random states as the peer's benchmark (every value uniform in [-2, 2]).
//!
//! Arguments: `--json` prints one JSON object per line (`{"robot","routine","ns"}`, and for
//! whole lab steps `{"robot","routine":"lab_step","controller","ns","steps_per_s"}`); any other
//! word filters rows by robot, routine or controller; `--profile ROBOT ROUTINE [CALLS]` runs
//! one row a fixed number of times without timing (for `valgrind --tool=callgrind`), with
//! ROBOT `lab` and ROUTINE a controller for the lab step.

use std::hint::black_box;
use std::time::Instant;

use idlab_core::control::{
    ComputedTorque, Controller, GravityCompensation, PdGravity, Pid, PidGains, TaskSpace,
};
use idlab_core::presets::{PlantOptions, PEN_DOWN_M};
use idlab_core::reference::{Reference, TaskPath};
use idlab_core::scara_ik::Elbow;
use idlab_core::{
    all_terms, christoffel, coriolis_matrix, crba, forward_dynamics, forward_kinematics,
    gravity_torque, inertia_sum, inverse_dynamics, jacobians, mass_matrix, presets, rnea,
    Orientation, Robot, Session, SessionConfig, Workspace,
};

const BATCHES: usize = 15;
const BATCH_TARGET_S: f64 = 0.02;
/// States cycled through by the per-routine rows (as the peer's benchmark).
const STATES: usize = 1024;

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

/// How the bench runs: timed rows (human or JSON), or one row untimed for a profiler.
#[derive(Clone)]
enum Mode {
    Table,
    Json,
    Profile {
        robot: String,
        routine: String,
        calls: usize,
    },
}

impl Mode {
    fn wants(&self, filter: Option<&str>, robot: &str, routine: &str) -> bool {
        match self {
            Mode::Profile {
                robot: r,
                routine: t,
                ..
            } => r == robot && t == routine,
            _ => filter.is_none_or(|p| robot.contains(p) || routine.contains(p)),
        }
    }

    /// Runs `f` as this mode says; the ns per call when timed.
    fn measure(&self, mut f: impl FnMut()) -> Option<f64> {
        match self {
            Mode::Profile { calls, .. } => {
                for _ in 0..*calls {
                    f();
                }
                None
            }
            _ => Some(time(f)),
        }
    }
}

/// A small deterministic generator (the states only need to be the same from run to run).
struct Lcg(u64);

impl Lcg {
    /// Uniform in [-2, 2).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
    }
}

/// `STATES` states of `n` joints, flat: q, qd, qdd and u of state s at `s * n`.
struct States {
    n: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    u: Vec<f64>,
}

impl States {
    fn new(n: usize) -> States {
        let mut rng = Lcg(7);
        let mut v = || (0..STATES * n).map(|_| rng.next()).collect::<Vec<_>>();
        States {
            n,
            q: v(),
            qd: v(),
            qdd: v(),
            u: v(),
        }
    }

    fn at(v: &[f64], n: usize, s: usize) -> &[f64] {
        let s = s & (STATES - 1);
        &v[s * n..(s + 1) * n]
    }
}

/// One timed routine: state index, workspace.
type Routine<'a> = Box<dyn FnMut(usize, &mut Workspace) + 'a>;

fn bench_robot(robot: &Robot, mode: &Mode, filter: Option<&str>) {
    let n = robot.dof();
    let st = States::new(n);
    let (q, qd, qdd, u) = (&st.q, &st.qd, &st.qdd, &st.u);
    let at = |v, s| States::at(v, st.n, s);
    let mut ws = Workspace::new(robot);
    // (name in JSON, what, routine): each includes the forward kinematics.
    let rows: Vec<(&str, &str, Routine)> = vec![
        (
            "fk",
            "forward kinematics",
            Box::new(|s, ws| forward_kinematics(robot, ws, black_box(at(q, s)))),
        ),
        (
            "crba",
            "D by CRBA in joint frames",
            Box::new(|s, ws| mass_matrix(robot, ws, black_box(at(q, s)))),
        ),
        (
            "crba_frame0",
            "D by CRBA after frame-0 FK",
            Box::new(|s, ws| {
                forward_kinematics(robot, ws, black_box(at(q, s)));
                crba(robot, ws)
            }),
        ),
        (
            "coriolis",
            "Jacobians, Christoffel symbols, C",
            Box::new(|s, ws| {
                forward_kinematics(robot, ws, black_box(at(q, s)));
                jacobians(robot, ws);
                christoffel(robot, ws);
                coriolis_matrix(ws, black_box(at(qd, s)))
            }),
        ),
        (
            "gravity",
            "phi",
            Box::new(|s, ws| {
                forward_kinematics(robot, ws, black_box(at(q, s)));
                gravity_torque(robot, ws)
            }),
        ),
        (
            "rnea",
            "Newton-Euler in joint frames",
            Box::new(|s, ws| {
                let (qd, qdd) = (black_box(at(qd, s)), black_box(at(qdd, s)));
                inverse_dynamics(robot, ws, black_box(at(q, s)), qd, qdd)
            }),
        ),
        (
            "rnea_frame0",
            "Newton-Euler after frame-0 FK",
            Box::new(|s, ws| {
                forward_kinematics(robot, ws, black_box(at(q, s)));
                rnea(robot, ws, black_box(at(qd, s)), black_box(at(qdd, s)))
            }),
        ),
        (
            "forward_dynamics",
            "CRBA + bias + Cholesky",
            Box::new(|s, ws| {
                let _ = forward_dynamics(
                    robot,
                    ws,
                    black_box(at(q, s)),
                    black_box(at(qd, s)),
                    black_box(at(u, s)),
                );
            }),
        ),
        (
            "inertia_sum",
            "Jacobians, D by textbook sum",
            Box::new(|s, ws| {
                forward_kinematics(robot, ws, black_box(at(q, s)));
                jacobians(robot, ws);
                inertia_sum(robot, ws)
            }),
        ),
        (
            "all_terms",
            "all sheet matrices",
            Box::new(|s, ws| all_terms(robot, ws, black_box(at(q, s)), black_box(at(qd, s)))),
        ),
    ];
    for (name, what, mut f) in rows {
        if !mode.wants(filter, robot.name(), name) {
            continue;
        }
        let mut s = 0usize;
        let ns = mode.measure(|| {
            f(s, &mut ws);
            s = s.wrapping_add(1);
        });
        black_box(&ws);
        match (mode, ns) {
            (Mode::Json, Some(ns)) => println!(
                "{{\"robot\":\"{}\",\"routine\":\"{name}\",\"ns\":{ns:.1}}}",
                robot.name()
            ),
            (_, Some(ns)) => println!(
                "{:<18} {:<18} {:<34} {:>10.1} ns",
                robot.name(),
                name,
                what,
                ns
            ),
            _ => {}
        }
    }
}

/// Physics steps per second of the lab (SCARA, horizontal as the lab opens, SimTwo's plant
/// with Coulomb friction, 1 ms steps, 40 ms control period (the PID its 10 ms), pen down on a
/// circle) with each controller.
fn bench_lab_step(mode: &Mode, filter: Option<&str>) {
    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let plant = presets::scara_plant(h, PlantOptions::default()).expect("plant");
    let q0 = [0.3, -0.6, PEN_DOWN_M];
    // The circle at the pen's down height: the pen touches the table all the way round.
    let circle = TaskPath::Circle {
        center: [0.6, 0.2],
        z: -PEN_DOWN_M,
        radius: 0.15,
        period_s: 4.0,
    };
    let reference = Reference::task(&model, circle, Elbow::Negative).expect("reachable");
    let computed_torque = Controller::ComputedTorque(ComputedTorque::new(&[5.0; 3]));
    // The last run as the page runs it: the arm on RotUp's hinge (at rest on its stop).
    let controllers = [
        (
            Controller::Pid(Pid::new(PidGains::critically_damped(
                &model,
                &[3.0, 4.0, 5.0],
                &q0,
            ))),
            false,
        ),
        (computed_torque.clone(), false),
        (Controller::Gravity(GravityCompensation), false),
        (
            Controller::PdGravity(PdGravity::from_wn(&model, &[5.0; 3], &q0)),
            false,
        ),
        (Controller::TaskSpace(TaskSpace::new([5.0; 3], 3)), false),
        (computed_torque, true),
    ];
    let robot = plant.name().to_string();
    for (controller, on_rot_up) in controllers {
        let name = if on_rot_up {
            format!("{}-on-rot-up", controller.name())
        } else {
            controller.name().to_string()
        };
        let name = name.as_str();
        let wanted = match mode {
            Mode::Profile { robot, routine, .. } => robot == "lab" && routine == name,
            _ => filter.is_none_or(|p| "lab_step".contains(p) || name.contains(p)),
        };
        if !wanted {
            continue;
        }
        let config = SessionConfig {
            trace_capacity: 20_000,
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
        if on_rot_up {
            let hinge = idlab_core::lab::rot_up_hinge(plant.gravity().norm());
            let base = idlab_core::sim::TurningBase::new(hinge, &plant, 0.0)
                .expect("the arm on its hinge");
            s.set_turning_base(Some(base));
        }
        // Settle onto the circle before timing.
        let _ = s.run_for(2.0);
        let ns = mode.measure(|| {
            if s.step().is_err() || s.t_s() > 60.0 {
                let _ = s.reset(&q0);
            }
        });
        match (mode, ns) {
            (Mode::Json, Some(ns)) => println!(
                "{{\"robot\":\"{robot}\",\"routine\":\"lab_step\",\"controller\":\"{name}\",\"ns\":{ns:.1},\"steps_per_s\":{:.0}}}",
                1e9 / ns
            ),
            (_, Some(ns)) => println!(
                "{:<18} {:<18} {:<34} {:>10.1} ns  {:>6.2} M steps/s  {:>6.0}x real time",
                robot,
                "lab_step",
                name,
                ns,
                1e3 / ns,
                1e6 / ns
            ),
            _ => {}
        }
    }
}

fn main() {
    // `cargo bench` passes `--bench`.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut mode = Mode::Table;
    let mut filter = None;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--json" => mode = Mode::Json,
            "--profile" => {
                let robot = args.get(i + 1).cloned().unwrap_or_default();
                let routine = args.get(i + 2).cloned().unwrap_or_default();
                let calls = args
                    .get(i + 3)
                    .and_then(|c| c.parse().ok())
                    .unwrap_or(100_000);
                i += if args.get(i + 3).is_some_and(|c| c.parse::<usize>().is_ok()) {
                    3
                } else {
                    2
                };
                mode = Mode::Profile {
                    robot,
                    routine,
                    calls,
                };
            }
            a if a.starts_with("--") => {}
            a => filter = Some(a.to_string()),
        }
        i += 1;
    }
    if matches!(mode, Mode::Table) {
        println!(
            "{:<18} {:<18} {:<34} {:>13}",
            "robot", "routine", "what (each incl. FK)", "per call"
        );
    }
    for robot in [presets::scara(Orientation::Vertical), presets::puma560()] {
        bench_robot(&robot, &mode, filter.as_deref());
    }
    bench_lab_step(&mode, filter.as_deref());
}
