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

fn finish(
    method: &str,
    sum: f64,
    span: f64,
    renormalisations: usize,
    full_history: Vec<(f64, f64)>,
) -> LyapunovEstimate {
    let exponent = sum / span;
    let stride = (full_history.len() / 200).max(1);
    let half = full_history.len() / 2;
    let spread_last_half = full_history[half..]
        .iter()
        .fold(0.0_f64, |m, (_, v)| m.max((v - exponent).abs()));
    let mut history: Vec<(f64, f64)> = full_history.iter().copied().step_by(stride).collect();
    if let Some(last) = full_history.last() {
        if history.last() != Some(last) {
            history.push(*last);
        }
    }
    LyapunovEstimate {
        exponent,
        method: method.to_string(),
        averaging_span: span,
        renormalisations,
        history,
        spread_last_half,
    }
}

/// Settings of the Benettin method for flows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenettinSettings {
    /// Initial and renormalised separation d₀, relative to the attractor scale (dimensionless).
    pub perturbation: f64,
    /// Fixed-step RK4 step (s).
    pub step: f64,
    /// Steps between renormalisations.
    pub steps_per_renormalisation: u64,
    /// Renormalisation intervals discarded while the separation aligns with the most unstable
    /// direction.
    pub transient_renormalisations: usize,
    /// Renormalisation intervals averaged.
    pub renormalisations: usize,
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

/// Benettin two-trajectory largest exponent (1/s) of the flow `system` from `(t0, y0)`, with
/// fixed-step RK4. `scale` is the size of the attractor per state component (the norm is
/// taken in units of it, so the result does not depend on units; zero components are not
/// perturbed or measured). Both trajectories use clones of `system`.
///
/// ```
/// use rotorbear::analysis::lyapunov::{benettin_flow, BenettinSettings};
/// use rotorbear::test_problems::Lorenz;
/// let s = BenettinSettings { perturbation: 1e-8, step: 0.01, steps_per_renormalisation: 10,
///     transient_renormalisations: 100, renormalisations: 5_000 };
/// let l = benettin_flow(&Lorenz::classical(), 0.0, [1.0, 1.0, 20.0], [20.0, 25.0, 25.0], s)
///     .unwrap();
/// assert!((l.exponent - 0.9056).abs() < 0.1);
/// ```
pub fn benettin_flow<const N: usize, S: OdeSystem<N> + Clone>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    scale: [f64; N],
    settings: BenettinSettings,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let (mut sys_a, mut sys_b) = (system.clone(), system.clone());
    let h = settings.step;
    let m = settings.steps_per_renormalisation.max(1);
    let interval = m as f64 * h;
    let d0 = settings.perturbation;
    let active = (0..N).filter(|&i| scale[i] > 0.0).count().max(1) as f64;
    let mut a = y0;
    let mut b = y0;
    for i in 0..N {
        if scale[i] > 0.0 {
            b[i] += d0 * scale[i] / active.sqrt();
        }
    }
    let mut rk = Rk4::new(h);
    let mut sum = 0.0;
    let mut history = Vec::new();
    let total = settings.transient_renormalisations + settings.renormalisations;
    for k in 0..total {
        let ta = t0 + (k as u64 * m) as f64 * h;
        let tb = t0 + ((k as u64 + 1) * m) as f64 * h;
        a = rk.integrate(&mut sys_a, ta, a, tb, &mut NoSink)?.0;
        b = rk.integrate(&mut sys_b, ta, b, tb, &mut NoSink)?.0;
        let d = scaled_distance(&a, &b, &scale);
        if !(d > 0.0 && d.is_finite()) {
            return Err(SolveError::NonFinite { time: tb });
        }
        if k >= settings.transient_renormalisations {
            sum += (d / d0).ln();
            let j = k + 1 - settings.transient_renormalisations;
            history.push((j as f64 * interval, sum / (j as f64 * interval)));
        }
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * d0 / d;
        }
    }
    Ok(finish(
        "benettin",
        sum,
        settings.renormalisations as f64 * interval,
        settings.renormalisations,
        history,
    ))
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
    settings: BenettinSettings,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let mut sys_b = system.clone();
    let h = settings.step;
    let m = settings.steps_per_renormalisation.max(1);
    let interval = m as f64 * h;
    let d0 = settings.perturbation;
    let active = (0..N).filter(|&i| scale[i] > 0.0).count().max(1) as f64;
    let mut b = reference[0];
    for i in 0..N {
        if scale[i] > 0.0 {
            b[i] += d0 * scale[i] / active.sqrt();
        }
    }
    let mut rk = Rk4::new(h);
    let mut sum = 0.0;
    let mut history = Vec::new();
    let total = settings.transient_renormalisations + settings.renormalisations;
    for k in 0..total {
        let ta = t0 + (k as u64 * m) as f64 * h;
        let tb = t0 + ((k as u64 + 1) * m) as f64 * h;
        b = rk.integrate(&mut sys_b, ta, b, tb, &mut NoSink)?.0;
        let a = reference[(k + 1) * m as usize];
        let d = scaled_distance(&a, &b, &scale);
        if !(d > 0.0 && d.is_finite()) {
            return Err(SolveError::NonFinite { time: tb });
        }
        if k >= settings.transient_renormalisations {
            sum += (d / d0).ln();
            let j = k + 1 - settings.transient_renormalisations;
            history.push((j as f64 * interval, sum / (j as f64 * interval)));
        }
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * d0 / d;
        }
    }
    Ok(finish(
        "benettin",
        sum,
        settings.renormalisations as f64 * interval,
        settings.renormalisations,
        history,
    ))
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
    let mut a = x0;
    for _ in 0..transient {
        a = f(a);
    }
    let active = (0..N).filter(|&i| scale[i] > 0.0).count().max(1) as f64;
    let mut b = a;
    for i in 0..N {
        if scale[i] > 0.0 {
            b[i] += perturbation * scale[i] / active.sqrt();
        }
    }
    let mut sum = 0.0;
    let mut history = Vec::with_capacity(iterations);
    for k in 0..iterations {
        a = f(a);
        b = f(b);
        let d = scaled_distance(&a, &b, &scale);
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::Analysis(format!(
                "Benettin map: separation {d} at iteration {k} (orbit escaped or collapsed)"
            )));
        }
        sum += (d / perturbation).ln();
        history.push(((k + 1) as f64, sum / (k + 1) as f64));
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * perturbation / d;
        }
    }
    Ok(finish(
        "benettin",
        sum,
        iterations as f64,
        iterations,
        history,
    ))
}

