//! The pitch-command-to-pitch-rate transfer function of JSBSim's full
//! longitudinal linearisation, and its modal parts.
//!
//! # The input column
//! `FGLinearization` perturbs `fcs/elevator-cmd-norm` (its `DeCmd`); for
//! that property its `B` column is used. For any other pitch command
//! property (a model whose FCS takes the pitch command elsewhere) the column
//! is computed here the way `FGLinearization` computes its own: the state
//! derivatives at the command `+-h, +-2h` with the FCS in trim mode, and
//! the fourth-order difference `(8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / 12h`
//! (JSBSim's `FGStateSpace::numericalJacobian`). The derivatives are
//! `Vt' = (u u' + v v' + w w')/Vt`, `alpha' = (u w' - w u')/(u^2 + w^2)` and
//! `q'` from JSBSim's body accelerations; `theta'`, the propeller speeds' and
//! the altitude's derivatives have no direct term in a control surface
//! command and are zero in the column.
//!
//! # A model without an engine (a glider)
//! `FGLinearization` needs an engine and a thruster. For a model without
//! one (no `fcs/throttle-cmd-norm[0]`, as the trim's glide) the
//! longitudinal model `x = (Vt, alpha, theta, q)` is linearised here by the
//! same fourth-order differences, each state perturbed through the initial
//! conditions (`alpha` at fixed `theta` moves `gamma = theta - alpha`;
//! `theta` at fixed `alpha` moves `gamma`), `RunIC` and the accelerations
//! with the FCS in trim mode; `theta' = q` (wings level). The altitude
//! state is left out (its density gradient moves the phugoid by a few per
//! cent of a mode far below the band).

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::Serialize;

use super::AircraftError;
use crate::fdm::{props, Fdm, Handle};
use crate::lti::{Polynomial, TransferFunction};

/// The most evaluation passes [`derivatives`] adds while the
/// accelerations still move (alpha-dot's memory of the pass before).
const ALPHA_DOT_PASSES_MAX: usize = 8;

/// Step of the command differences (JSBSim's `FGStateSpace::linearize`
/// uses the same 1e-4 for its `B` column).
const COMMAND_STEP: f64 = 1e-4;

/// The first engine's throttle: a model without it has no engine (as the
/// trim's glide decides).
const FIRST_THROTTLE: &str = "fcs/throttle-cmd-norm[0]";

/// Steps of a glider's state differences (module docs): `Vt` (relative),
/// `alpha` (rad), `theta` (rad), `q` (rad/s).
const STATE_STEPS: [f64; 4] = [1e-4, 1e-4, 1e-4, 1e-4];

/// Writes `x = (Vt, alpha, theta, q)` into the initial conditions `ic`
/// (`ic/vt-fps`, `ic/alpha-rad`, `ic/gamma-rad`, `ic/q-rad_sec`): `theta`
/// through `gamma = theta - alpha`.
fn set_longitudinal_ic(fdm: &mut Fdm, ic: &[Handle; 4], x: [f64; 4]) -> Result<(), AircraftError> {
    fdm.set(&ic[0], x[0])?;
    fdm.set(&ic[1], x[1])?;
    fdm.set(&ic[2], x[2] - x[1])?;
    fdm.set(&ic[3], x[3])?;
    Ok(())
}

/// `(Vt', alpha', theta', q')` at the state `x = (Vt, alpha, theta, q)`
/// set through the initial conditions (module docs).
fn state_derivatives(
    fdm: &mut Fdm,
    ic: &[Handle; 4],
    uvw: &[Handle; 3],
    x: [f64; 4],
) -> Result<[f64; 4], AircraftError> {
    set_longitudinal_ic(fdm, ic, [x[0], x[1], x[2], x[3]])?;
    fdm.run_ic()?;
    fdm.propulsion_steady_state()?;
    let d = derivatives(fdm, uvw)?;
    Ok([d.vt, d.alpha, x[3], d.q])
}

