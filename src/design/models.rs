//! The identified pitch-rate model and its modelling-for-control versions.
//!
//! Everything here is built from the identified model of eq. (1) by the
//! toolbox: the nine pitch-rate versions of eqs (1)-(9) (Pade orders 1-3,
//! overall delay, Taylor, slow pole) and the pitch-angle models (14), (15)
//! and (24). No printed coefficient of eqs (2)-(9), (15) or (24) is typed in:
//! the tests compare the computed ones with the print.
//!
//! Ref: [Paper, sec. 3 "Modelling for Control", eqs (1)-(9), (14), (15), (24)];
//! Skogestad (2003) for the half rule used by (15).

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::error::LtiContext;
use super::imc::{factorize, Factorization};
use super::DesignError;
use crate::lti::{pade, slow_pole_delay, taylor_delay, Factor, TransferFunction};

/// Numerator of the identified pitch-rate model, descending powers:
/// `-106.2 s + 677` (1/s per unit normalised elevon). Ref: [Paper, eq. (1)], from \[23\].
pub const QD_NUM_DESCENDING: [f64; 2] = [-106.2, 677.0];
/// Denominator of the identified model, descending: `s^2 + 13.69 s + 416.7`.
/// Ref: [Paper, eq. (1)].
pub const QD_DEN_DESCENDING: [f64; 3] = [1.0, 13.69, 416.7];
/// Dead time of the identified model, s. Ref: [Paper, eq. (1)].
pub const QD_DELAY_S: f64 = 0.0632;

/// The identified pitch-rate model `Q_d(s) = q/delta_e`, eq. (1), with its
/// exact dead time.
///
/// # Formula
/// ```text
/// Q_d(s) = (-106.2 s + 677) e^{-0.0632 s} / (s^2 + 13.69 s + 416.7)
/// ```
///
/// # Errors
/// None in practice (the constants are valid); toolbox errors are forwarded.
///
/// # Examples
/// ```
/// let qd = imcpitch::design::models::identified_qd().unwrap();
/// approx::assert_relative_eq!(qd.dc_gain(), 1.6247, epsilon = 5e-5);
/// ```
pub fn identified_qd() -> Result<TransferFunction, DesignError> {
    TransferFunction::from_descending(&QD_NUM_DESCENDING, &QD_DEN_DESCENDING, QD_DELAY_S)
        .ctx("identified model Q_d (eq. (1))")
}

/// The nine pitch-rate model versions of Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum ModelVersion {
    /// Eq. (1): the identified model with its exact delay.
    Qd,
    /// Eq. (2): delay by a first-order Pade approximant.
    Qdp1,
    /// Eq. (3): second-order Pade.
    Qdp2,
    /// Eq. (4): third-order Pade.
    Qdp3,
    /// Eq. (5): RHP zero folded into an overall delay `theta + T_z`.
    Qds1,
    /// Eq. (6): the overall delay as one RHP zero `(1 - (theta + T_z) s)`.
    Qds2,
    /// Eq. (7): the delay as an extra RHP zero `(1 - theta s)` (Taylor).
    Qds3,
    /// Eq. (8): the overall delay as a slow pole `1/(1 + (theta + T_z) s)`.
    Qds4,
    /// Eq. (9): only the delay as a slow pole `1/(1 + theta s)`.
    Qds5,
}

impl ModelVersion {
    /// All versions in the order of Table 1.
    pub const ALL: [ModelVersion; 9] = [
        ModelVersion::Qd,
        ModelVersion::Qdp1,
        ModelVersion::Qdp2,
        ModelVersion::Qdp3,
        ModelVersion::Qds1,
        ModelVersion::Qds2,
        ModelVersion::Qds3,
        ModelVersion::Qds4,
        ModelVersion::Qds5,
    ];

    /// The row name used in `results/table1.csv` (`Qd`, `Qdp1`, ...).
    pub fn name(self) -> &'static str {
        match self {
            ModelVersion::Qd => "Qd",
            ModelVersion::Qdp1 => "Qdp1",
            ModelVersion::Qdp2 => "Qdp2",
            ModelVersion::Qdp3 => "Qdp3",
            ModelVersion::Qds1 => "Qds1",
            ModelVersion::Qds2 => "Qds2",
            ModelVersion::Qds3 => "Qds3",
            ModelVersion::Qds4 => "Qds4",
            ModelVersion::Qds5 => "Qds5",
        }
    }

    /// The paper's equation number.
    pub fn equation(self) -> u32 {
        match self {
            ModelVersion::Qd => 1,
            ModelVersion::Qdp1 => 2,
            ModelVersion::Qdp2 => 3,
            ModelVersion::Qdp3 => 4,
            ModelVersion::Qds1 => 5,
            ModelVersion::Qds2 => 6,
            ModelVersion::Qds3 => 7,
            ModelVersion::Qds4 => 8,
            ModelVersion::Qds5 => 9,
        }
    }
}

