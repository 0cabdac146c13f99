//! Time-series files of a run: `timeseries.csv` or `timeseries.parquet`, the same columns
//! `t,x,vx,y,vy,elastoplastic_balls` (s, m, m/s, m, m/s, count) and the same values.
//!
//! [`TimeseriesCsv`] writes the CSV (shortest round-trip text, so it holds the doubles
//! exactly); [`TimeseriesParquet`] writes the same samples as Parquet with the
//! pure-Rust snappy codec: the five doubles `BYTE_STREAM_SPLIT`-encoded (their bytes grouped by
//! significance, which snappy compresses far better than interleaved doubles), the ball count
//! dictionary/RLE-encoded, in row groups of [`ROW_GROUP_ROWS`] rows. [`read`] loads either file
//! into [`Columns`].
//!
//! A run with a speed ramp (`speed.profile = "ramp"`) adds a seventh column,
//! [`SPEED_COLUMN`] = `shaft_speed_rpm`: the instantaneous shaft speed ω(t) in rpm (a double).
//! Constant-speed runs keep the six columns.

use crate::simulate::{Observer, Sample};
use crate::{Error, Result};
use std::io::Write;
use std::path::Path;
use std::sync::Arc;

/// Rows per Parquet row group (and the most the writer holds in memory).
pub const ROW_GROUP_ROWS: usize = 65_536;

/// The column names, in file order.
pub const COLUMNS: [&str; 6] = ["t", "x", "vx", "y", "vy", "elastoplastic_balls"];

/// The column a ramp run appends after [`COLUMNS`]: instantaneous shaft speed (rpm). Defined
/// beside the run's [`crate::simulate::Summary`], which names it.
pub use crate::simulate::SPEED_COLUMN;

/// Shaft speed (rpm) of a ramp at `t` (s).
pub fn speed_rpm(ramp: &crate::case::SpeedRamp, t: f64) -> f64 {
    ramp.speed_at(t) * 30.0 / std::f64::consts::PI
}

/// The file format of a run's time series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// `timeseries.csv`: text, one row per kept sample.
    #[default]
    Csv,
    /// `timeseries.parquet`: snappy-compressed Parquet, ≈ 28 % of the CSV's bytes.
    Parquet,
}

impl Format {
    /// The file name a run directory holds (`timeseries.csv` or `timeseries.parquet`).
    pub fn file_name(self) -> &'static str {
        match self {
            Format::Csv => "timeseries.csv",
            Format::Parquet => "timeseries.parquet",
        }
    }
}

/// The time series of a run, column by column.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    /// Time (s).
    pub t: Vec<f64>,
    /// x (m).
    pub x: Vec<f64>,
    /// ẋ (m/s).
    pub vx: Vec<f64>,
    /// y (m).
    pub y: Vec<f64>,
    /// ẏ (m/s).
    pub vy: Vec<f64>,
    /// Balls past the elastic regime at the sample.
    pub elastoplastic_balls: Vec<u32>,
    /// Instantaneous shaft speed (rpm), ramp runs only (empty for a constant speed).
    pub shaft_speed_rpm: Vec<f64>,
}

impl Columns {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    fn clear(&mut self) {
        for c in [
            &mut self.t,
            &mut self.x,
            &mut self.vx,
            &mut self.y,
            &mut self.vy,
            &mut self.shaft_speed_rpm,
        ] {
            c.clear();
        }
        self.elastoplastic_balls.clear();
    }

    /// Columns with room for `rows` samples (and the speed column when `speed`).
    pub fn with_capacity(rows: usize, speed: bool) -> Self {
        let v = || Vec::with_capacity(rows);
        Columns {
            t: v(),
            x: v(),
            vx: v(),
            y: v(),
            vy: v(),
            elastoplastic_balls: Vec::with_capacity(rows),
            shaft_speed_rpm: if speed { v() } else { Vec::new() },
        }
    }

