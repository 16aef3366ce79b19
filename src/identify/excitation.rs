//! Identification manoeuvres: signals added to the elevon command at the
//! plant input while the autopilot holds the attitude, so that the logged
//! command and pitch rate carry the dynamics over a chosen band.
//!
//! # Signals (amplitude `A`, band `[w_lo, w_hi]`, start `t0`, duration `D`)
//! ```text
//! multisine: w0 = w_lo / 3, period T = 2 pi / w0; harmonics k w0 with k in [3, w_hi / w0],
//!            at most LINES_PER_DECADE per decade, log-spaced; equal powers p = 1/K;
//!            phases phi_i = -2 pi sum_{l<i} (k_i - k_l) p      (Schroeder 1970, low crest factor)
//!            d(t) = A s(t - t0) / max|s|, over whole periods of [t0, t0 + D)
//! chirp:     r = w_hi / w_lo; phi(t) = w_lo D / ln r (r^{t/D} - 1)   (exponential sweep: equal time per octave)
//!            d(t) = A c(t) sin phi(t - t0), c a raised-cosine fade over the first and last 5 % of D
//! doublet:   half width h = 2.33 / sqrt(w_lo w_hi) (|U(w)| = 4 A sin^2(w h / 2) / w peaks at w h = 2.33,
//!            placed at the band's geometric centre); +A over [0, h), -A over [h, 2h), then rest
//!            until 10 h; repeated over [t0, t0 + D)
//! ```
//! The signal is sampled at the autopilot tick and held (the flight's loop
//! break does the same with its injection), so the logged plant input is
//! exactly what the aircraft received.
//!
//! Ref: M. R. Schroeder, "Synthesis of low-peak-factor signals and binary
//! sequences with low autocorrelation", *IEEE Trans. Inf. Theory* 16(1),
//! 85-89, 1970; V. Klein and E. A. Morelli, *Aircraft System
//! Identification: Theory and Practice*, AIAA, 2006, ch. 9 (input design:
//! doublets, frequency sweeps, multisines); E. A. Morelli, "Multiple input
//! design for real-time parameter estimation in the frequency domain",
//! IFAC SYSID 2003.

use std::f64::consts::PI;

use super::IdentifyError;

/// Largest number of multisine lines per decade of the band.
pub const LINES_PER_DECADE: f64 = 20.0;
/// The multisine's fundamental as a fraction of the band's lower edge.
pub const MULTISINE_BASE_PER_BAND_LOW: f64 = 1.0 / 3.0;
/// The chirp's fade-in and fade-out, fraction of its duration.
pub const CHIRP_FADE_FRACTION: f64 = 0.05;
/// `w h` at the peak of a doublet's spectrum (`tan(x) = 2 x`, `x = w h / 2`).
pub const DOUBLET_PEAK_WH: f64 = 2.331;
/// A doublet's repetition period in half widths (2 on, 8 at rest).
pub const DOUBLET_PERIOD_HALF_WIDTHS: f64 = 10.0;
/// Longest excitation, s.
pub const MAX_EXCITATION_S: f64 = 3600.0;

/// The kind of manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExcitationKind {
    /// Schroeder-phased multisine on log-spaced harmonics.
    Multisine,
    /// Exponential frequency sweep.
    Chirp,
    /// A train of doublets.
    Doublet,
}

impl ExcitationKind {
    /// All kinds.
    pub const ALL: [ExcitationKind; 3] = [
        ExcitationKind::Multisine,
        ExcitationKind::Chirp,
        ExcitationKind::Doublet,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ExcitationKind::Multisine => "multisine",
            ExcitationKind::Chirp => "chirp",
            ExcitationKind::Doublet => "doublet",
        }
    }
}

impl std::fmt::Display for ExcitationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ExcitationKind {
    type Err = IdentifyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ExcitationKind::ALL
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                IdentifyError::invalid(
                    "excitation",
                    format!("unknown kind {s:?} (expected multisine, chirp or doublet)"),
                )
            })
    }
}

