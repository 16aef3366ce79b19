//! Disk margins of a loop: the largest disk of simultaneous gain and phase
//! variations `f` at the loop break that the closed loop tolerates, the
//! gain and phase ranges that disk guarantees, and the realisable
//! worst-case perturbation at its critical frequency.
//!
//! # Formula
//! ```text
//! D(alpha, sigma) = { f = (1 + (1 - sigma)/2 delta) / (1 - (1 + sigma)/2 delta) : |delta| <= alpha }
//! alpha_max = 1 / max_w |S(jw) + (sigma - 1)/2|,   S = 1 / (1 + L)
//! delta_0(w) = 1 / (S(jw) + (sigma - 1)/2)         (the delta that puts a closed-loop pole at jw)
//! gains:  f(-alpha) .. f(+alpha)   (f(+alpha) = inf once (1 + sigma) alpha / 2 >= 1)
//! phase:  cos phi = (2 - alpha^2 (c1^2 + c2^2)) / (2 + 2 alpha^2 c1 c2),  c1 = (1 - sigma)/2, c2 = (1 + sigma)/2
//! ```
//! The skew `sigma` chooses the disk: `0` the balanced (symmetric) disk,
//! `1` the disk of `1/Ms` (`S`-based), `-1` that of `1/Mt`. `L` is
//! evaluated exactly (a dead time stays `e^{-j w tau}`, a sampled loop its
//! own frequency response), on the adaptive grid of [`super::peak`].
//!
//! ## References
//! - P. Seiler, A. Packard, P. Gahinet, "An introduction to disk margins",
//!   IEEE Control Systems Magazine 40(5), 78-95, 2020.
//! - J. D. Blight, R. L. Dailey, D. Gangsaas, "Practical control law design
//!   for aircraft using multivariable techniques", Int. J. Control 59(1),
//!   93-137, 1994.

use num_complex::Complex64;
use serde::Serialize;

use super::{peak, FreqResponse, LtiError, TransferFunction};

/// The disk margin of a loop and what it guarantees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DiskMargin {
    /// Disk size `alpha_max` (`inf` when `S + (sigma - 1)/2` is zero
    /// everywhere, which no real loop reaches).
    pub alpha: f64,
    /// Skew of the disk.
    pub skew: f64,
    /// Critical frequency, where the peak of `|S + (sigma - 1)/2|` is, rad/s.
    pub omega_rad_s: f64,
    /// Guaranteed lower gain factor (may be 0 or negative: any reduction).
    pub gain_low: f64,
    /// Guaranteed upper gain factor (`inf` if unbounded).
    pub gain_up: f64,
    /// `gain_low` in dB (`-inf` when it is at or below 0).
    pub gm_low_db: f64,
    /// `gain_up` in dB.
    pub gm_up_db: f64,
    /// Guaranteed phase variation, deg (applied alone, at unit gain).
    pub pm_deg: f64,
    /// The worst-case `delta` at the critical frequency (`|delta_0| = alpha`).
    #[serde(skip)]
    pub delta0: Complex64,
}

/// The gain and phase ranges the disk `D(alpha, skew)` guarantees:
/// `(gain_low, gain_up, pm_deg)` (see the module docs).
pub fn disk_gain_phase(alpha: f64, skew: f64) -> (f64, f64, f64) {
    let c1 = 0.5 * (1.0 - skew);
    let c2 = 0.5 * (1.0 + skew);
    let f = |d: f64| (1.0 + c1 * d) / (1.0 - c2 * d);
    let low = f(-alpha);
    let up = if c2 * alpha >= 1.0 {
        f64::INFINITY
    } else {
        f(alpha)
    };
    let cos = (2.0 - alpha * alpha * (c1 * c1 + c2 * c2)) / (2.0 + 2.0 * alpha * alpha * c1 * c2);
    let pm = if cos.is_finite() {
        cos.clamp(-1.0, 1.0).acos().to_degrees()
    } else {
        180.0
    };
    (low, up, pm)
}

