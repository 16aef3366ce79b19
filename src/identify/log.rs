//! Readers of flight logs: CSV with named columns, PX4 ULog.
//!
//! # CSV
//! A header line of column names, then one row per sample; the time in
//! seconds, the command (normalised, positive giving a positive pitch
//! rate), the pitch rate in rad/s, optionally airspeed (m/s), altitude
//! (m) and pitch angle (rad). `imcpitch fly` writes this form (columns
//! `t_s`, `elevon_plant_norm`, `q_meas_rad_s`, `airspeed_m_s`,
//! `altitude_agl_m`, `theta_meas_rad`).
//!
//! # ULog
//! Read with the `yule_log` crate (a streaming parser of the PX4 format).
//! Each signal is `topic.field` or `topic.field[index]` of the topic's
//! first instance (`multi_id` 0), its time the topic's `timestamp` (us).
//! The defaults ([`UlogTopics::px4_fixed_wing`]):
//!
//! | signal | topic.field | note |
//! | :-- | :-- | :-- |
//! | command | `actuator_controls_0.control[1]` | the pitch channel of the mixer input (PX4 <= 1.13; from 1.14 `vehicle_torque_setpoint.xyz[1]`) |
//! | rate | `vehicle_angular_velocity.xyz[1]` | body y rate, rad/s (older logs: `vehicle_attitude.pitchspeed`) |
//! | airspeed | `airspeed_validated.true_airspeed_m_s` | when logged |
//! | altitude | `vehicle_global_position.alt` | AMSL, m, when logged |
//! | pitch | `vehicle_attitude.q` | the quaternion's pitch, `asin(2 (q0 q2 - q3 q1))` |
//!
//! The signals are put on the rate's time stamps: the command held (its
//! last value), the others linearly.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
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

/// The signals of a ULog read: each `topic.field` or `topic.field[i]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UlogTopics {
    /// Command.
    pub input: String,
    /// Pitch rate, rad/s.
    pub output: String,
    /// Airspeed, m/s (skipped when the log has no such topic).
    pub airspeed: Option<String>,
    /// Altitude, m (skipped when the log has no such topic).
    pub altitude: Option<String>,
    /// Pitch: a quaternion field (`q`, 4 values) or an angle in rad
    /// (skipped when the log has no such topic).
    pub pitch: Option<String>,
}

impl UlogTopics {
    /// PX4's fixed-wing topics (module docs).
    pub fn px4_fixed_wing() -> Self {
        Self {
            input: "actuator_controls_0.control[1]".into(),
            output: "vehicle_angular_velocity.xyz[1]".into(),
            airspeed: Some("airspeed_validated.true_airspeed_m_s".into()),
            altitude: Some("vehicle_global_position.alt".into()),
            pitch: Some("vehicle_attitude.q".into()),
        }
    }
}

/// `topic.field[index]` split.
#[derive(Debug, Clone, PartialEq, Eq)]
struct SignalPath {
    topic: String,
    field: String,
    index: Option<usize>,
}

fn parse_path(s: &str) -> Result<SignalPath, IdentifyError> {
    let bad = || {
        IdentifyError::invalid(
            "ULog signal",
            format!("{s:?} must be topic.field or topic.field[index]"),
        )
    };
    let (topic, rest) = s.split_once('.').ok_or_else(bad)?;
    let (field, index) = match rest.split_once('[') {
        Some((f, i)) => {
            let i = i.strip_suffix(']').ok_or_else(bad)?;
            (f, Some(i.parse::<usize>().map_err(|_| bad())?))
        }
        None => (rest, None),
    };
    if topic.is_empty() || field.is_empty() {
        return Err(bad());
    }
    Ok(SignalPath {
        topic: topic.into(),
        field: field.into(),
        index,
    })
}

fn scalar(v: &yule_log::model::inst::FieldValue, index: Option<usize>) -> Option<f64> {
    use yule_log::model::inst::FieldValue as F;
    let i = index.unwrap_or(0);
    let arr = |n: usize| (index.is_some() && i < n).then_some(i);
    Some(match v {
        F::ScalarF32(x) if index.is_none() => *x as f64,
        F::ScalarF64(x) if index.is_none() => *x,
        F::ScalarI8(x) if index.is_none() => *x as f64,
        F::ScalarI16(x) if index.is_none() => *x as f64,
        F::ScalarI32(x) if index.is_none() => *x as f64,
        F::ScalarI64(x) if index.is_none() => *x as f64,
        F::ScalarU8(x) if index.is_none() => *x as f64,
        F::ScalarU16(x) if index.is_none() => *x as f64,
        F::ScalarU32(x) if index.is_none() => *x as f64,
        F::ScalarU64(x) if index.is_none() => *x as f64,
        F::ArrayF32(a) => a[arr(a.len())?] as f64,
        F::ArrayF64(a) => a[arr(a.len())?],
        _ => return None,
    })
}

