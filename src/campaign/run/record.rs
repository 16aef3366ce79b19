//! One run's result (one CSV row: [`RunRecord`]), what an evaluator returns
//! for it ([`RunOutcome`]) and how its margins are counted.
//!
//! The run table (`run_table!`) lists every column once, by section, like
//! the axes' table: the two structs, the row's serialisation and reading
//! ([`super::columns`]), its cells by name, each column's section and
//! counting basis ([`run_columns`]) and `fly --require`'s row are generated
//! from it; the nine [`Margins`] fields are listed once (`margin_fields!`)
//! and each margin family's columns are named from them.
//!
//! A failed flight never aborts a campaign: whatever goes wrong with the
//! flight (trim failure, JSBSim error, divergence, even a panic) becomes a
//! row with `status = "failed"` and its reason. A fault of the environment
//! (aircraft files missing, a cache that cannot be written, a full disk) is
//! not a flight's result: the evaluator returns an
//! [`EnvironmentFault`](crate::campaign::EnvironmentFault),
//! the campaign stops non-zero and the run stays undone for `--resume`.
//! Undefined numbers are NaN (written `NaN`); a margin that was searched for
//! and not found inside the searched range is `inf` (python-control's
//! convention for "no crossing").

use serde::{Deserialize, Serialize};

use super::params::RunParams;
use crate::campaign::axes::{dispersion_axes, N_AXES};
use crate::design::tables::Table2Metrics;
use crate::design::Scheme;
use crate::flight::{FailureReason, FlightFailure, FlightResult, PlantKind};

/// The margin fields, listed once: hands `callback` the list (with `args`
/// before it), so that [`Margins`], its column names in every family
/// (`nl_gm_up_db`, ...) and its values in order come from one list.
macro_rules! margin_fields {
    ($callback:ident $(, $arg:tt)*) => {
        $callback! { $($arg)* ;
            /// Upper gain margin (dB, > 0; `inf` if none).
            gm_up_db,
            /// Lower gain-reduction margin (dB, < 0; `-inf` if none).
            gm_low_db,
            /// Delay margin (s; `inf` if none).
            dm_s,
            /// Phase margin (deg).
            pm_deg,
            /// Gain crossover frequency (rad/s).
            wc_rad_s,
            /// Disk margin: the disk size `alpha` (skew of the spec's
            /// `margins.disk_skew`).
            disk_alpha,
            /// Upper gain the disk guarantees (dB; `inf` if unbounded).
            disk_gm_up_db,
            /// Lower gain the disk guarantees (dB; `-inf` for any reduction).
            disk_gm_low_db,
            /// Phase the disk guarantees (deg).
            disk_pm_deg,
        }
    };
}

