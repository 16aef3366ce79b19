//! A campaign's life in one place, the library's and not the command
//! line's: [`Campaign::open`] reads the spec (or the embedded default),
//! applies what the command line overrides, loads the vehicle **once** and
//! checks everything that can be checked without flying;
//! [`Campaign::check`] says what would run (writing nothing);
//! [`Campaign::run`] flies the plan (or the `[search]`) into a folder and
//! writes the reports; [`Campaign::merge`] joins the folders of a sharded
//! campaign and reports over all of them; [`Campaign::report`] is the one
//! writer of the reports both call. `imcpitch campaign` and `imcpitch
//! merge` only parse their options, print and map the outcome to an exit
//! status.
//!
//! The order of `open` is the order in which a user's mistakes are named:
//! the spec file, the spec's fields, the requirements file, the shard, the
//! vehicle (whose nominal speed and delay fill the axes the spec leaves to
//! their default, [`CampaignSpec::load_vehicle`]), then what the flight
//! evaluator cannot honour ([`CampaignSpec::check_plant_support`]). Nothing is
//! built or written before all of it holds.

use std::path::{Path, PathBuf};

use super::evaluator::FlightEvaluator;
use super::exec::{merge_shards, run_campaign, ExecOptions, ExecOutcome, Manifest, Shard};
use super::files::SPEC_COPY;
use super::results::loop_charts::LoopCharts;
use super::results::summary::{write_reports_with, Reports, SearchSection, SearchSummary};
use super::search::{self, SearchBox, SearchReport};
use super::spec::requirements::{keep_requirements_copy, shard_requirements, Requirements};
use super::spec::{read_spec_file, CampaignSpec};
use super::{CampaignError, RunEvaluator, RunRecord, DEFAULT_SPEC};
use crate::profile::SessionTime;
use crate::vehicle::Vehicle;

/// A requirements file as given (`--require FILE`, or the copy a shard
/// kept): its text, kept beside the results, and its requirements.
pub type RequirementsFile = (String, Requirements);

/// What the command line changes in a spec before it is checked.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// Skip the nonlinear margins (`[margins] enabled = false`).
    pub no_margins: bool,
    /// Requirements replacing the spec's own.
    pub require: Option<RequirementsFile>,
    /// Fly only this shard of the plan.
    pub shard: Option<Shard>,
}

/// An opened campaign: the spec as it will run (the overrides applied, the
/// vehicle's nominal values in its default axes), its text and file, the
/// vehicle loaded once.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The spec as it runs.
    pub spec: CampaignSpec,
    /// The spec's text as read (copied into the output folder).
    pub text: String,
    /// The spec's file as named in messages (or the embedded default's
    /// label).
    pub file: String,
    /// The vehicle the spec flies.
    pub vehicle: Vehicle,
    require: Option<RequirementsFile>,
    shard: Option<Shard>,
}

