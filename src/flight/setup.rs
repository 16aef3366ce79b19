//! One flight assembled from its inputs, the one way every caller (`fly`,
//! `compare`, the campaign evaluator) puts a flight together:
//!
//! ```text
//! FlightSetup { vehicle, aircraft, scheme, plant, scenario, options }
//!     --run_flight--> FlightResult { trace, metrics, plant_steps }
//! ```
//!
//! The vehicle gives the design (its model and tuning,
//! [`Vehicle::design`]), the linear plant (its model) and the input
//! disturbance's gain (its `Q_d(0)`); its aircraft folder
//! ([`crate::vehicle::AircraftDir`]) gives the JSBSim plants. The stages
//! ([`FlightSetup::design`], [`FlightSetup::build_plant`],
//! [`FlightSetup::autopilot`], [`FlightSetup::fly`]) are public so that a
//! caller that keeps the plant for more flights (the campaign's margin
//! probes) builds it the same way; [`run_flight`] is all of them in order.
//!
//! # Plants ([`PlantKind`])
//! `linear` is the vehicle's model with its exact delay
//! ([`LinearPlant::new`]); `identified` and `physical` are the vehicle's
//! matched JSBSim aircraft under a hypothesis ([`JsbsimPlant`]);
//! `linearised-*` are JSBSim's linearisation of that aircraft at the same
//! trim ([`LinearPlant::from_jsbsim`]). A catalogue aircraft (issue 14)
//! is one more [`AircraftSource`] behind the same kinds.

use crate::aircraft::matching::ShortPeriodTarget;
use crate::aircraft::{MassDispersion, PlantHypothesis};
use crate::autopilot::{Autopilot, AutopilotConfig, SensorConfig};
use crate::design::{Scheme, SchemeDesign};
use crate::lti::TransferFunction;
use crate::vehicle::{AircraftDir, Vehicle};

use super::{
    flight_metrics, fly_with, AircraftSource, FlightError, FlightMetrics, FlightOptions,
    JsbsimConfig, JsbsimPlant, LinearPlant, Plant, Scenario, ThrottleMode, Trace,
};

/// Which plant a flight uses.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// The vehicle's model with its exact delay ([`LinearPlant`]).
    #[value(help = "the vehicle's linear model with its exact delay")]
    Linear,
    /// JSBSim, identified hypothesis (the airframe has the RHP zero).
    #[value(
        help = "the matched JSBSim wing, identified hypothesis (its airframe has the model's zero)"
    )]
    Identified,
    /// JSBSim, physical hypothesis (realistic airframe plus all-pass lag).
    #[value(
        help = "the matched JSBSim wing, physical hypothesis (realistic airframe plus an all-pass lag)"
    )]
    Physical,
    /// JSBSim's linearisation of the identified aircraft at trim
    /// ([`LinearPlant::from_jsbsim`]).
    #[value(help = "JSBSim's linearisation of the identified wing at trim")]
    LinearisedIdentified,
    /// JSBSim's linearisation of the physical aircraft, lag included.
    #[value(help = "JSBSim's linearisation of the physical wing at trim, lag included")]
    LinearisedPhysical,
    /// The vehicle's existing JSBSim aircraft (its `[aircraft]`, issue 14).
    #[value(help = "the vehicle's own JSBSim aircraft (its [aircraft] table)")]
    Aircraft,
    /// JSBSim's linearisation of the vehicle's existing aircraft at trim.
    #[value(help = "JSBSim's linearisation of the vehicle's own aircraft at trim")]
    LinearisedAircraft,
}

crate::names::named_enum! {
    PlantKind: "plant" {
        Linear => "linear",
        Identified => "identified",
        Physical => "physical",
        LinearisedIdentified => "linearised-identified",
        LinearisedPhysical => "linearised-physical",
        Aircraft => "aircraft",
        LinearisedAircraft => "linearised-aircraft",
    }
}

