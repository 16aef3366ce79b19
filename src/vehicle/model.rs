//! The vehicle's identified pitch-rate model and the checks that decide
//! whether the design can serve it.
//!
//! # Refusals (each with its reason)
//! - **non-finite** coefficients or delay, an empty or zero numerator, a
//!   zero leading denominator coefficient;
//! - **improper**: numerator degree above the denominator's (a rate
//!   response to a command cannot lead it at high frequency);
//! - **unstable beyond one integrator**: a pole with `Re >= 0` other than
//!   one at the origin (IMC needs a stable plant, eq. (13) takes out one
//!   factor `s` exactly; Morari & Zafiriou 1989, sec. 4.2);
//! - **a zero the design cannot handle**: a zero on the imaginary axis
//!   (no `G+` with `G+(0) = 1`), complex right-half-plane zeros (the
//!   paper's versions (5)-(9) fold `sum 1/z` into a delay, which needs real
//!   zeros);
//! - **a negative gain**: the schemes' anti-windup takes a positive
//!   command to give a positive rate at low frequency (negate `num`, and the
//!   command, to use such a model);
//! - **a delay the sampling cannot hold**: longer than the harness's delay
//!   line ([`MAX_DELAY_S`], [`crate::flight`]'s 10 000 steps at the 1 kHz
//!   integration rate);
//! - **dynamics the sampling cannot hold**: a pole faster than
//!   [`MAX_POLE_RAD_S`] (`|p| T = 0.5` at the 200 Hz autopilot rate, the
//!   edge of Tustin's accurate range, [`crate::autopilot`]).
//!
//! A minimum-phase model (every zero in the left half-plane) is valid: its
//! `G+` is the delay alone.

use num_complex::Complex64;
use serde::Serialize;

use crate::lti::TransferFunction;

/// Longest delay the harness holds, s: the flight delay line's
/// [`crate::lti::MAX_DELAY_STEPS`] at the integration rate
/// [`crate::aircraft::DEFAULT_RATE_HZ`].
pub const MAX_DELAY_S: f64 = crate::lti::MAX_DELAY_STEPS as f64 / crate::aircraft::DEFAULT_RATE_HZ;

/// Fastest pole accepted, rad/s: `0.5 / T` at the autopilot's
/// [`crate::autopilot::DEFAULT_RATE_HZ`] (100 rad/s at 200 Hz).
pub const MAX_POLE_RAD_S: f64 = 0.5 * crate::autopilot::DEFAULT_RATE_HZ;

/// Fastest root (zero, or pole before the finer [`MAX_POLE_RAD_S`] check)
/// accepted from the coefficients alone, rad/s: a root beyond it acts far
/// above every frequency the harness simulates (the 1 kHz integration's
/// Nyquist frequency is 3142 rad/s); it means a negligible leading
/// coefficient, and past f64's range the root finder could not even start.
pub const MAX_ZERO_RAD_S: f64 = 1e6;

/// A lower bound of the largest root modulus of the polynomial with
/// descending coefficients `c` (leading zeros skipped), with the index `k`
/// that gives it: for a monic polynomial of degree `n` with roots `r_i`,
/// `|c_k| = |e_k(r)| <= C(n, k) R^k` with `R = max |r_i|`, so
/// `R >= (|c_k / c_0| / C(n, k))^(1/k)` for every `k`. `None` for a
/// constant. Infinite when a ratio overflows.
fn fastest_root_bound(c: &[f64]) -> Option<(usize, f64)> {
    let first = c.iter().position(|v| *v != 0.0)?;
    let c = &c[first..];
    let n = c.len() - 1;
    let mut best: Option<(usize, f64)> = None;
    let mut binom = 1.0_f64;
    for k in 1..=n {
        binom = binom * (n + 1 - k) as f64 / k as f64;
        let ratio = (c[k] / c[0]).abs();
        let r = if ratio.is_finite() {
            (ratio / binom).powf(1.0 / k as f64)
        } else {
            f64::INFINITY
        };
        if best.is_none_or(|(_, b)| r > b) {
            best = Some((first + k, r));
        }
    }
    best
}

