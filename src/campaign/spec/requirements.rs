//! Pass/fail requirements of a campaign: the `[requirements]` table of a
//! spec, or of a file given with `--require FILE`.
//!
//! # Format
//!
//! ```toml
//! [requirements]
//! preset = "mil-f-9490d"          # optional: a named bundle (or a list of them)
//! nl_gm_up_db = { min = 6.0 }     # any numeric runs.csv column, bounded per run
//! nl_pm_deg   = { min = 45.0 }
//! d_lp_dm_s   = { min = -0.01, max = 0.01 }
//! ts_s        = { max = 3.0, allow_missing = true }
//! failure_rate = { max = 0.0 }            # campaign-level: failed runs / runs
//! unmeasured_margin_rate = { max = 0.0 }  # campaign-level: see below
//! ```
//!
//! - A **run requirement** names a numeric column of `runs.csv` (any of them:
//!   the list is derived from the row's serialisation,
//!   [`crate::campaign::run::columns::record_columns`]) and bounds it with `min` and/or
//!   `max` (both included). Names and units are the CSV's. A run whose value
//!   is NaN (the flight failed, or the margin could not be measured) *fails*
//!   the requirement unless it says `allow_missing = true`: the runs that
//!   diverged are not hidden behind the survivors. `inf` (a margin not found
//!   inside the searched range) is a value like any other: it passes a `min`
//!   and fails a `max`.
//! - **Campaign-level** requirements bound a rate over all runs of the
//!   folder: `failure_rate` (runs with `status = failed` / runs) and
//!   `unmeasured_margin_rate` (runs that flew to the end with margins enabled
//!   but have a NaN `nl_*` margin, i.e. whose margins could not be measured,
//!   / runs).
//! - A **preset** adds the bounds of a named bundle ([`PRESETS`]); a column
//!   given explicitly in the table replaces the preset's bound on it.
//!
//! An unknown column, a text or yes/no column, an empty bound (`{}`), a
//! bound of the wrong type, `min > max` or an unknown preset is an error
//! naming the field (`requirements.<name>`).
//!
//! # Presets
//! - `mil-f-9490d`: MIL-F-9490D, *Flight Control Systems - Design,
//!   Installation and Test of Piloted Aircraft, General Specification for*
//!   (US Air Force, 6 June 1975), sec. 3.1.3.6 and its Table III: with the
//!   loop broken at each actuator input (all other loops closed), a gain
//!   margin of +-6 dB and a phase margin of +-45 deg for the modes between
//!   0.06 Hz and the first aeroelastic mode at the operating speeds (the
//!   margins may shrink towards the limit speed; the flying wing's envelope
//!   here is its operating range). MIL-HDBK-1797 (*Flying Qualities of
//!   Piloted Aircraft*) keeps the same 6 dB / 45 deg as its guidance. Here:
//!   the margins measured in the nonlinear loop at the plant input (the
//!   elevon: the single actuator, the break point of every `nl_*` column):
//!   `nl_gm_up_db >= 6`, `nl_gm_low_db <= -6` (the gain may drop by 6 dB;
//!   `-inf`, no lower crossover, passes) and `nl_pm_deg >= 45`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Deserializer, Serialize};

use crate::campaign::run::columns::{record_columns, Cell};
use crate::campaign::CampaignError;
use crate::report::write_atomic;

/// A closed interval `[min, max]` with either end optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bound {
    /// Lower end (included), if any.
    #[serde(serialize_with = "crate::campaign::files::serialize_opt_num")]
    pub min: Option<f64>,
    /// Upper end (included), if any.
    #[serde(serialize_with = "crate::campaign::files::serialize_opt_num")]
    pub max: Option<f64>,
    /// Whether a NaN value (missing: failed flight, unmeasured margin)
    /// passes. Default false: a missing value fails.
    pub allow_missing: bool,
}

