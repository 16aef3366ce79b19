//! SVG plots drawn with plotters (SVG backend, no font files: text is emitted
//! as SVG `<text>` and rendered by the viewer).
//!
//! Every function takes plain data (a spec struct) and a path, renders into a
//! `String` and writes it with [`write_atomic`](super::write_atomic), so a
//! crash never leaves a half-drawn SVG.
//!
//! Robustness rules, the same for every plot:
//! - non-finite points (NaN, inf) are skipped and break the line there; on a
//!   logarithmic axis, values `<= 0` are skipped too;
//! - axis ranges are automatic (all finite points, reference lines included)
//!   unless given explicitly; lines are clipped to the plot area;
//! - empty input (no series, a series with no points, `x`/`y` of different
//!   lengths, nothing finite at all) is a [`ReportError::Plot`] naming the
//!   file, never a panic. A series whose points are all non-finite is still
//!   listed in the legend, marked "(no finite data)".

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::markdown::fmt_short;
use super::{write_atomic, ReportError};

/// Default image size in pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

/// Series colours (the Tableau 10 palette, also matplotlib's default
/// cycle: distinct, and colour-blind friendlier than plotters' defaults). Series `i` uses `PALETTE[i % 10]` unless it names one.
pub const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

const FONT: &str = "sans-serif";
/// plotters' SVG backend writes `font-size = size / 1.24`; this gives the
/// rendered size in px.
fn font(px: f64) -> (&'static str, f64) {
    (FONT, px * 1.24)
}
const TITLE_PX: f64 = 20.0;
const LABEL_PX: f64 = 16.0;
const TICK_PX: f64 = 14.0;
const LEGEND_PX: f64 = 14.0;
const GRID_BOLD: RGBColor = RGBColor(205, 205, 205);
const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
/// Horizontal reference lines: dashed grey.
const REF_COLOR: RGBColor = RGBColor(110, 110, 110);
/// Vertical reference lines (events, crossover frequencies): dotted black.
const VREF_COLOR: RGBColor = RGBColor(30, 30, 30);

/// The colours of a panel's vertical reference lines, one per line in
/// order (black, brick red, deep blue, olive), so that several markers of
/// one plot (a Bode diagram's crossovers and phase crossing) are told
/// apart in the legend.
const VREF_COLORS: [RGBColor; 4] = [
    VREF_COLOR,
    RGBColor(178, 34, 34),
    RGBColor(0, 82, 165),
    RGBColor(120, 120, 0),
];

/// The colour of the `k`-th vertical reference line.
fn vref_color(k: usize) -> RGBColor {
    VREF_COLORS[k % VREF_COLORS.len()]
}

fn palette(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line (the default).
    #[default]
    Solid,
    /// Dashed line (e.g. the linear model beside the JSBSim one).
    Dashed,
    /// Dotted line.
    Dotted,
}

/// One named curve `y(x)`.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Abscissae (same length as `y`).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Line style.
    pub style: LineStyle,
    /// Palette index ([`PALETTE`]); `None` uses the series' position.
    pub color: Option<usize>,
}

impl Series {
    /// A solid series with the automatic colour.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            ..Self::default()
        }
    }

    /// The same series with another line style.
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series with palette colour `color` (to pair curves, e.g. the
    /// linear and the nonlinear response of one scheme).
    pub fn with_color(mut self, color: usize) -> Self {
        self.color = Some(color);
        self
    }
}

/// A horizontal or vertical reference line (dashed grey), with an optional
/// legend label (empty: not in the legend).
#[derive(Debug, Clone, Default)]
pub struct RefLine {
    /// Position on the axis it crosses.
    pub value: f64,
    /// Legend label; empty for none.
    pub label: String,
}

impl RefLine {
    /// A reference line at `value` labelled `label`.
    pub fn new(value: f64, label: impl Into<String>) -> Self {
        Self {
            value,
            label: label.into(),
        }
    }
}

/// A single-panel line plot.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label (with unit, e.g. `"t (s)"`).
    pub x_label: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// Logarithmic x axis (Bode-style frequency axis).
    pub x_log: bool,
    /// The curves.
    pub series: Vec<Series>,
    /// Horizontal reference lines (at y values).
    pub hlines: Vec<RefLine>,
    /// Vertical reference lines (at x values).
    pub vlines: Vec<RefLine>,
    /// Explicit x range; `None` for automatic.
    pub x_range: Option<(f64, f64)>,
    /// Explicit y range; `None` for automatic.
    pub y_range: Option<(f64, f64)>,
    /// Image size in px; `None` for [`DEFAULT_SIZE`].
    pub size: Option<(u32, u32)>,
}

/// One panel of a [`StackedTimePlot`].
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// y-axis label of this panel (with unit).
    pub y_label: String,
    /// The curves (x = the shared time axis).
    pub series: Vec<Series>,
    /// Horizontal reference lines.
    pub hlines: Vec<RefLine>,
    /// Explicit y range; `None` for automatic.
    pub y_range: Option<(f64, f64)>,
}

/// Several panels stacked vertically sharing one x axis (e.g. theta, q and
/// the elevon command of one flight).
#[derive(Debug, Clone, Default)]
pub struct StackedTimePlot {
    /// Title above the panels.
    pub title: String,
    /// Shared x-axis label (drawn under the last panel).
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Vertical reference lines drawn in every panel (e.g. disturbance times).
    pub vlines: Vec<RefLine>,
    /// Explicit shared x range; `None` for automatic.
    pub x_range: Option<(f64, f64)>,
    /// Image size in px; `None` gives 900 x (200 per panel + 100) plus the
    /// legend column's width.
    pub size: Option<(u32, u32)>,
}

// ---------------------------------------------------------------------------
// Shared machinery
// ---------------------------------------------------------------------------

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn plot_err(path: &Path, message: impl Into<String>) -> ReportError {
    ReportError::Plot {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Renders with `draw` into an SVG string and writes it atomically.
fn render_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> DrawResult,
) -> Result<(), ReportError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let r: DrawResult = (|| {
            root.fill(&WHITE)?;
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        r.map_err(|e| plot_err(path, format!("drawing failed: {e}")))?;
    }
    write_atomic(path, svg.as_bytes())
}

/// Tick label of `v` on an axis spanning `range`: 4 significant digits, and
/// an exact "0" for the rounding residue plotters leaves at zero (a tick
/// computed as `-0.3 + 3 * 0.1` is 5.6e-17, not 0).
fn tick_label(v: f64, range: (f64, f64)) -> String {
    let span = (range.1 - range.0).abs();
    if v.abs() <= 1e-9 * span {
        "0".into()
    } else {
        fmt_short(v, 4)
    }
}

/// Checks one series: points present and consistent lengths.
fn check_series(path: &Path, what: &str, s: &Series) -> Result<(), ReportError> {
    if s.x.is_empty() || s.y.is_empty() {
        return Err(plot_err(
            path,
            format!("{what} series '{}' has no points", s.name),
        ));
    }
    if s.x.len() != s.y.len() {
        return Err(plot_err(
            path,
            format!(
                "{what} series '{}' has {} x values but {} y values",
                s.name,
                s.x.len(),
                s.y.len()
            ),
        ));
    }
    Ok(())
}

/// Whether a value is drawable on an axis (finite, and positive if log).
fn usable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Min/max over an iterator of values usable on the axis.
fn extent(values: impl IntoIterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|&v| usable(v, log))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Pads a data extent into an axis range: `pad` fraction on each side on a
/// linear axis; degenerate extents are widened so the axis is never empty.
fn axis_range((lo, hi): (f64, f64), log: bool, pad: f64) -> (f64, f64) {
    if log {
        if hi <= lo * (1.0 + 1e-12) {
            return (lo / 2.0, hi * 2.0);
        }
        let (l, h) = (lo.log10(), hi.log10());
        let p = (h - l) * pad;
        return (10f64.powf(l - p), 10f64.powf(h + p));
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - span * pad, hi + span * pad)
}

/// Tick values of a log axis over `xr`: labelled (bold) lines at the
/// decades, plus 2 and 5 when the range spans at most two decades; light
/// lines at 2..9 x each decade. (plotters' own log ticks drop the first
/// decade and space the light lines evenly in pixels.)
fn log_ticks(xr: (f64, f64)) -> (Vec<f64>, Vec<f64>) {
    let inside = |x: f64| x >= xr.0 * (1.0 - 1e-9) && x <= xr.1 * (1.0 + 1e-9);
    let (d0, d1) = (
        (xr.0.log10() + 1e-9).floor() as i32,
        (xr.1.log10() - 1e-9).ceil() as i32,
    );
    let few = d1 - d0 <= 2;
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    for d in d0..=d1 {
        let base = 10f64.powi(d);
        for k in 1..10 {
            let x = f64::from(k) * base;
            if !inside(x) {
                continue;
            }
            if k == 1 || (few && (k == 2 || k == 5)) {
                bold.push(x);
            } else {
                light.push(x);
            }
        }
    }
    if bold.len() < 2 {
        // Less than a decade: fall back to the range ends.
        bold = vec![xr.0, xr.1];
    }
    (bold, light)
}

/// A log-axis range snapped outward to whole decades (as Bode plots are
/// usually drawn); `extent` must be positive.
fn decade_range((lo, hi): (f64, f64)) -> (f64, f64) {
    // The 1e-9 keeps an exact decade (0.1 computed as 10^-1) from being
    // pushed out by one more decade by rounding.
    let l = (lo.log10() + 1e-9).floor();
    let mut h = (hi.log10() - 1e-9).ceil();
    if h <= l {
        h = l + 1.0;
    }
    (10f64.powf(l), 10f64.powf(h))
}

/// Validates an explicit range.
fn check_range(path: &Path, axis: &str, r: (f64, f64), log: bool) -> Result<(), ReportError> {
    if !(usable(r.0, log) && usable(r.1, log) && r.0 < r.1) {
        return Err(plot_err(
            path,
            format!(
                "{axis} range ({}, {}) is not an increasing pair of {} numbers",
                r.0,
                r.1,
                if log { "positive finite" } else { "finite" }
            ),
        ));
    }
    Ok(())
}

/// Liang-Barsky clipping (Liang and Barsky, ACM TOG 3(1), 1984) of the segment `a -> b` to the box; `None` if the
/// segment lies outside.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Splits a polyline into drawable pieces: breaks at unusable points and
/// clips to the (x, y) box. Clipping happens in log10 space for a log x axis,
/// where the drawn segments are straight.
fn polyline_pieces(
    x: &[f64],
    y: &[f64],
    x_log: bool,
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let fx = |v: f64| if x_log { v.log10() } else { v };
    let gx = |v: f64| if x_log { 10f64.powf(v) } else { v };
    let xr_t = (fx(xr.0), fx(xr.1));
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let flush = |cur: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if !cur.is_empty() {
            pieces.push(std::mem::take(cur));
        }
    };
    for (&xv, &yv) in x.iter().zip(y) {
        if !(usable(xv, x_log) && yv.is_finite()) {
            flush(&mut cur, &mut pieces);
            prev = None;
            continue;
        }
        let p = (fx(xv), yv);
        match prev {
            None => {
                // Isolated start point: keep it only if inside.
                if p.0 >= xr_t.0 && p.0 <= xr_t.1 && p.1 >= yr.0 && p.1 <= yr.1 {
                    cur.push(p);
                }
            }
            Some(a) => match clip_segment(a, p, xr_t, yr) {
                Some((c0, c1)) => {
                    if cur.last() != Some(&c0) {
                        flush(&mut cur, &mut pieces);
                        cur.push(c0);
                    }
                    cur.push(c1);
                    if c1 != p {
                        flush(&mut cur, &mut pieces);
                    }
                }
                None => flush(&mut cur, &mut pieces),
            },
        }
        prev = Some(p);
    }
    flush(&mut cur, &mut pieces);
    pieces
        .into_iter()
        .map(|v| v.into_iter().map(|(a, b)| (gx(a), b)).collect())
        .collect()
}

