//! Fundamental frequencies of a quasi-periodic motion: Laskar's numerical analysis of
//! fundamental frequencies (NAFF), the lines written as integer combinations of a frequency
//! basis, the torus dimension, and frequency diffusion.
//!
//! **NAFF** (Laskar, *Icarus* 88 (1990) 266; Laskar, Froeschlé & Celletti, *Physica D* 56
//! (1992) 253; Laskar, *Physica D* 67 (1993) 257): over a window of length T the signal is
//! weighted by the Hann window χ(τ) = 1 + cos(2πτ/T), τ the time from the window's centre.
//! The strongest line of the residual is located on the FFT of the weighted residual and then
//! refined far below the bin by maximising |⟨r, e^{iωτ}⟩| (Newton on the zero of its derivative,
//! bisection as the fallback, inside ±1 bin). The line's projection is removed from the
//! residual (and from the coarse spectrum, through the window's kernel in closed form);
//! repeated. Where Laskar orthogonalises each new exponential (Gram–Schmidt), the amplitudes
//! here come from one least-squares fit of all frequencies found, at the end. With
//! the Hann window the frequency error of a line in a quasi-periodic signal falls as T⁻⁴
//! (Laskar 1993, §3). A real signal is analysed as one: each line enters as the pair e^{±iωτ}
//! (the same as a cosine and a sine), so a line reads the amplitude A of A cos(2πft + φ).
//!
//! **Decomposition**: each line, strongest first, is written as the integer combination
//! k·b of a basis b — the known forcing frequencies first — of smallest order |k|₁ ≤
//! `max_order` within `tolerance_hz`; a line no such combination reaches joins the basis as a
//! free frequency (up to [`MAX_BASIS`] frequencies). The basis size is the **torus dimension**: 1 for a motion
//! periodic on one clock, 2 for a motion locked to two forcings, 3 or more with free motion.
//!
//! **Frequency diffusion** (Laskar 1993, §4): the fundamental frequencies of the window's first
//! and second halves; their largest relative change is tiny and shrinks with the window on a
//! torus, and large in chaos.

use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// One line of a complex signal: z(t) ≈ Σ a e^{2πi f t}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexLine {
    /// Frequency f (cycles per unit of the sampling interval's time; Hz for seconds).
    pub frequency: f64,
    /// Complex amplitude a at the window's first sample (t = 0).
    pub amplitude: Complex64,
}

/// One line of a real signal: x(t) ≈ mean + Σ A cos(2π f t + φ), t from the window's first
/// sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RealLine {
    /// Frequency f > 0 (Hz when the sampling interval is in seconds).
    pub frequency_hz: f64,
    /// Amplitude A (the signal's unit: m for a displacement).
    pub amplitude: f64,
    /// Phase φ at the window's first sample (rad, in (−π, π]).
    pub phase_rad: f64,
}

/// The Hann window of one record and its inner products ⟨f, g⟩ = Σ w_k f_k conj(g_k),
/// Σ w_k = 1, with the time τ of each sample from the record's centre.
struct Window {
    /// Normalised Hann weights w_k ∝ 1 + cos(2πτ_k/(N Δt)).
    weights: Vec<f64>,
    /// Sampling interval Δt.
    dt: f64,
    /// Half the record's span, (N − 1)Δt/2: τ_k = kΔt − half.
    half: f64,
    /// The weights' normalisation Σ (1 + cos(2πτ_k/(NΔt))).
    total: f64,
}

/// Fewest samples a frequency analysis takes.
pub const MIN_SAMPLES: usize = 64;

