//! `imcpitch fly`: one scheme on the linear or the JSBSim plant; writes the
//! trace CSV, a stacked plot and the Table 2 metrics.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use imcpitch::autopilot::{
    ActuatorConfig, Autopilot, AutopilotConfig, Discretisation, SensorConfig,
};
use imcpitch::campaign::spec::ThrottleName;
use imcpitch::design::models::identified_qd;
use imcpitch::design::{design_scheme, DesignParameters, Scheme};
use imcpitch::flight::{
    build_plant, flight_metrics, fly_with, trace_plot, DisturbanceReading, FlightMetrics,
    FlightOptions, JsbsimConfig, LoopBreak, PlantKind, Scenario, ScenarioKind, ThrottleMode, Trace,
};
use imcpitch::report::{fmt_sig, stacked_time_plot, write_json_atomic, MarkdownTable};

/// Options shared by `fly` and `compare`: the plant set-up and the autopilot.
#[derive(clap::Args, Debug, Clone)]
pub struct FlightArgs {
    /// Trim true airspeed, m/s (JSBSim plants).
    #[arg(long, default_value_t = imcpitch::aircraft::NOMINAL_SPEED_M_S, allow_negative_numbers = true)]
    pub speed: f64,
    /// Transport delay of the command path, s.
    #[arg(long, default_value_t = imcpitch::design::models::QD_DELAY_S, allow_negative_numbers = true)]
    pub delay: f64,
    /// Scenario: paper, paper-step, small, doublet, turbulence.
    #[arg(long, default_value = "paper")]
    pub scenario: String,
    /// How the scenario's eta and rho act: `sensor` (the paper's reading:
    /// added to the measured q and theta) or `input` (their input
    /// equivalents, moments the airframe feels: eta / Q_d(0) as a step and
    /// a pulse of area rho / Q_d(0) at the plant input).
    #[arg(long, value_name = "sensor|input", default_value = "sensor")]
    pub disturbance: DisturbanceReading,
    /// Autopilot rate, Hz.
    #[arg(long, default_value_t = imcpitch::autopilot::DEFAULT_RATE_HZ)]
    pub rate_hz: f64,
    /// Plant (JSBSim) integration rate, Hz; the linear plant uses the same.
    #[arg(long, default_value_t = imcpitch::aircraft::DEFAULT_RATE_HZ)]
    pub plant_rate_hz: f64,
    /// Tustin pre-warp frequency of the controller blocks, rad/s.
    #[arg(long)]
    pub prewarp: Option<f64>,
    /// Throttle law of the JSBSim plants, as a campaign spec's `throttle`:
    /// `airspeed-hold` (PI airspeed hold, the default: the paper's 30 deg
    /// step is a climb the trim throttle cannot sustain) or `hold-trim`
    /// (throttle held at its trim value).
    #[arg(
        long,
        value_name = "hold-trim|airspeed-hold",
        default_value = "airspeed-hold"
    )]
    pub throttle: ThrottleName,
    /// Airspeed-hold proportional gain, throttle per m/s.
    #[arg(long)]
    pub speed_kp: Option<f64>,
    /// Airspeed-hold integral gain, throttle per m.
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
    /// The autopilot configuration.
    pub fn autopilot(&self) -> AutopilotConfig {
        AutopilotConfig {
            rate_hz: self.rate_hz,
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

    /// The plant configuration.
    pub fn plant(&self) -> JsbsimConfig {
        JsbsimConfig {
            speed_m_s: self.speed,
            delay_s: self.delay,
            rate_hz: self.plant_rate_hz,
            throttle: match ThrottleMode::airspeed_hold() {
                ThrottleMode::AirspeedHold {
                    kp_per_m_s,
                    ki_per_m,
                } if self.throttle == ThrottleName::AirspeedHold => ThrottleMode::AirspeedHold {
                    kp_per_m_s: self.speed_kp.unwrap_or(kp_per_m_s),
                    ki_per_m: self.speed_ki.unwrap_or(ki_per_m),
                },
                _ => ThrottleMode::HoldTrim,
            },
            seed: self.seed,
            ..JsbsimConfig::default()
        }
    }

    /// The scenario kind.
    pub fn scenario_kind(&self) -> anyhow::Result<ScenarioKind> {
        Ok(self.scenario.parse()?)
    }

    /// The scenario flown: the kind's, with the disturbance reading.
    pub fn scenario(&self) -> anyhow::Result<Scenario> {
        Ok(Scenario {
            disturbance: self.disturbance,
            ..self.scenario_kind()?.scenario()
        })
    }

    /// The scenario's name in file stems and titles: the kind's, with
    /// `-input` under the input reading.
    pub fn scenario_label(&self) -> anyhow::Result<String> {
        let kind = self.scenario_kind()?;
        Ok(match self.disturbance {
            DisturbanceReading::Sensor => kind.name().to_string(),
            DisturbanceReading::Input => format!("{}-input", kind.name()),
        })
    }
}

/// Arguments of `imcpitch fly`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scheme: imc-s, imc-i, ls-i, pfcd.
    #[arg(long, default_value = "imc-i")]
    scheme: String,
    /// Plant: linear, identified, physical.
    #[arg(long, default_value = "identified")]
    plant: String,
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
}

