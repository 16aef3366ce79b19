//! The vehicle file an identification gives: `[model]` from the fit,
//! `[flight]` from the log (or the caller), the fit's quality as comments.

use super::{HalfPlane, Identification};
use crate::vehicle::derive::{toml_float, toml_list, toml_string};

/// The `[flight]` of the identified vehicle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VehicleFlight {
    /// Speed of the identification, m/s.
    pub speed_m_s: f64,
    /// Envelope, m/s.
    pub envelope_m_s: (f64, f64),
    /// Altitude above sea level, m (`None`: the vehicle file's default).
    pub altitude_m: Option<f64>,
}

/// The vehicle file of an identification (it reads back with
/// [`crate::vehicle::Vehicle::from_toml`] when the model is one the design
/// serves). `source` names the log and its signals in the header.
pub fn vehicle_toml(
    name: &str,
    id: &Identification,
    flight: &VehicleFlight,
    source: &str,
) -> String {
    let p = &id.fit.parameters;
    let se = &id.fit.std_errors;
    let mut s = String::new();
    s.push_str(&format!(
        "# Identified by `imcpitch identify` from {source}.\n\
         # Segment {:.3}..{:.3} s ({}), {} samples at {:.6} s{}; trims removed: command {:+.5}, rate {:+.5} rad/s.\n\
         # Structure {} ({}); {}.\n\
         # Continuous-time output error (exact ZOH, fractional delay on the 1 ms grid), weighted by a\n\
         #   high-pass at {:.3} rad/s; band {:.3}..{:.3} rad/s ({}).\n\
         # Standard errors: b1 {:.4}, b0 {:.4}, a1 {:.4}, a0 {:.4}, delay {:.5} s (white-residual\n\
         #   Gauss-Newton; residual lag-1 correlation {:.2}); for the residuals' own colour ({} lags):\n\
         #   b1 {:.4}, b0 {:.4}, a1 {:.4}, a0 {:.4}, delay {:.5} s.\n\
         # Held-out NRMSE {:.4} (estimation {:.4}); against the spectral estimate over the band: worst\n\
         #   {:.3} dB, {:.3} deg (rms {:.3} dB, {:.3} deg, {} frequencies).\n",
        id.segment.t0_s,
        id.segment.t1_s,
        if id.segment.detected { "detected from the excitation" } else { "given" },
        id.segment.end - id.segment.first,
        id.ts_s,
        if id.resampled { ", resampled" } else { "" },
        id.trims.0,
        id.trims.1,
        id.fit.structure.name(),
        id.fit.structure.formula(),
        id.structure_rule,
        id.highpass_rad_s,
        id.band_rad_s.0,
        id.band_rad_s.1,
        if id.band_given { "given" } else { "the excitation's" },
        se.b1,
        se.b0,
        se.a1,
        se.a0,
        se.delay_s,
        id.fit.residual_lag1,
        id.fit.coloured_lags,
        id.fit.std_errors_coloured.b1,
        id.fit.std_errors_coloured.b0,
        id.fit.std_errors_coloured.a1,
        id.fit.std_errors_coloured.a0,
        id.fit.std_errors_coloured.delay_s,
        id.nrmse_holdout,
        id.nrmse_estimation,
        id.band_error.worst_db,
        id.band_error.worst_deg,
        id.band_error.rms_db,
        id.band_error.rms_deg,
        id.band_error.points,
    ));
    if let Some(z) = &id.zero {
        s.push_str(&format!(
            "# Zero {:+.4} +- {:.4} rad/s: {} half-plane, confidence {}.\n",
            z.zero_rad_s,
            z.std_error_rad_s,
            match z.half_plane {
                HalfPlane::Right => "right",
                HalfPlane::Left => "left",
            },
            confidence_text(z.confidence)
        ));
    }
    s.push_str(&format!(
        "# delay_s is the model's dead time with the command's hold excluded (module docs of\n\
         #   imcpitch::identify).\nname = {}\n\n[model]\n",
        toml_string(name)
    ));
    let num = if p.b1 == 0.0 {
        vec![p.b0]
    } else {
        vec![p.b1, p.b0]
    };
    s.push_str(&format!("num = {}\n", toml_list(&num)));
    s.push_str(&format!("den = {}\n", toml_list(&[1.0, p.a1, p.a0])));
    s.push_str(&format!("delay_s = {}\n", toml_float(p.delay_s)));
    s.push_str(&format!(
        "band_rad_s = {}\n\n[flight]\n",
        toml_list(&[id.band_rad_s.0, id.band_rad_s.1])
    ));
    s.push_str(&format!("speed_m_s = {}\n", toml_float(flight.speed_m_s)));
    s.push_str(&format!(
        "envelope_m_s = {}\n",
        toml_list(&[flight.envelope_m_s.0, flight.envelope_m_s.1])
    ));
    if let Some(h) = flight.altitude_m {
        s.push_str(&format!("altitude_m = {}\n", toml_float(h)));
    }
    s
}

/// A probability as a percentage, `> 99.99 %` near one.
pub fn confidence_text(p: f64) -> String {
    if p > 0.9999 {
        "> 99.99 %".into()
    } else {
        format!("{:.2} %", 100.0 * p)
    }
}
