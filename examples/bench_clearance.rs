//! Clearance benchmark (issue 24, item 4): the dense grid's worst measured
//! margins against a worst-case search over the same box, side by side in
//! one run.
//!
//! ```text
//! cargo run --release --example bench_clearance -- \
//!     [--plant identified] [--axes speed_m_s,delay_s,cg_pct,iyy_pct] [--points 5] \
//!     [--seeds 10] [--fraction 0.05] [--method cmaes|bayesian|random] [--start centre|vertices]
//!     [--objectives nl_dm_s:0.001,nl_gm_up_db:0.05]
//!     [--threads 2] [--out DIR]
//! ```
//!
//! 1. The grid: every axis of `--axes` at `--points` values over its range
//!    (the table in [`RANGES`]), flown as an ordinary campaign into
//!    `DIR/grid` (resumed when it is there already). Its worst measured
//!    delay margin `nl_dm_s` and upper gain margin `nl_gm_up_db` are the
//!    references.
//! 2. For each seed and objective, a `[search]` of the same box with a
//!    budget of `--fraction` of the grid's runs, into
//!    `DIR/search-<objective>-<seed>`. A search *reaches* the grid's worst
//!    when its worst so far is at most the grid's plus the tolerance (1 ms,
//!    0.05 dB); the runs it took are read from its history.
//!
//! Output: a Markdown table on stdout and in `DIR/bench.md` (grid against
//! search: worst value, runs, wall time; successes out of the seeds, mean
//! and median runs to reach), `DIR/bench.json`.
//!
//! The margins are measured with a finer confirmation than the default
//! (0.5 ms, 0.02 dB), so that the resolution is below the tolerances.

use std::path::{Path, PathBuf};
use std::time::Instant;

use imcpitch::campaign::run::record::Value;
use imcpitch::campaign::search::run_search;
use imcpitch::campaign::{run_campaign, CampaignSpec, ExecOptions, FlightEvaluator, RunRecord};

/// The box's axes: name, range. The speeds stay inside the paper's
/// vehicle's envelope at trim throttle (12 m/s loses speed, see the default
/// campaign's summary).
const RANGES: [(&str, f64, f64); 6] = [
    ("speed_m_s", 14.0, 24.0),
    ("delay_s", 0.03, 0.15),
    ("mass_pct", -10.0, 10.0),
    ("cg_pct", -5.0, 5.0),
    ("iyy_pct", -20.0, 20.0),
    ("elevon_effectiveness_pct", -20.0, 20.0),
];

/// The default objectives and their tolerances (`--objectives
/// column:tolerance,...` names others: any numeric `runs.csv` column,
/// minimised).
const OBJECTIVES: [(&str, f64); 2] = [("nl_dm_s", 1e-3), ("nl_gm_up_db", 0.05)];

/// The unit of a column, read from its name's suffix.
fn unit_of(column: &str) -> &'static str {
    if column.ends_with("_db") {
        "dB"
    } else if column.ends_with("_deg") {
        "deg"
    } else if column.ends_with("_s") {
        "s"
    } else {
        ""
    }
}

fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn spec_text(plant: &str, axes: &[&str], points: usize, search: &str) -> String {
    let mut disp = String::new();
    for a in axes {
        let (_, lo, hi) = RANGES
            .iter()
            .find(|(n, _, _)| n == a)
            .unwrap_or_else(|| panic!("unknown axis {a} (known: {RANGES:?})"));
        disp.push_str(&format!(
            "{a} = {{ min = {lo}, max = {hi}, points = {points} }}\n"
        ));
    }
    format!(
        r#"
name = "bench-clearance"
seed = 24
sampling = "grid"
schemes = ["imc-i"]
plants = ["{plant}"]
[flight]
scenario = "small"
duration_s = 6.0
jsbsim_rate_hz = 400.0
[dispersions]
{disp}
[margins]
enabled = true
disk = false
confirm_delay_s = 0.0005
confirm_gain_db = 0.02
{search}
"#
    )
}

