//! Modes of a sampled response: the matrix-pencil fit of a sum of damped
//! complex exponentials to uniformly sampled signals (several channels
//! sharing the same poles).
//!
//! # Method (Hua and Sarkar 1990, total-least-squares matrix pencil)
//! ```text
//! y_c[n] = sum_i h_{c,i} z_i^n,  n = 0..N-1,  channels c = 1..C
//! Y = [Y_1; ...; Y_C],  Y_c[r, :] = (y_c[r], ..., y_c[r+L])      (N-L) x (L+1) Hankel blocks
//! Y = U S V^T,  M = #{ S_i > rel_tol S_0 }  (capped)              signal subspace V' = V[:, :M]
//! V'[1..L+1, :] = V'[0..L, :] Phi  (least squares)  ->  z_i = eig(Phi),  s_i = ln(z_i) / dt
//! h_{c,i}: least-squares fit of y_c on the Vandermonde columns z_i^n
//! ```
//! The rows of every Hankel block lie in the span of the Vandermonde rows
//! `(1, z_i, ..., z_i^L)`, which the shift maps onto themselves times `z_i`;
//! for a signal that *is* a sum of `M` exponentials (the response of a
//! linear sampled system) the poles come out exact to round-off. The pencil
//! parameter `L` is 40 % of the samples (between `N/3` and `N/2`, where the
//! estimate's variance is smallest).
//!
//! ## References
//! - Y. Hua and T. K. Sarkar, "Matrix pencil method for estimating
//!   parameters of exponentially damped/undamped sinusoids in noise",
//!   IEEE Trans. ASSP 38(5), 814-824, 1990.
//! - T. K. Sarkar and O. Pereira, "Using the matrix pencil method to
//!   estimate the parameters of a sum of complex exponentials", IEEE
//!   Antennas and Propagation Magazine 37(1), 48-55, 1995.

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

use super::LtiError;

/// One fitted mode `h z^n`, `z = e^{(rate + j omega) dt}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    /// Growth rate `Re s`, 1/s (negative: decaying).
    pub rate_per_s: f64,
    /// Frequency `|Im s|`, rad/s (0 for a real mode).
    pub omega_rad_s: f64,
    /// Largest amplitude over the channels at the window's start, relative
    /// to that channel's RMS about its mean (a conjugate pair counts once,
    /// as the amplitude of the real oscillation `2 |h|`).
    pub amplitude_start: f64,
    /// The same at the window's end (`amplitude_start e^{rate (N-1) dt}`).
    pub amplitude_end: f64,
}

/// The result of [`fit_modes`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeFit {
    /// The modes, one per real mode or conjugate pair, largest
    /// `amplitude_end` first.
    pub modes: Vec<Mode>,
    /// The fitted poles in the s-plane, `s_i = ln(z_i) / dt` (every one of
    /// a conjugate pair).
    #[serde(skip)]
    pub poles: Vec<Complex64>,
    /// Model order (number of complex exponentials).
    pub order: usize,
    /// RMS of the fit residual over all channels, relative to the RMS of
    /// the signals about their means.
    pub residual_rel: f64,
}

/// Options of [`fit_modes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeFitOptions {
    /// Singular values below `rel_tol` times the largest are noise.
    pub rel_tol: f64,
    /// Largest model order.
    pub max_order: usize,
}

impl Default for ModeFitOptions {
    fn default() -> Self {
        Self {
            rel_tol: 1e-12,
            max_order: 30,
        }
    }
}

