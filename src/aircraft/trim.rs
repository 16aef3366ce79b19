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
//! Each evaluation sets JSBSim's initial conditions, runs `RunIC`, brings
//! the propellers to steady state at the throttle (JSBSim's own
//! `GetSteadyState`) and reads the accelerations with integration suspended.

use serde::Serialize;

use super::{check_speed_in, AircraftError, ENVELOPE_M_S};
use crate::fdm::{BodyAccelerations, Fdm, Handle, TrimMode};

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
    /// Body accelerations left at the trim point (SI).
    #[serde(skip)]
    pub residuals: BodyAccelerations,
    /// Largest of |u'|, |w'| (m/s^2) and |q'| (rad/s^2) left.
    pub max_residual: f64,
    /// Which trim found it.
    pub method: TrimMethod,
    /// Newton iterations (0 for JSBSim's trim).
    pub iterations: usize,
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
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            try_jsbsim: true,
            // 1e-6 m/s^2 is 1e-7 g: far below anything a 60 s flight can show.
            tolerance: 1e-6,
            max_iterations: 30,
            envelope_m_s: ENVELOPE_M_S,
        }
    }
}

/// Bounds of (alpha rad, pitch command, throttle) in the Newton trim.
const LOWER: [f64; 3] = [-0.5, -1.0, 0.0];
/// See [`LOWER`].
const UPPER: [f64; 3] = [0.5, 1.0, 1.0];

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

/// Property handles the trim uses, looked up once.
struct TrimHandles {
    vt: Handle,
    alpha: Handle,
    gamma: Handle,
    ic_zero: Vec<Handle>,
    pitch_trim: Handle,
    zero_cmds: Vec<Handle>,
    throttles: Vec<Handle>,
    rpms: Vec<Handle>,
    theta: Handle,
    alpha_now: Handle,
}

impl TrimHandles {
    fn new(fdm: &Fdm) -> Result<Self, AircraftError> {
        let h = |n: &str| fdm.handle(n);
        let mut throttles = Vec::new();
        let mut rpms = Vec::new();
        for i in 0..16 {
            let t = format!("fcs/throttle-cmd-norm[{i}]");
            if !fdm.has_property(&t) {
                break;
            }
            throttles.push(h(&t)?);
            let r = format!("propulsion/engine[{i}]/propeller-rpm");
            if fdm.has_property(&r) {
                rpms.push(h(&r)?);
            }
        }
        if throttles.is_empty() {
            return Err(AircraftError::Invalid(format!(
                "model {} has no engine (no fcs/throttle-cmd-norm[0]): cannot trim",
                fdm.model().unwrap_or("?")
            )));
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
            throttles,
            rpms,
            theta: h("attitude/theta-rad")?,
            alpha_now: h("aero/alpha-rad")?,
        })
    }
}

