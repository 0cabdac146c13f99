//! Largest Lyapunov exponent.
//!
//! * [`benettin_flow`], [`benettin_map`]: the two-trajectory method with periodic
//!   renormalisation of Benettin, Galgani & Strelcyn, *Phys. Rev. A* 14 (1976) 2338 and
//!   Benettin, Galgani, Giorgilli & Strelcyn, *Meccanica* 15 (1980) 9; see also Wolf, Swift,
//!   Swinney & Vastano, *Physica D* 16 (1985) 285. A reference and a perturbed trajectory are
//!   integrated side by side; every renormalisation interval the separation d (in a norm scaled
//!   by the attractor's size per component) is measured, ln(d/d₀) accumulated, and the
//!   perturbed state pulled back to distance d₀ along the current separation. It needs only the
//!   right-hand side, so it holds for non-smooth laws (the Komvopoulos–Ye force jumps at
//!   Q = 1.78): a crossing of the jump at slightly different times enters the separation as
//!   the jump's saltation, as it should.
//! * [`tangent_flow`], [`tangent_map`]: the variational method (integrate the linearised
//!   equations `v̇ = J(t, y) v` along the trajectory and renormalise v), for smooth systems, as a
//!   cross-check.
//!
//! For a forced (non-autonomous) system only the state is perturbed, never time, so the
//! exponent is the non-autonomous one: the direction along the flow, which gives the spurious
//! zero exponent of an autonomous system, is absent (the forcing phase is the same for both
//! trajectories).

use crate::case::Case;
use crate::model::RotorBearing;
use crate::solver::mat_vec;
use crate::solver::{Integrator, OdeSystem, Rk4, SolveError, StepSink, TangentRk4, Variational};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// An estimate of the largest Lyapunov exponent with its convergence history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovEstimate {
    /// Largest exponent, per unit of time (1/s) for flows or per iteration for maps.
    pub exponent: f64,
    /// Method: `benettin` or `tangent`.
    pub method: String,
    /// Time (s) or iterations over which the exponent was averaged (after the transient).
    pub averaging_span: f64,
    /// Renormalisations averaged.
    pub renormalisations: usize,
    /// Running estimate: (time or iteration count since the start of averaging, exponent so
    /// far), at most about 200 entries, evenly spread.
    pub history: Vec<(f64, f64)>,
    /// Largest |running estimate − final| over the last half of the history, a convergence
    /// indicator in the exponent's unit.
    pub spread_last_half: f64,
}

/// When deviations are renormalised and which renormalisations an exponent averages: the
/// schedule of every exponent here, Benettin's two trajectories, the tangent vector, and the
/// deviation vectors of the alignment indices ([`super::alignment::flow_indices`]). A map's
/// schedule is one iteration per renormalisation, none of them discarded
/// ([`RenormalisationSchedule::per_iteration`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenormalisationSchedule {
    /// Fixed RK4 step (time units of the system, s for the rotor).
    pub step: f64,
    /// Steps between renormalisations (and index samples); 0 counts as 1.
    pub steps_per_renormalisation: u64,
    /// Renormalisation intervals discarded while the deviation aligns with the most unstable
    /// direction (the alignment indices are recorded throughout).
    pub transient_renormalisations: usize,
    /// Renormalisation intervals averaged.
    pub renormalisations: usize,
}

impl RenormalisationSchedule {
    /// `renormalisations` intervals of `steps_per_renormalisation` steps of `step` averaged,
    /// after `transient_renormalisations` left out.
    pub const fn new(
        step: f64,
        steps_per_renormalisation: u64,
        transient_renormalisations: usize,
        renormalisations: usize,
    ) -> Self {
        RenormalisationSchedule {
            step,
            steps_per_renormalisation,
            transient_renormalisations,
            renormalisations,
        }
    }

    /// One renormalisation per iteration of a map, `iterations` of them averaged.
    pub fn per_iteration(iterations: usize) -> Self {
        RenormalisationSchedule {
            step: 1.0,
            steps_per_renormalisation: 1,
            transient_renormalisations: 0,
            renormalisations: iterations,
        }
    }

