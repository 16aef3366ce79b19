//! The vehicle: an identified pitch-rate model, where it was identified, and
//! optional airframe and tuning choices, read from a TOML file. Everything
//! else (the tuning of the four schemes, the matched JSBSim aircraft)
//! follows from it by stated rules, so the paper's vehicle is one named
//! value ([`Vehicle::paper`], `vehicles/zolotas2023.toml`, embedded in the
//! binary) and another vehicle is a file.
//!
//! # API
//! - [`VehicleSpec`]: the file's tables validated, `[model]` optional when
//!   `[aircraft]` (an existing JSBSim model, [`existing`]) is given;
//!   [`mod@derive`]: the design model derived from that aircraft (fit error,
//!   command sign, rates) and the vehicle file that records it;
//!   [`Vehicle::from_spec`] / [`Vehicle::aircraft`].
//! - [`Vehicle::paper`], [`Vehicle::from_file`], [`Vehicle::from_toml`]:
//!   read and validate ([`mod@file`] for the tables, [`model`] for the checks
//!   that refuse a model the design cannot serve, each with its reason).
//! - [`Vehicle::design_parameters`]: the paper's rules on this model
//!   ([`crate::design::rules`]) with the `[design]` values put in;
//!   [`Vehicle::design`] / [`Vehicle::designs`] / [`Vehicle::schemes`].
//! - [`Vehicle::match_spec`]: what the matched aircraft is built from;
//!   [`matched_aircraft`] / [`matched_aircraft_in`]: the folder of the
//!   vehicle's aircraft, built on first use into the content-keyed cache
//!   ([`crate::aircraft::store`]).
//!
//! # PFCD
//! Ref. \[22\]'s gains ([`crate::design::schemes::pfcd_gains`]) were tuned by
//! its authors for the paper's airframe, and neither the paper nor ref. \[22\]
//! gives a rule to retune them. PFCD is therefore offered for a vehicle
//! whose model is the paper's eq. (1), and refused with that reason for any
//! other ([`Vehicle::design`] returns [`VehicleError::SchemeUnavailable`]).
//!
//! ## References
//! - \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, eq. (1), secs 3-5.

mod aircraft;
pub mod derive;
mod error;
pub mod existing;
pub mod file;
pub mod model;

use std::path::Path;

use serde::Serialize;

pub use aircraft::{
    aircraft_is_ready_in, matched_aircraft, matched_aircraft_in, AircraftDir, AircraftOrigin,
};
pub use error::VehicleError;
pub use existing::{AircraftModelRef, AircraftSpec};
pub use file::{AirframeSpec, DesignOverrides};
pub use model::PitchRateModel;

use crate::design::models::{QD_DELAY_S, QD_DEN_DESCENDING, QD_NUM_DESCENDING};
use crate::design::rules::{tuning_from_model, ModelTuning};
use crate::design::{design_scheme, DesignParameters, Scheme, SchemeDesign};

/// The paper's vehicle file, embedded in the binary.
pub const PAPER_VEHICLE_TOML: &str = include_str!("../../vehicles/zolotas2023.toml");
/// How the embedded file is named in messages.
pub const PAPER_VEHICLE_ORIGIN: &str = "<embedded vehicles/zolotas2023.toml>";
/// The paper's vehicle's name.
pub const PAPER_VEHICLE_NAME: &str = "zolotas2023";

/// `[flight]`: where the model was identified and where the aircraft flies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightCondition {
    /// Trim speed of the identification (and of the matched aircraft), m/s.
    pub speed_m_s: f64,
    /// Speeds the vehicle flies (trims, dispersions), m/s, inclusive.
    pub envelope_m_s: (f64, f64),
    /// Altitude above sea level, m (default
    /// [`crate::aircraft::TRIM_ALTITUDE_M`]).
    pub altitude_m: f64,
}

