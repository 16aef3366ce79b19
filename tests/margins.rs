//! The margins measured by probe flights against their exact referee: the
//! eigenvalue boundary of the sampled-data loop as flown
//! (`lti::SampledLoop`), on the JSBSim aircraft's own linearisation
//! (`LinearPlant` on `JsbsimPlant::linearisation`, what
//! `LinearPlant::from_jsbsim` flies), over the default campaign's grid.

use imcpitch::autopilot::{Autopilot, AutopilotConfig};
use imcpitch::campaign::evaluator::sampled_margins;
use imcpitch::campaign::probe::{measure, CriticalOmegas, Prediction, Prober};
use imcpitch::campaign::spec::{MarginMethod, MarginSpec};
use imcpitch::design::{design_scheme, models::identified_qd, DesignParameters, Scheme};
use imcpitch::flight::{
    sampled_loop, JsbsimConfig, JsbsimPlant, LinearPlant, LoopBreak, ScenarioKind,
};
use imcpitch::lti::{disk_margin, FractionalDelay, SampledLoop, TransferFunction};

/// The default campaign's grid (`campaigns/default.toml`).
fn speeds() -> Vec<f64> {
    (0..8).map(|i| 12.0 + 13.0 * i as f64 / 7.0).collect()
}
fn delays() -> Vec<f64> {
    (0..7).map(|j| 0.03 + 0.02 * j as f64).collect()
}

fn linearisation(v: f64) -> TransferFunction {
    let cfg = JsbsimConfig {
        speed_m_s: v,
        ..JsbsimConfig::default()
    };
    JsbsimPlant::new(&cfg).unwrap().linearisation().unwrap()
}

fn autopilot() -> Autopilot {
    let qd = identified_qd().unwrap();
    let design = design_scheme(Scheme::ImcI, &qd, &DesignParameters::default()).unwrap();
    Autopilot::new(&design, &AutopilotConfig::default()).unwrap()
}

/// The exact margins and the prediction handed to the probes.
fn exact(sl: &SampledLoop, spec: &MarginSpec) -> Prediction {
    let (m, ex) = sampled_margins(sl, spec).unwrap();
    Prediction {
        margins: m,
        disk: disk_margin(
            sl,
            spec.disk_skew,
            0.02,
            0.999 * std::f64::consts::PI / sl.ts_s(),
        )
        .ok(),
        omegas: CriticalOmegas {
            nominal: ex.nominal.oscillatory_omega_rad_s,
            gm_up: ex.gm_up_omega_rad_s,
            gm_low: ex.gm_low_omega_rad_s,
            dm: ex.dm_omega_rad_s,
        },
    }
}

/// The detector reads the growth rate of the loop's critical eigenvalue:
/// on the linearised aircraft the probe's samples are a sum of the lifted
/// loop's modes, so the fitted rate of the followed mode is
/// `ln |mu| / T` of the eigenvalue that crosses the unit circle, on either
/// side of the delay and gain boundaries.
#[test]
// Regression test from issue 9.
fn detector_reads_the_critical_eigenvalue_rate() {
    let spec = MarginSpec::default();
    for v in [13.857142857142858, 25.0] {
        let g = linearisation(v);
        let d = 0.0632;
        let mut ap = autopilot();
        let sl = sampled_loop(&mut ap, &g, None, d, FractionalDelay::ExactZoh, 0.001).unwrap();
        let p = exact(&sl, &spec);
        let mut plant = LinearPlant::new(&g, d, 0.001).unwrap();
        let base = ScenarioKind::Small.scenario();
        let mut pr = Prober::new(&mut plant, &mut ap, &base, &spec);
        let k_gm = 10f64.powf(p.margins.gm_up_db / 20.0);
        for (brk, omega) in [
            (
                LoopBreak {
                    extra_delay_s: p.margins.dm_s - 0.003,
                    ..LoopBreak::default()
                },
                p.omegas.dm,
            ),
            (
                LoopBreak {
                    extra_delay_s: p.margins.dm_s + 0.003,
                    ..LoopBreak::default()
                },
                p.omegas.dm,
            ),
            (
                LoopBreak {
                    gain: k_gm * 0.97,
                    ..LoopBreak::default()
                },
                p.omegas.gm_up,
            ),
            (
                LoopBreak {
                    gain: k_gm * 1.03,
                    ..LoopBreak::default()
                },
                p.omegas.gm_up,
            ),
        ] {
            let st = sl.stability(brk.gain, brk.extra_delay_s).unwrap();
            pr.track_omega_rad_s = omega;
            let r = pr.read(brk.clone()).unwrap();
            assert!(
                (r.rate_per_s - st.oscillatory_rate_per_s).abs() < 1e-4
                    && (r.omega_rad_s - st.oscillatory_omega_rad_s).abs() < 1e-3,
                "{v} m/s, {brk:?}: probe {} 1/s at {} rad/s, eigenvalue {} 1/s at {} rad/s",
                r.rate_per_s,
                r.omega_rad_s,
                st.oscillatory_rate_per_s,
                st.oscillatory_omega_rad_s
            );
            assert_eq!(r.unstable(), st.oscillatory_rate_per_s > 0.0);
        }
    }
}

