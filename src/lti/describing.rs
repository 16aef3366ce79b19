//! Describing functions of the command path's nonlinearities: what a
//! sinusoid of a given amplitude sees through them, to first harmonic.
//!
//! # Hysteresis (backlash)
//! A surface with a hysteresis band `b` (JSBSim's `hysteresis_width`:
//! the output holds until the input has moved `b/2` past it) driven by
//! `x = A sin(wt)` answers with a first harmonic `N(A) x` shifted in
//! phase. With `h = b/2` and `r = h / A < 1`, the classical result is
//! ```text
//! Re N = (1/pi) [ pi/2 + asin(1 - 2r) + 2 (1 - 2r) sqrt(r (1 - r)) ]
//! Im N = -(4/pi) r (1 - r)
//! ```
//! and for `A <= h` the output does not move at all (no first harmonic:
//! the loop is open). The phase lag `-arg N` is what a loop through the
//! band loses at that amplitude: 16.5 deg at `A = 4h` (a peak-to-peak of
//! four bands), 6.9 deg at ten bands, 3.5 deg at twenty.

use num_complex::Complex64;

/// The hysteresis describing function `N(A)` of the band `band` at the
/// input amplitude `amplitude` (module docs); `None` when the output does
/// not move (`amplitude <= band / 2`, or a non-finite input).
pub fn hysteresis_describing_function(band: f64, amplitude: f64) -> Option<Complex64> {
    if !(band.is_finite() && amplitude.is_finite() && band >= 0.0 && amplitude > 0.0) {
        return None;
    }
    let r = 0.5 * band / amplitude;
    if r >= 1.0 {
        return None;
    }
    let c = 1.0 - 2.0 * r;
    let re = (std::f64::consts::FRAC_PI_2 + c.asin() + 2.0 * c * (r * (1.0 - r)).sqrt())
        / std::f64::consts::PI;
    let im = -4.0 / std::f64::consts::PI * r * (1.0 - r);
    Some(Complex64::new(re, im))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// JSBSim's hysteresis law stepped over a sine, its first harmonic by
    /// quadrature over the second period (the first settles the state).
    fn first_harmonic(band: f64, amplitude: f64) -> Complex64 {
        let n = 200_000;
        let h = 0.5 * band;
        let mut y = 0.0f64;
        let (mut a, mut b) = (0.0, 0.0);
        for k in 0..2 * n {
            let th = std::f64::consts::TAU * k as f64 / n as f64;
            let x = amplitude * th.sin();
            if x > y + h {
                y = x - h;
            } else if x < y - h {
                y = x + h;
            }
            if k >= n {
                a += y * th.sin();
                b += y * th.cos();
            }
        }
        let scale = 2.0 / n as f64 / amplitude;
        Complex64::new(a * scale, b * scale)
    }

    #[test]
    fn matches_the_stepped_hysteresis_law() {
        for ratio in [2.2, 3.0, 4.0, 10.0, 20.0, 100.0] {
            let band = 0.1;
            let amplitude = 0.5 * ratio * band;
            let n = hysteresis_describing_function(band, amplitude).unwrap();
            let m = first_harmonic(band, amplitude);
            assert!((n - m).norm() < 1e-4, "{ratio}: {n} vs {m}");
        }
        // The figures of the module docs.
        for (pp_bands, lag_deg) in [(4.0, 16.5), (10.0, 6.9), (20.0, 3.5)] {
            let n = hysteresis_describing_function(1.0, 0.5 * pp_bands).unwrap();
            assert!(
                (-n.arg().to_degrees() - lag_deg).abs() < 0.05,
                "{pp_bands}: {n}"
            );
        }
    }

    #[test]
    fn no_band_passes_and_a_small_signal_does_not_move_it() {
        let n = hysteresis_describing_function(0.0, 0.3).unwrap();
        assert!((n - Complex64::new(1.0, 0.0)).norm() < 1e-15);
        assert_eq!(hysteresis_describing_function(0.1, 0.05), None);
        assert_eq!(hysteresis_describing_function(0.1, 0.04), None);
        assert_eq!(hysteresis_describing_function(0.1, f64::NAN), None);
    }
}
