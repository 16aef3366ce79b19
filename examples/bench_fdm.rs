//! Benchmark of the JSBSim wrapper: steps per second of
//!
//! - (a) a bare C++ `FGFDMExec::Run()` loop inside the shim (no checks),
//! - (b) the Rust loop that reads 3 properties and writes 1 per step through
//!   [`Handle`]s, with `Fdm::step` (state check after every step),
//! - (c) the same loop by property name (a lookup by name per access),
//!
//! measured side by side in one run: the three variants take turns, chunk by
//! chunk, on one flight (same flight condition, same machine load), and each
//! is reported by its best and its median chunk. The goal of the issue is (b)
//! within 3 % of (a).
//!
//! Run: `cargo run --release --example bench_fdm -- [model] [chunk] [rounds] [root]`
//! (defaults: `c172x` from JSBSim's sample aircraft at dt = 1/120 s, chunks of
//! 200 steps, 150 rounds, root = `jsbsim_sys::SOURCE_ROOT`; pass `.` as root
//! for the project's `aircraft/`). The model starts from its `reset01.xml` or
//! `reset00.xml` when it has one and is trimmed (full, else longitudinal) when
//! it can be. `scripts/bench-fdm.sh` runs it and keeps the output in
//! `results/`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use imcpitch::fdm::{props, Fdm, FdmError, Handle, TrimMode};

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

/// Handles of the 3 reads and the 1 write of variants (b) and (c).
struct Loop {
    theta: Handle,
    q: Handle,
    alt: Handle,
    de: Handle,
    theta0: f64,
    de0: f64,
}

impl Loop {
    /// A weak pitch damper: keeps the loop a real closed loop.
    fn law(&self, th: f64, q: f64) -> f64 {
        self.de0 - 0.05 * (th - self.theta0) - 0.02 * q
    }
}

/// (a): `n` bare `Run()` calls in C++.
fn chunk_raw(fdm: &mut Fdm, n: usize) -> Result<Duration, FdmError> {
    let t = Instant::now();
    fdm.run_raw_loop(n)?;
    Ok(t.elapsed())
}

/// (b): 3 reads + 1 write through handles, then `step()`, `n` times.
fn chunk_handles(fdm: &mut Fdm, l: &Loop, n: usize, sink: &mut f64) -> Result<Duration, FdmError> {
    let t = Instant::now();
    for _ in 0..n {
        let th = fdm.get(&l.theta)?;
        let q = fdm.get(&l.q)?;
        *sink += fdm.get(&l.alt)?;
        fdm.set(&l.de, l.law(th, q))?;
        fdm.step()?;
    }
    Ok(t.elapsed())
}

/// (c): the same by property name.
fn chunk_names(fdm: &mut Fdm, l: &Loop, n: usize, sink: &mut f64) -> Result<Duration, FdmError> {
    let t = Instant::now();
    for _ in 0..n {
        let th = fdm.get_by_name(props::THETA_RAD)?;
        let q = fdm.get_by_name(props::Q_RAD_SEC)?;
        *sink += fdm.get_by_name(props::H_SL_FT)?;
        fdm.set_by_name(props::ELEVATOR_CMD_NORM, l.law(th, q))?;
        fdm.step()?;
    }
    Ok(t.elapsed())
}

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() -> Result<(), FdmError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let model = args.first().map_or("c172x", String::as_str).to_owned();
    let chunk: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let rounds: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(150);
    let root = args
        .get(3)
        .map_or_else(|| PathBuf::from(jsbsim_sys::SOURCE_ROOT), PathBuf::from);
    imcpitch::fdm::initialize()?;

    // One flight; the three variants take turns on it chunk by chunk, so they
    // see the same flight condition and the same machine load.
    let mut fdm = prepared(&root, &model)?;
    let l = Loop {
        theta: fdm.handle(props::THETA_RAD)?,
        q: fdm.handle(props::Q_RAD_SEC)?,
        alt: fdm.handle(props::H_SL_FT)?,
        de: fdm.handle(props::ELEVATOR_CMD_NORM)?,
        theta0: fdm.get_by_name(props::THETA_RAD)?,
        de0: fdm.get_by_name(props::ELEVATOR_CMD_NORM)?,
    };
    let mut sink = 0.0;
    // Warm-up (caches, branch predictors, page faults).
    chunk_handles(&mut fdm, &l, 10 * chunk, &mut sink)?;
    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        a.push(chunk_raw(&mut fdm, chunk)?);
        b.push(chunk_handles(&mut fdm, &l, chunk, &mut sink)?);
        c.push(chunk_names(&mut fdm, &l, chunk, &mut sink)?);
    }
    let best = |v: &[Duration]| v.iter().copied().min().unwrap_or(Duration::MAX);
    let (ba, bb, bc) = (best(&a), best(&b), best(&c));
    let (ma, mb, mc) = (median(&mut a), median(&mut b), median(&mut c));
    let rate = |d: Duration| chunk as f64 / d.as_secs_f64();
    let us = |d: Duration| d.as_secs_f64() * 1e6 / chunk as f64;
    let rel = |d: Duration, r: Duration| (d.as_secs_f64() / r.as_secs_f64() - 1.0) * 100.0;
    println!(
        "bench_fdm: JSBSim {} model {model}, dt = 1/120 s, {rounds} rounds of {chunk} steps \
         per variant, interleaved on one flight ({:.0} s simulated)",
        imcpitch::fdm::jsbsim_version(),
        fdm.sim_time_s()
    );
    println!("variant                                    best steps/s  us/step  vs (a) | median us/step  vs (a)");
    for (name, bd, md) in [
        ("(a) C++ Run() loop in the shim", ba, ma),
        ("(b) Rust loop, 3 reads + 1 write, handles", bb, mb),
        ("(c) Rust loop, 3 reads + 1 write, by name", bc, mc),
    ] {
        println!(
            "{name:<42} {:>12.0} {:>8.3} {:>+7.2} % | {:>14.3} {:>+7.2} %",
            rate(bd),
            us(bd),
            rel(bd, ba),
            us(md),
            rel(md, ma)
        );
    }
    let per_access_ns = (bc.as_secs_f64() - bb.as_secs_f64()) / (4.0 * chunk as f64) * 1e9;
    println!(
        "lookup by name costs about {per_access_ns:.0} ns per access over a handle (best chunks)"
    );
    if !sink.is_finite() {
        println!("(non-finite sink)");
    }
    Ok(())
}
