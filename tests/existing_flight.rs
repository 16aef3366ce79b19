//! Issue 14, item 4: an existing JSBSim aircraft of the catalogue flown as
//! the plant `aircraft` through the one flight assembly, beside its own
//! linearisation (`linearised-aircraft`): the schemes designed from the
//! derived model, the command sign applied in the flown command path.

use std::path::{Path, PathBuf};
use std::process::Command;

use imcpitch::design::Scheme;
use imcpitch::flight::{
    run_flight, Atmosphere, FlightResult, FlightSetup, PlantKind, Reference, ScenarioKind,
    SetupOptions, ThrottleMode,
};
use imcpitch::vehicle::Vehicle;

fn vehicle(name: &str) -> Vehicle {
    let f: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name);
    Vehicle::from_file(&f).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn setup(v: &Vehicle, scheme: Scheme, plant: PlantKind, step_rad: f64) -> FlightSetup<'_> {
    let mut scenario = ScenarioKind::Small.scenario();
    scenario.reference = Reference::Step {
        amplitude_rad: step_rad,
        t_s: 0.0,
    };
    FlightSetup {
        vehicle: v,
        aircraft: None,
        scheme,
        plant,
        scenario,
        options: SetupOptions {
            throttle: ThrottleMode::HoldTrim,
            ..SetupOptions::for_vehicle(v)
        },
    }
}

fn fly(v: &Vehicle, scheme: Scheme, plant: PlantKind, step_rad: f64) -> FlightResult {
    run_flight(&setup(v, scheme, plant, step_rad))
        .unwrap_or_else(|e| panic!("{} {scheme} {plant}: {e}", v.name()))
}

/// RMS of the difference of the two pitch-angle traces, relative to the
/// step.
fn rms_gap(a: &FlightResult, b: &FlightResult, step_rad: f64) -> f64 {
    let (x, y) = (&a.trace.theta_rad, &b.trace.theta_rad);
    assert_eq!(x.len(), y.len());
    let s: f64 = x.iter().zip(y).map(|(p, q)| (p - q).powi(2)).sum();
    (s / x.len() as f64).sqrt() / step_rad
}

/// The small step on the nonlinear aircraft against the same step on its
/// linearisation at the same trim, at two amplitudes: `(gap at 0.05 rad,
/// gap at 0.01 rad)`, each relative to its step.
fn gaps(name: &str, scheme: Scheme) -> (f64, f64) {
    gaps_of(&vehicle(name), name, scheme)
}

/// [`gaps`] of a vehicle read already.
fn gaps_of(v: &Vehicle, name: &str, scheme: Scheme) -> (f64, f64) {
    let v = v.clone();
    let mut out = [0.0; 2];
    for (i, step) in [0.05, 0.01].into_iter().enumerate() {
        let nl = fly(&v, scheme, PlantKind::Aircraft, step);
        let lin = fly(&v, scheme, PlantKind::LinearisedAircraft, step);
        assert!(
            nl.trace.failure.is_none(),
            "{name} {scheme}: {:?}",
            nl.trace.failure
        );
        assert!(lin.trace.failure.is_none());
        // The step is tracked on both (sign applied: a wrong sign diverges).
        let end = |r: &FlightResult| *r.trace.theta_rad.last().unwrap() / step;
        assert!(
            (end(&lin) - 1.0).abs() < 0.05,
            "{name} {scheme} linearised: {}",
            end(&lin)
        );
        out[i] = rms_gap(&nl, &lin, step);
    }
    eprintln!(
        "{name} {scheme}: theta gap nonlinear - linearised {:.2} % of a 0.05 rad step, {:.2} % of a 0.01 rad step",
        100.0 * out[0],
        100.0 * out[1]
    );
    (out[0], out[1])
}

/// The bound: the small step on the nonlinear aircraft within 2 %
/// RMS (of the step) of the same flight on its own linearisation.
const SMALL_STEP_GAP: f64 = 0.02;

#[test]
fn the_jet_trainer_and_the_twin_fly_the_small_step_like_their_linearisation() {
    // IMC-i, the paper's inner-loop scheme (measured: T-37 0.50 %, DHC-6
    // 1.52 % of a 0.05 rad step). IMC-s (2.31 %, 4.07 %) and LS-i (0.70 %,
    // 2.18 %) are reported in the note, not held to the bound: the
    // open-loop test below shows that the gap grows with the amplitude
    // (the aircraft's nonlinearity) and vanishes at small signal.
    for name in ["t37.toml", "dhc6.toml"] {
        let (big, _) = gaps(name, Scheme::ImcI);
        assert!(big < SMALL_STEP_GAP, "{name}: {:.2} %", 100.0 * big);
    }
}

/// The open-loop pitch-rate response to a command doublet of `amplitude`
/// (0.5 s each way, then 2 s free) on `plant`, sampled every plant step.
fn doublet_q(v: &Vehicle, plant: PlantKind, amplitude: f64) -> Vec<f64> {
    let s = setup(v, Scheme::ImcI, plant, 0.0);
    let mut built = s.build_plant().unwrap();
    let p = built.as_plant();
    p.reset(&Atmosphere::default()).unwrap();
    let dt = p.dt_s();
    let n = (3.0 / dt).round() as usize;
    let mut q = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * dt;
        let u = if t < 0.5 {
            amplitude
        } else if t < 1.0 {
            -amplitude
        } else {
            0.0
        };
        p.step(u).unwrap();
        q.push(p.measure().q_rad_s);
    }
    q
}

#[test]
fn the_t37_agrees_with_its_linearisation_at_small_signal_and_the_gap_grows_with_amplitude() {
    // The open-loop doublet's q on the nonlinear aircraft against its
    // linearisation, at two amplitudes a decade apart. Measured: 5.8 % RMS
    // of the linearised response at 0.02 and 1.2 % at 0.002: the gap
    // shrinks with the amplitude, so it is the aircraft's nonlinearity, and
    // FGLinearization is right at small signal (within the 2 %).
    let v = vehicle("t37.toml");
    let mut rel = Vec::new();
    for a in [0.02, 0.002] {
        let nl = doublet_q(&v, PlantKind::Aircraft, a);
        let lin = doublet_q(&v, PlantKind::LinearisedAircraft, a);
        let d: f64 = nl.iter().zip(&lin).map(|(x, y)| (x - y).powi(2)).sum();
        let r: f64 = lin.iter().map(|y| y * y).sum();
        rel.push((d / r).sqrt());
        eprintln!(
            "t37 open-loop doublet {a}: q gap {:.3} % RMS of the linearised response",
            100.0 * rel.last().unwrap()
        );
    }
    assert!(rel[1] < SMALL_STEP_GAP, "small-signal gap {rel:?}");
    assert!(
        rel[0] > 2.0 * rel[1],
        "the gap does not grow with the amplitude: {rel:?}"
    );
}

