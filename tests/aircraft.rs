//! The matched flying wing (issue 4): match tolerances at the nominal speed,
//! trim across the envelope, a hands-off flight, and clear errors.

use std::path::Path;

use imcpitch::aircraft::refine::{band_errors, target_pole, BAND_POINTS};
use imcpitch::aircraft::{
    aircraft_root, command_path_lag, identified_target, linearize_pitch, load, load_from, trim,
    AircraftError, PlantHypothesis, ENVELOPE_M_S, NOMINAL_SPEED_M_S,
};
use imcpitch::design::models::identified_qd;
use num_complex::Complex64;

#[test]
fn matches_qd_at_the_nominal_speed_for_both_hypotheses() {
    let qd = identified_qd().unwrap();
    let t = identified_target().unwrap();
    let p_target = target_pole(&t);
    for h in PlantHypothesis::ALL {
        let mut fdm = load(h).unwrap();
        trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
        let m = linearize_pitch(&mut fdm).unwrap();
        let lag = command_path_lag(h).unwrap();
        // The acceptance: 1 dB and 5 deg at >= 20 log-spaced points
        // of the paper's 2-40 rad/s band (physical: with its lag).
        let band = band_errors(&m.full, lag.as_ref(), &qd, BAND_POINTS).unwrap();
        assert!(band.len() >= 20);
        for b in &band {
            assert!(
                b.mag_err_db.abs() <= 1.0 && b.phase_err_deg.abs() <= 5.0,
                "{h} at {:.2} rad/s: {:.3} dB, {:.3} deg",
                b.omega_rad_s,
                b.mag_err_db,
                b.phase_err_deg
            );
        }
        // Short-period poles within 3 % (relative distance of the complex pole).
        let e = (m.short_period_poles[0] - p_target).norm() / p_target.norm();
        assert!(
            e <= 0.03,
            "{h}: short-period pole {:?} is {:.2} % off",
            m.short_period_poles[0],
            100.0 * e
        );
        // Effective zero within 5 %: the identified airframe has it itself;
        // the physical one has its mirror image, and airframe x lag has it.
        let z_air = match h {
            PlantHypothesis::Identified => t.zero_rad_s(),
            PlantHypothesis::Physical => -t.zero_rad_s(),
        };
        let ez = (m.zero_rad_s - z_air).abs() / z_air.abs();
        assert!(
            ez <= 0.05,
            "{h}: zero {} vs {z_air} ({:.2} %)",
            m.zero_rad_s,
            100.0 * ez
        );
        if h == PlantHypothesis::Physical {
            let l = lag.as_ref().unwrap();
            let lag_zero = l.zeros().unwrap()[0].re;
            assert!((lag_zero - t.zero_rad_s()).abs() / t.zero_rad_s() <= 0.05);
        }
    }
}

#[test]
fn trims_across_the_envelope_for_both_hypotheses() {
    let (lo, hi) = ENVELOPE_M_S;
    for h in PlantHypothesis::ALL {
        let mut fdm = load(h).unwrap();
        let mut v = lo;
        while v <= hi + 1e-9 {
            let tp = trim(&mut fdm, v, 0.0).unwrap_or_else(|e| panic!("{h} at {v} m/s: {e}"));
            // The trim tolerance (1e-6 in SI, 1e-7 g) and controls inside
            // their travel.
            assert!(
                tp.max_residual <= 1e-6,
                "{h} at {v}: residual {}",
                tp.max_residual
            );
            assert!(tp.elevon_norm.abs() < 1.0 && (0.0..=1.0).contains(&tp.throttle_norm));
            v += 1.0;
        }
    }
}

