//! The elevon command path inside the autopilot: saturation at the physical
//! limit (about the trim deflection) and an optional rate limit.

use super::AutopilotError;
use crate::lti::{StateSpace, TransferFunction};

/// Limits of the normalised elevon command.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorConfig {
    /// Symmetric limit of the *absolute* normalised elevon command (trim plus
    /// perturbation); the paper's command is normalised to `[-1, 1]`.
    pub limit_norm: f64,
    /// Optional rate limit of the command, normalised units per second
    /// (`None`: no rate limit, the default).
    pub rate_limit_norm_per_s: Option<f64>,
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        Self {
            limit_norm: 1.0,
            rate_limit_norm_per_s: None,
        }
    }
}

impl ActuatorConfig {
    /// Checks the limits.
    ///
    /// # Errors
    /// [`AutopilotError::Invalid`] naming the field when the limit is not a
    /// positive finite number or the rate limit is not positive.
    pub fn validate(&self) -> Result<(), AutopilotError> {
        if !(self.limit_norm.is_finite() && self.limit_norm > 0.0) {
            return Err(AutopilotError::Invalid(format!(
                "actuator.limit_norm must be positive and finite, got {}",
                self.limit_norm
            )));
        }
        if let Some(r) = self.rate_limit_norm_per_s {
            if r.is_nan() || r <= 0.0 {
                return Err(AutopilotError::Invalid(format!(
                    "actuator.rate_limit_norm_per_s must be positive, got {r}"
                )));
            }
        }
        Ok(())
    }
}

/// A linear command path between the autopilot's output and the surface
/// limit (the physical hypothesis's all-pass lag), discretised by ZOH at the
/// autopilot period: `x[k+1] = Phi x[k] + Gamma u[k]`, `y[k] = C x[k] + D u[k]`,
/// `y` the surface perturbation about trim. Preallocated; no allocation per
/// step.
#[derive(Debug, Clone)]
struct SurfacePath {
    n: usize,
    /// `Phi`, row-major.
    phi: Vec<f64>,
    gamma: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    /// `C Phi` and `D + C Gamma`: `y[k+1]` with `u[k]` still held.
    c_phi: Vec<f64>,
    d_end: f64,
    x: Vec<f64>,
    scratch: Vec<f64>,
}

impl SurfacePath {
    fn new(path: &TransferFunction, ts_s: f64) -> Result<Self, AutopilotError> {
        if path.delay_s() != 0.0 {
            return Err(AutopilotError::Invalid(format!(
                "actuator command path: the lag model must be delay-free (a delay does not move the surface limit), got {} s",
                path.delay_s()
            )));
        }
        let ss = StateSpace::from_tf(path)?;
        let (phi_m, gamma_m) = ss.zoh(ts_s)?;
        let n = ss.order();
        let phi: Vec<f64> = (0..n * n).map(|k| phi_m[(k / n, k % n)]).collect();
        let gamma: Vec<f64> = gamma_m.iter().copied().collect();
        let c: Vec<f64> = ss.c().iter().copied().collect();
        let c_phi: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| c[i] * phi[i * n + j]).sum())
            .collect();
        let d_end = ss.d() + c.iter().zip(&gamma).map(|(a, b)| a * b).sum::<f64>();
        Ok(Self {
            n,
            phi,
            gamma,
            c,
            d: ss.d(),
            c_phi,
            d_end,
            x: vec![0.0; n],
            scratch: vec![0.0; n],
        })
    }

    /// The range of `u[k]` that keeps `u[k]` itself, `y[k]` and `y[k+1]`
    /// (the ends of the hold; a first-order path is monotonic in between)
    /// inside `[lo, hi]`. The command's own bound stays: holding a
    /// non-minimum-phase path's output on a limit needs its unstable
    /// inverse, a command growing without bound. Where the path's state
    /// alone forces the surface out, the range is the command bound's point
    /// nearest to the surface's range (the midpoint of the surface's two
    /// bounds when those conflict).
    #[inline]
    fn input_range(&self, lo: f64, hi: f64) -> (f64, f64) {
        let dot = |a: &[f64]| a.iter().zip(&self.x).map(|(p, q)| p * q).sum::<f64>();
        let (mut ulo, mut uhi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (gain, offset) in [(self.d, dot(&self.c)), (self.d_end, dot(&self.c_phi))] {
            if gain == 0.0 {
                continue;
            }
            let (a, b) = ((lo - offset) / gain, (hi - offset) / gain);
            ulo = ulo.max(a.min(b));
            uhi = uhi.min(a.max(b));
        }
        if ulo > uhi {
            let mid = 0.5 * (ulo + uhi);
            (ulo, uhi) = (mid, mid);
        }
        if uhi < lo {
            (lo, lo)
        } else if ulo > hi {
            (hi, hi)
        } else {
            (ulo.max(lo), uhi.min(hi))
        }
    }

    #[inline]
    fn advance(&mut self, u: f64) {
        let n = self.n;
        for i in 0..n {
            let row = &self.phi[i * n..(i + 1) * n];
            self.scratch[i] =
                row.iter().zip(&self.x).map(|(p, q)| p * q).sum::<f64>() + self.gamma[i] * u;
        }
        std::mem::swap(&mut self.x, &mut self.scratch);
    }

    fn reset(&mut self) {
        self.x.iter_mut().for_each(|v| *v = 0.0);
    }
}

