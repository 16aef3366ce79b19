//! Identification from logged data (issue 25): the exact referee on known
//! transfer functions, the standard errors' coverage, and the log checks.

use imcpitch::identify::{
    identify, Excitation, ExcitationKind, FlightLog, HalfPlane, IdentifyOptions, SignalNames,
    Structure, StructureChoice,
};
use imcpitch::lti::{DiscreteBlock, TransferFunction};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// The response of `g` to the held command `u` sampled at `ts_s` (exact
/// ZOH with the fractional delay), plus white noise of `noise` std.
fn respond(g: &TransferFunction, ts_s: f64, u: &[f64], noise: f64, seed: u64) -> Vec<f64> {
    let mut b = DiscreteBlock::new(g, ts_s).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = Normal::new(0.0, 1.0).unwrap();
    u.iter()
        .map(|&uk| {
            let y = b.output(0.0);
            b.advance(uk);
            y + noise * n.sample(&mut rng)
        })
        .collect()
}

fn excitation(kind: ExcitationKind, band: [f64; 2], duration_s: f64) -> Excitation {
    Excitation {
        kind,
        amplitude_norm: 0.1,
        band_rad_s: band,
        start_s: 1.0,
        duration_s,
    }
}

fn log_of(ts_s: f64, u: Vec<f64>, y: Vec<f64>) -> FlightLog {
    FlightLog {
        origin: "referee".into(),
        names: SignalNames {
            time: "t_s".into(),
            input: "u".into(),
            output: "q".into(),
            ..SignalNames::default()
        },
        time_s: (0..u.len()).map(|k| k as f64 * ts_s).collect(),
        input: u,
        output: y,
        airspeed_m_s: None,
        altitude_m: None,
        pitch_rad: None,
    }
}

fn command(e: &Excitation, ts_s: f64, tail_s: f64) -> Vec<f64> {
    let s = e.signal().unwrap();
    let n = ((s.stop_s() + tail_s) / ts_s).round() as usize;
    (0..n).map(|k| s.value(k as f64 * ts_s)).collect()
}

/// The paper's eq. (1) with a delay on the millisecond grid, noise-free,
/// recovered to the solver's tolerance.
#[test]
fn r25_the_papers_model_is_recovered_exactly_from_a_noise_free_multisine() {
    let ts = 0.005;
    let truth =
        TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.063).unwrap();
    let e = excitation(ExcitationKind::Multisine, [2.0, 40.0], 20.0);
    let u = command(&e, ts, 2.0);
    let y = respond(&truth, ts, &u, 0.0, 0);
    let id = identify(&log_of(ts, u, y), &IdentifyOptions::default()).unwrap();
    let p = id.fit.parameters;
    eprintln!("{p:?} {:?} {}", id.fit.std_errors, id.structure_rule);
    assert_eq!(id.fit.structure, Structure::Zero);
    for (got, want) in [(p.b1, -106.2), (p.b0, 677.0), (p.a1, 13.69), (p.a0, 416.7)] {
        assert!((got - want).abs() < 1e-6 * want.abs(), "{got} vs {want}: {p:?}");
    }
    assert!((p.delay_s - 0.063).abs() < 1e-12, "{p:?}");
    assert!((id.fit.delay_continuous_s - 0.063).abs() < 1e-6, "{}", id.fit.delay_continuous_s);
    assert!(id.nrmse_holdout < 1e-6, "{}", id.nrmse_holdout);
    let z = id.zero.unwrap();
    assert_eq!(z.half_plane, HalfPlane::Right);
    assert!((z.zero_rad_s - 677.0 / 106.2).abs() < 1e-6);
}
