//! The JSBSim plant: the flying wing matched to `Q_d` under either plant
//! hypothesis, trimmed at a speed, behind the harness's command path.
//!
//! # Command path (plant input to airframe)
//! ```text
//! u_p ─► transport delay tau (default 0.0632 s) ─► [physical: all-pass lag] ─► x k_e ─► fcs/elevator-cmd-norm
//! ```
//! The trim elevon stays on `fcs/pitch-trim-cmd-norm`; the aircraft's FCS
//! sums and clips the two at +-1. The surface limit thus sits after the
//! delay and the lag: the plant hands its lag to the autopilot
//! ([`Plant::command_path_lag`]), whose limiter then keeps the lag's output,
//! not only its input, inside +-1 about trim; the plant records what the
//! aircraft still clipped unseen ([`Plant::surface_overrun_norm`]). The delay is a [`DelayLine`] at the JSBSim
//! step (step-average of the fractional part); the physical hypothesis's lag
//! is [`crate::aircraft::command_path_lag`] discretised exactly (ZOH) at the
//! same step; `k_e` is the elevon-effectiveness dispersion (1 nominal), a
//! scale of the elevon perturbation about trim, i.e. of the elevon's lift and
//! moment derivatives (the trim deflection is not re-trimmed).
//!
//! # An existing aircraft
//! [`AircraftSource::Existing`] flies a vehicle's `[aircraft]` (a model of
//! JSBSim's catalogue or the user's) instead of a matched wing: loaded with
//! its engines running and trimmed at the vehicle's altitude
//! ([`crate::aircraft::existing`]), commanded through its own pitch command
//! property with the vehicle's command sign (`command_sign * k_e * u`: a
//! conventional elevator's positive command pitches the nose down, and the
//! vehicle's model is the negated linearisation, [`crate::vehicle::derive`]),
//! the trim on `fcs/pitch-trim-cmd-norm` as for the wing. It has one
//! hypothesis (identified: no command-path lag), its surface position is
//! not measured where it has no `fcs/pitch-sum-norm` (NaN in the trace),
//! its stall floor is three quarters of the vehicle's lowest speed, and it
//! refuses mass dispersions (its mass is spread over point masses and
//! tanks of its own files).
//!
//! # Mass, `Iyy` and CG dispersions
//! [`JsbsimConfig::mass`] flies a dispersed copy of the aircraft files
//! (emptywt, `Iyy` and CG x rewritten, the aerodynamic reference point kept
//! at the nominal CG; see [`crate::aircraft::dispersion`]), written once at
//! construction; the trim is re-solved for it.
//!
//! # Throttle
//! [`ThrottleMode::HoldTrim`] keeps the trim throttle (the paper's model is
//! a constant-speed one, so a pitch-up step slowly bleeds speed);
//! [`ThrottleMode::AirspeedHold`] closes a PI loop on true airspeed:
//! `throttle = throttle_trim + kp (V_trim - V) + ki int (V_trim - V) dt`,
//! clipped to [0, 1] with conditional integration, run at 200 Hz.
//!
//! # Atmosphere
//! Steady wind, JSBSim's Milspec/Tustin (Dryden) turbulence and its
//! 1-cos gust, through JSBSim's own `atmosphere/...` properties, set at
//! reset; the gust is triggered at its start time from the step loop through
//! a cached handle. `simulation/randomseed` is set from the plant's seed at
//! each reset: a fresh plant with the same seed flies the same turbulence
//! (tested), but JSBSim keeps its turbulence generator and filter state
//! across `RunIC`, so a *reused* plant continues the realisation instead of
//! repeating it.

use std::path::PathBuf;

use crate::aircraft::matching::ShortPeriodTarget;
use crate::aircraft::{self, PlantHypothesis, TrimOptions, TrimPoint};
use crate::fdm::{Fdm, Handle};
use crate::lti::{DiscreteBlock, TransferFunction};

use super::scenario::TurbulenceModel;
use super::trim_cache::{self, ConditionKey};
use super::{Atmosphere, DelayLine, EnvelopeLimits, FlightError, Measurement, Plant, PlantTrim};
use crate::profile::Phase;

/// The pitch surface's normalised position (trim included): the matched
/// wing's summer. JSBSim's own `fcs/elevator-pos-norm` always exists but is
/// written only by an FCS that outputs to it (the c172x's actuator writes
/// `fcs/elevator-pos-rad` only, and the norm reads 0), so an aircraft
/// without the summer reports the deflection as not measured (NaN).
pub const PITCH_SUM_NORM: &str = "fcs/pitch-sum-norm";

/// Integration rates a [`JsbsimPlant`] accepts (Hz, inclusive).
pub const JSBSIM_RATE_RANGE_HZ: (f64, f64) = (100.0, 20_000.0);

/// Which throttle law the JSBSim plant flies (the law's name, as a
/// campaign spec's `[flight] throttle` and `fly --throttle` give it; the
/// linear plant has none). [`ThrottleMode`] is the law configured, with
/// its gains.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ThrottleLaw {
    /// Throttle held at its trim value (a constant-thrust flight, as the
    /// identified model's experiment).
    #[default]
    HoldTrim,
    /// The PI airspeed hold on the throttle (see the module docs).
    AirspeedHold,
}

crate::names::named_enum! {
    ThrottleLaw: "throttle law" {
        HoldTrim => "hold-trim",
        AirspeedHold => "airspeed-hold",
    }
}

impl ThrottleLaw {
    /// The law with its default gains ([`ThrottleMode::airspeed_hold`]).
    pub fn mode(self) -> ThrottleMode {
        match self {
            ThrottleLaw::HoldTrim => ThrottleMode::HoldTrim,
            ThrottleLaw::AirspeedHold => ThrottleMode::airspeed_hold(),
        }
    }
}