#[test]
fn sixty_seconds_hands_off_at_trim_stay_bounded() {
    for h in PlantHypothesis::ALL {
        let mut fdm = load(h).unwrap();
        let tp = trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
        let q = fdm.handle("velocities/q-rad_sec").unwrap();
        let phi = fdm.handle("attitude/phi-rad").unwrap();
        let alpha = fdm.handle("aero/alpha-rad").unwrap();
        let vt = fdm.handle("velocities/vt-fps").unwrap();
        let alt = fdm.handle("position/h-sl-ft").unwrap();
        let h0 = fdm.get(&alt).unwrap();
        let mut dh_max = 0.0f64;
        let (mut q_max, mut phi_max, mut da_max, mut dv_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for _ in 0..60 {
            fdm.step_n(1000).unwrap(); // 1 s at 1 kHz; Err on any NaN
            q_max = q_max.max(fdm.get(&q).unwrap().abs());
            phi_max = phi_max.max(fdm.get(&phi).unwrap().abs());
            da_max = da_max.max((fdm.get(&alpha).unwrap() - tp.alpha_rad).abs());
            dv_max = dv_max.max((fdm.get(&vt).unwrap() - tp.speed_m_s).abs());
            dh_max = dh_max.max((fdm.get(&alt).unwrap() - h0).abs());
        }
        eprintln!("{h}: hands-off 60 s: |q| {q_max:.2e}, |phi| {phi_max:.2e}, d alpha {da_max:.2e}, dV {dv_max:.2e} m/s, dh {dh_max:.3} m");
        // Level trim: the altitude holds to well under a wingspan.
        assert!(dh_max < 1.0, "{h}: altitude moved {dh_max} m");
        // A trimmed, stable airframe drifts only by the trim residual and the
        // start-up transient of the integrators: bounds far below anything a
        // 30 deg pitch step produces (0.05 rad/s, 1 deg, 0.5 deg, 0.5 m/s).
        assert!(q_max < 0.05, "{h}: |q| reached {q_max}");
        assert!(phi_max < 1f64.to_radians(), "{h}: |phi| reached {phi_max}");
        assert!(da_max < 0.5f64.to_radians(), "{h}: alpha moved {da_max}");
        assert!(dv_max < 0.5, "{h}: speed moved {dv_max} m/s");
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn a_corrupt_aircraft_file_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let h = PlantHypothesis::Identified;
    let name = h.model_name();
    let dst = tmp.path().join("aircraft").join(name);
    copy_dir(&aircraft_root().join("aircraft").join(name), &dst);
    let file = dst.join(format!("{name}.xml"));
    let text = std::fs::read_to_string(&file).unwrap();
    // Truncate inside the aerodynamics: not well-formed XML any more.
    std::fs::write(&file, &text[..text.len() / 2]).unwrap();
    let err = load_from(tmp.path(), h, 1000.0).unwrap_err();
    let msg = format!("{err:#}");
    assert!(matches!(err, AircraftError::Load { .. }), "{msg}");
    assert!(msg.contains(name), "the message names the model: {msg}");
    // And a missing model directory.
    let empty = tempfile::tempdir().unwrap();
    let err = load_from(empty.path(), h, 1000.0).unwrap_err();
    assert!(format!("{err}").contains(name));
}

#[test]
fn unknown_plant_name_lists_the_valid_ones() {
    let err = "flexible".parse::<PlantHypothesis>().unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("flexible") && msg.contains("identified") && msg.contains("physical"),
        "{msg}"
    );
    assert_eq!(
        "Physical".parse::<PlantHypothesis>().unwrap(),
        PlantHypothesis::Physical
    );
}

#[test]
fn speed_outside_the_envelope_is_refused_by_name() {
    let mut fdm = load(PlantHypothesis::Physical).unwrap();
    for v in [11.0, 26.0, f64::NAN] {
        let err = trim(&mut fdm, v, 0.0).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, AircraftError::OutsideEnvelope { .. }),
            "{msg}"
        );
        assert!(msg.contains("12") && msg.contains("25"), "{msg}");
    }
}

#[test]
fn the_physical_lag_is_a_unit_gain_all_pass() {
    assert!(command_path_lag(PlantHypothesis::Identified)
        .unwrap()
        .is_none());
    let l = command_path_lag(PlantHypothesis::Physical)
        .unwrap()
        .unwrap();
    let a = 677.0 / 106.2;
    for w in [0.1, 2.0, 6.37, 40.0, 1000.0] {
        let v = l.eval(Complex64::new(0.0, w));
        // All-pass: |L| = 1 to round-off; phase -2 atan(w/a).
        assert!((v.norm() - 1.0).abs() < 1e-12);
        assert!((v.arg() + 2.0 * (w / a).atan()).abs() < 1e-9);
    }
}

/// Lateral-directional modes (beta, phi, p, r block of FGLinearization).
fn lateral_eigenvalues(fdm: &mut imcpitch::fdm::Fdm) -> Vec<Complex64> {
    let lin = fdm.linearize().unwrap();
    let idx: Vec<usize> = ["Beta", "Phi", "P", "R"]
        .iter()
        .map(|n| lin.state_index(n).unwrap())
        .collect();
    let a = nalgebra::DMatrix::from_fn(4, 4, |i, j| lin.a[(idx[i], idx[j])]);
    a.complex_eigenvalues().iter().copied().collect()
}

