//! `rotorbear reproduce`: the source paper's whole study, figures and an honest report.

use crate::args::{CaseArgs, FollowArg, ReproduceArgs, SweepArgs, TimeseriesArg};
use crate::plot_cmd::{plot_dir, PlotRequest};
use crate::CliError;
use rayon::prelude::*;
use rotorbear_plot::{Figure, Format};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Grids and run lengths of one reproduction.
pub(crate) struct Plan {
    mass_range: &'static str,
    speed_range: &'static str,
    pub(crate) duration: f64,
    /// Detail runs (Figs. 8/9/13–15 and the motion claims) are longer, so that the
    /// classification can settle (`undetermined` on the 2 s sweep runs of the undamped model).
    pub(crate) detail_duration: f64,
    mass_details: &'static [f64],
    speed_details: &'static [f64],
    fig4_speeds: &'static [f64],
    fig3_masses: &'static [f64],
}

const MASS_DETAILS: &[f64] = &[1.0, 1.46, 1.47, 1.48, 1.63, 1.64, 1.67, 1.69, 1.72, 2.5];
const SPEED_DETAILS: &[f64] = &[
    700.0, 1250.0, 2500.0, 3750.0, 4950.0, 5000.0, 5050.0, 7500.0, 9600.0, 10500.0, 12500.0,
    15000.0, 17500.0,
];

const FULL: Plan = Plan {
    mass_range: "rotor.mass=0.2:2.5:0.01",
    speed_range: "speed.rpm=0:20000:50",
    duration: 2.0,
    detail_duration: 12.0,
    mass_details: MASS_DETAILS,
    speed_details: SPEED_DETAILS,
    fig4_speeds: &[1000.0, 2500.0, 5000.0, 10000.0],
    fig3_masses: &[0.5, 1.0, 1.5, 2.0],
};

const QUICK: Plan = Plan {
    mass_range: "rotor.mass=0.2:2.5:0.1",
    speed_range: "speed.rpm=0:20000:1000",
    duration: 0.4,
    detail_duration: 0.4,
    mass_details: MASS_DETAILS,
    speed_details: SPEED_DETAILS,
    fig4_speeds: &[1000.0, 5000.0],
    fig3_masses: &[1.0, 2.0],
};

/// Motion classes the paper reports at its detail points (Section 3; "quasiperiodic-n" is
/// compared as quasi-periodic).
const MASS_CLAIMS: &[(f64, &str)] = &[
    (1.0, "quasi-periodic"),
    (1.46, "chaotic"),
    (1.47, "quasi-periodic"),
    (1.48, "chaotic"),
    (1.63, "period-3"),
    (1.64, "chaotic"),
    (1.67, "period-3"),
    (1.69, "period-4"),
    (1.72, "quasi-periodic"),
    (2.5, "quasi-periodic"),
];
const SPEED_CLAIMS: &[(f64, &str)] = &[
    (700.0, "period-4"),
    (1250.0, "period-3"),
    (2500.0, "period-2"),
    (3750.0, "quasi-periodic"),
    (4950.0, "quasi-periodic"),
    (5000.0, "chaotic"),
    (5050.0, "quasi-periodic"),
    (7500.0, "period-1"),
    (9600.0, "chaotic"),
    (10500.0, "period-1"),
    (12500.0, "quasi-periodic"),
    (15000.0, "quasi-periodic"),
    (17500.0, "quasi-periodic"),
];

/// One row of the points table.
#[derive(Debug, Clone)]
struct Row {
    param: f64,
    x_pp: f64,
    y_pp: f64,
    balls: u32,
    motion: String,
}

fn read_points(dir: &Path, key: &str) -> Result<Vec<Row>, CliError> {
    let path = dir.join("points.csv");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::Other(format!("{}: {e}", path.display())))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| CliError::Other(format!("{}: no column {n}", path.display())))
    };
    let (k, xp, yp, b, m) = (
        col(key)?,
        col("x_pp")?,
        col("y_pp")?,
        col("max_elastoplastic_balls")?,
        col("motion")?,
    );
    Ok(lines
        .map(|l| {
            let c = rotorbear::sweep::tables::split_csv(l);
            Row {
                param: c[k].parse().unwrap_or(f64::NAN),
                x_pp: c[xp].parse().unwrap_or(f64::NAN),
                y_pp: c[yp].parse().unwrap_or(f64::NAN),
                balls: c[b].parse().unwrap_or(0),
                motion: rotorbear::sweep::tables::unquote(c[m]),
            }
        })
        .collect())
}

/// A claim of the paper and what this run found.
struct Claim {
    claim: String,
    paper: String,
    values: Vec<(String, bool)>,
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "agrees"
    } else {
        "differs"
    }
}

fn argmax(rows: &[Row], f: impl Fn(&Row) -> f64) -> f64 {
    rows.iter()
        .filter(|r| f(r).is_finite())
        .max_by(|a, b| f(a).total_cmp(&f(b)))
        .map(|r| r.param)
        .unwrap_or(f64::NAN)
}

