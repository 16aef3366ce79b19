//! Mass, pitch-inertia and CG dispersions of the generated aircraft.
//!
//! # Why a dispersed copy of the aircraft files
//! JSBSim's mass properties (`inertia/mass-slugs`, `inertia/iyy-slugs_ft2`,
//! `inertia/cg-x-in`) are read-only outputs of its mass balance, computed
//! from the file's `<mass_balance>` (empty weight, inertia about the empty
//! CG, CG location) plus point masses and tanks. Two ways remain to change
//! them: point masses (their weight and location properties are writable),
//! or a different `<mass_balance>`. Point masses cannot reduce the mass or
//! `Iyy` without negative weights, and a point mass in the plane of
//! symmetry adds to `Iyy` only together with `Ixx` or `Izz` (`m z^2` to
//! both `Ixx` and `Iyy`, `m x^2` to both `Iyy` and `Izz`), so mass, `Iyy` and
//! CG would not be independent and the lateral modes would move as a side
//! effect. This module therefore writes a *dispersed copy* of the aircraft
//! directory in which exactly three numbers of `<mass_balance>` change:
//! - `emptywt` = nominal mass x (1 + `mass_pct`/100),
//! - `iyy` = nominal `Iyy` x (1 + `iyy_pct`/100), about the new CG (the
//!   dispersions are independent: a heavier aircraft at `iyy_pct = 0` keeps
//!   its `Iyy`, i.e. the extra mass sits at the CG),
//! - CG `x` = nominal + `cg_pct_mac`/100 x MAC (structural frame, x aft:
//!   positive = aft, towards the neutral point, less static margin).
//!
//! Everything else is copied byte for byte, in particular the aerodynamic
//! reference point `AERORP`, which stays at the *nominal* CG where the
//! matched moment tables are defined. JSBSim transfers the aerodynamic
//! forces from `AERORP` to the actual CG, so a CG shift `dx` changes the
//! pitching moment by `C_N dx / c` (the normal-force coefficient, about
//! `CL`), i.e. `Cm_alpha` by `C_N_alpha dx / c`: the physical static-margin
//! change, with no re-derivation of the aerodynamics. The thrust lines and
//! the CG lie at `z = 0`, so a CG shift along `x` adds no thrust moment.
//!
//! # Where and when the files are written
//! The copy lives under [`cache_dir`], a per-user directory (the
//! platform's cache directory: `$XDG_CACHE_HOME` or `~/.cache` on Linux,
//! `~/Library/Caches` on macOS, `%LOCALAPPDATA%` on Windows, then
//! `imcpitch/dispersed-aircraft`; or the `IMCPITCH_DISPERSION_CACHE`
//! environment variable), never a shared fixed name in `/tmp` that another
//! user could own. An entry is a directory named by the SHA-256 of the
//! copy's files (the dispersed aircraft file and the files copied beside
//! it), so equal dispersions share one copy and a regenerated nominal
//! aircraft is never served a stale one. Before an entry is reused its
//! files are compared byte for byte with the copy they must be; an entry
//! that differs (edited, truncated, half deleted) is moved aside and
//! rebuilt, so the flown aircraft is always the dispersion the run records.
//! An entry is written once per distinct dispersion (in practice once per
//! campaign run, never per step): all files go into a private temporary
//! directory that is then renamed into place, so a concurrent reader (rayon
//! runs) sees either no copy or a complete one. A copy is about 45 KB; the
//! cache is never pruned (a 256-run Latin hypercube leaves about 11 MB)
//! and may be deleted at any time between runs. A cache that cannot be
//! written is an [`AircraftError::Write`], which a campaign treats as a
//! fault of the environment (it stops rather than record failed runs). A zero dispersion loads the nominal files themselves
//! ([`super::load_from`]), so the nominal plant is untouched.
//!
//! The generated aircraft file is the source of truth here (the refined
//! [`super::matching::Airframe`] is not persisted by `match-aircraft`): the
//! three values are parsed from it, so a dispersion always starts from the
//! aircraft that is actually flown, whatever [`super::aircraft_root`] is.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::{xml, AircraftError, PlantHypothesis};
use crate::fdm::{Fdm, FdmPaths};

