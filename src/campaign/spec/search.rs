//! The `[search]` table of a spec as data: the objective, goal, budget and
//! method of a clearance search ([`SearchSpec`], checked against the spec),
//! and the box the spec's dispersions make ([`SearchBox`]: its continuous
//! coordinates and discrete combinations). The search itself (the methods,
//! the batches, the report) is [`crate::campaign::search`].

use serde::{Deserialize, Serialize};

use super::{Axis, CampaignSpec};
use crate::campaign::axes::N_AXES;
use crate::campaign::spec::requirements::{Bound, Requirements};
use crate::design::Scheme;
use crate::flight::PlantKind;

/// The worst case is the least or the greatest value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Goal {
    /// The least value is the worst (a margin, a robustness).
    #[default]
    Min,
    /// The greatest value is the worst (a settling time, an overshoot).
    Max,
}

/// Where CMA-ES starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchStart {
    /// The box's centre.
    #[default]
    Centre,
    /// Every corner of the box first (`2^d` runs, fewer than the
    /// budget), then CMA-ES from the worst corner: the vertex check that
    /// clearance starts from, since a margin's worst case often sits on a
    /// corner (the largest delay, the farthest CG).
    Vertices,
}

impl SearchStart {
    /// The spec's spelling.
    pub fn id(self) -> &'static str {
        match self {
            SearchStart::Centre => "centre",
            SearchStart::Vertices => "vertices",
        }
    }
}

/// How the box is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchMethod {
    /// CMA-ES (the `cmaes` crate) with IPOP restarts ([`crate::campaign::search::cmaes`]).
    #[default]
    Cmaes,
    /// Gaussian-process search with the expected improvement
    /// ([`crate::campaign::search::bayesian`]).
    Bayesian,
    /// Independent uniform draws in the box ([`crate::campaign::search::random`]).
    Random,
    /// Subset simulation: the probability that the objective crosses the
    /// threshold ([`crate::campaign::search::subset`]).
    SubsetSimulation,
}

impl SearchMethod {
    /// The id used in specs and reports.
    pub fn id(self) -> &'static str {
        match self {
            SearchMethod::Cmaes => "cmaes",
            SearchMethod::Bayesian => "bayesian",
            SearchMethod::Random => "random",
            SearchMethod::SubsetSimulation => "subset-simulation",
        }
    }
}

/// The `[search]` table of a spec (see the module docs).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    /// A numeric `runs.csv` column, or `rob_<column>` of a run requirement.
    pub objective: String,
    /// Whether the least or the greatest value is the worst.
    #[serde(default)]
    pub goal: Goal,
    /// Runs each search may fly.
    pub budget_runs: usize,
    /// The method.
    #[serde(default)]
    pub method: SearchMethod,
    /// The search's seed (default: the campaign's).
    #[serde(default)]
    pub seed: Option<u64>,
    /// CMA-ES: where it starts (`centre`, or `vertices`: the box's corners
    /// flown first).
    #[serde(default)]
    pub start: SearchStart,
    /// Subset simulation: the failure threshold on the objective (failure:
    /// below it for `min`, above it for `max`; default 0, the sign of a
    /// robustness).
    #[serde(default)]
    pub threshold: Option<f64>,
    /// Subset simulation: samples per level (a multiple of 10; default 500).
    #[serde(default)]
    pub samples_per_level: Option<usize>,
}

/// Largest `budget_runs` (the campaign's run cap).
pub const MAX_BUDGET_RUNS: usize = super::MAX_RUNS;

/// Default samples per level of subset simulation.
pub const DEFAULT_SAMPLES_PER_LEVEL: usize = 500;

/// What the objective reads from a row.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// A numeric column, as it counts.
    Column(String),
    /// The robustness of the run requirement on `column`.
    Robustness {
        /// The requirement's column.
        column: String,
        /// Its bound.
        bound: Bound,
    },
}

impl Objective {
    /// The objective's name (`nl_dm_s`, `rob_nl_dm_s`).
    pub fn name(&self) -> String {
        match self {
            Objective::Column(c) => c.clone(),
            Objective::Robustness { column, .. } => format!("rob_{column}"),
        }
    }

    /// The objective's value on row `r` (NaN: missing, for a column;
    /// a robustness is `-inf` where its value is missing).
    pub fn value(&self, r: &crate::campaign::run::record::RunRecord) -> f64 {
        let number = |c: &str| r.number(c).map_or(f64::NAN, |v| r.counted(c, v));
        match self {
            Objective::Column(c) => number(c),
            Objective::Robustness { column, bound } => bound.robustness(number(column)),
        }
    }
}