    /// The schedule of a rotor exponent over a steady window of `span` (s) at the solver step
    /// `dt` (s): renormalised every `interval` (s, `analysis.lyapunov_interval`) rounded to
    /// whole steps, the first `transient_fraction` of the intervals not averaged. An error
    /// naming `analysis.lyapunov_interval` unless at least `extra` intervals follow the
    /// transient.
    pub(crate) fn over_window(
        interval: f64,
        span: f64,
        dt: f64,
        transient_fraction: f64,
        extra: usize,
    ) -> Result<Self> {
        let steps = ((interval / dt).round() as u64).max(1);
        let intervals = (span / (steps as f64 * dt)).floor() as usize;
        let transient = (transient_fraction * intervals as f64).round() as usize;
        if intervals < transient + extra {
            return Err(too_few_intervals(
                interval,
                span,
                intervals,
                transient_fraction,
                extra,
                dt,
            ));
        }
        Ok(RenormalisationSchedule {
            step: dt,
            steps_per_renormalisation: steps,
            transient_renormalisations: transient,
            renormalisations: intervals - transient,
        })
    }

    /// Steps per renormalisation interval (at least 1).
    pub(crate) fn steps(&self) -> u64 {
        self.steps_per_renormalisation.max(1)
    }

    /// Length of a renormalisation interval (time units of the system).
    pub(crate) fn interval(&self) -> f64 {
        self.steps() as f64 * self.step
    }

    /// Renormalisation intervals integrated: the transient and the averaged ones.
    pub(crate) fn total(&self) -> usize {
        self.transient_renormalisations + self.renormalisations
    }

    /// Time the exponent is averaged over: the averaged intervals.
    pub(crate) fn averaging_span(&self) -> f64 {
        self.renormalisations as f64 * self.interval()
    }

    /// Start of interval `k`, `t0 + k·steps·step` (its end is the start of `k + 1`).
    fn time(&self, t0: f64, k: usize) -> f64 {
        t0 + (k as u64 * self.steps()) as f64 * self.step
    }

    /// The renormaliser of every largest-exponent estimate: `interval(k)` integrates interval
    /// `k` of the schedule, renormalises the deviation and returns its growth factor over the
    /// interval; ln(growth) is averaged over the intervals past the transient. A stop request
    /// ([`crate::interrupt`]) ends it between two intervals.
    fn average_growth<E: From<Error>>(
        &self,
        mut interval: impl FnMut(usize) -> std::result::Result<f64, E>,
    ) -> std::result::Result<GrowthAverage, E> {
        let mut average = GrowthAverage::with_capacity(self.renormalisations);
        for k in 0..self.total() {
            crate::interrupt::check()?;
            let growth = interval(k)?;
            if k >= self.transient_renormalisations {
                let j = k + 1 - self.transient_renormalisations;
                average.add(growth, j as f64 * self.interval());
            }
        }
        Ok(average)
    }
}

/// The running average of ln(growth) of a deviation over its renormalisations, with its
/// history: what every largest-exponent estimate here accumulates.
#[derive(Debug, Clone, Default)]
pub(crate) struct GrowthAverage {
    sum: f64,
    count: usize,
    history: Vec<(f64, f64)>,
}

impl GrowthAverage {
    /// An empty average with room for `renormalisations` entries.
    pub(crate) fn with_capacity(renormalisations: usize) -> Self {
        GrowthAverage {
            history: Vec::with_capacity(renormalisations),
            ..GrowthAverage::default()
        }
    }

    /// Adds the growth factor of one renormalisation, `time` after averaging began.
    pub(crate) fn add(&mut self, growth: f64, time: f64) {
        self.sum += growth.ln();
        self.count += 1;
        self.history.push((time, self.sum / time));
    }

    /// The estimate by `method` averaged over `span` (NaN for an empty span).
    pub(crate) fn finish(self, method: &str, span: f64) -> LyapunovEstimate {
        let exponent = if span > 0.0 {
            self.sum / span
        } else {
            f64::NAN
        };
        let half = self.history.len() / 2;
        let spread_last_half = self.history[half..]
            .iter()
            .fold(0.0_f64, |m, (_, v)| m.max((v - exponent).abs()));
        LyapunovEstimate {
            exponent,
            method: method.to_string(),
            averaging_span: span,
            renormalisations: self.count,
            history: thin_history(&self.history),
            spread_last_half,
        }
    }
}

