//! The vehicle as an input (issue 11, phase A): the paper's vehicle file
//! reproduces today's model, tuning, designs and match spec exactly; a second
//! vehicle with a right-half-plane zero and a minimum-phase vehicle get sane
//! tunings from the paper's rules and matched JSBSim aircraft that meet
//! 1 dB / 5 deg over their band; bad vehicles are refused with the reason.

use crate::util;
use std::path::{Path, PathBuf};
use std::process::Command;

use imcpitch::aircraft::matched::{match_aircraft, MatchSpec, DEFAULT_ITERATIONS};
use imcpitch::aircraft::refine::{band_errors_in, BAND_POINTS};
use imcpitch::aircraft::{
    command_path_lag_for, linearize_pitch, load_from, matching::ShortPeriodTarget, trim_with,
    AircraftError, PlantHypothesis, TrimOptions, DEFAULT_RATE_HZ,
};
use imcpitch::design::models::identified_qd;
use imcpitch::design::rules::round_significant;
use imcpitch::design::structure::{loop_at_plant_input, outer_loop};
use imcpitch::design::tables::table2_metrics;
use imcpitch::design::{design_all, DesignParameters, Scheme};
use imcpitch::lti::{all_margins, sensitivity_peak};
use imcpitch::vehicle::{matched_aircraft_in, AircraftOrigin, Vehicle, VehicleError};

fn vehicle_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name)
}

fn nmp() -> Vehicle {
    Vehicle::from_file(&vehicle_file("wing22-nmp.toml")).unwrap()
}

fn mp() -> Vehicle {
    Vehicle::from_file(&vehicle_file("wing16-mp.toml")).unwrap()
}

#[test]
fn the_paper_vehicle_is_todays_model_tuning_designs_and_match() {
    let v = Vehicle::paper().unwrap();
    let qd = identified_qd().unwrap();
    // [Paper, eq. (1)]: the same transfer function, coefficient for coefficient.
    assert_eq!(v.model().transfer_function(), &qd);
    assert!(v.has_paper_model() && v.is_paper());
    assert_eq!(v.model().band_rad_s(), (2.0, 40.0));
    // The rules give today's defaults bit for bit (not only to round-off).
    let p = v.design_parameters();
    let d = DesignParameters::default();
    let bits = |p: &DesignParameters| {
        [
            p.imc_s_tau_c_s,
            p.imc_s_fr_damping,
            p.imc_s_fr_time_constant_s,
            p.inner_tau_f_s,
            p.inner_fr_tau_s,
            p.outer_tau_f_s,
            p.outer_fr_tau_s,
            p.ls_i_target_ms,
        ]
        .map(f64::to_bits)
    };
    assert_eq!(bits(&p), bits(&d));
    let t = v.tuning().unwrap();
    // theta + T_z = 0.0632 + 106.2/677 and theta'_1 = that + 1/sqrt(416.7).
    assert!((t.overall_delay_s - (0.0632 + 106.2 / 677.0)).abs() < 1e-15);
    assert!((t.effective_delay_s - (t.overall_delay_s + (1.0f64 / 416.7).sqrt())).abs() < 1e-15);
    // Every scheme's design is today's (so `imcpitch design` prints the same).
    assert_eq!(v.schemes(), Scheme::ALL.to_vec());
    assert_eq!(v.designs().unwrap(), design_all(&qd).unwrap());
    // The matched aircraft is built from exactly today's inputs.
    assert_eq!(
        v.match_spec(DEFAULT_ITERATIONS).unwrap(),
        MatchSpec::paper().unwrap()
    );
    // The committed file is the embedded one.
    let f = Vehicle::from_file(&vehicle_file("zolotas2023.toml")).unwrap();
    assert_eq!(f.design_parameters(), p);
    assert!(f.is_paper());
}

