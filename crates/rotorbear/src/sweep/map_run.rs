//! Running a regime map into a directory ([`run_map`]), resumably, one shard or all, and
//! merging shards ([`merge_maps`]).
//!
//! The points are journaled like a sweep's: rows are appended to `.points.csv.partial` in the
//! order they are planned (level by level, grid order within a level), and after each batch
//! one `.progress` entry per point records the table length and a checksum of its row
//! ([`super::durable`]). `--resume` keeps the rows that verify and replans the levels from
//! them: the plan is a function of the verdicts so far, so the resumed map integrates exactly
//! the points a run that was never stopped would have. When the map is complete its table
//! becomes `points.parquet` (or `points.csv`) and `map.json` gains its [`MapSummary`].

use super::durable::{self, DirLock, ProgressEntry};
use super::map::{fill, samples, MapSpec, MapSummary, Refinement, Sample};
use super::{lane_blocks, PointResult, Shard};
use crate::tables::{invalid_data, io, read_parquet, Cell, Table, TableSchema};
use crate::{Error, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The manifest `map.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapManifest {
    /// Version that wrote it.
    pub rotorbear_version: String,
    /// What the map computes.
    pub spec: MapSpec,
    /// Points table as CSV (`points.csv`) rather than Parquet.
    pub csv: bool,
    /// This run's shard (None: the whole map).
    pub shard: Option<Shard>,
    /// The finished map (None while it runs, and for a shard, which holds only its strip).
    pub summary: Option<MapSummary>,
    /// A shard's points, once it is complete (None otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard_points: Option<u64>,
}

/// Options of one map run.
#[derive(Debug, Clone, Default)]
pub struct MapRunOptions {
    /// Which strip to run.
    pub shard: Option<Shard>,
    /// Continue an interrupted run in the same directory.
    pub resume: bool,
    /// Write `points.csv` instead of `points.parquet`.
    pub csv: bool,
}

/// What one call of [`run_map`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MapOutcome {
    /// Points integrated now.
    pub ran: u64,
    /// Points of the map (or shard) in all.
    pub points: u64,
    /// The summary (None for a shard).
    pub summary: Option<MapSummary>,
    /// What `--resume` found and repaired, one line each.
    pub notices: Vec<String>,
}

fn manifest_path(dir: &Path) -> PathBuf {
    dir.join("map.json")
}

/// The manifest of the map directory `dir`.
pub fn read_map_manifest(dir: &Path) -> Result<MapManifest> {
    let p = manifest_path(dir);
    let text = std::fs::read_to_string(&p).map_err(|e| io(&p, e))?;
    serde_json::from_str(&text)
        .map_err(|e| invalid_data(&p, format!("not a rotorbear map manifest: {e}")))
}

fn write_manifest(dir: &Path, m: &MapManifest) -> Result<()> {
    let p = manifest_path(dir);
    let tmp = dir.join(".map.json.partial");
    let text = serde_json::to_string_pretty(m).expect("serialisable") + "\n";
    std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, &p).map_err(|e| io(&p, e))?;
    durable::checkpoint();
    Ok(())
}

/// The `points` table of the map directory `dir` (`points.parquet` or `points.csv`).
pub fn read_map_points(dir: &Path) -> Result<Table> {
    let m = read_map_manifest(dir)?;
    let (csv, parquet) = (dir.join("points.csv"), dir.join("points.parquet"));
    if m.csv || (csv.is_file() && !parquet.is_file()) {
        Table::read_csv(m.spec.schema(), &csv)
    } else {
        read_parquet(&parquet)
    }
}

/// The filled map of the finished map directory `dir`: its manifest and every cell.
pub fn read_map(dir: &Path) -> Result<(MapManifest, super::map::Filled, Table)> {
    let m = read_map_manifest(dir)?;
    let t = read_map_points(dir)?;
    let f = fill(&m.spec, &samples(&t)?)?;
    Ok((m, f, t))
}

/// Runs the map `spec` into `dir`; `progress(done, planned)` is called after each batch
/// (`planned` grows as levels are planned).
pub fn run_map(
    spec: &MapSpec,
    dir: &Path,
    options: &MapRunOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<MapOutcome> {
    let strip = spec.strip(options.shard)?;
    let manifest = MapManifest {
        rotorbear_version: env!("CARGO_PKG_VERSION").to_string(),
        spec: spec.clone(),
        csv: options.csv,
        shard: options.shard,
        summary: None,
        shard_points: None,
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let (_lock, stale) = DirLock::acquire(dir)?;
    let mut notices: Vec<String> = stale.into_iter().collect();
    let schema = spec.schema();
    let partial = dir.join(".points.csv.partial");
    let progress_path = dir.join(".progress");
    let header = schema.header() + "\n";
    let (done, length, keep) = match open_or_resume(dir, &manifest, options, &schema, &mut notices)?
    {
        Ok(start) => start,
        Err(complete) => return Ok(complete),
    };
    let mut journal = Journal::open(&partial, &progress_path, &header, length, keep)?;
    let mut known: BTreeMap<u64, Sample> = samples(&done)?;
    let done_points = done.ints("point").expect("point column").to_vec();
    let mut rows = done;
    let mut cursor = 0usize;
    let mut ran = 0u64;
    let (mut tree, mut level) = Refinement::start(spec, strip);
    let mut planned = 0u64;
    loop {
        planned += level.len() as u64;
        // the journal's rows are a prefix of the plan
        let mut todo = Vec::new();
        for &p in &level {
            if cursor < done_points.len() {
                if done_points[cursor] as u64 != p {
                    return Err(Error::invalid(
                        "--resume",
                        dir.display(),
                        format!("the journal's point {} is not the planned point {p}: the directory was changed; run the map again into an empty directory", done_points[cursor]),
                    ));
                }
                cursor += 1;
            } else {
                todo.push(p);
            }
        }
        progress(planned - todo.len() as u64, planned);
        let batch = (rayon::current_num_threads().max(1) * ensemble_lanes() * 4).max(1);
        for chunk in todo.chunks(batch) {
            if crate::interrupt::is_requested() {
                return Err(Error::Interrupted);
            }
            let results = integrate(spec, chunk);
            let t = journal.append(&schema, &results, tree.level(), &mut known)?;
            rows.extend(t);
            ran += chunk.len() as u64;
            progress(
                planned - todo.len() as u64 + ran.min(todo.len() as u64),
                planned,
            );
        }
        let get = |p: u64| known.get(&p).map(|s| s.verdict);
        match tree.advance(&get, &mut |_, _| {})? {
            Some(next) => level = next,
            None => break,
        }
    }
    journal.finish()?;
    let points = rows.rows() as u64;
    let summary = if options.shard.is_none() {
        Some(MapSummary::of(spec, &fill(spec, &known)?))
    } else {
        None
    };
    write_points(dir, &rows, options.csv)?;
    write_manifest(
        dir,
        &MapManifest {
            summary: summary.clone(),
            shard_points: options.shard.map(|_| points),
            ..manifest
        },
    )?;
    // the log first: a map without one whose manifest has its summary is complete
    for p in [&progress_path, &partial] {
        std::fs::remove_file(p).map_err(|e| io(p, e))?;
        durable::checkpoint();
    }
    Ok(MapOutcome {
        ran,
        points,
        summary,
        notices,
    })
}

fn ensemble_lanes() -> usize {
    crate::ensemble::LANES
}

/// The rows of the grid points `chunk`, in lanes over the rayon pool, in order.
fn integrate(spec: &MapSpec, chunk: &[u64]) -> Vec<PointResult> {
    let lanes = ensemble_lanes();
    chunk
        .par_chunks(lanes)
        .flat_map_iter(|block| {
            lane_blocks::run_point_list(&spec.sweep, block)
                .into_iter()
                .flatten()
        })
        .collect()
}

/// The points table's rows of `results`, integrated at `level`.
fn rows_of(
    schema: &TableSchema,
    spec_schemas: &[TableSchema],
    results: &[PointResult],
    level: u32,
) -> Table {
    let t = PointResult::tables(results, spec_schemas).swap_remove(0);
    let mut out = Table::new(schema.clone());
    for r in 0..t.rows() {
        out.push_row(
            t.columns
                .iter()
                .map(|c| c.cell(r))
                .chain([Cell::Int(i64::from(level))]),
        );
    }
    out
}

/// The partial points table and its `.progress` log.
struct Journal {
    table: std::io::BufWriter<std::fs::File>,
    log: std::fs::File,
    paths: (PathBuf, PathBuf),
    length: u64,
    next_entry: u64,
}

impl Journal {
    fn open(
        partial: &Path,
        progress: &Path,
        header: &str,
        length: u64,
        keep: u64,
    ) -> Result<Journal> {
        let f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(partial)
            .map_err(|e| io(partial, e))?;
        let mut table = std::io::BufWriter::new(f);
        let mut length = length;
        if length == 0 {
            table.get_ref().set_len(0).map_err(|e| io(partial, e))?;
            table
                .write_all(header.as_bytes())
                .and_then(|()| table.flush())
                .map_err(|e| io(partial, e))?;
            length = header.len() as u64;
        }
        let log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(progress)
            .map_err(|e| io(progress, e))?;
        log.set_len(if length == header.len() as u64 {
            0
        } else {
            keep
        })
        .map_err(|e| io(progress, e))?;
        let entries = if length == header.len() as u64 {
            0
        } else {
            std::fs::read(progress)
                .map_err(|e| io(progress, e))?
                .iter()
                .filter(|b| **b == b'\n')
                .count() as u64
        };
        Ok(Journal {
            table,
            log,
            paths: (partial.to_path_buf(), progress.to_path_buf()),
            length,
            next_entry: entries,
        })
    }

    /// Appends the rows of `results` (integrated at `level`) and their log entries; records
    /// their verdicts in `known`; returns the rows.
    fn append(
        &mut self,
        schema: &TableSchema,
        results: &[PointResult],
        level: u32,
        known: &mut BTreeMap<u64, Sample>,
    ) -> Result<Table> {
        let sweep_schemas = sweep_schemas_for(schema);
        let t = rows_of(schema, &sweep_schemas, results, level);
        let mut log = String::new();
        for r in 0..t.rows() {
            let mut one = Table::new(schema.clone());
            one.push_row(t.columns.iter().map(|c| c.cell(r)));
            let text = one.csv_rows();
            self.table
                .write_all(text.as_bytes())
                .map_err(|e| io(&self.paths.0, e))?;
            self.length += text.len() as u64;
            log.push_str(
                &ProgressEntry {
                    task: self.next_entry,
                    lengths: vec![self.length],
                    checksums: vec![durable::fnv1a64(text.as_bytes())],
                }
                .line(),
            );
            self.next_entry += 1;
        }
        self.table.flush().map_err(|e| io(&self.paths.0, e))?;
        durable::checkpoint();
        self.log
            .write_all(log.as_bytes())
            .map_err(|e| io(&self.paths.1, e))?;
        durable::checkpoint();
        known.extend(samples(&t)?);
        Ok(t)
    }

    fn finish(mut self) -> Result<()> {
        self.table.flush().map_err(|e| io(&self.paths.0, e))?;
        self.table
            .get_ref()
            .sync_all()
            .map_err(|e| io(&self.paths.0, e))
    }
}

/// The sweep's table schemas that [`PointResult::tables`] fills, given the map's points
/// schema (the sweep's with `level` last): only the first is used.
fn sweep_schemas_for(schema: &TableSchema) -> Vec<TableSchema> {
    let mut points = schema.clone();
    points.columns.pop();
    let empty = |n: &str| TableSchema::new(n, &[]);
    vec![
        points,
        empty("peaks"),
        empty("poincare"),
        empty("spectra"),
        empty("timing"),
    ]
}

/// Writes the finished points table (`points.parquet`, or `points.csv` with `csv`) through a
/// partial file.
fn write_points(dir: &Path, rows: &Table, csv: bool) -> Result<()> {
    let (name, tmp) = if csv {
        ("points.csv", dir.join(".points.csv.final"))
    } else {
        ("points.parquet", dir.join(".points.parquet.partial"))
    };
    if csv {
        let text = rows.schema.header() + "\n" + &rows.csv_rows();
        std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
    } else {
        crate::tables::write_parquet(rows, &tmp)?;
    }
    durable::checkpoint();
    let out = dir.join(name);
    std::fs::rename(&tmp, &out).map_err(|e| io(&out, e))?;
    durable::checkpoint();
    Ok(())
}

/// Merges the shard directories of one map into `out`: the points table and `map.json` of a
/// single run of the whole map, byte for byte.
pub fn merge_maps(shards: &[PathBuf], out: &Path) -> Result<MapSummary> {
    let mut manifests = Vec::new();
    for d in shards {
        let m = read_map_manifest(d)?;
        if d.join(".progress").exists() || m.shard_points.is_none() {
            return Err(Error::invalid(
                "merge",
                d.display(),
                "this map shard is incomplete (or not a shard): rerun it with the same arguments and --resume, then merge again",
            ));
        }
        manifests.push((d.clone(), m));
    }
    let Some((d0, first)) = manifests.first().cloned() else {
        return Err(Error::invalid(
            "merge",
            "",
            "give at least one shard directory",
        ));
    };
    let count = first.shard.map_or(1, |s| s.count);
    let mut seen = vec![false; count as usize];
    for (d, m) in &manifests {
        if m.spec != first.spec || m.csv != first.csv || m.shard.map(|s| s.count) != Some(count) {
            return Err(Error::invalid(
                "merge",
                d.display(),
                format!("this shard belongs to a different map than {} (case, grid, refinement, --csv or shard count differ)", d0.display()),
            ));
        }
        let k = m.shard.expect("checked").index as usize - 1;
        if std::mem::replace(&mut seen[k], true) {
            return Err(Error::invalid(
                "merge",
                d.display(),
                format!("shard {}/{count} is given twice", k + 1),
            ));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(Error::invalid(
            "merge",
            out.display(),
            format!("shard {}/{count} is missing: run `rotorbear map --shard {}/{count}` with the same arguments and merge again", k + 1, k + 1),
        ));
    }
    let schema = first.spec.schema();
    // rows by point: the lowest level wins (the one a single run integrates it at)
    let mut by_point: BTreeMap<u64, (u32, Vec<Cell>)> = BTreeMap::new();
    let level_col = schema.columns.len() - 1;
    for (d, _) in &manifests {
        let t = read_map_points(d)?;
        let points = t
            .ints("point")
            .ok_or_else(|| invalid_data(d, "no point column".to_string()))?;
        for (r, &point) in points.iter().enumerate() {
            let cells: Vec<Cell> = t.columns.iter().map(|c| c.cell(r)).collect();
            let level = cells[level_col].number() as u32;
            let p = point as u64;
            match by_point.get(&p) {
                Some((l, _)) if *l <= level => {}
                _ => {
                    by_point.insert(p, (level, cells));
                }
            }
        }
    }
    let mut order: Vec<(u32, u64)> = by_point.iter().map(|(p, (l, _))| (*l, *p)).collect();
    order.sort_unstable();
    let mut table = Table::new(schema);
    for (_, p) in order {
        table.push_row(by_point.remove(&p).expect("present").1);
    }
    let summary = MapSummary::of(&first.spec, &fill(&first.spec, &samples(&table)?)?);
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    write_points(out, &table, first.csv)?;
    write_manifest(
        out,
        &MapManifest {
            shard: None,
            summary: Some(summary.clone()),
            shard_points: None,
            ..first
        },
    )?;
    Ok(summary)
}

/// Where a run continues: (the verified rows, the partial table's length, the `.progress`
/// bytes to keep), or `Err(outcome)` of an already complete map; a fresh run writes its
/// manifest.
#[allow(clippy::type_complexity)]
fn open_or_resume(
    dir: &Path,
    manifest: &MapManifest,
    options: &MapRunOptions,
    schema: &TableSchema,
    notices: &mut Vec<String>,
) -> Result<std::result::Result<(Table, u64, u64), MapOutcome>> {
    let (partial, progress_path) = (dir.join(".points.csv.partial"), dir.join(".progress"));
    let header = schema.header() + "\n";
    Ok(Ok(if options.resume {
        let old = read_map_manifest(dir).map_err(|e| {
            Error::invalid("--resume", dir.display(), format!("no map to resume: {e}"))
        })?;
        if old.spec != manifest.spec || old.shard != manifest.shard || old.csv != manifest.csv {
            return Err(Error::invalid(
                    "--resume",
                    dir.display(),
                    "the directory holds a different map (case, grid, refinement, shard or --csv differ); resume with the same arguments",
                ));
        }
        if !progress_path.exists() && (old.summary.is_some() || old.shard_points.is_some()) {
            // killed between removing the log and the partial table
            if partial.exists() {
                std::fs::remove_file(&partial).map_err(|e| io(&partial, e))?;
            }
            let points = old
                .shard_points
                .unwrap_or_else(|| old.summary.as_ref().map_or(0, |s| s.integrated));
            return Ok(Err(MapOutcome {
                ran: 0,
                points,
                summary: old.summary,
                notices: std::mem::take(notices),
            }));
        }
        let at = durable::resume_point(&progress_path, &[(partial.clone(), header.clone())], 0)?;
        notices.extend(at.damaged);
        let len = at.lengths.first().copied().unwrap_or(0);
        let f = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(&partial)
            .map_err(|e| io(&partial, e))?;
        f.set_len(len).map_err(|e| io(&partial, e))?;
        drop(f);
        let table = if len > 0 {
            Table::read_csv(schema.clone(), &partial)?
        } else {
            Table::new(schema.clone())
        };
        (table, len, at.progress_bytes)
    } else {
        if manifest_path(dir).exists() {
            return Err(Error::invalid(
                "--out",
                dir.display(),
                "already holds a map; pass --resume to continue it or choose another directory",
            ));
        }
        write_manifest(dir, manifest)?;
        (Table::new(schema.clone()), 0, 0)
    }))
}