/// Sets the initial conditions and controls for `x = (alpha, elevon,
/// throttle)` and runs `RunIC`; kicks stopped propellers with one time step
/// (JSBSim's steady-state marcher cannot start a propeller from rest).
fn set_point(
    fdm: &mut Fdm,
    h: &TrimHandles,
    speed_m_s: f64,
    gamma_rad: f64,
    x: [f64; 3],
) -> Result<(), AircraftError> {
    fdm.set(&h.vt, speed_m_s)?;
    fdm.set(&h.alpha, x[0])?;
    fdm.set(&h.gamma, gamma_rad)?;
    for z in &h.ic_zero {
        fdm.set(z, 0.0)?;
    }
    for z in &h.zero_cmds {
        fdm.set(z, 0.0)?;
    }
    fdm.set(&h.pitch_trim, x[1])?;
    for t in &h.throttles {
        fdm.set(t, x[2])?;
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

fn residual(
    fdm: &mut Fdm,
    h: &TrimHandles,
    speed_m_s: f64,
    gamma_rad: f64,
    x: [f64; 3],
) -> Result<([f64; 3], BodyAccelerations), AircraftError> {
    set_point(fdm, h, speed_m_s, gamma_rad, x)?;
    fdm.propulsion_steady_state()?;
    let a = fdm.accelerations()?;
    Ok(([a.udot_m_s2, a.wdot_m_s2, a.qdot_rad_s2], a))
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
    let mut x = [alpha0, 0.0, 0.3];
    let mut method = TrimMethod::Newton;

    if opts.try_jsbsim {
        set_point(fdm, &h, speed_m_s, gamma_rad, x)?;
        fdm.propulsion_steady_state()?;
        if let Ok(report) = fdm.trim(TrimMode::Longitudinal) {
            let xj = [
                fdm.get(&h.alpha_now)?,
                fdm.get(&h.pitch_trim)?,
                fdm.get(&h.throttles[0])?,
            ];
            let (r, acc) = residual(fdm, &h, speed_m_s, gamma_rad, xj)?;
            if max_abs(&r) <= opts.tolerance && report.cost.is_finite() {
                return Ok(TrimPoint {
                    speed_m_s,
                    gamma_rad,
                    alpha_rad: xj[0],
                    theta_rad: fdm.get(&h.theta)?,
                    elevon_norm: xj[1],
                    throttle_norm: xj[2],
                    residuals: acc,
                    max_residual: max_abs(&r),
                    method: TrimMethod::JsbsimTrim,
                    iterations: 0,
                });
            }
            // JSBSim's trim stops at its own, looser tolerance: polish it.
            x = xj;
            method = TrimMethod::JsbsimThenNewton;
        }
    }

    let steps = [1e-5, 1e-5, 1e-5];
    let (mut r, _) = residual(fdm, &h, speed_m_s, gamma_rad, x)?;
    let mut iterations = 0;
    while max_abs(&r) > opts.tolerance {
        if iterations >= opts.max_iterations {
            return Err(fail(format!(
                "Newton trim did not converge in {iterations} iterations; residuals u'={:.3e} m/s^2, w'={:.3e} m/s^2, q'={:.3e} rad/s^2",
                r[0], r[1], r[2]
            )));
        }
        iterations += 1;
        let mut jac = [[0.0; 3]; 3];
        for k in 0..3 {
            // Central differences, one-sided at a control's bound (the FCS
            // clips commands there, which would halve the slope).
            let mut xp = x;
            let mut xm = x;
            xp[k] = (x[k] + steps[k]).min(UPPER[k]);
            xm[k] = (x[k] - steps[k]).max(LOWER[k]);
            let (rp, _) = residual(fdm, &h, speed_m_s, gamma_rad, xp)?;
            let (rm, _) = residual(fdm, &h, speed_m_s, gamma_rad, xm)?;
            for i in 0..3 {
                jac[i][k] = (rp[i] - rm[i]) / (xp[k] - xm[k]);
            }
        }
        let dx = solve3(jac, [-r[0], -r[1], -r[2]])
            .ok_or_else(|| fail("singular trim Jacobian (a control has no effect)".into()))?;
        let mut lambda = 1.0;
        loop {
            // Projected step: commands stay inside what the FCS passes.
            let mut xn = [0.0; 3];
            for k in 0..3 {
                xn[k] = (x[k] + lambda * dx[k]).clamp(LOWER[k], UPPER[k]);
            }
            let (rn, _) = residual(fdm, &h, speed_m_s, gamma_rad, xn)?;
            if norm(&rn) < norm(&r) {
                x = xn;
                r = rn;
                break;
            }
            lambda *= 0.5;
            if lambda < 1e-4 {
                return Err(fail(format!(
                    "Newton trim stalled at alpha {:.4} rad, pitch command {:.4}, throttle {:.4}; residuals u'={:.3e} m/s^2, w'={:.3e} m/s^2, q'={:.3e} rad/s^2",
                    x[0], x[1], x[2], r[0], r[1], r[2]
                )));
            }
        }
    }
    if !(-1.0..=1.0).contains(&x[1]) || !(0.0..=1.0).contains(&x[2]) {
        return Err(fail(format!(
            "needs pitch command {:.3} and throttle {:.3}, outside -1..1 and 0..1",
            x[1], x[2]
        )));
    }
    // Leave the executive exactly at the converged point.
    let (r, acc) = residual(fdm, &h, speed_m_s, gamma_rad, x)?;
    Ok(TrimPoint {
        speed_m_s,
        gamma_rad,
        alpha_rad: x[0],
        theta_rad: fdm.get(&h.theta)?,
        elevon_norm: x[1],
        throttle_norm: x[2],
        residuals: acc,
        max_residual: max_abs(&r),
        method,
        iterations,
    })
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
