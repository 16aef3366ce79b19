//! The flying wing of [Paper, sec. 3] as a JSBSim aircraft, matched to the
//! identified pitch-rate model `Q_d` (eq. (1)) under two plant hypotheses.
//!
//! # API
//! - [`PlantHypothesis`] (`identified` | `physical`, [`std::str::FromStr`]) and
//!   [`PlantHypothesis::model_name`] (`imcwing-identified`, `imcwing-physical`).
//! - [`aircraft_root`]: the root JSBSim is pointed at for the paper's two
//!   aircraft (it holds `aircraft/`): `IMCPITCH_AIRCRAFT_ROOT`, else the
//!   source tree, else the copy embedded in the binary ([`store`]).
//! - [`hypotheses_for`], [`command_path_lag_for`], [`check_speed_in`]: the
//!   same for any model and envelope (another vehicle's).
//! - [`load`] / [`load_from`]: a fresh [`Fdm`] with the model loaded, its
//!   reset file applied and the integration rate set
//!   ([`DEFAULT_RATE_HZ`]).
//! - [`trim()`]: JSBSim's trim where it works, a Newton trim on JSBSim's own
//!   accelerations where it does not ([`TrimPoint`], [`TrimMethod`]).
//! - [`linearize_pitch`]: JSBSim's `FGLinearization` at the trim point, the
//!   elevon-command-to-q transfer function of the full longitudinal model
//!   (phugoid included) and its short-period modal parts ([`PitchModel`]).
//! - [`command_path_lag`]: the lag the harness must put in the command path
//!   of a hypothesis (none for `identified`, the all-pass for `physical`).
//! - [`MassDispersion`] / [`load_dispersed`]: mass, `Iyy` and CG
//!   dispersions as a dispersed copy of the aircraft files ([`dispersion`]).
//! - [`files_sha256`]: the content hash of a model's files ([`files`]).
//! - [`matching`]: the derivation of the coefficients; [`refine`]: its
//!   correction on the full linearisation; [`xml`]: the file writer.
//! - [`matched`]: the whole match for any model ([`matched::MatchSpec`] ->
//!   [`matched::match_aircraft`] -> [`matched::MatchReport`]) and the
//!   envelope sweep ([`matched::envelope_sweep`]); [`store`]: where aircraft
//!   folders live (the paper's embedded pair, the content-keyed cache of
//!   matched aircraft).
//! - [`cruise`]: the cruise point of every fixed-wing aircraft of the
//!   catalogue (the coverage's data).
//! - [`catalogue`]: JSBSim's aircraft catalogue (found from the build's
//!   source package, or `IMCPITCH_JSBSIM_ROOT`) and user model folders;
//!   [`existing`]: any such model loaded with its engines running, its
//!   pitch command checked, trimmed at a speed and altitude and linearised
//!   ([`existing::ExistingAircraft::operating_point`]); [`rates`]: the
//!   integration and autopilot rates from a vehicle's dynamics.
//! - [`NOMINAL_SPEED_M_S`], [`ENVELOPE_M_S`], [`check_speed`].
//!
//! # Nominal trim speed: 18 m/s
//! The paper does not say at which speed `Q_d` was identified. 18 m/s is a
//! cruise speed for a 0.85 kg, 0.22 m^2 electric wing (twice its 9 m/s
//! stall speed, CL = 0.20), it sits at the geometric middle of the
//! 12-25 m/s envelope (sqrt(12 * 25) = 17.3), and there the phugoid
//! (0.74 rad/s) lies a factor 2.7 below the paper's band (2-40 rad/s), so the
//! band sees the short period. At lower speeds the phugoid's tail exceeds
//! 1 dB at 2 rad/s.
//!
//! # Integration rate: 1 kHz (a parameter of [`load_from`])
//! The short period is 20.4 rad/s (3.2 Hz). JSBSim's default integrators
//! (two-step Adams-Bashforth for the rates) have a phase error of about
//! `(5/12) (w dt)^2` per radian of motion: at 1 kHz (`w dt` = 0.02) that is
//! 0.06 deg per short-period cycle, at 500 Hz 0.24 deg, at JSBSim's default
//! 120 Hz 4 deg, which is the size of the 5 deg match tolerance. 1 kHz also
//! lets the harness place the 63.2 ms delay to 1 ms (63 steps plus a
//! fraction) and costs about 20 us per step.
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, eq. (1), sec. 3.
//! - B. Etkin and L. D. Reid, *Dynamics of Flight*, 3rd ed., Wiley, 1996,
//!   ch. 6 (short-period approximation).
//! - R. W. Beard and T. W. McLain, *Small Unmanned Aircraft*, Princeton,
//!   2012, ch. 4 and app. E (small-UAV aerodynamic model, flying-wing data).

