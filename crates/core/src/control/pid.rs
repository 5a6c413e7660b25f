//! Independent joint PID on motor voltage, as SimTwo's `pidposition` (Spong ch. 7).

use alloc::vec;
use alloc::vec::Vec;

use super::{Command, CommandKind, ControlInput};
use crate::math::sqrt;
use crate::model::Robot;

/// How the derivative term is formed from two PID samples e_k, e_{k-1}, T = the PID period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Derivative {
    /// Kd (e_k - e_{k-1}) with no division by any time: SimTwo's `CalcPID` as the lab ran it
    /// (the April 2021 build; `dek := ek - PID.ek_1`), so Kd is a per-sample gain (the scene's
    /// 25 V per rad of change over one 10 ms sample = 0.25 V s/rad as a textbook gain).
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "per-sample"))]
    PerSample,
    /// Kd (e_k - e_{k-1}) / T, a textbook discrete derivative (Kd in V s/rad).
    #[cfg_attr(feature = "serde", serde(rename = "textbook"))]
    Textbook,
    /// Kd (e_k - e_{k-1}) / dt with dt the 1 ms physics step, although the PID runs every
    /// 10 ms: SimTwo's March 2022 change, which the lab never ran (100 times its per-sample Kd).
    #[cfg_attr(feature = "serde", serde(rename = "physics-step"))]
    PhysicsStep,
}

impl Derivative {
    /// Every form, in the order of [`Derivative::NAMES`].
    pub const ALL: [Derivative; 3] = [
        Derivative::PerSample,
        Derivative::Textbook,
        Derivative::PhysicsStep,
    ];
    /// The names the scenario file and the command line take.
    pub const NAMES: &'static str = "per-sample, textbook, physics-step";

    /// The name as the scenario file and the command line write it.
    pub fn name(self) -> &'static str {
        match self {
            Derivative::PerSample => "per-sample",
            Derivative::Textbook => "textbook",
            Derivative::PhysicsStep => "physics-step",
        }
    }

    /// The form with this name, if any.
    pub fn from_name(name: &str) -> Option<Derivative> {
        Derivative::ALL.into_iter().find(|d| d.name() == name)
    }
}

/// Per-joint gains: Kp in V/rad (V/m), Ki in V per (rad sample) or V/(rad s), Kd in V per rad
/// of change per sample or V s/rad, as the [`Derivative`] form reads them.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PidGains {
    /// Proportional gains.
    pub kp: Vec<f64>,
    /// Integral gains.
    pub ki: Vec<f64>,
    /// Derivative gains.
    pub kd: Vec<f64>,
}

/// SimTwo's joint PID period, s (its pidposition loop runs every 10 ms).
pub const PID_PERIOD_S: f64 = 0.01;
/// The scene's proportional gains (Joint1, Joint2, SlideZ), V/rad and V/m.
pub const SIMTWO_KP: [f64; 3] = [3.0, 4.0, 5.0];
/// The scene's derivative gains (Joint1, Joint2, SlideZ): per-sample gains, V per rad (V per
/// m) of error change over one 10 ms sample ([`Derivative::PerSample`]); as textbook gains
/// over 10 ms they are 0.25, 0.5 and 0.01 V s/rad, and the loop is stable.
pub const SIMTWO_KD: [f64; 3] = [25.0, 50.0, 1.0];

impl PidGains {
    /// The scene's gain set: Kp (3, 4, 5), Ki 0, Kd (25, 50, 1), the lab's PID when read with
    /// the per-sample derivative ([`Derivative::PerSample`], the default).
    pub fn simtwo() -> PidGains {
        PidGains {
            kp: SIMTWO_KP.to_vec(),
            ki: vec![0.0; 3],
            kd: SIMTWO_KD.to_vec(),
        }
    }

    /// Kp as given, Ki = 0, and the textbook Kd (V s/rad, for [`Derivative::Textbook`]) that
    /// makes each joint's nominal single-joint model J s^2 + (B + K Kd) s + K Kp
    /// (K = r Km / R volts to torque, J = M_kk(q0), B = r^2 (Bm + Kb Km / R)) critically damped:
    /// Kd = max(0, (2 sqrt(J K Kp) - B) / K). An option of idlab's own, not the lab's.
    pub fn critically_damped(model: &Robot, kp: &[f64], q0: &[f64]) -> PidGains {
        let mass = super::mass_diagonal_at(model, q0);
        let kd = model
            .links()
            .iter()
            .enumerate()
            .map(|(k, link)| {
                let m = &link.motor;
                let gain = m.gear_ratio * m.km / m.resistance;
                let j = mass[k];
                ((2.0 * sqrt(j * gain * kp[k]) - m.damping()) / gain).max(0.0)
            })
            .collect();
        PidGains {
            kp: kp.to_vec(),
            ki: vec![0.0; kp.len()],
            kd,
        }
    }
}

