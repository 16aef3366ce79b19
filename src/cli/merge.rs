//! `imcpitch merge SHARD_DIR... --out DIR`: merge the shard folders of one
//! campaign (`imcpitch campaign --shard k/N`) into one result, checking that
//! every run is there exactly once, then write the summary, the plots and
//! the verdict over all runs (exit status as `campaign`'s). The
//! requirements: `--require FILE`, else the `--require` file the shards
//! were run with (their `requirements.toml`), else the spec's.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use imcpitch::campaign::exec::SPEC_COPY;
use imcpitch::campaign::requirements::{keep_requirements_copy, shard_requirements};
use imcpitch::campaign::{
    merge_shards, write_reports, CampaignSpec, FlightEvaluator, LoopCharts, Manifest, RunEvaluator,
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
    // Everything the reports need is resolved before anything is written:
    // the spec as the shards ran it (its vehicle and aircraft paths from
    // the spec file they recorded), the vehicle's nominal values put into
    // its default axes, and the vehicle and aircraft checked to be the
    // ones the shards flew.
    let first = args.shards[0].as_path();
    let manifest = Manifest::read(first)?.with_context(|| {
        format!(
            "{}: no manifest.json (not a campaign output folder)",
            first.display()
        )
    })?;
    let copy = first.join(SPEC_COPY);
    let spec_text = imcpitch::report::read_text(&copy)
        .with_context(|| format!("cannot read the spec copy {}", copy.display()))?;
    let file = manifest
        .spec_file
        .clone()
        .unwrap_or_else(|| args.out.join(SPEC_COPY).display().to_string());
    let mut spec = CampaignSpec::from_toml(&spec_text, &file)?;
    if let Some((_, r)) = &require {
        spec.requirements = r.clone();
    }
    // The same charts as a campaign in one piece (the flight evaluator
    // rebuilds the critical run's loop).
    let charts = if manifest.evaluator == "flight" {
        spec.load_vehicle(&file)?;
        let ev = FlightEvaluator::new(&spec, &file)?;
        let now = ev.provenance().map_err(|f| anyhow::anyhow!("{f}"))?;
        if let Some(diff) = manifest.provenance.difference(&now) {
            anyhow::bail!(
                "the shards were flown with other inputs than {file} gives now ({diff}): \
                 merge refuses to report them as this campaign"
            );
        }
        Some(ev)
    } else {
        None
    };
    let merged = merge_shards(&args.shards, &args.out, &spec)?;
    anyhow::ensure!(
        merged.spec_text == spec_text,
        "the shards' spec copies changed while merging"
    );
    let rows = &merged.records;
    let evaluator = manifest.evaluator.clone();
    let reports = write_reports(
        &args.out,
        &spec,
        &evaluator,
        rows,
        Some("Merged from shards."),
        charts.as_ref().map(|c| c as &dyn LoopCharts),
    )?;
    keep_requirements_copy(&args.out, require.as_ref().map(|(t, _)| t.as_str()))?;
    let n = args.shards.len();
    outln!(
        "merged {n} shard{}: {}",
        if n == 1 { "" } else { "s" },
        reports.summary.headline()
    );
    outln!(
        "wrote runs.csv, summary.{{json,md}}, report.html and {} plots in {}",
        reports.plots.len(),
        args.out.display()
    );
    Ok(args.verdict.report(&reports.verdict, Some(&args.out)))
}