/// The disk margin of the loop `l` over `[w_min, w_max]` with skew `skew`.
///
/// # Errors
/// [`LtiError::InvalidArgument`] for a bad range or a non-finite skew.
///
/// # Examples
/// ```
/// use imcpitch::lti::{disk_margin, TransferFunction};
/// // L = 2/(s+1): S + (-1/2) = (1 - s)/(2 (s + 3)) peaks at w -> inf: 1/2, alpha = 2.
/// let l = TransferFunction::from_descending(&[2.0], &[1.0, 1.0], 0.0).unwrap();
/// let d = disk_margin(&l, 0.0, 1e-3, 1e4).unwrap();
/// approx::assert_relative_eq!(d.alpha, 2.0, max_relative = 1e-4);
/// ```
pub fn disk_margin(
    l: &impl FreqResponse,
    skew: f64,
    w_min: f64,
    w_max: f64,
) -> Result<DiskMargin, LtiError> {
    if !skew.is_finite() {
        return Err(LtiError::InvalidArgument {
            what: "disk margin skew",
            value: skew,
            expected: "a finite skew (0 balanced, 1 S-based, -1 T-based)",
        });
    }
    let shift = 0.5 * (skew - 1.0);
    let g = |w: f64| 1.0 / (1.0 + l.freq_response(w)) + shift;
    let p = peak(&g, w_min, w_max)?;
    let alpha = 1.0 / p.value;
    let delta0 = 1.0 / g(p.omega_rad_s);
    let (gain_low, gain_up, pm_deg) = disk_gain_phase(alpha, skew);
    let db = |k: f64| {
        if k > 0.0 {
            20.0 * k.log10()
        } else {
            f64::NEG_INFINITY
        }
    };
    Ok(DiskMargin {
        alpha,
        skew,
        omega_rad_s: p.omega_rad_s,
        gain_low,
        gain_up,
        gm_low_db: db(gain_low),
        gm_up_db: db(gain_up),
        pm_deg,
        delta0,
    })
}

/// A realisable perturbation of the disk `D(alpha, skew)`: the rational,
/// stable, biproper `f(s) = (1 + c1 delta(s)) / (1 - c2 delta(s))` with
/// `delta(s) = alpha e A(s)`, `A` the first-order all-pass `(a - s)/(a + s)`
/// (`|A(jw)| = 1`) and `e = +-1`, chosen so that `delta(j omega0)` has the
/// phase of `delta0`. Inserted at the loop break with `alpha` the disk
/// margin, it puts a closed-loop pole at `j omega0` (the worst case of
/// Seiler et al., sec. "Worst-case perturbation").
///
/// # Errors
/// [`LtiError::InvalidArgument`] for a non-positive or non-finite `alpha`
/// or `omega0_rad_s`; `(1 + skew) alpha / 2 >= 1` makes `f` improper at
/// the pole `delta = 1/c2`, also refused.
pub fn disk_perturbation(
    alpha: f64,
    skew: f64,
    delta0: Complex64,
    omega0_rad_s: f64,
) -> Result<TransferFunction, LtiError> {
    if !(alpha.is_finite() && alpha > 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "disk perturbation alpha",
            value: alpha,
            expected: "a finite size > 0",
        });
    }
    if !(omega0_rad_s.is_finite() && omega0_rad_s > 0.0) {
        return Err(LtiError::InvalidArgument {
            what: "disk perturbation omega0_rad_s",
            value: omega0_rad_s,
            expected: "a finite frequency > 0",
        });
    }
    let c1 = 0.5 * (1.0 - skew);
    let c2 = 0.5 * (1.0 + skew);
    if c2 * alpha >= 1.0 {
        return Err(LtiError::InvalidArgument {
            what: "disk perturbation (1 + skew) alpha / 2",
            value: c2 * alpha,
            expected: "below 1 (the disk must not contain infinity)",
        });
    }
    // Phase of delta0 in (-pi, pi]; A(j w0) = e^{-2j atan(w0/a)} spans (-pi, 0).
    let ph = delta0.arg();
    let (e, target) = if ph <= 0.0 {
        (1.0, ph)
    } else {
        (-1.0, ph - std::f64::consts::PI)
    };
    // target = -2 atan(w0 / a) in (-pi, 0]; target 0 -> a = inf (A = 1).
    let d = alpha * e;
    if target.abs() < 1e-12 {
        return TransferFunction::gain((1.0 + c1 * d) / (1.0 - c2 * d));
    }
    let a = omega0_rad_s / (-0.5 * target).tan();
    // f = ((a + s) + c1 d (a - s)) / ((a + s) - c2 d (a - s)).
    TransferFunction::from_descending(
        &[1.0 - c1 * d, a * (1.0 + c1 * d)],
        &[1.0 + c2 * d, a * (1.0 - c2 * d)],
        0.0,
    )
}

