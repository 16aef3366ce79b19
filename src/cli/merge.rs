//! `imcpitch merge SHARD_DIR... --out DIR`: merge the shard folders of one
//! campaign (`imcpitch campaign --shard k/N`) into one result, checking that
//! every run is there exactly once, then write the summary and plots.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::campaign::{merge_shards, write_reports, CampaignSpec, Manifest};

/// Arguments of `imcpitch merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shard output folders (each holds `manifest.json` and `runs.csv`).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder of the merged campaign.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `imcpitch merge`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let merged = merge_shards(&args.shards, &args.out)?;
    let (spec_text, rows) = (&merged.spec_text, &merged.records);
    let file = args.out.join("spec.toml").display().to_string();
    let spec = CampaignSpec::from_toml(spec_text, &file)?;
    let evaluator = Manifest::read(&args.out)?
        .map(|m| m.evaluator)
        .unwrap_or_default();
    let (summary, plots) = write_reports(
        &args.out,
        &spec,
        &evaluator,
        rows,
        Some("Merged from shards."),
    )?;
    println!(
        "merged {} shards: {} runs, {} failed ({:.1} %); runs.csv, summary.{{json,md}} and {} plots in {}",
        args.shards.len(),
        summary.runs,
        summary.failed,
        100.0 * summary.failure_rate,
        plots.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