/// The longitudinal `(A, b)` of a model without an engine (module docs):
/// states `(Vt, alpha, theta, q)`, input `command`. The executive is left
/// at the state it was in.
fn longitudinal_by_differences(
    fdm: &mut Fdm,
    command: &str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), AircraftError> {
    let ic = [
        fdm.handle(props::IC_VT_FPS)?,
        fdm.handle(props::IC_ALPHA_RAD)?,
        fdm.handle(props::IC_GAMMA_RAD)?,
        fdm.handle(props::IC_Q_RAD_SEC)?,
    ];
    let uvw = [
        fdm.handle(props::U_FPS)?,
        fdm.handle(props::V_FPS)?,
        fdm.handle(props::W_FPS)?,
    ];
    let (vt, alpha, gamma, q) = (
        fdm.get(&ic[0])?,
        fdm.get(&ic[1])?,
        fdm.get(&ic[2])?,
        fdm.get(&ic[3])?,
    );
    let x0 = [vt, alpha, gamma + alpha, q];
    let mut a = DMatrix::zeros(4, 4);
    for j in 0..4 {
        let h = if j == 0 {
            STATE_STEPS[0] * vt
        } else {
            STATE_STEPS[j]
        };
        let mut f = |k: f64| {
            let mut x = x0;
            x[j] += k * h;
            state_derivatives(fdm, &ic, &uvw, x)
        };
        let (p1, m1, p2, m2) = (f(1.0)?, f(-1.0)?, f(2.0)?, f(-2.0)?);
        for i in 0..4 {
            a[(i, j)] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h);
        }
    }
    // Back at the state, then the command's column there.
    state_derivatives(fdm, &ic, &uvw, x0)?;
    let [bv, ba, bq] = command_derivatives(fdm, command)?;
    let b = DMatrix::from_column_slice(4, 1, &[bv, ba, 0.0, bq]);
    Ok((a, b))
}

/// The step over which a propeller's acceleration is read (one JSBSim
/// step of this length; its rotor speed moves by Euler's rule inside it).
const SPIN_STEP_S: f64 = 1e-5;

/// Step of the propeller-speed differences, relative to the speed.
const SPIN_DIFFERENCE: f64 = 1e-4;

/// Step of the altitude differences, m.
const ALTITUDE_STEP_M: f64 = 0.1;

/// Handles of [`linearize_pitch_with_propellers`].
struct SpinHandles {
    ic: [Handle; 4],
    ic_h: Handle,
    uvw: [Handle; 3],
    rpm: Vec<Handle>,
}

/// The states of [`linearize_pitch_with_propellers`]: `Vt` (m/s), `alpha`,
/// `theta` (rad), `q` (rad/s), the propellers' speed `Omega` (rad/s, all
/// together) and the altitude `h` (m).
const SPIN_STATES: usize = 6;

/// `x' = (Vt', alpha', theta', q', Omega', h')` at `x = (Vt, alpha, theta,
/// q, Omega, h)`: the aerodynamic state and the altitude set through the
/// initial conditions, the propellers put at their speed (every one by
/// the same offset from `at`, [`Fdm::set_propellers`]), the accelerations
/// with the propulsion as it stands (no steady state), the mean propeller
/// acceleration from one JSBSim step of [`SPIN_STEP_S`], and `h' = Vt
/// sin(theta - alpha)` (wings level).
fn spinning_derivatives(
    fdm: &mut Fdm,
    h: &SpinHandles,
    at: &crate::fdm::PropellerStates,
    omega0: f64,
    x: [f64; SPIN_STATES],
) -> Result<[f64; SPIN_STATES], AircraftError> {
    set_longitudinal_ic(fdm, &h.ic, [x[0], x[1], x[2], x[3]])?;
    fdm.set(&h.ic_h, x[5])?;
    fdm.run_ic()?;
    fdm.set_propellers(&at.faster_by(x[4] - omega0))?;
    let d = derivatives(fdm, &h.uvw)?;
    let speed = |fdm: &Fdm| -> Result<f64, AircraftError> {
        let mut sum = 0.0;
        for r in &h.rpm {
            sum += fdm.get(r)?;
        }
        Ok(sum / h.rpm.len() as f64)
    };
    let before = speed(fdm)?;
    let dt = fdm.dt_s();
    fdm.set_dt(SPIN_STEP_S)?;
    let stepped = fdm.step();
    fdm.set_dt(dt)?;
    stepped?;
    let spin = (speed(fdm)? - before) / SPIN_STEP_S;
    Ok([d.vt, d.alpha, x[3], d.q, spin, x[0] * (x[2] - x[1]).sin()])
}

