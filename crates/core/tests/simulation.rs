//! The seed's experiments, reproduced by the session and pinned: PID's gravity droop, computed
//! torque's critically damped convergence, friction's dead band, gravity compensation, circle
//! tracking, energy, divergence, pulses, the pen trace.
#![allow(clippy::unwrap_used)]

use idlab_core::control::{
    CommandKind, ComputedTorque, Controller, GravityCompensation, Manual, Pid, PidGains, TaskSpace,
    PID_PERIOD_S, SIMTWO_KD, SIMTWO_KP,
};
use idlab_core::presets::{self, PlantOptions};
use idlab_core::reference::{Reference, TaskPath};
use idlab_core::scara_ik::{Elbow, Scara};
use idlab_core::sim::metrics::metrics;
use idlab_core::sim::{ForceKind, LogColumn, PointForce};
use idlab_core::{
    forward_kinematics, gravity_torque, kinetic_energy, potential_energy, Orientation, Robot,
    Session, SessionConfig, SessionError, Workspace,
};
use nalgebra::Vector3;

const SET_POINT: [f64; 3] = [0.6, 0.4, 0.0];
const START: [f64; 3] = [0.0, 0.0, 0.0];
/// 0.1 degree, rad.
const TENTH_DEGREE: f64 = 0.1 * std::f64::consts::PI / 180.0;
const WN: f64 = 5.0;

fn set_point(model: &Robot) -> Reference {
    Reference::task(model, TaskPath::SetPoint(SET_POINT), Elbow::Negative).unwrap()
}

fn session(
    plant: Robot,
    model: Robot,
    controller: Controller,
    reference: Reference,
    period_s: f64,
) -> Session {
    let config = SessionConfig {
        control_period_s: period_s,
        log_capacity: 100_000,
        ..SessionConfig::default()
    };
    Session::new(plant, model, controller, reference, config, &START).unwrap()
}

fn error(s: &Session) -> Vec<f64> {
    (0..3)
        .map(|k| s.q()[k] - s.reference_sample().q[k])
        .collect()
}

/// A PID with the textbook derivative (for idlab's critically damped Kd, in V s/rad).
fn textbook_pid(gains: PidGains) -> Pid {
    let mut pid = Pid::new(gains);
    pid.derivative = idlab_core::control::Derivative::Textbook;
    pid
}

fn ct(wn: f64) -> Controller {
    Controller::ComputedTorque(ComputedTorque::new(&[wn; 3]))
}

/// K = r Km / R: volts to joint torque at rest.
fn volt_gain(robot: &Robot, k: usize) -> f64 {
    let m = &robot.links()[k].motor;
    m.gear_ratio * m.km / m.resistance
}

#[test]
fn pid_droops_by_the_fixed_point_its_gains_predict_under_gravity_with_either_derivative() {
    use idlab_core::control::Derivative;
    let v = Orientation::Vertical;
    let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
    let model = presets::scara_model(v);
    // The lab's PID (the scene's gains, per-sample derivative) and idlab's option (critically
    // damped Kd, textbook derivative): the droop depends on Kp only.
    let scene = Pid::new(PidGains::simtwo());
    let mut textbook = Pid::new(PidGains::critically_damped(
        &model,
        &[3.0, 4.0, 5.0],
        &START,
    ));
    textbook.derivative = Derivative::Textbook;
    assert_eq!(scene.derivative, Derivative::PerSample, "the default");
    for pid in [scene, textbook] {
        let gains = pid.gains.clone();
        let mut s = session(
            plant.clone(),
            model.clone(),
            Controller::Pid(pid),
            set_point(&model),
            0.04,
        );
        s.run_for(10.0).unwrap();
        let q_d = s.reference_sample().q.clone();
        // The fixed point e = phi(q_d - e) / (Kp K) with the plant's gravity (e = q_d - q).
        let mut ws = Workspace::new(&plant);
        let e = idlab_core::control::pid_droop(&plant, &q_d, &gains.kp);
        let got = error(&s);
        // At rest each joint's friction makes up the difference between gravity and the
        // motor, and that takes no more than Fc ...
        forward_kinematics(&plant, &mut ws, s.q());
        gravity_torque(&plant, &mut ws);
        assert!(
            s.qd().iter().all(|v| v.abs() < 1e-6),
            "not at rest: {:?}",
            s.qd()
        );
        for k in 0..2 {
            let friction = ws.phi[k] - s.motors()[k].torque;
            let fc = plant.links()[k].motor.coulomb;
            assert!(
                friction.abs() <= fc * 1.02,
                "joint {}: friction {friction} > Fc {fc}",
                k + 1
            );
        }
        // ... so the droop is the fixed point, give or take Fc / (Kp K) and the slope of phi.
        for k in 0..2 {
            let band = plant.links()[k].motor.coulomb / (gains.kp[k] * volt_gain(&plant, k));
            let droop = -got[k];
            assert!(
                (droop - e[k]).abs() <= 1.5 * band,
                "joint {}: droop {:.3} deg, fixed point {:.3} deg, band {:.3} deg",
                k + 1,
                droop.to_degrees(),
                e[k].to_degrees(),
                band.to_degrees()
            );
        }
        // About 7.6 and 2.0 degrees here.
        assert!((6.5..8.5).contains(&e[0].to_degrees()) && (1.5..2.5).contains(&e[1].to_degrees()));
    }
}

