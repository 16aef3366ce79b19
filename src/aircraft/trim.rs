//! Trim: JSBSim's own trim where it works, a Newton trim on JSBSim's own
//! accelerations where it does not.
//!
//! JSBSim's `FGTrim` trims axis by axis (udot by throttle, wdot by alpha,
//! qdot by pitch trim), each with a one-dimensional solver that assumes the
//! usual sign of each control's effect. On the `identified` airframe the
//! elevon's lift outweighs its moment arm (the right-half-plane zero), the
//! wdot-by-alpha and qdot-by-elevon loops fight each other and `FGTrim`
//! fails; the Newton trim solves the three equations together.
//!
//! # Newton trim
//! ```text
//! unknowns  x = (alpha, pitch trim command, throttle)       theta = alpha + gamma
//! residual  r(x) = (u', w', q')   body accelerations from JSBSim, SI
//! step      J dx = -r,  J by central differences, halved until |r| drops
//! ```
//! Each evaluation sets JSBSim's initial conditions, runs `RunIC` (which
//! leans the piston engines for the altitude: [`crate::fdm::mixture`]), brings
//! the propellers to steady state at the throttle (JSBSim's own
//! `GetSteadyState`) and reads the accelerations with integration suspended.
//!
//! # Glide ([`TrimPoint::glide`])
//! A model without an engine (no `fcs/throttle-cmd-norm[0]`: a sailplane,
//! the Shuttle) has no throttle to balance the drag with: it flies a steady
//! glide, its speed held by the flight path. Its third unknown is the
//! flight-path angle instead of the throttle,
//! ```text
//! unknowns  x = (alpha, pitch trim command, gamma)   in [-0.5, 0.5] x [-1, 1] x [-0.45, 0]
//! ```
//! and the flight-path angle asked for is not used (JSBSim's `FGTrim`,
//! which trims u' by the throttle, is not tried).
//!
//! # Flight path at full throttle ([`TrimOptions::full_throttle_path`])
//! A powered model whose level trim fails (from the default start and
//! again from full throttle) is trimmed, when the options allow it, on the
//! steady flight path at full throttle that holds the speed: the glide's
//! unknowns with every throttle at [`FULL_THROTTLE`] and the
//! flight-path angle in +-0.45 rad. Most often it is a descent: the
//! model's thrust at full throttle cannot hold the speed level at the
//! altitude. It is a climb where the thrust jumps past level flight's
//! need within the throttle's range (an afterburner lit at the top of the
//! throttle, as JSBSim's turbine does), so that no throttle holds the
//! speed level. The point says so ([`TrimPoint::glide`] with a non-zero
//! throttle) and flies that flight path; the pitch axis's short period at
//! a speed and altitude barely depends on it, so it serves the pitch loop
//! where level flight cannot be held. An unpowered solution is not
//! accepted: if no engine gives thrust at full throttle, the trim fails
//! naming that.
//!
//! # Lateral trim ([`TrimOptions::lateral`])
//! A symmetric aircraft (the matched flying wing) is trimmed wings level
//! with the lateral controls centred. A propeller aircraft is not
//! symmetric: its torque and slipstream roll and yaw it (the c172x centred
//! accelerates in roll at 0.5 rad/s^2, and banks away within seconds, which
//! its pitch loop then sees). With `lateral` the trim also solves
//! ```text
//! unknowns  y = (aileron command, rudder command, bank angle)   zero sideslip
//! residual  (v', p', r')
//! ```
//! by the same Newton method, alternating with the longitudinal solve until
//! all six accelerations are within the tolerance. The third unknown is the
//! bank angle at zero sideslip (straight flight with the side force of the
//! rudder and propeller balancing a small bank), not the sideslip wings
//! level: both trim the c172x, but at the sideslip trim JSBSim's
//! `FGLinearization` does not return below about 300 m (its state-space
//! settle loop, which repeats the propulsion's steady state up to 1000
//! times per Jacobian column, never meets its epsilon criterion there),
//! while at the bank trim it returns in about 2 s.

use serde::Serialize;

use super::{check_speed_in, AircraftError, ENVELOPE_M_S};
use crate::fdm::{props, BodyAccelerations, Fdm, Handle, TrimMode};

/// How a trim point was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum TrimMethod {
    /// JSBSim's `FGTrim` (longitudinal mode).
    JsbsimTrim,
    /// JSBSim's `FGTrim` converged to its own tolerance (about 1e-3 ft/s^2),
    /// then polished by the Newton trim to this module's tolerance.
    JsbsimThenNewton,
    /// The Newton trim of this module alone (JSBSim's trim failed).
    Newton,
}

