//! Known-answer tests of the orbit tools.

use super::continuation::{switch_to_doubled, Stop};
use super::curve::{continue_curve, CurveKind, CurveSettings};
use super::linalg::{self, eigenvalues, Complex};
use super::problems::{ForcedDuffing, Mathieu, PiecewiseOscillator};
use super::shooting::{brute_force, waveform};
use super::*;
use std::f64::consts::{PI, TAU};

/// A deterministic pseudo-random sequence in [−1, 1) (a 64-bit LCG).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The largest distance from an expected eigenvalue to the nearest computed one.
fn spectrum_error(computed: &[Complex], expected: &[Complex]) -> f64 {
    assert_eq!(computed.len(), expected.len());
    expected
        .iter()
        .map(|e| {
            computed
                .iter()
                .map(|c| (c.re - e.re).hypot(c.im - e.im))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut out = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            out[i][j] = (0..N).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// Q D Qᵀ with Q a product of three Householder reflections (orthogonal by construction) and D
/// block diagonal with the 2×2 blocks [[a, b], [−b, a]] (eigenvalues a ± ib) and real entries.
fn similar_to<const N: usize>(d: [[f64; N]; N], rng: &mut Lcg) -> [[f64; N]; N] {
    let mut q = [[0.0; N]; N];
    for (i, row) in q.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _ in 0..3 {
        let v: Vec<f64> = (0..N).map(|_| rng.next()).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let mut h = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                h[i][j] = f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
            }
        }
        q = mat_mul(&q, &h);
    }
    let mut qt = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            qt[i][j] = q[j][i];
        }
    }
    mat_mul(&mat_mul(&q, &d), &qt)
}

#[test]
fn eigenvalues_of_an_8x8_similarity_transform_match_the_known_spectrum() {
    let mut rng = Lcg(7);
    let mut d = [[0.0; 8]; 8];
    let pairs = [(0.3, 0.9), (-0.95, 0.2), (1e-3, 1e-3)];
    for (k, &(a, b)) in pairs.iter().enumerate() {
        d[2 * k][2 * k] = a;
        d[2 * k + 1][2 * k + 1] = a;
        d[2 * k][2 * k + 1] = b;
        d[2 * k + 1][2 * k] = -b;
    }
    d[6][6] = -1.7;
    d[7][7] = 2.5;
    d[6][7] = 0.4; // upper triangular block: eigenvalues stay on the diagonal
    let a = similar_to(d, &mut rng);
    let mut expected: Vec<Complex> = pairs
        .iter()
        .flat_map(|&(a, b)| [Complex::new(a, b), Complex::new(a, -b)])
        .collect();
    expected.extend([Complex::new(-1.7, 0.0), Complex::new(2.5, 0.0)]);
    let computed = eigenvalues(&a).unwrap();
    let err = spectrum_error(&computed, &expected);
    assert!(err < 1e-13, "eigenvalue error {err:e}");
    assert_eq!(computed[0], Complex::new(computed[0].re, 0.0));
    assert!((computed[0].re - 2.5).abs() < 1e-13, "sorted by modulus");
    assert_eq!(computed.iter().filter(|z| z.is_real()).count(), 2);
}

#[test]
fn eigenvalues_of_random_matrices_keep_trace_and_determinant() {
    let mut rng = Lcg(11);
    for _ in 0..50 {
        let mut a = [[0.0; 6]; 6];
        a.iter_mut().flatten().for_each(|v| *v = rng.next());
        let mu = eigenvalues(&a).unwrap();
        let trace: f64 = (0..6).map(|i| a[i][i]).sum();
        let (mut pr, mut pi) = (1.0, 0.0);
        for z in &mu {
            (pr, pi) = (pr * z.re - pi * z.im, pr * z.im + pi * z.re);
        }
        let det = linalg::determinant(a.iter().map(|r| r.to_vec()).collect());
        assert!((mu.iter().map(|z| z.re).sum::<f64>() - trace).abs() < 1e-12);
        assert!(mu.iter().map(|z| z.im).sum::<f64>().abs() < 1e-12);
        assert!((pr - det).abs() < 1e-12 && pi.abs() < 1e-12);
    }
}