/// Environment variable that overrides [`cache_dir`].
pub const CACHE_ENV: &str = "IMCPITCH_DISPERSION_CACHE";

/// Accepted range of [`MassDispersion::mass_pct`], percent.
pub const MASS_PCT_RANGE: (f64, f64) = (-50.0, 100.0);
/// Accepted range of [`MassDispersion::iyy_pct`], percent.
pub const IYY_PCT_RANGE: (f64, f64) = (-50.0, 100.0);
/// Accepted range of [`MassDispersion::cg_pct_mac`], percent of the MAC
/// (the nominal static margin is about 14 % MAC, so the range reaches well
/// past the neutral point aft: unstable airframes are legitimate campaign
/// points, they fail their flights rather than the validation).
pub const CG_PCT_MAC_RANGE: (f64, f64) = (-30.0, 30.0);

/// A dispersion of the aircraft's mass properties, in percent (all zero =
/// nominal). See the module docs for what each value changes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MassDispersion {
    /// Mass change, percent of the nominal mass (`Iyy` kept: see
    /// [`Self::iyy_pct`]).
    pub mass_pct: f64,
    /// Pitch-inertia change, percent of the nominal `Iyy` about the CG.
    pub iyy_pct: f64,
    /// CG shift along the body x axis, percent of the mean aerodynamic
    /// chord, positive aft.
    pub cg_pct_mac: f64,
}

impl MassDispersion {
    /// True when all three values are zero (the nominal aircraft).
    pub fn is_nominal(&self) -> bool {
        self.mass_pct == 0.0 && self.iyy_pct == 0.0 && self.cg_pct_mac == 0.0
    }

    /// Checks the ranges ([`MASS_PCT_RANGE`], [`IYY_PCT_RANGE`],
    /// [`CG_PCT_MAC_RANGE`]); `prefix` names the owner in the message (e.g.
    /// `jsbsim.mass`).
    ///
    /// # Errors
    /// [`AircraftError::Invalid`] naming the field, its value and the range.
    pub fn validate(&self, prefix: &str) -> Result<(), AircraftError> {
        for (name, v, (lo, hi)) in [
            ("mass_pct", self.mass_pct, MASS_PCT_RANGE),
            ("iyy_pct", self.iyy_pct, IYY_PCT_RANGE),
            ("cg_pct_mac", self.cg_pct_mac, CG_PCT_MAC_RANGE),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(AircraftError::Invalid(format!(
                    "{prefix}.{name} = {v} is outside [{lo}, {hi}] %"
                )));
            }
        }
        Ok(())
    }
}

/// The mass properties of an aircraft file (SI, structural frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassProperties {
    /// Mass, kg (`emptywt`).
    pub mass_kg: f64,
    /// Pitch inertia about the CG, kg m^2.
    pub iyy_kg_m2: f64,
    /// CG x location (structural frame, aft positive), m.
    pub x_cg_m: f64,
    /// Mean aerodynamic chord (`<chord>`), m.
    pub mac_m: f64,
}

impl MassProperties {
    /// These properties under a dispersion (see the module docs).
    pub fn dispersed(&self, d: &MassDispersion) -> MassProperties {
        MassProperties {
            mass_kg: self.mass_kg * (1.0 + d.mass_pct / 100.0),
            iyy_kg_m2: self.iyy_kg_m2 * (1.0 + d.iyy_pct / 100.0),
            x_cg_m: self.x_cg_m + d.cg_pct_mac / 100.0 * self.mac_m,
            mac_m: self.mac_m,
        }
    }
}

