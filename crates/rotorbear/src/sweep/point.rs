//! One sweep point: simulate, analyse, and reduce to table rows.

use crate::analysis;
use crate::case::Case;
use crate::simulate::{self, Recorder};
use crate::tables::{Cell, ColumnType, Table, TableSchema};
use crate::Result;
use serde::{Deserialize, Serialize};

/// What each point keeps for the companion tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointOptions {
    /// Highest spectrum frequency kept (Hz).
    pub spectrum_fmax: f64,
    /// Spectrum bins kept per point at most; neighbouring bins are merged by their maximum so
    /// lines survive the decimation. 0 keeps none (a regime map's points, [`super::map`]).
    pub spectrum_bins: usize,
    /// Peaks of each axis kept per point at most (the last ones of the window).
    pub max_peaks: usize,
    /// Stroboscopic points of each clock kept per point at most (the last ones).
    pub max_poincare: usize,
}

impl Default for PointOptions {
    fn default() -> Self {
        PointOptions {
            spectrum_fmax: 1000.0,
            spectrum_bins: 500,
            max_peaks: 200,
            max_poincare: 200,
        }
    }
}

/// The results of one point (one row of `points`, plus its companion rows).
#[derive(Debug, Clone, Default)]
pub struct PointResult {
    /// Grid point index.
    pub point: u64,
    /// `single`, `up` or `down`.
    pub branch: String,
    /// Swept parameter values.
    pub params: Vec<f64>,
    /// Mean x over the steady window (m).
    pub x_mean: f64,
    /// Peak-to-peak x (m).
    pub x_pp: f64,
    /// Mean y (m).
    pub y_mean: f64,
    /// Peak-to-peak y (m).
    pub y_pp: f64,
    /// Most balls in elastoplastic contact at one instant of the window.
    pub max_elastoplastic_balls: u32,
    /// Largest Q in the window.
    pub max_q: f64,
    /// Motion class label (`period-1`, `quasi-periodic`, `undetermined`, …), `error` if the
    /// point failed.
    pub motion: String,
    /// Confidence of the verdict (0–1).
    pub confidence: f64,
    /// Method(s) that decided (`period-test:shaft`, `sali+lyapunov`, …; empty if undetermined).
    pub decided_by: String,
    /// n of period-n.
    pub period: Option<u32>,
    /// Clock of the period.
    pub period_clock: String,
    /// Largest Lyapunov exponent (1/s).
    pub lyapunov_exponent: f64,
    /// Its batch-means standard error (1/s).
    pub lyapunov_uncertainty: f64,
    /// SALI at the end of the window.
    pub sali: f64,
    /// 0–1 test K.
    pub k01: f64,
    /// Frequency of the largest spectral line (Hz).
    pub dominant_frequency_hz: f64,
    /// Its label.
    pub dominant_label: String,
    /// Spectral lines counted by the classifier.
    pub line_count: Option<usize>,
    /// With `--follow both`: whether the two branches differ here.
    pub branches_differ: Option<bool>,
    /// `ok`, or the error that stopped this point.
    pub status: String,
    /// State at the end [x, ẋ, y, ẏ].
    pub final_state: [f64; 4],
    /// Local maxima of x and y (axis `x`/`y`, value m).
    pub peaks: Vec<(char, f64)>,
    /// Stroboscopic points (clock, t, state).
    pub poincare: Vec<(String, f64, [f64; 4])>,
    /// Band-limited, decimated spectrum (Hz, m, m).
    pub spectrum: Vec<(f64, f64, f64)>,
    /// Largest residual depth of either race at the end (m); 0 without `contact.race_memory`
    /// (the races stay round).
    pub max_residual_depth: f64,
    /// Torus dimension of the frequency analysis (the basis size; None without one).
    pub torus_dimension: Option<usize>,
    /// Wall time (s) — in `timing` only, so the other tables stay byte-identical.
    pub wall_seconds: f64,
}

