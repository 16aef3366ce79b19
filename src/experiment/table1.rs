//! Table 1 of a vehicle: the nine modelling-for-control versions of its
//! identified model ([`model_version`], eqs (1)-(9)), each with its unit
//! step and loop metrics ([`table1_row`]), and the data of Figs 3 and 4.
//! For the paper's vehicle the printed values ([`super::paper::TABLE1`])
//! and the second reading of the print (`Q_d` from its 4-digit
//! time-constant form) come beside them.

use crate::design::linear::{table1_row, Table1Row};
use crate::design::models::{model_version, ModelVersion};
use crate::lti::{bode, logspace, step_response, BodeData, TimeResponse};
use crate::vehicle::Vehicle;

use super::paper::{self, PrintedTable1Row};
use super::ExperimentError;

/// Duration of the Fig. 3 step responses, s.
pub const STEP_DURATION_S: f64 = 1.5;
/// Their sample period, s.
pub const STEP_DT_S: f64 = 1e-3;
/// The Fig. 4 grid: `(from, to, points)`, rad/s, log-spaced.
pub const BODE_GRID: (f64, f64, usize) = (0.1, 1000.0, 600);

/// One version of the model.
#[derive(Debug, Clone)]
pub struct Table1Entry {
    /// Which version.
    pub version: ModelVersion,
    /// Its metrics.
    pub ours: Table1Row,
    /// The paper's vehicle only: the same version built from the 4-digit
    /// print of eq. (1).
    pub rounded: Option<Table1Row>,
    /// The paper's vehicle only: the printed row.
    pub printed: Option<&'static PrintedTable1Row>,
    /// Unit step (Fig. 3).
    pub step: TimeResponse,
    /// Bode data (Fig. 4).
    pub bode: BodeData,
}

/// Table 1 of a vehicle.
#[derive(Debug, Clone)]
pub struct Table1 {
    /// Whether it is the paper's vehicle (the printed columns are there).
    pub paper: bool,
    /// The versions, in the table's order.
    pub entries: Vec<Table1Entry>,
}

/// Table 1 of `vehicle` (see the module docs).
///
/// # Errors
/// [`ExperimentError::Version`] naming the version the model has no form
/// for, or whose metrics cannot be computed.
pub fn table1(vehicle: &Vehicle) -> Result<Table1, ExperimentError> {
    let qd = vehicle.model().transfer_function();
    let paper = vehicle.is_paper();
    let rounded = if paper {
        Some(paper::qd_rounded()?)
    } else {
        None
    };
    let (w0, w1, n) = BODE_GRID;
    let w = logspace(w0, w1, n)?;
    let mut entries = Vec::new();
    for v in ModelVersion::ALL {
        let at = |source| ExperimentError::Version {
            vehicle: vehicle.name().to_owned(),
            version: v,
            source,
        };
        let g = model_version(qd, v).map_err(at)?;
        let ours = table1_row(&g).map_err(at)?;
        let rounded = match &rounded {
            Some(r) => Some(table1_row(&model_version(r, v).map_err(at)?).map_err(at)?),
            None => None,
        };
        entries.push(Table1Entry {
            version: v,
            ours,
            rounded,
            printed: if paper { paper::table1_row(v) } else { None },
            step: step_response(&g, STEP_DURATION_S, STEP_DT_S)?,
            bode: bode(&g, &w),
        });
    }
    Ok(Table1 { paper, entries })
}
