//! CI smoke flights on the JSBSim aircraft at the nominal speed (18 m/s):
//! every scheme flies the paper's scenario and the small step; the autopilot
//! is the one `tests/autopilot.rs` checks on the linear plant.
//!
//! What is asserted, and why the tolerances are what they are, is said at
//! each test. The recurring physics: `Q_d` is a short-period model (constant
//! speed, DC gain 1.62 from elevon to pitch rate), the JSBSim aircraft is
//! matched to it in the paper's 2-40 rad/s band but also has a phugoid
//! (0.74 rad/s, damping 0.32) and a zero of `q/elevon` near the origin, so
//! the slow part of every pitch-angle response differs from `Q_d`'s. The fast
//! part (undershoot, zero crossing) does not.

use std::f64::consts::FRAC_PI_6;

use imcpitch::aircraft::PlantHypothesis;
use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::design::models::identified_qd;
use imcpitch::design::{design_scheme, DesignParameters, Scheme};
use imcpitch::flight::{
    flight_metrics, fly, fly_with, FailureReason, FlightOptions, JsbsimConfig, JsbsimPlant,
    LinearPlant, LoopBreak, Plant, Scenario, ScenarioKind, ThrottleMode, Trace,
};

fn autopilot(s: Scheme) -> Autopilot {
    let d = design_scheme(s, &identified_qd().unwrap(), &DesignParameters::default()).unwrap();
    Autopilot::new(&d, &AutopilotConfig::default()).unwrap()
}

/// The identified aircraft at 18 m/s with the airspeed hold: the paper's
/// 30 deg step is a sustained climb that the trim throttle cannot sustain
/// (it stalls within 5 s, see `trim_throttle_cannot_sustain_the_paper_step`).
fn held_plant() -> JsbsimPlant {
    JsbsimPlant::new(&JsbsimConfig {
        throttle: ThrottleMode::airspeed_hold(),
        ..JsbsimConfig::default()
    })
    .unwrap()
}

fn flown(plant: &mut dyn Plant, s: Scheme, sc: &Scenario) -> Trace {
    let tr = fly(plant, &mut autopilot(s), sc).unwrap();
    assert!(tr.completed(), "{s} on {}: {:?}", plant.name(), tr.failure);
    tr
}

#[test]
fn paper_step_every_scheme_tracks_the_reference() {
    let mut plant = held_plant();
    let sc = ScenarioKind::PaperStep.scenario();
    for s in Scheme::ALL {
        let tr = flown(&mut plant, s, &sc);
        let m = flight_metrics(&tr, &sc);
        let e = FRAC_PI_6 - tr.theta_out_rad.last().unwrap();
        // The integral action of the IMC schemes (in the inner loop, with
        // the outer loop type 1 through theta = int q) removes the error in
        // 10 s even on the nonlinear aircraft: within the 2 % band.
        // PFCD's only integrator sits behind a zero at 0.0032 rad/s, so over
        // 10 s it is a proportional loop and the low-frequency gain the
        // phugoid takes away from q/elevon (zero near the origin) shows as a
        // steady error: within 25 % (measured 16 %).
        let tol = if s == Scheme::Pfcd { 0.25 } else { 0.02 };
        assert!(e.abs() < tol * FRAC_PI_6, "{s}: final error {e}");
        // No runaway overshoot: the climb's gravity and phugoid coupling
        // add up to 15 % to the linear peak (measured 0.59-0.60 rad).
        let t2 = m.table2.unwrap();
        assert!(t2.peak_rad < 1.25 * FRAC_PI_6, "{s}: {t2:?}");
        assert_eq!(
            m.saturation_time_s, 0.0,
            "{s}: the paper step never saturates"
        );
    }
}

#[test]
fn imc_schemes_reject_the_paper_disturbances() {
    // The disturbance response is the paper flight minus the same flight
    // without eta and rho (same plant, same autopilot): it isolates eta
    // (-0.05 rad/s on q, integrated into theta) and rho (-0.105 rad on
    // theta) from the tracking response.
    let mut plant = held_plant();
    for s in Scheme::ALL {
        let with = flown(&mut plant, s, &ScenarioKind::Paper.scenario());
        let without = flown(&mut plant, s, &ScenarioKind::PaperStep.scenario());
        let d: Vec<f64> = with
            .theta_out_rad
            .iter()
            .zip(&without.theta_out_rad)
            .map(|(a, b)| a - b)
            .collect();
        let peak = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let last = d.last().unwrap().abs();
        assert!(peak > 0.1, "{s}: the disturbances must show ({peak})");
        if s == Scheme::Pfcd {
            // Table 2: PFCD does not reject (measured 88 % left at 10 s).
            assert!(last > 0.5 * peak, "{s}: {last} of {peak}");
        } else {
            // 5.5 s after the last onset at most a quarter is left (measured
            // 12-18 %). Not zero as on Q_d: eta read as a pitch-rate output
            // disturbance makes the loop pitch the real aircraft up at
            // 0.05 rad/s for good, a steepening climb whose changing trim the
            // inner integrator must keep following.
            assert!(last < 0.25 * peak, "{s}: {last} of {peak} left");
        }
    }
}

