//! The logged signals an identification reads: time, elevon command,
//! pitch rate (and, where logged, airspeed, altitude, pitch angle), checked
//! and put on a uniform sample grid; the segment that holds the
//! excitation.
//!
//! # Rules
//! ```text
//! checks:    every value finite; time strictly increasing (else the row is named)
//! grid:      Ts = median(diff t); uniform when every |dt - Ts| <= 1 % Ts, else resampled onto
//!            t0 + k Ts: the command by its last value (it is held between samples), the other
//!            signals linearly
//! segment:   --t0/--t1 when given; else detected: the 1 s moving RMS of the command about its
//!            1 s moving mean, the span where it exceeds 20 % of its largest value, widened by
//!            1 s on each side (inside the log)
//! ```

use super::IdentifyError;

/// Fraction of the median step by which a step may differ and the grid
/// still count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 0.01;
/// Window of the detector's moving RMS, s.
pub const DETECT_WINDOW_S: f64 = 1.0;
/// The detector's threshold, fraction of the largest moving RMS.
pub const DETECT_THRESHOLD: f64 = 0.2;
/// The detected segment's margin on each side, s.
pub const DETECT_MARGIN_S: f64 = 1.0;
/// Fewest samples a segment may have.
pub const MIN_SAMPLES: usize = 200;

/// The names of the logged signals (columns of a CSV, `topic.field` of a
/// ULog), for messages and for the vehicle file's comments.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize)]
pub struct SignalNames {
    /// Time, s.
    pub time: String,
    /// Elevon command (normalised, positive giving positive pitch rate).
    pub input: String,
    /// Pitch rate, rad/s.
    pub output: String,
    /// True airspeed, m/s.
    pub airspeed: Option<String>,
    /// Altitude, m.
    pub altitude: Option<String>,
    /// Pitch angle, rad.
    pub pitch: Option<String>,
}

/// A flight log's signals as read (any sampling), checked.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLog {
    /// The file (for messages).
    pub origin: String,
    /// The signals' names.
    pub names: SignalNames,
    /// Time, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Elevon command.
    pub input: Vec<f64>,
    /// Pitch rate, rad/s.
    pub output: Vec<f64>,
    /// True airspeed, m/s.
    pub airspeed_m_s: Option<Vec<f64>>,
    /// Altitude, m.
    pub altitude_m: Option<Vec<f64>>,
    /// Pitch angle, rad.
    pub pitch_rad: Option<Vec<f64>>,
}

/// The signals on a uniform grid `t_k = t0 + k Ts`.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformLog {
    /// Time of the first sample, s.
    pub t0_s: f64,
    /// Sample period, s.
    pub ts_s: f64,
    /// Whether the log had to be resampled.
    pub resampled: bool,
    /// Elevon command.
    pub input: Vec<f64>,
    /// Pitch rate, rad/s.
    pub output: Vec<f64>,
    /// True airspeed, m/s.
    pub airspeed_m_s: Option<Vec<f64>>,
    /// Altitude, m.
    pub altitude_m: Option<Vec<f64>>,
    /// Pitch angle, rad.
    pub pitch_rad: Option<Vec<f64>>,
}

