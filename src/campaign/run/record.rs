//! One run's result (one CSV row: [`RunRecord`]), what an evaluator returns
//! for it ([`RunOutcome`]) and how its margins are counted.
//!
//! A failed flight never aborts a campaign: whatever goes wrong with the
//! flight (trim failure, JSBSim error, divergence, even a panic) becomes a
//! row with `status = "failed"` and its reason. A fault of the environment
//! (aircraft files missing, a cache that cannot be written, a full disk) is
//! not a flight's result: the evaluator returns an
//! [`EnvironmentFault`](crate::campaign::EnvironmentFault),
//! the campaign stops non-zero and the run stays undone for `--resume`. Undefined numbers are NaN (written `NaN`); a margin that
//! was searched for and not found inside the searched range is `inf`
//! (python-control's convention for "no crossing").

use serde::{Deserialize, Serialize};

use super::params::RunParams;
use crate::campaign::axes::{dispersion_axes, N_AXES};
use crate::design::Scheme;
use crate::flight::PlantKind;
use crate::flight::{FailureReason, FlightFailure};

/// Robustness margins of one loop, broken at the plant input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Margins {
    /// Upper gain margin (dB, > 0; `inf` if none).
    pub gm_up_db: f64,
    /// Lower gain-reduction margin (dB, < 0; `-inf` if none).
    pub gm_low_db: f64,
    /// Delay margin (s; `inf` if none).
    pub dm_s: f64,
    /// Phase margin (deg).
    pub pm_deg: f64,
    /// Gain crossover frequency (rad/s).
    pub wc_rad_s: f64,
    /// Disk margin: the disk size `alpha` (skew of the spec's
    /// `margins.disk_skew`).
    pub disk_alpha: f64,
    /// Upper gain the disk guarantees (dB; `inf` if unbounded).
    pub disk_gm_up_db: f64,
    /// Lower gain the disk guarantees (dB; `-inf` for any reduction).
    pub disk_gm_low_db: f64,
    /// Phase the disk guarantees (deg).
    pub disk_pm_deg: f64,
}

impl Margins {
    /// All NaN (not measured).
    pub const NAN: Margins = Margins {
        gm_up_db: f64::NAN,
        gm_low_db: f64::NAN,
        dm_s: f64::NAN,
        pm_deg: f64::NAN,
        wc_rad_s: f64::NAN,
        disk_alpha: f64::NAN,
        disk_gm_up_db: f64::NAN,
        disk_gm_low_db: f64::NAN,
        disk_pm_deg: f64::NAN,
    };

