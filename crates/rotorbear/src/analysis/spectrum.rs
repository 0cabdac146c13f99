//! Amplitude spectra and their labelled lines.
//!
//! One-sided amplitude spectrum of a uniformly sampled, mean-removed record through a Hann
//! window, scaled by the window's coherent gain so that a sine of amplitude A centred on a bin
//! reads A. Lines (local maxima above a threshold relative to the largest one) are refined by
//! the exact two-bin Hann interpolation — offset δ = (2α − 1)/(1 + α) from the bin ratio α, and
//! amplitude `A_k (1 − δ²)/sinc δ` — so a tone between bins also reads its amplitude (Harris,
//! *Proc. IEEE* 66 (1978) 51; Grandke, *IEEE Trans. Instrum. Meas.* 32 (1983) 350).
//! Lines are then labelled as combinations `m·f_shaft + k·f_ballpass` of the forcing clocks.

use super::{fft_failed, require_samples};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// A one-sided amplitude spectrum of x and y.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Frequency resolution 1/(N Δt) (Hz).
    pub resolution_hz: f64,
    /// Bin frequencies k/(N Δt), k = 0 … N/2 (Hz).
    pub frequencies: Vec<f64>,
    /// Amplitude of x per bin (m).
    pub amplitude_x: Vec<f64>,
    /// Amplitude of y per bin (m).
    pub amplitude_y: Vec<f64>,
}

/// One spectral line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Interpolated frequency (Hz).
    pub frequency_hz: f64,
    /// Interpolated amplitude of x (m).
    pub amplitude_x: f64,
    /// Interpolated amplitude of y (m).
    pub amplitude_y: f64,
    /// Label such as `1X`, `BPF`, `2BPF-1X`, or `""` when no combination of the clocks matches.
    pub label: String,
    /// Shaft-order m of the label `m·f_shaft + k·f_ballpass`.
    pub shaft_order: Option<i32>,
    /// Ball-pass order k of the label.
    pub ball_pass_order: Option<i32>,
}

/// Checks what every spectrum needs: at least 8 samples and a finite positive `dt`.
fn check_record(n: usize, dt: f64) -> Result<()> {
    require_samples("a spectrum", n, 8)?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::SamplingInterval { dt });
    }
    Ok(())
}

/// The length of the record a window of `n` samples has its spectrum taken over: the largest
/// m ≤ n whose prime factors are all at most 13 (n itself when it is one). The spectrum of a
/// window is that of its last m samples. A length with a large prime factor is transformed by
/// Bluestein's algorithm, several times slower than a mixed-radix FFT of about the same
/// length: the 30 001-sample window of a 2 s paper run (19 × 1579) costs 5× its 30 000
/// (2⁴·3·5⁴, exactly 1 Hz bins; docs/performance.md). This drops less than 2 % of a window of
/// 1000 samples or more from its start, less than 1 % from 10 000 on (tested for every n up
/// to 60 000), and nothing from windows that are already such lengths. For n < 8 (too short
/// for a spectrum) it returns n.
pub fn record_len(n: usize) -> usize {
    /// The largest product ≤ n of `base` and powers of `primes` (the last prime is 2).
    fn largest(n: usize, base: usize, primes: &[usize]) -> usize {
        match primes {
            [] | [_] => {
                let mut m = base;
                while m <= n / 2 {
                    m *= 2;
                }
                m
            }
            [p, rest @ ..] => {
                let (mut best, mut b) = (0, base);
                loop {
                    best = best.max(largest(n, b, rest));
                    match b.checked_mul(*p) {
                        Some(v) if v <= n => b = v,
                        _ => return best,
                    }
                }
            }
        }
    }
    if n < 8 {
        return n;
    }
    largest(n, 1, &[13, 11, 7, 5, 3, 2])
}

/// One-sided amplitude of bin k of an n-point transform: DC and Nyquist have no
/// negative-frequency twin, every other bin counts twice.
fn one_sided(k: usize, n: usize) -> f64 {
    if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
        1.0
    } else {
        2.0
    }
}

/// Hann-window one-sided amplitude spectrum of one real signal sampled at `dt` (s); the mean
/// is removed first. Returns the amplitude per bin k = 0 … N/2.
pub fn amplitude_spectrum(signal: &[f64], dt: f64) -> Result<Vec<f64>> {
    let n = signal.len();
    check_record(n, dt)?;
    let mean = signal.iter().sum::<f64>() / n as f64;
    // plan, Hann window and buffers are reused per thread (analysis::fft_cache)
    super::fft_cache::with(n, |c| {
        for ((i, v), w) in c.input.iter_mut().zip(signal).zip(&c.window) {
            *i = (v - mean) * w;
        }
        c.process().map_err(fft_failed("FFT"))?;
        let gain = c.gain;
        Ok(c.output
            .iter()
            .enumerate()
            .map(|(k, c)| one_sided(k, n) * magnitude(c.re, c.im) / gain)
            .collect())
    })
}

