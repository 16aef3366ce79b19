//! `imcpitch identify`: the pitch-rate model identified from a flight log
//! ([`imcpitch::identify`]), written as a vehicle file the other commands
//! read, with the fit's quality printed, in the file's comments and in a
//! JSON report beside it. Any error (a missing column, topic or message, a
//! time that does not increase, no excitation in the band, a truncated ULog
//! or DataFlash log, a model the design cannot serve) exits 2 and writes
//! nothing.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

use imcpitch::identify::log::CsvColumns;
use imcpitch::identify::{
    identify, read_csv, read_dataflash, read_ulog, vehicle_toml, FlightLog, HalfPlane,
    IdentifyOptions, LogSignals, StructureChoice, VehicleFlight, DEFAULT_MAX_DELAY_S,
};
use imcpitch::report::{write_atomic, write_json_atomic, FileSet};
use imcpitch::vehicle::Vehicle;

/// The CSV columns `imcpitch fly` writes (the defaults of a CSV log).
const FLY_TIME: &str = "t_s";
const FLY_INPUT: &str = "elevon_plant_norm";
const FLY_OUTPUT: &str = "q_meas_rad_s";
/// The envelope given to a vehicle without `--envelope`, relative to its speed.
const ENVELOPE_OF_SPEED: (f64, f64) = (0.8, 1.25);

/// Arguments of `imcpitch identify`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The log: CSV with a header line, PX4 ULog (`.ulg`) or ArduPilot
    /// DataFlash (`.bin`).
    #[arg(long)]
    log: PathBuf,
    /// CSV: the time column, s (default `t_s`, as `fly` writes it).
    #[arg(long)]
    time: Option<String>,
    /// The elevon command: a CSV column (default `elevon_plant_norm`), a
    /// ULog `topic.field[i]` (default `actuator_controls_0.control[1]`) or a
    /// DataFlash `MESSAGE.Field` with an optional `*F`, `/D` or `*deg`
    /// (default `AETR.Elev/4500`).
    #[arg(long)]
    input: Option<String>,
    /// The pitch rate, rad/s: a CSV column (default `q_meas_rad_s`), a
    /// ULog `topic.field[i]` (default `vehicle_angular_velocity.xyz[1]`) or a
    /// DataFlash signal (default `IMU.GyrY`).
    #[arg(long)]
    output: Option<String>,
    /// True airspeed, m/s (CSV column, ULog or DataFlash signal; the
    /// vehicle's speed is its mean over the segment).
    #[arg(long)]
    airspeed: Option<String>,
    /// Altitude above sea level, m (CSV column, ULog or DataFlash signal).
    #[arg(long)]
    altitude: Option<String>,
    /// Pitch angle, rad (CSV column, a ULog quaternion `topic.q`, or a
    /// DataFlash signal, default `ATT.Pitch*deg`): checks the rate's unit
    /// and sign against it.
    #[arg(long)]
    pitch: Option<String>,
    /// Start of the segment, s (log time; with --t1; default: detected
    /// from the excitation).
    #[arg(long, allow_negative_numbers = true, requires = "t1")]
    t0: Option<f64>,
    /// End of the segment, s.
    #[arg(long, allow_negative_numbers = true, requires = "t0")]
    t1: Option<f64>,
    /// The band to fit and judge, rad/s, `LO,HI` (default: the band the
    /// excitation covered).
    #[arg(long, value_name = "LO,HI", value_delimiter = ',')]
    band: Option<Vec<f64>>,
    /// Model structure: `auto` (the zero kept when significant), `zero`,
    /// `no-zero`.
    #[arg(long, default_value = "auto")]
    structure: StructureChoice,
    /// Longest delay searched, s.
    #[arg(long, default_value_t = DEFAULT_MAX_DELAY_S)]
    max_delay: f64,
    /// The vehicle's speed, m/s, when the log has no airspeed.
    #[arg(long)]
    speed: Option<f64>,
    /// The vehicle's envelope, m/s, `LO,HI` (default: 0.8 and 1.25 times
    /// its speed).
    #[arg(long, value_name = "LO,HI", value_delimiter = ',')]
    envelope: Option<Vec<f64>>,
    /// The vehicle's name (default: the output file's stem).
    #[arg(long)]
    name: Option<String>,
    /// Where to write the vehicle file (a JSON report `<stem>.identify.json`
    /// is written beside it).
    #[arg(long)]
    out: PathBuf,
}