/// The referee test: over the default grid the probes (the default
/// confirmation method) find the exact sampled-data boundary within 1 ms of
/// delay margin and 0.02 dB of gain margin at every point, with the phase
/// margin, crossover and disk margin (within 0.1 %) beside them; the bisection reference
/// within its own resolution on a sample of the grid.
#[test]
// Regression test from issue 9.
fn measured_margins_match_the_exact_sampled_boundary_over_the_default_grid() {
    let base = ScenarioKind::Small.scenario();
    let mut worst = [0.0f64; 5];
    for (i, v) in speeds().into_iter().enumerate() {
        let g = linearisation(v);
        for (j, d) in delays().into_iter().enumerate() {
            let methods: &[MarginMethod] = if (i + j) % 9 == 0 {
                &[MarginMethod::Confirm, MarginMethod::Bisection]
            } else {
                &[MarginMethod::Confirm]
            };
            for &method in methods {
                let spec = MarginSpec {
                    method,
                    ..MarginSpec::default()
                };
                let mut ap = autopilot();
                let sl =
                    sampled_loop(&mut ap, &g, None, d, FractionalDelay::ExactZoh, 0.001).unwrap();
                let p = exact(&sl, &spec);
                let mut plant = LinearPlant::new(&g, d, 0.001).unwrap();
                let mut pr = Prober::new(&mut plant, &mut ap, &base, &spec);
                let m = measure(&mut pr, &p).unwrap();
                assert!(!m.nominal_unstable, "{v} m/s {d} s: {:?}", m.notes);
                let (a, b) = (m.margins, p.margins);
                let e = [
                    a.gm_up_db - b.gm_up_db,
                    a.dm_s - b.dm_s,
                    a.pm_deg - b.pm_deg,
                    a.wc_rad_s - b.wc_rad_s,
                    a.disk_alpha - b.disk_alpha,
                ];
                let msg = format!("{method:?} {v:.2} m/s {d:.2} s: errors {e:?}");
                assert!(e[0].abs() <= 0.02, "gain margin: {msg}");
                assert!(e[1].abs() <= 1e-3, "delay margin: {msg}");
                // No lower gain margin in the linear loop: none measured.
                assert_eq!(a.gm_low_db, f64::NEG_INFINITY, "{msg}");
                // The sinestream (bisection) and the boundary's mode
                // (confirmation) give the crossover to a few 1e-3 rad/s.
                assert!(e[2].abs() <= 0.15 && e[3].abs() <= 0.005, "PM/w_c: {msg}");
                // The flown worst case is the sampled loop's (`F(z)` on the
                // command sequence): no bias left (2e-5 worst measured).
                assert!(e[4].abs() <= 1e-3 * b.disk_alpha, "disk: {msg}");
                if method == MarginMethod::Confirm {
                    for (w, x) in worst.iter_mut().zip(e) {
                        *w = w.max(x.abs());
                    }
                }
            }
        }
    }
    eprintln!("worst |error| over the grid (confirmation): GM {:.2e} dB, DM {:.2e} s, PM {:.2e} deg, w_c {:.2e} rad/s, disk {:.2e}", worst[0], worst[1], worst[2], worst[3], worst[4]);
}

