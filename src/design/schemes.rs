//! The four control schemes of Table 2, designed by code from `Q_d`.
//!
//! - **IMC-s** (sec. 5.2): one pitch-angle loop, the SIMC PI (16)-(17) on
//!   model (15), 2-DoF pre-filter and feedforward (19).
//! - **IMC-i** (sec. 5.3): inner IMC rate loop (20)-(23) on `Q_ds2`, outer
//!   IMC controller `K'_Theta` on model (24) reduced to `K'_Theta,red`, and
//!   the outer pre-filter / feedforward (25).
//! - **LS-i** (sec. 5.3.2, "Outer Loop Simplest (1-DoF Loop Shaping)"): the
//!   same inner loop and a proportional outer controller whose gain is found
//!   by bisection so that the outer-loop sensitivity peak on the original
//!   plant is [`LS_I_TARGET_MS`] (the paper prints no formula, only
//!   Table 2's `Ms = 1.42`).
//! - **PFCD** (sec. 4.3, Figure 8 reconstructed): the comparison scheme of
//!   ref. \[22\] with its published gains (inputs: the paper does not derive them).
//!
//! Ref: [Paper, secs 4.3, 5.2, 5.3, eqs (15)-(25), Table 2].

use serde::Serialize;

use super::error::LtiContext;
use super::imc::{factorize, imc_controller, simc_pi_integrating, two_dof, ImcDesign, PiGains};
use super::models::{
    integrating_delay_model, model_version, outer_model_delayed, outer_model_rational, ModelVersion,
};
use super::reduce::{balanced_reduction, ReductionMethod};
use super::structure::outer_loop;
use super::DesignError;
use crate::lti::{sensitivity_peak, TransferFunction};

pub use super::blocks::{BlockSpec, Scheme, SchemeBlocks, SchemeDesign, SchemeDesignJson};

/// Tuning parameters of the four schemes (the paper's choices as defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignParameters {
    /// IMC-s: SIMC closed-loop time constant `tau_c`, s (sec. 5.2: 0.27).
    pub imc_s_tau_c_s: f64,
    /// IMC-s: damping of `F_r` (eq. (19): 0.85).
    pub imc_s_fr_damping: f64,
    /// IMC-s: time constant `1/omega_n` of `F_r`, s (eq. (19): sqrt(0.05063) = 0.225).
    pub imc_s_fr_time_constant_s: f64,
    /// IMC-i inner: IMC filter time constant `tau_0`, s (eq. (20): 0.22).
    pub inner_tau_f_s: f64,
    /// IMC-i inner: `F_r = 1/(tau s + 1)^2` time constant, s (0.22).
    pub inner_fr_tau_s: f64,
    /// IMC-i outer: IMC filter time constant, s (0.22).
    pub outer_tau_f_s: f64,
    /// IMC-i outer: `F_r = 1/(tau s + 1)^2` time constant, s (eq. (25): 0.5).
    pub outer_fr_tau_s: f64,
    /// LS-i: target outer-loop sensitivity peak (Table 2: 1.42).
    pub ls_i_target_ms: f64,
}

/// Table 2's sensitivity peak of LS-i, the LS-i tuning target.
pub const LS_I_TARGET_MS: f64 = 1.42;

impl Default for DesignParameters {
    fn default() -> Self {
        DesignParameters {
            imc_s_tau_c_s: 0.27,
            imc_s_fr_damping: 0.85,
            imc_s_fr_time_constant_s: 0.225,
            inner_tau_f_s: 0.22,
            inner_fr_tau_s: 0.22,
            outer_tau_f_s: 0.22,
            outer_fr_tau_s: 0.5,
            ls_i_target_ms: LS_I_TARGET_MS,
        }
    }
}

