//! The identification round trip on JSBSim (issue 25): an aircraft flown
//! with an excitation at the plant input in turbulence and sensor noise,
//! its log identified, the model compared with the aircraft's own JSBSim
//! linearisation (with the command path's delay) over the excited band
//! ([`imcpitch::experiment::identification`], which states the delay the
//! loop has: the inserted delay plus one JSBSim frame).

use imcpitch::experiment::identification::{round_trip, RoundTrip, RoundTripSpec};
use imcpitch::flight::{PlantKind, Turbulence, TurbulenceModel};
use imcpitch::identify::{Excitation, ExcitationKind, HalfPlane};
use imcpitch::vehicle::Vehicle;

fn spec(plant: PlantKind, kind: ExcitationKind, band: [f64; 2], q_noise: f64) -> RoundTripSpec {
    RoundTripSpec {
        plant,
        excitation: Excitation {
            kind,
            amplitude_norm: 0.1,
            band_rad_s: band,
            start_s: 1.0,
            duration_s: Excitation::default_duration_s(band),
        },
        // Light turbulence: 2 m/s at 20 ft, severity 1.
        turbulence: Some(Turbulence {
            model: TurbulenceModel::Milspec,
            windspeed_20ft_m_s: 2.0,
            severity: 1,
        }),
        q_noise_rad_s: q_noise,
        seed: 1,
    }
}

fn report(name: &str, rt: &RoundTrip) {
    let id = &rt.identification;
    eprintln!(
        "{name}: {:?}\n  band {:.3}..{:.3}: {:.3} dB {:.3} deg; delay {:.4} (loop {:.4}); nrmse {:.3}; zero {:?}",
        id.fit.parameters,
        id.band_rad_s.0,
        id.band_rad_s.1,
        rt.error.worst_db,
        rt.error.worst_deg,
        id.fit.parameters.delay_s,
        rt.loop_delay_s,
        id.nrmse_holdout,
        id.zero
    );
}

fn t37() -> Vehicle {
    Vehicle::from_file(std::path::Path::new("vehicles/t37.toml")).unwrap()
}

/// The paper's wing (identified hypothesis: the airframe has the RHP
/// zero), excited over [2.5, 40] rad/s: above three phugoid frequencies
/// (0.74 rad/s), where the second-order structure holds the linearisation.
#[test]
// Regression test from issue 25.
fn the_papers_wing_round_trip_recovers_its_linearisation_and_rhp_zero() {
    let v = Vehicle::paper().unwrap();
    let s = spec(
        PlantKind::Identified,
        ExcitationKind::Multisine,
        [2.5, 40.0],
        0.005,
    );
    let rt = round_trip(&v, &s).unwrap();
    report("paper wing", &rt);
    assert!(
        rt.error.worst_db <= 1.0 && rt.error.worst_deg <= 5.0,
        "{:?}",
        rt.error
    );
    let p = rt.identification.fit.parameters;
    assert!((p.delay_s - rt.loop_delay_s).abs() <= 2e-3, "{p:?}");
    let z = rt.identification.zero.unwrap();
    assert_eq!(z.half_plane, HalfPlane::Right);
    assert!(z.confidence > 0.99, "{z:?}");
}

#[test]
// Regression test from issue 25.
fn the_t37_round_trip_recovers_its_linearisation() {
    let s = spec(
        PlantKind::Aircraft,
        ExcitationKind::Multisine,
        [0.518, 10.36],
        0.002,
    );
    let rt = round_trip(&t37(), &s).unwrap();
    report("T-37", &rt);
    assert!(
        rt.error.worst_db <= 1.0 && rt.error.worst_deg <= 5.0,
        "{:?}",
        rt.error
    );
    let p = rt.identification.fit.parameters;
    assert!((p.delay_s - rt.loop_delay_s).abs() <= 2e-3, "{p:?}");
    assert_eq!(rt.identification.zero.unwrap().half_plane, HalfPlane::Left);
}

/// The second catalogue aircraft: the T-6 Texan II (a turboprop, at 90 m/s
/// and 2000 m), excited over its derived model's band.
#[test]
// Regression test from issue 25 (two catalogue aircraft).
fn the_t6_texan_round_trip_recovers_its_linearisation() {
    let v = Vehicle::from_file(std::path::Path::new("vehicles/t6texan2.toml")).unwrap();
    let (lo, hi) = v.model().band_rad_s();
    let s = spec(
        PlantKind::Aircraft,
        ExcitationKind::Multisine,
        [lo, hi],
        0.002,
    );
    let rt = round_trip(&v, &s).unwrap();
    report("T-6", &rt);
    assert!(
        rt.error.worst_db <= 1.0 && rt.error.worst_deg <= 5.0,
        "{:?}",
        rt.error
    );
    let p = rt.identification.fit.parameters;
    assert!((p.delay_s - rt.loop_delay_s).abs() <= 2e-3, "{p:?}");
    assert_eq!(rt.identification.zero.unwrap().half_plane, HalfPlane::Left);
}

/// The T-37's linearisation flown as a linear plant: the identification
/// finds it and no delay (none inserted, no JSBSim frame).
#[test]
// Regression test from issue 25.
fn the_t37_linearisation_round_trip_has_no_delay() {
    let mut s = spec(
        PlantKind::LinearisedAircraft,
        ExcitationKind::Chirp,
        [0.518, 10.36],
        0.002,
    );
    s.seed = 2;
    let rt = round_trip(&t37(), &s).unwrap();
    report("T-37 linearisation", &rt);
    assert_eq!(rt.loop_delay_s, 0.0);
    assert!(
        rt.error.worst_db <= 1.0 && rt.error.worst_deg <= 5.0,
        "{:?}",
        rt.error
    );
    assert!(rt.identification.fit.parameters.delay_s <= 2e-3);
}