/// Every scheme the vehicle gets is stable on its own model with the exact
/// delay and tracks the paper's scenario: margins at the plant input, the
/// outer-loop peak, settling and rejection.
fn assert_sane_designs(v: &Vehicle) {
    let g = v.model().transfer_function();
    for d in v.designs().unwrap() {
        let l = loop_at_plant_input(&d, g);
        let m = all_margins(&l, 1e-3, 1e3).unwrap();
        let ms = sensitivity_peak(&outer_loop(&d.blocks, g), 1e-3, 1e3)
            .unwrap()
            .value;
        let sc = imcpitch::flight::ScenarioKind::Paper.scenario();
        let o = imcpitch::flight::ReferenceOptions::default();
        let tr = imcpitch::flight::fly_reference(&d, g, &sc, &o).unwrap();
        let w = imcpitch::flight::table2_window(&sc).unwrap();
        let k = table2_metrics(&tr.t_s, &tr.theta_out_rad, &w).unwrap();
        eprintln!(
            "{} {}: GM {:.2} dB, PM {:.1} deg at {:.2} rad/s, outer Ms {:.3}, Ts {:.3} s, undershoot {:.4} rad, peak {:.4} rad",
            v.name(),
            d.scheme,
            m.gain_margin_db,
            m.phase_margin_deg,
            m.w_gc_rad_s,
            ms,
            k.ts_s,
            k.undershoot_rad,
            k.peak_rad
        );
        // The paper's own designs have GM 6.0-11.7 dB and PM 29-69 deg at
        // the plant input, outer Ms 1.40-1.82, Ts 1.7-3.3 s.
        assert!(
            m.gain_margin_db > 4.0,
            "{} {}: GM {}",
            v.name(),
            d.scheme,
            m.gain_margin_db
        );
        assert!(
            m.phase_margin_deg > 25.0,
            "{} {}: PM {}",
            v.name(),
            d.scheme,
            m.phase_margin_deg
        );
        assert!(ms < 2.0, "{} {}: Ms {ms}", v.name(), d.scheme);
        assert!(
            k.ts_s < 4.0 && k.rejects_disturbances,
            "{} {}: {k:?}",
            v.name(),
            d.scheme
        );
        if d.scheme == Scheme::LsI {
            // LS-i's gain is found for its target on this model.
            assert!(
                (ms - v.design_parameters().ls_i_target_ms).abs() < 1e-3,
                "{ms}"
            );
        }
    }
}

#[test]
fn a_second_nmp_vehicle_gets_the_rules_applied_to_its_own_model() {
    let v = nmp();
    assert!(!v.has_paper_model());
    // theta_o = 0.045 + 1/8 = 0.17; theta'_1 = 0.17 + 1/16 (half of the
    // pair's 2/w_n) = 0.2325 -> 0.23.
    let t = v.tuning().unwrap();
    assert!((t.overall_delay_s - 0.17).abs() < 1e-12);
    assert!((t.effective_delay_s - 0.2325).abs() < 1e-12);
    let p = v.design_parameters();
    assert_eq!(p.inner_tau_f_s, 0.17);
    assert_eq!(p.inner_fr_tau_s, 0.17);
    assert_eq!(p.outer_tau_f_s, 0.17);
    assert_eq!(p.imc_s_tau_c_s, 0.23);
    assert!((p.outer_fr_tau_s - 0.17 * 0.5 / 0.22).abs() < 1e-15);
    assert!((p.imc_s_fr_time_constant_s - 0.23 * 0.225 / 0.27).abs() < 1e-15);
    assert_eq!(p.imc_s_fr_damping, 0.85);
    assert_eq!(p.ls_i_target_ms, 1.42);
    // PFCD's published gains belong to the paper's airframe.
    assert_eq!(v.schemes(), vec![Scheme::ImcS, Scheme::ImcI, Scheme::LsI]);
    let e = v.design(Scheme::Pfcd).unwrap_err();
    assert!(matches!(e, VehicleError::SchemeUnavailable { .. }));
    assert!(e.to_string().contains("ref. [22]"), "{e}");
    assert_sane_designs(&v);
}

#[test]
fn a_minimum_phase_vehicle_is_valid_and_gets_sane_designs() {
    let v = mp();
    // No RHP zero: theta_o is the dead time alone. The pair is two lags of
    // 1/25 s; the zero's lead T0 = 1/8 s cancels one of them (Skogestad's
    // rule T1, T0 >= tau0 >= theta: gain x T0/tau0 = 3.125); half of the
    // other goes into the delay: theta'_1 = 0.03 + 0.02.
    let t = v.tuning().unwrap();
    assert!((t.overall_delay_s - 0.03).abs() < 1e-15);
    assert!((t.effective_delay_s - 0.05).abs() < 1e-15);
    let m =
        imcpitch::design::models::integrating_delay_model(v.model().transfer_function()).unwrap();
    assert!((m.gain - 2.0 * 3.125).abs() < 1e-12, "{}", m.gain);
    let p = v.design_parameters();
    assert_eq!(p.inner_tau_f_s, 0.03);
    assert_eq!(p.imc_s_tau_c_s, 0.05);
    // The default band: a decade below to an octave above the 25 rad/s pair.
    let (lo, hi) = v.model().band_rad_s();
    assert!(
        (lo - 2.5).abs() < 1e-9 && (hi - 50.0).abs() < 1e-9,
        "{lo} {hi}"
    );
    assert_sane_designs(&v);
}

