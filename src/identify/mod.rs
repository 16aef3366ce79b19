//! Identification of the pitch-rate model from logged flight data: from a
//! log of the elevon command and the pitch rate to the vehicle file's
//! `[model]`, `(b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)` with a
//! fractional delay, and the fit's quality.
//!
//! # Method
//! ```text
//! log --data--> uniform grid, segment (given or detected), trims (means) removed
//!     --spectrum--> H1 estimate, coherence, the excited band [w_lo, w_hi]
//!     --start--> Levy / Sanathanan-Koerner fit over the band (delay on a 2 ms grid),
//!                refined by crate::lti::fit_frequency_response (dB and degree errors)
//!     --oe--> continuous-time output error on the samples: exact ZOH simulation with the
//!             fractional delay, variable projection, Levenberg-Marquardt, high-pass weighting
//!             at w_lo/2; the delay searched on the 1 ms grid; standard errors from J'J
//!     --structure rule--> the zero kept when b1 is significant (Wald: |b1| / se(b1) >= 1.96,
//!                         se from the coloured-residual covariance, Morelli and Klein 1997),
//!                         else the zero-free structure b0 e^{-tau s}/(s^2 + a1 s + a0)
//!     --quality--> NRMSE on held-out blocks (every 4th block of 2 s, simulated through,
//!                  never fitted), dB / degree error against the estimate over the excited band,
//!                  the zero's half-plane with its confidence (coloured-residual covariance)
//! ```
//! Both structures are ones the design accepts ([`crate::vehicle::model`]:
//! proper, stable, real zeros, positive gain); the matched JSBSim wing is
//! built for the paper's structure with its zero (a zero-free model flies
//! on the linear plant and in the design only).
//!
//! The delay is the model's own, the command's hold excluded: the fit
//! simulates the hold exactly, so `tau` is the dead time between the held
//! command and the rate (the harness's command-path delay on a flight of
//! this tool), the convention of the paper's vehicle, whose flown loop adds
//! its autopilot's hold on top of `delay_s`.
//!
//! # API
//! - [`FlightLog`] / [`UniformLog`] / [`Segment`] (`data.rs`): the signals
//!   checked, on a uniform grid, the excited segment;
//!   [`read_csv`] (`log.rs`), [`read_ulog`] (`ulog.rs`) and
//!   [`read_dataflash`] (`dataflash.rs`) read them; [`write_ulog`] and
//!   [`write_dataflash`] write a log in those formats (`fly
//!   --excitation-log`).
//! - [`estimate_frequency_response`] (`spectrum.rs`): H1, coherence, band.
//! - [`starting_point`] (`start.rs`), [`fit_output_error`] (`oe.rs`).
//! - [`identify`]: all of it, [`Identification`] the result;
//!   [`vehicle_toml`] (`vehicle_file.rs`): the vehicle file it gives.
//! - [`Excitation`] (`excitation.rs`): the manoeuvres `fly --excitation`
//!   flies.
//!
//! ## References
//! - L. Ljung, *System Identification: Theory for the User*, 2nd ed.,
//!   Prentice Hall, 1999 (output-error models, sec. 4.2; prediction-error
//!   estimation and its covariance, secs 7.3, 9.3; prefiltering, sec. 14.4;
//!   model validation on fresh data, sec. 16.6).
//! - R. Pintelon and J. Schoukens, *System Identification: A Frequency
//!   Domain Approach*, 2nd ed., IEEE Press / Wiley, 2012 (ZOH and
//!   band-limited set-ups, ch. 2 and 6; starting values, ch. 9).
//! - V. Klein and E. A. Morelli, *Aircraft System Identification: Theory
//!   and Practice*, AIAA, 2006 (output error, ch. 6; frequency-domain
//!   methods, ch. 7; input design, ch. 9; model structure determination, ch. 5).
//! - H. Garnier and L. Wang (eds.), *Identification of Continuous-time
//!   Models from Sampled Data*, Springer, 2008 (continuous-time models with
//!   a delay from sampled data).

