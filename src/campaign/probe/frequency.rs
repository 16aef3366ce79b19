//! The loop's frequency response at the plant input from one multisine
//! injection flight, and the crossover and phase margin read off it.
//!
//! # Method
//! With the loop closed, a sum of sines `d(t) = a sum_i sin(w_i t + phi_i)`
//! (Schroeder phases `phi_i = -pi i (i - 1) / n` for a low crest factor) is
//! added at the break, sampled at each autopilot tick and held
//! ([`crate::flight::LoopBreak`]). After `settle_s` the applied command
//! `u_c` and the plant input `u_p` are fitted, on the autopilot-rate record
//! decimated to 25 Hz, by the undamped exponentials `e^{+-j w_i t}`
//! (the injected frequencies, exactly) together with the transient modes,
//! by least squares ([`crate::lti::fit_amplitudes`]). The transient's poles
//! come from the matrix pencil ([`crate::lti::fit_modes`]) on the same
//! window, which finds the injected sines too: the pencil pole nearest
//! each injected frequency is replaced by the exact one. The loop transfer
//! is the ratio of the fitted amplitudes,
//! `L(j w_i) = -U_c(j w_i) / U_p(j w_i)` (Simulink's `frestimate`
//! convention). Fitting the transient instead of waiting for it to die
//! out (the slow closed-loop modes of this loop decay at about 0.5 1/s)
//! is what lets one short flight measure every point; on a linear plant
//! it gives the sampled-data loop's `L(e^{j w T})` to round-off.

use num_complex::Complex64;

use crate::flight::{Injection, Sine, Trace};
use crate::lti::{fit_amplitudes, fit_modes, unwrap_phase_rad, ModeFitOptions};

/// A multisine injection.
#[derive(Debug, Clone, PartialEq)]
pub struct Multisine {
    /// The injected frequencies, rad/s, increasing.
    pub omegas_rad_s: Vec<f64>,
    /// Amplitude of each sine, normalised elevon.
    pub amplitude_norm: f64,
    /// Time left out before the fit, s.
    pub settle_s: f64,
    /// Length of the fitted window, s.
    pub measure_s: f64,
}

impl Multisine {
    /// `points` log-spaced frequencies over `[wc / span, wc span]`, each
    /// sine of amplitude `total_amplitude / points` (so the sum never
    /// exceeds it), the window `cycles` periods of the lowest frequency.
    pub fn around(
        wc_rad_s: f64,
        span: f64,
        points: usize,
        total_amplitude: f64,
        cycles: f64,
    ) -> Self {
        let n = points.max(2);
        let (a, b) = ((wc_rad_s / span).ln(), (wc_rad_s * span).ln());
        let omegas_rad_s: Vec<f64> = (0..n)
            .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
            .collect();
        let lowest = omegas_rad_s[0];
        Self {
            omegas_rad_s,
            amplitude_norm: total_amplitude / n as f64,
            settle_s: 1.5,
            measure_s: cycles * 2.0 * std::f64::consts::PI / lowest,
        }
    }

    /// The flight's duration, s.
    pub fn duration_s(&self) -> f64 {
        self.settle_s + self.measure_s
    }

    /// The injection at the loop break.
    pub fn injection(&self) -> Injection {
        let n = self.omegas_rad_s.len() as f64;
        Injection {
            sines: self
                .omegas_rad_s
                .iter()
                .enumerate()
                .map(|(i, &w)| Sine {
                    amplitude_norm: self.amplitude_norm,
                    omega_rad_s: w,
                    phase_rad: -std::f64::consts::PI * (i * i.saturating_sub(1)) as f64 / n,
                })
                .collect(),
            start_s: 0.0,
            stop_s: None,
        }
    }
}