/// [`Margins`] from `margin_fields!`'s list.
macro_rules! define_margins {
    ( ; $( $(#[$doc:meta])* $f:ident, )* ) => {
        /// Robustness margins of one loop, broken at the plant input.
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        pub struct Margins {
            $( $(#[$doc])* pub $f: f64, )*
        }

        impl Margins {
            /// All NaN (not measured).
            pub const NAN: Margins = Margins { $( $f: f64::NAN, )* };

            /// The field names (a family's column suffixes), in order.
            pub const FIELDS: [&'static str; N_MARGIN_FIELDS] = [$( stringify!($f) ),*];

            /// `self - other`, field by field (NaN where either is undefined;
            /// `inf - inf` is NaN too, as IEEE says).
            pub fn minus(&self, other: &Margins) -> Margins {
                Margins { $( $f: self.$f - other.$f, )* }
            }

            /// The values in [`Margins::FIELDS`]' order.
            pub fn values(&self) -> [f64; N_MARGIN_FIELDS] {
                [$( self.$f ),*]
            }

            /// The value of field `i` of [`Margins::FIELDS`].
            fn value_mut(&mut self, i: usize) -> Option<&mut f64> {
                [$( &mut self.$f ),*].into_iter().nth(i)
            }
        }
    };
}

/// The number of [`Margins`] fields.
pub const N_MARGIN_FIELDS: usize = 9;

margin_fields!(define_margins);

/// The column names of one margin family (`nl` gives `nl_gm_up_db`, ...).
macro_rules! family_names {
    ($family:ident ; $( $(#[$doc:meta])* $f:ident, )*) => {
        [$( concat!(stringify!($family), "_", stringify!($f)) ),*]
    };
}

/// The column names of the margin family `family`, in [`Margins::FIELDS`]'
/// order.
macro_rules! margin_names {
    ($family:ident) => {
        margin_fields!(family_names, $family)
    };
}

impl Margins {
    /// The disk fields from a disk margin (NaN-free input assumed).
    pub fn with_disk(mut self, d: &crate::lti::DiskMargin) -> Self {
        self.disk_alpha = d.alpha;
        self.disk_gm_up_db = d.gm_up_db;
        self.disk_gm_low_db = d.gm_low_db;
        self.disk_pm_deg = d.pm_deg;
        self
    }
}

impl Default for Margins {
    fn default() -> Self {
        Margins::NAN
    }
}

/// What became of a run's nonlinear margins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MarginsStatus {
    /// Measured.
    Measured,
    /// Not asked for (`margins.enabled = false`), or the run failed before.
    #[default]
    NotMeasured,
    /// The nominal probe's oscillatory (pitch-loop) mode grows.
    LoopUnstable,
    /// The nominal probe flight failed (envelope exit: a divergence).
    ProbeFailed,
    /// The nominal probe's command is small against the aircraft's surface
    /// hysteresis: its first harmonic loses more than
    /// [`HYSTERESIS_MAX_LAG_DEG`] of phase through the band (or does not
    /// move the surface): the loop limit-cycles through it, and what the
    /// probes read is not a margin (the `nl_*` columns are left NaN).
    Hysteresis,
    /// Some probe saturated the loop (the autopilot's limiter, or the
    /// aircraft's clip behind the loop break) even at the smallest
    /// excitation ([`crate::campaign::probe::MAX_HALVINGS`]) and read as
    /// stable: the loop is not linear at that boundary at any amplitude
    /// the probes fly (a trim near the surface's limit), so the `nl_*`
    /// columns are left NaN.
    Saturated,
}

/// The largest phase lag, deg, that the aircraft's surface hysteresis may
/// cost the nominal probe's command (its describing function at half the
/// command's peak-to-peak over the fitted window,
/// [`crate::lti::hysteresis_describing_function`]) for the run to keep
/// nonlinear margins ([`MarginsStatus::Hysteresis`] beyond it): 5 deg is a
/// peak-to-peak of about 14 bands; the margins' own resolution is far
/// finer, so a larger lag is a bias of the band, not of the loop.
pub const HYSTERESIS_MAX_LAG_DEG: f64 = 5.0;

impl MarginsStatus {
    /// The CSV spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            MarginsStatus::Measured => "measured",
            MarginsStatus::NotMeasured => "not-measured",
            MarginsStatus::LoopUnstable => "loop-unstable",
            MarginsStatus::ProbeFailed => "probe-failed",
            MarginsStatus::Hysteresis => "hysteresis",
            MarginsStatus::Saturated => "saturated",
        }
    }
}

/// What ended a run early: one of the flight's limits (the flight's own
/// [`FailureReason`]), or the stage of the run that could not be done.
/// Its id is the `failure_kind` column of `runs.csv`, beside the human
/// `failure_reason`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    /// A state or the command became NaN or infinite in flight.
    NonFinite,
    /// The plant (JSBSim) reported an error while stepping.
    PlantError,
    /// Angle of attack beyond the stall limit.
    Stall,
    /// Airspeed below the limit.
    LowAirspeed,
    /// Ground contact.
    Ground,
    /// Pitch angle relative to trim beyond the limit.
    PitchRunaway,
    /// Pitch rate beyond the limit.
    PitchRateRunaway,
    /// The command stayed saturated.
    SustainedSaturation,
    /// The run's plant could not be built (the JSBSim aircraft at the
    /// run's conditions: its trim, its files).
    Plant,
    /// JSBSim's linearisation of the trimmed aircraft failed.
    Linearisation,
    /// The run could not be set up (the design, the autopilot, the delay,
    /// the nominal model, the sampled-data loop).
    Setup,
    /// A margin probe could not be flown.
    Probe,
    /// The evaluator panicked (a bug: the executor caught it).
    Panic,
}

crate::names::named_enum! {
    FailureKind: "failure kind" {
        NonFinite => "non-finite",
        PlantError => "plant-error",
        Stall => "stall",
        LowAirspeed => "low-airspeed",
        Ground => "ground",
        PitchRunaway => "pitch-runaway",
        PitchRateRunaway => "pitch-rate-runaway",
        SustainedSaturation => "sustained-saturation",
        Plant => "plant",
        Linearisation => "linearisation",
        Setup => "setup",
        Probe => "probe",
        Panic => "panic",
    }
}

impl FailureKind {
    /// The kind in words, as the summary groups failed runs ("7 airspeed
    /// below limit"): a flight limit's reason without its numbers, a
    /// stage's failure by name.
    pub const fn label(self) -> &'static str {
        match self {
            FailureKind::NonFinite => "non-finite state",
            FailureKind::PlantError => "plant error",
            FailureKind::Stall => "stall",
            FailureKind::LowAirspeed => "airspeed below limit",
            FailureKind::Ground => "ground contact",
            FailureKind::PitchRunaway => "pitch runaway",
            FailureKind::PitchRateRunaway => "pitch-rate runaway",
            FailureKind::SustainedSaturation => "sustained saturation",
            FailureKind::Plant => "JSBSim plant not built",
            FailureKind::Linearisation => "linearisation failed",
            FailureKind::Setup => "run not set up",
            FailureKind::Probe => "margin probe failed",
            FailureKind::Panic => "panic in evaluator",
        }
    }

    /// The kind of a flight's failure.
    pub fn of(reason: &FailureReason) -> Self {
        match reason {
            FailureReason::NonFinite => FailureKind::NonFinite,
            FailureReason::PlantError { .. } => FailureKind::PlantError,
            FailureReason::Stall { .. } => FailureKind::Stall,
            FailureReason::LowAirspeed { .. } => FailureKind::LowAirspeed,
            FailureReason::Ground { .. } => FailureKind::Ground,
            FailureReason::ThetaRunaway { .. } => FailureKind::PitchRunaway,
            FailureReason::PitchRateRunaway { .. } => FailureKind::PitchRateRunaway,
            FailureReason::SustainedSaturation { .. } => FailureKind::SustainedSaturation,
        }
    }
}

/// Why a run failed: its kind, when (the flight's time, NaN for a stage
/// that is not a flight) and what a person reads (`failure_reason`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFailure {
    /// The kind.
    pub kind: FailureKind,
    /// Simulation time of the failure, s (NaN: not in a flight).
    pub at_s: f64,
    /// What failed, in words.
    pub detail: String,
}

impl std::fmt::Display for RunFailure {
    /// The detail (what `failure_reason` holds).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.detail)
    }
}