/// About 200 entries of `full`, evenly spread, the last one included.
pub(crate) fn thin_history(full: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let stride = (full.len() / 200).max(1);
    let mut v: Vec<(f64, f64)> = full.iter().copied().step_by(stride).collect();
    if let Some(last) = full.last() {
        if v.last() != Some(last) {
            v.push(*last);
        }
    }
    v
}

struct NoSink;
impl<const N: usize, S: OdeSystem<N>> StepSink<N, S> for NoSink {}

fn scaled_distance<const N: usize>(a: &[f64; N], b: &[f64; N], scale: &[f64; N]) -> f64 {
    (0..N)
        .filter(|&i| scale[i] > 0.0)
        .map(|i| ((a[i] - b[i]) / scale[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// `a` displaced by d₀ = `perturbation` in the scaled norm, equally along every component
/// whose `scale` is positive.
fn perturbed<const N: usize>(a: [f64; N], scale: &[f64; N], perturbation: f64) -> [f64; N] {
    let active = (0..N).filter(|&i| scale[i] > 0.0).count().max(1) as f64;
    let mut b = a;
    for i in 0..N {
        if scale[i] > 0.0 {
            b[i] += perturbation * scale[i] / active.sqrt();
        }
    }
    b
}

/// Benettin's renormalisation: the separation d of `b` from `a` in the scaled norm, and `b`
/// pulled back to d₀ = `perturbation` along it; the growth d/d₀, or the separation when it is
/// zero or not finite.
fn pull_back<const N: usize>(
    a: &[f64; N],
    b: &mut [f64; N],
    scale: &[f64; N],
    perturbation: f64,
) -> std::result::Result<f64, f64> {
    let d = scaled_distance(a, b, scale);
    if !(d > 0.0 && d.is_finite()) {
        return Err(d);
    }
    for i in 0..N {
        b[i] = a[i] + (b[i] - a[i]) * perturbation / d;
    }
    Ok(d / perturbation)
}

/// The tangent renormalisation: `v` scaled to unit length; its norm before, or the norm when
/// it is zero or not finite.
fn normalise<const N: usize>(v: &mut [f64; N]) -> std::result::Result<f64, f64> {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(norm);
    }
    v.iter_mut().for_each(|x| *x /= norm);
    Ok(norm)
}

/// Benettin two-trajectory largest exponent (1/s) of the flow `system` from `(t0, y0)`, with
/// fixed-step RK4, the perturbed trajectory pulled back to the separation d₀ =
/// `perturbation` (relative to the attractor scale, dimensionless) on the `schedule`. `scale`
/// is the size of the attractor per state component (the norm is taken in units of it, so
/// the result does not depend on units; zero components are not perturbed or measured). Both
/// trajectories use clones of `system`.
///
/// ```
/// use rotorbear::analysis::lyapunov::{benettin_flow, RenormalisationSchedule};
/// use rotorbear::test_problems::Lorenz;
/// let s = RenormalisationSchedule { step: 0.01, steps_per_renormalisation: 10,
///     transient_renormalisations: 100, renormalisations: 5_000 };
/// let l = benettin_flow(&Lorenz::classical(), 0.0, [1.0, 1.0, 20.0], [20.0, 25.0, 25.0], 1e-8, s)
///     .unwrap();
/// assert!((l.exponent - 0.9056).abs() < 0.1);
/// ```
pub fn benettin_flow<const N: usize, S: OdeSystem<N> + Clone>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    scale: [f64; N],
    perturbation: f64,
    schedule: RenormalisationSchedule,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let (mut sys_a, mut sys_b) = (system.clone(), system.clone());
    let mut rk = Rk4::new(schedule.step);
    let mut a = y0;
    let mut b = perturbed(y0, &scale, perturbation);
    let average = schedule.average_growth(|k| {
        let (ta, tb) = (schedule.time(t0, k), schedule.time(t0, k + 1));
        a = rk.integrate(&mut sys_a, ta, a, tb, &mut NoSink)?.0;
        b = rk.integrate(&mut sys_b, ta, b, tb, &mut NoSink)?.0;
        pull_back(&a, &mut b, &scale, perturbation).map_err(|_| SolveError::NonFinite { time: tb })
    })?;
    Ok(average.finish("benettin", schedule.averaging_span()))
}

/// [`benettin_flow`] with a reference trajectory that is already known: `reference[j]` is the
/// state at `t0 + j·step` (e.g. the samples of the run being analysed), so only the perturbed
/// trajectory is integrated — a third less work than integrating both. Needs
/// `reference.len() > (transient + renormalisations)·steps_per_renormalisation`.
pub fn benettin_along<const N: usize, S: OdeSystem<N> + Clone>(
    system: &S,
    t0: f64,
    reference: &[[f64; N]],
    scale: [f64; N],
    perturbation: f64,
    schedule: RenormalisationSchedule,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let mut sys_b = system.clone();
    let mut rk = Rk4::new(schedule.step);
    let mut b = perturbed(reference[0], &scale, perturbation);
    let average = schedule.average_growth(|k| {
        let (ta, tb) = (schedule.time(t0, k), schedule.time(t0, k + 1));
        b = rk.integrate(&mut sys_b, ta, b, tb, &mut NoSink)?.0;
        let a = reference[(k + 1) * schedule.steps() as usize];
        pull_back(&a, &mut b, &scale, perturbation).map_err(|_| SolveError::NonFinite { time: tb })
    })?;
    Ok(average.finish("benettin", schedule.averaging_span()))
}

/// `x0` after `n` iterations of the map `f` (a transient).
pub(crate) fn iterated<const N: usize>(
    f: &mut impl FnMut([f64; N]) -> [f64; N],
    x0: [f64; N],
    n: usize,
) -> [f64; N] {
    (0..n).fold(x0, |x, _| f(x))
}

/// Benettin two-trajectory largest exponent (per iteration) of the map `f` from `x0`.
/// `scale` as in [`benettin_flow`]; renormalised every iteration.
pub fn benettin_map<const N: usize>(
    mut f: impl FnMut([f64; N]) -> [f64; N],
    x0: [f64; N],
    scale: [f64; N],
    perturbation: f64,
    transient: usize,
    iterations: usize,
) -> Result<LyapunovEstimate> {
    let mut a = iterated(&mut f, x0, transient);
    let mut b = perturbed(a, &scale, perturbation);
    let schedule = RenormalisationSchedule::per_iteration(iterations);
    let average = schedule.average_growth(|k| {
        a = f(a);
        b = f(b);
        pull_back(&a, &mut b, &scale, perturbation).map_err(|d| Error::DeviationLost {
            method: "Benettin map",
            quantity: "separation",
            value: d,
            iteration: k,
        })
    })?;
    Ok(average.finish("benettin", schedule.averaging_span()))
}

/// Variational (tangent) largest exponent (1/s) of a flow: [`TangentRk4`] on the trajectory
/// and one deviation vector (with the system's saltations at discontinuities), the deviation
/// renormalised to unit length every `steps_per_renormalisation` steps of the `schedule`
/// (Benettin et al. 1980, part 2).
pub fn tangent_flow<const N: usize, S: Variational<N> + Clone>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    schedule: RenormalisationSchedule,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let mut sys = system.clone();
    let rk = TangentRk4::new(schedule.step);
    let mut y = y0;
    let mut v = [[1.0 / (N as f64).sqrt(); N]];
    let average = schedule.average_growth(|k| {
        y = rk.integrate(&mut sys, schedule.time(t0, k), y, &mut v, schedule.steps())?;
        normalise(&mut v[0]).map_err(|_| SolveError::NonFinite {
            time: schedule.time(t0, k + 1),
        })
    })?;
    Ok(average.finish("tangent", schedule.averaging_span()))
}

/// Variational largest exponent (per iteration) of a map with Jacobian `jac`.
pub fn tangent_map<const N: usize>(
    mut f: impl FnMut([f64; N]) -> [f64; N],
    mut jac: impl FnMut([f64; N]) -> [[f64; N]; N],
    x0: [f64; N],
    transient: usize,
    iterations: usize,
) -> Result<LyapunovEstimate> {
    let mut x = iterated(&mut f, x0, transient);
    let mut v = [1.0 / (N as f64).sqrt(); N];
    let schedule = RenormalisationSchedule::per_iteration(iterations);
    let average = schedule.average_growth(|k| {
        v = mat_vec(&jac(x), &v);
        x = f(x);
        normalise(&mut v).map_err(|norm| Error::DeviationLost {
            method: "tangent map",
            quantity: "tangent norm",
            value: norm,
            iteration: k,
        })
    })?;
    Ok(average.finish("tangent", schedule.averaging_span()))
}

/// Settings of [`rotor_largest_exponent`], from the case's `analysis.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorLyapunovSettings {
    /// Averaging span (s).
    pub duration: f64,
    /// Renormalisation interval (s), rounded to whole solver steps.
    pub interval: f64,
    /// Relative separation d₀.
    pub perturbation: f64,
    /// Share of `duration` (at its start) discarded as alignment transient.
    pub transient_fraction: f64,
}

