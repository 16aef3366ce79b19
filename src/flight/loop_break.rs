//! The loop-break point at the plant input, for robustness measurements.
//!
//! Between the autopilot's applied command `u_c` and the plant input `u_p`:
//!
//! ```text
//! u_p(t) = k * (F u_c)(t - tau_x) + d(t_k)
//! ```
//!
//! with a gain multiplier `k` (gain margins by bisection on `k`), an extra
//! delay `tau_x` (delay margin by bisection on `tau_x`), an optional linear
//! perturbation `F(z)` on the command sequence at the autopilot tick (a
//! disk-margin worst case, [`crate::lti::disk_perturbation`] mapped by
//! Tustin with pre-warping at its critical frequency; none is `F = 1`): the
//! sampled loop's disk margin is defined for perturbations of that
//! sequence, so a discrete `F` on the unit circle's disk is the
//! perturbation whose boundary it predicts exactly) and an additive
//! injection `d` (a sum of sines for frequency-response estimation of the
//! loop transfer at the break, as Simulink's `frestimate` does: with the loop
//! closed, `L(jw) = -U_c(jw) / U_p(jw)` at each injected frequency), sampled
//! at the autopilot tick `t_k` and held over it, so that the autopilot-rate
//! record holds exactly what the plant received and the loop it measures is
//! the sampled-data loop of [`crate::lti::SampledLoop`]. Both sides
//! of the break are recorded in the [`super::Trace`] (`elevon_cmd_norm` is
//! `u_c`, `elevon_plant_norm` is `u_p`).

use super::delay::DelayLine;
use super::FlightError;
use crate::lti::{DifferenceEquation, DiscreteTransferFunction};

/// One sine of an injection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitude, normalised elevon units.
    pub amplitude_norm: f64,
    /// Angular frequency, rad/s.
    pub omega_rad_s: f64,
    /// Phase at the injection start, rad.
    pub phase_rad: f64,
}

/// The additive signal `d(t)` at the break.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Injection {
    /// The sines summed (empty: no injection).
    pub sines: Vec<Sine>,
    /// Time the injection starts, s (zero before).
    pub start_s: f64,
    /// Time the injection stops, s (`None`: runs to the end).
    pub stop_s: Option<f64>,
}

impl Injection {
    /// The injected value at time `t_s`.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        if self.sines.is_empty() || t_s < self.start_s || self.stop_s.is_some_and(|s| t_s >= s) {
            return 0.0;
        }
        let tau = t_s - self.start_s;
        self.sines
            .iter()
            .map(|s| s.amplitude_norm * (s.omega_rad_s * tau + s.phase_rad).sin())
            .sum()
    }
}

/// Configuration of the loop break (the default is the closed nominal loop).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopBreak {
    /// Gain multiplier `k` at the plant input.
    pub gain: f64,
    /// Extra delay `tau_x` at the plant input, s (on top of the command path).
    pub extra_delay_s: f64,
    /// Additive injection `d(t)`.
    pub injection: Injection,
    /// Linear perturbation `F(z)` on the command sequence, in series with
    /// the gain; its sample time must be the autopilot's (none: 1).
    pub perturbation: Option<DiscreteTransferFunction>,
}

impl Default for LoopBreak {
    fn default() -> Self {
        Self {
            gain: 1.0,
            extra_delay_s: 0.0,
            injection: Injection::default(),
            perturbation: None,
        }
    }
}

/// Runtime of the loop break at the plant step.
#[derive(Debug, Clone)]
pub struct LoopBreakRuntime {
    gain: f64,
    delay: DelayLine,
    injection: Injection,
    perturbation: Option<DifferenceEquation>,
    /// `F u_c` at the current tick, held over it.
    held: f64,
}

impl LoopBreakRuntime {
    /// The runtime at plant step `dt_s` and autopilot tick `ts_s`.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] naming the field for a non-finite gain, a bad
    /// extra delay, a non-finite sine, or a perturbation whose sample time
    /// is not the autopilot's.
    pub fn new(cfg: &LoopBreak, dt_s: f64, ts_s: f64) -> Result<Self, FlightError> {
        if !cfg.gain.is_finite() {
            return Err(FlightError::Invalid(format!(
                "loop_break.gain must be finite, got {}",
                cfg.gain
            )));
        }
        for (i, s) in cfg.injection.sines.iter().enumerate() {
            if !(s.amplitude_norm.is_finite()
                && s.omega_rad_s.is_finite()
                && s.phase_rad.is_finite())
            {
                return Err(FlightError::Invalid(format!(
                    "loop_break.injection.sines[{i}] has a non-finite value: {s:?}"
                )));
            }
        }
        let inj = &cfg.injection;
        if !inj.start_s.is_finite() || inj.stop_s.is_some_and(|t| t.is_nan()) {
            return Err(FlightError::Invalid(format!(
                "loop_break.injection: start_s must be finite and stop_s not NaN, got start_s = {}, stop_s = {:?}",
                inj.start_s, inj.stop_s
            )));
        }
        let perturbation = match &cfg.perturbation {
            Some(f) => {
                if (f.ts_s() - ts_s).abs() > 1e-9 * ts_s {
                    return Err(FlightError::Invalid(format!(
                        "loop_break.perturbation: sample time {} s, the autopilot's tick is {ts_s} s",
                        f.ts_s()
                    )));
                }
                Some(DifferenceEquation::new(f))
            }
            None => None,
        };
        Ok(Self {
            gain: cfg.gain,
            delay: DelayLine::new("loop_break.extra_delay_s", cfg.extra_delay_s, dt_s)?,
            injection: cfg.injection.clone(),
            perturbation,
            held: 0.0,
        })
    }

