//! Errors of the `campaign` module.

/// Errors of the `campaign` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CampaignError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
}