/// The same referee on a catalogue aircraft (issue 14): JSBSim's T-37 at
/// its derived rates (autopilot 50 Hz, JSBSim 500 Hz), IMC-i and LS-i
/// designed from its derived model, flown by the probes on its own
/// linearisation (the lag-free, command-sign-applied
/// `JsbsimPlant::linearisation` the campaign's `ls_*` use) at the two
/// speeds of `campaigns/t37.toml`, with no inserted delay and with 20 ms:
/// the confirmation method finds the exact sampled-data delay margin within
/// 0.1 ms and the disk within 0.1 %. Two things made that possible, both
/// of which this test caught: past the boundary the T-37's oscillation
/// reaches the +-1 command limit within the 10 s probe (the detector now
/// fits only the longest unsaturated stretch; before, the limit cycle's
/// rate collapsed towards zero and the DM read up to 5.75 ms high), and
/// the disk probe's perturbation ran as a continuous `F(s)` at the plant
/// step while the prediction is the sampled loop's (it now runs as `F(z)`
/// on the command sequence; before, the disk read up to 9 % low on LS-i,
/// whose large disk probes also saturated after the doublet).
#[test]
fn measured_margins_of_a_catalogue_aircraft_match_its_exact_sampled_boundary() {
    use imcpitch::aircraft::PlantHypothesis;
    use imcpitch::flight::{FlightSetup, PlantKind, SetupOptions};
    use imcpitch::vehicle::Vehicle;
    let v = Vehicle::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/t37.toml"),
    )
    .unwrap();
    let spec = MarginSpec::default();
    let base = ScenarioKind::Small.scenario();
    let mut worst = [0.0f64; 2];
    for speed_m_s in [95.0, 110.0] {
        for scheme in [Scheme::ImcI, Scheme::LsI] {
            let setup = FlightSetup {
                vehicle: &v,
                aircraft: None,
                scheme,
                plant: PlantKind::Aircraft,
                scenario: base.clone(),
                options: SetupOptions {
                    speed_m_s,
                    ..SetupOptions::for_vehicle(&v)
                },
            };
            let cfg = setup.jsbsim_config(PlantHypothesis::Identified).unwrap();
            let dt = 1.0 / cfg.rate_hz;
            let g = JsbsimPlant::new(&cfg).unwrap().linearisation().unwrap();
            let design = setup.design().unwrap();
            for d in [0.0, 0.02] {
                let mut ap = setup.autopilot(&design).unwrap();
                let sl = sampled_loop(&mut ap, &g, None, d, FractionalDelay::ExactZoh, dt).unwrap();
                let p = exact(&sl, &spec);
                let mut plant = LinearPlant::new(&g, d, dt).unwrap();
                let mut pr = Prober::new(&mut plant, &mut ap, &base, &spec);
                let m = measure(&mut pr, &p).unwrap();
                let msg = format!(
                    "{scheme} {speed_m_s} m/s {d} s: {:?} vs {:?}",
                    m.margins, p.margins
                );
                assert!(!m.nominal_unstable, "{msg}: {:?}", m.notes);
                let e = [
                    m.margins.dm_s - p.margins.dm_s,
                    m.margins.disk_alpha - p.margins.disk_alpha,
                ];
                eprintln!(
                    "{scheme} {speed_m_s} m/s, {d} s: DM {:.5} s (exact {:.5}, {:+.2} ms), disk {:.4} (exact {:.4})",
                    m.margins.dm_s,
                    p.margins.dm_s,
                    1e3 * e[0],
                    m.margins.disk_alpha,
                    p.margins.disk_alpha
                );
                assert!(e[0].abs() <= 1e-4, "delay margin: {msg}");
                assert!(e[1].abs() <= 1e-3 * p.margins.disk_alpha, "disk: {msg}");
                for (w, x) in worst.iter_mut().zip(e) {
                    *w = w.max(x.abs());
                }
            }
        }
    }
    eprintln!(
        "T-37, worst |error|: DM {:.2e} s, disk {:.2e}",
        worst[0], worst[1]
    );
}

