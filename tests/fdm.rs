//! Integration tests of the JSBSim wrapper (`imcpitch::fdm`) on the sample
//! aircraft that ship in JSBSim 1.3.3's source package (`jsbsim_sys::SOURCE_ROOT`).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Barrier};

use imcpitch::fdm::{props, Fdm, FdmError, FdmPaths, TrimMode, M_PER_FT, M_S_PER_KT};

/// JSBSim's own tree: `aircraft/`, `engine/`, `systems/` with the samples.
fn jsbsim_root() -> &'static Path {
    Path::new(jsbsim_sys::SOURCE_ROOT)
}

const DT_S: f64 = 1.0 / 120.0;

/// The Cessna 172 sample at reset01 (100 kt, 4000 ft), engine running, initialised.
fn c172_at_reset01() -> Fdm {
    let mut fdm = Fdm::new(jsbsim_root()).expect("executive");
    fdm.load_model("c172x").expect("c172x loads");
    fdm.load_ic(Path::new("reset01.xml"))
        .expect("reset01 loads");
    fdm.set_dt(DT_S).unwrap();
    fdm.run_ic().unwrap();
    fdm.set_by_name(props::SET_RUNNING, -1.0).unwrap();
    fdm
}

#[test]
fn sample_aircraft_trims_and_flies_30_s() {
    let mut fdm = c172_at_reset01();
    // Full trim: the propeller's torque must be trimmed out with the aileron
    // too, or the untrimmed roll acceleration spirals the aircraft down.
    let trim = fdm.trim(TrimMode::Full).expect("c172x trims at 100 kt");
    // JSBSim's trim tolerance is 1e-3 ft/s^2 on the translational and 1e-4
    // rad/s^2 on the rotational accelerations (FGTrim defaults); the squared
    // sum in SI is then below 6 * (1e-3)^2 = 6e-6 < 1e-5.
    assert!(
        trim.cost < 1e-5,
        "trim cost {} {:?}",
        trim.cost,
        trim.residual
    );

    let alt = fdm.handle(props::H_SL_FT).unwrap();
    let vt = fdm.handle(props::VT_FPS).unwrap();
    let theta = fdm.handle(props::THETA_RAD).unwrap();
    let alt0 = fdm.get(&alt).unwrap();
    let vt0 = fdm.get(&vt).unwrap();
    // SI conversion: reset01 is 4000 ft and a true airspeed of 100 kt, which
    // the trim keeps (the handle hands them out in m and m/s).
    assert!((alt0 - 4000.0 * M_PER_FT).abs() < 1.0, "alt0 {alt0} m");
    assert!((vt0 - 100.0 * M_S_PER_KT).abs() < 0.1, "vt0 {vt0} m/s");

    fdm.step_n(3600).unwrap();
    let t = fdm.sim_time_s();
    assert!((t - 30.0).abs() < 1e-6, "t = {t}");
    // A trimmed aircraft in still air stays near its trim point: within 30 m of
    // altitude and 2 m/s of airspeed after 30 s (the phugoid excited by trim
    // residuals and the engine's spool-up is a few metres).
    let alt30 = fdm.get(&alt).unwrap();
    let vt30 = fdm.get(&vt).unwrap();
    let th30 = fdm.get(&theta).unwrap();
    assert!((alt30 - alt0).abs() < 30.0, "alt {alt0} -> {alt30} m");
    assert!((vt30 - vt0).abs() < 2.0, "vt {vt0} -> {vt30} m/s");
    assert!(th30.abs() < 0.2, "theta {th30} rad");
}