/// Largest departure of the logged error from e0 (1 + wn t) exp(-wn t), relative to e0.
fn departure_from_critical_damping(s: &Session) -> f64 {
    let log = s.log();
    let (cq, cqd) = (log.column(LogColumn::Q), log.column(LogColumn::QDesired));
    let e0: Vec<f64> = (0..3)
        .map(|k| log.row(0)[cq + k] - log.row(0)[cqd + k])
        .collect();
    let scale = e0.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    let mut worst = 0.0_f64;
    for row in log.rows() {
        let t = row[0];
        for k in 0..3 {
            let analytic = e0[k] * (1.0 + WN * t) * (-WN * t).exp();
            worst = worst.max((row[cq + k] - row[cqd + k] - analytic).abs() / scale);
        }
    }
    worst
}

#[test]
fn computed_torque_with_an_exact_model_is_critically_damped() {
    for orientation in [Orientation::Vertical, Orientation::Horizontal] {
        let model = presets::scara_model(orientation);
        let plant = presets::scara_plant(orientation, PlantOptions::exact()).unwrap();
        assert_eq!(plant, model, "an exact model is the plant itself");
        let run = |period_s: f64| {
            let config = SessionConfig {
                dt_s: period_s,
                control_period_s: period_s,
                log_capacity: 100_000,
                ..SessionConfig::default()
            };
            let mut s = Session::new(
                plant.clone(),
                model.clone(),
                ct(WN),
                set_point(&model),
                config,
                &START,
            )
            .unwrap();
            s.run_for(3.0).unwrap();
            s
        };
        let s = run(0.001);
        let e = error(&s);
        assert!(
            e[0].abs() < TENTH_DEGREE && e[1].abs() < TENTH_DEGREE && e[2].abs() < 1e-4,
            "{e:?}"
        );
        // Between samples the held torque meets the motor's continuous braking B qd, cancelled
        // only at the samples: the response departs from the analytic one by about
        // B T / (2 M_22) (5% at T = 1 ms) and converges to it as T shrinks.
        let coarse = departure_from_critical_damping(&s);
        let fine = departure_from_critical_damping(&run(0.00025));
        assert!(coarse < 0.06, "{orientation:?}: {coarse:.4} of e0 at 1 ms");
        assert!(
            fine < coarse / 3.0,
            "{orientation:?}: {fine:.4} at 0.25 ms vs {coarse:.4} at 1 ms"
        );
    }
}

#[test]
fn horizontal_scara_feels_no_gravity_on_its_revolute_joints() {
    let model = presets::scara_model(Orientation::Horizontal);
    let mut ws = Workspace::new(&model);
    for q in [[0.3, -1.0, 0.02], [2.0, 0.5, 0.0], [-1.0, 3.0, 0.1]] {
        forward_kinematics(&model, &mut ws, &q);
        gravity_torque(&model, &mut ws);
        assert!(ws.phi[0].abs() < 1e-15 && ws.phi[1].abs() < 1e-15);
        assert!((ws.phi[2] + 0.1 * 9.8).abs() < 1e-12);
    }
}

