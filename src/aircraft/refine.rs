//! Refinement of the short-period derivation on JSBSim's full linearisation.
//!
//! The derivation ([`super::matching`]) matches the short-period model
//! exactly, but JSBSim's airframe also has a phugoid, speed and thrust
//! coupling and the alpha-dependent drag; at 18 m/s the phugoid's tail alone
//! lifts the magnitude by about 1.1 dB at 2 rad/s. The refinement corrects
//! the four fitted coefficients `p = (Cm_alpha, Cm_q, CL_de, Cm_de)` so that
//! the full model (times the command-path lag of the hypothesis) matches
//! delay-free `Q_d` over the paper's band.
//!
//! # Formula
//! ```text
//! minimise sum r_k^6,  r(p) = [ dB_i / 1 dB,  deg_i / 5 deg,  (p_sp - p_sp*)/|p_sp*| / 0.03,  (z - z*)/|z*| / 0.05 ]
//! dB_i  = 20 log10 |G L / Q_d|(j w_i),  deg_i = arg(G L / Q_d)(j w_i),  w_i = logspace(2, 40, 20)
//! Gauss-Newton with Levenberg damping on relative coordinates p_k = p0_k (1 + t_k),
//! Jacobian by forward differences (dt = 1e-3), each residual = one trim + one FGLinearization
//! ```
//! The residuals are scaled by the acceptance tolerances of the issue (1 dB,
//! 5 deg, 3 % on the short-period pole, 5 % on the zero), so a solution with
//! every scaled residual below one meets them all.

use std::path::Path;

use num_complex::Complex64;
use serde::Serialize;

use super::matching::{Airframe, ShortPeriodTarget};
use super::trim::{trim_with, TrimOptions, TrimPoint};
use super::{
    command_path_lag_for, linearize_pitch, load_from, xml, AircraftError, PitchModel, ENVELOPE_M_S,
};
use crate::lti::{logspace, TransferFunction};

/// Band of the match ([Paper, sec. 3]: "the frequency range of interest is
/// between 2 and 40 rad/s").
pub const BAND_RAD_S: (f64, f64) = (2.0, 40.0);
/// Number of log-spaced frequencies in the band.
pub const BAND_POINTS: usize = 20;

/// Error of the model against delay-free `Q_d` at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandPointError {
    /// Frequency, rad/s.
    pub omega_rad_s: f64,
    /// |Q_d| in dB.
    pub qd_mag_db: f64,
    /// Phase of Q_d (delay-free), deg.
    pub qd_phase_deg: f64,
    /// |G L| in dB (airframe times command-path lag).
    pub model_mag_db: f64,
    /// Phase of G L, deg.
    pub model_phase_deg: f64,
    /// Magnitude error, dB.
    pub mag_err_db: f64,
    /// Phase error, deg (wrapped to +-180).
    pub phase_err_deg: f64,
}

/// What an airframe is matched to: the model (its delay is dropped: it
/// belongs to the harness's command path), the band of the match and the
/// envelope its trims are taken in.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineTarget {
    /// The identified pitch-rate model (delay ignored).
    pub model: TransferFunction,
    /// Band of the match, rad/s.
    pub band_rad_s: (f64, f64),
    /// Speeds the trims may use, m/s.
    pub envelope_m_s: (f64, f64),
    /// The command path the airframe flies behind (`None`: the
    /// hypothesis' own, [`super::command_path_lag_for`]): the sizing's
    /// element ([`super::sizing`]).
    pub command_path: Option<TransferFunction>,
    /// What the airframe itself realises, for the pole and zero residuals
    /// (`None`: the model, mirrored under the physical hypothesis).
    pub airframe: Option<ShortPeriodTarget>,
}

impl RefineTarget {
    /// The paper's target for `qd`: the band [`BAND_RAD_S`] and the
    /// envelope [`ENVELOPE_M_S`].
    pub fn paper(qd: &TransferFunction) -> Self {
        Self {
            model: qd.clone(),
            band_rad_s: BAND_RAD_S,
            envelope_m_s: ENVELOPE_M_S,
            command_path: None,
            airframe: None,
        }
    }
}

