//! ArduPilot DataFlash (`.bin`): read with the `ardupilot-binlog` crate (a
//! streaming parser whose message formats come from the log's own `FMT`
//! messages), written here.
//!
//! # Reading
//! Each signal is `MESSAGE.Field`, optionally scaled: `MESSAGE.Field*F` or
//! `MESSAGE.Field/D` with a number, or `*deg` for degrees to radians. A
//! message with an instance field `I` (IMU, ARSP) is read at instance 0
//! only. Its time is the message's `TimeUS` (or `TimeMS`). The defaults
//! ([`LogSignals::arduplane`]):
//!
//! | signal | message.field | note |
//! | :-- | :-- | :-- |
//! | command | `AETR.Elev/4500` | ArduPlane's pre-mixer elevator, -4500..4500, positive nose up |
//! | rate | `IMU.GyrY` | body y rate of the first IMU, rad/s |
//! | airspeed | `ARSP.Airspeed` | m/s, when logged |
//! | altitude | `POS.Alt` | AMSL, m, when logged |
//! | pitch | `ATT.Pitch*deg` | degrees in the log |
//!
//! The pitch check of [`super::identify`] catches a command or rate of the
//! wrong sign or unit. The signals are put on the rate's stamps by
//! one step (the `log` module's "Message-based logs").
//!
//! The crate skips damaged bytes and stops quietly at a message cut short
//! by the end of the file; [`check_dataflash_framing`] walks the file first
//! and names such a cut.
//!
//! # Writing
//! [`write_dataflash`] writes a [`FlightLog`] (the form `fly` logs) as those
//! default messages, with `FMT` messages first, so that `identify --log
//! FILE.bin` reads it with no signal named. The messages carry ArduPlane's
//! names and field names, each with the fields identification needs (a
//! DataFlash log describes its own layouts in its `FMT` messages, so any
//! reader reads them): `AETR` `Qhhhhhhf` (the command as `round(4500 u)`,
//! so quantised to 1/4500), `IMU` `QBfff` (instance and gyro), `ATT`
//! `Qffffff` (degrees), `ARSP` `QBff`, `POS` `QLLfff` (latitude and
//! longitude zero); floats in single precision, time in whole
//! microseconds.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

use super::data::{FlightLog, SignalNames};
use super::log::{microsecond_stamps, on_rate_stamps, LogSignals, StampedSignals};
use super::IdentifyError;

/// The first two bytes of every DataFlash message.
const MAGIC: [u8; 2] = [0xA3, 0x95];
/// The message type of a format definition.
const FMT_TYPE: u8 = 0x80;
/// A format definition's length, header included.
const FMT_LENGTH: u8 = 89;
/// The full scale of ArduPlane's `AETR` surface outputs.
const AETR_FULL_SCALE: f64 = 4500.0;

impl LogSignals {
    /// ArduPlane's messages (module docs).
    pub fn arduplane() -> Self {
        Self {
            input: "AETR.Elev/4500".into(),
            output: "IMU.GyrY".into(),
            airspeed: Some("ARSP.Airspeed".into()),
            altitude: Some("POS.Alt".into()),
            pitch: Some("ATT.Pitch*deg".into()),
        }
    }
}

/// `MESSAGE.Field` with its scale.
#[derive(Debug, Clone, PartialEq)]
struct Signal {
    message: String,
    field: String,
    scale: f64,
}

