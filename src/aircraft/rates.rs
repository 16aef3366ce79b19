//! The JSBSim integration rate and the autopilot rate of a vehicle, from
//! its dynamics.
//!
//! # Rule
//! ```text
//! autopilot:    w_m T / 2 <= 3 deg        the hold's half-sample delay costs at most 3 deg
//!                                         of phase at the design model's fastest pole w_m
//! integration:  2 pi (5/12) (w_a dt)^2 <= 0.1 deg
//!                                         JSBSim's rate integrator (two-step Adams-Bashforth,
//!                                         phase error (5/12)(w dt)^2 per radian of motion)
//!                                         loses at most 0.1 deg per cycle of the aircraft's
//!                                         fastest mode w_a that q sees
//! rates:        each the least of the 1-2-5 series (10, 20, 50, 100, 200, 500, 1000 ... Hz)
//!               that meets its bound; the integration rate is also a whole multiple of the
//!               autopilot's and at least JSBSim's 100 Hz
//! ```
//! For the paper's vehicle (`w_m = w_a = 20.4` rad/s) the rule gives its
//! 200 Hz autopilot (`w_m T/2 = 2.9` deg) and its 1 kHz integration
//! (0.06 deg per cycle, [`super`]'s module docs).

use num_complex::Complex64;
use serde::Serialize;

use super::AircraftError;

/// The autopilot rule's bound on `w_m T / 2`, rad (3 deg).
pub const HOLD_PHASE_RAD: f64 = 3.0 * std::f64::consts::PI / 180.0;
/// The integration rule's bound on the phase lost per cycle, rad (0.1 deg).
pub const INTEGRATION_PHASE_PER_CYCLE_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;
/// The fastest integration rate offered, Hz (the flight harness's limit,
/// [`crate::flight::JSBSIM_RATE_RANGE_HZ`]).
pub const MAX_INTEGRATION_HZ: f64 = 20_000.0;
/// The slowest integration rate, Hz (ibid.).
pub const MIN_INTEGRATION_HZ: f64 = 100.0;
/// The slowest autopilot rate offered, Hz.
pub const MIN_AUTOPILOT_HZ: f64 = 10.0;

/// The two rates and what they were chosen from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleRates {
    /// JSBSim's integration rate, Hz.
    pub integration_hz: f64,
    /// The autopilot's rate, Hz.
    pub autopilot_hz: f64,
    /// The design model's fastest pole, rad/s.
    pub design_pole_rad_s: f64,
    /// The aircraft's fastest mode that q sees, rad/s.
    pub aircraft_pole_rad_s: f64,
    /// `w_m T / 2` at the chosen autopilot rate, deg.
    pub hold_phase_deg: f64,
    /// Phase lost per cycle of `w_a` at the chosen integration rate, deg.
    pub integration_phase_per_cycle_deg: f64,
}

/// The 1-2-5 series from `from_hz` up: the least value `>= need_hz` that
/// is a whole multiple of `multiple_of_hz`.
fn series_at_least(need_hz: f64, from_hz: f64, multiple_of_hz: f64) -> f64 {
    let mut decade = 1.0;
    while decade * 10.0 <= from_hz {
        decade *= 10.0;
    }
    loop {
        for m in [1.0, 2.0, 5.0] {
            let f = m * decade;
            let k = f / multiple_of_hz;
            if f >= from_hz && f >= need_hz && (k - k.round()).abs() < 1e-9 && k >= 1.0 - 1e-9 {
                return f;
            }
        }
        decade *= 10.0;
    }
}

