//! The figures of a single run's directory (`rotorbear simulate --out`).

use super::{columns, missing, num, read_csv, rpm, write, PlotRequest};
use crate::CliError;
use rotorbear::case::Case;
use rotorbear::simulate::{Summary, SUMMARY_FILE};
use rotorbear_plot::{
    self as plot, case_title, Figure, Line, PoincareSet, Spectrum, StatePoint, TimeSeries,
};
use std::path::{Path, PathBuf};

/// A run's bulky tables still in memory: `reproduce` draws its detail runs' figures from them
/// and writes the files only with `--keep`. They are the values the files would hold (the
/// writers print shortest round-trip numbers), so the figures are the same bytes.
pub(crate) struct RunInMemory<'a> {
    /// The time series the run's file would hold (every `--decimate`-th solver step).
    pub series: &'a [rotorbear::simulate::StoredSample],
    /// The analysis (its spectrum bins and section points are spectrum.csv and poincare.csv).
    pub analysis: &'a rotorbear::analysis::AnalysisReport,
}

pub(super) fn plot_run(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    plot_run_with(dir, req, None)
}

/// Where a run's figures read their data: its directory, or what it still holds in memory.
struct RunSource<'a> {
    dir: &'a Path,
    memory: Option<&'a RunInMemory<'a>>,
    /// The case of its summary.json.
    case: Case,
    /// The start of its steady window (s).
    steady_start: Option<f64>,
}

