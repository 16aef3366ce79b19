//! The paper's tuning rules: every [`DesignParameters`] value computed from
//! the identified model, so that another vehicle gets the same rules applied
//! to its own model.
//!
//! # Rules
//! ```text
//! theta_o  = theta + sum 1/z_i                  overall delay of eqs (5), (6), (8): dead time + RHP-zero time constants
//! theta'_1 = theta_o + (1/2) lags(G-)           effective delay of eq. (15) (see below)
//!
//! inner_tau_f_s  = r2(theta_o)      sec. 5.3.1: tau_0 "initially set to the (approximated) time delay of the plant" (0.22)
//! inner_fr_tau_s = r2(theta_o)      eq. (23): F_r = 1/(0.22 s + 1)^2
//! outer_tau_f_s  = r2(theta_o)      sec. 5.3.2: F = 1/(0.22 s + 1)^2 on (24), whose delay is theta_o
//! outer_fr_tau_s = r2(theta_o) * 0.5/0.22        eq. (25): 0.5 s, "a slightly larger settling time" (the paper's ratio)
//! imc_s_tau_c_s  = r2(theta'_1)     sec. 5.2: tau_c "initially set to the given effective delay theta'_1" (0.27)
//! imc_s_fr_time_constant_s = imc_s_tau_c_s * 0.225/0.27    eq. (19): sqrt(0.05063) = 0.225 s (the paper's ratio)
//! imc_s_fr_damping = 0.85            eq. (19): "0.85 damping" (dimensionless, kept)
//! ls_i_target_ms   = 1.42            Table 2's LS-i peak (dimensionless, kept); LS-i's gain is then found by bisection
//!
//! floor: theta_o and theta'_1 are taken at least 1/(2 w_n) (w_n the model's slowest non-zero pole magnitude)
//! ```
//! The floor is this project's rule, not the paper's: the filters set the
//! closed-loop bandwidth to about `1/tau`, and a model with almost no delay
//! and no right-half-plane zero would get a bandwidth far beyond its
//! short period, bought with elevator it has not got (JSBSim's c172x,
//! derived with 5 ms of delay, saturated its elevator on a 0.05 rad step
//! with 5 ms filters, and flies the step unsaturated with the floor's
//! 0.08 s). The floor keeps the bandwidth at most twice the short period's
//! frequency ([`MAX_BANDWIDTH_PER_SHORT_PERIOD`]); the paper's model
//! (`1/(2 x 20.4) = 0.025 s` below its 0.22 s) is not touched.
//! `r2` rounds to two significant digits, the precision at which the paper
//! states every tuning value (0.22, 0.27, 0.5, 0.85); the rounding moves a
//! value by at most 5 %, well inside the robustness these filters buy. The
//! two ratios carry the paper's performance choices (a settling time for the
//! outer pre-filter and for IMC-s's `F_r`, which the paper chooses rather
//! than derives) to another vehicle in proportion to its time scale.
//!
//! # Eq. (15) for another model
//! The integrator-plus-delay form `k'_1 e^{-theta'_1 s}/s` neglects the
//! lags of `G-`: the paper replaces its pair by `(tau s + 1)^2`, `tau =
//! sqrt(b)`, and adds one `tau` to the delay, i.e. half of the two lags. Read
//! that way it applies to any stable `G-`, after its stable zeros are
//! cancelled against their closest lags by Skogestad's numerator rules (a
//! lead well above the delay raises the gain by `T0/tau0` instead: the
//! gain the loop sees above the zero). See
//! [`super::models::integrating_delay_model`]. For the paper's `Q_d`:
//! `theta'_1 = 0.0632 + 0.1569 + 0.0490 = 0.2691 s` (paper 0.27).
//!
//! Ref: [Paper, secs 5.2, 5.3, eqs (15), (19), (20), (23)-(25), Table 2];
//! Skogestad (2003), secs 3-4 (approximation rules, SIMC's initial `tau_c = theta`).

use serde::Serialize;

