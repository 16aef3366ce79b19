//! Issue 24: clearance by search and how rare a failure is.
//!
//! - Analytic objectives with known minima through the whole path (spec,
//!   executor, `search.json`), for CMA-ES, the Gaussian-process search,
//!   random search and a robustness
//!   objective; the search's determinism across thread counts and an
//!   interruption with `--resume`.
//! - Subset simulation against the exact probability and a brute-force
//!   Monte Carlo of the same evaluator, down to 1e-5.
//! - The verdict's robustness and exact binomial bounds.
//! - Bad `[search]` input through the binary: exit 2, the reason, nothing
//!   written.
//! - On the linear plant, the worst delay and gain margins of the box
//!   against the exact worst case: the `lq_*` margins of the nominal `Q_d`
//!   fall with the delay alone, so the worst case is the box's largest
//!   delay, computed by one run there.

use crate::util;
use std::path::Path;

use imcpitch::campaign::exec::FINAL_CSV;
use imcpitch::campaign::results::rarity::binomial_cdf;
use imcpitch::campaign::run::record::MarginsStatus;
use imcpitch::campaign::search::{run_search, write_search_reports, SEARCH_JSON};
use imcpitch::campaign::{
    run_campaign, CampaignError, CampaignSpec, EnvironmentFault, ExecOptions, Margins,
    RunEvaluator, RunOutcome, RunParams,
};

/// An analytic "loop": `nl_dm_s` a bowl with its minimum 0.1 s at
/// (17 m/s, 0.08 s); `lq_dm_s = 0.2 - delay` (worst at the largest delay);
/// `ts_s` greatest (1.5 s) at 21 m/s.
struct Bowl;

impl Bowl {
    fn dm(speed: f64, delay: f64) -> f64 {
        0.1 + (speed - 17.0).powi(2) / 100.0 + 10.0 * (delay - 0.08).powi(2)
    }
}

impl RunEvaluator for Bowl {
    fn name(&self) -> &'static str {
        "analytic-bowl"
    }

    fn evaluate(&self, p: &RunParams) -> Result<RunOutcome, EnvironmentFault> {
        let lin = Margins {
            dm_s: 0.2 - p.delay_s,
            ..Margins::NAN
        };
        Ok(RunOutcome {
            ts_s: 1.5 - (p.speed_m_s - 21.0).powi(2) / 50.0,
            nl: Margins {
                dm_s: Self::dm(p.speed_m_s, p.delay_s),
                ..Margins::NAN
            },
            lq: lin,
            margins_status: MarginsStatus::Measured,
            plant_steps: 1,
            ..RunOutcome::default()
        })
    }
}

fn spec_text(search: &str, extra: &str) -> String {
    format!(
        r#"
name = "bowl"
seed = 5
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = {{ min = 12.0, max = 24.0, points = 5 }}
delay_s = {{ min = 0.03, max = 0.15, points = 5 }}
{extra}
[search]
{search}
"#
    )
}

fn quiet(threads: usize) -> ExecOptions {
    ExecOptions {
        threads: Some(threads),
        ..Default::default()
    }
}

/// Runs the search of `text` into `dir` and returns `search.json`.
fn search(dir: &Path, text: &str, opts: &ExecOptions) -> Result<serde_json::Value, CampaignError> {
    let spec = CampaignSpec::from_toml(text, "bowl.toml")?;
    let out = run_search(&spec, text, "bowl.toml", &Bowl, dir, opts)?;
    write_search_reports(dir, &out.report)?;
    let json = std::fs::read_to_string(dir.join(SEARCH_JSON)).unwrap();
    Ok(serde_json::from_str(&json).unwrap())
}

fn validate_search_json(path: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let schema: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("docs/schemas/search.schema.json")).unwrap(),
    )
    .unwrap();
    let v = jsonschema::validator_for(&schema).unwrap();
    let inst: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let errors: Vec<String> = v.iter_errors(&inst).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{}: {errors:?}", path.display());
}