#[test]
fn design_overrides_replace_the_rules_value_by_value() {
    let text = std::fs::read_to_string(vehicle_file("wing22-nmp.toml")).unwrap()
        + "\n[design]\nouter_fr_tau_s = 0.6\nls_i_target_ms = 1.6\n";
    let v = Vehicle::from_toml(&text, "override.toml").unwrap();
    let p = v.design_parameters();
    assert_eq!(p.outer_fr_tau_s, 0.6);
    assert_eq!(p.ls_i_target_ms, 1.6);
    assert_eq!(p.inner_tau_f_s, nmp().design_parameters().inner_tau_f_s);
    assert_eq!(round_significant(0.2325, 2), p.imc_s_tau_c_s);
}

/// Trims and linearises every matched airframe at the vehicle's speed and
/// checks the band against the vehicle's model (with the physical lag).
fn assert_matched(v: &Vehicle, root: &Path, hypotheses: &[PlantHypothesis]) {
    let g = v.model().transfer_function();
    let target = ShortPeriodTarget::from_tf(&g.rational_part()).unwrap();
    let opts = TrimOptions {
        envelope_m_s: v.flight().envelope_m_s,
        ..TrimOptions::default()
    };
    for &h in hypotheses {
        let mut fdm = load_from(root, h, DEFAULT_RATE_HZ).unwrap();
        trim_with(&mut fdm, v.flight().speed_m_s, 0.0, &opts).unwrap();
        let m = linearize_pitch(&mut fdm).unwrap();
        let lag = command_path_lag_for(&target, h).unwrap();
        let band = band_errors_in(
            &m.full,
            lag.as_ref(),
            g,
            v.model().band_rad_s(),
            BAND_POINTS,
        )
        .unwrap();
        let worst_db = band.iter().fold(0.0f64, |a, b| a.max(b.mag_err_db.abs()));
        let worst_deg = band
            .iter()
            .fold(0.0f64, |a, b| a.max(b.phase_err_deg.abs()));
        eprintln!(
            "{} {h}: worst {worst_db:.3} dB, {worst_deg:.3} deg over {:?} rad/s; SP {:.3} rad/s zeta {:.3}, zero {:+.3} rad/s",
            v.name(),
            v.model().band_rad_s(),
            m.omega_sp_rad_s,
            m.zeta_sp,
            m.zero_rad_s
        );
        assert!(worst_db <= 1.0 && worst_deg <= 5.0, "{} {h}", v.name());
    }
}

