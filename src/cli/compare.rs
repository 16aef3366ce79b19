//! `imcpitch compare`: every scheme on the linear model and on JSBSim (both
//! plant hypotheses), same scenario and autopilot; Table 2 metrics side by
//! side with the differences (nonlinear - linear), and overlay plots.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::design::Scheme;
use imcpitch::flight::{overlay_plot, FlightMetrics, LoopBreak, PlantKind};
use imcpitch::report::{fmt_sig, stacked_time_plot, write_atomic, write_csv_atomic, MarkdownTable};

use super::fly::{fly_one, FlightArgs, Flown};

/// Arguments of `imcpitch compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    flight: FlightArgs,
    /// Results folder: writes `linear-vs-nonlinear.{csv,md}` and
    /// `figures/compare-<scheme>.svg` there.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

/// One CSV row.
#[derive(serde::Serialize)]
struct Row {
    scheme: &'static str,
    plant: &'static str,
    /// "value" or "delta" (nonlinear - linear).
    kind: &'static str,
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
    max_alpha_deg: f64,
    failure: String,
}

impl Row {
    fn value(scheme: Scheme, plant: PlantKind, m: &FlightMetrics) -> Self {
        let t = m.table2;
        let g =
            |f: fn(&imcpitch::design::linear::Table2Metrics) -> f64| t.as_ref().map_or(f64::NAN, f);
        Row {
            scheme: scheme.name(),
            plant: plant.name(),
            kind: "value",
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
            max_alpha_deg: m.max_alpha_rad.to_degrees(),
            failure: m
                .failure
                .clone()
                .map_or(String::new(), |f| format!("{f} at {:.3} s", m.failure_t_s)),
        }
    }

    fn delta(a: &Row, lin: &Row) -> Self {
        Row {
            scheme: a.scheme,
            plant: a.plant,
            kind: "delta",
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
            max_alpha_deg: f64::NAN,
            failure: a.failure.clone(),
        }
    }
}

fn yn(b: Option<bool>) -> String {
    b.map_or("-".into(), |b| if b { "Y" } else { "N" }.into())
}

/// The plants in table order, and the reference each nonlinear one is
/// compared with besides `Q_d`.
const PLANTS: [PlantKind; 5] = [
    PlantKind::Linear,
    PlantKind::LinearisedIdentified,
    PlantKind::Identified,
    PlantKind::LinearisedPhysical,
    PlantKind::Physical,
];

