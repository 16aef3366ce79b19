//! The real evaluator: each run flies the autopilot on the linear or the
//! JSBSim plant ([`crate::flight::fly_with`]) and measures the loop's
//! robustness margins *in the loop*, beside the linear design's margins of
//! the same loop.
//!
//! # What one run does
//! 1. Builds the plant at the run's conditions (trim speed, command delay,
//!    dispersions) and the scheme's autopilot (rate, rate limit, sensor noise
//!    seeded with the run's seed).
//! 2. Flies the spec's scenario (the paper's disturbance amplitudes and the
//!    run's turbulence and gust replacing the scenario's own when given):
//!    Table 2 metrics, saturation time, minimum airspeed, maximum alpha,
//!    failure reason.
//!    On a JSBSim plant ([`JsbsimPlant`]): the hypothesis's aircraft trimmed
//!    at the run's speed (one executive per run, reused by every probe
//!    flight through `Plant::reset`), the run's delay, the elevon
//!    effectiveness dispersion, JSBSim's random generator seeded with the
//!    run's seed, and the spec's throttle law.
//! 3. Linear margins of the loop broken at the plant input, three ways:
//!    - `lq`: `L_u = P (C_q + C_r K_Theta / s)` ([`loop_at_plant_input`],
//!      the continuous controller) with `P` the nominal `Q_d` at the run's
//!      delay;
//!    - `lp`: the same with `P` the plant's linearisation at the run's trim
//!      and delay (JSBSim's `FGLinearization` of the full longitudinal model
//!      at the plant's own trim point, times the elevon effectiveness,
//!      behind the hypothesis's command-path lag; at fixed throttle, so an
//!      airspeed-hold loop is not in it);
//!    - `ls`: the **sampled-data loop as flown** on that linearisation
//!      ([`crate::flight::sampled_loop`]): the plant held at the JSBSim step,
//!      the delay lines, the autopilot exactly as discretised at its rate;
//!      its margins are the exact eigenvalue boundary of the loop's
//!      monodromy matrix. `nl - ls` is the aircraft against its own linearisation; `ls - lp` is
//!      what sampling (hold, Tustin, delay-line steps) costs.
//!
//!    Each with its disk margin ([`crate::lti::disk_margin`], skew
//!    `margins.disk_skew`).
//! 4. Nonlinear margins (optional), in the same loop, same break point, by
//!    probe flights read with the growth-rate detector ([`super::probe`]),
//!    starting from the `ls` prediction. When the nominal probe diverges on
//!    a JSBSim plant, the same probe flies on the run's linearised plant to
//!    say whether the linear prediction shares the divergence.
//! 5. A hysteresis in the aircraft's command path judged against what the
//!    nominal probe's command swept (`hysteresis`): margins of the loop,
//!    or a limit cycle through the band.
//!
//! # Files
//! This file builds the evaluator and holds one run's sequence
//! (`FlightEvaluator::run`: fly, predict, probe, judge) and the probes;
//! `prediction` the linear margins of step 3 and the prediction the
//! probes start from; `hysteresis` step 5.
mod hysteresis;
mod prediction;

pub use prediction::{linear_margins, sampled_margins};

use num_complex::Complex64;

use super::exec::RunEvaluator;
use super::probe::{measure, Prediction, Prober};
use super::provenance::Provenance;
use super::run::record::{FailureKind, Margins, MarginsStatus, RunFailure, RunOutcome};
use super::run::RunParams;
use super::spec::{CampaignSpec, FlightSpec, MarginSpec};
use super::{CampaignError, EnvironmentFault};
use crate::aircraft::{self, MassDispersion, PlantHypothesis};
use crate::autopilot::{ActuatorConfig, AutopilotConfig, SensorConfig};
use crate::design::structure::loop_at_plant_input;
use crate::design::{Scheme, SchemeDesign};
use crate::flight::{
    BuiltPlant, FlightError, FlightOptions, FlightSetup, Gust, JsbsimPlant, LinearPlant, Plant,
    PlantKind, Scenario, ScenarioKind, SetupOptions, Turbulence, TurbulenceModel,
};
use crate::lti::{SampledLoop, TransferFunction};
use crate::profile::{timed, Phase};
use crate::vehicle::{AircraftDir, Vehicle};

