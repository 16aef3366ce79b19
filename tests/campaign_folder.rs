//! Issue 13: campaign folders that survive real clusters. One writer at a
//! time, size checks before allocating, environment faults that stop the
//! campaign (and are flown by `--resume`), a verified per-user dispersion
//! cache, resume from the union of what is recorded, provenance that covers
//! the aircraft files, validation that agrees with the evaluator, and the
//! small ones (stale temporary files, atomic result sets, merge into one of
//! its inputs, empty shards, match-aircraft's scratch folder).
//!
//! Executor tests use a cheap deterministic evaluator (no JSBSim); the
//! tests through the binary fly the linear plant, and the JSBSim plant
//! where the aircraft files are the point (short flights, margins off).

use crate::util;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use imcpitch::campaign::exec::{FINAL_CSV, MANIFEST, PARTIAL_CSV};
use imcpitch::campaign::run::{FailureKind, RunFailure};
use imcpitch::campaign::{
    merge_shards, run_campaign, CampaignError, CampaignSpec, EnvironmentFault, ExecOptions,
    FolderLock, Provenance, RunEvaluator, RunOutcome, RunParams, Shard,
};

// ---- an analytic evaluator -----------------------------------------------

/// A deterministic stand-in for the flight evaluator: the outcome is a
/// function of the run's parameters and seed. Runs whose index is
/// `3 (mod 5)` need "the aircraft": while `aircraft` is false they meet an
/// environment fault. `aircraft_sha256` is its provenance.
struct Loop {
    aircraft: AtomicBool,
    aircraft_sha256: Option<String>,
}

impl Loop {
    fn new() -> Self {
        Self {
            aircraft: AtomicBool::new(true),
            aircraft_sha256: None,
        }
    }
}

impl RunEvaluator for Loop {
    fn name(&self) -> &'static str {
        "analytic-r13"
    }

    fn provenance(&self) -> Result<Provenance, EnvironmentFault> {
        Ok(Provenance {
            aircraft_sha256: self.aircraft_sha256.clone(),
            ..Provenance::program_only()
        })
    }

    fn evaluate(&self, p: &RunParams) -> Result<RunOutcome, EnvironmentFault> {
        if p.index % 5 == 3 && !self.aircraft.load(Ordering::SeqCst) {
            return Err(EnvironmentFault::new(
                "cannot read /nowhere/aircraft/imcwing-identified/imcwing-identified.xml: No such file or directory",
            ));
        }
        if p.delay_s > 0.14 {
            return Ok(RunOutcome::failed(RunFailure::new(
                FailureKind::PitchRateRunaway,
                "pitch-rate runaway",
            )));
        }
        let k = p.speed_m_s / 6.0;
        Ok(RunOutcome {
            ts_s: 4.0 / k + (p.seed % 1000) as f64 * 1e-4,
            plant_steps: 1000,
            ..RunOutcome::default()
        })
    }
}

