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
//!
//! ## D_c(n) for every n at once (O(N log N) per c instead of O(N·n_cut))
//!
//! φ is standardised, φ_k/sd = μ + ψ_k with μ = Eφ/sd and ψ of zero mean, and written as one
//! complex walk, z = p + i q: P_k = Σ_{j≤k} (μ + ψ_j) e^{ijc} = μ E_k + Ψ_k. The mean's part of
//! an increment is exact, E_{j+n} − E_j = e^{i(j+1)c} G_n with G_n = (e^{inc} − 1)/(e^{ic} − 1)
//! and |G_n|² = (1 − cos nc)/(1 − cos c), so the paper's oscillatory term (Eq. 3.4) is the mean
//! term itself and cancels analytically (no M_c − μ²|G_n|² cancellation):
//!
//! ```text
//! D_c(n) = 1/(N−n) Σ_{j=1}^{N−n} [ |Ψ_{j+n} − Ψ_j|² + 2μ Re( conj(G_n) e^{−i(j+1)c} (Ψ_{j+n} − Ψ_j) ) ]
//! ```
//!
//! The sum of |ΔΨ|² does not change if a line is removed from Ψ, Ψ_k = Y_k + Ψ̄ + a (k − k̄) (a
//! the least-squares slope: a walk that grows like N at a c resonant with a tone of φ leaves a
//! bounded Y): Σ_j |ΔΨ_j|² = Σ_j |ΔY_j|² + 2n Re(conj(a) Σ_j ΔY_j) + |a|² n² (N − n), where
//! Σ_j ΔY_j telescopes to the last n minus the first n of Y, and
//!
//! ```text
//! Σ_{j=1}^{N−n} |Y_{j+n} − Y_j|² = 2 Σ_{k=1}^{N} |Y_k|² − Σ_{k≤n} |Y_k|² − Σ_{k>N−n} |Y_k|² − 2 Re Σ_{j=1}^{N−n} conj(Y_j) Y_{j+n}
//! ```
//!
//! (Wiener–Khinchin: the last sum for every lag n ≤ n_cut is one FFT of Y zero-padded to
//! L ≥ N + n_cut, |·|² symmetrised, and one real inverse FFT). The cross term's
//! Σ_j e^{−ijc} ΔY_j is e^{inc} Σ_{k>n} V_k − Σ_{k≤N−n} V_k with V_k = e^{−ikc} Y_k (sums from
//! either end), plus a n Σ_{j≤N−n} e^{−ijc} (geometric). The phases e^{ikc} are of the exact
//! k·c (the argument's rounding, ≈ 1e-12 rad at N = 5000, corrected to first order), made as
//! e^{iqBc}·e^{irc} (k = qB + r, B = 64: a few ε, N/64 + 64 sines and cosines a c).
//! The rounding is that of the FFT, O(ε log₂ L) of the cancelled terms: tested against a
//! double-double direct sum of M_c(n) (≤ 230 ε × the cancelled terms' size, ≤ 3.5e-13 relative
//! but at lags where M_c(n) is 1e-4 of them, ≤ 3.7e-12 there); K moved ≤ 4.5e-13 from the
//! direct O(N·n_cut) implementation it replaced (docs/performance.md, session 7).

use super::{fft_failed, require_samples};
use crate::{Error, Result};
use realfft::num_complex::Complex;
use realfft::ComplexToReal;
use rustfft::Fft;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Settings of the 0–1 test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroOneSettings {
    /// Number of c values (100 in Gottwald & Melbourne 2009).
    pub c_count: usize,
    /// Seed of the c draw.
    pub seed: u64,
    /// At most this many of the last samples are used (the cost is O(N log N) per c).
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

/// The smallest even length 2^a·3^b·5^c ≥ `min` (a fast FFT length, even for the real
/// inverse transform).
fn fft_length(min: usize) -> usize {
    let mut m = min.max(2);
    loop {
        let mut r = m;
        for f in [2, 3, 5] {
            while r.is_multiple_of(f) {
                r /= f;
            }
        }
        if r == 1 && m.is_multiple_of(2) {
            return m;
        }
        m += 1;
    }
}

/// e^{ikc} of the exact product k·c: the rounding of the argument, δ = k·c − fl(k·c) (exact
/// by fma; up to ulp(k·c)/2 ≈ 1e-12 rad at k·c ≈ 1e4, which would otherwise be the largest
/// error of the test at N = 5000), corrected to first order (the next term is δ²/2 ≈ 1e-24).
fn unit(k: f64, c: f64) -> Complex<f64> {
    let arg = k * c;
    let delta = k.mul_add(c, -arg);
    let (s, co) = arg.sin_cos();
    Complex::new(co - s * delta, s + co * delta)
}

/// Phases e^{ikc} are made in blocks of this many from one sine and cosine each.
const PHASE_BLOCK: usize = 64;

/// Neumaier-compensated sum.
fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut comp) = (0.0_f64, 0.0_f64);
    for v in values {
        let t = sum + v;
        comp += if sum.abs() >= v.abs() {
            (sum - t) + v
        } else {
            (v - t) + sum
        };
        sum = t;
    }
    sum + comp
}