/// The pitch model with the propellers' rotor speed as a state: `x =
/// (Vt, alpha, theta, q, Omega, h)` (m/s, rad, rad, rad/s, rad/s, m), every derivative
/// taken with the propulsion as it stands at the perturbed state, and the
/// rotor speed `Omega` (all propellers together) and the altitude `h`
/// perturbed and differentiated like the others. `FGLinearization`, and [`linearize_pitch_by_differences`], run
/// the propulsion to its steady state at every perturbed state: their
/// propeller is always at the speed its torque balance gives, so thrust
/// follows the airspeed at once, where the flown propeller lags by its
/// inertia. `at` holds the propellers' trim speeds and blade angles
/// ([`Fdm::propeller_states`]); the executive is left at the state it was
/// in with the propellers there.
///
/// # Errors
/// [`AircraftError::Invalid`] for a model without a propeller; wrapper
/// errors.
pub fn linearize_pitch_with_propellers(
    fdm: &mut Fdm,
    command: &str,
    at: &crate::fdm::PropellerStates,
) -> Result<PitchModel, AircraftError> {
    let mut rpm = Vec::new();
    let (mut omega_sum, mut count) = (0.0, 0.0);
    for i in 0..at.engines() {
        if let Some(w) = at.speed_rad_s(i) {
            rpm.push(fdm.handle(&format!("propulsion/engine[{i}]/propeller-rpm"))?);
            omega_sum += w;
            count += 1.0;
        }
    }
    if rpm.is_empty() {
        return Err(AircraftError::Invalid(
            "linearize_pitch_with_propellers: the model has no propeller".into(),
        ));
    }
    let omega0 = omega_sum / count;
    let h = SpinHandles {
        ic: [
            fdm.handle(props::IC_VT_FPS)?,
            fdm.handle(props::IC_ALPHA_RAD)?,
            fdm.handle(props::IC_GAMMA_RAD)?,
            fdm.handle(props::IC_Q_RAD_SEC)?,
        ],
        ic_h: fdm.handle(props::IC_H_SL_FT)?,
        uvw: [
            fdm.handle(props::U_FPS)?,
            fdm.handle(props::V_FPS)?,
            fdm.handle(props::W_FPS)?,
        ],
        rpm,
    };
    let (vt, alpha, gamma, q, alt) = (
        fdm.get(&h.ic[0])?,
        fdm.get(&h.ic[1])?,
        fdm.get(&h.ic[2])?,
        fdm.get(&h.ic[3])?,
        fdm.get(&h.ic_h)?,
    );
    let x0 = [vt, alpha, gamma + alpha, q, omega0, alt];
    let steps = [
        STATE_STEPS[0] * vt,
        STATE_STEPS[1],
        STATE_STEPS[2],
        STATE_STEPS[3],
        SPIN_DIFFERENCE * omega0,
        ALTITUDE_STEP_M,
    ];
    let mut a = DMatrix::zeros(SPIN_STATES, SPIN_STATES);
    for (j, &step) in steps.iter().enumerate() {
        let mut f = |k: f64| {
            let mut x = x0;
            x[j] += k * step;
            spinning_derivatives(fdm, &h, at, omega0, x)
        };
        let (p1, m1, p2, m2) = (f(1.0)?, f(-1.0)?, f(2.0)?, f(-2.0)?);
        for i in 0..SPIN_STATES {
            a[(i, j)] = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * step);
        }
    }
    // Back at the state, propellers at their speeds, then the command's
    // column there (the rotor speed and the altitude have no direct term
    // in it).
    spinning_derivatives(fdm, &h, at, omega0, x0)?;
    set_longitudinal_ic(fdm, &h.ic, [x0[0], x0[1], x0[2], x0[3]])?;
    fdm.set(&h.ic_h, x0[5])?;
    fdm.run_ic()?;
    fdm.set_propellers(at)?;
    let [bv, ba, bq] = command_derivatives(fdm, command)?;
    let b = DMatrix::from_column_slice(SPIN_STATES, 1, &[bv, ba, 0.0, bq, 0.0, 0.0]);
    pitch_model(&a, &b)
}

