//! The linear plant: the identified pitch-rate model `Q_d` of eq. (1) with
//! its exact delay, discretised exactly (ZOH, integer-plus-fraction delay)
//! at the plant step.

use super::{Atmosphere, DelayLine, FlightError, Measurement, Plant, PlantTrim};
use crate::lti::{DiscreteBlock, TransferFunction};

/// `Q_d` and `Theta_d = Q_d / s` (eq. (14)) driven by the same command, each
/// discretised exactly by [`DiscreteBlock`]: the pitch angle is the exact
/// integral of the pitch rate at the samples, not a numerical quadrature.
///
/// The delay of the command path replaces `Q_d`'s own (the default, 0.0632 s,
/// is the identified one), so the same `--delay` moves both plants. The
/// linear plant has no airspeed, alpha or altitude: those read `NaN` and its
/// envelope is the pitch-angle / pitch-rate runaway limits only; it ignores
/// the atmosphere.
#[derive(Debug, Clone)]
pub struct LinearPlant {
    name: String,
    dt_s: f64,
    q: DiscreteBlock,
    theta: DiscreteBlock,
    deflection: DelayLine,
    last_deflection: f64,
    /// The surface limit ([`LinearPlant::with_surface_limit`]): the trim
    /// and the range of `trim + u` that passes (`None`: unlimited).
    limit: Option<(f64, (f64, f64))>,
    clipped: bool,
    /// The range of absolute commands the plant tells the autopilot at
    /// reset when it has no surface limit: the normalised `[-1, 1]`, or
    /// unbounded for the design's reference ([`LinearPlant::unbounded`]).
    unlimited_range_norm: (f64, f64),
}

impl LinearPlant {
    /// The plant `qd.rational_part() e^{-delay_s s}` at step `dt_s`.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] for a bad delay or step; [`FlightError::Lti`]
    /// if the model cannot be discretised (improper).
    pub fn new(qd: &TransferFunction, delay_s: f64, dt_s: f64) -> Result<Self, FlightError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(FlightError::Invalid(format!(
                "linear plant: dt_s must be positive, got {dt_s}"
            )));
        }
        if !qd.is_strictly_proper() {
            return Err(FlightError::Invalid(format!(
                "linear plant: the model {qd} must be strictly proper (a feedthrough from the \
                 command to q would be an algebraic loop through the autopilot)"
            )));
        }
        let deflection = DelayLine::new("command delay_s", delay_s, dt_s)?;
        let q_tf = qd.rational_part().with_delay(delay_s)?;
        let theta_tf = q_tf.series(&TransferFunction::integrator());
        Ok(Self {
            name: "linear".to_string(),
            dt_s,
            q: DiscreteBlock::new(&q_tf, dt_s)?,
            theta: DiscreteBlock::new(&theta_tf, dt_s)?,
            deflection,
            last_deflection: 0.0,
            limit: None,
            clipped: false,
            unlimited_range_norm: (-1.0, 1.0),
        })
    }

    /// The same plant with no bound at all on the command it accepts (the
    /// autopilot is told an unbounded range at reset instead of the
    /// normalised `[-1, 1]`): the linear design's own loop, as the design's
    /// reference flight flies it ([`super::fly_reference`]).
    pub fn unbounded(mut self) -> Self {
        self.limit = None;
        self.unlimited_range_norm = (f64::NEG_INFINITY, f64::INFINITY);
        self
    }

    /// The same plant behind a surface limit: the input `u` is clipped so
    /// that `trim_norm + u` stays in `range_norm` (an aircraft's FCS summer
    /// or surface range, [`super::AircraftSource::surface_range_norm`]),
    /// and the clip is reported ([`Plant::take_surface_clip`]): the
    /// linearised aircraft with the one nonlinearity the probes must see
    /// where it happens, behind the loop break.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] unless `range_norm.0 < trim_norm <
    /// range_norm.1`, all finite.
    pub fn with_surface_limit(
        mut self,
        trim_norm: f64,
        range_norm: (f64, f64),
    ) -> Result<Self, FlightError> {
        let (lo, hi) = range_norm;
        if !(lo.is_finite() && hi.is_finite() && lo < trim_norm && trim_norm < hi) {
            return Err(FlightError::Invalid(format!(
                "linear plant surface limit: the trim {trim_norm} must lie inside the range [{lo}, {hi}]"
            )));
        }
        self.limit = Some((trim_norm, range_norm));
        Ok(self)
    }
}

