//! Benchmark of the identification (issue 25): a 10-minute log at 250 Hz
//! (150,000 samples) of the paper's `Q_d` (eq. (1), 63 ms delay) driven by
//! a multisine over 2-40 rad/s for the whole log, with 0.01 rad/s of white
//! gyro noise, identified
//!
//! - (a) from its CSV file: [`read_csv`] then [`identify`] (what
//!   `imcpitch identify` does, less the vehicle file);
//! - (b) from memory: [`identify`] alone;
//! - (c) the CSV read alone.
//!
//! The variants take turns, round by round, in one run; each is reported
//! by its best and its median round. The goal is (a) <= 1 s.
//!
//! Run: `cargo run --release --example bench_identify -- [rounds]`
//! (default 5); `scripts/bench-identify.sh` keeps the output in
//! `results/bench-identify.txt`.

use std::time::{Duration, Instant};

use imcpitch::design::models::identified_qd;
use imcpitch::identify::log::CsvColumns;
use imcpitch::identify::{identify, read_csv, Excitation, ExcitationKind, IdentifyOptions};
use imcpitch::lti::DiscreteBlock;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(5);
    let ts = 1.0 / 250.0;
    let n = 600 * 250;
    let exc = Excitation {
        kind: ExcitationKind::Multisine,
        amplitude_norm: 0.1,
        band_rad_s: [2.0, 40.0],
        start_s: 0.0,
        duration_s: 600.0,
    }
    .signal()?;
    let qd = identified_qd()?;
    let mut plant = DiscreteBlock::new(&qd, ts)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let noise = Normal::new(0.0, 0.01)?;
    let mut csv = String::from("t_s,elevon_plant_norm,q_meas_rad_s\n");
    for k in 0..n {
        let t = k as f64 * ts;
        let u = exc.value(t);
        let q = plant.output(0.0) + noise.sample(&mut rng);
        plant.advance(u);
        csv.push_str(&format!("{t},{u},{q}\n"));
    }
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("log.csv");
    std::fs::write(&path, csv)?;
    let cols = CsvColumns {
        time: "t_s".into(),
        input: "elevon_plant_norm".into(),
        output: "q_meas_rad_s".into(),
        ..CsvColumns::default()
    };
    let opts = IdentifyOptions::default();
    let log = read_csv(&path, &cols)?;
    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..rounds {
        let t0 = Instant::now();
        let l = read_csv(&path, &cols)?;
        let id = identify(&l, &opts)?;
        a.push(t0.elapsed());
        let t0 = Instant::now();
        let id2 = identify(&log, &opts)?;
        b.push(t0.elapsed());
        let t0 = Instant::now();
        let _ = read_csv(&path, &cols)?;
        c.push(t0.elapsed());
        assert_eq!(id.fit.parameters, id2.fit.parameters);
        last = Some(id);
    }
    let id = last.expect("at least one round");
    let p = id.fit.parameters;
    println!(
        "log: {n} samples at 250 Hz (600 s), segment {} samples, {} model evaluations",
        id.segment.end - id.segment.first,
        id.fit.evaluations
    );
    println!(
        "model: ({:.3} s + {:.3}) e^(-{:.3} s) / (s^2 + {:.3} s + {:.3}); truth (-106.2 s + 677) e^(-0.0632 s) / (s^2 + 13.69 s + 416.7)",
        p.b1, p.b0, p.delay_s, p.a1, p.a0
    );
    println!("| variant | best (s) | median (s) |");
    println!("| :-- | --: | --: |");
    for (name, v) in [
        ("(a) read CSV + identify", &mut a),
        ("(b) identify", &mut b),
        ("(c) read CSV", &mut c),
    ] {
        let best = *v.iter().min().expect("rounds");
        println!(
            "| {name} | {:.3} | {:.3} |",
            best.as_secs_f64(),
            median(v).as_secs_f64()
        );
    }
    println!("rayon threads: {}", rayon::current_num_threads());
    Ok(())
}
