//! The search driver: batches through the executor, the report, its files.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::{
    cost, proposer, HistoryPoint, Objective, OverallWorst, Proposer, Search, SearchBox,
    SearchMethod, SearchReport, SearchResult, WorstCase,
};
use crate::campaign::exec::RunEvaluator;
use crate::campaign::exec::{read_recorded, run_plan, ExecOptions, ExecOutcome};
use crate::campaign::files::Num;
use crate::campaign::run::RunRecord;
use crate::campaign::run::{run_seed, RunParams};
use crate::campaign::spec::CampaignSpec;
use crate::campaign::{CampaignError, FlightEvaluator};
use crate::report::{fmt_short, line_plot, write_json_atomic, LinePlot, MarkdownTable, Series};

pub use crate::campaign::files::SEARCH_JSON;

/// A finished search.
#[derive(Debug)]
pub struct SearchOutcome {
    /// The executor's outcome of the last batch: every run of the search
    /// (ordered by index), the final `runs.csv`, the folder's lock (held:
    /// write the reports before dropping it).
    pub exec: ExecOutcome,
    /// Runs flown in this session (the rest were recorded before).
    pub computed: usize,
    /// Wall time of this session's runs (s).
    pub wall_s: f64,
    /// `search.json`.
    pub report: SearchReport,
}

fn spec_error(file: &str, field: String, message: String) -> CampaignError {
    CampaignError::Spec {
        file: file.to_string(),
        field,
        message,
    }
}

/// Runs (or resumes) the search of `spec` (its `[search]`) into `out_dir`.
/// Each round asks every search of the box for its next points and flies
/// them through [`run_plan`] (see the module docs of [`super`]); a batch
/// whose runs are all recorded already (a resumed search) is read back
/// instead of flown.
///
/// # Errors
/// [`CampaignError::Spec`] for a spec without `[search]`, an objective
/// the requirements do not define, or `--shard` (a search's batches depend
/// on each other; its runs are spread over threads, not shards); else as
/// [`run_plan`].
pub fn run_search<E: RunEvaluator>(
    spec: &CampaignSpec,
    spec_text: &str,
    file: &str,
    evaluator: &E,
    out_dir: &Path,
    opts: &ExecOptions,
) -> Result<SearchOutcome, CampaignError> {
    let search = spec.search.as_ref().ok_or_else(|| {
        spec_error(
            file,
            "search".into(),
            "the spec has no [search] table".into(),
        )
    })?;
    search
        .validate(spec)
        .map_err(|(field, message)| spec_error(file, field, message))?;
    if opts.shard.is_some() {
        return Err(spec_error(
            file,
            "search".into(),
            "a search cannot be flown in shards (each batch is chosen from the results of the batches before it): run it whole; its batches use every thread".into(),
        ));
    }
    let objective = search
        .objective(&spec.requirements)
        .map_err(|(field, message)| spec_error(file, field, message))?;
    let bx = SearchBox::of(spec);
    let searches = bx.searches();
    let seed = search.seed_or(spec.seed);
    let mut props: Vec<Box<dyn Proposer>> = (0..searches.len())
        .map(|k| proposer(search, bx.dim(), seed, k))
        .collect();
    let recorded = if opts.resume {
        read_recorded(out_dir)?
    } else {
        BTreeMap::new()
    };
    let mut used = vec![0usize; searches.len()];
    let mut plan: Vec<RunParams> = Vec::new();
    let mut owner: Vec<usize> = Vec::new();
    let mut rows: Vec<RunRecord> = Vec::new();
    let mut last: Option<ExecOutcome> = None;
    let (mut computed, mut wall_s) = (0usize, 0.0f64);
    let mut flown_once = false;
    loop {
        let mut ranges = Vec::with_capacity(searches.len());
        for (k, s) in searches.iter().enumerate() {
            let pts = props[k].ask(search.budget_runs - used[k]);
            let start = plan.len();
            for u in &pts {
                let index = plan.len() as u64;
                plan.push(RunParams::new(
                    index,
                    run_seed(spec.seed, index),
                    s.scheme,
                    s.plant,
                    &bx.values_at(s, u),
                ));
                owner.push(k);
            }
            ranges.push((k, start, pts.len()));
        }
        if plan.len() == rows.len() {
            break;
        }
        let batch = rows.len()..plan.len();
        let replayed: Option<Vec<RunRecord>> = plan[batch.clone()]
            .iter()
            .map(|p| recorded.get(&p.index).filter(|r| r.params() == *p).cloned())
            .collect();
        match replayed {
            Some(r) if flown_once || !r.is_empty() => rows.extend(r),
            _ => {
                drop(last.take()); // its lock: the executor takes it again
                let o = ExecOptions {
                    resume: opts.resume || flown_once,
                    abort_after: opts.abort_after.map(|a| a.saturating_sub(computed).max(1)),
                    ..opts.clone()
                };
                let out = run_plan(spec, spec_text, file, evaluator, out_dir, &o, plan.clone())?;
                computed += out.computed;
                wall_s += out.wall_s;
                flown_once = true;
                rows = out.records.clone();
                last = Some(out);
            }
        }
        for (k, start, len) in ranges {
            let costs: Vec<f64> = rows[start..start + len]
                .iter()
                .map(|r| cost(objective.value(r), search.goal))
                .collect();
            props[k].tell(&costs);
            used[k] += len;
        }
    }
    // A search replayed whole from its records still goes through the
    // executor once: it checks the rows against the plan and writes the
    // final runs.csv and manifest.
    let exec = match last {
        Some(l) if l.records.len() == plan.len() => l,
        l => {
            drop(l);
            let o = ExecOptions {
                resume: opts.resume || flown_once,
                ..opts.clone()
            };
            let out = run_plan(spec, spec_text, file, evaluator, out_dir, &o, plan.clone())?;
            computed += out.computed;
            wall_s += out.wall_s;
            out
        }
    };
    let report = build_report(
        spec,
        &objective,
        &bx,
        &searches,
        &props,
        &exec.records,
        &owner,
    );
    Ok(SearchOutcome {
        exec,
        computed,
        wall_s,
        report,
    })
}