/// The pitch model of the aircraft as it flies: where the model has a
/// propeller, [`linearize_pitch_with_propellers`] at the propellers' present
/// speeds (their rotor lag is in the flown loop: on the paper's wing at
/// 18 m/s it moves the phugoid from 0.70 to 0.64 rad/s and the response at
/// the loop's crossover by 0.08 dB and 0.28 deg against
/// [`linearize_pitch_command`], which holds the propeller at its steady
/// speed); else [`linearize_pitch_command`].
///
/// # Errors
/// As those two.
pub fn linearize_pitch_flown(fdm: &mut Fdm, command: &str) -> Result<PitchModel, AircraftError> {
    let at = fdm.propeller_states()?;
    if at.any() {
        linearize_pitch_with_propellers(fdm, command, &at)
    } else {
        linearize_pitch_command(fdm, command)
    }
}

/// JSBSim's longitudinal states (FGLinearization names) kept for the pitch
/// model; the propeller states and altitude are kept when present.
const LONGITUDINAL: [&str; 4] = ["Vt", "Alpha", "Theta", "Q"];
const OPTIONAL: [&str; 5] = ["Rpm0", "Rpm1", "Rpm2", "Rpm3", "Alt"];

/// The linear pitch model at a trim point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchModel {
    /// `q / elevator-cmd-norm` of the full longitudinal model (short period,
    /// phugoid, propeller and altitude states; modes that do not reach `q`
    /// cancelled), rad/s per unit command.
    pub full: TransferFunction,
    /// The short-period modal part `K (1 - s/z) / (1 + 2 zeta s/w + s^2/w^2)`
    /// with the full model's high-frequency gain.
    pub short_period: TransferFunction,
    /// Short-period poles: a complex pair (upper half-plane one first), or
    /// two real poles, the faster first (an overdamped short period).
    #[serde(skip)]
    pub short_period_poles: [Complex64; 2],
    /// Short-period natural frequency, rad/s.
    pub omega_sp_rad_s: f64,
    /// Short-period damping ratio.
    pub zeta_sp: f64,
    /// The effective numerator zero of the short period (the real zero of
    /// largest magnitude), rad/s; positive = right half-plane.
    pub zero_rad_s: f64,
    /// DC gain of [`Self::short_period`], rad/s per unit command.
    pub gain: f64,
    /// Phugoid natural frequency, rad/s (NaN if not oscillatory).
    pub omega_ph_rad_s: f64,
    /// Phugoid damping ratio (NaN if not oscillatory).
    pub zeta_ph: f64,
}

/// Makes near-real roots real (a nearly defective block near the origin
/// comes out as a tiny complex pair) and pairs the rest with exact
/// conjugates, so that a real polynomial can be rebuilt from them.
fn clean_roots(mut roots: Vec<Complex64>) -> Vec<Complex64> {
    for r in roots.iter_mut() {
        if r.im.abs() <= 1e-5 * r.norm().max(1.0) {
            r.im = 0.0;
        }
    }
    let n = roots.len();
    let mut used = vec![false; n];
    for i in 0..n {
        if roots[i].im <= 0.0 || used[i] {
            continue;
        }
        let target = roots[i].conj();
        let partner = (0..n)
            .filter(|&j| j != i && !used[j] && roots[j].im < 0.0)
            .min_by(|&x, &y| {
                (roots[x] - target)
                    .norm()
                    .total_cmp(&(roots[y] - target).norm())
            });
        if let Some(j) = partner {
            roots[j] = target;
            used[j] = true;
            used[i] = true;
        }
    }
    roots
}

