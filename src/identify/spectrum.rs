//! The spectral estimate of the command-to-rate frequency response, its
//! coherence, and the band the excitation covered.
//!
//! # Formula
//! ```text
//! segments: length L = min(N / 3, 60 s), 50 % overlap, Hann window w, mean and trend removed
//! X_m(w_k) = sum_i w_i x_i e^{-j w_k i Ts},  w_k = 2 pi k / (L Ts)        (FFT)
//! S_uu = sum_m sum_k |U_m|^2,  S_yy = sum_m sum_k |Y_m|^2,  S_uy = sum_m sum_k conj(U_m) Y_m
//!        over the segments m and the bins k of each grid point's log band (a band narrower
//!        than a bin: its nearest bin), so that a multisine's lines count wherever they fall
//! H(w) = S_uy / S_uu  (H1),   gamma^2(w) = |S_uy|^2 / (S_uu S_yy)
//! grid: FRF_POINTS_PER_DECADE log-spaced from 2 cycles per segment to half the Nyquist frequency
//! excited: S_uu(w) >= EXCITED_POWER_FRACTION max S_uu  and  gamma^2(w) >= MIN_COHERENCE
//! band:    [lowest, highest] excited frequency (at least 3 of them, spanning an octave)
//! ```
//! The sampled command is held between samples (ZOH), so the sampled
//! response is `G(jw) e^{-jw tau} Z(w)` with `Z(w) = e^{-jw Ts/2}
//! sin(w Ts/2)/(w Ts/2)` below the Nyquist frequency (aliasing neglected):
//! [`FrequencyResponseEstimate::continuous`] divides it out.
//!
//! Ref: P. D. Welch, "The use of fast Fourier transform for the estimation
//! of power spectra", *IEEE Trans. Audio Electroacoust.* 15(2), 1967;
//! J. S. Bendat and A. G. Piersol, *Random Data*, 4th ed., Wiley, 2010,
//! ch. 9 (H1 estimate, coherence); R. Pintelon and J. Schoukens, *System
//! Identification: A Frequency Domain Approach*, 2nd ed., IEEE/Wiley,
//! 2012, ch. 2 and 6 (ZOH and band-limited measurement set-ups);
//! V. Klein and E. A. Morelli, *Aircraft System Identification*, AIAA,
//! 2006, ch. 7 (frequency-domain methods, smoothed spectral estimates).

use num_complex::Complex64;

use super::IdentifyError;
use crate::lti::logspace;

/// Frequencies per decade of the estimate.
pub const FRF_POINTS_PER_DECADE: f64 = 20.0;
/// Longest Welch segment, s.
pub const MAX_SEGMENT_S: f64 = 60.0;
/// Input power (fraction of its largest) above which a frequency counts as
/// excited (-20 dB).
pub const EXCITED_POWER_FRACTION: f64 = 0.01;
/// Coherence above which a frequency counts as excited.
pub const MIN_COHERENCE: f64 = 0.6;

/// The estimate at a grid of frequencies.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrequencyResponseEstimate {
    /// Frequencies, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// `H1 = S_uy / S_uu` of the sampled signals (serialised `[re, im]`).
    #[serde(serialize_with = "complex_pairs")]
    pub h: Vec<Complex64>,
    /// Coherence `gamma^2`.
    pub coherence: Vec<f64>,
    /// Input power density (per bin), relative to its largest.
    pub input_power: Vec<f64>,
    /// Whether each frequency was excited (module docs).
    pub excited: Vec<bool>,
    /// Sample period, s.
    pub ts_s: f64,
}

fn complex_pairs<S: serde::Serializer>(v: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for c in v {
        seq.serialize_element(&[c.re, c.im])?;
    }
    seq.end()
}

/// The ZOH factor `Z(w) = e^{-jw Ts/2} sin(w Ts/2) / (w Ts/2)`.
pub fn zoh_factor(omega_rad_s: f64, ts_s: f64) -> Complex64 {
    let x = 0.5 * omega_rad_s * ts_s;
    let sinc = if x == 0.0 { 1.0 } else { x.sin() / x };
    Complex64::from_polar(sinc, -x)
}

