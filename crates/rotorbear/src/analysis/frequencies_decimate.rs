//! Decimation of a record before the frequency analysis: a linear-phase low-pass FIR filter
//! (Kaiser-windowed sinc) evaluated only at every D-th sample.
//!
//! NAFF's cost is proportional to the samples, and a rotor run is sampled at its solver step
//! (30 kHz in the paper's case) while the lines of the motion lie below a few kHz. A linear,
//! time-invariant filter does not move a stationary line: A cos(2πft + φ) leaves it as
//! H(f)·A cos(2πft + φ) with the zero-phase response H(f) = Σ h_j cos(2πf jΔt) of the
//! symmetric filter centred on its output sample. The decimated record therefore carries every
//! line below the pass-band edge `f_p` at its own frequency and phase, its amplitude scaled by
//! H(f) (divided out by [`Decimator::gain`]); a line above `f_s/D − f_p` folds back into the
//! band attenuated by the stop band (≥ [`STOPBAND_DB`] dB, Kaiser's design formulas: Kaiser,
//! "Nonrecursive digital filter design using the I₀-sinh window function", *Proc. IEEE Int.
//! Symp. Circuits and Systems* (1974) 20; Oppenheim & Schafer, *Discrete-Time Signal
//! Processing*, §7.5.3). Lines between `f_p` and `f_s/D − f_p` may fold into (f_p, f_s/(2D)),
//! which the analysis discards.

use std::f64::consts::PI;

/// Attenuation of the filter's stop band (dB): an aliased line arrives at ≤ 10⁻⁶ of its
/// amplitude.
pub const STOPBAND_DB: f64 = 120.0;

/// A low-pass FIR filter with a decimation factor.
#[derive(Debug, Clone)]
pub struct Decimator {
    /// The symmetric taps h_{−m} … h_m (2m + 1 of them), Σ h = 1.
    taps: Vec<f64>,
    /// Keep every `factor`-th filtered sample.
    pub factor: usize,
    /// The input's sampling interval (s).
    dt: f64,
    /// The pass band's edge f_p (Hz).
    pub pass_hz: f64,
}

/// The zeroth-order modified Bessel function I₀ (its power series; converges for all x).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, q) = (1.0, 1.0, 0.25 * x * x);
    for k in 1..200 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

impl Decimator {
    /// The decimator of a record sampled every `dt` that keeps the band [0, `pass_hz`]: the
    /// largest factor D with f_s/D ≥ 2.5 `pass_hz` (a transition band [f_p, f_s/D − f_p] at
    /// least f_p/2 wide), cut-off in the middle of the transition band, Kaiser's length and β
    /// for [`STOPBAND_DB`]. None when no factor above 1 fits (nothing to gain).
    pub fn for_band(dt: f64, pass_hz: f64) -> Option<Self> {
        let fs = 1.0 / dt;
        let factor = (fs / (2.5 * pass_hz)).floor();
        if !(factor >= 2.0 && factor.is_finite()) {
            return None;
        }
        let factor = factor as usize;
        let stop_hz = fs / factor as f64 - pass_hz;
        let cutoff = 0.5 * (pass_hz + stop_hz) * dt; // cycles per sample
        let width = 2.0 * PI * (stop_hz - pass_hz) * dt; // rad per sample
        let a = STOPBAND_DB;
        let beta = 0.1102 * (a - 8.7);
        let order = ((a - 8.0) / (2.285 * width)).ceil() as usize;
        let m = order.div_ceil(2);
        let norm = bessel_i0(beta);
        let mut taps: Vec<f64> = (0..=2 * m)
            .map(|j| {
                let n = j as f64 - m as f64;
                let sinc = if n == 0.0 {
                    2.0 * cutoff
                } else {
                    (2.0 * PI * cutoff * n).sin() / (PI * n)
                };
                let r = n / m as f64;
                sinc * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / norm
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        taps.iter_mut().for_each(|h| *h /= sum);
        Some(Decimator {
            taps,
            factor,
            dt,
            pass_hz,
        })
    }

    /// Samples the filter needs on each side of an output sample (m).
    pub fn half_length(&self) -> usize {
        self.taps.len() / 2
    }

    /// The zero-phase response H(f) = Σ_j h_j cos(2πf (j − m)Δt) at `f` (Hz).
    pub fn gain(&self, f: f64) -> f64 {
        let m = self.half_length() as f64;
        self.taps
            .iter()
            .enumerate()
            .map(|(j, h)| h * (2.0 * PI * f * (j as f64 - m) * self.dt).cos())
            .sum()
    }

    /// The sampling interval of the decimated record (s).
    pub fn output_dt(&self) -> f64 {
        self.dt * self.factor as f64
    }

    /// The filtered record at the input samples m, m + D, m + 2D, … (those with the whole
    /// filter inside the record): the first output sample is input sample m
    /// ([`Self::half_length`]).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let len = self.taps.len();
        if x.len() < len {
            return Vec::new();
        }
        (0..=(x.len() - len) / self.factor)
            .map(|i| {
                let s = &x[i * self.factor..i * self.factor + len];
                s.iter().zip(&self.taps).map(|(a, h)| a * h).sum()
            })
            .collect()
    }
}
