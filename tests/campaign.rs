//! Campaign tests: determinism across thread counts, shards + merge, kill +
//! resume, spec validation through the binary, and the measured nonlinear
//! delay margin against the linear prediction.
//!
//! The executor tests use a cheap deterministic evaluator (an analytic loop
//! `L = k e^{-tau s} / s` whose margins are known in closed form, plus seeded
//! noise) so that they exercise rayon, streaming, resume and merge in
//! milliseconds; the binary tests fly the real autopilot on the linear plant.

use crate::util;
use std::path::{Path, PathBuf};

use imcpitch::campaign::exec::{FINAL_CSV, PARTIAL_CSV};
use imcpitch::campaign::run::{FailureKind, RunFailure};
use imcpitch::campaign::{
    merge_shards, run_campaign, CampaignError, CampaignSpec, EnvironmentFault, ExecOptions,
    RunEvaluator, RunOutcome, RunParams, Shard,
};
use imcpitch::flight::PlantKind;
use rand::{Rng, SeedableRng};

/// `L(s) = k e^{-tau s} / s` with `k = speed / 6` (rad/s) and `tau` the run's
/// delay: crossover `w_c = k`, phase margin `90 deg - k tau`, delay margin
/// `pi/(2k) - tau`, upper gain margin `(pi/2)/(k tau)`. Seeded noise on the
/// settling time checks that the per-run seed is used; runs with a delay
/// above 0.14 s fail, run 2 panics (recorded as a failed row).
struct AnalyticLoop;

impl RunEvaluator for AnalyticLoop {
    fn name(&self) -> &'static str {
        "analytic-test"
    }

    fn evaluate(&self, p: &RunParams) -> Result<RunOutcome, EnvironmentFault> {
        if p.index == 2 {
            panic!("deliberate panic in run 2");
        }
        if p.delay_s > 0.14 {
            return Ok(RunOutcome::failed(RunFailure::new(
                FailureKind::PitchRateRunaway,
                format!(
                    "pitch-rate runaway (9.0 deg/s) at t = {:.3} s",
                    1.0 + p.delay_s
                ),
            )));
        }
        let k = p.speed_m_s / 6.0;
        let lin = util::analytic_margins(p.speed_m_s, p.delay_s);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(p.seed);
        let mut nl = lin;
        nl.dm_s *= 1.0 + 0.05 * rng.gen::<f64>();
        Ok(RunOutcome {
            ts_s: 4.0 / k + 0.1 * rng.gen::<f64>(),
            nl,
            margins_status: imcpitch::campaign::run::record::MarginsStatus::Measured,
            lq: lin,
            lp: lin,
            plant_steps: 1000,
            ..RunOutcome::default()
        })
    }
}

const SPEC: &str = r#"
name = "test"
seed = 42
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

fn spec() -> CampaignSpec {
    CampaignSpec::from_toml(SPEC, "test.toml").expect("test spec is valid")
}

fn run(dir: &Path, opts: ExecOptions) -> Result<Vec<u8>, CampaignError> {
    let out = run_campaign(&spec(), SPEC, "test.toml", &AnalyticLoop, dir, &opts)?;
    Ok(std::fs::read(out.csv).expect("runs.csv exists"))
}

fn threads(n: usize) -> ExecOptions {
    ExecOptions {
        threads: Some(n),
        ..Default::default()
    }
}