/// The pitch angle of a quaternion `[w, x, y, z]` field.
fn quaternion_pitch(v: &yule_log::model::inst::FieldValue) -> Option<f64> {
    use yule_log::model::inst::FieldValue as F;
    match v {
        F::ArrayF32(q) if q.len() == 4 => {
            let (w, x, y, z) = (q[0] as f64, q[1] as f64, q[2] as f64, q[3] as f64);
            Some((2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin())
        }
        _ => None,
    }
}

/// Length of a ULog's file header (magic 7, version 1, timestamp 8).
const ULOG_HEADER_BYTES: u64 = 16;
/// Length of a ULog message header (size u16, type u8).
const ULOG_MESSAGE_HEADER_BYTES: u64 = 3;

/// Checks that a ULog's messages tile the file: each message header's
/// size, walked from the file header, ends inside the file, and the last
/// one at its end. The streaming parser stops quietly at a cut; this
/// check names it. A file cut exactly at a message boundary cannot be told
/// from a complete one (the format has no end marker).
///
/// # Errors
/// [`IdentifyError::Read`] for a file that cannot be read, a bad magic,
/// or a truncated file (naming the message and the offsets).
pub fn check_ulog_framing(path: &Path) -> Result<(), IdentifyError> {
    use std::io::{Read, Seek, SeekFrom};
    let origin = path.display().to_string();
    let err = |reason: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("ULog: {reason}"),
    };
    let mut f = File::open(path).map_err(|e| err(e.to_string()))?;
    let len = f.metadata().map_err(|e| err(e.to_string()))?.len();
    let mut head = [0u8; 16];
    if len < ULOG_HEADER_BYTES || f.read_exact(&mut head).is_err() {
        return Err(err(format!(
            "truncated: {len} bytes, shorter than the {ULOG_HEADER_BYTES}-byte file header"
        )));
    }
    if &head[..7] != b"ULog\x01\x12\x35" {
        return Err(err("not a ULog file (bad magic bytes)".into()));
    }
    let mut r = BufReader::new(f);
    let mut at = ULOG_HEADER_BYTES;
    let mut messages = 0u64;
    while at < len {
        let mut h = [0u8; 3];
        if at + ULOG_MESSAGE_HEADER_BYTES > len || r.read_exact(&mut h).is_err() {
            return Err(err(format!(
                "truncated: a message header at byte {at} runs past the end of the file ({len} \
                 bytes) after {messages} whole messages"
            )));
        }
        let size = u16::from_le_bytes([h[0], h[1]]) as u64;
        let end = at + ULOG_MESSAGE_HEADER_BYTES + size;
        if end > len {
            return Err(err(format!(
                "truncated: message {} (type {:?}, {size} bytes) at byte {at} ends at byte {end}, \
                 past the end of the file ({len} bytes)",
                messages + 1,
                h[2] as char
            )));
        }
        r.seek(SeekFrom::Current(size as i64))
            .map_err(|e| err(e.to_string()))?;
        at = end;
        messages += 1;
    }
    Ok(())
}

/// What a ULog holds of the topics asked for, and the topics it has.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UlogSeries {
    /// `(time_s, value)` per signal asked for, in the order of the request.
    pub series: Vec<Vec<(f64, f64)>>,
    /// Every topic subscribed in the log (multi_id 0), sorted.
    pub topics: Vec<String>,
    /// Fields of each topic of the request that the log defines.
    pub fields: HashMap<String, Vec<String>>,
}

