//! `imcpitch compare`: every scheme on the linear model and on JSBSim (both
//! plant hypotheses), same scenario and autopilot; Table 2 metrics side by
//! side with the differences (nonlinear - linear), and overlay plots.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::campaign::spec::ThrottleName;
use imcpitch::design::Scheme;
use imcpitch::flight::{overlay_plot, DisturbanceReading, FlightMetrics, LoopBreak, PlantKind};
use imcpitch::report::{fmt_sig, stacked_time_plot, write_atomic, write_csv_atomic, MarkdownTable};

use super::campaign::ProgressArgs;
use super::fly::{fly_one, FlightArgs, Flown};
use imcpitch::report::Progress;

/// Arguments of `imcpitch compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    flight: FlightArgs,
    /// Run only the case given by --scenario / --throttle instead of
    /// the two standard cases (paper with airspeed hold; small step at
    /// trim throttle with the JSBSim linearisations).
    #[arg(long)]
    single: bool,
    /// Results folder: writes `linear-vs-nonlinear.{csv,md}` and
    /// `figures/compare-<scheme>.svg` there.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    progress: ProgressArgs,
}

/// One CSV row.
#[derive(serde::Serialize)]
struct Row {
    /// Which comparison case.
    case: &'static str,
    scheme: &'static str,
    plant: &'static str,
    /// "value", "delta-vs-qd" or "delta-vs-linearised" (nonlinear minus
    /// the reference).
    kind: &'static str,
    /// How eta and rho acted: "sensor" or "input".
    disturbance: &'static str,
    ts_s: f64,
    undershoot_rad: f64,
    peak_rad: f64,
    tzc_s: f64,
    rejects_disturbances: Option<bool>,
    ss_error_rad: f64,
    final_error_rad: f64,
    saturation_time_s: f64,
    max_abs_command_norm: f64,
    min_airspeed_m_s: f64,
    max_alpha_rad: f64,
    failure: String,
}

impl Row {
    fn value(scheme: Scheme, plant: PlantKind, m: &FlightMetrics) -> Self {
        let t = m.table2;
        let g =
            |f: fn(&imcpitch::design::linear::Table2Metrics) -> f64| t.as_ref().map_or(f64::NAN, f);
        Row {
            case: "",
            scheme: scheme.name(),
            plant: plant.name(),
            kind: "value",
            disturbance: m.disturbance.id(),
            ts_s: g(|t| t.ts_s),
            undershoot_rad: g(|t| t.undershoot_rad),
            peak_rad: g(|t| t.peak_rad),
            tzc_s: g(|t| t.tzc_s),
            rejects_disturbances: t.map(|t| t.rejects_disturbances),
            ss_error_rad: g(|t| t.ss_error_rad),
            final_error_rad: g(|t| t.final_error_rad),
            saturation_time_s: m.saturation_time_s,
            max_abs_command_norm: m.max_abs_command_norm,
            min_airspeed_m_s: m.min_airspeed_m_s,
            max_alpha_rad: m.max_alpha_rad,
            failure: m
                .failure
                .clone()
                .map_or(String::new(), |f| format!("{f} at {:.3} s", m.failure_t_s)),
        }
    }

    fn delta(a: &Row, lin: &Row) -> Self {
        Row {
            case: a.case,
            scheme: a.scheme,
            plant: a.plant,
            kind: "delta",
            disturbance: a.disturbance,
            ts_s: a.ts_s - lin.ts_s,
            undershoot_rad: a.undershoot_rad - lin.undershoot_rad,
            peak_rad: a.peak_rad - lin.peak_rad,
            tzc_s: a.tzc_s - lin.tzc_s,
            rejects_disturbances: match (a.rejects_disturbances, lin.rejects_disturbances) {
                (Some(x), Some(y)) => Some(x == y),
                _ => None,
            },
            ss_error_rad: a.ss_error_rad - lin.ss_error_rad,
            final_error_rad: a.final_error_rad - lin.final_error_rad,
            saturation_time_s: a.saturation_time_s - lin.saturation_time_s,
            max_abs_command_norm: a.max_abs_command_norm - lin.max_abs_command_norm,
            min_airspeed_m_s: f64::NAN,
            max_alpha_rad: f64::NAN,
            failure: a.failure.clone(),
        }
    }
}

fn yn(b: Option<bool>) -> String {
    b.map_or("-".into(), |b| if b { "Y" } else { "N" }.into())
}

/// One comparison: a name, the flight set-up and the plants, `Q_d` first;
/// each JSBSim plant is compared with `Q_d` and, when its linearisation is
/// in the list right before it, with that too.
struct Case {
    name: &'static str,
    what: String,
    flight: FlightArgs,
    plants: Vec<PlantKind>,
}

