//! Frequency responses: the [`FreqResponse`] trait, log grids, Bode and Nyquist data.
//!
//! The dead time is always evaluated exactly as `e^{-j w tau}`, never through
//! an approximation, so delayed (non-rational) loops are handled exactly.

use num_complex::Complex64;
use serde::Serialize;

use super::{LtiError, TransferFunction};

/// Anything with a frequency response `G(j w)`.
///
/// Implemented for [`TransferFunction`] (delay exact), for
/// [`DiscreteTransferFunction`](super::DiscreteTransferFunction) (at
/// `z = e^{j w Ts}`) and for every closure `Fn(f64) -> Complex64`, so that
/// non-rational interconnections (cascades with delays inside loops) can be
/// evaluated by composition:
///
/// ```
/// use imcpitch::lti::{FreqResponse, TransferFunction};
/// use num_complex::Complex64;
/// let g = TransferFunction::from_descending(&[1.0], &[1.0, 0.0], 1.0).unwrap(); // e^{-s}/s
/// let t = |w: f64| { let l = g.freq_response(w); l / (1.0 + l) };
/// let v = t.freq_response(1.0);
/// let l1 = Complex64::from_polar(1.0, -std::f64::consts::FRAC_PI_2 - 1.0);
/// approx::assert_relative_eq!((v - l1 / (1.0 + l1)).norm(), 0.0, epsilon = 1e-15);
/// ```
pub trait FreqResponse {
    /// The response at `s = j omega_rad_s`.
    fn freq_response(&self, omega_rad_s: f64) -> Complex64;
}

impl FreqResponse for TransferFunction {
    fn freq_response(&self, omega_rad_s: f64) -> Complex64 {
        self.eval(Complex64::new(0.0, omega_rad_s))
    }
}

impl<F: Fn(f64) -> Complex64> FreqResponse for F {
    fn freq_response(&self, omega_rad_s: f64) -> Complex64 {
        self(omega_rad_s)
    }
}

/// `n` points logarithmically spaced from `w_min` to `w_max` inclusive.
///
/// # Errors
/// [`LtiError::InvalidArgument`] unless `0 < w_min < w_max` (finite) and `n >= 2`.
pub fn logspace(w_min: f64, w_max: f64, n: usize) -> Result<Vec<f64>, LtiError> {
    check_range(w_min, w_max)?;
    if n < 2 {
        return Err(LtiError::InvalidArgument {
            what: "logspace point count",
            value: n as f64,
            expected: "at least 2",
        });
    }
    let (a, b) = (w_min.ln(), w_max.ln());
    let mut v: Vec<f64> = (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect();
    v[0] = w_min;
    v[n - 1] = w_max;
    Ok(v)
}

pub(crate) fn check_range(w_min: f64, w_max: f64) -> Result<(), LtiError> {
    if !(w_min.is_finite() && w_min > 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "w_min (rad/s)",
            value: w_min,
            expected: "a finite value > 0",
        });
    }
    if !(w_max.is_finite() && w_max > w_min) {
        return Err(LtiError::InvalidArgument {
            what: "w_max (rad/s)",
            value: w_max,
            expected: "a finite value > w_min",
        });
    }
    Ok(())
}

/// A frequency response sampled on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Frequencies, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// `G(j w)` at each frequency.
    pub value: Vec<Complex64>,
}

/// Samples `g` on the given frequencies.
pub fn freq_response_grid(g: &impl FreqResponse, omega_rad_s: &[f64]) -> FrequencyResponse {
    FrequencyResponse {
        omega_rad_s: omega_rad_s.to_vec(),
        value: omega_rad_s.iter().map(|&w| g.freq_response(w)).collect(),
    }
}

/// Bode data: magnitude in dB and unwrapped phase in degrees.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeData {
    /// Frequencies, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// `20 log10 |G(j w)|`, dB.
    pub mag_db: Vec<f64>,
    /// Unwrapped phase, degrees. It starts at `arg G(j w_0)` in (-180, 180]
    /// and moves continuously (jumps of more than 180 deg between two grid
    /// points are taken as wraps), so a delay gives the expected `-w tau` line.
    pub phase_deg: Vec<f64>,
}