    /// Appends sample `s` as one row (with its shaft speed on `ramp`, when there is one).
    fn push(&mut self, s: &Sample<'_>, ramp: Option<&crate::case::SpeedRamp>) {
        let [x, vx, y, vy] = s.state;
        self.t.push(s.time);
        self.x.push(x);
        self.vx.push(vx);
        self.y.push(y);
        self.vy.push(vy);
        self.elastoplastic_balls.push(s.elastoplastic_balls());
        if let Some(ramp) = ramp {
            self.shaft_speed_rpm.push(speed_rpm(ramp, s.time));
        }
    }
}

/// Keeps every `stride`-th sample in memory as [`Columns`]: the time series the files hold,
/// without a file (the Python package's `Run` arrays).
#[derive(Debug, Clone)]
pub struct TimeseriesMemory {
    stride: u64,
    ramp: Option<crate::case::SpeedRamp>,
    /// The samples kept so far.
    pub columns: Columns,
}

impl TimeseriesMemory {
    /// Keeps every `stride`-th sample (≥ 1), with [`SPEED_COLUMN`] on `ramp` when there is
    /// one, with room for `capacity` rows.
    pub fn new(stride: u64, ramp: Option<crate::case::SpeedRamp>, capacity: usize) -> Self {
        TimeseriesMemory {
            stride: stride.max(1),
            columns: Columns::with_capacity(capacity, ramp.is_some()),
            ramp,
        }
    }

    /// Whether the series has the speed column (a ramp run).
    pub fn has_speed(&self) -> bool {
        self.ramp.is_some()
    }
}

impl Observer for TimeseriesMemory {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        if s.index.is_multiple_of(self.stride) {
            self.columns.push(s, self.ramp.as_ref());
        }
        Ok(())
    }

    fn reads_balls(&self) -> bool {
        false
    }
}

/// Writes the time series as CSV (`t,x,vx,y,vy,elastoplastic_balls`), every `stride`-th sample.
pub struct TimeseriesCsv<W: std::io::Write> {
    writer: W,
    stride: u64,
    path: String,
    ramp: Option<crate::case::SpeedRamp>,
}

impl<W: std::io::Write> TimeseriesCsv<W> {
    /// A writer keeping every `stride`-th sample (≥ 1); `path` names the file in errors.
    pub fn new(writer: W, stride: u64, path: &str) -> Result<Self> {
        Self::with_speed(writer, stride, path, None)
    }

    /// [`Self::new`], with a last column `shaft_speed_rpm` (ω(t) in rpm) for a speed ramp.
    pub fn with_speed(
        mut writer: W,
        stride: u64,
        path: &str,
        ramp: Option<crate::case::SpeedRamp>,
    ) -> Result<Self> {
        let extra = if ramp.is_some() {
            ",shaft_speed_rpm"
        } else {
            ""
        };
        writeln!(writer, "t,x,vx,y,vy,elastoplastic_balls{extra}").map_err(|source| Error::Io {
            path: path.to_string(),
            source,
        })?;
        Ok(TimeseriesCsv {
            writer,
            stride: stride.max(1),
            path: path.to_string(),
            ramp,
        })
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> Result<W> {
        self.writer.flush().map_err(|source| Error::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok(self.writer)
    }
}

impl<W: std::io::Write> Observer for TimeseriesCsv<W> {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        if !s.index.is_multiple_of(self.stride) {
            return Ok(());
        }
        let [x, vx, y, vy] = s.state;
        let io = |source| Error::Io {
            path: self.path.clone(),
            source,
        };
        match &self.ramp {
            None => writeln!(
                self.writer,
                "{},{x:e},{vx:e},{y:e},{vy:e},{}",
                s.time,
                s.elastoplastic_balls()
            )
            .map_err(io),
            Some(ramp) => writeln!(
                self.writer,
                "{},{x:e},{vx:e},{y:e},{vy:e},{},{:e}",
                s.time,
                s.elastoplastic_balls(),
                speed_rpm(ramp, s.time)
            )
            .map_err(io),
        }
    }
}

fn pq(path: &str, e: parquet::errors::ParquetError) -> Error {
    crate::tables::pq(Path::new(path), e)
}

fn schema(speed: bool) -> Arc<parquet::schema::types::Type> {
    use parquet::basic::{Repetition, Type as Physical};
    use parquet::schema::types::Type;
    let fields = COLUMNS
        .iter()
        .chain(speed.then_some(&SPEED_COLUMN))
        .map(|name| {
            let physical = if *name == "elastoplastic_balls" {
                Physical::INT32
            } else {
                Physical::DOUBLE
            };
            Arc::new(
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .expect("valid column"),
            )
        })
        .collect();
    Arc::new(
        Type::group_type_builder("timeseries")
            .with_fields(fields)
            .build()
            .expect("valid schema"),
    )
}

/// Writes every `stride`-th sample as Parquet, [`ROW_GROUP_ROWS`] rows at a time.
pub struct TimeseriesParquet<W: Write + Send> {
    writer: parquet::file::writer::SerializedFileWriter<W>,
    stride: u64,
    path: String,
    rows: Columns,
    row_group_rows: usize,
    ramp: Option<crate::case::SpeedRamp>,
}

impl<W: Write + Send> TimeseriesParquet<W> {
    /// A writer keeping every `stride`-th sample (≥ 1); `path` names the file in errors.
    pub fn new(writer: W, stride: u64, path: &str) -> Result<Self> {
        Self::with_speed(writer, stride, path, None)
    }