/// Band errors of `model` (times the hypothesis' lag) against `qd`'s
/// rational part at `n` log-spaced frequencies of [`BAND_RAD_S`].
///
/// # Errors
/// Toolbox errors.
pub fn band_errors(
    model: &TransferFunction,
    lag: Option<&TransferFunction>,
    qd: &TransferFunction,
    n: usize,
) -> Result<Vec<BandPointError>, AircraftError> {
    band_errors_in(model, lag, qd, BAND_RAD_S, n)
}

/// [`band_errors`] over a given band `(w_lo, w_hi)`, rad/s.
///
/// # Errors
/// Toolbox errors (a bad band).
pub fn band_errors_in(
    model: &TransferFunction,
    lag: Option<&TransferFunction>,
    qd: &TransferFunction,
    band_rad_s: (f64, f64),
    n: usize,
) -> Result<Vec<BandPointError>, AircraftError> {
    let qd = qd.rational_part();
    let w = logspace(band_rad_s.0, band_rad_s.1, n)?;
    Ok(w.iter()
        .map(|&w| {
            let s = Complex64::new(0.0, w);
            let mut g = model.eval(s);
            if let Some(l) = lag {
                g *= l.eval(s);
            }
            let q = qd.eval(s);
            let r = g / q;
            BandPointError {
                omega_rad_s: w,
                qd_mag_db: 20.0 * q.norm().log10(),
                qd_phase_deg: q.arg().to_degrees(),
                model_mag_db: 20.0 * g.norm().log10(),
                model_phase_deg: g.arg().to_degrees(),
                mag_err_db: 20.0 * r.norm().log10(),
                phase_err_deg: r.arg().to_degrees(),
            }
        })
        .collect())
}

/// One evaluated airframe: its trim and pitch model at the trim speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The trim point.
    pub trim: TrimPoint,
    /// The pitch model there.
    pub model: PitchModel,
    /// Band errors against Q_d (with the lag).
    pub band: Vec<BandPointError>,
    /// Relative distance of the short-period pole from Q_d's.
    pub pole_err_rel: f64,
    /// Relative error of the effective zero.
    pub zero_err_rel: f64,
}

impl Evaluation {
    /// Largest |magnitude error| over the band, dB.
    pub fn max_mag_err_db(&self) -> f64 {
        self.band
            .iter()
            .fold(0.0, |m: f64, b| m.max(b.mag_err_db.abs()))
    }
    /// Largest |phase error| over the band, deg.
    pub fn max_phase_err_deg(&self) -> f64 {
        self.band
            .iter()
            .fold(0.0, |m: f64, b| m.max(b.phase_err_deg.abs()))
    }
}

/// The short-period pole of `Q_d` (upper half-plane).
pub fn target_pole(t: &ShortPeriodTarget) -> Complex64 {
    let w = t.omega_rad_s();
    let z = t.zeta();
    Complex64::new(-z * w, w * (1.0 - z * z).sqrt())
}

/// Writes `airframe` under `work_root/aircraft/`, loads, trims at its trim
/// speed (Newton trim: JSBSim's trim is not needed for a derivative) and
/// linearises.
///
/// # Errors
/// Write, load, trim and linearisation errors.
pub fn evaluate(
    airframe: &Airframe,
    work_root: &Path,
    qd: &TransferFunction,
) -> Result<Evaluation, AircraftError> {
    evaluate_in(airframe, work_root, &RefineTarget::paper(qd))
}

