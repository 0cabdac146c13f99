//! Nonlinear-dynamics analysis of a steady-state window: peaks for bifurcation diagrams,
//! peak-to-peak amplitudes, labelled spectra, Poincaré sections, the largest Lyapunov
//! exponent, the 0–1 test for chaos, and an automatic motion classification with its evidence.
//!
//! Entry points:
//! * [`analyze`] — everything for a rotor run, from the case and the samples a
//!   [`crate::simulate::Recorder`] kept from [`window_start`] on; when `analysis.lyapunov` is
//!   on it integrates the model's variational equations over the window (with the saltations
//!   of the contact-law force jumps) for the largest exponent and the SALI/GALI alignment
//!   indices, about three times the window's own cost.
//! * [`analyze_series`] — the same on any uniformly sampled `[x, ẋ, y, ẏ]` record with given
//!   clocks (test signals, stored runs), with an optional precomputed exponent and indices.
//! * [`write_poincare_csv`], [`write_spectrum_csv`], [`write_orbit_csv`] — the tables.
//!
//! Tolerances are relative to the attractor's size (per-component ranges of the window), so
//! the verdict does not change when the signal is rescaled.

// index loops read like the formulas they implement
#![allow(clippy::needless_range_loop)]

pub mod alignment;
pub mod classify;
pub mod convergence;
pub mod envelope;
mod fft_cache;
pub mod geometry;
pub mod lyapunov;
pub mod peaks;
pub mod poincare;
pub mod spectrum;
pub mod zero_one;

use crate::case::Case;
use crate::simulate::StoredSample;
use crate::{Error, Result};
use alignment::AlignmentIndices;
use classify::{ClassifySettings, ClockEvidence, Evidence};
use lyapunov::LyapunovEstimate;
use peaks::Peaks;
use poincare::SectionPoint;
use serde::{Deserialize, Serialize};
use spectrum::{Line, Spectrum};
use zero_one::{ZeroOne, ZeroOneSettings};

/// A stroboscopic clock: a name and a period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// `shaft`, `ball-pass`, …
    pub name: String,
    /// Period (s).
    pub period: f64,
}

/// Settings of [`analyze_series`] (from the case's `analysis.*` keys by
/// [`AnalysisSettings::from_case`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSettings {
    /// Forcing clocks, primary first; stroboscopic sections are taken on each.
    pub clocks: Vec<Clock>,
    /// Shaft frequency for line labels (Hz; 0: none).
    pub shaft_hz: f64,
    /// Ball-pass frequency for line labels (Hz; 0: none).
    pub ball_pass_hz: f64,
    /// Period the Lyapunov exponent is compared in (s).
    pub reference_period: f64,
    /// Period-n tolerance relative to the attractor size.
    pub period_tolerance: f64,
    /// Largest n tested.
    pub max_period: u32,
    /// Relative line threshold.
    pub line_threshold: f64,
    /// Run the 0–1 test.
    pub zero_one: bool,
    /// Classification thresholds.
    pub classify: ClassifySettings,
}

impl AnalysisSettings {
    /// Settings of a rotor case: clocks `shaft` (1/f_shaft) and `ball-pass` (1/f_bp).
    pub fn from_case(case: &Case) -> Result<Self> {
        let k = crate::bearing::Kinematics::new(&case.bearing, case.speed.rpm);
        let (fs, fb) = (k.shaft_frequency(), k.ball_pass_frequency());
        let mut clocks = Vec::new();
        if fs > 0.0 {
            clocks.push(Clock {
                name: "shaft".into(),
                period: 1.0 / fs,
            });
        }
        if fb > 0.0 {
            clocks.push(Clock {
                name: "ball-pass".into(),
                period: 1.0 / fb,
            });
        }
        let a = &case.analysis;
        Ok(AnalysisSettings {
            clocks,
            shaft_hz: fs,
            ball_pass_hz: fb,
            reference_period: if fs > 0.0 { 1.0 / fs } else { 1.0 },
            period_tolerance: a.period_tolerance,
            max_period: a.max_period,
            line_threshold: a.line_threshold,
            zero_one: a.zero_one,
            classify: ClassifySettings::default(),
        })
    }
}