#[test]
fn one_thread_two_threads_and_merged_shards_give_identical_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let a = run(&tmp.path().join("t1"), threads(1)).unwrap();
    let b = run(&tmp.path().join("t2"), threads(2)).unwrap();
    assert_eq!(a, b, "1 and 2 threads differ");
    let text = String::from_utf8(a.clone()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines.len(),
        1 + 24,
        "header + 4 speeds x 3 delays x 2 schemes"
    );
    // Ordered by index; the panicking run and the over-delayed runs are rows.
    for (i, l) in lines[1..].iter().enumerate() {
        assert!(l.starts_with(&format!("{i},")), "row {i}: {l}");
    }
    assert!(lines[3].contains("panic in evaluator: deliberate panic in run 2"));
    assert_eq!(
        text.matches(",failed,").count(),
        1 + 8,
        "run 2 + the 8 runs at 0.15 s"
    );

    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let opts = ExecOptions {
            threads: Some(2),
            shard: Some(Shard { k: k as u64, n: 2 }),
            ..Default::default()
        };
        let part = run(d, opts).unwrap();
        let n = String::from_utf8(part).unwrap().lines().count() - 1;
        assert_eq!(n, 12);
    }
    let merged = tmp.path().join("merged");
    merge_shards(&shards, &merged, &spec()).unwrap();
    assert_eq!(
        std::fs::read(merged.join(FINAL_CSV)).unwrap(),
        a,
        "merged shards differ"
    );

    // A shard given twice, or one missing, is refused.
    let e = merge_shards(
        &[shards[0].clone(), shards[0].clone()],
        &tmp.path().join("bad"),
        &spec(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("given twice"), "{e}");
    let e = merge_shards(&shards[..1], &tmp.path().join("bad"), &spec()).unwrap_err();
    assert!(e.to_string().contains("missing shards: 1/2"), "{e}");
}