/// Issue 26, item 6: an exact referee per catalogue aircraft. Each tested
/// aircraft's own linearisation (the command sign applied, at its derived
/// rates), flown by the probes *behind its surface limit* (the trim and the
/// FCS's range in the command's frame, `LinearPlant::with_surface_limit`:
/// the one nonlinearity the loop-break gain drives into), IMC-i at the
/// model's delay and with 50 ms added: the probes find the exact
/// sampled-data boundary of the linear loop, delay margin and upper gain
/// margin, within the default grid test's tolerances (1 ms, 0.02 dB).
/// With 50 ms added the gain probes beyond the boundary grow into the
/// clip: before the clip was seen behind the loop break, the clipped limit
/// cycle read as decaying (the T-6's upper gain margin "beyond 18 dB",
/// exact 10.5 dB). The shipped vehicles and three catalogue classes at
/// cruise (a glider, an airliner, a jet trainer).
#[test]
fn every_tested_catalogue_aircraft_has_its_margins_refereed_behind_its_surface_limit() {
    use imcpitch::aircraft::PlantHypothesis;
    use imcpitch::flight::{Atmosphere, FlightSetup, Plant, PlantKind, SetupOptions};
    use imcpitch::vehicle::Vehicle;
    let spec = MarginSpec::default();
    let base = ScenarioKind::Small.scenario();
    let mut rows = Vec::new();
    let mut vehicles: Vec<(String, Vehicle)> = ["t37", "dhc6", "c172x", "c182", "t6texan2"]
        .iter()
        .map(|name| {
            let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("vehicles")
                .join(format!("{name}.toml"));
            (name.to_string(), Vehicle::from_file(&file).unwrap())
        })
        .collect();
    // Issue 20, item 5: the catalogue's classes in CI at their cruise
    // points (aircraft::cruise), derived as a vehicle without [model] is.
    for model in ["SGS", "fokker100", "T38"] {
        use imcpitch::aircraft::cruise::CruisePoint;
        use imcpitch::vehicle::derive::{derive, derived_vehicle_toml};
        let p = CruisePoint::of(model).unwrap();
        let spec =
            imcpitch::vehicle::VehicleSpec::from_toml(&p.vehicle_toml(p.speed_m_s), model, None)
                .unwrap();
        let d = derive(&spec).unwrap();
        let v = Vehicle::from_toml(&derived_vehicle_toml(&spec, &d), model).unwrap();
        vehicles.push((model.to_string(), v));
    }
    for (name, v) in &vehicles {
        let v = v.clone();
        let setup = FlightSetup {
            vehicle: &v,
            aircraft: None,
            scheme: Scheme::ImcI,
            plant: PlantKind::Aircraft,
            scenario: base.clone(),
            options: SetupOptions::for_vehicle(&v),
        };
        let cfg = setup.jsbsim_config(PlantHypothesis::Identified).unwrap();
        let dt = 1.0 / cfg.rate_hz;
        let mut jp = JsbsimPlant::new(&cfg).unwrap();
        let trim = jp.reset(&Atmosphere::default()).unwrap();
        let g = jp.linearisation().unwrap();
        let design = setup.design().unwrap();
        for extra_s in [0.0, 0.05] {
            let d = setup.command_delay_s().unwrap() + extra_s;
            let mut ap = setup.autopilot(&design).unwrap();
            let sl = sampled_loop(&mut ap, &g, None, d, FractionalDelay::ExactZoh, dt).unwrap();
            let p = exact(&sl, &spec);
            let mut plant = LinearPlant::new(&g, d, dt)
                .unwrap()
                .with_surface_limit(trim.command_trim_norm, trim.command_range_norm)
                .unwrap();
            let mut pr = Prober::new(&mut plant, &mut ap, &base, &spec);
            let m = measure(&mut pr, &p).unwrap();
            let msg = format!("{name} +{extra_s} s: {:?} vs {:?}", m.margins, p.margins);
            assert!(!m.nominal_unstable, "{msg}: {:?}", m.notes);
            // Both unbounded (no phase crossover) is agreement.
            let gap = |a: f64, b: f64| if a == b { 0.0 } else { a - b };
            let e = [
                gap(m.margins.dm_s, p.margins.dm_s),
                gap(m.margins.gm_up_db, p.margins.gm_up_db),
            ];
            rows.push(format!(
                "{name:9} {:5.0} Hz  delay {d:.4} s: DM {:.5} s (exact {:.5}, {:+.3} ms), GM {:.3} dB (exact {:.3}, {:+.4} dB), {} probes",
                cfg.rate_hz,
                m.margins.dm_s,
                p.margins.dm_s,
                1e3 * e[0],
                m.margins.gm_up_db,
                p.margins.gm_up_db,
                e[1],
                pr.flights
            ));
            assert!(e[0].abs() <= 1e-3, "delay margin: {msg}");
            assert!(e[1].abs() <= 0.02, "gain margin: {msg}");
        }
    }
    eprintln!("{}", rows.join("\n"));
}