/// The analysis window.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// First sample time (s).
    pub start: f64,
    /// Last sample time (s).
    pub end: f64,
    /// Samples.
    pub samples: usize,
    /// Sample spacing (s).
    pub dt: f64,
}

/// Peak-to-peak amplitudes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PeakToPeak {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
}

/// Spectrum summary for `analysis.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SpectrumSummary {
    /// Frequency resolution (Hz): 1/(`samples` · dt).
    pub resolution_hz: f64,
    /// Samples the FFT transforms: the last [`spectrum::record_len`] of the window's (the
    /// largest count ≤ the window's with prime factors 2, 3, 5 and 7 only). Absent (0) in
    /// results written before this field existed, which transformed the whole window.
    #[serde(default)]
    pub samples: usize,
    /// Window function.
    pub window: String,
    /// Lines above the threshold.
    pub line_count: usize,
    /// Share of the AC power within ±3 bins of those lines.
    pub line_power_fraction: f64,
    /// The (up to 20) largest lines, labelled.
    pub dominant_lines: Vec<Line>,
}

/// A named Poincaré section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// `shaft`, `ball-pass` or `section-vx0` (ẋ = 0, ẍ < 0).
    pub clock: String,
    /// The points.
    pub points: Vec<SectionPoint>,
}

/// Everything [`analyze`] computes; what `analysis.json` holds (the bulky section points and
/// spectrum bins are skipped there and written by the CSV writers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisReport {
    /// The window analysed.
    pub window: Window,
    /// Motion classification with its evidence.
    pub classification: classify::Classification,
    /// Largest Lyapunov exponent with its convergence history, if computed.
    pub lyapunov: Option<LyapunovEstimate>,
    /// SALI, GALI_2 and GALI_3 histories and trends, if computed.
    pub alignment: Option<AlignmentIndices>,
    /// 0–1 test, if computed.
    pub zero_one: Option<ZeroOne>,
    /// Section the 0–1 test ran on.
    pub zero_one_clock: Option<String>,
    /// Local maxima of x and y.
    pub peaks: Peaks,
    /// Peak-to-peak amplitudes.
    pub peak_to_peak: PeakToPeak,
    /// Spectrum summary.
    pub spectrum: SpectrumSummary,
    /// FTF, BPFO, BPFI, BSF, 2×BSF and their lines in the spectrum (rotor runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub characteristic: Option<envelope::DefectFrequencies>,
    /// Envelope spectrum (rotor runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope: Option<envelope::EnvelopeSummary>,
    /// Poincaré sections (not serialised; see [`write_poincare_csv`]).
    #[serde(skip)]
    pub sections: Vec<Section>,
    /// Full spectrum (not serialised; see [`write_spectrum_csv`]).
    #[serde(skip)]
    pub spectrum_bins: Spectrum,
}

pub use crate::simulate::steady_start as window_start;

/// Analyses the steady window of a rotor run.
///
/// `samples` are the run's samples from [`window_start`] on (earlier ones are dropped), on a
/// uniform grid as [`crate::simulate::Recorder`] keeps them. When `analysis.lyapunov` is on,
/// the largest exponent is computed by [`lyapunov::rotor_largest_exponent`] from the first
/// sample over the window's span (cost: two model integrations of the window).
pub fn analyze(case: &Case, samples: &[StoredSample]) -> Result<AnalysisReport> {
    analyze_inner(case, samples, case.analysis.envelope, None)
}

/// [`analyze`] without the envelope spectrum whatever `analysis.envelope` says (a sweep's
/// tables hold nothing of it): `envelope` is `None` and
/// `characteristic.envelope_skipped` says why; everything else is the same bits.
pub fn analyze_without_envelope(case: &Case, samples: &[StoredSample]) -> Result<AnalysisReport> {
    analyze_inner(case, samples, false, None)
}

