//! Benchmark of one closed-loop flight: JSBSim steps per second of
//!
//! - (a) a bare C++ `FGFDMExec::Run()` loop in the shim, on the same trimmed
//!   aircraft (the raw JSBSim figure of the fdm benchmark, here for the
//!   project's flying wing at 1 kHz);
//! - (b) the plant alone: [`JsbsimPlant::step`] with a zero command (delay
//!   line, lag, one property write, one `Run()` with the wrapper's state check,
//!   one property read);
//! - (c) the whole 10 s flight: [`fly`] of IMC-i on the paper's step with
//!   the airspeed hold (autopilot at 200 Hz, five plant steps per tick,
//!   measurement reads, envelope checks, trace recording), reset included;
//! - (c - r) the same flight without its reset: (c) less (r), the time of
//!   one [`Plant::reset`] (trim restored, RunIC repeated until the
//!   accelerations repeat, engines started afresh), timed on its own each
//!   round: the flight loop's per-step cost, which the raw loop (a) is the
//!   floor of;
//! - (d) the same flight on the linear plant, for scale.
//!
//! The variants take turns, round by round, in one run (same machine load);
//! each is reported by its best and its median round.
//!
//! Run: `cargo run --release --example bench_flight -- [rounds]` (default 15);
//! `scripts/bench-flight.sh` keeps the output in `results/bench-flight.txt`.

use std::time::{Duration, Instant};

use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::design::models::identified_qd;
use imcpitch::design::{design_scheme, DesignParameters, Scheme};
use imcpitch::flight::{
    fly, Atmosphere, JsbsimConfig, JsbsimPlant, LinearPlant, Plant, ScenarioKind, ThrottleMode,
};

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(15);
    let qd = identified_qd()?;
    let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default())?;
    let mut ap = Autopilot::new(&design, &AutopilotConfig::default())?;
    let cfg = JsbsimConfig {
        throttle: ThrottleMode::airspeed_hold(),
        ..JsbsimConfig::default()
    };
    let mut plant = JsbsimPlant::new(&cfg)?;
    let mut linear = LinearPlant::new(&qd, cfg.delay_s, 1.0 / cfg.rate_hz)?;
    let sc = ScenarioKind::PaperStep.scenario();
    let n_steps = (sc.duration_s * cfg.rate_hz).round() as usize;
    let calm = Atmosphere::default();

    let (mut a, mut b, mut c, mut d, mut r) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut sink = 0.0;
    for _ in 0..rounds {
        let t = Instant::now();
        plant.reset(&calm)?;
        r.push(t.elapsed());
        let t = Instant::now();
        plant.fdm_mut().run_raw_loop(n_steps)?;
        a.push(t.elapsed());

        plant.reset(&calm)?;
        let t = Instant::now();
        for _ in 0..n_steps {
            plant.step(0.0)?;
        }
        sink += plant.measure().q_rad_s;
        b.push(t.elapsed());

        let t = Instant::now();
        let tr = fly(&mut plant, &mut ap, &sc)?;
        c.push(t.elapsed());
        assert!(tr.completed(), "{:?}", tr.failure);
        sink += tr.theta_rad[tr.len() - 1];

        let t = Instant::now();
        let tr = fly(&mut linear, &mut ap, &sc)?;
        d.push(t.elapsed());
        sink += tr.theta_rad[tr.len() - 1];
    }
    let best = |v: &[Duration]| v.iter().copied().min().unwrap_or(Duration::MAX);
    let rate = |t: Duration| n_steps as f64 / t.as_secs_f64();
    let (ba, bb, bc, bd, br) = (best(&a), best(&b), best(&c), best(&d), best(&r));
    let (ma, mb, mc, md, mr) = (
        median(&mut a),
        median(&mut b),
        median(&mut c),
        median(&mut d),
        median(&mut r),
    );
    println!(
        "bench_flight: JSBSim {} model imcwing-identified at {} Hz, {} s flights ({} steps), best / median of {} rounds",
        imcpitch::fdm::jsbsim_version(),
        cfg.rate_hz,
        sc.duration_s,
        n_steps,
        rounds
    );
    println!("variant                                            steps/s (best)  us/step  vs (a) | steps/s (median)  vs (a)");
    for (name, bt, mt) in [
        ("(a) C++ Run() loop, no checks", ba, ma),
        ("(b) JsbsimPlant::step loop (command path + checks)", bb, mb),
        ("(c) fly(): IMC-i 10 s paper step, airspeed hold", bc, mc),
        (
            "(c - r) fly() without its reset",
            bc.saturating_sub(br),
            mc.saturating_sub(mr),
        ),
        ("(d) fly(): same flight on the linear plant", bd, md),
    ] {
        println!(
            "{name:<50} {:>14.0} {:>8.3} {:>+7.1} % | {:>16.0} {:>+7.1} %",
            rate(bt),
            1e6 * bt.as_secs_f64() / n_steps as f64,
            100.0 * (bt.as_secs_f64() / ba.as_secs_f64() - 1.0),
            rate(mt),
            100.0 * (mt.as_secs_f64() / ma.as_secs_f64() - 1.0),
        );
    }
    println!(
        "one 10 s flight: {:.1} ms (best), {:.1} ms (median); linear plant {:.2} ms",
        1e3 * bc.as_secs_f64(),
        1e3 * mc.as_secs_f64(),
        1e3 * bd.as_secs_f64()
    );
    println!(
        "(r) one reset of the JSBSim plant: {:.2} ms (best), {:.2} ms (median)",
        1e3 * br.as_secs_f64(),
        1e3 * mr.as_secs_f64()
    );
    println!(
        "fly() without its reset against the raw loop (a): {:.3} (best), {:.3} (median) of its step rate",
        ba.as_secs_f64() / bc.saturating_sub(br).as_secs_f64(),
        ma.as_secs_f64() / mc.saturating_sub(mr).as_secs_f64()
    );
    if !sink.is_finite() {
        println!("(non-finite sink)");
    }
    Ok(())
}
