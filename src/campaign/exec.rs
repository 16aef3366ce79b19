//! The campaign executor: rayon over runs, rows streamed to a crash-safe CSV
//! as they finish, resume, shards, and the final CSV ordered by run index.
//!
//! # Files in the output folder
//! - `campaign.lock`: the writer lock ([`super::lock`]), held by a campaign
//!   or a merge from before it reads the folder until it returns; a second
//!   writer is refused.
//! - `manifest.json`: campaign name, fingerprint (of the spec *and* the
//!   [`Provenance`]: program version, JSBSim version, SHA-256 of the
//!   aircraft files), evaluator, shard, run count, `complete`. Resume and
//!   merge refuse a folder whose manifest belongs to another spec or another
//!   provenance, naming what differs.
//! - `spec.toml`: the spec as given (merge re-reads it).
//! - `runs.partial.csv`: rows in completion order while the campaign runs
//!   (a row is committed when its newline is written; a torn last row left
//!   by a crash is dropped on resume).
//! - `runs.csv`: written atomically at the end, sorted by `index`, with its
//!   header even when a shard holds no run; the partial file is then
//!   removed.
//! - `run-times.csv` ([`RUN_TIMES_CSV`]): `index,wall_s` of each run as it
//!   finishes (its wall time, for the test durations of `junit.xml`); kept
//!   apart from `runs.csv`, which must not depend on the machine. A torn
//!   last line is ignored; a fresh start removes the file, a resume
//!   appends to it, a merge joins the shards'.
//! - `verdict.json`, `junit.xml`, `summary.*`: the reports, written when
//!   the runs are done; a fresh start removes those of an earlier campaign
//!   first, so that a run that stops early never leaves an old verdict
//!   beside its rows (a CI job reading `junit.xml` after a failed run finds
//!   none rather than a stale pass).
//!
//! # Resume
//! `--resume` continues from the union of what is durably recorded: the
//! rows of `runs.csv` (if a previous session finished) and those of
//! `runs.partial.csv`. Every recorded row must be a run of this plan with
//! this plan's seed and parameters (a row of another spec is refused, with
//! or without a manifest); a run recorded twice must have been recorded
//! identically. A fresh start (no `--resume`) removes an old `runs.csv`
//! first, so that a later resume never mixes it in.
//!
//! # Faults
//! A failed flight is a row. A fault of the environment
//! ([`super::EnvironmentFault`] from the evaluator, or a write error of the
//! CSV) starts no further run, keeps the rows completed so far, and returns
//! [`CampaignError::Environment`] (a non-zero exit): the runs it hit stay
//! undone for `--resume`.
//!
//! # Size checks before anything is written
//! The spec's run count is bounded arithmetically by its validation
//! ([`super::spec::MAX_RUNS`]); `--threads` by [`MAX_THREADS_PER_CORE`]
//! times the cores; the thread pool is built before the folder is touched.
//!
//! # Determinism
//! A row depends only on the spec and the run index (the plan and the
//! per-run seeds are computed before any thread starts, and evaluators are
//! deterministic), and floats are written in shortest round-trip form, so
//! `runs.csv` is byte-identical for any thread count, any interruption and
//! resume, and any sharding followed by `merge`.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use super::files::{FINAL_CSV, MANIFEST, PARTIAL_CSV, RUN_TIMES_CSV, SPEC_COPY};
use super::lock::FolderLock;
use super::plan::expand;
use super::provenance::Provenance;
use super::run::times::read_run_times;
use super::run::{FailureKind, RunFailure, RunOutcome, RunParams, RunRecord};
use super::spec::{read_spec_file, sha256_hex128, CampaignSpec};
use super::{CampaignError, EnvironmentFault};
use crate::report::{
    create_output_dir, remove_stale_temp_files, write_atomic, write_csv_atomic_with_header,
    write_json_atomic, CsvAppender, Progress, ProgressMode, ReportError,
};
/// The reports a finished campaign writes (removed at a fresh start).
pub const REPORT_FILES: [&str; 7] = [
    super::files::VERDICT_JSON,
    super::files::JUNIT_XML,
    "summary.json",
    "summary.md",
    "report.html",
    super::files::ROBUSTNESS_CSV,
    super::files::SEARCH_JSON,
];