/// Cancels pole-zero pairs closer than `tol * max(1, |p|)`, a conjugate
/// pair together with its conjugate partner.
fn cancel(zeros: &mut Vec<Complex64>, poles: &mut Vec<Complex64>, tol: f64) {
    let mut i = 0;
    while i < zeros.len() {
        let z = zeros[i];
        if z.im < 0.0 {
            i += 1;
            continue;
        }
        let hit = poles.iter().position(|p| {
            (p - z).norm() <= tol * p.norm().max(1.0) && (p.im == 0.0) == (z.im == 0.0)
        });
        match hit {
            Some(k) => {
                poles.remove(k);
                zeros.remove(i);
                if z.im > 0.0 {
                    if let Some(kc) = poles.iter().position(|p| {
                        *p == z.conj() || (p - z.conj()).norm() <= tol * p.norm().max(1.0)
                    }) {
                        poles.remove(kc);
                    }
                    if let Some(ic) = zeros
                        .iter()
                        .position(|q| (q - z.conj()).norm() <= 1e-12 * z.norm().max(1.0))
                    {
                        zeros.remove(ic);
                    }
                }
                i = 0;
            }
            None => i += 1,
        }
    }
}

fn char_poly(a: &DMatrix<f64>) -> Result<(Polynomial, Vec<Complex64>), AircraftError> {
    let roots = clean_roots(a.complex_eigenvalues().iter().copied().collect());
    Ok((Polynomial::from_roots(&roots, 1.0)?, roots))
}

/// Linearises at the current (trimmed) state with JSBSim's
/// `FGLinearization` and returns the pitch model.
///
/// # Formula
/// ```text
/// x = (Vt, alpha, theta, q, rpm_i, h),  u = elevator-cmd-norm,  y = q
/// G(s) = c (sI - A)^-1 b = [det(sI - A + b c) - det(sI - A)] / det(sI - A)
/// ```
/// Pole-zero pairs closer than 1e-3 (relative to `max(1, |p|)`) are
/// cancelled (the altitude, heading-free and propeller modes that `q` does
/// not see). The short period is the complex pole pair of largest modulus,
/// the phugoid the other one.
///
/// # Errors
/// [`AircraftError::MissingLinearizationSignal`] when `Q`, `Alpha`, ... or
/// `DeCmd` is missing; wrapper and toolbox errors.
pub fn linearize_pitch(fdm: &mut Fdm) -> Result<PitchModel, AircraftError> {
    linearize_pitch_command(fdm, props::ELEVATOR_CMD_NORM)
}

/// The state derivatives one command step moves, for the input column of a
/// property other than `DeCmd` (see the module docs).
struct Derivatives {
    vt: f64,
    alpha: f64,
    q: f64,
}

fn derivatives(fdm: &mut Fdm, uvw: &[Handle; 3]) -> Result<Derivatives, AircraftError> {
    // JSBSim's alpha-dot (the aero tables' alpha-dot terms) is taken from
    // the accelerations of the pass before, so a pass after a change of
    // state or command sees the last evaluation's: passes repeat until the
    // accelerations do (two on a model without alpha-dot terms).
    let mut a = fdm.accelerations()?;
    for _ in 0..ALPHA_DOT_PASSES_MAX {
        let again = fdm.accelerations()?;
        let same = again.udot_m_s2.to_bits() == a.udot_m_s2.to_bits()
            && again.wdot_m_s2.to_bits() == a.wdot_m_s2.to_bits()
            && again.qdot_rad_s2.to_bits() == a.qdot_rad_s2.to_bits();
        a = again;
        if same {
            break;
        }
    }
    let (u, v, w) = (fdm.get(&uvw[0])?, fdm.get(&uvw[1])?, fdm.get(&uvw[2])?);
    let vt = (u * u + v * v + w * w).sqrt();
    Ok(Derivatives {
        vt: (u * a.udot_m_s2 + v * a.vdot_m_s2 + w * a.wdot_m_s2) / vt,
        alpha: (u * a.wdot_m_s2 - w * a.udot_m_s2) / (u * u + w * w),
        q: a.qdot_rad_s2,
    })
}