impl PlantKind {
    /// The JSBSim hypothesis, `None` for the linear plant.
    pub fn hypothesis(self) -> Option<PlantHypothesis> {
        match self {
            PlantKind::Linear => None,
            PlantKind::Identified => Some(PlantHypothesis::Identified),
            PlantKind::Physical | PlantKind::LinearisedPhysical => Some(PlantHypothesis::Physical),
            PlantKind::LinearisedIdentified
            | PlantKind::Aircraft
            | PlantKind::LinearisedAircraft => Some(PlantHypothesis::Identified),
        }
    }

    /// Whether the plant is a nonlinear JSBSim aircraft.
    pub fn is_jsbsim(self) -> bool {
        matches!(
            self,
            PlantKind::Identified | PlantKind::Physical | PlantKind::Aircraft
        )
    }

    /// Whether the plant is the vehicle's matched wing, nonlinear (its
    /// folder, built into the cache on first use, is needed).
    pub fn is_matched_wing(self) -> bool {
        matches!(self, PlantKind::Identified | PlantKind::Physical)
    }

    /// Whether the plant is (or linearises) the vehicle's existing aircraft
    /// rather than its matched wing.
    pub fn is_existing(self) -> bool {
        matches!(self, PlantKind::Aircraft | PlantKind::LinearisedAircraft)
    }

    /// Why this plant cannot fly `vehicle` (`None`: it can), the one rule
    /// every command and campaign spec applies: the matched wing
    /// (identified, physical and their linearisations) is that of a vehicle
    /// without `[aircraft]`; the existing aircraft's plants (aircraft,
    /// linearised-aircraft) need a vehicle with one; linear flies either.
    pub fn refuses(self, vehicle: &Vehicle) -> Option<String> {
        let matched_wing = self.hypothesis().is_some() && !self.is_existing();
        match vehicle.aircraft() {
            Some(a) if matched_wing => Some(format!(
                "vehicle {} flies its own JSBSim aircraft {} ([aircraft]): its plants are \
                 aircraft, linearised-aircraft and linear (identified and physical are the \
                 matched wing of a vehicle without one)",
                vehicle.name(),
                a.model_name()
            )),
            None if self.is_existing() => Some(format!(
                "vehicle {} has no [aircraft] table: its plants are linear, identified and \
                 physical and their linearisations (its matched wing)",
                vehicle.name()
            )),
            _ => None,
        }
    }
}

/// Builds the plant `kind` on the model `model` (the linear plant; the
/// paper's `Q_d` for the paper's vehicle): the linear plant uses
/// `cfg.delay_s` and `cfg.rate_hz` (same step as a JSBSim flight) and
/// ignores the rest; a JSBSim plant, and a linearised one, use all of `cfg`
/// with the hypothesis replaced by `kind`'s (the linearised plants ignore
/// the throttle law: the linearisation holds the throttle).
///
/// # Errors
/// As [`LinearPlant::new`] and [`JsbsimPlant::new`].
pub fn build_plant(
    kind: PlantKind,
    model: &TransferFunction,
    cfg: &JsbsimConfig,
) -> Result<Box<dyn Plant + Send>, FlightError> {
    Ok(match build(kind, model, cfg)? {
        BuiltPlant::Linear(p) => Box::new(p),
        BuiltPlant::Jsbsim(p) => p,
    })
}

fn build(
    kind: PlantKind,
    model: &TransferFunction,
    cfg: &JsbsimConfig,
) -> Result<BuiltPlant, FlightError> {
    if let (false, Some(hypothesis)) = (kind.is_jsbsim(), kind.hypothesis()) {
        return Ok(BuiltPlant::Linear(LinearPlant::from_jsbsim(
            &JsbsimConfig {
                hypothesis,
                ..cfg.clone()
            },
        )?));
    }
    match kind.hypothesis() {
        None => {
            if !(cfg.rate_hz.is_finite() && cfg.rate_hz > 0.0) {
                return Err(FlightError::Invalid(format!(
                    "plant rate_hz must be positive, got {}",
                    cfg.rate_hz
                )));
            }
            Ok(BuiltPlant::Linear(LinearPlant::new(
                model,
                cfg.delay_s,
                1.0 / cfg.rate_hz,
            )?))
        }
        Some(hypothesis) => Ok(BuiltPlant::Jsbsim(Box::new(JsbsimPlant::new(
            &JsbsimConfig {
                hypothesis,
                ..cfg.clone()
            },
        )?))),
    }
}

