//! Least-squares fit of a low-order transfer function with a dead time to a
//! frequency response (model reduction over a band).
//!
//! # Formula
//! ```text
//! G(s; p) = (b_m s^m + ... + b_0) e^{-tau s} / (s^n + a_{n-1} s^{n-1} + ... + a_0)
//! e_k(p)  = G(j w_k; p) / H(j w_k)
//! r(p)    = [ 20 log10|e_k| / w_dB,  arg(e_k) (deg) / w_deg ]_k       (arg wrapped to +-180 deg)
//! p*      = argmin |r(p)|^2   subject to  0 <= tau <= tau_max,  every pole damped >= zeta_min
//! ```
//! ([`FitBounds`]; [`fit_frequency_response`] has `tau_max` infinite and
//! `zeta_min` 0: the denominator Hurwitz.)
//! Levenberg-Marquardt with Marquardt's diagonal scaling, the Jacobian by
//! central differences, the delay projected onto `tau >= 0`; a step that
//! makes the denominator unstable or raises the cost is refused and the
//! damping raised. The structure (degrees) and the starting point are the
//! caller's: the fit moves the coefficients from there.
//!
//! Ref: K. Levenberg, Q. Appl. Math. 2, 1944; D. W. Marquardt, J. SIAM 11(2),
//! 1963 (the scaled damping `A + lambda diag(A)`); J. Nocedal and
//! S. J. Wright, *Numerical Optimization*, 2nd ed., 2006, sec. 10.3.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{LtiError, Polynomial, TransferFunction};

/// How the two parts of each residual are weighed: a magnitude error of
/// `mag_db` counts as much as a phase error of `phase_deg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitWeights {
    /// Magnitude scale, dB.
    pub mag_db: f64,
    /// Phase scale, deg.
    pub phase_deg: f64,
}

/// The bounds of [`fit_frequency_response_within`] (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitBounds {
    /// Largest delay, s.
    pub max_delay_s: f64,
    /// Smallest damping ratio of any pole (`-re / |p|`; a real stable pole
    /// has 1).
    pub min_damping: f64,
}

impl FitBounds {
    /// No bound beyond a non-negative delay and a Hurwitz denominator.
    pub const NONE: Self = Self {
        max_delay_s: f64::INFINITY,
        min_damping: 0.0,
    };
}

/// The result of [`fit_frequency_response`].
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyFit {
    /// The fitted model (monic denominator, its delay).
    pub model: TransferFunction,
    /// `|r|^2` at the start.
    pub initial_cost: f64,
    /// `|r|^2` at the end.
    pub cost: f64,
    /// Accepted steps.
    pub iterations: usize,
}

/// Iteration limit of [`fit_frequency_response`].
const MAX_ITERATIONS: usize = 200;

/// Fits the structure of `initial` (its numerator degree, its denominator
/// degree, a delay when `fit_delay`, else `initial`'s delay kept) to the
/// response samples `target[k]` at `omega_rad_s[k]` (module docs).
///
/// # Errors
/// [`LtiError::InvalidArgument`] for mismatched or empty samples, a
/// non-positive or non-finite frequency or weight, a zero or non-finite
/// sample, or an `initial` whose denominator is not Hurwitz.
pub fn fit_frequency_response(
    omega_rad_s: &[f64],
    target: &[Complex64],
    initial: &TransferFunction,
    fit_delay: bool,
    weights: FitWeights,
) -> Result<FrequencyFit, LtiError> {
    fit_frequency_response_within(
        omega_rad_s,
        target,
        initial,
        fit_delay,
        weights,
        FitBounds::NONE,
    )
}