/// The flight evaluator (see the module docs).
#[derive(Debug, Clone)]
pub struct FlightEvaluator {
    /// The vehicle flown (its model is the linear plant and `lq`'s `P`).
    vehicle: Vehicle,
    /// Its aircraft folder (JSBSim plants).
    aircraft: Option<AircraftDir>,
    designs: Vec<(Scheme, SchemeDesign)>,
    flight: FlightSpec,
    margins: MarginSpec,
    /// The JSBSim hypotheses the spec flies (their files are the
    /// provenance).
    hypotheses: Vec<PlantHypothesis>,
    /// The vehicle's existing aircraft (its paths and model) when the spec
    /// flies the plant `aircraft`: every file it flies with is hashed into
    /// the provenance ([`crate::fdm::files::model_files`]).
    existing_model: Option<(crate::fdm::FdmPaths, String)>,
}

/// Why a run could not be completed: a failure of the run (a row with
/// `status = failed`, its kind and detail) or a fault of the environment
/// (the campaign stops).
#[derive(Debug)]
enum RunError {
    Flight(RunFailure),
    Environment(EnvironmentFault),
}

/// A set-up failure ([`FailureKind::Setup`]): what every stage's message
/// is unless the stage names its kind ([`failed_as`]).
impl From<String> for RunError {
    fn from(s: String) -> Self {
        RunError::Flight(RunFailure::new(FailureKind::Setup, s))
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Flight(r) => f.write_str(&r.detail),
            RunError::Environment(e) => e.fmt(f),
        }
    }
}

/// The failure of a stage of kind `kind`, from its error.
fn failed_as<E: std::fmt::Display>(kind: FailureKind) -> impl Fn(E) -> RunError {
    move |e| RunError::Flight(RunFailure::new(kind, e.to_string()))
}

/// What a run's probes fly: the run's plant (after its main flight), the
/// probes' autopilot (ideal sensors), their set-up, and the plant's
/// linearisation with the command delay (the linearised plant a diverging
/// probe is flown on again).
struct Probed<'a> {
    plant: &'a mut dyn Plant,
    autopilot: &'a mut crate::autopilot::Autopilot,
    setup: &'a FlightSetup<'a>,
    lin: &'a TransferFunction,
    command_delay_s: f64,
}

/// A run plant's linearisation ([`FlightEvaluator::linearised`]).
pub(super) struct Linearised {
    /// The whole, with the command delay: the continuous plant the linear
    /// margins and a linearised re-flight take.
    pub tf: TransferFunction,
    /// The pitch model through the command path without the command-path
    /// lag (rational).
    pub path: TransferFunction,
    /// The command-path lag, which the JSBSim plant flies as a discrete
    /// block at its step (`None` but for the physical hypothesis).
    pub block: Option<TransferFunction>,
}

/// The matched wing's hypothesis of a plant (`None`: the linear plant and
/// the existing aircraft, which need no matched folder).
fn plant_hypothesis(p: PlantKind) -> Option<PlantHypothesis> {
    p.hypothesis().filter(|_| p.is_matched_wing())
}

/// A run's failure from a flight error: a fault of the environment when
/// the aircraft files cannot be read or written, else the flight's.
fn run_error(context: &str, e: &FlightError) -> RunError {
    let environment = matches!(e, FlightError::Aircraft(a) if a.is_environment_fault());
    let message = format!("{context}: {e}");
    if environment {
        RunError::Environment(EnvironmentFault::new(message))
    } else {
        RunError::Flight(RunFailure::new(FailureKind::Plant, message))
    }
}

