//! `imcpitch fly`: one scheme on the linear or the JSBSim plant; writes the
//! trace CSV, a stacked plot and the Table 2 metrics.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use imcpitch::autopilot::{ActuatorConfig, AutopilotConfig, Discretisation, SensorConfig};
use imcpitch::campaign::run::columns::Cell;
use imcpitch::campaign::run::record::{column_index, run_columns, Section};
use imcpitch::campaign::run::{RunOutcome, RunParams, RunRecord};
use imcpitch::campaign::{judge, CampaignError, JudgedRow, Requirements};
use imcpitch::design::Scheme;
use imcpitch::flight::{
    run_flight, trace_plot, DisturbanceReading, FlightMetrics, FlightOptions, FlightResult,
    FlightSetup, LoopBreak, PlantKind, Scenario, ScenarioKind, SetupOptions, ThrottleLaw,
    ThrottleMode,
};
use imcpitch::report::{
    fmt_sig, stacked_time_plot, write_atomic, write_json_atomic, FileSet, MarkdownTable,
};
use imcpitch::vehicle::{AircraftDir, Vehicle};

use super::campaign::VerdictArgs;
use super::vehicle::{AircraftArgs, VehicleArgs};

/// Options shared by `fly` and `compare`: the plant set-up and the autopilot.
#[derive(clap::Args, Debug, Clone)]
pub struct FlightArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub aircraft: AircraftArgs,
    /// Trim true airspeed, m/s (JSBSim plants; default: the vehicle's
    /// identification speed, 18 for the paper's).
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Transport delay of the command path, s (default: the vehicle's
    /// identified delay, 0.0632 for the paper's).
    #[arg(long, allow_negative_numbers = true)]
    pub delay: Option<f64>,
    /// Scenario.
    #[arg(long, value_enum, default_value_t = ScenarioKind::Paper)]
    pub scenario: ScenarioKind,
    /// How the scenario's eta and rho act: `sensor` (the paper's reading:
    /// added to the measured q and theta) or `input` (their input
    /// equivalents, moments the airframe feels: eta / Q_d(0) as a step and
    /// a pulse of area rho / Q_d(0) at the plant input). Only for a
    /// scenario with disturbances (paper).
    #[arg(long, value_enum, default_value_t = DisturbanceReading::Sensor)]
    pub disturbance: DisturbanceReading,
    /// Autopilot rate, Hz (default: 200, or the rate recorded for an
    /// existing aircraft's vehicle).
    #[arg(long)]
    pub rate_hz: Option<f64>,
    /// Plant (JSBSim) integration rate, Hz; the linear plant uses the same
    /// (default: 1000, or the rate recorded for an existing aircraft's
    /// vehicle).
    #[arg(long)]
    pub plant_rate_hz: Option<f64>,
    /// Tustin pre-warp frequency of the controller blocks, rad/s.
    #[arg(long)]
    pub prewarp: Option<f64>,
    /// Throttle law of the JSBSim plants, as a campaign spec's `throttle`:
    /// `airspeed-hold` (PI airspeed hold, the default: the paper's 30 deg
    /// step is a climb the trim throttle cannot sustain) or `hold-trim`
    /// (throttle held at its trim value).
    #[arg(long, value_enum, default_value_t = ThrottleLaw::AirspeedHold)]
    pub throttle: ThrottleLaw,
    /// Airspeed-hold proportional gain, throttle per m/s (with `--throttle
    /// airspeed-hold` only).
    #[arg(long)]
    pub speed_kp: Option<f64>,
    /// Airspeed-hold integral gain, throttle per m (with `--throttle
    /// airspeed-hold` only).
    #[arg(long)]
    pub speed_ki: Option<f64>,
    /// Elevon command rate limit, normalised units per second.
    #[arg(long, allow_negative_numbers = true)]
    pub rate_limit: Option<f64>,
    /// Pitch-rate sensor noise, standard deviation, rad/s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub q_noise: f64,
    /// Pitch-angle sensor noise, standard deviation, rad.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub theta_noise: f64,
    /// Seed of the sensor noise and of JSBSim's turbulence.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

impl FlightArgs {
    /// The autopilot configuration, `--rate-hz` else `default_rate_hz`.
    pub fn autopilot(&self, default_rate_hz: f64) -> AutopilotConfig {
        AutopilotConfig {
            rate_hz: self.rate_hz.unwrap_or(default_rate_hz),
            discretisation: Discretisation::Tustin {
                prewarp_rad_s: self.prewarp,
            },
            actuator: ActuatorConfig {
                limit_norm: 1.0,
                rate_limit_norm_per_s: self.rate_limit,
            },
            sensors: SensorConfig {
                q_noise_std_rad_s: self.q_noise,
                theta_noise_std_rad: self.theta_noise,
                ..SensorConfig::default()
            },
            seed: self.seed,
            ..AutopilotConfig::default()
        }
    }

    /// The speed flown: `--speed`, else the vehicle's.
    pub fn speed_m_s(&self, vehicle: &Vehicle) -> f64 {
        self.speed.unwrap_or(vehicle.flight().speed_m_s)
    }

    /// The delay flown: `--delay`, else the vehicle's.
    pub fn delay_s(&self, vehicle: &Vehicle) -> f64 {
        self.delay.unwrap_or(vehicle.model().delay_s())
    }

    /// The flight's options for `vehicle` (the loop break closed).
    pub fn options(&self, vehicle: &Vehicle) -> SetupOptions {
        let defaults = SetupOptions::for_vehicle(vehicle);
        SetupOptions {
            speed_m_s: self.speed_m_s(vehicle),
            delay_s: self.delay_s(vehicle),
            plant_rate_hz: self.plant_rate_hz.unwrap_or(defaults.plant_rate_hz),
            throttle: match self.throttle.mode() {
                ThrottleMode::AirspeedHold {
                    kp_per_m_s,
                    ki_per_m,
                } => ThrottleMode::AirspeedHold {
                    kp_per_m_s: self.speed_kp.unwrap_or(kp_per_m_s),
                    ki_per_m: self.speed_ki.unwrap_or(ki_per_m),
                },
                hold => hold,
            },
            elevon_effectiveness: 1.0,
            mass: imcpitch::aircraft::MassDispersion::default(),
            plant_seed: self.seed,
            autopilot: self.autopilot(defaults.autopilot.rate_hz),
            flight: FlightOptions::default(),
        }
    }

    /// `vehicle` and, when a plant needs it, its aircraft folder.
    pub fn vehicle_and_aircraft_of(
        &self,
        vehicle: Vehicle,
        plants: &[PlantKind],
    ) -> anyhow::Result<(Vehicle, Option<AircraftDir>)> {
        // The matched wing's folder; an existing aircraft is the vehicle's.
        let aircraft = if plants
            .iter()
            .any(|p| p.hypothesis().is_some() && !p.is_existing())
        {
            Some(self.aircraft.resolve(&vehicle)?)
        } else {
            None
        };
        Ok((vehicle, aircraft))
    }

    /// The scenario flown: the kind's, with the disturbance reading.
    ///
    /// # Errors
    /// `--disturbance input` for a scenario without disturbances (the flag
    /// cannot apply).
    pub fn scenario(&self) -> anyhow::Result<Scenario> {
        let s = self.scenario.scenario();
        anyhow::ensure!(
            self.disturbance == DisturbanceReading::Sensor || has_disturbances(&s),
            "--disturbance {} cannot apply: scenario {} has no eta or rho disturbance (only paper has)",
            self.disturbance,
            self.scenario.id()
        );
        Ok(Scenario {
            disturbance: self.disturbance,
            ..s
        })
    }

    /// The scenario's name in file stems and titles: the kind's, with
    /// `-input` under the input reading.
    pub fn scenario_label(&self) -> String {
        match self.disturbance {
            DisturbanceReading::Sensor => self.scenario.id().to_string(),
            DisturbanceReading::Input => format!("{}-input", self.scenario.id()),
        }
    }

    /// Refuses the flags that cannot apply to this flight (see `imcpitch
    /// fly --help`): the airspeed-hold gains under another throttle law.
    ///
    /// # Errors
    /// The flag named.
    pub fn check_applicable(&self) -> anyhow::Result<()> {
        if self.throttle != ThrottleLaw::AirspeedHold {
            for (flag, v) in [("--speed-kp", self.speed_kp), ("--speed-ki", self.speed_ki)] {
                anyhow::ensure!(
                    v.is_none(),
                    "{flag} cannot apply: it is a gain of the airspeed hold, and --throttle is {}",
                    self.throttle
                );
            }
        }
        Ok(())
    }
}

/// Arguments of `imcpitch fly`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scheme.
    #[arg(long, value_enum, default_value_t = Scheme::ImcI)]
    scheme: Scheme,
    /// Plant (default: `aircraft`, the vehicle's own JSBSim aircraft, for a
    /// vehicle with an `[aircraft]` table; else `identified`, its matched
    /// wing).
    #[arg(long, value_enum)]
    plant: Option<PlantKind>,
    #[command(flatten)]
    flight: FlightArgs,
    /// Extra delay at the plant input (loop break), s.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    extra_delay: f64,
    /// Gain multiplier at the plant input (loop break).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    gain: f64,
    /// Output folder.
    #[arg(long, default_value = "results/fly")]
    out: PathBuf,
    /// Replay a campaign's run: the campaign folder (with `--run N`). The
    /// run is flown as the campaign flew its main flight (its spec, vehicle,
    /// aircraft, rates, throttle law, scenario and parameters), bit for
    /// bit, and its metrics are checked against its row of `runs.csv`; the
    /// flight's own options cannot be given with it.
    #[arg(
        long,
        value_name = "DIR",
        requires = "run",
        conflicts_with_all = [
            "scheme", "plant", "speed", "delay", "scenario", "disturbance", "rate_hz",
            "plant_rate_hz", "prewarp", "throttle", "speed_kp", "speed_ki", "rate_limit",
            "q_noise", "theta_noise", "seed", "vehicle", "aircraft", "extra_delay", "gain",
        ]
    )]
    from: Option<PathBuf>,
    /// The run (its `index` in `runs.csv`) to replay with `--from DIR`.
    #[arg(long, value_name = "N", requires = "from")]
    run: Option<u64>,
    /// `--require FILE`: judge the flight against requirements on its
    /// `runs.csv` columns (exit 1 if one fails, unless `--no-fail`).
    #[command(flatten)]
    verdict: VerdictArgs,
    #[command(flatten)]
    excitation: ExcitationArgs,
}