#[test]
fn handles_and_names_agree_in_si() {
    let fdm = c172_at_reset01();
    // The same quantity through two unit suffixes: ft vs m, deg vs rad.
    let h_ft = fdm.get_by_name("position/h-sl-ft").unwrap();
    let h_m = fdm.get_by_name("position/h-sl-meters").unwrap();
    assert!((h_ft - h_m).abs() < 1e-6, "{h_ft} vs {h_m}");
    let th_deg = fdm.get_by_name("attitude/theta-deg").unwrap();
    let th_rad = fdm.get_by_name("attitude/theta-rad").unwrap();
    assert!((th_deg - th_rad).abs() < 1e-12);
    let h = fdm.handle(props::H_SL_FT).unwrap();
    assert_eq!(fdm.get(&h).unwrap(), h_ft);
}

#[test]
fn every_property_constant_exists_and_converts() {
    let fdm = c172_at_reset01();
    for name in props::ALL {
        let h = fdm
            .handle(name)
            .unwrap_or_else(|e| panic!("props constant {name}: {e}"));
        fdm.get(&h).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// The empty `atmosphere/override` node made at load overrides nothing: at
/// 3,000 m the temperature and pressure are the standard atmosphere's
/// (troposphere: `T = 288.15 - 0.0065 h`, `p = 101325 (T / 288.15)^5.25588`,
/// with JSBSim's geopotential altitude), not zeros or the node's value.
#[test]
fn the_empty_atmosphere_override_overrides_nothing() {
    let mut fdm = c172_at_reset01();
    assert!(fdm.has_property(props::ATMOSPHERE_OVERRIDE));
    for h_m in [0.0, 3000.0] {
        fdm.set_by_name(props::IC_H_SL_FT, h_m).unwrap();
        fdm.run_ic().unwrap();
        fdm.step().unwrap();
        let h = fdm.get_by_name(props::H_SL_FT).unwrap();
        // Geopotential altitude, with the Earth radius of JSBSim's standard
        // atmosphere (6,356,766 m, the US 1976 standard's).
        let r0_m = 6_356_766.0;
        let hg = h * r0_m / (r0_m + h);
        let t_k = 288.15 - 0.0065 * hg;
        let p_pa = 101_325.0 * (t_k / 288.15).powf(5.25588);
        let t = fdm.get_by_name(props::TEMPERATURE_R).unwrap();
        let p = fdm.get_by_name(props::PRESSURE_PSF).unwrap();
        assert!(
            (t - t_k).abs() < 0.01,
            "T at {h} m: {t} K, standard {t_k} K"
        );
        assert!(
            (p - p_pa).abs() / p_pa < 1e-4,
            "p at {h} m: {p} Pa, standard {p_pa} Pa"
        );
    }
}

#[test]
fn set_through_handle_round_trips_in_si() {
    let mut fdm = c172_at_reset01();
    let de = fdm.handle(props::ELEVATOR_CMD_NORM).unwrap();
    fdm.set(&de, -0.25).unwrap();
    assert_eq!(fdm.get(&de).unwrap(), -0.25);
    let vt_ic = fdm.handle(props::IC_VT_FPS).unwrap();
    fdm.set(&vt_ic, 40.0).unwrap(); // m/s
    let raw_fps = fdm.get_by_name("ic/vt-fps").unwrap(); // also SI
    assert!((raw_fps - 40.0).abs() < 1e-9);
    assert!((fdm.get_by_name("ic/vt-kts").unwrap() - 40.0).abs() < 1e-9);
}

#[test]
fn accelerations_without_advancing_time() {
    let mut fdm = c172_at_reset01();
    fdm.trim(TrimMode::Longitudinal).unwrap();
    let t0 = fdm.sim_time_s();
    let a = fdm.accelerations().unwrap();
    assert_eq!(fdm.sim_time_s(), t0, "evaluation must not advance time");
    // At the trim point the longitudinal accelerations vanish (JSBSim's trim
    // tolerances, see above).
    assert!(a.udot_m_s2.abs() < 1e-2, "{a:?}");
    assert!(a.wdot_m_s2.abs() < 1e-2, "{a:?}");
    assert!(a.qdot_rad_s2.abs() < 1e-3, "{a:?}");
    // Full-down elevator gives a strong nose-down pitch acceleration.
    fdm.set_by_name(props::ELEVATOR_CMD_NORM, 1.0).unwrap();
    let b = fdm.accelerations().unwrap();
    assert!(b.qdot_rad_s2 < -0.5, "{b:?}");
}

#[test]
fn propulsion_steady_state_follows_the_throttle() {
    let mut fdm = c172_at_reset01();
    fdm.trim(TrimMode::Full).unwrap();
    let thrust = fdm.handle("propulsion/engine/thrust-lbs").unwrap();
    let t0 = fdm.sim_time_s();
    let f_trim = fdm.get(&thrust).unwrap();
    fdm.set_by_name(props::THROTTLE_CMD_NORM, 1.0).unwrap();
    fdm.propulsion_steady_state().unwrap();
    let f_full = fdm.get(&thrust).unwrap();
    assert_eq!(fdm.sim_time_s(), t0, "no time advance");
    // Full throttle at 100 kt gives clearly more thrust (N) than the trim setting.
    assert!(f_full > f_trim * 1.2, "thrust {f_trim} N -> {f_full} N");
    // The extra thrust accelerates the aircraft: udot ~ (F_full - F_trim) / m
    // (thrust line close to the x axis; 20 % margin for the small angles).
    let m = fdm.get_by_name(props::MASS_SLUGS).unwrap(); // kg
    let a = fdm.accelerations().unwrap();
    let expected = (f_full - f_trim) / m;
    assert!(
        (a.udot_m_s2 - expected).abs() < 0.2 * expected,
        "{a:?}, expected {expected}"
    );
}

#[test]
fn linearization_has_names_units_and_si_matrices() {
    let mut fdm = c172_at_reset01();
    fdm.trim(TrimMode::Longitudinal).unwrap();
    let lin = fdm.linearize().unwrap();
    let nx = lin.state_names.len();
    assert_eq!(lin.a.shape(), (nx, nx));
    assert_eq!(lin.b.shape(), (nx, lin.input_names.len()));
    let vt = lin.state_index("Vt").unwrap();
    assert_eq!(lin.state_units[vt], "m/s");
    // x0's airspeed equals the property, in m/s.
    let vt_prop = fdm.get_by_name(props::VT_FPS).unwrap();
    assert!((lin.x0[vt] - vt_prop).abs() < 1e-6);
    // Short-period sanity: dq/dalpha < 0 (static stability) and dq/dq < 0 (damping).
    let (al, q) = (
        lin.state_index("Alpha").unwrap(),
        lin.state_index("Q").unwrap(),
    );
    assert!(lin.a[(q, al)] < 0.0, "Mα = {}", lin.a[(q, al)]);
    assert!(lin.a[(q, q)] < 0.0, "Mq = {}", lin.a[(q, q)]);
    let de = lin.input_index("DeCmd").unwrap();
    assert!(lin.b[(q, de)].abs() > 0.0);
}

#[test]
fn missing_aircraft_is_an_error_and_the_executive_stays_usable() {
    let mut fdm = Fdm::new(jsbsim_root()).unwrap();
    let err = fdm.load_model("no_such_plane").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, FdmError::ModelLoad { .. }), "{err:?}");
    assert!(msg.contains("no_such_plane"), "{msg}");
    // Process and executive healthy: the same Fdm loads a real model.
    fdm.load_model("c172x").unwrap();
    fdm.run_ic().unwrap();
    fdm.step_n(10).unwrap();
}

