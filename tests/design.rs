//! Integration tests of `design`: IMC properties, the runtime law, bad input.

use imcpitch::autopilot::InnerLoopForm;
use imcpitch::design::imc::{factorize, imc_controller, imc_filter, simc_pi_integrating, two_dof};
use imcpitch::design::models::{identified_qd, model_version, outer_model_delayed, ModelVersion};
use imcpitch::design::reduce::{balanced_reduction, ReductionMethod};
use imcpitch::design::schemes::{design_all, design_scheme, DesignParameters, Scheme};
use imcpitch::design::structure::{
    inner_feedforward_sensitivity, loop_at_plant_input, outer_loop, InnerForm, LawOptions,
    SchemeLaw,
};
use imcpitch::design::tables::{table2_metrics, Table2Window};
use imcpitch::design::{DesignError, SchemeDesign};
use imcpitch::flight::{
    fly_reference, table2_window, ReferenceOptions, Scenario, ScenarioKind, Trace,
};
use imcpitch::lti::{C2dMethod, FreqResponse, TransferFunction};
use num_complex::Complex64;

/// The design's reference flight of `d` on `plant` through scenario `sc`.
fn reference(
    d: &SchemeDesign,
    plant: &TransferFunction,
    sc: &Scenario,
    o: ReferenceOptions,
) -> Trace {
    fly_reference(d, plant, sc, &o).unwrap()
}

fn qds2() -> TransferFunction {
    model_version(&identified_qd().unwrap(), ModelVersion::Qds2).unwrap()
}

#[test]
fn factorisation_recombines_and_normalises() {
    let qd = identified_qd().unwrap();
    let f = factorize(&qd).unwrap();
    // G+(0) = 1 and G+ G- = G at any frequency (relative 1e-12: rounding only).
    assert!((f.plus.dc_gain() - 1.0).abs() < 1e-14);
    for w in [0.1, 3.0, 40.0, 300.0] {
        let g = qd.freq_response(w);
        let p = f.plus.freq_response(w) * f.minus.freq_response(w);
        assert!((g - p).norm() <= 1e-12 * g.norm(), "w = {w}");
    }
    // G- is minimum phase: no zero in the closed RHP.
    assert!(f.minus.zeros().unwrap().iter().all(|z| z.re < 0.0));
}

#[test]
fn imc_loop_is_the_model_reference() {
    // On the design model with its Taylor G+, the IMC loop is T = G+ F exactly
    // (Morari & Zafiriou): checks eq. (13) and the cancellations.
    let g = qds2();
    let d = imc_controller(&g, 0.22, None).unwrap();
    let gp = d.factorization.plus_rational().unwrap();
    for w in [1e-4, 0.5, 4.0, 30.0, 200.0] {
        let l = g.freq_response(w) * d.controller.freq_response(w);
        let t = l / (1.0 + l);
        let want = gp.freq_response(w) * d.filter.freq_response(w);
        assert!((t - want).norm() < 1e-10, "w = {w}: {t} vs {want}");
    }
    // Unit DC gain and integral action.
    let l = |w: f64| g.freq_response(w) * d.controller.freq_response(w);
    let t0 = l(1e-7) / (1.0 + l(1e-7));
    assert!((t0 - Complex64::new(1.0, 0.0)).norm() < 1e-6);
    assert_eq!(d.controller.den().zero_root_multiplicity(), 1);
}

#[test]
fn integrating_plant_controller_has_no_spurious_integrator() {
    // On (1 - 0.22 s)/(s (1 + 0.22 s)^2) the plant integrator must cancel
    // exactly: K'_Theta is biproper with a finite DC gain (1/0.88).
    let g =
        TransferFunction::from_ascending(&[1.0, -0.22], &[0.0, 1.0, 0.44, 0.0484], 0.0).unwrap();
    let d = imc_controller(&g, 0.22, None).unwrap();
    assert_eq!(d.order, 3);
    assert_eq!(d.controller.num().zero_root_multiplicity(), 0);
    assert_eq!(d.controller.den().zero_root_multiplicity(), 0);
    assert!((d.controller.dc_gain() - 1.0 / 0.88).abs() < 1e-12);
}

