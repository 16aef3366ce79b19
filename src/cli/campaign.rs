//! `imcpitch campaign [SPEC]`: run (or resume, or one shard of) a Monte Carlo
//! robustness campaign. Without a spec file the embedded default campaign
//! (`campaigns/default.toml`) runs. Exit status: 0 when every requirement
//! holds (or none is given), 1 when one fails (unless `--no-fail`), 2 for
//! bad input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use imcpitch::campaign::{
    search, thread_count, Campaign, ExecOptions, Overrides, Requirements, Shard, Verdict,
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
    let progress = args.progress.mode()?;
    let overrides = Overrides {
        no_margins: args.no_margins,
        require: args.verdict.read()?,
        shard: args.shard.as_deref().map(str::parse::<Shard>).transpose()?,
    };
    let campaign = Campaign::open(args.spec.as_deref(), overrides)?;
    if args.check {
        outln!("{}", campaign.check()?);
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(cache) = campaign.aircraft_to_build()? {
        // Say so before the minute or two a first match takes.
        errln!(
            "vehicle {}: no matched aircraft in the cache yet; building it in {} (a minute or two; \
             `aircraft = \"DIR\"` in the spec uses a folder `imcpitch match-aircraft --vehicle FILE --out DIR` wrote)",
            campaign.vehicle.name(),
            cache.display()
        );
    }
    let evaluator = campaign.evaluator()?;
    let out = args.out.clone().unwrap_or_else(|| campaign.default_out());
    let opts = ExecOptions {
        threads: args.threads,
        shard: None,
        resume: args.resume,
        abort_after: args.abort_after,
        progress,
    };
    let result = campaign.run(&evaluator, &out, &opts)?;
    if let Some(stale) = result.exec.lock.stale() {
        errln!(
            "warning: {}: took over the lock left by {stale}, which stopped without releasing it",
            result.exec.lock.path().display()
        );
    }
    outln!("campaign {}: {}", campaign.spec.name, result.timing);
    let reports = &result.reports;
    match &result.search {
        None => {
            if let Some(t) = &reports.summary.time {
                outln!("{}", t.line());
            }
            outln!("{}", reports.summary.headline());
            outln!(
                "wrote {}, summary.{{json,md}}, report.html (everything in one page) and {} plots in {}",
                result.exec.csv.display(),
                reports.plots.len(),
                out.display()
            );
        }
        Some(report) => {
            print_search(report);
            outln!(
                "wrote {}, {}, summary.{{json,md}}, report.html and {} plots in {}",
                result.exec.csv.display(),
                search::SEARCH_JSON,
                reports.plots.len(),
                out.display()
            );
        }
    }
    Ok(args.verdict.report(&reports.verdict, Some(&out)))
}

/// Prints a search's worst case and its probabilities.
fn print_search(report: &search::SearchReport) {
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
}
