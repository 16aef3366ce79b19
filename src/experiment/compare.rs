//! `compare`: every scheme of a vehicle flown on its linear model, on
//! JSBSim's linearisation of its aircraft and on the aircraft itself, with
//! the same autopilot and scenario, through the one flight assembly
//! ([`run_flight`]); Table 2's metrics side by side with the differences
//! (nonlinear minus reference).

use serde::Serialize;

use crate::design::tables::Table2Metrics;
use crate::design::Scheme;
use crate::flight::{
    run_flight, DisturbanceReading, FlightError, FlightMetrics, FlightResult, FlightSetup,
    PlantKind, Scenario, ScenarioKind, SetupOptions, ThrottleMode,
};
use crate::vehicle::{AircraftDir, Vehicle};

/// One comparison: a name, the flight set-up and the plants, the linear
/// model first; each JSBSim plant is compared with the linear model and,
/// when its linearisation is in the list right before it, with that too.
#[derive(Debug, Clone)]
pub struct CompareCase {
    /// Short name (CSV `case` column, figure names).
    pub name: String,
    /// What it flies, in words (the report).
    pub what: String,
    /// The scenario.
    pub scenario: Scenario,
    /// The flight options.
    pub options: SetupOptions,
    /// The plants, in order.
    pub plants: Vec<PlantKind>,
}

/// What the standard cases start from: the command line's options, the
/// airspeed hold's gains and the disturbance reading.
#[derive(Debug, Clone)]
pub struct CaseBase {
    /// Options (the throttle is each case's own).
    pub options: SetupOptions,
    /// The airspeed hold the cases that hold the airspeed use.
    pub airspeed_hold: ThrottleMode,
    /// How eta and rho act in the cases that do not set it.
    pub disturbance: DisturbanceReading,
}

/// Where a case's JSBSim plants come from: the vehicle's existing aircraft
/// (its `[aircraft]`), or its matched wing's folder.
#[derive(Debug, Clone, Copy)]
pub enum CaseAircraft<'a> {
    /// The vehicle flies its `[aircraft]`: plants `linearised-aircraft` and
    /// `aircraft` stand for the identified ones, and there is no physical
    /// hypothesis.
    Existing,
    /// The matched wing's folder (`None`: the linear plant only).
    Matched(Option<&'a AircraftDir>),
}

impl<'a> CaseAircraft<'a> {
    /// The vehicle's: existing when it has `[aircraft]`, else `dir`.
    pub fn of(vehicle: &Vehicle, dir: Option<&'a AircraftDir>) -> Self {
        if vehicle.aircraft().is_some() {
            CaseAircraft::Existing
        } else {
            CaseAircraft::Matched(dir)
        }
    }
}

/// The plants of a case the vehicle's aircraft has (a minimum-phase
/// vehicle has no physical hypothesis; an existing aircraft has its own
/// plants in place of the identified ones and no physical hypothesis).
fn available(plants: &[PlantKind], aircraft: CaseAircraft) -> Vec<PlantKind> {
    plants
        .iter()
        .filter_map(|&p| match aircraft {
            CaseAircraft::Existing => match p {
                PlantKind::Identified => Some(PlantKind::Aircraft),
                PlantKind::LinearisedIdentified => Some(PlantKind::LinearisedAircraft),
                PlantKind::Physical | PlantKind::LinearisedPhysical => None,
                other => Some(other),
            },
            CaseAircraft::Matched(dir) => p
                .hypothesis()
                .is_none_or(|h| dir.is_some_and(|a| a.hypotheses.contains(&h)))
                .then_some(p),
        })
        .collect()
}

