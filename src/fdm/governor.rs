//! Constant-speed propellers at steady state.
//!
//! A propeller file with `<maxrpm>` is a constant-speed propeller: JSBSim's
//! `FGPropeller` governs its blade angle to `minrpm + (maxrpm - minrpm) *
//! advance` with `pitch -= (rpm_req - rpm) dt` (deg per rpm-second). In
//! flight (`dt` of a millisecond) that is a governor; in JSBSim's own
//! steady-state marcher (`FGPropulsion::GetSteadyState`, which trim and
//! `FGLinearization` call) `dt` is 0.5 s, the blade slams between its
//! pitch limits and the steady state is a limit cycle (the c182's trim
//! thrust jumps between evaluations; the Navion's rpm becomes NaN).
//!
//! The harness therefore flies these propellers in JSBSim's manual pitch
//! mode (`constant-speed-mode` 0) with the blade angle a governor would
//! hold: after each steady state, the blade angle of every such propeller
//! is solved ([`settle`]) so that its steady rpm is the governed rpm (or
//! the blade rests at a pitch limit where the governor would saturate).
//! A flight then holds that blade angle: the governor's response to the
//! speed changes of a pitch manoeuvre (seconds, a few m/s) is not flown.

use std::path::Path;

use super::{files, FdmError, FdmPaths};

/// A constant-speed propeller of engine `engine`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerGovernor {
    /// The engine's index.
    pub engine: usize,
    /// The governed speed, rpm: `minrpm + (maxrpm - minrpm) * advance`.
    pub rpm: f64,
    /// The blade angle's limits, deg (`minpitch`, `maxpitch`).
    pub pitch_deg: (f64, f64),
}

fn number(doc: &roxmltree::Document, tag: &str) -> Option<f64> {
    doc.root_element()
        .children()
        .find(|n| n.has_tag_name(tag))
        .and_then(|n| n.text())
        .and_then(|t| t.trim().parse().ok())
}

/// The constant-speed propellers of model `model` under `paths`, governed
/// at the propeller lever `advance` (0..1): every engine whose thruster
/// file is a `<propeller>` with `<maxrpm>` and a pitch range.
///
/// # Errors
/// [`FdmError::Invalid`] naming a thruster file that cannot be read or
/// parsed.
pub fn constant_speed_propellers(
    paths: &FdmPaths,
    model: &str,
    advance: f64,
) -> Result<Vec<PropellerGovernor>, FdmError> {
    let mut out = Vec::new();
    for (engine, file) in files::thruster_files(paths, model)?.into_iter().enumerate() {
        let Some(file) = file else { continue };
        if let Some(g) = governor_of(&file, engine, advance)? {
            out.push(g);
        }
    }
    Ok(out)
}

fn governor_of(
    file: &Path,
    engine: usize,
    advance: f64,
) -> Result<Option<PropellerGovernor>, FdmError> {
    let text = crate::report::read_to_string_limited(file, files::MAX_MODEL_FILE_BYTES)
        .map_err(|e| FdmError::Invalid(format!("thruster file: {e}")))?;
    let doc = roxmltree::Document::parse(&text)
        .map_err(|e| FdmError::Invalid(format!("thruster file {}: {e}", file.display())))?;
    if !doc.root_element().has_tag_name("propeller") {
        return Ok(None);
    }
    let (Some(max_rpm), Some(lo), Some(hi)) = (
        number(&doc, "maxrpm"),
        number(&doc, "minpitch"),
        number(&doc, "maxpitch"),
    ) else {
        return Ok(None);
    };
    if hi <= lo {
        return Ok(None);
    }
    let min_rpm = number(&doc, "minrpm").unwrap_or(0.0);
    Ok(Some(PropellerGovernor {
        engine,
        rpm: min_rpm + (max_rpm - min_rpm) * advance,
        pitch_deg: (lo, hi),
    }))
}

/// The relative rpm error [`settle`] accepts.
pub const RPM_TOLERANCE: f64 = 1e-9;

/// Blade-angle evaluations [`settle`] may make.
pub const MAX_EVALUATIONS: usize = 80;

/// The steady rpm of every governed propeller at blade angles (deg), one
/// steady state.
pub type SteadyRpm<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, FdmError> + 'a;

