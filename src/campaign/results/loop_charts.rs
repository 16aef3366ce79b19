//! Charts of one run's loop at the plant input, beside the campaign's
//! statistics: a Nichols chart (the sampled-data loop as flown and the
//! continuous controller's loop on the same linearisation, the region the
//! measured disk margin keeps the loop out of, the measured and predicted
//! margin points) and a Bode diagram with the crossovers marked.
//!
//! The run charted in each scheme x plant group is the one with the
//! smallest measured delay margin (the critical corner of the sweep).

use std::path::Path;

use num_complex::Complex64;

use crate::campaign::evaluator::FlightEvaluator;
use crate::campaign::run::record::RunRecord;
use crate::campaign::spec::CampaignSpec;
use crate::lti::{disk_exclusion_boundary, FreqResponse};
use crate::report::{
    bode_plot, nichols_plot, BodeCurve, BodePlot, LineStyle, NicholsCurve, NicholsPlot,
    NicholsPoint, NicholsRegion, RefLine,
};

/// Something that can chart the loop of one run (the flight evaluator; a
/// test evaluator draws none).
pub trait LoopCharts {
    /// Writes the charts of the run of `record` into `dir`, file names
    /// starting with `prefix`; returns the file names written.
    ///
    /// # Errors
    /// A message naming the run and what failed.
    fn loop_charts(
        &self,
        spec: &CampaignSpec,
        record: &RunRecord,
        dir: &Path,
        prefix: &str,
    ) -> Result<Vec<String>, String>;
}

/// The run to chart in a group: the smallest measured delay margin.
pub fn focus_run<'a>(rows: &[&'a RunRecord]) -> Option<&'a RunRecord> {
    rows.iter()
        .copied()
        .filter(|r| r.nl.dm_s.is_finite() && r.nl.dm_s > 0.0)
        .min_by(|a, b| a.nl.dm_s.total_cmp(&b.nl.dm_s))
}