/// The throttle law of the JSBSim plant as configured: a [`ThrottleLaw`]
/// with its gains.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, tag = "mode", rename_all = "kebab-case")]
pub enum ThrottleMode {
    /// Throttle held at its trim value.
    #[default]
    HoldTrim,
    /// PI airspeed hold on the throttle (see the module docs).
    AirspeedHold {
        /// Proportional gain, throttle per m/s.
        kp_per_m_s: f64,
        /// Integral gain, throttle per m.
        ki_per_m: f64,
    },
}

impl ThrottleMode {
    /// The airspeed hold with the default gains `kp = 1 /(m/s)` and
    /// `ki = 1 /m` (PI zero at 1 rad/s, above the 0.74 rad/s phugoid, below
    /// the 2-40 rad/s band): on the paper's 30 deg pitch step at 18 m/s it
    /// keeps the airspeed within 0.5 m/s (`kp = 0.1` lets it sag by 3 m/s,
    /// 30 % of dynamic pressure), and without it the step stalls the wing
    /// (a 30 deg climb at trim throttle decelerates at about g sin 30 deg).
    pub fn airspeed_hold() -> Self {
        ThrottleMode::AirspeedHold {
            kp_per_m_s: 1.0,
            ki_per_m: 1.0,
        }
    }

    /// The law's name.
    pub fn law(self) -> ThrottleLaw {
        match self {
            ThrottleMode::HoldTrim => ThrottleLaw::HoldTrim,
            ThrottleMode::AirspeedHold { .. } => ThrottleLaw::AirspeedHold,
        }
    }
}

/// The aircraft files a [`JsbsimPlant`] flies, and what they were matched
/// to (which fixes the physical hypothesis's command-path lag and the
/// speeds the aircraft trims at).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum AircraftSource {
    /// The paper's two aircraft ([`aircraft::aircraft_root`]), matched to
    /// `Q_d` of eq. (1), envelope [`aircraft::ENVELOPE_M_S`].
    #[default]
    Paper,
    /// An existing JSBSim aircraft: the vehicle's `[aircraft]` (a model of
    /// JSBSim's catalogue or the user's), trimmed at the vehicle's altitude,
    /// commanded through its own pitch command property with the
    /// vehicle's command sign (see the module docs).
    Existing {
        /// The model and its pitch command property.
        aircraft: aircraft::existing::ExistingAircraft,
        /// Trim altitude above sea level, m.
        altitude_m: f64,
        /// The flown command is `command_sign * u` (+1 or -1).
        command_sign: f64,
        /// The FCS's command-to-surface lag, rad/s, which FGLinearization
        /// bypasses ([`JsbsimPlant::linearisation`] puts it in series).
        surface_lag_rad_s: Option<f64>,
        /// The range of the summed command (trim + pitch command) in which
        /// the surface moves, measured by `derive-model` (`None`: the FCS
        /// summer's `[-1, 1]`).
        surface_range_norm: Option<(f64, f64)>,
        /// The vehicle's envelope, m/s (inclusive).
        envelope_m_s: (f64, f64),
    },
    /// A vehicle's matched aircraft ([`crate::vehicle::matched_aircraft`]).
    Matched {
        /// The JSBSim root holding `aircraft/<model>/`.
        root: PathBuf,
        /// The vehicle's identified short period (its zero is the one the
        /// physical hypothesis's lag explains).
        target: ShortPeriodTarget,
        /// The identified airframe's command-path element, where the
        /// airframe alone does not realise the model
        /// ([`crate::aircraft::sizing`]).
        element: Option<TransferFunction>,
        /// The vehicle's envelope, m/s (inclusive).
        envelope_m_s: (f64, f64),
    },
}

impl AircraftSource {
    /// The JSBSim root holding `aircraft/<model>/`.
    pub fn root(&self) -> PathBuf {
        match self {
            AircraftSource::Paper => aircraft::aircraft_root(),
            AircraftSource::Matched { root, .. } => root.clone(),
            AircraftSource::Existing { aircraft, .. } => aircraft.location.paths.root.clone(),
        }
    }

    /// The property the flown command is written to: the existing
    /// aircraft's pitch command, the wings' `fcs/elevator-cmd-norm`.
    pub fn pitch_command(&self) -> &str {
        match self {
            AircraftSource::Existing { aircraft, .. } => &aircraft.pitch_command,
            _ => crate::fdm::props::ELEVATOR_CMD_NORM,
        }
    }

    /// The sign of the flown command (`-1` where the vehicle's model is
    /// the negated linearisation of a conventional elevator).
    pub fn command_sign(&self) -> f64 {
        match self {
            AircraftSource::Existing { command_sign, .. } => *command_sign,
            _ => 1.0,
        }
    }

    /// The command-path lag of `hypothesis` ([`aircraft::command_path_lag_for`]).
    ///
    /// # Errors
    /// As [`aircraft::command_path_lag_for`] (the physical hypothesis of a
    /// model without a right-half-plane zero).
    pub fn lag(
        &self,
        hypothesis: PlantHypothesis,
    ) -> Result<Option<TransferFunction>, aircraft::AircraftError> {
        match self {
            AircraftSource::Paper => aircraft::command_path_lag(hypothesis),
            AircraftSource::Matched {
                element: Some(e), ..
            } if hypothesis == PlantHypothesis::Identified => Ok(Some(e.clone())),
            AircraftSource::Matched { target, .. } => {
                aircraft::command_path_lag_for(target, hypothesis)
            }
            AircraftSource::Existing { aircraft: a, .. } => match hypothesis {
                PlantHypothesis::Identified => Ok(None),
                PlantHypothesis::Physical => Err(aircraft::AircraftError::Invalid(format!(
                    "the existing aircraft {} is flown as it is: it has no physical hypothesis \
                     (no command-path lag is added to it)",
                    a.model()
                ))),
            },
        }
    }

