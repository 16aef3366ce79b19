//! The growth-rate detector: reads one probe flight and says whether the
//! loop's dominant oscillatory mode grows, and how fast.
//!
//! # Method
//! 1. A flight that failed (envelope exit, NaN, sustained saturation) is
//!    unstable, whatever its record says.
//! 2. Over the window (the longest stretch of `[window_start_s, end]` in
//!    which nothing in the loop saturates, neither the autopilot's limiter
//!    nor the plant's clip behind the loop break
//!    ([`crate::flight::Trace::saturated_anywhere`]): the loop is linear only inside
//!    its limits; a stretch shorter than [`DetectorSettings::min_window_s`]
//!    reads as growing) the pitch rate `q` and the applied command `u_c`
//!    (relative to trim, the autopilot-rate record, decimated to about
//!    [`DetectorSettings::sample_rate_hz`]) are fitted by one sum of damped
//!    complex exponentials shared by both channels, constant and trend
//!    included ([`crate::lti::fit_modes`], the matrix pencil).
//! 3. Modes with a relative amplitude (at the window's start or end) below
//!    [`DetectorSettings::min_amplitude`] are residue of the fit. Of the
//!    others, those oscillating at `omega >= separation` are the loop's
//!    oscillatory modes, the rest (real modes, and oscillations too slow to
//!    show half a cycle in the window: the speed bleed at trim throttle,
//!    the phugoid) are the **drift**, reported and never read as loop
//!    instability.
//! 4. The reading's growth rate is that of the oscillatory mode the search
//!    follows: the significant one nearest (in log frequency) the linear
//!    prediction's critical eigenvalue at that boundary (the eigenvalue of
//!    [`crate::lti::SampledLoop`] that crosses the unit circle there, or at
//!    the nominal loop its least damped one); without a prediction, the
//!    fastest-growing one. Modes of other loops (the JSBSim plant's
//!    airspeed hold adds a lightly damped throttle mode near 3.7 rad/s) and
//!    fit residue elsewhere in the band do not decide. The probe is
//!    unstable iff that rate is positive, or the flight failed, or the
//!    oscillatory mode that dominates the window's end (the largest
//!    amplitude there, among modes present from the window's start) grows:
//!    far outside a boundary another mode may go unstable first. The
//!    largest rate of any oscillatory mode is reported beside it.
//!
//! # Resolution and bias
//! On a linear plant the flight's samples *are* a sum of the closed loop's
//! modes (the lifted sampled-data loop is linear time-invariant), so the
//! fitted rate of the critical mode is its eigenvalue's `ln |mu| / T` to
//! round-off and the detector has no bias: the searches
//! ([`super::search`]) find the eigenvalue boundary to their own tolerance
//! (tested against [`crate::lti::SampledLoop`] over the default grid). On
//! the nonlinear aircraft the rate is that of the best sum-of-modes fit to
//! a weakly nonlinear response; what remains is the loop's amplitude
//! dependence, which is what the nonlinear margins exist to show.

use serde::Serialize;

use crate::flight::{FlightFailure, Trace};
use crate::lti::{fit_modes, ModeFitOptions};

/// Settings of the detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectorSettings {
    /// Start of the fitted window, s after the probe's start.
    pub window_start_s: f64,
    /// Rate the record is decimated to before the fit, Hz (default 25 Hz).
    ///
    /// Decimation keeps a sampled sum of exponentials one (`(z^k)^n`, every
    /// growth rate unchanged; frequencies above the new Nyquist frequency,
    /// 78.5 rad/s at 25 Hz, fold), and the pencil's cost falls about with
    /// the cube of the samples (`scripts/bench-fit-modes.sh`: 6.7-8.5 ms at
    /// 50 Hz, 2.4-3.4 ms at 25 Hz for a 9.5 s record). 25 Hz was first
    /// tried with the former pencil, whose nalgebra SVD solve was
    /// inaccurate, and then the DHC-6's IMC-s nominal probe read a growing
    /// mode that is not there; with the QR/Jacobi pencil every test passes
    /// at 25 Hz, the exact referees as before (the findings of 24 December
    /// 2026, docs/findings/2026-12-24-detector-numerics.md) and the default
    /// campaign's margins move from the 50 Hz readings by at most 0.045 dB
    /// and 0.09 ms.
    pub sample_rate_hz: f64,
    /// Oscillations slower than this are drift, rad/s (at least half a
    /// cycle in the window: `pi / window` is used when larger).
    pub separation_rad_s: f64,
    /// Relative amplitude below which a mode is fit residue.
    pub min_amplitude: f64,
    /// The frequency of the mode to follow (rad/s): the linear
    /// prediction's critical eigenvalue at the boundary searched. The
    /// reading is the significant oscillatory mode nearest it (in log
    /// frequency); NaN: the fastest-growing one.
    pub track_omega_rad_s: f64,
    /// The shortest window fitted when the command saturates in the
    /// record, s (at least [`MIN_WINDOW_CYCLES`] periods of the followed
    /// mode, at most half the record after `window_start_s`); a shorter
    /// one reads as growing.
    pub min_window_s: f64,
}