/// The two standard cases: the paper's scenario (airspeed held, which the
/// 30 deg climb needs; the linearisations are left out, they hold the
/// throttle), and the small step with the throttle at trim against the
/// JSBSim linearisations too.
fn standard_cases(base: &FlightArgs) -> Vec<Case> {
    let paper = FlightArgs {
        scenario: "paper".into(),
        throttle: ThrottleName::AirspeedHold,
        ..base.clone()
    };
    let paper_input = FlightArgs {
        disturbance: DisturbanceReading::Input,
        ..paper.clone()
    };
    let small = FlightArgs {
        scenario: "small".into(),
        throttle: ThrottleName::HoldTrim,
        ..base.clone()
    };
    vec![
        Case {
            name: "paper",
            what: "the paper's scenario (pi/6 step, eta at 3.5 s, rho at 4.5 s) in the paper's sensor reading \
                   (eta added to the measured q and, integrated, to the measured theta, rho to the measured theta; \
                   on JSBSim the aircraft itself pitches away), airspeed held by the throttle PI"
                .into(),
            flight: paper,
            plants: vec![PlantKind::Linear, PlantKind::Identified, PlantKind::Physical],
        },
        Case {
            name: "paper-input",
            what: "the paper's scenario with eta and rho read as input-equivalent moments the airframe feels \
                   (a step of eta/Q_d(0) at 3.5 s and a 0.2 s pulse of area rho/Q_d(0) at 4.5 s at the plant input; \
                   the measurements are not modified), airspeed held by the throttle PI"
                .into(),
            flight: paper_input,
            plants: vec![PlantKind::Linear, PlantKind::Identified, PlantKind::Physical],
        },
        Case {
            name: "small",
            what: "0.05 rad step, throttle at trim (the linearisations hold it too)".into(),
            flight: small,
            plants: vec![
                PlantKind::Linear,
                PlantKind::LinearisedIdentified,
                PlantKind::Identified,
                PlantKind::LinearisedPhysical,
                PlantKind::Physical,
            ],
        },
    ]
}

fn label(p: PlantKind) -> &'static str {
    match p {
        PlantKind::Linear => "linear Q_d",
        PlantKind::Identified => "JSBSim identified",
        PlantKind::Physical => "JSBSim physical",
        PlantKind::LinearisedIdentified => "linearised identified",
        PlantKind::LinearisedPhysical => "linearised physical",
    }
}

