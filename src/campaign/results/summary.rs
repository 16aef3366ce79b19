//! The campaign summary: the verdict table at the top (see
//! [`crate::campaign::results::verdict`]), then statistics over the rows (percentiles, failure
//! rate, failure reasons, worst runs with their parameters, the
//! nonlinear-minus-linear margin deltas), written as `summary.json` and
//! `summary.md`, plus the data of the plots (heat maps over speed x delay,
//! histograms, linear-vs-nonlinear scatter) drawn by [`crate::campaign::results::plots`].
//!
//! Percentiles are the linear interpolation between order statistics
//! (Hyndman & Fan 1996, definition 7, numpy's default) over the *finite*
//! values; infinite values (a margin not found inside the searched range)
//! are counted separately as `n_inf`, NaN (undefined, failed run) as
//! `n_nan`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use crate::campaign::results::loop_charts::LoopCharts;
use crate::campaign::results::verdict::{judge_records, write_verdict, Verdict};
use crate::campaign::run::record::{FailureKind, MarginsStatus, RunRecord};
use crate::campaign::spec::CampaignSpec;
use crate::campaign::CampaignError;
use crate::design::Scheme;
use crate::flight::PlantKind;
use crate::report::{fmt_sig, write_atomic, write_json_atomic, MarkdownTable};

pub use crate::campaign::results::stats::{percentile_sorted, Stats};

/// A column of the run table: name, unit, accessor.
pub type Column = (&'static str, &'static str, fn(&RunRecord) -> f64);

/// The summarised outcome columns.
pub const METRICS: [Column; 11] = [
    ("ts_s", "s", |r| r.ts_s),
    ("undershoot_rad", "rad", |r| r.undershoot_rad),
    ("peak_rad", "rad", |r| r.peak_rad),
    ("tzc_s", "s", |r| r.tzc_s),
    ("ss_error_rad", "rad", |r| r.ss_error_rad),
    ("saturation_time_s", "s", |r| r.saturation_time_s),
    ("min_airspeed_m_s", "m/s", |r| r.min_airspeed_m_s),
    ("max_alpha_rad", "rad", |r| r.max_alpha_rad),
    ("nl_gm_up_db", "dB", |r| r.nl.gm_up_db),
    ("nl_gm_low_db", "dB", |r| r.nl.gm_low_db),
    ("nl_dm_s", "s", |r| r.nl.dm_s),
];

/// A margin column group: name, unit, accessor of (nonlinear, sampled-data
/// linear, linear plant, linear `Q_d`, the three deltas in that order, and
/// the rate check's two: `d_rate`, `d_ls2x`).
pub type MarginColumn = (&'static str, &'static str, fn(&RunRecord) -> [f64; 9]);

macro_rules! margin_column {
    ($name:expr, $unit:expr, $f:ident) => {
        ($name, $unit, |r: &RunRecord| paste_margin!(r, $f))
    };
}

/// The nine columns of one margin field `f`: `nl_f, ls_f, lp_f, lq_f,
/// d_ls_f, d_lp_f, d_lq_f, d_rate_f, d_ls2x_f`.
macro_rules! paste_margin {
    ($r:ident, $f:ident) => {
        [
            $r.nl.$f,
            $r.ls.$f,
            $r.lp.$f,
            $r.lq.$f,
            $r.d_ls.$f,
            $r.d_lp.$f,
            $r.d_lq.$f,
            $r.d_rate.$f,
            $r.d_ls2x.$f,
        ]
    };
}

/// The margins, nonlinear and the three linear references, and their
/// deltas.
pub const MARGIN_COLUMNS: [MarginColumn; 8] = [
    margin_column!("upper gain margin", "dB", gm_up_db),
    margin_column!("lower gain margin", "dB", gm_low_db),
    margin_column!("delay margin", "s", dm_s),
    margin_column!("phase margin", "deg", pm_deg),
    margin_column!("crossover frequency", "rad/s", wc_rad_s),
    margin_column!("disk margin (alpha)", "-", disk_alpha),
    margin_column!("disk gain margin", "dB", disk_gm_up_db),
    margin_column!("disk phase margin", "deg", disk_pm_deg),
];

/// One margin: nonlinear, linear references and the deltas, as statistics
/// over the runs whose margins were measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginStats {
    /// Which margin.
    pub margin: String,
    /// Unit.
    pub unit: String,
    /// Measured in the nonlinear loop.
    pub nonlinear: Stats,
    /// Linear, the sampled-data loop as flown on the plant's linearisation.
    pub linear_sampled: Stats,
    /// Linear, the continuous controller on the plant's linearisation.
    pub linear_plant: Stats,
    /// Linear, from the nominal `Q_d` at the run's delay.
    pub linear_qd: Stats,
    /// nonlinear - linear_sampled: the aircraft against its own
    /// linearisation (its nonlinearity and the integration at the run's
    /// JSBSim rate together).
    pub delta_vs_sampled: Stats,
    /// nonlinear - linear_plant.
    pub delta_vs_plant: Stats,
    /// nonlinear - linear_qd.
    pub delta_vs_qd: Stats,
    /// nonlinear - nonlinear at twice the JSBSim rate: what halving the
    /// integration step moves (`[margins] rate_check`; empty without it).
    pub delta_rate: Stats,
    /// nonlinear at twice the JSBSim rate - linear_sampled.
    pub delta_vs_sampled_2x: Stats,
}

