//! Per-thread reuse for the amplitude spectra of a sweep: the FFT plans (rustfft plans, and
//! their twiddles, are built once per length), the Hann window and its gain of the last length,
//! and the input/output/scratch buffers. A sweep thread analyses point after point of the same
//! window length, so after the first point a spectrum allocates nothing but its result.
//!
//! **Each plan is a function of its kind and length only**: it is built by a planner of its
//! own ([`real_forward`], [`real_inverse`], [`complex_forward`]) and kept. A shared planner
//! would not do: rustfft's planner builds a new length's plan on the largest step it already
//! has cached (`replan_with_cache`), so the same length planned after others can be a
//! different factorisation — other rounding — and a spectrum's bits would depend on what the
//! thread analysed before (other window lengths, the 0–1 test's transforms), hence on the
//! thread count. The window is computed by the same expression, so a spectrum is bit-for-bit
//! what a freshly planned one gives, whatever came before (tested below).
//!
//! [`with_pair`] keeps the same for the complex FFT of length n that transforms the x and y
//! records of a [`super::spectrum::Spectrum`] together (z = x + i·y).

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

#[derive(Default)]
pub(super) struct FftCache {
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
    static CACHE: RefCell<FftCache> = RefCell::new(FftCache::default());
}

impl FftCache {
    /// Makes the plan, window and buffers ready for length `n`.
    fn prepare(&mut self, n: usize) {
        if self.plan.as_ref().is_some_and(|p| p.len() == n) {
            return;
        }
        let plan = real_forward(n);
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
#[derive(Default)]
pub(super) struct PairCache {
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
    static PAIR: RefCell<PairCache> = RefCell::new(PairCache::default());
}

impl PairCache {
    fn prepare(&mut self, n: usize) {
        if self.plan.as_ref().is_some_and(|p| p.len() == n) {
            return;
        }
        let plan = complex_forward(n);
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

/// This thread's plans, each built by a planner of its own (see the module docs).
#[derive(Default)]
struct Plans {
    real_forward: HashMap<usize, Arc<dyn RealToComplex<f64>>>,
    real_inverse: HashMap<usize, Arc<dyn ComplexToReal<f64>>>,
    complex_forward: HashMap<usize, Arc<dyn Fft<f64>>>,
}

thread_local! {
    static PLANS: RefCell<Plans> = RefCell::new(Plans::default());
}

/// The plan of length `n` in the map `pick` chooses, built by `build` (with a fresh planner)
/// the first time.
fn cached<T: ?Sized>(
    n: usize,
    pick: impl FnOnce(&mut Plans) -> &mut HashMap<usize, Arc<T>>,
    build: impl FnOnce() -> Arc<T>,
) -> Arc<T> {
    PLANS.with(|p| {
        pick(&mut p.borrow_mut())
            .entry(n)
            .or_insert_with(build)
            .clone()
    })
}

/// The forward real FFT of length `n`: what a fresh planner builds.
fn real_forward(n: usize) -> Arc<dyn RealToComplex<f64>> {
    cached(
        n,
        |p| &mut p.real_forward,
        || RealFftPlanner::new().plan_fft_forward(n),
    )
}

/// The inverse real FFT of length `n`: what a fresh planner builds.
fn real_inverse(n: usize) -> Arc<dyn ComplexToReal<f64>> {
    cached(
        n,
        |p| &mut p.real_inverse,
        || RealFftPlanner::new().plan_fft_inverse(n),
    )
}

/// The forward complex FFT of length `n`: what a fresh planner builds.
fn complex_forward(n: usize) -> Arc<dyn Fft<f64>> {
    cached(
        n,
        |p| &mut p.complex_forward,
        || FftPlanner::new().plan_fft_forward(n),
    )
}

/// The forward and inverse real FFT plans of length `n` (the envelope spectrum's band-pass
/// and Hilbert transforms), built once per length and thread.
pub(super) fn plans(n: usize) -> (Arc<dyn RealToComplex<f64>>, Arc<dyn ComplexToReal<f64>>) {
    (real_forward(n), real_inverse(n))
}

/// The forward complex FFT plan of length `n` and the inverse real (complex-to-real) plan of
/// length `n` (the 0–1 test's autocorrelations), built once per length and thread.
pub(super) fn autocorrelation_plans(n: usize) -> (Arc<dyn Fft<f64>>, Arc<dyn ComplexToReal<f64>>) {
    (complex_forward(n), real_inverse(n))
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
                let one_sided = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                    1.0
                } else {
                    2.0
                };
                one_sided * crate::analysis::spectrum::magnitude(c.re, c.im) / gain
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

    /// A spectrum's bits do not depend on what its thread transformed before: the same record
    /// analysed on a fresh thread and on one that first ran spectra, envelopes and 0–1 tests
    /// of other lengths (whose plans a shared rustfft planner would build the new length on).
    #[test]
    fn spectra_do_not_depend_on_what_the_thread_transformed_before() {
        fn record(n: usize) -> (Vec<f64>, Vec<f64>) {
            let t = |i: usize| i as f64 / 30000.0;
            (
                (0..n)
                    .map(|i| {
                        (2.0 * std::f64::consts::PI * 41.6 * t(i)).sin()
                            + 0.1 * (977.0 * t(i)).cos()
                    })
                    .collect(),
                (0..n)
                    .map(|i| (2.0 * std::f64::consts::PI * 198.6 * t(i)).cos() + 0.01 * t(i))
                    .collect(),
            )
        }
        fn bits(n: usize) -> Vec<u64> {
            let (x, y) = record(n);
            let s = crate::analysis::spectrum::Spectrum::of(&x, &y, 1.0 / 30000.0).unwrap();
            let a = amplitude_spectrum(&x, 1.0 / 30000.0).unwrap();
            s.amplitude_x
                .iter()
                .chain(&s.amplitude_y)
                .chain(&a)
                .map(|v| v.to_bits())
                .collect()
        }
        let lengths = [180_001, 60_001, 30_001];
        let fresh: Vec<Vec<u64>> = lengths
            .iter()
            .map(|&n| std::thread::spawn(move || bits(n)).join().unwrap())
            .collect();
        let after_others = std::thread::spawn(move || {
            // other lengths first, in the 0–1 test's and the envelope's kinds too
            for n in [6_000, 12_000, 24_000, 45_000, 90_000, 100_000, 360_000] {
                let _ = super::autocorrelation_plans(n);
                let _ = super::plans(n);
                let _ = bits(n + 1);
            }
            lengths.map(bits)
        })
        .join()
        .unwrap();
        for ((n, a), b) in lengths.iter().zip(&fresh).zip(&after_others) {
            assert!(
                a == b,
                "n = {n}: the spectrum depends on the thread's earlier transforms"
            );
        }
    }
}