/// Samples between exact re-anchorings of the rotated exponentials (their rounding drift
/// stays near 1e-14).
const ANCHOR: usize = 256;
/// Independent rotation chains the projections run side by side (a complex multiply's latency
/// would otherwise bound them).
const CHAINS: usize = 4;
/// The separation (in bins 1/T) below which the window does not resolve two lines: the half
/// width of the Hann window's main lobe. A line closer to a stronger one is not reported (its
/// frequency and amplitude would come from a nearly singular fit); what is left near the
/// stronger line shows in that line's frequency differing between the window's halves.
pub const RESOLUTION: f64 = 2.0;
/// Bins on each side of a removed line over which the coarse spectrum is updated: beyond them
/// a Hann line leaks below 1e-7 of its amplitude.
const COARSE_REACH: usize = 256;

impl Window {
    fn new(n: usize, dt: f64) -> Self {
        let half = 0.5 * (n - 1) as f64 * dt;
        let psi = std::f64::consts::TAU / (n as f64 * dt);
        let raw: Vec<f64> = (0..n)
            .map(|k| 1.0 + (psi * (k as f64 * dt - half)).cos())
            .collect();
        let total: f64 = raw.iter().sum();
        Window {
            weights: raw.iter().map(|w| w / total).collect(),
            dt,
            half,
            total,
        }
    }

    fn tau(&self, k: usize) -> f64 {
        k as f64 * self.dt - self.half
    }

    /// Σ_k e^{iθτ_k} in closed form: sin(NθΔt/2)/sin(θΔt/2) (real: τ is centred).
    fn dirichlet(&self, theta: f64) -> f64 {
        let n = self.weights.len() as f64;
        let s = (0.5 * theta * self.dt).sin();
        if s.abs() < 1e-300 {
            return n;
        }
        (0.5 * n * theta * self.dt).sin() / s
    }

    /// ⟨e^{iaτ}, e^{ibτ}⟩ = Σ w_k e^{i(a−b)τ_k} at θ = a − b, in closed form: the Hann
    /// weights are 1 + ½e^{iψτ} + ½e^{−iψτ}, ψ = 2π/(NΔt).
    fn kernel(&self, theta: f64) -> f64 {
        let psi = std::f64::consts::TAU / (self.weights.len() as f64 * self.dt);
        (self.dirichlet(theta)
            + 0.5 * self.dirichlet(theta + psi)
            + 0.5 * self.dirichlet(theta - psi))
            / self.total
    }

    /// The projection of the weighted residual `y` (y_k = w_k r_k) on e^{iωτ} and its first
    /// two derivatives in ω: Σ y_k (−iτ_k)^m e^{−iωτ_k}, m = 0, 1, 2.
    fn moments(&self, y: &[Complex64], omega: f64) -> [Complex64; 3] {
        let step = Complex64::from_polar(1.0, -omega * self.dt * CHAINS as f64);
        let mut acc = [[Complex64::default(); 3]; CHAINS];
        for (block, ys) in y.chunks(ANCHOR).enumerate() {
            let first = block * ANCHOR;
            let mut z: [Complex64; CHAINS] =
                std::array::from_fn(|c| Complex64::from_polar(1.0, -omega * self.tau(first + c)));
            for (g, group) in ys.chunks(CHAINS).enumerate() {
                for (c, &yk) in group.iter().enumerate() {
                    let tau = self.tau(first + g * CHAINS + c);
                    let term = yk * z[c];
                    acc[c][0] += term;
                    acc[c][1] += term * Complex64::new(0.0, -tau);
                    acc[c][2] += term * (-tau * tau);
                    z[c] *= step;
                }
            }
        }
        let mut out = [Complex64::default(); 3];
        for chain in acc {
            for m in 0..3 {
                out[m] += chain[m];
            }
        }
        out
    }

    /// y_k −= w_k c e^{iωτ_k}: removes the line c e^{iωτ} from the weighted residual.
    fn subtract(&self, y: &mut [Complex64], omega: f64, c: Complex64) {
        let step = Complex64::from_polar(1.0, omega * self.dt * CHAINS as f64);
        for (block, ys) in y.chunks_mut(ANCHOR).enumerate() {
            let first = block * ANCHOR;
            let mut z: [Complex64; CHAINS] = std::array::from_fn(|k| {
                c * Complex64::from_polar(1.0, omega * self.tau(first + k))
            });
            for (g, group) in ys.chunks_mut(CHAINS).enumerate() {
                for (k, yk) in group.iter_mut().enumerate() {
                    *yk -= z[k] * self.weights[first + g * CHAINS + k];
                    z[k] *= step;
                }
            }
        }
    }
}

