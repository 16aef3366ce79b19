//! An existing JSBSim aircraft (a model of JSBSim's catalogue or a user's,
//! [`super::catalogue`]) at a flight condition: loaded with its engines
//! running, its pitch command checked, trimmed at a speed and altitude, and
//! linearised from the pitch command to the pitch rate.
//!
//! ```text
//! ExistingAircraft --load--> Fdm --trim (JSBSim's, else Newton)--> TrimPoint
//!                                --pitch authority (q' per unit command, checked)
//!                                --FGLinearization--> PitchModel (pitch command -> q)
//! ```
//!
//! # Engines
//! The executive starts with every engine running (the initial conditions
//! say so, as a reset file's `<running>-1</running>` does), so that each
//! `RunIC` of the trims starts them again: JSBSim's `InitRunning` for
//! piston (magnetos on, mixture full), turbine and electric engines. The
//! load then has the executive lean, after every `RunIC`, each piston
//! engine whose mixture the model does not control itself, for best power
//! at the altitude ([`Fdm::lean_piston_engines`], [`crate::fdm::mixture`]:
//! full rich at altitude gives JSBSim's piston engine a mixture too rich to
//! burn). The trim then finds the throttle of level flight
//! ([`super::trim`]).
//!
//! # Host properties
//! Models written for FlightGear read properties FlightGear provides
//! (`/sim/model/pushback/position-norm`, `/controls/engines/engine/throttle`,
//! `systems/radar/range`, `fcs/flaps-pos-deg` of a missing flap system):
//! standalone, JSBSim's first `RunIC` stops on the first that does not
//! exist. The load creates each at 0 (no pushback, no radar, flaps up), as
//! FlightGear's property tree holds them before anything sets them.
//!
//! # Landing gear
//! JSBSim starts every model with its gear down (`gear/gear-cmd-norm` and
//! `gear/gear-pos-norm` at 1), and a retractable gear's drag and pitching
//! moment are in the aerodynamics of most models that have one: the load
//! sets both to [`GEAR_UP`] for a model with a retractable unit
//! ([`crate::fdm::files::has_retractable_gear`]), as the aircraft cruises.
//! A fixed gear is left as it is.
//!
//! # Propellers
//! Every propeller lever is set full forward (`fcs/advance-cmd-norm[i]` =
//! [`PROPELLER_ADVANCE`], the pilot's setting for climb and high power):
//! a constant-speed propeller's governor holds
//! `minrpm + (maxrpm - minrpm) advance` (JSBSim's `FGPropeller`), and at JSBSim's default of 0 it
//! would govern the engine to its propeller's minimum rpm (the c310 and
//! the c182 at 700 rpm at cruise: the c310 then cannot hold 60 m/s at full
//! throttle). JSBSim's steady-state marcher cannot converge that governor,
//! so the harness holds each constant-speed propeller at the blade angle
//! the governor would hold ([`crate::fdm::governor`]). Fixed-pitch
//! propellers ignore the lever.
//!
//! # The pitch command
//! The property must exist (JSBSim's `HasNode`), and the pitch rate must
//! respond to it: at the trim point, `d q'/d command` (the FCS in trim mode,
//! so actuators pass their input), by differences over
//! [`AUTHORITY_STEP`] (5 % of the unit command: a property with no effect
//! shows JSBSim's evaluation noise, a few 1e-6 rad/s^2, divided by the
//! step, which a 1e-4 step would blow up to a few 1e-2), must be at least
//! [`MIN_PITCH_AUTHORITY_RAD_S2`] per unit command in magnitude. The
//! trim carries the pitch trim on `fcs/pitch-trim-cmd-norm` (as JSBSim's
//! own trim does) with the command at 0, so the command is the
//! perturbation about trim.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use super::catalogue::ModelLocation;
use super::linear::{command_derivatives_with_step, linearize_pitch_command};
use super::trim::{trim_with, TrimOptions, TrimPoint};
use super::{AircraftError, PitchModel};
use crate::fdm::{props, Fdm};

/// Least `|d q'/d command|` accepted, rad/s^2 per unit command: ten times
/// JSBSim's trim tolerance on `q'` (1e-4 rad/s^2), so a full unit of
/// command that moves `q'` less than that has no pitch authority.
pub const MIN_PITCH_AUTHORITY_RAD_S2: f64 = 1e-3;

