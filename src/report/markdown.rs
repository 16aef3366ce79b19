//! A small Markdown table builder and number formatting helpers.
//!
//! Non-finite numbers are shown the same way everywhere in the reports:
//! NaN (a failed or undefined quantity) as `-`, `+inf` as `inf` and `-inf` as
//! `-inf` (for example a gain margin with no phase crossover, which the margin
//! code reports as `inf`).

/// Column alignment in a [`MarkdownTable`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Align {
    /// `:---` (the default).
    #[default]
    Left,
    /// `---:` (use for numbers).
    Right,
    /// `:---:`.
    Center,
}

/// A GitHub-flavoured Markdown table, built row by row.
///
/// ```
/// use imcpitch::report::{fmt_sig, Align, MarkdownTable};
/// let md = MarkdownTable::new(["scheme", "Ms"])
///     .align(1, Align::Right)
///     .row(["IMC-i", &fmt_sig(1.4213, 3)])
///     .render();
/// assert!(md.contains("| IMC-i  | 1.42 |"));
/// ```
///
/// Cells are escaped (`|` becomes `\|`, line breaks become spaces). A row
/// shorter than the header is padded with empty cells; a longer row adds
/// unnamed columns (so no data is ever dropped).
#[derive(Debug, Clone, Default)]
pub struct MarkdownTable {
    headers: Vec<String>,
    align: Vec<Align>,
    /// Alignment of columns beyond `align` (extra columns of long rows).
    rest: Align,
    rows: Vec<Vec<String>>,
}

fn escape_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\r', '\n'], " ")
}

impl MarkdownTable {
    /// A table with these column headers.
    pub fn new<I, S>(headers: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        let headers: Vec<String> = headers
            .into_iter()
            .map(|h| escape_cell(h.as_ref()))
            .collect();
        Self {
            align: vec![Align::Left; headers.len()],
            headers,
            rest: Align::Left,
            rows: Vec::new(),
        }
    }

    /// Sets the alignment of column `column` (0-based; out of range is ignored
    /// until the column exists, then applied).
    pub fn align(mut self, column: usize, align: Align) -> Self {
        if self.align.len() <= column {
            self.align.resize(column + 1, Align::Left);
        }
        self.align[column] = align;
        self
    }

    /// Right-aligns every column except the first, including columns that
    /// long rows add later (the usual layout of a results table: a name
    /// column, then numbers).
    pub fn numeric(mut self) -> Self {
        let n = self.headers.len().max(self.align.len());
        self.align.resize(n, Align::Left);
        for a in self.align.iter_mut().skip(1) {
            *a = Align::Right;
        }
        self.rest = Align::Right;
        self
    }

    /// Appends a row (builder style).
    pub fn row<I, S>(mut self, cells: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        self.push_row(cells);
        self
    }

