//! Requirements and verdicts (issue 12): exit codes, `verdict.json`,
//! `junit.xml`, merge of shards, `fly --require`, progress lines without a
//! terminal, and quiet exits on a closed pipe.
//!
//! The library tests judge an analytic evaluator (`L = k e^{-tau s} / s`,
//! margins in closed form: phase margin `90 deg - k tau` with `k = speed/6`)
//! so that they run in milliseconds; the binary tests fly the real
//! autopilot on the linear plant; one test flies the smoke preset on JSBSim.

use crate::util;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use imcpitch::campaign::results::verdict::{JUNIT_XML, VERDICT_JSON};
use imcpitch::campaign::run::record::MarginsStatus;
use imcpitch::campaign::run::{FailureKind, RunFailure};
use imcpitch::campaign::{
    merge_shards, run_campaign, write_reports, CampaignSpec, EnvironmentFault, ExecOptions,
    RunEvaluator, RunOutcome, RunParams, Shard,
};

/// Analytic loop: phase margin `90 - (k tau) in deg` with `k = speed / 6`,
/// delay margin `pi/(2k) - tau`; runs with a delay above 0.14 s fail (a
/// flight failure); runs at speed 24 m/s have an unmeasured (NaN) phase
/// margin.
struct AnalyticLoop;

impl RunEvaluator for AnalyticLoop {
    fn name(&self) -> &'static str {
        "analytic-verdict"
    }

    fn evaluate(&self, p: &RunParams) -> Result<RunOutcome, EnvironmentFault> {
        if p.delay_s > 0.14 {
            return Ok(RunOutcome::failed(RunFailure::new(
                FailureKind::PitchRateRunaway,
                "pitch-rate runaway (9.0 deg/s) at t = 1.2 s",
            )));
        }
        let k = p.speed_m_s / 6.0;
        let m = util::analytic_margins(p.speed_m_s, p.delay_s);
        let mut nl = m;
        if p.speed_m_s == 24.0 {
            nl.pm_deg = f64::NAN;
        }
        Ok(RunOutcome {
            ts_s: 4.0 / k,
            nl,
            margins_status: MarginsStatus::Measured,
            lq: m,
            lp: m,
            ..RunOutcome::default()
        })
    }
}