fn parse_signal(s: &str) -> Result<Signal, IdentifyError> {
    let bad = |why: &str| {
        IdentifyError::invalid(
            "DataFlash signal",
            format!("{s:?} {why} (MESSAGE.Field, MESSAGE.Field*F, MESSAGE.Field/D or MESSAGE.Field*deg)"),
        )
    };
    let (path, scale) = if let Some((p, f)) = s.split_once('*') {
        let f = if f == "deg" {
            std::f64::consts::PI / 180.0
        } else {
            f.parse::<f64>()
                .map_err(|_| bad("has a factor that is not a number"))?
        };
        (p, f)
    } else if let Some((p, d)) = s.split_once('/') {
        let d = d
            .parse::<f64>()
            .map_err(|_| bad("has a divisor that is not a number"))?;
        (p, 1.0 / d)
    } else {
        (s, 1.0)
    };
    if !(scale.is_finite() && scale != 0.0) {
        return Err(bad("has a scale that is zero or not finite"));
    }
    let (message, field) = path.split_once('.').ok_or_else(|| bad("has no '.'"))?;
    if message.is_empty() || field.is_empty() {
        return Err(bad("has an empty message or field"));
    }
    Ok(Signal {
        message: message.into(),
        field: field.into(),
        scale,
    })
}

/// Checks that a DataFlash log's last message is whole: walks the
/// messages by the lengths their `FMT` messages give (resynchronising on
/// the two magic bytes past damaged bytes, as the reader does) and fails
/// when a message runs past the end of the file.
///
/// # Errors
/// [`IdentifyError::Read`] for a file that cannot be read, one that does
/// not start with a DataFlash message, or a truncated one (naming the
/// message and the offsets).
pub fn check_dataflash_framing(path: &Path) -> Result<(), IdentifyError> {
    let origin = path.display().to_string();
    let err = |reason: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("DataFlash: {reason}"),
    };
    let f = File::open(path).map_err(|e| err(e.to_string()))?;
    let len = f.metadata().map_err(|e| err(e.to_string()))?.len();
    let mut r = BufReader::new(f);
    let mut lengths: HashMap<u8, u8> = HashMap::from([(FMT_TYPE, FMT_LENGTH)]);
    let mut at = 0u64;
    let mut messages = 0u64;
    let mut byte = [0u8; 1];
    let mut read_byte =
        |r: &mut BufReader<File>| -> Option<u8> { r.read_exact(&mut byte).ok().map(|_| byte[0]) };
    let mut previous: Option<u8> = None;
    while at < len {
        // The two magic bytes (skipping anything else, as the reader does).
        let Some(b) = read_byte(&mut r) else { break };
        at += 1;
        if previous != Some(MAGIC[0]) || b != MAGIC[1] {
            if at == 1 && b != MAGIC[0] {
                return Err(err(
                    "not a DataFlash log (it does not start with 0xA3 0x95)".into(),
                ));
            }
            previous = Some(b);
            continue;
        }
        previous = None;
        let start = at - 2;
        let Some(kind) = read_byte(&mut r) else {
            return Err(err(format!(
                "truncated: the message at byte {start} has no type byte ({len} bytes, after \
                 {messages} whole messages)"
            )));
        };
        at += 1;
        let Some(&length) = lengths.get(&kind) else {
            continue;
        };
        let end = start + u64::from(length);
        if end > len {
            return Err(err(format!(
                "truncated: message {} (type {kind}, {length} bytes) at byte {start} ends at byte \
                 {end}, past the end of the file ({len} bytes)",
                messages + 1
            )));
        }
        let mut payload = vec![0u8; usize::from(length).saturating_sub(3)];
        r.read_exact(&mut payload).map_err(|e| err(e.to_string()))?;
        at = end;
        if kind == FMT_TYPE && payload.len() >= 2 {
            lengths.insert(payload[0], payload[1]);
        }
        messages += 1;
    }
    Ok(())
}