/// Command step of the pitch-authority check (module docs).
pub const AUTHORITY_STEP: f64 = 0.05;

/// The pitch surface's position property the actuator measurement reads
/// (JSBSim's conventional elevator; the aerodynamics read it).
pub const SURFACE_POSITION: &str = "fcs/elevator-pos-rad";
/// Command step of the actuator measurement (normalised: large against a
/// hysteresis such as the c172x's 0.05 rad, small against the +-1 clip).
pub const SURFACE_STEP: f64 = 0.5;
/// Length of the actuator measurement, s.
pub const SURFACE_WINDOW_S: f64 = 1.0;
/// Rate of the return ramp that measures the hysteresis, per second of
/// the normalised command.
pub const HYSTERESIS_RAMP_PER_S: f64 = 0.25;
/// Largest command reversal the return ramp tries (normalised).
pub const HYSTERESIS_MAX: f64 = 0.4;
/// The summed command (trim plus command) beyond which the surface range
/// measurement looks for the surface's limits: three times the FCS
/// summer's usual clip.
pub const RANGE_FAR: f64 = 3.0;
/// Resolution of the surface range (normalised command).
pub const RANGE_TOL: f64 = 1e-6;
/// Longest settling of one trial of the surface range measurement, s.
pub const RANGE_SETTLE_MAX_S: f64 = 5.0;
/// Command reversal after which the surface counts as moved back
/// (normalised: the surface's motion for this much command).
const HYSTERESIS_DETECT: f64 = 1e-4;
/// Command ramped on after the surface moved back, to measure its slope.
const HYSTERESIS_SLOPE_SPAN: f64 = 0.05;

/// The pitch command's path to the surface with the FCS running, which
/// FGLinearization's trim-mode FCS bypasses: a step of [`SURFACE_STEP`]
/// from trim, the surface position [`SURFACE_POSITION`] read every step for
/// [`SURFACE_WINDOW_S`].
///
/// # Method
/// With `r_k = (p_end - p_k) / (p_end - p_0)` the part of the step still to
/// come, a first-order lag `C/(s + C)` gives `r_(k+1) / r_k = e^(-C dt)`
/// whatever dead band or hysteresis offset precedes it, so `C` is the
/// median of `-ln(r_(k+1)/r_k)/dt` over the samples with `0.1 < r < 0.8`;
/// a surface that has followed within the first step (`r_0 < 0.01`) has no
/// lag. The dead time is the time to `r < 0.98` (a hysteresis shows as
/// one; it is reported, not modelled: it is a nonlinearity).
///
/// # Hysteresis
/// From the settled step the command ramps back at
/// [`HYSTERESIS_RAMP_PER_S`]; the reversal `d` at which the surface has
/// moved back by what `HYSTERESIS_DETECT` of command moves it, less the
/// lag's trail of the ramp (`rate / C`), one sample's ramp and the
/// detection threshold, is the
/// hysteresis band in command units (zero when that is negative: a surface
/// that follows at once). The surface's slope over the next
/// `HYSTERESIS_SLOPE_SPAN` of ramp gives the band in radians. A band
/// wider than [`HYSTERESIS_MAX`] is reported as that bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SurfaceResponse {
    /// The first-order lag's corner, rad/s (`None`: the surface follows
    /// within one integration step).
    pub lag_rad_s: Option<f64>,
    /// The surface's steady change for the step, rad.
    pub change_rad: f64,
    /// Time until the surface has moved 2 % of its change, s.
    pub dead_time_s: f64,
    /// The hysteresis band: how far the command must reverse before the
    /// surface moves back (normalised command; 0: none).
    pub hysteresis_norm: f64,
    /// The same band at the surface, rad.
    pub hysteresis_rad: f64,
    /// The range of the summed command (pitch trim plus pitch command,
    /// normalised) in which the surface moves: beyond it the FCS (its
    /// summer's clip, an actuator's position limit, a range) holds the
    /// surface still ([`ExistingAircraft::surface_range`]).
    pub range_norm: (f64, f64),
}

/// An existing JSBSim aircraft and the property its pitch is commanded by.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExistingAircraft {
    /// Where the model is.
    pub location: ModelLocation,
    /// The pitch command property (normalised, JSBSim's convention: positive
    /// is trailing edge down).
    pub pitch_command: String,
}