    /// Appends a row (in-place, for loops).
    pub fn push_row<I, S>(&mut self, cells: I)
    where
        I: IntoIterator<Item = S>,
        S: AsRef<str>,
    {
        self.rows
            .push(cells.into_iter().map(|c| escape_cell(c.as_ref())).collect());
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table has no data rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Renders the table with columns padded to a common width (readable as
    /// plain text too), ending with a newline.
    pub fn render(&self) -> String {
        let ncols = self
            .rows
            .iter()
            .map(Vec::len)
            .chain([self.headers.len()])
            .max()
            .unwrap_or(0);
        if ncols == 0 {
            return String::new();
        }
        let cell = |r: &[String], i: usize| r.get(i).map_or("", String::as_str).to_string();
        let mut widths = vec![3usize; ncols];
        for r in std::iter::once(&self.headers).chain(&self.rows) {
            for (i, w) in widths.iter_mut().enumerate() {
                *w = (*w).max(cell(r, i).chars().count());
            }
        }
        let align = |i: usize| self.align.get(i).copied().unwrap_or(self.rest);
        let line = |r: &[String]| {
            let mut s = String::from("|");
            for (i, &w) in widths.iter().enumerate() {
                let c = cell(r, i);
                let pad = w - c.chars().count();
                let (l, rr) = match align(i) {
                    Align::Left => (0, pad),
                    Align::Right => (pad, 0),
                    Align::Center => (pad / 2, pad - pad / 2),
                };
                s.push(' ');
                s.push_str(&" ".repeat(l));
                s.push_str(&c);
                s.push_str(&" ".repeat(rr));
                s.push_str(" |");
            }
            s.push('\n');
            s
        };
        let mut out = line(&self.headers);
        out.push('|');
        for (i, &w) in widths.iter().enumerate() {
            let rule = match align(i) {
                Align::Left => format!(":{}", "-".repeat(w - 1)),
                Align::Right => format!("{}:", "-".repeat(w - 1)),
                Align::Center => format!(":{}:", "-".repeat(w - 2)),
            };
            out.push(' ');
            out.push_str(&rule);
            out.push_str(" |");
        }
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }
}

/// Text for a non-finite value: `-` (NaN), `inf`, `-inf`; `None` if finite.
fn non_finite(x: f64) -> Option<String> {
    if x.is_nan() {
        Some("-".into())
    } else if x == f64::INFINITY {
        Some("inf".into())
    } else if x == f64::NEG_INFINITY {
        Some("-inf".into())
    } else {
        None
    }
}

/// Formats `x` with `sig` significant digits (at least 1).
///
/// Plain notation for `1e-3 <= |x| < 1e6`, scientific (`1.23e-5`) outside;
/// trailing zeros are kept (they state the precision). NaN gives `-`,
/// infinities `inf` / `-inf`.
///
/// ```
/// use imcpitch::report::fmt_sig;
/// assert_eq!(fmt_sig(0.063_24, 3), "0.0632");
/// assert_eq!(fmt_sig(1234.5, 3), "1230");
/// assert_eq!(fmt_sig(9.996, 3), "10.0");
/// assert_eq!(fmt_sig(2.5e-5, 2), "2.5e-5");
/// assert_eq!(fmt_sig(f64::NAN, 3), "-");
/// ```
pub fn fmt_sig(x: f64, sig: usize) -> String {
    if let Some(s) = non_finite(x) {
        return s;
    }
    let sig = sig.max(1);
    if x == 0.0 {
        return if sig > 1 {
            format!("{:.*}", sig - 1, 0.0)
        } else {
            "0".into()
        };
    }
    // Round to `sig` digits first, so that 9.996 -> 10.0 gets the magnitude
    // of the rounded value.
    let sci = format!("{:.*e}", sig - 1, x);
    let exp: i32 = sci
        .rsplit_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    if !(-3..6).contains(&exp) {
        return sci;
    }
    let decimals = (sig as i32 - 1 - exp).max(0) as usize;
    // Format the rounded value so that digits beyond `sig` in the integer
    // part become zeros (1234.5 -> "1230" with 3 digits).
    let rounded: f64 = sci.parse().unwrap_or(x);
    format!("{:.*}", decimals, rounded)
}

/// Formats `x` with a fixed number of decimals; non-finite as in [`fmt_sig`].
///
/// ```
/// use imcpitch::report::fmt_fixed;
/// assert_eq!(fmt_fixed(3.14159, 2), "3.14");
/// assert_eq!(fmt_fixed(f64::INFINITY, 2), "inf");
/// ```
pub fn fmt_fixed(x: f64, decimals: usize) -> String {
    non_finite(x).unwrap_or_else(|| format!("{:.*}", decimals, x))
}

/// Short label for an axis tick or a plot annotation: [`fmt_sig`] with
/// `sig` digits and trailing zeros (and a trailing `.`) removed.
///
/// ```
/// use imcpitch::report::fmt_short;
/// assert_eq!(fmt_short(0.30000000000000004, 4), "0.3");
/// assert_eq!(fmt_short(100.0, 3), "100");
/// assert_eq!(fmt_short(1.5e-5, 3), "1.5e-5");
/// ```
pub fn fmt_short(x: f64, sig: usize) -> String {
    let s = fmt_sig(x, sig);
    let (mant, exp) = match s.split_once('e') {
        Some((m, e)) => (m.to_string(), format!("e{e}")),
        None => (s.clone(), String::new()),
    };
    let mant = if mant.contains('.') {
        mant.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        mant
    };
    let mant = if mant == "-0" { "0".to_string() } else { mant };
    format!("{mant}{exp}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_digits() {
        assert_eq!(fmt_sig(1.0, 3), "1.00");
        assert_eq!(fmt_sig(-0.4236, 3), "-0.424");
        assert_eq!(fmt_sig(123456.0, 3), "123000");
        assert_eq!(fmt_sig(1.0e6, 3), "1.00e6");
        assert_eq!(fmt_sig(0.001, 2), "0.0010");
        assert_eq!(fmt_sig(0.00099, 2), "9.9e-4");
        assert_eq!(fmt_sig(0.0, 3), "0.00");
        assert_eq!(fmt_sig(f64::NEG_INFINITY, 3), "-inf");
        assert_eq!(fmt_sig(0.9999, 2), "1.0");
    }

    #[test]
    fn table_pads_and_escapes() {
        let t = MarkdownTable::new(["a", "b"])
            .numeric()
            .row(["x|y", "1"])
            .row(["z"])
            .row(["p", "2", "extra"]);
        let s = t.render();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines.len(), 5);
        assert!(lines[2].contains("x\\|y"));
        // All lines have the same number of unescaped separators: 3 columns.
        for l in &lines {
            assert_eq!(l.replace("\\|", "").matches('|').count(), 4, "{l}");
        }
        // Widths: "x\\|y" is 4 chars, "b" gets the minimum 3, "extra" 5; the
        // unnamed third column inherits numeric()'s right alignment.
        assert_eq!(lines[1], "| :--- | --: | ----: |");
        assert_eq!(t.len(), 3);
    }

    #[test]
    fn short_ticks() {
        assert_eq!(fmt_short(-0.0, 3), "0");
        assert_eq!(fmt_short(0.05, 3), "0.05");
        assert_eq!(fmt_short(f64::NAN, 3), "-");
    }
}