/// Nyquist data: real and imaginary parts of `G(j w)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NyquistData {
    /// Frequencies, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// `Re G(j w)`.
    pub re: Vec<f64>,
    /// `Im G(j w)`.
    pub im: Vec<f64>,
}

/// Unwraps a phase sequence (radians) in place: consecutive jumps larger
/// than pi are reduced by multiples of 2 pi.
pub fn unwrap_phase_rad(phase: &mut [f64]) {
    use std::f64::consts::{PI, TAU};
    for i in 1..phase.len() {
        let mut d = phase[i] - phase[i - 1];
        // A non-finite jump is left as it is (2 pi steps would never end
        // on it); a huge one is reduced in closed form first (it would
        // take ~1e300 steps).
        if !d.is_finite() {
            continue;
        }
        if d.abs() > 1e6 {
            // fmod is exact: the remainder lies in (-2 pi, 2 pi).
            let r = d % TAU;
            phase[i] = phase[i - 1] + r;
            d = r;
        }
        while d > PI {
            phase[i] -= TAU;
            d -= TAU;
        }
        while d < -PI {
            phase[i] += TAU;
            d += TAU;
        }
    }
}

/// Bode data of `g` on `omega_rad_s` (choose the grid dense enough for the
/// delay: the phase must move less than 180 deg between two points).
///
/// # Formula
/// ```text
/// mag_db = 20 log10 |G(jw)|,  phase_deg = unwrap(arg G(jw)) * 180/pi
/// ```
pub fn bode(g: &impl FreqResponse, omega_rad_s: &[f64]) -> BodeData {
    let v: Vec<Complex64> = omega_rad_s.iter().map(|&w| g.freq_response(w)).collect();
    let mut ph: Vec<f64> = v.iter().map(|z| z.arg()).collect();
    unwrap_phase_rad(&mut ph);
    BodeData {
        omega_rad_s: omega_rad_s.to_vec(),
        mag_db: v.iter().map(|z| 20.0 * z.norm().log10()).collect(),
        phase_deg: ph.iter().map(|p| p.to_degrees()).collect(),
    }
}

/// Nyquist data of `g` on `omega_rad_s` (positive frequencies; the negative
/// branch is the mirror image).
pub fn nyquist(g: &impl FreqResponse, omega_rad_s: &[f64]) -> NyquistData {
    let v: Vec<Complex64> = omega_rad_s.iter().map(|&w| g.freq_response(w)).collect();
    NyquistData {
        omega_rad_s: omega_rad_s.to_vec(),
        re: v.iter().map(|z| z.re).collect(),
        im: v.iter().map(|z| z.im).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 21, item 10: an infinite or huge phase jump does not hang the
    /// unwrapping (its 2 pi loop never ended on inf).
    #[test]
    // Regression test from issue 21.
    fn unwrap_ends_on_infinite_and_huge_jumps() {
        let mut p = [0.0, f64::INFINITY, 1.0, 1e300, f64::NAN, 0.5];
        unwrap_phase_rad(&mut p);
        assert_eq!(p[0], 0.0);
        assert!(p[1].is_infinite());
        assert!(p.iter().skip(2).take(2).all(|v| v.is_finite()));
    }

    #[test]
    fn delay_phase_is_exact_and_unwrapped() {
        let g = TransferFunction::pure_delay(0.5).unwrap();
        let w = logspace(0.1, 100.0, 2000).unwrap();
        let b = bode(&g, &w);
        for (wi, (m, p)) in w.iter().zip(b.mag_db.iter().zip(&b.phase_deg)) {
            assert!(m.abs() < 1e-12);
            // Unwrapped phase equals -w tau exactly (round-off of arg only).
            assert!((p + (wi * 0.5).to_degrees()).abs() < 1e-9, "{wi}: {p}");
        }
    }

    #[test]
    fn logspace_checks() {
        assert!(logspace(0.0, 1.0, 10).is_err());
        assert!(logspace(1.0, 1.0, 10).is_err());
        let v = logspace(1.0, 100.0, 3).unwrap();
        assert!((v[1] - 10.0).abs() < 1e-12);
    }
}