/// `d(Vt', alpha', q')/d command` at the current state by JSBSim's
/// fourth-order difference (module docs), SI per unit command; the command
/// is restored and the state re-evaluated afterwards.
///
/// # Errors
/// [`crate::fdm::FdmError::UnknownProperty`] (wrapped) when the property
/// does not exist; wrapper errors.
pub fn command_derivatives(fdm: &mut Fdm, command: &str) -> Result<[f64; 3], AircraftError> {
    command_derivatives_with_step(fdm, command, COMMAND_STEP)
}

/// [`command_derivatives`] with the command step `h` (the differences use
/// `+-h` and `+-2h`).
///
/// # Errors
/// As [`command_derivatives`].
pub fn command_derivatives_with_step(
    fdm: &mut Fdm,
    command: &str,
    h: f64,
) -> Result<[f64; 3], AircraftError> {
    let cmd = fdm.handle(command)?;
    let uvw = [
        fdm.handle(props::U_FPS)?,
        fdm.handle(props::V_FPS)?,
        fdm.handle(props::W_FPS)?,
    ];
    let c0 = fdm.get(&cmd)?;
    let at = |fdm: &mut Fdm, dc: f64| -> Result<Derivatives, AircraftError> {
        fdm.set(&cmd, c0 + dc)?;
        derivatives(fdm, &uvw)
    };
    let (p1, m1) = (at(fdm, h)?, at(fdm, -h)?);
    let (p2, m2) = (at(fdm, 2.0 * h)?, at(fdm, -2.0 * h)?);
    fdm.set(&cmd, c0)?;
    fdm.accelerations()?;
    let d = |f1: f64, fm1: f64, f2: f64, fm2: f64| (8.0 * (f1 - fm1) - (f2 - fm2)) / (12.0 * h);
    Ok([
        d(p1.vt, m1.vt, p2.vt, m2.vt),
        d(p1.alpha, m1.alpha, p2.alpha, m2.alpha),
        d(p1.q, m1.q, p2.q, m2.q),
    ])
}

/// [`linearize_pitch`] for any pitch command property: `FGLinearization`'s
/// `A`, and its `DeCmd` column for `fcs/elevator-cmd-norm` or the column of
/// [`command_derivatives`] for another property (module docs).
///
/// # Errors
/// As [`linearize_pitch`]; a property that does not exist.
pub fn linearize_pitch_command(fdm: &mut Fdm, command: &str) -> Result<PitchModel, AircraftError> {
    let (a, b) = if fdm.has_property(FIRST_THROTTLE) {
        longitudinal_by_fglinearization(fdm, command)?
    } else {
        longitudinal_by_differences(fdm, command)?
    };
    pitch_model(&a, &b)
}

/// [`linearize_pitch_command`] by this module's differences (the glider's
/// path, module docs) whatever the model: on a powered model it is an
/// independent check of `FGLinearization` (without the propeller and
/// altitude states). The executive is left at the state it was in.
///
/// # Errors
/// As [`linearize_pitch_command`].
pub fn linearize_pitch_by_differences(
    fdm: &mut Fdm,
    command: &str,
) -> Result<PitchModel, AircraftError> {
    let (a, b) = longitudinal_by_differences(fdm, command)?;
    pitch_model(&a, &b)
}