/// The parameters of a run that the search moves (continuous and discrete).
fn parameters(bx: &SearchBox, r: &RunRecord) -> BTreeMap<String, Num> {
    let v = r.params().axis_values();
    bx.continuous
        .iter()
        .map(|(j, name, _, _)| (name.to_string(), Num(v[*j])))
        .chain(
            bx.discrete
                .iter()
                .map(|(j, name, _)| (name.to_string(), Num(v[*j]))),
        )
        .collect()
}

fn build_report(
    spec: &CampaignSpec,
    objective: &Objective,
    bx: &SearchBox,
    searches: &[Search],
    props: &[Box<dyn Proposer>],
    rows: &[RunRecord],
    owner: &[usize],
) -> SearchReport {
    let search = spec
        .search
        .as_ref()
        .unwrap_or_else(|| unreachable!("checked by run_search"));
    let goal = search.goal;
    let mut results = Vec::with_capacity(searches.len());
    for (k, s) in searches.iter().enumerate() {
        let mine: Vec<&RunRecord> = rows
            .iter()
            .zip(owner)
            .filter(|(_, o)| **o == k)
            .map(|(r, _)| r)
            .collect();
        let mut history = Vec::with_capacity(mine.len());
        let mut worst: Option<(f64, usize)> = None;
        let mut worst_measured: Option<(f64, usize)> = None;
        for (i, r) in mine.iter().enumerate() {
            let v = objective.value(r);
            let c = cost(v, goal);
            if worst.is_none_or(|(w, _)| c < w) {
                worst = Some((c, i));
            }
            if v.is_finite() && worst_measured.is_none_or(|(w, _)| c < w) {
                worst_measured = Some((c, i));
            }
            let w = worst.map_or(f64::NAN, |(_, j)| objective.value(mine[j]));
            history.push(HistoryPoint {
                run: i + 1,
                index: r.index,
                value: Num(v),
                worst: Num(w),
            });
        }
        let case = |(_, i): (f64, usize)| WorstCase {
            index: mine[i].index,
            value: Num(objective.value(mine[i])),
            found_at_run: i + 1,
            parameters: parameters(bx, mine[i]),
        };
        results.push(SearchResult {
            scheme: s.scheme,
            plant: s.plant,
            discrete: s
                .discrete
                .iter()
                .map(|(n, v)| (n.clone(), Num(*v)))
                .collect(),
            runs_used: mine.len(),
            worst: worst.map(case),
            worst_measured: worst_measured.map(case),
            probability: props[k].result(),
            history,
        });
    }
    let overall = results
        .iter()
        .enumerate()
        .filter_map(|(k, r)| r.worst.as_ref().map(|w| (k, r, w)))
        .min_by(|a, b| {
            cost(a.2.value.0, goal)
                .total_cmp(&cost(b.2.value.0, goal))
                .then(a.2.index.cmp(&b.2.index))
        })
        .map(|(k, r, w)| OverallWorst {
            search: k,
            scheme: r.scheme,
            plant: r.plant,
            case: w.clone(),
        });
    SearchReport {
        campaign: spec.name.clone(),
        method: search.method,
        start: search.start,
        objective: objective.name(),
        goal,
        budget_runs: search.budget_runs,
        seed: search.seed_or(spec.seed),
        r#box: bx
            .continuous
            .iter()
            .map(|(_, n, lo, hi)| (n.to_string(), [*lo, *hi]))
            .collect(),
        runs_used: rows.len(),
        worst: overall,
        searches: results,
    }
}