/// The frequency ω (rad per unit time) near `start`, within `[lo, hi]`, where |F(ω)| =
/// |⟨r, e^{iωτ}⟩| peaks: Newton on the zero of d|F|²/dω ∝ Re(conj F · F'), with its derivative
/// |F'|² + Re(conj F · F''), falling back to bisection on the slope's sign where a Newton step
/// leaves the bracket or the curvature is not that of a maximum.
fn refine(window: &Window, y: &[Complex64], start: f64, lo: f64, hi: f64) -> f64 {
    let slope = |w: f64| {
        let [f, df, ddf] = window.moments(y, w);
        ((f.conj() * df).re, df.norm_sqr() + (f.conj() * ddf).re)
    };
    let (mut lo, mut hi) = (lo, hi);
    let mut w = start.clamp(lo, hi);
    let tolerance = 1e-11 * (hi - lo);
    for _ in 0..60 {
        let (g, dg) = slope(w);
        if g == 0.0 {
            return w;
        }
        if g > 0.0 {
            lo = w;
        } else {
            hi = w;
        }
        let newton = w - g / dg;
        if dg < 0.0 && (newton - w).abs() <= tolerance {
            return newton;
        }
        let next = if dg < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - w).abs() <= tolerance || hi - lo <= tolerance {
            return next;
        }
        w = next;
    }
    w
}

/// Solves the complex linear system `m x = rhs` (Gaussian elimination, partial pivoting).
fn solve(mut m: Vec<Vec<Complex64>>, mut rhs: Vec<Complex64>) -> Vec<Complex64> {
    let n = rhs.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| m[i][col].norm().total_cmp(&m[j][col].norm()))
            .unwrap();
        m.swap(col, pivot);
        rhs.swap(col, pivot);
        for row in col + 1..n {
            let f = m[row][col] / m[col][col];
            for k in col..n {
                let v = m[col][k];
                m[row][k] -= f * v;
            }
            let v = rhs[col];
            rhs[row] -= f * v;
        }
    }
    let mut x = vec![Complex64::default(); n];
    for row in (0..n).rev() {
        let s: Complex64 = (row + 1..n).map(|k| m[row][k] * x[k]).sum();
        x[row] = (rhs[row] - s) / m[row][row];
    }
    x
}