#[test]
fn computed_torque_at_simtwos_40_ms_converges_more_slowly() {
    let v = Orientation::Vertical;
    let run = |secs: f64| {
        let plant = presets::scara_plant(v, PlantOptions::exact()).unwrap();
        let model = presets::scara_model(v);
        let mut s = session(plant, model.clone(), ct(WN), set_point(&model), 0.04);
        s.run_for(secs).unwrap();
        error(&s)
    };
    let at_3 = run(3.0);
    let at_10 = run(10.0);
    // Slower than at 1 ms (where 3 s suffice) ...
    assert!(
        at_3.iter().take(2).any(|e| e.abs() > TENTH_DEGREE),
        "{at_3:?}"
    );
    // ... but it converges within 10 s.
    assert!(
        at_10.iter().take(2).all(|e| e.abs() < TENTH_DEGREE),
        "{at_10:?}"
    );
}

#[test]
fn friction_leaves_computed_torque_inside_its_dead_band_and_a_larger_wn_shrinks_it() {
    let v = Orientation::Vertical;
    let final_state = |wn: f64| {
        let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
        let model = presets::scara_model(v);
        let mut s = session(
            plant.clone(),
            model.clone(),
            ct(wn),
            set_point(&model),
            0.001,
        );
        s.run_for(6.0).unwrap();
        // At rest the friction each joint needs to stay put is f = M K0 e + phi_plant - phi_model
        // (e = q - q_d); inside the dead band every |f_k| <= Fc.
        assert!(
            s.qd().iter().all(|v| v.abs() < 1e-9),
            "not at rest: {:?}",
            s.qd()
        );
        let e = error(&s);
        let q = s.q().to_vec();
        let mut ws_m = Workspace::new(&model);
        let mut ws_p = Workspace::new(&plant);
        idlab_core::all_terms(&model, &mut ws_m, &q, &[0.0; 3]);
        forward_kinematics(&plant, &mut ws_p, &q);
        gravity_torque(&plant, &mut ws_p);
        for k in 0..3 {
            let mut f = ws_p.phi[k] - ws_m.phi[k];
            for j in 0..3 {
                f += ws_m.m[(k, j)] * wn * wn * e[j];
            }
            let fc = plant.links()[k].motor.coulomb;
            assert!(
                f.abs() <= fc * 1.001 + 1e-9,
                "wn {wn}: joint {} needs friction {f} > Fc {fc}",
                k + 1
            );
        }
        e
    };
    // wn 8, not 15 (as before the motor's braking current in torque mode went through the
    // current slew and the +-Imax clamp, as in SimTwo): at wn 10 and more with a 1 ms period
    // joint 2 accelerates faster than the 0.5 A/ms slew lets the braking current follow and
    // turns faster than the 20 A clamp's 4.29 rad/s, the plant brakes less than the model's
    // B qd assumes, and the run feeds itself.
    let small = final_state(WN);
    let large = final_state(1.6 * WN);
    let norm = |e: &[f64]| e.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        norm(&large) < norm(&small) / 2.0,
        "wn 8: {large:?} vs wn 5: {small:?}"
    );
    // The size is about Fc / (M_kk wn^2): joint 2's band at wn = 5 is about 2.6 degrees.
    let model = presets::scara_model(v);
    let mut ws = Workspace::new(&model);
    idlab_core::all_terms(&model, &mut ws, &START, &[0.0; 3]);
    assert!(small[1].abs() < 1.5 * 0.03 / (0.0267 * WN * WN));
}

