//! Issue 14: existing JSBSim aircraft of the catalogue as vehicles. The
//! catalogue is found from the build (jsbsim-sys's source package), the
//! vehicles of `vehicles/` trim and linearise, their derived design models
//! fit the aircraft within the stated tolerance with the stated sign, and
//! the error cases (unknown name, missing property, failed trim, no pitch
//! response) are reported, never panicking, with nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

use imcpitch::aircraft::catalogue::{catalogue_root, models_in};
use imcpitch::aircraft::AircraftError;
use imcpitch::vehicle::derive::{derive, derived_vehicle_toml, Derivation, Structure, TIE_FACTOR};
use imcpitch::vehicle::{Vehicle, VehicleError, VehicleSpec};

/// The derived model's fit tolerance: the matched wing's (1 dB, 5 deg).
const FIT_DB: f64 = 1.0;
const FIT_DEG: f64 = 5.0;

fn vehicle_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name)
}

fn spec(text: &str) -> VehicleSpec {
    VehicleSpec::from_toml(text, "<test>", None).unwrap()
}

fn aircraft_error(e: &VehicleError) -> &AircraftError {
    match e {
        VehicleError::Existing { source, .. } => source,
        other => panic!("expected an [aircraft] error, got {other}"),
    }
}

/// Derives a vehicle of `vehicles/`, checks what every derivation must
/// give, and returns it.
fn derived(file: &str) -> Derivation {
    let spec = VehicleSpec::from_file(&vehicle_file(file)).unwrap();
    let d = derive(&spec).unwrap_or_else(|e| panic!("{file}: {e}"));
    let op = &d.operating_point;
    eprintln!(
        "{file}: trim {:?} ({} it, residual {:.2e}); model {:?}/{:?} delay {:.5} s; \
         fit {:.3} dB {:.3} deg over {:.3}..{:.3}; sign {}; rates {} / {} Hz",
        op.trim.method,
        op.trim.iterations,
        op.trim.max_residual,
        d.derived.model.num_descending(),
        d.derived.model.den_descending(),
        d.derived.model.delay_s(),
        d.derived.fit.band.worst_db,
        d.derived.fit.band.worst_deg,
        d.derived.fit.band.band_rad_s.0,
        d.derived.fit.band.band_rad_s.1,
        d.derived.command_sign,
        d.derived.rates.integration_hz,
        d.derived.rates.autopilot_hz
    );
    // Every structure was fitted, and the one chosen is the rule's: served,
    // its error within the tie factor of the best served one, and no served
    // candidate with fewer parameters within it; its row is the model.
    let c = &d.derived.candidates;
    assert_eq!(
        c.iter().map(|f| f.structure).collect::<Vec<_>>(),
        Structure::ALL.to_vec(),
        "{file}"
    );
    for f in c {
        eprintln!(
            "{file}: {:<24} {:.3} dB {:.3} deg e {:.3} {}",
            f.structure.name(),
            f.worst_db,
            f.worst_deg,
            f.normalised_error,
            f.refused.as_deref().unwrap_or("served")
        );
    }
    let chosen = c
        .iter()
        .find(|f| f.structure == d.derived.structure)
        .unwrap();
    assert!(chosen.refused.is_none(), "{file}: {chosen:?}");
    let best = c
        .iter()
        .filter(|f| f.refused.is_none())
        .map(|f| f.normalised_error)
        .fold(f64::INFINITY, f64::min);
    assert!(
        chosen.normalised_error <= TIE_FACTOR * best,
        "{file}: {c:?}"
    );
    assert!(
        !c.iter().any(|f| f.refused.is_none()
            && f.normalised_error <= TIE_FACTOR * best
            && f.structure.parameters() < chosen.structure.parameters()),
        "{file}: {c:?}"
    );
    assert_eq!(
        chosen.num_descending,
        d.derived.model.num_descending(),
        "{file}"
    );
    assert_eq!(
        chosen.den_descending,
        d.derived.model.den_descending(),
        "{file}"
    );
    assert_eq!(chosen.delay_s, d.derived.model.delay_s(), "{file}");
    // The trim converged to the trim's tolerance (1e-6 SI).
    assert!(op.trim.max_residual <= 1e-6, "{file}: {:?}", op.trim);
    assert_eq!(op.trim.speed_m_s, spec.flight.speed_m_s);
    // The fit meets the matched wing's tolerance over its band.
    let fit = &d.derived.fit.band;
    assert!(
        fit.worst_db <= FIT_DB && fit.worst_deg <= FIT_DEG,
        "{file}: fit {:.3} dB, {:.3} deg",
        fit.worst_db,
        fit.worst_deg
    );
    // A conventional elevator: positive command, nose down; the derived
    // model is the negated linearisation, with a positive gain.
    assert_eq!(d.derived.command_sign, -1.0, "{file}");
    assert!(op.pitch.gain < 0.0 && op.qdot_per_command < 0.0, "{file}");
    assert!(
        d.derived.model.transfer_function().dc_gain() > 0.0,
        "{file}"
    );
    // The rates follow the rule: the hold's phase and the integrator's
    // loss per cycle are inside their bounds.
    let r = &d.derived.rates;
    assert!(
        r.hold_phase_deg <= 3.0 && r.integration_phase_per_cycle_deg <= 0.1,
        "{r:?}"
    );
    let k = r.integration_hz / r.autopilot_hz;
    assert_eq!(k, k.round(), "{r:?}");
    // The file written reads back as a vehicle with the same model, sign
    // and rates.
    let text = derived_vehicle_toml(&spec, &d);
    let v = Vehicle::from_toml(&text, "<derived>").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(v.model(), &d.derived.model);
    let a = v.aircraft().unwrap();
    assert_eq!(a.command_sign, -1.0);
    assert_eq!(a.integration_hz, Some(r.integration_hz));
    assert_eq!(a.autopilot_hz, Some(r.autopilot_hz));
    // The vehicle beside its own derived model: the mismatch is the fit.
    let both = VehicleSpec::from_toml(&text, "<derived>", None).unwrap();
    let again = derive(&both).unwrap();
    // The file's model carries the hold's T/2 beside the fitted delay: the
    // magnitude error is the fit's, the phase error at most the fit's plus
    // w T/2 at the top of the band.
    let g = again.given_model.unwrap();
    assert!((g.band.worst_db - fit.worst_db).abs() < 1e-9, "{g:?}");
    let hold_deg = (fit.band_rad_s.1 * d.derived.hold_delay_s).to_degrees();
    assert!(g.band.worst_deg <= fit.worst_deg + hold_deg + 1e-9, "{g:?}");
    assert!(g.band.worst_deg >= hold_deg - fit.worst_deg - 1e-9, "{g:?}");
    assert_eq!(d.derived.hold_delay_s, 0.5 / r.autopilot_hz);
    assert!(
        (d.derived.model.delay_s() - d.derived.fit_delay_s - d.derived.hold_delay_s).abs() < 1e-15
    );
    d
}