impl FrequencyResponseEstimate {
    /// The excited band `[lo, hi]`, rad/s.
    ///
    /// # Errors
    /// [`IdentifyError::NoExcitation`] with the reason when fewer than 3
    /// frequencies are excited or they span less than an octave.
    pub fn excited_band_rad_s(&self) -> Result<(f64, f64), IdentifyError> {
        let on: Vec<f64> = self
            .omega_rad_s
            .iter()
            .zip(&self.excited)
            .filter(|(_, e)| **e)
            .map(|(w, _)| *w)
            .collect();
        let best_coherence = self.coherence.iter().fold(0.0_f64, |m, c| m.max(*c));
        if on.len() < 3 {
            return Err(IdentifyError::NoExcitation(format!(
                "{} of {} frequencies in {:.3}..{:.1} rad/s have the command's power within 20 dB \
                 of its peak and a coherence >= {MIN_COHERENCE} (best coherence {best_coherence:.2}); \
                 fly an excitation (imcpitch fly --excitation) or choose the segment that holds one",
                on.len(),
                self.omega_rad_s.len(),
                self.omega_rad_s.first().copied().unwrap_or(f64::NAN),
                self.omega_rad_s.last().copied().unwrap_or(f64::NAN),
            )));
        }
        let (lo, hi) = (on[0], on[on.len() - 1]);
        if hi < 2.0 * lo {
            return Err(IdentifyError::NoExcitation(format!(
                "the excited frequencies span {lo:.3}..{hi:.3} rad/s, less than an octave: a \
                 second-order model needs the band around its short period"
            )));
        }
        Ok((lo, hi))
    }

    /// The estimate of the continuous response `G(jw) e^{-jw tau}`: the
    /// sampled one with the ZOH factor divided out (module docs).
    pub fn continuous(&self) -> Vec<Complex64> {
        self.omega_rad_s
            .iter()
            .zip(&self.h)
            .map(|(&w, h)| h / zoh_factor(w, self.ts_s))
            .collect()
    }
}

/// The Welch segment length for `n` samples at `ts_s`, samples.
pub fn segment_len(n: usize, ts_s: f64) -> usize {
    (n / 3).min((MAX_SEGMENT_S / ts_s).round() as usize).max(16)
}