#[test]
fn gravity_compensation_holds_a_pose_and_drifts_when_pushed() {
    for orientation in [Orientation::Vertical, Orientation::Horizontal] {
        let plant = presets::scara_plant(orientation, PlantOptions::default()).unwrap();
        let model = presets::scara_model(orientation);
        let config = SessionConfig::default();
        let q0 = [0.4, -0.8, 0.0];
        let reference = Reference::joint_set_point(&model, &q0).unwrap();
        let mut s = Session::new(
            plant,
            model,
            Controller::Gravity(GravityCompensation),
            reference,
            config,
            &q0,
        )
        .unwrap();
        s.run_for(2.0).unwrap();
        let held: f64 = s
            .q()
            .iter()
            .zip(&q0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            held < TENTH_DEGREE,
            "{orientation:?}: released arm moved {held} rad"
        );
        // Push the tip of link 2 sideways for half a second.
        s.set_force(Some(PointForce {
            link: 1,
            point: Vector3::zeros(),
            kind: ForceKind::Constant(Vector3::new(0.0, 0.0, 0.0) + Vector3::new(-3.0, 3.0, 0.0)),
        }));
        s.run_for(0.5).unwrap();
        s.set_force(None);
        s.run_for(3.0).unwrap();
        let pushed_to = s.q().to_vec();
        let moved = (pushed_to[0] - q0[0]).abs() + (pushed_to[1] - q0[1]).abs();
        assert!(
            moved > 0.1,
            "{orientation:?}: the push moved it only {moved} rad"
        );
        // It stays where it was left.
        s.run_for(2.0).unwrap();
        let drift: f64 = s
            .q()
            .iter()
            .zip(&pushed_to)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            drift < TENTH_DEGREE,
            "{orientation:?}: drifted {drift} rad after the push"
        );
    }
}

fn circle(model: &Robot) -> Reference {
    let path = TaskPath::Circle {
        center: [0.6, 0.2],
        z: 0.0,
        radius: 0.15,
        period_s: 4.0,
    };
    Reference::task(model, path, Elbow::Negative).unwrap()
}

fn circle_error(controller: Controller, coulomb: bool, payload_kg: f64) -> f64 {
    let v = Orientation::Vertical;
    let options = PlantOptions {
        coulomb,
        payload_kg,
        ..PlantOptions::default()
    };
    let plant = presets::scara_plant(v, options).unwrap();
    let model = presets::scara_model(v);
    let mut s = session(plant, model.clone(), controller, circle(&model), 0.01);
    s.run_for(8.0).unwrap();
    metrics(&s).path_rms_error_m.unwrap()
}

#[test]
fn computed_torque_tracks_a_circle_ten_times_better_than_pid_and_a_payload_narrows_the_gap() {
    let model = presets::scara_model(Orientation::Vertical);
    let pid = || {
        Controller::Pid(textbook_pid(PidGains::critically_damped(
            &model,
            &[3.0, 4.0, 5.0],
            &START,
        )))
    };
    // The plant's g = 9.81 against the model's 9.8, no Coulomb friction: the model-based
    // controller's edge.
    let (ct_err, pid_err) = (
        circle_error(ct(WN), false, 0.0),
        circle_error(pid(), false, 0.0),
    );
    assert!(
        ct_err * 10.0 <= pid_err,
        "computed torque {ct_err} m vs PID {pid_err} m"
    );
    // SimTwo's uncompensated 0.03 N m of Coulomb friction costs computed torque about
    // Fc / (M_22 wn^2) on joint 2 (centimetres at the pen); it still wins by more than 5x.
    let (ct_fc, pid_fc) = (
        circle_error(ct(WN), true, 0.0),
        circle_error(pid(), true, 0.0),
    );
    assert!(
        ct_fc > ct_err && ct_fc * 5.0 <= pid_fc,
        "with friction: {ct_fc} m vs {pid_fc} m"
    );
    // A 20% error on the pen's mass (0.02 kg the model does not know) narrows the gap.
    let payload = 0.2 * 0.1;
    let (ct_loaded, pid_loaded) = (
        circle_error(ct(WN), false, payload),
        circle_error(pid(), false, payload),
    );
    assert!(
        ct_loaded > 1.5 * ct_err,
        "payload: computed torque {ct_loaded} vs {ct_err}"
    );
    assert!(
        pid_loaded / ct_loaded < 0.5 * pid_err / ct_err,
        "advantage {} with payload vs {} without",
        pid_loaded / ct_loaded,
        pid_err / ct_err
    );
}

