//! `imcpitch identify` and `fly --excitation` end to end (issue 25): the
//! round trip on the linear plant through `design` and a nominal campaign,
//! the public PX4 log read end to end, and bad input (exit 2 with the
//! reason, nothing written).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn imcpitch(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .args(args)
        .current_dir(dir)
        .env("IMCPITCH_CACHE_DIR", dir.join("cache"))
        .output()
        .expect("the binary runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn px4_log() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/px4/sample_log_small.ulg")
}

/// Exit 2, the reason on stderr, and no file in `out_dir`.
fn refused(o: &Output, out_dir: &Path, reason: &[&str]) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    for r in reason {
        assert!(t.contains(r), "{r:?} not in: {t}");
    }
    let left: Vec<_> = std::fs::read_dir(out_dir)
        .map(|d| d.filter_map(Result::ok).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "files written: {left:?}");
}

#[test]
// Regression test from issue 25.
fn fly_an_excitation_identify_it_and_design_and_fly_the_identified_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = imcpitch(
        &[
            "fly",
            "--plant",
            "linear",
            "--excitation",
            "chirp",
            "--q-noise",
            "0.002",
            "--seed",
            "4",
            "--out",
            "flight",
        ],
        d,
    );
    assert!(o.status.success(), "{}", text(&o));
    let csv = "flight/imc-i_linear_excitation-chirp.csv";
    assert!(text(&o).contains("identify it with"), "{}", text(&o));
    let o = imcpitch(
        &[
            "identify",
            "--log",
            csv,
            "--time",
            "t_s",
            "--input",
            "elevon_plant_norm",
            "--output",
            "q_meas_rad_s",
            "--pitch",
            "theta_meas_rad",
            "--speed",
            "18",
            "--out",
            "id/wing.toml",
        ],
        d,
    );
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    assert!(
        t.contains("right half-plane") && t.contains("held-out NRMSE"),
        "{t}"
    );
    assert!(d.join("id/wing.identify.json").is_file());
    let v = imcpitch::vehicle::Vehicle::from_file(&d.join("id/wing.toml")).unwrap();
    // The linear plant is Q_d with its 63.2 ms delay: a chirp in the
    // closed loop with 0.002 rad/s of gyro noise gives it back closely.
    let g = v.model().transfer_function();
    let qd = imcpitch::design::models::identified_qd().unwrap();
    let e = imcpitch::identify::response_error(g, &qd, v.model().band_rad_s(), 50).unwrap();
    assert!(e.worst_db < 0.5 && e.worst_deg < 3.0, "{e:?} {g:?}");
    assert!(
        (v.model().delay_s() - 0.0632).abs() <= 2e-3,
        "{}",
        v.model().delay_s()
    );
    // The rest of the tool takes it: the design and a nominal campaign.
    let o = imcpitch(
        &["design", "--vehicle", "id/wing.toml", "--out", "design"],
        d,
    );
    assert!(o.status.success(), "{}", text(&o));
    std::fs::write(
        d.join("id/nominal.toml"),
        "name = \"identified-nominal\"\nvehicle = \"wing.toml\"\nseed = 1\nsampling = \"grid\"\n\
         schemes = [\"imc-i\"]\nplants = [\"linear\"]\n\n[flight]\nscenario = \"small\"\n\
         duration_s = 6.0\n",
    )
    .unwrap();
    let o = imcpitch(
        &[
            "campaign",
            "id/nominal.toml",
            "--out",
            "campaign",
            "--quiet",
        ],
        d,
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(d.join("campaign/runs.csv").is_file());
}

#[test]
// Regression test from issue 25.
fn the_public_px4_log_is_read_end_to_end_and_holds_no_excitation() {
    // Library level: what the reader finds in it.
    let log = imcpitch::identify::read_ulog(
        &px4_log(),
        &imcpitch::identify::LogSignals::px4_fixed_wing(),
    )
    .unwrap();
    assert_eq!(log.names.input, "actuator_controls_0.control[1]");
    assert!(log.time_s.len() > 1700, "{}", log.time_s.len());
    assert!(log.airspeed_m_s.is_some() && log.altitude_m.is_none() && log.pitch_rad.is_some());
    let span = log.time_s[log.time_s.len() - 1] - log.time_s[0];
    assert!((span - 6.33).abs() < 0.05, "{span}");
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("out")).unwrap();
    let o = imcpitch(
        &[
            "identify",
            "--log",
            px4_log().to_str().unwrap(),
            "--out",
            "out/px4.toml",
        ],
        dir.path(),
    );
    refused(
        &o,
        &dir.path().join("out"),
        &["no excitation in the band", "coherence"],
    );
}

fn write_csv(path: &Path, rows: &[(f64, f64, f64)]) {
    let mut s = String::from("t_s,elevon_plant_norm,q_meas_rad_s\n");
    for (t, u, q) in rows {
        s.push_str(&format!("{t},{u},{q}\n"));
    }
    std::fs::write(path, s).unwrap();
}

