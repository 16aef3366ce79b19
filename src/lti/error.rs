//! Errors of the `lti` module.

/// Errors of the `lti` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LtiError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
