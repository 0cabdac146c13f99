//! Parameter sweeps: parallel, deterministic, resumable and shardable.
//!
//! A sweep is a list of *tasks*: one grid point each, or, with continuation
//! ([`Follow`]), one line of the grid along its innermost axis, run point after point from the
//! previous point's final state. Workers take tasks from a shared counter (so they finish
//! roughly in order) and a single writer appends each task's rows to the tables **in task
//! order**, holding back only tasks that finished early. That makes the tables byte-identical
//! whatever the thread count, and lets shards be concatenated.
//!
//! Crash safety: tables are written as `.NAME.csv.partial`; after each task the writer flushes
//! them and appends the table lengths and a checksum of the bytes the task added to each to
//! `.progress`. `resume` checks every recorded task against the tables, truncates them to the
//! last task that verifies and continues with the next one, so a run killed at any moment, or
//! stopped by a full disk, loses only the tasks in flight, and a row cut short or changed is
//! re-run rather than kept. When every task is done the CSVs are converted to Parquet and
//! renamed into place. A `.lock` file (pid, host) keeps a second run out of the directory.

pub mod durable;
pub mod grid;
mod lane_blocks;
pub mod map;
pub mod map_curves;
pub mod map_run;
#[cfg(test)]
mod map_tests;
pub mod memory;
pub mod point;
mod read;
/// The table model, where the CLI's readers still import it from (`rotorbear::sweep::tables`).
pub use crate::tables;

pub use grid::{Axis, Grid};
#[cfg(feature = "bench-internals")]
pub use lane_blocks::set_lanes_enabled;
pub use point::{evaluate_point, PointOptions, PointResult};
pub use read::{read_manifest, read_points, read_table};

use crate::case::Case;
use crate::tables::{io, ColumnType, Table, TableSchema};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;

/// Continuation along the innermost axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Follow {
    /// Every point starts from the case's initial state.
    #[default]
    None,
    /// Each point starts from the previous point's final state, in increasing order.
    Up,
    /// The same in decreasing order.
    Down,
    /// Up, then down; points where the two branches differ are marked.
    Both,
}

/// Everything that defines a sweep's results (written to `sweep.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// Base case (swept keys are overridden per point).
    pub case: Case,
    /// The grid.
    pub grid: Grid,
    /// Continuation.
    pub follow: Follow,
    /// Per-point output options.
    pub point: PointOptions,
}

/// Which part of the tasks this run does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || Error::invalid("--shard", s, "expected K/N with 1 ≤ K ≤ N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The contiguous task range `[start, end)` of this shard out of `tasks`.
    pub fn range(&self, tasks: u64) -> (u64, u64) {
        let start = tasks * (self.index - 1) / self.count;
        let end = tasks * self.index / self.count;
        (start, end)
    }
}

/// The manifest `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Version that wrote it.
    pub rotorbear_version: String,
    /// What the sweep computes.
    pub spec: SweepSpec,
    /// Number of tasks of the whole sweep.
    pub tasks: u64,
    /// This run's shard (None: all tasks).
    pub shard: Option<Shard>,
    /// First task of this run.
    pub first_task: u64,
    /// One past the last task of this run.
    pub end_task: u64,
    /// The companion tables were held in memory and written only as Parquet
    /// ([`RunOptions::companions_in_memory`]); such a sweep cannot resume. Absent from
    /// sweep.json when false (a journaled sweep's manifest is as before).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub companions_in_memory: bool,
}

impl SweepSpec {
    /// The sweep of `case` over the one parameter `param` (`KEY=SPEC`, as `--param` takes
    /// it), one point per task (no continuation), with the default per-point options.
    pub fn one_axis(case: Case, param: &str) -> Result<SweepSpec> {
        let grid = Grid::new(vec![Axis::parse(param, &case)?], false)?;
        Ok(SweepSpec {
            case,
            grid,
            follow: Follow::None,
            point: PointOptions::default(),
        })
    }

    /// Number of tasks: grid points, or grid lines when following.
    pub fn tasks(&self) -> u64 {
        match self.follow {
            Follow::None => self.grid.len(),
            _ => self.grid.len() / self.grid.inner_len(),
        }
    }

