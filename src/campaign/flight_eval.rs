//! The real evaluator: each run flies the autopilot on the linear or the
//! JSBSim plant ([`crate::flight::fly_with`]) and measures the loop's
//! robustness margins *in the loop*, beside the linear design's margins of
//! the same loop.
//!
//! # What one run does
//! 1. Builds the plant at the run's conditions (trim speed, command delay,
//!    dispersions) and the scheme's autopilot (rate, rate limit, sensor noise
//!    seeded with the run's seed).
//! 2. Flies the spec's scenario (the paper's disturbance amplitudes and the
//!    run's turbulence and gust replacing the scenario's own when given):
//!    Table 2 metrics, saturation time, minimum airspeed, maximum alpha,
//!    failure reason.
//!    On a JSBSim plant ([`JsbsimPlant`]): the hypothesis's aircraft trimmed
//!    at the run's speed (one executive per run, reused by every probe
//!    flight through `Plant::reset`), the run's delay, the elevon
//!    effectiveness dispersion, JSBSim's random generator seeded with the
//!    run's seed, and the spec's throttle law.
//! 3. Linear margins of the loop broken at the plant input,
//!    `L_u = P (C_q + C_r K_Theta / s)` ([`loop_at_plant_input`]), with `P`
//!    the nominal `Q_d` (its rational part with the run's delay) and with `P`
//!    the plant's linearisation at the run's trim and delay (JSBSim's
//!    `FGLinearization` of the full longitudinal model at the plant's own
//!    trim point, times the elevon effectiveness, behind the hypothesis's
//!    command-path lag; at fixed throttle, so an airspeed-hold loop is not
//!    in it).
//! 4. Nonlinear margins (optional), in the same loop, same break point, in
//!    calm air with ideal sensors (probes measure the loop, not the weather),
//!    excited by a small reference step:
//!    - upper gain margin: bisection on a gain `k > 1` at the plant input;
//!    - lower gain-reduction margin: bisection on `k < 1`;
//!    - delay margin: bisection on an extra delay at the plant input;
//!    - phase margin and crossover frequency: sine injection at the plant
//!      input at `frequency_points` log-spaced frequencies around the
//!      linear crossover (a sinestream, as Simulink's `frestimate`), one
//!      flight each; after `settle_cycles` the applied command `u_c` and the
//!      plant input `u_p` are correlated with `e^{-j w t}` over
//!      `measure_cycles` whole periods, `L(jw) = -U_c(jw) / U_p(jw)`; the
//!      crossover `|L| = 1` is interpolated linearly in `log |L|` against
//!      `log w`, the phase margin is `180 deg + arg L` there.
//!
//! # Instability detector
//! A probe flight (a small reference step, `probe_duration_s`) is
//! *unstable* if it fails (envelope exit, NaN, sustained saturation:
//! [`crate::flight::EnvelopeLimits`]), or if the tracking-error envelope is
//! not decaying at its end: the envelopes `A_k = max |r - theta|` over the
//! last `detector_windows` windows of `detector_window_s` (the first
//! window(s), the step's own transient, are left out; the error is first
//! high-passed by subtracting its trailing moving average over two windows,
//! which removes the slow speed/phugoid drift of the aircraft and keeps the
//! oscillation of a loop at its stability boundary) are fitted by
//! `ln A_k = c + sigma t_k` (least squares), and the flight is unstable if
//! `sigma > -detector_min_decay_per_s` while the last envelope is above a
//! floor of 2 % of the probe step (the settling band), or, below the
//! floor, if the envelope still grows faster than 0.1 1/s (an oscillation
//! that has not yet reached the band is unstable all the same; a settled
//! loop's residual wiggle, which may beat but does not grow like that, is
//! stable; below 1e-4 of the floor it is round-off). A growing oscillation
//! (`sigma > 0`), a saturated limit cycle (`sigma ~ 0`) and a diverging
//! drift (an exponential keeps its rate through the high-pass) all trip it. Its bias: a stable loop whose slowest mode decays
//! slower than `detector_min_decay_per_s` (0.02 1/s, a 50 s time constant)
//! is called unstable, so the measured margins sit slightly *inside* the
//! true ones; with the IMC-i loop's lightly damped critical mode near
//! 2.3 rad/s this is about 5 ms of delay margin. The window is at least half
//! a period of the linear crossover (so one window always holds a peak of
//! the critical oscillation), and for a gain `k < 1` the window and the
//! probe are stretched by `1/k` (the loop is about that much slower: its
//! slow oscillation must not pass for growth).
//!
//! # Bisection
//! Each margin is bracketed first from the linear prediction (a factor 1.5
//! on either side, widened by doubling up to the spec's bounds when the
//! bracket is wrong), then bisected `gain_iterations` / `delay_iterations`
//! times (in `log k` for the gains); the result is the middle of the final
//! bracket. Stability is assumed monotonic in the gain and in the delay
//! inside the searched range. A margin not found inside the bounds is `inf`
//! (`-inf` for the lower gain margin).

use num_complex::Complex64;

use super::plan::RunParams;
use super::record::{Margins, RunEvaluator, RunOutcome};
use super::spec::{
    CampaignSpec, FlightSpec, MarginSpec, PlantName, ScenarioName, SchemeName, ThrottleName,
};
use super::CampaignError;
use crate::aircraft::{self, MassDispersion, PlantHypothesis};
use crate::autopilot::{ActuatorConfig, Autopilot, AutopilotConfig, SensorConfig};
use crate::design::linear::{table2_metrics, Table2Window, TABLE2_BAND};
use crate::design::structure::loop_at_plant_input;
use crate::design::{design_scheme, DesignParameters, Scheme, SchemeDesign};
use crate::flight::{
    fly_with, FlightOptions, Gust, Injection, JsbsimConfig, JsbsimPlant, LinearPlant, LoopBreak,
    Plant, Reference, Scenario, ScenarioKind, Sine, ThrottleMode, Trace, Turbulence,
    TurbulenceModel,
};
use crate::lti::{all_margins, FreqResponse, TransferFunction};

