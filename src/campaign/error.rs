//! Errors of the `campaign` module.

use std::path::PathBuf;

/// Errors of the `campaign` module. Spec errors name the file and the field.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CampaignError {
    /// The spec file could not be parsed as TOML or has an unknown field
    /// (the TOML error shows the line, the column and the field).
    #[error("invalid campaign spec {file}: {message}")]
    Parse {
        /// The spec file (or `<embedded default>`).
        file: String,
        /// The TOML/serde message (names the unknown or mistyped field).
        message: String,
    },
    /// The spec file cannot be read (missing, too large, not UTF-8).
    #[error("campaign spec {file}: {message}")]
    SpecFile {
        /// The spec file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A requirements file (`--require FILE`) could not be parsed or names an
    /// unknown column (the message names the field).
    #[error("invalid requirements file {file}: {message}")]
    Requirements {
        /// The requirements file.
        file: String,
        /// The TOML/serde message, naming the field at fault.
        message: String,
    },
    /// A field of the spec has an invalid value.
    #[error("invalid campaign spec {file}: field `{field}`: {message}")]
    Spec {
        /// The spec file (or `<embedded default>`).
        file: String,
        /// Dotted path of the field at fault, e.g. `dispersions.speed_m_s.points`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// The evaluator cannot apply a requested feature (a dispersion the
    /// aircraft or flight layer does not support yet): rejected, not ignored.
    #[error("invalid campaign spec {file}: field `{field}`: not supported by the {evaluator} evaluator: {message}")]
    Unsupported {
        /// The spec file.
        file: String,
        /// Dotted path of the field.
        field: String,
        /// Which evaluator refused it.
        evaluator: &'static str,
        /// Why.
        message: String,
    },
    /// A `--shard k/N` argument is malformed.
    #[error("invalid shard `{0}`: expected k/N with 0 <= k < N (0-based, e.g. 0/4)")]
    Shard(String),
    /// The output folder holds results of a different campaign (resume/merge).
    #[error("{}: {message}", path.display())]
    Mismatch {
        /// The manifest or CSV at fault.
        path: PathBuf,
        /// What differs.
        message: String,
    },
    /// Merging shards found missing or duplicated runs.
    #[error("merge: {0}")]
    Merge(String),
    /// The campaign was stopped by its `abort_after` hook (testing the resume
    /// path): the partial CSV holds the runs done so far.
    #[error("campaign aborted after {done} new runs (abort hook); resume with --resume")]
    Aborted {
        /// Runs written in this session before the abort.
        done: usize,
    },
    /// Another process holds the output folder's lock.
    #[error("{}: the output folder is in use by {holder}; refusing a second writer (wait for it, or stop it first)", path.display())]
    Locked {
        /// The lock file.
        path: PathBuf,
        /// Who holds it.
        holder: String,
    },
    /// The output folder's lock file cannot be created or locked.
    #[error("{}: {message}", path.display())]
    Lock {
        /// The lock file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// A fault of the environment (missing or unreadable aircraft files, an
    /// unwritable cache, permissions, a full disk): the campaign stopped
    /// with the affected runs left undone, to be flown by `--resume` once
    /// the fault is fixed. Never recorded as a failed flight.
    #[error("{}", environment_message(*run, fault))]
    Environment {
        /// The run that met it (`None`: before any run, e.g. while hashing
        /// the aircraft files).
        run: Option<u64>,
        /// The fault.
        fault: EnvironmentFault,
    },
    /// `--threads` is zero or beyond [`super::exec::MAX_THREADS_PER_CORE`]
    /// per core.
    #[error("--threads {requested}: {message}")]
    Threads {
        /// Requested threads.
        requested: usize,
        /// Why it is refused.
        message: String,
    },
    /// The rayon thread pool could not be built.
    #[error("cannot build a thread pool of {threads} threads: {message}")]
    ThreadPool {
        /// Requested threads.
        threads: usize,
        /// The rayon error.
        message: String,
    },
    /// The spec's vehicle cannot be read or is refused (the vehicle's
    /// error names its file and field).
    #[error("campaign spec {file}: {source}")]
    Vehicle {
        /// The spec file.
        file: String,
        /// Why.
        #[source]
        source: Box<crate::vehicle::VehicleError>,
    },
    /// The command line's options do not fit the spec (a shard of a
    /// search).
    #[error("{file}: {message}")]
    Options {
        /// The spec file.
        file: String,
        /// Why.
        message: String,
    },
    /// Setting up the evaluator failed (design, trim, aircraft files).
    #[error("campaign set-up: {0}")]
    Setup(String),
    /// A report writer failed.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
}

/// A fault of the environment met by an evaluator (see
/// [`CampaignError::Environment`]), as opposed to a failure of the flight,
/// which is a row with `status = failed`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct EnvironmentFault {
    /// What failed, naming the file or directory.
    pub message: String,
}

impl EnvironmentFault {
    /// A fault with its message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

fn environment_message(run: Option<u64>, fault: &EnvironmentFault) -> String {
    let at = run.map_or_else(
        || "before the first run".to_string(),
        |i| format!("in run {i}"),
    );
    format!(
        "environment fault {at}: {fault}; the campaign stopped and the runs not yet recorded are left undone (not failed): fix the fault and continue with --resume"
    )
}
