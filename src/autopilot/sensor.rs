//! Sensor models of the pitch-rate gyro and the pitch-angle estimate: white
//! Gaussian noise, a constant bias and a delay of whole autopilot samples.
//! All off by default; when noise is on it is drawn from a seeded ChaCha8
//! generator, so a flight is reproducible from its seed.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::AutopilotError;

/// Largest sensor delay accepted, in autopilot samples.
pub const MAX_SENSOR_DELAY_SAMPLES: usize = 1000;

/// Configuration of the sensor models (all zero: ideal sensors).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// Standard deviation of the white noise on the measured pitch rate, rad/s.
    pub q_noise_std_rad_s: f64,
    /// Standard deviation of the white noise on the measured pitch angle, rad.
    pub theta_noise_std_rad: f64,
    /// Constant bias of the measured pitch rate, rad/s.
    pub q_bias_rad_s: f64,
    /// Constant bias of the measured pitch angle, rad.
    pub theta_bias_rad: f64,
    /// Delay of both measurements, in whole autopilot samples.
    pub delay_samples: usize,
}

impl SensorConfig {
    /// Checks the values.
    ///
    /// # Errors
    /// [`AutopilotError::Invalid`] naming the field when a standard deviation
    /// is negative or not finite, a bias is not finite, or the delay exceeds
    /// [`MAX_SENSOR_DELAY_SAMPLES`].
    pub fn validate(&self) -> Result<(), AutopilotError> {
        for (name, v) in [
            ("sensors.q_noise_std_rad_s", self.q_noise_std_rad_s),
            ("sensors.theta_noise_std_rad", self.theta_noise_std_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(AutopilotError::Invalid(format!(
                    "{name} must be finite and >= 0, got {v}"
                )));
            }
        }
        for (name, v) in [
            ("sensors.q_bias_rad_s", self.q_bias_rad_s),
            ("sensors.theta_bias_rad", self.theta_bias_rad),
        ] {
            if !v.is_finite() {
                return Err(AutopilotError::Invalid(format!(
                    "{name} must be finite, got {v}"
                )));
            }
        }
        if self.delay_samples > MAX_SENSOR_DELAY_SAMPLES {
            return Err(AutopilotError::Invalid(format!(
                "sensors.delay_samples must be <= {MAX_SENSOR_DELAY_SAMPLES}, got {}",
                self.delay_samples
            )));
        }
        Ok(())
    }
}

/// Runtime of the sensor models. The delay line is allocated once, here.
///
/// # Formula
/// ```text
/// q_m[k]     = q[k - d]     + b_q     + s_q w_q[k]
/// theta_m[k] = theta[k - d] + b_theta + s_theta w_theta[k],   w ~ N(0, 1)
/// ```
#[derive(Debug, Clone)]
pub struct Sensors {
    cfg: SensorConfig,
    seed: u64,
    rng: ChaCha8Rng,
    q_buf: Vec<f64>,
    theta_buf: Vec<f64>,
    head: usize,
}

impl Sensors {
    /// The measurement delay, in autopilot samples.
    pub fn delay_samples(&self) -> usize {
        self.cfg.delay_samples
    }

    /// Sensors with the given configuration and noise seed.
    pub fn new(cfg: &SensorConfig, seed: u64) -> Self {
        let n = cfg.delay_samples + 1;
        Self {
            cfg: *cfg,
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
            q_buf: vec![0.0; n],
            theta_buf: vec![0.0; n],
            head: 0,
        }
    }

    /// Clears the delay line (to the trim values, zero) and re-seeds the noise.
    pub fn reset(&mut self) {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed);
        self.q_buf.iter_mut().for_each(|x| *x = 0.0);
        self.theta_buf.iter_mut().for_each(|x| *x = 0.0);
        self.head = 0;
    }

    /// One sample: returns the measured `(q, theta)` for the true ones. No
    /// random number is drawn for a channel whose noise is zero.
    #[inline]
    pub fn measure(&mut self, q_rad_s: f64, theta_rad: f64) -> (f64, f64) {
        let n = self.q_buf.len();
        self.q_buf[self.head] = q_rad_s;
        self.theta_buf[self.head] = theta_rad;
        // The oldest entry is the one written `n - 1` samples ago.
        let oldest = (self.head + 1) % n;
        let (mut q, mut th) = (self.q_buf[oldest], self.theta_buf[oldest]);
        self.head = oldest;
        q += self.cfg.q_bias_rad_s;
        th += self.cfg.theta_bias_rad;
        if self.cfg.q_noise_std_rad_s > 0.0 {
            let w: f64 = StandardNormal.sample(&mut self.rng);
            q += self.cfg.q_noise_std_rad_s * w;
        }
        if self.cfg.theta_noise_std_rad > 0.0 {
            let w: f64 = StandardNormal.sample(&mut self.rng);
            th += self.cfg.theta_noise_std_rad * w;
        }
        (q, th)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_sensors_pass_through() {
        let mut s = Sensors::new(&SensorConfig::default(), 1);
        assert_eq!(s.measure(0.3, -0.2), (0.3, -0.2));
        assert_eq!(s.measure(0.4, -0.1), (0.4, -0.1));
    }

    #[test]
    fn delay_and_bias() {
        let cfg = SensorConfig {
            delay_samples: 2,
            q_bias_rad_s: 0.01,
            ..SensorConfig::default()
        };
        let mut s = Sensors::new(&cfg, 1);
        let out: Vec<f64> = (1..=5).map(|k| s.measure(k as f64, 0.0).0).collect();
        // Two samples of delay, starting from the trim value 0.
        assert_eq!(out, vec![0.01, 0.01, 1.01, 2.01, 3.01]);
    }

    #[test]
    fn noise_is_reproducible_from_seed() {
        let cfg = SensorConfig {
            q_noise_std_rad_s: 0.1,
            theta_noise_std_rad: 0.01,
            ..SensorConfig::default()
        };
        let run = |seed| {
            let mut s = Sensors::new(&cfg, seed);
            (0..100).map(|_| s.measure(0.0, 0.0)).collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
        let mut s = Sensors::new(&cfg, 7);
        let first = s.measure(0.0, 0.0);
        s.reset();
        assert_eq!(s.measure(0.0, 0.0), first);
    }
}
