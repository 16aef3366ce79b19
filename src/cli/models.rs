//! `imcpitch models`: Table 1 (the nine modelling-for-control versions of
//! `Q_d`) and Figures 3 and 4, for the vehicle of `--vehicle` (default: the
//! paper's; the printed columns, the second reading of the print and the
//! readings only for the paper's vehicle).

use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;

use imcpitch::design::tables::Table1Row;
use imcpitch::experiment::table1::table1;
use imcpitch::report::{
    bode_plot, create_output_dir, fmt_sig, line_plot, write_atomic, write_csv_atomic, BodeCurve,
    BodePlot, LinePlot, MarkdownTable, Series,
};

/// Arguments of `imcpitch models`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    vehicle: super::vehicle::VehicleArgs,
}

#[derive(Serialize)]
struct Row {
    model: &'static str,
    os_pct: f64,
    us_pct: f64,
    ts_s: f64,
    tr_s: f64,
    pm_deg: f64,
    pm_w_rad_s: f64,
    gm_db: f64,
    gm_w_rad_s: f64,
    // The printed columns: the paper's vehicle only (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_os_pct: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_us_pct: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_ts_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_tr_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_pm_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_pm_w_rad_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_gm_db: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_gm_w_rad_s: Option<f64>,
}

fn vals(r: &Table1Row) -> [f64; 8] {
    [
        r.os_pct,
        r.us_pct,
        r.ts_s,
        r.tr_s,
        r.pm_deg,
        r.pm_w_rad_s,
        r.gm_db,
        r.gm_w_rad_s,
    ]
}

const READINGS: &str = "Readings (they reproduce the print): unit step of the open-loop model; \
OS/US in % of the final value; settling time to the 2 % band; rise time 10-90 % between the FIRST \
crossings of 10 % and 90 % (MATLAB/python-control stepinfo); PM and GM of the unity NEGATIVE feedback \
loop L = G ('pitch rate feedback closure'), exact delay, PM in [-180, 180) at the gain crossover, GM \
at the phase crossover with the smallest |GM dB| (closest to instability). The versions are built \
from the identified polynomials of eq. (1), overall delay = 0.0632 + 106.2/677 = 0.22007 s.\n\n\
The paper mixes two coefficient sets: the Pade rows (OS 77.8 / 84.4 / 84.8) match the identified \
polynomials, while Qd's OS 84.6 and Qds1's OS 32.6 match the 4-digit time-constant print of eq. (1) \
(last column). Where the print is not reproduced by either: Qds2 is printed '111 US' but 111 % is its \
OVERSHOOT (its undershoot is 240 %); Qds1's GM 0.506 dB needs the delay 0.0632 + 0.1569 = 0.2201 s (rounded \
zero time constant; ours 0.0632 + 106.2/677 = 0.22007 s gives 0.509 dB); Qdp2 T_s printed 0.822, both \
readings give 0.812 (= Qd, Qdp3; likely a typo). US % is not printed (the table has one OS/US column).";

