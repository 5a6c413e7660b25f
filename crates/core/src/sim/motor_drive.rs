//! The electrical motor model of the plant, one physics step at a time (SimTwo's, inductance 0).

use crate::model::Motor;

/// What the motor does during one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorOutput {
    /// Terminal voltage after the supply clamp, V.
    pub voltage: f64,
    /// Armature current after the current clamp and slew limit, A.
    pub current: f64,
    /// Joint-side torque (or force) of the motor, viscous friction included, N m.
    pub torque: f64,
    /// True when the voltage or the current sat at its limit.
    pub saturated: bool,
}

/// V = clamp(V_ref, +-Vmax); I = (V - Kb r w) / R, at most `current_rate_max * dt_s` away
/// from `i_prev_a`, then within +-Imax whatever the voltage (SimTwo's `AxisTorqueModel` as the
/// lab's 2021 build ran it: its `if abs(Motor.voltage) > 1e-3` guard around the clamp has been
/// commented out since 2012, `docs/simtwo-engine.md`); joint torque r Km I - r^2 Bm w, with w
/// the joint speed (rad/s or m/s).
#[inline]
pub fn voltage_drive(motor: &Motor, v_ref: f64, w: f64, i_prev_a: f64, dt_s: f64) -> MotorOutput {
    HeldDrive::new(motor, v_ref, 0.0, i_prev_a, dt_s).output(w)
}

/// What a motor's torque needs that stays the same through a physics step, whose command, axis
/// voltages and last current are held: all of [`voltage_drive`] (and [`torque_drive`]) but the
/// joint speed, worked out once per step for the integrator's four stages.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct HeldDrive {
    /// The terminal voltage after the supply clamp.
    voltage: f64,
    /// Kb r, 1 / R and Imax.
    kb_r: f64,
    conductance: f64,
    i_max: f64,
    /// The slew's bounds around the last current.
    low: f64,
    high: f64,
    /// r Km and r^2 Bm.
    r_km: f64,
    r2_bm: f64,
    /// A torque reference added on top (0 for none).
    torque_ref: f64,
    /// Whether the voltage reference is at or past the supply's limit.
    v_saturated: bool,
}

impl HeldDrive {
    /// The motor `motor` at the voltage reference `v_ref` plus the torque reference
    /// `torque_ref`, from its last current `i_prev_a`, for a step of `dt_s`.
    #[inline(always)]
    pub(crate) fn new(
        motor: &Motor,
        v_ref: f64,
        torque_ref: f64,
        i_prev_a: f64,
        dt_s: f64,
    ) -> HeldDrive {
        let r = motor.gear_ratio;
        // Not clamp: a NaN (or a negative step, or a hand-made motor's odd limits) passes
        // through to the session's state check, which names it, instead of panicking here.
        let voltage = at_most(at_least(v_ref, -motor.v_max), motor.v_max);
        let step = motor.current_rate_max * dt_s;
        HeldDrive {
            voltage,
            kb_r: motor.kb * r,
            // One division per step; the four stages' currents multiply by it (a division
            // each would sit on the stages' chain).
            conductance: 1.0 / motor.resistance,
            i_max: motor.i_max,
            low: i_prev_a - step,
            high: i_prev_a + step,
            r_km: r * motor.km,
            r2_bm: r * r * motor.bm,
            torque_ref,
            v_saturated: v_ref.abs() >= motor.v_max,
        }
    }

    /// What the motor does at joint speed `w`: [`voltage_drive`] (with the torque reference on
    /// top, as [`torque_drive`]).
    #[inline(always)]
    pub(crate) fn output(&self, w: f64) -> MotorOutput {
        let (current, free) = self.current(w);
        MotorOutput {
            voltage: self.voltage,
            current,
            torque: self.with_reference(self.motor_torque(current, w)),
            saturated: self.v_saturated || free.abs() >= self.i_max,
        }
    }

    /// The current at joint speed `w`, and the free current (V - Kb r w) / R before the
    /// slew and the clamp.
    #[inline(always)]
    fn current(&self, w: f64) -> (f64, f64) {
        let free = (self.voltage - self.kb_r * w) * self.conductance;
        // SimTwo's order: the slew from the last current, then the clamp. An unknown (NaN)
        // previous current leaves the slew out; the current is NaN here only when the speed
        // is, and the torque then is NaN anyway.
        let slewed = within_bound(free, self.low, self.high);
        (at_most(at_least(slewed, -self.i_max), self.i_max), free)
    }

    /// r Km I - r^2 Bm w.
    #[inline(always)]
    fn motor_torque(&self, current: f64, w: f64) -> f64 {
        self.r_km * current - self.r2_bm * w
    }

    /// The joint torque at joint speed `w`, the torque reference included.
    #[inline(always)]
    pub(crate) fn torque(&self, w: f64) -> f64 {
        self.with_reference(self.motor_torque(self.current(w).0, w))
    }