/// Computes one run. Implementations must be deterministic functions of the
/// parameters (including `params.seed`), so campaigns are bit-identical
/// whatever the thread count.
pub trait RunEvaluator: Sync {
    /// Short name (CSV manifest, error messages).
    fn name(&self) -> &'static str;

    /// Rejects spec features this evaluator cannot honour (up front, before
    /// anything is written). The default accepts everything.
    ///
    /// # Errors
    /// [`CampaignError::Unsupported`] naming the field.
    fn check(&self, _spec: &CampaignSpec, _file: &str) -> Result<(), CampaignError> {
        Ok(())
    }

    /// What besides the spec determines this evaluator's rows (JSBSim
    /// version, aircraft files), read once when a campaign starts and again
    /// when it ends (files changed meanwhile stop it). The default: this
    /// program only.
    ///
    /// # Errors
    /// An [`EnvironmentFault`] when the inputs cannot be read.
    fn provenance(&self) -> Result<Provenance, EnvironmentFault> {
        Ok(Provenance::program_only())
    }

    /// Work the runs of `runs` share, done once before any of them starts
    /// (on the campaign's thread pool), so that no run waits for another:
    /// the flight evaluator's trim points and linearisations of the
    /// conditions several runs fly. It must not change any run's outcome.
    /// The default does nothing.
    fn prepare(&self, _runs: &[&RunParams]) {}

    /// Flies and measures one run: `Ok` with the outcome of the flight
    /// (successful or failed), `Err` for a fault of the environment (the run
    /// could not be flown here and now). Never panics on purpose; a panic is
    /// still caught by the executor and recorded as a failed run.
    ///
    /// # Errors
    /// [`EnvironmentFault`] naming what is missing or unwritable.
    fn evaluate(&self, params: &RunParams) -> Result<RunOutcome, EnvironmentFault>;
}

/// Removes `dir/name` if it is there.
fn remove_if_present(dir: &Path, name: &str) -> Result<(), CampaignError> {
    let path = dir.join(name);
    match std::fs::remove_file(&path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(ReportError::Io {
            op: "remove the old",
            path,
            source,
        }
        .into()),
    }
}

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

/// Worker threads allowed per core (`--threads` beyond this multiple of
/// [`std::thread::available_parallelism`] is refused): a run is CPU-bound,
/// so more threads than cores only add memory (a JSBSim executive and a
/// stack each) and switching; 4x leaves room for hyper-threads and I/O.
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The worker-thread count for `--threads` (`None`: one per core), checked
/// arithmetically before any thread is started.
///
/// # Errors
/// [`CampaignError::Threads`] for 0 or more than [`MAX_THREADS_PER_CORE`]
/// per core.
pub fn thread_count(requested: Option<usize>) -> Result<usize, CampaignError> {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let Some(n) = requested else {
        return Ok(cores);
    };
    let max = cores.saturating_mul(MAX_THREADS_PER_CORE);
    if n == 0 {
        return Err(CampaignError::Threads {
            requested: n,
            message: "must be at least 1".into(),
        });
    }
    if n > max {
        return Err(CampaignError::Threads {
            requested: n,
            message: format!(
                "at most {max} ({MAX_THREADS_PER_CORE} per core, {cores} cores available to this process)"
            ),
        });
    }
    Ok(n)
}

/// How to execute a campaign.
#[derive(Debug, Clone, Default)]
pub struct ExecOptions {
    /// Worker threads (`None`: one per core; see [`thread_count`]).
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
    /// Fingerprint (hex) of the spec and the provenance together: folders
    /// of one campaign, flown by one program on one set of aircraft files,
    /// have equal fingerprints.
    pub fingerprint: String,
    /// Fingerprint (hex) of the parsed spec alone.
    #[serde(default)]
    pub spec_fingerprint: String,
    /// Program, JSBSim and aircraft files the rows were computed with.
    #[serde(default)]
    pub provenance: Provenance,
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
    /// The spec file the campaign was run from (absolute), recorded when
    /// the spec names files relative to it (`vehicle = "FILE"`, `aircraft
    /// = "DIR"`), so that `merge` resolves them as the shards did. Not in
    /// the fingerprint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec_file: Option<String>,
}