impl PointResult {
    /// Columns of `points` after `point`, `branch` and the parameters.
    pub const COLUMNS: &'static [(&'static str, ColumnType)] = &[
        ("x_mean", ColumnType::Float),
        ("x_pp", ColumnType::Float),
        ("y_mean", ColumnType::Float),
        ("y_pp", ColumnType::Float),
        ("max_elastoplastic_balls", ColumnType::Int),
        ("max_q", ColumnType::Float),
        ("motion", ColumnType::Text),
        ("confidence", ColumnType::Float),
        ("decided_by", ColumnType::Text),
        ("period", ColumnType::Float),
        ("period_clock", ColumnType::Text),
        ("lyapunov_exponent", ColumnType::Float),
        ("lyapunov_uncertainty", ColumnType::Float),
        ("sali", ColumnType::Float),
        ("k01", ColumnType::Float),
        ("dominant_frequency_hz", ColumnType::Float),
        ("dominant_label", ColumnType::Text),
        ("line_count", ColumnType::Float),
        ("branches_differ", ColumnType::Text),
        ("status", ColumnType::Text),
        ("final_x", ColumnType::Float),
        ("final_vx", ColumnType::Float),
        ("final_y", ColumnType::Float),
        ("final_vy", ColumnType::Float),
        ("max_residual_depth", ColumnType::Float),
        ("torus_dimension", ColumnType::Float),
    ];

    /// A point that could not be computed.
    pub fn failed(message: String) -> Self {
        PointResult {
            x_mean: f64::NAN,
            x_pp: f64::NAN,
            y_mean: f64::NAN,
            y_pp: f64::NAN,
            max_q: f64::NAN,
            motion: "error".into(),
            confidence: f64::NAN,
            lyapunov_exponent: f64::NAN,
            lyapunov_uncertainty: f64::NAN,
            sali: f64::NAN,
            k01: f64::NAN,
            dominant_frequency_hz: f64::NAN,
            status: message,
            final_state: [f64::NAN; 4],
            max_residual_depth: f64::NAN,
            ..Default::default()
        }
    }

    /// The final state, when the point succeeded (continuation starts from it).
    pub fn final_state_if_ok(&self) -> Option<[f64; 4]> {
        (self.status == "ok").then_some(self.final_state)
    }

    /// Whether two branches at the same point differ: another motion class or period, or a
    /// mean or peak-to-peak that differs by more than 1 % of the larger peak-to-peak.
    pub fn differs_from(&self, other: &PointResult) -> bool {
        if self.motion != other.motion || self.period != other.period {
            return true;
        }
        let scale = self
            .x_pp
            .max(other.x_pp)
            .max(self.y_pp.max(other.y_pp))
            .max(1e-300);
        let d = |a: f64, b: f64| (a - b).abs() > 0.01 * scale;
        d(self.x_mean, other.x_mean)
            || d(self.y_mean, other.y_mean)
            || d(self.x_pp, other.x_pp)
            || d(self.y_pp, other.y_pp)
    }

    /// The rows of a task's points in the sweep's `schemas` (points, peaks, poincare,
    /// spectra, timing; [`super::SweepSpec::schemas`]), typed.
    pub fn tables(rows: &[PointResult], schemas: &[TableSchema]) -> Vec<Table> {
        let mut t: Vec<Table> = schemas.iter().cloned().map(Table::new).collect();
        let text = |s: &str| Cell::Text(s.to_string());
        for r in rows {
            let key = || [Cell::Int(r.point as i64), text(&r.branch)];
            let params = r.params.iter().map(|p| Cell::float(*p));
            let opt = |v: Option<f64>| v.map_or(Cell::Null, Cell::float);
            let cells = [
                Cell::float(r.x_mean),
                Cell::float(r.x_pp),
                Cell::float(r.y_mean),
                Cell::float(r.y_pp),
                Cell::Int(i64::from(r.max_elastoplastic_balls)),
                Cell::float(r.max_q),
                text(&r.motion),
                Cell::float(r.confidence),
                text(&r.decided_by),
                opt(r.period.map(f64::from)),
                text(&r.period_clock),
                Cell::float(r.lyapunov_exponent),
                Cell::float(r.lyapunov_uncertainty),
                Cell::float(r.sali),
                Cell::float(r.k01),
                Cell::float(r.dominant_frequency_hz),
                text(&r.dominant_label),
                opt(r.line_count.map(|c| c as f64)),
                text(&r.branches_differ.map(|b| b.to_string()).unwrap_or_default()),
                text(&r.status),
                Cell::float(r.final_state[0]),
                Cell::float(r.final_state[1]),
                Cell::float(r.final_state[2]),
                Cell::float(r.final_state[3]),
                Cell::float(r.max_residual_depth),
                opt(r.torus_dimension.map(|d| d as f64)),
            ];
            t[0].push_row(key().into_iter().chain(params).chain(cells));
            let floats =
                |values: &[f64]| values.iter().map(|v| Cell::float(*v)).collect::<Vec<_>>();
            for (axis, v) in &r.peaks {
                let label = Cell::Text(axis.to_string());
                t[1].push_row(key().into_iter().chain([label]).chain(floats(&[*v])));
            }
            for (clock, time, s) in &r.poincare {
                let values = floats(&[*time, s[0], s[1], s[2], s[3]]);
                t[2].push_row(key().into_iter().chain([text(clock)]).chain(values));
            }
            for (f, ax, ay) in &r.spectrum {
                t[3].push_row(key().into_iter().chain(floats(&[*f, *ax, *ay])));
            }
            t[4].push_row(key().into_iter().chain([Cell::float(r.wall_seconds)]));
        }
        t
    }
}

