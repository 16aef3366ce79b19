//! The campaign folder's files, named once: every file a campaign, a merge
//! or a search writes (or reads back) is listed here, below the modules
//! that write them, so that the executor, the verdict and the search share
//! the names without importing each other; and how a number is spelt in
//! their JSON ([`Num`]).

use serde::{Serialize, Serializer};

/// Name of the streaming CSV.
pub const PARTIAL_CSV: &str = "runs.partial.csv";
/// Name of the final, index-ordered CSV.
pub const FINAL_CSV: &str = "runs.csv";
/// Name of the manifest.
pub const MANIFEST: &str = "manifest.json";
/// Name of the copy of the spec.
pub const SPEC_COPY: &str = "spec.toml";
/// Name of the runs' wall times (`index,wall_s`).
pub const RUN_TIMES_CSV: &str = "run-times.csv";
/// Name of the lock file in an output folder.
pub const LOCK_FILE: &str = "campaign.lock";
/// Name of the copy of a `--require FILE` kept in an output folder (merge
/// judges the merged runs with it).
pub const REQUIREMENTS_COPY: &str = "requirements.toml";
/// Name of the machine-readable verdict.
pub const VERDICT_JSON: &str = "verdict.json";
/// Name of the JUnit report.
pub const JUNIT_XML: &str = "junit.xml";
/// Name of the per-run robustness table (`index,scheme,plant,rob_<column>..`),
/// written when there is a run requirement.
pub const ROBUSTNESS_CSV: &str = "robustness.csv";
/// Name of the search's report.
pub const SEARCH_JSON: &str = "search.json";
/// Name of the search's convergence plot.
pub const CONVERGENCE_SVG: &str = "search-convergence.svg";

/// A number in `verdict.json`: finite values as JSON numbers, NaN (missing,
/// undefined) as `null` like every JSON file of this program, and the
/// infinities as the strings `"inf"`, `"-inf"` (a margin not found inside
/// the searched range: JSON has no infinite numbers, and `null` would not
/// tell "missing" from "not found"). See `docs/schemas/README.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let v = self.0;
        if v.is_finite() {
            s.serialize_f64(v)
        } else if v.is_nan() {
            s.serialize_none()
        } else if v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

/// Serializes an optional bound end as a [`Num`] (or `null` if absent).
pub(crate) fn serialize_opt_num<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    v.map(Num).serialize(s)
}
