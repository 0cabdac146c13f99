//! Alignment indices of deviation vectors: SALI and GALI_k, with the tangent-vector largest
//! Lyapunov exponent from the same integration.
//!
//! * **SALI** (Smaller ALignment Index, Skokos, *J. Phys. A* 34 (2001) 10029):
//!   `SALI = min(‖ŵ₁ + ŵ₂‖, ‖ŵ₁ − ŵ₂‖)` for two unit deviation vectors. On a chaotic orbit both
//!   align with the most unstable direction and SALI → 0 exponentially, as
//!   `exp(−(λ₁ − λ₂) t)`; on a regular orbit of a Hamiltonian system with ≥ 2 degrees of
//!   freedom it fluctuates about a non-zero value, and for 2-D maps it decays as a power law.
//! * **GALI_k** (Generalized ALignment Index, Skokos, Bountis & Antonopoulos, *Physica D* 231
//!   (2007) 30): the volume `‖ŵ₁ ∧ … ∧ ŵ_k‖` of the parallelepiped of k unit deviation vectors,
//!   here the product of the diagonal of their QR factor (modified Gram–Schmidt, accurate down
//!   to ~1e-16). Chaotic: exponential decay `exp(−Σ_{i≥2}(λ₁ − λ_i) t)`; regular on a d-torus:
//!   constant for k ≤ d, power-law decay for k > d.
//!
//! Vectors are measured in a metric scaled by the attractor's size per state component, so the
//! indices are unit-free. [`trend`] reads an index history: exponential decay below
//! [`SALI_CHAOS_THRESHOLD`] (Skokos 2001's 1e-8) is chaos; less than half a decade of decay
//! (a plateau) or a decay a power law fits with half the residual of an exponential is a torus;
//! any other decay that has not yet reached the threshold is reported with the time at which
//! its exponential trend would.

use super::lyapunov::{
    iterated, thin_history, GrowthAverage, LyapunovEstimate, RenormalisationSchedule,
};
use crate::solver::{SolveError, TangentRk4, Variational};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// SALI (and GALI) below which an exponentially decaying index marks chaos (Skokos 2001).
pub const SALI_CHAOS_THRESHOLD: f64 = 1e-8;

/// Steepest power law of SALI on a regular orbit (t^{-2}, with a margin for the fit).
const REGULAR_POWER_LAW_LIMIT: f64 = -2.5;

/// Floor under which an index is round-off (the vectors are numerically parallel).
const INDEX_FLOOR: f64 = 1e-16;

/// How an alignment index evolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrendKind {
    /// Exponential decay below [`SALI_CHAOS_THRESHOLD`]: chaos.
    ExponentialDecay,
    /// Decaying by half a decade or more, not clearly as a power law, without reaching the
    /// threshold: the window is too short to tell.
    DecayingNotConverged,
    /// A decay that a power law `t^p` fits with less than half the residual of an exponential:
    /// a regular orbit (a torus of lower dimension than the vectors; Skokos 2001 for 2-D maps).
    PowerLaw,
    /// Less than half a decade of systematic decay over the window: a regular orbit.
    Plateau,
}

/// What an index history says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trend {
    /// Shape of the evolution.
    pub kind: TrendKind,
    /// Value at the end of the window.
    pub final_value: f64,
    /// Smallest value reached.
    pub min_value: f64,
    /// Decay rate of the exponential fit, decades of the index per unit time (≥ 0 for decay).
    pub exponential_rate: f64,
    /// Exponent p of the power-law fit `index ∝ t^p`.
    pub power_law_exponent: f64,
    /// Residual sum of squares (log10 units) of the exponential and the power-law fit to the
    /// medians of up to 20 blocks of the history.
    pub rss_exponential: f64,
    /// See [`Trend::rss_exponential`].
    pub rss_power_law: f64,
    /// For [`TrendKind::DecayingNotConverged`]: when the exponential trend would reach the
    /// threshold (time units of the history, from its start).
    pub time_to_threshold: Option<f64>,
}