/// A run whose nonlinear margins could not be measured, or whose probes
/// saw a slow drift.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginIssue {
    /// Run index.
    pub index: u64,
    /// Trim speed (m/s).
    pub speed_m_s: f64,
    /// Command delay (s).
    pub delay_s: f64,
    /// `margins_status` of the run.
    pub status: String,
    /// The mode that diverged: "pitch loop" (an oscillatory mode of the
    /// loop grows), "flight failed" (the probe left the envelope), or
    /// "drift" (a slow non-oscillatory mode, the speed at trim throttle),
    /// with its rate.
    pub mode: String,
    /// The run's note.
    pub note: String,
}

/// A worst run and why it was picked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstRun {
    /// The criterion ("longest settling time", ...).
    pub criterion: String,
    /// Value of the criterion.
    pub value: f64,
    /// Run index (row of `runs.csv`).
    pub index: u64,
    /// Trim speed (m/s).
    pub speed_m_s: f64,
    /// Command delay (s).
    pub delay_s: f64,
    /// Every swept parameter of the run other than speed and delay.
    pub other_params: String,
    /// Failure reason (empty if the flight completed).
    pub failure: String,
}

/// Statistics of one scheme x plant group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupSummary {
    /// Scheme.
    pub scheme: Scheme,
    /// Plant.
    pub plant: PlantKind,
    /// Runs in the group.
    pub runs: usize,
    /// Failed runs.
    pub failed: usize,
    /// `failed / runs`.
    pub failure_rate: f64,
    /// Failure categories and their counts.
    pub failure_reasons: BTreeMap<String, usize>,
    /// Statistics of the outcome columns, over the completed flights.
    pub metrics: BTreeMap<String, Stats>,
    /// The margins and their deltas, over the runs whose margins were
    /// measured (`margins_status = measured`, failed main flights
    /// included: the probes fly from trim).
    pub margins: Vec<MarginStats>,
    /// Runs with margins asked for: how many were measured.
    pub margins_measured: usize,
    /// Runs whose margins could not be measured, and runs with a drift,
    /// each with its reason.
    pub margin_issues: Vec<MarginIssue>,
    /// Worst runs.
    pub worst: Vec<WorstRun>,
}

/// The whole summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Campaign name.
    pub name: String,
    /// Spec description.
    pub description: String,
    /// Evaluator.
    pub evaluator: String,
    /// Runs.
    pub runs: usize,
    /// Failed runs.
    pub failed: usize,
    /// `failed / runs`.
    pub failure_rate: f64,
    /// Swept parameters (name: distinct values seen).
    pub swept: BTreeMap<String, usize>,
    /// The failed flights by cause, largest first: where they sit in the
    /// sweep, why, and what to change.
    pub failures: Vec<FailureFinding>,
    /// Per scheme x plant.
    pub groups: Vec<GroupSummary>,
    /// Where the session that wrote this summary spent its CPU time
    /// (absent when not measured: a merge, a report of recorded rows).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<crate::profile::SessionTime>,
    /// The worst case a `[search]` found (absent for a sampled campaign).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchSummary>,
}

/// The summary's digest of a search (`search.json` holds the whole).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchSummary {
    /// The method.
    pub method: crate::campaign::search::SearchMethod,
    /// The objective's name.
    pub objective: String,
    /// Min or max.
    pub goal: crate::campaign::search::Goal,
    /// Runs flown.
    pub runs_used: usize,
    /// The worst case over every search.
    pub worst: Option<crate::campaign::search::OverallWorst>,
    /// The convergence plot's file.
    pub convergence_plot: Option<String>,
    /// Subset simulation: each search's probability estimate.
    pub probabilities: Vec<crate::campaign::search::subset::SubsetResult>,
}

/// The failed flights of one cause ([`failure_category`]), as a finding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureFinding {
    /// The cause (`airspeed below limit`, `stall`, ...).
    pub category: String,
    /// Failed flights of this cause.
    pub runs: usize,
    /// The swept parameters that take one value over all of them, with the
    /// number of runs of the campaign at that value (`speed_m_s = 12`: 7 of
    /// 7 runs there fail).
    pub common: Vec<CommonValue>,
    /// What the rows say about why (empty when they say nothing).
    pub why: String,
    /// What to change (empty when there is nothing to suggest).
    pub remedy: String,
}

/// A parameter value shared by every failed flight of one cause.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CommonValue {
    /// The parameter column.
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// Runs of the campaign with this value.
    pub runs_at_value: usize,
}

impl FailureFinding {
    /// One line: `7 airspeed below limit: every run at speed_m_s = 12 (7
    /// of 7); the speed ... ; remedy: ...`.
    pub fn line(&self) -> String {
        let mut l = format!("{} {}", self.runs, self.category);
        let at: Vec<String> = self
            .common
            .iter()
            .map(|c| {
                let v = crate::report::fmt_short(c.value, 4);
                if c.runs_at_value == self.runs {
                    format!("every run at {} = {v}", c.parameter)
                } else {
                    format!(
                        "{} = {v} ({} of the {} runs there)",
                        c.parameter, self.runs, c.runs_at_value
                    )
                }
            })
            .collect();
        if !at.is_empty() {
            l.push_str(&format!(" ({})", at.join(", ")));
        }
        if !self.why.is_empty() {
            l.push_str(&format!(": {}", self.why));
        }
        if !self.remedy.is_empty() {
            l.push_str(&format!("; remedy: {}", self.remedy));
        }
        l
    }
}

