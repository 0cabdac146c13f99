//! `rotorbear simulate`.

use crate::args::{resolve_case, SimulateArgs, TimeseriesArg};
use crate::output::OutputDir;
use crate::CliError;
use rotorbear::analysis::AnalysisReport;
use rotorbear::case::Case;
use rotorbear::simulate::{self, Observers, StoredSample};
use rotorbear::timeseries::{Format, TimeseriesCsv, TimeseriesParquet};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The time-series writer of a run, in the chosen format.
enum Timeseries {
    Csv(TimeseriesCsv<BufWriter<File>>),
    Parquet(Box<TimeseriesParquet<BufWriter<File>>>),
}

/// What a run writes into its output directory, and what it keeps in memory.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunFiles {
    /// Keep every `decimate`-th solver step of the time series.
    pub decimate: u64,
    /// Format of the time-series file.
    pub timeseries: TimeseriesArg,
    /// Write the time series file.
    pub write_series: bool,
    /// Analyse the steady window (analysis.json).
    pub analyse: bool,
    /// Write the analysis's bulky tables (spectrum.csv, poincare.csv) besides analysis.json.
    pub analysis_tables: bool,
    /// Keep the (decimated) time series in memory for figures drawn without reading it back.
    pub series_in_memory: bool,
}

/// A finished run: what it wrote into its directory (committed) and what it kept in memory.
pub(crate) struct FinishedRun {
    pub case: Case,
    pub report: simulate::RunReport,
    pub wall_seconds: f64,
    pub analysis: Option<rotorbear::analysis::AnalysisReport>,
    /// The time series as its file would hold it (with `series_in_memory`).
    pub series: Vec<StoredSample>,
}

/// Runs `case` into `dir` (every file written as `NAME.partial` and renamed into place once
/// all are complete): summary.json always, race.csv for race-memory runs, the rest as `files`
/// says.
pub(crate) fn run_into(case: Case, dir: &Path, files: RunFiles) -> Result<FinishedRun, CliError> {
    run_all_into(vec![(case, dir.to_path_buf(), files)])
        .pop()
        .expect("one result per run")
}

/// One run's output directory, writers and records while it runs.
struct Pending {
    // declared (so dropped) before `out`: a failed run's writer is closed before its partial
    // files are removed
    timeseries: Option<Timeseries>,
    out: OutputDir,
    /// The steady window's samples, for the analysis.
    window: simulate::Recorder,
    /// The file's samples (every `decimate`-th step from the start), with `series_in_memory`.
    series: simulate::Recorder,
    series_in_memory: bool,
}

impl Pending {
    fn create(case: &Case, dir: &Path, files: RunFiles) -> Result<Self, CliError> {
        crate::bounds::check_simulate(
            case,
            Some(dir),
            files.decimate,
            files.write_series,
            files.analyse,
        )?;
        let mut out = OutputDir::create(dir)?;
        let format = rotorbear::timeseries::Format::from(files.timeseries);
        let timeseries = if files.write_series {
            let name = format.file_name();
            Some(match format {
                Format::Csv => Timeseries::Csv(TimeseriesCsv::with_speed(
                    out.file(name)?,
                    files.decimate,
                    name,
                    case.speed_ramp(),
                )?),
                Format::Parquet => Timeseries::Parquet(Box::new(TimeseriesParquet::with_speed(
                    out.file(name)?,
                    files.decimate,
                    name,
                    case.speed_ramp(),
                )?)),
            })
        } else {
            None
        };
        let window_start = if files.analyse {
            rotorbear::analysis::window_start(case)
        } else {
            f64::INFINITY
        };
        Ok(Pending {
            out,
            timeseries,
            window: simulate::Recorder::for_run(case, window_start, 1),
            series: if files.series_in_memory {
                simulate::Recorder::for_run(case, f64::NEG_INFINITY, files.decimate)
            } else {
                simulate::Recorder::new(f64::NEG_INFINITY, files.decimate)
            },
            series_in_memory: files.series_in_memory,
        })
    }

    fn observers(&mut self) -> Observers<'_> {
        let mut observers: Vec<&mut dyn simulate::Observer> = vec![&mut self.window];
        if self.series_in_memory {
            observers.push(&mut self.series);
        }
        match self.timeseries.as_mut() {
            Some(Timeseries::Csv(t)) => observers.push(t),
            Some(Timeseries::Parquet(t)) => observers.push(t.as_mut()),
            None => {}
        }
        Observers(observers)
    }
}