impl fmt::Display for ModelVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ModelVersion {
    type Err = DesignError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ModelVersion::ALL
            .iter()
            .copied()
            .find(|v| v.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| DesignError::BadInput {
                what: "model version",
                reason: format!(
                    "unknown model version {s:?}, expected one of Qd, Qdp1, Qdp2, Qdp3, Qds1, Qds2, Qds3, Qds4, Qds5"
                ),
            })
    }
}

/// The parts of `Q_d` the versions are built from.
#[derive(Debug, Clone, PartialEq)]
pub struct QdParts {
    /// `G+ G-` of `Q_d`: `G+ = (1 - T_z s) e^{-theta s}`.
    pub factorization: Factorization,
    /// Pure dead time `theta`, s (0.0632).
    pub delay_s: f64,
    /// Sum of the RHP-zero time constants `T_z = sum 1/z` (106.2/677 = 0.1569 s).
    pub nmp_time_constant_s: f64,
}

impl QdParts {
    /// The overall delay `theta + T_z` of eqs (5), (6), (8) (0.2201 s),
    /// computed as the sum of the dead time and the RHP-zero time constants
    /// (`(1 - T_z s) ~ e^{-T_z s}`).
    pub fn overall_delay_s(&self) -> f64 {
        self.delay_s + self.nmp_time_constant_s
    }
}

/// Splits `Q_d` into its minimum-phase part, RHP-zero time constant and delay.
///
/// # Errors
/// [`DesignError::BadModel`] when the RHP zeros are not real (then the
/// time-constant sum is undefined), or from [`factorize`].
pub fn qd_parts(qd: &TransferFunction) -> Result<QdParts, DesignError> {
    let factorization = factorize(qd)?;
    let p = factorization.plus.num();
    // prod(1 - T_i s): the sum of T_i is minus the s coefficient; all real by check below.
    let roots = p.roots().ctx("RHP zeros of Q_d")?;
    if roots.iter().any(|r| r.im != 0.0) {
        return Err(DesignError::BadModel {
            what: "Q_d",
            reason: "complex right-half-plane zeros have no time-constant delay equivalent".into(),
        });
    }
    let nmp_time_constant_s = roots.iter().map(|r| 1.0 / r.re).sum();
    Ok(QdParts {
        delay_s: qd.delay_s(),
        nmp_time_constant_s,
        factorization,
    })
}

/// Builds a model version of Table 1 from `Q_d` (eqs (1)-(9)).
///
/// # Formula
/// ```text
/// Q_d   = G- (1 - T_z s) e^{-theta s}               (1)
/// Q_dpn = G- (1 - T_z s) Pade_n(theta)              (2)-(4)
/// Q_ds1 = G- e^{-(theta + T_z) s}                   (5)
/// Q_ds2 = G- (1 - (theta + T_z) s)                  (6)
/// Q_ds3 = G- (1 - T_z s) (1 - theta s)              (7)
/// Q_ds4 = G- / (1 + (theta + T_z) s)                (8)
/// Q_ds5 = G- (1 - T_z s) / (1 + theta s)            (9)
/// ```
///
/// # Errors
/// From [`qd_parts`] and the toolbox.
pub fn model_version(
    qd: &TransferFunction,
    v: ModelVersion,
) -> Result<TransferFunction, DesignError> {
    let parts = qd_parts(qd)?;
    let minus = &parts.factorization.minus;
    let rational = qd.rational_part();
    let theta = parts.delay_s;
    let overall = parts.overall_delay_s();
    let g = match v {
        ModelVersion::Qd => qd.clone(),
        ModelVersion::Qdp1 => rational.series(&pade(theta, 1).ctx("Pade 1 (eq. (2))")?),
        ModelVersion::Qdp2 => rational.series(&pade(theta, 2).ctx("Pade 2 (eq. (3))")?),
        ModelVersion::Qdp3 => rational.series(&pade(theta, 3).ctx("Pade 3 (eq. (4))")?),
        ModelVersion::Qds1 => minus.with_delay(overall).ctx("overall delay (eq. (5))")?,
        ModelVersion::Qds2 => minus.series(&taylor_delay(overall).ctx("Taylor (eq. (6))")?),
        ModelVersion::Qds3 => rational.series(&taylor_delay(theta).ctx("Taylor (eq. (7))")?),
        ModelVersion::Qds4 => minus.series(&slow_pole_delay(overall).ctx("slow pole (eq. (8))")?),
        ModelVersion::Qds5 => rational.series(&slow_pole_delay(theta).ctx("slow pole (eq. (9))")?),
    };
    Ok(g)
}

