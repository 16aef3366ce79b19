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
    run_campaign, thread_count, write_reports_timed, CampaignSpec, ExecOptions, FlightEvaluator,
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
    if let Some((_, r)) = &require {
        spec.requirements = r.clone();
    }
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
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
    let reports = write_reports_timed(
        &out,
        &spec,
        evaluator.name(),
        &result.records,
        Some(&timing),
        Some(&evaluator),
        Some(session),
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