/// See [`Displacement::ends`].
type EndSums = (f64, Complex<f64>, Complex<f64>, Complex<f64>);

/// D_c(n), n = 1 … n_cut, for every c of one signal: the FFT plans of length L ≥ N + n_cut
/// (no circular wrap up to lag n_cut) and every buffer are made once and reused.
struct Displacement<'a> {
    /// ψ_k = (φ_k − Eφ)/sd, k = 1 … N (stored from index 0).
    psi: &'a [f64],
    /// μ = Eφ/sd.
    mean: f64,
    n_cut: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn ComplexToReal<f64>>,
    /// e^{ikc}, k = 1 … N.
    phase: Vec<Complex<f64>>,
    /// The detrended walk Y_k, zero-padded to L; its FFT in place.
    walk: Vec<Complex<f64>>,
    forward_scratch: Vec<Complex<f64>>,
    /// (|X_k|² + |X_{L−k}|²)/2, k = 0 … L/2.
    power: Vec<Complex<f64>>,
    inverse_scratch: Vec<Complex<f64>>,
    /// L · Re Σ_j conj(Y_j) Y_{j+n}, n = 0 … L−1.
    correlation: Vec<f64>,
    /// D_c(n), n = 1 … n_cut (index n − 1).
    d: Vec<f64>,
    /// Σ_k |Y_k|² of the last c: the size of the terms that cancel in Σ_j |Y_{j+n} − Y_j|².
    walk_energy: f64,
    /// The sums over the first and last n samples, n = 1 … n_cut: Σ_{k≤n} |Y_k|² +
    /// Σ_{k>N−n} |Y_k|², Σ_{k>N−n} Y_k − Σ_{k≤n} Y_k, Σ_{k≤n} V_k, Σ_{k>N−n} V_k.
    ends: Vec<EndSums>,
}

impl<'a> Displacement<'a> {
    fn new(psi: &'a [f64], mean: f64, n_cut: usize) -> Self {
        let n = psi.len();
        let len = fft_length(n + n_cut);
        let (forward, inverse) = super::fft_cache::autocorrelation_plans(len);
        let zero = Complex::new(0.0, 0.0);
        Displacement {
            psi,
            mean,
            n_cut,
            phase: vec![zero; n],
            walk: vec![zero; len],
            forward_scratch: vec![zero; forward.get_inplace_scratch_len()],
            power: inverse.make_input_vec(),
            inverse_scratch: inverse.make_scratch_vec(),
            correlation: inverse.make_output_vec(),
            d: vec![0.0; n_cut],
            walk_energy: 0.0,
            ends: Vec::with_capacity(n_cut),
            forward,
            inverse,
        }
    }

