//! `rotorbear plot DIR`: figures from a `simulate` or `sweep` output directory.

use crate::args::PlotArgs;
use crate::CliError;
use rotorbear::case::Case;
use rotorbear::sweep::tables::Cell;
use rotorbear::sweep::Manifest;
use rotorbear_plot::{
    self as plot, case_title, Axis, Bifurcation, BifurcationPoint, ClassAt, ElastoplasticBalls,
    ElastoplasticPoint, Figure, FigureOptions, Format, Line, MotionClass, PeakToPeak,
    PeakToPeakPoint, PlotError, PoincareSet, RegimeCell, RegimeMap, Spectrum, StatePoint,
    SweepParameter, TimeSeries, Waterfall, WaterfallSlice,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Options shared by `plot`, `simulate --plot` and `sweep --plot`.
#[derive(Debug, Clone, Default)]
pub struct PlotRequest {
    /// Figures to draw; empty for the default set of the directory's kind.
    pub figures: Vec<Figure>,
    /// Formats to write.
    pub formats: Vec<Format>,
    /// Size and range overrides.
    pub options: FigureOptions,
}

impl PlotRequest {
    /// The request of `rotorbear plot`'s flags.
    pub fn from_args(a: &PlotArgs) -> Result<Self, CliError> {
        let figures = a
            .figure
            .iter()
            .map(|f| f.parse::<Figure>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(CliError::Plot)?;
        if figures.contains(&Figure::Contact) {
            return Err(CliError::Usage(
                "figure `contact` is drawn by `rotorbear contact --law L --max-interference D --out DIR`, not from a run or sweep directory".into(),
            ));
        }
        let formats = match a.format.as_str() {
            "png" => vec![Format::Png],
            "svg" => vec![Format::Svg],
            "both" => vec![Format::Png, Format::Svg],
            other => {
                return Err(CliError::Usage(format!(
                    "--format {other}: expected png, svg or both"
                )))
            }
        };
        let xlim = a
            .xlim
            .as_deref()
            .map(|s| {
                let bad =
                    || CliError::Usage(format!("--xlim {s}: expected LOW:HIGH, e.g. --xlim 0:500"));
                let (lo, hi) = s
                    .split_once(':')
                    .or_else(|| s.split_once(','))
                    .ok_or_else(bad)?;
                Ok::<_, CliError>((
                    lo.trim().parse().map_err(|_| bad())?,
                    hi.trim().parse().map_err(|_| bad())?,
                ))
            })
            .transpose()?;
        Ok(PlotRequest {
            figures,
            formats,
            options: FigureOptions {
                width: a.width,
                height: a.height,
                fmax: a.fmax,
                xlim,
                ..FigureOptions::default()
            },
        })
    }
}

pub fn plot(a: PlotArgs) -> Result<(), CliError> {
    let req = PlotRequest::from_args(&a)?;
    let written = plot_dir(&a.dir, &req)?;
    if !a.quiet {
        for p in &written {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn missing(figure: Figure, dir: &Path, what: &str) -> CliError {
    CliError::Plot(PlotError::missing(
        figure.name(),
        format!("{} in {}", what, dir.display()),
    ))
}

fn read_csv(path: &Path) -> Option<(Vec<String>, Vec<Vec<String>>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next()?.split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| {
            rotorbear::sweep::tables::split_csv(l)
                .into_iter()
                .map(rotorbear::sweep::tables::unquote)
                .collect()
        })
        .collect();
    Some((header, rows))
}

/// A sweep table `STEM.csv`, or its Parquet copy when there is no CSV (`sweep
/// --parquet-only`, `reproduce` without `--keep`): the same header and cells either way.
/// `Ok(None)` when neither exists; a Parquet file that cannot be read is an error naming it.
/// Parquet cells come typed (no float is formatted to be parsed again: that was a fifth of
/// `reproduce`'s figure stage), CSV cells as text.
type Table = (PathBuf, Vec<String>, Vec<Vec<Cell>>);
fn read_table(dir: &Path, stem: &str) -> Result<Option<Table>, CliError> {
    let csv = dir.join(format!("{stem}.csv"));
    if let Some((h, rows)) = read_csv(&csv) {
        let rows = rows
            .into_iter()
            .map(|r| r.into_iter().map(Cell::Text).collect())
            .collect();
        return Ok(Some((csv, h, rows)));
    }
    let parquet = dir.join(format!("{stem}.parquet"));
    if !parquet.exists() {
        return Ok(None);
    }
    let (h, rows) = rotorbear::sweep::tables::read_parquet_rows(&parquet)?;
    Ok(Some((parquet, h, rows)))
}

/// Column `name` of a CSV table, or the missing-data error naming it.
fn column(header: &[String], name: &str, figure: Figure, file: &Path) -> Result<usize, CliError> {
    header.iter().position(|h| h == name).ok_or_else(|| {
        CliError::Plot(PlotError::missing(
            figure.name(),
            format!("column `{name}` of {}", file.display()),
        ))
    })
}

/// Columns `names` of a CSV table, in order.
fn columns(
    header: &[String],
    names: &[&str],
    figure: Figure,
    file: &Path,
) -> Result<Vec<usize>, CliError> {
    names
        .iter()
        .map(|n| column(header, n, figure, file))
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

/// Draws the requested figures of `dir` into `dir/figures/`; returns the files written.
pub fn plot_dir(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    if dir.join("summary.json").exists() {
        plot_run(dir, req)
    } else if dir.join("sweep.json").exists() {
        plot_sweep(dir, req)
    } else {
        Err(CliError::Usage(format!(
            "{}: neither summary.json (a `rotorbear simulate --out` directory) nor sweep.json (a `rotorbear sweep --out` directory)",
            dir.display()
        )))
    }
}

fn write(
    figure: Figure,
    dir: &Path,
    req: &PlotRequest,
    title: &str,
    draw: &dyn Fn(&FigureOptions, &Path) -> Result<(), PlotError>,
) -> Result<Vec<PathBuf>, CliError> {
    let mut out = Vec::new();
    for &format in &req.formats {
        let path = dir.join("figures").join(figure.file_name(format));
        let opts = FigureOptions {
            format,
            title: Some(title.to_string()),
            ..req.options.clone()
        };
        draw(&opts, &path).map_err(CliError::Plot)?;
        out.push(path);
    }
    Ok(out)
}

fn rpm(case: &Case) -> String {
    match (case.speed.profile, case.speed.rpm_start, case.speed.rpm_end) {
        (rotorbear::case::SpeedProfile::Ramp, Some(a), Some(b)) => format!("{a} → {b} rpm"),
        _ => format!("{} rpm", case.speed.rpm),
    }
}

/// A run's bulky tables still in memory: `reproduce` draws its detail runs' figures from them
/// and writes the files only with `--keep`. They are the values the files would hold (the
/// writers print shortest round-trip numbers), so the figures are the same bytes.
pub(crate) struct RunInMemory<'a> {
    /// The time series the run's file would hold (every `--decimate`-th solver step).
    pub series: &'a [rotorbear::simulate::StoredSample],
    /// The analysis (its spectrum bins and section points are spectrum.csv and poincare.csv).
    pub analysis: &'a rotorbear::analysis::AnalysisReport,
}

fn plot_run(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    plot_run_with(dir, req, None)
}

/// The figures of the run in `dir`: its summary.json and analysis.json from the directory,
/// the time series, spectrum and sections from `memory` when given, else from its files.
pub(crate) fn plot_run_with(
    dir: &Path,
    req: &PlotRequest,
    memory: Option<&RunInMemory>,
) -> Result<Vec<PathBuf>, CliError> {
    let figures = if req.figures.is_empty() {
        let mut f = Figure::SINGLE_RUN.to_vec();
        if dir.join("race.csv").exists() {
            f.push(Figure::Race);
        }
        if dir.join("envelope.csv").exists() {
            f.push(Figure::Envelope);
        }
        if std::fs::read_to_string(dir.join("summary.json"))
            .is_ok_and(|t| t.contains("\"speed_profile\""))
        {
            f.push(Figure::RunUp);
            f.push(Figure::OrderWaterfall);
        }
        f
    } else {
        req.figures.clone()
    };
    let (case, steady_start) = {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| CliError::io(&path, e))?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| CliError::Usage(format!("{}/summary.json: {e}", dir.display())))?;
        let case: Case = serde_json::from_value(v["case"].clone()).map_err(|e| {
            CliError::Usage(format!(
                "{}/summary.json holds no valid case: {e}",
                dir.display()
            ))
        })?;
        (case, v["steady_window_start"].as_f64())
    };
    let title = case_title(
        &case.name,
        &[
            ("M", &format!("{} kg", case.rotor.mass)),
            ("N", &rpm(&case)),
            ("c", &format!("{} N·s/m", case.rotor.damping)),
        ],
    );
    let timeseries = |f: Figure| -> Result<TimeSeries, CliError> {
        if let Some(m) = memory {
            let col = |k: usize| m.series.iter().map(|s| s.state[k]).collect::<Vec<f64>>();
            return Ok(TimeSeries {
                t: m.series.iter().map(|s| s.t).collect(),
                x: col(0),
                vx: col(1),
                y: col(2),
                vy: col(3),
                steady_start,
            });
        }
        let (format, path) = rotorbear::timeseries::find(dir).ok_or_else(|| {
            missing(
                f,
                dir,
                "timeseries.parquet or timeseries.csv (re-run simulate without --summary-only)",
            )
        })?;
        let c = rotorbear::timeseries::read(format, &path)?;
        Ok(TimeSeries {
            t: c.t,
            x: c.x,
            vx: c.vx,
            y: c.y,
            vy: c.vy,
            steady_start,
        })
    };
    let poincare = |f: Figure| -> Result<Vec<PoincareSet>, CliError> {
        if let Some(m) = memory {
            return Ok(m
                .analysis
                .sections
                .iter()
                .filter(|s| !s.points.is_empty())
                .map(|s| PoincareSet {
                    clock: s.clock.clone(),
                    points: s
                        .points
                        .iter()
                        .map(|p| {
                            let [x, vx, y, vy] = p.state;
                            StatePoint { x, vx, y, vy }
                        })
                        .collect(),
                })
                .collect());
        }
        let p = dir.join("poincare.csv");
        let (h, rows) = read_csv(&p)
            .ok_or_else(|| missing(f, dir, "poincare.csv (run `rotorbear analyze DIR`)"))?;
        let c = columns(&h, &["clock", "x", "vx", "y", "vy"], f, &p)?;
        let mut sets: Vec<PoincareSet> = Vec::new();
        for r in &rows {
            let point = StatePoint {
                x: num(&r[c[1]]),
                vx: num(&r[c[2]]),
                y: num(&r[c[3]]),
                vy: num(&r[c[4]]),
            };
            match sets.iter_mut().find(|s| s.clock == r[c[0]]) {
                Some(s) => s.points.push(point),
                None => sets.push(PoincareSet {
                    clock: r[c[0]].clone(),
                    points: vec![point],
                }),
            }
        }
        Ok(sets)
    };
    let analysis_json = |f: Figure| -> Result<serde_json::Value, CliError> {
        std::fs::read_to_string(dir.join("analysis.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| missing(f, dir, "analysis.json (run `rotorbear analyze DIR`)"))
    };
    // a `frequency_hz,amplitude_x,amplitude_y` table (spectrum.csv, envelope.csv), no lines yet
    let spectrum_table = |f: Figure, name: &str, hint: &str| -> Result<Spectrum, CliError> {
        if let (Some(m), "spectrum.csv") = (memory, name) {
            let b = &m.analysis.spectrum_bins;
            return Ok(Spectrum {
                frequency_hz: b.frequencies.clone(),
                amplitude_x: b.amplitude_x.clone(),
                amplitude_y: b.amplitude_y.clone(),
                lines: Vec::new(),
            });
        }
        let p = dir.join(name);
        let (h, rows) = read_csv(&p).ok_or_else(|| missing(f, dir, hint))?;
        let c = columns(&h, &["frequency_hz", "amplitude_x", "amplitude_y"], f, &p)?;
        let col = |k: usize| rows.iter().map(|r| num(&r[c[k]])).collect::<Vec<f64>>();
        Ok(Spectrum {
            frequency_hz: col(0),
            amplitude_x: col(1),
            amplitude_y: col(2),
            lines: Vec::new(),
        })
    };
    let spectrum = |f: Figure| -> Result<Spectrum, CliError> {
        let mut s = spectrum_table(
            f,
            "spectrum.csv",
            "spectrum.csv (run `rotorbear analyze DIR`)",
        )?;
        let analysis = analysis_json(f)?;
        let lines = analysis["spectrum"]["dominant_lines"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter(|l| l["label"].as_str().is_some_and(|s| !s.is_empty()))
                    .take(8)
                    .map(|l| {
                        Line::new(
                            l["frequency_hz"].as_f64().unwrap_or(f64::NAN),
                            l["label"].as_str().unwrap_or(""),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        s.lines = with_defect_frequencies(dir, &analysis, lines);
        Ok(s)
    };
    // the time series of a speed ramp, and the linearised natural frequencies (x, y) in Hz
    // whose 1X crossings its figures mark (speed-independent here; none if they cannot be found)
    let ramp_series = |f: Figure| -> Result<_, CliError> {
        if memory.is_some() {
            return Err(missing(
                f,
                dir,
                "the time series file of a speed ramp (figures drawn from memory have no speed column)",
            ));
        }
        let (format, path) = rotorbear::timeseries::find(dir)
            .ok_or_else(|| missing(f, dir, "timeseries.parquet or timeseries.csv"))?;
        let c = rotorbear::timeseries::read(format, &path)?;
        if c.shaft_speed_rpm.is_empty() {
            return Err(missing(
                f,
                dir,
                "the shaft_speed_rpm column of a speed.profile = \"ramp\" run",
            ));
        }
        let modes = rotorbear::modes::linear_modes(&case, 8)
            .ok()
            .map(|m| m.natural_frequencies_hz);
        Ok((c, modes))
    };
    let mut written = Vec::new();
    for f in figures {
        let files = match f {
            Figure::Timeseries => {
                let ts = timeseries(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_timeseries(&ts, o, p))?
            }
            Figure::Orbit => {
                let ts = timeseries(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_orbit(&ts, o, p))?
            }
            Figure::Phase => {
                let ts = timeseries(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_phase(&ts, o, p))?
            }
            Figure::Poincare => {
                let sets = poincare(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_poincare(&sets, o, p))?
            }
            Figure::Spectrum => {
                let s = spectrum(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_spectrum(&s, o, p))?
            }
            Figure::Envelope => {
                let mut s = spectrum_table(
                    f,
                    "envelope.csv",
                    "envelope.csv (simulate a case with bearing.defects or bearing.waviness, or with analysis.envelope_band set)",
                )?;
                s.lines = characteristic_frequency_lines(&analysis_json(f)?);
                write(f, dir, req, &title, &|o, p| plot::render_envelope_spectrum(&s, o, p))?
            }
            Figure::Panel => {
                let (ts, sets, s) = (timeseries(f)?, poincare(f)?, spectrum(f)?);
                let shaft = sets
                    .iter()
                    .find(|p| p.clock == "shaft")
                    .or(sets.first())
                    .ok_or_else(|| missing(f, dir, "points in poincare.csv"))?;
                write(f, dir, req, &title, &|o, p| plot::render_panel(&ts, shaft, &s, o, p))?
            }
            Figure::Race => {
                let path = dir.join("race.csv");
                let (h, rows) = read_csv(&path).ok_or_else(|| {
                    missing(f, dir, "race.csv (simulate with contact.race_memory = true)")
                })?;
                let c = columns(&h, &["race", "angle_deg", "residual_depth_m"], f, &path)?;
                let mut profiles = plot::RaceProfiles::default();
                for r in &rows {
                    let point = (num(&r[c[1]]), num(&r[c[2]]));
                    match r[c[0]].as_str() {
                        "inner" => profiles.inner.push(point),
                        _ => profiles.outer.push(point),
                    }
                }
                write(f, dir, req, &title, &|o, p| plot::render_race_profiles(&profiles, o, p))?
            }
            Figure::RunUp => {
                let (c, modes) = ramp_series(f)?;
                let mut run_up =
                    plot::RunUp::from_series(&c.t, &c.x, &c.y, &c.shaft_speed_rpm);
                if let Some(nf) = modes {
                    run_up.critical_speeds = vec![
                        (60.0 * nf.x, "1X = f_x".to_string()),
                        (60.0 * nf.y, "1X = f_y".to_string()),
                    ];
                }
                write(f, dir, req, &title, &|o, p| plot::render_run_up(&run_up, o, p))?
            }
            Figure::OrderWaterfall => {
                let (c, modes) = ramp_series(f)?;
                let mut w = plot::OrderWaterfall::from_series(&c.t, &c.x, &c.shaft_speed_rpm);
                if let Some(nf) = modes {
                    w.natural_frequencies_hz =
                        vec![(nf.x, "f_x".to_string()), (nf.y, "f_y".to_string())];
                }
                write(f, dir, req, &title, &|o, p| plot::render_order_waterfall(&w, o, p))?
            }
            other => {
                return Err(CliError::Usage(format!(
                    "figure `{}` is drawn from a sweep directory; {} is a single run (figures here: {})",
                    other.name(),
                    dir.display(),
                    Figure::SINGLE_RUN.map(Figure::name).join(", ")
                )))
            }
        };
        written.extend(files);
    }
    Ok(written)
}

/// Display name and unit of a swept case key.
fn parameter(key: &str) -> SweepParameter {
    match key {
        "rotor.mass" => SweepParameter::rotor_mass(),
        "speed.rpm" => SweepParameter::rotational_speed(),
        "rotor.damping" => SweepParameter::new("Damping c", "N·s/m"),
        "bearing.clearance" => SweepParameter::new("Radial clearance", "m"),
        "contact.yield_stress" => SweepParameter::new("Yield stress S_y", "Pa"),
        "rotor.unbalance_eccentricity" => SweepParameter::new("Unbalance eccentricity", "m"),
        other => SweepParameter::new(other, ""),
    }
}

fn class_of(label: &str) -> MotionClass {
    label.parse().unwrap_or(MotionClass::Undetermined)
}

fn plot_sweep(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| CliError::io(&path, e))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| CliError::Usage(format!("{}/sweep.json: {e}", dir.display())))?;
    let axes = &manifest.spec.grid.axes;
    let two_d = axes.len() == 2;
    let figures = if !req.figures.is_empty() {
        req.figures.clone()
    } else if two_d {
        vec![Figure::RegimeMap]
    } else {
        Figure::SWEEP_1D.to_vec()
    };
    let case = &manifest.spec.case;
    let swept: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut fixed: Vec<(&str, String)> = Vec::new();
    if !swept.contains(&"rotor.mass") {
        fixed.push(("M", format!("{} kg", case.rotor.mass)));
    }
    if !swept.contains(&"speed.rpm") {
        fixed.push(("N", rpm(case)));
    }
    let fixed_ref: Vec<(&str, &str)> = fixed.iter().map(|(a, b)| (*a, b.as_str())).collect();
    let title = case_title(&case.name, &fixed_ref);
    let points_path = dir.join("points.csv");
    // Rows of one branch: "single" or the upward branch of a continuation.
    let keep = |branch: &str| branch == "single" || branch == "up";
    let mut written = Vec::new();
    let mut waterfall: Option<Waterfall> = None;
    for f in figures {
        let need_1d = || -> Result<(), CliError> {
            if two_d {
                Err(CliError::Usage(format!(
                    "figure `{}` needs a 1-D sweep; {} sweeps {} and {} (draw `regime-map`)",
                    f.name(),
                    dir.display(),
                    axes[0].key,
                    axes[1].key
                )))
            } else {
                Ok(())
            }
        };
        let points = || -> Result<(Vec<String>, Vec<Vec<String>>), CliError> {
            read_csv(&points_path).ok_or_else(|| {
                missing(
                    f,
                    dir,
                    "points.csv (the sweep has not finished: --resume it)",
                )
            })
        };
        let param = parameter(&axes[0].key);
        let files = match f {
            Figure::Bifurcation => {
                need_1d()?;
                let (p, h, rows) = read_table(dir, "peaks")?
                    .ok_or_else(|| missing(f, dir, "peaks.csv or peaks.parquet"))?;
                let (ci, cb, ca, cv) = (column(&h, "point", f, &p)?, column(&h, "branch", f, &p)?, column(&h, "axis", f, &p)?, column(&h, "value", f, &p)?);
                let values = &axes[0].values;
                let pts = rows
                    .iter()
                    .filter(|r| keep(&r[cb].text()))
                    .filter_map(|r| {
                        let i = r[ci].index()?;
                        Some(BifurcationPoint { parameter: *values.get(i)?, axis: r[ca].text().parse::<Axis>().ok()?, value: r[cv].number() })
                    })
                    .collect();
                let (ph, prow) = points()?;
                let (pb, pm, pk) = (column(&ph, "branch", f, &points_path)?, column(&ph, "motion", f, &points_path)?, column(&ph, &axes[0].key, f, &points_path)?);
                let classes = prow
                    .iter()
                    .filter(|r| keep(&r[pb]))
                    .map(|r| ClassAt { parameter: num(&r[pk]), class: class_of(&r[pm]) })
                    .collect();
                let b = Bifurcation { parameter: param, points: pts, classes };
                write(f, dir, req, &title, &|o, p| plot::render_bifurcation(&b, o, p))?
            }
            Figure::Waterfall | Figure::WaterfallHeatmap => {
                need_1d()?;
                // the two waterfall figures draw the same spectra: read them once
                if waterfall.is_none() {
                    let (p, h, rows) = read_table(dir, "spectra")?
                        .ok_or_else(|| missing(f, dir, "spectra.csv or spectra.parquet"))?;
                    let c = columns(&h, &["point", "branch", "frequency_hz", "amplitude_x", "amplitude_y"], f, &p)?;
                    let mut by_point: BTreeMap<usize, Spectrum> = BTreeMap::new();
                    for r in rows.iter().filter(|r| keep(&r[c[1]].text())) {
                        let Some(i) = r[c[0]].index() else { continue };
                        let s = by_point.entry(i).or_default();
                        s.frequency_hz.push(r[c[2]].number());
                        s.amplitude_x.push(r[c[3]].number());
                        s.amplitude_y.push(r[c[4]].number());
                    }
                    let values = &axes[0].values;
                    waterfall = Some(Waterfall {
                        parameter: param,
                        slices: by_point
                            .into_iter()
                            .filter_map(|(i, spectrum)| Some(WaterfallSlice { parameter: *values.get(i)?, spectrum }))
                            .collect(),
                    });
                }
                let w = waterfall.as_ref().expect("read above");
                if f == Figure::Waterfall {
                    write(f, dir, req, &title, &|o, p| plot::render_waterfall(w, o, p))?
                } else {
                    write(f, dir, req, &title, &|o, p| plot::render_waterfall_heatmap(w, o, p))?
                }
            }
            Figure::PeakToPeak => {
                need_1d()?;
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), "x_pp", "y_pp"], f, &points_path)?;
                let pp = PeakToPeak {
                    parameter: param,
                    points: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]]))
                        .map(|r| PeakToPeakPoint { parameter: num(&r[c[1]]), x: num(&r[c[2]]), y: num(&r[c[3]]) })
                        .collect(),
                };
                write(f, dir, req, &title, &|o, p| plot::render_peak_to_peak(&pp, o, p))?
            }
            Figure::ElastoplasticBalls => {
                need_1d()?;
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), "max_elastoplastic_balls"], f, &points_path)?;
                let e = ElastoplasticBalls {
                    parameter: param,
                    points: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]]))
                        .map(|r| ElastoplasticPoint { parameter: num(&r[c[1]]), balls: r[c[2]].parse().unwrap_or(0) })
                        .collect(),
                    ball_count: Some(case.bearing.ball_count),
                };
                write(f, dir, req, &title, &|o, p| plot::render_elastoplastic_balls(&e, o, p))?
            }
            Figure::RegimeMap => {
                if !two_d {
                    return Err(CliError::Usage(format!(
                        "figure `regime-map` needs a 2-D sweep; {} sweeps only {}",
                        dir.display(),
                        axes[0].key
                    )));
                }
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), axes[1].key.as_str(), "motion"], f, &points_path)?;
                let m = RegimeMap {
                    parameter_a: parameter(&axes[0].key),
                    parameter_b: parameter(&axes[1].key),
                    cells: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]]))
                        .map(|r| RegimeCell { a: num(&r[c[1]]), b: num(&r[c[2]]), class: class_of(&r[c[3]]) })
                        .collect(),
                };
                write(f, dir, req, &title, &|o, p| plot::render_regime_map(&m, o, p))?
            }
            other => {
                return Err(CliError::Usage(format!(
                    "figure `{}` is drawn from a single run (`rotorbear simulate --out`); {} is a sweep",
                    other.name(),
                    dir.display()
                )))
            }
        };
        written.extend(files);
    }
    Ok(written)
}

