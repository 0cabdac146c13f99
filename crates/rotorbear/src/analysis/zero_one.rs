//! The 0–1 test for chaos, correlation method.
//!
//! Gottwald & Melbourne, "On the implementation of the 0–1 test for chaos", *SIAM J. Appl.
//! Dyn. Syst.* 8 (2009) 129–145. For an observable φ(j), j = 1 … N, and a frequency c:
//!
//! ```text
//! p_c(n) = Σ_{j≤n} φ(j) cos jc,   q_c(n) = Σ_{j≤n} φ(j) sin jc
//! M_c(n) = mean_j [ (p_c(j+n) − p_c(j))² + (q_c(j+n) − q_c(j))² ],   n ≤ n_cut = N/10
//! D_c(n) = M_c(n) − (Eφ)² (1 − cos nc)/(1 − cos c)            (Eq. 3.4 of the paper)
//! K_c    = corr(n, D_c(n))                                    (correlation method, §3.2)
//! ```
//!
//! K is the median of K_c over 100 values of c drawn uniformly in (π/5, 4π/5) (a fixed seed,
//! so results are reproducible); K ≈ 0 for regular, K ≈ 1 for chaotic dynamics. The test
//! assumes the data are not oversampled (§5 of the paper): feed it stroboscopic or map samples,
//! not a finely sampled flow.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Settings of the 0–1 test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroOneSettings {
    /// Number of c values (100 in Gottwald & Melbourne 2009).
    pub c_count: usize,
    /// Seed of the c draw.
    pub seed: u64,
    /// At most this many of the last samples are used (the cost is O(N²/10) per c).
    pub max_points: usize,
}

impl Default for ZeroOneSettings {
    fn default() -> Self {
        ZeroOneSettings {
            c_count: 100,
            seed: 0x5eed_0001,
            max_points: 5000,
        }
    }
}

/// Result of the 0–1 test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZeroOne {
    /// Median K over the c values.
    pub k: f64,
    /// Samples used.
    pub points: usize,
    /// n_cut.
    pub n_cut: usize,
    /// Spread of K_c: (25 %, 75 %) quantiles.
    pub k_quartiles: (f64, f64),
}

/// Fixed-seed SplitMix64 uniform numbers in [0, 1).
fn uniforms(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

/// K_c for one c.
fn k_of_c(phi: &[f64], mean: f64, c: f64, n_cut: usize) -> f64 {
    let n = phi.len();
    let (mut p, mut q) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for j in 1..=n {
        let (s, co) = (j as f64 * c).sin_cos();
        p[j] = p[j - 1] + phi[j - 1] * co;
        q[j] = q[j - 1] + phi[j - 1] * s;
    }
    let d: Vec<f64> = (1..=n_cut)
        .map(|lag| {
            let m: f64 = (1..=n - lag)
                .map(|j| (p[j + lag] - p[j]).powi(2) + (q[j + lag] - q[j]).powi(2))
                .sum::<f64>()
                / (n - lag) as f64;
            m - mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos())
        })
        .collect();
    let xi: Vec<f64> = (1..=n_cut).map(|v| v as f64).collect();
    correlation(&xi, &d)
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    if saa == 0.0 || sbb == 0.0 {
        return 0.0;
    }
    sab / (saa * sbb).sqrt()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Runs the 0–1 test on the observable `phi` (e.g. x at the stroboscopic points). The signal
/// is divided by its standard deviation first, so K does not depend on its units.
pub fn zero_one_test(phi: &[f64], settings: ZeroOneSettings) -> Result<ZeroOne> {
    let phi = &phi[phi.len().saturating_sub(settings.max_points)..];
    let n = phi.len();
    if n < 100 {
        return Err(Error::Analysis(format!(
            "the 0–1 test needs at least 100 samples, got {n}"
        )));
    }
    if settings.c_count == 0 {
        return Err(Error::Analysis("the 0–1 test needs c_count ≥ 1".into()));
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let sd = (phi.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let n_cut = n / 10;
    if sd.is_nan() || sd <= 0.0 {
        // a constant observable: regular
        return Ok(ZeroOne {
            k: 0.0,
            points: n,
            n_cut,
            k_quartiles: (0.0, 0.0),
        });
    }
    let scaled: Vec<f64> = phi.iter().map(|v| v / sd).collect();
    let mean = mean / sd;
    let pi = std::f64::consts::PI;
    let mut ks: Vec<f64> = uniforms(settings.seed, settings.c_count)
        .into_iter()
        .map(|u| k_of_c(&scaled, mean, pi / 5.0 + u * 3.0 * pi / 5.0, n_cut))
        .collect();
    ks.sort_by(f64::total_cmp);
    Ok(ZeroOne {
        k: quantile(&ks, 0.5),
        points: n,
        n_cut,
        k_quartiles: (quantile(&ks, 0.25), quantile(&ks, 0.75)),
    })
}
