//! Step-response metrics (python-control `step_info` definitions), the
//! zero-crossing time `T_zc` of non-minimum-phase responses, and the
//! steady-state error.
//!
//! Definitions, with `y_ss` the steady-state value and `sgn = sign(y_ss)`
//! (so that negative steps are measured the same way), `z(t) = sgn y(t)`:
//! - Rise time: time from the first instant `z >= 10 % |y_ss|` to the first
//!   instant `z >= 90 % |y_ss|` (limits configurable).
//! - Settling time: the last instant `|y/y_ss - 1|` leaves the band
//!   (default 2 %), i.e. the response stays inside the band afterwards;
//!   `t[0]` if it never leaves, NaN if it is outside at the last sample.
//! - Settling min / max: min / max of `y` after the rise-time upper instant.
//! - Overshoot %: `100 (max z - |y_ss|) / |y_ss|` if positive, else 0.
//! - Undershoot %: `100 |min z| / |y_ss|` if `min z < 0` (the response first
//!   moves the wrong way, as non-minimum-phase ones do), else 0.
//! - Peak: `max |y|` and its time.
//! - Overshoot peak / undershoot peak: the extreme values of `y` in the
//!   direction of `y_ss` and against it (0 if there is no undershoot), in
//!   the units of `y` (Table 2 of the paper reports these in rad).
//! - `T_zc`: the time of the last crossing of `z` from `< 0` to `> 0` after
//!   which `z` stays positive; NaN if `z` never goes negative or ends `<= 0`.
//!
//! Difference from python-control: by default crossing instants (rise,
//! settling, `T_zc`) are linearly interpolated between samples instead of
//! taken at a sample, so that the metrics converge with the sample time as
//! `O(dt^2)`; `interpolate: false` gives python-control's sample instants.
//! Undefined values (zero or non-finite `y_ss`, no samples) are NaN.

use serde::Serialize;

use super::TimeResponse;

/// Options of [`step_info`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfoOptions {
    /// Settling band as a fraction of `|y_ss|` (default 0.02).
    pub settling_band: f64,
    /// Rise-time limits as fractions of `y_ss` (default (0.1, 0.9)).
    pub rise_limits: (f64, f64),
    /// Steady-state value; `None` uses the last sample.
    pub steady_state: Option<f64>,
    /// Interpolate crossing instants linearly between samples (default
    /// `true`); `false` takes them at samples exactly as python-control does.
    pub interpolate: bool,
}

impl Default for StepInfoOptions {
    fn default() -> Self {
        Self {
            settling_band: 0.02,
            rise_limits: (0.1, 0.9),
            steady_state: None,
            interpolate: true,
        }
    }
}

/// Step-response characteristics (see the module docs for the definitions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepInfo {
    /// 10-90 % rise time, s.
    pub rise_time_s: f64,
    /// Settling time into the band, s.
    pub settling_time_s: f64,
    /// Minimum of `y` after the rise.
    pub settling_min: f64,
    /// Maximum of `y` after the rise.
    pub settling_max: f64,
    /// Overshoot, % of `|y_ss|`.
    pub overshoot_pct: f64,
    /// Undershoot, % of `|y_ss|`.
    pub undershoot_pct: f64,
    /// `max |y|`.
    pub peak: f64,
    /// Time of `max |y|`, s.
    pub peak_time_s: f64,
    /// Extreme of `y` in the direction of `y_ss` (units of `y`).
    pub overshoot_peak: f64,
    /// Extreme of `y` against `y_ss` (units of `y`, 0 without undershoot).
    pub undershoot_peak: f64,
    /// Zero-crossing time `T_zc`, s (NaN without undershoot).
    pub zero_crossing_time_s: f64,
    /// The steady-state value used.
    pub steady_state: f64,
}

impl StepInfo {
    fn nan(yss: f64) -> Self {
        Self {
            rise_time_s: f64::NAN,
            settling_time_s: f64::NAN,
            settling_min: f64::NAN,
            settling_max: f64::NAN,
            overshoot_pct: f64::NAN,
            undershoot_pct: f64::NAN,
            peak: f64::NAN,
            peak_time_s: f64::NAN,
            overshoot_peak: f64::NAN,
            undershoot_peak: f64::NAN,
            zero_crossing_time_s: f64::NAN,
            steady_state: yss,
        }
    }
}

/// Linear interpolation of the instant where `g` (affine in y) crosses 0
/// between samples i-1 and i.
fn interp(t: &[f64], g0: f64, g1: f64, i: usize, on: bool) -> f64 {
    if !on || i == 0 || g1 == g0 {
        return t[i];
    }
    t[i - 1] + (t[i] - t[i - 1]) * (-g0) / (g1 - g0)
}

