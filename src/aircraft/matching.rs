//! From the identified pitch dynamics to aerodynamic and inertial values.
//!
//! # Derivation
//!
//! Short-period approximation at constant speed, level flight, body axes
//! through the CG, aerodynamic reference point at the CG, thrust line through
//! the CG (so thrust adds no pitching moment), elevon command `d` normalised
//! to -1..1:
//!
//! ```text
//! alpha' = Za alpha + q + Zd d          q' = Ma alpha + Mq q + Md d
//! Za = -(qbar S CL_a + T) / (m V)       Zd = -qbar S CL_d / (m V)
//! Ma = qbar S c Cm_a / Iyy              Mq = qbar S c (c / 2V) Cm_q / Iyy
//! Md = qbar S c Cm_d / Iyy
//! q/d = (Md s + Ma Zd - Za Md) / (s^2 - (Za + Mq) s + Za Mq - Ma)
//! ```
//!
//! Matching `q/d` to `(b1 s + b0)/(s^2 + a1 s + a0)` (eq. (1), delay-free:
//! `b1 = -106.2`, `b0 = 677`, `a1 = 13.69`, `a0 = 416.7`) gives four
//! equations in five aerodynamic-inertial unknowns; `Za` is not free, it
//! follows from the planform (DATCOM lift slope), the mass and the trim
//! speed. Then, in this order:
//!
//! ```text
//! Mq = -a1 - Za                 (pitch damping takes what the lift does not)
//! Ma = Za Mq - a0               (short-period stiffness)
//! Md = b1                       (initial pitch acceleration per command)
//! Zd = (b0 + Za Md) / Ma        (elevon lift that puts the zero where it is)
//! zero = Za - Ma Zd / Md = Za (1 - SM / l_d)
//! ```
//!
//! where `SM = -Cm_a/CL_a` is the static margin and `l_d = -Cm_d/CL_d` the
//! arm (in chords, behind the CG) at which the elevon's lift acts. A right
//! half-plane zero needs `SM > l_d`: the elevon's lift must act closer to the
//! CG than the neutral point is. The static margin is a design choice
//! (14 % MAC, usual for a flying wing); with it, `Iyy = Cm_a qbar S c / Ma`
//! and `Cm_q`, `Cm_d`, `CL_d` follow.
//!
//! Both hypotheses share the planform, mass, inertia, `Cm_a`, `Cm_q` and
//! `Cm_d`; they differ only in the elevon's lift and in the command sign:
//! - **identified**: `Md = b1 = -106.2` (positive command = trailing edge
//!   down), so `CL_d` comes out near 0.5 `CL_a` per unit command acting
//!   about 0.09 chord behind the CG: an unusually strong, unusually far
//!   forward lifting elevon. That is what a +6.37 rad/s airframe zero takes.
//! - **physical**: the mirror-image airframe `K (1 + s/z)/(...)` with
//!   `z = 6.37`, i.e. `Md = -b1` (positive command = trailing edge up, the
//!   usual "pull" convention), a small negative elevon lift, and the
//!   difference to `Q_d` in the command path as the all-pass
//!   `(1 - s/z)/(1 + s/z)` (`2 atan(w/z)` of lag), so airframe times lag is
//!   `Q_d` exactly.
//!
//! The phugoid is not in the short-period model. Its tail lifts the
//! magnitude at 2 rad/s by about 1 dB at 18 m/s, so [`crate::aircraft::refine`]
//! corrects the four fitted coefficients on JSBSim's full linearisation.

use serde::Serialize;

use super::geometry::{isa_density_kg_m3, Planform, G0_M_S2};
use super::{AircraftError, PlantHypothesis};
use crate::lti::TransferFunction;

/// The delay-free second-order target `(b1 s + b0)/(s^2 + a1 s + a0)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShortPeriodTarget {
    /// Numerator coefficient of `s`, rad/s per unit command.
    pub b1: f64,
    /// Numerator constant, rad/s^2 per unit command.
    pub b0: f64,
    /// Denominator coefficient of `s`, 1/s (`2 zeta w`).
    pub a1: f64,
    /// Denominator constant, 1/s^2 (`w^2`).
    pub a0: f64,
}