const SPEC: &str = r#"
name = "r13"
seed = 5
sampling = "grid"
schemes = ["imc-i", "imc-s"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = { min = 12.0, max = 24.0, points = 4 }
delay_s = { values = [0.05, 0.1, 0.15] }
"#;

fn spec_of(text: &str) -> CampaignSpec {
    CampaignSpec::from_toml(text, "r13.toml").expect("test spec is valid")
}

fn go(text: &str, eval: &Loop, dir: &Path, opts: ExecOptions) -> Result<Vec<u8>, CampaignError> {
    let out = run_campaign(&spec_of(text), text, "r13.toml", eval, dir, &opts)?;
    Ok(std::fs::read(&out.csv).expect("runs.csv exists"))
}

fn opts(threads: usize) -> ExecOptions {
    ExecOptions {
        threads: Some(threads),
        ..Default::default()
    }
}

fn resume(threads: usize) -> ExecOptions {
    ExecOptions {
        resume: true,
        ..opts(threads)
    }
}

fn lines(path: &Path) -> usize {
    std::fs::read(path)
        .map(|b| b.iter().filter(|&&c| c == b'\n').count())
        .unwrap_or(0)
}

// ---- through the binary --------------------------------------------------

fn campaign_cmd(spec: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = util::bin();
    c.args([
        "campaign",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-progress",
    ])
    .args(extra);
    c
}

fn ok(o: Output, what: &str) -> Output {
    assert!(
        o.status.success(),
        "{what} failed ({:?}): {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The real IMC-i autopilot on the linear plant, 24 runs with margins: a
/// few seconds, long enough to be caught running.
const LINEAR_SPEC: &str = r#"
name = "r13-linear"
seed = 7
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
delay_s = { min = 0.04, max = 0.1, points = 12 }
noise_q_rad_s = { values = [0.0, 0.002] }
[margins]
enabled = true
probe_duration_s = 5.0
gain_iterations = 3
delay_iterations = 3
frequency_points = 3
"#;

/// Spawns a campaign and waits until it has committed `rows` rows.
fn spawn_until_rows(spec: &Path, out: &Path, rows: usize) -> Child {
    let mut child = campaign_cmd(spec, out, &["--threads", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = out.join(PARTIAL_CSV);
    let t0 = Instant::now();
    while lines(&partial) < 1 + rows {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the campaign finished before it was caught running"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "no row after 300 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child
}

// ---- 1. one writer at a time ---------------------------------------------

/// r13 item 1: a second campaign on a folder that a running campaign
/// writes (fresh or `--resume`) is refused, naming the holder, and the
/// first one's result is the uninterrupted one. (Before: both wrote
/// `runs.partial.csv`, interleaving rows.)
#[test]
// Regression test from issue 13.
fn second_writer_on_a_running_folder_is_refused_naming_the_holder() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let reference = tmp.path().join("reference");
    ok(
        campaign_cmd(&spec, &reference, &["--threads", "2"])
            .output()
            .unwrap(),
        "reference",
    );
    let busy = tmp.path().join("busy");
    let mut first = spawn_until_rows(&spec, &busy, 1);
    for extra in [&[][..], &["--resume"][..]] {
        let o = campaign_cmd(&spec, &busy, extra).output().unwrap();
        let e = util::stderr(&o);
        assert!(!o.status.success(), "second writer {extra:?} ran: {e}");
        assert!(
            e.contains(&format!("pid {}", first.id())) && e.contains("in use"),
            "second writer {extra:?}: {e}"
        );
    }
    assert!(first.wait().unwrap().success(), "the first writer failed");
    assert_eq!(
        std::fs::read(busy.join(FINAL_CSV)).unwrap(),
        std::fs::read(reference.join(FINAL_CSV)).unwrap(),
        "the first writer's result was disturbed"
    );
}

/// r13 item 1: the same in one process (two threads): a folder whose lock
/// is held is refused before anything is read or written.
#[test]
// Regression test from issue 13.
fn locked_folder_is_refused_in_process() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("held");
    std::fs::create_dir_all(&dir).unwrap();
    let lock = FolderLock::acquire(&dir, "campaign").unwrap();
    let e = std::thread::scope(|s| {
        s.spawn(|| go(SPEC, &Loop::new(), &dir, opts(1)))
            .join()
            .unwrap()
    })
    .unwrap_err();
    assert!(matches!(e, CampaignError::Locked { .. }), "{e}");
    assert!(!dir.join(MANIFEST).exists() && !dir.join(PARTIAL_CSV).exists());
    drop(lock);
    go(SPEC, &Loop::new(), &dir, opts(1)).unwrap();
}

/// r13 item 1: a writer killed with SIGKILL leaves its record in the lock
/// file but not the lock; the resume takes it over and says so.
#[test]
// Regression test from issue 13.
fn stale_lock_of_a_killed_writer_is_taken_over_and_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let dir = tmp.path().join("killed");
    let mut child = spawn_until_rows(&spec, &dir, 1);
    let pid = child.id();
    child.kill().unwrap();
    let _ = child.wait();
    let o = ok(
        campaign_cmd(&spec, &dir, &["--resume", "--threads", "2"])
            .output()
            .unwrap(),
        "resume",
    );
    let e = util::stderr(&o);
    assert!(
        e.contains("took over the lock") && e.contains(&format!("pid {pid}")),
        "{e}"
    );
}

// ---- 2. sizes checked before allocating ------------------------------------

fn check(spec: &Path, extra: &[&str]) -> Output {
    util::bin()
        .args(["campaign", spec.to_str().unwrap(), "--check"])
        .args(extra)
        .output()
        .unwrap()
}

/// r13 item 2: `points = 4294967296` is refused by the run cap at once
/// (before: a 34 GB allocation and exit 134), and so is a grid whose
/// product overflows; `--check` included.
#[test]
// Regression test from issue 13.
fn points_typo_is_refused_before_allocating() {
    let tmp = tempfile::tempdir().unwrap();
    for points in ["100000000", "4294967296", "9223372036854775807"] {
        let text = LINEAR_SPEC.replace("points = 12", &format!("points = {points}"));
        let spec = util::write_spec(tmp.path(), "big.toml", &text);
        let t0 = Instant::now();
        let o = check(&spec, &[]);
        let e = util::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "points = {points}: {e}");
        assert!(e.contains("1000000 runs") && e.contains("big.toml"), "{e}");
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "points = {points} took {:?}",
            t0.elapsed()
        );
    }
}

/// r13 item 2: a spec file is read up to a bound (before: `campaign
/// /dev/zero` read until memory ran out).
#[test]
// Regression test from issue 13.
fn spec_file_size_is_bounded() {
    let tmp = tempfile::tempdir().unwrap();
    let big = tmp.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; (1 << 20) + 1]).unwrap();
    for spec in [big.as_path(), Path::new("/dev/zero")] {
        if !spec.exists() {
            continue;
        }
        let mut child = util::bin()
            .args(["campaign", spec.to_str().unwrap(), "--check"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if t0.elapsed() > Duration::from_secs(20) {
                let _ = child.kill();
                panic!("{} is still being read after 20 s", spec.display());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let o = child.wait_with_output().unwrap();
        let e = util::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains("larger than 1048576 bytes"), "{e}");
    }
}

/// r13 item 2: `--threads` beyond 4 per core is refused before anything is
/// started or written (before: 100000 started thousands of OS threads,
/// 18446744073709551615 aborted).
#[test]
// Regression test from issue 13.
fn thread_count_is_capped_before_any_thread_or_file() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let cores = std::thread::available_parallelism().unwrap().get();
    let over = (4 * cores + 1).to_string();
    for n in [over.as_str(), "100000", "18446744073709551615", "0"] {
        let out = tmp.path().join(format!("out-{n}"));
        let o = campaign_cmd(&spec, &out, &["--threads", n])
            .output()
            .unwrap();
        let e = util::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "--threads {n}: {e}");
        assert!(e.contains(&format!("--threads {n}")), "{e}");
        assert!(
            !out.exists(),
            "--threads {n}: the output folder was created"
        );
    }
    let ok_n = (4 * cores).to_string();
    let o = check(&spec, &["--threads", &ok_n]);
    assert!(o.status.success(), "{}", util::stderr(&o));
}

