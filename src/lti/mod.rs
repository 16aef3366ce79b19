//! The linear time-invariant (LTI) toolbox: polynomials, SISO transfer
//! functions with an exact dead time, delay approximations, frequency
//! responses and margins, time responses, step metrics and discretisation.
//!
//! Conventions (stated once, valid for the whole module):
//! - [`Polynomial`] coefficients are in **ascending** powers (`c[k]` multiplies
//!   `s^k`); `from_descending` constructors take the MATLAB order.
//! - A [`TransferFunction`] is `num(s)/den(s) * e^{-delay_s s}`; the delay is
//!   carried exactly and only approximated when asked ([`pade`],
//!   [`taylor_delay`], [`slow_pole_delay`]).
//! - SI units and radians: `delay_s`, `omega_rad_s`, `dt_s`.
//! - User input is validated and returns [`LtiError`]; nothing panics on it.
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023 (eqs (1)-(4), (10), (13), (24)).
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., 2013.
//! - G. A. Baker, *Essentials of Pade Approximants*, 1975.

mod delay;
mod discrete;
mod error;
mod freq;
mod margins;
mod metrics;
mod poly;
mod ss;
mod tf;
mod time;

pub use delay::{pade, pade_coefficients, slow_pole_delay, taylor_delay, PADE_MAX_ORDER};
pub use discrete::{c2d, DifferenceEquation, DiscreteTransferFunction, Method};
/// Alias of [`Method`] (the discretisation method of [`c2d`]).
pub type C2dMethod = Method;
pub use error::LtiError;
pub use freq::{
    bode, freq_response_grid, logspace, nyquist, unwrap_phase_rad, BodeData, FreqResponse,
    FrequencyResponse, NyquistData,
};
pub use margins::{
    all_margins, complementary_peak, default_frequency_range, feedforward_sensitivity_peak,
    margins, peak, sensitivity_peak, GainCrossover, Peak, PhaseCrossover, StabilityMargins,
};
pub use metrics::{steady_state_error, step_info, StepInfo, StepInfoOptions};
pub use poly::Polynomial;
pub use ss::StateSpace;
pub use tf::{Factor, TimeConstantForm, TransferFunction};
pub use time::{lsim, step_response, DiscreteBlock, TimeResponse};