fn worst(rows: &[RunRecord], column: &str) -> Option<(f64, u64)> {
    rows.iter()
        .filter_map(|r| {
            let mut v = f64::NAN;
            r.visit(|name, value| {
                if let (true, Value::Number(x)) = (name == column, value) {
                    v = x;
                }
            });
            let v = r.counted(column, v);
            v.is_finite().then_some((v, r.index))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> anyhow::Result<()> {
    let plant = arg("--plant").unwrap_or_else(|| "identified".into());
    let axes_arg = arg("--axes").unwrap_or_else(|| "speed_m_s,delay_s,cg_pct,iyy_pct".into());
    let axes: Vec<&str> = axes_arg.split(',').map(str::trim).collect();
    let points: usize = arg("--points").map_or(Ok(5), |s| s.parse())?;
    let seeds: u64 = arg("--seeds").map_or(Ok(10), |s| s.parse())?;
    let fraction: f64 = arg("--fraction").map_or(Ok(0.05), |s| s.parse())?;
    let method = arg("--method").unwrap_or_else(|| "cmaes".into());
    let start = arg("--start").unwrap_or_else(|| "centre".into());
    let threads: Option<usize> = arg("--threads").map(|s| s.parse()).transpose()?;
    let out = PathBuf::from(arg("--out").unwrap_or_else(|| "target/bench-clearance".into()));
    std::fs::create_dir_all(&out)?;
    let opts = |resume: bool| ExecOptions {
        threads,
        resume,
        ..Default::default()
    };

    // 1. The grid.
    let text = spec_text(&plant, &axes, points, "");
    let mut spec = CampaignSpec::from_toml(&text, "bench-clearance.toml")?;
    spec.load_vehicle("bench-clearance.toml")?;
    let eval = FlightEvaluator::new(&spec, "bench-clearance.toml")?;
    let grid_dir = out.join("grid");
    let resume = grid_dir.join("manifest.json").exists();
    let t0 = Instant::now();
    let grid = run_campaign(
        &spec,
        &text,
        "bench-clearance.toml",
        &eval,
        &grid_dir,
        &opts(resume),
    )?;
    let grid_wall = t0.elapsed().as_secs_f64();
    let n_grid = grid.records.len();
    let budget = ((fraction * n_grid as f64).floor() as usize).max(1);
    eprintln!(
        "grid: {n_grid} runs ({} flown now) in {grid_wall:.1} s; search budget {budget} runs",
        grid.computed
    );
    let rows = grid.records.clone();
    drop(grid);

    let mut md = format!(
        "# Clearance benchmark\n\nPlant `{plant}`, box {} at {points} points each ({n_grid} grid runs); search `{method}` from the {start}, budget {budget} runs ({:.1} % of the grid), {seeds} seeds.\n\n",
        axes.join(" x "),
        100.0 * budget as f64 / n_grid as f64
    );
    md.push_str("| objective | grid worst | grid run | grid runs | grid time (s) | searches reaching it (tol) | runs to reach: mean | median | search worst (best seed) | search time per seed (s) |\n");
    md.push_str("| :-- | --: | --: | --: | --: | --: | --: | --: | --: | --: |\n");
    let mut json = serde_json::json!({
        "plant": plant, "axes": axes, "points": points, "grid_runs": n_grid,
        "grid_wall_s": grid_wall, "budget_runs": budget, "method": method, "start": start, "seeds": seeds,
        "objectives": []
    });
    let objectives: Vec<(String, f64)> = match arg("--objectives") {
        None => OBJECTIVES
            .iter()
            .map(|&(o, t)| (o.to_string(), t))
            .collect(),
        Some(list) => list
            .split(',')
            .map(|item| {
                let (o, t) = item.split_once(':').ok_or_else(|| {
                    anyhow::anyhow!("--objectives: {item} is not column:tolerance")
                })?;
                Ok((o.trim().to_string(), t.trim().parse::<f64>()?))
            })
            .collect::<anyhow::Result<_>>()?,
    };
    for (objective, tol) in &objectives {
        let (objective, tol, unit) = (objective.as_str(), *tol, unit_of(objective));
        let Some((gw, gi)) = worst(&rows, objective) else {
            md.push_str(&format!(
                "| `{objective}` | none measured | | {n_grid} | {grid_wall:.0} | | | | | |\n"
            ));
            continue;
        };
        let mut reached = Vec::new();
        let mut best = f64::INFINITY;
        let mut wall = 0.0;
        let mut per_seed = Vec::new();
        for seed in 0..seeds {
            let search = format!(
                "[search]\nobjective = \"{objective}\"\ngoal = \"min\"\nbudget_runs = {budget}\nmethod = \"{method}\"\nstart = \"{start}\"\nseed = {seed}\n"
            );
            let text = spec_text(&plant, &axes, points, &search);
            let mut spec = CampaignSpec::from_toml(&text, "bench-clearance.toml")?;
            spec.load_vehicle("bench-clearance.toml")?;
            let dir: PathBuf = match (method.as_str(), start.as_str()) {
                ("cmaes", "centre") => out.join(format!("search-{objective}-{seed}")),
                ("cmaes", _) => out.join(format!("search-{objective}-{start}-{seed}")),
                _ => out.join(format!("search-{objective}-{method}-{seed}")),
            };
            let resume = dir.join("manifest.json").exists();
            let t = Instant::now();
            let s = run_search(
                &spec,
                &text,
                "bench-clearance.toml",
                &eval,
                &dir,
                &opts(resume),
            )?;
            let dt = t.elapsed().as_secs_f64();
            wall += dt;
            let hist = &s.report.searches[0].history;
            // The worst measured so far after each run (missing values are
            // not margins: the grid's reference is measured too).
            let mut so_far = f64::INFINITY;
            let mut hit = None;
            for h in hist {
                if h.value.0.is_finite() {
                    so_far = so_far.min(h.value.0);
                }
                if hit.is_none() && so_far <= gw + tol {
                    hit = Some(h.run);
                }
            }
            best = best.min(so_far);
            if let Some(r) = hit {
                reached.push(r as f64);
            }
            per_seed.push(serde_json::json!({"seed": seed, "worst": so_far, "runs_to_reach": hit, "wall_s": dt}));
            eprintln!("{objective} seed {seed}: worst {so_far} (grid {gw}), reached at {hit:?}, {dt:.1} s");
        }
        let mean = reached.iter().sum::<f64>() / reached.len().max(1) as f64;
        let med = median(&mut reached.clone());
        md.push_str(&format!(
            "| `{objective}` | {gw:.5} {unit} | {gi} | {n_grid} | {grid_wall:.0} | {} of {seeds} ({tol} {unit}) | {} | {} | {best:.5} {unit} | {:.0} |\n",
            reached.len(),
            if reached.is_empty() { "-".into() } else { format!("{mean:.1}") },
            if reached.is_empty() { "-".into() } else { format!("{med:.1}") },
            wall / seeds.max(1) as f64
        ));
        if let Some(v) = json["objectives"].as_array_mut() {
            v.push(serde_json::json!({
                "objective": objective, "tolerance": tol, "grid_worst": gw, "grid_worst_run": gi,
                "reached": reached.len(), "mean_runs_to_reach": mean, "median_runs_to_reach": med,
                "search_best": best, "per_seed": per_seed
            }));
        }
    }
    md.push_str("\nTimes are wall-clock on this machine (shared); the grid's time is for the runs flown in this session.\n");
    print!("{md}");
    write(&out.join("bench.md"), md.as_bytes())?;
    write(
        &out.join("bench.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    std::fs::write(path, bytes)?;
    Ok(())
}
