//! The analysis of a rotor run: its steady window, the exponent method, and the plan of the
//! variational equations that give the alignment indices and the tangent exponent.

use super::alignment::{self, AlignmentIndices};
use super::lyapunov::{self, RenormalisationSchedule};
use super::{analyze_series, envelope, state_ranges, window_start};
use super::{AnalysisReport, AnalysisSettings};
use crate::case::{Case, LyapunovMethod, SolverMethod};
use crate::simulate::StoredSample;
use crate::{Error, Result};

/// Analyses the steady window of a rotor run.
///
/// `samples` are the run's samples from [`window_start`] on (earlier ones are dropped), on a
/// uniform grid as [`crate::simulate::Recorder`] keeps them. When `analysis.lyapunov` is on,
/// the largest exponent is computed by [`lyapunov::rotor_largest_exponent`] from the first
/// sample over the window's span (cost: two model integrations of the window).
pub fn analyze(case: &Case, samples: &[StoredSample]) -> Result<AnalysisReport> {
    analyze_given(case, samples, case.analysis.envelope, None)
}

/// [`analyze`] without the envelope spectrum whatever `analysis.envelope` says (a sweep's
/// tables hold nothing of it): `envelope` is `None` and
/// `characteristic.envelope_skipped` says why; everything else is the same bits.
pub fn analyze_without_envelope(case: &Case, samples: &[StoredSample]) -> Result<AnalysisReport> {
    analyze_given(case, samples, false, None)
}

/// [`analyze`] of `samples` with the envelope spectrum when `with_envelope` (and
/// `analysis.envelope`) asks for it, and with the alignment indices already computed by the
/// caller when `given` holds them (the SIMD lanes integrate several runs' variational
/// equations at once): `given` must be what [`tangent_plan`]'s plan gives, or its error; None
/// computes them here as [`analyze`] does. Without the envelope, `envelope` is `None` and
/// `characteristic.envelope_skipped` says why; everything else is the same bits.
pub(crate) fn analyze_given(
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
            LyapunovMethod::Tangent => {
                let ind = match given {
                    Some(indices) => indices?,
                    None => rotor_alignment_indices(case, s0.state, s0.t, scale, span)?,
                };
                (Some(ind.lyapunov.clone()), Some(ind))
            }
            LyapunovMethod::TwoTrajectory => (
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
                    (case.solver.method == SolverMethod::Rk4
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
    crate::interrupt::check()?;
    let mut report = analyze_series(samples, &settings, lyap, indices)?;
    crate::interrupt::check()?;
    // the envelope spectrum of the same record as the spectrum's
    let record = &samples[samples.len() - report.spectrum.samples..];
    let x: Vec<f64> = record.iter().map(|s| s.state[0]).collect();
    let y: Vec<f64> = record.iter().map(|s| s.state[2]).collect();
    let (characteristic, env) = envelope::for_case(case, &report, &x, &y, with_envelope);
    report.characteristic = Some(characteristic);
    report.envelope = env;
    crate::interrupt::check()?;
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
fn effective_lyapunov_method(case: &Case) -> LyapunovMethod {
    if case.contact.unloading || case.contact.race_memory || case.bearing.has_faults() {
        LyapunovMethod::TwoTrajectory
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
    pub settings: RenormalisationSchedule,
}

/// The plan of the alignment indices [`analyze`] computes from a run's `samples` (all of
/// them or the steady window), or None when it computes none or takes the two-trajectory
/// exponent; an error where [`analyze`] would fail before integrating (too short a window,
/// an equilibrium).
pub(crate) fn tangent_plan(case: &Case, samples: &[StoredSample]) -> Option<Result<TangentPlan>> {
    let samples = steady_window(case, samples);
    if !(case.analysis.lyapunov
        && samples.len() >= 2
        && effective_lyapunov_method(case) == LyapunovMethod::Tangent)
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
/// none. A simulation in lanes keeps what they need from there on (`ensemble::run_keeping`,
/// a layer above); the plan made from the samples decides whether it is used
/// ([`TangentPlan`]'s `first_step` must be this step).
pub(crate) fn tangent_first_step(case: &Case) -> Option<u64> {
    if !(case.analysis.lyapunov && effective_lyapunov_method(case) == LyapunovMethod::Tangent) {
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
    let schedule =
        RenormalisationSchedule::over_window(case.analysis.lyapunov_interval, span, dt, 0.1, 16)?;
    let metric = isotropic_metric(scale);
    if !metric.iter().any(|m| *m > 0.0) {
        return Err(Error::Equilibrium {
            analysis: "alignment indices",
        });
    }
    let (grid_origin, first_step) = step_grid_of(start_time, dt);
    Ok(TangentPlan {
        start_time,
        grid_origin,
        first_step,
        start_state,
        metric,
        settings: schedule,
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
