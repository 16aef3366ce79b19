//! The pass/fail verdict of a campaign (or of one flight) against its
//! [`Requirements`]: per run and requirement, pass/fail with the value and
//! the bound; per requirement, the counts and the worst run with its
//! parameters; campaign-level rates. Written as `verdict.json`, `junit.xml`
//! (one `testsuite` per scheme x plant, one `testcase` per run) and the
//! table that opens `summary.md`.
//!
//! The verdict is a function of the rows alone (no wall time, no host), so
//! the verdict of merged shards is byte-identical to the unsharded one.
//!
//! # Rules
//! - A run requirement holds for a run when the column's value is inside
//!   its bound ([`Bound::holds`]); a missing value fails unless
//!   `allow_missing`. Missing: NaN, and every value that is not a result of
//!   the run by the one rule of [`crate::campaign::run::record::counted`] (the summary,
//!   the heat maps and the worst-run lists read it too): a flight column
//!   (`ts_s`, ...) of a run whose flight failed (`status = failed`: what it
//!   has are partial-trace numbers), a nonlinear margin (`nl_*`, `d_*`) of
//!   a run whose margins were not measured (`margins_status` other than
//!   `measured`). A failed flight whose margins were measured keeps its
//!   margins: the probes fly from trim, apart from the main flight.
//! - A run requirement holds when it holds for every run; its *worst run*
//!   is the run of least slack ([`Bound::slack`]: NaN first, ties by index),
//!   reported whether the requirement holds or not.
//! - Campaign-level rates are over every run of the folder, failed flights
//!   included: `failure_rate` = runs whose flight failed / runs;
//!   `unmeasured_margin_rate` = runs whose margins were not measured (with
//!   margins enabled), for whatever reason, a flight that failed before its
//!   probes included, / runs (both 0 over zero runs, e.g. an empty shard).
//!   So a campaign whose every flight failed before measuring fails
//!   `unmeasured_margin_rate`; a requirement table that bounds neither
//!   rate leaves failed flights to the run requirements (each fails the
//!   flight columns it bounds), and the headline always says how many
//!   flights failed.
//! - The verdict passes when every requirement holds (and trivially when
//!   there are none).
//!
//! # JUnit
//! The file follows the JUnit XML layout that CI systems read (Ant's
//! `junitreport` schema as used by Jenkins, GitLab and GitHub test
//! reporters): `testsuites > testsuite > testcase > failure`, with `name`,
//! `tests`, `failures`, `errors`, `skipped`, `time` on the suites and
//! `name`, `classname`, `time` on each case. A case's `time` is the run's
//! wall time in seconds, kept apart from `runs.csv` (which must not depend
//! on the machine) in `run-times.csv` ([`crate::campaign::exec::RUN_TIMES_CSV`]);
//! `verdict.json` holds no time, so that it stays a function of the rows.
//! A run whose time was not recorded (merged from an older folder) gets
//! `0`. Campaign-level requirements form one more suite, `<name>: campaign`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use crate::campaign::run::columns::{param_columns, Cell};
use crate::campaign::run::record::{column_basis, counted, ColumnBasis, MarginsStatus, RunRecord};
use crate::campaign::spec::requirements::{Bound, CampaignMetric, Requirements, PRESETS};
use crate::campaign::CampaignError;
use crate::report::{fmt_short, write_atomic, write_json_atomic, MarkdownTable};

pub use crate::campaign::files::{Num, JUNIT_XML, ROBUSTNESS_CSV, VERDICT_JSON};

/// One row to judge: a run's identity, outcome and columns by name.
#[derive(Debug, Clone, PartialEq)]
pub struct JudgedRow {
    /// Run index.
    pub index: u64,
    /// Scheme id (`imc-i`, ...).
    pub scheme: String,
    /// Plant id (`identified`, ...).
    pub plant: String,
    /// Whether the flight ran to its end (`status = ok`).
    pub ok: bool,
    /// Failure reason (empty if ok).
    pub failure: String,
    /// The run's `margins_status` (`measured`, `not-measured`, ...).
    pub margins_status: String,
    /// The row's columns by name ([`RunRecord::cells`]).
    pub cells: Vec<(&'static str, Cell)>,
}

impl JudgedRow {
    /// The row of a campaign run (all of its `runs.csv` columns).
    pub fn of_record(r: &RunRecord) -> Self {
        Self {
            index: r.index,
            scheme: r.scheme.id().to_string(),
            plant: r.plant.id().to_string(),
            ok: r.ok(),
            failure: r.failure_reason.clone(),
            margins_status: r.margins_status.as_str().to_string(),
            cells: r.cells(),
        }
    }

    /// Whether the run's margins were measured.
    pub fn margins_measured(&self) -> bool {
        self.margins_status == MarginsStatus::Measured.as_str()
    }

    /// The value of `column` as it counts ([`counted`]).
    fn counted(&self, column: &str) -> f64 {
        counted(
            column,
            self.ok,
            self.margins_measured(),
            self.number(column),
        )
    }