/// Searches the Bowl's interior minimum (0.1 at 17 m/s, 0.08 s) with the
/// `[search]` lines `search` and a budget of `budget` runs into `dir`, and
/// checks what every method must give: the minimum within 1e-4 at its
/// place, the runs used, every run a row of runs.csv, search.json against
/// its schema. Returns search.json.
fn finds_the_bowl_minimum(dir: &Path, search_lines: &str, budget: u64) -> serde_json::Value {
    let text = spec_text(&format!("{search_lines}\nbudget_runs = {budget}"), "");
    let j = search(dir, &text, &quiet(2)).unwrap();
    let w = &j["worst"];
    let (v, s, d) = (
        w["value"].as_f64().unwrap(),
        w["parameters"]["speed_m_s"].as_f64().unwrap(),
        w["parameters"]["delay_s"].as_f64().unwrap(),
    );
    assert!((v - 0.1).abs() < 1e-4, "worst {v} at ({s}, {d})");
    assert!(
        (s - 17.0).abs() < 0.2 && (d - 0.08).abs() < 0.005,
        "({s}, {d})"
    );
    assert_eq!(j["runs_used"].as_u64(), Some(budget));
    // Every evaluated run is a row of runs.csv.
    let csv = std::fs::read_to_string(dir.join(FINAL_CSV)).unwrap();
    assert_eq!(csv.lines().count() as u64, 1 + budget);
    validate_search_json(&dir.join(SEARCH_JSON));
    j
}

#[test]
fn cmaes_finds_an_interior_minimum_through_the_executor() {
    let tmp = tempfile::tempdir().unwrap();
    let j = finds_the_bowl_minimum(tmp.path(), "objective = \"nl_dm_s\"\nseed = 1", 120);
    // The worst is the history's last worst.
    let hist = j["searches"][0]["history"].as_array().unwrap();
    assert_eq!(hist.len(), 120);
    let last = hist.last().unwrap()["worst"].as_f64().unwrap();
    assert_eq!(last, j["worst"]["value"].as_f64().unwrap());
}

#[test]
fn corner_worst_case_max_goal_and_robustness_objectives() {
    let tmp = tempfile::tempdir().unwrap();
    // The least lq_dm_s is at the largest delay: 0.2 - 0.15.
    let j = search(
        &tmp.path().join("corner"),
        &spec_text("objective = \"lq_dm_s\"\nbudget_runs = 60", ""),
        &quiet(1),
    )
    .unwrap();
    let v = j["worst"]["value"].as_f64().unwrap();
    assert!((v - 0.05).abs() < 2e-4, "{v}");
    // From the vertices: the corner is among the first four runs, exactly.
    let j = search(
        &tmp.path().join("vertices"),
        &spec_text(
            "objective = \"lq_dm_s\"\nbudget_runs = 12\nstart = \"vertices\"",
            "",
        ),
        &quiet(1),
    )
    .unwrap();
    assert_eq!(j["start"], "vertices");
    assert!((j["worst"]["value"].as_f64().unwrap() - 0.05).abs() < 1e-12);
    assert!(j["worst"]["index"].as_u64().unwrap() < 4, "{}", j["worst"]);
    assert_eq!(j["worst"]["parameters"]["delay_s"].as_f64(), Some(0.15));
    validate_search_json(&tmp.path().join("vertices").join(SEARCH_JSON));
    // The greatest ts_s (1.5 at 21 m/s), random search.
    let j = search(
        &tmp.path().join("max"),
        &spec_text(
            "objective = \"ts_s\"\ngoal = \"max\"\nmethod = \"random\"\nbudget_runs = 200",
            "",
        ),
        &quiet(2),
    )
    .unwrap();
    let v = j["worst"]["value"].as_f64().unwrap();
    assert!(v <= 1.5 && v > 1.49, "{v}");
    // The robustness of nl_dm_s >= 0.12: least -0.02 at the bowl's bottom.
    let j = search(
        &tmp.path().join("rob"),
        &spec_text(
            "objective = \"rob_nl_dm_s\"\nbudget_runs = 120",
            "[requirements]\nnl_dm_s = { min = 0.12 }",
        ),
        &quiet(2),
    )
    .unwrap();
    assert_eq!(j["objective"], "rob_nl_dm_s");
    let v = j["worst"]["value"].as_f64().unwrap();
    assert!((v + 0.02).abs() < 1e-4, "{v}");
}

