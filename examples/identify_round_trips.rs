//! The identification round trips of issue 25 as a Markdown table: each
//! case flown with its excitation (attitude hold, light turbulence, gyro
//! noise), identified from its trace, and set beside the aircraft's own
//! JSBSim linearisation; plus the exact referee on the linear model.
//!
//! "Linearisation" columns are the JSBSim linearisation (full longitudinal
//! model, with the command path's delay) reduced to the identified
//! structure by [`imcpitch::lti::fit_frequency_response`] over the same band
//! (its poles, zero and gain; its fit error in the last column), so that
//! poles can be set beside poles; the dB / deg error is the identified
//! model against the full linearisation. The loop's delay is the inserted
//! delay plus one JSBSim frame on the nonlinear aircraft
//! ([`imcpitch::experiment::identification`]).
//!
//! Run: `cargo run --release --example identify_round_trips`
//! (`scripts/identify-round-trips.sh` writes it into docs/findings/).

use std::time::Instant;

use imcpitch::experiment::identification::{round_trip, RoundTripSpec};
use imcpitch::flight::{PlantKind, Turbulence, TurbulenceModel};
use imcpitch::identify::{
    identify, response_error, Excitation, ExcitationKind, FlightLog, HalfPlane, IdentifyOptions,
    SignalNames,
};
use imcpitch::lti::{
    fit_frequency_response, logspace, DiscreteBlock, FitWeights, TransferFunction,
};
use imcpitch::vehicle::Vehicle;
use num_complex::Complex64;