    /// [`Self::new`], with the [`SPEED_COLUMN`] of `ramp` when there is one.
    pub fn with_speed(
        writer: W,
        stride: u64,
        path: &str,
        ramp: Option<crate::case::SpeedRamp>,
    ) -> Result<Self> {
        use parquet::basic::{Compression, Encoding};
        use parquet::file::properties::WriterProperties;
        use parquet::schema::types::ColumnPath;
        let mut props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_created_by(format!("rotorbear {}", env!("CARGO_PKG_VERSION")));
        for name in COLUMNS[..5]
            .iter()
            .chain(ramp.is_some().then_some(&SPEED_COLUMN))
        {
            let c = ColumnPath::from(*name);
            props = props
                .set_column_dictionary_enabled(c.clone(), false)
                .set_column_encoding(c, Encoding::BYTE_STREAM_SPLIT);
        }
        let writer = parquet::file::writer::SerializedFileWriter::new(
            writer,
            schema(ramp.is_some()),
            props.build().into(),
        )
        .map_err(|e| pq(path, e))?;
        Ok(TimeseriesParquet {
            writer,
            stride: stride.max(1),
            path: path.to_string(),
            rows: Columns::default(),
            row_group_rows: ROW_GROUP_ROWS,
            ramp,
        })
    }

    fn flush_rows(&mut self) -> Result<()> {
        use parquet::data_type::{DoubleType, Int32Type};
        if self.rows.is_empty() {
            return Ok(());
        }
        let path = self.path.clone();
        let mut rg = self.writer.next_row_group().map_err(|e| pq(&path, e))?;
        let r = &self.rows;
        let doubles = [&r.t, &r.x, &r.vx, &r.y, &r.vy];
        let balls: Vec<i32> = r.elastoplastic_balls.iter().map(|b| *b as i32).collect();
        let mut index = 0;
        while let Some(mut col) = rg.next_column().map_err(|e| pq(&path, e))? {
            if index < doubles.len() {
                col.typed::<DoubleType>()
                    .write_batch(doubles[index], None, None)
                    .map_err(|e| pq(&path, e))?;
            } else if index == COLUMNS.len() {
                col.typed::<DoubleType>()
                    .write_batch(&r.shaft_speed_rpm, None, None)
                    .map_err(|e| pq(&path, e))?;
            } else {
                col.typed::<Int32Type>()
                    .write_batch(&balls, None, None)
                    .map_err(|e| pq(&path, e))?;
            }
            col.close().map_err(|e| pq(&path, e))?;
            index += 1;
        }
        rg.close().map_err(|e| pq(&path, e))?;
        self.rows.clear();
        Ok(())
    }