/// The identified pitch-rate model `q/delta_e` of a vehicle (normalised
/// elevon command to rad/s), validated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchRateModel {
    num_descending: Vec<f64>,
    den_descending: Vec<f64>,
    delay_s: f64,
    band_rad_s: (f64, f64),
    #[serde(skip)]
    tf: TransferFunction,
}

impl PitchRateModel {
    /// Numerator, descending powers of `s`, as given.
    pub fn num_descending(&self) -> &[f64] {
        &self.num_descending
    }
    /// Denominator, descending powers of `s`, as given.
    pub fn den_descending(&self) -> &[f64] {
        &self.den_descending
    }
    /// Dead time, s.
    pub fn delay_s(&self) -> f64 {
        self.delay_s
    }
    /// The band the model holds in (given, or the default of
    /// [`default_band_rad_s`]), rad/s.
    pub fn band_rad_s(&self) -> (f64, f64) {
        self.band_rad_s
    }
    /// The model as a transfer function with its exact delay.
    pub fn transfer_function(&self) -> &TransferFunction {
        &self.tf
    }
}

/// The default band of a model without `band_rad_s`: a decade below to an
/// octave above its fastest pole (the paper's 2-40 rad/s around its
/// 20.4 rad/s short period).
pub fn default_band_rad_s(poles: &[Complex64]) -> (f64, f64) {
    let w = poles.iter().fold(0.0_f64, |m, p| m.max(p.norm()));
    (0.1 * w, 2.0 * w)
}

/// A failed check: the field at fault (`None`: the model as a whole) and
/// the reason.
pub(crate) struct Fault {
    pub field: Option<String>,
    pub reason: String,
}

fn whole(reason: String) -> Fault {
    Fault {
        field: None,
        reason,
    }
}

fn field(f: &str, reason: String) -> Fault {
    Fault {
        field: Some(f.to_owned()),
        reason,
    }
}

