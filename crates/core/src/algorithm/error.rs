//! Why an algorithm cannot answer at a state: each variant says what and where.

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
    /// The state or the robot's numbers made the mass matrix non-finite (an input that the
    /// bounds should have refused, or a diverged state).
    #[error("the mass matrix is not finite at this state (joint {joint})")]
    NonFinite {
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