#[test]
fn two_dof_feedforward_sensitivity_vanishes_on_the_model() {
    let g = qds2();
    let f = factorize(&g).unwrap();
    let td = two_dof(&f, &imc_filter(0.22, 2).unwrap()).unwrap();
    let gp = f.plus_rational().unwrap();
    for w in [0.1, 2.0, 20.0] {
        // K_pf - G_model K_ff = (G+ - G+) F = 0 with the rational G+.
        let r = td.prefilter.freq_response(w)
            - gp.freq_response(w) * f.minus.freq_response(w) * td.feedforward.freq_response(w);
        assert!(r.norm() < 1e-12);
    }
    // On the real plant (exact delay) it is not zero: the delay vs its Taylor.
    let qd = identified_qd().unwrap();
    let d = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    let s = inner_feedforward_sensitivity(&d.blocks, &qd);
    assert!(s(5.0).norm() > 1e-3);
}

#[test]
fn balanced_reduction_of_k_theta() {
    let k = TransferFunction::from_ascending(&[1.0, 0.44, 0.0484], &[0.88, 0.1452, 0.010648], 0.0)
        .unwrap();
    let r = balanced_reduction(&k, 1, ReductionMethod::MatchDc).unwrap();
    assert!((r.tf.dc_gain() - k.dc_gain()).abs() < 1e-12);
    assert!(r.hankel_sv[0] >= r.hankel_sv[1] && r.hankel_sv[1] > 0.0);
    // Bad input: improper, unstable, delayed, bad order.
    let improper = TransferFunction::from_ascending(&[1.0, 1.0, 1.0], &[1.0, 1.0], 0.0).unwrap();
    assert!(matches!(
        balanced_reduction(&improper, 1, ReductionMethod::MatchDc),
        Err(DesignError::NotProper { .. })
    ));
    let unstable = TransferFunction::from_ascending(&[1.0], &[-1.0, 0.1, 1.0], 0.0).unwrap();
    assert!(balanced_reduction(&unstable, 1, ReductionMethod::Truncate).is_err());
    assert!(balanced_reduction(&k, 2, ReductionMethod::Truncate).is_err());
}

#[test]
fn bad_input_is_an_error_that_names_it() {
    // Non-proper controller: filter order 1 on Q_ds2 (relative degree 2).
    let e = imc_controller(&qds2(), 0.22, Some(1)).unwrap_err();
    assert!(matches!(e, DesignError::NotProper { .. }), "{e}");
    assert!(e.to_string().contains("filter order 1"), "{e}");
    // Unstable plant, double integrator: IMC would not be internally stable.
    let unstable = TransferFunction::from_descending(&[1.0], &[1.0, -2.0], 0.05).unwrap();
    let e = imc_controller(&unstable, 0.2, None).unwrap_err();
    assert!(matches!(e, DesignError::BadModel { .. }), "{e}");
    assert!(e.to_string().contains("pole at 2"), "{e}");
    let double = TransferFunction::from_descending(&[1.0], &[1.0, 0.0, 0.0], 0.05).unwrap();
    let e = imc_controller(&double, 0.2, None).unwrap_err();
    assert!(e.to_string().contains("2 poles at s = 0"), "{e}");
    // Negative delay / time constant.
    let e = outer_model_delayed(-0.1, 0.22).unwrap_err();
    assert!(e.to_string().contains("delay_s = -0.1"), "{e}");
    assert!(imc_filter(0.0, 2)
        .unwrap_err()
        .to_string()
        .contains("tau_f_s"));
    assert!(imc_filter(f64::NAN, 2).is_err());
    assert!(simc_pi_integrating(1.6, -0.1, 0.27)
        .unwrap_err()
        .to_string()
        .contains("theta_s"));
    assert!(TransferFunction::from_descending(&[1.0], &[1.0, 1.0], -0.05).is_err());
    // Unknown scheme: names the value and the valid ids.
    let e = "IMC-x".parse::<Scheme>().unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("IMC-x") && m.contains("imc-s, imc-i, ls-i, pfcd"),
        "{m}"
    );
    assert_eq!("imc_i".parse::<Scheme>().unwrap(), Scheme::ImcI);
    assert_eq!(" ls-I ".parse::<Scheme>().unwrap(), Scheme::LsI);
    // The IMC form needs a Q and an internal model: PFCD has none.
    let qd = identified_qd().unwrap();
    let d = design_scheme(Scheme::Pfcd, &qd, &DesignParameters::default()).unwrap();
    let opt = LawOptions {
        inner_form: InnerForm::Imc,
        ..Default::default()
    };
    assert!(SchemeLaw::discretize(&d, 1e-3, C2dMethod::Zoh, opt).is_err());
    // A bad step, an improper plant and bad metric input.
    let ims = design_scheme(Scheme::ImcS, &qd, &DesignParameters::default()).unwrap();
    let sc = ScenarioKind::PaperStep.scenario();
    for dt_s in [0.0, -1e-3, f64::NAN] {
        let o = ReferenceOptions {
            dt_s,
            ..ReferenceOptions::default()
        };
        assert!(fly_reference(&ims, &qd, &sc, &o).is_err(), "dt_s {dt_s}");
    }
    let biproper = TransferFunction::from_descending(&[1.0, 2.0], &[1.0, 3.0], 0.0).unwrap();
    assert!(fly_reference(&ims, &biproper, &sc, &ReferenceOptions::default()).is_err());
    let w = Table2Window {
        reference_rad: 0.5,
        tracking_end_s: 1.0,
        disturbance_onsets_s: vec![],
        band: 0.02,
    };
    assert!(table2_metrics(&[0.0, 1.0], &[0.0], &w).is_err());
}