fn dominant_lines(dir: &Path) -> Vec<(f64, String)> {
    std::fs::read_to_string(dir.join("analysis.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| {
            v["spectrum"]["dominant_lines"].as_array().map(|a| {
                a.iter()
                    .map(|l| {
                        (
                            l["frequency_hz"].as_f64().unwrap_or(f64::NAN),
                            l["label"].as_str().unwrap_or("").to_string(),
                        )
                    })
                    .collect()
            })
        })
        .unwrap_or_default()
}

/// (label, confidence, deciding method) of a detail run's classification.
fn motion_of(dir: &Path) -> (String, f64, String) {
    std::fs::read_to_string(dir.join("analysis.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| {
            let c = &v["classification"];
            Some((
                c["label"].as_str()?.to_string(),
                c["confidence"].as_f64().unwrap_or(f64::NAN),
                c["decided_by"].as_str().unwrap_or("").to_string(),
            ))
        })
        .unwrap_or_else(|| ("missing".into(), f64::NAN, String::new()))
}

fn motion_text((label, confidence, by): &(String, f64, String)) -> String {
    if by.is_empty() {
        format!("{label} (confidence {confidence:.2})")
    } else {
        format!("{label} (confidence {confidence:.2}, {by})")
    }
}

fn detail_dir(root: &Path, kind: &str, v: f64) -> PathBuf {
    root.join("details").join(format!("{kind}-{v}"))
}

/// One judged claim: (claim, paper's value, rotorbear's value, agrees).
pub(crate) type ClaimRow = (String, String, String, bool);

/// The claims, evaluated on one variant's outputs (the directory `run_variant` filled).
pub(crate) fn claims(root: &Path) -> Result<Vec<ClaimRow>, CliError> {
    let mass = read_points(&root.join("mass"), "rotor.mass")?;
    let speed = read_points(&root.join("speed"), "speed.rpm")?;
    let mut out = Vec::new();
    let mut push = |c: &str, paper: &str, value: String, ok: bool| {
        out.push((c.to_string(), paper.to_string(), value, ok))
    };
    let lines = dominant_lines(&detail_dir(root, "mass", 1.46));
    for (label, paper) in [
        ("BPF", 198.0),
        ("2BPF", 396.0),
        ("3BPF", 594.0),
        ("1X", 41.6),
    ] {
        let f = lines.iter().find(|(_, l)| l == label).map(|(f, _)| *f);
        push(
            &format!("spectral line {label} at 2500 rpm (M = 1.46 kg)"),
            &format!("{paper} Hz"),
            f.map(|f| format!("{f:.2} Hz"))
                .unwrap_or_else(|| "not among the dominant lines".into()),
            f.is_some_and(|f| (f - paper).abs() <= 0.01 * paper),
        );
    }
    let onset = mass.iter().find(|r| r.balls > 0).map(|r| r.param);
    push(
        "elastoplastic onset mass (2500 rpm)",
        "1.46 kg",
        onset
            .map(|m| format!("{m:.2} kg"))
            .unwrap_or_else(|| "none up to 2.5 kg".into()),
        onset.is_some_and(|m| (m - 1.46).abs() <= 0.011),
    );
    let elastic_below = mass
        .iter()
        .filter(|r| r.param < 1.455)
        .all(|r| r.balls == 0);
    push(
        "all balls elastic for 0.2–1.45 kg",
        "yes",
        if elastic_below {
            "yes".into()
        } else {
            "no".into()
        },
        elastic_below,
    );
    let window: Vec<&Row> = mass
        .iter()
        .filter(|r| (1.475..=1.625).contains(&r.param))
        .collect();
    let chaotic = window.iter().filter(|r| r.motion == "chaotic").count();
    push(
        "chaotic window 1.48–1.62 kg",
        "chaotic throughout",
        format!("{chaotic} of {} grid masses chaotic", window.len()),
        !window.is_empty() && chaotic * 10 >= window.len() * 8,
    );
    let ry = argmax(
        &mass
            .iter()
            .filter(|r| r.param <= 1.3)
            .cloned()
            .collect::<Vec<_>>(),
        |r| r.y_pp,
    );
    push(
        "y resonance (peak of y peak-to-peak, masses ≤ 1.3 kg)",
        "0.92 kg",
        format!("{ry:.2} kg"),
        (ry - 0.92).abs() <= 0.05,
    );
    let rx = argmax(&mass, |r| r.x_pp);
    push(
        "x resonance (peak of x peak-to-peak)",
        "1.66 kg",
        format!("{rx:.2} kg"),
        (rx - 1.66).abs() <= 0.05,
    );
    let cx = argmax(&speed, |r| r.x_pp);
    let cy = argmax(&speed, |r| r.y_pp);
    push(
        "critical speed, x (peak of x peak-to-peak, 1.42 kg)",
        "12 000 rpm",
        format!("{cx:.0} rpm"),
        (cx - 12000.0).abs() <= 250.0,
    );
    push(
        "critical speed, y (peak of y peak-to-peak, 1.42 kg)",
        "10 050 rpm",
        format!("{cy:.0} rpm"),
        (cy - 10050.0).abs() <= 250.0,
    );
    let first = speed.iter().find(|r| r.balls > 0).map(|r| r.param);
    push(
        "first elastoplastic ball (1.42 kg)",
        "4950 rpm",
        first
            .map(|s| format!("{s:.0} rpm"))
            .unwrap_or_else(|| "none up to 20 000 rpm".into()),
        first.is_some_and(|s| (s - 4950.0).abs() <= 50.0),
    );
    // the smallest speed from which every grid speed has an elastoplastic ball
    let from = match speed.last() {
        Some(last) if last.balls > 0 => {
            let i = speed
                .iter()
                .rposition(|r| r.balls == 0)
                .map(|i| i + 1)
                .unwrap_or(0);
            Some(speed[i].param)
        }
        _ => None,
    };
    push(
        "elastoplastic contact at every speed from",
        "9600 rpm",
        from.map(|s| format!("{s:.0} rpm"))
            .unwrap_or_else(|| "never".into()),
        from.is_some_and(|s| (s - 9600.0).abs() <= 100.0),
    );
    for (m, class) in MASS_CLAIMS {
        let got = motion_of(&detail_dir(root, "mass", *m));
        push(
            &format!("motion at {m} kg, 2500 rpm"),
            class,
            motion_text(&got),
            got.0 == *class,
        );
    }
    for (n, class) in SPEED_CLAIMS {
        let got = motion_of(&detail_dir(root, "speed", *n));
        push(
            &format!("motion at {n} rpm, 1.42 kg"),
            class,
            motion_text(&got),
            got.0 == *class,
        );
    }
    Ok(out)
}