#[test]
fn the_catalogue_is_found_from_the_build() {
    let root = catalogue_root().unwrap();
    let names = models_in(&root).unwrap();
    for m in ["c172x", "DHC6", "T37"] {
        assert!(names.iter().any(|n| n == m), "{m} not in {names:?}");
    }
    assert!(root.join("engine").is_dir());
}

#[test]
fn c172x_trims_and_its_derived_model_fits() {
    let d = derived("c172x.toml");
    // A light single's short period: a few rad/s, well damped.
    let pm = &d.operating_point.pitch;
    assert!(
        (2.0..15.0).contains(&pm.omega_sp_rad_s) && pm.zeta_sp > 0.3,
        "{pm:?}"
    );
    // Its lateral axis is trimmed too: centred, its propeller rolls it at
    // about 0.5 rad/s^2; trimmed, it holds aileron against the torque at
    // a small bank, and all six accelerations are within the tolerance.
    let t = &d.operating_point.trim;
    let r = &t.residuals;
    assert!(t.max_residual <= 1e-6, "{t:?}");
    for a in [r.vdot_m_s2, r.pdot_rad_s2, r.rdot_rad_s2] {
        assert!(a.abs() <= 1e-6, "{r:?}");
    }
    assert!(
        t.lateral.aileron_norm.abs() > 0.02 && t.lateral.phi_rad.abs() < 1f64.to_radians(),
        "{:?}",
        t.lateral
    );
}