/// Periods of the followed mode a window cut short by saturation must
/// still hold to be fitted.
pub const MIN_WINDOW_CYCLES: f64 = 2.0;

impl Default for DetectorSettings {
    fn default() -> Self {
        Self {
            window_start_s: 0.5,
            sample_rate_hz: 25.0,
            separation_rad_s: 0.5,
            min_amplitude: 1e-3,
            track_omega_rad_s: f64::NAN,
            min_window_s: 1.0,
        }
    }
}

/// What the detector read off one probe flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeReading {
    /// The flight's failure, if it failed.
    pub failure: Option<FlightFailure>,
    /// Growth rate of the followed oscillatory mode, 1/s (`+inf` for a
    /// failed flight, `-inf` if no oscillatory mode is left).
    pub rate_per_s: f64,
    /// Its frequency, rad/s (NaN if none).
    pub omega_rad_s: f64,
    /// The largest growth rate of any significant oscillatory mode, 1/s.
    pub max_rate_per_s: f64,
    /// Growth rate of the dominant oscillatory mode at the window's end
    /// (the largest amplitude there, among modes present from the start),
    /// 1/s.
    pub dominant_rate_per_s: f64,
    /// Growth rate of the fastest-growing drift mode, 1/s (`-inf` if none).
    pub drift_per_s: f64,
    /// Airspeed change over the probe, m/s (NaN on the linear plant).
    pub airspeed_change_m_s: f64,
    /// Relative RMS residual of the fit.
    pub residual_rel: f64,
    /// Peak-to-peak of the applied command over the fitted window
    /// (normalised; NaN for a failed flight): what a dead band or a
    /// hysteresis in the command path is compared with.
    pub command_pp_norm: f64,
    /// Time of the record's first sample at which anything in the loop
    /// saturated (the autopilot's limiter or the plant's clip behind the
    /// loop break, [`Trace::saturated_anywhere`]), s after the probe's
    /// start; NaN: the loop stayed inside its limits throughout.
    pub saturated_from_s: f64,
}

impl ProbeReading {
    /// Unstable: failed, or the followed mode grows, or the mode that
    /// dominates the window's end grows (another mode than the followed
    /// one went unstable first, far from the boundary searched).
    pub fn unstable(&self) -> bool {
        self.failure.is_some() || self.rate_per_s > 0.0 || self.dominant_rate_per_s > 0.0
    }
}