// ---- 3. environment faults -------------------------------------------------

/// r13 item 3: an environment fault stops the campaign with an error, the
/// runs it hit are not recorded as failed, and `--resume` after the fix
/// flies them: the result equals the uninterrupted campaign.
#[test]
// Regression test from issue 13.
fn environment_fault_stops_the_campaign_and_resume_flies_the_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = go(SPEC, &Loop::new(), &tmp.path().join("ref"), opts(2)).unwrap();
    let dir = tmp.path().join("faulty");
    let eval = Loop::new();
    eval.aircraft.store(false, Ordering::SeqCst);
    match go(SPEC, &eval, &dir, opts(1)) {
        Err(CampaignError::Environment {
            run: Some(3),
            fault,
        }) => {
            assert!(fault.message.contains("/nowhere/aircraft"), "{fault}");
        }
        other => panic!("expected an environment fault in run 3, got {other:?}"),
    }
    assert!(!dir.join(FINAL_CSV).exists());
    let partial = std::fs::read_to_string(dir.join(PARTIAL_CSV)).unwrap();
    assert_eq!(
        partial.lines().count(),
        1 + 3,
        "runs 0-2 recorded: {partial}"
    );
    assert!(
        !partial.contains("nowhere"),
        "a fault became a row: {partial}"
    );
    // Still broken: resume stops again, nothing recorded as failed.
    assert!(matches!(
        go(SPEC, &eval, &dir, resume(2)),
        Err(CampaignError::Environment { .. })
    ));
    eval.aircraft.store(true, Ordering::SeqCst);
    assert_eq!(go(SPEC, &eval, &dir, resume(2)).unwrap(), reference);
}

/// A small JSBSim campaign (2 runs, margins off, 2 s flights).
const JSBSIM_SPEC: &str = r#"
name = "r13-jsbsim"
seed = 3
sampling = "grid"
schemes = ["imc-i"]
plants = ["identified"]
[flight]
scenario = "small"
duration_s = 2.0
[dispersions]
mass_pct = { values = [0.0, 5.0] }
[margins]
enabled = false
"#;

/// r13 item 3: without the aircraft files (a copied binary, a node without
/// the source tree) the campaign exits non-zero naming them and writes no
/// row (before: every run a failed row and exit 0); once they are back,
/// `--resume` flies every run.
#[test]
// Regression test from issue 13.
fn missing_aircraft_root_exits_nonzero_and_resume_flies_the_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "jsb.toml", JSBSIM_SPEC);
    let cache = tmp.path().join("cache");
    let dir = tmp.path().join("c");
    let o = campaign_cmd(&spec, &dir, &["--threads", "1"])
        .env("IMCPITCH_AIRCRAFT_ROOT", tmp.path().join("no-such-root"))
        .env("IMCPITCH_DISPERSION_CACHE", &cache)
        .output()
        .unwrap();
    let e = util::stderr(&o);
    assert!(!o.status.success(), "exit 0 without aircraft files: {e}");
    assert!(
        e.contains("no-such-root") && e.contains("environment fault"),
        "{e}"
    );
    assert!(!dir.join(FINAL_CSV).exists());
    let o = ok(
        campaign_cmd(&spec, &dir, &["--threads", "1", "--resume"])
            .env("IMCPITCH_DISPERSION_CACHE", &cache)
            .output()
            .unwrap(),
        "resume with the aircraft files",
    );
    let csv = std::fs::read_to_string(dir.join(FINAL_CSV)).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2);
    assert!(!csv.contains(",failed,"), "{csv}\n{}", util::stderr(&o));
}