fn has_extension(p: &Path, names: &[&str]) -> bool {
    p.extension()
        .is_some_and(|e| names.iter().any(|n| e.eq_ignore_ascii_case(n)))
}

fn read(args: &Args) -> anyhow::Result<FlightLog> {
    let ulog = has_extension(&args.log, &["ulg", "ulog"]);
    let dataflash = has_extension(&args.log, &["bin"]);
    if (ulog || dataflash) && args.time.is_some() {
        anyhow::bail!(
            "--time names a CSV column; a ULog's or DataFlash log's signals carry their \
             messages' time stamps"
        );
    }
    // A message-based log: its format's default signals, each replaced by
    // the flag that names it.
    let signals = |d: LogSignals| LogSignals {
        input: args.input.clone().unwrap_or(d.input),
        output: args.output.clone().unwrap_or(d.output),
        airspeed: args.airspeed.clone().or(d.airspeed),
        altitude: args.altitude.clone().or(d.altitude),
        pitch: args.pitch.clone().or(d.pitch),
    };
    if dataflash {
        Ok(read_dataflash(
            &args.log,
            &signals(LogSignals::arduplane()),
        )?)
    } else if ulog {
        Ok(read_ulog(
            &args.log,
            &signals(LogSignals::px4_fixed_wing()),
        )?)
    } else {
        let cols = CsvColumns {
            time: args.time.clone().unwrap_or(FLY_TIME.into()),
            input: args.input.clone().unwrap_or(FLY_INPUT.into()),
            output: args.output.clone().unwrap_or(FLY_OUTPUT.into()),
            airspeed: args.airspeed.clone(),
            altitude: args.altitude.clone(),
            pitch: args.pitch.clone(),
        };
        Ok(read_csv(&args.log, &cols)?)
    }
}

/// A `LO,HI` pair.
fn pair(what: &str, v: &Option<Vec<f64>>) -> anyhow::Result<Option<(f64, f64)>> {
    match v.as_deref() {
        None => Ok(None),
        Some([lo, hi]) => Ok(Some((*lo, *hi))),
        Some(other) => anyhow::bail!("{what} takes two values, LO,HI; got {other:?}"),
    }
}

fn vehicle_name(args: &Args) -> String {
    if let Some(n) = &args.name {
        return n.clone();
    }
    let stem = args
        .out
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let clean: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if clean.is_empty() {
        "identified".into()
    } else {
        clean
    }
}

