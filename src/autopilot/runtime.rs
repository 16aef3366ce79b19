//! The autopilot runtime: the design's control law with discretised blocks,
//! the command limits and the sensor models.

use super::{Actuator, ActuatorConfig, AutopilotError, SensorConfig, Sensors};
// TEMPORARY until the design module's control law lands (see
// /work/coord/requests.md): stand-ins with the announced signatures so that
// the crate compiles. Replaced by `use crate::design::{...}`.
use pending::{DifferenceEquation, Scheme, SchemeDesign, SchemeLaw};
mod pending {
    #![allow(missing_docs, dead_code)]
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Scheme {
        ImcS,
    }
    #[derive(Debug, Clone)]
    pub struct SchemeDesign {
        pub scheme: Scheme,
    }
    #[derive(Debug, Clone)]
    pub struct DifferenceEquation;
    #[derive(Debug, Clone)]
    pub struct SchemeLaw<B>(B);
    #[derive(Debug, Clone, Copy)]
    pub enum C2dMethod {
        Tustin { prewarp_rad_s: Option<f64> },
        Zoh,
    }
    impl<B> SchemeLaw<B> {
        pub fn discretize(
            _d: &SchemeDesign,
            _ts: f64,
            _m: C2dMethod,
        ) -> Result<Self, super::AutopilotError> {
            Err(super::AutopilotError::Invalid("control law not available yet".into()))
        }
        pub fn reset(&mut self) {}
        pub fn step(&mut self, _r: f64, _t: f64, _q: f64, a: &mut impl FnMut(f64) -> f64) -> f64 {
            a(0.0)
        }
    }
}

/// How the continuous controller blocks are discretised.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, tag = "method", rename_all = "snake_case")]
pub enum Discretisation {
    /// Tustin's bilinear transform, optionally pre-warped to match the
    /// continuous response exactly at `prewarp_rad_s`.
    Tustin {
        /// Pre-warp frequency, rad/s (`None`: plain Tustin).
        prewarp_rad_s: Option<f64>,
    },
    /// Zero-order-hold equivalent (step invariant).
    Zoh,
}

impl Default for Discretisation {
    fn default() -> Self {
        Discretisation::Tustin {
            prewarp_rad_s: None,
        }
    }
}

/// Configuration of the autopilot.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AutopilotConfig {
    /// Autopilot rate, Hz (default 200 Hz, see the module docs).
    pub rate_hz: f64,
    /// Discretisation of the controller blocks (default plain Tustin).
    pub discretisation: Discretisation,
    /// Elevon command limits.
    pub actuator: ActuatorConfig,
    /// Sensor models (default ideal).
    pub sensors: SensorConfig,
    /// Seed of the sensor noise.
    pub seed: u64,
}

/// The default autopilot rate, Hz (see the module docs for why).
pub const DEFAULT_RATE_HZ: f64 = 200.0;

impl Default for AutopilotConfig {
    fn default() -> Self {
        Self {
            rate_hz: DEFAULT_RATE_HZ,
            discretisation: Discretisation::default(),
            actuator: ActuatorConfig::default(),
            sensors: SensorConfig::default(),
            seed: 0,
        }
    }
}

impl AutopilotConfig {
    /// The autopilot period, s.
    pub fn ts_s(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// Checks the configuration.
    ///
    /// # Errors
    /// [`AutopilotError::Invalid`] naming the field: a rate outside
    /// `[10, 10000]` Hz, a pre-warp frequency at or beyond Nyquist, or a bad
    /// actuator or sensor value.
    pub fn validate(&self) -> Result<(), AutopilotError> {
        if !(self.rate_hz.is_finite() && (10.0..=10_000.0).contains(&self.rate_hz)) {
            return Err(AutopilotError::Invalid(format!(
                "autopilot.rate_hz must be in [10, 10000] Hz, got {}",
                self.rate_hz
            )));
        }
        if let Discretisation::Tustin {
            prewarp_rad_s: Some(w),
        } = self.discretisation
        {
            let nyquist = std::f64::consts::PI * self.rate_hz;
            if !(w > 0.0 && w < nyquist) {
                return Err(AutopilotError::Invalid(format!(
                    "autopilot.discretisation.prewarp_rad_s must be in (0, {nyquist:.1}) rad/s (Nyquist), got {w}"
                )));
            }
        }
        self.actuator.validate()?;
        self.sensors.validate()?;
        Ok(())
    }
}

/// What one autopilot step produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotOutput {
    /// Applied elevon command about trim (after the limits), normalised.
    pub command_norm: f64,
    /// Whether the limits changed the law's command.
    pub saturated: bool,
    /// Pitch rate the law saw (after the sensor model), rad/s.
    pub q_meas_rad_s: f64,
    /// Pitch angle the law saw (after the sensor model), rad.
    pub theta_meas_rad: f64,
}

/// The discrete-time autopilot of one scheme.
#[derive(Debug, Clone)]
pub struct Autopilot {
    scheme: Scheme,
    ts_s: f64,
    law: SchemeLaw<DifferenceEquation>,
    actuator: Actuator,
    sensors: Sensors,
}

impl Autopilot {
    /// Builds the autopilot of `design`: every continuous block of the
    /// scheme is discretised by [`crate::lti::c2d`] at the autopilot period
    /// (never re-typed coefficients), then wired by the design's
    /// [`SchemeLaw`].
    ///
    /// # Errors
    /// [`AutopilotError::Invalid`] for a bad configuration;
    /// [`AutopilotError::Lti`] when a block cannot be discretised.
    pub fn new(design: &SchemeDesign, cfg: &AutopilotConfig) -> Result<Self, AutopilotError> {
        cfg.validate()?;
        let ts_s = cfg.ts_s();
        let method = match cfg.discretisation {
            Discretisation::Tustin { prewarp_rad_s } => pending::C2dMethod::Tustin {
                prewarp_rad_s,
            },
            Discretisation::Zoh => pending::C2dMethod::Zoh,
        };
        let law = SchemeLaw::discretize(design, ts_s, method)?;
        Ok(Self {
            scheme: design.scheme,
            ts_s,
            law,
            actuator: Actuator::new(&cfg.actuator, ts_s),
            sensors: Sensors::new(&cfg.sensors, cfg.seed),
        })
    }

    /// The scheme flown.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The autopilot period, s.
    pub fn ts_s(&self) -> f64 {
        self.ts_s
    }

    /// Clears all states and centres the command limits on the trim elevon
    /// command `trim_norm` (absolute, normalised).
    pub fn reset(&mut self, trim_norm: f64) {
        self.law.reset();
        self.actuator.reset(trim_norm);
        self.sensors.reset();
    }

    /// One autopilot step: sensor models, control law, limits. `theta_rad`
    /// and `q_rad_s` are relative to trim (with the scenario's disturbances
    /// already added); the result is the applied perturbation command.
    #[inline]
    pub fn step(&mut self, r_theta_rad: f64, theta_rad: f64, q_rad_s: f64) -> AutopilotOutput {
        let (q_m, theta_m) = self.sensors.measure(q_rad_s, theta_rad);
        let actuator = &mut self.actuator;
        let u = self
            .law
            .step(r_theta_rad, theta_m, q_m, &mut |u| actuator.apply(u));
        AutopilotOutput {
            command_norm: u,
            saturated: self.actuator.saturated(),
            q_meas_rad_s: q_m,
            theta_meas_rad: theta_m,
        }
    }
}