/// [`evaluate`] against any target (its band, its envelope, its zero's lag).
///
/// # Errors
/// Write, load, trim and linearisation errors.
pub fn evaluate_in(
    airframe: &Airframe,
    work_root: &Path,
    target: &RefineTarget,
) -> Result<Evaluation, AircraftError> {
    let qd = &target.model;
    let h = airframe.hypothesis;
    xml::write_airframe(&work_root.join("aircraft"), h.model_name(), airframe)?;
    let mut fdm = load_from(work_root, h, super::DEFAULT_RATE_HZ)?;
    let opts = TrimOptions {
        try_jsbsim: false,
        envelope_m_s: target.envelope_m_s,
        ..TrimOptions::default()
    };
    let trim = trim_with(&mut fdm, airframe.choices.trim_speed_m_s, 0.0, &opts)?;
    let model = linearize_pitch(&mut fdm)?;
    let t = ShortPeriodTarget::from_tf(qd)?;
    let lag = match &target.command_path {
        Some(l) => Some(l.clone()),
        None => command_path_lag_for(&t, h)?,
    };
    let band = band_errors_in(
        &model.full,
        lag.as_ref(),
        qd,
        target.band_rad_s,
        BAND_POINTS,
    )?;
    let (air, z_air) = airframe_pole_zero(target, &t, h);
    let p = target_pole(&air);
    let pole_err_rel = (model.short_period_poles[0] - p).norm() / p.norm();
    let zero_err_rel = (model.zero_rad_s - z_air).abs() / z_air.abs();
    Ok(Evaluation {
        trim,
        model,
        band,
        pole_err_rel,
        zero_err_rel,
    })
}

/// The short period and zero the airframe itself is matched to: the
/// sizing's airframe target, else the model (its zero mirrored under the
/// physical hypothesis).
fn airframe_pole_zero(
    target: &RefineTarget,
    model: &ShortPeriodTarget,
    h: super::PlantHypothesis,
) -> (ShortPeriodTarget, f64) {
    match target.airframe {
        Some(a) => (a, a.zero_rad_s()),
        None => (
            *model,
            match h {
                super::PlantHypothesis::Identified => model.zero_rad_s(),
                super::PlantHypothesis::Physical => -model.zero_rad_s(),
            },
        ),
    }
}

fn residuals(e: &Evaluation, t: &ShortPeriodTarget, z_air: f64) -> Vec<f64> {
    let mut r: Vec<f64> = e.band.iter().map(|b| b.mag_err_db / 1.0).collect();
    r.extend(e.band.iter().map(|b| b.phase_err_deg / 5.0));
    let p = target_pole(t);
    let d = (e.model.short_period_poles[0] - p) / p.norm();
    r.push(d.re / 0.03);
    r.push(d.im / 0.03);
    r.push((e.model.zero_rad_s - z_air) / z_air.abs() / 0.05);
    // Minimise sum |r|^P (close to the worst case, which the tolerances
    // bound) by Gauss-Newton on rho = sign(r) |r|^(P/2).
    r.iter()
        .map(|v| v.signum() * v.abs().powf(LP_NORM / 2.0))
        .collect()
}

/// Wall-time guard of one refinement, s: checked before every iteration;
/// past it the refinement stops with the best airframe so far
/// ([`Refinement::timed_out`]), which the acceptance then judges. The
/// iteration count bounds the work; this only guards against a pathological
/// case, far beyond a normal refinement (tens of seconds), so that the
/// outcome does not depend on the machine's speed.
pub const TIME_LIMIT_S: f64 = 1200.0;

/// Exponent of the norm minimised by [`refine`]: 6 weights the worst
/// frequency (the phugoid end of the band) far above the rest, as the
/// acceptance test does, while staying smooth for Gauss-Newton.
pub const LP_NORM: f64 = 6.0;

fn with_params(a: &Airframe, t: &[f64; 4], p0: &[f64; 4]) -> Airframe {
    let mut b = *a;
    b.aero.cm_alpha = p0[0] * (1.0 + t[0]);
    b.aero.cm_q = p0[1] * (1.0 + t[1]);
    b.aero.cl_de = p0[2] * (1.0 + t[2]);
    b.aero.cm_de = p0[3] * (1.0 + t[3]);
    // Keep the trim elevon of the derivation near zero at the trim speed.
    b.aero.cm0 = -b.aero.cm_alpha * a.alpha_trim_rad;
    b
}