/// [`run_into`] for each `(case, dir, files)`: the runs are simulated together
/// (consecutive runs of one family in SIMD lanes, [`rotorbear::ensemble::run`]) and their
/// variational equations integrated together ([`rotorbear::ensemble::analyze_all`]); each
/// result, file and directory is what `run_into` alone gives, bit for bit (only the
/// wall-time fields differ: a run's is its share of the batch). A run that fails leaves its
/// directory untouched; the others are still written.
pub(crate) fn run_all_into(
    runs: Vec<(Case, PathBuf, RunFiles)>,
) -> Vec<Result<FinishedRun, CliError>> {
    let started = std::time::Instant::now();
    let mut pending: Vec<Result<Pending, CliError>> = runs
        .iter()
        .map(|(case, dir, files)| Pending::create(case, dir, *files))
        .collect();
    let created: Vec<bool> = pending.iter().map(|p| p.is_ok()).collect();
    let mut reports: Vec<Option<rotorbear::Result<simulate::RunReport>>> = {
        let mut observers: Vec<Observers> = pending
            .iter_mut()
            .filter_map(|p| p.as_mut().ok())
            .map(Pending::observers)
            .collect();
        let mut lanes: Vec<rotorbear::ensemble::Run> = runs
            .iter()
            .zip(&created)
            .filter(|(_, ok)| **ok)
            .zip(observers.iter_mut())
            .map(|(((case, _, _), _), o)| rotorbear::ensemble::Run::new(case, o))
            .collect();
        let mut done = rotorbear::ensemble::run(&mut lanes).into_iter();
        created
            .iter()
            .map(|ok| ok.then(|| done.next().expect("one report per run")))
            .collect()
    };
    // the simulated runs with their time series finished
    let simulated: Vec<Result<(Pending, simulate::RunReport), CliError>> = pending
        .into_iter()
        .zip(reports.iter_mut())
        .map(|(p, report)| {
            let mut p = p?;
            let report = report.take().expect("a report for every created run")?;
            match p.timeseries.take() {
                Some(Timeseries::Csv(t)) => drop(t.finish()?),
                Some(Timeseries::Parquet(t)) => drop(t.finish()?),
                None => {}
            }
            Ok((p, report))
        })
        .collect();
    // a run's wall time: its share of the batch's simulation and series
    let ran = created.iter().filter(|c| **c).count().max(1);
    let wall_seconds = started.elapsed().as_secs_f64() / ran as f64;
    let mut simulated: Vec<Result<(Pending, simulate::RunReport), CliError>> = simulated
        .into_iter()
        .zip(&runs)
        .map(|(s, (case, _, _))| {
            let (mut p, report) = s?;
            let summary = simulate::Summary::new(case, &report, wall_seconds);
            p.out.write("summary.json", summary.to_json().as_bytes())?;
            if let Some(race) = &report.race_profiles {
                p.out.write("race.csv", race.to_csv().as_bytes())?;
            }
            Ok((p, report))
        })
        .collect();
    let analysed: Vec<bool> = simulated
        .iter()
        .zip(&runs)
        .map(|(s, (_, _, files))| s.is_ok() && files.analyse)
        .collect();
    let analyses: Vec<Option<rotorbear::Result<AnalysisReport>>> = {
        let windows: Vec<(&Case, &[StoredSample])> = simulated
            .iter()
            .zip(&runs)
            .zip(&analysed)
            .filter(|(_, a)| **a)
            .filter_map(|((s, (case, _, _)), _)| {
                s.as_ref().ok().map(|(p, _)| (case, &p.window.samples[..]))
            })
            .collect();
        let mut done = rotorbear::ensemble::analyze_all(&windows).into_iter();
        analysed
            .iter()
            .map(|a| a.then(|| done.next().expect("one analysis per run")))
            .collect()
    };
    // the steady windows are analysed: released before the batch's files are written
    for (p, _) in simulated.iter_mut().flatten() {
        p.window.samples = Vec::new();
    }
    simulated
        .into_iter()
        .zip(analyses)
        .zip(runs)
        .map(|((s, analysis), (case, _, files))| {
            let (p, report) = s?;
            let Pending {
                mut out, series, ..
            } = p;
            let analysis = match analysis {
                Some(a) => Some(crate::analyze_cmd::write_analysis_report(
                    &mut out,
                    &case,
                    a?,
                    files.analysis_tables,
                )?),
                None => None,
            };
            out.commit()?;
            Ok(FinishedRun {
                case,
                report,
                wall_seconds,
                analysis,
                series: series.samples,
            })
        })
        .collect()
}

