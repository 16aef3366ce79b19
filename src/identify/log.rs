//! Flight logs: CSV with named columns here; PX4 ULog in [`super::ulog`],
//! ArduPilot DataFlash in [`super::dataflash`]. Both message-based formats
//! put their signals on the pitch rate's time stamps through one step
//! (`on_rate_stamps`).
//!
//! # CSV
//! A header line of column names, then one row per sample; the time in
//! seconds, the command (normalised, positive giving a positive pitch
//! rate), the pitch rate in rad/s, optionally airspeed (m/s), altitude
//! (m) and pitch angle (rad). `imcpitch fly` writes this form (columns
//! `t_s`, `elevon_plant_norm`, `q_meas_rad_s`, `airspeed_m_s`,
//! `altitude_agl_m`, `theta_meas_rad`).
//!
//! # Message-based logs
//! Each signal of a ULog or DataFlash log arrives as its own stream of
//! `(time, value)` samples. They are put on the rate's time stamps (repeated
//! stamps dropped; the log starts at the command's first sample): the
//! command held (its last value), the others linearly.

use std::path::Path;

use super::data::{resample, FlightLog, Interpolation, SignalNames};
use super::IdentifyError;

/// The column names of a CSV read.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct CsvColumns {
    /// Time, s.
    pub time: String,
    /// Command.
    pub input: String,
    /// Pitch rate, rad/s.
    pub output: String,
    /// Airspeed, m/s.
    pub airspeed: Option<String>,
    /// Altitude, m.
    pub altitude: Option<String>,
    /// Pitch angle, rad.
    pub pitch: Option<String>,
}

/// Reads a CSV log (module docs).
///
/// # Errors
/// [`IdentifyError::Read`] for a file that cannot be read or parsed,
/// [`IdentifyError::Missing`] for an absent column (naming the columns
/// there are), [`IdentifyError::NonFinite`] for a value that is not a
/// finite number, and [`FlightLog::check`]'s errors.
pub fn read_csv(path: &Path, cols: &CsvColumns) -> Result<FlightLog, IdentifyError> {
    let origin = path.display().to_string();
    let read_err = |e: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: e,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| read_err(e.to_string()))?;
    let headers = rdr.headers().map_err(|e| read_err(e.to_string()))?.clone();
    let find = |name: &str| -> Result<usize, IdentifyError> {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| IdentifyError::Missing {
                origin: origin.clone(),
                what: "column",
                name: name.to_string(),
                available: headers.iter().collect::<Vec<_>>().join(", "),
            })
    };
    let mut wanted: Vec<(String, usize)> = Vec::new();
    for name in [&cols.time, &cols.input, &cols.output] {
        wanted.push((name.clone(), find(name)?));
    }
    for name in [&cols.airspeed, &cols.altitude, &cols.pitch]
        .into_iter()
        .flatten()
    {
        wanted.push((name.clone(), find(name)?));
    }
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); wanted.len()];
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| read_err(e.to_string()))?;
        for (j, (name, idx)) in wanted.iter().enumerate() {
            let text = rec.get(*idx).unwrap_or("");
            let v: f64 = text.parse().map_err(|_| IdentifyError::NonFinite {
                origin: origin.clone(),
                column: name.clone(),
                row: row + 1,
                value: text.to_string(),
            })?;
            if !v.is_finite() {
                return Err(IdentifyError::NonFinite {
                    origin: origin.clone(),
                    column: name.clone(),
                    row: row + 1,
                    value: text.to_string(),
                });
            }
            values[j].push(v);
        }
    }
    let mut it = values.into_iter();
    let time_s = it.next().unwrap_or_default();
    let input = it.next().unwrap_or_default();
    let output = it.next().unwrap_or_default();
    let mut next_opt = |given: &Option<String>| given.as_ref().and_then(|_| it.next());
    let airspeed_m_s = next_opt(&cols.airspeed);
    let altitude_m = next_opt(&cols.altitude);
    let pitch_rad = next_opt(&cols.pitch);
    let log = FlightLog {
        origin,
        names: SignalNames {
            time: cols.time.clone(),
            input: cols.input.clone(),
            output: cols.output.clone(),
            airspeed: cols.airspeed.clone(),
            altitude: cols.altitude.clone(),
            pitch: cols.pitch.clone(),
        },
        time_s,
        input,
        output,
        airspeed_m_s,
        altitude_m,
        pitch_rad,
    };
    log.check()?;
    Ok(log)
}

/// The signals of a message-based log to read, each named in its format's
/// syntax: a ULog `topic.field[i]` ([`super::ulog`]), a DataFlash
/// `MESSAGE.Field*F` ([`super::dataflash`]). The defaults of each format
/// are [`LogSignals::px4_fixed_wing`] and [`LogSignals::arduplane`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogSignals {
    /// Command (normalised).
    pub input: String,
    /// Pitch rate, rad/s.
    pub output: String,
    /// Airspeed, m/s (skipped when the log has no such signal).
    pub airspeed: Option<String>,
    /// Altitude, m (skipped when the log has no such signal).
    pub altitude: Option<String>,
    /// Pitch: an angle in rad after scaling, or (ULog) a quaternion field
    /// `q` (skipped when the log has no such signal).
    pub pitch: Option<String>,
}

