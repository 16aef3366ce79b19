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
/// The checked [`Series`] of a chart's curves, each given as `(name, x, y,
/// style, colour)` by `xy` (a curve without a colour takes its position):
/// the Nyquist and Nichols charts' loci. `what` names the chart in a
/// curve's error, `chart` in the error for no curves.
fn curve_series<C>(
    path: &Path,
    what: &str,
    chart: &str,
    curves: &[C],
    xy: impl Fn(&C) -> (&str, &[f64], &[f64], LineStyle, Option<usize>),
) -> Result<Vec<Series>, ReportError> {
    if curves.is_empty() {
        return Err(plot_err(path, format!("{chart} has no curves")));
    }
    let mut series = Vec::with_capacity(curves.len());
    for (i, c) in curves.iter().enumerate() {
        let (name, x, y, style, color) = xy(c);
        let s = Series {
            name: name.to_string(),
            x: x.to_vec(),
            y: y.to_vec(),
            style,
            color: Some(color.unwrap_or(i)),
        };
        check_series(path, what, &s)?;
        series.push(s);
    }
    Ok(series)
}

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

mod bode;
mod heatmap;
mod histogram;
mod line;
mod nichols;
mod nyquist;
mod scatter;

pub use bode::{bode_plot, BodeCurve, BodePlot};
pub use heatmap::{heatmap, Heatmap};
pub use histogram::{histogram, Histogram};
pub use line::{line_plot, stacked_time_plot};
pub use nichols::{nichols_plot, NicholsCurve, NicholsPlot, NicholsPoint, NicholsRegion};
pub use nyquist::{nyquist_plot, NyquistCurve, NyquistPlot};
pub use scatter::{scatter, ScatterPlot, ScatterSeries};

#[cfg(test)]
mod tests {
    use super::bode::wrap_phase;
    use super::heatmap::viridis;
    use super::histogram::bin_counts;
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
