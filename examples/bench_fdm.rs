//! Benchmark of the JSBSim wrapper: steps per second of
//!
//! - (a) a bare C++ `FGFDMExec::Run()` loop inside the shim (no checks),
//! - (b) the Rust loop that reads 3 properties and writes 1 per step through
//!   [`Handle`]s, with `Fdm::step` (state check after every step),
//! - (c) the same loop by property name (a lookup by name per access),
//!
//! measured side by side in one run, interleaved round by round, best round of
//! each. The goal of the issue is (b) within 3 % of (a).
//!
//! Run: `cargo run --release --example bench_fdm -- [model] [steps] [rounds] [root]`
//! (defaults: `c172x` from JSBSim's sample aircraft, 12000 steps at 120 Hz,
//! 7 rounds, root = `jsbsim_sys::SOURCE_ROOT`; pass `. ` as root for the
//! project's `aircraft/`). The model starts from its `reset01.xml` or
//! `reset00.xml` when it has one and is trimmed (full, else longitudinal)
//! when it can be. `scripts/bench-fdm.sh` runs it and keeps the output in
//! `results/`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use imcpitch::fdm::{props, Fdm, FdmError, TrimMode};

const DT_S: f64 = 1.0 / 120.0;

fn prepared(root: &Path, model: &str) -> Result<Fdm, FdmError> {
    let mut fdm = Fdm::new(root)?;
    fdm.load_model(model)?;
    let _ = fdm
        .load_ic(Path::new("reset01.xml"))
        .or_else(|_| fdm.load_ic(Path::new("reset00.xml")));
    fdm.set_dt(DT_S)?;
    fdm.run_ic()?;
    if fdm.has_property(props::SET_RUNNING) {
        fdm.set_by_name(props::SET_RUNNING, -1.0)?;
    }
    // Same start for every variant; an untrimmable model is timed as it is.
    let _ = fdm
        .trim(TrimMode::Full)
        .or_else(|_| fdm.trim(TrimMode::Longitudinal));
    Ok(fdm)
}

fn raw(root: &Path, model: &str, n: usize) -> Result<Duration, FdmError> {
    let mut fdm = prepared(root, model)?;
    let t = Instant::now();
    fdm.run_raw_loop(n)?;
    Ok(t.elapsed())
}

fn by_handle(root: &Path, model: &str, n: usize) -> Result<(Duration, f64), FdmError> {
    let mut fdm = prepared(root, model)?;
    let theta = fdm.handle(props::THETA_RAD)?;
    let q = fdm.handle(props::Q_RAD_SEC)?;
    let alt = fdm.handle(props::H_SL_FT)?;
    let de = fdm.handle(props::ELEVATOR_CMD_NORM)?;
    let de0 = fdm.get(&de)?;
    let theta0 = fdm.get(&theta)?;
    let mut sink = 0.0;
    let t = Instant::now();
    for _ in 0..n {
        let th = fdm.get(&theta)?;
        let qq = fdm.get(&q)?;
        sink += fdm.get(&alt)?;
        // A weak pitch damper keeps the loop a real closed loop.
        fdm.set(&de, de0 - 0.05 * (th - theta0) - 0.02 * qq)?;
        fdm.step()?;
    }
    Ok((t.elapsed(), sink))
}

fn by_name(root: &Path, model: &str, n: usize) -> Result<(Duration, f64), FdmError> {
    let mut fdm = prepared(root, model)?;
    let de0 = fdm.get_by_name(props::ELEVATOR_CMD_NORM)?;
    let theta0 = fdm.get_by_name(props::THETA_RAD)?;
    let mut sink = 0.0;
    let t = Instant::now();
    for _ in 0..n {
        let th = fdm.get_by_name(props::THETA_RAD)?;
        let qq = fdm.get_by_name(props::Q_RAD_SEC)?;
        sink += fdm.get_by_name(props::H_SL_FT)?;
        fdm.set_by_name(
            props::ELEVATOR_CMD_NORM,
            de0 - 0.05 * (th - theta0) - 0.02 * qq,
        )?;
        fdm.step()?;
    }
    Ok((t.elapsed(), sink))
}

fn main() -> Result<(), FdmError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let model = args.first().map_or("c172x", String::as_str).to_owned();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(12_000);
    let rounds: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(7);
    let root = args
        .get(3)
        .map_or_else(|| PathBuf::from(jsbsim_sys::SOURCE_ROOT), PathBuf::from);
    let root = root.as_path();
    imcpitch::fdm::initialize()?;

    let (mut best_a, mut best_b, mut best_c) = (Duration::MAX, Duration::MAX, Duration::MAX);
    let mut sink = 0.0;
    for _ in 0..rounds {
        best_a = best_a.min(raw(root, &model, n)?);
        let (d, s) = by_handle(root, &model, n)?;
        best_b = best_b.min(d);
        sink += s;
        let (d, s) = by_name(root, &model, n)?;
        best_c = best_c.min(d);
        sink += s;
    }
    let rate = |d: Duration| n as f64 / d.as_secs_f64();
    let us = |d: Duration| d.as_secs_f64() * 1e6 / n as f64;
    println!(
        "bench_fdm: JSBSim {} model {model}, {n} steps at dt = 1/120 s, best of {rounds} rounds",
        imcpitch::fdm::jsbsim_version()
    );
    println!("variant                                  steps/s     us/step  vs (a)");
    for (name, d) in [
        ("(a) C++ Run() loop in the shim", best_a),
        ("(b) Rust loop, 3 reads + 1 write, handles", best_b),
        ("(c) Rust loop, 3 reads + 1 write, by name", best_c),
    ] {
        println!(
            "{name:<42} {:>9.0} {:>9.3}  {:+.2} %",
            rate(d),
            us(d),
            (d.as_secs_f64() / best_a.as_secs_f64() - 1.0) * 100.0
        );
    }
    let per_access_ns = (best_c.as_secs_f64() - best_b.as_secs_f64()) / (4.0 * n as f64) * 1e9;
    println!("lookup by name costs about {per_access_ns:.0} ns per access over a handle");
    // Keep the reads alive.
    if !sink.is_finite() {
        println!("(non-finite sink)");
    }
    Ok(())
}
