//! The campaign specification: a TOML file, parsed with serde
//! (`deny_unknown_fields` everywhere, so a misspelt field is an error) and
//! validated up front, before anything is written. Every error names the
//! file and the dotted field.
//!
//! # Format
//!
//! ```toml
//! name = "speed-delay"          # output folder results/campaign-<name>
//! seed = 498                    # campaign seed (per-run seeds derive from it)
//! sampling = "grid"             # grid | random | lhs (Latin hypercube)
//! # runs = 64                   # random/lhs only: samples per scheme x plant
//! schemes = ["imc-i"]           # imc-s | imc-i | ls-i | pfcd
//! plants = ["identified"]       # identified | physical | linear | aircraft
//!                               # (default: the vehicle's own, aircraft
//!                               # with [aircraft], else identified)
//!
//! [flight]
//! scenario = "small"            # paper | paper-step | small | doublet | turbulence
//! duration_s = 6.0
//! autopilot_rate_hz = 200.0
//! jsbsim_rate_hz = 1000.0
//! throttle = "hold-trim"        # hold-trim | airspeed-hold (JSBSim plants)
//! disturbance = "sensor"        # sensor | input: how eta and rho act
//!                               # (crate::flight::DisturbanceReading)
//!
//! [dispersions]                 # each: a number, {value}, {values=[..]}, or {min,max[,points]}
//! speed_m_s = { min = 12.0, max = 25.0, points = 6 }
//! delay_s = { min = 0.03, max = 0.15, points = 5 }
//! mass_pct = 0.0
//!
//! [margins]
//! enabled = true
//! method = "confirm"            # or "bisection" (the reference)
//!
//! [requirements]                # pass/fail per run and per campaign
//! preset = "mil-f-9490d"        # see requirements
//! nl_dm_s = { min = 0.05 }
//! failure_rate = { max = 0.0 }
//! ```
//!
//! Validation agrees with what the evaluator and the aircraft accept, so
//! that `--check` never calls a spec valid whose runs would all fail: the
//! JSBSim plants' flight envelope ([`crate::aircraft::ENVELOPE_M_S`]) and
//! integration rates ([`crate::flight::JSBSIM_RATE_RANGE_HZ`]), the
//! autopilot's own rate check, the delay lines' length
//! ([`crate::flight::MAX_DELAY_STEPS`] steps, for the command delay and the
//! margin search's extra delay), the longest flight
//! ([`crate::flight::MAX_SCENARIO_DURATION_S`], probes stretched by
//! `1/gain_min` included), a flight that observes its scenario's last event
//! for [`MIN_OBSERVATION_S`], a name that fits a folder name, at least one
//! point per grid axis, and the run cap [`MAX_RUNS`], computed without
//! building the grid.
//!
//! A range `{ min, max, points }` is a grid axis (`points` values, ends
//! included) under `sampling = "grid"`; under `random`/`lhs` a range is a
//! uniform distribution and `points` is rejected. `{ values = [..] }` is a
//! categorical axis: crossed under `grid`, drawn uniformly otherwise.
//! Schemes and plants are always crossed with the numeric samples (common
//! random numbers: every scheme and plant flies the same dispersions).

pub mod requirements;
pub mod search;
pub mod support;

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

use super::axes::{dispersion_axes, VehicleNominal, N_AXES};
use super::CampaignError;
use crate::design::Scheme;
use crate::flight::{PlantKind, ScenarioKind, ThrottleLaw};
use requirements::Requirements;

/// The paper's pitch-rate disturbance eta (rad/s), sec. 6 scenario.
pub const PAPER_ETA_RAD_S: f64 = -0.05;
/// The paper's pitch-angle disturbance rho = -0.2 pi/6 (rad), sec. 6 scenario.
pub const PAPER_RHO_RAD: f64 = -0.2 * std::f64::consts::PI / 6.0;

/// One swept or fixed parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Axis {
    /// A single value.
    Fixed(f64),
    /// A range: a grid axis with `points` values (grid sampling) or a uniform
    /// distribution (random / Latin hypercube).
    Range {
        /// Lower end (included).
        min: f64,
        /// Upper end (included).
        max: f64,
        /// Number of grid points (grid sampling only).
        points: Option<usize>,
    },
    /// A list of values (categorical).
    Values(Vec<f64>),
}

impl Axis {
    /// Whether this axis has more than one value.
    pub fn is_swept(&self) -> bool {
        match self {
            Axis::Fixed(_) => false,
            Axis::Range { min, max, .. } => min != max,
            Axis::Values(v) => v.len() > 1,
        }
    }

    /// Number of grid values ([`Self::grid_values`]'s length), computed
    /// without building the grid: a typo such as `points = 4294967296` is
    /// refused by the run cap before anything is allocated.
    pub fn grid_len(&self) -> usize {
        match self {
            Axis::Fixed(_) => 1,
            Axis::Values(v) => v.len(),
            Axis::Range { points, .. } => points.unwrap_or(1).max(1),
        }
    }

    /// The grid values (grid sampling): ends included, evenly spaced. Call
    /// it on validated specs only (the run cap bounds its length).
    pub fn grid_values(&self) -> Vec<f64> {
        match self {
            Axis::Fixed(v) => vec![*v],
            Axis::Values(v) => v.clone(),
            Axis::Range { min, max, points } => {
                let n = points.unwrap_or(1).max(1);
                if n == 1 {
                    return vec![*min];
                }
                (0..n)
                    .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
                    .collect()
            }
        }
    }

    /// Maps a unit-interval coordinate `u` in [0, 1) to a value (random and
    /// Latin-hypercube sampling): uniform on a range, equiprobable choice on
    /// a list.
    pub fn at_unit(&self, u: f64) -> f64 {
        match self {
            Axis::Fixed(v) => *v,
            Axis::Range { min, max, .. } => min + (max - min) * u,
            Axis::Values(v) => {
                let i = ((u * v.len() as f64) as usize).min(v.len() - 1);
                v[i]
            }
        }
    }