/// Laskar's NAFF on a signal sampled every `dt`: the `lines` strongest lines, strongest first,
/// stopping at lines whose coarse spectrum peak is below `floor` times the strongest's.
/// With `real`, the signal's imaginary parts must be zero and each line is located at f > 0
/// and fitted with its mirror at −f; the result then holds only the f > 0 lines.
fn naff(
    signal: &[Complex64],
    dt: f64,
    lines: usize,
    real: bool,
    floor: f64,
) -> Result<Vec<ComplexLine>> {
    let n = signal.len();
    if n < MIN_SAMPLES {
        return Err(Error::TooFewSamples {
            analysis: "a frequency analysis",
            samples: n,
            needed: MIN_SAMPLES,
        });
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::SamplingInterval { dt });
    }
    if let Some(k) = signal
        .iter()
        .position(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(Error::NonFiniteSample {
            time: k as f64 * dt,
        });
    }
    let window = Window::new(n, dt);
    let mut y: Vec<Complex64> = signal
        .iter()
        .zip(&window.weights)
        .map(|(x, w)| x * w)
        .collect();
    // the coarse spectrum F(ω_k) = Σ y_j e^{−iω_k τ_j} on the FFT's bins, kept up to date as
    // lines are removed
    let mut coarse = y.clone();
    rustfft::FftPlanner::new()
        .plan_fft_forward(n)
        .process(&mut coarse);
    let bin = std::f64::consts::TAU / (n as f64 * dt);
    let signed = |k: usize| {
        if k > n / 2 {
            k as f64 - n as f64
        } else {
            k as f64
        }
    };
    for (k, c) in coarse.iter_mut().enumerate() {
        *c *= Complex64::from_polar(1.0, signed(k) * bin * window.half);
    }
    let strongest = coarse.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut omegas: Vec<f64> = Vec::new();
    let mut misses = 0;
    while omegas.len() < lines {
        if crate::interrupt::is_requested() {
            return Err(Error::Interrupted);
        }
        let candidates = if real { 1..n.div_ceil(2) } else { 0..n };
        let Some(k) = candidates.max_by(|&i, &j| coarse[i].norm().total_cmp(&coarse[j].norm()))
        else {
            break;
        };
        if coarse[k].norm() <= floor.max(1e-13) * strongest {
            break; // nothing left above the floor (at 1e-13, nothing but rounding)
        }
        let centre = signed(k) * bin;
        if omegas
            .iter()
            .any(|&w| (w - centre).abs() < RESOLUTION * bin)
        {
            // what is left of a line already removed: not resolved from it by the window
            coarse[k] = Complex64::default();
            continue;
        }
        // a start from the parabola through the three bins' magnitudes
        let at = |i: isize| coarse[(i.rem_euclid(n as isize)) as usize].norm();
        let (a, b, c) = (at(k as isize - 1), at(k as isize), at(k as isize + 1));
        let offset = if a - 2.0 * b + c < 0.0 {
            0.5 * (a - c) / (a - 2.0 * b + c)
        } else {
            0.0
        };
        let omega = refine(
            &window,
            &y,
            centre + offset * bin,
            centre - bin,
            centre + bin,
        );
        let degenerate = real && omega.abs() < 0.5 * bin; // a real line at 0 Hz is the mean
        if degenerate || omegas.iter().any(|&w| (w - omega).abs() < RESOLUTION * bin) {
            // the refinement fell within the resolution of a line already removed: lines
            // closer than the window resolves; leave this bin out of the search
            coarse[k] = Complex64::default();
            misses += 1;
            if misses > lines {
                break;
            }
            continue;
        }
        let [f, _, _] = window.moments(&y, omega);
        let pair: Vec<(f64, Complex64)> = if real {
            // the pair e^{±iωτ}: ⟨y, e^{−iωτ}⟩ = conj F for a real residual
            let overlap = window.kernel(2.0 * omega);
            let det = 1.0 - overlap * overlap;
            let plus = (f - overlap * f.conj()) / det;
            vec![(omega, plus), (-omega, plus.conj())]
        } else {
            vec![(omega, f)]
        };
        for (w, c) in pair {
            window.subtract(&mut y, w, c);
            let centre_bin = (w / bin).round() as isize;
            for i in centre_bin - COARSE_REACH as isize..=centre_bin + COARSE_REACH as isize {
                let k = i.rem_euclid(n as isize) as usize;
                coarse[k] -= c * window.kernel(w - signed(k) * bin);
            }
        }
        omegas.push(omega);
    }
    Ok(amplitudes(&window, signal, &omegas, real))
}