/// Fits the modes of the channels (equal lengths, sampled every `dt_s`).
///
/// # Errors
/// [`LtiError::BadData`] for no channel, unequal lengths, fewer than 8
/// samples, or non-finite samples; [`LtiError::InvalidArgument`] for a bad
/// `dt_s`.
pub fn fit_modes(
    channels: &[&[f64]],
    dt_s: f64,
    opts: &ModeFitOptions,
) -> Result<ModeFit, LtiError> {
    super::ss::check_dt("fit_modes dt_s", dt_s)?;
    let n = channels.first().map_or(0, |c| c.len());
    if channels.is_empty() || channels.iter().any(|c| c.len() != n) || n < 8 {
        return Err(LtiError::BadData {
            what: "fit_modes",
            reason: "needs one or more channels of equal length, at least 8 samples",
        });
    }
    if channels.iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(LtiError::BadData {
            what: "fit_modes",
            reason: "a sample is not finite",
        });
    }
    // Each channel scaled by its RMS about the mean (equal weight).
    let scale: Vec<f64> = channels
        .iter()
        .map(|c| {
            let mean = c.iter().sum::<f64>() / n as f64;
            let rms = (c.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
            if rms > 0.0 {
                rms
            } else {
                1.0
            }
        })
        .collect();
    let l = ((0.4 * n as f64) as usize).clamp(2, n - 2);
    let rows = n - l;
    let nc = channels.len();
    let y = DMatrix::from_fn(nc * rows, l + 1, |r, j| {
        let (c, i) = (r / rows, r % rows);
        channels[c][i + j] / scale[c]
    });
    let svd = y.svd(false, true);
    let vt = svd.v_t.ok_or(LtiError::BadData {
        what: "fit_modes",
        reason: "SVD failed",
    })?;
    let s = &svd.singular_values;
    // nalgebra does not promise an order: sort.
    let mut idx: Vec<usize> = (0..s.len()).collect();
    idx.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let s0 = s[idx[0]];
    if s0 == 0.0 {
        return Ok(ModeFit {
            modes: Vec::new(),
            poles: Vec::new(),
            order: 0,
            residual_rel: 0.0,
        });
    }
    // Model order: the orders up to the cap whose last singular value is
    // above the noise floor are tried (see below), and the smallest one
    // whose fit residual is within a factor 2 of the best is kept (an order
    // below the true one leaves the pencil mis-specified and its roots
    // wrong; one far above it fits noise-level directions).
    let m_max = idx
        .iter()
        .take_while(|&&i| s[i] > opts.rel_tol * s0)
        .count()
        .clamp(1, opts.max_order.min(l));
    let mut best: Option<Candidate> = None;
    let mut cands: Vec<(usize, Candidate)> = Vec::new();
    // Climb from order 1; stop at an exact fit, or after 8 orders without a
    // 10 % gain on the best.
    let m_start = 1;
    let mut stale = 0;
    for m in m_start..=m_max {
        let Some(c) = candidate(&vt, &idx, l, m, channels, &scale, n) else {
            continue;
        };
        let improves = best
            .as_ref()
            .is_none_or(|b| c.residual_rel < 0.9 * b.residual_rel);
        if best
            .as_ref()
            .is_none_or(|b| c.residual_rel < b.residual_rel)
        {
            best = Some(c.clone());
        }
        stale = if improves { 0 } else { stale + 1 };
        let exact = c.residual_rel < 1e-10;
        cands.push((m, c));
        if exact || stale >= 8 {
            break;
        }
    }
    let Some(b) = best else {
        return Err(LtiError::BadData {
            what: "fit_modes",
            reason: "no model order could be fitted",
        });
    };
    let Candidate {
        z,
        amp0,
        residual_rel,
    } = cands
        .into_iter()
        .map(|(_, c)| c)
        .find(|c| c.residual_rel <= 2.0 * b.residual_rel.max(1e-12))
        .unwrap_or(b);
    let m = z.len();
    let mut modes = Vec::new();
    let mut used = vec![false; m];
    for i in 0..m {
        if used[i] {
            continue;
        }
        used[i] = true;
        let zi = z[i];
        let mut a = amp0[i];
        if zi.im.abs() > 1e-12 * zi.norm() {
            // Merge with the conjugate partner (closest to conj(z_i)).
            if let Some(j) = (0..m).filter(|&j| !used[j]).min_by(|&x, &y| {
                (z[x] - zi.conj())
                    .norm()
                    .total_cmp(&(z[y] - zi.conj()).norm())
            }) {
                used[j] = true;
                a += amp0[j];
            }
        }
        let sl = zi.ln() / dt_s;
        let end = a * (sl.re * (n - 1) as f64 * dt_s).exp();
        modes.push(Mode {
            rate_per_s: sl.re,
            omega_rad_s: sl.im.abs(),
            amplitude_start: a,
            amplitude_end: end,
        });
    }
    modes.sort_by(|x, y| y.amplitude_end.total_cmp(&x.amplitude_end));
    Ok(ModeFit {
        modes,
        poles: z.iter().map(|zi| zi.ln() / dt_s).collect(),
        order: m,
        residual_rel,
    })
}

/// One model order's poles, per-pole amplitudes and fit residual.
#[derive(Clone)]
struct Candidate {
    z: Vec<Complex64>,
    amp0: Vec<f64>,
    residual_rel: f64,
}

/// The pencil's poles for order `m` and their least-squares amplitudes.
fn candidate(
    vt: &DMatrix<f64>,
    idx: &[usize],
    l: usize,
    m: usize,
    channels: &[&[f64]],
    scale: &[f64],
    n: usize,
) -> Option<Candidate> {
    // V' = (L+1) x M.
    let v = DMatrix::from_fn(l + 1, m, |i, j| vt[(idx[j], i)]);
    let p = v.rows(0, l).into_owned();
    let q = v.rows(1, l).into_owned();
    let phi = p.svd(true, true).solve(&q, 1e-14).ok()?;
    let z: Vec<Complex64> = phi.complex_eigenvalues().iter().copied().collect();
    if z.iter()
        .any(|zi| !(zi.re.is_finite() && zi.im.is_finite()) || zi.norm() == 0.0)
    {
        return None;
    }
    // Amplitudes: least squares on the Vandermonde columns (each scaled to
    // unit norm, so a growing and a decaying mode are conditioned alike).
    let mut vand = DMatrix::from_fn(n, m, |k, i| z[i].powu(k as u32));
    let norms: Vec<f64> = (0..m).map(|i| vand.column(i).norm()).collect();
    if norms.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    for (i, nm) in norms.iter().enumerate() {
        vand.column_mut(i).unscale_mut(*nm);
    }
    let vsvd = vand.clone().svd(true, true);
    let smax = vsvd.singular_values.max();
    let mut amp0 = vec![0.0f64; m];
    let (mut res2, mut tot2) = (0.0, 0.0);
    for (c, ch) in channels.iter().enumerate() {
        let rhs = DMatrix::from_fn(n, 1, |k, _| Complex64::new(ch[k] / scale[c], 0.0));
        let h = vsvd.solve(&rhs, 1e-13 * smax).ok()?;
        let fit = &vand * &h;
        let mean = ch.iter().sum::<f64>() / n as f64 / scale[c];
        for k in 0..n {
            res2 += (fit[(k, 0)] - rhs[(k, 0)]).norm_sqr();
            tot2 += (rhs[(k, 0)].re - mean).powi(2);
        }
        for i in 0..m {
            amp0[i] = amp0[i].max(h[(i, 0)].norm() / norms[i]);
        }
    }
    let residual_rel = if tot2 > 0.0 {
        (res2 / tot2).sqrt()
    } else {
        0.0
    };
    residual_rel.is_finite().then_some(Candidate {
        z,
        amp0,
        residual_rel,
    })
}