/// Least-squares line `v ≈ a + b u`: (a, b, residual sum of squares).
pub(crate) fn fit_line(u: &[f64], v: &[f64]) -> (f64, f64, f64) {
    let n = u.len() as f64;
    let (mu, mv) = (u.iter().sum::<f64>() / n, v.iter().sum::<f64>() / n);
    let (mut suu, mut suv) = (0.0, 0.0);
    for (a, b) in u.iter().zip(v) {
        suu += (a - mu) * (a - mu);
        suv += (a - mu) * (b - mv);
    }
    let b = if suu > 0.0 { suv / suu } else { 0.0 };
    let a = mv - b * mu;
    let rss = u
        .iter()
        .zip(v)
        .map(|(x, y)| (y - a - b * x).powi(2))
        .sum::<f64>();
    (a, b, rss)
}

/// Reads an index history `(t, index)` with `t > 0` increasing (see the module docs).
/// `None` when fewer than 8 entries.
pub fn trend(history: &[(f64, f64)]) -> Option<Trend> {
    if history.len() < 8 {
        return None;
    }
    let t_end = history[history.len() - 1].0;
    let logs: Vec<(f64, f64)> = history
        .iter()
        .map(|&(t, v)| (t, v.max(INDEX_FLOOR).log10()))
        .collect();
    let min_log = logs.iter().fold(f64::INFINITY, |m, p| m.min(p.1));
    let final_log = logs[logs.len() - 1].1;
    let threshold = SALI_CHAOS_THRESHOLD.log10();
    // fit the decay up to where the index first nears round-off, after a short start-up
    let stop = logs
        .iter()
        .position(|p| p.1 <= INDEX_FLOOR.log10() + 2.0)
        .map(|i| logs[i].0)
        .unwrap_or(t_end);
    let seg: Vec<(f64, f64)> = logs
        .iter()
        .copied()
        .filter(|p| p.0 >= 0.05 * stop && p.0 <= stop)
        .collect();
    let seg = if seg.len() >= 4 { seg } else { logs.clone() };
    // fit block medians: an index on a torus oscillates over decades as the vectors turn, and
    // the median of a block follows its trend without the swings
    let blocks = (seg.len() / 4).clamp(1, 20);
    let (mut u, mut lu, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for b in 0..blocks {
        let part = &seg[b * seg.len() / blocks..(b + 1) * seg.len() / blocks];
        let mut vals: Vec<f64> = part.iter().map(|p| p.1).collect();
        vals.sort_by(f64::total_cmp);
        let tm = part.iter().map(|p| p.0).sum::<f64>() / part.len() as f64;
        u.push(tm);
        lu.push(tm.ln());
        v.push(vals[vals.len() / 2]);
    }
    let (a_exp, b_exp, rss_exp) = fit_line(&u, &v);
    let (_, p_pow, rss_pow) = fit_line(&lu, &v);
    let rate = -b_exp;
    let exp_wins = rss_exp < rss_pow;
    // decades of systematic decay over the fitted segment
    let decades = rate * (u[u.len() - 1] - u[0]);
    let t_star = || ((a_exp - threshold) / rate).max(t_end);
    let (kind, time_to_threshold) = if min_log < threshold {
        // below the threshold: chaos, unless the fall is a power law as slow as a regular
        // orbit's (SALI ∝ t^{-2} at the fastest: Skokos, Bountis & Antonopoulos 2007, GALI_2
        // of a 2-D map's invariant curve)
        if !exp_wins && p_pow >= REGULAR_POWER_LAW_LIMIT {
            (TrendKind::PowerLaw, None)
        } else {
            (TrendKind::ExponentialDecay, None)
        }
    } else if decades < 0.5 {
        (TrendKind::Plateau, None)
    } else if 2.0 * rss_pow < rss_exp && p_pow < 0.0 {
        (TrendKind::PowerLaw, None)
    } else {
        // decaying, not clearly as a power law, not yet to the threshold: the window is too short
        (TrendKind::DecayingNotConverged, Some(t_star()))
    };
    Some(Trend {
        kind,
        final_value: 10f64.powf(final_log),
        min_value: 10f64.powf(min_log),
        exponential_rate: rate,
        power_law_exponent: p_pow,
        rss_exponential: rss_exp,
        rss_power_law: rss_pow,
        time_to_threshold,
    })
}

/// SALI of two unit vectors.
pub fn sali<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let (mut plus, mut minus) = (0.0, 0.0);
    for i in 0..N {
        plus += (a[i] + b[i]).powi(2);
        minus += (a[i] - b[i]).powi(2);
    }
    plus.sqrt().min(minus.sqrt())
}