/// Independent joint PID, SimTwo's `CalcPID`: e_k = q_d - q, S_k = S_{k-1} + e_k (times T for
/// the textbook form), m = Kp e_k + Ki S_k + Kd de_k, and SimTwo's anti-windup: when
/// |m| >= Vmax the sample's integral step is undone and m is clamped to +-Vmax. The previous
/// error starts at 0 and is kept across reference changes (SimTwo keeps `ek_1`), so a step of
/// the set point gives one derivative kick.
#[derive(Debug, Clone)]
pub struct Pid {
    /// Gains per joint.
    pub gains: PidGains,
    /// Sampling period, s (SimTwo: 10 ms).
    pub period_s: f64,
    /// Derivative form.
    pub derivative: Derivative,
    /// The physics step [`Derivative::PhysicsStep`] divides by, s.
    pub physics_dt_s: f64,
    integral: Vec<f64>,
    previous_error: Vec<f64>,
}

impl Pid {
    /// A PID with these gains at SimTwo's 10 ms period and its per-sample derivative.
    pub fn new(gains: PidGains) -> Pid {
        let n = gains.kp.len();
        Pid {
            gains,
            period_s: PID_PERIOD_S,
            derivative: Derivative::PerSample,
            physics_dt_s: 0.001,
            integral: vec![0.0; n],
            previous_error: vec![0.0; n],
        }
    }

    /// Forgets the integral and the previous error (a reset of the whole run).
    pub fn reset(&mut self) {
        self.integral.fill(0.0);
        self.previous_error.fill(0.0);
    }

    /// The error of the last sample, e_{k-1} of the next one.
    pub fn previous_error(&self) -> &[f64] {
        &self.previous_error
    }

    pub(crate) fn update(&mut self, model: &Robot, input: &ControlInput, out: &mut Command) {
        out.kind = CommandKind::Voltage;
        self.voltages(model, &input.reference.q, input.q, &mut out.values);
    }

    /// One PID sample towards the joint references `q_ref` from the measured `q`: the motor
    /// voltages land in `volts`.
    pub fn voltages(&mut self, model: &Robot, q_ref: &[f64], q: &[f64], volts: &mut [f64]) {
        for (k, link) in model.links().iter().enumerate() {
            volts[k] = self.sample_joint(k, q_ref[k] - q[k], link.motor.v_max);
        }
    }

    /// One sample of joint k's PID for the error e = q_d - q, clamped to +-`v_max`.
    pub fn sample_joint(&mut self, k: usize, e: f64, v_max: f64) -> f64 {
        let (divisor, integral_step) = match self.derivative {
            Derivative::PerSample => (1.0, 1.0),
            Derivative::Textbook => (self.period_s, self.period_s),
            Derivative::PhysicsStep => (self.physics_dt_s, self.physics_dt_s),
        };
        let de = (e - self.previous_error[k]) / divisor;
        self.previous_error[k] = e;
        self.integral[k] += e * integral_step;
        let g = &self.gains;
        let mut m = g.kp[k] * e + g.ki[k] * self.integral[k] + g.kd[k] * de;
        if m.abs() >= v_max {
            self.integral[k] -= e * integral_step;
            m = m.clamp(-v_max, v_max);
        }
        m
    }
}

/// The steady error e = q_d - q where a joint PID on voltage (no integral) holds the arm
/// against gravity: the fixed point of e = phi(q_d - e) / (Kp r Km / R) (the seed's droop of
/// independent joint control), found by iteration. Friction is left out: it widens the set of
/// rest points around this one by at most Fc / (Kp r Km / R).
///
/// # Panics
/// If `q_d` or `kp` is shorter than the robot's joints.
pub fn pid_droop(plant: &Robot, q_d: &[f64], kp: &[f64]) -> Vec<f64> {
    let n = plant.dof();
    let mut ws = crate::model::Workspace::new(plant);
    let mut e = vec![0.0; n];
    let mut q = vec![0.0; n];
    let gain: Vec<f64> = plant
        .links()
        .iter()
        .zip(kp)
        .map(|(l, kp)| kp * l.motor.gear_ratio * l.motor.km / l.motor.resistance)
        .collect();
    for _ in 0..DROOP_ITERATIONS {
        for k in 0..n {
            q[k] = q_d[k] - e[k];
        }
        crate::algorithm::forward_kinematics(plant, &mut ws, &q);
        crate::algorithm::gravity_torque(plant, &mut ws);
        for k in 0..n {
            e[k] = ws.phi[k] / gain[k];
        }
    }
    e
}

/// Iterations of [`pid_droop`]'s fixed point (a contraction for any PID that holds the arm).
const DROOP_ITERATIONS: usize = 200;