/// Draws one clipped polyline piece in a line style (the one place the
/// dash patterns are defined).
fn draw_styled_piece<DB: DrawingBackend, X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    piece: Vec<(f64, f64)>,
    style: LineStyle,
    stroke: ShapeStyle,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    match style {
        LineStyle::Solid => chart.draw_series(LineSeries::new(piece, stroke))?,
        LineStyle::Dashed => chart.draw_series(DashedLineSeries::new(piece, 8, 5, stroke))?,
        LineStyle::Dotted => chart.draw_series(DashedLineSeries::new(piece, 2, 4, stroke))?,
    };
    Ok(())
}

/// A legend entry in pixel space.
struct LegendEntry {
    name: String,
    color: RGBColor,
    style: LineStyle,
    /// Marker instead of a line.
    marker: Marker,
}

/// Legend swatch kind.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Marker {
    /// A line in the entry's style.
    Line,
    /// A filled dot (scatter points, histogram bars).
    Dot,
    /// A cross (the critical point).
    Cross,
}

/// Estimated rendered width of `text` at `px`: the average glyph of DejaVu
/// Sans (the usual sans-serif fallback) is 0.55-0.65 em; 0.66 is
/// deliberately generous so that a legend box never clips its text.
fn text_width_px(text: &str, px: f64) -> i32 {
    (text.chars().count() as f64 * px * 0.66).ceil() as i32
}

/// Draws a line (solid/dashed/dotted) in pixel space.
fn draw_px_line(
    area: &DrawingArea<SVGBackend, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    color: RGBColor,
    style: LineStyle,
) -> DrawResult {
    let st = color.stroke_width(2);
    match style {
        LineStyle::Solid => area.draw(&PathElement::new(vec![a, b], st))?,
        LineStyle::Dashed | LineStyle::Dotted => {
            let (on, off) = if style == LineStyle::Dashed {
                (7, 4)
            } else {
                (2, 3)
            };
            let len = (b.0 - a.0).max(1);
            let mut x = 0;
            while x < len {
                let e = (x + on).min(len);
                area.draw(&PathElement::new(vec![(a.0 + x, a.1), (a.0 + e, b.1)], st))?;
                x += on + off;
            }
        }
    }
    Ok(())
}

/// Height of one legend row, px.
fn legend_row_px() -> i32 {
    (LEGEND_PX * 1.45).round() as i32
}

/// Width of a legend's line swatch, px.
const LEGEND_SWATCH_PX: i32 = 28;

/// Margin between a legend box and what surrounds it, px.
const LEGEND_MARGIN_PX: i32 = 8;

/// Size `(width, height)` of the legend box of `entries`, px.
fn legend_box_px(entries: &[LegendEntry]) -> (i32, i32) {
    let bw = entries
        .iter()
        .map(|e| text_width_px(&e.name, LEGEND_PX))
        .max()
        .unwrap_or(0)
        + LEGEND_SWATCH_PX
        + 32; // 8 px left of the swatch, 8 px gap, 16 px right padding
    let bh = legend_row_px() * entries.len() as i32 + 10;
    (bw, bh)
}

/// Draws the legend box in a corner of the plotting area, choosing the corner
/// that hides the fewest data points (`points_norm` in [0,1]^2, y up).
fn draw_legend(
    area: &DrawingArea<SVGBackend, Shift>,
    entries: &[LegendEntry],
    points_norm: &[(f64, f64)],
) -> DrawResult {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (bw, bh) = legend_box_px(entries);
    let margin = LEGEND_MARGIN_PX;
    let (fw, fh) = (
        f64::from(bw + margin) / f64::from(w.max(1)),
        f64::from(bh + margin) / f64::from(h.max(1)),
    );
    // Corners in preference order: upper right, upper left, lower right, lower left.
    let corners = [(true, true), (false, true), (true, false), (false, false)];
    let count = |(right, upper): (bool, bool)| {
        points_norm
            .iter()
            .filter(|(x, y)| {
                let in_x = if right { *x >= 1.0 - fw } else { *x <= fw };
                let in_y = if upper { *y >= 1.0 - fh } else { *y <= fh };
                in_x && in_y
            })
            .count()
    };
    let best = corners
        .iter()
        .copied()
        .min_by_key(|&c| count(c))
        .unwrap_or((true, true));
    let x0 = if best.0 { w - bw - margin } else { margin };
    let y0 = if best.1 { margin } else { h - bh - margin };
    draw_legend_box(area, entries, (x0, y0))
}

/// Draws the legend box of `entries` with its top-left corner at `at` (px).
fn draw_legend_box(
    area: &DrawingArea<SVGBackend, Shift>,
    entries: &[LegendEntry],
    at: (i32, i32),
) -> DrawResult {
    let (x0, y0) = at;
    let (bw, bh) = legend_box_px(entries);
    let row_h = legend_row_px();
    let swatch = LEGEND_SWATCH_PX;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        WHITE.mix(0.88).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + bw, y0 + bh)],
        RGBColor(160, 160, 160).stroke_width(1),
    ))?;
    let text_style = TextStyle::from(font(LEGEND_PX).into_font())
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        ));
    for (i, e) in entries.iter().enumerate() {
        let cy = y0 + 5 + row_h * i as i32 + row_h / 2;
        let sx = x0 + 8;
        match e.marker {
            Marker::Dot => {
                area.draw(&Circle::new((sx + swatch / 2, cy), 4, e.color.filled()))?;
            }
            Marker::Cross => {
                area.draw(&Cross::new(
                    (sx + swatch / 2, cy),
                    5,
                    e.color.stroke_width(3),
                ))?;
            }
            Marker::Line => draw_px_line(area, (sx, cy), (sx + swatch, cy), e.color, e.style)?,
        }
        area.draw(&Text::new(
            e.name.clone(),
            (sx + swatch + 8, cy),
            text_style.clone(),
        ))?;
    }
    Ok(())
}

/// Everything one line panel needs.
struct PanelData<'a> {
    y_label: &'a str,
    series: &'a [Series],
    hlines: &'a [RefLine],
    vlines: &'a [RefLine],
    /// Whether labelled vertical lines go in this panel's legend (only the
    /// first panel of a stack lists them).
    vlines_in_legend: bool,
    /// Whether this panel draws a legend at all (the Bode phase panel
    /// repeats the magnitude panel's curves and does not).
    legend: bool,
    /// Width of a legend column right of the plotting area, px (0: the
    /// legend goes in the emptiest corner inside the plotting area).
    legend_column_px: i32,
    y_range: Option<(f64, f64)>,
}

