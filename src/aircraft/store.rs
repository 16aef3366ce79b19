//! Where aircraft folders live: the paper's two aircraft embedded in the
//! binary, and the cache of matched aircraft keyed by content.
//!
//! # The cache
//! One folder per key under [`cache_dir`] (`IMCPITCH_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/imcpitch`, else `$HOME/.cache/imcpitch`, else the
//! system's temporary directory). An entry is built in a private staging
//! folder next to it and published by one `rename` of the whole folder, so
//! a reader sees a complete entry or none; when two processes build the
//! same key at once, the first rename wins, the second finds the entry
//! there, discards its own copy and uses the winner's (identical: the build
//! is deterministic). A [`COMPLETE_FILE`] inside marks an entry as made by
//! this module; a folder without it is never used.
//!
//! # Keys
//! [`content_key`] is the 64-bit FNV-1a hash of the bytes that determine
//! the entry, in hex (not cryptographic: it guards against stale entries,
//! not against an adversary).

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::AircraftError;

/// Environment variable that overrides [`cache_dir`].
pub const CACHE_ENV: &str = "IMCPITCH_CACHE_DIR";
/// The file that marks a complete cache entry (written last, before the
/// rename that publishes the entry).
pub const COMPLETE_FILE: &str = "imcpitch-entry.txt";

/// The paper's two aircraft as committed in `aircraft/`: (path below the
/// JSBSim root, contents). Embedded at build time, so a moved or installed
/// binary still flies the default vehicle.
pub const PAPER_AIRCRAFT_FILES: [(&str, &str); 8] = [
    (
        "aircraft/imcwing-identified/imcwing-identified.xml",
        include_str!("../../aircraft/imcwing-identified/imcwing-identified.xml"),
    ),
    (
        "aircraft/imcwing-identified/reset00.xml",
        include_str!("../../aircraft/imcwing-identified/reset00.xml"),
    ),
    (
        "aircraft/imcwing-identified/Engines/imcwing_motor.xml",
        include_str!("../../aircraft/imcwing-identified/Engines/imcwing_motor.xml"),
    ),
    (
        "aircraft/imcwing-identified/Engines/imcwing_prop.xml",
        include_str!("../../aircraft/imcwing-identified/Engines/imcwing_prop.xml"),
    ),
    (
        "aircraft/imcwing-physical/imcwing-physical.xml",
        include_str!("../../aircraft/imcwing-physical/imcwing-physical.xml"),
    ),
    (
        "aircraft/imcwing-physical/reset00.xml",
        include_str!("../../aircraft/imcwing-physical/reset00.xml"),
    ),
    (
        "aircraft/imcwing-physical/Engines/imcwing_motor.xml",
        include_str!("../../aircraft/imcwing-physical/Engines/imcwing_motor.xml"),
    ),
    (
        "aircraft/imcwing-physical/Engines/imcwing_prop.xml",
        include_str!("../../aircraft/imcwing-physical/Engines/imcwing_prop.xml"),
    ),
];

/// The cache directory (see the module docs for the order).
pub fn cache_dir() -> PathBuf {
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    if let Some(p) = var(CACHE_ENV) {
        return PathBuf::from(p);
    }
    if let Some(p) = var("XDG_CACHE_HOME") {
        return PathBuf::from(p).join("imcpitch");
    }
    if let Some(p) = var("HOME") {
        return PathBuf::from(p).join(".cache").join("imcpitch");
    }
    std::env::temp_dir().join("imcpitch-cache")
}

/// 64-bit FNV-1a of `bytes`, as 16 hex digits.
///
/// # Formula
/// ```text
/// h = 0xcbf29ce484222325;  for each byte b: h = (h xor b) * 0x100000001b3  (mod 2^64)
/// ```
/// (Fowler, Noll and Vo; the published offset basis and prime.)
pub fn content_key(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Whether `root` holds the model files of both of the paper's aircraft.
pub fn holds_paper_aircraft(root: &Path) -> bool {
    super::PlantHypothesis::ALL.iter().all(|h| {
        let m = h.model_name();
        root.join("aircraft")
            .join(m)
            .join(format!("{m}.xml"))
            .is_file()
    })
}

/// The embedded paper aircraft, unpacked once into the cache (key: the
/// content of the embedded files), as a JSBSim root.
///
/// # Errors
/// [`AircraftError::Write`] when the cache cannot be written.
pub fn paper_aircraft_root() -> Result<PathBuf, AircraftError> {
    paper_aircraft_root_in(&cache_dir())
}

/// [`paper_aircraft_root`] with the cache at `cache_root`.
///
/// # Errors
/// As [`paper_aircraft_root`].
pub fn paper_aircraft_root_in(cache_root: &Path) -> Result<PathBuf, AircraftError> {
    let mut bytes = Vec::new();
    for (p, text) in PAPER_AIRCRAFT_FILES {
        bytes.extend_from_slice(p.as_bytes());
        bytes.push(0);
        bytes.extend_from_slice(text.as_bytes());
        bytes.push(0);
    }
    let key = format!("paper-{}", content_key(&bytes));
    let (dir, _) =
        get_or_build::<AircraftError>(cache_root, &key, "the paper's two aircraft", |dir| {
            for (p, text) in PAPER_AIRCRAFT_FILES {
                write_file(&dir.join(p), text.as_bytes())?;
            }
            Ok(())
        })?;
    Ok(dir)
}

/// How [`get_or_build`] got its entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Provenance {
    /// The entry was already in the cache (or another process published it
    /// while this one was building).
    Cached,
    /// This call built and published it.
    Built,
}

