//! Monte Carlo robustness campaigns on rayon: the autopilot swept over
//! speed, delay, disturbances and parameter dispersions on the nonlinear
//! aircraft, with its robustness margins *measured* in the loop and set
//! beside the linear design's margins of the same loop.
//!
//! The floors, from the bottom:
//! - [`axes`]: the dispersion axes, defined once (spec, run parameters,
//!   `runs.csv` columns and the summary are generated from the list);
//!   [`files`]: the names of the campaign folder's files and how numbers
//!   are spelt in their JSON; [`error`](CampaignError), [`provenance`]:
//!   the program, JSBSim and aircraft files a campaign's rows come from.
//! - [`run`]: one run: its parameters and seed, its outcome and typed
//!   failure, its CSV row and the row's columns by name, the runs' wall
//!   times.
//! - [`spec`]: the TOML campaign specification and its validation, with
//!   its `[requirements]` ([`spec::requirements`]: per-run bounds on any
//!   numeric column, campaign-level rates, presets such as MIL-F-9490D)
//!   and its `[search]` ([`spec::search`]).
//! - [`plan`]: sampling (grid, random, Latin hypercube) into the runs;
//!   [`probe`]: the margin probes and their detector.
//! - [`results`]: what the runs come to: statistics, the summary and its
//!   plots, the verdict (`verdict.json`, `junit.xml`), exact rarity
//!   bounds, the loop charts.
//! - [`exec`]: the [`RunEvaluator`] interface, rayon execution,
//!   streaming crash-safe CSV, resume, shards, merge; [`lock`]: one writer
//!   per output folder.
//! - [`evaluator`]: the flight evaluator: flights on the linear or JSBSim
//!   plant, nonlinear margins measured by probes, linear margins;
//!   [`search`]: clearance by search: the worst case over the dispersion
//!   box (CMA-ES, random) and rare-event estimates (subset simulation),
//!   flown in batches through the executor; [`convergence`]: the JSBSim
//!   rate's convergence study.
//! - [`lifecycle`]: a campaign opened, checked, run, merged and reported
//!   ([`Campaign`]): the sequence the `campaign` and `merge` commands
//!   share, the vehicle loaded once.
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
pub mod plan;
pub mod probe;
pub mod provenance;
pub mod results;
pub mod run;
pub mod search;
pub mod spec;

pub use error::{CampaignError, EnvironmentFault};
pub use evaluator::FlightEvaluator;
pub use exec::{
    merge_shards, run_campaign, thread_count, ExecOptions, ExecOutcome, Manifest, MergeOutcome,
    RunEvaluator, Shard,
};
pub use lifecycle::{Campaign, CampaignRun, CheckReport, MergeRun, Overrides};
pub use lock::FolderLock;
pub use plan::expand;
pub use provenance::Provenance;
pub use results::loop_charts::LoopCharts;
pub use results::summary::{summarize, write_reports, write_reports_with, Reports, Summary};
pub use results::verdict::{judge, judge_records, JudgedRow, Verdict};
pub use run::{run_seed, Margins, RunOutcome, RunParams, RunRecord};
pub use spec::requirements::{Bound, Requirements};
pub use spec::{CampaignSpec, VehicleSource};

/// The embedded default campaign (`campaigns/default.toml`), used when
/// `imcpitch campaign` is given no file.
pub const DEFAULT_SPEC: &str = include_str!("../../campaigns/default.toml");