/// The lateral part of a trim (all zero for a symmetric trim).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LateralTrim {
    /// Aileron command (`fcs/aileron-cmd-norm`).
    pub aileron_norm: f64,
    /// Rudder command (`fcs/rudder-cmd-norm`).
    pub rudder_norm: f64,
    /// Bank angle, rad (at zero sideslip).
    pub phi_rad: f64,
}

impl LateralTrim {
    /// Centred controls, wings level.
    pub fn is_zero(&self) -> bool {
        *self == Self::default()
    }

    fn from_array(y: [f64; 3]) -> Self {
        Self {
            aileron_norm: y[0],
            rudder_norm: y[1],
            phi_rad: y[2],
        }
    }
}

/// The properties a [`LateralTrim`] is set on, looked up once (the trim's
/// evaluations and the JSBSim plant's reset share them).
pub(crate) struct LateralHandles {
    aileron: Handle,
    rudder: Handle,
    phi: Handle,
}

impl LateralHandles {
    /// Looks the properties up.
    pub(crate) fn new(fdm: &Fdm) -> Result<Self, crate::fdm::FdmError> {
        Ok(Self {
            aileron: fdm.handle(props::AILERON_CMD_NORM)?,
            rudder: fdm.handle(props::RUDDER_CMD_NORM)?,
            phi: fdm.handle(props::IC_PHI_RAD)?,
        })
    }

    /// Sets `l` after [`IC_ZERO_PROPERTIES`] and [`ZERO_COMMAND_PROPERTIES`]
    /// were zeroed; a zero trim is not set again: setting `ic/phi-rad`
    /// after alpha and gamma moves JSBSim's derived initial state by
    /// round-off (the symmetric trim of the matched wing stays
    /// bit-identical without the lateral trim).
    pub(crate) fn set(&self, fdm: &mut Fdm, l: &LateralTrim) -> Result<(), crate::fdm::FdmError> {
        if !l.is_zero() {
            fdm.set(&self.aileron, l.aileron_norm)?;
            fdm.set(&self.rudder, l.rudder_norm)?;
            fdm.set(&self.phi, l.phi_rad)?;
        }
        Ok(())
    }
}

/// A trimmed flight condition; the executive is left at this point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrimPoint {
    /// True airspeed, m/s.
    pub speed_m_s: f64,
    /// Flight-path angle, rad.
    pub gamma_rad: f64,
    /// Angle of attack, rad.
    pub alpha_rad: f64,
    /// Pitch attitude, rad.
    pub theta_rad: f64,
    /// Pitch command at trim (`fcs/pitch-trim-cmd-norm`, elevator command 0).
    pub elevon_norm: f64,
    /// Throttle command of every engine.
    pub throttle_norm: f64,
    /// Aileron, rudder and bank angle ([`TrimOptions::lateral`]; zero
    /// otherwise, and then not written).
    #[serde(skip_serializing_if = "LateralTrim::is_zero")]
    pub lateral: LateralTrim,
    /// Body accelerations left at the trim point (SI).
    #[serde(skip)]
    pub residuals: BodyAccelerations,
    /// Largest of |u'|, |w'| (m/s^2) and |q'| (rad/s^2) left (and of
    /// |v'|, |p'|, |r'| with [`TrimOptions::lateral`]).
    pub max_residual: f64,
    /// Which trim found it.
    pub method: TrimMethod,
    /// The flight-path angle `gamma_rad` was solved for (module docs): a
    /// glide (the model has no engine; `throttle_norm` is 0) or a flight
    /// path at full throttle ([`TrimOptions::full_throttle_path`];
    /// `throttle_norm` is [`FULL_THROTTLE`]). Not written when false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub glide: bool,
    /// Newton iterations (0 for JSBSim's trim).
    pub iterations: usize,
}

impl TrimPoint {
    /// What the solved flight path is, in words, where it was solved
    /// ([`Self::glide`]): a glide, or the flight path at full throttle;
    /// `None` for the flight-path angle asked for.
    pub fn flight_path(&self) -> Option<&'static str> {
        match (self.glide, self.throttle_norm > 0.0) {
            (true, true) => {
                Some("the flight path at full throttle (no throttle holds the speed level)")
            }
            (true, false) => Some("a glide (no engine)"),
            _ => None,
        }
    }
}