/// The H1 estimate of `u -> y` sampled at `ts_s` (module docs).
///
/// # Errors
/// [`IdentifyError::Invalid`] for fewer than 48 samples or signals of
/// different lengths; [`IdentifyError::NoExcitation`] when the command
/// has no power at any frequency of the grid.
pub fn estimate_frequency_response(
    u: &[f64],
    y: &[f64],
    ts_s: f64,
) -> Result<FrequencyResponseEstimate, IdentifyError> {
    let n = u.len();
    if n != y.len() || n < 48 {
        return Err(IdentifyError::invalid(
            "frequency response estimate",
            format!(
                "{} command and {} rate samples (need >= 48 each, equal)",
                n,
                y.len()
            ),
        ));
    }
    let l = segment_len(n, ts_s);
    let dw = 2.0 * std::f64::consts::PI / (l as f64 * ts_s);
    let w_lo = 2.0 * dw;
    let w_hi = 0.5 * std::f64::consts::PI / ts_s;
    let points = ((FRF_POINTS_PER_DECADE * (w_hi / w_lo).log10()).ceil() as usize + 1).max(2);
    let omega = logspace(w_lo, w_hi, points)?;
    let step = (l / 2).max(1);
    let starts: Vec<usize> = (0..).map(|m| m * step).take_while(|s| s + l <= n).collect();
    let window: Vec<f64> = (0..l)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / l as f64).cos())
        .collect();
    // Welch: detrended (mean and least-squares line), windowed segments, FFT.
    let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(l);
    let bins = l / 2 + 1;
    let (mut suu, mut syy) = (vec![0.0; bins], vec![0.0; bins]);
    let mut suy = vec![Complex64::new(0.0, 0.0); bins];
    let prepare =
        |x: &[f64], out: &mut Vec<Complex64>| {
            let m = l as f64;
            let kc = (m - 1.0) / 2.0;
            let mean = x.iter().sum::<f64>() / m;
            let sxx: f64 = (0..l).map(|k| (k as f64 - kc).powi(2)).sum();
            let sxy: f64 = x
                .iter()
                .enumerate()
                .map(|(k, v)| (k as f64 - kc) * (v - mean))
                .sum();
            let slope = sxy / sxx;
            out.clear();
            out.extend(x.iter().enumerate().map(|(k, v)| {
                Complex64::new((v - mean - slope * (k as f64 - kc)) * window[k], 0.0)
            }));
        };
    let (mut bu, mut by) = (Vec::with_capacity(l), Vec::with_capacity(l));
    for &s0 in &starts {
        prepare(&u[s0..s0 + l], &mut bu);
        prepare(&y[s0..s0 + l], &mut by);
        fft.process(&mut bu);
        fft.process(&mut by);
        for k in 0..bins {
            suu[k] += bu[k].norm_sqr();
            syy[k] += by[k].norm_sqr();
            suy[k] += bu[k].conj() * by[k];
        }
    }
    // Band averages over each grid point's log band (geometric midpoints);
    // a band narrower than a bin takes its nearest bin.
    let r = (omega[1] / omega[0]).sqrt();
    let spectra: Vec<(f64, f64, Complex64, f64)> = omega
        .iter()
        .map(|&w| {
            let k_lo = ((w / r) / dw).ceil() as usize;
            let k_hi = (((w * r) / dw).floor() as usize).min(bins - 1);
            let range = if k_lo <= k_hi {
                k_lo..k_hi + 1
            } else {
                let k = ((w / dw).round() as usize).min(bins - 1);
                k..k + 1
            };
            let count = range.len() as f64;
            let (a, b, c) = range.fold((0.0, 0.0, Complex64::new(0.0, 0.0)), |a, k| {
                (a.0 + suu[k], a.1 + syy[k], a.2 + suy[k])
            });
            (a, b, c, count)
        })
        .collect();
    // The input's power density: the band's sum per bin.
    let peak = spectra.iter().fold(0.0_f64, |m, s| m.max(s.0 / s.3));
    if peak.is_nan() || peak <= 0.0 {
        return Err(IdentifyError::NoExcitation(
            "the command has no power at any frequency of the estimate (it is constant or a \
             straight line)"
                .into(),
        ));
    }
    let mut h = Vec::with_capacity(points);
    let mut coherence = Vec::with_capacity(points);
    let mut input_power = Vec::with_capacity(points);
    let mut excited = Vec::with_capacity(points);
    for (suu, syy, suy, count) in spectra {
        let g = if suu > 0.0 {
            suy / suu
        } else {
            Complex64::new(0.0, 0.0)
        };
        let c = if suu > 0.0 && syy > 0.0 {
            (suy.norm_sqr() / (suu * syy)).min(1.0)
        } else {
            0.0
        };
        h.push(g);
        coherence.push(c);
        let density = suu / count;
        input_power.push(density / peak);
        excited.push(density >= EXCITED_POWER_FRACTION * peak && c >= MIN_COHERENCE);
    }
    Ok(FrequencyResponseEstimate {
        omega_rad_s: omega,
        h,
        coherence,
        input_power,
        excited,
        ts_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::{DiscreteBlock, TransferFunction};

    #[test]
    fn the_estimate_of_a_known_system_is_its_sampled_response() {
        // White-ish pseudo-random command through (s + 4)/(s^2 + 3 s + 25)
        // with 20 ms delay at 100 Hz: H / Z is G(jw) e^{-jw tau} in band.
        let ts = 0.01;
        let g = TransferFunction::from_descending(&[1.0, 4.0], &[1.0, 3.0, 25.0], 0.02).unwrap();
        let mut b = DiscreteBlock::new(&g, ts).unwrap();
        let mut state = 12345u64;
        let mut u = Vec::new();
        let mut y = Vec::new();
        let mut hold = 0.0;
        for k in 0..30000 {
            if k % 3 == 0 {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                hold = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            }
            y.push(b.output(0.0));
            u.push(hold);
            b.advance(hold);
        }
        let e = estimate_frequency_response(&u, &y, ts).unwrap();
        let c = e.continuous();
        let mut checked = 0;
        for (i, &w) in e.omega_rad_s.iter().enumerate() {
            if !(1.0..=40.0).contains(&w) {
                continue;
            }
            let want = g.eval(Complex64::new(0.0, w));
            let err = (c[i] / want).norm().log10() * 20.0;
            let ph = (c[i] / want).arg().to_degrees();
            assert!(err.abs() < 0.3 && ph.abs() < 2.0, "{w}: {err} dB {ph} deg");
            // Noise-free: what the coherence misses of one is the band
            // average of a response that turns inside the band (+-6 %).
            assert!(e.coherence[i] > 0.97, "{w}: {}", e.coherence[i]);
            checked += 1;
        }
        assert!(checked > 10);
        let (lo, hi) = e.excited_band_rad_s().unwrap();
        assert!(lo < 2.0 && hi > 40.0, "{lo} {hi}");
    }

    #[test]
    fn a_command_unrelated_to_the_rate_has_no_excited_band() {
        let n = 6000;
        let mut s = 7u64;
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let u: Vec<f64> = (0..n).map(|_| r()).collect();
        let y: Vec<f64> = (0..n).map(|_| r()).collect();
        let e = estimate_frequency_response(&u, &y, 0.01).unwrap();
        let m = e.excited_band_rad_s().unwrap_err().to_string();
        assert!(
            m.contains("no excitation") && m.contains("coherence"),
            "{m}"
        );
        let flat = vec![1.0; n];
        assert!(matches!(
            estimate_frequency_response(&flat, &y, 0.01),
            Err(IdentifyError::NoExcitation(_))
        ));
    }
}