impl Manifest {
    fn for_spec(
        spec: &CampaignSpec,
        evaluator: &str,
        provenance: Provenance,
        shard: Option<Shard>,
        runs: u64,
    ) -> Self {
        let spec_fp = spec.fingerprint();
        let mut bytes = spec_fp.as_bytes().to_vec();
        bytes.push(0);
        bytes.extend_from_slice(&provenance.fingerprint_bytes());
        Self {
            name: spec.name.clone(),
            fingerprint: sha256_hex128(&bytes),
            spec_fingerprint: spec_fp,
            provenance,
            evaluator: evaluator.to_string(),
            total_runs: spec.total_runs() as u64,
            shard,
            runs,
            complete: false,
            spec_file: None,
        }
    }

    /// Why the rows of a folder with manifest `other` cannot be mixed with
    /// rows of this one (another spec, evaluator or provenance), or `None`.
    /// Shards are not compared (merge mixes shards on purpose).
    pub fn mismatch(&self, other: &Manifest) -> Option<String> {
        if self.spec_fingerprint.is_empty() != other.spec_fingerprint.is_empty() {
            return Some(
                "one manifest was written by an older imcpitch that recorded no provenance".into(),
            );
        }
        if self.spec_fingerprint != other.spec_fingerprint || self.name != other.name {
            return Some(format!(
                "campaign {:?} (spec {}) vs {:?} (spec {})",
                self.name, self.spec_fingerprint, other.name, other.spec_fingerprint
            ));
        }
        if self.evaluator != other.evaluator {
            return Some(format!(
                "evaluator {} vs {}",
                self.evaluator, other.evaluator
            ));
        }
        if let Some(d) = self.provenance.difference(&other.provenance) {
            return Some(d);
        }
        if self.fingerprint != other.fingerprint || self.total_runs != other.total_runs {
            return Some(format!(
                "fingerprint {} vs {}",
                self.fingerprint, other.fingerprint
            ));
        }
        None
    }

    /// Reads `dir/manifest.json` (`None` if absent).
    ///
    /// # Errors
    /// [`CampaignError::Mismatch`] if it exists but cannot be read or parsed.
    pub fn read(dir: &Path) -> Result<Option<Self>, CampaignError> {
        let path = dir.join(MANIFEST);
        match crate::report::read_text(&path).map(String::into_bytes) {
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
    /// CPU time of this session's runs per phase, summed over the threads
    /// ([`crate::profile`]).
    pub phases: crate::profile::PhaseTimes,
    /// The process's CPU time over this session's runs, s (the phases and
    /// everything else: set-up of each run, bookkeeping).
    pub cpu_s: f64,
    /// The final CSV.
    pub csv: PathBuf,
    /// The folder's lock, held until this outcome is dropped: write the
    /// reports into the folder before dropping it. Its
    /// [`FolderLock::stale`] is the record of a previous writer that died
    /// holding it (for a warning).
    pub lock: FolderLock,
}

/// The provenance from the evaluator, a fault of it being an environment
/// fault before the first run.
fn provenance_of<E: RunEvaluator>(evaluator: &E) -> Result<Provenance, CampaignError> {
    evaluator
        .provenance()
        .map_err(|fault| CampaignError::Environment { run: None, fault })
}

/// The largest `runs.csv` read: 8 KiB a row for the largest campaign
/// ([`super::spec::MAX_RUNS`]).
const MAX_CSV_BYTES: u64 = 8192 * super::spec::MAX_RUNS as u64;

/// Reads the rows of a CSV written by this module, read-only.
fn read_rows(path: &Path) -> Result<Vec<RunRecord>, CampaignError> {
    let csv_err = |source| ReportError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let bytes = crate::report::read_limited(path, MAX_CSV_BYTES)?;
    let mut rdr = csv::Reader::from_reader(bytes.as_slice());
    let mut rows = Vec::new();
    for r in rdr.deserialize::<RunRecord>() {
        rows.push(r.map_err(csv_err)?);
    }
    Ok(rows)
}

/// The first parameter in which a recorded row differs from the plan's
/// run, as `field: recorded X, planned Y`.
fn plan_difference(recorded: &RunParams, planned: &RunParams) -> Option<String> {
    if recorded == planned {
        return None;
    }
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) = (
        serde_json::to_value(recorded),
        serde_json::to_value(planned),
    ) else {
        return Some("parameters differ".into());
    };
    a.iter()
        .find(|(k, v)| b.get(*k) != Some(*v))
        .map(|(k, v)| {
            format!(
                "{k} is {v} in the file, {} in the plan",
                b.get(k)
                    .map_or_else(|| "absent".into(), ToString::to_string)
            )
        })
        .or_else(|| Some("parameters differ".into()))
}

/// A row's CSV bytes, to compare two recordings of one run (NaN-safe).
fn row_bytes(r: &RunRecord) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let _ = w.serialize(r);
    w.into_inner().unwrap_or_default()
}