/// One flown scheme on one plant, with its metrics.
pub struct Flown {
    /// The trace.
    pub trace: Trace,
    /// Its metrics.
    pub metrics: FlightMetrics,
}

/// Designs `scheme`, builds `plant`, flies the scenario.
pub fn fly_one(
    scheme: Scheme,
    plant: PlantKind,
    args: &FlightArgs,
    loop_break: LoopBreak,
) -> anyhow::Result<Flown> {
    let qd = identified_qd()?;
    let design = design_scheme(scheme, &qd, &DesignParameters::default())
        .with_context(|| format!("designing {scheme}"))?;
    let mut ap = Autopilot::new(&design, &args.autopilot())?;
    let mut p = build_plant(plant, &args.plant())
        .with_context(|| format!("setting up the {plant} plant"))?;
    let scenario = args.scenario()?;
    let opts = FlightOptions {
        loop_break,
        ..FlightOptions::default()
    };
    let trace = fly_with(&mut *p, &mut ap, &scenario, &opts)
        .with_context(|| format!("flying {scheme} on the {plant} plant"))?;
    let metrics = flight_metrics(&trace, &scenario)?;
    Ok(Flown { trace, metrics })
}

/// File stem of a flight.
pub fn stem(scheme: Scheme, plant: PlantKind, scenario: &str) -> String {
    format!(
        "{}_{}_{}",
        scheme.name().to_ascii_lowercase(),
        plant.name(),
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

/// The metrics as a two-column Markdown table.
pub fn metrics_table(m: &FlightMetrics) -> MarkdownTable {
    let mut t = MarkdownTable::new(["metric", "value"]);
    let mut row = |name: &str, value: String| t.push_row([name.to_string(), value]);
    if let Some(t2) = &m.table2 {
        row("T_s (s)", fmt_sig(t2.ts_s, 4));
        row("undershoot peak (rad)", fmt_sig(t2.undershoot_rad, 3));
        row("overshoot peak (rad)", fmt_sig(t2.peak_rad, 4));
        row("T_zc (s)", fmt_sig(t2.tzc_s, 3));
        let rejects = if t2.rejects_disturbances { "Y" } else { "N" };
        row("disturbance rejection", rejects.to_string());
        row("s.s. error (rad)", fmt_sig(t2.ss_error_rad, 3));
        row("final error (rad)", fmt_sig(t2.final_error_rad, 3));
    }
    row("disturbance reading", m.disturbance.to_string());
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

fn write_flight(
    out: &Path,
    stem: &str,
    title: &str,
    f: &Flown,
    throttle: ThrottleName,
) -> anyhow::Result<()> {
    f.trace.write_csv(&out.join(format!("{stem}.csv")))?;
    stacked_time_plot(
        out.join(format!("{stem}.svg")),
        &trace_plot(&f.trace, title),
    )?;
    #[derive(serde::Serialize)]
    struct Json<'a> {
        scheme_plant_scenario: &'a str,
        /// How eta and rho acted (also in `metrics.disturbance`).
        disturbance: DisturbanceReading,
        /// The JSBSim plants' throttle law.
        throttle: ThrottleName,
        trim: Option<imcpitch::flight::PlantTrim>,
        metrics: &'a FlightMetrics,
    }
    write_json_atomic(
        out.join(format!("{stem}.json")),
        &Json {
            scheme_plant_scenario: stem,
            disturbance: f.trace.disturbance,
            throttle,
            trim: f.trace.trim,
            metrics: &f.metrics,
        },
    )?;
    Ok(())
}

/// Runs `imcpitch fly`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let scheme: Scheme = args.scheme.parse()?;
    let plant: PlantKind = args.plant.parse()?;
    let label = args.flight.scenario_label()?;
    let brk = LoopBreak {
        gain: args.gain,
        extra_delay_s: args.extra_delay,
        ..LoopBreak::default()
    };
    let f = fly_one(scheme, plant, &args.flight, brk)?;
    let stem = stem(scheme, plant, &label);
    let title = format!(
        "{scheme} on {plant} plant, scenario {label} ({} disturbances), {} m/s, delay {} s",
        args.flight.disturbance, args.flight.speed, args.flight.delay
    );
    write_flight(&args.out, &stem, &title, &f, args.flight.throttle)?;
    println!("{title}");
    if let Some(t) = f.trace.trim {
        println!(
            "trim: elevon {}, theta {} rad, alpha {} rad, throttle {}",
            sig_or_na(t.elevon_norm, 4),
            sig_or_na(t.theta_rad, 4),
            sig_or_na(t.alpha_rad, 4),
            sig_or_na(t.throttle_norm, 3)
        );
    }
    print!("{}", metrics_table(&f.metrics).render());
    println!("wrote {}/{stem}.{{csv,svg,json}}", args.out.display());
    Ok(if f.metrics.completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