    /// Writes the last row group and the footer; returns the underlying writer.
    pub fn finish(mut self) -> Result<W> {
        self.flush_rows()?;
        let path = self.path.clone();
        let mut w = self.writer.into_inner().map_err(|e| pq(&path, e))?;
        w.flush().map_err(|source| Error::Io { path, source })?;
        Ok(w)
    }
}

impl<W: Write + Send> Observer for TimeseriesParquet<W> {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        if !s.index.is_multiple_of(self.stride) {
            return Ok(());
        }
        self.rows.push(s, self.ramp.as_ref());
        if self.rows.len() >= self.row_group_rows {
            self.flush_rows()?;
        }
        Ok(())
    }
}

fn bad(path: &str, what: String) -> Error {
    crate::tables::invalid_data(Path::new(path), what)
}

/// Reads a `timeseries.parquet` written by [`TimeseriesParquet`] (any row-group split).
pub fn read_parquet(path: &Path) -> Result<Columns> {
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::FileReader;
    let name = path.display().to_string();
    let (reader, fields) = crate::tables::open_parquet(path)?;
    let meta = reader.metadata();
    let speed = fields.len() == COLUMNS.len() + 1 && fields[COLUMNS.len()] == SPEED_COLUMN;
    if fields[..fields.len().min(COLUMNS.len())] != COLUMNS || (fields.len() > 6 && !speed) {
        return Err(bad(
            &name,
            format!(
                "columns {fields:?}, expected {COLUMNS:?} (and `{SPEED_COLUMN}` for a ramp run; not a rotorbear timeseries.parquet)"
            ),
        ));
    }
    let all: Vec<&str> = COLUMNS
        .iter()
        .copied()
        .chain(speed.then_some(SPEED_COLUMN))
        .collect();
    let mut out = Columns::default();
    for g in 0..meta.num_row_groups() {
        let rows = meta.row_group(g).num_rows() as usize;
        let rg = reader.get_row_group(g).map_err(|e| pq(&name, e))?;
        for (c, field) in all.iter().enumerate() {
            let got = match rg.get_column_reader(c).map_err(|e| pq(&name, e))? {
                ColumnReader::DoubleColumnReader(mut r) if c != 5 => {
                    let dst = match c {
                        0 => &mut out.t,
                        1 => &mut out.x,
                        2 => &mut out.vx,
                        3 => &mut out.y,
                        4 => &mut out.vy,
                        _ => &mut out.shaft_speed_rpm,
                    };
                    let before = dst.len();
                    let mut buf = Vec::with_capacity(rows);
                    let (records, _, _) = r
                        .read_records(rows, None, None, &mut buf)
                        .map_err(|e| pq(&name, e))?;
                    dst.extend_from_slice(&buf);
                    (records, dst.len() - before)
                }
                ColumnReader::Int32ColumnReader(mut r) if c == 5 => {
                    let mut buf = Vec::with_capacity(rows);
                    let (records, _, _) = r
                        .read_records(rows, None, None, &mut buf)
                        .map_err(|e| pq(&name, e))?;
                    let before = out.elastoplastic_balls.len();
                    for b in buf {
                        let b = u32::try_from(b).map_err(|_| {
                            bad(&name, format!("elastoplastic_balls = {b} is negative"))
                        })?;
                        out.elastoplastic_balls.push(b);
                    }
                    (records, out.elastoplastic_balls.len() - before)
                }
                _ => {
                    return Err(bad(
                        &name,
                        format!("column `{field}` has an unexpected type"),
                    ));
                }
            };
            if got != (rows, rows) {
                return Err(bad(
                    &name,
                    format!(
                        "row group {g}, column `{field}`: {} values for {rows} rows",
                        got.1
                    ),
                ));
            }
        }
    }
    Ok(out)
}

