//! One typed table model for every table rotorbear writes or reads back: the sweep's tables
//! (`points`, `peaks`, `poincare`, `spectra`, `timing`) in memory, as CSV text and as Parquet.
//!
//! A [`Table`] is a [`TableSchema`] (name, typed columns) and its [`Column`]s. Cells are
//! integers, floats or text; a float column's NaN is a null: an empty CSV cell, a null
//! Parquet value. The CSV text of a cell:
//!
//! - an integer in decimal (`500`, `-3`);
//! - a float whose value is an integer of magnitude below 10¹⁵ in plain decimal (`500`, `-0`,
//!   `100000000000000`, never `5e2`); any other float in Rust's shortest round-trip
//!   scientific form (`1.5e-5`, `3.3333333333333335e-1`, `inf`, `1e15`); NaN empty. Both
//!   forms parse back to the same bits ([`float`]);
//! - text as it is, quoted (`"a, ""b"""`) when it holds a comma, a quote or a newline.
//!
//! Parsing a table's CSV text back ([`Table::append_csv`]) is strict: a cell that is not of
//! its column's type is an error naming the table, the line and the column.

mod parquet;

pub(crate) use self::parquet::{csv_to_parquet, open_parquet, pq};
pub use self::parquet::{read_parquet, read_parquet_rows, write_parquet, ROW_GROUP_ROWS};

use crate::{Error, Result};
use std::borrow::Cow;
use std::fmt::Write as _;
use std::path::Path;

/// Column types of the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// 64-bit integer.
    Int,
    /// 64-bit float; NaN (an empty CSV cell) is a null.
    Float,
    /// UTF-8 text.
    Text,
}

/// A table's name and columns.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSchema {
    /// File stem, e.g. `points`.
    pub name: String,
    /// (column name, type).
    pub columns: Vec<(String, ColumnType)>,
}

impl TableSchema {
    /// A schema of these columns.
    pub fn new(name: &str, columns: &[(&str, ColumnType)]) -> Self {
        TableSchema {
            name: name.to_string(),
            columns: columns.iter().map(|(n, t)| (n.to_string(), *t)).collect(),
        }
    }