    /// The range of the summed command (trim + pitch command) in which the
    /// surface moves: an existing aircraft's measured one, else the FCS
    /// summer's `[-1, 1]`.
    pub fn surface_range_norm(&self) -> (f64, f64) {
        match self {
            AircraftSource::Existing {
                surface_range_norm: Some(r),
                ..
            } => *r,
            _ => (-1.0, 1.0),
        }
    }

    /// The speeds the aircraft trims at, m/s.
    pub fn envelope_m_s(&self) -> (f64, f64) {
        match self {
            AircraftSource::Paper => aircraft::ENVELOPE_M_S,
            AircraftSource::Matched { envelope_m_s, .. }
            | AircraftSource::Existing { envelope_m_s, .. } => *envelope_m_s,
        }
    }
}

/// Configuration of a [`JsbsimPlant`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JsbsimConfig {
    /// Plant hypothesis (which airframe, which lag).
    #[serde(with = "hypothesis_serde")]
    pub hypothesis: PlantHypothesis,
    /// Trim true airspeed, m/s (default: the aircraft's nominal 18 m/s).
    pub speed_m_s: f64,
    /// Transport delay of the command path, s (default 0.0632, eq. (1)).
    pub delay_s: f64,
    /// JSBSim integration rate, Hz (default 1000).
    pub rate_hz: f64,
    /// Throttle law.
    pub throttle: ThrottleMode,
    /// Elevon-effectiveness scale (1 nominal).
    pub elevon_effectiveness: f64,
    /// Mass, `Iyy` and CG dispersion (default zero: the nominal aircraft
    /// files). A non-zero one flies a dispersed copy of the aircraft
    /// ([`aircraft::dispersion`]); the trim and [`JsbsimPlant::linearisation`]
    /// are at the dispersed condition.
    pub mass: aircraft::MassDispersion,
    /// Seed of JSBSim's random generator (turbulence).
    pub seed: u64,
    /// The aircraft files (default: the paper's; not serialised: a folder
    /// of this machine).
    #[serde(skip)]
    pub aircraft: AircraftSource,
}

mod hypothesis_serde {
    use crate::aircraft::PlantHypothesis;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(h: &PlantHypothesis, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(h.id())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<PlantHypothesis, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

impl JsbsimConfig {
    /// The key of this configuration's trim condition in the shared cache
    /// ([`trim_cache`]): what changes the trim (the aircraft files, by
    /// their SHA-256, the aircraft source, the hypothesis, speed, rate and
    /// the mass, Iyy and CG dispersion), not the delay or the loop.
    ///
    /// # Errors
    /// [`FlightError::Aircraft`] when the files cannot be read (a fault of
    /// the environment, as a failed load is).
    pub fn condition_key(&self) -> Result<ConditionKey, FlightError> {
        let files_sha256 = match &self.aircraft {
            AircraftSource::Existing { aircraft: a, .. } => {
                aircraft::model_files_sha256(&a.location.paths, a.model())?
            }
            source => aircraft::files_sha256(&source.root(), &[self.hypothesis])?,
        };
        let m = &self.mass;
        Ok(ConditionKey::new(
            files_sha256,
            // Debug prints every float in its shortest round-trip form: the
            // text is the value.
            &format!("{:?}", self.aircraft),
            self.hypothesis,
            [
                self.speed_m_s.to_bits(),
                self.rate_hz.to_bits(),
                m.mass_pct.to_bits(),
                m.iyy_pct.to_bits(),
                m.cg_pct_mac.to_bits(),
            ],
        ))
    }
}

impl Default for JsbsimConfig {
    fn default() -> Self {
        Self {
            hypothesis: PlantHypothesis::Identified,
            speed_m_s: aircraft::NOMINAL_SPEED_M_S,
            delay_s: crate::design::models::QD_DELAY_S,
            rate_hz: aircraft::DEFAULT_RATE_HZ,
            throttle: ThrottleMode::HoldTrim,
            elevon_effectiveness: 1.0,
            mass: aircraft::MassDispersion::default(),
            seed: 0,
            aircraft: AircraftSource::Paper,
        }
    }
}

/// The most RunIC passes a reset makes after the first while the
/// accelerations still move ([`Plant::reset`]; two or three suffice on the
/// aircraft measured).
const RESET_PASSES_MAX: usize = 8;

/// Handles used every step and at every reset (looked up once).
struct Handles {
    /// Each fuel tank's contents and their value at the trim
    /// (`propulsion/tank[i]/contents-lbs`): the engines burn fuel in every
    /// flight and `RunIC` keeps the tanks as they are, so the reset writes
    /// them back.
    tanks: Vec<(Handle, f64)>,
    /// The propellers' rpm and blade angle at the trim: the reset starts
    /// every engine afresh ([`crate::fdm::Fdm::reset_engines`]) with its
    /// propeller there, so no engine state of one flight reaches the next.
    propellers: crate::fdm::PropellerStates,
    /// `aero/alphadot-rad_sec` and `accelerations/qdot-rad_sec2`: the reset
    /// repeats its last pass until they repeat to the bit.
    settled: [Handle; 2],
    ic_vt: Handle,
    ic_alpha: Handle,
    ic_gamma: Handle,
    /// [`aircraft::IC_ZERO_PROPERTIES`].
    ic_zero: Vec<Handle>,
    /// [`aircraft::ZERO_COMMAND_PROPERTIES`].
    zero_cmds: Vec<Handle>,
    elevator_cmd: Handle,
    /// The lateral trim's controls and bank angle ([`TrimPoint::lateral`]).
    lateral: aircraft::LateralHandles,
    pitch_trim: Handle,
    throttles: Vec<Handle>,
    q: Handle,
    theta: Handle,
    vt: Handle,
    alpha: Handle,
    h_agl: Handle,
    /// [`PITCH_SUM_NORM`], where the aircraft has it.
    pitch_sum: Option<Handle>,
    gust_start: Option<Handle>,
}

/// Reset-time property names of the atmosphere (JSBSim's FGWinds).
mod atmo {
    pub const WIND_N: &str = "atmosphere/wind-north-fps";
    pub const WIND_E: &str = "atmosphere/wind-east-fps";
    pub const WIND_D: &str = "atmosphere/wind-down-fps";
    pub const TURB_TYPE: &str = "atmosphere/turb-type";
    pub const MILSPEC_W20: &str = "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps";
    pub const MILSPEC_SEVERITY: &str = "atmosphere/turbulence/milspec/severity";
    pub const GUST_RISE: &str = "atmosphere/cosine-gust/startup-duration-sec";
    pub const GUST_HOLD: &str = "atmosphere/cosine-gust/steady-duration-sec";
    pub const GUST_FALL: &str = "atmosphere/cosine-gust/end-duration-sec";
    pub const GUST_MAG: &str = "atmosphere/cosine-gust/magnitude-ft_sec";
    pub const GUST_FRAME: &str = "atmosphere/cosine-gust/frame";
    pub const GUST_X: &str = "atmosphere/cosine-gust/X-velocity-ft_sec";
    pub const GUST_Y: &str = "atmosphere/cosine-gust/Y-velocity-ft_sec";
    pub const GUST_Z: &str = "atmosphere/cosine-gust/Z-velocity-ft_sec";
    pub const GUST_START: &str = "atmosphere/cosine-gust/start";
    pub const SEED: &str = "simulation/randomseed";
}

/// The JSBSim aircraft as a [`Plant`] (see the module docs).
pub struct JsbsimPlant {
    name: String,
    cfg: JsbsimConfig,
    fdm: Fdm,
    dt_s: f64,
    trim: TrimPoint,
    h: Handles,
    delay: DelayLine,
    lag: Option<DiscreteBlock>,
    /// The lag's transfer function (for the autopilot's surface limit).
    lag_tf: Option<crate::lti::TransferFunction>,
    /// `max(|trim + u| - 1)` since the reset (the FCS summer's clip).
    surface_overrun_norm: f64,
    /// The range of `trim + u` in which the surface moves (the FCS
    /// summer's `[-1, 1]`, or an existing aircraft's measured range).
    surface_range_norm: (f64, f64),
    /// Whether `trim + u` left [`Self::surface_range_norm`] since the last
    /// [`Plant::take_surface_clip`].
    clipped: bool,
    /// The vehicle's command sign ([`AircraftSource::command_sign`]).
    command_sign: f64,
    /// `command_sign * elevon_effectiveness`: the command path's gain.
    command_gain: f64,
    throttle_integral: f64,
    throttle_every: u64,
    gust_at_step: Option<u64>,
    steps: u64,
    envelope: EnvelopeLimits,
}

impl std::fmt::Debug for JsbsimPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JsbsimPlant")
            .field("name", &self.name)
            .field("cfg", &self.cfg)
            .field("trim", &self.trim)
            .finish_non_exhaustive()
    }
}