    /// The smallest value the axis can take (its [`Axis::max_value`]'s twin).
    pub fn min_value(&self) -> f64 {
        match self {
            Axis::Fixed(v) => *v,
            Axis::Range { min, max, .. } => min.min(*max),
            Axis::Values(v) => v.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }

    /// The largest value the axis can take (NaN-free axes: validated).
    pub fn max_value(&self) -> f64 {
        match self {
            Axis::Fixed(v) => *v,
            Axis::Range { min, max, .. } => min.max(*max),
            Axis::Values(v) => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The first value the axis can take outside `[lo, hi]` (NaN included).
    fn all_within(&self, lo: f64, hi: f64) -> Option<f64> {
        let vals: Vec<f64> = match self {
            Axis::Fixed(v) => vec![*v],
            Axis::Range { min, max, .. } => vec![*min, *max],
            Axis::Values(v) => v.clone(),
        };
        vals.into_iter().find(|v| v.is_nan() || *v < lo || *v > hi)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisTable {
    value: Option<f64>,
    values: Option<Vec<f64>>,
    min: Option<f64>,
    max: Option<f64>,
    points: Option<usize>,
}

impl<'de> Deserialize<'de> for Axis {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Axis;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number, { value = x }, { values = [..] } or { min = a, max = b, points = n }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Axis, E> {
                Ok(Axis::Fixed(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Axis, E> {
                Ok(Axis::Fixed(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Axis, E> {
                Ok(Axis::Fixed(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Axis, A::Error> {
                let t = AxisTable::deserialize(de::value::MapAccessDeserializer::new(map))?;
                match (t.value, t.values, t.min, t.max) {
                    (Some(v), None, None, None) if t.points.is_none() => Ok(Axis::Fixed(v)),
                    (None, Some(v), None, None) if t.points.is_none() => Ok(Axis::Values(v)),
                    (None, None, Some(min), Some(max)) => Ok(Axis::Range {
                        min,
                        max,
                        points: t.points,
                    }),
                    _ => Err(de::Error::custom(
                        "an axis table takes exactly one of `value`, `values`, or `min` + `max` (+ `points`)",
                    )),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// The plants a campaign flies, in the order its messages list them: the
/// nonlinear ones and the linear reference (the linearised plants are
/// `fly`'s and `compare`'s; a campaign's linear reference is `linear`).
pub const CAMPAIGN_PLANTS: [PlantKind; 4] = [
    PlantKind::Identified,
    PlantKind::Physical,
    PlantKind::Linear,
    PlantKind::Aircraft,
];

/// The ids of [`CAMPAIGN_PLANTS`].
const CAMPAIGN_PLANT_IDS: [&str; 4] = ["identified", "physical", "linear", "aircraft"];

/// Reads `plants = [..]`: each a [`PlantKind`] of [`CAMPAIGN_PLANTS`],
/// any other plant refused as an unknown one (the message lists the
/// campaign's plants).
fn campaign_plants<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<PlantKind>, D::Error> {
    struct CampaignPlant(PlantKind);
    impl<'de> Deserialize<'de> for CampaignPlant {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let id = String::deserialize(d)?;
            CAMPAIGN_PLANTS
                .into_iter()
                .find(|p| p.id() == id)
                .map(CampaignPlant)
                .ok_or_else(|| de::Error::unknown_variant(&id, &CAMPAIGN_PLANT_IDS))
        }
    }
    Ok(Vec::<CampaignPlant>::deserialize(d)?
        .into_iter()
        .map(|p| p.0)
        .collect())
}

/// How the numeric dispersions are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Full factorial grid of every swept axis.
    Grid,
    /// Independent uniform draws (`runs` samples).
    Random,
    /// Latin hypercube (`runs` strata per axis, McKay et al. 1979).
    Lhs,
}

crate::names::named_enum! {
    Sampling: "sampling" {
        Grid => "grid",
        Random => "random",
        Lhs => "lhs",
    }
}

/// The `[flight]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(from = "FlightSpecFile")]
pub struct FlightSpec {
    /// Scenario flown by each run (metrics of Table 2 come from it).
    pub scenario: ScenarioKind,
    /// Flight duration (s; default: the scenario's own, 6 s for `small`).
    pub duration_s: f64,
    /// Autopilot rate (Hz).
    #[serde(default = "default_ap_rate")]
    pub autopilot_rate_hz: f64,
    /// JSBSim integration rate (Hz); also the linear plant's step.
    #[serde(default = "default_fdm_rate")]
    pub jsbsim_rate_hz: f64,
    /// Throttle law of the JSBSim plant.
    #[serde(default)]
    pub throttle: ThrottleLaw,
    /// How the scenario's eta and rho act: `sensor` (the paper's reading,
    /// the default) or `input` (input-equivalent moments).
    #[serde(default)]
    pub disturbance: crate::flight::DisturbanceReading,
}

/// The values a numeric field accepts: an interval, each end open or
/// closed (`NaN` is in none).
#[derive(Debug, Clone, Copy)]
struct Interval {
    lo: f64,
    lo_closed: bool,
    hi: f64,
    hi_closed: bool,
}

impl Interval {
    /// `(lo, hi)`.
    const fn open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_closed: false,
            hi,
            hi_closed: false,
        }
    }
    /// `[lo, hi]`.
    const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_closed: true,
            hi,
            hi_closed: true,
        }
    }
    /// `(lo, hi]`.
    const fn open_closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            lo_closed: false,
            hi,
            hi_closed: true,
        }
    }
    /// `(lo, inf)`: finite and above `lo`.
    const fn above(lo: f64) -> Self {
        Self::open(lo, f64::INFINITY)
    }
    /// `[lo, inf)`: finite and at least `lo`.
    const fn at_least(lo: f64) -> Self {
        Self {
            lo,
            lo_closed: true,
            hi: f64::INFINITY,
            hi_closed: false,
        }
    }

    fn contains(&self, v: f64) -> bool {
        let lo = if self.lo_closed {
            v >= self.lo
        } else {
            v > self.lo
        };
        let hi = if self.hi_closed {
            v <= self.hi
        } else {
            v < self.hi
        };
        lo && hi
    }

    /// The interval as a message says it (`> 0`, `in (0, 600]`).
    fn describe(&self) -> String {
        if self.hi == f64::INFINITY {
            let op = if self.lo_closed { ">=" } else { ">" };
            return format!("finite and {op} {}", self.lo);
        }
        format!(
            "in {}{}, {}{}",
            if self.lo_closed { '[' } else { '(' },
            self.lo,
            self.hi,
            if self.hi_closed { ']' } else { ')' }
        )
    }
}

/// Every numeric `[margins]` field with the values it accepts and, where
/// the bound has a reason a user needs, the reason: the one list
/// [`CampaignSpec::validate`] reads (counts are integers; their interval
/// is closed).
#[allow(clippy::type_complexity)]
const MARGIN_LIMITS: [(&str, fn(&MarginSpec) -> f64, Interval, &str); 19] = [
    (
        "probe_duration_s",
        |m| m.probe_duration_s,
        Interval::open_closed(0.0, MAX_PROBE_DURATION_S),
        " s",
    ),
    (
        "probe_step_rad",
        |m| m.probe_step_rad,
        Interval::above(0.0),
        "",
    ),
    (
        "probe_doublet_s",
        |m| m.probe_doublet_s,
        Interval::at_least(0.0),
        " s",
    ),
    (
        "max_extra_delay_s",
        |m| m.max_extra_delay_s,
        Interval::above(0.0),
        "",
    ),
    (
        "confirm_gain_db",
        |m| m.confirm_gain_db,
        Interval::above(0.0),
        "",
    ),
    (
        "confirm_delay_s",
        |m| m.confirm_delay_s,
        Interval::above(0.0),
        "",
    ),
    ("confirm_disk", |m| m.confirm_disk, Interval::above(0.0), ""),
    (
        "confirm_max_probes",
        |m| f64::from(m.confirm_max_probes),
        Interval::closed(1.0, 20.0),
        "",
    ),
    (
        "disk_skew",
        |m| m.disk_skew,
        Interval::closed(-1.0, 1.0),
        "",
    ),
    ("gain_max", |m| m.gain_max, Interval::above(1.0), ""),
    ("gain_min", |m| m.gain_min, Interval::open(0.0, 1.0), ""),
    (
        "gain_iterations",
        |m| f64::from(m.gain_iterations),
        Interval::closed(1.0, 30.0),
        "",
    ),
    (
        "delay_iterations",
        |m| f64::from(m.delay_iterations),
        Interval::closed(1.0, 30.0),
        "",
    ),
    (
        "frequency_points",
        |m| m.frequency_points as f64,
        Interval::closed(2.0, 40.0),
        "",
    ),
    (
        "frequency_span",
        |m| m.frequency_span,
        Interval::open_closed(1.0, 20.0),
        "",
    ),
    (
        "injection_amplitude",
        |m| m.injection_amplitude,
        Interval::open_closed(0.0, 0.5),
        " (normalised elevon; saturation at 1)",
    ),
    (
        "measure_cycles",
        |m| f64::from(m.measure_cycles),
        Interval::closed(1.0, MAX_CYCLES as f64),
        "",
    ),
    (
        "settle_cycles",
        |m| f64::from(m.settle_cycles),
        Interval::closed(0.0, MAX_CYCLES as f64),
        "",
    ),
    (
        "detector_window_start_s",
        |m| m.detector_window_start_s,
        Interval::at_least(0.0),
        " s",
    ),
];

/// The plants of a spec that names none, until its vehicle is read
/// ([`CampaignSpec::load_vehicle`] puts the vehicle's own there).
fn default_plants() -> Vec<PlantKind> {
    vec![PlantKind::Identified]
}

/// Which of `[flight]`'s rates a spec file gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RatesGiven {
    /// `autopilot_rate_hz` is in the file.
    pub autopilot: bool,
    /// `jsbsim_rate_hz` is in the file.
    pub plant: bool,
}

/// `[flight]` as read: the duration optional (the scenario's by default).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FlightSpecFile {
    scenario: ScenarioKind,
    #[serde(default)]
    duration_s: Option<f64>,
    #[serde(default = "default_ap_rate")]
    autopilot_rate_hz: f64,
    #[serde(default = "default_fdm_rate")]
    jsbsim_rate_hz: f64,
    #[serde(default)]
    throttle: ThrottleLaw,
    #[serde(default)]
    disturbance: crate::flight::DisturbanceReading,
}

impl From<FlightSpecFile> for FlightSpec {
    fn from(f: FlightSpecFile) -> Self {
        FlightSpec {
            scenario: f.scenario,
            duration_s: f
                .duration_s
                .unwrap_or_else(|| f.scenario.scenario().duration_s),
            autopilot_rate_hz: f.autopilot_rate_hz,
            jsbsim_rate_hz: f.jsbsim_rate_hz,
            throttle: f.throttle,
            disturbance: f.disturbance,
        }
    }
}

fn default_ap_rate() -> f64 {
    200.0
}
fn default_fdm_rate() -> f64 {
    1000.0
}

/// Generates [`Dispersions`] from the axis list ([`super::axes`]).
macro_rules! define_dispersions {
    ($( $(#[$doc:meta])* $name:ident : [$lo:expr, $hi:expr] $unit:literal, $default:expr; )*) => {
        /// The `[dispersions]` table. Every field is an [`Axis`]; the list of
        /// axes is [`super::axes`]'s. An absent axis takes its default, a
        /// vehicle's nominal value where it has one
        /// ([`Dispersions::set_vehicle_nominal`]).
        #[derive(Clone, Deserialize)]
        #[serde(from = "DispersionsFile")]
        pub struct Dispersions {
            $( $(#[$doc])* pub $name: Axis, )*
            /// Which axes were absent from the file (their default taken).
            defaulted: [bool; N_AXES],
        }

        /// `[dispersions]` as read: every axis optional.
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct DispersionsFile {
            $( #[serde(default)] $name: Option<Axis>, )*
        }

        impl From<DispersionsFile> for Dispersions {
            fn from(f: DispersionsFile) -> Self {
                let d = Dispersions::default();
                Dispersions {
                    defaulted: [$( f.$name.is_none() ),*],
                    $( $name: f.$name.unwrap_or(d.$name), )*
                }
            }
        }

        impl Default for Dispersions {
            /// Every axis at its default, the paper's vehicle's nominal values.
            fn default() -> Self {
                Self::defaults_for(&VehicleNominal::PAPER)
            }
        }

        impl PartialEq for Dispersions {
            /// Equal axes (whether they were given or defaulted aside).
            fn eq(&self, other: &Self) -> bool {
                true $( && self.$name == other.$name )*
            }
        }

        // The same text as a derived Debug of the axes alone (the spec's
        // fingerprint is taken on it, see CampaignSpec::fingerprint).
        impl fmt::Debug for Dispersions {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.debug_struct("Dispersions")
                    $( .field(stringify!($name), &self.$name) )*
                    .finish()
            }
        }

        impl Dispersions {
            /// Every axis at its default for a vehicle of nominal values `n`.
            pub fn defaults_for(n: &VehicleNominal) -> Self {
                Self {
                    $( $name: Axis::Fixed({
                        let default: fn(&VehicleNominal) -> f64 = $default;
                        default(n)
                    }), )*
                    defaulted: [true; N_AXES],
                }
            }

            /// The axes in a fixed order, with their field names (sampling
            /// order and CSV order).
            pub fn axes(&self) -> [(&'static str, &Axis); N_AXES] {
                [$( (stringify!($name), &self.$name) ),*]
            }

            fn axes_mut(&mut self) -> [&mut Axis; N_AXES] {
                [$( &mut self.$name ),*]
            }

            /// The physical bounds and unit of each axis, in [`Self::axes`]'s
            /// order (validation).
            pub const BOUNDS: [(f64, f64, &'static str); N_AXES] = [$( ($lo, $hi, $unit) ),*];
        }
    };
}
dispersion_axes!(define_dispersions);

impl Dispersions {
    /// Makes the disturbance and atmosphere axes say what a run of
    /// `scenario` applies: an axis the file left to its default takes the
    /// scenario's own value (0 for eta and rho where the scenario applies
    /// none, the turbulence scenario's Milspec turbulence and gust), so that
    /// `runs.csv` records what was flown; an eta or rho the file gives for a
    /// scenario without that disturbance is refused (it could not apply).
    ///
    /// # Errors
    /// `(field, message)` of the refused axis.
    pub fn apply_scenario(&mut self, scenario: ScenarioKind) -> Result<(), (String, String)> {
        let s = scenario.scenario();
        let turbulence = s.atmosphere.turbulence.as_ref();
        let applied: [(&str, Option<f64>, bool); 5] = [
            ("eta_rad_s", s.eta.map(|e| e.amplitude), false),
            ("rho_rad", s.rho.map(|r| r.amplitude), false),
            (
                "turbulence_severity",
                Some(turbulence.map_or(0.0, |t| f64::from(t.severity))),
                true,
            ),
            (
                "turbulence_w20_m_s",
                Some(turbulence.map_or(0.0, |t| t.windspeed_20ft_m_s)),
                true,
            ),
            (
                "gust_m_s",
                // The axis is the upward gust's amplitude: Gust::standard(-g).
                Some(s.atmosphere.gust.as_ref().map_or(0.0, |g| -g.down_m_s)),
                true,
            ),
        ];
        let defaulted = self.defaulted;
        let names: Vec<&'static str> = self.axes().iter().map(|(n, _)| *n).collect();
        let axes = self.axes_mut();
        for (i, axis) in axes.into_iter().enumerate() {
            let Some((name, value, _)) = applied.iter().find(|(n, _, _)| *n == names[i]) else {
                continue;
            };
            match value {
                Some(v) if defaulted[i] => *axis = Axis::Fixed(*v),
                None if defaulted[i] => *axis = Axis::Fixed(0.0),
                None if *axis != Axis::Fixed(0.0) => {
                    return Err((
                        format!("dispersions.{name}"),
                        format!(
                            "scenario {} applies no {} disturbance (only paper does): the value could not apply; remove it",
                            scenario.id(),
                            if *name == "eta_rad_s" { "eta (pitch-rate)" } else { "rho (pitch-angle)" }
                        ),
                    ))
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Puts the vehicle's nominal values (speed, delay) into the axes the
    /// file left to their default. An axis changed since parsing (no longer
    /// the paper's default) is left alone.
    pub fn set_vehicle_nominal(&mut self, n: &VehicleNominal) {
        let paper = Self::default();
        let vehicle = Self::defaults_for(n);
        let defaulted = self.defaulted;
        let mine = self.axes_mut();
        for (i, axis) in mine.into_iter().enumerate() {
            if defaulted[i] && *axis == *paper.axes()[i].1 {
                *axis = vehicle.axes()[i].1.clone();
            }
        }
    }
}

/// How the nonlinear margins are searched (`margins.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MarginMethod {
    /// The exact sampled-data linear loop (its eigenvalues and frequency
    /// response, [`crate::lti::SampledLoop`]) predicts each boundary; probes
    /// just inside and outside it confirm it
    /// ([`super::probe::search::confirm`]); the crossover and phase margin
    /// follow from the delay-margin boundary (optionally a multisine flight
    /// measures them instead).
    #[default]
    Confirm,
    /// Bisection of every boundary from the linear prediction
    /// ([`super::probe::search::bisect`]) and a sinestream for the phase
    /// margin: the reference the default is checked against.
    Bisection,
}

/// The `[margins]` table: how the nonlinear margins are measured (see
/// [`super::probe`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MarginSpec {
    /// Measure nonlinear margins (the dominant cost of a run).
    pub enabled: bool,
    /// Search method.
    pub method: MarginMethod,
    /// Duration of each probe flight (s). The default, 10 s, gives the
    /// detector about 9 cycles of the gain-margin mode (6-7 rad/s on the
    /// paper's aircraft) after the doublet: with 6 s (5 cycles) the JSBSim
    /// readings near the gain boundary scattered by +-0.1 1/s (up to
    /// 0.12 dB of GM), with 10 s they agree with bisection. 8 s would save
    /// 13 % of the default campaign's plant steps without moving its
    /// margins (`scripts/probe-study.sh`), but the detector then reads no
    /// rate at all for the delay-margin mode (2.96 rad/s, 25 m/s, 3.3
    /// cycles in its window) where the exact loop says -0.0125 1/s.
    pub probe_duration_s: f64,
    /// Amplitude of the probe's reference (rad): small, to stay linear.
    pub probe_step_rad: f64,
    /// Half-period of the probe's reference doublet (s): the attitude
    /// returns to trim, so the flight path and the speed stay near the trim
    /// point whose loop is measured. 0: a step (the aircraft climbs and, at
    /// trim throttle, bleeds speed for the whole probe).
    pub probe_doublet_s: f64,
    /// Start of the detector's fitted window in each probe (s); never
    /// before the doublet is over (`2 probe_doublet_s`).
    pub detector_window_start_s: f64,
    /// Bisection: iterations on the gain (each is one probe flight).
    pub gain_iterations: u32,
    /// Bisection: iterations on the extra delay.
    pub delay_iterations: u32,
    /// Largest gain factor searched for the upper gain margin.
    pub gain_max: f64,
    /// Smallest gain factor searched for the lower gain-reduction margin.
    pub gain_min: f64,
    /// Largest extra delay searched (s).
    pub max_extra_delay_s: f64,
    /// Frequency-response method: half-width of the confirming pair around
    /// a predicted gain margin (dB).
    pub confirm_gain_db: f64,
    /// The same around a predicted delay margin (s).
    pub confirm_delay_s: f64,
    /// The same around a predicted disk margin (disk size).
    pub confirm_disk: f64,
    /// Probe budget of one confirmation.
    pub confirm_max_probes: u32,
    /// Measure the disk margin in the loop (probes with the worst-case
    /// disk perturbation at the break).
    pub disk: bool,
    /// Confirmation method: measure crossover and phase margin with one
    /// multisine flight (frequency-response estimate) and predict the delay
    /// margin from it, instead of reading them off the delay-margin
    /// boundary.
    pub multisine: bool,
    /// Skew of the disk margins (0 balanced, 1 S-based, -1 T-based).
    pub disk_skew: f64,
    /// Frequency-response points around the predicted crossover.
    pub frequency_points: usize,
    /// Span of those points: `[w_c / span, w_c * span]`.
    pub frequency_span: f64,
    /// Injection amplitude at the plant input (normalised elevon): each
    /// sinestream sine, or the multisine's sum bound.
    pub injection_amplitude: f64,
    /// Sinestream: cycles discarded as transient before the correlation.
    pub settle_cycles: u32,
    /// Cycles measured: the sinestream's correlation, the multisine's
    /// window (in periods of its lowest frequency).
    pub measure_cycles: u32,
    /// Measure every run's margins a second time at twice the plant rate
    /// (`flight.jsbsim_rate_hz`, the JSBSim step and the linear plant's;
    /// `nl2x_*`), so that the integration's share of `d_ls_*` is measured
    /// apart (`d_rate_*` = `nl_*` - `nl2x_*`, `d_ls2x_*` = `nl2x_*` -
    /// `ls_*`): about triples the probes' cost.
    pub rate_check: bool,
}

impl Default for MarginSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            method: MarginMethod::Confirm,
            probe_duration_s: 10.0,
            probe_step_rad: 0.05,
            probe_doublet_s: 0.5,
            detector_window_start_s: 0.5,
            gain_iterations: 8,
            delay_iterations: 8,
            gain_max: 8.0,
            gain_min: 0.25,
            max_extra_delay_s: 1.5,
            confirm_gain_db: 0.1,
            confirm_delay_s: 0.002,
            confirm_disk: 0.005,
            confirm_max_probes: 6,
            disk: true,
            multisine: false,
            disk_skew: 0.0,
            frequency_points: 5,
            frequency_span: 1.6,
            injection_amplitude: 0.02,
            settle_cycles: 3,
            measure_cycles: 2,
            rate_check: false,
        }
    }
}

/// A whole campaign specification.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Campaign name: output folder `results/campaign-<name>`.
    pub name: String,
    /// Free text, copied into the summary.
    #[serde(default)]
    pub description: String,
    /// Campaign seed.
    pub seed: u64,
    /// Sampling of the numeric dispersions.
    pub sampling: Sampling,
    /// Numeric samples (random / lhs only), each flown by every scheme x plant.
    pub runs: Option<usize>,
    /// Schemes flown.
    pub schemes: Vec<Scheme>,
    /// Plant hypotheses flown; when the file gives none, the vehicle's own
    /// JSBSim plant ([`CampaignSpec::load_vehicle`]): `aircraft` for a
    /// vehicle with `[aircraft]`, else its matched wing `identified`.
    #[serde(default = "default_plants", deserialize_with = "campaign_plants")]
    pub plants: Vec<PlantKind>,
    /// Whether the file gives `plants`.
    #[serde(skip)]
    pub plants_given: bool,
    /// The flight set-up.
    pub flight: FlightSpec,
    /// Which of `[flight]`'s two rates the file gives: the others are the
    /// vehicle's recorded ones where it has them, as `fly` takes them
    /// ([`CampaignSpec::load_vehicle`]).
    #[serde(skip)]
    pub rates_given: RatesGiven,
    /// Dispersions.
    #[serde(default)]
    pub dispersions: Dispersions,
    /// Nonlinear margin measurement.
    #[serde(default)]
    pub margins: MarginSpec,
    /// Pass/fail requirements (`[requirements]`, see
    /// [`requirements`]); `--require FILE` replaces them. Not part of
    /// the fingerprint: they judge the runs, they do not change them.
    #[serde(default)]
    pub requirements: Requirements,
    /// The vehicle flown: `vehicle = "FILE"` (relative to the spec file)
    /// or an inline `[vehicle]` table (a vehicle file's tables); default:
    /// the paper's vehicle (embedded). Not part of the spec's fingerprint:
    /// its content is in the campaign's provenance
    /// ([`super::Provenance::vehicle_sha256`]).
    #[serde(default)]
    pub vehicle: Option<VehicleSource>,
    /// A JSBSim root holding the vehicle's aircraft (`aircraft/<model>/`,
    /// as `match-aircraft --vehicle FILE --out DIR` writes), relative to the
    /// spec file; default: the vehicle's matched aircraft, built into the
    /// cache on first use ([`crate::vehicle::matched_aircraft`]). Not part
    /// of the fingerprint: the files' hash is in the provenance.
    #[serde(default)]
    pub aircraft: Option<std::path::PathBuf>,
    /// A worst-case search (or a rare-event estimate) over the dispersion
    /// box instead of the sampling (`[search]`: the table [`search`], the
    /// search [`crate::campaign::search`]).
    /// Part of the fingerprint when given.
    #[serde(default)]
    pub search: Option<search::SearchSpec>,
}

/// Where a campaign's vehicle comes from.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum VehicleSource {
    /// A vehicle file, relative to the spec file.
    File(std::path::PathBuf),
    /// A vehicle file's tables inline (`[vehicle]`, `[vehicle.model]`, ...).
    Inline(toml::Table),
}

/// Largest number of runs a spec may expand to (guards against a typo that
/// would create a billion-run grid).
pub const MAX_RUNS: usize = 1_000_000;

/// Largest spec file read (bytes): a spec is a few hundred bytes; the bound
/// keeps `campaign /dev/zero` from reading until memory runs out.
pub const MAX_SPEC_BYTES: u64 = 1 << 20;

/// Longest campaign name (bytes): it names the output folder
/// `campaign-<name>` (and `shard-<k>-of-<N>` below it), far below the
/// 255-byte file-name limit of common file systems.
pub const MAX_NAME_LEN: usize = 64;

/// A flight must last at least this long after its scenario's last event
/// (s), so that each run measures something.
pub const MIN_OBSERVATION_S: f64 = 1.0;

/// Longest unstretched margin probe (s), as `flight.duration_s`.
pub const MAX_PROBE_DURATION_S: f64 = 600.0;

/// Largest `margins.settle_cycles` and `margins.measure_cycles`: at the
/// lowest injected frequency (a crossover near 2 rad/s over a span of 20)
/// 100 cycles already last about 30 min.
pub const MAX_CYCLES: u32 = 50;

/// Plant-step range of the linear plant (Hz), the spec's own bounds; the
/// JSBSim plants have [`crate::flight::JSBSIM_RATE_RANGE_HZ`].
pub const LINEAR_RATE_RANGE_HZ: (f64, f64) = (10.0, 20_000.0);

/// Reads a spec file, refusing one larger than [`MAX_SPEC_BYTES`] before
/// reading it whole (a device such as `/dev/zero` is cut at the bound).
///
/// # Errors
/// [`CampaignError::SpecFile`] naming the file (cannot be read, too large,
/// not UTF-8).
pub fn read_spec_file(path: &std::path::Path) -> Result<String, CampaignError> {
    use std::io::Read;
    let bad = |message: String| CampaignError::SpecFile {
        file: path.display().to_string(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| bad(format!("cannot open: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_SPEC_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| bad(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_SPEC_BYTES {
        return Err(bad(format!(
            "is larger than {MAX_SPEC_BYTES} bytes: not a campaign spec"
        )));
    }
    String::from_utf8(bytes).map_err(|e| bad(format!("is not UTF-8: {e}")))
}

impl CampaignSpec {
    /// Parses and validates a spec. `file` names the source in errors.
    ///
    /// # Errors
    /// [`CampaignError::Parse`] for TOML syntax, unknown or mistyped fields;
    /// [`CampaignError::Spec`] naming the field for invalid values.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, CampaignError> {
        let mut spec: CampaignSpec = toml::from_str(text).map_err(|e| CampaignError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        if let Ok(table) = text.parse::<toml::Table>() {
            spec.plants_given = table.contains_key("plants");
            let flight = table.get("flight").and_then(toml::Value::as_table);
            let given = |key: &str| flight.is_some_and(|f| f.contains_key(key));
            spec.rates_given = RatesGiven {
                autopilot: given("autopilot_rate_hz"),
                plant: given("jsbsim_rate_hz"),
            };
        }
        let scenario = spec.flight.scenario;
        spec.dispersions
            .apply_scenario(scenario)
            .map_err(|(field, message)| CampaignError::Spec {
                file: file.to_string(),
                field,
                message,
            })?;
        spec.validate(file)?;
        Ok(spec)
    }

    /// Checks every field; the first violation is returned, naming the field.
    ///
    /// # Errors
    /// [`CampaignError::Spec`].
    pub fn validate(&self, file: &str) -> Result<(), CampaignError> {
        let err = |field: &str, message: String| CampaignError::Spec {
            file: file.to_string(),
            field: field.to_string(),
            message,
        };
        if self.name.is_empty()
            || self.name.len() > MAX_NAME_LEN
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            let shown = if self.name.len() > MAX_NAME_LEN {
                format!("a name of {} bytes", self.name.len())
            } else {
                format!("{:?}", self.name)
            };
            return Err(err(
                "name",
                format!("{shown} must be 1 to {MAX_NAME_LEN} ASCII letters, digits, '-' or '_' (it names the output folder)"),
            ));
        }
        if self.schemes.is_empty() {
            return Err(err("schemes", "needs at least one scheme".into()));
        }
        if self.plants.is_empty() {
            return Err(err("plants", "needs at least one plant".into()));
        }
        if let Some(d) = dup(&self.schemes) {
            return Err(err("schemes", format!("{} is listed twice", d.id())));
        }
        if let Some(d) = dup(&self.plants) {
            return Err(err("plants", format!("{} is listed twice", d.id())));
        }
        if let Some(p) = self.plants.iter().find(|p| !CAMPAIGN_PLANTS.contains(p)) {
            return Err(err(
                "plants",
                format!(
                    "unknown variant `{p}`, expected one of {}",
                    CAMPAIGN_PLANT_IDS.map(|id| format!("`{id}`")).join(", ")
                ),
            ));
        }
        let f = &self.flight;
        if !(f.duration_s.is_finite() && f.duration_s > 0.0 && f.duration_s <= 600.0) {
            return Err(err(
                "flight.duration_s",
                format!("{} must be in (0, 600] s", f.duration_s),
            ));
        }
        let last_event_s = f.scenario.last_event_s();
        if f.duration_s < last_event_s + MIN_OBSERVATION_S {
            return Err(err(
                "flight.duration_s",
                format!(
                    "{} s is too short for scenario {:?}: its last event is at {last_event_s} s and a flight must observe at least {MIN_OBSERVATION_S} s after it (runs would be `ok` with undefined metrics)",
                    f.duration_s,
                    f.scenario.id()
                ),
            ));
        }
        // The autopilot's own check (the evaluator builds one per run).
        let autopilot = crate::autopilot::AutopilotConfig {
            rate_hz: f.autopilot_rate_hz,
            ..Default::default()
        };
        if let Err(e) = autopilot.validate() {
            return Err(err("flight.autopilot_rate_hz", e.to_string()));
        }
        let jsbsim = self.plants.iter().any(|p| p.is_jsbsim());
        let (lo, hi) = if jsbsim {
            crate::flight::JSBSIM_RATE_RANGE_HZ
        } else {
            LINEAR_RATE_RANGE_HZ
        };
        if !(f.jsbsim_rate_hz.is_finite() && (lo..=hi).contains(&f.jsbsim_rate_hz)) {
            return Err(err(
                "flight.jsbsim_rate_hz",
                format!(
                    "{} must be in [{lo}, {hi}] Hz{}",
                    f.jsbsim_rate_hz,
                    if jsbsim {
                        " (the JSBSim plant's range)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        let ratio = f.jsbsim_rate_hz / f.autopilot_rate_hz;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio < 1.0 {
            return Err(err(
                "flight.autopilot_rate_hz",
                format!(
                    "the JSBSim rate {} Hz must be an integer multiple of the autopilot rate {} Hz",
                    f.jsbsim_rate_hz, f.autopilot_rate_hz
                ),
            ));
        }
        if self.margins.rate_check {
            let twice = 2.0 * f.jsbsim_rate_hz;
            if !self.margins.enabled {
                return Err(err(
                    "margins.rate_check",
                    "measures the margins again at twice the JSBSim rate: it needs \
                     margins.enabled = true"
                        .into(),
                ));
            }
            if twice > hi {
                return Err(err(
                    "margins.rate_check",
                    format!(
                        "twice the plant rate, {twice} Hz, is above the plants' {hi} Hz \
                         (flight.jsbsim_rate_hz = {} Hz)",
                        f.jsbsim_rate_hz
                    ),
                ));
            }
        }
        let dt_s = 1.0 / f.jsbsim_rate_hz;
        match (self.sampling, self.runs) {
            (Sampling::Grid, Some(_)) => {
                return Err(err(
                    "runs",
                    "is only for sampling = \"random\" or \"lhs\"; a grid's size is the product of its axes' points".into(),
                ))
            }
            (Sampling::Random | Sampling::Lhs, None) => {
                return Err(err("runs", "is required for random and lhs sampling".into()))
            }
            (Sampling::Random | Sampling::Lhs, Some(0)) => {
                return Err(err("runs", "must be at least 1".into()))
            }
            _ => {}
        }
        // Axes: shape, then physical bounds.
        for ((name, axis), (lo, hi, unit)) in
            self.dispersions.axes().into_iter().zip(Dispersions::BOUNDS)
        {
            let field = format!("dispersions.{name}");
            match axis {
                Axis::Range { min, max, points } => {
                    if !(min.is_finite() && max.is_finite()) || min > max {
                        return Err(err(
                            &field,
                            format!("range needs finite min <= max, got [{min}, {max}]"),
                        ));
                    }
                    match (self.sampling, points) {
                        (Sampling::Grid, None) => {
                            return Err(err(
                                &format!("{field}.points"),
                                "a range needs `points` under sampling = \"grid\"".into(),
                            ))
                        }
                        (Sampling::Grid, Some(0)) => {
                            return Err(err(
                                &format!("{field}.points"),
                                "0 points: a grid axis needs at least 1".into(),
                            ))
                        }
                        (Sampling::Grid, Some(n)) if *n < 2 && min != max => {
                            return Err(err(
                                &format!("{field}.points"),
                                format!("{n} points cannot span [{min}, {max}]: use at least 2"),
                            ))
                        }
                        (Sampling::Random | Sampling::Lhs, Some(_)) => {
                            return Err(err(
                                &format!("{field}.points"),
                                "`points` is only for sampling = \"grid\" (random/lhs draw from the range)".into(),
                            ))
                        }
                        _ => {}
                    }
                }
                Axis::Values(v) if v.is_empty() => {
                    return Err(err(&field, "`values` is empty".into()))
                }
                _ => {}
            }
            if let Some(bad) = axis.all_within(lo, hi) {
                return Err(err(
                    &field,
                    format!("value {bad} is outside [{lo}, {hi}] {unit}"),
                ));
            }
        }
        // The command delay line of every plant, at the plant step.
        let max_delay_s = self.dispersions.delay_s.max_value();
        if let Err(e) = crate::flight::DelayLine::new("delay", max_delay_s, dt_s) {
            return Err(err(
                "dispersions.delay_s",
                format!("{e} (flight.jsbsim_rate_hz = {} Hz)", f.jsbsim_rate_hz),
            ));
        }
        let ts = &self.dispersions.turbulence_severity;
        match ts {
            Axis::Range { .. } => {
                return Err(err(
                    "dispersions.turbulence_severity",
                    "is a JSBSim index: give a number or `values = [..]` of integers 0..=7, not a range".into(),
                ))
            }
            _ => {
                if ts.grid_values().iter().any(|v| v.fract() != 0.0) {
                    return Err(err(
                        "dispersions.turbulence_severity",
                        "must be integers 0..=7".into(),
                    ));
                }
            }
        }
        let m = &self.margins;
        for (name, value, range, why) in MARGIN_LIMITS {
            let v = value(m);
            if !range.contains(v) {
                return Err(err(
                    &format!("margins.{name}"),
                    format!("{v} must be {}{why}", range.describe()),
                ));
            }
        }
        if !(m.detector_window_start_s.is_finite()
            && m.detector_window_start_s >= 0.0
            && m.probe_duration_s >= m.detector_window_start_s.max(2.0 * m.probe_doublet_s) + 2.0)
        {
            return Err(err(
                "margins.detector_window_start_s",
                format!(
                    "{} s must be >= 0 and, with the doublet (2 x {} s), leave at least 2 s of the {} s probe to the detector's window",
                    m.detector_window_start_s, m.probe_doublet_s, m.probe_duration_s
                ),
            ));
        }
        if m.enabled {
            if let Err(e) = crate::flight::DelayLine::new("extra delay", m.max_extra_delay_s, dt_s)
            {
                return Err(err(
                    "margins.max_extra_delay_s",
                    format!("{e} (flight.jsbsim_rate_hz = {} Hz)", f.jsbsim_rate_hz),
                ));
            }
        }
        if let Some(search) = &self.search {
            search
                .validate(self)
                .map_err(|(field, message)| err(&field, message))?;
        }
        let n = self.numeric_samples();
        let total = n
            .checked_mul(self.schemes.len() * self.plants.len())
            .filter(|&t| t <= MAX_RUNS);
        if total.is_none() {
            return Err(err(
                if self.sampling == Sampling::Grid {
                    "dispersions"
                } else {
                    "runs"
                },
                format!("the campaign expands to more than {MAX_RUNS} runs"),
            ));
        }
        Ok(())
    }

    /// Number of numeric dispersion samples (before crossing with schemes and
    /// plants). Saturates at `usize::MAX` for absurd grids.
    pub fn numeric_samples(&self) -> usize {
        if let Some(search) = &self.search {
            // A search flies at most its budget in each discrete
            // combination of the lists (schemes and plants cross it).
            let combos = self
                .dispersions
                .axes()
                .iter()
                .filter(|(_, a)| matches!(a, Axis::Values(_)))
                .map(|(_, a)| a.grid_len())
                .try_fold(1usize, |acc, n| acc.checked_mul(n))
                .unwrap_or(usize::MAX);
            return combos.saturating_mul(search.budget_runs);
        }
        match self.sampling {
            Sampling::Grid => self
                .dispersions
                .axes()
                .iter()
                .map(|(_, a)| a.grid_len())
                .try_fold(1usize, |acc, n| acc.checked_mul(n))
                .unwrap_or(usize::MAX),
            Sampling::Random | Sampling::Lhs => self.runs.unwrap_or(0),
        }
    }

    /// The JSBSim plants of the spec, comma separated (for messages).
    fn jsbsim_plant_ids(&self) -> String {
        self.plants
            .iter()
            .filter(|p| p.is_jsbsim())
            .map(|p| p.id())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Total number of runs.
    pub fn total_runs(&self) -> usize {
        self.numeric_samples()
            .saturating_mul(self.schemes.len() * self.plants.len())
    }

    /// A fingerprint of the parsed spec: SHA-256 (128 bits of it, hex) of
    /// its canonical form (the field-by-field text of the parsed values,
    /// requirements left out); resume and merge refuse folders of another
    /// spec.
    pub fn fingerprint(&self) -> String {
        // Fields added after a spec's form was fixed join the text only when
        // they differ from their default, so that the fingerprints of specs
        // without them stay what they were (their folders still resume).
        let mut text = format!("{:?}", fingerprinted::CampaignSpec::of(self)).replacen(
            ", rate_check: false",
            "",
            1,
        );
        // A search's table joins the text only when there is one.
        if let Some(search) = &self.search {
            text.push_str(&format!(" search: {search:?}").replacen(", start: Centre", "", 1));
        }
        sha256_hex128(text.as_bytes())
    }

    /// The spec file's folder (where `vehicle` and `aircraft` paths start).
    fn base_dir(file: &str) -> std::path::PathBuf {
        std::path::Path::new(file)
            .parent()
            .map_or_else(std::path::PathBuf::new, std::path::Path::to_path_buf)
    }

    /// Reads the spec's vehicle (the paper's when none is named) and puts
    /// its nominal speed and delay into the axes the spec leaves to their
    /// default; `file` is the spec file (relative paths start at its
    /// folder; an embedded spec names no folder).
    ///
    /// # Errors
    /// [`CampaignError::Vehicle`] naming the spec and, through the
    /// vehicle's error, the vehicle file and field;
    /// [`CampaignError::Spec`] when the vehicle's envelope does not hold
    /// the speeds of the JSBSim plants.
    pub fn load_vehicle(&mut self, file: &str) -> Result<crate::vehicle::Vehicle, CampaignError> {
        use crate::vehicle::Vehicle;
        let wrap = |source| CampaignError::Vehicle {
            file: file.to_string(),
            source: Box::new(source),
        };
        let vehicle = match &self.vehicle {
            None => Vehicle::paper().map_err(wrap)?,
            Some(VehicleSource::File(p)) => {
                Vehicle::from_file(&Self::base_dir(file).join(p)).map_err(wrap)?
            }
            Some(VehicleSource::Inline(t)) => {
                Vehicle::from_toml_table(t.clone(), &format!("{file} [vehicle]")).map_err(wrap)?
            }
        };
        self.dispersions
            .set_vehicle_nominal(&VehicleNominal::of(&vehicle));
        if !self.plants_given && vehicle.aircraft().is_some() {
            // The vehicle's own aircraft, as `fly` flies it by default.
            self.plants = vec![PlantKind::Aircraft];
            self.validate(file)?;
        }
        self.take_vehicle_rates(&vehicle, file)?;
        self.check_vehicle(&vehicle, file)?;
        Ok(vehicle)
    }

    /// The rates `[flight]` leaves out taken from the vehicle's recorded
    /// ones (an existing aircraft's `[aircraft]` rates, or those derived
    /// for it), as `fly` takes them; the spec is checked again with them.
    ///
    /// # Errors
    /// [`CampaignError::Spec`] naming the rate's field and saying it is the
    /// vehicle's.
    fn take_vehicle_rates(
        &mut self,
        vehicle: &crate::vehicle::Vehicle,
        file: &str,
    ) -> Result<(), CampaignError> {
        let Some(a) = vehicle.aircraft() else {
            return Ok(());
        };
        let mut taken = Vec::new();
        if let (false, Some(hz)) = (self.rates_given.autopilot, a.autopilot_hz) {
            self.flight.autopilot_rate_hz = hz;
            taken.push(format!("autopilot_rate_hz = {hz}"));
        }
        if let (false, Some(hz)) = (self.rates_given.plant, a.integration_hz) {
            self.flight.jsbsim_rate_hz = hz;
            taken.push(format!("jsbsim_rate_hz = {hz}"));
        }
        if taken.is_empty() {
            return Ok(());
        }
        self.validate(file).map_err(|e| match e {
            CampaignError::Spec {
                file,
                field,
                message,
            } => CampaignError::Spec {
                file,
                field,
                message: format!(
                    "{message} ({} {} vehicle {}'s recorded {}, taken where [flight] gives none: give the rate in [flight] to choose another)",
                    taken.join(", "),
                    if taken.len() == 1 { "is" } else { "are" },
                    vehicle.name(),
                    if taken.len() == 1 { "rate" } else { "rates" },
                ),
            },
            other => other,
        })
    }

    /// The `aircraft` folder, resolved against the spec file's folder.
    pub fn aircraft_root(&self, file: &str) -> Option<std::path::PathBuf> {
        self.aircraft.as_ref().map(|p| Self::base_dir(file).join(p))
    }

    /// What the vehicle must hold for this spec: every plant able to fly
    /// it ([`PlantKind::refuses`]), the speeds of its JSBSim plants inside
    /// its envelope.
    ///
    /// # Errors
    /// [`CampaignError::Spec`] naming `dispersions.speed_m_s`.
    pub fn check_vehicle(
        &self,
        vehicle: &crate::vehicle::Vehicle,
        file: &str,
    ) -> Result<(), CampaignError> {
        if let Some((p, why)) = self
            .plants
            .iter()
            .find_map(|p| p.refuses(vehicle).map(|why| (p, why)))
        {
            return Err(CampaignError::Spec {
                file: file.to_string(),
                field: "plants".into(),
                message: format!("{} cannot apply: {why}", p.id()),
            });
        }
        if !self.plants.iter().any(|p| p.is_jsbsim()) {
            return Ok(());
        }
        let (lo, hi) = vehicle.flight().envelope_m_s;
        if let Some(bad) = self.dispersions.speed_m_s.all_within(lo, hi) {
            return Err(CampaignError::Spec {
                file: file.to_string(),
                field: "dispersions.speed_m_s".into(),
                message: format!(
                    "value {bad} is outside the flight envelope [{lo}, {hi}] m/s of vehicle {} (plants {})",
                    vehicle.name(),
                    self.jsbsim_plant_ids()
                ),
            });
        }
        Ok(())
    }
}

/// What the spec's fingerprint is taken on: the spec without its
/// requirements (they judge the runs, they do not change them), its
/// vehicle and its aircraft folder (their contents are the provenance's,
/// not their paths). The struct carries the spec's name so that its debug
/// text is that of the spec itself before it had these fields.
mod fingerprinted {
    use super::{Dispersions, FlightSpec, MarginSpec, PlantKind, Sampling, Scheme};

    // Read by the derived Debug (the fingerprint's text) only.
    #[allow(dead_code)]
    #[derive(Debug)]
    pub(super) struct CampaignSpec<'a> {
        name: &'a String,
        description: &'a String,
        seed: u64,
        sampling: Sampling,
        runs: Option<usize>,
        schemes: &'a Vec<Scheme>,
        plants: &'a Vec<PlantKind>,
        flight: &'a FlightSpec,
        dispersions: &'a Dispersions,
        margins: &'a MarginSpec,
        requirements: super::Requirements,
    }

    impl<'a> CampaignSpec<'a> {
        pub(super) fn of(s: &'a super::CampaignSpec) -> Self {
            Self {
                name: &s.name,
                description: &s.description,
                seed: s.seed,
                sampling: s.sampling,
                runs: s.runs,
                schemes: &s.schemes,
                plants: &s.plants,
                flight: &s.flight,
                dispersions: &s.dispersions,
                margins: &s.margins,
                requirements: super::Requirements::default(),
            }
        }
    }
}

/// SHA-256 of `bytes` as hex, 128 bits of it (a fingerprint).
///
/// Ref: FIPS 180-4 (SHA-256), through the `sha2` crate.
pub(crate) fn sha256_hex128(bytes: &[u8]) -> String {
    crate::aircraft::store::content_key(bytes)
}

fn dup<T: PartialEq + Copy>(v: &[T]) -> Option<T> {
    v.iter()
        .enumerate()
        .find(|(i, a)| v[..*i].contains(a))
        .map(|(_, a)| *a)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
name = "t"
seed = 1
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = { min = 12.0, max = 24.0, points = 3 }
delay_s = { values = [0.05, 0.1] }
mass_pct = 0
"#;

    /// A spec on a vehicle with [model] and an existing aircraft whose
    /// rates it records (600 Hz JSBSim, 100 Hz autopilot), `flight` being
    /// the `[flight]` lines of the spec.
    fn spec_on_recorded_rates(flight: &str) -> String {
        format!(
            "name = \"t\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"aircraft\"]\n\
             [flight]\nscenario = \"small\"\nduration_s = 4.0\n{flight}\n\
             [vehicle]\nname = \"v\"\n\
             [vehicle.model]\nnum = [-20.0, 600.0]\nden = [1.0, 10.0, 300.0]\ndelay_s = 0.02\n\
             [vehicle.flight]\nspeed_m_s = 50.0\nenvelope_m_s = [30.0, 60.0]\naltitude_m = 1000.0\n\
             [vehicle.aircraft]\njsbsim = \"c172x\"\ncommand_sign = -1.0\nintegration_hz = 600.0\nautopilot_hz = 100.0\n"
        )
    }

    /// Issue 22, step 4: a campaign's rates default to the vehicle's
    /// recorded ones, as `fly`'s do; a rate the spec gives is kept, and a
    /// pair that does not fit names the field and says which rate is the
    /// vehicle's. The paper's vehicle records none: 200 Hz and 1 kHz.
    #[test]
    fn the_rates_a_spec_leaves_out_are_the_vehicles() {
        let rates = |flight: &str| -> Result<(f64, f64), CampaignError> {
            let mut s = CampaignSpec::from_toml(&spec_on_recorded_rates(flight), "t.toml")?;
            s.load_vehicle("t.toml")?;
            Ok((s.flight.autopilot_rate_hz, s.flight.jsbsim_rate_hz))
        };
        assert_eq!(rates("").unwrap(), (100.0, 600.0));
        assert_eq!(rates("autopilot_rate_hz = 200.0").unwrap(), (200.0, 600.0));
        assert_eq!(rates("jsbsim_rate_hz = 1000.0").unwrap(), (100.0, 1000.0));
        assert_eq!(
            rates("autopilot_rate_hz = 50.0\njsbsim_rate_hz = 500.0").unwrap(),
            (50.0, 500.0)
        );
        match rates("autopilot_rate_hz = 250.0") {
            Err(CampaignError::Spec { field, message, .. }) => {
                assert_eq!(field, "flight.autopilot_rate_hz");
                assert!(
                    message.contains("600 Hz") && message.contains("250 Hz"),
                    "{message}"
                );
                assert!(
                    message.contains("jsbsim_rate_hz = 600 is vehicle v's recorded rate"),
                    "{message}"
                );
            }
            other => panic!("{other:?}"),
        }
        let mut paper = CampaignSpec::from_toml(MINIMAL, "t.toml").unwrap();
        paper.load_vehicle("t.toml").unwrap();
        assert_eq!(
            (paper.flight.autopilot_rate_hz, paper.flight.jsbsim_rate_hz),
            (200.0, 1000.0)
        );
    }

    /// Every field of the margins' limits table is refused just outside
    /// its interval, naming the field and saying the interval, and the
    /// defaults are inside every one.
    #[test]
    fn each_margin_limit_refuses_a_value_outside_it_naming_the_field() {
        let defaults = MarginSpec::default();
        let counts = [
            "confirm_max_probes",
            "gain_iterations",
            "delay_iterations",
            "frequency_points",
            "measure_cycles",
            "settle_cycles",
        ];
        for (name, value, range, _) in MARGIN_LIMITS {
            assert!(range.contains(value(&defaults)), "default {name}");
            let bad = if range.hi.is_finite() {
                range.hi + 1.0
            } else {
                range.lo - 1.0
            };
            let shown = if counts.contains(&name) {
                format!("{}", bad as i64)
            } else {
                format!("{bad:?}")
            };
            let text = format!("{MINIMAL}[margins]\n{name} = {shown}\n");
            match CampaignSpec::from_toml(&text, "t.toml") {
                Err(CampaignError::Spec { field, message, .. }) => {
                    assert_eq!(field, format!("margins.{name}"), "{message}");
                    assert!(message.contains(&range.describe()), "{message}");
                }
                other => panic!("{name} = {shown}: {other:?}"),
            }
        }
    }

    /// A spec that names no plants flies the vehicle's own, as `fly` does:
    /// the existing aircraft of a vehicle with `[aircraft]`, the matched
    /// wing (identified) of one without; plants it names are kept, and a
    /// plant that cannot fly the vehicle is refused naming `plants`.
    #[test]
    fn a_spec_without_plants_flies_the_vehicles_own() {
        let plants = |text: &str| -> Result<Vec<PlantKind>, CampaignError> {
            let mut s = CampaignSpec::from_toml(text, "t.toml")?;
            s.load_vehicle("t.toml")?;
            Ok(s.plants)
        };
        let existing = spec_on_recorded_rates("");
        assert_eq!(
            plants(&existing.replace("plants = [\"aircraft\"]\n", "")).unwrap(),
            [PlantKind::Aircraft]
        );
        assert_eq!(plants(&existing).unwrap(), [PlantKind::Aircraft]);
        let both = existing.replace("[\"aircraft\"]", "[\"aircraft\", \"linear\"]");
        assert_eq!(
            plants(&both).unwrap(),
            [PlantKind::Aircraft, PlantKind::Linear]
        );
        match plants(&existing.replace("[\"aircraft\"]", "[\"identified\"]")) {
            Err(CampaignError::Spec { field, message, .. }) => {
                assert_eq!(field, "plants");
                assert!(message.contains("identified cannot apply"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let paper = MINIMAL
            .replace("plants = [\"linear\"]\n", "")
            .replace("mass_pct = 0\n", "");
        assert_eq!(plants(&paper).unwrap(), [PlantKind::Identified]);
        match plants(&paper.replace("schemes", "plants = [\"aircraft\"]\nschemes")) {
            Err(CampaignError::Spec { field, message, .. }) => {
                assert_eq!(field, "plants");
                assert!(
                    message.contains("aircraft cannot apply") && message.contains("no [aircraft]"),
                    "{message}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert!(CampaignSpec::from_toml(&MINIMAL.replace("[\"linear\"]", "[]"), "t.toml").is_err());
    }

    /// Issue 21, item 2: a run's parameters are what was applied: the small
    /// scenario applies no eta or rho, so its rows record 0 (they recorded
    /// the paper's -0.05 and -0.105); the turbulence scenario's own
    /// turbulence and gust are its rows' values.
    #[test]
    // Regression test from issue 21.
    fn runs_record_the_disturbances_their_scenario_applies() {
        let s = CampaignSpec::from_toml(MINIMAL, "t.toml").unwrap();
        assert_eq!(s.dispersions.eta_rad_s, Axis::Fixed(0.0));
        assert_eq!(s.dispersions.rho_rad, Axis::Fixed(0.0));
        let paper = MINIMAL.replace(
            "scenario = \"small\"\nduration_s = 4.0",
            "scenario = \"paper\"\nduration_s = 10.0",
        );
        let s = CampaignSpec::from_toml(&paper, "t.toml").unwrap();
        assert_eq!(s.dispersions.eta_rad_s, Axis::Fixed(PAPER_ETA_RAD_S));
        assert_eq!(s.dispersions.rho_rad, Axis::Fixed(PAPER_RHO_RAD));
        let turb = MINIMAL.replace(
            "scenario = \"small\"\nduration_s = 4.0",
            "scenario = \"turbulence\"\nduration_s = 10.0",
        );
        let s = CampaignSpec::from_toml(&turb, "t.toml").unwrap();
        assert_eq!(s.dispersions.turbulence_severity, Axis::Fixed(3.0));
        assert_eq!(s.dispersions.turbulence_w20_m_s, Axis::Fixed(5.0));
        assert_eq!(s.dispersions.gust_m_s, Axis::Fixed(2.0));
        assert_eq!(s.dispersions.eta_rad_s, Axis::Fixed(0.0));
    }

    /// Flags that cannot apply are refused: an eta for a scenario without
    /// one names the field.
    #[test]
    // Regression test from issue 21.
    fn a_disturbance_the_scenario_cannot_apply_is_refused() {
        let bad = format!("{MINIMAL}eta_rad_s = {{ values = [-0.05, 0.05] }}\n");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("dispersions.eta_rad_s") && e.contains("scenario small"),
            "{e}"
        );
        let zero = format!("{MINIMAL}rho_rad = 0.0\n");
        assert!(CampaignSpec::from_toml(&zero, "t.toml").is_ok());
    }

    /// A `[flight]` that gives only its scenario flies the scenario's own
    /// duration (it was refused for a missing `duration_s`).
    #[test]
    // Regression test from issue 21.
    fn flight_duration_defaults_to_the_scenario() {
        let text = MINIMAL.replace("duration_s = 4.0\n", "");
        let s = CampaignSpec::from_toml(&text, "t.toml").unwrap();
        assert_eq!(s.flight.duration_s, 6.0);
    }

    #[test]
    fn parses_axes_and_counts_runs() {
        let s = CampaignSpec::from_toml(MINIMAL, "t.toml").unwrap();
        assert_eq!(
            s.dispersions.speed_m_s.grid_values(),
            vec![12.0, 18.0, 24.0]
        );
        assert_eq!(s.dispersions.mass_pct, Axis::Fixed(0.0));
        assert_eq!(s.total_runs(), 6);
    }

    #[test]
    fn unknown_field_is_named() {
        let bad = MINIMAL.replace("mass_pct = 0", "mass_pcnt = 0");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("mass_pcnt") && e.contains("t.toml"), "{e}");
    }

    #[test]
    fn bad_value_is_named() {
        let bad = MINIMAL.replace("points = 3", "points = 1");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("dispersions.speed_m_s.points"), "{e}");
        let bad = MINIMAL.replace("max = 24.0", "max = 1500.0");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("dispersions.speed_m_s") && e.contains("1500"),
            "{e}"
        );
        let bad = MINIMAL.replace("\"grid\"", "\"random\"");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`runs`"), "{e}");
    }

    #[test]
    fn requirements_parse_and_leave_the_fingerprint_alone() {
        let with = format!("{MINIMAL}[requirements]\nnl_dm_s = {{ min = 0.05 }}\n");
        let a = CampaignSpec::from_toml(MINIMAL, "a").unwrap();
        let b = CampaignSpec::from_toml(&with, "a").unwrap();
        assert!(a.requirements.is_empty());
        assert_eq!(b.requirements.runs[0].column, "nl_dm_s");
        assert_eq!(a.fingerprint(), b.fingerprint());
        let bad = with.replace("nl_dm_s", "nl_dm");
        let e = CampaignSpec::from_toml(&bad, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.toml")
                && e.contains("requirements.nl_dm")
                && e.contains("unknown column"),
            "{e}"
        );
    }

    /// The linearised plants are `fly`'s and `compare`'s: a spec naming one
    /// is refused as naming an unknown plant, the campaign's listed.
    #[test]
    fn linearised_plants_are_not_campaign_plants() {
        let text = MINIMAL.replace(
            r#"plants = ["linear"]"#,
            r#"plants = ["linear", "linearised-identified"]"#,
        );
        let e = CampaignSpec::from_toml(&text, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(
                "unknown variant `linearised-identified`, expected one of `identified`, `physical`, `linear`, `aircraft`"
            ),
            "{e}"
        );
        let mut s = CampaignSpec::from_toml(MINIMAL, "t.toml").unwrap();
        s.plants.push(PlantKind::LinearisedAircraft);
        let e = s.validate("t.toml").unwrap_err().to_string();
        assert!(
            e.contains("plants") && e.contains("`linearised-aircraft`"),
            "{e}"
        );
    }

    #[test]
    fn fields_added_later_keep_the_fingerprints_of_specs_without_them() {
        let a = CampaignSpec::from_toml(MINIMAL, "a").unwrap();
        let text = format!("{:?}", fingerprinted::CampaignSpec::of(&a));
        assert!(text.contains(", rate_check: false"), "{text}");
        // The fingerprint of the text before `rate_check` existed.
        let before = text.replacen(", rate_check: false", "", 1);
        assert_eq!(a.fingerprint(), sha256_hex128(before.as_bytes()));
        let mut b = a.clone();
        b.margins.rate_check = true;
        assert_ne!(a.fingerprint(), b.fingerprint());
    }

    #[test]
    fn fingerprint_tracks_content() {
        let a = CampaignSpec::from_toml(MINIMAL, "a").unwrap();
        let b = CampaignSpec::from_toml(&MINIMAL.replace("seed = 1", "seed = 2"), "a").unwrap();
        assert_ne!(a.fingerprint(), b.fingerprint());
        assert_eq!(a.fingerprint(), a.clone().fingerprint());
    }
}
