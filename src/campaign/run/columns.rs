//! The columns of a `runs.csv` row by name, and the row's serialisation,
//! both from [`RunRecord::visit`] (the run table, [`super::record`]): the
//! CSV writer, the reader, the reports' cells and `fly --require` see the
//! same columns in the same order, with no list kept by hand.
//!
//! A [`Cell`] is a column's value as the reports read it: numbers (counts
//! too) as `f64`, `bool`s and text (strings, enum ids such as `imc-i`) by
//! kind.

use serde::de::{self, IgnoredAny, MapAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::params::RunParams;
use super::record::{column_index, run_columns, RunOutcome, RunRecord, Section, Value};
use crate::design::Scheme;
use crate::flight::PlantKind;

/// One field of a row, as the reports read it.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (integers converted to `f64`; NaN and infinities kept).
    Number(f64),
    /// A yes/no column.
    Bool(bool),
    /// A text column (string or enum id).
    Text(String),
}

impl Cell {
    /// The value of a numeric cell (`None` for text and `bool` cells).
    pub fn number(&self) -> Option<f64> {
        match self {
            Cell::Number(v) => Some(*v),
            _ => None,
        }
    }

    /// The kind, for messages: `number`, `yes/no` or `text`.
    pub fn kind(&self) -> &'static str {
        match self {
            Cell::Number(_) => "number",
            Cell::Bool(_) => "yes/no",
            Cell::Text(_) => "text",
        }
    }
}

impl From<Value<'_>> for Cell {
    fn from(v: Value<'_>) -> Self {
        match v {
            Value::Number(x) => Cell::Number(x),
            Value::Unsigned(u) => Cell::Number(u as f64),
            Value::Bool(b) => Cell::Bool(b),
            Value::Text(t) => Cell::Text(t.to_string()),
        }
    }
}

impl RunRecord {
    /// The row's columns in the CSV's order.
    pub fn cells(&self) -> Vec<(&'static str, Cell)> {
        let mut out = Vec::with_capacity(run_columns().len());
        self.visit(|name, v| out.push((name, v.into())));
        out
    }

    /// The row's columns in `sections`, in the CSV's order.
    pub fn cells_in(&self, sections: &[Section]) -> Vec<(&'static str, Cell)> {
        let columns = run_columns();
        let mut out = Vec::new();
        let mut i = 0;
        self.visit(|name, v| {
            if sections.contains(&columns[i].section) {
                out.push((name, v.into()));
            }
            i += 1;
        });
        out
    }

    /// The value of the numeric column `name` (`None`: no such column, or
    /// not a number).
    pub fn number(&self, name: &str) -> Option<f64> {
        let mut found = None;
        self.visit(|n, v| {
            if n == name {
                found = Cell::from(v).number();
            }
        });
        found
    }
}

impl Serialize for RunRecord {
    /// A flat struct of the row's columns (the CSV writer's row).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut row = serializer.serialize_struct("RunRecord", run_columns().len())?;
        let mut result = Ok(());
        self.visit(|name, v| {
            if result.is_ok() {
                result = match v {
                    Value::Number(x) => row.serialize_field(name, &x),
                    Value::Unsigned(u) => row.serialize_field(name, &u),
                    Value::Bool(b) => row.serialize_field(name, &b),
                    Value::Text(t) => row.serialize_field(name, t),
                };
            }
        });
        result?;
        row.end()
    }
}

impl<'de> Deserialize<'de> for RunRecord {
    /// A row read by column name (the CSV reader's, with headers): every
    /// column must be there; names that are not columns are skipped.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        static NAMES: std::sync::LazyLock<Vec<&'static str>> =
            std::sync::LazyLock::new(|| run_columns().iter().map(|c| c.name).collect());
        let names: &'static [&'static str] = &NAMES;
        deserializer.deserialize_struct("RunRecord", names, RowVisitor)
    }
}

/// Reads a row from a map of column names to values.
struct RowVisitor;

