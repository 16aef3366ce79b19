//! The vehicle's matched JSBSim aircraft: what it is built from
//! ([`Vehicle::match_spec`]) and where it is ([`matched_aircraft`]).
//!
//! # Airframe defaults: the paper's wing, scaled to the vehicle's speed
//! An absent `[airframe]` value takes the paper's: span 1.2 m, 30 deg
//! sweep, 0.26 m root chord, 0.45 m length, static margin 0.14 MAC, elevon
//! travel 20 deg, `CL0` 0.05, `CD0` 0.025. The mass is the paper's 0.85 kg
//! scaled by `(V/18 m/s)^2`, which keeps the paper's cruise lift
//! coefficient (0.20) at the vehicle's own speed (the wing loading a wing
//! identified at that speed would have); the inertia follows from the
//! model's short period ([`crate::aircraft::matching`]).
//!
//! # The cache
//! [`matched_aircraft`] returns the paper's aircraft folder for the paper's
//! vehicle ([`crate::aircraft::aircraft_root`]) and, for any other, the
//! cache entry keyed by the content that determines the aircraft (model
//! coefficients, band, envelope, altitude, airframe choices, the matcher's
//! version; not the name, the delay or the tuning), built on first use.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{Vehicle, VehicleError};
use crate::aircraft::geometry::Planform;
use crate::aircraft::matched::{
    envelope_sweep, match_aircraft, write_aircraft, MatchSpec, DEFAULT_ITERATIONS,
};
use crate::aircraft::matching::{static_margin_for_iyy, MatchChoices, ShortPeriodTarget};
use crate::aircraft::sizing::Freedom;
use crate::aircraft::store::{self, EntryOrigin};
use crate::aircraft::{aircraft_root, hypotheses_for, xml, AircraftError, PlantHypothesis};

/// Bump when the matcher's output for a given spec changes: old cache
/// entries are then not used.
pub const MATCHER_VERSION: u32 = 3;

/// How far above the phugoid estimate `sqrt(2) g / V` the match band
/// starts at least ([`Vehicle::match_spec`]).
pub const PHUGOID_CLEARANCE: f64 = 2.5;

/// The paper's mass, kg, at its speed, m/s (see the module docs).
const PAPER_MASS_KG: f64 = 0.85;
/// See [`PAPER_MASS_KG`].
const PAPER_SPEED_M_S: f64 = 18.0;

/// Where a vehicle's aircraft folder came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum AircraftOrigin {
    /// The paper's aircraft (source tree, `IMCPITCH_AIRCRAFT_ROOT`, or the
    /// copy embedded in the binary).
    Paper,
    /// Already in the cache.
    Cached,
    /// Built by this call (a few JSBSim trims and linearisations per
    /// refinement step).
    Built,
    /// A folder the user gave (`aircraft = "DIR"` in a campaign spec,
    /// `--aircraft DIR`), e.g. the `--out` of `match-aircraft --vehicle`.
    Given,
}

/// A folder of matched aircraft: a JSBSim root holding
/// `aircraft/<model>/` for each hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AircraftDir {
    /// The JSBSim root (pass it to [`crate::aircraft::load_from`]).
    pub root: PathBuf,
    /// The hypotheses it holds ([`crate::aircraft::hypotheses_for`]).
    pub hypotheses: Vec<PlantHypothesis>,
    /// Where it came from.
    pub origin: AircraftOrigin,
    /// The command-path element the identified airframe flies behind
    /// ([`crate::aircraft::sizing`]: `None` where the airframe realises the
    /// model itself), recomputed from the vehicle (the sizing is
    /// deterministic and analytic).
    #[serde(skip)]
    pub identified_element: Option<crate::lti::TransferFunction>,
}

/// The hypotheses of `target` whose airframe `root` holds.
fn present_hypotheses(target: &ShortPeriodTarget, root: &Path) -> Vec<PlantHypothesis> {
    let dir = root.join("aircraft");
    hypotheses_for(target)
        .iter()
        .copied()
        .filter(|h| {
            let m = h.model_name();
            dir.join(m).join(format!("{m}.xml")).is_file()
        })
        .collect()
}

