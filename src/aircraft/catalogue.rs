//! JSBSim's aircraft catalogue: the models that ship in the JSBSim 1.3.3
//! source package (`aircraft/`, with the `engine/` and `systems/` they
//! use), and a user's own model folder, as a place JSBSim loads from.
//!
//! # Where the catalogue is ([`catalogue_root`])
//! 1. `IMCPITCH_JSBSIM_ROOT` ([`JSBSIM_ROOT_ENV`]), when set: a folder
//!    holding `aircraft/`, `engine/`, `systems/` (an unpacked
//!    `jsbsim-1.3.3` source package);
//! 2. the source package `jsbsim-sys`'s build script fetched and unpacked
//!    into its cache ([`jsbsim_sys::SOURCE_ROOT`]), when it is still there
//!    (a binary used where it was built);
//! 3. otherwise [`AircraftError::CatalogueMissing`], saying how to get it
//!    ([`CATALOGUE_HINT`]).
//!
//! Nothing of JSBSim's catalogue is copied into this repository.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::AircraftError;
use crate::fdm::FdmPaths;

/// Environment variable naming a JSBSim root (it holds `aircraft/`,
/// `engine/`, `systems/`) that replaces the build's catalogue.
pub const JSBSIM_ROOT_ENV: &str = "IMCPITCH_JSBSIM_ROOT";

/// How to get the catalogue when it is not found.
pub const CATALOGUE_HINT: &str = "JSBSim's aircraft catalogue comes with its 1.3.3 source \
    package, which the build unpacks into its cache (JSBSIM_CACHE_DIR, else \
    <target>/jsbsim-cache); for a binary moved away from its build, get the package \
    (`python3 -m pip download --no-deps --no-binary jsbsim jsbsim==1.3.3`), unpack it and set \
    IMCPITCH_JSBSIM_ROOT to its jsbsim-1.3.3 folder (the one holding aircraft/, engine/, \
    systems/); or give the vehicle your own model with [aircraft] root = \"DIR\" and model = \
    \"NAME\"";

/// Where an aircraft model is loaded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelSource {
    /// JSBSim's catalogue ([`catalogue_root`]).
    Catalogue,
    /// A user's folder holding `aircraft/<model>/<model>.xml`.
    User,
}

/// A JSBSim aircraft model and the paths an executive loads it with.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelLocation {
    /// The model (directory and file) name.
    pub model: String,
    /// The executive's paths (`paths.root/paths.aircraft/<model>/<model>.xml`).
    pub paths: FdmPaths,
    /// Catalogue or user folder.
    pub source: ModelSource,
}

impl ModelLocation {
    /// The model's main file.
    pub fn model_file(&self) -> PathBuf {
        self.paths
            .root
            .join(&self.paths.aircraft)
            .join(&self.model)
            .join(format!("{}.xml", self.model))
    }
}

/// Whether `root` looks like a JSBSim root with a catalogue (it holds
/// `aircraft/` and `engine/`).
fn holds_catalogue(root: &Path) -> bool {
    root.join("aircraft").is_dir() && root.join("engine").is_dir()
}

/// The JSBSim root holding the catalogue (see the module docs for the
/// order).
///
/// # Errors
/// [`AircraftError::CatalogueMissing`] when `IMCPITCH_JSBSIM_ROOT` names a
/// folder without `aircraft/` and `engine/`, or when neither it nor the
/// build's source package is there.
pub fn catalogue_root() -> Result<PathBuf, AircraftError> {
    if let Some(p) = std::env::var_os(JSBSIM_ROOT_ENV).filter(|p| !p.is_empty()) {
        let root = PathBuf::from(p);
        if holds_catalogue(&root) {
            return Ok(root);
        }
        return Err(AircraftError::CatalogueMissing {
            tried: format!(
                "{JSBSIM_ROOT_ENV}={} holds no aircraft/ and engine/",
                root.display()
            ),
            hint: CATALOGUE_HINT,
        });
    }
    let built = PathBuf::from(jsbsim_sys::SOURCE_ROOT);
    if !jsbsim_sys::SOURCE_ROOT.is_empty() && holds_catalogue(&built) {
        return Ok(built);
    }
    Err(AircraftError::CatalogueMissing {
        tried: format!(
            "the build's source package {} is gone and {JSBSIM_ROOT_ENV} is not set",
            built.display()
        ),
        hint: CATALOGUE_HINT,
    })
}

