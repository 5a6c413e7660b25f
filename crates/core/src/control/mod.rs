//! The lab's controllers. Each reads the sampled state and the reference at its own period and
//! writes a held command (zero-order hold until its next sample).

mod computed_torque;
mod gravity_compensation;
mod manual;
mod pd_gravity;
mod pid;
mod task_space;

use alloc::vec;
use alloc::vec::Vec;

pub use computed_torque::ComputedTorque;
pub use computed_torque::{inner_loop_torque, outer_loop};
pub use gravity_compensation::GravityCompensation;
pub use manual::Manual;
pub use pd_gravity::PdGravity;
pub use pid::{pid_droop, Derivative, Pid, PidGains, PID_PERIOD_S, SIMTWO_KD, SIMTWO_KP};
pub use task_space::TaskSpace;

use crate::model::Robot;
use crate::model::Workspace;
use crate::reference::ReferenceSample;

/// What a command's values mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum CommandKind {
    /// Motor voltages, V: they go through the motor model and its limits.
    Voltage,
    /// Joint-side torques (forces for prismatic joints), applied directly.
    Torque,
}

/// The held command of every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Voltage or torque.
    pub kind: CommandKind,
    /// One value per joint.
    pub values: Vec<f64>,
}

impl Command {
    /// Zero voltage on `n` joints.
    pub fn zero(n: usize) -> Command {
        Command {
            kind: CommandKind::Voltage,
            values: vec![0.0; n],
        }
    }
}

/// What a controller sees at a sample.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Time, s.
    pub t_s: f64,
    /// The controller's sampling period, s.
    pub period_s: f64,
    /// Measured joint positions.
    pub q: &'a [f64],
    /// Measured joint velocities.
    pub qd: &'a [f64],
    /// Desired motion at `t_s`.
    pub reference: &'a ReferenceSample,
}

/// One of the lab's controllers.
#[derive(Debug, Clone)]
pub enum Controller {
    /// Independent joint PID on voltage (SimTwo's pidposition).
    Pid(Pid),
    /// Computed torque: the lab's outer and inner loops.
    ComputedTorque(ComputedTorque),
    /// u = phi(q) only (guide step 4).
    Gravity(GravityCompensation),
    /// PD on the joint error plus phi(q).
    PdGravity(PdGravity),
    /// Inverse dynamics with the outer loop in task space (seed 5.5).
    TaskSpace(TaskSpace),
    /// Manual voltages or torques, held or one-period pulses.
    Manual(Manual),
}

impl Controller {
    /// The controller's own period if it has one (the PID runs every 10 ms whatever the script
    /// period), else `None`: it runs at the session's control period.
    pub fn own_period_s(&self) -> Option<f64> {
        match self {
            Controller::Pid(p) => Some(p.period_s),
            _ => None,
        }
    }

    /// A short name: `pid`, `computed-torque`, `gravity`, `pd-gravity`, `task-space`, `manual`.
    pub fn name(&self) -> &'static str {
        match self {
            Controller::Pid(_) => "pid",
            Controller::ComputedTorque(_) => "computed-torque",
            Controller::Gravity(_) => "gravity",
            Controller::PdGravity(_) => "pd-gravity",
            Controller::TaskSpace(_) => "task-space",
            Controller::Manual(_) => "manual",
        }
    }

    /// Computes the command for this sample. `model` is the controller's own model of the
    /// robot and `ws` its workspace (left holding M, C, B, phi of this sample for the
    /// model-based controllers).
    pub fn update(
        &mut self,
        model: &Robot,
        ws: &mut Workspace,
        input: &ControlInput,
        out: &mut Command,
    ) {
        match self {
            Controller::Pid(c) => c.update(model, input, out),
            Controller::ComputedTorque(c) => c.update(model, ws, input, out),
            Controller::Gravity(c) => c.update(model, ws, input, out),
            Controller::PdGravity(c) => c.update(model, ws, input, out),
            Controller::TaskSpace(c) => c.update(model, ws, input, out),
            Controller::Manual(c) => c.update(out),
        }
    }
}

/// The diagonal of M(q0) = D(q0) + J: what each joint's motor sees, frozen at q0, for gains
/// tuned joint by joint (the PID's critical damping, PD + gravity).
pub(crate) fn mass_diagonal_at(model: &Robot, q0: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    crate::algorithm::forward_kinematics(model, &mut ws, q0);
    crate::algorithm::crba(model, &mut ws);
    crate::algorithm::motor_terms(model, &mut ws);
    (0..model.dof()).map(|k| ws.m[(k, k)]).collect()
}