/// Frequency range of the linear margins (rad/s): two decades below and
/// one above the paper's band of interest, 2-40 rad/s.
const LINEAR_RANGE_RAD_S: (f64, f64) = (0.02, 400.0);

/// Fraction of the probe step used as the detector's absolute floor (the
/// 2 % settling band of Table 2).
const DETECTOR_FLOOR_FRACTION: f64 = 0.02;

/// Below the floor, the envelope must grow at least this fast (1/s: a
/// doubling in 7 s) for the probe to count as unstable (a stable beat of two
/// decaying modes can rise briefly; a clear exponential growth cannot be
/// stable).
const DETECTOR_GROWTH_BELOW_FLOOR_PER_S: f64 = 0.1;

/// Envelopes below `floor * DETECTOR_NOISE_FRACTION` are settled whatever
/// their slope (round-off level of a deterministic flight).
const DETECTOR_NOISE_FRACTION: f64 = 1e-4;

/// Bracket factor around the linear prediction before bisecting.
const BRACKET_FACTOR: f64 = 1.5;

/// The flight evaluator (see the module docs).
#[derive(Debug, Clone)]
pub struct FlightEvaluator {
    qd: TransferFunction,
    designs: Vec<(SchemeName, SchemeDesign)>,
    flight: FlightSpec,
    margins: MarginSpec,
}

fn to_scheme(s: SchemeName) -> Scheme {
    match s {
        SchemeName::ImcS => Scheme::ImcS,
        SchemeName::ImcI => Scheme::ImcI,
        SchemeName::LsI => Scheme::LsI,
        SchemeName::Pfcd => Scheme::Pfcd,
    }
}

fn to_kind(s: ScenarioName) -> ScenarioKind {
    match s {
        ScenarioName::Paper => ScenarioKind::Paper,
        ScenarioName::PaperStep => ScenarioKind::PaperStep,
        ScenarioName::Small => ScenarioKind::Small,
        ScenarioName::Doublet => ScenarioKind::Doublet,
        ScenarioName::Turbulence => ScenarioKind::Turbulence,
    }
}

/// Headline margins of a linear loop: the smallest upper gain margin above
/// 1 and the largest reduction margin below 1 over all phase crossovers,
/// the smallest delay margin, the phase margin of smallest magnitude and
/// its crossover frequency. No crossing: `inf` / `-inf`, frequency NaN.
pub fn linear_margins(l: &impl FreqResponse) -> Result<Margins, String> {
    let m =
        all_margins(l, LINEAR_RANGE_RAD_S.0, LINEAR_RANGE_RAD_S.1).map_err(|e| e.to_string())?;
    let up = m
        .phase_crossovers
        .iter()
        .filter(|p| p.gain_margin > 1.0)
        .map(|p| p.gain_margin_db)
        .fold(f64::INFINITY, f64::min);
    let low = m
        .phase_crossovers
        .iter()
        .filter(|p| p.gain_margin < 1.0)
        .map(|p| p.gain_margin_db)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(Margins {
        gm_up_db: up,
        gm_low_db: low,
        dm_s: m.delay_margin_s,
        pm_deg: m.phase_margin_deg,
        wc_rad_s: m.w_gc_rad_s,
    })
}

/// Table 2 metrics of a flight, by the design module's own
/// [`table2_metrics`] (the function of the linear Table 2): tracking window
/// up to the first disturbance onset, the 2 % band. NaN where the scenario
/// has no step or the flight is too short (a failure at the start).
struct FlightMetrics {
    ts_s: f64,
    undershoot_rad: f64,
    peak_rad: f64,
    tzc_s: f64,
    ss_error_rad: f64,
    rejects: bool,
}

fn flight_metrics(trace: &Trace, scenario: &Scenario) -> FlightMetrics {
    let nan = FlightMetrics {
        ts_s: f64::NAN,
        undershoot_rad: f64::NAN,
        peak_rad: f64::NAN,
        tzc_s: f64::NAN,
        ss_error_rad: f64::NAN,
        rejects: false,
    };
    let Some(a) = scenario.reference.step_amplitude_rad() else {
        return nan;
    };
    let mut onsets: Vec<f64> = [scenario.eta.map(|d| d.t_s), scenario.rho.map(|d| d.t_s)]
        .into_iter()
        .flatten()
        .collect();
    onsets.sort_by(f64::total_cmp);
    let window = Table2Window {
        reference_rad: a,
        // The whole flight when undisturbed (just past the last sample).
        tracking_end_s: onsets
            .first()
            .copied()
            .unwrap_or(scenario.duration_s + trace.ts_s),
        disturbance_onsets_s: onsets,
        band: TABLE2_BAND,
    };
    match table2_metrics(&trace.t_s, &trace.theta_rad, &window) {
        Ok(m) => FlightMetrics {
            ts_s: m.ts_s,
            undershoot_rad: m.undershoot_rad,
            peak_rad: m.peak_rad,
            tzc_s: m.tzc_s,
            ss_error_rad: m.ss_error_rad,
            // A flight that failed did not reject anything.
            rejects: m.rejects_disturbances && trace.completed(),
        },
        Err(_) => nan,
    }
}