#[test]
fn abort_midway_then_resume_gives_the_uninterrupted_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = run(&tmp.path().join("ref"), threads(2)).unwrap();
    let dir = tmp.path().join("resumed");
    let killed = ExecOptions {
        threads: Some(2),
        abort_after: Some(7),
        ..Default::default()
    };
    match run(&dir, killed) {
        Err(CampaignError::Aborted { done: 7 }) => {}
        other => panic!("expected an abort after 7 runs, got {other:?}"),
    }
    assert!(!dir.join(FINAL_CSV).exists());
    // A crash in the middle of a write leaves a torn last row.
    let partial = dir.join(PARTIAL_CSV);
    let mut bytes = std::fs::read(&partial).unwrap();
    assert_eq!(bytes.iter().filter(|&&b| b == b'\n').count(), 1 + 7);
    bytes.extend_from_slice(b"23,1234,imc-s,lin");
    std::fs::write(&partial, bytes).unwrap();
    let resumed = run(
        &dir,
        ExecOptions {
            threads: Some(2),
            resume: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(resumed, reference);
    assert!(!partial.exists(), "the partial CSV is removed once final");
    // Resuming a finished campaign recomputes nothing and changes nothing.
    let again = run_campaign(
        &spec(),
        SPEC,
        "test.toml",
        &AnalyticLoop,
        &dir,
        &ExecOptions {
            resume: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(again.computed, 0);
    assert_eq!(std::fs::read(&again.csv).unwrap(), reference);
}

#[test]
fn resume_refuses_another_campaign() {
    let tmp = tempfile::tempdir().unwrap();
    run(&tmp.path().join("a"), threads(1)).unwrap();
    let other_text = SPEC.replace("seed = 42", "seed = 43");
    let other = CampaignSpec::from_toml(&other_text, "other.toml").unwrap();
    let e = run_campaign(
        &other,
        &other_text,
        "other.toml",
        &AnalyticLoop,
        &tmp.path().join("a"),
        &ExecOptions {
            resume: true,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("refusing to resume"), "{e}");
}

// ---- through the binary ------------------------------------------------

/// A small campaign flying the real IMC-i autopilot on the linear plant.
const LINEAR_SPEC: &str = r#"
name = "linear-small"
seed = 7
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
delay_s = { min = 0.04, max = 0.1, points = 3 }
noise_q_rad_s = { values = [0.0, 0.002] }
[margins]
enabled = true
probe_duration_s = 5.0
gain_iterations = 3
delay_iterations = 3
frequency_points = 3
"#;

#[test]
fn invalid_spec_exits_nonzero_naming_the_field_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "unknown.toml",
            LINEAR_SPEC.replace("duration_s = 4.0", "duration_s = 4.0\nduraton = 3"),
            "duraton",
        ),
        (
            "range.toml",
            LINEAR_SPEC.replace("max = 0.1", "max = 7.0"),
            "dispersions.delay_s",
        ),
        (
            "points.toml",
            LINEAR_SPEC.replace("points = 3", "points = 1"),
            "dispersions.delay_s.points",
        ),
        (
            "runs.toml",
            LINEAR_SPEC.replace("seed = 7", "seed = 7\nruns = 4"),
            "runs",
        ),
        (
            "margin.toml",
            LINEAR_SPEC.replace("gain_iterations = 3", "gain_iterations = 0"),
            "margins.gain_iterations",
        ),
        (
            "unsupported.toml",
            LINEAR_SPEC.replace(
                "[margins]",
                "mass_pct = { values = [-5.0, 5.0] }\n[margins]",
            ),
            "dispersions.mass_pct",
        ),
        (
            "rate-off.toml",
            LINEAR_SPEC.replace("enabled = true", "enabled = false\nrate_check = true"),
            "margins.rate_check",
        ),
        (
            "rate-high.toml",
            LINEAR_SPEC
                .replace(
                    "duration_s = 4.0",
                    "duration_s = 4.0\njsbsim_rate_hz = 15000.0",
                )
                .replace("enabled = true", "enabled = true\nrate_check = true"),
            "margins.rate_check",
        ),
    ];
    for (file, text, field) in cases {
        let spec = util::write_spec(tmp.path(), file, &text);
        util::assert_campaign_refused(&spec, &tmp.path().join(format!("out-{file}")), &[field]);
    }
}

fn campaign(spec: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let o = util::bin()
        .args([
            "campaign",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-progress",
        ])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "campaign {extra:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

#[test]
fn binary_linear_campaign_is_thread_count_and_shard_invariant_and_survives_kill() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "lin.toml", LINEAR_SPEC);
    let t1 = tmp.path().join("t1");
    campaign(&spec, &t1, &["--threads", "1"]);
    let a = std::fs::read(t1.join(FINAL_CSV)).unwrap();
    let t2 = tmp.path().join("t2");
    campaign(&spec, &t2, &["--threads", "2"]);
    assert_eq!(
        a,
        std::fs::read(t2.join(FINAL_CSV)).unwrap(),
        "1 vs 2 threads"
    );
    for f in ["summary.json", "summary.md", "manifest.json", "spec.toml"] {
        assert!(t1.join(f).exists(), "{f} missing");
    }
    let text = String::from_utf8(a.clone()).unwrap();
    assert_eq!(text.lines().count(), 1 + 6);
    assert!(
        !text.contains(",failed,"),
        "a nominal linear run failed: {text}"
    );

    let shards: Vec<PathBuf> = (0..2)
        .map(|k| tmp.path().join(format!("shard{k}")))
        .collect();
    for (k, d) in shards.iter().enumerate() {
        campaign(&spec, d, &["--shard", &format!("{k}/2"), "--threads", "1"]);
    }
    let merged = tmp.path().join("merged");
    let o = util::bin()
        .args([
            "merge",
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        a,
        std::fs::read(merged.join(FINAL_CSV)).unwrap(),
        "merged shards"
    );

    // Kill the process hard (SIGKILL) after 3 committed rows of a 24-run
    // campaign, then resume: the result is the uninterrupted CSV.
    let kill_spec = util::write_spec(
        tmp.path(),
        "kill.toml",
        &LINEAR_SPEC.replace("points = 3", "points = 12"),
    );
    let full = tmp.path().join("full");
    campaign(&kill_spec, &full, &["--threads", "2"]);
    let a = std::fs::read(full.join(FINAL_CSV)).unwrap();
    let killed = tmp.path().join("killed");
    let mut child = util::bin()
        .args([
            "campaign",
            kill_spec.to_str().unwrap(),
            "--out",
            killed.to_str().unwrap(),
            "--no-progress",
            "--threads",
            "1",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let partial = killed.join(PARTIAL_CSV);
    let t0 = std::time::Instant::now();
    loop {
        let rows = std::fs::read(&partial)
            .map(|b| b.iter().filter(|&&c| c == b'\n').count())
            .unwrap_or(0);
        if rows >= 3 || child.try_wait().unwrap().is_some() || t0.elapsed().as_secs() > 120 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "the campaign finished before it could be killed"
    );
    child.kill().unwrap();
    let _ = child.wait();
    assert!(!killed.join(FINAL_CSV).exists());
    campaign(&kill_spec, &killed, &["--resume", "--threads", "2"]);
    assert_eq!(
        a,
        std::fs::read(killed.join(FINAL_CSV)).unwrap(),
        "killed + resumed"
    );
}

// ---- the measured delay margin against the linear prediction -----------

/// The nonlinear delay margin measured by the campaign's bisection in the
/// loop flown by the real 200 Hz autopilot, against the linear prediction of
/// the same loop (continuous blocks, exact delay). On the linear plant the
/// only differences are the method's and the implementation's:
/// - the digital autopilot: zero-order hold (T/2 = 2.5 ms of delay at
///   200 Hz) and the Tustin-discretised blocks; flying the same probes at
///   1 kHz moves the measured boundary by about +10 ms, so the 200 Hz loop
///   really has about 10 ms less delay margin than the continuous design;
/// - the detector: a mode decaying slower than 0.02 1/s counts as unstable
///   (about -5 ms with this lightly damped 2.3 rad/s critical mode), and the
///   3-window fit sees some of the faster modes' decay (towards "stable");
/// - the bisection: 7 halvings of a +-50 % bracket, under 1 % of the margin.
///
/// Tolerance: 10 % of the linear prediction (22 ms here). The JSBSim
/// version of this check adds the linearisation's own error at the trim
/// point and runs where the JSBSim plant is built.
#[test]
fn measured_delay_margin_matches_linear_prediction_on_the_linear_plant() {
    let text = LINEAR_SPEC
        .replace(
            "delay_s = { min = 0.04, max = 0.1, points = 3 }",
            "delay_s = 0.0632",
        )
        .replace("noise_q_rad_s = { values = [0.0, 0.002] }", "")
        .replace("gain_iterations = 3", "gain_iterations = 1")
        .replace("delay_iterations = 3", "delay_iterations = 7")
        .replace("probe_duration_s = 5.0", "probe_duration_s = 6.0");
    let spec = CampaignSpec::from_toml(&text, "dm.toml").unwrap();
    assert_eq!(spec.plants, vec![PlantKind::Linear]);
    let eval = imcpitch::campaign::FlightEvaluator::new(&spec, "dm.toml").unwrap();
    let run = imcpitch::campaign::expand(&spec).remove(0);
    let out = eval.evaluate(&run).expect("no environment fault");
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let lin = out.lp.dm_s;
    let nl = out.nl.dm_s;
    assert!(lin.is_finite() && lin > 0.0, "linear delay margin {lin}");
    let tol = 0.010 + 0.10 * lin;
    assert!(
        (nl - lin).abs() <= tol,
        "measured {nl} s vs linear {lin} s (tolerance {tol} s); note: {}",
        out.note
    );
    // The measured crossover and phase margin from the sine injection.
    let (wl, wn) = (out.lp.wc_rad_s, out.nl.wc_rad_s);
    assert!((wn - wl).abs() <= 0.1 * wl, "crossover {wn} vs {wl} rad/s");
    let (pl, pn) = (out.lp.pm_deg, out.nl.pm_deg);
    assert!((pn - pl).abs() <= 5.0, "phase margin {pn} vs {pl} deg");
}

// ---- on the JSBSim aircraft -------------------------------------------

const JSBSIM_SPEC: &str = r#"
name = "jsbsim-small"
seed = 11
sampling = "grid"
schemes = ["imc-i"]
plants = ["identified"]
[flight]
scenario = "small"
duration_s = 6.0
throttle = "airspeed-hold"
[dispersions]
speed_m_s = { values = [16.0, 20.0] }
delay_s = { values = [0.05, 0.09] }
[margins]
enabled = true
gain_iterations = 2
delay_iterations = 3
frequency_points = 3
"#;

/// JSBSim runs are deterministic per run whatever the thread count (one
/// executive per run, JSBSim's random generator seeded from the run).
#[test]
fn jsbsim_campaign_is_thread_count_invariant() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = util::write_spec(tmp.path(), "jsb.toml", JSBSIM_SPEC);
    let (d1, d2) = (tmp.path().join("t1"), tmp.path().join("t2"));
    campaign(&spec, &d1, &["--threads", "1"]);
    campaign(&spec, &d2, &["--threads", "2"]);
    let a = std::fs::read(d1.join(FINAL_CSV)).unwrap();
    assert_eq!(a, std::fs::read(d2.join(FINAL_CSV)).unwrap());
    let text = String::from_utf8(a).unwrap();
    assert_eq!(text.lines().count(), 1 + 4);
    assert!(!text.contains(",failed,"), "{text}");
}

/// The margins measured in the nonlinear JSBSim loop at trim throttle (the
/// linearisation's condition), 18 m/s, the identified delay:
/// - they do not depend on the probe's amplitude once it is small: 0.05
///   and 0.0125 rad doublets give the same margins to the detector's
///   resolution on this aircraft (1 % of the delay margin, 0.02 dB), so
///   the probes measure the loop, not the excitation;
/// - beside the exact sampled-data margins of the JSBSim linearisation
///   (`ls_*`) they differ by what the nonlinear aircraft and JSBSim's
///   linearisation do not share: about +2 % of the delay margin (4.7 ms)
///   and 0.02 dB here, amplitude-independent; JSBSim's own small-signal
///   response is 2.2 % above its `FGLinearization` (RMS over a doublet),
///   see the issue note. Bounded at twice that, so that a detector bias
///   of the old size (10 ms, 0.25 dB) fails.
#[test]
// Regression test from issue 9.
fn nonlinear_margins_are_amplitude_independent_and_near_the_sampled_prediction() {
    let text = JSBSIM_SPEC
        .replace("throttle = \"airspeed-hold\"", "throttle = \"hold-trim\"")
        .replace("speed_m_s = { values = [16.0, 20.0] }", "speed_m_s = 18.0")
        .replace("delay_s = { values = [0.05, 0.09] }", "delay_s = 0.0632");
    let fly = |amp: f64| {
        let t = text.replace(
            "enabled = true",
            &format!("enabled = true\nprobe_step_rad = {amp}"),
        );
        let spec = CampaignSpec::from_toml(&t, "nl.toml").unwrap();
        let eval = imcpitch::campaign::FlightEvaluator::new(&spec, "nl.toml").unwrap();
        let run = imcpitch::campaign::expand(&spec).remove(0);
        let out = eval.evaluate(&run).expect("no environment fault");
        assert!(out.failure.is_none(), "{:?}", out.failure);
        out
    };
    let (big, small) = (fly(0.05), fly(0.0125));
    let (a, b, ls) = (big.nl, small.nl, big.ls);
    assert!(
        (a.dm_s - b.dm_s).abs() <= 0.01 * ls.dm_s && (a.gm_up_db - b.gm_up_db).abs() <= 0.02,
        "amplitude dependence: {a:?} vs {b:?}"
    );
    assert!(
        (a.dm_s - ls.dm_s).abs() <= 0.04 * ls.dm_s && (a.gm_up_db - ls.gm_up_db).abs() <= 0.05,
        "nonlinear {a:?} vs sampled-data linear {ls:?}; note: {}",
        big.note
    );
    // The sampled-data prediction sits below the continuous one by what
    // the hold and Tustin cost (about 1.5 ms and 0.03-0.1 dB).
    let lp = big.lp;
    assert!(
        ls.dm_s < lp.dm_s && lp.dm_s - ls.dm_s < 3e-3,
        "{ls:?} vs {lp:?}"
    );
    assert!(ls.gm_up_db < lp.gm_up_db && lp.gm_up_db - ls.gm_up_db < 0.15);
}

/// Issue 26, item 3: a campaign's determinism holds on a fuelled catalogue
/// aircraft (the T-6's tanks drain in every flight; each reset writes the
/// trim contents back): 1 and 2 threads, two shards merged, and a campaign
/// killed after one run and resumed give the same `runs.csv`, to the byte,
/// with margins measured.
#[test]
fn a_fuelled_catalogue_aircraft_campaign_is_thread_shard_and_resume_invariant() {
    let tmp = tempfile::tempdir().unwrap();
    let vehicle = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/t6texan2.toml");
    let text = format!(
        "name = \"t6-determinism\"\nseed = 26\nvehicle = {:?}\nsampling = \"grid\"\n\
         schemes = [\"imc-i\"]\nplants = [\"aircraft\"]\n\
         [flight]\nscenario = \"small\"\nduration_s = 4.0\njsbsim_rate_hz = 200.0\n\
         throttle = \"hold-trim\"\n\
         [dispersions]\nspeed_m_s = {{ values = [85.0, 90.0, 95.0] }}\n\
         [margins]\nenabled = true\ngain_iterations = 2\ndelay_iterations = 3\nfrequency_points = 3\n",
        vehicle.to_str().unwrap()
    );
    let file = tmp.path().join("t6.toml");
    std::fs::write(&file, &text).unwrap();
    let file = file.to_str().unwrap();
    let mut spec = CampaignSpec::from_toml(&text, file).unwrap();
    spec.load_vehicle(file).unwrap();
    let eval = imcpitch::campaign::FlightEvaluator::new(&spec, file).unwrap();
    let fly = |dir: &Path, opts: ExecOptions| {
        run_campaign(&spec, &text, file, &eval, dir, &opts).map(|o| std::fs::read(o.csv).unwrap())
    };
    let a = fly(&tmp.path().join("t1"), threads(1)).unwrap();
    let b = fly(&tmp.path().join("t2"), threads(2)).unwrap();
    assert_eq!(a, b, "1 and 2 threads differ");
    let csv = String::from_utf8(a.clone()).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3, "{csv}");
    assert_eq!(csv.matches(",measured,").count(), 3, "{csv}");
    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let opts = ExecOptions {
            threads: Some(2),
            shard: Some(Shard { k: k as u64, n: 2 }),
            ..Default::default()
        };
        fly(d, opts).unwrap();
    }
    let merged = tmp.path().join("merged");
    merge_shards(&shards, &merged, &spec).unwrap();
    assert_eq!(
        std::fs::read(merged.join(FINAL_CSV)).unwrap(),
        a,
        "merged shards differ"
    );
    let dir = tmp.path().join("resumed");
    let killed = ExecOptions {
        threads: Some(1),
        abort_after: Some(1),
        ..Default::default()
    };
    assert!(matches!(
        fly(&dir, killed),
        Err(CampaignError::Aborted { done: 1 })
    ));
    let resumed = ExecOptions {
        threads: Some(2),
        resume: true,
        ..Default::default()
    };
    assert_eq!(fly(&dir, resumed).unwrap(), a, "killed and resumed differs");
}