mod data;
pub mod dataflash;
mod error;
pub mod excitation;
pub mod log;
pub mod oe;
pub mod spectrum;
pub mod start;
pub mod ulog;
mod vehicle_file;

use num_complex::Complex64;

pub use data::{FlightLog, Interpolation, Segment, SignalNames, UniformLog, MIN_SAMPLES};
pub use dataflash::{read_dataflash, write_dataflash};
pub use error::IdentifyError;
pub use excitation::{Excitation, ExcitationKind, ExcitationSignal};
pub use log::{read_csv, LogSignals};
pub use oe::{fit_output_error, OeData, OeFit, OeParameters, Structure, DELAY_RESOLUTION_S};
pub use spectrum::{estimate_frequency_response, FrequencyResponseEstimate};
pub use start::{starting_point, StartingPoint};
pub use ulog::{read_ulog, write_ulog};
pub use vehicle_file::{confidence_text as vehicle_file_confidence, vehicle_toml, VehicleFlight};

use crate::lti::TransferFunction;

/// The held-out blocks' length, s (shorter segments: an eighth of it).
pub const HOLDOUT_BLOCK_S: f64 = 2.0;
/// Every this many blocks, one is held out (the last of each group).
pub const HOLDOUT_EVERY: usize = 4;
/// The Wald statistic `|b1| / se(b1)` at and above which the zero is kept
/// (`se` for coloured residuals, [`OeFit::std_errors_coloured`]).
pub const ZERO_SIGNIFICANCE: f64 = 1.96;
/// Default longest delay searched, s.
pub const DEFAULT_MAX_DELAY_S: f64 = 0.5;
/// The pitch check: the slope of the pitch angle on the integrated rate
/// must lie in this range (else the rate's unit or sign is wrong).
pub const PITCH_SLOPE_RANGE: (f64, f64) = (0.5, 2.0);

/// Which structure to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StructureChoice {
    /// The rule of the module docs.
    #[default]
    Auto,
    /// The paper's structure with its zero.
    Zero,
    /// Without a zero.
    NoZero,
}

impl std::str::FromStr for StructureChoice {
    type Err = IdentifyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "auto" => Ok(Self::Auto),
            "zero" => Ok(Self::Zero),
            "no-zero" => Ok(Self::NoZero),
            _ => Err(IdentifyError::invalid(
                "--structure",
                format!("unknown structure {s:?} (expected auto, zero or no-zero)"),
            )),
        }
    }
}

/// Options of [`identify`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifyOptions {
    /// The segment `[t0, t1]`, s (log time); `None`: detected.
    pub range_s: Option<(f64, f64)>,
    /// The band, rad/s; `None`: the excited band of the estimate.
    pub band_rad_s: Option<(f64, f64)>,
    /// The structure.
    pub structure: StructureChoice,
    /// Longest delay searched, s.
    pub max_delay_s: f64,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            range_s: None,
            band_rad_s: None,
            structure: StructureChoice::Auto,
            max_delay_s: DEFAULT_MAX_DELAY_S,
        }
    }
}

/// The side of the imaginary axis the zero is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HalfPlane {
    /// `Re z > 0`: non-minimum phase.
    Right,
    /// `Re z < 0`.
    Left,
}

/// The zero `-b0 / b1` with its uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ZeroEstimate {
    /// The zero, rad/s (positive: right half-plane).
    pub zero_rad_s: f64,
    /// Its standard error (delta method on `b1, b0`, their coloured-residual
    /// covariance), rad/s.
    pub std_error_rad_s: f64,
    /// Its half-plane.
    pub half_plane: HalfPlane,
    /// The probability that the half-plane is the estimated one: that
    /// `sign(b0 b1)` is the estimated sign, `b1` and `b0` read as
    /// independent normals with their coloured-residual standard errors.
    pub confidence: f64,
}

/// The model's error against the spectral estimate over the band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandError {
    /// The band, rad/s.
    pub band_rad_s: (f64, f64),
    /// Frequencies compared (excited ones inside the band).
    pub points: usize,
    /// Largest `|20 log10 |G / H||`, dB.
    pub worst_db: f64,
    /// Largest `|arg(G / H)|`, deg.
    pub worst_deg: f64,
    /// RMS of the dB errors.
    pub rms_db: f64,
    /// RMS of the degree errors.
    pub rms_deg: f64,
}