/// A vehicle file read and validated, its `[model]` optional (a vehicle
/// with `[aircraft]` may leave it to [`mod@derive`]); [`Vehicle::from_spec`]
/// makes it a [`Vehicle`] when it has one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleSpec {
    /// The vehicle's name (letters, digits, `-`, `_`).
    pub name: String,
    /// `[model]`, when given.
    pub model: Option<PitchRateModel>,
    /// `[aircraft]`, when given.
    pub aircraft: Option<AircraftSpec>,
    /// `[flight]`.
    pub flight: FlightCondition,
    /// `[airframe]` as given.
    pub airframe: AirframeSpec,
    /// `[design]` as given.
    pub design: DesignOverrides,
    /// The file it was read from.
    #[serde(skip)]
    pub origin: String,
}

impl VehicleSpec {
    /// Reads and validates a vehicle file (a relative `[aircraft] root` is
    /// taken from the file's folder).
    ///
    /// # Errors
    /// [`VehicleError::Read`] naming the file; as [`VehicleSpec::from_toml`].
    pub fn from_file(path: &Path) -> Result<Self, VehicleError> {
        let text = crate::report::read_text(path).map_err(|source| VehicleError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string(), path.parent())
    }

    /// Parses and validates the tables of a vehicle file; `origin` names it
    /// in messages, `base_dir` resolves a relative `[aircraft] root`.
    ///
    /// # Errors
    /// [`VehicleError::Parse`] for TOML syntax and unknown, missing or
    /// mistyped fields; [`VehicleError::Field`] naming the field for a bad
    /// value (a vehicle with neither `[model]` nor `[aircraft]`, or with
    /// both `[airframe]` and `[aircraft]`); [`VehicleError::Refused`] for a
    /// model the design cannot serve (see [`model`]).
    pub fn from_toml(
        text: &str,
        origin: &str,
        base_dir: Option<&Path>,
    ) -> Result<Self, VehicleError> {
        let f: file::VehicleFile = toml::from_str(text).map_err(|e| VehicleError::Parse {
            origin: origin.to_owned(),
            message: e.to_string(),
        })?;
        let bad = |field: &str, reason: String| VehicleError::Field {
            origin: origin.to_owned(),
            field: field.to_owned(),
            reason,
        };
        if f.name.is_empty()
            || !f
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err(bad(
                "name",
                format!(
                    "{:?} must be non-empty ASCII letters, digits, '-' or '_' (it names folders)",
                    f.name
                ),
            ));
        }
        let model = match &f.model {
            None => None,
            Some(m) => Some(
                model::build(&m.num, &m.den, m.delay_s, m.band_rad_s).map_err(
                    |fault| match fault.field {
                        Some(field) => bad(&field, fault.reason),
                        None => VehicleError::Refused {
                            origin: origin.to_owned(),
                            reason: fault.reason,
                        },
                    },
                )?,
            ),
        };
        let aircraft = match &f.aircraft {
            None => None,
            Some(t) => Some(existing::check_aircraft(t, base_dir, &bad)?),
        };
        if model.is_none() && aircraft.is_none() {
            return Err(bad(
                "model",
                "a vehicle needs [model] (its pitch-rate model), [aircraft] (an existing JSBSim \
                 model to derive it from), or both"
                    .into(),
            ));
        }
        if aircraft.is_some() && f.airframe != AirframeSpec::default() {
            return Err(bad(
                "airframe",
                "[airframe] describes the matched flying wing built from [model]; a vehicle with \
                 [aircraft] flies that aircraft instead: give one of the two"
                    .into(),
            ));
        }
        let flight = check_flight(&f.flight, &bad)?;
        check_airframe(&f.airframe, &bad)?;
        Ok(Self {
            name: f.name,
            model,
            aircraft,
            flight,
            airframe: f.airframe,
            design: f.design,
            origin: origin.to_owned(),
        })
    }
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vehicle {
    name: String,
    model: PitchRateModel,
    aircraft: Option<AircraftSpec>,
    flight: FlightCondition,
    airframe: AirframeSpec,
    design: DesignOverrides,
    /// The rules' tuning (`None` when `[design]` gives every value and the
    /// rules do not apply to this model).
    tuning: Option<ModelTuning>,
    parameters: DesignParameters,
    #[serde(skip)]
    origin: String,
}

impl Vehicle {
    /// The paper's vehicle (the embedded `vehicles/zolotas2023.toml`).
    ///
    /// # Errors
    /// None for the committed file (a test reads it); a
    /// [`VehicleError`] would name the embedded file.
    pub fn paper() -> Result<Self, VehicleError> {
        Self::from_toml(PAPER_VEHICLE_TOML, PAPER_VEHICLE_ORIGIN)
    }