/// Largest Lyapunov exponent (1/s) of the rotor–bearing model of `case`, by the Benettin
/// method on two [`RotorBearing`] trajectories integrated with RK4 at the case's `solver.dt`,
/// from `start_state` at `start_time` (normally the first sample of the steady window).
///
/// `scale` is the attractor's size per component [x, ẋ, y, ẏ] (m, m/s), e.g. the peak-to-peak
/// values of the steady window; it sets the norm, so the result is unit-free. The forcing
/// phase is shared (time is not perturbed), which gives the non-autonomous exponent.
///
/// Cost: two integrations of `duration`, i.e. `2·duration/dt` RK4 steps of the model (for the
/// default settings, the steady window twice).
pub fn rotor_largest_exponent(
    case: &Case,
    start_state: [f64; 4],
    start_time: f64,
    scale: [f64; 4],
    settings: RotorLyapunovSettings,
    reference: Option<&[[f64; 4]]>,
) -> Result<LyapunovEstimate> {
    let model = RotorBearing::from_case(case)?;
    let schedule = RenormalisationSchedule::over_window(
        settings.interval,
        settings.duration,
        case.solver.dt,
        settings.transient_fraction,
        2,
    )?;
    if !scale.iter().any(|s| *s > 0.0) {
        return Err(Error::Equilibrium {
            analysis: "Lyapunov exponent",
        });
    }
    let needed = schedule.total() * schedule.steps() as usize + 1;
    let d0 = settings.perturbation;
    let result = match reference {
        Some(r) if r.len() >= needed && r[0] == start_state => {
            benettin_along(&model, start_time, r, scale, d0, schedule)
        }
        _ => benettin_flow(&model, start_time, start_state, scale, d0, schedule),
    };
    result.map_err(|e| crate::simulate::solve_error(&model, e))
}