fn say(quiet: bool, s: &str) {
    if !quiet {
        eprintln!("{s}");
    }
}

/// Time-series decimation of the assumption study's detail runs (every 1000th solver step,
/// 30 samples per second at the paper's dt: enough to look at, nothing to draw).
const STUDY_DECIMATION: u64 = 1000;

/// What the runs of a variant must leave behind.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunOutputs<'a> {
    /// Format of the detail runs' time series (written only with `keep`).
    pub(crate) timeseries: TimeseriesArg,
    /// The report's figure directory, when figures are drawn from the variant: each detail
    /// run draws its own figures there straight from memory, the sweeps' figures are drawn
    /// from their tables afterwards. Without figures (the assumption study) a variant runs
    /// only what its claims read: no figure-only detail runs (Figs. 3 and 4), the speed sweep
    /// without the exponent and the 0–1 test (no claim reads its motion column; the mass
    /// sweep keeps them for the chaotic-window claim).
    pub(crate) figures: Option<&'a Path>,
    /// Keep the bulky intermediates: the detail runs also write their time series,
    /// spectrum.csv and poincare.csv (else only summary.json and analysis.json).
    pub(crate) keep: bool,
}

/// The sweep's tables the sweep figures read (removed by `clean_variant`).
const SWEEP_FIGURE_TABLES: &[&str] = &["peaks.csv", "poincare.csv", "spectra.csv"];
/// The detail run's tables besides its time series (written with `--keep`).
const DETAIL_TABLES: &[&str] = &["spectrum.csv", "poincare.csv"];

/// Whether `figure` is one a detail run draws from memory (the rest read sweep tables).
fn is_detail_figure(figure: Figure) -> bool {
    matches!(figure, Figure::Timeseries | Figure::Panel)
}

