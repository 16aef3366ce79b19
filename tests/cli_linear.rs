//! End-to-end tests of `imcpitch models`, `imcpitch linear` and `imcpitch design`.

use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .args(args)
        .output()
        .expect("run imcpitch");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    let v = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (h, v)
}

#[test]
fn models_writes_table1() {
    let dir = tempfile::tempdir().unwrap();
    run(&["models", "--out", dir.path().to_str().unwrap()]);
    let (h, v) = rows(&dir.path().join("table1.csv"));
    assert_eq!(
        &h[..9],
        [
            "model",
            "os_pct",
            "us_pct",
            "ts_s",
            "tr_s",
            "pm_deg",
            "pm_w_rad_s",
            "gm_db",
            "gm_w_rad_s"
        ]
    );
    assert!(h.iter().any(|c| c == "paper_gm_db"));
    let names: Vec<&str> = v.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(
        names,
        ["Qd", "Qdp1", "Qdp2", "Qdp3", "Qds1", "Qds2", "Qds3", "Qds4", "Qds5"]
    );
    // Qd: PM -115 deg at 109 rad/s (Table 1), to the printed precision.
    let pm: f64 = v[0][5].parse().unwrap();
    assert!((pm + 115.0).abs() < 0.5, "{pm}");
    let md = std::fs::read_to_string(dir.path().join("table1.md")).unwrap();
    assert!(md.contains("Readings"));
    assert!(dir.path().join("figures/fig4_model_bode.svg").exists());
}

#[test]
fn linear_writes_table2() {
    let dir = tempfile::tempdir().unwrap();
    run(&["linear", "--out", dir.path().to_str().unwrap()]);
    let (h, v) = rows(&dir.path().join("table2.csv"));
    assert_eq!(
        &h[..8],
        [
            "scheme",
            "ts_s",
            "undershoot_rad",
            "peak_rad",
            "tzc_s",
            "rejects_disturbances",
            "ms",
            "ss_error_rad"
        ]
    );
    // Issue 10: undershoot also in % of the pi/6 step (Table 1's unit):
    // IMC-i's -0.0068 rad is -1.3 %.
    let us_pct = h
        .iter()
        .position(|c| c == "undershoot_pct")
        .expect("undershoot_pct column");
    let us_rad: f64 = v[1][2].parse().unwrap();
    let pct: f64 = v[1][us_pct].parse().unwrap();
    assert!(
        (pct - 100.0 * us_rad / (std::f64::consts::PI / 6.0)).abs() < 1e-9,
        "{pct} vs {us_rad}"
    );
    let names: Vec<&str> = v.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(names, ["IMC-s", "IMC-i", "LS-i", "PFCD"]);
    let rej: Vec<&str> = v.iter().map(|r| r[5].as_str()).collect();
    assert_eq!(rej, ["true", "true", "true", "false"], "Table 2: Y Y Y N");
    for f in [
        "fig7_pfcd_time.svg",
        "fig15_ls_i_time.svg",
        "fig16_imc_i_time.svg",
        "fig17_nyquist.svg",
        "fig12_fig19_sensitivity.svg",
    ] {
        assert!(dir.path().join("figures").join(f).exists(), "{f}");
    }
}

#[test]
fn design_writes_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(&["design", "--out", dir.path().to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("== IMC-i") && text.contains("K_f"), "{text}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("design.json")).unwrap())
            .unwrap();
    let schemes = j["schemes"].as_array().unwrap();
    assert_eq!(schemes.len(), 4);
    assert_eq!(schemes[1]["scheme"], "IMC-i");
    assert!(schemes[1]["blocks"]
        .as_array()
        .unwrap()
        .iter()
        .any(|b| b["name"] == "K_f"));
}

#[test]
fn bad_out_dir_is_an_error() {
    // A file where the output directory should be: every command fails
    // before writing anything, with a message that names the path.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("not_a_dir");
    std::fs::write(&f, b"x").unwrap();
    let out_dir = f.join("out");
    for cmd in ["models", "linear", "design"] {
        let out = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args([cmd, "--out", out_dir.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("not_a_dir"), "{cmd}: {err}");
        assert!(
            out.stdout.is_empty(),
            "{cmd} printed results before failing"
        );
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "{cmd} left files behind");
    }
}

#[test]
fn unknown_flag_is_a_usage_error() {
    for cmd in ["models", "linear", "design"] {
        let out = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
            .args([cmd, "--no-such-flag"])
            .output()
            .unwrap();
        // clap's usage-error exit status, and the flag named.
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--no-such-flag"), "{cmd}: {err}");
    }
}

/// Issue 21, item 5: another vehicle's figures are not the paper's: its
/// Nyquist plot was titled "Fig. 17"; the paper's vehicle keeps the
/// paper's figure numbers.
#[test]
// Regression test from issue 21.
fn another_vehicles_figures_carry_no_paper_figure_number() {
    let dir = tempfile::tempdir().unwrap();
    let v = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/wing16-mp.toml");
    run(&[
        "linear",
        "--vehicle",
        v.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let svg = std::fs::read_to_string(dir.path().join("figures/fig17_nyquist.svg")).unwrap();
    assert!(
        !svg.contains("Fig. 17") && svg.contains("Vehicle "),
        "{}",
        &svg[..400.min(svg.len())]
    );
    let paper = tempfile::tempdir().unwrap();
    run(&["linear", "--out", paper.path().to_str().unwrap()]);
    let svg = std::fs::read_to_string(paper.path().join("figures/fig17_nyquist.svg")).unwrap();
    assert!(svg.contains("Fig. 17"));
}

/// Issue 21, item 3: no Rust internals in what a user reads: the trim
/// method in words, counts in the singular where they are one, the
/// envelope as an interval.
#[test]
// Regression test from issue 21.
fn no_debug_formatting_in_trim_output() {
    let out = run(&["trim"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for internal in ["JsbsimThenNewton", "JsbsimTrim", "Newton {", "{ ", "..="] {
        assert!(!text.contains(internal), "{internal}: {text}");
    }
    assert!(
        text.contains("the Newton trim") || text.contains("JSBSim's trim"),
        "{text}"
    );
    assert!(!text.contains("1 Newton iterations"), "{text}");
    let o = Command::new(env!("CARGO_BIN_EXE_imcpitch"))
        .args(["trim", "--speed", "40"])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("[12, 25] m/s") && !e.contains("..="), "{e}");
}
