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
    let mut harmonics_n1 = 0;
    let n_pts = points.len();
    // harmonics such that a class of `len` points has ≥ 2 points per unknown
    let harmonics_for = |len: usize| ((len / 2).saturating_sub(1) / 2).min(MAX_HARMONICS);
    // cos, sin of j·2π·phase for every point and harmonic up to the most any class uses (the
    // whole section's, n = 1), computed once for all n; each class fit reads its points' rows
    let h_top = harmonics_for(n_pts);
    let trig: Option<Vec<(f64, f64)>> = other_phase.map(|p| {
        let mut t = Vec::with_capacity(n_pts * h_top);
        for &phase in &p[..n_pts] {
            let a = 2.0 * std::f64::consts::PI * phase;
            for j in 0..h_top {
                let (s, c) = ((j + 1) as f64 * a).sin_cos();
                t.push((c, s));
            }
        }
        t
    });
    // one set of buffers for every class fit of every n
    let mut fit = FitScratch::default();
    let mut values: Vec<f64> = Vec::with_capacity(n_pts * used.len());
    let mut class: Vec<usize> = Vec::with_capacity(n_pts);
    let (period, residuals) =
        scan_periods(n_pts, used.len(), tolerance, max_period, |n, r, sum_sq| {
            class.clear();
            class.extend((r..n_pts).step_by(n));
            let len = class.len();
            let mut h = if trig.is_some() {
                harmonics_for(len)
            } else {
                0
            };
            if r == 0 && n == 1 {
                harmonics_n1 = h;
            }
            // component-major: values[u·len + t] is used component u of the class's t-th point
            values.clear();
            for &c in &used {
                values.extend(class.iter().map(|&i| points[i][c] / scale[c]));
            }
            if !used.is_empty() {
                let rows = trig.as_deref().map(|t| (t, h_top));
                // h = 0 (the mean) always succeeds
                while !fit.residuals(&values, len, &class, rows, h) {
                    h -= 1;
                }
                for res in &fit.sum_sq {
                    *sum_sq += res;
                }
            }
            len
        });
    PeriodTest {
        period,
        residuals,
        harmonics: harmonics_n1,
        points: n_pts,
    }
}

/// The search of [`period_test`] over n = 1 … `max_period` (while every residue class keeps
/// ≥ 4 of the `n_pts` points): `class_fit(n, r, sum_sq)` fits residue class r mod n, adds its
/// squared residuals (of `used` components each) to `sum_sq` and returns the class's size.
/// Returns the first n whose relative residual is ≤ `tolerance` and the residuals up to it.
fn scan_periods(
    n_pts: usize,
    used: usize,
    tolerance: f64,
    max_period: u32,
    mut class_fit: impl FnMut(usize, usize, &mut f64) -> usize,
) -> (Option<u32>, Vec<f64>) {
    let mut residuals = Vec::new();
    let mut period = None;
    for n in 1..=max_period as usize {
        if n_pts / n < 4 {
            break;
        }
        let mut sum_sq = 0.0;
        let mut count = 0usize;
        for r in 0..n {
            count += class_fit(n, r, &mut sum_sq) * used.max(1);
        }
        let rel = (sum_sq / count as f64).sqrt();
        residuals.push(rel);
        if rel <= tolerance && period.is_none() {
            period = Some(n as u32);
            break;
        }
    }
    (period, residuals)
}

/// Buffers of the class fits of [`period_test`], reused from class to class.
#[derive(Default)]
struct FitScratch {
    /// Basis rows [1, cos φ, sin φ, cos 2φ, …] of the class's points, m = 2h + 1 per row.
    basis: Vec<f64>,
    /// Upper triangle of the normal matrix (m × m, row-major).
    upper: Vec<f64>,
    /// The full normal matrix, then its Cholesky factor in the lower triangle.
    factor: Vec<f64>,
    /// Right-hand side, then the coefficients, of each series (m a series).
    coef: Vec<f64>,
    /// The coefficients of up to four series interleaved for [`residual_sums`].
    interleaved: Vec<[f64; 4]>,
    /// Sum of squared residuals per series of the last successful fit.
    sum_sq: Vec<f64>,
}