impl FlightEvaluator {
    /// The evaluator of `spec`: its vehicle read ([`CampaignSpec::load_vehicle`],
    /// relative to `file`), its aircraft found or built into the cache
    /// ([`crate::vehicle::matched_aircraft`], or the spec's `aircraft`
    /// folder) when it flies a JSBSim plant, every scheme designed.
    ///
    /// # Errors
    /// As [`CampaignSpec::load_vehicle`] and [`FlightEvaluator::with_vehicle`];
    /// [`CampaignError::Vehicle`] when the aircraft cannot be found or built.
    pub fn new(spec: &CampaignSpec, file: &str) -> Result<Self, CampaignError> {
        let mut spec = spec.clone();
        let vehicle = spec.load_vehicle(file)?;
        Self::for_vehicle(&spec, file, vehicle)
    }

    /// The evaluator of `spec` (its vehicle loaded already,
    /// [`CampaignSpec::load_vehicle`]) flying `vehicle`: its matched
    /// aircraft located (the spec's `aircraft` folder, else the cache,
    /// built there on first use) where a plant flies it.
    ///
    /// # Errors
    /// As [`FlightEvaluator::new`].
    pub fn for_vehicle(
        spec: &CampaignSpec,
        file: &str,
        vehicle: Vehicle,
    ) -> Result<Self, CampaignError> {
        let aircraft = if spec.plants.iter().any(|p| p.is_matched_wing()) {
            let wrap = |source| CampaignError::Vehicle {
                file: file.to_string(),
                source: Box::new(source),
            };
            Some(match spec.aircraft_root(file) {
                Some(root) => AircraftDir::given(&vehicle, &root).map_err(wrap)?,
                None => crate::vehicle::matched_aircraft(&vehicle).map_err(wrap)?,
            })
        } else {
            None
        };
        Self::with_vehicle(spec, vehicle, aircraft)
    }