/// r13 items 3 and 4: a dispersion cache that cannot be written (here a
/// path below a regular file; as another user's folder would be) stops the
/// campaign non-zero with the dispersed run undone (before: a failed row
/// per dispersed run, exit 0); `--resume` with a usable cache flies it and
/// the result equals a campaign that never met the fault.
#[test]
// Regression test from issue 13.
fn unwritable_dispersion_cache_stops_and_resume_flies_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "jsb.toml", JSBSIM_SPEC);
    let good = tmp.path().join("cache");
    let reference = tmp.path().join("reference");
    ok(
        campaign_cmd(&spec, &reference, &["--threads", "1"])
            .env("IMCPITCH_DISPERSION_CACHE", &good)
            .output()
            .unwrap(),
        "reference",
    );
    let blocker = tmp.path().join("a-file");
    std::fs::write(&blocker, b"not a directory").unwrap();
    let dir = tmp.path().join("c");
    let o = campaign_cmd(&spec, &dir, &["--threads", "1"])
        .env("IMCPITCH_DISPERSION_CACHE", blocker.join("cache"))
        .output()
        .unwrap();
    let e = util::stderr(&o);
    assert!(!o.status.success(), "exit 0 with an unwritable cache: {e}");
    assert!(
        e.contains("environment fault in run 1") && e.contains("a-file"),
        "{e}"
    );
    let partial = std::fs::read_to_string(dir.join(PARTIAL_CSV)).unwrap();
    assert_eq!(
        partial.lines().count(),
        1 + 1,
        "only the nominal run: {partial}"
    );
    ok(
        campaign_cmd(&spec, &dir, &["--threads", "1", "--resume"])
            .env("IMCPITCH_DISPERSION_CACHE", tmp.path().join("cache2"))
            .output()
            .unwrap(),
        "resume",
    );
    assert_eq!(
        std::fs::read(dir.join(FINAL_CSV)).unwrap(),
        std::fs::read(reference.join(FINAL_CSV)).unwrap()
    );
}

// ---- 4. the dispersion cache -----------------------------------------------

/// r13 item 4: a cache entry edited after it was written (here `emptywt`,
/// which silently changed 44 of 45 rows of `mass-cg-iyy` before) or missing
/// a file is detected and rebuilt before reuse.
#[test]
// Regression test from issue 13.
fn tampered_dispersion_cache_entry_is_rebuilt() {
    use imcpitch::aircraft::dispersion::write_dispersed;
    use imcpitch::aircraft::{aircraft_root, MassDispersion, PlantHypothesis};
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache");
    let h = PlantHypothesis::Identified;
    let d = MassDispersion {
        mass_pct: 10.0,
        ..Default::default()
    };
    let first = write_dispersed(&aircraft_root(), h, &d, &cache).unwrap();
    let model = h.model_name();
    let xml = first.aircraft_dir.join(model).join(format!("{model}.xml"));
    let motor = first
        .aircraft_dir
        .join(model)
        .join("Engines")
        .join("imcwing_motor.xml");
    let good_xml = std::fs::read(&xml).unwrap();
    let good_motor = std::fs::read(&motor).unwrap();
    let text = String::from_utf8(good_xml.clone()).unwrap();
    let tag = "<emptywt unit=\"KG\">";
    let at = text.find(tag).unwrap() + tag.len();
    let tampered = format!(
        "{}2.5{}",
        &text[..at],
        &text[text[at..].find('<').unwrap() + at..]
    );
    assert_ne!(tampered.as_bytes(), good_xml.as_slice());
    std::fs::write(&xml, &tampered).unwrap();
    let again = write_dispersed(&aircraft_root(), h, &d, &cache).unwrap();
    assert_eq!(again.aircraft_dir, first.aircraft_dir);
    assert_eq!(
        std::fs::read(&xml).unwrap(),
        good_xml,
        "tampered entry reused"
    );
    std::fs::remove_file(&motor).unwrap();
    write_dispersed(&aircraft_root(), h, &d, &cache).unwrap();
    assert_eq!(
        std::fs::read(&motor).unwrap(),
        good_motor,
        "incomplete entry reused"
    );
    // Nothing left over beside the entry.
    let names: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

// ---- 5. resume from the union of what is recorded --------------------------

/// r13 item 5: a short `runs.partial.csv` beside a finished `runs.csv` (a
/// kill during the resume's own copy, a full disk, a fresh start that failed
/// at once) repeats nothing (before: every run missing from the partial was
/// flown again).
#[test]
// Regression test from issue 13.
fn short_partial_beside_a_finished_csv_repeats_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("done");
    let finished = go(SPEC, &Loop::new(), &dir, opts(2)).unwrap();
    let text = String::from_utf8(finished.clone()).unwrap();
    let header_and_two: String = text.lines().take(3).map(|l| format!("{l}\n")).collect();
    for short in ["", text.lines().next().unwrap(), header_and_two.as_str()] {
        std::fs::write(dir.join(PARTIAL_CSV), short).unwrap();
        let out = run_campaign(
            &spec_of(SPEC),
            SPEC,
            "r13.toml",
            &Loop::new(),
            &dir,
            &resume(2),
        )
        .unwrap();
        assert_eq!(out.computed, 0, "partial {short:?}: runs flown again");
        assert_eq!(std::fs::read(&out.csv).unwrap(), finished);
        assert!(!dir.join(PARTIAL_CSV).exists());
    }
}

