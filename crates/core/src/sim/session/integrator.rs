//! The physics step: classical RK4 on (q, qd) with the command held, friction from the first
//! stage, then stuck joints settled, limits applied, motors and pen updated.

use super::Session;
use crate::algorithm::{
    forward_kinematics, joint_trig_anchored_len, joint_trig_len, solve_for_step,
    tool_position_at_trig_len, DynamicsError,
};
use crate::algorithm::{with_len, Len, MassFactor};
use crate::control::{Command, CommandKind};
use crate::model::Robot;
use crate::sim::external_force::add_point_force;
use crate::sim::motor_drive::{HeldDrive, MotorOutput};
use crate::sim::SessionError;

/// The factor RK4 stage `stage`'s solve leaves: the first stage's, with M, is read again by the
/// friction solve; the later stages' only by their own solve.
#[inline(always)]
pub(super) fn factor_at(stage: usize) -> MassFactor {
    if stage == 0 {
        MassFactor::Ldlt
    } else {
        MassFactor::Udut
    }
}

/// The integrator's stage buffers, reserved once.
#[derive(Debug, Clone)]
pub(super) struct Rk4 {
    stage_q: alloc::vec::Vec<f64>,
    k_v: [alloc::vec::Vec<f64>; 4],
    k_a: [alloc::vec::Vec<f64>; 4],
    tau: alloc::vec::Vec<f64>,
    start_q: alloc::vec::Vec<f64>,
    start_v: alloc::vec::Vec<f64>,
    /// The motors' drives, held through the step.
    drive: alloc::vec::Vec<HeldDrive>,
}

impl Rk4 {
    pub(super) fn new(n: usize) -> Rk4 {
        let zeros = alloc::vec![0.0; n];
        Rk4 {
            stage_q: zeros.clone(),
            k_v: [zeros.clone(), zeros.clone(), zeros.clone(), zeros.clone()],
            k_a: [zeros.clone(), zeros.clone(), zeros.clone(), zeros.clone()],
            tau: zeros.clone(),
            start_q: zeros.clone(),
            start_v: zeros,
            drive: alloc::vec![HeldDrive::default(); n],
        }
    }
}

