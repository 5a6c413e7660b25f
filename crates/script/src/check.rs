//! The guide's checks.
