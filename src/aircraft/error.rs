//! Errors of the `aircraft` module.

use std::path::PathBuf;

/// Errors of the `aircraft` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AircraftError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
    /// No per-user cache folder (no home folder, no `XDG_CACHE_HOME`) and
    /// no override: there is no shared fallback.
    #[error("no per-user cache folder (no home folder or XDG_CACHE_HOME): set {env} to a folder of your own; a shared folder in the temporary directory is not used (another user could plant files there)")]
    NoCacheDir {
        /// The variable that names a cache folder.
        env: &'static str,
    },
    /// An unknown plant-hypothesis id (or another unknown name).
    #[error(transparent)]
    UnknownName(#[from] crate::names::UnknownName),
    /// The model asks for an airframe no flying wing can be.
    #[error("no plausible {hypothesis} airframe matches the model: {reason}")]
    Implausible {
        /// The hypothesis (`identified` or `physical`).
        hypothesis: &'static str,
        /// Why, in the model's terms, and what to change.
        reason: String,
    },
    /// The refined airframe misses the match tolerances.
    #[error("no {hypothesis} airframe matches the model within {tolerance}: {reason}")]
    NoMatch {
        /// The hypothesis.
        hypothesis: &'static str,
        /// The tolerances, in words.
        tolerance: &'static str,
        /// The worst errors left.
        reason: String,
    },
    /// An aircraft folder is missing.
    #[error("no aircraft {model:?} in {dir}: {hint}")]
    Missing {
        /// Model name.
        model: String,
        /// The aircraft directory searched.
        dir: PathBuf,
        /// The ways to give a folder.
        hint: String,
    },
    /// JSBSim's aircraft catalogue cannot be found.
    #[error("JSBSim's aircraft catalogue is not found ({tried}): {hint}")]
    CatalogueMissing {
        /// What was looked at.
        tried: String,
        /// How to get it ([`super::catalogue::CATALOGUE_HINT`]).
        hint: &'static str,
    },
    /// No such JSBSim model.
    #[error("no JSBSim model {name:?} in {dir}: {}", close_list(close))]
    UnknownModel {
        /// The name asked for.
        name: String,
        /// The aircraft folder searched.
        dir: PathBuf,
        /// The close names there, closest first.
        close: Vec<String>,
    },
    /// The pitch command property is not in the model's property tree.
    #[error(
        "model {model} has no property {property} to command pitch with (JSBSim's standard \
             is fcs/elevator-cmd-norm)"
    )]
    NoPitchCommand {
        /// The model.
        model: String,
        /// The property named.
        property: String,
    },
    /// The pitch rate does not respond to the pitch command.
    #[error(
        "the pitch rate of model {model} does not respond to {property}: a unit command \
             changes q' by {qdot_per_unit:.3e} rad/s^2 at the trim point (below {threshold:.0e}; \
             is it connected to the elevator?)"
    )]
    NoPitchResponse {
        /// The model.
        model: String,
        /// The property.
        property: String,
        /// `d q' / d command` at the trim point, rad/s^2 per unit command.
        qdot_per_unit: f64,
        /// The least accepted, rad/s^2 per unit command.
        threshold: f64,
    },
    /// A trim speed outside the flight envelope.
    #[error("speed {speed_m_s} m/s is outside the flight envelope [{min_m_s}, {max_m_s}] m/s")]
    OutsideEnvelope {
        /// The speed asked for, m/s.
        speed_m_s: f64,
        /// Lowest envelope speed, m/s.
        min_m_s: f64,
        /// Highest envelope speed, m/s.
        max_m_s: f64,
    },
    /// The aircraft files could not be loaded.
    #[error("cannot load aircraft {model:?} from {dir}: {source}")]
    Load {
        /// Model name.
        model: String,
        /// The aircraft directory searched.
        dir: PathBuf,
        /// The JSBSim wrapper's error.
        #[source]
        source: crate::fdm::FdmError,
    },
    /// An engine of the model that JSBSim cannot run as the model intends.
    #[error("aircraft {model}: engine {engine} ({}) {reason}", .engine_file.display())]
    EngineModel {
        /// The model.
        model: String,
        /// The engine's index.
        engine: usize,
        /// Its engine file.
        engine_file: PathBuf,
        /// What is wrong, and what would make it work.
        reason: String,
    },
    /// Neither JSBSim's trim nor the Newton trim converged.
    #[error("trim failed for {model} at {speed_m_s} m/s, gamma {gamma_rad} rad: {reason}")]
    TrimFailed {
        /// Model name.
        model: String,
        /// Speed, m/s.
        speed_m_s: f64,
        /// Flight-path angle, rad.
        gamma_rad: f64,
        /// Why (the last residuals or the wrapper's error).
        reason: String,
    },
    /// The linearisation lacks a state or input this module needs.
    #[error("JSBSim's linearisation has no {kind} named {name:?}")]
    MissingLinearizationSignal {
        /// "state" or "input".
        kind: &'static str,
        /// The JSBSim name.
        name: &'static str,
    },
    /// A file or directory could not be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file or directory.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// From the JSBSim wrapper.
    #[error(transparent)]
    Fdm(#[from] crate::fdm::FdmError),
    /// From the linear toolbox.
    #[error(transparent)]
    Lti(#[from] crate::lti::LtiError),
}

/// The close names of an [`AircraftError::UnknownModel`], in words.
fn close_list(close: &[String]) -> String {
    if close.is_empty() {
        "no model there has a close name".to_owned()
    } else {
        format!("did you mean {}?", close.join(", "))
    }
}

impl AircraftError {
    /// Whether this is a fault of the environment (the aircraft files are
    /// missing, unreadable or do not load; a file cannot be written) rather
    /// than of the flight asked for (a trim that does not converge, a speed
    /// outside the envelope): a campaign stops on it instead of recording a
    /// failed run.
    pub fn is_environment_fault(&self) -> bool {
        match self {
            AircraftError::Load { .. }
            | AircraftError::CatalogueMissing { .. }
            | AircraftError::Read { .. }
            | AircraftError::Write { .. }
            | AircraftError::NoCacheDir { .. } => true,
            AircraftError::Fdm(e) => matches!(
                e,
                crate::fdm::FdmError::Open { .. }
                    | crate::fdm::FdmError::ModelLoad { .. }
                    | crate::fdm::FdmError::InitialConditions { .. }
            ),
            _ => false,
        }
    }
}
