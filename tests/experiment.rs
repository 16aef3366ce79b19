//! The paper's tables as library pipelines (`imcpitch::experiment`): the
//! paper's vehicle carries the printed values and reproduces the rows that
//! docs/findings/2026-12-24-paper-readings.md says it reproduces; another
//! vehicle carries none.

use std::path::Path;

use imcpitch::design::models::ModelVersion;
use imcpitch::design::schemes::Scheme;
use imcpitch::experiment::{table1::table1, table2::table2};
use imcpitch::vehicle::Vehicle;

#[test]
// Regression test from issue 11.
fn table1_pipeline_reproduces_the_pade_rows_and_marks_the_print() {
    let t = table1(&Vehicle::paper().unwrap()).unwrap();
    assert!(t.printed);
    assert_eq!(t.entries.len(), ModelVersion::ALL.len());
    for e in &t.entries {
        let p = e.printed.expect("printed row of the paper's vehicle");
        assert_eq!(p.version, e.version);
        assert!(e.rounded.is_some());
        assert_eq!(e.step.t_s.len(), e.step.y.len());
        assert_eq!(e.bode.omega_rad_s.len(), 600);
    }
    // The Pade rows' overshoot matches the print to its last digit
    // (77.8 / 84.4 / 84.8 %, see docs/findings/2026-12-24-paper-readings.md).
    for v in [ModelVersion::Qdp1, ModelVersion::Qdp2, ModelVersion::Qdp3] {
        let e = t.entries.iter().find(|e| e.version == v).unwrap();
        let p = e.printed.unwrap();
        assert!(
            (e.ours.os_pct - p.os_pct).abs() <= 0.05,
            "{v}: {} vs {}",
            e.ours.os_pct,
            p.os_pct
        );
    }
    let other =
        Vehicle::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/wing22-nmp.toml"))
            .unwrap();
    let t = table1(&other).unwrap();
    assert!(
        !t.printed
            && t.entries
                .iter()
                .all(|e| e.printed.is_none() && e.rounded.is_none())
    );
}

#[test]
// Regression test from issue 11.
fn table2_pipeline_gives_the_schemes_and_the_alternative_reading() {
    let t = table2(&Vehicle::paper().unwrap()).unwrap();
    assert!(t.printed);
    assert_eq!(t.entries.len(), 4);
    assert_eq!(t.shifted.len(), 4);
    let imc_i = t.entries.iter().find(|e| e.scheme == Scheme::ImcI).unwrap();
    // Ms of IMC-i on Q_d: 1.698 against the printed 1.69
    // (docs/findings/2026-12-24-paper-readings.md).
    assert!((imc_i.ms - 1.698).abs() < 5e-4, "{}", imc_i.ms);
    assert!(imc_i.rejects_disturbances);
    assert_eq!(imc_i.sensitivity[0].magnitude.len(), t.omega_rad_s.len());
    assert_eq!(imc_i.nyquist.0.len(), t.nyquist_omega_rad_s.len());
    // With the step at 0.1 s, PFCD's T_s is reproduced to 0.001 s.
    let pfcd = t.shifted.iter().find(|r| r.scheme == Scheme::Pfcd).unwrap();
    assert!(
        (pfcd.ts_s - pfcd.printed.ts_s).abs() < 1.5e-3,
        "{}",
        pfcd.ts_s
    );
}
