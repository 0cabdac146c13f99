//! Geometry of a Poincaré section: correlation dimension and closed-curve test.
//!
//! * **Correlation dimension** D₂ (Grassberger & Procaccia, *Phys. Rev. Lett.* 50 (1983) 346):
//!   the slope of ln C(r) against ln r, C(r) the share of point pairs closer than r, fitted over
//!   the small-distance range where C runs from [`CORRELATION_LOW`] to [`CORRELATION_HIGH`]
//!   (coordinates scaled by the attractor's size per component). Period-n: D₂ ≈ 0 (clusters);
//!   a two-frequency torus: a closed curve, D₂ ≈ 1; a cloud: D₂ > 1.
//! * **Closed-curve test**: the points projected on their two principal axes and ordered by
//!   angle about their centroid; the length of that closed polygon over the perimeter of the
//!   points' convex hull is ≈ 1 for a smooth star-shaped closed curve and grows with the number
//!   of points for a cloud.
//!
//! With few points (< [`MIN_POINTS`]) no geometry is reported.

use serde::{Deserialize, Serialize};

/// Fewest section points for a geometry verdict.
pub const MIN_POINTS: usize = 100;
/// Most points used (the last ones), so the pair count stays ≈ 10⁶.
pub const MAX_POINTS: usize = 1500;
/// Lower end of the correlation-sum range of the D₂ fit.
pub const CORRELATION_LOW: f64 = 0.002;
/// Upper end of the correlation-sum range of the D₂ fit.
pub const CORRELATION_HIGH: f64 = 0.05;

/// Shape of the section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// A smooth closed curve: D₂ within 0.35 of 1 and the ordering ratio below 1.5.
    ClosedCurve,
    /// A cloud: D₂ above 1.5.
    Cloud,
    /// Neither.
    Undetermined,
}

/// Geometry of one section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionGeometry {
    /// Section analysed.
    pub clock: String,
    /// Points used.
    pub points: usize,
    /// Correlation dimension D₂.
    pub correlation_dimension: f64,
    /// Standard error of the D₂ slope.
    pub dimension_uncertainty: f64,
    /// Angle-ordered polygon length over the convex-hull perimeter.
    pub ordering_ratio: f64,
    /// The verdict.
    pub shape: Shape,
}

/// Geometry of section points (`scale`: attractor size per component; zero components are
/// ignored). `None` with fewer than [`MIN_POINTS`] points or a degenerate set.
pub fn section_geometry<const D: usize>(
    clock: &str,
    points: &[[f64; D]],
    scale: [f64; D],
) -> Option<SectionGeometry> {
    if points.len() < MIN_POINTS {
        return None;
    }
    let pts: Vec<Vec<f64>> = points[points.len().saturating_sub(MAX_POINTS)..]
        .iter()
        .map(|p| {
            (0..D)
                .filter(|&i| scale[i] > 0.0)
                .map(|i| p[i] / scale[i])
                .collect()
        })
        .collect();
    let n = pts.len();
    let PairDistances {
        d2,
        has_nan,
        every_16th,
    } = pair_distances(&pts);
    let pairs = d2.len();
    let lo = ((CORRELATION_LOW * pairs as f64) as usize).max(10);
    let hi = (CORRELATION_HIGH * pairs as f64) as usize;
    if hi <= lo + 4 || hi >= pairs {
        return None;
    }
    // Only the order statistics d2[lo], d2[hi] of the sorted distances and the counts below 17
    // radii ≤ about r_hi are needed, and those lie in the smallest few per cent of the
    // distances: the selections and the counting pass run on the distances up to a cut above
    // d2[hi] (`SmallDistances`), which give exactly what a full sort and binary searches give.
    let mut small = SmallDistances::from_scan(&d2, hi, has_nan, every_16th);
    let mut below_cut = std::mem::take(&mut small.values);
    let (below, &mut d2_hi, _) = below_cut.select_nth_unstable_by(hi, f64::total_cmp);
    let d2_lo = *below.select_nth_unstable_by(lo, f64::total_cmp).1;
    if d2_lo <= 0.0 {
        return None;
    }
    let (r_lo, r_hi) = (d2_lo.sqrt().ln(), d2_hi.sqrt().ln());
    if r_hi <= r_lo {
        return None;
    }
    let log_radii: Vec<f64> = (0..=16)
        .map(|k| r_lo + (r_hi - r_lo) * k as f64 / 16.0)
        .collect();
    let radii2: Vec<f64> = log_radii.iter().map(|lr| (2.0 * lr).exp()).collect();
    let counts = small.counts_below(&below_cut, &d2, &radii2);
    let (mut u, mut v) = (Vec::new(), Vec::new());
    for (lr, count) in log_radii.iter().zip(counts) {
        if count > 0 {
            u.push(*lr);
            v.push((count as f64 / pairs as f64).ln());
        }
    }
    let (_, slope, rss) = super::alignment::fit_line(&u, &v);
    let mu = u.iter().sum::<f64>() / u.len() as f64;
    let suu: f64 = u.iter().map(|x| (x - mu).powi(2)).sum();
    let se = if u.len() > 2 && suu > 0.0 {
        (rss / (u.len() - 2) as f64 / suu).sqrt()
    } else {
        f64::NAN
    };
    let ratio = ordering_ratio(&pts);
    let shape = if (slope - 1.0).abs() <= 0.35 && ratio < 1.5 {
        Shape::ClosedCurve
    } else if slope > 1.5 {
        Shape::Cloud
    } else {
        Shape::Undetermined
    };
    Some(SectionGeometry {
        clock: clock.to_string(),
        points: n,
        correlation_dimension: slope,
        dimension_uncertainty: se,
        ordering_ratio: ratio,
        shape,
    })
}

