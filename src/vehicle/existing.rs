//! The vehicle's `[aircraft]` table: an existing JSBSim aircraft (a model
//! of JSBSim's catalogue, or a user's model folder) that the vehicle flies,
//! with the property its pitch is commanded by and the sign, rates and
//! command-to-surface lag `imcpitch derive-model` recorded for it.
//!
//! # The command sign
//! The design takes a model with a positive low-frequency gain (a positive
//! command gives a positive pitch rate, [`super::model`]). A conventional
//! elevator gives the opposite (JSBSim's `fcs/elevator-cmd-norm` > 0 is
//! trailing edge down, nose down), so the derived model is the negated
//! linearisation and `command_sign = -1` is recorded: the flown command is
//! `pitch_command = command_sign * u` for the autopilot's output `u`.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::file::AircraftTable;
use super::VehicleError;
use crate::aircraft::catalogue::{catalogue_model, user_model};
use crate::aircraft::existing::ExistingAircraft;
use crate::aircraft::AircraftError;
use crate::fdm::props;

/// Where the vehicle's JSBSim model is: a catalogue name or a user's folder
/// (the files a JSBSim plant flies are [`crate::flight::AircraftSource`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AircraftModelRef {
    /// A model of JSBSim's catalogue (`[aircraft] jsbsim = "NAME"`).
    Catalogue {
        /// The model's name.
        name: String,
    },
    /// A user's folder (`[aircraft] root = "DIR"`, `model = "NAME"`).
    User {
        /// The folder holding `aircraft/<model>/<model>.xml` (resolved
        /// against the vehicle file's folder).
        root: PathBuf,
        /// The model's name.
        model: String,
    },
}

/// `[aircraft]`, validated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AircraftSpec {
    /// Where the model is.
    pub source: AircraftModelRef,
    /// The pitch command property (default `fcs/elevator-cmd-norm`).
    pub pitch_command: String,
    /// The flown command is `command_sign * u` (module docs); +1 or -1.
    pub command_sign: f64,
    /// JSBSim's integration rate, Hz, when recorded.
    pub integration_hz: Option<f64>,
    /// The autopilot's rate, Hz, when recorded.
    pub autopilot_hz: Option<f64>,
    /// The FCS's first-order lag from the pitch command to the surface,
    /// rad/s, when recorded ([`crate::aircraft::existing::SurfaceResponse`]:
    /// FGLinearization bypasses it; the aircraft's linearisation is put in
    /// series with it).
    pub surface_lag_rad_s: Option<f64>,
    /// The surface's hysteresis band in units of the pitch command (how far
    /// the command must reverse before the surface moves back), when
    /// recorded ([`crate::aircraft::existing::SurfaceResponse::hysteresis_norm`]):
    /// a nonlinearity no linear model holds; campaign runs compare it with
    /// their probes' command.
    pub surface_hysteresis_norm: Option<f64>,
    /// The range of the summed command (pitch trim + pitch command) in
    /// which the surface moves, when recorded
    /// ([`crate::aircraft::existing::SurfaceResponse::range_norm`]): a
    /// probe whose command leaves it is saturated behind the loop break.
    pub surface_range_norm: Option<[f64; 2]>,
}

impl std::fmt::Display for AircraftModelRef {
    /// `JSBSim's catalogue model T37`, `model NAME in DIR`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AircraftModelRef::Catalogue { name } => write!(f, "JSBSim's catalogue model {name}"),
            AircraftModelRef::User { root, model } => {
                write!(f, "model {model} in {}", root.display())
            }
        }
    }
}

impl AircraftSpec {
    /// The model's name.
    pub fn model_name(&self) -> &str {
        match &self.source {
            AircraftModelRef::Catalogue { name } => name,
            AircraftModelRef::User { model, .. } => model,
        }
    }

    /// The aircraft located: the catalogue is found
    /// ([`crate::aircraft::catalogue::catalogue_root`]) or the user's file
    /// checked.
    ///
    /// # Errors
    /// [`AircraftError::CatalogueMissing`] saying how to get it;
    /// [`AircraftError::UnknownModel`] listing the close names.
    pub fn existing(&self) -> Result<ExistingAircraft, AircraftError> {
        let location = match &self.source {
            AircraftModelRef::Catalogue { name } => catalogue_model(name)?,
            AircraftModelRef::User { root, model } => user_model(root, model)?,
        };
        Ok(ExistingAircraft {
            location,
            pitch_command: self.pitch_command.clone(),
        })
    }
}