/// Runs `imcpitch compare`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let cases = if args.single {
        let hold = args.flight.throttle == ThrottleName::AirspeedHold;
        let mut plants = vec![PlantKind::Linear];
        for (lin, nl) in [
            (PlantKind::LinearisedIdentified, PlantKind::Identified),
            (PlantKind::LinearisedPhysical, PlantKind::Physical),
        ] {
            if !hold {
                plants.push(lin);
            }
            plants.push(nl);
        }
        vec![Case {
            name: "single",
            what: format!(
                "scenario {}, throttle {} ({})",
                args.flight.scenario,
                args.flight.throttle,
                if hold {
                    "airspeed held by the throttle PI"
                } else {
                    "throttle at trim"
                }
            ),
            flight: args.flight.clone(),
            plants,
        }]
    } else {
        standard_cases(&args.flight)
    };
    let fig_dir = args.out.join("figures");
    let flights: usize = cases
        .iter()
        .map(|c| Scheme::ALL.len() * c.plants.len())
        .sum();
    let progress = Progress::start(
        "compare",
        "flights",
        flights as u64,
        0,
        args.progress.mode()?,
    );
    let mut failures = 0;
    let mut md = String::from(
        "# Linear vs nonlinear: the same autopilot on `Q_d`, on JSBSim's linearisation and on JSBSim\n\n",
    );
    let fa = &args.flight;
    md.push_str(&format!(
        "Generated by `imcpitch compare --speed {v} --delay {tau}{single}`.\n\n\
         Every scheme's discrete autopilot ({rate} Hz, Tustin blocks, elevon limited to +-1 about trim) \
         flies each plant with the same command delay {tau} s and plant step 1/{prate} s: `linear` is \
         `Q_d` of eq. (1) (delay exact); `identified` / `physical` are the JSBSim flying wing under the two \
         plant hypotheses, trimmed at {v} m/s; `linearised-*` are JSBSim's own linearisation of that \
         aircraft at the same trim (full longitudinal model: short period and phugoid, throttle fixed; \
         the physical lag included). Table 2's metrics are computed by the design module's \
         `table2_metrics` on the pitch-angle output `theta + int eta + rho` (relative to trim), exactly \
         as for the linear Table 2; `-` is undefined (e.g. `T_s` when the response is outside the 2 % \
         band at the end of the tracking window, 3.5 s for the paper's scenario, 6 s for the small \
         step). Differences are nonlinear minus reference: minus `Q_d` (everything the identified model \
         leaves out) and minus the aircraft's own linearisation (the nonlinearity alone).\n\n",
        v = fa.speed,
        tau = fa.delay,
        single = if args.single { format!(" --single --scenario {} --throttle {} --disturbance {}", fa.scenario, fa.throttle, fa.disturbance) } else { String::new() },
        rate = fa.rate_hz,
        prate = fa.plant_rate_hz,
    ));
    let mut csv_rows: Vec<Row> = Vec::new();
    for case in &cases {
        let mut rows: Vec<Row> = Vec::new();
        let mut deltas: Vec<(Row, &'static str)> = Vec::new();
        for scheme in Scheme::ALL {
            let mut flown: Vec<(PlantKind, Flown)> = Vec::new();
            for &plant in &case.plants {
                progress.message(format!("case {}: {scheme} on the {plant} plant", case.name));
                let f = fly_one(scheme, plant, &case.flight, LoopBreak::default())?;
                if !f.metrics.completed {
                    failures += 1;
                }
                progress.inc(!f.metrics.completed);
                flown.push((plant, f));
            }
            let vals: Vec<Row> = flown
                .iter()
                .map(|(p, f)| Row {
                    case: case.name,
                    ..Row::value(scheme, *p, &f.metrics)
                })
                .collect();
            for (i, (plant, _)) in flown.iter().enumerate() {
                if plant.is_jsbsim() {
                    deltas.push((
                        Row {
                            kind: "delta-vs-qd",
                            ..Row::delta(&vals[i], &vals[0])
                        },
                        "Q_d",
                    ));
                    if i > 0 && !flown[i - 1].0.is_jsbsim() && flown[i - 1].0 != PlantKind::Linear {
                        deltas.push((
                            Row {
                                kind: "delta-vs-linearised",
                                ..Row::delta(&vals[i], &vals[i - 1])
                            },
                            "its linearisation",
                        ));
                    }
                }
            }
            let pairs: Vec<(&str, &imcpitch::flight::Trace)> =
                flown.iter().map(|(p, f)| (label(*p), &f.trace)).collect();
            let title = format!(
                "{scheme}, case {}: linear vs JSBSim, {} m/s, delay {} s",
                case.name, fa.speed, fa.delay
            );
            stacked_time_plot(
                fig_dir.join(format!(
                    "compare-{}-{}.svg",
                    case.name,
                    scheme.name().to_ascii_lowercase()
                )),
                &overlay_plot(&title, &pairs),
            )?;
            rows.extend(vals);
        }
        let mut t = MarkdownTable::new([
            "scheme",
            "plant",
            "disturbance",
            "T_s (s)",
            "undershoot (rad)",
            "peak (rad)",
            "T_zc (s)",
            "rejects",
            "s.s. err (rad)",
            "final err (rad)",
            "sat (s)",
            "max |du|",
            "min V (m/s)",
            "max alpha (rad)",
            "outcome",
        ]);
        for r in &rows {
            t.push_row([
                r.scheme.to_string(),
                r.plant.to_string(),
                r.disturbance.to_string(),
                fmt_sig(r.ts_s, 4),
                fmt_sig(r.undershoot_rad, 3),
                fmt_sig(r.peak_rad, 4),
                fmt_sig(r.tzc_s, 3),
                yn(r.rejects_disturbances),
                fmt_sig(r.ss_error_rad, 2),
                fmt_sig(r.final_error_rad, 2),
                fmt_sig(r.saturation_time_s, 3),
                fmt_sig(r.max_abs_command_norm, 3),
                fmt_sig(r.min_airspeed_m_s, 4),
                fmt_sig(r.max_alpha_rad, 3),
                if r.failure.is_empty() {
                    "ok".into()
                } else {
                    r.failure.clone()
                },
            ]);
        }
        let mut d = MarkdownTable::new([
            "scheme",
            "JSBSim plant",
            "minus",
            "dT_s (s)",
            "d undershoot (rad)",
            "d peak (rad)",
            "dT_zc (s)",
            "d s.s. err (rad)",
            "d final err (rad)",
            "same rejection",
            "d max |du|",
        ]);
        for (r, reference) in &deltas {
            d.push_row([
                r.scheme.to_string(),
                r.plant.to_string(),
                reference.to_string(),
                fmt_sig(r.ts_s, 3),
                fmt_sig(r.undershoot_rad, 3),
                fmt_sig(r.peak_rad, 3),
                fmt_sig(r.tzc_s, 3),
                fmt_sig(r.ss_error_rad, 3),
                fmt_sig(r.final_error_rad, 3),
                yn(r.rejects_disturbances),
                fmt_sig(r.max_abs_command_norm, 3),
            ]);
        }
        md.push_str(&format!(
            "## Case `{}`: {}\n\n### Metrics\n\n{}\n### Differences\n\n{}\n\
             Overlay plots: `figures/compare-{}-<scheme>.svg`.\n\n",
            case.name,
            case.what,
            t.render(),
            d.render(),
            case.name
        ));
        print!("{}", t.render());
        println!();
        print!("{}", d.render());
        println!();
        csv_rows.extend(rows);
        csv_rows.extend(deltas.into_iter().map(|(r, _)| r));
    }
    progress.finish();
    write_csv_atomic(args.out.join("linear-vs-nonlinear.csv"), &csv_rows)?;
    write_atomic(args.out.join("linear-vs-nonlinear.md"), md.as_bytes())?;
    println!(
        "wrote {0}/linear-vs-nonlinear.{{csv,md}} and {0}/figures/compare-*.svg",
        args.out.display()
    );
    Ok(if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