    /// Why the run has no counted value of `column` (for a value that is
    /// missing): the failed flight, the unmeasured margins, or NaN.
    fn missing_reason(&self, column: &str) -> String {
        match column_basis(column) {
            ColumnBasis::Flight if !self.ok => "flight failed".into(),
            ColumnBasis::Margins if !self.margins_measured() => {
                if !self.ok && self.margins_status == MarginsStatus::NotMeasured.as_str() {
                    "flight failed, margins not measured".into()
                } else {
                    format!("margins {}", self.margins_status)
                }
            }
            _ => "NaN".into(),
        }
    }

    fn number(&self, column: &str) -> f64 {
        self.cells
            .iter()
            .find(|(c, _)| *c == column)
            .and_then(|(_, v)| v.number())
            .unwrap_or(f64::NAN)
    }
}

/// One requirement checked on one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The column.
    pub requirement: String,
    /// The run's value.
    pub value: Num,
    /// The bound, as text.
    pub bound: String,
    /// Whether it holds.
    pub pass: bool,
    /// The signed robustness ([`Bound::robustness`]: value minus bound in
    /// the column's unit, negative when violated, `-inf` for a missing
    /// value): the `rob_<requirement>` column of `robustness.csv`.
    pub robustness: Num,
    /// Why the value does not count, when it does not (`flight failed`,
    /// `margins not-measured`, `NaN`); absent when it counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub missing: Option<String>,
}

/// The verdict of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunVerdict {
    /// Run index.
    pub index: u64,
    /// Scheme.
    pub scheme: String,
    /// Plant.
    pub plant: String,
    /// `ok` or `failed` (the flight).
    pub status: String,
    /// Failure reason (empty if the flight completed).
    pub failure_reason: String,
    /// `measured`, `not-measured`, `loop-unstable`, `probe-failed` or
    /// `hysteresis` (the margins).
    pub margins_status: String,
    /// Whether every run requirement holds.
    pub pass: bool,
    /// Every run requirement on this run.
    pub checks: Vec<Check>,
    /// The swept parameters of the run.
    pub parameters: BTreeMap<String, Num>,
}

/// The worst run of a requirement (a summary's worst run by a criterion is
/// [`crate::campaign::results::summary::WorstRun`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementWorstRun {
    /// Run index.
    pub index: u64,
    /// Scheme.
    pub scheme: String,
    /// Plant.
    pub plant: String,
    /// Its value of the column (NaN: missing).
    pub value: Num,
    /// The swept parameters of the run.
    pub parameters: BTreeMap<String, Num>,
    /// Failure reason (empty if the flight completed).
    pub failure_reason: String,
}

/// Whether a requirement bounds each run or the whole campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scope {
    /// Checked on every run.
    Run,
    /// A rate over the runs.
    Campaign,
}

/// The verdict of one requirement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RequirementVerdict {
    /// Column or campaign metric (`failure_rate`).
    pub name: String,
    /// Run or campaign.
    pub scope: Scope,
    /// The bound.
    pub bound: Bound,
    /// The bound as text.
    pub bound_text: String,
    /// `table`, `preset <name>`, or `campaign` for the rates.
    pub source: String,
    /// Whether it holds.
    pub pass: bool,
    /// Runs where it holds (run scope).
    pub passed: usize,
    /// Runs where it fails (run scope), missing values included.
    pub failed: usize,
    /// Of the failed runs, those with a missing (NaN) value.
    pub missing: usize,
    /// The campaign-level value (the rate); NaN for run requirements.
    pub value: Num,
    /// The worst run (least slack, missing values first; for a rate, the
    /// first run counted in it).
    pub worst: Option<RequirementWorstRun>,
    /// The worst run among those with a measured value (least slack; `None`
    /// for a rate or when no run has a value): how far the measured runs
    /// are from the bound.
    pub worst_measured: Option<RequirementWorstRun>,
    /// The least robustness over the runs ([`Bound::robustness`]; for a
    /// rate, the rate's own robustness against its bound).
    pub robustness: Num,
    /// How rare the failures are: the observed fraction with its exact
    /// one-sided upper bound and the zero-failure campaign size
    /// ([`crate::campaign::results::rarity`]).
    pub rarity: crate::campaign::results::rarity::Rarity,
}

/// A preset used, with its source.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetInfo {
    /// Name.
    pub name: String,
    /// The document its numbers come from.
    pub source: String,
}

/// The whole verdict (`verdict.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Campaign name (or `fly` for one flight).
    pub campaign: String,
    /// Whether every requirement holds.
    pub pass: bool,
    /// Whether any requirement was given.
    pub judged: bool,
    /// Presets used.
    pub presets: Vec<PresetInfo>,
    /// Runs judged.
    pub n_runs: usize,
    /// Runs that violate at least one run requirement.
    pub n_runs_failing: usize,
    /// Flights that failed (`status = failed`).
    pub n_flights_failed: usize,
    /// Requirements that do not hold.
    pub n_requirements_failing: usize,
    /// Every requirement, run requirements first.
    pub requirements: Vec<RequirementVerdict>,
    /// Every run, by index.
    pub runs: Vec<RunVerdict>,
}

