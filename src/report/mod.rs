//! Report writers: atomic CSV/JSON/Markdown files and SVG plots.
//!
//! Reports only *consume* data computed elsewhere (the freqplot.py /
//! plotting.jl split): nothing in here computes a control quantity.
//!
//! # API
//!
//! Files (all atomic: temp file in the same directory, fsync, rename; parent
//! directories created; errors name the path):
//! - [`write_atomic`]`(path, &[u8])`; [`write_atomic_with`]`(path, |w| ...)`
//!   streams into the file instead
//! - [`write_json_atomic`]`(path, &impl Serialize)` (pretty, final newline)
//! - [`write_csv_atomic`]`(path, &[impl Serialize])` (header from serde)
//! - [`CsvAppender`]: `create(path)`, `open_resume::<T>(path) -> (appender,
//!   Vec<T>)` (drops a torn last row), `append(&row)` (flushed), `sync()`,
//!   `rows()`.
//!
//! Markdown: [`MarkdownTable`]`::new(headers).numeric().row(cells).render()`;
//! numbers with [`fmt_sig`]`(x, digits)`, [`fmt_fixed`]`(x, decimals)`,
//! [`fmt_short`] (NaN is `-`, infinities `inf`/`-inf`).
//!
//! Plots (SVG, written atomically, each `fn(path, &Spec) -> Result<(), ReportError>`):
//! - [`line_plot`]`(path, &`[`LinePlot`]`)`: series of [`Series`] (solid,
//!   dashed, dotted), [`RefLine`] h/v lines, optional log x axis.
//! - [`stacked_time_plot`]`(path, &`[`StackedTimePlot`]`)`: [`Panel`]s sharing x.
//! - [`bode_plot`]`(path, &`[`BodePlot`]`)`: [`BodeCurve`]s (omega_rad_s,
//!   mag_db, phase_deg), magnitude over phase, 0 dB and -180 deg lines.
//! - [`nyquist_plot`]`(path, &`[`NyquistPlot`]`)`: [`NyquistCurve`]s (re, im),
//!   unit circle, critical point -1, equal axes.
//! - [`nichols_plot`]`(path, &`[`NicholsPlot`]`)`: [`NicholsCurve`]s (phase_deg,
//!   mag_db), shaded [`NicholsRegion`]s, marked [`NicholsPoint`]s, the
//!   critical point (-180 deg, 0 dB).
//! - [`heatmap`]`(path, &`[`Heatmap`]`)`: `z[row_y][col_x]`, viridis colour
//!   bar, value in each cell, NaN cells grey ("fail").
//! - [`histogram`]`(path, &`[`Histogram`]`)`: equal bins, reference lines.
//! - [`scatter`]`(path, &`[`ScatterPlot`]`)`: [`ScatterSeries`], optional y = x.
//!
//! Spec structs derive `Default`, so `LinePlot { title, series,
//! ..Default::default() }` works; sizes default to 900 x 600 px.
//!
//! Progress on stderr: [`Progress`]`::start(label, unit, total, done,
//! `[`ProgressMode`]`)`, `inc(failed)`, `message(..)`, `finish()`: a bar on
//! a terminal, a plain line at a steady interval otherwise.
//!
//! Every fallible function returns [`ReportError`].
//!
//! ## References
//!
//! - Y.-D. Liang and B. A. Barsky, "A new concept and method for line
//!   clipping", *ACM Trans. Graphics* 3(1), 1984 (lines clipped to the plot).
//! - S. van der Walt and N. Smith, viridis colour map, matplotlib 2015
//!   (heat maps: perceptually uniform, readable in grey scale).
//! - POSIX `rename(2)`: atomic replacement of a file within one file system.

mod atomic;
mod error;
mod files;
mod html;
mod markdown;
mod plot;
mod progress;

pub use atomic::{
    create_output_dir, remove_stale_temp_files, write_atomic, write_atomic_with, write_csv_atomic,
    write_csv_atomic_with_header, write_json_atomic, CsvAppender, FileSet,
};
pub use error::ReportError;
pub use files::{
    check_replaceable, no_follow, open_append_no_follow, read_limited, read_text, read_text_within,
    read_to_string_limited, MAX_TEXT_INPUT_BYTES,
};
pub use html::{write_report_html, REPORT_HTML};
pub use markdown::{fmt_fixed, fmt_short, fmt_sig, Align, MarkdownTable};
pub use plot::{
    bode_plot, heatmap, histogram, line_plot, nichols_plot, nyquist_plot, scatter,
    stacked_time_plot, BodeCurve, BodePlot, Heatmap, Histogram, LinePlot, LineStyle, NicholsCurve,
    NicholsPlot, NicholsPoint, NicholsRegion, NyquistCurve, NyquistPlot, Panel, RefLine,
    ScatterPlot, ScatterSeries, Series, StackedTimePlot, DEFAULT_SIZE, PALETTE,
};
pub use progress::{Progress, ProgressMode, DEFAULT_PROGRESS_INTERVAL};

/// `n word` with the word in the plural unless `n` is 1 (`1 thread`, `2
/// threads`): counts in user output.
pub fn count(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// Polynomial coefficients as `[c0, c1, ...]` in shortest round-trip form
/// (`[1, 13.69, 416.7]`), in the order given.
pub fn fmt_coeffs(c: &[f64]) -> String {
    let items: Vec<String> = c
        .iter()
        .map(|v| {
            if v.is_finite() && v.fract() == 0.0 && v.abs() < 1e15 {
                format!("{}", *v as i64)
            } else if v.is_finite() && (v.abs() >= 1e15 || v.abs() < 1e-5) {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        })
        .collect();
    format!("[{}]", items.join(", "))
}