/// `fly --excitation`: an identification manoeuvre (issue 25).
#[derive(clap::Args, Debug, Default)]
pub struct ExcitationArgs {
    /// Fly an identification manoeuvre: attitude hold with this signal
    /// added to the command at the plant input (multisine, chirp or
    /// doublet); the scenario's reference and eta/rho are dropped, its
    /// atmosphere kept (`--scenario turbulence`: its turbulence and gust).
    /// The trace CSV is the log `imcpitch identify` reads.
    #[arg(long, value_name = "multisine|chirp|doublet")]
    excitation: Option<imcpitch::identify::ExcitationKind>,
    /// Its peak amplitude, normalised elevon.
    #[arg(long, default_value_t = 0.1)]
    excitation_amplitude: f64,
    /// Its band, rad/s, `LO,HI` (default: the vehicle model's band).
    #[arg(long, value_name = "LO,HI", value_delimiter = ',')]
    excitation_band: Option<Vec<f64>>,
    /// Its duration, s (default: six periods of the band's lower edge).
    #[arg(long)]
    excitation_duration: Option<f64>,
    /// Also write the log as PX4 ULog (`<stem>.ulg`) and/or ArduPilot
    /// DataFlash (`<stem>.bin`), in the messages `identify` reads by
    /// default (the altitude is above the terrain, which JSBSim puts at
    /// sea level).
    #[arg(
        long,
        value_name = "ulog,dataflash",
        value_delimiter = ',',
        requires = "excitation"
    )]
    excitation_log: Vec<LogFormat>,
}

