//! The campaign executor: rayon over runs, rows streamed to a crash-safe CSV
//! as they finish, resume, shards, and the final CSV ordered by run index.
//!
//! # Files in the output folder
//! - `manifest.json`: campaign name, spec fingerprint, evaluator, shard,
//!   run count, `complete`. Resume and merge refuse a folder whose manifest
//!   belongs to another spec.
//! - `spec.toml`: the spec as given (merge re-reads it).
//! - `runs.partial.csv`: rows in completion order while the campaign runs
//!   (a row is committed when its newline is written; a torn last row left
//!   by a crash is dropped on resume).
//! - `runs.csv`: written atomically at the end, sorted by `index`; the
//!   partial file is then removed.
//!
//! # Determinism
//! A row depends only on the spec and the run index (the plan and the
//! per-run seeds are computed before any thread starts, and evaluators are
//! deterministic), and floats are written in shortest round-trip form, so
//! `runs.csv` is byte-identical for any thread count, any interruption and
//! resume, and any sharding followed by `merge`.

use std::collections::BTreeSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::plan::{expand, RunParams};
use super::record::{RunEvaluator, RunOutcome, RunRecord};
use super::spec::CampaignSpec;
use super::CampaignError;
use crate::report::{
    write_atomic, write_csv_atomic, write_json_atomic, CsvAppender, Progress, ProgressMode,
};

/// Name of the streaming CSV.
pub const PARTIAL_CSV: &str = "runs.partial.csv";
/// Name of the final, index-ordered CSV.
pub const FINAL_CSV: &str = "runs.csv";
/// Name of the manifest.
pub const MANIFEST: &str = "manifest.json";
/// Name of the copy of the spec.
pub const SPEC_COPY: &str = "spec.toml";

/// A shard `k/N` (0-based `k`): runs whose index satisfies `index % N == k`.
/// Interleaving spreads cheap and expensive corners of the grid evenly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard (0-based, as Slurm's `SLURM_ARRAY_TASK_ID` and the
    /// Kubernetes `JOB_COMPLETION_INDEX` are).
    pub k: u64,
    /// Number of shards.
    pub n: u64,
}

impl Shard {
    /// Whether run `index` belongs to this shard.
    pub fn contains(&self, index: u64) -> bool {
        index % self.n == self.k
    }
}

impl std::fmt::Display for Shard {
    /// `k/N`, the form `--shard` takes.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// A folder's shard for messages: `k/N`, or `none` for a whole campaign.
fn shard_label(shard: Option<Shard>) -> String {
    shard.map_or_else(|| "none".to_string(), |s| s.to_string())
}

impl FromStr for Shard {
    type Err = CampaignError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || CampaignError::Shard(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let n: u64 = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// How to execute a campaign.
#[derive(Debug, Clone, Default)]
pub struct ExecOptions {
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
    /// Run only this shard.
    pub shard: Option<Shard>,
    /// Continue the campaign found in the output folder.
    pub resume: bool,
    /// Testing hook: stop (as if killed) after this many new rows.
    pub abort_after: Option<usize>,
    /// Progress on stderr: a bar on a terminal, else a line at a steady
    /// interval ([`ProgressMode`]; the default is quiet).
    pub progress: ProgressMode,
}

/// The manifest of an output folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Campaign name.
    pub name: String,
    /// Spec fingerprint (hex).
    pub fingerprint: String,
    /// Evaluator name.
    pub evaluator: String,
    /// Runs of the whole campaign.
    pub total_runs: u64,
    /// The shard this folder holds, if any.
    pub shard: Option<Shard>,
    /// Runs this folder must hold.
    pub runs: u64,
    /// Whether `runs.csv` is final.
    pub complete: bool,
}

impl Manifest {
    fn for_spec(spec: &CampaignSpec, evaluator: &str, shard: Option<Shard>, runs: u64) -> Self {
        Self {
            name: spec.name.clone(),
            fingerprint: format!("{:016x}", spec.fingerprint()),
            evaluator: evaluator.to_string(),
            total_runs: spec.total_runs() as u64,
            shard,
            runs,
            complete: false,
        }
    }

