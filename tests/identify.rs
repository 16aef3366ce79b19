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
// Regression test from issue 25.
fn the_papers_model_is_recovered_exactly_from_a_noise_free_multisine() {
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
        assert!(
            (got - want).abs() < 1e-6 * want.abs(),
            "{got} vs {want}: {p:?}"
        );
    }
    assert!((p.delay_s - 0.063).abs() < 1e-12, "{p:?}");
    assert!(
        (id.fit.delay_continuous_s - 0.063).abs() < 1e-6,
        "{}",
        id.fit.delay_continuous_s
    );
    assert!(id.nrmse_holdout < 1e-6, "{}", id.nrmse_holdout);
    let z = id.zero.unwrap();
    assert_eq!(z.half_plane, HalfPlane::Right);
    assert!((z.zero_rad_s - 677.0 / 106.2).abs() < 1e-6);
}

/// Any stable second-order model with a real zero on either side and a
/// delay on the millisecond grid, noise-free, from a chirp over its band:
/// recovered to the solver's tolerance (a seeded family).
#[test]
// Regression test from issue 25.
fn a_seeded_family_of_models_is_recovered_exactly() {
    use rand::Rng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
    let ts = 0.01;
    for case in 0..6 {
        let wn: f64 = rng.gen_range(3.0..25.0);
        let zeta: f64 = rng.gen_range(0.25..0.9);
        let z: f64 = rng.gen_range(0.4..3.0) * wn * if case % 2 == 0 { 1.0 } else { -1.0 };
        let gain: f64 = rng.gen_range(0.5..3.0);
        let delay = (rng.gen_range(0.0..0.1_f64) * 1000.0).round() / 1000.0;
        // (1 - s/z) gain wn^2 / (s^2 + 2 zeta wn s + wn^2).
        let (b0, b1) = (gain * wn * wn, -gain * wn * wn / z);
        let (a1, a0) = (2.0 * zeta * wn, wn * wn);
        let truth = TransferFunction::from_descending(&[b1, b0], &[1.0, a1, a0], delay).unwrap();
        let band = [0.1 * wn, 2.0 * wn];
        let e = excitation(ExcitationKind::Chirp, band, 60.0 / wn * 6.0);
        let u = command(&e, ts, 2.0);
        let y = respond(&truth, ts, &u, 0.0, 0);
        let id = identify(&log_of(ts, u, y), &IdentifyOptions::default()).unwrap();
        let p = id.fit.parameters;
        for (got, want) in [(p.b1, b1), (p.b0, b0), (p.a1, a1), (p.a0, a0)] {
            assert!(
                (got - want).abs() < 1e-5 * want.abs(),
                "case {case}: {got} vs {want}: {p:?} truth {truth:?}"
            );
        }
        assert!(
            (p.delay_s - delay).abs() < 1e-12,
            "case {case}: {p:?} {delay}"
        );
        let zero = id.zero.unwrap();
        let want = if z > 0.0 {
            HalfPlane::Right
        } else {
            HalfPlane::Left
        };
        assert_eq!(zero.half_plane, want, "case {case}");
    }
}

/// With white measurement noise the standard errors describe the spread
/// of the estimates: over seeds, every estimate within 4 standard errors
/// of the truth and the normalised errors' RMS near one.
#[test]
// Regression test from issue 25.
fn with_noise_the_standard_errors_cover_the_truth() {
    let ts = 0.005;
    let truth =
        TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.063).unwrap();
    let e = excitation(ExcitationKind::Multisine, [2.0, 40.0], 20.0);
    let u = command(&e, ts, 2.0);
    let mut z2 = Vec::new();
    for seed in 0..8 {
        let y = respond(&truth, ts, &u, 0.02, seed);
        let id = identify(&log_of(ts, u.clone(), y), &IdentifyOptions::default()).unwrap();
        let p = id.fit.parameters;
        let se = id.fit.std_errors;
        // White residuals: the coloured correction changes little.
        let c = id.fit.std_errors_coloured;
        for (w, c) in [(se.b1, c.b1), (se.b0, c.b0), (se.a1, c.a1), (se.a0, c.a0)] {
            assert!(
                (0.8..1.25).contains(&(c / w)),
                "seed {seed}: coloured {c} vs white {w}"
            );
        }
        for (name, got, want, s) in [
            ("b1", p.b1, -106.2, se.b1),
            ("b0", p.b0, 677.0, se.b0),
            ("a1", p.a1, 13.69, se.a1),
            ("a0", p.a0, 416.7, se.a0),
            ("delay", id.fit.delay_continuous_s, 0.063, se.delay_s),
        ] {
            let z = (got - want) / s;
            assert!(
                z.abs() < 4.0,
                "seed {seed} {name}: {got} vs {want}, se {s}, z {z}"
            );
            z2.push(z * z);
        }
    }
    let rms = (z2.iter().sum::<f64>() / z2.len() as f64).sqrt();
    assert!((0.6..1.5).contains(&rms), "normalised error RMS {rms}");
}