/// Reads the signals `paths` (`topic.field[i]`, or a quaternion `q` for a
/// pitch) of a ULog.
///
/// # Errors
/// [`IdentifyError::Read`] for a file that cannot be opened or parsed,
/// or that is truncated ([`check_ulog_framing`]).
pub fn read_ulog_series(path: &Path, paths: &[String]) -> Result<UlogSeries, IdentifyError> {
    use yule_log::model::msg::UlogMessage;
    let origin = path.display().to_string();
    let read_err = |e: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("ULog: {e}"),
    };
    let parsed: Vec<SignalPath> = paths
        .iter()
        .map(|p| parse_path(p))
        .collect::<Result<_, _>>()?;
    check_ulog_framing(path)?;
    let file = File::open(path).map_err(|e| read_err(e.to_string()))?;
    let names: Vec<String> = parsed.iter().map(|p| p.topic.clone()).collect();
    let parser = yule_log::builder::ULogParserBuilder::new(BufReader::new(file))
        .include_timestamp(true)
        .set_subscription_allow_list(names)
        .build()
        .map_err(|e| read_err(e.to_string()))?;
    let mut subs: HashMap<u16, (String, u8)> = HashMap::new();
    let mut out = UlogSeries {
        series: vec![Vec::new(); parsed.len()],
        ..UlogSeries::default()
    };
    let mut topics = std::collections::BTreeSet::new();
    for msg in parser {
        let msg = msg.map_err(|e| read_err(e.to_string()))?;
        match msg {
            UlogMessage::AddSubscription(s) => {
                if s.multi_id == 0 {
                    topics.insert(s.message_name.clone());
                }
                subs.insert(s.msg_id, (s.message_name, s.multi_id));
            }
            UlogMessage::LoggedData(d) => {
                let Some((topic, multi)) = subs.get(&d.msg_id) else {
                    continue;
                };
                if *multi != 0 {
                    continue;
                }
                let t_s = d.timestamp as f64 * 1e-6;
                for (j, p) in parsed.iter().enumerate() {
                    if &p.topic != topic {
                        continue;
                    }
                    let fields = out.fields.entry(topic.clone()).or_insert_with(|| {
                        d.data.fields.iter().map(|f| f.name.to_string()).collect()
                    });
                    let _ = fields;
                    if let Some(f) = d.data.fields.iter().find(|f| *f.name == *p.field) {
                        let v = if p.field == "q" && p.index.is_none() {
                            quaternion_pitch(&f.value)
                        } else {
                            scalar(&f.value, p.index)
                        };
                        if let Some(v) = v {
                            out.series[j].push((t_s, v));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    out.topics = topics.into_iter().collect();
    Ok(out)
}

/// Reads a ULog's command and rate (and airspeed, altitude, pitch where
/// the log has them) onto the rate's time stamps (module docs).
///
/// # Errors
/// As [`read_ulog_series`]; [`IdentifyError::Missing`] for a command or
/// rate topic or field the log does not have (naming what it has); as
/// [`FlightLog::check`].
pub fn read_ulog(path: &Path, topics: &UlogTopics) -> Result<FlightLog, IdentifyError> {
    let origin = path.display().to_string();
    let mut paths = vec![topics.input.clone(), topics.output.clone()];
    let optional = [&topics.airspeed, &topics.altitude, &topics.pitch];
    for o in optional.iter().copied().flatten() {
        paths.push(o.clone());
    }
    let got = read_ulog_series(path, &paths)?;
    let missing = |p: &str| -> IdentifyError {
        let sp = parse_path(p).ok();
        let topic = sp.as_ref().map(|s| s.topic.clone()).unwrap_or_default();
        match got.fields.get(&topic) {
            Some(fields) => IdentifyError::Missing {
                origin: origin.clone(),
                what: "field",
                name: p.to_string(),
                available: fields.join(", "),
            },
            None => IdentifyError::Missing {
                origin: origin.clone(),
                what: "topic",
                name: topic,
                available: got.topics.join(", "),
            },
        }
    };
    for (j, p) in paths.iter().enumerate().take(2) {
        if got.series[j].is_empty() {
            return Err(missing(p));
        }
    }
    let out_series = &got.series[1];
    // The rate's stamps, strictly increasing (repeated stamps dropped).
    let mut t: Vec<f64> = Vec::with_capacity(out_series.len());
    let mut q: Vec<f64> = Vec::with_capacity(out_series.len());
    for &(ts, v) in out_series {
        if t.last().is_none_or(|l| ts > *l) {
            t.push(ts);
            q.push(v);
        }
    }
    let on_grid = |s: &[(f64, f64)], how: Interpolation| -> Option<Vec<f64>> {
        if s.is_empty() {
            return None;
        }
        let (st, sv): (Vec<f64>, Vec<f64>) = s.iter().copied().unzip();
        Some(resample(&st, &sv, &t, how))
    };
    // Samples before the command's first stamp have no command: start there.
    let t_first_cmd = got.series[0][0].0;
    let start = t.iter().position(|x| *x >= t_first_cmd).unwrap_or(t.len());
    let take = |v: Option<Vec<f64>>| v.map(|v| v[start..].to_vec());
    let input = take(on_grid(&got.series[0], Interpolation::Hold)).unwrap_or_default();
    let mut k = 2;
    let mut next_opt = |given: &Option<String>| -> (Option<Vec<f64>>, Option<String>) {
        match given {
            Some(name) => {
                let s = &got.series[k];
                k += 1;
                match on_grid(s, Interpolation::Linear) {
                    Some(v) => (Some(v[start..].to_vec()), Some(name.clone())),
                    None => (None, None),
                }
            }
            None => (None, None),
        }
    };
    let (airspeed_m_s, n_air) = next_opt(&topics.airspeed);
    let (altitude_m, n_alt) = next_opt(&topics.altitude);
    let (pitch_rad, n_pitch) = next_opt(&topics.pitch);
    let log = FlightLog {
        origin,
        names: SignalNames {
            time: format!("{}.timestamp", parse_path(&topics.output)?.topic),
            input: topics.input.clone(),
            output: topics.output.clone(),
            airspeed: n_air,
            altitude: n_alt,
            pitch: n_pitch,
        },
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signal_paths_parse() {
        let p = parse_path("actuator_controls_0.control[1]").unwrap();
        assert_eq!(
            (p.topic.as_str(), p.field.as_str(), p.index),
            ("actuator_controls_0", "control", Some(1))
        );
        let p = parse_path("vehicle_attitude.q").unwrap();
        assert_eq!(p.index, None);
        for bad in ["nodot", ".x", "t.f[", "t.f[x]"] {
            assert!(parse_path(bad).is_err(), "{bad}");
        }
    }
}