/// The identified airframe's command-path element of `spec`.
fn identified_element(
    spec: &MatchSpec,
) -> Result<Option<crate::lti::TransferFunction>, AircraftError> {
    Ok(spec.sizing(PlantHypothesis::Identified)?.element)
}

impl Vehicle {
    /// What the vehicle's matched aircraft is built from (see the module
    /// docs for the defaults); `iterations` of the refinement.
    ///
    /// # Errors
    /// [`VehicleError::Field`] for an `[airframe]` that gives no wing (a
    /// tip chord <= 0) or an inertia the derivation cannot place;
    /// [`VehicleError::Aircraft`] when the model is not a short period the
    /// matcher can derive from.
    pub fn match_spec(&self, iterations: usize) -> Result<MatchSpec, VehicleError> {
        let a = self.airframe();
        let bad = |field: &str, reason: String| VehicleError::Field {
            origin: self.origin().to_owned(),
            field: field.to_owned(),
            reason,
        };
        let d = Planform::default();
        let span_m = a.span_m.unwrap_or(d.span_m);
        let sweep_le_rad = a.sweep_deg.map_or(d.sweep_le_rad, f64::to_radians);
        let length_m = a.length_m.unwrap_or(0.45);
        let root_chord_m = a.root_chord_m.unwrap_or(d.root_chord_m);
        let planform = Planform {
            span_m,
            sweep_le_rad,
            root_chord_m,
            tip_chord_m: length_m - 0.5 * span_m * sweep_le_rad.tan(),
            cd0: a.cd0.unwrap_or(d.cd0),
            ..d
        };
        if !(planform.tip_chord_m > 0.0 && planform.tip_chord_m <= root_chord_m) {
            return Err(bad(
                "airframe.length_m",
                format!(
                    "a {length_m} m long wing of span {span_m} m and {:.1} deg sweep has a tip chord \
                     of {:.4} m: it must be > 0 and at most the {root_chord_m} m root chord",
                    sweep_le_rad.to_degrees(),
                    planform.tip_chord_m
                ),
            ));
        }
        let f = self.flight();
        let dc = MatchChoices::default();
        let mut choices = MatchChoices {
            trim_speed_m_s: f.speed_m_s,
            altitude_m: f.altitude_m,
            mass_kg: a.mass_kg.unwrap_or(
                PAPER_MASS_KG * (f.speed_m_s / PAPER_SPEED_M_S) * (f.speed_m_s / PAPER_SPEED_M_S),
            ),
            static_margin: a.static_margin.unwrap_or(dc.static_margin),
            elevon_max_rad: a.elevon_max_deg.map_or(dc.elevon_max_rad, f64::to_radians),
            cl0: a.cl0.unwrap_or(dc.cl0),
            ..dc
        };
        let model = self.model().transfer_function().clone();
        let aircraft_err = |source| VehicleError::Aircraft {
            vehicle: self.name().to_owned(),
            source: Box::new(source),
        };
        if let Some(iyy) = a.iyy_kg_m2 {
            let t = ShortPeriodTarget::from_tf(&model.rational_part()).map_err(aircraft_err)?;
            choices.static_margin =
                static_margin_for_iyy(&t, &planform, &choices, iyy).map_err(aircraft_err)?;
        }
        if let Some(x) = a.x_cg_m {
            choices.static_margin = (planform.neutral_point_x_m() - x) / planform.mac_m();
        }
        if !(choices.static_margin > 0.0 && choices.static_margin < 0.5) {
            let field = if a.iyy_kg_m2.is_some() {
                "airframe.iyy_kg_m2"
            } else {
                "airframe.x_cg_m"
            };
            return Err(bad(
                field,
                format!(
                    "gives a static margin of {:.4} MAC; a statically stable flying wing needs \
                     0 < margin < 0.5 MAC (neutral point {:.4} m behind the root leading edge)",
                    choices.static_margin,
                    planform.neutral_point_x_m()
                ),
            ));
        }
        let label = if self.has_paper_model() {
            xml::PAPER_MODEL_LABEL.to_owned()
        } else {
            format!(
                "identified pitch-rate model q/d = {}",
                self.model()
                    .transfer_function()
                    .rational_part()
                    .time_constant_form()
            )
        };
        // The match band starts clear of the phugoid (its estimate
        // sqrt(2) g / V): at least PHUGOID_CLEARANCE times it, where a
        // short-period airframe can match at all (the paper's 2 rad/s is
        // 2.6 times its 0.77 rad/s at 18 m/s).
        let (b_lo, b_hi) = self.model().band_rad_s();
        let phugoid_rad_s =
            std::f64::consts::SQRT_2 * crate::aircraft::geometry::G0_M_S2 / f.speed_m_s;
        let band_rad_s = (
            b_lo.max(PHUGOID_CLEARANCE * phugoid_rad_s).min(0.5 * b_hi),
            b_hi,
        );
        Ok(MatchSpec {
            label,
            model,
            band_rad_s,
            envelope_m_s: f.envelope_m_s,
            planform,
            choices,
            iterations,
            freedom: Freedom {
                mass: a.mass_kg.is_none(),
                static_margin: a.static_margin.is_none()
                    && a.iyy_kg_m2.is_none()
                    && a.x_cg_m.is_none(),
                planform: a.span_m.is_none()
                    && a.length_m.is_none()
                    && a.root_chord_m.is_none()
                    && a.sweep_deg.is_none(),
                elevon_travel: a.elevon_max_deg.is_none(),
            },
        })
    }

