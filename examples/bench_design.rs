//! Benchmark of the design side (issue 2): Table 1 and Table 2 end to end
//! (designs from `Q_d`, nine model versions with step responses and margins,
//! four schemes simulated twice for 10 s at 1 kHz with Ms), and the parts,
//! side by side in one run.
//!
//! Run: `cargo run --release --example bench_design` (or `scripts/bench-linear.sh`).

use std::hint::black_box;
use std::time::Instant;

use imcpitch::design::models::{identified_qd, model_version, ModelVersion};
use imcpitch::design::schemes::{design_all, PEAK_RANGE_RAD_S};
use imcpitch::design::structure::{outer_loop, LawOptions, SchemeLaw};
use imcpitch::design::tables::{table1_row, table2_metrics};
use imcpitch::flight::{fly_reference, table2_window, ReferenceOptions, ScenarioKind};
use imcpitch::lti::{sensitivity_peak, C2dMethod};

/// Times `f` `reps` times after one warm-up; returns (median, min) in seconds.
fn time_it(reps: usize, mut f: impl FnMut() -> anyhow::Result<f64>) -> anyhow::Result<(f64, f64)> {
    black_box(f()?);
    let mut v = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        black_box(f()?);
        v.push(t0.elapsed().as_secs_f64());
    }
    v.sort_by(f64::total_cmp);
    Ok((v[v.len() / 2], v[0]))
}

fn report(name: &str, (med, min): (f64, f64)) {
    println!(
        "{name:<58} median {:>10.2} ms   min {:>10.2} ms",
        med * 1e3,
        min * 1e3
    );
}

fn main() -> anyhow::Result<()> {
    let qd = identified_qd()?;
    let sc = ScenarioKind::Paper.scenario();
    let clean_sc = ScenarioKind::PaperStep.scenario();
    let window = table2_window(&sc).expect("the paper's scenario has a step");
    let o = ReferenceOptions::default();
    let (w0, w1) = PEAK_RANGE_RAD_S;
    let table1 = || -> anyhow::Result<f64> {
        let mut acc = 0.0;
        for v in ModelVersion::ALL {
            acc += table1_row(&model_version(&qd, v)?)?.ts_s;
        }
        Ok(acc)
    };
    let table2 = || -> anyhow::Result<f64> {
        let mut acc = 0.0;
        for d in design_all(&qd)? {
            let clean = fly_reference(&d, &qd, &clean_sc, &o)?;
            let dist = fly_reference(&d, &qd, &sc, &o)?;
            acc += table2_metrics(&clean.t_s, &clean.theta_out_rad, &window)?.ts_s;
            acc += table2_metrics(&dist.t_s, &dist.theta_out_rad, &window)?.peak_rad;
            acc += sensitivity_peak(&outer_loop(&d.blocks, &qd), w0, w1)?.value;
        }
        Ok(acc)
    };
    report(
        "Table 1 (9 versions: 5 s step at 0.1 ms + margins)",
        time_it(5, table1)?,
    );
    report(
        "Table 2 (4 designs, 8 x 10 s at 1 kHz, 4 Ms)",
        time_it(5, table2)?,
    );
    report(
        "Table 1 + Table 2 end to end",
        time_it(5, || Ok(table1()? + table2()?))?,
    );
    report(
        "design_all (IMC, reduction, LS-i bisection)",
        time_it(20, || Ok(design_all(&qd)?.len() as f64))?,
    );
    let designs = design_all(&qd)?;
    let imci = &designs[1];
    report(
        "IMC-i: one 10 s closed-loop simulation at 1 kHz",
        time_it(20, || {
            Ok(fly_reference(imci, &qd, &sc, &o)?.theta_out_rad[5000])
        })?,
    );
    // Per-step cost of the autopilot's law (Tustin difference equations).
    let mut law = SchemeLaw::discretize(
        imci,
        5e-3,
        C2dMethod::Tustin {
            prewarp_rad_s: None,
        },
        LawOptions::default(),
    )?;
    let mut id = |u: f64| u;
    let n = 1_000_000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        acc += law.step(0.5, 1e-6 * k as f64, 0.0, &mut id);
    }
    black_box(acc);
    println!(
        "{:<58} {:>10.1} ns/step",
        "IMC-i SchemeLaw<DifferenceEquation>::step",
        t0.elapsed().as_secs_f64() / n as f64 * 1e9
    );
    Ok(())
}
