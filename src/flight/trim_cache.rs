//! Trim points and linearisations computed once per flight condition and
//! shared by every plant of that condition, across runs and threads.
//!
//! # What is cached, under which key
//! ```text
//! ConditionKey = (aircraft files' SHA-256, aircraft source, hypothesis,
//!                 speed, JSBSim rate, mass / Iyy / CG dispersion)     bit patterns of the floats
//! entry        = trim point          (load, trim: JsbsimPlant::new's solve)
//!              + pitch linearisation (load, trim, FGLinearization at construction)
//! ```
//! Everything that changes the trim or the linearisation at it is in the
//! key (the files by content, so a rewritten aircraft is another key);
//! what does not (the command delay, loop gain, noise, disturbances, seed,
//! throttle law, elevon effectiveness: that one scales the linearisation
//! after the cache, `super::jsbsim`) is not, so that the runs of a
//! campaign that differ only in those share one entry.
//!
//! # Why the results do not depend on the cache
//! Each entry is computed on a fresh executive (loaded, then trimmed, then
//! linearised), a deterministic function of the key alone: whichever run
//! or thread computes it, and whether it was computed before, the floats
//! are those of a fresh computation. The linearisation is always computed
//! on an executive that has just solved the trim (as the campaign's
//! linearisation of a run's plant always was), never on one that flew.
//! Failures are not cached: a run whose condition cannot be trimmed
//! computes its own error (the same every time).
//!
//! # Size
//! At most [`MAX_ENTRIES`] entries (two generations of
//! [`crate::memo::TwoGenerationMap`]; a key is under two hundred bytes, the
//! aircraft source's text entering it by its SHA-256, an entry a trim
//! point and a transfer function); the older generation is dropped beyond
//! that, which costs a recomputation, never a result.

use std::sync::{Arc, LazyLock, Mutex, MutexGuard};

use sha2::{Digest, Sha256};

use crate::aircraft::{PlantHypothesis, TrimPoint};
use crate::lti::TransferFunction;

use super::FlightError;

/// The most conditions kept.
pub const MAX_ENTRIES: usize = 4096;

/// What identifies a trim condition (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ConditionKey {
    files_sha256: String,
    /// SHA-256 of the aircraft source's text.
    source_sha256: [u8; 32],
    hypothesis: PlantHypothesis,
    /// Bit patterns of speed, rate, mass, Iyy and CG dispersion.
    bits: [u64; 5],
}

impl ConditionKey {
    /// The key of a condition: the SHA-256 of the aircraft files flown, the
    /// SHA-256 of the aircraft source's full text (every float in its
    /// shortest round-trip form), the hypothesis, and the bit patterns of
    /// speed, rate, mass, Iyy and CG dispersion (built by
    /// `JsbsimConfig::condition_key`).
    pub(super) fn new(
        files_sha256: String,
        source: &str,
        hypothesis: PlantHypothesis,
        bits: [u64; 5],
    ) -> Self {
        Self {
            files_sha256,
            source_sha256: Sha256::digest(source.as_bytes()).into(),
            hypothesis,
            bits,
        }
    }
}

/// One condition's results, filled as they are asked for.
#[derive(Default)]
struct Entry {
    trim: Option<TrimPoint>,
    /// `q` per unit pitch command of the full longitudinal model at the
    /// trim (FGLinearization), before the command path's gain and lags.
    pitch: Option<TransferFunction>,
}

type Cache = crate::memo::TwoGenerationMap<ConditionKey, Arc<Mutex<Entry>>>;

static CACHE: LazyLock<Mutex<Cache>> = LazyLock::new(|| Mutex::new(Cache::new(MAX_ENTRIES / 2)));

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic while holding the lock leaves at worst an entry not yet
    // filled (filled entries are whole): keep going.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The entry of `key` (created empty).
fn entry(key: &ConditionKey) -> Arc<Mutex<Entry>> {
    let mut c = lock(&CACHE);
    if let Some(e) = c.get(key) {
        return Arc::clone(e);
    }
    let e = Arc::new(Mutex::new(Entry::default()));
    c.insert(key.clone(), Arc::clone(&e));
    e
}

/// The trim point of `key`, computed by `solve` (a fresh executive loaded
/// and trimmed) the first time it is asked for. A second caller of the
/// same key waits for the first one's result.
///
/// # Errors
/// `solve`'s (not cached).
pub fn trim_point(
    key: &ConditionKey,
    solve: impl FnOnce() -> Result<TrimPoint, FlightError>,
) -> Result<TrimPoint, FlightError> {
    let e = entry(key);
    let mut e = lock(&e);
    if let Some(t) = e.trim {
        return Ok(t);
    }
    let t = solve()?;
    e.trim = Some(t);
    Ok(t)
}

/// The pitch linearisation of `key` (and its trim point), computed by
/// `solve` (a fresh executive loaded, trimmed and linearised) the first
/// time it is asked for.
///
/// # Errors
/// `solve`'s (not cached).
pub fn pitch_model(
    key: &ConditionKey,
    solve: impl FnOnce() -> Result<(TrimPoint, TransferFunction), FlightError>,
) -> Result<TransferFunction, FlightError> {
    let e = entry(key);
    let mut e = lock(&e);
    if let Some(p) = &e.pitch {
        return Ok(p.clone());
    }
    let (t, p) = solve()?;
    // The same trim the entry may hold already (the solve is a function
    // of the key).
    debug_assert!(e.trim.is_none_or(|old| old == t));
    e.trim.get_or_insert(t);
    e.pitch = Some(p.clone());
    Ok(p)
}

/// Conditions held now.
pub fn len() -> usize {
    lock(&CACHE).len()
}
