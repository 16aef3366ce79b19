//! `imcpitch campaign [SPEC]`: run (or resume, or one shard of) a Monte Carlo
//! robustness campaign. Without a spec file the embedded default campaign
//! (`campaigns/default.toml`) runs. Exit status: 0 when every requirement
//! holds (or none is given), 1 when one fails (unless `--no-fail`), 2 for
//! bad input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use imcpitch::campaign::requirements::keep_requirements_copy;
use imcpitch::campaign::spec::read_spec_file;
use imcpitch::campaign::{
    run_campaign, thread_count, write_reports_with, CampaignSpec, ExecOptions, FlightEvaluator,
    Requirements, RunEvaluator, Shard, Verdict, DEFAULT_SPEC,
};
use imcpitch::report::ProgressMode;

/// Options of the verdict, shared by `campaign`, `merge` and `fly`.
#[derive(clap::Args, Debug, Clone)]
pub struct VerdictArgs {
    /// Requirements file (a TOML `[requirements]` table, as in a spec):
    /// replaces the spec's own requirements.
    #[arg(long, value_name = "FILE")]
    pub require: Option<PathBuf>,
    /// Report the verdict but exit 0 even when a requirement fails (a
    /// campaign's or a merge's requirements may come from the spec; `fly`
    /// refuses it without `--require`).
    #[arg(long)]
    pub no_fail: bool,
}

impl VerdictArgs {
    /// The `--require` file: its text and its requirements.
    pub fn read(&self) -> anyhow::Result<Option<(String, Requirements)>> {
        let Some(p) = &self.require else {
            return Ok(None);
        };
        let text = imcpitch::report::read_text(p)
            .with_context(|| format!("cannot read requirements file {}", p.display()))?;
        let r = Requirements::from_file_toml(&text, &p.display().to_string())?;
        Ok(Some((text, r)))
    }

    /// Prints the verdict (headline, then each failing requirement with its
    /// failing runs) and returns the exit status.
    pub fn report(&self, verdict: &Verdict, files: Option<&Path>) -> ExitCode {
        outln!("{}", verdict.headline());
        for line in verdict.failures(10) {
            outln!("  {line}");
        }
        if let Some(dir) = files {
            outln!(
                "verdict files: {0}/verdict.json, {0}/junit.xml",
                dir.display()
            );
        }
        if verdict.pass || self.no_fail {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        }
    }
}

/// Progress options of the long commands.
#[derive(clap::Args, Debug, Clone)]
pub struct ProgressArgs {
    /// No progress on stderr (neither the bar nor the progress lines).
    #[arg(long, short, visible_alias = "no-progress")]
    pub quiet: bool,
    /// Seconds between two progress lines when stderr is not a terminal
    /// (a CI log, a Slurm output file).
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub progress_interval: f64,
}

impl ProgressArgs {
    /// The progress mode.
    pub fn mode(&self) -> anyhow::Result<ProgressMode> {
        if !(self.progress_interval.is_finite() && self.progress_interval > 0.0) {
            anyhow::bail!(
                "--progress-interval must be a positive number of seconds, got {}",
                self.progress_interval
            );
        }
        Ok(if self.quiet {
            ProgressMode::Quiet
        } else {
            ProgressMode::Auto {
                interval: Duration::from_secs_f64(self.progress_interval),
            }
        })
    }
}

/// Arguments of `imcpitch campaign`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Campaign spec (TOML). Default: the embedded `campaigns/default.toml`.
    pub spec: Option<PathBuf>,
    /// Output folder. Default: `results/campaign-<name>` (plus
    /// `/shard-<k>-of-<N>` with `--shard`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: one per core; at most 4 per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard k of N (0-based `k/N`: runs with index % N == k).
    /// Merge the shard folders with `imcpitch merge`.
    #[arg(long, value_name = "k/N")]
    pub shard: Option<String>,
    /// Continue the interrupted campaign in the output folder (no run is
    /// lost or repeated).
    #[arg(long)]
    pub resume: bool,
    /// Skip the nonlinear margin measurement (same as `[margins] enabled =
    /// false`).
    #[arg(long)]
    pub no_margins: bool,
    /// Validate the spec (and the evaluator's support of it) and the
    /// options given (`--threads`, `--shard`, `--require`), print the plan
    /// size, write nothing (so `--out` and `--resume`, which name what a
    /// run writes, cannot be given with it).
    #[arg(long, conflicts_with_all = ["out", "resume", "abort_after"])]
    pub check: bool,
    #[command(flatten)]
    pub verdict: VerdictArgs,
    #[command(flatten)]
    pub progress: ProgressArgs,
    /// Testing hook: stop as if killed after this many new runs.
    #[arg(long, hide = true)]
    pub abort_after: Option<usize>,
}