/// What [`Campaign::check`] found: the size of the plan, and whether the
/// vehicle's matched aircraft is still to be built.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// The spec's file.
    pub file: String,
    /// Runs of the plan (a search: at most this many).
    pub runs: usize,
    /// Numeric samples of the dispersions.
    pub numeric_samples: usize,
    /// Schemes flown.
    pub schemes: usize,
    /// Plants flown.
    pub plants: usize,
    /// Run requirements.
    pub run_requirements: usize,
    /// Campaign requirements.
    pub campaign_requirements: usize,
    /// The evaluator (`None` while the aircraft is not built).
    pub evaluator: Option<&'static str>,
    /// A search: its method, objective, continuous dimension, searches and
    /// budget per search.
    pub search: Option<(String, String, usize, usize, usize)>,
    /// The vehicle whose matched aircraft is not in the cache yet, and the
    /// cache.
    pub aircraft_to_build: Option<(String, PathBuf)>,
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let requirements = format!(
            "{} run and {} campaign requirements",
            self.run_requirements, self.campaign_requirements
        );
        let samples = format!(
            "{} runs ({} numeric samples x {} schemes x {} plants)",
            self.runs, self.numeric_samples, self.schemes, self.plants
        );
        match (&self.aircraft_to_build, &self.search, self.evaluator) {
            (Some((vehicle, cache)), _, _) => write!(
                f,
                "{}: valid; {samples}; {requirements}; vehicle {vehicle}'s matched aircraft is not in the cache ({}) yet: the campaign's first run builds it (a minute or two)",
                self.file,
                cache.display()
            ),
            (None, Some((method, objective, dim, searches, budget)), evaluator) => write!(
                f,
                "{}: valid; a {method} search of {objective} over {dim} continuous dispersions, {searches} searches of at most {budget} runs each (at most {} runs), evaluator {}; {requirements}",
                self.file,
                self.runs,
                evaluator.unwrap_or("flight")
            ),
            (None, None, evaluator) => write!(
                f,
                "{}: valid; {samples}, evaluator {}; {requirements}",
                self.file,
                evaluator.unwrap_or("flight")
            ),
        }
    }
}

/// What [`Campaign::run`] did.
#[derive(Debug)]
pub struct CampaignRun {
    /// The executor's outcome: every row of the folder, the rows computed
    /// in this session, the times, the folder's lock (released when this
    /// is dropped).
    pub exec: ExecOutcome,
    /// Runs flown in this session.
    pub computed: usize,
    /// Wall time of this session's runs (s).
    pub wall_s: f64,
    /// The session's one-line timing (also in `summary.md`).
    pub timing: String,
    /// The reports written.
    pub reports: Reports,
    /// A search's report (`search.json`).
    pub search: Option<SearchReport>,
}

/// What [`Campaign::merge`] did.
#[derive(Debug)]
pub struct MergeRun {
    /// Shard folders merged.
    pub shards: usize,
    /// Every run of the campaign, ordered by index.
    pub records: Vec<RunRecord>,
    /// The reports written.
    pub reports: Reports,
}

impl Campaign {
    /// Opens the spec at `path` (`None`: the embedded default campaign)
    /// with the command line's `overrides`.
    ///
    /// # Errors
    /// [`CampaignError`] naming the spec file and field, the requirements
    /// file, the shard or the vehicle at fault.
    pub fn open(path: Option<&Path>, overrides: Overrides) -> Result<Self, CampaignError> {
        let (text, file) = match path {
            Some(p) => (read_spec_file(p)?, p.display().to_string()),
            None => (
                DEFAULT_SPEC.to_string(),
                "<embedded campaigns/default.toml>".to_string(),
            ),
        };
        Self::from_text(text, file, overrides)
    }

    /// Opens a spec given as text, `file` naming it in messages and
    /// anchoring its relative paths (the vehicle file, the aircraft
    /// folder).
    ///
    /// # Errors
    /// As [`Campaign::open`].
    pub fn from_text(
        text: String,
        file: String,
        overrides: Overrides,
    ) -> Result<Self, CampaignError> {
        let mut spec = CampaignSpec::from_toml(&text, &file)?;
        if overrides.no_margins {
            spec.margins.enabled = false;
        }
        if let Some((_, r)) = &overrides.require {
            spec.requirements = r.clone();
            // A search's objective may name a requirement's robustness.
            if let Some(search) = &spec.search {
                search
                    .validate(&spec)
                    .map_err(|(field, message)| CampaignError::Spec {
                        file: file.clone(),
                        field,
                        message,
                    })?;
            }
        }
        if overrides.shard.is_some() && spec.search.is_some() {
            return Err(CampaignError::Options {
                file,
                message: "--shard cannot split a [search]: each batch is chosen from the results of the batches before it; run it whole (its batches use every thread)".into(),
            });
        }
        let vehicle = spec.load_vehicle(&file)?;
        spec.check_plant_support(&file)?;
        Ok(Self {
            spec,
            text,
            file,
            vehicle,
            require: overrides.require,
            shard: overrides.shard,
        })
    }