impl RunFailure {
    /// A failure of `kind` outside a flight.
    pub fn new(kind: FailureKind, detail: impl Into<String>) -> Self {
        Self {
            kind,
            at_s: f64::NAN,
            detail: detail.into(),
        }
    }

    /// The failure of a flight.
    pub fn flight(f: &FlightFailure) -> Self {
        Self {
            kind: FailureKind::of(&f.reason),
            at_s: f.t_s,
            detail: f.to_string(),
        }
    }
}

/// The value a column holds before anything is measured: NaN for a
/// number, `false`, zero counts, empty text, margins not measured.
trait Missing {
    const MISSING: Self;
}

impl Missing for f64 {
    const MISSING: Self = f64::NAN;
}
impl Missing for bool {
    const MISSING: Self = false;
}
impl Missing for u32 {
    const MISSING: Self = 0;
}
impl Missing for u64 {
    const MISSING: Self = 0;
}
impl Missing for String {
    const MISSING: Self = String::new();
}
impl Missing for MarginsStatus {
    const MISSING: Self = MarginsStatus::NotMeasured;
}

/// The run table: every column of `runs.csv` listed once, in the CSV's
/// order, by section (the dispersion axes come from
/// [`crate::campaign::axes`]). [`RunOutcome`] (what an evaluator
/// measures), [`RunRecord`] (the row), the row's serialisation and
/// reading ([`super::columns`]), its cells by name, the column reference
/// ([`run_columns`]: section and counting basis per column) and `fly
/// --require`'s row are all generated from it.
///
/// - `head`: the run's identity; `axes`: its parameters;
/// - `status`: the run's failure, derived from [`RunOutcome::failure`];
/// - `flight`: the main flight's results ([`ColumnBasis::Flight`]);
/// - `measured`: the margin families the evaluator measures, one column per
///   [`Margins`] field, with their counting basis;
/// - `deltas`: the families `nl - <family>`, computed by the row;
/// - `probes`: how the margins were measured, and the run's bookkeeping.
macro_rules! run_table {
    ($( $(#[$adoc:meta])* $axis:ident : [$lo:expr, $hi:expr] $unit:literal, $default:expr; )*) => {
        define_run_columns! {
            head {
                /// Run index (0-based, the CSV's order).
                index: u64,
                /// The run's seed (sensor noise, turbulence).
                seed: u64,
                /// Scheme flown.
                scheme: Scheme,
                /// Plant flown.
                plant: PlantKind,
            }
            axes { $( $(#[$adoc])* $axis, )* }
            status {
                /// `ok` or `failed`.
                status: String,
                /// The failure's kind ([`FailureKind`]'s id; empty when ok).
                failure_kind: String,
                /// The failure in words (empty when ok).
                failure_reason: String,
                /// Simulation time of the failure, s (NaN: none, or not in a
                /// flight).
                failure_time_s: f64,
            }
            flight {
                /// Table 2: settling time (s).
                ts_s: f64,
                /// Table 2: undershoot peak (rad).
                undershoot_rad: f64,
                /// Table 2: peak (overshoot) value (rad).
                peak_rad: f64,
                /// Table 2: zero-crossing time (s).
                tzc_s: f64,
                /// Table 2: steady-state error (rad).
                ss_error_rad: f64,
                /// Table 2: whether eta and rho are rejected (false if unknown).
                rejects_disturbances: bool,
                /// Time spent with the elevon command saturated (s).
                saturation_time_s: f64,
                /// Minimum airspeed (m/s).
                min_airspeed_m_s: f64,
                /// Maximum angle of attack (rad).
                max_alpha_rad: f64,
            }
            measured {
                /// Nonlinear margins measured in the loop (`nl_*`).
                nl => Margins,
                /// Linear margins of the nominal `Q_d` at the run's delay
                /// (`lq_*`).
                lq => AsWritten,
                /// Linear margins of the plant's linearisation at the run's
                /// trim, continuous controller (`lp_*`).
                lp => AsWritten,
                /// Linear margins of the sampled-data loop as flown (the
                /// plant's linearisation held at the plant step, the delay
                /// lines, the autopilot as discretised:
                /// [`crate::lti::SampledLoop`]'s exact eigenvalue boundary;
                /// `ls_*`).
                ls => AsWritten,
                /// Nonlinear margins measured again at twice the JSBSim
                /// rate (`[margins] rate_check`; NaN without it).
                nl2x => Margins,
            }
            deltas {
                /// Nonlinear - linear (plant linearisation).
                d_lp = nl - lp,
                /// Nonlinear - linear (nominal `Q_d`).
                d_lq = nl - lq,
                /// Nonlinear - sampled-data linear: the aircraft against its own
                /// linearisation, at the run's JSBSim rate (its nonlinearity and
                /// the integration at that rate together).
                d_ls = nl - ls,
                /// Nonlinear at the run's JSBSim rate - at twice that rate: what
                /// halving the integration step moves (`[margins] rate_check`).
                d_rate = nl - nl2x,
                /// Nonlinear at twice the JSBSim rate - sampled-data linear.
                d_ls2x = nl2x - ls,
            }
            probes {
                /// Growth rate of the dominant oscillatory mode in the nominal
                /// probe, 1/s (NaN if not probed).
                nl_nominal_rate_per_s: f64,
                /// Growth rate of the slow drift in the nominal probe, 1/s
                /// (`-inf` if none, NaN if not probed).
                nl_drift_per_s: f64,
                /// Growth rate of the sampled-data linear loop's real (drift)
                /// mode, 1/s (`-inf` if none).
                ls_drift_per_s: f64,
                /// What became of the nonlinear margins.
                margins_status: MarginsStatus,
                /// Probe flights flown for the margins.
                margin_flights: u32,
                /// Plant integration steps of the whole run (all flights).
                plant_steps: u64,
                /// Notes on the margin measurement (bounds hit, fallbacks).
                note: String,
            }
        }
    };
}

/// Generates the run's types from `run_table!`'s sections.
macro_rules! define_run_columns {
    (
        head { $( $(#[$hdoc:meta])* $h:ident: $ht:ty, )* }
        axes { $( $(#[$adoc:meta])* $a:ident, )* }
        status { $( $(#[$sdoc:meta])* $s:ident: $st:ty, )* }
        flight { $( $(#[$fdoc:meta])* $f:ident: $ft:ty, )* }
        measured { $( $(#[$mdoc:meta])* $m:ident => $mb:ident, )* }
        deltas { $( $(#[$ddoc:meta])* $d:ident = $dfrom:ident - $dof:ident, )* }
        probes { $( $(#[$pdoc:meta])* $p:ident: $pt:ty, )* }
    ) => {
        /// What an evaluator measures for one run: the `flight`,
        /// `measured` and `probes` sections of `run_table!`, and the
        /// failure the `status` columns are written from.
        #[derive(Debug, Clone, PartialEq)]
        pub struct RunOutcome {
            /// `None` for a successful run, else why and when it failed.
            pub failure: Option<RunFailure>,
            $( $(#[$fdoc])* pub $f: $ft, )*
            $( $(#[$mdoc])* pub $m: Margins, )*
            $( $(#[$pdoc])* pub $p: $pt, )*
        }

        impl Default for RunOutcome {
            /// Nothing measured: every number NaN, the margins not measured.
            fn default() -> Self {
                Self {
                    failure: None,
                    $( $f: Missing::MISSING, )*
                    $( $m: Margins::NAN, )*
                    $( $p: Missing::MISSING, )*
                }
            }
        }

        /// One CSV row: the run's parameters, then its outcome, then the
        /// deltas and the probes' record (`run_table!`'s columns in order).
        #[derive(Debug, Clone, PartialEq)]
        pub struct RunRecord {
            $( $(#[$hdoc])* pub $h: $ht, )*
            $( $(#[$adoc])* pub $a: f64, )*
            $( $(#[$sdoc])* pub $s: $st, )*
            $( $(#[$fdoc])* pub $f: $ft, )*
            $( $(#[$mdoc])* pub $m: Margins, )*
            $( $(#[$ddoc])* pub $d: Margins, )*
            $( $(#[$pdoc])* pub $p: $pt, )*
        }

        impl RunRecord {
            /// Assembles a row from the run's parameters and its outcome.
            pub fn new(p: &RunParams, o: RunOutcome) -> Self {
                // Keep CSV fields on one line whatever the message.
                let clean = |s: &str| s.replace(['\n', '\r'], " ");
                let failure = o.failure.as_ref();
                let mut row = Self {
                    $( $h: p.$h, )*
                    $( $a: p.$a, )*
                    status: if failure.is_some() { "failed" } else { "ok" }.to_string(),
                    failure_kind: failure.map_or(String::new(), |f| f.kind.id().to_string()),
                    failure_reason: clean(failure.map_or("", |f| f.detail.as_str())),
                    failure_time_s: failure.map_or(f64::NAN, |f| f.at_s),
                    $( $d: o.$dfrom.minus(&o.$dof), )*
                    $( $f: o.$f, )*
                    $( $m: o.$m, )*
                    $( $p: o.$p, )*
                };
                row.note = clean(&row.note);
                row
            }

            /// The run's parameters as recorded in the row (the inverse of
            /// [`RunRecord::new`] on the parameters).
            pub fn params(&self) -> RunParams {
                RunParams {
                    $( $h: self.$h, )*
                    $( $a: self.$a, )*
                }
            }

            /// The swept-parameter columns: (name, accessor), one per axis.
            pub const PARAMS: [(&'static str, fn(&RunRecord) -> f64); N_AXES] =
                [$( (stringify!($a), |r| r.$a) ),*];

            /// Hands `f` every column's name and value, in the CSV's order.
            pub fn visit(&self, mut f: impl FnMut(&'static str, Value<'_>)) {
                $( f(stringify!($h), self.$h.value()); )*
                $( f(stringify!($a), Value::Number(self.$a)); )*
                $( f(stringify!($s), self.$s.value()); )*
                $( f(stringify!($f), self.$f.value()); )*
                $(
                    for (name, v) in margin_names!($m).into_iter().zip(self.$m.values()) {
                        f(name, Value::Number(v));
                    }
                )*
                $(
                    for (name, v) in margin_names!($d).into_iter().zip(self.$d.values()) {
                        f(name, Value::Number(v));
                    }
                )*
                $( f(stringify!($p), self.$p.value()); )*
            }

            /// Reads column `key`'s value from `map` into the row; `false`
            /// (nothing read) for a name that is not a column.
            pub(super) fn read_column<'de, A: serde::de::MapAccess<'de>>(
                &mut self,
                key: &str,
                map: &mut A,
            ) -> Result<bool, A::Error> {
                match key {
                    $( stringify!($h) => self.$h = map.next_value()?, )*
                    $( stringify!($a) => self.$a = map.next_value()?, )*
                    $( stringify!($s) => self.$s = map.next_value()?, )*
                    $( stringify!($f) => self.$f = map.next_value()?, )*
                    $( stringify!($p) => self.$p = map.next_value()?, )*
                    _ => {
                        $(
                            if let Some(i) = margin_names!($m).iter().position(|n| *n == key) {
                                if let Some(v) = self.$m.value_mut(i) {
                                    *v = map.next_value()?;
                                }
                                return Ok(true);
                            }
                        )*
                        $(
                            if let Some(i) = margin_names!($d).iter().position(|n| *n == key) {
                                if let Some(v) = self.$d.value_mut(i) {
                                    *v = map.next_value()?;
                                }
                                return Ok(true);
                            }
                        )*
                        return Ok(false);
                    }
                }
                Ok(true)
            }
        }

        /// The columns in the CSV's order, with their section and basis.
        fn build_columns() -> Vec<Column> {
            let mut v = Vec::new();
            let mut push = |name, section, basis| v.push(Column { name, section, basis });
            $( push(stringify!($h), Section::Run, ColumnBasis::AsWritten); )*
            $( push(stringify!($a), Section::Parameters, ColumnBasis::AsWritten); )*
            $( push(stringify!($s), Section::Outcome, ColumnBasis::AsWritten); )*
            $( push(stringify!($f), Section::Outcome, ColumnBasis::Flight); )*
            $(
                for name in margin_names!($m) {
                    push(name, Section::Margins, ColumnBasis::$mb);
                }
            )*
            $(
                for name in margin_names!($d) {
                    push(name, Section::Margins, ColumnBasis::Margins);
                }
            )*
            $( push(stringify!($p), Section::Probes, ColumnBasis::AsWritten); )*
            v
        }
    };
}

dispersion_axes!(run_table);

/// A column's value, as [`RunRecord::visit`] hands it: the CSV writes it,
/// the reports read it by name ([`super::columns::Cell`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// A floating-point number (NaN and infinities kept).
    Number(f64),
    /// A count or a seed.
    Unsigned(u64),
    /// A yes/no column.
    Bool(bool),
    /// Text: a string or an enum's id.
    Text(&'a str),
}

/// The [`Value`] of a column's field.
trait ColumnValue {
    fn value(&self) -> Value<'_>;
}

impl ColumnValue for f64 {
    fn value(&self) -> Value<'_> {
        Value::Number(*self)
    }
}
impl ColumnValue for u64 {
    fn value(&self) -> Value<'_> {
        Value::Unsigned(*self)
    }
}
impl ColumnValue for u32 {
    fn value(&self) -> Value<'_> {
        Value::Unsigned(u64::from(*self))
    }
}
impl ColumnValue for bool {
    fn value(&self) -> Value<'_> {
        Value::Bool(*self)
    }
}
impl ColumnValue for String {
    fn value(&self) -> Value<'_> {
        Value::Text(self)
    }
}
impl ColumnValue for Scheme {
    fn value(&self) -> Value<'_> {
        Value::Text(self.id())
    }
}
impl ColumnValue for PlantKind {
    fn value(&self) -> Value<'_> {
        Value::Text(self.id())
    }
}
impl ColumnValue for MarginsStatus {
    fn value(&self) -> Value<'_> {
        Value::Text(self.as_str())
    }
}

/// Where a column sits in the row (`run_table!`'s sections).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// The run's identity: index, seed, scheme, plant.
    Run,
    /// The run's dispersion-axis values.
    Parameters,
    /// The main flight: its status and failure, its results.
    Outcome,
    /// The margin families and their deltas.
    Margins,
    /// How the margins were measured, and the run's bookkeeping.
    Probes,
}

/// One column of `runs.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// Its name (the CSV header).
    pub name: &'static str,
    /// Its section.
    pub section: Section,
    /// What its value is a result of.
    pub basis: ColumnBasis,
}

/// Every column of `runs.csv`, in order (`run_table!`).
pub fn run_columns() -> &'static [Column] {
    static COLUMNS: std::sync::LazyLock<Vec<Column>> = std::sync::LazyLock::new(build_columns);
    &COLUMNS
}

/// The position of `name` among [`run_columns`].
pub fn column_index(name: &str) -> Option<usize> {
    static INDEX: std::sync::LazyLock<std::collections::HashMap<&'static str, usize>> =
        std::sync::LazyLock::new(|| {
            run_columns()
                .iter()
                .enumerate()
                .map(|(i, c)| (c.name, i))
                .collect()
        });
    INDEX.get(name).copied()
}

impl RunOutcome {
    /// A failed run (everything else NaN).
    pub fn failed(failure: RunFailure) -> Self {
        Self {
            failure: Some(failure),
            ..Self::default()
        }
    }

    /// The outcome of a main flight ([`FlightResult`]'s metrics, the one
    /// definition [`crate::flight::flight_metrics`]) and its plant steps;
    /// margins not measured. A campaign run and `fly` (its `--require`,
    /// its replay of a run) take their flight columns from here.
    pub fn of_flight(r: &FlightResult) -> Self {
        let t = r.metrics.table2.as_ref();
        let g = |f: fn(&Table2Metrics) -> f64| t.map_or(f64::NAN, f);
        Self {
            failure: r.trace.failure.as_ref().map(RunFailure::flight),
            ts_s: g(|m| m.ts_s),
            undershoot_rad: g(|m| m.undershoot_rad),
            peak_rad: g(|m| m.peak_rad),
            tzc_s: g(|m| m.tzc_s),
            ss_error_rad: g(|m| m.ss_error_rad),
            rejects_disturbances: t.is_some_and(|m| m.rejects_disturbances),
            saturation_time_s: r.metrics.saturation_time_s,
            min_airspeed_m_s: r.metrics.min_airspeed_m_s,
            max_alpha_rad: r.metrics.max_alpha_rad,
            plant_steps: r.plant_steps,
            ..Self::default()
        }
    }
}

impl RunRecord {
    /// The failure's kind (`None`: the run is ok, or the column holds no
    /// kind this program writes).
    pub fn failure_kind(&self) -> Option<FailureKind> {
        self.failure_kind.parse().ok()
    }

    /// Whether the flight succeeded.
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }

    /// Whether the run's nonlinear margins were measured.
    pub fn margins_measured(&self) -> bool {
        self.margins_status == MarginsStatus::Measured
    }

    /// `v`, the value of `column` in this row, as every report counts it
    /// ([`counted`]: the summary, the heat maps, the worst-run lists and
    /// the verdict read this one rule).
    pub fn counted(&self, column: &str, v: f64) -> f64 {
        counted(column, self.ok(), self.margins_measured(), v)
    }
}

/// What a column's value is a result of: the one rule by which a run's
/// value counts, read by the summary, the heat maps, the worst-run lists
/// and the verdict alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnBasis {
    /// A result of the main flight (the Table 2 metrics, saturation,
    /// airspeed and alpha extremes): counts only when the flight completed
    /// (`status = ok`); a failed flight's values are partial-trace numbers.
    Flight,
    /// A nonlinear margin or its delta to a linear one (`nl_*` margins,
    /// `d_*`): counts only when the run's margins were measured
    /// (`margins_status = measured`), whatever the main flight did (the
    /// probes fly from trim, apart from it).
    Margins,
    /// Anything else (parameters, linear margins, probe growth rates,
    /// bookkeeping): its value as written, NaN meaning missing.
    AsWritten,
}

/// The basis of `column` (see [`ColumnBasis`]; `run_table!` gives it
/// per column; a name that is not a column is taken as written).
pub fn column_basis(column: &str) -> ColumnBasis {
    column_index(column).map_or(ColumnBasis::AsWritten, |i| run_columns()[i].basis)
}

/// The value `v` of `column` in a run whose flight completed (`flight_ok`)
/// and whose margins were measured (`margins_measured`) or not, as it
/// counts: NaN (missing) where [`column_basis`] says the value is not a
/// result of this run.
pub fn counted(column: &str, flight_ok: bool, margins_measured: bool, v: f64) -> f64 {
    match column_basis(column) {
        ColumnBasis::Flight if !flight_ok => f64::NAN,
        ColumnBasis::Margins if !margins_measured => f64::NAN,
        _ => v,
    }
}
