//! `imcpitch merge SHARD_DIR... --out DIR`: merge the shard folders of one
//! campaign (`imcpitch campaign --shard k/N`) into one result, checking that
//! every run is there exactly once, then write the summary, the plots and
//! the verdict over all runs (exit status as `campaign`'s). The
//! requirements: `--require FILE`, else the `--require` file the shards
//! were run with (their `requirements.toml`), else the spec's.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::campaign::requirements::{keep_requirements_copy, shard_requirements};
use imcpitch::campaign::{
    merge_shards, write_reports, CampaignSpec, FlightEvaluator, LoopCharts, Manifest,
};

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
    let require = match args.verdict.read()? {
        Some(r) => Some(r),
        None => shard_requirements(&args.shards)?,
    };
    let merged = merge_shards(&args.shards, &args.out)?;
    let (spec_text, rows) = (&merged.spec_text, &merged.records);
    let file = args.out.join("spec.toml").display().to_string();
    let mut spec = CampaignSpec::from_toml(spec_text, &file)?;
    if let Some((_, r)) = &require {
        spec.requirements = r.clone();
    }
    let evaluator = Manifest::read(&args.out)?
        .map(|m| m.evaluator)
        .unwrap_or_default();
    // The same charts as a campaign in one piece (the flight evaluator
    // rebuilds the critical run's loop).
    let charts = (evaluator == "flight")
        .then(|| FlightEvaluator::new(&spec, &file))
        .transpose()?;
    let reports = write_reports(
        &args.out,
        &spec,
        &evaluator,
        rows,
        Some("Merged from shards."),
        charts.as_ref().map(|c| c as &dyn LoopCharts),
    )?;
    keep_requirements_copy(&args.out, require.as_ref().map(|(t, _)| t.as_str()))?;
    println!(
        "merged {} shards: {} runs, {} failed ({:.1} %); runs.csv, summary.{{json,md}} and {} plots in {}",
        args.shards.len(),
        reports.summary.runs,
        reports.summary.failed,
        100.0 * reports.summary.failure_rate,
        reports.plots.len(),
        args.out.display()
    );
    Ok(args.verdict.report(&reports.verdict, Some(&args.out)))
}
