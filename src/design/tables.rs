//! The metrics of Tables 1 and 2: Table 2's time-domain metrics of a
//! pitch-angle trace ([`table2_metrics`], the one definition every flight's
//! metrics use, linear or nonlinear) and Table 1's step-response row of a
//! transfer function ([`table1_row`]).
//!
//! The traces Table 2 is measured on are flown by the one flight loop:
//! the design's reference flight on its linear model is
//! [`crate::flight::fly_reference`], and [`crate::experiment::table2`]
//! assembles the table.
//!
//! Ref: [Paper, sec. 6, Tables 1 and 2].

use serde::Serialize;

use super::error::LtiContext;
use super::DesignError;
use crate::lti::{
    all_margins, step_info, step_response, StepInfoOptions, TimeResponse, TransferFunction,
};

/// Settling band of Table 2 (2 %, the band that reproduces Table 1).
pub const TABLE2_BAND: f64 = 0.02;

/// Where Table 2's metrics are taken.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table2Window {
    /// Reference step, rad.
    pub reference_rad: f64,
    /// End of the tracking window (the first disturbance onset), s.
    pub tracking_end_s: f64,
    /// Disturbance onsets, s (sorted).
    pub disturbance_onsets_s: Vec<f64>,
    /// Settling / rejection band as a fraction of `|reference|`.
    pub band: f64,
}

/// The time-domain metrics of Table 2 for one trace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Table2Metrics {
    /// Settling time into the band around the reference, s (tracking window).
    pub ts_s: f64,
    /// Undershoot peak (minimum of theta before it turns positive), rad (<= 0).
    pub undershoot_rad: f64,
    /// Overshoot peak (maximum of theta), rad.
    pub peak_rad: f64,
    /// Zero-crossing time, s (last crossing from < 0 to > 0).
    pub tzc_s: f64,
    /// Deterministic disturbance rejection (see [`table2_metrics`]).
    pub rejects_disturbances: bool,
    /// Tracking error `r - theta` at the end of the tracking window, rad.
    pub ss_error_rad: f64,
    /// Error `r - theta` at the end of the trace, rad.
    pub final_error_rad: f64,
}

/// Table 2's metrics of a pitch-angle trace (linear or nonlinear flight).
///
/// - `T_s`, undershoot, overshoot peak, `T_zc`: [`step_info`] of the samples
///   with `t < tracking_end_s`, steady state = the reference, 2 % band;
/// - s.s. error: `r - theta` at the last sample before `tracking_end_s`;
/// - disturbance rejection (deterministic, Y/N): the error `r - theta`
///   returns inside the band after every onset and is inside it at the last
///   sample (at least 5 s after the last onset in the paper's scenario).
///   Without disturbances it is `true`.
///
/// # Errors
/// [`DesignError::BadInput`] for unequal lengths, fewer than 2 samples in
/// the tracking window, or a zero reference.
pub fn table2_metrics(
    t_s: &[f64],
    theta_rad: &[f64],
    w: &Table2Window,
) -> Result<Table2Metrics, DesignError> {
    if t_s.len() != theta_rad.len() {
        return Err(DesignError::BadInput {
            what: "table2_metrics",
            reason: format!(
                "t_s has {} samples, theta_rad {}",
                t_s.len(),
                theta_rad.len()
            ),
        });
    }
    if !(w.reference_rad.is_finite() && w.reference_rad != 0.0) {
        return Err(DesignError::BadInput {
            what: "table2_metrics",
            reason: format!(
                "reference_rad = {} must be finite and non-zero",
                w.reference_rad
            ),
        });
    }
    let n_track = t_s.iter().take_while(|&&t| t < w.tracking_end_s).count();
    if n_track < 2 {
        return Err(DesignError::BadInput {
            what: "table2_metrics",
            reason: format!(
                "fewer than 2 samples before tracking_end_s = {} s",
                w.tracking_end_s
            ),
        });
    }
    let resp = TimeResponse {
        t_s: t_s[..n_track].to_vec(),
        y: theta_rad[..n_track].to_vec(),
    };
    let info = step_info(
        &resp,
        &StepInfoOptions {
            settling_band: w.band,
            steady_state: Some(w.reference_rad),
            ..Default::default()
        },
    );
    let r = w.reference_rad;
    let tol = w.band * r.abs();
    let mut rejects = true;
    for (i, &t0) in w.disturbance_onsets_s.iter().enumerate() {
        let t1 = w
            .disturbance_onsets_s
            .get(i + 1)
            .copied()
            .unwrap_or(f64::INFINITY);
        let back = t_s
            .iter()
            .zip(theta_rad)
            .filter(|(&t, _)| t >= t0 && t < t1)
            .any(|(_, &y)| (r - y).abs() <= tol);
        rejects &= back;
    }
    let final_error_rad = r - theta_rad.last().copied().unwrap_or(f64::NAN);
    rejects &= final_error_rad.abs() <= tol;
    Ok(Table2Metrics {
        ts_s: info.settling_time_s,
        undershoot_rad: info.undershoot_peak.min(0.0),
        peak_rad: info.overshoot_peak,
        tzc_s: info.zero_crossing_time_s,
        rejects_disturbances: rejects,
        ss_error_rad: r - theta_rad[n_track - 1],
        final_error_rad,
    })
}