/// The legend entries of a panel: its series (marked "(no finite data)"
/// where nothing is drawable in the ranges), then the labelled reference
/// lines.
fn panel_legend_entries(
    p: &PanelData,
    x_log: bool,
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = p
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let any = polyline_pieces(&s.x, &s.y, x_log, xr, yr)
                .iter()
                .any(|v| !v.is_empty());
            LegendEntry {
                name: if any {
                    s.name.clone()
                } else {
                    format!("{} (no finite data)", s.name)
                },
                color: series_color(i, s),
                style: s.style,
                marker: Marker::Line,
            }
        })
        .collect();
    ref_entries(p.hlines, false, &mut entries);
    if p.vlines_in_legend {
        ref_entries(p.vlines, true, &mut entries);
    }
    entries
}

/// Whether a legend says something: several entries or a named one.
fn legend_is_useful(entries: &[LegendEntry]) -> bool {
    entries.len() > 1 || entries.iter().any(|e| !e.name.is_empty())
}

fn ref_entries(lines: &[RefLine], vertical: bool, entries: &mut Vec<LegendEntry>) {
    for (k, l) in lines
        .iter()
        .enumerate()
        .filter(|(_, l)| !l.label.is_empty())
    {
        entries.push(LegendEntry {
            name: l.label.clone(),
            color: if vertical { vref_color(k) } else { REF_COLOR },
            style: if vertical {
                LineStyle::Dotted
            } else {
                LineStyle::Dashed
            },
            marker: Marker::Line,
        });
    }
}

fn series_color(i: usize, s: &Series) -> RGBColor {
    palette(s.color.unwrap_or(i))
}

/// Automatic y range of a panel (series and horizontal lines).
fn panel_y_extent(p: &PanelData, x_log: bool) -> Option<(f64, f64)> {
    let ext = series_y_extent(p.series, x_log);
    let lines = extent(p.hlines.iter().map(|l| l.value), false);
    match (ext, lines) {
        (Some(a), Some(b)) => Some((a.0.min(b.0), a.1.max(b.1))),
        (a, b) => a.or(b),
    }
}

/// y extent of the drawable points of `series`.
fn series_y_extent(series: &[Series], x_log: bool) -> Option<(f64, f64)> {
    extent(
        series.iter().flat_map(|s| {
            s.x.iter()
                .zip(&s.y)
                .filter(move |(x, _)| usable(**x, x_log))
                .map(|(_, y)| *y)
        }),
        false,
    )
}

/// Draws one line panel on `area` with the given x range.
fn draw_line_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    p: &PanelData,
    x_label: &str,
    x_log: bool,
    xr: (f64, f64),
    yr: (f64, f64),
    caption: Option<&str>,
) -> DrawResult {
    if p.legend_column_px > 0 {
        let (w, _) = area.dim_in_pixel();
        let (chart_area, legend_area) =
            area.split_horizontally((w as i32 - p.legend_column_px).max(1));
        let inner = PanelData {
            legend: false,
            legend_column_px: 0,
            ..*p
        };
        draw_line_panel(&chart_area, &inner, x_label, x_log, xr, yr, caption)?;
        let entries = panel_legend_entries(p, x_log, xr, yr);
        if p.legend && legend_is_useful(&entries) {
            // Top left of the column, level with the plotting area's top.
            draw_legend_box(&legend_area, &entries, (0, 10 + LEGEND_MARGIN_PX))?;
        }
        return Ok(());
    }
    let mut b = ChartBuilder::on(area);
    b.margin(10)
        .margin_right(25)
        .x_label_area_size(if x_label.is_empty() { 30 } else { 55 })
        .y_label_area_size(80);
    if let Some(c) = caption {
        b.caption(c, font(TITLE_PX));
    }
    if x_log {
        let (bold, light) = log_ticks(xr);
        let xc = (xr.0..xr.1)
            .log_scale()
            .with_key_points(bold)
            .with_light_points(light);
        let chart = b.build_cartesian_2d(xc, yr.0..yr.1)?;
        finish_line_panel(chart, p, x_label, x_log, xr, yr)
    } else {
        let chart = b.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        finish_line_panel(chart, p, x_label, x_log, xr, yr)
    }
}

fn finish_line_panel<'a, X>(
    mut chart: ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, RangedCoordf64>>,
    p: &PanelData,
    x_label: &str,
    x_log: bool,
    xr: (f64, f64),
    yr: (f64, f64),
) -> DrawResult
where
    X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let xfmt = |v: &f64| tick_label(*v, xr);
    let yfmt = |v: &f64| tick_label(*v, yr);
    let mut mesh = chart.configure_mesh();
    if !x_log {
        mesh.x_labels(10).x_max_light_lines(4);
    }
    mesh.x_desc(x_label)
        .y_desc(p.y_label)
        .axis_desc_style(font(LABEL_PX))
        .label_style(font(TICK_PX))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .y_labels(8)
        .y_max_light_lines(4)
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .draw()?;
    let mut norm_pts: Vec<(f64, f64)> = Vec::new();
    let nx = |x: f64| {
        if x_log {
            (x.log10() - xr.0.log10()) / (xr.1.log10() - xr.0.log10())
        } else {
            (x - xr.0) / (xr.1 - xr.0)
        }
    };
    let ny = |y: f64| (y - yr.0) / (yr.1 - yr.0);
    // Reference lines first (under the data).
    for l in p.hlines.iter().filter(|l| l.value.is_finite()) {
        if l.value >= yr.0 && l.value <= yr.1 {
            chart.draw_series(DashedLineSeries::new(
                [(xr.0, l.value), (xr.1, l.value)],
                6,
                4,
                REF_COLOR.stroke_width(1),
            ))?;
        }
    }
    for (k, l) in p.vlines.iter().enumerate() {
        if usable(l.value, x_log) && l.value >= xr.0 && l.value <= xr.1 {
            chart.draw_series(DashedLineSeries::new(
                [(l.value, yr.0), (l.value, yr.1)],
                2,
                3,
                vref_color(k).stroke_width(1),
            ))?;
        }
    }
    for (i, s) in p.series.iter().enumerate() {
        let color = series_color(i, s);
        let pieces = polyline_pieces(&s.x, &s.y, x_log, xr, yr);
        for piece in pieces {
            norm_pts.extend(piece.iter().map(|&(x, y)| (nx(x), ny(y))));
            draw_styled_piece(&mut chart, piece, s.style, color.stroke_width(2))?;
        }
    }
    let entries = panel_legend_entries(p, x_log, xr, yr);
    // Legend only when it says something: several entries or a named one.
    if p.legend && legend_is_useful(&entries) {
        let area = chart.plotting_area().strip_coord_spec();
        draw_legend(&area, &entries, &norm_pts)?;
    }
    Ok(())
}

/// Shared x extent over panels (series and vertical lines).
fn x_extent_of(series: &[&Series], vlines: &[RefLine], x_log: bool) -> Option<(f64, f64)> {
    extent(
        series
            .iter()
            .flat_map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(_, y)| y.is_finite())
                    .map(|(x, _)| *x)
            })
            .chain(vlines.iter().map(|l| l.value)),
        x_log,
    )
}

// ---------------------------------------------------------------------------
// Public plots
// ---------------------------------------------------------------------------

/// Draws a single-panel line plot (legend, grid, automatic or explicit
/// ranges, optional log x axis) to the SVG file `path`.
///
/// # Errors
/// [`ReportError::Plot`] for no series, a series without points, `x`/`y`
/// length mismatch, no finite point at all, or an invalid explicit range;
/// [`ReportError::Io`] from the atomic write.
///
/// # Examples
/// ```
/// use imcpitch::report::{line_plot, LinePlot, LineStyle, RefLine, Series};
/// let dir = tempfile::tempdir().unwrap();
/// let t: Vec<f64> = (0..=100).map(|i| 0.05 * f64::from(i)).collect();
/// let theta: Vec<f64> = t.iter().map(|t| 0.5 * (1.0 - (-t).exp())).collect();
/// let plot = LinePlot {
///     title: "Pitch step".into(),
///     x_label: "t (s)".into(),
///     y_label: "theta (rad)".into(),
///     series: vec![Series::new("linear", t, theta).with_style(LineStyle::Dashed)],
///     hlines: vec![RefLine::new(0.5, "reference")],
///     ..LinePlot::default()
/// };
/// let path = dir.path().join("step.svg");
/// line_plot(&path, &plot).unwrap();
/// assert!(std::fs::read_to_string(&path).unwrap().contains("Pitch step"));
/// ```
pub fn line_plot(path: impl AsRef<Path>, plot: &LinePlot) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.series.is_empty() {
        return Err(plot_err(path, "line plot has no series"));
    }
    for s in &plot.series {
        check_series(path, "line plot", s)?;
    }
    let refs: Vec<&Series> = plot.series.iter().collect();
    let xr = match plot.x_range {
        Some(r) => {
            check_range(path, "x", r, plot.x_log)?;
            r
        }
        None => {
            let e = x_extent_of(&refs, &plot.vlines, plot.x_log)
                .ok_or_else(|| plot_err(path, "no finite point in any series"))?;
            if plot.x_log {
                decade_range(e)
            } else {
                axis_range(e, false, 0.0)
            }
        }
    };
    let panel = PanelData {
        y_label: &plot.y_label,
        series: &plot.series,
        hlines: &plot.hlines,
        vlines: &plot.vlines,
        vlines_in_legend: true,
        legend: true,
        legend_column_px: 0,
        y_range: plot.y_range,
    };
    let yr = match panel.y_range {
        Some(r) => {
            check_range(path, "y", r, false)?;
            r
        }
        None => {
            let e = panel_y_extent(&panel, plot.x_log)
                .ok_or_else(|| plot_err(path, "no finite point in any series"))?;
            axis_range(e, false, 0.05)
        }
    };
    render_svg(path, plot.size.unwrap_or(DEFAULT_SIZE), |root| {
        draw_line_panel(
            root,
            &panel,
            &plot.x_label,
            plot.x_log,
            xr,
            yr,
            Some(&plot.title),
        )
    })
}

