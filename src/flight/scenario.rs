//! Flight scenarios: the pitch-angle reference, the paper's disturbances and
//! the atmosphere.
//!
//! Ref: [Paper, sec. 6]: "the pitch angle reference is a step of amplitude
//! pi/6 rads, the disturbance eta is a step with amplitude -0.05 rad/s (at time
//! 3.5 s), and the disturbance rho is a step with amplitude -0.2 pi/6 rads (at
//! time 4.5 s)".

use std::f64::consts::PI;

use super::FlightError;

/// Longest flight a scenario may ask for (s).
pub const MAX_SCENARIO_DURATION_S: f64 = 3600.0;

/// The pitch-angle reference, relative to the trim attitude.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum Reference {
    /// Hold the trim attitude.
    Hold,
    /// A step of `amplitude_rad` at `t_s`.
    Step {
        /// Step amplitude, rad.
        amplitude_rad: f64,
        /// Step time, s.
        t_s: f64,
    },
    /// `+amplitude_rad` over `[t_s, t_s + half_period_s)`, `-amplitude_rad`
    /// over the next `half_period_s`, then zero.
    Doublet {
        /// Doublet amplitude, rad.
        amplitude_rad: f64,
        /// Start time, s.
        t_s: f64,
        /// Duration of each half, s.
        half_period_s: f64,
    },
}

impl Reference {
    /// The reference at time `t_s`.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        match *self {
            Reference::Hold => 0.0,
            Reference::Step {
                amplitude_rad,
                t_s: t0,
            } => {
                if t_s >= t0 {
                    amplitude_rad
                } else {
                    0.0
                }
            }
            Reference::Doublet {
                amplitude_rad,
                t_s: t0,
                half_period_s,
            } => {
                if t_s < t0 || t_s >= t0 + 2.0 * half_period_s {
                    0.0
                } else if t_s < t0 + half_period_s {
                    amplitude_rad
                } else {
                    -amplitude_rad
                }
            }
        }
    }

    /// The amplitude of the step (the normalising value of the Table 2
    /// metrics); `None` for a hold or a doublet.
    pub fn step_amplitude_rad(&self) -> Option<f64> {
        match *self {
            Reference::Step { amplitude_rad, .. } => Some(amplitude_rad),
            _ => None,
        }
    }
}

/// A step disturbance of `amplitude` (rad/s for eta, rad for rho) at `t_s`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepDisturbance {
    /// Amplitude (rad/s for eta, rad for rho).
    pub amplitude: f64,
    /// Time of the step, s.
    pub t_s: f64,
}

impl StepDisturbance {
    /// The disturbance at time `t_s`.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        if t_s >= self.t_s {
            self.amplitude
        } else {
            0.0
        }
    }

    /// Its integral from 0 to `t_s` (a ramp after the onset).
    #[inline]
    pub fn integral(&self, t_s: f64) -> f64 {
        if t_s >= self.t_s {
            self.amplitude * (t_s - self.t_s)
        } else {
            0.0
        }
    }
}

/// How the paper's disturbances eta and rho act on a flight.
///
/// The paper defines them on its linear model as output disturbances; on a
/// real aircraft that reading is a sensor fault (the airframe does not feel
/// it), so a flight can read them either way.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum DisturbanceReading {
    /// The paper's reading, as the design module's linear simulation: eta is
    /// added to the measured pitch rate and, integrated, to the measured
    /// pitch angle, rho to the measured pitch angle (`q_out = q + eta`,
    /// `theta_out = theta + int eta dt + rho`). The loop regulates
    /// `theta_out`; on JSBSim the aircraft itself pitches away by
    /// `-int eta dt`.
    #[default]
    #[value(help = "added to the measured q and theta (the paper's reading)")]
    Sensor,
    /// Input-equivalent moments felt by the airframe, added at the plant
    /// input (the loop-break point, ahead of the command-path delay), with
    /// `G0 = Q_d(0)`, the identified model's pitch rate per unit elevon:
    ///
    /// ```text
    /// eta -> a step of eta / G0 at t_eta (its steady pitch rate on Q_d is eta)
    /// rho -> a pulse of rho / (G0 T_rho) over [t_rho, t_rho + T_rho),
    ///        T_rho = RHO_PULSE_S (its area rho / G0 turns Q_d's pitch angle
    ///        by exactly rho: theta(inf) = G0 * area, final-value theorem)
    /// ```
    ///
    /// The measurements are not modified: the loop regulates, and Table 2
    /// measures, the aircraft's own pitch angle.
    #[value(help = "input-equivalent moments the airframe feels, at the plant input")]
    Input,
}