/// The instability detector on a completed probe flight (see the module
/// docs): the tracking error `e = r - theta` minus its trailing moving
/// average over `2 window_s` (one period of the crossover when the window is
/// crossover-limited: it removes the slow drift of the speed/phugoid mode
/// and keeps the oscillation of a loop at its stability boundary, which is
/// at or above the crossover), envelopes `A_k = max |e_hp|` over the last
/// `windows` windows of `window_s`, least-squares slope `sigma` of `ln A_k`
/// against the window centres; unstable iff the last envelope is above
/// `floor` and `sigma > -min_decay_per_s`, or below it (but above the
/// round-off level `1e-4 floor`) and clearly growing (`sigma > 0.1 1/s`).
pub fn envelope_unstable(
    tr: &Trace,
    window_s: f64,
    windows: usize,
    min_decay_per_s: f64,
    floor: f64,
) -> bool {
    let w = ((window_s / tr.ts_s).round() as usize).max(1);
    let m = 2 * w;
    let n = tr.len();
    if n < windows * w + m {
        return true;
    }
    // Trailing moving average by a running sum (exact enough for 1e4 samples).
    let e: Vec<f64> = (0..n)
        .map(|i| tr.reference_rad[i] - tr.theta_rad[i])
        .collect();
    let mut hp = vec![0.0; n];
    let mut sum: f64 = e[..m].iter().sum();
    for i in m..n {
        sum += e[i] - e[i - m];
        hp[i] = e[i] - sum / m as f64;
    }
    let env: Vec<(f64, f64)> = (0..windows)
        .map(|k| {
            let b = n - (windows - 1 - k) * w;
            let a = b - w;
            let amp = hp[a..b].iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            (0.5 * (tr.t_s[a] + tr.t_s[b - 1]), amp)
        })
        .collect();
    let last = env[windows - 1].1;
    if !last.is_finite() {
        return true;
    }
    // Below the floor (a settled loop) only clear growth counts: an
    // oscillation that is still growing but has not yet reached the floor
    // is unstable too, or the measured margins would lean outward. The
    // noise level (`floor * NOISE_FRACTION`) keeps the fit off round-off.
    let below_floor = last <= floor;
    if below_floor && last <= floor * DETECTOR_NOISE_FRACTION {
        return false;
    }
    // ln of a zero envelope: floor it at 1e-300 (a window of exact zeros
    // before a non-zero last window is growth).
    let pts: Vec<(f64, f64)> = env.iter().map(|&(t, a)| (t, a.max(1e-300).ln())).collect();
    let k = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(st, sy), p| (st + p.0 / k, sy + p.1 / k));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mt) * (p.1 - my), b + (p.0 - mt) * (p.0 - mt))
    });
    let sigma = sxy / sxx;
    if below_floor {
        sigma > DETECTOR_GROWTH_BELOW_FLOOR_PER_S
    } else {
        sigma > -min_decay_per_s
    }
}

/// Fourier coefficient of `x` at `omega` over samples `[i0, i1)`.
fn fourier(t: &[f64], x: &[f64], omega: f64, i0: usize, i1: usize) -> Complex64 {
    (i0..i1)
        .map(|i| x[i] * Complex64::from_polar(1.0, -omega * t[i]))
        .sum()
}

/// The crossover `|L| = 1` of a measured frequency response, interpolated
/// linearly in log-magnitude against log-frequency, and the phase margin
/// there (phase unwrapped from the first point). With several crossings
/// between the points, the one of smallest |phase margin| (the headline
/// convention of [`all_margins`]). `None` if `|L|` does not cross 1.
pub fn crossover(points: &[(f64, Complex64)]) -> Option<(f64, f64)> {
    let mut phase: Vec<f64> = points.iter().map(|p| p.1.arg()).collect();
    crate::lti::unwrap_phase_rad(&mut phase);
    let mut best: Option<(f64, f64)> = None;
    for i in 1..points.len() {
        let (w0, l0) = points[i - 1];
        let (w1, l1) = points[i];
        let (m0, m1) = (l0.norm().ln(), l1.norm().ln());
        if !(m0.is_finite() && m1.is_finite()) || (m0 > 0.0) == (m1 > 0.0) {
            continue;
        }
        let f = m0 / (m0 - m1);
        let wc = (w0.ln() + f * (w1.ln() - w0.ln())).exp();
        let ph = phase[i - 1] + f * (phase[i] - phase[i - 1]);
        let pm = (ph.to_degrees() + 180.0).rem_euclid(360.0);
        let pm = if pm >= 180.0 { pm - 360.0 } else { pm };
        if best.is_none_or(|(_, b)| pm.abs() < b.abs()) {
            best = Some((wc, pm));
        }
    }
    best
}

/// Per-plant-step costs measured by [`FlightEvaluator::step_cost_ns`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCost {
    /// Bare `FGFDMExec::Run()` loop in C++ (JSBSim plants only), ns.
    pub jsbsim_raw_ns: Option<f64>,
    /// `Plant::step` with a constant command through the Rust API (FFI,
    /// command path, measurements), ns.
    pub plant_loop_ns: f64,
    /// The closed loop through `fly_with` (plus autopilot, loop break,
    /// envelope checks and trace), ns per plant step.
    pub closed_loop_ns: f64,
}

fn plant_hypothesis(p: PlantName) -> Option<PlantHypothesis> {
    match p {
        PlantName::Identified => Some(PlantHypothesis::Identified),
        PlantName::Physical => Some(PlantHypothesis::Physical),
        PlantName::Linear => None,
    }
}