/// A plant built by [`FlightSetup::build_plant`]: the concrete type, so
/// that a caller can still reach the JSBSim executive (its linearisation
/// at trim).
// Built once per flight, never moved in the loop: the size is no cost.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum BuiltPlant {
    /// The linear model, or a JSBSim linearisation.
    Linear(LinearPlant),
    /// The nonlinear JSBSim aircraft.
    Jsbsim(Box<JsbsimPlant>),
}

impl BuiltPlant {
    /// The plant behind the [`Plant`] interface.
    pub fn as_plant(&mut self) -> &mut (dyn Plant + Send) {
        match self {
            BuiltPlant::Linear(p) => p,
            BuiltPlant::Jsbsim(p) => &mut **p,
        }
    }

    /// The JSBSim plant, if it is one.
    pub fn jsbsim_mut(&mut self) -> Option<&mut JsbsimPlant> {
        match self {
            BuiltPlant::Jsbsim(p) => Some(p),
            BuiltPlant::Linear(_) => None,
        }
    }
}

/// Everything of a flight beyond the vehicle, the scheme, the plant and the
/// scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct SetupOptions {
    /// Trim true airspeed, m/s (JSBSim plants).
    pub speed_m_s: f64,
    /// Transport delay of the command path, s.
    pub delay_s: f64,
    /// Plant integration rate, Hz (JSBSim's; the linear plant's step too).
    pub plant_rate_hz: f64,
    /// Throttle law of the JSBSim plants.
    pub throttle: ThrottleMode,
    /// Elevon-effectiveness scale (1 nominal; JSBSim plants).
    pub elevon_effectiveness: f64,
    /// Mass, `Iyy` and CG dispersion (JSBSim plants).
    pub mass: MassDispersion,
    /// Seed of JSBSim's random generator (turbulence).
    pub plant_seed: u64,
    /// The autopilot: rate, discretisation, actuator, sensors, noise seed.
    pub autopilot: AutopilotConfig,
    /// Loop break and envelope of the flight (its input-disturbance gain
    /// is the vehicle's, set by [`FlightSetup::fly`]).
    pub flight: FlightOptions,
}

impl SetupOptions {
    /// The defaults for `vehicle`: its identification speed and delay, the
    /// 1 kHz plant and the default autopilot rate (an existing aircraft's
    /// recorded rates, [`crate::aircraft::rates`]), throttle at trim, the nominal aircraft, the default
    /// autopilot, the closed nominal loop.
    pub fn for_vehicle(vehicle: &Vehicle) -> Self {
        let rates = vehicle.aircraft();
        let mut autopilot = AutopilotConfig::default();
        if let Some(hz) = rates.and_then(|a| a.autopilot_hz) {
            autopilot.rate_hz = hz;
        }
        Self {
            speed_m_s: vehicle.flight().speed_m_s,
            delay_s: vehicle.model().delay_s(),
            plant_rate_hz: rates
                .and_then(|a| a.integration_hz)
                .unwrap_or(crate::aircraft::DEFAULT_RATE_HZ),
            throttle: ThrottleMode::HoldTrim,
            elevon_effectiveness: 1.0,
            mass: MassDispersion::default(),
            plant_seed: 0,
            autopilot,
            flight: FlightOptions::default(),
        }
    }

    /// The same with ideal sensors (no noise): the margin probes' autopilot.
    pub fn without_noise(&self) -> Self {
        Self {
            autopilot: AutopilotConfig {
                sensors: SensorConfig::default(),
                ..self.autopilot.clone()
            },
            ..self.clone()
        }
    }
}

/// One flight's inputs (see the module docs).
#[derive(Debug, Clone)]
pub struct FlightSetup<'a> {
    /// The vehicle: model, tuning, envelope.
    pub vehicle: &'a Vehicle,
    /// The vehicle's aircraft folder (needed by the JSBSim plants only;
    /// [`crate::vehicle::matched_aircraft`]).
    pub aircraft: Option<&'a AircraftDir>,
    /// The scheme flown.
    pub scheme: Scheme,
    /// The plant.
    pub plant: PlantKind,
    /// The scenario.
    pub scenario: Scenario,
    /// Everything else.
    pub options: SetupOptions,
}