    /// Clears the extra delay line and the perturbation's state.
    pub fn reset(&mut self) {
        self.delay.reset();
        if let Some(p) = &mut self.perturbation {
            p.reset();
        }
        self.held = 0.0;
    }

    /// Takes the autopilot tick's command `u_c` (the perturbation advances
    /// once per tick); [`Self::apply`] then gives the plant steps' inputs.
    #[inline]
    pub fn tick(&mut self, u_c: f64) {
        self.held = match &mut self.perturbation {
            Some(p) => p.step(u_c),
            None => u_c,
        };
    }

    /// The plant input `u_p` at the next plant step of the tick, the
    /// injection taken at time `t_s` (the autopilot tick's).
    #[inline]
    pub fn apply(&mut self, t_s: f64) -> f64 {
        self.gain * self.delay.push(self.held) + self.injection.value(t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gain_delay_and_injection() {
        let cfg = LoopBreak {
            gain: 2.0,
            extra_delay_s: 0.002,
            injection: Injection {
                sines: vec![Sine {
                    amplitude_norm: 0.1,
                    omega_rad_s: 10.0,
                    phase_rad: 0.5,
                }],
                start_s: 0.001,
                stop_s: Some(0.003),
            },
            perturbation: None,
        };
        let mut b = LoopBreakRuntime::new(&cfg, 0.001, 0.001).unwrap();
        let out: Vec<f64> = (0..5)
            .map(|k| {
                b.tick(1.0);
                b.apply(k as f64 * 0.001)
            })
            .collect();
        let d = |t: f64| 0.1 * (10.0 * (t - 0.001) + 0.5).sin();
        // Two steps of delay before the gain shows; the sine only in [1, 3) ms.
        let want = [0.0, d(0.001), 2.0 + d(0.002), 2.0, 2.0];
        for (o, w) in out.iter().zip(want) {
            assert!((o - w).abs() < 1e-15, "{out:?}");
        }
        let bad = LoopBreak {
            gain: f64::NAN,
            ..LoopBreak::default()
        };
        let e = LoopBreakRuntime::new(&bad, 0.001, 0.001)
            .unwrap_err()
            .to_string();
        assert!(e.contains("loop_break.gain"), "{e}");
        let mut bad = LoopBreak::default();
        bad.injection.start_s = f64::NAN;
        let e = LoopBreakRuntime::new(&bad, 0.001, 0.001)
            .unwrap_err()
            .to_string();
        assert!(e.contains("loop_break.injection"), "{e}");
    }

    #[test]
    fn nominal_break_is_identity() {
        let mut b = LoopBreakRuntime::new(&LoopBreak::default(), 0.001, 0.005).unwrap();
        for k in 0..10 {
            let u = (k as f64).sin();
            b.tick(u);
            assert_eq!(b.apply(k as f64 * 0.001), u);
        }
    }

    /// The perturbation advances once per autopilot tick, its output held
    /// over the tick's plant steps; another sample time is refused.
    #[test]
    fn the_perturbation_runs_at_the_autopilot_tick() {
        // F(z) = 0.5 + 0.5 z^-1 (a one-tick average) at a 5 ms tick.
        let avg = DiscreteTransferFunction::new(&[0.5, 0.5], &[1.0], 0.005, 0).unwrap();
        let cfg = LoopBreak {
            perturbation: Some(avg),
            ..LoopBreak::default()
        };
        let mut b = LoopBreakRuntime::new(&cfg, 0.001, 0.005).unwrap();
        let mut out = Vec::new();
        for u in [1.0, 3.0] {
            b.tick(u);
            for _ in 0..5 {
                out.push(b.apply(0.0));
            }
        }
        assert_eq!(out, [0.5, 0.5, 0.5, 0.5, 0.5, 2.0, 2.0, 2.0, 2.0, 2.0]);
        let e = LoopBreakRuntime::new(&cfg, 0.001, 0.01)
            .unwrap_err()
            .to_string();
        assert!(e.contains("loop_break.perturbation"), "{e}");
    }
}