/// Adds the rows of `file` to `done`, checking each against the plan and
/// against an earlier recording of the same run.
fn add_recorded(
    done: &mut BTreeMap<u64, RunRecord>,
    rows: Vec<RunRecord>,
    file: &Path,
    plan: &BTreeMap<u64, &RunParams>,
) -> Result<(), CampaignError> {
    let mismatch = |message: String| CampaignError::Mismatch {
        path: file.to_path_buf(),
        message,
    };
    for r in rows {
        let Some(planned) = plan.get(&r.index) else {
            return Err(mismatch(format!(
                "holds run {}, which is not in this plan: rows of another campaign or shard, refusing to mix",
                r.index
            )));
        };
        if let Some(d) = plan_difference(&r.params(), planned) {
            return Err(mismatch(format!(
                "the row of run {}: {d}: rows of another campaign, refusing to mix",
                r.index
            )));
        }
        match done.get(&r.index) {
            Some(prev) if row_bytes(prev) != row_bytes(&r) => {
                return Err(mismatch(format!(
                    "run {} is recorded twice with different results: refusing to mix",
                    r.index
                )));
            }
            Some(_) => {}
            None => {
                done.insert(r.index, r);
            }
        }
    }
    Ok(())
}

/// Runs (or resumes) a campaign into `out_dir`. The spec must have been
/// validated ([`CampaignSpec::from_toml`]); the evaluator's [`check`] is run
/// here before anything is written.
///
/// Order: evaluator check, thread count, thread pool, provenance (reads
/// the aircraft files), then the folder: created, locked, stale temporary
/// files removed, recorded rows read (resume) or an old `runs.csv` removed
/// (fresh start), manifest written, runs flown.
///
/// [`check`]: RunEvaluator::check
///
/// # Errors
/// [`CampaignError::Unsupported`] from the evaluator check and
/// [`CampaignError::Threads`] (nothing written); [`CampaignError::Locked`]
/// when another writer holds the folder; [`CampaignError::Mismatch`] when
/// resuming a folder of another campaign or provenance, or when recorded
/// rows do not match the plan; [`CampaignError::Environment`] when the
/// evaluator met a fault of the environment (runs left undone);
/// [`CampaignError::Aborted`] when the abort hook fired; report errors.
pub fn run_campaign<E: RunEvaluator>(
    spec: &CampaignSpec,
    spec_text: &str,
    file: &str,
    evaluator: &E,
    out_dir: &Path,
    opts: &ExecOptions,
) -> Result<ExecOutcome, CampaignError> {
    run_plan(
        spec,
        spec_text,
        file,
        evaluator,
        out_dir,
        opts,
        expand(spec),
    )
}

