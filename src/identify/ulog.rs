//! PX4 ULog: read with the `yule_log` crate (a streaming parser of the
//! format) and written with its encoder.
//!
//! # Reading
//! Each signal is `topic.field` or `topic.field[index]` of the topic's
//! first instance (`multi_id` 0), its time the topic's `timestamp` (us).
//! The defaults ([`LogSignals::px4_fixed_wing`]):
//!
//! | signal | topic.field | note |
//! | :-- | :-- | :-- |
//! | command | `actuator_controls_0.control[1]` | the pitch channel of the mixer input (PX4 <= 1.13; from 1.14 `vehicle_torque_setpoint.xyz[1]`) |
//! | rate | `vehicle_angular_velocity.xyz[1]` | body y rate, rad/s (older logs: `vehicle_attitude.pitchspeed`) |
//! | airspeed | `airspeed_validated.true_airspeed_m_s` | when logged |
//! | altitude | `vehicle_global_position.alt` | AMSL, m, when logged |
//! | pitch | `vehicle_attitude.q` | the quaternion's pitch, `asin(2 (q0 q2 - q3 q1))` |
//!
//! The signals are put on the rate's time stamps by
//! one step (the `log` module's "Message-based logs").
//!
//! # Writing
//! [`write_ulog`] writes a [`FlightLog`] (the form `fly` logs) as those
//! default topics, so that `identify --log FILE.ulg` reads it with no
//! signal named: one message per sample and signal, `float` values (the
//! log's values rounded to single precision, as PX4 logs them), time
//! stamps in whole microseconds, the pitch as the quaternion
//! `[cos(theta/2), 0, sin(theta/2), 0]`, the command in `control[1]` of
//! eight (the others zero).

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::Path;

use super::data::{FlightLog, SignalNames};
use super::log::{microsecond_stamps, on_rate_stamps, LogSignals, StampedSignals};
use super::IdentifyError;