/// The published PFCD gains of ref. \[22\], quoted in [Paper, sec. 4.3].
/// These are inputs: the paper does not derive them.
pub mod pfcd_gains {
    /// `C_qpf = 1.4199 s/(0.01 s + 1)`: gain.
    pub const C_QPF_GAIN: f64 = 1.4199;
    /// `C_qpf`: filter time constant, s.
    pub const C_QPF_TAU_S: f64 = 0.01;
    /// `K_fcq = 0.3085 (s + 0.0032)/s`: gain.
    pub const K_FCQ_GAIN: f64 = 0.3085;
    /// `K_fcq`: zero, rad/s.
    pub const K_FCQ_ZERO_RAD_S: f64 = 0.0032;
    /// `K_ffq`: rate-reference feedforward gain.
    pub const K_FFQ: f64 = 0.01;
    /// `K_fc`: outer pitch-angle gain, (rad/s)/rad.
    pub const K_FC: f64 = 2.5;
}

/// All intermediate results of the IMC-i / LS-i inner-loop design.
#[derive(Debug, Clone, PartialEq)]
pub struct InnerLoopDesign {
    /// The IMC design on `Q_ds2` (eq. (21) is `imc.controller`).
    pub imc: ImcDesign,
    /// `K_pf,r` (eq. (23)).
    pub prefilter: TransferFunction,
    /// `K_ff,r` (eq. (22)).
    pub feedforward: TransferFunction,
}

/// The inner-loop design of sec. 5.3.1 (eqs (20)-(23)) on `Q_ds2` built from `qd`.
///
/// # Errors
/// From the IMC steps.
pub fn inner_loop_design(
    qd: &TransferFunction,
    p: &DesignParameters,
) -> Result<InnerLoopDesign, DesignError> {
    let g = model_version(qd, ModelVersion::Qds2)?;
    let imc = imc_controller(&g, p.inner_tau_f_s, None)?;
    let f_r = super::imc::imc_filter(p.inner_fr_tau_s, 2)?;
    let td = two_dof(&imc.factorization, &f_r)?;
    Ok(InnerLoopDesign {
        imc,
        prefilter: td.prefilter,
        feedforward: td.feedforward,
    })
}

/// The outer IMC design of sec. 5.3.2 on the rational form of (24).
#[derive(Debug, Clone, PartialEq)]
pub struct OuterImcDesign {
    /// The rational design model `(1 - 0.22 s)/(s (1 + 0.22 s)^2)`.
    pub model_rational: TransferFunction,
    /// The delayed form `e^{-0.22 s}/(s (1 + 0.22 s))`.
    pub model_delayed: TransferFunction,
    /// IMC on the rational form, filter order for properness (3): `K'_Theta`.
    pub imc: ImcDesign,
    /// IMC on the delayed form with the printed filter order 2 (reported only).
    pub imc_delayed_n2: ImcDesign,
    /// `K'_Theta,red`: balanced residualisation of `K'_Theta` to first order.
    pub reduced: TransferFunction,
    /// `K^Theta_pf,r` of eq. (25).
    pub prefilter: TransferFunction,
    /// `K^Theta_ff,r` of eq. (25).
    pub feedforward: TransferFunction,
}

/// Outer-loop IMC design (sec. 5.3.2) given the inner pre-filter.
///
/// # Errors
/// From the IMC and reduction steps.
pub fn outer_imc_design(
    inner: &InnerLoopDesign,
    p: &DesignParameters,
) -> Result<OuterImcDesign, DesignError> {
    let model_rational = outer_model_rational(&inner.prefilter)?;
    let t_plus = -inner.imc.factorization.plus_rational()?.num().coeff(1);
    let model_delayed = outer_model_delayed(t_plus, p.inner_fr_tau_s)?;
    let imc = imc_controller(&model_rational, p.outer_tau_f_s, None)?;
    let imc_delayed_n2 = imc_controller(&model_delayed, p.outer_tau_f_s, Some(2))?;
    let reduced = balanced_reduction(&imc.controller, 1, ReductionMethod::MatchDc)?.tf;
    let f_r = super::imc::imc_filter(p.outer_fr_tau_s, 2)?;
    let td = two_dof(&factorize(&model_delayed)?, &f_r)?;
    Ok(OuterImcDesign {
        model_rational,
        model_delayed,
        imc,
        imc_delayed_n2,
        reduced,
        prefilter: td.prefilter,
        feedforward: td.feedforward,
    })
}