/// GALI_k of k unit vectors (k = `vectors.len()` ≤ N): the product of the diagonal of their
/// QR factor by modified Gram–Schmidt.
pub fn gali<const N: usize>(vectors: &[[f64; N]]) -> f64 {
    let mut q: Vec<[f64; N]> = vectors.to_vec();
    let mut volume = 1.0;
    for i in 0..q.len() {
        let norm = q[i].iter().map(|x| x * x).sum::<f64>().sqrt();
        volume *= norm;
        if norm == 0.0 {
            return 0.0;
        }
        let qi = q[i].map(|x| x / norm);
        q[i] = qi;
        for j in i + 1..q.len() {
            let d: f64 = (0..N).map(|k| qi[k] * q[j][k]).sum();
            for k in 0..N {
                q[j][k] -= d * qi[k];
            }
        }
    }
    volume
}

/// Histories and trends of a deviation-vector integration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlignmentIndices {
    /// Largest exponent from the growth of the first deviation vector (method `tangent`).
    pub lyapunov: LyapunovEstimate,
    /// SALI of the first two vectors: (time since the start, value), at most ~200 entries.
    pub sali: Vec<(f64, f64)>,
    /// GALI_2 history (same times).
    pub gali2: Vec<(f64, f64)>,
    /// GALI_3 history, when three vectors were integrated (flows of dimension ≥ 3).
    pub gali3: Vec<(f64, f64)>,
    /// Trend of SALI.
    pub sali_trend: Option<Trend>,
    /// Trend of GALI_3.
    pub gali3_trend: Option<Trend>,
    /// Time (or iterations) the exponent was averaged over.
    pub span: f64,
}

/// Fixed-seed orthonormal start vectors in the scaled metric (SplitMix64 draws, Gram–Schmidt).
fn start_vectors<const N: usize, const K: usize>(active: &[bool; N]) -> [[f64; N]; K] {
    let mut s: u64 = 0x5a11_0000_0000_0001;
    let mut next = || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut v = [[0.0; N]; K];
    for k in 0..K {
        for i in 0..N {
            v[k][i] = if active[i] { next() } else { 0.0 };
        }
        for j in 0..k {
            let d: f64 = (0..N).map(|i| v[j][i] * v[k][i]).sum();
            for i in 0..N {
                v[k][i] -= d * v[j][i];
            }
        }
        let n = v[k].iter().map(|x| x * x).sum::<f64>().sqrt();
        v[k].iter_mut().for_each(|x| *x /= n);
    }
    v
}

/// Collects per-interval values and finishes into [`AlignmentIndices`].
pub(crate) struct Tracker<const N: usize> {
    metric: [f64; N],
    /// The first vector's growth, for the largest exponent.
    growth: GrowthAverage,
    sali: Vec<(f64, f64)>,
    gali2: Vec<(f64, f64)>,
    gali3: Vec<(f64, f64)>,
}

impl<const N: usize> Tracker<N> {
    /// An empty record for vectors measured in `metric`.
    pub(crate) fn new(metric: [f64; N]) -> Self {
        Tracker {
            metric,
            growth: GrowthAverage::default(),
            sali: Vec::new(),
            gali2: Vec::new(),
            gali3: Vec::new(),
        }
    }

    /// [`Tracker::new`] with room for `entries` records.
    fn with_capacity(metric: [f64; N], entries: usize) -> Self {
        Tracker {
            metric,
            growth: GrowthAverage::with_capacity(entries),
            sali: Vec::with_capacity(entries),
            gali2: Vec::with_capacity(entries),
            gali3: Vec::new(),
        }
    }