/// Runs `imcpitch models`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // An unusable --out fails here, before any work or file.
    let vehicle = args.vehicle.load()?;
    create_output_dir(args.out.join("figures"))?;
    let table = table1(&vehicle)?;
    let printed = table.printed;
    let mut rows = Vec::new();
    let mut md = if printed {
        MarkdownTable::new([
            "model",
            "quantity",
            "ours",
            "paper",
            "difference",
            "ours, rounded eq. (1)",
        ])
    } else {
        MarkdownTable::new(["model", "quantity", "value"])
    };
    let names = [
        "os_pct",
        "us_pct",
        "ts_s",
        "tr_s",
        "pm_deg",
        "pm_w_rad_s",
        "gm_db",
        "gm_w_rad_s",
    ];
    let mut step_series = Vec::new();
    let mut bode_curves = Vec::new();
    for e in table.entries {
        let v = e.version;
        let r = &e.ours;
        let ours = vals(r);
        let paper = e.printed.map(|p| p.values());
        match (paper, &e.rounded) {
            (Some(paper), Some(rounded)) => {
                let alt = vals(rounded);
                for k in 0..8 {
                    md.push_row([
                        v.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                        fmt_sig(paper[k], 4),
                        fmt_sig(ours[k] - paper[k], 3),
                        fmt_sig(alt[k], 4),
                    ]);
                }
            }
            _ => {
                for k in 0..8 {
                    md.push_row([
                        v.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                    ]);
                }
            }
        }
        rows.push(Row {
            model: v.name(),
            os_pct: r.os_pct,
            us_pct: r.us_pct,
            ts_s: r.ts_s,
            tr_s: r.tr_s,
            pm_deg: r.pm_deg,
            pm_w_rad_s: r.pm_w_rad_s,
            gm_db: r.gm_db,
            gm_w_rad_s: r.gm_w_rad_s,
            paper_os_pct: paper.map(|p| p[0]),
            paper_us_pct: paper.map(|p| p[1]),
            paper_ts_s: paper.map(|p| p[2]),
            paper_tr_s: paper.map(|p| p[3]),
            paper_pm_deg: paper.map(|p| p[4]),
            paper_pm_w_rad_s: paper.map(|p| p[5]),
            paper_gm_db: paper.map(|p| p[6]),
            paper_gm_w_rad_s: paper.map(|p| p[7]),
        });
        step_series.push(Series::new(v.name(), e.step.t_s, e.step.y));
        bode_curves.push(BodeCurve {
            name: v.name().to_string(),
            omega_rad_s: e.bode.omega_rad_s,
            mag_db: e.bode.mag_db,
            phase_deg: e.bode.phase_deg,
            ..Default::default()
        });
    }
    write_csv_atomic(args.out.join("table1.csv"), &rows)?;
    let text = if printed {
        format!(
            "# Table 1: modelling-for-control versions of Q_d\n\nGenerated by `imcpitch models`.\n\n{READINGS}\n\n{}\n",
            md.render()
        )
    } else {
        format!(
            "# Table 1 of vehicle {}: modelling-for-control versions of its model\n\nGenerated by `imcpitch models --vehicle {}`.\n\n{}\n",
            vehicle.name(),
            vehicle.origin(),
            md.render()
        )
    };
    write_atomic(args.out.join("table1.md"), text.as_bytes())?;
    line_plot(
        args.out.join("figures/fig3_model_steps.svg"),
        &LinePlot {
            title: figure_title(
                &vehicle,
                "Fig. 3: unit elevon step, pitch-rate model versions",
                "unit elevon step, pitch-rate model versions",
            ),
            x_label: "t (s)".into(),
            y_label: "q (rad/s)".into(),
            series: step_series,
            ..Default::default()
        },
    )?;
    bode_plot(
        args.out.join("figures/fig4_model_bode.svg"),
        &BodePlot {
            title: figure_title(
                &vehicle,
                "Fig. 4: Bode of the pitch-rate model versions",
                "Bode of the pitch-rate model versions",
            ),
            curves: bode_curves,
            // The exact delay's phase is unbounded: wrapped, the versions'
            // phases stay comparable up to the top of the grid.
            phase_wrap_deg: Some(-360.0),
            ..Default::default()
        },
    )?;
    outln!(
        "wrote {}/table1.csv, table1.md, figures/fig3_model_steps.svg, figures/fig4_model_bode.svg",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// A figure's title: the paper's (with its figure number) for the paper's
/// vehicle, else `generic` with the vehicle's name (another vehicle's plot
/// is no figure of the paper).
pub fn figure_title(vehicle: &imcpitch::vehicle::Vehicle, paper: &str, generic: &str) -> String {
    if vehicle.is_paper() {
        paper.to_string()
    } else {
        format!("Vehicle {}: {generic}", vehicle.name())
    }
}