/// Probe flights of one run: the plant, the autopilot and the probe
/// scenario, plus counters.
struct Prober<'a> {
    plant: &'a mut dyn Plant,
    autopilot: &'a mut Autopilot,
    probe: Scenario,
    spec: &'a MarginSpec,
    /// Detector window at unit gain (s): `detector_window_s`, widened to
    /// half a period of the linear crossover.
    window_s: f64,
    ratio: u64,
    flights: u32,
    steps: u64,
    /// Set by [`measure_margins`] when the unperturbed loop already fails the
    /// detector.
    nominal_unstable: bool,
}

impl Prober<'_> {
    fn fly(&mut self, scenario: &Scenario, brk: LoopBreak) -> Result<Trace, String> {
        let opts = FlightOptions {
            loop_break: brk,
            envelope: None,
        };
        let tr = fly_with(&mut *self.plant, self.autopilot, scenario, &opts)
            .map_err(|e| e.to_string())?;
        self.flights += 1;
        self.steps += (tr.len().saturating_sub(1)) as u64 * self.ratio;
        Ok(tr)
    }

    /// The detector of the module docs.
    fn unstable(&mut self, gain: f64, extra_delay_s: f64) -> Result<bool, String> {
        // A loop with its gain cut by k is about 1/k slower: stretch the
        // detector's time base (window and probe length) by 1/k below k = 1.
        let stretch = if gain < 1.0 { 1.0 / gain } else { 1.0 };
        let window_s = self.window_s * stretch;
        let k = self.spec.detector_windows;
        let mut probe = self.probe.clone();
        // The fitted windows need the moving average's 2 windows of history
        // and half a window of the step's own transient before them.
        probe.duration_s = (self.spec.probe_duration_s * stretch).max((k as f64 + 2.5) * window_s);
        let tr = self.fly(
            &probe,
            LoopBreak {
                gain,
                extra_delay_s,
                injection: Injection::default(),
            },
        )?;
        if tr.failure.is_some() {
            return Ok(true);
        }
        let floor = DETECTOR_FLOOR_FRACTION * self.spec.probe_step_rad;
        Ok(envelope_unstable(
            &tr,
            window_s,
            k,
            self.spec.detector_min_decay_per_s,
            floor,
        ))
    }

    /// Finds the stability boundary between `stable_at` (known stable) and
    /// the search bound `hard`, starting from the linear `guess`: brackets
    /// it (a factor [`BRACKET_FACTOR`] on either side of the guess, then
    /// doubling towards `hard`), then bisects `iterations` times, in log
    /// scale when `log` (gains), arithmetically otherwise (delays, which
    /// start from 0). `None` if still stable at `hard`.
    fn boundary(
        &mut self,
        stable_at: f64,
        hard: f64,
        guess: f64,
        iterations: u32,
        log: bool,
        unstable: &mut dyn FnMut(&mut Self, f64) -> Result<bool, String>,
    ) -> Result<Option<f64>, String> {
        let up = hard > stable_at;
        let inside = |x: f64| {
            x.is_finite()
                && if up {
                    x > stable_at && x < hard
                } else {
                    x < stable_at && x > hard
                }
        };
        let clamp = |x: f64| if up { x.min(hard) } else { x.max(hard) };
        // Multiplicative steps away from / towards `stable_at`.
        let grow = |x: f64, f: f64| clamp(if up { x * f } else { x / f });
        let shrink = |x: f64, f: f64| if up { x / f } else { x * f };
        let g = if inside(guess) { guess } else { hard };
        let mut s = stable_at;
        let mut u = f64::NAN;
        let inner = shrink(g, BRACKET_FACTOR);
        if inside(inner) {
            if unstable(self, inner)? {
                u = inner;
            } else {
                s = inner;
            }
        }
        if u.is_nan() {
            let mut cand = grow(g, BRACKET_FACTOR);
            loop {
                if unstable(self, cand)? {
                    u = cand;
                    break;
                }
                if cand == hard {
                    return Ok(None);
                }
                s = cand;
                cand = grow(cand, 2.0);
            }
        }
        let mid = |a: f64, b: f64| if log { (a * b).sqrt() } else { 0.5 * (a + b) };
        for _ in 0..iterations {
            let m = mid(s, u);
            if unstable(self, m)? {
                u = m;
            } else {
                s = m;
            }
        }
        Ok(Some(mid(s, u)))
    }
}

impl FlightEvaluator {
    /// Designs every scheme of the spec from the identified `Q_d` with the
    /// paper's parameters.
    ///
    /// # Errors
    /// [`CampaignError::Setup`] if a design fails.
    pub fn new(spec: &CampaignSpec, _file: &str) -> Result<Self, CampaignError> {
        let qd = crate::design::models::identified_qd()
            .map_err(|e| CampaignError::Setup(e.to_string()))?;
        let p = DesignParameters::default();
        let designs = spec
            .schemes
            .iter()
            .map(|&s| {
                design_scheme(to_scheme(s), &qd, &p)
                    .map(|d| (s, d))
                    .map_err(|e| CampaignError::Setup(format!("design of {}: {e}", s.id())))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            qd,
            designs,
            flight: spec.flight.clone(),
            margins: spec.margins.clone(),
        })
    }

    fn design(&self, s: SchemeName) -> Option<&SchemeDesign> {
        self.designs.iter().find(|(n, _)| *n == s).map(|(_, d)| d)
    }

    fn dt_s(&self) -> f64 {
        1.0 / self.flight.jsbsim_rate_hz
    }