/// Frequency grid of the charts: 400 points per decade-ish from 0.05 rad/s
/// to just below the autopilot's Nyquist frequency.
fn grid(nyquist_rad_s: f64) -> Vec<f64> {
    let (lo, hi) = (0.05f64, 0.98 * nyquist_rad_s);
    let n = 1200;
    (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect()
}

/// Gain (dB) and phase (deg) of `l` on `w`, the phase unwrapped along the
/// grid and shifted by whole turns so that it lies in (-360, 0] where the
/// gain crosses 0 dB (the Nichols chart's usual branch).
fn gain_phase(h: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
    let mag: Vec<f64> = h.iter().map(|z| 20.0 * z.norm().log10()).collect();
    let mut ph = Vec::with_capacity(h.len());
    let mut prev = f64::NAN;
    for z in h {
        let mut p = z.arg().to_degrees();
        if prev.is_finite() {
            p += 360.0 * ((prev - p) / 360.0).round();
        }
        ph.push(p);
        prev = p;
    }
    let at_crossing = mag
        .windows(2)
        .position(|m| m[0] >= 0.0 && m[1] < 0.0)
        .map_or(ph.first().copied().unwrap_or(0.0), |i| ph[i]);
    let shift = -360.0 * (at_crossing / 360.0).ceil();
    for p in &mut ph {
        *p += shift;
    }
    (mag, ph)
}

impl LoopCharts for FlightEvaluator {
    fn loop_charts(
        &self,
        spec: &CampaignSpec,
        r: &RunRecord,
        dir: &Path,
        prefix: &str,
    ) -> Result<Vec<String>, String> {
        // The row holds its run's parameters (a search's runs are not the
        // spec's sampling plan).
        let p = r.params();
        // The sampled loop's period is the autopilot's: one trim and
        // linearisation gives both loops on the grid up to its Nyquist
        // frequency.
        let w = grid(std::f64::consts::PI * spec.flight.autopilot_rate_hz);
        let (sl, lp) = self
            .loops_of(&p, &w)
            .map_err(|e| format!("run {}: {e}", r.index))?;
        debug_assert!((sl.ts_s() * spec.flight.autopilot_rate_hz - 1.0).abs() < 1e-9);
        let ls: Vec<Complex64> = w.iter().map(|&w| sl.freq_response(w)).collect();
        let (ls_mag, ls_ph) = gain_phase(&ls);
        let (lp_mag, lp_ph) = gain_phase(&lp);
        let what = format!(
            "run {} ({} on {}, {:.2} m/s, delay {:.0} ms)",
            r.index,
            r.scheme.id(),
            r.plant.id(),
            r.speed_m_s,
            1e3 * r.delay_s
        );
        let mut files = Vec::new();

        let mut regions = Vec::new();
        for (alpha, name, color, filled) in [
            (r.nl.disk_alpha, "disk region, measured", 3, true),
            (r.ls.disk_alpha, "disk region, predicted", 7, false),
        ] {
            if !(alpha.is_finite() && alpha > 0.0) {
                continue;
            }
            let b = disk_exclusion_boundary(alpha, self.margins_skew(), 720);
            let (mag, ph) = gain_phase_points(&b);
            regions.push(NicholsRegion {
                name: format!("{name} (alpha {alpha:.3})"),
                phase_deg: ph,
                mag_db: mag,
                color,
                filled,
            });
        }
        // The margins as points: GM at (-180 deg, -GM dB), PM at (-180 +
        // PM, 0 dB). The legend names them on the first point drawn: a
        // margin not found (GM inf: the loop never crosses -180 deg) has
        // no point, and its entry says so instead of vanishing.
        let mut points = Vec::new();
        for (gm, pm, label, color, cross) in [
            (r.nl.gm_up_db, r.nl.pm_deg, "measured", 3, true),
            (r.ls.gm_up_db, r.ls.pm_deg, "predicted", 0, false),
        ] {
            let show = |v: f64, unit: &str, digits: usize| {
                if v.is_finite() {
                    format!("{v:.digits$} {unit}")
                } else if v.is_nan() {
                    "not measured".to_string()
                } else {
                    "none found".to_string()
                }
            };
            let mut name = format!(
                "{label}: GM {}, PM {}",
                show(gm, "dB", 2),
                show(pm, "deg", 1)
            );
            for (phase_deg, mag_db) in [(-180.0, -gm), (-180.0 + pm, 0.0)] {
                if phase_deg.is_finite() && mag_db.is_finite() {
                    points.push(NicholsPoint {
                        name: std::mem::take(&mut name),
                        phase_deg,
                        mag_db,
                        color,
                        cross,
                    });
                }
            }
        }
        let name = format!("{prefix}nichols.svg");
        nichols_plot(
            dir.join(&name),
            &NicholsPlot {
                title: format!("Loop at the plant input, {what}"),
                curves: vec![
                    NicholsCurve {
                        name: "loop as flown, sampled-data (ls)".into(),
                        phase_deg: ls_ph.clone(),
                        mag_db: ls_mag.clone(),
                        style: LineStyle::Solid,
                        color: Some(0),
                    },
                    NicholsCurve {
                        name: "continuous controller (lp)".into(),
                        phase_deg: lp_ph.clone(),
                        mag_db: lp_mag.clone(),
                        style: LineStyle::Dashed,
                        color: Some(1),
                    },
                ],
                regions,
                points,
                phase_range: Some((-360.0, 0.0)),
                mag_range: Some((-30.0, 30.0)),
                size: None,
            },
        )
        .map_err(|e| e.to_string())?;
        files.push(name);

        let mut vlines = Vec::new();
        for (wv, label) in [
            (
                r.ls.wc_rad_s,
                format!("predicted crossover, PM {:.1} deg", r.ls.pm_deg),
            ),
            (
                r.nl.wc_rad_s,
                format!("measured crossover, PM {:.1} deg", r.nl.pm_deg),
            ),
        ] {
            if wv.is_finite() && wv > 0.0 {
                vlines.push(RefLine::new(wv, label));
            }
        }
        if let Some(w180) = phase_crossing(&w, &ls_ph) {
            vlines.push(RefLine::new(
                w180,
                format!(
                    "-180 deg crossing, GM {:.2} dB predicted, {:.2} dB measured",
                    r.ls.gm_up_db, r.nl.gm_up_db
                ),
            ));
        }
        let name = format!("{prefix}bode.svg");
        bode_plot(
            dir.join(&name),
            &BodePlot {
                title: format!("Loop at the plant input, {what}"),
                curves: vec![
                    BodeCurve {
                        name: "sampled-data loop as flown (ls)".into(),
                        omega_rad_s: w.clone(),
                        mag_db: ls_mag,
                        phase_deg: ls_ph,
                        style: LineStyle::Solid,
                        color: Some(0),
                    },
                    BodeCurve {
                        name: "continuous controller (lp)".into(),
                        omega_rad_s: w.clone(),
                        mag_db: lp_mag,
                        phase_deg: lp_ph,
                        style: LineStyle::Dashed,
                        color: Some(1),
                    },
                ],
                vlines,
                omega_range: Some((w[0], w[w.len() - 1])),
                // The phase is unwrapped along the grid (gain_phase): a
                // wrap into one turn would draw it as a sawtooth; the
                // window holds the -180 deg crossings, the delay's phase
                // past them leaves it.
                phase_wrap_deg: None,
                phase_range_deg: Some((-540.0, 0.0)),
                size: None,
            },
        )
        .map_err(|e| e.to_string())?;
        files.push(name);
        Ok(files)
    }
}

/// Gain (dB) and phase (deg, in (-360, 0]) of a closed boundary's points.
fn gain_phase_points(b: &[Complex64]) -> (Vec<f64>, Vec<f64>) {
    let mag = b.iter().map(|z| 20.0 * z.norm().log10()).collect();
    let ph = b
        .iter()
        .map(|z| {
            let p = z.arg().to_degrees();
            if p > 0.0 {
                p - 360.0
            } else {
                p
            }
        })
        .collect();
    (mag, ph)
}

/// The first frequency where the phase crosses -180 deg (mod 360) going
/// down, linearly interpolated.
fn phase_crossing(w: &[f64], ph: &[f64]) -> Option<f64> {
    (1..w.len()).find_map(|i| {
        let k = ((ph[i - 1] + 180.0) / 360.0).floor();
        let line = -180.0 + 360.0 * k;
        (ph[i] < line && ph[i - 1] >= line).then(|| {
            let t = (ph[i - 1] - line) / (ph[i - 1] - ph[i]);
            w[i - 1] + t * (w[i] - w[i - 1])
        })
    })
}