/// The squared pair distances with what [`SmallDistances`] reads of them, gathered while each
/// row is in cache (they were two more passes over the ~10⁶ distances).
struct PairDistances {
    d2: Vec<f64>,
    /// Some distance is NaN.
    has_nan: bool,
    /// `d2[0], d2[16], d2[32], …`
    every_16th: Vec<f64>,
}

/// The squared distances of every pair `(i, j > i)` of `pts` (all of one dimension), in that
/// order: `((Δ₀² + Δ₁²) + Δ₂²) + …`, the sum `Iterator::sum` forms over the coordinates (its
/// `-0.0` start adds nothing to a square). Formed a coordinate at a time for a point against
/// all later ones (contiguous columns, vectorised), the same operations in the same order.
fn pair_distances(pts: &[Vec<f64>]) -> PairDistances {
    let n = pts.len();
    let k = pts.first().map_or(0, |p| p.len());
    let columns: Vec<Vec<f64>> = (0..k).map(|c| pts.iter().map(|p| p[c]).collect()).collect();
    let pairs = n * n.saturating_sub(1) / 2;
    let mut d2: Vec<f64> = Vec::with_capacity(pairs);
    let mut every_16th: Vec<f64> = Vec::with_capacity(pairs.div_ceil(16));
    let mut has_nan = false;
    let mut row = vec![0.0; n];
    for i in 0..n {
        let row = &mut row[..n - i - 1];
        if k == 0 {
            row.fill(std::iter::empty::<f64>().sum());
        }
        for (c, column) in columns.iter().enumerate() {
            let a = column[i];
            let later = &column[i + 1..];
            if c == 0 {
                for (s, b) in row.iter_mut().zip(later) {
                    *s = (a - b) * (a - b);
                }
            } else {
                for (s, b) in row.iter_mut().zip(later) {
                    *s += (a - b) * (a - b);
                }
            }
        }
        has_nan |= row.iter().fold(false, |nan, x| nan | x.is_nan());
        // the row's values whose index in d2 is a multiple of 16
        let first = d2.len().next_multiple_of(16) - d2.len();
        every_16th.extend(row.iter().skip(first).step_by(16));
        d2.extend_from_slice(row);
    }
    PairDistances {
        d2,
        has_nan,
        every_16th,
    }
}