impl SearchSpec {
    /// The search's seed.
    pub fn seed_or(&self, campaign_seed: u64) -> u64 {
        self.seed.unwrap_or(campaign_seed)
    }

    /// Resolves the objective against the `runs.csv` columns and the run
    /// requirements `req`.
    ///
    /// # Errors
    /// `(field, message)` naming `search.objective`.
    pub fn objective(&self, req: &Requirements) -> Result<Objective, (String, String)> {
        let field = || "search.objective".to_string();
        if let Some(column) = self.objective.strip_prefix("rob_") {
            let q = req.runs.iter().find(|q| q.column == column).ok_or_else(|| {
                let have: Vec<String> = req.runs.iter().map(|q| format!("rob_{}", q.column)).collect();
                (
                    field(),
                    format!(
                        "`{}` names the robustness of a run requirement on `{column}`, and there is none ({})",
                        self.objective,
                        if have.is_empty() {
                            "the spec has no run requirement".to_string()
                        } else {
                            format!("robustness objectives: {}", have.join(", "))
                        }
                    ),
                )
            })?;
            return Ok(Objective::Robustness {
                column: column.to_string(),
                bound: q.bound,
            });
        }
        let columns = crate::campaign::run::columns::record_columns();
        match columns.iter().find(|(c, _)| *c == self.objective) {
            Some((_, crate::campaign::run::columns::Cell::Number(_))) => {
                Ok(Objective::Column(self.objective.clone()))
            }
            Some((_, cell)) => Err((
                field(),
                format!(
                    "`{}` is a {} column; the objective needs a numeric one",
                    self.objective,
                    cell.kind()
                ),
            )),
            None => Err((
                field(),
                format!(
                    "unknown objective `{}`: a numeric runs.csv column (nl_dm_s, nl_gm_up_db, ts_s, ...) or rob_<column> of a run requirement",
                    self.objective
                ),
            )),
        }
    }

    /// Checks the table against the spec (its box, its requirements).
    ///
    /// # Errors
    /// `(field, message)`: the dotted field and what is wrong.
    pub fn validate(&self, spec: &CampaignSpec) -> Result<(), (String, String)> {
        self.objective(&spec.requirements)?;
        if self.budget_runs == 0 {
            return Err((
                "search.budget_runs".into(),
                "must be at least 1 (runs each search may fly)".into(),
            ));
        }
        if self.budget_runs > MAX_BUDGET_RUNS {
            return Err((
                "search.budget_runs".into(),
                format!(
                    "{} is above the run cap {MAX_BUDGET_RUNS}",
                    self.budget_runs
                ),
            ));
        }
        let b = SearchBox::of(spec);
        if b.continuous.is_empty() {
            return Err((
                "dispersions".into(),
                "the search box is empty: no dispersion is a range { min, max } with min < max (lists and fixed values are not searched)".into(),
            ));
        }
        if self.start == SearchStart::Vertices && self.method != SearchMethod::Cmaes {
            return Err((
                "search.start".into(),
                format!(
                    "\"vertices\" is for method = \"cmaes\" only (method is {})",
                    self.method.id()
                ),
            ));
        }
        match self.method {
            SearchMethod::Bayesian => {
                let cap = crate::campaign::search::bayesian::MAX_BUDGET_RUNS;
                if self.budget_runs > cap {
                    return Err((
                        "search.budget_runs".into(),
                        format!(
                            "{} is more than a bayesian search takes ({cap}: its Gaussian process holds every run, \
                             a fit costs n^3); use method = \"cmaes\" for a larger budget",
                            self.budget_runs
                        ),
                    ));
                }
                self.refuse_subset_fields()?;
            }
            SearchMethod::SubsetSimulation => {
                let n = self.samples_per_level.unwrap_or(DEFAULT_SAMPLES_PER_LEVEL);
                if n < 20 || !n.is_multiple_of(10) {
                    return Err((
                        "search.samples_per_level".into(),
                        format!("{n} must be a multiple of 10 and at least 20 (one chain per 10 samples)"),
                    ));
                }
                if self.budget_runs < n {
                    return Err((
                        "search.budget_runs".into(),
                        format!("{} is less than one level of subset simulation ({n} samples_per_level)", self.budget_runs),
                    ));
                }
                if let Some(t) = self.threshold.filter(|t| !t.is_finite()) {
                    return Err(("search.threshold".into(), format!("{t} must be finite")));
                }
            }
            SearchMethod::Cmaes | SearchMethod::Random => {
                if self.start == SearchStart::Vertices {
                    let d = b.continuous.len();
                    let corners = 1usize.checked_shl(d as u32).unwrap_or(usize::MAX);
                    if corners >= self.budget_runs {
                        return Err((
                            "search.start".into(),
                            format!(
                                "\"vertices\" flies the box's {corners} corners ({d} searched axes) first: \
                                 that needs a budget_runs of at least {} (the corners and one more), it is {}",
                                corners.saturating_add(1),
                                self.budget_runs
                            ),
                        ));
                    }
                }
                self.refuse_subset_fields()?;
            }
        }
        Ok(())
    }

