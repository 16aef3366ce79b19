//! The JSBSim integration rate chosen by the convergence of the margins it
//! measures (issue 26): the nominal IMC-i margins of a vehicle's existing
//! aircraft, measured in the nonlinear loop at the model's delay and with
//! [`EXTRA_DELAY_S`] added (where the upper gain margin is finite), at the
//! rate the derivation's rule gives and at each doubling of it, until two
//! successive rates agree within [`DM_TOL_S`] and [`GM_TOL_DB`].
//!
//! # Why
//! The rule of [`crate::aircraft::rates`] (0.1 deg of integrator phase per
//! cycle of the fastest mode) is not a margin-accuracy rule: on the c182
//! at 500 Hz and the T-6 at 200 Hz the measured delay margins sat 1.9 and
//! 6.7 ms below the exact sampled-data boundary of their own
//! linearisation, a gap that halves with every doubling of the rate
//! (JSBSim's explicit integration, first order in the step), not the
//! aircraft's nonlinearity. At the converged rate the integration's share
//! of `d_ls_*` is below the tolerance; the table says how large it is at
//! every rate tried.
//!
//! # Cost
//! Each rate flies one margins run per delay (ten to thirty probe flights
//! of 10 s; the disk is not measured), so the table
//! costs `(2^(k+1) - 1)` times the first rate's flights over `k`
//! doublings; [`MAX_DOUBLINGS`] bounds it.

use serde::Serialize;

use super::{expand, CampaignError, CampaignSpec, FlightEvaluator, RunEvaluator};
use crate::vehicle::Vehicle;

/// Tolerance on the delay margin between successive rates, s.
pub const DM_TOL_S: f64 = 2e-4;
/// Tolerance on the upper gain margin between successive rates, dB.
pub const GM_TOL_DB: f64 = 0.02;
/// The delay added to the model's for the second delay of the table, s.
pub const EXTRA_DELAY_S: f64 = 0.05;
/// Most doublings of the rate tried (8 times the first rate).
pub const MAX_DOUBLINGS: u32 = 3;
/// The highest rate tried, Hz: the delay-margin search's extra delay
/// ([`MAX_EXTRA_DELAY_S`]) must fit the loop break's delay line.
pub const MAX_RATE_HZ: f64 = 10_000.0;
/// The delay-margin search's bound in the table's runs, s (the campaign
/// default's 1.5 s would not fit the delay line above 6.7 kHz).
pub const MAX_EXTRA_DELAY_S: f64 = 1.0;

/// The margins measured at one rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateRow {
    /// JSBSim's integration rate, Hz.
    pub integration_hz: f64,
    /// Measured delay margin at the model's delay and with
    /// [`EXTRA_DELAY_S`] added, s.
    pub dm_s: [f64; 2],
    /// Measured upper gain margin at the two delays, dB (`inf`: beyond the
    /// search bound).
    pub gm_up_db: [f64; 2],
    /// The sampled-data prediction of the same delay margins (its own
    /// linearisation at this rate), s.
    pub ls_dm_s: [f64; 2],
    /// The prediction's upper gain margins, dB.
    pub ls_gm_up_db: [f64; 2],
    /// Wall time of the row, s.
    pub elapsed_s: f64,
}

/// The convergence table and the rate it chose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateConvergence {
    /// One row per rate tried, the first rate first.
    pub rows: Vec<RateRow>,
    /// The chosen rate: the first whose margins the next doubling moved by
    /// less than the tolerances, else the last tried.
    pub chosen_hz: f64,
    /// Whether the tolerances were met within [`MAX_DOUBLINGS`].
    pub converged: bool,
    /// The largest move of the delay margin and of the gain margin from
    /// the chosen rate to its double (the integration's share of the
    /// chosen rate's margins, to first order), s and dB.
    pub residual: (f64, f64),
}

/// The difference of two margins, with two equal infinities as agreement.
fn moved(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs()
    }
}

