//! Scatter plots of named point sets ([`scatter`]).

use super::*;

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
