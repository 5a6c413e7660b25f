//! A turning base: the plant's robot on a hinge of its own (SimTwo's RotUp under the lab's
//! table), a joint like the arm's. The session then integrates the chain hinge + arm with the
//! hinge's motor and PID, so the base's motion and the gravity turning with it act on the arm
//! (and the arm's reaction on the base). The arm's own plant robot stays, in the table's frame,
//! for kinematics, the pen, the trace and forces on the arm.
//!
//! Approximations, named: the external (drag) force acts on the arm's joints only, and the
//! Coulomb friction impulse of the arm's joints is found with the arm's own mass matrix; the
//! hinge has no Coulomb friction (its PID holds it).

use alloc::vec;
use alloc::vec::Vec;

use nalgebra::{Matrix3, Vector3};

use super::integrator::factor_at;
use crate::algorithm::small::Fixed;
use crate::algorithm::{
    held_first_joint_force, inverse_dynamics_and_mass, joint_trig, joint_trig_near, solve_for_step,
    solve_for_step_in_gravity, with_axes, with_len, MassFactor,
};
use crate::control::Pid;
use crate::math::sin_cos;
use crate::model::{Limits, Link, ModelError, Robot, Workspace};
use crate::sim::{voltage_drive, MotorOutput, SAMPLE_TOLERANCE_S};

/// The joints of the arm a turning base carries: the lab's SCARA. The solves on a resting hinge
/// are written for it ([`TurningBase::new`] refuses any other arm).
pub const TURNING_BASE_ARM_JOINTS: usize = 3;

/// How close to a stop's angle the hinge counts as on it, rad.
const ON_STOP_RAD: f64 = 1e-12;

/// What the hinge's stop does at an RK4 stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stop {
    /// The hinge is not resting on a stop (moving, or away from both): the chain's solve.
    NotResting,
    /// It rests on a stop that holds it (the free solve would push it further in): the arm's
    /// solve on a fixed base stands for the chain's.
    Holds,
    /// It rests on a stop that lets it go (the free solve pulls it away): the chain's solve.
    LetsGo,
}

/// What the hinge is: its link (the table as its body; DH, motor, limits), how the arm sits on
/// it, and its PID.
#[derive(Debug, Clone)]
pub struct BaseHinge {
    /// The hinge's link in the chain: its joint, the table's mass and inertia, its motor and
    /// its travel (the hinge's axis is z of the chain's fixed base frame).
    pub link: Link,
    /// Added to the arm's first link's DH theta and d in the chain, so that the chain's frames
    /// after the hinge are the arm's.
    pub arm_theta: f64,
    /// See `arm_theta`, m.
    pub arm_d: f64,
    /// Gravity in the chain's fixed base frame, m/s^2.
    pub gravity: nalgebra::Vector3<f64>,
    /// The hinge's position PID (one joint).
    pub pid: Pid,
}

/// The hinge's state and its chain with the arm.
#[derive(Debug, Clone)]
pub struct TurningBase {
    hinge: BaseHinge,
    chain: Robot,
    ws: Workspace,
    angle: f64,
    rate: f64,
    reference: f64,
    volts: f64,
    next_s: f64,
    motor: MotorOutput,
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    stage: (f64, f64),
    k_v: [f64; 4],
    k_a: [f64; 4],
    /// The chain's joints' `[theta, sin, cos, d]` at the step's start.
    start_trig: Vec<[f64; 4]>,
    /// The last hinge angle [`TurningBase::arm_gravity`] was asked for, and its answer.
    arm_gravity: (f64, Vector3<f64>),
    /// The hinge's `[theta, sin, cos, d]` at that angle.
    hinge_trig: [f64; 4],
    /// sin and cos of `arm_theta`, and `arm_d`: the arm's base frame in the chain.
    arm_offset: [f64; 3],
    /// Whether `start_trig` holds this step's first stage (not when the hinge was locked then).
    start_trig_fresh: bool,
    /// Whether the stop held the hinge at this step's first stage: it then holds it through
    /// the step (decided once a step, as the friction's stick or slip).
    held_this_step: bool,
}

