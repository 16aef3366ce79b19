//! One flight assembly (issue 11): `imcpitch fly` and a one-run campaign of
//! the same set-up put the flight together the same way
//! (`flight::FlightSetup` -> `run_flight`) and measure it with the same
//! function, so their metrics are identical to the bit.

use crate::util;
use std::path::Path;

/// A JSON number, `null` (serde's NaN) read back as NaN.
fn number(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// The same value to the bit (NaN equal to NaN).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// One set-up flown by `fly` and as a one-run campaign per plant, the
/// metrics compared to the bit.
struct Case<'a> {
    /// `--vehicle` / `vehicle =` (None: the embedded paper vehicle).
    vehicle: Option<&'a str>,
    plants: &'a [&'a str],
    scenario: &'a str,
    /// The scenario's own duration (what `fly` flies), s.
    duration_s: f64,
    throttle: &'a str,
    /// The spec's `autopilot_rate_hz` and `jsbsim_rate_hz` (None: left
    /// out, so the campaign takes the vehicle's, as `fly` does).
    rates_hz: Option<(f64, f64)>,
    /// Smallest overshoot peak the step must show (not a vacuous compare).
    min_peak_rad: f64,
}

/// The paper's scenario (pi/6 step, eta at 3.5 s, rho at 4.5 s, sensor
/// reading) at the vehicle's nominal 18 m/s and 0.0632 s, IMC-i, airspeed
/// hold: once by `fly`, once as a one-run campaign per plant.
#[test]
fn fly_and_a_one_run_campaign_give_identical_metrics() {
    check(&Case {
        vehicle: None,
        plants: &["linear", "identified"],
        scenario: "paper",
        duration_s: 10.0,
        throttle: "airspeed-hold",
        rates_hz: Some((200.0, 1000.0)),
        min_peak_rad: 0.4,
    });
}

/// The same for an existing JSBSim aircraft (issue 14): JSBSim's T-37 on
/// the plant `aircraft`, small step at trim throttle, the spec giving no
/// rates: the campaign flies the rates derived for the vehicle (50 Hz and
/// 500 Hz), as `fly` does by default (issue 22, step 4; a campaign flew
/// 200 Hz and 1 kHz).
#[test]
fn fly_and_a_one_run_campaign_of_a_catalogue_aircraft_give_identical_metrics() {
    check(&Case {
        vehicle: Some("vehicles/t37.toml"),
        plants: &["linear", "aircraft"],
        scenario: "small",
        duration_s: 6.0,
        throttle: "hold-trim",
        rates_hz: None,
        min_peak_rad: 0.04,
    });
}

