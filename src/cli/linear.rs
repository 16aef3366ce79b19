//! `imcpitch linear`: Table 2 (the four schemes on the original plant with
//! its exact delay) and Figures 7, 12, 15, 16, 17, 19, for the vehicle of
//! `--vehicle` (default: the paper's; the printed columns and the readings
//! of the print only for the paper's vehicle).

use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;

use imcpitch::design::linear::{simulate, table2_metrics, Scenario, Table2Metrics};
use imcpitch::design::schemes::{Scheme, PEAK_RANGE_RAD_S};
use imcpitch::design::structure::{
    complementary_sensitivity, outer_feedforward_sensitivity, outer_loop, reference_to_pitch,
    sensitivity, LawOptions,
};
use imcpitch::lti::{logspace, sensitivity_peak, FreqResponse};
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

/// Table 2 as printed: T_s, undershoot peak, overshoot peak, T_zc, rejection, Ms, s.s. error.
/// PFCD's s.s. error is printed "~ 0" (0 here).
// IMC-s's overshoot peak is the printed 0.5236 (= pi/6 to four places): it is
// a value read from Table 2, not the constant, so clippy's approx_constant
// does not apply.
#[allow(clippy::approx_constant)]
const PAPER: [(Scheme, [f64; 5], bool, f64, f64); 4] = [
    (
        Scheme::ImcS,
        [2.19, -0.07, 0.5236, 0.4, 0.0],
        true,
        1.81,
        0.0,
    ),
    (
        Scheme::ImcI,
        [2.168, -0.007, 0.534, 0.548, 0.0],
        true,
        1.69,
        0.0,
    ),
    (
        Scheme::LsI,
        [3.21, -0.006, 0.529, 0.539, 0.0],
        true,
        1.42,
        0.0,
    ),
    (
        Scheme::Pfcd,
        [2.641, -0.02, 0.525, 0.491, 0.0],
        false,
        1.4,
        0.0,
    ),
];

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

