//! `campaign` (skeleton; see the issue that builds it).

mod error;
pub use error::CampaignError;