/// Variational (tangent) largest exponent (1/s) of a flow: [`TangentRk4`] on the trajectory
/// and one deviation vector (with the system's saltations at discontinuities), the deviation
/// renormalised to unit length every `steps_per_renormalisation` steps (Benettin et al. 1980,
/// part 2).
pub fn tangent_flow<const N: usize, S: Variational<N> + Clone>(
    system: &S,
    t0: f64,
    y0: [f64; N],
    settings: BenettinSettings,
) -> std::result::Result<LyapunovEstimate, SolveError<S::Fault>> {
    let mut sys = system.clone();
    let h = settings.step;
    let m = settings.steps_per_renormalisation.max(1);
    let interval = m as f64 * h;
    let rk = TangentRk4::new(h);
    let mut y = y0;
    let mut v = [[1.0 / (N as f64).sqrt(); N]];
    let mut sum = 0.0;
    let mut history = Vec::new();
    let total = settings.transient_renormalisations + settings.renormalisations;
    for k in 0..total {
        let t = t0 + (k as u64 * m) as f64 * h;
        y = rk.integrate(&mut sys, t, y, &mut v, m)?;
        let norm = v[0].iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(SolveError::NonFinite {
                time: t0 + ((k as u64 + 1) * m) as f64 * h,
            });
        }
        if k >= settings.transient_renormalisations {
            sum += norm.ln();
            let j = k + 1 - settings.transient_renormalisations;
            history.push((j as f64 * interval, sum / (j as f64 * interval)));
        }
        v[0].iter_mut().for_each(|x| *x /= norm);
    }
    Ok(finish(
        "tangent",
        sum,
        settings.renormalisations as f64 * interval,
        settings.renormalisations,
        history,
    ))
}

/// Variational largest exponent (per iteration) of a map with Jacobian `jac`.
pub fn tangent_map<const N: usize>(
    mut f: impl FnMut([f64; N]) -> [f64; N],
    mut jac: impl FnMut([f64; N]) -> [[f64; N]; N],
    x0: [f64; N],
    transient: usize,
    iterations: usize,
) -> Result<LyapunovEstimate> {
    let mut x = x0;
    for _ in 0..transient {
        x = f(x);
    }
    let mut v = [1.0 / (N as f64).sqrt(); N];
    let mut sum = 0.0;
    let mut history = Vec::with_capacity(iterations);
    for k in 0..iterations {
        v = mat_vec(&jac(x), &v);
        x = f(x);
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::Analysis(format!(
                "tangent map: tangent norm {norm} at iteration {k}"
            )));
        }
        sum += norm.ln();
        history.push(((k + 1) as f64, sum / (k + 1) as f64));
        v.iter_mut().for_each(|a| *a /= norm);
    }
    Ok(finish(
        "tangent",
        sum,
        iterations as f64,
        iterations,
        history,
    ))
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
    let dt = case.solver.dt;
    let steps = ((settings.interval / dt).round() as u64).max(1);
    let intervals = (settings.duration / (steps as f64 * dt)).floor() as usize;
    let transient = (settings.transient_fraction * intervals as f64).round() as usize;
    if intervals < transient + 2 {
        return Err(too_few_intervals(
            settings.interval,
            settings.duration,
            intervals,
            settings.transient_fraction,
            2,
            dt,
        ));
    }
    if !scale.iter().any(|s| *s > 0.0) {
        return Err(Error::Analysis(
            "Lyapunov exponent: the attractor has zero size (an equilibrium); no separation scale"
                .into(),
        ));
    }
    let s = BenettinSettings {
        perturbation: settings.perturbation,
        step: dt,
        steps_per_renormalisation: steps,
        transient_renormalisations: transient,
        renormalisations: intervals - transient,
    };
    let needed = (s.transient_renormalisations + s.renormalisations) * steps as usize + 1;
    let result = match reference {
        Some(r) if r.len() >= needed && r[0] == start_state => {
            benettin_along(&model, start_time, r, scale, s)
        }
        _ => benettin_flow(&model, start_time, start_state, scale, s),
    };
    result.map_err(|e| match e {
        SolveError::Rhs { time, fault } => model.fault_error(time, fault),
        SolveError::NonFinite { time } => Error::Diverged { time },
        SolveError::StepSizeUnderflow { time, step } => Error::StepSizeUnderflow { time, step },
        SolveError::StepBudget { time, step, steps } => Error::StepBudget { time, step, steps },
        SolveError::Sink(e) => e,
    })
}

/// The error for a steady window of `span` (s) that holds only `intervals` renormalisation
/// intervals of `analysis.lyapunov_interval` = `requested` (s, rounded to whole solver steps
/// `dt`) where the analysis needs `n ≥ round(transient_fraction·n) + extra`: it names the key,
/// its value, the rule and the largest interval that would do.
pub(crate) fn too_few_intervals(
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