/// Options of [`trim_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    /// Try JSBSim's trim first.
    pub try_jsbsim: bool,
    /// Convergence: largest |u'|, |w'| (m/s^2), |q'| (rad/s^2) accepted.
    pub tolerance: f64,
    /// Newton iteration limit.
    pub max_iterations: usize,
    /// Speeds accepted, m/s (inclusive): the vehicle's envelope (default:
    /// the paper's vehicle, [`ENVELOPE_M_S`]).
    pub envelope_m_s: (f64, f64),
    /// Trim the lateral axes too (module docs; default off: a symmetric
    /// aircraft is trimmed with its lateral controls centred).
    pub lateral: bool,
    /// Where a powered model's level trim fails, trim the steady flight
    /// path (a descent, or a climb) at full throttle that holds the speed
    /// (module docs; default off: the flight-path angle asked for is kept
    /// or the trim fails).
    pub full_throttle_path: bool,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            try_jsbsim: true,
            // 1e-6 m/s^2 is 1e-7 g: far below anything a 60 s flight can show.
            tolerance: 1e-6,
            max_iterations: 30,
            envelope_m_s: ENVELOPE_M_S,
            lateral: false,
            full_throttle_path: false,
        }
    }
}

/// The throttle of the flight path at full throttle (module docs).
pub const FULL_THROTTLE: f64 = 1.0;

/// What the Newton trim's third unknown is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Third {
    /// The throttle of every engine (level or asked flight path).
    Throttle,
    /// The flight-path angle: a glide (no engine, `None`) or a flight path with
    /// every throttle at the value held.
    Gamma(Option<f64>),
}

impl Third {
    fn solves_gamma(self) -> bool {
        matches!(self, Self::Gamma(_))
    }
}

/// Bounds of (alpha rad, pitch command, throttle) in the Newton trim.
const LOWER: [f64; 3] = [-0.5, -1.0, 0.0];
/// See [`LOWER`].
const UPPER: [f64; 3] = [0.5, 1.0, 1.0];
/// Bounds of (alpha rad, pitch command, flight-path angle rad) in a glide's
/// Newton trim (module docs).
const GLIDE_LOWER: [f64; 3] = [-0.5, -1.0, -0.45];
/// See [`GLIDE_LOWER`].
const GLIDE_UPPER: [f64; 3] = [0.5, 1.0, 0.0];
/// Bounds of (alpha rad, pitch command, flight-path angle rad) of the
/// flight path at full throttle (module docs): a descent or a climb.
const FULL_THROTTLE_LOWER: [f64; 3] = GLIDE_LOWER;
/// See [`FULL_THROTTLE_LOWER`].
const FULL_THROTTLE_UPPER: [f64; 3] = [0.5, 1.0, 0.45];
/// Bounds of (aileron, rudder, bank angle rad) in the lateral trim.
const LATERAL_LOWER: [f64; 3] = [-1.0, -1.0, -0.3];
/// See [`LATERAL_LOWER`].
const LATERAL_UPPER: [f64; 3] = [1.0, 1.0, 0.3];
/// Longitudinal/lateral alternations of the lateral trim.
const LATERAL_ROUNDS: usize = 6;

/// Initial conditions that a wings-level, symmetric trim (and a reset to it)
/// sets to zero.
pub const IC_ZERO_PROPERTIES: [&str; 5] = [
    "ic/beta-rad",
    "ic/phi-rad",
    "ic/p-rad_sec",
    "ic/q-rad_sec",
    "ic/r-rad_sec",
];

/// Control commands that a trim (and a reset to it) sets to zero: the pitch
/// trim carries the elevon, the lateral controls are centred.
pub const ZERO_COMMAND_PROPERTIES: [&str; 4] = [
    "fcs/elevator-cmd-norm",
    "fcs/aileron-cmd-norm",
    "fcs/roll-trim-cmd-norm",
    "fcs/rudder-cmd-norm",
];