/// The lines at `omegas` (rad per unit time) with their amplitudes: least squares on all the
/// exponentials (with `real`, each with its mirror), the Gram matrix in closed form;
/// strongest first.
fn amplitudes(
    window: &Window,
    signal: &[Complex64],
    omegas: &[f64],
    real: bool,
) -> Vec<ComplexLine> {
    // amplitudes: least squares on all exponentials found, the Gram matrix in closed form
    let all: Vec<f64> = if real {
        omegas.iter().flat_map(|&w| [w, -w]).collect()
    } else {
        omegas.to_vec()
    };
    let weighted: Vec<Complex64> = signal
        .iter()
        .zip(&window.weights)
        .map(|(x, w)| x * w)
        .collect();
    let gram: Vec<Vec<Complex64>> = all
        .iter()
        .map(|&a| {
            all.iter()
                .map(|&b| Complex64::new(window.kernel(b - a), 0.0))
                .collect()
        })
        .collect();
    let rhs: Vec<Complex64> = all
        .iter()
        .map(|&w| window.moments(&weighted, w)[0])
        .collect();
    let coefficients = solve(gram, rhs);
    let stride = if real { 2 } else { 1 };
    let mut out: Vec<ComplexLine> = omegas
        .iter()
        .enumerate()
        .map(|(i, &w)| ComplexLine {
            frequency: w / std::f64::consts::TAU,
            // from e^{iωτ} (τ from the centre) to e^{iωt} (t from the first sample)
            amplitude: coefficients[i * stride] * Complex64::from_polar(1.0, -w * window.half),
        })
        .collect();
    out.sort_by(|a, b| b.amplitude.norm().total_cmp(&a.amplitude.norm()));
    out
}

/// NAFF on a complex signal z_k = z(k·dt): its `lines` strongest lines, strongest first.
pub fn complex_lines(signal: &[Complex64], dt: f64, lines: usize) -> Result<Vec<ComplexLine>> {
    naff(signal, dt, lines, false, 0.0)
}

/// NAFF on a real signal x_k = x(k·dt), its mean removed: the `lines` strongest lines
/// A cos(2πft + φ), strongest first.
pub fn real_lines(signal: &[f64], dt: f64, lines: usize) -> Result<Vec<RealLine>> {
    real_lines_above(signal, dt, lines, 0.0)
}

/// [`real_lines`] stopping at the first line whose coarse spectrum peak is below `floor`
/// times the strongest line's (a relative amplitude floor: fewer lines, less cost).
pub fn real_lines_above(
    signal: &[f64],
    dt: f64,
    lines: usize,
    floor: f64,
) -> Result<Vec<RealLine>> {
    let mean = signal.iter().sum::<f64>() / signal.len().max(1) as f64;
    let z: Vec<Complex64> = signal
        .iter()
        .map(|&x| Complex64::new(x - mean, 0.0))
        .collect();
    Ok(naff(&z, dt, lines, true, floor)?
        .into_iter()
        .map(|l| RealLine {
            frequency_hz: l.frequency,
            amplitude: 2.0 * l.amplitude.norm(),
            phase_rad: l.amplitude.arg(),
        })
        .collect())
}

/// The largest basis [`decompose`] builds: a motion needing more fundamental frequencies is no
/// low-dimensional torus, and the integer search grows as (2K+1)^d.
pub const MAX_BASIS: usize = 6;

/// How a line is written in the basis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Combination {
    /// The integers k, one per basis frequency (those of frequencies that joined the basis
    /// after this line are 0).
    pub integers: Vec<i32>,
    /// The line's frequency minus k·b (Hz).
    pub residual_hz: f64,
}

/// The basis of a set of lines and each line's combination of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Decomposition {
    /// The basis: the forcing frequencies given, then the free frequencies found (Hz).
    pub basis_hz: Vec<f64>,
    /// How many of `basis_hz` are forcing frequencies.
    pub forcing: usize,
    /// One per line, in the order the lines were given.
    pub combinations: Vec<Combination>,
    /// The bound on |k_i|.
    pub max_order: i32,
}

impl Decomposition {
    /// The torus dimension: the size of the basis.
    pub fn torus_dimension(&self) -> usize {
        self.basis_hz.len()
    }
    /// The free frequencies: the basis beyond the forcing ones (Hz).
    pub fn free_hz(&self) -> &[f64] {
        &self.basis_hz[self.forcing..]
    }
}

