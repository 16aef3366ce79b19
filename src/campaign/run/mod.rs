//! One run, the bottom of the campaign: its parameters ([`RunParams`] and
//! the seeds), its result ([`RunOutcome`], one CSV row [`RunRecord`]), the
//! row's columns by name ([`columns`]) and the runs' wall times
//! ([`times`]). Everything above (the plan, the spec's requirements, the
//! executor, the verdict, the search) imports these; they import nothing of
//! the campaign but the dispersion axes and the folder's file names.

pub mod columns;
pub mod params;
pub mod record;
pub mod times;

pub use params::{run_seed, splitmix64, RunParams};
pub use record::{FailureKind, Margins, MarginsStatus, RunFailure, RunOutcome, RunRecord};