/// Measures the table for `vehicle` (an existing aircraft with its derived
/// model) from `start_hz`, the autopilot at `autopilot_hz` (see the module
/// docs); `progress` is told each row.
///
/// # Errors
/// [`CampaignError`] when the vehicle cannot be flown (no `[aircraft]`, a
/// rate outside JSBSim's range) or a run cannot start.
pub fn converge_integration_rate(
    vehicle: &Vehicle,
    start_hz: f64,
    autopilot_hz: f64,
    progress: &mut dyn FnMut(&RateRow),
) -> Result<RateConvergence, CampaignError> {
    let d0 = vehicle.model().delay_s();
    let speed = vehicle.flight().speed_m_s;
    let mut rows: Vec<RateRow> = Vec::new();
    let mut chosen = None;
    for k in 0..=MAX_DOUBLINGS {
        let rate = start_hz * f64::from(1u32 << k);
        if k > 0 && rate > MAX_RATE_HZ {
            break;
        }
        let started = std::time::Instant::now();
        let spec_text = format!(
            "name = \"rate-convergence\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
             plants = [\"aircraft\"]\n[flight]\nscenario = \"small\"\nduration_s = 10.0\n\
             autopilot_rate_hz = {autopilot_hz:?}\njsbsim_rate_hz = {rate:?}\nthrottle = \"hold-trim\"\n\
             [dispersions]\nspeed_m_s = {speed:?}\ndelay_s = {{ values = [{d0:?}, {:?}] }}\n\
             [margins]\nenabled = true\ndisk = false\nmax_extra_delay_s = {MAX_EXTRA_DELAY_S:?}\n",
            d0 + EXTRA_DELAY_S
        );
        let spec = CampaignSpec::from_toml(&spec_text, "<rate convergence>")?;
        let eval = FlightEvaluator::with_vehicle(&spec, vehicle.clone(), None)?;
        let mut row = RateRow {
            integration_hz: rate,
            dm_s: [f64::NAN; 2],
            gm_up_db: [f64::NAN; 2],
            ls_dm_s: [f64::NAN; 2],
            ls_gm_up_db: [f64::NAN; 2],
            elapsed_s: 0.0,
        };
        for (i, p) in expand(&spec).iter().enumerate().take(2) {
            let o = eval
                .evaluate(p)
                .map_err(|e| CampaignError::Setup(format!("rate convergence at {rate} Hz: {e}")))?;
            if let Some(f) = &o.failure {
                return Err(CampaignError::Setup(format!(
                    "rate convergence at {rate} Hz, delay {:.4} s: the run failed: {}",
                    p.delay_s, f.detail
                )));
            }
            row.dm_s[i] = o.nl.dm_s;
            row.gm_up_db[i] = o.nl.gm_up_db;
            row.ls_dm_s[i] = o.ls.dm_s;
            row.ls_gm_up_db[i] = o.ls.gm_up_db;
        }
        row.elapsed_s = started.elapsed().as_secs_f64();
        progress(&row);
        if let Some(prev) = rows.last() {
            let dm = moved(row.dm_s[0], prev.dm_s[0]).max(moved(row.dm_s[1], prev.dm_s[1]));
            let gm = moved(row.gm_up_db[0], prev.gm_up_db[0])
                .max(moved(row.gm_up_db[1], prev.gm_up_db[1]));
            if chosen.is_none() && dm < DM_TOL_S && gm < GM_TOL_DB {
                chosen = Some((prev.integration_hz, (dm, gm)));
            }
        }
        rows.push(row);
        if chosen.is_some() {
            break;
        }
    }
    let (chosen_hz, residual, converged) = match chosen {
        Some((hz, r)) => (hz, r, true),
        None => {
            let n = rows.len();
            let (a, b) = (&rows[n - 1], &rows[n.saturating_sub(2)]);
            let dm = moved(a.dm_s[0], b.dm_s[0]).max(moved(a.dm_s[1], b.dm_s[1]));
            let gm = moved(a.gm_up_db[0], b.gm_up_db[0]).max(moved(a.gm_up_db[1], b.gm_up_db[1]));
            (a.integration_hz, (dm, gm), false)
        }
    };
    Ok(RateConvergence {
        rows,
        chosen_hz,
        converged,
        residual,
    })
}