    /// The CSV header line (without newline).
    pub fn header(&self) -> String {
        self.columns
            .iter()
            .map(|c| c.0.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// 64-bit integers.
    Int(Vec<i64>),
    /// 64-bit floats; NaN where the CSV cell is empty (a null in the Parquet table).
    Float(Vec<f64>),
    /// Text.
    Text(Vec<String>),
}

impl Column {
    /// An empty column of type `t`.
    pub fn new(t: ColumnType) -> Self {
        match t {
            ColumnType::Int => Column::Int(Vec::new()),
            ColumnType::Float => Column::Float(Vec::new()),
            ColumnType::Text => Column::Text(Vec::new()),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        match self {
            Column::Int(v) => v.len(),
            Column::Float(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// Whether the column has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `row` (panics past the end).
    pub fn cell(&self, row: usize) -> Cell {
        match self {
            Column::Int(v) => Cell::Int(v[row]),
            Column::Float(v) if v[row].is_nan() => Cell::Null,
            Column::Float(v) => Cell::Float(v[row]),
            Column::Text(v) => Cell::Text(v[row].clone()),
        }
    }

    /// Cell `row` as a number: a float as it is, an integer as its nearest `f64`, text parsed
    /// (NaN where it does not parse).
    pub fn number(&self, row: usize) -> f64 {
        match self {
            Column::Int(v) => v[row] as f64,
            Column::Float(v) => v[row],
            Column::Text(v) => v[row].parse().unwrap_or(f64::NAN),
        }
    }

    /// Cell `row` as its CSV text, unquoted.
    pub fn text(&self, row: usize) -> Cow<'_, str> {
        match self {
            Column::Int(v) => v[row].to_string().into(),
            Column::Float(v) => float(v[row]).into(),
            Column::Text(v) => v[row].as_str().into(),
        }
    }

    fn push(&mut self, cell: Cell) {
        match (self, cell) {
            (Column::Int(v), Cell::Int(x)) => v.push(x),
            (Column::Float(v), Cell::Float(x)) => v.push(x),
            (Column::Float(v), Cell::Null) => v.push(f64::NAN),
            (Column::Text(v), Cell::Text(x)) => v.push(x),
            (column, cell) => panic!("a {cell:?} cell in a column of {column:?}"),
        }
    }

    fn extend(&mut self, other: Column) {
        match (self, other) {
            (Column::Int(v), Column::Int(w)) => v.extend(w),
            (Column::Float(v), Column::Float(w)) => v.extend(w),
            (Column::Text(v), Column::Text(w)) => v.extend(w),
            (a, b) => panic!("columns of different types: {a:?}, {b:?}"),
        }
    }

    fn push_csv(&self, row: usize, out: &mut String) {
        match self {
            Column::Int(v) => write!(out, "{}", v[row]).expect("a String takes every write"),
            Column::Float(v) => push_float(out, v[row]),
            Column::Text(v) => out.push_str(&quote(&v[row])),
        }
    }
}

/// One table: its schema and its columns, in schema order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Name and column names.
    pub schema: TableSchema,
    /// The columns.
    pub columns: Vec<Column>,
}

impl Table {
    /// An empty table of `schema`.
    pub fn new(schema: TableSchema) -> Self {
        let columns = schema
            .columns
            .iter()
            .map(|(_, t)| Column::new(*t))
            .collect();
        Table { schema, columns }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        let i = self.schema.columns.iter().position(|c| c.0 == name)?;
        Some(&self.columns[i])
    }

    /// The float column `name`, if the table has one.
    pub fn floats(&self, name: &str) -> Option<&[f64]> {
        match self.column(name)? {
            Column::Float(v) => Some(v),
            _ => None,
        }
    }

    /// The integer column `name`, if the table has one.
    pub fn ints(&self, name: &str) -> Option<&[i64]> {
        match self.column(name)? {
            Column::Int(v) => Some(v),
            _ => None,
        }
    }

    /// The text column `name`, if the table has one.
    pub fn texts(&self, name: &str) -> Option<&[String]> {
        match self.column(name)? {
            Column::Text(v) => Some(v),
            _ => None,
        }
    }

    /// The column names, in order.
    pub fn header(&self) -> Vec<String> {
        self.schema.columns.iter().map(|c| c.0.clone()).collect()
    }

    /// Appends one row of cells in column order (a [`Cell::Null`] only in a float column).
    ///
    /// # Panics
    /// When a cell's type is not its column's or the row's length is not the schema's: the
    /// caller's rows do not match its schema.
    pub fn push_row(&mut self, cells: impl IntoIterator<Item = Cell>) {
        let mut n = 0;
        for (column, cell) in self.columns.iter_mut().zip(cells) {
            column.push(cell);
            n += 1;
        }
        assert_eq!(n, self.columns.len(), "a row of table {}", self.schema.name);
    }

    /// Appends the rows of `other`, a table of the same schema.
    pub fn extend(&mut self, other: Table) {
        debug_assert_eq!(self.schema, other.schema);
        for (a, b) in self.columns.iter_mut().zip(other.columns) {
            a.extend(b);
        }
    }

    /// Appends the rows as CSV lines (no header), each ending in `\n`.
    pub fn push_csv(&self, out: &mut String) {
        for row in 0..self.rows() {
            for (k, column) in self.columns.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                column.push_csv(row, out);
            }
            out.push('\n');
        }
    }

    /// The rows as CSV lines (no header).
    pub fn csv_rows(&self) -> String {
        let mut out = String::new();
        self.push_csv(&mut out);
        out
    }

    /// Appends one CSV line (without its line ending) of this table's columns; `source` and
    /// `line` (1-based) name it in errors.
    pub fn append_csv(&mut self, text: &str, source: &Path, line: usize) -> Result<()> {
        let parts = split_csv(text);
        if parts.len() != self.columns.len() {
            return Err(invalid_data(
                source,
                format!(
                    "line {line}: a row has {} cells, the header {}",
                    parts.len(),
                    self.columns.len()
                ),
            ));
        }
        // parse every cell before pushing any, so a bad row leaves the table as it was
        let mut cells = Vec::with_capacity(parts.len());
        for ((name, t), p) in self.schema.columns.iter().zip(parts) {
            let bad = || {
                invalid_data(
                    source,
                    format!("line {line}, column `{name}`: {p:?} is not {t:?}"),
                )
            };
            cells.push(match t {
                ColumnType::Int => Cell::Int(p.parse().map_err(|_| bad())?),
                ColumnType::Float if p.is_empty() => Cell::Null,
                ColumnType::Float => Cell::Float(p.parse().map_err(|_| bad())?),
                ColumnType::Text => Cell::Text(unquote(p)),
            });
        }
        self.push_row(cells);
        Ok(())
    }

    /// Reads a CSV file of `schema` (header line first, which must be the schema's).
    pub fn read_csv(schema: TableSchema, path: &Path) -> Result<Table> {
        use std::io::BufRead;
        let file = std::fs::File::open(path).map_err(|e| io(path, e))?;
        let mut table = Table::new(schema);
        for (n, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.map_err(|e| io(path, e))?;
            if n == 0 {
                if line != table.schema.header() {
                    return Err(invalid_data(
                        path,
                        format!("header {line:?}, expected {:?}", table.schema.header()),
                    ));
                }
                continue;
            }
            table.append_csv(&line, path, n + 1)?;
        }
        Ok(table)
    }
}

/// One cell of a table, as it is stored.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A null: an empty CSV cell of a float column.
    Null,
    /// An integer column's value.
    Int(i64),
    /// A float column's value.
    Float(f64),
    /// A text column's value.
    Text(String),
}

impl Cell {
    /// The cell as the CSV holds it: integers in decimal, floats as [`float`] writes them
    /// (empty for a null), text unquoted.
    pub fn text(&self) -> Cow<'_, str> {
        match self {
            Cell::Null => "".into(),
            Cell::Int(v) => v.to_string().into(),
            Cell::Float(v) => float(*v).into(),
            Cell::Text(s) => s.as_str().into(),
        }
    }

    /// The number [`Cell::text`] parses to, NaN where it does not parse — without formatting
    /// and parsing: a float is its own value (its text parses back to it), an integer its
    /// nearest `f64` (as parsing its decimal gives).
    pub fn number(&self) -> f64 {
        match self {
            Cell::Null => f64::NAN,
            Cell::Int(v) => *v as f64,
            Cell::Float(v) => *v,
            Cell::Text(s) => s.parse().unwrap_or(f64::NAN),
        }
    }

    /// The index [`Cell::text`] parses to, if it is one.
    pub fn index(&self) -> Option<usize> {
        match self {
            Cell::Int(v) => usize::try_from(*v).ok(),
            other => other.text().parse().ok(),
        }
    }

    /// A float cell of `v`: [`Cell::Null`] for NaN.
    pub fn float(v: f64) -> Cell {
        if v.is_nan() {
            Cell::Null
        } else {
            Cell::Float(v)
        }
    }
}

/// An I/O error on `path`.
pub(crate) fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A file at `path` that does not hold what it should: `what`.
pub(crate) fn invalid_data(path: &Path, what: String) -> Error {
    io(
        path,
        std::io::Error::new(std::io::ErrorKind::InvalidData, what),
    )
}

/// Splits one CSV line on commas outside double quotes.
pub fn split_csv(line: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut quoted = false;
    for (i, ch) in line.char_indices() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                out.push(&line[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&line[start..]);
    out
}

/// Removes CSV quoting.
pub fn unquote(s: &str) -> String {
    if s.len() >= 2 && s.starts_with('"') && s.ends_with('"') {
        s[1..s.len() - 1].replace("\"\"", "\"")
    } else {
        s.to_string()
    }
}

/// Quotes a text cell when it needs it.
pub fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Floats of an integer value below this magnitude are written in plain decimal: every one is
/// exactly an `f64` (< 2⁵³) and its decimal is at most 15 digits.
const PLAIN_BELOW: f64 = 1e15;

/// A float cell's text: empty for NaN; an integer value of magnitude below 10¹⁵ in plain
/// decimal (`500`, `-0`); anything else in the shortest round-trip scientific form (`1.5e-5`,
/// `inf`). Either parses back to the same bits.
pub fn float(v: f64) -> String {
    let mut out = String::new();
    push_float(&mut out, v);
    out
}

/// Appends [`float`]`(v)` to `out` without building a string of its own (sweeps write
/// hundreds of thousands of cells).
pub fn push_float(out: &mut String, v: f64) {
    if v.is_nan() {
        return;
    }
    if v.fract() == 0.0 && v.abs() < PLAIN_BELOW {
        // `Display` of an integral f64 is its plain decimal (with the sign of -0)
        write!(out, "{v}").expect("a String takes every write");
    } else {
        write!(out, "{v:e}").expect("a String takes every write");
    }
}

#[cfg(test)]
mod tests;