/// The squared distances up to a cut, in their order, with more than `rank + 1` of them: every
/// value left out is above the cut, so the k-th smallest of these is the k-th smallest of all
/// for k ≤ rank. The cut is an order statistic of every 16th value, at about 1.3 × the share
/// `rank` is of all plus a margin; where that cut keeps too few, all the values.
struct SmallDistances {
    values: Vec<f64>,
    cut: f64,
    /// All values kept (the cut is then meaningless).
    complete: bool,
}

impl SmallDistances {
    /// [`SmallDistances::from_scan`] with the scan done here (tests).
    #[cfg(test)]
    fn new(d2: &[f64], rank: usize) -> Self {
        let has_nan = d2.iter().any(|x| x.is_nan());
        let every_16th = d2.iter().step_by(16).copied().collect();
        SmallDistances::from_scan(d2, rank, has_nan, every_16th)
    }

    /// The smallest distances of `d2` (see the type), given whether `d2` holds a NaN and its
    /// every 16th value (`d2[0], d2[16], …`: the sample the cut is taken from).
    fn from_scan(d2: &[f64], rank: usize, has_nan: bool, mut sample: Vec<f64>) -> Self {
        let all = || SmallDistances {
            values: d2.to_vec(),
            cut: f64::INFINITY,
            complete: true,
        };
        // `total_cmp` puts a NaN of either sign beyond every number: with one, the full set
        if has_nan {
            return all();
        }
        let share = (rank + 1) as f64 / d2.len() as f64;
        let at = ((1.3 * share * sample.len() as f64) as usize + 32).min(sample.len());
        if at >= sample.len() {
            return all();
        }
        let cut = *sample.select_nth_unstable_by(at, f64::total_cmp).1;
        let values: Vec<f64> = d2.iter().copied().filter(|&x| x <= cut).collect();
        if values.len() <= rank + 1 {
            return all();
        }
        SmallDistances {
            values,
            cut,
            complete: false,
        }
    }
}

impl SmallDistances {
    /// [`counts_below`] over all the distances `d2` for `thresholds`, from `kept` (these
    /// distances' values, in any order) where that gives the same: every distance left out is
    /// above the cut, so where the cut is at or above every threshold they count below none
    /// of them; a threshold above the cut (the largest radius² can round an ulp above the
    /// `d2[hi]` it came from) counts all of `d2`.
    fn counts_below(&self, kept: &[f64], d2: &[f64], thresholds: &[f64]) -> Vec<usize> {
        let top = thresholds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if self.complete || top <= self.cut {
            counts_below(kept, thresholds)
        } else {
            counts_below(d2, thresholds)
        }
    }
}

/// For each of `thresholds` (non-decreasing in exact arithmetic, not necessarily in floating
/// point), the number of `values` strictly below it: what `partition_point(|x| x < t)` on the
/// sorted values returns, in one pass.
fn counts_below(values: &[f64], thresholds: &[f64]) -> Vec<usize> {
    let top = thresholds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sorted: Vec<f64> = thresholds.to_vec();
    sorted.sort_by(f64::total_cmp);
    // histogram[b]: values with exactly b sorted thresholds ≤ them
    let mut histogram = vec![0usize; sorted.len() + 1];
    for &x in values {
        if x >= top {
            histogram[sorted.len()] += 1;
        } else {
            histogram[sorted.partition_point(|t| *t <= x)] += 1;
        }
    }
    thresholds
        .iter()
        .map(|t| {
            // x < t  ⇔  #{s ≤ x} ≤ #{s < t}  (t is itself one of the thresholds)
            let strictly_below = sorted.partition_point(|s| s < t);
            histogram[..=strictly_below].iter().sum()
        })
        .collect()
}

