//! Time: a plant, a controller model, a controller and a reference stepped into a run (rapier's
//! `pipeline/`). The step is split by phase: the motor drive, external forces, the RK4 stages,
//! Coulomb friction, joint limits and the divergence check, the pen and its trace, the log.

mod config;
mod external_force;
mod friction;
mod log;
pub mod metrics;
pub mod metrics_text;
mod motor_drive;
mod pen;
mod session;

pub use config::{
    SessionConfig, SessionError, DIVERGED_POSITION, DIVERGED_SPEED, SAMPLE_TOLERANCE_S,
};
pub use external_force::{ForceKind, PointForce};
pub use log::{Log, LogColumn};
pub use motor_drive::{torque_drive, voltage_drive, MotorOutput};
pub use pen::TracePoint;
pub use session::{AxisControllers, BaseHinge, Session, TurningBase, TURNING_BASE_ARM_JOINTS};