impl Bound {
    /// Whether `v` satisfies the bound (NaN: `allow_missing`).
    pub fn holds(&self, v: f64) -> bool {
        if v.is_nan() {
            return self.allow_missing;
        }
        self.min.is_none_or(|m| v >= m) && self.max.is_none_or(|m| v <= m)
    }

    /// Distance to the nearer end, negative outside the bound:
    ///
    /// ```text
    /// slack(v) = min(v - min, max - v)     (a missing end counts as +inf)
    /// ```
    ///
    /// NaN has slack `-inf` (the worst of all) unless missing values are
    /// allowed (`None`: not ranked). `inf` against a `min` has slack `inf`.
    pub fn slack(&self, v: f64) -> Option<f64> {
        if v.is_nan() {
            return if self.allow_missing {
                None
            } else {
                Some(f64::NEG_INFINITY)
            };
        }
        let lo = self.min.map_or(f64::INFINITY, |m| v - m);
        let hi = self.max.map_or(f64::INFINITY, |m| m - v);
        // inf - inf (v = inf, min = inf) is NaN: on the bound.
        let s = lo.min(hi);
        Some(if s.is_nan() { 0.0 } else { s })
    }

    /// The signed robustness of `v` against the bound, in the column's own
    /// unit: [`Self::slack`], positive inside the bound, negative outside,
    /// zero on it. A missing value (NaN) is a violation with the stated
    /// value `-inf`; where missing values are allowed it is NaN (it passes
    /// and is not ranked).
    ///
    /// # Formula
    /// ```text
    /// rob(v) = min(v - min, max - v)     rob(NaN) = -inf (or NaN if allow_missing)
    /// ```
    pub fn robustness(&self, v: f64) -> f64 {
        self.slack(v).unwrap_or(f64::NAN)
    }

    /// The bound as text: `>= 45`, `<= 0.01`, `in [-0.01, 0.01]`.
    pub fn describe(&self) -> String {
        let f = |x: f64| crate::report::fmt_short(x, 6);
        let mut s = match (self.min, self.max) {
            (Some(a), Some(b)) => format!("in [{}, {}]", f(a), f(b)),
            (Some(a), None) => format!(">= {}", f(a)),
            (None, Some(b)) => format!("<= {}", f(b)),
            (None, None) => "any".into(),
        };
        if self.allow_missing {
            s.push_str(" (missing allowed)");
        }
        s
    }
}

/// A bound on one numeric `runs.csv` column, checked on every run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRequirement {
    /// The column (`nl_pm_deg`, `d_lp_dm_s`, ...).
    pub column: String,
    /// Its bound.
    pub bound: Bound,
    /// Where it comes from: `preset <name>` or `table`.
    pub source: String,
}

/// A rate over all runs of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CampaignMetric {
    /// Runs with `status = failed`, over all runs.
    FailureRate,
    /// Runs that flew to the end with margins enabled but have a NaN `nl_*`
    /// margin (could not be measured), over all runs.
    UnmeasuredMarginRate,
}

impl CampaignMetric {
    /// Every campaign-level metric.
    pub const ALL: [CampaignMetric; 2] = [
        CampaignMetric::FailureRate,
        CampaignMetric::UnmeasuredMarginRate,
    ];

    /// The key in `[requirements]`.
    pub fn key(self) -> &'static str {
        match self {
            CampaignMetric::FailureRate => "failure_rate",
            CampaignMetric::UnmeasuredMarginRate => "unmeasured_margin_rate",
        }
    }
}

/// A bound on a campaign-level rate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignRequirement {
    /// The rate.
    pub metric: CampaignMetric,
    /// Its bound (within [0, 1]; missing values do not apply).
    pub bound: Bound,
}

/// A named bundle of run requirements with its source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset {
    /// Name used in `preset = ".."`.
    pub name: &'static str,
    /// The document the numbers come from.
    pub source: &'static str,
    /// `(column, min, max)`.
    pub bounds: &'static [(&'static str, Option<f64>, Option<f64>)],
}

