//! Runs one variant's [`VariantRuns`] through the CLI's sweep and run writers, drawing each
//! detail run's figures from memory as it finishes.

use super::figures::{draw_into, figure_plan, is_detail_figure, remove_empty_figure_dirs};
use crate::args::{CaseArgs, FollowArg, SweepArgs, TimeseriesArg};
use crate::CliError;
use rotorbear::study::plan::{DetailRun, SweepRun};
use rotorbear::study::{Plan, VariantRuns};
use rotorbear_plot::Figure;
use std::path::{Path, PathBuf};

/// What the runs of a variant must leave behind.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunOutputs<'a> {
    /// Format of the detail runs' time series (written only with `keep`).
    pub(crate) timeseries: TimeseriesArg,
    /// The report's figure directory, when figures are drawn from the variant: each detail
    /// run draws its own figures there straight from memory, the sweeps' figures are drawn
    /// from their tables afterwards. Without figures (the assumption study) a variant runs
    /// only what its claims read ([`VariantRuns::new`]).
    pub(crate) figures: Option<&'a Path>,
    /// Keep the bulky intermediates: the detail runs also write their time series,
    /// spectrum.csv and poincare.csv (else only summary.json and analysis.json).
    pub(crate) keep: bool,
}

/// The sweep's tables the sweep figures read (removed by [`clean_variant`]).
const SWEEP_FIGURE_TABLES: &[&str] = &["peaks.csv", "poincare.csv", "spectra.csv"];
/// The detail run's tables besides its time series (written with `--keep`).
const DETAIL_TABLES: &[&str] = &["spectrum.csv", "poincare.csv"];

fn say(quiet: bool, s: &str) {
    if !quiet {
        eprintln!("{s}");
    }
}

/// Runs the variant `name` of `case_file` into `root`: its two sweeps, then its detail runs
/// (what an earlier, interrupted run left complete is not run again).
pub(crate) fn run_variant(
    name: &str,
    case_file: &Path,
    root: &Path,
    plan: &Plan,
    outputs: RunOutputs,
    quiet: bool,
) -> Result<(), CliError> {
    let runs = VariantRuns::new(root, plan, outputs.figures.is_some());
    for s in &runs.sweeps {
        say(quiet, &format!("[{name}] {}", s.description));
        sweep(case_file, root, s, outputs.keep)?;
    }
    // each detail run's figures: (figure, its file in the report's figure directory)
    let plan_figures = figure_plan(root, plan);
    let figures_of = |dir: &Path| -> Vec<(Figure, PathBuf)> {
        let Some(fig_dir) = outputs.figures else {
            return Vec::new();
        };
        plan_figures
            .iter()
            .filter(|(_, d, f)| d == dir && is_detail_figure(*f))
            .map(|(file, _, f)| (*f, fig_dir.join(format!("{file}-{name}.png"))))
            .collect()
    };
    say(
        quiet,
        &format!(
            "[{name}] {} detail runs, {} runs that check and explain them",
            runs.details.len(),
            runs.checks.len()
        ),
    );
    // the runs still to do (the detail runs, then their checks: one pool, so that the cores
    // stay busy to the end), in blocks simulated together in SIMD lanes (an even share of the
    // blocks per core, at most a lane group each); each run writes only its own directory and
    // its own figures, and a block's runs are committed together
    let todo: Vec<&DetailRun> = runs
        .details
        .iter()
        .chain(&runs.checks)
        .filter(|run| {
            let dir = &run.dir;
            let complete = dir.join("analysis.json").exists()
                && figures_of(dir).iter().all(|(_, target)| target.exists())
                && (!outputs.keep
                    || (rotorbear::timeseries::find(dir).is_some()
                        && DETAIL_TABLES.iter().all(|f| dir.join(f).exists())));
            !complete
        })
        .collect();
    let block = todo
        .len()
        .div_ceil(rayon::current_num_threads().max(1))
        .clamp(1, rotorbear::ensemble::LANES);
    use rayon::prelude::*;
    todo.par_chunks(block).try_for_each(|block| {
        let mut batch = Vec::with_capacity(block.len());
        for run in block {
            let args = CaseArgs {
                case: case_file.display().to_string(),
                set: run.settings.clone(),
            };
            let files = crate::simulate_cmd::RunFiles {
                decimate: runs.decimate,
                timeseries: outputs.timeseries,
                write_series: outputs.keep,
                analyse: true,
                analysis_tables: outputs.keep,
                series_in_memory: !figures_of(&run.dir).is_empty(),
            };
            batch.push((crate::args::resolve_case(&args)?, run.dir.clone(), files));
        }
        for (run, done) in block.iter().zip(crate::simulate_cmd::run_all_into(batch)) {
            let done = done?;
            let analysis = done.analysis.as_ref().expect("detail runs are analysed");
            let memory = crate::plot_cmd::RunInMemory {
                series: &done.series,
                analysis,
            };
            for (figure, target) in &figures_of(&run.dir) {
                draw_into(*figure, target, |req| {
                    crate::plot_cmd::plot_run_with(&run.dir, req, Some(&memory))
                })?;
            }
        }
        Ok::<(), CliError>(())
    })?;
    remove_empty_figure_dirs(todo.iter().map(|run| run.dir.as_path()));
    Ok(())
}