/// [`analyze`] of several runs: result `i` is what `analyze(runs[i].0, runs[i].1)` returns,
/// bit for bit. The runs whose analyses integrate the variational equations (the alignment
/// indices and tangent exponent) integrate them together, consecutive runs of one
/// [`crate::ensemble::Family`] in SIMD lanes ([`crate::ensemble`]); the other analyses run
/// one after the other.
pub fn analyze_all(runs: &[(&Case, &[StoredSample])]) -> Vec<Result<AnalysisReport>> {
    runs.iter()
        .zip(alignment_all(runs))
        .map(|((case, samples), given)| analyze_inner(case, samples, case.analysis.envelope, given))
        .collect()
}

/// The alignment indices [`analyze`] would compute for each run (None where it computes none
/// by the variational equations, or fails before integrating them: it meets that error again
/// itself), integrated together, consecutive runs of one family in SIMD lanes
/// ([`crate::ensemble`]).
pub(crate) fn alignment_all(
    runs: &[(&Case, &[StoredSample])],
) -> Vec<Option<Result<AlignmentIndices>>> {
    alignment_all_kept(runs, &vec![None; runs.len()])
}

/// [`alignment_all`] of runs whose lane simulation kept what their variational equations need
/// (`kept[i]` for run i, [`crate::ensemble::run_keeping`]): those integrate only the deviation
/// vectors, from the kept window; the same results, bit for bit.
pub(crate) fn alignment_all_kept(
    runs: &[(&Case, &[StoredSample])],
    kept: &[Option<crate::ensemble::KeptWindow>],
) -> Vec<Option<Result<AlignmentIndices>>> {
    let plans: Vec<Option<TangentPlan>> = runs
        .iter()
        .map(|(case, samples)| tangent_plan(case, samples).and_then(|p| p.ok()))
        .collect();
    let tangent_runs: Vec<crate::ensemble::TangentRun> = runs
        .iter()
        .zip(&plans)
        .zip(kept)
        .filter_map(|(((case, _), plan), kept)| {
            plan.map(|plan| crate::ensemble::TangentRun {
                case,
                plan,
                kept: kept.clone(),
            })
        })
        .collect();
    let mut computed = crate::ensemble::alignment(&tangent_runs).into_iter();
    plans
        .iter()
        .map(|plan| plan.map(|_| computed.next().expect("one result per plan")))
        .collect()
}

/// [`analyze_without_envelope`] with the alignment indices already computed by the caller
/// (the SIMD lanes integrate several points' variational equations at once,
/// [`crate::ensemble`]): `indices` must be what [`tangent_plan`]'s plan gives, or its error;
/// None computes them here as [`analyze`] does.
pub(crate) fn analyze_without_envelope_given(
    case: &Case,
    samples: &[StoredSample],
    indices: Option<Result<AlignmentIndices>>,
) -> Result<AnalysisReport> {
    analyze_inner(case, samples, false, indices)
}

fn analyze_inner(
    case: &Case,
    samples: &[StoredSample],
    with_envelope: bool,
    given: Option<Result<AlignmentIndices>>,
) -> Result<AnalysisReport> {
    case.validate()?;
    let samples = steady_window(case, samples);
    let settings = AnalysisSettings::from_case(case)?;
    let (lyap, indices) = if case.analysis.lyapunov && samples.len() >= 2 {
        let span = samples[samples.len() - 1].t - samples[0].t;
        let scale = state_ranges(samples);
        let s0 = samples[0];
        match effective_lyapunov_method(case) {
            crate::case::LyapunovMethod::Tangent => {
                let ind = match given {
                    Some(indices) => indices?,
                    None => rotor_alignment_indices(case, s0.state, s0.t, scale, span)?,
                };
                (Some(ind.lyapunov.clone()), Some(ind))
            }
            crate::case::LyapunovMethod::TwoTrajectory => (
                Some(lyapunov::rotor_largest_exponent(
                    case,
                    s0.state,
                    s0.t,
                    scale,
                    lyapunov::RotorLyapunovSettings {
                        duration: span,
                        interval: case.analysis.lyapunov_interval,
                        perturbation: case.analysis.lyapunov_perturbation,
                        transient_fraction: 0.1,
                    },
                    // an RK4 run's own samples are the reference trajectory when they lie on
                    // the step grid
                    (case.solver.method == crate::case::SolverMethod::Rk4
                        && uniform_on_step_grid(samples, case.solver.dt))
                    .then(|| samples.iter().map(|s| s.state).collect::<Vec<_>>())
                    .as_deref(),
                )?),
                None,
            ),
        }
    } else {
        (None, None)
    };
    let mut report = analyze_series(samples, &settings, lyap, indices)?;
    // the envelope spectrum of the same record as the spectrum's
    let record = &samples[samples.len() - report.spectrum.samples..];
    let x: Vec<f64> = record.iter().map(|s| s.state[0]).collect();
    let y: Vec<f64> = record.iter().map(|s| s.state[2]).collect();
    let (characteristic, env) = envelope::for_case(case, &report, &x, &y, with_envelope);
    report.characteristic = Some(characteristic);
    report.envelope = env;
    Ok(report)
}