#[test]
fn matched_aircraft_of_the_second_vehicles_meet_the_band_and_are_cached() {
    let cache = tempfile::tempdir().unwrap();
    for (v, want) in [
        (nmp(), PlantHypothesis::ALL.to_vec()),
        (mp(), vec![PlantHypothesis::Identified]),
    ] {
        let t0 = std::time::Instant::now();
        let dir = matched_aircraft_in(&v, cache.path()).unwrap();
        let built_s = t0.elapsed().as_secs_f64();
        assert_eq!(dir.origin, AircraftOrigin::Built);
        assert_eq!(dir.hypotheses, want);
        assert!(dir.root.starts_with(cache.path()));
        eprintln!("{}: matched aircraft built in {built_s:.1} s", v.name());
        assert_matched(&v, &dir.root, &dir.hypotheses);
        // The second call finds the entry by content.
        let again = matched_aircraft_in(&v, cache.path()).unwrap();
        assert_eq!(again.origin, AircraftOrigin::Cached);
        assert_eq!(again.root, dir.root);
        // A renamed vehicle with another delay and tuning shares the airframe.
        let text = std::fs::read_to_string(v.origin()).unwrap();
        let renamed: String = text
            .lines()
            .map(|l| {
                if l.starts_with("name =") {
                    "name = \"renamed\"\n".to_string()
                } else if l.starts_with("delay_s =") {
                    "delay_s = 0.05\n[design]\ninner_tau_f_s = 0.3\n".to_string()
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let w = Vehicle::from_toml(&renamed, "renamed.toml").unwrap();
        assert_eq!(
            matched_aircraft_in(&w, cache.path()).unwrap().root,
            dir.root
        );
    }
    // The paper's vehicle uses the paper's aircraft, never the cache.
    let p = matched_aircraft_in(&Vehicle::paper().unwrap(), cache.path()).unwrap();
    assert_eq!(p.origin, AircraftOrigin::Paper);
    assert!(!p.root.starts_with(cache.path()));
}

fn refused(text: &str) -> String {
    let e = Vehicle::from_toml(text, "bad.toml").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("bad.toml"),
        "the message names the file: {msg}"
    );
    msg
}

fn with_model(num: &str, den: &str, delay: &str) -> String {
    format!(
        "name = \"x\"\n[model]\nnum = {num}\nden = {den}\ndelay_s = {delay}\n[flight]\nspeed_m_s = 18.0\nenvelope_m_s = [12.0, 25.0]\n"
    )
}

#[test]
fn bad_vehicles_are_refused_with_the_reason() {
    let cases: [(&str, &str, &str, &[&str]); 11] = [
        (
            "[1.0, 2.0, 3.0]",
            "[1.0, 13.69]",
            "0.05",
            &["improper", "degree 2"],
        ),
        (
            "[-106.2, 677.0]",
            "[1.0, -2.0, 416.7]",
            "0.05",
            &["unstable", "pole"],
        ),
        ("[1.0]", "[1.0, 0.0, 0.0]", "0.05", &["2 poles at s = 0"]),
        (
            "[-106.2, nan]",
            "[1.0, 13.69, 416.7]",
            "0.05",
            &["model.num[1]", "not finite"],
        ),
        (
            "[-106.2, 677.0]",
            "[1.0, 13.69, inf]",
            "0.05",
            &["model.den[2]"],
        ),
        (
            "[1.0, -2.0, 5.0]",
            "[1.0, 10.0, 60.0, 100.0]",
            "0.05",
            &["right-half-plane zero", "complex"],
        ),
        (
            "[1.0, 0.0]",
            "[1.0, 13.69, 416.7]",
            "0.05",
            &["imaginary axis"],
        ),
        (
            "[106.2, -677.0]",
            "[1.0, 13.69, 416.7]",
            "0.05",
            &["negative gain", "negate"],
        ),
        (
            "[-106.2, 677.0]",
            "[1.0, 13.69, 416.7]",
            "12.0",
            &["model.delay_s", "sampling cannot hold"],
        ),
        (
            "[-106.2, 677.0]",
            "[1.0, 13.69, 416.7]",
            "-0.1",
            &["model.delay_s", ">= 0"],
        ),
        (
            "[1.0e5]",
            "[1.0, 400.0, 40000.0]",
            "0.05",
            &["sampling cannot hold", "rad/s"],
        ),
    ];
    for (num, den, delay, want) in cases {
        let msg = refused(&with_model(num, den, delay));
        for w in want {
            assert!(
                msg.contains(w),
                "{num}/{den} delay {delay}: {w:?} not in {msg}"
            );
        }
    }
    // One integrator passes the model checks, but eq. (15)'s rule cannot
    // approximate Q/s by one integrator: the vehicle must give its tuning.
    let integ = with_model("[1.0]", "[0.1, 1.0, 0.0]", "0.05");
    let msg = refused(&integ);
    assert!(
        msg.contains("tuning rules") && msg.contains("give [design] imc_s_tau_c_s"),
        "{msg}"
    );
    let tuned = integ
        + "[design]\nimc_s_tau_c_s = 0.2\nimc_s_fr_damping = 0.85\nimc_s_fr_time_constant_s = 0.2\n\
           inner_tau_f_s = 0.1\ninner_fr_tau_s = 0.1\nouter_tau_f_s = 0.1\nouter_fr_tau_s = 0.2\nls_i_target_ms = 1.4\n";
    assert!(Vehicle::from_toml(&tuned, "ok.toml").is_ok());
    // Missing field, wrong type, unknown field: the TOML message names it.
    let ok = with_model("[-106.2, 677.0]", "[1.0, 13.69, 416.7]", "0.05");
    for (text, want) in [
        (ok.replace("delay_s = 0.05\n", ""), "delay_s"),
        (
            ok.replace("speed_m_s = 18.0", "speed_m_s = \"fast\""),
            "speed_m_s",
        ),
        (ok.replace("[flight]", "[flight]\nwind = 3.0"), "wind"),
        (ok.replace("name = \"x\"", "name = \"a b\""), "name"),
        (
            ok.replace("envelope_m_s = [12.0, 25.0]", "envelope_m_s = [20.0, 25.0]"),
            "flight.speed_m_s",
        ),
        (
            ok + "[design]\nls_i_target_ms = 0.9\n",
            "design.ls_i_target_ms",
        ),
        (
            with_model("[-106.2, 677.0]", "[1.0, 13.69, 416.7]", "0.05")
                + "[airframe]\nstatic_margin = 0.1\niyy_kg_m2 = 0.02\n",
            "at most one of",
        ),
    ] {
        let msg = refused(&text);
        assert!(msg.contains(want), "{want:?} not in {msg}");
    }
    let e = Vehicle::from_file(Path::new("/nonexistent/vehicle.toml")).unwrap_err();
    assert!(matches!(e, VehicleError::Read { .. }));
    assert!(e.to_string().contains("/nonexistent/vehicle.toml"));
}

#[test]
fn a_model_outside_the_matchers_class_is_refused_with_the_field_and_writes_nothing() {
    // Issue 20: inside the class (short period 2-40 rad/s, damping up to
    // 1.5, trim speed 8-80 m/s, delay 0-0.2 s) the matcher chooses the
    // airframe and, where none realises the model, a command-path element;
    // outside it, it refuses before any work, naming the field and the range.
    let cache = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str, &[&str]); 4] = [
        // A 90 rad/s short period.
        (
            "[-600.0, 5000.0]",
            "[1.0, 60.0, 8100.0]",
            "0.02",
            &["short period is 90.000 rad/s", "[model] den", "2..40 rad/s"],
        ),
        // A 1 rad/s short period.
        (
            "[-2.0, 3.0]",
            "[1.0, 1.0, 1.0]",
            "0.05",
            &["short period is 1.000 rad/s", "2..40 rad/s"],
        ),
        // Damping 2.
        (
            "[-10.0, 60.0]",
            "[1.0, 40.0, 100.0]",
            "0.05",
            &["damping is 2.000", "up to 1.5"],
        ),
        // A 0.3 s delay.
        (
            "[-106.2, 677.0]",
            "[1.0, 13.69, 416.7]",
            "0.3",
            &["delay is 0.3 s", "[model] delay_s", "0..0.2 s"],
        ),
    ];
    for (num, den, delay, want) in cases {
        let v = Vehicle::from_toml(&with_model(num, den, delay), "x.toml").unwrap();
        let e = matched_aircraft_in(&v, cache.path()).unwrap_err();
        assert!(
            matches!(&e, VehicleError::Aircraft { source, .. }
                if matches!(**source, AircraftError::Implausible { .. })),
            "{num} / {den}: {e}"
        );
        let e = e.to_string();
        for w in want {
            assert!(e.contains(w), "{num} / {den} @ {delay}: want {w:?} in {e}");
        }
    }
    assert_eq!(std::fs::read_dir(cache.path()).unwrap().count(), 0);
    // And the library pipeline itself refuses before any JSBSim work.
    let fast = Vehicle::from_toml(
        &with_model("[-600.0, 5000.0]", "[1.0, 60.0, 8100.0]", "0.02"),
        "fast.toml",
    )
    .unwrap();
    let e = match_aircraft(&fast.match_spec(0).unwrap()).unwrap_err();
    assert!(matches!(e, AircraftError::Implausible { .. }), "{e}");
}

