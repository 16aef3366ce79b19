//! The detector's matrix-pencil fit (`lti::fit_modes`) on a probe-sized
//! record, with the randomized subspace (the default) and the full SVD, at
//! the detector's 50 Hz and at 25 Hz, side by side in one run:
//! `cargo run --release --example bench_fit_modes [NOISE]`
//! (scripts/bench-fit-modes.sh). The record: two channels over a 9.5 s
//! window (the detector's window of a 10 s probe), six damped modes from
//! 0.6 to 30 rad/s, a constant, and white noise of relative size NOISE
//! (default 1e-6, so that no order fits exactly and the order search
//! climbs as on the nonlinear aircraft).

use imcpitch::lti::{fit_modes, ModeFitOptions};

fn record(n: usize, noise: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let dt = 9.5 / n as f64;
    let modes = [
        (-0.3, 4.7),
        (-1.0, 12.0),
        (-3.0, 20.0),
        (-0.1, 0.6),
        (-5.0, 0.0),
        (-8.0, 30.0),
    ];
    let mut s = 12345u64;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s as f64 / u64::MAX as f64 - 0.5
    };
    let mut q = Vec::with_capacity(n);
    let mut u = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * dt;
        let (mut a, mut b) = (0.01, 0.0);
        for (i, (rate, w)) in modes.iter().enumerate() {
            let e = (rate * t).exp();
            a += (1.0 + i as f64) * e * (w * t + i as f64).cos();
            b += (0.5 + i as f64) * e * (w * t + 2.0 * i as f64).sin();
        }
        q.push(a + noise * rnd());
        u.push(b + noise * rnd());
    }
    (q, u, dt)
}

fn main() {
    let noise: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1e-6);
    const REPS: usize = 20;
    println!("| rate Hz | samples | subspace | ms per fit (best of {REPS}) | order | slowest mode rate 1/s | residual |");
    println!("|---|---|---|---|---|---|---|");
    for (hz, full) in [(50.0, true), (50.0, false), (25.0, true), (25.0, false)] {
        let n = (9.5 * hz) as usize;
        let (q, u, dt) = record(n, noise);
        let opts = ModeFitOptions {
            full_svd: full,
            ..ModeFitOptions::default()
        };
        let mut best = f64::INFINITY;
        let mut fit = None;
        for _ in 0..REPS {
            let t = std::time::Instant::now();
            let f = fit_modes(&[&q, &u], dt, &opts).expect("fit");
            best = best.min(t.elapsed().as_secs_f64());
            fit = Some(f);
        }
        let f = fit.expect("fitted");
        let slowest = f
            .modes
            .iter()
            .filter(|m| (m.omega_rad_s - 0.6).abs() < 0.05)
            .map(|m| m.rate_per_s)
            .next()
            .unwrap_or(f64::NAN);
        println!(
            "| {hz} | {n} | {} | {:.2} | {} | {slowest:.6} | {:.2e} |",
            if full { "full SVD" } else { "randomized" },
            best * 1e3,
            f.order,
            f.residual_rel
        );
    }
}