/// Runtime of the command limits, working on the *perturbation* command
/// `u = delta_e - delta_e,trim` that the control law produces.
///
/// # Formula
/// ```text
/// u_sat = clamp(u, -L - delta_trim, L - delta_trim)
/// u_app = clamp(u_sat, u_prev - R T, u_prev + R T)      (if a rate limit R is set)
/// ```
///
/// With a command path ([`Actuator::set_command_path`], the physical
/// hypothesis's all-pass lag between the autopilot and the surface), the
/// limit is where the surface saturates: `u` is clamped so that the path's
/// output `y = L(z) u`, the surface perturbation, stays in
/// `[-L - delta_trim, L - delta_trim]` at both ends of the hold (an all-pass
/// swings up to 3 times a reversal of its input, so clamping `u` alone lets
/// the surface saturate unseen), and `u` itself stays in those bounds. The applied `u` is what the control law's
/// anti-windup and IMC internal model see, i.e. what the plant got. The
/// transport delay in front of the lag shifts the surface's samples but not
/// their values, so the model runs on the undelayed commands.
#[derive(Debug, Clone)]
pub struct Actuator {
    limit_norm: f64,
    lo: f64,
    hi: f64,
    max_step: f64,
    last: f64,
    saturated: bool,
    ts_s: f64,
    path: Option<SurfacePath>,
}

impl Actuator {
    /// A command path for an autopilot period `ts_s`, trimmed at zero.
    pub fn new(cfg: &ActuatorConfig, ts_s: f64) -> Self {
        let max_step = cfg
            .rate_limit_norm_per_s
            .map_or(f64::INFINITY, |r| r * ts_s);
        Self {
            limit_norm: cfg.limit_norm,
            lo: -cfg.limit_norm,
            hi: cfg.limit_norm,
            max_step,
            last: 0.0,
            saturated: false,
            ts_s,
            path: None,
        }
    }

    /// Puts the plant's linear command path between this output and the
    /// surface limit (`None`: the limit acts on the command itself). The
    /// path's state starts at rest; [`Actuator::reset`] clears it.
    ///
    /// # Errors
    /// [`AutopilotError::Invalid`] for a path with a delay,
    /// [`AutopilotError::Lti`] for an improper one.
    pub fn set_command_path(
        &mut self,
        path: Option<&TransferFunction>,
    ) -> Result<(), AutopilotError> {
        self.path = path.map(|p| SurfacePath::new(p, self.ts_s)).transpose()?;
        Ok(())
    }

    /// Re-centres the limits on a trim deflection and clears the state.
    pub fn reset(&mut self, trim_norm: f64) {
        self.reset_within(trim_norm, (-1.0, 1.0));
    }

