//! Shared test helpers: a seeded random generator and random valid DH arms.
#![allow(dead_code)]

use idlab_core::{JointKind, Limits, Link, Motor, Robot};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// SplitMix64: small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
    pub fn vector3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A physically valid inertia tensor: second moments a, b, c > 0 along random principal axes.
pub fn random_inertia(rng: &mut Rng) -> Matrix3<f64> {
    let (a, b, c) = (
        rng.uniform(0.001, 0.2),
        rng.uniform(0.001, 0.2),
        rng.uniform(0.001, 0.2),
    );
    let principal = Matrix3::from_diagonal(&Vector3::new(b + c, a + c, a + b));
    let axis = rng.vector3(-1.0, 1.0);
    let rot = Rotation3::new(axis * rng.uniform(0.0, 3.0)).into_inner();
    rot * principal * rot.transpose()
}

/// A motor with or without damping and rotor inertia.
pub fn random_motor(rng: &mut Rng, damped: bool) -> Motor {
    Motor {
        gear_ratio: rng.uniform(1.0, 20.0),
        km: if damped { rng.uniform(0.01, 1.0) } else { 0.0 },
        kb: if damped { rng.uniform(0.01, 1.0) } else { 0.0 },
        jm: rng.uniform(0.0, 1e-3),
        bm: if damped { rng.uniform(0.0, 0.1) } else { 0.0 },
        resistance: rng.uniform(0.1, 3.0),
        v_max: 24.0,
        i_max: 10.0,
        coulomb: 0.0,
        current_rate_max: f64::INFINITY,
    }
}

/// A random serial arm of `n` links: random joint types, DH constants, masses and tensors.
pub fn random_arm(rng: &mut Rng, n: usize, damped: bool) -> Robot {
    let links = (0..n)
        .map(|_| Link {
            joint: if rng.below(3) == 0 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            theta: rng.uniform(-3.0, 3.0),
            d: rng.uniform(-0.5, 0.5),
            a: rng.uniform(-0.8, 0.8),
            alpha: rng.uniform(-3.0, 3.0),
            mass: rng.uniform(0.1, 5.0),
            com: rng.vector3(-0.4, 0.4),
            inertia: random_inertia(rng),
            motor: random_motor(rng, damped),
            limits: Some(Limits {
                min: -10.0,
                max: 10.0,
            }),
        })
        .collect();
    let gravity = rng.vector3(-10.0, 10.0);
    Robot::new("random", gravity, links).expect("random arm is valid")
}

/// The presets plus `count` random arms of 1 to 7 links.
pub fn robots(seed: u64, count: usize) -> Vec<Robot> {
    let mut rng = Rng::new(seed);
    let mut all: Vec<Robot> = idlab_core::presets::NAMES
        .iter()
        .map(|n| idlab_core::presets::by_name(n).expect("preset"))
        .collect();
    for i in 0..count {
        let n = 1 + rng.below(7);
        let damped = rng.below(2) == 0;
        let arm = random_arm(&mut rng, n, damped);
        // Every third arm with all joint axes parallel (twists of 0, pi or -pi), which the
        // joint-frame recursions compute in their short form (`Robot::parallel_axes`).
        all.push(if i % 3 == 2 {
            parallel_axes(&mut rng, &arm)
        } else {
            arm
        });
    }
    all
}

/// `arm` with every twist 0, pi or -pi.
pub fn parallel_axes(rng: &mut Rng, arm: &Robot) -> Robot {
    let links = arm
        .links()
        .iter()
        .map(|l| Link {
            alpha: core::f64::consts::PI * (rng.below(3) as f64 - 1.0),
            ..l.clone()
        })
        .collect();
    let robot = Robot::new("random-parallel", arm.gravity(), links).expect("valid arm");
    assert!(robot.parallel_axes());
    robot
}

/// Largest absolute entry-wise difference.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
