//! The matched aircraft of any identified pitch-rate model, end to end:
//! derivation ([`super::matching`]), refinement on JSBSim's full
//! linearisation ([`super::refine`]), the acceptance check, the files, and
//! the trim and linearisation sweep over the envelope.
//!
//! ```text
//! MatchSpec --match_aircraft--> MatchReport --write_aircraft--> <dir>/aircraft/<model>/...
//!                                            envelope_sweep(<dir>) --> Vec<EnvelopePoint>
//! ```
//! One airframe per hypothesis the model needs ([`super::hypotheses_for`]):
//! both when its zero is in the right half-plane, one when it is in the
//! left. Nothing is written by [`match_aircraft`] outside its own temporary
//! work folder (removed on return): a model that no plausible airframe
//! matches fails with the reason ([`AircraftError::Implausible`],
//! [`AircraftError::NoMatch`]) and leaves nothing behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use super::geometry::Planform;
use super::matching::{
    check_plausible, derive_airframe, Airframe, MatchChoices, ShortPeriodTarget,
};
use super::refine::{refine_in, RefineTarget, Refinement, BAND_RAD_S};
use super::sizing::{self, Freedom, Sizing};
use super::{
    command_path_lag_for, hypotheses_for, linearize_pitch, load_from, trim_with, xml,
    AircraftError, PitchModel, PlantHypothesis, TrimOptions, TrimPoint, DEFAULT_RATE_HZ,
    ENVELOPE_M_S,
};
use crate::lti::TransferFunction;

/// Gauss-Newton iterations of the refinement by default.
pub const DEFAULT_ITERATIONS: usize = 6;

/// The acceptance tolerances of a match (issue 4): over the band, at every
/// one of [`super::refine::BAND_POINTS`] log-spaced frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MatchTolerance {
    /// Largest magnitude error, dB.
    pub mag_db: f64,
    /// Largest phase error, deg.
    pub phase_deg: f64,
    /// Largest relative distance of the short-period pole.
    pub pole_rel: f64,
    /// Largest relative error of the effective zero.
    pub zero_rel: f64,
}

/// 1 dB, 5 deg, 3 % on the pole, 5 % on the zero.
pub const MATCH_TOLERANCE: MatchTolerance = MatchTolerance {
    mag_db: 1.0,
    phase_deg: 5.0,
    pole_rel: 0.03,
    zero_rel: 0.05,
};

/// Everything a match needs.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchSpec {
    /// What the aircraft files say they are matched to (XML text).
    pub label: String,
    /// The identified pitch-rate model (its delay belongs to the harness and
    /// is ignored here).
    pub model: TransferFunction,
    /// Band of the match, rad/s.
    pub band_rad_s: (f64, f64),
    /// Flight envelope, m/s (the trims of the refinement and of the sweep).
    pub envelope_m_s: (f64, f64),
    /// Planform.
    pub planform: Planform,
    /// Trim speed, altitude, mass, static margin, elevon travel.
    pub choices: MatchChoices,
    /// Gauss-Newton iterations of the refinement (0: the derivation only).
    pub iterations: usize,
    /// What the sizing may change when the planform and choices do not
    /// give a plausible airframe ([`super::sizing`]).
    pub freedom: Freedom,
}

impl MatchSpec {
    /// The paper's match: `Q_d` of eq. (1), its 2-40 rad/s band, the
    /// 12-25 m/s envelope, the paper's wing and [`MatchChoices::default`].
    ///
    /// # Errors
    /// [`AircraftError::Invalid`] if the model cannot be built.
    pub fn paper() -> Result<Self, AircraftError> {
        let qd = crate::design::models::identified_qd()
            .map_err(|e| AircraftError::Invalid(format!("identified model Q_d: {e}")))?;
        Ok(Self {
            label: xml::PAPER_MODEL_LABEL.to_owned(),
            model: qd,
            band_rad_s: BAND_RAD_S,
            envelope_m_s: ENVELOPE_M_S,
            planform: Planform::default(),
            choices: MatchChoices::default(),
            iterations: DEFAULT_ITERATIONS,
            freedom: Freedom::ALL,
        })
    }

