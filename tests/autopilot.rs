//! The discrete autopilot without JSBSim: on the linear plant it reproduces
//! the design's continuous-time Table 2 response, it tracks with unit DC
//! gain, its limits and anti-windup behave, and noisy flights are
//! reproducible from their seed.

use imcpitch::autopilot::{
    ActuatorConfig, Autopilot, AutopilotConfig, Discretisation, InnerLoopForm, SensorConfig,
};
use imcpitch::design::models::identified_qd;
use imcpitch::design::tables::Table2Metrics;
use imcpitch::design::{design_scheme, DesignParameters, Scheme, SchemeDesign};
use imcpitch::flight::{
    flight_metrics, fly, fly_reference, fly_with, EnvelopeLimits, FailureReason, FlightError,
    FlightOptions, LinearPlant, LoopBreak, ReferenceOptions, Scenario, ScenarioKind, Trace,
};

fn design(s: Scheme) -> SchemeDesign {
    design_scheme(s, &identified_qd().unwrap(), &DesignParameters::default()).unwrap()
}

/// Table 2's metrics of the design's reference flight of `d` on the
/// identified model through `sc`.
fn reference_table2(d: &SchemeDesign, sc: &Scenario) -> Table2Metrics {
    let trace = fly_reference(
        d,
        &identified_qd().unwrap(),
        sc,
        &ReferenceOptions::default(),
    )
    .unwrap();
    flight_metrics(&trace, sc).table2.unwrap()
}

fn linear_plant() -> LinearPlant {
    LinearPlant::new(&identified_qd().unwrap(), 0.0632, 0.001).unwrap()
}

fn fly_linear(
    s: Scheme,
    cfg: &AutopilotConfig,
    scenario: &Scenario,
    opts: &FlightOptions,
) -> Trace {
    let mut ap = Autopilot::new(&design(s), cfg).unwrap();
    fly_with(&mut linear_plant(), &mut ap, scenario, opts).unwrap()
}

/// No saturation detector: for flights that saturate on purpose.
fn no_saturation_detector() -> FlightOptions {
    FlightOptions {
        envelope: Some(EnvelopeLimits {
            saturation_fraction_max: 2.0,
            ..EnvelopeLimits::default()
        }),
        ..FlightOptions::default()
    }
}

#[test]
fn autopilot_on_linear_plant_reproduces_the_design_table2() {
    // Reference: the design's reference flight of Table 2 (every block by
    // its ZOH equivalent at 1 kHz, Q_d with its exact delay, same
    // disturbances). The autopilot samples at 200 Hz with Tustin blocks.
    let sc = ScenarioKind::Paper.scenario();
    for s in Scheme::ALL {
        let d = design(s);
        let want = reference_table2(&d, &sc);
        let tr = fly_linear(
            s,
            &AutopilotConfig::default(),
            &sc,
            &FlightOptions::default(),
        );
        assert!(tr.completed(), "{s}: {:?}", tr.failure);
        let got = flight_metrics(&tr, &sc).table2.unwrap();
        // Settling time: the 200 Hz hold adds about T/2 = 2.5 ms of lag, a
        // fraction of a degree at the outer crossovers; measured 16 ms for
        // IMC-s, converging to < 3 ms at 1 kHz. PFCD differs by 66 ms at any
        // autopilot rate: its response creeps into the 2 % band through the
        // 0.0032 rad/s zero of K_fcq, so a 0.3 % level difference (its
        // derivative compensator C_qpf, 10 ms pole, sees the design's 1 kHz
        // staircase, not a smooth input) moves the band crossing that much.
        let ts_tol = if s == Scheme::Pfcd { 0.1 } else { 0.03 };
        assert!(
            (got.ts_s - want.ts_s).abs() < ts_tol,
            "{s}: Ts {} vs design {}",
            got.ts_s,
            want.ts_s
        );
        // Peaks within 2 mrad (measured 1.4 mrad for IMC-s, 1.5 for PFCD)
        // and T_zc within 2 ms (measured < 1 ms).
        assert!(
            (got.peak_rad - want.peak_rad).abs() < 2e-3,
            "{s}: peak {got:?} vs {want:?}"
        );
        assert!(
            (got.undershoot_rad - want.undershoot_rad).abs() < 1e-3,
            "{s}: {got:?} vs {want:?}"
        );
        assert!(
            (got.tzc_s - want.tzc_s).abs() < 2e-3,
            "{s}: {got:?} vs {want:?}"
        );
        assert_eq!(got.rejects_disturbances, want.rejects_disturbances, "{s}");
    }
}

#[test]
fn faster_autopilot_converges_to_the_continuous_design() {
    // IMC-s has the largest sampling effect of the IMC schemes: its Ts error
    // must shrink as the rate grows (sampling lag T/2).
    let sc = ScenarioKind::PaperStep.scenario();
    let d = design(Scheme::ImcS);
    let want = reference_table2(&d, &sc);
    let err = |hz: f64| {
        let cfg = AutopilotConfig {
            rate_hz: hz,
            ..AutopilotConfig::default()
        };
        let tr = fly_linear(Scheme::ImcS, &cfg, &sc, &FlightOptions::default());
        (flight_metrics(&tr, &sc).table2.unwrap().ts_s - want.ts_s).abs()
    };
    let (e100, e200, e1000) = (err(100.0), err(200.0), err(1000.0));
    assert!(e1000 < e200 && e200 < e100, "{e100} {e200} {e1000}");
    assert!(e1000 < 5e-3, "{e1000}");
}