impl TurningBase {
    /// The hinge at rest at `angle` (rad, also its PID's reference) under `arm`, which must
    /// have [`TURNING_BASE_ARM_JOINTS`] joints ([`ModelError::TurningBaseArm`] otherwise).
    pub fn new(hinge: BaseHinge, arm: &Robot, angle: f64) -> Result<TurningBase, ModelError> {
        let chain = chain(&hinge, arm)?;
        let n = chain.dof();
        let ((so, co), arm_d) = (sin_cos(hinge.arm_theta), hinge.arm_d);
        Ok(TurningBase {
            ws: Workspace::new(&chain),
            chain,
            hinge,
            angle,
            rate: 0.0,
            reference: angle,
            volts: 0.0,
            next_s: 0.0,
            motor: MotorOutput::default(),
            q: vec![0.0; n],
            v: vec![0.0; n],
            tau: vec![0.0; n],
            stage: (angle, 0.0),
            k_v: [0.0; 4],
            k_a: [0.0; 4],
            start_trig: vec![[0.0; 4]; n],
            arm_gravity: (f64::NAN, Vector3::zeros()),
            hinge_trig: [0.0; 4],
            arm_offset: [so, co, arm_d],
            start_trig_fresh: false,
            held_this_step: false,
        })
    }

    /// The same hinge and state under another arm (friction, payload).
    pub fn with_arm(&self, arm: &Robot) -> Result<TurningBase, ModelError> {
        let mut b = self.clone();
        b.chain = chain(&self.hinge, arm)?;
        b.ws = Workspace::new(&b.chain);
        b.start_trig = vec![[0.0; 4]; b.chain.dof()];
        Ok(b)
    }

    /// The hinge's angle, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }
    /// The hinge's speed, rad/s.
    pub fn rate(&self) -> f64 {
        self.rate
    }
    /// The hinge PID's reference, rad.
    pub fn reference(&self) -> f64 {
        self.reference
    }
    /// The hinge's motor over the last step.
    pub fn motor(&self) -> MotorOutput {
        self.motor
    }
    /// The chain hinge + arm.
    pub fn chain(&self) -> &Robot {
        &self.chain
    }
    /// The hinge's travel.
    pub fn limits(&self) -> Option<Limits> {
        self.hinge.link.limits
    }

    /// SetAxisPosRef of the hinge (kept within its travel).
    pub fn set_reference(&mut self, angle: f64) {
        self.reference = match self.hinge.link.limits {
            Some(l) => angle.clamp(l.min, l.max),
            None => angle,
        };
    }

    /// At rest where it is (a reset of the run).
    pub(super) fn stop(&mut self) {
        self.rate = 0.0;
        self.volts = 0.0;
        self.next_s = 0.0;
        self.motor = MotorOutput::default();
        self.hinge.pid.reset();
    }

    /// The PID sample when due.
    pub(super) fn sample(&mut self, t_s: f64) {
        if t_s + SAMPLE_TOLERANCE_S >= self.next_s {
            let v_max = self.hinge.link.motor.v_max;
            self.volts = self
                .hinge
                .pid
                .sample_joint(0, self.reference - self.angle, v_max);
            self.next_s += self.hinge.pid.period_s;
            if self.next_s <= t_s {
                self.next_s = t_s + self.hinge.pid.period_s;
            }
        }
    }

    /// RK4 stage `stage` of the hinge at step size `h` from the last stage's rates.
    pub(super) fn begin_stage(&mut self, stage: usize, h: f64) {
        self.stage = if stage == 0 {
            (self.angle, self.rate)
        } else {
            (
                self.angle + h * self.k_v[stage - 1],
                self.rate + h * self.k_a[stage - 1],
            )
        };
    }

