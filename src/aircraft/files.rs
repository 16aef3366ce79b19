//! The aircraft files on disk as content: SHA-256 digests of a model's
//! directory (campaign provenance: shards or resumed sessions flown with
//! different aircraft files must not be mixed) and of a set of files (the
//! dispersion cache's entries, verified before reuse).
//!
//! Ref: FIPS 180-4, *Secure Hash Standard* (SHA-256), through the `sha2`
//! crate.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use super::{AircraftError, PlantHypothesis};

/// Lower-case hex of a digest.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 (hex) of one file's bytes.
///
/// # Errors
/// [`AircraftError::Read`] naming the file.
pub fn file_sha256(path: &Path) -> Result<String, AircraftError> {
    let bytes = crate::report::read_limited(path, crate::fdm::files::MAX_MODEL_FILE_BYTES)
        .map_err(|e| AircraftError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    Ok(hex(&Sha256::digest(&bytes)))
}

/// Feeds one file into a digest: its relative path, a NUL, its length
/// (8 bytes, little-endian) and its bytes, so that no two different sets
/// of (path, content) give the same stream.
pub(crate) fn feed(h: &mut Sha256, rel: &Path, bytes: &[u8]) {
    h.update(rel.to_string_lossy().as_bytes());
    h.update([0u8]);
    h.update((bytes.len() as u64).to_le_bytes());
    h.update(bytes);
}

fn read_err(path: &Path, e: std::io::Error) -> AircraftError {
    AircraftError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Every file below `dir` (symbolic links followed), as paths relative to
/// `dir`, sorted.
pub(crate) fn list(dir: &Path) -> Result<Vec<PathBuf>, AircraftError> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let abs = dir.join(&rel);
        for entry in std::fs::read_dir(&abs).map_err(|e| read_err(&abs, e))? {
            let entry = entry.map_err(|e| read_err(&abs, e))?;
            let path = entry.path();
            let meta = std::fs::metadata(&path).map_err(|e| read_err(&path, e))?;
            let child = rel.join(entry.file_name());
            if meta.is_dir() {
                stack.push(child);
            } else {
                out.push(child);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// SHA-256 (hex) of the aircraft files of the hypotheses' models under
/// `root`: every file below `root/aircraft/<model>/`, models in the order
/// given, files in sorted relative-path order, each fed as its path, its
/// length and its content.
///
/// # Formula
/// ```text
/// H = SHA-256( for each model m: m NUL, for each file f of m: path(f) NUL len(f) bytes(f) )
/// ```
///
/// # Errors
/// [`AircraftError::Read`] naming the directory or file that cannot be
/// read (a missing aircraft root included).
pub fn files_sha256(root: &Path, hypotheses: &[PlantHypothesis]) -> Result<String, AircraftError> {
    let mut h = Sha256::new();
    for &hypothesis in hypotheses {
        let model = hypothesis.model_name();
        let dir = root.join("aircraft").join(model);
        h.update(model.as_bytes());
        h.update([0u8]);
        for rel in list(&dir)? {
            let path = dir.join(&rel);
            let bytes = crate::report::read_limited(&path, crate::fdm::files::MAX_MODEL_FILE_BYTES)
                .map_err(|e| AircraftError::Read {
                    path: path.clone(),
                    message: e.to_string(),
                })?;
            feed(&mut h, &rel, &bytes);
        }
    }
    Ok(hex(&h.finalize()))
}

/// SHA-256 (hex) of every file model `model` flies with under `paths`
/// ([`crate::fdm::files::model_files`]: its folder, and the engines,
/// thrusters and systems it names from the shared folders), each fed as
/// its path relative to the JSBSim root, its length and its content.
///
/// # Errors
/// [`AircraftError::Read`] naming the file or folder that cannot be read.
pub fn model_files_sha256(
    paths: &crate::fdm::FdmPaths,
    model: &str,
) -> Result<String, AircraftError> {
    let files = crate::fdm::files::model_files(paths, model).map_err(|e| AircraftError::Read {
        path: paths.root.join(&paths.aircraft).join(model),
        message: e.to_string(),
    })?;
    let mut h = Sha256::new();
    for f in files {
        let bytes = crate::report::read_limited(&f, crate::fdm::files::MAX_MODEL_FILE_BYTES)
            .map_err(|e| AircraftError::Read {
                path: f.clone(),
                message: e.to_string(),
            })?;
        let rel = f.strip_prefix(&paths.root).unwrap_or(&f);
        feed(&mut h, rel, &bytes);
    }
    Ok(hex(&h.finalize()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_reference_value() {
        // FIPS 180-4 example: SHA-256("abc").
        assert_eq!(
            hex(&Sha256::digest(b"abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn hash_tracks_content_and_names_a_missing_root() {
        let dir = tempfile::tempdir().unwrap();
        let model = dir
            .path()
            .join("aircraft")
            .join(PlantHypothesis::Identified.model_name());
        std::fs::create_dir_all(model.join("Engines")).unwrap();
        std::fs::write(model.join("a.xml"), b"<a/>").unwrap();
        std::fs::write(model.join("Engines/m.xml"), b"<m/>").unwrap();
        let h = [PlantHypothesis::Identified];
        let a = files_sha256(dir.path(), &h).unwrap();
        assert_eq!(a, files_sha256(dir.path(), &h).unwrap());
        std::fs::write(model.join("Engines/m.xml"), b"<m />").unwrap();
        assert_ne!(a, files_sha256(dir.path(), &h).unwrap());
        let e = files_sha256(&dir.path().join("nowhere"), &h)
            .unwrap_err()
            .to_string();
        assert!(e.contains("nowhere"), "{e}");
    }
}