fn temp_root(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("imcpitch-fdm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("aircraft")).unwrap();
    dir
}

#[test]
fn malformed_xml_is_an_error_with_the_file() {
    let root = temp_root("malformed");
    let dir = root.join("aircraft/broken");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("broken.xml"),
        "<?xml version=\"1.0\"?>\n<fdm_config name=\"broken\" version=\"2.0\">\n  <metrics>\n</fdm_config>\n",
    )
    .unwrap();
    let mut paths = FdmPaths::new(&root);
    paths.engine = jsbsim_root().join("engine");
    paths.systems = jsbsim_root().join("systems");
    let mut fdm = Fdm::with_paths(&paths).unwrap();
    let err = fdm.load_model("broken").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, FdmError::ModelLoad { .. }), "{err:?}");
    assert!(msg.contains("broken"), "{msg}");
    // JSBSim's parser message reaches the error (expat reports the mismatch).
    assert!(
        msg.to_lowercase().contains("mismatched") || msg.contains("line"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&root);
    // The process stays healthy.
    let mut ok = c172_at_reset01();
    ok.step().unwrap();
}

#[test]
fn unknown_property_is_an_error() {
    let mut fdm = c172_at_reset01();
    let name = "velocities/warp-factor";
    for err in [
        fdm.handle(name).unwrap_err(),
        fdm.get_by_name(name).unwrap_err(),
        fdm.set_by_name(name, 1.0).unwrap_err(),
    ] {
        assert!(
            matches!(&err, FdmError::UnknownProperty(n) if n == name),
            "{err:?}"
        );
        assert!(err.to_string().contains(name));
    }
    assert!(!fdm.has_property(name));
    assert!(fdm.has_property(props::THETA_RAD));
    fdm.step().unwrap();
}