impl<'de> Visitor<'de> for RowVisitor {
    type Value = RunRecord;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a runs.csv row (a map of column names to values)")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RunRecord, A::Error> {
        let columns = run_columns();
        let mut row = placeholder_record();
        let mut seen = vec![false; columns.len()];
        while let Some(key) = map.next_key::<String>()? {
            match column_index(&key) {
                Some(i) if row.read_column(&key, &mut map)? => seen[i] = true,
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        match columns.iter().zip(&seen).find(|(_, s)| !**s) {
            Some((c, _)) => Err(de::Error::missing_field(c.name)),
            None => Ok(row),
        }
    }
}

/// The columns of `runs.csv` and their kinds, from a record of a made-up
/// run (the values are placeholders; only names and kinds are meant).
pub fn record_columns() -> Vec<(&'static str, Cell)> {
    placeholder_record().cells()
}

/// The columns that describe a run's inputs (those of [`RunParams`]), in
/// order: the parameters a worst run is reported with.
pub fn param_columns() -> Vec<&'static str> {
    run_columns()
        .iter()
        .filter(|c| matches!(c.section, Section::Run | Section::Parameters))
        .map(|c| c.name)
        .collect()
}

fn placeholder_params() -> RunParams {
    RunParams::new(
        0,
        0,
        Scheme::ImcI,
        PlantKind::Linear,
        &[0.0; crate::campaign::axes::N_AXES],
    )
}