    /// The evaluator of `spec` flying `vehicle` with its aircraft folder
    /// (`None`: a spec without JSBSim plants): designs every scheme of the
    /// spec on the vehicle's model with its tuning.
    ///
    /// # Errors
    /// [`CampaignError::Setup`] if a design fails or the vehicle does not
    /// get a scheme (PFCD on another vehicle), or a JSBSim plant has no
    /// airframe in the folder.
    pub fn with_vehicle(
        spec: &CampaignSpec,
        vehicle: Vehicle,
        aircraft: Option<AircraftDir>,
    ) -> Result<Self, CampaignError> {
        let designs = spec
            .schemes
            .iter()
            .map(|&s| {
                vehicle
                    .design(s)
                    .map(|d| (s, d))
                    .map_err(|e| CampaignError::Setup(format!("design of {}: {e}", s.id())))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut hypotheses: Vec<PlantHypothesis> = spec
            .plants
            .iter()
            .filter_map(|&p| plant_hypothesis(p))
            .collect();
        hypotheses.sort_by_key(|h| h.model_name());
        hypotheses.dedup();
        let existing_model = if spec.plants.contains(&PlantKind::Aircraft) {
            // Located now (the catalogue, the model's name), not per run.
            match crate::flight::existing_source(&vehicle)
                .map_err(|e| CampaignError::Setup(format!("plant aircraft: {e}")))?
            {
                crate::flight::AircraftSource::Existing { aircraft, .. } => Some((
                    aircraft.location.paths.clone(),
                    aircraft.location.model.clone(),
                )),
                _ => None,
            }
        } else {
            None
        };
        if let Some(&h) = hypotheses.first() {
            let Some(dir) = &aircraft else {
                return Err(CampaignError::Setup(format!(
                    "plant {h} needs vehicle {}'s aircraft folder",
                    vehicle.name()
                )));
            };
            if let Some(h) = hypotheses.iter().find(|h| !dir.hypotheses.contains(h)) {
                return Err(CampaignError::Setup(format!(
                    "plant {h}: vehicle {}'s aircraft in {} has no {h} airframe (its model's zero is \
                     in the left half-plane: one airframe, identified, and no command-path lag to \
                     explain); fly plants = [\"identified\"]",
                    vehicle.name(),
                    dir.root.display()
                )));
            }
        }
        Ok(Self {
            vehicle,
            aircraft,
            designs,
            flight: spec.flight.clone(),
            margins: spec.margins.clone(),
            hypotheses,
            existing_model,
        })
    }

    /// The vehicle flown.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Its aircraft folder (`None` for a spec without JSBSim plants).
    pub fn aircraft(&self) -> Option<&AircraftDir> {
        self.aircraft.as_ref()
    }

    /// The design of scheme `s` (`None`: not a scheme of the spec).
    pub fn design(&self, s: Scheme) -> Option<&SchemeDesign> {
        self.designs.iter().find(|(n, _)| *n == s).map(|(_, d)| d)
    }

    fn dt_s(&self) -> f64 {
        1.0 / self.flight.jsbsim_rate_hz
    }

    /// The run's flight: its parameters and the spec's `[flight]` in the
    /// one assembly ([`FlightSetup`]); `scenario` is the spec's scenario or
    /// a probe's base; `noise`: the run's sensor noise (the main flight) or
    /// ideal sensors (the probes, the sampled-data loop).
    /// The main flight of run `p` as the campaign flies it (its scenario,
    /// sensor noise, rates, throttle law and dispersions): what `imcpitch
    /// fly --from DIR --run N` replays with [`crate::flight::run_flight`],
    /// to the bit.
    pub fn main_flight_setup(&self, p: &RunParams) -> FlightSetup<'_> {
        self.setup(p, self.flight.scenario, true)
    }

    fn setup(&self, p: &RunParams, scenario: ScenarioKind, noise: bool) -> FlightSetup<'_> {
        let autopilot = AutopilotConfig {
            rate_hz: self.flight.autopilot_rate_hz,
            actuator: ActuatorConfig {
                rate_limit_norm_per_s: p.rate_limit_per_s.is_finite().then_some(p.rate_limit_per_s),
                ..ActuatorConfig::default()
            },
            sensors: if noise {
                SensorConfig {
                    q_noise_std_rad_s: p.noise_q_rad_s,
                    theta_noise_std_rad: p.noise_theta_rad,
                    ..SensorConfig::default()
                }
            } else {
                SensorConfig::default()
            },
            seed: p.seed,
            ..AutopilotConfig::default()
        };
        FlightSetup {
            vehicle: &self.vehicle,
            aircraft: self.aircraft.as_ref(),
            scheme: p.scheme,
            plant: p.plant,
            scenario: self.scenario(p, scenario),
            options: SetupOptions {
                speed_m_s: p.speed_m_s,
                delay_s: p.delay_s,
                plant_rate_hz: self.flight.jsbsim_rate_hz,
                throttle: self.flight.throttle.mode(),
                elevon_effectiveness: 1.0 + p.elevon_effectiveness_pct / 100.0,
                // A dispersed copy of the aircraft files, written once per
                // run (aircraft::dispersion); zero = the nominal files.
                mass: MassDispersion {
                    mass_pct: p.mass_pct,
                    iyy_pct: p.iyy_pct,
                    cg_pct_mac: p.cg_pct,
                },
                plant_seed: p.seed,
                autopilot,
                flight: FlightOptions::default(),
            },
        }
    }

    /// The plant of a run ([`FlightSetup::build_plant`]).
    fn plant(&self, setup: &FlightSetup) -> Result<BuiltPlant, RunError> {
        setup
            .build_plant()
            .map_err(|e| run_error("JSBSim plant", &e))
    }

    /// The linearisation of a run's plant with its command delay (the
    /// linear plant is its own): for a JSBSim plant FGLinearization at the
    /// run's trim point on an executive that has just solved the trim,
    /// once per trim condition ([`JsbsimPlant::trim_linearisation_parts`]:
    /// q per unit command of the full longitudinal model, times the command
    /// sign and the elevon effectiveness, behind the hypothesis's
    /// command-path lag).
    fn linearised(&self, setup: &FlightSetup) -> Result<Linearised, RunError> {
        let delay_s = setup.command_delay_s().map_err(|e| e.to_string())?;
        let (path, block) = match setup.plant.hypothesis() {
            Some(h) if setup.plant.is_jsbsim() => {
                let cfg = setup
                    .jsbsim_config(h)
                    .map_err(|e| run_error("JSBSim plant", &e))?;
                // The plant's own failure first (a speed it cannot trim at),
                // as building the plant reports it.
                JsbsimPlant::trim_point_of(&cfg).map_err(|e| run_error("JSBSim plant", &e))?;
                JsbsimPlant::trim_linearisation_parts(&cfg).map_err(|e| {
                    failed_as(FailureKind::Linearisation)(format!("linearisation: {e}"))
                })?
            }
            _ => (
                self.vehicle.model().transfer_function().rational_part(),
                None,
            ),
        };
        let whole = match &block {
            Some(b) => path.series(b),
            None => path.clone(),
        };
        Ok(Linearised {
            tf: whole
                .rational_part()
                .with_delay(delay_s)
                .map_err(|e| e.to_string())?,
            path: path.rational_part(),
            block,
        })
    }