/// The pitch model `full` (`q` per unit pitch command at the trim) seen
/// through the command path of `cfg`: times the command sign and the
/// elevon effectiveness, behind an existing aircraft's surface lag and the
/// hypothesis's lag `lag`.
fn through_command_path(
    cfg: &JsbsimConfig,
    full: &TransferFunction,
    lag: Option<&TransferFunction>,
) -> Result<TransferFunction, FlightError> {
    let mut g = full.scale(cfg.aircraft.command_sign() * cfg.elevon_effectiveness);
    if let AircraftSource::Existing {
        surface_lag_rad_s: Some(c),
        ..
    } = &cfg.aircraft
    {
        g = g.series(&aircraft::existing::surface_lag(*c)?);
    }
    if let Some(lag) = lag {
        g = g.series(lag);
    }
    Ok(g)
}

/// The command path's delay line and lag, built (and their settings
/// checked) before the aircraft is loaded.
struct CommandPath {
    delay: DelayLine,
    lag: Option<DiscreteBlock>,
    lag_tf: Option<TransferFunction>,
}

impl CommandPath {
    fn new(cfg: &JsbsimConfig) -> Result<Self, FlightError> {
        let dt_s = 1.0 / cfg.rate_hz;
        let delay = DelayLine::new("jsbsim.delay_s", cfg.delay_s, dt_s)?;
        let lag_tf = cfg.aircraft.lag(cfg.hypothesis)?;
        let lag = match &lag_tf {
            Some(tf) => Some(DiscreteBlock::new(tf, dt_s)?),
            None => None,
        };
        Ok(Self { delay, lag, lag_tf })
    }
}

impl JsbsimPlant {
    /// Loads the hypothesis' aircraft, trims it at the configured speed
    /// (level flight) and sets up the command path.
    ///
    /// # Errors
    /// [`FlightError::Invalid`] naming the field for a bad delay, rate,
    /// effectiveness or mass dispersion (`jsbsim.mass.mass_pct` ...); [`FlightError::Aircraft`] when the model cannot be
    /// loaded or trimmed (speed outside the envelope included);
    /// [`FlightError::Fdm`] for a missing property.
    pub fn new(cfg: &JsbsimConfig) -> Result<Self, FlightError> {
        let (path, trim) = Self::solved(cfg)?;
        // The flown executive: a fresh one set at the trim point, the same
        // whether this call or an earlier one solved it (trim_cache).
        let mut fdm = Self::load(cfg)?;
        crate::profile::timed(Phase::Load, || -> Result<(), FlightError> {
            if let AircraftSource::Existing { altitude_m, .. } = &cfg.aircraft {
                fdm.set_by_name(crate::fdm::props::IC_H_SL_FT, *altitude_m)?;
            }
            Ok(aircraft::set_trim_point(&mut fdm, &trim)?)
        })?;
        Self::assemble(cfg, path, fdm, trim)
    }

