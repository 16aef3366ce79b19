//! Nichols charts: open-loop gain against phase, with regions and marked points ([`nichols_plot`]).

use super::*;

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
    let series = curve_series(path, "Nichols", "Nichols chart", &plot.curves, |c| {
        (&c.name, &c.phase_deg, &c.mag_db, c.style, c.color)
    })?;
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