    /// Reads and validates a vehicle file.
    ///
    /// # Errors
    /// [`VehicleError::Read`] naming the file; as [`Vehicle::from_toml`].
    pub fn from_file(path: &Path) -> Result<Self, VehicleError> {
        Self::from_spec(VehicleSpec::from_file(path)?)
    }

    /// Parses and validates a vehicle from TOML text; `origin` names it in
    /// messages (the file path).
    ///
    /// # Errors
    /// [`VehicleError::Parse`] for TOML syntax and unknown, missing or
    /// mistyped fields; [`VehicleError::Field`] naming the field for a bad
    /// value; [`VehicleError::Refused`] for a model the design cannot serve
    /// (see [`model`] for the list).
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, VehicleError> {
        Self::from_spec(VehicleSpec::from_toml(text, origin, None)?)
    }

    /// The same from a vehicle file's tables already parsed (a campaign
    /// spec's inline `[vehicle]`; a relative `[aircraft] root` starts at
    /// the working directory).
    ///
    /// # Errors
    /// As [`Vehicle::from_toml`].
    pub fn from_toml_table(table: toml::Table, origin: &str) -> Result<Self, VehicleError> {
        let text = toml::to_string(&table).map_err(|e| VehicleError::Parse {
            origin: origin.to_owned(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, origin)
    }

    /// The vehicle of a validated file: its `[model]` and the tuning the
    /// rules give it with `[design]` put in.
    ///
    /// A file that gives `[aircraft]` only gets the model derived from its
    /// aircraft ([`derive::derive`]: a trim and a linearisation, about a
    /// second), with the derived command sign and, where the file records
    /// none, the derived rates; `imcpitch derive-model` writes the same
    /// model into a file to keep.
    ///
    /// # Errors
    /// As [`derive::derive`] for a file with `[aircraft]` only;
    /// [`VehicleError::Refused`] when the rules cannot tune the model and
    /// `[design]` does not give every value; a bad `[design]` value.
    pub fn from_spec(spec: VehicleSpec) -> Result<Self, VehicleError> {
        let origin = spec.origin.clone();
        let origin = origin.as_str();
        let bad = |field: &str, reason: String| VehicleError::Field {
            origin: origin.to_owned(),
            field: field.to_owned(),
            reason,
        };
        let mut f = spec;
        let model = match f.model.clone() {
            Some(m) => m,
            None => {
                // [aircraft] only: the design model is derived from the
                // aircraft (derive::derive), with its sign and rates.
                let d = derive::derive(&f)?;
                let Some(a) = f.aircraft.as_mut() else {
                    return Err(bad("model", "a vehicle needs [model] or [aircraft]".into()));
                };
                a.command_sign = d.derived.command_sign;
                a.integration_hz = a.integration_hz.or(Some(d.derived.rates.integration_hz));
                a.autopilot_hz = a.autopilot_hz.or(Some(d.derived.rates.autopilot_hz));
                a.surface_lag_rad_s = a
                    .surface_lag_rad_s
                    .or(d.operating_point.surface.and_then(|x| x.lag_rad_s));
                a.surface_hysteresis_norm = a
                    .surface_hysteresis_norm
                    .or(d.operating_point.surface.map(|x| x.hysteresis_norm));
                a.surface_range_norm = a.surface_range_norm.or(d
                    .operating_point
                    .surface
                    .map(|x| [x.range_norm.0, x.range_norm.1]));
                d.derived.model
            }
        };
        let tuning = match tuning_from_model(model.transfer_function()) {
            Ok(t) => Some(t),
            Err(_) if f.design.is_complete() => None,
            Err(e) => {
                let missing: Vec<&str> = f
                    .design
                    .fields()
                    .iter()
                    .filter(|(_, v)| v.is_none())
                    .map(|(n, _)| *n)
                    .collect();
                return Err(VehicleError::Refused {
                    origin: origin.to_owned(),
                    reason: format!(
                        "the paper's tuning rules cannot be applied to it ({e}); give [design] {}",
                        missing.join(", ")
                    ),
                });
            }
        };
        let base = tuning.map_or_else(DesignParameters::default, |t| t.parameters);
        let parameters = f.design.apply(base);
        // The rules give valid values, so a bad one is a given one.
        if let Err(crate::design::DesignError::InvalidParameter {
            what,
            value,
            expected,
        }) = parameters.validate()
        {
            return Err(bad(
                &format!("design.{what}"),
                format!("{value} must be {expected}"),
            ));
        }
        Ok(Self {
            name: f.name.clone(),
            model,
            aircraft: f.aircraft.clone(),
            flight: f.flight,
            airframe: f.airframe,
            design: f.design,
            tuning,
            parameters,
            origin: origin.to_owned(),
        })
    }

    /// The vehicle's name (letters, digits, `-`, `_`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The file it was read from (or the embedded file's name).
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The identified pitch-rate model.
    pub fn model(&self) -> &PitchRateModel {
        &self.model
    }
    /// `[aircraft]`: the existing JSBSim aircraft the vehicle flies, with
    /// its pitch command, command sign and rates (`None`: the matched wing).
    pub fn aircraft(&self) -> Option<&AircraftSpec> {
        self.aircraft.as_ref()
    }
    /// `[flight]`.
    pub fn flight(&self) -> &FlightCondition {
        &self.flight
    }
    /// `[airframe]` as given.
    pub fn airframe(&self) -> &AirframeSpec {
        &self.airframe
    }
    /// `[design]` as given.
    pub fn design_overrides(&self) -> &DesignOverrides {
        &self.design
    }
    /// The rules' tuning and the model quantities it comes from (`None`
    /// when `[design]` gives every value and the rules do not apply).
    pub fn tuning(&self) -> Option<&ModelTuning> {
        self.tuning.as_ref()
    }

    /// The tuning of the four schemes: the rules' values with `[design]`
    /// put in (the paper's vehicle: exactly [`DesignParameters::default`]).
    pub fn design_parameters(&self) -> DesignParameters {
        self.parameters
    }

    /// SHA-256 (hex) of the vehicle's content: its JSON form (name, model,
    /// flight condition, airframe, `[design]` as given, the rules' tuning
    /// and the resulting parameters), not the file it was read from.
    pub fn content_sha256(&self) -> String {
        use sha2::{Digest, Sha256};
        let json = serde_json::to_vec(self).unwrap_or_default();
        Sha256::digest(&json)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Whether the model is the paper's eq. (1), coefficient for
    /// coefficient (the airframe PFCD's published gains belong to).
    pub fn has_paper_model(&self) -> bool {
        self.model.num_descending() == QD_NUM_DESCENDING
            && self.model.den_descending() == QD_DEN_DESCENDING
            && self.model.delay_s() == QD_DELAY_S
    }

    /// Whether this is the paper's vehicle: its model, flight condition,
    /// airframe and tuning, whatever its file is called.
    pub fn is_paper(&self) -> bool {
        Self::paper().is_ok_and(|p| {
            self.has_paper_model()
                && self.model == p.model
                && self.flight == p.flight
                && self.airframe == p.airframe
                && self.parameters == p.parameters
        })
    }

    /// The schemes this vehicle gets, in Table 2's order (PFCD only for the
    /// paper's model, see the module docs).
    pub fn schemes(&self) -> Vec<Scheme> {
        Scheme::ALL
            .iter()
            .copied()
            .filter(|s| *s != Scheme::Pfcd || self.has_paper_model())
            .collect()
    }

    /// Designs one scheme on the vehicle's model with its tuning.
    ///
    /// # Errors
    /// [`VehicleError::SchemeUnavailable`] for PFCD on another model;
    /// [`VehicleError::Design`] from the design steps.
    pub fn design(&self, scheme: Scheme) -> Result<SchemeDesign, VehicleError> {
        if scheme == Scheme::Pfcd && !self.has_paper_model() {
            return Err(VehicleError::SchemeUnavailable {
                vehicle: self.name.clone(),
                scheme,
                reason: "ref. [22]'s PFCD gains were tuned for the paper's airframe (model eq. (1)) \
                         and no rule to retune them is published; PFCD is left out for another model"
                    .into(),
            });
        }
        design_scheme(scheme, self.model.transfer_function(), &self.parameters).map_err(|source| {
            VehicleError::Design {
                vehicle: self.name.clone(),
                source: Box::new(source),
            }
        })
    }

    /// Designs every scheme of [`Vehicle::schemes`].
    ///
    /// # Errors
    /// As [`Vehicle::design`].
    pub fn designs(&self) -> Result<Vec<SchemeDesign>, VehicleError> {
        self.schemes().into_iter().map(|s| self.design(s)).collect()
    }
}

fn check_flight(
    f: &file::FlightTable,
    bad: &dyn Fn(&str, String) -> VehicleError,
) -> Result<FlightCondition, VehicleError> {
    let v = f.speed_m_s;
    if !(v.is_finite() && v > 0.0) {
        return Err(bad(
            "flight.speed_m_s",
            format!("{v} must be finite and > 0"),
        ));
    }
    let [lo, hi] = f.envelope_m_s;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(bad(
            "flight.envelope_m_s",
            format!("[{lo}, {hi}] must be finite with 0 < low < high"),
        ));
    }
    if !(lo..=hi).contains(&v) {
        return Err(bad(
            "flight.speed_m_s",
            format!("{v} m/s is outside the envelope [{lo}, {hi}] m/s"),
        ));
    }
    let altitude_m = f.altitude_m.unwrap_or(crate::aircraft::TRIM_ALTITUDE_M);
    let top_m = crate::aircraft::geometry::ISA_TOP_M;
    if !(altitude_m.is_finite() && (-400.0..=top_m).contains(&altitude_m)) {
        return Err(bad(
            "flight.altitude_m",
            format!("{altitude_m} m must be in -400..={top_m} m (the ISA to the stratosphere's first warming layer)"),
        ));
    }
    Ok(FlightCondition {
        speed_m_s: v,
        envelope_m_s: (lo, hi),
        altitude_m,
    })
}

fn check_airframe(
    a: &AirframeSpec,
    bad: &dyn Fn(&str, String) -> VehicleError,
) -> Result<(), VehicleError> {
    let positive = [
        ("airframe.span_m", a.span_m),
        ("airframe.root_chord_m", a.root_chord_m),
        ("airframe.length_m", a.length_m),
        ("airframe.mass_kg", a.mass_kg),
        ("airframe.static_margin", a.static_margin),
        ("airframe.iyy_kg_m2", a.iyy_kg_m2),
        ("airframe.elevon_max_deg", a.elevon_max_deg),
        ("airframe.cd0", a.cd0),
    ];
    for (name, v) in positive {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v} must be finite and > 0")));
            }
        }
    }
    for (name, v) in [("airframe.x_cg_m", a.x_cg_m), ("airframe.cl0", a.cl0)] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(bad(name, format!("{v} must be finite")));
            }
        }
    }
    if let Some(s) = a.sweep_deg {
        if !(s.is_finite() && (0.0..60.0).contains(&s)) {
            return Err(bad(
                "airframe.sweep_deg",
                format!("{s} deg must be in [0, 60)"),
            ));
        }
    }
    if let Some(d) = a.elevon_max_deg {
        if d > 45.0 {
            return Err(bad(
                "airframe.elevon_max_deg",
                format!("{d} deg is beyond 45 deg"),
            ));
        }
    }
    if let Some(m) = a.static_margin {
        if m >= 0.5 {
            return Err(bad(
                "airframe.static_margin",
                format!("{m} MAC is beyond 0.5 MAC (no flying wing trims that far)"),
            ));
        }
    }
    let given: Vec<&str> = [
        ("static_margin", a.static_margin.is_some()),
        ("iyy_kg_m2", a.iyy_kg_m2.is_some()),
        ("x_cg_m", a.x_cg_m.is_some()),
    ]
    .iter()
    .filter(|(_, g)| *g)
    .map(|(n, _)| *n)
    .collect();
    if given.len() > 1 {
        return Err(bad(
            &format!("airframe.{}", given[1]),
            format!(
                "give at most one of static_margin, iyy_kg_m2 and x_cg_m (each fixes the others \
                 with the model's short period); got {}",
                given.join(" and ")
            ),
        ));
    }
    Ok(())
}