/// The boundary of the loop values the disk `D(alpha, skew)` excludes: a
/// loop `L` tolerates every perturbation `f` of the disk only if `L(jw)`
/// never reaches `-1/f`, so the forbidden set is `{-1/f : f in D}`, here
/// traced on its edge `delta = alpha e^{j theta}`, `theta` in `[0, 2 pi)`
/// over `points` samples: `L = -(1 - c2 delta) / (1 + c1 delta)`. It crosses
/// the negative real axis at `-1/gain_up` and `-1/gain_low`, and the unit
/// circle at the phase `-180 +- pm_deg` of [`disk_gain_phase`]. A point
/// where `1 + c1 delta = 0` (a disk reaching zero gain) is infinite.
pub fn disk_exclusion_boundary(alpha: f64, skew: f64, points: usize) -> Vec<Complex64> {
    let c1 = 0.5 * (1.0 - skew);
    let c2 = 0.5 * (1.0 + skew);
    (0..points)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / points as f64;
            let d = Complex64::from_polar(alpha, th);
            -(1.0 - c2 * d) / (1.0 + c1 * d)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exclusion_boundary_meets_the_guaranteed_gains_and_phase() {
        for (alpha, skew) in [(0.5, 0.0), (0.8, 1.0), (0.6, -0.5), (0.4, 0.5)] {
            let (lo, up, pm) = disk_gain_phase(alpha, skew);
            let b = disk_exclusion_boundary(alpha, skew, 20_000);
            // Real-axis crossings (theta = 0 and pi are samples).
            approx::assert_relative_eq!(b[0].re, -1.0 / up, max_relative = 1e-12);
            approx::assert_relative_eq!(b[10_000].re, -1.0 / lo, max_relative = 1e-12);
            // The point of the boundary on the unit circle closest in
            // phase to -180 deg sits pm_deg away from it.
            let on_circle = b
                .windows(2)
                .filter(|w| (w[0].norm() - 1.0) * (w[1].norm() - 1.0) <= 0.0)
                .map(|w| {
                    let t = (1.0 - w[0].norm()) / (w[1].norm() - w[0].norm());
                    let z = w[0] + (w[1] - w[0]) * t;
                    180.0 - z.arg().to_degrees().abs()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (on_circle - pm).abs() < 1e-3,
                "{alpha} {skew}: {on_circle} vs {pm}"
            );
        }
    }

    #[test]
    fn balanced_disk_ranges() {
        // sigma = 0: gains (2 - a)/(2 + a) .. (2 + a)/(2 - a), phase 2 atan(a/2).
        let (lo, up, pm) = disk_gain_phase(0.5, 0.0);
        approx::assert_relative_eq!(lo, 1.5 / 2.5, max_relative = 1e-14);
        approx::assert_relative_eq!(up, 2.5 / 1.5, max_relative = 1e-14);
        approx::assert_relative_eq!(pm, 2.0 * 0.25f64.atan().to_degrees(), max_relative = 1e-12);
        // sigma = 1 with alpha = 1/Ms: the classical 1/(1 +- 1/Ms) bounds.
        let ms = 1.6;
        let (lo, up, pm) = disk_gain_phase(1.0 / ms, 1.0);
        approx::assert_relative_eq!(lo, 1.0 / (1.0 + 1.0 / ms), max_relative = 1e-14);
        approx::assert_relative_eq!(up, 1.0 / (1.0 - 1.0 / ms), max_relative = 1e-14);
        approx::assert_relative_eq!(
            pm,
            (2.0 * (0.5 / ms).asin()).to_degrees(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn worst_case_perturbation_puts_a_pole_on_the_axis() {
        // L = 4 e^{-0.1 s} / (s (s + 2)): at alpha_max the perturbed loop has
        // 1 + f(j w0) L(j w0) = 0.
        let l = TransferFunction::from_descending(&[4.0], &[1.0, 2.0, 0.0], 0.1).unwrap();
        for skew in [0.0, 0.5, -0.5] {
            let d = disk_margin(&l, skew, 1e-3, 1e3).unwrap();
            let f = disk_perturbation(d.alpha, skew, d.delta0, d.omega_rad_s).unwrap();
            let s = Complex64::new(0.0, d.omega_rad_s);
            let r = 1.0 + f.eval(s) * l.eval(s);
            assert!(r.norm() < 1e-9, "skew {skew}: {r}");
            // f is stable (pole at -a < 0) and the all-pass keeps |delta| = alpha.
            assert!(f.poles().unwrap().iter().all(|p| p.re < 0.0));
        }
    }
}