/// The batch interface of the executor: runs (or resumes) the runs `full`
/// of `spec` into `out_dir` exactly as [`run_campaign`] runs the spec's own
/// plan (threads, streaming, resume, shard filter, the final `runs.csv`
/// with every recorded run of `full`). A search ([`super::search`]) calls
/// it once per batch with every run asked so far and `resume` set after
/// the first: the rows already recorded are read back, only the new runs
/// are flown. `full` must be ordered by index, indices unique, each run's
/// seed [`super::run::run_seed`] of its index.
///
/// # Errors
/// As [`run_campaign`].
pub fn run_plan<E: RunEvaluator>(
    spec: &CampaignSpec,
    spec_text: &str,
    file: &str,
    evaluator: &E,
    out_dir: &Path,
    opts: &ExecOptions,
    full: Vec<RunParams>,
) -> Result<ExecOutcome, CampaignError> {
    evaluator.check(spec, file)?;
    let threads = thread_count(opts.threads)?;
    let template = full
        .first()
        .map(|p| RunRecord::new(p, RunOutcome::default()))
        .ok_or_else(|| CampaignError::Spec {
            file: file.to_string(),
            field: "dispersions".into(),
            message: "the campaign expands to no run".into(),
        })?;
    let plan: Vec<RunParams> = full
        .into_iter()
        .filter(|p| opts.shard.is_none_or(|s| s.contains(p.index)))
        .collect();
    let threads = threads.min(plan.len()).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("campaign-{i}"))
        .build()
        .map_err(|e| CampaignError::ThreadPool {
            threads,
            message: e.to_string(),
        })?;
    let provenance = provenance_of(evaluator)?;
    let mut manifest = Manifest::for_spec(
        spec,
        evaluator.name(),
        provenance,
        opts.shard,
        plan.len() as u64,
    );
    let names_files = matches!(spec.vehicle, Some(super::spec::VehicleSource::File(_)))
        || spec.aircraft.is_some();
    if names_files {
        manifest.spec_file = std::fs::canonicalize(file)
            .ok()
            .map(|p| p.display().to_string());
    }

    create_output_dir(out_dir)?;
    let lock = FolderLock::acquire(out_dir, "campaign")?;
    remove_stale_temp_files(out_dir)?;
    let partial = out_dir.join(PARTIAL_CSV);
    let final_csv = out_dir.join(FINAL_CSV);
    let by_index: BTreeMap<u64, &RunParams> = plan.iter().map(|p| (p.index, p)).collect();

    let (appender, mut records) = if opts.resume {
        if let Some(old) = Manifest::read(out_dir)? {
            let differs = manifest
                .mismatch(&old)
                .or_else(|| (old.shard != manifest.shard).then(|| "another shard".to_string()));
            if let Some(d) = differs {
                return Err(CampaignError::Mismatch {
                    path: out_dir.join(MANIFEST),
                    message: format!(
                        "holds campaign {:?} (shard {}), this is {:?} (shard {}): {d}: refusing to resume",
                        old.name,
                        shard_label(old.shard),
                        manifest.name,
                        shard_label(manifest.shard)
                    ),
                });
            }
        }
        // The union of what is durably recorded: a finished runs.csv and
        // the partial rows (any of them may be missing or short).
        let mut done = BTreeMap::new();
        if final_csv.exists() {
            add_recorded(&mut done, read_rows(&final_csv)?, &final_csv, &by_index)?;
        }
        let (app, rows) = CsvAppender::open_resume::<RunRecord>(&partial)?;
        add_recorded(&mut done, rows, &partial, &by_index)?;
        (app, done.into_values().collect::<Vec<_>>())
    } else {
        // A fresh start: an old result must not be mixed in by a later
        // resume of this campaign, and its reports (a verdict above all)
        // must not outlive it.
        remove_if_present(out_dir, FINAL_CSV)?;
        remove_if_present(out_dir, RUN_TIMES_CSV)?;
        for f in REPORT_FILES {
            remove_if_present(out_dir, f)?;
        }
        (CsvAppender::create(&partial)?, Vec::new())
    };
    let times_path = out_dir.join(RUN_TIMES_CSV);
    let times = crate::report::open_append_no_follow(&times_path)?;
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    write_atomic(out_dir.join(SPEC_COPY), spec_text.as_bytes())?;

    let todo: Vec<&RunParams> = {
        let recorded: std::collections::BTreeSet<u64> = records.iter().map(|r| r.index).collect();
        plan.iter()
            .filter(|p| !recorded.contains(&p.index))
            .collect()
    };
    let label = match opts.shard {
        Some(k) => format!("campaign {} shard {k}", spec.name),
        None => format!("campaign {}", spec.name),
    };
    let bar = Progress::start(
        label,
        "runs",
        plan.len() as u64,
        records.len() as u64,
        opts.progress,
    );
    let appender = Mutex::new((appender, Vec::<RunRecord>::with_capacity(todo.len()), times));
    // `halt`: start no further run (a fault); `killed`: also drop rows in
    // flight (the abort hook imitates a kill).
    let halt = AtomicBool::new(false);
    let killed = AtomicBool::new(false);
    let written = AtomicUsize::new(0);
    let first_error: Mutex<Option<CampaignError>> = Mutex::new(None);
    let keep_first = |e: CampaignError| {
        halt.store(true, Ordering::Release);
        if let Ok(mut fe) = first_error.lock() {
            fe.get_or_insert(e);
        }
    };
    let t0 = std::time::Instant::now();
    let cpu0 = crate::profile::process_cpu_s();
    let phases = Mutex::new(crate::profile::PhaseTimes::default());
    let add_phases = |t: crate::profile::PhaseTimes| {
        let mut g = phases.lock().unwrap_or_else(|p| p.into_inner());
        g.add(&t);
    };

    pool.install(|| {
        evaluator.prepare(&todo);
        todo.par_iter().with_max_len(1).for_each(|p| {
            if halt.load(Ordering::Acquire) {
                return;
            }
            let started = std::time::Instant::now();
            let outcome =
                catch_unwind(AssertUnwindSafe(|| evaluator.evaluate(p))).unwrap_or_else(|panic| {
                    let msg = panic
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| panic.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".into());
                    Ok(RunOutcome::failed(RunFailure::new(
                        FailureKind::Panic,
                        format!("panic in evaluator: {msg}"),
                    )))
                });
            let outcome = match outcome {
                Ok(o) => o,
                Err(fault) => {
                    keep_first(CampaignError::Environment {
                        run: Some(p.index),
                        fault,
                    });
                    return;
                }
            };
            let wall_s = started.elapsed().as_secs_f64();
            add_phases(crate::profile::take());
            let record = RunRecord::new(p, outcome);
            let mut guard = match appender.lock() {
                Ok(g) => g,
                Err(poisoned) => poisoned.into_inner(),
            };
            if killed.load(Ordering::Acquire) {
                return; // killed: in-flight rows are lost, as in a crash
            }
            if let Err(e) = guard.0.append(&record) {
                keep_first(e.into());
                return;
            }
            // The run's time (not a result: a lost line costs a zero in
            // junit.xml, never a run).
            {
                use std::io::Write as _;
                let _ = writeln!(guard.2, "{},{wall_s:.6}", record.index);
            }
            let record_ok = record.ok();
            guard.1.push(record);
            let n = written.fetch_add(1, Ordering::AcqRel) + 1;
            if n.is_multiple_of(RETURN_FREE_HEAP_EVERY) {
                return_free_heap();
            }
            bar.inc(!record_ok);
            if opts.abort_after.is_some_and(|a| n >= a) {
                killed.store(true, Ordering::Release);
                halt.store(true, Ordering::Release);
            }
        });
    });
    // What the threads did outside a run (the shared preparation).
    for t in pool.broadcast(|_| crate::profile::take()) {
        add_phases(t);
    }
    bar.finish();
    let wall_s = t0.elapsed().as_secs_f64();
    let cpu_s = crate::profile::process_cpu_s() - cpu0;
    let phases = phases.into_inner().unwrap_or_else(|p| p.into_inner());
    let (mut appender, new_rows, times) = appender.into_inner().unwrap_or_else(|p| p.into_inner());
    let _ = times.sync_all();
    drop(times);
    let synced = appender.sync();
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    synced?;
    let computed = new_rows.len();
    if killed.load(Ordering::Acquire) && records.len() + computed < plan.len() {
        return Err(CampaignError::Aborted { done: computed });
    }
    drop(appender);
    // Inputs that changed while the runs were flown (match-aircraft
    // rewriting aircraft/ in place) would leave rows of two aircraft.
    let now = provenance_of(evaluator)?;
    if let Some(d) = manifest.provenance.difference(&now) {
        return Err(CampaignError::Mismatch {
            path: out_dir.join(MANIFEST),
            message: format!(
                "the inputs changed while the campaign ran (recorded at the start vs now: {d}): its rows may mix them; run it again without --resume"
            ),
        });
    }
    // A fresh start takes the new rows as they are: extending an empty
    // vector would hold every row twice at the peak.
    if records.is_empty() {
        records = new_rows;
    } else {
        records.extend(new_rows);
    }
    records.sort_by_key(|r| r.index);
    write_csv_atomic_with_header(&final_csv, &records, &template)?;
    let _ = std::fs::remove_file(&partial);
    manifest.complete = true;
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    Ok(ExecOutcome {
        records,
        computed,
        wall_s,
        threads,
        phases,
        cpu_s,
        csv: final_csv,
        lock,
    })
}

