//! Internal Model Control synthesis: the factorisation `G = G+ G-`, the IMC
//! filter, the equivalent classical feedback controller of eq. (13), the SIMC
//! PI rule of eqs (16)-(17) and the 2-DoF pre-filter / feedforward pair.
//!
//! Ref: [Paper, sec. 4.1 and eqs (11)-(13), (16)-(19)]; Morari & Zafiriou
//! (1989), ch. 4; Skogestad (2003) for SIMC.

use num_complex::Complex64;
use serde::Serialize;

use super::error::LtiContext;
use super::DesignError;
use crate::lti::{taylor_delay, Polynomial, TransferFunction};

/// Tolerance of the common-root cancellation in the lowest-order reduction
/// (relative distance of a zero and a pole, see
/// [`Polynomial::cancel_common_roots`]). The structural cancellations of
/// eq. (13) are exact in the formula below; this only removes pole-zero
/// pairs of the plant that coincide to rounding error.
pub const CANCEL_TOL: f64 = 1e-7;

/// The IMC factorisation `G = G+ G-` of eq. (11).
///
/// `G+` holds the non-invertible part: every right-half-plane (and
/// imaginary-axis) zero as a factor `(1 - s/z)` and the whole dead time, and
/// is normalised to `G+(0) = 1`. `G-` is the rest (gain, integrators, stable
/// zeros, all poles), so `G-^{-1}` is stable.
#[derive(Debug, Clone, PartialEq)]
pub struct Factorization {
    /// `G+` with its exact dead time: `prod(1 - s/z) e^{-theta s}`.
    pub plus: TransferFunction,
    /// `G-`, delay free.
    pub minus: TransferFunction,
}

impl Factorization {
    /// The rational `G+` used by eq. (13): the dead time replaced by its
    /// first-order Taylor expansion `(1 - theta s)` ([Paper, sec. 5.1]:
    /// "time delays in (13) are approximated by a first-order Taylor
    /// expansion").
    ///
    /// # Errors
    /// Toolbox errors (none for a valid factorisation).
    pub fn plus_rational(&self) -> Result<TransferFunction, DesignError> {
        let t = taylor_delay(self.plus.delay_s()).ctx("Taylor expansion of G+")?;
        Ok(self.plus.rational_part().series(&t))
    }
}

/// Factorises `g` into `G+ G-` (eq. (11)).
///
/// # Errors
/// [`DesignError::BadModel`] for a zero at the origin (it cannot be put in a
/// `G+` with `G+(0) = 1`) or a zero plant; toolbox errors from the root finder.
///
/// # Examples
/// ```
/// use imcpitch::design::imc::factorize;
/// use imcpitch::lti::TransferFunction;
/// // Ref: [Paper, eq. (1)]
/// let qd = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632).unwrap();
/// let f = factorize(&qd).unwrap();
/// approx::assert_relative_eq!(f.plus.num().coeff(1), -106.2 / 677.0, max_relative = 1e-12);
/// approx::assert_relative_eq!(f.minus.dc_gain(), 677.0 / 416.7, max_relative = 1e-12);
/// ```
pub fn factorize(g: &TransferFunction) -> Result<Factorization, DesignError> {
    if g.num().is_zero() {
        return Err(DesignError::BadModel {
            what: "IMC factorisation",
            reason: "the plant numerator is zero".into(),
        });
    }
    let zeros = g
        .num()
        .roots()
        .ctx("zeros of the plant (IMC factorisation)")?;
    let scale = zeros.iter().fold(1.0_f64, |a, z| a.max(z.norm()));
    let (rhp, lhp): (Vec<Complex64>, Vec<Complex64>) =
        zeros.into_iter().partition(|z| z.re >= -1e-12 * scale);
    if let Some(z) = rhp.iter().find(|z| z.norm() <= 1e-12 * scale) {
        return Err(DesignError::BadModel {
            what: "IMC factorisation",
            reason: format!(
                "zero at the origin ({} + {}j): G+ cannot be normalised to G+(0) = 1",
                z.re, z.im
            ),
        });
    }
    // prod(s - z) for the RHP zeros, then normalised to value 1 at s = 0.
    let p_plus = Polynomial::from_roots(&rhp, 1.0).ctx("G+ numerator")?;
    let p0 = p_plus.coeff(0);
    let p_plus = p_plus.scale(1.0 / p0);
    // G- numerator: the remaining zeros with the leading coefficient that
    // makes num = p_plus * num_minus.
    let lead = g.num().leading_coeff() / p_plus.leading_coeff();
    let n_minus = Polynomial::from_roots(&lhp, lead).ctx("G- numerator")?;
    let plus = TransferFunction::new(p_plus, Polynomial::one(), g.delay_s()).ctx("G+")?;
    let minus = TransferFunction::new(n_minus, g.den().clone(), 0.0).ctx("G-")?;
    Ok(Factorization { plus, minus })
}