/// The Gaussian-process search finds the same interior minimum as
/// CMA-ES in a third of its runs (40: a Latin hypercube of 6, then batches
/// of 4).
#[test]
fn bayesian_finds_an_interior_minimum_through_the_executor() {
    let tmp = tempfile::tempdir().unwrap();
    let j = finds_the_bowl_minimum(
        tmp.path(),
        "objective = \"nl_dm_s\"\nmethod = \"bayesian\"\nseed = 1",
        40,
    );
    assert_eq!(j["method"].as_str(), Some("bayesian"));
}

#[test]
fn search_is_deterministic_across_threads_and_resume() {
    for method in ["cmaes", "bayesian"] {
        deterministic_across_threads_and_resume(method);
    }
}

fn deterministic_across_threads_and_resume(method: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let text = spec_text(
        &format!("objective = \"nl_dm_s\"\nbudget_runs = 40\nmethod = \"{method}\""),
        "noise_q_rad_s = { values = [0.0, 0.001] }",
    );
    let bytes = |d: &Path| {
        (
            std::fs::read(d.join(FINAL_CSV)).unwrap(),
            std::fs::read(d.join(SEARCH_JSON)).unwrap(),
        )
    };
    let a = tmp.path().join("t1");
    let ja = search(&a, &text, &quiet(1)).unwrap();
    // Two searches (the list axis), side by side.
    assert_eq!(ja["searches"].as_array().unwrap().len(), 2);
    assert_eq!(ja["runs_used"].as_u64(), Some(80));
    let b = tmp.path().join("t2");
    search(&b, &text, &quiet(2)).unwrap();
    assert_eq!(bytes(&a), bytes(&b), "{method}: 1 vs 2 threads");
    // Killed after 13 new runs (mid-batch), then resumed.
    let c = tmp.path().join("resume");
    let killed = ExecOptions {
        abort_after: Some(13),
        ..quiet(2)
    };
    assert!(matches!(
        search(&c, &text, &killed),
        Err(CampaignError::Aborted { .. })
    ));
    let resume = ExecOptions {
        resume: true,
        ..quiet(2)
    };
    search(&c, &text, &resume).unwrap();
    assert_eq!(
        bytes(&a),
        bytes(&c),
        "{method}: uninterrupted vs killed + resumed"
    );
    // A finished search resumed flies nothing and changes nothing.
    let spec = CampaignSpec::from_toml(&text, "bowl.toml").unwrap();
    let again = run_search(&spec, &text, "bowl.toml", &Bowl, &c, &resume).unwrap();
    assert_eq!(again.computed, 0);
    drop(again);
    assert_eq!(bytes(&a).0, bytes(&c).0);
}

/// Subset simulation of `P(lq_dm_s < t)` where `lq_dm_s = 0.2 - delay`,
/// delay uniform on [0.03, 0.15]: `P = (t - 0.05) / 0.12`, exactly.
#[test]
fn subset_simulation_matches_exact_and_brute_force_probabilities() {
    let tmp = tempfile::tempdir().unwrap();
    for (k, p_exact) in [1e-2f64, 1e-3, 1e-5].into_iter().enumerate() {
        let t = 0.05 + 0.12 * p_exact;
        let text = spec_text(
            &format!(
                "objective = \"lq_dm_s\"\nmethod = \"subset-simulation\"\nthreshold = {t}\nsamples_per_level = 1000\nbudget_runs = 6000\nseed = {k}"
            ),
            "",
        );
        let j = search(&tmp.path().join(format!("p{k}")), &text, &quiet(2)).unwrap();
        let r = &j["searches"][0]["probability"];
        assert_eq!(r["converged"], true, "{r}");
        let p = r["probability"].as_f64().unwrap();
        let cov = r["cov"].as_f64().unwrap();
        let (lo, hi) = (
            r["interval_95"][0].as_f64().unwrap(),
            r["interval_95"][1].as_f64().unwrap(),
        );
        // The exact value inside the 95 % interval; the estimate within 3
        // of its (log-normal) standard deviations.
        assert!(
            lo <= p_exact && p_exact <= hi,
            "{p_exact} outside [{lo}, {hi}] (p = {p})"
        );
        let s = cov.mul_add(cov, 1.0).ln().sqrt();
        assert!(
            (p / p_exact).ln().abs() <= 3.0 * s,
            "p = {p} vs {p_exact} (cov {cov})"
        );
        let runs = j["runs_used"].as_u64().unwrap();
        // Far fewer runs than brute force would need (~100 / p).
        assert!(runs <= 1000 + 900 * 4, "{runs} runs");
        if p_exact >= 1e-3 {
            // Brute force on the same evaluator (in process, uniform
            // draws): agrees within both estimators' spreads.
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
            let n = 400_000;
            let fails = (0..n)
                .filter(|_| {
                    let delay = 0.03 + 0.12 * rng.gen::<f64>();
                    let params = RunParams::new(
                        0,
                        0,
                        imcpitch::design::Scheme::ImcI,
                        imcpitch::flight::PlantKind::Linear,
                        &{
                            let mut v = [0.0; imcpitch::campaign::axes::N_AXES];
                            v[1] = delay;
                            v
                        },
                    );
                    Bowl.evaluate(&params).unwrap().lq.dm_s < t
                })
                .count();
            let mc = fails as f64 / n as f64;
            let mc_sd = (mc * (1.0 - mc) / n as f64).sqrt();
            let tol = 3.0 * ((cov * p).powi(2) + mc_sd.powi(2)).sqrt();
            assert!((p - mc).abs() <= tol, "subset {p} vs brute force {mc}");
        }
    }
}

