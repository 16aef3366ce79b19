//! Margins measured in the loop by probe flights: the growth-rate detector
//! ([`detector`]), the boundary searches ([`search`]) and the loop's
//! frequency response from a multisine flight ([`frequency`]).
//!
//! # What is measured, and how (the loop broken at the plant input)
//! Every probe flies the run's plant and autopilot in calm air with ideal
//! sensors (probes measure the loop, not the weather), excited by a small
//! reference step, with a perturbation at the loop break
//! ([`crate::flight::LoopBreak`]): a gain `k`, an extra delay, or the
//! worst-case disk perturbation. The detector reads the growth rate of the
//! loop's dominant oscillatory mode; a boundary is where it crosses zero.
//!
//! - **Nominal probe** (`k = 1`): a loop that already grows has no margins
//!   (`nominal_unstable`, with the reason); a slow drift (speed bleed) is
//!   reported and does not count.
//! - **Confirmation** ([`MarginMethod::Confirm`], the default): the exact
//!   sampled-data margins of the run's linearised loop
//!   ([`crate::lti::SampledLoop`]) predict every boundary (upper and lower
//!   gain margin, delay margin, disk size); a probe just inside and one
//!   just outside each prediction confirm it and their rates are
//!   interpolated ([`search::confirm`]). No linear boundary (`inf`): one
//!   probe at the search bound confirms it. The crossover `w_c` is the
//!   frequency of the critical mode at the delay-margin boundary (the
//!   extra delay does not change `|L|`, so the loop's pole sits at its gain
//!   crossover) and `PM = w_c DM`. With `margins.multisine = true` one
//!   multisine flight measures `L(j w)` around the crossover instead
//!   ([`frequency`]): crossover, phase margin, the delay-margin prediction
//!   `PM / w_c`, and a gain-margin prediction where its band holds a phase
//!   crossover.
//! - **Bisection** ([`MarginMethod::Bisection`], the reference): every
//!   boundary bisected from the linear prediction, and a sinestream (one
//!   flight per frequency, Fourier correlation over whole cycles) for the
//!   crossover.
//! - **Disk margin**: the realisable worst case of the linear prediction's
//!   disk ([`crate::lti::disk_perturbation`]: its critical frequency and
//!   phase) scaled by the disk size `alpha`, searched like a gain; the
//!   gains and phase the measured disk guarantees follow from
//!   [`crate::lti::disk_gain_phase`].

pub mod detector;
pub mod frequency;
pub mod search;

use num_complex::Complex64;

use self::detector::{read_probe, DetectorSettings, ProbeReading};
use self::frequency::{crossover, estimate_loop, upper_gain_margin_db, Multisine};
use super::run::record::Margins;
use super::spec::{MarginMethod, MarginSpec};
use crate::autopilot::Autopilot;
use crate::flight::{
    fly_with, FlightError, FlightOptions, Injection, LoopBreak, Plant, Reference, Scenario, Sine,
    Trace,
};
use crate::lti::{c2d, disk_gain_phase, disk_perturbation, C2dMethod, DiskMargin};
use crate::profile::{timed, Phase};

/// Tolerance of the confirmation on a gain, dB.
const GAIN_TOL_DB: f64 = 0.001;
/// Tolerance of the confirmation on a delay, s.
const DELAY_TOL_S: f64 = 2e-5;
/// Tolerance of the confirmation on a disk size.
const DISK_TOL: f64 = 1e-4;

/// The linear prediction a measurement starts from (the run's sampled-data
/// margins, else the continuous ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// The predicted margins.
    pub margins: Margins,
    /// The predicted disk margin (its worst case shapes the disk probes).
    pub disk: Option<DiskMargin>,
    /// Frequencies of the critical modes the detector follows (NaN: none).
    pub omegas: CriticalOmegas,
}

/// The frequencies (rad/s) of the linear prediction's critical modes: its
/// least damped oscillatory eigenvalue at the nominal loop, and the
/// eigenvalue that crosses the unit circle at each boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalOmegas {
    /// The nominal loop's least damped oscillatory mode.
    pub nominal: f64,
    /// At the upper gain margin.
    pub gm_up: f64,
    /// At the lower gain margin.
    pub gm_low: f64,
    /// At the delay margin.
    pub dm: f64,
}