/// The properties a throttle setting is written to, looked up once (the
/// trim's evaluations and the JSBSim plant's flights share them): JSBSim's
/// `fcs/throttle-cmd-norm[i]` of every engine, first and in order (an
/// empty list: the model has no engine), then FlightGear's throttle lever
/// `/controls/engines/engine[i]/throttle` of each engine where the model
/// has it. FlightGear sets both from its lever; a model written for it may
/// read its engines' throttle from the lever (the fokker50's FCS writes
/// `fcs/throttle-cmd-norm[i]` from it, the p51d's boost control takes its
/// target manifold pressure from it), and with only JSBSim's command set
/// its engines stay at idle.
///
/// # Errors
/// A property that exists but cannot be looked up.
pub(crate) fn throttle_handles(fdm: &Fdm) -> Result<Vec<Handle>, crate::fdm::FdmError> {
    let mut out = Vec::new();
    let mut engines = 0;
    while engines < 16 {
        let t = format!("fcs/throttle-cmd-norm[{engines}]");
        if !fdm.has_property(&t) {
            break;
        }
        out.push(fdm.handle(&t)?);
        engines += 1;
    }
    for i in 0..engines {
        let lever = format!("/controls/engines/engine[{i}]/throttle");
        if fdm.has_property(&lever) {
            out.push(fdm.handle(&lever)?);
        }
    }
    Ok(out)
}

/// Property handles the trim uses, looked up once.
struct TrimHandles {
    vt: Handle,
    alpha: Handle,
    gamma: Handle,
    ic_zero: Vec<Handle>,
    pitch_trim: Handle,
    zero_cmds: Vec<Handle>,
    lateral: LateralHandles,
    throttles: Vec<Handle>,
    rpms: Vec<Handle>,
    thrusts: Vec<Handle>,
    theta: Handle,
    alpha_now: Handle,
}

impl TrimHandles {
    fn new(fdm: &Fdm) -> Result<Self, AircraftError> {
        let h = |n: &str| fdm.handle(n);
        let throttles = throttle_handles(fdm)?;
        let mut rpms = Vec::new();
        let mut thrusts = Vec::new();
        for i in 0..16 {
            if !fdm.has_property(&format!("fcs/throttle-cmd-norm[{i}]")) {
                break;
            }
            let r = format!("propulsion/engine[{i}]/propeller-rpm");
            if fdm.has_property(&r) {
                rpms.push(h(&r)?);
            }
            let f = format!("propulsion/engine[{i}]/thrust-lbs");
            if fdm.has_property(&f) {
                thrusts.push(h(&f)?);
            }
        }
        Ok(Self {
            vt: h("ic/vt-fps")?,
            alpha: h("ic/alpha-rad")?,
            gamma: h("ic/gamma-rad")?,
            ic_zero: IC_ZERO_PROPERTIES
                .iter()
                .map(|n| h(n))
                .collect::<Result<_, _>>()?,
            pitch_trim: h("fcs/pitch-trim-cmd-norm")?,
            zero_cmds: ZERO_COMMAND_PROPERTIES
                .iter()
                .map(|n| h(n))
                .collect::<Result<_, _>>()?,
            lateral: LateralHandles::new(fdm)?,
            throttles,
            rpms,
            thrusts,
            theta: h("attitude/theta-rad")?,
            alpha_now: h("aero/alpha-rad")?,
        })
    }
}

/// Sets the initial conditions and controls for `x = (alpha, elevon,
/// third)` and the lateral `y` and runs `RunIC`; kicks stopped
/// propellers with one time step (JSBSim's steady-state marcher cannot
/// start a propeller from rest).
#[allow(clippy::too_many_arguments)]
fn set_point(
    fdm: &mut Fdm,
    h: &TrimHandles,
    third: Third,
    speed_m_s: f64,
    gamma_rad: f64,
    x: [f64; 3],
    y: [f64; 3],
) -> Result<(), AircraftError> {
    let throttle = match third {
        Third::Throttle => x[2],
        Third::Gamma(t) => t.unwrap_or(0.0),
    };
    fdm.set(&h.vt, speed_m_s)?;
    fdm.set(&h.alpha, x[0])?;
    fdm.set(
        &h.gamma,
        if third.solves_gamma() {
            x[2]
        } else {
            gamma_rad
        },
    )?;
    for z in &h.ic_zero {
        fdm.set(z, 0.0)?;
    }
    for z in &h.zero_cmds {
        fdm.set(z, 0.0)?;
    }
    h.lateral.set(fdm, &LateralTrim::from_array(y))?;
    fdm.set(&h.pitch_trim, x[1])?;
    for t in &h.throttles {
        fdm.set(t, throttle)?;
    }
    fdm.run_ic()?;
    let mut stopped = false;
    for r in &h.rpms {
        stopped |= fdm.get(r)? < 100.0;
    }
    if stopped {
        fdm.step()?;
        fdm.run_ic()?;
    }
    Ok(())
}