/// One stage's vectors, borrowed from the stack (short chains) or from [`Rk4`].
struct StageBuffers<'a> {
    stage_q: &'a mut [f64],
    k_v: [&'a mut [f64]; 4],
    k_a: [&'a mut [f64]; 4],
    tau: &'a mut [f64],
    start_q: &'a mut [f64],
    start_v: &'a mut [f64],
    drive: &'a mut [HeldDrive],
}

impl Session {
    /// Joint accelerations at (stage_q, k_v[stage]) into k_a[stage].
    #[inline(always)]
    fn acceleration<L: Len>(
        &mut self,
        len: L,
        stage: usize,
        b: &mut StageBuffers<'_>,
    ) -> Result<(), DynamicsError> {
        let n = len.get();
        let dt = self.config.dt_s;
        let (q, v, tau) = (&b.stage_q[..n], &b.k_v[stage][..n], &mut b.tau[..n]);
        if self.force.is_some() {
            // The force's point and Jacobian need the frame-0 kinematics.
            forward_kinematics(&self.plant, &mut self.plant_ws, q);
        } else {
            // The joint-frame solve needs only the joints' sines and cosines: those of the
            // step's start are still there from the last step's end, the later stages' come
            // from the anchors by the sum formulas.
            let trig = &mut self.plant_ws.joint_trig;
            joint_trig_anchored_len(len, &self.plant, q, &mut self.trig_anchor, trig);
        }
        let drive = &b.drive[..n];
        for k in 0..n {
            tau[k] = drive[k].torque(v[k]);
        }
        if let Some(f) = self.force {
            add_point_force(&self.plant, &self.plant_ws, &f, v, tau);
        }
        if stage > 0 {
            let friction = &self.friction.force[..n];
            for k in 0..n {
                tau[k] += friction[k];
            }
        }
        // On a turning base the chain decides the accelerations; the arm's own solve leaves the
        // mass matrix (factor) the friction solve needs, at the first stage.
        let mut arm_solved = false;
        if let Some(base) = &mut self.base {
            let arm = (&self.plant, &mut self.plant_ws);
            arm_solved = base.accelerate(stage, arm, q, v, tau, &mut b.k_a[stage][..n], dt)?;
        }
        if self.base.is_none() || (stage == 0 && !arm_solved) {
            // M itself (and its L D L^T factor) only for the friction solve of the first stage.
            solve_for_step(
                len,
                &self.plant,
                &mut self.plant_ws,
                v,
                tau,
                factor_at(stage),
            )?;
            if self.base.is_none() {
                b.k_a[stage][..n].copy_from_slice(&self.plant_ws.qdd.as_slice()[..n]);
            }
        }
        Ok(())
    }

    /// One physics step of `config.dt_s`, then the check that the state is still physical.
    pub(super) fn integrate(&mut self) -> Result<(), SessionError> {
        with_len!(self.plant.dof(), len => self.integrate_len(len))
    }

    /// [`Session::integrate`] for n = `len` joints (unrolled for small chains, whose stage
    /// vectors then live on the stack).
    #[inline(always)]
    fn integrate_len<L: Len>(&mut self, len: L) -> Result<(), SessionError> {
        let n = len.get();
        let mut local = [len.array(0.0); 12];
        let mut local_drive = len.array(HeldDrive::default());
        if local_drive.as_ref().len() == n {
            let [sq, v0, v1, v2, v3, a0, a1, a2, a3, tau, q0, w0] = &mut local;
            let b = StageBuffers {
                stage_q: sq.as_mut(),
                k_v: [v0.as_mut(), v1.as_mut(), v2.as_mut(), v3.as_mut()],
                k_a: [a0.as_mut(), a1.as_mut(), a2.as_mut(), a3.as_mut()],
                tau: tau.as_mut(),
                start_q: q0.as_mut(),
                start_v: w0.as_mut(),
                drive: local_drive.as_mut(),
            };
            return self.integrate_with(len, b);
        }
        // A long chain: the buffers reserved once (moved out for the step, not copied).
        let mut rk4 = core::mem::replace(&mut self.rk4, Rk4::new(0));
        let [v0, v1, v2, v3] = &mut rk4.k_v;
        let [a0, a1, a2, a3] = &mut rk4.k_a;
        let b = StageBuffers {
            stage_q: &mut rk4.stage_q,
            k_v: [v0, v1, v2, v3],
            k_a: [a0, a1, a2, a3],
            tau: &mut rk4.tau,
            start_q: &mut rk4.start_q,
            start_v: &mut rk4.start_v,
            drive: &mut rk4.drive,
        };
        let result = self.integrate_with(len, b);
        self.rk4 = rk4;
        result
    }

    /// RK4 stage `stage` (0..4): its point, its accelerations and, at the first, the friction.
    #[inline(always)]
    fn stage<L: Len>(
        &mut self,
        len: L,
        stage: usize,
        b: &mut StageBuffers<'_>,
    ) -> Result<(), DynamicsError> {
        let n = len.get();
        let dt = self.config.dt_s;
        let h = match stage {
            0 => 0.0,
            3 => dt,
            _ => dt / 2.0,
        };
        // The stage's speeds are its k_v.
        if stage == 0 {
            b.stage_q[..n].copy_from_slice(&self.q[..n]);
            b.k_v[0][..n].copy_from_slice(&self.qd[..n]);
        } else {
            let (done, next) = b.k_v.split_at_mut(stage);
            let (kv, ka) = (&done[stage - 1][..n], &b.k_a[stage - 1][..n]);
            let (sq, sv) = (&mut b.stage_q[..n], &mut next[0][..n]);
            let (q, qd) = (&b.start_q[..n], &b.start_v[..n]);
            for k in 0..n {
                sq[k] = q[k] + h * kv[k];
                sv[k] = qd[k] + h * ka[k];
            }
        }
        if let Some(base) = &mut self.base {
            base.begin_stage(stage, h);
        }
        self.acceleration(len, stage, b)?;
        if stage == 0 {
            self.friction.solve(
                len,
                &self.plant,
                &self.plant_ws,
                &self.qd[..n],
                &mut b.k_a[0][..n],
                dt,
            );
        }
        Ok(())
    }

    /// [`Session::integrate_len`] with its stage vectors `b`.
    #[inline(always)]
    fn integrate_with<L: Len>(
        &mut self,
        len: L,
        mut b: StageBuffers<'_>,
    ) -> Result<(), SessionError> {
        let n = len.get();
        let dt = self.config.dt_s;
        let t_s = self.t_s;
        let wrap = |source| SessionError::Dynamics { t_s, source };
        b.start_q[..n].copy_from_slice(&self.q[..n]);
        b.start_v[..n].copy_from_slice(&self.qd[..n]);
        held_drives(
            &self.plant,
            (&self.command, Session::axis_voltages(&self.axes, self.t_s)),
            &self.motor,
            dt,
            &mut b.drive[..n],
        );
        // Classical RK4 on (q, qd) with the command held over the step.
        // Natively four calls, not a loop: each stage's branches and indices fold (the lab
        // step 7 % faster). In the page's wasm one copy of the stage in a loop instead of
        // four: the page 6.6 KB smaller gzipped, 2.3x fewer instruction-cache misses per step
        // in V8 and no slower (docs/performance.md, "The step in the browser, alone"). The same operations either
        // way, so the same results to the bit.
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.stage(len, 0, &mut b).map_err(wrap)?;
            self.stage(len, 1, &mut b).map_err(wrap)?;
            self.stage(len, 2, &mut b).map_err(wrap)?;
            self.stage(len, 3, &mut b).map_err(wrap)?;
        }
        #[cfg(target_arch = "wasm32")]
        for stage in 0..4 {
            self.stage(len, stage, &mut b).map_err(wrap)?;
        }
        let (kv, ka) = (&b.k_v, &b.k_a);
        let (q, qd) = (&mut self.q[..n], &mut self.qd[..n]);
        let (v0, v1, v2, v3) = (&kv[0][..n], &kv[1][..n], &kv[2][..n], &kv[3][..n]);
        let (a0, a1, a2, a3) = (&ka[0][..n], &ka[1][..n], &ka[2][..n], &ka[3][..n]);
        for k in 0..n {
            q[k] += dt / 6.0 * (v0[k] + 2.0 * v1[k] + 2.0 * v2[k] + v3[k]);
            qd[k] += dt / 6.0 * (a0[k] + 2.0 * a1[k] + 2.0 * a2[k] + a3[k]);
        }
        self.friction.settle_stuck_joints(
            len,
            dt,
            (b.start_q, b.start_v),
            &mut self.q,
            &mut self.qd,
        );
        self.stop_at_limits(len);
        if let Some(base) = &mut self.base {
            base.finish_step(dt);
        }
        // The motors at the step's end speeds, from the drives held through it.
        for k in 0..n {
            let out = b.drive[k].output(self.qd[k]);
            if out.saturated {
                self.saturated_s[k] += dt;
            }
            self.motor[k] = out;
        }
        self.t_s = (self.steps + 1) as f64 * dt;
        self.steps += 1;
        // The end's sines and cosines, for the pen and the next step's first stage (under a
        // force, whose stages take the kinematics, from the library's pairs).
        let trig = &mut self.plant_ws.joint_trig;
        if self.force.is_none() {
            joint_trig_anchored_len(len, &self.plant, &self.q, &mut self.trig_anchor, trig);
        } else {
            joint_trig_len(len, &self.plant, &self.q, trig);
        }
        self.update_pen(len);
        self.check_state_len(len)
    }

    /// The pen after the step, from the end's sines and cosines in the workspace.
    #[inline(always)]
    fn update_pen<L: Len>(&mut self, len: L) {
        let n = len.get();
        let last = &self.plant.links()[n - 1];
        let touching = last.joint == crate::model::JointKind::Prismatic
            && self.q[n - 1] >= self.config.pen_contact_m;
        let (plant, trig) = (&self.plant, &self.plant_ws.joint_trig);
        self.pen.update(touching, self.config.trace_spacing_m, || {
            tool_position_at_trig_len(len, plant, trig)
        });
    }
}

/// The motors' drives under `command` (and the axes' voltages when they decide them), each
/// from its last current, held through the step: [`Session::drive`]'s torque for every joint
/// at any speed, with the command's kind and the axes looked at once per step.
#[inline(always)]
fn held_drives(
    plant: &Robot,
    (command, axes): (&Command, Option<&[f64]>),
    motor: &[MotorOutput],
    dt: f64,
    out: &mut [HeldDrive],
) {
    let n = out.len();
    let (links, motor, values) = (&plant.links()[..n], &motor[..n], &command.values[..n]);
    let torque_command = command.kind == CommandKind::Torque;
    for k in 0..n {
        let (v, torque) = if torque_command {
            (0.0, values[k])
        } else {
            (values[k], 0.0)
        };
        let v = axes.map_or(v, |a| a[k]);
        out[k] = HeldDrive::new(&links[k].motor, v, torque, motor[k].current, dt);
    }
}