#[test]
fn verdict_reports_robustness_and_exact_binomial_bounds() {
    let tmp = tempfile::tempdir().unwrap();
    // Grid of 5 x 5; nl_dm_s >= 0.13 fails where the bowl is low.
    let text = r#"
name = "bowl-grid"
seed = 5
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = { min = 12.0, max = 24.0, points = 5 }
delay_s = { min = 0.03, max = 0.15, points = 5 }
[requirements]
nl_dm_s = { min = 0.13 }
failure_rate = { max = 0.0 }
"#;
    let spec = CampaignSpec::from_toml(text, "g.toml").unwrap();
    let out = run_campaign(&spec, text, "g.toml", &Bowl, tmp.path(), &quiet(2)).unwrap();
    let reports = imcpitch::campaign::write_reports(
        tmp.path(),
        &spec,
        "analytic-bowl",
        &out.records,
        None,
        None,
    )
    .unwrap();
    let q = &reports.verdict.requirements[0];
    let k = q.failed as u64;
    assert!(k > 0 && k < 25, "{k}");
    // Robustness: the least value minus the bound, in seconds.
    let least = out
        .records
        .iter()
        .map(|r| r.nl.dm_s)
        .fold(f64::INFINITY, f64::min);
    assert!((q.robustness.0 - (least - 0.13)).abs() < 1e-15);
    // The upper bound solves the exact binomial tail.
    let u = q.rarity.upper_bound.0;
    assert!((binomial_cdf(k, 25, u) - 0.05).abs() < 1e-10, "{u}");
    assert_eq!(q.rarity.runs_for_target, 2995);
    // No flight failed: 0 of 25, bound 1 - 0.05^(1/25).
    let f = &reports.verdict.requirements[1];
    assert!((f.rarity.upper_bound.0 - (1.0 - 0.05f64.powf(1.0 / 25.0))).abs() < 1e-12);
    // robustness.csv: one rob_ column, one row per run, negative = fail.
    let csv = std::fs::read_to_string(tmp.path().join("robustness.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("index,scheme,plant,rob_nl_dm_s"));
    let negative = lines
        .filter(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap() < 0.0)
        .count();
    assert_eq!(negative as u64, k);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("verdict.json")).unwrap())
            .unwrap();
    assert!(v["runs"][0]["checks"][0]["robustness"].is_number());
    assert_eq!(v["requirements"][0]["rarity"]["runs_for_target"], 2995);
}