pub mod catalogue;
pub mod cruise;
pub mod dispersion;
mod error;
pub mod existing;
pub mod family;
pub mod files;
pub mod geometry;
mod linear;
pub mod matched;
pub mod matching;
pub mod rates;
pub mod refine;
pub mod sizing;
pub mod store;
mod trim;
pub mod xml;

use std::path::{Path, PathBuf};

use serde::Serialize;

pub use dispersion::{load_dispersed, MassDispersion, MassProperties};
pub use error::AircraftError;
pub use files::{file_sha256, files_sha256, model_files_sha256};
pub use linear::{
    command_derivatives, linearize_pitch, linearize_pitch_by_differences, linearize_pitch_command,
    linearize_pitch_flown, linearize_pitch_with_propellers, PitchModel,
};
pub(crate) use trim::throttle_handles;
pub(crate) use trim::LateralHandles;
pub use trim::{
    set_trim_point, trim, trim_with, LateralTrim, TrimMethod, TrimOptions, TrimPoint,
    FULL_THROTTLE, IC_ZERO_PROPERTIES, ZERO_COMMAND_PROPERTIES,
};

use crate::fdm::{Fdm, FdmPaths};
use crate::lti::TransferFunction;

/// Nominal trim speed, m/s (see the module docs for the choice).
pub const NOMINAL_SPEED_M_S: f64 = 18.0;
/// The flight envelope in which trims are offered, m/s (inclusive).
pub const ENVELOPE_M_S: (f64, f64) = (12.0, 25.0);
/// Trim altitude above sea level, m (ISA density 1.2075 kg/m^3).
pub const TRIM_ALTITUDE_M: f64 = 150.0;
/// Default JSBSim integration rate, Hz (see the module docs).
pub const DEFAULT_RATE_HZ: f64 = 1000.0;
/// Environment variable that overrides [`aircraft_root`].
pub const ROOT_ENV: &str = "IMCPITCH_AIRCRAFT_ROOT";

/// Which explanation of the identified right-half-plane zero the aircraft
/// embodies (the matched wing's airframe; the plants that fly it are
/// [`crate::flight::PlantKind`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantHypothesis {
    /// The airframe itself has the +6.37 rad/s zero (unusual elevon lift).
    Identified,
    /// A realistic airframe (zero at -6.37 rad/s) plus an all-pass lag in the
    /// command path.
    Physical,
}

crate::names::named_enum! {
    PlantHypothesis: "plant hypothesis" {
        Identified => "identified",
        Physical => "physical",
    }
}

impl PlantHypothesis {
    /// The JSBSim model (directory) name.
    pub fn model_name(self) -> &'static str {
        match self {
            PlantHypothesis::Identified => "imcwing-identified",
            PlantHypothesis::Physical => "imcwing-physical",
        }
    }
}

/// The ways to give an aircraft folder, for the messages of a missing one.
pub const ROOT_HINT: &str = "give a folder that holds aircraft/<model>/ with \
    IMCPITCH_AIRCRAFT_ROOT=DIR (or --root DIR where a command has it), or build a vehicle's \
    aircraft with `imcpitch match-aircraft --vehicle FILE --out DIR`; the paper's two aircraft \
    are embedded in the binary and are unpacked into the cache (IMCPITCH_CACHE_DIR) when the \
    source folder is gone";

