//! Heat maps over a grid, coloured by value with the value written in each cell ([`heatmap`]).

use super::*;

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
pub(super) fn viridis(t: f64) -> RGBColor {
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
