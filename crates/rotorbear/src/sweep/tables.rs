//! The sweep's tables: CSV rows written in point order, converted to Parquet when complete.

use crate::{Error, Result};
use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::Arc;

/// Column types of the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// 64-bit integer.
    Int,
    /// 64-bit float; empty cells are nulls.
    Float,
    /// UTF-8 text.
    Text,
}

/// A table's name and columns.
#[derive(Debug, Clone)]
pub struct TableSchema {
    /// File stem, e.g. `points`.
    pub name: &'static str,
    /// (column name, type).
    pub columns: Vec<(String, ColumnType)>,
}

impl TableSchema {
    /// The CSV header line (without newline).
    pub fn header(&self) -> String {
        self.columns
            .iter()
            .map(|c| c.0.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// An I/O error on `path`.
pub fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

fn pq(path: &Path, e: parquet::errors::ParquetError) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// Converts a complete CSV table to Parquet (snappy-compressed, row groups of 65 536 rows),
/// streaming: at most one row group is held in memory.
pub fn csv_to_parquet(schema: &TableSchema, csv: &Path, out: &Path) -> Result<()> {
    let reader = std::io::BufReader::new(std::fs::File::open(csv).map_err(|e| io(csv, e))?);
    csv_text_to_parquet(schema, reader, csv, out)
}

/// [`csv_to_parquet`] of CSV text read from `reader` (header line first); `csv` names it in
/// errors.
pub fn csv_text_to_parquet(
    schema: &TableSchema,
    reader: impl BufRead,
    csv: &Path,
    out: &Path,
) -> Result<()> {
    use parquet::basic::{LogicalType, Repetition, Type as Physical};
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;

    let fields = schema
        .columns
        .iter()
        .map(|(name, t)| {
            let b = match t {
                ColumnType::Int => Type::primitive_type_builder(name, Physical::INT64)
                    .with_repetition(Repetition::REQUIRED),
                ColumnType::Float => Type::primitive_type_builder(name, Physical::DOUBLE)
                    .with_repetition(Repetition::OPTIONAL),
                ColumnType::Text => Type::primitive_type_builder(name, Physical::BYTE_ARRAY)
                    .with_repetition(Repetition::REQUIRED)
                    .with_logical_type(Some(LogicalType::String)),
            };
            Arc::new(b.build().expect("valid column"))
        })
        .collect();
    let message = Arc::new(
        Type::group_type_builder(schema.name)
            .with_fields(fields)
            .build()
            .expect("valid schema"),
    );
    let props = Arc::new(
        WriterProperties::builder()
            .set_compression(parquet::basic::Compression::SNAPPY)
            .set_created_by(format!("rotorbear {}", env!("CARGO_PKG_VERSION")))
            .build(),
    );
    let file = std::fs::File::create(out).map_err(|e| io(out, e))?;
    let mut writer = SerializedFileWriter::new(file, message, props).map_err(|e| pq(out, e))?;
    /// One row group's cells of a column, parsed as they are read.
    enum Column {
        Int(Vec<i64>),
        /// Values of the non-null cells and the definition level of every cell.
        Float(Vec<f64>, Vec<i16>),
        Text(Vec<ByteArray>),
    }
    let mut reader = reader;
    let mut line = String::new();
    // the header
    reader.read_line(&mut line).map_err(|e| io(csv, e))?;
    let ncol = schema.columns.len();
    let mut done = false;
    while !done {
        let mut columns: Vec<Column> = schema
            .columns
            .iter()
            .map(|(_, t)| match t {
                ColumnType::Int => Column::Int(Vec::new()),
                ColumnType::Float => Column::Float(Vec::new(), Vec::new()),
                ColumnType::Text => Column::Text(Vec::new()),
            })
            .collect();
        let mut rows = 0;
        while rows < 65_536 {
            line.clear();
            if reader.read_line(&mut line).map_err(|e| io(csv, e))? == 0 {
                done = true;
                break;
            }
            // what `BufRead::lines` strips: the "\n" or "\r\n" ending the line
            let text = match line.strip_suffix('\n') {
                Some(t) => t.strip_suffix('\r').unwrap_or(t),
                None => &line,
            };
            let parts: Vec<&str> = split_csv(text);
            if parts.len() != ncol {
                return Err(Error::RowLength {
                    table: csv.display().to_string(),
                    cells: parts.len(),
                    expected_from: "header",
                    expected: ncol,
                });
            }
            for (c, p) in columns.iter_mut().zip(parts) {
                match c {
                    Column::Int(v) => v.push(p.parse().unwrap_or(0)),
                    Column::Float(v, def) => match p.parse() {
                        Ok(x) => {
                            v.push(x);
                            def.push(1);
                        }
                        Err(_) => def.push(0),
                    },
                    Column::Text(v) => v.push(ByteArray::from(unquote(p).as_str())),
                }
            }
            rows += 1;
        }
        if rows == 0 {
            break;
        }
        let mut rg = writer.next_row_group().map_err(|e| pq(out, e))?;
        let mut index = 0;
        while let Some(mut col) = rg.next_column().map_err(|e| pq(out, e))? {
            match &columns[index] {
                Column::Int(v) => {
                    col.typed::<Int64Type>()
                        .write_batch(v, None, None)
                        .map_err(|e| pq(out, e))?;
                }
                Column::Float(v, def) => {
                    col.typed::<DoubleType>()
                        .write_batch(v, Some(def), None)
                        .map_err(|e| pq(out, e))?;
                }
                Column::Text(v) => {
                    col.typed::<ByteArrayType>()
                        .write_batch(v, None, None)
                        .map_err(|e| pq(out, e))?;
                }
            }
            col.close().map_err(|e| pq(out, e))?;
            index += 1;
        }
        rg.close().map_err(|e| pq(out, e))?;
    }
    writer.close().map_err(|e| pq(out, e))?;
    Ok(())
}

/// One cell of a table read back from Parquet by [`read_parquet_rows`], as it is stored.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A null: an empty CSV cell.
    Null,
    /// An integer column's value.
    Int(i64),
    /// A float column's value.
    Float(f64),
    /// A text column's value.
    Text(String),
}

impl Cell {
    /// The cell as the CSV holds it: integers in decimal, floats in the shortest round-trip
    /// form [`float`] writes (empty for a null), text unquoted.
    pub fn text(&self) -> std::borrow::Cow<'_, str> {
        match self {
            Cell::Null => "".into(),
            Cell::Int(v) => v.to_string().into(),
            Cell::Float(v) => float(*v).into(),
            Cell::Text(s) => s.as_str().into(),
        }
    }

    /// The number [`Cell::text`] parses to, NaN where it does not parse — without formatting
    /// and parsing: a float is its own value (the shortest round-trip form parses back to
    /// it), an integer its nearest `f64` (as parsing its decimal gives).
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
}

/// A Parquet table written by [`csv_to_parquet`]: the CSV's header and its rows of typed
/// cells ([`Cell::text`] gives a cell as the CSV holds it, [`Cell::number`] its value, bit for
/// bit).
pub fn read_parquet_rows(path: &Path) -> Result<(Vec<String>, Vec<Vec<Cell>>)> {
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::FileReader;
    let (reader, header) = open_parquet(path)?;
    let bad = |name: &str, what: &str| Error::Io {
        path: path.display().to_string(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("column `{name}` {what}, not a rotorbear sweep table's int, float or text"),
        ),
    };
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    // column by column (the typed column readers: a fraction of the record API's cost), each
    // row group's cells then dealt into its rows
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(|e| pq(path, e))?;
        let n = group.metadata().num_rows() as usize;
        let first = rows.len();
        rows.extend((0..n).map(|_| Vec::with_capacity(header.len())));
        for (c, name) in header.iter().enumerate() {
            let descr = group.metadata().column(c).column_descr_ptr();
            if descr.max_rep_level() != 0 {
                return Err(bad(name, "is repeated"));
            }
            let max_def = descr.max_def_level();
            let mut defs: Vec<i16> = Vec::with_capacity(n);
            // non-null values in order, then spread over the rows by their definition levels
            let mut cells: Vec<Cell> = Vec::with_capacity(n);
            macro_rules! read {
                ($r:expr, $cell:expr) => {{
                    let mut r = $r;
                    let mut values = Vec::with_capacity(n);
                    let mut total = 0;
                    while total < n {
                        let (records, _, _) = r
                            .read_records(n - total, Some(&mut defs), None, &mut values)
                            .map_err(|e| pq(path, e))?;
                        if records == 0 {
                            return Err(bad(name, "ends before its row group"));
                        }
                        total += records;
                    }
                    let mut values = values.into_iter();
                    for k in 0..n {
                        let present = max_def == 0 || defs[k] == max_def;
                        cells.push(if present {
                            let v = values
                                .next()
                                .ok_or_else(|| bad(name, "has fewer values than rows"))?;
                            $cell(v)?
                        } else {
                            Cell::Null
                        });
                    }
                }};
            }
            match group.get_column_reader(c).map_err(|e| pq(path, e))? {
                ColumnReader::Int64ColumnReader(r) => {
                    read!(r, |v: i64| Ok::<_, Error>(Cell::Int(v)))
                }
                ColumnReader::DoubleColumnReader(r) => {
                    read!(r, |v: f64| Ok::<_, Error>(Cell::Float(v)))
                }
                ColumnReader::ByteArrayColumnReader(r) => {
                    read!(r, |v: parquet::data_type::ByteArray| {
                        String::from_utf8(v.data().to_vec())
                            .map(Cell::Text)
                            .map_err(|_| bad(name, "holds text that is not UTF-8"))
                    })
                }
                _ => return Err(bad(name, "holds another physical type")),
            }
            for (row, cell) in rows[first..].iter_mut().zip(cells) {
                row.push(cell);
            }
        }
    }
    Ok((header, rows))
}