/// A log's time stamps in whole microseconds, as ULog and DataFlash store
/// them; `Err` holds the first time that cannot be one (negative or not
/// finite).
pub(crate) fn microsecond_stamps(time_s: &[f64]) -> Result<Vec<u64>, f64> {
    time_s
        .iter()
        .map(|&t| {
            (t.is_finite() && t >= 0.0)
                .then(|| (t * 1e6).round() as u64)
                .ok_or(t)
        })
        .collect()
}

/// Test support of the log formats: a short log with every signal, and a
/// sample-by-sample comparison.
#[cfg(test)]
pub(crate) mod test_support {
    use super::{FlightLog, SignalNames};

    /// 1.6 s at 250 Hz: a sine command, a cosine rate, airspeed, altitude
    /// and pitch.
    pub fn a_log() -> FlightLog {
        let n = 400;
        let t: Vec<f64> = (0..n).map(|k| 0.004 * k as f64).collect();
        FlightLog {
            origin: "test".into(),
            names: SignalNames::default(),
            input: t.iter().map(|&t| 0.1 * (7.0 * t).sin()).collect(),
            output: t.iter().map(|&t| 0.2 * (7.0 * t + 0.3).cos()).collect(),
            airspeed_m_s: Some(t.iter().map(|&t| 18.0 + 0.1 * t).collect()),
            altitude_m: Some(t.iter().map(|&t| 100.0 - t).collect()),
            pitch_rad: Some(t.iter().map(|&t| 0.05 * (3.0 * t).sin()).collect()),
            time_s: t,
        }
    }

    /// Every sample of `a` within `tol` of `b`'s.
    pub fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
        assert_eq!(a.len(), b.len(), "{what}");
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= tol, "{what}[{k}]: {x} vs {y}");
        }
    }

    /// One f32 ulp at the magnitude `m`: single precision's step there.
    pub fn ulp(m: f64) -> f64 {
        m * f64::from(f32::EPSILON)
    }
}

/// The streams of a message-based log, before [`on_rate_stamps`].
#[derive(Debug, Clone, Default)]
pub(crate) struct StampedSignals {
    /// The file.
    pub origin: String,
    /// The signals' names (`time` names the rate's stamps; an optional
    /// name only where its stream is read).
    pub names: SignalNames,
    /// Command, `(time_s, value)`.
    pub input: Vec<(f64, f64)>,
    /// Pitch rate, rad/s.
    pub output: Vec<(f64, f64)>,
    /// Airspeed, m/s (empty when not read).
    pub airspeed: Vec<(f64, f64)>,
    /// Altitude, m (empty when not read).
    pub altitude: Vec<(f64, f64)>,
    /// Pitch angle, rad (empty when not read).
    pub pitch: Vec<(f64, f64)>,
}

/// Puts a message-based log's streams on the rate's stamps (module docs).
///
/// # Errors
/// As [`FlightLog::check`] (for example a command that starts after the
/// last rate sample).
pub(crate) fn on_rate_stamps(s: StampedSignals) -> Result<FlightLog, IdentifyError> {
    let mut t: Vec<f64> = Vec::with_capacity(s.output.len());
    let mut q: Vec<f64> = Vec::with_capacity(s.output.len());
    for &(ts, v) in &s.output {
        if t.last().is_none_or(|l| ts > *l) {
            t.push(ts);
            q.push(v);
        }
    }
    let t_first_cmd = s.input.first().map_or(f64::INFINITY, |x| x.0);
    let start = t.iter().position(|x| *x >= t_first_cmd).unwrap_or(t.len());
    let on_grid = |series: &[(f64, f64)], how: Interpolation| -> Option<Vec<f64>> {
        if series.is_empty() {
            return None;
        }
        let (st, sv): (Vec<f64>, Vec<f64>) = series.iter().copied().unzip();
        Some(resample(&st, &sv, &t, how)[start..].to_vec())
    };
    let input = on_grid(&s.input, Interpolation::Hold).unwrap_or_default();
    let airspeed_m_s = on_grid(&s.airspeed, Interpolation::Linear);
    let altitude_m = on_grid(&s.altitude, Interpolation::Linear);
    let pitch_rad = on_grid(&s.pitch, Interpolation::Linear);
    let mut names = s.names;
    names.airspeed = names.airspeed.filter(|_| airspeed_m_s.is_some());
    names.altitude = names.altitude.filter(|_| altitude_m.is_some());
    names.pitch = names.pitch.filter(|_| pitch_rad.is_some());
    let log = FlightLog {
        origin: s.origin,
        names,
        time_s: t[start..].to_vec(),
        input,
        output: q[start..].to_vec(),
        airspeed_m_s,
        altitude_m,
        pitch_rad,
    };
    log.check()?;
    Ok(log)
}
