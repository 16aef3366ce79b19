//! Errors of the `autopilot` module.

/// Errors of the `autopilot` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AutopilotError {
    /// Invalid configuration, naming the field.
    #[error("{0}")]
    Invalid(String),
    /// A controller block could not be discretised.
    #[error(transparent)]
    Lti(#[from] crate::lti::LtiError),
    /// The design could not provide the control law.
    #[error(transparent)]
    Design(#[from] crate::design::DesignError),
}
