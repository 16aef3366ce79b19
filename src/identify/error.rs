//! Errors of the `identify` module.

use crate::lti::LtiError;

/// Errors of the identification: bad logs, bad arguments, data that hold
/// no model. Every message names the file, column, field or quantity at
/// fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IdentifyError {
    /// An argument or a setting is out of its domain.
    #[error("{what}: {reason}")]
    Invalid {
        /// The argument or field (with its unit).
        what: String,
        /// What is wrong and what is expected.
        reason: String,
    },
    /// A log cannot be read or parsed.
    #[error("{origin}: {reason}")]
    Read {
        /// The file.
        origin: String,
        /// What went wrong.
        reason: String,
    },
    /// A column (CSV) or a topic / field (ULog) the command names is absent.
    #[error("{origin}: no {what} {name:?} (it has: {available})")]
    Missing {
        /// The file.
        origin: String,
        /// `column`, `topic` or `field`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// What the log has instead.
        available: String,
    },
    /// The time column does not increase.
    #[error(
        "{origin}: time column {column:?} is not increasing at row {row} ({prev_s} s, then {next_s} s)"
    )]
    NonMonotoneTime {
        /// The file.
        origin: String,
        /// The time column's name.
        column: String,
        /// Data row (1-based, header excluded) of the second value.
        row: usize,
        /// The value before, s.
        prev_s: f64,
        /// The value at `row`, s.
        next_s: f64,
    },
    /// A value of a column is not a finite number.
    #[error("{origin}: column {column:?} row {row}: {value:?} is not a finite number")]
    NonFinite {
        /// The file.
        origin: String,
        /// The column.
        column: String,
        /// Data row (1-based, header excluded).
        row: usize,
        /// The text or value found.
        value: String,
    },
    /// The data hold no usable excitation.
    #[error("no excitation in the band: {0}")]
    NoExcitation(String),
    /// The fit did not give a model.
    #[error("the fit failed: {0}")]
    Fit(String),
    /// A toolbox error.
    #[error(transparent)]
    Lti(#[from] LtiError),
}

impl IdentifyError {
    /// An [`IdentifyError::Invalid`].
    pub fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid {
            what: what.into(),
            reason: reason.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_error_crosses_threads() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<super::IdentifyError>();
    }
}
