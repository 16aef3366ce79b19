//! A seeded family of identified models drawn over the class the matcher
//! serves (issue 20): `(b1 s + b0) e^{-tau s} / (s^2 + a1 s + a0)` with a
//! real zero of either sign, damping 0.15-1.5, short period 2-40 rad/s,
//! trim speed 8-80 m/s, delay 0-0.2 s.
//!
//! # Drawing
//! Latin hypercube over the five continuous coordinates (log short-period
//! frequency, damping, log speed, log zero magnitude over the frequency in
//! 0.2-3, delay), each stratum hit once per `n` members, the zero's sign
//! alternating, the DC gain log-uniform in 0.3-3 rad/s per unit command,
//! from a ChaCha8 stream of the seed: the same seed gives the same family.
//! The envelope is the trim speed times 0.8-1.2 (a wing identified at one
//! speed is flown about it).

use super::matched::MODEL_CLASS;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// One member of the family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FamilyModel {
    /// Its index in the family.
    pub index: usize,
    /// Numerator `[b1, b0]`, descending.
    pub num: [f64; 2],
    /// Denominator `[1, a1, a0]`, descending.
    pub den: [f64; 3],
    /// Delay, s.
    pub delay_s: f64,
    /// Trim speed, m/s.
    pub speed_m_s: f64,
    /// Short-period frequency, rad/s.
    pub omega_rad_s: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Zero, rad/s (positive: right half-plane).
    pub zero_rad_s: f64,
}

impl FamilyModel {
    /// The member as a vehicle file (TOML text).
    pub fn vehicle_toml(&self) -> String {
        format!(
            "# Member {} of the seeded model family (src/aircraft/family.rs).\n\
             name = \"family-{}\"\n\n[model]\nnum = [{:?}, {:?}]\nden = [1.0, {:?}, {:?}]\ndelay_s = {:?}\n\n\
             [flight]\nspeed_m_s = {:?}\nenvelope_m_s = [{:?}, {:?}]\n",
            self.index,
            self.index,
            self.num[0],
            self.num[1],
            self.den[1],
            self.den[2],
            self.delay_s,
            self.speed_m_s,
            0.8 * self.speed_m_s,
            1.2 * self.speed_m_s
        )
    }
}

/// The class's bounds ([`MODEL_CLASS`]): short period, rad/s.
pub const OMEGA_RAD_S: (f64, f64) = MODEL_CLASS.omega_rad_s;
/// Damping ratio: from the lightest short period to the class's
/// most damped.
pub const ZETA: (f64, f64) = (0.15, MODEL_CLASS.zeta_max);
/// Trim speed, m/s.
pub const SPEED_M_S: (f64, f64) = MODEL_CLASS.speed_m_s;
/// Zero magnitude over the short-period frequency.
pub const ZERO_PER_OMEGA: (f64, f64) = (0.2, 3.0);
/// Delay, s.
pub const DELAY_S: (f64, f64) = MODEL_CLASS.delay_s;
/// DC gain, rad/s per unit command.
pub const DC_GAIN: (f64, f64) = (0.3, 3.0);

/// `n` members drawn from `seed` (module docs).
pub fn draw(seed: u64, n: usize) -> Vec<FamilyModel> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // One permutation of the n strata per coordinate.
    let mut strata: Vec<Vec<usize>> = Vec::new();
    for _ in 0..5 {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = rng.gen_range(0..=i);
            p.swap(i, j);
        }
        strata.push(p);
    }
    let log_lerp = |(lo, hi): (f64, f64), u: f64| lo * (hi / lo).powf(u);
    let lerp = |(lo, hi): (f64, f64), u: f64| lo + (hi - lo) * u;
    (0..n)
        .map(|i| {
            let mut u = [0.0; 5];
            for (k, uk) in u.iter_mut().enumerate() {
                *uk = (strata[k][i] as f64 + rng.gen::<f64>()) / n as f64;
            }
            let omega = log_lerp(OMEGA_RAD_S, u[0]);
            let zeta = lerp(ZETA, u[1]);
            let speed = log_lerp(SPEED_M_S, u[2]);
            let zmag = omega * log_lerp(ZERO_PER_OMEGA, u[3]);
            let delay = lerp(DELAY_S, u[4]);
            let zero = if i % 2 == 0 { zmag } else { -zmag };
            let gain = log_lerp(DC_GAIN, rng.gen::<f64>());
            let (a1, a0) = (2.0 * zeta * omega, omega * omega);
            let b0 = gain * a0;
            let b1 = -b0 / zero;
            FamilyModel {
                index: i,
                num: [b1, b0],
                den: [1.0, a1, a0],
                delay_s: delay,
                speed_m_s: speed,
                omega_rad_s: omega,
                zeta,
                zero_rad_s: zero,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every member is in the class, the strata are covered, both signs
    /// occur, and a seed repeats its family.
    #[test]
    fn the_family_covers_the_class_and_repeats_from_its_seed() {
        let f = draw(7, 24);
        assert_eq!(f, draw(7, 24));
        for m in &f {
            assert!((OMEGA_RAD_S.0..=OMEGA_RAD_S.1).contains(&m.omega_rad_s));
            assert!((ZETA.0..=ZETA.1).contains(&m.zeta));
            assert!((SPEED_M_S.0..=SPEED_M_S.1).contains(&m.speed_m_s));
            assert!((DELAY_S.0..=DELAY_S.1).contains(&m.delay_s));
            // The coefficients are the model's.
            assert!((-m.num[1] / m.num[0] - m.zero_rad_s).abs() < 1e-9 * m.zero_rad_s.abs());
            assert!((m.den[2].sqrt() - m.omega_rad_s).abs() < 1e-9 * m.omega_rad_s);
        }
        // One member per stratum of the frequency: the lowest and highest
        // 1/24 of log frequency are both hit.
        let lw = |m: &FamilyModel| (m.omega_rad_s / 2.0).ln() / 20f64.ln();
        assert!(f.iter().any(|m| lw(m) < 1.0 / 24.0));
        assert!(f.iter().any(|m| lw(m) > 23.0 / 24.0));
        assert_eq!(f.iter().filter(|m| m.zero_rad_s > 0.0).count(), 12);
    }
}