fn check(case: &Case) {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("one.toml");
    let plants = case.plants;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let rates = case.rates_hz.map_or(String::new(), |(ap, fdm)| {
        format!("autopilot_rate_hz = {ap:?}\njsbsim_rate_hz = {fdm:?}\n")
    });
    let vehicle_line = case.vehicle.map_or(String::new(), |v| {
        format!("vehicle = {:?}\n", root.join(v).display().to_string())
    });
    std::fs::write(
        &spec,
        format!(
            "name = \"one\"\nseed = 3\nsampling = \"grid\"\n{vehicle_line}schemes = [\"imc-i\"]\n\
             plants = [{}]\n\n[flight]\nscenario = \"{}\"\nduration_s = {:?}\n\
             {rates}throttle = \"{}\"\n\n\
             [margins]\nenabled = false\n",
            plants
                .iter()
                .map(|p| format!("\"{p}\""))
                .collect::<Vec<_>>()
                .join(", "),
            case.scenario,
            case.duration_s,
            case.throttle
        ),
    )
    .unwrap();
    let campaign_out = dir.path().join("campaign");
    let o = util::run(&[
        "campaign",
        spec.to_str().unwrap(),
        "--out",
        campaign_out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "campaign: {}", util::stderr(&o));
    let mut rows = csv::Reader::from_path(campaign_out.join("runs.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), plants.len());
    let col = |r: &csv::StringRecord, name: &str| -> String {
        let i = header.iter().position(|h| h == name).unwrap();
        r[i].to_string()
    };
    for &plant in plants {
        let fly_out = dir.path().join(format!("fly-{plant}"));
        let vehicle = case.vehicle.map(|v| root.join(v).display().to_string());
        let mut args = vec![
            "fly",
            "--scheme",
            "imc-i",
            "--plant",
            plant,
            "--scenario",
            case.scenario,
            "--throttle",
            case.throttle,
            "--out",
            fly_out.to_str().unwrap(),
        ];
        if let Some(v) = &vehicle {
            args.extend(["--vehicle", v.as_str()]);
        }
        let o = util::run(&args);
        assert!(o.status.success(), "fly {plant}: {}", util::stderr(&o));
        let j: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                Path::new(&fly_out).join(format!("imc-i_{plant}_{}.json", case.scenario)),
            )
            .unwrap(),
        )
        .unwrap();
        let m = &j["metrics"];
        let run = rows
            .iter()
            .find(|r| col(r, "plant") == plant)
            .unwrap_or_else(|| panic!("no {plant} run"));
        assert_eq!(col(run, "status"), "ok", "{plant}");
        let t2 = &m["table2"];
        assert!(t2.is_object(), "{plant}: fly measured Table 2");
        for (json, column) in [
            (&t2["ts_s"], "ts_s"),
            (&t2["undershoot_rad"], "undershoot_rad"),
            (&t2["peak_rad"], "peak_rad"),
            (&t2["tzc_s"], "tzc_s"),
            (&t2["ss_error_rad"], "ss_error_rad"),
            (&m["saturation_time_s"], "saturation_time_s"),
            (&m["min_airspeed_m_s"], "min_airspeed_m_s"),
            (&m["max_alpha_rad"], "max_alpha_rad"),
        ] {
            let a = number(json);
            let b: f64 = col(run, column).parse().unwrap();
            // To the bit on both plants (the campaign flies its main flight
            // on a fresh plant, as `fly` does; serde_json parses floats
            // exactly with its `float_roundtrip` feature, without which the
            // JSON read was one ulp off).
            assert!(same(a, b), "{plant} {column}: fly {a:e}, campaign {b:e}");
        }
        assert_eq!(
            t2["rejects_disturbances"].as_bool().unwrap().to_string(),
            col(run, "rejects_disturbances"),
            "{plant}"
        );
        // Not a vacuous comparison: the step was measured and the JSBSim
        // plant reports an airspeed.
        assert!(number(&t2["peak_rad"]) > case.min_peak_rad, "{plant}");
        if plant != "linear" {
            assert!(number(&m["min_airspeed_m_s"]).is_finite());
        }
    }
}

/// Issue 21, item 4: `fly --from DIR --run N` replays a campaign's run bit
/// for bit, its settings taken from the folder (the default campaign flies
/// `small` at trim throttle and 400 Hz, `fly` defaults to `paper`, the
/// airspeed hold and 1 kHz): its metrics equal the run's row to the bit,
/// on the linear and on the JSBSim plant, at a dispersed run (not the
/// first, with a delay and sensor noise of its own).
#[test]
// Regression test from issue 21.
fn fly_from_a_campaign_replays_a_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("replay.toml");
    std::fs::write(
        &spec,
        "name = \"replay\"\nseed = 11\nsampling = \"grid\"\nschemes = [\"imc-i\"]\n\
         plants = [\"linear\", \"identified\"]\n[flight]\nscenario = \"small\"\nduration_s = 4.0\n\
         autopilot_rate_hz = 200.0\njsbsim_rate_hz = 400.0\nthrottle = \"hold-trim\"\n\
         [dispersions]\ndelay_s = { values = [0.04, 0.08] }\nnoise_q_rad_s = 0.002\n\
         [margins]\nenabled = false\n",
    )
    .unwrap();
    let out = dir.path().join("c");
    let o = util::run(&[
        "campaign",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "campaign: {}", util::stderr(&o));
    let mut rows = csv::Reader::from_path(out.join("runs.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rows.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    let col = |r: &csv::StringRecord, name: &str| -> String {
        r[header.iter().position(|h| h == name).unwrap()].to_string()
    };
    for n in [2usize, 3] {
        let fly_out = dir.path().join(format!("fly-{n}"));
        let o = util::run(&[
            "fly",
            "--from",
            out.to_str().unwrap(),
            "--run",
            &n.to_string(),
            "--out",
            fly_out.to_str().unwrap(),
        ]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "fly --from run {n}: {}{text}",
            util::stderr(&o)
        );
        assert!(text.contains("to the bit"), "{text}");
        let j: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(fly_out.join(format!("replay_run-{n}.json"))).unwrap(),
        )
        .unwrap();
        let m = &j["metrics"];
        let row = &rows[n];
        assert_eq!(col(row, "delay_s"), "0.08");
        for (json, column) in [
            (&m["table2"]["ts_s"], "ts_s"),
            (&m["table2"]["peak_rad"], "peak_rad"),
            (&m["table2"]["tzc_s"], "tzc_s"),
            (&m["saturation_time_s"], "saturation_time_s"),
        ] {
            let a = number(json);
            let b: f64 = col(row, column).parse().unwrap();
            assert!(same(a, b), "run {n} {column}: fly {a:e}, campaign {b:e}");
        }
        assert!(number(&m["table2"]["peak_rad"]) > 0.04);
    }
    // A run the campaign does not have is an error naming it.
    let o = util::run(&["fly", "--from", out.to_str().unwrap(), "--run", "9"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        util::stderr(&o).contains("no run 9"),
        "{}",
        util::stderr(&o)
    );
}