/// The swept parameter columns of `rows` (numeric input columns whose value
/// differs between rows), with `speed_m_s` and `delay_s` always included.
fn swept_parameters(rows: &[JudgedRow]) -> Vec<&'static str> {
    param_columns()
        .into_iter()
        .filter(|&c| c != "index" && c != "seed")
        .filter(|&c| {
            let mut vals = rows.iter().filter_map(|r| {
                r.cells
                    .iter()
                    .find(|(n, _)| *n == c)
                    .and_then(|(_, v)| v.number())
                    .map(f64::to_bits)
            });
            let first = vals.next();
            first.is_some()
                && (c == "speed_m_s" || c == "delay_s" || vals.any(|v| Some(v) != first))
        })
        .collect()
}

fn parameters(r: &JudgedRow, swept: &[&'static str]) -> BTreeMap<String, Num> {
    swept
        .iter()
        .map(|&c| (c.to_string(), Num(r.number(c))))
        .collect()
}

fn worst_run(r: &JudgedRow, value: f64, swept: &[&'static str]) -> RequirementWorstRun {
    RequirementWorstRun {
        index: r.index,
        scheme: r.scheme.clone(),
        plant: r.plant.clone(),
        value: Num(value),
        parameters: parameters(r, swept),
        failure_reason: r.failure.clone(),
    }
}

/// Whether a row's margins were not measured (for whatever reason).
fn unmeasured(r: &JudgedRow) -> bool {
    !r.margins_measured()
}

/// Judges `rows` against `req` (see the module docs). `margins_enabled`:
/// whether the runs were meant to measure margins (else no run counts as
/// unmeasured).
pub fn judge(
    campaign: &str,
    req: &Requirements,
    rows: &[JudgedRow],
    margins_enabled: bool,
) -> Verdict {
    let swept = swept_parameters(rows);
    let mut runs: Vec<RunVerdict> = Vec::with_capacity(rows.len());
    let mut requirements = Vec::new();
    let mut counts = vec![(0usize, 0usize, 0usize); req.runs.len()];
    let mut worst: Vec<Option<(f64, usize, f64)>> = vec![None; req.runs.len()];
    let mut worst_measured = worst.clone();
    for (i, r) in rows.iter().enumerate() {
        let mut checks = Vec::with_capacity(req.runs.len());
        for (k, q) in req.runs.iter().enumerate() {
            let v = r.number(&q.column);
            // A value that is not a result of the run (a failed flight's
            // partial-trace metrics, unmeasured margins) counts as missing.
            let judged = r.counted(&q.column);
            let pass = q.bound.holds(judged);
            let c = &mut counts[k];
            if pass {
                c.0 += 1;
            } else {
                c.1 += 1;
                c.2 += usize::from(judged.is_nan());
            }
            if let Some(s) = q.bound.slack(judged) {
                if worst[k].is_none_or(|(ws, _, _)| s < ws) {
                    worst[k] = Some((s, i, v));
                }
                if !judged.is_nan() && worst_measured[k].is_none_or(|(ws, _, _)| s < ws) {
                    worst_measured[k] = Some((s, i, v));
                }
            }
            checks.push(Check {
                requirement: q.column.clone(),
                value: Num(v),
                bound: q.bound.describe(),
                pass,
                robustness: Num(q.bound.robustness(judged)),
                missing: judged.is_nan().then(|| r.missing_reason(&q.column)),
            });
        }
        runs.push(RunVerdict {
            index: r.index,
            scheme: r.scheme.clone(),
            plant: r.plant.clone(),
            status: if r.ok { "ok" } else { "failed" }.into(),
            failure_reason: r.failure.clone(),
            margins_status: r.margins_status.clone(),
            pass: checks.iter().all(|c| c.pass),
            checks,
            parameters: parameters(r, &swept),
        });
    }
    for (k, q) in req.runs.iter().enumerate() {
        let (passed, failed, missing) = counts[k];
        requirements.push(RequirementVerdict {
            name: q.column.clone(),
            scope: Scope::Run,
            bound: q.bound,
            bound_text: q.bound.describe(),
            source: q.source.clone(),
            pass: failed == 0,
            passed,
            failed,
            missing,
            value: Num(f64::NAN),
            worst: worst[k].map(|(_, i, v)| worst_run(&rows[i], v, &swept)),
            worst_measured: worst_measured[k].map(|(_, i, v)| worst_run(&rows[i], v, &swept)),
            robustness: Num(worst[k].map_or(f64::NAN, |(s, _, _)| s)),
            rarity: crate::campaign::results::rarity::Rarity::of(
                failed as u64,
                (passed + failed) as u64,
            ),
        });
    }
    for c in &req.campaign {
        let counted = |r: &JudgedRow| match c.metric {
            CampaignMetric::FailureRate => !r.ok,
            CampaignMetric::UnmeasuredMarginRate => margins_enabled && unmeasured(r),
        };
        let n = rows.iter().filter(|r| counted(r)).count();
        let rate = if rows.is_empty() {
            0.0
        } else {
            n as f64 / rows.len() as f64
        };
        let first = rows.iter().find(|r| counted(r));
        requirements.push(RequirementVerdict {
            name: c.metric.key().to_string(),
            scope: Scope::Campaign,
            bound: c.bound,
            bound_text: c.bound.describe(),
            source: "campaign".into(),
            pass: c.bound.holds(rate),
            passed: rows.len() - n,
            failed: n,
            missing: 0,
            value: Num(rate),
            worst: first.map(|r| worst_run(r, f64::NAN, &swept)),
            worst_measured: None,
            robustness: Num(c.bound.robustness(rate)),
            rarity: crate::campaign::results::rarity::Rarity::of(n as u64, rows.len() as u64),
        });
    }
    let n_requirements_failing = requirements.iter().filter(|r| !r.pass).count();
    Verdict {
        campaign: campaign.to_string(),
        pass: n_requirements_failing == 0,
        judged: !req.is_empty(),
        presets: req
            .presets
            .iter()
            .map(|p| PresetInfo {
                name: p.clone(),
                source: PRESETS
                    .iter()
                    .find(|q| q.name == p)
                    .map_or("", |q| q.source)
                    .to_string(),
            })
            .collect(),
        n_runs: rows.len(),
        n_runs_failing: runs.iter().filter(|r| !r.pass).count(),
        n_flights_failed: rows.iter().filter(|r| !r.ok).count(),
        n_requirements_failing,
        requirements,
        runs,
    }
}

/// Judges a campaign's records (see [`judge`]).
pub fn judge_records(
    campaign: &str,
    req: &Requirements,
    records: &[RunRecord],
    margins_enabled: bool,
) -> Verdict {
    let rows: Vec<JudgedRow> = records.iter().map(JudgedRow::of_record).collect();
    judge(campaign, req, &rows, margins_enabled)
}

/// A value for reports: `missing` for NaN, else 4 significant digits
/// without trailing zeros.
fn value_text(v: f64) -> String {
    if v.is_nan() {
        "missing".into()
    } else {
        fmt_short(v, 4)
    }
}

fn params_text(p: &BTreeMap<String, Num>) -> String {
    p.iter()
        .map(|(k, v)| format!("{k}={}", value_text(v.0)))
        .collect::<Vec<_>>()
        .join(" ")
}

impl Verdict {
    /// One line for the terminal: `PASS` / `FAIL` with the counts.
    pub fn headline(&self) -> String {
        if !self.judged {
            return "verdict: PASS (no requirements given)".into();
        }
        format!(
            "verdict: {} ({} of {} requirements failed; {} of {} runs violate a run requirement)",
            if self.pass { "PASS" } else { "FAIL" },
            self.n_requirements_failing,
            self.requirements.len(),
            self.n_runs_failing,
            self.n_runs
        )
    }

    /// The failing requirements, one line each, naming their failing runs
    /// (the first `max_runs`).
    pub fn failures(&self, max_runs: usize) -> Vec<String> {
        self.requirements
            .iter()
            .filter(|q| !q.pass)
            .map(|q| match q.scope {
                Scope::Run => {
                    let bad: Vec<String> = self
                        .runs
                        .iter()
                        .filter_map(|r| {
                            r.checks
                                .iter()
                                .find(|c| c.requirement == q.name && !c.pass)
                                .map(|c| {
                                    let v =
                                        c.missing.clone().unwrap_or_else(|| value_text(c.value.0));
                                    format!("run {} ({v})", r.index)
                                })
                        })
                        .collect();
                    let more = bad.len().saturating_sub(max_runs);
                    format!(
                        "FAIL {} {}: {} of {} runs fail{}: {}{}",
                        q.name,
                        q.bound_text,
                        q.failed,
                        q.passed + q.failed,
                        if q.missing > 0 {
                            format!(" ({} missing)", q.missing)
                        } else {
                            String::new()
                        },
                        bad.into_iter()
                            .take(max_runs)
                            .collect::<Vec<_>>()
                            .join(", "),
                        if more > 0 {
                            format!(" and {more} more")
                        } else {
                            String::new()
                        }
                    )
                }
                Scope::Campaign => format!(
                    "FAIL {} {}: {} ({} of {} runs)",
                    q.name,
                    q.bound_text,
                    value_text(q.value.0),
                    q.failed,
                    q.passed + q.failed
                ),
            })
            .collect()
    }

    /// The verdict section that opens `summary.md`.
    pub fn render_markdown(&self) -> String {
        let mut md = String::new();
        if !self.judged {
            md.push_str("## Verdict: PASS (no requirements given)\n\nThe spec has no `[requirements]` (nor was `--require FILE` given): nothing is judged.\n\n");
            return md;
        }
        let _ = writeln!(
            md,
            "## Verdict: {}\n\n{} of {} requirements failed; {} of {} runs violate at least one run requirement ({} flights failed).",
            if self.pass { "PASS" } else { "FAIL" },
            self.n_requirements_failing,
            self.requirements.len(),
            self.n_runs_failing,
            self.n_runs,
            self.n_flights_failed
        );
        for p in &self.presets {
            let _ = writeln!(md, "Preset `{}`: {}.", p.name, p.source);
        }
        md.push('\n');
        let mut t = MarkdownTable::new([
            "requirement",
            "bound",
            "source",
            "result",
            "runs passed",
            "runs failed (missing)",
            "rate",
            "worst measured run",
            "its value",
            "its parameters",
        ]);
        for q in &self.requirements {
            let (wi, wv, wp) = q.worst_measured.as_ref().or(q.worst.as_ref()).map_or(
                ("-".to_string(), "-".to_string(), String::new()),
                |w| {
                    let mut p = format!("{} on {}", w.scheme, w.plant);
                    let rest = params_text(&w.parameters);
                    if !rest.is_empty() {
                        p.push(' ');
                        p.push_str(&rest);
                    }
                    if !w.failure_reason.is_empty() {
                        p.push_str(&format!(" (failed: {})", w.failure_reason));
                    }
                    (
                        w.index.to_string(),
                        if q.scope == Scope::Run {
                            value_text(w.value.0)
                        } else {
                            "-".into()
                        },
                        p,
                    )
                },
            );
            t.push_row([
                format!("`{}`", q.name),
                q.bound_text.clone(),
                q.source.clone(),
                if q.pass { "pass" } else { "**FAIL**" }.to_string(),
                q.passed.to_string(),
                format!("{} ({})", q.failed, q.missing),
                if q.scope == Scope::Campaign {
                    value_text(q.value.0)
                } else {
                    "-".into()
                },
                wi,
                wv,
                wp,
            ]);
        }
        let _ = writeln!(
            md,
            "{}\nMissing values (NaN: failed flight, margin not measured) fail a requirement unless it says `allow_missing = true`. The worst measured run is the one nearest to (or furthest beyond) the bound among the runs with a value; for a rate, the first run it counts. Per-run results are in `verdict.json` and `junit.xml`.\n",
            t.render()
        );
        md.push_str(&self.render_rarity_markdown());
        md
    }

    /// The per-run robustness of every run requirement as CSV: `index`,
    /// `scheme`, `plant`, then one `rob_<column>` per run requirement
    /// ([`Bound::robustness`]: in the column's unit, negative when
    /// violated, `-inf` for a missing value, empty where missing values are
    /// allowed). `None` without run requirements.
    pub fn render_robustness_csv(&self) -> Option<String> {
        let names: Vec<&str> = self
            .requirements
            .iter()
            .filter(|q| q.scope == Scope::Run)
            .map(|q| q.name.as_str())
            .collect();
        if names.is_empty() {
            return None;
        }
        let mut out = String::from("index,scheme,plant");
        for n in &names {
            let _ = write!(out, ",rob_{n}");
        }
        out.push('\n');
        for r in &self.runs {
            let _ = write!(out, "{},{},{}", r.index, r.scheme, r.plant);
            for n in &names {
                let v = r
                    .checks
                    .iter()
                    .find(|c| c.requirement == *n)
                    .map_or(f64::NAN, |c| c.robustness.0);
                if v.is_nan() {
                    out.push(',');
                } else {
                    let _ = write!(out, ",{v}");
                }
            }
            out.push('\n');
        }
        Some(out)
    }

    /// How rare the failures of each requirement are (the table under the
    /// verdict in `summary.md`, [`crate::campaign::results::rarity`]).
    pub fn render_rarity_markdown(&self) -> String {
        let mut t = MarkdownTable::new([
            "requirement",
            "least robustness",
            "failures / runs",
            "fraction",
            "95 % upper bound (Clopper-Pearson)",
            "zero-failure runs for p < 1e-3",
        ]);
        for q in &self.requirements {
            let r = &q.rarity;
            t.push_row([
                format!("`{}`", q.name),
                value_text(q.robustness.0),
                format!("{} / {}", r.failures, r.runs),
                value_text(r.fraction.0),
                value_text(r.upper_bound.0),
                r.runs_for_target.to_string(),
            ]);
        }
        format!(
            "### How rare\n\n{}\nRobustness is value minus bound in the column's unit (negative: violated; `-inf`: missing, a violation); per run in `robustness.csv`. The upper bound is exact for independent runs drawn from the dispersions (random or Latin-hypercube sampling); on a grid it bounds the failing fraction of the grid. A campaign of the last column's runs with no failure bounds the failure probability below 1e-3 at 95 % confidence.\n\n",
            t.render()
        )
    }

    /// The JUnit XML report (see the module docs), every run's time 0.
    pub fn render_junit(&self) -> String {
        self.render_junit_timed(&BTreeMap::new())
    }

    /// The JUnit XML report with each run's wall time (s) from `times` (by
    /// run index; a run without one gets 0); a suite's time is the sum of
    /// its cases'.
    pub fn render_junit_timed(&self, times: &BTreeMap<u64, f64>) -> String {
        let time = |i: u64| times.get(&i).copied().unwrap_or(0.0);
        let secs = |t: f64| format!("{t:.3}");
        let mut groups: Vec<((&str, &str), Vec<&RunVerdict>)> = Vec::new();
        for r in &self.runs {
            let key = (r.scheme.as_str(), r.plant.as_str());
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, v)) => v.push(r),
                None => groups.push((key, vec![r])),
            }
        }
        let campaign_reqs: Vec<&RequirementVerdict> = self
            .requirements
            .iter()
            .filter(|q| q.scope == Scope::Campaign)
            .collect();
        let tests = self.runs.len() + campaign_reqs.len();
        let failures = self.n_runs_failing + campaign_reqs.iter().filter(|q| !q.pass).count();
        let total: f64 = self.runs.iter().map(|r| time(r.index)).sum();
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            x,
            "<testsuites name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\" time=\"{}\">",
            xml_escape(&format!("imcpitch campaign {}", self.campaign)),
            secs(total)
        );
        let name = xml_escape(&self.campaign);
        for ((scheme, plant), runs) in &groups {
            let f = runs.iter().filter(|r| !r.pass).count();
            let _ = writeln!(
                x,
                "  <testsuite name=\"{name}: {} on {}\" tests=\"{}\" failures=\"{f}\" errors=\"0\" skipped=\"0\" time=\"{}\">",
                xml_escape(scheme),
                xml_escape(plant),
                runs.len(),
                secs(runs.iter().map(|r| time(r.index)).sum())
            );
            let class = xml_escape(&format!("imcpitch.{}.{scheme}.{plant}", self.campaign));
            for r in runs {
                let p = params_text(&r.parameters);
                let case = if p.is_empty() {
                    format!("run {}", r.index)
                } else {
                    format!("run {}: {p}", r.index)
                };
                let _ = write!(
                    x,
                    "    <testcase name=\"{}\" classname=\"{class}\" time=\"{}\"",
                    xml_escape(&case),
                    secs(time(r.index))
                );
                let bad: Vec<&Check> = r.checks.iter().filter(|c| !c.pass).collect();
                let flight = if r.status == "ok" {
                    "flight completed".to_string()
                } else {
                    format!("flight failed: {}", r.failure_reason)
                };
                if bad.is_empty() {
                    let _ = writeln!(
                        x,
                        ">\n      <system-out>{}</system-out>\n    </testcase>",
                        xml_escape(&flight)
                    );
                    continue;
                }
                let msg: Vec<String> = bad
                    .iter()
                    .map(|c| {
                        if let Some(why) = &c.missing {
                            format!("{} missing ({why}), needs {}", c.requirement, c.bound)
                        } else {
                            format!(
                                "{} = {}, needs {}",
                                c.requirement,
                                fmt_short(c.value.0, 6),
                                c.bound
                            )
                        }
                    })
                    .collect();
                let _ = writeln!(
                    x,
                    ">\n      <failure message=\"{}\" type=\"requirement\">{}</failure>\n      <system-out>{}</system-out>\n    </testcase>",
                    xml_escape(&msg.join("; ")),
                    xml_escape(&format!("{}\n{flight}", msg.join("\n"))),
                    xml_escape(&flight)
                );
            }
            x.push_str("  </testsuite>\n");
        }
        if !campaign_reqs.is_empty() {
            let f = campaign_reqs.iter().filter(|q| !q.pass).count();
            let _ = writeln!(
                x,
                "  <testsuite name=\"{name}: campaign\" tests=\"{}\" failures=\"{f}\" errors=\"0\" skipped=\"0\" time=\"0\">",
                campaign_reqs.len()
            );
            let class = xml_escape(&format!("imcpitch.{}.campaign", self.campaign));
            for q in campaign_reqs {
                let _ = write!(
                    x,
                    "    <testcase name=\"{}\" classname=\"{class}\" time=\"0\"",
                    xml_escape(&format!("{} {}", q.name, q.bound_text))
                );
                if q.pass {
                    x.push_str("/>\n");
                } else {
                    let msg = format!(
                        "{} = {} ({} of {} runs), needs {}",
                        q.name,
                        value_text(q.value.0),
                        q.failed,
                        q.passed + q.failed,
                        q.bound_text
                    );
                    let _ = writeln!(
                        x,
                        ">\n      <failure message=\"{0}\" type=\"requirement\">{0}</failure>\n    </testcase>",
                        xml_escape(&msg)
                    );
                }
            }
            x.push_str("  </testsuite>\n");
        }
        x.push_str("</testsuites>\n");
        x
    }
}