impl CriticalOmegas {
    /// None known: the detector follows the fastest-growing mode.
    pub const NONE: CriticalOmegas = CriticalOmegas {
        nominal: f64::NAN,
        gm_up: f64::NAN,
        gm_low: f64::NAN,
        dm: f64::NAN,
    };
}

/// The probe flights of one run: plant, autopilot, probe scenario and
/// counters.
pub struct Prober<'a> {
    /// The plant (reset by every flight).
    pub plant: &'a mut dyn Plant,
    /// The autopilot (reset by every flight; no sensor noise).
    pub autopilot: &'a mut Autopilot,
    /// The probe scenario: calm air, a small reference doublet (or step).
    pub probe: Scenario,
    /// The measurement settings.
    pub spec: &'a MarginSpec,
    /// Plant steps per autopilot tick.
    pub ratio: u64,
    /// Flights flown so far.
    pub flights: u32,
    /// Plant steps flown so far.
    pub steps: u64,
    /// The frequency the detector follows in the current search (NaN:
    /// the fastest-growing mode).
    pub track_omega_rad_s: f64,
    /// Probe flights re-flown at a smaller excitation because the loop
    /// saturated ([`Prober::read`]).
    pub refown_smaller: u32,
    /// The smallest excitation scale a probe needed (1: the spec's).
    pub smallest_scale: f64,
    /// Probes that still saturated at the smallest excitation
    /// ([`MAX_HALVINGS`]) and read as stable: read as unstable instead
    /// (a saturated loop is never read as stable), counted here.
    pub unresolved_saturation: u32,
}

/// How many times a saturated probe's excitation is halved (from the
/// spec's `probe_step_rad`: 0.05 rad becomes 0.0125 rad at most) before its
/// saturation is left unresolved ([`Prober::read`]). The floor stays above
/// 0.005 rad, where the confirmation misread the T-6's delay margin at
/// 0.06 s by 2 ms (69.8 ms; bisection reads 71.78 ms at 0.005 and 0.01 rad
/// alike, and the probes' dominant rate crosses zero between 71 and 72 ms
/// at both amplitudes: the loop is the same, the confirmation's search was
/// not).
pub const MAX_HALVINGS: u32 = 2;

/// The outcome of [`measure`].
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The margins (NaN where not measured).
    pub margins: Margins,
    /// The nominal probe's reading.
    pub nominal: ProbeReading,
    /// The nominal loop already grows: no margins.
    pub nominal_unstable: bool,
    /// Notes (bounds hit, fallbacks, drift).
    pub notes: Vec<String>,
}

impl<'a> Prober<'a> {
    /// A prober with the probe scenario built from `base` (calm air, no
    /// disturbances, the spec's doublet or step and duration).
    pub fn new(
        plant: &'a mut dyn Plant,
        autopilot: &'a mut Autopilot,
        base: &Scenario,
        spec: &'a MarginSpec,
    ) -> Self {
        let mut probe = base.clone();
        probe.atmosphere = Default::default();
        probe.eta = None;
        probe.rho = None;
        probe.duration_s = spec.probe_duration_s;
        probe.reference = if spec.probe_doublet_s > 0.0 {
            Reference::Doublet {
                amplitude_rad: spec.probe_step_rad,
                t_s: 0.0,
                half_period_s: spec.probe_doublet_s,
            }
        } else {
            Reference::Step {
                amplitude_rad: spec.probe_step_rad,
                t_s: 0.0,
            }
        };
        let ratio = (autopilot.ts_s() / plant.dt_s()).round() as u64;
        Self {
            plant,
            autopilot,
            probe,
            spec,
            ratio,
            flights: 0,
            steps: 0,
            track_omega_rad_s: f64::NAN,
            refown_smaller: 0,
            smallest_scale: 1.0,
            unresolved_saturation: 0,
        }
    }

    /// Flies `scenario` with the loop break `brk` and counts it.
    ///
    /// # Errors
    /// [`FlightError`] when the flight cannot start.
    pub fn fly(&mut self, scenario: &Scenario, brk: LoopBreak) -> Result<Trace, FlightError> {
        let opts = FlightOptions {
            loop_break: brk,
            ..FlightOptions::default()
        };
        let tr = timed(Phase::Probes, || {
            fly_with(&mut *self.plant, self.autopilot, scenario, &opts)
        })?;
        self.flights += 1;
        self.steps += (tr.len().saturating_sub(1)) as u64 * self.ratio;
        Ok(tr)
    }