/// The samples of `samples` from [`window_start`] on.
fn steady_window<'s>(case: &Case, samples: &'s [StoredSample]) -> &'s [StoredSample] {
    let tol = 1e-9 * case.solver.dt;
    let first = samples.partition_point(|s| s.t < window_start(case) - tol);
    &samples[first..]
}

/// The exponent method [`analyze`] takes: the variational equations follow the loading curve
/// only, so with unloading histories or dented races, and with bearing faults (whose
/// interference changes they do not follow), the two-trajectory method (its `method` field
/// says so) replaces the tangent one.
fn effective_lyapunov_method(case: &Case) -> crate::case::LyapunovMethod {
    if case.contact.unloading || case.contact.race_memory || case.bearing.has_faults() {
        crate::case::LyapunovMethod::TwoTrajectory
    } else {
        case.analysis.lyapunov_method
    }
}

/// What [`analyze`] integrates for a run's alignment indices by the variational equations:
/// the start of the steady window, the metric and the renormalisation schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TangentPlan {
    /// Time of the first window sample (s): `grid_origin + first_step·settings.step`.
    pub start_time: f64,
    /// Start of the step grid the window lies on (s): 0, the start of every simulation, when
    /// the first window sample is one of its steps; else `start_time`.
    pub grid_origin: f64,
    /// Steps of `settings.step` from `grid_origin` to `start_time`.
    pub first_step: u64,
    /// State there.
    pub start_state: [f64; 4],
    /// Size of the motion per state component ([`isotropic_metric`]).
    pub metric: [f64; 4],
    /// RK4 step and renormalisation schedule.
    pub settings: alignment::FlowIndexSettings,
}

/// The plan of the alignment indices [`analyze`] computes from a run's `samples` (all of
/// them or the steady window), or None when it computes none or takes the two-trajectory
/// exponent; an error where [`analyze`] would fail before integrating (too short a window,
/// an equilibrium).
pub(crate) fn tangent_plan(case: &Case, samples: &[StoredSample]) -> Option<Result<TangentPlan>> {
    let samples = steady_window(case, samples);
    if !(case.analysis.lyapunov
        && samples.len() >= 2
        && effective_lyapunov_method(case) == crate::case::LyapunovMethod::Tangent)
    {
        return None;
    }
    let span = samples[samples.len() - 1].t - samples[0].t;
    let s0 = samples[0];
    Some(plan_alignment(
        case,
        s0.state,
        s0.t,
        state_ranges(samples),
        span,
    ))
}

/// The step of the first sample that a `Recorder::new(window_start(case), 1)` of a run of
/// `case` keeps (the first step at or after the window start), when [`analyze`] of that
/// run's samples would integrate the variational equations from it; None when it integrates
/// none. A simulation in lanes keeps what they need from there on
/// ([`crate::ensemble::run_keeping`]); the plan made from the samples decides whether it is
/// used ([`TangentPlan`]'s `first_step` must be this step).
pub(crate) fn tangent_first_step(case: &Case) -> Option<u64> {
    if !(case.analysis.lyapunov
        && effective_lyapunov_method(case) == crate::case::LyapunovMethod::Tangent)
    {
        return None;
    }
    let (start, dt) = (window_start(case), case.solver.dt);
    if !(start.is_finite() && dt > 0.0) {
        return None;
    }
    let mut n = (start / dt).floor().max(0.0) as u64;
    while n > 0 && (n - 1) as f64 * dt >= start {
        n -= 1;
    }
    while (n as f64 * dt) < start {
        n += 1;
    }
    Some(n)
}

