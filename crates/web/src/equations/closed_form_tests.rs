//! The closed forms against the core's algorithms (CRBA, Christoffel symbols, the gravity
//! torque, the motor terms) at random states, on the lab's SCARA in both orientations and on
//! SCARAs with other masses, lengths and motors; and the models the forms do not describe are
//! refused.

use super::*;
use idlab_core::{all_terms, presets, Motor, Orientation, Workspace};
use nalgebra::Vector3;

/// Agreement of the closed forms with the core, relative to the size of the term (both are
/// exact in f64: only rounding separates them).
const CLOSED_FORM_RTOL: f64 = 1e-11;
/// Random states per robot.
const STATES: usize = 300;

/// A small xorshift generator: reproducible states without a dependency.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vec3(&mut self, lo: f64, hi: f64) -> [f64; 3] {
        [0; 3].map(|_| self.uniform(lo, hi))
    }
}

fn rows(m: &nalgebra::DMatrix<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| m[(r, c)]))
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    let scale = 1.0 + want.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= CLOSED_FORM_RTOL * scale,
            "{what}[{k}]: closed form {g}, core {w}\n closed {got:?}\n core   {want:?}"
        );
    }
}

/// The lab's SCARA with other masses, lengths, boxes and motors (geared, with rotor inertia).
fn variant(orientation: Orientation, rng: &mut Rng) -> Robot {
    let mut robot = presets::scara(orientation);
    for k in 0..3 {
        let mut link = robot.links()[k].clone();
        link.mass = rng.uniform(0.05, 2.0);
        if k < 2 {
            link.a = rng.uniform(0.1, 1.0);
            link.com = Vector3::new(-link.a * rng.uniform(0.1, 0.9), 0.0, 0.0);
        }
        let size = [link.a.max(0.02), 0.04, rng.uniform(0.02, 0.1)];
        link.inertia = idlab_core::box_inertia(link.mass, size);
        link.motor = Motor {
            gear_ratio: rng.uniform(1.0, 50.0),
            jm: rng.uniform(0.0, 1e-4),
            bm: rng.uniform(0.0, 0.2),
            km: rng.uniform(0.01, 1.0),
            ..Motor::SIMTWO
        };
        link.motor.kb = link.motor.km;
        robot = robot.with_link(k, link).unwrap();
    }
    robot
}

fn check(robot: &Robot, vertical: bool, rng: &mut Rng) {
    let k = ScaraConstants::from_robot(robot).unwrap();
    let mut ws = Workspace::new(robot);
    for _ in 0..STATES {
        let q = [
            rng.uniform(-3.2, 3.2),
            rng.uniform(-3.2, 3.2),
            rng.uniform(-0.05, 0.08),
        ];
        let qd = rng.vec3(-4.0, 4.0);
        all_terms(robot, &mut ws, &q, &qd);
        let closed = k.terms(vertical, &q, &qd);
        let name = robot.name();
        assert_close(
            &format!("{name}: M"),
            closed.m.as_flattened(),
            rows(&ws.m).as_flattened(),
        );
        assert_close(
            &format!("{name}: C"),
            closed.c.as_flattened(),
            rows(&ws.c).as_flattened(),
        );
        assert_close(
            &format!("{name}: B"),
            closed.b.as_flattened(),
            rows(&ws.b).as_flattened(),
        );
        let phi = [ws.phi[0], ws.phi[1], ws.phi[2]];
        assert_close(&format!("{name}: phi"), &closed.phi, &phi);
    }
}

#[test]
fn closed_forms_equal_the_cores_terms_on_the_lab_scara_in_both_orientations() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    check(&presets::scara(Orientation::Horizontal), false, &mut rng);
    check(&presets::scara(Orientation::Vertical), true, &mut rng);
    check(
        &presets::scara_with_gravity(Orientation::Vertical, presets::G_ENGINE),
        true,
        &mut rng,
    );
}

#[test]
fn closed_forms_equal_the_cores_terms_on_other_scaras() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..20 {
        for (orientation, vertical) in [
            (Orientation::Horizontal, false),
            (Orientation::Vertical, true),
        ] {
            let robot = variant(orientation, &mut rng);
            check(&robot, vertical, &mut rng);
        }
    }
}

#[test]
fn the_wrong_phi_differs_from_the_cores_so_the_check_can_fail() {
    let robot = presets::scara(Orientation::Vertical);
    let k = ScaraConstants::from_robot(&robot).unwrap();
    let mut ws = Workspace::new(&robot);
    let (q, qd) = ([0.3, -0.7, 0.01], [0.5, -1.0, 0.0]);
    all_terms(&robot, &mut ws, &q, &qd);
    let horizontal = k.terms(false, &q, &qd).phi;
    assert!((horizontal[0] - ws.phi[0]).abs() > 1.0);
}

#[test]
fn models_the_closed_forms_do_not_describe_are_refused_with_a_reason() {
    let planar = presets::planar_2r();
    let e = ScaraConstants::from_robot(&planar).unwrap_err();
    assert!(e.contains("another chain"), "{e}");
    let scara = presets::scara(Orientation::Horizontal);
    let mut link = scara.links()[0].clone();
    link.com = Vector3::new(-0.3, 0.05, 0.0);
    let offset = scara.with_link(0, link).unwrap();
    let e = ScaraConstants::from_robot(&offset).unwrap_err();
    assert!(e.contains("differs"), "{e}");
}