    /// `self - other`, field by field (NaN where either is undefined;
    /// `inf - inf` is NaN too, as IEEE says).
    pub fn minus(&self, other: &Margins) -> Margins {
        Margins {
            gm_up_db: self.gm_up_db - other.gm_up_db,
            gm_low_db: self.gm_low_db - other.gm_low_db,
            dm_s: self.dm_s - other.dm_s,
            pm_deg: self.pm_deg - other.pm_deg,
            wc_rad_s: self.wc_rad_s - other.wc_rad_s,
            disk_alpha: self.disk_alpha - other.disk_alpha,
            disk_gm_up_db: self.disk_gm_up_db - other.disk_gm_up_db,
            disk_gm_low_db: self.disk_gm_low_db - other.disk_gm_low_db,
            disk_pm_deg: self.disk_pm_deg - other.disk_pm_deg,
        }
    }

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

/// What an evaluator measures for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// `None` for a successful run, else why and when it failed.
    pub failure: Option<RunFailure>,
    /// Table 2: settling time (s).
    pub ts_s: f64,
    /// Table 2: undershoot peak (rad).
    pub undershoot_rad: f64,
    /// Table 2: peak (overshoot) value (rad).
    pub peak_rad: f64,
    /// Table 2: zero-crossing time (s).
    pub tzc_s: f64,
    /// Table 2: steady-state error (rad).
    pub ss_error_rad: f64,
    /// Table 2: whether eta and rho are rejected (NaN-free: false if unknown).
    pub rejects_disturbances: bool,
    /// Time spent with the elevon command saturated (s).
    pub saturation_time_s: f64,
    /// Minimum airspeed (m/s).
    pub min_airspeed_m_s: f64,
    /// Maximum angle of attack (rad).
    pub max_alpha_rad: f64,
    /// Nonlinear margins measured in the loop.
    pub nonlinear: Margins,
    /// Linear margins from the nominal `Q_d` (at the run's delay).
    pub linear_qd: Margins,
    /// Linear margins from the plant's linearisation at the run's trim.
    pub linear_plant: Margins,
    /// Linear margins of the sampled-data loop as flown (the plant's
    /// linearisation held at the plant step, the delay lines, the
    /// autopilot as discretised): [`crate::lti::SampledLoop`].
    pub linear_sampled: Margins,
    /// Growth rate of the dominant oscillatory mode in the nominal probe,
    /// 1/s (NaN if not probed).
    pub nominal_rate_per_s: f64,
    /// Growth rate of the slow drift in the nominal probe, 1/s (`-inf`
    /// if none, NaN if not probed).
    pub nominal_drift_per_s: f64,
    /// Growth rate of the sampled-data linear loop's real (drift) mode,
    /// 1/s (`-inf` if none).
    pub linear_drift_per_s: f64,
    /// What became of the nonlinear margins.
    pub margins_status: MarginsStatus,
    /// Probe flights flown for the margins.
    pub margin_flights: u32,
    /// Plant integration steps of the whole run (all flights).
    pub plant_steps: u64,
    /// Notes on the margin measurement (bounds hit, fallbacks).
    pub note: String,
}

impl Default for RunOutcome {
    fn default() -> Self {
        Self {
            failure: None,
            ts_s: f64::NAN,
            undershoot_rad: f64::NAN,
            peak_rad: f64::NAN,
            tzc_s: f64::NAN,
            ss_error_rad: f64::NAN,
            rejects_disturbances: false,
            saturation_time_s: f64::NAN,
            min_airspeed_m_s: f64::NAN,
            max_alpha_rad: f64::NAN,
            nonlinear: Margins::NAN,
            linear_qd: Margins::NAN,
            linear_plant: Margins::NAN,
            linear_sampled: Margins::NAN,
            nominal_rate_per_s: f64::NAN,
            nominal_drift_per_s: f64::NAN,
            linear_drift_per_s: f64::NAN,
            margins_status: MarginsStatus::NotMeasured,
            margin_flights: 0,
            plant_steps: 0,
            note: String::new(),
        }
    }
}

impl RunOutcome {
    /// A failed run (everything else NaN).
    pub fn failed(failure: RunFailure) -> Self {
        Self {
            failure: Some(failure),
            ..Self::default()
        }
    }
}