    /// The trim point a plant of `cfg` flies from ([`Self::new`]): solved
    /// once per trim condition ([`trim_cache`]).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn trim_point_of(cfg: &JsbsimConfig) -> Result<TrimPoint, FlightError> {
        Ok(Self::solved(cfg)?.1)
    }

    /// The configuration checked, its command path, and its trim point
    /// (in that order, the order of their errors).
    fn solved(cfg: &JsbsimConfig) -> Result<(CommandPath, TrimPoint), FlightError> {
        Self::validate(cfg)?;
        let path = CommandPath::new(cfg)?;
        let key = cfg.condition_key()?;
        let trim = trim_cache::trim_point(&key, || {
            let mut fdm = Self::load(cfg)?;
            Self::solve_trim(cfg, &mut fdm)
        })?;
        Ok((path, trim))
    }

    /// JSBSim's linearisation of `cfg`'s aircraft at its trim point, as
    /// [`Self::linearisation`] composes it (`q` per unit command of the
    /// full longitudinal model times the command sign and the elevon
    /// effectiveness, behind the hypothesis's command-path lag, without
    /// the command delay), computed on an executive that has just solved
    /// the trim (never flown) once per trim condition ([`trim_cache`]).
    /// The model is the aircraft as it flies ([`aircraft::linearize_pitch_flown`]:
    /// a propeller's rotor speed is a state, where `FGLinearization` holds
    /// it at its steady speed).
    ///
    /// # Errors
    /// As [`Self::new`] and [`aircraft::linearize_pitch_flown`].
    pub fn trim_linearisation(cfg: &JsbsimConfig) -> Result<TransferFunction, FlightError> {
        let (g, lag) = Self::trim_linearisation_parts(cfg)?;
        Ok(match lag {
            Some(lag) => g.series(&lag),
            None => g,
        })
    }

    /// [`Self::trim_linearisation`] in its two parts: the pitch model
    /// through the command path without the hypothesis's command-path lag,
    /// and that lag (`None` but for the physical hypothesis), which the
    /// plant flies as a discrete block at its step
    /// ([`crate::lti::SampledLoop::with_command_block`] predicts the loop
    /// so).
    ///
    /// # Errors
    /// As [`Self::trim_linearisation`].
    pub fn trim_linearisation_parts(
        cfg: &JsbsimConfig,
    ) -> Result<(TransferFunction, Option<TransferFunction>), FlightError> {
        Self::validate(cfg)?;
        let path = CommandPath::new(cfg)?;
        let key = cfg.condition_key()?;
        let full = trim_cache::pitch_model(&key, || {
            let mut fdm = Self::load(cfg)?;
            let trim = Self::solve_trim(cfg, &mut fdm)?;
            let model = crate::profile::timed(Phase::Linearise, || {
                aircraft::linearize_pitch_flown(&mut fdm, cfg.aircraft.pitch_command())
            })?;
            Ok((trim, model.full))
        })?;
        Ok((through_command_path(cfg, &full, None)?, path.lag_tf))
    }

    /// The executive of `cfg`'s aircraft, loaded at its rate (a dispersed
    /// copy of the files for a mass dispersion).
    fn load(cfg: &JsbsimConfig) -> Result<Fdm, FlightError> {
        crate::profile::timed(Phase::Load, || Self::load_untimed(cfg))
    }

    fn load_untimed(cfg: &JsbsimConfig) -> Result<Fdm, FlightError> {
        Ok(match &cfg.aircraft {
            AircraftSource::Existing { aircraft: a, .. } => {
                if !cfg.mass.is_nominal() {
                    return Err(FlightError::Invalid(format!(
                        "jsbsim.mass: the existing aircraft {} is flown from its own files; mass, \
                         Iyy and CG dispersions are written into the matched wing's files only \
                         (its mass properties are spread over point masses and tanks)",
                        a.model()
                    )));
                }
                a.load(cfg.rate_hz)?
            }
            _ => aircraft::load_dispersed(
                &cfg.aircraft.root(),
                cfg.hypothesis,
                cfg.rate_hz,
                &cfg.mass,
            )?,
        })
    }

    /// Trims the executive `fdm` of [`Self::load`] at `cfg`'s speed (and an
    /// existing aircraft's altitude), level flight.
    fn solve_trim(cfg: &JsbsimConfig, fdm: &mut Fdm) -> Result<TrimPoint, FlightError> {
        crate::profile::timed(Phase::Trim, || Self::solve_trim_untimed(cfg, fdm))
    }

    fn solve_trim_untimed(cfg: &JsbsimConfig, fdm: &mut Fdm) -> Result<TrimPoint, FlightError> {
        Ok(match &cfg.aircraft {
            AircraftSource::Existing {
                aircraft: a,
                altitude_m,
                envelope_m_s,
                ..
            } => a.trim(fdm, cfg.speed_m_s, *altitude_m, *envelope_m_s)?,
            _ => {
                let trim_options = TrimOptions {
                    envelope_m_s: cfg.aircraft.envelope_m_s(),
                    ..TrimOptions::default()
                };
                aircraft::trim_with(fdm, cfg.speed_m_s, 0.0, &trim_options)?
            }
        })
    }

    /// The configuration's checks (rate, effectiveness, throttle gains,
    /// mass dispersion).
    fn validate(cfg: &JsbsimConfig) -> Result<(), FlightError> {
        let (lo, hi) = JSBSIM_RATE_RANGE_HZ;
        if !(cfg.rate_hz.is_finite() && (lo..=hi).contains(&cfg.rate_hz)) {
            return Err(FlightError::Invalid(format!(
                "jsbsim.rate_hz must be in [{lo}, {hi}] Hz, got {}",
                cfg.rate_hz
            )));
        }
        if !(cfg.elevon_effectiveness.is_finite() && cfg.elevon_effectiveness > 0.0) {
            return Err(FlightError::Invalid(format!(
                "jsbsim.elevon_effectiveness must be positive, got {}",
                cfg.elevon_effectiveness
            )));
        }
        if let ThrottleMode::AirspeedHold {
            kp_per_m_s,
            ki_per_m,
        } = cfg.throttle
        {
            if !(kp_per_m_s.is_finite()
                && ki_per_m.is_finite()
                && kp_per_m_s >= 0.0
                && ki_per_m >= 0.0)
            {
                return Err(FlightError::Invalid(format!(
                    "jsbsim.throttle: airspeed-hold gains must be finite and >= 0, got kp {kp_per_m_s}, ki {ki_per_m}"
                )));
            }
        }
        cfg.mass
            .validate("jsbsim.mass")
            .map_err(|e| FlightError::Invalid(e.to_string()))?;
        Ok(())
    }

    /// The plant around an executive set at its trim point.
    fn assemble(
        cfg: &JsbsimConfig,
        path: CommandPath,
        mut fdm: Fdm,
        trim: TrimPoint,
    ) -> Result<Self, FlightError> {
        let dt_s = 1.0 / cfg.rate_hz;
        let propellers = fdm.propeller_states()?;
        fdm.save_ic()?;
        let CommandPath { delay, lag, lag_tf } = path;
        let hn = |n: &str| fdm.handle(n);
        let throttles = crate::aircraft::throttle_handles(&fdm)?;
        let mut tanks = Vec::new();
        for i in 0.. {
            let n = format!("propulsion/tank[{i}]/contents-lbs");
            if !fdm.has_property(&n) {
                break;
            }
            let h = hn(&n)?;
            let at_trim = fdm.get(&h)?;
            tanks.push((h, at_trim));
        }
        let h = Handles {
            tanks,
            propellers,
            settled: [
                hn("aero/alphadot-rad_sec")?,
                hn("accelerations/qdot-rad_sec2")?,
            ],
            ic_vt: hn("ic/vt-fps")?,
            ic_alpha: hn("ic/alpha-rad")?,
            ic_gamma: hn("ic/gamma-rad")?,
            ic_zero: aircraft::IC_ZERO_PROPERTIES
                .iter()
                .map(|n| hn(n))
                .collect::<Result<_, _>>()?,
            zero_cmds: aircraft::ZERO_COMMAND_PROPERTIES
                .iter()
                .map(|n| hn(n))
                .collect::<Result<_, _>>()?,
            elevator_cmd: hn(cfg.aircraft.pitch_command())?,
            lateral: aircraft::LateralHandles::new(&fdm)?,
            pitch_trim: hn(crate::fdm::props::PITCH_TRIM_CMD_NORM)?,
            throttles,
            q: hn(crate::fdm::props::Q_RAD_SEC)?,
            theta: hn(crate::fdm::props::THETA_RAD)?,
            vt: hn(crate::fdm::props::VT_FPS)?,
            alpha: hn(crate::fdm::props::ALPHA_RAD)?,
            h_agl: hn(crate::fdm::props::H_AGL_FT)?,
            pitch_sum: if fdm.has_property(PITCH_SUM_NORM) {
                Some(hn(PITCH_SUM_NORM)?)
            } else {
                None
            },
            gust_start: if fdm.has_property(atmo::GUST_START) {
                Some(hn(atmo::GUST_START)?)
            } else {
                None
            },
        };
        let envelope = EnvelopeLimits {
            // Three quarters of the envelope's low end, for an aircraft of
            // any size and speed class: the paper's 9 m/s below its 12 m/s
            // (its wing stalls near 10 m/s), a matched wing's below the
            // envelope its vehicle states, an existing aircraft's below its
            // vehicle's.
            airspeed_min_m_s: 0.75
                * match &cfg.aircraft {
                    AircraftSource::Existing { envelope_m_s, .. }
                    | AircraftSource::Matched { envelope_m_s, .. } => envelope_m_s.0,
                    AircraftSource::Paper => aircraft::ENVELOPE_M_S.0,
                },
            ..EnvelopeLimits::default()
        };
        Ok(Self {
            name: format!("jsbsim-{}", cfg.hypothesis.id()),
            cfg: cfg.clone(),
            fdm,
            dt_s,
            trim,
            h,
            delay,
            lag,
            lag_tf,
            surface_overrun_norm: 0.0,
            surface_range_norm: cfg.aircraft.surface_range_norm(),
            clipped: false,
            command_sign: cfg.aircraft.command_sign(),
            command_gain: cfg.aircraft.command_sign() * cfg.elevon_effectiveness,
            throttle_integral: 0.0,
            throttle_every: ((0.005 / dt_s).round() as u64).max(1),
            gust_at_step: None,
            steps: 0,
            envelope,
        })
    }

    /// JSBSim's linearisation of this aircraft at this plant's trim point:
    /// `q` per unit elevon command of the full longitudinal model (short
    /// period and phugoid, throttle fixed) times the elevon effectiveness, in
    /// series with the hypothesis' command-path lag, *without* the command
    /// delay (add it with [`crate::lti::TransferFunction::with_delay`]).
    /// Resets the plant to trim first (calm air); a flight afterwards resets
    /// again anyway.
    ///
    /// # Errors
    /// [`FlightError::Aircraft`] from [`aircraft::linearize_pitch`];
    /// [`FlightError::Fdm`] from the reset.
    pub fn linearisation(&mut self) -> Result<crate::lti::TransferFunction, FlightError> {
        self.reset(&Atmosphere::default())?;
        let g = self.linearisation_here()?;
        self.reset(&Atmosphere::default())?;
        Ok(g)
    }

    /// The same as [`Self::linearisation`] at the executive's present state,
    /// without the resets: right after [`Self::new`] that is the trim point
    /// as the trim left it (the campaign's linearisation of a run's plant).
    /// The executive is left perturbed; a flight resets it anyway.
    ///
    /// # Errors
    /// As [`Self::linearisation`].
    pub fn linearisation_at_construction(
        &mut self,
    ) -> Result<crate::lti::TransferFunction, FlightError> {
        if self.steps != 0 {
            return Err(FlightError::Invalid(
                "linearisation_at_construction: the plant has flown since it was built".into(),
            ));
        }
        self.linearisation_here()
    }

    fn linearisation_here(&mut self) -> Result<crate::lti::TransferFunction, FlightError> {
        let model = crate::profile::timed(Phase::Linearise, || {
            aircraft::linearize_pitch_flown(&mut self.fdm, self.cfg.aircraft.pitch_command())
        })?;
        through_command_path(&self.cfg, &model.full, self.lag_tf.as_ref())
    }

    /// The trim point found at construction.
    pub fn trim_point(&self) -> &TrimPoint {
        &self.trim
    }

    /// The configuration.
    pub fn config(&self) -> &JsbsimConfig {
        &self.cfg
    }

    /// The executive (for benchmarks and diagnostics; do not step it
    /// behind the plant's back during a flight).
    pub fn fdm_mut(&mut self) -> &mut Fdm {
        &mut self.fdm
    }

    /// The bits of the quantities the reset settles ([`Handles::settled`]).
    fn reset_fingerprint(&self) -> Result<[u64; 2], FlightError> {
        let [a, q] = &self.h.settled;
        Ok([self.fdm.get(a)?.to_bits(), self.fdm.get(q)?.to_bits()])
    }

    fn set_atmosphere(&mut self, a: &Atmosphere) -> Result<(), FlightError> {
        let f = &mut self.fdm;
        if f.has_property(atmo::SEED) {
            f.set_by_name(atmo::SEED, self.cfg.seed as f64)?;
        }
        f.set_by_name(atmo::WIND_N, a.wind_ned_m_s[0])?;
        f.set_by_name(atmo::WIND_E, a.wind_ned_m_s[1])?;
        f.set_by_name(atmo::WIND_D, a.wind_ned_m_s[2])?;
        match a.turbulence {
            Some(t) if t.severity > 0 || t.windspeed_20ft_m_s > 0.0 => {
                let code = match t.model {
                    TurbulenceModel::Milspec => 3.0,
                    TurbulenceModel::Tustin => 4.0,
                };
                f.set_by_name(atmo::TURB_TYPE, code)?;
                f.set_by_name(atmo::MILSPEC_W20, t.windspeed_20ft_m_s)?;
                f.set_by_name(atmo::MILSPEC_SEVERITY, f64::from(t.severity))?;
            }
            _ => {
                if f.has_property(atmo::TURB_TYPE) {
                    f.set_by_name(atmo::TURB_TYPE, 0.0)?;
                }
            }
        }
        self.gust_at_step = None;
        if let Some(g) = a.gust {
            if self.h.gust_start.is_none() {
                return Err(FlightError::Invalid(format!(
                    "scenario gust: this JSBSim build has no {}",
                    atmo::GUST_START
                )));
            }
            f.set_by_name(atmo::GUST_RISE, g.rise_s)?;
            f.set_by_name(atmo::GUST_HOLD, g.hold_s)?;
            f.set_by_name(atmo::GUST_FALL, g.fall_s)?;
            f.set_by_name(atmo::GUST_MAG, g.down_m_s.abs())?;
            // Frame 3: local NED; the direction is a unit vector.
            f.set_by_name(atmo::GUST_FRAME, 3.0)?;
            f.set_by_name(atmo::GUST_X, 0.0)?;
            f.set_by_name(atmo::GUST_Y, 0.0)?;
            f.set_by_name(atmo::GUST_Z, g.down_m_s.signum())?;
            self.gust_at_step = Some((g.t_s / self.dt_s).round().max(0.0) as u64);
        }
        Ok(())
    }
}

