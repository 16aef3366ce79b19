//! What the paper prints, in one place: Tables 1 and 2 and the 4-digit
//! time-constant form of eq. (1). These are test values and the "paper"
//! columns of the reports of the paper's vehicle; nothing computes from
//! them.
//!
//! Ref: \[Paper\] A. Zolotas, *Machines* 11(4), 498, 2023, eq. (1),
//! Tables 1 and 2.

use crate::design::models::ModelVersion;
use crate::design::Scheme;
use crate::lti::{Factor, LtiError, TransferFunction};

/// One printed row of Table 1; NaN where the paper prints "-". The table
/// has one OS/US column: `us_pct` is never printed (NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedTable1Row {
    /// The model version.
    pub version: ModelVersion,
    /// Overshoot, %.
    pub os_pct: f64,
    /// Undershoot, % (not printed).
    pub us_pct: f64,
    /// 2 % settling time, s.
    pub ts_s: f64,
    /// 10-90 % rise time, s.
    pub tr_s: f64,
    /// Phase margin, deg.
    pub pm_deg: f64,
    /// Its crossover, rad/s.
    pub pm_w_rad_s: f64,
    /// Gain margin, dB.
    pub gm_db: f64,
    /// Its crossover, rad/s.
    pub gm_w_rad_s: f64,
    /// Decimals printed, in the field order above (a reproduced value is
    /// within half a unit of the last one).
    pub decimals: [i32; 8],
}

impl PrintedTable1Row {
    /// The eight values in the field order (OS, US, T_s, T_r, PM, PM w, GM,
    /// GM w).
    pub fn values(&self) -> [f64; 8] {
        [
            self.os_pct,
            self.us_pct,
            self.ts_s,
            self.tr_s,
            self.pm_deg,
            self.pm_w_rad_s,
            self.gm_db,
            self.gm_w_rad_s,
        ]
    }
}

const fn t1(version: ModelVersion, v: [f64; 8], decimals: [i32; 8]) -> PrintedTable1Row {
    PrintedTable1Row {
        version,
        os_pct: v[0],
        us_pct: v[1],
        ts_s: v[2],
        tr_s: v[3],
        pm_deg: v[4],
        pm_w_rad_s: v[5],
        gm_db: v[6],
        gm_w_rad_s: v[7],
        decimals,
    }
}

const NAN: f64 = f64::NAN;

/// Table 1 as printed, in the table's order.
pub const TABLE1: [PrintedTable1Row; 9] = [
    t1(
        ModelVersion::Qd,
        [84.6, NAN, 0.812, 0.025, -115.0, 109.0, -3.08, 78.8],
        [1, 0, 3, 3, 0, 0, 2, 1],
    ),
    t1(
        ModelVersion::Qdp1,
        [77.8, NAN, 0.802, 0.203, 133.0, 109.0, -16.8, 16.4],
        [1, 0, 3, 3, 0, 0, 1, 1],
    ),
    t1(
        ModelVersion::Qdp2,
        [84.4, NAN, 0.822, 0.188, 19.2, 109.0, 1.8, 133.0],
        [1, 0, 3, 3, 1, 0, 1, 0],
    ),
    t1(
        ModelVersion::Qdp3,
        [84.8, NAN, 0.812, 0.206, -58.1, 109.0, -2.48, 83.9],
        [1, 0, 3, 3, 1, 0, 2, 1],
    ),
    t1(
        ModelVersion::Qds1,
        [32.6, NAN, 0.763, 0.067, 10.5, 30.8, 0.506, 31.5],
        [1, 0, 3, 3, 1, 1, 3, 1],
    ),
    // Printed "111 US": the value is the overshoot of the unit step.
    t1(
        ModelVersion::Qds2,
        [111.0, NAN, 0.765, 0.02, -83.0, 151.0, -20.7, 21.9],
        [0, 0, 3, 2, 0, 0, 1, 1],
    ),
    t1(
        ModelVersion::Qds3,
        [313.0, NAN, 0.802, NAN, NAN, NAN, -20.7, 17.2],
        [0, 0, 3, 0, 0, 0, 1, 1],
    ),
    t1(
        ModelVersion::Qds4,
        [NAN, NAN, 0.88, 0.447, 111.0, 6.6, 6.94, 21.9],
        [0, 0, 2, 3, 0, 1, 2, 1],
    ),
    t1(
        ModelVersion::Qds5,
        [38.0, NAN, 0.662, 0.043, -130.0, 43.6, -14.0, 17.2],
        [0, 0, 3, 3, 0, 1, 1, 1],
    ),
];