/// The longitudinal residual `(u', w', q')`, the lateral one `(v', p',
/// r')` and all accelerations at `(x, y)`.
#[allow(clippy::too_many_arguments)]
fn residual(
    fdm: &mut Fdm,
    h: &TrimHandles,
    third: Third,
    speed_m_s: f64,
    gamma_rad: f64,
    x: [f64; 3],
    y: [f64; 3],
) -> Result<([f64; 3], [f64; 3], BodyAccelerations), AircraftError> {
    set_point(fdm, h, third, speed_m_s, gamma_rad, x, y)?;
    fdm.propulsion_steady_state()?;
    let a = fdm.accelerations()?;
    Ok((
        [a.udot_m_s2, a.wdot_m_s2, a.qdot_rad_s2],
        [a.vdot_m_s2, a.pdot_rad_s2, a.rdot_rad_s2],
        a,
    ))
}

/// Why a Newton solve stopped short.
enum NewtonStop {
    /// Out of iterations, with the residual left.
    Iterations(usize, [f64; 3]),
    /// The Jacobian is singular.
    Singular,
    /// The line search stalled at `x` with the residual left.
    Stalled([f64; 3], [f64; 3]),
    /// A JSBSim call failed.
    Fdm(AircraftError),
}

/// Newton's method on a 3x3 residual `f` from `x` inside `[lower, upper]`
/// (central differences of `step`, one-sided at a bound; projected steps
/// halved until `|r|` drops) to `max |r| <= tol`: `(x, r, iterations)`.
fn newton(
    x0: [f64; 3],
    lower: [f64; 3],
    upper: [f64; 3],
    tol: f64,
    max_iterations: usize,
    f: &mut dyn FnMut([f64; 3]) -> Result<[f64; 3], AircraftError>,
) -> Result<([f64; 3], [f64; 3], usize), NewtonStop> {
    let steps = [1e-5, 1e-5, 1e-5];
    let mut x = x0;
    let mut r = f(x).map_err(NewtonStop::Fdm)?;
    let mut iterations = 0;
    while max_abs(&r) > tol {
        if iterations >= max_iterations {
            return Err(NewtonStop::Iterations(iterations, r));
        }
        iterations += 1;
        let mut jac = [[0.0; 3]; 3];
        for k in 0..3 {
            // Central differences, one-sided at a control's bound (the FCS
            // clips commands there, which would halve the slope).
            let mut xp = x;
            let mut xm = x;
            xp[k] = (x[k] + steps[k]).min(upper[k]);
            xm[k] = (x[k] - steps[k]).max(lower[k]);
            let rp = f(xp).map_err(NewtonStop::Fdm)?;
            let rm = f(xm).map_err(NewtonStop::Fdm)?;
            for i in 0..3 {
                jac[i][k] = (rp[i] - rm[i]) / (xp[k] - xm[k]);
            }
        }
        let dx = solve3(jac, [-r[0], -r[1], -r[2]]).ok_or(NewtonStop::Singular)?;
        let mut lambda = 1.0;
        loop {
            // Projected step: commands stay inside what the FCS passes.
            let mut xn = [0.0; 3];
            for k in 0..3 {
                xn[k] = (x[k] + lambda * dx[k]).clamp(lower[k], upper[k]);
            }
            let rn = f(xn).map_err(NewtonStop::Fdm)?;
            if norm(&rn) < norm(&r) {
                x = xn;
                r = rn;
                break;
            }
            lambda *= 0.5;
            if lambda < 1e-4 {
                return Err(NewtonStop::Stalled(x, r));
            }
        }
    }
    Ok((x, r, iterations))
}