/// The failed flights of `rows` by cause, largest first (see
/// [`FailureFinding`]): `swept` names the parameters that vary.
fn failure_findings(
    spec: &CampaignSpec,
    rows: &[RunRecord],
    swept: &[&str],
) -> Vec<FailureFinding> {
    let mut by: BTreeMap<String, Vec<&RunRecord>> = BTreeMap::new();
    for r in rows.iter().filter(|r| !r.ok()) {
        by.entry(failure_category(r)).or_default().push(r);
    }
    let mut out: Vec<FailureFinding> = by
        .into_iter()
        .map(|(category, failed)| {
            let common = PARAMS
                .iter()
                .filter(|(n, _)| swept.contains(n))
                .filter_map(|(n, f)| {
                    let v = f(failed[0]);
                    failed
                        .iter()
                        .all(|r| f(r).to_bits() == v.to_bits())
                        .then(|| CommonValue {
                            parameter: n.to_string(),
                            value: v,
                            runs_at_value: rows
                                .iter()
                                .filter(|r| f(r).to_bits() == v.to_bits())
                                .count(),
                        })
                })
                .collect();
            let kind = failed[0].failure_kind();
            let (why, remedy) = explain_failure(spec, kind, &failed);
            FailureFinding {
                category,
                runs: failed.len(),
                common,
                why,
                remedy,
            }
        })
        .collect();
    out.sort_by(|a, b| b.runs.cmp(&a.runs).then(a.category.cmp(&b.category)));
    out
}

/// Why flights of one cause failed, and what to change, where the rows and
/// the spec tell.
fn explain_failure(
    spec: &CampaignSpec,
    kind: Option<FailureKind>,
    failed: &[&RunRecord],
) -> (String, String) {
    use crate::flight::ThrottleLaw;
    let drift = failed
        .iter()
        .map(|r| r.ls_drift_per_s)
        .filter(|v| v.is_finite())
        .fold(f64::NAN, f64::min);
    match kind {
        Some(FailureKind::LowAirspeed) if spec.flight.throttle == ThrottleLaw::HoldTrim => {
            let why = if drift > 0.0 {
                format!(
                    "at trim throttle the airspeed is not held, and there the linearised loop's slow real mode grows (at {} 1/s or more, `ls_drift_per_s`): the speed decays until it leaves the envelope",
                    crate::report::fmt_short(drift, 2)
                )
            } else {
                "at trim throttle the airspeed is not held: the speed decays until it leaves the envelope".into()
            };
            (
                why,
                "fly these speeds with `throttle = \"airspeed-hold\"` in [flight] (the PI airspeed hold), or start the speed sweep above them".into(),
            )
        }
        Some(FailureKind::LowAirspeed) => (
            "the airspeed leaves the envelope even with the airspeed hold".into(),
            "start the speed sweep higher, or shorten the step".into(),
        ),
        Some(FailureKind::Stall) => (
            "the angle of attack passed the stall limit".into(),
            "a smaller step (`scenario = \"small\"`) or a higher speed".into(),
        ),
        _ => (String::new(), String::new()),
    }
}

/// The category a failed run is counted under: its kind in words
/// ([`FailureKind::label`]).
pub fn failure_category(r: &RunRecord) -> String {
    r.failure_kind()
        .map_or("unknown", FailureKind::label)
        .to_string()
}