/// Validates `[aircraft]`; a relative `root` is taken from `base_dir`.
pub(crate) fn check_aircraft(
    t: &AircraftTable,
    base_dir: Option<&Path>,
    bad: &dyn Fn(&str, String) -> VehicleError,
) -> Result<AircraftSpec, VehicleError> {
    let name_ok = |n: &str| {
        !n.is_empty()
            && n.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
            && !n.starts_with('.')
    };
    let source =
        match (&t.jsbsim, &t.root, &t.model) {
            (Some(name), None, None) => {
                if !name_ok(name) {
                    return Err(bad(
                        "aircraft.jsbsim",
                        format!("{name:?} is not a model name (letters, digits, '-', '_', '.')"),
                    ));
                }
                AircraftModelRef::Catalogue { name: name.clone() }
            }
            (None, Some(root), Some(model)) => {
                if !name_ok(model) {
                    return Err(bad(
                        "aircraft.model",
                        format!("{model:?} is not a model name (letters, digits, '-', '_', '.')"),
                    ));
                }
                let root = match base_dir {
                    Some(b) if root.is_relative() => b.join(root),
                    _ => root.clone(),
                };
                AircraftModelRef::User {
                    root,
                    model: model.clone(),
                }
            }
            (Some(_), _, _) => {
                return Err(bad(
                    "aircraft.jsbsim",
                    "give either jsbsim = \"NAME\" (JSBSim's catalogue) or root = \"DIR\" with \
                 model = \"NAME\", not both"
                        .into(),
                ))
            }
            (None, None, _) => return Err(bad(
                "aircraft",
                "needs jsbsim = \"NAME\" (a model of JSBSim's catalogue) or root = \"DIR\" with \
                 model = \"NAME\""
                    .into(),
            )),
            (None, Some(_), None) => {
                return Err(bad(
                    "aircraft.model",
                    "root = \"DIR\" needs model = \"NAME\" (DIR/aircraft/NAME/NAME.xml)".into(),
                ))
            }
        };
    let pitch_command = t
        .pitch_command
        .clone()
        .unwrap_or_else(|| props::ELEVATOR_CMD_NORM.to_owned());
    if pitch_command.is_empty() || pitch_command.chars().any(char::is_whitespace) {
        return Err(bad(
            "aircraft.pitch_command",
            format!("{pitch_command:?} is not a property name"),
        ));
    }
    let command_sign = t.command_sign.unwrap_or(1.0);
    if command_sign != 1.0 && command_sign != -1.0 {
        return Err(bad(
            "aircraft.command_sign",
            format!("{command_sign} must be 1 or -1"),
        ));
    }
    for (name, v) in [
        ("aircraft.integration_hz", t.integration_hz),
        ("aircraft.autopilot_hz", t.autopilot_hz),
        ("aircraft.surface_lag_rad_s", t.surface_lag_rad_s),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v} must be finite and > 0")));
            }
        }
    }
    if let Some(v) = t.surface_hysteresis_norm {
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad(
                "aircraft.surface_hysteresis_norm",
                format!("{v} must be finite and >= 0"),
            ));
        }
    }
    if let Some([lo, hi]) = t.surface_range_norm {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad(
                "aircraft.surface_range_norm",
                format!("[{lo}, {hi}] must be two finite numbers, the first below the second"),
            ));
        }
    }
    if let (Some(i), Some(a)) = (t.integration_hz, t.autopilot_hz) {
        let k = i / a;
        if (k - k.round()).abs() > 1e-9 || k < 1.0 - 1e-9 {
            return Err(bad(
                "aircraft.integration_hz",
                format!("{i} Hz must be a whole multiple of autopilot_hz {a} Hz"),
            ));
        }
    }
    Ok(AircraftSpec {
        source,
        pitch_command,
        command_sign,
        integration_hz: t.integration_hz,
        surface_lag_rad_s: t.surface_lag_rad_s,
        surface_hysteresis_norm: t.surface_hysteresis_norm,
        surface_range_norm: t.surface_range_norm,
        autopilot_hz: t.autopilot_hz,
    })
}
