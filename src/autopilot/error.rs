//! Errors of the `autopilot` module.

/// Errors of the `autopilot` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AutopilotError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