    /// Solves the trim condition of `setup`'s JSBSim plant and its
    /// linearisation ([`JsbsimPlant::trim_linearisation`]) into the cache;
    /// errors are left to the stages that report them.
    fn solve_condition(&self, setup: &FlightSetup) {
        if let Some(h) = setup.plant.hypothesis().filter(|_| setup.plant.is_jsbsim()) {
            if let Ok(cfg) = setup.jsbsim_config(h) {
                let _ = JsbsimPlant::trim_linearisation(&cfg);
            }
        }
    }

    /// Computes the trim points and linearisations that two or more of
    /// `runs` share, in parallel on the calling rayon pool, before the runs
    /// (which then find them computed: [`crate::flight::trim_cache`]).
    /// Results do not depend on it; failures are left to the runs.
    pub fn prepare_conditions(&self, runs: &[&RunParams]) {
        use rayon::prelude::*;
        // The conditions in the order of their first run, with their run
        // counts; `index` finds a condition's place (a campaign of random
        // speeds has as many conditions as runs).
        let mut seen: Vec<(crate::flight::JsbsimConfig, usize)> = Vec::new();
        let mut index: std::collections::HashMap<crate::flight::trim_cache::ConditionKey, usize> =
            std::collections::HashMap::new();
        for p in runs {
            let setup = self.setup(p, ScenarioKind::Small, false);
            let Some(h) = setup.plant.hypothesis().filter(|_| setup.plant.is_jsbsim()) else {
                continue;
            };
            let Ok(cfg) = setup.jsbsim_config(h) else {
                continue;
            };
            let Ok(key) = cfg.condition_key() else {
                continue;
            };
            match index.get(&key) {
                Some(&i) => seen[i].1 += 1,
                None => {
                    index.insert(key, seen.len());
                    seen.push((cfg, 1));
                }
            }
        }
        seen.retain(|s| s.1 > 1);
        seen.par_iter().with_max_len(1).for_each(|(cfg, _)| {
            let _ = JsbsimPlant::trim_linearisation(cfg);
        });
    }

    /// The run's scenario: the spec's, with the run's duration, disturbance
    /// amplitudes (where the scenario has eta / rho) and atmosphere, all
    /// from the run's parameters, so that its `runs.csv` row is what was
    /// flown (the spec puts a scenario's own values into the axes it
    /// leaves to their default, [`super::spec::Dispersions::apply_scenario`]).
    fn scenario(&self, p: &RunParams, kind: ScenarioKind) -> Scenario {
        let mut s = kind.scenario();
        s.duration_s = self.flight.duration_s;
        s.disturbance = self.flight.disturbance;
        if let Some(eta) = s.eta.as_mut() {
            eta.amplitude = p.eta_rad_s;
        }
        if let Some(rho) = s.rho.as_mut() {
            rho.amplitude = p.rho_rad;
        }
        s.atmosphere.turbulence = (p.turbulence_severity > 0.0 || p.turbulence_w20_m_s > 0.0)
            .then_some(Turbulence {
                model: TurbulenceModel::Milspec,
                windspeed_20ft_m_s: p.turbulence_w20_m_s,
                severity: p.turbulence_severity as u8,
            });
        s.atmosphere.gust = (p.gust_m_s != 0.0).then_some(Gust::standard(-p.gust_m_s));
        s
    }