impl ShortPeriodTarget {
    /// Reads the target from a (possibly delayed) strictly proper
    /// first-over-second-order transfer function; the delay is dropped.
    ///
    /// # Errors
    /// [`AircraftError::Invalid`] when the orders are not 1 and 2.
    pub fn from_tf(g: &TransferFunction) -> Result<Self, AircraftError> {
        let n = g.num().coeffs();
        let d = g.den().coeffs();
        if d.len() != 3 || n.len() != 2 || d[2] == 0.0 {
            return Err(AircraftError::Invalid(format!(
                "the target must be (b1 s + b0)/(s^2 + a1 s + a0); got numerator degree {} and denominator degree {}",
                n.len().saturating_sub(1),
                d.len().saturating_sub(1)
            )));
        }
        Ok(Self {
            b1: n[1] / d[2],
            b0: n[0] / d[2],
            a1: d[1] / d[2],
            a0: d[0] / d[2],
        })
    }
    /// Short-period natural frequency, rad/s.
    pub fn omega_rad_s(&self) -> f64 {
        self.a0.sqrt()
    }
    /// Short-period damping ratio.
    pub fn zeta(&self) -> f64 {
        self.a1 / (2.0 * self.a0.sqrt())
    }
    /// Numerator zero `-b0/b1`, rad/s (positive: right half-plane).
    pub fn zero_rad_s(&self) -> f64 {
        -self.b0 / self.b1
    }
    /// DC gain `b0/a0`, rad/s per unit command.
    pub fn dc_gain(&self) -> f64 {
        self.b0 / self.a0
    }
}

/// Design choices that the paper does not fix (each justified where used).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MatchChoices {
    /// Trim speed the identified model is taken to belong to, m/s.
    pub trim_speed_m_s: f64,
    /// Trim altitude above sea level, m.
    pub altitude_m: f64,
    /// Mass, kg ([Paper, sec. 3]).
    pub mass_kg: f64,
    /// Static margin, fraction of the MAC.
    pub static_margin: f64,
    /// Elevon travel for a unit command, rad.
    pub elevon_max_rad: f64,
    /// Zero-alpha lift coefficient (reflexed section, washout).
    pub cl0: f64,
    /// Maximum shaft power of each of the two motors, W (the paper's wing:
    /// 120 W; [`super::sizing`] scales it with a searched airframe's size
    /// and speed).
    pub motor_power_w: f64,
    /// Propeller size against the paper's 7 in (diameter times it, rotor
    /// inertia times its fifth power).
    pub prop_scale: f64,
    /// Roll inertia, kg m^2 (the paper's wing: 0.040).
    pub ixx_kg_m2: f64,
}

impl Default for MatchChoices {
    fn default() -> Self {
        Self {
            trim_speed_m_s: super::NOMINAL_SPEED_M_S,
            altitude_m: super::TRIM_ALTITUDE_M,
            mass_kg: 0.85,
            static_margin: 0.14,
            elevon_max_rad: 20f64.to_radians(),
            cl0: 0.05,
            motor_power_w: 120.0,
            prop_scale: 1.0,
            ixx_kg_m2: 0.040,
        }
    }
}

/// Dimensional short-period derivatives at the trim point (SI, 1/s, 1/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShortPeriodDerivatives {
    /// `Z_alpha`, 1/s.
    pub z_alpha: f64,
    /// `Z_delta`, 1/s per unit command.
    pub z_delta: f64,
    /// `M_alpha`, 1/s^2.
    pub m_alpha: f64,
    /// `M_q`, 1/s.
    pub m_q: f64,
    /// `M_delta`, 1/s^2 per unit command.
    pub m_delta: f64,
}

impl ShortPeriodDerivatives {
    /// The transfer function `q/d` of the short-period model.
    ///
    /// # Errors
    /// From [`TransferFunction::from_descending`].
    pub fn q_over_delta(&self) -> Result<TransferFunction, AircraftError> {
        Ok(TransferFunction::from_descending(
            &[
                self.m_delta,
                self.m_alpha * self.z_delta - self.z_alpha * self.m_delta,
            ],
            &[
                1.0,
                -(self.z_alpha + self.m_q),
                self.z_alpha * self.m_q - self.m_alpha,
            ],
            0.0,
        )?)
    }
}