#[test]
fn the_c172xs_elevator_actuator_is_measured_with_the_fcs_running() {
    // Its file: `<actuator name="fcs/elevator-actuator">` with `<lag> 60`
    // and `<hysteresis_width> 0.05` (rad). FGLinearization bypasses both;
    // the measurement reads the lag (to 0.1 %: the actuator's Tustin
    // coefficients at the step), shows the hysteresis as dead time and
    // measures its band on the return ramp: 0.05 rad exactly as the file
    // has it (measured 0.04999; the command-unit band is 0.05 rad over the
    // positive-side scale of 23 deg per unit, 0.1246).
    // Before the executive's step was set ahead of the model load, the
    // lag read 511 rad/s (JSBSim's default 1/120 s coefficients).
    let d = derived("c172x.toml");
    let s = d
        .operating_point
        .surface
        .expect("c172x has fcs/elevator-pos-rad");
    let c = s.lag_rad_s.expect("a lag");
    assert!((c / 60.0 - 1.0).abs() < 1e-3, "{c}");
    assert!(s.dead_time_s > 0.0, "{s:?}");
    assert!((s.hysteresis_rad - 0.05).abs() < 2e-4, "{s:?}");
    let per_unit_rad = 23f64.to_radians();
    assert!(
        (s.hysteresis_norm - 0.05 / per_unit_rad).abs() < 5e-4,
        "{s:?}"
    );
    // The lag is in the model fitted (the fitted delay took it: about
    // 1/60 s less the lag's phase the second order absorbs).
    assert!(d.derived.fit_delay_s > 0.005, "{}", d.derived.fit_delay_s);
    // Recorded in the vehicle file derive-model writes.
    let spec = VehicleSpec::from_file(&vehicle_file("c172x.toml")).unwrap();
    let text = derived_vehicle_toml(&spec, &d);
    let v = Vehicle::from_toml(&text, "<derived>").unwrap();
    assert_eq!(v.aircraft().unwrap().surface_lag_rad_s, Some(c));
    assert_eq!(
        v.aircraft().unwrap().surface_hysteresis_norm,
        Some(s.hysteresis_norm)
    );
    // Issue 26: the surface's range, from the same file. The summer clips
    // trim + command at +-1 and scales it to -28..+23 deg (0.01745 rad
    // per deg); the actuator adds its 0.002 rad bias, trails the command by
    // half its 0.05 rad band (approached from the trim: up, the output is
    // the input less 0.025; down, plus 0.025) and clips at +-0.34 rad. So
    // the surface stops at a summed command of (0.34 + 0.025 - 0.002) /
    // (23 * 0.01745) = +0.90445 going up and -(0.34 + 0.025 + 0.002) /
    // (28 * 0.01745) = -0.75113 going down, inside the summer's +-1.
    let up = (0.34 + 0.025 - 0.002) / (23.0 * 0.01745);
    let down = -(0.34 + 0.025 + 0.002) / (28.0 * 0.01745);
    assert!((s.range_norm.1 - up).abs() < 1e-5, "{s:?} vs {up}");
    assert!((s.range_norm.0 - down).abs() < 1e-5, "{s:?} vs {down}");
    assert_eq!(
        v.aircraft().unwrap().surface_range_norm,
        Some([s.range_norm.0, s.range_norm.1])
    );
}

#[test]
fn dhc6_trims_and_its_derived_model_fits() {
    let d = derived("dhc6.toml");
    // Its elevator follows the command within a step (no actuator), and
    // back without a band.
    assert_eq!(d.operating_point.surface.and_then(|s| s.lag_rad_s), None);
    assert_eq!(
        d.operating_point.surface.map(|s| s.hysteresis_rad),
        Some(0.0)
    );
}

#[test]
fn t37_trims_and_its_derived_model_fits() {
    let d = derived("t37.toml");
    assert_eq!(d.operating_point.surface.and_then(|s| s.lag_rad_s), None);
    assert_eq!(
        d.operating_point.surface.map(|s| s.hysteresis_rad),
        Some(0.0)
    );
}

/// Issue 26: where only the FCS summer clips (trim + command at +-1, then
/// scaled to the surface: the T-37's -0.35/+0.30 rad, the c182's
/// -28/+23 deg, the T-6's +-30 deg), the measured range is +-1 to the
/// measurement's resolution.
#[test]
fn a_summer_clip_is_measured_as_the_surface_range() {
    for name in ["t37.toml", "c182.toml", "t6texan2.toml"] {
        let d = derived(name);
        let s = d.operating_point.surface.expect("a surface position");
        let (lo, hi) = s.range_norm;
        assert!(
            (lo + 1.0).abs() < 2e-6 && (hi - 1.0).abs() < 2e-6,
            "{name}: {:?}",
            s.range_norm
        );
    }
}

