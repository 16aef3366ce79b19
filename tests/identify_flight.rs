//! The identification round trip on JSBSim (issue 25): an aircraft flown
//! with an excitation at the plant input in turbulence and sensor noise,
//! its log identified, the model compared with the aircraft's own JSBSim
//! linearisation (with the command path's delay) over the excited band.
//!
//! The delay the loop has: the command path's inserted delay, plus, on the
//! nonlinear aircraft, one JSBSim integration step. `FGFDMExec::Run`
//! runs `Propagate` first in a frame (its model list starts at
//! `ePropagate`), integrating the accelerations of the frame before: a
//! command written before `Run` moves the state one frame later (1 ms at
//! the paper wing's 1 kHz, 2 ms at the T-37's 500 Hz). Its linearisation,
//! flown as a linear plant, has no such step.

use imcpitch::design::Scheme;
use imcpitch::flight::{
    Atmosphere, BuiltPlant, FlightSetup, PlantKind, Reference, Scenario, SetupOptions, Turbulence,
    TurbulenceModel,
};
use imcpitch::identify::{
    identify, response_error, BandError, Excitation, ExcitationKind, FlightLog, HalfPlane,
    Identification, IdentifyOptions, SignalNames,
};
use imcpitch::lti::TransferFunction;
use imcpitch::vehicle::{matched_aircraft, Vehicle};

/// One round trip: the flight, the log, the identification and the truth.
struct RoundTrip {
    id: Identification,
    truth: TransferFunction,
    inserted_delay_s: f64,
    /// The inserted delay plus one integration step on JSBSim (module docs).
    loop_delay_s: f64,
    mismatch: BandError,
}

fn round_trip(
    vehicle: &Vehicle,
    plant: PlantKind,
    kind: ExcitationKind,
    band_rad_s: [f64; 2],
    amplitude_norm: f64,
    turbulence: Option<Turbulence>,
    q_noise_rad_s: f64,
    seed: u64,
    periods: f64,
) -> RoundTrip {
    let aircraft = (!plant.is_existing()).then(|| matched_aircraft(vehicle).unwrap());
    let excitation = Excitation {
        kind,
        amplitude_norm,
        band_rad_s,
        start_s: 1.0,
        duration_s: 0.5 * periods * Excitation::default_duration_s(band_rad_s),
    };
    let stop = excitation.signal().unwrap().stop_s();
    let scenario = Scenario {
        name: format!("excitation-{kind}"),
        duration_s: stop + 2.0,
        reference: Reference::Hold,
        eta: None,
        rho: None,
        disturbance: Default::default(),
        atmosphere: Atmosphere {
            turbulence,
            ..Atmosphere::default()
        },
        excitation: Some(excitation),
    };
    let mut options = SetupOptions::for_vehicle(vehicle);
    options.autopilot.sensors.q_noise_std_rad_s = q_noise_rad_s;
    options.autopilot.sensors.theta_noise_std_rad = 0.2 * q_noise_rad_s;
    options.autopilot.seed = seed;
    options.plant_seed = seed;
    let setup = FlightSetup {
        vehicle,
        aircraft: aircraft.as_ref(),
        scheme: Scheme::ImcI,
        plant,
        scenario,
        options,
    };
    let design = setup.design().unwrap();
    let mut built = setup.build_plant().unwrap();
    let inserted_delay_s = setup.command_delay_s().unwrap();
    let loop_delay_s = inserted_delay_s
        + if plant.is_jsbsim() {
            1.0 / setup.options.plant_rate_hz
        } else {
            0.0
        };
    // The aircraft's own linearisation at the same trim (a linearised plant:
    // the same, built on its JSBSim aircraft).
    let nonlinear = PlantKind::ALL
        .into_iter()
        .find(|k| k.is_jsbsim() && k.is_existing() == plant.is_existing() && k.hypothesis() == plant.hypothesis())
        .unwrap();
    let truth_setup = FlightSetup {
        plant: nonlinear,
        ..setup.clone()
    };
    let truth = match truth_setup.build_plant().unwrap() {
        BuiltPlant::Jsbsim(mut p) => p.linearisation().unwrap(),
        BuiltPlant::Linear(_) => unreachable!("a JSBSim plant"),
    }
    .with_delay(inserted_delay_s)
    .unwrap();
    let mut autopilot = setup.autopilot(&design).unwrap();
    let f = setup.fly(built.as_plant(), &mut autopilot).unwrap();
    assert!(f.trace.completed(), "{:?}", f.trace.failure);
    let t = &f.trace;
    // The linear plants model no airspeed or altitude (NaN).
    let modelled = t.airspeed_m_s[0].is_finite();
    let log = FlightLog {
        origin: "round trip".into(),
        names: SignalNames {
            time: "t_s".into(),
            input: "elevon_plant_norm".into(),
            output: "q_meas_rad_s".into(),
            airspeed: modelled.then(|| "airspeed_m_s".into()),
            altitude: modelled.then(|| "altitude_agl_m".into()),
            pitch: Some("theta_meas_rad".into()),
        },
        time_s: t.t_s.clone(),
        input: t.elevon_plant_norm.clone(),
        output: t.q_meas_rad_s.clone(),
        airspeed_m_s: modelled.then(|| t.airspeed_m_s.clone()),
        altitude_m: modelled.then(|| t.altitude_agl_m.clone()),
        pitch_rad: Some(t.theta_meas_rad.clone()),
    };
    let id = identify(&log, &IdentifyOptions::default()).unwrap();
    let model = id.model().unwrap();
    let mismatch = response_error(&model, &truth, id.band_rad_s, 100).unwrap();
    eprintln!(
        "{} {plant} {kind}: {:?} se {:?}\n  band {:?} worst {:.3} dB {:.3} deg; delay {:.4} (loop {:.4}); nrmse {:.3}; zero {:?}; {}",
        vehicle.name(),
        id.fit.parameters,
        id.fit.std_errors,
        id.band_rad_s,
        mismatch.worst_db,
        mismatch.worst_deg,
        id.fit.parameters.delay_s,
        loop_delay_s,
        id.nrmse_holdout,
        id.zero,
        id.structure_rule,
    );
    RoundTrip {
        id,
        truth,
        inserted_delay_s,
        loop_delay_s,
        mismatch,
    }
}

