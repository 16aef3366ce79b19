//! Clearance by search: the worst case over the dispersion box, and the
//! probability of a failure, found by flying batches of runs chosen from
//! the results so far.
//!
//! A `[search]` table turns a campaign from sampling into searching:
//!
//! ```toml
//! [search]
//! objective = "nl_dm_s"        # a numeric runs.csv column, or rob_<requirement>
//! goal = "min"                 # min | max: the worst case is the least (most) value
//! budget_runs = 60             # runs per search
//! method = "cmaes"             # cmaes (default) | bayesian | random | subset-simulation
//! seed = 7                     # default: the campaign's seed
//! # subset-simulation only: P(objective below threshold) (above, for max)
//! # threshold = 0.0
//! # samples_per_level = 500
//! ```
//!
//! - **The box** is the spec's dispersions: every range `{ min, max }`
//!   with `min < max` is a continuous coordinate of the search (`points`,
//!   if given for a grid, is ignored: the same file without `[search]`
//!   flies the grid). Fixed axes stay fixed. Lists `{ values = [..] }`, the
//!   schemes and the plants are discrete: each combination gets a search of
//!   its own ([`Search`]), flown side by side in the same batches.
//! - **The objective** is a numeric `runs.csv` column as it counts
//!   ([`super::run::record::counted`]), or `rob_<column>`, the robustness of the
//!   run requirement on `<column>` ([`super::spec::requirements::Bound::robustness`]:
//!   negative when violated). A missing value (NaN: failed flight, margin
//!   not measured) counts as the worst value (`-inf` for `min`, `inf` for
//!   `max`), as the verdict counts it a violation; the report keeps the
//!   worst *measured* run apart.
//! - **Batches**: each round asks every search for its next points (the
//!   unit cube `[0, 1]^d` mapped onto the box), gives each point the next
//!   run index and the seed [`super::run::run_seed`] of it, and flies the
//!   batch through the campaign executor ([`super::exec::run_plan`]), so
//!   every evaluated run is a row of `runs.csv`, on the executor's threads,
//!   with its crash-safe streaming and `--resume`. A batch depends only on
//!   the values of the batches before it, so a search is deterministic
//!   across thread counts and interruptions (a resumed search asks the same
//!   points again; the executor flies only those not yet recorded).
//! - **Methods** ([`SearchMethod`]), one file each: [`cmaes`] (CMA-ES with IPOP
//!   restarts on the `cmaes` crate), [`bayesian`] (a Gaussian-process
//!   model of the cost on the `friedrich` crate, expected improvement, in
//!   batches), [`random`] (uniform sampling, the
//!   baseline), [`subset`] (subset simulation: the probability of crossing
//!   the threshold, down to 1e-5, with its confidence interval).
//!
//! The search writes `search.json` ([`SearchReport`]): per search, the
//! worst parameters, value and run index, the runs used, the convergence
//! history (best value after each run); and for subset simulation the
//! failure probability with its interval.
//!
//! ## References
//! - C. Fielding, A. Varga, S. Bennani, M. Selier (eds.), *Advanced
//!   Techniques for Clearance of Flight Control Laws*, LNCIS 283, Springer
//!   2002 (GARTEUR AG11: clearance as optimisation-based worst-case search).
//! - A. Varga, A. Hansson, G. Puyou (eds.), *Optimization Based Clearance
//!   of Flight Control Laws*, LNCIS 416, Springer 2012 (COFCLUO).
//! - N. Hansen, "The CMA evolution strategy: a tutorial", arXiv:1604.00772
//!   (2016); A. Auger, N. Hansen, "A restart CMA evolution strategy with
//!   increasing population size", CEC 2005 (IPOP).
//! - S.-K. Au, J. L. Beck, "Estimation of small failure probabilities in
//!   high dimensions by subset simulation", *Probabilistic Engineering
//!   Mechanics* 16(4), 2001.
//! - Y. Annpureddy, C. Liu, G. Fainekos, S. Sankaranarayanan, "S-TaLiRo: a
//!   tool for temporal logic falsification for hybrid systems", TACAS 2011
//!   (robustness-guided falsification).

pub mod bayesian;
pub mod cmaes;
pub mod random;
mod run;
pub mod subset;

use serde::Serialize;

use super::files::Num;
use super::run::splitmix64;
use crate::design::Scheme;
use crate::flight::PlantKind;

pub use super::spec::search::{
    Goal, Objective, Search, SearchBox, SearchMethod, SearchSpec, SearchStart,
    DEFAULT_SAMPLES_PER_LEVEL, MAX_BUDGET_RUNS,
};

pub use run::{
    draw_worst_case, run_search, write_search_reports, SearchOutcome, CONVERGENCE_SVG, SEARCH_JSON,
};