/// Metric of the deviation vectors: one scale for both displacements and one for both
/// velocities (the larger ranges), so the norm is isotropic in the bearing plane.
fn isotropic_metric(scale: [f64; 4]) -> [f64; 4] {
    let (p, v) = (scale[0].max(scale[2]), scale[1].max(scale[3]));
    [p, v, p, v]
}

/// SALI/GALI and the tangent largest exponent of the rotor model of `case` from
/// `(start_time, start_state)` over `span` seconds, RK4 at the case's `solver.dt`, renormalised
/// every `analysis.lyapunov_interval`, the first 10 % of the intervals excluded from the
/// exponent's average.
pub fn rotor_alignment_indices(
    case: &Case,
    start_state: [f64; 4],
    start_time: f64,
    scale: [f64; 4],
    span: f64,
) -> Result<AlignmentIndices> {
    let plan = plan_alignment(case, start_state, start_time, scale, span)?;
    run_tangent_plan(case, &plan)
}

/// The [`TangentPlan`] of [`rotor_alignment_indices`].
fn plan_alignment(
    case: &Case,
    start_state: [f64; 4],
    start_time: f64,
    scale: [f64; 4],
    span: f64,
) -> Result<TangentPlan> {
    let dt = case.solver.dt;
    let steps = ((case.analysis.lyapunov_interval / dt).round() as u64).max(1);
    let intervals = (span / (steps as f64 * dt)).floor() as usize;
    let transient = (0.1 * intervals as f64).round() as usize;
    if intervals < transient + 16 {
        return Err(lyapunov::too_few_intervals(
            case.analysis.lyapunov_interval,
            span,
            intervals,
            0.1,
            16,
            dt,
        ));
    }
    let metric = isotropic_metric(scale);
    if !metric.iter().any(|m| *m > 0.0) {
        return Err(Error::Analysis(
            "alignment indices: the motion has zero size (an equilibrium)".into(),
        ));
    }
    let (grid_origin, first_step) = step_grid_of(start_time, dt);
    Ok(TangentPlan {
        start_time,
        grid_origin,
        first_step,
        start_state,
        metric,
        settings: alignment::FlowIndexSettings {
            step: dt,
            steps_per_renormalisation: steps,
            transient_renormalisations: transient,
            renormalisations: intervals - transient,
        },
    })
}

/// Where `start_time` lies on a simulation's step grid `n·dt` (every run starts at t = 0, and
/// RK4 steps, and the samples of either method, fall at `0 + n·dt`): `(0, n)` when it is step
/// n exactly, so the variational equations walk the run's own grid (its step times and its
/// phase clock, [`alignment::flow_indices_from_step`]) and follow the sampled trajectory; else
/// a grid of its own from `start_time`, `(start_time, 0)`.
fn step_grid_of(start_time: f64, dt: f64) -> (f64, u64) {
    let n = (start_time / dt).round();
    if n >= 0.0 && n < u64::MAX as f64 && 0.0 + (n as u64) as f64 * dt == start_time {
        (0.0, n as u64)
    } else {
        (start_time, 0)
    }
}

/// Integrates `plan` with the rotor model of `case` on the scalar path.
pub(crate) fn run_tangent_plan(case: &Case, plan: &TangentPlan) -> Result<AlignmentIndices> {
    let mut model = crate::model::RotorBearing::from_case(case)?;
    alignment::flow_indices_from_step(
        &mut model,
        plan.grid_origin,
        plan.first_step,
        plan.start_state,
        plan.metric,
        plan.settings,
    )
    .map_err(|e| crate::simulate::solve_error(&model, e))
}

/// True when consecutive samples are exactly one solver step apart (RK4 runs recorded with
/// stride 1), so they can stand for the integrated trajectory.
fn uniform_on_step_grid(samples: &[StoredSample], dt: f64) -> bool {
    samples
        .windows(2)
        .all(|w| ((w[1].t - w[0].t) - dt).abs() <= 1e-9 * dt)
}

