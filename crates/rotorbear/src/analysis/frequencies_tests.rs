//! Known answers for the frequency analysis: a synthetic quasi-periodic signal, the closed-form
//! response of a linear 2-DOF oscillator, Hénon–Heiles at E = 1/8 and the standard map.

use super::*;
use crate::solver::{Integrator, Rk4, StepSink};
use crate::test_problems::{HenonHeiles, StandardMap};
use std::f64::consts::TAU;

/// Three incommensurate frequencies (1, 3(√5 − 1)/2, 2.2√2), harmonics and combination tones:
/// (frequency, amplitude, phase).
fn tones() -> Vec<(f64, f64, f64)> {
    let (f1, f2, f3) = (1.0, 1.5 * (5f64.sqrt() - 1.0), 2.2 * 2f64.sqrt());
    vec![
        (f1, 1.0, 0.3),
        (f2, 0.7, -1.1),
        (f3, 0.5, 2.0),
        (2.0 * f1, 0.2, 0.5),
        (f2 - f1, 0.12, -0.4),
        (f3 + f1, 0.08, 1.3),
        (2.0 * f2 - f3, 0.05, -2.5),
        (3.0 * f1, 0.03, 0.9),
    ]
}

fn sampled(tones: &[(f64, f64, f64)], n: usize, dt: f64) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            0.25 + tones
                .iter()
                .map(|&(f, a, p)| a * (TAU * f * t + p).cos())
                .sum::<f64>()
        })
        .collect()
}

/// The largest relative frequency error and absolute amplitude error over the tones, over a
/// window of `periods` periods of the slowest tone.
fn synthetic_errors(periods: f64) -> (f64, f64) {
    let tones = tones();
    let dt = 0.05;
    let n = (periods / dt) as usize; // the slowest tone is 1
    let lines = real_lines(&sampled(&tones, n, dt), dt, tones.len()).unwrap();
    let (mut frequency, mut amplitude) = (0f64, 0f64);
    for &(f, a, _) in &tones {
        let line = lines
            .iter()
            .min_by(|x, y| {
                (x.frequency_hz - f)
                    .abs()
                    .total_cmp(&(y.frequency_hz - f).abs())
            })
            .unwrap();
        frequency = frequency.max(((line.frequency_hz - f) / f).abs());
        amplitude = amplitude.max((line.amplitude - a).abs());
    }
    (frequency, amplitude)
}

/// Laskar's accuracy: over 1000 periods of the slowest tone, frequencies to 1e-9 relative and
/// amplitudes to 1e-6 (measured: 1.3e-12 and 9e-14); with the Hann window the frequency error
/// falls as T⁻⁴ (measured 25 → 50 → 100 periods: 4.8e-6, 3.7e-7, 1.8e-8, ratios 13 and 20
/// against 16).
#[test]
fn naff_finds_quasi_periodic_lines_far_below_the_bin() {
    let (frequency, amplitude) = synthetic_errors(1000.0);
    assert!(frequency < 1e-9, "frequency error {frequency:e}");
    assert!(amplitude < 1e-6, "amplitude error {amplitude:e}");
    let (e50, _) = synthetic_errors(50.0);
    let (e100, _) = synthetic_errors(100.0);
    assert!(
        e50 / e100 > 8.0,
        "T⁻⁴: {e50:e} at 50 periods, {e100:e} at 100"
    );
}

/// Each tone is written in the basis of the three fundamental frequencies with the integers it
/// was built from.
#[test]
fn lines_decompose_into_the_fundamental_frequencies() {
    let tones = tones();
    let lines = real_lines(&sampled(&tones, 20_000, 0.05), 0.05, tones.len()).unwrap();
    let frequencies: Vec<f64> = lines.iter().map(|l| l.frequency_hz).collect();
    let d = decompose(&frequencies, &[], 4, 1e-7);
    assert_eq!(d.torus_dimension(), 3, "{d:?}");
    let by_frequency = |f: f64| {
        let i = frequencies
            .iter()
            .position(|&g| (g - f).abs() < 1e-6)
            .unwrap();
        let k = &d.combinations[i].integers;
        // the combination rebuilds the line
        let rebuilt: f64 = k.iter().zip(&d.basis_hz).map(|(&k, &b)| k as f64 * b).sum();
        assert!((rebuilt - f).abs() < 1e-7, "{f}: {k:?}");
        k.iter().map(|k| k.abs()).sum::<i32>()
    };
    let [f1, f2, f3] = [tones[0].0, tones[1].0, tones[2].0];
    assert_eq!(by_frequency(2.0 * f2 - f3), 3);
    assert_eq!(by_frequency(f3 + f1), 2);
    assert_eq!(by_frequency(3.0 * f1), 3);
}