    /// Normalises the vectors (scaled metric), records the indices at time `t` (since the
    /// start) and, past the transient, the first vector's growth (`averaging_time` after
    /// averaging began). Returns false when a vector collapsed or overflowed.
    pub(crate) fn record<const K: usize>(
        &mut self,
        w: &mut [[f64; N]; K],
        t: f64,
        averaging: bool,
        averaging_time: f64,
    ) -> bool {
        self.record_checked(w, t, averaging, averaging_time).is_ok()
    }

    /// [`Tracker::record`], the failing vector's norm in the scaled metric as the error.
    fn record_checked<const K: usize>(
        &mut self,
        w: &mut [[f64; N]; K],
        t: f64,
        averaging: bool,
        averaging_time: f64,
    ) -> std::result::Result<(), f64> {
        let mut unit = [[0.0; N]; K];
        for k in 0..K {
            for i in 0..N {
                unit[k][i] = if self.metric[i] > 0.0 {
                    w[k][i] / self.metric[i]
                } else {
                    0.0
                };
            }
            let n = unit[k].iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(n > 0.0 && n.is_finite()) {
                return Err(n);
            }
            if k == 0 && averaging {
                self.growth.add(n, averaging_time);
            }
            unit[k].iter_mut().for_each(|x| *x /= n);
            w[k].iter_mut().for_each(|x| *x /= n);
        }
        if K >= 2 {
            self.sali.push((t, sali(&unit[0], &unit[1])));
            self.gali2.push((t, gali(&unit[..2])));
        }
        if K >= 3 {
            self.gali3.push((t, gali(&unit[..3])));
        }
        Ok(())
    }

    pub(crate) fn finish(self, span: f64) -> AlignmentIndices {
        AlignmentIndices {
            lyapunov: self.growth.finish("tangent", span),
            sali_trend: trend(&self.sali),
            gali3_trend: trend(&self.gali3),
            sali: thin_history(&self.sali),
            gali2: thin_history(&self.gali2),
            gali3: thin_history(&self.gali3),
            span,
        }
    }
}

/// SALI, GALI_2, GALI_3 and the largest exponent of a flow from `(t0, y0)`, by the variational
/// equations ([`TangentRk4`], with the system's saltations). `metric` is the size of the
/// motion per component (zero components are neither perturbed nor measured).
pub fn flow_indices<const N: usize, S: Variational<N>>(
    system: &mut S,
    t0: f64,
    y0: [f64; N],
    metric: [f64; N],
    schedule: RenormalisationSchedule,
) -> std::result::Result<AlignmentIndices, SolveError<S::Fault>> {
    flow_indices_from_step(system, t0, 0, y0, metric, schedule)
}

/// [`flow_indices`] from step `first` of the grid `origin + n·schedule.step` (time
/// `origin + first·step`), one walk of that grid for all renormalisation intervals
/// ([`TangentRk4::integrate_on_grid`], the system's grid state brought to step `first` by
/// [`OdeSystem::set_time_grid_walked`]). From an RK4 run's state at its step `first`
/// (`origin` its start time, `step` its own), the state integrated with the deviation vectors
/// is the run's own trajectory, bit for bit.
///
/// [`OdeSystem::set_time_grid_walked`]: crate::solver::OdeSystem::set_time_grid_walked
pub fn flow_indices_from_step<const N: usize, S: Variational<N>>(
    system: &mut S,
    origin: f64,
    first: u64,
    y0: [f64; N],
    metric: [f64; N],
    schedule: RenormalisationSchedule,
) -> std::result::Result<AlignmentIndices, SolveError<S::Fault>> {
    system.set_time_grid_walked(origin, 0.5 * schedule.step, 2 * first);
    if vector_count(&metric) == 3 {
        flow_indices_k::<N, 3, S>(system, origin, first, y0, metric, schedule)
    } else {
        flow_indices_k::<N, 2, S>(system, origin, first, y0, metric, schedule)
    }
}

/// How many deviation vectors [`flow_indices`] integrates in `metric`: as many as active
/// dimensions allow, up to three (at least two).
pub(crate) fn vector_count<const N: usize>(metric: &[f64; N]) -> usize {
    if metric.iter().filter(|m| **m > 0.0).count() >= 3 {
        3
    } else {
        2
    }
}