/// Reads a probe flight (see the module docs).
pub fn read_probe(trace: &Trace, settings: &DetectorSettings) -> ProbeReading {
    let airspeed_change_m_s = match (trace.airspeed_m_s.first(), trace.airspeed_m_s.last()) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    let saturated_anywhere: Vec<bool> = (0..trace.len())
        .map(|i| trace.saturated_anywhere(i))
        .collect();
    let saturated_from_s = saturated_anywhere
        .iter()
        .position(|&s| s)
        .map_or(f64::NAN, |i| i as f64 * trace.ts_s);
    let failed = |failure: Option<FlightFailure>| ProbeReading {
        failure,
        rate_per_s: f64::INFINITY,
        omega_rad_s: f64::NAN,
        max_rate_per_s: f64::INFINITY,
        dominant_rate_per_s: f64::INFINITY,
        drift_per_s: f64::NEG_INFINITY,
        airspeed_change_m_s,
        residual_rel: f64::NAN,
        command_pp_norm: f64::NAN,
        saturated_from_s,
    };
    if let Some(f) = &trace.failure {
        return failed(Some(f.clone()));
    }
    let step = ((1.0 / settings.sample_rate_hz / trace.ts_s).round() as usize).max(1);
    let start = (settings.window_start_s / trace.ts_s).round() as usize;
    // The loop is linear (or weakly nonlinear) only while the command is
    // inside its limits: the window is the longest unsaturated stretch
    // after its start (before a growing oscillation reaches the limit, or
    // after a large transient left it).
    let end = trace.len().max(start);
    let (i0, i1) = unsaturated_stretch(&saturated_anywhere, start, end);
    let full_window_s = (end - start) as f64 * trace.ts_s;
    let min_window_s = settings
        .min_window_s
        .max(if settings.track_omega_rad_s > 0.0 {
            MIN_WINDOW_CYCLES * std::f64::consts::TAU / settings.track_omega_rad_s
        } else {
            0.0
        })
        .min(0.5 * full_window_s);
    let cut = (i0, i1) != (start, end);
    if cut && ((i1 - i0) as f64) * trace.ts_s < min_window_s {
        // Saturated through most of the record: growing, at a rate the
        // record cannot tell.
        return failed(None);
    }
    let idx: Vec<usize> = (i0..i1).step_by(step).collect();
    let q: Vec<f64> = idx.iter().map(|&i| trace.q_rad_s[i]).collect();
    let u: Vec<f64> = idx.iter().map(|&i| trace.elevon_cmd_norm[i]).collect();
    let dt = step as f64 * trace.ts_s;
    let window_s = dt * q.len().saturating_sub(1) as f64;
    let fit = match fit_modes(&[&q, &u], dt, &ModeFitOptions::default()) {
        Ok(f) => f,
        // Too short or non-finite: nothing to read, so not stable either.
        Err(_) => return failed(None),
    };
    let sep = settings
        .separation_rad_s
        .max(std::f64::consts::PI / window_s.max(1e-9));
    let mut out = ProbeReading {
        failure: None,
        rate_per_s: f64::NEG_INFINITY,
        omega_rad_s: f64::NAN,
        max_rate_per_s: f64::NEG_INFINITY,
        dominant_rate_per_s: f64::NEG_INFINITY,
        drift_per_s: f64::NEG_INFINITY,
        airspeed_change_m_s,
        residual_rel: fit.residual_rel,
        command_pp_norm: u.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
            - u.iter().fold(f64::INFINITY, |m, v| m.min(*v)),
        saturated_from_s,
    };
    let mut dominant_end = 0.0;
    let track = settings.track_omega_rad_s;
    let mut nearest = f64::INFINITY;
    for m in &fit.modes {
        if m.amplitude_start.max(m.amplitude_end) < settings.min_amplitude {
            continue;
        }
        if m.omega_rad_s >= sep {
            out.max_rate_per_s = out.max_rate_per_s.max(m.rate_per_s);
            // Dominance needs presence from the start too: a fit artefact
            // grows from nothing to fill the window's end.
            if m.amplitude_start >= settings.min_amplitude && m.amplitude_end > dominant_end {
                dominant_end = m.amplitude_end;
                out.dominant_rate_per_s = m.rate_per_s;
            }
            let pick = if track.is_finite() && track > 0.0 {
                let dist = (m.omega_rad_s / track).ln().abs();
                let better = dist < nearest;
                if better {
                    nearest = dist;
                }
                better
            } else {
                m.rate_per_s > out.rate_per_s
            };
            if pick {
                out.rate_per_s = m.rate_per_s;
                out.omega_rad_s = m.omega_rad_s;
            }
        } else {
            out.drift_per_s = out.drift_per_s.max(m.rate_per_s);
        }
    }
    out
}

