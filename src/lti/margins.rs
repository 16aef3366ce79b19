//! Stability margins (all crossovers, like MATLAB `allmargin`), delay margin,
//! and peaks of the sensitivity functions.
//!
//! Crossings are found on the exact frequency response (delayed loops are not
//! rational): an adaptive logarithmic grid (50 points/decade, each interval
//! split until the phase moves < 0.2 rad and the log-magnitude < 0.2 between
//! neighbours) brackets every sign change, and bisection on `log w` refines it
//! to a relative 1e-13 (at most 16 halvings per base interval and 200 000
//! extra evaluations in all). A crossing that only touches (no sign change)
//! is not reported.
//!
//! Conventions (python-control `stability_margins`):
//! - Phase margin at a gain crossover `|L(j w_gc)| = 1`:
//!   `PM = (arg L mod 360 deg) - 180 deg`, in [-180, 180).
//! - Gain margin at a phase crossover (`Im L = 0`, `Re L < 0`):
//!   `GM = 1/|L(j w_pc)|`; `GM < 1` (negative dB) is a gain-*reduction*
//!   margin: the loop goes unstable if its gain drops by that factor.
//! - Delay margin at a gain crossover: the extra dead time that brings that
//!   crossover onto -180 deg, `DM = PM_rad / w_gc` if `PM >= 0`, else
//!   `(PM_rad + 2 pi) / w_gc`; always >= 0.
//! - Headline values: the gain margin closest to 1 in log scale
//!   (`min |ln GM|`), the phase margin smallest in magnitude, the smallest
//!   delay margin. No crossing: margin `inf`, frequency `NaN`.
//!
//! Only crossings strictly inside `(w_min, w_max)` are found (python-control
//! also reports a real-axis crossing at `w = 0`; here `w_min > 0`).
//! These are margins of the open loop `L` given; whether the closed loop is
//! stable (encirclements) is not checked here.

use num_complex::Complex64;
use serde::Serialize;

use super::freq::check_range;
use super::{FreqResponse, LtiError, TransferFunction};

/// One gain crossover (`|L(j w)| = 1`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GainCrossover {
    /// Crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// Phase margin, deg, in [-180, 180).
    pub phase_margin_deg: f64,
    /// Delay margin, s (>= 0).
    pub delay_margin_s: f64,
}

/// One phase crossover (`arg L(j w) = -180 deg mod 360`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseCrossover {
    /// Crossover frequency, rad/s.
    pub omega_rad_s: f64,
    /// Gain margin as a ratio `1/|L|` (< 1: gain-reduction margin).
    pub gain_margin: f64,
    /// Gain margin in dB, `20 log10 GM` (negative: reduction margin).
    pub gain_margin_db: f64,
}

/// All crossovers and the headline margins of an open loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityMargins {
    /// Headline gain margin (ratio), closest to 1 in log scale; `inf` if none.
    pub gain_margin: f64,
    /// Headline gain margin in dB; `inf` if none.
    pub gain_margin_db: f64,
    /// Frequency of the headline gain margin, rad/s; `NaN` if none.
    pub w_pc_rad_s: f64,
    /// Headline phase margin, deg (smallest in magnitude); `inf` if none.
    pub phase_margin_deg: f64,
    /// Frequency of the headline phase margin, rad/s; `NaN` if none.
    pub w_gc_rad_s: f64,
    /// Smallest delay margin, s; `inf` if no gain crossover.
    pub delay_margin_s: f64,
    /// Gain-crossover frequency of the smallest delay margin, rad/s; `NaN` if none.
    pub w_dm_rad_s: f64,
    /// Sensitivity peak `Ms = max |1/(1 + L)|` over the range.
    pub ms: f64,
    /// Frequency of `Ms`, rad/s.
    pub w_ms_rad_s: f64,
    /// Every gain crossover in the range, by increasing frequency.
    pub gain_crossovers: Vec<GainCrossover>,
    /// Every phase crossover in the range, by increasing frequency.
    pub phase_crossovers: Vec<PhaseCrossover>,
}