/// One row of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Table1Row {
    /// Overshoot, % of the final value (`(max - y_ss)/y_ss`).
    pub os_pct: f64,
    /// Undershoot, % of the final value.
    pub us_pct: f64,
    /// 2 % settling time, s.
    pub ts_s: f64,
    /// 10-90 % rise time (first crossings), s.
    pub tr_s: f64,
    /// Phase margin of unity negative feedback, deg (NaN: no gain crossover).
    pub pm_deg: f64,
    /// Its gain-crossover frequency, rad/s.
    pub pm_w_rad_s: f64,
    /// Gain margin of unity negative feedback, dB (the phase crossover with
    /// the smallest `|GM_dB|`, i.e. closest to instability; negative: reduction margin).
    pub gm_db: f64,
    /// Its phase-crossover frequency, rad/s.
    pub gm_w_rad_s: f64,
}

/// Step-response duration of Table 1, s (every version settles within 1 s).
pub const TABLE1_DURATION_S: f64 = 5.0;
/// Step-response sample time of Table 1, s. The step response is exact at
/// the samples and the crossing instants are interpolated: going to 1e-5 s
/// moves every Table 1 entry by less than 4e-5 (in its unit), 100x below the
/// printed precision.
pub const TABLE1_DT_S: f64 = 1e-4;
/// Frequency range searched for the crossovers of Table 1, rad/s.
pub const TABLE1_RANGE_RAD_S: (f64, f64) = (1e-2, 300.0);

/// Table 1's metrics of one model version.
///
/// Readings (they reproduce the print, see `results/table1.md`): unit step
/// of the open-loop model; OS/US relative to the final value; 2 % settling;
/// 10-90 % rise time between the FIRST crossings of 10 % and 90 %;
/// margins of the unity negative feedback loop `L = G` ("for pitch rate
/// feedback closure"), PM in [-180, 180) at the gain crossover with the
/// smallest `|PM|`, GM at the phase crossover with the smallest `|GM_dB|`
/// (closest to instability), crossovers searched in 0.01-300 rad/s.
///
/// # Errors
/// Toolbox errors (improper model).
pub fn table1_row(g: &TransferFunction) -> Result<Table1Row, DesignError> {
    let resp = step_response(g, TABLE1_DURATION_S, TABLE1_DT_S).ctx("Table 1 step response")?;
    let info = step_info(
        &resp,
        &StepInfoOptions {
            steady_state: Some(g.dc_gain()),
            ..Default::default()
        },
    );
    let (w0, w1) = TABLE1_RANGE_RAD_S;
    let m = all_margins(g, w0, w1).ctx("Table 1 margins")?;
    let wrap = |p: f64| {
        let mut x = (p + 180.0).rem_euclid(360.0) - 180.0;
        if x == -180.0 {
            x = 180.0;
        }
        x
    };
    let gc = m.gain_crossovers.iter().min_by(|a, b| {
        wrap(a.phase_margin_deg)
            .abs()
            .total_cmp(&wrap(b.phase_margin_deg).abs())
    });
    let pc = m
        .phase_crossovers
        .iter()
        .min_by(|a, b| a.gain_margin_db.abs().total_cmp(&b.gain_margin_db.abs()));
    Ok(Table1Row {
        os_pct: info.overshoot_pct,
        us_pct: info.undershoot_pct,
        ts_s: info.settling_time_s,
        tr_s: info.rise_time_s,
        pm_deg: gc.map_or(f64::NAN, |c| wrap(c.phase_margin_deg)),
        pm_w_rad_s: gc.map_or(f64::NAN, |c| c.omega_rad_s),
        gm_db: pc.map_or(f64::NAN, |c| c.gain_margin_db),
        gm_w_rad_s: pc.map_or(f64::NAN, |c| c.omega_rad_s),
    })
}