/// Draws panels stacked vertically, sharing one x axis (ticks on every
/// panel, the x label under the last one), each with its own legend in a
/// column right of its plotting area (never over the data).
///
/// # Errors
/// As [`line_plot`]; additionally a panel without series is an error (the
/// message names the panel by its y label).
pub fn stacked_time_plot(
    path: impl AsRef<Path>,
    plot: &StackedTimePlot,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.panels.is_empty() {
        return Err(plot_err(path, "stacked plot has no panels"));
    }
    for p in &plot.panels {
        if p.series.is_empty() {
            return Err(plot_err(
                path,
                format!("panel '{}' has no series", p.y_label),
            ));
        }
        for s in &p.series {
            check_series(path, &format!("panel '{}'", p.y_label), s)?;
        }
    }
    let all: Vec<&Series> = plot.panels.iter().flat_map(|p| &p.series).collect();
    let xr = match plot.x_range {
        Some(r) => {
            check_range(path, "x", r, false)?;
            r
        }
        None => {
            let e = x_extent_of(&all, &plot.vlines, false)
                .ok_or_else(|| plot_err(path, "no finite point in any series"))?;
            axis_range(e, false, 0.0)
        }
    };
    let mut panels = Vec::new();
    for (i, p) in plot.panels.iter().enumerate() {
        let d = PanelData {
            y_label: &p.y_label,
            series: &p.series,
            hlines: &p.hlines,
            vlines: &plot.vlines,
            vlines_in_legend: i == 0,
            legend: true,
            legend_column_px: 0,
            y_range: p.y_range,
        };
        let yr = match d.y_range {
            Some(r) => {
                check_range(path, &format!("panel '{}' y", p.y_label), r, false)?;
                r
            }
            // A panel with nothing finite still gets an axis (e.g. a failed
            // flight's elevon trace); its legend says "(no finite data)".
            None => axis_range(
                panel_y_extent(&d, false).unwrap_or((-1.0, 1.0)),
                false,
                0.05,
            ),
        };
        panels.push((d, yr));
    }
    // Legends go in a column right of the plotting areas, where they cover
    // no data: as wide as the widest panel legend, the same for every panel
    // (the x axes stay aligned), and added to the default width.
    let column_px = panels
        .iter()
        .map(|(d, yr)| {
            let e = panel_legend_entries(d, false, xr, *yr);
            if legend_is_useful(&e) {
                legend_box_px(&e).0 + 2 * LEGEND_MARGIN_PX
            } else {
                0
            }
        })
        .max()
        .unwrap_or(0);
    for (d, _) in &mut panels {
        d.legend_column_px = column_px;
    }
    let n = panels.len() as u32;
    let size = plot
        .size
        .unwrap_or((DEFAULT_SIZE.0 + column_px as u32, 200 * n + 100));
    render_svg(path, size, |root| {
        let body = root.titled(&plot.title, font(TITLE_PX))?;
        let areas = body.split_evenly((panels.len(), 1));
        let last = panels.len() - 1;
        for (i, ((d, yr), area)) in panels.iter().zip(&areas).enumerate() {
            let xl = if i == last { plot.x_label.as_str() } else { "" };
            draw_line_panel(area, d, xl, false, xr, *yr, None)?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Bode
// ---------------------------------------------------------------------------

/// One frequency response for [`bode_plot`]: magnitude in dB and phase in
/// degrees against frequency in rad/s (the caller unwraps the phase).
#[derive(Debug, Clone, Default)]
pub struct BodeCurve {
    /// Legend entry.
    pub name: String,
    /// Frequencies (rad/s, positive; others are skipped).
    pub omega_rad_s: Vec<f64>,
    /// Magnitude (dB), same length as `omega_rad_s`.
    pub mag_db: Vec<f64>,
    /// Phase (deg), same length as `omega_rad_s`.
    pub phase_deg: Vec<f64>,
    /// Line style.
    pub style: LineStyle,
    /// Palette index; `None` uses the curve's position.
    pub color: Option<usize>,
}

/// A Bode diagram: magnitude (top) and phase (bottom) on a shared log
/// frequency axis, with the 0 dB and -180 deg lines.
#[derive(Debug, Clone, Default)]
pub struct BodePlot {
    /// Title above the panels.
    pub title: String,
    /// The responses.
    pub curves: Vec<BodeCurve>,
    /// Vertical lines in both panels (e.g. crossover frequencies, rad/s).
    pub vlines: Vec<RefLine>,
    /// Explicit frequency range (rad/s); `None` snaps to whole decades.
    pub omega_range: Option<(f64, f64)>,
    /// Wrap the phase into `[lo, lo + 360)` deg, the curve broken where it
    /// wraps (a dead time's phase is unbounded; wrapped, the chart keeps
    /// the degrees that matter readable). `None` draws it as given.
    pub phase_wrap_deg: Option<f64>,
    /// Explicit phase range (deg) of the phase panel; the curves are
    /// clipped to it (an unwrapped dead time's phase runs to thousands of
    /// degrees; the window keeps the crossings readable without wrapping
    /// the curve into a sawtooth). `None`: the curves' extent.
    pub phase_range_deg: Option<(f64, f64)>,
    /// Image size in px; `None` gives 900 x 700.
    pub size: Option<(u32, u32)>,
}

/// `(omega, phase)` with the phase wrapped into `[lo, lo + 360)` and a NaN
/// point inserted at every wrap (so no line joins the two ends).
fn wrap_phase(omega: &[f64], phase: &[f64], lo: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let mut prev = f64::NAN;
    for (&w, &p) in omega.iter().zip(phase) {
        let q = p - 360.0 * ((p - lo) / 360.0).floor();
        if prev.is_finite() && (q - prev).abs() > 180.0 {
            x.push(f64::NAN);
            y.push(f64::NAN);
        }
        x.push(w);
        y.push(q);
        prev = q;
    }
    (x, y)
}

/// Draws a Bode diagram (two stacked panels sharing the log frequency axis).
///
/// # Errors
/// As [`line_plot`]: no curves, empty or mismatched vectors (the message
/// names the curve), nothing finite, invalid range; I/O errors.
pub fn bode_plot(path: impl AsRef<Path>, plot: &BodePlot) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.curves.is_empty() {
        return Err(plot_err(path, "Bode plot has no curves"));
    }
    let mut mag = Vec::new();
    let mut phase = Vec::new();
    for (i, c) in plot.curves.iter().enumerate() {
        let color = Some(c.color.unwrap_or(i));
        let m = Series {
            name: c.name.clone(),
            x: c.omega_rad_s.clone(),
            y: c.mag_db.clone(),
            style: c.style,
            color,
        };
        let (x, y) = match plot.phase_wrap_deg {
            Some(lo) if c.omega_rad_s.len() == c.phase_deg.len() => {
                wrap_phase(&c.omega_rad_s, &c.phase_deg, lo)
            }
            _ => (c.omega_rad_s.clone(), c.phase_deg.clone()),
        };
        let ph = Series { x, y, ..m.clone() };
        check_series(path, "Bode magnitude", &m)?;
        check_series(path, "Bode phase", &ph)?;
        mag.push(m);
        phase.push(ph);
    }
    let refs: Vec<&Series> = mag.iter().chain(&phase).collect();
    let xr = match plot.omega_range {
        Some(r) => {
            check_range(path, "omega", r, true)?;
            r
        }
        None => decade_range(
            x_extent_of(&refs, &plot.vlines, true)
                .ok_or_else(|| plot_err(path, "no finite point with omega > 0"))?,
        ),
    };
    let zero_db = [RefLine::new(0.0, "")];
    let minus_180 = [RefLine::new(-180.0, "")];
    let mag_p = PanelData {
        y_label: "magnitude (dB)",
        series: &mag,
        hlines: &zero_db,
        vlines: &plot.vlines,
        vlines_in_legend: true,
        legend: true,
        legend_column_px: 0,
        y_range: None,
    };
    let ph_p = PanelData {
        y_label: "phase (deg)",
        series: &phase,
        hlines: &minus_180,
        vlines: &plot.vlines,
        vlines_in_legend: false,
        legend: false,
        legend_column_px: 0,
        y_range: None,
    };
    let yr_m = axis_range(
        panel_y_extent(&mag_p, true).unwrap_or((-1.0, 1.0)),
        false,
        0.05,
    );
    // The -180 deg line is included in the range only when the phase goes
    // below -90 deg (a loop that can approach it), so a phase-lead curve is
    // not squashed against a far-away line.
    let ph_ext = series_y_extent(&phase, true).unwrap_or((-1.0, 1.0));
    let ph_ext = if ph_ext.0 < -90.0 {
        (ph_ext.0.min(-180.0), ph_ext.1)
    } else {
        ph_ext
    };
    let yr_p = match plot.phase_range_deg {
        Some(r) => {
            check_range(path, "phase", r, false)?;
            r
        }
        None => axis_range(ph_ext, false, 0.05),
    };
    render_svg(path, plot.size.unwrap_or((DEFAULT_SIZE.0, 700)), |root| {
        let body = root.titled(&plot.title, font(TITLE_PX))?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
        draw_line_panel(&top, &mag_p, "", true, xr, yr_m, None)?;
        draw_line_panel(&bottom, &ph_p, "omega (rad/s)", true, xr, yr_p, None)
    })
}

// ---------------------------------------------------------------------------
// Nyquist
// ---------------------------------------------------------------------------

/// One Nyquist locus `L(j omega)` for positive frequencies.
#[derive(Debug, Clone, Default)]
pub struct NyquistCurve {
    /// Legend entry.
    pub name: String,
    /// Real parts.
    pub re: Vec<f64>,
    /// Imaginary parts, same length as `re`.
    pub im: Vec<f64>,
    /// Line style.
    pub style: LineStyle,
    /// Palette index; `None` uses the curve's position.
    pub color: Option<usize>,
}

/// A Nyquist diagram with the unit circle and the critical point -1.
#[derive(Debug, Clone, Default)]
pub struct NyquistPlot {
    /// Title.
    pub title: String,
    /// The loci (positive frequencies; the mirror image for negative
    /// frequencies is drawn thin and dotted when `mirror` is set).
    pub curves: Vec<NyquistCurve>,
    /// Also draw the complex-conjugate locus (negative frequencies).
    pub mirror: bool,
    /// Half-width of the square window centred on the origin; `None`: the
    /// data extent, at least 1.5 (unit circle visible) and at most 3 (a loop
    /// with an integrator goes to infinity; the part outside is clipped, and
    /// the region that decides the margins stays readable).
    pub half_width: Option<f64>,
    /// Image size in px; `None` gives 700 x 700 (equal axis scaling).
    pub size: Option<(u32, u32)>,
}

/// Draws a Nyquist diagram: loci, unit circle (dashed), critical point -1
/// (red cross), equal scaling on both axes.
///
/// # Errors
/// As [`line_plot`]: no curves, empty or mismatched vectors, nothing finite,
/// an invalid `half_width`; I/O errors.
pub fn nyquist_plot(path: impl AsRef<Path>, plot: &NyquistPlot) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.curves.is_empty() {
        return Err(plot_err(path, "Nyquist plot has no curves"));
    }
    let mut series = Vec::new();
    for (i, c) in plot.curves.iter().enumerate() {
        let s = Series {
            name: c.name.clone(),
            x: c.re.clone(),
            y: c.im.clone(),
            style: c.style,
            color: Some(c.color.unwrap_or(i)),
        };
        check_series(path, "Nyquist", &s)?;
        series.push(s);
    }
    let finite = |s: &Series| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(a, b)| a.abs().max(b.abs()))
            .collect::<Vec<_>>()
    };
    let h = match plot.half_width {
        Some(h) => {
            if !(h.is_finite() && h > 0.0) {
                return Err(plot_err(
                    path,
                    format!("half_width {h} must be finite and > 0"),
                ));
            }
            h
        }
        None => {
            let m = series
                .iter()
                .flat_map(finite)
                .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))))
                .ok_or_else(|| plot_err(path, "no finite point in any curve"))?;
            (m * 1.05).clamp(1.5, 3.0)
        }
    };
    let r = (-h, h);
    render_svg(path, plot.size.unwrap_or((700, 700)), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&plot.title, font(TITLE_PX))
            .margin(10)
            .margin_right(25)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(r.0..r.1, r.0..r.1)?;
        let fmt = |v: &f64| tick_label(*v, r);
        chart
            .configure_mesh()
            .x_desc("Re")
            .y_desc("Im")
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .max_light_lines(4)
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .draw()?;
        // Axes through the origin and the unit circle.
        for seg in [[(r.0, 0.0), (r.1, 0.0)], [(0.0, r.0), (0.0, r.1)]] {
            chart.draw_series(LineSeries::new(seg, RGBColor(150, 150, 150)))?;
        }
        let circle: Vec<(f64, f64)> = (0..=360)
            .map(|k| {
                let a = f64::from(k).to_radians();
                (a.cos(), a.sin())
            })
            .collect();
        chart.draw_series(DashedLineSeries::new(
            circle,
            6,
            4,
            REF_COLOR.stroke_width(1),
        ))?;
        let mut entries = Vec::new();
        let mut norm = Vec::new();
        for (i, s) in series.iter().enumerate() {
            let color = series_color(i, s);
            let mut draw = |y: &[f64], style: LineStyle, width: u32| -> DrawResult {
                for piece in polyline_pieces(&s.x, y, false, r, r) {
                    norm.extend(
                        piece
                            .iter()
                            .map(|&(a, b)| ((a - r.0) / (2.0 * h), (b - r.0) / (2.0 * h))),
                    );
                    draw_styled_piece(&mut chart, piece, style, color.stroke_width(width))?;
                }
                Ok(())
            };
            if plot.mirror {
                let neg: Vec<f64> = s.y.iter().map(|v| -v).collect();
                draw(&neg, LineStyle::Dotted, 1)?;
            }
            draw(&s.y, s.style, 2)?;
            entries.push(LegendEntry {
                name: s.name.clone(),
                color,
                style: s.style,
                marker: Marker::Line,
            });
        }
        let red = RGBColor(214, 39, 40);
        chart.draw_series([Cross::new((-1.0, 0.0), 7, red.stroke_width(3))])?;
        entries.push(LegendEntry {
            name: "critical point -1".into(),
            color: red,
            style: LineStyle::Solid,
            marker: Marker::Cross,
        });
        entries.push(LegendEntry {
            name: "unit circle".into(),
            color: REF_COLOR,
            style: LineStyle::Dashed,
            marker: Marker::Line,
        });
        let area = chart.plotting_area().strip_coord_spec();
        draw_legend(&area, &entries, &norm)
    })
}

