//! Errors of the `design` module.

/// Errors of the `design` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