/// r13 item 5 through the binary: the finished campaign plus a partial
/// holding only its header is resumed without flying a run.
#[test]
// Regression test from issue 13.
fn binary_resume_beside_a_finished_csv_flies_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let dir = tmp.path().join("done");
    ok(
        campaign_cmd(&spec, &dir, &["--threads", "2"])
            .output()
            .unwrap(),
        "campaign",
    );
    let finished = std::fs::read(dir.join(FINAL_CSV)).unwrap();
    let header = String::from_utf8(finished.clone())
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    std::fs::write(dir.join(PARTIAL_CSV), format!("{header}\n")).unwrap();
    let o = ok(
        campaign_cmd(&spec, &dir, &["--threads", "2", "--resume"])
            .output()
            .unwrap(),
        "resume",
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("This session: 0 runs"), "{stdout}");
    assert_eq!(std::fs::read(dir.join(FINAL_CSV)).unwrap(), finished);
}

// ---- 6. provenance -----------------------------------------------------------

/// r13 item 6 through the binary: rows of a `seed = 6` run, its manifest
/// deleted, are refused by a resume of the `seed = 5` spec.
#[test]
// Regression test from issue 13.
fn binary_resume_refuses_rows_of_another_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let six = util::write_spec(
        tmp.path(),
        "six.toml",
        &LINEAR_SPEC.replace("seed = 7", "seed = 6"),
    );
    let seven = util::write_spec(tmp.path(), "seven.toml", LINEAR_SPEC);
    let dir = tmp.path().join("mixed");
    let o = campaign_cmd(&six, &dir, &["--threads", "1", "--abort-after", "3"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert_eq!(lines(&dir.join(PARTIAL_CSV)), 1 + 3);
    std::fs::remove_file(dir.join(MANIFEST)).unwrap();
    let o = campaign_cmd(&seven, &dir, &["--threads", "1", "--resume"])
        .output()
        .unwrap();
    let e = util::stderr(&o);
    assert!(!o.status.success(), "foreign rows were kept: {e}");
    assert!(e.contains("seed") && e.contains("refusing to mix"), "{e}");
}

/// r13 item 6: rows recorded under another spec (here `seed = 6`) are
/// refused by a resume under `seed = 5` even without `manifest.json`
/// (before: 40 foreign rows were kept).
#[test]
// Regression test from issue 13.
fn foreign_rows_are_refused_without_a_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("mixed");
    let six = SPEC.replace("seed = 5", "seed = 6");
    let killed = ExecOptions {
        abort_after: Some(5),
        ..opts(1)
    };
    assert!(matches!(
        go(&six, &Loop::new(), &dir, killed),
        Err(CampaignError::Aborted { .. })
    ));
    std::fs::remove_file(dir.join(MANIFEST)).unwrap();
    let e = go(SPEC, &Loop::new(), &dir, resume(1)).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, CampaignError::Mismatch { .. }), "{m}");
    assert!(m.contains("seed") && m.contains("refusing to mix"), "{m}");
}

