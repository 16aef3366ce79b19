//! The columns of a `runs.csv` row by name, derived from the row's own serde
//! serialisation (the same one the CSV writer uses), so that every column
//! the record gains is addressable by name without a list kept by hand.
//!
//! A [`ColumnCollector`] is a [`serde::Serializer`] that accepts one flat
//! struct (as the csv crate does) and records each field as a [`Cell`]:
//! numbers (any integer or float) as `f64`, `bool`s and text (strings, unit
//! enum variants such as `imc-i`) by kind. `None` is a missing number (NaN).

use serde::ser::{self, Impossible, Serialize, SerializeStruct};

use super::params::RunParams;
use super::record::{RunOutcome, RunRecord};
use crate::design::Scheme;
use crate::flight::PlantKind;

/// One field of a serialised row.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number (integers converted to `f64`; NaN and infinities kept).
    Number(f64),
    /// A yes/no column.
    Bool(bool),
    /// A text column (string or enum variant).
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

/// Error of the collector: the value is not a flat struct of scalars.
#[derive(Debug, thiserror::Error)]
#[error("not a flat row: {0}")]
pub struct ColumnError(String);

impl ser::Error for ColumnError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        ColumnError(msg.to_string())
    }
}

/// The columns of `row` in serialisation order (the CSV's column order).
///
/// # Errors
/// [`ColumnError`] if `row` is not a struct of scalar fields.
pub fn columns<T: Serialize>(row: &T) -> Result<Vec<(&'static str, Cell)>, ColumnError> {
    let mut out = Vec::new();
    row.serialize(ColumnCollector { out: &mut out })?;
    Ok(out)
}

/// The columns of `runs.csv` and their kinds, from a record of a made-up
/// run (the values are placeholders; only names and kinds are meant).
pub fn record_columns() -> Vec<(&'static str, Cell)> {
    columns(&placeholder_record()).unwrap_or_default()
}

/// The columns that describe a run's inputs (those of [`RunParams`]), in
/// order: the parameters a worst run is reported with.
pub fn param_columns() -> Vec<&'static str> {
    columns(&placeholder_params())
        .unwrap_or_default()
        .into_iter()
        .map(|(n, _)| n)
        .collect()
}

fn placeholder_params() -> RunParams {
    RunParams {
        index: 0,
        seed: 0,
        scheme: Scheme::ImcI,
        plant: PlantKind::Linear,
        speed_m_s: 0.0,
        delay_s: 0.0,
        eta_rad_s: 0.0,
        rho_rad: 0.0,
        turbulence_severity: 0.0,
        turbulence_w20_m_s: 0.0,
        gust_m_s: 0.0,
        mass_pct: 0.0,
        iyy_pct: 0.0,
        cg_pct: 0.0,
        elevon_effectiveness_pct: 0.0,
        noise_q_rad_s: 0.0,
        noise_theta_rad: 0.0,
        rate_limit_per_s: 0.0,
    }
}

fn placeholder_record() -> RunRecord {
    RunRecord::new(&placeholder_params(), RunOutcome::default())
}

fn not_a_struct() -> ColumnError {
    ColumnError("a row must be a struct of named fields".into())
}

/// The serde serializer behind [`columns`].
struct ColumnCollector<'a> {
    out: &'a mut Vec<(&'static str, Cell)>,
}

/// Serializes one field's value into a [`Cell`].
struct CellSerializer;

macro_rules! number {
    ($($f:ident: $t:ty),*) => {
        $(fn $f(self, v: $t) -> Result<Cell, ColumnError> {
            Ok(Cell::Number(v as f64))
        })*
    };
}

macro_rules! unsupported {
    ($ok:ty; $($f:ident($($a:ty),*)),*) => {
        $(fn $f(self, $(_: $a),*) -> Result<$ok, ColumnError> {
            Err(ColumnError(concat!("unsupported value (", stringify!($f), ")").into()))
        })*
    };
}

impl ser::Serializer for CellSerializer {
    type Ok = Cell;
    type Error = ColumnError;
    type SerializeSeq = Impossible<Cell, ColumnError>;
    type SerializeTuple = Impossible<Cell, ColumnError>;
    type SerializeTupleStruct = Impossible<Cell, ColumnError>;
    type SerializeTupleVariant = Impossible<Cell, ColumnError>;
    type SerializeMap = Impossible<Cell, ColumnError>;
    type SerializeStruct = Impossible<Cell, ColumnError>;
    type SerializeStructVariant = Impossible<Cell, ColumnError>;