/// The error for a steady window of `span` (s) that holds only `intervals` renormalisation
/// intervals of `analysis.lyapunov_interval` = `requested` (s, rounded to whole solver steps
/// `dt`) where the analysis needs `n ≥ round(transient_fraction·n) + extra`: it names the key,
/// its value, the rule and the largest interval that would do.
fn too_few_intervals(
    requested: f64,
    span: f64,
    intervals: usize,
    transient_fraction: f64,
    extra: usize,
    dt: f64,
) -> Error {
    let needed = (1..)
        .find(|&n: &usize| n >= (transient_fraction * n as f64).round() as usize + extra)
        .expect("a fraction below 1 leaves room");
    let steps = (span / (needed as f64 * dt)).floor();
    let advice = if steps >= 1.0 {
        format!(
            "shorten analysis.lyapunov_interval to at most {:e} s, ",
            steps * dt
        )
    } else {
        String::new()
    };
    Error::invalid(
        "analysis.lyapunov_interval",
        requested,
        format!(
            "the steady window of {span:e} s holds only {intervals} renormalisation intervals of {:e} s, and the Lyapunov analysis needs at least {needed}: {advice}lengthen the steady window (simulation.duration, analysis.steady_fraction), or set analysis.lyapunov = false",
            (requested / dt).round().max(1.0) * dt
        ),
    )
}