/// `FGLinearization`'s longitudinal `(A, b)`: the kept states (Vt, alpha,
/// theta, q first) and the command's column (module docs).
fn longitudinal_by_fglinearization(
    fdm: &mut Fdm,
    command: &str,
) -> Result<(DMatrix<f64>, DMatrix<f64>), AircraftError> {
    let own_column = if command == props::ELEVATOR_CMD_NORM {
        None
    } else {
        Some(command_derivatives(fdm, command)?)
    };
    let lin = fdm.linearize()?;
    let mut idx = Vec::new();
    for name in LONGITUDINAL {
        idx.push(
            lin.state_index(name)
                .ok_or(AircraftError::MissingLinearizationSignal {
                    kind: "state",
                    name,
                })?,
        );
    }
    for name in OPTIONAL {
        if let Some(i) = lin.state_index(name) {
            idx.push(i);
        }
    }
    let n = idx.len();
    let a = DMatrix::from_fn(n, n, |i, j| lin.a[(idx[i], idx[j])]);
    let b = match own_column {
        None => {
            let de = lin
                .input_index("DeCmd")
                .ok_or(AircraftError::MissingLinearizationSignal {
                    kind: "input",
                    name: "DeCmd",
                })?;
            DMatrix::from_fn(n, 1, |i, _| lin.b[(idx[i], de)])
        }
        // Vt, Alpha, Theta, Q are the first four kept states.
        Some([vt, alpha, q]) => DMatrix::from_fn(n, 1, |i, _| {
            [vt, alpha, 0.0, q].get(i).copied().unwrap_or(0.0)
        }),
    };
    Ok((a, b))
}

/// How much faster than the fastest complex pair the second-fastest real
/// pole must be for the two fastest real poles to be taken as the short
/// period (an overdamped one, [`short_period_of`]).
pub const OVERDAMPED_SEPARATION: f64 = 3.0;

/// The short-period poles (upper one first) and the phugoid's frequency
/// and damping (NaN when not oscillatory) among `poles`.
///
/// The short period is the complex pair of largest modulus, unless two
/// real poles are both at least [`OVERDAMPED_SEPARATION`] times faster
/// than it: then the short period is overdamped (a glider's, a light
/// aircraft's at low speed, an augmented fighter's), the two fastest real
/// poles are it, and that complex pair is the phugoid. Taking the phugoid
/// for the short period there made the fit start at 0.3 rad/s and land on
/// an undamped pair with seconds of delay (the J3Cub's, the minisgs's).
///
/// # Errors
/// [`AircraftError::Invalid`] when neither a complex pair nor two real
/// poles are there.
fn short_period_of(poles: &[Complex64]) -> Result<([Complex64; 2], f64, f64), AircraftError> {
    let mut complex: Vec<Complex64> = poles.iter().copied().filter(|p| p.im > 0.0).collect();
    complex.sort_by(|x, y| y.norm().total_cmp(&x.norm()));
    let mut real: Vec<Complex64> = poles.iter().copied().filter(|p| p.im == 0.0).collect();
    real.sort_by(|x, y| y.norm().total_cmp(&x.norm()));
    let mode = |p: &Complex64| (p.norm(), -p.re / p.norm());
    let overdamped = real.len() >= 2
        && real[1].re < 0.0
        && complex
            .first()
            .is_none_or(|c| real[1].norm() >= OVERDAMPED_SEPARATION * c.norm());
    if overdamped {
        let (w, z) = complex.first().map_or((f64::NAN, f64::NAN), mode);
        return Ok(([real[0], real[1]], w, z));
    }
    let sp = *complex.first().ok_or_else(|| {
        AircraftError::Invalid(format!(
            "no short period in the linearisation: no complex pair and fewer than two stable \
             real poles (poles {poles:?})"
        ))
    })?;
    let (w, z) = complex.get(1).map_or((f64::NAN, f64::NAN), mode);
    Ok(([sp, sp.conj()], w, z))
}