pub use crate::campaign::files::CONVERGENCE_SVG;

/// Writes `search.json` and the convergence plot (worst value so far
/// against runs, one curve per search) into `dir`, and returns the
/// summary's section (Markdown) and the plot files written.
///
/// # Errors
/// Report errors naming the file.
pub fn write_search_reports(
    dir: &Path,
    report: &SearchReport,
) -> Result<(String, Vec<String>), CampaignError> {
    write_json_atomic(dir.join(SEARCH_JSON), report)?;
    let mut files = Vec::new();
    let series: Vec<Series> = report
        .searches
        .iter()
        .filter(|s| !s.history.is_empty())
        .map(|s| {
            let mut name = format!("{} on {}", s.scheme.id(), s.plant.id());
            for (k, v) in &s.discrete {
                let _ = write!(name, " {k}={}", fmt_short(v.0, 4));
            }
            // Missing values (the worst) are clamped to the finite range.
            let y: Vec<f64> = s.history.iter().map(|h| h.worst.0).collect();
            Series::new(name, s.history.iter().map(|h| h.run as f64).collect(), y)
        })
        .collect();
    let mut notes = String::new();
    if !series.is_empty() {
        let plot = LinePlot {
            title: format!(
                "{} search: worst {} so far ({})",
                report.method.id(),
                report.objective,
                match report.goal {
                    super::Goal::Min => "least",
                    super::Goal::Max => "greatest",
                }
            ),
            x_label: "runs".into(),
            y_label: report.objective.clone(),
            series,
            ..LinePlot::default()
        };
        match line_plot(dir.join(CONVERGENCE_SVG), &plot) {
            Ok(()) => files.push(CONVERGENCE_SVG.to_string()),
            Err(e) => {
                let _ = write!(notes, " The convergence plot was left out: {e}.");
            }
        }
    }
    Ok((render_markdown(report, &notes), files))
}