/// Duration of the input-equivalent rho pulse, s ([`DisturbanceReading::Input`]):
/// 0.2 s, about one and a half short-period time constants of `Q_d`
/// (`2 / 13.69 = 0.146` s), short enough to act as an attitude kick and long
/// enough to keep the pulse (`-0.32` for the paper's rho) inside the elevon's
/// authority.
pub const RHO_PULSE_S: f64 = 0.2;

crate::names::named_enum! {
    DisturbanceReading: "disturbance reading" {
        Sensor => "sensor",
        Input => "input",
    }
}

/// The input-equivalent disturbance of a scenario at the plant input,
/// normalised elevon ([`DisturbanceReading::Input`]), resolved once per flight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputDisturbance {
    /// eta's step: amplitude `eta / G0` and onset.
    eta: Option<StepDisturbance>,
    /// rho's pulse: amplitude `rho / (G0 T_rho)` and onset.
    rho: Option<StepDisturbance>,
}

impl InputDisturbance {
    /// The input equivalents of `scenario`'s eta and rho for a model with
    /// pitch-rate DC gain `g0_rad_s_per_norm` (`Q_d(0)`).
    ///
    /// # Errors
    /// [`FlightError::Invalid`] when the gain is zero or not finite.
    pub fn new(scenario: &Scenario, g0_rad_s_per_norm: f64) -> Result<Self, FlightError> {
        if !(g0_rad_s_per_norm.is_finite() && g0_rad_s_per_norm != 0.0) {
            return Err(FlightError::Invalid(format!(
                "scenario {}: the input-equivalent disturbance needs a finite non-zero Q_d(0), got {g0_rad_s_per_norm}",
                scenario.name
            )));
        }
        Ok(Self {
            eta: scenario.eta.map(|d| StepDisturbance {
                amplitude: d.amplitude / g0_rad_s_per_norm,
                t_s: d.t_s,
            }),
            rho: scenario.rho.map(|d| StepDisturbance {
                amplitude: d.amplitude / (g0_rad_s_per_norm * RHO_PULSE_S),
                t_s: d.t_s,
            }),
        })
    }

    /// The disturbance at the plant input at time `t_s`, normalised elevon.
    #[inline]
    pub fn value(&self, t_s: f64) -> f64 {
        let eta = self.eta.map_or(0.0, |d| d.value(t_s));
        let rho = self.rho.map_or(0.0, |d| {
            if t_s >= d.t_s && t_s < d.t_s + RHO_PULSE_S {
                d.amplitude
            } else {
                0.0
            }
        });
        eta + rho
    }
}

/// JSBSim's continuous turbulence models (`atmosphere/turb-type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModel {
    /// MIL-F-8785C / MIL-HDBK-1797 Dryden spectra (`turb-type` 3).
    Milspec,
    /// Dryden spectra discretised with Tustin's method (`turb-type` 4).
    Tustin,
}

/// Continuous turbulence through JSBSim's own model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Turbulence {
    /// Which of JSBSim's spectra.
    pub model: TurbulenceModel,
    /// Wind speed at 20 ft above ground, m/s (sets the low-altitude
    /// intensities).
    pub windspeed_20ft_m_s: f64,
    /// Probability-of-exceedance index of the high-altitude intensities,
    /// 0 (off) to 7 (1e-6, severe); 3 is about "moderate".
    pub severity: u8,
}

/// A discrete "1 - cos" gust through JSBSim's cosine-gust model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gust {
    /// Start time, s.
    pub t_s: f64,
    /// Ramp-up time, s.
    pub rise_s: f64,
    /// Time at full magnitude, s.
    pub hold_s: f64,
    /// Ramp-down time, s.
    pub fall_s: f64,
    /// Vertical gust velocity in the local frame, m/s, positive down.
    pub down_m_s: f64,
}

