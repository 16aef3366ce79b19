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
//! ## Numerics
//! Only the leading right singular vectors of `Y` are needed (at most the
//! order cap plus a margin), so they come from a randomized subspace
//! iteration (Halko, Martinsson and Tropp 2011) followed by an exact SVD of
//! the small projected matrix; every SVD is a one-sided Jacobi SVD of a
//! triangular QR factor and every least-squares solve a Householder QR,
//! because nalgebra 0.33's SVD loses accuracy on matrices with clustered
//! singular values (the pencil matrix `V'[0..L, :]` is one: its least-squares
//! solve left a residual of 1e-3 on an exact signal and read a 0.1 1/s mode
//! as 0.097). The amplitudes are fitted on the real basis `Re z^k`, `Im z^k`
//! of each conjugate pair. Measured by `scripts/bench-fit-modes.sh`: about a
//! third of the former fit's time at the detector's size, with the same
//! readings as the full SVD over a seeded family (the tests below).
//!
//! ## References
//! - Y. Hua and T. K. Sarkar, "Matrix pencil method for estimating
//!   parameters of exponentially damped/undamped sinusoids in noise",
//!   IEEE Trans. ASSP 38(5), 814-824, 1990.
//! - N. Halko, P. G. Martinsson and J. A. Tropp, "Finding structure with
//!   randomness: probabilistic algorithms for constructing approximate
//!   matrix decompositions", SIAM Review 53(2), 217-288, 2011.
//! - J. Demmel and K. Veselic, "Jacobi's method is more accurate than QR",
//!   SIAM J. Matrix Anal. Appl. 13(4), 1204-1245, 1992.
//! - T. K. Sarkar and O. Pereira, "Using the matrix pencil method to
//!   estimate the parameters of a sum of complex exponentials", IEEE
//!   Antennas and Propagation Magazine 37(1), 48-55, 1995.

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

use super::linalg::{jacobi_svd, least_squares, uniform_stream, unit_columns};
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
    /// The signal subspace from the full SVD of the Hankel matrix instead of
    /// the randomized subspace iteration (the reference that one is checked
    /// against; several times slower at the detector's sizes).
    pub full_svd: bool,
}

