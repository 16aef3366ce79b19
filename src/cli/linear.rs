//! `imcpitch linear`: Table 2 (the four schemes on the original plant with
//! its exact delay) and Figures 7, 12, 15, 16, 17, 19, for the vehicle of
//! `--vehicle` (default: the paper's; the printed columns and the readings
//! of the print only for the paper's vehicle).

use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;

use imcpitch::design::schemes::Scheme;
use imcpitch::experiment::table2::{table2, SHIFT_S};
use imcpitch::report::{
    create_output_dir, fmt_sig, line_plot, nyquist_plot, write_atomic, write_csv_atomic, LinePlot,
    MarkdownTable, NyquistCurve, NyquistPlot, RefLine, Series,
};

use super::vehicle::VehicleArgs;

/// Arguments of `imcpitch linear`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    vehicle: VehicleArgs,
}

#[derive(Serialize)]
struct Row {
    scheme: &'static str,
    ts_s: f64,
    undershoot_rad: f64,
    peak_rad: f64,
    tzc_s: f64,
    rejects_disturbances: bool,
    ms: f64,
    ss_error_rad: f64,
    // The printed columns: the paper's vehicle only (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_ts_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_undershoot_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_peak_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_tzc_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_rejects_disturbances: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_ms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_ss_error_rad: Option<f64>,
    /// Undershoot in % of the reference step (Table 1's unit for its
    /// unit-step undershoot); `undershoot_rad` is Table 2's own unit.
    undershoot_pct: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_undershoot_pct: Option<f64>,
}

const READINGS: &str = "Readings chosen: Figure 6 (IMC schemes) and Figure 8 (PFCD, reconstructed: \
r_q = K_fc (r - theta), y_a = q + C_qpf(delta_e), delta_e = K_fcq (r_q - y_a) + K_ffq r_q) simulated at \
1 kHz on Q_d of eq. (1) with its exact delay. Disturbances act on independent channels in one run: \
eta = -0.05 rad/s from 3.5 s added to the pitch rate (measured and integrated into theta), rho = -0.2 pi/6 \
from 4.5 s added to the measured pitch angle. Tracking metrics (T_s with the 2 % band, undershoot and \
overshoot peaks in rad, T_zc = last crossing from < 0 to > 0, s.s. error r - theta) over the tracking \
window [0, 3.5) s of the disturbance-free run. Rejection (Y/N): the error returns inside the 2 % band \
after every onset and is inside it at 10 s. Sensitivity peak: max|S| of the OUTER loop broken at the \
pitch-angle measurement, inner loop closed, on Q_d with its exact delay (IMC-s: its single loop).\n\n\
Design readings: IMC-i uses K'_Theta,red (balanced residualisation of K'_Theta; with the full K'_Theta Ms is \
1.60 and T_s 2.78 s). LS-i is a proportional outer gain tuned by bisection to Ms = 1.42 (the paper gives no \
formula). K'_Theta,red = 1.136 (1 + 0.403 s)/(1 + 0.0894 s): zero and pole round to the printed 0.4 and 0.1, \
the gain keeps K'_Theta's DC gain 1/0.88 = 1.136 (printed 1.143: not reproduced). Where the print is not \
reproduced: T_zc of the inner-loop schemes (ours 0.10 s earlier, for IMC-i, LS-i and PFCD alike; see the \
alternative reading below); IMC-s overshoot peak (printed 0.5236 = pi/6 exactly, ours 0.540), undershoot \
(-0.07, ours -0.057) and T_s (printed 2.19, ours 1.71): no reading of F_r or the pre-filter we tried gives \
all four; PFCD T_s (ours 2.54 vs 2.641, see below); IMC-i Ms 1.698 vs 1.69 (on the design model (24) \
instead of Q_d it is 1.693); IMC-s Ms 1.815 vs 1.81 (1.8126 with the printed theta1' = 0.27). LS-i's \
controller is ours, so its T_s / peak / T_zc only show the same trend.";