    /// One run (the module docs' steps): fly the scenario, predict the
    /// margins from the linear loops, probe the nonlinear loop, judge what
    /// the probes read.
    fn run(&self, p: &RunParams) -> Result<RunOutcome, RunError> {
        let design = self
            .design(p.scheme)
            .ok_or_else(|| format!("scheme {} was not designed", p.scheme.id()))?;
        let setup = self.setup(p, self.flight.scenario, true);
        let mut ap = setup.autopilot(design).map_err(|e| e.to_string())?;
        // The main flight on a fresh plant, as `imcpitch fly` flies it, and
        // the probes after it on the same plant; the linearisation on a
        // plant of its own (FGLinearization leaves state in the executive
        // that a reset does not clear).
        // The run's trim condition solved and linearised in one go (its
        // linearisation needs an executive that has just trimmed); a
        // failure here is reported below, by the stage it belongs to.
        self.solve_condition(&setup);
        let mut built = self.plant(&setup)?;
        let flown = timed(Phase::Flight, || setup.fly(built.as_plant(), &mut ap))
            .map_err(|e| e.to_string())?;
        let lin = self.linearised(&setup)?;
        let mut out = RunOutcome::of_flight(&flown);
        let command_delay_s = setup.command_delay_s().map_err(|e| e.to_string())?;
        let mut notes = Vec::new();
        let probe_setup = self.probe_setup(p);
        let mut probe_ap = probe_setup.autopilot(design).map_err(|e| e.to_string())?;
        let pred = self.predict(
            design,
            p,
            &lin,
            command_delay_s,
            &mut probe_ap,
            &mut out,
            &mut notes,
        )?;
        if self.margins.enabled {
            let probed = Probed {
                plant: built.as_plant(),
                autopilot: &mut probe_ap,
                setup: &probe_setup,
                lin: &lin.tf,
                command_delay_s,
            };
            self.probe(design, p, probed, &pred, &mut out, &mut notes)?;
            if self.margins.rate_check && out.margins_status == MarginsStatus::Measured {
                self.rate_check(design, p, &pred, &mut out, &mut notes)?;
            }
        }
        out.note = notes.join("; ");
        Ok(out)
    }

    /// The nonlinear margins of run `p` by probe flights from the
    /// prediction `pred` ([`super::probe`]) into `out`: their status, the
    /// probe's drift explained, the linearised plant flown through the same
    /// probe where the nominal probe diverges on a JSBSim plant, and a
    /// hysteresis in the aircraft's command path judged
    /// ([`hysteresis::judge`]).
    fn probe(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
        probed: Probed<'_>,
        pred: &Prediction,
        out: &mut RunOutcome,
        notes: &mut Vec<String>,
    ) -> Result<(), RunError> {
        let Probed {
            plant,
            autopilot: probe_ap,
            setup: probe_setup,
            lin,
            command_delay_s,
        } = probed;
        let base = &probe_setup.scenario;
        let mut pr = Prober::new(plant, probe_ap, base, &self.margins);
        let measured = measure(&mut pr, pred).map_err(failed_as(FailureKind::Probe))?;
        out.margin_flights = pr.flights;
        out.plant_steps += pr.steps;
        let probe = pr.probe.clone();
        out.nl = measured.margins;
        out.nl_nominal_rate_per_s = measured.nominal.rate_per_s;
        out.nl_drift_per_s = measured.nominal.drift_per_s;
        out.margins_status = if !measured.nominal_unstable {
            MarginsStatus::Measured
        } else if measured.nominal.failure.is_some() {
            MarginsStatus::ProbeFailed
        } else {
            MarginsStatus::LoopUnstable
        };
        if pr.unresolved_saturation > 0 && out.margins_status == MarginsStatus::Measured {
            out.margins_status = MarginsStatus::Saturated;
            out.nl = Margins::NAN;
        }
        notes.extend(measured.notes);
        // A probe whose speed drifted: the sampled-data margins at the
        // mean speed of the probe explain what the drift did.
        notes.extend(self.drift_note(design, p, measured.nominal.airspeed_change_m_s));
        if measured.nominal_unstable && p.plant != PlantKind::Linear {
            // Does the linear prediction see it? The same probe and the
            // same detector on the linearised plant (JSBSim's
            // FGLinearization at this run's trim, with the run's delay).
            let mut lin_plant =
                LinearPlant::new(&lin.rational_part(), command_delay_s, self.dt_s())
                    .map_err(|e| e.to_string())?;
            let mut lin_ap = probe_setup.autopilot(design).map_err(|e| e.to_string())?;
            let mut lpr = Prober::new(&mut lin_plant, &mut lin_ap, &probe, &self.margins);
            let r = lpr
                .read(crate::flight::LoopBreak::default())
                .map_err(failed_as(FailureKind::Probe))?;
            notes.push(if r.unstable() {
                "the linearised closed loop diverges too in the same probe".into()
            } else {
                "the linearised closed loop is stable in the same probe: the divergence is nonlinear".into()
            });
            out.margin_flights += lpr.flights;
            out.plant_steps += lpr.steps;
        }
        let band = self
            .vehicle
            .aircraft()
            .and_then(|a| a.surface_hysteresis_norm)
            .filter(|h| *h > 0.0);
        if let (PlantKind::Aircraft, Some(band)) = (p.plant, band) {
            hysteresis::judge(band, measured.nominal.command_pp_norm, out, notes);
        }
        Ok(())
    }

