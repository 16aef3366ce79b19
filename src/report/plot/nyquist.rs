//! Nyquist plots: loci `L(j omega)` with the critical point ([`nyquist_plot`]).

use super::*;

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
    let series = curve_series(path, "Nyquist", "Nyquist plot", &plot.curves, |c| {
        (&c.name, &c.re, &c.im, c.style, c.color)
    })?;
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