    /// The cache folder where the vehicle's matched aircraft is still to
    /// be built (`None`: it is there, or no plant flies it, or the spec
    /// names its own `aircraft` folder).
    ///
    /// # Errors
    /// [`CampaignError::Vehicle`] when the cache cannot be located or read.
    pub fn aircraft_to_build(&self) -> Result<Option<PathBuf>, CampaignError> {
        if !self.spec.plants.iter().any(|p| p.is_matched_wing()) || self.spec.aircraft.is_some() {
            return Ok(None);
        }
        let wrap = |source| CampaignError::Vehicle {
            file: self.file.clone(),
            source: Box::new(source),
        };
        let cache = crate::aircraft::store::cache_dir();
        let cache_path = cache.as_deref().unwrap_or(Path::new(""));
        if crate::vehicle::aircraft_is_ready_in(&self.vehicle, cache_path).map_err(wrap)? {
            return Ok(None);
        }
        let cache = cache.map_err(|e| CampaignError::Setup(e.to_string()))?;
        Ok(Some(cache))
    }

    /// The flight evaluator of this campaign on its vehicle: the designs,
    /// and the matched aircraft (built into the cache on first use, a
    /// minute or two) where a plant flies it.
    ///
    /// # Errors
    /// [`CampaignError::Vehicle`] when the aircraft cannot be found or
    /// built, [`CampaignError::Setup`] when a design fails.
    pub fn evaluator(&self) -> Result<FlightEvaluator, CampaignError> {
        FlightEvaluator::for_vehicle(&self.spec, &self.file, self.vehicle.clone())
    }

    /// What would run, with nothing built or written: the evaluator is
    /// set up (its designs) only where the aircraft is ready.
    ///
    /// # Errors
    /// As [`Campaign::aircraft_to_build`] and [`Campaign::evaluator`].
    pub fn check(&self) -> Result<CheckReport, CampaignError> {
        let spec = &self.spec;
        let aircraft_to_build = self
            .aircraft_to_build()?
            .map(|cache| (self.vehicle.name().to_string(), cache));
        let evaluator = match aircraft_to_build {
            Some(_) => None,
            None => Some(self.evaluator()?.name()),
        };
        Ok(CheckReport {
            file: self.file.clone(),
            runs: spec.total_runs(),
            numeric_samples: spec.numeric_samples(),
            schemes: spec.schemes.len(),
            plants: spec.plants.len(),
            run_requirements: spec.requirements.runs.len(),
            campaign_requirements: spec.requirements.campaign.len(),
            evaluator,
            search: spec.search.as_ref().map(|s| {
                (
                    s.method.id().to_string(),
                    s.objective.clone(),
                    SearchBox::of(spec).dim(),
                    s.searches(spec),
                    s.budget_runs,
                )
            }),
            aircraft_to_build,
        })
    }

    /// The output folder when none is given: `results/campaign-<name>`,
    /// plus `shard-<k>-of-<N>` for a shard.
    pub fn default_out(&self) -> PathBuf {
        let base = PathBuf::from("results").join(format!("campaign-{}", self.spec.name));
        match self.shard {
            Some(s) => base.join(format!("shard-{}-of-{}", s.k, s.n)),
            None => base,
        }
    }