/// The models under `root/aircraft/`: every folder `<name>` holding
/// `<name>.xml`, sorted.
///
/// # Errors
/// [`AircraftError::Read`] when the folder cannot be listed.
pub fn models_in(root: &Path) -> Result<Vec<String>, AircraftError> {
    let dir = root.join("aircraft");
    let rd = std::fs::read_dir(&dir).map_err(|e| AircraftError::Read {
        path: dir.clone(),
        message: e.to_string(),
    })?;
    let mut out: Vec<String> = rd
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_str()?.to_owned();
            e.path()
                .join(format!("{name}.xml"))
                .is_file()
                .then_some(name)
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Levenshtein distance of two strings, case-insensitive (insertions,
/// deletions and substitutions of one character each cost 1).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The names of `names` close to `name`, closest first (at most five): an
/// edit distance of at most `max(2, len/3)`, or one containing the other
/// (case-insensitive).
pub fn close_names(name: &str, names: &[String]) -> Vec<String> {
    let lower = name.to_lowercase();
    let limit = (name.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &String)> = names
        .iter()
        .filter_map(|n| {
            let d = edit_distance(name, n);
            let l = n.to_lowercase();
            let contains = !lower.is_empty() && (l.contains(&lower) || lower.contains(&l));
            (d <= limit || contains).then_some((d, n))
        })
        .collect();
    scored.sort();
    scored.into_iter().take(5).map(|(_, n)| n.clone()).collect()
}

/// A model of the catalogue by name.
///
/// # Errors
/// [`AircraftError::CatalogueMissing`] (see [`catalogue_root`]);
/// [`AircraftError::UnknownModel`] listing the close names.
pub fn catalogue_model(name: &str) -> Result<ModelLocation, AircraftError> {
    let root = catalogue_root()?;
    let names = models_in(&root)?;
    if !names.iter().any(|n| n == name) {
        return Err(AircraftError::UnknownModel {
            name: name.to_owned(),
            dir: root.join("aircraft"),
            close: close_names(name, &names),
        });
    }
    Ok(ModelLocation {
        model: name.to_owned(),
        paths: FdmPaths::new(&root),
        source: ModelSource::Catalogue,
    })
}

/// A user's model `root/aircraft/<model>/<model>.xml`. Engines and systems
/// are searched in the model's own `Engines/` and `Systems/` first (JSBSim's
/// rule), then in `root/engine` and `root/systems` when those exist, else in
/// the catalogue's (a user model may use JSBSim's engine library).
///
/// # Errors
/// [`AircraftError::UnknownModel`] listing the close names when the file is
/// missing; [`AircraftError::Read`] when `root/aircraft` cannot be listed.
pub fn user_model(root: &Path, model: &str) -> Result<ModelLocation, AircraftError> {
    let file = root
        .join("aircraft")
        .join(model)
        .join(format!("{model}.xml"));
    if !file.is_file() {
        let close = if root.join("aircraft").is_dir() {
            close_names(model, &models_in(root)?)
        } else {
            Vec::new()
        };
        return Err(AircraftError::UnknownModel {
            name: model.to_owned(),
            dir: root.join("aircraft"),
            close,
        });
    }
    let catalogue = catalogue_root().ok();
    let dir_or = |own: &str| -> PathBuf {
        match &catalogue {
            Some(c) if !root.join(own).is_dir() => c.join(own),
            _ => PathBuf::from(own),
        }
    };
    Ok(ModelLocation {
        model: model.to_owned(),
        paths: FdmPaths {
            root: root.to_path_buf(),
            aircraft: PathBuf::from("aircraft"),
            engine: dir_or("engine"),
            systems: dir_or("systems"),
        },
        source: ModelSource::User,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_single_character_edits() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("c172", "c172x"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("C172X", "c172x"), 0);
        assert_eq!(edit_distance("abc", ""), 3);
    }

    #[test]
    fn close_names_are_the_near_misses_closest_first() {
        let names: Vec<String> = ["c172p", "c172r", "c172x", "c182", "c310", "f16", "pa28"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            close_names("c172", &names),
            vec!["c172p", "c172r", "c172x", "c182"]
        );
        assert_eq!(close_names("c17x", &names)[0], "c172x");
        assert!(close_names("zeppelin", &names).is_empty());
    }
}