impl LinearPlant {
    /// The linearisation of the JSBSim aircraft under `cfg.hypothesis` at
    /// its trim speed: JSBSim's `FGLinearization` of the full longitudinal
    /// model (short period *and* phugoid, throttle fixed), `q` per unit
    /// elevon command, in series with the hypothesis' command-path lag and
    /// the command delay, at the JSBSim step. The reference that isolates
    /// the aircraft's nonlinearity: the nonlinear flight minus this plant's
    /// flight is what linearisation leaves out, while this plant's flight
    /// minus [`LinearPlant::new`]'s (`Q_d`) is the phugoid and the match
    /// error that `Q_d` does not model.
    ///
    /// # Errors
    /// As [`crate::flight::JsbsimPlant::new`] (load, trim) and
    /// [`crate::aircraft::linearize_pitch`].
    pub fn from_jsbsim(cfg: &super::JsbsimConfig) -> Result<Self, FlightError> {
        let g = super::JsbsimPlant::new(cfg)?.linearisation()?;
        let mut p = Self::new(&g, cfg.delay_s, 1.0 / cfg.rate_hz)?;
        p.name = match cfg.aircraft {
            super::AircraftSource::Existing { .. } => "linearised-aircraft".to_owned(),
            _ => format!("linearised-{}", cfg.hypothesis.id()),
        };
        Ok(p)
    }
}

impl Plant for LinearPlant {
    fn name(&self) -> &str {
        &self.name
    }

    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn reset(&mut self, _atmosphere: &Atmosphere) -> Result<PlantTrim, FlightError> {
        self.q.reset();
        self.theta.reset();
        self.deflection.reset();
        self.last_deflection = 0.0;
        self.clipped = false;
        let (trim, range) = self.limit.unwrap_or((0.0, self.unlimited_range_norm));
        Ok(PlantTrim {
            command_trim_norm: trim,
            command_range_norm: range,
            elevon_norm: trim,
            theta_rad: 0.0,
            alpha_rad: f64::NAN,
            airspeed_m_s: f64::NAN,
            throttle_norm: f64::NAN,
        })
    }

    #[inline]
    fn step(&mut self, elevon_norm: f64) -> Result<(), FlightError> {
        let elevon_norm = match self.limit {
            Some((trim, (lo, hi))) => {
                let total = trim + elevon_norm;
                let clipped = total.clamp(lo, hi);
                self.clipped |= clipped != total;
                clipped - trim
            }
            None => elevon_norm,
        };
        self.q.advance(elevon_norm);
        self.theta.advance(elevon_norm);
        self.last_deflection = self.deflection.push(elevon_norm);
        Ok(())
    }

    #[inline]
    fn measure(&self) -> Measurement {
        // Both blocks are strictly proper with a delay: no feedthrough, so
        // the output does not depend on the (not yet known) current input.
        Measurement {
            q_rad_s: self.q.output(0.0),
            theta_rad: self.theta.output(0.0),
            airspeed_m_s: f64::NAN,
            alpha_rad: f64::NAN,
            altitude_agl_m: f64::NAN,
            elevon_deflection_norm: self.last_deflection,
        }
    }

    fn take_surface_clip(&mut self) -> bool {
        std::mem::take(&mut self.clipped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_matches_qd() {
        // Unit step of the elevon: q -> DC gain 677/416.7 = 1.6247 (eq. (1)),
        // nothing before the delay, theta = integral of q.
        let qd = crate::design::models::identified_qd().unwrap();
        let dt = 0.001;
        let mut p = LinearPlant::new(&qd, 0.0632, dt).unwrap();
        p.reset(&Atmosphere::default()).unwrap();
        let mut q = Vec::new();
        let mut th = Vec::new();
        for _ in 0..5000 {
            let m = p.measure();
            q.push(m.q_rad_s);
            th.push(m.theta_rad);
            p.step(1.0).unwrap();
        }
        assert!(q[..63].iter().all(|&v| v == 0.0));
        assert!(q[64] != 0.0);
        // 5 s is 100 time constants of the 0.1 s short-period envelope.
        approx::assert_relative_eq!(q[4999], 677.0 / 416.7, max_relative = 1e-9);
        // Trapezoidal integral of the exact samples agrees to O(dt^2).
        let trap: f64 = q.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dt).sum();
        approx::assert_relative_eq!(th[4999], trap, max_relative = 1e-4);
    }
}