#[test]
fn read_only_property_is_an_error() {
    let mut fdm = c172_at_reset01();
    let err = fdm.set_by_name(props::SIM_TIME_SEC, 5.0).unwrap_err();
    assert!(
        matches!(&err, FdmError::ReadOnly(n) if n == props::SIM_TIME_SEC),
        "{err:?}"
    );
}

#[test]
fn stale_handle_is_an_error() {
    let a = c172_at_reset01();
    let b = c172_at_reset01();
    let h = a.handle(props::THETA_RAD).unwrap();
    assert!(matches!(b.get(&h), Err(FdmError::StaleHandle(_))));
}

#[test]
fn failed_trim_is_an_error_and_the_process_stays_healthy() {
    let mut fdm = Fdm::new(jsbsim_root()).unwrap();
    fdm.load_model("c172x").unwrap();
    fdm.load_ic(Path::new("reset01.xml")).unwrap();
    // 15 kt is far below the C172's stall speed (about 50 kt): no level trim.
    fdm.set_by_name("ic/vc-kts", 15.0 * M_S_PER_KT).unwrap();
    fdm.run_ic().unwrap();
    let err = fdm.trim(TrimMode::Longitudinal).unwrap_err();
    match &err {
        FdmError::TrimFailed { cost, .. } => assert!(*cost > 1e-4, "{err}"),
        other => panic!("expected TrimFailed, got {other:?}"),
    }
    assert!(err.to_string().contains("trim"), "{err}");
    let mut ok = c172_at_reset01();
    ok.trim(TrimMode::Longitudinal).unwrap();
}

#[test]
fn log_is_captured_not_printed() {
    let mut fdm = Fdm::new(jsbsim_root()).unwrap();
    let _ = fdm.load_model("no_such_plane");
    let log = fdm.drain_log();
    assert!(!log.is_empty(), "JSBSim's messages are kept in the Fdm");
    assert!(fdm.drain_log().is_empty(), "drained");
}

/// Resident set size in bytes (Linux).
fn rss_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = s.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

fn fly_once() {
    let mut fdm = Fdm::new(jsbsim_root()).unwrap();
    fdm.load_model("c172x").unwrap();
    fdm.load_ic(Path::new("reset01.xml")).unwrap();
    fdm.run_ic().unwrap();
    let th = fdm.handle(props::THETA_RAD).unwrap();
    // One second of flight at 120 Hz.
    for _ in 0..120 {
        fdm.step().unwrap();
        let _ = fdm.get(&th).unwrap();
    }
}