#[test]
fn match_aircraft_cli_refuses_a_bad_vehicle_with_exit_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, with_model("[1.0, 2.0, 3.0]", "[1.0, 13.69]", "0.05")).unwrap();
    let out = tmp.path().join("out");
    let o = util::bin()
        .args(["match-aircraft", "--vehicle"])
        .arg(&bad)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("improper") && err.contains("bad.toml"),
        "{err}"
    );
    assert!(!out.exists());
    // A model no wing matches: exit 2, the reason, nothing written.
    let fast = tmp.path().join("fast.toml");
    std::fs::write(
        &fast,
        with_model("[-600.0, 5000.0]", "[1.0, 60.0, 8100.0]", "0.02"),
    )
    .unwrap();
    let o = util::bin()
        .args(["match-aircraft", "--vehicle"])
        .arg(&fast)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("short period is 90.000 rad/s"), "{err}");
    assert!(!out.exists());
    // A missing file.
    let o = util::bin()
        .args([
            "match-aircraft",
            "--vehicle",
            "/nonexistent/v.toml",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/v.toml"));
}

#[test]
// Regression test from issue 11.
fn a_moved_binary_flies_the_paper_aircraft_from_its_embedded_copy() {
    use imcpitch::aircraft::store::{holds_paper_aircraft, paper_aircraft_root_in};
    let cache = tempfile::tempdir().unwrap();
    let root = paper_aircraft_root_in(cache.path()).unwrap();
    assert!(root.starts_with(cache.path()) && holds_paper_aircraft(&root));
    // Unpacked once: the second call returns the same entry.
    assert_eq!(paper_aircraft_root_in(cache.path()).unwrap(), root);
    for h in PlantHypothesis::ALL {
        let mut fdm = load_from(&root, h, DEFAULT_RATE_HZ).unwrap();
        let t = imcpitch::aircraft::trim(&mut fdm, 18.0, 0.0).unwrap();
        assert!(t.max_residual <= 1e-6);
    }
    // A folder without the aircraft: the error names the ways to give one.
    let empty = tempfile::tempdir().unwrap();
    let e = load_from(empty.path(), PlantHypothesis::Identified, DEFAULT_RATE_HZ).unwrap_err();
    assert!(matches!(e, AircraftError::Missing { .. }), "{e}");
    let msg = e.to_string();
    for w in [
        "imcwing-identified",
        "IMCPITCH_AIRCRAFT_ROOT",
        "match-aircraft --vehicle",
        "embedded",
    ] {
        assert!(msg.contains(w), "{w:?} not in {msg}");
    }
}

/// Every command that takes `--vehicle` (and a campaign's `vehicle =`)
/// refuses a bad vehicle with exit 2, the reason and the file, and writes
/// nothing: each refusal kind (an improper and an unstable model), a
/// missing field, a wrong type, a missing file.
#[test]
// Regression test from issue 11.
fn bad_vehicles_exit_2_with_the_reason_on_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let good = with_model("[-106.2, 677.0]", "[1.0, 13.69, 416.7]", "0.05");
    let cases: Vec<(&str, String, &[&str])> = vec![
        (
            "improper.toml",
            with_model("[1.0, 2.0, 3.0]", "[1.0, 13.69]", "0.05"),
            &["improper"],
        ),
        (
            "unstable.toml",
            with_model("[-106.2, 677.0]", "[1.0, -2.0, 416.7]", "0.05"),
            &["unstable"],
        ),
        (
            "missing.toml",
            good.replace("speed_m_s = 18.0\n", ""),
            &["speed_m_s"],
        ),
        (
            "wrongtype.toml",
            good.replace("delay_s = 0.05", "delay_s = \"fast\""),
            &["delay_s"],
        ),
    ];
    let mut files: Vec<(PathBuf, Vec<String>)> = cases
        .into_iter()
        .map(|(name, text, needles)| {
            let p = tmp.path().join(name);
            std::fs::write(&p, text).unwrap();
            let mut n: Vec<String> = needles.iter().map(|s| s.to_string()).collect();
            n.push(name.to_string());
            (p, n)
        })
        .collect();
    let absent = tmp.path().join("absent.toml");
    files.push((absent.clone(), vec!["absent.toml".to_string()]));
    let out = tmp.path().join("out");
    for (file, needles) in &files {
        let f = file.to_str().unwrap();
        let o = out.to_str().unwrap();
        let commands: Vec<Vec<&str>> = vec![
            vec!["design", "--vehicle", f, "--out", o],
            vec!["fly", "--plant", "linear", "--vehicle", f, "--out", o],
            vec!["compare", "--vehicle", f, "--out", o],
            vec!["trim", "--vehicle", f],
            vec!["linearize", "--vehicle", f],
        ];
        for args in commands {
            let r = util::bin().args(&args).output().unwrap();
            let err = String::from_utf8_lossy(&r.stderr);
            assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
            for n in needles {
                assert!(err.contains(n.as_str()), "{args:?}: {n:?} not in {err}");
            }
            assert!(!out.exists(), "{args:?} wrote {}", out.display());
        }
        // A campaign naming it (relative to the spec's folder).
        let spec = tmp.path().join("spec.toml");
        std::fs::write(
            &spec,
            format!(
                "name = \"v\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
                 plants = [\"linear\"]\nvehicle = \"{}\"\n[flight]\nscenario = \"small\"\n\
                 duration_s = 2.0\nautopilot_rate_hz = 200.0\n",
                file.file_name().unwrap().to_str().unwrap()
            ),
        )
        .unwrap();
        let r = util::bin()
            .args([
                "campaign",
                spec.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(
            r.status.code(),
            Some(2),
            "campaign {}: {err}",
            file.display()
        );
        for n in needles {
            assert!(err.contains(n.as_str()), "campaign: {n:?} not in {err}");
        }
        assert!(!out.exists(), "campaign wrote {}", out.display());
    }
}

/// Runs the binary, asserting success; its stdout and stderr.
fn run_ok(args: &[&str]) -> (String, String) {
    let o = util::bin().args(args).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{args:?}: {err}");
    (out, err)
}

/// The second RHP vehicle and the minimum-phase one flow through every
/// command: models -> linear -> design -> match-aircraft -> fly (its JSBSim
/// aircraft) -> a two-run campaign with margins (`vehicle =` and
/// `aircraft =` relative to the spec). The outputs carry the vehicle's rows
/// and no printed column. One match per vehicle (the slow step). The
/// minimum-phase vehicle flies IMC-s: the autopilot cannot realise the
/// inner-loop schemes' IMC form on its model ("no Q with a strictly proper,
/// delay-free internal model"; an open limitation of the autopilot).
#[test]
// Regression test from issue 11.
fn second_vehicles_flow_through_every_command() {
    for (file, scheme, plants) in [
        ("wing22-nmp.toml", "imc-i", vec!["identified", "physical"]),
        ("wing16-mp.toml", "imc-s", vec!["identified"]),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let v = vehicle_file(file);
        let vf = v.to_str().unwrap();
        let out = |sub: &str| tmp.path().join(sub).to_str().unwrap().to_string();
        // Table 1 and Table 2: the vehicle's rows, no printed column.
        run_ok(&["models", "--vehicle", vf, "--out", &out("t")]);
        run_ok(&["linear", "--vehicle", vf, "--out", &out("t")]);
        for t in ["table1.csv", "table2.csv", "table1.md", "table2.md"] {
            let text = std::fs::read_to_string(tmp.path().join("t").join(t)).unwrap();
            assert!(!text.contains("paper"), "{file} {t} has a printed column");
        }
        let t2 = std::fs::read_to_string(tmp.path().join("t/table2.csv")).unwrap();
        assert_eq!(
            t2.lines().count(),
            4,
            "{file}: IMC-s, IMC-i, LS-i (no PFCD)"
        );
        // design.json: the vehicle's model.
        run_ok(&["design", "--vehicle", vf, "--out", &out("d")]);
        let d: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(tmp.path().join("d/design.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(d["schemes"].as_array().unwrap().len(), 3, "{file}");
        // The matched aircraft, then a flight on each of its airframes.
        let ac = out("aircraft");
        run_ok(&["match-aircraft", "--vehicle", vf, "--out", &ac]);
        for plant in &plants {
            let (stdout, _) = run_ok(&[
                "fly",
                "--vehicle",
                vf,
                "--scheme",
                scheme,
                "--aircraft",
                &ac,
                "--plant",
                plant,
                "--scenario",
                "small",
                "--throttle",
                "hold-trim",
                "--out",
                &out("fly"),
            ]);
            assert!(stdout.contains("completed"), "{file} {plant}: {stdout}");
        }
        let (stdout, _) = run_ok(&["trim", "--vehicle", vf, "--aircraft", &ac]);
        let speed = Vehicle::from_file(&v).unwrap().flight().speed_m_s;
        assert!(stdout.contains(&format!("{speed:.3} m/s")), "{stdout}");
        // A two-run campaign with margins, the vehicle and its aircraft
        // named relative to the spec.
        std::fs::copy(&v, tmp.path().join("v.toml")).unwrap();
        let spec = tmp.path().join("c.toml");
        std::fs::write(
            &spec,
            format!(
                "name = \"chain\"\nseed = 5\nsampling = \"grid\"\nschemes = [\"{scheme}\"]\n\
                 plants = [\"linear\", \"identified\"]\nvehicle = \"v.toml\"\naircraft = \"aircraft\"\n\
                 [flight]\nscenario = \"small\"\nduration_s = 6.0\nautopilot_rate_hz = 200.0\n\
                 jsbsim_rate_hz = 1000.0\nthrottle = \"hold-trim\"\n[margins]\nenabled = true\n"
            ),
        )
        .unwrap();
        run_ok(&["campaign", spec.to_str().unwrap(), "--out", &out("c"), "-q"]);
        let mut rd = csv::Reader::from_path(tmp.path().join("c/runs.csv")).unwrap();
        let h = rd.headers().unwrap().clone();
        let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2, "{file}");
        let col =
            |r: &csv::StringRecord, n: &str| r[h.iter().position(|x| x == n).unwrap()].to_string();
        for r in &rows {
            assert_eq!(col(r, "status"), "ok", "{file}");
            assert_eq!(col(r, "speed_m_s").parse::<f64>().unwrap(), speed);
            let gm: f64 = col(r, "nl_gm_up_db").parse().unwrap();
            assert!(
                gm.is_finite() && gm > 0.0,
                "{file} {}: GM {gm}",
                col(r, "plant")
            );
        }
    }
}

/// A campaign of another vehicle flies that vehicle's nominal speed and
/// delay on the axes the spec leaves to their default, whether the vehicle
/// is a file (`vehicle =`, relative to the spec) or inline (`[vehicle]`).
/// Regression: the runs were expanded from the spec before the vehicle's
/// nominal values were put in, so they flew the paper's 18 m/s and 0.0632 s.
#[test]
// Regression test from issue 11.
fn a_campaign_of_another_vehicle_flies_its_nominal_speed_and_delay() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(vehicle_file("wing22-nmp.toml")).unwrap();
    std::fs::write(tmp.path().join("v.toml"), &text).unwrap();
    let head = "name = \"nominal\"\nseed = 2\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
                plants = [\"linear\"]\n";
    let flight = "[flight]\nscenario = \"small\"\nduration_s = 2.0\nautopilot_rate_hz = 200.0\n";
    // The inline form: the vehicle file's tables under [vehicle].
    let inline: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .map(|l| {
            if let Some(t) = l.strip_prefix('[') {
                format!("[vehicle.{t}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let inline = inline.replacen("name =", "[vehicle]\nname =", 1);
    for (name, spec) in [
        ("file", format!("{head}vehicle = \"v.toml\"\n{flight}")),
        ("inline", format!("{head}{flight}{inline}")),
    ] {
        let p = tmp.path().join(format!("{name}.toml"));
        std::fs::write(&p, spec).unwrap();
        let out = tmp.path().join(format!("out-{name}"));
        let o = util::bin()
            .args([
                "campaign",
                p.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "-q",
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let mut rd = csv::Reader::from_path(out.join("runs.csv")).unwrap();
        let h = rd.headers().unwrap().clone();
        let r = rd.records().next().unwrap().unwrap();
        let col = |n: &str| {
            r[h.iter().position(|x| x == n).unwrap()]
                .parse::<f64>()
                .unwrap()
        };
        assert_eq!(col("speed_m_s"), 22.0, "{name}");
        assert_eq!(col("delay_s"), 0.045, "{name}");
        assert_eq!(
            r[h.iter().position(|x| x == "status").unwrap()].to_string(),
            "ok"
        );
    }
}

/// Issue 21, item 10: a vehicle with extreme but finite coefficients hung
/// every command (`--check` included): the root finder's balancing never
/// converged past f64's range. Refused now by validation, naming the
/// field, at once; and `campaign --check` of a spec naming such a vehicle
/// exits 2 within seconds; an endless vehicle file (`/dev/zero`) is read no
/// further than its limit.
#[test]
// Regression test from issue 21.
fn extreme_but_finite_coefficients_are_refused_naming_the_field() {
    let paper = std::fs::read_to_string(vehicle_file("zolotas2023.toml")).unwrap();
    let cases = [
        (
            "den = [1.0, 13.69, 416.7]",
            "den = [1e-200, 13.69, 416.7]",
            "model.den",
        ),
        (
            "den = [1.0, 13.69, 416.7]",
            "den = [1.0, 13.69, 1e200]",
            "model.den",
        ),
        (
            "num = [-106.2, 677.0]",
            "num = [1e-200, 677.0]",
            "model.num",
        ),
    ];
    for (from, to, field) in cases {
        let text = paper.replace(from, to);
        assert_ne!(text, paper);
        let (tx, rx) = std::sync::mpsc::channel();
        let t = text.clone();
        std::thread::spawn(move || {
            let _ = tx.send(
                Vehicle::from_toml(&t, "x.toml")
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
            );
        });
        let r = rx
            .recv_timeout(std::time::Duration::from_secs(20))
            .unwrap_or_else(|_| panic!("{to}: validation did not return in 20 s"));
        let e = r.expect_err(to);
        assert!(e.contains(field) && e.contains("imply a"), "{to}: {e}");
    }
    // Through the binary: campaign --check and design refuse it quickly.
    let tmp = tempfile::tempdir().unwrap();
    let v = tmp.path().join("x.toml");
    std::fs::write(&v, paper.replace(cases[0].0, cases[0].1)).unwrap();
    let spec = tmp.path().join("c.toml");
    std::fs::write(
        &spec,
        "name = \"x\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"linear\"]\n\
         vehicle = \"x.toml\"\n[flight]\nscenario = \"small\"\n",
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_imcpitch");
    let t0 = std::time::Instant::now();
    let o = Command::new(bin)
        .args(["campaign", spec.to_str().unwrap(), "--check"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("model.den"));
    if Path::new("/dev/zero").exists() {
        let o = Command::new(bin)
            .args(["design", "--vehicle", "/dev/zero", "--out"])
            .arg(tmp.path().join("d"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("/dev/zero") && stderr.contains("bytes"),
            "{stderr}"
        );
    }
    assert!(t0.elapsed().as_secs() < 20);
}
