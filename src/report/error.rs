//! Errors of the `report` module.

/// Errors of the `report` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