/// Child process body of `thousand_create_fly_drop_cycles_do_not_leak` (alone
/// in its process, so that other tests' allocations do not blur RSS).
#[test]
#[ignore = "run by thousand_create_fly_drop_cycles_do_not_leak in a fresh process"]
fn child_leak_cycles() {
    if std::env::var_os("IMCPITCH_FDM_CHILD").is_none() {
        return;
    }
    // Warm up the allocator and JSBSim's one-time state.
    for _ in 0..50 {
        fly_once();
    }
    // Footprint of one live instance, to put the tolerance in proportion.
    let before_live = rss_bytes();
    let live: Vec<Fdm> = (0..10)
        .map(|_| {
            let mut f = Fdm::new(jsbsim_root()).unwrap();
            f.load_model("c172x").unwrap();
            f
        })
        .collect();
    let per_instance = rss_bytes().saturating_sub(before_live) / 10;
    drop(live);

    let start = rss_bytes();
    for _ in 0..1000 {
        fly_once();
    }
    let end = rss_bytes();
    let growth = end.saturating_sub(start);
    // 1 MiB over 1000 cycles: a leak of 1 KiB per cycle (about 0.25 % of one
    // c172x instance, ~0.4 MiB) fails; allocator noise in a quiet process is
    // a few pages.
    let tolerance: u64 = 1024 * 1024;
    println!(
        "RSS over 1000 cycles: {start} -> {end} B (growth {growth} B); \
         one live c172x ~ {per_instance} B; tolerance {tolerance} B"
    );
    assert!(growth <= tolerance, "RSS grew {growth} B over 1000 cycles");
}

#[test]
fn thousand_create_fly_drop_cycles_do_not_leak() {
    run_child("child_leak_cycles");
}

/// Runs one `#[ignore]`d child test of this binary in a fresh process.
fn run_child(name: &str) {
    let exe = std::env::current_exe().unwrap();
    // The test's name in the harness: its path below the crate root.
    let module = module_path!().split_once("::").map_or("", |(_, m)| m);
    let full = format!("{module}::{name}");
    let out = std::process::Command::new(exe)
        .args([
            full.as_str(),
            "--exact",
            "--ignored",
            "--test-threads=1",
            "--nocapture",
        ])
        .env("IMCPITCH_FDM_CHILD", "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success() && stdout.contains("1 passed"),
        "child {name} failed: {}\n{}",
        stdout,
        String::from_utf8_lossy(&out.stderr)
    );
}

/// One deterministic flight: trim, then 10 s with an elevator doublet,
/// recording (theta, q, altitude, airspeed) bit patterns at every step.
fn traced_flight() -> Vec<u64> {
    let mut fdm = c172_at_reset01();
    fdm.trim(TrimMode::Full).unwrap();
    let hs = [
        props::THETA_RAD,
        props::Q_RAD_SEC,
        props::H_SL_FT,
        props::VT_FPS,
    ]
    .map(|n| fdm.handle(n).unwrap());
    let de = fdm.handle(props::ELEVATOR_CMD_NORM).unwrap();
    let de0 = fdm.get(&de).unwrap();
    let mut trace = Vec::with_capacity(1200 * 4);
    for k in 0..1200 {
        let cmd = match k {
            120..=179 => de0 - 0.1,
            180..=239 => de0 + 0.1,
            _ => de0,
        };
        fdm.set(&de, cmd).unwrap();
        fdm.step().unwrap();
        for h in &hs {
            trace.push(fdm.get(h).unwrap().to_bits());
        }
    }
    trace
}