/// An identification manoeuvre at the plant input (normalised elevon).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Excitation {
    /// The signal's kind.
    pub kind: ExcitationKind,
    /// Peak amplitude, normalised elevon units.
    pub amplitude_norm: f64,
    /// The band to excite, rad/s.
    pub band_rad_s: [f64; 2],
    /// Start time, s.
    pub start_s: f64,
    /// Duration, s (a multisine runs whole periods inside it).
    pub duration_s: f64,
}

impl Excitation {
    /// The default duration for a band: six periods of its lower edge
    /// (two multisine periods).
    pub fn default_duration_s(band_rad_s: [f64; 2]) -> f64 {
        6.0 * 2.0 * PI / band_rad_s[0]
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`IdentifyError::Invalid`] naming the field: a non-finite or
    /// non-positive amplitude, a band that is not `0 < lo < hi`, a negative
    /// start, a duration outside `(0, MAX_EXCITATION_S]` or shorter than
    /// one multisine period.
    pub fn validate(&self) -> Result<(), IdentifyError> {
        let bad = |what: &str, reason: String| Err(IdentifyError::invalid(what, reason));
        if !(self.amplitude_norm.is_finite() && self.amplitude_norm > 0.0) {
            return bad(
                "excitation.amplitude_norm",
                format!("{} must be finite and > 0", self.amplitude_norm),
            );
        }
        let [lo, hi] = self.band_rad_s;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return bad(
                "excitation.band_rad_s",
                format!("[{lo}, {hi}] must be finite with 0 < low < high"),
            );
        }
        if !(self.start_s.is_finite() && self.start_s >= 0.0) {
            return bad(
                "excitation.start_s",
                format!("{} must be finite and >= 0", self.start_s),
            );
        }
        if !(self.duration_s.is_finite()
            && self.duration_s > 0.0
            && self.duration_s <= MAX_EXCITATION_S)
        {
            return bad(
                "excitation.duration_s",
                format!("{} must be in (0, {MAX_EXCITATION_S}]", self.duration_s),
            );
        }
        if self.kind == ExcitationKind::Multisine {
            let period = multisine_period_s(lo);
            if self.duration_s < period * (1.0 - 1e-9) {
                return bad(
                    "excitation.duration_s",
                    format!(
                        "{} s is shorter than one multisine period, {period:.3} s (3 periods of \
                         the band's lower edge {lo} rad/s)",
                        self.duration_s
                    ),
                );
            }
        }
        Ok(())
    }

    /// The signal, resolved once (allocation here, none in
    /// [`ExcitationSignal::value`]).
    ///
    /// # Errors
    /// As [`Self::validate`].
    pub fn signal(&self) -> Result<ExcitationSignal, IdentifyError> {
        self.validate()?;
        let [lo, hi] = self.band_rad_s;
        let (shape, stop_s) = match self.kind {
            ExcitationKind::Multisine => {
                let period = multisine_period_s(lo);
                let periods = ((self.duration_s / period) * (1.0 + 1e-9)).floor();
                let lines = multisine_lines(lo, hi);
                let mut peak = 0.0_f64;
                // The peak over one period, sampled 20 times per shortest cycle.
                let w_max = lines.iter().fold(0.0_f64, |m, l| m.max(l.0));
                let n = ((period * w_max / (2.0 * PI)) * 20.0).ceil() as usize;
                for i in 0..n {
                    let t = period * i as f64 / n as f64;
                    peak = peak.max(sum_of_lines(&lines, t).abs());
                }
                (
                    Shape::Multisine {
                        lines,
                        scale: self.amplitude_norm / peak,
                    },
                    self.start_s + periods * period,
                )
            }
            ExcitationKind::Chirp => (
                Shape::Chirp {
                    w_lo: lo,
                    log_ratio: (hi / lo).ln(),
                    duration_s: self.duration_s,
                },
                self.start_s + self.duration_s,
            ),
            ExcitationKind::Doublet => (
                Shape::Doublet {
                    half_s: DOUBLET_PEAK_WH / (lo * hi).sqrt(),
                },
                self.start_s + self.duration_s,
            ),
        };
        Ok(ExcitationSignal {
            start_s: self.start_s,
            stop_s,
            amplitude_norm: self.amplitude_norm,
            shape,
        })
    }
}