use super::models::{integrating_delay_model, qd_parts};
use super::schemes::{DesignParameters, LS_I_TARGET_MS};
use super::DesignError;
use crate::lti::TransferFunction;

/// Eq. (25)'s outer `F_r` time constant per unit overall delay: the paper's
/// 0.5 s for its 0.22 s ([Paper, sec. 5.3.2]: chosen "to smooth the
/// undershoot (by allowing a slightly larger settling time)").
pub const OUTER_FR_PER_OVERALL_DELAY: f64 = 0.5 / 0.22;
/// Eq. (19)'s `F_r` time constant `1/omega_n` per unit `tau_c`: the paper's
/// `sqrt(0.05063) = 0.225 s` for `tau_c = 0.27 s` (a settling time of about
/// 1 s, [Paper, sec. 5.2]).
pub const IMC_S_FR_PER_TAU_C: f64 = 0.225 / 0.27;
/// Eq. (19)'s `F_r` damping ([Paper, sec. 5.2]: "0.85 damping", it avoids
/// an all-pass pre-filter).
pub const IMC_S_FR_DAMPING: f64 = 0.85;
/// The floor's bandwidth limit: the filters' `1/tau` at most this many
/// times the model's slowest non-zero pole magnitude (module docs).
pub const MAX_BANDWIDTH_PER_SHORT_PERIOD: f64 = 2.0;
/// Significant digits of the rounded tuning values (the paper's precision).
pub const TUNING_DIGITS: i32 = 2;

/// The design parameters a model gets by the rules, with the model
/// quantities they come from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelTuning {
    /// The tuning (see the module docs for each rule).
    pub parameters: DesignParameters,
    /// `theta_o = theta + sum 1/z`, s (paper: 0.2201).
    pub overall_delay_s: f64,
    /// `theta'_1` of eq. (15), s (paper: 0.2691).
    pub effective_delay_s: f64,
}

/// `x` rounded to `digits` significant digits (`0.2201 -> 0.22`,
/// `0.2691 -> 0.27` at 2 digits). Exact powers of ten are used, so a value
/// that rounds to a short decimal is the `f64` nearest to it (`0.22` is the
/// literal `0.22`). Non-finite and zero values are returned unchanged.
pub fn round_significant(x: f64, digits: i32) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    let k = digits - 1 - x.abs().log10().floor() as i32;
    if k >= 0 {
        let f = 10f64.powi(k);
        (x * f).round() / f
    } else {
        let f = 10f64.powi(-k);
        (x / f).round() * f
    }
}

/// The paper's tuning rules applied to `qd` (see the module docs).
///
/// # Errors
/// From [`qd_parts`] (complex RHP zeros, a zero at the origin) and
/// [`integrating_delay_model`] (a `G-` that eq. (15) cannot approximate);
/// [`DesignError::BadModel`] when a rule gives a non-positive time constant.
///
/// # Examples
/// ```
/// use imcpitch::design::models::identified_qd;
/// use imcpitch::design::rules::tuning_from_model;
/// use imcpitch::design::DesignParameters;
/// // The paper's model gets the paper's tuning, bit for bit.
/// let t = tuning_from_model(&identified_qd().unwrap()).unwrap();
/// assert_eq!(t.parameters, DesignParameters::default());
/// approx::assert_relative_eq!(t.overall_delay_s, 0.0632 + 106.2 / 677.0, max_relative = 1e-12);
/// ```
pub fn tuning_from_model(qd: &TransferFunction) -> Result<ModelTuning, DesignError> {
    let parts = qd_parts(qd)?;
    let overall_delay_s = parts.overall_delay_s();
    let effective_delay_s = integrating_delay_model(qd)?.effective_delay_s;
    if !(overall_delay_s.is_finite() && overall_delay_s > 0.0) {
        return Err(DesignError::BadModel {
            what: "tuning rules",
            reason: format!(
                "the overall delay theta + sum 1/z is {overall_delay_s} s: the IMC filters \
                 are set from it and need it > 0 (give the model a delay_s or a right-half-plane zero, \
                 or set the [design] time constants)"
            ),
        });
    }
    let floor_s = bandwidth_floor_s(qd)?;
    let base = round_significant(overall_delay_s.max(floor_s), TUNING_DIGITS);
    let tau_c = round_significant(effective_delay_s.max(floor_s), TUNING_DIGITS);
    let parameters = DesignParameters {
        imc_s_tau_c_s: tau_c,
        imc_s_fr_damping: IMC_S_FR_DAMPING,
        imc_s_fr_time_constant_s: tau_c * IMC_S_FR_PER_TAU_C,
        inner_tau_f_s: base,
        inner_fr_tau_s: base,
        outer_tau_f_s: base,
        outer_fr_tau_s: base * OUTER_FR_PER_OVERALL_DELAY,
        ls_i_target_ms: LS_I_TARGET_MS,
    };
    Ok(ModelTuning {
        parameters,
        overall_delay_s,
        effective_delay_s,
    })
}

