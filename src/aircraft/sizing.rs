//! Choosing the flying wing for a model: the airframe the short-period
//! relations ([`super::matching`]) can realise, searched over the choices a
//! vehicle leaves free, and the command-path element that realises what no
//! plausible airframe does.
//!
//! # The airframe search
//! [`super::matching::derive_airframe`] solves the relations on one planform,
//! mass and static margin. Where that airframe fails
//! [`super::matching::check_plausible`] (or misses the checks below), the
//! search varies what the vehicle's `[airframe]` leaves free:
//!
//! - the **trim lift coefficient** `CL` (the wing loading: the mass follows
//!   as `m = CL qbar S / g`). It sets `|Z_alpha| = g (CL_alpha + CD) / (V CL)`,
//!   which must stay below 0.9 of the model's `a1` (the pitch damping
//!   `M_q = -a1 - Z_alpha` keeps at least a tenth of it) and, for a zero in
//!   the left half-plane, above its magnitude (the elevon's lift acts
//!   behind the CG only for a zero slower than `|Z_alpha|`);
//! - the **size** `lambda` (span, chords and length times it: the paper's
//!   1.2 m wing at 1): the pitch radius of gyration must lie within
//!   [`super::matching::RADIUS_OF_GYRATION_PER_LENGTH`] of the length, and
//!   `k / length` scales as `sqrt(SM / lambda)`;
//! - the **static margin** `SM` (sets `Iyy` through `Cm_alpha`);
//! - the **elevon travel** (the elevon's lift per rad of deflection for a
//!   unit command).
//!
//! Bounds of a flying wing of any speed class (stated, [`BOUNDS`]): `CL` in
//! 0.08 .. the lift 2 deg below the stall, also at the envelope's low end;
//! span 0.3-12 m; static margin 0.03-0.30 MAC; elevon travel 10-30 deg.
//! Propulsion follows the size and the speed (the paper's two 120 W motors
//! and 7 in propellers at `lambda = 1`, 18 m/s: power times `lambda^2
//! (V / 18)^3 rho / rho_paper`, propeller diameter times `lambda`), and the
//! roll inertia the mass and span (`0.040 m / 0.85 lambda^2`). Of the
//! feasible airframes the search takes the one nearest the paper's
//! proportions (least squared log-distance of `CL`, `lambda`, `SM` and the
//! travel from 0.2, 1, 0.14 and 20 deg).
//!
//! # The command-path element
//! Where no airframe in the bounds realises the model's `(b1, b0, a1, a0)`
//! (a damping below `|Z_alpha|` at any wing loading, a left-half-plane zero
//! faster than the fastest `|Z_alpha|`, a gain no bounded elevon lift gives,
//! a short period the inertia cannot place), the airframe realises a nearby
//! target `G_a = (b1' s + b0') / (s^2 + a1' s + a0')` with the model's DC
//! gain, and the command path carries
//!
//! ```text
//! E(s) = G(s) / G_a(s) = (b1 s + b0)(s^2 + a1' s + a0') / ((b1' s + b0')(s^2 + a1 s + a0))
//! ```
//!
//! (a first-order lead/lag or all-pass when only the zero moves, a
//! second-order element when the poles do), so that airframe times element is
//! the model exactly, `E(0) = 1`, and `E` is stable (`G_a`'s zero in the left
//! half-plane, or the model's own right-half-plane zero, which then
//! cancels). Of the candidates ([`element_candidates`]: the model's short
//! period, or its frequency scaled by `2^(k/2)`, `k = -4..4`, with the
//! model's damping (below [`MAX_AIRFRAME_ZETA`]) or 0.3-0.9; the model's zero, its mirror, or a
//! left-half-plane zero at 0.2-1 of the candidate's frequency) the one with
//! the smallest element is taken: least `max |20 log10 |E|| + |arg E| / 5
//! deg` over the band.

use serde::Serialize;

use super::geometry::{isa_density_kg_m3, Planform, G0_M_S2};
use super::matching::{
    check_plausible, derive_airframe, Airframe, MatchChoices, ShortPeriodTarget,
};
use super::{AircraftError, PlantHypothesis};
use crate::lti::TransferFunction;