impl Plant for JsbsimPlant {
    fn name(&self) -> &str {
        &self.name
    }

    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn reset(&mut self, atmosphere: &Atmosphere) -> Result<PlantTrim, FlightError> {
        let t = self.trim;
        // The fuel as it was at the trim (a flight's burn would make every
        // later probe lighter: its margins would depend on the flights
        // before it); the mass properties follow in RunIC.
        for (h, contents) in &self.h.tanks {
            self.fdm.set(h, *contents)?;
        }
        // The initial conditions as the trim left them, so that the
        // settings below reach the same values to the bit whatever flew.
        self.fdm.restore_ic()?;
        self.fdm.set(&self.h.ic_vt, t.speed_m_s)?;
        self.fdm.set(&self.h.ic_alpha, t.alpha_rad)?;
        self.fdm.set(&self.h.ic_gamma, t.gamma_rad)?;
        for z in self.h.ic_zero.iter().chain(&self.h.zero_cmds) {
            self.fdm.set(z, 0.0)?;
        }
        // The lateral trim (an existing aircraft's; zero for the wing).
        self.h.lateral.set(&mut self.fdm, &t.lateral)?;
        self.fdm.set(&self.h.elevator_cmd, 0.0)?;
        self.fdm.set(&self.h.pitch_trim, t.elevon_norm)?;
        for th in &self.h.throttles {
            self.fdm.set(th, t.throttle_norm)?;
        }
        self.set_atmosphere(atmosphere)?;
        self.fdm.run_ic()?;
        // The engines as JSBSim starts them, propellers at the trim's rpm
        // and pitch: a turbine's spools, a piston's manifold, a propeller's
        // speed left by the last flight would otherwise seed the steady
        // state below, which converges to JSBSim's tolerance, not to the
        // bit, from wherever it starts.
        self.fdm.reset_engines(&self.h.propellers)?;
        self.fdm.propulsion_steady_state()?;
        // Then RunIC and the steady state again until the accelerations
        // repeat to the bit: JSBSim's auxiliary model computes alpha-dot
        // (the aero tables' CL/Cm alpha-dot terms) from the accelerations
        // of the pass before, so the first RunIC after a flight evaluates
        // the trim state with the flight's last alpha-dot (7e-3 ft/s^2 of
        // u-dot on the paper's wing, 7e-7 rad/s in a second flight's q with
        // one RunIC), and each further pass shrinks what is left (on the
        // T-37, 1e-16 rad/s^2 of alpha-dot after two) until it is gone.
        let mut last = self.reset_fingerprint()?;
        for _ in 0..RESET_PASSES_MAX {
            self.fdm.run_ic()?;
            self.fdm.propulsion_steady_state()?;
            let now = self.reset_fingerprint()?;
            if now == last {
                break;
            }
            last = now;
        }
        self.delay.reset();
        if let Some(l) = &mut self.lag {
            l.reset();
        }
        self.throttle_integral = 0.0;
        self.surface_overrun_norm = 0.0;
        self.clipped = false;
        self.steps = 0;
        // The surface range in the command's frame: `u` reaches the FCS
        // as `command_sign * u` (the effectiveness dispersion is the
        // plant's own, unseen by the limiter: its clip is reported).
        let (lo, hi) = self.surface_range_norm;
        let command_range_norm = if self.command_sign < 0.0 {
            (-hi, -lo)
        } else {
            (lo, hi)
        };
        Ok(PlantTrim {
            elevon_norm: t.elevon_norm,
            theta_rad: t.theta_rad,
            alpha_rad: t.alpha_rad,
            airspeed_m_s: t.speed_m_s,
            throttle_norm: t.throttle_norm,
            command_trim_norm: self.command_sign * t.elevon_norm,
            command_range_norm,
        })
    }

