//! Errors of the `fdm` module.

/// Errors of the `fdm` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FdmError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
