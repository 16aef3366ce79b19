//! Campaign benchmark: flights/s and plant steps/s with 1 and 2 threads
//! (parallel efficiency), and the per-step cost of the closed loop
//! (autopilot + loop break + plant, through `fly`) against the raw plant loop
//! (the same plant stepped with a constant command, nothing else).
//!
//! ```text
//! cargo run --release --example bench_campaign -- [--plant linear|identified|physical] [--threads-max 2] [--skip-throughput]
//! ```
//!
//! Both halves run side by side in one process, so the ratios are measured
//! on the same machine state. Output: a Markdown table on stdout. On a
//! machine shared with other work the wall-clock efficiency understates the
//! scaling; the CPU seconds per run (from `/proc/self/stat`) show whether the
//! runs themselves slow down with a second thread (a ratio of 1 is perfect
//! scaling given free cores).

use imcpitch::campaign::{
    run_campaign, CampaignSpec, ExecOptions, FlightEvaluator, RunEvaluator, RunParams,
};
use imcpitch::flight::{JsbsimPlant, Plant, PlantKind, Reference};

/// Per-plant-step costs measured by [`step_cost_ns`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepCost {
    /// Bare `FGFDMExec::Run()` loop in C++ (JSBSim plants only), ns.
    jsbsim_raw_ns: Option<f64>,
    /// `Plant::step` with a constant command through the Rust API (FFI,
    /// command path, measurements), ns.
    plant_loop_ns: f64,
    /// The closed loop through `fly_with` (plus autopilot, loop break,
    /// envelope checks and trace), ns per plant step.
    closed_loop_ns: f64,
}

/// The cost per plant step (ns) of the raw plant loop (reset, then
/// `seconds` of steps at the trim command, nothing else) and of the closed
/// loop through `fly` (attitude hold: autopilot, loop break, envelope
/// checks, trace; from the difference of a `seconds` and a `2 seconds`
/// flight, so that the reset cancels), on the plant of `run` with its plant
/// replaced by `plant` as the evaluator builds it, and for a JSBSim plant
/// the bare C++ `FGFDMExec::Run()` loop. Each timing is the best of three
/// (the least disturbed by other processes on a shared machine).
fn step_cost_ns(
    eval: &FlightEvaluator,
    run: &RunParams,
    plant: PlantKind,
    seconds: f64,
) -> Result<StepCost, String> {
    const REPEATS: usize = 3;
    let p = RunParams {
        plant,
        ..run.clone()
    };
    let design = eval
        .design(p.scheme)
        .ok_or_else(|| format!("scheme {} was not designed", p.scheme.id()))?;
    let mut setup = eval.probe_setup(&p);
    let mut built = eval.built_plant(&setup)?;
    let plant = built.as_plant();
    let calm = Default::default();
    let n = (seconds * setup.options.plant_rate_hz).round() as u64;
    let mut raw = f64::INFINITY;
    for _ in 0..REPEATS {
        plant.reset(&calm).map_err(|e| e.to_string())?;
        let t1 = std::time::Instant::now();
        for _ in 0..n {
            plant
                .step(std::hint::black_box(0.0))
                .map_err(|e| e.to_string())?;
        }
        std::hint::black_box(plant.measure());
        raw = raw.min(t1.elapsed().as_secs_f64() / n as f64);
    }
    // Closed loop: flights of `seconds` and `2 seconds`; the difference of
    // their times over the difference of their steps cancels the reset
    // (trim restore, engine steady state) and the set-up.
    let mut ap = setup.autopilot(design).map_err(|e| e.to_string())?;
    setup.scenario.atmosphere = Default::default();
    setup.scenario.reference = Reference::Hold;
    let mut timed = |duration_s: f64| -> Result<(f64, u64), String> {
        setup.scenario.duration_s = duration_s;
        let t = std::time::Instant::now();
        let r = setup.fly(&mut *plant, &mut ap).map_err(|e| e.to_string())?;
        let el = t.elapsed().as_secs_f64();
        if let Some(f) = &r.trace.failure {
            return Err(format!("benchmark flight failed: {f}"));
        }
        Ok((el, r.plant_steps))
    };
    let (mut t1, mut t2, mut n1, mut n2) = (f64::INFINITY, f64::INFINITY, 0, 0);
    for _ in 0..REPEATS {
        let (a, na) = timed(seconds)?;
        let (b, nb) = timed(2.0 * seconds)?;
        (t1, t2, n1, n2) = (t1.min(a), t2.min(b), na, nb);
    }
    let closed = (t2 - t1) / (n2 - n1) as f64;
    // The bare C++ loop of FGFDMExec::Run() on the same trimmed aircraft.
    let jsbsim_raw_ns = match p.plant.hypothesis().filter(|_| p.plant.is_matched_wing()) {
        Some(h) => {
            let cfg = setup.jsbsim_config(h).map_err(|e| e.to_string())?;
            let mut jp = JsbsimPlant::new(&cfg).map_err(|e| e.to_string())?;
            let mut best = f64::INFINITY;
            for _ in 0..REPEATS {
                jp.reset(&calm).map_err(|e| e.to_string())?;
                let t = std::time::Instant::now();
                jp.fdm_mut()
                    .run_raw_loop(n as usize)
                    .map_err(|e| e.to_string())?;
                best = best.min(t.elapsed().as_secs_f64() / n as f64);
            }
            Some(best * 1e9)
        }
        None => None,
    };
    Ok(StepCost {
        jsbsim_raw_ns,
        plant_loop_ns: raw * 1e9,
        closed_loop_ns: closed * 1e9,
    })
}