#[test]
fn task_space_inverse_dynamics_reaches_the_point_without_inverse_kinematics() {
    let v = Orientation::Vertical;
    let plant = presets::scara_plant(v, PlantOptions::exact()).unwrap();
    let model = presets::scara_model(v);
    let config = SessionConfig {
        control_period_s: 0.01,
        ..SessionConfig::default()
    };
    let q0 = [0.3, -0.6, 0.0];
    let reference = set_point(&model);
    let mut s = Session::new(
        plant,
        model,
        Controller::TaskSpace(TaskSpace::new([WN; 3], 3)),
        reference,
        config,
        &q0,
    )
    .unwrap();
    s.run_for(4.0).unwrap();
    let p = s.pen_position();
    let miss = ((p.x - SET_POINT[0]).powi(2)
        + (p.y - SET_POINT[1]).powi(2)
        + (p.z - SET_POINT[2]).powi(2))
    .sqrt();
    assert!(miss < 1e-4, "pen at {p}, {miss} m from the set point");
}

fn passive_energy(s: &mut Session, ws: &mut Workspace) -> f64 {
    let (q, qd) = (s.q().to_vec(), s.qd().to_vec());
    forward_kinematics(s.plant(), ws, &q);
    kinetic_energy(s.plant(), ws, &qd) + potential_energy(s.plant(), ws)
}

#[test]
fn zero_commands_conserve_energy_without_friction_and_the_motors_never_create_it() {
    let v = Orientation::Vertical;
    let q0 = [0.3, -0.7, 0.05];
    // No friction of any kind: no viscous, no Coulomb, no back-EMF coupling.
    let mut frictionless = presets::scara_plant(v, PlantOptions::exact()).unwrap();
    for i in 0..3 {
        let mut link = frictionless.links()[i].clone();
        link.motor.km = 0.0;
        link.motor.kb = 0.0;
        link.motor.bm = 0.0;
        frictionless = frictionless.with_link(i, link).unwrap();
    }
    let zero = || Controller::Manual(Manual::hold(CommandKind::Voltage, &[0.0; 3]));
    let model = presets::scara_model(v);
    let reference = Reference::joint_set_point(&model, &q0).unwrap();
    let mut s = Session::new(
        frictionless.clone(),
        model.clone(),
        zero(),
        reference.clone(),
        SessionConfig::default(),
        &q0,
    )
    .unwrap();
    let mut ws = Workspace::new(&frictionless);
    let e0 = passive_energy(&mut s, &mut ws);
    let mut worst = 0.0_f64;
    for _ in 0..5000 {
        s.step().unwrap();
        worst = worst.max((passive_energy(&mut s, &mut ws) - e0).abs());
    }
    assert!(
        worst < 1e-6 * (1.0 + e0.abs()),
        "energy drifted by {worst} J"
    );
    // SimTwo's plant at 0 V: back-EMF braking, viscous and Coulomb friction only take energy.
    let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
    let mut s = Session::new(
        plant.clone(),
        model,
        zero(),
        reference,
        SessionConfig::default(),
        &q0,
    )
    .unwrap();
    let mut ws = Workspace::new(&plant);
    let mut last = passive_energy(&mut s, &mut ws);
    let start = last;
    for _ in 0..5000 {
        s.step().unwrap();
        let e = passive_energy(&mut s, &mut ws);
        assert!(
            e <= last + 1e-9,
            "energy rose from {last} to {e} at t = {}",
            s.t_s()
        );
        last = e;
    }
    assert!(
        last < start - 0.1,
        "the falling arm must lose energy to its motors"
    );
}

#[test]
fn a_diverging_run_stops_with_the_joint_and_the_time_and_reset_recovers() {
    // wn = 100 rad/s sampled every 40 ms is far past the discrete stability limit.
    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let mut s = session(
        presets::scara_plant(v, PlantOptions::default()).unwrap(),
        model.clone(),
        ct(100.0),
        set_point(&model),
        0.04,
    );
    let err = s.run_for(5.0).unwrap_err();
    match &err {
        SessionError::Diverged { joint, t_s, what } => {
            assert!((1..=3).contains(joint) && *t_s > 0.0 && *t_s < 5.0, "{err}");
            assert!(
                what.contains("speed") || what.contains("position"),
                "{what}"
            );
        }
        other => panic!("expected divergence, got {other:?}"),
    }
    assert!(err.to_string().contains("diverged"));
    assert_eq!(
        s.step().unwrap_err(),
        err,
        "a stopped session stays stopped"
    );
    s.reset(&START).unwrap();
    s.set_controller(ct(WN));
    s.run_for(1.0).unwrap();
    assert!(s.q().iter().all(|q| q.is_finite()));
}

