//! The campaign's plots, per scheme x plant: heat maps over trim speed x
//! command delay (settling time, measured margins, margin deltas),
//! histograms, and nonlinear-against-linear margin scatter plots. This file
//! only arranges the rows into plot data; `crate::report` draws.
//!
//! Heat-map cells: the runs whose speed and delay fall in the cell (the
//! distinct grid values when there are at most 12 of them, otherwise 8 equal
//! bins), reduced to the *median* over the values that count
//! ([`RunRecord::counted`], the rule the summary and the verdict read:
//! flight metrics of completed flights, margins of runs whose margins were
//! measured; other dispersions vary inside a cell). A cell with no such
//! value is drawn grey and says why: `fail` (no flight of the cell
//! completed), `unmeasured` (no run of the cell has its margins), or the
//! quantity's own word (`unsettled`: completed, never settled).

use std::path::Path;

use crate::campaign::results::stats::percentile_sorted;
use crate::campaign::run::record::{column_basis, ColumnBasis, RunRecord};
use crate::report::{
    heatmap, histogram, scatter, Heatmap, Histogram, RefLine, ScatterPlot, ScatterSeries,
};

type Col = (&'static str, &'static str, fn(&RunRecord) -> f64);

/// A heat-map quantity: file stem, label (unit), accessor, and the text of
/// an empty (NaN) cell.
type HeatCol = (
    &'static str,
    &'static str,
    fn(&RunRecord) -> f64,
    &'static str,
);

/// Heat-map quantities. Empty cells read "unsettled" where no completed
/// flight settled in the band inside the tracking window, "none" where the
/// margins were measured but the quantity is undefined, "unmeasured" where
/// no run of the cell has its margins, "fail" where every flight of the
/// cell failed. Deltas (`d_*`) are drawn on a diverging map centred on
/// zero.
const HEAT: [HeatCol; 9] = [
    ("ts_s", "settling time (s)", |r| r.ts_s, "unsettled"),
    (
        "nl_dm_s",
        "measured delay margin (s)",
        |r| r.nl.dm_s,
        "none",
    ),
    (
        "nl_gm_up_db",
        "measured upper gain margin (dB)",
        |r| r.nl.gm_up_db,
        "none",
    ),
    (
        "nl_pm_deg",
        "measured phase margin (deg)",
        |r| r.nl.pm_deg,
        "none",
    ),
    (
        "nl_disk_alpha",
        "measured disk margin (alpha)",
        |r| r.nl.disk_alpha,
        "none",
    ),
    (
        "d_ls_dm_s",
        "delay margin: measured - sampled-data linear (s)",
        |r| r.d_ls.dm_s,
        "none",
    ),
    (
        "d_ls_gm_up_db",
        "upper gain margin: measured - sampled-data linear (dB)",
        |r| r.d_ls.gm_up_db,
        "none",
    ),
    (
        "d_ls_pm_deg",
        "phase margin: measured - sampled-data linear (deg)",
        |r| r.d_ls.pm_deg,
        "none",
    ),
    (
        "d_lq_dm_s",
        "delay margin: measured - nominal Q_d (s)",
        |r| r.d_lq.dm_s,
        "none",
    ),
];

const HIST: [Col; 5] = [
    ("ts_s", "settling time (s)", |r| r.ts_s),
    ("nl_dm_s", "measured delay margin (s)", |r| r.nl.dm_s),
    ("nl_pm_deg", "measured phase margin (deg)", |r| r.nl.pm_deg),
    (
        "d_ls_dm_s",
        "delay margin: measured - sampled-data linear (s)",
        |r| r.d_ls.dm_s,
    ),
    (
        "d_ls_gm_up_db",
        "upper gain margin: measured - sampled-data linear (dB)",
        |r| r.d_ls.gm_up_db,
    ),
];

type Pair = (
    &'static str,
    &'static str,
    fn(&RunRecord) -> (f64, f64, f64),
);