#[test]
fn imc_form_equals_classic_form_without_limits() {
    // Linear and unsaturated, Q + internal model == K_f = Q/(1 - G~ Q) in
    // continuous time. Each block is discretised on its own, so the two
    // discrete loops differ by O(dt): small at 1 kHz and shrinking ~ dt.
    let qd = identified_qd().unwrap();
    for s in [Scheme::ImcI, Scheme::LsI] {
        let d = design_scheme(s, &qd, &DesignParameters::default()).unwrap();
        let sc = ScenarioKind::Paper.scenario();
        let diff = |dt_s: f64| {
            let form = |inner_loop| ReferenceOptions {
                dt_s,
                inner_loop,
                limit_norm: None,
            };
            let a = reference(&d, &qd, &sc, form(InnerLoopForm::Classic));
            let b = reference(&d, &qd, &sc, form(InnerLoopForm::Auto));
            a.theta_out_rad
                .iter()
                .zip(&b.theta_out_rad)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        let (d1, d4) = (diff(1e-3), diff(2.5e-4));
        assert!(d1 < 1e-4, "{s}: {d1}");
        assert!(d4 < d1 / 3.0, "{s}: not O(dt): {d1} -> {d4}");
    }
}

#[test]
fn anti_windup_limits_the_overshoot_under_saturation() {
    // Elevon limited to +-0.08 (the unsaturated IMC-i command peaks at 0.27):
    // without anti-windup the integrators wind up and theta overshoots more.
    let qd = identified_qd().unwrap();
    let sc = ScenarioKind::PaperStep.scenario();
    let d = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    let peak = |inner_loop| {
        let o = ReferenceOptions {
            inner_loop,
            limit_norm: Some(0.08),
            ..ReferenceOptions::default()
        };
        let t = reference(&d, &qd, &sc, o);
        assert!(t.elevon_cmd_norm.iter().all(|u| u.abs() <= 0.08));
        assert!(t.saturation_time_s() > 0.1, "the limit must act");
        t.theta_out_rad.iter().copied().fold(f64::MIN, f64::max)
    };
    let none = peak(InnerLoopForm::NoAntiWindup);
    let cond = peak(InnerLoopForm::Classic);
    let imc = peak(InnerLoopForm::Auto);
    assert!(cond < none, "conditional {cond} vs none {none}");
    assert!(imc < none, "IMC form {imc} vs none {none}");
}

#[test]
fn tustin_law_tracks_the_zoh_one() {
    // Tustin at 1 kHz vs the ZOH blocks (each exact for its held input, the
    // reference flight's law): the same law to within 0.2 % of the command.
    let qd = identified_qd().unwrap();
    for d in design_all(&qd).unwrap() {
        let mut a = SchemeLaw::discretize(&d, 1e-3, C2dMethod::Zoh, LawOptions::default()).unwrap();
        let mut b = SchemeLaw::discretize(
            &d,
            1e-3,
            C2dMethod::Tustin {
                prewarp_rad_s: None,
            },
            LawOptions::default(),
        )
        .unwrap();
        let mut id = |u: f64| u;
        for k in 0..2000 {
            let th = 0.3 * (k as f64 * 1e-3).sin();
            let ua = a.step(0.5, th, 0.1, &mut id);
            let ub = b.step(0.5, th, 0.1, &mut id);
            assert!(
                (ua - ub).abs() < 2e-3 * (1.0 + ua.abs()),
                "{}: {ua} vs {ub}",
                d.scheme
            );
        }
        a.reset();
        assert_eq!(a.signals().command, 0.0);
    }
}

#[test]
fn loop_at_plant_input_matches_outer_loop_for_single_loop() {
    // IMC-s has one loop: broken at the elevon or at theta it is the same.
    let qd = identified_qd().unwrap();
    let d = design_scheme(Scheme::ImcS, &qd, &DesignParameters::default()).unwrap();
    let a = loop_at_plant_input(&d, &qd);
    let b = outer_loop(&d.blocks, &qd);
    for w in [0.3, 3.0, 30.0] {
        assert!((a(w) - b(w)).norm() < 1e-12 * a(w).norm());
    }
}

#[test]
fn simulation_matches_the_closed_loop_transfer_function() {
    // IMC-s and IMC-i on a delay-free plant (Q_ds2): the sample-by-sample law
    // must give the step response of the closed loop built by the toolbox,
    // Theta/R = (K_Theta K_pf + K_ff) G_o/(1 + K_Theta G_o). The law's blocks
    // see a held input, so the error is O(dt): < 2 mrad at 1 kHz and it
    // shrinks at least 3x at 4 kHz.
    use imcpitch::lti::step_response;
    let qd = identified_qd().unwrap();
    let plant = qds2();
    let integ = TransferFunction::integrator();
    for s in [Scheme::ImcS, Scheme::ImcI] {
        let d = design_scheme(s, &qd, &DesignParameters::default()).unwrap();
        let b = &d.blocks;
        let one = TransferFunction::gain(1.0).unwrap();
        // Inner closed loop q/v and the outer plant G_o = (1/s) q/v.
        let go = match (&b.inner_feedback, &b.inner_prefilter, &b.inner_feedforward) {
            (Some(kf), Some(kpf), Some(kff)) => {
                let cr = kf.series(kpf).parallel(kff).unwrap();
                plant.feedback(kf).unwrap().series(&cr).series(&integ)
            }
            _ => plant.series(&integ),
        };
        let kpf_o = b.outer_prefilter.clone().unwrap_or(one.clone());
        let pre = b
            .outer_feedback
            .series(&kpf_o)
            .parallel(b.outer_feedforward.as_ref().unwrap())
            .unwrap();
        let t = go
            .feedback(&b.outer_feedback)
            .unwrap()
            .series(&pre)
            .minreal(1e-6)
            .unwrap();
        let sc = Scenario {
            duration_s: 3.0,
            ..ScenarioKind::PaperStep.scenario()
        };
        let r = sc.reference.step_amplitude_rad().unwrap();
        let err = |dt_s: f64| {
            let o = ReferenceOptions {
                dt_s,
                ..ReferenceOptions::default()
            };
            let sim = reference(&d, &plant, &sc, o);
            let want = step_response(&t, 3.0, dt_s).unwrap();
            assert_eq!(sim.t_s.len(), want.y.len());
            sim.theta_out_rad
                .iter()
                .zip(&want.y)
                .map(|(a, w)| (a - r * w).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e4) = (err(1e-3), err(2.5e-4));
        assert!(e1 < 2e-3, "{s}: {e1}");
        assert!(e4 < e1 / 3.0, "{s}: {e1} -> {e4}");
    }
}

#[test]
fn table2_metrics_of_a_known_trace() {
    // theta = r (1 - e^{-t/tau}): T_s = tau ln(1/0.02), no undershoot, peak -> r.
    let (r, tau) = (0.5, 0.4);
    let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
    let y: Vec<f64> = t.iter().map(|&t| r * (1.0 - (-t / tau).exp())).collect();
    let w = Table2Window {
        reference_rad: r,
        tracking_end_s: 10.0,
        disturbance_onsets_s: vec![],
        band: 0.02,
    };
    let m = table2_metrics(&t, &y, &w).unwrap();
    // Interpolated crossing: exact to O(dt^2) on this smooth trace.
    assert!((m.ts_s - tau * 50f64.ln()).abs() < 1e-6, "{}", m.ts_s);
    assert_eq!(m.undershoot_rad, 0.0);
    assert!(m.rejects_disturbances);
    assert!(m.ss_error_rad.abs() < 1e-9);
}

#[test]
fn discretised_imc_form_matches_classic() {
    // Regression (flight helper's report): Tustin on the internal model gave
    // it a feedthrough and a wrong IMC loop. `discretize` now uses ZOH for
    // the model, and a model with a feedthrough is refused.
    let qd = identified_qd().unwrap();
    let d = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    let tustin = C2dMethod::Tustin {
        prewarp_rad_s: None,
    };
    let opt = LawOptions {
        inner_form: InnerForm::Imc,
        ..Default::default()
    };
    let mut a = SchemeLaw::discretize(&d, 5e-3, tustin, opt).unwrap();
    let mut b = SchemeLaw::discretize(&d, 5e-3, tustin, LawOptions::default()).unwrap();
    // Same inputs to both laws (open loop, a slow reference and rate
    // sweep): the outputs differ only by the two discretisations, a few % of
    // the command at 200 Hz; the IMC integral action must not drift apart.
    let mut id = |u: f64| u;
    let mut worst = 0.0_f64;
    for k in 0..4000 {
        let t = k as f64 * 5e-3;
        let q = 0.05 * (2.0 * t).sin();
        let ua = a.step(0.3, 0.25 * (1.0 - (-t).exp()), q, &mut id);
        let ub = b.step(0.3, 0.25 * (1.0 - (-t).exp()), q, &mut id);
        worst = worst.max((ua - ub).abs() / (1.0 + ub.abs()));
    }
    assert!(worst < 0.05, "{worst}");
    let bad = SchemeLaw::new(&d, opt, |tf| {
        imcpitch::lti::c2d(tf, 5e-3, tustin)
            .map(|x| imcpitch::lti::DifferenceEquation::new(&x))
            .map_err(|e| DesignError::BadInput {
                what: "c2d",
                reason: e.to_string(),
            })
    });
    assert!(bad.is_err());
}

#[test]
fn outer_feedforward_is_effective() {
    // [Paper, sec. 4.1]: ||S'_ff|| < 1 means the feedforward improves on
    // feedback alone. On Q_d (exact delay, inner loop closed) the peaks are
    // 0.51 (IMC-s) and 0.25 (IMC-i): well below 1.
    use imcpitch::design::structure::outer_feedforward_sensitivity;
    let qd = identified_qd().unwrap();
    for s in [Scheme::ImcS, Scheme::ImcI] {
        let d = design_scheme(s, &qd, &DesignParameters::default()).unwrap();
        let f = outer_feedforward_sensitivity(&d.blocks, &qd);
        let p = imcpitch::lti::peak(&f, 1e-3, 1e3).unwrap();
        assert!(p.value < 0.6, "{s}: {}", p.value);
    }
}

/// NOT paper values: our results for the Table 2 entries the paper's print is
/// not reproduced on (tests/paper.rs says which and why), pinned so that a
/// change of the design, simulator or metrics shows up. Tolerances: the last
/// digit we report in `cli/linear.rs` READINGS (1e-3 rad, 0.01 s, 5e-4 on Ms).
#[test]
fn table2_entries_not_reproduced_regression_pins() {
    use imcpitch::design::schemes::PEAK_RANGE_RAD_S;
    use imcpitch::lti::sensitivity_peak;
    let qd = identified_qd().unwrap();
    let p = DesignParameters::default();
    let window = table2_window(&ScenarioKind::Paper.scenario()).unwrap();
    let (w0, w1) = PEAK_RANGE_RAD_S;
    let metrics = |s| {
        let d = design_scheme(s, &qd, &p).unwrap();
        let sc = ScenarioKind::PaperStep.scenario();
        let clean = reference(&d, &qd, &sc, ReferenceOptions::default());
        let m = table2_metrics(&clean.t_s, &clean.theta_out_rad, &window).unwrap();
        let ms = sensitivity_peak(&outer_loop(&d.blocks, &qd), w0, w1)
            .unwrap()
            .value;
        (m, ms)
    };
    // IMC-s (printed: T_s 2.19, undershoot -0.07, peak 0.5236, Ms 1.81).
    let (m, ms) = metrics(Scheme::ImcS);
    assert!((ms - 1.8152).abs() < 5e-4, "{ms}");
    assert!((m.ts_s - 1.707).abs() < 0.01, "{}", m.ts_s);
    assert!(
        (m.undershoot_rad + 0.057).abs() < 0.002,
        "{}",
        m.undershoot_rad
    );
    assert!((m.peak_rad - 0.540).abs() < 0.002, "{}", m.peak_rad);
    // IMC-i (printed T_zc 0.548).
    let (m, _) = metrics(Scheme::ImcI);
    assert!((m.tzc_s - 0.444).abs() < 0.005, "{}", m.tzc_s);
}