/// With coloured measurement noise (first-order autoregressive, pole 0.95
/// per 5 ms sample: a correlation time of 0.1 s, as turbulence gives) the
/// white-residual standard errors are optimistic and the coloured ones
/// describe the spread: over seeds, the normalised errors' RMS near one
/// with the coloured ones, far above it with the white ones.
#[test]
// Regression test from issue 25 (colour-corrected standard errors).
fn with_coloured_noise_the_coloured_standard_errors_cover_the_truth() {
    let ts = 0.005;
    let truth =
        TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.063).unwrap();
    let e = excitation(ExcitationKind::Multisine, [2.0, 40.0], 20.0);
    let u = command(&e, ts, 2.0);
    let clean = respond(&truth, ts, &u, 0.0, 0);
    let (phi, sigma) = (0.95f64, 0.02);
    let (mut z2_coloured, mut z2_white) = (Vec::new(), Vec::new());
    for seed in 0..8 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(100 + seed);
        let n = Normal::new(0.0, sigma * (1.0 - phi * phi).sqrt()).unwrap();
        let mut v = 0.0;
        let y: Vec<f64> = clean
            .iter()
            .map(|c| {
                v = phi * v + n.sample(&mut rng);
                c + v
            })
            .collect();
        let id = identify(&log_of(ts, u.clone(), y), &IdentifyOptions::default()).unwrap();
        let p = id.fit.parameters;
        let (c, w) = (id.fit.std_errors_coloured, id.fit.std_errors);
        assert!(id.fit.coloured_lags >= 10, "lags {}", id.fit.coloured_lags);
        for (got, want, sc, sw) in [
            (p.b0, 677.0, c.b0, w.b0),
            (p.a1, 13.69, c.a1, w.a1),
            (p.a0, 416.7, c.a0, w.a0),
            (id.fit.delay_continuous_s, 0.063, c.delay_s, w.delay_s),
        ] {
            z2_coloured.push(((got - want) / sc).powi(2));
            z2_white.push(((got - want) / sw).powi(2));
        }
    }
    let rms = |z: &[f64]| (z.iter().sum::<f64>() / z.len() as f64).sqrt();
    let (coloured, white) = (rms(&z2_coloured), rms(&z2_white));
    assert!(
        (0.6..1.6).contains(&coloured),
        "coloured RMS {coloured}, white {white}"
    );
    assert!(
        white > 1.8 * coloured,
        "coloured RMS {coloured}, white {white}"
    );
}

/// A model without a zero: the rule drops the zero when its coefficient is
/// not significant, and the zero-free structure recovers the model.
#[test]
// Regression test from issue 25.
fn a_model_without_a_zero_gets_the_zero_free_structure() {
    let ts = 0.005;
    let truth = TransferFunction::from_descending(&[400.0], &[1.0, 12.0, 400.0], 0.03).unwrap();
    let e = excitation(ExcitationKind::Multisine, [2.0, 40.0], 20.0);
    let u = command(&e, ts, 2.0);
    let y = respond(&truth, ts, &u, 0.0, 0);
    let forced = IdentifyOptions {
        structure: StructureChoice::NoZero,
        ..IdentifyOptions::default()
    };
    let id = identify(&log_of(ts, u.clone(), y), &forced).unwrap();
    let p = id.fit.parameters;
    assert_eq!((id.fit.structure, p.b1), (Structure::NoZero, 0.0));
    for (got, want) in [(p.b0, 400.0), (p.a1, 12.0), (p.a0, 400.0)] {
        assert!((got - want).abs() < 1e-6 * want, "{p:?}");
    }
    assert!(id.zero.is_none());
    // With noise the automatic rule finds no significant zero.
    let y = respond(&truth, ts, &u, 0.02, 3);
    let id = identify(&log_of(ts, u, y), &IdentifyOptions::default()).unwrap();
    assert_eq!(id.fit.structure, Structure::NoZero, "{}", id.structure_rule);
    assert!(id.structure_rule.contains("zero dropped"));
    assert!(id.alternative.is_some());
}