const SCATTER: [Pair; 5] = [
    ("dm", "delay margin (s)", |r| {
        (r.nl.dm_s, r.ls.dm_s, r.lq.dm_s)
    }),
    ("pm", "phase margin (deg)", |r| {
        (r.nl.pm_deg, r.ls.pm_deg, r.lq.pm_deg)
    }),
    ("gm_up", "upper gain margin (dB)", |r| {
        (r.nl.gm_up_db, r.ls.gm_up_db, r.lq.gm_up_db)
    }),
    ("wc", "crossover frequency (rad/s)", |r| {
        (r.nl.wc_rad_s, r.ls.wc_rad_s, r.lq.wc_rad_s)
    }),
    ("disk", "disk margin (alpha)", |r| {
        (r.nl.disk_alpha, r.ls.disk_alpha, r.lq.disk_alpha)
    }),
];

/// Cell edges/centres of one heat-map axis.
struct Bins {
    centres: Vec<f64>,
    exact: bool,
    lo: f64,
    width: f64,
}

impl Bins {
    fn of(values: &[f64]) -> Option<Bins> {
        let mut d: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        d.sort_by(f64::total_cmp);
        d.dedup();
        if d.len() < 2 {
            return None;
        }
        if d.len() <= 12 {
            return Some(Bins {
                centres: d,
                exact: true,
                lo: 0.0,
                width: 0.0,
            });
        }
        let (lo, hi) = (d[0], d[d.len() - 1]);
        let n = 8;
        let width = (hi - lo) / n as f64;
        Some(Bins {
            centres: (0..n).map(|i| lo + width * (i as f64 + 0.5)).collect(),
            exact: false,
            lo,
            width,
        })
    }