#[test]
fn small_step_agrees_with_the_linear_models_and_never_saturates() {
    // Throttle at trim: the linearisation holds it too.
    let qd = identified_qd().unwrap();
    let sc = ScenarioKind::Small.scenario();
    let rms = |a: &Trace, b: &Trace| {
        let n = a.len().min(b.len());
        let ss: f64 = (0..n)
            .map(|i| (a.theta_out_rad[i] - b.theta_out_rad[i]).powi(2))
            .sum();
        (ss / n as f64).sqrt() / 0.05
    };
    for h in PlantHypothesis::ALL {
        let cfg = JsbsimConfig {
            hypothesis: h,
            ..JsbsimConfig::default()
        };
        let mut nonlinear = JsbsimPlant::new(&cfg).unwrap();
        let mut linearised = LinearPlant::from_jsbsim(&cfg).unwrap();
        let mut q_d = LinearPlant::new(&qd, cfg.delay_s, 1.0 / cfg.rate_hz).unwrap();
        for s in Scheme::ALL {
            let a = flown(&mut nonlinear, s, &sc);
            let b = flown(&mut linearised, s, &sc);
            let c = flown(&mut q_d, s, &sc);
            assert_eq!(a.saturation_time_s(), 0.0, "{h} {s}: saturated");
            // Nonlinear vs its own linearisation: a 0.05 rad step is the
            // linear regime, the whole theta trace agrees within 2 % RMS of
            // the step (measured 0.45-1.0 %: the residual is the change of
            // dynamic pressure with the 0.8 m/s speed loss).
            let r = rms(&a, &b);
            assert!(r < 0.02, "{h} {s}: RMS vs linearisation {r}");
            let (ma, mc) = (
                flight_metrics(&a, &sc).table2.unwrap(),
                flight_metrics(&c, &sc).table2.unwrap(),
            );
            // Nonlinear vs Q_d: the non-minimum-phase start is decided in
            // the matched band (|dB| <= 0.6, phase <= 2.4 deg there), so the
            // zero-crossing time agrees to 10 ms (measured <= 6 ms, 1.4 %)
            // and the undershoot peak to 10 % (measured <= 5 %).
            assert!(
                (ma.tzc_s - mc.tzc_s).abs() < 0.01,
                "{h} {s}: {ma:?} vs {mc:?}"
            );
            assert!(
                (ma.undershoot_rad - mc.undershoot_rad).abs() < 0.1 * mc.undershoot_rad.abs(),
                "{h} {s}: {ma:?} vs {mc:?}"
            );
            // Settling is NOT compared with Q_d: below 2 rad/s the phugoid
            // takes the gain that Q_d's DC gain promises (RMS differences of
            // 9-35 % of the step); the JSBSim linearisation above shows that
            // this is linear dynamics Q_d lacks, not a nonlinearity.
            assert!(rms(&a, &c) > 5.0 * r, "{h} {s}");
        }
    }
}

#[test]
fn large_extra_delay_is_a_failed_flight() {
    // 0.5 s of extra delay at the plant input (the loop break): the IMC-i
    // loop's linear delay margin is far below that; the flight must end
    // early as failed (stall or pitch runaway), not panic or hang.
    let mut plant = held_plant();
    let opts = FlightOptions {
        loop_break: LoopBreak {
            extra_delay_s: 0.5,
            ..LoopBreak::default()
        },
        ..FlightOptions::default()
    };
    let sc = ScenarioKind::PaperStep.scenario();
    for s in [Scheme::ImcS, Scheme::ImcI] {
        let tr = fly_with(&mut plant, &mut autopilot(s), &sc, &opts).unwrap();
        let f = tr
            .failure
            .clone()
            .unwrap_or_else(|| panic!("{s}: flight should fail"));
        assert!(f.t_s < sc.duration_s);
        assert!(
            matches!(
                f.reason,
                FailureReason::Stall { .. }
                    | FailureReason::ThetaRunaway { .. }
                    | FailureReason::SustainedSaturation { .. }
            ),
            "{s}: {f}"
        );
    }
}

