//! Report writers: atomic CSV/JSON/Markdown files and SVG plots.
//!
//! Reports only *consume* data computed elsewhere (the freqplot.py /
//! plotting.jl split): nothing in here computes a control quantity.
//!
//! # API
//!
//! Files (all atomic: temp file in the same directory, fsync, rename; parent
//! directories created; errors name the path):
//! - [`write_atomic`]`(path, &[u8])`
//! - [`write_json_atomic`]`(path, &impl Serialize)` (pretty, final newline)
//! - [`write_csv_atomic`]`(path, &[impl Serialize])` (header from serde)
//! - [`CsvAppender`]: `create(path)`, `open_resume::<T>(path) -> (appender,
//!   Vec<T>)` (drops a torn last row), `append(&row)` (flushed), `sync()`,
//!   `rows()`.
//!
//! Every fallible function returns [`ReportError`].

mod atomic;
mod error;

pub use atomic::{write_atomic, write_csv_atomic, write_json_atomic, CsvAppender};
pub use error::ReportError;
