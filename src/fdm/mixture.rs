//! Piston engines leaned for the altitude.
//!
//! JSBSim's piston engine (`FGPiston`) takes the equivalence ratio
//! `E = 1.3 m p_sl / p_amb` for the mixture command `m`: the same command
//! gives a richer mixture the higher the engine flies. Its indicated power
//! is proportional to the fuel flow times the mixture efficiency,
//! `f ME(f)` with `f = E / 14.7` the fuel-air ratio and `ME` the engine's
//! `MIXTURE` table (by default 1 for `f` from 0.078 to 0.088, 0.931 at
//! 0.1012, 0.724 at 0.1146, 0 from 0.125; none of the catalogue's engines
//! gives its own). `RunIC` starts every engine at full rich (`m = 1`,
//! JSBSim's `SetEngineRunning`), which at altitude is too rich to burn: the
//! B17's engines at 7620 m (37.6 kPa) ran at `f = 0.24`, `ME = 0`, -153 hp
//! each with the propeller windmilling, and the Boeing 314's at 3353 m gave
//! the throttle no effect at all (its trim Jacobian was singular).
//!
//! A pilot leans the engine. The harness does so after every `RunIC`
//! ([`crate::fdm::Fdm::run_ic`]) for each piston engine whose mixture
//! position follows its command (a model with a mixture control of its
//! own, as the c310's "Automatic Mixture Control", keeps it), to the
//! command of best power ([`leaned_mixture`]). JSBSim's `FGLinearization`
//! and `FGTrim` re-initialise without `RunIC` and keep the command.

/// Standard sea-level pressure, Pa (JSBSim's reference in the piston
/// engine's mixture).
pub const P_SEA_LEVEL_PA: f64 = 101_325.0;

/// The fuel-air ratio of best power of JSBSim's default mixture efficiency
/// correlation: the maximum of `f ME(f)` (module docs; 0.0942 there,
/// against 0.0885 at the top of the plateau `ME = 1`).
pub const BEST_POWER_FUEL_AIR: f64 = 0.1012;

/// The mixture command of best power at ambient pressure `p_amb_pa`
/// (module docs):
///
/// ```text
/// m = min(1, 14.7 f* p_amb / (1.3 p_sl)) = min(1, 1.144 p_amb / p_sl)
/// ```
///
/// full rich up to about 1100 m, leaner above.
pub fn leaned_mixture(p_amb_pa: f64) -> f64 {
    (14.7 * BEST_POWER_FUEL_AIR / 1.3 * p_amb_pa / P_SEA_LEVEL_PA).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaned_mixture_gives_the_best_power_fuel_air_ratio() {
        // Full rich at sea level and up to p = 1.3 / (14.7 f*) p_sl.
        assert_eq!(leaned_mixture(P_SEA_LEVEL_PA), 1.0);
        let p_full = 1.3 / (14.7 * BEST_POWER_FUEL_AIR) * P_SEA_LEVEL_PA;
        assert!((leaned_mixture(p_full) - 1.0).abs() < 1e-12);
        // Above it, FGPiston's fuel-air ratio 1.3 m p_sl / p_amb / 14.7 is f*.
        for p in [80_000.0, 37_650.0, 12_000.0] {
            let f = 1.3 * leaned_mixture(p) * P_SEA_LEVEL_PA / p / 14.7;
            assert!((f - BEST_POWER_FUEL_AIR).abs() < 1e-12, "{p}: {f}");
        }
        assert_eq!(leaned_mixture(0.0), 0.0);
    }

    #[test]
    fn best_power_is_the_maximum_of_fuel_flow_times_efficiency() {
        // JSBSim 1.3.3's default MIXTURE table (FGPiston), as data.
        const ME: [(f64, f64); 15] = [
            (0.05, 0.0),
            (0.05137, 0.00862),
            (0.05179, 0.21552),
            (0.05430, 0.48276),
            (0.05842, 0.70690),
            (0.06312, 0.83621),
            (0.06942, 0.93103),
            (0.07786, 1.0),
            (0.08845, 1.0),
            (0.09270, 0.98276),
            (0.10120, 0.93103),
            (0.11455, 0.72414),
            (0.12158, 0.45690),
            (0.12435, 0.23276),
            (0.125, 0.0),
        ];
        let me = |f: f64| {
            ME.windows(2)
                .find(|w| w[0].0 <= f && f <= w[1].0)
                .map_or(0.0, |w| {
                    w[0].1 + (w[1].1 - w[0].1) * (f - w[0].0) / (w[1].0 - w[0].0)
                })
        };
        let (mut best, mut at) = (0.0, 0.0);
        for k in 50_000..125_000 {
            let f = k as f64 * 1e-6;
            if f * me(f) > best {
                (best, at) = (f * me(f), f);
            }
        }
        assert!((at - BEST_POWER_FUEL_AIR).abs() < 1e-6, "{at}");
    }
}