pub(crate) fn run_variant(
    name: &str,
    case_file: &Path,
    root: &Path,
    plan: &Plan,
    outputs: RunOutputs,
    quiet: bool,
) -> Result<(), CliError> {
    let duration = format!("simulation.duration={}", plan.duration);
    let case_args = |extra: Vec<String>| CaseArgs {
        case: case_file.display().to_string(),
        set: [vec![duration.clone()], extra].concat(),
    };
    let detail_duration = format!("simulation.duration={}", plan.detail_duration);
    let figures = outputs.figures.is_some();
    // Without --keep the sweeps hold their companion tables in memory and write them only as
    // Parquet (the figures read that): a fraction of the bytes, but a sweep cut short cannot
    // resume and runs again. With --keep they are journaled as CSV. Which one an unfinished
    // sweep was is read from its directory: a journaled one resumes whatever --keep says now.
    let sweep = |dir: &str, param: &str, at: &[&str]| -> Result<(), CliError> {
        let out = root.join(dir);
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
            std::fs::remove_dir_all(&out)
                .map_err(|e| CliError::Other(format!("{}: {e}", out.display())))?;
            resume = false;
        }
        let parquet_only = !resume && !outputs.keep;
        crate::sweep_cmd::sweep(SweepArgs {
            case: case_args(at.iter().map(|s| s.to_string()).collect()),
            param: vec![param.to_string()],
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
    };
    say(
        quiet,
        &format!("[{name}] mass study {} at 2500 rpm", plan.mass_range),
    );
    // neither the report, its claims nor a figure reads an envelope spectrum (the paper's
    // bearing has no defect for one to find): the runs skip it, and each detail run's
    // analysis.json says so (`characteristic.envelope_skipped`)
    let no_envelope: &[&str] = &["analysis.envelope=false"];
    sweep(
        "mass",
        plan.mass_range,
        &[&["speed.rpm=2500"][..], no_envelope].concat(),
    )?;
    say(
        quiet,
        &format!("[{name}] speed study {} at 1.42 kg", plan.speed_range),
    );
    if !figures {
        sweep(
            "speed",
            plan.speed_range,
            &[
                "rotor.mass=1.42",
                "analysis.lyapunov=false",
                "analysis.zero_one=false",
                "analysis.envelope=false",
            ],
        )?;
    } else {
        sweep("speed", plan.speed_range, &["rotor.mass=1.42"])?;
    }
    let (fig3, fig4) = if figures {
        (plan.fig3_masses, plan.fig4_speeds)
    } else {
        (&[][..], &[][..])
    };
    let mut runs: Vec<(PathBuf, Vec<String>)> = Vec::new();
    for m in plan.mass_details.iter().chain(fig3) {
        runs.push((
            detail_dir(root, "mass", *m),
            vec![format!("rotor.mass={m}"), "speed.rpm=2500".into()],
        ));
    }
    for n in plan.speed_details {
        runs.push((
            detail_dir(root, "speed", *n),
            vec![format!("speed.rpm={n}"), "rotor.mass=1.42".into()],
        ));
    }
    for n in fig4 {
        runs.push((
            root.join("details").join(format!("fig4-{n}")),
            vec![format!("speed.rpm={n}"), "rotor.mass=1.5".into()],
        ));
    }
    // a mass of Fig. 3 that is also a detail point of Figs. 8–9 is one run (one directory)
    let mut seen = std::collections::HashSet::new();
    runs.retain(|(dir, _)| seen.insert(dir.clone()));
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
    say(quiet, &format!("[{name}] {} detail runs", runs.len()));
    // the time series of a long detail run is kept at a quarter of the solver rate (7.5 kHz,
    // ≥ 25 samples per period of the contact resonance) for the figures
    // (the study draws no figures: its claims read analysis.json, which the analysis computes
    // from every solver step whatever the decimation, so with --keep it writes a sparse series)
    let decimate = if figures {
        (plan.detail_duration / plan.duration)
            .round()
            .clamp(1.0, 4.0) as u64
    } else {
        STUDY_DECIMATION
    };
    // the runs still to do, in blocks simulated together in SIMD lanes (an even share of the
    // blocks per core, at most a lane group each); each run writes only its own directory and
    // its own figures, and a block's runs are committed together
    let todo: Vec<(PathBuf, Vec<String>)> = runs
        .into_iter()
        .filter(|(dir, _)| {
            let own_figures = figures_of(dir);
            let complete = dir.join("analysis.json").exists()
                && own_figures.iter().all(|(_, target)| target.exists())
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
        for (dir, set) in block {
            let mut args = case_args(set.clone());
            args.set.push(detail_duration.clone());
            args.set.extend(no_envelope.iter().map(|s| s.to_string()));
            let files = crate::simulate_cmd::RunFiles {
                decimate,
                timeseries: outputs.timeseries,
                write_series: outputs.keep,
                analyse: true,
                analysis_tables: outputs.keep,
                series_in_memory: !figures_of(dir).is_empty(),
            };
            batch.push((crate::args::resolve_case(&args)?, dir.clone(), files));
        }
        for ((dir, _), run) in block.iter().zip(crate::simulate_cmd::run_all_into(batch)) {
            let run = run?;
            let analysis = run.analysis.as_ref().expect("detail runs are analysed");
            let memory = crate::plot_cmd::RunInMemory {
                series: &run.series,
                analysis,
            };
            for (figure, target) in &figures_of(dir) {
                draw_into(*figure, target, |req| {
                    crate::plot_cmd::plot_run_with(dir, req, Some(&memory))
                })?;
            }
        }
        Ok::<(), CliError>(())
    })?;
    remove_empty_figure_dirs(todo.iter().map(|(dir, _)| dir.as_path()));
    Ok(())
}

/// Draws `figure` as PNG with `draw` (into its run's or sweep's `figures/`) and moves it to
/// `target` — moved, not copied: one full-resolution file per figure. The `figures/` it leaves
/// empty is removed by [`remove_empty_figure_dirs`] once every figure drawing into it is done
/// (figures of one sweep are drawn in parallel: removing it here could pull it from under
/// another one's write).
fn draw_into(
    figure: Figure,
    target: &Path,
    draw: impl FnOnce(&PlotRequest) -> Result<Vec<PathBuf>, CliError>,
) -> Result<(), CliError> {
    let req = PlotRequest {
        figures: vec![figure],
        formats: vec![Format::Png],
        ..Default::default()
    };
    let drawn = draw(&req)?;
    std::fs::rename(&drawn[0], target)
        .map_err(|e| CliError::Other(format!("{}: {e}", target.display())))?;
    rotorbear_plot::move_thumbnail(&drawn[0], target);
    Ok(())
}

/// Removes the `figures/` of each of `dirs` where [`draw_into`] left it empty.
fn remove_empty_figure_dirs<'a>(dirs: impl IntoIterator<Item = &'a Path>) {
    for d in dirs {
        // not empty (a figure the user drew there) or absent: left as it is
        let _ = std::fs::remove_dir(d.join("figures"));
    }
}

