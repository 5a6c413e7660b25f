//! The core's error types: each variant says what is wrong and where.

use alloc::string::String;

/// A robot description that cannot be used. Links are numbered from 1, as in the DH table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The chain has no links.
    #[error("the robot has no links")]
    NoLinks,
    /// A number is NaN or infinite.
    #[error("{field} is not a finite number")]
    NonFinite {
        /// Which value, e.g. `link 2 mass` or `gravity`.
        field: String,
    },
    /// A link's mass is zero or negative.
    #[error("link {link}: mass must be > 0 kg, got {mass}")]
    NonPositiveMass {
        /// Link number (1-based).
        link: usize,
        /// The mass given.
        mass: f64,
    },
    /// A box size is zero or negative.
    #[error("link {link}: box sizes must be > 0 m, got [{lx}, {ly}, {lz}]")]
    NonPositiveBox {
        /// Link number (1-based).
        link: usize,
        /// Size along x.
        lx: f64,
        /// Size along y.
        ly: f64,
        /// Size along z.
        lz: f64,
    },
    /// The inertia tensor is not symmetric.
    #[error("link {link}: inertia tensor is not symmetric (entry ({row}, {col}) differs from ({col}, {row}))")]
    InertiaNotSymmetric {
        /// Link number (1-based).
        link: usize,
        /// Row of the offending entry (1-based).
        row: usize,
        /// Column of the offending entry (1-based).
        col: usize,
    },
    /// The inertia tensor has a negative principal moment.
    #[error("link {link}: inertia tensor is not positive semi-definite (smallest principal moment {min_moment:e} kg m^2)")]
    InertiaNotPositiveSemiDefinite {
        /// Link number (1-based).
        link: usize,
        /// The smallest eigenvalue.
        min_moment: f64,
    },
    /// Principal moments that no real body has: one exceeds the sum of the other two.
    #[error("link {link}: inertia tensor breaks the triangle inequality (principal moments {i1:e}, {i2:e}, {i3:e} kg m^2)")]
    InertiaTriangleInequality {
        /// Link number (1-based).
        link: usize,
        /// Principal moment 1.
        i1: f64,
        /// Principal moment 2.
        i2: f64,
        /// Principal moment 3.
        i3: f64,
    },
    /// A motor parameter outside its physical range.
    #[error("link {link}: motor {field} must be {rule}, got {value}")]
    BadMotor {
        /// Link number (1-based).
        link: usize,
        /// Field name, as in the robot file.
        field: &'static str,
        /// What it must be.
        rule: &'static str,
        /// The value given.
        value: f64,
    },
    /// Joint limits with min > max.
    #[error("link {link}: joint limits have min {min} > max {max}")]
    BadLimits {
        /// Link number (1-based).
        link: usize,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A link gives both or neither of `inertia` and `box`.
    #[error("link {link}: give exactly one of \"inertia\" and \"box\"")]
    InertiaSpec {
        /// Link number (1-based).
        link: usize,
    },
    /// The robot file is not valid JSON or does not match the schema (unknown key, wrong type).
    #[error("robot file: {message}")]
    Json {
        /// serde's message, with line and column.
        message: String,
    },
}

/// Dynamics that cannot be evaluated at this state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The mass matrix is not positive definite here (a joint moves no mass).
    #[error("the mass matrix is singular at this configuration (pivot of joint {joint})")]
    SingularMassMatrix {
        /// Joint number (1-based).
        joint: usize,
    },
}

/// A task-space point the SCARA cannot reach.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The horizontal distance is outside the annulus |l1 - l2| <= r <= l1 + l2.
    #[error("point ({x_m}, {y_m}) m is out of reach: its distance {r_m:.4} m is outside [{min_m:.4}, {max_m:.4}] m")]
    Unreachable {
        /// Target x.
        x_m: f64,
        /// Target y.
        y_m: f64,
        /// Distance from the base axis.
        r_m: f64,
        /// Innermost reach.
        min_m: f64,
        /// Outermost reach.
        max_m: f64,
    },
    /// The pen axis cannot reach this height.
    #[error("height z = {z_m} m needs pen travel {q3_m} m, outside [{min_m}, {max_m}] m")]
    PenOutOfTravel {
        /// Target z.
        z_m: f64,
        /// Needed joint value.
        q3_m: f64,
        /// Lower joint limit.
        min_m: f64,
        /// Upper joint limit.
        max_m: f64,
    },
    /// A coordinate is NaN or infinite.
    #[error("target is not a finite point")]
    NonFinite,
}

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