/// Reads a DataFlash log's command and rate (and airspeed, altitude,
/// pitch where the log has them) onto the rate's time stamps (module
/// docs).
///
/// # Errors
/// [`IdentifyError::Invalid`] for a signal that does not parse;
/// [`IdentifyError::Read`] for a file that cannot be read or is truncated
/// ([`check_dataflash_framing`]); [`IdentifyError::Missing`] for a command
/// or rate message or field the log does not have (naming what it has);
/// as [`FlightLog::check`].
pub fn read_dataflash(path: &Path, signals: &LogSignals) -> Result<FlightLog, IdentifyError> {
    let origin = path.display().to_string();
    let mut names = vec![signals.input.clone(), signals.output.clone()];
    let optional = [&signals.airspeed, &signals.altitude, &signals.pitch];
    names.extend(
        optional
            .iter()
            .copied()
            .map(|o| o.clone().unwrap_or_default()),
    );
    let parsed: Vec<Option<Signal>> = names
        .iter()
        .map(|n| (!n.is_empty()).then(|| parse_signal(n)).transpose())
        .collect::<Result<_, _>>()?;
    check_dataflash_framing(path)?;
    let read_err = |e: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("DataFlash: {e}"),
    };
    let file = ardupilot_binlog::File::open(path).map_err(|e| read_err(e.to_string()))?;
    let mut reader = file.entries().map_err(|e| read_err(e.to_string()))?;
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); parsed.len()];
    let mut seen = BTreeSet::new();
    for entry in reader.by_ref() {
        let entry = entry.map_err(|e| read_err(e.to_string()))?;
        if entry.msg_type == FMT_TYPE {
            continue;
        }
        seen.insert(entry.name.clone());
        if entry.get_i64("I").is_some_and(|i| i != 0) {
            continue;
        }
        let Some(t_us) = entry.timestamp_usec else {
            continue;
        };
        for (j, s) in parsed.iter().enumerate() {
            let Some(s) = s else { continue };
            if s.message != entry.name {
                continue;
            }
            if let Some(v) = entry.get_f64(&s.field) {
                series[j].push((t_us as f64 * 1e-6, v * s.scale));
            }
        }
    }
    let fields: BTreeMap<String, Vec<String>> = reader
        .formats()
        .values()
        .map(|f| (f.name.clone(), f.labels.to_vec()))
        .collect();
    for j in 0..2 {
        if series[j].is_empty() {
            let s = parsed[j]
                .as_ref()
                .expect("command and rate are always named");
            return Err(match fields.get(&s.message) {
                Some(labels) if !labels.contains(&s.field) => IdentifyError::Missing {
                    origin,
                    what: "field",
                    name: names[j].clone(),
                    available: labels.join(", "),
                },
                _ => IdentifyError::Missing {
                    origin,
                    what: "message",
                    name: s.message.clone(),
                    available: seen.into_iter().collect::<Vec<_>>().join(", "),
                },
            });
        }
    }
    let mut it = series.into_iter();
    let mut next = || it.next().unwrap_or_default();
    let input = next();
    let output = next();
    let (airspeed, altitude, pitch) = (next(), next(), next());
    let rate = parsed[1].as_ref().expect("the rate is always named");
    on_rate_stamps(StampedSignals {
        origin,
        names: SignalNames {
            time: format!("{}.TimeUS", rate.message),
            input: signals.input.clone(),
            output: signals.output.clone(),
            airspeed: signals.airspeed.clone(),
            altitude: signals.altitude.clone(),
            pitch: signals.pitch.clone(),
        },
        input,
        output,
        airspeed,
        altitude,
        pitch,
    })
}

/// One message layout the writer uses.
struct Layout {
    kind: u8,
    name: &'static [u8; 4],
    format: &'static str,
    labels: &'static str,
}

/// The payload size of a format string (the writer's field types).
fn payload_bytes(format: &str) -> usize {
    format
        .chars()
        .map(|c| match c {
            'Z' => 64,
            'N' => 16,
            'Q' => 8,
            'f' | 'L' | 'n' => 4,
            'h' => 2,
            'B' => 1,
            other => unreachable!("the writer's layouts use no field type {other:?}"),
        })
        .sum()
}

fn fmt_message(l: &Layout) -> Vec<u8> {
    let mut m = Vec::with_capacity(usize::from(FMT_LENGTH));
    m.extend_from_slice(&MAGIC);
    m.push(FMT_TYPE);
    m.push(l.kind);
    m.push((3 + payload_bytes(l.format)) as u8);
    m.extend_from_slice(l.name);
    let mut format = [0u8; 16];
    format[..l.format.len()].copy_from_slice(l.format.as_bytes());
    m.extend_from_slice(&format);
    let mut labels = [0u8; 64];
    labels[..l.labels.len()].copy_from_slice(l.labels.as_bytes());
    m.extend_from_slice(&labels);
    m
}