/// A search method's interface: it proposes points of the unit cube in
/// batches and is told their costs (the value to minimise: the objective
/// for `min`, its negative for `max`; missing values `-inf`, the worst).
/// Implementations are deterministic functions of their seed and of what
/// they were told.
pub trait Proposer {
    /// The next batch (at most `remaining` points); empty when the method
    /// has nothing more to ask.
    fn ask(&mut self, remaining: usize) -> Vec<Vec<f64>>;

    /// The costs of the last batch, in its order.
    fn tell(&mut self, costs: &[f64]);

    /// The method's own result beyond the worst run (subset simulation's
    /// probability), for `search.json`.
    fn result(&self) -> Option<subset::SubsetResult> {
        None
    }
}

/// The proposer of `method` for a box of dimension `dim`, search number
/// `k` (its seed: the search seed mixed with `k`).
pub fn proposer(spec: &SearchSpec, dim: usize, seed: u64, k: usize) -> Box<dyn Proposer> {
    let seed = splitmix64(seed ^ splitmix64(k as u64 ^ 0x243F_6A88_85A3_08D3));
    match spec.method {
        SearchMethod::Cmaes if spec.start == SearchStart::Vertices => {
            Box::new(cmaes::VerticesThenCmaEs::new(dim, seed))
        }
        SearchMethod::Cmaes => Box::new(cmaes::CmaEs::new(dim, seed)),
        SearchMethod::Bayesian => Box::new(bayesian::Bayesian::new(dim, seed)),
        SearchMethod::Random => Box::new(random::RandomSearch::new(dim, seed)),
        SearchMethod::SubsetSimulation => {
            let threshold = spec.threshold.unwrap_or(0.0);
            let cost_threshold = match spec.goal {
                Goal::Min => threshold,
                Goal::Max => -threshold,
            };
            let sign = match spec.goal {
                Goal::Min => 1.0,
                Goal::Max => -1.0,
            };
            Box::new(
                subset::SubsetSimulation::new(
                    dim,
                    seed,
                    spec.samples_per_level.unwrap_or(DEFAULT_SAMPLES_PER_LEVEL),
                    cost_threshold,
                )
                .with_sign(sign),
            )
        }
    }
}

/// The cost of objective value `v` under `goal` (minimised; NaN, a
/// missing value, is `-inf`: the worst).
pub fn cost(v: f64, goal: Goal) -> f64 {
    if v.is_nan() {
        return f64::NEG_INFINITY;
    }
    match goal {
        Goal::Min => v,
        Goal::Max => -v,
    }
}

/// One evaluated run of a search, in `search.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryPoint {
    /// Runs of this search so far (1-based).
    pub run: usize,
    /// The run's index in `runs.csv`.
    pub index: u64,
    /// Its objective value (NaN: missing).
    pub value: Num,
    /// The worst value so far (missing values count as the worst).
    pub worst: Num,
}

/// The worst run of a search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstCase {
    /// Run index in `runs.csv`.
    pub index: u64,
    /// The objective's value (NaN: missing).
    pub value: Num,
    /// Runs of the search flown when it was found (1-based).
    pub found_at_run: usize,
    /// The run's swept parameters (the continuous box and the discrete
    /// axes).
    pub parameters: std::collections::BTreeMap<String, Num>,
}

/// One search's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchResult {
    /// Scheme.
    pub scheme: Scheme,
    /// Plant.
    pub plant: PlantKind,
    /// The discrete axes' values of this search.
    pub discrete: std::collections::BTreeMap<String, Num>,
    /// Runs flown.
    pub runs_used: usize,
    /// The worst run (missing values counted the worst).
    pub worst: Option<WorstCase>,
    /// The worst run with a measured value.
    pub worst_measured: Option<WorstCase>,
    /// Subset simulation's estimate (its method only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub probability: Option<subset::SubsetResult>,
    /// The convergence history: every run in the order flown.
    pub history: Vec<HistoryPoint>,
}

/// `search.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchReport {
    /// Campaign name.
    pub campaign: String,
    /// The method.
    pub method: SearchMethod,
    /// Where CMA-ES started (`centre`, or `vertices`: the corners first).
    pub start: SearchStart,
    /// The objective's name.
    pub objective: String,
    /// Min or max.
    pub goal: Goal,
    /// Runs each search may fly.
    pub budget_runs: usize,
    /// The search seed.
    pub seed: u64,
    /// The continuous box: axis name -> [min, max].
    pub r#box: std::collections::BTreeMap<String, [f64; 2]>,
    /// Runs flown in all.
    pub runs_used: usize,
    /// The worst case over every search (`search` is its position in
    /// `searches`).
    pub worst: Option<OverallWorst>,
    /// Every search.
    pub searches: Vec<SearchResult>,
}

/// The worst case over every search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OverallWorst {
    /// Position of its search in `searches`.
    pub search: usize,
    /// Scheme.
    pub scheme: Scheme,
    /// Plant.
    pub plant: PlantKind,
    /// The run.
    #[serde(flatten)]
    pub case: WorstCase,
}
