//! The plant interface the flight loop drives, its measurements and the
//! envelope that ends a flight.

use super::{Atmosphere, FlightError};

/// What a plant reports after each step, relative to its trim point where
/// stated. Quantities a plant does not model are `NaN` (the linear plant has
/// no airspeed, alpha or altitude dynamics); envelope checks skip them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Body pitch rate, rad/s (trim value is zero in level flight).
    pub q_rad_s: f64,
    /// Pitch angle relative to the trim pitch angle, rad.
    pub theta_rad: f64,
    /// True airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Angle of attack (absolute, not relative to trim), rad.
    pub alpha_rad: f64,
    /// Altitude above ground level, m.
    pub altitude_agl_m: f64,
    /// Symmetric elevon deflection relative to trim, normalised (what the
    /// surfaces do after the command path).
    pub elevon_deflection_norm: f64,
}

/// The trim point a plant was reset to.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlantTrim {
    /// Trim elevon command (absolute), normalised.
    pub elevon_norm: f64,
    /// Trim pitch angle, rad.
    pub theta_rad: f64,
    /// Trim angle of attack, rad (`NaN` for the linear plant).
    pub alpha_rad: f64,
    /// Trim true airspeed, m/s (`NaN` for the linear plant).
    pub airspeed_m_s: f64,
    /// Trim throttle, 0..1 (`NaN` for the linear plant).
    pub throttle_norm: f64,
    /// The trim in the frame of the plant's input command `u` (the
    /// aircraft's trim times the vehicle's command sign; the
    /// autopilot's absolute command is `command_trim_norm + u`).
    pub command_trim_norm: f64,
    /// The range of the absolute command `command_trim_norm + u` in which
    /// the surface moves, in the same frame (the FCS summer's `[-1, 1]`,
    /// or the aircraft's measured range, mirrored by a command sign of
    /// -1): the autopilot's limiter keeps its command inside it.
    pub command_range_norm: (f64, f64),
}

/// Why a flight ended early.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum FailureReason {
    /// A state or the command became NaN or infinite.
    NonFinite,
    /// The plant (JSBSim) reported an error while stepping.
    PlantError {
        /// The plant's message.
        message: String,
    },
    /// Angle of attack beyond the stall limit.
    Stall {
        /// Angle of attack at failure, rad.
        alpha_rad: f64,
    },
    /// Airspeed below the limit.
    LowAirspeed {
        /// Airspeed at failure, m/s.
        airspeed_m_s: f64,
    },
    /// Altitude above ground below the limit (ground contact).
    Ground {
        /// Altitude above ground at failure, m.
        altitude_agl_m: f64,
    },
    /// Pitch angle relative to trim beyond the limit.
    ThetaRunaway {
        /// Pitch angle relative to trim at failure, rad.
        theta_rad: f64,
    },
    /// Pitch rate beyond the limit.
    PitchRateRunaway {
        /// Pitch rate at failure, rad/s.
        q_rad_s: f64,
    },
    /// The command stayed saturated (loss of control authority, a limit
    /// cycle of an unstable loop).
    SustainedSaturation {
        /// Saturated fraction (filtered) at failure.
        fraction: f64,
    },
}

impl std::fmt::Display for FailureReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FailureReason::NonFinite => write!(f, "non-finite state"),
            FailureReason::PlantError { message } => write!(f, "plant error: {message}"),
            FailureReason::Stall { alpha_rad } => {
                write!(f, "stall (alpha {:.1} deg)", alpha_rad.to_degrees())
            }
            FailureReason::LowAirspeed { airspeed_m_s } => {
                write!(f, "airspeed {airspeed_m_s:.2} m/s below limit")
            }
            FailureReason::Ground { altitude_agl_m } => {
                write!(f, "ground contact (altitude {altitude_agl_m:.1} m AGL)")
            }
            FailureReason::ThetaRunaway { theta_rad } => {
                write!(
                    f,
                    "pitch runaway ({:.1} deg from trim)",
                    theta_rad.to_degrees()
                )
            }
            FailureReason::PitchRateRunaway { q_rad_s } => {
                write!(f, "pitch-rate runaway ({:.1} deg/s)", q_rad_s.to_degrees())
            }
            FailureReason::SustainedSaturation { fraction } => {
                write!(
                    f,
                    "sustained saturation ({:.0} % of the last second)",
                    fraction * 100.0
                )
            }
        }
    }
}