/// Distinguishes staging folders of concurrent builds in one process.
static STAGING_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Removes a staging folder on every way out of [`get_or_build`].
struct Staging(PathBuf);

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// The cache entry `key` (a file-name-safe string) under `root` (usually
/// [`cache_dir`]), built by `build` into an empty folder when it is
/// missing, then published atomically (see the module docs). `what` names
/// the entry in messages and in its [`COMPLETE_FILE`].
///
/// # Errors
/// What `build` returns (nothing is published then);
/// [`AircraftError::Write`] (converted with `From`) when the cache cannot
/// be written or `key` is taken by a folder this module did not make.
pub fn get_or_build<E: From<AircraftError>>(
    root: &Path,
    key: &str,
    what: &str,
    build: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(PathBuf, Provenance), E> {
    let entry = root.join(key);
    if entry.join(COMPLETE_FILE).is_file() {
        return Ok((entry, Provenance::Cached));
    }
    let werr = |path: &Path, e: std::io::Error| AircraftError::Write {
        path: path.to_path_buf(),
        message: format!("{e} (the aircraft cache; set {CACHE_ENV} to another folder)"),
    };
    fs::create_dir_all(root).map_err(|e| E::from(werr(root, e)))?;
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let staging = Staging(root.join(format!(
        ".{key}.staging-{}-{}-{nanos}",
        std::process::id(),
        STAGING_COUNTER.fetch_add(1, Ordering::Relaxed)
    )));
    fs::create_dir(&staging.0).map_err(|e| E::from(werr(&staging.0, e)))?;
    build(&staging.0)?;
    write_file(
        &staging.0.join(COMPLETE_FILE),
        format!("{what}\nkey {key}\n").as_bytes(),
    )
    .map_err(E::from)?;
    match fs::rename(&staging.0, &entry) {
        Ok(()) => {
            if let Ok(d) = fs::File::open(root) {
                let _ = d.sync_all();
            }
            Ok((entry, Provenance::Built))
        }
        // Another process published the same key first: use its entry.
        Err(_) if entry.join(COMPLETE_FILE).is_file() => Ok((entry, Provenance::Cached)),
        Err(e) => Err(E::from(AircraftError::Write {
            path: entry.clone(),
            message: format!(
                "cannot publish the cache entry ({e}); a folder of that name without {COMPLETE_FILE} \
                 is in the way: remove it"
            ),
        })),
    }
}

/// Writes one file (and its missing parents) atomically.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), AircraftError> {
    crate::report::write_atomic(path, bytes).map_err(|e| AircraftError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        // FNV-1a 64 of "" is the offset basis; of "a" and "foobar" as
        // listed by the algorithm's authors.
        assert_eq!(content_key(b""), "cbf29ce484222325");
        assert_eq!(content_key(b"a"), "af63dc4c8601ec8c");
        assert_eq!(content_key(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn every_committed_aircraft_file_is_embedded() {
        // A file the generator adds to aircraft/imcwing-*/ and the list
        // forgets would be missing from a relocated binary.
        fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
            for e in fs::read_dir(dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    walk(&p, out);
                } else {
                    out.push(p);
                }
            }
        }
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files = Vec::new();
        for h in super::super::PlantHypothesis::ALL {
            walk(&root.join("aircraft").join(h.model_name()), &mut files);
        }
        let mut listed: Vec<PathBuf> = PAPER_AIRCRAFT_FILES
            .iter()
            .map(|(p, _)| root.join(p))
            .collect();
        files.sort();
        listed.sort();
        assert_eq!(files, listed);
        assert!(holds_paper_aircraft(root));
        assert!(!holds_paper_aircraft(Path::new("/nonexistent")));
    }

    #[test]
    fn a_racing_build_uses_the_published_entry_and_a_failed_one_publishes_nothing() {
        let tmp = std::env::temp_dir().join(format!("imcpitch-store-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&tmp);
        // A failing build leaves no entry and no staging folder.
        let r = get_or_build::<AircraftError>(&tmp, "k1", "test", |_| {
            Err(AircraftError::Invalid("no".into()))
        });
        assert!(r.is_err());
        assert!(!tmp.join("k1").exists());
        assert_eq!(fs::read_dir(&tmp).unwrap().count(), 0);
        // Build inside build: the inner call publishes first (as a second
        // process would), the outer one then finds the entry and uses it.
        let (dir, how) = get_or_build::<AircraftError>(&tmp, "k2", "test", |d| {
            fs::write(d.join("who"), "outer").unwrap();
            let (inner, how) = get_or_build::<AircraftError>(&tmp, "k2", "test", |d2| {
                fs::write(d2.join("who"), "inner").unwrap();
                Ok(())
            })
            .unwrap();
            assert_eq!(how, Provenance::Built);
            assert_eq!(inner, tmp.join("k2"));
            Ok(())
        })
        .unwrap();
        assert_eq!(how, Provenance::Cached);
        assert_eq!(fs::read_to_string(dir.join("who")).unwrap(), "inner");
        // Only the entry is left: the loser's staging folder is gone.
        assert_eq!(fs::read_dir(&tmp).unwrap().count(), 1);
        let (_, how) =
            get_or_build::<AircraftError>(&tmp, "k2", "test", |_| unreachable!()).unwrap();
        assert_eq!(how, Provenance::Cached);
        let _ = fs::remove_dir_all(&tmp);
    }
}