    /// D_c(n) = M_c(n) − μ² (1 − cos nc)/(1 − cos c), n = 1 … n_cut, without forming M_c
    /// (see the module docs for the formula).
    fn of(&mut self, c: f64) -> Result<&[f64]> {
        let (psi, n_cut) = (self.psi, self.n_cut);
        let n = psi.len();
        let nf = n as f64;
        let zero = Complex::new(0.0, 0.0);
        // the walk Ψ_k = Σ_{j≤k} ψ_j e^{ijc}
        let mut walk = zero;
        // e^{ikc} = e^{iqBc} e^{irc}, k = qB + r: N/B + B sines and cosines instead of N (the
        // product's rounding is a few ε; the argument's, ε·k·c, is corrected in `unit`)
        let steps: [Complex<f64>; PHASE_BLOCK] = std::array::from_fn(|r| unit(r as f64, c));
        for (q, block) in self.phase.chunks_mut(PHASE_BLOCK).enumerate() {
            // phase[i] is e^{i(i+1)c}: the block's first exponent is qB + 1
            let base = unit((q * PHASE_BLOCK) as f64, c);
            for (r, e) in block.iter_mut().enumerate() {
                *e = if r + 1 < PHASE_BLOCK {
                    base * steps[r + 1]
                } else {
                    unit(((q + 1) * PHASE_BLOCK) as f64, c)
                };
            }
        }
        for ((&v, e), w) in psi.iter().zip(&self.phase).zip(self.walk.iter_mut()) {
            walk += e * v;
            *w = walk;
        }
        // its least-squares line Ψ̄ + a (k − k̄), removed: Y_k
        let walk_mean = self.walk[..n].iter().sum::<Complex<f64>>() / nf;
        let k_mean = (nf + 1.0) / 2.0;
        let slope = self.walk[..n]
            .iter()
            .enumerate()
            .map(|(k, w)| (w - walk_mean) * ((k + 1) as f64 - k_mean))
            .sum::<Complex<f64>>()
            / (nf * (nf * nf - 1.0) / 12.0);
        for (k, w) in self.walk[..n].iter_mut().enumerate() {
            *w -= walk_mean + slope * ((k + 1) as f64 - k_mean);
        }
        for w in &mut self.walk[n..] {
            *w = zero;
        }
        let y = &self.walk[..n];
        // Σ_k |Y_k|² and, with V_k = e^{−ikc} Y_k, U_N = Σ_k V_k
        let total = compensated_sum(y.iter().map(|w| w.norm_sqr()));
        self.walk_energy = total;
        let v_total = y
            .iter()
            .zip(&self.phase)
            .map(|(w, e)| w * e.conj())
            .sum::<Complex<f64>>();
        // the short sums up to n_cut from either end
        self.ends.clear();
        let mut head_sq = 0.0; // Σ_{k≤n} |Y_k|²
        let mut tail_sq = 0.0; // Σ_{k>N−n} |Y_k|²
        let mut ends = zero; // Σ_{k>N−n} Y_k − Σ_{k≤n} Y_k
        let mut v_head = zero; // Σ_{k≤n} V_k
        let mut v_tail = zero; // Σ_{k>N−n} V_k
        for lag in 1..=n_cut {
            let (h, t) = (lag - 1, n - lag);
            head_sq += y[h].norm_sqr();
            tail_sq += y[t].norm_sqr();
            ends += y[t] - y[h];
            v_head += y[h] * self.phase[h].conj();
            v_tail += y[t] * self.phase[t].conj();
            self.ends.push((head_sq + tail_sq, ends, v_head, v_tail));
        }
        // R_n = Re Σ_j conj(Y_j) Y_{j+n} for every lag by one complex FFT and one real inverse
        self.forward
            .process_with_scratch(&mut self.walk, &mut self.forward_scratch);
        let len = self.walk.len();
        for (k, p) in self.power.iter_mut().enumerate() {
            let mirror = (len - k) % len;
            *p = Complex::new(
                0.5 * (self.walk[k].norm_sqr() + self.walk[mirror].norm_sqr()),
                0.0,
            );
        }
        self.inverse
            .process_with_scratch(
                &mut self.power,
                &mut self.correlation,
                &mut self.inverse_scratch,
            )
            .map_err(fft_failed("0–1 test autocorrelation FFT"))?;
        let e1 = unit(1.0, c);
        let e1_minus_1 = e1 - 1.0;
        let mu = self.mean;
        let lf = len as f64;
        for (lag, (d, &(ends_sq, ends, v_head, v_tail))) in
            (1..=n_cut).zip(self.d.iter_mut().zip(&self.ends))
        {
            let count = (n - lag) as f64;
            let lag_f = lag as f64;
            // Σ_j |Y_{j+n} − Y_j|² = 2 Σ|Y|² − (short ends) − 2 R_n
            let walk_sq = 2.0 * total - ends_sq - 2.0 * self.correlation[lag] / lf;
            // + the line: Σ_j |ΔY_j + a n|²
            let line =
                2.0 * lag_f * (slope.conj() * ends).re + slope.norm_sqr() * lag_f * lag_f * count;
            // the mean's cross term 2μ Re Σ_j conj(ΔE_j) ΔΨ_j, ΔE_j = e^{i(j+1)c} G_n
            let en = self.phase[lag - 1];
            let g = (en - 1.0) / e1_minus_1;
            // Σ_{j=1}^{N−n} e^{−ijc}
            let geometric = e1.conj() * (1.0 - self.phase[n - lag - 1].conj()) / (1.0 - e1.conj());
            let shifted = en * (v_total - v_head) - (v_total - v_tail) + slope * lag_f * geometric;
            let cross = 2.0 * mu * (g.conj() * e1.conj() * shifted).re;
            *d = (walk_sq + line + cross) / count;
        }
        Ok(&self.d)
    }
}

