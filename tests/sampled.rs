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

/// A 0.01 rad reference step flown for 3 s from rest, no disturbances,
/// with loop-break gain `gain` and extra delay `extra` (s).
fn step_flight(
    plant: &mut dyn imcpitch::flight::Plant,
    ap: &mut Autopilot,
    gain: f64,
    extra: f64,
) -> imcpitch::flight::Trace {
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
    let tr = fly_with(plant, ap, &sc, &opts).unwrap();
    assert!(tr.failure.is_none());
    tr
}

/// The lifted recursion's `(theta, q, u_c)` samples against the flown
/// trace's, each relative to its scale, within 1e-9.
fn assert_same_samples(sim: &[[f64; 3]], tr: &imcpitch::flight::Trace, label: &str) {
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
            "{label}: sample {k} differs by {d:?}"
        );
    }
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
            let tr = step_flight(&mut plant, &mut ap, gain, extra);
            let sl =
                sampled_loop(&mut ap, &qd, None, 0.0632, FractionalDelay::ExactZoh, 0.001).unwrap();
            let sim = sl.simulate_step(0.01, gain, extra, tr.len()).unwrap();
            assert_same_samples(&sim, &tr, &format!("{scheme:?} k {gain} tau {extra}"));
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
        let sl = sampled_loop(&mut ap, &qd, None, delay, FractionalDelay::ExactZoh, 0.001).unwrap();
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

/// The airframe of the paper's physical hypothesis behind its command-path
/// all-pass, flown as the JSBSim plant flies it: the all-pass a discrete
/// block at the plant step (`lti::DiscreteBlock`, ZOH-exact), its output
/// held into the airframe. (The JSBSim plant's order is delay, then block;
/// here the block comes first and the linear plant's delay after it: with
/// a whole number of steps the two linear shift-invariant operators
/// commute.)
struct BlockThenPlant {
    lag: imcpitch::lti::TransferFunction,
    block: imcpitch::lti::DiscreteBlock,
    plant: LinearPlant,
}

impl imcpitch::flight::Plant for BlockThenPlant {
    fn name(&self) -> &str {
        "block-then-linear"
    }
    fn dt_s(&self) -> f64 {
        self.plant.dt_s()
    }
    fn reset(
        &mut self,
        atmosphere: &imcpitch::flight::Atmosphere,
    ) -> Result<imcpitch::flight::PlantTrim, imcpitch::flight::FlightError> {
        self.block = imcpitch::lti::DiscreteBlock::new(&self.lag, self.plant.dt_s())?;
        self.plant.reset(atmosphere)
    }
    fn step(&mut self, elevon_norm: f64) -> Result<(), imcpitch::flight::FlightError> {
        let v = self.block.step(elevon_norm);
        self.plant.step(v)
    }
    fn measure(&self) -> imcpitch::flight::Measurement {
        self.plant.measure()
    }
}

/// Issue 21, item 6: the physical wing's sampled-data loop is the loop as
/// flown, its all-pass a discrete block at the plant step
/// (`SampledLoop::with_command_block`): its lifted recursion reproduces the
/// flown loop sample by sample (gains and fractional extra delays at the
/// break), and its margins are not those of the all-pass taken as a
/// continuous block behind the hold (which sat about a millisecond of
/// delay margin off the flown loop).
#[test]
fn the_physical_wings_loop_with_its_discrete_all_pass_is_the_flown_loop() {
    use imcpitch::aircraft::{command_path_lag, PlantHypothesis};
    use imcpitch::lti::TransferFunction;
    let qd = identified_qd().unwrap();
    let lag = command_path_lag(PlantHypothesis::Physical)
        .unwrap()
        .unwrap();
    // The airframe: Q_d with its right-half-plane zero mirrored (Q_d = lag x airframe).
    let (num, den) = (qd.num().coeffs_descending(), qd.den().coeffs_descending());
    let airframe = TransferFunction::from_descending(&[-num[0], num[1]], &den, 0.0).unwrap();
    let delay_s = 0.063; // 63 plant steps
    for scheme in [Scheme::ImcI, Scheme::Pfcd] {
        for (gain, extra) in [(1.0, 0.0), (1.3, 0.0123), (0.7, 0.0401)] {
            let mut ap = autopilot(scheme);
            let mut plant = BlockThenPlant {
                block: imcpitch::lti::DiscreteBlock::new(&lag, 0.001).unwrap(),
                lag: lag.clone(),
                plant: LinearPlant::new(&airframe, delay_s, 0.001).unwrap(),
            };
            let tr = step_flight(&mut plant, &mut ap, gain, extra);
            let sl = sampled_loop(
                &mut ap,
                &airframe,
                Some(&lag),
                delay_s,
                FractionalDelay::StepAverage,
                0.001,
            )
            .unwrap();
            let sim = sl.simulate_step(0.01, gain, extra, tr.len()).unwrap();
            assert_same_samples(&sim, &tr, &format!("{scheme:?} k {gain} tau {extra}"));
        }
    }
    // The continuous all-pass behind the hold is another loop: its delay
    // margin differs from the flown loop's by far more than the 0.1 ms
    // the margins are resolved to.
    let mut ap = autopilot(Scheme::ImcI);
    let flown = sampled_loop(
        &mut ap,
        &airframe,
        Some(&lag),
        delay_s,
        FractionalDelay::StepAverage,
        0.001,
    )
    .unwrap()
    .margins(&SampledSearch::default())
    .unwrap();
    let continuous = sampled_loop(
        &mut ap,
        &airframe.series(&lag),
        None,
        delay_s,
        FractionalDelay::StepAverage,
        0.001,
    )
    .unwrap()
    .margins(&SampledSearch::default())
    .unwrap();
    let gap_s = continuous.dm_s - flown.dm_s;
    assert!(
        gap_s > 5e-4 && gap_s < 2e-3,
        "flown DM {} s, continuous all-pass {} s",
        flown.dm_s,
        continuous.dm_s
    );
}