/// Runs (or resumes, or leaves as finished) one sweep of a variant.
///
/// Without `keep` the sweep holds its companion tables in memory and writes them only as
/// Parquet (the figures read that): a fraction of the bytes, but a sweep cut short cannot
/// resume and runs again. With `keep` it is journaled as CSV. Which one an unfinished sweep
/// was is read from its directory: a journaled one resumes whatever `keep` says now.
fn sweep(case_file: &Path, root: &Path, run: &SweepRun, keep: bool) -> Result<(), CliError> {
    let out = root.join(run.dir);
    let mut resume = out.join("sweep.json").exists();
    let finished = out.join("points.csv").exists()
        && !out.join(".progress").exists()
        && SWEEP_FIGURE_TABLES
            .iter()
            .all(|f| out.join(f).exists() || out.join(f.replace(".csv", ".parquet")).exists());
    if resume && finished {
        return Ok(());
    }
    let journaled = out.join(".peaks.csv.partial").exists();
    if resume && !journaled {
        // cut short before its journal held anything, or a --parquet-only sweep
        std::fs::remove_dir_all(&out).map_err(|e| CliError::io(&out, e))?;
        resume = false;
    }
    let parquet_only = !resume && !keep;
    crate::sweep_cmd::sweep(SweepArgs {
        case: CaseArgs {
            case: case_file.display().to_string(),
            set: run.settings.clone(),
        },
        param: vec![run.parameter.to_string()],
        out,
        follow: FollowArg::None,
        shard: None,
        resume,
        parquet_only,
        force: false,
        spectrum_fmax: 1000.0,
        spectrum_bins: 400,
        max_peaks: 200,
        max_poincare: 200,
        quiet: true,
        plot: false,
    })
}

/// Removes a variant's bulky intermediates once the report is written (no `--keep`): the
/// detail runs' time series, spectra and sections, and the sweeps' CSV companion tables
/// (their Parquet copies stay). What the report and the claims read stays: every run's
/// summary.json and analysis.json, each sweep's points table and sweep.json.
pub(crate) fn clean_variant(root: &Path) -> Result<(), CliError> {
    let remove = |p: PathBuf| -> Result<(), CliError> {
        match std::fs::remove_file(&p) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(CliError::io(&p, e)),
            _ => Ok(()),
        }
    };
    for sweep in ["mass", "speed"] {
        for f in SWEEP_FIGURE_TABLES {
            remove(root.join(sweep).join(f))?;
        }
    }
    let details = root.join("details");
    let Ok(entries) = std::fs::read_dir(&details) else {
        return Ok(());
    };
    for e in entries.flatten() {
        let dir = e.path();
        for f in ["timeseries.csv", "timeseries.parquet"]
            .iter()
            .chain(DETAIL_TABLES)
        {
            remove(dir.join(f))?;
        }
    }
    Ok(())
}
