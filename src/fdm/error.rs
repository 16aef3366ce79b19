//! Errors of the `fdm` module.

use std::ffi::NulError;
use std::path::PathBuf;

/// Errors of the `fdm` module: every failure of JSBSim or of the wrapper,
/// naming the file or property at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FdmError {
    /// Invalid input, with what was wrong.
    #[error("{0}")]
    Invalid(String),
    /// A JSBSim call failed; `code` is the shim's `JSB_E_*` status.
    #[error("JSBSim {op} failed ({code}): {message}")]
    Native {
        /// The shim operation, e.g. `"run_ic"`.
        op: &'static str,
        /// The shim's status code.
        code: i32,
        /// JSBSim's message, with the warnings and errors it logged meanwhile.
        message: String,
    },
    /// The executive could not be created for this root directory.
    #[error("cannot create a JSBSim executive with root {root:?}: {message}")]
    Open {
        /// The root directory given.
        root: PathBuf,
        /// JSBSim's message.
        message: String,
    },
    /// An aircraft model could not be loaded.
    #[error("cannot load JSBSim model {model:?} (expected {file:?}): {message}")]
    ModelLoad {
        /// The model name.
        model: String,
        /// The file JSBSim reads: `<aircraft path>/<model>/<model>.xml`.
        file: PathBuf,
        /// JSBSim's message.
        message: String,
    },
    /// An initial-condition (reset) file could not be loaded.
    #[error("cannot load initial conditions {file:?}: {message}")]
    InitialConditions {
        /// The reset file.
        file: PathBuf,
        /// JSBSim's message.
        message: String,
    },
    /// The property does not exist in this executive's property tree.
    #[error("property not found: {0}")]
    UnknownProperty(String),
    /// The property exists but cannot be written.
    #[error("property is read-only: {0}")]
    ReadOnly(String),
    /// The property's unit suffix looks imperial but has no SI conversion.
    #[error("property {name}: unit suffix -{suffix} has no SI conversion")]
    UnknownUnit {
        /// The property.
        name: String,
        /// The suffix that was not recognised.
        suffix: String,
    },
    /// A handle was used with another executive, or after `load_model`.
    #[error("property handle {0} belongs to another executive or an earlier model")]
    StaleHandle(String),
    /// A string handed to JSBSim contains a NUL byte.
    #[error("path or name contains NUL: {0:?}")]
    Nul(#[from] NulError),
    /// A path is not valid UTF-8 (JSBSim takes UTF-8 paths).
    #[error("path is not valid UTF-8: {0:?}")]
    NonUtf8Path(PathBuf),
    /// The simulation produced a non-finite state or value.
    #[error("simulation diverged at t={t_s} s: {what}")]
    Diverged {
        /// Simulation time when it was detected.
        t_s: f64,
        /// What was found non-finite.
        what: String,
    },
    /// JSBSim's trim did not converge.
    #[error("JSBSim trim ({mode}) failed with cost {cost:.3e}: {message}")]
    TrimFailed {
        /// The trim mode.
        mode: &'static str,
        /// Sum of squares of the accelerations left on the mode's trimmed
        /// axes, in SI ((m/s^2)^2 and (rad/s^2)^2).
        cost: f64,
        /// JSBSim's message.
        message: String,
    },
    /// `FGLinearization` returned a unit the wrapper cannot convert to SI.
    #[error("linearisation: unit {unit:?} of {name} has no SI conversion")]
    LinearizationUnit {
        /// State, input or output name.
        name: String,
        /// Its JSBSim unit.
        unit: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync + 'static>() {}

    #[test]
    fn error_is_send_sync() {
        assert_send_sync::<FdmError>();
    }
}
