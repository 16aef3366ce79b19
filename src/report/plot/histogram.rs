//! Histograms of a sample ([`histogram`]).

use super::*;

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
pub(super) fn bin_counts(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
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