impl Gust {
    /// The gust of the `turbulence` scenario and of a campaign's
    /// `gust_m_s` dispersion: from 2 s, 0.25 s up, 0.5 s at `down_m_s`,
    /// 0.25 s down (1.0 s in all, inside every scenario's 6 s).
    pub const fn standard(down_m_s: f64) -> Self {
        Gust {
            t_s: 2.0,
            rise_s: 0.25,
            hold_s: 0.5,
            fall_s: 0.25,
            down_m_s,
        }
    }
}

/// The atmosphere of a flight (JSBSim plant only; the linear plant has no
/// wind input and ignores it).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Atmosphere {
    /// Steady wind, north/east/down, m/s.
    pub wind_ned_m_s: [f64; 3],
    /// Continuous turbulence.
    pub turbulence: Option<Turbulence>,
    /// A discrete gust.
    pub gust: Option<Gust>,
}

impl Atmosphere {
    /// Whether anything is set.
    pub fn is_calm(&self) -> bool {
        self.wind_ned_m_s == [0.0; 3] && self.turbulence.is_none() && self.gust.is_none()
    }
}

/// A flight scenario.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (for files and tables).
    pub name: String,
    /// Flight duration, s.
    pub duration_s: f64,
    /// Pitch-angle reference relative to trim.
    pub reference: Reference,
    /// Paper's eta: pitch-rate output disturbance, rad/s (added to q and,
    /// integrated, to theta; see [`super::fly_with`]).
    pub eta: Option<StepDisturbance>,
    /// Paper's rho: pitch-angle output disturbance, rad.
    pub rho: Option<StepDisturbance>,
    /// How eta and rho act (default: the paper's sensor reading).
    #[serde(default)]
    pub disturbance: DisturbanceReading,
    /// Atmosphere (JSBSim only).
    pub atmosphere: Atmosphere,
    /// An identification manoeuvre added to the command at the plant input
    /// (the loop-break point), sampled at the autopilot tick and held
    /// ([`crate::identify::Excitation`]; issue 25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub excitation: Option<crate::identify::Excitation>,
}

/// The built-in scenarios.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ScenarioKind {
    /// [Paper, sec. 6]: pi/6 step at 0 s, eta = -0.05 rad/s at 3.5 s,
    /// rho = -0.2 pi/6 rad at 4.5 s; 10 s.
    Paper,
    /// The paper's step without disturbances (the Table 2 tracking run); 10 s.
    PaperStep,
    /// 0.05 rad step, no disturbance, small enough for the linear regime; 6 s.
    Small,
    /// 0.1 rad doublet of 1 s halves starting at 0.5 s; 6 s.
    Doublet,
    /// Attitude hold in JSBSim's Milspec turbulence (5 m/s at 20 ft,
    /// severity 3) with a 2 m/s vertical 1-cos gust at 2 s; 10 s.
    Turbulence,
}

crate::names::named_enum! {
    ScenarioKind: "scenario" {
        Paper => "paper",
        PaperStep => "paper-step",
        Small => "small",
        Doublet => "doublet",
        Turbulence => "turbulence",
    }
}

impl ScenarioKind {
    /// Time of the scenario's last event (s): the reference step or the end
    /// of the doublet, the disturbance onsets, the end of its gust.
    pub fn last_event_s(self) -> f64 {
        let s = self.scenario();
        let reference_s = match s.reference {
            Reference::Hold => 0.0,
            Reference::Step { t_s, .. } => t_s,
            Reference::Doublet {
                t_s, half_period_s, ..
            } => t_s + 2.0 * half_period_s,
        };
        let gust_s = s
            .atmosphere
            .gust
            .map(|g| g.t_s + g.rise_s + g.hold_s + g.fall_s);
        [s.eta.map(|d| d.t_s), s.rho.map(|d| d.t_s), gust_s]
            .into_iter()
            .flatten()
            .fold(reference_s, f64::max)
    }

