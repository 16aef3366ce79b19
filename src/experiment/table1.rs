//! Table 1 of a vehicle as a library pipeline: the nine modelling-for-control
//! versions of its identified pitch-rate model (eqs. (2)-(4) Pade, the
//! slow-pole and Taylor versions), each with the open-loop step metrics and
//! the margins of the pitch-rate feedback closure, its unit-step response
//! (Fig. 3) and its frequency response (Fig. 4). For the paper's vehicle
//! each row carries the printed values ([`super::paper::TABLE1`]) and the
//! same metrics of `Q_d` rebuilt from the 4-digit print of eq. (1), the
//! second reading of the print. The command line only prints and writes.
//!
//! Ref: \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, eq. (1)-(4),
//! Table 1, Figs 3-4.

use crate::design::models::{model_version, ModelVersion};
use crate::design::tables::{table1_row, Table1Row};
use crate::design::DesignError;
use crate::lti::{bode, logspace, step_response, BodeData, LtiError, TimeResponse};
use crate::vehicle::Vehicle;

use super::paper::{self, PrintedTable1Row};

/// Duration of the Fig. 3 step responses, s.
pub const FIG3_DURATION_S: f64 = 1.5;
/// Time step of the Fig. 3 step responses, s.
pub const FIG3_DT_S: f64 = 1e-3;

/// An error of the Table 1 pipeline, naming the row.
#[derive(Debug, thiserror::Error)]
pub enum Table1Error {
    /// A model version or its metrics could not be computed.
    #[error("Table 1 row {version}: {source}")]
    Row {
        /// The row.
        version: ModelVersion,
        /// The cause.
        #[source]
        source: DesignError,
    },
    /// A response could not be computed.
    #[error("Table 1 row {version}: {source}")]
    Response {
        /// The row.
        version: ModelVersion,
        /// The cause.
        #[source]
        source: LtiError,
    },
    /// The second reading's model could not be built.
    #[error("Table 1, Q_d from the 4-digit print of eq. (1): {0}")]
    Rounded(#[source] LtiError),
}

/// One row of Table 1.
#[derive(Debug, Clone)]
pub struct Table1Entry {
    /// The model version.
    pub version: ModelVersion,
    /// Its metrics.
    pub ours: Table1Row,
    /// The printed row (the paper's vehicle only).
    pub printed: Option<&'static PrintedTable1Row>,
    /// The same metrics of the version built from the 4-digit print of
    /// eq. (1) (the paper's vehicle only).
    pub rounded: Option<Table1Row>,
    /// Unit-step response (Fig. 3).
    pub step: TimeResponse,
    /// Frequency response (Fig. 4), phase unwrapped.
    pub bode: BodeData,
}

/// Table 1 of a vehicle.
#[derive(Debug, Clone)]
pub struct Table1 {
    /// Whether the printed columns are present (the paper's vehicle).
    pub printed: bool,
    /// The rows, in the table's order.
    pub entries: Vec<Table1Entry>,
}

/// Computes Table 1 and Figs 3-4 of `vehicle`'s model.
///
/// # Errors
/// [`Table1Error`] naming the row that failed.
pub fn table1(vehicle: &Vehicle) -> Result<Table1, Table1Error> {
    let qd = vehicle.model().transfer_function();
    let printed = vehicle.is_paper();
    let rounded = if printed {
        Some(paper::qd_rounded().map_err(Table1Error::Rounded)?)
    } else {
        None
    };
    let w = logspace(0.1, 1000.0, 600).map_err(|source| Table1Error::Response {
        version: ModelVersion::Qd,
        source,
    })?;
    let mut entries = Vec::with_capacity(ModelVersion::ALL.len());
    for &version in &ModelVersion::ALL {
        let row = |source| Table1Error::Row { version, source };
        let g = model_version(qd, version).map_err(row)?;
        let ours = table1_row(&g).map_err(row)?;
        let rounded = match &rounded {
            Some(r) => Some(table1_row(&model_version(r, version).map_err(row)?).map_err(row)?),
            None => None,
        };
        let step = step_response(&g, FIG3_DURATION_S, FIG3_DT_S)
            .map_err(|source| Table1Error::Response { version, source })?;
        entries.push(Table1Entry {
            version,
            ours,
            printed: if printed {
                paper::table1_row(version)
            } else {
                None
            },
            rounded,
            step,
            bode: bode(&g, &w),
        });
    }
    Ok(Table1 { printed, entries })
}