// ---------------------------------------------------------------------------
// Nichols
// ---------------------------------------------------------------------------

/// One open-loop locus for [`nichols_plot`]: gain (dB) against phase (deg),
/// ordered by frequency (the caller unwraps the phase onto the branch it
/// wants, e.g. around -180 deg).
#[derive(Debug, Clone, Default)]
pub struct NicholsCurve {
    /// Legend entry.
    pub name: String,
    /// Phase (deg).
    pub phase_deg: Vec<f64>,
    /// Gain (dB), same length as `phase_deg`.
    pub mag_db: Vec<f64>,
    /// Line style.
    pub style: LineStyle,
    /// Palette index; `None` uses the curve's position.
    pub color: Option<usize>,
}

/// A closed region drawn shaded (e.g. the points a loop must avoid for a
/// given disk margin), as a polygon in (phase deg, gain dB).
#[derive(Debug, Clone, Default)]
pub struct NicholsRegion {
    /// Legend entry.
    pub name: String,
    /// Polygon vertices: phase (deg).
    pub phase_deg: Vec<f64>,
    /// Polygon vertices: gain (dB), same length as `phase_deg`.
    pub mag_db: Vec<f64>,
    /// Palette index of fill and outline.
    pub color: usize,
    /// Fill it (else the outline only, dashed).
    pub filled: bool,
}

/// A marked point (e.g. a measured margin: `(-180 + PM, 0 dB)` or
/// `(-180, -GM)`).
#[derive(Debug, Clone, Default)]
pub struct NicholsPoint {
    /// Legend entry (none when empty: a second point of the same kind).
    pub name: String,
    /// Phase (deg).
    pub phase_deg: f64,
    /// Gain (dB).
    pub mag_db: f64,
    /// Palette index.
    pub color: usize,
    /// A cross (else a filled dot).
    pub cross: bool,
}

/// A Nichols chart: open-loop gain (dB) against phase (deg), with the
/// critical point (-180 deg, 0 dB), shaded regions and marked points.
#[derive(Debug, Clone, Default)]
pub struct NicholsPlot {
    /// Title.
    pub title: String,
    /// The loci.
    pub curves: Vec<NicholsCurve>,
    /// Shaded regions, drawn first.
    pub regions: Vec<NicholsRegion>,
    /// Marked points, drawn last.
    pub points: Vec<NicholsPoint>,
    /// Phase range (deg); `None`: -360 to 0.
    pub phase_range: Option<(f64, f64)>,
    /// Gain range (dB); `None`: -30 to +30.
    pub mag_range: Option<(f64, f64)>,
    /// Image size in px; `None` gives 900 x 700.
    pub size: Option<(u32, u32)>,
}