    /// The sized airframe of hypothesis `h` ([`super::sizing::size`] on the
    /// spec's model, planform, choices and freedom, the envelope's low end
    /// trimmable, the element judged over the match band).
    ///
    /// # Errors
    /// As [`super::sizing::size`]; [`AircraftError::Invalid`] for a model
    /// that is not a short period.
    pub fn sizing(&self, h: PlantHypothesis) -> Result<Sizing, AircraftError> {
        let target = ShortPeriodTarget::from_tf(&self.model.rational_part())?;
        sizing::size(
            &target,
            h,
            &self.planform,
            &self.choices,
            &self.freedom,
            self.envelope_m_s.0,
            self.band_rad_s,
        )
    }

    /// The refinement's target.
    pub fn refine_target(&self) -> RefineTarget {
        RefineTarget {
            model: self.model.clone(),
            band_rad_s: self.band_rad_s,
            envelope_m_s: self.envelope_m_s,
            command_path: None,
            airframe: None,
        }
    }
}

/// One matched airframe.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatchedAirframe {
    /// Its hypothesis.
    pub hypothesis: PlantHypothesis,
    /// The airframe of the short-period derivation.
    pub derived: Airframe,
    /// The refinement (evaluations of the derived and the refined airframe).
    pub refinement: Refinement,
    /// The airframe written: the refined one, its reset file at the
    /// refined trim alpha.
    pub airframe: Airframe,
    /// The command path of the hypothesis (physical: the all-pass; the
    /// sizing's element where the airframe cannot realise the model).
    #[serde(skip)]
    pub lag: Option<TransferFunction>,
    /// How the airframe was sized: what the aerodynamics realise and what
    /// the command path does.
    pub sizing: Sizing,
}

/// The result of [`match_aircraft`].
#[derive(Debug, Clone, PartialEq)]
pub struct MatchReport {
    /// The spec matched.
    pub spec: MatchSpec,
    /// The delay-free target.
    pub target: ShortPeriodTarget,
    /// One airframe per hypothesis, in [`PlantHypothesis::ALL`] order.
    pub airframes: Vec<MatchedAirframe>,
    /// Hypotheses the model has but no airframe serves, with the reason
    /// (the physical one, where no realistic airframe carries its mirrored
    /// zero).
    pub skipped: Vec<(PlantHypothesis, String)>,
    /// Wall time of the match, s.
    pub elapsed_s: f64,
}

impl MatchReport {
    /// The hypotheses matched.
    pub fn hypotheses(&self) -> Vec<PlantHypothesis> {
        self.airframes.iter().map(|a| a.hypothesis).collect()
    }
}

/// Distinguishes work folders of concurrent matches in one process.
static WORK_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A private temporary folder, removed on drop.
struct WorkDir(PathBuf);