    /// Flies the campaign with `evaluator` into `out` (the plan, or the
    /// `[search]`'s batches), then writes the reports and keeps the
    /// requirements file beside them. `opts.shard` is the campaign's.
    ///
    /// # Errors
    /// [`CampaignError`] from the executor (the folder, the lock, an
    /// environment fault) or a report writer.
    pub fn run(
        &self,
        evaluator: &FlightEvaluator,
        out: &Path,
        opts: &ExecOptions,
    ) -> Result<CampaignRun, CampaignError> {
        let opts = ExecOptions {
            shard: self.shard,
            ..opts.clone()
        };
        if self.spec.search.is_some() {
            return self.run_search(evaluator, out, &opts);
        }
        let exec = run_campaign(&self.spec, &self.text, &self.file, evaluator, out, &opts)?;
        let steps: u64 = exec.records.iter().map(|r| r.plant_steps).sum();
        let timing = format!(
            "This session: {} in {:.1} s on {} ({:.2} runs/s){}.",
            crate::report::count(exec.computed, "run"),
            exec.wall_s,
            crate::report::count(exec.threads, "thread"),
            exec.computed as f64 / exec.wall_s.max(1e-9),
            if exec.computed == exec.records.len() {
                format!(
                    ", {:.3e} plant steps/s",
                    steps as f64 / exec.wall_s.max(1e-9)
                )
            } else {
                format!(" ({} resumed)", exec.records.len() - exec.computed)
            }
        );
        let session = SessionTime::new(
            exec.computed,
            exec.threads,
            exec.wall_s,
            exec.cpu_s,
            exec.phases,
        );
        let reports = self.report(
            out,
            evaluator.name(),
            &exec.records,
            &timing,
            Some(evaluator),
            Some(session),
            None,
        )?;
        Ok(CampaignRun {
            computed: exec.computed,
            wall_s: exec.wall_s,
            exec,
            timing,
            reports,
            search: None,
        })
    }

    /// The `[search]`: its batches, `search.json`, the convergence plot,
    /// the worst case re-flown with its trace and loop charts, then the
    /// reports with the search's section.
    fn run_search(
        &self,
        evaluator: &FlightEvaluator,
        out: &Path,
        opts: &ExecOptions,
    ) -> Result<CampaignRun, CampaignError> {
        let spec = &self.spec;
        let result = search::run_search(spec, &self.text, &self.file, evaluator, out, opts)?;
        let report = result.report;
        let (mut markdown, mut plots) = search::write_search_reports(out, &report)?;
        let (worst_files, notes) =
            search::draw_worst_case(out, spec, evaluator, &report, &result.exec.records);
        plots.extend(worst_files.into_iter().filter(|f| f.ends_with(".svg")));
        if !notes.is_empty() {
            markdown.push_str(&format!("Worst case left out: {}.\n", notes.join("; ")));
        }
        let section = SearchSection {
            summary: SearchSummary {
                method: report.method,
                objective: report.objective.clone(),
                goal: report.goal,
                runs_used: report.runs_used,
                worst: report.worst.clone(),
                convergence_plot: plots
                    .iter()
                    .find(|p| *p == search::CONVERGENCE_SVG)
                    .cloned(),
                probabilities: report
                    .searches
                    .iter()
                    .filter_map(|s| s.probability.clone())
                    .collect(),
            },
            markdown,
            plots,
        };
        let timing = format!(
            "This session: {} in {:.1} s ({} recorded before).",
            crate::report::count(result.computed, "run"),
            result.wall_s,
            result.exec.records.len() - result.computed
        );
        let reports = self.report(
            out,
            evaluator.name(),
            &result.exec.records,
            &timing,
            Some(evaluator),
            None,
            Some(&section),
        )?;
        Ok(CampaignRun {
            exec: result.exec,
            computed: result.computed,
            wall_s: result.wall_s,
            timing,
            reports,
            search: Some(report),
        })
    }

    /// Writes the reports of `records` into `out` (the summary, the plots,
    /// the verdict against this campaign's requirements, `report.html`)
    /// and keeps the requirements file that replaced the spec's beside
    /// them (or removes an old one).
    ///
    /// # Errors
    /// A report writer's error naming the file.
    #[allow(clippy::too_many_arguments)]
    pub fn report(
        &self,
        out: &Path,
        evaluator: &str,
        records: &[RunRecord],
        timing: &str,
        charts: Option<&dyn LoopCharts>,
        session: Option<SessionTime>,
        search: Option<&SearchSection>,
    ) -> Result<Reports, CampaignError> {
        let reports = write_reports_with(
            out,
            &self.spec,
            evaluator,
            records,
            Some(timing),
            charts,
            session,
            search,
        )?;
        keep_requirements_copy(out, self.require.as_ref().map(|(t, _)| t.as_str()))?;
        Ok(reports)
    }

