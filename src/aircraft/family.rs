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

/// The box a family is drawn over: a range per drawn coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FamilyBox {
    /// Short-period frequency, rad/s (drawn log-uniform).
    pub omega_rad_s: (f64, f64),
    /// Damping ratio (uniform).
    pub zeta: (f64, f64),
    /// Trim speed, m/s (log-uniform).
    pub speed_m_s: (f64, f64),
    /// Zero magnitude over the short-period frequency (log-uniform).
    pub zero_per_omega: (f64, f64),
    /// Delay, s (uniform).
    pub delay_s: (f64, f64),
    /// DC gain, rad/s per unit command (log-uniform).
    pub dc_gain: (f64, f64),
}

/// The whole class the matcher claims ([`MODEL_CLASS`]; the damping from the
/// issue's lightest short period, 0.15, to the class's most damped).
pub const CLASS: FamilyBox = FamilyBox {
    omega_rad_s: MODEL_CLASS.omega_rad_s,
    zeta: (0.15, MODEL_CLASS.zeta_max),
    speed_m_s: MODEL_CLASS.speed_m_s,
    zero_per_omega: (0.2, 3.0),
    delay_s: MODEL_CLASS.delay_s,
    dc_gain: (0.3, 3.0),
};

/// The part of [`CLASS`] where the family run of 24 December 2026
/// (`results/vehicle-family.md`, seed 20) served every member but one (9
/// of 10; the tenth, at 9.3 m/s, met the fixed 9 m/s airspeed floor since
/// scaled to the envelope): short periods of 6 rad/s and faster (five of
/// the nine slower members missed the 3 % pole tolerance), trim speeds up
/// to 45 m/s (three of the five members above 50 m/s failed in trim or at
/// the first step: the propeller is scaled in size, not in pitch), zeros
/// at 0.3 of the short period and faster (one of the three slower ones
/// missed the 5 % zero tolerance). The rest of [`CLASS`] is the open part
/// of issue 20.
pub const SERVED_CORE: FamilyBox = FamilyBox {
    omega_rad_s: (6.0, MODEL_CLASS.omega_rad_s.1),
    zeta: CLASS.zeta,
    speed_m_s: (MODEL_CLASS.speed_m_s.0, 45.0),
    zero_per_omega: (0.3, 3.0),
    delay_s: CLASS.delay_s,
    dc_gain: CLASS.dc_gain,
};

/// `n` members drawn from `seed` over the whole class (module docs).
pub fn draw(seed: u64, n: usize) -> Vec<FamilyModel> {
    draw_in(&CLASS, seed, n)
}

/// `n` members drawn from `seed` over `bounds` (module docs).
pub fn draw_in(bounds: &FamilyBox, seed: u64, n: usize) -> Vec<FamilyModel> {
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
            let omega = log_lerp(bounds.omega_rad_s, u[0]);
            let zeta = lerp(bounds.zeta, u[1]);
            let speed = log_lerp(bounds.speed_m_s, u[2]);
            let zmag = omega * log_lerp(bounds.zero_per_omega, u[3]);
            let delay = lerp(bounds.delay_s, u[4]);
            let zero = if i % 2 == 0 { zmag } else { -zmag };
            let gain = log_lerp(bounds.dc_gain, rng.gen::<f64>());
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
            assert!((CLASS.omega_rad_s.0..=CLASS.omega_rad_s.1).contains(&m.omega_rad_s));
            assert!((CLASS.zeta.0..=CLASS.zeta.1).contains(&m.zeta));
            assert!((CLASS.speed_m_s.0..=CLASS.speed_m_s.1).contains(&m.speed_m_s));
            assert!((CLASS.delay_s.0..=CLASS.delay_s.1).contains(&m.delay_s));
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
