//! The algorithms: pure functions of a [`Robot`](crate::model::Robot) and a state, one per file,
//! each writing its result into the [`Workspace`](crate::model::Workspace) (Pinocchio's
//! `algorithm/`). Each doc comment gives the equation, where it comes from and where the result
//! lands; none allocates.
//!
//! | quantity | routine | needs | lands in |
//! |---|---|---|---|
//! | link and centre-of-mass frames | [`forward_kinematics`] | q | `ws.rot`, `ws.pos`, `ws.com` |
//! | centre-of-mass Jacobians (eq. 12-13), tool Jacobian | [`jacobians`] | kinematics | `ws.jv`, `ws.jw`, `ws.jacobian` |
//! | D(q) by the textbook sum (eq. 14) | [`inertia_sum`] | Jacobians | `ws.d` |
//! | D(q) by the composite rigid body algorithm | [`crba`] | kinematics | `ws.d` |
//! | D(q) by the same, in joint frames | [`mass_matrix`] | q | `ws.d` |
//! | Christoffel symbols (eq. 20), C(q, qd) (eq. 22) | [`christoffel`], [`coriolis_matrix`] | Jacobians | `ws.christoffel`, `ws.c` |
//! | phi(q) (eq. 18) | [`gravity_torque`] | kinematics | `ws.phi` |
//! | recursive Newton-Euler | [`rnea`] | kinematics | `ws.tau` |
//! | the same, in joint frames | [`inverse_dynamics`] | q, qd, qdd | `ws.tau` |
//! | u = M qdd + C qd + B qd + phi (eq. 24) | [`motor_inverse_dynamics`] | kinematics | `ws.tau` |
//! | J qdd + Jdot qd of the tool | [`tool_acceleration`] | kinematics | returned |
//! | M = D + J, B (eq. 23-24) | [`motor_terms`] | `ws.d` | `ws.m`, `ws.b` |
//! | forward dynamics (Cholesky) | [`forward_dynamics`], [`forward_dynamics_undamped`] | q | `ws.qdd` |
//! | all of the sheet's terms | [`all_terms`] | q, qd | `ws.m`, `ws.c`, `ws.b`, `ws.phi`, `ws.cqd` |
//! | kinetic and potential energy | [`kinetic_energy`], [`potential_energy`] | kinematics | returned |
//! | SCARA inverse kinematics (eq. 34-37) | [`scara_ik::Scara`] | the robot | returned |

mod all_terms;
mod chain;
mod cholesky;
mod christoffel;
mod crba;
mod energy;
mod error;
mod forward;
mod gravity_torque;
mod inertia_sum;
mod jacobian;
mod kinematics;
mod motor_inverse_dynamics;
mod motor_terms;
mod rnea;
pub mod scara_ik;
pub(crate) mod small;
mod spatial;
mod tool_acceleration;
mod trig;

pub use all_terms::all_terms;
pub(crate) use chain::{held_first_joint_force, inverse_dynamics_and_mass};
pub(crate) use cholesky::solve_spd;
pub use christoffel::{christoffel, coriolis_matrix};
pub use crba::{crba, mass_matrix};
pub use energy::{kinetic_energy, potential_energy};
pub use error::{DynamicsError, IkError};
pub use forward::{
    forward_dynamics, forward_dynamics_undamped, solve_after_kinematics, solve_last_mass_matrix,
    MotorDamping,
};
pub(crate) use forward::{
    solve_for_step, solve_for_step_in_gravity, solve_last_leading_block, MassFactor,
};
pub use gravity_torque::gravity_torque;
pub use inertia_sum::inertia_sum;
pub use jacobian::jacobians;
pub use kinematics::forward_kinematics;
pub(crate) use kinematics::{frames, tool_position_at_trig_len};
pub use motor_inverse_dynamics::motor_inverse_dynamics;
pub use motor_terms::motor_terms;
pub(crate) use rnea::inverse_dynamics_one_copy;
pub use rnea::{inverse_dynamics, rnea};
pub(crate) use small::{with_len, Len};
pub(crate) use spatial::{with_axes, AnyAxes, ParallelAxes};
pub use tool_acceleration::tool_acceleration;
pub(crate) use trig::{joint_trig, joint_trig_anchored_len, joint_trig_len, joint_trig_near};