/// Runs `imcpitch identify`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let Some(file_name) = args
        .out
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
    else {
        anyhow::bail!("--out {} names no file", args.out.display());
    };
    let log = read(&args)?;
    let opts = IdentifyOptions {
        range_s: args.t0.zip(args.t1),
        band_rad_s: pair("--band", &args.band)?,
        structure: args.structure,
        max_delay_s: args.max_delay,
    };
    let started = std::time::Instant::now();
    let id = identify(&log, &opts).with_context(|| format!("identifying {}", log.origin))?;
    let elapsed = started.elapsed().as_secs_f64();
    let speed = match (id.condition.airspeed_m_s, args.speed) {
        (_, Some(v)) => v,
        (Some(v), None) => v,
        (None, None) => anyhow::bail!(
            "{}: no airspeed: give --airspeed (a column or signal of the log) or --speed V",
            log.origin
        ),
    };
    let envelope = pair("--envelope", &args.envelope)?
        .unwrap_or((ENVELOPE_OF_SPEED.0 * speed, ENVELOPE_OF_SPEED.1 * speed));
    let flight = VehicleFlight {
        speed_m_s: speed,
        envelope_m_s: envelope,
        altitude_m: id.condition.altitude_m,
    };
    let name = vehicle_name(&args);
    let source = format!(
        "{} (time {}, command {}, rate {})",
        log.origin, log.names.time, log.names.input, log.names.output
    );
    let text = vehicle_toml(&name, &id, &flight, &source);
    // The file must be one the design serves: read it back before writing.
    let vehicle =
        Vehicle::from_toml(&text, &args.out.display().to_string()).with_context(|| {
            format!(
                "the identified model of {} is not a vehicle the design accepts",
                log.origin
            )
        })?;
    vehicle.designs().with_context(|| {
        format!(
            "the identified model of {} cannot be designed for",
            log.origin
        )
    })?;
    let p = &id.fit.parameters;
    let se = &id.fit.std_errors;
    outln!(
        "segment {:.3}..{:.3} s ({}), {} samples at {:.2} Hz{}",
        id.segment.t0_s,
        id.segment.t1_s,
        if id.segment.detected {
            "detected"
        } else {
            "given"
        },
        id.segment.end - id.segment.first,
        1.0 / id.ts_s,
        if id.resampled { " (resampled)" } else { "" }
    );
    outln!(
        "band {:.3}..{:.3} rad/s ({})",
        id.band_rad_s.0,
        id.band_rad_s.1,
        if id.band_given { "given" } else { "excited" }
    );
    outln!(
        "structure {} ({})",
        id.fit.structure.formula(),
        id.structure_rule
    );
    outln!("  b1 = {:>12.5} +- {:.5}", p.b1, se.b1);
    outln!("  b0 = {:>12.5} +- {:.5}", p.b0, se.b0);
    outln!("  a1 = {:>12.5} +- {:.5}", p.a1, se.a1);
    outln!("  a0 = {:>12.5} +- {:.5}", p.a0, se.a0);
    outln!(
        "  delay = {:.3} s +- {:.4} (1 ms grid; continuous optimum {:.5} s)",
        p.delay_s,
        se.delay_s,
        id.fit.delay_continuous_s
    );
    let c = &id.fit.std_errors_coloured;
    outln!(
        "  (+- white-residual; for the residuals' own colour, {} lags: b1 {:.5}, b0 {:.5}, a1 {:.5}, a0 {:.5}, delay {:.4} s)",
        id.fit.coloured_lags, c.b1, c.b0, c.a1, c.a0, c.delay_s
    );
    if let Some(z) = &id.zero {
        outln!(
            "  zero {:+.4} +- {:.4} rad/s: {} half-plane, confidence {}",
            z.zero_rad_s,
            z.std_error_rad_s,
            if z.half_plane == HalfPlane::Right {
                "right"
            } else {
                "left"
            },
            imcpitch::identify::vehicle_file_confidence(z.confidence)
        );
    }
    outln!(
        "fit: held-out NRMSE {:.4} (estimation {:.4}); residual lag-1 correlation {:.2}",
        id.nrmse_holdout,
        id.nrmse_estimation,
        id.fit.residual_lag1
    );
    let b = &id.band_error;
    outln!(
        "against the spectral estimate over the band: worst {:.3} dB, {:.3} deg (rms {:.3} dB, {:.3} deg; {} frequencies)",
        b.worst_db, b.worst_deg, b.rms_db, b.rms_deg, b.points
    );
    outln!(
        "flight: {:.3} m/s{}, envelope {:.2}..{:.2} m/s; identified in {:.3} s",
        speed,
        flight
            .altitude_m
            .map_or(String::new(), |h| format!(", {h:.1} m")),
        envelope.0,
        envelope.1,
        elapsed
    );
    let dir = match args.out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let stem = file_name
        .rsplit_once('.')
        .map_or(file_name.as_str(), |(s, _)| s)
        .to_string();
    let report_name = format!("{stem}.identify.json");
    #[derive(serde::Serialize)]
    struct Report<'a> {
        log: &'a str,
        signals: &'a imcpitch::identify::SignalNames,
        vehicle: &'a str,
        identification: &'a imcpitch::identify::Identification,
        elapsed_s: f64,
    }
    let mut set = FileSet::new(&dir)?;
    write_atomic(set.path(&file_name), text.as_bytes())?;
    write_json_atomic(
        set.path(&report_name),
        &Report {
            log: &log.origin,
            signals: &log.names,
            vehicle: vehicle.name(),
            identification: &id,
            elapsed_s: elapsed,
        },
    )?;
    set.commit()?;
    outln!(
        "wrote {}, {}",
        args.out.display(),
        dir.join(report_name).display()
    );
    Ok(ExitCode::SUCCESS)
}