impl LogSignals {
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
pub fn read_ulog(path: &Path, topics: &LogSignals) -> Result<FlightLog, IdentifyError> {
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
    let mut series = got.series.into_iter();
    let mut next = || series.next().unwrap_or_default();
    let input = next();
    let output = next();
    let mut opt = |given: &Option<String>| given.as_ref().map(|_| next()).unwrap_or_default();
    let airspeed = opt(&topics.airspeed);
    let altitude = opt(&topics.altitude);
    let pitch = opt(&topics.pitch);
    on_rate_stamps(StampedSignals {
        origin,
        names: SignalNames {
            time: format!("{}.timestamp", parse_path(&topics.output)?.topic),
            input: topics.input.clone(),
            output: topics.output.clone(),
            airspeed: topics.airspeed.clone(),
            altitude: topics.altitude.clone(),
            pitch: topics.pitch.clone(),
        },
        input,
        output,
        airspeed,
        altitude,
        pitch,
    })
}

/// A topic the writer logs: its name and its one data field after the
/// timestamp (`float[n] name`, or `float name` when `n` is `None`).
struct WrittenTopic {
    topic: &'static str,
    field: &'static str,
    array: Option<usize>,
}

/// Writes `log` as a ULog of PX4's default topics (module docs).
///
/// # Errors
/// [`IdentifyError::Read`] (naming `path`) when the file cannot be
/// written, or when a time stamp is negative or not finite.
pub fn write_ulog(path: &Path, log: &FlightLog) -> Result<(), IdentifyError> {
    use yule_log::encode::Encode;
    use yule_log::model::{def, inst, msg};
    let origin = path.display().to_string();
    let err = |reason: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("ULog: {reason}"),
    };
    let stamps = microsecond_stamps(&log.time_s)
        .map_err(|t| err(format!("time {t} s cannot be a ULog time stamp")))?;
    let mut topics: Vec<(WrittenTopic, Vec<Vec<f32>>)> = Vec::new();
    let n = log.time_s.len();
    let control: Vec<Vec<f32>> = log
        .input
        .iter()
        .map(|&u| {
            let mut c = vec![0.0f32; 8];
            c[1] = u as f32;
            c
        })
        .collect();
    topics.push((
        WrittenTopic {
            topic: "actuator_controls_0",
            field: "control",
            array: Some(8),
        },
        control,
    ));
    topics.push((
        WrittenTopic {
            topic: "vehicle_angular_velocity",
            field: "xyz",
            array: Some(3),
        },
        log.output
            .iter()
            .map(|&q| vec![0.0, q as f32, 0.0])
            .collect(),
    ));
    if let Some(th) = &log.pitch_rad {
        topics.push((
            WrittenTopic {
                topic: "vehicle_attitude",
                field: "q",
                array: Some(4),
            },
            th.iter()
                .map(|&t| vec![(0.5 * t).cos() as f32, 0.0, (0.5 * t).sin() as f32, 0.0])
                .collect(),
        ));
    }
    if let Some(v) = &log.airspeed_m_s {
        topics.push((
            WrittenTopic {
                topic: "airspeed_validated",
                field: "true_airspeed_m_s",
                array: None,
            },
            v.iter().map(|&x| vec![x as f32]).collect(),
        ));
    }
    if let Some(h) = &log.altitude_m {
        topics.push((
            WrittenTopic {
                topic: "vehicle_global_position",
                field: "alt",
                array: None,
            },
            h.iter().map(|&x| vec![x as f32]).collect(),
        ));
    }
    let file = File::create(path).map_err(|e| err(e.to_string()))?;
    let mut w = BufWriter::new(file);
    let io = |e: std::io::Error| err(e.to_string());
    msg::UlogMessage::Header(msg::FileHeader {
        version: 1,
        timestamp: stamps.first().copied().unwrap_or(0),
    })
    .encode(&mut w)
    .map_err(io)?;
    msg::UlogMessage::FlagBits(msg::FlagBits {
        compat_flags: [0; 8],
        incompat_flags: [0; 8],
        appended_data_offsets: [0; 3],
    })
    .encode(&mut w)
    .map_err(io)?;
    let timestamp_type = def::TypeExpr {
        base_type: def::BaseType::UINT64,
        array_size: None,
    };
    let mut defs = Vec::with_capacity(topics.len());
    for (t, _) in &topics {
        let format = yule_log::model::Shared::new(def::Format {
            name: t.topic.into(),
            fields: vec![
                def::Field {
                    name: "timestamp".into(),
                    r#type: timestamp_type.clone(),
                },
                def::Field {
                    name: t.field.into(),
                    r#type: def::TypeExpr {
                        base_type: def::BaseType::FLOAT,
                        array_size: t.array,
                    },
                },
            ],
            padding: 0,
        });
        msg::UlogMessage::FormatDefinition((*format).clone())
            .encode(&mut w)
            .map_err(io)?;
        defs.push(format);
    }
    for (id, (t, _)) in topics.iter().enumerate() {
        msg::UlogMessage::AddSubscription(msg::Subscription {
            multi_id: 0,
            msg_id: id as u16,
            message_name: t.topic.into(),
        })
        .encode(&mut w)
        .map_err(io)?;
    }
    for k in 0..n {
        for (id, (t, values)) in topics.iter().enumerate() {
            let value = match t.array {
                Some(_) => inst::FieldValue::ArrayF32(values[k].clone()),
                None => inst::FieldValue::ScalarF32(values[k][0]),
            };
            let format = &defs[id];
            msg::UlogMessage::LoggedData(msg::LoggedData {
                timestamp: stamps[k],
                msg_id: id as u16,
                data: inst::Format {
                    timestamp: Some(stamps[k]),
                    name: t.topic.into(),
                    fields: vec![
                        inst::Field {
                            name: "timestamp".into(),
                            r#type: format.fields[0].r#type.clone(),
                            value: inst::FieldValue::ScalarU64(stamps[k]),
                        },
                        inst::Field {
                            name: t.field.into(),
                            r#type: format.fields[1].r#type.clone(),
                            value,
                        },
                    ],
                    multi_id_index: None,
                    def_format: format.clone(),
                },
            })
            .encode(&mut w)
            .map_err(io)?;
        }
    }
    w.flush().map_err(io)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_ulog_reads_back_as_the_log_to_single_precision() {
        use crate::identify::log::test_support::{a_log, assert_close as close, ulp};
        let dir = std::env::temp_dir().join(format!("imcpitch-ulog-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.ulg");
        let log = a_log();
        write_ulog(&path, &log).unwrap();
        let back = read_ulog(&path, &LogSignals::px4_fixed_wing()).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        close(&back.time_s, &log.time_s, 0.5e-6, "time");
        // f32 keeps 24 bits: one ulp of the largest value.
        close(&back.input, &log.input, ulp(0.1), "command");
        close(&back.output, &log.output, ulp(0.2), "rate");
        close(
            back.airspeed_m_s.as_deref().unwrap(),
            log.airspeed_m_s.as_deref().unwrap(),
            ulp(19.6),
            "airspeed",
        );
        close(
            back.altitude_m.as_deref().unwrap(),
            log.altitude_m.as_deref().unwrap(),
            ulp(100.0),
            "altitude",
        );
        // The quaternion's pitch: asin of products of two f32 values.
        close(
            back.pitch_rad.as_deref().unwrap(),
            log.pitch_rad.as_deref().unwrap(),
            4.0 * ulp(1.0),
            "pitch",
        );
        check_ulog_framing(&path.with_extension("absent")).unwrap_err();
    }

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
