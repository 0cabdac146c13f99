//! Poincaré sections and the period-n test on them.
//!
//! * Stroboscopic sections sample the state at `t_k = k·T` of a forcing clock (the shaft
//!   period 2π/ω, the ball-pass period), by cubic Hermite interpolation between the stored
//!   samples, using the stored derivatives (ẋ, ẍ, ẏ, ÿ) — not by picking the nearest sample.
//! * A hyperplane section (ẋ = 0 with ẍ < 0, i.e. the maxima of x) is located by Illinois
//!   root-finding on the same Hermite interpolant ([`crate::solver::locate_crossing`]).
//!
//! A rotor on a ball bearing is driven by two clocks that are generally incommensurate: the
//! unbalance at the shaft frequency and the varying compliance at the ball-pass frequency. A
//! response locked to both is `z(t) = F(ωt, ω_bp t)`: strobed on one clock its points are not a
//! finite set but a closed curve, parametrised by the *other* clock's phase. [`period_test`]
//! therefore conditions on the other clock: period-n on clock A means that the points of each
//! residue class `k ≡ r (mod n)` lie, within a tolerance relative to the attractor's size, on
//! one smooth curve over the phase of clock B (a least-squares Fourier series in that phase).
//! Without a second clock this reduces to the usual test (the points of a class coincide).

use crate::simulate::StoredSample;
use crate::solver::{locate_crossing, Interpolant, StepView};
use serde::{Deserialize, Serialize};

/// One point of a Poincaré section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectionPoint {
    /// Crossing number within its section, from 0.
    pub index: usize,
    /// Time (s).
    pub t: f64,
    /// State [x, ẋ, y, ẏ] (m, m/s).
    pub state: [f64; 4],
}

fn step_between(a: &StoredSample, b: &StoredSample) -> StepView<4> {
    let f = |s: &StoredSample| [s.state[1], s.acceleration[0], s.state[3], s.acceleration[1]];
    StepView {
        t0: a.t,
        y0: a.state,
        f0: f(a),
        t1: b.t,
        y1: b.state,
        f1: f(b),
        interpolant: Interpolant::Hermite,
    }
}

/// Stroboscopic section of period `period` (s): the states at every `t = k·period` inside the
/// samples' time span (time origin 0, the forcing's phase origin), interpolated by cubic
/// Hermite on the samples and their derivatives. Samples must be in increasing time.
pub fn stroboscopic(samples: &[StoredSample], period: f64) -> Vec<SectionPoint> {
    let mut out = Vec::new();
    if samples.len() < 2 || !(period > 0.0 && period.is_finite()) {
        return out;
    }
    let (t_first, t_last) = (samples[0].t, samples[samples.len() - 1].t);
    let span = t_last - t_first;
    let tol = 1e-9 * span.max(period) / samples.len() as f64;
    let mut k = (t_first / period - 1e-9).ceil() as i64;
    let mut i = 0;
    loop {
        let t = k as f64 * period;
        if t > t_last + tol {
            break;
        }
        while i + 1 < samples.len() && samples[i + 1].t < t - tol {
            i += 1;
        }
        let state = if (samples[i].t - t).abs() <= tol {
            samples[i].state
        } else if i + 1 < samples.len() && (samples[i + 1].t - t).abs() <= tol {
            samples[i + 1].state
        } else if i + 1 < samples.len() {
            step_between(&samples[i], &samples[i + 1]).interpolate(t)
        } else {
            break;
        };
        out.push(SectionPoint {
            index: out.len(),
            t,
            state,
        });
        k += 1;
    }
    out
}

/// Hyperplane section `state[component] = 0` crossed with the component decreasing
/// (`falling = true`) or increasing; for `component = 1, falling` this is ẋ = 0 with ẍ < 0,
/// the maxima of x. Located by root-finding on the Hermite interpolant between samples.
pub fn hyperplane(samples: &[StoredSample], component: usize, falling: bool) -> Vec<SectionPoint> {
    let mut out = Vec::new();
    for w in samples.windows(2) {
        let step = step_between(&w[0], &w[1]);
        if let Some((t, state)) = locate_crossing(&step, |_, y| y[component], !falling) {
            out.push(SectionPoint {
                index: out.len(),
                t,
                state,
            });
        }
    }
    out
}

/// What [`period_test`] found on one section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodTest {
    /// Smallest n ≤ `max_period` that passed, if any.
    pub period: Option<u32>,
    /// Relative residual for n = 1, 2, … (rms distance to the class curve over the attractor
    /// size, per component).
    pub residuals: Vec<f64>,
    /// Fourier harmonics of the other clock's phase used for n = 1 (0: no other clock).
    pub harmonics: usize,
    /// Points tested.
    pub points: usize,
}