/// The presets (see the module docs for their sources).
pub const PRESETS: [Preset; 1] = [Preset {
    name: "mil-f-9490d",
    source: "MIL-F-9490D (1975) sec. 3.1.3.6, Table III: +-6 dB gain and +-45 deg phase margin at each actuator loop break (as in MIL-HDBK-1797)",
    bounds: &[
        ("nl_gm_up_db", Some(6.0), None),
        ("nl_gm_low_db", None, Some(-6.0)),
        ("nl_pm_deg", Some(45.0), None),
    ],
}];

/// The requirements of a campaign (empty: nothing to judge, every verdict
/// passes).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Requirements {
    /// Presets applied, in order.
    pub presets: Vec<String>,
    /// Per-run bounds, one per column (presets first, then the table's own
    /// in name order).
    pub runs: Vec<RunRequirement>,
    /// Campaign-level bounds.
    pub campaign: Vec<CampaignRequirement>,
}

impl Requirements {
    /// Whether there is nothing to judge.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty() && self.campaign.is_empty()
    }

    /// Parses a `[requirements]` table. Column names are checked against the
    /// `runs.csv` columns ([`record_columns`]).
    ///
    /// # Errors
    /// `(field, message)`: the dotted field (`requirements.nl_pm_deg.min`)
    /// and what is wrong with it.
    pub fn from_table(table: &toml::Table) -> Result<Self, (String, String)> {
        let columns = record_columns();
        let mut out = Requirements::default();
        let field = |k: &str| format!("requirements.{k}");
        if let Some(p) = table.get("preset") {
            let names: Vec<&str> = match p {
                toml::Value::String(s) => vec![s.as_str()],
                toml::Value::Array(a) => a
                    .iter()
                    .map(|v| {
                        v.as_str().ok_or_else(|| {
                            (
                                field("preset"),
                                format!("expected preset names (strings), got {}", v.type_str()),
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?,
                v => {
                    return Err((
                        field("preset"),
                        format!(
                            "expected a preset name or a list of names, got {}",
                            v.type_str()
                        ),
                    ))
                }
            };
            for name in names {
                let preset = PRESETS.iter().find(|p| p.name == name).ok_or_else(|| {
                    let known: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
                    (
                        field("preset"),
                        format!("unknown preset {name:?} (known: {})", known.join(", ")),
                    )
                })?;
                if out.presets.iter().any(|p| p == name) {
                    return Err((field("preset"), format!("{name:?} is listed twice")));
                }
                out.presets.push(name.to_string());
                for &(column, min, max) in preset.bounds {
                    let r = RunRequirement {
                        column: column.to_string(),
                        bound: Bound {
                            min,
                            max,
                            allow_missing: false,
                        },
                        source: format!("preset {name}"),
                    };
                    match out.runs.iter_mut().find(|q| q.column == column) {
                        Some(q) => *q = r,
                        None => out.runs.push(r),
                    }
                }
            }
        }
        for (key, value) in table {
            if key == "preset" {
                continue;
            }
            if let Some(metric) = CampaignMetric::ALL.into_iter().find(|m| m.key() == key) {
                let bound = parse_bound(value, &field(key))?;
                if bound.allow_missing {
                    return Err((
                        format!("{}.allow_missing", field(key)),
                        "is for run requirements only (a rate is never missing)".into(),
                    ));
                }
                for (end, v) in [("min", bound.min), ("max", bound.max)] {
                    if v.is_some_and(|v| !(0.0..=1.0).contains(&v)) {
                        return Err((
                            format!("{}.{end}", field(key)),
                            format!("{} is not a rate in [0, 1]", v.unwrap_or(f64::NAN)),
                        ));
                    }
                }
                out.campaign.push(CampaignRequirement { metric, bound });
                continue;
            }
            match columns.iter().find(|(c, _)| *c == key.as_str()) {
                None => {
                    let numeric: Vec<&str> = columns
                        .iter()
                        .filter(|(_, c)| matches!(c, Cell::Number(_)))
                        .map(|(n, _)| *n)
                        .collect();
                    return Err((
                        field(key),
                        format!(
                            "unknown column `{key}`: a requirement names a numeric runs.csv column ({}), `failure_rate`, `unmeasured_margin_rate` or `preset`",
                            numeric.join(", ")
                        ),
                    ));
                }
                Some((_, cell)) if !matches!(cell, Cell::Number(_)) => {
                    return Err((
                        field(key),
                        format!(
                            "`{key}` is a {} column; bounds need a numeric column",
                            cell.kind()
                        ),
                    ))
                }
                Some(_) => {}
            }
            let r = RunRequirement {
                column: key.clone(),
                bound: parse_bound(value, &field(key))?,
                source: "table".into(),
            };
            match out.runs.iter_mut().find(|q| q.column == *key) {
                Some(q) => *q = r,
                None => out.runs.push(r),
            }
        }
        Ok(out)
    }

    /// Parses a requirements file (`--require FILE`): a TOML file holding one
    /// `[requirements]` table and nothing else.
    ///
    /// # Errors
    /// [`CampaignError::Requirements`] naming the file and the field.
    pub fn from_file_toml(text: &str, file: &str) -> Result<Self, CampaignError> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RequireFile {
            requirements: Requirements,
        }
        toml::from_str::<RequireFile>(text)
            .map(|f| f.requirements)
            .map_err(|e| CampaignError::Requirements {
                file: file.to_string(),
                message: e.to_string(),
            })
    }

    /// Checks that every run requirement names a numeric column of `columns`
    /// (the row of a command that writes fewer columns than `runs.csv`,
    /// such as `imcpitch fly`).
    ///
    /// # Errors
    /// `(field, message)` for the first column that is not there.
    pub fn check_columns(
        &self,
        columns: &[(&'static str, Cell)],
        what: &str,
    ) -> Result<(), (String, String)> {
        for r in &self.runs {
            match columns.iter().find(|(c, _)| *c == r.column) {
                Some((_, Cell::Number(_))) => {}
                _ => {
                    let have: Vec<&str> = columns
                        .iter()
                        .filter(|(_, c)| matches!(c, Cell::Number(_)))
                        .map(|(n, _)| *n)
                        .collect();
                    return Err((
                        format!("requirements.{}", r.column),
                        format!(
                            "`{}` is not measured by {what} (its columns: {})",
                            r.column,
                            have.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

pub use crate::campaign::files::REQUIREMENTS_COPY;

/// Keeps the `--require` file's text in `dir` (`Some`), or removes a stale
/// copy (`None`: the spec's own requirements were used).
///
/// # Errors
/// Report errors naming the file.
pub fn keep_requirements_copy(dir: &Path, text: Option<&str>) -> Result<(), CampaignError> {
    let path = dir.join(REQUIREMENTS_COPY);
    match text {
        Some(t) => write_atomic(&path, t.as_bytes())?,
        None => match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(CampaignError::Mismatch {
                    path,
                    message: format!("cannot remove the stale requirements copy: {e}"),
                })
            }
        },
    }
    Ok(())
}

/// The `--require` file the shard folders were judged with: the text of
/// their [`REQUIREMENTS_COPY`], which must be the same in every folder
/// (`None` when no folder has one: the spec's requirements apply).
///
/// # Errors
/// [`CampaignError::Merge`] when the folders disagree;
/// [`CampaignError::Requirements`] when the copy does not parse.
pub fn shard_requirements(
    dirs: &[PathBuf],
) -> Result<Option<(String, Requirements)>, CampaignError> {
    let mut texts = Vec::new();
    for d in dirs {
        let path = d.join(REQUIREMENTS_COPY);
        match crate::report::read_text(&path) {
            Ok(t) => texts.push((d, Some(t))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => texts.push((d, None)),
            Err(e) => {
                return Err(CampaignError::Mismatch {
                    path,
                    message: format!("cannot read: {e}"),
                })
            }
        }
    }
    let Some((first_dir, first)) = texts.first().cloned() else {
        return Ok(None);
    };
    for (d, t) in &texts {
        if *t != first {
            return Err(CampaignError::Merge(format!(
                "{} and {} were judged with different requirements ({}): give the merge its own with --require FILE",
                first_dir.display(),
                d.display(),
                REQUIREMENTS_COPY
            )));
        }
    }
    match first {
        None => Ok(None),
        Some(t) => {
            let file = first_dir.join(REQUIREMENTS_COPY).display().to_string();
            let r = Requirements::from_file_toml(&t, &file)?;
            Ok(Some((t, r)))
        }
    }
}

impl<'de> Deserialize<'de> for Requirements {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let table = toml::Table::deserialize(d)?;
        Requirements::from_table(&table)
            .map_err(|(field, msg)| serde::de::Error::custom(format!("field `{field}`: {msg}")))
    }
}

/// Parses `{ min = a, max = b, allow_missing = bool }` (at least one end).
fn parse_bound(value: &toml::Value, field: &str) -> Result<Bound, (String, String)> {
    let toml::Value::Table(t) = value else {
        return Err((
            field.to_string(),
            format!(
                "expected a bound table {{ min = .., max = .. }}, got {}",
                value.type_str()
            ),
        ));
    };
    let mut b = Bound {
        min: None,
        max: None,
        allow_missing: false,
    };
    for (k, v) in t {
        let sub = format!("{field}.{k}");
        match k.as_str() {
            "min" | "max" => {
                let x = match v {
                    toml::Value::Float(x) => *x,
                    toml::Value::Integer(i) => *i as f64,
                    other => {
                        return Err((sub, format!("expected a number, got {}", other.type_str())))
                    }
                };
                if x.is_nan() {
                    return Err((sub, "is NaN".into()));
                }
                if k == "min" {
                    b.min = Some(x);
                } else {
                    b.max = Some(x);
                }
            }
            "allow_missing" => {
                b.allow_missing = v.as_bool().ok_or_else(|| {
                    (
                        sub.clone(),
                        format!("expected true or false, got {}", v.type_str()),
                    )
                })?;
            }
            _ => {
                return Err((
                    sub,
                    format!("unknown key `{k}` (a bound takes `min`, `max`, `allow_missing`)"),
                ))
            }
        }
    }
    match (b.min, b.max) {
        (None, None) => Err((
            field.to_string(),
            "empty bound: give `min`, `max` or both".into(),
        )),
        (Some(a), Some(z)) if a > z => Err((field.to_string(), format!("min {a} > max {z}"))),
        _ => Ok(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn by_column(r: &Requirements) -> BTreeMap<&str, &Bound> {
        r.runs
            .iter()
            .map(|q| (q.column.as_str(), &q.bound))
            .collect()
    }

    fn parse(text: &str) -> Result<Requirements, (String, String)> {
        let t: toml::Table = toml::from_str(text).unwrap();
        Requirements::from_table(t["requirements"].as_table().unwrap())
    }

    #[test]
    fn bounds_hold_and_rank() {
        let b = Bound {
            min: Some(45.0),
            max: None,
            allow_missing: false,
        };
        assert!(b.holds(45.0) && b.holds(f64::INFINITY) && !b.holds(44.9));
        assert!(!b.holds(f64::NAN));
        assert_eq!(b.slack(50.0), Some(5.0));
        assert_eq!(b.slack(f64::NAN), Some(f64::NEG_INFINITY));
        let two = Bound {
            min: Some(-0.01),
            max: Some(0.01),
            allow_missing: true,
        };
        assert!(two.holds(f64::NAN) && two.holds(0.0) && !two.holds(0.02));
        assert!((two.slack(0.004).unwrap() - 0.006).abs() < 1e-15);
        assert_eq!(two.slack(f64::NAN), None);
        assert!(!two.holds(f64::NEG_INFINITY));
        assert_eq!(b.describe(), ">= 45");
        assert_eq!(two.describe(), "in [-0.01, 0.01] (missing allowed)");
    }

    #[test]
    fn preset_expands_and_table_overrides_it() {
        let r = parse(
            r#"
[requirements]
preset = "mil-f-9490d"
nl_pm_deg = { min = 30 }
d_lp_dm_s = { min = -0.01, max = 0.01 }
failure_rate = { max = 0.0 }
"#,
        )
        .unwrap();
        assert_eq!(r.presets, vec!["mil-f-9490d"]);
        let m = by_column(&r);
        assert_eq!(m["nl_gm_up_db"].min, Some(6.0));
        assert_eq!(m["nl_gm_low_db"].max, Some(-6.0));
        assert_eq!(m["nl_pm_deg"].min, Some(30.0), "the table overrides");
        assert_eq!(m["d_lp_dm_s"].max, Some(0.01));
        assert_eq!(r.runs.len(), 4);
        assert_eq!(r.campaign[0].metric, CampaignMetric::FailureRate);
        assert_eq!(r.campaign[0].bound.max, Some(0.0));
    }

    #[test]
    fn every_preset_names_numeric_columns() {
        let cols = record_columns();
        for p in PRESETS {
            for (c, _, _) in p.bounds {
                assert!(
                    cols.iter()
                        .any(|(n, cell)| n == c && matches!(cell, Cell::Number(_))),
                    "preset {} names {c}",
                    p.name
                );
            }
        }
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            (
                "nl_pm_dg = { min = 45 }",
                "requirements.nl_pm_dg",
                "unknown column",
            ),
            ("status = { min = 1 }", "requirements.status", "text column"),
            (
                "rejects_disturbances = { min = 1 }",
                "requirements.rejects_disturbances",
                "yes/no",
            ),
            ("nl_pm_deg = {}", "requirements.nl_pm_deg", "empty bound"),
            ("nl_pm_deg = 45", "requirements.nl_pm_deg", "bound table"),
            (
                "nl_pm_deg = { min = \"45\" }",
                "requirements.nl_pm_deg.min",
                "expected a number",
            ),
            (
                "nl_pm_deg = { min = 4, max = 3 }",
                "requirements.nl_pm_deg",
                "min 4 > max 3",
            ),
            (
                "nl_pm_deg = { mn = 4 }",
                "requirements.nl_pm_deg.mn",
                "unknown key",
            ),
            (
                "nl_pm_deg = { min = 4, allow_missing = 1 }",
                "requirements.nl_pm_deg.allow_missing",
                "true or false",
            ),
            (
                "preset = \"mil-std\"",
                "requirements.preset",
                "unknown preset",
            ),
            ("preset = 3", "requirements.preset", "preset name"),
            (
                "failure_rate = { max = 2 }",
                "requirements.failure_rate.max",
                "rate in [0, 1]",
            ),
            (
                "failure_rate = { max = 0, allow_missing = true }",
                "requirements.failure_rate.allow_missing",
                "run requirements only",
            ),
        ];
        for (line, field, what) in cases {
            let (f, m) = parse(&format!("[requirements]\n{line}\n")).unwrap_err();
            assert_eq!(f, field, "{line}: {m}");
            assert!(m.contains(what), "{line}: {m}");
        }
    }

    #[test]
    fn require_file_errors_name_the_file() {
        let e = Requirements::from_file_toml("[requirements]\nnl_pm_dg = { min = 1 }\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("r.toml") && e.contains("requirements.nl_pm_dg"),
            "{e}"
        );
        let e = Requirements::from_file_toml("[requirement]\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("requirement"), "{e}");
        let r = Requirements::from_file_toml("[requirements]\npreset = \"mil-f-9490d\"\n", "r")
            .unwrap();
        assert_eq!(r.runs.len(), 3);
    }
}