#[test]
fn lateral_modes_are_stable_across_the_envelope() {
    for h in PlantHypothesis::ALL {
        for v in [ENVELOPE_M_S.0, NOMINAL_SPEED_M_S, ENVELOPE_M_S.1] {
            let mut fdm = load(h).unwrap();
            trim(&mut fdm, v, 0.0).unwrap();
            let ev = lateral_eigenvalues(&mut fdm);
            eprintln!("{h} {v} m/s lateral eigenvalues {ev:?}");
            // Roll, Dutch roll and spiral all convergent: hands-off straight
            // flight for minutes, no slow spiral divergence.
            for e in &ev {
                assert!(e.re < 0.0, "{h} at {v} m/s: lateral mode {e} is not stable");
            }
        }
    }
}

#[test]
fn a_bank_and_sideslip_upset_dies_out_hands_off() {
    for h in PlantHypothesis::ALL {
        let mut fdm = load(h).unwrap();
        trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
        // Upset on top of the trim: 10 deg bank, 3 deg sideslip.
        fdm.set_by_name("ic/phi-rad", 10f64.to_radians()).unwrap();
        fdm.set_by_name("ic/beta-rad", 3f64.to_radians()).unwrap();
        fdm.run_ic().unwrap();
        fdm.propulsion_steady_state().unwrap();
        let phi = fdm.handle("attitude/phi-rad").unwrap();
        let beta = fdm.handle("aero/beta-rad").unwrap();
        fdm.step_n(120_000).unwrap(); // 120 s hands-off
        let (p, b) = (fdm.get(&phi).unwrap(), fdm.get(&beta).unwrap());
        // Stable lateral modes bring the wings back level (spiral time
        // constant well below a minute): less than 1 deg left after 2 min.
        assert!(
            p.abs() < 1f64.to_radians() && b.abs() < 1f64.to_radians(),
            "{h}: phi {p}, beta {b}"
        );
    }
}

#[test]
fn a_full_elevon_step_visits_the_stall_and_recovers() {
    for h in PlantHypothesis::ALL {
        let mut alpha_max = f64::MIN;
        // Both signs: on the identified airframe the elevon's lift dominates,
        // so alpha rises with a negative command; on the physical one with a
        // positive command.
        for cmd in [1.0, -1.0] {
            let mut fdm = load(h).unwrap();
            trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
            let de = fdm.handle("fcs/elevator-cmd-norm").unwrap();
            let alpha = fdm.handle("aero/alpha-rad").unwrap();
            let q = fdm.handle("velocities/q-rad_sec").unwrap();
            // Full command for 1.5 s, then hands off for 30 s.
            fdm.set(&de, cmd).unwrap();
            for _ in 0..150 {
                fdm.step_n(10).unwrap();
                alpha_max = alpha_max.max(fdm.get(&alpha).unwrap());
            }
            fdm.set(&de, 0.0).unwrap();
            fdm.step_n(30_000).unwrap(); // Err on any NaN state
                                         // Recovered: what is left after 30 s is a slow phugoid.
            let q_end = fdm.get(&q).unwrap().abs();
            assert!(
                q_end < 0.3,
                "{h}, command {cmd}: |q| = {q_end} rad/s after 30 s"
            );
        }
        eprintln!("{h}: alpha max {:.1} deg", alpha_max.to_degrees());
        // The stall starts at 11 deg (the end of the tables' linear range).
        assert!(
            alpha_max > 11f64.to_radians(),
            "{h}: alpha only reached {alpha_max}"
        );
    }
}

#[test]
fn trims_climbing_and_descending_flight() {
    for h in PlantHypothesis::ALL {
        let mut fdm = load(h).unwrap();
        let level = trim(&mut fdm, NOMINAL_SPEED_M_S, 0.0).unwrap();
        for g_deg in [-5.0f64, 5.0] {
            let g = g_deg.to_radians();
            let tp = trim(&mut fdm, NOMINAL_SPEED_M_S, g).unwrap();
            assert!(tp.max_residual <= 1e-6);
            // Wings level: theta = alpha + gamma (to the trim's round-off).
            assert!(
                (tp.theta_rad - tp.alpha_rad - g).abs() < 1e-6,
                "{h} gamma {g_deg}"
            );
            // Climbing takes more power than level flight, descending less.
            assert_eq!(
                tp.throttle_norm > level.throttle_norm,
                g > 0.0,
                "{h} gamma {g_deg}"
            );
        }
    }
}