/// Runs `imcpitch campaign`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    thread_count(args.threads)?;
    let (text, file) = match &args.spec {
        Some(p) => (read_spec_file(p)?, p.display().to_string()),
        None => (
            DEFAULT_SPEC.to_string(),
            "<embedded campaigns/default.toml>".to_string(),
        ),
    };
    let mut spec = CampaignSpec::from_toml(&text, &file)?;
    if args.no_margins {
        spec.margins.enabled = false;
    }
    let progress = args.progress.mode()?;
    let require = args.verdict.read()?;
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
    if let Some((_, r)) = &require {
        spec.requirements = r.clone();
        // A search's objective may name a requirement's robustness.
        if let Some(search) = &spec.search {
            if let Err((field, message)) = search.validate(&spec) {
                return Err(imcpitch::campaign::CampaignError::Spec {
                    file: file.clone(),
                    field,
                    message,
                }
                .into());
            }
        }
    }
    if shard.is_some() && spec.search.is_some() {
        anyhow::bail!(
            "{file}: --shard cannot split a [search]: each batch is chosen from the results of the batches before it; run it whole (its batches use every thread)"
        );
    }
    // The vehicle read, its nominal speed and delay put into the axes the
    // spec leaves to their default (the runs are expanded from this spec).
    let vehicle = spec.load_vehicle(&file)?;
    FlightEvaluator::check_spec(&spec, &file)?;
    if spec.plants.iter().any(|p| p.is_matched_wing()) && spec.aircraft.is_none() {
        // Say so before the minute or two a first match takes; --check
        // builds nothing.
        let cache = imcpitch::aircraft::store::cache_dir();
        let cache_path = cache.as_deref().unwrap_or(Path::new(""));
        if !imcpitch::vehicle::aircraft_is_ready_in(&vehicle, cache_path)? {
            let cache = cache.as_ref().map_err(|e| anyhow::anyhow!("{e}"))?;
            if args.check {
                outln!(
                    "{file}: valid; {} runs ({} numeric samples x {} schemes x {} plants); {} run and {} campaign requirements; \
                     vehicle {}'s matched aircraft is not in the cache ({}) yet: the campaign's first run builds it (a minute or two)",
                    spec.total_runs(),
                    spec.numeric_samples(),
                    spec.schemes.len(),
                    spec.plants.len(),
                    spec.requirements.runs.len(),
                    spec.requirements.campaign.len(),
                    vehicle.name(),
                    cache.display()
                );
                return Ok(ExitCode::SUCCESS);
            }
            errln!(
                "vehicle {}: no matched aircraft in the cache yet; building it in {} (a minute or two; \
                 `aircraft = \"DIR\"` in the spec uses a folder `imcpitch match-aircraft --vehicle FILE --out DIR` wrote)",
                vehicle.name(),
                cache.display()
            );
        }
    }
    let evaluator = FlightEvaluator::new(&spec, &file)?;
    if let (true, Some(search)) = (args.check, &spec.search) {
        outln!(
            "{file}: valid; a {} search of {} over {} continuous dispersions, {} searches of at most {} runs each (at most {} runs), evaluator {}; {} run and {} campaign requirements",
            search.method.id(),
            search.objective,
            imcpitch::campaign::search::SearchBox::of(&spec).dim(),
            search.searches(&spec),
            search.budget_runs,
            spec.total_runs(),
            evaluator.name(),
            spec.requirements.runs.len(),
            spec.requirements.campaign.len()
        );
        return Ok(ExitCode::SUCCESS);
    }
    if args.check {
        outln!(
            "{file}: valid; {} runs ({} numeric samples x {} schemes x {} plants), evaluator {}; {} run and {} campaign requirements",
            spec.total_runs(),
            spec.numeric_samples(),
            spec.schemes.len(),
            spec.plants.len(),
            evaluator.name(),
            spec.requirements.runs.len(),
            spec.requirements.campaign.len()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let out = args.out.clone().unwrap_or_else(|| {
        let base = PathBuf::from("results").join(format!("campaign-{}", spec.name));
        match shard {
            Some(s) => base.join(format!("shard-{}-of-{}", s.k, s.n)),
            None => base,
        }
    });
    let opts = ExecOptions {
        threads: args.threads,
        shard,
        resume: args.resume,
        abort_after: args.abort_after,
        progress,
    };
    if spec.search.is_some() {
        return run_search(args, &spec, &text, &file, &evaluator, &out, &opts, require);
    }
    let result = run_campaign(&spec, &text, &file, &evaluator, &out, &opts)?;
    if let Some(stale) = result.lock.stale() {
        errln!(
            "warning: {}: took over the lock left by {stale}, which stopped without releasing it",
            result.lock.path().display()
        );
    }
    let steps: u64 = result.records.iter().map(|r| r.plant_steps).sum();
    let timing = format!(
        "This session: {} in {:.1} s on {} ({:.2} runs/s){}.",
        imcpitch::report::count(result.computed, "run"),
        result.wall_s,
        imcpitch::report::count(result.threads, "thread"),
        result.computed as f64 / result.wall_s.max(1e-9),
        if result.computed == result.records.len() {
            format!(
                ", {:.3e} plant steps/s",
                steps as f64 / result.wall_s.max(1e-9)
            )
        } else {
            format!(" ({} resumed)", result.records.len() - result.computed)
        }
    );
    let session = imcpitch::profile::SessionTime::new(
        result.computed,
        result.threads,
        result.wall_s,
        result.cpu_s,
        result.phases,
    );
    let reports = write_reports_with(
        &out,
        &spec,
        evaluator.name(),
        &result.records,
        Some(&timing),
        Some(&evaluator),
        Some(session),
        None,
    )?;
    keep_requirements_copy(&out, require.as_ref().map(|(t, _)| t.as_str()))?;
    outln!("campaign {}: {}", spec.name, timing);
    if let Some(t) = &reports.summary.time {
        outln!("{}", t.line());
    }
    let summary = &reports.summary;
    outln!("{}", summary.headline());
    outln!(
        "wrote {}, summary.{{json,md}}, report.html (everything in one page) and {} plots in {}",
        result.csv.display(),
        reports.plots.len(),
        out.display()
    );
    Ok(args.verdict.report(&reports.verdict, Some(&out)))
}

/// Runs the `[search]` of `spec` into `out` and writes its reports
/// (`search.json`, the convergence plot, the worst case re-flown with its
/// trace and loop charts, the summary with the search's section, the
/// verdict).
#[allow(clippy::too_many_arguments)]
fn run_search(
    args: Args,
    spec: &CampaignSpec,
    text: &str,
    file: &str,
    evaluator: &FlightEvaluator,
    out: &Path,
    opts: &ExecOptions,
    require: Option<(String, Requirements)>,
) -> anyhow::Result<ExitCode> {
    use imcpitch::campaign::search;
    use imcpitch::campaign::summary::{write_reports_with, SearchSection, SearchSummary};
    let result = search::run_search(spec, text, file, evaluator, out, opts)?;
    if let Some(stale) = result.exec.lock.stale() {
        errln!(
            "warning: {}: took over the lock left by {stale}, which stopped without releasing it",
            result.exec.lock.path().display()
        );
    }
    let report = &result.report;
    let (markdown, mut plots) = search::write_search_reports(out, report)?;
    let (worst_files, notes) =
        search::draw_worst_case(out, spec, evaluator, report, &result.exec.records);
    plots.extend(worst_files.into_iter().filter(|f| f.ends_with(".svg")));
    let mut markdown = markdown;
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
        imcpitch::report::count(result.computed, "run"),
        result.wall_s,
        result.exec.records.len() - result.computed
    );
    let reports = write_reports_with(
        out,
        spec,
        evaluator.name(),
        &result.exec.records,
        Some(&timing),
        Some(evaluator),
        None,
        Some(&section),
    )?;
    keep_requirements_copy(out, require.as_ref().map(|(t, _)| t.as_str()))?;
    outln!("campaign {}: {}", spec.name, timing);
    match &report.worst {
        Some(w) => outln!(
            "search ({}): worst {} = {} at run {} ({} on {}; found at run {} of {}): {}",
            report.method.id(),
            report.objective,
            imcpitch::report::fmt_short(w.case.value.0, 6),
            w.case.index,
            w.scheme.id(),
            w.plant.id(),
            w.case.found_at_run,
            report.searches[w.search].runs_used,
            w.case
                .parameters
                .iter()
                .map(|(k, v)| format!("{k}={}", imcpitch::report::fmt_short(v.0, 6)))
                .collect::<Vec<_>>()
                .join(" ")
        ),
        None => outln!("search ({}): no run", report.method.id()),
    }
    for s in &report.searches {
        if let Some(p) = &s.probability {
            outln!(
                "  P({} {} {}) on {} {}: {} [{}, {}]{}",
                report.objective,
                if report.goal == search::Goal::Min {
                    "<"
                } else {
                    ">"
                },
                imcpitch::report::fmt_short(p.threshold.0, 6),
                s.scheme.id(),
                s.plant.id(),
                imcpitch::report::fmt_short(p.probability.0, 3),
                imcpitch::report::fmt_short(p.interval_95[0].0, 3),
                imcpitch::report::fmt_short(p.interval_95[1].0, 3),
                if p.converged {
                    ""
                } else {
                    " (not reached within the budget)"
                }
            );
        }
    }
    outln!(
        "wrote {}, {}, summary.{{json,md}}, report.html and {} plots in {}",
        result.exec.csv.display(),
        search::SEARCH_JSON,
        reports.plots.len(),
        out.display()
    );
    Ok(args.verdict.report(&reports.verdict, Some(out)))
}