/// A flight-log format `fly --excitation-log` writes beside the CSV.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogFormat {
    /// PX4 ULog (`.ulg`).
    Ulog,
    /// ArduPilot DataFlash (`.bin`).
    Dataflash,
}

impl LogFormat {
    /// The file's extension.
    fn extension(self) -> &'static str {
        match self {
            Self::Ulog => "ulg",
            Self::Dataflash => "bin",
        }
    }
}

/// Time the excitation starts, s.
const EXCITATION_START_S: f64 = 1.0;
/// Time flown after it, s.
const EXCITATION_TAIL_S: f64 = 2.0;

impl ExcitationArgs {
    /// The scenario with the manoeuvre, and its label; `None` without
    /// `--excitation`.
    fn scenario(
        &self,
        base: Scenario,
        base_label: &str,
        vehicle: &Vehicle,
    ) -> anyhow::Result<Option<(Scenario, String)>> {
        let Some(kind) = self.excitation else {
            return Ok(None);
        };
        let band = match &self.excitation_band {
            Some(b) => {
                let [lo, hi] = b[..] else {
                    anyhow::bail!("--excitation-band takes two values, LO,HI (rad/s); got {b:?}");
                };
                [lo, hi]
            }
            None => {
                let (lo, hi) = vehicle.model().band_rad_s();
                [lo, hi]
            }
        };
        let e = imcpitch::identify::Excitation {
            kind,
            amplitude_norm: self.excitation_amplitude,
            band_rad_s: band,
            start_s: EXCITATION_START_S,
            duration_s: self
                .excitation_duration
                .unwrap_or_else(|| imcpitch::identify::Excitation::default_duration_s(band)),
        };
        let stop = e.signal()?.stop_s();
        let label = if base.atmosphere.is_calm() {
            format!("excitation-{kind}")
        } else {
            format!("excitation-{kind}-{base_label}")
        };
        Ok(Some((
            Scenario {
                name: label.clone(),
                duration_s: stop + EXCITATION_TAIL_S,
                reference: imcpitch::flight::Reference::Hold,
                eta: None,
                rho: None,
                excitation: Some(e),
                ..base
            },
            label,
        )))
    }
}

