//! Table 2 of a vehicle as a library pipeline: its schemes on its model with
//! the exact delay (the paper's scenario: pi/6 step, eta at 3.5 s, rho at
//! 4.5 s), the tracking metrics of the disturbance-free run, the rejection
//! of the disturbed one, the outer loop's sensitivity peak, and the curves of
//! Figs 7, 11, 15, 16 (time responses), 12/19 (|S|, |S'ff|, |T|,
//! |Theta/R|) and 17 (Nyquist). For the paper's vehicle each row carries the
//! printed values ([`super::paper::TABLE2`]) and the alternative reading
//! (reference step at 0.1 s). The command line only prints and writes.
//!
//! Ref: \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, Table 2,
//! Figs 7-19.

use crate::design::schemes::{Scheme, PEAK_RANGE_RAD_S};
use crate::design::structure::{
    complementary_sensitivity, outer_feedforward_sensitivity, outer_loop, reference_to_pitch,
    sensitivity,
};
use crate::design::tables::{table2_metrics, Table2Metrics, Table2Window};
use crate::flight::{
    fly_reference, table2_window, FlightError, Reference, ReferenceOptions, Scenario, ScenarioKind,
    Trace,
};
use crate::lti::{logspace, sensitivity_peak, FreqResponse, LtiError};
use crate::vehicle::{Vehicle, VehicleError};

use super::paper::{self, PrintedTable2Row};

/// Time of the reference step of the alternative reading, s.
pub const SHIFT_S: f64 = 0.1;

/// An error of the Table 2 pipeline, naming the scheme.
#[derive(Debug, thiserror::Error)]
pub enum Table2Error {
    /// The vehicle's schemes could not be designed.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A reference flight or its metrics failed.
    #[error("Table 2 row {}: {source}", .scheme.name())]
    Row {
        /// The scheme.
        scheme: Scheme,
        /// The cause.
        #[source]
        source: FlightError,
    },
    /// A frequency-domain quantity failed.
    #[error("Table 2 row {}: {source}", .scheme.name())]
    Frequency {
        /// The scheme.
        scheme: Scheme,
        /// The cause.
        #[source]
        source: LtiError,
    },
}

/// A named magnitude curve over [`Table2::omega_rad_s`].
#[derive(Debug, Clone)]
pub struct MagnitudeCurve {
    /// Legend name.
    pub name: String,
    /// Magnitudes (absolute), one per frequency.
    pub magnitude: Vec<f64>,
}

/// One row of Table 2.
#[derive(Debug, Clone)]
pub struct Table2Entry {
    /// The scheme.
    pub scheme: Scheme,
    /// Tracking metrics of the disturbance-free run.
    pub metrics: Table2Metrics,
    /// Whether the disturbed run rejects both disturbances.
    pub rejects_disturbances: bool,
    /// Sensitivity peak of the outer loop (inner loop closed).
    pub ms: f64,
    /// The printed row (the paper's vehicle only).
    pub printed: Option<&'static PrintedTable2Row>,
    /// The disturbed run (the time-response figure): its measured
    /// `theta_out_rad`, `q_out_rad_s` and the applied `elevon_cmd_norm`.
    pub disturbed: Trace,
    /// `|S|` and, for schemes with an outer feed-forward, `|S'ff|`.
    pub sensitivity: Vec<MagnitudeCurve>,
    /// `|T|` and `|Theta/R|`.
    pub complementary: Vec<MagnitudeCurve>,
    /// Nyquist locus of the outer loop on [`Table2::nyquist_omega_rad_s`]:
    /// real and imaginary parts.
    pub nyquist: (Vec<f64>, Vec<f64>),
}

/// The alternative reading of a printed row: the reference step at
/// [`SHIFT_S`], times measured from 0.
#[derive(Debug, Clone, Copy)]
pub struct ShiftedReading {
    /// The scheme.
    pub scheme: Scheme,
    /// Settling time, s.
    pub ts_s: f64,
    /// Zero-crossing time, s.
    pub tzc_s: f64,
    /// The printed row.
    pub printed: &'static PrintedTable2Row,
}

/// Table 2 of a vehicle.
#[derive(Debug, Clone)]
pub struct Table2 {
    /// Whether the printed columns are present (the paper's vehicle).
    pub printed: bool,
    /// The scenario flown (the paper's, [`ScenarioKind::Paper`]); the
    /// tracking metrics come from the same scenario without its
    /// disturbances.
    pub scenario: Scenario,
    /// The window of the tracking metrics (the paper scenario's: up to the
    /// first disturbance onset, 3.5 s).
    pub window: Table2Window,
    /// The rows, in the vehicle's scheme order.
    pub entries: Vec<Table2Entry>,
    /// The alternative reading (the paper's vehicle only).
    pub shifted: Vec<ShiftedReading>,
    /// Frequencies of the magnitude curves, rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Frequencies of the Nyquist loci, rad/s.
    pub nyquist_omega_rad_s: Vec<f64>,
}