/// A Parquet file opened for reading, and its column names in order.
pub(crate) fn open_parquet(
    path: &Path,
) -> Result<(
    parquet::file::reader::SerializedFileReader<std::fs::File>,
    Vec<String>,
)> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = std::fs::File::open(path).map_err(|e| io(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(|e| pq(path, e))?;
    let columns = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    Ok((reader, columns))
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

/// A float cell: shortest round-trip text, empty for NaN.
pub fn float(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v:e}")
    }
}

/// Appends [`float`]`(v)` to `out` without building a string of its own (sweeps write
/// hundreds of thousands of cells).
pub fn push_float(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    if !v.is_nan() {
        write!(out, "{v:e}").expect("a String takes every write");
    }
}

/// Appends `text` to `w`, mapping errors to the path.
pub fn append(w: &mut impl Write, text: &str, path: &Path) -> Result<()> {
    w.write_all(text.as_bytes()).map_err(|e| io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table `t` of these columns.
    fn schema(columns: &[(&str, ColumnType)]) -> TableSchema {
        TableSchema {
            name: "t",
            columns: columns.iter().map(|(n, t)| (n.to_string(), *t)).collect(),
        }
    }

    #[test]
    fn push_float_appends_what_float_gives() {
        for v in [
            0.1 + 0.2,
            -0.0,
            0.0,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1.0,
            -123456.789,
        ] {
            let mut out = String::from("a,");
            push_float(&mut out, v);
            assert_eq!(out, format!("a,{}", float(v)), "{v:?}");
        }
    }

    /// Parquet cells read back are the CSV's cells: ints, shortest round-trip floats (awkward
    /// ones included), nulls as empty, quoted text unquoted.
    #[test]
    fn the_column_readers_give_the_record_apis_cells_over_row_groups_and_nulls() {
        // the reference: parquet's row-by-row record API, as the tables were first read
        fn record_rows(path: &Path) -> Vec<Vec<Cell>> {
            use parquet::file::reader::FileReader;
            use parquet::record::Field;
            let (reader, _) = open_parquet(path).unwrap();
            reader
                .get_row_iter(None)
                .unwrap()
                .map(|row| {
                    row.unwrap()
                        .into_columns()
                        .into_iter()
                        .map(|(_, field)| match field {
                            Field::Null => Cell::Null,
                            Field::Long(v) => Cell::Int(v),
                            Field::Double(v) => Cell::Float(v),
                            Field::Str(v) => Cell::Text(v),
                            other => panic!("{other:?}"),
                        })
                        .collect()
                })
                .collect()
        }
        let schema = schema(&[
            ("point", ColumnType::Int),
            ("x", ColumnType::Float),
            ("label", ColumnType::Text),
            ("y", ColumnType::Float),
        ]);
        // 70 000 rows: two row groups (65 536 rows each at most); empty floats are nulls
        let mut csv = schema.header() + "\n";
        for i in 0..70_000u64 {
            let x = if i % 7 == 3 {
                String::new()
            } else {
                float(i as f64 / 3.0)
            };
            let y = if i % 11 == 0 {
                String::new()
            } else {
                float(-(i as f64).sqrt())
            };
            let label = if i % 5 == 0 {
                quote("a, \"b\"")
            } else {
                format!("p{i}")
            };
            csv.push_str(&format!("{i},{x},{label},{y}\n"));
        }
        let dir = std::env::temp_dir().join(format!("rotorbear-columns-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("t.parquet");
        csv_text_to_parquet(&schema, csv.as_bytes(), Path::new("t.csv"), &out).unwrap();
        let (header, rows) = read_parquet_rows(&out).unwrap();
        let reference = record_rows(&out);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(header, ["point", "x", "label", "y"]);
        assert_eq!(rows.len(), 70_000);
        assert_eq!(reference.len(), rows.len());
        let mut nulls = 0;
        for (i, (a, b)) in rows.iter().zip(&reference).enumerate() {
            assert_eq!(a.len(), 4, "row {i}");
            for (x, y) in a.iter().zip(b) {
                let same = match (x, y) {
                    (Cell::Float(p), Cell::Float(q)) => p.to_bits() == q.to_bits(),
                    (Cell::Null, Cell::Null) => {
                        nulls += 1;
                        true
                    }
                    _ => x == y,
                };
                assert!(same, "row {i}: {x:?} vs {y:?}");
            }
        }
        assert_eq!(nulls, 10_000 + 6_364, "the empty cells");
    }

    /// Lines end as `BufRead::lines` ends them: "\n" or "\r\n", the last one possibly
    /// without either; a row with the wrong number of cells is an error naming the table.
    #[test]
    fn rows_end_at_lf_or_crlf_and_the_last_needs_neither() {
        let schema = schema(&[
            ("point", ColumnType::Int),
            ("x", ColumnType::Float),
            ("label", ColumnType::Text),
        ]);
        let dir = std::env::temp_dir().join(format!("rotorbear-ends-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("t.parquet");
        let csv = "point,x,label\r\n0,1.5,a\r\n1,,b\n2,-0.25,c";
        csv_text_to_parquet(&schema, csv.as_bytes(), Path::new("t.csv"), &out).unwrap();
        let (header, rows) = read_parquet_rows(&out).unwrap();
        assert_eq!(header, ["point", "x", "label"]);
        let t = |s: &str| Cell::Text(s.into());
        assert_eq!(
            rows,
            vec![
                vec![Cell::Int(0), Cell::Float(1.5), t("a")],
                vec![Cell::Int(1), Cell::Null, t("b")],
                vec![Cell::Int(2), Cell::Float(-0.25), t("c")],
            ]
        );
        let bad = "point,x,label\n0,1.5\n";
        let e = csv_text_to_parquet(&schema, bad.as_bytes(), Path::new("t.csv"), &out)
            .unwrap_err()
            .to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            e.contains("t.csv") && e.contains("2 cells, the header 3"),
            "{e}"
        );
    }

    #[test]
    fn parquet_cells_are_the_csv_cells() {
        let schema = schema(&[
            ("point", ColumnType::Int),
            ("label", ColumnType::Text),
            ("value", ColumnType::Float),
        ]);
        let values = [
            0.1 + 0.2,
            5e-324,
            -1.7976931348623157e308,
            f64::NAN,
            1.0 / 3.0,
            -0.0,
            f64::INFINITY,
        ];
        let mut csv = schema.header() + "\n";
        let mut expected = Vec::new();
        for (i, v) in values.iter().enumerate() {
            let label = if i == 2 { "a, \"b\"" } else { "plain" };
            csv.push_str(&format!("{i},{},{}\n", quote(label), float(*v)));
            expected.push(vec![i.to_string(), label.to_string(), float(*v)]);
        }
        let dir = std::env::temp_dir().join(format!("rotorbear-cells-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("t.parquet");
        csv_text_to_parquet(&schema, csv.as_bytes(), Path::new("t.csv"), &out).unwrap();
        let (header, typed) = read_parquet_rows(&out).unwrap();
        // each cell as the CSV holds it
        let rows: Vec<Vec<String>> = typed
            .iter()
            .map(|row| row.iter().map(|c| c.text().into_owned()).collect())
            .collect();
        std::fs::remove_dir_all(&dir).unwrap();
        // the typed cells give what parsing their text gives, bit for bit
        for (row, cells) in rows.iter().zip(&typed) {
            assert_eq!(row[0].parse::<usize>().ok(), cells[0].index());
            assert_eq!(row[1], cells[1].text());
            let parsed: f64 = row[2].parse().unwrap_or(f64::NAN);
            let number = cells[2].number();
            assert!(parsed.to_bits() == number.to_bits() || (parsed.is_nan() && number.is_nan()));
            assert_eq!(
                row[0].parse::<f64>().unwrap().to_bits(),
                cells[0].number().to_bits()
            );
        }
        assert_eq!(header, ["point", "label", "value"]);
        assert_eq!(rows, expected);
        for (row, v) in rows.iter().zip(values) {
            let back: f64 = row[2].parse().unwrap_or(f64::NAN);
            assert!(back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()));
        }
    }
}