#[test]
fn an_unknown_catalogue_name_lists_the_close_names() {
    let s = spec(
        "name = \"x\"\n[aircraft]\njsbsim = \"c172\"\n[flight]\nspeed_m_s = 50.0\n\
         envelope_m_s = [30.0, 65.0]\n",
    );
    let e = derive(&s).unwrap_err();
    match aircraft_error(&e) {
        AircraftError::UnknownModel { name, close, .. } => {
            assert_eq!(name, "c172");
            assert!(close.iter().any(|c| c == "c172x"), "{close:?}");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("did you mean"), "{e}");
}

#[test]
fn a_pitch_command_that_does_not_exist_is_named() {
    let s = spec(
        "name = \"x\"\n[aircraft]\njsbsim = \"c172x\"\npitch_command = \"fcs/no-such-cmd\"\n\
         [flight]\nspeed_m_s = 50.0\nenvelope_m_s = [30.0, 65.0]\n",
    );
    let e = derive(&s).unwrap_err();
    assert!(
        matches!(aircraft_error(&e), AircraftError::NoPitchCommand { property, .. }
                 if property == "fcs/no-such-cmd"),
        "{e}"
    );
}

#[test]
fn a_pitch_command_q_does_not_respond_to_is_refused() {
    let s = spec(
        "name = \"x\"\n[aircraft]\njsbsim = \"c172x\"\npitch_command = \"fcs/speedbrake-cmd-norm\"\n\
         [flight]\nspeed_m_s = 50.0\nenvelope_m_s = [30.0, 65.0]\n",
    );
    let e = derive(&s).unwrap_err();
    assert!(
        matches!(aircraft_error(&e), AircraftError::NoPitchResponse { .. }),
        "{e}"
    );
}

#[test]
fn a_speed_where_the_trim_fails_is_named() {
    // 12 m/s is far below the c172x's stall speed (about 24 m/s).
    let s = spec(
        "name = \"x\"\n[aircraft]\njsbsim = \"c172x\"\n[flight]\nspeed_m_s = 12.0\n\
         envelope_m_s = [10.0, 65.0]\n",
    );
    let e = derive(&s).unwrap_err();
    match aircraft_error(&e) {
        AircraftError::TrimFailed { speed_m_s, .. } => assert_eq!(*speed_m_s, 12.0),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("12"), "{e}");
}

#[test]
fn the_aircraft_table_is_checked_field_by_field() {
    let base = "name = \"x\"\n[flight]\nspeed_m_s = 50.0\nenvelope_m_s = [30.0, 65.0]\n";
    let field_of = |extra: &str| match VehicleSpec::from_toml(&format!("{base}{extra}"), "f", None)
    {
        Err(VehicleError::Field { field, .. }) => field,
        other => panic!("{extra}: {other:?}"),
    };
    assert_eq!(field_of(""), "model");
    assert_eq!(
        field_of("[aircraft]\njsbsim = \"c172x\"\nroot = \"d\"\nmodel = \"m\"\n"),
        "aircraft.jsbsim"
    );
    assert_eq!(field_of("[aircraft]\nroot = \"d\"\n"), "aircraft.model");
    assert_eq!(field_of("[aircraft]\npitch_command = \"a\"\n"), "aircraft");
    assert_eq!(
        field_of("[aircraft]\njsbsim = \"c172x\"\ncommand_sign = 2.0\n"),
        "aircraft.command_sign"
    );
    assert_eq!(
        field_of("[aircraft]\njsbsim = \"c172x\"\nintegration_hz = 300.0\nautopilot_hz = 200.0\n"),
        "aircraft.integration_hz"
    );
    assert_eq!(
        field_of("[aircraft]\njsbsim = \"c172x\"\n[airframe]\nspan_m = 2.0\n"),
        "airframe"
    );
    // A misspelt field is refused, naming it.
    match VehicleSpec::from_toml(&format!("{base}[aircraft]\njsbsm = \"c172x\"\n"), "f", None) {
        Err(VehicleError::Parse { message, .. }) => assert!(message.contains("jsbsm"), "{message}"),
        other => panic!("{other:?}"),
    }
    // [aircraft] alone is a vehicle: its model is derived when it is read,
    // with the derived sign and rates (what `derive-model` writes).
    let v = Vehicle::from_toml(&format!("{base}[aircraft]\njsbsim = \"c172x\"\n"), "f").unwrap();
    let a = v.aircraft().unwrap();
    assert_eq!(a.command_sign, -1.0);
    assert!(a.integration_hz.is_some() && a.autopilot_hz.is_some());
    assert!(v.model().transfer_function().dc_gain() > 0.0);
    // A user folder is resolved against the vehicle file's folder.
    let s = VehicleSpec::from_toml(
        &format!("{base}[aircraft]\nroot = \"planes\"\nmodel = \"m\"\n"),
        "f",
        Some(Path::new("/some/dir")),
    )
    .unwrap();
    assert_eq!(
        s.aircraft.unwrap().source,
        imcpitch::vehicle::AircraftModelRef::User {
            root: PathBuf::from("/some/dir/planes"),
            model: "m".into()
        }
    );
}

#[test]
fn derive_model_writes_a_vehicle_and_errors_exit_2_writing_nothing() {
    let dir = std::env::temp_dir().join(format!("imcpitch-catalogue-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("c172x-derived.toml");
    let run = |vehicle: &Path| {
        Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args(["derive-model", "--no-rate-convergence", "--vehicle"])
            .arg(vehicle)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"x\"\n[aircraft]\njsbsim = \"c172\"\n[flight]\nspeed_m_s = 50.0\n\
         envelope_m_s = [30.0, 65.0]\n",
    )
    .unwrap();
    let o = run(&bad);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("c172x") && !err.contains("panicked"), "{err}");
    assert!(!out.exists());

    let o = run(&vehicle_file("c172x.toml"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("fit error") && stdout.contains("command sign"),
        "{stdout}"
    );
    let v = Vehicle::from_file(&out).unwrap();
    assert_eq!(v.aircraft().unwrap().command_sign, -1.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_relocated_binary_finds_the_catalogue_through_the_variable_or_says_how() {
    let root = catalogue_root().unwrap();
    let run = |value: &Path| {
        Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args(["derive-model", "--no-rate-convergence", "--vehicle"])
            .arg(vehicle_file("c172x.toml"))
            .env("IMCPITCH_JSBSIM_ROOT", value)
            .output()
            .unwrap()
    };
    let o = run(&root);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(Path::new("/nonexistent/jsbsim"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("IMCPITCH_JSBSIM_ROOT=/nonexistent/jsbsim") && err.contains("source package"),
        "{err}"
    );
}

/// `trim` and `linearize` on a vehicle with `[aircraft]` trim and
/// linearise its existing aircraft at the vehicle's altitude (they tried to
/// build a matched wing for it before, and failed); `linearize` gives the
/// mismatch of the vehicle's model behind the autopilot hold, which for a
/// derived model is its fit error; a physical hypothesis or a wing folder
/// is refused with exit 2.
#[test]
fn trim_and_linearize_work_on_an_existing_aircraft() {
    let t37 = vehicle_file("t37.toml");
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args(args)
            .arg("--vehicle")
            .arg(&t37)
            .output()
            .unwrap()
    };
    let o = run(&["trim", "--speed", "95"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("T37 at 3000.0 m")
            && out.contains("95.000 m/s")
            && out.contains("pitch trim")
            && out.contains(
                "(fcs/pitch-trim-cmd-norm; the autopilot's fcs/elevator-cmd-norm adds to it)"
            ),
        "{out}"
    );
    let o = run(&["linearize"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = out
        .lines()
        .find(|l| l.starts_with("model vs JSBSim"))
        .unwrap_or_else(|| panic!("{out}"));
    let worst: Vec<f64> = line
        .split("worst ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    // worst dB, its frequency, worst deg, its frequency.
    let d = derived("t37.toml");
    assert!(
        (worst[0] - d.derived.fit.band.worst_db).abs() < 2e-3
            && (worst[2] - d.derived.fit.band.worst_deg).abs() < 2e-3,
        "{line} vs the fit {:?}",
        d.derived.fit.band
    );
    for bad in [
        &["trim", "--plant", "physical"][..],
        &["linearize", "--aircraft", "/tmp"][..],
    ] {
        let o = run(bad);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {err}");
        assert!(err.contains("T37") && !err.contains("panicked"), "{err}");
    }
}

/// Issue 26, item 2: `derive-model` chooses the JSBSim rate by the
/// convergence of the margins it measures. On the T-6 (the rule's 200 Hz)
/// the delay margin at the model's delay climbs to its linearisation's
/// sampled-data boundary as the rate doubles and the upper gain margin
/// (with 50 ms added) closes its gap to the prediction by about half at
/// each doubling (JSBSim's explicit integration, first order in the step:
/// what `d_ls_*` showed as nonlinearity at 200 Hz); the chosen rate and
/// the table are written into the vehicle file.
#[test]
fn derive_model_chooses_the_jsbsim_rate_by_the_margins_convergence() {
    let dir = std::env::temp_dir().join(format!("imcpitch-rates-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("t6-derived.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .args(["derive-model", "--vehicle"])
        .arg(vehicle_file("t6texan2.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    // "#    200 Hz: DM a / b s (prediction c / d), GM e / f dB (prediction g / h), t s"
    let rows: Vec<(f64, [f64; 8])> = text
        .lines()
        .filter(|l| l.starts_with("# ") && l.contains(" Hz: DM "))
        .map(|l| {
            let nums: Vec<f64> = l
                .replace(['(', ')', ',', ':', '/'], " ")
                .split_whitespace()
                .filter_map(|w| w.parse::<f64>().ok())
                .collect();
            let mut v = [0.0; 8];
            v.copy_from_slice(&nums[1..9]);
            (nums[0], v)
        })
        .collect();
    assert!(rows.len() >= 3, "{text}");
    for w in rows.windows(2) {
        assert_eq!(w[1].0, 2.0 * w[0].0, "{text}");
    }
    // DM at the model's delay: the gap to the prediction shrinks below
    // 1 ms from over 4 ms at 200 Hz.
    let dm_gap = |r: &[f64; 8]| (r[0] - r[2]).abs();
    assert!(dm_gap(&rows[0].1) > 4e-3, "{text}");
    assert!(dm_gap(&rows.last().unwrap().1) < 1e-3, "{text}");
    // GM with 50 ms added: each doubling halves its gap, within 0.35..0.65.
    let gm_gap = |r: &[f64; 8]| r[7] - r[5];
    for w in rows.windows(2) {
        let q = gm_gap(&w[1].1) / gm_gap(&w[0].1);
        assert!((0.35..0.65).contains(&q), "ratio {q}: {text}");
    }
    let v = Vehicle::from_file(&out).unwrap();
    let chosen = v.aircraft().unwrap().integration_hz.unwrap();
    assert!(rows.iter().any(|(hz, _)| *hz == chosen), "{chosen}: {text}");
    assert!(chosen > 200.0, "{chosen}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The glider's linearisation (differences through the initial conditions)
/// against JSBSim's `FGLinearization` on the T-37 at 110 m/s, where both
/// exist: the short period's frequency, damping and zero and the gain.
/// The short period's frequency, damping and zero agree within 1 %
/// (measured 0.29 %, 0.13 %, 0.56 %: the differences keep neither the
/// propeller nor the altitude state); the gain within 0.2 % (measured
/// 0.03 %). The gain differed by 1.5 % until the differences repeated
/// each evaluation until the accelerations repeat: JSBSim takes alpha-dot
/// (the T-37's tables have alpha-dot terms) from the pass before, so each
/// perturbed command had been evaluated with the previous one's alpha-dot.
#[test]
fn the_linearisation_by_differences_agrees_with_fglinearization_on_the_t37() {
    use imcpitch::aircraft::catalogue::catalogue_model;
    use imcpitch::aircraft::existing::ExistingAircraft;
    use imcpitch::aircraft::{linearize_pitch_by_differences, linearize_pitch_command};
    let ex = ExistingAircraft {
        location: catalogue_model("T37").unwrap(),
        pitch_command: "fcs/elevator-cmd-norm".into(),
    };
    let mut fdm = ex.load(500.0).unwrap();
    ex.trim(&mut fdm, 110.0, 3000.0, (70.0, 170.0)).unwrap();
    let fg = linearize_pitch_command(&mut fdm, &ex.pitch_command).unwrap();
    let by = linearize_pitch_by_differences(&mut fdm, &ex.pitch_command).unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let e = [
        rel(by.omega_sp_rad_s, fg.omega_sp_rad_s),
        rel(by.zeta_sp, fg.zeta_sp),
        rel(by.zero_rad_s, fg.zero_rad_s),
        rel(by.gain, fg.gain),
    ];
    eprintln!(
        "T37: w_sp {:.5} / {:.5}, zeta {:.5} / {:.5}, zero {:.5} / {:.5}, gain {:.5} / {:.5}: {e:?}",
        by.omega_sp_rad_s, fg.omega_sp_rad_s, by.zeta_sp, fg.zeta_sp, by.zero_rad_s,
        fg.zero_rad_s, by.gain, fg.gain
    );
    for ((what, err), tol) in ["w_sp", "zeta_sp", "zero", "gain"]
        .iter()
        .zip(e)
        .zip([1e-2, 1e-2, 1e-2, 2e-3])
    {
        assert!(err < tol, "{what}: {err:.2e}");
    }
}

/// Issue 20, item 5: three classes of the catalogue beyond the shipped
/// vehicles, each at its cruise point of `aircraft::cruise` - a glider
/// (steady glide, linearised by differences), an airliner at Mach 0.72, a
/// jet trainer at Mach 0.8 - trimmed, derived within the fit tolerance,
/// and IMC-i's nominal margins measured in the nonlinear loop at the
/// derived rates (nl against the prediction on the aircraft's
/// linearisation: -5.1 %, -1.8 %, -0.2 %, a finding about the aircraft, not
/// held here; the probes' referee on each linearisation is in
/// `margins::every_tested_catalogue_aircraft_...`).
#[test]
fn a_glider_an_airliner_and_a_jet_trainer_are_served_at_cruise() {
    use imcpitch::aircraft::cruise::CruisePoint;
    use imcpitch::experiment::catalogue::run_point;
    for model in ["SGS", "fokker100", "T38"] {
        let p = CruisePoint::of(model).unwrap();
        let r = run_point(p, p.speed_m_s);
        eprintln!("{r:?}");
        assert_eq!(r.failure, None, "{model}");
        assert!(
            r.fit_error.0 <= FIT_DB && r.fit_error.1 <= FIT_DEG,
            "{model}: fit {:?}",
            r.fit_error
        );
        assert_eq!(r.margins_status, "measured", "{model}");
        assert!(
            r.dm_s.1.is_finite() && r.dm_s.1 > 0.0,
            "{model}: {:?}",
            r.dm_s
        );
        assert!(
            r.dm_s.0.is_finite() && r.dm_s.0 > 0.0,
            "{model}: {:?}",
            r.dm_s
        );
        // A glider descends at its lift-to-drag ratio; the others fly level.
        if p.class == imcpitch::aircraft::cruise::CatalogueClass::Glider {
            assert!(
                (-0.1..-0.02).contains(&r.gamma_rad),
                "{model}: {}",
                r.gamma_rad
            );
        } else {
            assert_eq!(r.gamma_rad, 0.0, "{model}");
        }
    }
}

/// Piston engines are leaned after every `RunIC` (`fdm::mixture`): the
/// B17's four engines at its 7620 m cruise give no power at full rich
/// (a fuel-air ratio of 0.24, beyond JSBSim's mixture efficiency table)
/// and a positive one leaned; the c310's own mixture control keeps its
/// command at full rich; turbine and electric engines are not touched.
#[test]
fn piston_engines_are_leaned_for_the_altitude_after_every_run_ic() {
    use imcpitch::aircraft::catalogue::catalogue_model;
    use imcpitch::aircraft::existing::ExistingAircraft;
    use imcpitch::fdm::mixture::leaned_mixture;
    let load = |model: &str| {
        let a = ExistingAircraft {
            location: catalogue_model(model).unwrap(),
            pitch_command: "fcs/elevator-cmd-norm".into(),
        };
        a.load(120.0).unwrap()
    };
    let at = |fdm: &mut imcpitch::fdm::Fdm, alt_m: f64, speed_m_s: f64| {
        fdm.set_by_name("ic/h-sl-ft", alt_m).unwrap();
        fdm.set_by_name("ic/vt-fps", speed_m_s).unwrap();
        for i in 0..4 {
            fdm.set_by_name(&format!("fcs/throttle-cmd-norm[{i}]"), 1.0)
                .unwrap();
        }
        fdm.run_ic().unwrap();
        fdm.propulsion_steady_state().unwrap();
    };
    let mut b17 = load("B17");
    assert_eq!(b17.lean_piston_engines().unwrap(), 4);
    at(&mut b17, 7620.0, 81.4);
    let m = leaned_mixture(b17.get_by_name("atmosphere/P-psf").unwrap());
    assert!((0.40..0.45).contains(&m), "{m}");
    for i in 0..4 {
        let cmd = b17
            .get_by_name(&format!("fcs/mixture-cmd-norm[{i}]"))
            .unwrap();
        assert_eq!(cmd, m, "engine {i}");
        let hp = b17
            .get_by_name(&format!("propulsion/engine[{i}]/power-hp"))
            .unwrap();
        assert!(hp > 100.0, "engine {i}: {hp} hp leaned");
    }
    // The same engines at full rich: no power.
    let mut rich = load("B17");
    at(&mut rich, 7620.0, 81.4);
    for i in 0..4 {
        rich.set_by_name(&format!("fcs/mixture-cmd-norm[{i}]"), 1.0)
            .unwrap();
    }
    rich.propulsion_steady_state().unwrap();
    let hp = rich.get_by_name("propulsion/engine[0]/power-hp").unwrap();
    assert!(hp < 0.0, "{hp} hp at full rich");
    // The c310 controls its own mixture; the T-37's turbines have none.
    assert_eq!(load("c310").lean_piston_engines().unwrap(), 0);
    assert_eq!(load("T37").lean_piston_engines().unwrap(), 0);
}

/// The C130's engines are `turbine_engine`s driving propellers, which
/// JSBSim 1.3.3 turns with the turbine's thrust taken as power (a few rpm,
/// no thrust): the load refuses it naming the engine file and the reason;
/// the catalogue's turboprops (`turboprop_engine`, or a turbine with a
/// `direct` thruster) load.
#[test]
fn a_turbine_driving_a_propeller_is_refused_naming_the_engine() {
    use imcpitch::aircraft::catalogue::catalogue_model;
    use imcpitch::aircraft::existing::ExistingAircraft;
    let load = |model: &str| {
        ExistingAircraft {
            location: catalogue_model(model).unwrap(),
            pitch_command: "fcs/elevator-cmd-norm".into(),
        }
        .load(120.0)
    };
    let e = load("C130").unwrap_err();
    assert!(
        matches!(e, AircraftError::EngineModel { engine: 0, .. }),
        "{e}"
    );
    let text = e.to_string();
    for want in [
        "C130",
        "t56.xml",
        "t56_prop.xml",
        "turbine_engine driving a propeller",
    ] {
        assert!(text.contains(want), "{want} not in: {text}");
    }
    for ok in ["DHC6", "OV10", "fokker50"] {
        load(ok).unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}

fn catalogue_aircraft(model: &str) -> imcpitch::aircraft::existing::ExistingAircraft {
    imcpitch::aircraft::existing::ExistingAircraft {
        location: imcpitch::aircraft::catalogue::catalogue_model(model).unwrap(),
        pitch_command: "fcs/elevator-cmd-norm".into(),
    }
}

/// A model with a retractable gear is loaded gear up (command and
/// position), as it cruises; a fixed gear is left down. With the gear down
/// the c310's drag at its 97.7 m/s cruise is more than its engines give.
#[test]
fn a_retractable_gear_is_up_and_a_fixed_one_is_left_down() {
    use imcpitch::fdm::props;
    for (model, up) in [
        ("c310", true),
        ("A320", true),
        ("c172x", false),
        ("SGS", false),
    ] {
        let fdm = catalogue_aircraft(model).load(120.0).unwrap();
        for p in [props::GEAR_CMD_NORM, props::GEAR_POS_NORM] {
            let v = fdm.get_by_name(p).unwrap();
            assert_eq!(v, if up { 0.0 } else { 1.0 }, "{model}: {p}");
        }
    }
}

/// The propellers' steady state is the flight's equilibrium. JSBSim's own
/// marcher steps a propeller's rpm by 0.5 s, which on the c310's light
/// propellers oscillates instead of converging (its thrust at full
/// throttle at cruise was anything from 31 N to 1,800 N from one call to
/// the next); the shim marches on with a smaller step until the thrust is
/// still. Checked on the c310 at its cruise trim: the steady state does
/// not depend on where the march starts (a fine and a coarse blade before
/// it), its advance ratio is the one of its own rpm (`J = V / (n D)`, the
/// 84 in propeller), and one second of flight at the trim's controls
/// (1 kHz, nothing commanded) moves the rpm by less than 0.1 %: the trim's
/// thrust is the thrust the flight has.
#[test]
fn the_propellers_steady_state_is_the_flights_equilibrium() {
    let p = imcpitch::aircraft::cruise::CruisePoint::of("c310").unwrap();
    let a = catalogue_aircraft("c310");
    let mut fdm = a.load(1000.0).unwrap();
    let t = a
        .trim(&mut fdm, p.speed_m_s, p.altitude_m, p.envelope_m_s())
        .unwrap();
    // Level flight at cruise (with the gear up and the propellers settled).
    assert!(!t.glide, "{t:?}");
    assert!(t.max_residual <= 1e-6, "{t:?}");
    let rpm = |fdm: &imcpitch::fdm::Fdm| {
        fdm.get_by_name("propulsion/engine[0]/propeller-rpm")
            .unwrap()
            * 60.0
            / std::f64::consts::TAU
    };
    let thrust =
        |fdm: &imcpitch::fdm::Fdm| fdm.get_by_name("propulsion/engine[0]/thrust-lbs").unwrap();
    let (rpm0, thrust0) = (rpm(&fdm), thrust(&fdm));
    let j = fdm
        .get_by_name("propulsion/engine[0]/advance-ratio")
        .unwrap();
    let diameter_m = 84.0 * 0.0254;
    let j_own = p.speed_m_s / (rpm0 / 60.0 * diameter_m);
    assert!(
        (j - j_own).abs() < 0.02 * j_own,
        "J {j} against {j_own} at {rpm0} rpm"
    );
    // The same steady state from a fine and from a coarse blade.
    for blade_deg in [11.0, 27.0] {
        for i in 0..2 {
            fdm.set_by_name(&format!("propulsion/engine[{i}]/blade-angle"), blade_deg)
                .unwrap();
        }
        fdm.propulsion_steady_state().unwrap();
        let (r, f) = (rpm(&fdm), thrust(&fdm));
        assert!(
            (r - rpm0).abs() < 1e-3 * rpm0,
            "from {blade_deg} deg: {r} rpm against {rpm0}"
        );
        assert!(
            (f - thrust0).abs() < 1e-3 * thrust0.abs(),
            "from {blade_deg} deg: {f} N against {thrust0}"
        );
    }
    imcpitch::aircraft::set_trim_point(&mut fdm, &t).unwrap();
    fdm.step_n(1000).unwrap();
    let r = rpm(&fdm);
    assert!(
        (r - rpm0).abs() < 1e-3 * rpm0,
        "after 1 s: {r} rpm against {rpm0}"
    );
}

/// Where no throttle holds the speed level, an existing aircraft is trimmed
/// on the steady flight path at full throttle that holds it: the PA-28 at
/// its 63.8 m/s cruise at 1,524 m descends (its thrust at full throttle is
/// short), the F-104 at Mach 0.885 climbs (its afterburner, lit at the top
/// of the throttle, gives more than level flight needs, the military
/// thrust below it less). Without the option the same trims fail naming
/// the thrust; a model whose engines give no thrust (the P-51D, whose
/// throttle its own autothrottle system drives) is refused naming that.
#[test]
fn where_no_throttle_holds_the_speed_level_the_flight_path_at_full_throttle_does() {
    use imcpitch::aircraft::TrimOptions;
    for (model, climbs) in [("pa28", false), ("f104", true)] {
        let p = imcpitch::aircraft::cruise::CruisePoint::of(model).unwrap();
        let a = catalogue_aircraft(model);
        let mut fdm = a.load(200.0).unwrap();
        let t = a
            .trim(&mut fdm, p.speed_m_s, p.altitude_m, p.envelope_m_s())
            .unwrap();
        assert!(t.glide && t.throttle_norm == 1.0, "{model}: {t:?}");
        assert!(t.max_residual <= 1e-6, "{model}: {t:?}");
        assert_eq!(t.gamma_rad > 0.0, climbs, "{model}: {t:?}");
        assert!(
            t.gamma_rad.abs() > 0.01 && t.gamma_rad.abs() < 0.2,
            "{model}: {t:?}"
        );
        let opts = TrimOptions {
            envelope_m_s: p.envelope_m_s(),
            lateral: true,
            ..TrimOptions::default()
        };
        let e = a
            .trim_with(&mut fdm, p.speed_m_s, p.altitude_m, 0.0, &opts)
            .unwrap_err();
        assert!(
            matches!(e, AircraftError::TrimFailed { .. }),
            "{model}: {e}"
        );
    }
    let p = imcpitch::aircraft::cruise::CruisePoint::of("p51d").unwrap();
    let a = catalogue_aircraft("p51d");
    let mut fdm = a.load(200.0).unwrap();
    let e = a
        .trim(&mut fdm, p.speed_m_s, p.altitude_m, p.envelope_m_s())
        .unwrap_err();
    assert!(
        e.to_string().contains("give no thrust at full throttle"),
        "{e}"
    );
}