/// Runs between two [`return_free_heap`] calls.
const RETURN_FREE_HEAP_EVERY: usize = 64;

/// Hands the heap's free pages back to the system (glibc's `malloc_trim`,
/// which also releases free pages inside the heap, not only at its top).
/// A run's flights and probes allocate and free megabytes in each worker
/// thread's arena, and glibc keeps freed pages inside a heap: without it a
/// random-delay campaign of 1,200 runs on the linear plant peaked at
/// 35-46 MB of resident set for 10 MB of Rust heap (`scripts/bench-scale.sh`;
/// docs/findings/2026-12-24-campaign-cost-and-scale.md). Elsewhere than
/// glibc, nothing.
fn return_free_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only walks glibc's own arenas; no pointer of ours
    // is involved.
    unsafe {
        libc::malloc_trim(0);
    }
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
    let rows = read_rows(&path)?;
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

/// A path made absolute and free of `.`/`..`/symlinks as far as it exists
/// (the missing tail is appended), to compare output and input folders.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    match (path.parent(), path.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            };
            resolved(parent).join(name)
        }
        _ => path.to_path_buf(),
    }
}

/// A merged campaign.
#[derive(Debug)]
pub struct MergeOutcome {
    /// The campaign's spec text (from the first shard's copy).
    pub spec_text: String,
    /// Every run, ordered by index.
    pub records: Vec<RunRecord>,
    /// The output folder's lock, held until this outcome is dropped (write
    /// the reports before).
    pub lock: FolderLock,
}

