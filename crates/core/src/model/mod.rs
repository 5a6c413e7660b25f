//! What a robot is: the validated, immutable [`Robot`] (Pinocchio's model), the [`Workspace`]
//! every algorithm writes into (Pinocchio's data), robot files and the sample robots.

pub mod bounds;
mod error;
mod joint_frame;
#[cfg(feature = "serde")]
pub mod json;
#[cfg(feature = "serde")]
pub(crate) mod json_shape;
pub mod presets;
mod robot;
mod workspace;

pub use error::ModelError;
pub use presets::Orientation;
pub use robot::{box_inertia, JointKind, Limits, Link, Motor, Robot};
pub(crate) use workspace::MassFactor;
pub use workspace::Workspace;
