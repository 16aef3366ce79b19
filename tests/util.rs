//! Fixtures shared by the test modules: the built binary, spec files, the
//! analytic loop whose margins are known in closed form, and the check that
//! a refused input wrote nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use imcpitch::campaign::Margins;

/// The `imcpitch` binary this test build made, as a command to configure.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_imcpitch"))
}

/// Runs the binary with `args` and captures its exit status and output.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run imcpitch")
}

/// The captured standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The captured standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A path as the `&str` a command line takes (test paths are UTF-8).
pub fn s(p: &Path) -> &str {
    p.to_str().expect("test paths are UTF-8")
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Margins of the analytic loop `L(s) = k e^{-tau s} / s` with
/// `k = speed / 6` rad/s and `tau` the delay: crossover `w_c = k`, phase
/// margin `90 deg - k tau`, delay margin `pi/(2k) - tau`, upper gain margin
/// `(pi/2)/(k tau)` (the phase crosses -180 deg at `w = pi/(2 tau)`), no
/// lower gain margin.
pub fn analytic_margins(speed_m_s: f64, delay_s: f64) -> Margins {
    let k = speed_m_s / 6.0;
    let wpc = std::f64::consts::FRAC_PI_2 / delay_s;
    Margins {
        gm_up_db: 20.0 * (wpc / k).log10(),
        gm_low_db: f64::NEG_INFINITY,
        dm_s: std::f64::consts::FRAC_PI_2 / k - delay_s,
        pm_deg: 90.0 - (k * delay_s).to_degrees(),
        wc_rad_s: k,
        ..Margins::NAN
    }
}

/// Runs `campaign SPEC --out OUT` on a spec that must be refused: exit 2,
/// standard error naming the spec's file and every one of `names`, and no
/// output folder created.
pub fn assert_campaign_refused(spec: &Path, out: &Path, names: &[&str]) {
    let o = run(&["campaign", s(spec), "--out", s(out)]);
    let err = stderr(&o);
    let file = spec.file_name().unwrap().to_string_lossy();
    assert_eq!(o.status.code(), Some(2), "{file}: {err}");
    assert!(
        err.contains(&*file),
        "{file}: stderr does not name the file: {err}"
    );
    for name in names {
        assert!(
            err.contains(name),
            "{file}: stderr does not name `{name}`: {err}"
        );
    }
    assert!(!out.exists(), "{file}: the output folder was created");
}