/// The complex amplitudes `h_{c,i}` of `y_c(t_k) = sum_i h_{c,i} e^{s_i t_k}`
/// (`t_k = k dt`) for given s-plane poles, by least squares on the
/// Vandermonde columns; one vector per channel, in the order of `poles`.
///
/// # Errors
/// [`LtiError::BadData`] for unequal or empty channels, non-finite input,
/// or a failed least-squares solve.
pub fn fit_amplitudes(
    channels: &[&[f64]],
    dt_s: f64,
    poles: &[Complex64],
) -> Result<Vec<Vec<Complex64>>, LtiError> {
    super::ss::check_dt("fit_amplitudes dt_s", dt_s)?;
    let n = channels.first().map_or(0, |c| c.len());
    if channels.is_empty() || channels.iter().any(|c| c.len() != n) || n < poles.len() {
        return Err(LtiError::BadData {
            what: "fit_amplitudes",
            reason: "needs channels of equal length, at least as long as the pole list",
        });
    }
    if channels.iter().any(|c| c.iter().any(|v| !v.is_finite()))
        || poles
            .iter()
            .any(|p| !(p.re.is_finite() && p.im.is_finite()))
    {
        return Err(LtiError::BadData {
            what: "fit_amplitudes",
            reason: "a sample or a pole is not finite",
        });
    }
    let z: Vec<Complex64> = poles.iter().map(|p| (p * dt_s).exp()).collect();
    let vand = DMatrix::from_fn(n, z.len(), |k, i| z[i].powu(k as u32));
    let svd = vand.svd(true, true);
    channels
        .iter()
        .map(|ch| {
            let rhs = DMatrix::from_fn(n, 1, |k, _| Complex64::new(ch[k], 0.0));
            svd.solve(&rhs, 1e-14)
                .map(|h| h.column(0).iter().copied().collect())
                .map_err(|_| LtiError::BadData {
                    what: "fit_amplitudes",
                    reason: "the least-squares solve failed",
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_exact_modes_with_a_constant_and_a_drift() {
        // 0.3 e^{-0.4 t} cos(2.5 t + 0.3) + 0.02 e^{0.05 t} + 1 on two channels.
        let dt = 0.05;
        let n = 200;
        let a: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                0.3 * (-0.4 * t).exp() * (2.5 * t + 0.3).cos() + 0.02 * (0.05 * t).exp() + 1.0
            })
            .collect();
        let b: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                -0.1 * (-0.4 * t).exp() * (2.5 * t - 1.0).cos() + 0.5
            })
            .collect();
        let fit = fit_modes(&[&a, &b], dt, &ModeFitOptions::default()).unwrap();
        assert_eq!(fit.order, 4, "{fit:?}");
        let osc = fit.modes.iter().find(|m| m.omega_rad_s > 1.0).unwrap();
        approx::assert_abs_diff_eq!(osc.rate_per_s, -0.4, epsilon = 1e-8);
        approx::assert_abs_diff_eq!(osc.omega_rad_s, 2.5, epsilon = 1e-8);
        let drift = fit
            .modes
            .iter()
            .find(|m| m.omega_rad_s == 0.0 && m.rate_per_s > 0.01)
            .unwrap();
        approx::assert_abs_diff_eq!(drift.rate_per_s, 0.05, epsilon = 1e-7);
        assert!(fit.residual_rel < 1e-8);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(fit_modes(&[], 0.1, &ModeFitOptions::default()).is_err());
        assert!(fit_modes(&[&[1.0; 4]], 0.1, &ModeFitOptions::default()).is_err());
        assert!(fit_modes(&[&[f64::NAN; 20]], 0.1, &ModeFitOptions::default()).is_err());
        assert!(fit_modes(&[&[1.0; 20]], 0.0, &ModeFitOptions::default()).is_err());
    }
}