    /// `torque` with the torque reference added (exactly `torque` when there is none).
    #[inline(always)]
    fn with_reference(&self, torque: f64) -> f64 {
        if self.torque_ref == 0.0 {
            torque
        } else {
            torque + self.torque_ref
        }
    }
}

/// max(x, lo) by one comparison: `lo` when x is NaN (as `f64::max`), NaN when `lo` is (where
/// `f64::max` gives x), for the motor's own limits, which are numbers.
#[inline(always)]
fn at_least(x: f64, lo: f64) -> f64 {
    if x > lo {
        x
    } else {
        lo
    }
}

/// min(x, hi) by one comparison (see [`at_least`]).
#[inline(always)]
fn at_most(x: f64, hi: f64) -> f64 {
    if x < hi {
        x
    } else {
        hi
    }
}

/// x limited to [lo, hi] by one comparison per bound, a NaN bound ignored (as `f64::max` and
/// `f64::min` do) and a NaN x kept.
#[inline(always)]
fn within_bound(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if lo > x { lo } else { x };
    if hi < x {
        hi
    } else {
        x
    }
}

/// A torque reference (SimTwo's SetAxisTorqueRef) is an extra torque added on top of the
/// motor's own, and the motor model keeps running under the voltage it has: 0 V when its PID is
/// off (SimTwo zeroes the voltage reference before every script cycle), so it brakes by its
/// back-EMF, I = -Kb r w / R, through the same slew and +-Imax clamp as any current
/// ([`voltage_drive`]), and by its viscous friction. While neither binds this is the
/// B = r^2 (Bm + Kb Km / R) of the controller's model (seed eq. 23); when the speed changes
/// faster than 0.5 A/ms allows (|qdd| > 107 rad/s^2 on the SCARA) the plant brakes less than
/// that for a while, and past |w| = Imax R / (Kb r) (4.29 rad/s on the SCARA) for as long as the
/// joint is that fast.
///
/// SimTwo's `AxisTorqueModel` and the physics loop that calls it (`Viewer.pas`): the motor
/// current is computed, slewed and clamped from `ref.volts`, the axis gets that motor's torque,
/// then `AddTorque(ref.Torque)` adds the reference (`docs/simtwo-engine.md`).
#[inline]
pub fn torque_drive(
    motor: &Motor,
    torque_ref: f64,
    v_ref: f64,
    w: f64,
    i_prev_a: f64,
    dt_s: f64,
) -> MotorOutput {
    let mut out = voltage_drive(motor, v_ref, w, i_prev_a, dt_s);
    out.torque += torque_ref;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torque_reference_leaves_the_braking_current_slewed_and_clamped() {
        let m = Motor::SIMTWO;
        let dt = 0.001;
        // At a steady speed, the braking current sits at -Kb w / R while that is within Imax:
        // the model's B exactly.
        let w = 2.0;
        // (The model multiplies by the conductance 1 / R.)
        let free = -m.kb * m.gear_ratio * w * (1.0 / m.resistance);
        let out = torque_drive(&m, 1.5, 0.0, w, free, dt);
        assert_eq!(out.current, free);
        let b = m.gear_ratio * m.gear_ratio * (m.bm + m.kb * m.km / m.resistance);
        assert!((out.torque - (1.5 - b * w)).abs() < 1e-12);
        // At 0 V too the current stays within +-Imax: past Imax R / (Kb r) the braking current
        // is -Imax, even from a last current beyond it (the slew's window then lies beyond
        // Imax too) ...
        let w = 2.0 * m.i_max * m.resistance / (m.kb * m.gear_ratio);
        let free = -m.kb * m.gear_ratio * w * (1.0 / m.resistance);
        assert!(free < -m.i_max);
        let out = torque_drive(&m, 0.0, 0.0, w, free, dt);
        assert_eq!(out.current, -m.i_max);
        let braking = torque_drive(&m, 0.0, 0.0, w, -m.i_max, dt);
        assert_eq!(braking.current, -m.i_max);
        assert!(braking.saturated);
        // ... as under a voltage (the PIDs on).
        let out = voltage_drive(&m, 1.0, w, -m.i_max, dt);
        assert_eq!(out.current, -m.i_max);
        // From rest, a sudden speed moves the current by one slew step only.
        let out = torque_drive(&m, 0.0, 0.0, 1.0, 0.0, dt);
        assert_eq!(out.current, -m.current_rate_max * dt);
        // With a voltage under it (the PIDs on while ID is on) the two add.
        let both = torque_drive(&m, 2.0, 6.0, 0.0, 0.0, dt);
        let volts = voltage_drive(&m, 6.0, 0.0, 0.0, dt);
        assert_eq!(both.torque, volts.torque + 2.0);
    }
}
