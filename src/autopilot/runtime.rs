//! The autopilot runtime: the design's control law with discretised blocks,
//! the command limits and the sensor models.

use super::{Actuator, ActuatorConfig, AutopilotError, SensorConfig, Sensors};
use crate::design::structure::{AntiWindup, InnerForm, LawOptions};
use crate::design::{Scheme, SchemeDesign, SchemeLaw};
use crate::lti::{C2dMethod, DifferenceEquation};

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

/// How the inner rate feedback is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InnerLoopForm {
    /// IMC form (`Q` plus the internal model driven by the applied command,
    /// Figure 9) where the scheme has them (IMC-i, LS-i) and the internal
    /// model is strictly proper and delay-free, the classical `K_f`
    /// elsewhere (IMC-s has no inner loop, PFCD has no `Q`, a biproper
    /// internal model has a feedthrough the IMC branch cannot see).
    #[default]
    Auto,
    /// Always the classical `K_f` of eq. (13), with conditional integration.
    Classic,
    /// The classical `K_f` and no anti-windup at all (for showing windup;
    /// never the default).
    NoAntiWindup,
}

/// Configuration of the autopilot.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AutopilotConfig {
    /// Autopilot rate, Hz (default 200 Hz, see the module docs).
    pub rate_hz: f64,
    /// Discretisation of the controller blocks (default plain Tustin).
    pub discretisation: Discretisation,
    /// Inner-loop form (default: IMC form where available).
    pub inner_loop: InnerLoopForm,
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
            inner_loop: InnerLoopForm::Auto,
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
pub struct Autopilot {
    scheme: Scheme,
    ts_s: f64,
    inner_form: InnerForm,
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
            Discretisation::Tustin { prewarp_rad_s } => C2dMethod::Tustin { prewarp_rad_s },
            Discretisation::Zoh => C2dMethod::Zoh,
        };
        // The IMC form needs an internal model the law can run before the
        // current command exists: strictly proper and delay-free. A
        // minimum-phase model of relative degree one gives a biproper
        // `Q_ds2` (eq. (6): its Taylor zero adds a degree), so its inner
        // loop runs as the classical `K_f`, the same law while unsaturated.
        let imc_available = design.blocks.inner_q.is_some()
            && design
                .blocks
                .inner_model
                .as_ref()
                .is_some_and(|m| m.is_strictly_proper() && m.delay_s() == 0.0);
        let inner_form = match cfg.inner_loop {
            InnerLoopForm::Auto if imc_available => InnerForm::Imc,
            _ => InnerForm::Classic,
        };
        let anti_windup = match cfg.inner_loop {
            InnerLoopForm::NoAntiWindup => AntiWindup::None,
            _ => AntiWindup::Conditional,
        };
        let options = LawOptions {
            inner_form,
            anti_windup,
            ..LawOptions::default()
        };
        // Every block by `method`, except the IMC form's internal model,
        // which `SchemeLaw::discretize` takes by ZOH: it stands for the plant
        // behind the autopilot's zero-order hold (its step-invariant model,
        // Astrom & Wittenmark sec. 2.3), and Tustin would give it a
        // feedthrough the IMC branch of the law cannot see.
        let law = SchemeLaw::discretize(design, ts_s, method, options)?;
        Ok(Self {
            inner_form,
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

    /// The symmetric limit of the absolute elevon command (normalised).
    pub fn limit_norm(&self) -> f64 {
        self.actuator.limit_norm()
    }

    /// The inner-loop form in use.
    pub fn inner_form(&self) -> InnerForm {
        self.inner_form
    }

    /// The law's internal signals of the last step (rate command, errors).
    pub fn signals(&self) -> crate::design::structure::LawSignals {
        self.law.signals()
    }

    /// Puts the plant's linear command path (the physical hypothesis's lag)
    /// between the autopilot's output and the surface limit, so that the
    /// limit acts where the surface saturates and the law's anti-windup sees
    /// what the surface got ([`Actuator::set_command_path`]); `None` (the
    /// default) limits the command itself.
    ///
    /// # Errors
    /// As [`Actuator::set_command_path`].
    pub fn set_command_path(
        &mut self,
        path: Option<&crate::lti::TransferFunction>,
    ) -> Result<(), AutopilotError> {
        self.actuator.set_command_path(path)
    }

    /// Clears all states and centres the command limits on the trim elevon
    /// command `trim_norm` (absolute, normalised).
    pub fn reset(&mut self, trim_norm: f64) {
        self.reset_within(trim_norm, (-1.0, 1.0));
    }

    /// Clears all states and sets the command limits for a trim
    /// `trim_norm` and a surface that moves for absolute commands in
    /// `range_norm` (both in the frame of the autopilot's command, the
    /// vehicle's command sign applied: [`crate::flight::PlantTrim`]): the
    /// absolute command stays inside the range and inside the actuator's
    /// `+-limit_norm`.
    pub fn reset_within(&mut self, trim_norm: f64, range_norm: (f64, f64)) {
        self.law.reset();
        self.actuator.reset_within(trim_norm, range_norm);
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

impl Autopilot {
    /// The autopilot as the discrete linear system it is while no limit
    /// acts: inputs `[r_theta, theta, q]` (relative to trim, as `step` takes
    /// them), output the elevon command, at the autopilot period,
    /// with the sensor delay in front ([`SchemeLaw::state_space`] of the
    /// law as discretised, so exactly the flown controller). The sensor
    /// biases and noise do not enter (an offset and an excitation, not
    /// dynamics). The autopilot's state is left as it was.
    ///
    /// # Errors
    /// [`AutopilotError::Design`] / [`AutopilotError::Lti`] if the matrices
    /// are not finite.
    pub fn linear_law(&mut self) -> Result<crate::lti::DiscreteStateSpace, AutopilotError> {
        let full = self.law.state_space(self.ts_s)?;
        Ok(full.with_input_delay(self.sensors.delay_samples(), &[1, 2])?)
    }
}

impl std::fmt::Debug for Autopilot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Autopilot")
            .field("scheme", &self.scheme)
            .field("ts_s", &self.ts_s)
            .field("inner_form", &self.inner_form)
            .field("actuator", &self.actuator)
            .field("sensors", &self.sensors)
            .finish_non_exhaustive()
    }
}