/// Period-n test on section points `points` (each scaled by `scale`, the attractor's size per
/// component; zero-size components are ignored), optionally conditioned on the phase in
/// [0, 1) of another clock at each point (`other_phase`). Passes for the smallest n with
/// relative residual ≤ `tolerance`; n is tried while every residue class keeps ≥ 4 points.
pub fn period_test<const D: usize>(
    points: &[[f64; D]],
    other_phase: Option<&[f64]>,
    scale: [f64; D],
    tolerance: f64,
    max_period: u32,
) -> PeriodTest {
    let used: Vec<usize> = (0..D).filter(|&i| scale[i] > 0.0).collect();
    let mut residuals = Vec::new();
    let mut period = None;
    let mut harmonics_n1 = 0;
    let n_pts = points.len();
    // cos, sin of j·2π·phase for every point and harmonic, computed once for all n (each class
    // fit reads the rows of its points)
    let trig: Option<Vec<Harmonics>> = other_phase.map(|p| {
        p[..n_pts]
            .iter()
            .map(|&phase| {
                let a = 2.0 * std::f64::consts::PI * phase;
                std::array::from_fn(|j| {
                    let (s, c) = ((j + 1) as f64 * a).sin_cos();
                    (c, s)
                })
            })
            .collect()
    });
    for n in 1..=max_period as usize {
        if n_pts / n < 4 {
            break;
        }
        let mut sum_sq = 0.0;
        let mut count = 0usize;
        for r in 0..n {
            let idx: Vec<usize> = (r..n_pts).step_by(n).collect();
            let phases: Option<Vec<&Harmonics>> =
                trig.as_ref().map(|t| idx.iter().map(|&i| &t[i]).collect());
            // harmonics such that the class has ≥ 2 points per unknown
            let mut h = match &phases {
                None => 0,
                Some(_) => ((idx.len() / 2).saturating_sub(1) / 2).min(MAX_HARMONICS),
            };
            if r == 0 && n == 1 {
                harmonics_n1 = h;
            }
            let values: Vec<Vec<f64>> = used
                .iter()
                .map(|&c| idx.iter().map(|&i| points[i][c] / scale[c]).collect())
                .collect();
            let sum_sq_per_component = if values.is_empty() {
                Vec::new()
            } else {
                loop {
                    match fit_residuals(&values, phases.as_deref(), h) {
                        Some(res) => break res,
                        None => h -= 1, // h = 0 (the mean) always succeeds
                    }
                }
            };
            for res in &sum_sq_per_component {
                sum_sq += res;
            }
            count += idx.len() * used.len().max(1);
        }
        let rel = (sum_sq / count as f64).sqrt();
        residuals.push(rel);
        if rel <= tolerance && period.is_none() {
            period = Some(n as u32);
            break;
        }
    }
    PeriodTest {
        period,
        residuals,
        harmonics: harmonics_n1,
        points: n_pts,
    }
}

/// (cos, sin) of j·2π·phase of one point, j = 1 … [`MAX_HARMONICS`].
type Harmonics = [(f64, f64); MAX_HARMONICS];

/// Sums of squared residuals of the least-squares fits of each series in `values` by a Fourier
/// series with `h` harmonics of the points' phase (`trig`, each point's [`Harmonics`]); the
/// mean for h = 0. All series share the points' phases, so the basis and the normal matrix are
/// built and factored once. None when the normal equations are singular (fewer distinct phases
/// than unknowns).
fn fit_residuals(values: &[Vec<f64>], trig: Option<&[&Harmonics]>, h: usize) -> Option<Vec<f64>> {
    let m = 2 * h + 1;
    let n = values.first().map_or(0, |v| v.len());
    let mut basis = Vec::with_capacity(n * m);
    for i in 0..n {
        basis.push(1.0);
        if let Some(t) = trig {
            for &(c, s) in &t[i][..h] {
                basis.push(c);
                basis.push(s);
            }
        }
    }
    let row = |i: usize| &basis[i * m..(i + 1) * m];
    // the normal matrix is symmetric: accumulate its upper triangle (each entry the same sum,
    // in the same order, as the full product) and mirror it
    let mut ata = vec![0.0; m * m];
    for i in 0..n {
        let b = row(i);
        for r in 0..m {
            let br = b[r];
            let dst = &mut ata[r * m + r..(r + 1) * m];
            for (d, bc) in dst.iter_mut().zip(&b[r..]) {
                *d += br * bc;
            }
        }
    }
    let ata: Vec<Vec<f64>> = (0..m)
        .map(|r| {
            (0..m)
                .map(|c| {
                    if c >= r {
                        ata[r * m + c]
                    } else {
                        ata[c * m + r]
                    }
                })
                .collect()
        })
        .collect();
    let factor = cholesky(ata)?;
    Some(
        values
            .iter()
            .map(|v| {
                let mut atb = vec![0.0; m];
                for (i, &vi) in v.iter().enumerate() {
                    for (r, b) in row(i).iter().enumerate() {
                        atb[r] += b * vi;
                    }
                }
                let coef = cholesky_solve(&factor, atb);
                v.iter()
                    .enumerate()
                    .map(|(i, &vi)| {
                        let e = vi - row(i).iter().zip(&coef).map(|(b, c)| b * c).sum::<f64>();
                        e * e
                    })
                    .sum::<f64>()
            })
            .collect(),
    )
}