    fn index(&self, v: f64) -> Option<usize> {
        if self.exact {
            self.centres.iter().position(|c| *c == v)
        } else {
            let k = ((v - self.lo) / self.width).floor();
            (k.is_finite()).then(|| (k.max(0.0) as usize).min(self.centres.len() - 1))
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    // +-inf are kept (a margin not found is the cell's answer if it is the
    // median); NaN never reaches here.
    v.sort_by(f64::total_cmp);
    if v.iter().all(|x| x.is_finite()) {
        percentile_sorted(&v, 50.0)
    } else {
        v[v.len() / 2]
    }
}

/// Draws every plot of one group into `dir`, file names prefixed by
/// `prefix`. Returns the files written and notes on plots left out (no
/// finite data, speed or delay not swept).
pub fn draw_group(
    dir: &Path,
    prefix: &str,
    title: &str,
    rows: &[&RunRecord],
) -> (Vec<String>, Vec<String>) {
    let mut files = Vec::new();
    let mut notes = Vec::new();
    let speeds: Vec<f64> = rows.iter().map(|r| r.speed_m_s).collect();
    let delays: Vec<f64> = rows.iter().map(|r| r.delay_s).collect();
    match (Bins::of(&speeds), Bins::of(&delays)) {
        (Some(xb), Some(yb)) => {
            for (stem, label, f, empty) in HEAT {
                let (nx, ny) = (xb.centres.len(), yb.centres.len());
                let mut cells: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); nx]; ny];
                // Per cell: any run at all, any completed flight, any run
                // with its margins measured.
                let mut seen = vec![vec![(false, false, false); nx]; ny];
                for r in rows {
                    let (Some(i), Some(j)) = (xb.index(r.speed_m_s), yb.index(r.delay_s)) else {
                        continue;
                    };
                    let s = &mut seen[j][i];
                    *s = (true, s.1 || r.ok(), s.2 || r.margins_measured());
                    // The one rule of what counts (RunRecord::counted).
                    let v = r.counted(stem, f(r));
                    if !v.is_nan() {
                        cells[j][i].push(v);
                    }
                }
                let margins = column_basis(stem) == ColumnBasis::Margins;
                let nan_labels: Vec<Vec<String>> = seen
                    .iter()
                    .map(|row| {
                        row.iter()
                            .map(|&(any, flown, measured)| {
                                if !any {
                                    "no run"
                                } else if margins && !measured {
                                    "unmeasured"
                                } else if !margins && !flown {
                                    "fail"
                                } else {
                                    empty
                                }
                                .to_string()
                            })
                            .collect()
                    })
                    .collect();
                let z: Vec<Vec<f64>> = cells
                    .into_iter()
                    .map(|row| {
                        row.into_iter()
                            .map(|c| if c.is_empty() { f64::NAN } else { median(c) })
                            .collect()
                    })
                    .collect();
                if z.iter().flatten().all(|v| !v.is_finite()) {
                    notes.push(format!("heat map of {stem}: no finite value"));
                    continue;
                }
                let name = format!("{prefix}heatmap-{stem}.svg");
                let plot = Heatmap {
                    title: format!("{title}: {label}"),
                    x_label: "trim speed (m/s)".into(),
                    y_label: "command delay (s)".into(),
                    x_values: xb.centres.clone(),
                    y_values: yb.centres.clone(),
                    z,
                    colorbar_label: label.into(),
                    digits: 3,
                    nan_label: empty.into(),
                    nan_labels,
                    diverging: stem.starts_with("d_"),
                    ..Default::default()
                };
                match heatmap(dir.join(&name), &plot) {
                    Ok(()) => files.push(name),
                    Err(e) => notes.push(format!("heat map of {stem}: {e}")),
                }
            }
        }
        _ => notes.push("heat maps need both speed and delay swept".into()),
    }
    for (stem, label, f) in HIST {
        let values: Vec<f64> = rows
            .iter()
            .map(|r| r.counted(stem, f(r)))
            .filter(|v| !v.is_nan())
            .collect();
        if !values.iter().any(|v| v.is_finite()) {
            notes.push(format!("histogram of {stem}: no finite value"));
            continue;
        }
        let name = format!("{prefix}hist-{stem}.svg");
        let vlines = if stem.starts_with("d_") {
            vec![RefLine::new(0.0, "linear prediction")]
        } else {
            Vec::new()
        };
        let plot = Histogram {
            title: format!("{title}: {label}"),
            x_label: label.into(),
            bins: (values.len() as f64).sqrt().ceil().clamp(5.0, 30.0) as usize,
            values,
            vlines,
            size: None,
        };
        match histogram(dir.join(&name), &plot) {
            Ok(()) => files.push(name),
            Err(e) => notes.push(format!("histogram of {stem}: {e}")),
        }
    }
    for (stem, label, f) in SCATTER {
        // The measured margin counts where the run's margins were measured.
        let pts: Vec<(f64, f64, f64)> = rows
            .iter()
            .filter(|r| r.margins_measured())
            .map(|r| f(r))
            .collect();
        let ls: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.1, p.0))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let lq: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.2, p.0))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let series: Vec<ScatterSeries> = [
            ("vs sampled-data linear (JSBSim linearisation)", ls, 0),
            ("vs nominal Q_d", lq, 1),
        ]
        .into_iter()
        .filter(|(_, p, _)| !p.is_empty())
        .map(|(n, points, c)| ScatterSeries {
            name: n.into(),
            points,
            color: Some(c),
        })
        .collect();
        if series.is_empty() {
            notes.push(format!(
                "scatter of {stem}: no run with both margins finite"
            ));
            continue;
        }
        let name = format!("{prefix}scatter-{stem}.svg");
        let plot = ScatterPlot {
            title: format!("{title}: {label}, measured against linear"),
            x_label: format!("linear {label}"),
            y_label: format!("measured (nonlinear) {label}"),
            series,
            diagonal: true,
            size: None,
        };
        match scatter(dir.join(&name), &plot) {
            Ok(()) => files.push(name),
            Err(e) => notes.push(format!("scatter of {stem}: {e}")),
        }
    }
    (files, notes)
}