#[test]
// Regression test from issue 25.
fn bad_logs_exit_2_with_the_reason_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    let rows: Vec<(f64, f64, f64)> = (0..2000)
        .map(|k| {
            let t = k as f64 * 0.005;
            (t, 0.1 * (7.0 * t).sin(), 0.16 * (7.0 * t - 0.5).sin())
        })
        .collect();
    write_csv(&d.join("good.csv"), &rows);
    let run = |log: &str, extra: &[&str]| {
        let mut a = vec![
            "identify",
            "--log",
            log,
            "--speed",
            "18",
            "--out",
            "out/v.toml",
        ];
        a.extend_from_slice(extra);
        imcpitch(&a, d)
    };
    // A missing column, named with the columns there are.
    refused(
        &run("good.csv", &["--output", "q_rad_s"]),
        &out,
        &["no column \"q_rad_s\"", "q_meas_rad_s"],
    );
    // A time that goes back.
    let mut back = rows.clone();
    back[700].0 = back[699].0 - 0.001;
    write_csv(&d.join("back.csv"), &back);
    refused(&run("back.csv", &[]), &out, &["not increasing", "row 701"]);
    // No excitation: the command holds its trim.
    let flat: Vec<_> = rows.iter().map(|(t, _, q)| (*t, 0.2, *q)).collect();
    write_csv(&d.join("flat.csv"), &flat);
    refused(&run("flat.csv", &[]), &out, &["no excitation"]);
    // A truncated ULog.
    let bytes = std::fs::read(px4_log()).unwrap();
    std::fs::write(d.join("cut.ulg"), &bytes[..600_000]).unwrap();
    refused(&run("cut.ulg", &[]), &out, &["truncated", "600000 bytes"]);
    // A missing topic.
    refused(
        &run(
            px4_log().to_str().unwrap(),
            &["--input", "vehicle_torque_setpoint.xyz[1]"],
        ),
        &out,
        &[
            "no topic \"vehicle_torque_setpoint\"",
            "actuator_controls_0",
        ],
    );
    // A non-numeric value.
    std::fs::write(
        d.join("text.csv"),
        "t_s,elevon_plant_norm,q_meas_rad_s\n0,1,x\n",
    )
    .unwrap();
    refused(
        &run("text.csv", &[]),
        &out,
        &["\"q_meas_rad_s\" row 1", "\"x\""],
    );
}

/// The model a vehicle file written by `identify` holds.
fn identified(d: &Path, file: &str) -> imcpitch::vehicle::Vehicle {
    imcpitch::vehicle::Vehicle::from_file(&d.join(file)).unwrap()
}

#[test]
// Regression test from issue 25 (item 3: a log a flight controller writes).
fn the_flights_ulog_and_dataflash_logs_identify_as_its_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = imcpitch(
        &[
            "fly",
            "--plant",
            "linear",
            "--excitation",
            "chirp",
            "--excitation-log",
            "ulog,dataflash",
            "--q-noise",
            "0.002",
            "--seed",
            "4",
            "--out",
            "flight",
        ],
        d,
    );
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let stem = "flight/imc-i_linear_excitation-chirp";
    for ext in ["ulg", "bin"] {
        assert!(
            t.contains(&format!("imcpitch identify --log {stem}.{ext} --speed 18")),
            "{t}"
        );
    }
    let run = |log: &str, out: &str| {
        let o = imcpitch(
            &["identify", "--log", log, "--speed", "18", "--out", out],
            d,
        );
        assert!(o.status.success(), "{log}: {}", text(&o));
    };
    run(&format!("{stem}.csv"), "id/csv.toml");
    run(&format!("{stem}.ulg"), "id/ulg.toml");
    run(&format!("{stem}.bin"), "id/bin.toml");
    let csv = identified(d, "id/csv.toml");
    let band = csv.model().band_rad_s();
    for (file, db, deg) in [
        // Single-precision values and microsecond stamps: one f32 ulp
        // (2^-24) is 5e-7 dB (measured 3.6e-8 dB, 2.3e-7 deg).
        ("id/ulg.toml", 1e-6, 1e-5),
        // The command quantised to 1/4500 of full scale as well: one count
        // is 0.019 dB of the 0.1 excitation, rounding noise a tenth of a
        // count at most (measured 1.2e-4 dB, 2.1e-3 deg).
        ("id/bin.toml", 2e-3, 2e-2),
    ] {
        let v = identified(d, file);
        assert_eq!(v.model().delay_s(), csv.model().delay_s(), "{file}");
        assert_eq!(
            v.model().num_descending().len(),
            csv.model().num_descending().len(),
            "{file}: another structure"
        );
        let e = imcpitch::identify::response_error(
            v.model().transfer_function(),
            csv.model().transfer_function(),
            band,
            50,
        )
        .unwrap();
        assert!(e.worst_db < db && e.worst_deg < deg, "{file}: {e:?}");
    }
    // Bad DataFlash logs: exit 2 with the reason, nothing written.
    std::fs::create_dir(d.join("out")).unwrap();
    let bytes = std::fs::read(d.join(format!("{stem}.bin"))).unwrap();
    std::fs::write(d.join("cut.bin"), &bytes[..bytes.len() - 7]).unwrap();
    let refuse = |log: &str, extra: &[&str], reason: &[&str]| {
        let mut a = vec![
            "identify",
            "--log",
            log,
            "--speed",
            "18",
            "--out",
            "out/v.toml",
        ];
        a.extend_from_slice(extra);
        refused(&imcpitch(&a, d), &d.join("out"), reason);
    };
    refuse("cut.bin", &[], &["truncated", "past the end of the file"]);
    refuse(
        &format!("{stem}.bin"),
        &["--output", "RATE.P*deg"],
        &["no message \"RATE\"", "AETR, ATT, IMU"],
    );
    refuse(
        &format!("{stem}.bin"),
        &["--input", "AETR.Elevator"],
        &["no field \"AETR.Elevator\"", "Elev"],
    );
    refuse(
        &format!("{stem}.bin"),
        &["--time", "TimeUS"],
        &["--time names a CSV column"],
    );
}
