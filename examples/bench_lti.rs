//! Benchmark of the LTI primitives (issue 2): the margins of the delayed
//! second-order model `Q_d` [Paper, eq. (1)] and a 10 s closed-loop response
//! at 1 kHz with the exact delay inside the loop.
//!
//! Run: `cargo run --release --example bench_lti` (or `scripts/bench-linear.sh`).
//! Each case runs a warm-up, then `REPS` timed repetitions; the median and
//! the minimum per call are printed, measured side by side in one run.

use std::hint::black_box;
use std::time::Instant;

use imcpitch::lti::{
    all_margins, c2d, C2dMethod, DifferenceEquation, DiscreteBlock, LtiError, TransferFunction,
};

/// Times `f` `reps` times after `reps / 10 + 1` warm-up calls; returns (median, min) in seconds.
fn time_it(reps: usize, mut f: impl FnMut() -> f64) -> (f64, f64) {
    for _ in 0..reps / 10 + 1 {
        black_box(f());
    }
    let mut v: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            black_box(f());
            t0.elapsed().as_secs_f64()
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0])
}

fn report(name: &str, (med, min): (f64, f64)) {
    println!(
        "{name:<58} median {:>10.1} us   min {:>10.1} us",
        med * 1e6,
        min * 1e6
    );
}

fn main() -> Result<(), LtiError> {
    // Ref: [Paper, eq. (1)].
    let qd = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.0632)?;
    // A PI controller (1 + 0.02 s)/s, stable around Q_d (PM ~ 66 deg); it is
    // a test controller for timing, not one of the paper's designs.
    let pi = TransferFunction::from_descending(&[0.02, 1.0], &[1.0, 0.0], 0.0)?;
    let dt_s = 1e-3;
    let n_steps = 10_000; // 10 s at 1 kHz

    let m = all_margins(&qd, 1e-2, 1e3)?;
    println!(
        "Q_d margins on [1e-2, 1e3] rad/s: GM {:.3} dB at {:.3} rad/s, PM {:.2} deg at {:.3} rad/s, \
         DM {:.4} s, Ms {:.3}; {} gain / {} phase crossovers",
        m.gain_margin_db,
        m.w_pc_rad_s,
        m.phase_margin_deg,
        m.w_gc_rad_s,
        m.delay_margin_s,
        m.ms,
        m.gain_crossovers.len(),
        m.phase_crossovers.len()
    );
    report(
        "all_margins(Q_d, 1e-2..1e3 rad/s)",
        time_it(200, || {
            all_margins(&qd, 1e-2, 1e3).map_or(f64::NAN, |m| m.gain_margin)
        }),
    );
    let l = pi.series(&qd);
    report(
        "all_margins(PI * Q_d, 1e-2..1e3 rad/s)",
        time_it(200, || {
            all_margins(&l, 1e-2, 1e3).map_or(f64::NAN, |m| m.phase_margin_deg)
        }),
    );

    // Closed loop, state-space blocks with the exact fractional delay (63.2 samples).
    let mut c = DiscreteBlock::new(&pi, dt_s)?;
    let mut p = DiscreteBlock::new(&qd, dt_s)?;
    let mut y_end = 0.0;
    let t_block = time_it(100, || {
        c.reset();
        p.reset();
        let mut y = 0.0;
        for _ in 0..n_steps {
            y = p.output(0.0);
            let u = c.step(1.0 - y);
            p.advance(u);
        }
        y_end = y;
        y
    });
    report(
        "10 s closed loop at 1 kHz, DiscreteBlock (PI + Q_d, exact delay)",
        t_block,
    );
    println!(
        "  per step: {:.1} ns, y(10 s) = {y_end:.9}",
        t_block.0 / n_steps as f64 * 1e9
    );

    // The same loop with difference equations (c2d ZOH of both blocks).
    let cd = c2d(&pi, dt_s, C2dMethod::Zoh)?;
    let pd = c2d(&qd, dt_s, C2dMethod::Zoh)?;
    let mut ce = DifferenceEquation::new(&cd);
    let mut pe = DifferenceEquation::new(&pd);
    let t_de = time_it(100, || {
        ce.reset();
        pe.reset();
        let mut y = 0.0;
        for _ in 0..n_steps {
            y = pe.output(0.0);
            let u = ce.step(1.0 - y);
            pe.advance(u);
        }
        y
    });
    report(
        "10 s closed loop at 1 kHz, DifferenceEquation (c2d ZOH)",
        t_de,
    );
    report(
        "DiscreteBlock::new(Q_d, 1 ms) (matrix exponentials)",
        time_it(1000, || {
            DiscreteBlock::new(&qd, dt_s).map_or(f64::NAN, |b| b.dt_s())
        }),
    );
    Ok(())
}