/// Whether a scenario applies an eta or rho disturbance.
fn has_disturbances(s: &Scenario) -> bool {
    s.eta.is_some() || s.rho.is_some()
}

/// The sections of `runs.csv` a flight fills: `fly` flies the main flight
/// only (a campaign measures the margins).
const FLIGHT_SECTIONS: [Section; 3] = [Section::Run, Section::Parameters, Section::Outcome];

/// The flight as a `runs.csv` row: its parameters from the options and the
/// scenario flown, its outcome the campaign's ([`RunOutcome::of_flight`]),
/// margins not measured, so that `--require` judges it the way a campaign
/// judges a run and a replayed run compares column by column.
fn flight_row(
    scheme: Scheme,
    plant: PlantKind,
    o: &SetupOptions,
    s: &Scenario,
    f: &FlightResult,
) -> RunRecord {
    let turbulence = s.atmosphere.turbulence.as_ref();
    let params = RunParams {
        index: 0,
        seed: o.autopilot.seed,
        scheme,
        plant,
        speed_m_s: o.speed_m_s,
        delay_s: o.delay_s,
        eta_rad_s: s.eta.as_ref().map_or(0.0, |e| e.amplitude),
        rho_rad: s.rho.as_ref().map_or(0.0, |r| r.amplitude),
        turbulence_severity: turbulence.map_or(0.0, |t| f64::from(t.severity)),
        turbulence_w20_m_s: turbulence.map_or(0.0, |t| t.windspeed_20ft_m_s),
        gust_m_s: s.atmosphere.gust.as_ref().map_or(0.0, |g| -g.down_m_s),
        mass_pct: o.mass.mass_pct,
        iyy_pct: o.mass.iyy_pct,
        cg_pct: o.mass.cg_pct_mac,
        elevon_effectiveness_pct: (o.elevon_effectiveness - 1.0) * 100.0,
        noise_q_rad_s: o.autopilot.sensors.q_noise_std_rad_s,
        noise_theta_rad: o.autopilot.sensors.theta_noise_std_rad,
        rate_limit_per_s: o
            .autopilot
            .actuator
            .rate_limit_norm_per_s
            .unwrap_or(f64::INFINITY),
    };
    RunRecord::new(&params, RunOutcome::of_flight(f))
}

/// Checks that `req` bounds only columns `fly` writes.
fn check_flight_columns(req: &Requirements, file: &str) -> anyhow::Result<()> {
    let cells = imcpitch::campaign::run::columns::record_columns()
        .into_iter()
        .filter(|(name, _)| {
            column_index(name).is_some_and(|i| FLIGHT_SECTIONS.contains(&run_columns()[i].section))
        })
        .collect::<Vec<_>>();
    req.check_columns(&cells, "`imcpitch fly` (a campaign measures the margins)")
        .map_err(|(field, message)| CampaignError::Requirements {
            file: file.to_string(),
            message: format!("field `{field}`: {message}"),
        })?;
    Ok(())
}

/// Judges one flight against `req` (the campaign's rules, margins not
/// measured); a requirement on a column `fly` does not write is an error.
fn judge_flight(
    req: &Requirements,
    row: &RunRecord,
    file: &str,
) -> anyhow::Result<imcpitch::campaign::Verdict> {
    check_flight_columns(req, file)?;
    let judged = JudgedRow {
        cells: row.cells_in(&FLIGHT_SECTIONS),
        ..JudgedRow::of_record(row)
    };
    Ok(judge("fly", req, &[judged], false))
}

/// File stem of a flight.
pub fn stem(scheme: Scheme, plant: PlantKind, scenario: &str) -> String {
    format!(
        "{}_{}_{}",
        scheme.name().to_ascii_lowercase(),
        plant.id(),
        scenario
    )
}

/// `fmt_sig(v, sig)`, or `n/a` for NaN: a quantity the plant does not model.
fn sig_or_na(v: f64, sig: usize) -> String {
    if v.is_nan() {
        "n/a".into()
    } else {
        fmt_sig(v, sig)
    }
}

