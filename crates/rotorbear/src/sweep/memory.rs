//! A sweep held in memory: the same tasks and rows as [`super::run`], without a directory.
//!
//! For callers that want the tables as values (the Python package's `rotorbear.sweep`). Tasks
//! run in parallel in the current rayon pool and are collected in task order, so the columns
//! are identical whatever the thread count, and equal to the Parquet tables of
//! `rotorbear sweep` (they are parsed from the very CSV text the file writer appends).

use super::tables::{split_csv, unquote, ColumnType, TableSchema};
use super::{PointResult, SweepSpec};
use crate::{Error, Result};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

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

/// One table: its schema and its columns, in schema order.
#[derive(Debug, Clone)]
pub struct Table {
    /// Name and column names.
    pub schema: TableSchema,
    /// The columns.
    pub columns: Vec<Column>,
}

impl Table {
    fn new(schema: TableSchema) -> Self {
        let columns = schema
            .columns
            .iter()
            .map(|(_, t)| match t {
                ColumnType::Int => Column::Int(Vec::new()),
                ColumnType::Float => Column::Float(Vec::new()),
                ColumnType::Text => Column::Text(Vec::new()),
            })
            .collect();
        Table { schema, columns }
    }

    /// Appends the rows of `text` (CSV lines without header), as the Parquet converter reads
    /// them.
    fn append(&mut self, text: &str) -> Result<()> {
        for line in text.lines() {
            let cells = split_csv(line);
            if cells.len() != self.columns.len() {
                return Err(Error::RowLength {
                    table: format!("table {}", self.schema.name),
                    cells: cells.len(),
                    expected_from: "schema",
                    expected: self.columns.len(),
                });
            }
            for (column, cell) in self.columns.iter_mut().zip(cells) {
                match column {
                    Column::Int(v) => v.push(cell.parse().unwrap_or(0)),
                    Column::Float(v) => v.push(cell.parse().unwrap_or(f64::NAN)),
                    Column::Text(v) => v.push(unquote(cell)),
                }
            }
        }
        Ok(())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        match self.columns.first() {
            Some(Column::Int(v)) => v.len(),
            Some(Column::Float(v)) => v.len(),
            Some(Column::Text(v)) => v.len(),
            None => 0,
        }
    }
}

/// Runs every task of `spec` and returns its tables (points, peaks, poincare, spectra,
/// timing). `progress(done, total)` is called from the workers after each task. A stop
/// requested through [`crate::interrupt`] ends the sweep with [`Error::Interrupted`].
pub fn run_in_memory(spec: &SweepSpec, progress: &(dyn Fn(u64, u64) + Sync)) -> Result<Vec<Table>> {
    let tasks = spec.tasks();
    let done = AtomicU64::new(0);
    progress(0, tasks);
    let block = super::lane_blocks::block_size(spec, tasks, rayon::current_num_threads());
    let rows: Vec<Option<Vec<PointResult>>> = (0..tasks.div_ceil(block))
        .into_par_iter()
        .flat_map_iter(|b| {
            let (first, end) = (b * block, ((b + 1) * block).min(tasks));
            let rows: Vec<Option<Vec<PointResult>>> = if crate::interrupt::is_requested() {
                (first..end).map(|_| None).collect()
            } else {
                spec.run_block(first, end).into_iter().map(Some).collect()
            };
            let n = rows.len() as u64;
            progress(done.fetch_add(n, Ordering::Relaxed) + n, tasks);
            rows
        })
        .collect();
    // A point interrupted mid-run is recorded as failed; the request itself decides.
    if crate::interrupt::is_requested() {
        return Err(Error::Interrupted);
    }
    let mut tables: Vec<Table> = spec.schemas().into_iter().map(Table::new).collect();
    for task_rows in rows {
        let task_rows = task_rows.ok_or(Error::Interrupted)?;
        for (table, text) in tables.iter_mut().zip(PointResult::rows_text(&task_rows)) {
            table.append(&text)?;
        }
    }
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::sweep::{Axis, Follow, Grid, PointOptions};

    fn spec(follow: Follow) -> SweepSpec {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("simulation.duration", "0.05").unwrap();
        SweepSpec {
            grid: Grid::new(
                vec![Axis::parse("rotor.mass=1.0,1.5,2.0", &case).unwrap()],
                false,
            )
            .unwrap(),
            case,
            follow,
            point: PointOptions::default(),
        }
    }

    fn run_on(threads: usize, spec: &SweepSpec) -> Vec<Table> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_in_memory(spec, &|_, _| {}))
            .unwrap()
    }

    #[test]
    fn tables_are_in_point_order_and_independent_of_the_thread_count() {
        for follow in [Follow::None, Follow::Both] {
            let s = spec(follow);
            let (one, two) = (run_on(1, &s), run_on(2, &s));
            let names: Vec<&str> = one.iter().map(|t| t.schema.name).collect();
            assert_eq!(names, ["points", "peaks", "poincare", "spectra", "timing"]);
            // bit patterns, so that NaN cells (empty in the CSV) compare equal
            let bits = |t: &Table| -> Vec<Vec<String>> {
                t.columns
                    .iter()
                    .map(|c| match c {
                        Column::Int(v) => v.iter().map(|x| x.to_string()).collect(),
                        Column::Float(v) => v.iter().map(|x| x.to_bits().to_string()).collect(),
                        Column::Text(v) => v.clone(),
                    })
                    .collect()
            };
            for (a, b) in one.iter().zip(&two) {
                if a.schema.name != "timing" {
                    assert_eq!(bits(a), bits(b), "{}", a.schema.name);
                }
            }
            let points = &one[0];
            let rows = if follow == Follow::Both { 6 } else { 3 };
            assert_eq!(points.rows(), rows);
            let column = |name: &str| {
                let i = points.schema.columns.iter().position(|c| c.0 == name);
                &points.columns[i.expect("column exists")]
            };
            let Column::Float(mass) = column("rotor.mass") else {
                panic!("rotor.mass is a float column")
            };
            let expected: &[f64] = if follow == Follow::Both {
                &[1.0, 1.5, 2.0, 1.0, 1.5, 2.0]
            } else {
                &[1.0, 1.5, 2.0]
            };
            assert_eq!(mass, expected);
            let Column::Text(status) = column("status") else {
                panic!("status is a text column")
            };
            assert!(status.iter().all(|s| s == "ok"), "{status:?}");
        }
    }
}