/// Step-response metrics of `resp` (see the module docs).
///
/// # Examples
/// ```
/// use imcpitch::lti::{step_info, step_response, StepInfoOptions, TransferFunction};
/// // python-control's docstring example: (1 - s)/(s^2 + s + 1); on a fine
/// // grid the overshoot is the exact 20.87 % (python-control's coarse grid: 20.85 %).
/// let g = TransferFunction::from_descending(&[-1.0, 1.0], &[1.0, 1.0, 1.0], 0.0).unwrap();
/// let r = step_response(&g, 30.0, 1e-3).unwrap();
/// let i = step_info(&r, &StepInfoOptions { steady_state: Some(1.0), ..Default::default() });
/// approx::assert_relative_eq!(i.overshoot_pct, 20.871, epsilon = 1e-3);
/// ```
pub fn step_info(resp: &TimeResponse, opts: &StepInfoOptions) -> StepInfo {
    let t = &resp.t_s;
    let y = &resp.y;
    let n = t.len().min(y.len());
    let yss = opts
        .steady_state
        .unwrap_or_else(|| y.get(n.wrapping_sub(1)).copied().unwrap_or(f64::NAN));
    if n == 0 || !yss.is_finite() || yss == 0.0 {
        return StepInfo::nan(yss);
    }
    let sgn = yss.signum();
    let a = yss.abs();
    let z = |i: usize| sgn * y[i];

    // Rise time.
    let first_at = |frac: f64| -> Option<(usize, f64)> {
        let lvl = frac * a;
        (0..n).find(|&i| z(i) - lvl >= 0.0).map(|i| {
            let g1 = z(i) - lvl;
            let g0 = if i > 0 { z(i - 1) - lvl } else { g1 };
            (i, interp(t, g0, g1, i, opts.interpolate))
        })
    };
    let lo = first_at(opts.rise_limits.0);
    let hi = first_at(opts.rise_limits.1);
    let rise_time_s = match (lo, hi) {
        (Some((_, tl)), Some((_, th))) => th - tl,
        _ => f64::NAN,
    };

    // Settling time: last sample outside the band.
    let band = opts.settling_band;
    let err = |i: usize| (y[i] / yss - 1.0).abs() - band;
    let settling_time_s = match (0..n).rev().find(|&i| err(i) >= 0.0) {
        None => t[0],
        Some(i) if i + 1 >= n => f64::NAN,
        Some(i) => interp(t, err(i), err(i + 1), i + 1, opts.interpolate),
    };

    let (settling_min, settling_max) = match hi {
        Some((ih, _)) => y[ih..n]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(mn, mx), &v| {
                (mn.min(v), mx.max(v))
            }),
        None => (f64::NAN, f64::NAN),
    };

    let (mut zmax, mut zmin) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut ipk = 0;
    for i in 0..n {
        zmax = zmax.max(z(i));
        zmin = zmin.min(z(i));
        if y[i].abs() > y[ipk].abs() {
            ipk = i;
        }
    }
    let overshoot_pct = ((zmax - a) / a * 100.0).max(0.0);
    let undershoot_pct = if zmin < 0.0 { -zmin / a * 100.0 } else { 0.0 };

    // T_zc: last crossing from negative to positive, if z stays > 0 after it.
    let zero_crossing_time_s = if zmin >= 0.0 || z(n - 1) <= 0.0 {
        f64::NAN
    } else {
        match (0..n).rev().find(|&i| z(i) <= 0.0) {
            Some(i) if i + 1 < n => interp(t, z(i), z(i + 1), i + 1, opts.interpolate),
            _ => f64::NAN,
        }
    };

    StepInfo {
        rise_time_s,
        settling_time_s,
        settling_min,
        settling_max,
        overshoot_pct,
        undershoot_pct,
        peak: y[ipk].abs(),
        peak_time_s: t[ipk],
        overshoot_peak: sgn * zmax,
        undershoot_peak: if zmin < 0.0 { sgn * zmin } else { 0.0 },
        zero_crossing_time_s,
        steady_state: yss,
    }
}

/// Steady-state error `reference - y(t_end)` (last sample); NaN for an empty response.
pub fn steady_state_error(resp: &TimeResponse, reference: f64) -> f64 {
    resp.y.last().map_or(f64::NAN, |y| reference - y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_when_undefined() {
        let r = TimeResponse {
            t_s: vec![0.0, 1.0],
            y: vec![0.0, 0.0],
        };
        let i = step_info(&r, &StepInfoOptions::default());
        assert!(i.rise_time_s.is_nan() && i.overshoot_pct.is_nan());
        let e = TimeResponse {
            t_s: vec![],
            y: vec![],
        };
        assert!(step_info(&e, &StepInfoOptions::default()).peak.is_nan());
        assert!(steady_state_error(&e, 1.0).is_nan());
    }

    #[test]
    fn tzc_on_synthetic() {
        // y = -1 until t=1, crosses to + at t in (1,2), stays positive.
        let r = TimeResponse {
            t_s: vec![0.0, 1.0, 2.0, 3.0, 4.0],
            y: vec![0.0, -1.0, 1.0, 1.0, 1.0],
        };
        let i = step_info(&r, &StepInfoOptions::default());
        assert_eq!(i.zero_crossing_time_s, 1.5);
        assert_eq!(i.undershoot_peak, -1.0);
        assert_eq!(i.undershoot_pct, 100.0);
    }
}