impl WorkDir {
    fn new() -> Result<Self, AircraftError> {
        let p = std::env::temp_dir().join(format!(
            "imcpitch-match-{}-{}",
            std::process::id(),
            WORK_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).map_err(|e| AircraftError::Write {
            path: p.clone(),
            message: e.to_string(),
        })?;
        Ok(Self(p))
    }
}

impl Drop for WorkDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Checks the spec's numbers before any JSBSim work.
fn check_spec(spec: &MatchSpec) -> Result<ShortPeriodTarget, AircraftError> {
    let (w0, w1) = spec.band_rad_s;
    if !(w0.is_finite() && w1.is_finite() && w0 > 0.0 && w1 > w0) {
        return Err(AircraftError::Invalid(format!(
            "match band {w0}..{w1} rad/s must be finite with 0 < low < high"
        )));
    }
    let (v0, v1) = spec.envelope_m_s;
    let v = spec.choices.trim_speed_m_s;
    if !(v0.is_finite() && v1.is_finite() && v0 > 0.0 && v1 > v0 && (v0..=v1).contains(&v)) {
        return Err(AircraftError::Invalid(format!(
            "envelope {v0}..{v1} m/s must be finite with 0 < low < high and hold the trim speed {v} m/s"
        )));
    }
    let target = ShortPeriodTarget::from_tf(&spec.model.rational_part()).map_err(|_| {
        AircraftError::Implausible {
            hypothesis: "any",
            reason: format!(
                "the matched flying wing has a short-period q/d = (b1 s + b0)/(s^2 + a1 s + a0); \
                 this model has numerator degree {} and denominator degree {}",
                spec.model.num().degree(),
                spec.model.den().degree()
            ),
        }
    })?;
    if !(target.a1 > 0.0 && target.a0 > 0.0) {
        return Err(AircraftError::Implausible {
            hypothesis: "any",
            reason: format!(
                "the short period must be stable (a1 > 0, a0 > 0; an overdamped pair is served \
                 by a command-path element); this model has a1 = {}, a0 = {} (damping {:.3})",
                target.a1,
                target.a0,
                target.zeta()
            ),
        });
    }
    if target.b1 == 0.0 || target.b0 == 0.0 {
        return Err(AircraftError::Implausible {
            hypothesis: "any",
            reason: "the model needs a finite, non-zero numerator zero (b1 != 0, b0 != 0)".into(),
        });
    }
    Ok(target)
}

/// The class of models the matcher serves (issue 20): `(b1 s + b0)
/// e^{-tau s} / (s^2 + a1 s + a0)` with any real zero, a short period of
/// [`ModelClass::omega_rad_s`] at a damping up to
/// [`ModelClass::zeta_max`], identified at a trim speed in
/// [`ModelClass::speed_m_s`] with a delay in [`ModelClass::delay_s`].
/// Outside it the matcher refuses, naming the field and the range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelClass {
    /// Short-period natural frequency `sqrt(a0)`, rad/s.
    pub omega_rad_s: (f64, f64),
    /// Largest short-period damping `a1 / (2 sqrt(a0))`.
    pub zeta_max: f64,
    /// Trim speed, m/s.
    pub speed_m_s: (f64, f64),
    /// Model delay, s.
    pub delay_s: (f64, f64),
}

/// The class the matcher serves (see [`ModelClass`]).
pub const MODEL_CLASS: ModelClass = ModelClass {
    omega_rad_s: (2.0, 40.0),
    zeta_max: 1.5,
    speed_m_s: (8.0, 80.0),
    delay_s: (0.0, 0.2),
};

fn check_class(spec: &MatchSpec, target: &ShortPeriodTarget) -> Result<(), AircraftError> {
    let c = MODEL_CLASS;
    let refuse = |reason: String| AircraftError::Implausible {
        hypothesis: "any",
        reason,
    };
    let w = target.omega_rad_s();
    if !(c.omega_rad_s.0..=c.omega_rad_s.1).contains(&w) {
        return Err(refuse(format!(
            "the model's short period is {w:.3} rad/s ([model] den: sqrt(a0)); the matcher serves \
             {}..{} rad/s",
            c.omega_rad_s.0, c.omega_rad_s.1
        )));
    }
    let z = target.zeta();
    if z > c.zeta_max {
        return Err(refuse(format!(
            "the model's short-period damping is {z:.3} ([model] den: a1 / (2 sqrt(a0))); the \
             matcher serves damping up to {}",
            c.zeta_max
        )));
    }
    let v = spec.choices.trim_speed_m_s;
    if !(c.speed_m_s.0..=c.speed_m_s.1).contains(&v) {
        return Err(refuse(format!(
            "the trim speed is {v} m/s ([flight] speed_m_s); the matcher serves {}..{} m/s",
            c.speed_m_s.0, c.speed_m_s.1
        )));
    }
    let d = spec.model.delay_s();
    if !(c.delay_s.0..=c.delay_s.1).contains(&d) {
        return Err(refuse(format!(
            "the model's delay is {d} s ([model] delay_s); the matcher serves {}..{} s",
            c.delay_s.0, c.delay_s.1
        )));
    }
    Ok(())
}