/// Merges finished shard folders into `out_dir`: checks they are shards of
/// one campaign (same fingerprint, evaluator and provenance, same N, every
/// k exactly once), that together they hold every run exactly once, that
/// every row is the run of `spec`'s plan of its index (its seed and
/// parameters, as `--resume` checks), and writes the index-ordered
/// `runs.csv`, the run times, the manifest and the spec copy, holding
/// `out_dir`'s lock. `spec` is the shards' spec as resolved for their runs
/// (its vehicle's nominal values in its default axes).
///
/// # Errors
/// [`CampaignError::Merge`] / [`CampaignError::Mismatch`] naming the problem
/// (`out_dir` one of the shard folders included, a row not in the plan);
/// [`CampaignError::Locked`].
pub fn merge_shards(
    dirs: &[PathBuf],
    out_dir: &Path,
    spec: &CampaignSpec,
) -> Result<MergeOutcome, CampaignError> {
    if dirs.is_empty() {
        return Err(CampaignError::Merge("no shard folders given".into()));
    }
    let out_resolved = resolved(out_dir);
    if let Some(d) = dirs.iter().find(|d| resolved(d) == out_resolved) {
        return Err(CampaignError::Merge(format!(
            "--out {} is one of the shard folders ({}): merging would overwrite its rows; choose another folder",
            out_dir.display(),
            d.display()
        )));
    }
    let mut first: Option<Manifest> = None;
    let mut ks = std::collections::BTreeSet::new();
    let mut all = Vec::new();
    for d in dirs {
        let (m, rows) = read_finished(d)?;
        let shard = m.shard.unwrap_or(Shard { k: 0, n: 1 });
        if let Some(f) = &first {
            if let Some(diff) = f.mismatch(&m) {
                return Err(CampaignError::Merge(format!(
                    "{} and {} are not shards of one campaign flown with the same inputs: {diff} (refusing to mix)",
                    dirs[0].display(),
                    d.display(),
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
    // Every row must be its index's run of the plan (a shard folder whose
    // rows were edited, or of another spec with the same name, is refused
    // as --resume refuses it).
    let plan = expand(spec);
    let by_index: BTreeMap<u64, &RunParams> = plan.iter().map(|p| (p.index, p)).collect();
    for r in &all {
        let planned = by_index.get(&r.index).ok_or_else(|| {
            CampaignError::Merge(format!(
                "run {} is not in the plan of the shards' spec ({} runs): refusing to merge it",
                r.index,
                plan.len()
            ))
        })?;
        if let Some(d) = plan_difference(&r.params(), planned) {
            return Err(CampaignError::Merge(format!(
                "the row of run {}: {d}: not a run of the shards' spec, refusing to merge it",
                r.index
            )));
        }
    }
    let spec_text = read_spec_file(&dirs[0].join(SPEC_COPY))?;
    create_output_dir(out_dir)?;
    let lock = FolderLock::acquire(out_dir, "merge")?;
    remove_stale_temp_files(out_dir)?;
    let template = all
        .first()
        .cloned()
        .ok_or_else(|| CampaignError::Merge("the shards hold no run".into()))?;
    write_csv_atomic_with_header(out_dir.join(FINAL_CSV), &all, &template)?;
    let _ = std::fs::remove_file(out_dir.join(PARTIAL_CSV));
    // The shards' run times, joined (a run's own shard holds its time).
    let mut times = String::new();
    for d in dirs {
        for (i, t) in read_run_times(d) {
            times.push_str(&format!("{i},{t:.6}\n"));
        }
    }
    write_atomic(out_dir.join(RUN_TIMES_CSV), times.as_bytes())?;
    write_atomic(out_dir.join(SPEC_COPY), spec_text.as_bytes())?;
    let manifest = Manifest {
        shard: None,
        runs: first.total_runs,
        complete: true,
        ..first
    };
    write_json_atomic(out_dir.join(MANIFEST), &manifest)?;
    Ok(MergeOutcome {
        spec_text,
        records: all,
        lock,
    })
}

/// The rows recorded in `out_dir` by index: a finished `runs.csv` and the
/// committed rows of `runs.partial.csv` (up to its last complete line),
/// read-only and unchecked (missing files give none). The executor checks
/// them against its plan when it resumes ([`run_plan`]); a search reads
/// them to replay the batches it recorded before an interruption without
/// flying them again ([`super::search::run_search`]).
///
/// # Errors
/// Report errors naming the file (unreadable, a row that does not parse).
pub fn read_recorded(out_dir: &Path) -> Result<BTreeMap<u64, RunRecord>, CampaignError> {
    let mut done = BTreeMap::new();
    let final_csv = out_dir.join(FINAL_CSV);
    if final_csv.exists() {
        for r in read_rows(&final_csv)? {
            done.insert(r.index, r);
        }
    }
    let partial = out_dir.join(PARTIAL_CSV);
    if partial.exists() {
        let bytes = crate::report::read_limited(&partial, MAX_CSV_BYTES)?;
        let committed = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let mut rdr = csv::Reader::from_reader(&bytes[..committed]);
        for r in rdr.deserialize::<RunRecord>() {
            let r = r.map_err(|source| ReportError::Csv {
                path: partial.clone(),
                source,
            })?;
            done.entry(r.index).or_insert(r);
        }
    }
    Ok(done)
}