fn light_turbulence() -> Option<Turbulence> {
    Some(Turbulence {
        model: TurbulenceModel::Milspec,
        windspeed_20ft_m_s: 2.0,
        severity: 1,
    })
}

#[test]
fn r25_the_papers_wing_round_trip_recovers_its_linearisation_and_rhp_zero() {
    let v = Vehicle::paper().unwrap();
    let rt = round_trip(
        &v,
        PlantKind::Identified,
        ExcitationKind::Multisine,
        [2.5, 40.0],
        0.1,
        light_turbulence(),
        0.005,
        1,
        2.0,
    );
    let _ = &rt.truth;
    assert!(rt.mismatch.worst_db <= 1.0 && rt.mismatch.worst_deg <= 5.0);
    assert!((rt.id.fit.parameters.delay_s - rt.loop_delay_s).abs() <= 2e-3);
    let z = rt.id.zero.unwrap();
    assert_eq!(z.half_plane, HalfPlane::Right);
    assert!(z.confidence > 0.99);
}

#[test]
fn r25_the_t37_round_trip_recovers_its_linearisation() {
    let v = Vehicle::from_file(std::path::Path::new("vehicles/t37.toml")).unwrap();
    let rt = round_trip(
        &v,
        PlantKind::Aircraft,
        ExcitationKind::Multisine,
        [0.518, 10.36],
        0.1,
        light_turbulence(),
        0.002,
        1,
        2.0,
    );
    assert!(rt.mismatch.worst_db <= 1.0 && rt.mismatch.worst_deg <= 5.0);
    assert!((rt.id.fit.parameters.delay_s - rt.loop_delay_s).abs() <= 2e-3);
}

/// The T-37's linearisation flown as a linear plant: the identification
/// finds the linearisation and no delay (none inserted, none of JSBSim's).
#[test]
fn r25_the_t37_linearisation_round_trip_has_no_delay() {
    let v = Vehicle::from_file(std::path::Path::new("vehicles/t37.toml")).unwrap();
    let rt = round_trip(
        &v,
        PlantKind::LinearisedAircraft,
        ExcitationKind::Chirp,
        [0.518, 10.36],
        0.1,
        None,
        0.002,
        2,
        2.0,
    );
    assert_eq!(rt.loop_delay_s, 0.0);
    assert!(rt.mismatch.worst_db <= 1.0 && rt.mismatch.worst_deg <= 5.0);
    assert!(rt.id.fit.parameters.delay_s <= 2e-3, "{:?}", rt.id.fit.parameters);
}