    /// The plant of a run and its linearisation (the linear plant is its own).
    fn plant(&self, p: &RunParams) -> Result<(Box<dyn Plant>, TransferFunction), String> {
        match p.plant {
            PlantName::Linear => {
                let plant = LinearPlant::new(&self.qd, p.delay_s, self.dt_s())
                    .map_err(|e| e.to_string())?;
                let lin = self
                    .qd
                    .rational_part()
                    .with_delay(p.delay_s)
                    .map_err(|e| e.to_string())?;
                Ok((Box::new(plant), lin))
            }
            PlantName::Identified | PlantName::Physical => {
                let hypothesis = plant_hypothesis(p.plant).unwrap_or(PlantHypothesis::Identified);
                let k_e = 1.0 + p.elevon_effectiveness_pct / 100.0;
                let cfg = self.jsbsim_config(p, hypothesis);
                let mut plant = JsbsimPlant::new(&cfg).map_err(|e| format!("JSBSim plant: {e}"))?;
                // FGLinearization at the plant's own trim point: q per unit
                // elevator-cmd-norm of the full longitudinal model, times the
                // elevon effectiveness, behind the hypothesis's command-path
                // lag, with the run's delay.
                let pitch = aircraft::linearize_pitch(plant.fdm_mut())
                    .map_err(|e| format!("linearisation: {e}"))?;
                let mut lin = pitch
                    .full
                    .series(&TransferFunction::gain(k_e).map_err(|e| e.to_string())?);
                if let Some(lag) =
                    aircraft::command_path_lag(hypothesis).map_err(|e| e.to_string())?
                {
                    lin = lin.series(&lag);
                }
                let lin = lin
                    .rational_part()
                    .with_delay(p.delay_s)
                    .map_err(|e| e.to_string())?;
                Ok((Box::new(plant), lin))
            }
        }
    }

    fn jsbsim_config(&self, p: &RunParams, hypothesis: PlantHypothesis) -> JsbsimConfig {
        JsbsimConfig {
            hypothesis,
            speed_m_s: p.speed_m_s,
            delay_s: p.delay_s,
            rate_hz: self.flight.jsbsim_rate_hz,
            throttle: match self.flight.throttle {
                ThrottleName::HoldTrim => ThrottleMode::HoldTrim,
                ThrottleName::AirspeedHold => ThrottleMode::airspeed_hold(),
            },
            elevon_effectiveness: 1.0 + p.elevon_effectiveness_pct / 100.0,
            // A dispersed copy of the aircraft files, written once per run
            // (aircraft::dispersion); zero = the nominal files.
            mass: MassDispersion {
                mass_pct: p.mass_pct,
                iyy_pct: p.iyy_pct,
                cg_pct_mac: p.cg_pct,
            },
            seed: p.seed,
        }
    }

    fn autopilot(
        &self,
        design: &SchemeDesign,
        p: &RunParams,
        noise: bool,
    ) -> Result<Autopilot, String> {
        let cfg = AutopilotConfig {
            rate_hz: self.flight.autopilot_rate_hz,
            actuator: ActuatorConfig {
                rate_limit_norm_per_s: p.rate_limit_per_s.is_finite().then_some(p.rate_limit_per_s),
                ..ActuatorConfig::default()
            },
            sensors: if noise {
                SensorConfig {
                    q_noise_std_rad_s: p.noise_q_rad_s,
                    theta_noise_std_rad: p.noise_theta_rad,
                    ..SensorConfig::default()
                }
            } else {
                SensorConfig::default()
            },
            seed: p.seed,
            ..AutopilotConfig::default()
        };
        Autopilot::new(design, &cfg).map_err(|e| e.to_string())
    }

    /// The run's scenario: the spec's, with the run's duration, disturbance
    /// amplitudes (where the scenario has eta / rho) and atmosphere (where
    /// the run sets turbulence or a gust).
    fn scenario(&self, p: &RunParams, kind: ScenarioName) -> Scenario {
        let mut s = to_kind(kind).scenario();
        s.duration_s = self.flight.duration_s;
        s.disturbance = self.flight.disturbance;
        if let Some(eta) = s.eta.as_mut() {
            eta.amplitude = p.eta_rad_s;
        }
        if let Some(rho) = s.rho.as_mut() {
            rho.amplitude = p.rho_rad;
        }
        if p.turbulence_severity > 0.0 || p.turbulence_w20_m_s > 0.0 {
            s.atmosphere.turbulence = Some(Turbulence {
                model: TurbulenceModel::Milspec,
                windspeed_20ft_m_s: p.turbulence_w20_m_s,
                severity: p.turbulence_severity as u8,
            });
        }
        if p.gust_m_s != 0.0 {
            s.atmosphere.gust = Some(Gust {
                t_s: 2.0,
                rise_s: 0.25,
                hold_s: 0.5,
                fall_s: 0.25,
                down_m_s: -p.gust_m_s,
            });
        }
        s
    }