/// r13 item 6: shards (or a resumed session) with another provenance (the
/// aircraft files' hash) are refused by merge and by resume.
#[test]
// Regression test from issue 13.
fn shards_of_different_aircraft_are_not_merged_or_resumed() {
    let tmp = tempfile::tempdir().unwrap();
    let a = Loop {
        aircraft_sha256: Some("aaaa".into()),
        ..Loop::new()
    };
    let b = Loop {
        aircraft_sha256: Some("bbbb".into()),
        ..Loop::new()
    };
    let s0 = tmp.path().join("s0");
    let s1 = tmp.path().join("s1");
    let shard = |k| ExecOptions {
        shard: Some(Shard { k, n: 2 }),
        ..opts(1)
    };
    go(SPEC, &a, &s0, shard(0)).unwrap();
    go(SPEC, &b, &s1, shard(1)).unwrap();
    let e = merge_shards(
        &[s0.clone(), s1.clone()],
        &tmp.path().join("m"),
        &spec_of(SPEC),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("aircraft files SHA-256 aaaa vs bbbb"), "{e}");
    let e = go(
        SPEC,
        &b,
        &s0,
        ExecOptions {
            resume: true,
            ..shard(0)
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("aircraft files SHA-256") && e.contains("refusing to resume"),
        "{e}"
    );
}

/// Copies the repository's `aircraft/` into `root/aircraft`.
fn copy_aircraft(root: &Path) {
    fn copy(from: &Path, to: &Path) {
        std::fs::create_dir_all(to).unwrap();
        for e in std::fs::read_dir(from).unwrap() {
            let e = e.unwrap();
            let target = to.join(e.file_name());
            if e.file_type().unwrap().is_dir() {
                copy(&e.path(), &target);
            } else {
                std::fs::copy(e.path(), target).unwrap();
            }
        }
    }
    copy(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft"),
        &root.join("aircraft"),
    );
}

/// r13 item 6: shards flown on different aircraft files (an edited
/// `emptywt`) are refused by merge, naming the aircraft files (before: merged
/// with exit 0 into a mixed result); the manifest records the provenance.
#[test]
// Regression test from issue 13.
fn binary_merge_refuses_shards_of_edited_aircraft_files() {
    let tmp = tempfile::tempdir().unwrap();
    let text = JSBSIM_SPEC.replace(
        "mass_pct = { values = [0.0, 5.0] }",
        "delay_s = { values = [0.05, 0.07] }",
    );
    let spec = util::write_spec(tmp.path(), "jsb.toml", &text);
    let (ra, rb) = (tmp.path().join("root-a"), tmp.path().join("root-b"));
    copy_aircraft(&ra);
    copy_aircraft(&rb);
    let xml = rb.join("aircraft/imcwing-identified/imcwing-identified.xml");
    let edited = std::fs::read_to_string(&xml).unwrap().replacen(
        "<emptywt unit=\"KG\">",
        "<emptywt unit=\"KG\"> ",
        1,
    );
    std::fs::write(&xml, edited).unwrap();
    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, (dir, root)) in shards.iter().zip([&ra, &rb]).enumerate() {
        ok(
            campaign_cmd(
                &spec,
                dir,
                &["--shard", &format!("{k}/2"), "--threads", "1"],
            )
            .env("IMCPITCH_AIRCRAFT_ROOT", root)
            .output()
            .unwrap(),
            "shard",
        );
    }
    let manifest = std::fs::read_to_string(shards[0].join(MANIFEST)).unwrap();
    assert!(
        manifest.contains("aircraft_sha256") && manifest.contains("jsbsim_version"),
        "{manifest}"
    );
    let o = util::bin()
        .args([
            "merge",
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
            "--out",
        ])
        .arg(tmp.path().join("merged"))
        .output()
        .unwrap();
    let e = util::stderr(&o);
    assert!(!o.status.success(), "mixed shards merged: {e}");
    assert!(e.contains("aircraft files SHA-256"), "{e}");
    assert!(!tmp.path().join("merged").join(FINAL_CSV).exists());
}

// ---- 7. validation that agrees with the evaluator ----------------------------

/// r13 item 7: specs that `--check` called valid while every run failed (or
/// ran without measuring anything) are refused, naming the field.
#[test]
// Regression test from issue 13.
fn check_refuses_what_the_evaluator_cannot_fly() {
    let tmp = tempfile::tempdir().unwrap();
    let jsb = JSBSIM_SPEC.replace("mass_pct = { values = [0.0, 5.0] }", "");
    let long_name = format!("name = \"{}\"", "n".repeat(300));
    let cases: Vec<(String, &str)> = vec![
        (
            jsb.replace(
                "[dispersions]",
                "[dispersions]\nspeed_m_s = { values = [10.0, 18.0] }",
            ),
            "dispersions.speed_m_s",
        ),
        (
            jsb.replace(
                "duration_s = 2.0",
                "duration_s = 2.0\njsbsim_rate_hz = 50.0\nautopilot_rate_hz = 50.0",
            ),
            "flight.jsbsim_rate_hz",
        ),
        (
            LINEAR_SPEC.replace(
                "duration_s = 4.0",
                "duration_s = 4.0\nautopilot_rate_hz = 20000.0\njsbsim_rate_hz = 20000.0",
            ),
            "flight.autopilot_rate_hz",
        ),
        (
            LINEAR_SPEC
                .replace(
                    "duration_s = 4.0",
                    "duration_s = 4.0\nautopilot_rate_hz = 10000.0\njsbsim_rate_hz = 20000.0",
                )
                .replace("max = 0.1", "max = 0.6"),
            "dispersions.delay_s",
        ),
        (
            LINEAR_SPEC.replace(
                "duration_s = 4.0",
                "duration_s = 4.0\nautopilot_rate_hz = 10000.0\njsbsim_rate_hz = 20000.0",
            ),
            "margins.max_extra_delay_s",
        ),
        (
            LINEAR_SPEC.replace("probe_duration_s = 5.0", "probe_duration_s = 1e9"),
            "margins.probe_duration_s",
        ),
        (
            LINEAR_SPEC.replace("[margins]", "[margins]\nsettle_cycles = 4294967295"),
            "margins.settle_cycles",
        ),
        (
            LINEAR_SPEC.replace("name = \"r13-linear\"", &long_name),
            "name",
        ),
        (
            LINEAR_SPEC.replace("duration_s = 4.0", "duration_s = 1e-9"),
            "flight.duration_s",
        ),
        (
            LINEAR_SPEC
                .replace("scenario = \"small\"", "scenario = \"paper\"")
                .replace("duration_s = 4.0", "duration_s = 5.0"),
            "flight.duration_s",
        ),
        (
            LINEAR_SPEC.replace(
                "noise_q_rad_s = { values = [0.0, 0.002] }",
                "noise_q_rad_s = { min = 0.0, max = 0.0, points = 0 }",
            ),
            "dispersions.noise_q_rad_s.points",
        ),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let file = format!("case{i}.toml");
        let spec = util::write_spec(tmp.path(), &file, text);
        let o = check(&spec, &[]);
        let e = util::stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "case {i} ({field}) was valid: {}",
            String::from_utf8_lossy(&o.stdout)
        );
        assert!(
            e.contains(field) && e.contains(&file),
            "case {i}: `{field}` not named: {e}"
        );
    }
    // The paper scenario with its last event (rho at 4.5 s) observed for 1 s.
    let text = LINEAR_SPEC
        .replace("scenario = \"small\"", "scenario = \"paper\"")
        .replace("duration_s = 4.0", "duration_s = 5.5");
    let o = check(&util::write_spec(tmp.path(), "paper.toml", &text), &[]);
    assert!(o.status.success(), "{}", util::stderr(&o));
}