/// The scene's PID from q = 0 towards the set point, with the scene's Kd read as `form`.
fn scene_pid_run(form: idlab_core::control::Derivative, seconds: f64) -> Session {
    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
    let mut pid = Pid::new(PidGains::simtwo());
    pid.derivative = form;
    let mut s = session(
        plant,
        model.clone(),
        Controller::Pid(pid),
        set_point(&model),
        0.04,
    );
    s.run_for(seconds).unwrap();
    s
}

#[test]
fn the_scenes_kd_per_sample_settles_and_read_per_second_chatters() {
    // Was: "the scene's derivative gains chatter instead of settling", which read Kd (25, 50,
    // 1) as textbook V s/rad gains. SimTwo's CalcPID of the lab's build differences two 10 ms
    // samples without dividing by time (seed's scene, `kd='25'`...): per sample, it settles.
    use idlab_core::control::Derivative;
    let late_limits = |s: &Session| {
        let log = s.log();
        let cv = log.column(LogColumn::Voltage);
        let late: Vec<f64> = log.rows().filter(|r| r[0] > 4.0).map(|r| r[cv]).collect();
        let highs = late.iter().filter(|v| **v >= 23.9).count();
        let lows = late.iter().filter(|v| **v <= -23.9).count();
        (highs, lows)
    };
    let per_second = scene_pid_run(Derivative::Textbook, 5.0);
    let (highs, lows) = late_limits(&per_second);
    assert!(
        highs > 5 && lows > 5,
        "read per second: {highs} samples at +24 V, {lows} at -24 V"
    );
    let per_sample = scene_pid_run(Derivative::PerSample, 5.0);
    assert_eq!(
        late_limits(&per_sample),
        (0, 0),
        "per sample: no saturation"
    );
    assert!(per_sample.qd().iter().all(|v| v.abs() < 1e-3));
    // Per sample is the textbook derivative with Kd T: the same run to round-off.
    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
    let mut pid = Pid::new(PidGains {
        kd: SIMTWO_KD.iter().map(|kd| kd * PID_PERIOD_S).collect(),
        ..PidGains::simtwo()
    });
    pid.derivative = Derivative::Textbook;
    let mut textbook = session(
        plant,
        model.clone(),
        Controller::Pid(pid),
        set_point(&model),
        0.04,
    );
    textbook.run_for(5.0).unwrap();
    for k in 0..3 {
        assert!((textbook.q()[k] - per_sample.q()[k]).abs() < 1e-9);
    }
}

#[test]
fn the_first_pid_sample_after_a_set_point_step_kicks_joint_2_to_the_24_v_limit() {
    // SimTwo keeps ek_1 across a new reference: the first sample's derivative is Kd times the
    // whole step of the error, Kd2 (e - 0) = 50 * 1.9 V for joint 2 (step from q = 0 to the
    // IK of the set point), far past Vmax, so the first voltage is the 24 V limit.
    use idlab_core::control::Derivative;
    let s = scene_pid_run(Derivative::PerSample, 0.005);
    let log = s.log();
    let (cv, cqd) = (
        log.column(LogColumn::Voltage),
        log.column(LogColumn::QDesired),
    );
    let first = log.row(0);
    let kick = SIMTWO_KP[1] * first[cqd + 1] + SIMTWO_KD[1] * first[cqd + 1];
    assert!(kick.abs() > 24.0, "the unclamped kick {kick} V");
    assert_eq!(
        first[cv + 1],
        24.0_f64.copysign(kick),
        "joint 2's first voltage"
    );
}

