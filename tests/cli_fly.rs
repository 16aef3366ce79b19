//! End-to-end tests of `imcpitch fly` and `imcpitch compare`'s flags
//! through the binary (issue 10: `--throttle`, units and `n/a`,
//! `--disturbance`).

use crate::util;

/// The value cell of the metrics-table row named `name` (cells are padded).
fn table_value(table: &str, name: &str) -> Option<String> {
    table.lines().find_map(|l| {
        let cells: Vec<&str> = l.split('|').map(str::trim).collect();
        (cells.len() >= 3 && cells[1] == name).then(|| cells[2].to_string())
    })
}

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
// Regression test from issue 10.
fn fly_throttle_takes_the_spec_names() {
    // The flag was a bool behind a value parser: every value failed with
    // "invalid value 'true' for '--throttle'". It now takes the campaign
    // spec's names, in both spellings of a long option.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for flag in [
        vec!["--throttle", "hold-trim"],
        vec!["--throttle=airspeed-hold"],
    ] {
        let mut args = vec![
            "fly",
            "--plant",
            "linear",
            "--scenario",
            "small",
            "--out",
            out,
        ];
        args.extend(flag.iter().copied());
        let o = util::run(&args);
        assert!(o.status.success(), "{args:?}: {}", util::stderr(&o));
        let j = json(&dir.path().join("imc-i_linear_small.json"));
        let expected = if flag.concat().contains("hold-trim") {
            "hold-trim"
        } else {
            "airspeed-hold"
        };
        assert_eq!(j["throttle"], expected, "{j}");
    }
    // An unknown law is a usage error (exit 2) that lists the valid names.
    let o = util::run(&[
        "fly",
        "--plant",
        "linear",
        "--throttle",
        "trim",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", util::stderr(&o));
    // clap's ValueEnum lists the valid values.
    assert!(
        util::stderr(&o).contains("hold-trim") && util::stderr(&o).contains("airspeed-hold"),
        "{}",
        util::stderr(&o)
    );
}

#[test]
// Regression test from issue 10.
fn fly_throttle_reaches_the_jsbsim_plant() {
    // At trim throttle the paper's 30 deg climb stalls the wing (docs/guide.md,
    // "Flights", throttle): `fly` reports the failure and exits 1.
    let dir = tempfile::tempdir().unwrap();
    let o = util::run(&[
        "fly",
        "--plant",
        "identified",
        "--scenario",
        "paper-step",
        "--throttle",
        "hold-trim",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}{}",
        util::stdout(&o),
        util::stderr(&o)
    );
    assert!(util::stdout(&o).contains("FAILED"), "{}", util::stdout(&o));
    let j = json(&dir.path().join("imc-i_identified_paper-step.json"));
    assert_eq!(j["throttle"], "hold-trim");
}

#[test]
// Regression test from issue 10.
fn fly_linear_says_n_a_and_radians() {
    // The linear plant has no alpha, airspeed or throttle: "n/a", never
    // "NaN"; alpha in rad as in runs.csv.
    let dir = tempfile::tempdir().unwrap();
    let o = util::run(&[
        "fly",
        "--plant",
        "linear",
        "--scenario",
        "small",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let s = util::stdout(&o);
    assert!(!s.contains("NaN"), "{s}");
    assert!(s.contains("alpha n/a rad"), "{s}");
    assert_eq!(
        table_value(&s, "max alpha (rad)").as_deref(),
        Some("n/a"),
        "{s}"
    );
    assert_eq!(
        table_value(&s, "min airspeed (m/s)").as_deref(),
        Some("n/a"),
        "{s}"
    );
    assert!(!s.contains("(deg)"), "{s}");
}

#[test]
// Regression test from issue 10.
fn fly_disturbance_reading_is_selectable_and_reported() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (reading, stem) in [
        ("sensor", "imc-i_linear_paper"),
        ("input", "imc-i_linear_paper-input"),
    ] {
        let o = util::run(&[
            "fly",
            "--plant",
            "linear",
            "--scenario",
            "paper",
            "--disturbance",
            reading,
            "--out",
            out,
        ]);
        assert!(o.status.success(), "{}", util::stderr(&o));
        assert_eq!(
            table_value(&util::stdout(&o), "disturbance reading").as_deref(),
            Some(reading),
            "{}",
            util::stdout(&o)
        );
        let j = json(&dir.path().join(format!("{stem}.json")));
        assert_eq!(j["disturbance"], reading, "{j}");
        assert_eq!(j["metrics"]["disturbance"], reading, "{j}");
        // The trace CSV: under the input reading the regulated output is
        // the aircraft's own pitch angle; under the sensor reading it is not
        // (it carries int eta + rho after 3.5 s).
        let mut r = csv::Reader::from_path(dir.path().join(format!("{stem}.csv"))).unwrap();
        let h = r.headers().unwrap().clone();
        let col = |n: &str| h.iter().position(|c| c == n).unwrap();
        let (th, th_out) = (col("theta_rad"), col("theta_out_rad"));
        let last = r.records().last().unwrap().unwrap();
        let d: f64 = last[th_out].parse::<f64>().unwrap() - last[th].parse::<f64>().unwrap();
        if reading == "input" {
            assert_eq!(d, 0.0);
        } else {
            // int eta over 6.5 s plus rho: -0.05 * 6.5 - 0.2 pi/6.
            let expected = -0.05 * 6.5 - 0.2 * std::f64::consts::PI / 6.0;
            assert!((d - expected).abs() < 1e-9, "{d} vs {expected}");
        }
    }
    let o = util::run(&[
        "fly",
        "--plant",
        "linear",
        "--disturbance",
        "moment",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        util::stderr(&o).contains("[possible values: sensor, input]"),
        "{}",
        util::stderr(&o)
    );
}

/// Issue 21, item 8: flags that cannot apply are refused (exit 2, the flag
/// named), not ignored: `--no-fail` without `--require`, the airspeed-hold
/// gains under `--throttle hold-trim`, `--disturbance input` for a scenario
/// without disturbances, `--speed` on the linear plant, `--from` with a
/// flight option; and a scenario without disturbances says nothing about
/// rejecting them.
#[test]
// Regression test from issue 21.
fn fly_refuses_flags_that_cannot_apply() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for (args, names) in [
        (&["--no-fail"][..], "--no-fail"),
        (
            &["--throttle", "hold-trim", "--speed-kp", "0.1"][..],
            "--speed-kp",
        ),
        (
            &["--scenario", "small", "--disturbance", "input"][..],
            "--disturbance",
        ),
        (&["--speed", "20"][..], "--speed"),
        (
            &["--from", out, "--run", "0", "--scheme", "pfcd"][..],
            "--from",
        ),
    ] {
        let mut a = vec!["fly", "--plant", "linear", "--out", out];
        a.extend_from_slice(args);
        let o = util::run(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains(names),
            "{args:?}: {}",
            util::stderr(&o)
        );
    }
    assert!(!dir.path().join("imc-i_linear_small.json").exists());
    let o = util::run(&[
        "fly",
        "--plant",
        "linear",
        "--scenario",
        "small",
        "--out",
        out,
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let text = util::stdout(&o);
    assert!(
        text.lines()
            .next()
            .is_some_and(|l| !l.contains("disturbances"))
            && table_value(&text, "disturbance rejection").is_none(),
        "{text}"
    );
    let o = util::run(&["fly", "--plant", "linear", "--out", out]);
    assert!(util::stdout(&o)
        .lines()
        .next()
        .unwrap()
        .contains("(sensor disturbances)"));
}

/// Issue 20, item 3: one plant vocabulary: `--help` lists the plants (clap's
/// ValueEnum); a vehicle with `[aircraft]` flies its aircraft by default
/// (it built a flying wing for it), `trim --plant aircraft` is accepted
/// (it was rejected) and the matched wing's plants are refused for it in
/// fly, trim and campaign specs alike; the paper's vehicle has no
/// `aircraft`.
#[test]
// Regression test from issue 21.
fn one_plant_vocabulary_across_commands() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let t37 = root.join("vehicles/t37.toml");
    let t37 = t37.to_str().unwrap();
    for cmd in ["fly", "trim", "linearize"] {
        let o = util::run(&[cmd, "--help"]);
        let help = util::stdout(&o);
        assert!(
            help.contains("Possible values")
                && help.contains("aircraft:")
                && help.contains("identified:"),
            "{cmd}: {help}"
        );
    }
    let o = util::run(&["trim", "--vehicle", t37, "--plant", "aircraft"]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    assert!(util::stdout(&o).contains("T37"), "{}", util::stdout(&o));
    for args in [
        &["trim", "--plant", "aircraft"][..],
        &["trim", "--vehicle", t37, "--plant", "identified"][..],
        &["trim", "--plant", "linear"][..],
        &["fly", "--vehicle", t37, "--plant", "physical"][..],
    ] {
        let o = util::run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains("cannot apply"),
            "{args:?}: {}",
            util::stderr(&o)
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = util::run(&["fly", "--vehicle", t37, "--scenario", "small", "--out", out]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    assert!(dir.path().join("imc-i_aircraft_small.json").exists());
    let spec = dir.path().join("c.toml");
    std::fs::write(
        &spec,
        format!(
            "name = \"c\"\nseed = 1\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"identified\"]\n\
             vehicle = {t37:?}\n[flight]\nscenario = \"small\"\n"
        ),
    )
    .unwrap();
    let o = util::run(&["campaign", spec.to_str().unwrap(), "--check"]);
    assert_eq!(o.status.code(), Some(2), "{}", util::stderr(&o));
    assert!(
        util::stderr(&o).contains("plants") && util::stderr(&o).contains("cannot apply"),
        "{}",
        util::stderr(&o)
    );
}

/// Issue 21, item 9: `--version` names the build (the package version, the
/// git revision and the source SHA-256), and a campaign's provenance
/// records the same, so that a rebuilt binary does not resume into an old
/// folder unnoticed; shell completions are generated (clap_complete) and
/// know the value lists; `campaign --check` refuses the options of a run.
#[test]
// Regression test from issue 21.
fn version_names_the_build_and_completions_are_generated() {
    let o = util::run(&["--version"]);
    let v = util::stdout(&o);
    let v = v.trim();
    assert!(v.starts_with("imcpitch 0.1.0 (git "), "{v}");
    let source = v.split("source ").nth(1).unwrap().trim_end_matches(')');
    assert_eq!(source.len(), 16, "{v}");
    assert!(source.bytes().all(|b| b.is_ascii_hexdigit()), "{v}");
    assert_eq!(
        v.strip_prefix("imcpitch ").unwrap(),
        imcpitch::program_version()
    );
    for shell in ["bash", "zsh", "fish"] {
        let o = util::run(&["completions", shell]);
        assert!(o.status.success(), "{shell}");
        let script = util::stdout(&o);
        assert!(
            script.contains("imcpitch") && script.contains("linearised-aircraft"),
            "{shell}"
        );
    }
    let o = util::run(&["campaign", "--check", "--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(util::stderr(&o).contains("--check"), "{}", util::stderr(&o));
}