/// A failed flight: why and when.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlightFailure {
    /// Simulation time of the failure, s.
    pub t_s: f64,
    /// Why.
    #[serde(flatten)]
    pub reason: FailureReason,
}

impl std::fmt::Display for FlightFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} at t = {:.3} s", self.reason, self.t_s)
    }
}

/// Limits that end a flight as failed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeLimits {
    /// Largest angle of attack, rad (stall).
    pub alpha_max_rad: f64,
    /// Smallest angle of attack, rad (negative stall).
    pub alpha_min_rad: f64,
    /// Smallest true airspeed, m/s.
    pub airspeed_min_m_s: f64,
    /// Smallest altitude above ground, m.
    pub altitude_min_agl_m: f64,
    /// Largest |pitch angle - trim pitch angle|, rad.
    pub theta_max_rad: f64,
    /// Largest |pitch rate|, rad/s.
    pub q_max_rad_s: f64,
    /// Largest saturated fraction of the command, filtered by a first-order
    /// lag of time constant [`EnvelopeLimits::saturation_window_s`].
    pub saturation_fraction_max: f64,
    /// Time constant of the saturation filter, s.
    pub saturation_window_s: f64,
}

impl Default for EnvelopeLimits {
    /// Defaults for the flying wing (the JSBSim plant replaces the alpha and
    /// airspeed limits by the aircraft's envelope):
    /// - alpha in [-12, 16] deg, airspeed >= 9 m/s, altitude >= 2 m AGL;
    /// - |theta - theta_trim| <= 70 deg: the paper's step is 30 deg and its
    ///   overshoot a few percent, so 70 deg is a runaway, not a manoeuvre;
    /// - |q| <= 6 rad/s: the saturated command gives at most about
    ///   1.62 * 1.85 = 3 rad/s on `Q_d` (DC gain times the peak of its step
    ///   response), so more is a divergence;
    /// - saturated fraction <= 0.8 with a 2 s filter: the filter reaches 0.8
    ///   after 3.2 s of uninterrupted saturation, longer than any stable
    ///   saturated manoeuvre seen on `Q_d` (1.3 s for the paper's step with
    ///   the elevon limited to 0.2), while the bang-bang limit cycle of an
    ///   unstable loop keeps it there.
    fn default() -> Self {
        Self {
            alpha_max_rad: 16f64.to_radians(),
            alpha_min_rad: -12f64.to_radians(),
            airspeed_min_m_s: 9.0,
            altitude_min_agl_m: 2.0,
            theta_max_rad: 70f64.to_radians(),
            q_max_rad_s: 6.0,
            saturation_fraction_max: 0.8,
            saturation_window_s: 2.0,
        }
    }
}

impl EnvelopeLimits {
    /// No limit at all (a linear reference flight, which has no stall, no
    /// ground and no speed to lose): only a non-finite pitch rate or angle
    /// still ends the flight.
    pub fn unlimited() -> Self {
        Self {
            alpha_max_rad: f64::INFINITY,
            alpha_min_rad: f64::NEG_INFINITY,
            airspeed_min_m_s: f64::NEG_INFINITY,
            altitude_min_agl_m: f64::NEG_INFINITY,
            theta_max_rad: f64::INFINITY,
            q_max_rad_s: f64::INFINITY,
            saturation_fraction_max: f64::INFINITY,
            ..Self::default()
        }
    }

    /// Checks a measurement against the limits (the saturation check is the
    /// flight loop's). `NaN` fields the plant does not model are skipped;
    /// `NaN` in pitch rate or pitch angle is a failure.
    #[inline]
    pub fn check(&self, m: &Measurement) -> Option<FailureReason> {
        if !(m.q_rad_s.is_finite() && m.theta_rad.is_finite()) {
            return Some(FailureReason::NonFinite);
        }
        if m.alpha_rad > self.alpha_max_rad || m.alpha_rad < self.alpha_min_rad {
            return Some(FailureReason::Stall {
                alpha_rad: m.alpha_rad,
            });
        }
        if m.airspeed_m_s < self.airspeed_min_m_s {
            return Some(FailureReason::LowAirspeed {
                airspeed_m_s: m.airspeed_m_s,
            });
        }
        if m.altitude_agl_m < self.altitude_min_agl_m {
            return Some(FailureReason::Ground {
                altitude_agl_m: m.altitude_agl_m,
            });
        }
        if m.theta_rad.abs() > self.theta_max_rad {
            return Some(FailureReason::ThetaRunaway {
                theta_rad: m.theta_rad,
            });
        }
        if m.q_rad_s.abs() > self.q_max_rad_s {
            return Some(FailureReason::PitchRateRunaway { q_rad_s: m.q_rad_s });
        }
        None
    }
}