/// The IMC filter `F(s) = 1/(tau_f s + 1)^n` ([Paper, sec. 5.1, eq. (20)]).
///
/// # Errors
/// [`DesignError::InvalidParameter`] for `tau_f_s <= 0`, non-finite, or `n == 0`.
pub fn imc_filter(tau_f_s: f64, n: u32) -> Result<TransferFunction, DesignError> {
    if !(tau_f_s.is_finite() && tau_f_s > 0.0) {
        return Err(DesignError::InvalidParameter {
            what: "IMC filter time constant tau_f_s",
            value: tau_f_s,
            expected: "a finite value > 0 s",
        });
    }
    if n == 0 || n > 8 {
        return Err(DesignError::InvalidParameter {
            what: "IMC filter order n",
            value: f64::from(n),
            expected: "1..=8",
        });
    }
    let d = Polynomial::new(&[1.0, tau_f_s]).ctx("IMC filter")?.powi(n);
    TransferFunction::new(Polynomial::one(), d, 0.0).ctx("IMC filter")
}

/// The smallest filter order that makes `Q = G-^{-1} F` proper: the relative
/// degree of `G-` (at least 1, so that `Q` rolls off or is biproper).
pub fn properness_order(minus: &TransferFunction) -> u32 {
    minus.relative_degree().max(1) as u32
}

/// An IMC design: the factorisation, the filter, `Q` and the equivalent
/// classical feedback controller `K_f`.
#[derive(Debug, Clone, PartialEq)]
pub struct ImcDesign {
    /// The design model `G` (rational or with dead time).
    pub plant: TransferFunction,
    /// `G = G+ G-`.
    pub factorization: Factorization,
    /// `F = 1/(tau_f s + 1)^n`.
    pub filter: TransferFunction,
    /// Filter time constant, s.
    pub tau_f_s: f64,
    /// Filter order.
    pub order: u32,
    /// `Q = G-^{-1} F` (eq. (12)).
    pub q: TransferFunction,
    /// `K_f = Q (1 - G Q)^{-1}`, reduced to lowest order (eq. (13)).
    pub controller: TransferFunction,
}

