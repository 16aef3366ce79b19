//! `imcpitch models`: Table 1 (the nine modelling-for-control versions of
//! `Q_d`) and Figures 3 and 4.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use serde::Serialize;

use imcpitch::design::linear::{table1_row, Table1Row};
use imcpitch::design::models::{identified_qd, model_version, ModelVersion};
use imcpitch::lti::{bode, logspace, step_response, Factor, TransferFunction};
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
}

/// Table 1 as printed ([Paper, Table 1]); NaN where the paper prints "-".
/// Columns: OS %, US %, T_s, T_r, PM, PM w, GM dB, GM w.
const PAPER: [(&str, [f64; 8]); 9] = [
    (
        "Qd",
        [84.6, f64::NAN, 0.812, 0.025, -115.0, 109.0, -3.08, 78.8],
    ),
    (
        "Qdp1",
        [77.8, f64::NAN, 0.802, 0.203, 133.0, 109.0, -16.8, 16.4],
    ),
    (
        "Qdp2",
        [84.4, f64::NAN, 0.822, 0.188, 19.2, 109.0, 1.8, 133.0],
    ),
    (
        "Qdp3",
        [84.8, f64::NAN, 0.812, 0.206, -58.1, 109.0, -2.48, 83.9],
    ),
    (
        "Qds1",
        [32.6, f64::NAN, 0.763, 0.067, 10.5, 30.8, 0.506, 31.5],
    ),
    // Printed "111 US": the value is the overshoot of the unit step (ours 111.2 % OS).
    (
        "Qds2",
        [111.0, f64::NAN, 0.765, 0.02, -83.0, 151.0, -20.7, 21.9],
    ),
    (
        "Qds3",
        [
            313.0,
            f64::NAN,
            0.802,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            -20.7,
            17.2,
        ],
    ),
    (
        "Qds4",
        [f64::NAN, f64::NAN, 0.88, 0.447, 111.0, 6.6, 6.94, 21.9],
    ),
    (
        "Qds5",
        [38.0, f64::NAN, 0.662, 0.043, -130.0, 43.6, -14.0, 17.2],
    ),
];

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
    paper_os_pct: f64,
    paper_us_pct: f64,
    paper_ts_s: f64,
    paper_tr_s: f64,
    paper_pm_deg: f64,
    paper_pm_w_rad_s: f64,
    paper_gm_db: f64,
    paper_gm_w_rad_s: f64,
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
    create_output_dir(args.out.join("figures"))?;
    let qd = identified_qd()?;
    let mut rows = Vec::new();
    let mut md = MarkdownTable::new([
        "model",
        "quantity",
        "ours",
        "paper",
        "difference",
        "ours, rounded eq. (1)",
    ]);
    // The second reading: Q_d rebuilt from the 4-digit time-constant print of eq. (1).
    let rounded = TransferFunction::from_time_constants(
        1.6247,
        &[Factor::First { t_s: -0.1569 }],
        &[Factor::Second {
            a_s: 0.0329,
            b_s2: 0.0024,
        }],
        0,
        0.0632,
    )?;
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
    let w = logspace(0.1, 1000.0, 600)?;
    for (i, v) in ModelVersion::ALL.iter().enumerate() {
        let g = model_version(&qd, *v)?;
        let r = table1_row(&g).with_context(|| format!("Table 1 row {v}"))?;
        let ours = vals(&r);
        let alt = vals(&table1_row(&model_version(&rounded, *v)?)?);
        let paper = PAPER[i].1;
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
            paper_os_pct: paper[0],
            paper_us_pct: paper[1],
            paper_ts_s: paper[2],
            paper_tr_s: paper[3],
            paper_pm_deg: paper[4],
            paper_pm_w_rad_s: paper[5],
            paper_gm_db: paper[6],
            paper_gm_w_rad_s: paper[7],
        });
        let s = step_response(&g, 1.5, 1e-3)?;
        step_series.push(Series::new(v.name(), s.t_s, s.y));
        let b = bode(&g, &w);
        bode_curves.push(BodeCurve {
            name: v.name().to_string(),
            omega_rad_s: b.omega_rad_s,
            mag_db: b.mag_db,
            phase_deg: b.phase_deg,
            ..Default::default()
        });
    }
    write_csv_atomic(args.out.join("table1.csv"), &rows)?;
    let text = format!(
        "# Table 1: modelling-for-control versions of Q_d\n\nGenerated by `imcpitch models`.\n\n{READINGS}\n\n{}\n",
        md.render()
    );
    write_atomic(args.out.join("table1.md"), text.as_bytes())?;
    line_plot(
        args.out.join("figures/fig3_model_steps.svg"),
        &LinePlot {
            title: "Fig. 3: unit elevon step, pitch-rate model versions".into(),
            x_label: "t (s)".into(),
            y_label: "q (rad/s)".into(),
            series: step_series,
            ..Default::default()
        },
    )?;
    bode_plot(
        args.out.join("figures/fig4_model_bode.svg"),
        &BodePlot {
            title: "Fig. 4: Bode of the pitch-rate model versions".into(),
            curves: bode_curves,
            // The exact delay's phase is unbounded: wrapped, the versions'
            // phases stay comparable up to the top of the grid.
            phase_wrap_deg: Some(-360.0),
            ..Default::default()
        },
    )?;
    println!(
        "wrote {}/table1.csv, table1.md, figures/fig3_model_steps.svg, figures/fig4_model_bode.svg",
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