/// Reads a `timeseries.csv` written by [`TimeseriesCsv`].
pub fn read_csv(path: &Path) -> Result<Columns> {
    use std::io::BufRead;
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: name.clone(),
        source,
    })?;
    let mut out = Columns::default();
    let mut width = 6;
    for (n, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|source| Error::Io {
            path: name.clone(),
            source,
        })?;
        if n == 0 {
            if line == format!("{},{SPEED_COLUMN}", COLUMNS.join(",")) {
                width = 7;
            } else if line != COLUMNS.join(",") {
                return Err(bad(
                    &name,
                    format!(
                        "header {line:?}, expected {:?} (and `,{SPEED_COLUMN}` for a ramp run)",
                        COLUMNS.join(",")
                    ),
                ));
            }
            continue;
        }
        let row = || {
            bad(
                &name,
                format!("line {}: not `{}`", n + 1, COLUMNS.join(",")),
            )
        };
        let v: Vec<&str> = line.split(',').collect();
        if v.len() != width {
            return Err(row());
        }
        let num = |s: &str| s.parse::<f64>().map_err(|_| row());
        out.t.push(num(v[0])?);
        out.x.push(num(v[1])?);
        out.vx.push(num(v[2])?);
        out.y.push(num(v[3])?);
        out.vy.push(num(v[4])?);
        out.elastoplastic_balls
            .push(v[5].parse().map_err(|_| row())?);
        if width == 7 {
            out.shaft_speed_rpm.push(num(v[6])?);
        }
    }
    Ok(out)
}

/// The time series of the run directory `dir`: `timeseries.parquet` if present, else
/// `timeseries.csv`; `None` when the directory holds neither.
pub fn find(dir: &Path) -> Option<(Format, std::path::PathBuf)> {
    [Format::Parquet, Format::Csv]
        .into_iter()
        .map(|f| (f, dir.join(f.file_name())))
        .find(|(_, p)| p.is_file())
}

/// Reads `path` as CSV or Parquet by its format.
pub fn read(format: Format, path: &Path) -> Result<Columns> {
    match format {
        Format::Csv => read_csv(path),
        Format::Parquet => read_parquet(path),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::{self, Observers, Recorder};

    #[test]
    fn parquet_holds_exactly_the_csv_samples_across_row_groups() {
        let mut case = crate::simulate::short_paper_case("0.05");
        case.set("rotor.mass", "1.6").unwrap();
        let dir = std::env::temp_dir().join(format!("rotorbear-ts-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for stride in [1, 3] {
            let (csv, pq) = (dir.join("timeseries.csv"), dir.join("timeseries.parquet"));
            let mut c = TimeseriesCsv::new(
                std::io::BufWriter::new(std::fs::File::create(&csv).unwrap()),
                stride,
                "t.csv",
            )
            .unwrap();
            let mut p = TimeseriesParquet::new(
                std::io::BufWriter::new(std::fs::File::create(&pq).unwrap()),
                stride,
                "t.parquet",
            )
            .unwrap();
            p.row_group_rows = 100; // several row groups and a short last one
            let mut rec = Recorder::new(0.0, stride);
            simulate::run(&case, &mut Observers(vec![&mut c, &mut p, &mut rec])).unwrap();
            c.finish().unwrap();
            p.finish().unwrap();
            let (from_csv, from_pq) = (read_csv(&csv).unwrap(), read_parquet(&pq).unwrap());
            assert_eq!(from_pq.len(), rec.samples.len());
            assert!(from_pq.len() > 300, "{} rows", from_pq.len());
            // the samples themselves, bit for bit
            for (i, s) in rec.samples.iter().enumerate() {
                assert_eq!(from_pq.t[i].to_bits(), s.t.to_bits());
                let row = [from_pq.x[i], from_pq.vx[i], from_pq.y[i], from_pq.vy[i]];
                assert!(row
                    .iter()
                    .zip(&s.state)
                    .all(|(a, b)| a.to_bits() == b.to_bits()));
                assert_eq!(from_pq.elastoplastic_balls[i], s.elastoplastic_balls);
            }
            assert_eq!(from_csv, from_pq, "stride {stride}");
            assert!(
                from_pq.elastoplastic_balls.iter().any(|b| *b > 0),
                "the case should reach elastoplastic contact"
            );
            assert_eq!(find(&dir).map(|f| f.0), Some(Format::Parquet));
        }
        // not a time series: the error names the file and the columns found
        let other = dir.join("other.parquet");
        std::fs::write(&other, b"PAR1 not really").unwrap();
        let e = read_parquet(&other).unwrap_err().to_string();
        assert!(e.contains("other.parquet"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