impl StabilityMargins {
    /// The two-sided gain margins a robustness table reports: the smallest
    /// upper margin (over the phase crossovers whose gain margin is above
    /// one) and the largest gain-reduction margin (over those below one),
    /// in dB; `inf` / `-inf` where no crossover is on that side. A loop can
    /// have both (a conditionally stable loop, or one with a lower limit
    /// from a non-minimum-phase zero), and the headline
    /// [`StabilityMargins::gain_margin_db`] keeps only the one closest to
    /// 0 dB.
    pub fn gain_margins_db(&self) -> (f64, f64) {
        let up = self
            .phase_crossovers
            .iter()
            .filter(|p| p.gain_margin > 1.0)
            .map(|p| p.gain_margin_db)
            .fold(f64::INFINITY, f64::min);
        let low = self
            .phase_crossovers
            .iter()
            .filter(|p| p.gain_margin < 1.0)
            .map(|p| p.gain_margin_db)
            .fold(f64::NEG_INFINITY, f64::max);
        (up, low)
    }
}

/// A peak `max |F(j w)|` and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// The peak magnitude (absolute, not dB).
    pub value: f64,
    /// Its frequency, rad/s (an end of the range if the magnitude is still
    /// rising there).
    pub omega_rad_s: f64,
}

const PTS_PER_DECADE: f64 = 50.0;
const MAX_DPHASE_RAD: f64 = 0.2;
const MAX_DLOGMAG: f64 = 0.2;
const MAX_DEPTH: u32 = 16;
/// Cap on extra evaluations of the adaptive grid (guards against noise-level
/// responses such as an exactly cancelled `S'_ff,r`, whose phase is random).
const MAX_EXTRA_EVALS: usize = 200_000;

/// Adaptive log grid: returns (w, F(jw)) samples, increasing in w.
fn adaptive_samples(f: &impl FreqResponse, w_min: f64, w_max: f64) -> Vec<(f64, Complex64)> {
    let decades = (w_max / w_min).log10();
    let n = ((decades * PTS_PER_DECADE).ceil() as usize).max(8);
    let (a, b) = (w_min.ln(), w_max.ln());
    let mut out = Vec::with_capacity(n * 2);
    let mut budget = MAX_EXTRA_EVALS;
    let mut prev_w = w_min;
    let mut prev_v = f.freq_response(w_min);
    out.push((prev_w, prev_v));
    for i in 1..=n {
        let w = if i == n {
            w_max
        } else {
            (a + (b - a) * i as f64 / n as f64).exp()
        };
        let v = f.freq_response(w);
        refine(f, (prev_w, prev_v), (w, v), 0, &mut budget, &mut out);
        out.push((w, v));
        prev_w = w;
        prev_v = v;
    }
    out
}

fn needs_split(v0: Complex64, v1: Complex64) -> bool {
    let n0 = v0.norm();
    let n1 = v1.norm();
    if !(n0.is_finite() && n1.is_finite()) || n0 == 0.0 || n1 == 0.0 {
        return false;
    }
    let dphase = (v1 / v0).arg().abs();
    let dmag = (n1 / n0).ln().abs();
    dphase > MAX_DPHASE_RAD || dmag > MAX_DLOGMAG
}

/// Inserts midpoints (in log w) strictly between (w0, v0) and (w1, v1).
fn refine(
    f: &impl FreqResponse,
    (w0, v0): (f64, Complex64),
    (w1, v1): (f64, Complex64),
    depth: u32,
    budget: &mut usize,
    out: &mut Vec<(f64, Complex64)>,
) {
    if depth >= MAX_DEPTH || *budget == 0 || !needs_split(v0, v1) {
        return;
    }
    *budget -= 1;
    let wm = (w0 * w1).sqrt();
    let vm = f.freq_response(wm);
    refine(f, (w0, v0), (wm, vm), depth + 1, budget, out);
    out.push((wm, vm));
    refine(f, (wm, vm), (w1, v1), depth + 1, budget, out);
}

