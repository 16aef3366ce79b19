//! The linear side of a run (step 3 of [`super`]'s list): the margins of
//! the loop broken at the plant input on the nominal model (`lq`), on the
//! plant's linearisation (`lp`) and on the sampled-data loop as flown
//! (`ls`, exact), and from them the prediction the probes start from.

use super::{FlightEvaluator, Linearised, RunError};
use crate::autopilot::Autopilot;
use crate::campaign::probe::{CriticalOmegas, Prediction};
use crate::campaign::run::{Margins, RunOutcome, RunParams};
use crate::campaign::spec::MarginSpec;
use crate::design::structure::loop_at_plant_input;
use crate::design::SchemeDesign;
use crate::flight::{sampled_loop, FlightError, PlantKind};
use crate::lti::{
    all_margins, disk_margin, DiskMargin, FractionalDelay, FreqResponse, SampledLoop,
    SampledMargins, SampledSearch,
};
use crate::profile::{timed, Phase};

/// Frequency range of the linear margins (rad/s): two decades below and
/// one above the paper's band of interest, 2-40 rad/s.
pub(super) const LINEAR_RANGE_RAD_S: (f64, f64) = (0.02, 400.0);

/// Airspeed change over the nominal probe above which the note explains it
/// by the sampled-data margins at the probe's mean speed, m/s.
const DRIFT_EXPLAIN_M_S: f64 = 0.5;

/// Headline margins of a linear loop: the two-sided gain margins
/// ([`crate::lti::StabilityMargins::gain_margins_db`]), the smallest delay
/// margin, the phase margin of smallest magnitude and
/// its crossover frequency, and the disk margin of skew `skew`. No crossing:
/// `inf` / `-inf`, frequency NaN.
///
/// # Errors
/// The toolbox's message for a loop whose response cannot be evaluated.
pub fn linear_margins(l: &impl FreqResponse, skew: f64) -> Result<Margins, String> {
    let m =
        all_margins(l, LINEAR_RANGE_RAD_S.0, LINEAR_RANGE_RAD_S.1).map_err(|e| e.to_string())?;
    let (up, low) = m.gain_margins_db();
    let disk = disk_margin(l, skew, LINEAR_RANGE_RAD_S.0, LINEAR_RANGE_RAD_S.1)
        .map_err(|e| e.to_string())?;
    Ok(Margins {
        gm_up_db: up,
        gm_low_db: low,
        dm_s: m.delay_margin_s,
        pm_deg: m.phase_margin_deg,
        wc_rad_s: m.w_gc_rad_s,
        ..Margins::NAN
    }
    .with_disk(&disk))
}

/// The exact margins of a sampled-data loop ([`SampledLoop::margins`]) in
/// the campaign's [`Margins`], its disk margin on the loop's own
/// frequency response below the Nyquist frequency, and the loop's drift
/// rate.
///
/// # Errors
/// The toolbox's message.
pub fn sampled_margins(
    sl: &SampledLoop,
    spec: &MarginSpec,
) -> Result<(Margins, SampledMargins), String> {
    let search = SampledSearch {
        gain_max: spec.gain_max,
        gain_min: spec.gain_min,
        max_extra_delay_s: spec.max_extra_delay_s,
    };
    let m = sl.margins(&search).map_err(|e| e.to_string())?;
    let nyq = 0.999 * std::f64::consts::PI / sl.ts_s();
    let disk =
        disk_margin(sl, spec.disk_skew, LINEAR_RANGE_RAD_S.0, nyq).map_err(|e| e.to_string())?;
    Ok((
        Margins {
            gm_up_db: m.gm_up_db,
            gm_low_db: m.gm_low_db,
            dm_s: m.dm_s,
            pm_deg: m.pm_deg,
            wc_rad_s: m.wc_rad_s,
            ..Margins::NAN
        }
        .with_disk(&disk),
        m,
    ))
}

/// The disk margin of a sampled-data loop (see [`sampled_margins`]).
pub(super) fn sampled_disk(sl: &SampledLoop, skew: f64) -> Option<DiskMargin> {
    let nyq = 0.999 * std::f64::consts::PI / sl.ts_s();
    disk_margin(sl, skew, LINEAR_RANGE_RAD_S.0, nyq).ok()
}

impl FlightEvaluator {
    /// The sampled-data loop as flown by `ap` on the plant linearisation
    /// `lin` behind the command delay `command_delay_s`
    /// ([`crate::flight::sampled_loop`]): the linear plant's delay exact
    /// (its `DiscreteBlock`), a JSBSim plant's the step-average delay line
    /// it flies.
    ///
    /// # Errors
    /// The autopilot's law or the loop cannot be built.
    pub(super) fn flown_loop(
        &self,
        ap: &mut Autopilot,
        lin: &Linearised,
        command_delay_s: f64,
        plant: PlantKind,
    ) -> Result<SampledLoop, FlightError> {
        let delay = if plant == PlantKind::Linear {
            FractionalDelay::ExactZoh
        } else {
            FractionalDelay::StepAverage
        };
        sampled_loop(
            ap,
            &lin.path,
            lin.block.as_ref(),
            command_delay_s,
            delay,
            self.dt_s(),
        )
    }