/// Computes Table 2 and its figures' curves for `vehicle`.
///
/// # Errors
/// [`Table2Error`] naming the scheme that failed.
pub fn table2(vehicle: &Vehicle) -> Result<Table2, Table2Error> {
    let designs = vehicle.designs()?;
    let qd = vehicle.model().transfer_function();
    let printed = vehicle.is_paper();
    let sc = ScenarioKind::Paper.scenario();
    let clean_sc = ScenarioKind::PaperStep.scenario();
    let window = table2_window(&sc).expect("the paper's scenario has a reference step");
    let fly = |d, sc: &Scenario| fly_reference(d, qd, sc, &ReferenceOptions::default());
    let (w0, w1) = PEAK_RANGE_RAD_S;
    let grid = |a: f64, b: f64, n: usize, scheme: Scheme| {
        logspace(a, b, n).map_err(|source| Table2Error::Frequency { scheme, source })
    };
    let first = designs.first().map_or(Scheme::ImcI, |d| d.scheme);
    let wgrid = grid(0.01, 1000.0, 800, first)?;
    let nw = grid(0.05, 200.0, 800, first)?;
    let mut entries = Vec::with_capacity(designs.len());
    for d in &designs {
        let scheme = d.scheme;
        let row = |source| Table2Error::Row { scheme, source };
        let clean = fly(d, &clean_sc).map_err(row)?;
        let disturbed = fly(d, &sc).map_err(row)?;
        let metrics =
            table2_metrics(&clean.t_s, &clean.theta_out_rad, &window).map_err(|e| row(e.into()))?;
        let rejects = table2_metrics(&disturbed.t_s, &disturbed.theta_out_rad, &window)
            .map_err(|e| row(e.into()))?
            .rejects_disturbances;
        let l = outer_loop(&d.blocks, qd);
        let ms = sensitivity_peak(&l, w0, w1)
            .map_err(|source| Table2Error::Frequency { scheme, source })?
            .value;
        let s = sensitivity(&l);
        let t = complementary_sensitivity(&l);
        let mut sens = vec![MagnitudeCurve {
            name: scheme.name().to_string(),
            magnitude: wgrid.iter().map(|&w| s(w).norm()).collect(),
        }];
        if d.blocks.outer_feedforward.is_some() {
            let sff = outer_feedforward_sensitivity(&d.blocks, qd);
            sens.push(MagnitudeCurve {
                name: format!("{} S'ff", scheme.name()),
                magnitude: wgrid.iter().map(|&w| sff(w).norm()).collect(),
            });
        }
        let tr = reference_to_pitch(&d.blocks, qd);
        let comp = vec![
            MagnitudeCurve {
                name: format!("{} T", scheme.name()),
                magnitude: wgrid.iter().map(|&w| t(w).norm()).collect(),
            },
            MagnitudeCurve {
                name: format!("{} Theta/R", scheme.name()),
                magnitude: wgrid.iter().map(|&w| tr.freq_response(w).norm()).collect(),
            },
        ];
        let nyquist = (
            nw.iter().map(|&w| l(w).re).collect(),
            nw.iter().map(|&w| l(w).im).collect(),
        );
        entries.push(Table2Entry {
            scheme,
            metrics,
            rejects_disturbances: rejects,
            ms,
            printed: if printed {
                paper::table2_row(scheme)
            } else {
                None
            },
            disturbed,
            sensitivity: sens,
            complementary: comp,
            nyquist,
        });
    }
    let shifted_sc = Scenario {
        reference: Reference::Step {
            amplitude_rad: window.reference_rad,
            t_s: SHIFT_S,
        },
        ..clean_sc.clone()
    };
    let mut shifted = Vec::new();
    for d in &designs {
        let Some(p) = printed.then(|| paper::table2_row(d.scheme)).flatten() else {
            continue;
        };
        let scheme = d.scheme;
        let row = |source| Table2Error::Row { scheme, source };
        let tr = fly(d, &shifted_sc).map_err(row)?;
        let m = table2_metrics(&tr.t_s, &tr.theta_out_rad, &window).map_err(|e| row(e.into()))?;
        shifted.push(ShiftedReading {
            scheme,
            ts_s: m.ts_s,
            tzc_s: m.tzc_s,
            printed: p,
        });
    }
    Ok(Table2 {
        printed,
        scenario: sc,
        window,
        entries,
        shifted,
        omega_rad_s: wgrid,
        nyquist_omega_rad_s: nw,
    })
}
