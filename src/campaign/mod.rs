//! Monte Carlo robustness campaigns on rayon: the autopilot swept over
//! speed, delay, disturbances and parameter dispersions on the nonlinear
//! aircraft, with its robustness margins *measured* in the loop and set
//! beside the linear design's margins of the same loop.
//!
//! - [`lifecycle`]: a campaign opened, checked, run, merged and reported
//!   ([`Campaign`]): the sequence the `campaign` and `merge` commands
//!   share, the vehicle loaded once.
//! - [`spec`]: the TOML campaign specification and its validation;
//!   [`axes`]: the dispersion axes, defined once (spec, run parameters,
//!   `runs.csv` columns and the summary are generated from the list).
//! - [`run`]: one run at the bottom: its parameters and seed, its outcome,
//!   its CSV row and the row's columns by name, the runs' wall times.
//! - [`plan`]: sampling (grid, random, Latin hypercube) into the runs.
//! - [`evaluator`]: the real evaluator: flights on the linear or JSBSim
//!   plant, nonlinear margins by bisection and sine injection, linear margins.
//! - [`requirements`]: the `[requirements]` table (per-run bounds on any
//!   numeric column, campaign-level rates, presets such as MIL-F-9490D).
//! - [`verdict`]: pass/fail per run and requirement, `verdict.json`,
//!   `junit.xml` and the verdict table of `summary.md`.
//! - [`files`]: the names of the campaign folder's files and how numbers
//!   are spelt in their JSON, below everything that writes them.
//! - [`exec`]: the [`RunEvaluator`] interface, rayon execution,
//!   streaming crash-safe CSV, resume, shards, merge; [`lock`]: one writer per output folder; [`provenance`]: the
//!   program, JSBSim and aircraft files a campaign's rows come from.
//! - [`stats`]: order statistics of a column (percentiles, counts).
//! - [`summary`]: percentiles, failure rate, worst runs, margin deltas, and
//!   the plots.
//! - [`plots`]: heat maps over speed x delay, histograms, margin scatter.
//! - [`search`]: clearance by search: the worst case over the dispersion
//!   box (CMA-ES, random) and rare-event estimates (subset simulation),
//!   flown in batches through the executor; [`rarity`]: exact
//!   (Clopper-Pearson) bounds on a failure probability from the counts.
//!
//! ## References
//! - M. D. McKay, R. J. Beckman, W. J. Conover, "A comparison of three
//!   methods for selecting values of input variables in the analysis of
//!   output from a computer code", *Technometrics* 21(2), 1979 (Latin
//!   hypercube).
//! - G. L. Steele, D. Lea, C. H. Flood, "Fast splittable pseudorandom number
//!   generators", OOPSLA 2014 (SplitMix64).
//! - MIL-F-9490D, "Flight Control Systems - Design, Installation and Test
//!   of Piloted Aircraft, General Specification for", US Air Force, 1975,
//!   sec. 3.1.3.6 (6 dB / 45 deg stability margins; the `mil-f-9490d`
//!   requirement preset). MIL-HDBK-1797, "Flying Qualities of Piloted
//!   Aircraft" (the same margins as guidance).

pub mod axes;
pub mod convergence;
mod error;
pub mod evaluator;
pub mod exec;
pub mod files;
pub mod lifecycle;
pub mod lock;
pub mod loop_charts;
pub mod plan;
pub mod plots;
pub mod probe;
pub mod provenance;
pub mod rarity;
pub mod requirements;
pub mod run;
pub mod search;
pub mod spec;
pub mod stats;
pub mod summary;
pub mod verdict;

pub use error::{CampaignError, EnvironmentFault};
pub use evaluator::FlightEvaluator;
pub use exec::{
    merge_shards, run_campaign, thread_count, ExecOptions, ExecOutcome, Manifest, MergeOutcome,
    RunEvaluator, Shard,
};
pub use lifecycle::{Campaign, CampaignRun, CheckReport, MergeRun, Overrides};
pub use lock::FolderLock;
pub use loop_charts::LoopCharts;
pub use plan::expand;
pub use provenance::Provenance;
pub use requirements::{Bound, Requirements};
pub use run::{run_seed, Margins, RunOutcome, RunParams, RunRecord};
pub use spec::{CampaignSpec, VehicleSource};
pub use summary::{summarize, write_reports, write_reports_with, Reports, Summary};
pub use verdict::{judge, judge_records, JudgedRow, Verdict};

/// The embedded default campaign (`campaigns/default.toml`), used when
/// `imcpitch campaign` is given no file.
pub const DEFAULT_SPEC: &str = include_str!("../../campaigns/default.toml");