/// The pitch-angle model of eq. (14): `Theta_d = Q_d / s` (exact delay).
///
/// # Errors
/// Toolbox errors.
pub fn pitch_angle_model(qd: &TransferFunction) -> Result<TransferFunction, DesignError> {
    Ok(qd.series(&TransferFunction::integrator()))
}

/// The integrator-plus-delay approximation of eq. (15).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegratingDelayModel {
    /// `k'_1`: the gain of `Q_d` (1.6247; another model's `G-(0)` times the
    /// gain factors of its cancelled zeros).
    pub gain: f64,
    /// The lag added to the delay: half the lags of `G-` left after its
    /// zeros are cancelled (see [`integrating_delay_model`]). For `Q_d`'s
    /// pair `(1 + a s + b s^2)` it is `tau = sqrt(b)`, the time constant of
    /// the `(tau s + 1)^2` that replaces it with the same natural
    /// frequency, 0.0490 s (paper: 0.05).
    pub lag_time_constant_s: f64,
    /// `theta'_1 = theta + T_z + tau`, s (0.2691; paper 0.27).
    pub effective_delay_s: f64,
}

impl IntegratingDelayModel {
    /// `k'_1 e^{-theta'_1 s} / s`.
    ///
    /// # Errors
    /// Toolbox errors.
    pub fn to_tf(&self) -> Result<TransferFunction, DesignError> {
        TransferFunction::from_time_constants(self.gain, &[], &[], 1, self.effective_delay_s)
            .ctx("eq. (15)")
    }
}

/// Eq. (15): `Theta_d ~ k'_1 e^{-theta'_1 s}/s`.
///
/// The RHP zero goes into the delay (`(1 - T_z s) ~ e^{-T_z s}`), the
/// second-order factor `(1 + a s + b s^2)` is replaced by `(tau s + 1)^2`
/// with the same natural frequency, `tau = sqrt(b)` (0.0490 s; paper
/// 0.05), and that `tau` is "injected as an extra time delay" ([Paper,
/// sec. 5.2], partially following Skogestad's rules):
///
/// # Formula
/// ```text
/// theta'_1 = theta + T_z + sqrt(b) = 0.0632 + 0.1569 + 0.0490 = 0.2691 s  (paper 0.27)
/// k'_1 = G-(0) = 1.6247
/// ```
///
/// # Another `G-`
/// The same steps, read so that they apply to any stable `G-`:
/// 1. every pole of `G-` is a lag: a real pole `1/(1 + T s)` lags by `T`,
///    a complex pair `1/(1 + a s + b s^2)` is `(tau s + 1)^2` with
///    `tau = sqrt(b)` (the paper's step), two lags `tau`;
/// 2. every stable zero `(1 + T0 s)` of `G-` (a complex pair: two `T0 =
///    sqrt(b)`) is cancelled against the lag `tau0` closest to it by
///    Skogestad's numerator rules (2003, sec. 3.2), with `theta = theta +
///    T_z` the delay so far and `tau~0 = min(tau0, 5 theta)`:
///    ```text
///    (T0 s + 1)/(tau0 s + 1) ~ T0/tau0     T0 >= tau0 >= theta       (T1)
///                            ~ T0/theta    T0 >= theta >= tau0       (T1a)
///                            ~ 1           theta >= T0 >= tau0       (T1b)
///                            ~ (tau~0/tau0) / ((tau~0 - T0) s + 1)   tau~0 >= T0 (T3, a lag left)
///    ```
///    (the gain factors go into `k'_1`: above the zero the plant's gain is
///    `T0/tau0` times its DC gain, which is what the loop sees);
/// 3. the lags left are neglected, half of their sum going into the
///    delay: for `Q_d` the pair's two `tau` give the paper's one `tau`.
///
/// ```text
/// k'_1 = G-(0) prod(factors of step 2),   theta'_1 = theta + T_z + (1/2) sum(lags left)
/// ```
///
/// # Errors
/// [`DesignError::BadModel`] when `G-` has a pole or zero at the origin
/// (`Theta = Q/s` would not be a single integrator), or from [`qd_parts`].
pub fn integrating_delay_model(
    qd: &TransferFunction,
) -> Result<IntegratingDelayModel, DesignError> {
    let parts = qd_parts(qd)?;
    let tc = parts
        .factorization
        .minus
        .time_constant_factors()
        .ctx("time-constant form of G- (eq. (15))")?;
    if tc.integrators != 0 {
        return Err(DesignError::BadModel {
            what: "eq. (15)",
            reason: format!(
                "G- has {} pole(s) at the origin (negative: zeros): the pitch angle Q/s would not be a single integrator",
                tc.integrators
            ),
        });
    }
    // Step 1 and 2's inputs: the lags of the poles, the leads of the zeros.
    let split = |fs: &[Factor]| -> Vec<f64> {
        let mut v = Vec::new();
        for f in fs {
            match *f {
                Factor::First { t_s } => v.push(t_s),
                Factor::Second { b_s2, .. } => {
                    v.push(b_s2.sqrt());
                    v.push(b_s2.sqrt());
                }
            }
        }
        v
    };
    let mut lags = split(&tc.poles);
    let leads = split(&tc.zeros);
    let theta = parts.overall_delay_s();
    let mut gain = tc.gain;
    for t0 in leads {
        let Some(k) =
            (0..lags.len()).min_by(|&i, &j| (lags[i] - t0).abs().total_cmp(&(lags[j] - t0).abs()))
        else {
            // No lag left to cancel against: the lead stays (improper G-,
            // refused by the factorisation before this point).
            break;
        };
        let tau0 = lags.remove(k);
        if t0 >= tau0 {
            gain *= if tau0 >= theta {
                t0 / tau0
            } else if t0 >= theta {
                t0 / theta
            } else {
                1.0
            };
        } else {
            let tau_t = tau0.min(5.0 * theta);
            if tau_t >= t0 {
                gain *= tau_t / tau0;
                lags.push(tau_t - t0);
            }
        }
    }
    if lags.iter().any(|t| !(t.is_finite() && *t >= 0.0)) || !gain.is_finite() {
        return Err(DesignError::BadModel {
            what: "eq. (15)",
            reason: format!("G- has a lag that is not a finite time constant >= 0: {lags:?}"),
        });
    }
    let tau = 0.5 * lags.iter().sum::<f64>();
    Ok(IntegratingDelayModel {
        gain,
        lag_time_constant_s: tau,
        effective_delay_s: parts.overall_delay_s() + tau,
    })
}

