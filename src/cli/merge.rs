//! `imcpitch merge SHARD_DIR... --out DIR`: merge the shard folders of one
//! campaign (`imcpitch campaign --shard k/N`) into one result, checking that
//! every run is there exactly once, then write the summary, the plots and
//! the verdict over all runs (exit status as `campaign`'s). The
//! requirements: `--require FILE`, else the `--require` file the shards
//! were run with (their `requirements.toml`), else the spec's.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::campaign::Campaign;

use super::campaign::VerdictArgs;

/// Arguments of `imcpitch merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shard output folders (each holds `manifest.json` and `runs.csv`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder of the merged campaign.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub verdict: VerdictArgs,
}

/// Runs `imcpitch merge`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let merged = Campaign::merge(&args.shards, &args.out, args.verdict.read()?)?;
    let n = merged.shards;
    outln!(
        "merged {n} shard{}: {}",
        if n == 1 { "" } else { "s" },
        merged.reports.summary.headline()
    );
    outln!(
        "wrote runs.csv, summary.{{json,md}}, report.html and {} plots in {}",
        merged.reports.plots.len(),
        args.out.display()
    );
    Ok(args
        .verdict
        .report(&merged.reports.verdict, Some(&args.out)))
}
