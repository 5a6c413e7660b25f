//! # idlab-core
//!
//! The dynamics and control core of idlab, the inverse dynamics lab.
//!
//! A [`Robot`] is an immutable, validated serial chain in standard Denavit-Hartenberg form
//! (Spong's convention, the seed report's Table 1). A [`Workspace`] is allocated once from it;
//! every algorithm writes its result there, so the per-step routines never touch the heap.
//!
//! | quantity | routine | lands in |
//! |---|---|---|
//! | link and centre-of-mass frames | [`forward_kinematics`] | `ws.frames`, `ws.com` |
//! | centre-of-mass Jacobians (eq. 12-13), tool Jacobian | [`jacobians`] | `ws.jv`, `ws.jw`, `ws.jacobian` |
//! | D(q) by the textbook sum (eq. 14) | [`inertia_sum`] | `ws.d` |
//! | D(q) by the composite rigid body algorithm | [`crba`] | `ws.d` |
//! | Christoffel symbols (eq. 20), C(q, qd) (eq. 22) | [`christoffel`], [`coriolis_matrix`] | `ws.christoffel`, `ws.c` |
//! | phi(q) (eq. 18) | [`gravity_torque`] | `ws.phi` |
//! | recursive Newton-Euler | [`rnea`] | `ws.tau` |
//! | M = D + J, B (eq. 23-24) | [`motor_terms`] | `ws.m`, `ws.b` |
//! | forward dynamics | [`forward_dynamics`] | `ws.qdd` |
//! | kinetic and potential energy | [`kinetic_energy`], [`potential_energy`] | returned |
//!
//! ```
//! use idlab_core::{presets, Orientation, Workspace, dynamics};
//! let robot = presets::scara(Orientation::Vertical);
//! let mut ws = Workspace::new(&robot);
//! dynamics(&robot, &mut ws, &[0.3, -0.7, 0.05], &[1.0, -2.0, 0.3]);
//! assert!(ws.m[(0, 0)] > ws.m[(1, 1)]);
//! ```
#![no_std]
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

mod actuator;
mod christoffel;
mod crba;
mod energy;
mod error;
mod forward;
mod gravity;
mod inertia_sum;
mod jacobian;
mod kinematics;
mod math;
mod motor;
mod rnea;
mod robot;
mod workspace;

pub mod control;
pub mod ik;
#[cfg(feature = "serde")]
pub mod json;
pub mod lab;
pub mod metrics;
pub mod presets;
pub mod reference;
#[cfg(feature = "serde")]
pub mod scenario;
pub mod session;

pub use actuator::{torque_drive, voltage_drive, MotorOutput};
pub use christoffel::{christoffel, coriolis_matrix};
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use error::{DynamicsError, IkError, ModelError, ReferenceError};
pub use forward::{forward_dynamics, rigid_forward_dynamics};
pub use gravity::gravity_torque;
pub use inertia_sum::inertia_sum;
pub use jacobian::jacobians;
pub use kinematics::forward_kinematics;
pub use motor::motor_terms;
pub use presets::Orientation;
pub use rnea::rnea;
pub use robot::{box_inertia, JointKind, Limits, Link, Motor, Robot};
pub use session::{Session, SessionConfig, SessionError};
pub use workspace::Workspace;

/// Every matrix the sheet shows, at one state: kinematics, Jacobians, D (CRBA), C (Christoffel
/// symbols), phi, M = D + J and B, and C qd.
///
/// Results land in `ws.d`, `ws.c`, `ws.phi`, `ws.m`, `ws.b` and `ws.cqd`.
pub fn dynamics(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64]) {
    forward_kinematics(robot, ws, q);
    jacobians(robot, ws);
    crba(robot, ws);
    christoffel(robot, ws);
    coriolis_matrix(ws, qd);
    gravity_torque(robot, ws);
    motor_terms(robot, ws);
    let qd = nalgebra::DVectorView::from_slice(qd, robot.dof());
    ws.c.mul_to(&qd, &mut ws.cqd);
}