#[test]
fn eigenvalues_of_small_and_defective_matrices() {
    assert_eq!(eigenvalues(&[[3.0]]).unwrap(), vec![Complex::new(3.0, 0.0)]);
    let jordan = eigenvalues(&[[-1.0, 1.0], [0.0, -1.0]]).unwrap();
    assert!(spectrum_error(&jordan, &[Complex::new(-1.0, 0.0); 2]) < 1e-15);
    let rotation = eigenvalues(&[[0.0, -2.0], [2.0, 0.0]]).unwrap();
    assert!(
        spectrum_error(
            &rotation,
            &[Complex::new(0.0, 2.0), Complex::new(0.0, -2.0)]
        ) < 1e-15
    );
    assert_eq!(rotation[0].im, 2.0);
    // The companion matrix of (μ − 1)(μ + 2)(μ² + 1) = μ⁴ + μ³ − μ² + μ − 2.
    let companion = [
        [-1.0, 1.0, -1.0, 2.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ];
    let roots = [
        Complex::new(1.0, 0.0),
        Complex::new(-2.0, 0.0),
        Complex::new(0.0, 1.0),
        Complex::new(0.0, -1.0),
    ];
    assert!(spectrum_error(&eigenvalues(&companion).unwrap(), &roots) < 1e-13);
    assert!(matches!(
        eigenvalues(&[[f64::NAN]]),
        Err(linalg::EigenError::NonFinite {
            row: 0,
            column: 0,
            ..
        })
    ));
}

fn fixed<S: Clone>(system: S, period: f64) -> FnFamily<impl Fn(f64) -> S, impl Fn(f64) -> f64> {
    FnFamily {
        system: move |_| system.clone(),
        period: move |_| period,
    }
}

/// ẍ + 2ζωẋ + ω²x = F cos Ωt: the multipliers over T = 2π/Ω are exp((−ζω ± iω_d)T).
#[test]
fn linear_oscillator_multipliers_match_the_closed_form() {
    let (zeta, w) = (0.05, 2.0);
    let problem = ForcedDuffing::linear(2.0 * zeta * w, w * w, 1.0, 1.3);
    let family = fixed(problem, problem.period());
    let orbit = shoot(&family, 0.0, [0.0, 0.0], &ShootingSettings::new(4000)).unwrap();
    let expected = problem.linear_multipliers();
    let err = spectrum_error(&orbit.multipliers, &expected);
    eprintln!("linear oscillator multiplier error {err:e}");
    assert!(
        err < 1e-11,
        "multiplier error {err:e}: {orbit:?} vs {expected:?}"
    );
    assert!(
        orbit.stable && orbit.iterations == 1,
        "a linear map: one Newton step"
    );
    // The orbit is the analytic steady state X cos(Ωt − φ).
    let (re, im) = (w * w - 1.69, 2.0 * zeta * w * 1.3);
    let (amp, phase) = (1.0 / re.hypot(im), im.atan2(re));
    assert!((orbit.state[0] - amp * phase.cos()).abs() < 1e-10);
    assert!((orbit.state[1] - amp * 1.3 * phase.sin()).abs() < 1e-10);
}

/// Liouville: det M = exp(∫ tr J dt) = exp(−cT) for ẍ + cẋ + x + x³ = F cos Ωt.
#[test]
fn duffing_multipliers_obey_liouville() {
    let problem = ForcedDuffing {
        damping: 0.1,
        linear: 1.0,
        cubic: 1.0,
        forcing: 0.5,
        omega: 1.4,
    };
    let family = fixed(problem, problem.period());
    let settings = ShootingSettings::new(800);
    let guess = brute_force(&family, 0.0, [0.0, 0.0], 800, 200).unwrap();
    let orbit = shoot(&family, 0.0, guess, &settings).unwrap();
    let product: f64 = orbit.multipliers.iter().map(Complex::modulus).product();
    let liouville = (-problem.damping * problem.period()).exp();
    assert!(
        (product / liouville - 1.0).abs() < 1e-9,
        "{product} vs {liouville}"
    );
    assert!(orbit.stable);
}

#[test]
fn newton_failures_are_typed() {
    let problem = ForcedDuffing {
        damping: 0.1,
        linear: 1.0,
        cubic: 1.0,
        forcing: 0.5,
        omega: 1.4,
    };
    let family = fixed(problem, problem.period());
    let mut settings = ShootingSettings::new(200);
    settings.max_iterations = 1;
    match shoot(&family, 0.25, [3.0, 0.0], &settings) {
        Err(OrbitError::NewtonNotConverged {
            parameter,
            iterations: 1,
            residual,
            ..
        }) => assert!(parameter == 0.25 && residual > 1e-3),
        other => panic!("{other:?}"),
    }
    let softening = ForcedDuffing {
        cubic: -1.0,
        ..problem
    };
    let family = fixed(softening, softening.period());
    assert!(matches!(
        shoot(&family, 0.5, [10.0, 0.0], &settings),
        Err(OrbitError::NonFiniteMonodromy { parameter, .. }) if parameter == 0.5
    ));
}

fn mathieu_family(q: f64) -> FnFamily<impl Fn(f64) -> Mathieu, impl Fn(f64) -> f64> {
    FnFamily {
        system: move |a| Mathieu { a, q },
        period: |_| Mathieu::PERIOD,
    }
}

/// The first tongue of the Mathieu equation: continuing x = 0 in a at q = 0.1 locates both
/// boundaries as period doublings; continuing each in (q, a) to q = 0.5 follows
/// A&S 20.2.25 to within its first omitted term, with the multipliers −1 (twice) over π.
#[test]
fn mathieu_first_tongue_follows_abramowitz_stegun() {
    let shooting = ShootingSettings::new(2000);
    let q0 = 0.1;
    let mut settings = ContinuationSettings::new(1.3, 0.7);
    settings.max_step = 0.02;
    let branch = continue_orbit(&mathieu_family(q0), [0.0, 0.0], &shooting, &settings);
    assert!(matches!(branch.stop, Stop::Reached), "{:?}", branch.stop);
    let located: Vec<_> = branch.bifurcations().collect();
    assert_eq!(located.len(), 2, "{located:?}");
    let (lower, upper) = Mathieu::first_tongue(q0);
    for (point, expected) in located.iter().zip([upper, lower]) {
        assert_eq!(point.label, Some(Bifurcation::PeriodDoubling));
        let err = (point.orbit.parameter - expected).abs();
        assert!(
            err < 2.0 * Mathieu::first_tongue_truncation(q0) + 1e-9,
            "{err:e}"
        );
    }
    let family_of = |q: f64| mathieu_family(q);
    for point in &located {
        let mut curve_settings = CurveSettings::new(q0, 0.5);
        curve_settings.max_step = 0.05;
        let curve = continue_curve(
            &family_of,
            CurveKind::PeriodDoubling,
            point.orbit.state,
            point.orbit.parameter,
            &shooting,
            &curve_settings,
        );
        assert!(curve.error.is_none(), "{:?}", curve.error);
        assert!(curve.points.len() >= 8);
        let last = curve.points.last().unwrap().parameters[0];
        assert!(last > 0.45, "reached q = {last}");
        for p in &curve.points {
            let [q, a] = p.parameters;
            let (b1, a1) = Mathieu::first_tongue(q);
            let series = if point.orbit.parameter > 1.0 { a1 } else { b1 };
            let err = (a - series).abs();
            assert!(
                err < 1.2 * Mathieu::first_tongue_truncation(q) + 1e-9,
                "q {q}: {err:e}"
            );
            let off = spectrum_error(&p.orbit.multipliers, &[Complex::new(-1.0, 0.0); 2]);
            assert!(off < 1e-4, "q {q}: multipliers {:?}", p.orbit.multipliers);
        }
    }
}