/// The IMC-s design (sec. 5.2).
#[derive(Debug, Clone, PartialEq)]
pub struct ImcSDesign {
    /// The PI gains of eq. (16).
    pub pi: PiGains,
    /// `k'_1` and `theta'_1` of eq. (15).
    pub model: super::models::IntegratingDelayModel,
    /// `F_r` of eq. (19).
    pub f_r: TransferFunction,
    /// `K_pf,r = (1 - theta'_1 s) F_r`.
    pub prefilter: TransferFunction,
    /// `K_ff,r = s F_r / k'_1`.
    pub feedforward: TransferFunction,
}

/// IMC-s (sec. 5.2, eqs (15)-(19)).
///
/// # Errors
/// From the model and IMC steps; [`DesignError::InvalidParameter`] for a bad `F_r`.
pub fn imc_s_design(
    qd: &TransferFunction,
    p: &DesignParameters,
) -> Result<ImcSDesign, DesignError> {
    let model = integrating_delay_model(qd)?;
    let pi = simc_pi_integrating(model.gain, model.effective_delay_s, p.imc_s_tau_c_s)?;
    let (z, t) = (p.imc_s_fr_damping, p.imc_s_fr_time_constant_s);
    if !(z > 0.0 && t > 0.0 && z.is_finite() && t.is_finite()) {
        return Err(DesignError::InvalidParameter {
            what: "IMC-s F_r damping / time constant",
            value: if z > 0.0 { t } else { z },
            expected: "finite values > 0",
        });
    }
    // F_r = 1/(1 + 2 zeta tau s + tau^2 s^2), eq. (19).
    let f_r = TransferFunction::from_ascending(&[1.0], &[1.0, 2.0 * z * t, t * t], 0.0)
        .ctx("F_r (eq. (19))")?;
    let td = two_dof(&factorize(&model.to_tf()?)?, &f_r)?;
    Ok(ImcSDesign {
        pi,
        model,
        f_r,
        prefilter: td.prefilter,
        feedforward: td.feedforward,
    })
}

/// Frequency range of every sensitivity peak of the designs, rad/s.
pub const PEAK_RANGE_RAD_S: (f64, f64) = (1e-3, 1e3);