/// What a vehicle's `[airframe]` fixes (`true`: the search may change it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Freedom {
    /// The mass (`[airframe] mass_kg` not given).
    pub mass: bool,
    /// The static margin (none of `static_margin`, `iyy_kg_m2`, `x_cg_m`).
    pub static_margin: bool,
    /// The planform's size (none of `span_m`, `length_m`, `root_chord_m`,
    /// `sweep_deg`).
    pub planform: bool,
    /// The elevon travel (`elevon_max_deg` not given).
    pub elevon_travel: bool,
}

impl Freedom {
    /// Everything free.
    pub const ALL: Freedom = Freedom {
        mass: true,
        static_margin: true,
        planform: true,
        elevon_travel: true,
    };
}

/// The plausibility bounds of the search (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounds {
    /// Trim lift coefficient, lowest.
    pub cl_min: f64,
    /// Size against the paper's wing (span 1.2 m).
    pub scale: (f64, f64),
    /// Static margin, MAC.
    pub static_margin: (f64, f64),
    /// Elevon travel, rad.
    pub elevon_travel_rad: (f64, f64),
    /// `|Z_alpha|` at most this fraction of the model's `a1`.
    pub z_alpha_per_a1: f64,
}

/// The bounds used (module docs).
pub const BOUNDS: Bounds = Bounds {
    cl_min: 0.08,
    scale: (0.25, 10.0),
    static_margin: (0.03, 0.30),
    elevon_travel_rad: (
        10.0 * std::f64::consts::PI / 180.0,
        30.0 * std::f64::consts::PI / 180.0,
    ),
    z_alpha_per_a1: 0.9,
};

/// The highest damping an airframe realises itself: the linearisation's
/// short period must be an oscillatory pair to be matched; a model damped
/// more (up to overdamped) is an airframe at a lower damping with a
/// second-order command-path element.
pub const MAX_AIRFRAME_ZETA: f64 = 0.95;

/// The paper's trim lift coefficient (its 0.85 kg at 18 m/s), the centre of
/// the search's preference.
pub const PAPER_CL: f64 = 0.20;

/// The sized airframe of one hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sizing {
    /// The hypothesis.
    pub hypothesis: PlantHypothesis,
    /// The planform chosen.
    pub planform: Planform,
    /// The choices (mass, margin, travel, propulsion).
    pub choices: MatchChoices,
    /// What the aerodynamics realise (the hypothesis' airframe target, or
    /// the element's `G_a`).
    pub airframe_target: ShortPeriodTarget,
    /// The command-path element beyond the hypothesis' own lag (`None`: the
    /// airframe realises the hypothesis' target).
    #[serde(skip)]
    pub element: Option<TransferFunction>,
    /// The element's transfer function as text (time-constant form), for
    /// the match report.
    pub element_text: Option<String>,
    /// Whether the vehicle's default airframe was replaced by the search.
    pub searched: bool,
    /// Why: the default airframe's refusal, and (with an element) why no
    /// airframe in the bounds realises the target.
    pub why: Vec<String>,
}

/// The airframe the relations give for `target` with these choices, if it
/// passes every check (plausibility, and the search's own: damping margin,
/// trim below the stall at the envelope's low end).
fn feasible(
    target: &ShortPeriodTarget,
    h: PlantHypothesis,
    planform: &Planform,
    choices: &MatchChoices,
    v_low_m_s: f64,
    strict: bool,
) -> Result<Airframe, String> {
    let a = derive_airframe(target, h, planform, choices).map_err(|e| e.to_string())?;
    check_plausible(&a, target).map_err(|e| e.to_string())?;
    if strict {
        let za = a.derivatives.z_alpha.abs();
        if za > BOUNDS.z_alpha_per_a1 * target.a1 {
            return Err(format!(
                "|Z_alpha| = {za:.3} 1/s leaves the pitch damping less than a tenth of a1 = {:.3}",
                target.a1
            ));
        }
        let cl_trim = a.aero.cl0 + a.aero.cl_alpha * a.alpha_trim_rad;
        let cl_low = cl_trim * (choices.trim_speed_m_s / v_low_m_s).powi(2);
        let cl_stall = a.aero.cl0
            + a.aero.cl_alpha * (a.aero.alpha_stall_rad - super::matching::TRIM_STALL_MARGIN_RAD);
        if cl_low > cl_stall {
            return Err(format!(
                "at the envelope's {v_low_m_s} m/s the wing needs CL {cl_low:.3}, beyond {cl_stall:.3} (2 deg below the stall)"
            ));
        }
    }
    Ok(a)
}

