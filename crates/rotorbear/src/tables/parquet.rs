//! Tables as Parquet: snappy-compressed, row groups of [`ROW_GROUP_ROWS`] rows; integer and
//! text columns required, float columns optional (NaN written as a null).

use super::{invalid_data, io, Cell, Column, ColumnType, Table, TableSchema};
use crate::{Error, Result};
use parquet::file::reader::SerializedFileReader;
use parquet::file::writer::SerializedFileWriter;
use std::path::Path;
use std::sync::Arc;

/// Rows per row group of a table's Parquet file (and the most [`csv_to_parquet`] holds in
/// memory).
pub const ROW_GROUP_ROWS: usize = 65_536;

/// A Parquet error on `path`, as an I/O error.
pub(crate) fn pq(path: &Path, e: parquet::errors::ParquetError) -> Error {
    io(path, std::io::Error::other(e.to_string()))
}

/// A table's Parquet file being written, one row group at a time.
struct Writer {
    writer: SerializedFileWriter<std::fs::File>,
    path: std::path::PathBuf,
}

impl Writer {
    fn create(schema: &TableSchema, out: &Path) -> Result<Self> {
        use parquet::basic::{LogicalType, Repetition, Type as Physical};
        use parquet::file::properties::WriterProperties;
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
            Type::group_type_builder(&schema.name)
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
        let writer = SerializedFileWriter::new(file, message, props).map_err(|e| pq(out, e))?;
        Ok(Writer {
            writer,
            path: out.to_path_buf(),
        })
    }

    /// Writes rows `from..to` of `table` as one row group.
    fn row_group(&mut self, table: &Table, from: usize, to: usize) -> Result<()> {
        use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
        let out = &self.path;
        let mut rg = self.writer.next_row_group().map_err(|e| pq(out, e))?;
        let mut index = 0;
        while let Some(mut col) = rg.next_column().map_err(|e| pq(out, e))? {
            match &table.columns[index] {
                Column::Int(v) => {
                    col.typed::<Int64Type>()
                        .write_batch(&v[from..to], None, None)
                        .map_err(|e| pq(out, e))?;
                }
                Column::Float(v) => {
                    // the non-null values and the definition level of every cell
                    let cells = &v[from..to];
                    let values: Vec<f64> = cells.iter().copied().filter(|x| !x.is_nan()).collect();
                    let def: Vec<i16> = cells.iter().map(|x| i16::from(!x.is_nan())).collect();
                    col.typed::<DoubleType>()
                        .write_batch(&values, Some(&def), None)
                        .map_err(|e| pq(out, e))?;
                }
                Column::Text(v) => {
                    let values: Vec<ByteArray> = v[from..to]
                        .iter()
                        .map(|s| ByteArray::from(s.as_str()))
                        .collect();
                    col.typed::<ByteArrayType>()
                        .write_batch(&values, None, None)
                        .map_err(|e| pq(out, e))?;
                }
            }
            col.close().map_err(|e| pq(out, e))?;
            index += 1;
        }
        rg.close().map_err(|e| pq(out, e))?;
        Ok(())
    }

    fn close(self) -> Result<()> {
        self.writer.close().map_err(|e| pq(&self.path, e))?;
        Ok(())
    }
}

/// Writes `table` to `out` as Parquet, [`ROW_GROUP_ROWS`] rows a row group.
pub fn write_parquet(table: &Table, out: &Path) -> Result<()> {
    let mut writer = Writer::create(&table.schema, out)?;
    let rows = table.rows();
    for from in (0..rows).step_by(ROW_GROUP_ROWS) {
        writer.row_group(table, from, (from + ROW_GROUP_ROWS).min(rows))?;
    }
    writer.close()
}

/// Converts a complete CSV table of `schema` (header line first) to Parquet, streaming: at
/// most one row group is held in memory. Lines end in "\n" or "\r\n", the last one possibly
/// in neither; a cell that is not of its column's type is an error naming `csv`.
pub(crate) fn csv_to_parquet(schema: &TableSchema, csv: &Path, out: &Path) -> Result<()> {
    use std::io::BufRead;
    let file = std::fs::File::open(csv).map_err(|e| io(csv, e))?;
    let mut reader = std::io::BufReader::new(file);
    let mut writer = Writer::create(schema, out)?;
    let mut line = String::new();
    // the header
    reader.read_line(&mut line).map_err(|e| io(csv, e))?;
    let mut number = 1;
    loop {
        let mut group = Table::new(schema.clone());
        while group.rows() < ROW_GROUP_ROWS {
            line.clear();
            if reader.read_line(&mut line).map_err(|e| io(csv, e))? == 0 {
                break;
            }
            number += 1;
            // what `BufRead::lines` strips: the "\n" or "\r\n" ending the line
            let text = match line.strip_suffix('\n') {
                Some(t) => t.strip_suffix('\r').unwrap_or(t),
                None => &line,
            };
            group.append_csv(text, csv, number)?;
        }
        if group.rows() == 0 {
            break;
        }
        writer.row_group(&group, 0, group.rows())?;
    }
    writer.close()
}