#[test]
fn tracking_has_unit_dc_gain() {
    // The outer loops are type 1 (integrating plant theta = int q) with
    // integral action in the inner loop: zero steady-state error. 15 s is
    // more than 4 settling times of the slowest IMC scheme (LS-i, 3.2 s).
    let mut sc = ScenarioKind::Small.scenario();
    sc.duration_s = 15.0;
    for s in [Scheme::ImcS, Scheme::ImcI, Scheme::LsI] {
        let tr = fly_linear(
            s,
            &AutopilotConfig::default(),
            &sc,
            &FlightOptions::default(),
        );
        let e = 0.05 - tr.theta_out_rad.last().unwrap();
        // 1e-6 of the step: the remaining error decays exponentially.
        assert!(e.abs() < 5e-8, "{s}: steady-state error {e}");
    }
    // PFCD: the paper's "~0" (its K_fcq zero at 0.0032 rad/s makes the last
    // part of the approach take minutes); within 0.5 % of the step.
    let tr = fly_linear(
        Scheme::Pfcd,
        &AutopilotConfig::default(),
        &sc,
        &FlightOptions::default(),
    );
    assert!((0.05 - tr.theta_out_rad.last().unwrap()).abs() < 2.5e-4);
}

#[test]
fn limits_are_centred_on_trim() {
    let mut ap = Autopilot::new(&design(Scheme::ImcI), &AutopilotConfig::default()).unwrap();
    // Trim elevon 0.6: the perturbation command is limited to [-1.6, 0.4].
    ap.reset(0.6);
    let mut hi: f64 = f64::NEG_INFINITY;
    for _ in 0..400 {
        let out = ap.step(1.0, 0.0, 0.0);
        hi = hi.max(out.command_norm);
        assert!(out.command_norm <= 0.4 + 1e-15);
    }
    assert_eq!(hi, 0.4);
    ap.reset(0.6);
    let mut lo: f64 = f64::INFINITY;
    for _ in 0..400 {
        let out = ap.step(-1.0, 0.0, 0.0);
        lo = lo.min(out.command_norm);
        assert!(out.command_norm >= -1.6 - 1e-15);
    }
    assert_eq!(lo, -1.6);
}

#[test]
fn rate_limit_is_respected() {
    let cfg = AutopilotConfig {
        actuator: ActuatorConfig {
            limit_norm: 1.0,
            rate_limit_norm_per_s: Some(2.0),
        },
        ..AutopilotConfig::default()
    };
    let sc = ScenarioKind::PaperStep.scenario();
    let tr = fly_linear(Scheme::ImcS, &cfg, &sc, &no_saturation_detector());
    let max_step = 2.0 * 0.005 + 1e-12;
    for w in tr.elevon_cmd_norm.windows(2) {
        assert!((w[1] - w[0]).abs() <= max_step, "{w:?}");
    }
    assert!(
        tr.saturated.iter().any(|&s| s),
        "the rate limit should bind"
    );
}

#[test]
fn anti_windup_keeps_a_saturated_step_well_behaved() {
    // Elevon limited to 0.2: the paper's step saturates for about 1.3 s.
    let sc = {
        let mut s = ScenarioKind::PaperStep.scenario();
        s.duration_s = 15.0;
        s
    };
    let cfg = |form| AutopilotConfig {
        inner_loop: form,
        actuator: ActuatorConfig {
            limit_norm: 0.2,
            rate_limit_norm_per_s: None,
        },
        ..AutopilotConfig::default()
    };
    let metrics = |s, form| {
        let tr = fly_linear(s, &cfg(form), &sc, &no_saturation_detector());
        assert!(tr.completed());
        let m = flight_metrics(&tr, &sc);
        assert!(m.saturation_time_s > 0.5, "{s} should saturate: {m:?}");
        m.table2.unwrap()
    };
    // IMC-s is a PI on an integrating plant: without anti-windup the
    // integrator winds up (measured: overshoot 20 %, Ts 6.3 s); conditional
    // integration keeps the overshoot at 2.3 % and Ts at 3.3 s.
    let aw = metrics(Scheme::ImcS, InnerLoopForm::Auto);
    let none = metrics(Scheme::ImcS, InnerLoopForm::NoAntiWindup);
    let r = std::f64::consts::FRAC_PI_6;
    assert!(
        aw.peak_rad < r * 1.05 && none.peak_rad > r * 1.15,
        "{aw:?} {none:?}"
    );
    assert!(aw.ts_s < 0.6 * none.ts_s, "{aw:?} {none:?}");
    // IMC-i in IMC form: bounded overshoot (measured 15 %) and it settles.
    let imc = metrics(Scheme::ImcI, InnerLoopForm::Auto);
    assert!(imc.peak_rad < r * 1.2 && imc.ts_s < 5.0, "{imc:?}");
}