    /// [`Actuator::reset`] for a surface that moves for absolute commands
    /// in `range_norm` only: the limits are the tighter of the range and
    /// `+-limit_norm`, about the trim.
    pub fn reset_within(&mut self, trim_norm: f64, range_norm: (f64, f64)) {
        self.lo = (-self.limit_norm).max(range_norm.0) - trim_norm;
        self.hi = self.limit_norm.min(range_norm.1) - trim_norm;
        self.last = 0.0;
        self.saturated = false;
        if let Some(p) = &mut self.path {
            p.reset();
        }
    }

    /// Applies the limits to a desired perturbation command and returns the
    /// applied one. A NaN passes through as NaN (the flight loop reports it).
    #[inline]
    pub fn apply(&mut self, u: f64) -> f64 {
        let (lo, hi) = match &self.path {
            Some(p) => p.input_range(self.lo, self.hi),
            None => (self.lo, self.hi),
        };
        // Not `clamp`: a non-finite path state must not panic.
        let mut v = u.max(lo).min(hi);
        if self.max_step.is_finite() {
            v = v
                .max(self.last - self.max_step)
                .min(self.last + self.max_step);
        }
        if u.is_nan() {
            v = f64::NAN;
        }
        self.saturated = v != u && !u.is_nan();
        self.last = v;
        if let Some(p) = &mut self.path {
            if v.is_finite() {
                p.advance(v);
            }
        }
        v
    }

    /// Whether the last [`Actuator::apply`] changed the command.
    #[inline]
    pub fn saturated(&self) -> bool {
        self.saturated
    }

    /// The symmetric limit of the absolute command (normalised).
    pub fn limit_norm(&self) -> f64 {
        self.limit_norm
    }

    /// The lower and upper limits of the perturbation command.
    pub fn bounds(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_about_trim() {
        let mut a = Actuator::new(&ActuatorConfig::default(), 0.005);
        a.reset(0.2);
        assert_eq!(a.bounds(), (-1.2, 0.8));
        assert_eq!(a.apply(0.9), 0.8);
        assert!(a.saturated());
        assert_eq!(a.apply(-0.5), -0.5);
        assert!(!a.saturated());
    }

    #[test]
    // Regression test from issue 10.
    fn limit_acts_on_the_lag_output() {
        // The physical hypothesis's all-pass (1 - s/a)/(1 + s/a) behind the
        // limiter: holding +0.9 then asking for -1 would swing the surface
        // to about +2.8 (y = -u + 2 lowpass(u)). The limiter keeps the lag's
        // output, checked here by an independent simulation of the lag at
        // the autopilot period, inside the limits about a trim of 0.1.
        let a = 677.0 / 106.2;
        let lag =
            TransferFunction::from_descending(&[-1.0 / a, 1.0], &[1.0 / a, 1.0], 0.0).unwrap();
        let ts = 0.005;
        let mut act = Actuator::new(&ActuatorConfig::default(), ts);
        act.set_command_path(Some(&lag)).unwrap();
        act.reset(0.1);
        let (lo, hi) = act.bounds();
        let mut check = crate::lti::DiscreteBlock::new(&lag, ts).unwrap();
        let mut worst: f64 = 0.0;
        let mut limited = 0;
        for k in 0..1200 {
            let want = if k < 600 { 0.85 } else { -1.0 };
            let v = act.apply(want);
            limited += usize::from(act.saturated());
            let y = check.step(v);
            worst = worst.max(y - hi).max(lo - y);
        }
        assert!(worst <= 1e-12, "surface beyond its limit by {worst}");
        assert!(limited > 0, "the reversal must engage the limiter");
        // Without the path the limiter passes the reversal straight through.
        let mut plain = Actuator::new(&ActuatorConfig::default(), ts);
        plain.reset(0.1);
        assert_eq!(plain.apply(-1.0), -1.0);
    }

    #[test]
    fn rate_limit_caps_the_step() {
        let cfg = ActuatorConfig {
            limit_norm: 1.0,
            rate_limit_norm_per_s: Some(10.0),
        };
        let mut a = Actuator::new(&cfg, 0.01);
        a.reset(0.0);
        // 10 /s * 0.01 s = 0.1 per sample.
        assert!((a.apply(1.0) - 0.1).abs() < 1e-12);
        assert!((a.apply(1.0) - 0.2).abs() < 1e-12);
        assert!(a.saturated());
    }
}