#[test]
fn a_four_run_campaign_of_the_t37_measures_its_margins_beside_the_prediction() {
    let out = std::env::temp_dir().join(format!("imcpitch-t37-campaign-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/t37.toml");
    let st = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .arg("campaign")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .arg("--no-progress")
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let mut rd = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let h = rd.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (status, nl_dm, ls_dm, nl_a, ls_a) = (
        col("margins_status"),
        col("nl_dm_s"),
        col("ls_dm_s"),
        col("nl_disk_alpha"),
        col("ls_disk_alpha"),
    );
    let mut n = 0;
    for r in rd.records() {
        let r = r.unwrap();
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        assert_eq!(&r[status], "measured", "{r:?}");
        let (dm, pred) = (f(nl_dm), f(ls_dm));
        eprintln!(
            "t37 run: nl DM {dm:.4} s vs ls {pred:.4} s; disk alpha {:.4} vs {:.4}",
            f(nl_a),
            f(ls_a)
        );
        // The delay margin within a tenth of the prediction (measured:
        // -7 % .. +3 %). The probes have no bias of their own here (on the
        // T-37's linearisation they find the exact boundary within 2e-5 s,
        // tests/margins.rs); the gap is the aircraft's nonlinearity at the
        // probes' amplitude (a 0.05 rad doublet): at 95 m/s it shrinks with
        // the amplitude (0.002 rad: DM -1.8 % / -0.8 %, disk -1.4 % /
        // -0.5 %), at 110 m/s it is the T-37's asymmetric elevator scale
        // (next test).
        assert!((dm / pred - 1.0).abs() < 0.1, "DM {dm} vs {pred}");
        assert!(f(nl_a).is_finite() && f(nl_a) > 0.0);
        n += 1;
    }
    assert_eq!(n, 4);
    // Sharded and merged: the same rows and the same summary (the vehicle
    // named relative to the spec, its nominal delay in the default axis).
    let run = |args: &[&std::ffi::OsStr]| {
        let o = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let shard = |k: usize| out.with_extension(format!("shard{k}"));
    for k in 0..2 {
        run(&[
            "campaign".as_ref(),
            spec.as_os_str(),
            "--shard".as_ref(),
            format!("{k}/2").as_ref(),
            "--out".as_ref(),
            shard(k).as_os_str(),
            "--no-progress".as_ref(),
        ]);
    }
    let merged = out.with_extension("merged");
    run(&[
        "merge".as_ref(),
        shard(0).as_os_str(),
        shard(1).as_os_str(),
        "--out".as_ref(),
        merged.as_os_str(),
    ]);
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert_eq!(read(&merged, "runs.csv"), read(&out, "runs.csv"));
    let body = |d: &Path| {
        read(d, "summary.md")
            .lines()
            .filter(|l| !l.contains("This session") && !l.contains("Merged from shards"))
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    assert_eq!(body(&merged), body(&out));
    assert!(
        read(&merged, "runs.csv").contains(",0.01,"),
        "the vehicle's nominal delay"
    );
    for d in [out.clone(), shard(0), shard(1), merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn the_aircraft_plant_needs_an_aircraft_and_refuses_mass_dispersions() {
    let bin = env!("CARGO_BIN_EXE_imcpitch");
    let out = std::env::temp_dir().join(format!("imcpitch-noaircraft-{}", std::process::id()));
    let st = Command::new(bin)
        .args(["fly", "--plant", "aircraft", "--scenario", "small", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("has no [aircraft]"), "{err}");
    assert!(!out.exists());
    // A mass dispersion on the existing aircraft: refused, nothing written.
    let spec = out.with_extension("toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"t37-mass\"\nseed = 1\nsampling = \"grid\"\nvehicle = {:?}\nschemes = [\"imc-i\"]\nplants = [\"aircraft\"]\n[flight]\nscenario = \"small\"\nduration_s = 4.0\nautopilot_rate_hz = 50.0\njsbsim_rate_hz = 500.0\n\
             [dispersions]\nmass_pct = {{ values = [5.0] }}\n",
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("vehicles/t37.toml")
                .display()
                .to_string()
        ),
    )
    .unwrap();
    let st = Command::new(bin)
        .arg("campaign")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&st.stderr);
    assert_eq!(st.status.code(), Some(2), "{err}");
    assert!(
        err.contains("dispersions.mass_pct") && err.contains("point masses"),
        "{err}"
    );
    assert!(!out.exists());
    let _ = std::fs::remove_file(&spec);
}

/// Copies the directory `from` into `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dest = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}

/// One run's margins as `runs.csv` holds them.
#[derive(Debug, Clone)]
struct MarginRow {
    scheme: String,
    speed_m_s: f64,
    status: String,
    nl_dm_s: f64,
    ls_dm_s: f64,
    nl_disk: f64,
    note: String,
}

/// The catalogue's `model` copied under `root` as a user model with the
/// one place `from` of its XML replaced by `to`, and the vehicle file
/// `root/<model>-edited.toml` flying it (its `[flight]` table `flight`).
fn edited_catalogue_copy(root: &Path, model: &str, from: &str, to: &str, flight: &str) -> PathBuf {
    let stock = imcpitch::aircraft::catalogue::catalogue_root()
        .unwrap()
        .join("aircraft")
        .join(model);
    let dir = root.join("aircraft").join(model);
    copy_dir(&stock, &dir);
    let xml = dir.join(format!("{model}.xml"));
    let text = std::fs::read_to_string(&xml).unwrap();
    assert_eq!(text.matches(from).count(), 1, "{model}: {from:?} moved");
    std::fs::write(&xml, text.replace(from, to)).unwrap();
    let file = root.join(format!("{model}-edited.toml"));
    std::fs::write(
        &file,
        format!(
            "name = \"{model}-edited\"\n[aircraft]\nroot = {:?}\nmodel = \"{model}\"\n[flight]\n{flight}",
            root.display().to_string()
        ),
    )
    .unwrap();
    file
}

/// Runs the campaign `spec` (its text, written as `dir/spec.toml`) into
/// `dir/result` and opens its `runs.csv`.
fn run_campaign(spec: &str, dir: &Path) -> csv::Reader<std::fs::File> {
    std::fs::create_dir_all(dir).unwrap();
    let file = dir.join("spec.toml");
    std::fs::write(&file, spec).unwrap();
    let out = dir.join("result");
    let o = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .arg("campaign")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("--no-progress")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    csv::Reader::from_path(out.join("runs.csv")).unwrap()
}

/// [`run_campaign`]'s runs' margins, in run order.
fn campaign_rows(spec: &str, dir: &Path) -> Vec<MarginRow> {
    let mut rd = run_campaign(spec, dir);
    let h = rd.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let c = [
        col("scheme"),
        col("speed_m_s"),
        col("margins_status"),
        col("nl_dm_s"),
        col("ls_dm_s"),
        col("nl_disk_alpha"),
        col("note"),
    ];
    rd.records()
        .map(|r| {
            let r = r.unwrap();
            let f = |i: usize| r[c[i]].parse::<f64>().unwrap();
            MarginRow {
                scheme: r[c[0]].to_owned(),
                speed_m_s: f(1),
                status: r[c[2]].to_owned(),
                nl_dm_s: f(3),
                ls_dm_s: f(4),
                nl_disk: f(5),
                note: r[c[6]].to_owned(),
            }
        })
        .collect()
}

/// Each run's delay-margin ratio `nl_dm_s / ls_dm_s` of [`campaign_rows`].
fn dm_ratios(spec: &str, dir: &Path) -> Vec<f64> {
    campaign_rows(spec, dir)
        .iter()
        .map(|r| r.nl_dm_s / r.ls_dm_s)
        .collect()
}

/// The text of `campaigns/NAME` with its vehicle (`../vehicles/FILE`,
/// relative to the spec) replaced by the file `vehicle`.
fn campaign_spec(name: &str, vehicle: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("campaigns").join(name)).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("vehicle = "))
        .unwrap()
        .to_owned();
    text.replace(
        &line,
        &format!("vehicle = {:?}", vehicle.display().to_string()),
    )
}

/// The nl/ls delay-margin ratios of IMC-i and LS-i at 110 m/s on the
/// T-37 vehicle file `vehicle` (the spec of `campaigns/t37.toml` reduced
/// to that speed).
fn dm_ratios_at_110(vehicle: &Path, out: &Path) -> Vec<f64> {
    let spec =
        campaign_spec("t37.toml", vehicle).replace("values = [95.0, 110.0]", "values = [110.0]");
    dm_ratios(&spec, out)
}

/// At 110 m/s the T-37 trims with its elevator command at +0.012, just
/// above the kink of its elevator's `aerosurface_scale` (-0.35 rad for a
/// command of -1, +0.30 for +1: 17 % more surface per unit below zero).
/// The linearisation sees the upper slope only; the probes' oscillation
/// crosses the kink and sees more gain, so the measured delay margin is
/// 7 % below the prediction (IMC-i and LS-i). The same aircraft with a
/// symmetric scale (a user model: the catalogue's T37 copied with -0.30)
/// measures within 3 % (-2.6 % and -0.9 %): the kink explains the gap.
#[test]
fn the_t37s_gap_at_110_m_s_is_its_asymmetric_elevator_scale() {
    let root = std::env::temp_dir().join(format!("imcpitch-t37-sym-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let sym = edited_catalogue_copy(
        &root,
        "T37",
        "<min>-0.35</min>\n                    <max>0.3</max>",
        "<min>-0.3</min>\n                    <max>0.3</max>",
        "speed_m_s = 110.0\nenvelope_m_s = [70.0, 170.0]\naltitude_m = 3000.0\n",
    );
    let stock_ratio = dm_ratios_at_110(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/t37.toml"),
        &root.join("stock"),
    );
    let sym_ratio = dm_ratios_at_110(&sym, &root.join("symmetric"));
    eprintln!("t37 at 110 m/s, DM nl/ls (IMC-i, LS-i): stock {stock_ratio:?}, symmetric elevator {sym_ratio:?}");
    for (a, b) in stock_ratio.iter().zip(&sym_ratio) {
        assert!((a - 1.0).abs() > 0.05, "stock gap {a}");
        assert!((b - 1.0).abs() < 0.035, "symmetric gap {b}");
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// The airspeed hold (throttle PI) on an existing aircraft's own engines:
/// the T-37's turbojets and the DHC-6's turboprops hold the trim speed
/// through a pitch step that bleeds it at trim throttle (measured at the
/// end of a 0.05 rad step: T-37 2.76 -> 0.48 m/s, DHC-6 1.79 -> 0.30 m/s).
/// A 0.2 rad step is beyond the T-37's thrust at 110 m/s (trim throttle
/// 0.92): the hold saturates and the speed still falls by 8.8 m/s.
#[test]
fn the_airspeed_hold_works_on_an_existing_aircrafts_engines() {
    const STEP_RAD: f64 = 0.05;
    for name in ["t37.toml", "dhc6.toml"] {
        let v = vehicle(name);
        let mut bleed = [0.0; 2];
        for (i, throttle) in [ThrottleMode::HoldTrim, ThrottleMode::airspeed_hold()]
            .into_iter()
            .enumerate()
        {
            let mut s = setup(&v, Scheme::ImcI, PlantKind::Aircraft, STEP_RAD);
            s.options.throttle = throttle;
            let r = run_flight(&s).unwrap();
            assert!(
                r.trace.failure.is_none(),
                "{name} {throttle:?}: {:?}",
                r.trace.failure
            );
            let v0 = r.trace.airspeed_m_s[0];
            bleed[i] = (r.trace.airspeed_m_s.last().unwrap() - v0).abs();
        }
        eprintln!(
            "{name}: airspeed change at the end of a {STEP_RAD} rad step: {:.3} m/s at trim throttle, {:.3} m/s with the airspeed hold",
            bleed[0], bleed[1]
        );
        assert!(bleed[1] < 0.5 * bleed[0], "{name}: {bleed:?}");
    }
}

/// The DHC-6's IMC-s delay margin measured in the nonlinear loop against
/// the sampled-data prediction at three probe amplitudes: 0.05 rad (the
/// default) reads 29 % above it, 0.01 rad 7 %, 0.002 rad 1.8 % (its phase
/// margin 71.9 against 71.6 deg, disk 1.029 against 1.040): the gap is the
/// Twin Otter's nonlinearity at the probe's amplitude (its crossover, 1.9
/// rad/s, is low and slow to settle), and it vanishes at small signal.
#[test]
fn the_dhc6s_imc_s_gap_shrinks_with_the_probe_amplitude() {
    let root = std::env::temp_dir().join(format!("imcpitch-dhc6-amp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let vehicle = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/dhc6.toml");
    let mut ratio = Vec::new();
    for a in [0.05, 0.002] {
        let spec = format!(
            "name = \"dhc6-amplitude\"\nseed = 1\nsampling = \"grid\"\nvehicle = {:?}\n\
             schemes = [\"imc-s\"]\nplants = [\"aircraft\"]\n[flight]\nscenario = \"small\"\n\
             duration_s = 10.0\nautopilot_rate_hz = 50.0\njsbsim_rate_hz = 200.0\n\
             throttle = \"hold-trim\"\n[margins]\nenabled = true\nprobe_step_rad = {a}\n",
            vehicle.display().to_string()
        );
        ratio.extend(dm_ratios(&spec, &root.join(format!("probe-{a}"))));
    }
    eprintln!("dhc6 IMC-s DM nl/ls at a 0.05 and a 0.002 rad probe: {ratio:?}");
    assert!(ratio[0] > 1.15, "{ratio:?}");
    assert!((ratio[1] - 1.0).abs() < 0.04, "{ratio:?}");
    let _ = std::fs::remove_dir_all(&root);
}

/// The c172x with its elevator actuator's hysteresis taken out: the
/// catalogue's c172x copied as a user model with `hysteresis_width` 0
/// (the lag, bias, asymmetric scale and limits kept), its model derived
/// on read.
fn c172x_without_hysteresis(root: &Path) -> Vehicle {
    Vehicle::from_file(&c172x_without_hysteresis_file(root)).unwrap()
}

/// [`c172x_without_hysteresis`]: the vehicle file it writes.
fn c172x_without_hysteresis_file(root: &Path) -> PathBuf {
    edited_catalogue_copy(
        root,
        "c172x",
        "<lag> 60 </lag>\n              <bias> 0.002 </bias>\n              <hysteresis_width> 0.05 </hysteresis_width>",
        "<lag> 60 </lag>\n              <bias> 0.002 </bias>",
        "speed_m_s = 50.0\nenvelope_m_s = [30.0, 65.0]\naltitude_m = 1000.0\n",
    )
}

/// The stock c172x does not fly the small step like its linearisation
/// (IMC-i: 7.1 % of a 0.05 rad step, 48 % of a 0.01 rad step) because its
/// elevator actuator has a 0.05 rad hysteresis, which no linear model
/// holds: the loop limit-cycles inside the band, and the gap grows as the
/// step shrinks (the opposite of a smooth nonlinearity, whose gap shrinks
/// with the amplitude: the T-37's). The same aircraft without it (a user
/// copy, everything else kept) flies within 0.16 % / 0.13 %, inside the
/// issue's 2 %. Both need the lateral trim: centred, the c172x's propeller
/// rolls it at 0.5 rad/s^2 and the bank reaches its pitch loop (before it:
/// stock 16 %, the copy 15 %).
#[test]
fn the_c172x_flies_like_its_linearisation_without_its_actuator_hysteresis() {
    let root = std::env::temp_dir().join(format!("imcpitch-c172x-nohyst-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let (stock, stock_small) = gaps("c172x.toml", Scheme::ImcI);
    let v = c172x_without_hysteresis(&root);
    let (clean, clean_small) = gaps_of(&v, "c172x without hysteresis", Scheme::ImcI);
    assert!(
        stock > 2.0 * SMALL_STEP_GAP && stock_small > 3.0 * stock,
        "stock c172x: {:.2} % of a 0.05 rad step, {:.2} % of a 0.01 rad step",
        100.0 * stock,
        100.0 * stock_small
    );
    assert!(
        clean.max(clean_small) < SMALL_STEP_GAP,
        "c172x without hysteresis: {:.2} % / {:.2} %",
        100.0 * clean,
        100.0 * clean_small
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// The 4-run campaign with margins on the twin and the light
/// single (the jet trainer's is above): IMC-i and LS-i at two speeds each,
/// margins measured in the nonlinear loop beside the sampled-data linear
/// prediction.
///
/// DHC-6 (`campaigns/dhc6.toml`, probes of 0.05 rad): at 80 m/s DM nl/ls
/// -4.1 % / -3.9 %; at 60 m/s -21 % / -16 %: amplitude, measured at the
/// same speed with the probe doublet at 0.01 rad -6.8 % / -7.2 % and at
/// 0.002 rad -2.0 % / -2.3 % (disk -3.0 % / +0.5 %).
///
/// c172x (`campaigns/c172x.toml`): the stock aircraft's runs complete, but
/// its actuator hysteresis makes its loops limit-cycle (previous test):
/// its probes read a limit cycle (before the hysteresis status: loop
/// unstable in the probe, or LS-i's DM 0.055 s against 0.139 s at 45 m/s,
/// flipping with the trim's last digits). The nominal probes' commands
/// oscillate by 0.19..0.29 peak to peak against its band of 0.1245, a
/// describing-function lag of 20..40 deg: every run is `hysteresis`, no
/// nonlinear margins. Without the hysteresis
/// (the user copy) the same campaign measures DM within -5.7 % .. +0.7 %
/// (45 m/s: -5.2 % / -5.7 %, 55 m/s: +0.1 % / +0.7 %); at 45 m/s with a
/// 0.002 rad probe -0.3 % / -1.2 % (amplitude).
#[test]
fn four_run_campaigns_of_the_twin_and_the_light_single_measure_their_margins() {
    let root = std::env::temp_dir().join(format!("imcpitch-campaigns4-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let check = |what: &str, rows: &[MarginRow], bound: f64| {
        assert_eq!(rows.len(), 4, "{what}: {rows:?}");
        for r in rows {
            let gap = r.nl_dm_s / r.ls_dm_s - 1.0;
            eprintln!(
                "{what} {} {} m/s: DM {:.4} vs {:.4} s ({:+.1} %), disk {:.3}",
                r.scheme,
                r.speed_m_s,
                r.nl_dm_s,
                r.ls_dm_s,
                100.0 * gap,
                r.nl_disk
            );
            assert_eq!(r.status, "measured", "{what}: {r:?}");
            assert!(r.nl_disk.is_finite() && r.nl_disk > 0.0, "{what}: {r:?}");
            assert!(gap.abs() < bound, "{what}: {r:?}");
        }
    };

    // DHC-6 at its default probe amplitude: 80 m/s within 10 %; the larger
    // gap at 60 m/s shrinks to the exact-boundary agreement as the probe
    // doublet shrinks.
    let dhc6 = campaign_rows(
        &campaign_spec("dhc6.toml", &manifest.join("vehicles/dhc6.toml")),
        &root.join("dhc6"),
    );
    let (slow, fast): (Vec<_>, Vec<_>) = dhc6.into_iter().partition(|r| r.speed_m_s < 70.0);
    assert_eq!((slow.len(), fast.len()), (2, 2));
    let ratio = |r: &MarginRow| r.nl_dm_s / r.ls_dm_s - 1.0;
    for r in &fast {
        assert!(ratio(r).abs() < 0.1, "dhc6: {r:?}");
    }
    let small = campaign_rows(
        &campaign_spec("dhc6.toml", &manifest.join("vehicles/dhc6.toml"))
            .replace("values = [60.0, 80.0]", "values = [60.0]")
            .replace("enabled = true", "enabled = true\nprobe_step_rad = 0.002"),
        &root.join("dhc6-small-probe"),
    );
    for (big, small) in slow.iter().zip(&small) {
        eprintln!(
            "dhc6 {} 60 m/s: DM nl/ls {:+.1} % at a 0.05 rad probe, {:+.1} % at 0.002 rad",
            big.scheme,
            100.0 * ratio(big),
            100.0 * ratio(small)
        );
        assert_eq!(big.scheme, small.scheme);
        assert!(ratio(big) < -0.1, "dhc6: {big:?}");
        assert!(ratio(small).abs() < 0.035, "dhc6: {small:?}");
    }
    check("dhc6", &[fast, small].concat(), 0.1);

    // c172x: the stock aircraft completes, every run is a limit cycle
    // through its hysteresis (no nonlinear margins, the lag named);
    // without it, it measures like its linearisation.
    let stock = campaign_rows(
        &campaign_spec("c172x.toml", &manifest.join("vehicles/c172x.toml")),
        &root.join("c172x"),
    );
    assert_eq!(stock.len(), 4);
    for r in &stock {
        eprintln!(
            "c172x {} {} m/s: {} ({})",
            r.scheme, r.speed_m_s, r.status, r.note
        );
        assert_eq!(r.status, "hysteresis", "{r:?}");
        assert!(r.nl_dm_s.is_nan() && r.nl_disk.is_nan(), "{r:?}");
        assert!(
            r.note.contains("hysteresis of 0.1245 of the command")
                && r.note.contains("a limit cycle through the band"),
            "{r:?}"
        );
    }
    let copy = c172x_without_hysteresis_file(&root.join("c172x-no-hysteresis"));
    let clean = campaign_rows(
        &campaign_spec("c172x.toml", &copy),
        &root.join("c172x-no-hysteresis-campaign"),
    );
    check("c172x without hysteresis", &clean, 0.1);
    assert!(clean.iter().all(|r| !r.note.contains("hysteresis")));
    // Its larger gaps (45 m/s) are amplitude too: at a 0.002 rad probe
    // doublet -0.3 % / -1.2 %.
    let small = campaign_rows(
        &campaign_spec("c172x.toml", &copy)
            .replace("values = [45.0, 55.0]", "values = [45.0]")
            .replace("enabled = true", "enabled = true\nprobe_step_rad = 0.002"),
        &root.join("c172x-no-hysteresis-small-probe"),
    );
    for (big, small) in clean.iter().filter(|r| r.speed_m_s == 45.0).zip(&small) {
        eprintln!(
            "c172x without hysteresis {} 45 m/s: DM nl/ls {:+.1} % at a 0.05 rad probe, {:+.1} % at 0.002 rad",
            big.scheme,
            100.0 * ratio(big),
            100.0 * ratio(small)
        );
        assert_eq!(big.scheme, small.scheme);
        assert!(ratio(small).abs() < 0.02, "{small:?}");
        assert!(ratio(small).abs() < ratio(big).abs(), "{big:?} {small:?}");
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// Issue 14, item 4: the dispersions other than mass on an existing
/// aircraft (the T-37): speed (re-trimmed and re-linearised per run), the
/// loop's total delay, Milspec turbulence, a vertical gust, sensor noise,
/// an elevon-effectiveness change and a rate limit, under the airspeed
/// hold. Every run flies to its end, and each axis does what it says:
/// the inserted delay comes off the continuous linear delay margin
/// exactly, the two speeds have their own linearisations, the gust
/// unsettles the held attitude, and the turbulence moves the flight.
#[test]
fn a_campaign_of_the_t37_takes_the_dispersions_other_than_mass() {
    let root = std::env::temp_dir().join(format!("imcpitch-t37-disp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let t37 = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/t37.toml");
    let spec = format!(
        "name = \"t37-dispersions\"\nseed = 14\nsampling = \"grid\"\nvehicle = {:?}\n\
         schemes = [\"imc-i\"]\nplants = [\"aircraft\"]\n\
         [flight]\nscenario = \"small\"\nduration_s = 6.0\nautopilot_rate_hz = 50.0\n\
         jsbsim_rate_hz = 500.0\nthrottle = \"airspeed-hold\"\n\
         [dispersions]\nspeed_m_s = {{ values = [95.0, 110.0] }}\n\
         delay_s = {{ values = [0.01, 0.04] }}\ngust_m_s = {{ values = [0.0, -3.0] }}\n\
         turbulence_severity = {{ values = [0, 1] }}\nturbulence_w20_m_s = {{ values = [3.0] }}\n\
         noise_q_rad_s = {{ values = [0.002] }}\nnoise_theta_rad = {{ values = [0.001] }}\n\
         elevon_effectiveness_pct = {{ values = [-10.0] }}\nrate_limit_per_s = {{ values = [5.0] }}\n",
        t37.display().to_string()
    );
    let mut rd = run_campaign(&spec, &root);
    let h = rd.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let c = [
        col("speed_m_s"),
        col("delay_s"),
        col("gust_m_s"),
        col("turbulence_severity"),
        col("lp_dm_s"),
        col("max_alpha_rad"),
        col("ts_s"),
        col("peak_rad"),
    ];
    let status = col("status");
    let rows: Vec<[f64; 8]> = rd
        .records()
        .map(|r| {
            let r = r.unwrap();
            assert_eq!(&r[status], "ok", "{r:?}");
            c.map(|i| r[i].parse::<f64>().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 16);
    // The run equal to `r` but for the axis `k` at `v`.
    let other = |r: &[f64; 8], k: usize, v: f64| {
        *rows
            .iter()
            .find(|o| (0..4).all(|j| if j == k { o[j] == v } else { o[j] == r[j] }))
            .unwrap()
    };
    for r in rows.iter().filter(|r| r[1] == 0.01) {
        let late = other(r, 1, 0.04);
        assert!(
            (r[4] - late[4] - 0.03).abs() < 1e-6,
            "delay: {r:?} vs {late:?}"
        );
    }
    for r in rows.iter().filter(|r| r[0] == 95.0) {
        let fast = other(r, 0, 110.0);
        assert!((r[4] - fast[4]).abs() > 1e-3, "speed: {r:?} vs {fast:?}");
    }
    // The gust (in calm air, where two runs differ by it alone; the
    // standard gust starts at 2 s): the step has settled before it, the
    // gust unsettles it again (settling time past 2 s; measured 3.3 s
    // against 1.0 s), and the upward gust pitches the nose up (peak
    // +0.0013..0.0019 rad).
    for r in rows.iter().filter(|r| r[2] == 0.0 && r[3] == 0.0) {
        let gust = other(r, 2, -3.0);
        eprintln!(
            "t37 {} m/s, delay {} s: settling {:.3} s calm, {:.3} s with the gust; peak {:+.5} rad",
            r[0],
            r[1],
            r[6],
            gust[6],
            gust[7] - r[7]
        );
        assert!(r[6] < 2.0 && gust[6] > 2.0, "gust: {r:?} vs {gust:?}");
        assert!(gust[7] - r[7] > 5e-4, "gust: {r:?} vs {gust:?}");
    }
    for r in rows.iter().filter(|r| r[3] == 0.0) {
        let turb = other(r, 3, 1.0);
        assert!(
            (turb[5] - r[5]).abs() > 1e-5,
            "turbulence: {r:?} vs {turb:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

/// Issue 26, item 3: a probe does not depend on the flights before it. On
/// fuelled aircraft of three engine kinds (the T-6's turboprop burns from
/// one tank; the T-37's two turbojets; the c182's piston engine behind a
/// constant-speed propeller), and on the paper's electric wing, the same
/// probe is flown on a fresh plant,
/// then after 40 other flights (large doublets that burn fuel, swing the
/// surface and move the engines' spools and the propeller), then after a
/// flight in turbulence and a gust: the traces agree to the bit in every
/// recorded channel. Before the reset restored the tanks, the 40 flights'
/// burn moved the T-6's delay margin by +0.5 ms; before it started the
/// engines afresh, the engine state the flights left reached the probe at
/// 3.5e-15 rad/s in q.
#[test]
fn a_probe_flies_the_same_whatever_flew_before_it_on_a_fuelled_aircraft() {
    use imcpitch::flight::{Gust, Turbulence, TurbulenceModel};
    for (name, plant) in [
        ("t6texan2.toml", PlantKind::Aircraft),
        ("t37.toml", PlantKind::Aircraft),
        ("c182.toml", PlantKind::Aircraft),
        ("zolotas2023.toml", PlantKind::Identified),
    ] {
        let v = vehicle(name);
        let wing = match plant {
            PlantKind::Aircraft => None,
            _ => Some(imcpitch::vehicle::matched_aircraft(&v).unwrap()),
        };
        let mut probe = setup(&v, Scheme::ImcI, plant, 0.05);
        probe.aircraft = wing.as_ref();
        let design = probe.design().unwrap();
        let fly_on = |plant: &mut imcpitch::flight::BuiltPlant, sc: &imcpitch::flight::Scenario| {
            let mut ap = probe.autopilot(&design).unwrap();
            imcpitch::flight::fly(plant.as_plant(), &mut ap, sc).unwrap()
        };
        let fresh = {
            let mut p = probe.build_plant().unwrap();
            fly_on(&mut p, &probe.scenario)
        };
        let mut reused = probe.build_plant().unwrap();
        let mut other = probe.scenario.clone();
        other.reference = Reference::Doublet {
            amplitude_rad: 0.15,
            t_s: 0.5,
            half_period_s: 1.0,
        };
        other.duration_s = 20.0;
        for _ in 0..40 {
            let tr = fly_on(&mut reused, &other);
            assert!(tr.failure.is_none(), "{name}: {:?}", tr.failure);
        }
        let after_flights = fly_on(&mut reused, &probe.scenario);
        let mut rough = probe.scenario.clone();
        rough.atmosphere = Atmosphere {
            turbulence: Some(Turbulence {
                model: TurbulenceModel::Milspec,
                severity: 3,
                windspeed_20ft_m_s: 8.0,
            }),
            gust: Some(Gust {
                t_s: 1.0,
                rise_s: 0.3,
                hold_s: 0.5,
                fall_s: 0.3,
                down_m_s: 4.0,
            }),
            ..Atmosphere::default()
        };
        fly_on(&mut reused, &rough);
        let after_weather = fly_on(&mut reused, &probe.scenario);
        for (what, tr) in [
            ("40 flights", &after_flights),
            ("turbulence", &after_weather),
        ] {
            assert_eq!(tr.len(), fresh.len(), "{name}, {what}");
            for (channel, a, b) in [
                ("q", &tr.q_rad_s, &fresh.q_rad_s),
                ("theta", &tr.theta_rad, &fresh.theta_rad),
                ("airspeed", &tr.airspeed_m_s, &fresh.airspeed_m_s),
                (
                    "elevon command",
                    &tr.elevon_cmd_norm,
                    &fresh.elevon_cmd_norm,
                ),
                (
                    "surface",
                    &tr.elevon_deflection_norm,
                    &fresh.elevon_deflection_norm,
                ),
            ] {
                let differ = a
                    .iter()
                    .zip(b)
                    .position(|(x, y)| x.to_bits() != y.to_bits());
                if let Some(k) = differ {
                    let worst = a
                        .iter()
                        .zip(b)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max);
                    panic!(
                        "{name}, after {what}: {channel} differs from the fresh plant's from \
                         sample {k} on (by up to {worst:e})"
                    );
                }
            }
        }
    }
}

/// Issue 26, item 4: the autopilot's command limits are the surface's, in
/// the command's frame. The T-37 (command sign -1, trim +0.012 on its
/// asymmetric -0.35/+0.30 rad elevator) and the c172x (command sign -1,
/// its actuator stopping the surface at summed commands -0.751/+0.904,
/// measured by derive-model) fly a doublet large enough to saturate: the
/// autopilot's limiter engages, and the aircraft never clips a command
/// the limiter let through (before, the limits were mirrored about the
/// trim for a command sign of -1, and the c172x's were +-1).
#[test]
fn the_autopilot_limits_are_the_surfaces_after_the_command_sign() {
    for name in ["t37.toml", "c172x.toml"] {
        let v = vehicle(name);
        assert_eq!(v.aircraft().unwrap().command_sign, -1.0, "{name}");
        let mut s = setup(&v, Scheme::ImcI, PlantKind::Aircraft, 0.4);
        s.scenario.reference = Reference::Doublet {
            amplitude_rad: 0.4,
            t_s: 0.0,
            half_period_s: 0.4,
        };
        s.scenario.duration_s = 2.0;
        let r = run_flight(&s).unwrap();
        let tr = &r.trace;
        assert!(
            tr.saturated.iter().any(|&x| x),
            "{name}: the step must saturate"
        );
        assert!(
            !tr.surface_clipped.iter().any(|&x| x) && tr.surface_overrun_norm == 0.0,
            "{name}: the aircraft clipped {:.4} beyond what the limiter let through",
            tr.surface_overrun_norm
        );
    }
}

/// Issue 26, item 5: repeated FGLinearization calls at one trim agree. On
/// the c182 they did not: its linearisation right after the trim had the
/// phugoid at 0.414 rad/s, the one after a reset at 0.170 rad/s. The cause
/// was the constant-speed propeller: in JSBSim's constant-speed mode its
/// blade angle is an integrator that every propulsion steady state (the
/// reset's, and each of FGLinearization's perturbed evaluations) moved by
/// `dRPM * 0.5 s` per iteration from wherever it stood. Held in manual
/// pitch at the governed blade angle (`fdm::governor`), and with the
/// reset starting the engines afresh, the linearisations after resets are
/// the same to the bit whatever flew in between, and the one at
/// construction is the same model: each of FGLinearization's evaluations
/// still runs the propulsion to JSBSim's steady-state tolerance from the
/// state the one before left, so it moves the phugoid by 1.2e-5 of itself
/// (2e-6 rad/s) and the short period by 4e-10 against the reset's state,
/// measured; asserted within 1e-4 and 1e-8.
#[test]
fn repeated_linearisations_of_a_catalogue_aircraft_at_one_trim_agree() {
    let v = vehicle("c182.toml");
    let s = setup(&v, Scheme::ImcI, PlantKind::Aircraft, 0.05);
    let design = s.design().unwrap();
    let mut built = s.build_plant().unwrap();
    let imcpitch::flight::BuiltPlant::Jsbsim(jp) = &mut built else {
        panic!("the aircraft plant is JSBSim's");
    };
    let at_construction = jp.linearisation_at_construction().unwrap();
    let after_reset = jp.linearisation().unwrap();
    let mut flights = s.scenario.clone();
    flights.duration_s = 10.0;
    flights.reference = Reference::Doublet {
        amplitude_rad: 0.1,
        t_s: 0.5,
        half_period_s: 1.0,
    };
    for _ in 0..10 {
        let mut ap = s.autopilot(&design).unwrap();
        imcpitch::flight::fly(&mut **jp, &mut ap, &flights).unwrap();
    }
    let after_flights = jp.linearisation().unwrap();
    assert_eq!(
        format!("{after_reset:?}"),
        format!("{after_flights:?}"),
        "the linearisations after a reset depend on the flights before it"
    );
    let poles = |g: &imcpitch::lti::TransferFunction| {
        let mut p = g.poles().unwrap();
        p.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(a.im.total_cmp(&b.im)));
        p
    };
    let (a, b) = (poles(&at_construction), poles(&after_reset));
    assert_eq!(a.len(), b.len());
    let oscillatory = |p: &[num_complex::Complex64]| -> Vec<num_complex::Complex64> {
        p.iter().filter(|z| z.im > 1e-3).copied().collect()
    };
    let (oa, ob) = (oscillatory(&a), oscillatory(&b));
    assert_eq!(oa.len(), 2, "a phugoid and a short period: {a:?}");
    let (ph_a, ph_b, sp_a, sp_b) = (oa[0], ob[0], oa[1], ob[1]);
    eprintln!(
        "phugoid {ph_a} / {ph_b} ({:e} of itself), short period {sp_a} / {sp_b} ({:e})",
        (ph_a - ph_b).norm() / ph_a.norm(),
        (sp_a - sp_b).norm() / sp_a.norm()
    );
    assert!(
        (ph_a - ph_b).norm() <= 1e-4 * ph_a.norm(),
        "phugoid {ph_a} vs {ph_b}"
    );
    assert!(
        (sp_a - sp_b).norm() <= 1e-8 * sp_a.norm(),
        "short period {sp_a} vs {sp_b}"
    );
    // The phugoid with the propeller at its governed blade angle.
    assert!((ph_a.norm() - 0.169).abs() < 2e-3, "phugoid {ph_a}");
}

/// The amplitude and phase of `y` at `w_rad_s` over the samples `(t, y)`:
/// least squares on `sin, cos, 1, t, t^2` (the quadratic takes the
/// phugoid's slow drift).
fn sine_fit(t: &[f64], y: &[f64], w_rad_s: f64) -> num_complex::Complex64 {
    const N: usize = 5;
    let mut a = [[0.0; N]; N];
    let mut b = [0.0; N];
    for (&ti, &yi) in t.iter().zip(y) {
        let r = [(w_rad_s * ti).sin(), (w_rad_s * ti).cos(), 1.0, ti, ti * ti];
        for i in 0..N {
            b[i] += r[i] * yi;
            for j in 0..N {
                a[i][j] += r[i] * r[j];
            }
        }
    }
    let m = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| a[i][j]);
    let x = m
        .lu()
        .solve(&nalgebra::SVector::<f64, N>::from_column_slice(&b))
        .expect("a regular fit");
    // y = x0 sin(wt) + x1 cos(wt) = Re{(x0 - j x1)... }: as a phasor
    // against sin(wt), x0 + j x1.
    num_complex::Complex64::new(x[0], x[1])
}

/// Issue 21, item 6: the cause of the gap between the flown wing and its
/// linearisation. `FGLinearization` runs the propulsion to its steady
/// state at every perturbed state, so its propeller is always at the speed
/// its torque balance gives and the thrust follows the airspeed at once;
/// the flown propeller lags by its inertia (a real pole near -0.9 rad/s on
/// the paper's wing at 18 m/s, which moves the phugoid from 0.70 to 0.64
/// rad/s). With the rotor speed as a state
/// (`aircraft::linearize_pitch_with_propellers`, what the prediction now
/// uses) the linearisation answers a sinusoidal elevon command as the
/// flown aircraft does. Open loop, 120 s ramped sinusoids at 400 Hz, the
/// flight and the linearisation discretised at the same step read by the
/// same fit: the rotor-state model (which also keeps the altitude, whose
/// density gradient matters at the phugoid's resonance) is within 0.009 dB
/// and 0.05 deg of the flight at 0.7, 1, 2 and 3 rad/s on the identified
/// wing at 14, 18 and 24 m/s and within 0.021 dB and 0.22 deg on the
/// physical at 18 m/s, where `FGLinearization`'s is off by up to 1.5 dB
/// and 11 deg there and by 0.06-0.11 dB / 0.17-0.38 deg at 2 rad/s (the
/// loop's crossover, where it put the predicted delay margins 1-5 ms
/// below the measured ones).
#[test]
fn the_flown_wing_answers_like_its_linearisation_with_the_rotor_speed_as_a_state() {
    use imcpitch::flight::{BuiltPlant, Plant};
    use imcpitch::lti::DiscreteBlock;
    let v = vehicle("zolotas2023.toml");
    let dir = imcpitch::vehicle::matched_aircraft(&v).unwrap();
    let rate_hz = 400.0;
    let dt = 1.0 / rate_hz;
    let amp = 0.005;
    let mut worst_old: f64 = 0.0;
    for (plant, speed) in [
        (PlantKind::Identified, 14.0),
        (PlantKind::Identified, 18.0),
        (PlantKind::Identified, 24.0),
        (PlantKind::Physical, 18.0),
    ] {
        let mut s = setup(&v, Scheme::ImcI, plant, 0.05);
        s.aircraft = Some(&dir);
        s.options.speed_m_s = speed;
        s.options.delay_s = 0.0;
        s.options.plant_rate_hz = rate_hz;
        let mut built = s.build_plant().unwrap();
        let BuiltPlant::Jsbsim(jp) = &mut built else {
            panic!("a JSBSim plant");
        };
        // The airframe as the prediction takes it and as FGLinearization
        // gives it, each behind the hypothesis's command-path lag flown as
        // the plant flies it (a discrete block at the plant's step).
        jp.reset(&Atmosphere::default()).unwrap();
        let cmd = imcpitch::fdm::props::ELEVATOR_CMD_NORM;
        let flown = imcpitch::aircraft::linearize_pitch_flown(jp.fdm_mut(), cmd)
            .unwrap()
            .full;
        jp.reset(&Atmosphere::default()).unwrap();
        let fgl = imcpitch::aircraft::linearize_pitch_command(jp.fdm_mut(), cmd)
            .unwrap()
            .full;
        let lag = jp.config().aircraft.lag(jp.config().hypothesis).unwrap();
        for w in [0.7, 1.0, 2.0, 3.0] {
            let dur = 120.0f64.max(40.0 * std::f64::consts::TAU / w);
            let n = (dur / dt).round() as usize;
            jp.reset(&Atmosphere::default()).unwrap();
            let q0 = jp.measure().q_rad_s;
            let mut lin = [
                DiscreteBlock::new(&flown, dt).unwrap(),
                DiscreteBlock::new(&fgl, dt).unwrap(),
            ];
            let mut path = lag.as_ref().map(|l| DiscreteBlock::new(l, dt).unwrap());
            let (mut tf, mut yf) = (Vec::new(), Vec::new());
            let (mut tl, mut yl) = (Vec::new(), [Vec::new(), Vec::new()]);
            for k in 0..n {
                let tk = k as f64 * dt;
                let ramp = (tk / (dur / 4.0)).min(1.0);
                let u = amp * 0.5 * (1.0 - (std::f64::consts::PI * ramp).cos()) * (w * tk).sin();
                jp.step(u).unwrap();
                // A block's output before its step is q at t_k; the
                // aircraft's measurement after its step, q at t_(k+1).
                let v = match &mut path {
                    Some(b) => b.step(u),
                    None => u,
                };
                let ys = [lin[0].step(v), lin[1].step(v)];
                if tk >= dur / 2.0 {
                    tl.push(tk);
                    yl[0].push(ys[0]);
                    yl[1].push(ys[1]);
                }
                if tk + dt >= dur / 2.0 {
                    tf.push(tk + dt);
                    yf.push(jp.measure().q_rad_s - q0);
                }
            }
            let hf = sine_fit(&tf, &yf, w);
            for (which, y) in yl.iter().enumerate() {
                let hl = sine_fit(&tl, y, w);
                let r = hf / hl;
                let (db, deg) = (20.0 * r.norm().log10(), r.arg().to_degrees());
                eprintln!(
                    "{plant} {speed} m/s, {w} rad/s, {}: {db:+.4} dB, {deg:+.4} deg",
                    ["rotor state", "FGLinearization"][which]
                );
                // Measured: the identified wing within 0.009 dB and 0.05
                // deg at every point; the physical within 0.021 dB and
                // 0.22 deg (a phase lag falling from 0.22 deg at 0.7 rad/s
                // to 0.07 at 3, not found: not the rotor, the altitude or
                // the command path's discrete all-pass, which the
                // simulation flies as the plant does).
                let (max_db, max_deg) = match plant {
                    PlantKind::Physical => (0.03, 0.3),
                    _ => (0.015, 0.08),
                };
                if which == 0 {
                    assert!(
                        db.abs() <= max_db && deg.abs() <= max_deg,
                        "{plant} at {speed} m/s, {w} rad/s: the flight is {db:+.4} dB, {deg:+.4} \
                         deg off the rotor-state linearisation"
                    );
                } else {
                    worst_old = worst_old.max(db.abs() / max_db).max(deg.abs() / max_deg);
                }
            }
        }
    }
    // The test tells the two models apart: FGLinearization's misses the
    // same bounds by a wide margin somewhere.
    assert!(
        worst_old > 3.0,
        "FGLinearization's model passes too ({worst_old})"
    );
}