/// The integer vector k of smallest order |k|₁ ≤ `max_order` whose k·basis lies within
/// `tolerance_hz` of `f` (the smallest residual among those of that order), and its residual
/// f − k·basis; None when no such k exists. The vectors are enumerated by their remaining
/// order, the last coordinate taken as the nearest integer for each choice of the others.
pub fn nearest_combination(
    f: f64,
    basis: &[f64],
    max_order: i32,
    tolerance_hz: f64,
) -> Option<(Vec<i32>, f64)> {
    nearest_combination_within(f, basis, &vec![0.0; basis.len()], max_order, tolerance_hz)
}

/// [`nearest_combination`] with uncertain basis frequencies: k explains `f` when
/// |f − k·basis| ≤ `tolerance_hz` + Σ|k_i|·`basis_tolerance_hz`_i.
pub fn nearest_combination_within(
    f: f64,
    basis: &[f64],
    basis_tolerance_hz: &[f64],
    max_order: i32,
    tolerance_hz: f64,
) -> Option<(Vec<i32>, f64)> {
    search(f, basis, basis_tolerance_hz, max_order, Some(tolerance_hz))
}

/// The integer vector k of order |k|₁ ≤ `max_order` whose k·basis lies nearest to `f`, and
/// the residual f − k·basis; None for an empty basis.
pub fn closest_combination(f: f64, basis: &[f64], max_order: i32) -> Option<(Vec<i32>, f64)> {
    search(f, basis, &vec![0.0; basis.len()], max_order, None)
}

fn search(
    f: f64,
    basis: &[f64],
    basis_tolerance: &[f64],
    max_order: i32,
    tolerance: Option<f64>,
) -> Option<(Vec<i32>, f64)> {
    if basis.is_empty() {
        return None;
    }
    let mut search = CombinationSearch {
        f,
        basis,
        basis_tolerance,
        max_order,
        tolerance,
        best: None,
    };
    search.walk(&mut Vec::new(), 0.0, 0, 0.0);
    search.best.map(|(_, k, r)| (k, r))
}

/// The state of [`nearest_combination`]'s enumeration.
struct CombinationSearch<'a> {
    f: f64,
    basis: &'a [f64],
    basis_tolerance: &'a [f64],
    max_order: i32,
    /// The tolerance (smallest order within it first), or None for the smallest residual.
    tolerance: Option<f64>,
    /// Best (order, k, residual) so far.
    best: Option<(i32, Vec<i32>, f64)>,
}

impl CombinationSearch<'_> {
    /// Extends the leading integers `k` (their sum `partial` of k_i·b_i, their order `used`,
    /// their share `slack` Σ|k_i|·tolerance_i of the tolerance) by every integer the remaining
    /// order allows.
    fn walk(&mut self, k: &mut Vec<i32>, partial: f64, used: i32, slack: f64) {
        let i = k.len();
        let room = self.max_order - used;
        if i + 1 == self.basis.len() {
            let last = self.basis[i];
            let kd = ((self.f - partial) / last)
                .round()
                .clamp(-room as f64, room as f64) as i32;
            let residual = self.f - partial - kd as f64 * last;
            let order = used + kd.abs();
            let accepted = match self.tolerance {
                Some(t) => residual.abs() <= t + slack + kd.abs() as f64 * self.basis_tolerance[i],
                None => true,
            };
            let better = match (&self.best, self.tolerance) {
                (None, _) => true,
                (Some((o, _, r)), Some(_)) => {
                    order < *o || (order == *o && residual.abs() < r.abs())
                }
                (Some((o, _, r)), None) => {
                    residual.abs() < r.abs() || (residual.abs() == r.abs() && order < *o)
                }
            };
            if accepted && better {
                let mut full = k.clone();
                full.push(kd);
                self.best = Some((order, full, residual));
            }
            return;
        }
        for ki in -room..=room {
            k.push(ki);
            let slack = slack + ki.abs() as f64 * self.basis_tolerance[i];
            self.walk(
                k,
                partial + ki as f64 * self.basis[i],
                used + ki.abs(),
                slack,
            );
            k.pop();
        }
    }
}