/// Solves the blade angles `b` (deg) of the governed propellers so that
/// `rpm(b)`, evaluated for all of them at once (one steady state), meets
/// each target: the secant method from the middle of each pitch range,
/// kept inside the bracket the signs have shown (bisection when a secant
/// step leaves it). The steady rpm falls as the blade coarsens; where the
/// target lies beyond a limit, the blade rests at that limit (the
/// governor saturates). Returns the blade angles with the rpm at them.
///
/// # Errors
/// What `rpm` returns; [`FdmError::Invalid`] when the angles do not settle
/// in [`MAX_EVALUATIONS`].
pub fn settle(
    governors: &[PropellerGovernor],
    rpm: &mut SteadyRpm<'_>,
) -> Result<Vec<f64>, FdmError> {
    let n = governors.len();
    let mut lo: Vec<f64> = governors.iter().map(|g| g.pitch_deg.0).collect();
    let mut hi: Vec<f64> = governors.iter().map(|g| g.pitch_deg.1).collect();
    let mut b: Vec<f64> = (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect();
    let mut prev: Vec<Option<(f64, f64)>> = vec![None; n];
    let mut done = vec![false; n];
    for _ in 0..MAX_EVALUATIONS {
        let r = rpm(&b)?;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let g = &governors[i];
            let f = r[i] - g.rpm;
            if !f.is_finite() {
                return Err(FdmError::Invalid(format!(
                    "engine {}'s propeller rpm is {} at blade angle {} deg",
                    g.engine, r[i], b[i]
                )));
            }
            let at_lo = b[i] <= g.pitch_deg.0 && f < 0.0;
            let at_hi = b[i] >= g.pitch_deg.1 && f > 0.0;
            if f.abs() <= RPM_TOLERANCE * g.rpm || at_lo || at_hi || hi[i] - lo[i] < 1e-12 {
                done[i] = true;
                continue;
            }
            // Too fast: the root is coarser.
            if f > 0.0 {
                lo[i] = b[i];
            } else {
                hi[i] = b[i];
            }
            let next = match prev[i] {
                Some((bp, fp)) if fp != f => b[i] - f * (b[i] - bp) / (f - fp),
                // First step: a degree towards the root.
                _ => b[i] + if f > 0.0 { 1.0 } else { -1.0 },
            };
            prev[i] = Some((b[i], f));
            b[i] = if next > lo[i] && next < hi[i] {
                next
            } else if f > 0.0 && hi[i] == g.pitch_deg.1 && next >= hi[i] {
                // Beyond the coarse limit, not yet tried there.
                g.pitch_deg.1
            } else if f < 0.0 && lo[i] == g.pitch_deg.0 && next <= lo[i] {
                g.pitch_deg.0
            } else {
                0.5 * (lo[i] + hi[i])
            };
        }
        if done.iter().all(|d| *d) {
            return Ok(b);
        }
    }
    Err(FdmError::Invalid(format!(
        "the blade angles of the constant-speed propellers did not settle in {MAX_EVALUATIONS} steady states (at {b:?} deg)"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(engine: usize, rpm: f64) -> PropellerGovernor {
        PropellerGovernor {
            engine,
            rpm,
            pitch_deg: (11.0, 27.0),
        }
    }

    /// A steady rpm that falls with the blade angle as a propeller's does
    /// (power absorbed grows with pitch): rpm = 4000 - 900 sqrt(b - 10).
    fn model(b: f64) -> f64 {
        4000.0 - 900.0 * (b - 10.0).sqrt()
    }

    #[test]
    fn the_blade_angle_is_solved_to_the_governed_rpm_or_rests_at_a_limit() {
        // Targets inside the range (b = 19 and 12.5 deg exactly), beyond
        // the fine limit (3200 rpm needs b < 11), beyond the coarse one.
        let gov = [
            g(0, 1300.0),
            g(1, 4000.0 - 900.0 * 2.5f64.sqrt()),
            g(2, 3200.0),
            g(3, 100.0),
        ];
        let mut calls = 0;
        let b = settle(&gov, &mut |b| {
            calls += 1;
            Ok(b.iter().map(|&x| model(x)).collect())
        })
        .unwrap();
        assert!((b[0] - 19.0).abs() < 1e-6, "{b:?}");
        assert!((b[1] - 12.5).abs() < 1e-6, "{b:?}");
        assert!((model(b[0]) / 1300.0 - 1.0).abs() <= RPM_TOLERANCE);
        assert_eq!(b[2], 11.0);
        assert_eq!(b[3], 27.0);
        assert!(calls < 20, "{calls} steady states");
    }

    #[test]
    fn a_nan_rpm_is_an_error_naming_the_engine() {
        let e = settle(&[g(3, 2000.0)], &mut |_| Ok(vec![f64::NAN])).unwrap_err();
        assert!(e.to_string().contains("engine 3"), "{e}");
    }
}
