//! Independent joint PID on motor voltage, as SimTwo's `pidposition` (Spong ch. 7).

use alloc::vec;
use alloc::vec::Vec;

use super::{Command, CommandKind, ControlInput};
use crate::math::sqrt;
use crate::model::Robot;

/// How the derivative term is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Derivative {
    /// (e_k - e_{k-1}) / T, T the PID period.
    #[default]
    Textbook,
    /// SimTwo's quirk: the difference divided by the 1 ms physics step although the PID runs
    /// every 10 ms, which makes the effective Kd ten times the nominal one.
    Simtwo,
}

/// Per-joint gains: V/rad (V/m), V/(rad s), V s/rad.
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
/// The scene's derivative gains, V s/rad (past the discrete stability limit of joints 1 and 2
/// at 10 ms in a faithful motor model; see [`PidGains::simtwo`]).
pub const SIMTWO_KD: [f64; 3] = [25.0, 50.0, 1.0];

impl PidGains {
    /// The scene's gain set: Kp (3, 4, 5), Ki 0, Kd (25, 50, 1). Sampled every 10 ms, joints
    /// 1 and 2 with these Kd are unstable: the derivative feedback per sample,
    /// r Km Kd T / (R M_kk), is far above the limit of 2 a one-sample loop allows, so the
    /// voltage chatters between its limits instead of settling.
    pub fn simtwo() -> PidGains {
        PidGains {
            kp: SIMTWO_KP.to_vec(),
            ki: vec![0.0; 3],
            kd: SIMTWO_KD.to_vec(),
        }
    }

    /// Kp as given, Ki = 0, and the Kd that makes each joint's nominal single-joint model
    /// J s^2 + (B + K Kd) s + K Kp (K = r Km / R volts to torque, J = M_kk(q0),
    /// B = r^2 (Bm + Kb Km / R)) critically damped: Kd = max(0, (2 sqrt(J K Kp) - B) / K).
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

/// Independent joint PID: V = Kp e + Ki integral(e) + Kd de/dt, e = q_d - q, clamped to
/// +-Vmax, with conditional integration (the integral stops while the output saturates).
#[derive(Debug, Clone)]
pub struct Pid {
    /// Gains per joint.
    pub gains: PidGains,
    /// Sampling period, s (SimTwo: 10 ms).
    pub period_s: f64,
    /// Derivative form.
    pub derivative: Derivative,
    /// The physics step the SimTwo quirk divides by, s.
    pub physics_dt_s: f64,
    integral: Vec<f64>,
    previous_error: Vec<f64>,
    started: bool,
}

impl Pid {
    /// A PID with these gains at SimTwo's 10 ms period.
    pub fn new(gains: PidGains) -> Pid {
        let n = gains.kp.len();
        Pid {
            gains,
            period_s: PID_PERIOD_S,
            derivative: Derivative::Textbook,
            physics_dt_s: 0.001,
            integral: vec![0.0; n],
            previous_error: vec![0.0; n],
            started: false,
        }
    }

    /// Forgets the integral and the previous error (on a switch back to PID).
    pub fn reset(&mut self) {
        self.integral.fill(0.0);
        self.previous_error.fill(0.0);
        self.started = false;
    }

    pub(crate) fn update(&mut self, model: &Robot, input: &ControlInput, out: &mut Command) {
        out.kind = CommandKind::Voltage;
        let divisor = match self.derivative {
            Derivative::Textbook => self.period_s,
            Derivative::Simtwo => self.physics_dt_s,
        };
        for (k, link) in model.links().iter().enumerate() {
            let e = input.reference.q[k] - input.q[k];
            let de = if self.started {
                (e - self.previous_error[k]) / divisor
            } else {
                0.0
            };
            self.previous_error[k] = e;
            let g = &self.gains;
            let unclamped = g.kp[k] * e + g.ki[k] * self.integral[k] + g.kd[k] * de;
            let v_max = link.motor.v_max;
            let v = unclamped.clamp(-v_max, v_max);
            // Integrate only while the output is not pushing further into its limit.
            if unclamped == v || (unclamped > v_max) != (e > 0.0) {
                self.integral[k] += e * self.period_s;
            }
            out.values[k] = v;
        }
        self.started = true;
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