/// The planform `lambda` times the size of `p` (shape kept).
fn scaled(p: &Planform, lambda: f64) -> Planform {
    Planform {
        span_m: p.span_m * lambda,
        root_chord_m: p.root_chord_m * lambda,
        tip_chord_m: p.tip_chord_m * lambda,
        ..*p
    }
}

/// `centre` times `2^(k/4)` for every integer `k` that stays in `bounds`
/// (the centre itself exactly).
fn steps_about(centre: f64, bounds: (f64, f64)) -> Vec<f64> {
    (-40..=40)
        .map(|k| centre * 2f64.powf(f64::from(k) / 4.0))
        .filter(|v| (bounds.0..=bounds.1).contains(v))
        .collect()
}

/// Geometric grid of `n` values over `[lo, hi]`.
fn geomspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// The feasible airframe nearest the paper's proportions for `target`
/// (module docs), or `None`.
fn search(
    target: &ShortPeriodTarget,
    h: PlantHypothesis,
    base_planform: &Planform,
    base: &MatchChoices,
    free: &Freedom,
    v_low_m_s: f64,
) -> Option<(Planform, MatchChoices, f64)> {
    let rho = isa_density_kg_m3(base.altitude_m);
    let rho_paper = isa_density_kg_m3(super::TRIM_ALTITUDE_M);
    let v = base.trim_speed_m_s;
    let qbar = 0.5 * rho * v * v;
    let base_area = Planform::default().area_m2();
    let scales = if free.planform {
        steps_about(1.0, BOUNDS.scale)
    } else {
        vec![1.0]
    };
    let margins = if free.static_margin {
        steps_about(base.static_margin, BOUNDS.static_margin)
    } else {
        vec![base.static_margin]
    };
    let travels = if free.elevon_travel {
        vec![
            BOUNDS.elevon_travel_rad.0,
            base.elevon_max_rad,
            BOUNDS.elevon_travel_rad.1,
        ]
    } else {
        vec![base.elevon_max_rad]
    };
    let mut best: Option<(Planform, MatchChoices, f64)> = None;
    for &lambda in &scales {
        let p = if free.planform {
            scaled(base_planform, lambda)
        } else {
            *base_planform
        };
        let size = (p.area_m2() / base_area).sqrt();
        let cls = if free.mass {
            geomspace(BOUNDS.cl_min, 0.8, 16)
        } else {
            vec![base.mass_kg * G0_M_S2 / (qbar * p.area_m2())]
        };
        for &cl in &cls {
            let mass_kg = cl * qbar * p.area_m2() / G0_M_S2;
            for &sm in &margins {
                for &travel in &travels {
                    let c = MatchChoices {
                        mass_kg,
                        static_margin: sm,
                        elevon_max_rad: travel,
                        motor_power_w: 120.0
                            * (size * size * (v / 18.0).powi(3) * rho / rho_paper).max(1.0),
                        prop_scale: size.max(1.0),
                        ixx_kg_m2: 0.040 * mass_kg / 0.85 * size * size,
                        ..*base
                    };
                    if feasible(target, h, &p, &c, v_low_m_s, true).is_err() {
                        continue;
                    }
                    let cost = (cl / PAPER_CL).ln().powi(2)
                        + size.ln().powi(2)
                        + (sm / 0.14).ln().powi(2)
                        + (travel / 20f64.to_radians()).ln().powi(2);
                    if best.as_ref().is_none_or(|b| cost < b.2) {
                        best = Some((p, c, cost));
                    }
                }
            }
        }
    }
    best
}

