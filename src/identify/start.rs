//! The starting point of the output-error fit: a frequency-domain fit of
//! the spectral estimate over the excited band.
//!
//! # Formula
//! ```text
//! H~(w) = H(w) e^{jw tau}          (the estimate with a trial delay taken out)
//! a1 (jw H~) + a0 H~ - b1 (jw) - b0 = w^2 H~                    linear in (a1, a0, b1, b0)
//! rows weighted by c(w) / |D_prev(jw)|,  c = sqrt(gamma^2 / (1 - gamma^2))       (Levy 1959, iterated
//!                                                                               by Sanathanan and Koerner 1963)
//! tau: the trial on a 2 ms grid whose stable fit has the least  sum c^2 |G/H~ - 1|^2
//! then crate::lti::fit_frequency_response (dB and degree errors, the delay free) from that fit
//! ```
//!
//! Ref: E. C. Levy, "Complex-curve fitting", *IRE Trans. Autom. Control*
//! 4(1), 1959; C. K. Sanathanan and J. Koerner, "Transfer function
//! synthesis as a ratio of two complex polynomials", *IEEE Trans. Autom.
//! Control* 8(1), 1963; R. Pintelon and J. Schoukens, *System
//! Identification: A Frequency Domain Approach*, 2nd ed., 2012, ch. 9.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::oe::Structure;
use super::IdentifyError;
use crate::lti::{fit_frequency_response, FitWeights, TransferFunction};

/// Step of the starting fit's delay grid, s.
pub const START_DELAY_STEP_S: f64 = 2e-3;
/// Sanathanan-Koerner iterations per trial delay.
const SK_ITERATIONS: usize = 5;

/// The starting model: `(a1, a0, tau)` and the numerator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StartingPoint {
    /// Denominator `s` coefficient.
    pub a1: f64,
    /// Denominator constant.
    pub a0: f64,
    /// Numerator `s` coefficient.
    pub b1: f64,
    /// Numerator constant.
    pub b0: f64,
    /// Delay, s.
    pub delay_s: f64,
    /// Whether it came from the fit (else the fallback at the response's
    /// peak, damping 0.5).
    pub fitted: bool,
}

fn levy(
    w: &[f64],
    h: &[Complex64],
    c: &[f64],
    tau: f64,
    structure: Structure,
) -> Option<(f64, f64, f64, f64, f64)> {
    let with_zero = structure == Structure::Zero;
    let m = if with_zero { 4 } else { 3 };
    let wc = (w[0] * w[w.len() - 1]).sqrt();
    let den = |s: Complex64| (s + wc) * (s + wc);
    let mut best = None;
    let mut prev: Option<(f64, f64)> = None;
    for _ in 0..SK_ITERATIONS {
        let mut a = DMatrix::<f64>::zeros(2 * w.len(), m);
        let mut b = DVector::<f64>::zeros(2 * w.len());
        for (i, (&wi, hi)) in w.iter().zip(h).enumerate() {
            let s = Complex64::new(0.0, wi);
            let ht = hi * Complex64::from_polar(1.0, wi * tau);
            let dp = match prev {
                Some((a1, a0)) => s * s + s * a1 + a0,
                None => den(s),
            };
            let scale = c[i] / dp.norm().max(1e-300);
            let cols = if with_zero {
                vec![s * ht, ht, -s, Complex64::new(-1.0, 0.0)]
            } else {
                vec![s * ht, ht, Complex64::new(-1.0, 0.0)]
            };
            let rhs = ht * wi * wi;
            for (j, v) in cols.iter().enumerate() {
                a[(2 * i, j)] = v.re * scale;
                a[(2 * i + 1, j)] = v.im * scale;
            }
            b[2 * i] = rhs.re * scale;
            b[2 * i + 1] = rhs.im * scale;
        }
        // Least squares by QR (nalgebra 0.33's SVD solve can lose accuracy).
        let b = DMatrix::from_column_slice(b.len(), 1, b.as_slice());
        let x = crate::lti::linalg::least_squares(&a, &b, 1e-12)?;
        let (a1, a0) = (x[0], x[1]);
        let (b1, b0) = if with_zero { (x[2], x[3]) } else { (0.0, x[2]) };
        prev = Some((a1, a0));
        best = Some((a1, a0, b1, b0));
    }
    let (a1, a0, b1, b0) = best?;
    if !(a1 > 0.0 && a0 > 0.0 && [a1, a0, b1, b0].iter().all(|v| v.is_finite())) {
        return None;
    }
    let mut err = 0.0;
    for (i, (&wi, hi)) in w.iter().zip(h).enumerate() {
        let s = Complex64::new(0.0, wi);
        let g = (s * b1 + b0) / (s * s + s * a1 + a0) * Complex64::from_polar(1.0, -wi * tau);
        err += c[i] * c[i] * (g / hi - 1.0).norm_sqr();
    }
    Some((a1, a0, b1, b0, err))
}