// ---- 8. small ones -------------------------------------------------------------

/// r13 item 8: temporary files left by a writer killed while writing the
/// reports are removed when the next campaign starts on the folder.
#[test]
// Regression test from issue 13.
fn stale_temporary_files_are_removed_on_start() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("c");
    go(SPEC, &Loop::new(), &dir, opts(1)).unwrap();
    let stale = [".summary.md.tmp.4242.0", ".runs.csv.tmp.4242.7"];
    for s in stale {
        std::fs::write(dir.join(s), b"half a file").unwrap();
    }
    go(SPEC, &Loop::new(), &dir, resume(1)).unwrap();
    for s in stale {
        assert!(!dir.join(s).exists(), "{s} left");
    }
}

/// r13 item 8: `merge --out` naming one of its inputs is refused and the
/// shard is untouched (before: the merge overwrote the shard's rows).
#[test]
// Regression test from issue 13.
fn merge_into_one_of_its_inputs_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        go(
            SPEC,
            &Loop::new(),
            d,
            ExecOptions {
                shard: Some(Shard { k: k as u64, n: 2 }),
                ..opts(1)
            },
        )
        .unwrap();
    }
    let before = std::fs::read(shards[0].join(FINAL_CSV)).unwrap();
    let via_dots = shards[0].join("..").join("s0");
    let e = merge_shards(&shards, &via_dots, &spec_of(SPEC))
        .unwrap_err()
        .to_string();
    assert!(e.contains("is one of the shard folders"), "{e}");
    assert_eq!(std::fs::read(shards[0].join(FINAL_CSV)).unwrap(), before);
}

/// Issue 21, item 9: merge checks every row against the plan, as
/// `--resume` does: a shard whose row was edited (its speed changed) or
/// that holds a run of another plan is refused, naming the run.
#[test]
// Regression test from issue 21.
fn merge_refuses_rows_that_are_not_in_the_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let shard = ExecOptions {
            shard: Some(Shard { k: k as u64, n: 2 }),
            ..opts(1)
        };
        go(SPEC, &Loop::new(), d, shard).unwrap();
    }
    let csv = shards[1].join(FINAL_CSV);
    let text = std::fs::read_to_string(&csv).unwrap();
    // Run 1's speed 12 becomes 13 (the first data row of shard 1).
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    assert!(lines[1].starts_with("1,"));
    lines[1] = lines[1].replacen(",12.0,", ",13.0,", 1);
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let e = merge_shards(&shards, &tmp.path().join("m"), &spec_of(SPEC))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("run 1") && e.contains("speed_m_s") && e.contains("refusing to merge"),
        "{e}"
    );
    assert!(!tmp.path().join("m").join(FINAL_CSV).exists());
    // Against another spec's plan (other speeds), every row is refused.
    let other = SPEC.replace("max = 24.0", "max = 30.0");
    std::fs::write(&csv, text).unwrap();
    let e = merge_shards(&shards, &tmp.path().join("m"), &spec_of(&other))
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a run of the shards' spec"), "{e}");
}