    /// The cache key of the vehicle's matched aircraft (see the module
    /// docs for what it covers).
    ///
    /// # Errors
    /// As [`Vehicle::match_spec`].
    pub fn aircraft_key(&self) -> Result<String, VehicleError> {
        let spec = self.match_spec(DEFAULT_ITERATIONS)?;
        Ok(key_of(&spec))
    }
}

/// The key of a spec: [`store::content_key`] of its JSON (floats in
/// shortest round-trip form, so equal specs give equal keys).
fn key_of(spec: &MatchSpec) -> String {
    #[derive(Serialize)]
    struct Keyed<'a> {
        matcher_version: u32,
        label: &'a str,
        num_ascending: &'a [f64],
        den_ascending: &'a [f64],
        band_rad_s: (f64, f64),
        envelope_m_s: (f64, f64),
        planform: &'a Planform,
        choices: &'a MatchChoices,
        iterations: usize,
        freedom: &'a Freedom,
    }
    let k = Keyed {
        matcher_version: MATCHER_VERSION,
        label: &spec.label,
        num_ascending: spec.model.num().coeffs(),
        den_ascending: spec.model.den().coeffs(),
        band_rad_s: spec.band_rad_s,
        envelope_m_s: spec.envelope_m_s,
        planform: &spec.planform,
        choices: &spec.choices,
        iterations: spec.iterations,
        freedom: &spec.freedom,
    };
    let json = serde_json::to_vec(&k).unwrap_or_default();
    format!("vehicle-{}", store::content_key(&json))
}

impl AircraftDir {
    /// A folder the user gave as the vehicle's aircraft (a JSBSim root
    /// holding `aircraft/<model>/`, as `match-aircraft --vehicle --out DIR`
    /// writes): the hypotheses the vehicle's model needs whose airframe is
    /// there.
    ///
    /// # Errors
    /// [`VehicleError::Aircraft`] naming the folder and the ways to give
    /// one when it holds none of them; as [`Vehicle::match_spec`].
    pub fn given(vehicle: &Vehicle, root: &Path) -> Result<Self, VehicleError> {
        let aircraft_err = |source| VehicleError::Aircraft {
            vehicle: vehicle.name().to_owned(),
            source: Box::new(source),
        };
        let target =
            ShortPeriodTarget::from_tf(&vehicle.model().transfer_function().rational_part())
                .map_err(aircraft_err)?;
        let dir = root.join("aircraft");
        let hypotheses = present_hypotheses(&target, root);
        if hypotheses.is_empty() {
            return Err(aircraft_err(AircraftError::Missing {
                model: PlantHypothesis::Identified.model_name().to_owned(),
                dir,
                hint: crate::aircraft::ROOT_HINT.to_owned(),
            }));
        }
        let spec = vehicle.match_spec(DEFAULT_ITERATIONS)?;
        Ok(Self {
            root: root.to_path_buf(),
            hypotheses,
            origin: AircraftOrigin::Given,
            identified_element: identified_element(&spec).map_err(aircraft_err)?,
        })
    }
}

