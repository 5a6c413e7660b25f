//! # idlab-core
//!
//! The dynamics and control core of idlab, the inverse dynamics lab: the SCARA lab that a
//! university robotics course ran in the SimTwo simulator (the *seed report*, whose equation
//! numbers the doc comments cite), rebuilt on a general dynamics core for serial arms in
//! standard Denavit-Hartenberg form (Spong's convention, the seed's Table 1).
//!
//! The crate is in layers; each folder uses only the ones above it in this table (`cargo xtask
//! layers` checks it):
//!
//! | layer | what it holds |
//! |---|---|
//! | [`model`] | the validated, immutable [`Robot`], the [`Workspace`] every algorithm writes into, robot files, presets |
//! | [`algorithm`] | pure dynamics, one per file: kinematics, Jacobians, CRBA, Christoffel/C, phi, RNEA, forward dynamics, energies, SCARA IK |
//! | [`reference`] | what the robot should do: joint and task set points, quintic moves, circles and polylines |
//! | [`control`] | controllers: joint PID, computed torque, gravity compensation, PD + gravity, task space, manual |
//! | [`sim`] | time: the [`Session`] that steps a plant under a controller, with motors, friction, pen, log, metrics |
//! | [`lab`] | the SimTwo sheet over a session (cells, buttons, readouts) and scenario files |
//!
//! A [`Workspace`] is allocated once from its robot; the per-step routines never touch the heap.
//!
//! ```
//! use idlab_core::{all_terms, presets, Orientation, Workspace};
//! let robot = presets::scara(Orientation::Vertical);
//! let mut ws = Workspace::new(&robot);
//! all_terms(&robot, &mut ws, &[0.3, -0.7, 0.05], &[1.0, -2.0, 0.3]);
//! assert!(ws.m[(0, 0)] > ws.m[(1, 1)]);
//! ```
#![no_std]

extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

mod math;

pub mod algorithm;
pub mod control;
pub mod lab;
pub mod model;
pub mod reference;
pub mod sim;

pub use algorithm::{
    all_terms, christoffel, coriolis_matrix, crba, forward_dynamics, forward_dynamics_undamped,
    forward_kinematics, gravity_torque, inertia_sum, inverse_dynamics, jacobians, kinetic_energy,
    mass_matrix, motor_inverse_dynamics, motor_terms, potential_energy, rnea, scara_ik,
    tool_acceleration, DynamicsError, IkError,
};
pub use model::bounds;
#[cfg(feature = "serde")]
pub use model::json;
pub use model::{
    box_inertia, presets, JointKind, Limits, Link, ModelError, Motor, Orientation, Robot, Workspace,
};
pub use reference::ReferenceError;
pub use sim::{torque_drive, voltage_drive, MotorOutput, Session, SessionConfig, SessionError};