    /// The table schemas of this sweep.
    pub fn schemas(&self) -> Vec<TableSchema> {
        use ColumnType::*;
        let mut points = TableSchema::new("points", &[("point", Int), ("branch", Text)]);
        for a in &self.grid.axes {
            points.columns.push((a.key.clone(), Float));
        }
        points
            .columns
            .extend(TableSchema::new("", PointResult::COLUMNS).columns);
        let keyed = |name: &str, columns: &[(&str, ColumnType)]| {
            let mut s = TableSchema::new(name, &[("point", Int), ("branch", Text)]);
            s.columns.extend(TableSchema::new("", columns).columns);
            s
        };
        vec![
            points,
            keyed("peaks", &[("axis", Text), ("value", Float)]),
            keyed(
                "poincare",
                &[
                    ("clock", Text),
                    ("t", Float),
                    ("x", Float),
                    ("vx", Float),
                    ("y", Float),
                    ("vy", Float),
                ],
            ),
            keyed(
                "spectra",
                &[
                    ("frequency_hz", Float),
                    ("amplitude_x", Float),
                    ("amplitude_y", Float),
                ],
            ),
            keyed("timing", &[("wall_seconds", Float)]),
        ]
    }

    /// Runs task `task`: its rows, in table order.
    fn run_task(&self, task: u64) -> Vec<PointResult> {
        let g = &self.grid;
        match self.follow {
            Follow::None => vec![self.point(task, "single", None)],
            follow => {
                let n = g.inner_len();
                let first = task * n;
                let line = |indices: Vec<u64>, branch: &str| -> Vec<PointResult> {
                    let mut state = None;
                    let mut out = Vec::with_capacity(indices.len());
                    for i in indices {
                        let r = self.point(i, branch, state);
                        state = r.final_state_if_ok();
                        out.push(r);
                    }
                    out.sort_by_key(|r| r.point);
                    out
                };
                let up: Vec<u64> = (first..first + n).collect();
                let down: Vec<u64> = up.iter().rev().copied().collect();
                match follow {
                    Follow::Up => line(up, "up"),
                    Follow::Down => line(down, "down"),
                    _ => {
                        let mut a = line(up, "up");
                        let mut b = line(down, "down");
                        for (u, d) in a.iter_mut().zip(b.iter_mut()) {
                            let differ = u.differs_from(d);
                            u.branches_differ = Some(differ);
                            d.branches_differ = Some(differ);
                        }
                        a.extend(b);
                        a
                    }
                }
            }
        }
    }

    /// Runs tasks `first..end`: the rows of each, in task order (points without continuation
    /// share SIMD lanes, see [`lane_blocks`]; the rows are those of [`Self::run_task`]).
    fn run_block(&self, first: u64, end: u64) -> Vec<Vec<PointResult>> {
        if self.follow == Follow::None && end - first > 1 {
            lane_blocks::run_point_block(self, first, end)
        } else {
            (first..end).map(|t| self.run_task(t)).collect()
        }
    }

    fn point(&self, index: u64, branch: &str, start: Option<[f64; 4]>) -> PointResult {
        let params = self.grid.point(index);
        let started = std::time::Instant::now();
        let outcome = self
            .grid
            .case_at(&self.case, index)
            .and_then(|case| evaluate_point(&case, start, &self.point));
        let mut r = match outcome {
            Ok(r) => r,
            Err(e) => PointResult::failed(e.to_string()),
        };
        r.point = index;
        r.branch = branch.to_string();
        r.params = params;
        r.wall_seconds = started.elapsed().as_secs_f64();
        r
    }
}

/// Options of one sweep run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Which shard to run.
    pub shard: Option<Shard>,
    /// Continue an interrupted run in the same directory.
    pub resume: bool,
    /// Hold the companion tables ([`COMPANION_TABLES`]: peaks, poincare, spectra) in memory
    /// and write them only as Parquet when the sweep completes, without their CSV journal:
    /// most of a sweep's bytes. The points and timing tables are journaled as always, but a
    /// run killed midway cannot resume (its companions are lost): it is refused.
    pub companions_in_memory: bool,
}

/// The sweep's companion tables: per-point rows beside the points table.
pub const COMPANION_TABLES: &[&str] = &["peaks", "poincare", "spectra"];

/// Where a table's rows go while the sweep runs.
enum Sink {
    /// Appended to its partial CSV file (the journal --resume reads).
    File(std::io::BufWriter<std::fs::File>),
    /// Collected in memory, written as Parquet at the end.
    Memory(Table),
}

