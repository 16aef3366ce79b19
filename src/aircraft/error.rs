//! Errors of the `aircraft` module.

/// Errors of the `aircraft` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AircraftError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
