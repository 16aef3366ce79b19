//! Errors of the `design` module.

use crate::lti::LtiError;

/// Errors of the `design` module. Every message names the block, parameter
/// or value at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// An error of the linear toolbox, with the design step that hit it.
    #[error("{step}: {source}")]
    Lti {
        /// The design step (e.g. `"IMC controller of Q_ds2"`).
        step: &'static str,
        /// The toolbox error.
        #[source]
        source: LtiError,
    },
    /// A design parameter outside its valid range.
    #[error("{what} = {value}, expected {expected}")]
    InvalidParameter {
        /// The parameter.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// A block that must be proper is not.
    #[error(
        "{what} is not proper: numerator degree {num_degree} > denominator degree {den_degree}"
    )]
    NotProper {
        /// The block.
        what: String,
        /// Numerator degree.
        num_degree: usize,
        /// Denominator degree.
        den_degree: usize,
    },
    /// A model has a structure the step cannot handle.
    #[error("{what}: {reason}")]
    BadModel {
        /// The model or step.
        what: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// An unknown scheme id (or another unknown name).
    #[error(transparent)]
    UnknownName(#[from] crate::names::UnknownName),
    /// A tuning search that found no solution.
    #[error("{what}: {reason}")]
    Tuning {
        /// The tuning step.
        what: &'static str,
        /// Why it failed.
        reason: String,
    },
    /// Invalid simulation or metric input.
    #[error("{what}: {reason}")]
    BadInput {
        /// The argument.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// Attaches a design-step name to toolbox errors: `lti_call.ctx("step")?`.
pub(crate) trait LtiContext<T> {
    /// Wraps an [`LtiError`] into [`DesignError::Lti`] naming `step`.
    fn ctx(self, step: &'static str) -> Result<T, DesignError>;
}

impl<T> LtiContext<T> for Result<T, LtiError> {
    fn ctx(self, step: &'static str) -> Result<T, DesignError> {
        self.map_err(|source| DesignError::Lti { step, source })
    }
}