#[test]
fn eight_threads_are_bit_identical_to_a_serial_flight() {
    let serial = traced_flight();
    let barrier = Arc::new(Barrier::new(8));
    let traces: Vec<Vec<u64>> = (0..8)
        .map(|_| {
            let b = Arc::clone(&barrier);
            std::thread::spawn(move || {
                b.wait(); // all start (and create their executives) together
                traced_flight()
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|t| t.join().expect("thread"))
        .collect();
    for (i, t) in traces.iter().enumerate() {
        assert!(t == &serial, "thread {i} differs from the serial flight");
    }
}

/// Child process body of `concurrent_first_creation_is_safe`: the very first
/// executives of this process are created by 8 threads at the same instant.
#[test]
#[ignore = "run by concurrent_first_creation_is_safe in a fresh process"]
fn child_concurrent_first_creation() {
    if std::env::var_os("IMCPITCH_FDM_CHILD").is_none() {
        return;
    }
    let barrier = Arc::new(Barrier::new(8));
    let traces: Vec<Vec<u64>> = (0..8)
        .map(|_| {
            let b = Arc::clone(&barrier);
            std::thread::spawn(move || {
                b.wait();
                traced_flight()
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|t| t.join().expect("thread"))
        .collect();
    let serial = traced_flight();
    for t in &traces {
        assert!(t == &serial);
    }
}

#[test]
fn concurrent_first_creation_is_safe() {
    // A fresh process each time, so that no executive exists before the 8
    // threads race; three processes, three races.
    for _ in 0..3 {
        run_child("child_concurrent_first_creation");
    }
}

/// Issue 21, item 10: a model nested deeper than JSBSim's recursion can
/// take (it aborted the process, exit 134, no message) is refused before
/// JSBSim reads it, naming the file; every aircraft of JSBSim's catalogue
/// (and the files it names) nests far below the limit, so none is refused.
#[test]
// Regression test from issue 21.
fn deeply_nested_aircraft_xml_is_refused_before_jsbsim_reads_it() {
    use imcpitch::fdm::files::{check_model_files, model_files, xml_depth, MAX_XML_DEPTH};
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("aircraft/deep");
    std::fs::create_dir_all(&model).unwrap();
    let n = 200_000;
    let text = format!(
        "<?xml version=\"1.0\"?>\n<fdm_config name=\"deep\" version=\"2.0\">{}{}</fdm_config>\n",
        "<a>".repeat(n),
        "</a>".repeat(n)
    );
    std::fs::write(model.join("deep.xml"), text).unwrap();
    for d in ["engine", "systems"] {
        std::fs::create_dir_all(tmp.path().join(d)).unwrap();
    }
    let mut fdm = Fdm::new(tmp.path()).unwrap();
    let e = fdm.load_model("deep").unwrap_err().to_string();
    assert!(
        e.contains("deep.xml") && e.contains(&format!("at most {MAX_XML_DEPTH}")),
        "{e}"
    );
    // The catalogue: every model checks, and its deepest file is shallow.
    let paths = FdmPaths::new(jsbsim_root());
    let mut deepest = 0;
    let mut checked = 0;
    for entry in std::fs::read_dir(jsbsim_root().join("aircraft")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().to_string();
        if !jsbsim_root()
            .join("aircraft")
            .join(&name)
            .join(format!("{name}.xml"))
            .is_file()
        {
            continue;
        }
        check_model_files(&paths, &name).unwrap_or_else(|e| panic!("{name}: {e}"));
        for f in model_files(&paths, &name).unwrap() {
            if f.extension().is_some_and(|x| x == "xml") {
                let t = String::from_utf8_lossy(&std::fs::read(&f).unwrap()).to_string();
                deepest = deepest.max(xml_depth(&t));
            }
        }
        checked += 1;
    }
    assert!(checked > 20, "{checked} catalogue models");
    assert!(deepest < 32, "the catalogue nests {deepest} deep");
}

/// Issue 21, item 9: the files of an existing aircraft are all of its
/// files: its folder, and the engine, propeller and systems files it names
/// from JSBSim's shared folders (c172x: eng_io320, prop_75in2f,
/// GNCUtilities...), so that an edited propeller file changes the
/// campaign's provenance.
#[test]
// Regression test from issue 21.
fn an_existing_aircraft_lists_its_engine_propeller_and_systems_files() {
    let paths = FdmPaths::new(jsbsim_root());
    let files = imcpitch::fdm::files::model_files(&paths, "c172x").unwrap();
    let has = |p: &str| files.iter().any(|f| f.ends_with(p));
    assert!(has("aircraft/c172x/c172x.xml"), "{files:?}");
    assert!(
        has("engine/eng_io320.xml") && has("engine/prop_75in2f.xml"),
        "{files:?}"
    );
    assert!(has("systems/GNCUtilities.xml"), "{files:?}");
}

#[test]
fn the_fused_step_and_the_batched_read_are_the_separate_calls_to_the_bit() {
    // Two copies of the same aircraft: one driven by set + step and read
    // field by field, the other by set_and_step and get_many. A varying
    // elevator command for 240 steps; every reading and the state agree bit
    // for bit, step by step.
    let mut a = c172_at_reset01();
    let mut b = c172_at_reset01();
    let names = [
        props::Q_RAD_SEC,
        props::THETA_RAD,
        props::VT_FPS,
        props::ALPHA_RAD,
        props::H_AGL_FT,
        props::W_FPS,
    ];
    let ha: Vec<_> = names.iter().map(|n| a.handle(n).unwrap()).collect();
    let hb: Vec<_> = names.iter().map(|n| b.handle(n).unwrap()).collect();
    let (ea, eb) = (
        a.handle(props::ELEVATOR_CMD_NORM).unwrap(),
        b.handle(props::ELEVATOR_CMD_NORM).unwrap(),
    );
    for k in 0..240 {
        let u = 0.2 * (0.05 * k as f64).sin();
        a.set(&ea, u).unwrap();
        a.step().unwrap();
        b.set_and_step(&eb, u).unwrap();
        let one: Vec<f64> = ha.iter().map(|h| a.get(h).unwrap()).collect();
        let many = b
            .get_many([&hb[0], &hb[1], &hb[2], &hb[3], &hb[4], &hb[5]])
            .unwrap();
        for (i, (x, y)) in one.iter().zip(many).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "step {k}, {}", names[i]);
        }
    }
    assert_eq!(a.sim_time_s().to_bits(), b.sim_time_s().to_bits());
}

#[test]
fn the_fused_step_refuses_what_set_refuses_and_runs_nothing() {
    let mut fdm = c172_at_reset01();
    let t0 = fdm.sim_time_s();
    let clock = fdm.handle(props::SIM_TIME_SEC).unwrap();
    let err = fdm.set_and_step(&clock, 5.0).unwrap_err();
    assert!(
        matches!(&err, FdmError::ReadOnly(n) if n == props::SIM_TIME_SEC),
        "{err:?}"
    );
    let elevator = fdm.handle(props::ELEVATOR_CMD_NORM).unwrap();
    let err = fdm.set_and_step(&elevator, f64::NAN).unwrap_err();
    assert!(matches!(err, FdmError::Invalid(_)), "{err:?}");
    assert_eq!(fdm.sim_time_s(), t0, "a refused write must not step");
    // A handle of another executive, alone or among good ones.
    let other = c172_at_reset01();
    let foreign = other.handle(props::THETA_RAD).unwrap();
    assert!(matches!(
        fdm.set_and_step(&other.handle(props::ELEVATOR_CMD_NORM).unwrap(), 0.0),
        Err(FdmError::StaleHandle(_))
    ));
    let q = fdm.handle(props::Q_RAD_SEC).unwrap();
    assert!(matches!(
        fdm.get_many([&q, &foreign]),
        Err(FdmError::StaleHandle(n)) if n == props::THETA_RAD
    ));
    assert_eq!(fdm.sim_time_s(), t0);
    fdm.set_and_step(&elevator, 0.0).unwrap();
    assert!(fdm.sim_time_s() > t0);
}