/// The metrics as a two-column Markdown table; `disturbed`: whether the
/// scenario applied disturbances (else their rejection and reading are
/// left out: they mean nothing there).
pub fn metrics_table(m: &FlightMetrics, disturbed: bool) -> MarkdownTable {
    let mut t = MarkdownTable::new(["metric", "value"]);
    let mut row = |name: &str, value: String| t.push_row([name.to_string(), value]);
    if let Some(t2) = &m.table2 {
        row("T_s (s)", fmt_sig(t2.ts_s, 4));
        row("undershoot peak (rad)", fmt_sig(t2.undershoot_rad, 3));
        row("overshoot peak (rad)", fmt_sig(t2.peak_rad, 4));
        row("T_zc (s)", fmt_sig(t2.tzc_s, 3));
        if disturbed {
            let rejects = if t2.rejects_disturbances { "Y" } else { "N" };
            row("disturbance rejection", rejects.to_string());
        }
        row("s.s. error (rad)", fmt_sig(t2.ss_error_rad, 3));
        row("final error (rad)", fmt_sig(t2.final_error_rad, 3));
    }
    if disturbed {
        row("disturbance reading", m.disturbance.to_string());
    }
    row("saturation time (s)", fmt_sig(m.saturation_time_s, 3));
    row(
        "unseen surface clip (norm)",
        fmt_sig(m.surface_overrun_norm, 3),
    );
    row("max |elevon - trim|", fmt_sig(m.max_abs_command_norm, 3));
    // A plant without airspeed or alpha (the linear model) reports NaN.
    row("min airspeed (m/s)", sig_or_na(m.min_airspeed_m_s, 4));
    row("max alpha (rad)", sig_or_na(m.max_alpha_rad, 3));
    let outcome = m.failure.as_ref().map_or("completed".to_string(), |f| {
        format!("FAILED: {f} at {:.3} s", m.failure_t_s)
    });
    row("outcome", outcome);
    t
}

/// Writes the flight's CSV, plot and JSON (and the logs asked for) as one
/// set: all new, or (on any failure) the previous ones left as they were.
fn write_flight(
    out: &Path,
    stem: &str,
    title: &str,
    f: &FlightResult,
    throttle: ThrottleLaw,
    logs: &[LogFormat],
) -> anyhow::Result<()> {
    let mut set = FileSet::new(out)?;
    f.trace.write_csv(&set.path(&format!("{stem}.csv")))?;
    if !logs.is_empty() {
        let log = imcpitch::experiment::identification::trace_log(&f.trace, title);
        for format in logs {
            let path = set.path(&format!("{stem}.{}", format.extension()));
            match format {
                LogFormat::Ulog => imcpitch::identify::write_ulog(&path, &log)?,
                LogFormat::Dataflash => imcpitch::identify::write_dataflash(&path, &log)?,
            }
        }
    }
    stacked_time_plot(
        set.path(&format!("{stem}.svg")),
        &trace_plot(&f.trace, title),
    )?;
    #[derive(serde::Serialize)]
    struct Json<'a> {
        scheme_plant_scenario: &'a str,
        /// How eta and rho acted (also in `metrics.disturbance`).
        disturbance: DisturbanceReading,
        /// The JSBSim plants' throttle law.
        throttle: ThrottleLaw,
        trim: Option<imcpitch::flight::PlantTrim>,
        metrics: &'a FlightMetrics,
    }
    write_json_atomic(
        set.path(&format!("{stem}.json")),
        &Json {
            scheme_plant_scenario: stem,
            disturbance: f.trace.disturbance,
            throttle,
            trim: f.trace.trim,
            metrics: &f.metrics,
        },
    )?;
    set.commit()?;
    Ok(())
}

