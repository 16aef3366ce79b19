//! The exact sampled-data loop (`lti::SampledLoop`, `flight::sampled_loop`)
//! against the flown loop and against the frequency-domain margins.

use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
use imcpitch::flight::{
    fly_with, sampled_loop, FlightOptions, Injection, LinearPlant, LoopBreak, Reference,
    ScenarioKind,
};
use imcpitch::lti::{all_margins, FractionalDelay, SampledSearch};

fn autopilot(scheme: Scheme) -> Autopilot {
    let qd = identified_qd().unwrap();
    let design = design_scheme(scheme, &qd, &DesignParameters::default()).unwrap();
    Autopilot::new(&design, &AutopilotConfig::default()).unwrap()
}

/// The lifted recursion reproduces the flown loop sample by sample: `Q_d`
/// with its fractional 63.2-step delay (exact ZOH form), the IMC-i and PFCD
/// autopilots at 200 Hz, a loop-break gain and a fractional extra delay
/// (step-average line).
#[test]
fn lifted_recursion_matches_the_flown_loop() {
    let qd = identified_qd().unwrap();
    for scheme in [Scheme::ImcI, Scheme::Pfcd, Scheme::ImcS] {
        for (gain, extra) in [(1.0, 0.0), (1.3, 0.0123), (0.7, 0.0401)] {
            let mut ap = autopilot(scheme);
            let mut plant = LinearPlant::new(&qd, 0.0632, 0.001).unwrap();
            let mut sc = ScenarioKind::Small.scenario();
            sc.eta = None;
            sc.rho = None;
            sc.duration_s = 3.0;
            sc.reference = Reference::Step {
                amplitude_rad: 0.01,
                t_s: 0.0,
            };
            let opts = FlightOptions {
                loop_break: LoopBreak {
                    perturbation: None,
                    gain,
                    extra_delay_s: extra,
                    injection: Injection::default(),
                },
                envelope: None,
                input_disturbance_gain: None,
            };
            let tr = fly_with(&mut plant, &mut ap, &sc, &opts).unwrap();
            assert!(tr.failure.is_none());
            let sl = sampled_loop(&mut ap, &qd, 0.0632, FractionalDelay::ExactZoh, 0.001).unwrap();
            let sim = sl.simulate_step(0.01, gain, extra, tr.len()).unwrap();
            let scale = tr
                .elevon_cmd_norm
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            for (k, s) in sim.iter().enumerate() {
                let d = [
                    (s[0] - tr.theta_rad[k]).abs() / 0.01,
                    (s[1] - tr.q_rad_s[k]).abs() / 0.01,
                    (s[2] - tr.elevon_cmd_norm[k]).abs() / scale,
                ];
                assert!(
                    d.iter().all(|v| *v < 1e-9),
                    "{scheme:?} k {gain} tau {extra}: sample {k} differs by {d:?}"
                );
            }
        }
    }
}

/// Nyquist's criterion on the lifted loop: the gain at which an eigenvalue
/// leaves the unit circle is `1/|L|` at a phase crossover of the loop's
/// discrete frequency response; the delay margin sits next to the phase
/// margin over the crossover frequency.
#[test]
fn eigenvalue_gain_margin_equals_the_frequency_response_one() {
    let qd = identified_qd().unwrap();
    for delay in [0.03, 0.0632, 0.1] {
        let mut ap = autopilot(Scheme::ImcI);
        let sl = sampled_loop(&mut ap, &qd, delay, FractionalDelay::ExactZoh, 0.001).unwrap();
        let m = sl.margins(&SampledSearch::default()).unwrap();
        let fr = all_margins(&sl, 1e-2, 0.999 * std::f64::consts::PI / 0.005).unwrap();
        let up = fr
            .phase_crossovers
            .iter()
            .filter(|p| p.gain_margin > 1.0)
            .map(|p| p.gain_margin_db)
            .fold(f64::INFINITY, f64::min);
        assert!(
            (m.gm_up_db - up).abs() < 1e-6,
            "delay {delay}: eigen {} dB vs FR {up} dB",
            m.gm_up_db
        );
        // The delay margin: within a plant step of PM / w_c (the extra
        // delay is a step-average line on a held signal, not e^{-s tau}).
        let pred = fr.delay_margin_s;
        assert!(
            (m.dm_s - pred).abs() < 1e-3,
            "delay {delay}: eigen DM {} s vs PM/wc {pred} s",
            m.dm_s
        );
        assert!(m.nominal.oscillatory_radius < 1.0);
    }
}