/// Escapes text for an XML attribute or element, dropping the characters
/// XML 1.0 does not allow (control characters other than tab, newline and
/// carriage return).
fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            '\r' => o.push_str("&#13;"),
            '\t' => o.push_str("&#9;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => o.push(c),
        }
    }
    o
}

/// Writes `verdict.json` and `junit.xml` into `dir` (atomically), the
/// test durations from the folder's run times
/// ([`crate::campaign::run::times::read_run_times`]).
///
/// # Errors
/// Report errors naming the file.
pub fn write_verdict(dir: &Path, v: &Verdict) -> Result<(), CampaignError> {
    write_json_atomic(dir.join(VERDICT_JSON), v)?;
    let rob = dir.join(ROBUSTNESS_CSV);
    match v.render_robustness_csv() {
        Some(text) => write_atomic(&rob, text.as_bytes())?,
        None => match std::fs::remove_file(&rob) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => {
                return Err(crate::report::ReportError::Io {
                    op: "remove the old",
                    path: rob,
                    source,
                }
                .into())
            }
        },
    }
    let times = crate::campaign::run::times::read_run_times(dir);
    write_atomic(dir.join(JUNIT_XML), v.render_junit_timed(&times).as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: u64, plant: &str, ok: bool, cells: &[(&'static str, f64)]) -> JudgedRow {
        let mut c = vec![
            ("index", Cell::Number(index as f64)),
            ("speed_m_s", Cell::Number(12.0 + index as f64)),
            ("delay_s", Cell::Number(0.05)),
        ];
        c.extend(cells.iter().map(|&(n, v)| (n, Cell::Number(v))));
        // Measured margins: every nl_* cell has a value.
        let measured = cells
            .iter()
            .all(|(n, v)| !n.starts_with("nl_") || !v.is_nan());
        JudgedRow {
            index,
            scheme: "imc-i".into(),
            plant: plant.into(),
            ok,
            failure: if ok { String::new() } else { "stall".into() },
            margins_status: if measured { "measured" } else { "not-measured" }.into(),
            cells: c,
        }
    }

    fn req(text: &str) -> Requirements {
        Requirements::from_file_toml(text, "t.toml").unwrap()
    }

    #[test]
    fn counts_worst_run_and_missing() {
        let rows = [
            row(
                0,
                "identified",
                true,
                &[("nl_pm_deg", 50.0), ("nl_dm_s", 0.2)],
            ),
            row(
                1,
                "identified",
                true,
                &[("nl_pm_deg", 40.0), ("nl_dm_s", 0.1)],
            ),
            row(
                2,
                "physical",
                false,
                &[("nl_pm_deg", f64::NAN), ("nl_dm_s", f64::NAN)],
            ),
            row(
                3,
                "physical",
                true,
                &[("nl_pm_deg", 44.0), ("nl_dm_s", f64::INFINITY)],
            ),
        ];
        let r = req("[requirements]\nnl_pm_deg = { min = 45 }\nnl_dm_s = { min = 0.05, allow_missing = true }\nfailure_rate = { max = 0.3 }\n");
        let v = judge("t", &r, &rows, true);
        assert!(!v.pass);
        assert_eq!(v.n_runs_failing, 3);
        assert_eq!(v.n_flights_failed, 1);
        let pm = &v
            .requirements
            .iter()
            .find(|q| q.name == "nl_pm_deg")
            .unwrap();
        assert_eq!((pm.passed, pm.failed, pm.missing), (1, 3, 1));
        let w = pm.worst.as_ref().unwrap();
        assert_eq!(w.index, 2, "a missing value is the worst");
        assert!(w.value.0.is_nan());
        assert_eq!(w.failure_reason, "stall");
        assert_eq!(w.parameters["speed_m_s"], Num(14.0));
        let wm = pm.worst_measured.as_ref().unwrap();
        assert_eq!((wm.index, wm.value), (1, Num(40.0)));
        let dm = &v.requirements.iter().find(|q| q.name == "nl_dm_s").unwrap();
        assert!(dm.pass, "allow_missing: run 2 passes, inf passes a min");
        assert_eq!(dm.worst.as_ref().unwrap().index, 1, "least slack");
        let fr = v
            .requirements
            .iter()
            .find(|q| q.name == "failure_rate")
            .unwrap();
        assert_eq!(fr.value, Num(0.25));
        assert!(fr.pass);
        assert_eq!(v.runs[0].checks.len(), 2);
        assert!(v.runs[0].pass && !v.runs[1].pass);
        assert_eq!(v.failures(10).len(), 1);
        assert!(
            v.failures(10)[0].contains("run 1 (40)")
                && v.failures(10)[0].contains("run 2 (flight failed, margins not measured)"),
            "{:?}",
            v.failures(10)
        );
    }

    #[test]
    fn a_failed_flight_never_passes_on_its_partial_values() {
        let rows = [
            row(0, "identified", true, &[("ts_s", 2.0)]),
            row(1, "identified", false, &[("ts_s", 1.0)]),
        ];
        let v = judge(
            "t",
            &req("[requirements]\nts_s = { max = 3 }\n"),
            &rows,
            true,
        );
        let q = &v.requirements[0];
        assert_eq!((q.passed, q.failed, q.missing), (1, 1, 1));
        assert_eq!(q.worst.as_ref().unwrap().index, 1);
        assert_eq!(
            v.runs[1].checks[0].value,
            Num(1.0),
            "the CSV value is reported"
        );
        let v = judge(
            "t",
            &req("[requirements]\nts_s = { max = 3, allow_missing = true }\n"),
            &rows,
            true,
        );
        assert!(v.pass);
    }

    #[test]
    fn unmeasured_margins_count_every_run_without_them_failed_flights_included() {
        let rows = [
            row(
                0,
                "identified",
                true,
                &[("nl_pm_deg", 30.0), ("lp_pm_deg", 31.0)],
            ),
            row(
                1,
                "identified",
                true,
                &[("nl_pm_deg", f64::NAN), ("lp_pm_deg", 31.0)],
            ),
            row(2, "identified", false, &[("nl_pm_deg", f64::NAN)]),
            row(
                3,
                "identified",
                true,
                &[("nl_pm_deg", 30.0), ("lp_pm_deg", f64::NAN)],
            ),
        ];
        let r = req("[requirements]\nunmeasured_margin_rate = { max = 0.0 }\n");
        let v = judge("t", &r, &rows, true);
        let q = &v.requirements[0];
        assert_eq!(q.value, Num(0.5), "run 1 and the failed run 2");
        assert!(!q.pass && !v.pass);
        assert_eq!(q.worst.as_ref().unwrap().index, 1);
        let off = judge("t", &r, &rows, false);
        assert!(off.pass, "margins disabled: nothing is unmeasured");
    }

    /// One count (issue 21, item 1): a failed flight whose probes measured
    /// its margins keeps them (they are judged by value), while its flight
    /// columns are missing: the rule of `record::counted`.
    #[test]
    fn a_failed_flight_keeps_its_measured_margins_and_loses_its_flight_values() {
        let rows = [
            row(
                0,
                "identified",
                false,
                &[("nl_pm_deg", 50.0), ("ts_s", 2.0)],
            ),
            row(
                1,
                "identified",
                true,
                &[("nl_pm_deg", f64::NAN), ("ts_s", 2.0)],
            ),
        ];
        let v = judge(
            "t",
            &req("[requirements]\nnl_pm_deg = { min = 45 }\nts_s = { max = 3 }\n"),
            &rows,
            true,
        );
        let pm = &v.requirements[0];
        assert_eq!((pm.passed, pm.failed, pm.missing), (1, 1, 1));
        assert!(v.runs[0].checks[0].pass && v.runs[0].checks[0].missing.is_none());
        assert_eq!(
            v.runs[1].checks[0].missing.as_deref(),
            Some("margins not-measured")
        );
        let ts = &v.requirements[1];
        assert_eq!((ts.passed, ts.failed, ts.missing), (1, 1, 1));
        assert_eq!(
            v.runs[0].checks[1].missing.as_deref(),
            Some("flight failed")
        );
        assert_eq!(v.runs[0].margins_status, "measured");
        let lines = v.failures(10);
        assert!(
            lines
                .iter()
                .any(|l| l.contains("run 1 (margins not-measured)"))
                && lines.iter().any(|l| l.contains("run 0 (flight failed)")),
            "{lines:?}"
        );
    }

    /// The stated rule for campaign rates over failed flights: a campaign
    /// whose every flight failed before its probes fails
    /// `unmeasured_margin_rate` (it used to pass it alone).
    #[test]
    fn unmeasured_margin_rate_fails_when_every_flight_failed_before_its_probes() {
        let rows = [
            row(0, "identified", false, &[("nl_pm_deg", f64::NAN)]),
            row(1, "identified", false, &[("nl_pm_deg", f64::NAN)]),
        ];
        let v = judge(
            "t",
            &req("[requirements]\nunmeasured_margin_rate = { max = 0.1 }\n"),
            &rows,
            true,
        );
        assert!(!v.pass);
        assert_eq!(v.requirements[0].value, Num(1.0));
    }

    #[test]
    fn no_requirements_pass_and_empty_shards_have_zero_rates() {
        let v = judge(
            "t",
            &Requirements::default(),
            &[row(0, "linear", false, &[])],
            true,
        );
        assert!(v.pass && !v.judged);
        assert!(v.render_markdown().contains("PASS (no requirements given)"));
        let r = req("[requirements]\nfailure_rate = { max = 0.0 }\n");
        let v = judge("t", &r, &[], true);
        assert!(v.pass);
        assert_eq!(v.requirements[0].value, Num(0.0));
    }

    #[test]
    fn json_numbers_keep_non_finite_values_apart() {
        let s = serde_json::to_string(&[
            Num(1.5),
            Num(f64::NAN),
            Num(f64::INFINITY),
            Num(f64::NEG_INFINITY),
        ])
        .unwrap();
        assert_eq!(s, r#"[1.5,null,"inf","-inf"]"#);
    }

    #[test]
    fn junit_escapes_and_counts() {
        let mut bad = row(0, "identified", false, &[("nl_pm_deg", f64::NAN)]);
        bad.failure = "plant error: <JSBSim> \"x\" & \u{1b}[0m".into();
        let rows = [bad, row(1, "physical", true, &[("nl_pm_deg", 50.0)])];
        let r = req("[requirements]\nnl_pm_deg = { min = 45 }\nfailure_rate = { max = 0.0 }\n");
        let x = judge("t&t", &r, &rows, true).render_junit();
        assert!(x.contains("tests=\"3\" failures=\"2\""), "{x}");
        assert!(x.contains("&lt;JSBSim&gt; &quot;x&quot; &amp; [0m"), "{x}");
        assert!(!x.contains('\u{1b}'));
        assert_eq!(x.matches("<testsuite ").count(), 3);
        assert_eq!(x.matches("<testcase ").count(), 3);
        assert!(
            x.contains("nl_pm_deg missing (flight failed, margins not measured), needs &gt;= 45"),
            "{x}"
        );
    }
}
