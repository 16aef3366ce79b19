//! The elevon command path inside the autopilot: saturation at the physical
//! limit (about the trim deflection) and an optional rate limit.

use super::AutopilotError;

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

/// Runtime of the command limits, working on the *perturbation* command
/// `u = delta_e - delta_e,trim` that the control law produces.
///
/// # Formula
/// ```text
/// u_sat = clamp(u, -L - delta_trim, L - delta_trim)
/// u_app = clamp(u_sat, u_prev - R T, u_prev + R T)      (if a rate limit R is set)
/// ```
#[derive(Debug, Clone)]
pub struct Actuator {
    limit_norm: f64,
    lo: f64,
    hi: f64,
    max_step: f64,
    last: f64,
    saturated: bool,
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
        }
    }

    /// Re-centres the limits on a trim deflection and clears the state.
    pub fn reset(&mut self, trim_norm: f64) {
        self.lo = -self.limit_norm - trim_norm;
        self.hi = self.limit_norm - trim_norm;
        self.last = 0.0;
        self.saturated = false;
    }

    /// Applies the limits to a desired perturbation command and returns the
    /// applied one. A NaN passes through as NaN (the flight loop reports it).
    #[inline]
    pub fn apply(&mut self, u: f64) -> f64 {
        let mut v = u.clamp(self.lo, self.hi);
        if self.max_step.is_finite() {
            v = v.clamp(self.last - self.max_step, self.last + self.max_step);
        }
        self.saturated = v != u && !u.is_nan();
        self.last = v;
        v
    }

    /// Whether the last [`Actuator::apply`] changed the command.
    #[inline]
    pub fn saturated(&self) -> bool {
        self.saturated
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