/// Whether the vehicle's matched aircraft is already in the cache under
/// `cache_root` (or needs no cache: the paper's), so that a caller can say
/// that [`matched_aircraft_in`] is about to build it.
///
/// # Errors
/// As [`Vehicle::match_spec`].
pub fn aircraft_is_ready_in(vehicle: &Vehicle, cache_root: &Path) -> Result<bool, VehicleError> {
    let spec = vehicle.match_spec(DEFAULT_ITERATIONS)?;
    let paper = MatchSpec::paper().map_err(|source| VehicleError::Aircraft {
        vehicle: vehicle.name().to_owned(),
        source: Box::new(source),
    })?;
    // Ready: an intact entry (one whose files differ from its record is
    // rebuilt by the next use, not used).
    Ok(spec == paper
        || store::check_entry(&cache_root.join(key_of(&spec))) == store::EntryState::Intact)
}

/// The vehicle's matched aircraft, in [`store::cache_dir`] (see
/// [`matched_aircraft_in`]).
///
/// # Errors
/// As [`matched_aircraft_in`].
pub fn matched_aircraft(vehicle: &Vehicle) -> Result<AircraftDir, VehicleError> {
    let cache = store::cache_dir().map_err(|source| VehicleError::Aircraft {
        vehicle: vehicle.name().to_owned(),
        source: Box::new(source),
    })?;
    matched_aircraft_in(vehicle, &cache)
}

/// The vehicle's matched aircraft: the paper's folder for the paper's
/// airframe, else the cache entry under `cache_root`, built on first use
/// (the match, the files, and the trim sweep over the envelope, which must
/// trim at every speed). Safe when two processes race (see
/// [`crate::aircraft::store`]).
///
/// # Errors
/// [`VehicleError::Aircraft`] with the reason when no plausible airframe
/// matches the model, or the match misses the tolerances, or the aircraft
/// cannot be trimmed somewhere in the envelope (nothing is cached then);
/// as [`Vehicle::match_spec`].
pub fn matched_aircraft_in(
    vehicle: &Vehicle,
    cache_root: &Path,
) -> Result<AircraftDir, VehicleError> {
    let spec = vehicle.match_spec(DEFAULT_ITERATIONS)?;
    let aircraft_err = |source| VehicleError::Aircraft {
        vehicle: vehicle.name().to_owned(),
        source: Box::new(source),
    };
    let target = ShortPeriodTarget::from_tf(&spec.model.rational_part()).map_err(aircraft_err)?;
    let hypotheses = hypotheses_for(&target).to_vec();
    if spec == MatchSpec::paper().map_err(aircraft_err)? {
        return Ok(AircraftDir {
            root: aircraft_root(),
            hypotheses,
            origin: AircraftOrigin::Paper,
            identified_element: None,
        });
    }
    let what = format!("matched aircraft of vehicle {}", vehicle.name());
    let (root, how) =
        store::get_or_build::<AircraftError>(cache_root, &key_of(&spec), &what, |dir| {
            let report = match_aircraft(&spec)?;
            write_aircraft(&report, &dir.join("aircraft"))?;
            envelope_sweep(dir, &report.hypotheses(), spec.envelope_m_s)?;
            Ok(())
        })
        .map_err(aircraft_err)?;
    Ok(AircraftDir {
        hypotheses: present_hypotheses(&target, &root),
        identified_element: identified_element(&spec).map_err(aircraft_err)?,
        root,
        origin: match how {
            EntryOrigin::Cached => AircraftOrigin::Cached,
            EntryOrigin::Built | EntryOrigin::Rebuilt => AircraftOrigin::Built,
        },
    })
}