/// Designs one scheme from the identified model `qd`.
///
/// # Errors
/// From the design steps; [`DesignError::Tuning`] when the LS-i bisection
/// finds no gain.
pub fn design_scheme(
    scheme: Scheme,
    qd: &TransferFunction,
    p: &DesignParameters,
) -> Result<SchemeDesign, DesignError> {
    match scheme {
        Scheme::ImcS => {
            let d = imc_s_design(qd, p)?;
            Ok(SchemeDesign {
                scheme,
                blocks: SchemeBlocks {
                    outer_prefilter: Some(d.prefilter.clone()),
                    outer_feedback: d.pi.to_tf()?,
                    outer_feedforward: Some(d.feedforward.clone()),
                    inner_prefilter: None,
                    inner_feedback: None,
                    inner_feedforward: None,
                    parallel_compensator: None,
                    inner_q: None,
                    inner_model: None,
                },
                parameters: vec![
                    ("k1_prime", d.model.gain),
                    ("theta1_prime_s", d.model.effective_delay_s),
                    ("lag_tau_s", d.model.lag_time_constant_s),
                    ("tau_c_s", p.imc_s_tau_c_s),
                    ("kc", d.pi.kc),
                    ("tau_i_s", d.pi.tau_i_s),
                    ("fr_damping", p.imc_s_fr_damping),
                    ("fr_time_constant_s", p.imc_s_fr_time_constant_s),
                ],
                extra: vec![("F_r", d.f_r), ("Theta_d_tilde", d.model.to_tf()?)],
                notes: vec![
                    "eq. (15): theta1' = theta + T_z + sqrt(b) (computed 0.2691 s; paper rounds to 0.27)",
                    "eq. (19): K_ff,r = (Theta~_d^-)^{-1} F_r = s F_r / k1' (the print omits the inverse)",
                    "eq. (19): K_pf,r = (1 - theta1' s) F_r (Taylor, rational pre-filter)",
                ],
            })
        }
        Scheme::ImcI | Scheme::LsI => {
            let inner = inner_loop_design(qd, p)?;
            let (g_model, q) = (inner.imc.plant.clone(), inner.imc.q.clone());
            let mut blocks = SchemeBlocks {
                outer_prefilter: None,
                outer_feedback: TransferFunction::gain(1.0).ctx("placeholder")?,
                outer_feedforward: None,
                inner_prefilter: Some(inner.prefilter.clone()),
                inner_feedback: Some(inner.imc.controller.clone()),
                inner_feedforward: Some(inner.feedforward.clone()),
                parallel_compensator: None,
                inner_q: Some(q),
                inner_model: Some(g_model),
            };
            let mut parameters = vec![
                ("inner_tau_f_s", p.inner_tau_f_s),
                ("inner_filter_order", f64::from(inner.imc.order)),
                ("inner_fr_tau_s", p.inner_fr_tau_s),
            ];
            if scheme == Scheme::ImcI {
                let o = outer_imc_design(&inner, p)?;
                blocks.outer_prefilter = Some(o.prefilter.clone());
                blocks.outer_feedback = o.reduced.clone();
                blocks.outer_feedforward = Some(o.feedforward.clone());
                parameters.push(("outer_tau_f_s", p.outer_tau_f_s));
                parameters.push(("outer_filter_order", f64::from(o.imc.order)));
                parameters.push(("outer_fr_tau_s", p.outer_fr_tau_s));
                Ok(SchemeDesign {
                    scheme,
                    blocks,
                    parameters,
                    extra: vec![
                        ("K_theta_full", o.imc.controller.clone()),
                        ("K_theta_delayed_model_n2", o.imc_delayed_n2.controller.clone()),
                        ("outer_model_rational", o.model_rational.clone()),
                        ("outer_model_delayed", o.model_delayed.clone()),
                    ],
                    notes: vec![
                        "K'_Theta: IMC (13) on the rational form of (24), filter order 3 (smallest for a proper Q; the print says F = 1/(0.22s+1)^2, which on the rational form gives an improper Q, and on the delayed form gives 1.515(1+0.22s)/(1+0.0733s))",
                        "K'_Theta,red: balanced residualisation (MatchDC) of K'_Theta to first order; the scheme uses it (it reproduces Table 2 better than the full K'_Theta)",
                        "eq. (25): 2-DoF on the delayed form of (24): G+ = e^{-0.22s} -> (1 - 0.22s), G- = 1/(s(1+0.22s)), F_r = 1/(0.5s+1)^2",
                    ],
                })
            } else {
                let kp = tune_ls_i_gain(&blocks, qd, p.ls_i_target_ms)?;
                blocks.outer_feedback = TransferFunction::gain(kp).ctx("LS-i gain")?;
                parameters.push(("ls_i_target_ms", p.ls_i_target_ms));
                parameters.push(("k_theta", kp));
                Ok(SchemeDesign {
                    scheme,
                    blocks,
                    parameters,
                    extra: vec![],
                    notes: vec![
                        "LS-i: 1-DoF proportional outer controller K_Theta = k (no pre-filter, no feedforward); k found by bisection so that max|S| of the outer loop (inner loop closed, original Q_d with its exact delay) equals the target (Table 2: 1.42)",
                    ],
                })
            }
        }
        Scheme::Pfcd => {
            use pfcd_gains as g;
            let c_qpf = TransferFunction::from_ascending(
                &[0.0, g::C_QPF_GAIN],
                &[1.0, g::C_QPF_TAU_S],
                0.0,
            )
            .ctx("C_qpf")?;
            let k_fcq = TransferFunction::from_ascending(
                &[g::K_FCQ_GAIN * g::K_FCQ_ZERO_RAD_S, g::K_FCQ_GAIN],
                &[0.0, 1.0],
                0.0,
            )
            .ctx("K_fcq")?;
            Ok(SchemeDesign {
                scheme,
                blocks: SchemeBlocks {
                    outer_prefilter: None,
                    outer_feedback: TransferFunction::gain(g::K_FC).ctx("K_fc")?,
                    outer_feedforward: None,
                    inner_prefilter: None,
                    inner_feedback: Some(k_fcq),
                    inner_feedforward: Some(TransferFunction::gain(g::K_FFQ).ctx("K_ffq")?),
                    parallel_compensator: Some(c_qpf),
                    inner_q: None,
                    inner_model: None,
                },
                parameters: vec![
                    ("c_qpf_gain", g::C_QPF_GAIN),
                    ("c_qpf_tau_s", g::C_QPF_TAU_S),
                    ("k_fcq_gain", g::K_FCQ_GAIN),
                    ("k_fcq_zero_rad_s", g::K_FCQ_ZERO_RAD_S),
                    ("k_ffq", g::K_FFQ),
                    ("k_fc", g::K_FC),
                ],
                extra: vec![],
                notes: vec![
                    "Figure 8 reconstructed: r_q = K_fc (r_theta - theta); augmented rate y_a = q + C_qpf(delta_e) (parallel compensator on the applied command, not delayed; C_apf = e^{-0.0632s} is the plant's own delay, sgn = +1); delta_e = K_fcq (r_q - y_a) + K_ffq r_q",
                    "gains are the published values of ref. [22] (inputs)",
                ],
            })
        }
    }
}