    /// Reads `dir/manifest.json` (`None` if absent).
    ///
    /// # Errors
    /// [`CampaignError::Mismatch`] if it exists but cannot be read or parsed.
    pub fn read(dir: &Path) -> Result<Option<Self>, CampaignError> {
        let path = dir.join(MANIFEST);
        match std::fs::read(&path) {
            Ok(bytes) => {
                serde_json::from_slice(&bytes)
                    .map(Some)
                    .map_err(|e| CampaignError::Mismatch {
                        path,
                        message: format!("unreadable manifest: {e}"),
                    })
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(CampaignError::Mismatch {
                path,
                message: format!("cannot read: {e}"),
            }),
        }
    }
}

/// What a finished (or resumed-to-completion) campaign returns.
#[derive(Debug)]
pub struct ExecOutcome {
    /// All rows of this folder, ordered by index.
    pub records: Vec<RunRecord>,
    /// Rows computed in this session (the rest came from a resume).
    pub computed: usize,
    /// Wall time of this session's runs (s).
    pub wall_s: f64,
    /// Threads used.
    pub threads: usize,
    /// The final CSV.
    pub csv: PathBuf,
}

/// Runs (or resumes) a campaign into `out_dir`. The spec must have been
/// validated ([`CampaignSpec::from_toml`]); the evaluator's [`check`] is run
/// here before anything is written.
///
/// [`check`]: RunEvaluator::check
///
/// # Errors
/// [`CampaignError::Unsupported`] from the evaluator check (nothing written),
/// [`CampaignError::Mismatch`] when resuming a folder of another campaign,
/// [`CampaignError::Aborted`] when the abort hook fired, report errors.
pub fn run_campaign<E: RunEvaluator>(
    spec: &CampaignSpec,
    spec_text: &str,
    file: &str,
    evaluator: &E,
    out_dir: &Path,
    opts: &ExecOptions,
) -> Result<ExecOutcome, CampaignError> {
    evaluator.check(spec, file)?;
    let plan: Vec<RunParams> = expand(spec)
        .into_iter()
        .filter(|p| opts.shard.is_none_or(|s| s.contains(p.index)))
        .collect();
    let mut manifest = Manifest::for_spec(spec, evaluator.name(), opts.shard, plan.len() as u64);
    let partial = out_dir.join(PARTIAL_CSV);
    let final_csv = out_dir.join(FINAL_CSV);

    let (appender, mut records) = if opts.resume {
        if let Some(old) = Manifest::read(out_dir)? {
            if old.fingerprint != manifest.fingerprint
                || old.evaluator != manifest.evaluator
                || old.shard != manifest.shard
            {
                return Err(CampaignError::Mismatch {
                    path: out_dir.join(MANIFEST),
                    message: format!(
                        "holds campaign {:?} (spec {}, evaluator {}, shard {}); this is {:?} (spec {}, evaluator {}, shard {}): refusing to resume",
                        old.name, old.fingerprint, old.evaluator, shard_label(old.shard),
                        manifest.name, manifest.fingerprint, manifest.evaluator, shard_label(manifest.shard)
                    ),
                });
            }
        }
        let mut done: Vec<RunRecord> = Vec::new();
        if final_csv.exists() && !partial.exists() {
            // A finished folder: its final rows count as done.
            let (_, rows) = CsvAppender::open_resume::<RunRecord>(&final_csv)?;
            done = rows;
        }
        let (app, rows) = CsvAppender::open_resume::<RunRecord>(&partial)?;
        if !done.is_empty() {
            // Re-stream them into the (new, empty) partial file so that a
            // crash now still finds them.
            let mut app = app;
            for r in &done {
                app.append(r)?;
            }
            (app, done)
        } else {
            (app, rows)
        }
    } else {
        (CsvAppender::create(&partial)?, Vec::new())
    };
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    write_atomic(out_dir.join(SPEC_COPY), spec_text.as_bytes())?;

    // Which runs are done: each must be a run of this plan, once.
    let planned: BTreeSet<u64> = plan.iter().map(|p| p.index).collect();
    let mut done = BTreeSet::new();
    for r in &records {
        if !planned.contains(&r.index) || !done.insert(r.index) {
            return Err(CampaignError::Mismatch {
                path: partial.clone(),
                message: format!(
                    "row for run {} is not expected here (duplicate or outside the plan)",
                    r.index
                ),
            });
        }
    }
    let todo: Vec<&RunParams> = plan.iter().filter(|p| !done.contains(&p.index)).collect();

    let threads = opts
        .threads
        .unwrap_or_else(rayon::current_num_threads)
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("campaign-{i}"))
        .build()
        .map_err(|e| CampaignError::ThreadPool {
            threads,
            message: e.to_string(),
        })?;
    let label = match opts.shard {
        Some(k) => format!("campaign {} shard {k}", spec.name),
        None => format!("campaign {}", spec.name),
    };
    let bar = Progress::start(
        label,
        "runs",
        plan.len() as u64,
        done.len() as u64,
        opts.progress,
    );
    let appender = Mutex::new((appender, Vec::<RunRecord>::with_capacity(todo.len())));
    let stop = AtomicBool::new(false);
    let written = AtomicUsize::new(0);
    let first_error: Mutex<Option<CampaignError>> = Mutex::new(None);
    let t0 = std::time::Instant::now();