    fn run(&self, p: &RunParams) -> Result<RunOutcome, String> {
        let design = self
            .design(p.scheme)
            .ok_or_else(|| format!("scheme {} was not designed", p.scheme.id()))?;
        let (mut plant, lin) = self.plant(p)?;
        let mut ap = self.autopilot(design, p, true)?;
        let ratio = (self.flight.jsbsim_rate_hz / self.flight.autopilot_rate_hz).round() as u64;
        let scenario = self.scenario(p, self.flight_scenario());
        let tr = fly_with(&mut *plant, &mut ap, &scenario, &FlightOptions::default())
            .map_err(|e| e.to_string())?;
        let fm = flight_metrics(&tr, &scenario);
        let mut out = RunOutcome {
            failure: tr.failure.as_ref().map(|f| f.to_string()),
            failure_time_s: tr.failure.as_ref().map_or(f64::NAN, |f| f.t_s),
            ts_s: fm.ts_s,
            undershoot_rad: fm.undershoot_rad,
            peak_rad: fm.peak_rad,
            tzc_s: fm.tzc_s,
            ss_error_rad: fm.ss_error_rad,
            rejects_disturbances: fm.rejects,
            saturation_time_s: tr.saturation_time_s(),
            min_airspeed_m_s: tr.min_airspeed_m_s(),
            max_alpha_rad: tr.max_alpha_rad(),
            plant_steps: (tr.len().saturating_sub(1)) as u64 * ratio,
            ..RunOutcome::default()
        };
        let qd_run = self
            .qd
            .rational_part()
            .with_delay(p.delay_s)
            .map_err(|e| e.to_string())?;
        let mut notes = Vec::new();
        match linear_margins(&loop_at_plant_input(design, &qd_run)) {
            Ok(m) => out.linear_qd = m,
            Err(e) => notes.push(format!("linear Q_d margins: {e}")),
        }
        match linear_margins(&loop_at_plant_input(design, &lin)) {
            Ok(m) => out.linear_plant = m,
            Err(e) => notes.push(format!("linear plant margins: {e}")),
        }
        if self.margins.enabled {
            let mut probe_ap = self.autopilot(design, p, false)?;
            let mut probe = self.scenario(p, ScenarioName::Small);
            probe.atmosphere = Default::default();
            probe.eta = None;
            probe.rho = None;
            probe.duration_s = self.margins.probe_duration_s;
            probe.reference = Reference::Step {
                amplitude_rad: self.margins.probe_step_rad,
                t_s: 0.0,
            };
            let lin_m = if out.linear_plant.pm_deg.is_finite() {
                out.linear_plant
            } else {
                out.linear_qd
            };
            let window_s = if lin_m.wc_rad_s.is_finite() && lin_m.wc_rad_s > 0.0 {
                self.margins
                    .detector_window_s
                    .max(std::f64::consts::PI / lin_m.wc_rad_s)
            } else {
                self.margins.detector_window_s
            };
            let mut pr = Prober {
                plant: &mut *plant,
                autopilot: &mut probe_ap,
                probe,
                spec: &self.margins,
                window_s,
                ratio,
                flights: 0,
                steps: 0,
                nominal_unstable: false,
            };
            out.nonlinear = measure_margins(&mut pr, &lin_m, &mut notes)?;
            out.margin_flights = pr.flights;
            out.plant_steps += pr.steps;
            if pr.nominal_unstable && p.plant != PlantName::Linear {
                // Does the linear prediction see it? The same probe and the
                // same detector on the linearised plant (JSBSim's
                // FGLinearization at this run's trim, with the run's delay):
                // a divergence that the linearisation shares is a slow linear
                // closed-loop mode the crossover margins cannot show; one it
                // does not share is nonlinear.
                let mut lin_plant = LinearPlant::new(&lin.rational_part(), p.delay_s, self.dt_s())
                    .map_err(|e| e.to_string())?;
                let mut lin_ap = self.autopilot(design, p, false)?;
                let mut lpr = Prober {
                    plant: &mut lin_plant,
                    autopilot: &mut lin_ap,
                    probe: pr.probe.clone(),
                    spec: &self.margins,
                    window_s,
                    ratio,
                    flights: 0,
                    steps: 0,
                    nominal_unstable: false,
                };
                notes.push(if lpr.unstable(1.0, 0.0)? {
                    "the linearised closed loop diverges too (a slow linear mode: the linear margins miss it)".into()
                } else {
                    "the linearised closed loop is stable: the divergence is nonlinear".into()
                });
                out.margin_flights += lpr.flights;
                out.plant_steps += lpr.steps;
            }
        }
        out.note = notes.join("; ");
        Ok(out)
    }

    fn flight_scenario(&self) -> ScenarioName {
        self.flight.scenario
    }