/// The directory JSBSim is rooted at for the paper's two aircraft: it holds
/// `aircraft/<model>/`. In order:
/// 1. the `IMCPITCH_AIRCRAFT_ROOT` environment variable, when set;
/// 2. the crate's own directory (`CARGO_MANIFEST_DIR` at build time), when
///    its `aircraft/` is still there (a build in the source tree);
/// 3. the copy embedded in the binary, unpacked once into the cache
///    ([`store::paper_aircraft_root`]), so a moved or installed binary flies.
///
/// When even the cache cannot be written the source path is returned, and
/// loading from it fails with [`AircraftError::Missing`] naming the ways to
/// give a folder ([`ROOT_HINT`]).
pub fn aircraft_root() -> PathBuf {
    if let Some(p) = std::env::var_os(ROOT_ENV).filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    let source = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if store::holds_paper_aircraft(&source) {
        return source;
    }
    store::paper_aircraft_root().unwrap_or(source)
}

/// Checks that a speed lies in the paper's envelope, [`ENVELOPE_M_S`].
///
/// # Errors
/// [`AircraftError::OutsideEnvelope`] naming the speed and the envelope.
pub fn check_speed(speed_m_s: f64) -> Result<(), AircraftError> {
    check_speed_in(speed_m_s, ENVELOPE_M_S)
}

/// Checks that a speed lies in an envelope `(lo, hi)`, m/s (inclusive).
///
/// # Errors
/// [`AircraftError::OutsideEnvelope`] naming the speed and the envelope.
pub fn check_speed_in(speed_m_s: f64, envelope_m_s: (f64, f64)) -> Result<(), AircraftError> {
    let (lo, hi) = envelope_m_s;
    if speed_m_s.is_finite() && (lo..=hi).contains(&speed_m_s) {
        Ok(())
    } else {
        Err(AircraftError::OutsideEnvelope {
            speed_m_s,
            min_m_s: lo,
            max_m_s: hi,
        })
    }
}

/// A fresh executive with the hypothesis' aircraft from [`aircraft_root`],
/// at [`DEFAULT_RATE_HZ`].
///
/// # Errors
/// See [`load_from`].
pub fn load(hypothesis: PlantHypothesis) -> Result<Fdm, AircraftError> {
    load_from(&aircraft_root(), hypothesis, DEFAULT_RATE_HZ)
}

/// A fresh executive rooted at `root` (which holds `aircraft/`) with the
/// hypothesis' model and reset file loaded and the integration rate set.
///
/// # Errors
/// [`AircraftError::Load`] naming the model and directory (missing or
/// corrupt files), [`AircraftError::Invalid`] for a non-positive rate.
pub fn load_from(
    root: &Path,
    hypothesis: PlantHypothesis,
    rate_hz: f64,
) -> Result<Fdm, AircraftError> {
    load_with_paths(&FdmPaths::new(root), hypothesis, rate_hz)
}

/// [`load_from`] with explicit JSBSim paths (`paths.aircraft` holds
/// `<model>/`; relative paths are relative to `paths.root`).
///
/// # Errors
/// As [`load_from`].
pub fn load_with_paths(
    paths: &FdmPaths,
    hypothesis: PlantHypothesis,
    rate_hz: f64,
) -> Result<Fdm, AircraftError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(AircraftError::Invalid(format!(
            "integration rate {rate_hz} Hz must be finite and positive"
        )));
    }
    let model = hypothesis.model_name();
    let dir = paths.root.join(&paths.aircraft);
    if !dir.join(model).join(format!("{model}.xml")).is_file() {
        return Err(AircraftError::Missing {
            model: model.to_owned(),
            dir,
            hint: ROOT_HINT.to_owned(),
        });
    }
    let wrap = |source| AircraftError::Load {
        model: model.to_owned(),
        dir: paths.root.join(&paths.aircraft),
        source,
    };
    let mut fdm = Fdm::with_paths(paths).map_err(wrap)?;
    fdm.load_model(model).map_err(wrap)?;
    fdm.load_ic(Path::new(xml::RESET_FILE)).map_err(wrap)?;
    fdm.set_dt(1.0 / rate_hz).map_err(wrap)?;
    Ok(fdm)
}

