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
    /// The rayon thread pool could not be built.
    #[error("cannot build a thread pool of {threads} threads: {message}")]
    ThreadPool {
        /// Requested threads.
        threads: usize,
        /// The rayon error.
        message: String,
    },
    /// Setting up the evaluator failed (design, trim, aircraft files).
    #[error("campaign set-up: {0}")]
    Setup(String),
    /// A report writer failed.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
}