    pool.install(|| {
        todo.par_iter().with_max_len(1).for_each(|p| {
            if stop.load(Ordering::Acquire) {
                return;
            }
            let outcome =
                catch_unwind(AssertUnwindSafe(|| evaluator.evaluate(p))).unwrap_or_else(|panic| {
                    let msg = panic
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| panic.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".into());
                    RunOutcome::failed(format!("panic in evaluator: {msg}"))
                });
            let record = RunRecord::new(p, outcome);
            let mut guard = match appender.lock() {
                Ok(g) => g,
                Err(poisoned) => poisoned.into_inner(),
            };
            if stop.load(Ordering::Acquire) {
                return; // killed: in-flight rows are lost, as in a crash
            }
            if let Err(e) = guard.0.append(&record) {
                stop.store(true, Ordering::Release);
                if let Ok(mut fe) = first_error.lock() {
                    fe.get_or_insert(e.into());
                }
                return;
            }
            let record_ok = record.ok();
            guard.1.push(record);
            let n = written.fetch_add(1, Ordering::AcqRel) + 1;
            bar.inc(!record_ok);
            if opts.abort_after.is_some_and(|a| n >= a) {
                stop.store(true, Ordering::Release);
            }
        });
    });
    bar.finish();
    let wall_s = t0.elapsed().as_secs_f64();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let (mut appender, new_rows) = appender.into_inner().unwrap_or_else(|p| p.into_inner());
    appender.sync()?;
    let computed = new_rows.len();
    if stop.load(Ordering::Acquire) && records.len() + computed < plan.len() {
        return Err(CampaignError::Aborted { done: computed });
    }
    drop(appender);
    records.extend(new_rows);
    records.sort_by_key(|r| r.index);
    write_csv_atomic(&final_csv, &records)?;
    let _ = std::fs::remove_file(&partial);
    manifest.complete = true;
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    Ok(ExecOutcome {
        records,
        computed,
        wall_s,
        threads,
        csv: final_csv,
    })
}

/// Reads a finished folder's rows (`runs.csv`) and its manifest.
///
/// # Errors
/// [`CampaignError::Mismatch`] if the folder is not a complete campaign.
pub fn read_finished(dir: &Path) -> Result<(Manifest, Vec<RunRecord>), CampaignError> {
    let manifest = Manifest::read(dir)?.ok_or_else(|| CampaignError::Mismatch {
        path: dir.join(MANIFEST),
        message: "missing: not a campaign output folder".into(),
    })?;
    if !manifest.complete {
        return Err(CampaignError::Mismatch {
            path: dir.join(MANIFEST),
            message: "campaign is not complete (run it again with --resume)".into(),
        });
    }
    let path = dir.join(FINAL_CSV);
    let mut rdr =
        csv::Reader::from_path(&path).map_err(|source| crate::report::ReportError::Csv {
            path: path.clone(),
            source,
        })?;
    let mut rows = Vec::new();
    for r in rdr.deserialize::<RunRecord>() {
        rows.push(r.map_err(|source| crate::report::ReportError::Csv {
            path: path.clone(),
            source,
        })?);
    }
    if rows.len() as u64 != manifest.runs {
        return Err(CampaignError::Mismatch {
            path,
            message: format!(
                "holds {} rows, the manifest says {}",
                rows.len(),
                manifest.runs
            ),
        });
    }
    Ok((manifest, rows))
}

/// Merges finished shard folders into `out_dir`: checks they are shards of
/// one campaign (same fingerprint and evaluator, same N, every k exactly
/// once), that together they hold every run exactly once, and writes the
/// index-ordered `runs.csv`, the manifest and the spec copy.
///
/// # Errors
/// [`CampaignError::Merge`] / [`CampaignError::Mismatch`] naming the problem.
pub fn merge_shards(
    dirs: &[PathBuf],
    out_dir: &Path,
) -> Result<(String, Vec<RunRecord>), CampaignError> {
    if dirs.is_empty() {
        return Err(CampaignError::Merge("no shard folders given".into()));
    }
    let mut first: Option<Manifest> = None;
    let mut ks = BTreeSet::new();
    let mut all = Vec::new();
    for d in dirs {
        let (m, rows) = read_finished(d)?;
        let shard = m.shard.unwrap_or(Shard { k: 0, n: 1 });
        if let Some(f) = &first {
            if f.fingerprint != m.fingerprint || f.evaluator != m.evaluator {
                return Err(CampaignError::Merge(format!(
                    "{} is campaign {:?} (spec {}), {} is {:?} (spec {})",
                    d.display(),
                    m.name,
                    m.fingerprint,
                    dirs[0].display(),
                    f.name,
                    f.fingerprint
                )));
            }
            if f.shard.unwrap_or(Shard { k: 0, n: 1 }).n != shard.n {
                return Err(CampaignError::Merge(format!(
                    "{} has N = {}, {} has N = {}",
                    d.display(),
                    shard.n,
                    dirs[0].display(),
                    f.shard.map_or(1, |s| s.n)
                )));
            }
        }
        if !ks.insert(shard.k) {
            return Err(CampaignError::Merge(format!(
                "shard {}/{} given twice ({})",
                shard.k,
                shard.n,
                d.display()
            )));
        }
        if first.is_none() {
            first = Some(m);
        }
        all.extend(rows);
    }
    let first = first.unwrap_or_else(|| unreachable!("dirs is non-empty"));
    let n = first.shard.map_or(1, |s| s.n);
    if ks.len() as u64 != n {
        let missing: Vec<String> = (0..n)
            .filter(|k| !ks.contains(k))
            .map(|k| format!("{k}/{n}"))
            .collect();
        return Err(CampaignError::Merge(format!(
            "missing shards: {}",
            missing.join(", ")
        )));
    }
    all.sort_by_key(|r| r.index);
    for (i, r) in all.iter().enumerate() {
        if r.index != i as u64 {
            return Err(CampaignError::Merge(format!(
                "run {} is {} (expected every run 0..{} exactly once)",
                i,
                if r.index < i as u64 {
                    "duplicated"
                } else {
                    "missing"
                },
                first.total_runs
            )));
        }
    }
    if all.len() as u64 != first.total_runs {
        return Err(CampaignError::Merge(format!(
            "{} runs merged, the campaign has {}",
            all.len(),
            first.total_runs
        )));
    }
    let spec_text =
        std::fs::read_to_string(dirs[0].join(SPEC_COPY)).map_err(|e| CampaignError::Mismatch {
            path: dirs[0].join(SPEC_COPY),
            message: format!("cannot read the spec copy: {e}"),
        })?;
    write_csv_atomic(out_dir.join(FINAL_CSV), &all)?;
    write_atomic(out_dir.join(SPEC_COPY), spec_text.as_bytes())?;
    let manifest = Manifest {
        shard: None,
        runs: first.total_runs,
        complete: true,
        ..first
    };
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    Ok((spec_text, all))
}