    /// The linear margins of run `p` into `out` (`lq` on the nominal model
    /// at the run's delay, `lp` on the plant's linearisation `lin`, `ls`
    /// on the sampled-data loop of `probe_ap` on `lin` with the command
    /// delay `command_delay_s`, with the loop's drift), what failed or
    /// stands out as `notes`, and the prediction the probes start from:
    /// the exact sampled-data margins where they exist, else the
    /// continuous ones.
    ///
    /// # Errors
    /// The run's failure when the nominal model or the sampled-data loop
    /// cannot be built.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn predict(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
        lin: &Linearised,
        command_delay_s: f64,
        probe_ap: &mut Autopilot,
        out: &mut RunOutcome,
        notes: &mut Vec<String>,
    ) -> Result<Prediction, RunError> {
        let qd_run = self
            .vehicle
            .model()
            .transfer_function()
            .rational_part()
            .with_delay(p.delay_s)
            .map_err(|e| e.to_string())?;
        let skew = self.margins.disk_skew;
        match timed(Phase::Predict, || {
            linear_margins(&loop_at_plant_input(design, &qd_run), skew)
        }) {
            Ok(m) => out.lq = m,
            Err(e) => notes.push(format!("linear Q_d margins: {e}")),
        }
        match timed(Phase::Predict, || {
            linear_margins(&loop_at_plant_input(design, &lin.tf), skew)
        }) {
            Ok(m) => out.lp = m,
            Err(e) => notes.push(format!("linear plant margins: {e}")),
        }
        let sl = timed(Phase::Predict, || {
            self.flown_loop(probe_ap, lin, command_delay_s, p.plant)
        })
        .map_err(|e| format!("sampled-data loop: {e}"))?;
        let mut ls_disk = None;
        let mut omegas = CriticalOmegas::NONE;
        match timed(Phase::Predict, || sampled_margins(&sl, &self.margins)) {
            Ok((m, exact)) => {
                out.ls = m;
                omegas = CriticalOmegas {
                    nominal: exact.nominal.oscillatory_omega_rad_s,
                    gm_up: exact.gm_up_omega_rad_s,
                    gm_low: exact.gm_low_omega_rad_s,
                    dm: exact.dm_omega_rad_s,
                };
                out.ls_drift_per_s = exact.nominal.drift_per_s;
                ls_disk = timed(Phase::Predict, || sampled_disk(&sl, skew));
                if exact.nominal.oscillatory_radius >= 1.0 {
                    notes.push(format!(
                        "the sampled-data linear loop is unstable (|mu| = {:.5} at {:.2} rad/s)",
                        exact.nominal.oscillatory_radius, exact.nominal.oscillatory_omega_rad_s
                    ));
                }
                if exact.nominal.drift_per_s > 0.0 {
                    notes.push(format!(
                        "the linearised loop has a slow real mode growing at {:.3} 1/s (speed drift at fixed throttle)",
                        exact.nominal.drift_per_s
                    ));
                }
            }
            Err(e) => notes.push(format!("sampled-data margins: {e}")),
        }
        Ok(if out.ls.pm_deg.is_finite() {
            Prediction {
                margins: out.ls,
                disk: ls_disk,
                omegas,
            }
        } else {
            Prediction {
                margins: if out.lp.pm_deg.is_finite() {
                    out.lp
                } else {
                    out.lq
                },
                disk: None,
                omegas: CriticalOmegas::NONE,
            }
        })
    }

    /// What a probe whose airspeed drifted by `dv_m_s` flew: the
    /// sampled-data margins of run `p` at the probe's mean speed (`None`:
    /// the drift is below [`DRIFT_EXPLAIN_M_S`], or the plant is linear).
    pub(super) fn drift_note(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
        dv_m_s: f64,
    ) -> Option<String> {
        let dv = dv_m_s;
        if p.plant == PlantKind::Linear || dv.abs() <= DRIFT_EXPLAIN_M_S {
            return None;
        }
        let v = p.speed_m_s + 0.5 * dv;
        let drifted = RunParams {
            speed_m_s: v,
            ..p.clone()
        };
        Some(match self.sampled_at(design, &drifted) {
            Ok(m) => format!(
                "the probe's airspeed drifted by {dv:+.2} m/s; sampled-data linear margins at its mean speed {v:.2} m/s: GM {:.3} dB, DM {:.4} s, PM {:.2} deg",
                m.gm_up_db, m.dm_s, m.pm_deg
            ),
            Err(e) => format!(
                "the probe's airspeed drifted by {dv:+.2} m/s; no linearisation at {v:.2} m/s: {e}"
            ),
        })
    }

    /// The sampled-data linear margins of the run `p` (its plant trimmed
    /// and linearised at `p`'s speed).
    pub(super) fn sampled_at(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
    ) -> Result<Margins, String> {
        let setup = self.probe_setup(p);
        let lin = self.linearised(&setup).map_err(|e| e.to_string())?;
        let mut ap = setup.autopilot(design).map_err(|e| e.to_string())?;
        let delay_s = setup.command_delay_s().map_err(|e| e.to_string())?;
        let sl = self
            .flown_loop(&mut ap, &lin, delay_s, p.plant)
            .map_err(|e| e.to_string())?;
        Ok(timed(Phase::Predict, || sampled_margins(&sl, &self.margins))?.0)
    }
}
