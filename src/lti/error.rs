//! Errors of the `lti` module.

/// Errors of the `lti` module. Every message names the quantity at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LtiError {
    /// A coefficient (or other input number) is NaN or infinite.
    #[error("{what}: coefficient {index} is {value}, expected a finite number")]
    NonFiniteCoefficient {
        /// Which input (e.g. "numerator", "denominator", "polynomial").
        what: &'static str,
        /// Position of the coefficient in the slice as given.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A coefficient list is empty.
    #[error("{what}: no coefficients given")]
    EmptyCoefficients {
        /// Which input.
        what: &'static str,
    },
    /// The denominator polynomial is identically zero.
    #[error("{what}: the denominator is the zero polynomial")]
    ZeroDenominator {
        /// Which transfer function (or operation) it was.
        what: &'static str,
    },
    /// A delay is negative or not finite.
    #[error("{what}: delay_s = {delay_s} s, expected a finite value >= 0")]
    InvalidDelay {
        /// Which input.
        what: &'static str,
        /// The offending delay in seconds.
        delay_s: f64,
    },
    /// A scalar argument is out of its domain (e.g. a non-positive sample time).
    #[error("{what} = {value}, expected {expected}")]
    InvalidArgument {
        /// Name of the argument (with its unit).
        what: &'static str,
        /// The offending value.
        value: f64,
        /// Plain-words description of the allowed domain.
        expected: &'static str,
    },
    /// An approximation order is out of range.
    #[error("{what}: order {order} is out of range, expected {min}..={max}")]
    BadOrder {
        /// Which approximation.
        what: &'static str,
        /// The order asked for.
        order: usize,
        /// Smallest allowed order.
        min: usize,
        /// Largest allowed order.
        max: usize,
    },
    /// The transfer function has more zeros than poles where a proper one is needed.
    #[error(
        "{what}: transfer function is not proper (numerator degree {num_degree} > denominator degree {den_degree})"
    )]
    NotProper {
        /// The operation that needs a proper system.
        what: &'static str,
        /// Numerator degree.
        num_degree: usize,
        /// Denominator degree.
        den_degree: usize,
    },
    /// A dead time would end up inside a rational closed loop.
    #[error(
        "{what}: the loop contains a dead time of {delay_s} s, so the closed loop is not a rational transfer function; \
         use the exact frequency response (closures implementing FreqResponse) or a time simulation (DiscreteBlock) instead"
    )]
    DelayInLoop {
        /// The operation.
        what: &'static str,
        /// Total loop delay in seconds.
        delay_s: f64,
    },
    /// Two transfer functions with different delays cannot be summed into one.
    #[error(
        "{what}: the delays differ ({delay_a_s} s vs {delay_b_s} s), the sum is not a rational transfer function times one delay"
    )]
    DelayMismatch {
        /// The operation.
        what: &'static str,
        /// Delay of the first operand, s.
        delay_a_s: f64,
        /// Delay of the second operand, s.
        delay_b_s: f64,
    },
    /// A transfer function cannot be inverted.
    #[error("{what}: cannot invert: {reason}")]
    NotInvertible {
        /// The operation.
        what: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// Complex roots given to `from_roots` do not come in conjugate pairs.
    #[error("from_roots: root {index} ({re} + {im}j) has no complex-conjugate partner, the polynomial would not be real")]
    UnpairedComplexRoot {
        /// Position of the root.
        index: usize,
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// The eigenvalue iteration did not converge.
    #[error("{what}: the eigenvalue (Schur) iteration did not converge")]
    EigenvalueFailure {
        /// What was being computed.
        what: &'static str,
    },
    /// A delay is not an integer number of samples where that is required.
    #[error(
        "{what}: delay {delay_s} s is not an integer multiple of the sample time {ts_s} s; use C2dMethod::Zoh (exact fractional delay) instead"
    )]
    FractionalDelay {
        /// The operation.
        what: &'static str,
        /// The delay, s.
        delay_s: f64,
        /// Sample time, s.
        ts_s: f64,
    },
    /// Input data of mismatched lengths or empty where data are needed.
    #[error("{what}: {reason}")]
    BadData {
        /// The operation.
        what: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
}