    /// `[margins] rate_check`: run `p`'s margins measured again, on a plant
    /// of their own at twice the plant rate (a JSBSim plant's own trim at
    /// that rate; the linear plant held at half the step),
    /// by the same probes from the same prediction, into `out.nl2x`; a
    /// reading that is not a measurement leaves `nl2x` NaN with a note.
    fn rate_check(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
        pred: &Prediction,
        out: &mut RunOutcome,
        notes: &mut Vec<String>,
    ) -> Result<(), RunError> {
        let mut setup = self.probe_setup(p);
        setup.options.plant_rate_hz *= 2.0;
        let hz = setup.options.plant_rate_hz;
        let mut built = match setup.build_plant() {
            Ok(b) => b,
            Err(e) => {
                notes.push(format!("rate check at {hz} Hz: the plant failed: {e}"));
                return Ok(());
            }
        };
        let mut ap = setup.autopilot(design).map_err(|e| e.to_string())?;
        let mut pr = Prober::new(built.as_plant(), &mut ap, &setup.scenario, &self.margins);
        let measured = measure(&mut pr, pred).map_err(failed_as(FailureKind::Probe))?;
        out.margin_flights += pr.flights;
        out.plant_steps += pr.steps;
        if measured.nominal_unstable || pr.unresolved_saturation > 0 {
            notes.push(format!(
                "rate check at {hz} Hz: no measurement (the nominal probe {})",
                if measured.nominal_unstable {
                    "diverges"
                } else {
                    "saturates"
                }
            ));
        } else {
            out.nl2x = measured.margins;
        }
        Ok(())
    }

    /// The disk skew of the margins' disks (`[margins] disk_skew`).
    pub fn margins_skew(&self) -> f64 {
        self.margins.disk_skew
    }

    /// The loop of run `p` at the plant input as the margins see it: the
    /// sampled-data loop as flown (the `ls_*` margins) and the continuous
    /// controller's loop on the same linearisation (`lp_*`) evaluated at
    /// the frequencies `omega_rad_s`, for charts.
    ///
    /// # Errors
    /// A message naming what failed (scheme not designed, trim, the loop).
    pub fn loops_of(
        &self,
        p: &RunParams,
        omega_rad_s: &[f64],
    ) -> Result<(SampledLoop, Vec<Complex64>), String> {
        let design = self
            .design(p.scheme)
            .ok_or_else(|| format!("scheme {} was not designed", p.scheme.id()))?;
        let setup = self.probe_setup(p);
        let lin = self.linearised(&setup).map_err(|e| e.to_string())?;
        let mut ap = setup.autopilot(design).map_err(|e| e.to_string())?;
        let delay_s = setup.command_delay_s().map_err(|e| e.to_string())?;
        let sl = self
            .flown_loop(&mut ap, &lin, delay_s, p.plant)
            .map_err(|e| format!("sampled-data loop: {e}"))?;
        let lp = loop_at_plant_input(design, &lin.tf);
        Ok((sl, omega_rad_s.iter().map(|&w| lp(w)).collect()))
    }