fn norm(r: &[f64; 3]) -> f64 {
    r.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn max_abs(r: &[f64; 3]) -> f64 {
    r.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// Solves the 3x3 system `J dx = b` (LU with partial pivoting); `None`
/// when singular.
fn solve3(j: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let m = nalgebra::Matrix3::from_fn(|r, c| j[r][c]);
    let x = m.lu().solve(&nalgebra::Vector3::from(b))?;
    x.iter().all(|v| v.is_finite()).then(|| [x[0], x[1], x[2]])
}

/// Trims at a speed and flight-path angle with [`TrimOptions::default`].
///
/// # Errors
/// See [`trim_with`].
pub fn trim(fdm: &mut Fdm, speed_m_s: f64, gamma_rad: f64) -> Result<TrimPoint, AircraftError> {
    trim_with(fdm, speed_m_s, gamma_rad, &TrimOptions::default())
}

/// Trims wings-level flight at `speed_m_s` and flight-path angle
/// `gamma_rad`: JSBSim's trim first (if asked and it converges to the
/// tolerance), else the Newton trim of the module docs. The executive is left
/// at the trim point (initial conditions set, `RunIC` done, propellers at
/// steady state), ready for [`crate::aircraft::linearize_pitch`] or a flight.
///
/// # Errors
/// [`AircraftError::OutsideEnvelope`] for a speed outside
/// `opts.envelope_m_s`; [`AircraftError::TrimFailed`] naming the model,
/// speed and the residuals left; wrapper errors.
pub fn trim_with(
    fdm: &mut Fdm,
    speed_m_s: f64,
    gamma_rad: f64,
    opts: &TrimOptions,
) -> Result<TrimPoint, AircraftError> {
    check_speed_in(speed_m_s, opts.envelope_m_s)?;
    if !(gamma_rad.is_finite() && gamma_rad.abs() < 0.5) {
        return Err(AircraftError::Invalid(format!(
            "flight-path angle {gamma_rad} rad is outside +-0.5 rad"
        )));
    }
    let model = fdm.model().unwrap_or("?").to_owned();
    let h = TrimHandles::new(fdm)?;
    let fail = |reason: String| AircraftError::TrimFailed {
        model: model.clone(),
        speed_m_s,
        gamma_rad,
        reason,
    };
    // Initial guess: alpha for CL = W / (qbar S) at a CL slope of 4 / rad is
    // refined by Newton anyway; start from the reset file's alpha.
    let alpha0 = fdm.get(&h.alpha_now)?;
    let mut third = if h.throttles.is_empty() {
        Third::Gamma(None)
    } else {
        Third::Throttle
    };
    // A glide starts at a flight-path angle of a lift-to-drag ratio of 20.
    let mut x = [alpha0, 0.0, if third.solves_gamma() { -0.05 } else { 0.3 }];
    let x_default = x;
    let bounds = |third: Third| match third {
        Third::Throttle => (LOWER, UPPER),
        Third::Gamma(None) => (GLIDE_LOWER, GLIDE_UPPER),
        Third::Gamma(Some(_)) => (FULL_THROTTLE_LOWER, FULL_THROTTLE_UPPER),
    };
    let mut y = [0.0; 3];
    let mut method = TrimMethod::Newton;

    if opts.try_jsbsim && third == Third::Throttle {
        set_point(fdm, &h, third, speed_m_s, gamma_rad, x, y)?;
        fdm.propulsion_steady_state()?;
        if let Ok(report) = fdm.trim(TrimMode::Longitudinal) {
            let xj = [
                fdm.get(&h.alpha_now)?,
                fdm.get(&h.pitch_trim)?,
                fdm.get(&h.throttles[0])?,
            ];
            let (r, rl, acc) = residual(fdm, &h, third, speed_m_s, gamma_rad, xj, y)?;
            let lateral_ok = !opts.lateral || max_abs(&rl) <= opts.tolerance;
            if max_abs(&r) <= opts.tolerance && lateral_ok && report.cost.is_finite() {
                return Ok(TrimPoint {
                    speed_m_s,
                    gamma_rad,
                    alpha_rad: xj[0],
                    theta_rad: fdm.get(&h.theta)?,
                    elevon_norm: xj[1],
                    throttle_norm: xj[2],
                    lateral: LateralTrim::default(),
                    residuals: acc,
                    max_residual: max_abs(&r).max(if opts.lateral { max_abs(&rl) } else { 0.0 }),
                    method: TrimMethod::JsbsimTrim,
                    glide: false,
                    iterations: 0,
                });
            }
            // JSBSim's trim stops at its own, looser tolerance: polish it.
            x = xj;
            method = TrimMethod::JsbsimThenNewton;
        }
    }

    let names = |third: Third, x: [f64; 3], y: [f64; 3]| {
        let mut s = format!(
            "alpha {:.4} rad, pitch command {:.4}, {} {:.4}",
            x[0],
            x[1],
            match third {
                Third::Throttle => "throttle",
                Third::Gamma(None) => "flight-path angle (rad)",
                Third::Gamma(Some(_)) => "flight-path angle at full throttle (rad)",
            },
            x[2]
        );
        if opts.lateral {
            s += &format!(
                ", aileron {:.4}, rudder {:.4}, bank {:.4} rad",
                y[0], y[1], y[2]
            );
        }
        s
    };
    // Why a solve stopped, in words; a JSBSim failure is passed on as it is.
    let reason = |e: NewtonStop,
                  third: Third,
                  what: &str,
                  x: [f64; 3],
                  y: [f64; 3]|
     -> Result<String, AircraftError> {
        // The residuals by name: (u', w', q') or (v', p', r').
        let res = |r: [f64; 3]| {
            let (n, u) = if what == "lateral" {
                (["v'", "p'", "r'"], ["m/s^2", "rad/s^2", "rad/s^2"])
            } else {
                (["u'", "w'", "q'"], ["m/s^2", "m/s^2", "rad/s^2"])
            };
            (0..3)
                .map(|i| format!("{} {:.3e} {}", n[i], r[i], u[i]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        Ok(match e {
            NewtonStop::Fdm(e) => return Err(e),
            NewtonStop::Singular => format!(
                "singular {what} trim Jacobian (a control has no effect) at {}",
                names(third, x, y)
            ),
            NewtonStop::Iterations(n, r) => format!(
                "{what} Newton trim did not converge in {n} iterations at {}; residuals {}",
                names(third, x, y),
                res(r)
            ),
            NewtonStop::Stalled(xs, r) => format!(
                "{}{what} Newton trim stalled at {}; residuals {}",
                if what == "longitudinal"
                    && third == Third::Throttle
                    && xs[2] >= UPPER[2]
                    && r[0] < 0.0
                {
                    format!(
                        "the model's thrust at full throttle cannot hold {speed_m_s} m/s level \
                         (u' {:.3} m/s^2 left): ",
                        r[0]
                    )
                } else if what == "longitudinal" && xs[1].abs() >= UPPER[1] && r[2] != 0.0 {
                    format!(
                        "the pitch command is at its limit ({:+.0}) with q' {:.3e} rad/s^2 left: \
                         the model's pitch control cannot trim it at {speed_m_s} m/s: ",
                        xs[1], r[2]
                    )
                } else {
                    String::new()
                },
                if what == "lateral" {
                    names(third, x, xs)
                } else {
                    names(third, xs, y)
                },
                res(r)
            ),
        })
    };
    let mut iterations = 0;
    let rounds = if opts.lateral { LATERAL_ROUNDS } else { 1 };
    for round in 0..rounds {
        let mut solve = |third: Third, x: [f64; 3]| {
            let (lower, upper) = bounds(third);
            newton(
                x,
                lower,
                upper,
                opts.tolerance,
                opts.max_iterations,
                &mut |x| Ok(residual(fdm, &h, third, speed_m_s, gamma_rad, x, y)?.0),
            )
        };
        let mut solved = solve(third, x);
        if round == 0 {
            // From JSBSim's point (its trim converged to its own tolerance
            // somewhere the Newton trim cannot leave: a bound), once more
            // from the default start.
            if solved.is_err() && method == TrimMethod::JsbsimThenNewton {
                method = TrimMethod::Newton;
                x = x_default;
                solved = solve(third, x);
            }
            // A powered model, once more from full throttle (a propeller
            // whose thrust barely moves with the throttle at the default
            // start leads the solve to idle).
            if matches!(
                solved,
                Err(NewtonStop::Stalled(..) | NewtonStop::Singular | NewtonStop::Iterations(..))
            ) && third == Third::Throttle
            {
                method = TrimMethod::Newton;
                x = [x_default[0], 0.0, UPPER[2]];
                solved = solve(third, x);
            }
            // Still not level: the flight path at full throttle, if allowed.
            if opts.full_throttle_path && third == Third::Throttle {
                solved = match solved {
                    Err(level) if !matches!(level, NewtonStop::Fdm(_)) => {
                        let level = reason(level, third, "longitudinal", x, y)?;
                        let path = Third::Gamma(Some(FULL_THROTTLE));
                        let xd = [x_default[0], 0.0, -0.02];
                        match solve(path, xd) {
                            Ok(s) => {
                                third = path;
                                x = xd;
                                Ok(s)
                            }
                            Err(e) => {
                                let d = reason(e, path, "longitudinal", xd, y)
                                    .unwrap_or_else(|e| e.to_string());
                                return Err(fail(format!(
                                    "{level}; nor a flight path at full throttle: {d}"
                                )));
                            }
                        }
                    }
                    other => other,
                };
            }
        }
        let (xn, _, n) = match solved {
            Ok(s) => s,
            Err(e) => return Err(fail(reason(e, third, "longitudinal", x, y)?)),
        };
        x = xn;
        iterations += n;
        if !opts.lateral {
            break;
        }
        let (yn, _, n) = match newton(
            y,
            LATERAL_LOWER,
            LATERAL_UPPER,
            opts.tolerance,
            opts.max_iterations,
            &mut |y| Ok(residual(fdm, &h, third, speed_m_s, gamma_rad, x, y)?.1),
        ) {
            Ok(s) => s,
            Err(e) => return Err(fail(reason(e, third, "lateral", x, y)?)),
        };
        y = yn;
        iterations += n;
        let (r, rl, _) = residual(fdm, &h, third, speed_m_s, gamma_rad, x, y)?;
        if max_abs(&r).max(max_abs(&rl)) <= opts.tolerance {
            break;
        }
        if round + 1 == rounds {
            return Err(fail(format!(
                "the longitudinal and lateral trims did not agree in {rounds} rounds at {}; residuals u'={:.3e}, w'={:.3e}, q'={:.3e}, v'={:.3e}, p'={:.3e}, r'={:.3e}",
                names(third, x, y),
                r[0],
                r[1],
                r[2],
                rl[0],
                rl[1],
                rl[2]
            )));
        }
    }
    if !(-1.0..=1.0).contains(&x[1]) || (third == Third::Throttle && !(0.0..=1.0).contains(&x[2])) {
        return Err(fail(format!(
            "needs pitch command {:.3} and throttle {:.3}, outside -1..1 and 0..1",
            x[1], x[2]
        )));
    }
    // Leave the executive exactly at the converged point.
    let (r, rl, acc) = residual(fdm, &h, third, speed_m_s, gamma_rad, x, y)?;
    if let Third::Gamma(Some(_)) = third {
        // A flight path at full throttle must be powered (module docs).
        let mut thrust = 0.0;
        for t in &h.thrusts {
            thrust += fdm.get(t)?;
        }
        if thrust.is_nan() || thrust <= 0.0 {
            return Err(fail(format!(
                "no throttle holds {speed_m_s} m/s level, and the model's engines give no \
                 thrust at full throttle (total {thrust:.1} N on the flight path that holds the \
                 speed: an engine not running or without power at the altitude, or a throttle \
                 the model's own systems drive)"
            )));
        }
    }
    Ok(TrimPoint {
        speed_m_s,
        gamma_rad: if third.solves_gamma() {
            x[2]
        } else {
            gamma_rad
        },
        alpha_rad: x[0],
        theta_rad: fdm.get(&h.theta)?,
        elevon_norm: x[1],
        throttle_norm: match third {
            Third::Throttle => x[2],
            Third::Gamma(t) => t.unwrap_or(0.0),
        },
        lateral: LateralTrim::from_array(y),
        residuals: acc,
        max_residual: max_abs(&r).max(if opts.lateral { max_abs(&rl) } else { 0.0 }),
        method,
        glide: third.solves_gamma(),
        iterations,
    })
}

/// Sets the executive at the trim point `t` found by [`trim_with`] (on an
/// executive of the same aircraft, rate and altitude) without solving
/// again: the initial conditions and controls of `t`, `RunIC`, the
/// propellers at steady state, as [`trim_with`] leaves its executive after
/// its last evaluation.
///
/// # Errors
/// Wrapper errors (a missing property, a failed `RunIC`).
pub fn set_trim_point(fdm: &mut Fdm, t: &TrimPoint) -> Result<(), AircraftError> {
    let h = TrimHandles::new(fdm)?;
    let x = [
        t.alpha_rad,
        t.elevon_norm,
        if t.glide {
            t.gamma_rad
        } else {
            t.throttle_norm
        },
    ];
    let l = t.lateral;
    let y = [l.aileron_norm, l.rudder_norm, l.phi_rad];
    let third = match (t.glide, h.throttles.is_empty()) {
        (false, _) => Third::Throttle,
        (true, true) => Third::Gamma(None),
        (true, false) => Third::Gamma(Some(t.throttle_norm)),
    };
    residual(fdm, &h, third, t.speed_m_s, t.gamma_rad, x, y)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_matches_a_known_solution() {
        let j = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let x = [1.0, -2.0, 0.5];
        let b = [
            2.0 * x[0] + x[1],
            x[0] + 3.0 * x[1] + x[2],
            x[1] + 4.0 * x[2],
        ];
        let s = solve3(j, b).unwrap();
        for k in 0..3 {
            // Exact arithmetic up to a few ulps on a well-conditioned system.
            assert!((s[k] - x[k]).abs() < 1e-12);
        }
        assert!(solve3([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]], b).is_none());
    }
}