/// Draws a Nichols chart (see [`NicholsPlot`]). The loci are clipped to the
/// ranges (a loop with an integrator leaves through the top).
///
/// # Errors
/// As [`line_plot`]: no curves, empty or mismatched vectors (the message
/// names the curve or region), an invalid range; I/O errors.
pub fn nichols_plot(path: impl AsRef<Path>, plot: &NicholsPlot) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.curves.is_empty() {
        return Err(plot_err(path, "Nichols chart has no curves"));
    }
    let mut series = Vec::new();
    for (i, c) in plot.curves.iter().enumerate() {
        let s = Series {
            name: c.name.clone(),
            x: c.phase_deg.clone(),
            y: c.mag_db.clone(),
            style: c.style,
            color: Some(c.color.unwrap_or(i)),
        };
        check_series(path, "Nichols", &s)?;
        series.push(s);
    }
    for r in &plot.regions {
        if r.phase_deg.len() != r.mag_db.len() || r.phase_deg.len() < 3 {
            return Err(plot_err(
                path,
                format!(
                    "Nichols region '{}' needs at least 3 vertices with as many gains as phases",
                    r.name
                ),
            ));
        }
    }
    let xr = plot.phase_range.unwrap_or((-360.0, 0.0));
    let yr = plot.mag_range.unwrap_or((-30.0, 30.0));
    check_range(path, "phase", xr, false)?;
    check_range(path, "gain", yr, false)?;
    render_svg(path, plot.size.unwrap_or(DEFAULT_SIZE), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&plot.title, font(TITLE_PX))
            .margin(10)
            .margin_right(25)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        let fx = |v: &f64| tick_label(*v, xr);
        let fy = |v: &f64| tick_label(*v, yr);
        chart
            .configure_mesh()
            .x_desc("open-loop phase (deg)")
            .y_desc("open-loop gain (dB)")
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .max_light_lines(4)
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .draw()?;
        let grey = RGBColor(150, 150, 150);
        chart.draw_series(LineSeries::new([(xr.0, 0.0), (xr.1, 0.0)], grey))?;
        let mut p180 = -180.0;
        while p180 > xr.0 {
            p180 -= 360.0;
        }
        while p180 <= xr.1 {
            if p180 >= xr.0 {
                chart.draw_series(LineSeries::new([(p180, yr.0), (p180, yr.1)], grey))?;
            }
            p180 += 360.0;
        }
        let norm_of = |(a, b): (f64, f64)| ((a - xr.0) / (xr.1 - xr.0), (b - yr.0) / (yr.1 - yr.0));
        let mut entries = Vec::new();
        let mut norm = Vec::new();
        for r in &plot.regions {
            let color = palette(r.color);
            let poly: Vec<(f64, f64)> = r
                .phase_deg
                .iter()
                .zip(&r.mag_db)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(&a, &b)| (a.clamp(xr.0, xr.1), b.clamp(yr.0, yr.1)))
                .collect();
            norm.extend(poly.iter().copied().map(norm_of));
            let mut ring = poly.clone();
            if let Some(&first) = poly.first() {
                ring.push(first);
            }
            if r.filled {
                chart.draw_series([Polygon::new(poly, color.mix(0.18).filled())])?;
                chart.draw_series(LineSeries::new(ring, color.stroke_width(1)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(ring, 6, 4, color.stroke_width(2)))?;
            }
            entries.push(LegendEntry {
                name: r.name.clone(),
                color,
                style: if r.filled {
                    LineStyle::Solid
                } else {
                    LineStyle::Dashed
                },
                marker: if r.filled { Marker::Dot } else { Marker::Line },
            });
        }
        for (i, s) in series.iter().enumerate() {
            let color = series_color(i, s);
            for piece in polyline_pieces(&s.x, &s.y, false, xr, yr) {
                norm.extend(piece.iter().copied().map(norm_of));
                draw_styled_piece(&mut chart, piece, s.style, color.stroke_width(2))?;
            }
            entries.push(LegendEntry {
                name: s.name.clone(),
                color,
                style: s.style,
                marker: Marker::Line,
            });
        }
        for p in &plot.points {
            if !(p.phase_deg.is_finite() && p.mag_db.is_finite()) {
                continue;
            }
            let at = (p.phase_deg.clamp(xr.0, xr.1), p.mag_db.clamp(yr.0, yr.1));
            norm.push(norm_of(at));
            let color = palette(p.color);
            if p.cross {
                chart.draw_series([Cross::new(at, 7, color.stroke_width(3))])?;
            } else {
                chart.draw_series([Circle::new(at, 5, color.filled())])?;
            }
            if !p.name.is_empty() {
                entries.push(LegendEntry {
                    name: p.name.clone(),
                    color,
                    style: LineStyle::Solid,
                    marker: if p.cross { Marker::Cross } else { Marker::Dot },
                });
            }
        }
        let area = chart.plotting_area().strip_coord_spec();
        draw_legend(&area, &entries, &norm)
    })
}

// ---------------------------------------------------------------------------
// Heat map
// ---------------------------------------------------------------------------

/// A heat map over a grid (e.g. settling time over speed x delay), one
/// coloured cell per value, the value written in the cell.
#[derive(Debug, Clone, Default)]
pub struct Heatmap {
    /// Title.
    pub title: String,
    /// x-axis label (with unit).
    pub x_label: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// Column values (shown as tick labels), `z[j].len()` of them.
    pub x_values: Vec<f64>,
    /// Row values (bottom to top), `z.len()` of them.
    pub y_values: Vec<f64>,
    /// `z[j][i]` is the cell at `(x_values[i], y_values[j])`. NaN is a failed
    /// or missing cell, drawn grey; `+-inf` take the end colours and print as
    /// `inf` / `-inf`.
    pub z: Vec<Vec<f64>>,
    /// Label of the colour bar (quantity and unit).
    pub colorbar_label: String,
    /// Explicit colour range; `None`: the finite min and max of `z`.
    pub z_range: Option<(f64, f64)>,
    /// Significant digits of the cell values; 0 means 3.
    pub digits: usize,
    /// Text written in NaN cells and beside the grey key; empty means "fail".
    pub nan_label: String,
    /// Per-cell text of NaN cells (`nan_labels[j][i]`, an empty string
    /// meaning [`Heatmap::nan_label`]); empty for `nan_label` everywhere.
    /// The key lists every text used, one line each.
    pub nan_labels: Vec<Vec<String>>,
    /// Image size in px; `None` for [`DEFAULT_SIZE`].
    pub size: Option<(u32, u32)>,
    /// A signed quantity (a delta): a diverging colour map centred on zero,
    /// the colour range symmetric about it (`+-max |z|`, or `z_range`
    /// made symmetric).
    pub diverging: bool,
}

/// ColorBrewer's 9-class RdBu, blue (negative) through white to red
/// (positive) (Harrower and Brewer, 2003), interpolated linearly.
const RDBU: [(f64, f64, f64); 9] = [
    (33.0, 102.0, 172.0),
    (67.0, 147.0, 195.0),
    (146.0, 197.0, 222.0),
    (209.0, 229.0, 240.0),
    (247.0, 247.0, 247.0),
    (253.0, 219.0, 199.0),
    (244.0, 165.0, 130.0),
    (214.0, 96.0, 77.0),
    (178.0, 24.0, 43.0),
];

