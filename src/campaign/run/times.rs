//! `run-times.csv` read back: each run's wall time (`index,wall_s`), which
//! the executor appends as runs finish and the verdict's table of the
//! slowest runs reads. Not part of the results (no two machines share it).

use std::collections::BTreeMap;
use std::path::Path;

use crate::campaign::files::RUN_TIMES_CSV;

/// The wall time of each run recorded in `dir` ([`RUN_TIMES_CSV`]), by
/// index: empty when the file is missing; malformed lines (a torn last
/// line) are skipped; a run recorded twice keeps its last time.
pub fn read_run_times(dir: &Path) -> BTreeMap<u64, f64> {
    let Ok(text) = crate::report::read_to_string_limited(&dir.join(RUN_TIMES_CSV), MAX_TIMES_BYTES)
    else {
        return BTreeMap::new();
    };
    text.lines()
        .filter_map(|l| {
            let (i, t) = l.split_once(',')?;
            let t: f64 = t.trim().parse().ok()?;
            Some((i.trim().parse().ok()?, t)).filter(|_| t.is_finite() && t >= 0.0)
        })
        .collect()
}

/// The largest `run-times.csv` read (about 25 bytes a run, for the
/// largest campaign).
const MAX_TIMES_BYTES: u64 = 64 << 20;