/// Time of the reference step of the alternative reading, s.
const SHIFT_S: f64 = 0.1;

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
    let designs = vehicle.designs()?;
    create_output_dir(args.out.join("figures"))?;
    let qd = vehicle.model().transfer_function();
    let printed = vehicle.is_paper();
    // The printed row of a scheme (the paper's vehicle only).
    let paper_row = |s: Scheme| {
        PAPER
            .iter()
            .find(|p| printed && p.0 == s)
            .map(|&(_, v, r, ms, ss)| (v, r, ms, ss))
    };
    let sc = Scenario::default();
    let window = sc.table2_window();
    let (w0, w1) = PEAK_RANGE_RAD_S;
    let wgrid = logspace(0.01, 1000.0, 800)?;
    let mut rows = Vec::new();
    let mut md = if printed {
        MarkdownTable::new(["scheme", "quantity", "ours", "paper", "difference"])
    } else {
        MarkdownTable::new(["scheme", "quantity", "value"])
    };
    let (mut s_series, mut t_series, mut nyq) = (Vec::new(), Vec::new(), Vec::new());
    let fig_dir = args.out.join("figures");
    create_output_dir(&fig_dir)?;
    for d in &designs {
        let paper = paper_row(d.scheme);
        let clean = simulate(d, qd, &sc.without_disturbances(), LawOptions::default())?;
        let dist = simulate(d, qd, &sc, LawOptions::default())?;
        let m: Table2Metrics = table2_metrics(&clean.t_s, &clean.theta_rad, &window)?;
        let md_ = table2_metrics(&dist.t_s, &dist.theta_rad, &window)?;
        let l = outer_loop(&d.blocks, qd);
        let ms = sensitivity_peak(&l, w0, w1)?.value;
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
                for k in 0..5 {
                    md.push_row([
                        d.scheme.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                        fmt_sig(paper.0[k], 4),
                        fmt_sig(ours[k] - paper.0[k], 3),
                    ]);
                }
                md.push_row([
                    d.scheme.name().into(),
                    "rejects_disturbances".into(),
                    yn(md_.rejects_disturbances),
                    yn(paper.1),
                    String::new(),
                ]);
                md.push_row([
                    d.scheme.name().into(),
                    "ms".into(),
                    fmt_sig(ms, 4),
                    fmt_sig(paper.2, 4),
                    fmt_sig(ms - paper.2, 3),
                ]);
            }
            None => {
                for k in 0..5 {
                    md.push_row([
                        d.scheme.name().to_string(),
                        names[k].to_string(),
                        fmt_sig(ours[k], 4),
                    ]);
                }
                md.push_row([
                    d.scheme.name().into(),
                    "rejects_disturbances".into(),
                    yn(md_.rejects_disturbances),
                ]);
                md.push_row([d.scheme.name().into(), "ms".into(), fmt_sig(ms, 4)]);
            }
        }
        rows.push(Row {
            scheme: d.scheme.name(),
            ts_s: m.ts_s,
            undershoot_rad: m.undershoot_rad,
            peak_rad: m.peak_rad,
            tzc_s: m.tzc_s,
            rejects_disturbances: md_.rejects_disturbances,
            ms,
            ss_error_rad: m.ss_error_rad,
            paper_ts_s: paper.map(|p| p.0[0]),
            paper_undershoot_rad: paper.map(|p| p.0[1]),
            paper_peak_rad: paper.map(|p| p.0[2]),
            paper_tzc_s: paper.map(|p| p.0[3]),
            paper_rejects_disturbances: paper.map(|p| p.1),
            paper_ms: paper.map(|p| p.2),
            paper_ss_error_rad: paper.map(|p| p.3),
            undershoot_pct: 100.0 * m.undershoot_rad / sc.reference_rad,
            paper_undershoot_pct: paper.map(|p| 100.0 * p.0[1] / sc.reference_rad),
        });
        let fig = match d.scheme {
            Scheme::Pfcd => "fig7_pfcd_time.svg",
            Scheme::LsI => "fig15_ls_i_time.svg",
            Scheme::ImcI => "fig16_imc_i_time.svg",
            Scheme::ImcS => "fig11_imc_s_time.svg",
        };
        line_plot(
            fig_dir.join(fig),
            &LinePlot {
                title: format!(
                    "{}: pi/6 step, eta at 3.5 s, rho at 4.5 s (Q_d, exact delay)",
                    d.scheme
                ),
                x_label: "t (s)".into(),
                y_label: "theta (rad), q (rad/s), elevon".into(),
                series: vec![
                    Series::new("theta", dist.t_s.clone(), dist.theta_rad.clone()),
                    Series::new("q", dist.t_s.clone(), dist.q_rad_s.clone()),
                    Series::new("elevon", dist.t_s.clone(), dist.elevon.clone()),
                ],
                hlines: vec![RefLine::new(sc.reference_rad, "pi/6")],
                ..Default::default()
            },
        )?;
        let s = sensitivity(&l);
        let t = complementary_sensitivity(&l);
        s_series.push(Series::new(
            d.scheme.name(),
            wgrid.clone(),
            wgrid.iter().map(|&w| s(w).norm()).collect(),
        ));
        if d.blocks.outer_feedforward.is_some() {
            let sff = outer_feedforward_sensitivity(&d.blocks, qd);
            s_series.push(Series::new(
                format!("{} S'ff", d.scheme.name()),
                wgrid.clone(),
                wgrid.iter().map(|&w| sff(w).norm()).collect(),
            ));
        }
        let tr = reference_to_pitch(&d.blocks, qd);
        t_series.push(Series::new(
            format!("{} T", d.scheme.name()),
            wgrid.clone(),
            wgrid.iter().map(|&w| t(w).norm()).collect(),
        ));
        t_series.push(Series::new(
            format!("{} Theta/R", d.scheme.name()),
            wgrid.clone(),
            wgrid.iter().map(|&w| tr.freq_response(w).norm()).collect(),
        ));
        let nw = logspace(0.05, 200.0, 800)?;
        nyq.push(NyquistCurve {
            name: d.scheme.name().to_string(),
            re: nw.iter().map(|&w| l(w).re).collect(),
            im: nw.iter().map(|&w| l(w).im).collect(),
            ..Default::default()
        });
    }
    // The alternative reading: the reference step at 0.1 s, times from 0.
    let shifted = Scenario {
        reference_time_s: SHIFT_S,
        ..sc
    };
    let mut md2 = MarkdownTable::new(["scheme", "ts_s", "paper", "tzc_s", "paper"]);
    for (d, paper) in designs
        .iter()
        .filter_map(|d| paper_row(d.scheme).map(|p| (d, p)))
    {
        let tr = simulate(
            d,
            qd,
            &shifted.without_disturbances(),
            LawOptions::default(),
        )?;
        let m = table2_metrics(&tr.t_s, &tr.theta_rad, &shifted.table2_window())?;
        md2.push_row([
            d.scheme.name().to_string(),
            fmt_sig(m.ts_s, 4),
            fmt_sig(paper.0[0], 4),
            fmt_sig(m.tzc_s, 3),
            fmt_sig(paper.0[3], 3),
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
            title: "Figs 12/19a: |S| of the outer loop (inner closed) and |S'ff|, Q_d exact".into(),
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
            title: "Figs 12/19a: |T| of the outer loop and |Theta/R|".into(),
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
            title: "Fig. 17: Nyquist of the pitch-angle loop (inner closed)".into(),
            curves: nyq,
            ..Default::default()
        },
    )?;
    println!(
        "wrote {}/table2.csv, table2.md and figures",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