/// x₁(t) of M ẍ + C ẋ + K x = F₁ cos ω₁t + F₂ cos ω₂t with unit masses, K = [[2k, −k], [−k, 2k]]
/// and modal damping c, in closed form: the forced response at ω₁ and ω₂ plus each mode's free
/// vibration from a displacement of 0.05.
fn two_dof(k: f64, c: f64, forcing: [(f64, [f64; 2]); 2], t: f64) -> f64 {
    let modes = [(k.sqrt(), [1.0, 1.0]), ((3.0 * k).sqrt(), [1.0, -1.0])];
    let mut x = 0.0;
    for (wn, shape) in modes {
        let phi = [shape[0] / 2f64.sqrt(), shape[1] / 2f64.sqrt()];
        let zeta = c / (2.0 * wn);
        for (w, f) in forcing {
            let g = phi[0] * f[0] + phi[1] * f[1];
            let (re, im) = (wn * wn - w * w, 2.0 * zeta * wn * w);
            x += phi[0] * g / re.hypot(im) * (w * t - im.atan2(re)).cos();
        }
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        x += phi[0] * 0.05 * (-zeta * wn * t).exp() * (wd * t).cos();
    }
    x
}

/// The linear undamped 2-DOF oscillator forced at two incommensurate frequencies moves on a
/// torus of dimension 4 (two forcing, two free frequencies √k and √(3k)); damped, after the
/// transient, on one of dimension 2.
#[test]
fn a_linear_two_dof_oscillator_has_the_torus_dimension_of_its_closed_form() {
    let k = 40.0;
    let forcing = [(1.0, [1.0, 0.0]), (2f64.sqrt() + 0.3, [0.0, 0.7])];
    let basis = [forcing[0].0 / TAU, forcing[1].0 / TAU];
    for (c, start, dimension) in [(0.0, 0.0, 4), (0.5, 200.0, 2)] {
        let dt = 0.05;
        let x: Vec<f64> = (0..200_000)
            .map(|i| two_dof(k, c, forcing, start + i as f64 * dt))
            .collect();
        let lines = real_lines(&x, dt, 6).unwrap();
        let strongest = lines[0].amplitude;
        let significant: Vec<f64> = lines
            .iter()
            .filter(|l| l.amplitude > 1e-9 * strongest)
            .map(|l| l.frequency_hz)
            .collect();
        let d = decompose(&significant, &basis, 6, 1e-7);
        assert_eq!(d.torus_dimension(), dimension, "c = {c}: {d:?}");
        if c == 0.0 {
            let mut free = d.free_hz().to_vec();
            free.sort_by(f64::total_cmp);
            for (got, want) in free.iter().zip([k.sqrt() / TAU, (3.0 * k).sqrt() / TAU]) {
                assert!(((got - want) / want).abs() < 1e-9, "{got} against {want}");
            }
        }
    }
}

struct Discard;
impl StepSink<4, HenonHeiles> for Discard {}

/// Frequency diffusion of Hénon–Heiles at E = 1/8 over 13 107 time units, z = x + i p_x and
/// y + i p_y: below 1e-6 on the regular orbit (measured 1.4e-9 and 4.9e-9), above 1e-3 on the
/// chaotic one (measured 1.7e-3 and more) — the orders of Laskar's frequency-map analyses.
#[test]
fn frequency_diffusion_separates_hennon_heiles_regular_from_chaotic() {
    let (h, stride, n) = (0.01, 10, 1usize << 17);
    let dt = h * stride as f64;
    let mut diffusion = Vec::new();
    for start in [
        HenonHeiles::REGULAR_AT_EIGHTH,
        HenonHeiles::CHAOTIC_AT_EIGHTH,
    ] {
        let mut s = start;
        let (mut zx, mut zy) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            zx.push(Complex64::new(s[0], s[2]));
            zy.push(Complex64::new(s[1], s[3]));
            let t = i as f64 * dt;
            s = Rk4::new(h)
                .integrate(&mut HenonHeiles, t, s, t + dt, &mut Discard)
                .unwrap()
                .0;
        }
        let mut largest = 0f64;
        for z in [&zx, &zy] {
            let fundamental = complex_lines(z, dt, 10).unwrap()[0].frequency;
            let d = frequency_diffusion(z, &[fundamental], |half| {
                Ok(complex_lines(half, dt, 10)?
                    .iter()
                    .map(|l| l.frequency)
                    .collect())
            })
            .unwrap();
            largest = largest.max(d.relative_change);
        }
        diffusion.push(largest);
    }
    assert!(diffusion[0] < 1e-6, "regular: {:e}", diffusion[0]);
    assert!(diffusion[1] > 1e-3, "chaotic: {:e}", diffusion[1]);
}