/// All coefficients of one airframe (per rad of elevon deflection, trailing
/// edge down positive, unless stated).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AeroCoefficients {
    /// Lift at zero alpha.
    pub cl0: f64,
    /// Lift slope, per rad.
    pub cl_alpha: f64,
    /// Zero-lift drag.
    pub cd0: f64,
    /// Induced-drag factor.
    pub k_induced: f64,
    /// Pitching moment at zero alpha and elevon (reflex), about the CG.
    pub cm0: f64,
    /// Static stability `Cm_alpha`, per rad.
    pub cm_alpha: f64,
    /// Pitch damping `Cm_q` (per `q c / 2V`).
    pub cm_q: f64,
    /// Elevon lift, per rad (symmetric deflection).
    pub cl_de: f64,
    /// Elevon pitching moment, per rad (symmetric deflection).
    pub cm_de: f64,
    /// Elevon drag, per rad^2.
    pub cd_de2: f64,
    /// Side force due to sideslip, per rad.
    pub cy_beta: f64,
    /// Dihedral effect (sweep + winglets), per rad.
    pub cl_beta: f64,
    /// Roll damping (per `p b / 2V`).
    pub cl_p: f64,
    /// Roll due to yaw rate (per `r b / 2V`).
    pub cl_r: f64,
    /// Roll per rad of antisymmetric elevon.
    pub cl_da: f64,
    /// Weathercock stability (winglets), per rad.
    pub cn_beta: f64,
    /// Yaw due to roll rate (per `p b / 2V`).
    pub cn_p: f64,
    /// Yaw damping (per `r b / 2V`).
    pub cn_r: f64,
    /// Adverse yaw per rad of antisymmetric elevon.
    pub cn_da: f64,
    /// Stall angle, rad (linear lift below it).
    pub alpha_stall_rad: f64,
    /// Negative stall angle, rad.
    pub alpha_stall_neg_rad: f64,
}

/// The complete airframe of one hypothesis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Airframe {
    /// Which hypothesis.
    pub hypothesis: PlantHypothesis,
    /// Planform.
    pub planform: Planform,
    /// The design choices used.
    pub choices: MatchChoices,
    /// Aerodynamic coefficients.
    pub aero: AeroCoefficients,
    /// Sign from the pitch command to the symmetric elevon deflection
    /// (+1: positive command = trailing edge down).
    pub pitch_sign: f64,
    /// Roll inertia, kg m^2.
    pub ixx_kg_m2: f64,
    /// Pitch inertia, kg m^2 (derived).
    pub iyy_kg_m2: f64,
    /// Yaw inertia, kg m^2.
    pub izz_kg_m2: f64,
    /// CG behind the root leading edge, m.
    pub x_cg_m: f64,
    /// Maximum shaft power of each of the two motors, W.
    pub motor_power_w: f64,
    /// Dimensional derivatives at the trim point (from the derivation).
    pub derivatives: ShortPeriodDerivatives,
    /// Trim alpha of the derivation, rad.
    pub alpha_trim_rad: f64,
}

impl Airframe {
    /// Elevon lift arm behind the CG, chords: `-Cm_d / CL_d`.
    pub fn elevon_arm_chords(&self) -> f64 {
        -self.aero.cm_de / self.aero.cl_de
    }
    /// Static margin, chords: `-Cm_a / CL_a`.
    pub fn static_margin(&self) -> f64 {
        -self.aero.cm_alpha / self.aero.cl_alpha
    }
    /// Pitch radius of gyration, m.
    pub fn pitch_radius_of_gyration_m(&self) -> f64 {
        (self.iyy_kg_m2 / self.choices.mass_kg).sqrt()
    }
}

/// The airframe zero each hypothesis is built for: the identified one as
/// identified, the physical one mirrored into the left half-plane.
fn airframe_target(target: &ShortPeriodTarget, h: PlantHypothesis) -> ShortPeriodTarget {
    match h {
        PlantHypothesis::Identified => *target,
        PlantHypothesis::Physical => ShortPeriodTarget {
            b1: -target.b1,
            ..*target
        },
    }
}