/// The printed row of `version`.
pub fn table1_row(version: ModelVersion) -> Option<&'static PrintedTable1Row> {
    TABLE1.iter().find(|r| r.version == version)
}

/// One printed row of Table 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrintedTable2Row {
    /// The scheme.
    pub scheme: Scheme,
    /// Settling time, s.
    pub ts_s: f64,
    /// Undershoot peak, rad.
    pub undershoot_rad: f64,
    /// Overshoot peak, rad.
    pub peak_rad: f64,
    /// Zero-crossing time, s.
    pub tzc_s: f64,
    /// Steady-state error, rad (PFCD's printed "~ 0" is 0).
    pub ss_error_rad: f64,
    /// Disturbance rejection (Y/N).
    pub rejects_disturbances: bool,
    /// Sensitivity peak.
    pub ms: f64,
}

impl PrintedTable2Row {
    /// The five tracking values (T_s, undershoot, peak, T_zc, s.s. error).
    pub fn tracking(&self) -> [f64; 5] {
        [
            self.ts_s,
            self.undershoot_rad,
            self.peak_rad,
            self.tzc_s,
            self.ss_error_rad,
        ]
    }
}

/// Table 2 as printed, in the table's order.
// IMC-s's overshoot peak is the printed 0.5236 (= pi/6 to four places): it
// is a value read from Table 2, not the constant, so clippy's
// approx_constant does not apply.
#[allow(clippy::approx_constant)]
pub const TABLE2: [PrintedTable2Row; 4] = [
    PrintedTable2Row {
        scheme: Scheme::ImcS,
        ts_s: 2.19,
        undershoot_rad: -0.07,
        peak_rad: 0.5236,
        tzc_s: 0.4,
        ss_error_rad: 0.0,
        rejects_disturbances: true,
        ms: 1.81,
    },
    PrintedTable2Row {
        scheme: Scheme::ImcI,
        ts_s: 2.168,
        undershoot_rad: -0.007,
        peak_rad: 0.534,
        tzc_s: 0.548,
        ss_error_rad: 0.0,
        rejects_disturbances: true,
        ms: 1.69,
    },
    PrintedTable2Row {
        scheme: Scheme::LsI,
        ts_s: 3.21,
        undershoot_rad: -0.006,
        peak_rad: 0.529,
        tzc_s: 0.539,
        ss_error_rad: 0.0,
        rejects_disturbances: true,
        ms: 1.42,
    },
    PrintedTable2Row {
        scheme: Scheme::Pfcd,
        ts_s: 2.641,
        undershoot_rad: -0.02,
        peak_rad: 0.525,
        tzc_s: 0.491,
        ss_error_rad: 0.0,
        rejects_disturbances: false,
        ms: 1.4,
    },
];

/// The printed row of `scheme`.
pub fn table2_row(scheme: Scheme) -> Option<&'static PrintedTable2Row> {
    TABLE2.iter().find(|r| r.scheme == scheme)
}

/// `Q_d` rebuilt from the 4-digit time-constant form printed beside eq. (1):
/// `1.6247 (1 - 0.1569 s) e^{-0.0632 s} / (0.0024 s^2 + 0.0329 s + 1)`.
///
/// # Errors
/// None for these coefficients (a [`LtiError`] would name them).
pub fn qd_rounded() -> Result<TransferFunction, LtiError> {
    TransferFunction::from_time_constants(
        1.6247,
        &[Factor::First { t_s: -0.1569 }],
        &[Factor::Second {
            a_s: 0.0329,
            b_s2: 0.0024,
        }],
        0,
        0.0632,
    )
}