/// Writes `log` as a DataFlash log in ArduPlane's message names (module
/// docs).
///
/// # Errors
/// [`IdentifyError::Read`] (naming `path`) when the file cannot be
/// written, or when a time stamp is negative or not finite.
pub fn write_dataflash(path: &Path, log: &FlightLog) -> Result<(), IdentifyError> {
    let origin = path.display().to_string();
    let err = |reason: String| IdentifyError::Read {
        origin: origin.clone(),
        reason: format!("DataFlash: {reason}"),
    };
    let fmt = Layout {
        kind: FMT_TYPE,
        name: b"FMT\0",
        format: "BBnNZ",
        labels: "Type,Length,Name,Format,Labels",
    };
    let aetr = Layout {
        kind: 0x81,
        name: b"AETR",
        format: "Qhhhhhhf",
        labels: "TimeUS,Ail,Elev,Thr,Rudd,Flap,Steer,SS",
    };
    let imu = Layout {
        kind: 0x82,
        name: b"IMU\0",
        format: "QBfff",
        labels: "TimeUS,I,GyrX,GyrY,GyrZ",
    };
    let att = Layout {
        kind: 0x83,
        name: b"ATT\0",
        format: "Qffffff",
        labels: "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw",
    };
    let arsp = Layout {
        kind: 0x84,
        name: b"ARSP",
        format: "QBff",
        labels: "TimeUS,I,Airspeed,DiffPress",
    };
    let pos = Layout {
        kind: 0x85,
        name: b"POS\0",
        format: "QLLfff",
        labels: "TimeUS,Lat,Lng,Alt,RelHomeAlt,RelOriginAlt",
    };
    let stamps = microsecond_stamps(&log.time_s)
        .map_err(|t| err(format!("time {t} s cannot be a DataFlash time stamp")))?;
    let file = File::create(path).map_err(|e| err(e.to_string()))?;
    let mut w = BufWriter::new(file);
    let io = |e: std::io::Error| err(e.to_string());
    let mut layouts = vec![&fmt, &aetr, &imu];
    if log.pitch_rad.is_some() {
        layouts.push(&att);
    }
    if log.airspeed_m_s.is_some() {
        layouts.push(&arsp);
    }
    if log.altitude_m.is_some() {
        layouts.push(&pos);
    }
    for l in &layouts {
        w.write_all(&fmt_message(l)).map_err(io)?;
    }
    let mut m = Vec::with_capacity(64);
    let mut put = |w: &mut BufWriter<File>, kind: u8, t_us: u64, body: &[u8]| {
        m.clear();
        m.extend_from_slice(&MAGIC);
        m.push(kind);
        m.extend_from_slice(&t_us.to_le_bytes());
        m.extend_from_slice(body);
        w.write_all(&m)
    };
    let f32b = |x: f64| (x as f32).to_le_bytes();
    for (k, &t_us) in stamps.iter().enumerate() {
        let elev = (AETR_FULL_SCALE * log.input[k])
            .round()
            .clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16;
        let mut body = Vec::with_capacity(20);
        body.extend_from_slice(&0i16.to_le_bytes());
        body.extend_from_slice(&elev.to_le_bytes());
        for _ in 0..4 {
            body.extend_from_slice(&0i16.to_le_bytes());
        }
        body.extend_from_slice(&1.0f32.to_le_bytes());
        put(&mut w, aetr.kind, t_us, &body).map_err(io)?;
        let mut body = vec![0u8];
        body.extend_from_slice(&f32b(0.0));
        body.extend_from_slice(&f32b(log.output[k]));
        body.extend_from_slice(&f32b(0.0));
        put(&mut w, imu.kind, t_us, &body).map_err(io)?;
        if let Some(th) = &log.pitch_rad {
            let mut body = Vec::with_capacity(24);
            for v in [0.0, 0.0, 0.0, th[k].to_degrees(), 0.0, 0.0] {
                body.extend_from_slice(&f32b(v));
            }
            put(&mut w, att.kind, t_us, &body).map_err(io)?;
        }
        if let Some(v) = &log.airspeed_m_s {
            let mut body = vec![0u8];
            body.extend_from_slice(&f32b(v[k]));
            body.extend_from_slice(&f32b(0.0));
            put(&mut w, arsp.kind, t_us, &body).map_err(io)?;
        }
        if let Some(h) = &log.altitude_m {
            let mut body = Vec::with_capacity(20);
            body.extend_from_slice(&0i32.to_le_bytes());
            body.extend_from_slice(&0i32.to_le_bytes());
            for v in [h[k], 0.0, 0.0] {
                body.extend_from_slice(&f32b(v));
            }
            put(&mut w, pos.kind, t_us, &body).map_err(io)?;
        }
    }
    w.flush().map_err(io)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::log::test_support::{a_log, assert_close as close, ulp};

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("imcpitch-df-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("a.bin")
    }

    #[test]
    fn signals_parse_with_their_scales() {
        let s = parse_signal("AETR.Elev/4500").unwrap();
        assert_eq!((s.message.as_str(), s.field.as_str()), ("AETR", "Elev"));
        assert_eq!(s.scale, 1.0 / 4500.0);
        assert_eq!(
            parse_signal("ATT.Pitch*deg").unwrap().scale,
            std::f64::consts::PI / 180.0
        );
        assert_eq!(parse_signal("RATE.P*2").unwrap().scale, 2.0);
        assert_eq!(parse_signal("IMU.GyrY").unwrap().scale, 1.0);
        for bad in [
            "IMU",
            ".GyrY",
            "IMU.",
            "IMU.GyrY*x",
            "IMU.GyrY/0",
            "IMU.GyrY/abc",
        ] {
            assert!(parse_signal(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_written_dataflash_log_reads_back_as_the_log() {
        let path = temp("roundtrip");
        let log = a_log();
        write_dataflash(&path, &log).unwrap();
        let back = read_dataflash(&path, &LogSignals::arduplane()).unwrap();
        close(&back.time_s, &log.time_s, 0.5e-6, "time");
        // The command is written as round(4500 u): half a count.
        close(&back.input, &log.input, 0.5 / 4500.0 + 1e-15, "command");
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
        // Degrees in single precision, back to radians.
        close(
            back.pitch_rad.as_deref().unwrap(),
            log.pitch_rad.as_deref().unwrap(),
            2.0 * ulp(0.05),
            "pitch",
        );
        check_dataflash_framing(&path).unwrap();
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn a_cut_log_a_missing_message_and_a_missing_field_are_named() {
        let path = temp("bad");
        let log = a_log();
        write_dataflash(&path, &log).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() - 5]).unwrap();
        let e = read_dataflash(&path, &LogSignals::arduplane())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("truncated") && e.contains("past the end of the file"),
            "{e}"
        );
        std::fs::write(&path, &bytes).unwrap();
        let e = read_dataflash(
            &path,
            &LogSignals {
                output: "RATE.P*deg".into(),
                ..LogSignals::arduplane()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("no message \"RATE\"") && e.contains("AETR, ARSP, ATT, IMU, POS"),
            "{e}"
        );
        let e = read_dataflash(
            &path,
            &LogSignals {
                output: "IMU.GyrQ".into(),
                ..LogSignals::arduplane()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("no field \"IMU.GyrQ\"") && e.contains("TimeUS, I, GyrX, GyrY, GyrZ"),
            "{e}"
        );
        std::fs::write(&path, b"not a log at all").unwrap();
        let e = read_dataflash(&path, &LogSignals::arduplane())
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a DataFlash log"), "{e}");
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }
}