/// The K start vectors of [`flow_indices`] in `metric` (unit vectors of the scaled metric,
/// scaled back).
pub(crate) fn initial_deviations<const N: usize, const K: usize>(
    metric: &[f64; N],
) -> [[f64; N]; K] {
    let active = metric.map(|m| m > 0.0);
    let unit: [[f64; N]; K] = start_vectors(&active);
    unit.map(|u| {
        let mut v = [0.0; N];
        for i in 0..N {
            v[i] = u[i] * metric[i];
        }
        v
    })
}

fn flow_indices_k<const N: usize, const K: usize, S: Variational<N>>(
    system: &mut S,
    origin: f64,
    first: u64,
    y0: [f64; N],
    metric: [f64; N],
    schedule: RenormalisationSchedule,
) -> std::result::Result<AlignmentIndices, SolveError<S::Fault>> {
    let mut w: [[f64; N]; K] = initial_deviations(&metric);
    let (m, interval) = (schedule.steps(), schedule.interval());
    let rk = TangentRk4::new(schedule.step);
    let mut tracker = Tracker::new(metric);
    let mut y = y0;
    for k in 0..schedule.total() {
        crate::interrupt::check()?;
        y = rk.integrate_on_grid(system, origin, first + k as u64 * m, y, &mut w, m)?;
        let averaging = k >= schedule.transient_renormalisations;
        let j = (k + 1).saturating_sub(schedule.transient_renormalisations);
        if !tracker.record(
            &mut w,
            (k + 1) as f64 * interval,
            averaging,
            j as f64 * interval,
        ) {
            return Err(SolveError::NonFinite {
                time: origin + (first + (k as u64 + 1) * m) as f64 * schedule.step,
            });
        }
    }
    Ok(tracker.finish(schedule.averaging_span()))
}

/// SALI, GALI_2 and the largest exponent (per iteration) of a 2-D or higher map with Jacobian
/// `jac`, from `x0` after `transient` iterations, over `iterations` iterations (indices
/// recorded every iteration). GALI_3 is computed when N ≥ 3.
pub fn map_indices<const N: usize>(
    mut f: impl FnMut([f64; N]) -> [f64; N],
    jac: impl FnMut([f64; N]) -> [[f64; N]; N],
    x0: [f64; N],
    metric: [f64; N],
    transient: usize,
    iterations: usize,
) -> Result<AlignmentIndices> {
    let x = iterated(&mut f, x0, transient);
    let indices = if N >= 3 {
        map_indices_k::<N, 3>(f, jac, x, metric, iterations)
    } else {
        map_indices_k::<N, 2>(f, jac, x, metric, iterations)
    };
    indices.map_err(|(iteration, norm)| Error::DeviationLost {
        method: "alignment indices",
        quantity: "deviation norm",
        value: norm,
        iteration,
    })
}

/// [`map_indices`] with K vectors from `x`, after the transient; the iteration and the norm
/// of a vector that collapsed or overflowed as the error.
fn map_indices_k<const N: usize, const K: usize>(
    mut f: impl FnMut([f64; N]) -> [f64; N],
    mut jac: impl FnMut([f64; N]) -> [[f64; N]; N],
    mut x: [f64; N],
    metric: [f64; N],
    iterations: usize,
) -> std::result::Result<AlignmentIndices, (usize, f64)> {
    let apply = |j: &[[f64; N]; N], v: &[f64; N]| {
        let mut o = [0.0; N];
        for i in 0..N {
            o[i] = (0..N).map(|k| j[i][k] * v[k]).sum();
        }
        o
    };
    let mut tracker = Tracker::with_capacity(metric, iterations);
    let mut w: [[f64; N]; K] = start_vectors(&metric.map(|m| m > 0.0));
    for k in 0..iterations {
        let j = jac(x);
        for v in w.iter_mut() {
            *v = apply(&j, v);
        }
        x = f(x);
        let t = (k + 1) as f64;
        tracker
            .record_checked(&mut w, t, true, t)
            .map_err(|norm| (k, norm))?;
    }
    Ok(tracker.finish(RenormalisationSchedule::per_iteration(iterations).averaging_span()))
}