/// Runs `imcpitch fly`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let require = args.verdict.read()?;
    anyhow::ensure!(
        !args.verdict.no_fail || require.is_some(),
        "--no-fail cannot apply without --require FILE: a flight alone has no verdict to pass \
         or fail (its exit status is 1 when it fails)"
    );
    let require_file = args
        .verdict
        .require
        .as_ref()
        .map_or(String::new(), |p| p.display().to_string());
    if let Some((_, req)) = &require {
        check_flight_columns(req, &require_file)?;
    }
    if let (Some(dir), Some(n)) = (&args.from, args.run) {
        return replay(
            &args,
            dir,
            n,
            require.as_ref().map(|(_, r)| r),
            &require_file,
        );
    }
    args.flight.check_applicable()?;
    let vehicle = args.flight.vehicle.load()?;
    let plant = args.plant.unwrap_or(if vehicle.aircraft().is_some() {
        PlantKind::Aircraft
    } else {
        PlantKind::Identified
    });
    if let Some(why) = plant.refuses(&vehicle) {
        anyhow::bail!("--plant {plant} cannot apply: {why}");
    }
    anyhow::ensure!(
        args.flight.aircraft.aircraft.is_none() || (plant.hypothesis().is_some() && !plant.is_existing()),
        "--aircraft DIR cannot apply to the plant {plant}: it is the matched wing's folder (plants identified, physical and their linearisations)"
    );
    anyhow::ensure!(
        plant != PlantKind::Linear || args.flight.speed.is_none(),
        "--speed cannot apply to the linear plant: its model is the vehicle's, identified at one speed (fly a JSBSim plant to change the speed)"
    );
    let scheme = args.scheme;
    let label = args.flight.scenario_label();
    let (vehicle, aircraft) = args.flight.vehicle_and_aircraft_of(vehicle, &[plant])?;
    let (scenario, label) =
        match args
            .excitation
            .scenario(args.flight.scenario()?, &label, &vehicle)?
        {
            Some((s, l)) => (s, l),
            None => (args.flight.scenario()?, label),
        };
    let identifying = scenario.excitation.is_some();
    let mut options = args.flight.options(&vehicle);
    options.flight.loop_break = LoopBreak {
        gain: args.gain,
        extra_delay_s: args.extra_delay,
        ..LoopBreak::default()
    };
    let setup = FlightSetup {
        vehicle: &vehicle,
        aircraft: aircraft.as_ref(),
        scheme,
        plant,
        scenario,
        options,
    };
    let t0 = std::time::Instant::now();
    let f = run_flight(&setup).with_context(|| {
        format!(
            "flying {} on the {plant} plant of vehicle {}",
            scheme.name(),
            vehicle.name()
        )
    })?;
    let wall_s = t0.elapsed().as_secs_f64();
    let stem = stem(scheme, plant, &label);
    let o = &setup.options;
    let on = if vehicle.is_paper() {
        String::new()
    } else {
        format!(" (vehicle {})", vehicle.name())
    };
    let disturbed = has_disturbances(&setup.scenario);
    let reading = if disturbed {
        format!(" ({} disturbances)", args.flight.disturbance)
    } else {
        String::new()
    };
    let title = format!(
        "{} on {plant} plant{on}, scenario {label}{reading}, {} m/s, delay {} s",
        scheme.name(),
        o.speed_m_s,
        o.delay_s
    );
    let row = flight_row(scheme, plant, o, &setup.scenario, &f);
    if identifying {
        // A linear plant logs no airspeed: the vehicle's speed stands in.
        let speed = if plant.is_jsbsim() {
            String::new()
        } else {
            format!(" --speed {}", o.speed_m_s)
        };
        let logged = if plant.is_jsbsim() {
            " --airspeed airspeed_m_s --altitude altitude_agl_m".to_string()
        } else {
            speed.clone()
        };
        outln!(
            "identify it with: imcpitch identify --log {}/{stem}.csv --time t_s --input \
             elevon_plant_norm --output q_meas_rad_s{logged} --pitch theta_meas_rad --out \
             vehicle.toml",
            args.out.display()
        );
        for format in &args.excitation.excitation_log {
            outln!(
                "or with: imcpitch identify --log {}/{stem}.{}{speed} --out vehicle.toml",
                args.out.display(),
                format.extension()
            );
        }
    }
    report_flight(
        &args,
        &stem,
        &title,
        &f,
        disturbed,
        &row,
        require.as_ref().map(|(_, r)| r),
        &require_file,
        wall_s,
        args.flight.throttle,
    )
}