/// A plant the flight loop can fly: the linear `Q_d` model or the JSBSim
/// aircraft. The command is the *perturbation* of the normalised elevon
/// command about trim, at the plant input (after the loop break).
pub trait Plant {
    /// A short name for tables ("linear", "jsbsim-identified", ...).
    fn name(&self) -> &str;

    /// The fixed integration step, s.
    fn dt_s(&self) -> f64;

    /// Returns the plant to its trim point with the given atmosphere and
    /// clears the command path.
    ///
    /// # Errors
    /// [`FlightError`] when the plant cannot be trimmed or set up.
    fn reset(&mut self, atmosphere: &Atmosphere) -> Result<PlantTrim, FlightError>;

    /// Advances one step with `elevon_norm` (perturbation about trim) held
    /// over the step. No allocation, no property lookup by name.
    ///
    /// # Errors
    /// [`FlightError`] when the plant fails while stepping (the flight loop
    /// turns it into a failed flight).
    fn step(&mut self, elevon_norm: f64) -> Result<(), FlightError>;

    /// The current measurement.
    fn measure(&self) -> Measurement;

    /// The plant's envelope (the default limits, or the aircraft's).
    fn envelope(&self) -> EnvelopeLimits {
        EnvelopeLimits::default()
    }

    /// The linear lag between the plant input and the surface limit, if
    /// the plant has one (the JSBSim plant under the physical hypothesis);
    /// the flight loop hands it to the autopilot's limiter
    /// ([`crate::autopilot::Autopilot::set_command_path`]). Default `None`.
    fn command_path_lag(&self) -> Option<&crate::lti::TransferFunction> {
        None
    }

    /// Largest excess, since the last reset, of the surface command over the
    /// aircraft's surface limit that the aircraft clipped (`|trim + u| - 1`,
    /// normalised; 0 when it never clipped, and for a plant without a surface
    /// limit, the default).
    fn surface_overrun_norm(&self) -> f64 {
        0.0
    }

    /// Whether the plant clipped the surface command since the last call
    /// (or the reset): the command summed with the trim beyond the range
    /// in which the surface moves (the FCS summer's +-1, or the surface's
    /// measured range, [`crate::flight::JsbsimConfig`]'s aircraft). The
    /// flight loop asks once per autopilot tick and records it in
    /// [`crate::flight::Trace::surface_clipped`]: a clip behind the loop
    /// break that the autopilot's limiter cannot see. Default `false` (a
    /// plant without a surface limit).
    fn take_surface_clip(&mut self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unlimited_envelope_ends_only_a_non_finite_flight() {
        let lim = EnvelopeLimits::unlimited();
        let wild = Measurement {
            q_rad_s: 1e6,
            theta_rad: -1e6,
            airspeed_m_s: -1e3,
            alpha_rad: 1e3,
            altitude_agl_m: -1e6,
            elevon_deflection_norm: 1e3,
        };
        assert_eq!(lim.check(&wild), None);
        let lost = Measurement {
            q_rad_s: f64::NAN,
            ..wild
        };
        assert_eq!(lim.check(&lost), Some(FailureReason::NonFinite));
        // The default limits end the same wild flight.
        assert!(EnvelopeLimits::default().check(&wild).is_some());
    }

    #[test]
    fn envelope_skips_unmodelled_fields() {
        let lim = EnvelopeLimits::default();
        let m = Measurement {
            q_rad_s: 0.1,
            theta_rad: 0.2,
            airspeed_m_s: f64::NAN,
            alpha_rad: f64::NAN,
            altitude_agl_m: f64::NAN,
            elevon_deflection_norm: 0.0,
        };
        assert_eq!(lim.check(&m), None);
        let bad = Measurement {
            theta_rad: 2.0,
            ..m
        };
        assert!(matches!(
            lim.check(&bad),
            Some(FailureReason::ThetaRunaway { .. })
        ));
        let nan = Measurement {
            q_rad_s: f64::NAN,
            ..m
        };
        assert_eq!(lim.check(&nan), Some(FailureReason::NonFinite));
    }
}