#[test]
fn trim_throttle_cannot_sustain_the_paper_step() {
    // Without the airspeed hold the 30 deg climb bleeds speed at about
    // g sin(30 deg) - excess thrust; the IMC-i flight leaves the envelope
    // (stall or low airspeed) before the end: a nonlinear limit the linear
    // analysis cannot show.
    let mut plant = JsbsimPlant::new(&JsbsimConfig::default()).unwrap();
    let tr = fly(
        &mut plant,
        &mut autopilot(Scheme::ImcI),
        &ScenarioKind::PaperStep.scenario(),
    )
    .unwrap();
    let f = tr
        .failure
        .clone()
        .expect("the climb must leave the envelope");
    assert!(
        matches!(
            f.reason,
            FailureReason::Stall { .. } | FailureReason::LowAirspeed { .. }
        ),
        "{f}"
    );
    assert!(tr.min_airspeed_m_s() < 12.0);
}

#[test]
fn turbulence_flight_is_reproducible_from_the_seed() {
    let cfg = |seed| JsbsimConfig {
        throttle: ThrottleMode::airspeed_hold(),
        seed,
        ..JsbsimConfig::default()
    };
    let sc = ScenarioKind::Turbulence.scenario();
    let fly_fresh = |seed| {
        let mut p = JsbsimPlant::new(&cfg(seed)).unwrap();
        flown(&mut p, Scheme::ImcI, &sc)
    };
    let (a, b, c) = (fly_fresh(1), fly_fresh(1), fly_fresh(2));
    assert_eq!(a.theta_rad, b.theta_rad);
    assert_ne!(a.theta_rad, c.theta_rad);
    // The turbulence and the gust move the attitude that IMC-i holds.
    let max = a.theta_rad.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(max > 0.01 && max < 0.5, "{max}");
}

#[test]
fn loop_break_sides_are_recorded() {
    // Sine injection at the plant input of the nominal loop: the trace
    // holds u_c (elevon_cmd_norm) and u_p = u_c + d (elevon_plant_norm), the
    // two signals a frequency-response estimate of L(jw) = -U_c/U_p needs.
    use imcpitch::flight::{Injection, Sine};
    let mut plant = held_plant();
    let opts = FlightOptions {
        loop_break: LoopBreak {
            injection: Injection {
                sines: vec![Sine {
                    amplitude_norm: 0.02,
                    omega_rad_s: 5.0,
                    phase_rad: 0.0,
                }],
                start_s: 0.0,
                stop_s: None,
            },
            ..LoopBreak::default()
        },
        ..FlightOptions::default()
    };
    let mut sc = ScenarioKind::Small.scenario();
    sc.reference = imcpitch::flight::Reference::Hold;
    let tr = fly_with(&mut plant, &mut autopilot(Scheme::ImcI), &sc, &opts).unwrap();
    assert!(tr.completed(), "{:?}", tr.failure);
    for i in 0..tr.len() {
        let d = 0.02 * (5.0 * tr.t_s[i]).sin();
        assert!((tr.elevon_plant_norm[i] - tr.elevon_cmd_norm[i] - d).abs() < 1e-12);
    }
    // The loop answers the injection: the command is not zero.
    assert!(tr.max_abs_command_norm() > 1e-3);
}

// ------------------------------------------------------------- issue 10 ---

/// The paper's scenario with the input-equivalent reading of eta and rho.
fn paper_input() -> Scenario {
    Scenario {
        disturbance: imcpitch::flight::DisturbanceReading::Input,
        ..ScenarioKind::Paper.scenario()
    }
}