#[test]
fn bad_search_input_exits_2_with_the_reason_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let good = "objective = \"nl_dm_s\"\nbudget_runs = 10";
    let cases = [
        (
            "objective.toml",
            spec_text("objective = \"nl_dm\"\nbudget_runs = 10", ""),
            "unknown objective",
        ),
        (
            "rob.toml",
            spec_text("objective = \"rob_ts_s\"\nbudget_runs = 10", ""),
            "search.objective",
        ),
        (
            "budget.toml",
            spec_text("objective = \"nl_dm_s\"\nbudget_runs = 0", ""),
            "search.budget_runs",
        ),
        (
            "box.toml",
            spec_text(good, "").replace(
                "speed_m_s = { min = 12.0, max = 24.0, points = 5 }\ndelay_s = { min = 0.03, max = 0.15, points = 5 }",
                "delay_s = { values = [0.05, 0.1] }",
            ),
            "the search box is empty",
        ),
        (
            "method.toml",
            spec_text(&format!("{good}\nmethod = \"annealing\""), ""),
            "annealing",
        ),
        (
            "bayesian-budget.toml",
            spec_text("objective = \"nl_dm_s\"\nbudget_runs = 501\nmethod = \"bayesian\"", ""),
            "more than a bayesian search takes (500",
        ),
        (
            "vertices-random.toml",
            spec_text(&format!("{good}\nmethod = \"random\"\nstart = \"vertices\""), ""),
            "search.start",
        ),
        (
            // Two searched axes: 4 corners need a budget of 5.
            "vertices-budget.toml",
            spec_text("objective = \"nl_dm_s\"\nbudget_runs = 4\nstart = \"vertices\"", ""),
            "at least 5",
        ),
    ];
    for (file, text, reason) in cases {
        let spec = util::write_spec(tmp.path(), file, &text);
        util::assert_campaign_refused(&spec, &tmp.path().join(format!("out-{file}")), &[reason]);
    }
    // --shard is refused for a search, before anything is written.
    let spec = tmp.path().join("shard.toml");
    std::fs::write(&spec, spec_text(good, "")).unwrap();
    let out = tmp.path().join("out-shard");
    let o = util::bin()
        .args([
            "campaign",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--shard",
            "0/2",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard"));
    assert!(!out.exists());
}

/// The linear plant: the worst `lq_dm_s` and `lq_gm_up_db` over speed x
/// delay are those at the largest delay (the nominal `Q_d`'s margins
/// depend on the delay alone and fall with it); CMA-ES finds them within
/// 1 ms and 0.05 dB in 30 runs each.
#[test]
fn linear_plant_search_finds_the_exact_worst_margins() {
    let tmp = tempfile::tempdir().unwrap();
    let text = |objective: &str| {
        format!(
            r#"
name = "linear-worst"
seed = 2
sampling = "grid"
schemes = ["imc-i"]
plants = ["linear"]
[flight]
scenario = "small"
duration_s = 4.0
[dispersions]
speed_m_s = {{ min = 12.0, max = 24.0, points = 5 }}
delay_s = {{ min = 0.03, max = 0.15, points = 13 }}
[margins]
enabled = false
[search]
objective = "{objective}"
budget_runs = 30
"#
        )
    };
    let spec = CampaignSpec::from_toml(&text("lq_dm_s"), "lin.toml").unwrap();
    let eval = imcpitch::campaign::FlightEvaluator::new(&spec, "lin.toml").unwrap();
    // The exact worst case: one run at the largest delay.
    let mut corner = imcpitch::campaign::expand(&spec).pop().unwrap();
    assert_eq!(corner.delay_s, 0.15);
    corner.index = 0;
    let exact = eval.evaluate(&corner).unwrap();
    let (dm, gm) = (exact.lq.dm_s, exact.lq.gm_up_db);
    assert!(dm.is_finite() && gm.is_finite(), "{dm} {gm}");
    for (objective, want, tol) in [("lq_dm_s", dm, 1e-3), ("lq_gm_up_db", gm, 0.05)] {
        let t = text(objective);
        let spec = CampaignSpec::from_toml(&t, "lin.toml").unwrap();
        let dir = tmp.path().join(objective);
        let out = run_search(&spec, &t, "lin.toml", &eval, &dir, &quiet(2)).unwrap();
        let w = out.report.worst.as_ref().unwrap();
        assert!(
            w.case.value.0 >= want - 1e-9 && w.case.value.0 - want <= tol,
            "{objective}: found {} vs exact {want}",
            w.case.value.0
        );
    }
}