/// Writes and prints a flight, judges it when requirements are given, and
/// returns the exit status.
#[allow(clippy::too_many_arguments)]
fn report_flight(
    args: &Args,
    stem: &str,
    title: &str,
    f: &FlightResult,
    disturbed: bool,
    row: &RunRecord,
    require: Option<&Requirements>,
    require_file: &str,
    wall_s: f64,
    throttle: ThrottleLaw,
) -> anyhow::Result<ExitCode> {
    let logs = &args.excitation.excitation_log;
    write_flight(&args.out, stem, title, f, throttle, logs)?;
    outln!("{title}");
    if let Some(t) = f.trace.trim {
        outln!(
            "trim: elevon {}, theta {} rad, alpha {} rad, throttle {}",
            sig_or_na(t.elevon_norm, 4),
            sig_or_na(t.theta_rad, 4),
            sig_or_na(t.alpha_rad, 4),
            sig_or_na(t.throttle_norm, 3)
        );
    }
    out!("{}", metrics_table(&f.metrics, disturbed).render());
    let extra: String = logs.iter().map(|l| format!(",{}", l.extension())).collect();
    outln!(
        "wrote {}/{stem}.{{csv,svg,json{extra}}}",
        args.out.display()
    );
    if let Some(req) = require {
        let verdict = judge_flight(req, row, require_file)?;
        write_json_atomic(args.out.join(format!("{stem}.verdict.json")), &verdict)?;
        let times = std::collections::BTreeMap::from([(0u64, wall_s)]);
        write_atomic(
            args.out.join(format!("{stem}.junit.xml")),
            verdict.render_junit_timed(&times).as_bytes(),
        )?;
        outln!(
            "wrote {0}/{stem}.verdict.json, {0}/{stem}.junit.xml",
            args.out.display()
        );
        return Ok(args.verdict.report(&verdict, None));
    }
    Ok(if f.metrics.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `fly --from DIR --run N`: run `n` of the campaign in `dir`, flown as the
/// campaign flew its main flight, checked against its row.
fn replay(
    args: &Args,
    dir: &Path,
    n: u64,
    require: Option<&Requirements>,
    require_file: &str,
) -> anyhow::Result<ExitCode> {
    use imcpitch::campaign::exec::{FINAL_CSV, SPEC_COPY};
    use imcpitch::campaign::{expand, CampaignSpec, FlightEvaluator, Manifest, RunEvaluator};
    let manifest = Manifest::read(dir)?.with_context(|| {
        format!(
            "{}: no manifest.json (not a campaign output folder)",
            dir.display()
        )
    })?;
    anyhow::ensure!(
        manifest.evaluator == "flight",
        "{}: its runs were computed by the evaluator {}, not flown: nothing to replay",
        dir.display(),
        manifest.evaluator
    );
    let copy = dir.join(SPEC_COPY);
    let text = imcpitch::report::read_text(&copy)
        .with_context(|| format!("cannot read the spec copy {}", copy.display()))?;
    // The spec file the campaign was run from resolves its vehicle and
    // aircraft paths as the campaign did.
    let file = manifest
        .spec_file
        .clone()
        .unwrap_or_else(|| copy.display().to_string());
    let mut spec = CampaignSpec::from_toml(&text, &file)?;
    spec.load_vehicle(&file)?;
    let p = expand(&spec)
        .into_iter()
        .find(|p| p.index == n)
        .with_context(|| {
            format!(
                "campaign {} has no run {n} ({} runs)",
                spec.name,
                spec.total_runs()
            )
        })?;
    let ev = FlightEvaluator::new(&spec, &file)?;
    let now = ev.provenance().map_err(|f| anyhow::anyhow!("{f}"))?;
    if let Some(d) = manifest.provenance.difference(&now) {
        anyhow::bail!(
            "{} was flown with other inputs than this program and these files give now ({d}): the replay would not be the campaign's run",
            dir.display()
        );
    }
    let setup = ev.main_flight_setup(&p);
    let t0 = std::time::Instant::now();
    let f = run_flight(&setup)
        .with_context(|| format!("replaying run {n} of campaign {}", spec.name))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let plant = setup.plant;
    let stem = format!("{}_run-{n}", spec.name);
    let title = format!(
        "campaign {} run {n}: {} on {plant} plant, scenario {}, {} m/s, delay {} s",
        spec.name,
        setup.scheme.name(),
        setup.scenario.name,
        setup.options.speed_m_s,
        setup.options.delay_s
    );
    let disturbed = has_disturbances(&setup.scenario);
    let row = flight_row(setup.scheme, plant, &setup.options, &setup.scenario, &f);
    // The row of runs.csv, where the campaign finished: the replay's
    // metrics must be its to the bit.
    let csv = dir.join(FINAL_CSV);
    if csv.exists() {
        let differs = compare_with_row(&csv, n, &row)?;
        match differs.as_slice() {
            [] => outln!(
                "run {n} replayed: its metrics equal its row of {} to the bit",
                csv.display()
            ),
            d => anyhow::bail!(
                "run {n} replayed, but its metrics differ from its row of {}: {}",
                csv.display(),
                d.join("; ")
            ),
        }
    }
    report_flight(
        args,
        &stem,
        &title,
        &f,
        disturbed,
        &row,
        require,
        require_file,
        wall_s,
        spec.flight.throttle,
    )
}

/// The metrics of `f` that differ from run `n`'s row of `csv` (to the bit,
/// NaN equal to NaN), as `column: flown X, recorded Y`.
fn compare_with_row(csv: &Path, n: u64, flown: &RunRecord) -> anyhow::Result<Vec<String>> {
    let bytes = imcpitch::report::read_limited(csv, 1 << 33)?;
    let mut rdr = csv::Reader::from_reader(bytes.as_slice());
    let row: RunRecord = rdr
        .deserialize()
        .filter_map(Result::ok)
        .find(|r: &RunRecord| r.index == n)
        .with_context(|| format!("{} has no row of run {n}", csv.display()))?;
    let mut out = Vec::new();
    let outcome = [Section::Outcome];
    for ((name, flown), (_, recorded)) in flown
        .cells_in(&outcome)
        .into_iter()
        .zip(row.cells_in(&outcome))
    {
        let same = match (&flown, &recorded) {
            (Cell::Number(a), Cell::Number(b)) => {
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
            }
            (a, b) => a == b,
        };
        if !same {
            out.push(format!(
                "{name}: flown {}, recorded {}",
                shown(&flown),
                shown(&recorded)
            ));
        }
    }
    Ok(out)
}

/// A cell as the replay's comparison prints it (numbers to the bit).
fn shown(c: &Cell) -> String {
    match c {
        Cell::Number(v) => format!("{v:e}"),
        Cell::Bool(b) => b.to_string(),
        Cell::Text(t) => format!("{t:?}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use imcpitch::campaign::run::columns::Cell;

    fn row(completed: bool) -> RunRecord {
        let args = FlightArgs {
            vehicle: VehicleArgs::default(),
            aircraft: AircraftArgs::default(),
            speed: None,
            delay: None,
            scenario: ScenarioKind::Small,
            rate_hz: Some(200.0),
            plant_rate_hz: Some(1000.0),
            prewarp: None,
            disturbance: DisturbanceReading::Sensor,
            throttle: ThrottleLaw::AirspeedHold,
            speed_kp: None,
            speed_ki: None,
            rate_limit: None,
            q_noise: 0.0,
            theta_noise: 0.0,
            seed: 0,
        };
        let o = args.options(&Vehicle::paper().unwrap());
        let mut axes = [0.0; imcpitch::campaign::axes::N_AXES];
        axes[..2].copy_from_slice(&[o.speed_m_s, o.delay_s]);
        let params = RunParams::new(
            0,
            o.autopilot.seed,
            Scheme::ImcI,
            PlantKind::Identified,
            &axes,
        );
        let outcome = RunOutcome {
            failure: (!completed).then(|| {
                imcpitch::campaign::run::RunFailure::new(
                    imcpitch::campaign::run::FailureKind::Stall,
                    "stall",
                )
            }),
            saturation_time_s: 0.5,
            min_airspeed_m_s: 17.0,
            max_alpha_rad: 0.05,
            ..RunOutcome::default()
        };
        RunRecord::new(&params, outcome)
    }

    /// `fly` judges the run table's identity, parameter and outcome
    /// columns, and only those: a margin or probe column is refused.
    #[test]
    fn fly_judges_the_flight_sections_of_the_run_table() {
        let r = row(true);
        let cells = r.cells_in(&FLIGHT_SECTIONS);
        let names: Vec<&str> = cells.iter().map(|(n, _)| *n).collect();
        assert_eq!(names[..4], ["index", "seed", "scheme", "plant"]);
        assert!(names.contains(&"speed_m_s") && names.contains(&"failure_kind"));
        assert!(names.contains(&"max_alpha_rad"));
        assert!(!names
            .iter()
            .any(|n| n.starts_with("nl_") || *n == "plant_steps"));
        assert!(matches!(&cells[2].1, Cell::Text(s) if s == "imc-i"));
        for name in ["nl_dm_s", "ls_gm_up_db", "margins_status"] {
            let req = Requirements::from_file_toml(
                &format!("[requirements]\n{name} = {{ min = 0.0 }}\n"),
                "r.toml",
            );
            let Ok(req) = req else { continue };
            let e = judge_flight(&req, &r, "r.toml").unwrap_err().to_string();
            assert!(e.contains(name) && e.contains("not measured by"), "{e}");
        }
    }

    #[test]
    fn fly_verdict_follows_the_campaign_rules() {
        let req = Requirements::from_file_toml(
            "[requirements]\nsaturation_time_s = { max = 1.0 }\nfailure_rate = { max = 0.0 }\n",
            "r.toml",
        )
        .unwrap();
        assert!(judge_flight(&req, &row(true), "r.toml").unwrap().pass);
        let v = judge_flight(&req, &row(false), "r.toml").unwrap();
        assert!(!v.pass, "a failed flight fails its requirements");
        assert_eq!(v.n_requirements_failing, 2);
        let margins =
            Requirements::from_file_toml("[requirements]\npreset = \"mil-f-9490d\"\n", "r.toml")
                .unwrap();
        let e = judge_flight(&margins, &row(true), "r.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("r.toml")
                && e.contains("requirements.nl_gm_up_db")
                && e.contains("not measured by"),
            "{e}"
        );
    }
}