/// Reads a table's Parquet file written by [`write_parquet`] (or by `rotorbear sweep`): its
/// schema from the file (INT64 an integer, DOUBLE a float, BYTE_ARRAY text; nulls as NaN).
pub fn read_parquet(path: &Path) -> Result<Table> {
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::FileReader;
    let (reader, header) = open_parquet(path)?;
    let bad = |name: &str, what: &str| {
        invalid_data(
            path,
            format!("column `{name}` {what}, not a rotorbear table's int, float or text"),
        )
    };
    let descr = reader.metadata().file_metadata().schema_descr_ptr();
    let mut columns = Vec::with_capacity(header.len());
    for (c, name) in header.iter().enumerate() {
        let column = descr.column(c);
        if column.max_rep_level() != 0 {
            return Err(bad(name, "is repeated"));
        }
        use parquet::basic::Type as Physical;
        columns.push((
            name.clone(),
            match column.physical_type() {
                Physical::INT64 => ColumnType::Int,
                Physical::DOUBLE => ColumnType::Float,
                Physical::BYTE_ARRAY => ColumnType::Text,
                _ => return Err(bad(name, "holds another physical type")),
            },
        ));
    }
    let schema = TableSchema {
        name: descr.root_schema().name().to_string(),
        columns,
    };
    let mut table = Table::new(schema);
    // column by column (the typed column readers: a fraction of the record API's cost)
    for g in 0..reader.num_row_groups() {
        let group = reader.get_row_group(g).map_err(|e| pq(path, e))?;
        let n = group.metadata().num_rows() as usize;
        for (c, name) in header.iter().enumerate() {
            let max_def = group.metadata().column(c).column_descr().max_def_level();
            let mut defs: Vec<i16> = Vec::with_capacity(n);
            macro_rules! read {
                ($r:expr, $values:expr) => {{
                    let mut r = $r;
                    let mut total = 0;
                    while total < n {
                        let (records, _, _) = r
                            .read_records(n - total, Some(&mut defs), None, &mut $values)
                            .map_err(|e| pq(path, e))?;
                        if records == 0 {
                            return Err(bad(name, "ends before its row group"));
                        }
                        total += records;
                    }
                }};
            }
            match (
                group.get_column_reader(c).map_err(|e| pq(path, e))?,
                &mut table.columns[c],
            ) {
                (ColumnReader::Int64ColumnReader(r), Column::Int(out)) => {
                    let mut values = Vec::with_capacity(n);
                    read!(r, values);
                    if values.len() != n {
                        return Err(bad(name, "has nulls"));
                    }
                    out.extend(values);
                }
                (ColumnReader::DoubleColumnReader(r), Column::Float(out)) => {
                    let mut values = Vec::with_capacity(n);
                    read!(r, values);
                    // non-null values in order, spread over the rows by their definition levels
                    let mut values = values.into_iter();
                    for k in 0..n {
                        out.push(if max_def == 0 || defs.get(k) == Some(&max_def) {
                            values
                                .next()
                                .ok_or_else(|| bad(name, "has fewer values than rows"))?
                        } else {
                            f64::NAN
                        });
                    }
                }
                (ColumnReader::ByteArrayColumnReader(r), Column::Text(out)) => {
                    let mut values: Vec<parquet::data_type::ByteArray> = Vec::with_capacity(n);
                    read!(r, values);
                    if values.len() != n {
                        return Err(bad(name, "has nulls"));
                    }
                    for v in values {
                        out.push(
                            String::from_utf8(v.data().to_vec())
                                .map_err(|_| bad(name, "holds text that is not UTF-8"))?,
                        );
                    }
                }
                _ => return Err(bad(name, "holds another physical type")),
            }
        }
    }
    Ok(table)
}

/// [`read_parquet`], row by row: the header and each row's cells (a null float a
/// [`Cell::Null`]; [`Cell::text`] gives a cell as the CSV holds it, [`Cell::number`] its
/// value, bit for bit).
pub fn read_parquet_rows(path: &Path) -> Result<(Vec<String>, Vec<Vec<Cell>>)> {
    let table = read_parquet(path)?;
    let rows = (0..table.rows())
        .map(|r| table.columns.iter().map(|c| c.cell(r)).collect())
        .collect();
    Ok((table.header(), rows))
}

/// A Parquet file opened for reading, and its column names in order.
pub(crate) fn open_parquet(
    path: &Path,
) -> Result<(SerializedFileReader<std::fs::File>, Vec<String>)> {
    use parquet::file::reader::FileReader;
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