/// Generates [`RunRecord`] from the axis list ([`crate::campaign::axes`]): the
/// parameter columns sit between `plant` and `status`, in the list's order.
macro_rules! define_run_record {
    ($( $(#[$doc:meta])* $name:ident : [$lo:expr, $hi:expr] $unit:literal, $default:expr; )*) => {
        /// One CSV row: the run's parameters, then its outcome, then the deltas.
        /// Flat (the csv crate cannot flatten nested structs).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[allow(missing_docs)] // column meanings: see RunParams, RunOutcome and Margins
        pub struct RunRecord {
            pub index: u64,
            pub seed: u64,
            pub scheme: Scheme,
            pub plant: PlantKind,
            $( $(#[$doc])* pub $name: f64, )*
            /// `ok` or `failed`.
            pub status: String,
            /// The failure's kind ([`FailureKind`]'s id; empty when ok).
            pub failure_kind: String,
            pub failure_reason: String,
            pub failure_time_s: f64,
            pub ts_s: f64,
            pub undershoot_rad: f64,
            pub peak_rad: f64,
            pub tzc_s: f64,
            pub ss_error_rad: f64,
            pub rejects_disturbances: bool,
            pub saturation_time_s: f64,
            pub min_airspeed_m_s: f64,
            pub max_alpha_rad: f64,
            /// Nonlinear (measured) margins.
            pub nl_gm_up_db: f64,
            pub nl_gm_low_db: f64,
            pub nl_dm_s: f64,
            pub nl_pm_deg: f64,
            pub nl_wc_rad_s: f64,
            pub nl_disk_alpha: f64,
            pub nl_disk_gm_up_db: f64,
            pub nl_disk_gm_low_db: f64,
            pub nl_disk_pm_deg: f64,
            /// Linear margins of the nominal `Q_d` at the run's delay.
            pub lq_gm_up_db: f64,
            pub lq_gm_low_db: f64,
            pub lq_dm_s: f64,
            pub lq_pm_deg: f64,
            pub lq_wc_rad_s: f64,
            pub lq_disk_alpha: f64,
            pub lq_disk_gm_up_db: f64,
            pub lq_disk_gm_low_db: f64,
            pub lq_disk_pm_deg: f64,
            /// Linear margins of the plant's linearisation at the run's trim (continuous controller).
            pub lp_gm_up_db: f64,
            pub lp_gm_low_db: f64,
            pub lp_dm_s: f64,
            pub lp_pm_deg: f64,
            pub lp_wc_rad_s: f64,
            pub lp_disk_alpha: f64,
            pub lp_disk_gm_up_db: f64,
            pub lp_disk_gm_low_db: f64,
            pub lp_disk_pm_deg: f64,
            /// Linear margins of the sampled-data loop as flown (exact eigenvalue boundary).
            pub ls_gm_up_db: f64,
            pub ls_gm_low_db: f64,
            pub ls_dm_s: f64,
            pub ls_pm_deg: f64,
            pub ls_wc_rad_s: f64,
            pub ls_disk_alpha: f64,
            pub ls_disk_gm_up_db: f64,
            pub ls_disk_gm_low_db: f64,
            pub ls_disk_pm_deg: f64,
            /// Deltas nonlinear - linear(plant linearisation).
            pub d_lp_gm_up_db: f64,
            pub d_lp_gm_low_db: f64,
            pub d_lp_dm_s: f64,
            pub d_lp_pm_deg: f64,
            pub d_lp_wc_rad_s: f64,
            pub d_lp_disk_alpha: f64,
            pub d_lp_disk_gm_up_db: f64,
            pub d_lp_disk_gm_low_db: f64,
            pub d_lp_disk_pm_deg: f64,
            /// Deltas nonlinear - linear(nominal Q_d).
            pub d_lq_gm_up_db: f64,
            pub d_lq_gm_low_db: f64,
            pub d_lq_dm_s: f64,
            pub d_lq_pm_deg: f64,
            pub d_lq_wc_rad_s: f64,
            pub d_lq_disk_alpha: f64,
            pub d_lq_disk_gm_up_db: f64,
            pub d_lq_disk_gm_low_db: f64,
            pub d_lq_disk_pm_deg: f64,
            /// Deltas nonlinear - sampled-data linear: the nonlinearity alone.
            pub d_ls_gm_up_db: f64,
            pub d_ls_gm_low_db: f64,
            pub d_ls_dm_s: f64,
            pub d_ls_pm_deg: f64,
            pub d_ls_wc_rad_s: f64,
            pub d_ls_disk_alpha: f64,
            pub d_ls_disk_gm_up_db: f64,
            pub d_ls_disk_gm_low_db: f64,
            pub d_ls_disk_pm_deg: f64,
            /// Growth rate of the nominal probe's dominant oscillatory mode (1/s).
            pub nl_nominal_rate_per_s: f64,
            /// Growth rate of the nominal probe's slow drift (1/s; `-inf` none).
            pub nl_drift_per_s: f64,
            /// Growth rate of the sampled-data linear loop's drift mode (1/s).
            pub ls_drift_per_s: f64,
            /// `measured`, `not-measured`, `loop-unstable`, `probe-failed`, `hysteresis` or `saturated`.
            pub margins_status: MarginsStatus,
            pub margin_flights: u32,
            pub plant_steps: u64,
            pub note: String,
        }

        impl RunRecord {
            /// The failure's kind (`None`: the run is ok, or the column
            /// holds no kind this program writes).
            pub fn failure_kind(&self) -> Option<FailureKind> {
                self.failure_kind.parse().ok()
            }

            /// Assembles a row from the run's parameters and its outcome.
            pub fn new(p: &RunParams, o: RunOutcome) -> Self {
                let d_lp = o.nonlinear.minus(&o.linear_plant);
                let d_lq = o.nonlinear.minus(&o.linear_qd);
                let d_ls = o.nonlinear.minus(&o.linear_sampled);
                // Keep CSV fields on one line whatever the message.
                let clean = |s: &str| s.replace(['\n', '\r'], " ");
                Self {
                    index: p.index,
                    seed: p.seed,
                    scheme: p.scheme,
                    plant: p.plant,
                    $( $name: p.$name, )*
                    status: if o.failure.is_some() { "failed" } else { "ok" }.to_string(),
                    failure_kind: o
                        .failure
                        .as_ref()
                        .map_or(String::new(), |f| f.kind.id().to_string()),
                    failure_reason: clean(o.failure.as_ref().map_or("", |f| f.detail.as_str())),
                    failure_time_s: o.failure.as_ref().map_or(f64::NAN, |f| f.at_s),
                    ts_s: o.ts_s,
                    undershoot_rad: o.undershoot_rad,
                    peak_rad: o.peak_rad,
                    tzc_s: o.tzc_s,
                    ss_error_rad: o.ss_error_rad,
                    rejects_disturbances: o.rejects_disturbances,
                    saturation_time_s: o.saturation_time_s,
                    min_airspeed_m_s: o.min_airspeed_m_s,
                    max_alpha_rad: o.max_alpha_rad,
                    nl_gm_up_db: o.nonlinear.gm_up_db,
                    nl_gm_low_db: o.nonlinear.gm_low_db,
                    nl_dm_s: o.nonlinear.dm_s,
                    nl_pm_deg: o.nonlinear.pm_deg,
                    nl_wc_rad_s: o.nonlinear.wc_rad_s,
                    nl_disk_alpha: o.nonlinear.disk_alpha,
                    nl_disk_gm_up_db: o.nonlinear.disk_gm_up_db,
                    nl_disk_gm_low_db: o.nonlinear.disk_gm_low_db,
                    nl_disk_pm_deg: o.nonlinear.disk_pm_deg,
                    lq_gm_up_db: o.linear_qd.gm_up_db,
                    lq_gm_low_db: o.linear_qd.gm_low_db,
                    lq_dm_s: o.linear_qd.dm_s,
                    lq_pm_deg: o.linear_qd.pm_deg,
                    lq_wc_rad_s: o.linear_qd.wc_rad_s,
                    lq_disk_alpha: o.linear_qd.disk_alpha,
                    lq_disk_gm_up_db: o.linear_qd.disk_gm_up_db,
                    lq_disk_gm_low_db: o.linear_qd.disk_gm_low_db,
                    lq_disk_pm_deg: o.linear_qd.disk_pm_deg,
                    lp_gm_up_db: o.linear_plant.gm_up_db,
                    lp_gm_low_db: o.linear_plant.gm_low_db,
                    lp_dm_s: o.linear_plant.dm_s,
                    lp_pm_deg: o.linear_plant.pm_deg,
                    lp_wc_rad_s: o.linear_plant.wc_rad_s,
                    lp_disk_alpha: o.linear_plant.disk_alpha,
                    lp_disk_gm_up_db: o.linear_plant.disk_gm_up_db,
                    lp_disk_gm_low_db: o.linear_plant.disk_gm_low_db,
                    lp_disk_pm_deg: o.linear_plant.disk_pm_deg,
                    ls_gm_up_db: o.linear_sampled.gm_up_db,
                    ls_gm_low_db: o.linear_sampled.gm_low_db,
                    ls_dm_s: o.linear_sampled.dm_s,
                    ls_pm_deg: o.linear_sampled.pm_deg,
                    ls_wc_rad_s: o.linear_sampled.wc_rad_s,
                    ls_disk_alpha: o.linear_sampled.disk_alpha,
                    ls_disk_gm_up_db: o.linear_sampled.disk_gm_up_db,
                    ls_disk_gm_low_db: o.linear_sampled.disk_gm_low_db,
                    ls_disk_pm_deg: o.linear_sampled.disk_pm_deg,
                    d_lp_gm_up_db: d_lp.gm_up_db,
                    d_lp_gm_low_db: d_lp.gm_low_db,
                    d_lp_dm_s: d_lp.dm_s,
                    d_lp_pm_deg: d_lp.pm_deg,
                    d_lp_wc_rad_s: d_lp.wc_rad_s,
                    d_lp_disk_alpha: d_lp.disk_alpha,
                    d_lp_disk_gm_up_db: d_lp.disk_gm_up_db,
                    d_lp_disk_gm_low_db: d_lp.disk_gm_low_db,
                    d_lp_disk_pm_deg: d_lp.disk_pm_deg,
                    d_lq_gm_up_db: d_lq.gm_up_db,
                    d_lq_gm_low_db: d_lq.gm_low_db,
                    d_lq_dm_s: d_lq.dm_s,
                    d_lq_pm_deg: d_lq.pm_deg,
                    d_lq_wc_rad_s: d_lq.wc_rad_s,
                    d_lq_disk_alpha: d_lq.disk_alpha,
                    d_lq_disk_gm_up_db: d_lq.disk_gm_up_db,
                    d_lq_disk_gm_low_db: d_lq.disk_gm_low_db,
                    d_lq_disk_pm_deg: d_lq.disk_pm_deg,
                    d_ls_gm_up_db: d_ls.gm_up_db,
                    d_ls_gm_low_db: d_ls.gm_low_db,
                    d_ls_dm_s: d_ls.dm_s,
                    d_ls_pm_deg: d_ls.pm_deg,
                    d_ls_wc_rad_s: d_ls.wc_rad_s,
                    d_ls_disk_alpha: d_ls.disk_alpha,
                    d_ls_disk_gm_up_db: d_ls.disk_gm_up_db,
                    d_ls_disk_gm_low_db: d_ls.disk_gm_low_db,
                    d_ls_disk_pm_deg: d_ls.disk_pm_deg,
                    nl_nominal_rate_per_s: o.nominal_rate_per_s,
                    nl_drift_per_s: o.nominal_drift_per_s,
                    ls_drift_per_s: o.linear_drift_per_s,
                    margins_status: o.margins_status,
                    margin_flights: o.margin_flights,
                    plant_steps: o.plant_steps,
                    note: clean(&o.note),
                }
            }

            /// The run's parameters as recorded in the row (the inverse of
            /// [`RunRecord::new`] on the parameters).
            pub fn params(&self) -> RunParams {
                RunParams {
                    index: self.index,
                    seed: self.seed,
                    scheme: self.scheme,
                    plant: self.plant,
                    $( $name: self.$name, )*
                }
            }

            /// The swept-parameter columns: (name, accessor), one per axis.
            pub const PARAMS: [(&'static str, fn(&RunRecord) -> f64); N_AXES] =
                [$( (stringify!($name), |r| r.$name) ),*];
        }
    };
}
dispersion_axes!(define_run_record);

impl RunRecord {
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

/// The columns whose value is a result of the main flight.
pub const FLIGHT_COLUMNS: [&str; 9] = [
    "ts_s",
    "undershoot_rad",
    "peak_rad",
    "tzc_s",
    "ss_error_rad",
    "rejects_disturbances",
    "saturation_time_s",
    "min_airspeed_m_s",
    "max_alpha_rad",
];

/// The basis of `column` (see [`ColumnBasis`]).
pub fn column_basis(column: &str) -> ColumnBasis {
    if FLIGHT_COLUMNS.contains(&column) {
        ColumnBasis::Flight
    } else if (column.starts_with("nl_") || column.starts_with("d_"))
        && column != "nl_nominal_rate_per_s"
        && column != "nl_drift_per_s"
    {
        ColumnBasis::Margins
    } else {
        ColumnBasis::AsWritten
    }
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
