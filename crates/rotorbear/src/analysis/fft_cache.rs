//! Per-thread reuse for the amplitude spectra of a sweep: one FFT planner (rustfft plans, and
//! their twiddles, are built once per length), the Hann window and its gain of the last length,
//! and the input/output/scratch buffers. A sweep thread analyses point after point of the same
//! window length, so after the first point a spectrum allocates nothing but its result.
//!
//! The cached plan is the plan the planner would build again for that length, and the window
//! is computed by the same expression, so a spectrum is bit-for-bit what a fresh plan gives
//! (tested in `analysis::tests`).
//!
//! [`with_pair`] keeps the same for the complex FFT of length n that transforms the x and y
//! records of a [`super::spectrum::Spectrum`] together (z = x + i·y).

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

pub(super) struct FftCache {
    planner: RealFftPlanner<f64>,
    plan: Option<Arc<dyn RealToComplex<f64>>>,
    /// Hann window of length `plan.len()`.
    pub window: Vec<f64>,
    /// Sum of `window`.
    pub gain: f64,
    /// FFT input (windowed, mean-removed signal).
    pub input: Vec<f64>,
    /// FFT output, bins 0 … n/2.
    pub output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

thread_local! {
    static CACHE: RefCell<FftCache> = RefCell::new(FftCache {
        planner: RealFftPlanner::new(),
        plan: None,
        window: Vec::new(),
        gain: 0.0,
        input: Vec::new(),
        output: Vec::new(),
        scratch: Vec::new(),
    });
}

impl FftCache {
    /// Makes the plan, window and buffers ready for length `n`.
    fn prepare(&mut self, n: usize) {
        if self.plan.as_ref().is_some_and(|p| p.len() == n) {
            return;
        }
        let plan = self.planner.plan_fft_forward(n);
        (self.window, self.gain) = hann(n);
        self.input = plan.make_input_vec();
        self.output = plan.make_output_vec();
        self.scratch = plan.make_scratch_vec();
        self.plan = Some(plan);
    }

    /// Runs the forward FFT of `self.input` into `self.output`.
    pub fn process(&mut self) -> Result<(), realfft::FftError> {
        let plan = self.plan.as_ref().expect("prepared");
        plan.process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
    }
}

/// The periodic Hann window `0.5 − 0.5 cos(2π i/n)`, i = 0 … n−1, and its sum (the coherent
/// gain × n).
fn hann(n: usize) -> (Vec<f64>, f64) {
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let gain = window.iter().sum();
    (window, gain)
}

/// Per-thread reuse for the complex FFT of a pair of real records: the planner, the plan, Hann
/// window and buffers of the last length.
pub(super) struct PairCache {
    planner: FftPlanner<f64>,
    plan: Option<Arc<dyn Fft<f64>>>,
    /// Hann window of length `plan.len()`.
    pub window: Vec<f64>,
    /// Sum of `window`.
    pub gain: f64,
    /// In-place FFT buffer: z = x + i·y (windowed, mean-removed) in, Z out.
    pub buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

thread_local! {
    static PAIR: RefCell<PairCache> = RefCell::new(PairCache {
        planner: FftPlanner::new(),
        plan: None,
        window: Vec::new(),
        gain: 0.0,
        buffer: Vec::new(),
        scratch: Vec::new(),
    });
}

impl PairCache {
    fn prepare(&mut self, n: usize) {
        if self.plan.as_ref().is_some_and(|p| p.len() == n) {
            return;
        }
        let plan = self.planner.plan_fft_forward(n);
        (self.window, self.gain) = hann(n);
        self.buffer = vec![Complex::new(0.0, 0.0); n];
        self.scratch = vec![Complex::new(0.0, 0.0); plan.get_inplace_scratch_len()];
        self.plan = Some(plan);
    }

    /// Runs the forward FFT of `self.buffer` in place.
    pub fn process(&mut self) {
        let plan = self.plan.as_ref().expect("prepared");
        plan.process_with_scratch(&mut self.buffer, &mut self.scratch);
    }
}

/// Calls `f` with this thread's complex-pair cache prepared for length `n`.
pub(super) fn with_pair<R>(n: usize, f: impl FnOnce(&mut PairCache) -> R) -> R {
    PAIR.with(|c| {
        let mut c = c.borrow_mut();
        c.prepare(n);
        f(&mut c)
    })
}

/// The forward and inverse real FFT plans of length `n` from this thread's planner, which
/// keeps every plan it has built: after the first call for a length nothing is planned again
/// (the envelope spectrum's band-pass and Hilbert transforms).
pub(super) fn plans(n: usize) -> (Arc<dyn RealToComplex<f64>>, Arc<dyn ComplexToReal<f64>>) {
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        (c.planner.plan_fft_forward(n), c.planner.plan_fft_inverse(n))
    })
}

/// The forward complex FFT plan of length `n` and the inverse real (complex-to-real) plan of
/// length `n` from this thread's planners, which keep every plan they have built (the 0–1
/// test's autocorrelations: one pair of plans per signal length).
pub(super) fn autocorrelation_plans(n: usize) -> (Arc<dyn Fft<f64>>, Arc<dyn ComplexToReal<f64>>) {
    let forward = PAIR.with(|c| c.borrow_mut().planner.plan_fft_forward(n));
    let inverse = CACHE.with(|c| c.borrow_mut().planner.plan_fft_inverse(n));
    (forward, inverse)
}

/// Calls `f` with this thread's cache prepared for length `n`.
pub(super) fn with<R>(n: usize, f: impl FnOnce(&mut FftCache) -> R) -> R {
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        c.prepare(n);
        f(&mut c)
    })
}

#[cfg(test)]
mod tests {
    use crate::analysis::spectrum::amplitude_spectrum;
    use realfft::RealFftPlanner;

    /// The spectrum as computed before the cache: a fresh planner, window and buffers.
    fn fresh(signal: &[f64]) -> Vec<f64> {
        let n = signal.len();
        let mean = signal.iter().sum::<f64>() / n as f64;
        let w: Vec<f64> = (0..n)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
            .collect();
        let gain: f64 = w.iter().sum();
        let mut input: Vec<f64> = signal.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out).unwrap();
        out.iter()
            .enumerate()
            .map(|(k, c)| {
                let one_sided = if k == 0 || (n % 2 == 0 && k == n / 2) {
                    1.0
                } else {
                    2.0
                };
                one_sided * c.norm() / gain
            })
            .collect()
    }

    #[test]
    fn cached_spectra_are_bit_identical_to_freshly_planned_ones() {
        // odd (Bluestein, as a sweep's 30 001-sample window), even and prime lengths, in an
        // order that reuses, replaces and rebuilds the cached plan
        let signal = |n: usize, f: f64| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let t = i as f64 / 3000.0;
                    1e-6 * (2.0 * std::f64::consts::PI * f * t).sin()
                        + 3e-7 * (7.1 * t).cos()
                        + 2e-5
                })
                .collect()
        };
        for (n, f) in [
            (3001, 41.6),
            (3001, 198.6),
            (4096, 41.6),
            (1579, 12.0),
            (3001, 5.0),
        ] {
            let s = signal(n, f);
            let cached = amplitude_spectrum(&s, 1.0 / 3000.0).unwrap();
            let expected = fresh(&s);
            assert_eq!(cached.len(), n / 2 + 1);
            assert!(
                cached
                    .iter()
                    .zip(&expected)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "n = {n}: cached spectrum differs from a fresh plan"
            );
        }
    }
}