/// The multisine's period for a band's lower edge, s.
pub fn multisine_period_s(band_low_rad_s: f64) -> f64 {
    2.0 * PI / (band_low_rad_s * MULTISINE_BASE_PER_BAND_LOW)
}

/// `(omega_rad_s, phase_rad)` of the multisine's lines (module docs).
fn multisine_lines(lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let w0 = lo * MULTISINE_BASE_PER_BAND_LOW;
    let k_lo = 3.0_f64;
    let k_hi = (hi / w0 * (1.0 + 1e-9)).floor().max(k_lo + 1.0);
    let decades = (k_hi / k_lo).log10();
    let n = ((LINES_PER_DECADE * decades).ceil() as usize + 1).max(2);
    let mut ks: Vec<f64> = (0..n)
        .map(|i| (k_lo * (k_hi / k_lo).powf(i as f64 / (n - 1) as f64)).round())
        .collect();
    ks.dedup();
    let p = 1.0 / ks.len() as f64;
    let schroeder: Vec<f64> = (0..ks.len())
        .map(|i| {
            let phi: f64 = (0..i).map(|l| (ks[i] - ks[l]) * p).sum::<f64>() * -2.0 * PI;
            phi.rem_euclid(2.0 * PI)
        })
        .collect();
    let phases = lower_crest(&ks, schroeder);
    ks.iter()
        .zip(phases)
        .map(|(k, phi)| (k * w0, phi))
        .collect()
}

/// Iterations of the crest-factor reduction.
const CREST_ITERATIONS: usize = 60;

/// Phases of equal-amplitude lines at harmonics `ks` with a lower peak:
/// from Schroeder's, the time-frequency swapping of Van der Ouderaa et al.
/// (clip one period at 90 % of its peak, keep the lines' phases of the
/// clipped signal, repeat; the lowest peak found is kept). Schroeder's
/// formula is for consecutive harmonics; on log-spaced ones it leaves
/// peaks this removes.
///
/// Ref: E. Van der Ouderaa, J. Schoukens and J. Renneboog, "Peak factor
/// minimization using a time-frequency domain swapping algorithm", *IEEE
/// Trans. Instrum. Meas.* 37(1), 145-147, 1988.
fn lower_crest(ks: &[f64], mut phases: Vec<f64>) -> Vec<f64> {
    let k_max = ks.iter().fold(1.0_f64, |m, k| m.max(*k));
    let m = (16.0 * k_max).ceil() as usize;
    let theta = |k: f64, j: usize| 2.0 * PI * k * j as f64 / m as f64;
    let synth = |ph: &[f64]| -> Vec<f64> {
        (0..m)
            .map(|j| {
                ks.iter()
                    .zip(ph)
                    .map(|(k, p)| (theta(*k, j) + p).sin())
                    .sum()
            })
            .collect()
    };
    let peak_of = |x: &[f64]| x.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let mut best = (peak_of(&synth(&phases)), phases.clone());
    for _ in 0..CREST_ITERATIONS {
        let x = synth(&phases);
        let peak = peak_of(&x);
        if peak < best.0 {
            best = (peak, phases.clone());
        }
        let level = 0.9 * peak;
        let clipped: Vec<f64> = x.iter().map(|v| v.clamp(-level, level)).collect();
        // The clipped signal's phase at each line: sin(theta + phi) has its
        // DFT coefficient at angle phi - pi/2.
        phases = ks
            .iter()
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, v) in clipped.iter().enumerate() {
                    let a = theta(*k, j);
                    re += v * a.cos();
                    im -= v * a.sin();
                }
                (im.atan2(re) + 0.5 * PI).rem_euclid(2.0 * PI)
            })
            .collect();
    }
    best.1
}