/// An existing aircraft trimmed and linearised at one flight condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperatingPoint {
    /// The model's name.
    pub model: String,
    /// The pitch command property.
    pub pitch_command: String,
    /// Altitude above sea level, m.
    pub altitude_m: f64,
    /// The trim (method, residuals).
    pub trim: TrimPoint,
    /// `d q'/d command` at the trim point, rad/s^2 per unit command.
    pub qdot_per_command: f64,
    /// The pitch-command-to-q model of the full longitudinal linearisation.
    pub pitch: PitchModel,
    /// The command's path to the surface with the FCS running (`None`:
    /// the aircraft has no [`SURFACE_POSITION`], or it does not move);
    /// its lag is in [`Self::pitch`]'s `full` model.
    pub surface: Option<SurfaceResponse>,
    /// Wall time of the load, trim and linearisation, s.
    pub elapsed_s: f64,
}

/// The most host properties a load creates (module docs).
pub const MAX_HOST_PROPERTIES: usize = 16;

/// The property a JSBSim error says does not exist
/// (`... The property NAME does not exist`).
fn missing_property(text: &str) -> Option<&str> {
    let rest = &text[text.find("The property ")? + "The property ".len()..];
    let name = &rest[..rest.find(" does not exist")?];
    (!name.is_empty() && !name.contains(char::is_whitespace)).then_some(name)
}

/// The gear command and position every load sets on a model with a
/// retractable gear (module docs): up.
pub const GEAR_UP: f64 = 0.0;

/// The propeller lever every load sets (module docs): full forward.
pub const PROPELLER_ADVANCE: f64 = 1.0;

/// Distinguishes the temporary initial-condition files of one process.
static IC_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The initial conditions every load starts from: all engines running.
/// Speed and altitude are placeholders that the trim overwrites.
const RUNNING_IC: &str = "<?xml version=\"1.0\"?>\n\
<!-- imcpitch: start every engine (the trim sets the flight condition) -->\n\
<initialize name=\"imcpitch-running\">\n\
  <vt unit=\"FT/SEC\">100</vt>\n\
  <altitudeMSL unit=\"FT\">3000</altitudeMSL>\n\
  <running>-1</running>\n\
</initialize>\n";

impl ExistingAircraft {
    /// The model's name.
    pub fn model(&self) -> &str {
        &self.location.model
    }