impl FlightLog {
    /// Checks the signals: equal lengths, finite values, time strictly
    /// increasing.
    ///
    /// # Errors
    /// [`IdentifyError::NonFinite`] and [`IdentifyError::NonMonotoneTime`]
    /// naming the column and row; [`IdentifyError::Invalid`] for lengths
    /// that differ or fewer than [`MIN_SAMPLES`] rows.
    pub fn check(&self) -> Result<(), IdentifyError> {
        let n = self.time_s.len();
        let mut columns: Vec<(&str, &[f64])> = vec![
            (&self.names.time, &self.time_s),
            (&self.names.input, &self.input),
            (&self.names.output, &self.output),
        ];
        for (name, v) in [
            (&self.names.airspeed, &self.airspeed_m_s),
            (&self.names.altitude, &self.altitude_m),
            (&self.names.pitch, &self.pitch_rad),
        ] {
            if let Some(v) = v {
                columns.push((name.as_deref().unwrap_or("?"), v));
            }
        }
        for (name, v) in &columns {
            if v.len() != n {
                return Err(IdentifyError::Read {
                    origin: self.origin.clone(),
                    reason: format!("column {name:?} has {} values, the time {n}", v.len()),
                });
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(IdentifyError::NonFinite {
                    origin: self.origin.clone(),
                    column: name.to_string(),
                    row: i + 1,
                    value: v[i].to_string(),
                });
            }
        }
        if n < MIN_SAMPLES {
            return Err(IdentifyError::invalid(
                format!("{}: length", self.origin),
                format!("{n} samples; an identification needs at least {MIN_SAMPLES}"),
            ));
        }
        if let Some(i) = self.time_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(IdentifyError::NonMonotoneTime {
                origin: self.origin.clone(),
                column: self.names.time.clone(),
                row: i + 2,
                prev_s: self.time_s[i],
                next_s: self.time_s[i + 1],
            });
        }
        Ok(())
    }

    /// The signals on a uniform grid (module docs).
    ///
    /// # Errors
    /// As [`Self::check`].
    pub fn uniform(&self) -> Result<UniformLog, IdentifyError> {
        self.check()?;
        let t = &self.time_s;
        let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        dt.sort_by(f64::total_cmp);
        let ts = dt[dt.len() / 2];
        let uniform = dt.iter().all(|d| (d - ts).abs() <= UNIFORM_TOLERANCE * ts);
        if uniform {
            // Times within 1 % of the grid: the samples are taken as they are.
            return Ok(UniformLog {
                t0_s: t[0],
                ts_s: (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64,
                resampled: false,
                input: self.input.clone(),
                output: self.output.clone(),
                airspeed_m_s: self.airspeed_m_s.clone(),
                altitude_m: self.altitude_m.clone(),
                pitch_rad: self.pitch_rad.clone(),
            });
        }
        let n = ((t[t.len() - 1] - t[0]) / ts).floor() as usize + 1;
        let grid: Vec<f64> = (0..n).map(|k| t[0] + k as f64 * ts).collect();
        Ok(UniformLog {
            t0_s: t[0],
            ts_s: ts,
            resampled: true,
            input: resample(t, &self.input, &grid, Interpolation::Hold),
            output: resample(t, &self.output, &grid, Interpolation::Linear),
            airspeed_m_s: self
                .airspeed_m_s
                .as_ref()
                .map(|v| resample(t, v, &grid, Interpolation::Linear)),
            altitude_m: self
                .altitude_m
                .as_ref()
                .map(|v| resample(t, v, &grid, Interpolation::Linear)),
            pitch_rad: self
                .pitch_rad
                .as_ref()
                .map(|v| resample(t, v, &grid, Interpolation::Linear)),
        })
    }
}

/// How a signal is read between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// The last value (a held command).
    Hold,
    /// Linear between neighbours.
    Linear,
}

/// `v(t)` read at the increasing times `grid` (inside `[t[0], t[last]]`).
pub fn resample(t: &[f64], v: &[f64], grid: &[f64], how: Interpolation) -> Vec<f64> {
    let mut out = Vec::with_capacity(grid.len());
    let mut j = 0;
    for &g in grid {
        while j + 1 < t.len() && t[j + 1] <= g {
            j += 1;
        }
        let x = if j + 1 >= t.len() || how == Interpolation::Hold {
            v[j]
        } else {
            let f = ((g - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
            v[j] + f * (v[j + 1] - v[j])
        };
        out.push(x);
    }
    out
}

/// A span of the log, sample indices `[first, end)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Segment {
    /// First sample.
    pub first: usize,
    /// One past the last sample.
    pub end: usize,
    /// Its start, s (log time).
    pub t0_s: f64,
    /// Its end, s (log time).
    pub t1_s: f64,
    /// Whether it was detected from the excitation (else given).
    pub detected: bool,
}

impl UniformLog {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.input.len()
    }

    /// Whether the log is empty.
    pub fn is_empty(&self) -> bool {
        self.input.is_empty()
    }

    /// Time of sample `k`, s.
    pub fn time_s(&self, k: usize) -> f64 {
        self.t0_s + k as f64 * self.ts_s
    }

    /// The segment `[t0, t1]` (log time, s), or the detected one when
    /// `None` (module docs).
    ///
    /// # Errors
    /// [`IdentifyError::Invalid`] for a range outside the log or holding
    /// fewer than [`MIN_SAMPLES`] samples; [`IdentifyError::NoExcitation`]
    /// when the command never moves (nothing to detect).
    pub fn segment(&self, range_s: Option<(f64, f64)>) -> Result<Segment, IdentifyError> {
        let n = self.len();
        let t_end = self.time_s(n - 1);
        let (first, end, detected) = match range_s {
            Some((a, b)) => {
                if !(a.is_finite() && b.is_finite() && b > a) {
                    return Err(IdentifyError::invalid(
                        "--t0/--t1",
                        format!("[{a}, {b}] s must be finite with t0 < t1"),
                    ));
                }
                if b < self.t0_s || a > t_end {
                    return Err(IdentifyError::invalid(
                        "--t0/--t1",
                        format!(
                            "[{a}, {b}] s is outside the log's [{}, {t_end}] s",
                            self.t0_s
                        ),
                    ));
                }
                let first = ((a - self.t0_s) / self.ts_s).ceil().max(0.0) as usize;
                let end = (((b - self.t0_s) / self.ts_s).floor() as usize + 1).min(n);
                (first, end, false)
            }
            None => {
                let (first, end) = detect_excitation(&self.input, self.ts_s)?;
                (first, end, true)
            }
        };
        if end <= first || end - first < MIN_SAMPLES {
            return Err(IdentifyError::invalid(
                "segment",
                format!(
                    "{} samples in [{}, {}] s; an identification needs at least {MIN_SAMPLES}",
                    end.saturating_sub(first),
                    self.time_s(first.min(n - 1)),
                    self.time_s(end.saturating_sub(1).min(n - 1))
                ),
            ));
        }
        Ok(Segment {
            first,
            end,
            t0_s: self.time_s(first),
            t1_s: self.time_s(end - 1),
            detected,
        })
    }
}