    #[inline]
    fn step(&mut self, elevon_norm: f64) -> Result<(), FlightError> {
        let delayed = self.delay.push(elevon_norm);
        let lagged = match &mut self.lag {
            Some(l) => l.step(delayed),
            None => delayed,
        };
        let u = self.command_gain * lagged;
        // fcs/pitch-sum-norm clips trim + u at +-1 (the aircraft files; an
        // existing aircraft's FCS sums and clips its command and trim alike,
        // and its surface may stop inside that: its measured range).
        let total = self.trim.elevon_norm + u;
        let (lo, hi) = self.surface_range_norm;
        let over = (lo - total).max(total - hi);
        if over > self.surface_overrun_norm {
            self.surface_overrun_norm = over;
        }
        self.clipped |= over > 0.0;
        if let ThrottleMode::AirspeedHold {
            kp_per_m_s,
            ki_per_m,
        } = self.cfg.throttle
        {
            // The PI runs every `throttle_every` steps (200 Hz): its zero is
            // at 1 rad/s, and two property writes and a read per JSBSim step
            // would cost more than the whole autopilot.
            if self.steps.is_multiple_of(self.throttle_every) {
                let h = self.throttle_every as f64 * self.dt_s;
                let e = self.trim.speed_m_s - self.fdm.get(&self.h.vt)?;
                let raw = self.trim.throttle_norm
                    + kp_per_m_s * e
                    + ki_per_m * (self.throttle_integral + e * h);
                let thr = raw.clamp(0.0, 1.0);
                // Conditional integration: hold the integral while clipped
                // in the direction of the error.
                if thr == raw || (raw > 1.0 && e < 0.0) || (raw < 0.0 && e > 0.0) {
                    self.throttle_integral += e * h;
                }
                for th in &self.h.throttles {
                    self.fdm.set(th, thr)?;
                }
            }
        }
        if self.gust_at_step == Some(self.steps) {
            if let Some(g) = &self.h.gust_start {
                self.fdm.set(g, 1.0)?;
            }
        }
        // The command written and the step run in one native call (every
        // input of the step is set before it: the order of the writes does
        // not matter).
        self.fdm.set_and_step(&self.h.elevator_cmd, u)?;
        self.steps += 1;
        Ok(())
    }