#[test]
fn a_manual_pulse_lasts_one_control_period() {
    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let plant = presets::scara_plant(h, PlantOptions::default()).unwrap();
    let reference = Reference::joint_set_point(&model, &START).unwrap();
    let pulse = Controller::Manual(Manual::pulse(CommandKind::Voltage, &[20.0, 20.0, -30.0]));
    let mut s = session(plant, model, pulse, reference, 0.04);
    s.run_for(0.2).unwrap();
    let log = s.log();
    let cv = log.column(LogColumn::Voltage);
    // Clamped to 24 V and lasting one 40 ms period.
    assert_eq!(&log.row(0)[cv..cv + 3], &[20.0, 20.0, -24.0]);
    for i in 1..log.len() {
        assert_eq!(&log.row(i)[cv..cv + 3], &[0.0, 0.0, 0.0], "row {i}");
    }
    // Joint 2 swings; joint 1 recoils through the inertia coupling.
    assert!(s.q()[1] > 0.1, "the pulse moved joint 2 by {}", s.q()[1]);
}

#[test]
fn the_pen_draws_only_while_it_touches_and_the_trace_is_bounded() {
    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let plant = presets::scara_plant(h, PlantOptions::exact()).unwrap();
    let up = Reference::task(&model, TaskPath::SetPoint([0.6, 0.4, 0.0]), Elbow::Negative).unwrap();
    let config = SessionConfig {
        control_period_s: 0.01,
        trace_capacity: 500,
        ..SessionConfig::default()
    };
    let q0 = Scara::from_robot(&model)
        .unwrap()
        .inverse(0.6, 0.4, 0.0, Elbow::Negative)
        .unwrap();
    let mut s = Session::new(plant, model.clone(), ct(10.0), up, config, &q0).unwrap();
    s.run_for(0.5).unwrap();
    assert!(s.trace().is_empty() && !s.pen_touching());
    // Pen down (q3 = 0.075 m means z = -0.075) and draw a circle.
    let path = TaskPath::Circle {
        center: [0.6, 0.2],
        z: -0.075,
        radius: 0.15,
        period_s: 4.0,
    };
    s.set_reference(Reference::task(&model, path, Elbow::Negative).unwrap());
    s.run_for(6.0).unwrap();
    assert!(s.pen_touching());
    assert_eq!(s.trace().len(), 500, "capped at the configured size");
    assert!(s.trace_added() > 500);
    // Every kept point lies near the circle.
    for p in s.trace().iter().skip(10) {
        let r = ((p.x_m - 0.6).powi(2) + (p.y_m - 0.2).powi(2)).sqrt();
        assert!((r - 0.15).abs() < 0.01, "trace point at radius {r}");
        assert_eq!(p.color, [128, 0, 0]);
    }
    s.clear_trace();
    assert!(s.trace().is_empty());
}

#[test]
fn references_are_consistent_and_unreachable_ones_are_refused_by_name() {
    let model = presets::scara_model(Orientation::Vertical);
    let mut ws = Workspace::new(&model);
    let reference = circle(&model);
    let dt = 1e-5;
    let sample = |t: f64, ws: &mut Workspace| {
        let mut out = idlab_core::reference::ReferenceSample::new(3);
        reference.sample(&model, ws, t, &mut out);
        out
    };
    for t in [0.3, 1.1, 2.7] {
        let (a, b, c) = (
            sample(t - dt, &mut ws),
            sample(t, &mut ws),
            sample(t + dt, &mut ws),
        );
        for k in 0..3 {
            let qd_fd = (c.q[k] - a.q[k]) / (2.0 * dt);
            let qdd_fd = (c.qd[k] - a.qd[k]) / (2.0 * dt);
            assert!((qd_fd - b.qd[k]).abs() < 1e-6, "qd_d {k} at {t}");
            assert!((qdd_fd - b.qdd[k]).abs() < 1e-4, "qdd_d {k} at {t}");
        }
        forward_kinematics(&model, &mut ws, &b.q);
        let p = ws.tool_position();
        assert!((p.x - b.x[0]).abs() < 1e-12 && (p.y - b.x[1]).abs() < 1e-12);
    }
    let far = TaskPath::Circle {
        center: [0.8, 0.3],
        z: 0.0,
        radius: 0.3,
        period_s: 4.0,
    };
    let msg = Reference::task(&model, far, Elbow::Negative)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("circle point") && msg.contains("out of reach"),
        "{msg}"
    );
    let path = TaskPath::Polyline {
        points: vec![[0.6, 0.2, 0.0], [0.5, 0.3, 0.0], [1.5, 0.0, 0.0]],
        speed: 0.1,
        times: vec![],
    };
    let msg = Reference::task(&model, path, Elbow::Negative)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("point 3"), "{msg}");
    // A segment that passes through the unreachable core near the base.
    let path = TaskPath::Polyline {
        points: vec![[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]],
        speed: 0.1,
        times: vec![],
    };
    let msg = Reference::task(&model, path, Elbow::Negative)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("segment 1"), "{msg}");
    assert!(Reference::task(
        &presets::puma560(),
        TaskPath::SetPoint([0.5, 0.0, 0.0]),
        Elbow::Negative
    )
    .is_err());
}

