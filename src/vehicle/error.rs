//! Errors of the `vehicle` module. Each names the vehicle file and, where
//! one is at fault, the field.

use std::path::PathBuf;

/// Errors of the `vehicle` module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// The vehicle file cannot be read.
    #[error("cannot read vehicle file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML, or has an unknown, missing or mistyped
    /// field (the TOML message names the field, the line and the column).
    #[error("invalid vehicle file {origin}: {message}")]
    Parse {
        /// The file (or `<embedded zolotas2023>`).
        origin: String,
        /// The TOML/serde message.
        message: String,
    },
    /// A field has a value the vehicle cannot have.
    #[error("invalid vehicle file {origin}: field `{field}`: {reason}")]
    Field {
        /// The file.
        origin: String,
        /// Dotted path of the field, e.g. `model.den[0]`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The model is one the design cannot serve.
    #[error("vehicle {origin}: the model in [model] is refused: {reason}")]
    Refused {
        /// The file.
        origin: String,
        /// Why (improper, unstable, a zero or a delay the design cannot
        /// handle, ...).
        reason: String,
    },
    /// A scheme that this vehicle does not get.
    #[error("vehicle {vehicle}: {} is not available: {reason}", .scheme.name())]
    SchemeUnavailable {
        /// The vehicle's name.
        vehicle: String,
        /// The scheme.
        scheme: crate::design::Scheme,
        /// Why.
        reason: String,
    },
    /// From the design of one of the schemes.
    #[error("vehicle {vehicle}: {source}")]
    Design {
        /// The vehicle's name.
        vehicle: String,
        /// The design error.
        #[source]
        source: Box<crate::design::DesignError>,
    },
    /// From the matched aircraft.
    #[error("vehicle {vehicle}: matched aircraft: {source}")]
    Aircraft {
        /// The vehicle's name.
        vehicle: String,
        /// The aircraft error.
        #[source]
        source: Box<crate::aircraft::AircraftError>,
    },
    /// From the existing JSBSim aircraft of `[aircraft]` (catalogue, load,
    /// pitch command, trim, linearisation).
    #[error("vehicle {origin}: [aircraft] {model}: {source}")]
    Existing {
        /// The vehicle file.
        origin: String,
        /// The JSBSim model's name.
        model: String,
        /// The aircraft error.
        #[source]
        source: Box<crate::aircraft::AircraftError>,
    },
}