/// Colour of `t` in [0, 1] (clamped) on a sampled map.
fn sampled_map(map: &[(f64, f64, f64)], t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let f = t * (map.len() - 1) as f64;
    let i = (f.floor() as usize).min(map.len() - 2);
    let u = f - i as f64;
    let (a, b) = (map[i], map[i + 1]);
    let c = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
    RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// Viridis, sampled at 9 points (from matplotlib's published table; van der
/// Walt and Smith, 2015), interpolated linearly between them.
const VIRIDIS: [(f64, f64, f64); 9] = [
    (68.0, 1.0, 84.0),
    (71.0, 44.0, 122.0),
    (59.0, 81.0, 139.0),
    (44.0, 113.0, 142.0),
    (33.0, 144.0, 141.0),
    (39.0, 173.0, 129.0),
    (92.0, 200.0, 99.0),
    (170.0, 220.0, 50.0),
    (253.0, 231.0, 37.0),
];
const NAN_CELL: RGBColor = RGBColor(190, 190, 190);

/// Colour of `t` in [0, 1] (clamped) on the viridis map.
fn viridis(t: f64) -> RGBColor {
    sampled_map(&VIRIDIS, t)
}

/// Black or white, whichever reads better on `bg` (relative luminance).
fn text_on(bg: RGBColor) -> RGBColor {
    let l = 0.2126 * f64::from(bg.0) + 0.7152 * f64::from(bg.1) + 0.0722 * f64::from(bg.2);
    if l > 140.0 {
        BLACK
    } else {
        WHITE
    }
}

/// Draws a heat map with a colour bar, a grey key for NaN cells, and each
/// cell's value written in it (font shrinks with the cell; omitted when the
/// cells are too small to hold legible text).
///
/// # Errors
/// [`ReportError::Plot`] for an empty grid, rows of a length other than
/// `x_values.len()`, `z.len() != y_values.len()`, or an invalid `z_range`;
/// I/O errors. An all-NaN grid is drawn (all grey), not an error: it is a
/// campaign in which every run failed.
pub fn heatmap(path: impl AsRef<Path>, plot: &Heatmap) -> Result<(), ReportError> {
    let path = path.as_ref();
    let (nx, ny) = (plot.x_values.len(), plot.y_values.len());
    if nx == 0 || ny == 0 {
        return Err(plot_err(path, "heat map has no x or no y values"));
    }
    if plot.z.len() != ny {
        return Err(plot_err(
            path,
            format!("heat map has {} rows of z but {ny} y values", plot.z.len()),
        ));
    }
    if let Some((j, row)) = plot.z.iter().enumerate().find(|(_, r)| r.len() != nx) {
        return Err(plot_err(
            path,
            format!(
                "heat map row {j} has {} values but there are {nx} x values",
                row.len()
            ),
        ));
    }
    let (z0, z1) = match plot.z_range {
        Some(r) => {
            check_range(path, "z", r, false)?;
            r
        }
        None => {
            let e = extent(plot.z.iter().flatten().copied(), false).unwrap_or((0.0, 1.0));
            if e.1 > e.0 {
                e
            } else {
                axis_range(e, false, 0.0)
            }
        }
    };
    let (z0, z1) = if plot.diverging {
        let m = z0.abs().max(z1.abs());
        let m = if m > 0.0 { m } else { 1.0 };
        (-m, m)
    } else {
        (z0, z1)
    };
    let cmap = |t: f64| {
        if plot.diverging {
            sampled_map(&RDBU, t)
        } else {
            viridis(t)
        }
    };
    let digits = if plot.digits == 0 { 3 } else { plot.digits };
    let default_nan = if plot.nan_label.is_empty() {
        "fail"
    } else {
        plot.nan_label.as_str()
    };
    let nan_label = |i: usize, j: usize| -> &str {
        plot.nan_labels
            .get(j)
            .and_then(|row| row.get(i))
            .map(String::as_str)
            .filter(|l| !l.is_empty())
            .unwrap_or(default_nan)
    };
    // The texts of the NaN cells, in order of first use (the key's lines).
    let mut keys: Vec<&str> = Vec::new();
    for (j, row) in plot.z.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            let l = nan_label(i, j);
            if v.is_nan() && !keys.contains(&l) {
                keys.push(l);
            }
        }
    }
    let labels = |v: &[f64]| v.iter().map(|&x| fmt_short(x, 4)).collect::<Vec<_>>();
    let (xl, yl) = (labels(&plot.x_values), labels(&plot.y_values));
    render_svg(path, plot.size.unwrap_or(DEFAULT_SIZE), |root| {
        let body = root.titled(&plot.title, font(TITLE_PX))?;
        let (bw, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(bw.saturating_sub(150));
        // Cell (i, j) spans [i, i+1] x [j, j+1]. Tick labels are drawn here
        // at the cell centres (plotters would place "nice" numbers instead).
        let mut chart = ChartBuilder::on(&main)
            .margin(10)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc(&plot.x_label)
            .y_desc(&plot.y_label)
            .axis_desc_style(font(LABEL_PX))
            .draw()?;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let (cw, ch) = (f64::from(pw) / nx as f64, f64::from(ph) / ny as f64);
        let centred = |h: plotters::style::text_anchor::HPos,
                       v: plotters::style::text_anchor::VPos| {
            plotters::style::text_anchor::Pos::new(h, v)
        };
        use plotters::style::text_anchor::{HPos, VPos};
        for (j, row) in plot.z.iter().enumerate() {
            for (i, &v) in row.iter().enumerate() {
                let (x, y) = (i as f64, j as f64);
                let color = if v.is_nan() {
                    NAN_CELL
                } else {
                    cmap((v - z0) / (z1 - z0))
                };
                chart
                    .draw_series([Rectangle::new([(x, y), (x + 1.0, y + 1.0)], color.filled())])?;
                // Thin white borders separate readable cells; on a fine grid
                // they would wash the colours out.
                if cw >= 14.0 && ch >= 14.0 {
                    chart.draw_series([Rectangle::new(
                        [(x, y), (x + 1.0, y + 1.0)],
                        WHITE.stroke_width(1),
                    )])?;
                }
                let text = if v.is_nan() {
                    nan_label(i, j).to_string()
                } else {
                    fmt_short(v, digits)
                };
                // Font: at most 14 px, at most 40 % of the cell height, and
                // narrow enough for the text to fit in 90 % of the width.
                let px = TICK_PX
                    .min(0.4 * ch)
                    .min(0.9 * cw / (0.62 * text.chars().count().max(1) as f64));
                if px >= 8.0 {
                    let fg = text_on(color);
                    let style = TextStyle::from(font(px).into_font())
                        .color(&fg)
                        .pos(centred(HPos::Center, VPos::Center));
                    chart.draw_series([Text::new(text, (x + 0.5, y + 0.5), style)])?;
                }
            }
        }
        // Tick labels at cell centres, thinned so that they never overlap.
        // Drawn on the root in absolute pixels: a sub-area clamps
        // coordinates to itself, so the labels outside it would collapse.
        let (px_x, px_y) = chart.plotting_area().get_pixel_range();
        let (ox, oy) = (px_x.start, px_y.start);
        let area = root;
        let tick_style = TextStyle::from(font(TICK_PX).into_font()).color(&BLACK);
        let widest = xl
            .iter()
            .map(|l| text_width_px(l, TICK_PX))
            .max()
            .unwrap_or(0);
        let x_every = ((f64::from(widest + 8) / cw).ceil() as usize).max(1);
        let y_every = ((TICK_PX * 1.4 / ch).ceil() as usize).max(1);
        for (i, l) in xl.iter().enumerate().step_by(x_every) {
            let x = ox + (cw * (i as f64 + 0.5)).round() as i32;
            let y = oy + ph as i32;
            area.draw(&PathElement::new(vec![(x, y), (x, y + 6)], BLACK))?;
            area.draw(&Text::new(
                l.clone(),
                (x, y + 11),
                tick_style.pos(centred(HPos::Center, VPos::Top)),
            ))?;
        }
        for (j, l) in yl.iter().enumerate().step_by(y_every) {
            let y = oy + (f64::from(ph) - ch * (j as f64 + 0.5)).round() as i32;
            area.draw(&PathElement::new(vec![(ox - 6, y), (ox, y)], BLACK))?;
            area.draw(&Text::new(
                l.clone(),
                (ox - 10, y),
                tick_style.pos(centred(HPos::Right, VPos::Center)),
            ))?;
        }
        // Colour bar.
        let (bar_area, key) = {
            let (_, bh) = bar.dim_in_pixel();
            let key_h = 15 + 25 * keys.len().max(1) as u32;
            bar.split_vertically(bh.saturating_sub(key_h))
        };
        let mut cb = ChartBuilder::on(&bar_area)
            .margin_top(10)
            .margin_bottom(10)
            .margin_left(5)
            .margin_right(5)
            .y_label_area_size(0)
            .right_y_label_area_size(95)
            .build_cartesian_2d(0.0..1.0, z0..z1)?;
        let fz = |v: &f64| tick_label(*v, (z0, z1));
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&plot.colorbar_label)
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .y_label_formatter(&fz)
            .y_labels(6)
            .draw()?;
        let steps = 64;
        for k in 0..steps {
            let a = z0 + (z1 - z0) * k as f64 / steps as f64;
            let b = z0 + (z1 - z0) * (k + 1) as f64 / steps as f64;
            cb.draw_series([Rectangle::new(
                [(0.0, a), (1.0, b)],
                cmap((k as f64 + 0.5) / steps as f64).filled(),
            )])?;
        }
        // Grey key for NaN cells (only when there are some): one line per
        // text, its font shrunk until the widest fits beside the swatch.
        let (kw, _) = key.dim_in_pixel();
        let room = f64::from(kw.saturating_sub(44).max(20));
        for (k, l) in keys.iter().enumerate() {
            let y = 10 + 25 * k as i32;
            key.draw(&Rectangle::new([(6, y), (30, y + 20)], NAN_CELL.filled()))?;
            let mut px = TICK_PX;
            while px > 8.0 && f64::from(text_width_px(l, px)) > room {
                px -= 1.0;
            }
            key.draw(&Text::new(
                l.to_string(),
                (36, y + 10),
                TextStyle::from(font(px).into_font()).pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                )),
            ))?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Histogram
// ---------------------------------------------------------------------------

/// A histogram of a sample (e.g. delay margins over a campaign).
#[derive(Debug, Clone, Default)]
pub struct Histogram {
    /// Title.
    pub title: String,
    /// x-axis label (quantity and unit).
    pub x_label: String,
    /// The sample; non-finite values are left out and counted in a note.
    pub values: Vec<f64>,
    /// Number of equal-width bins over the finite range (at least 1).
    pub bins: usize,
    /// Vertical reference lines (e.g. the linear prediction).
    pub vlines: Vec<RefLine>,
    /// Image size in px; `None` for [`DEFAULT_SIZE`].
    pub size: Option<(u32, u32)>,
}

/// Counts `values` into `bins` equal bins over `[lo, hi]` (the last bin is
/// closed). Plotting helper only, exposed for tests.
fn bin_counts(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
    let mut counts = vec![0usize; bins];
    let w = (hi - lo) / bins as f64;
    for &v in values.iter().filter(|v| v.is_finite()) {
        let k = (((v - lo) / w).floor().max(0.0) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
}

/// Draws a histogram (count per bin) with optional reference lines; a note
/// in the corner says how many non-finite values were left out.
///
/// # Errors
/// [`ReportError::Plot`] for `bins == 0` or no finite value; I/O errors.
pub fn histogram(path: impl AsRef<Path>, plot: &Histogram) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.bins == 0 {
        return Err(plot_err(path, "histogram needs at least one bin"));
    }
    let (lo, hi) = extent(plot.values.iter().copied(), false)
        .ok_or_else(|| plot_err(path, "histogram has no finite value"))?;
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        axis_range((lo, hi), false, 0.0)
    };
    let counts = bin_counts(&plot.values, lo, hi, plot.bins);
    let omitted = plot.values.iter().filter(|v| !v.is_finite()).count();
    let w = (hi - lo) / plot.bins as f64;
    let xe = extent(
        [lo, hi]
            .into_iter()
            .chain(plot.vlines.iter().map(|l| l.value)),
        false,
    )
    .unwrap_or((lo, hi));
    let xr = axis_range(xe, false, 0.03);
    let cmax = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let yr = (0.0, cmax * 1.1);
    render_svg(path, plot.size.unwrap_or(DEFAULT_SIZE), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&plot.title, font(TITLE_PX))
            .margin(10)
            .margin_right(25)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        let fx = |v: &f64| tick_label(*v, xr);
        // Counts are whole numbers: only whole ticks are labelled, and few
        // enough that a small count gets one per unit (0, 1, 2), never 0.2.
        let fy = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("{}", v.round() as i64)
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .x_desc(&plot.x_label)
            .y_desc("count")
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .y_labels((cmax as usize + 1).clamp(2, 10))
            .disable_x_mesh()
            .y_max_light_lines(0)
            .bold_line_style(GRID_BOLD)
            .draw()?;
        let fill = palette(0);
        for (k, &c) in counts.iter().enumerate() {
            let a = lo + w * k as f64;
            let bar = [(a, 0.0), (a + w, c as f64)];
            chart.draw_series([Rectangle::new(bar, fill.mix(0.8).filled())])?;
            chart.draw_series([Rectangle::new(bar, WHITE.stroke_width(1))])?;
        }
        for l in plot.vlines.iter().filter(|l| l.value.is_finite()) {
            chart.draw_series(DashedLineSeries::new(
                [(l.value, yr.0), (l.value, yr.1)],
                6,
                4,
                RGBColor(214, 39, 40).stroke_width(2),
            ))?;
        }
        let area = chart.plotting_area().strip_coord_spec();
        let mut entries: Vec<LegendEntry> = plot
            .vlines
            .iter()
            .filter(|l| !l.label.is_empty())
            .map(|l| LegendEntry {
                name: l.label.clone(),
                color: RGBColor(214, 39, 40),
                style: LineStyle::Dashed,
                marker: Marker::Line,
            })
            .collect();
        entries.insert(
            0,
            LegendEntry {
                name: format!(
                    "n = {}{}",
                    plot.values.len() - omitted,
                    if omitted > 0 {
                        format!(" ({omitted} non-finite left out)")
                    } else {
                        String::new()
                    }
                ),
                color: fill,
                style: LineStyle::Solid,
                marker: Marker::Dot,
            },
        );
        let norm: Vec<(f64, f64)> = counts
            .iter()
            .enumerate()
            .flat_map(|(k, &c)| {
                let x = (lo + w * (k as f64 + 0.5) - xr.0) / (xr.1 - xr.0);
                let top = c as f64 / yr.1;
                // Sample the bar's column so a tall bar blocks a corner.
                (0..5).map(move |m| (x, top * f64::from(m) / 4.0))
            })
            .collect();
        draw_legend(&area, &entries, &norm)
    })
}