/// One numeric element: `(start of the value, end of the value, value)`.
fn element(
    text: &str,
    from: usize,
    open: &str,
    close: &str,
    file: &Path,
) -> Result<(usize, usize, f64), AircraftError> {
    let bad = |what: String| {
        AircraftError::Invalid(format!(
            "{}: {what} (the dispersion expects the layout written by `imcpitch match-aircraft`)",
            file.display()
        ))
    };
    let rel = text[from..]
        .find(open)
        .ok_or_else(|| bad(format!("no {open}")))?;
    let start = from + rel + open.len();
    let len = text[start..]
        .find(close)
        .ok_or_else(|| bad(format!("{open} is not closed by {close}")))?;
    let raw = text[start..start + len].trim();
    let v: f64 = raw
        .parse()
        .map_err(|_| bad(format!("{open}{raw}{close} is not a number")))?;
    if !v.is_finite() {
        return Err(bad(format!("{open}{raw}{close} is not finite")));
    }
    Ok((start, start + len, v))
}

/// The nominal mass properties of an aircraft file's text and the byte
/// ranges of the three values a dispersion rewrites (emptywt, iyy, CG x).
fn parse(text: &str, file: &Path) -> Result<(MassProperties, [(usize, usize); 3]), AircraftError> {
    let (_, _, mac_m) = element(text, 0, "<chord unit=\"M\">", "</chord>", file)?;
    let mb = text
        .find("<mass_balance>")
        .ok_or_else(|| AircraftError::Invalid(format!("{}: no <mass_balance>", file.display())))?;
    let (i0, i1, iyy) = element(text, mb, "<iyy unit=\"KG*M2\">", "</iyy>", file)?;
    let (m0, m1, mass) = element(text, mb, "<emptywt unit=\"KG\">", "</emptywt>", file)?;
    let (x0, x1, x_cg) = element(
        text,
        mb,
        "<location name=\"CG\" unit=\"M\"><x>",
        "</x>",
        file,
    )?;
    let end = text[mb..]
        .find("</mass_balance>")
        .map(|e| mb + e)
        .ok_or_else(|| {
            AircraftError::Invalid(format!("{}: <mass_balance> not closed", file.display()))
        })?;
    if [i1, m1, x1].iter().any(|&e| e > end) {
        return Err(AircraftError::Invalid(format!(
            "{}: emptywt, iyy or the CG location is not inside <mass_balance>",
            file.display()
        )));
    }
    if !(mass > 0.0 && iyy > 0.0 && mac_m > 0.0) {
        return Err(AircraftError::Invalid(format!(
            "{}: mass {mass} kg, iyy {iyy} kg m^2 and chord {mac_m} m must be positive",
            file.display()
        )));
    }
    let props = MassProperties {
        mass_kg: mass,
        iyy_kg_m2: iyy,
        x_cg_m: x_cg,
        mac_m,
    };
    Ok((props, [(m0, m1), (i0, i1), (x0, x1)]))
}

/// The aircraft file of `model` under `root`.
fn model_file(root: &Path, model: &str) -> PathBuf {
    root.join("aircraft")
        .join(model)
        .join(format!("{model}.xml"))
}

fn read(path: &Path) -> Result<String, AircraftError> {
    crate::report::read_text_within(path, crate::fdm::files::MAX_MODEL_FILE_BYTES).map_err(|e| {
        AircraftError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })
}

/// The nominal mass properties of the hypothesis' aircraft under `root`.
///
/// # Errors
/// [`AircraftError::Invalid`] naming the file when it is missing or lacks
/// one of the values.
pub fn nominal_mass_properties(
    root: &Path,
    hypothesis: PlantHypothesis,
) -> Result<MassProperties, AircraftError> {
    let path = model_file(root, hypothesis.model_name());
    Ok(parse(&read(&path)?, &path)?.0)
}

