//! Why a reference cannot be followed, found before the run starts.

use alloc::string::String;

use crate::algorithm::IkError;

/// A reference the robot cannot follow, found before the run starts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// A point of the path is out of reach.
    #[error("{what} ({x_m}, {y_m}, {z_m}) m is unreachable: {source}")]
    Unreachable {
        /// Which point, e.g. "set point", "point 3", "a point of segment 2", "circle point".
        what: String,
        /// x of the point.
        x_m: f64,
        /// y of the point.
        y_m: f64,
        /// z of the point.
        z_m: f64,
        /// Why.
        source: IkError,
    },
    /// Task-space references need the SCARA's analytic inverse kinematics.
    #[error("task-space references need an RRP SCARA chain; {robot} is not one")]
    NotScara {
        /// The robot's name.
        robot: String,
    },
    /// A joint vector of the wrong length.
    #[error("{what} has {got} values for {expected} joints")]
    WrongLength {
        /// Which vector.
        what: &'static str,
        /// Joints of the robot.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A parameter out of its range (a non-positive period, speed or radius, a NaN).
    #[error("{name} must be {rule}, got {value}")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// What it must be.
        rule: &'static str,
        /// The value given.
        value: f64,
    },
    /// A polyline needs at least two points.
    #[error("a path needs at least 2 points, got {got}")]
    TooFewPoints {
        /// Points given.
        got: usize,
    },
}