impl Default for ModeFitOptions {
    fn default() -> Self {
        Self {
            rel_tol: 1e-12,
            max_order: 30,
            full_svd: false,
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
    let (sv, v) =
        right_singular(y, opts.max_order.min(l), opts.full_svd).ok_or(LtiError::BadData {
            what: "fit_modes",
            reason: "SVD failed",
        })?;
    let s0 = sv[0];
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
    let m_max = sv
        .iter()
        .take_while(|&&si| si > opts.rel_tol * s0)
        .count()
        .clamp(1, opts.max_order.min(l));
    let mut best: Option<Candidate> = None;
    let mut cands: Vec<(usize, Candidate)> = Vec::new();
    // Climb from order 1; stop at an exact fit, or after 8 orders without a
    // 10 % gain on the best.
    let m_start = 1;
    let mut stale = 0;
    for m in m_start..=m_max {
        let Some(c) = candidate(&v, l, m, channels, &scale, n) else {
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

/// The largest singular values of `y`, in decreasing order, and their right
/// singular vectors (as columns), at least `k` of them where `y` has them.
///
/// The SVD itself is a one-sided Jacobi SVD ([`jacobi_svd`]) of the
/// triangular factor of `y T`, where `T` is an orthonormal basis of `y`'s
/// dominant right subspace. With `k` well below the columns (and not `full`),
/// `T` comes from the randomized subspace iteration of Halko, Martinsson and
/// Tropp (2011, Algorithm 4.4): a fixed test matrix with `k + 10` columns and
/// two power iterations, each re-orthonormalised by Householder QR; `y^T y` is
/// never formed, so the condition number is not squared; a signal of rank
/// below `k + 10` (a linear system's response) is captured to round-off and
/// each further direction `i` with an error of order `(s_{k+11} / s_i)^6`.
/// Otherwise `T` is the identity (the full SVD).
fn right_singular(y: DMatrix<f64>, k: usize, full: bool) -> Option<(Vec<f64>, DMatrix<f64>)> {
    const OVERSAMPLING: usize = 10;
    const POWER_ITERATIONS: usize = 2;
    let cols = y.ncols();
    let r = k + OVERSAMPLING;
    let (sv, v) = if !full && 2 * r <= cols.min(y.nrows()) {
        // A fixed stream: the same test matrix on every call.
        let mut rnd = uniform_stream(0x9E37_79B9_7F4A_7C15);
        let omega = DMatrix::from_fn(cols, r, |_, _| rnd());
        // `y^T q` through the transpose, so that both products are blocked
        // matrix products.
        let yt = y.transpose();
        let mut q = (&y * omega).qr().q();
        for _ in 0..POWER_ITERATIONS {
            let w = (&yt * &q).qr().q();
            q = (&y * w).qr().q();
        }
        let t = (&yt * &q).qr().q();
        let svd = jacobi_svd((&y * &t).qr().r())?;
        (svd.singular_values, t * svd.v)
    } else if y.nrows() >= cols {
        let svd = jacobi_svd(y.qr().r())?;
        (svd.singular_values, svd.v)
    } else {
        return None;
    };
    // Decreasing order.
    let mut idx: Vec<usize> = (0..sv.len()).collect();
    idx.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
    let sorted = idx.iter().map(|&i| sv[i]).collect();
    let v = DMatrix::from_fn(v.nrows(), idx.len(), |i, j| v[(i, idx[j])]);
    Some((sorted, v))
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
    v: &DMatrix<f64>,
    l: usize,
    m: usize,
    channels: &[&[f64]],
    scale: &[f64],
    n: usize,
) -> Option<Candidate> {
    // V' = (L+1) x M.
    let v = v.columns(0, m);
    let p = v.rows(0, l).into_owned();
    let q = v.rows(1, l).into_owned();
    let phi = least_squares(&p, &q, 1e-14)?;
    let z: Vec<Complex64> = phi.complex_eigenvalues().iter().copied().collect();
    if z.iter()
        .any(|zi| !(zi.re.is_finite() && zi.im.is_finite()) || zi.norm() == 0.0)
    {
        return None;
    }
    // Amplitudes: least squares on the real Vandermonde basis, a real mode's
    // column `z^k` and a conjugate pair's `Re z^k`, `Im z^k` (the same span as
    // the complex columns `z^k`, `conj(z)^k` for real data, at a quarter of
    // the cost), each scaled to unit norm so that a growing and a decaying
    // mode are conditioned alike.
    let partner = conjugate_partners(&z)?;
    let mut basis = DMatrix::<f64>::zeros(n, m);
    for (i, (mut col, zi)) in basis.column_iter_mut().zip(&z).enumerate() {
        let take_im = matches!(partner[i], Some(j) if j < i);
        let mut zk = Complex64::new(1.0, 0.0);
        for v in col.iter_mut() {
            *v = if take_im { zk.im } else { zk.re };
            zk *= zi;
        }
    }
    let norms = unit_columns(&mut basis)?;
    let rhs = DMatrix::from_fn(n, channels.len(), |k, c| channels[c][k] / scale[c]);
    let coef = least_squares(&basis, &rhs, 1e-13)?;
    let fit = &basis * &coef;
    let mut amp0 = vec![0.0f64; m];
    let (mut res2, mut tot2) = (0.0, 0.0);
    for c in 0..channels.len() {
        let mean = rhs.column(c).sum() / n as f64;
        for k in 0..n {
            res2 += (fit[(k, c)] - rhs[(k, c)]).powi(2);
            tot2 += (rhs[(k, c)] - mean).powi(2);
        }
        for i in 0..m {
            // |h| of the complex amplitude: a real mode's coefficient; half
            // the length of a pair's (Re, Im) coefficients, for each pole.
            let a = match partner[i] {
                None => coef[(i, c)].abs() / norms[i],
                Some(j) => (coef[(i, c)] / norms[i]).hypot(coef[(j, c)] / norms[j]) / 2.0,
            };
            amp0[i] = amp0[i].max(a);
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

/// Each complex pole's conjugate partner (the not yet paired pole of the
/// opposite imaginary sign closest to its conjugate); `None` for a real pole.
/// `None` overall when a complex pole has no partner (the eigenvalues of a
/// real matrix come in pairs, so this is a failed decomposition).
fn conjugate_partners(z: &[Complex64]) -> Option<Vec<Option<usize>>> {
    let mut partner: Vec<Option<usize>> = vec![None; z.len()];
    for i in 0..z.len() {
        if z[i].im <= 0.0 || partner[i].is_some() {
            continue;
        }
        let j = (0..z.len())
            .filter(|&j| z[j].im < 0.0 && partner[j].is_none())
            .min_by(|&a, &b| {
                (z[a] - z[i].conj())
                    .norm()
                    .total_cmp(&(z[b] - z[i].conj()).norm())
            })?;
        partner[i] = Some(j);
        partner[j] = Some(i);
    }
    z.iter()
        .zip(&partner)
        .all(|(zi, p)| zi.im == 0.0 || p.is_some())
        .then_some(partner)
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
    // Columns scaled to unit norm (a growing and a decaying mode conditioned
    // alike), the QR solve, the scale taken back out.
    let mut vand = DMatrix::from_fn(n, z.len(), |k, i| z[i].powu(k as u32));
    let failed = || LtiError::BadData {
        what: "fit_amplitudes",
        reason: "the least-squares solve failed (poles repeated or a column not finite)",
    };
    let norms = unit_columns(&mut vand).ok_or_else(failed)?;
    let rhs = DMatrix::from_fn(n, channels.len(), |k, c| {
        Complex64::new(channels[c][k], 0.0)
    });
    let h = least_squares(&vand, &rhs, 1e-13).ok_or_else(failed)?;
    Ok((0..channels.len())
        .map(|c| (0..z.len()).map(|i| h[(i, c)] / norms[i]).collect())
        .collect())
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

    /// Two channels of damped modes `(rate, omega)` plus a constant, with
    /// white noise of relative size `noise`.
    fn record(modes: &[(f64, f64)], n: usize, dt: f64, noise: f64, seed: u64) -> [Vec<f64>; 2] {
        let mut rnd = uniform_stream(seed);
        let amp: Vec<(f64, f64, f64, f64)> = modes
            .iter()
            .map(|_| (1.0 + rnd(), 6.0 * rnd(), 0.5 + rnd(), 6.0 * rnd()))
            .collect();
        let mut q = vec![0.0; n];
        let mut u = vec![0.0; n];
        for k in 0..n {
            let t = k as f64 * dt;
            q[k] = 0.01;
            for ((rate, w), (a, pa, b, pb)) in modes.iter().zip(&amp) {
                let e = (rate * t).exp();
                q[k] += a * e * (w * t + pa).cos();
                u[k] += b * e * (w * t + pb).cos();
            }
            q[k] += noise * rnd();
            u[k] += noise * rnd();
        }
        [q, u]
    }

    #[test]
    fn an_exact_sum_of_twelve_exponentials_at_50_hz_is_fitted_exactly() {
        // The record on which nalgebra 0.33's SVD solve of the pencil matrix
        // lost accuracy (a least-squares residual of 1e-3 on an exact signal,
        // the 0.1 1/s mode read as 0.097): five pairs, one real mode and a
        // constant over 9.5 s at 50 Hz, no noise.
        let modes = [
            (-0.3, 4.7),
            (-1.0, 12.0),
            (-3.0, 20.0),
            (-0.1, 0.6),
            (-5.0, 0.0),
            (-8.0, 30.0),
        ];
        let [q, u] = record(&modes, 475, 0.02, 0.0, 11);
        for full_svd in [false, true] {
            let opts = ModeFitOptions {
                full_svd,
                ..ModeFitOptions::default()
            };
            let fit = fit_modes(&[&q, &u], 0.02, &opts).unwrap();
            assert_eq!(fit.order, 12, "full {full_svd}: {fit:?}");
            assert!(
                fit.residual_rel < 1e-10,
                "full {full_svd}: {}",
                fit.residual_rel
            );
            for (rate, w) in modes {
                let m = fit
                    .modes
                    .iter()
                    .min_by(|a, b| {
                        ((a.omega_rad_s - w).abs() + (a.rate_per_s - rate).abs())
                            .total_cmp(&((b.omega_rad_s - w).abs() + (b.rate_per_s - rate).abs()))
                    })
                    .unwrap();
                assert!(
                    (m.rate_per_s - rate).abs() < 1e-8 && (m.omega_rad_s - w).abs() < 1e-8,
                    "full {full_svd}: ({rate}, {w}) read as {m:?}"
                );
            }
        }
    }

    #[test]
    fn the_randomized_subspace_reads_the_slowest_mode_as_well_as_the_full_svd() {
        // A seeded family: 2 to 7 modes (rates -4..0.3 1/s, frequencies
        // 0.3..35 rad/s), 150 to 475 samples at 50 Hz, noise 0, 1e-6, 1e-3.
        // The detector reads the least damped oscillation: the randomized
        // fit's error on it stays within twice the full SVD's (plus 1e-9).
        let mut rnd = uniform_stream(2026);
        let mut rows = Vec::new();
        for member in 0..18 {
            let count = 2 + (member % 6);
            let mut modes: Vec<(f64, f64)> = (0..count)
                .map(|_| {
                    (
                        -2.0 + 4.3 * rnd().min(0.0) - 0.1 - 0.2 * rnd(),
                        17.65 + 35.0 * rnd(),
                    )
                })
                .collect();
            // The slowest: a lightly damped (or growing) low-frequency pair.
            let slow = (0.3 * rnd(), 1.0 + 2.0 * (rnd() + 0.5));
            modes.push(slow);
            let n = [150, 300, 475][member % 3];
            let noise = [0.0, 1e-6, 1e-3][(member / 3) % 3];
            let [q, u] = record(&modes, n, 0.02, noise, 100 + member as u64);
            let err = |full_svd: bool| {
                let opts = ModeFitOptions {
                    full_svd,
                    ..ModeFitOptions::default()
                };
                let fit = fit_modes(&[&q, &u], 0.02, &opts).unwrap();
                fit.modes
                    .iter()
                    .filter(|m| (m.omega_rad_s - slow.1).abs() < 0.2)
                    .map(|m| (m.rate_per_s - slow.0).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            let (randomized, full) = (err(false), err(true));
            rows.push(format!(
                "member {member}: {} modes, n {n}, noise {noise:e}: randomized {randomized:.2e}, full {full:.2e}",
                modes.len()
            ));
            assert!(randomized <= 2.0 * full + 1e-9, "{}", rows.join("\n"));
        }
        println!("{}", rows.join("\n"));
    }
}