impl FitScratch {
    /// Least-squares fits of each series in `values` (`values.len() / len` series of `len`
    /// points, series-major) by a Fourier series with `h` harmonics of the points' phase —
    /// `trig`: the (cos, sin) rows of all points, `stride` harmonics a point, read at the
    /// class's point indices `class` — or by the mean for h = 0; the sums of squared residuals
    /// land in `self.sum_sq`. All series share the points' phases, so the basis and the normal
    /// matrix are built and factored once. False when the normal equations are singular (fewer
    /// distinct phases than unknowns).
    fn residuals(
        &mut self,
        values: &[f64],
        len: usize,
        class: &[usize],
        trig: Option<(&[(f64, f64)], usize)>,
        h: usize,
    ) -> bool {
        let m = 2 * h + 1;
        let basis = &mut self.basis;
        basis.clear();
        for &i in class {
            basis.push(1.0);
            if let Some((t, stride)) = trig {
                for &(c, s) in &t[i * stride..i * stride + h] {
                    basis.push(c);
                    basis.push(s);
                }
            }
        }
        let upper = &mut self.upper;
        upper.clear();
        upper.resize(m * m, 0.0);
        normal_upper(upper, basis, m);
        let factor = &mut self.factor;
        factor.clear();
        for r in 0..m {
            for c in 0..m {
                factor.push(if c >= r {
                    upper[r * m + c]
                } else {
                    upper[c * m + r]
                });
            }
        }
        if !cholesky(factor, m) {
            return false;
        }
        self.coef.clear();
        self.coef.resize(values.len() / len * m, 0.0);
        for (v, coef) in values.chunks_exact(len).zip(self.coef.chunks_exact_mut(m)) {
            coefficients(v, basis, factor, m, coef);
        }
        residual_sums(
            values,
            len,
            basis,
            &self.coef,
            m,
            &mut self.interleaved,
            &mut self.sum_sq,
        );
        true
    }
}

/// Accumulates the upper triangle of the normal matrix BᵀB of the basis rows (m a row) into
/// `upper` (zeroed, m × m): each entry the same sum, in the same point order, as the full
/// product.
///
/// Register-blocked ([`blocked_sums`]): blocks of up to 16 entries of a row summed over all
/// points in accumulators before they are stored (each entry still adds its products one after
/// the other, in point order, from zero: the same rounding as adding into `upper` point by
/// point), so the compiler keeps a block in vector registers and `upper` is written once.
// compiled also for AVX2, chosen at run time: wider vectors of the same independent sums (no
// "+fma": Rust does not contract `a * b + c`, and no fused instruction may be picked either)
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn normal_upper(upper: &mut [f64], basis: &[f64], m: usize) {
    for r in 0..m {
        blocked_sums(&mut upper[r * m..(r + 1) * m], r, basis, m, |row, _| row[r]);
    }
}

/// `dst[c] = Σ_p weight(row_p, p) · row_p[c]` for the entries c ≥ `lo` of `dst` (length m),
/// over the basis rows `row_p` (m a row) in point order, each sum added up from zero one
/// product after the other (the same rounding as a loop over points adding into `dst`).
/// Entries are taken in blocks of 16, 12, 8 or 4 from the right end, a block that reaches
/// left of `lo` computing some entries it discards, so only the leftmost few entries of a
/// short row are summed one at a time.
fn blocked_sums(
    dst: &mut [f64],
    lo: usize,
    basis: &[f64],
    m: usize,
    weight: impl Fn(&[f64], usize) -> f64 + Copy,
) {
    let mut hi = m;
    while hi > lo {
        let w = hi - lo;
        let up = w.div_ceil(4) * 4;
        let width = if w >= 16 {
            16
        } else if up <= hi {
            up
        } else {
            w / 4 * 4
        };
        let start = hi - width;
        let from = start.max(lo);
        match width {
            16 => block::<16>(&mut dst[from..hi], from - start, start, basis, m, weight),
            12 => block::<12>(&mut dst[from..hi], from - start, start, basis, m, weight),
            8 => block::<8>(&mut dst[from..hi], from - start, start, basis, m, weight),
            4 => block::<4>(&mut dst[from..hi], from - start, start, basis, m, weight),
            _ => {
                // fewer than four entries at the left edge
                for (p, row) in basis.chunks_exact(m).enumerate() {
                    let x = weight(row, p);
                    for (d, c) in dst[lo..hi].iter_mut().zip(&row[lo..hi]) {
                        *d += x * c;
                    }
                }
                break;
            }
        }
        hi = start;
    }
}

