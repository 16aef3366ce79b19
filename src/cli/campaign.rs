//! `imcpitch campaign [SPEC]`: run (or resume, or one shard of) a Monte Carlo
//! robustness campaign. Without a spec file the embedded default campaign
//! (`campaigns/default.toml`) runs.

use std::path::PathBuf;
use std::process::ExitCode;

use imcpitch::campaign::spec::read_spec_file;
use imcpitch::campaign::{
    run_campaign, thread_count, write_reports, CampaignSpec, ExecOptions, FlightEvaluator,
    RunEvaluator, Shard, DEFAULT_SPEC,
};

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
    /// Validate the spec (and the evaluator's support of it), print the plan
    /// size, write nothing.
    #[arg(long)]
    pub check: bool,
    /// Never show the progress bar.
    #[arg(long)]
    pub no_progress: bool,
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
    let shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
    FlightEvaluator::check_spec(&spec, &file)?;
    let evaluator = FlightEvaluator::new(&spec, &file)?;
    if args.check {
        println!(
            "{file}: valid; {} runs ({} numeric samples x {} schemes x {} plants), evaluator {}",
            spec.total_runs(),
            spec.numeric_samples(),
            spec.schemes.len(),
            spec.plants.len(),
            evaluator.name()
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
        progress: !args.no_progress,
    };
    let result = run_campaign(&spec, &text, &file, &evaluator, &out, &opts)?;
    if let Some(stale) = result.lock.stale() {
        eprintln!(
            "warning: {}: took over the lock left by {stale}, which stopped without releasing it",
            result.lock.path().display()
        );
    }
    let steps: u64 = result.records.iter().map(|r| r.plant_steps).sum();
    let timing = format!(
        "This session: {} runs in {:.1} s on {} threads ({:.2} runs/s){}.",
        result.computed,
        result.wall_s,
        result.threads,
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
    let (summary, plots) = write_reports(
        &out,
        &spec,
        evaluator.name(),
        &result.records,
        Some(&timing),
    )?;
    println!("campaign {}: {}", spec.name, timing);
    let failed = if summary.runs == 0 {
        "none to fly in this shard".to_string()
    } else {
        format!(
            "{} failed ({:.1} %)",
            summary.failed,
            100.0 * summary.failure_rate
        )
    };
    println!(
        "{} runs, {failed}; wrote {}, summary.{{json,md}} and {} plots in {}",
        summary.runs,
        result.csv.display(),
        plots.len(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}