/// (figure file in the report, source directory, figure) for one variant.
fn figure_plan(root: &Path, plan: &Plan) -> Vec<(String, PathBuf, Figure)> {
    let mut v = Vec::new();
    for m in plan.fig3_masses {
        v.push((
            format!("fig03-timeseries-mass-{m}kg"),
            detail_dir(root, "mass", *m),
            Figure::Timeseries,
        ));
    }
    for n in plan.fig4_speeds {
        v.push((
            format!("fig04-timeseries-1.5kg-{n}rpm"),
            root.join("details").join(format!("fig4-{n}")),
            Figure::Timeseries,
        ));
    }
    let mass = root.join("mass");
    v.push((
        "fig05-waterfall-mass".into(),
        mass.clone(),
        Figure::Waterfall,
    ));
    v.push((
        "fig05-waterfall-heatmap-mass".into(),
        mass.clone(),
        Figure::WaterfallHeatmap,
    ));
    v.push((
        "fig06-peak-to-peak-mass".into(),
        mass.clone(),
        Figure::PeakToPeak,
    ));
    v.push((
        "fig07-bifurcation-mass".into(),
        mass.clone(),
        Figure::Bifurcation,
    ));
    for (i, m) in plan.mass_details.iter().enumerate() {
        let fig = if i < 5 { "fig08" } else { "fig09" };
        v.push((
            format!("{fig}-panel-mass-{m}kg"),
            detail_dir(root, "mass", *m),
            Figure::Panel,
        ));
    }
    let speed = root.join("speed");
    v.push((
        "fig10-waterfall-speed".into(),
        speed.clone(),
        Figure::Waterfall,
    ));
    v.push((
        "fig10-waterfall-heatmap-speed".into(),
        speed.clone(),
        Figure::WaterfallHeatmap,
    ));
    v.push((
        "fig11-peak-to-peak-speed".into(),
        speed.clone(),
        Figure::PeakToPeak,
    ));
    v.push((
        "fig12-bifurcation-speed".into(),
        speed.clone(),
        Figure::Bifurcation,
    ));
    for (i, n) in plan.speed_details.iter().enumerate() {
        let fig = match i {
            0..=4 => "fig13",
            5..=9 => "fig14",
            _ => "fig15",
        };
        v.push((
            format!("{fig}-panel-speed-{n}rpm"),
            detail_dir(root, "speed", *n),
            Figure::Panel,
        ));
    }
    v.push((
        "fig16a-elastoplastic-balls-mass".into(),
        mass,
        Figure::ElastoplasticBalls,
    ));
    v.push((
        "fig16b-elastoplastic-balls-speed".into(),
        speed,
        Figure::ElastoplasticBalls,
    ));
    v
}

fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= c.len() {
                s.push(T[(n >> shift & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Widest thumbnail embedded in report.html (px; the page is 1100 px wide): figures are
/// shrunk by the smallest integer factor that fits, the full-resolution PNG is one click away.
const THUMBNAIL_WIDTH: u32 = 1100;

/// Removes a variant's bulky intermediates once the report is written (no `--keep`): the
/// detail runs' time series, spectra and sections, and the sweeps' CSV companion tables
/// (their Parquet copies stay). What the report and the claims read stays: every run's
/// summary.json and analysis.json, each sweep's points table and sweep.json.
fn clean_variant(root: &Path) -> Result<(), CliError> {
    let remove = |p: PathBuf| -> Result<(), CliError> {
        match std::fs::remove_file(&p) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(CliError::Other(format!("{}: {e}", p.display())))
            }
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

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

pub fn reproduce(a: ReproduceArgs) -> Result<(), CliError> {
    crate::assumptions::check_variant_names(&a.assumption_variants)?;
    let started = std::time::Instant::now();
    // the report embeds a thumbnail of every figure this run draws: made from the rendered
    // pixels as it draws them (figures left from an earlier run are decoded)
    rotorbear_plot::keep_thumbnails(Some(THUMBNAIL_WIDTH));
    let result = reproduce_in(a, started);
    rotorbear_plot::keep_thumbnails(None);
    result
}

fn reproduce_in(a: ReproduceArgs, started: std::time::Instant) -> Result<(), CliError> {
    let plan = if a.quick { &QUICK } else { &FULL };
    let out = a.out.clone();
    let mut base = rotorbear::case::Case::builtin("paper-6804")?;
    for kv in &a.set {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("--set {kv}: expected KEY=VALUE")))?;
        base.set(k.trim(), v.trim())?;
    }
    base.validate()?;
    let mut damped = base.clone();
    damped.set("rotor.damping", &format!("{:?}", a.damping))?;
    damped.validate()?;
    let variants = [("paper", base.clone()), ("damped", damped)];
    // nothing is written before the cases are known to be valid
    let figure_dir = out.join("figures");
    std::fs::create_dir_all(&figure_dir)
        .map_err(|e| CliError::Other(format!("{}: {e}", out.display())))?;
    let outputs = RunOutputs {
        timeseries: if a.csv {
            TimeseriesArg::Csv
        } else {
            TimeseriesArg::Parquet
        },
        figures: Some(&figure_dir),
        keep: a.keep,
    };
    for (name, case) in &variants {
        let root = out.join(name);
        std::fs::create_dir_all(&root)
            .map_err(|e| CliError::Other(format!("{}: {e}", root.display())))?;
        let file = root.join("case.toml");
        std::fs::write(&file, case.to_toml())
            .map_err(|e| CliError::Other(format!("{}: {e}", file.display())))?;
        run_variant(name, &file, &root, plan, outputs, a.quiet)?;
    }
    let grids = if a.quick { "quick" } else { "full" };
    if a.assumptions {
        crate::assumptions::run_study(
            &base,
            &out,
            plan,
            grids,
            &a.assumption_variants,
            a.keep,
            a.quiet,
        )?;
    }
    say(a.quiet, "figures");
    // every figure reads its own inputs and writes its own file: drawn in parallel, listed
    // in plan order; the detail runs drew theirs (from memory) when they ran
    let jobs: Vec<(String, PathBuf, Figure)> = variants
        .iter()
        .flat_map(|(name, _)| {
            figure_plan(&out.join(name), plan)
                .into_iter()
                .map(move |(file, dir, fig)| (format!("{file}-{name}.png"), dir, fig))
        })
        .collect();
    let drawn: Vec<Result<(), CliError>> = jobs
        .par_iter()
        .map(|(file, dir, fig)| {
            if is_detail_figure(*fig) {
                return Ok(());
            }
            draw_into(*fig, &out.join("figures").join(file), |r| plot_dir(dir, r))
        })
        .collect();
    remove_empty_figure_dirs(
        jobs.iter()
            .filter(|(_, _, fig)| !is_detail_figure(*fig))
            .map(|(_, dir, _)| dir.as_path()),
    );
    let mut figures: Vec<String> = Vec::new();
    for (r, (file, _, _)) in drawn.into_iter().zip(&jobs) {
        r?;
        figures.push(file.clone());
    }
    say(a.quiet, "report");
    let paper_claims = claims(&out.join("paper"))?;
    let damped_claims = claims(&out.join("damped"))?;
    // The study's best variant, once it has run with these grids, is the third column.
    let study = crate::assumptions::read_study(&out, grids)?;
    let best = match study.as_ref().and_then(|rows| rows.first()) {
        Some(r) => {
            let c = claims(&crate::assumptions::variant_root(&out, r.name()))?;
            Some((r.name().to_string(), c))
        }
        None => None,
    };
    let mut rows: Vec<Claim> = paper_claims
        .into_iter()
        .zip(damped_claims)
        .map(|(p, d)| Claim {
            claim: p.0,
            paper: p.1,
            values: vec![(p.2, p.3), (d.2, d.3)],
        })
        .collect();
    if let Some((_, c)) = &best {
        for (r, b) in rows.iter_mut().zip(c) {
            r.values.push((b.2.clone(), b.3));
        }
    }
    let agree = |k: usize| rows.iter().filter(|r| r.values[k].1).count();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# rotorbear reproduction of the hybrid polymer ball bearing study\n"
    );
    let _ = writeln!(
        md,
        "{} grids (mass {}, speed {}), {} s per sweep run and {} s per detail run (the motion claims are judged on the detail runs, whose steady window is long enough for the classifier to settle or to say it cannot); generated by rotorbear {} in {:.0} s.\n",
        if a.quick { "Quick (coarse)" } else { "Full" },
        plan.mass_range,
        plan.speed_range,
        plan.duration,
        plan.detail_duration,
        env!("CARGO_PKG_VERSION"),
        started.elapsed().as_secs_f64()
    );
    let _ = writeln!(
        md,
        "## The case and the assumptions the paper leaves open\n"
    );
    let _ = writeln!(md, "Built-in case `paper-6804` (Table 1: 11 steel balls of 3.465 mm, polymer races E = 2.5 GPa, ν = 0.46, pitch diameter 26 mm, e_u = 1e-7 m, RK4 at dt = 1/30000 s, x₀ = 1e-9 m).\n");
    let _ = writeln!(
        md,
        "| open point | paper | this reproduction |\n| --- | --- | --- |"
    );
    let _ = writeln!(md, "| yield stress S_y | not given | {:.1} MPa, calibrated to the onset mass 1.46 kg (`rotorbear calibrate --target onset-mass=1.46 --at speed.rpm=2500`) |", base.contact.yield_stress / 1e6);
    let _ = writeln!(md, "| damping | none | none in the `paper` variant; {} N·s/m (≈3 % of critical at the contact resonance) in the `damped` variant |", a.damping);
    let _ = writeln!(md, "| cage speed γ | \"taken as zero\" | γ = d_b/d_m = 0.133, which gives the paper's own 198 Hz ball-pass line |");
    let _ = writeln!(md, "| Q > 400 | A = A'/0.71, no force | mean pressure 2.9 S_y of Eq. 9 (not reached: Q ≤ E'/S_y ≈ 24) |");
    let _ = writeln!(
        md,
        "| inner/outer split | δ = δ_i + δ_o; Q “from Eq. 1 for the … displacement” | contact.deflection_sharing = `{}`: {}; the other reading is one factor of the assumption study (`reproduce --assumptions`) |",
        base.contact.deflection_sharing.label(),
        match base.contact.deflection_sharing {
            rotorbear::case::DeflectionSharing::Split => "identical sphere-on-flat contacts, δ/2 each",
            rotorbear::case::DeflectionSharing::Whole => "the whole δ on one sphere-on-flat contact",
        }
    );
    let _ = writeln!(
        md,
        "| steady state | not stated | last {} % of each run |\n",
        base.analysis.steady_fraction * 100.0
    );
    let _ = writeln!(md, "## Claims of Section 3\n");
    let _ = writeln!(
        md,
        "The `paper` column is the model as the paper states it (undamped); the `damped` column is the same study once the free vibration of the initial drop can decay. {} of {} claims agree undamped, {} damped. Differences are reported as found, not tuned away.\n",
        agree(0),
        rows.len(),
        agree(1)
    );
    if let Some((name, _)) = &best {
        let _ = writeln!(
            md,
            "The third column is the best-matching variant of the assumption study below, `{name}` (its own calibrated S_y): {} of {} claims agree.\n",
            agree(2),
            rows.len()
        );
    }
    let third = if let Some((name, _)) = &best {
        format!(" rotorbear (best variant `{name}`) | verdict |")
    } else {
        String::new()
    };
    let _ = writeln!(
        md,
        "| claim | paper | rotorbear (paper model) | verdict | rotorbear (damped) | verdict |{third}\n| --- | --- | --- | --- | --- | --- |{}",
        if best.is_some() { " --- | --- |" } else { "" }
    );
    for r in &rows {
        let mut line = format!("| {} | {} |", r.claim, r.paper);
        for (v, ok) in &r.values {
            let _ = write!(line, " {} | {} |", v, verdict(*ok));
        }
        let _ = writeln!(md, "{line}");
    }
    let _ = writeln!(md, "\n## Which conclusions survive damping\n");
    let survive: Vec<&Claim> = rows
        .iter()
        .filter(|r| r.values[0].1 && r.values[1].1)
        .collect();
    let lost: Vec<&Claim> = rows
        .iter()
        .filter(|r| r.values[0].1 && !r.values[1].1)
        .collect();
    let _ = writeln!(
        md,
        "Of the claims the undamped model reproduces, {} still hold with damping and {} do not.\n",
        survive.len(),
        lost.len()
    );
    for r in &lost {
        let _ = writeln!(
            md,
            "- lost with damping: {} (paper {}, damped {})",
            r.claim, r.paper, r.values[1].0
        );
    }
    if let (Some(study), Some((_, c))) = (&study, &best) {
        let _ = writeln!(md);
        md.push_str(&crate::assumptions::section(study, c));
    }
    let _ = writeln!(md, "\n## Figures\n");
    for f in &figures {
        let _ = writeln!(md, "![{f}](figures/{f})\n");
    }
    let write = |name: &str, text: &str| -> Result<(), CliError> {
        let p = out.join(name);
        let tmp = out.join(format!(".{name}.partial"));
        std::fs::write(&tmp, text)
            .map_err(|e| CliError::Other(format!("{}: {e}", tmp.display())))?;
        std::fs::rename(&tmp, &p).map_err(|e| CliError::Other(format!("{}: {e}", p.display())))
    };
    write("report.md", &md)?;
    // HTML: the same content, figures inlined so the page opens offline.
    let mut html = String::from("<!doctype html><html><head><meta charset=\"utf-8\"><title>rotorbear reproduction</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 6px;font-size:90%}.agrees{background:#dff0d8}.differs{background:#f8d7da}img{max-width:100%;border:1px solid #ddd;margin:6px 0}</style></head><body>\n");
    let figure_src = |line: &str| -> Option<String> {
        line.strip_prefix("![")
            .and_then(|l| l.split_once("]("))
            .map(|(_, s)| s.trim_end_matches(')').to_string())
    };
    // each figure's thumbnail (decode, box filter, encode) on its own: in parallel, used in
    // the page's order
    let sources: Vec<String> = md.lines().filter_map(figure_src).collect();
    let thumbnails: Vec<Result<String, CliError>> = sources
        .par_iter()
        .map(|src| {
            let path = out.join(src);
            // the one kept when this run drew the figure, else made from the file
            if let Some(thumb) = rotorbear_plot::take_thumbnail(&path, THUMBNAIL_WIDTH) {
                return Ok(base64(&thumb));
            }
            let bytes = std::fs::read(&path).map_err(|e| CliError::Other(format!("{src}: {e}")))?;
            let thumb = rotorbear_plot::png_thumbnail(&bytes, THUMBNAIL_WIDTH, &path)
                .map_err(CliError::Plot)?;
            Ok(base64(&thumb))
        })
        .collect();
    let mut thumbnails = thumbnails.into_iter();
    let mut in_table = false;
    for line in md.lines() {
        if let Some(src) = figure_src(line) {
            let thumb = thumbnails.next().expect("one thumbnail per figure line")?;
            let _ = writeln!(html, "<figure><a href=\"{src}\"><img alt=\"{src}\" src=\"data:image/png;base64,{thumb}\"></a><figcaption>{} (click for full resolution)</figcaption></figure>", html_escape(&src));
            continue;
        }
        if line.starts_with('|') {
            if line.contains("| --- ") {
                continue;
            }
            let tag = if in_table { "td" } else { "th" };
            if !in_table {
                html.push_str("<table>\n");
                in_table = true;
            }
            html.push_str("<tr>");
            for cell in line.trim_matches('|').split(" | ") {
                let c = cell.trim();
                let class = if c == "agrees" || c == "differs" {
                    format!(" class=\"{c}\"")
                } else {
                    String::new()
                };
                let _ = write!(
                    html,
                    "<{tag}{class}>{}</{tag}>",
                    html_escape(c).replace('`', "")
                );
            }
            html.push_str("</tr>\n");
            continue;
        }
        if in_table {
            html.push_str("</table>\n");
            in_table = false;
        }
        if let Some(h) = line.strip_prefix("## ") {
            let _ = writeln!(html, "<h2>{}</h2>", html_escape(h));
        } else if let Some(h) = line.strip_prefix("# ") {
            let _ = writeln!(html, "<h1>{}</h1>", html_escape(h));
        } else if let Some(item) = line.strip_prefix("- ") {
            let _ = writeln!(html, "<p>• {}</p>", html_escape(item));
        } else if !line.is_empty() {
            let _ = writeln!(html, "<p>{}</p>", html_escape(line).replace('`', ""));
        }
    }
    if in_table {
        html.push_str("</table>\n");
    }
    html.push_str("</body></html>\n");
    write("report.html", &html)?;
    if !a.keep {
        for (name, _) in &variants {
            clean_variant(&out.join(name))?;
        }
        if a.assumptions {
            for v in crate::assumptions::all_variants() {
                let root = crate::assumptions::variant_root(&out, &v.name());
                if root.is_dir() {
                    clean_variant(&root)?;
                }
            }
        }
    }
    if !a.quiet {
        println!(
            "{} claims: {} agree (paper model), {} agree (damped); report in {}/report.html and report.md ({:.0} s)",
            rows.len(),
            agree(0),
            agree(1),
            out.display(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in for a figure drawing: writes `name` into `dir/figures/` (creating it, as
    /// the plot writer does) and returns its path.
    fn draw_file(dir: &Path, name: &str) -> Result<Vec<PathBuf>, CliError> {
        let figures = dir.join("figures");
        std::fs::create_dir_all(&figures).unwrap();
        let f = figures.join(name);
        std::fs::write(&f, name).unwrap();
        Ok(vec![f])
    }

    /// The regression of a race seen once: `draw_into` used to remove the `figures/` it had
    /// emptied, while another figure of the same sweep, drawn in parallel, could be writing
    /// there. It must leave the directory to [`remove_empty_figure_dirs`], which runs after
    /// all drawing and removes only what is empty.
    #[test]
    fn moving_a_figure_out_leaves_its_directory_until_all_drawing_is_done() {
        let tmp = tempfile::tempdir().unwrap();
        let (sweep, other, report) = (
            tmp.path().join("sweep"),
            tmp.path().join("other"),
            tmp.path().join("report"),
        );
        std::fs::create_dir_all(&report).unwrap();
        draw_into(Figure::Bifurcation, &report.join("a.png"), |_| {
            draw_file(&sweep, "a.png")
        })
        .unwrap();
        assert_eq!(std::fs::read(report.join("a.png")).unwrap(), b"a.png");
        // emptied, still there: a figure of the same sweep drawn now writes into it
        assert!(sweep.join("figures").is_dir());
        assert_eq!(std::fs::read_dir(sweep.join("figures")).unwrap().count(), 0);
        // a directory holding a user's own figure is not emptied, nor removed
        draw_file(&other, "mine.png").unwrap();
        remove_empty_figure_dirs([sweep.as_path(), other.as_path(), report.as_path()]);
        assert!(!sweep.join("figures").exists());
        assert!(other.join("figures").join("mine.png").is_file());
        assert!(report.join("a.png").is_file());
    }

    #[test]
    fn a_failed_drawing_moves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("b.png");
        let e = draw_into(Figure::Waterfall, &target, |_| {
            Err(CliError::Other("no data".into()))
        })
        .unwrap_err();
        assert!(e.to_string().contains("no data"), "{e}");
        assert!(!target.exists());
    }
}
