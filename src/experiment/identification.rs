//! The identification round trip (issue 25): a vehicle's aircraft flown
//! with an excitation at the plant input (attitude hold, turbulence, gyro
//! noise), its trace read as a log, identified ([`crate::identify`]), and
//! the model set beside the aircraft's own JSBSim linearisation.
//!
//! # The delay the loop has
//! The command path's inserted delay, plus, on a nonlinear JSBSim plant,
//! one integration step: `FGFDMExec::Run` runs `Propagate` first in a
//! frame (JSBSim 1.3.3's model list starts at `ePropagate`), integrating
//! the accelerations of the frame before, so a command written before
//! `Run` moves the state one frame later (1 ms at 1 kHz, 2 ms at 500 Hz).
//! A linearised plant has no such step.

use serde::Serialize;

use crate::design::Scheme;
use crate::flight::{
    Atmosphere, BuiltPlant, FlightError, FlightSetup, PlantKind, Reference, Scenario, SetupOptions,
    Turbulence,
};
use crate::identify::{
    identify, response_error, BandError, Excitation, FlightLog, Identification, IdentifyOptions,
    SignalNames,
};
use crate::lti::TransferFunction;
use crate::vehicle::{matched_aircraft, Vehicle};

/// Time the excitation starts, s.
pub const EXCITATION_START_S: f64 = 1.0;
/// Time flown after it, s.
pub const EXCITATION_TAIL_S: f64 = 2.0;
/// Frequencies of the judge over the band.
pub const JUDGE_POINTS: usize = 100;

/// What a round trip flies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundTripSpec {
    /// The plant.
    pub plant: PlantKind,
    /// The manoeuvre.
    pub excitation: Excitation,
    /// Continuous turbulence (JSBSim plants).
    pub turbulence: Option<Turbulence>,
    /// Gyro noise, rad/s (the attitude's noise is a fifth of it, rad).
    pub q_noise_rad_s: f64,
    /// Seed of the noise and the turbulence.
    pub seed: u64,
}

/// What a round trip gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundTrip {
    /// The identification.
    pub identification: Identification,
    /// The aircraft's linearisation at the trim with the inserted delay.
    #[serde(skip)]
    pub truth: TransferFunction,
    /// The command path's inserted delay, s.
    pub inserted_delay_s: f64,
    /// The delay the loop has (module docs), s.
    pub loop_delay_s: f64,
    /// The model against the truth over the identified band.
    pub error: BandError,
    /// The log the flight wrote.
    #[serde(skip)]
    pub log: FlightLog,
}

/// The log of a flight's trace, in the columns `fly` writes: time `t_s`,
/// command `elevon_plant_norm`, rate `q_meas_rad_s`, pitch
/// `theta_meas_rad`, and airspeed and altitude where the plant models them.
pub fn trace_log(t: &crate::flight::Trace, origin: &str) -> FlightLog {
    let modelled = t.airspeed_m_s.first().is_some_and(|v| v.is_finite());
    FlightLog {
        origin: origin.to_owned(),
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
    }
}

/// Flies `spec` on `vehicle` (IMC-i holding the attitude), identifies the
/// log with the default options and judges the model against the
/// aircraft's linearisation.
///
/// # Errors
/// [`FlightError`] for a flight that cannot be set up or fails, and for an
/// identification error (as [`FlightError::Invalid`] with its message).
pub fn round_trip(vehicle: &Vehicle, spec: &RoundTripSpec) -> Result<RoundTrip, FlightError> {
    let plant = spec.plant;
    let Some(_) = plant.hypothesis() else {
        return Err(FlightError::Invalid(
            "a round trip flies a JSBSim aircraft or its linearisation".into(),
        ));
    };
    let aircraft = if plant.is_existing() {
        None
    } else {
        Some(matched_aircraft(vehicle)?)
    };
    let stop = spec
        .excitation
        .signal()
        .map_err(|e| FlightError::Invalid(e.to_string()))?
        .stop_s();
    let scenario = Scenario {
        name: format!("excitation-{}", spec.excitation.kind),
        duration_s: stop + EXCITATION_TAIL_S,
        reference: Reference::Hold,
        eta: None,
        rho: None,
        disturbance: Default::default(),
        atmosphere: Atmosphere {
            turbulence: spec.turbulence,
            ..Atmosphere::default()
        },
        excitation: Some(spec.excitation),
    };
    let mut options = SetupOptions::for_vehicle(vehicle);
    options.autopilot.sensors.q_noise_std_rad_s = spec.q_noise_rad_s;
    options.autopilot.sensors.theta_noise_std_rad = 0.2 * spec.q_noise_rad_s;
    options.autopilot.seed = spec.seed;
    options.plant_seed = spec.seed;
    let setup = FlightSetup {
        vehicle,
        aircraft: aircraft.as_ref(),
        scheme: Scheme::ImcI,
        plant,
        scenario,
        options,
    };
    let inserted_delay_s = setup.command_delay_s()?;
    let loop_delay_s = inserted_delay_s
        + if plant.is_jsbsim() {
            1.0 / setup.options.plant_rate_hz
        } else {
            0.0
        };
    // The linearisation of the nonlinear aircraft behind the plant.
    let nonlinear = PlantKind::ALL
        .into_iter()
        .find(|k| {
            k.is_jsbsim()
                && k.is_existing() == plant.is_existing()
                && k.hypothesis() == plant.hypothesis()
        })
        .expect("every JSBSim-based plant has its nonlinear aircraft");
    let truth = match (FlightSetup {
        plant: nonlinear,
        ..setup.clone()
    })
    .build_plant()?
    {
        BuiltPlant::Jsbsim(mut p) => p.linearisation()?,
        BuiltPlant::Linear(_) => unreachable!("a nonlinear kind builds a JSBSim plant"),
    }
    .with_delay(inserted_delay_s)?;
    let design = setup.design()?;
    let mut built = setup.build_plant()?;
    let mut autopilot = setup.autopilot(&design)?;
    let f = setup.fly(built.as_plant(), &mut autopilot)?;
    if let Some(fail) = &f.trace.failure {
        return Err(FlightError::Invalid(format!(
            "the identification flight failed at {:.2} s: {:?}",
            fail.t_s, fail.reason
        )));
    }
    let log = trace_log(&f.trace, &format!("{} {plant}", vehicle.name()));
    let identification = identify(&log, &IdentifyOptions::default())
        .map_err(|e| FlightError::Invalid(e.to_string()))?;
    let model = identification
        .model()
        .map_err(|e| FlightError::Invalid(e.to_string()))?;
    let error = response_error(&model, &truth, identification.band_rad_s, JUDGE_POINTS)
        .map_err(|e| FlightError::Invalid(e.to_string()))?;
    Ok(RoundTrip {
        identification,
        truth,
        inserted_delay_s,
        loop_delay_s,
        error,
        log,
    })
}