fn sum_of_lines(lines: &[(f64, f64)], tau_s: f64) -> f64 {
    lines.iter().map(|(w, phi)| (w * tau_s + phi).sin()).sum()
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Multisine {
        lines: Vec<(f64, f64)>,
        scale: f64,
    },
    Chirp {
        w_lo: f64,
        log_ratio: f64,
        duration_s: f64,
    },
    Doublet {
        half_s: f64,
    },
}

/// An [`Excitation`] resolved for evaluation in a flight loop.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationSignal {
    start_s: f64,
    stop_s: f64,
    amplitude_norm: f64,
    shape: Shape,
}

impl ExcitationSignal {
    /// When the signal ends, s (a multisine: after its last whole period).
    pub fn stop_s(&self) -> f64 {
        self.stop_s
    }

    /// The lines of a multisine, `(omega_rad_s, phase_rad)` (empty for the
    /// other kinds).
    pub fn lines(&self) -> &[(f64, f64)] {
        match &self.shape {
            Shape::Multisine { lines, .. } => lines,
            _ => &[],
        }
    }

    /// The signal at `t_s` (zero outside `[start, stop)`), normalised elevon.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        if t_s < self.start_s || t_s >= self.stop_s {
            return 0.0;
        }
        let tau = t_s - self.start_s;
        let a = self.amplitude_norm;
        match &self.shape {
            Shape::Multisine { lines, scale } => scale * sum_of_lines(lines, tau),
            Shape::Chirp {
                w_lo,
                log_ratio,
                duration_s,
            } => {
                let phase =
                    w_lo * duration_s / log_ratio * ((log_ratio * tau / duration_s).exp() - 1.0);
                let fade = CHIRP_FADE_FRACTION * duration_s;
                let edge = tau.min(duration_s - tau);
                let c = if edge >= fade {
                    1.0
                } else {
                    0.5 * (1.0 - (PI * edge / fade).cos())
                };
                a * c * phase.sin()
            }
            Shape::Doublet { half_s } => {
                let r = tau.rem_euclid(DOUBLET_PERIOD_HALF_WIDTHS * half_s);
                if r < *half_s {
                    a
                } else if r < 2.0 * half_s {
                    -a
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exc(kind: ExcitationKind) -> Excitation {
        Excitation {
            kind,
            amplitude_norm: 0.1,
            band_rad_s: [2.0, 40.0],
            start_s: 1.0,
            duration_s: 20.0,
        }
    }

    #[test]
    fn the_multisine_is_periodic_flat_and_peaks_at_its_amplitude() {
        let s = exc(ExcitationKind::Multisine).signal().unwrap();
        let period = multisine_period_s(2.0);
        // Two whole periods fit in 20 s (9.42 s each).
        assert!((s.stop_s() - (1.0 + 2.0 * period)).abs() < 1e-9);
        let lines = s.lines();
        assert!(lines.first().unwrap().0 >= 2.0 - 1e-12);
        assert!(lines.last().unwrap().0 <= 40.0 + 1e-12);
        // Log-spaced: at most 20 per decade (plus the end point).
        assert!(lines.len() as f64 <= LINES_PER_DECADE * (40.0_f64 / 2.0).log10() + 2.0);
        let mut peak = 0.0_f64;
        for i in 0..20000 {
            let t = 1.0 + period * i as f64 / 20000.0;
            let v = s.value(t);
            peak = peak.max(v.abs());
            assert!((v - s.value(t + period)).abs() < 1e-9, "periodic");
        }
        assert!((peak - 0.1).abs() < 2e-4, "{peak}");
        assert_eq!(s.value(0.99), 0.0);
        assert_eq!(s.value(s.stop_s()), 0.0);
        // Schroeder phases give a crest factor (peak / rms) well below the
        // sqrt(2 K) of aligned phases.
        let crest = rms_scale(&s) / (0.5 * lines.len() as f64).sqrt();
        assert!(crest < 2.2, "crest factor {crest}");
    }

    fn rms_scale(s: &ExcitationSignal) -> f64 {
        // Peak of the unscaled sum over one period.
        let lines = s.lines();
        let period = multisine_period_s(2.0);
        (0..20000)
            .map(|i| sum_of_lines(lines, period * i as f64 / 20000.0).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_chirp_sweeps_the_band_and_fades() {
        let s = exc(ExcitationKind::Chirp).signal().unwrap();
        assert_eq!(s.value(1.0), 0.0);
        // The instantaneous frequency w_lo r^{t/D}: 2 rad/s at the start,
        // 40 at the end; counted from zero crossings over the first and last 2 s.
        // Zero crossings over a window: (phi(b) - phi(a)) / pi of the
        // exponential sweep phi(tau) = w_lo D / ln r (r^{tau/D} - 1), to one.
        let crossings = |a: f64, b: f64| {
            let n = 200_000;
            let mut c = 0;
            let mut prev = s.value(1.0 + a);
            for i in 1..=n {
                let v = s.value(1.0 + a + (b - a) * i as f64 / n as f64);
                if v * prev < 0.0 {
                    c += 1;
                }
                prev = v;
            }
            c as f64
        };
        let phi = |tau: f64| 2.0 * 20.0 / 20.0_f64.ln() * (20.0_f64.powf(tau / 20.0) - 1.0);
        for (a, b) in [(2.0, 8.0), (14.0, 18.0)] {
            let want = (phi(b) - phi(a)) / PI;
            let got = crossings(a, b);
            assert!(
                (got - want).abs() <= 1.0,
                "[{a}, {b}]: {got} crossings, want {want}"
            );
        }
        let peak = (0..20000)
            .map(|i| s.value(1.0 + 20.0 * i as f64 / 20000.0).abs())
            .fold(0.0, f64::max);
        assert!(peak <= 0.1 + 1e-12 && peak > 0.099);
    }

    #[test]
    fn the_doublet_peaks_at_the_band_centre() {
        let s = exc(ExcitationKind::Doublet).signal().unwrap();
        let h = DOUBLET_PEAK_WH / 80.0_f64.sqrt();
        assert_eq!(s.value(1.0 + 0.5 * h), 0.1);
        assert_eq!(s.value(1.0 + 1.5 * h), -0.1);
        assert_eq!(s.value(1.0 + 3.0 * h), 0.0);
        assert_eq!(s.value(1.0 + 10.5 * h), 0.1);
        // |4 sin^2(w h / 2) / w| is largest at w h = 2.331.
        let f = |w: f64| 4.0 * (w * h / 2.0).sin().powi(2) / w;
        let w_peak = DOUBLET_PEAK_WH / h;
        assert!(f(w_peak) > f(w_peak * 1.01) && f(w_peak) > f(w_peak * 0.99));
    }

    #[test]
    fn bad_excitations_are_refused_naming_the_field() {
        let mut e = exc(ExcitationKind::Multisine);
        e.duration_s = 5.0;
        let m = e.validate().unwrap_err().to_string();
        assert!(
            m.contains("excitation.duration_s") && m.contains("period"),
            "{m}"
        );
        let mut e = exc(ExcitationKind::Chirp);
        e.band_rad_s = [5.0, 1.0];
        assert!(e.validate().unwrap_err().to_string().contains("band_rad_s"));
        e.band_rad_s = [1.0, 5.0];
        e.amplitude_norm = f64::NAN;
        assert!(e
            .validate()
            .unwrap_err()
            .to_string()
            .contains("amplitude_norm"));
        assert!("sweep".parse::<ExcitationKind>().is_err());
        assert_eq!(
            "chirp".parse::<ExcitationKind>().unwrap(),
            ExcitationKind::Chirp
        );
    }
}