pub fn simulate(a: SimulateArgs) -> Result<(), CliError> {
    let case = resolve_case(&a.case)?;
    if a.plot && (a.out.is_none() || a.summary_only || a.no_analysis) {
        return Err(CliError::Usage(
            "--plot needs --out DIR and the time series and analysis (drop --summary-only / --no-analysis)".into(),
        ));
    }
    let Some(dir) = &a.out else {
        crate::bounds::check_simulate(&case, None, a.decimate, false, false)?;
        let started = std::time::Instant::now();
        let report = simulate::run(&case, &mut Observers(Vec::new()))?;
        if !a.quiet {
            let summary = simulate::Summary::new(&case, &report, started.elapsed().as_secs_f64());
            print_summary(&summary);
        }
        return Ok(());
    };
    let analyse = !a.summary_only && !a.no_analysis;
    let run = run_into(
        case,
        dir,
        RunFiles {
            decimate: a.decimate,
            timeseries: a.timeseries,
            write_series: !a.summary_only,
            analyse,
            analysis_tables: true,
            series_in_memory: false,
        },
    )?;
    let dir = dir.display().to_string();
    if !a.quiet {
        print_summary(&simulate::Summary::new(
            &run.case,
            &run.report,
            run.wall_seconds,
        ));
        if let Some(r) = &run.analysis {
            println!("{}", crate::analyze_cmd::describe(r));
            if let Some(f) = &r.frequencies {
                let basis: Vec<String> = (f.basis_labels.iter().zip(&f.basis_hz))
                    .map(|(l, b)| format!("{l} {b:.4} Hz"))
                    .collect();
                println!(
                    "  torus dimension {}: {}",
                    f.torus_dimension,
                    basis.join(", ")
                );
            }
        }
        let ts = rotorbear::timeseries::Format::from(a.timeseries).file_name();
        let files = match (a.summary_only, analyse) {
            (true, _) => "summary.json".to_string(),
            (false, false) => format!("{ts}, summary.json"),
            (false, true) => {
                format!("{ts}, summary.json, analysis.json, poincare.csv, spectrum.csv")
            }
        };
        let race = if run.report.race_profiles.is_some() {
            ", race.csv"
        } else {
            ""
        };
        println!("wrote {files}{race} in {dir}");
    }
    if a.plot {
        let req = crate::plot_cmd::PlotRequest {
            formats: vec![rotorbear_plot::Format::Png],
            ..Default::default()
        };
        let figures = crate::plot_cmd::plot_dir(std::path::Path::new(&dir), &req)?;
        if !a.quiet {
            println!("drew {} figures in {dir}/figures", figures.len());
        }
    }
    Ok(())
}

fn print_summary(s: &simulate::Summary<'_>) {
    let um = 1e6;
    println!(
        "{}: M = {} kg, {} rpm, {} law, {} s simulated in {:.2} s ({} steps)",
        s.case.name,
        s.case.rotor.mass,
        s.case.speed.rpm,
        s.case.contact.law.display_name(),
        s.final_time,
        s.wall_seconds,
        s.steps
    );
    println!(
        "  steady window from {:.3} s: x mean {:.4} µm, x p-p {:.4} µm, y mean {:.4} µm, y p-p {:.4} µm",
        s.steady_window_start, s.x_mean * um, s.x_pp * um, s.y_mean * um, s.y_pp * um
    );
    println!(
        "  1X {:.2} Hz, cage {:.2} Hz, ball pass {:.2} Hz; max Q {:.3}, max elastoplastic balls {}",
        s.shaft_frequency_hz,
        s.cage_frequency_hz,
        s.ball_pass_frequency_hz,
        s.max_q,
        s.max_elastoplastic_balls
    );
    if let Some(r) = &s.race {
        println!(
            "  race memory: deepest dent {:.4} µm (inner {:.4} µm over {:.1}°, outer {:.4} µm over {:.1}°)",
            r.max_residual_depth * um,
            r.inner_max_residual_depth * um,
            r.inner_dented_arc_deg,
            r.outer_max_residual_depth * um,
            r.outer_dented_arc_deg
        );
    }
}