/// Range max − min of each state component over the samples.
pub fn state_ranges(samples: &[StoredSample]) -> [f64; 4] {
    // one pass, no copies: the same min/max folds as peaks::peak_to_peak on each component
    if samples.is_empty() {
        return [f64::NAN; 4];
    }
    let (lo, hi) = samples.iter().fold(
        ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]),
        |(mut lo, mut hi), s| {
            for i in 0..4 {
                lo[i] = lo[i].min(s.state[i]);
                hi[i] = hi[i].max(s.state[i]);
            }
            (lo, hi)
        },
    );
    std::array::from_fn(|i| hi[i] - lo[i])
}

/// Analyses a uniformly sampled record of `[x, ẋ, y, ẏ]` with accelerations, given the clocks,
/// an optional precomputed Lyapunov exponent (1/s) and optional alignment indices.
pub fn analyze_series(
    samples: &[StoredSample],
    settings: &AnalysisSettings,
    lyapunov: Option<LyapunovEstimate>,
    alignment: Option<AlignmentIndices>,
) -> Result<AnalysisReport> {
    let n = samples.len();
    if n < 16 {
        return Err(Error::Analysis(format!(
            "the steady window holds {n} samples; at least 16 are needed (lengthen simulation.duration or raise analysis.steady_fraction)"
        )));
    }
    let dt = (samples[n - 1].t - samples[0].t) / (n - 1) as f64;
    if let Some(w) = samples
        .windows(2)
        .find(|w| ((w[1].t - w[0].t) - dt).abs() > 1e-6 * dt)
    {
        return Err(Error::Analysis(format!(
            "samples are not uniformly spaced: step {:e} s at t = {:e} s, mean {dt:e} s",
            w[1].t - w[0].t,
            w[0].t
        )));
    }
    if let Some(s) = samples.iter().find(|s| {
        !(s.state.iter().all(|v| v.is_finite()) && s.acceleration.iter().all(|v| v.is_finite()))
    }) {
        return Err(Error::Analysis(format!(
            "non-finite sample at t = {:e} s",
            s.t
        )));
    }
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let x: Vec<f64> = samples.iter().map(|s| s.state[0]).collect();
    let y: Vec<f64> = samples.iter().map(|s| s.state[2]).collect();
    let scale = state_ranges(samples);

    let relative_fluctuation = [(0usize, &x), (2, &y)]
        .iter()
        .map(|(i, v)| {
            let mean = v.iter().sum::<f64>() / n as f64;
            let r = scale[*i];
            if r == 0.0 {
                0.0
            } else {
                r / (mean.abs() + r)
            }
        })
        .fold(0.0_f64, f64::max);

    // spectrum, of the window's last `record_len(n)` samples (an FFT-friendly length)
    let record = n - spectrum::record_len(n);
    let spec = Spectrum::of(&x[record..], &y[record..], dt)?;
    let (mut lines, line_power_fraction) = spec.lines_and_power_fraction(settings.line_threshold);
    for l in &mut lines {
        spectrum::label_line(
            l,
            settings.shaft_hz,
            settings.ball_pass_hz,
            0.25 * spec.resolution_hz,
        );
    }

    // sections
    let mut sections: Vec<Section> = settings
        .clocks
        .iter()
        .map(|c| Section {
            clock: c.name.clone(),
            points: poincare::stroboscopic(samples, c.period),
        })
        .collect();
    let hyper = Section {
        clock: "section-vx0".into(),
        points: poincare::hyperplane(samples, 1, true),
    };
    let mut clock_evidence = Vec::new();
    for (i, sec) in sections.iter().enumerate() {
        let pts: Vec<[f64; 4]> = sec.points.iter().map(|p| p.state).collect();
        let other = settings
            .clocks
            .iter()
            .enumerate()
            .find(|(j, _)| *j != i)
            .map(|(_, c)| c);
        let phases: Option<Vec<f64>> = other.map(|c| {
            sec.points
                .iter()
                .map(|p| (p.t / c.period).rem_euclid(1.0))
                .collect()
        });
        let test = poincare::period_test(
            &pts,
            phases.as_deref(),
            scale,
            settings.period_tolerance,
            settings.max_period,
        );
        clock_evidence.push(ClockEvidence {
            clock: sec.clock.clone(),
            period_s: settings.clocks[i].period,
            points: pts.len(),
            clusters: poincare::cluster_count(&pts, scale, settings.period_tolerance),
            period: test.period,
            conditioned_on: other.map(|c| c.name.clone()),
            harmonics: test.harmonics,
            residuals: test.residuals,
        });
    }
    if settings.clocks.is_empty() {
        // autonomous: the hyperplane section carries the period test
        let pts: Vec<[f64; 4]> = hyper.points.iter().map(|p| p.state).collect();
        let test = poincare::period_test(
            &pts,
            None,
            scale,
            settings.period_tolerance,
            settings.max_period,
        );
        clock_evidence.push(ClockEvidence {
            clock: hyper.clock.clone(),
            period_s: 0.0,
            points: pts.len(),
            clusters: poincare::cluster_count(&pts, scale, settings.period_tolerance),
            period: test.period,
            conditioned_on: None,
            harmonics: 0,
            residuals: test.residuals,
        });
    }

    // 0–1 test on strobe samples (the oversampling guard): the first section with enough points
    let mut notes = Vec::new();
    let (mut zero_one, mut zero_one_clock, mut zero_one_needed) = (None, None, None);
    let window_s = samples[n - 1].t - samples[0].t;
    if settings.zero_one {
        let candidates = sections.iter().chain(std::iter::once(&hyper));
        match candidates
            .clone()
            .find(|s| s.points.len() >= MIN_ZERO_ONE_POINTS)
        {
            Some(sec) => {
                let phi: Vec<f64> = sec.points.iter().map(|p| p.state[0]).collect();
                zero_one = Some(zero_one::zero_one_test(&phi, ZeroOneSettings::default())?);
                zero_one_clock = Some(sec.clock.clone());
            }
            None => {
                let densest = candidates
                    .clone()
                    .map(|s| s.points.len())
                    .max()
                    .unwrap_or(0);
                let needed =
                    (densest > 0).then(|| window_s * MIN_ZERO_ONE_POINTS as f64 / densest as f64);
                zero_one_needed = needed;
                notes.push(format!(
                    "0–1 test not run: it needs {MIN_ZERO_ONE_POINTS} section points and the window gives {}{}",
                    candidates
                        .map(|s| format!("{} {}", s.clock, s.points.len()))
                        .collect::<Vec<_>>()
                        .join(", "),
                    needed
                        .map(|w| format!("; a steady window of {w:.2} s would"))
                        .unwrap_or_default()
                ));
            }
        }
    }
    // geometry of the clock section with the most points (not needed once a section repeats)
    let periodic = clock_evidence.iter().any(|c| c.period.is_some());
    let geometry = sections
        .iter()
        .filter(|_| !periodic)
        .max_by_key(|s| s.points.len())
        .and_then(|sec| {
            let pts: Vec<[f64; 4]> = sec.points.iter().map(|p| p.state).collect();
            geometry::section_geometry(&sec.clock, &pts, scale)
        });
    let significance = lyapunov
        .as_ref()
        .and_then(|l| convergence::significance(&l.history, l.exponent));
    let evidence = Evidence {
        relative_fluctuation,
        clocks: clock_evidence,
        window: window_s,
        forcing_clocks: settings.clocks.len(),
        lyapunov_exponent: lyapunov.as_ref().map(|l| l.exponent),
        lyapunov_significance: significance,
        reference_period: lyapunov.as_ref().map(|_| settings.reference_period),
        lyapunov_per_period: lyapunov
            .as_ref()
            .map(|l| l.exponent * settings.reference_period),
        sali: alignment.as_ref().and_then(|a| a.sali_trend.clone()),
        gali3: alignment.as_ref().and_then(|a| a.gali3_trend.clone()),
        zero_one_k: zero_one.as_ref().map(|z| z.k),
        zero_one_window_needed: zero_one_needed,
        geometry,
        line_count: Some(lines.len()),
        line_power_fraction: Some(line_power_fraction),
        votes: Vec::new(),
        notes,
    };
    let classification = classify::decide(evidence, &settings.classify);
    sections.push(hyper);
    Ok(AnalysisReport {
        window: Window {
            start: samples[0].t,
            end: samples[n - 1].t,
            samples: n,
            dt,
        },
        classification,
        lyapunov,
        alignment,
        zero_one,
        zero_one_clock,
        peaks: Peaks::of(&t, &x, &y),
        peak_to_peak: PeakToPeak {
            x: scale[0],
            y: scale[2],
        },
        spectrum: SpectrumSummary {
            resolution_hz: spec.resolution_hz,
            samples: n - record,
            window: "hann".into(),
            line_count: lines.len(),
            line_power_fraction,
            dominant_lines: lines.into_iter().take(20).collect(),
        },
        characteristic: None,
        envelope: None,
        sections,
        spectrum_bins: spec,
    })
}