    /// A fresh executive with the model loaded, every engine running at the
    /// next `RunIC` (module docs) and the integration rate set.
    ///
    /// # Errors
    /// [`AircraftError::Load`] naming the model and folder;
    /// [`AircraftError::Write`] when the temporary initial-condition file
    /// cannot be written; [`AircraftError::Invalid`] for a bad rate;
    /// [`AircraftError::NoPitchCommand`] when the pitch command property
    /// does not exist; [`AircraftError::EngineModel`] for an engine JSBSim
    /// cannot run as the model intends
    /// ([`crate::fdm::files::turbine_driving_a_propeller`]).
    pub fn load(&self, rate_hz: f64) -> Result<Fdm, AircraftError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(AircraftError::Invalid(format!(
                "integration rate {rate_hz} Hz must be finite and positive"
            )));
        }
        let paths = &self.location.paths;
        let wrap = |source| AircraftError::Load {
            model: self.model().to_owned(),
            dir: paths.root.join(&paths.aircraft),
            source,
        };
        if let Some((engine, engine_file, thruster)) =
            crate::fdm::files::turbine_driving_a_propeller(paths, self.model()).map_err(wrap)?
        {
            return Err(AircraftError::EngineModel {
                model: self.model().to_owned(),
                engine,
                engine_file,
                reason: format!(
                    "is a turbine_engine driving a propeller ({}): JSBSim's turbine hands the \
                     propeller its thrust in lbf as its power in ft lbf/s, so the propeller \
                     barely turns and the aircraft has no thrust; a turboprop is a \
                     turboprop_engine, or a turbine_engine with a direct thruster",
                    thruster.display()
                ),
            });
        }
        let mut fdm = Fdm::with_paths(paths).map_err(wrap)?;
        // Before the model: JSBSim's FCS components (actuator lags,
        // filters, integrators) take their step from the executive when
        // they are built and never again; set after the load, the c172x's
        // 60 rad/s elevator actuator ran with JSBSim's default 1/120 s
        // coefficients at every step, a 511 rad/s lag at 1 kHz.
        fdm.set_dt(1.0 / rate_hz).map_err(wrap)?;
        fdm.load_model(self.model()).map_err(wrap)?;
        let ic = std::env::temp_dir().join(format!(
            "imcpitch-running-{}-{}.xml",
            std::process::id(),
            IC_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::write(&ic, RUNNING_IC).map_err(|e| AircraftError::Write {
            path: ic.clone(),
            message: e.to_string(),
        })?;
        let loaded = fdm.load_ic(&ic);
        let _ = std::fs::remove_file(&ic);
        loaded.map_err(wrap)?;
        self.create_host_properties(&mut fdm).map_err(wrap)?;
        for i in 0..16 {
            let lever = format!("fcs/advance-cmd-norm[{i}]");
            if !fdm.has_property(&lever) {
                break;
            }
            fdm.set_by_name(&lever, PROPELLER_ADVANCE).map_err(wrap)?;
        }
        if crate::fdm::files::has_retractable_gear(paths, self.model()).map_err(wrap)? {
            // Gear up (module docs); the position too, for a model whose
            // FCS has no gear system to move it.
            fdm.set_by_name(props::GEAR_CMD_NORM, GEAR_UP)
                .map_err(wrap)?;
            fdm.set_by_name(props::GEAR_POS_NORM, GEAR_UP)
                .map_err(wrap)?;
        }
        let governors =
            crate::fdm::governor::constant_speed_propellers(paths, self.model(), PROPELLER_ADVANCE)
                .map_err(wrap)?;
        fdm.govern_propellers(&governors).map_err(wrap)?;
        fdm.lean_piston_engines().map_err(wrap)?;
        if !fdm.has_property(&self.pitch_command) {
            return Err(AircraftError::NoPitchCommand {
                model: self.model().to_owned(),
                property: self.pitch_command.clone(),
            });
        }
        Ok(fdm)
    }

    /// Creates, at 0, each property the model reads that nothing defines
    /// (module docs, Host properties): runs `RunIC`, and while it fails
    /// naming a property that does not exist, creates that one and runs it
    /// again, at most [`MAX_HOST_PROPERTIES`] times.
    fn create_host_properties(&self, fdm: &mut Fdm) -> Result<(), crate::fdm::FdmError> {
        for _ in 0..MAX_HOST_PROPERTIES {
            match fdm.run_ic() {
                Ok(()) => return Ok(()),
                Err(e) => {
                    let text = e.to_string();
                    let Some(name) = missing_property(&text) else {
                        return Err(e);
                    };
                    fdm.create_host_property(name)?;
                }
            }
        }
        fdm.run_ic()
    }

    /// Trims wings-level flight at `speed_m_s` and `altitude_m` (where
    /// level flight cannot be trimmed, the flight path at full throttle that
    /// holds the speed: [`TrimOptions::full_throttle_path`])
    /// ([`super::trim_with`]: JSBSim's trim, polished or replaced by the
    /// Newton trim), speeds accepted in `envelope_m_s`.
    ///
    /// # Errors
    /// As [`super::trim_with`] ([`AircraftError::TrimFailed`] names the
    /// model and speed); a bad altitude.
    pub fn trim(
        &self,
        fdm: &mut Fdm,
        speed_m_s: f64,
        altitude_m: f64,
        envelope_m_s: (f64, f64),
    ) -> Result<TrimPoint, AircraftError> {
        let opts = TrimOptions {
            envelope_m_s,
            lateral: true,
            full_throttle_path: true,
            ..TrimOptions::default()
        };
        self.trim_with(fdm, speed_m_s, altitude_m, 0.0, &opts)
    }

    /// [`Self::trim`] on the flight-path angle `gamma_rad` with `opts`
    /// (`imcpitch trim`'s `--gamma-deg` and `--newton-only`).
    ///
    /// # Errors
    /// As [`Self::trim`].
    pub fn trim_with(
        &self,
        fdm: &mut Fdm,
        speed_m_s: f64,
        altitude_m: f64,
        gamma_rad: f64,
        opts: &TrimOptions,
    ) -> Result<TrimPoint, AircraftError> {
        if !altitude_m.is_finite() {
            return Err(AircraftError::Invalid(format!(
                "altitude {altitude_m} m is not finite"
            )));
        }
        fdm.set_by_name(props::IC_H_SL_FT, altitude_m)?;
        trim_with(fdm, speed_m_s, gamma_rad, opts)
    }

    /// `d q'/d command` at the current (trimmed) state, rad/s^2 per unit
    /// command (module docs).
    ///
    /// # Errors
    /// [`AircraftError::NoPitchResponse`] below
    /// [`MIN_PITCH_AUTHORITY_RAD_S2`]; wrapper errors.
    pub fn pitch_authority(&self, fdm: &mut Fdm) -> Result<f64, AircraftError> {
        let [_, _, qdot] = command_derivatives_with_step(fdm, &self.pitch_command, AUTHORITY_STEP)?;
        if qdot.is_nan() || qdot.abs() < MIN_PITCH_AUTHORITY_RAD_S2 {
            return Err(AircraftError::NoPitchResponse {
                model: self.model().to_owned(),
                property: self.pitch_command.clone(),
                qdot_per_unit: qdot,
                threshold: MIN_PITCH_AUTHORITY_RAD_S2,
            });
        }
        Ok(qdot)
    }

    /// Loads, trims at `speed_m_s` and `altitude_m`, checks the pitch
    /// authority and linearises from the pitch command to q.
    ///
    /// # Errors
    /// As [`Self::load`], [`Self::trim`], [`Self::pitch_authority`] and
    /// [`super::linearize_pitch`].
    pub fn operating_point(
        &self,
        speed_m_s: f64,
        altitude_m: f64,
        envelope_m_s: (f64, f64),
    ) -> Result<OperatingPoint, AircraftError> {
        let started = std::time::Instant::now();
        let mut fdm = self.load(super::DEFAULT_RATE_HZ)?;
        let trim = self.trim(&mut fdm, speed_m_s, altitude_m, envelope_m_s)?;
        let qdot_per_command = self.pitch_authority(&mut fdm)?;
        let mut pitch = linearize_pitch_command(&mut fdm, &self.pitch_command)?;
        // Last: the measurement flies the aircraft off trim for a second
        // (FGLinearization restores the state and the FCS's mode).
        let surface = self.surface_response(&mut fdm)?;
        if let Some(c) = surface.and_then(|s| s.lag_rad_s) {
            let lag = surface_lag(c)?;
            // In the full model (what the design model is fitted to); the
            // short period stays the airframe's (the fit's start, whose
            // structure has no room for the lag: its fitted delay takes it).
            pitch.full = pitch.full.series(&lag);
        }
        Ok(OperatingPoint {
            model: self.model().to_owned(),
            pitch_command: self.pitch_command.clone(),
            altitude_m,
            trim,
            qdot_per_command,
            pitch,
            surface,
            elapsed_s: started.elapsed().as_secs_f64(),
        })
    }

    /// The pitch command's path to the surface at the present (trimmed)
    /// state (see [`SurfaceResponse`]); leaves the aircraft off trim.
    ///
    /// # Errors
    /// Wrapper errors (a missing pitch command property).
    pub fn surface_response(
        &self,
        fdm: &mut Fdm,
    ) -> Result<Option<SurfaceResponse>, AircraftError> {
        if !fdm.has_property(SURFACE_POSITION) {
            return Ok(None);
        }
        let pos_h = fdm.handle(SURFACE_POSITION)?;
        let cmd_h = fdm.handle(&self.pitch_command)?;
        let dt = fdm.dt_s();
        let p0 = fdm.get(&pos_h)?;
        let c0 = fdm.get(&cmd_h)?;
        let trim = if fdm.has_property(props::PITCH_TRIM_CMD_NORM) {
            fdm.get_by_name(props::PITCH_TRIM_CMD_NORM)?
        } else {
            0.0
        };
        let step = if trim + c0 + SURFACE_STEP <= 1.0 {
            SURFACE_STEP
        } else {
            -SURFACE_STEP
        };
        fdm.set(&cmd_h, c0 + step)?;
        // The executive's step comes from the model's own files where they
        // set one (a `<run>` or a system that writes simulation/dt): a step
        // that is not a positive time, or that would take more than a
        // million steps for the window, is refused before it is flown.
        let steps = SURFACE_WINDOW_S / dt;
        if !(dt.is_finite() && dt > 0.0 && steps <= 1e6) {
            return Err(AircraftError::Invalid(format!(
                "model {}: the executive's time step is {dt} s, which cannot fly the \
                 surface response's {SURFACE_WINDOW_S} s",
                self.model()
            )));
        }
        let n = (steps.round() as usize).max(4);
        let mut p = Vec::with_capacity(n);
        for _ in 0..n {
            fdm.step()?;
            p.push(fdm.get(&pos_h)?);
        }
        let end = p[n - 1];
        let change_rad = end - p0;
        if !(change_rad.is_finite() && change_rad.abs() > 1e-9) {
            fdm.set(&cmd_h, c0)?;
            return Ok(None);
        }
        let r: Vec<f64> = p.iter().map(|x| (end - x) / change_rad).collect();
        let dead_time_s = r.iter().position(|x| *x < 0.98).unwrap_or(n) as f64 * dt;
        let lag_rad_s = if r[0].abs() < 0.01 {
            None
        } else {
            let mut c: Vec<f64> = r
                .windows(2)
                .filter(|w| w[0] < 0.8 && w[1] > 0.1 && w[1] < w[0])
                .map(|w| -(w[1] / w[0]).ln() / dt)
                .filter(|c| c.is_finite() && *c > 0.0)
                .collect();
            c.sort_by(f64::total_cmp);
            (!c.is_empty()).then(|| c[c.len() / 2])
        };
        let (hysteresis_norm, hysteresis_rad) =
            Self::hysteresis(fdm, &cmd_h, &pos_h, c0, step, end, change_rad, lag_rad_s)?;
        fdm.set(&cmd_h, c0)?;
        let range_norm =
            Self::surface_range(fdm, &cmd_h, &pos_h, c0, trim, change_rad / step, lag_rad_s)?;
        fdm.set(&cmd_h, c0)?;
        Ok(Some(SurfaceResponse {
            lag_rad_s,
            change_rad,
            dead_time_s,
            hysteresis_norm,
            hysteresis_rad,
            range_norm,
        }))
    }

    /// The range of the summed command `trim + command` in which the
    /// surface moves, measured with the aircraft held in place (JSBSim's
    /// [`props::HOLD_DOWN`]: the FCS runs, the airframe does not move, so
    /// the measurement sees the FCS alone): for each direction the settled
    /// surface position at a summed command of `+-`[`RANGE_FAR`] is the
    /// limit, and the summed command where the surface first reaches it is
    /// bisected to [`RANGE_TOL`], each trial approached from the trim (a
    /// hysteresis is crossed the same way every time). A trial settles
    /// once the surface has not moved for `25 / C` (the lag `C`,
    /// `e^-25` of its motion left; four steps without a lag), at most
    /// [`RANGE_SETTLE_MAX_S`]: a hysteresis band holds the surface still
    /// while its lag moves, so one still step is not enough. `slope_rad` is
    /// the surface's motion per unit command about the trim (for the
    /// tolerance on "reached", `1e-8` of a unit's motion).
    ///
    /// # Errors
    /// Wrapper errors.
    #[allow(clippy::too_many_arguments)]
    pub fn surface_range(
        fdm: &mut Fdm,
        cmd_h: &crate::fdm::Handle,
        pos_h: &crate::fdm::Handle,
        c0: f64,
        trim: f64,
        slope_rad: f64,
        lag_rad_s: Option<f64>,
    ) -> Result<(f64, f64), AircraftError> {
        let hold = fdm.handle(props::HOLD_DOWN)?;
        fdm.set(&hold, 1.0)?;
        let dt = fdm.dt_s();
        let still_steps = lag_rad_s.map_or(4, |c| ((25.0 / c / dt).ceil() as usize).max(4));
        let n_max = ((RANGE_SETTLE_MAX_S / dt).round() as usize).max(still_steps + 1);
        // Settles the surface at the summed command `c`, approached from
        // the trim.
        let settle = |fdm: &mut Fdm, c: f64| -> Result<f64, AircraftError> {
            let mut p = f64::NAN;
            for target in [c0, c - trim] {
                fdm.set(cmd_h, target)?;
                let mut last = fdm.get(pos_h)?;
                let mut still = 0;
                for _ in 0..n_max {
                    fdm.step()?;
                    p = fdm.get(pos_h)?;
                    still = if (p - last).abs() < 1e-13 {
                        still + 1
                    } else {
                        0
                    };
                    if still >= still_steps {
                        break;
                    }
                    last = p;
                }
            }
            Ok(p)
        };
        let eps = 1e-8 * slope_rad.abs().max(1e-9);
        let mut range = [0.0; 2];
        for (r, dir) in range.iter_mut().zip([-1.0, 1.0]) {
            let p_far = settle(fdm, dir * RANGE_FAR)?;
            let (mut inside, mut outside) = (trim, dir * RANGE_FAR);
            while (outside - inside).abs() > RANGE_TOL {
                let mid = 0.5 * (inside + outside);
                if (settle(fdm, mid)? - p_far).abs() <= eps {
                    outside = mid;
                } else {
                    inside = mid;
                }
            }
            *r = 0.5 * (inside + outside);
        }
        fdm.set(cmd_h, c0)?;
        fdm.set(&hold, 0.0)?;
        Ok((range[0], range[1]))
    }

    /// The return ramp of [`SurfaceResponse`]'s hysteresis measurement from
    /// the surface settled at `end` for the command `c0 + step`:
    /// `(band in command units, band in rad)`.
    #[allow(clippy::too_many_arguments)]
    fn hysteresis(
        fdm: &mut Fdm,
        cmd_h: &crate::fdm::Handle,
        pos_h: &crate::fdm::Handle,
        c0: f64,
        step: f64,
        end: f64,
        change_rad: f64,
        lag_rad_s: Option<f64>,
    ) -> Result<(f64, f64), AircraftError> {
        let dt = fdm.dt_s();
        let back = -step.signum();
        let per_step = HYSTERESIS_RAMP_PER_S * dt;
        // The surface's motion for HYSTERESIS_DETECT of command, from the
        // step's gain (a band makes it a little small: conservative).
        let eps_rad = HYSTERESIS_DETECT * (change_rad / step).abs();
        let n_max = (HYSTERESIS_MAX / per_step).ceil() as usize;
        let mut moved_at = None;
        for k in 1..=n_max {
            fdm.set(cmd_h, c0 + step + back * per_step * k as f64)?;
            fdm.step()?;
            if (fdm.get(pos_h)? - end).abs() > eps_rad {
                moved_at = Some(k);
                break;
            }
        }
        let Some(k0) = moved_at else {
            return Ok((HYSTERESIS_MAX, HYSTERESIS_MAX * (change_rad / step).abs()));
        };
        let d = per_step * k0 as f64;
        let trail = lag_rad_s.map_or(0.0, |c| HYSTERESIS_RAMP_PER_S / c);
        // Less the first sample's ramp too: a surface without lag moves
        // back within the step that reverses it.
        let band = (d - per_step - trail - HYSTERESIS_DETECT).max(0.0);
        // The slope once moving (the lag's trail is steady by then).
        let p0 = fdm.get(pos_h)?;
        let n_slope = (HYSTERESIS_SLOPE_SPAN / per_step).ceil() as usize;
        for k in 1..=n_slope {
            fdm.set(cmd_h, c0 + step + back * per_step * (k0 + k) as f64)?;
            fdm.step()?;
        }
        let slope = ((fdm.get(pos_h)? - p0) / (per_step * n_slope as f64)).abs();
        Ok((band, band * slope))
    }

    /// The model file (for messages).
    pub fn model_file(&self) -> PathBuf {
        self.location.model_file()
    }
}

/// The surface's first-order lag `C/(s + C)` (unit DC gain).
///
/// # Errors
/// [`AircraftError::Invalid`] for a corner that is not finite and positive.
pub fn surface_lag(c_rad_s: f64) -> Result<crate::lti::TransferFunction, AircraftError> {
    if !(c_rad_s.is_finite() && c_rad_s > 0.0) {
        return Err(AircraftError::Invalid(format!(
            "surface lag corner {c_rad_s} rad/s must be finite and > 0"
        )));
    }
    crate::lti::TransferFunction::from_descending(&[c_rad_s], &[1.0, c_rad_s], 0.0)
        .map_err(|e| AircraftError::Invalid(format!("surface lag: {e}")))
}

#[cfg(test)]
mod tests {
    use super::missing_property;

    #[test]
    fn the_missing_property_is_read_from_jsbsims_message() {
        let e = "JSBSim run_ic failed (1): run_ic: FGPropertyValue::GetValue() The property \
                 /sim/model/pushback/position-norm does not exist";
        assert_eq!(
            missing_property(e),
            Some("/sim/model/pushback/position-norm")
        );
        assert_eq!(missing_property("run_ic: the state diverged"), None);
        assert_eq!(missing_property("The property  does not exist"), None);
    }
}
