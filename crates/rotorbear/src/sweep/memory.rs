//! A sweep held in memory: the same tasks and rows as [`super::run`], without a directory.
//!
//! For callers that want the tables as values (the Python package's `rotorbear.sweep`). Tasks
//! run in parallel in the current rayon pool and are collected in task order, so the columns
//! are identical whatever the thread count, and equal to the Parquet tables of
//! `rotorbear sweep` (the same typed rows [`PointResult::tables`] gives the file writer).

use super::{PointResult, SweepSpec};
use crate::tables::Table;
use crate::{Error, Result};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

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
    let schemas = spec.schemas();
    let mut tables: Vec<Table> = schemas.iter().cloned().map(Table::new).collect();
    for task_rows in rows {
        let task_rows = task_rows.ok_or(Error::Interrupted)?;
        for (table, rows) in tables
            .iter_mut()
            .zip(PointResult::tables(&task_rows, &schemas))
        {
            table.extend(rows);
        }
    }
    Ok(tables)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Follow;
    use crate::tables::Column;

    fn spec(follow: Follow) -> SweepSpec {
        let case = crate::simulate::short_paper_case("0.05");
        SweepSpec {
            follow,
            ..SweepSpec::one_axis(case, "rotor.mass=1.0,1.5,2.0").unwrap()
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
            let names: Vec<&str> = one.iter().map(|t| t.schema.name.as_str()).collect();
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
            let mass = points
                .floats("rotor.mass")
                .expect("a float column rotor.mass");
            let expected: &[f64] = if follow == Follow::Both {
                &[1.0, 1.5, 2.0, 1.0, 1.5, 2.0]
            } else {
                &[1.0, 1.5, 2.0]
            };
            assert_eq!(mass, expected);
            let status = points.texts("status").expect("a text column status");
            assert!(status.iter().all(|s| s == "ok"), "{status:?}");
        }
    }
}