/// Angle-ordered closed polygon length over convex-hull perimeter, in the plane of the two
/// principal axes.
fn ordering_ratio(pts: &[Vec<f64>]) -> f64 {
    let n = pts.len();
    let d = pts[0].len();
    let mean: Vec<f64> = (0..d)
        .map(|k| pts.iter().map(|p| p[k]).sum::<f64>() / n as f64)
        .collect();
    let mut cov = vec![vec![0.0; d]; d];
    for p in pts {
        for a in 0..d {
            for b in 0..d {
                cov[a][b] += (p[a] - mean[a]) * (p[b] - mean[b]);
            }
        }
    }
    // two leading principal axes by power iteration with deflation
    let mut axes: Vec<Vec<f64>> = Vec::new();
    for _ in 0..2.min(d) {
        let mut v: Vec<f64> = (0..d).map(|k| 1.0 + k as f64 * 0.37).collect();
        for _ in 0..200 {
            let mut w: Vec<f64> = (0..d)
                .map(|a| (0..d).map(|b| cov[a][b] * v[b]).sum())
                .collect();
            for ax in &axes {
                let dot: f64 = w.iter().zip(ax).map(|(x, y)| x * y).sum();
                w.iter_mut().zip(ax).for_each(|(x, y)| *x -= dot * y);
            }
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm == 0.0 {
                break;
            }
            v = w.into_iter().map(|x| x / norm).collect();
        }
        axes.push(v);
    }
    let plane: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let c: Vec<f64> = p.iter().zip(&mean).map(|(a, m)| a - m).collect();
            let proj = |ax: &Vec<f64>| c.iter().zip(ax).map(|(a, b)| a * b).sum::<f64>();
            (proj(&axes[0]), axes.get(1).map(proj).unwrap_or(0.0))
        })
        .collect();
    // a stable sort by the angle, each angle computed once
    let mut keyed: Vec<(f64, (f64, f64))> = plane.iter().map(|&p| (p.1.atan2(p.0), p)).collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
    let by_angle: Vec<(f64, f64)> = keyed.into_iter().map(|(_, p)| p).collect();
    let perimeter = |poly: &[(f64, f64)]| -> f64 {
        (0..poly.len())
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
            })
            .sum()
    };
    let hull = convex_hull(&plane);
    let p_hull = perimeter(&hull);
    if p_hull > 0.0 {
        perimeter(&by_angle) / p_hull
    } else {
        f64::INFINITY
    }
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
fn convex_hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for &q in &p {
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
            hull.pop();
        }
        hull.push(q);
    }
    let lower = hull.len() + 1;
    for &q in p.iter().rev().skip(1) {
        while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
            hull.pop();
        }
        hull.push(q);
    }
    hull.pop();
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fixed-seed 64-bit linear congruential states (Knuth's MMIX constants).
    fn lcg(mut seed: u64) -> impl FnMut() -> u64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            seed
        }
    }

    /// Uniform draws in [0, 1) from the top 53 bits of [`lcg`]'s states.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = lcg(seed);
        move || (state() >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn circle_is_a_closed_curve_and_a_filled_disc_is_a_cloud() {
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let circle: Vec<[f64; 2]> = (0..800)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 * golden).fract();
                [a.cos(), 0.5 * a.sin()]
            })
            .collect();
        let g = section_geometry("test", &circle, [2.0, 1.0]).unwrap();
        assert_eq!(g.shape, Shape::ClosedCurve, "{g:?}");
        assert!((g.correlation_dimension - 1.0).abs() < 0.15, "{g:?}");
        // a disc filled uniformly at random (fixed seed): dimension 2
        let mut draw = uniform(7);
        let disc: Vec<[f64; 2]> = (0..800)
            .map(|_| {
                let a = std::f64::consts::TAU * draw();
                let r = draw().sqrt();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let g = section_geometry("test", &disc, [2.0, 2.0]).unwrap();
        assert_eq!(g.shape, Shape::Cloud, "{g:?}");
        assert!((g.correlation_dimension - 2.0).abs() < 0.3, "{g:?}");
        assert!(g.ordering_ratio > 5.0, "{g:?}");
    }

    /// D₂ and its fit as the full sort of every squared distance and binary searches on it
    /// give (how it was computed first).
    fn sorted_dimension<const D: usize>(points: &[[f64; D]], scale: [f64; D]) -> Option<[u64; 2]> {
        let pts: Vec<Vec<f64>> = points[points.len().saturating_sub(MAX_POINTS)..]
            .iter()
            .map(|p| (0..D).map(|i| p[i] / scale[i]).collect())
            .collect();
        let mut d2 = Vec::new();
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                d2.push(
                    (0..D)
                        .map(|k| (pts[i][k] - pts[j][k]) * (pts[i][k] - pts[j][k]))
                        .sum::<f64>(),
                );
            }
        }
        d2.sort_by(f64::total_cmp);
        let pairs = d2.len();
        let lo = ((CORRELATION_LOW * pairs as f64) as usize).max(10);
        let hi = (CORRELATION_HIGH * pairs as f64) as usize;
        if hi <= lo + 4 || hi >= pairs || d2[lo] <= 0.0 {
            return None;
        }
        let (r_lo, r_hi) = (d2[lo].sqrt().ln(), d2[hi].sqrt().ln());
        if r_hi <= r_lo {
            return None;
        }
        let (mut u, mut v) = (Vec::new(), Vec::new());
        for k in 0..=16 {
            let lr = r_lo + (r_hi - r_lo) * k as f64 / 16.0;
            let count = d2.partition_point(|x| *x < (2.0 * lr).exp());
            if count > 0 {
                u.push(lr);
                v.push((count as f64 / pairs as f64).ln());
            }
        }
        let (_, slope, rss) = crate::analysis::alignment::fit_line(&u, &v);
        Some([slope.to_bits(), rss.to_bits()])
    }

    #[test]
    fn the_dimension_from_the_smallest_distances_is_the_full_sorts_bit_for_bit() {
        let mut draw = uniform(3);
        let mut sets: Vec<Vec<[f64; 3]>> = Vec::new();
        // a cloud, a noisy closed curve, period-3 clusters with ties, more points than used
        sets.push((0..900).map(|_| [draw(), draw(), draw()]).collect());
        sets.push(
            (0..1200)
                .map(|k| {
                    let a = 0.01 * k as f64;
                    [a.cos(), a.sin(), 1e-3 * draw()]
                })
                .collect(),
        );
        sets.push(
            (0..600)
                .map(|k| {
                    let c = (k % 3) as f64;
                    [c + 1e-6 * draw(), -c, 0.5 * c]
                })
                .collect(),
        );
        sets.push((0..2000).map(|_| [draw(), draw().powi(8), 0.0]).collect());
        // a few far outliers: the sample's cut keeps too few, so every distance is kept
        let mut outliers: Vec<[f64; 3]> = (0..150).map(|_| [draw(), 0.0, 0.0]).collect();
        outliers.extend((0..150).map(|k| [1e6 * k as f64, 1.0, 1.0]));
        sets.push(outliers);
        for (i, set) in sets.iter().enumerate() {
            let scale = [1.0, 1.0, 1.0];
            let fast = section_geometry("test", set, scale);
            let reference = sorted_dimension(set, scale);
            match (fast, reference) {
                (Some(g), Some([slope, _])) => {
                    assert_eq!(g.correlation_dimension.to_bits(), slope, "set {i}: {g:?}")
                }
                (None, None) => {}
                (g, r) => panic!("set {i}: {g:?} vs {r:?}"),
            }
        }
    }

    #[test]
    fn the_smallest_distances_hold_every_order_statistic_up_to_the_rank() {
        let mut draw = uniform(5);
        let random: Vec<f64> = (0..20_000).map(|_| draw()).collect();
        // every 16th value (the sample) tiny, the rest large: the sample's cut keeps 1/16 only
        let adversarial: Vec<f64> = (0..16_000)
            .map(|i| {
                if i % 16 == 0 {
                    1e-9 * i as f64
                } else {
                    1.0 + i as f64
                }
            })
            .collect();
        let mut with_nan = random.clone();
        with_nan[77] = -f64::NAN;
        let ties: Vec<f64> = (0..20_000).map(|i| (i % 7) as f64).collect();
        for (name, values, rank, complete) in [
            ("random", &random, 1000, false),
            ("adversarial", &adversarial, 2000, true),
            ("NaN", &with_nan, 1000, true),
            ("ties", &ties, 2000, false),
        ] {
            let small = SmallDistances::new(values, rank);
            assert_eq!(small.complete, complete, "{name}");
            assert!(small.values.len() > rank + 1, "{name}");
            if !complete {
                assert!(
                    small.values.len() < values.len(),
                    "{name}: nothing left out"
                );
                let kept = values.iter().filter(|&&x| x <= small.cut).count();
                assert_eq!(kept, small.values.len(), "{name}");
            }
            let mut all = values.clone();
            all.sort_by(f64::total_cmp);
            let mut kept = small.values.clone();
            kept.sort_by(f64::total_cmp);
            for k in 0..=rank {
                assert_eq!(kept[k].to_bits(), all[k].to_bits(), "{name}: rank {k}");
            }
        }
    }

    #[test]
    fn counts_from_the_smallest_distances_are_counts_over_all_of_them() {
        let mut draw = uniform(3);
        let values: Vec<f64> = (0..20_000).map(|_| draw()).collect();
        let small = SmallDistances::new(&values, 1000);
        assert!(!small.complete);
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let reference = |t: &[f64]| -> Vec<usize> {
            t.iter()
                .map(|t| sorted.partition_point(|x| x < t))
                .collect()
        };
        let cut = small.cut;
        // thresholds at and below the cut: counted on the kept distances alone
        let inside = [0.1 * cut, 0.5 * cut, cut];
        assert_eq!(
            small.counts_below(&small.values, &values, &inside),
            reference(&inside)
        );
        // one threshold above the cut (distances between the cut and it exist): the kept
        // distances alone would miss those, the fallback counts them
        let above = [0.5 * cut, 1.5 * cut];
        assert!(values.iter().any(|&x| x > cut && x < 1.5 * cut));
        assert_ne!(counts_below(&small.values, &above), reference(&above));
        assert_eq!(
            small.counts_below(&small.values, &values, &above),
            reference(&above)
        );
    }

    #[test]
    fn pair_distances_are_the_coordinate_sums_pair_by_pair() {
        let mut draw = uniform(9);
        let mut next = || draw() - 0.5;
        for (n, k, nan) in [
            (0, 3, false),
            (1, 2, false),
            (2, 1, false),
            (5, 0, false),
            (37, 2, false),
            (150, 3, false),
            (211, 4, false),
            (90, 2, true),
        ] {
            let mut pts: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..k).map(|_| next() * 1e3).collect())
                .collect();
            if nan {
                pts[n / 2][1] = f64::NAN;
            }
            // the reference: the pair loop as first written
            let mut expected = Vec::new();
            for i in 0..n {
                for j in i + 1..n {
                    let s: f64 = pts[i]
                        .iter()
                        .zip(&pts[j])
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum();
                    expected.push(s);
                }
            }
            let got = pair_distances(&pts);
            assert_eq!(got.d2.len(), expected.len(), "{n} points");
            for (g, e) in got.d2.iter().zip(&expected) {
                assert_eq!(g.to_bits(), e.to_bits(), "{n} points in {k} dimensions");
            }
            assert_eq!(got.has_nan, nan, "{n} points");
            assert_eq!(got.has_nan, expected.iter().any(|x| x.is_nan()));
            let sample: Vec<u64> = expected.iter().step_by(16).map(|x| x.to_bits()).collect();
            let every_16th: Vec<u64> = got.every_16th.iter().map(|x| x.to_bits()).collect();
            assert_eq!(every_16th, sample, "{n} points: the sample");
        }
    }

    #[test]
    fn counts_below_equals_binary_search_on_the_sorted_values() {
        // the reference: a full sort and `partition_point`, as the correlation sum was computed
        // before; values with many ties and thresholds out of order and repeated
        let mut state = lcg(11);
        let mut next = || ((state() >> 40) % 97) as f64 * 0.25;
        let values: Vec<f64> = (0..5000).map(|_| next()).collect();
        let thresholds = [3.0, 0.0, 7.25, 7.25, 24.25, 30.0, 11.1, -1.0, 0.25];
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let expected: Vec<usize> = thresholds
            .iter()
            .map(|t| sorted.partition_point(|x| x < t))
            .collect();
        assert_eq!(counts_below(&values, &thresholds), expected);
    }
}