    /// Merges the shard folders `shards` of one campaign into `out` and
    /// reports over all runs. The requirements: `require`, else the file
    /// the shards were run with (their copy), else the spec's. The spec is
    /// the shards' copy, its relative paths read from the spec file they
    /// recorded; where the shards flew the flight evaluator, the vehicle
    /// and aircraft must be the ones they flew (their provenance), and the
    /// loop charts are drawn as a campaign in one piece draws them.
    ///
    /// # Errors
    /// [`CampaignError`] naming the shard folder, file or difference at
    /// fault; nothing is written before the inputs are resolved.
    pub fn merge(
        shards: &[PathBuf],
        out: &Path,
        require: Option<RequirementsFile>,
    ) -> Result<MergeRun, CampaignError> {
        let first = shards
            .first()
            .ok_or_else(|| CampaignError::Merge("no shard folder given".into()))?;
        let require = match require {
            Some(r) => Some(r),
            None => shard_requirements(shards)?,
        };
        let manifest = Manifest::read(first)?.ok_or_else(|| CampaignError::Mismatch {
            path: first.clone(),
            message: "no manifest.json (not a campaign output folder)".into(),
        })?;
        let copy = first.join(SPEC_COPY);
        let text = crate::report::read_text(&copy).map_err(|e| CampaignError::Mismatch {
            path: copy.clone(),
            message: format!("cannot read the spec copy: {e}"),
        })?;
        let file = manifest
            .spec_file
            .clone()
            .unwrap_or_else(|| out.join(SPEC_COPY).display().to_string());
        if manifest.evaluator != "flight" {
            // Shards of another evaluator (a library's): no vehicle to
            // load, no loop to chart.
            let mut spec = CampaignSpec::from_toml(&text, &file)?;
            if let Some((_, r)) = &require {
                spec.requirements = r.clone();
            }
            let merged = merge_shards(shards, out, &spec)?;
            let reports = crate::campaign::results::summary::write_reports(
                out,
                &spec,
                &manifest.evaluator,
                &merged.records,
                Some("Merged from shards."),
                None,
            )?;
            keep_requirements_copy(out, require.as_ref().map(|(t, _)| t.as_str()))?;
            return Ok(MergeRun {
                shards: shards.len(),
                records: merged.records,
                reports,
            });
        }
        let campaign = Self::from_text(
            text,
            file,
            Overrides {
                require,
                ..Overrides::default()
            },
        )?;
        // The same charts as a campaign in one piece (the flight evaluator
        // rebuilds the critical run's loop).
        let charts = campaign.evaluator()?;
        let now = charts
            .provenance()
            .map_err(|fault| CampaignError::Merge(fault.to_string()))?;
        if let Some(diff) = manifest.provenance.difference(&now) {
            return Err(CampaignError::Merge(format!(
                "the shards were flown with other inputs than {} gives now ({diff}): merge refuses to report them as this campaign",
                campaign.file
            )));
        }
        let merged = merge_shards(shards, out, &campaign.spec)?;
        if merged.spec_text != campaign.text {
            return Err(CampaignError::Merge(
                "the shards' spec copies changed while merging".into(),
            ));
        }
        let reports = campaign.report(
            out,
            &manifest.evaluator,
            &merged.records,
            "Merged from shards.",
            Some(&charts),
            None,
            None,
        )?;
        Ok(MergeRun {
            shards: shards.len(),
            records: merged.records,
            reports,
        })
    }
}