/// With bearing faults in the run's case (`summary.json`), the spectrum also marks FTF, BPFO,
/// BPFI, BSF and 2×BSF (`analysis.json` `characteristic.frequencies`), replacing a line of
/// the same frequency; fault-free runs keep their figures as they were.
fn with_defect_frequencies(
    dir: &Path,
    analysis: &serde_json::Value,
    mut lines: Vec<Line>,
) -> Vec<Line> {
    let faulty = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|s| {
            ["defects", "waviness"].iter().any(|k| {
                s["case"]["bearing"][k]
                    .as_array()
                    .is_some_and(|a| !a.is_empty())
            })
        });
    if !faulty {
        return lines;
    }
    for l in characteristic_frequency_lines(analysis) {
        lines.retain(|m| (m.frequency_hz - l.frequency_hz).abs() > 1e-3 * l.frequency_hz);
        lines.push(l);
    }
    lines
}

/// FTF, BPFO, BPFI, BSF and 2×BSF of `analysis.json`'s characteristic frequencies as lines.
fn characteristic_frequency_lines(analysis: &serde_json::Value) -> Vec<Line> {
    let f = &analysis["characteristic"]["frequencies"];
    [
        ("ftf_hz", "FTF"),
        ("bpfo_hz", "BPFO"),
        ("bpfi_hz", "BPFI"),
        ("bsf_hz", "BSF"),
        ("two_bsf_hz", "2×BSF"),
    ]
    .iter()
    .filter_map(|(key, label)| f[*key].as_f64().map(|hz| Line::new(hz, *label)))
    .collect()
}