/// Result of [`refine`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refinement {
    /// The refined airframe.
    pub airframe: Airframe,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// The evaluation of the unrefined derivation.
    pub initial: Evaluation,
    /// Sum of squared scaled residuals per iteration (first: the derivation).
    pub cost_history: Vec<f64>,
    /// Whether it stopped at [`TIME_LIMIT_S`].
    pub timed_out: bool,
}

/// Refines `airframe` (see the module docs) with at most `iterations`
/// Gauss-Newton steps, working in `work_root`.
///
/// # Errors
/// Any evaluation error.
pub fn refine(
    airframe: &Airframe,
    work_root: &Path,
    qd: &TransferFunction,
    iterations: usize,
) -> Result<Refinement, AircraftError> {
    refine_in(airframe, work_root, &RefineTarget::paper(qd), iterations)
}

/// [`refine`] against any target (see [`RefineTarget`]).
///
/// # Errors
/// Any evaluation error.
pub fn refine_in(
    airframe: &Airframe,
    work_root: &Path,
    target: &RefineTarget,
    iterations: usize,
) -> Result<Refinement, AircraftError> {
    let model_t = ShortPeriodTarget::from_tf(&target.model)?;
    let (t, z_air) = airframe_pole_zero(target, &model_t, airframe.hypothesis);
    let p0 = [
        airframe.aero.cm_alpha,
        airframe.aero.cm_q,
        airframe.aero.cl_de,
        airframe.aero.cm_de,
    ];
    let mut th = [0.0; 4];
    let initial = evaluate_in(airframe, work_root, target)?;
    let mut r = residuals(&initial, &t, z_air);
    let cost = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    let mut history = vec![cost(&r)];
    let mut mu = 1e-3;
    let h = 1e-3;
    let started = std::time::Instant::now();
    let mut timed_out = false;
    for _ in 0..iterations {
        if started.elapsed().as_secs_f64() > TIME_LIMIT_S {
            timed_out = true;
            break;
        }
        // Forward-difference Jacobian.
        let m = r.len();
        let mut jac = vec![[0.0; 4]; m];
        for k in 0..4 {
            let mut tp = th;
            tp[k] += h;
            let e = evaluate_in(&with_params(airframe, &tp, &p0), work_root, target)?;
            let rp = residuals(&e, &t, z_air);
            for i in 0..m {
                jac[i][k] = (rp[i] - r[i]) / h;
            }
        }
        // Normal equations (J^T J + mu diag) dt = -J^T r.
        let jm = nalgebra::DMatrix::from_fn(m, 4, |i, k| jac[i][k]);
        let rv = nalgebra::DVector::from_column_slice(&r);
        let jtj = jm.transpose() * &jm;
        let g = -(jm.transpose() * rv);
        let mut improved = false;
        for _ in 0..6 {
            let mut n = jtj.clone();
            for a in 0..4 {
                n[(a, a)] *= 1.0 + mu;
            }
            let Some(dt) = n.lu().solve(&g) else { break };
            let tn = [th[0] + dt[0], th[1] + dt[1], th[2] + dt[2], th[3] + dt[3]];
            let e = evaluate_in(&with_params(airframe, &tn, &p0), work_root, target)?;
            let rn = residuals(&e, &t, z_air);
            if cost(&rn) < cost(&r) {
                th = tn;
                r = rn;
                mu = (mu * 0.3).max(1e-6);
                improved = true;
                break;
            }
            mu *= 10.0;
        }
        history.push(cost(&r));
        if !improved || history.len() > 2 && history[history.len() - 2] - cost(&r) < 1e-6 * cost(&r)
        {
            break;
        }
    }
    let refined = with_params(airframe, &th, &p0);
    // Leave the refined files in the work root.
    let evaluation = evaluate_in(&refined, work_root, target)?;
    Ok(Refinement {
        airframe: refined,
        evaluation,
        initial,
        cost_history: history,
        timed_out,
    })
}