/// A parameter column: name, accessor.
pub type ParamColumn = (&'static str, fn(&RunRecord) -> f64);

/// The swept parameter columns (name, accessor): one per dispersion axis
/// ([`crate::campaign::axes`]).
pub const PARAMS: [ParamColumn; crate::campaign::axes::N_AXES] = RunRecord::PARAMS;

fn distinct(values: impl Iterator<Item = f64>) -> usize {
    let mut v: Vec<u64> = values.map(f64::to_bits).collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

fn worst_of(
    rows: &[&RunRecord],
    criterion: &str,
    key: fn(&RunRecord) -> f64,
    largest: bool,
    swept: &[&str],
    k: usize,
) -> Vec<WorstRun> {
    let mut c: Vec<(&RunRecord, f64)> = rows
        .iter()
        .map(|r| (*r, key(r)))
        .filter(|(_, v)| v.is_finite())
        .collect();
    c.sort_by(|a, b| {
        let o = a.1.total_cmp(&b.1);
        (if largest { o.reverse() } else { o }).then(a.0.index.cmp(&b.0.index))
    });
    c.into_iter()
        .take(k)
        .map(|(r, value)| worst_run(r, criterion, value, swept))
        .collect()
}

fn worst_run(r: &RunRecord, criterion: &str, value: f64, swept: &[&str]) -> WorstRun {
    let other: Vec<String> = PARAMS
        .iter()
        .filter(|(n, _)| swept.contains(n) && *n != "speed_m_s" && *n != "delay_s")
        .map(|(n, f)| format!("{n}={}", fmt_sig(f(r), 4)))
        .collect();
    WorstRun {
        criterion: criterion.into(),
        value,
        index: r.index,
        speed_m_s: r.speed_m_s,
        delay_s: r.delay_s,
        other_params: other.join(" "),
        failure: r.failure_reason.clone(),
    }
}

/// Computes the summary of a campaign's rows.
pub fn summarize(spec: &CampaignSpec, evaluator: &str, rows: &[RunRecord]) -> Summary {
    let swept: BTreeMap<String, usize> = PARAMS
        .iter()
        .map(|(n, f)| (n.to_string(), distinct(rows.iter().map(f))))
        .filter(|(_, d)| *d > 1)
        .collect();
    let swept_names: Vec<&str> = swept.keys().map(String::as_str).collect();
    let mut groups = Vec::new();
    for &scheme in &spec.schemes {
        for &plant in &spec.plants {
            let g: Vec<&RunRecord> = rows
                .iter()
                .filter(|r| r.scheme == scheme && r.plant == plant)
                .collect();
            if g.is_empty() {
                continue;
            }
            let ok: Vec<&RunRecord> = g.iter().copied().filter(|r| r.ok()).collect();
            let failed = g.len() - ok.len();
            let mut failure_reasons = BTreeMap::new();
            for r in g.iter().filter(|r| !r.ok()) {
                *failure_reasons.entry(failure_category(r)).or_insert(0) += 1;
            }
            // Each column over the runs whose value counts (the one rule,
            // [`RunRecord::counted`]): flight columns over completed
            // flights, margins over the runs whose margins were measured.
            let metrics = METRICS
                .iter()
                .map(|(n, _, f)| {
                    let counted = g.iter().map(|r| r.counted(n, f(r)));
                    (n.to_string(), Stats::of(counted.filter(|v| !v.is_nan())))
                })
                .collect();
            let measured: Vec<&RunRecord> = g
                .iter()
                .copied()
                .filter(|r| r.margins_status == MarginsStatus::Measured)
                .collect();
            let margins = MARGIN_COLUMNS
                .iter()
                .map(|(n, u, f)| {
                    let col = |i: usize| Stats::of(measured.iter().map(|r| f(r)[i]));
                    MarginStats {
                        margin: n.to_string(),
                        unit: u.to_string(),
                        nonlinear: col(0),
                        linear_sampled: col(1),
                        linear_plant: col(2),
                        linear_qd: col(3),
                        delta_vs_sampled: col(4),
                        delta_vs_plant: col(5),
                        delta_vs_qd: col(6),
                        delta_rate: col(7),
                        delta_vs_sampled_2x: col(8),
                    }
                })
                .collect();
            let margin_issues = g
                .iter()
                .filter_map(|r| {
                    let mode = match r.margins_status {
                        MarginsStatus::LoopUnstable => format!(
                            "pitch loop: oscillatory mode grows at {} 1/s",
                            fmt_sig(r.nl_nominal_rate_per_s, 3)
                        ),
                        MarginsStatus::ProbeFailed => "flight failed in the probe".to_string(),
                        MarginsStatus::Hysteresis => {
                            "limit cycle through the surface's hysteresis".to_string()
                        }
                        MarginsStatus::Measured if r.nl_drift_per_s > 0.0 => format!(
                            "drift: slow non-oscillatory mode grows at {} 1/s (margins measured)",
                            fmt_sig(r.nl_drift_per_s, 3)
                        ),
                        MarginsStatus::NotMeasured if spec.margins.enabled => {
                            "not measured".to_string()
                        }
                        _ => return None,
                    };
                    Some(MarginIssue {
                        index: r.index,
                        speed_m_s: r.speed_m_s,
                        delay_s: r.delay_s,
                        status: r.margins_status.as_str().to_string(),
                        mode,
                        note: r.note.clone(),
                    })
                })
                .collect();
            let mut worst = Vec::new();
            for r in g.iter().filter(|r| !r.ok()).take(5) {
                worst.push(worst_run(
                    r,
                    "failed flight",
                    r.failure_time_s,
                    &swept_names,
                ));
            }
            worst.extend(worst_of(
                &ok,
                "longest settling time (s)",
                |r| r.ts_s,
                true,
                &swept_names,
                3,
            ));
            worst.extend(worst_of(
                &measured,
                "smallest nonlinear delay margin (s)",
                |r| r.nl.dm_s,
                false,
                &swept_names,
                3,
            ));
            worst.extend(worst_of(
                &measured,
                "smallest nonlinear upper gain margin (dB)",
                |r| r.nl.gm_up_db,
                false,
                &swept_names,
                3,
            ));
            worst.extend(worst_of(
                &measured,
                "largest |delay margin delta vs sampled-data linear| (s)",
                |r| r.d_ls.dm_s.abs(),
                true,
                &swept_names,
                3,
            ));
            groups.push(GroupSummary {
                scheme,
                plant,
                runs: g.len(),
                failed,
                failure_rate: failed as f64 / g.len() as f64,
                failure_reasons,
                metrics,
                margins,
                margins_measured: measured.len(),
                margin_issues,
                worst,
            });
        }
    }
    let failed = rows.iter().filter(|r| !r.ok()).count();
    let failures = failure_findings(spec, rows, &swept_names);
    Summary {
        name: spec.name.clone(),
        description: spec.description.clone(),
        evaluator: evaluator.into(),
        runs: rows.len(),
        failed,
        failure_rate: if rows.is_empty() {
            f64::NAN
        } else {
            failed as f64 / rows.len() as f64
        },
        swept,
        failures,
        groups,
        time: None,
        search: None,
    }
}

impl Summary {
    /// The first screen's line: the runs, the failed flights and their
    /// main cause with where it sits, why and the remedy.
    pub fn headline(&self) -> String {
        if self.runs == 0 {
            return "0 runs (none to fly in this shard)".into();
        }
        if self.failed == 0 {
            return format!("{} runs, every flight completed", self.runs);
        }
        let mut l = format!(
            "{} runs, {} flights failed ({:.1} %)",
            self.runs,
            self.failed,
            100.0 * self.failure_rate
        );
        if let Some(f) = self.failures.first() {
            l.push_str(&format!(": {}", f.line()));
            if self.failures.len() > 1 {
                l.push_str(&format!(
                    " (and {} of {} other causes: summary.md)",
                    self.failed - f.runs,
                    self.failures.len() - 1
                ));
            }
        }
        l
    }
}

/// `inf`, `-inf` or `+-inf` counts of a column, for the tables.
fn inf_label(s: &Stats) -> String {
    match (s.n_inf - s.n_neg_inf, s.n_neg_inf) {
        (0, 0) => String::new(),
        (p, 0) => format!("{p} inf"),
        (0, m) => format!("{m} -inf"),
        (p, m) => format!("{p} inf, {m} -inf"),
    }
}

fn stats_cells(s: &Stats) -> Vec<String> {
    let mut v = vec![
        s.n.to_string(),
        fmt_sig(s.p05, 3),
        fmt_sig(s.p50, 3),
        fmt_sig(s.p95, 3),
        fmt_sig(s.min, 3),
        fmt_sig(s.max, 3),
    ];
    v.push(inf_label(s));
    v
}

/// Renders the summary as Markdown, opening with the verdict table.
/// `plots` lists the SVG files written.
pub fn render_markdown(
    s: &Summary,
    verdict: &Verdict,
    plots: &[String],
    timing: Option<&str>,
) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Campaign `{}`\n", s.name);
    md.push_str(&verdict.render_markdown());
    if !s.description.is_empty() {
        let _ = writeln!(md, "{}\n", s.description);
    }
    let failed = if s.runs == 0 {
        "none to fly (an empty shard)".to_string()
    } else {
        format!("{} failed ({:.1} %)", s.failed, 100.0 * s.failure_rate)
    };
    let _ = writeln!(
        md,
        "Evaluator `{}`; {} runs, {failed}.{}\n",
        s.evaluator,
        s.runs,
        timing.map(|t| format!(" {t}")).unwrap_or_default()
    );
    if !s.swept.is_empty() {
        let list: Vec<String> = s
            .swept
            .iter()
            .map(|(k, v)| format!("`{k}` ({v} values)"))
            .collect();
        let _ = writeln!(md, "Swept: {}.\n", list.join(", "));
    }
    md.push_str(HOW_TO_READ);
    let mut t = MarkdownTable::new([
        "scheme",
        "plant",
        "runs",
        "failed",
        "failure rate",
        "failure reasons",
    ])
    .numeric();
    for g in &s.groups {
        let reasons: Vec<String> = g
            .failure_reasons
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        t.push_row([
            g.scheme.id().to_string(),
            g.plant.id().to_string(),
            g.runs.to_string(),
            g.failed.to_string(),
            format!("{:.1} %", 100.0 * g.failure_rate),
            reasons.join("; "),
        ]);
    }
    let _ = writeln!(md, "## Failure rate\n\n{}\n", t.render());
    if !s.failures.is_empty() {
        let _ = writeln!(md, "Failed flights by cause:\n");
        for f in &s.failures {
            let _ = writeln!(md, "- {}", f.line());
        }
        md.push('\n');
    }
    for g in &s.groups {
        let _ = writeln!(md, "## {} on {}\n", g.scheme.id(), g.plant.id());
        let mut t =
            MarkdownTable::new(["metric", "n", "p5", "p50", "p95", "min", "max", "not found"])
                .numeric();
        for (name, unit, _) in METRICS {
            if let Some(st) = g.metrics.get(name) {
                let mut row = vec![format!("{name} ({unit})")];
                row.extend(stats_cells(st));
                t.push_row(row);
            }
        }
        let _ = writeln!(
            md,
            "{}\nFlight metrics (`ts_s` to `max_alpha_rad`) over the completed flights, margins (`nl_*`) over the runs whose margins were measured (the probes fly from trim, so a failed flight can have them): the rule the heat maps, the worst runs and the verdict read too.\n",
            t.render()
        );
        let _ = writeln!(
            md,
            "Margins measured in {} of {} runs ({:.0} %); percentiles over those runs.\n",
            g.margins_measured,
            g.runs,
            if g.runs > 0 {
                100.0 * g.margins_measured as f64 / g.runs as f64
            } else {
                f64::NAN
            }
        );
        // The rate check's columns only where a run has them.
        let rate_checked = g.margins.iter().any(|m| m.delta_rate.n > 0);
        let mut head = vec![
            "margin (p50 [p5, p95])",
            "nonlinear (measured)",
            "linear, sampled-data loop as flown",
            "linear, continuous controller",
            "linear, nominal Q_d",
            "nl - sampled (nonlinearity + integration)",
            "nl - continuous",
            "nl - Q_d",
        ];
        if rate_checked {
            head.extend([
                "nl - nl at 2x JSBSim rate (integration)",
                "nl at 2x rate - sampled",
            ]);
        }
        let mut t = MarkdownTable::new(head);
        let cell = |st: &Stats| {
            if st.n == 0 {
                if st.n_inf > 0 {
                    format!("not found ({})", inf_label(st))
                } else {
                    "-".into()
                }
            } else {
                format!(
                    "{} [{}, {}]{}",
                    fmt_sig(st.p50, 3),
                    fmt_sig(st.p05, 3),
                    fmt_sig(st.p95, 3),
                    if st.n_inf > 0 {
                        format!(" + {}", inf_label(st))
                    } else {
                        String::new()
                    }
                )
            }
        };
        for m in &g.margins {
            let mut row = vec![
                format!("{} ({})", m.margin, m.unit),
                cell(&m.nonlinear),
                cell(&m.linear_sampled),
                cell(&m.linear_plant),
                cell(&m.linear_qd),
                cell(&m.delta_vs_sampled),
                cell(&m.delta_vs_plant),
                cell(&m.delta_vs_qd),
            ];
            if rate_checked {
                row.push(cell(&m.delta_rate));
                row.push(cell(&m.delta_vs_sampled_2x));
            }
            t.push_row(row);
        }
        let _ = writeln!(md, "{}\n", t.render());
        if !g.margin_issues.is_empty() {
            let unmeasured = g
                .margin_issues
                .iter()
                .filter(|i| i.status != "measured")
                .count();
            let _ = writeln!(
                md,
                "Runs whose margins could not be measured: {unmeasured} of {} ({:.0} %); runs with a slow drift in the probes: {}.\n",
                g.runs,
                100.0 * unmeasured as f64 / g.runs.max(1) as f64,
                g.margin_issues.len() - unmeasured
            );
            let mut t =
                MarkdownTable::new(["run", "speed (m/s)", "delay (s)", "margins", "mode", "note"]);
            for i in &g.margin_issues {
                t.push_row([
                    i.index.to_string(),
                    fmt_sig(i.speed_m_s, 4),
                    fmt_sig(i.delay_s, 4),
                    i.status.clone(),
                    i.mode.clone(),
                    i.note.clone(),
                ]);
            }
            let _ = writeln!(md, "{}\n", t.render());
        }
        let mut t = MarkdownTable::new([
            "worst by",
            "value",
            "run",
            "speed (m/s)",
            "delay (s)",
            "other parameters",
            "failure",
        ]);
        for w in &g.worst {
            t.push_row([
                w.criterion.clone(),
                fmt_sig(w.value, 4),
                w.index.to_string(),
                fmt_sig(w.speed_m_s, 4),
                fmt_sig(w.delay_s, 4),
                w.other_params.clone(),
                w.failure.clone(),
            ]);
        }
        let _ = writeln!(md, "Worst runs:\n\n{}\n", t.render());
    }
    if !plots.is_empty() {
        let _ = writeln!(
            md,
            "## Plots\n\nEvery table and plot in one page: [`report.html`](report.html).\n"
        );
        for p in plots {
            let _ = writeln!(md, "- [`{p}`]({p})");
        }
        md.push('\n');
    }
    md
}

const HOW_TO_READ: &str = "\
How to read this: every run flies one scheme on one plant at one set of
dispersions (its row in `runs.csv`, columns documented in docs/columns.md).
`nl_*` are margins *measured* in the nonlinear loop at the plant input: probe
flights from trim (a small reference doublet) with a gain, an extra delay or
the worst-case disk perturbation at the break, read by a growth-rate detector
(the loop's dominant oscillatory mode fitted by a matrix pencil; slow drifts
reported apart), each boundary confirmed on either side of the prediction;
the crossover is the critical mode's frequency at the delay margin and
`PM = w_c DM`. `ls_*` are the exact margins of the sampled-data loop as flown
(the aircraft's linearisation at the run's trim, a propeller's rotor speed
and the altitude among its states, held at the JSBSim step, the delay
lines, a command-path element as the discrete block the plant flies, the
autopilot as discretised: the eigenvalues of its one-period transition
matrix), `lp_*` those of the continuous controller on the same
linearisation, `lq_*` those with the nominal `Q_d` at the run's delay.
`d_ls_*` = nonlinear - sampled-data linear is the aircraft against its own
linearisation: its nonlinearity and JSBSim's integration at the run's rate,
together. With `[margins]
rate_check = true` each run's margins are measured again at twice the JSBSim
rate: `d_rate_*` = nl - nl at 2x is what halving the step moves (about half
the integration error at the run's rate where it is first order in the
step), `d_ls2x_*` the delta at twice the rate; `ls - lp` is what sampling
costs; `d_lp_*`, `d_lq_*` mix both. `inf` means no
margin was found inside the searched range (see `[margins]` of the spec).

";

/// What [`write_reports`] wrote.
#[derive(Debug, Clone)]
pub struct Reports {
    /// The summary (`summary.json`).
    pub summary: Summary,
    /// The verdict against the spec's requirements (`verdict.json`,
    /// `junit.xml`, the top of `summary.md`).
    pub verdict: Verdict,
    /// The plot files.
    pub plots: Vec<String>,
}

/// Summarises `rows`, judges them against `spec.requirements`, draws the
/// plots of every scheme x plant group and writes `summary.json`,
/// `summary.md` (opening with the verdict), `verdict.json` and `junit.xml`
/// into `dir`. With `charts`, each group also gets the Nichols chart and
/// Bode diagram of its critical run's loop ([`crate::campaign::results::loop_charts`]). A plot
/// that cannot be drawn (no finite data) is listed in the Markdown, not an
/// error.
///
/// # Errors
/// Report errors naming the file.
pub fn write_reports(
    dir: &Path,
    spec: &CampaignSpec,
    evaluator: &str,
    rows: &[RunRecord],
    timing: Option<&str>,
    charts: Option<&dyn LoopCharts>,
) -> Result<Reports, CampaignError> {
    write_reports_with(dir, spec, evaluator, rows, timing, charts, None, None)
}

/// What a search adds to the reports: its digest, its section of
/// `summary.md` and its plot files (written already).
#[derive(Debug, Clone)]
pub struct SearchSection {
    /// The digest in `summary.json`.
    pub summary: SearchSummary,
    /// The Markdown section (after the verdict).
    pub markdown: String,
    /// Its plot files (convergence, the worst case's trace and loop).
    pub plots: Vec<String>,
}

/// [`write_reports`] with the session's time and a search's section.
///
/// `time` (its runs' part) is completed by the reports' own and written
/// into `summary.json` (`time`) and as one line of `summary.md`.
///
/// The runs of a search are scattered over the box, not a grid: with
/// `search`, the per-group heat maps, histograms and scatter plots are left
/// out (the search's own plots replace them), the loop charts of each
/// group's critical run are kept.
///
/// # Errors
/// Report errors naming the file.
#[allow(clippy::too_many_arguments)]
pub fn write_reports_with(
    dir: &Path,
    spec: &CampaignSpec,
    evaluator: &str,
    rows: &[RunRecord],
    timing: Option<&str>,
    charts: Option<&dyn LoopCharts>,
    time: Option<crate::profile::SessionTime>,
    search: Option<&SearchSection>,
) -> Result<Reports, CampaignError> {
    let (wall0, cpu0) = (std::time::Instant::now(), crate::profile::process_cpu_s());
    let _ = crate::profile::take();
    let (mut s, verdict, files, notes) =
        crate::profile::timed(crate::profile::Phase::Reports, || {
            draw_reports(dir, spec, evaluator, rows, charts, search)
        })?;
    let mut timing_text = timing.map(str::to_string).unwrap_or_default();
    if let Some(t) = time {
        let t = t.with_reports(
            &crate::profile::take(),
            crate::profile::process_cpu_s() - cpu0,
            wall0.elapsed().as_secs_f64(),
        );
        timing_text.push_str(&format!(" {}", t.line()));
        s.time = Some(t);
    }
    if !notes.is_empty() {
        timing_text.push_str(&format!("\n\nPlots left out: {}.", notes.join("; ")));
    }
    if let Some(x) = search {
        timing_text.push_str("\n\n");
        timing_text.push_str(x.markdown.trim_end());
    }
    write_summary(
        dir,
        &s,
        &verdict,
        &files,
        Some(timing_text.trim_start()).filter(|t| !t.is_empty()),
    )?;
    Ok(Reports {
        summary: s,
        verdict,
        plots: files,
    })
}

/// The summary, the verdict (written) and the plots (drawn) of
/// [`write_reports`], with the plots left out.
type Drawn = (Summary, Verdict, Vec<String>, Vec<String>);

fn draw_reports(
    dir: &Path,
    spec: &CampaignSpec,
    evaluator: &str,
    rows: &[RunRecord],
    charts: Option<&dyn LoopCharts>,
    search: Option<&SearchSection>,
) -> Result<Drawn, CampaignError> {
    let mut s = summarize(spec, evaluator, rows);
    s.search = search.map(|x| x.summary.clone());
    let verdict = judge_records(&spec.name, &spec.requirements, rows, spec.margins.enabled);
    write_verdict(dir, &verdict)?;
    let mut files = Vec::new();
    let mut notes = Vec::new();
    if let Some(x) = search {
        files.extend(x.plots.iter().cloned());
    }
    for g in &s.groups {
        let group: Vec<&RunRecord> = rows
            .iter()
            .filter(|r| r.scheme == g.scheme && r.plant == g.plant)
            .collect();
        let prefix = format!("{}-{}-", g.scheme.id(), g.plant.id());
        let title = format!("{} on {}", g.scheme.id(), g.plant.id());
        if search.is_none() {
            let (f, n) = crate::campaign::results::plots::draw_group(dir, &prefix, &title, &group);
            files.extend(f);
            notes.extend(n.into_iter().map(|n| format!("{title}: {n}")));
        }
        if let (Some(c), Some(r)) = (
            charts,
            crate::campaign::results::loop_charts::focus_run(&group),
        ) {
            match c.loop_charts(spec, r, dir, &format!("{prefix}loop-")) {
                Ok(f) => files.extend(f),
                Err(e) => notes.push(format!("{title}: loop charts: {e}")),
            }
        }
    }
    Ok((s, verdict, files, notes))
}

/// Writes `summary.json`, `summary.md` and `report.html` (the summary with
/// every plot inline, [`crate::report::write_report_html`]) into `dir`.
///
/// # Errors
/// Report errors naming the file.
pub fn write_summary(
    dir: &Path,
    s: &Summary,
    verdict: &Verdict,
    plots: &[String],
    timing: Option<&str>,
) -> Result<(), CampaignError> {
    write_json_atomic(dir.join("summary.json"), s)?;
    write_atomic(
        dir.join("summary.md"),
        render_markdown(s, verdict, plots, timing).as_bytes(),
    )?;
    // The same text with every figure inline: one page that opens alone.
    crate::report::write_report_html(
        dir,
        &format!("Campaign {}", s.name),
        &render_markdown(s, verdict, &[], timing),
        plots,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::run::record::{Margins, RunFailure, RunOutcome};

    #[test]
    fn percentiles_match_numpy() {
        // numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = [1.15, 2.5, 3.85]
        let s = Stats::of([4.0, 1.0, 3.0, 2.0, f64::INFINITY, f64::NAN]);
        assert!((s.p05 - 1.15).abs() < 1e-12);
        assert!((s.p50 - 2.5).abs() < 1e-12);
        assert!((s.p95 - 3.85).abs() < 1e-12);
        assert_eq!((s.n, s.n_inf, s.n_neg_inf, s.n_nan), (4, 1, 0, 1));
    }

    /// A 2 x 2 speed x delay campaign at trim throttle: runs 0 and 1 (at
    /// 12 m/s) fail on airspeed with their margins measured, run 3 has no
    /// margins.
    fn one_count_rows() -> (CampaignSpec, Vec<RunRecord>) {
        let spec = CampaignSpec::from_toml(
            "name = \"c\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"identified\"]\n\
             [flight]\nscenario = \"small\"\nduration_s = 4.0\nthrottle = \"hold-trim\"\n\
             [dispersions]\nspeed_m_s = { values = [12.0, 18.0] }\ndelay_s = { values = [0.05, 0.1] }\n",
            "c.toml",
        )
        .unwrap();
        let rows = crate::campaign::plan::expand(&spec)
            .iter()
            .map(|p| {
                let mut o = RunOutcome {
                    ts_s: 1.0 + p.index as f64,
                    ls_drift_per_s: if p.speed_m_s < 15.0 { 0.07 } else { -0.1 },
                    nl: Margins {
                        dm_s: 0.1 * (p.index + 1) as f64 + 0.013,
                        ..Margins::NAN
                    },
                    margins_status: MarginsStatus::Measured,
                    ..RunOutcome::default()
                };
                if p.speed_m_s < 15.0 {
                    o.failure = Some(RunFailure {
                        kind: FailureKind::LowAirspeed,
                        at_s: 8.8,
                        detail: format!("airspeed 8.{}0 m/s below limit at t = 8.8 s", p.index),
                    });
                }
                if p.index == 3 {
                    o.nl = Margins::NAN;
                    o.margins_status = MarginsStatus::LoopUnstable;
                }
                RunRecord::new(p, o)
            })
            .collect();
        (spec, rows)
    }

    /// One count (issue 21, item 1): the summary counts a failed flight's
    /// measured margins and not its flight metrics, and says in one line
    /// what failed, where, why and the remedy.
    #[test]
    fn the_summary_counts_by_the_one_rule_and_names_the_failing_corner() {
        let (spec, rows) = one_count_rows();
        let s = summarize(&spec, "flight", &rows);
        let g = &s.groups[0];
        assert_eq!(g.metrics["ts_s"].n, 2, "completed flights only");
        assert_eq!(
            g.metrics["nl_dm_s"].n, 3,
            "measured margins, failed flights included"
        );
        assert_eq!(g.margins_measured, 3);
        let dm = g
            .worst
            .iter()
            .find(|w| w.criterion.contains("delay margin (s)"))
            .unwrap();
        assert_eq!(
            dm.index, 0,
            "a failed flight's measured margin is a worst run"
        );
        assert_eq!(s.failures.len(), 1);
        let f = &s.failures[0];
        assert_eq!((f.category.as_str(), f.runs), ("airspeed below limit", 2));
        assert_eq!(f.common.len(), 1);
        assert_eq!(
            (f.common[0].parameter.as_str(), f.common[0].value),
            ("speed_m_s", 12.0)
        );
        let h = s.headline();
        assert!(
            h.starts_with("4 runs, 2 flights failed (50.0 %): 2 airspeed below limit (every run at speed_m_s = 12)")
                && h.contains("airspeed-hold")
                && h.contains("0.07 1/s"),
            "{h}"
        );
        let md = render_markdown(
            &s,
            &judge_records("c", &spec.requirements, &rows, true),
            &[],
            None,
        );
        assert!(
            md.contains("Failed flights by cause:\n\n- 2 airspeed below limit"),
            "{md}"
        );
    }

    /// The heat maps read the same rule: the failed corner's margin cells
    /// are drawn with their values, its settling-time cells say `fail`, and
    /// a run without margins says `unmeasured`.
    #[test]
    fn heat_maps_paint_by_the_one_rule() {
        let (_, rows) = one_count_rows();
        let refs: Vec<&RunRecord> = rows.iter().collect();
        let dir = tempfile::tempdir().unwrap();
        let (files, notes) =
            crate::campaign::results::plots::draw_group(dir.path(), "g-", "g", &refs);
        assert!(
            notes.is_empty() || !notes.iter().any(|n| n.contains("heatmap")),
            "{notes:?}"
        );
        // A text element's content is a line of its own.
        let texts = |stem: &str, word: &str| {
            std::fs::read_to_string(dir.path().join(format!("g-heatmap-{stem}.svg")))
                .unwrap()
                .lines()
                .filter(|l| l.trim() == word)
                .count()
        };
        assert_eq!(texts("ts_s", "fail"), 3, "two cells and the key");
        assert_eq!(
            texts("nl_dm_s", "fail"),
            0,
            "the failed flights' margins count"
        );
        assert_eq!(
            (texts("nl_dm_s", "0.113"), texts("nl_dm_s", "0.213")),
            (1, 1),
            "the failed corner's margins are drawn"
        );
        assert_eq!(
            texts("nl_dm_s", "unmeasured"),
            2,
            "run 3's cell and the key"
        );
        assert!(files.iter().any(|f| f == "g-heatmap-nl_dm_s.svg"));
    }

    /// A failed run is counted under its kind in words: a flight
    /// limit's reason without its numbers (what the summary printed when
    /// it read the category from the text), whatever the text says.
    #[test]
    fn failure_categories_are_the_kinds_in_words() {
        use crate::flight::{FailureReason, FlightFailure};
        for (reason, words) in [
            (FailureReason::Stall { alpha_rad: 0.3 }, "stall"),
            (
                FailureReason::PitchRateRunaway { q_rad_s: 7.0 },
                "pitch-rate runaway",
            ),
            (
                FailureReason::PlantError {
                    message: "JSBSim Run failed".into(),
                },
                "plant error",
            ),
            (
                FailureReason::LowAirspeed { airspeed_m_s: 8.2 },
                "airspeed below limit",
            ),
            (
                FailureReason::ThetaRunaway { theta_rad: 1.2 },
                "pitch runaway",
            ),
            (
                FailureReason::Ground {
                    altitude_agl_m: 0.5,
                },
                "ground contact",
            ),
        ] {
            let f = FlightFailure { t_s: 2.0, reason };
            let mut r = RunRecord::new(
                &crate::campaign::run::RunParams::new(
                    0,
                    0,
                    Scheme::ImcI,
                    PlantKind::Linear,
                    &[0.0; crate::campaign::axes::N_AXES],
                ),
                RunOutcome::failed(RunFailure::flight(&f)),
            );
            assert_eq!(failure_category(&r), words, "{f}");
            r.failure_reason = "something else entirely".into();
            assert_eq!(failure_category(&r), words);
        }
    }
}