fn poles_zero_gain(g: &TransferFunction) -> (String, String, f64) {
    let p = g.poles().unwrap_or_default();
    let poles = p
        .iter()
        .filter(|p| p.im >= 0.0)
        .map(|p| {
            if p.im == 0.0 {
                format!("{:.3}", p.re)
            } else {
                format!("{:.3}±{:.3}j", p.re, p.im)
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    let z = g.zeros().unwrap_or_default();
    let zeros = z
        .iter()
        .map(|z| format!("{:+.3}", z.re))
        .collect::<Vec<_>>()
        .join(", ");
    (
        poles,
        if zeros.is_empty() { "-".into() } else { zeros },
        g.dc_gain(),
    )
}

struct Case {
    name: &'static str,
    vehicle: Vehicle,
    spec: RoundTripSpec,
}

fn light() -> Option<Turbulence> {
    Some(Turbulence {
        model: TurbulenceModel::Milspec,
        windspeed_20ft_m_s: 2.0,
        severity: 1,
    })
}

fn spec(
    plant: PlantKind,
    kind: ExcitationKind,
    band: [f64; 2],
    q_noise: f64,
    seed: u64,
) -> RoundTripSpec {
    RoundTripSpec {
        plant,
        excitation: Excitation {
            kind,
            amplitude_norm: 0.1,
            band_rad_s: band,
            start_s: 1.0,
            duration_s: Excitation::default_duration_s(band),
        },
        turbulence: light(),
        q_noise_rad_s: q_noise,
        seed,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let paper = Vehicle::paper()?;
    let t37 = Vehicle::from_file(std::path::Path::new("vehicles/t37.toml"))?;
    let dhc6 = Vehicle::from_file(std::path::Path::new("vehicles/dhc6.toml"))?;
    let t6 = Vehicle::from_file(std::path::Path::new("vehicles/t6texan2.toml"))?;
    let t6_band = t6.model().band_rad_s();
    let c182 = Vehicle::from_file(std::path::Path::new("vehicles/c182.toml"))?;
    let c182_band = c182.model().band_rad_s();
    let c172x = Vehicle::from_file(std::path::Path::new("vehicles/c172x.toml"))?;
    let c172x_band = c172x.model().band_rad_s();
    let paper_band = [2.5, 40.0];
    let cases = vec![
        Case {
            name: "paper wing, identified, multisine",
            vehicle: paper.clone(),
            spec: spec(
                PlantKind::Identified,
                ExcitationKind::Multisine,
                paper_band,
                0.005,
                1,
            ),
        },
        Case {
            name: "paper wing, identified, chirp",
            vehicle: paper.clone(),
            spec: spec(
                PlantKind::Identified,
                ExcitationKind::Chirp,
                paper_band,
                0.005,
                2,
            ),
        },
        Case {
            name: "paper wing, identified, doublet",
            vehicle: paper.clone(),
            spec: spec(
                PlantKind::Identified,
                ExcitationKind::Doublet,
                paper_band,
                0.005,
                3,
            ),
        },
        Case {
            name: "paper wing, identified, multisine over the paper's [2, 40]",
            vehicle: paper.clone(),
            spec: spec(
                PlantKind::Identified,
                ExcitationKind::Multisine,
                [2.0, 40.0],
                0.005,
                1,
            ),
        },
        Case {
            name: "paper wing, physical (LHP airframe + all-pass lag), multisine",
            vehicle: paper.clone(),
            spec: spec(
                PlantKind::Physical,
                ExcitationKind::Multisine,
                paper_band,
                0.005,
                1,
            ),
        },
        Case {
            name: "T-37, aircraft, multisine",
            vehicle: t37.clone(),
            spec: spec(
                PlantKind::Aircraft,
                ExcitationKind::Multisine,
                [0.518, 10.36],
                0.002,
                1,
            ),
        },
        Case {
            name: "T-37, its linearisation, chirp",
            vehicle: t37.clone(),
            spec: RoundTripSpec {
                seed: 2,
                ..spec(
                    PlantKind::LinearisedAircraft,
                    ExcitationKind::Chirp,
                    [0.518, 10.36],
                    0.002,
                    2,
                )
            },
        },
        Case {
            name: "T-6, aircraft, multisine",
            vehicle: t6.clone(),
            spec: spec(
                PlantKind::Aircraft,
                ExcitationKind::Multisine,
                [t6_band.0, t6_band.1],
                0.002,
                1,
            ),
        },
        Case {
            name: "c182, aircraft, multisine",
            vehicle: c182.clone(),
            spec: spec(
                PlantKind::Aircraft,
                ExcitationKind::Multisine,
                [c182_band.0, c182_band.1],
                0.002,
                1,
            ),
        },
        Case {
            name: "c172x, aircraft, multisine",
            vehicle: c172x.clone(),
            spec: spec(
                PlantKind::Aircraft,
                ExcitationKind::Multisine,
                [c172x_band.0, c172x_band.1],
                0.002,
                1,
            ),
        },
        Case {
            name: "DHC-6, aircraft, multisine",
            vehicle: dhc6.clone(),
            spec: spec(
                PlantKind::Aircraft,
                ExcitationKind::Multisine,
                [0.49, 5.8],
                0.002,
                1,
            ),
        },
    ];
    println!("| case | band (rad/s) | linearisation: poles / zero / gain | identified: poles / zero (± se, half-plane, confidence) / gain | loop delay (ms) | identified delay (ms, ± se) | error vs linearisation (worst dB / deg) | structure's own floor (dB / deg) | held-out NRMSE | identify (s) |");
    println!("| :-- | :-- | :-- | :-- | --: | --: | :-- | :-- | --: | --: |");
    for c in &cases {
        let t0 = Instant::now();
        let rt = match round_trip(&c.vehicle, &c.spec) {
            Ok(rt) => rt,
            Err(e) => {
                println!("| {} | | failed: {e} | | | | | | | |", c.name);
                continue;
            }
        };
        let flight_s = t0.elapsed().as_secs_f64();
        // The identification alone, timed again on the log.
        let t1 = Instant::now();
        let _ = identify(&rt.log, &IdentifyOptions::default())?;
        let identify_s = t1.elapsed().as_secs_f64();
        let id = &rt.identification;
        let model = id.model()?;
        let band = id.band_rad_s;
        let w = logspace(band.0, band.1, 40)?;
        let h: Vec<Complex64> = w
            .iter()
            .map(|&w| rt.truth.eval(Complex64::new(0.0, w)))
            .collect();
        let reduced = fit_frequency_response(
            &w,
            &h,
            &model,
            true,
            FitWeights {
                mag_db: 1.0,
                phase_deg: 5.0,
            },
        )?
        .model;
        let floor = response_error(&reduced, &rt.truth, band, 100)?;
        let (tp, tz, tg) = poles_zero_gain(&reduced);
        let (ip, _, ig) = poles_zero_gain(&model);
        let zero = match &id.zero {
            Some(z) => format!(
                "{:+.3} ± {:.3}, {}, {}",
                z.zero_rad_s,
                z.std_error_rad_s,
                if z.half_plane == HalfPlane::Right {
                    "RHP"
                } else {
                    "LHP"
                },
                imcpitch::identify::vehicle_file_confidence(z.confidence)
            ),
            None => "none".into(),
        };
        let p = id.fit.parameters;
        println!(
            "| {} | {:.2}..{:.1} | {tp} / {tz} / {tg:.3} | {ip} / {zero} / {ig:.3} | {:.1} | {:.0} ± {:.1} | {:.2} / {:.2} | {:.2} / {:.2} | {:.3} | {:.3} (flight + fit {:.1}) |",
            c.name,
            band.0,
            band.1,
            1e3 * rt.loop_delay_s,
            1e3 * p.delay_s,
            1e3 * id.fit.std_errors.delay_s,
            rt.error.worst_db,
            rt.error.worst_deg,
            floor.worst_db,
            floor.worst_deg,
            id.nrmse_holdout,
            identify_s,
            flight_s,
        );
    }
    // The exact referee: Q_d with a 63 ms delay, noise-free, open loop.
    let ts = 0.005;
    let truth = TransferFunction::from_descending(&[-106.2, 677.0], &[1.0, 13.69, 416.7], 0.063)?;
    let e = Excitation {
        kind: ExcitationKind::Multisine,
        amplitude_norm: 0.1,
        band_rad_s: [2.0, 40.0],
        start_s: 1.0,
        duration_s: 20.0,
    }
    .signal()?;
    let n = ((e.stop_s() + 2.0) / ts) as usize;
    let u: Vec<f64> = (0..n).map(|k| e.value(k as f64 * ts)).collect();
    let mut b = DiscreteBlock::new(&truth, ts)?;
    let y: Vec<f64> = u
        .iter()
        .map(|&uk| {
            let v = b.output(0.0);
            b.advance(uk);
            v
        })
        .collect();
    let log = FlightLog {
        origin: "referee".into(),
        names: SignalNames {
            time: "t".into(),
            input: "u".into(),
            output: "q".into(),
            ..SignalNames::default()
        },
        time_s: (0..n).map(|k| k as f64 * ts).collect(),
        input: u,
        output: y,
        airspeed_m_s: None,
        altitude_m: None,
        pitch_rad: None,
    };
    let t1 = Instant::now();
    let id = identify(&log, &IdentifyOptions::default())?;
    let identify_s = t1.elapsed().as_secs_f64();
    let model = id.model()?;
    let err = response_error(&model, &truth, id.band_rad_s, 100)?;
    let (tp, tz, tg) = poles_zero_gain(&truth);
    let (ip, iz, ig) = poles_zero_gain(&model);
    println!(
        "| referee: Q_d, 63 ms, noise-free, open loop | {:.2}..{:.1} | {tp} / {tz} / {tg:.3} | {ip} / {iz} / {ig:.3} | 63.0 | {:.0} ± {:.1e} | {:.1e} / {:.1e} | - | {:.1e} | {identify_s:.3} |",
        id.band_rad_s.0, id.band_rad_s.1, 1e3 * id.fit.parameters.delay_s, 1e3 * id.fit.std_errors.delay_s, err.worst_db, err.worst_deg, id.nrmse_holdout
    );
    Ok(())
}