/// Bisection on log w for a sign change of `g` in [a, b] (g(a) g(b) <= 0).
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut ga = g(a);
    if ga == 0.0 {
        return a;
    }
    for _ in 0..200 {
        let m = (a * b).sqrt();
        if (b - a) <= 1e-13 * m {
            return m;
        }
        let gm = g(m);
        if gm == 0.0 {
            return m;
        }
        if (gm > 0.0) == (ga > 0.0) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    (a * b).sqrt()
}

/// All gain and phase crossovers of the open loop `l` in `[w_min, w_max]`,
/// the delay margins and the headline margins (see the module docs for the
/// conventions), plus `Ms`.
///
/// # Errors
/// [`LtiError::InvalidArgument`] unless `0 < w_min < w_max` (finite).
///
/// # Examples
/// ```
/// use imcpitch::lti::{all_margins, TransferFunction};
/// // L = e^{-s}/s: |L| = 1 at w = 1, PM = 90 - 57.3 deg, delay margin PM_rad / 1 = pi/2 - 1 s.
/// let l = TransferFunction::from_descending(&[1.0], &[1.0, 0.0], 1.0).unwrap();
/// let m = all_margins(&l, 1e-2, 1e2).unwrap();
/// approx::assert_relative_eq!(m.w_gc_rad_s, 1.0, max_relative = 1e-10);
/// approx::assert_relative_eq!(m.phase_margin_deg, 90.0 - 1f64.to_degrees(), max_relative = 1e-9);
/// approx::assert_relative_eq!(m.delay_margin_s, std::f64::consts::FRAC_PI_2 - 1.0, max_relative = 1e-9);
/// ```
pub fn all_margins(
    l: &impl FreqResponse,
    w_min: f64,
    w_max: f64,
) -> Result<StabilityMargins, LtiError> {
    check_range(w_min, w_max)?;
    let samples = adaptive_samples(l, w_min, w_max);
    let logmag = |w: f64| l.freq_response(w).norm().ln();
    let imag = |w: f64| l.freq_response(w).im;
    let mut gcs = Vec::new();
    let mut pcs = Vec::new();
    for win in samples.windows(2) {
        let (w0, v0) = win[0];
        let (w1, v1) = win[1];
        let (m0, m1) = (v0.norm().ln(), v1.norm().ln());
        if m0.is_finite() && m1.is_finite() && ((m0 < 0.0) != (m1 < 0.0) || m0 == 0.0) {
            let w = if m0 == 0.0 {
                w0
            } else {
                bisect(logmag, w0, w1)
            };
            let v = l.freq_response(w);
            let pm = v.arg().to_degrees().rem_euclid(360.0) - 180.0;
            let pm_rad = pm.to_radians();
            let dm = if pm >= 0.0 {
                pm_rad / w
            } else {
                (pm_rad + 2.0 * std::f64::consts::PI) / w
            };
            gcs.push(GainCrossover {
                omega_rad_s: w,
                phase_margin_deg: pm,
                delay_margin_s: dm,
            });
        }
        let (i0, i1) = (v0.im, v1.im);
        if (i0 < 0.0) != (i1 < 0.0) || i0 == 0.0 {
            // Only sign changes on the negative real axis side are candidates.
            if v0.re < 0.0 || v1.re < 0.0 {
                let w = if i0 == 0.0 { w0 } else { bisect(imag, w0, w1) };
                let v = l.freq_response(w);
                if v.re < 0.0 && v.norm().is_finite() {
                    let gm = 1.0 / v.norm();
                    pcs.push(PhaseCrossover {
                        omega_rad_s: w,
                        gain_margin: gm,
                        gain_margin_db: 20.0 * gm.log10(),
                    });
                }
            }
        }
    }
    // Remove duplicates (a crossing exactly on a grid point can be found twice).
    gcs.dedup_by(|a, b| (a.omega_rad_s - b.omega_rad_s).abs() <= 1e-12 * b.omega_rad_s);
    pcs.dedup_by(|a, b| (a.omega_rad_s - b.omega_rad_s).abs() <= 1e-12 * b.omega_rad_s);

    let mut out = StabilityMargins {
        gain_margin: f64::INFINITY,
        gain_margin_db: f64::INFINITY,
        w_pc_rad_s: f64::NAN,
        phase_margin_deg: f64::INFINITY,
        w_gc_rad_s: f64::NAN,
        delay_margin_s: f64::INFINITY,
        w_dm_rad_s: f64::NAN,
        ms: f64::NAN,
        w_ms_rad_s: f64::NAN,
        gain_crossovers: Vec::new(),
        phase_crossovers: Vec::new(),
    };
    if let Some(p) = pcs.iter().min_by(|a, b| {
        a.gain_margin
            .ln()
            .abs()
            .total_cmp(&b.gain_margin.ln().abs())
    }) {
        out.gain_margin = p.gain_margin;
        out.gain_margin_db = p.gain_margin_db;
        out.w_pc_rad_s = p.omega_rad_s;
    }
    if let Some(g) = gcs.iter().min_by(|a, b| {
        a.phase_margin_deg
            .abs()
            .total_cmp(&b.phase_margin_deg.abs())
    }) {
        out.phase_margin_deg = g.phase_margin_deg;
        out.w_gc_rad_s = g.omega_rad_s;
    }
    if let Some(g) = gcs
        .iter()
        .min_by(|a, b| a.delay_margin_s.total_cmp(&b.delay_margin_s))
    {
        out.delay_margin_s = g.delay_margin_s;
        out.w_dm_rad_s = g.omega_rad_s;
    }
    let ms = peak_of(|w| 1.0 / (1.0 + l.freq_response(w)), w_min, w_max);
    out.ms = ms.value;
    out.w_ms_rad_s = ms.omega_rad_s;
    out.gain_crossovers = gcs;
    out.phase_crossovers = pcs;
    Ok(out)
}