/// The aircraft file text with the three mass-balance values replaced by
/// those of `d`, and the dispersed properties. Values are written with
/// Rust's shortest round-trip formatting, so they parse back to exactly the
/// computed doubles.
///
/// # Errors
/// As [`nominal_mass_properties`]; [`MassDispersion::validate`].
pub fn disperse_aircraft_xml(
    text: &str,
    d: &MassDispersion,
    file: &Path,
) -> Result<(String, MassProperties), AircraftError> {
    d.validate("mass dispersion")?;
    let (nominal, spans) = parse(text, file)?;
    let p = nominal.dispersed(d);
    let values = [p.mass_kg, p.iyy_kg_m2, p.x_cg_m];
    let mut order: Vec<usize> = (0..3).collect();
    order.sort_by_key(|&k| spans[k].0);
    let mut out = String::with_capacity(text.len() + 64);
    let mut at = 0;
    for k in order {
        let (s, e) = spans[k];
        out.push_str(&text[at..s]);
        out.push_str(&format!("{:?}", values[k]));
        at = e;
    }
    out.push_str(&text[at..]);
    Ok((out, p))
}

/// The cache directory: `$IMCPITCH_DISPERSION_CACHE`, else the per-user
/// cache folder ([`super::store::user_cache_base`], the `directories`
/// crate's) plus `dispersed-aircraft`; without either an error (no shared
/// fallback in the temporary directory).
///
/// # Errors
/// [`AircraftError::NoCacheDir`].
pub fn cache_dir() -> Result<PathBuf, AircraftError> {
    super::store::cache_dir_from(
        std::env::var_os(CACHE_ENV),
        super::store::user_cache_base(),
        CACHE_ENV,
        "dispersed-aircraft",
    )
}

/// Creates the cache directory, private to the user (mode 0700 on Unix).
fn create_cache_dir(cache: &Path) -> Result<(), AircraftError> {
    let mut b = std::fs::DirBuilder::new();
    b.recursive(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::DirBuilderExt;
        b.mode(0o700);
    }
    b.create(cache).map_err(|e| io_err(cache, e))
}