/// The lag the harness puts in the command path of a hypothesis, applied
/// AFTER the identified 63 ms delay (plant input -> delay -> lag -> elevon
/// command, see [`crate::flight::JsbsimPlant`]; for these linear blocks the
/// order does not change the response, but the surface limit sits after
/// the lag): `None` for `identified`; for `physical` the
/// first-order all-pass `(1 - s/a)/(1 + s/a)` with `a` the identified zero
/// (6.37 rad/s), read from `Q_d`, which turns the airframe's left-half-plane
/// zero into `Q_d`'s right-half-plane one (`2 atan(w/a)` of lag, unit gain).
///
/// # Formula
/// ```text
/// L(s) = (1 - s/a) / (1 + s/a),   a = b0/|b1| of Q_d = 677/106.2
/// ```
///
/// # Errors
/// From the toolbox (never for the paper's `Q_d`).
pub fn command_path_lag(
    hypothesis: PlantHypothesis,
) -> Result<Option<TransferFunction>, AircraftError> {
    command_path_lag_for(&identified_target()?, hypothesis)
}

/// [`command_path_lag`] for any target: the all-pass of the physical
/// hypothesis takes `a` from the target's own zero.
///
/// # Errors
/// [`AircraftError::Invalid`] for a physical hypothesis of a target whose
/// zero is not in the right half-plane (there is no lag to explain);
/// toolbox errors.
pub fn command_path_lag_for(
    target: &matching::ShortPeriodTarget,
    hypothesis: PlantHypothesis,
) -> Result<Option<TransferFunction>, AircraftError> {
    match hypothesis {
        PlantHypothesis::Identified => Ok(None),
        PlantHypothesis::Physical => {
            let z = target.zero_rad_s();
            if !(z.is_finite() && z > 0.0) {
                return Err(AircraftError::Invalid(format!(
                    "the physical hypothesis explains a right-half-plane zero by a command-path \
                     lag; this model's zero is at {z} rad/s (one airframe, identified, carries it)"
                )));
            }
            let a = z.abs();
            Ok(Some(TransferFunction::from_descending(
                &[-1.0 / a, 1.0],
                &[1.0 / a, 1.0],
                0.0,
            )?))
        }
    }
}

/// The hypotheses a target needs: both when its zero is in the right
/// half-plane (the airframe has it, or a realistic airframe plus a lag);
/// only [`PlantHypothesis::Identified`] when it is in the left half-plane
/// (the airframe has it, and nothing is left to explain).
pub fn hypotheses_for(target: &matching::ShortPeriodTarget) -> &'static [PlantHypothesis] {
    if target.zero_rad_s() > 0.0 {
        &PlantHypothesis::ALL
    } else {
        &PlantHypothesis::ALL[..1]
    }
}

/// The delay-free identified model as a short-period target
/// ([Paper, eq. (1)], through [`crate::design::models::identified_qd`]).
///
/// # Errors
/// [`AircraftError::Invalid`] if the model cannot be read.
pub fn identified_target() -> Result<matching::ShortPeriodTarget, AircraftError> {
    let qd = crate::design::models::identified_qd()
        .map_err(|e| AircraftError::Invalid(format!("identified model Q_d: {e}")))?;
    matching::ShortPeriodTarget::from_tf(&qd)
}

impl TrimMethod {
    /// The method's id in files (`jsbsim-trim`, `jsbsim-then-newton`,
    /// `newton`).
    pub fn id(self) -> &'static str {
        match self {
            TrimMethod::JsbsimTrim => "jsbsim-trim",
            TrimMethod::JsbsimThenNewton => "jsbsim-then-newton",
            TrimMethod::Newton => "newton",
        }
    }
}

impl std::fmt::Display for TrimMethod {
    /// In words, for people: `JSBSim's trim`, `JSBSim's trim polished by
    /// the Newton trim`, `the Newton trim`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            TrimMethod::JsbsimTrim => "JSBSim's trim",
            TrimMethod::JsbsimThenNewton => "JSBSim's trim polished by the Newton trim",
            TrimMethod::Newton => "the Newton trim",
        })
    }
}