    /// Refuses the fields of subset simulation under another method.
    fn refuse_subset_fields(&self) -> Result<(), (String, String)> {
        for (f, set) in [
            ("threshold", self.threshold.is_some()),
            ("samples_per_level", self.samples_per_level.is_some()),
        ] {
            if set {
                return Err((
                    format!("search.{f}"),
                    format!(
                        "is for method = \"subset-simulation\" only (method is {})",
                        self.method.id()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Number of searches the spec's discrete axes give.
    pub fn searches(&self, spec: &CampaignSpec) -> usize {
        SearchBox::of(spec).searches().len()
    }
}

/// The box of a spec: its continuous coordinates and its discrete
/// combinations.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchBox {
    /// The value of every axis where it is not searched (fixed axes; the
    /// lower end of a degenerate range), in [`super::Dispersions::axes`]'s order.
    pub base: [f64; N_AXES],
    /// The continuous coordinates: (axis position, name, min, max).
    pub continuous: Vec<(usize, &'static str, f64, f64)>,
    /// The discrete list axes: (axis position, name, values).
    pub discrete: Vec<(usize, &'static str, Vec<f64>)>,
    /// Schemes flown.
    pub schemes: Vec<Scheme>,
    /// Plants flown.
    pub plants: Vec<PlantKind>,
}

/// One search: a discrete combination of the box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Search {
    /// Scheme.
    pub scheme: Scheme,
    /// Plant.
    pub plant: PlantKind,
    /// The discrete list axes' values of this search (name, value).
    pub discrete: Vec<(String, f64)>,
}

impl SearchBox {
    /// The box of `spec`'s dispersions.
    pub fn of(spec: &CampaignSpec) -> Self {
        let mut base = [0.0; N_AXES];
        let mut continuous = Vec::new();
        let mut discrete = Vec::new();
        for (j, (name, axis)) in spec.dispersions.axes().into_iter().enumerate() {
            match axis {
                Axis::Fixed(v) => base[j] = *v,
                Axis::Range { min, max, .. } => {
                    base[j] = *min;
                    if min < max {
                        continuous.push((j, name, *min, *max));
                    }
                }
                Axis::Values(v) => {
                    base[j] = v.first().copied().unwrap_or(0.0);
                    if v.len() > 1 {
                        discrete.push((j, name, v.clone()));
                    }
                }
            }
        }
        Self {
            base,
            continuous,
            discrete,
            schemes: spec.schemes.clone(),
            plants: spec.plants.clone(),
        }
    }

    /// Dimension of the continuous box.
    pub fn dim(&self) -> usize {
        self.continuous.len()
    }

    /// Every search: the discrete list axes slowest (in axis order), then
    /// scheme, then plant (the order of [`crate::campaign::plan::expand`]).
    pub fn searches(&self) -> Vec<Search> {
        let combos: usize = self.discrete.iter().map(|(_, _, v)| v.len()).product();
        let mut out = Vec::new();
        for mut k in 0..combos {
            let mut values = vec![(String::new(), 0.0); self.discrete.len()];
            for (slot, (_, name, v)) in values.iter_mut().zip(&self.discrete).rev() {
                *slot = (name.to_string(), v[k % v.len()]);
                k /= v.len();
            }
            for &scheme in &self.schemes {
                for &plant in &self.plants {
                    out.push(Search {
                        scheme,
                        plant,
                        discrete: values.clone(),
                    });
                }
            }
        }
        out
    }

    /// The axis values of point `u` of the unit cube (one coordinate per
    /// continuous axis, clamped to [0, 1]) in search `s`.
    pub fn values_at(&self, s: &Search, u: &[f64]) -> [f64; N_AXES] {
        let mut v = self.base;
        for ((j, _, lo, hi), x) in self.continuous.iter().zip(u) {
            v[*j] = lo + (hi - lo) * x.clamp(0.0, 1.0);
        }
        for ((j, _, _), (_, x)) in self.discrete.iter().zip(&s.discrete) {
            v[*j] = *x;
        }
        v
    }
}