/// What the log says of the flight condition over the segment.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct LoggedCondition {
    /// Mean airspeed, m/s.
    pub airspeed_m_s: Option<f64>,
    /// Mean altitude, m.
    pub altitude_m: Option<f64>,
    /// Slope of the pitch angle's rate of change on the logged rate over
    /// the band (1: the rate is the pitch angle's derivative, in rad/s).
    pub pitch_slope: Option<f64>,
}

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Identification {
    /// The segment fitted.
    pub segment: Segment,
    /// Sample period, s.
    pub ts_s: f64,
    /// Whether the log was resampled.
    pub resampled: bool,
    /// Trims removed: the command's and the rate's means over the segment.
    pub trims: (f64, f64),
    /// The band: excited (or given), rad/s.
    pub band_rad_s: (f64, f64),
    /// Whether the band was given.
    pub band_given: bool,
    /// The weighting high-pass's corner, rad/s.
    pub highpass_rad_s: f64,
    /// The spectral estimate.
    pub estimate: FrequencyResponseEstimate,
    /// The starting point.
    pub start: StartingPoint,
    /// The fit chosen.
    pub fit: OeFit,
    /// How the structure was chosen.
    pub structure_rule: String,
    /// The other structure's fit, when the rule fitted it.
    pub alternative: Option<OeFit>,
    /// NRMSE of the weighted rate on the estimation samples.
    pub nrmse_estimation: f64,
    /// NRMSE of the weighted rate on the held-out samples.
    pub nrmse_holdout: f64,
    /// The alternative's held-out NRMSE.
    pub alternative_nrmse_holdout: Option<f64>,
    /// The error against the estimate over the band.
    pub band_error: BandError,
    /// The zero (none for the zero-free structure).
    pub zero: Option<ZeroEstimate>,
    /// Airspeed, altitude, pitch check.
    pub condition: LoggedCondition,
}

impl Identification {
    /// The identified model with its delay.
    ///
    /// # Errors
    /// Toolbox errors.
    pub fn model(&self) -> Result<TransferFunction, IdentifyError> {
        self.fit.parameters.transfer_function()
    }
}

/// The standard normal CDF, `Phi(x) = erfc(-x / sqrt 2) / 2`
/// (Abramowitz and Stegun 7.1.26, |error| <= 1.5e-7).
pub fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * z);
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erfc = poly * (-z * z).exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

/// The zero of a fit with the zero (module docs).
pub fn zero_estimate(fit: &OeFit) -> Option<ZeroEstimate> {
    let p = &fit.parameters;
    if fit.structure != Structure::Zero || p.b1 == 0.0 {
        return None;
    }
    let z = -p.b0 / p.b1;
    let [vb1, c, vb0] = fit.numerator_covariance_coloured;
    let g1 = p.b0 / (p.b1 * p.b1);
    let g0 = -1.0 / p.b1;
    let var = g1 * g1 * vb1 + 2.0 * g1 * g0 * c + g0 * g0 * vb0;
    let t1 = p.b1.abs() / vb1.max(0.0).sqrt();
    let t0 = p.b0.abs() / vb0.max(0.0).sqrt();
    let (f1, f0) = (normal_cdf(t1), normal_cdf(t0));
    Some(ZeroEstimate {
        zero_rad_s: z,
        std_error_rad_s: var.max(0.0).sqrt(),
        half_plane: if z > 0.0 {
            HalfPlane::Right
        } else {
            HalfPlane::Left
        },
        confidence: f1 * f0 + (1.0 - f1) * (1.0 - f0),
    })
}

