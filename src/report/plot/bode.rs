//! Bode diagrams: magnitude and phase against frequency, the phase kept in one turn ([`bode_plot`]).

use super::*;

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
pub(super) fn wrap_phase(omega: &[f64], phase: &[f64], lo: f64) -> (Vec<f64>, Vec<f64>) {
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