#[test]
// Regression test from issue 10.
fn input_disturbances_are_the_paper_ones_on_q_d_open_loop() {
    // On Q_d without a controller the input equivalents do what the paper's
    // output disturbances do to the output, in steady state: eta / Q_d(0)
    // gives the pitch rate eta, and rho's pulse of area rho / Q_d(0) turns
    // the pitch angle by exactly rho (final-value theorem).
    use imcpitch::flight::{InputDisturbance, Measurement, StepDisturbance};
    let qd = identified_qd().unwrap();
    let g0 = qd.dc_gain();
    let dt = 1e-3;
    let steady = |sc: &Scenario| -> Measurement {
        let d = InputDisturbance::new(sc, g0).unwrap();
        let mut p = LinearPlant::new(&qd, 0.0632, dt).unwrap();
        p.reset(&Default::default()).unwrap();
        for k in 0..8000 {
            p.step(d.value(k as f64 * dt)).unwrap();
        }
        p.measure()
    };
    let only_eta = Scenario {
        rho: None,
        ..paper_input()
    };
    let m = steady(&only_eta);
    assert!((m.q_rad_s + 0.05).abs() < 1e-6, "q {}", m.q_rad_s);
    let only_rho = Scenario {
        eta: None,
        ..paper_input()
    };
    let m = steady(&only_rho);
    let rho = -0.2 * FRAC_PI_6;
    assert!(
        (m.theta_rad - rho).abs() < 1e-6,
        "theta {} vs {rho}",
        m.theta_rad
    );
    assert!(m.q_rad_s.abs() < 1e-6);
    // The pulse is RHO_PULSE_S long, at the scenario's onset.
    let d = InputDisturbance::new(&only_rho, g0).unwrap();
    let StepDisturbance { t_s, amplitude } = only_rho.rho.unwrap();
    assert_eq!(d.value(t_s - 1e-9), 0.0);
    let a = amplitude / (g0 * imcpitch::flight::RHO_PULSE_S);
    assert!((d.value(t_s) - a).abs() < 1e-15);
    assert_eq!(d.value(t_s + imcpitch::flight::RHO_PULSE_S), 0.0);
}

#[test]
// Regression test from issue 10.
fn input_reading_the_aircraft_itself_rejects_the_disturbances() {
    // Issue 10: under the sensor reading the real aircraft pitches up at
    // 0.05 rad/s for good while the regulated output looks rejected. Under
    // the input reading the airframe feels the moments and IMC-i brings the
    // aircraft's own pitch angle back to the reference.
    let mut plant = held_plant();
    let sensor = ScenarioKind::Paper.scenario();
    let tr_s = flown(&mut plant, Scheme::ImcI, &sensor);
    let tr_i = flown(&mut plant, Scheme::ImcI, &paper_input());
    assert_eq!(
        tr_i.disturbance,
        imcpitch::flight::DisturbanceReading::Input
    );
    let last = |v: &[f64]| *v.last().unwrap();
    // Sensor reading: the aircraft ends about int eta + rho = 0.43 rad above
    // the reference (the loop holds theta + int eta + rho on it).
    let off_s = last(&tr_s.theta_rad) - FRAC_PI_6;
    assert!(off_s > 0.3, "sensor reading: aircraft offset {off_s}");
    // Input reading: the aircraft itself is back inside the 2 % band, and
    // what the loop regulates is the aircraft's pitch angle.
    let off_i = last(&tr_i.theta_rad) - FRAC_PI_6;
    assert!(
        off_i.abs() < 0.02 * FRAC_PI_6,
        "input reading: offset {off_i}"
    );
    assert_eq!(tr_i.theta_out_rad, tr_i.theta_rad);
    let m = flight_metrics(&tr_i, &paper_input());
    assert!(m.table2.unwrap().rejects_disturbances, "{m:?}");
    // The plant input carries eta / Q_d(0) after 3.5 s (and no pulse at 6 s).
    let g0 = identified_qd().unwrap().dc_gain();
    let k = tr_i.t_s.iter().position(|&t| t >= 6.0).unwrap();
    let d = tr_i.elevon_plant_norm[k] - tr_i.elevon_cmd_norm[k];
    assert!((d + 0.05 / g0).abs() < 1e-12, "{d}");
}

/// A plant that hides its command-path lag from the flight loop: the
/// autopilot then limits its command only, as before issue 10.
struct LagHidden(JsbsimPlant);

impl Plant for LagHidden {
    fn name(&self) -> &str {
        self.0.name()
    }
    fn dt_s(&self) -> f64 {
        self.0.dt_s()
    }
    fn reset(
        &mut self,
        a: &imcpitch::flight::Atmosphere,
    ) -> Result<imcpitch::flight::PlantTrim, imcpitch::flight::FlightError> {
        self.0.reset(a)
    }
    fn step(&mut self, u: f64) -> Result<(), imcpitch::flight::FlightError> {
        self.0.step(u)
    }
    fn measure(&self) -> imcpitch::flight::Measurement {
        self.0.measure()
    }
    fn envelope(&self) -> imcpitch::flight::EnvelopeLimits {
        self.0.envelope()
    }
}