/// The detected excitation span `[first, end)` of a command (module docs).
fn detect_excitation(u: &[f64], ts_s: f64) -> Result<(usize, usize), IdentifyError> {
    let n = u.len();
    let w = ((DETECT_WINDOW_S / ts_s).round() as usize).clamp(2, n);
    // Running sums of u and u^2 over a centred window.
    let mut s1 = vec![0.0; n + 1];
    let mut s2 = vec![0.0; n + 1];
    let u_mean = u.iter().sum::<f64>() / n as f64;
    for (i, x) in u.iter().enumerate() {
        let x = x - u_mean;
        s1[i + 1] = s1[i] + x;
        s2[i + 1] = s2[i] + x * x;
    }
    let rms: Vec<f64> = (0..n)
        .map(|k| {
            let a = k.saturating_sub(w / 2);
            let b = (a + w).min(n);
            let m = (b - a) as f64;
            let mean = (s1[b] - s1[a]) / m;
            ((s2[b] - s2[a]) / m - mean * mean).max(0.0).sqrt()
        })
        .collect();
    let peak = rms.iter().fold(0.0_f64, |m, v| m.max(*v));
    let scale = u.iter().fold(0.0_f64, |m, v| m.max((v - u_mean).abs()));
    if peak.is_nan() || peak <= 1e-12 * scale.max(1e-300) {
        return Err(IdentifyError::NoExcitation(
            "the command does not move over the log (its moving RMS is zero)".into(),
        ));
    }
    let on = |k: &usize| rms[*k] >= DETECT_THRESHOLD * peak;
    let first = (0..n).find(on).unwrap_or(0);
    let last = (0..n).rev().find(on).unwrap_or(n - 1);
    let margin = (DETECT_MARGIN_S / ts_s).round() as usize;
    Ok((first.saturating_sub(margin), (last + 1 + margin).min(n)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(t: Vec<f64>) -> FlightLog {
        let n = t.len();
        FlightLog {
            origin: "test.csv".into(),
            names: SignalNames {
                time: "t".into(),
                input: "u".into(),
                output: "q".into(),
                ..SignalNames::default()
            },
            input: (0..n).map(|k| (k as f64 * 0.1).sin()).collect(),
            output: vec![0.0; n],
            time_s: t,
            airspeed_m_s: None,
            altitude_m: None,
            pitch_rad: None,
        }
    }

    #[test]
    fn a_non_monotone_time_is_refused_naming_the_row() {
        let mut t: Vec<f64> = (0..300).map(|k| k as f64 * 0.01).collect();
        t[150] = t[149];
        let e = log(t).check().unwrap_err().to_string();
        assert!(
            e.contains("test.csv") && e.contains("\"t\"") && e.contains("row 151"),
            "{e}"
        );
    }

    #[test]
    fn a_jittered_grid_is_resampled_holding_the_command() {
        let t: Vec<f64> = (0..400)
            .map(|k| k as f64 * 0.01 + if k % 2 == 1 { 0.003 } else { 0.0 })
            .collect();
        let l = log(t.clone());
        let u = l.uniform().unwrap();
        assert!(u.resampled);
        // The command at a grid time is the last logged value before it.
        let k = 101;
        let g = u.t0_s + k as f64 * u.ts_s;
        let j = t.iter().rposition(|x| *x <= g).unwrap();
        assert_eq!(u.input[k], l.input[j]);
        let even = log((0..400).map(|k| k as f64 * 0.01).collect());
        assert!(!even.uniform().unwrap().resampled);
    }

    #[test]
    fn the_segment_is_detected_around_the_excitation() {
        let ts = 0.01;
        let n = 6000;
        let mut l = log((0..n).map(|k| k as f64 * ts).collect());
        // Quiet, then a 20 s sine from 20 s, then quiet.
        l.input = (0..n)
            .map(|k| {
                let t = k as f64 * ts;
                if (20.0..40.0).contains(&t) {
                    (5.0 * t).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let u = l.uniform().unwrap();
        let s = u.segment(None).unwrap();
        assert!(s.detected);
        assert!(
            (s.t0_s - 19.0).abs() < 0.6 && (s.t1_s - 41.0).abs() < 0.6,
            "{s:?}"
        );
        let given = u.segment(Some((10.0, 30.0))).unwrap();
        assert_eq!((given.first, given.end), (1000, 3001));
        assert!(u.segment(Some((100.0, 200.0))).is_err());
        let mut flat = l.clone();
        flat.input = vec![0.3; n];
        let e = flat.uniform().unwrap().segment(None).unwrap_err();
        assert!(matches!(e, IdentifyError::NoExcitation(_)), "{e}");
    }
}