/// r13 item 8: a shard with no run (more shards than runs) writes a CSV
/// with its header, and the merge of all shards equals the unsharded run
/// (before: a 0-byte `runs.csv` and "NaN %").
#[test]
// Regression test from issue 13.
fn empty_shard_has_a_header_and_merges() {
    let tmp = tempfile::tempdir().unwrap();
    let text = SPEC
        .replace("points = 4", "points = 1")
        .replace("max = 24.0", "max = 12.0");
    let whole = go(&text, &Loop::new(), &tmp.path().join("whole"), opts(1)).unwrap();
    let n = String::from_utf8(whole.clone()).unwrap().lines().count() - 1;
    assert_eq!(n, 6);
    let shards: Vec<PathBuf> = (0..8).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let csv = go(
            &text,
            &Loop::new(),
            d,
            ExecOptions {
                shard: Some(Shard { k: k as u64, n: 8 }),
                ..opts(1)
            },
        )
        .unwrap();
        if k >= n {
            let header = String::from_utf8(whole.clone())
                .unwrap()
                .lines()
                .next()
                .unwrap()
                .to_string();
            assert_eq!(String::from_utf8(csv).unwrap(), format!("{header}\n"));
        }
    }
    let merged = tmp.path().join("merged");
    merge_shards(&shards, &merged, &spec_of(&text)).unwrap();
    assert_eq!(std::fs::read(merged.join(FINAL_CSV)).unwrap(), whole);
    // Through the binary: the empty shard's summary has no NaN.
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let out = tmp.path().join("empty");
    let o = ok(
        campaign_cmd(&spec, &out, &["--shard", "30/31"])
            .output()
            .unwrap(),
        "empty shard",
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(!stdout.contains("NaN"), "{stdout}");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(!md.contains("NaN %"), "{md}");
}

/// r13 item 8: `fly` writes its CSV, plot and JSON as one set: when one of
/// them cannot be written, the previous flight's three files stay together
/// (before: the new CSV beside the previous flight's JSON).
#[test]
// Regression test from issue 13.
fn fly_result_set_is_all_or_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("fly");
    let fly = |delay: &str| {
        util::bin()
            .args([
                "fly",
                "--plant",
                "linear",
                "--scenario",
                "small",
                "--delay",
                delay,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap()
    };
    ok(fly("0.0632"), "first flight");
    let stem = out.join("imc-i_linear_small");
    let files = |ext: &str| stem.with_extension(ext);
    let csv = std::fs::read(files("csv")).unwrap();
    let json = std::fs::read(files("json")).unwrap();
    // The plot cannot be written: a directory is in its way.
    std::fs::remove_file(files("svg")).unwrap();
    std::fs::create_dir(files("svg")).unwrap();
    let o = fly("0.08");
    assert!(!o.status.success());
    assert_eq!(
        std::fs::read(files("csv")).unwrap(),
        csv,
        "the CSV was replaced alone"
    );
    assert_eq!(std::fs::read(files("json")).unwrap(), json);
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// r13 item 8: `match-aircraft`'s scratch folder `imcpitch-match-<pid>` is
/// removed when it fails (here: its `--root` is a file).
#[test]
// Regression test from issue 13.
fn match_aircraft_removes_its_scratch_folder_on_error() {
    let tmp = tempfile::tempdir().unwrap();
    let scratch = tmp.path().join("tmp");
    std::fs::create_dir_all(&scratch).unwrap();
    let root = tmp.path().join("root-is-a-file");
    std::fs::write(&root, b"x").unwrap();
    let o = util::bin()
        .args([
            "match-aircraft",
            "--iterations",
            "0",
            "--no-envelope",
            "--root",
        ])
        .arg(&root)
        .arg("--out")
        .arg(tmp.path().join("out"))
        .env("TMPDIR", &scratch)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", util::stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&scratch)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "left in the temp dir: {left:?}");
}

/// Issue 21, item 9: aircraft files that vanish while a campaign runs are
/// a fault of the environment (the campaign stops, exit 2, the run left
/// for `--resume`), not a failed row that resume would keep.
#[test]
// Regression test from issue 21.
fn vanished_aircraft_files_are_an_environment_fault() {
    use imcpitch::campaign::{expand, FlightEvaluator};
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().join("wing");
    for (rel, text) in imcpitch::aircraft::store::PAPER_AIRCRAFT_FILES {
        let p = root.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let text = "name = \"vanish\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
                plants = [\"identified\"]\naircraft = \"wing\"\n[flight]\nscenario = \"small\"\n\
                duration_s = 4.0\njsbsim_rate_hz = 400.0\n[dispersions]\nspeed_m_s = 18.0\n\
                [margins]\nenabled = false\n";
    let file = tmp.path().join("vanish.toml");
    std::fs::write(&file, text).unwrap();
    let file = file.to_str().unwrap();
    let mut spec = CampaignSpec::from_toml(text, file).unwrap();
    spec.load_vehicle(file).unwrap();
    let ev = FlightEvaluator::new(&spec, file).unwrap();
    let run = &expand(&spec)[0];
    std::fs::remove_dir_all(root.join("aircraft/imcwing-identified")).unwrap();
    let e = ev.evaluate(run).unwrap_err().to_string();
    assert!(
        e.contains("--resume") && e.contains("imcwing-identified"),
        "{e}"
    );
}