/// A frequency range suited to a transfer function: three decades below the
/// smallest and above the largest non-zero pole/zero magnitude (default
/// [1e-3, 1e3] rad/s without any), extended to `100/delay_s` for a delay.
///
/// # Errors
/// Root-finder failure.
pub fn default_frequency_range(g: &TransferFunction) -> Result<(f64, f64), LtiError> {
    let mut r: Vec<f64> = g
        .poles()?
        .into_iter()
        .chain(g.zeros()?)
        .map(|z| z.norm())
        .filter(|&m| m > 0.0)
        .collect();
    r.sort_by(f64::total_cmp);
    let (mut lo, mut hi) = match (r.first(), r.last()) {
        (Some(&a), Some(&b)) => (a * 1e-3, b * 1e3),
        _ => (1e-3, 1e3),
    };
    if g.delay_s() > 0.0 {
        hi = hi.max(100.0 / g.delay_s());
        lo = lo.min(1e-2 / g.delay_s());
    }
    Ok((lo, hi))
}

/// [`all_margins`] of a transfer function on [`default_frequency_range`].
///
/// # Errors
/// Root-finder failure.
pub fn margins(l: &TransferFunction) -> Result<StabilityMargins, LtiError> {
    let (lo, hi) = default_frequency_range(l)?;
    all_margins(l, lo, hi)
}