    /// Benchmark helper: the cost per plant step (ns) of the raw plant loop
    /// (reset, then `seconds` of steps at the trim command, nothing
    /// else) and of the closed loop through [`fly_with`] (attitude hold:
    /// autopilot, loop break, envelope checks, trace; from the difference of
    /// a `seconds` and a `2 seconds` flight, so that the reset cancels), on
    /// the plant of `run` with its plant replaced by `plant`, and for a
    /// JSBSim plant the bare C++ `FGFDMExec::Run()` loop.
    ///
    /// # Errors
    /// The plant or the autopilot cannot be built, or the flight fails to
    /// start.
    pub fn step_cost_ns(
        &self,
        run: &RunParams,
        plant: PlantName,
        seconds: f64,
    ) -> Result<StepCost, String> {
        let p = RunParams {
            plant,
            ..run.clone()
        };
        let design = self
            .design(p.scheme)
            .ok_or_else(|| format!("scheme {} was not designed", p.scheme.id()))?;
        let (mut plant, _) = self.plant(&p)?;
        let calm = Default::default();
        let n = (seconds / self.dt_s()).round() as u64;
        // Raw loop.
        // Each timing is the best of REPEATS (the least disturbed by other
        // processes on a shared machine).
        const REPEATS: usize = 3;
        let mut raw = f64::INFINITY;
        for _ in 0..REPEATS {
            plant.reset(&calm).map_err(|e| e.to_string())?;
            let t1 = std::time::Instant::now();
            for _ in 0..n {
                plant
                    .step(std::hint::black_box(0.0))
                    .map_err(|e| e.to_string())?;
            }
            std::hint::black_box(plant.measure());
            raw = raw.min(t1.elapsed().as_secs_f64() / n as f64);
        }
        // Closed loop: flights of `seconds` and `2 seconds`; the difference
        // of their times over the difference of their steps cancels the
        // reset (trim restore, engine steady state) and the set-up.
        let mut ap = self.autopilot(design, &p, false)?;
        let mut sc = self.scenario(&p, ScenarioName::Small);
        sc.atmosphere = Default::default();
        sc.reference = Reference::Hold;
        let ratio = (self.flight.jsbsim_rate_hz / self.flight.autopilot_rate_hz).round() as u64;
        let mut timed = |duration_s: f64| -> Result<(f64, u64), String> {
            sc.duration_s = duration_s;
            let t = std::time::Instant::now();
            let tr = fly_with(&mut *plant, &mut ap, &sc, &FlightOptions::default())
                .map_err(|e| e.to_string())?;
            let el = t.elapsed().as_secs_f64();
            if let Some(f) = &tr.failure {
                return Err(format!("benchmark flight failed: {f}"));
            }
            Ok((el, (tr.len().saturating_sub(1)) as u64 * ratio))
        };
        let (mut t1, mut t2, mut n1, mut n2) = (f64::INFINITY, f64::INFINITY, 0, 0);
        for _ in 0..REPEATS {
            let (a, na) = timed(seconds)?;
            let (b, nb) = timed(2.0 * seconds)?;
            (t1, t2, n1, n2) = (t1.min(a), t2.min(b), na, nb);
        }
        let closed = (t2 - t1) / (n2 - n1) as f64;
        // The bare C++ loop of FGFDMExec::Run() on the same trimmed aircraft.
        let jsbsim_raw_ns = match plant_hypothesis(p.plant) {
            Some(h) => {
                let mut jp =
                    JsbsimPlant::new(&self.jsbsim_config(&p, h)).map_err(|e| e.to_string())?;
                let mut best = f64::INFINITY;
                for _ in 0..REPEATS {
                    jp.reset(&calm).map_err(|e| e.to_string())?;
                    let t = std::time::Instant::now();
                    jp.fdm_mut()
                        .run_raw_loop(n as usize)
                        .map_err(|e| e.to_string())?;
                    best = best.min(t.elapsed().as_secs_f64() / n as f64);
                }
                Some(best * 1e9)
            }
            None => None,
        };
        Ok(StepCost {
            jsbsim_raw_ns,
            plant_loop_ns: raw * 1e9,
            closed_loop_ns: closed * 1e9,
        })
    }
}