/// What a flight gives: its trace and its metrics ([`flight_metrics`]).
#[derive(Debug, Clone)]
pub struct FlightResult {
    /// The sampled flight.
    pub trace: Trace,
    /// Its metrics.
    pub metrics: FlightMetrics,
    /// Plant integration steps flown.
    pub plant_steps: u64,
}

impl FlightSetup<'_> {
    /// The scheme designed on the vehicle's model with its tuning.
    ///
    /// # Errors
    /// [`FlightError::Vehicle`] (PFCD on another vehicle, a design error).
    pub fn design(&self) -> Result<SchemeDesign, FlightError> {
        Ok(self.vehicle.design(self.scheme)?)
    }

    /// The JSBSim configuration of hypothesis `hypothesis`: the options,
    /// and the vehicle's aircraft folder.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] when the vehicle has no aircraft folder or
    /// its folder has no airframe for `hypothesis`.
    pub fn jsbsim_config(&self, hypothesis: PlantHypothesis) -> Result<JsbsimConfig, FlightError> {
        let o = &self.options;
        Ok(JsbsimConfig {
            hypothesis,
            speed_m_s: o.speed_m_s,
            delay_s: self.command_delay_s()?,
            rate_hz: o.plant_rate_hz,
            throttle: o.throttle,
            elevon_effectiveness: o.elevon_effectiveness,
            mass: o.mass,
            seed: o.plant_seed,
            aircraft: self.aircraft_source(hypothesis)?,
        })
    }

    fn aircraft_source(&self, hypothesis: PlantHypothesis) -> Result<AircraftSource, FlightError> {
        if self.plant.is_existing() {
            existing_source(self.vehicle)
        } else {
            aircraft_source(self.vehicle, self.aircraft, hypothesis)
        }
    }

    /// The transport delay inserted in the plant's command path, s: the
    /// options' delay, less what the plant has of its own. The vehicle's
    /// model delay of an existing aircraft is the aircraft's own lags and
    /// the autopilot's hold ([`crate::vehicle::derive`]), which the flown
    /// loop has without any inserted delay: its plants `aircraft` and
    /// `linearised-aircraft` get `delay_s - model delay` (zero at the
    /// nominal delay), so that a delay dispersion means the same total
    /// delay on every plant.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] for a delay below the model's on those
    /// plants.
    pub fn command_delay_s(&self) -> Result<f64, FlightError> {
        let d = self.options.delay_s;
        if !self.plant.is_existing() {
            return Ok(d);
        }
        let own = self.vehicle.model().delay_s();
        let extra = d - own;
        if extra < -1e-12 {
            return Err(FlightError::Invalid(format!(
                "delay_s {d} s is below vehicle {}'s model delay {own} s, which its aircraft and \
                 the autopilot's hold already have (plant {}): give at least {own} s",
                self.vehicle.name(),
                self.plant
            )));
        }
        Ok(extra.max(0.0))
    }

    /// Builds the plant (see the module docs).
    ///
    /// # Errors
    /// As [`FlightSetup::jsbsim_config`], [`LinearPlant::new`] and
    /// [`JsbsimPlant::new`].
    pub fn build_plant(&self) -> Result<BuiltPlant, FlightError> {
        let cfg = match self.plant.hypothesis() {
            Some(h) => self.jsbsim_config(h)?,
            None => JsbsimConfig {
                delay_s: self.command_delay_s()?,
                rate_hz: self.options.plant_rate_hz,
                ..JsbsimConfig::default()
            },
        };
        build(self.plant, self.vehicle.model().transfer_function(), &cfg)
    }

    /// The scheme's autopilot with the options' configuration.
    ///
    /// # Errors
    /// As [`Autopilot::new`].
    pub fn autopilot(&self, design: &SchemeDesign) -> Result<Autopilot, FlightError> {
        Ok(Autopilot::new(design, &self.options.autopilot)?)
    }

    /// Flies the scenario on `plant` with `autopilot` ([`fly_with`]) and
    /// measures it ([`flight_metrics`]).
    ///
    /// # Errors
    /// As [`fly_with`] (a flight that cannot start).
    pub fn fly(
        &self,
        plant: &mut dyn Plant,
        autopilot: &mut Autopilot,
    ) -> Result<FlightResult, FlightError> {
        let options = FlightOptions {
            input_disturbance_gain: Some(self.vehicle.model().transfer_function().dc_gain()),
            ..self.options.flight.clone()
        };
        let trace = fly_with(plant, autopilot, &self.scenario, &options)?;
        let metrics = flight_metrics(&trace, &self.scenario);
        let ratio = (trace.ts_s / trace.dt_s).round() as u64;
        let plant_steps = (trace.len().saturating_sub(1)) as u64 * ratio;
        Ok(FlightResult {
            trace,
            metrics,
            plant_steps,
        })
    }
}