fn peak_of(f: impl Fn(f64) -> Complex64, w_min: f64, w_max: f64) -> Peak {
    let samples = adaptive_samples(&f, w_min, w_max);
    // NaN samples (0/0, e.g. a cancelled pole-zero pair on the axis) are
    // skipped; a NaN first sample must not hide the peak (every `x > NaN`
    // is false). All-NaN gives NaN.
    let mut imax = 0;
    for (i, (_, v)) in samples.iter().enumerate() {
        let best = samples[imax].1.norm();
        if v.norm() > best || (best.is_nan() && !v.norm().is_nan()) {
            imax = i;
        }
    }
    let n = samples.len();
    if imax == 0 || imax == n - 1 {
        return Peak {
            value: samples[imax].1.norm(),
            omega_rad_s: samples[imax].0,
        };
    }
    // Golden-section search on log w in the bracketing interval.
    let mag = |x: f64| f(x.exp()).norm();
    let (mut a, mut b) = (samples[imax - 1].0.ln(), samples[imax + 1].0.ln());
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - gr * (b - a);
    let mut d = a + gr * (b - a);
    let (mut fc, mut fd) = (mag(c), mag(d));
    for _ in 0..100 {
        if (b - a).abs() < 1e-12 {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = mag(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = mag(d);
        }
    }
    let x = polish_peak(&mag, 0.5 * (a + b));
    let v = mag(x);
    if v >= samples[imax].1.norm() {
        Peak {
            value: v,
            omega_rad_s: x.exp(),
        }
    } else {
        Peak {
            value: samples[imax].1.norm(),
            omega_rad_s: samples[imax].0,
        }
    }
}

/// Polishes the golden-section maximiser `x` of `mag` (log frequency): a
/// flat maximum pins `x` down only to `~sqrt(eps)` from the magnitude, but
/// to `~eps^(2/3)` as the zero of the central difference
/// `mag(x + h) - mag(x - h)`, `h = 4e-6` (about `eps^(1/3)`), found by the
/// secant method. The polished point replaces `x` only when it stays within
/// `1e-5` of it (the golden bracket holds the maximum to far better) and its
/// magnitude is not below `mag(x)` by more than round-off.
fn polish_peak(mag: &impl Fn(f64) -> f64, x: f64) -> f64 {
    const H: f64 = 4e-6;
    let dm = |t: f64| mag(t + H) - mag(t - H);
    let (mut x0, mut x1) = (x - 1e-7, x + 1e-7);
    let (mut g0, mut g1) = (dm(x0), dm(x1));
    for _ in 0..30 {
        if !(g1.is_finite() && g0.is_finite()) || g1 == g0 {
            break;
        }
        let x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
        // (also catches a NaN step)
        if (x2 - x).abs() > 1e-5 || x2.is_nan() {
            return x;
        }
        (x0, g0) = (x1, g1);
        x1 = x2;
        g1 = dm(x1);
        if (x1 - x0).abs() <= 1e-14 * x1.abs().max(1.0) {
            break;
        }
    }
    let (m, m1) = (mag(x), mag(x1));
    if m1.is_finite() && m1 >= m * (1.0 - 4.0 * f64::EPSILON) {
        x1
    } else {
        x
    }
}

/// `max |F(j w)|` over `[w_min, w_max]` (adaptive grid + golden-section refinement).
///
/// Frequencies where `F` is NaN are skipped (`NaN` only if it is NaN
/// everywhere); a pole on the axis gives `inf`.
///
/// # Errors
/// [`LtiError::InvalidArgument`] for a bad range.
pub fn peak(f: &impl FreqResponse, w_min: f64, w_max: f64) -> Result<Peak, LtiError> {
    check_range(w_min, w_max)?;
    Ok(peak_of(|w| f.freq_response(w), w_min, w_max))
}

/// Sensitivity peak `Ms = max |S(jw)|`, `S = 1/(1 + L)`.
///
/// # Errors
/// Bad range.
pub fn sensitivity_peak(l: &impl FreqResponse, w_min: f64, w_max: f64) -> Result<Peak, LtiError> {
    check_range(w_min, w_max)?;
    Ok(peak_of(|w| 1.0 / (1.0 + l.freq_response(w)), w_min, w_max))
}

/// Complementary-sensitivity peak `Mt = max |T(jw)|`, `T = L/(1 + L)`.
///
/// # Errors
/// Bad range.
pub fn complementary_peak(l: &impl FreqResponse, w_min: f64, w_max: f64) -> Result<Peak, LtiError> {
    check_range(w_min, w_max)?;
    Ok(peak_of(
        |w| {
            let v = l.freq_response(w);
            v / (1.0 + v)
        },
        w_min,
        w_max,
    ))
}

/// Peak of the feedforward sensitivity of the 2-DoF structure.
///
/// # Formula
/// ```text
/// S'_ff,r(jw) = K_pf,r(jw) - G(jw) K_ff,r(jw)      Ref: [Paper, eq. (10)]
/// ```
/// (`|S'_ff,r| < 1` means the feedforward improves on feedback alone.)
///
/// # Errors
/// Bad range.
pub fn feedforward_sensitivity_peak(
    g: &impl FreqResponse,
    k_pf: &impl FreqResponse,
    k_ff: &impl FreqResponse,
    w_min: f64,
    w_max: f64,
) -> Result<Peak, LtiError> {
    check_range(w_min, w_max)?;
    Ok(peak_of(
        |w| k_pf.freq_response(w) - g.freq_response(w) * k_ff.freq_response(w),
        w_min,
        w_max,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-sided gain margins: phase crossovers at gain margins 0.5,
    /// 0.25, 2 and 4 give the least upper margin (2, +6.02 dB) and the
    /// greatest reduction margin (0.5, -6.02 dB); one side missing is
    /// `inf` or `-inf`.
    #[test]
    fn gain_margins_take_the_nearest_crossover_on_each_side() {
        let pc = |gm: f64| PhaseCrossover {
            omega_rad_s: 1.0,
            gain_margin: gm,
            gain_margin_db: 20.0 * gm.log10(),
        };
        let mut m = StabilityMargins {
            gain_margin: 2.0,
            gain_margin_db: 20.0 * 2f64.log10(),
            w_pc_rad_s: 1.0,
            phase_margin_deg: 45.0,
            w_gc_rad_s: 1.0,
            delay_margin_s: 0.5,
            w_dm_rad_s: 1.0,
            ms: 2.0,
            w_ms_rad_s: 1.0,
            gain_crossovers: vec![],
            phase_crossovers: vec![pc(0.5), pc(0.25), pc(2.0), pc(4.0)],
        };
        let (up, low) = m.gain_margins_db();
        approx::assert_relative_eq!(up, 20.0 * 2f64.log10(), max_relative = 1e-12);
        approx::assert_relative_eq!(low, 20.0 * 0.5f64.log10(), max_relative = 1e-12);
        m.phase_crossovers = vec![pc(3.0)];
        assert_eq!(m.gain_margins_db().1, f64::NEG_INFINITY);
        m.phase_crossovers = vec![pc(0.1)];
        assert_eq!(m.gain_margins_db().0, f64::INFINITY);
    }

    #[test]
    fn peak_skips_a_nan_first_sample() {
        // NaN at w_min only; |F| = 1/(1 + (w - 3)^2) elsewhere peaks at 1, w = 3.
        let f = |w: f64| {
            if w == 0.1 {
                Complex64::new(f64::NAN, 0.0)
            } else {
                Complex64::new(1.0 / (1.0 + (w - 3.0) * (w - 3.0)), 0.0)
            }
        };
        let p = peak(&f, 0.1, 10.0).unwrap();
        // The top is quadratic: |F| differs from 1 by ~dw^2, so the value is
        // exact to round-off while the location is only resolvable to
        // ~sqrt(eps) ~ 1e-8 relative; 1e-5 leaves margin for the grid.
        approx::assert_relative_eq!(p.value, 1.0, max_relative = 1e-12);
        approx::assert_relative_eq!(p.omega_rad_s, 3.0, max_relative = 1e-5);
    }

    #[test]
    fn no_crossing_gives_inf_nan() {
        // L = 0.5/(s+1): |L| < 1, phase > -90: no crossing at all.
        let l = TransferFunction::from_descending(&[0.5], &[1.0, 1.0], 0.0).unwrap();
        let m = all_margins(&l, 1e-3, 1e3).unwrap();
        assert!(m.gain_margin.is_infinite() && m.w_pc_rad_s.is_nan());
        assert!(m.phase_margin_deg.is_infinite() && m.w_gc_rad_s.is_nan());
        assert!(m.delay_margin_s.is_infinite());
        assert!(m.gain_crossovers.is_empty() && m.phase_crossovers.is_empty());
    }

    #[test]
    fn bad_range() {
        let l = TransferFunction::integrator();
        assert!(all_margins(&l, -1.0, 1.0).is_err());
        assert!(all_margins(&l, 1.0, f64::NAN).is_err());
    }
}