/// The floor of the filter time constants, s: `1 / (2 w_n)` with `w_n` the
/// smallest non-zero pole magnitude of `qd` (0 when it has none).
fn bandwidth_floor_s(qd: &TransferFunction) -> Result<f64, DesignError> {
    let poles = qd.poles().map_err(|e| DesignError::BadModel {
        what: "tuning rules",
        reason: format!("the model's poles: {e}"),
    })?;
    let w_n = poles
        .iter()
        .map(|p| p.norm())
        .filter(|w| *w > 1e-9)
        .fold(f64::INFINITY, f64::min);
    Ok(if w_n.is_finite() {
        1.0 / (MAX_BANDWIDTH_PER_SHORT_PERIOD * w_n)
    } else {
        0.0
    })
}

impl DesignParameters {
    /// The tuning of [`tuning_from_model`] for `qd` (the paper's model gets
    /// [`DesignParameters::default`] exactly).
    ///
    /// # Errors
    /// As [`tuning_from_model`].
    pub fn from_model(qd: &TransferFunction) -> Result<Self, DesignError> {
        Ok(tuning_from_model(qd)?.parameters)
    }

    /// Checks every value (finite, time constants and damping `> 0`, the
    /// `Ms` target `> 1`), naming the first bad one by its field name.
    ///
    /// # Errors
    /// [`DesignError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), DesignError> {
        for (what, v) in [
            ("imc_s_tau_c_s", self.imc_s_tau_c_s),
            ("imc_s_fr_damping", self.imc_s_fr_damping),
            ("imc_s_fr_time_constant_s", self.imc_s_fr_time_constant_s),
            ("inner_tau_f_s", self.inner_tau_f_s),
            ("inner_fr_tau_s", self.inner_fr_tau_s),
            ("outer_tau_f_s", self.outer_tau_f_s),
            ("outer_fr_tau_s", self.outer_fr_tau_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DesignError::InvalidParameter {
                    what,
                    value: v,
                    expected: "a finite value > 0",
                });
            }
        }
        let ms = self.ls_i_target_ms;
        if !(ms.is_finite() && ms > 1.0) {
            return Err(DesignError::InvalidParameter {
                what: "ls_i_target_ms",
                value: ms,
                expected: "a finite value > 1",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_gives_the_short_decimal_exactly() {
        assert_eq!(round_significant(0.220_068_5, 2), 0.22);
        assert_eq!(round_significant(0.269_056, 2), 0.27);
        assert_eq!(round_significant(0.049, 2), 0.049);
        assert_eq!(round_significant(1234.5, 2), 1200.0);
        assert_eq!(round_significant(-0.0157, 2), -0.016);
        assert!(round_significant(f64::NAN, 2).is_nan());
        assert_eq!(round_significant(0.0, 2), 0.0);
    }

    #[test]
    fn the_ratios_reproduce_the_papers_values_exactly() {
        // The two performance choices of the paper, for its own rounded
        // time scales: exact, not only to round-off.
        assert_eq!(0.22 * OUTER_FR_PER_OVERALL_DELAY, 0.5);
        assert_eq!(0.27 * IMC_S_FR_PER_TAU_C, 0.225);
    }
}