/// The JSBSim aircraft of `vehicle` under `hypothesis`: its folder `dir`
/// (the paper's aircraft for the paper's folder, else the matched one with
/// the vehicle's short-period target, which gives the physical
/// hypothesis's command-path lag).
///
/// # Errors
/// [`FlightError::Invalid`] when there is no folder (`None`) or it has no
/// airframe for `hypothesis`; the target's error for a model without a
/// short period.
pub fn aircraft_source(
    vehicle: &Vehicle,
    dir: Option<&AircraftDir>,
    hypothesis: PlantHypothesis,
) -> Result<AircraftSource, FlightError> {
    let v = vehicle;
    let Some(dir) = dir else {
        return Err(FlightError::Invalid(format!(
            "vehicle {}: the JSBSim plants need its matched aircraft (crate::vehicle::matched_aircraft)",
            v.name()
        )));
    };
    if !dir.hypotheses.contains(&hypothesis) {
        return Err(FlightError::Invalid(format!(
            "vehicle {}: its aircraft in {} has no {hypothesis} airframe (a model whose zero is in \
             the left half-plane has one airframe, identified: there is no right-half-plane zero \
             for a command-path lag to explain)",
            v.name(),
            dir.root.display()
        )));
    }
    if dir.origin == crate::vehicle::AircraftOrigin::Paper {
        return Ok(AircraftSource::Paper);
    }
    let target = ShortPeriodTarget::from_tf(&v.model().transfer_function().rational_part())?;
    Ok(AircraftSource::Matched {
        root: dir.root.clone(),
        target,
        element: dir.identified_element.clone(),
        envelope_m_s: v.flight().envelope_m_s,
    })
}

/// The existing JSBSim aircraft of `vehicle` (its `[aircraft]`, with its
/// command sign, altitude and envelope).
///
/// # Errors
/// [`FlightError::Invalid`] for a vehicle without `[aircraft]`;
/// [`FlightError::Aircraft`] when the model cannot be located (the
/// catalogue missing, an unknown name with the close ones).
pub fn existing_source(vehicle: &Vehicle) -> Result<AircraftSource, FlightError> {
    let Some(a) = vehicle.aircraft() else {
        return Err(FlightError::Invalid(format!(
            "vehicle {} has no [aircraft]: the plants aircraft and linearised-aircraft fly an \
             existing JSBSim model; its JSBSim plants are identified and physical (the matched \
             wing)",
            vehicle.name()
        )));
    };
    let f = vehicle.flight();
    Ok(AircraftSource::Existing {
        aircraft: a.existing()?,
        altitude_m: f.altitude_m,
        command_sign: a.command_sign,
        surface_lag_rad_s: a.surface_lag_rad_s,
        surface_range_norm: a.surface_range_norm.map(|[lo, hi]| (lo, hi)),
        envelope_m_s: f.envelope_m_s,
    })
}

/// Designs the scheme, builds the plant and the autopilot, flies the
/// scenario and measures it: [`FlightSetup`]'s stages in order.
///
/// # Errors
/// As the stages.
pub fn run_flight(setup: &FlightSetup) -> Result<FlightResult, FlightError> {
    let design = setup.design()?;
    let mut plant = setup.build_plant()?;
    let mut autopilot = setup.autopilot(&design)?;
    setup.fly(plant.as_plant(), &mut autopilot)
}