const SHIFTED: &str = "Our T_zc of IMC-i, LS-i and PFCD are 0.10-0.105 s earlier than printed, and \
PFCD's T_s exactly 0.100 s earlier, with undershoot and peaks reproduced: the printed responses of the \
inner-loop schemes look like ours delayed by 0.1 s, i.e. a reference step at 0.1 s with the times \
measured from 0 (an assumption about the paper's simulation set-up, not stated in the text). With \
that shift T_zc is reproduced to 0.005 s and PFCD's T_s to 0.001 s; IMC-s (whose T_zc 0.385 s \
already matches 0.4 to the printed digit) then misses. The main table keeps the stated step at 0 s.";

/// Runs `imcpitch linear`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // An unusable --out fails here, before any work or file.
    let vehicle = args.vehicle.load()?;
    create_output_dir(args.out.join("figures"))?;
    let table = table2(&vehicle)?;
    let printed = table.printed;
    let reference_rad = table.window.reference_rad;
    let wgrid = &table.omega_rad_s;
    let mut rows = Vec::new();
    let mut md = if printed {
        MarkdownTable::new(["scheme", "quantity", "ours", "paper", "difference"])
    } else {
        MarkdownTable::new(["scheme", "quantity", "value"])
    };
    let (mut s_series, mut t_series, mut nyq) = (Vec::new(), Vec::new(), Vec::new());
    let fig_dir = args.out.join("figures");
    create_output_dir(&fig_dir)?;
    for e in table.entries {
        let m = &e.metrics;
        let ms = e.ms;
        let rejects = e.rejects_disturbances;
        let paper = e.printed;
        let ours = [
            m.ts_s,
            m.undershoot_rad,
            m.peak_rad,
            m.tzc_s,
            m.ss_error_rad,
        ];
        let names = [
            "ts_s",
            "undershoot_rad",
            "peak_rad",
            "tzc_s",
            "ss_error_rad",
        ];
        let yn = |b: bool| if b { "Y" } else { "N" }.to_string();
        match paper {
            Some(paper) => {
                let printed_tracking = paper.tracking();
                for k in 0..5 {
                    md.push_row([
                        e.scheme.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                        fmt_sig(printed_tracking[k], 4),
                        fmt_sig(ours[k] - printed_tracking[k], 3),
                    ]);
                }
                md.push_row([
                    e.scheme.name().into(),
                    "rejects_disturbances".into(),
                    yn(rejects),
                    yn(paper.rejects_disturbances),
                    String::new(),
                ]);
                md.push_row([
                    e.scheme.name().into(),
                    "ms".into(),
                    fmt_sig(ms, 4),
                    fmt_sig(paper.ms, 4),
                    fmt_sig(ms - paper.ms, 3),
                ]);
            }
            None => {
                for k in 0..5 {
                    md.push_row([
                        e.scheme.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                    ]);
                }
                md.push_row([
                    e.scheme.name().into(),
                    "rejects_disturbances".into(),
                    yn(rejects),
                ]);
                md.push_row([e.scheme.name().into(), "ms".into(), fmt_sig(ms, 4)]);
            }
        }
        rows.push(Row {
            scheme: e.scheme.name(),
            ts_s: m.ts_s,
            undershoot_rad: m.undershoot_rad,
            peak_rad: m.peak_rad,
            tzc_s: m.tzc_s,
            rejects_disturbances: rejects,
            ms,
            ss_error_rad: m.ss_error_rad,
            paper_ts_s: paper.map(|p| p.ts_s),
            paper_undershoot_rad: paper.map(|p| p.undershoot_rad),
            paper_peak_rad: paper.map(|p| p.peak_rad),
            paper_tzc_s: paper.map(|p| p.tzc_s),
            paper_rejects_disturbances: paper.map(|p| p.rejects_disturbances),
            paper_ms: paper.map(|p| p.ms),
            paper_ss_error_rad: paper.map(|p| p.ss_error_rad),
            undershoot_pct: 100.0 * m.undershoot_rad / reference_rad,
            paper_undershoot_pct: paper.map(|p| 100.0 * p.undershoot_rad / reference_rad),
        });
        let fig = match e.scheme {
            Scheme::Pfcd => "fig7_pfcd_time.svg",
            Scheme::LsI => "fig15_ls_i_time.svg",
            Scheme::ImcI => "fig16_imc_i_time.svg",
            Scheme::ImcS => "fig11_imc_s_time.svg",
        };
        let dist = &e.disturbed;
        line_plot(
            fig_dir.join(fig),
            &LinePlot {
                title: format!(
                    "{}: pi/6 step, eta at 3.5 s, rho at 4.5 s (Q_d, exact delay)",
                    e.scheme.name()
                ),
                x_label: "t (s)".into(),
                y_label: "theta (rad), q (rad/s), elevon".into(),
                series: vec![
                    Series::new("theta", dist.t_s.clone(), dist.theta_out_rad.clone()),
                    Series::new("q", dist.t_s.clone(), dist.q_out_rad_s.clone()),
                    Series::new("elevon", dist.t_s.clone(), dist.elevon_cmd_norm.clone()),
                ],
                hlines: vec![RefLine::new(reference_rad, "pi/6")],
                ..Default::default()
            },
        )?;
        for c in e.sensitivity {
            s_series.push(Series::new(c.name, wgrid.clone(), c.magnitude));
        }
        for c in e.complementary {
            t_series.push(Series::new(c.name, wgrid.clone(), c.magnitude));
        }
        nyq.push(NyquistCurve {
            name: e.scheme.name().to_string(),
            re: e.nyquist.0,
            im: e.nyquist.1,
            ..Default::default()
        });
    }
    // The alternative reading: the reference step at 0.1 s, times from 0.
    let mut md2 = MarkdownTable::new(["scheme", "ts_s", "paper", "tzc_s", "paper"]);
    for r in &table.shifted {
        md2.push_row([
            r.scheme.name().to_string(),
            fmt_sig(r.ts_s, 4),
            fmt_sig(r.printed.ts_s, 4),
            fmt_sig(r.tzc_s, 3),
            fmt_sig(r.printed.tzc_s, 3),
        ]);
    }
    write_csv_atomic(args.out.join("table2.csv"), &rows)?;
    let text = if printed {
        format!(
            "# Table 2: the four schemes on Q_d (exact delay)\n\nGenerated by `imcpitch linear`.\n\n{READINGS}\n\n{}\n\n\
             ## Alternative reading: reference step at {SHIFT_S} s\n\n{SHIFTED}\n\n{}\n",
            md.render(),
            md2.render()
        )
    } else {
        format!(
            "# Table 2 of vehicle {}: its schemes on its model (exact delay)\n\nGenerated by `imcpitch linear --vehicle {}`.\n\n{}\n",
            vehicle.name(),
            vehicle.origin(),
            md.render()
        )
    };
    write_atomic(args.out.join("table2.md"), text.as_bytes())?;
    line_plot(
        fig_dir.join("fig12_fig19_sensitivity.svg"),
        &LinePlot {
            title: super::models::figure_title(
                &vehicle,
                "Figs 12/19a: |S| of the outer loop (inner closed) and |S'ff|, Q_d exact",
                "|S| of the outer loop (inner closed) and |S'ff|, the model exact",
            ),
            x_label: "omega (rad/s)".into(),
            y_label: "|S|".into(),
            x_log: true,
            series: s_series,
            ..Default::default()
        },
    )?;
    line_plot(
        fig_dir.join("fig12_fig19_complementary.svg"),
        &LinePlot {
            title: super::models::figure_title(
                &vehicle,
                "Figs 12/19a: |T| of the outer loop and |Theta/R|",
                "|T| of the outer loop and |Theta/R|",
            ),
            x_label: "omega (rad/s)".into(),
            y_label: "|T|".into(),
            x_log: true,
            series: t_series,
            ..Default::default()
        },
    )?;
    nyquist_plot(
        fig_dir.join("fig17_nyquist.svg"),
        &NyquistPlot {
            // The paper's figure number for the paper's vehicle only.
            title: if vehicle.is_paper() {
                "Fig. 17: Nyquist of the pitch-angle loop (inner closed)".into()
            } else {
                format!(
                    "Vehicle {}: Nyquist of the pitch-angle loop (inner closed)",
                    vehicle.name()
                )
            },
            curves: nyq,
            ..Default::default()
        },
    )?;
    outln!(
        "wrote {}/table2.csv, table2.md and figures",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