// ---------------------------------------------------------------------------
// Scatter
// ---------------------------------------------------------------------------

/// One named set of points for [`scatter`].
#[derive(Debug, Clone, Default)]
pub struct ScatterSeries {
    /// Legend entry.
    pub name: String,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Palette index; `None` uses the series' position.
    pub color: Option<usize>,
}

/// A scatter plot (e.g. nonlinear against linear margin per run).
#[derive(Debug, Clone, Default)]
pub struct ScatterPlot {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The point sets.
    pub series: Vec<ScatterSeries>,
    /// Draw the diagonal y = x (and use the same range on both axes, so it
    /// is at 45 degrees in data terms).
    pub diagonal: bool,
    /// Image size in px; `None` for 750 x 650 (nearly square).
    pub size: Option<(u32, u32)>,
}

/// Draws a scatter plot with a legend and an optional y = x diagonal.
///
/// # Errors
/// [`ReportError::Plot`] for no series, a series without points, or no
/// finite point at all; I/O errors.
pub fn scatter(path: impl AsRef<Path>, plot: &ScatterPlot) -> Result<(), ReportError> {
    let path = path.as_ref();
    if plot.series.is_empty() {
        return Err(plot_err(path, "scatter plot has no series"));
    }
    if let Some(s) = plot.series.iter().find(|s| s.points.is_empty()) {
        return Err(plot_err(
            path,
            format!("scatter series '{}' has no points", s.name),
        ));
    }
    let pts = || {
        plot.series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let ex = extent(pts().map(|p| p.0), false)
        .ok_or_else(|| plot_err(path, "no finite point in any series"))?;
    let ey = extent(pts().map(|p| p.1), false).unwrap_or(ex);
    let (xr, yr) = if plot.diagonal {
        let u = axis_range((ex.0.min(ey.0), ex.1.max(ey.1)), false, 0.05);
        (u, u)
    } else {
        (axis_range(ex, false, 0.05), axis_range(ey, false, 0.05))
    };
    render_svg(path, plot.size.unwrap_or((750, 650)), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&plot.title, font(TITLE_PX))
            .margin(10)
            .margin_right(25)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        let fx = |v: &f64| tick_label(*v, xr);
        let fy = |v: &f64| tick_label(*v, yr);
        chart
            .configure_mesh()
            .x_desc(&plot.x_label)
            .y_desc(&plot.y_label)
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .max_light_lines(4)
            .bold_line_style(GRID_BOLD)
            .light_line_style(GRID_LIGHT)
            .draw()?;
        let mut entries = Vec::new();
        if plot.diagonal {
            chart.draw_series(DashedLineSeries::new(
                [(xr.0, xr.0), (xr.1, xr.1)],
                6,
                4,
                REF_COLOR.stroke_width(1),
            ))?;
        }
        let mut norm = Vec::new();
        for (i, s) in plot.series.iter().enumerate() {
            let color = palette(s.color.unwrap_or(i));
            let good: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            norm.extend(
                good.iter()
                    .map(|&(x, y)| ((x - xr.0) / (xr.1 - xr.0), (y - yr.0) / (yr.1 - yr.0))),
            );
            chart.draw_series(
                good.iter()
                    .map(|&p| Circle::new(p, 4, color.mix(0.85).filled())),
            )?;
            let dropped = s.points.len() - good.len();
            entries.push(LegendEntry {
                name: if dropped > 0 {
                    format!("{} ({dropped} non-finite left out)", s.name)
                } else {
                    s.name.clone()
                },
                color,
                style: LineStyle::Solid,
                marker: Marker::Dot,
            });
        }
        if plot.diagonal {
            entries.push(LegendEntry {
                name: "y = x".into(),
                color: REF_COLOR,
                style: LineStyle::Dashed,
                marker: Marker::Line,
            });
        }
        let area = chart.plotting_area().strip_coord_spec();
        draw_legend(&area, &entries, &norm)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_phase_stays_in_its_turn_and_breaks_at_each_wrap() {
        // A 63.2 ms dead time from 1 to 1000 rad/s: -3.6 to -3621 deg.
        let w: Vec<f64> = (0..4000).map(|k| 1.0 + 999.0 * k as f64 / 3999.0).collect();
        let ph: Vec<f64> = w.iter().map(|w| -(0.0632 * w).to_degrees()).collect();
        let (x, y) = wrap_phase(&w, &ph, -360.0);
        let finite: Vec<f64> = y.iter().copied().filter(|v| v.is_finite()).collect();
        assert_eq!(finite.len(), w.len());
        assert!(finite.iter().all(|&v| (-360.0..0.0).contains(&v)));
        // Same value modulo 360 as the unwrapped phase.
        let mut k = 0;
        for (xi, yi) in x.iter().zip(&y) {
            if xi.is_finite() {
                let d = (yi - ph[k]) / 360.0;
                assert!((d - d.round()).abs() < 1e-9);
                k += 1;
            }
        }
        // One break per whole turn crossed: -3.6 .. -3621 deg crosses -360 k for k = 1..10.
        assert_eq!(y.iter().filter(|v| v.is_nan()).count(), 10);
    }

    #[test]
    fn clip_inside_and_outside() {
        let r = clip_segment((0.0, 0.0), (2.0, 2.0), (0.0, 1.0), (0.0, 1.0)).unwrap();
        assert_eq!(r, ((0.0, 0.0), (1.0, 1.0)));
        assert!(clip_segment((2.0, 2.0), (3.0, 3.0), (0.0, 1.0), (0.0, 1.0)).is_none());
    }

    #[test]
    fn pieces_break_at_nan() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 1.0, f64::NAN, 1.0, 0.0];
        let p = polyline_pieces(&x, &y, false, (0.0, 4.0), (-1.0, 2.0));
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], vec![(0.0, 0.0), (1.0, 1.0)]);
    }

    #[test]
    fn pieces_clip_out_of_range() {
        // A spike above the range is cut, both sides kept.
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 10.0, 0.0];
        let p = polyline_pieces(&x, &y, false, (0.0, 2.0), (0.0, 1.0));
        assert_eq!(p.len(), 2);
        assert!(p.iter().flatten().all(|&(_, y)| y <= 1.0 + 1e-12));
    }

    #[test]
    fn bins_cover_closed_range() {
        // Values on the edges land in the first and the (closed) last bin.
        let c = bin_counts(&[0.0, 0.5, 1.0, f64::NAN, 0.99], 0.0, 1.0, 2);
        assert_eq!(c, vec![1, 3]);
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(decade_range((0.1, 50.0)), (0.1, 100.0));
    }

    #[test]
    fn degenerate_ranges_widen() {
        assert_eq!(axis_range((2.0, 2.0), false, 0.05), (1.8, 2.2));
        assert_eq!(axis_range((0.0, 0.0), false, 0.05), (-1.0, 1.0));
        assert_eq!(axis_range((10.0, 10.0), true, 0.0), (5.0, 20.0));
    }
}