/// Fewest section points the 0–1 test is run on (Gottwald & Melbourne 2009 use ≥ 1000).
pub const MIN_ZERO_ONE_POINTS: usize = 1000;

fn io_err(path: &str) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_string(),
        source,
    }
}

/// Writes `poincare.csv`: `clock,index,t,x,vx,y,vy` (s, m, m/s), every section in turn.
/// `path` names the destination in errors.
pub fn write_poincare_csv(
    mut w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<()> {
    writeln!(w, "clock,index,t,x,vx,y,vy").map_err(io_err(path))?;
    for s in &report.sections {
        for p in &s.points {
            let [x, vx, y, vy] = p.state;
            writeln!(
                w,
                "{},{},{},{x:e},{vx:e},{y:e},{vy:e}",
                s.clock, p.index, p.t
            )
            .map_err(io_err(path))?;
        }
    }
    w.flush().map_err(io_err(path))
}

/// Writes `spectrum.csv`: `frequency_hz,amplitude_x,amplitude_y` (Hz, m, m).
pub fn write_spectrum_csv(
    mut w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<()> {
    writeln!(w, "frequency_hz,amplitude_x,amplitude_y").map_err(io_err(path))?;
    let s = &report.spectrum_bins;
    for ((f, ax), ay) in s.frequencies.iter().zip(&s.amplitude_x).zip(&s.amplitude_y) {
        writeln!(w, "{f},{ax:e},{ay:e}").map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))
}

/// Writes the envelope spectrum `frequency_hz,amplitude_x,amplitude_y` (m) from 0 to the pass
/// band's width — the range a demodulated envelope can carry (its content above that is the
/// band-pass's leakage). `Ok(false)` and nothing written when the report has no envelope.
pub fn write_envelope_csv(
    mut w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<bool> {
    let Some(env) = &report.envelope else {
        return Ok(false);
    };
    let top = env.band_hz[1] - env.band_hz[0];
    writeln!(w, "frequency_hz,amplitude_x,amplitude_y").map_err(io_err(path))?;
    let s = &env.bins;
    for ((f, ax), ay) in s.frequencies.iter().zip(&s.amplitude_x).zip(&s.amplitude_y) {
        if *f > top {
            break;
        }
        writeln!(w, "{f},{ax:e},{ay:e}").map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))?;
    Ok(true)
}

/// Writes orbit and phase-portrait data `t,x,vx,y,vy` (x–y orbit, x–ẋ and y–ẏ portraits),
/// every `stride`-th sample of the window.
pub fn write_orbit_csv(
    mut w: impl std::io::Write,
    samples: &[StoredSample],
    stride: usize,
    path: &str,
) -> Result<()> {
    writeln!(w, "t,x,vx,y,vy").map_err(io_err(path))?;
    for s in samples.iter().step_by(stride.max(1)) {
        let [x, vx, y, vy] = s.state;
        writeln!(w, "{},{x:e},{vx:e},{y:e},{vy:e}", s.t).map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))
}

#[cfg(test)]
mod tests;