    /// One probe flight with the perturbation and the detector's reading.
    ///
    /// # Saturation
    /// A probe whose loop saturated anywhere (the autopilot's limiter, or
    /// the plant's clip behind the loop break: a loop-break gain or the
    /// FCS's own limits) was not flown by a linear loop. Its reading
    /// stands only where the saturation is the growth's own end: the
    /// probe reads unstable and the loop first saturated after the
    /// excitation (from the detector's window start on, so an unsaturated
    /// stretch before it showed the growth). Otherwise the probe is
    /// re-flown with its excitation halved, up to [`MAX_HALVINGS`] times
    /// (the free response of a linear loop scales with it, so a stable
    /// loop leaves its limits); a probe still saturated at the smallest
    /// excitation that reads stable is read as unstable (a saturated loop
    /// is never read as stable) and counted in
    /// [`Prober::unresolved_saturation`].
    ///
    /// # Errors
    /// As [`Prober::fly`].
    pub fn read(&mut self, brk: LoopBreak) -> Result<ProbeReading, FlightError> {
        let settings = self.detector();
        let mut scale = 1.0;
        let mut halvings = 0;
        loop {
            let mut probe = self.probe.clone();
            probe.reference = scaled_reference(&probe.reference, scale);
            let tr = self.fly(&probe, brk.clone())?;
            let mut r = timed(Phase::Detector, || read_probe(&tr, &settings));
            let sat = r.saturated_from_s;
            let linear = sat.is_nan() || (r.unstable() && sat >= settings.window_start_s);
            if linear {
                return Ok(r);
            }
            if halvings == MAX_HALVINGS {
                if !r.unstable() {
                    self.unresolved_saturation += 1;
                    r.rate_per_s = f64::INFINITY;
                }
                return Ok(r);
            }
            halvings += 1;
            scale *= 0.5;
            self.refown_smaller += 1;
            self.smallest_scale = self.smallest_scale.min(scale);
        }
    }

    fn detector(&self) -> DetectorSettings {
        // The window starts once the excitation is over (the response is
        // then a free one: a sum of the loop's modes).
        DetectorSettings {
            window_start_s: self
                .spec
                .detector_window_start_s
                .max(2.0 * self.spec.probe_doublet_s),
            track_omega_rad_s: self.track_omega_rad_s,
            ..DetectorSettings::default()
        }
    }

    fn gain(&mut self, k: f64) -> Result<ProbeReading, FlightError> {
        self.read(LoopBreak {
            gain: k,
            ..LoopBreak::default()
        })
    }

    fn delay(&mut self, tau_s: f64) -> Result<ProbeReading, FlightError> {
        self.read(LoopBreak {
            extra_delay_s: tau_s,
            ..LoopBreak::default()
        })
    }

    fn disk(&mut self, alpha: f64, worst: &DiskMargin) -> Result<ProbeReading, FlightError> {
        let f = disk_perturbation(alpha, worst.skew, worst.delta0, worst.omega_rad_s)?;
        // On the command sequence: Tustin pre-warped at the critical
        // frequency keeps the all-pass on the unit circle and its phase
        // there, so F(z) is the sampled loop's worst case.
        let ts_s = self.autopilot.ts_s();
        let prewarp = worst.omega_rad_s.min(0.999 * std::f64::consts::PI / ts_s);
        let f = c2d(
            &f,
            ts_s,
            C2dMethod::Tustin {
                prewarp_rad_s: Some(prewarp),
            },
        )?;
        self.read(LoopBreak {
            perturbation: Some(f),
            ..LoopBreak::default()
        })
    }
}

/// `reference` with its amplitude times `scale` (a hold stays a hold).
fn scaled_reference(reference: &Reference, scale: f64) -> Reference {
    match *reference {
        Reference::Step { amplitude_rad, t_s } => Reference::Step {
            amplitude_rad: scale * amplitude_rad,
            t_s,
        },
        Reference::Doublet {
            amplitude_rad,
            t_s,
            half_period_s,
        } => Reference::Doublet {
            amplitude_rad: scale * amplitude_rad,
            t_s,
            half_period_s,
        },
        other => other,
    }
}

fn db(k: f64) -> f64 {
    20.0 * k.log10()
}

fn undb(d: f64) -> f64 {
    10f64.powf(d / 20.0)
}

