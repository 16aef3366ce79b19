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
//! - Undefined results are `NaN` (e.g. a crossover frequency that does not
//!   exist), absent margins are `inf` (python-control behaviour).
//!
//! ## API by file (one concept per file)
//! - `poly.rs`: [`Polynomial`] (`new`, `from_descending`, `from_roots`,
//!   `eval`, `eval_complex`, `+ - *`, `scale`, `derivative`, `roots`,
//!   `cancel_common_roots`).
//! - `tf.rs`: [`TransferFunction`] (`new`, `from_descending`,
//!   `from_time_constants`, `poles`, `zeros`, `dc_gain`, `series`,
//!   `parallel`, `feedback`, `inverse`, `minreal`, `rational_part`,
//!   `with_delay`, `time_constant_factors`, `time_constant_form`), [`Factor`],
//!   [`TimeConstantForm`].
//! - `delay.rs`: [`pade`] (orders 1..=10), [`pade_coefficients`],
//!   [`taylor_delay`], [`slow_pole_delay`].
//! - `freq.rs`: the [`FreqResponse`] trait (for transfer functions, discrete
//!   transfer functions and any closure `Fn(f64) -> Complex64`), [`logspace`],
//!   [`bode`], [`nyquist`].
//! - `margins.rs`: [`all_margins`] / [`margins`] returning
//!   [`StabilityMargins`] (every crossover, delay margins, headline values,
//!   Ms), [`peak`], [`sensitivity_peak`], [`complementary_peak`],
//!   [`feedforward_sensitivity_peak`] (eq. (10)).
//! - `disk.rs`: [`disk_margin`] (balanced and skewed disks, exact delays),
//!   [`disk_gain_phase`] (the ranges a disk guarantees),
//!   [`disk_perturbation`] (the realisable worst case), [`DiskMargin`].
//! - `ss.rs`: [`StateSpace`] (controllable canonical realisation, exact ZOH).
//! - `time.rs`: [`DiscreteBlock`] (sample-by-sample runtime with the exact
//!   integer-plus-fraction delay), [`step_response`], [`lsim`], [`TimeResponse`].
//! - `metrics.rs`: [`step_info`] / [`StepInfo`] / [`StepInfoOptions`],
//!   [`steady_state_error`].
//! - `discrete.rs`: [`c2d`] with [`C2dMethod`] (ZOH, Tustin with pre-warp),
//!   [`DiscreteTransferFunction`], [`DifferenceEquation`].
//! - `compensated.rs` (crate-private): double-double Horner and sums, for
//!   discrete frequency responses and DC gains near `z = 1`.
//! - `fit.rs`: [`fit_frequency_response`] (a low-order model with a delay
//!   fitted to a frequency response over a band, Levenberg-Marquardt on the
//!   dB and degree errors, [`FitWeights`], [`FrequencyFit`]).
//! - `linalg.rs` (crate-private): the one-sided Jacobi SVD and QR least
//!   squares (nalgebra 0.33's SVD loses accuracy on clustered singular
//!   values).
//! - `modes.rs`: [`fit_modes`] (matrix pencil: the damped modes of sampled
//!   signals, [`ModeFit`], [`Mode`]), [`fit_amplitudes`] (their complex
//!   amplitudes for given poles).
//! - `sampled.rs`: [`DiscreteStateSpace`] (MIMO), [`SampledLoop`]: the
//!   sampled-data loop as flown (plant ZOH at the plant step, delay lines,
//!   loop break, controller at its own period), its monodromy matrix,
//!   exact eigenvalue margins ([`SampledMargins`]) and frequency response.
//!
//! ## Example: margins and a closed loop with the delay inside it
//! ```
//! use imcpitch::lti::{all_margins, DiscreteBlock, TransferFunction};
//! // Ref: [Paper, eq. (1)] and Table 1 (PM -115 deg at 109 rad/s, GM -3.08 dB at 78.8 rad/s).
//! let qd = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632).unwrap();
//! let m = all_margins(&qd, 1e-2, 1e3).unwrap();
//! assert!((m.phase_margin_deg + 115.0).abs() < 0.5 && (m.w_gc_rad_s - 109.0).abs() < 0.5);
//! assert!((m.gain_margin_db + 3.08).abs() < 0.005 && (m.w_pc_rad_s - 78.8).abs() < 0.05);
//! // Unity feedback of a PI (1 + 0.02 s)/s around Q_d, 1 kHz, exact delay.
//! let pi = TransferFunction::from_descending(&[0.02, 1.0], &[1.0, 0.0], 0.0).unwrap();
//! let (mut c, mut p) = (DiscreteBlock::new(&pi, 1e-3).unwrap(), DiscreteBlock::new(&qd, 1e-3).unwrap());
//! let mut y = 0.0;
//! for _ in 0..10_000 {
//!     y = p.output(0.0); // read the plant first (no feedthrough)
//!     let u = c.step(1.0 - y);
//!     p.advance(u);
//! }
//! assert!((y - 1.0).abs() < 1e-6);
//! ```
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023 (eqs (1)-(4), (10), (13), (24)).
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., 2013.
//! - G. A. Baker, *Essentials of Pade Approximants*, 1975.
//! - G. F. Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic
//!   Systems*, 3rd ed., 1998 (ZOH, fractional delay, Tustin pre-warp).
//! - C. F. Van Loan, "Computing integrals involving the matrix exponential",
//!   IEEE TAC 23(3), 1978.
//! - J. H. Wilkinson, *Rounding Errors in Algebraic Processes*, 1963, and
//!   Z. Zeng, "Computing multiple roots of inexact polynomials", Math. Comp.
//!   74, 2005 (clusters of roots).
//! - T. J. Dekker, Numer. Math. 18, 1971; S. Graillat, Ph. Langlois and
//!   N. Louvet, "Compensated Horner scheme", 2005.
//! - python-control `stability_margins` and `step_info` (definitions only).