/// Table files of a sweep directory.
fn table_paths(dir: &Path, name: &str) -> (PathBuf, PathBuf, PathBuf) {
    (
        dir.join(format!(".{name}.csv.partial")),
        dir.join(format!("{name}.csv")),
        dir.join(format!("{name}.parquet")),
    )
}

/// What one call of [`run`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RunOutcome {
    /// Tasks run now.
    pub ran: u64,
    /// What the run found and repaired on `--resume` (a damaged table, a stale lock), one line
    /// each, for the user to read.
    pub notices: Vec<String>,
}

/// Runs a sweep into `dir`; `progress(done, total)` is called after each task is written.
pub fn run(
    spec: &SweepSpec,
    dir: &Path,
    options: &RunOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<RunOutcome> {
    let tasks = spec.tasks();
    let (first, end) = options.shard.map(|s| s.range(tasks)).unwrap_or((0, tasks));
    if options.shard.is_some_and(|s| s.count > 1)
        && spec.follow != Follow::None
        && spec.grid.axes.len() == 1
    {
        return Err(Error::invalid(
            "--shard",
            format!(
                "{}/{}",
                options.shard.unwrap().index,
                options.shard.unwrap().count
            ),
            "a 1-D sweep with --follow is one continuation line and cannot be sharded",
        ));
    }
    let manifest = Manifest {
        rotorbear_version: env!("CARGO_PKG_VERSION").to_string(),
        spec: spec.clone(),
        tasks,
        shard: options.shard,
        first_task: first,
        end_task: end,
        companions_in_memory: options.companions_in_memory,
    };
    let progress_path = dir.join(".progress");
    let schemas = spec.schemas();
    if options.resume && options.companions_in_memory {
        return Err(Error::invalid(
            "--resume",
            dir.display(),
            "a sweep that holds its companion tables in memory (--parquet-only) cannot resume: run it again into an empty directory",
        ));
    }
    if options.companions_in_memory && options.shard.is_some() {
        return Err(Error::invalid(
            "--shard",
            dir.display(),
            "shards are merged from their CSV tables: run them without --parquet-only",
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let (_lock, stale) = durable::DirLock::acquire(dir)?;
    let mut notices: Vec<String> = stale.into_iter().collect();
    let Some((next, lengths, progress_keep)) =
        resume_or_start(dir, &manifest, &schemas, options.resume, &mut notices)?
    else {
        return Ok(RunOutcome { ran: 0, notices }); // already complete
    };
    let mut files = open_sinks(dir, &schemas, &lengths, options.companions_in_memory)?;
    let mut progress_file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&progress_path)
        .map_err(|e| io(&progress_path, e))?;
    // drop what did not verify (a torn entry, entries past a damaged row)
    progress_file
        .set_len(if lengths.is_empty() { 0 } else { progress_keep })
        .map_err(|e| io(&progress_path, e))?;
    let total = end - first;
    let ran = end.saturating_sub(next);
    progress(next - first, total);

    // Workers take tasks from a counter; the writer keeps task order.
    let counter = AtomicU64::new(next);
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::sync_channel::<(u64, Vec<PointResult>)>(64);
    let threads = rayon::current_num_threads().max(1);
    let block = lane_blocks::block_size(spec, end - next, threads);
    let mut write_result: Result<()> = Ok(());
    // Workers run in rayon's pool; the writer runs on this thread, outside the pool, so a
    // one-thread pool cannot deadlock on it.
    std::thread::scope(|outer| {
        let stop = &stop;
        let counter = &counter;
        outer.spawn(move || {
            rayon::scope(|scope| {
                for _ in 0..threads {
                    let tx = tx.clone();
                    scope.spawn(move |_| loop {
                        if stop.load(Ordering::Relaxed) {
                            break;
                        }
                        let t = counter.fetch_add(block, Ordering::Relaxed);
                        if t >= end {
                            break;
                        }
                        let block_end = (t + block).min(end);
                        let blocks = spec.run_block(t, block_end);
                        if (t..block_end)
                            .zip(blocks)
                            .any(|task| tx.send(task).is_err())
                        {
                            break;
                        }
                    });
                }
                drop(tx);
            });
        });
        let mut pending: BTreeMap<u64, Vec<PointResult>> = BTreeMap::new();
        let mut expected = next;
        for (t, rows) in rx {
            pending.insert(t, rows);
            while let Some(rows) = pending.remove(&expected) {
                if let Err(e) = write_task(
                    &schemas,
                    &mut files,
                    &mut progress_file,
                    &progress_path,
                    expected,
                    &rows,
                ) {
                    write_result = Err(e);
                    stop.store(true, Ordering::Relaxed);
                    return;
                }
                expected += 1;
                progress(expected - first, total);
            }
        }
    });
    write_result?;
    finish_tables(
        dir,
        &schemas,
        files,
        options.companions_in_memory,
        &progress_path,
    )?;
    Ok(RunOutcome { ran, notices })
}

/// Opens the partial tables, each truncated to its verified length in `lengths` (none:
/// empty, with its header), or in memory for a companion table with `companions_in_memory`.
fn open_sinks(
    dir: &Path,
    schemas: &[TableSchema],
    lengths: &[u64],
    companions_in_memory: bool,
) -> Result<Vec<(PathBuf, Sink)>> {
    let mut files = Vec::new();
    for (k, s) in schemas.iter().enumerate() {
        let (partial, _, _) = table_paths(dir, &s.name);
        if companions_in_memory && COMPANION_TABLES.contains(&s.name.as_str()) {
            files.push((partial, Sink::Memory(Table::new(s.clone()))));
            continue;
        }
        let f = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&partial)
            .map_err(|e| io(&partial, e))?;
        let keep = lengths.get(k).copied().unwrap_or(0);
        f.set_len(keep).map_err(|e| io(&partial, e))?;
        let mut w = std::io::BufWriter::new(f);
        use std::io::Seek;
        w.seek(std::io::SeekFrom::End(0))
            .map_err(|e| io(&partial, e))?;
        if keep == 0 {
            w.write_all((s.header() + "\n").as_bytes())
                .and_then(|()| w.flush())
                .map_err(|e| io(&partial, e))?;
        }
        files.push((partial, Sink::File(w)));
    }
    Ok(files)
}

/// The end of a complete sweep: its tables converted to Parquet and renamed into place, its
/// `.progress` removed.
fn finish_tables(
    dir: &Path,
    schemas: &[TableSchema],
    files: Vec<(PathBuf, Sink)>,
    companions_in_memory: bool,
    progress_path: &Path,
) -> Result<()> {
    // Finish: convert every partial CSV to a partial Parquet first, then rename them all, so a
    // kill during the (slow) conversion leaves the partial tables for --resume intact. The
    // tables convert in parallel (one a core; the spectra, the largest, take about as long as
    // the rest together): the first error in table order is the one reported.
    enum Source {
        File(PathBuf),
        Memory(Table),
    }
    let mut sources = Vec::with_capacity(files.len());
    for (partial, sink) in files {
        match sink {
            Sink::File(mut w) => {
                w.flush().map_err(|e| io(&partial, e))?;
                w.get_ref().sync_all().map_err(|e| io(&partial, e))?;
                drop(w);
                sources.push(Source::File(partial));
            }
            Sink::Memory(table) => sources.push(Source::Memory(table)),
        }
    }
    let converted: Vec<Result<()>> = sources
        .par_iter()
        .zip(schemas.par_iter())
        .map(|(source, s)| {
            let tmp = dir.join(format!(".{}.parquet.partial", s.name));
            match source {
                Source::File(partial) => tables::csv_to_parquet(s, partial, &tmp)?,
                Source::Memory(table) => tables::write_parquet(table, &tmp)?,
            }
            durable::checkpoint();
            Ok(())
        })
        .collect();
    drop(sources);
    converted.into_iter().collect::<Result<()>>()?;
    for s in schemas {
        let (partial, csv, parquet) = table_paths(dir, &s.name);
        if !(companions_in_memory && COMPANION_TABLES.contains(&s.name.as_str())) {
            std::fs::rename(&partial, &csv).map_err(|e| io(&csv, e))?;
        }
        durable::checkpoint();
        let tmp = dir.join(format!(".{}.parquet.partial", s.name));
        std::fs::rename(&tmp, &parquet).map_err(|e| io(&parquet, e))?;
        durable::checkpoint();
    }
    std::fs::remove_file(progress_path).map_err(|e| io(progress_path, e))?;
    durable::checkpoint();
    Ok(())
}

/// On `--resume`, checks that `dir` holds the sweep of `manifest` and finds where its verified
/// tables end: (next task, table lengths, `.progress` bytes to keep), `None` when it is
/// already complete; otherwise writes `manifest` into the fresh directory.
fn resume_or_start(
    dir: &Path,
    manifest: &Manifest,
    schemas: &[TableSchema],
    resume: bool,
    notices: &mut Vec<String>,
) -> Result<Option<(u64, Vec<u64>, u64)>> {
    let (first, end) = (manifest.first_task, manifest.end_task);
    let manifest_path = dir.join("sweep.json");
    let progress_path = dir.join(".progress");
    if resume {
        let text = std::fs::read_to_string(&manifest_path).map_err(|e| io(&manifest_path, e))?;
        let old: Manifest = serde_json::from_str(&text).map_err(|e| {
            Error::invalid(
                "--resume",
                dir.display(),
                format!("sweep.json is unreadable: {e}"),
            )
        })?;
        if old.spec != manifest.spec || old.first_task != first || old.end_task != end {
            return Err(Error::invalid(
                "--resume",
                dir.display(),
                "the directory holds a different sweep (case, grid, options or shard differ); resume with the same arguments",
            ));
        }
        if old.companions_in_memory {
            // its companion tables exist only as Parquet, written when it completed
            let complete = !progress_path.exists()
                && schemas.iter().all(|s| {
                    let (_, csv, parquet) = table_paths(dir, &s.name);
                    if COMPANION_TABLES.contains(&s.name.as_str()) {
                        parquet.exists()
                    } else {
                        csv.exists()
                    }
                });
            if complete {
                return Ok(None);
            }
            return Err(Error::invalid(
                "--resume",
                dir.display(),
                "this sweep ran with --parquet-only and was cut short: its companion tables were in memory and are lost; run it again into an empty directory",
            ));
        }
        if schemas.iter().all(|s| table_paths(dir, &s.name).1.exists()) && !progress_path.exists() {
            return Ok(None); // already complete
        }
        for s in schemas {
            let (partial, csv, _) = table_paths(dir, &s.name);
            if !partial.exists() && csv.exists() {
                // killed between the final renames: take the finished table back
                std::fs::rename(&csv, &partial).map_err(|e| io(&partial, e))?;
            }
        }
        let tables: Vec<(PathBuf, String)> = schemas
            .iter()
            .map(|s| (table_paths(dir, &s.name).0, s.header() + "\n"))
            .collect();
        let at = durable::resume_point(&progress_path, &tables, first)?;
        notices.extend(at.damaged);
        Ok(Some((at.next, at.lengths, at.progress_bytes)))
    } else {
        if manifest_path.exists() {
            return Err(Error::invalid(
                "--out",
                dir.display(),
                "already holds a sweep; pass --resume to continue it or choose another directory",
            ));
        }
        let tmp = dir.join(".sweep.json.partial");
        std::fs::write(
            &tmp,
            serde_json::to_string_pretty(&manifest).expect("serialisable") + "\n",
        )
        .map_err(|e| io(&tmp, e))?;
        std::fs::rename(&tmp, &manifest_path).map_err(|e| io(&manifest_path, e))?;
        durable::checkpoint();
        Ok(Some((manifest.first_task, Vec::new(), 0)))
    }
}

fn write_task(
    schemas: &[TableSchema],
    files: &mut [(PathBuf, Sink)],
    progress_file: &mut std::fs::File,
    progress_path: &Path,
    task: u64,
    rows: &[PointResult],
) -> Result<()> {
    let tables = PointResult::tables(rows, schemas);
    let mut entry = durable::ProgressEntry {
        task,
        lengths: Vec::with_capacity(tables.len()),
        checksums: Vec::with_capacity(tables.len()),
    };
    for ((path, sink), table) in files.iter_mut().zip(tables) {
        // a journaled table's length and checksum of its bytes; an in-memory table (which
        // cannot resume) its rows and 0
        let (len, checksum) = match sink {
            Sink::File(w) => {
                let text = table.csv_rows();
                w.write_all(text.as_bytes())
                    .and_then(|()| w.flush())
                    .map_err(|e| io(path, e))?;
                let len = w.get_ref().metadata().map_err(|e| io(path, e))?.len();
                (len, durable::fnv1a64(text.as_bytes()))
            }
            Sink::Memory(m) => {
                m.extend(table);
                (m.rows() as u64, 0)
            }
        };
        entry.lengths.push(len);
        entry.checksums.push(checksum);
        durable::checkpoint();
    }
    progress_file
        .write_all(entry.line().as_bytes())
        .map_err(|e| io(progress_path, e))?;
    durable::checkpoint();
    Ok(())
}

/// Merges shard directories into `out`: tables identical to a single-machine run.
///
/// Refuses shards of different sweeps, incomplete shards, and sets that do not cover every
/// task exactly once.
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<()> {
    if shards.is_empty() {
        return Err(Error::invalid(
            "merge",
            "",
            "give at least one shard directory",
        ));
    }
    let mut manifests = Vec::new();
    for d in shards {
        let p = d.join("sweep.json");
        let text = std::fs::read_to_string(&p).map_err(|e| io(&p, e))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| {
            Error::invalid("merge", p.display(), format!("not a sweep manifest: {e}"))
        })?;
        if d.join(".progress").exists() || !d.join("points.csv").exists() {
            let which = m
                .shard
                .map(|s| format!("shard {}/{}", s.index, s.count))
                .unwrap_or_else(|| "this run".into());
            return Err(Error::invalid(
                "merge",
                d.display(),
                format!("{which} is incomplete: rerun it with the same arguments and --resume, then merge again"),
            ));
        }
        manifests.push((d.clone(), m));
    }
    let first = manifests[0].1.clone();
    for (d, m) in &manifests[1..] {
        if m.spec != first.spec {
            return Err(Error::invalid(
                "merge",
                d.display(),
                format!("this shard belongs to a different sweep than {} (case, grid or options differ)", manifests[0].0.display()),
            ));
        }
    }
    manifests.sort_by_key(|(_, m)| m.first_task);
    // which shards of the given ones' split cover the missing tasks [from, to)
    let missing = |from: u64, to: u64| -> String {
        let mut text = format!("tasks {from}..{to} are missing");
        if let Some(count) = manifests.iter().find_map(|(_, m)| m.shard.map(|s| s.count)) {
            let shards: Vec<String> = (1..=count)
                .filter(|&k| {
                    let (a, b) = Shard { index: k, count }.range(first.tasks);
                    a < to && b > from
                })
                .map(|k| format!("{k}/{count}"))
                .collect();
            text.push_str(&format!(
                ": run shard {} (sweep --shard K/N with the same arguments) and merge again",
                shards.join(", ")
            ));
            let script = out.join("slurm").join("sweep.sbatch");
            if script.exists() {
                let ks: Vec<&str> = shards.iter().filter_map(|s| s.split('/').next()).collect();
                text.push_str(&format!(
                    "; on Slurm: sbatch --array={} {}",
                    ks.join(","),
                    script.display()
                ));
            }
        }
        text
    };
    let mut expected = 0;
    for (d, m) in &manifests {
        if m.first_task != expected {
            return Err(Error::invalid(
                "merge",
                d.display(),
                if m.first_task < expected {
                    format!("tasks from {} are given twice", m.first_task)
                } else {
                    missing(expected, m.first_task)
                },
            ));
        }
        expected = m.end_task;
    }
    if expected != first.tasks {
        return Err(Error::invalid(
            "merge",
            out.display(),
            missing(expected, first.tasks),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let schemas = first.spec.schemas();
    for s in &schemas {
        let (partial, csv, parquet) = table_paths(out, &s.name);
        let mut w =
            std::io::BufWriter::new(std::fs::File::create(&partial).map_err(|e| io(&partial, e))?);
        w.write_all((s.header() + "\n").as_bytes())
            .map_err(|e| io(&partial, e))?;
        for (d, _) in &manifests {
            let src = d.join(format!("{}.csv", s.name));
            let r = std::io::BufReader::new(std::fs::File::open(&src).map_err(|e| io(&src, e))?);
            for line in r.lines().skip(1) {
                let line = line.map_err(|e| io(&src, e))?;
                w.write_all((line + "\n").as_bytes())
                    .map_err(|e| io(&partial, e))?;
            }
        }
        w.flush().map_err(|e| io(&partial, e))?;
        drop(w);
        std::fs::rename(&partial, &csv).map_err(|e| io(&csv, e))?;
        let tmp = out.join(format!(".{}.parquet.partial", s.name));
        tables::csv_to_parquet(s, &csv, &tmp)?;
        std::fs::rename(&tmp, &parquet).map_err(|e| io(&parquet, e))?;
    }
    let merged = Manifest {
        shard: None,
        first_task: 0,
        end_task: first.tasks,
        ..first.clone()
    };
    let p = out.join("sweep.json");
    std::fs::write(
        &p,
        serde_json::to_string_pretty(&merged).expect("serialisable") + "\n",
    )
    .map_err(|e| io(&p, e))?;
    Ok(())
}