/// Writes each of `lines_hz` (strongest first) as an integer combination of the basis that
/// starts as `forcing_hz`: a line no combination of order |k|₁ ≤ `max_order` reaches within
/// `tolerance_hz` joins the basis.
pub fn decompose(
    lines_hz: &[f64],
    forcing_hz: &[f64],
    max_order: i32,
    tolerance_hz: f64,
) -> Decomposition {
    let mut basis = forcing_hz.to_vec();
    let max_basis = MAX_BASIS.max(forcing_hz.len());
    let mut found: Vec<(Vec<i32>, f64)> = Vec::with_capacity(lines_hz.len());
    for &f in lines_hz {
        match nearest_combination(f, &basis, max_order, tolerance_hz) {
            Some(hit) => found.push(hit),
            None if basis.len() >= max_basis => {
                // beyond a low-dimensional torus: the line stays unexplained
                found.push((Vec::new(), f64::NAN));
            }
            None => {
                basis.push(f);
                let mut unit = vec![0; basis.len()];
                unit[basis.len() - 1] = 1;
                found.push((unit, 0.0));
            }
        }
    }
    let d = basis.len();
    Decomposition {
        combinations: found
            .into_iter()
            .map(|(mut k, residual_hz)| {
                k.resize(d, 0);
                Combination {
                    integers: k,
                    residual_hz,
                }
            })
            .collect(),
        basis_hz: basis,
        forcing: forcing_hz.len(),
        max_order,
    }
}

/// Frequency diffusion of a signal: the largest relative change, between the first and the
/// second half of the window, of the frequencies `fundamental_hz` (each located in each half
/// as the line of that half nearest to it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diffusion {
    /// The frequencies compared (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Each frequency in the first half (Hz; NaN where the half has no line).
    pub first_half_hz: Vec<f64>,
    /// Each frequency in the second half (Hz; NaN where the half has no line).
    pub second_half_hz: Vec<f64>,
    /// The largest |f₂ − f₁| / f over the frequencies found in both halves (NaN if none).
    pub relative_change: f64,
}

/// Frequency diffusion of the fundamental frequencies `fundamental` of a signal: each half of
/// the window analysed by `line_frequencies` (e.g. the frequencies of [`real_lines`] or
/// [`complex_lines`] of the half).
pub fn frequency_diffusion<T>(
    signal: &[T],
    fundamental: &[f64],
    line_frequencies: impl Fn(&[T]) -> Result<Vec<f64>>,
) -> Result<Diffusion> {
    let half = signal.len() / 2;
    let first = line_frequencies(&signal[..half])?;
    let second = line_frequencies(&signal[half..2 * half])?;
    Ok(diffusion(fundamental, &first, &second))
}

/// The [`Diffusion`] of `fundamental` between the line frequencies of a window's `first` and
/// `second` halves.
pub(super) fn diffusion(fundamental: &[f64], first: &[f64], second: &[f64]) -> Diffusion {
    let nearest = |lines: &[f64], f: f64| {
        lines
            .iter()
            .copied()
            .min_by(|a, b| (a - f).abs().total_cmp(&(b - f).abs()))
            .unwrap_or(f64::NAN)
    };
    let first_half_hz: Vec<f64> = fundamental.iter().map(|&f| nearest(first, f)).collect();
    let second_half_hz: Vec<f64> = fundamental.iter().map(|&f| nearest(second, f)).collect();
    let relative_change = fundamental
        .iter()
        .zip(first_half_hz.iter().zip(&second_half_hz))
        .filter(|(_, (a, b))| a.is_finite() && b.is_finite())
        .map(|(f, (a, b))| ((b - a) / f).abs())
        .fold(f64::NAN, f64::max);
    Diffusion {
        frequencies_hz: fundamental.to_vec(),
        first_half_hz,
        second_half_hz,
        relative_change,
    }
}

#[cfg(test)]
#[path = "frequencies_tests.rs"]
mod tests;