/// Derives one airframe from the target by the short-period relations (see
/// the module documentation).
///
/// # Errors
/// [`AircraftError::Invalid`] when the relations give a non-physical result
/// (negative inertia, no stable static margin, non-finite values).
pub fn derive_airframe(
    target: &ShortPeriodTarget,
    hypothesis: PlantHypothesis,
    planform: &Planform,
    choices: &MatchChoices,
) -> Result<Airframe, AircraftError> {
    let t = airframe_target(target, hypothesis);
    let v = choices.trim_speed_m_s;
    let m = choices.mass_kg;
    let rho = isa_density_kg_m3(choices.altitude_m);
    let qbar = 0.5 * rho * v * v;
    let s = planform.area_m2();
    let c = planform.mac_m();
    let cl_alpha = planform.lift_slope_per_rad();
    let k = planform.induced_drag_factor();
    let cl_trim = m * G0_M_S2 / (qbar * s);
    let cd_trim = planform.cd0 + k * cl_trim * cl_trim;
    let thrust_n = qbar * s * cd_trim;
    let alpha_trim_rad = (cl_trim - choices.cl0) / cl_alpha;
    // Short-period relations, solved in order (module docs).
    let z_alpha = -(qbar * s * cl_alpha + thrust_n) / (m * v);
    let m_q = -t.a1 - z_alpha;
    let m_alpha = z_alpha * m_q - t.a0;
    let m_delta = t.b1;
    let z_delta = (t.b0 + z_alpha * m_delta) / m_alpha;
    let cm_alpha = -choices.static_margin * cl_alpha;
    let iyy = cm_alpha * qbar * s * c / m_alpha;
    if !(iyy.is_finite() && iyy > 0.0) || m_q >= 0.0 {
        return Err(AircraftError::Invalid(format!(
            "short-period relations give Iyy = {iyy} kg m^2 and M_q = {m_q} 1/s at {v} m/s: \
             no statically stable, damped airframe has these dynamics (raise the trim speed)"
        )));
    }
    let cm_q = m_q * iyy / (qbar * s * c * c / (2.0 * v));
    // Trailing edge down pitches the nose down (Cm_de < 0): the command
    // sense follows the sign of Md (the paper's identified Md < 0: +1, TE
    // down; its physical mirror Md > 0: -1, TE up, the usual "pull").
    let sign = if m_delta < 0.0 { 1.0 } else { -1.0 };
    // Per unit command, then per rad of trailing-edge-down deflection.
    let cm_d_cmd = m_delta * iyy / (qbar * s * c);
    let cl_d_cmd = -z_delta * m * v / (qbar * s);
    let per_rad = 1.0 / (sign * choices.elevon_max_rad);
    let aero = AeroCoefficients {
        cl0: choices.cl0,
        cl_alpha,
        cd0: planform.cd0,
        k_induced: k,
        cm0: -cm_alpha * alpha_trim_rad,
        cm_alpha,
        cm_q,
        cl_de: cl_d_cmd * per_rad,
        cm_de: cm_d_cmd * per_rad,
        cd_de2: 0.3,
        // Lateral: swept wing with winglets (see the match report).
        cy_beta: -0.30,
        cl_beta: -0.12,
        cl_p: -0.45,
        cl_r: 0.06,
        cl_da: 0.25,
        cn_beta: 0.045,
        cn_p: -0.04,
        cn_r: -0.08,
        cn_da: -0.01,
        alpha_stall_rad: 11f64.to_radians(),
        alpha_stall_neg_rad: (-9f64).to_radians(),
    };
    let x_cg_m = planform.neutral_point_x_m() - choices.static_margin * c;
    let ixx = choices.ixx_kg_m2;
    Ok(Airframe {
        hypothesis,
        planform: *planform,
        choices: *choices,
        aero,
        pitch_sign: sign,
        ixx_kg_m2: ixx,
        iyy_kg_m2: iyy,
        izz_kg_m2: ixx + iyy,
        x_cg_m,
        motor_power_w: choices.motor_power_w,
        derivatives: ShortPeriodDerivatives {
            z_alpha,
            z_delta,
            m_alpha,
            m_q,
            m_delta,
        },
        alpha_trim_rad,
    })
}

/// Largest elevon lift slope accepted, per unit of the wing's `CL_alpha`
/// (per rad of deflection). An all-moving wing has exactly `CL_alpha`; the
/// paper's identified hypothesis already needs 1.23 (see the match report),
/// so the bound admits it with room and refuses what no surface gives.
pub const MAX_ELEVON_LIFT_PER_CL_ALPHA: f64 = 1.5;
/// Pitch radius of gyration accepted, as a fraction of the wing's length
/// (root leading edge to tip trailing edge): from mass packed within a tenth
/// of the length of the CG to mass spread beyond the wing. The paper's wing
/// has 0.26.
pub const RADIUS_OF_GYRATION_PER_LENGTH: (f64, f64) = (0.1, 1.0);
/// Margin kept below the stall angle at trim, rad.
pub const TRIM_STALL_MARGIN_RAD: f64 = 0.035;