const SPEC: &str = r#"
name = "verdict"
seed = 3
sampling = "grid"
schemes = ["imc-i", "imc-s"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = { values = [12.0, 18.0, 24.0] }
delay_s = { values = [0.05, 0.1, 0.15] }
[margins]
enabled = true
[requirements]
nl_pm_deg = { min = 60.0 }
nl_dm_s = { min = 0.0 }
failure_rate = { max = 0.5 }
"#;

fn spec(text: &str) -> CampaignSpec {
    CampaignSpec::from_toml(text, "verdict.toml").expect("valid spec")
}

fn campaign(dir: &Path, shard: Option<Shard>) -> imcpitch::campaign::Reports {
    let s = spec(SPEC);
    let opts = ExecOptions {
        threads: Some(2),
        shard,
        ..Default::default()
    };
    let out = run_campaign(&s, SPEC, "verdict.toml", &AnalyticLoop, dir, &opts).unwrap();
    write_reports(dir, &s, "analytic-verdict", &out.records, None, None).unwrap()
}

/// Missing metrics fail a requirement: the failed flights (delay 0.15 s)
/// and the unmeasured phase margins (24 m/s) fail `nl_pm_deg`; the failed
/// flights fail `nl_dm_s` although every measured delay margin is positive.
#[test]
// Regression test from issue 12.
fn missing_metrics_fail_the_requirement() {
    let tmp = tempfile::tempdir().unwrap();
    let v = campaign(tmp.path(), None).verdict;
    assert!(!v.pass);
    assert_eq!(v.n_runs, 18);
    let pm = v
        .requirements
        .iter()
        .find(|q| q.name == "nl_pm_deg")
        .unwrap();
    // Per scheme: phase margin 90 - k tau deg. 12 m/s: 84.3, 78.5 deg pass;
    // 18 m/s: 81.4, 72.8 deg pass; 24 m/s: NaN (unmeasured) x 2; 0.15 s:
    // failed x 3.
    assert_eq!((pm.passed, pm.failed, pm.missing), (8, 10, 10));
    let dm = v.requirements.iter().find(|q| q.name == "nl_dm_s").unwrap();
    assert_eq!((dm.passed, dm.failed, dm.missing), (12, 6, 6));
    let w = dm.worst.as_ref().unwrap();
    assert_eq!(
        w.failure_reason,
        "pitch-rate runaway (9.0 deg/s) at t = 1.2 s"
    );
    assert_eq!(w.parameters["delay_s"].0, 0.15);
    let fr = v
        .requirements
        .iter()
        .find(|q| q.name == "failure_rate")
        .unwrap();
    assert!(fr.pass && (fr.value.0 - 6.0 / 18.0).abs() < 1e-15);
    // Tighter: every measured phase margin >= 70 deg holds only if missing
    // values were allowed.
    let allowed = SPEC.replace(
        "nl_pm_deg = { min = 60.0 }",
        "nl_pm_deg = { min = 60.0, allow_missing = true }",
    );
    let rows = imcpitch::campaign::exec::read_finished(tmp.path())
        .unwrap()
        .1;
    let v2 = imcpitch::campaign::judge_records("v", &spec(&allowed).requirements, &rows, true);
    let pm2 = v2
        .requirements
        .iter()
        .find(|q| q.name == "nl_pm_deg")
        .unwrap();
    assert!(pm2.pass, "{pm2:?}");
}

/// The JUnit file parses as XML, has one testsuite per scheme x plant with
/// exactly one testcase per run, a failure element naming every violated
/// requirement with value and bound, consistent counts, and the usual
/// attributes.
#[test]
// Regression test from issue 12.
fn junit_parses_with_one_testcase_per_run() {
    let tmp = tempfile::tempdir().unwrap();
    campaign(tmp.path(), None);
    let text = std::fs::read_to_string(tmp.path().join(JUNIT_XML)).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("junit.xml is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let suites: Vec<_> = root.children().filter(|n| n.is_element()).collect();
    assert!(suites.iter().all(|s| s.tag_name().name() == "testsuite"));
    let names: Vec<&str> = suites
        .iter()
        .map(|s| s.attribute("name").unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "verdict: imc-i on linear",
            "verdict: imc-s on linear",
            "verdict: campaign"
        ]
    );
    let mut run_cases = Vec::new();
    let mut total = 0;
    let mut total_failures = 0;
    for s in &suites {
        for a in ["name", "tests", "failures", "errors", "skipped", "time"] {
            assert!(s.attribute(a).is_some(), "testsuite lacks {a}");
        }
        let cases: Vec<_> = s.children().filter(|n| n.is_element()).collect();
        assert!(cases.iter().all(|c| c.tag_name().name() == "testcase"));
        let failed = cases
            .iter()
            .filter(|c| c.children().any(|e| e.tag_name().name() == "failure"))
            .count();
        assert_eq!(s.attribute("tests").unwrap(), cases.len().to_string());
        assert_eq!(s.attribute("failures").unwrap(), failed.to_string());
        total += cases.len();
        total_failures += failed;
        for c in &cases {
            for a in ["name", "classname", "time"] {
                assert!(c.attribute(a).is_some(), "testcase lacks {a}");
            }
            if let Some(f) = c.children().find(|e| e.tag_name().name() == "failure") {
                assert!(f.attribute("message").is_some());
            }
        }
        if s.attribute("name").unwrap() != "verdict: campaign" {
            run_cases.extend(cases);
        }
    }
    assert_eq!(root.attribute("tests").unwrap(), total.to_string());
    assert_eq!(
        root.attribute("failures").unwrap(),
        total_failures.to_string()
    );
    // Exactly one testcase per run, each run once.
    let mut idx: Vec<u64> = run_cases
        .iter()
        .map(|c| {
            let n = c.attribute("name").unwrap();
            n.strip_prefix("run ")
                .and_then(|r| r.split(':').next())
                .and_then(|i| i.parse().ok())
                .unwrap_or_else(|| panic!("testcase name {n}"))
        })
        .collect();
    idx.sort_unstable();
    assert_eq!(idx, (0..18).collect::<Vec<u64>>());
    // A run failing two requirements names both with value and bound.
    let failed_flight = run_cases
        .iter()
        .find(|c| c.attribute("name").unwrap().contains("delay_s=0.15"))
        .unwrap();
    let msg = failed_flight
        .children()
        .find(|e| e.tag_name().name() == "failure")
        .unwrap()
        .attribute("message")
        .unwrap();
    assert!(
        msg.contains("nl_pm_deg missing (flight failed, margins not measured), needs >= 60")
            && msg.contains("nl_dm_s missing (flight failed, margins not measured), needs >= 0"),
        "{msg}"
    );
    let summary = std::fs::read_to_string(tmp.path().join("summary.md")).unwrap();
    assert!(
        summary.starts_with("# Campaign `verdict`\n\n## Verdict: FAIL"),
        "{summary}"
    );
}

/// `merge` of shards recomputes the verdict over all runs: byte-identical
/// `verdict.json` and `junit.xml` to the unsharded campaign.
#[test]
// Regression test from issue 12.
fn merged_shards_give_the_unsharded_verdict() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    campaign(&whole, None);
    let shards: Vec<PathBuf> = (0..3).map(|k| tmp.path().join(format!("s{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let v = campaign(d, Some(Shard { k: k as u64, n: 3 })).verdict;
        assert_eq!(v.n_runs, 6);
    }
    let merged = tmp.path().join("merged");
    let m = merge_shards(&shards, &merged, &spec(SPEC)).unwrap();
    let s = spec(&m.spec_text);
    write_reports(&merged, &s, "analytic-verdict", &m.records, None, None).unwrap();
    assert_eq!(
        std::fs::read(whole.join(VERDICT_JSON)).unwrap(),
        std::fs::read(merged.join(VERDICT_JSON)).unwrap(),
        "verdict.json differs"
    );
    assert_eq!(
        without_times(&whole.join(JUNIT_XML)),
        without_times(&merged.join(JUNIT_XML)),
        "junit.xml differs beyond its wall times"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(merged.join(VERDICT_JSON)).unwrap()).unwrap();
    assert_eq!(json["pass"], false);
    assert_eq!(json["runs"].as_array().unwrap().len(), 18);
    // Requirements in name order: nl_dm_s, nl_pm_deg, then the rates.
    assert_eq!(json["runs"][0]["checks"][1]["requirement"], "nl_pm_deg");
    assert_eq!(json["requirements"][1]["bound"]["min"], 60.0);
    assert_eq!(
        json["requirements"][1]["bound"]["max"],
        serde_json::Value::Null
    );
    assert_eq!(json["requirements"][2]["name"], "failure_rate");
}

/// `junit.xml` with every `time="..."` attribute emptied (the wall times
/// are the machine's; the rest is a function of the rows).
fn without_times(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = String::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find(" time=\"") {
        out.push_str(&rest[..i + 7]);
        rest = &rest[i + 7..];
        let j = rest.find('"').unwrap();
        rest = &rest[j..];
    }
    out.push_str(rest);
    out
}

/// Issue 21, item 8: junit.xml carries real test durations (each run's
/// wall time, from `run-times.csv`; a suite's is the sum of its cases'),
/// merged shards keep their runs' times, and a fresh start removes an
/// earlier campaign's verdict files, so that a run that stops early leaves
/// no stale pass behind.
#[test]
// Regression test from issue 21.
fn junit_has_real_times_and_a_fresh_start_removes_stale_verdicts() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("c");
    campaign(&dir, None);
    let text = std::fs::read_to_string(dir.join(JUNIT_XML)).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let times: Vec<f64> = doc
        .descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .filter(|n| n.attribute("name").unwrap().starts_with("run "))
        .map(|n| n.attribute("time").unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 18);
    assert!(times.iter().all(|t| *t >= 0.0));
    let recorded = imcpitch::campaign::run::times::read_run_times(&dir);
    assert_eq!(recorded.len(), 18, "one time per run");
    let suite: f64 = doc
        .descendants()
        .find(|n| n.has_tag_name("testsuites"))
        .unwrap()
        .attribute("time")
        .unwrap()
        .parse()
        .unwrap();
    assert!((suite - recorded.values().sum::<f64>()).abs() < 0.01);
    // A fresh start over the folder that stops after 2 runs: the old
    // verdict files are gone, the new ones never written.
    assert!(dir.join(VERDICT_JSON).exists());
    let s = spec(SPEC);
    let opts = ExecOptions {
        threads: Some(1),
        abort_after: Some(2),
        ..Default::default()
    };
    assert!(run_campaign(&s, SPEC, "verdict.toml", &AnalyticLoop, &dir, &opts).is_err());
    for f in [
        VERDICT_JSON,
        JUNIT_XML,
        "summary.md",
        "summary.json",
        "runs.csv",
    ] {
        assert!(!dir.join(f).exists(), "{f} outlived the fresh start");
    }
}

// ---- through the binary ------------------------------------------------

/// The real IMC-i autopilot on the linear plant, margins measured (cheap).
const LINEAR_SPEC: &str = r#"
name = "linear-verdict"
seed = 7
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
delay_s = { values = [0.04, 0.1] }
[margins]
enabled = true
probe_duration_s = 5.0
gain_iterations = 2
delay_iterations = 3
frequency_points = 3
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> std::process::Output {
    util::bin().args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Exit codes: 0 when the requirements hold, 1 when a margin bound fails
/// (the failing runs named on stdout), 0 with `--no-fail`, 2 for a bad
/// requirement (naming the file and the field); `--require FILE` replaces
/// the spec's requirements, and merge judges with the shards' file.
#[test]
// Regression test from issue 12.
fn campaign_exit_code_follows_the_verdict() {
    let tmp = tempfile::tempdir().unwrap();
    let holds = format!(
        "{LINEAR_SPEC}[requirements]\nnl_dm_s = {{ min = 0.05 }}\nfailure_rate = {{ max = 0.0 }}\nunmeasured_margin_rate = {{ max = 0.0 }}\n"
    );
    let spec = write(tmp.path(), "holds.toml", &holds);
    let out = tmp.path().join("holds");
    let o = run(&["campaign", s(&spec), "--out", s(&out), "--quiet"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("verdict: PASS"), "{stdout}");
    for f in [VERDICT_JSON, JUNIT_XML, "summary.md"] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert!(!out.join("requirements.toml").exists());

    // A phase margin bound no run meets (the linear design has about
    // 30-40 deg): exit 1, naming the runs.
    let req = write(
        tmp.path(),
        "req.toml",
        "[requirements]\nnl_pm_deg = { min = 80.0 }\n",
    );
    let fails = tmp.path().join("fails");
    let o = run(&[
        "campaign",
        s(&spec),
        "--out",
        s(&fails),
        "--quiet",
        "--require",
        s(&req),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("verdict: FAIL"), "{stdout}");
    assert!(
        stdout.contains("FAIL nl_pm_deg >= 80: 2 of 2 runs fail: run 0 (")
            && stdout.contains("run 1 ("),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fails.join(VERDICT_JSON)).unwrap()).unwrap();
    assert_eq!(
        json["requirements"].as_array().unwrap().len(),
        1,
        "--require replaced the spec's"
    );
    assert!(fails.join("requirements.toml").exists());

    // --no-fail reports but exits 0 (resume: nothing is flown again).
    let o = run(&[
        "campaign",
        s(&spec),
        "--out",
        s(&fails),
        "--quiet",
        "--resume",
        "--require",
        s(&req),
        "--no-fail",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("verdict: FAIL"));

    // Shards run with --require --no-fail; merge without --require uses
    // the shards' requirements and fails like the whole campaign.
    let shards: Vec<PathBuf> = (0..2).map(|k| tmp.path().join(format!("sh{k}"))).collect();
    for (k, d) in shards.iter().enumerate() {
        let o = run(&[
            "campaign",
            s(&spec),
            "--out",
            s(d),
            "--quiet",
            "--shard",
            &format!("{k}/2"),
            "--require",
            s(&req),
            "--no-fail",
        ]);
        assert_eq!(o.status.code(), Some(0));
    }
    let merged = tmp.path().join("merged");
    let o = run(&["merge", s(&shards[0]), s(&shards[1]), "--out", s(&merged)]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        std::fs::read(fails.join(VERDICT_JSON)).unwrap(),
        std::fs::read(merged.join(VERDICT_JSON)).unwrap(),
        "verdict.json: merged vs whole"
    );
    let o = run(&[
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&merged),
        "--require",
        s(&write(
            tmp.path(),
            "lax.toml",
            "[requirements]\nnl_pm_deg = { min = 1.0 }\n",
        )),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );

    // Bad requirements: exit 2, the file and the field named, nothing run.
    for (name, text, field) in [
        (
            "unknown.toml",
            "[requirements]\nnl_pm_dg = { min = 1 }\n",
            "requirements.nl_pm_dg",
        ),
        (
            "empty.toml",
            "[requirements]\nnl_pm_deg = {}\n",
            "requirements.nl_pm_deg",
        ),
        (
            "kind.toml",
            "[requirements]\nnl_pm_deg = { min = true }\n",
            "requirements.nl_pm_deg.min",
        ),
        (
            "text.toml",
            "[requirements]\nstatus = { min = 1 }\n",
            "requirements.status",
        ),
    ] {
        let bad = write(tmp.path(), name, text);
        let o_dir = tmp.path().join(format!("o-{name}"));
        let o = run(&[
            "campaign",
            s(&spec),
            "--out",
            s(&o_dir),
            "--require",
            s(&bad),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains(field) && stderr.contains(name),
            "{name}: {stderr}"
        );
        assert!(!o_dir.exists(), "{name}: output written");
        let inline = write(
            tmp.path(),
            &format!("spec-{name}"),
            &format!("{LINEAR_SPEC}{text}"),
        );
        let o = run(&["campaign", s(&inline), "--check"]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "spec {name}: {stderr}");
        assert!(stderr.contains(field), "spec {name}: {stderr}");
    }
}

/// Without a terminal, a campaign prints plain progress lines (start,
/// steady interval, end); `--quiet` prints none.
#[test]
// Regression test from issue 12.
fn non_tty_campaign_prints_progress_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write(tmp.path(), "p.toml", LINEAR_SPEC);
    let o = run(&[
        "campaign",
        s(&spec),
        "--out",
        s(&tmp.path().join("a")),
        "--threads",
        "1",
        "--progress-interval",
        "0.05",
    ]);
    assert!(o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("[campaign linear-verdict] "))
        .collect();
    assert!(lines.len() >= 3, "start, ticks, end: {stderr}");
    assert!(
        lines[0].starts_with("[campaign linear-verdict] 0/2 runs, 0 failed"),
        "{stderr}"
    );
    assert!(lines.iter().any(|l| l.contains("ETA")), "{stderr}");
    assert!(
        lines
            .last()
            .unwrap()
            .starts_with("[campaign linear-verdict] 2/2 runs, 0 failed")
            && lines.last().unwrap().ends_with("done"),
        "{stderr}"
    );
    let o = run(&[
        "campaign",
        s(&spec),
        "--out",
        s(&tmp.path().join("b")),
        "--quiet",
        "--progress-interval",
        "0.05",
    ]);
    assert!(o.status.success());
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = run(&["campaign", s(&spec), "--progress-interval", "0", "--check"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Writing to a closed pipe ends quietly with exit 0 (was a broken-pipe
/// panic, exit 101): `imcpitch design | head -1` and other commands.
#[test]
// Regression test from issue 12.
fn closed_pipe_exits_0_without_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write(tmp.path(), "p.toml", LINEAR_SPEC);
    let design_out = tmp.path().join("design");
    let cases: Vec<Vec<String>> = vec![
        vec!["design".into(), "--out".into(), s(&design_out).into()],
        vec!["campaign".into(), s(&spec).into(), "--check".into()],
        vec!["--help".into()],
    ];
    for args in cases {
        let mut child = util::bin()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the read end at once: the command's first write fails.
        drop(child.stdout.take());
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut stderr)
            .unwrap();
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    // The shell form of the issue, with pipefail so that imcpitch's own
    // status counts (where bash is at hand).
    if Path::new("/bin/bash").exists() {
        let o = Command::new("/bin/bash")
            .args(["-o", "pipefail", "-c"])
            .arg(format!(
                "'{}' design --out '{}' | head -1",
                env!("CARGO_BIN_EXE_imcpitch"),
                s(&design_out)
            ))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(o.status.code(), Some(0), "{stderr}");
        assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 1);
    }
}

/// Issue 21, item 8: the verdict's exit status survives a closed or a full
/// stdout: a failing campaign piped into `head -1` under `pipefail` (as
/// GitHub Actions' bash runs it) exits 1, not 0; with stdout on a full
/// device it exits 1 (a failing verdict) or 2 (a passing one whose output
/// was lost), never 101; the write error is reported on stderr; the
/// verdict files are written either way.
#[test]
// Regression test from issue 21.
fn verdict_exit_code_survives_a_closed_or_full_stdout() {
    let tmp = tempfile::tempdir().unwrap();
    let failing = write(
        tmp.path(),
        "f.toml",
        &format!("{LINEAR_SPEC}[requirements]\nnl_pm_deg = {{ min = 80.0 }}\n"),
    );
    let passing = write(tmp.path(), "p.toml", LINEAR_SPEC);
    let bin = env!("CARGO_BIN_EXE_imcpitch");
    if Path::new("/bin/bash").exists() {
        for (spec, want) in [(&failing, 1), (&passing, 0)] {
            let out = tmp.path().join(format!("pipe-{want}"));
            let o = Command::new("/bin/bash")
                .args(["-o", "pipefail", "-c"])
                .arg(format!(
                    "'{bin}' campaign '{}' --out '{}' --quiet | head -1",
                    s(spec),
                    s(&out)
                ))
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(want), "{stderr}");
            assert!(!stderr.contains("panicked"), "{stderr}");
            assert!(out.join(VERDICT_JSON).exists());
        }
    }
    if Path::new("/dev/full").exists() {
        for (spec, want) in [(&failing, 1), (&passing, 2)] {
            let out = tmp.path().join(format!("full-{want}"));
            let full = std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap();
            let o = util::bin()
                .args(["campaign", s(spec), "--out", s(&out), "--quiet"])
                .stdout(full)
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(want), "{stderr}");
            assert!(
                stderr.contains("cannot write to standard output") && !stderr.contains("panicked"),
                "{stderr}"
            );
            assert!(out.join(JUNIT_XML).exists());
        }
    }
}

/// `fly --require` judges one flight the campaign's way: a bound that holds
/// exits 0, one that fails exits 1, a margin column (fly measures none) is
/// an error naming the field.
#[test]
// Regression test from issue 12.
fn fly_require_judges_one_flight() {
    let tmp = tempfile::tempdir().unwrap();
    let ok = write(
        tmp.path(),
        "ok.toml",
        "[requirements]\nts_s = { max = 10.0 }\nfailure_rate = { max = 0.0 }\n",
    );
    let tight = write(
        tmp.path(),
        "tight.toml",
        "[requirements]\nts_s = { max = 0.01 }\n",
    );
    let margin = write(
        tmp.path(),
        "m.toml",
        "[requirements]\npreset = \"mil-f-9490d\"\n",
    );
    let out = tmp.path().join("fly");
    let fly = |req: &Path| {
        run(&[
            "fly",
            "--plant",
            "linear",
            "--scenario",
            "small",
            "--out",
            s(&out),
            "--require",
            s(req),
        ])
    };
    let o = fly(&ok);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("verdict: PASS"));
    assert!(out.join("imc-i_linear_small.verdict.json").exists());
    let x = std::fs::read_to_string(out.join("imc-i_linear_small.junit.xml")).unwrap();
    roxmltree::Document::parse(&x).unwrap();
    let o = fly(&tight);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("FAIL ts_s <= 0.01: 1 of 1 runs fail: run 0")
    );
    let o = fly(&margin);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("requirements.nl_gm_up_db") && stderr.contains("m.toml"),
        "{stderr}"
    );
}

/// The smoke preset (`campaigns/smoke.toml`) on JSBSim, both plant
/// hypotheses: its requirements hold (exit 0) and its verdict files are
/// complete. Ignored in the default suite (18 runs with margins: about 80 s
/// of CPU in the debug profile); `.ci/run` flies the same preset in release
/// and checks its verdict files. Run it with
/// `cargo test --release --test integration -- --ignored verdict::smoke`.
#[test]
#[ignore = "18 JSBSim runs with margins; .ci/run flies the smoke preset in release"]
// Regression test from issue 12.
fn smoke_preset_passes_on_jsbsim() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/smoke.toml");
    let out = tmp.path().join("smoke");
    let o = run(&["campaign", s(&spec), "--out", s(&out), "--quiet"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join(VERDICT_JSON)).unwrap()).unwrap();
    assert_eq!(json["pass"], true);
    assert_eq!(json["judged"], true);
    let plants: std::collections::BTreeSet<&str> = json["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["plant"].as_str().unwrap())
        .collect();
    assert_eq!(
        plants.into_iter().collect::<Vec<_>>(),
        ["identified", "physical"]
    );
    let x = std::fs::read_to_string(out.join(JUNIT_XML)).unwrap();
    let doc = roxmltree::Document::parse(&x).unwrap();
    assert_eq!(doc.root_element().attribute("failures"), Some("0"));
}