mod compensated;
mod delay;
mod describing;
mod discrete;
mod disk;
mod error;
mod fit;
mod freq;
pub(crate) mod linalg;
mod margins;
mod metrics;
mod modes;
mod poly;
mod ring;
mod sampled;
mod ss;
mod tf;
mod time;

pub use delay::{
    pade, pade_coefficients, slow_pole_delay, taylor_delay, MAX_DELAY_STEPS, PADE_MAX_ORDER,
};
pub use describing::hysteresis_describing_function;
pub use discrete::{c2d, C2dMethod, DifferenceEquation, DiscreteTransferFunction};
pub use disk::{
    disk_exclusion_boundary, disk_gain_phase, disk_margin, disk_perturbation, DiskMargin,
};
pub use error::LtiError;
pub use fit::{
    fit_frequency_response, fit_frequency_response_within, FitBounds, FitWeights, FrequencyFit,
};
pub use freq::{
    bode, freq_response_grid, logspace, nyquist, unwrap_phase_rad, BodeData, FreqResponse,
    FrequencyResponse, NyquistData,
};
pub use margins::{
    all_margins, complementary_peak, default_frequency_range, feedforward_sensitivity_peak,
    margins, peak, sensitivity_peak, GainCrossover, Peak, PhaseCrossover, StabilityMargins,
};
pub use metrics::{steady_state_error, step_info, StepInfo, StepInfoOptions};
pub use modes::{fit_amplitudes, fit_modes, Mode, ModeFit, ModeFitOptions};
pub use poly::Polynomial;
pub use sampled::{
    DiscreteStateSpace, FractionalDelay, LoopStability, SampledLoop, SampledMargins, SampledSearch,
};
pub use ss::StateSpace;
pub use tf::{Factor, TimeConstantForm, TransferFunction};
pub use time::{lsim, step_response, DiscreteBlock, TimeResponse, MAX_DELAY_SAMPLES};