/// The summary's section on the search.
fn render_markdown(report: &SearchReport, notes: &str) -> String {
    let mut md = String::new();
    let what = if report.method == SearchMethod::SubsetSimulation {
        "Rare-event estimate"
    } else {
        "Worst-case search"
    };
    let _ = writeln!(
        md,
        "## {what}\n\nMethod `{}` on `{}` ({}), {} runs per search (budget), {} runs flown; the box: {}.{notes}\n",
        report.method.id(),
        report.objective,
        match report.goal {
            super::Goal::Min => "least is worst",
            super::Goal::Max => "greatest is worst",
        },
        report.budget_runs,
        report.runs_used,
        report
            .r#box
            .iter()
            .map(|(k, [a, b])| format!("`{k}` in [{}, {}]", fmt_short(*a, 6), fmt_short(*b, 6)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut t = MarkdownTable::new([
        "search",
        "runs",
        "worst value",
        "run",
        "found at run",
        "its parameters",
        "P(fail) [95 % interval]",
    ]);
    for s in &report.searches {
        let mut name = format!("{} on {}", s.scheme.id(), s.plant.id());
        for (k, v) in &s.discrete {
            let _ = write!(name, " {k}={}", fmt_short(v.0, 4));
        }
        let (v, i, at, p) =
            s.worst
                .as_ref()
                .map_or(("-".into(), "-".into(), "-".into(), String::new()), |w| {
                    (
                        value_text(w.value.0),
                        w.index.to_string(),
                        w.found_at_run.to_string(),
                        w.parameters
                            .iter()
                            .map(|(k, v)| format!("{k}={}", fmt_short(v.0, 6)))
                            .collect::<Vec<_>>()
                            .join(" "),
                    )
                });
        let prob = s.probability.as_ref().map_or("-".to_string(), |r| {
            if r.converged {
                format!(
                    "{} [{}, {}]",
                    fmt_short(r.probability.0, 3),
                    fmt_short(r.interval_95[0].0, 3),
                    fmt_short(r.interval_95[1].0, 3)
                )
            } else {
                format!("not reached (<= {})", fmt_short(r.upper_estimate.0, 3))
            }
        });
        t.push_row([name, s.runs_used.to_string(), v, i, at, p, prob]);
    }
    let _ = writeln!(
        md,
        "{}\nEvery run is a row of `runs.csv`; `search.json` holds the history. A missing value (failed flight, margin not measured) counts as the worst.\n",
        t.render()
    );
    md
}

fn value_text(v: f64) -> String {
    if v.is_nan() {
        "missing".into()
    } else {
        fmt_short(v, 6)
    }
}

/// Re-flies the overall worst case of `report` (its main flight, with its
/// trace) and draws its trace and its loop charts into `dir`
/// (`search-worst-trace.{csv,svg}`, `search-worst-loop-*.svg`); returns
/// the files written and notes on what could not be drawn.
pub fn draw_worst_case(
    dir: &Path,
    spec: &CampaignSpec,
    evaluator: &FlightEvaluator,
    report: &SearchReport,
    rows: &[RunRecord],
) -> (Vec<String>, Vec<String>) {
    use crate::campaign::results::loop_charts::LoopCharts;
    let mut files = Vec::new();
    let mut notes = Vec::new();
    let Some(worst) = &report.worst else {
        return (files, notes);
    };
    let Some(r) = rows.iter().find(|r| r.index == worst.case.index) else {
        return (files, vec![format!("run {} not found", worst.case.index)]);
    };
    let p = r.params();
    let title = format!(
        "worst case: run {} ({} on {}, {} = {})",
        r.index,
        r.scheme.id(),
        r.plant.id(),
        report.objective,
        value_text(worst.case.value.0)
    );
    match crate::flight::run_flight(&evaluator.main_flight_setup(&p)) {
        Ok(f) => {
            let csv = dir.join("search-worst-trace.csv");
            match f.trace.write_csv(&csv) {
                Ok(()) => files.push("search-worst-trace.csv".to_string()),
                Err(e) => notes.push(format!("worst-case trace: {e}")),
            }
            match crate::report::stacked_time_plot(
                dir.join("search-worst-trace.svg"),
                &crate::flight::trace_plot(&f.trace, &title),
            ) {
                Ok(()) => files.push("search-worst-trace.svg".to_string()),
                Err(e) => notes.push(format!("worst-case trace plot: {e}")),
            }
        }
        Err(e) => notes.push(format!("worst case re-flown: {e}")),
    }
    match evaluator.loop_charts(spec, r, dir, "search-worst-loop-") {
        Ok(f) => files.extend(f),
        Err(e) => notes.push(format!("worst-case loop charts: {e}")),
    }
    (files, notes)
}
