//! Errors of the `flight` module.

/// Errors of the `flight` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FlightError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