/// On an invariant circle of the standard map at K = 0.5, NAFF's frequency of e^{iθ} over
/// 2¹⁵ iterations equals the rotation number (θ_n − θ_0)/(2πn) of the lift over 10⁶ to 1e-6.
#[test]
fn naff_gives_the_rotation_number_of_the_standard_map() {
    let map = StandardMap { k: 0.5 };
    let (mut s, mut lift) = ([0.0f64, 1.0f64], 0.0f64);
    let n = 1_000_000;
    let mut z = Vec::with_capacity(1 << 15);
    for i in 0..n {
        if i < 1 << 15 {
            z.push(Complex64::from_polar(1.0, s[0]));
        }
        let next = map.map(s);
        lift += (next[0] - s[0]).rem_euclid(TAU);
        s = next;
    }
    let rotation = lift / (TAU * n as f64);
    let naff = complex_lines(&z, 1.0, 3).unwrap()[0].frequency;
    assert!(
        (naff - rotation).abs() < 1e-6,
        "NAFF {naff}, lift {rotation}"
    );
}

/// The decimation before NAFF moves no line beyond its tolerance: a synthetic record at the
/// paper's 30 kHz with two forcing frequencies (1X, BPF), one free frequency, combination tones,
/// a tone above the pass band and one that would alias onto 200 Hz. The lines of the decimated
/// record are the tones (frequency within the reported tolerance and within 1e-7 Hz of NAFF on
/// the whole record, amplitude to 1e-6), the out-of-band tones are absent, the basis is
/// {1X, BPF, f1} and each tone's integers are those it was built from.
#[test]
fn decimation_keeps_every_line_within_its_tolerance() {
    use super::super::frequencies_report::{analyze_frequencies, FrequencySettings};
    let (fa, fb, f1) = (2500.0 / 60.0, 198.625_801_282_051_27, 127.677_94);
    let tones = [
        (f1, 1.0, 0.4, [0, 0, 1]),
        (2.0 * f1, 0.08, -0.3, [0, 0, 2]),
        (fb - f1, 0.05, 1.1, [0, 1, -1]),
        (fb, 0.03, -2.0, [0, 1, 0]),
        (fa, 0.02, 0.7, [1, 0, 0]),
        (fb - fa, 0.01, 2.5, [-1, 1, 0]),
    ];
    let out_of_band = [(1500.0, 0.3, 0.0), (7300.0, 0.5, 1.0)]; // 7300 Hz folds onto 200 Hz
    let dt = 1.0 / 30_000.0;
    let all: Vec<(f64, f64, f64)> = tones
        .iter()
        .map(|&(f, a, p, _)| (f, a, p))
        .chain(out_of_band)
        .collect();
    let x = sampled(&all, 90_000, dt);
    let settings = FrequencySettings {
        forcing: vec![("1X".into(), fa), ("BPF".into(), fb)],
        lines: 8,
    };
    let report = analyze_frequencies(&x, &x, dt, &settings, None).unwrap();
    assert_eq!(report.basis_labels, ["1X", "BPF", "f1"], "{report:?}");
    assert!(
        (report.basis_hz[2] - f1).abs() < 1e-7,
        "{:?}",
        report.basis_hz
    );
    let whole = real_lines(&x, dt, 8).unwrap();
    let lines: Vec<_> = report
        .lines
        .iter()
        .filter(|l| l.coordinate == "x")
        .collect();
    for l in &lines {
        assert!(
            (l.frequency_hz - 200.0).abs() > 1.0 && l.frequency_hz < 993.2,
            "an out-of-band tone: {l:?}"
        );
    }
    for &(f, a, _, k) in &tones {
        let l = lines
            .iter()
            .find(|l| (l.frequency_hz - f).abs() < 0.01)
            .unwrap_or_else(|| panic!("no line at {f}: {lines:?}"));
        let error = (l.frequency_hz - f).abs();
        assert!(error <= l.tolerance_hz, "{f}: error {error:e}, {l:?}");
        let full = whole
            .iter()
            .find(|w| (w.frequency_hz - f).abs() < 0.01)
            .unwrap();
        // the decimation moves the line by less than its tolerance (against NAFF of the full
        // 30 kHz record; the error against the true frequency is checked above)
        assert!(
            (l.frequency_hz - full.frequency_hz).abs() < l.tolerance_hz,
            "{l:?} {full:?}"
        );
        assert!(((l.amplitude_m - a) / a).abs() < 1e-6, "{f}: {l:?}");
        assert_eq!(l.combination, k, "{f}");
        assert!(l.residual_hz.abs() <= l.tolerance_hz, "{l:?}");
    }
}
