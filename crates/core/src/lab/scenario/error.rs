//! Why a scenario cannot be run: each message names the field as the JSON writes it.

use alloc::string::String;

use crate::model::ModelError;
use crate::reference::ReferenceError;
use crate::sim::SessionError;

/// Why a scenario cannot be run. Each message names the field, as written in the JSON.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The JSON text is not a scenario (syntax, wrong type, unknown key: serde's message names
    /// it, with line and column).
    #[error("scenario: {message}")]
    Json {
        /// serde's message.
        message: String,
    },
    /// A name that is not one of the accepted ones.
    #[error("{field} must be one of {expected}, got {got:?}")]
    UnknownName {
        /// Which field.
        field: &'static str,
        /// The accepted names.
        expected: &'static str,
        /// The name given.
        got: String,
    },
    /// A number out of its range.
    #[error("{field} must be {rule}, got {value}")]
    BadValue {
        /// Which field, e.g. `reference.circle.radius`.
        field: String,
        /// What it must be.
        rule: &'static str,
        /// The value given.
        value: f64,
    },
    /// A vector of the wrong length.
    #[error("{field} has {got} values, expected {expected} ({per})")]
    WrongLength {
        /// Which field.
        field: &'static str,
        /// What one value is for, e.g. "one per joint".
        per: &'static str,
        /// Values needed.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// Two settings that do not go together.
    #[error("{field}: {message}")]
    Conflict {
        /// Which field.
        field: &'static str,
        /// Why.
        message: &'static str,
    },
    /// The reference cannot be followed (an unreachable point, named).
    #[error("{field}: {source}")]
    Reference {
        /// Which field, e.g. `reference.path`.
        field: &'static str,
        /// Why.
        source: ReferenceError,
    },
    /// The plant robot could not be made.
    #[error("plant: {0}")]
    Model(ModelError),
    /// The session refused its configuration.
    #[error("{0}")]
    Session(SessionError),
}

impl ScenarioError {
    /// The field the error is about (`duration_s`, `controller.wn`, `reference.circle.radius`,
    /// ...), if it is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::UnknownName { field, .. }
            | ScenarioError::WrongLength { field, .. }
            | ScenarioError::Conflict { field, .. }
            | ScenarioError::Reference { field, .. } => Some(field),
            ScenarioError::BadValue { field, .. } => Some(field),
            ScenarioError::Json { .. } | ScenarioError::Model(_) | ScenarioError::Session(_) => {
                None
            }
        }
    }
}