/// All nonlinear margins of one run (see the module docs).
fn measure_margins(
    pr: &mut Prober<'_>,
    lin: &Margins,
    notes: &mut Vec<String>,
) -> Result<Margins, String> {
    let spec = pr.spec.clone();
    let mut m = Margins::NAN;
    if pr.unstable(1.0, 0.0)? {
        pr.nominal_unstable = true;
        notes.push("nominal loop unstable in the probe: no nonlinear margins".into());
        return Ok(m);
    }
    let db = |k: f64| 20.0 * k.log10();
    let undb = |d: f64| 10f64.powf(d / 20.0);
    let gain = |pr: &mut Prober<'_>, k: f64| pr.unstable(k, 0.0);
    m.gm_up_db = match pr.boundary(
        1.0,
        spec.gain_max,
        undb(lin.gm_up_db),
        spec.gain_iterations,
        true,
        &mut |p, k| gain(p, k),
    )? {
        Some(k) => db(k),
        None => {
            notes.push(format!(
                "upper gain margin beyond {:.1} dB (gain_max)",
                db(spec.gain_max)
            ));
            f64::INFINITY
        }
    };
    m.gm_low_db = match pr.boundary(
        1.0,
        spec.gain_min,
        undb(lin.gm_low_db),
        spec.gain_iterations,
        true,
        &mut |p, k| gain(p, k),
    )? {
        Some(k) => db(k),
        None => f64::NEG_INFINITY,
    };
    m.dm_s = match pr.boundary(
        0.0,
        spec.max_extra_delay_s,
        lin.dm_s,
        spec.delay_iterations,
        false,
        &mut |p, d| p.unstable(1.0, d),
    )? {
        Some(d) => d,
        None => {
            notes.push(format!(
                "delay margin beyond {} s (max_extra_delay_s)",
                spec.max_extra_delay_s
            ));
            f64::INFINITY
        }
    };
    // Frequency response at the break around the predicted crossover.
    let wc0 = if lin.wc_rad_s.is_finite() {
        lin.wc_rad_s
    } else {
        5.0
    };
    let n = spec.frequency_points;
    let (a, b) = (
        (wc0 / spec.frequency_span).ln(),
        (wc0 * spec.frequency_span).ln(),
    );
    let mut pts = Vec::with_capacity(n);
    for i in 0..n {
        let w = (a + (b - a) * i as f64 / (n - 1) as f64).exp();
        let period = 2.0 * std::f64::consts::PI / w;
        let settle = spec.settle_cycles as f64 * period;
        let measure = spec.measure_cycles as f64 * period;
        let mut sc = pr.probe.clone();
        sc.reference = Reference::Hold;
        sc.duration_s = settle + measure;
        let tr = pr.fly(
            &sc,
            LoopBreak {
                gain: 1.0,
                extra_delay_s: 0.0,
                injection: Injection {
                    sines: vec![Sine {
                        amplitude_norm: spec.injection_amplitude,
                        omega_rad_s: w,
                        phase_rad: 0.0,
                    }],
                    start_s: 0.0,
                    stop_s: None,
                },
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
    match crossover(&pts) {
        Some((wc, pm)) => {
            m.wc_rad_s = wc;
            m.pm_deg = pm;
        }
        None => notes.push(format!(
            "no measured crossover in [{:.2}, {:.2}] rad/s",
            wc0 / spec.frequency_span,
            wc0 * spec.frequency_span
        )),
    }
    Ok(m)
}

impl RunEvaluator for FlightEvaluator {
    fn name(&self) -> &'static str {
        "flight"
    }

    fn check(&self, spec: &CampaignSpec, file: &str) -> Result<(), CampaignError> {
        Self::check_spec(spec, file)
    }

    fn evaluate(&self, params: &RunParams) -> RunOutcome {
        self.run(params).unwrap_or_else(RunOutcome::failed)
    }
}

impl FlightEvaluator {
    /// The evaluator's support check (see [`RunEvaluator::check`]), without
    /// building the designs, so that an unsupported spec is refused before
    /// any set-up work.
    ///
    /// # Errors
    /// [`CampaignError::Unsupported`] naming the field.
    pub fn check_spec(spec: &CampaignSpec, file: &str) -> Result<(), CampaignError> {
        let unsupported = |field: &str, message: String| CampaignError::Unsupported {
            file: file.to_string(),
            field: field.to_string(),
            evaluator: "flight",
            message,
        };
        let d = &spec.dispersions;
        let nonzero =
            |a: &super::spec::Axis| a.grid_values().iter().any(|v| *v != 0.0) || a.is_swept();
        // Mass, Iyy and CG: the JSBSim plant's ranges, checked up front on
        // the axis bounds (a bad value would otherwise fail every run).
        for (name, axis, (lo, hi)) in [
            (
                "mass_pct",
                &d.mass_pct,
                aircraft::dispersion::MASS_PCT_RANGE,
            ),
            ("iyy_pct", &d.iyy_pct, aircraft::dispersion::IYY_PCT_RANGE),
            ("cg_pct", &d.cg_pct, aircraft::dispersion::CG_PCT_MAC_RANGE),
        ] {
            let (a, b) = axis_bounds(axis);
            if !(a.is_finite() && b.is_finite() && a >= lo && b <= hi) {
                return Err(unsupported(
                    &format!("dispersions.{name}"),
                    format!(
                        "values from {a} to {b} % leave the JSBSim plant's range [{lo}, {hi}] %"
                    ),
                ));
            }
            if spec.plants.contains(&PlantName::Linear) && nonzero(axis) {
                return Err(unsupported(
                    &format!("dispersions.{name}"),
                    "the linear plant (Q_d) has no mass properties (use a JSBSim plant)".into(),
                ));
            }
        }
        if spec.plants.contains(&PlantName::Linear) {
            for (name, axis) in [
                ("elevon_effectiveness_pct", &d.elevon_effectiveness_pct),
                ("turbulence_severity", &d.turbulence_severity),
                ("turbulence_w20_m_s", &d.turbulence_w20_m_s),
                ("gust_m_s", &d.gust_m_s),
            ] {
                if nonzero(axis) {
                    return Err(unsupported(
                        &format!("dispersions.{name}"),
                        "the linear plant has no wind input and no elevon-effectiveness scale (use a JSBSim plant)".into(),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The smallest and largest value an axis can take.
fn axis_bounds(axis: &super::spec::Axis) -> (f64, f64) {
    match axis {
        super::spec::Axis::Range { min, max, .. } => (min.min(*max), min.max(*max)),
        other => other
            .grid_values()
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            }),
    }
}

#[cfg(test)]
mod tests {
    use super::envelope_unstable;
    use crate::flight::Trace;

    /// A 10 s trace at 200 Hz whose tracking error is `e(t)` (reference 0).
    fn trace_with_error(e: impl Fn(f64) -> f64) -> Trace {
        let ts = 0.005;
        let n = 2001;
        let mut tr = Trace::with_capacity("synthetic", "probe", ts, ts, n);
        for i in 0..n {
            let t = i as f64 * ts;
            tr.t_s.push(t);
            tr.reference_rad.push(0.0);
            tr.theta_rad.push(-e(t));
        }
        tr
    }

    /// The probe's settings: 1 s windows, 3 of them, 0.02 1/s decay, a floor
    /// of 2 % of a 0.05 rad step.
    fn unstable(e: impl Fn(f64) -> f64) -> bool {
        envelope_unstable(&trace_with_error(e), 1.0, 3, 0.02, 0.02 * 0.05)
    }

    #[test]
    fn decaying_oscillation_is_stable() {
        assert!(!unstable(|t| 0.01 * (-0.5 * t).exp() * (3.0 * t).sin()));
    }

    #[test]
    fn growing_oscillation_is_unstable() {
        assert!(unstable(|t| 0.01 * (0.2 * t).exp() * (3.0 * t).sin()));
    }

    #[test]
    fn limit_cycle_above_the_floor_is_unstable() {
        assert!(unstable(|t| 0.01 * (3.0 * t).sin()));
    }

    #[test]
    fn growth_still_below_the_floor_is_unstable() {
        // 1e-5 e^{0.3 t} reaches 2e-4 at 10 s, a fifth of the 1e-3 floor.
        assert!(unstable(|t| 1e-5 * (0.3 * t).exp() * (3.0 * t).sin()));
    }

    #[test]
    fn slow_wiggle_below_the_floor_is_stable() {
        // Constant 1e-4 wiggle: inside the band and not growing.
        assert!(!unstable(|t| 1e-4 * (3.0 * t).sin()));
    }

    #[test]
    fn round_off_growth_is_stable() {
        assert!(!unstable(|t| 1e-12 * (0.5 * t).exp() * (3.0 * t).sin()));
    }
}