/// The three standard cases: the paper's scenario in the sensor reading
/// and in the input reading (airspeed held, which the 30 deg climb needs;
/// the linearisations are left out, they hold the throttle), and the small
/// step with the throttle at trim against the JSBSim linearisations too.
/// The plants are those the vehicle's aircraft has.
pub fn standard_cases(base: &CaseBase, aircraft: CaseAircraft) -> Vec<CompareCase> {
    let with = |scenario: ScenarioKind, disturbance, throttle| {
        let mut sc = scenario.scenario();
        sc.disturbance = disturbance;
        (
            sc,
            SetupOptions {
                throttle,
                ..base.options.clone()
            },
        )
    };
    let (paper, paper_o) = with(ScenarioKind::Paper, base.disturbance, base.airspeed_hold);
    let (paper_input, paper_input_o) = with(
        ScenarioKind::Paper,
        DisturbanceReading::Input,
        base.airspeed_hold,
    );
    let (small, small_o) = with(
        ScenarioKind::Small,
        base.disturbance,
        ThrottleMode::HoldTrim,
    );
    let nl = [
        PlantKind::Linear,
        PlantKind::Identified,
        PlantKind::Physical,
    ];
    vec![
        CompareCase {
            name: "paper".into(),
            what: "the paper's scenario (pi/6 step, eta at 3.5 s, rho at 4.5 s) in the paper's sensor reading \
                   (eta added to the measured q and, integrated, to the measured theta, rho to the measured theta; \
                   on JSBSim the aircraft itself pitches away), airspeed held by the throttle PI"
                .into(),
            scenario: paper,
            options: paper_o,
            plants: available(&nl, aircraft),
        },
        CompareCase {
            name: "paper-input".into(),
            what: "the paper's scenario with eta and rho read as input-equivalent moments the airframe feels \
                   (a step of eta/Q_d(0) at 3.5 s and a 0.2 s pulse of area rho/Q_d(0) at 4.5 s at the plant input; \
                   the measurements are not modified), airspeed held by the throttle PI"
                .into(),
            scenario: paper_input,
            options: paper_input_o,
            plants: available(&nl, aircraft),
        },
        CompareCase {
            name: "small".into(),
            what: "0.05 rad step, throttle at trim (the linearisations hold it too)".into(),
            scenario: small,
            options: small_o,
            plants: available(
                &[
                    PlantKind::Linear,
                    PlantKind::LinearisedIdentified,
                    PlantKind::Identified,
                    PlantKind::LinearisedPhysical,
                    PlantKind::Physical,
                ],
                aircraft,
            ),
        },
    ]
}

/// A case flown with other plants: the linear model first, then for each
/// hypothesis the aircraft has its linearisation (when `linearised`) and
/// the aircraft.
pub fn single_case(
    name: &str,
    what: String,
    scenario: Scenario,
    options: SetupOptions,
    linearised: bool,
    aircraft: CaseAircraft,
) -> CompareCase {
    let mut plants = vec![PlantKind::Linear];
    for (lin, nl) in [
        (PlantKind::LinearisedIdentified, PlantKind::Identified),
        (PlantKind::LinearisedPhysical, PlantKind::Physical),
    ] {
        if linearised {
            plants.push(lin);
        }
        plants.push(nl);
    }
    CompareCase {
        name: name.into(),
        what,
        scenario,
        options,
        plants: available(&plants, aircraft),
    }
}

/// One CSV row of `linear-vs-nonlinear.csv`.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRow {
    /// Which comparison case.
    pub case: String,
    /// Scheme name.
    pub scheme: &'static str,
    /// Plant name.
    pub plant: &'static str,
    /// "value", "delta-vs-qd" or "delta-vs-linearised" (nonlinear minus
    /// the reference).
    pub kind: &'static str,
    /// How eta and rho acted: "sensor" or "input".
    pub disturbance: &'static str,
    /// Settling time, s.
    pub ts_s: f64,
    /// Undershoot peak, rad.
    pub undershoot_rad: f64,
    /// Overshoot peak, rad.
    pub peak_rad: f64,
    /// Zero-crossing time, s.
    pub tzc_s: f64,
    /// Whether eta and rho are rejected (a delta row: whether both agree).
    pub rejects_disturbances: Option<bool>,
    /// Tracking error at the end of the tracking window, rad.
    pub ss_error_rad: f64,
    /// Error at the end of the flight, rad.
    pub final_error_rad: f64,
    /// Time on the limiter, s.
    pub saturation_time_s: f64,
    /// Largest |elevon - trim|.
    pub max_abs_command_norm: f64,
    /// Smallest airspeed, m/s.
    pub min_airspeed_m_s: f64,
    /// Largest angle of attack, rad.
    pub max_alpha_rad: f64,
    /// Failure reason and time, if any.
    pub failure: String,
}

impl CompareRow {
    fn value(case: &str, scheme: Scheme, plant: PlantKind, m: &FlightMetrics) -> Self {
        let t = m.table2;
        let g = |f: fn(&Table2Metrics) -> f64| t.as_ref().map_or(f64::NAN, f);
        CompareRow {
            case: case.to_string(),
            scheme: scheme.name(),
            plant: plant.id(),
            kind: "value",
            disturbance: m.disturbance.id(),
            ts_s: g(|t| t.ts_s),
            undershoot_rad: g(|t| t.undershoot_rad),
            peak_rad: g(|t| t.peak_rad),
            tzc_s: g(|t| t.tzc_s),
            rejects_disturbances: t.map(|t| t.rejects_disturbances),
            ss_error_rad: g(|t| t.ss_error_rad),
            final_error_rad: g(|t| t.final_error_rad),
            saturation_time_s: m.saturation_time_s,
            max_abs_command_norm: m.max_abs_command_norm,
            min_airspeed_m_s: m.min_airspeed_m_s,
            max_alpha_rad: m.max_alpha_rad,
            failure: m
                .failure
                .clone()
                .map_or(String::new(), |f| format!("{f} at {:.3} s", m.failure_t_s)),
        }
    }