/// One block of [`blocked_sums`]: the W entries from `start`, of which those from `skip` on
/// land in `dst`.
#[inline(always)]
fn block<const W: usize>(
    dst: &mut [f64],
    skip: usize,
    start: usize,
    basis: &[f64],
    m: usize,
    weight: impl Fn(&[f64], usize) -> f64,
) {
    let mut acc = [0.0; W];
    for (p, row) in basis.chunks_exact(m).enumerate() {
        let x = weight(row, p);
        let src: &[f64; W] = row[start..start + W].try_into().expect("W entries");
        for (a, c) in acc.iter_mut().zip(src) {
            *a += x * c;
        }
    }
    dst.copy_from_slice(&acc[skip..]);
}

/// Coefficients (into `coef`, length m) of the least-squares fit of series `v` on the basis
/// rows, given the Cholesky factor of the normal matrix: Bᵀv, then solved in place.
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn coefficients(v: &[f64], basis: &[f64], factor: &[f64], m: usize, coef: &mut [f64]) {
    coef.fill(0.0);
    // register blocks of entries summed over all points (each entry adding its products one
    // after the other in point order, from zero: the same rounding as point by point)
    blocked_sums(coef, 0, basis, m, |_, p| v[p]);
    cholesky_solve(factor, m, coef);
}

/// Sums of squared residuals (into `out`, one a series) of the fits with coefficients `coef`
/// (m a series) of the series in `values` (`len` points a series) on the basis rows: each
/// point's fitted value summed over the basis in order from −0.0, the squares added in point
/// order from zero. Up to four series at once, their coefficients interleaved in `work`, so
/// the four sums of a point are one vector operation a basis entry (each series' sum still
/// the same operations in the same order as one series alone).
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn residual_sums(
    values: &[f64],
    len: usize,
    basis: &[f64],
    coef: &[f64],
    m: usize,
    work: &mut Vec<[f64; 4]>,
    out: &mut Vec<f64>,
) {
    let series = coef.len() / m;
    out.clear();
    for g in (0..series).step_by(4) {
        let w = (series - g).min(4);
        work.clear();
        work.extend(
            (0..m)
                .map(|k| std::array::from_fn(|j| if j < w { coef[(g + j) * m + k] } else { 0.0 })),
        );
        let mut total = [0.0; 4];
        for (p, row) in basis.chunks_exact(m).enumerate() {
            let mut fitted = [-0.0; 4];
            for (b, c) in row.iter().zip(work.iter()) {
                for (f, c) in fitted.iter_mut().zip(c) {
                    *f += b * c;
                }
            }
            for j in 0..w {
                let e = values[(g + j) * len + p] - fitted[j];
                total[j] += e * e;
            }
        }
        out.extend_from_slice(&total[..w]);
    }
}