/// Runs `imcpitch compare`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let kind = args.flight.scenario_kind()?;
    let mut rows: Vec<Row> = Vec::new();
    // (vs Q_d, vs the JSBSim linearisation) for each nonlinear plant.
    let mut deltas: Vec<(Row, Row)> = Vec::new();
    let fig_dir = args.out.join("figures");
    let mut failures = 0;
    for scheme in Scheme::ALL {
        let mut flown: Vec<(PlantKind, Flown)> = Vec::new();
        for plant in PLANTS {
            eprintln!("flying {scheme} on the {plant} plant ({})", kind.name());
            let f = fly_one(scheme, plant, &args.flight, LoopBreak::default())?;
            if !f.metrics.completed {
                failures += 1;
            }
            flown.push((plant, f));
        }
        let vals: Vec<Row> = flown
            .iter()
            .map(|(p, f)| Row::value(scheme, *p, &f.metrics))
            .collect();
        for (i, (plant, _)) in flown.iter().enumerate() {
            if plant.is_jsbsim() {
                deltas.push((
                    Row::delta(&vals[i], &vals[0]),
                    Row::delta(&vals[i], &vals[i - 1]),
                ));
            }
        }
        let labels = [
            "linear Q_d",
            "linearised identified",
            "JSBSim identified",
            "linearised physical",
            "JSBSim physical",
        ];
        let pairs: Vec<(&str, &imcpitch::flight::Trace)> = labels
            .iter()
            .zip(&flown)
            .map(|(l, (_, f))| (*l, &f.trace))
            .collect();
        let title = format!(
            "{scheme}: linear vs JSBSim, scenario {}, {} m/s, delay {} s",
            kind.name(),
            args.flight.speed,
            args.flight.delay
        );
        stacked_time_plot(
            fig_dir.join(format!(
                "compare-{}.svg",
                scheme.name().to_ascii_lowercase()
            )),
            &overlay_plot(&title, &pairs),
        )?;
        rows.extend(vals);
    }
    let mut all: Vec<&Row> = rows.iter().collect();
    for (a, b) in &deltas {
        all.push(a);
        all.push(b);
    }
    write_csv_atomic(args.out.join("linear-vs-nonlinear.csv"), &all)?;

    let mut t = MarkdownTable::new([
        "scheme",
        "plant",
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
        "max alpha (deg)",
        "outcome",
    ]);
    for r in &rows {
        t.push_row([
            r.scheme.to_string(),
            r.plant.to_string(),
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
            fmt_sig(r.max_alpha_deg, 3),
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
        "reference",
        "dT_s (s)",
        "d undershoot (rad)",
        "d peak (rad)",
        "dT_zc (s)",
        "same rejection",
        "d sat (s)",
        "d max |du|",
    ]);
    for (a, b) in &deltas {
        for (r, reference) in [(a, "Q_d"), (b, "its linearisation")] {
            d.push_row([
                r.scheme.to_string(),
                r.plant.to_string(),
                reference.to_string(),
                fmt_sig(r.ts_s, 3),
                fmt_sig(r.undershoot_rad, 3),
                fmt_sig(r.peak_rad, 3),
                fmt_sig(r.tzc_s, 3),
                yn(r.rejects_disturbances),
                fmt_sig(r.saturation_time_s, 3),
                fmt_sig(r.max_abs_command_norm, 3),
            ]);
        }
    }
    let fa = &args.flight;
    let md = format!(
        "# Linear vs nonlinear: the same autopilot on `Q_d`, on JSBSim's linearisation and on JSBSim\n\n\
         Generated by `imcpitch compare --scenario {sc} --speed {v} --delay {tau}{hold}`.\n\n\
         Every scheme's discrete autopilot ({rate} Hz, Tustin blocks, elevon limited to +-1 about trim) \
         flies five plants with the same command delay {tau} s, plant step 1/{prate} s and scenario `{sc}`: \
         `linear` is `Q_d` of eq. (1) (delay exact); `identified` / `physical` are the JSBSim flying wing \
         under the two plant hypotheses, trimmed at {v} m/s ({throttle}); `linearised-*` are JSBSim's own \
         linearisation of that aircraft at the same trim (full longitudinal model: short period and \
         phugoid, throttle fixed; the physical lag included). Table 2's metrics are computed by the \
         design module's `table2_metrics` on the pitch-angle output `theta + int eta + rho` (relative to \
         trim), exactly as for the linear Table 2 (`-`: undefined, e.g. not inside the 2 % band at the end \
         of the tracking window). Differences are nonlinear minus reference: minus `Q_d` (everything the \
         identified model leaves out) and minus the aircraft's own linearisation (the nonlinearity alone).\n\n\
         ## Metrics\n\n{t}\n## Differences\n\n{d}\n\
         Overlay plots: `figures/compare-<scheme>.svg`.\n",
        sc = kind.name(),
        v = fa.speed,
        tau = fa.delay,
        hold = if fa.airspeed_hold { " --airspeed-hold" } else { "" },
        throttle = if fa.airspeed_hold { "airspeed held by a PI on the throttle" } else { "throttle held at trim" },
        rate = fa.rate_hz,
        prate = fa.plant_rate_hz,
        t = t.render(),
        d = d.render(),
    );
    write_atomic(args.out.join("linear-vs-nonlinear.md"), md.as_bytes())?;
    print!("{}", t.render());
    println!();
    print!("{}", d.render());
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