/// The linear plant at 100 Hz for the rate check's referee.
const RATE_SPEC: &str = r#"
name = "rate-check"
seed = 3
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
autopilot_rate_hz = 50.0
jsbsim_rate_hz = 50.0
[dispersions]
delay_s = { values = [0.04, 0.0632, 0.09] }
[margins]
enabled = true
disk = false
rate_check = true
"#;

/// `runs.csv` of `dir` as maps of column to value.
fn rows(dir: &Path) -> Vec<std::collections::HashMap<String, f64>> {
    let mut r = csv::Reader::from_path(dir.join("runs.csv")).unwrap();
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            head.iter()
                .zip(rec.iter())
                .filter_map(|(h, v)| v.parse::<f64>().ok().map(|v| (h.clone(), v)))
                .collect()
        })
        .collect()
}

#[test]
// Regression test from issue 26 (item 2: the integration's share measured apart).
fn the_rate_check_reads_the_linear_plants_exact_move_and_the_t37s_integration() {
    let tmp = tempfile::tempdir().unwrap();
    // 1. The linear plant is exactly discretised at any step (its input is
    // held at the autopilot rate), so its exact sampled-data margins at 50
    // and 100 Hz (two campaigns' `ls_*`) move only by the delay line's
    // interpolation (0.02, 0.6 and -2.6 ms at the three delays, the GM not
    // at all): the rate check must read that move within the grid
    // referee's 1 ms (measured: 0.54, 0.002 and 0.008 ms off) and the GM's
    // to 1e-3 dB (measured 1e-13).
    let spec = util::write_spec(tmp.path(), "rate.toml", RATE_SPEC);
    let at_2x = util::write_spec(
        tmp.path(),
        "rate-2x.toml",
        &RATE_SPEC
            .replace("jsbsim_rate_hz = 50.0", "jsbsim_rate_hz = 100.0")
            .replace("rate_check = true", "rate_check = false"),
    );
    campaign(&spec, &tmp.path().join("a"), &[]);
    campaign(&at_2x, &tmp.path().join("b"), &[]);
    let (a, b) = (rows(&tmp.path().join("a")), rows(&tmp.path().join("b")));
    assert_eq!(a.len(), 3);
    for (ra, rb) in a.iter().zip(&b) {
        let exact_dm = ra["ls_dm_s"] - rb["ls_dm_s"];
        let exact_gm = ra["ls_gm_up_db"] - rb["ls_gm_up_db"];
        let delay = ra["delay_s"];
        assert!(
            (ra["d_rate_dm_s"] - exact_dm).abs() <= 1e-3,
            "delay {delay}: d_rate_dm_s {} against the exact {exact_dm}",
            ra["d_rate_dm_s"]
        );
        assert!(
            (ra["d_rate_gm_up_db"] - exact_gm).abs() <= 1e-3,
            "delay {delay}: d_rate_gm_up_db {} against the exact {exact_gm}",
            ra["d_rate_gm_up_db"]
        );
        assert_eq!(ra["d_ls2x_dm_s"], ra["nl2x_dm_s"] - ra["ls_dm_s"]);
        assert!(ra["margin_flights"] > rb["margin_flights"]);
    }
    let summary = std::fs::read_to_string(tmp.path().join("a/summary.md")).unwrap();
    assert!(summary.contains("nl - nl at 2x JSBSim rate (integration)"));
    let s = std::fs::read_to_string(tmp.path().join("b/summary.md")).unwrap();
    assert!(!s.contains("2x JSBSim rate"));
    assert!(b
        .iter()
        .all(|r| r["nl2x_dm_s"].is_nan() && r["d_rate_gm_up_db"].is_nan()));
    // 2. The T-37 at its derived 500 Hz, 50 ms over its model's delay: the
    // second measurement is the one a campaign at 1000 Hz makes (the same
    // loop and probes from a prediction about 0.1 ms away: measured 2e-7 s
    // and 1e-12 dB apart), and halving the step moves the gain margin far
    // more than the measurement's resolution (measured -0.25 dB, as in
    // derive-model's convergence table; the delay margin -0.9 ms).
    let vehicle = concat!(env!("CARGO_MANIFEST_DIR"), "/vehicles/t37.toml");
    let delay = imcpitch::vehicle::Vehicle::from_file(Path::new(vehicle))
        .unwrap()
        .model()
        .delay_s()
        + 0.05;
    let t37 = format!(
        "name = \"t37-rate\"\nvehicle = {vehicle:?}\nseed = 37\nsampling = \"grid\"\n\
         schemes = [\"imc-i\"]\nplants = [\"aircraft\"]\n[flight]\nscenario = \"small\"\n\
         duration_s = 4.0\nthrottle = \"hold-trim\"\n[dispersions]\ndelay_s = {{ values = \
         [{delay}] }}\n[margins]\nenabled = true\ndisk = false\nrate_check = true\n"
    );
    let spec = util::write_spec(tmp.path(), "t37.toml", &t37);
    let at_2x = util::write_spec(
        tmp.path(),
        "t37-2x.toml",
        &t37.replace("[flight]\n", "[flight]\njsbsim_rate_hz = 1000.0\n")
            .replace("rate_check = true", "rate_check = false"),
    );
    campaign(&spec, &tmp.path().join("c"), &[]);
    campaign(&at_2x, &tmp.path().join("d"), &[]);
    let (c, d) = (
        &rows(&tmp.path().join("c"))[0],
        &rows(&tmp.path().join("d"))[0],
    );
    assert!(
        (c["nl2x_dm_s"] - d["nl_dm_s"]).abs() <= 1e-4,
        "{} {}",
        c["nl2x_dm_s"],
        d["nl_dm_s"]
    );
    assert!(
        (c["nl2x_gm_up_db"] - d["nl_gm_up_db"]).abs() <= 1e-3,
        "{} {}",
        c["nl2x_gm_up_db"],
        d["nl_gm_up_db"]
    );
    assert!(c["d_rate_gm_up_db"] < -0.1, "{}", c["d_rate_gm_up_db"]);
}