/// The estimation mask of a segment of `n` samples at `ts_s` (every
/// [`HOLDOUT_EVERY`]th block of [`HOLDOUT_BLOCK_S`] held out; at least 8
/// blocks).
pub fn estimation_mask(n: usize, ts_s: f64) -> Vec<bool> {
    let block = ((HOLDOUT_BLOCK_S / ts_s).round() as usize)
        .min(n / 8)
        .max(1);
    (0..n)
        .map(|k| (k / block) % HOLDOUT_EVERY != HOLDOUT_EVERY - 1)
        .collect()
}

fn nrmse(y: &[f64], yhat: &[f64], mask: &[bool], want: bool) -> f64 {
    let sel: Vec<(f64, f64)> = y
        .iter()
        .zip(yhat)
        .zip(mask)
        .filter(|(_, m)| **m == want)
        .map(|((a, b), _)| (*a, *b))
        .collect();
    if sel.is_empty() {
        return f64::NAN;
    }
    let mean = sel.iter().map(|s| s.0).sum::<f64>() / sel.len() as f64;
    let e: f64 = sel.iter().map(|(a, b)| (a - b).powi(2)).sum();
    let v: f64 = sel.iter().map(|(a, _)| (a - mean).powi(2)).sum();
    (e / v).sqrt()
}

/// The error of `model` against the estimate over `band` (excited points).
fn band_error(
    model: &TransferFunction,
    est: &FrequencyResponseEstimate,
    band: (f64, f64),
) -> BandError {
    let hc = est.continuous();
    let mut db = Vec::new();
    let mut deg = Vec::new();
    for (i, &w) in est.omega_rad_s.iter().enumerate() {
        if !(est.excited[i] && w >= band.0 * (1.0 - 1e-9) && w <= band.1 * (1.0 + 1e-9)) {
            continue;
        }
        let e = model.eval(Complex64::new(0.0, w)) / hc[i];
        db.push(20.0 * e.norm().log10());
        deg.push(e.arg().to_degrees());
    }
    let worst = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let rms = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        }
    };
    BandError {
        band_rad_s: band,
        points: db.len(),
        worst_db: worst(&db),
        worst_deg: worst(&deg),
        rms_db: rms(&db),
        rms_deg: rms(&deg),
    }
}

/// The error of `model` against a reference response (both with their
/// delays, evaluated exactly) at `points` log-spaced frequencies of
/// `band_rad_s`: the round trips' judge against an aircraft's
/// linearisation.
///
/// # Errors
/// A bad band or fewer than 2 points.
pub fn response_error(
    model: &TransferFunction,
    reference: &TransferFunction,
    band_rad_s: (f64, f64),
    points: usize,
) -> Result<BandError, IdentifyError> {
    let w = crate::lti::logspace(band_rad_s.0, band_rad_s.1, points.max(2))?;
    let mut db = Vec::with_capacity(w.len());
    let mut deg = Vec::with_capacity(w.len());
    for &wi in &w {
        let s = Complex64::new(0.0, wi);
        let e = model.eval(s) / reference.eval(s);
        db.push(20.0 * e.norm().log10());
        deg.push(e.arg().to_degrees());
    }
    let worst = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    Ok(BandError {
        band_rad_s,
        points: w.len(),
        worst_db: worst(&db),
        worst_deg: worst(&deg),
        rms_db: rms(&db),
        rms_deg: rms(&deg),
    })
}

/// The slope of the pitch angle's rate of change on the logged rate, both
/// high-passed at `highpass_rad_s` (the fit's weighting): `theta' = q cos
/// phi - r sin phi` is `q` on the excited band even in a slow turn, whose
/// steady `q` the high-pass removes. The central difference's noise
/// leaves the least-squares slope unbiased.
fn pitch_slope(
    q: &[f64],
    theta: &[f64],
    ts_s: f64,
    highpass_rad_s: f64,
) -> Result<f64, IdentifyError> {
    let n = q.len();
    let dtheta: Vec<f64> = (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            (theta[b] - theta[a]) / ((b - a) as f64 * ts_s)
        })
        .collect();
    let mut hp = oe::highpass(highpass_rad_s, ts_s)?;
    let x: Vec<f64> = q.iter().map(|v| hp.step(*v)).collect();
    hp.reset();
    let y: Vec<f64> = dtheta.iter().map(|v| hp.step(*v)).collect();
    // Past the filter's start transient (four time constants).
    let skip = ((4.0 / highpass_rad_s) / ts_s).ceil() as usize;
    let skip = skip.min(n / 2);
    let sxx: f64 = x[skip..].iter().map(|v| v * v).sum();
    let sxy: f64 = x[skip..].iter().zip(&y[skip..]).map(|(a, b)| a * b).sum();
    Ok(sxy / sxx)
}