    /// The scenario.
    pub fn scenario(self) -> Scenario {
        let paper_step = Reference::Step {
            amplitude_rad: PI / 6.0,
            t_s: 0.0,
        };
        let base = |duration_s, reference| Scenario {
            name: self.id().to_string(),
            duration_s,
            reference,
            eta: None,
            rho: None,
            disturbance: DisturbanceReading::Sensor,
            atmosphere: Atmosphere::default(),
            excitation: None,
        };
        match self {
            ScenarioKind::Paper => Scenario {
                eta: Some(StepDisturbance {
                    amplitude: -0.05,
                    t_s: 3.5,
                }),
                rho: Some(StepDisturbance {
                    amplitude: -0.2 * PI / 6.0,
                    t_s: 4.5,
                }),
                ..base(10.0, paper_step)
            },
            ScenarioKind::PaperStep => base(10.0, paper_step),
            ScenarioKind::Small => base(
                6.0,
                Reference::Step {
                    amplitude_rad: 0.05,
                    t_s: 0.0,
                },
            ),
            ScenarioKind::Doublet => base(
                6.0,
                Reference::Doublet {
                    amplitude_rad: 0.1,
                    t_s: 0.5,
                    half_period_s: 1.0,
                },
            ),
            ScenarioKind::Turbulence => Scenario {
                atmosphere: Atmosphere {
                    wind_ned_m_s: [0.0; 3],
                    turbulence: Some(Turbulence {
                        model: TurbulenceModel::Milspec,
                        windspeed_20ft_m_s: 5.0,
                        severity: 3,
                    }),
                    gust: Some(Gust::standard(-2.0)),
                },
                ..base(10.0, Reference::Hold)
            },
        }
    }
}

impl Scenario {
    /// Checks the scenario.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] naming the field for a non-positive or
    /// non-finite duration, non-finite amplitudes, or a turbulence severity
    /// above 7.
    pub fn validate(&self) -> Result<(), FlightError> {
        if !(self.duration_s.is_finite()
            && self.duration_s > 0.0
            && self.duration_s <= MAX_SCENARIO_DURATION_S)
        {
            return Err(FlightError::Invalid(format!(
                "scenario {}: duration_s must be in (0, {MAX_SCENARIO_DURATION_S}], got {}",
                self.name, self.duration_s
            )));
        }
        let finite = |what: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(FlightError::Invalid(format!(
                    "scenario {}: {what} must be finite, got {v}",
                    self.name
                )))
            }
        };
        match self.reference {
            Reference::Hold => {}
            Reference::Step { amplitude_rad, t_s } => {
                finite("reference.amplitude_rad", amplitude_rad)?;
                finite("reference.t_s", t_s)?;
            }
            Reference::Doublet {
                amplitude_rad,
                t_s,
                half_period_s,
            } => {
                finite("reference.amplitude_rad", amplitude_rad)?;
                finite("reference.t_s", t_s)?;
                finite("reference.half_period_s", half_period_s)?;
            }
        }
        for (what, d) in [("eta", self.eta), ("rho", self.rho)] {
            if let Some(d) = d {
                finite(&format!("{what}.amplitude"), d.amplitude)?;
                finite(&format!("{what}.t_s"), d.t_s)?;
            }
        }
        if let Some(e) = &self.excitation {
            e.validate()
                .map_err(|e| FlightError::Invalid(format!("scenario {}: {e}", self.name)))?;
        }
        if let Some(t) = self.atmosphere.turbulence {
            if t.severity > 7 {
                return Err(FlightError::Invalid(format!(
                    "scenario {}: atmosphere.turbulence.severity must be 0..=7, got {}",
                    self.name, t.severity
                )));
            }
            finite(
                "atmosphere.turbulence.windspeed_20ft_m_s",
                t.windspeed_20ft_m_s,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_are_valid_and_named() {
        for k in ScenarioKind::ALL {
            let s = k.scenario();
            s.validate().unwrap();
            assert_eq!(k.id().parse::<ScenarioKind>().unwrap(), k);
        }
        assert!("nope".parse::<ScenarioKind>().is_err());
    }

    #[test]
    fn doublet_shape() {
        let r = ScenarioKind::Doublet.scenario().reference;
        assert_eq!(r.value(0.4), 0.0);
        assert_eq!(r.value(0.5), 0.1);
        assert_eq!(r.value(1.6), -0.1);
        assert_eq!(r.value(2.6), 0.0);
    }
}