/// The outer-loop design model of eq. (24), rational form:
/// `Theta/R_Q = K_pf,r / s = (1 - theta s)/(s (1 + theta s)^2)` ("perfect
/// inner control", `Q = K_pf,r R_Q`).
///
/// # Errors
/// Toolbox errors.
pub fn outer_model_rational(
    inner_prefilter: &TransferFunction,
) -> Result<TransferFunction, DesignError> {
    Ok(inner_prefilter.series(&TransferFunction::integrator()))
}

/// The delayed form of eq. (24): `e^{-T s}/(s (1 + tau_r s))`.
///
/// # Formula
/// ```text
/// (1 - T s) / (s (1 + tau_r s)^2)  ~  e^{-T s} / (s (1 + tau_r s))
/// ```
/// `T` is the RHP-zero time constant of the inner pre-filter (the overall
/// delay of `Q_ds2`, 0.2201 s) and `tau_r` the time constant of the inner
/// `F_r` (0.22 s). This follows the print of (24): the zero goes back to a
/// delay and one lag of the double pole is kept. (A Pade reading,
/// `(1 - Ts)/(1 + Ts) ~ e^{-2Ts}`, would give twice the delay; the print
/// keeps one `T`.)
///
/// # Errors
/// [`DesignError::InvalidParameter`] for a negative delay or `tau_r_s <= 0`.
pub fn outer_model_delayed(delay_s: f64, tau_r_s: f64) -> Result<TransferFunction, DesignError> {
    if !(delay_s.is_finite() && delay_s >= 0.0) {
        return Err(DesignError::InvalidParameter {
            what: "eq. (24) delay_s",
            value: delay_s,
            expected: "a finite value >= 0 s",
        });
    }
    if !(tau_r_s.is_finite() && tau_r_s > 0.0) {
        return Err(DesignError::InvalidParameter {
            what: "eq. (24) lag tau_r_s",
            value: tau_r_s,
            expected: "a finite value > 0 s",
        });
    }
    TransferFunction::from_time_constants(1.0, &[], &[Factor::First { t_s: tau_r_s }], 1, delay_s)
        .ctx("eq. (24) delayed form")
}