/// In-place Cholesky factor (lower triangle) of the symmetric positive definite m × m matrix
/// `a` (row-major); false if it is not safely positive.
fn cholesky(a: &mut [f64], m: usize) -> bool {
    let scale = (0..m).fold(0.0_f64, |s, i| s.max(a[i * m + i]));
    for j in 0..m {
        let (_, from_j) = a.split_at_mut(j * m);
        let (row_j, below) = from_j.split_at_mut(m);
        let mut d = row_j[j];
        for &ajk in &row_j[..j] {
            d -= ajk * ajk;
        }
        if d.is_nan() || d <= 1e-9 * scale {
            return false;
        }
        let d = d.sqrt();
        row_j[j] = d;
        let lj = &row_j[..j];
        for row_i in below.chunks_exact_mut(m) {
            let mut s = row_i[j];
            for (aik, ajk) in row_i[..j].iter().zip(lj) {
                s -= aik * ajk;
            }
            row_i[j] = s / d;
        }
    }
    true
}

/// Solves `L Lᵀ x = b` in place with the factor of [`cholesky`].
fn cholesky_solve(a: &[f64], m: usize, b: &mut [f64]) {
    for i in 0..m {
        let (solved, rest) = b.split_at_mut(i);
        let mut bi = rest[0];
        for (aik, bk) in a[i * m..i * m + i].iter().zip(solved.iter()) {
            bi -= aik * bk;
        }
        rest[0] = bi / a[i * m + i];
    }
    for i in (0..m).rev() {
        let (head, solved) = b.split_at_mut(i + 1);
        let mut bi = head[i];
        for (k, bk) in (i + 1..m).zip(solved.iter()) {
            bi -= a[k * m + i] * bk;
        }
        head[i] = bi / a[i * m + i];
    }
}