/// The longest run of unsaturated samples among `start..end` (`start <=
/// end`), as `(first, end)` (end exclusive; `(start, start)` when all are
/// saturated). A sample `saturated` does not record is unsaturated.
fn unsaturated_stretch(saturated: &[bool], start: usize, end: usize) -> (usize, usize) {
    let (mut best, mut run_start) = ((start, start), start);
    for i in start..=end {
        if i == end || saturated.get(i).copied().unwrap_or(false) {
            if i - run_start > best.1 - best.0 {
                best = (run_start, i);
            }
            run_start = i + 1;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6 s record at 200 Hz with q(t) and u(t) given.
    fn trace(q: impl Fn(f64) -> f64, u: impl Fn(f64) -> f64) -> Trace {
        let ts = 0.005;
        let n = 1201;
        let mut tr = Trace::with_capacity("synthetic", "probe", ts, 0.001, n);
        for i in 0..n {
            let t = i as f64 * ts;
            tr.t_s.push(t);
            tr.q_rad_s.push(q(t));
            tr.elevon_cmd_norm.push(u(t));
            tr.airspeed_m_s.push(18.0 - 0.1 * t);
        }
        tr
    }

    #[test]
    fn reads_the_growth_rate_of_the_oscillation_beside_a_drift() {
        for sigma in [-0.3, -0.01, 0.01, 0.2] {
            let tr = trace(
                |t| 0.01 * (sigma * t).exp() * (2.5 * t).sin() + 0.002 * (0.08 * t).exp(),
                |t| -0.03 * (sigma * t).exp() * (2.5 * t + 0.4).cos() + 0.01,
            );
            let r = read_probe(&tr, &DetectorSettings::default());
            approx::assert_abs_diff_eq!(r.rate_per_s, sigma, epsilon = 1e-6);
            approx::assert_abs_diff_eq!(r.omega_rad_s, 2.5, epsilon = 1e-6);
            // The slow growth is drift, not instability.
            approx::assert_abs_diff_eq!(r.drift_per_s, 0.08, epsilon = 1e-5);
            assert_eq!(r.unstable(), sigma > 0.0);
            approx::assert_abs_diff_eq!(r.airspeed_change_m_s, -0.6, epsilon = 1e-9);
        }
    }

    /// A growing oscillation that reaches the command limit: the rate is
    /// read off the stretch before it (the limit cycle after it would read
    /// about zero); a record saturated almost throughout reads as growing,
    /// and a transient's saturation before a decaying stretch is skipped.
    #[test]
    fn reads_the_unsaturated_stretch_of_a_record() {
        let sigma = 0.4;
        let t_sat = 4.0;
        let grow = |t: f64| (sigma * t.min(t_sat)).exp();
        let mut tr = trace(
            |t| 0.01 * grow(t) * (6.0 * t).sin(),
            |t| -0.03 * grow(t) * (6.0 * t + 0.4).cos(),
        );
        tr.saturated = tr.t_s.iter().map(|&t| t >= t_sat).collect();
        let r = read_probe(&tr, &DetectorSettings::default());
        approx::assert_abs_diff_eq!(r.rate_per_s, sigma, epsilon = 1e-6);
        assert!(r.unstable());
        // Saturated from 1.2 s: 0.7 s of window, under half the record
        // (two periods of a followed 2 rad/s mode would be 6.3 s).
        tr.saturated = tr.t_s.iter().map(|&t| t >= 1.2).collect();
        let settings = DetectorSettings {
            track_omega_rad_s: 2.0,
            ..DetectorSettings::default()
        };
        let r = read_probe(&tr, &settings);
        assert!(r.unstable() && r.rate_per_s == f64::INFINITY && r.failure.is_none());
        // Saturated by a transient until 1.5 s, then decaying.
        let mut tr = trace(
            |t| 0.01 * (-0.3 * t).exp() * (6.0 * t).sin(),
            |t| -0.03 * (-0.3 * t).exp() * (6.0 * t + 0.4).cos(),
        );
        tr.saturated = tr.t_s.iter().map(|&t| t < 1.5).collect();
        let r = read_probe(&tr, &DetectorSettings::default());
        approx::assert_abs_diff_eq!(r.rate_per_s, -0.3, epsilon = 1e-6);
    }

    /// Issue 26: a clip behind the loop break (the plant's
    /// `surface_clipped`, which the autopilot's `saturated` cannot show)
    /// cuts the window like the limiter does: a growing oscillation
    /// clipped into a limit cycle from 4 s reads its growth before the
    /// clip, not a fit across the clip, and the reading says when the loop
    /// first saturated.
    #[test]
    fn a_clip_behind_the_loop_break_cuts_the_window_too() {
        let sigma = 0.4;
        let t_clip = 4.0;
        let grow = |t: f64| (sigma * t.min(t_clip)).exp();
        let mut tr = trace(
            |t| 0.01 * grow(t) * (6.0 * t).sin(),
            |t| -0.03 * grow(t) * (6.0 * t + 0.4).cos(),
        );
        tr.saturated = vec![false; tr.len()];
        // Unflagged, the clipped stretch is fitted too: not the growth.
        let unflagged = read_probe(&tr, &DetectorSettings::default());
        assert!(unflagged.saturated_from_s.is_nan());
        assert!((unflagged.rate_per_s - sigma).abs() > 0.1, "{unflagged:?}");
        tr.surface_clipped = tr.t_s.iter().map(|&t| t >= t_clip).collect();
        let r = read_probe(&tr, &DetectorSettings::default());
        approx::assert_abs_diff_eq!(r.rate_per_s, sigma, epsilon = 1e-6);
        approx::assert_abs_diff_eq!(r.saturated_from_s, t_clip, epsilon = 1e-9);
        assert!(r.unstable());
    }

    #[test]
    fn a_failed_flight_is_unstable() {
        let mut tr = trace(|_| 0.0, |_| 0.0);
        tr.failure = Some(FlightFailure {
            t_s: 1.0,
            reason: crate::flight::FailureReason::NonFinite,
        });
        let r = read_probe(&tr, &DetectorSettings::default());
        assert!(r.unstable() && r.rate_per_s == f64::INFINITY);
    }
}