/// Identifies the pitch-rate model from a log (module docs).
///
/// # Errors
/// [`IdentifyError`] for a log that cannot be used (non-finite values,
/// a time that does not increase, too few samples), a segment outside the
/// log, no excitation in the band, a pitch angle that contradicts the rate
/// (its unit or sign), or a fit that does not converge to a stable model.
pub fn identify(log: &FlightLog, opts: &IdentifyOptions) -> Result<Identification, IdentifyError> {
    if !(opts.max_delay_s.is_finite() && opts.max_delay_s > 0.0) {
        return Err(IdentifyError::invalid(
            "max_delay_s",
            format!("{} s must be finite and > 0", opts.max_delay_s),
        ));
    }
    let ul = log.uniform()?;
    let seg = ul.segment(opts.range_s)?;
    let ts = ul.ts_s;
    let (a, b) = (seg.first, seg.end);
    let n = b - a;
    let u_mean = ul.input[a..b].iter().sum::<f64>() / n as f64;
    let y_mean = ul.output[a..b].iter().sum::<f64>() / n as f64;
    let u: Vec<f64> = ul.input[a..b].iter().map(|v| v - u_mean).collect();
    let y: Vec<f64> = ul.output[a..b].iter().map(|v| v - y_mean).collect();
    let hist_len = (opts.max_delay_s / ts).ceil() as usize + 2;
    let u_history: Vec<f64> = ul.input[a.saturating_sub(hist_len)..a]
        .iter()
        .map(|v| v - u_mean)
        .collect();

    let estimate = estimate_frequency_response(&u, &y, ts)?;
    let (band, band_given) = match opts.band_rad_s {
        Some((lo, hi)) => {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                return Err(IdentifyError::invalid(
                    "--band",
                    format!("[{lo}, {hi}] rad/s must be finite with 0 < low < high"),
                ));
            }
            ((lo, hi), true)
        }
        None => (estimate.excited_band_rad_s()?, false),
    };
    // The starting fit's points: excited (coherent) frequencies in the band.
    let hc = estimate.continuous();
    let sel: Vec<usize> = (0..estimate.omega_rad_s.len())
        .filter(|&i| {
            let w = estimate.omega_rad_s[i];
            estimate.coherence[i] >= spectrum::MIN_COHERENCE
                && w >= band.0 * (1.0 - 1e-9)
                && w <= band.1 * (1.0 + 1e-9)
        })
        .collect();
    if sel.len() < 3 {
        return Err(IdentifyError::NoExcitation(format!(
            "{} frequencies of the band {:.3}..{:.3} rad/s have a coherence >= {}",
            sel.len(),
            band.0,
            band.1,
            spectrum::MIN_COHERENCE
        )));
    }
    let w_sel: Vec<f64> = sel.iter().map(|&i| estimate.omega_rad_s[i]).collect();
    let h_sel: Vec<Complex64> = sel.iter().map(|&i| hc[i]).collect();
    let c_sel: Vec<f64> = sel.iter().map(|&i| estimate.coherence[i]).collect();

    let mask = estimation_mask(n, ts);
    let highpass_rad_s = (0.5 * band.0).min(0.2 * std::f64::consts::PI / ts);
    let data = OeData {
        u: &u,
        u_history: &u_history,
        y: &y,
        ts_s: ts,
        estimation: &mask,
        highpass_rad_s,
        max_delay_s: opts.max_delay_s,
    };
    let fit_one = |s: Structure| -> Result<(StartingPoint, OeFit), IdentifyError> {
        let st = starting_point(&w_sel, &h_sel, &c_sel, s, opts.max_delay_s)?;
        let f = fit_output_error(data, s, [st.a1, st.a0, st.delay_s])?;
        Ok((st, f))
    };
    let first = match opts.structure {
        StructureChoice::NoZero => Structure::NoZero,
        _ => Structure::Zero,
    };
    let (mut start, mut fit) = fit_one(first)?;
    let mut alternative = None;
    let structure_rule = match opts.structure {
        StructureChoice::Zero => "structure given: zero".to_string(),
        StructureChoice::NoZero => "structure given: no-zero".to_string(),
        StructureChoice::Auto => {
            let t = fit.parameters.b1.abs() / fit.std_errors_coloured.b1;
            if t >= ZERO_SIGNIFICANCE {
                format!(
                    "zero kept: |b1| / se(b1) = {t:.1} >= {ZERO_SIGNIFICANCE} (Wald test, 95 %, coloured-residual se)"
                )
            } else {
                let (st2, f2) = fit_one(Structure::NoZero)?;
                alternative = Some(std::mem::replace(&mut fit, f2));
                start = st2;
                format!(
                    "zero dropped: |b1| / se(b1) = {t:.2} < {ZERO_SIGNIFICANCE} (Wald test, 95 %, coloured-residual se): \
                     the data do not resolve a zero"
                )
            }
        }
    };
    let nrmse_of =
        |f: &OeFit, want: bool| nrmse(&f.weighted_output, &f.weighted_prediction, &mask, want);
    let model = fit.parameters.transfer_function()?;
    let band_error = band_error(&model, &estimate, band);
    let mean_of = |v: &Option<Vec<f64>>| v.as_ref().map(|v| v[a..b].iter().sum::<f64>() / n as f64);
    let pitch = match &ul.pitch_rad {
        Some(theta) => {
            let s = pitch_slope(&ul.output[a..b], &theta[a..b], ts, highpass_rad_s)?;
            if !(s >= PITCH_SLOPE_RANGE.0 && s <= PITCH_SLOPE_RANGE.1) {
                return Err(IdentifyError::invalid(
                    format!("{}: pitch", log.origin),
                    format!(
                        "the pitch angle {:?} changes at {s:.3} times the rate {:?} over the band \
                         (expected about 1, within {:?}): is the rate in rad/s, positive nose up, \
                         and the pitch angle in rad?",
                        log.names.pitch.as_deref().unwrap_or("?"),
                        log.names.output,
                        PITCH_SLOPE_RANGE
                    ),
                ));
            }
            Some(s)
        }
        None => None,
    };
    Ok(Identification {
        segment: seg,
        ts_s: ts,
        resampled: ul.resampled,
        trims: (u_mean, y_mean),
        band_rad_s: band,
        band_given,
        highpass_rad_s,
        start,
        nrmse_estimation: nrmse_of(&fit, true),
        nrmse_holdout: nrmse_of(&fit, false),
        alternative_nrmse_holdout: alternative.as_ref().map(|f| nrmse_of(f, false)),
        zero: zero_estimate(&fit),
        band_error,
        estimate,
        fit,
        structure_rule,
        alternative,
        condition: LoggedCondition {
            airspeed_m_s: mean_of(&ul.airspeed_m_s),
            altitude_m: mean_of(&ul.altitude_m),
            pitch_slope: pitch,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_cdf_matches_its_table() {
        // Phi(0) = 0.5, Phi(1.96) = 0.975002, Phi(-1) = 0.158655.
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-9);
        assert!((normal_cdf(1.96) - 0.975_002_1).abs() < 2e-7);
        assert!((normal_cdf(-1.0) - 0.158_655_3).abs() < 2e-7);
    }

    #[test]
    fn a_quarter_of_the_samples_is_held_out_in_blocks() {
        let m = estimation_mask(4800, 0.005);
        let held = m.iter().filter(|v| !**v).count();
        assert_eq!(held, 1200);
        // Blocks of 400 samples (2 s at 200 Hz): the 4th is held out.
        assert!(m[..1200].iter().all(|v| *v) && m[1200..1600].iter().all(|v| !*v));
    }
}