    number!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
            serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
            serialize_f32: f32, serialize_f64: f64);
    unsupported!(Cell; serialize_bytes(&[u8]), serialize_unit());

    fn serialize_bool(self, v: bool) -> Result<Cell, ColumnError> {
        Ok(Cell::Bool(v))
    }
    fn serialize_char(self, v: char) -> Result<Cell, ColumnError> {
        Ok(Cell::Text(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Cell, ColumnError> {
        Ok(Cell::Text(v.to_string()))
    }
    fn serialize_none(self) -> Result<Cell, ColumnError> {
        Ok(Cell::Number(f64::NAN))
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<Cell, ColumnError> {
        v.serialize(self)
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<Cell, ColumnError> {
        Ok(Cell::Text(name.to_string()))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Cell, ColumnError> {
        Ok(Cell::Text(variant.to_string()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Cell, ColumnError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Cell, ColumnError> {
        Err(ColumnError("unsupported value (newtype variant)".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, ColumnError> {
        Err(ColumnError("unsupported value (sequence)".into()))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, ColumnError> {
        Err(ColumnError("unsupported value (tuple)".into()))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, ColumnError> {
        Err(ColumnError("unsupported value (tuple struct)".into()))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ColumnError> {
        Err(ColumnError("unsupported value (tuple variant)".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, ColumnError> {
        Err(ColumnError("unsupported value (map)".into()))
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, ColumnError> {
        Err(ColumnError("unsupported value (nested struct)".into()))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ColumnError> {
        Err(ColumnError("unsupported value (struct variant)".into()))
    }
}

impl<'a> SerializeStruct for ColumnCollector<'a> {
    type Ok = ();
    type Error = ColumnError;

    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), ColumnError> {
        let cell = value
            .serialize(CellSerializer)
            .map_err(|e| ColumnError(format!("field `{key}`: {}", e.0)))?;
        self.out.push((key, cell));
        Ok(())
    }

    fn end(self) -> Result<(), ColumnError> {
        Ok(())
    }
}

impl<'a> ser::Serializer for ColumnCollector<'a> {
    type Ok = ();
    type Error = ColumnError;
    type SerializeSeq = Impossible<(), ColumnError>;
    type SerializeTuple = Impossible<(), ColumnError>;
    type SerializeTupleStruct = Impossible<(), ColumnError>;
    type SerializeTupleVariant = Impossible<(), ColumnError>;
    type SerializeMap = Impossible<(), ColumnError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), ColumnError>;

    unsupported!((); serialize_bool(bool), serialize_i8(i8), serialize_i16(i16),
        serialize_i32(i32), serialize_i64(i64), serialize_u8(u8), serialize_u16(u16),
        serialize_u32(u32), serialize_u64(u64), serialize_f32(f32), serialize_f64(f64),
        serialize_char(char), serialize_str(&str), serialize_bytes(&[u8]), serialize_none(),
        serialize_unit(), serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str));

    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, ColumnError> {
        Err(not_a_struct())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<(), ColumnError> {
        v.serialize(self)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), ColumnError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), ColumnError> {
        Err(ColumnError("unsupported value (newtype variant)".into()))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, ColumnError> {
        Ok(self)
    }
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
        o.nonlinear.gm_low_db = f64::NEG_INFINITY;
        let r = RunRecord::new(&placeholder_params(), o);
        let cols = columns(&r).unwrap();
        let get = |n: &str| cols.iter().find(|(c, _)| *c == n).unwrap().1.number();
        assert_eq!(get("ts_s"), Some(1.5));
        assert_eq!(get("nl_gm_low_db"), Some(f64::NEG_INFINITY));
        assert!(get("nl_pm_deg").unwrap().is_nan());
        assert_eq!(get("scheme"), None);
        assert!(param_columns().contains(&"speed_m_s"));
        assert!(!param_columns().contains(&"ts_s"));
    }

    #[test]
    fn nested_values_are_refused() {
        #[derive(serde::Serialize)]
        struct Nested {
            a: Vec<f64>,
        }
        let e = columns(&Nested { a: vec![1.0] }).unwrap_err().to_string();
        assert!(e.contains("field `a`"), "{e}");
    }
}