/// Designs the IMC controller of eq. (13) for `plant`.
///
/// # Formula
/// ```text
/// Q   = G-^{-1} F,                F = 1/(tau_f s + 1)^n
/// K_f = Q / (1 - G+ F)            (G+ with e^{-theta s} -> 1 - theta s)
///     = D- / (N- (D_F - N+))      G- = N-/D-, G+ = N+, F = 1/D_F
/// ```
/// `D_F - N+` vanishes at `s = 0` (both are 1 there), so one factor `s` is
/// taken out exactly: integral action when `G-` has no integrator, and the
/// exact cancellation of the plant integrator when it has one. Remaining
/// common pole-zero pairs are cancelled with [`CANCEL_TOL`].
///
/// `order = None` takes the smallest order giving a proper `Q`
/// ([`properness_order`]).
///
/// # Errors
/// [`DesignError::InvalidParameter`] for a bad `tau_f_s` or order;
/// [`DesignError::NotProper`] when `order` is too small for a proper `Q`;
/// [`DesignError::BadModel`] from [`factorize`], or for a plant that is not
/// stable (a pole with `Re >= 0` other than one integrator: the IMC
/// structure would not be internally stable).
///
/// # Examples
/// ```
/// use imcpitch::design::imc::imc_controller;
/// use imcpitch::design::models::{identified_qd, model_version, ModelVersion};
/// // Ref: [Paper, eq. (6)] Q_ds2 and eq. (21): K = 0.932 (1 + 0.033 s + 0.0024 s^2) / (s (1 + 0.073 s))
/// let g = model_version(&identified_qd().unwrap(), ModelVersion::Qds2).unwrap();
/// let d = imc_controller(&g, 0.22, None).unwrap();
/// let k = d.controller.time_constant_factors().unwrap();
/// assert_eq!(k.integrators, 1);
/// approx::assert_relative_eq!(k.gain, 0.932, epsilon = 5e-4);
/// ```
pub fn imc_controller(
    plant: &TransferFunction,
    tau_f_s: f64,
    order: Option<u32>,
) -> Result<ImcDesign, DesignError> {
    check_imc_plant(plant)?;
    let factorization = factorize(plant)?;
    let need = properness_order(&factorization.minus);
    let n = order.unwrap_or(need);
    if n < need {
        return Err(DesignError::NotProper {
            what: format!(
                "IMC Q = G-^{{-1}} F with filter order {n} (G- has relative degree {need})"
            ),
            num_degree: factorization.minus.den().degree(),
            den_degree: factorization.minus.num().degree() + n as usize,
        });
    }
    let filter = imc_filter(tau_f_s, n)?;
    let minus_inv = factorization.minus.inverse().ctx("G-^{-1}")?;
    let q = minus_inv.series(&filter);
    let plus_r = factorization.plus_rational()?;
    // N+ of the rational G+ (its denominator is 1).
    let n_plus = plus_r.num().scale(1.0 / plus_r.den().coeff(0));
    let d_f = filter.den().scale(1.0 / filter.num().coeff(0));
    let m = &d_f - &n_plus;
    // m(0) = 0 exactly in exact arithmetic; drop the constant term and divide by s.
    let m_over_s = Polynomial::new(&m.coeffs()[1..]).ctx("D_F - N+ divided by s")?;
    if m_over_s.is_zero() {
        return Err(DesignError::BadModel {
            what: "IMC controller",
            reason: "1 - G+ F is identically zero".into(),
        });
    }
    // D_F - N+ = s * m_over_s with the constant term exactly zero.
    let m_exact = &Polynomial::x() * &m_over_s;
    let num = factorization.minus.den().clone();
    let den = factorization.minus.num() * &m_exact;
    let k = cancel_origin(&TransferFunction::new(num, den, 0.0).ctx("IMC controller")?)?;
    let k = k.minreal(CANCEL_TOL).ctx("IMC controller reduction")?;
    let controller = k.normalized_time_constant();
    Ok(ImcDesign {
        plant: plant.clone(),
        factorization,
        filter,
        tau_f_s,
        order: n,
        q,
        controller,
    })
}

/// The IMC structure is internally stable only for a stable plant
/// (Morari & Zafiriou 1989, sec. 4.2): every pole in the open left half
/// plane, except at most one integrator, which eq. (13) handles through the
/// exact factor `s` of `D_F - N+` (a second one would need a filter with a
/// double zero of `1 - G+ F` at the origin, which `1/(tau_f s + 1)^n` is not).
fn check_imc_plant(plant: &TransferFunction) -> Result<(), DesignError> {
    let integrators = plant.den().zero_root_multiplicity();
    if integrators > 1 {
        return Err(DesignError::BadModel {
            what: "IMC controller",
            reason: format!(
                "the plant has {integrators} poles at s = 0; the IMC filter 1/(tau_f s + 1)^n \
                 handles at most one integrator"
            ),
        });
    }
    let poles = plant
        .poles()
        .ctx("poles of the plant (IMC stability check)")?;
    let scale = poles.iter().fold(1.0_f64, |a, p| a.max(p.norm()));
    // Exact zeros of the denominator are the integrator counted above; any
    // other pole with Re >= -1e-12 |p|max (round-off) is unstable or marginal.
    if let Some(p) = poles
        .iter()
        .find(|p| p.norm() > 0.0 && p.re >= -1e-12 * scale)
    {
        return Err(DesignError::BadModel {
            what: "IMC controller",
            reason: format!(
                "the plant has a pole at {} + {}j (not in the open left half plane): \
                 IMC needs a stable plant (at most one integrator)",
                p.re, p.im
            ),
        });
    }
    Ok(())
}

/// Cancels common factors `s` of numerator and denominator exactly (shift of
/// the coefficient vectors), so that an integrator of the plant cancelled by
/// the controller leaves no near-zero root behind.
///
/// # Errors
/// Toolbox errors (none for valid polynomials).
pub fn cancel_origin(g: &TransferFunction) -> Result<TransferFunction, DesignError> {
    let k = g
        .num()
        .zero_root_multiplicity()
        .min(g.den().zero_root_multiplicity());
    if k == 0 {
        return Ok(g.clone());
    }
    let n = Polynomial::new(&g.num().coeffs()[k..]).ctx("cancel s")?;
    let d = Polynomial::new(&g.den().coeffs()[k..]).ctx("cancel s")?;
    TransferFunction::new(n, d, g.delay_s()).ctx("cancel s")
}