/// Measures the margins of the prober's loop (see the module docs).
///
/// # Errors
/// [`FlightError`] when a probe flight cannot start (a failing flight is
/// a reading, not an error).
pub fn measure(pr: &mut Prober<'_>, pred: &Prediction) -> Result<Measured, FlightError> {
    let spec = pr.spec.clone();
    let mut notes = Vec::new();
    let om = pred.omegas;
    pr.track_omega_rad_s = om.nominal;
    let nominal = pr.gain(1.0)?;
    let mut m = Margins::NAN;
    if nominal.unstable() {
        notes.push(match &nominal.failure {
            Some(f) => format!("nominal probe failed ({f}): no nonlinear margins"),
            // Say which of the detector's two criteria decided.
            None if nominal.rate_per_s > 0.0 => format!(
                "nominal loop unstable in the probe (oscillatory mode at {:.2} rad/s grows at {:.3} 1/s): no nonlinear margins",
                nominal.omega_rad_s, nominal.rate_per_s
            ),
            None => format!(
                "nominal loop unstable in the probe (the oscillation dominating the window's end grows at {:.3} 1/s, while the followed mode at {:.2} rad/s decays at {:.3} 1/s: a limit cycle or another loop's mode): no nonlinear margins",
                nominal.dominant_rate_per_s, nominal.omega_rad_s, nominal.rate_per_s
            ),
        });
        return Ok(Measured {
            margins: m,
            nominal,
            nominal_unstable: true,
            notes,
        });
    }
    if nominal.drift_per_s > 0.0 {
        notes.push(format!(
            "slow non-oscillatory drift growing at {:.3} 1/s in the probe (airspeed {:+.3} m/s over {} s): reported, not loop instability",
            nominal.drift_per_s, nominal.airspeed_change_m_s, spec.probe_duration_s
        ));
    }
    let lin = pred.margins;
    let wc0 = if lin.wc_rad_s.is_finite() && lin.wc_rad_s > 0.0 {
        lin.wc_rad_s
    } else {
        2.5
    };
    match spec.method {
        MarginMethod::Confirm => {
            let (mut dm_pred, mut gm_pred) = (lin.dm_s, lin.gm_up_db);
            let mut fr_pm = None;
            if spec.multisine {
                let ms = Multisine::around(
                    wc0,
                    spec.frequency_span,
                    spec.frequency_points,
                    spec.injection_amplitude,
                    f64::from(spec.measure_cycles),
                );
                let mut sc = pr.probe.clone();
                sc.reference = Reference::Hold;
                sc.duration_s = ms.duration_s();
                pr.track_omega_rad_s = f64::NAN;
                let tr = pr.fly(
                    &sc,
                    LoopBreak {
                        injection: ms.injection(),
                        ..LoopBreak::default()
                    },
                )?;
                let points = estimate_loop(&tr, &ms);
                match points.as_deref().and_then(crossover) {
                    Some((wc, pm)) => {
                        fr_pm = Some((wc, pm));
                        if pm > 0.0 {
                            dm_pred = pm.to_radians() / wc;
                        }
                    }
                    None => notes.push(match &tr.failure {
                        Some(f) => format!("multisine flight failed: {f}"),
                        None => format!(
                            "no measured crossover in [{:.2}, {:.2}] rad/s",
                            wc0 / spec.frequency_span,
                            wc0 * spec.frequency_span
                        ),
                    }),
                }
                if let Some(g) = points.as_deref().and_then(upper_gain_margin_db) {
                    gm_pred = g;
                }
            }
            let gtol = GAIN_TOL_DB / 20.0 * std::f64::consts::LN_10;
            let gd = spec.confirm_gain_db / 20.0 * std::f64::consts::LN_10;
            let n = spec.confirm_max_probes;
            pr.track_omega_rad_s = om.gm_up;
            m.gm_up_db = confirm_or_bound(
                0.0,
                spec.gain_max.ln(),
                undb(gm_pred).ln(),
                gd,
                gtol,
                n,
                &mut |x| pr.gain(x.exp()),
            )?
            .map_or(f64::INFINITY, |b| db(b.x.exp()));
            pr.track_omega_rad_s = om.gm_low;
            m.gm_low_db = confirm_or_bound(
                0.0,
                spec.gain_min.ln(),
                undb(lin.gm_low_db).ln(),
                gd,
                gtol,
                n,
                &mut |x| pr.gain(x.exp()),
            )?
            .map_or(f64::NEG_INFINITY, |b| db(b.x.exp()));
            pr.track_omega_rad_s = om.dm;
            let dm = confirm_or_bound(
                0.0,
                spec.max_extra_delay_s,
                dm_pred,
                spec.confirm_delay_s,
                DELAY_TOL_S,
                n,
                &mut |x| pr.delay(x),
            )?;
            m.dm_s = dm.map_or(f64::INFINITY, |b| b.x);
            match (fr_pm, dm) {
                (Some((wc, pm)), _) => {
                    m.wc_rad_s = wc;
                    m.pm_deg = pm;
                }
                // At the delay margin the loop has a pole at j w_c: the
                // extra delay leaves |L| alone, so w_c is the gain
                // crossover and PM = w_c DM.
                (None, Some(b)) if b.omega_rad_s.is_finite() => {
                    m.wc_rad_s = b.omega_rad_s;
                    m.pm_deg = (b.omega_rad_s * b.x).to_degrees();
                }
                _ => {}
            }
            if spec.disk {
                if let Some(d) = pred.disk.filter(|d| d.alpha.is_finite()) {
                    pr.track_omega_rad_s = d.omega_rad_s;
                    let bound = disk_bound(d.skew);
                    if let Some(b) = confirm_or_bound(
                        0.0,
                        bound,
                        d.alpha,
                        spec.confirm_disk,
                        DISK_TOL,
                        n,
                        &mut |a| pr.disk(a, &d),
                    )? {
                        set_disk(&mut m, b.x, d.skew);
                    }
                }
            }
        }
        MarginMethod::Bisection => {
            let bracket = 1.5;
            pr.track_omega_rad_s = om.gm_up;
            m.gm_up_db = search::bisect(
                1.0,
                spec.gain_max,
                undb(lin.gm_up_db),
                bracket,
                spec.gain_iterations,
                true,
                &mut |k| pr.gain(k),
            )?
            .map_or(f64::INFINITY, |b| db(b.x));
            pr.track_omega_rad_s = om.gm_low;
            m.gm_low_db = search::bisect(
                1.0,
                spec.gain_min,
                undb(lin.gm_low_db),
                bracket,
                spec.gain_iterations,
                true,
                &mut |k| pr.gain(k),
            )?
            .map_or(f64::NEG_INFINITY, |b| db(b.x));
            pr.track_omega_rad_s = om.dm;
            m.dm_s = search::bisect(
                0.0,
                spec.max_extra_delay_s,
                lin.dm_s,
                bracket,
                spec.delay_iterations,
                false,
                &mut |t| pr.delay(t),
            )?
            .map_or(f64::INFINITY, |b| b.x);
            if spec.disk {
                if let Some(d) = pred.disk.filter(|d| d.alpha.is_finite()) {
                    pr.track_omega_rad_s = d.omega_rad_s;
                    let bound = disk_bound(d.skew);
                    if let Some(b) = search::bisect(
                        0.0,
                        bound,
                        d.alpha,
                        bracket,
                        spec.gain_iterations,
                        false,
                        &mut |a| pr.disk(a, &d),
                    )? {
                        set_disk(&mut m, b.x, d.skew);
                    }
                }
            }
            let (wc, pm) = sinestream(pr, wc0, &mut notes)?;
            m.wc_rad_s = wc;
            m.pm_deg = pm;
        }
    }
    for (what, v, bound) in [
        ("upper gain margin", m.gm_up_db, db(spec.gain_max)),
        ("gain-reduction margin", -m.gm_low_db, -db(spec.gain_min)),
    ] {
        if v == f64::INFINITY {
            notes.push(format!("{what} beyond {bound:.1} dB (search bound)"));
        }
    }
    if m.dm_s == f64::INFINITY {
        notes.push(format!(
            "delay margin beyond {} s (max_extra_delay_s)",
            spec.max_extra_delay_s
        ));
    }
    if pr.refown_smaller > 0 {
        notes.push(format!(
            "{} probe(s) saturated the loop and were re-flown with a smaller excitation (down to {:.4} rad)",
            pr.refown_smaller,
            pr.smallest_scale * spec.probe_step_rad
        ));
    }
    if pr.unresolved_saturation > 0 {
        notes.push(format!(
            "{} probe(s) still saturated the loop at 1/{} of the excitation and were read as unstable",
            pr.unresolved_saturation,
            1u32 << MAX_HALVINGS
        ));
    }
    Ok(Measured {
        margins: m,
        nominal,
        nominal_unstable: false,
        notes,
    })
}