/// `L(j w_i)` at the injected frequencies from the flight's record (see the
/// module docs); `None` where the fit fails (a failed flight, a
/// degenerate record).
pub fn estimate_loop(trace: &Trace, ms: &Multisine) -> Option<Vec<(f64, Complex64)>> {
    if trace.failure.is_some() {
        return None;
    }
    let step = ((0.04 / trace.ts_s).round() as usize).max(1);
    let i0 = (ms.settle_s / trace.ts_s).round() as usize;
    let idx: Vec<usize> = (i0..trace.len()).step_by(step).collect();
    let uc: Vec<f64> = idx.iter().map(|&i| trace.elevon_cmd_norm[i]).collect();
    let up: Vec<f64> = idx.iter().map(|&i| trace.elevon_plant_norm[i]).collect();
    let dt = step as f64 * trace.ts_s;
    // The matrix pencil on both channels finds the injected sines and the
    // transient together; the pencil's pole nearest each injected
    // frequency (and its conjugate) is replaced by the exact one.
    let opts = ModeFitOptions {
        rel_tol: 1e-12,
        max_order: 70,
        ..ModeFitOptions::default()
    };
    let mut poles: Vec<Complex64> = fit_modes(&[&uc, &up], dt, &opts).ok()?.poles;
    for &w in &ms.omegas_rad_s {
        for target in [Complex64::new(0.0, w), Complex64::new(0.0, -w)] {
            if let Some(k) = (0..poles.len())
                .min_by(|&x, &y| {
                    (poles[x] - target)
                        .norm()
                        .total_cmp(&(poles[y] - target).norm())
                })
                .filter(|&k| (poles[k] - target).norm() < 0.1 * w)
            {
                poles.remove(k);
            }
        }
    }
    for &w in &ms.omegas_rad_s {
        poles.push(Complex64::new(0.0, w));
        poles.push(Complex64::new(0.0, -w));
    }
    let h = fit_amplitudes(&[&uc, &up], dt, &poles).ok()?;
    let base = poles.len() - 2 * ms.omegas_rad_s.len();
    let out: Vec<(f64, Complex64)> = ms
        .omegas_rad_s
        .iter()
        .enumerate()
        .filter_map(|(i, &w)| {
            // Both amplitudes refer to the window's start: their ratio does
            // not depend on it.
            let k = base + 2 * i;
            let (c, p) = (h[0][k], h[1][k]);
            (p.norm() > 0.0).then(|| (w, -c / p))
        })
        .collect();
    (!out.is_empty()).then_some(out)
}

/// The crossover `|L| = 1` of measured frequency-response points,
/// interpolated linearly in log-magnitude against log-frequency, and the
/// phase margin there (phase unwrapped from the first point): `(w_c, PM
/// deg)`. With several crossings between the points, the one of smallest
/// |phase margin|. `None` if `|L|` does not cross 1.
pub fn crossover(points: &[(f64, Complex64)]) -> Option<(f64, f64)> {
    let mut phase: Vec<f64> = points.iter().map(|p| p.1.arg()).collect();
    unwrap_phase_rad(&mut phase);
    let mut best: Option<(f64, f64)> = None;
    for i in 1..points.len() {
        let (w0, l0) = points[i - 1];
        let (w1, l1) = points[i];
        let (m0, m1) = (l0.norm().ln(), l1.norm().ln());
        if !(m0.is_finite() && m1.is_finite()) || (m0 > 0.0) == (m1 > 0.0) {
            continue;
        }
        let f = m0 / (m0 - m1);
        let wc = (w0.ln() + f * (w1.ln() - w0.ln())).exp();
        let ph = phase[i - 1] + f * (phase[i] - phase[i - 1]);
        let pm = (ph.to_degrees() + 180.0).rem_euclid(360.0);
        let pm = if pm >= 180.0 { pm - 360.0 } else { pm };
        if best.is_none_or(|(_, b)| pm.abs() < b.abs()) {
            best = Some((wc, pm));
        }
    }
    best
}

/// The upper phase crossover of measured points (phase through -180 deg
/// with `|L| < 1`), interpolated linearly in phase against log-frequency:
/// the predicted upper gain margin in dB, `-20 log10 |L|` there. `None` if
/// the points hold none.
pub fn upper_gain_margin_db(points: &[(f64, Complex64)]) -> Option<f64> {
    let mut phase: Vec<f64> = points.iter().map(|p| p.1.arg()).collect();
    unwrap_phase_rad(&mut phase);
    let pi = std::f64::consts::PI;
    for i in 1..points.len() {
        // The phase relative to the nearest odd multiple of -180 deg.
        let k = ((phase[i - 1] + pi) / (2.0 * pi)).round();
        let target = -pi + 2.0 * pi * k;
        let (a, b) = (phase[i - 1] - target, phase[i] - target);
        if a * b > 0.0 || a == b {
            continue;
        }
        let f = a / (a - b);
        let m = (points[i - 1].1.norm().ln() * (1.0 - f) + points[i].1.norm().ln() * f).exp();
        if m < 1.0 {
            return Some(-20.0 * m.log10());
        }
    }
    None
}
