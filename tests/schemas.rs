//! Issue 21, item 7: every JSON file the program writes validates against
//! its schema in `docs/schemas/` (JSON Schema 2020-12, through the
//! `jsonschema` crate): real outputs of `design`, `fly` (with a verdict),
//! a campaign on the linear plant (summary, verdict, manifest), `trim
//! --out` and `linearize --out` on the paper's wing, and the committed
//! results of the default campaign. NaN is `null` in every one of them.

use crate::util;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Validates `file` against `docs/schemas/<schema>`, listing every error.
fn validate(schema: &str, file: &Path) {
    let s = read_json(&root().join("docs/schemas").join(schema));
    let v = jsonschema::validator_for(&s).unwrap_or_else(|e| panic!("{schema}: {e}"));
    let instance = read_json(file);
    let errors: Vec<String> = v
        .iter_errors(&instance)
        .map(|e| format!("{} at {}", e, e.instance_path))
        .collect();
    assert!(
        errors.is_empty(),
        "{} against {schema}:\n{}",
        file.display(),
        errors.join("\n")
    );
    let text = std::fs::read_to_string(file).unwrap();
    assert!(
        !text.contains("NaN"),
        "{}: NaN is null in JSON",
        file.display()
    );
}

#[test]
// Regression test from issue 21.
fn every_json_output_validates_against_its_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let ok = |o: std::process::Output, what: &str| {
        assert!(
            o.status.code().is_some_and(|c| c <= 1),
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let design = d.join("design");
    ok(util::run(&["design", "--out", &s(&design)]), "design");
    validate("design.schema.json", &design.join("design.json"));

    let req = d.join("req.toml");
    std::fs::write(
        &req,
        "[requirements]\nts_s = { max = 5.0 }\nfailure_rate = { max = 0.0 }\n",
    )
    .unwrap();
    let fly = d.join("fly");
    ok(
        util::run(&[
            "fly",
            "--plant",
            "linear",
            "--scenario",
            "small",
            "--out",
            &s(&fly),
            "--require",
            &s(&req),
        ]),
        "fly",
    );
    validate("flight.schema.json", &fly.join("imc-i_linear_small.json"));
    validate(
        "verdict.schema.json",
        &fly.join("imc-i_linear_small.verdict.json"),
    );

    let spec = d.join("c.toml");
    std::fs::write(
        &spec,
        "name = \"schemas\"\nseed = 7\nsampling = \"grid\"\nschemes = [\"imc-i\"]\nplants = [\"linear\"]\n\
         [flight]\nscenario = \"small\"\nduration_s = 4.0\n[dispersions]\ndelay_s = { values = [0.04, 0.1] }\n\
         speed_m_s = { values = [15.0, 18.0] }\n[margins]\nenabled = true\nprobe_duration_s = 5.0\n\
         gain_iterations = 2\ndelay_iterations = 3\nfrequency_points = 3\n[requirements]\n\
         nl_pm_deg = { min = 30.0 }\nnl_gm_low_db = { max = -1.0 }\nfailure_rate = { max = 0.0 }\n",
    )
    .unwrap();
    let c = d.join("campaign");
    ok(
        util::run(&["campaign", &s(&spec), "--out", &s(&c), "-q"]),
        "campaign",
    );
    validate("summary.schema.json", &c.join("summary.json"));
    validate("verdict.schema.json", &c.join("verdict.json"));
    validate("manifest.schema.json", &c.join("manifest.json"));
    // The infinite lower gain margins are "-inf" in verdict.json.
    assert!(std::fs::read_to_string(c.join("verdict.json"))
        .unwrap()
        .contains("\"-inf\""));

    let trim = d.join("trim.json");
    ok(util::run(&["trim", "--out", &s(&trim)]), "trim");
    validate("trim.schema.json", &trim);
    let lin = d.join("lin.json");
    ok(
        util::run(&["linearize", "--plant", "physical", "--out", &s(&lin)]),
        "linearize",
    );
    validate("linearization.schema.json", &lin);
    // The export is usable as it stands: the matrices have the sizes of
    // their signals, and the transfer function is a vehicle file's model.
    let j = read_json(&lin);
    let ss = &j["state_space"];
    let nx = ss["states"].as_array().unwrap().len();
    let nu = ss["inputs"].as_array().unwrap().len();
    assert_eq!(ss["a"].as_array().unwrap().len(), nx);
    assert_eq!(ss["b"][0].as_array().unwrap().len(), nu);
    let tf = &j["pitch_transfer_function"];
    let num: Vec<f64> = tf["num"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let den: Vec<f64> = tf["den"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(den[0], 1.0, "descending, monic: {den:?}");
    imcpitch::lti::TransferFunction::from_descending(&num, &den, 0.0).unwrap();

    // The committed results of the default campaign and of `design`.
    let results = root().join("results");
    validate("design.schema.json", &results.join("design.json"));
    for (schema, file) in [
        ("summary.schema.json", "summary.json"),
        ("verdict.schema.json", "verdict.json"),
        ("manifest.schema.json", "manifest.json"),
    ] {
        validate(schema, &results.join("campaign-default").join(file));
    }
}