/// The largest disk size whose perturbation stays proper (the disk must
/// not contain infinity): `2 / (1 + skew)`, slightly inside.
fn disk_bound(skew: f64) -> f64 {
    0.999 * 2.0 / (1.0 + skew)
}

fn set_disk(m: &mut Margins, alpha: f64, skew: f64) {
    let (lo, up, pm) = disk_gain_phase(alpha, skew);
    m.disk_alpha = alpha;
    m.disk_gm_up_db = if up.is_finite() {
        db(up)
    } else {
        f64::INFINITY
    };
    m.disk_gm_low_db = if lo > 0.0 { db(lo) } else { f64::NEG_INFINITY };
    m.disk_pm_deg = pm;
}

/// [`search::confirm`], except that without a prediction inside the range
/// one probe at the bound decides: stable there is "no boundary".
#[allow(clippy::too_many_arguments)]
fn confirm_or_bound(
    stable_at: f64,
    hard: f64,
    x0: f64,
    delta: f64,
    tol: f64,
    max_probes: u32,
    probe: &mut dyn FnMut(f64) -> Result<ProbeReading, FlightError>,
) -> Result<Option<search::Boundary>, FlightError> {
    let inside = x0.is_finite()
        && (x0 - stable_at) * (hard - stable_at) > 0.0
        && (x0 - stable_at).abs() < (hard - stable_at).abs();
    if !inside {
        let r = probe(hard)?;
        if !r.unstable() {
            return Ok(None);
        }
        return search::confirm(
            stable_at,
            hard,
            0.5 * (stable_at + hard),
            delta,
            tol,
            max_probes,
            probe,
        );
    }
    search::confirm(stable_at, hard, x0, delta, tol, max_probes, probe)
}