#[test]
fn the_log_has_the_documented_columns() {
    let model = presets::scara_model(Orientation::Vertical);
    let s = session(
        presets::scara_plant(Orientation::Vertical, PlantOptions::default()).unwrap(),
        model.clone(),
        ct(WN),
        set_point(&model),
        0.04,
    );
    assert_eq!(
        s.log().header(),
        "t,q1,q2,q3,q_d1,q_d2,q_d3,qd1,qd2,qd3,u1,u2,u3,V1,V2,V3,I1,I2,I3,pen_x,pen_y,pen_z"
    );
}

#[test]
fn the_table_stops_the_pen_at_the_end_of_its_travel() {
    // Horizontal, a large payload pressing the pen down: without the stop it would sink.
    let h = Orientation::Horizontal;
    let model = presets::scara_model(h);
    let options = PlantOptions {
        payload_kg: 1.0,
        ..PlantOptions::default()
    };
    let plant = presets::scara_plant(h, options).unwrap();
    let reference = Reference::joint_set_point(&model, &[0.3, -0.5, 0.075]).unwrap();
    let mut s = session(plant, model, ct(WN), reference, 0.01);
    let mut deepest: f64 = 0.0;
    for _ in 0..3000 {
        s.step().unwrap();
        deepest = deepest.max(s.q()[2]);
    }
    let stop = presets::PEN_TRAVEL.max;
    assert_eq!(deepest, stop, "the pen reached {deepest} m");
    assert_eq!(s.q()[2], stop);
    assert!(s.qd()[2] <= 0.0, "no speed into the table");
}

#[test]
fn the_physics_step_derivative_is_a_tenfold_textbook_kd() {
    // SimTwo's 2022 form, dividing by the 1 ms physics step at a 10 ms PID period: the same
    // run as ten times the textbook Kd.
    use idlab_core::control::Derivative;
    let v = Orientation::Vertical;
    let model = presets::scara_model(v);
    let run = |kd: [f64; 3], derivative: Derivative| {
        let gains = PidGains {
            kp: vec![3.0, 4.0, 5.0],
            ki: vec![0.0; 3],
            kd: kd.to_vec(),
        };
        let mut pid = Pid::new(gains);
        pid.derivative = derivative;
        let plant = presets::scara_plant(v, PlantOptions::default()).unwrap();
        let mut s = session(
            plant,
            model.clone(),
            Controller::Pid(pid),
            set_point(&model),
            0.04,
        );
        s.run_for(2.0).unwrap();
        s.q().to_vec()
    };
    let quirk = run([0.02, 0.01, 0.005], Derivative::PhysicsStep);
    let tenfold = run([0.2, 0.1, 0.05], Derivative::Textbook);
    let nominal = run([0.02, 0.01, 0.005], Derivative::Textbook);
    for k in 0..3 {
        assert!(
            (quirk[k] - tenfold[k]).abs() < 1e-9,
            "{quirk:?} vs {tenfold:?}"
        );
    }
    assert!(
        (quirk[0] - nominal[0]).abs() > 1e-6,
        "the quirk must change the run"
    );
}
