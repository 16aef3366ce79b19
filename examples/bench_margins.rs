//! Margin-measurement benchmark: what the nonlinear margins cost and how the
//! two search methods agree, on runs of the default campaign (the JSBSim
//! aircraft, identified hypothesis), side by side in one process.
//!
//! ```text
//! cargo run --release --example bench_margins -- [--stride 9] [--convergence]
//! ```
//!
//! For every `stride`-th run of the embedded default campaign it measures the
//! margins three ways: `confirm` (the default: probes on either side of the
//! sampled-data prediction, with the disk margin), `confirm` without the
//! disk margin, and `bisection` without the disk margin (the search the
//! project used before, with the growth-rate detector). Output: Markdown
//! tables on stdout (probe flights and plant steps per run, wall time, and
//! the margins of each method against the exact sampled-data prediction
//! `ls`). `--convergence` adds the nonlinear margins of one run (18.6 m/s,
//! 63 ms) at JSBSim rates of 1000, 600, 400 and 200 Hz (integer multiples of the
//! 200 Hz autopilot).

use imcpitch::campaign::{
    expand, CampaignSpec, FlightEvaluator, RunEvaluator, RunOutcome, DEFAULT_SPEC,
};
use std::time::Instant;

fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

/// The default campaign with extra `[margins]` lines.
fn spec_with(extra: &str) -> Result<CampaignSpec, Box<dyn std::error::Error>> {
    let text = DEFAULT_SPEC.replace(
        "[margins]\nenabled = true",
        &format!("[margins]\nenabled = true\n{extra}"),
    );
    if !text.contains(extra) {
        return Err("the default campaign has no `[margins] enabled = true` line".into());
    }
    Ok(CampaignSpec::from_toml(&text, "bench")?)
}

struct Method {
    name: &'static str,
    extra: &'static str,
}

const METHODS: [Method; 3] = [
    Method {
        name: "confirm + disk (default)",
        extra: "",
    },
    Method {
        name: "confirm",
        extra: "disk = false",
    },
    Method {
        name: "bisection",
        extra: "method = \"bisection\"\ndisk = false",
    },
];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.filter(|x| x.is_finite()).fold(0.0, |a, x| a.max(x.abs()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let stride: usize = arg("--stride").map_or(Ok(9), |s| s.parse())?;
    let base = spec_with("")?;
    let runs: Vec<_> = expand(&base).into_iter().step_by(stride.max(1)).collect();
    println!(
        "## Nonlinear margins: cost and agreement ({} runs of the default campaign, every {stride}th)\n",
        runs.len()
    );
    println!("| method | probe flights/run (median, max) | plant steps/run (median) | wall s/run | steps vs bisection |");
    println!("|---|---:|---:|---:|---:|");
    let mut results: Vec<Vec<RunOutcome>> = Vec::new();
    let mut costs = Vec::new();
    for m in &METHODS {
        let spec = spec_with(m.extra)?;
        let eval = FlightEvaluator::new(&spec, "bench")?;
        let t0 = Instant::now();
        let mut outs = Vec::new();
        for r in &runs {
            outs.push(eval.evaluate(r)?);
        }
        let wall = t0.elapsed().as_secs_f64() / runs.len() as f64;
        let flights: Vec<f64> = outs.iter().map(|o| f64::from(o.margin_flights)).collect();
        let steps: Vec<f64> = outs.iter().map(|o| o.plant_steps as f64).collect();
        costs.push((
            median(flights.clone()),
            flights.iter().copied().fold(0.0, f64::max),
            median(steps),
            wall,
        ));
        results.push(outs);
    }
    let bis_steps = costs[2].2;
    for (m, c) in METHODS.iter().zip(&costs) {
        println!(
            "| {} | {:.0}, {:.0} | {:.0} | {:.2} | {:.2} |",
            m.name,
            c.0,
            c.1,
            c.2,
            c.3,
            c.2 / bis_steps
        );
    }
    println!("\n| method | max \\|nl - ls\\| GM (dB) | median nl - ls GM (dB) | max \\|nl - ls\\| DM (ms) | median nl - ls DM (ms) | max \\|confirm - bisection\\| GM (dB) | DM (ms) |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for (m, outs) in METHODS.iter().zip(&results) {
        let dgm = outs.iter().map(|o| o.nl.gm_up_db - o.ls.gm_up_db);
        let ddm = outs.iter().map(|o| 1e3 * (o.nl.dm_s - o.ls.dm_s));
        let vs_b = |f: fn(&RunOutcome) -> f64| {
            max_abs(outs.iter().zip(&results[2]).map(|(a, b)| f(a) - f(b)))
        };
        println!(
            "| {} | {:.4} | {:+.4} | {:.2} | {:+.2} | {:.4} | {:.2} |",
            m.name,
            max_abs(dgm.clone()),
            median(dgm.filter(|x| x.is_finite()).collect()),
            max_abs(ddm.clone()),
            median(ddm.filter(|x| x.is_finite()).collect()),
            vs_b(|o| o.nl.gm_up_db),
            vs_b(|o| 1e3 * o.nl.dm_s),
        );
    }
    println!("\n| run | speed (m/s) | delay (ms) | ls GM (dB) | confirm GM | bisection GM | ls DM (ms) | confirm DM | bisection DM | confirm flights |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in runs.iter().enumerate() {
        let (c, b) = (&results[0][i], &results[2][i]);
        println!(
            "| {} | {:.2} | {:.0} | {:.4} | {:.4} | {:.4} | {:.2} | {:.2} | {:.2} | {} |",
            r.index,
            r.speed_m_s,
            1e3 * r.delay_s,
            c.ls.gm_up_db,
            c.nl.gm_up_db,
            b.nl.gm_up_db,
            1e3 * c.ls.dm_s,
            1e3 * c.nl.dm_s,
            1e3 * b.nl.dm_s,
            c.margin_flights
        );
    }
    if std::env::args().any(|a| a == "--convergence") {
        println!("\n## JSBSim rate convergence (18.6 m/s, 63.2 ms, confirm)\n");
        println!("| JSBSim rate (Hz) | nl GM (dB) | nl DM (ms) | nl PM (deg) | ls GM (dB) | ls DM (ms) |");
        println!("|---:|---:|---:|---:|---:|---:|");
        for hz in [1000.0, 600.0, 400.0, 200.0] {
            let text = DEFAULT_SPEC
                .replace(
                    "jsbsim_rate_hz = 400.0  # convergence study: scripts/bench-margins.sh --convergence (README)",
                    &format!("jsbsim_rate_hz = {hz:.1}"),
                )
                .replace(
                    "speed_m_s = { min = 12.0, max = 25.0, points = 8 }",
                    "speed_m_s = 18.6",
                )
                .replace(
                    "delay_s = { min = 0.03, max = 0.15, points = 7 }",
                    "delay_s = 0.0632",
                );
            let spec = CampaignSpec::from_toml(&text, "bench")?;
            let eval = FlightEvaluator::new(&spec, "bench")?;
            let o = eval.evaluate(&expand(&spec)[0])?;
            println!(
                "| {hz:.0} | {:.4} | {:.2} | {:.3} | {:.4} | {:.2} |",
                o.nl.gm_up_db,
                1e3 * o.nl.dm_s,
                o.nl.pm_deg,
                o.ls.gm_up_db,
                1e3 * o.ls.dm_s
            );
        }
    }
    Ok(())
}