#[test]
fn noisy_flights_are_reproducible_from_the_seed() {
    let sensors = SensorConfig {
        q_noise_std_rad_s: 0.02,
        theta_noise_std_rad: 0.005,
        q_bias_rad_s: 0.001,
        ..SensorConfig::default()
    };
    let cfg = |seed| AutopilotConfig {
        sensors,
        seed,
        ..AutopilotConfig::default()
    };
    let sc = ScenarioKind::Small.scenario();
    let a = fly_linear(Scheme::ImcI, &cfg(7), &sc, &FlightOptions::default());
    let b = fly_linear(Scheme::ImcI, &cfg(7), &sc, &FlightOptions::default());
    let c = fly_linear(Scheme::ImcI, &cfg(8), &sc, &FlightOptions::default());
    assert_eq!(a.elevon_cmd_norm, b.elevon_cmd_norm);
    assert_eq!(a.q_meas_rad_s, b.q_meas_rad_s);
    assert_ne!(a.elevon_cmd_norm, c.elevon_cmd_norm);
    // Reusing one autopilot: reset re-seeds, so a second flight repeats.
    let mut ap = Autopilot::new(&design(Scheme::ImcI), &cfg(7)).unwrap();
    let mut plant = linear_plant();
    let first = fly(&mut plant, &mut ap, &sc).unwrap();
    let second = fly(&mut plant, &mut ap, &sc).unwrap();
    assert_eq!(first.elevon_cmd_norm, second.elevon_cmd_norm);
    assert_eq!(first.elevon_cmd_norm, a.elevon_cmd_norm);
    // Sensors off: the seed changes nothing.
    let off = |seed| {
        fly_linear(
            Scheme::ImcI,
            &AutopilotConfig {
                seed,
                ..AutopilotConfig::default()
            },
            &sc,
            &FlightOptions::default(),
        )
    };
    assert_eq!(off(1).elevon_cmd_norm, off(2).elevon_cmd_norm);
}

#[test]
fn configuration_errors_name_the_field() {
    let d = design(Scheme::ImcI);
    let bad = |cfg: AutopilotConfig, field: &str| {
        let e = Autopilot::new(&d, &cfg).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    };
    bad(
        AutopilotConfig {
            rate_hz: 5.0,
            ..AutopilotConfig::default()
        },
        "rate_hz",
    );
    bad(
        AutopilotConfig {
            discretisation: Discretisation::Tustin {
                prewarp_rad_s: Some(1000.0),
            },
            ..AutopilotConfig::default()
        },
        "prewarp_rad_s",
    );
    bad(
        AutopilotConfig {
            sensors: SensorConfig {
                q_noise_std_rad_s: -1.0,
                ..SensorConfig::default()
            },
            ..AutopilotConfig::default()
        },
        "q_noise_std_rad_s",
    );
    bad(
        AutopilotConfig {
            actuator: ActuatorConfig {
                limit_norm: 0.0,
                rate_limit_norm_per_s: None,
            },
            ..AutopilotConfig::default()
        },
        "limit_norm",
    );
    // Pre-warping at 40 rad/s (the top of the paper's band) is accepted.
    Autopilot::new(
        &d,
        &AutopilotConfig {
            discretisation: Discretisation::Tustin {
                prewarp_rad_s: Some(40.0),
            },
            ..AutopilotConfig::default()
        },
    )
    .unwrap();
}

#[test]
fn autopilot_period_must_be_a_multiple_of_the_plant_step() {
    let cfg = AutopilotConfig {
        rate_hz: 300.0,
        ..AutopilotConfig::default()
    };
    let mut ap = Autopilot::new(&design(Scheme::ImcI), &cfg).unwrap();
    let e = fly(
        &mut linear_plant(),
        &mut ap,
        &ScenarioKind::Small.scenario(),
    )
    .unwrap_err();
    assert!(matches!(e, FlightError::Rates { .. }), "{e}");
}

#[test]
fn large_extra_delay_on_the_linear_plant_is_a_failed_flight() {
    // 0.5 s of extra delay at the plant input: the IMC-i loop (linear delay
    // margin well below that) diverges into a pitch runaway within seconds.
    let opts = FlightOptions {
        loop_break: LoopBreak {
            extra_delay_s: 0.5,
            ..LoopBreak::default()
        },
        ..FlightOptions::default()
    };
    let sc = ScenarioKind::PaperStep.scenario();
    let tr = fly_linear(Scheme::ImcI, &AutopilotConfig::default(), &sc, &opts);
    let f = tr.failure.clone().expect("the flight must fail");
    assert!(
        matches!(f.reason, FailureReason::ThetaRunaway { .. }),
        "{f}"
    );
    assert!(f.t_s < sc.duration_s);
    assert_eq!(tr.len(), (f.t_s / tr.ts_s).round() as usize + 1);
}
