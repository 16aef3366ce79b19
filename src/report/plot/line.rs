//! Line plots: one panel of series ([`line_plot`]) and panels sharing the time axis ([`stacked_time_plot`]).

use super::*;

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