    /// The chain's accelerations at this stage with the arm's joint forces `arm_tau`: the
    /// arm's land in `arm_qdd`, the hinge's is kept for the step.
    ///
    /// `arm` is the arm's own robot and `arm_ws` its workspace, with its joints' sines and
    /// cosines at this stage: when the hinge rests on a stop, the arm's solve on a fixed base
    /// ([`TurningBase::locked_arm`]) stands for the chain's. True when that solve ran (its
    /// mass matrix, at the first stage, then in `arm_ws` for the friction solve).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn accelerate(
        &mut self,
        stage: usize,
        (arm, arm_ws): (&Robot, &mut Workspace),
        arm_q: &[f64],
        arm_v: &[f64],
        arm_tau: &[f64],
        arm_qdd: &mut [f64],
        dt: f64,
    ) -> Result<bool, crate::algorithm::DynamicsError> {
        let (angle, rate) = self.stage;
        // The hinge motor's torque; the later stages of a step that the stop holds do not use
        // it.
        let hinge_torque = if stage > 0 && self.held_this_step {
            0.0
        } else {
            self.hinge_torque(rate, dt)
        };
        // The arm's own solve keeps M for the friction solve at the first stage.
        let stop = self.locked_arm(stage, arm, arm_ws, (arm_v, arm_tau), hinge_torque)?;
        if stage == 0 {
            self.held_this_step = stop == Stop::Holds;
        }
        if stop == Stop::Holds {
            self.k_v[stage] = rate;
            self.k_a[stage] = 0.0;
            arm_qdd.copy_from_slice(&arm_ws.qdd.as_slice()[..arm_qdd.len()]);
            if stage == 0 {
                self.start_trig_fresh = false;
            }
            return Ok(true);
        }
        self.q[0] = angle;
        self.v[0] = rate;
        self.tau[0] = hinge_torque;
        self.q[1..].copy_from_slice(arm_q);
        self.v[1..].copy_from_slice(arm_v);
        self.tau[1..].copy_from_slice(arm_tau);
        // The chain's joints' sines and cosines, those of the later stages from the step's
        // start by the sum formulas (as the arm's own stages have them) when the first
        // stage's are there.
        let trig = &mut self.ws.joint_trig;
        if stage == 0 || !self.start_trig_fresh {
            joint_trig(&self.chain, &self.q, trig);
            if stage == 0 {
                self.start_trig.copy_from_slice(trig);
                self.start_trig_fresh = true;
            }
        } else {
            joint_trig_near(&self.chain, &self.q, &self.start_trig, trig);
        }
        // (D + J) qdd = tau - C qd - phi, as `forward_dynamics_undamped` solves it, M left for
        // the locked hinge.
        let (chain, ws, v, tau) = (&self.chain, &mut self.ws, &self.v, &self.tau);
        with_len!(chain.dof(), len => solve_for_step(len, chain, ws, v, tau, MassFactor::Ldlt))?;
        self.k_v[stage] = rate;
        self.k_a[stage] = self.ws.qdd[0];
        arm_qdd.copy_from_slice(&self.ws.qdd.as_slice()[1..]);
        if self.held_at_stop(angle, rate) {
            // The stop holds the hinge (qdd_h = 0): the arm's rows of M qdd = tau - (C qd +
            // phi) with the hinge's acceleration taken out.
            self.k_a[stage] = 0.0;
            self.solve_arm_on_locked_hinge(arm_tau, arm_qdd);
        }
        // The arm's own solve ran when the hinge rests on a stop, holding or not.
        Ok(stop != Stop::NotResting)
    }

    /// When the hinge rests on a stop (at this stage: its speed exactly 0), the arm's
    /// accelerations on the locked hinge without the chain's solve: the arm on a fixed base
    /// (its own solve, in the joint frames' short form when its axes are parallel) with gravity
    /// turned into its base frame, the chain's arm rows at a resting hinge. They land in
    /// `arm_ws.qdd` (with M in `arm_ws.m` at the first stage). [`Stop::Holds`] when the free
    /// solve would push the hinge further in: the sign of its acceleration is that of tau_h -
    /// ID_h, the hinge's torque less what the arm at those accelerations needs of it (the
    /// chain's Newton-Euler at qdd = (0, qdd_arm)), since qdd_h = (tau_h - ID_h) / S with the
    /// Schur complement S > 0; [`Stop::LetsGo`] otherwise; [`Stop::NotResting`] when the hinge
    /// is not on a stop at rest (the arm not solved). The chain's solve follows unless it
    /// holds.
    ///
    /// That push is weighed at the step's first stage (`stage` 0, where M is kept in `arm_ws`
    /// for the friction solve); when the stop held then, it holds through the step's later
    /// stages, the hinge still resting there (its speed and acceleration 0), without weighing
    /// again: a hinge leaves its stop at a step's start, as a joint that friction held slips.
    /// `hinge_torque` is the hinge motor's torque at this stage (not read at those later
    /// stages).
    fn locked_arm(
        &mut self,
        stage: usize,
        arm: &Robot,
        arm_ws: &mut Workspace,
        (arm_v, arm_tau): (&[f64], &[f64]),
        hinge_torque: f64,
    ) -> Result<Stop, crate::algorithm::DynamicsError> {
        // The first stage's M and factor are kept for the friction solve.
        let factor = factor_at(stage);
        let len = Fixed::<TURNING_BASE_ARM_JOINTS>;
        if stage > 0 && self.held_this_step {
            // Still resting where the first stage left it (speed and acceleration 0).
            let g = self.arm_gravity.1;
            solve_for_step_in_gravity(len, arm, &g, arm_ws, arm_v, arm_tau, MassFactor::Udut)?;
            return Ok(Stop::Holds);
        }
        let (angle, rate) = self.stage;
        let Some(l) = self.hinge.link.limits else {
            return Ok(Stop::NotResting);
        };
        let (at_max, at_min) = (angle >= l.max - ON_STOP_RAD, angle <= l.min + ON_STOP_RAD);
        if rate != 0.0 || !(at_max || at_min) {
            return Ok(Stop::NotResting);
        }
        let g = self.arm_gravity(angle);
        solve_for_step_in_gravity(len, arm, &g, arm_ws, arm_v, arm_tau, factor)?;
        let mut qdd = [0.0; TURNING_BASE_ARM_JOINTS];
        qdd.copy_from_slice(&arm_ws.qdd.as_slice()[..TURNING_BASE_ARM_JOINTS]);
        // The table's wrench on the arm at those accelerations, then what the hinge must hold.
        let (n, f) = with_axes!(arm, TURNING_BASE_ARM_JOINTS, axes => {
            inverse_dynamics_and_mass(len, axes, arm, arm_ws, arm_v, Some(&qdd), &g, None)
        });
        let (offset, trig0) = (self.arm_offset, self.hinge_trig);
        let held_torque = held_first_joint_force(&self.chain, &trig0, offset, &n, &f);
        let push = hinge_torque - held_torque;
        Ok(if (at_max && push > 0.0) || (at_min && push < 0.0) {
            Stop::Holds
        } else {
            Stop::LetsGo
        })
    }

    /// The hinge motor's torque at speed `rate` under the held voltage, in a step of `dt`.
    fn hinge_torque(&self, rate: f64, dt: f64) -> f64 {
        let motor = &self.hinge.link.motor;
        voltage_drive(motor, self.volts, rate, self.motor.current, dt).torque
    }

    /// Gravity in the arm's base frame with the hinge at `angle`: the chain's gravity turned by
    /// the hinge's DH rotation Rz(theta + angle) Rx(alpha) and the arm's offset Rz(arm_theta)
    /// (the arm's base frame in the chain), kept for the last angle.
    fn arm_gravity(&mut self, angle: f64) -> Vector3<f64> {
        if self.arm_gravity.0.to_bits() != angle.to_bits() {
            let theta = self.hinge.link.theta + angle;
            let (sh, ch) = sin_cos(theta);
            self.hinge_trig = [theta, sh, ch, self.hinge.link.d];
            // The chain's first link is the hinge's.
            let (sa, ca) = self.chain.alpha_trig(0);
            let [so, co, _] = self.arm_offset;
            let rz = |c: f64, s: f64| Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca);
            let r = rz(ch, sh) * rx * rz(co, so);
            self.arm_gravity = (angle, r.transpose() * self.chain.gravity());
        }
        self.arm_gravity.1
    }

    /// True when the hinge sits on a stop and the free solve would push it further in.
    fn held_at_stop(&self, angle: f64, rate: f64) -> bool {
        let Some(l) = self.hinge.link.limits else {
            return false;
        };
        let qdd = self.ws.qdd[0];
        (angle >= l.max - ON_STOP_RAD && rate >= 0.0 && qdd > 0.0)
            || (angle <= l.min + ON_STOP_RAD && rate <= 0.0 && qdd < 0.0)
    }

    /// M_aa qdd_a = tau_a - (C qd + phi)_a from the chain's last solve (`ws.m`, and C qd + phi
    /// in `ws.tau`), for the arm's [`TURNING_BASE_ARM_JOINTS`] joints.
    fn solve_arm_on_locked_hinge(&self, arm_tau: &[f64], arm_qdd: &mut [f64]) {
        let m = &self.ws.m;
        let h = &self.ws.tau;
        let m_aa = nalgebra::Matrix3::from_fn(|i, j| m[(i + 1, j + 1)]);
        let rhs = nalgebra::Vector3::from_fn(|i, _| arm_tau[i] - h[i + 1]);
        if let Some(qdd) = m_aa.cholesky().map(|c| c.solve(&rhs)) {
            arm_qdd.copy_from_slice(qdd.as_slice());
        }
    }

    /// Ends the step: the RK4 combination of the hinge's stages, its travel as hard stops, its
    /// motor's current.
    pub(super) fn finish_step(&mut self, dt: f64) {
        let (v, a) = (&self.k_v, &self.k_a);
        self.angle += dt / 6.0 * (v[0] + 2.0 * v[1] + 2.0 * v[2] + v[3]);
        self.rate += dt / 6.0 * (a[0] + 2.0 * a[1] + 2.0 * a[2] + a[3]);
        if let Some(l) = self.hinge.link.limits {
            if self.angle > l.max {
                self.angle = l.max;
                self.rate = self.rate.min(0.0);
            } else if self.angle < l.min {
                self.angle = l.min;
                self.rate = self.rate.max(0.0);
            }
        }
        let motor = &self.hinge.link.motor;
        self.motor = voltage_drive(motor, self.volts, self.rate, self.motor.current, dt);
    }
}

/// The chain: the hinge's link, then the arm's links with the first one set on the hinge.
fn chain(hinge: &BaseHinge, arm: &Robot) -> Result<Robot, ModelError> {
    if arm.dof() != TURNING_BASE_ARM_JOINTS {
        return Err(ModelError::TurningBaseArm {
            got: arm.dof(),
            want: TURNING_BASE_ARM_JOINTS,
        });
    }
    let mut links = Vec::with_capacity(arm.dof() + 1);
    links.push(hinge.link.clone());
    for (i, link) in arm.links().iter().enumerate() {
        let mut link = link.clone();
        if i == 0 {
            link.theta += hinge.arm_theta;
            link.d += hinge.arm_d;
        }
        links.push(link);
    }
    Robot::new("turning base", hinge.gravity, links)
}

#[cfg(test)]
#[path = "base_tests.rs"]
mod tests;