/// The pitch model of a longitudinal `(A, b)` whose fourth state is `q`.
fn pitch_model(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<PitchModel, AircraftError> {
    let n = a.nrows();
    // Output q: the fourth kept state.
    let c = DMatrix::from_fn(1, n, |_, j| if j == 3 { 1.0 } else { 0.0 });
    let (den, mut poles) = char_poly(a)?;
    let (closed, _) = char_poly(&(a - b * &c))?;
    let num = (&closed - &den).trimmed(1e-12);
    let lead = num.leading_coeff();
    let mut zeros = clean_roots(num.roots()?);
    cancel(&mut zeros, &mut poles, 1e-3);
    // q = s theta: the zero at the origin comes out of the subtraction as
    // round-off of order 1e-7; put it where it is.
    for z in zeros.iter_mut() {
        if z.norm() <= 1e-5 {
            *z = Complex64::new(0.0, 0.0);
        }
    }
    let full = TransferFunction::new(
        Polynomial::from_roots(&zeros, lead)?,
        Polynomial::from_roots(&poles, 1.0)?,
        0.0,
    )?;

    let poles = full.poles()?;
    let (sp, omega_ph_rad_s, zeta_ph) = short_period_of(&poles)?;
    let zeros = full.zeros()?;
    let zero = zeros
        .iter()
        .filter(|z| z.im == 0.0)
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .map(|z| z.re)
        .ok_or_else(|| AircraftError::Invalid(format!("no real zero in q/de (zeros {zeros:?})")))?;
    // (s - p1)(s - p2) = s^2 + 2 zeta w s + w^2: for a complex pair w = |p|
    // and zeta = -Re p / w; for two real poles w = sqrt(p1 p2) and
    // zeta = -(p1 + p2) / 2w (above 1).
    let (omega, zeta) = if sp[0].im != 0.0 {
        let w = sp[0].norm();
        (w, -sp[0].re / w)
    } else {
        let w = (sp[0].re * sp[1].re).sqrt();
        (w, -(sp[0].re + sp[1].re) / (2.0 * w))
    };
    // High-frequency gain of the full model: lead = num leading / den leading
    // over relative degree 1, i.e. q/de -> lead / s.
    let lead = full.num().coeff(full.den().degree() - 1) / full.den().leading_coeff();
    let gain = -lead * zero / (omega * omega);
    let short_period = TransferFunction::from_descending(
        &[lead, -lead * zero],
        &[1.0, 2.0 * zeta * omega, omega * omega],
        0.0,
    )?;
    Ok(PitchModel {
        full,
        short_period,
        short_period_poles: sp,
        omega_sp_rad_s: omega,
        zeta_sp: zeta,
        zero_rad_s: zero,
        gain,
        omega_ph_rad_s,
        zeta_ph,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn an_overdamped_short_period_is_not_taken_for_the_phugoid() {
        // The J3Cub's poles at 33.5 m/s: two real poles and a slow pair.
        let j3 = [
            c(-9.7588, 0.0),
            c(-6.7913, 0.0),
            c(-0.0334, 0.3246),
            c(-0.0334, -0.3246),
        ];
        let (sp, w_ph, z_ph) = short_period_of(&j3).unwrap();
        assert_eq!(sp, [c(-9.7588, 0.0), c(-6.7913, 0.0)]);
        assert!((w_ph - 0.3263).abs() < 1e-4 && (z_ph - 0.1023).abs() < 1e-3);
        // A conventional aircraft: the fast pair, with a real pole (the
        // propeller's) faster than it and the altitude's near zero.
        let c172 = [
            c(-3.9, 5.0),
            c(-3.9, -5.0),
            c(-12.0, 0.0),
            c(-0.02, 0.2),
            c(-0.02, -0.2),
            c(-1e-4, 0.0),
        ];
        let (sp, w_ph, _) = short_period_of(&c172).unwrap();
        assert_eq!(sp, [c(-3.9, 5.0), c(-3.9, -5.0)]);
        assert!((w_ph - 0.2010).abs() < 1e-3);
        // Two real poles only just faster than the pair: still the pair.
        let near = [c(-4.0, 6.0), c(-4.0, -6.0), c(-15.0, 0.0), c(-20.0, 0.0)];
        assert_eq!(
            short_period_of(&near).unwrap().0,
            [c(-4.0, 6.0), c(-4.0, -6.0)]
        );
        assert!(short_period_of(&[c(-1.0, 0.0)]).is_err());
    }
}