/// A PI controller `K_c (1 + 1/(tau_i s))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PiGains {
    /// Proportional gain `K_c`.
    pub kc: f64,
    /// Integral time `tau_I`, s.
    pub tau_i_s: f64,
}

impl PiGains {
    /// The PI as a transfer function `K_c (tau_I s + 1)/(tau_I s)`.
    ///
    /// # Errors
    /// Toolbox errors (none for finite gains).
    pub fn to_tf(&self) -> Result<TransferFunction, DesignError> {
        TransferFunction::from_ascending(
            &[self.kc, self.kc * self.tau_i_s],
            &[0.0, self.tau_i_s],
            0.0,
        )
        .ctx("PI controller")
    }
}

/// The SIMC/IMC PI rule for an integrating process with delay
/// `k e^{-theta s}/s`, eqs (16)-(17).
///
/// # Formula
/// ```text
/// K_c = 1/(k (tau_c + theta)),    tau_I = 4 (tau_c + theta)
/// ```
///
/// # Errors
/// [`DesignError::InvalidParameter`] for a non-finite or zero `k`, a negative
/// `theta_s` or a `tau_c_s <= 0`.
///
/// # Examples
/// ```
/// use imcpitch::design::imc::simc_pi_integrating;
/// // Ref: [Paper, eq. (16)] with k1' = 1.6247, theta1' = 0.27, tau_c = 0.27
/// let pi = simc_pi_integrating(1.6247, 0.27, 0.27).unwrap();
/// approx::assert_relative_eq!(pi.kc, 1.0 / (1.6247 * 0.54), max_relative = 1e-12);
/// approx::assert_relative_eq!(pi.tau_i_s, 2.16, max_relative = 1e-12);
/// ```
pub fn simc_pi_integrating(k: f64, theta_s: f64, tau_c_s: f64) -> Result<PiGains, DesignError> {
    if !k.is_finite() || k == 0.0 {
        return Err(DesignError::InvalidParameter {
            what: "SIMC process gain k",
            value: k,
            expected: "a finite non-zero value",
        });
    }
    if !(theta_s.is_finite() && theta_s >= 0.0) {
        return Err(DesignError::InvalidParameter {
            what: "SIMC effective delay theta_s",
            value: theta_s,
            expected: "a finite value >= 0 s",
        });
    }
    if !(tau_c_s.is_finite() && tau_c_s > 0.0) {
        return Err(DesignError::InvalidParameter {
            what: "SIMC closed-loop time constant tau_c_s",
            value: tau_c_s,
            expected: "a finite value > 0 s",
        });
    }
    let t = tau_c_s + theta_s;
    Ok(PiGains {
        kc: 1.0 / (k * t),
        tau_i_s: 4.0 * t,
    })
}

/// The 2-DoF reference pre-filter and feedforward of [Paper, sec. 4.1].
#[derive(Debug, Clone, PartialEq)]
pub struct TwoDof {
    /// `K_pf,r = G+ F_r` (rational `G+`, delay by first-order Taylor).
    pub prefilter: TransferFunction,
    /// `K_ff,r = G-^{-1} F_r`.
    pub feedforward: TransferFunction,
}

/// `K_pf,r = G+ F_r` and `K_ff,r = G-^{-1} F_r` (sec. 4.1, eqs (19), (22),
/// (23), (25)). With these, `S'_ff,r = K_pf,r - G K_ff,r = 0` on the model,
/// so feedback and feedforward are designed independently.
///
/// # Errors
/// [`DesignError::NotProper`] when `F_r` does not make both blocks proper.
pub fn two_dof(
    factorization: &Factorization,
    f_r: &TransferFunction,
) -> Result<TwoDof, DesignError> {
    let prefilter = factorization.plus_rational()?.series(f_r);
    let feedforward = factorization
        .minus
        .inverse()
        .ctx("G-^{-1} (feedforward)")?
        .series(f_r);
    for (what, b) in [
        ("K_pf,r = G+ F_r", &prefilter),
        ("K_ff,r = G-^{-1} F_r", &feedforward),
    ] {
        if !b.is_proper() {
            return Err(DesignError::NotProper {
                what: what.to_string(),
                num_degree: b.num().degree(),
                den_degree: b.den().degree(),
            });
        }
    }
    Ok(TwoDof {
        prefilter: cancel_origin(&prefilter)?.normalized_time_constant(),
        feedforward: cancel_origin(&feedforward)?.normalized_time_constant(),
    })
}