/// The element `G / G_a` (module docs).
///
/// # Errors
/// [`AircraftError::Invalid`] from the toolbox.
pub fn element(
    target: &ShortPeriodTarget,
    ga: &ShortPeriodTarget,
) -> Result<TransferFunction, AircraftError> {
    let wrap =
        |e: crate::lti::LtiError| AircraftError::Invalid(format!("command-path element: {e}"));
    let num1 = TransferFunction::from_descending(&[target.b1, target.b0], &[ga.b1, ga.b0], 0.0)
        .map_err(wrap)?;
    let poles =
        TransferFunction::from_descending(&[1.0, ga.a1, ga.a0], &[1.0, target.a1, target.a0], 0.0)
            .map_err(wrap)?;
    // What the airframe keeps of the model (its right-half-plane zero, its
    // short period) cancels out: never a flown pole-zero pair (an unstable
    // one would grow from round-off in a long flight).
    num1.series(&poles).minreal(1e-9).map_err(wrap)
}

/// The element's size over `band`: `max |20 log10 |E|| / 1 dB + |arg E| / 5
/// deg` at 40 log-spaced frequencies.
fn element_size(e: &TransferFunction, band: (f64, f64)) -> f64 {
    crate::lti::logspace(band.0, band.1, 40)
        .unwrap_or_default()
        .into_iter()
        .map(|w| {
            let v = e.eval(num_complex::Complex64::new(0.0, w));
            (20.0 * v.norm().log10()).abs() + v.arg().to_degrees().abs() / 5.0
        })
        .fold(0.0, f64::max)
}

/// The candidate airframe targets of the element (module docs), each with
/// the model's DC gain.
pub fn element_candidates(target: &ShortPeriodTarget) -> Vec<ShortPeriodTarget> {
    let w = target.omega_rad_s();
    let z = target.zero_rad_s();
    let dc = target.dc_gain();
    let mut out = Vec::new();
    for k in -4..=4 {
        let wa = w * 2f64.powf(f64::from(k) / 2.0);
        let mut zetas = Vec::new();
        if target.zeta() < MAX_AIRFRAME_ZETA {
            zetas.push(target.zeta());
        }
        for zeta in [0.3, 0.5, 0.7, 0.9] {
            if zeta != target.zeta() {
                zetas.push(zeta);
            }
        }
        for zeta in zetas {
            // The model's own short period exactly (its quadratic cancels
            // out of the element).
            let (a1, a0) = if k == 0 && zeta == target.zeta() {
                (target.a1, target.a0)
            } else {
                (2.0 * zeta * wa, wa * wa)
            };
            let b0 = dc * a0;
            let mut zeros = vec![z, -z.abs()];
            for f in [0.2, 0.35, 0.5, 0.7, 1.0] {
                zeros.push(-f * wa);
            }
            for za in zeros {
                // A zero at za: b1 s + b0 = 0 at s = za.
                let b1 = -b0 / za;
                let ga = ShortPeriodTarget { b1, b0, a1, a0 };
                // E stable: G_a's zero in the LHP or the model's own.
                if za < 0.0 || za == z {
                    out.push(ga);
                }
            }
        }
    }
    out
}