/// √(a² + b²), the modulus of a + ib, rounded twice more than `f64::hypot` (≤ 2 ulp, hypot
/// ≤ 1) and without its guard against overflow and underflow of the squares: the spectra's
/// and envelopes' values are amplitudes of physical records, far inside both ranges (their
/// squares overflow beyond 1e154 and underflow below 1e-154), and hypot was 2–3 % of a
/// sweep's time.
#[inline]
pub(crate) fn magnitude(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// [`amplitude_spectrum`] of `x` and of `y` from ONE complex FFT of length N of
/// z = x̃ + i·ỹ (x̃, ỹ the windowed, mean-removed records): since x̃ and ỹ are real,
/// X_k = (Z_k + conj Z_{N−k})/2 and Y_k = (Z_k − conj Z_{N−k})/(2i) (e.g. Press et al.,
/// *Numerical Recipes*, 3rd ed., §12.3, FFT of two real functions simultaneously), so
/// |X_k| = |Z_k + conj Z_{N−k}|/2 and |Y_k| = |Z_k − conj Z_{N−k}|/2. For the odd window of a
/// sweep (N = 30 001, which realfft transforms as a full complex FFT of length N) this is half
/// the cost of two real transforms. It agrees with them to rounding: the error of a bin is
/// ~1e-16 of the larger of the two records' largest amplitudes (tested against a direct DFT
/// and against [`amplitude_spectrum`] to 1e-12 of the largest amplitude).
fn amplitude_spectra_pair(x: &[f64], y: &[f64], dt: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = x.len();
    if y.len() != n {
        return Err(Error::RecordLengths { x: n, y: y.len() });
    }
    check_record(n, dt)?;
    let mean_x = x.iter().sum::<f64>() / n as f64;
    let mean_y = y.iter().sum::<f64>() / n as f64;
    super::fft_cache::with_pair(n, |c| {
        for (((z, &xv), &yv), &w) in c.buffer.iter_mut().zip(x).zip(y).zip(&c.window) {
            *z = realfft::num_complex::Complex::new((xv - mean_x) * w, (yv - mean_y) * w);
        }
        c.process();
        let gain = c.gain;
        let bins = n / 2 + 1;
        let (mut ax, mut ay) = (Vec::with_capacity(bins), Vec::with_capacity(bins));
        for k in 0..bins {
            let zk = c.buffer[k];
            let zc = c.buffer[(n - k) % n].conj();
            let scale = one_sided(k, n);
            let (px, py) = ((zk + zc) * 0.5, (zk - zc) * 0.5);
            ax.push(scale * magnitude(px.re, px.im) / gain);
            ay.push(scale * magnitude(py.re, py.im) / gain);
        }
        Ok((ax, ay))
    })
}

impl Spectrum {
    /// Spectrum of x and y sampled at `dt` (s), both records transformed by one complex FFT
    /// (z = x + i·y, split by the conjugate symmetry of real records' transforms); `x` and `y`
    /// must have the same length.
    pub fn of(x: &[f64], y: &[f64], dt: f64) -> Result<Self> {
        let (ax, ay) = amplitude_spectra_pair(x, y, dt)?;
        let df = 1.0 / (x.len() as f64 * dt);
        Ok(Spectrum {
            resolution_hz: df,
            frequencies: (0..ax.len()).map(|k| k as f64 * df).collect(),
            amplitude_x: ax,
            amplitude_y: ay,
        })
    }

    fn combined(&self, k: usize) -> f64 {
        magnitude(self.amplitude_x[k], self.amplitude_y[k])
    }

    /// Lines: bins whose combined amplitude √(A_x² + A_y²) is a strict local maximum over ±2
    /// bins (the Hann main lobe) and at least `relative_threshold` times the largest such
    /// maximum; interpolated, largest first. The DC bin is excluded.
    pub fn lines(&self, relative_threshold: f64) -> Vec<Line> {
        self.lines_of(&self.combined_all(), relative_threshold)
    }

    /// √(A_x² + A_y²) of every bin.
    fn combined_all(&self) -> Vec<f64> {
        (0..self.amplitude_x.len())
            .map(|k| self.combined(k))
            .collect()
    }

    /// [`Spectrum::lines`] and [`Spectrum::line_power_fraction`] of those lines, the combined
    /// amplitudes computed once for both (the same bits as the two calls).
    pub fn lines_and_power_fraction(&self, relative_threshold: f64) -> (Vec<Line>, f64) {
        let a = self.combined_all();
        let lines = self.lines_of(&a, relative_threshold);
        let fraction = self.power_fraction_of(&a, &lines);
        (lines, fraction)
    }

    /// [`Spectrum::lines`] given the combined amplitudes `a`.
    fn lines_of(&self, a: &[f64], relative_threshold: f64) -> Vec<Line> {
        let n = self.amplitude_x.len();
        let mut candidates = Vec::new();
        for k in 2..n.saturating_sub(1) {
            let lo = k.saturating_sub(2).max(1);
            let hi = (k + 2).min(n - 1);
            if a[k] > 0.0 && (lo..=hi).all(|j| j == k || a[j] < a[k]) {
                candidates.push(k);
            }
        }
        let top = candidates.iter().fold(0.0_f64, |m, &k| m.max(a[k]));
        let mut lines: Vec<Line> = candidates
            .into_iter()
            .filter(|&k| a[k] >= relative_threshold * top)
            .map(|k| {
                let (left, right) = (a[k - 1], a[k + 1]);
                let (alpha, side) = if right >= left {
                    (right / a[k], 1.0)
                } else {
                    (left / a[k], -1.0)
                };
                let delta = ((2.0 * alpha - 1.0) / (1.0 + alpha)).clamp(0.0, 0.5);
                let correction = hann_amplitude_correction(delta);
                Line {
                    frequency_hz: (k as f64 + side * delta) * self.resolution_hz,
                    amplitude_x: self.amplitude_x[k] * correction,
                    amplitude_y: self.amplitude_y[k] * correction,
                    label: String::new(),
                    shaft_order: None,
                    ball_pass_order: None,
                }
            })
            .collect();
        lines.sort_by(|p, q| {
            magnitude(q.amplitude_x, q.amplitude_y)
                .total_cmp(&magnitude(p.amplitude_x, p.amplitude_y))
        });
        lines
    }

    /// Share of the AC power (bins ≥ 1) that lies within ±3 bins of the given lines: near 1 for
    /// a line spectrum (periodic or quasi-periodic motion), well below 1 for a broadband one.
    pub fn line_power_fraction(&self, lines: &[Line]) -> f64 {
        self.power_fraction_of(&self.combined_all(), lines)
    }

    /// [`Spectrum::line_power_fraction`] given the combined amplitudes `a`.
    fn power_fraction_of(&self, a: &[f64], lines: &[Line]) -> f64 {
        let n = self.amplitude_x.len();
        let p: Vec<f64> = a.iter().map(|a| a.powi(2)).collect();
        let total: f64 = p[1..].iter().sum();
        if total == 0.0 {
            return 1.0;
        }
        let mut near = vec![false; n];
        for l in lines {
            let k = (l.frequency_hz / self.resolution_hz).round() as i64;
            for j in (k - 3).max(1)..=(k + 3).min(n as i64 - 1) {
                near[j as usize] = true;
            }
        }
        p.iter()
            .zip(&near)
            .filter(|(_, &b)| b)
            .map(|(p, _)| p)
            .sum::<f64>()
            / total
    }
}

/// Amplitude factor `(1 − δ²)/sinc δ` undoing the Hann scalloping loss at bin offset δ.
fn hann_amplitude_correction(delta: f64) -> f64 {
    if delta < 1e-12 {
        return 1.0;
    }
    let x = std::f64::consts::PI * delta;
    (1.0 - delta * delta) * x / x.sin()
}

/// Labels `line` as the simplest combination `m·f_shaft + k·f_ballpass` (|m| ≤ 12, 0 ≤ k ≤ 6,
/// smallest |m| + |k| first) within `tolerance_hz`. A zero frequency drops that clock.
pub fn label_line(line: &mut Line, shaft_hz: f64, ball_pass_hz: f64, tolerance_hz: f64) {
    let mut best: Option<(i32, i32, f64)> = None;
    for order in 1..=18 {
        for k in 0..=order.min(6) {
            let m_abs = order - k;
            if m_abs > 12 {
                continue;
            }
            for m in [m_abs, -m_abs] {
                if (m == 0 && k == 0) || (m < 0 && m_abs == 0) {
                    continue;
                }
                if (m != 0 && shaft_hz <= 0.0) || (k != 0 && ball_pass_hz <= 0.0) {
                    continue;
                }
                let f = m as f64 * shaft_hz + k as f64 * ball_pass_hz;
                let err = (line.frequency_hz - f).abs();
                if f > 0.0 && err <= tolerance_hz && best.is_none_or(|(_, _, e)| err < e) {
                    best = Some((m, k, err));
                }
            }
        }
        if best.is_some() {
            break;
        }
    }
    if let Some((m, k, _)) = best {
        line.shaft_order = Some(m);
        line.ball_pass_order = Some(k);
        line.label = combination_label(m, k);
    }
}

fn combination_label(m: i32, k: i32) -> String {
    let bpf = match k {
        0 => String::new(),
        1 => "BPF".to_string(),
        k => format!("{k}BPF"),
    };
    match (m, k) {
        (m, 0) => format!("{m}X"),
        (0, _) => bpf,
        (m, _) if m > 0 => format!("{bpf}+{m}X"),
        (m, _) => format!("{bpf}-{}X", -m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Whether every prime factor of `m` is at most 13, by trial division.
    fn smooth(mut m: usize) -> bool {
        for p in [2, 3, 5, 7, 11, 13] {
            while m.is_multiple_of(p) {
                m /= p;
            }
        }
        m == 1
    }

    #[test]
    fn the_record_is_the_largest_length_with_prime_factors_up_to_13_in_the_window() {
        // by hand: 30 001 = 19·1579, 30 000 = 2⁴·3·5⁴; 1579 is prime, 1578 = 2·3·263,
        // 1577 = 19·83, 1576 = 2³·197, 1575 = 3²·5²·7; 17 → 16; 13 and 11 themselves
        for (n, m) in [
            (30_001, 30_000),
            (30_000, 30_000),
            (1579, 1575),
            (17, 16),
            (13, 13),
            (11, 11),
        ] {
            assert_eq!(record_len(n), m, "n = {n}");
        }
        // too short for a spectrum: unchanged (the spectrum reports the error)
        for n in 0..8 {
            assert_eq!(record_len(n), n);
        }
        // every n up to 60 000 against a search down from n, and the largest share dropped
        let mut worst = [0.0f64; 2];
        for n in 8..=60_000 {
            let m = record_len(n);
            let expected = (1..=n).rev().find(|&k| smooth(k)).unwrap();
            assert_eq!(m, expected, "n = {n}");
            let dropped = (n - m) as f64 / n as f64;
            if n >= 1000 {
                worst[0] = worst[0].max(dropped);
            }
            if n >= 10_000 {
                worst[1] = worst[1].max(dropped);
            }
        }
        assert!(
            worst[0] < 0.02,
            "from 1000 on, up to {:.2} % dropped",
            100.0 * worst[0]
        );
        assert!(
            worst[1] < 0.01,
            "from 10 000 on, up to {:.2} % dropped",
            100.0 * worst[1]
        );
        // long windows (a 1000 s run at 30 kHz): smooth, at most n, and close to it
        for n in [29_999_999usize, 30_000_001, 123_456_789] {
            let m = record_len(n);
            assert!(
                m <= n && smooth(m) && (n - m) as f64 / (n as f64) < 0.01,
                "{n} → {m}"
            );
        }
    }

    #[test]
    fn an_off_bin_sine_reads_its_amplitude_and_frequency() {
        let dt = 1e-3;
        let n = 4000;
        for (f, a) in [(37.3, 2.5), (100.0, 0.7), (123.49, 1e-6)] {
            let x: Vec<f64> = (0..n)
                .map(|i| 5.0 + a * (2.0 * PI * f * i as f64 * dt + 0.3).sin())
                .collect();
            let s = Spectrum::of(&x, &x, dt).unwrap();
            assert!((s.resolution_hz - 0.25).abs() < 1e-12);
            let lines = s.lines(1e-3);
            assert_eq!(lines.len(), 1, "{lines:?}");
            assert!((lines[0].amplitude_x - a).abs() < 2e-3 * a, "{lines:?}");
            assert!((lines[0].frequency_hz - f).abs() < 0.01, "{lines:?}");
        }
    }

    /// Test records: two tones off-bin, a slow drift, a deterministic pseudo-random broadband
    /// part and an offset, different in x and y; y is 1/50 of x so that a leak of x's rounding
    /// into y would show against y's own scale.
    fn test_pair(n: usize) -> (Vec<f64>, Vec<f64>) {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut noise = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let dt = 1.0 / 3000.0;
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let x = 3e-5
                    + 2e-6 * (2.0 * PI * 41.67 * t + 0.4).sin()
                    + 5e-7 * (2.0 * PI * 198.6 * t).cos()
                    + 1e-7 * t
                    + 1e-8 * noise();
                let y = (-1e-5
                    + 1.5e-6 * (2.0 * PI * 41.67 * t + 2.0).cos()
                    + 8e-7 * (2.0 * PI * 157.1 * t).sin()
                    + 2e-8 * noise())
                    / 50.0;
                (x, y)
            })
            .unzip()
    }

    /// Direct O(N²) DFT of the mean-removed, Hann-windowed record, one-sided and scaled by the
    /// window's sum: the definition the spectrum implements, independent of any FFT.
    fn direct_amplitudes(signal: &[f64]) -> Vec<f64> {
        let n = signal.len();
        let mean = signal.iter().sum::<f64>() / n as f64;
        let w: Vec<f64> = (0..n)
            .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / n as f64).cos()))
            .collect();
        let gain: f64 = w.iter().sum();
        let v: Vec<f64> = signal.iter().zip(&w).map(|(s, w)| (s - mean) * w).collect();
        // e^{-2πi j/N} for j = 0 … N−1; bin k reads entry (k·i) mod N
        let twiddle: Vec<(f64, f64)> = (0..n)
            .map(|j| {
                let a = 2.0 * PI * j as f64 / n as f64;
                (a.cos(), -a.sin())
            })
            .collect();
        (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, v) in v.iter().enumerate() {
                    let (c, s) = twiddle[(k * i) % n];
                    re += v * c;
                    im += v * s;
                }
                let twice = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                    1.0
                } else {
                    2.0
                };
                twice * (re * re + im * im).sqrt() / gain
            })
            .collect()
    }

    /// Largest |a − b| over the bins, relative to the largest amplitude of `b`.
    fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        let top = b.iter().fold(0.0_f64, |m, v| m.max(*v));
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
            / top
    }

    #[test]
    fn one_complex_fft_of_x_and_y_matches_a_direct_dft_and_two_real_ffts() {
        let dt = 1.0 / 3000.0;
        // odd (Bluestein/Rader in rustfft), even, and a sweep window's length (against the
        // two real FFTs only: a direct DFT of 30 001 points is too slow for a unit test)
        for n in [1001, 2999, 1000, 2048, 30_001] {
            let (x, y) = test_pair(n);
            let s = Spectrum::of(&x, &y, dt).unwrap();
            assert_eq!(s.amplitude_x.len(), n / 2 + 1);
            assert_eq!(s.amplitude_y.len(), n / 2 + 1);
            let (real_x, real_y) = (
                amplitude_spectrum(&x, dt).unwrap(),
                amplitude_spectrum(&y, dt).unwrap(),
            );
            for (pair, real) in [(&s.amplitude_x, &real_x), (&s.amplitude_y, &real_y)] {
                let d = relative_difference(pair, real);
                assert!(d <= 1e-12, "n = {n}: pair vs two real FFTs {d:e}");
            }
            if n <= 3000 {
                let (direct_x, direct_y) = (direct_amplitudes(&x), direct_amplitudes(&y));
                for (computed, direct) in [
                    (&s.amplitude_x, &direct_x),
                    (&s.amplitude_y, &direct_y),
                    (&real_x, &direct_x),
                    (&real_y, &direct_y),
                ] {
                    let d = relative_difference(computed, direct);
                    assert!(d <= 1e-12, "n = {n}: vs direct DFT {d:e}");
                }
            }
        }
        // the combined pass gives the bits of the two separate calls
        let (x, y) = test_pair(2999);
        let s = Spectrum::of(&x, &y, dt).unwrap();
        let (lines, fraction) = s.lines_and_power_fraction(1e-3);
        assert!(!lines.is_empty());
        assert_eq!(lines, s.lines(1e-3));
        assert_eq!(fraction.to_bits(), s.line_power_fraction(&lines).to_bits());
        // x and y of different lengths are refused with both lengths named
        let e = Spectrum::of(&[1.0; 16], &[1.0; 15], dt)
            .unwrap_err()
            .to_string();
        assert!(e.contains("16") && e.contains("15"), "{e}");
    }

    #[test]
    fn labels_name_combinations() {
        let mut l = Line {
            frequency_hz: 198.6 - 41.67,
            amplitude_x: 1.0,
            amplitude_y: 0.0,
            label: String::new(),
            shaft_order: None,
            ball_pass_order: None,
        };
        label_line(&mut l, 41.667, 198.6, 0.1);
        assert_eq!(l.label, "BPF-1X");
        l.frequency_hz = 83.33;
        label_line(&mut l, 41.667, 198.6, 0.1);
        assert_eq!(l.label, "2X");
        l.frequency_hz = 397.2;
        label_line(&mut l, 41.667, 198.6, 0.1);
        assert_eq!(l.label, "2BPF");
    }
}
