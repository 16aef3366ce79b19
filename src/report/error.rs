//! Errors of the `report` module.

use std::path::PathBuf;

/// Errors of the `report` module. Every variant names the file at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file-system operation failed (`op` says which: create, write, fsync,
    /// rename, read, truncate, ...).
    /// An input larger than its limit (or endless: a device).
    #[error("{} is larger than {max_bytes} bytes: not an input of this program (read no further)", path.display())]
    TooLarge {
        /// The file.
        path: std::path::PathBuf,
        /// The limit.
        max_bytes: u64,
    },
    #[error("cannot {op} {}: {source}", path.display())]
    Io {
        /// What was being done.
        op: &'static str,
        /// The file (or directory) at fault.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// Serialising or parsing CSV failed.
    #[error("CSV error in {}: {source}", path.display())]
    Csv {
        /// The CSV file at fault.
        path: PathBuf,
        /// The csv crate's error (it carries the record/line where known).
        #[source]
        source: csv::Error,
    },
    /// Serialising JSON failed.
    #[error("JSON error in {}: {source}", path.display())]
    Json {
        /// The JSON file at fault.
        path: PathBuf,
        /// The serde_json error.
        #[source]
        source: serde_json::Error,
    },
    /// A plot could not be drawn (empty or all-non-finite data, inconsistent
    /// lengths, or a drawing-backend error).
    #[error("cannot plot {}: {message}", path.display())]
    Plot {
        /// The SVG file that was to be written.
        path: PathBuf,
        /// What was wrong.
        message: String,
    },
    /// Rows appended to a resumed CSV file would not match its header (the
    /// record type changed between the runs).
    #[error("cannot append to {}: its header is [{found}] but the rows have [{expected}]", path.display())]
    HeaderMismatch {
        /// The CSV file.
        path: PathBuf,
        /// Header found in the file.
        found: String,
        /// Header of the rows being appended.
        expected: String,
    },
    /// An existing CSV file could not be resumed: a complete (newline-
    /// terminated, not torn) row is malformed, which is corruption or a file
    /// of another format, not a crash artefact.
    #[error("cannot resume {}: row {row} is malformed: {message}", path.display())]
    Resume {
        /// The CSV file.
        path: PathBuf,
        /// 1-based data row (the header is not counted; 0 is the header).
        row: usize,
        /// What was wrong with it.
        message: String,
    },
}