/// Fourier coefficient of `x` at `omega` over samples `[i0, i1)`.
fn fourier(t: &[f64], x: &[f64], omega: f64, i0: usize, i1: usize) -> Complex64 {
    (i0..i1)
        .map(|i| x[i] * Complex64::from_polar(1.0, -omega * t[i]))
        .sum()
}

/// The bisection method's crossover: one sine-injection flight per
/// frequency, `settle_cycles` then `measure_cycles` whole periods
/// correlated, `L = -U_c / U_p`.
fn sinestream(
    pr: &mut Prober<'_>,
    wc0: f64,
    notes: &mut Vec<String>,
) -> Result<(f64, f64), FlightError> {
    let spec = pr.spec.clone();
    let n = spec.frequency_points;
    let (a, b) = (
        (wc0 / spec.frequency_span).ln(),
        (wc0 * spec.frequency_span).ln(),
    );
    let mut pts = Vec::with_capacity(n);
    for i in 0..n {
        let w = (a + (b - a) * i as f64 / (n - 1) as f64).exp();
        let period = 2.0 * std::f64::consts::PI / w;
        let settle = f64::from(spec.settle_cycles) * period;
        let measure = f64::from(spec.measure_cycles) * period;
        let mut sc = pr.probe.clone();
        sc.reference = Reference::Hold;
        sc.duration_s = settle + measure;
        let tr = pr.fly(
            &sc,
            LoopBreak {
                injection: Injection {
                    sines: vec![Sine {
                        amplitude_norm: spec.injection_amplitude,
                        omega_rad_s: w,
                        phase_rad: 0.0,
                    }],
                    start_s: 0.0,
                    stop_s: None,
                },
                ..LoopBreak::default()
            },
        )?;
        if let Some(f) = &tr.failure {
            notes.push(format!("sine injection at {w:.2} rad/s failed: {f}"));
            continue;
        }
        let i0 = (settle / tr.ts_s).round() as usize;
        let i1 = (i0 + (measure / tr.ts_s).round() as usize).min(tr.len());
        let uc = fourier(&tr.t_s, &tr.elevon_cmd_norm, w, i0, i1);
        let up = fourier(&tr.t_s, &tr.elevon_plant_norm, w, i0, i1);
        if up.norm() > 0.0 {
            pts.push((w, -uc / up));
        }
    }
    Ok(crossover(&pts).unwrap_or_else(|| {
        notes.push(format!(
            "no measured crossover in [{:.2}, {:.2}] rad/s",
            wc0 / spec.frequency_span,
            wc0 * spec.frequency_span
        ));
        (f64::NAN, f64::NAN)
    }))
}