/// Checks that a derived airframe is one a flying wing can be: an inertia
/// the wing can carry, an elevon lift a surface can give, the elevon's lift
/// behind the CG, trim below the stall. Each refusal says why in the
/// model's terms (short period, zero) and what to change.
///
/// # Errors
/// [`AircraftError::Implausible`] with the reason.
pub fn check_plausible(a: &Airframe, target: &ShortPeriodTarget) -> Result<(), AircraftError> {
    let h = a.hypothesis;
    let fail = |reason: String| AircraftError::Implausible {
        hypothesis: h.id(),
        reason,
    };
    let p = &a.planform;
    let length = p.length_m();
    let k = a.pitch_radius_of_gyration_m();
    let (kmin, kmax) = RADIUS_OF_GYRATION_PER_LENGTH;
    if k < kmin * length {
        return Err(fail(format!(
            "the short period ({:.3} rad/s) is too fast for the inertia of this wing: it needs a pitch \
             radius of gyration of {k:.4} m, under {kmin} of the {length:.3} m wing length (Iyy grows with \
             the static margin: raise [airframe] static_margin, or fly a smaller wing)",
            target.omega_rad_s()
        )));
    }
    if k > kmax * length {
        return Err(fail(format!(
            "the short period ({:.3} rad/s) is too slow for this wing: it needs a pitch radius of \
             gyration of {k:.3} m, beyond the {length:.3} m wing length (lower [airframe] \
             static_margin, or fly a larger wing)",
            target.omega_rad_s()
        )));
    }
    let arm = a.elevon_arm_chords();
    if !(arm.is_finite() && arm > 0.0) {
        return Err(fail(format!(
            "the zero at {:+.3} rad/s is unreachable with a trailing-edge elevon: it needs the \
             elevon's lift to act {:.3} MAC ahead of the CG (a left-half-plane zero must be slower \
             than |Za| = {:.3} rad/s)",
            target.zero_rad_s()
                * if h == PlantHypothesis::Physical {
                    -1.0
                } else {
                    1.0
                },
            -arm,
            a.derivatives.z_alpha.abs()
        )));
    }
    let lift = a.aero.cl_de.abs() / a.aero.cl_alpha;
    if lift > MAX_ELEVON_LIFT_PER_CL_ALPHA {
        return Err(fail(format!(
            "the zero at {:+.3} rad/s with this gain is unreachable with bounded elevon lift: it needs an elevon \
             lift slope of {:.2} per rad, {lift:.2} times the wing's CL_alpha (at most \
             {MAX_ELEVON_LIFT_PER_CL_ALPHA} accepted; an all-moving wing has 1)",
            target.zero_rad_s()
                * if h == PlantHypothesis::Physical {
                    -1.0
                } else {
                    1.0
                },
            a.aero.cl_de.abs()
        )));
    }
    if a.alpha_trim_rad > a.aero.alpha_stall_rad - TRIM_STALL_MARGIN_RAD {
        return Err(fail(format!(
            "trim at {} m/s needs alpha {:.2} deg, within 2 deg of the {:.0} deg stall (raise \
             speed_m_s or lower mass_kg)",
            a.choices.trim_speed_m_s,
            a.alpha_trim_rad.to_degrees(),
            a.aero.alpha_stall_rad.to_degrees()
        )));
    }
    Ok(())
}