/// The starting point for `structure` from the continuous estimate `h`
/// at `omega_rad_s` with coherences `coherence` (module docs).
///
/// # Errors
/// [`IdentifyError::Invalid`] for fewer than 3 points.
pub fn starting_point(
    omega_rad_s: &[f64],
    h: &[Complex64],
    coherence: &[f64],
    structure: Structure,
    max_delay_s: f64,
) -> Result<StartingPoint, IdentifyError> {
    if omega_rad_s.len() < 3 || omega_rad_s.len() != h.len() || h.len() != coherence.len() {
        return Err(IdentifyError::invalid(
            "starting fit",
            format!(
                "{} frequencies (need >= 3 with their estimates)",
                omega_rad_s.len()
            ),
        ));
    }
    let c: Vec<f64> = coherence
        .iter()
        .map(|g| (g.min(0.999) / (1.0 - g.min(0.999))).sqrt())
        .collect();
    let steps = (max_delay_s / START_DELAY_STEP_S).floor() as usize;
    let mut best: Option<(f64, f64, f64, f64, f64, f64)> = None;
    for i in 0..=steps {
        let tau = i as f64 * START_DELAY_STEP_S;
        if let Some((a1, a0, b1, b0, e)) = levy(omega_rad_s, h, &c, tau, structure) {
            if best.is_none_or(|b| e < b.4) {
                best = Some((a1, a0, b1, b0, e, tau));
            }
        }
    }
    let Some((a1, a0, b1, b0, _, tau)) = best else {
        // No stable fit: the response's peak as the natural frequency.
        let k = (0..h.len())
            .max_by(|&i, &j| h[i].norm().total_cmp(&h[j].norm()))
            .unwrap_or(0);
        let wn = omega_rad_s[k];
        let g0 = h[0].norm();
        return Ok(StartingPoint {
            a1: wn,
            a0: wn * wn,
            b1: 0.0,
            b0: g0 * wn * wn,
            delay_s: 0.0,
            fitted: false,
        });
    };
    // Refined on the dB and degree errors with the delay free.
    let num = if structure == Structure::Zero {
        vec![b1, b0]
    } else {
        vec![b0]
    };
    let refined = TransferFunction::from_descending(&num, &[1.0, a1, a0], tau)
        .ok()
        .and_then(|g| {
            fit_frequency_response(
                omega_rad_s,
                h,
                &g,
                true,
                FitWeights {
                    mag_db: 1.0,
                    phase_deg: 5.0,
                },
            )
            .ok()
        })
        .map(|f| f.model)
        .filter(|g| g.delay_s() <= max_delay_s);
    if let Some(g) = refined {
        let lead = g.den().leading_coeff();
        let d = g.den().coeffs_descending();
        let n = g.num().coeffs_descending();
        let (ra1, ra0) = (d[1] / lead, d[2] / lead);
        if ra1 > 0.0 && ra0 > 0.0 {
            let (rb1, rb0) = if n.len() == 2 {
                (n[0] / lead, n[1] / lead)
            } else {
                (0.0, n[0] / lead)
            };
            return Ok(StartingPoint {
                a1: ra1,
                a0: ra0,
                b1: rb1,
                b0: rb0,
                delay_s: g.delay_s(),
                fitted: true,
            });
        }
    }
    Ok(StartingPoint {
        a1,
        a0,
        b1,
        b0,
        delay_s: tau,
        fitted: true,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::logspace;

    #[test]
    fn an_exact_response_gives_its_model() {
        let g = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632)
            .unwrap();
        let w = logspace(2.0, 40.0, 20).unwrap();
        let h: Vec<Complex64> = w.iter().map(|&w| g.eval(Complex64::new(0.0, w))).collect();
        let c = vec![0.99; w.len()];
        let s = starting_point(&w, &h, &c, Structure::Zero, 0.3).unwrap();
        assert!(s.fitted);
        assert!(
            (s.a1 - 13.69).abs() < 1e-4 && (s.a0 - 416.7).abs() < 1e-3,
            "{s:?}"
        );
        assert!(
            (s.b1 + 106.2).abs() < 1e-3 && (s.delay_s - 0.0632).abs() < 1e-6,
            "{s:?}"
        );
    }
}