/// K_c for one c.
fn k_of_c(displacement: &mut Displacement, xi: &[f64], c: f64) -> Result<f64> {
    Ok(correlation(xi, displacement.of(c)?))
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
/// is divided by its standard deviation first, so K does not depend on its units. A stop
/// request ([`crate::interrupt`]) ends it between two frequencies c.
pub fn zero_one_test(phi: &[f64], settings: ZeroOneSettings) -> Result<ZeroOne> {
    let phi = &phi[phi.len().saturating_sub(settings.max_points)..];
    let n = phi.len();
    require_samples("the 0–1 test", n, 100)?;
    if settings.c_count == 0 {
        return Err(Error::ZeroOneWithoutFrequencies);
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
    let psi: Vec<f64> = phi.iter().map(|v| (v - mean) / sd).collect();
    let mut displacement = Displacement::new(&psi, mean / sd, n_cut);
    let xi: Vec<f64> = (1..=n_cut).map(|v| v as f64).collect();
    let pi = std::f64::consts::PI;
    let mut ks = uniforms(settings.seed, settings.c_count)
        .into_iter()
        .map(|u| {
            crate::interrupt::check()?;
            k_of_c(&mut displacement, &xi, pi / 5.0 + u * 3.0 * pi / 5.0)
        })
        .collect::<Result<Vec<f64>>>()?;
    ks.sort_by(f64::total_cmp);
    Ok(ZeroOne {
        k: quantile(&ks, 0.5),
        points: n,
        n_cut,
        k_quartiles: (quantile(&ks, 0.25), quantile(&ks, 0.75)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// M_c(n) and D_c(n), n = 1 … n_cut, computed directly in O(N·n_cut) from the walks p, q of
    /// the scaled signal `phi` (not mean-removed): the implementation before the FFT form.
    fn direct_m_d(phi: &[f64], mean: f64, c: f64, n_cut: usize) -> (Vec<f64>, Vec<f64>) {
        let n = phi.len();
        let (mut p, mut q) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        for j in 1..=n {
            let (s, co) = (j as f64 * c).sin_cos();
            p[j] = p[j - 1] + phi[j - 1] * co;
            q[j] = q[j - 1] + phi[j - 1] * s;
        }
        (1..=n_cut)
            .map(|lag| {
                let m: f64 = (1..=n - lag)
                    .map(|j| (p[j + lag] - p[j]).powi(2) + (q[j + lag] - q[j]).powi(2))
                    .sum::<f64>()
                    / (n - lag) as f64;
                (
                    m,
                    m - mean * mean * (1.0 - (lag as f64 * c).cos()) / (1.0 - c.cos()),
                )
            })
            .unzip()
    }

    /// A double-double number hi + lo (|lo| ≤ ulp(hi)/2): about 106 bits.
    #[derive(Clone, Copy)]
    struct Dd(f64, f64);

    impl Dd {
        fn from_sum(a: f64, b: f64) -> Dd {
            let s = a + b;
            let bb = s - a;
            Dd(s, (a - (s - bb)) + (b - bb))
        }
        fn normalised(hi: f64, lo: f64) -> Dd {
            let s = hi + lo;
            Dd(s, lo - (s - hi))
        }
        fn add(self, o: Dd) -> Dd {
            let Dd(s, e) = Dd::from_sum(self.0, o.0);
            Dd::normalised(s, e + self.1 + o.1)
        }
        fn neg(self) -> Dd {
            Dd(-self.0, -self.1)
        }
        fn mul(self, o: Dd) -> Dd {
            let p = self.0 * o.0;
            let e = self.0.mul_add(o.0, -p);
            Dd::normalised(p, e + self.0 * o.1 + self.1 * o.0)
        }
        fn exact_product(a: f64, b: f64) -> Dd {
            let p = a * b;
            Dd(p, a.mul_add(b, -p))
        }
    }

    /// [`direct_m_d`]'s M_c(n) in double-double arithmetic (the products φ_j cos jc exact,
    /// the walks, differences, squares and sums to ≈ 1e-32): the exact M_c(n) of the f64
    /// inputs for the purpose of these tests.
    fn exact_m(psi: &[f64], mean: f64, c: f64, n_cut: usize) -> Vec<f64> {
        let n = psi.len();
        let (mut p, mut q) = (vec![Dd(0.0, 0.0); n + 1], vec![Dd(0.0, 0.0); n + 1]);
        for j in 1..=n {
            // cos and sin of the exact j·c = fl(j·c) + δ, to first order in δ (|δ| ≤ 1e-12)
            let arg = j as f64 * c;
            let delta = (j as f64).mul_add(c, -arg);
            let (s, co) = arg.sin_cos();
            let co = Dd(co, 0.0).add(Dd::exact_product(-s, delta));
            let s = Dd(s, 0.0).add(Dd::exact_product(co.0, delta));
            let v = Dd::from_sum(psi[j - 1], mean);
            p[j] = p[j - 1].add(v.mul(co));
            q[j] = q[j - 1].add(v.mul(s));
        }
        (1..=n_cut)
            .map(|lag| {
                let mut sum = Dd(0.0, 0.0);
                for j in 1..=n - lag {
                    let dp = p[j + lag].add(p[j].neg());
                    let dq = q[j + lag].add(q[j].neg());
                    sum = sum.add(dp.mul(dp)).add(dq.mul(dq));
                }
                (sum.0 + sum.1) / (n - lag) as f64
            })
            .collect()
    }

    /// The 0–1 test as it was computed before the FFT form (direct M_c(n)).
    fn direct_zero_one_k(phi: &[f64], settings: ZeroOneSettings) -> f64 {
        let phi = &phi[phi.len().saturating_sub(settings.max_points)..];
        let n = phi.len();
        let mean = phi.iter().sum::<f64>() / n as f64;
        let sd = (phi.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let n_cut = n / 10;
        let scaled: Vec<f64> = phi.iter().map(|v| v / sd).collect();
        let mean = mean / sd;
        let xi: Vec<f64> = (1..=n_cut).map(|v| v as f64).collect();
        let pi = std::f64::consts::PI;
        let mut ks: Vec<f64> = uniforms(settings.seed, settings.c_count)
            .into_iter()
            .map(|u| {
                let c = pi / 5.0 + u * 3.0 * pi / 5.0;
                correlation(&xi, &direct_m_d(&scaled, mean, c, n_cut).1)
            })
            .collect();
        ks.sort_by(f64::total_cmp);
        quantile(&ks, 0.5)
    }

    fn logistic(n: usize, offset: f64) -> Vec<f64> {
        let mut x = 0.3141_f64;
        (0..n)
            .map(|_| {
                x = 4.0 * x * (1.0 - x);
                x + offset
            })
            .collect()
    }

    /// Quasi-periodic: two incommensurate tones (and a harmonic), plus `offset`.
    fn tones(n: usize, offset: f64) -> Vec<f64> {
        let golden = (5.0_f64.sqrt() - 1.0) / 2.0;
        (1..=n)
            .map(|j| {
                let j = j as f64;
                offset
                    + (1.3 * j).sin()
                    + 0.6 * (2.0 * std::f64::consts::PI * golden * j).cos()
                    + 0.2 * (2.6 * j + 0.4).sin()
            })
            .collect()
    }

    const SIGNALS: [&str; 4] = ["logistic", "logistic + 10", "tones", "tones + 30"];

    fn signal(name: &str, n: usize) -> Vec<f64> {
        match name {
            "logistic" => logistic(n, 0.0),
            "logistic + 10" => logistic(n, 10.0),
            "tones" => tones(n, 0.0),
            "tones + 30" => tones(n, 30.0),
            _ => unreachable!(),
        }
    }

    /// ψ = (φ − Eφ)/sd and μ = Eφ/sd, as `zero_one_test` forms them.
    fn standardised(phi: &[f64]) -> (Vec<f64>, f64) {
        let n = phi.len() as f64;
        let mean = phi.iter().sum::<f64>() / n;
        let sd = (phi.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        (phi.iter().map(|v| (v - mean) / sd).collect(), mean / sd)
    }

    /// The FFT form of M_c(n) = D_c(n) + μ²(1 − cos nc)/(1 − cos c) against the exact direct
    /// sum (double-double, exact phases) of the same input, for chaotic, quasi-periodic and
    /// biased signals, N = 100 … 5000, c including the two resonant with tones of the
    /// quasi-periodic signal (1.3, 2.6: its walk grows like N). The FFT autocorrelation's
    /// rounding is norm-wise, O(ε log₂L) of the terms that cancel, so the bound is
    /// 64 ε log₂L × (M + 2Σ|Y|²/(N − n) + the mean term). Measured ≤ 230 ε × that scale
    /// (the bound 800 ε at L = 5760); without the phase-argument correction it was 2.4e4 ε.
    #[test]
    fn fft_mean_square_displacement_matches_the_exact_direct_sum() {
        let pi = std::f64::consts::PI;
        for name in SIGNALS {
            for n in [100, 333, 1000, 4999, 5000] {
                let (psi, mu) = standardised(&signal(name, n));
                let n_cut = n / 10;
                let mut displacement = Displacement::new(&psi, mu, n_cut);
                let log2_len = (displacement.walk.len() as f64).log2();
                let (mut worst_relative, mut worst_scaled) = (0.0_f64, 0.0_f64);
                for c in [pi / 5.0 + 0.01, 1.3, 2.0, 2.6, 4.0 * pi / 5.0 - 0.01] {
                    let exact = exact_m(&psi, mu, c, n_cut);
                    let d = displacement.of(c).unwrap().to_vec();
                    let energy = displacement.walk_energy;
                    for (lag, (m_exact, d)) in (1..=n_cut).zip(exact.iter().zip(&d)) {
                        let mean_term = mu * mu * (1.0 - unit(lag as f64, c).re) / (1.0 - c.cos());
                        let m = d + mean_term;
                        let scale = m_exact + 2.0 * energy / (n - lag) as f64 + mean_term;
                        let error = (m - m_exact).abs();
                        assert!(
                            error <= 64.0 * log2_len * f64::EPSILON * scale,
                            "{name}, N = {n}, c = {c}, n = {lag}: M {m} exact {m_exact} \
                             (scale {scale})"
                        );
                        worst_relative = worst_relative.max(error / m_exact);
                        worst_scaled = worst_scaled.max(error / (f64::EPSILON * scale));
                    }
                }
                eprintln!(
                    "{name}, N = {n}: |ΔM|/M ≤ {worst_relative:.2e}, |ΔM| ≤ {worst_scaled:.0} ε × scale"
                );
            }
        }
    }

    /// K of the FFT form against the direct implementation it replaced (which rounds the phase
    /// argument j·c and forms D as M minus the mean term: its own M is off by up to 1.2e-11
    /// relative at N = 5000 on the biased signals). Measured |ΔK| ≤ 4.5e-13.
    #[test]
    fn k_matches_the_direct_implementation() {
        for name in SIGNALS {
            for n in [100, 333, 1000, 4999, 5000] {
                let phi = signal(name, n);
                let k = zero_one_test(&phi, ZeroOneSettings::default()).unwrap().k;
                let k_direct = direct_zero_one_k(&phi, ZeroOneSettings::default());
                eprintln!(
                    "{name}, N = {n}: K = {k}, direct {k_direct}, ΔK = {:.1e}",
                    k - k_direct
                );
                assert!(
                    (k - k_direct).abs() <= 1e-10,
                    "{name}, N = {n}: {k} vs {k_direct}"
                );
            }
        }
        // the classes: chaos K ≈ 1, quasi-periodic K ≈ 0 (with enough samples)
        assert!(
            zero_one_test(&logistic(5000, 10.0), ZeroOneSettings::default())
                .unwrap()
                .k
                > 0.99
        );
        assert!(
            zero_one_test(&tones(5000, 30.0), ZeroOneSettings::default())
                .unwrap()
                .k
                .abs()
                < 0.01
        );
    }

    #[test]
    fn fft_lengths_are_even_5_smooth_and_the_smallest() {
        let smooth = |m: usize| {
            let mut r = m;
            for f in [2, 3, 5] {
                while r.is_multiple_of(f) {
                    r /= f;
                }
            }
            r == 1 && m.is_multiple_of(2)
        };
        for min in [1, 2, 3, 7, 110, 366, 1100, 5500, 5499] {
            let len = fft_length(min);
            assert!(len >= min && smooth(len), "{min} -> {len}");
            assert!((min.max(2)..len).all(|m| !smooth(m)), "{min} -> {len}");
        }
        assert_eq!(fft_length(5500), 5760);
    }
}