/// Number of clusters of `points` (leader clustering: a point joins the first cluster whose
/// leader lies within `tolerance` in the scaled rms distance, else founds a new one).
///
/// Only whether some leader is near matters for the count, and a near leader has
/// ((a_f − b_f)/s_f)²/k ≤ tolerance² on the first used coordinate f alone (the terms are ≥ 0),
/// so the leaders are kept in cells of width w = 2·tolerance·√k·s_f along that coordinate and
/// a point is compared only with the leaders of its cell and the two beside it: the same
/// comparisons that can succeed as against every leader, the same count (the factor 2 leaves
/// room for rounding; tested against the scan of every leader), O(N) instead of O(N·leaders)
/// for a spread-out section. Scales or points the cells cannot index fall back to that scan.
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
    // cells along the first used coordinate, when every point has a cell index that an i64
    // holds exactly
    let cells = used.first().and_then(|&f| {
        let width = 2.0 * tolerance * k.sqrt() * scale[f];
        let limit = 2f64.powi(52);
        let index: Option<Vec<i64>> = points
            .iter()
            .map(|p| {
                let x = (p[f] / width).floor();
                (width > 0.0 && width.is_finite() && x.abs() < limit).then_some(x as i64)
            })
            .collect();
        index
    });
    let Some(cell) = cells else {
        let mut leaders: Vec<[f64; D]> = Vec::new();
        for p in points {
            if !leaders.iter().any(|l| near(l, p)) {
                leaders.push(*p);
            }
        }
        return leaders.len();
    };
    let mut leaders: std::collections::HashMap<i64, Vec<[f64; D]>> =
        std::collections::HashMap::new();
    let mut count = 0;
    for (p, &c) in points.iter().zip(&cell) {
        let joins = [c - 1, c, c + 1].iter().any(|c| {
            leaders
                .get(c)
                .is_some_and(|ls| ls.iter().any(|l| near(l, p)))
        });
        if !joins {
            leaders.entry(c).or_default().push(*p);
            count += 1;
        }
    }
    count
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

    // ---- the period test as it was before its class fits shared their buffers (flat
    // matrices, no per-class vectors): kept to show the new one gives the same bits
    fn reference_period_test<const D: usize>(
        points: &[[f64; D]],
        other_phase: Option<&[f64]>,
        scale: [f64; D],
        tolerance: f64,
        max_period: u32,
    ) -> PeriodTest {
        let used: Vec<usize> = (0..D).filter(|&i| scale[i] > 0.0).collect();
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
        let (period, residuals) =
            scan_periods(n_pts, used.len(), tolerance, max_period, |n, r, sum_sq| {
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
                        match reference_fit_residuals(&values, phases.as_deref(), h) {
                            Some(res) => break res,
                            None => h -= 1, // h = 0 (the mean) always succeeds
                        }
                    }
                };
                for res in &sum_sq_per_component {
                    *sum_sq += res;
                }
                idx.len()
            });
        PeriodTest {
            period,
            residuals,
            harmonics: harmonics_n1,
            points: n_pts,
        }
    }

    // (cos, sin) of j·2π·phase of one point, j = 1 … [`MAX_HARMONICS`].
    type Harmonics = [(f64, f64); MAX_HARMONICS];

    // Sums of squared residuals of the least-squares fits of each series in `values` by a Fourier
    // series with `h` harmonics of the points' phase (`trig`, each point's [`Harmonics`]); the
    // mean for h = 0. All series share the points' phases, so the basis and the normal matrix are
    // built and factored once. None when the normal equations are singular (fewer distinct phases
    // than unknowns).
    fn reference_fit_residuals(
        values: &[Vec<f64>],
        trig: Option<&[&Harmonics]>,
        h: usize,
    ) -> Option<Vec<f64>> {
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
        let factor = reference_cholesky(ata)?;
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
                    let coef = reference_cholesky_solve(&factor, atb);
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

    // Cholesky factor of a symmetric positive definite matrix; None if not safely positive.
    fn reference_cholesky(mut a: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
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

    // Solves `L Lᵀ x = b` with the factor of the reference Cholesky.
    fn reference_cholesky_solve(a: &[Vec<f64>], mut b: Vec<f64>) -> Vec<f64> {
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
    /// The leader clustering as it was: every point against every leader.
    fn reference_cluster_count<const D: usize>(
        points: &[[f64; D]],
        scale: [f64; D],
        tolerance: f64,
    ) -> usize {
        let used: Vec<usize> = (0..D).filter(|&i| scale[i] > 0.0).collect();
        let k = used.len().max(1) as f64;
        let near = |a: &[f64; D], b: &[f64; D]| -> bool {
            let s: f64 = used
                .iter()
                .map(|&i| ((a[i] - b[i]) / scale[i]).powi(2))
                .sum();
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

    #[test]
    fn cells_give_the_cluster_count_of_the_scan_of_every_leader() {
        // a torus section (a closed curve), a period-3 orbit with jitter, points spaced at
        // exactly the tolerance (the edge of "near"), repeats, negative values
        let mut s = 0x1234_5678_u64;
        let mut uniform = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut sets: Vec<Vec<[f64; 4]>> = Vec::new();
        sets.push(
            (0..3000)
                .map(|j| {
                    let t = j as f64 * 0.618_033_988_749_895 * 2.0 * PI;
                    [
                        1e-5 * t.cos(),
                        3e-3 * t.sin(),
                        -2e-5 + 1e-6 * (2.0 * t).cos(),
                        0.0,
                    ]
                })
                .collect(),
        );
        sets.push(
            (0..2000)
                .map(|j| {
                    let c = (j % 3) as f64;
                    [
                        c * 1e-5 + 1e-9 * uniform(),
                        -c * 1e-3 + 1e-7 * uniform(),
                        0.0,
                        1.0,
                    ]
                })
                .collect(),
        );
        sets.push((0..500).map(|j| [j as f64 * 1e-3, 0.0, 0.0, 0.0]).collect());
        sets.push(
            (0..500)
                .map(|j| [(j % 7) as f64 * -0.5, (j % 5) as f64, 0.0, 0.0])
                .collect(),
        );
        sets.push(
            (0..1000)
                .map(|_| [uniform() - 0.5, uniform(), uniform(), uniform()])
                .collect(),
        );
        for (n, points) in sets.iter().enumerate() {
            let mut lo = [f64::INFINITY; 4];
            let mut hi = [f64::NEG_INFINITY; 4];
            for p in points {
                for i in 0..4 {
                    lo[i] = lo[i].min(p[i]);
                    hi[i] = hi[i].max(p[i]);
                }
            }
            let range: [f64; 4] = std::array::from_fn(|i| hi[i] - lo[i]);
            for scale in [
                range,
                [range[0], 0.0, range[2], 1.0],
                [0.0, range[1], 0.0, 0.0],
                [1e-3; 4],
            ] {
                for tolerance in [0.0, 1e-3, 2e-3, 0.05, 0.3, 1e300, f64::NAN] {
                    assert_eq!(
                        cluster_count(points, scale, tolerance),
                        reference_cluster_count(points, scale, tolerance),
                        "set {n}, scale {scale:?}, tolerance {tolerance}"
                    );
                }
            }
        }
        // NaN coordinates take the scan of every leader
        let with_nan = [[0.0, 1.0], [f64::NAN, 1.0], [0.0, 1.0]];
        assert_eq!(
            cluster_count(&with_nan, [1.0, 1.0], 1e-3),
            reference_cluster_count(&with_nan, [1.0, 1.0], 1e-3)
        );
    }

    #[test]
    fn period_test_gives_the_bits_of_the_per_class_vector_version() {
        // a torus-like section (two incommensurate phases), a period-3 one with noise, points
        // with few distinct phases (singular normal equations: the fit drops harmonics), and
        // a zero-size component
        let golden = (5f64.sqrt() - 1.0) / 2.0;
        // (section points, the other clock's phase at each)
        type Case = (Vec<[f64; 4]>, Option<Vec<f64>>);
        let mut cases: Vec<Case> = Vec::new();
        for n_pts in [42usize, 199, 61, 7] {
            let phase: Vec<f64> = (0..n_pts).map(|k| (k as f64 * golden).fract()).collect();
            let pts: Vec<[f64; 4]> = (0..n_pts)
                .map(|k| {
                    let p = 2.0 * PI * phase[k];
                    let q = 2.0 * PI * (k as f64 * 0.2098).fract();
                    [
                        1e-5 * (p.cos() + 0.3 * (2.0 * p).sin() + 0.05 * q.cos()),
                        2e-3 * (p.sin() - 0.1 * (3.0 * p).cos()),
                        7e-6 * (q + p).sin(),
                        0.0,
                    ]
                })
                .collect();
            cases.push((pts.clone(), Some(phase)));
            cases.push((pts, None));
        }
        let p3: Vec<[f64; 4]> = (0..90)
            .map(|k| {
                let v = [1.0, -0.5, 0.25][k % 3] + 1e-7 * ((k * 7919) % 13) as f64;
                [v, 2.0 * v, -v, 0.5]
            })
            .collect();
        let p3_phase: Vec<f64> = (0..90).map(|k| (k as f64 * 0.31).fract()).collect();
        cases.push((p3.clone(), None));
        cases.push((p3, Some(p3_phase)));
        let few: Vec<[f64; 4]> = (0..120)
            .map(|k| {
                [
                    ((k % 5) as f64).sin(),
                    (k as f64).cos(),
                    0.1 * k as f64,
                    1.0,
                ]
            })
            .collect();
        let few_phase: Vec<f64> = (0..120).map(|k| (k % 5) as f64 / 5.0).collect();
        cases.push((few, Some(few_phase)));
        for (pts, phase) in &cases {
            let scale = [2e-5, 4e-3, 1.4e-5, 0.0];
            for (tolerance, max_period) in [(1e-3, 12), (1e-9, 12), (0.5, 3)] {
                let new = period_test(&pts[..], phase.as_deref(), scale, tolerance, max_period);
                let old =
                    reference_period_test(&pts[..], phase.as_deref(), scale, tolerance, max_period);
                assert_eq!(new.period, old.period);
                assert_eq!(new.harmonics, old.harmonics);
                assert_eq!(new.points, old.points);
                let bits =
                    |r: &PeriodTest| r.residuals.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&new), bits(&old), "{} points", pts.len());
            }
        }
    }
}