/// Cholesky factor of a symmetric positive definite matrix; None if not safely positive.
fn cholesky(mut a: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let m = a.len();
    let scale = (0..m).fold(0.0_f64, |s, i| s.max(a[i][i]));
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 1e-9 * scale {
            return None;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    Some(a)
}

/// Solves `L Lᵀ x = b` with the factor of [`cholesky`].
fn cholesky_solve(a: &[Vec<f64>], mut b: Vec<f64>) -> Vec<f64> {
    let m = b.len();
    for i in 0..m {
        for k in 0..i {
            b[i] -= a[i][k] * b[k];
        }
        b[i] /= a[i][i];
    }
    for i in (0..m).rev() {
        for k in i + 1..m {
            b[i] -= a[k][i] * b[k];
        }
        b[i] /= a[i][i];
    }
    b
}

/// Number of clusters of `points` (leader clustering: a point joins the first cluster whose
/// leader lies within `tolerance` in the scaled rms distance, else founds a new one).
pub fn cluster_count<const D: usize>(
    points: &[[f64; D]],
    scale: [f64; D],
    tolerance: f64,
) -> usize {
    let used: Vec<usize> = (0..D).filter(|&i| scale[i] > 0.0).collect();
    let k = used.len().max(1) as f64;
    let term = |a: &[f64; D], b: &[f64; D], i: usize| ((a[i] - b[i]) / scale[i]).powi(2);
    let near = |a: &[f64; D], b: &[f64; D]| -> bool {
        // the terms are ≥ 0, so a rounded partial sum never exceeds the whole sum: a first
        // term already too far decides the pair without the others
        if let Some(&first) = used.first() {
            if (term(a, b, first) / k).sqrt() > tolerance {
                return false;
            }
        }
        let s: f64 = used.iter().map(|&i| term(a, b, i)).sum();
        (s / k).sqrt() <= tolerance
    };
    let mut leaders: Vec<[f64; D]> = Vec::new();
    for p in points {
        if !leaders.iter().any(|l| near(l, p)) {
            leaders.push(*p);
        }
    }
    leaders.len()
}

/// Most Fourier harmonics of the other clock's phase fitted by [`period_test`] (a class of m
/// points gets at most (m/2 − 1)/2, so there are ≥ 2 points per unknown).
pub const MAX_HARMONICS: usize = 16;

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn tone_samples(n: usize, dt: f64, w: f64) -> Vec<StoredSample> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let (s, c) = (w * t).sin_cos();
                StoredSample {
                    t,
                    state: [c, -w * s, s, w * c],
                    acceleration: [-w * w * c, -w * w * s],
                    elastoplastic_balls: 0,
                }
            })
            .collect()
    }

    #[test]
    fn strobe_interpolates_between_samples_and_section_finds_maxima() {
        let w = 2.0 * PI * 3.3;
        let s = tone_samples(5000, 1e-3, w);
        let strobe = stroboscopic(&s, 0.1234);
        assert_eq!(strobe.len(), (4.999 / 0.1234) as usize + 1);
        for p in &strobe {
            assert!((p.state[0] - (w * p.t).cos()).abs() < 1e-6, "{p:?}");
        }
        let max = hyperplane(&s, 1, true);
        assert_eq!(max.len(), 16);
        for p in &max {
            assert!((p.state[0] - 1.0).abs() < 1e-9 && p.state[1].abs() < 1e-9);
            let k = (p.t * 3.3).round();
            assert!((p.t - k / 3.3).abs() < 1e-7);
        }
    }

    #[test]
    fn period_test_finds_n_and_conditions_on_the_other_clock() {
        let p2: Vec<[f64; 1]> = (0..40)
            .map(|k| [if k % 2 == 0 { 1.0 } else { -1.0 }])
            .collect();
        assert_eq!(period_test(&p2, None, [2.0], 1e-6, 8).period, Some(2));
        // a curve over an incommensurate phase: no period alone, period-1 given the phase
        let phase: Vec<f64> = (0..60).map(|k| (k as f64 * 2f64.sqrt()).fract()).collect();
        let pts: Vec<[f64; 1]> = phase
            .iter()
            .map(|p| [(2.0 * PI * p).cos() + 0.2 * (4.0 * PI * p).sin()])
            .collect();
        assert_eq!(period_test(&pts, None, [2.4], 1e-3, 8).period, None);
        assert_eq!(
            period_test(&pts, Some(&phase), [2.4], 1e-3, 8).period,
            Some(1)
        );
        assert_eq!(cluster_count(&p2, [2.0], 1e-3), 2);
    }
}