fn placeholder_record() -> RunRecord {
    RunRecord::new(&placeholder_params(), RunOutcome::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The name in a table row's first cell (`| \`name\` | ...`).
    fn cell(line: &str) -> Option<&str> {
        line.strip_prefix("| `").and_then(|r| r.split('`').next())
    }

    /// docs/columns.md documents `runs.csv` as it is: its column count,
    /// every column (by name, or as a margin prefix times the nine margin
    /// suffixes) at the position it states, in the CSV's order.
    #[test]
    fn the_column_reference_documents_every_column_at_its_position() {
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/columns.md"))
            .unwrap();
        let start = doc.find("## `runs.csv`").unwrap();
        let end = start + doc[start..].find("\n## The other files").unwrap();
        let section = &doc[start..end];
        let cols = record_columns();
        let names: Vec<&str> = cols.iter().map(|(n, _)| *n).collect();
        let position = |name: &str| names.iter().position(|n| *n == name).map(|i| i + 1);
        assert!(
            section.contains(&format!("It has {} columns", names.len())),
            "the stated count is not {}",
            names.len()
        );
        // The margin suffixes, and the prefix rows with their ranges.

        let suffixes: Vec<&str> = section
            .split("| margin suffix |")
            .nth(1)
            .unwrap()
            .lines()
            .skip(2)
            .map_while(cell)
            .collect();
        assert_eq!(suffixes.len(), 9);
        let mut documented = std::collections::BTreeSet::new();
        for line in section.lines() {
            let Some(name) = cell(line) else { continue };
            if suffixes.contains(&name) {
                continue;
            }
            if name.ends_with('_') {
                let range = line.split('|').nth(2).unwrap().trim();
                let (a, b) = range.split_once('-').unwrap();
                let (a, b): (usize, usize) = (a.parse().unwrap(), b.parse().unwrap());
                assert_eq!(b + 1 - a, suffixes.len(), "{name}: {range}");
                for (k, suffix) in suffixes.iter().enumerate() {
                    let column = format!("{name}{suffix}");
                    assert_eq!(
                        position(&column),
                        Some(a + k),
                        "{column} is not column {}",
                        a + k
                    );
                    documented.insert(column);
                }
            } else {
                assert!(
                    position(name).is_some(),
                    "docs/columns.md lists `{name}`, runs.csv has no such column"
                );
                documented.insert(name.to_string());
            }
        }
        let missing: Vec<&&str> = names.iter().filter(|n| !documented.contains(**n)).collect();
        assert!(missing.is_empty(), "undocumented columns: {missing:?}");
        // Each heading's range starts at the position of its first column.
        for part in section.split("\n### ").skip(1) {
            let heading = part.lines().next().unwrap();
            let range = heading
                .split("(columns ")
                .nth(1)
                .unwrap()
                .trim_end_matches(')');
            let (a, b) = range.split_once('-').unwrap();
            let (a, b): (usize, usize) = (a.parse().unwrap(), b.parse().unwrap());
            let first = part
                .lines()
                .find_map(|l| cell(l).filter(|c| !suffixes.contains(c)))
                .unwrap();
            let first = if first.ends_with('_') {
                format!("{first}{}", suffixes[0])
            } else {
                first.to_string()
            };
            assert_eq!(position(&first), Some(a), "heading {heading:?}");
            assert!(b <= names.len(), "heading {heading:?}");
        }
    }

    #[test]
    fn record_columns_are_the_csv_header_in_order() {
        // The CSV writer's header of the same record, as written to runs.csv.
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(placeholder_record()).unwrap();
        let bytes = w.into_inner().unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let cols = record_columns();
        let names: Vec<&str> = cols.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, header);
        let kind = |n: &str| cols.iter().find(|(c, _)| *c == n).unwrap().1.kind();
        assert_eq!(kind("nl_pm_deg"), "number");
        assert_eq!(kind("index"), "number");
        assert_eq!(kind("status"), "text");
        assert_eq!(kind("scheme"), "text");
        assert_eq!(kind("rejects_disturbances"), "yes/no");
    }

    #[test]
    fn values_keep_nan_and_infinities() {
        let mut o = RunOutcome {
            ts_s: 1.5,
            ..RunOutcome::default()
        };
        o.nl.gm_low_db = f64::NEG_INFINITY;
        let r = RunRecord::new(&placeholder_params(), o);
        let cols = r.cells();
        let get = |n: &str| cols.iter().find(|(c, _)| *c == n).unwrap().1.number();
        assert_eq!(get("ts_s"), Some(1.5));
        assert_eq!(get("nl_gm_low_db"), Some(f64::NEG_INFINITY));
        assert!(get("nl_pm_deg").unwrap().is_nan());
        assert_eq!(get("scheme"), None);
        assert!(param_columns().contains(&"speed_m_s"));
        assert!(!param_columns().contains(&"ts_s"));
    }

    /// A row written by the CSV writer reads back equal to itself, NaN
    /// and infinities included, and a file without one of its columns is
    /// refused naming the column.
    #[test]
    fn a_row_reads_back_as_written_and_a_missing_column_is_named() {
        let mut o = RunOutcome {
            ts_s: 2.25,
            margin_flights: 7,
            note: "two\nlines".into(),
            ..RunOutcome::default()
        };
        o.nl.dm_s = 0.125;
        o.ls.dm_s = f64::INFINITY;
        o.failure = Some(super::super::RunFailure::new(
            super::super::FailureKind::Probe,
            "probe",
        ));
        let r = RunRecord::new(&placeholder_params(), o);
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(&r).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        let back: RunRecord = csv::Reader::from_reader(text.as_bytes())
            .deserialize()
            .next()
            .unwrap()
            .unwrap();
        // (NaN is not equal to itself: compare the rows as written.)
        let mut again = csv::Writer::from_writer(Vec::new());
        again.serialize(&back).unwrap();
        assert_eq!(
            String::from_utf8(again.into_inner().unwrap()).unwrap(),
            text
        );
        assert_eq!(back.nl.dm_s, 0.125);
        assert_eq!(back.margin_flights, 7);
        assert_eq!(back.d_ls.dm_s, f64::NEG_INFINITY);
        assert_eq!(back.note, "two lines");
        // Drop the `failure_kind` column.
        let lines: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        let k = lines[0].iter().position(|c| *c == "failure_kind").unwrap();
        let without: String = lines
            .iter()
            .map(|l| {
                let mut l = l.clone();
                l.remove(k);
                l.join(",") + "\n"
            })
            .collect();
        let e = csv::Reader::from_reader(without.as_bytes())
            .deserialize::<RunRecord>()
            .next()
            .unwrap()
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field `failure_kind`"), "{e}");
    }
}