/// The static margin that gives the derivation a pitch inertia `iyy_kg_m2`:
/// `Ma` does not depend on the static margin (`Za` from the planform,
/// `Mq = -a1 - Za`, `Ma = Za Mq - a0`), so `Iyy = Cm_a qbar S c / Ma`
/// inverts to
///
/// # Formula
/// ```text
/// SM = -Cm_a / CL_a = -Ma Iyy / (qbar S c CL_a)
/// ```
///
/// # Errors
/// From [`derive_airframe`] (run once with the given choices to get `Ma`);
/// [`AircraftError::Invalid`] for a non-positive or non-finite inertia.
pub fn static_margin_for_iyy(
    target: &ShortPeriodTarget,
    planform: &Planform,
    choices: &MatchChoices,
    iyy_kg_m2: f64,
) -> Result<f64, AircraftError> {
    if !(iyy_kg_m2.is_finite() && iyy_kg_m2 > 0.0) {
        return Err(AircraftError::Invalid(format!(
            "iyy_kg_m2 = {iyy_kg_m2} must be finite and > 0"
        )));
    }
    let a = derive_airframe(target, PlantHypothesis::Identified, planform, choices)?;
    let rho = isa_density_kg_m3(choices.altitude_m);
    let qbar = 0.5 * rho * choices.trim_speed_m_s * choices.trim_speed_m_s;
    Ok(-a.derivatives.m_alpha * iyy_kg_m2
        / (qbar * planform.area_m2() * planform.mac_m() * planform.lift_slope_per_rad()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn qd_target() -> ShortPeriodTarget {
        // [Paper, eq. (1)], delay-free.
        ShortPeriodTarget {
            b1: -106.2,
            b0: 677.0,
            a1: 13.69,
            a0: 416.7,
        }
    }

    #[test]
    fn derived_short_period_model_reproduces_the_target_exactly() {
        let t = qd_target();
        for h in PlantHypothesis::ALL {
            let a = derive_airframe(&t, h, &Planform::default(), &MatchChoices::default()).unwrap();
            let g = a.derivatives.q_over_delta().unwrap();
            let back = ShortPeriodTarget::from_tf(&g).unwrap();
            let b1 = match h {
                PlantHypothesis::Identified => t.b1,
                PlantHypothesis::Physical => -t.b1,
            };
            // The relations are solved in closed form: round-off only.
            assert_relative_eq!(back.a1, t.a1, max_relative = 1e-12);
            assert_relative_eq!(back.a0, t.a0, max_relative = 1e-12);
            assert_relative_eq!(back.b1, b1, max_relative = 1e-12);
            assert_relative_eq!(back.b0, t.b0, max_relative = 1e-12);
        }
    }

    #[test]
    fn identified_needs_a_strong_forward_elevon_physical_does_not() {
        let t = qd_target();
        let p = Planform::default();
        let c = MatchChoices::default();
        let id = derive_airframe(&t, PlantHypothesis::Identified, &p, &c).unwrap();
        let ph = derive_airframe(&t, PlantHypothesis::Physical, &p, &c).unwrap();
        // Issue 4's short-period analysis: elevon lift per unit command of
        // 0.35-0.6 CL_alpha acting about 0.1 chord behind the CG.
        let per_cmd = id.aero.cl_de * c.elevon_max_rad / id.aero.cl_alpha;
        assert!((0.35..=0.6).contains(&per_cmd), "{per_cmd}");
        assert!(id.elevon_arm_chords() > 0.0 && id.elevon_arm_chords() < 0.15);
        // RHP zero needs SM > arm; the physical airframe has SM < arm.
        assert!(id.static_margin() > id.elevon_arm_chords());
        assert!(ph.static_margin() < ph.elevon_arm_chords());
        // Same inertia and pitching moments, opposite command sense.
        assert_relative_eq!(id.iyy_kg_m2, ph.iyy_kg_m2);
        assert_relative_eq!(id.aero.cm_de, ph.aero.cm_de, max_relative = 1e-12);
        assert_eq!(id.pitch_sign, -ph.pitch_sign);
    }

    #[test]
    fn lift_slope_and_planform_follow_the_paper_geometry() {
        let p = Planform::default();
        // Length 0.45 m = tip set-back 0.6 tan 30 + tip chord.
        assert_relative_eq!(
            0.6 * p.sweep_le_rad.tan() + p.tip_chord_m,
            0.45,
            max_relative = 1e-12
        );
        // DATCOM slope of an A = 6.7, 30 deg wing: between 3.5 and 4.5 per rad.
        let a = p.lift_slope_per_rad();
        assert!((3.5..4.5).contains(&a), "{a}");
        assert!(p.lift_slope_per_rad() < 2.0 * std::f64::consts::PI);
    }

    #[test]
    fn too_fast_a_trim_speed_is_refused() {
        let c = MatchChoices {
            trim_speed_m_s: 40.0,
            ..MatchChoices::default()
        };
        // At 40 m/s Za alone exceeds the identified damping: Mq would be > 0.
        let e = derive_airframe(
            &qd_target(),
            PlantHypothesis::Identified,
            &Planform::default(),
            &c,
        );
        assert!(e.is_err());
    }
}