    /// The probes' set-up of run `p`: the run's conditions, the `small`
    /// scenario, ideal sensors (what the margins fly, and the benchmark's
    /// plant).
    pub fn probe_setup(&self, p: &RunParams) -> FlightSetup<'_> {
        self.setup(p, ScenarioKind::Small, false)
    }

    /// The plant of `setup` as a run builds it (the trim of its condition
    /// from the evaluator's cache, the aircraft of its hypothesis).
    ///
    /// # Errors
    /// The plant's error as text (trim, aircraft files).
    pub fn built_plant(&self, setup: &FlightSetup) -> Result<BuiltPlant, String> {
        self.plant(setup).map_err(|e| e.to_string())
    }
}

impl RunEvaluator for FlightEvaluator {
    fn name(&self) -> &'static str {
        "flight"
    }

    /// The plants' support of the spec's axes
    /// ([`CampaignSpec::check_plant_support`]).
    fn check(&self, spec: &CampaignSpec, file: &str) -> Result<(), CampaignError> {
        spec.check_plant_support(file)
    }

    /// JSBSim's version and the SHA-256 of the aircraft files in the
    /// vehicle's aircraft folder for the JSBSim plants of the spec (none
    /// for a linear-only campaign), and the vehicle's content hash (none
    /// for the paper's vehicle).
    fn provenance(&self) -> Result<Provenance, EnvironmentFault> {
        let vehicle_sha256 = (!self.vehicle.is_paper()).then(|| self.vehicle.content_sha256());
        if let Some((paths, model)) = &self.existing_model {
            // Every file the existing aircraft flies with: its folder and
            // the engines, propellers and systems it names from JSBSim's
            // shared folders.
            let sha = aircraft::model_files_sha256(paths, model)
                .map_err(|e| EnvironmentFault::new(format!("aircraft files: {e}")))?;
            return Ok(Provenance {
                jsbsim_version: Some(crate::fdm::jsbsim_version().to_string()),
                aircraft_sha256: Some(sha),
                vehicle_sha256,
                ..Provenance::program_only()
            });
        }
        let Some(dir) = self
            .aircraft
            .as_ref()
            .filter(|_| !self.hypotheses.is_empty())
        else {
            return Ok(Provenance {
                vehicle_sha256,
                ..Provenance::program_only()
            });
        };
        let sha = aircraft::files_sha256(&dir.root, &self.hypotheses)
            .map_err(|e| EnvironmentFault::new(format!("aircraft files: {e}")))?;
        Ok(Provenance {
            jsbsim_version: Some(crate::fdm::jsbsim_version().to_string()),
            aircraft_sha256: Some(sha),
            vehicle_sha256,
            ..Provenance::program_only()
        })
    }

    fn prepare(&self, runs: &[&RunParams]) {
        self.prepare_conditions(runs);
    }

    fn evaluate(&self, params: &RunParams) -> Result<RunOutcome, EnvironmentFault> {
        // A failure may be the environment's: aircraft files that vanished
        // (or became unreadable) while the campaign ran fail the load, not
        // the flight (and the shared trim condition's load reports it as an
        // environment fault). Then the run stays undone for --resume, and
        // the campaign stops (exit 2), instead of a failed row that resume
        // keeps.
        let vanished = |index: u64| {
            self.provenance().err().map(|fault| {
                EnvironmentFault::new(format!(
                    "run {index}: the aircraft files are gone or unreadable ({fault}); the run is left for --resume"
                ))
            })
        };
        let outcome = match self.run(params) {
            Ok(o) => o,
            Err(RunError::Flight(reason)) => RunOutcome::failed(reason),
            Err(RunError::Environment(fault)) => {
                return Err(vanished(params.index).unwrap_or(fault))
            }
        };
        if outcome.failure.is_some() {
            if let Some(fault) = vanished(params.index) {
                return Err(fault);
            }
        }
        Ok(outcome)
    }
}