    fn delta(a: &CompareRow, reference: &CompareRow, kind: &'static str) -> Self {
        CompareRow {
            case: a.case.clone(),
            scheme: a.scheme,
            plant: a.plant,
            kind,
            disturbance: a.disturbance,
            ts_s: a.ts_s - reference.ts_s,
            undershoot_rad: a.undershoot_rad - reference.undershoot_rad,
            peak_rad: a.peak_rad - reference.peak_rad,
            tzc_s: a.tzc_s - reference.tzc_s,
            rejects_disturbances: match (a.rejects_disturbances, reference.rejects_disturbances) {
                (Some(x), Some(y)) => Some(x == y),
                _ => None,
            },
            ss_error_rad: a.ss_error_rad - reference.ss_error_rad,
            final_error_rad: a.final_error_rad - reference.final_error_rad,
            saturation_time_s: a.saturation_time_s - reference.saturation_time_s,
            max_abs_command_norm: a.max_abs_command_norm - reference.max_abs_command_norm,
            min_airspeed_m_s: f64::NAN,
            max_alpha_rad: f64::NAN,
            failure: a.failure.clone(),
        }
    }
}

/// One scheme's flights in a case, in the case's plant order.
#[derive(Debug)]
pub struct SchemeFlights {
    /// The scheme.
    pub scheme: Scheme,
    /// `(plant, flight)` in the case's order.
    pub flights: Vec<(PlantKind, FlightResult)>,
}

/// One case flown.
#[derive(Debug)]
pub struct CaseResult {
    /// The case.
    pub case: CompareCase,
    /// Every scheme's flights.
    pub schemes: Vec<SchemeFlights>,
    /// The value rows (scheme by scheme, plant by plant).
    pub rows: Vec<CompareRow>,
    /// The difference rows, each with what it is the difference from
    /// (`Q_d`, `its linearisation`).
    pub deltas: Vec<(CompareRow, &'static str)>,
}

impl CaseResult {
    /// Number of flights that did not complete.
    pub fn failures(&self) -> usize {
        self.schemes
            .iter()
            .flat_map(|s| &s.flights)
            .filter(|(_, f)| !f.metrics.completed)
            .count()
    }
}

/// What [`compare`] reports while it flies.
#[derive(Debug, Clone, Copy)]
pub enum CompareEvent<'a> {
    /// About to fly `scheme` on `plant` in case `case`.
    Flying {
        /// The case's name.
        case: &'a str,
        /// The scheme.
        scheme: Scheme,
        /// The plant.
        plant: PlantKind,
    },
    /// That flight is done; whether it completed.
    Flown {
        /// Whether it completed.
        completed: bool,
    },
}

/// Flies every case with every scheme of the vehicle
/// ([`Vehicle::schemes`]) on every plant of the case.
///
/// # Errors
/// As [`run_flight`] (a flight that cannot be set up or started).
pub fn compare(
    vehicle: &Vehicle,
    aircraft: Option<&AircraftDir>,
    cases: Vec<CompareCase>,
    on_event: &mut dyn FnMut(CompareEvent),
) -> Result<Vec<CaseResult>, FlightError> {
    let mut out = Vec::new();
    for case in cases {
        let mut rows = Vec::new();
        let mut deltas = Vec::new();
        let mut schemes = Vec::new();
        for scheme in vehicle.schemes() {
            let mut flown: Vec<(PlantKind, FlightResult)> = Vec::new();
            for &plant in &case.plants {
                on_event(CompareEvent::Flying {
                    case: &case.name,
                    scheme,
                    plant,
                });
                let setup = FlightSetup {
                    vehicle,
                    aircraft,
                    scheme,
                    plant,
                    scenario: case.scenario.clone(),
                    options: case.options.clone(),
                };
                let f = run_flight(&setup)?;
                on_event(CompareEvent::Flown {
                    completed: f.metrics.completed,
                });
                flown.push((plant, f));
            }
            let vals: Vec<CompareRow> = flown
                .iter()
                .map(|(p, f)| CompareRow::value(&case.name, scheme, *p, &f.metrics))
                .collect();
            for (i, (plant, _)) in flown.iter().enumerate() {
                if plant.is_jsbsim() {
                    deltas.push((CompareRow::delta(&vals[i], &vals[0], "delta-vs-qd"), "Q_d"));
                    if i > 0 && !flown[i - 1].0.is_jsbsim() && flown[i - 1].0 != PlantKind::Linear {
                        deltas.push((
                            CompareRow::delta(&vals[i], &vals[i - 1], "delta-vs-linearised"),
                            "its linearisation",
                        ));
                    }
                }
            }
            rows.extend(vals);
            schemes.push(SchemeFlights {
                scheme,
                flights: flown,
            });
        }
        out.push(CaseResult {
            case,
            schemes,
            rows,
            deltas,
        });
    }
    Ok(out)
}