/// Validates and builds the model (see the module docs for the checks).
pub(crate) fn build(
    num: &[f64],
    den: &[f64],
    delay_s: f64,
    band: Option<[f64; 2]>,
) -> Result<PitchRateModel, Fault> {
    for (name, c) in [("model.num", num), ("model.den", den)] {
        if c.is_empty() {
            return Err(field(name, "needs at least one coefficient".into()));
        }
        if let Some(i) = c.iter().position(|v| !v.is_finite()) {
            return Err(field(
                &format!("{name}[{i}]"),
                format!("{} is not finite", c[i]),
            ));
        }
    }
    if den[0] == 0.0 {
        return Err(field(
            "model.den[0]",
            "the leading coefficient (highest power of s) must be non-zero".into(),
        ));
    }
    if num.iter().all(|v| *v == 0.0) {
        return Err(field("model.num", "the numerator is zero".into()));
    }
    if !delay_s.is_finite() || delay_s < 0.0 {
        return Err(field(
            "model.delay_s",
            format!("{delay_s} s must be finite and >= 0"),
        ));
    }
    if delay_s > MAX_DELAY_S {
        return Err(field(
            "model.delay_s",
            format!(
                "{delay_s} s is a delay the sampling cannot hold: the harness's delay line holds \
                 {} steps of the {} Hz integration, {MAX_DELAY_S} s",
                crate::lti::MAX_DELAY_STEPS,
                crate::aircraft::DEFAULT_RATE_HZ
            ),
        ));
    }
    // Extreme but finite coefficients (a leading 1e-200, a constant term
    // of 1e200) put roots beyond anything the harness samples, and the
    // root finder's balancing beyond f64's range: refused from the
    // coefficients alone, before any root is computed.
    // (A pole beyond MAX_POLE_RAD_S but within this bound is refused below
    // from its computed value.)
    for (name, c, limit, what) in [
        ("model.den", den, MAX_ZERO_RAD_S, "pole"),
        ("model.num", num, MAX_ZERO_RAD_S, "zero"),
    ] {
        if let Some((k, r)) = fastest_root_bound(c).filter(|&(_, r)| r.is_nan() || r > limit) {
            return Err(field(
                name,
                format!(
                    "dynamics the sampling cannot hold: coefficients {} imply a {what} of at least \
                     {r:.3e} rad/s (from |c[{k}] / c[0]|, c[0] the highest power of s), beyond {limit} \
                     rad/s: the leading coefficient is negligible against the others, or the model is \
                     not in rad/s",
                    crate::report::fmt_coeffs(c)
                ),
            ));
        }
    }
    let tf = TransferFunction::from_descending(num, den, delay_s)
        .map_err(|e| whole(format!("not a transfer function: {e}")))?;
    if !tf.is_proper() {
        return Err(whole(format!(
            "improper: numerator degree {} exceeds denominator degree {} (a pitch-rate response \
             cannot lead the command at high frequency)",
            tf.num().degree(),
            tf.den().degree()
        )));
    }
    let poles = tf
        .poles()
        .map_err(|e| whole(format!("its poles cannot be computed: {e}")))?;
    let integrators = tf.den().zero_root_multiplicity();
    if integrators > 1 {
        return Err(whole(format!(
            "unstable beyond one integrator: {integrators} poles at s = 0 (the IMC filter takes out \
             exactly one)"
        )));
    }
    let scale = poles.iter().fold(1.0_f64, |a, p| a.max(p.norm()));
    if let Some(p) = poles
        .iter()
        .find(|p| p.norm() > 1e-12 * scale && p.re >= -1e-12 * scale)
    {
        return Err(whole(format!(
            "unstable beyond one integrator: a pole at {:.6} {:+.6}j (IMC needs every pole in the \
             open left half-plane, at most one at s = 0)",
            p.re, p.im
        )));
    }
    if let Some(p) = poles.iter().find(|p| p.norm() > MAX_POLE_RAD_S) {
        return Err(whole(format!(
            "dynamics the sampling cannot hold: a pole of {:.1} rad/s is beyond {MAX_POLE_RAD_S} \
             rad/s (|p| T = 0.5 at the {} Hz autopilot)",
            p.norm(),
            crate::autopilot::DEFAULT_RATE_HZ
        )));
    }
    let zeros = tf
        .zeros()
        .map_err(|e| whole(format!("its zeros cannot be computed: {e}")))?;
    let zscale = zeros.iter().fold(1.0_f64, |a, z| a.max(z.norm()));
    if let Some(z) = zeros.iter().find(|z| z.re.abs() <= 1e-12 * zscale) {
        return Err(whole(format!(
            "a zero on the imaginary axis ({:.6} {:+.6}j) that the design cannot handle: IMC's \
             G+ must be 1 at s = 0",
            z.re, z.im
        )));
    }
    if let Some(z) = zeros.iter().find(|z| z.re > 0.0 && z.im != 0.0) {
        return Err(whole(format!(
            "a right-half-plane zero the design cannot handle: the complex pair {:.4} {:+.4}j \
             (the paper's modelling folds sum 1/z of real zeros into a delay, eqs (5)-(9))",
            z.re, z.im
        )));
    }
    // Low-frequency gain: the DC gain, or the integrator's gain s G(s) at 0.
    let n0 = tf.num().coeff(0);
    let d_low = tf.den().coeff(integrators);
    let gain = n0 / d_low;
    if gain.is_nan() || gain <= 0.0 {
        return Err(whole(format!(
            "negative gain {gain}: the schemes take a positive command to give a positive pitch \
             rate at low frequency (their anti-windup relies on it); negate num (and the \
             command) to use this model"
        )));
    }
    let band_rad_s = match band {
        Some([lo, hi]) => {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                return Err(field(
                    "model.band_rad_s",
                    format!("[{lo}, {hi}] must be finite with 0 < low < high"),
                ));
            }
            (lo, hi)
        }
        None => default_band_rad_s(&poles),
    };
    if band_rad_s.0.is_nan() || band_rad_s.0 <= 0.0 {
        return Err(field(
            "model.band_rad_s",
            "the model has no pole to place a default band at: give band_rad_s".into(),
        ));
    }
    Ok(PitchRateModel {
        num_descending: num.to_vec(),
        den_descending: den.to_vec(),
        delay_s,
        band_rad_s,
        tf,
    })
}