impl RunSource<'_> {
    fn timeseries(&self, f: Figure) -> Result<TimeSeries, CliError> {
        if let Some(m) = self.memory {
            let col = |k: usize| m.series.iter().map(|s| s.state[k]).collect::<Vec<f64>>();
            return Ok(TimeSeries {
                t: m.series.iter().map(|s| s.t).collect(),
                x: col(0),
                vx: col(1),
                y: col(2),
                vy: col(3),
                steady_start: self.steady_start,
            });
        }
        let (format, path) = rotorbear::timeseries::find(self.dir).ok_or_else(|| {
            missing(
                f,
                self.dir,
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
            steady_start: self.steady_start,
        })
    }

    fn poincare(&self, f: Figure) -> Result<Vec<PoincareSet>, CliError> {
        if let Some(m) = self.memory {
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
        let p = self.dir.join("poincare.csv");
        let (h, rows) = read_csv(&p)
            .ok_or_else(|| missing(f, self.dir, "poincare.csv (run `rotorbear analyze DIR`)"))?;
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
    }

    fn analysis_json(&self, f: Figure) -> Result<serde_json::Value, CliError> {
        std::fs::read_to_string(self.dir.join("analysis.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| missing(f, self.dir, "analysis.json (run `rotorbear analyze DIR`)"))
    }

    /// a `frequency_hz,amplitude_x,amplitude_y` table (spectrum.csv, envelope.csv), no lines yet
    fn spectrum_table(&self, f: Figure, name: &str, hint: &str) -> Result<Spectrum, CliError> {
        if let (Some(m), "spectrum.csv") = (self.memory, name) {
            let b = &m.analysis.spectrum_bins;
            return Ok(Spectrum {
                frequency_hz: b.frequencies.clone(),
                amplitude_x: b.amplitude_x.clone(),
                amplitude_y: b.amplitude_y.clone(),
                lines: Vec::new(),
            });
        }
        let p = self.dir.join(name);
        let (h, rows) = read_csv(&p).ok_or_else(|| missing(f, self.dir, hint))?;
        let c = columns(&h, &["frequency_hz", "amplitude_x", "amplitude_y"], f, &p)?;
        let col = |k: usize| rows.iter().map(|r| num(&r[c[k]])).collect::<Vec<f64>>();
        Ok(Spectrum {
            frequency_hz: col(0),
            amplitude_x: col(1),
            amplitude_y: col(2),
            lines: Vec::new(),
        })
    }

    fn spectrum(&self, f: Figure) -> Result<Spectrum, CliError> {
        let mut s = self.spectrum_table(
            f,
            "spectrum.csv",
            "spectrum.csv (run `rotorbear analyze DIR`)",
        )?;
        let analysis = self.analysis_json(f)?;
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
        s.lines = with_defect_frequencies(&self.case, &analysis, lines);
        Ok(s)
    }

    /// The time series of a speed ramp, and the linearised natural frequencies (x, y) in Hz
    /// whose 1X crossings its figures mark (speed-independent here; none if they cannot be found)
    fn ramp_series(
        &self,
        f: Figure,
    ) -> Result<
        (
            rotorbear::timeseries::Columns,
            Option<rotorbear::modes::Pair>,
        ),
        CliError,
    > {
        if self.memory.is_some() {
            return Err(missing(
                f,
                self.dir,
                "the time series file of a speed ramp (figures drawn from memory have no speed column)",
            ));
        }
        let (format, path) = rotorbear::timeseries::find(self.dir)
            .ok_or_else(|| missing(f, self.dir, "timeseries.parquet or timeseries.csv"))?;
        let c = rotorbear::timeseries::read(format, &path)?;
        if c.shaft_speed_rpm.is_empty() {
            return Err(missing(
                f,
                self.dir,
                "the shaft_speed_rpm column of a speed.profile = \"ramp\" run",
            ));
        }
        let modes = rotorbear::modes::linear_modes(&self.case, 8)
            .ok()
            .map(|m| m.natural_frequencies_hz);
        Ok((c, modes))
    }
}

/// One of the figures drawn from the time series alone (time history, orbit, phase).
type TimeSeriesRender = fn(&TimeSeries, &plot::FigureOptions, &Path) -> Result<(), plot::PlotError>;

/// The figures of the run in `dir`: its summary.json and analysis.json from the directory,
/// the time series, spectrum and sections from `memory` when given, else from its files.
pub(crate) fn plot_run_with(
    dir: &Path,
    req: &PlotRequest,
    memory: Option<&RunInMemory>,
) -> Result<Vec<PathBuf>, CliError> {
    let summary = {
        let path = dir.join(SUMMARY_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| CliError::io(&path, e))?;
        Summary::from_json(&text, &path).map_err(|e| CliError::Usage(e.to_string()))?
    };
    let figures = if req.figures.is_empty() {
        let mut f = Figure::SINGLE_RUN.to_vec();
        if dir.join("race.csv").exists() {
            f.push(Figure::Race);
        }
        if dir.join("envelope.csv").exists() {
            f.push(Figure::Envelope);
        }
        if summary.speed_profile.is_some() {
            f.push(Figure::RunUp);
            f.push(Figure::OrderWaterfall);
        }
        f
    } else {
        req.figures.clone()
    };
    // a NaN start (written as null) marks no steady window
    let start = summary.steady_window_start;
    let steady_start = (!start.is_nan()).then_some(start);
    let case: Case = summary.case.into_owned();
    let title = case_title(
        &case.name,
        &[
            ("M", &format!("{} kg", case.rotor.mass)),
            ("N", &rpm(&case)),
            ("c", &format!("{} N·s/m", case.rotor.damping)),
        ],
    );
    let src = RunSource {
        dir,
        memory,
        case,
        steady_start,
    };
    let mut written = Vec::new();
    for f in figures {
        let files = match f {
            Figure::Timeseries | Figure::Orbit | Figure::Phase => {
                let ts = src.timeseries(f)?;
                let render: TimeSeriesRender = match f {
                    Figure::Timeseries => |ts, o, p| plot::render_timeseries(ts, o, p),
                    Figure::Orbit => |ts, o, p| plot::render_orbit(ts, o, p),
                    _ => |ts, o, p| plot::render_phase(ts, o, p),
                };
                write(f, dir, req, &title, &|o, p| render(&ts, o, p))?
            }
            Figure::Poincare => {
                let sets = src.poincare(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_poincare(&sets, o, p))?
            }
            Figure::Spectrum => {
                let s = src.spectrum(f)?;
                write(f, dir, req, &title, &|o, p| plot::render_spectrum(&s, o, p))?
            }
            Figure::Envelope => {
                let mut s = src.spectrum_table(
                    f,
                    "envelope.csv",
                    "envelope.csv (simulate a case with bearing.defects or bearing.waviness, or with analysis.envelope_band set)",
                )?;
                s.lines = characteristic_frequency_lines(&src.analysis_json(f)?);
                write(f, dir, req, &title, &|o, p| plot::render_envelope_spectrum(&s, o, p))?
            }
            Figure::Panel => {
                let (ts, sets, s) = (src.timeseries(f)?, src.poincare(f)?, src.spectrum(f)?);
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
                let (c, modes) = src.ramp_series(f)?;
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
                let (c, modes) = src.ramp_series(f)?;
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

/// With bearing faults in the run's case (`summary.json`), the spectrum also marks FTF, BPFO,
/// BPFI, BSF and 2×BSF (`analysis.json` `characteristic.frequencies`), replacing a line of
/// the same frequency; fault-free runs keep their figures as they were.
fn with_defect_frequencies(
    case: &Case,
    analysis: &serde_json::Value,
    mut lines: Vec<Line>,
) -> Vec<Line> {
    let faulty = !case.bearing.defects.is_empty() || !case.bearing.waviness.is_empty();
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