/// Designs all four schemes with the default parameters.
///
/// # Errors
/// As [`design_scheme`].
pub fn design_all(qd: &TransferFunction) -> Result<Vec<SchemeDesign>, DesignError> {
    let p = DesignParameters::default();
    Scheme::ALL
        .iter()
        .map(|&s| design_scheme(s, qd, &p))
        .collect()
}

/// Bisection of the LS-i proportional gain on the outer-loop `Ms`.
fn tune_ls_i_gain(
    blocks: &SchemeBlocks,
    qd: &TransferFunction,
    target_ms: f64,
) -> Result<f64, DesignError> {
    if !(target_ms.is_finite() && target_ms > 1.0) {
        return Err(DesignError::InvalidParameter {
            what: "LS-i target Ms",
            value: target_ms,
            expected: "a finite value > 1",
        });
    }
    let (w0, w1) = PEAK_RANGE_RAD_S;
    let ms_of = |k: f64| -> Result<f64, DesignError> {
        let mut b = blocks.clone();
        b.outer_feedback = TransferFunction::gain(k).ctx("LS-i gain")?;
        let l = outer_loop(&b, qd);
        Ok(sensitivity_peak(&l, w0, w1).ctx("LS-i Ms")?.value)
    };
    // Ms grows monotonically with k on this loop in the range searched
    // (from 1 at k -> 0 to instability); bracket, then bisect.
    let (mut lo, mut hi) = (1e-3, 1e-3);
    while ms_of(hi)? < target_ms {
        lo = hi;
        hi *= 2.0;
        if hi > 1e3 {
            return Err(DesignError::Tuning {
                what: "LS-i gain",
                reason: format!("no gain up to 1e3 reaches Ms = {target_ms}"),
            });
        }
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if ms_of(m)? < target_ms {
            lo = m;
        } else {
            hi = m;
        }
    }
    Ok(0.5 * (lo + hi))
}