/// Derives, refines and checks one airframe per hypothesis of the spec's
/// model, in a private temporary folder (see the module docs).
///
/// # Errors
/// [`AircraftError::Invalid`] for a bad spec; [`AircraftError::Implausible`]
/// when the derivation asks for an airframe no flying wing can be;
/// [`AircraftError::NoMatch`] when the refined airframe misses
/// [`MATCH_TOLERANCE`]; JSBSim load, trim and linearisation errors.
pub fn match_aircraft(spec: &MatchSpec) -> Result<MatchReport, AircraftError> {
    let start = std::time::Instant::now();
    let target = check_spec(spec)?;
    check_class(spec, &target)?;
    let work = WorkDir::new()?;
    let refine_target = spec.refine_target();
    let mut airframes = Vec::new();
    let mut skipped = Vec::new();
    for &h in hypotheses_for(&target) {
        let sized = match spec.sizing(h) {
            Ok(s) => s,
            // The physical hypothesis is an explanation of a right-half-plane
            // zero by a realistic airframe: where none is, there is none.
            Err(e) if h == PlantHypothesis::Physical => {
                skipped.push((h, e.to_string()));
                continue;
            }
            Err(e) => return Err(e),
        };
        if sized.element.is_some() && h == PlantHypothesis::Physical {
            skipped.push((
                h,
                "its mirrored airframe needs a command-path element of its own".into(),
            ));
            continue;
        }
        let derived = derive_airframe(&sized.airframe_target, h, &sized.planform, &sized.choices)?;
        check_plausible(&derived, &sized.airframe_target)?;
        let lag = match &sized.element {
            Some(e) => Some(e.clone()),
            None => command_path_lag_for(&target, h)?,
        };
        let refine_target = RefineTarget {
            command_path: sized.element.clone(),
            airframe: sized.element.as_ref().map(|_| sized.airframe_target),
            ..refine_target.clone()
        };
        let refinement = refine_in(&derived, &work.0, &refine_target, spec.iterations)?;
        check_tolerance(h, &refinement)?;
        // The reset file starts at the trimmed alpha of the refined airframe.
        let mut airframe = refinement.airframe;
        airframe.alpha_trim_rad = refinement.evaluation.trim.alpha_rad;
        airframes.push(MatchedAirframe {
            hypothesis: h,
            derived,
            lag,
            refinement,
            airframe,
            sizing: sized,
        });
    }
    Ok(MatchReport {
        spec: spec.clone(),
        target,
        airframes,
        skipped,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

fn check_tolerance(h: PlantHypothesis, r: &Refinement) -> Result<(), AircraftError> {
    let e = &r.evaluation;
    let t = MATCH_TOLERANCE;
    let (db, deg) = (e.max_mag_err_db(), e.max_phase_err_deg());
    if db <= t.mag_db
        && deg <= t.phase_deg
        && e.pole_err_rel <= t.pole_rel
        && e.zero_err_rel <= t.zero_rel
    {
        return Ok(());
    }
    let worst_db = e
        .band
        .iter()
        .max_by(|a, b| a.mag_err_db.abs().total_cmp(&b.mag_err_db.abs()));
    let at = worst_db.map_or(f64::NAN, |b| b.omega_rad_s);
    Err(AircraftError::NoMatch {
        hypothesis: h.id(),
        tolerance: "1 dB / 5 deg over the band, 3 % on the short-period pole, 5 % on the zero",
        reason: format!(
            "after the refinement{} the worst errors are {db:.3} dB (at {at:.3} rad/s), {deg:.3} deg, \
             pole {:.2} %, zero {:.2} % (the phugoid's tail at the bottom of the band, or a short \
             period the airframe's lift cannot reach: narrow band_rad_s or change [airframe])",
            if r.timed_out {
                format!(" (stopped at its {} s time limit)", super::refine::TIME_LIMIT_S)
            } else {
                String::new()
            },
            100.0 * e.pole_err_rel,
            100.0 * e.zero_err_rel
        ),
    })
}

/// Writes every matched airframe of `report` under `aircraft_dir/<model>/`
/// in JSBSim's layout (each file atomically).
///
/// # Errors
/// [`AircraftError::Write`] naming the file.
pub fn write_aircraft(report: &MatchReport, aircraft_dir: &Path) -> Result<(), AircraftError> {
    for a in &report.airframes {
        xml::write_airframe_for(
            aircraft_dir,
            a.hypothesis.model_name(),
            &a.airframe,
            &report.spec.label,
        )?;
    }
    Ok(())
}

/// One trim and linearisation of the envelope sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopePoint {
    /// The hypothesis.
    pub hypothesis: PlantHypothesis,
    /// The trim.
    pub trim: TrimPoint,
    /// The pitch model there.
    pub model: PitchModel,
}

/// The sweep's speeds: the envelope in steps of about 1 m/s, ends included
/// (the paper's 12-25 m/s: 12, 13, ..., 25).
pub fn envelope_speeds(envelope_m_s: (f64, f64)) -> Vec<f64> {
    let (lo, hi) = envelope_m_s;
    let n = ((hi - lo).round() as usize).max(1);
    let step = (hi - lo) / n as f64;
    (0..=n).map(|i| lo + i as f64 * step).collect()
}

/// Trims (JSBSim's trim where it converges, else the Newton trim) and
/// linearises each hypothesis' aircraft under `root` at every speed of
/// [`envelope_speeds`].
///
/// # Errors
/// Load errors; [`AircraftError::TrimFailed`] naming the speed where the
/// aircraft cannot be trimmed; linearisation errors.
pub fn envelope_sweep(
    root: &Path,
    hypotheses: &[PlantHypothesis],
    envelope_m_s: (f64, f64),
) -> Result<Vec<EnvelopePoint>, AircraftError> {
    let opts = TrimOptions {
        envelope_m_s,
        ..TrimOptions::default()
    };
    let mut out = Vec::new();
    for &h in hypotheses {
        for v in envelope_speeds(envelope_m_s) {
            let mut fdm = load_from(root, h, DEFAULT_RATE_HZ)?;
            let trim = trim_with(&mut fdm, v, 0.0, &opts)?;
            let model = linearize_pitch(&mut fdm)?;
            out.push(EnvelopePoint {
                hypothesis: h,
                trim,
                model,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_sweep_speeds_are_the_whole_metres_per_second() {
        let v = envelope_speeds(ENVELOPE_M_S);
        let want: Vec<f64> = (12..=25).map(f64::from).collect();
        assert_eq!(v, want);
        assert_eq!(envelope_speeds((20.0, 20.4)), vec![20.0, 20.4]);
    }

    #[test]
    fn a_model_that_is_not_a_short_period_is_refused_before_any_work() {
        // An unstable pair (a1 < 0) is outside the class; an overdamped one
        // (damping above 1) is inside it, served by a command-path element.
        let mut s = MatchSpec::paper().unwrap();
        s.model = TransferFunction::from_descending(&[1.0, 5.0], &[1.0, -3.0, 200.0], 0.0).unwrap();
        let e = match_aircraft(&s).unwrap_err().to_string();
        assert!(e.contains("must be stable"), "{e}");
        let mut s = MatchSpec::paper().unwrap();
        s.model = TransferFunction::from_descending(&[1.0, 5.0], &[1.0, 30.0, 200.0], 0.0).unwrap();
        assert!(check_spec(&s).is_ok(), "an overdamped pair is in the class");
        // No zero: b1 = 0.
        let mut s = MatchSpec::paper().unwrap();
        s.model = TransferFunction::from_descending(&[5.0], &[1.0, 13.69, 416.7], 0.0).unwrap();
        let e = match_aircraft(&s).unwrap_err().to_string();
        assert!(
            e.contains("non-zero numerator zero") || e.contains("numerator degree"),
            "{e}"
        );
        let mut s = MatchSpec::paper().unwrap();
        s.model =
            TransferFunction::from_descending(&[1.0, 2.0, 3.0], &[1.0, 13.69, 416.7], 0.0).unwrap();
        let e = match_aircraft(&s).unwrap_err().to_string();
        assert!(e.contains("numerator degree 2"), "{e}");
    }
}