/// Sizes the airframe of hypothesis `h` for its airframe target `target`
/// (the model, or its mirror under the physical hypothesis), from the
/// vehicle's planform and choices, searching what `free` allows, the
/// envelope's low end `v_low_m_s` trimmable; `band` judges the element.
///
/// # Errors
/// [`AircraftError::Implausible`] when neither an airframe nor an element
/// in the bounds realises the target (named with the default's refusal).
pub fn size(
    target: &ShortPeriodTarget,
    h: PlantHypothesis,
    planform: &Planform,
    choices: &MatchChoices,
    free: &Freedom,
    v_low_m_s: f64,
    band: (f64, f64),
) -> Result<Sizing, AircraftError> {
    let direct = if target.zeta() >= MAX_AIRFRAME_ZETA {
        Err(format!(
            "the model's damping {:.3} is beyond what an airframe's short period has here ({MAX_AIRFRAME_ZETA}: the linearisation must show an oscillatory pair)",
            target.zeta()
        ))
    } else {
        feasible(target, h, planform, choices, v_low_m_s, false).map(|_| ())
    };
    let refusal = match direct {
        Ok(()) => {
            return Ok(Sizing {
                hypothesis: h,
                planform: *planform,
                choices: *choices,
                airframe_target: *target,
                element: None,
                element_text: None,
                searched: false,
                why: Vec::new(),
            })
        }
        Err(e) => e,
    };
    if let Some((p, c, _)) = (target.zeta() < MAX_AIRFRAME_ZETA)
        .then(|| search(target, h, planform, choices, free, v_low_m_s))
        .flatten()
    {
        return Ok(Sizing {
            hypothesis: h,
            planform: p,
            choices: c,
            airframe_target: *target,
            element: None,
            element_text: None,
            searched: true,
            why: vec![format!("the default airframe: {refusal}")],
        });
    }
    // The candidates by the size of their element, smallest first: the
    // first one an airframe realises is the one taken.
    let mut candidates = Vec::new();
    for ga in element_candidates(target) {
        let e = element(target, &ga)?;
        let s = element_size(&e, band);
        if s.is_finite() {
            candidates.push((s, ga, e));
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let found = candidates.into_iter().find_map(|(_, ga, e)| {
        search(&ga, h, planform, choices, free, v_low_m_s).map(|(p, c, _)| Sizing {
            hypothesis: h,
            planform: p,
            choices: c,
            airframe_target: ga,
            element_text: Some(e.time_constant_form()),
            element: Some(e),
            searched: true,
            why: vec![
                format!("the default airframe: {refusal}"),
                "no airframe within the bounds realises the model's short period and zero".into(),
            ],
        })
    });
    found.ok_or_else(|| AircraftError::Implausible {
        hypothesis: h.id(),
        reason: format!(
            "{refusal}; no airframe within the bounds (CL {}..0.8, span {:.1}..{:.0} m, static margin {}..{} MAC, elevon travel 10..30 deg) realises it, nor any nearby airframe with a command-path element",
            BOUNDS.cl_min,
            1.2 * BOUNDS.scale.0,
            1.2 * BOUNDS.scale.1,
            BOUNDS.static_margin.0,
            BOUNDS.static_margin.1
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(b1: f64, b0: f64, a1: f64, a0: f64) -> ShortPeriodTarget {
        ShortPeriodTarget { b1, b0, a1, a0 }
    }

    /// The element times the airframe target is the model, at every
    /// frequency, with unit DC gain, and every pole it flies is stable: for
    /// a left-half-plane and a right-half-plane zero (where an airframe that
    /// keeps the model's zero cancels it out of the element, not into a
    /// flown unstable pole-zero pair), over every candidate.
    #[test]
    fn the_element_times_the_airframe_is_the_model() {
        for g in [t(25.0, 330.0, 11.0, 300.0), t(-20.0, 90.0, 6.0, 49.0)] {
            the_element_times_the_airframe_is_the_model_for(&g);
        }
    }

    fn the_element_times_the_airframe_is_the_model_for(g: &ShortPeriodTarget) {
        let g = *g;
        for ga in &element_candidates(&g) {
            let e = element(&g, ga).unwrap();
            assert!((e.dc_gain() - 1.0).abs() < 1e-12, "{ga:?}");
            for w in [0.3, 3.0, 30.0] {
                let s = num_complex::Complex64::new(0.0, w);
                let gs = (g.b1 * s + g.b0) / (s * s + g.a1 * s + g.a0);
                let gas = (ga.b1 * s + ga.b0) / (s * s + ga.a1 * s + ga.a0);
                assert!((e.eval(s) * gas - gs).norm() < 1e-12 * gs.norm(), "{ga:?}");
            }
            // Stable.
            assert!(e.poles().unwrap().iter().all(|p| p.re < 0.0), "{ga:?}");
        }
    }

    /// The paper's model needs no search: the default airframe serves.
    #[test]
    fn the_papers_model_keeps_the_papers_airframe() {
        let g = t(-106.2, 677.0, 13.69, 416.7);
        let s = size(
            &g,
            PlantHypothesis::Identified,
            &Planform::default(),
            &MatchChoices::default(),
            &Freedom::ALL,
            12.0,
            (2.0, 40.0),
        )
        .unwrap();
        assert!(!s.searched && s.element.is_none());
        assert_eq!(s.choices, MatchChoices::default());
    }
}
