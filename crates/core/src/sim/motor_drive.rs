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

/// V = clamp(V_ref, +-Vmax); I = clamp((V - Kb r w) / R, +-Imax), then at most
/// `current_rate_max * dt_s` away from `i_prev_a`; joint torque r Km I - r^2 Bm w, with w the
/// joint speed (rad/s or m/s).
#[inline]
pub fn voltage_drive(motor: &Motor, v_ref: f64, w: f64, i_prev_a: f64, dt_s: f64) -> MotorOutput {
    let r = motor.gear_ratio;
    // min/max rather than clamp: a NaN (or a negative step) passes through to the session's
    // state check, which names it, instead of panicking here.
    let voltage = v_ref.max(-motor.v_max).min(motor.v_max);
    let free = (voltage - motor.kb * r * w) / motor.resistance;
    let mut current = free.max(-motor.i_max).min(motor.i_max);
    let step = motor.current_rate_max * dt_s;
    current = current.max(i_prev_a - step).min(i_prev_a + step);
    let saturated = v_ref.abs() >= motor.v_max || free.abs() >= motor.i_max;
    MotorOutput {
        voltage,
        current,
        torque: r * motor.km * current - r * r * motor.bm * w,
        saturated,
    }
}

/// A torque reference is applied directly, bypassing the supply and current limits (SimTwo's
/// SetAxisTorqueRef). The motor itself sits at 0 V and still brakes through its back-EMF,
/// I = -Kb r w / R, and its viscous friction: the B = r^2 (Bm + Kb Km / R) of the controller's
/// model (seed eq. 23). The drive's limits belong to the voltage path, so they do not cap this
/// braking current.
#[inline]
pub fn torque_drive(motor: &Motor, torque_ref: f64, w: f64) -> MotorOutput {
    let r = motor.gear_ratio;
    let current = -motor.kb * r * w / motor.resistance;
    MotorOutput {
        voltage: 0.0,
        current,
        torque: torque_ref + r * motor.km * current - r * r * motor.bm * w,
        saturated: false,
    }
}
