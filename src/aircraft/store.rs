//! Where aircraft folders live: the paper's two aircraft embedded in the
//! binary, and the cache of matched aircraft keyed by content.
//!
//! # The cache
//! One folder per key under [`cache_dir`] (`IMCPITCH_CACHE_DIR`, else the
//! user's own cache folder as the `directories` crate finds it:
//! `$XDG_CACHE_HOME/imcpitch` or `~/.cache/imcpitch` on Linux, the home
//! folder taken from the password database when `HOME` is unset). There is
//! no shared fallback: without a per-user folder it is an error that says
//! to set `IMCPITCH_CACHE_DIR` (a fixed folder in the shared temporary
//! directory would let another user plant an aircraft there). An entry is
//! built in a private staging folder next to it and published by one
//! `rename` of the whole folder, so a reader sees a complete entry or none;
//! when two processes build the same key at once, the first rename wins,
//! the second finds the entry there, discards its own copy and uses the
//! winner's (identical: the build is deterministic).
//!
//! # Verified before use
//! The entry's [`COMPLETE_FILE`] (written last, before the publishing
//! rename) records the SHA-256 of the entry's canonical form: every other
//! file, in sorted relative-path order, each as its path, a NUL, its length
//! and its bytes ([`entry_sha256`]). Every use recomputes it; an entry
//! whose files differ (edited by hand, truncated, a file added or gone) or
//! that has no record is not used: it is rebuilt and replaced (moved aside,
//! never edited in place, since another process may be reading it).
//!
//! # Keys
//! [`content_key`] is the SHA-256 of the bytes that determine the entry
//! (128 bits of it, in hex).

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
///
/// # Errors
/// [`AircraftError::NoCacheDir`] when neither `IMCPITCH_CACHE_DIR` nor a
/// per-user cache folder is there.
pub fn cache_dir() -> Result<PathBuf, AircraftError> {
    cache_dir_from(
        std::env::var_os(CACHE_ENV),
        user_cache_base(),
        CACHE_ENV,
        "",
    )
}

/// The user's own cache folder for this program (`$XDG_CACHE_HOME/imcpitch`,
/// `~/.cache/imcpitch`, ...: the `directories` crate's), if there is one.
pub fn user_cache_base() -> Option<PathBuf> {
    directories::ProjectDirs::from("", "", "imcpitch").map(|d| d.cache_dir().to_path_buf())
}

/// A cache folder: the override `over` (a non-empty environment value),
/// else `sub` below the per-user `base`, else an error naming `env`.
///
/// # Errors
/// [`AircraftError::NoCacheDir`].
pub(crate) fn cache_dir_from(
    over: Option<std::ffi::OsString>,
    base: Option<PathBuf>,
    env: &'static str,
    sub: &str,
) -> Result<PathBuf, AircraftError> {
    if let Some(p) = over.filter(|v| !v.is_empty()) {
        return Ok(PathBuf::from(p));
    }
    match base.filter(|b| b.is_absolute()) {
        Some(b) if sub.is_empty() => Ok(b),
        Some(b) => Ok(b.join(sub)),
        None => Err(AircraftError::NoCacheDir { env }),
    }
}

/// SHA-256 of `bytes`, 128 bits of it as 32 hex digits (a cache key).
///
/// Ref: FIPS 180-4 (SHA-256), through the `sha2` crate.
pub fn content_key(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    super::files::hex(&Sha256::digest(bytes))[..32].to_string()
}

/// SHA-256 (hex) of the canonical form of the cache entry `dir`: every file
/// below it except [`COMPLETE_FILE`], in sorted relative-path order, each
/// fed as its path, a NUL, its length and its bytes.
///
/// # Errors
/// [`AircraftError::Read`] naming what cannot be read.
pub fn entry_sha256(dir: &Path) -> Result<String, AircraftError> {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    for rel in super::files::list(dir)? {
        if rel == Path::new(COMPLETE_FILE) {
            continue;
        }
        let path = dir.join(&rel);
        let bytes = crate::report::read_limited(&path, crate::fdm::files::MAX_MODEL_FILE_BYTES)
            .map_err(|e| AircraftError::Read {
                path: path.clone(),
                message: e.to_string(),
            })?;
        super::files::feed(&mut h, &rel, &bytes);
    }
    Ok(super::files::hex(&h.finalize()))
}

