//! Why a robot description cannot be used: each variant names the link and field.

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
    /// More links than any real arm has ([`crate::model::bounds::MAX_LINKS`]).
    #[error("the robot has {got} links; at most {max} are allowed")]
    TooManyLinks {
        /// Links given.
        got: usize,
        /// The bound.
        max: usize,
    },
    /// A number outside the range the lab accepts ([`crate::model::bounds`]).
    #[error("{field} must be in [{min:e}, {max:e}], got {value:e}")]
    OutOfRange {
        /// Where, as the robot file writes it, e.g. `links[2].mass` (links from 1) or `gravity`.
        field: String,
        /// The value given.
        value: f64,
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
    },
    /// The robot file is larger than [`crate::model::bounds::MAX_INPUT_BYTES`].
    #[error("robot file: {bytes} bytes is more than the {max} bytes allowed")]
    TooLarge {
        /// Size given.
        bytes: usize,
        /// The bound.
        max: u64,
    },
    /// A turning base ([`crate::sim::TurningBase`]) under an arm it has no solve for.
    #[error("a turning base carries an arm of {want} joints (the lab's SCARA), got {got}")]
    TurningBaseArm {
        /// The arm's joints.
        got: usize,
        /// The joints a turning base's arm has.
        want: usize,
    },
    /// The robot file is not valid JSON or does not match the schema (unknown key, wrong type).
    #[error("robot file: {message}")]
    Json {
        /// serde's message, with line and column.
        message: String,
    },
}