fn last<T: Clone>(v: &[T], n: usize) -> &[T] {
    &v[v.len().saturating_sub(n)..]
}

/// Simulates `case` (from `start`, or its initial state) and analyses its steady window.
pub fn evaluate_point(
    case: &Case,
    start: Option<[f64; 4]>,
    options: &PointOptions,
) -> Result<PointResult> {
    let mut model = crate::model::RotorBearing::from_case(case)?;
    let mut rec = Recorder::for_run(case, analysis::window_start(case), 1);
    let report = simulate::run_model(
        case,
        &mut model,
        start.unwrap_or(case.simulation.initial_state),
        &mut rec,
    )?;
    reduce_point(case, &report, &rec.samples, options, None)
}

/// The analyses and table rows of a point that `case` simulated into `report`, with the
/// steady-window `samples` a [`Recorder`] from [`analysis::window_start`] kept; `indices` are
/// the alignment indices when the caller computed them (see
/// [`analysis::analyze_given`]).
pub(crate) fn reduce_point(
    case: &Case,
    report: &simulate::RunReport,
    samples: &[simulate::StoredSample],
    options: &PointOptions,
    indices: Option<Result<crate::analysis::alignment::AlignmentIndices>>,
) -> Result<PointResult> {
    // the envelope spectrum (4 FFTs and a bearing linearisation) reaches no table
    let a = analysis::analyze_given(case, samples, false, indices)?;
    let c = &a.classification;
    let dominant = a.spectrum.dominant_lines.first();
    let mut peaks: Vec<(char, f64)> = last(&a.peaks.x, options.max_peaks)
        .iter()
        .map(|v| ('x', *v))
        .collect();
    peaks.extend(
        last(&a.peaks.y, options.max_peaks)
            .iter()
            .map(|v| ('y', *v)),
    );
    let mut poincare = Vec::new();
    for s in a
        .sections
        .iter()
        .filter(|s| s.clock == "shaft" || s.clock == "ball-pass")
    {
        for p in last(&s.points, options.max_poincare) {
            poincare.push((s.clock.clone(), p.t, p.state));
        }
    }
    let bins = &a.spectrum_bins;
    let keep = if options.spectrum_bins == 0 {
        0
    } else {
        bins.frequencies
            .iter()
            .take_while(|f| **f <= options.spectrum_fmax)
            .count()
    };
    let group = keep.div_ceil(options.spectrum_bins.max(1)).max(1);
    let mut spectrum = Vec::new();
    let mut i = 0;
    while i < keep {
        let end = (i + group).min(keep);
        let mut best = i;
        for k in i..end {
            if bins.amplitude_x[k].max(bins.amplitude_y[k])
                > bins.amplitude_x[best].max(bins.amplitude_y[best])
            {
                best = k;
            }
        }
        let ax = bins.amplitude_x[i..end]
            .iter()
            .fold(0.0_f64, |m, v| m.max(*v));
        let ay = bins.amplitude_y[i..end]
            .iter()
            .fold(0.0_f64, |m, v| m.max(*v));
        spectrum.push((bins.frequencies[best], ax, ay));
        i = end;
    }
    Ok(PointResult {
        x_mean: report.steady.x_mean,
        x_pp: report.steady.x_pp,
        y_mean: report.steady.y_mean,
        y_pp: report.steady.y_pp,
        max_elastoplastic_balls: report.steady.max_elastoplastic_balls,
        max_q: report.steady.max_q,
        motion: c.label.clone(),
        confidence: c.confidence,
        decided_by: c.decided_by.clone(),
        period: c.period,
        period_clock: c.period_clock.clone().unwrap_or_default(),
        lyapunov_exponent: a.lyapunov.as_ref().map(|l| l.exponent).unwrap_or(f64::NAN),
        lyapunov_uncertainty: (c.evidence.lyapunov_significance.as_ref())
            .map_or(f64::NAN, |l| l.uncertainty),
        sali: (c.evidence.sali.as_ref()).map_or(f64::NAN, |t| t.final_value),
        k01: a.zero_one.as_ref().map(|z| z.k).unwrap_or(f64::NAN),
        dominant_frequency_hz: dominant.map(|l| l.frequency_hz).unwrap_or(f64::NAN),
        dominant_label: dominant.map(|l| l.label.clone()).unwrap_or_default(),
        line_count: c.evidence.line_count,
        status: "ok".into(),
        final_state: report.final_state,
        max_residual_depth: report.race.map_or(0.0, |r| r.max_residual_depth),
        torus_dimension: a.frequencies.as_ref().map(|f| f.torus_dimension),
        peaks,
        poincare,
        spectrum,
        ..Default::default()
    })
}