/// What a cache entry's check found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum EntryState {
    /// No entry of that key.
    Missing,
    /// The entry's files are those its record names.
    Intact,
    /// An entry whose files differ from its record (or without a record):
    /// why.
    Damaged(String),
}

/// Checks the cache entry `entry` against its [`COMPLETE_FILE`] record
/// (see the module docs).
pub fn check_entry(entry: &Path) -> EntryState {
    let record = entry.join(COMPLETE_FILE);
    if !entry.exists() {
        return EntryState::Missing;
    }
    let text = match crate::report::read_text_within(&record, 64 << 10) {
        Ok(t) => t,
        Err(e) => return EntryState::Damaged(format!("its record {COMPLETE_FILE}: {e}")),
    };
    let Some(want) = text.lines().find_map(|l| l.strip_prefix("sha256 ")) else {
        return EntryState::Damaged(format!("its record {COMPLETE_FILE} names no SHA-256"));
    };
    match entry_sha256(entry) {
        Ok(got) if got == want.trim() => EntryState::Intact,
        Ok(got) => EntryState::Damaged(format!(
            "its files hash to {got}, its record says {}",
            want.trim()
        )),
        Err(e) => EntryState::Damaged(e.to_string()),
    }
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
    paper_aircraft_root_in(&cache_dir()?)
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
pub enum EntryOrigin {
    /// The entry was already in the cache, intact (or another process
    /// published it while this one was building).
    Cached,
    /// This call built and published it.
    Built,
    /// The entry was there but its files differed from its record: this
    /// call rebuilt it and replaced it.
    Rebuilt,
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

/// A private folder name next to the entries: `.<key>.<what>-<pid>-<n>-<ns>`.
fn private_name(root: &Path, key: &str, what: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    root.join(format!(
        ".{key}.{what}-{}-{}-{nanos}",
        std::process::id(),
        STAGING_COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

/// The cache entry `key` (a file-name-safe string) under `root` (usually
/// [`cache_dir`]), verified against its record before it is used; built by
/// `build` into an empty folder when it is missing or damaged, then
/// published atomically (see the module docs). `what` names the entry in
/// messages and in its [`COMPLETE_FILE`].
///
/// # Errors
/// What `build` returns (nothing is published then);
/// [`AircraftError::Write`] (converted with `From`) when the cache cannot
/// be written.
pub fn get_or_build<E: From<AircraftError>>(
    root: &Path,
    key: &str,
    what: &str,
    build: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(PathBuf, EntryOrigin), E> {
    let entry = root.join(key);
    let damaged = match check_entry(&entry) {
        EntryState::Intact => return Ok((entry, EntryOrigin::Cached)),
        EntryState::Missing => false,
        EntryState::Damaged(_) => true,
    };
    let werr = |path: &Path, e: std::io::Error| AircraftError::Write {
        path: path.to_path_buf(),
        message: format!("{e} (the aircraft cache; set {CACHE_ENV} to another folder)"),
    };
    let mut b = fs::DirBuilder::new();
    b.recursive(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::DirBuilderExt;
        b.mode(0o700);
    }
    b.create(root).map_err(|e| E::from(werr(root, e)))?;
    let staging = Staging(private_name(root, key, "staging"));
    fs::create_dir(&staging.0).map_err(|e| E::from(werr(&staging.0, e)))?;
    build(&staging.0)?;
    let digest = entry_sha256(&staging.0).map_err(E::from)?;
    write_file(
        &staging.0.join(COMPLETE_FILE),
        format!("{what}\nkey {key}\nsha256 {digest}\n").as_bytes(),
    )
    .map_err(E::from)?;
    // A damaged entry is moved aside (never edited in place: a reader may
    // hold its files), then the new one takes its name.
    let aside = damaged.then(|| private_name(root, key, "damaged"));
    if let Some(a) = &aside {
        match fs::rename(&entry, a) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(E::from(werr(&entry, e))),
        }
    }
    let published = fs::rename(&staging.0, &entry);
    if let Some(a) = &aside {
        let _ = fs::remove_dir_all(a);
    }
    match published {
        Ok(()) => {
            if let Ok(d) = fs::File::open(root) {
                let _ = d.sync_all();
            }
            Ok((
                entry,
                if damaged {
                    EntryOrigin::Rebuilt
                } else {
                    EntryOrigin::Built
                },
            ))
        }
        // Another process published the same key first: use its entry.
        Err(_) if check_entry(&entry) == EntryState::Intact => Ok((entry, EntryOrigin::Cached)),
        Err(e) => Err(E::from(AircraftError::Write {
            path: entry.clone(),
            message: format!(
                "cannot publish the cache entry ({e}); a folder of that name that is not an intact \
                 entry is in the way: remove it"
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
    fn content_key_is_sha256() {
        // FIPS 180-4: SHA-256("abc"), its first 128 bits.
        assert_eq!(content_key(b"abc"), "ba7816bf8f01cfea414140de5dae2223");
    }

    /// Issue 21, item 9: no shared fallback folder: the override, else the
    /// user's own folder, else an error naming the variable to set.
    #[test]
    // Regression test from issue 21.
    fn cache_dir_is_per_user_or_an_error() {
        let os = |s: &str| Some(std::ffi::OsString::from(s));
        assert_eq!(
            cache_dir_from(
                os("/x/c"),
                Some("/home/a/.cache/imcpitch".into()),
                CACHE_ENV,
                ""
            )
            .unwrap(),
            PathBuf::from("/x/c")
        );
        assert_eq!(
            cache_dir_from(
                None,
                Some("/home/a/.cache/imcpitch".into()),
                CACHE_ENV,
                "sub"
            )
            .unwrap(),
            PathBuf::from("/home/a/.cache/imcpitch/sub")
        );
        let e = cache_dir_from(os(""), None, CACHE_ENV, "")
            .unwrap_err()
            .to_string();
        assert!(e.contains(CACHE_ENV), "{e}");
        assert!(cache_dir_from(None, Some("relative".into()), CACHE_ENV, "").is_err());
        if let Some(b) = user_cache_base() {
            assert!(
                !b.starts_with(std::env::temp_dir()) || b.starts_with("/root"),
                "{b:?}"
            );
        }
    }

    /// Issue 21, item 9: the cache is verified before use: an entry edited
    /// by hand (or with a file added, or without its record) is rebuilt
    /// and replaced, never used.
    #[test]
    // Regression test from issue 21.
    fn a_damaged_cache_entry_is_rebuilt_not_used() {
        let tmp = tempfile::tempdir().unwrap();
        let build = |d: &Path| -> Result<(), AircraftError> {
            fs::create_dir_all(d.join("aircraft")).unwrap();
            fs::write(d.join("aircraft/a.xml"), "<good/>").unwrap();
            Ok(())
        };
        let (dir, how) = get_or_build(tmp.path(), "k", "test", build).unwrap();
        assert_eq!(how, EntryOrigin::Built);
        assert_eq!(check_entry(&dir), EntryState::Intact);
        let (_, how) =
            get_or_build::<AircraftError>(tmp.path(), "k", "test", |_| unreachable!()).unwrap();
        assert_eq!(how, EntryOrigin::Cached);
        for damage in [
            |d: &Path| fs::write(d.join("aircraft/a.xml"), "<planted/>").unwrap(),
            |d: &Path| fs::write(d.join("aircraft/b.xml"), "<extra/>").unwrap(),
            |d: &Path| fs::remove_file(d.join(COMPLETE_FILE)).unwrap(),
        ] {
            damage(&dir);
            assert!(matches!(check_entry(&dir), EntryState::Damaged(_)));
            let (d2, how) = get_or_build(tmp.path(), "k", "test", build).unwrap();
            assert_eq!(how, EntryOrigin::Rebuilt);
            assert_eq!(
                fs::read_to_string(d2.join("aircraft/a.xml")).unwrap(),
                "<good/>"
            );
            assert!(!d2.join("aircraft/b.xml").exists());
            assert_eq!(check_entry(&d2), EntryState::Intact);
        }
        // Nothing left beside the entry.
        assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);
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
        let holder = tempfile::tempdir().unwrap();
        let tmp = holder.path().join("cache");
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
            assert_eq!(how, EntryOrigin::Built);
            assert_eq!(inner, tmp.join("k2"));
            Ok(())
        })
        .unwrap();
        assert_eq!(how, EntryOrigin::Cached);
        assert_eq!(fs::read_to_string(dir.join("who")).unwrap(), "inner");
        // Only the entry is left: the loser's staging folder is gone.
        assert_eq!(fs::read_dir(&tmp).unwrap().count(), 1);
        let (_, how) =
            get_or_build::<AircraftError>(&tmp, "k2", "test", |_| unreachable!()).unwrap();
        assert_eq!(how, EntryOrigin::Cached);
        let _ = fs::remove_dir_all(&tmp);
    }
}