/// The rates of the rule (module docs) for a design model with poles
/// `design_poles` flown on an aircraft whose modes seen by q are
/// `aircraft_poles` (poles at the origin do not count).
///
/// # Errors
/// [`AircraftError::Invalid`] when no pole is given or the aircraft needs
/// an integration rate above [`MAX_INTEGRATION_HZ`].
pub fn sample_rates(
    design_poles: &[Complex64],
    aircraft_poles: &[Complex64],
) -> Result<SampleRates, AircraftError> {
    let fastest = |p: &[Complex64]| p.iter().fold(0.0_f64, |m, z| m.max(z.norm()));
    let wm = fastest(design_poles);
    let wa = fastest(aircraft_poles).max(wm);
    if !(wm.is_finite() && wm > 0.0 && wa.is_finite()) {
        return Err(AircraftError::Invalid(format!(
            "the sample rates need the design model's fastest pole (got {wm} rad/s)"
        )));
    }
    // w_m T/2 <= HOLD_PHASE_RAD  =>  f >= w_m / (2 HOLD_PHASE_RAD).
    let autopilot_hz = series_at_least(wm / (2.0 * HOLD_PHASE_RAD), MIN_AUTOPILOT_HZ, 1.0);
    // 2 pi (5/12) (w_a dt)^2 <= phi  =>  f >= w_a / sqrt(phi / (2 pi 5/12)).
    let per_cycle = |dt: f64| 2.0 * std::f64::consts::PI * (5.0 / 12.0) * (wa * dt).powi(2);
    let need =
        wa / (INTEGRATION_PHASE_PER_CYCLE_RAD / (2.0 * std::f64::consts::PI * 5.0 / 12.0)).sqrt();
    let integration_hz = series_at_least(need, MIN_INTEGRATION_HZ, autopilot_hz);
    if integration_hz > MAX_INTEGRATION_HZ {
        return Err(AircraftError::Invalid(format!(
            "the aircraft's fastest mode of {wa:.1} rad/s needs an integration rate of \
             {integration_hz} Hz, above the harness's {MAX_INTEGRATION_HZ} Hz"
        )));
    }
    Ok(SampleRates {
        integration_hz,
        autopilot_hz,
        design_pole_rad_s: wm,
        aircraft_pole_rad_s: wa,
        hold_phase_deg: (wm / autopilot_hz / 2.0).to_degrees(),
        integration_phase_per_cycle_deg: per_cycle(1.0 / integration_hz).to_degrees(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_dynamics_get_the_papers_rates() {
        // Q_d's short period, s^2 + 13.69 s + 416.7: |p| = sqrt(416.7).
        let w = 416.7_f64.sqrt();
        let z = 13.69 / (2.0 * w);
        let p = Complex64::new(-z * w, w * (1.0 - z * z).sqrt());
        let r = sample_rates(&[p, p.conj()], &[p, p.conj()]).unwrap();
        assert_eq!(r.autopilot_hz, 200.0);
        assert_eq!(r.integration_hz, 1000.0);
        // 20.41 * 0.005 / 2 rad = 2.92 deg; 2 pi (5/12) (0.02041)^2 = 0.0625 deg.
        assert!((r.hold_phase_deg - 2.924).abs() < 1e-3, "{r:?}");
        assert!(
            (r.integration_phase_per_cycle_deg - 0.0625).abs() < 1e-3,
            "{r:?}"
        );
    }

    #[test]
    fn the_series_steps_and_keeps_the_integration_a_multiple() {
        assert_eq!(series_at_least(76.0, 10.0, 1.0), 100.0);
        assert_eq!(series_at_least(101.0, 10.0, 1.0), 200.0);
        // 500 is not a multiple of 200: 1000.
        assert_eq!(series_at_least(310.0, 100.0, 200.0), 1000.0);
        assert_eq!(series_at_least(310.0, 100.0, 100.0), 500.0);
        assert_eq!(series_at_least(3.0, 100.0, 50.0), 100.0);
        let slow = Complex64::new(-1.0, 2.0);
        let r = sample_rates(&[slow], &[slow]).unwrap();
        assert_eq!((r.autopilot_hz, r.integration_hz), (50.0, 100.0));
        assert!(sample_rates(&[], &[]).is_err());
    }
}