/// Whether the entry at `dir` holds exactly the expected bytes of each
/// file (missing or unreadable files fail).
fn entry_is_intact(dir: &Path, files: &[(PathBuf, Vec<u8>)]) -> bool {
    dir.is_dir()
        && files
            .iter()
            .all(|(rel, bytes)| std::fs::read(dir.join(rel)).is_ok_and(|b| &b == bytes))
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A dispersed aircraft directory ready for [`Fdm::with_paths`].
#[derive(Debug, Clone, PartialEq)]
pub struct DispersedAircraft {
    /// The directory that plays JSBSim's `aircraft/` (holds `<model>/`).
    pub aircraft_dir: PathBuf,
    /// The nominal mass properties.
    pub nominal: MassProperties,
    /// The dispersed mass properties (as written).
    pub dispersed: MassProperties,
}

fn io_err(path: &Path, e: std::io::Error) -> AircraftError {
    AircraftError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes (once) the dispersed copy of the hypothesis' aircraft under
/// `root` into `cache` and returns where it is. Also for a zero dispersion
/// (which [`load_dispersed`] does not need): the copy then flies
/// bit-identically to the nominal files (tested), which checks the copy.
///
/// # Errors
/// [`MassDispersion::validate`]; [`AircraftError::Invalid`] for a missing or
/// unexpected nominal file; [`AircraftError::Write`] naming the path.
pub fn write_dispersed(
    root: &Path,
    hypothesis: PlantHypothesis,
    d: &MassDispersion,
    cache: &Path,
) -> Result<DispersedAircraft, AircraftError> {
    let model = hypothesis.model_name();
    let src = root.join("aircraft").join(model);
    let file = model_file(root, model);
    let text = read(&file)?;
    let nominal = parse(&text, &file)?.0;
    let (dispersed_text, dispersed) = disperse_aircraft_xml(&text, d, &file)?;
    let mdir = PathBuf::from(model);
    // The entry's files, relative to the entry: what JSBSim will read.
    let mut files = vec![(
        mdir.join(format!("{model}.xml")),
        dispersed_text.into_bytes(),
    )];
    for rel in [
        PathBuf::from("Engines").join(format!("{}.xml", xml::MOTOR_FILE)),
        PathBuf::from("Engines").join(format!("{}.xml", xml::PROP_FILE)),
        PathBuf::from(format!("{}.xml", xml::RESET_FILE)),
    ] {
        let path = src.join(&rel);
        let bytes = std::fs::read(&path).map_err(|e| AircraftError::Read {
            path: path.clone(),
            message: e.to_string(),
        })?;
        files.push((mdir.join(rel), bytes));
    }
    let mut h = Sha256::new();
    for (rel, bytes) in &files {
        super::files::feed(&mut h, rel, bytes);
    }
    // 128 bits of the digest name the entry.
    let key = format!("{model}-{}", &super::files::hex(&h.finalize())[..32]);
    let aircraft_dir = cache.join(&key);
    if !entry_is_intact(&aircraft_dir, &files) {
        create_cache_dir(cache)?;
        // Everything into a private directory, then one rename: readers see
        // no copy or a complete one.
        let tmp = cache.join(format!(
            ".{key}.tmp.{}.{}",
            std::process::id(),
            TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let write_all = || -> Result<(), AircraftError> {
            for (rel, bytes) in &files {
                let f = tmp.join(rel);
                if let Some(parent) = f.parent() {
                    std::fs::create_dir_all(parent).map_err(|e| io_err(parent, e))?;
                }
                std::fs::write(&f, bytes).map_err(|e| io_err(&f, e))?;
            }
            Ok(())
        };
        let result = write_all().and_then(|()| {
            // Another thread or process may have placed an intact entry
            // meanwhile: never move that one (a reader may be loading it).
            if entry_is_intact(&aircraft_dir, &files) {
                return Ok(());
            }
            // A damaged entry is moved aside first (never edited in place:
            // another process may be verifying it).
            let bad = aircraft_dir.exists().then(|| {
                cache.join(format!(
                    ".{key}.bad.tmp.{}.{}",
                    std::process::id(),
                    TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
                ))
            });
            if let Some(bad) = &bad {
                match std::fs::rename(&aircraft_dir, bad) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => return Err(io_err(&aircraft_dir, e)),
                }
            }
            let placed = match std::fs::rename(&tmp, &aircraft_dir) {
                Ok(()) => Ok(()),
                // Another thread or process won the race: fine if intact.
                Err(_) if entry_is_intact(&aircraft_dir, &files) => Ok(()),
                Err(e) => Err(io_err(&aircraft_dir, e)),
            };
            if let Some(bad) = &bad {
                let _ = std::fs::remove_dir_all(bad);
            }
            placed
        });
        let _ = std::fs::remove_dir_all(&tmp);
        result?;
    }
    Ok(DispersedAircraft {
        aircraft_dir,
        nominal,
        dispersed,
    })
}

/// [`super::load_from`] with a mass dispersion: the nominal files for a
/// zero dispersion, else the dispersed copy from [`write_dispersed`] in
/// [`cache_dir`] (engine and systems paths stay those of `root`).
///
/// # Errors
/// As [`write_dispersed`] and [`super::load_from`].
pub fn load_dispersed(
    root: &Path,
    hypothesis: PlantHypothesis,
    rate_hz: f64,
    d: &MassDispersion,
) -> Result<Fdm, AircraftError> {
    d.validate("mass dispersion")?;
    if d.is_nominal() {
        return super::load_from(root, hypothesis, rate_hz);
    }
    let copy = write_dispersed(root, hypothesis, d, &cache_dir()?)?;
    super::load_with_paths(
        &FdmPaths {
            root: root.to_path_buf(),
            aircraft: copy.aircraft_dir,
            engine: PathBuf::from("engine"),
            systems: PathBuf::from("systems"),
        },
        hypothesis,
        rate_hz,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "<fdm_config>\n  <metrics>\n    <chord unit=\"M\">0.2</chord>\n  </metrics>\n  <mass_balance>\n    <iyy unit=\"KG*M2\">0.01</iyy>\n    <emptywt unit=\"KG\">0.850000</emptywt>\n    <location name=\"CG\" unit=\"M\"><x>0.17</x><y>0</y><z>0</z></location>\n  </mass_balance>\n</fdm_config>\n";

    #[test]
    fn rewrites_exactly_the_three_values() {
        let d = MassDispersion {
            mass_pct: 10.0,
            iyy_pct: -20.0,
            cg_pct_mac: 5.0,
        };
        let (out, p) = disperse_aircraft_xml(SAMPLE, &d, Path::new("t.xml")).unwrap();
        // 0.85 * 1.1, 0.01 * 0.8, 0.17 + 0.05 * 0.2 in double arithmetic.
        assert_eq!(p.mass_kg, 0.85 * 1.1);
        assert_eq!(p.iyy_kg_m2, 0.01 * 0.8);
        assert_eq!(p.x_cg_m, 0.17 + 0.05 * 0.2);
        let changed: Vec<(&str, &str)> = SAMPLE
            .lines()
            .zip(out.lines())
            .filter(|(a, b)| a != b)
            .collect();
        assert_eq!(changed.len(), 3, "{changed:?}");
        assert_eq!(out.lines().count(), SAMPLE.lines().count());
        let (back, _) = parse(&out, Path::new("t.xml")).unwrap();
        assert_eq!(back.mass_kg, p.mass_kg);
        assert_eq!(back.iyy_kg_m2, p.iyy_kg_m2);
        assert_eq!(back.x_cg_m, p.x_cg_m);
    }

    #[test]
    fn validation_names_the_field() {
        for (d, field) in [
            (
                MassDispersion {
                    mass_pct: -60.0,
                    ..Default::default()
                },
                "jsbsim.mass.mass_pct",
            ),
            (
                MassDispersion {
                    iyy_pct: f64::NAN,
                    ..Default::default()
                },
                "jsbsim.mass.iyy_pct",
            ),
            (
                MassDispersion {
                    cg_pct_mac: 31.0,
                    ..Default::default()
                },
                "jsbsim.mass.cg_pct_mac",
            ),
        ] {
            let e = d.validate("jsbsim.mass").unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
        assert!(MassDispersion::default().validate("x").is_ok());
        assert!(MassDispersion::default().is_nominal());
    }

    #[test]
    fn missing_values_are_named() {
        let no_iyy = SAMPLE.replace("<iyy unit=\"KG*M2\">0.01</iyy>", "");
        let e = disperse_aircraft_xml(&no_iyy, &MassDispersion::default(), Path::new("a.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.xml") && e.contains("iyy"), "{e}");
    }

    /// r13, issue 21: the cache is per user (the platform cache folder as
    /// the `directories` crate finds it), never a fixed name in the shared
    /// temp directory: the override, else the user's folder, else an error.
    #[test]
    // Regression test from issue 13.
    fn cache_dir_is_per_user() {
        use super::super::store::cache_dir_from;
        use std::ffi::OsString;
        let over = cache_dir_from(
            Some(OsString::from("/x/c")),
            Some(PathBuf::from("/home/a/.cache/imcpitch")),
            CACHE_ENV,
            "dispersed-aircraft",
        )
        .unwrap();
        assert_eq!(over, PathBuf::from("/x/c"));
        let home = cache_dir_from(
            None,
            Some(PathBuf::from("/home/a/.cache/imcpitch")),
            CACHE_ENV,
            "dispersed-aircraft",
        )
        .unwrap();
        assert_eq!(
            home,
            PathBuf::from("/home/a/.cache/imcpitch/dispersed-aircraft")
        );
        let e = cache_dir_from(None, None, CACHE_ENV, "dispersed-aircraft")
            .unwrap_err()
            .to_string();
        assert!(e.contains(CACHE_ENV), "{e}");
    }
}