/// [`fit_frequency_response`] inside `bounds` (module docs): a step that
/// leaves them is refused (the delay is projected onto its interval).
///
/// # Errors
/// As [`fit_frequency_response`]; an `initial` outside `bounds`.
pub fn fit_frequency_response_within(
    omega_rad_s: &[f64],
    target: &[Complex64],
    initial: &TransferFunction,
    fit_delay: bool,
    weights: FitWeights,
    bounds: FitBounds,
) -> Result<FrequencyFit, LtiError> {
    let bad = |what: &'static str, value: f64, expected: &'static str| {
        Err(LtiError::InvalidArgument {
            what,
            value,
            expected,
        })
    };
    if omega_rad_s.is_empty() || omega_rad_s.len() != target.len() {
        return bad(
            "fit: number of frequencies",
            omega_rad_s.len() as f64,
            "at least one, as many as the samples",
        );
    }
    if let Some(w) = omega_rad_s.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        return bad("fit: omega_rad_s", *w, "finite and > 0");
    }
    if let Some(h) = target
        .iter()
        .find(|h| !(h.re.is_finite() && h.im.is_finite()) || h.norm() == 0.0)
    {
        return bad("fit: response sample", h.norm(), "finite and non-zero");
    }
    for (what, w) in [
        ("fit: weights.mag_db", weights.mag_db),
        ("fit: weights.phase_deg", weights.phase_deg),
    ] {
        if !(w.is_finite() && w > 0.0) {
            return bad(what, w, "finite and > 0");
        }
    }
    let lead = initial.den().leading_coeff();
    let num0: Vec<f64> = initial.num().coeffs().iter().map(|c| c / lead).collect();
    let den0: Vec<f64> = initial.den().coeffs().iter().map(|c| c / lead).collect();
    let nn = num0.len();
    let nd = den0.len() - 1;
    let mut p: Vec<f64> = num0.iter().chain(&den0[..nd]).copied().collect();
    if fit_delay {
        p.push(initial.delay_s());
    }
    let fixed_delay = initial.delay_s();
    let build = |p: &[f64]| -> Result<TransferFunction, LtiError> {
        let mut den = p[nn..nn + nd].to_vec();
        den.push(1.0);
        let delay = if fit_delay { p[nn + nd] } else { fixed_delay };
        TransferFunction::new(Polynomial::new(&p[..nn])?, Polynomial::new(&den)?, delay)
    };
    let hurwitz = |g: &TransferFunction| -> bool {
        g.den().roots().is_ok_and(|r| {
            r.iter()
                .all(|z| z.re < 0.0 && z.re.is_finite() && -z.re >= bounds.min_damping * z.norm())
        })
    };
    let residuals = |g: &TransferFunction| -> Vec<f64> {
        let mut r = Vec::with_capacity(2 * omega_rad_s.len());
        for (&w, h) in omega_rad_s.iter().zip(target) {
            let e = g.eval(Complex64::new(0.0, w)) / h;
            r.push(20.0 * e.norm().log10() / weights.mag_db);
            r.push(e.arg().to_degrees() / weights.phase_deg);
        }
        r
    };
    let cost_of = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();

    let g0 = build(&p)?;
    if !hurwitz(&g0) {
        return bad(
            "fit: initial model",
            f64::NAN,
            "a denominator with every root in the open left half-plane, damped at least as the bounds ask",
        );
    }
    let mut r = residuals(&g0);
    let initial_cost = cost_of(&r);
    let mut cost = initial_cost;
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let np = p.len();
    let m = r.len();
    let scale: f64 = p.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
    for _ in 0..MAX_ITERATIONS {
        // Jacobian by central differences.
        let mut jac = DMatrix::<f64>::zeros(m, np);
        for k in 0..np {
            let typical = if fit_delay && k == np - 1 {
                1e-3
            } else {
                1e-3 * scale.max(1e-12)
            };
            let h = 1e-6 * p[k].abs().max(typical);
            let mut pp = p.clone();
            let mut pm = p.clone();
            pp[k] += h;
            pm[k] -= h;
            // One-sided at the delay's bound (a negative delay is no model).
            let delay_at_bound = fit_delay && k == np - 1 && pm[k] < 0.0;
            if delay_at_bound {
                pm[k] = p[k];
            }
            if fit_delay && k == np - 1 && pp[k] > bounds.max_delay_s {
                pp[k] = p[k];
            }
            let rp = residuals(&build(&pp)?);
            let rm = residuals(&build(&pm)?);
            let dp = pp[k] - pm[k];
            for i in 0..m {
                jac[(i, k)] = (rp[i] - rm[i]) / dp;
            }
        }
        let rv = DVector::from_vec(r.clone());
        let a = jac.transpose() * &jac;
        let g = jac.transpose() * rv;
        let dmax = (0..np).fold(0.0_f64, |x, i| x.max(a[(i, i)]));
        let mut accepted = false;
        while lambda < 1e12 {
            let mut ad = a.clone();
            for i in 0..np {
                ad[(i, i)] += lambda * a[(i, i)].max(1e-12 * dmax);
            }
            let Some(step) = ad.lu().solve(&(-&g)) else {
                lambda *= 4.0;
                continue;
            };
            let mut pn: Vec<f64> = p.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
            if fit_delay {
                pn[np - 1] = pn[np - 1].clamp(0.0, bounds.max_delay_s);
            }
            let gn = build(&pn)?;
            if hurwitz(&gn) {
                let rn = residuals(&gn);
                let cn = cost_of(&rn);
                if cn.is_finite() && cn < cost {
                    let gain = cost - cn;
                    p = pn;
                    r = rn;
                    cost = cn;
                    lambda = (lambda / 3.0).max(1e-12);
                    iterations += 1;
                    accepted = gain > 1e-14 * cost.max(1e-300);
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !accepted {
            break;
        }
    }
    Ok(FrequencyFit {
        model: build(&p)?,
        initial_cost,
        cost,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::logspace;

    #[test]
    fn recovers_an_exact_second_order_model_with_its_delay() {
        // The samples come from a model of the fitted structure: the fit
        // must land on it (to the solver's tolerance) from a start 30 % off.
        let truth =
            TransferFunction::from_descending(&[-12.0, -20.0], &[1.0, 4.0, 25.0], 0.04).unwrap();
        let w = logspace(0.5, 10.0, 30).unwrap();
        let h: Vec<Complex64> = w
            .iter()
            .map(|&w| truth.eval(Complex64::new(0.0, w)))
            .collect();
        let start =
            TransferFunction::from_descending(&[-9.0, -26.0], &[1.0, 5.0, 20.0], 0.0).unwrap();
        let weights = FitWeights {
            mag_db: 1.0,
            phase_deg: 5.0,
        };
        let fit = fit_frequency_response(&w, &h, &start, true, weights).unwrap();
        let want = [-12.0, -20.0];
        for (got, want) in fit.model.num().coeffs_descending().iter().zip(want) {
            assert!((got - want).abs() < 1e-6 * want.abs(), "{:?}", fit.model);
        }
        let want = [1.0, 4.0, 25.0];
        for (got, want) in fit.model.den().coeffs_descending().iter().zip(want) {
            assert!((got - want).abs() < 1e-6 * want, "{:?}", fit.model);
        }
        assert!((fit.model.delay_s() - 0.04).abs() < 1e-8, "{:?}", fit.model);
        assert!(fit.cost < 1e-12 && fit.initial_cost > 1.0, "{fit:?}");
    }

    #[test]
    fn the_bounds_hold_the_delay_and_the_damping() {
        // The truth has 0.3 s of delay and a pair damped 0.1; from a start
        // near it the free fit recovers it, the bounded one (0.2 s, 0.3)
        // stops at both bounds.
        let truth = TransferFunction::from_descending(&[2.0, 8.0], &[1.0, 0.8, 16.0], 0.3).unwrap();
        let w = logspace(0.5, 10.0, 40).unwrap();
        let h: Vec<Complex64> = w
            .iter()
            .map(|&w| truth.eval(Complex64::new(0.0, w)))
            .collect();
        let start =
            TransferFunction::from_descending(&[2.0, 8.0], &[1.0, 3.2, 16.0], 0.15).unwrap();
        let weights = FitWeights {
            mag_db: 1.0,
            phase_deg: 5.0,
        };
        let free = fit_frequency_response(&w, &h, &start, true, weights).unwrap();
        assert!(
            (free.model.delay_s() - 0.3).abs() < 1e-6,
            "{:?}",
            free.model
        );
        let bounds = FitBounds {
            max_delay_s: 0.2,
            min_damping: 0.3,
        };
        let fit = fit_frequency_response_within(&w, &h, &start, true, weights, bounds).unwrap();
        assert!(fit.model.delay_s() <= 0.2, "{:?}", fit.model);
        let damping = |g: &TransferFunction| {
            g.poles()
                .unwrap()
                .iter()
                .map(|p| -p.re / p.norm())
                .fold(f64::INFINITY, f64::min)
        };
        assert!(damping(&free.model) < 0.11, "{:?}", free.model);
        assert!(damping(&fit.model) >= 0.3, "{:?}", fit.model);
        assert!(fit.cost > free.cost, "{fit:?}");
    }

    #[test]
    fn the_delay_stays_non_negative_and_bad_input_is_refused() {
        // A lead (negative delay) cannot be fitted: the delay stops at 0.
        let lead = TransferFunction::from_descending(&[10.0], &[1.0, 2.0, 10.0], 0.0).unwrap();
        let w = logspace(0.5, 10.0, 20).unwrap();
        let h: Vec<Complex64> = w
            .iter()
            .map(|&w| {
                let s = Complex64::new(0.0, w);
                lead.eval(s) * (s * 0.05).exp()
            })
            .collect();
        let weights = FitWeights {
            mag_db: 1.0,
            phase_deg: 5.0,
        };
        let fit = fit_frequency_response(&w, &h, &lead, true, weights).unwrap();
        assert!(fit.model.delay_s() >= 0.0);
        assert!(fit.cost <= fit.initial_cost);
        assert!(fit_frequency_response(&w, &h[..3], &lead, true, weights).is_err());
        let unstable = TransferFunction::from_descending(&[1.0], &[1.0, -1.0, 4.0], 0.0).unwrap();
        assert!(fit_frequency_response(&w, &h, &unstable, true, weights).is_err());
        let zero = vec![Complex64::new(0.0, 0.0); w.len()];
        assert!(fit_frequency_response(&w, &zero, &lead, true, weights).is_err());
    }
}