    #[inline]
    fn measure(&self) -> Measurement {
        // A read error here can only be a non-finite state (the handles were
        // checked at construction): report NaN, the envelope ends the flight.
        let h = &self.h;
        // One native call for the whole measurement; a failed read (a
        // non-finite value) falls back to reading each field on its own.
        let batch = match &h.pitch_sum {
            Some(p) => self
                .fdm
                .get_many([&h.q, &h.theta, &h.vt, &h.alpha, &h.h_agl, p]),
            None => self
                .fdm
                .get_many([&h.q, &h.theta, &h.vt, &h.alpha, &h.h_agl])
                .map(|[q, th, vt, a, agl]| [q, th, vt, a, agl, f64::NAN]),
        };
        let [q, theta, vt, alpha, agl, pitch_sum] = batch.unwrap_or_else(|_| {
            let g = |h: &Handle| self.fdm.get(h).unwrap_or(f64::NAN);
            [
                g(&h.q),
                g(&h.theta),
                g(&h.vt),
                g(&h.alpha),
                g(&h.h_agl),
                h.pitch_sum.as_ref().map_or(f64::NAN, g),
            ]
        });
        Measurement {
            q_rad_s: q,
            theta_rad: theta - self.trim.theta_rad,
            airspeed_m_s: vt,
            alpha_rad: alpha,
            altitude_agl_m: agl,
            elevon_deflection_norm: if h.pitch_sum.is_some() {
                self.command_sign * (pitch_sum - self.trim.elevon_norm)
            } else {
                f64::NAN
            },
        }
    }

    fn envelope(&self) -> EnvelopeLimits {
        self.envelope
    }

    fn command_path_lag(&self) -> Option<&crate::lti::TransferFunction> {
        self.lag_tf.as_ref()
    }

    fn surface_overrun_norm(&self) -> f64 {
        self.surface_overrun_norm
    }

    fn take_surface_clip(&mut self) -> bool {
        std::mem::take(&mut self.clipped)
    }
}