fn spec_text(plant: &str) -> String {
    // 4 speeds (15, 18, 21, 24 m/s) x 3 delays = 12 runs: enough runs per
    // thread that the last run's tail does not dominate the 2-thread time.
    format!(
        r#"
name = "bench"
seed = 1
sampling = "grid"
schemes = ["imc-i"]
plants = ["{plant}"]
[flight]
scenario = "small"
duration_s = 6.0
autopilot_rate_hz = 200.0
jsbsim_rate_hz = 1000.0
[dispersions]
speed_m_s = {{ min = 15.0, max = 24.0, points = 4 }}
delay_s = {{ min = 0.04, max = 0.1, points = 3 }}
[margins]
enabled = true
"#
    )
}

/// CPU time (user + system) of this process so far, s, from
/// `/proc/self/stat` (Linux; clock ticks of 1/100 s). `None` elsewhere.
fn cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime, stime are 14, 15.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plant = arg("--plant").unwrap_or_else(|| "linear".into());
    let threads_max: usize = arg("--threads-max").map_or(Ok(2), |s| s.parse())?;
    let text = spec_text(&plant);
    let spec = CampaignSpec::from_toml(&text, "bench")?;
    let eval = FlightEvaluator::new(&spec, "bench")?;
    eval.check(&spec, "bench")?;
    let tmp = std::env::temp_dir().join(format!("imcpitch-bench-campaign-{}", std::process::id()));

    println!(
        "## Campaign throughput ({plant} plant, {} runs, margins on)\n",
        spec.total_runs()
    );
    println!("| threads | wall (s) | runs/s | flights/s | plant steps/s | parallel efficiency | CPU s/run | CPU s/run ratio vs 1 thread |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut base_cpu = None;
    let mut base_rate = None;
    let mut csv_ref: Option<Vec<u8>> = None;
    let skip = std::env::args().any(|a| a == "--skip-throughput");
    for threads in (1..=threads_max).filter(|_| !skip) {
        let dir = tmp.join(format!("t{threads}"));
        let opts = ExecOptions {
            threads: Some(threads),
            ..Default::default()
        };
        let c0 = cpu_s();
        let out = run_campaign(&spec, &text, "bench", &eval, &dir, &opts)?;
        let cpu_per_run = match (c0, cpu_s()) {
            (Some(a), Some(b)) => (b - a) / out.records.len() as f64,
            _ => f64::NAN,
        };
        let bc = *base_cpu.get_or_insert(cpu_per_run);
        let flights: u64 = out
            .records
            .iter()
            .map(|r| 1 + u64::from(r.margin_flights))
            .sum();
        let steps: u64 = out.records.iter().map(|r| r.plant_steps).sum();
        let rate = out.records.len() as f64 / out.wall_s;
        let base = *base_rate.get_or_insert(rate);
        println!(
            "| {threads} | {:.2} | {:.2} | {:.1} | {:.3e} | {:.1} % | {:.3} | {:.3} |",
            out.wall_s,
            rate,
            flights as f64 / out.wall_s,
            steps as f64 / out.wall_s,
            100.0 * rate / (base * threads as f64),
            cpu_per_run,
            cpu_per_run / bc
        );
        let csv = std::fs::read(&out.csv)?;
        match &csv_ref {
            None => csv_ref = Some(csv),
            Some(r) if *r != csv => return Err("runs.csv differs between thread counts".into()),
            Some(_) => {}
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);

    println!("\n## Per-step cost: closed loop vs raw plant loop ({plant} plant)\n");
    let plant_name = match plant.as_str() {
        "linear" => PlantKind::Linear,
        "identified" => PlantKind::Identified,
        _ => PlantKind::Physical,
    };
    // The nominal-speed run (18 m/s), attitude hold in calm air.
    let run = imcpitch::campaign::expand(&spec)
        .into_iter()
        .find(|r| r.speed_m_s == 18.0)
        .ok_or("no 18 m/s run in the bench grid")?;
    let c = step_cost_ns(&eval, &run, plant_name, 20.0)?;
    println!("| loop (18 m/s, trim, 20 s at 1 kHz; best of 3) | ns/step | overhead |");
    println!("|---|---:|---:|");
    let base = c.jsbsim_raw_ns.unwrap_or(c.plant_loop_ns);
    if let Some(raw) = c.jsbsim_raw_ns {
        println!("| bare FGFDMExec::Run() loop in C++ | {raw:.1} | - |");
    }
    println!(
        "| Plant::step at trim command (FFI, command path, measurements) | {:.1} | {:+.2} % |",
        c.plant_loop_ns,
        100.0 * (c.plant_loop_ns - base) / base
    );
    println!(
        "| fly: autopilot + loop break + plant + trace | {:.1} | {:+.2} % |",
        c.closed_loop_ns,
        100.0 * (c.closed_loop_ns - base) / base
    );
    Ok(())
}