#[test]
// Regression test from issue 10.
fn surface_limit_behind_the_physical_lag() {
    // Issue 10: on the physical hypothesis the all-pass sits between the
    // autopilot's limit and the surface; a reversal swings its output up to
    // 3 times the input's, so a limit on the command let the surface go
    // beyond it unseen (and the aircraft's FCS clip it at +-1 without the
    // anti-windup knowing). On this wing the schemes stall before the
    // elevon reaches +-1, so the test flies an autopilot whose elevon
    // travel is limited to +-0.35 (absolute): IMC-s on a 0.3 rad doublet
    // (commands up to 0.66 unlimited) reverses against that limit.
    use imcpitch::autopilot::ActuatorConfig;
    use imcpitch::flight::Reference;
    use imcpitch::lti::DiscreteBlock;
    const LIMIT: f64 = 0.35;
    let cfg = JsbsimConfig {
        hypothesis: PlantHypothesis::Physical,
        throttle: ThrottleMode::airspeed_hold(),
        ..JsbsimConfig::default()
    };
    let sc = Scenario {
        reference: Reference::Doublet {
            amplitude_rad: 0.3,
            t_s: 0.5,
            half_period_s: 1.0,
        },
        ..ScenarioKind::Doublet.scenario()
    };
    let limited_autopilot = || {
        let d = design_scheme(
            Scheme::ImcS,
            &identified_qd().unwrap(),
            &DesignParameters::default(),
        )
        .unwrap();
        let ap = AutopilotConfig {
            actuator: ActuatorConfig {
                limit_norm: LIMIT,
                ..ActuatorConfig::default()
            },
            ..AutopilotConfig::default()
        };
        Autopilot::new(&d, &ap).unwrap()
    };
    // The surface's largest excursion and the largest difference between
    // the surface and the applied commands sent through the command path
    // (delay + lag, simulated here independently of the plant).
    let lag = imcpitch::aircraft::command_path_lag(PlantHypothesis::Physical)
        .unwrap()
        .unwrap()
        .with_delay(cfg.delay_s)
        .unwrap();
    let check = |tr: &Trace| -> (f64, f64) {
        let trim = tr.trim.unwrap().elevon_norm;
        let ratio = (tr.ts_s / tr.dt_s).round() as usize;
        let mut path = DiscreteBlock::new(&lag, tr.dt_s).unwrap();
        let (mut peak, mut worst): (f64, f64) = (0.0, 0.0);
        for k in 0..tr.len() {
            // deflection[k] is measured after k ticks of held commands.
            let predicted = path.output(tr.elevon_cmd_norm[k]);
            worst = worst.max((tr.elevon_deflection_norm[k] - predicted).abs());
            peak = peak.max((trim + tr.elevon_deflection_norm[k]).abs());
            for _ in 0..ratio {
                path.step(tr.elevon_cmd_norm[k]);
            }
        }
        (peak, worst)
    };
    let mut plant = JsbsimPlant::new(&cfg).unwrap();
    let tr = fly(&mut plant, &mut limited_autopilot(), &sc).unwrap();
    assert!(tr.completed(), "{:?}", tr.failure);
    assert!(
        tr.saturation_time_s() > 0.0,
        "the doublet must reach the limit"
    );
    let (peak, worst) = check(&tr);
    println!(
        "surface limit behind the lag: peak |surface| {peak}, path mismatch {worst}, limited {} s",
        tr.saturation_time_s()
    );
    // The plant's delay line averages the fractional sample where the block
    // here shifts it exactly: a few 1e-3 at the reversals.
    assert!(
        worst < 0.01,
        "surface vs the applied commands through the path: {worst}"
    );
    assert!(
        peak < LIMIT + 0.01,
        "the surface went to {peak}, beyond the {LIMIT} limit"
    );
    assert!(
        peak > LIMIT - 0.01,
        "the surface must reach the limit: {peak}"
    );
    assert_eq!(tr.surface_overrun_norm, 0.0);
    // The same flight with the lag hidden from the limiter (the code before
    // issue 10): the surface overshoots the limit the autopilot believes in.
    let mut hidden = LagHidden(JsbsimPlant::new(&cfg).unwrap());
    let tr_old = fly(&mut hidden, &mut limited_autopilot(), &sc).unwrap();
    let (peak_old, _) = check(&tr_old);
    println!("command-only limit: peak |surface| {peak_old}");
    assert!(peak_old > LIMIT + 0.05, "{peak_old}");
}
