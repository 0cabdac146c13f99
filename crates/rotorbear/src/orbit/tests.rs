//! Known-answer tests of the orbit tools.

use super::continuation::{switch_to_doubled, Stop};
use super::curve::{continue_curve, CurveKind, CurveSettings};
use super::linalg::{self, eigenvalues, Complex};
use super::problems::{ForcedDuffing, Mathieu, PiecewiseOscillator};
use super::shooting::{brute_force, waveform};
use super::*;
use std::f64::consts::TAU;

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

/// ẍ + 0.1ẋ + x + x³ = 0.5 cos 1.4t.
fn damped_hardening() -> ForcedDuffing {
    ForcedDuffing {
        damping: 0.1,
        linear: 1.0,
        cubic: 1.0,
        forcing: 0.5,
        omega: 1.4,
    }
}

/// Liouville: det M = exp(∫ tr J dt) = exp(−cT) for ẍ + cẋ + x + x³ = F cos Ωt.
#[test]
fn duffing_multipliers_obey_liouville() {
    let problem = damped_hardening();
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
    let problem = damped_hardening();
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

/// The amplitude of the first harmonic of x over samples spanning one period.
fn first_harmonic(samples: &[[f64; 2]]) -> f64 {
    let n = samples.len() as f64;
    let (mut c, mut s) = (0.0, 0.0);
    for (k, y) in samples.iter().enumerate() {
        let (sn, cs) = (TAU * k as f64 / n).sin_cos();
        c += y[0] * cs;
        s += y[0] * sn;
    }
    2.0 * c.hypot(s) / n
}

fn hardening_duffing(omega: f64) -> ForcedDuffing {
    ForcedDuffing {
        damping: 0.02,
        linear: 1.0,
        cubic: 0.1,
        forcing: 0.02,
        omega,
    }
}

/// ẍ + 0.02ẋ + x + 0.1x³ = 0.02 cos Ωt over Ω ∈ [0.85, 1.2]: the continued frequency response
/// (first-harmonic amplitude) lies within 1 % of the harmonic-balance curve, and its two folds
/// (located, with the middle branch between them unstable) within 1 % of the harmonic-balance
/// folds.
#[test]
fn duffing_frequency_response_and_folds_match_harmonic_balance() {
    let family = FnFamily {
        system: hardening_duffing,
        period: |w: f64| TAU / w,
    };
    let shooting = ShootingSettings::new(400);
    let mut settings = ContinuationSettings::new(0.85, 1.2);
    settings.max_step = 0.02;
    let guess = brute_force(&family, 0.85, [0.0, 0.0], 400, 400).unwrap();
    let branch = continue_orbit(&family, guess, &shooting, &settings);
    assert!(matches!(branch.stop, Stop::Reached), "{:?}", branch.stop);
    let amplitude = |orbit: &PeriodicOrbit<2>| {
        first_harmonic(&waveform(&family, orbit, &shooting, 400).unwrap())
    };
    let hb = hardening_duffing(1.0);
    let curve: Vec<(f64, f64)> = (1..20_000)
        .flat_map(|k| {
            let a = 1.2 * k as f64 / 20_000.0;
            hb.harmonic_balance_frequencies(a)
                .into_iter()
                .map(move |w| (w, a))
        })
        .collect();
    let mut worst: f64 = 0.0;
    for p in &branch.points {
        let (w, a) = (p.orbit.parameter, amplitude(&p.orbit));
        let d = curve
            .iter()
            .map(|(wh, ah)| ((w - wh) / w).hypot((a - ah) / a))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d);
    }
    eprintln!("frequency response: worst relative distance to harmonic balance {worst:.2e} over {} points", branch.points.len());
    assert!(worst < 0.01);
    let folds: Vec<_> = branch.bifurcations().collect();
    assert_eq!(
        folds.len(),
        2,
        "{:?}",
        folds
            .iter()
            .map(|p| (p.label, p.orbit.parameter))
            .collect::<Vec<_>>()
    );
    // In the order of travel: the jump-down fold (largest Ω), then the jump-up one.
    let [jump_up, jump_down] = hb.harmonic_balance_folds();
    for (p, (w, a)) in folds.iter().zip([jump_down, jump_up]) {
        assert_eq!(p.label, Some(Bifurcation::Fold));
        let (ew, ea) = (p.orbit.parameter / w - 1.0, amplitude(&p.orbit) / a - 1.0);
        eprintln!("fold at Ω = {:.6} (HB {w:.6}, rel {ew:.2e}), A = {:.5} (HB {a:.5}, rel {ea:.2e}), dλ/ds = {:.1e}", p.orbit.parameter, amplitude(&p.orbit), p.tangent_parameter);
        assert!(ew.abs() < 0.01 && ea.abs() < 0.01);
        assert!(p.tangent_parameter.abs() < 1e-6);
        let near_one = p
            .orbit
            .multipliers
            .iter()
            .any(|m| m.is_real() && (m.re - 1.0).abs() < 1e-4);
        assert!(
            near_one,
            "a multiplier +1 at the fold: {:?}",
            p.orbit.multipliers
        );
    }
    let first = branch
        .points
        .iter()
        .position(|p| p.label.is_some())
        .unwrap();
    let second = branch
        .points
        .iter()
        .rposition(|p| p.label.is_some())
        .unwrap();
    for (k, p) in branch.points.iter().enumerate() {
        if k < first || k > second {
            assert!(p.orbit.stable, "Ω = {}", p.orbit.parameter);
        } else if k > first && k < second {
            assert!(
                !p.orbit.stable,
                "middle branch at Ω = {}",
                p.orbit.parameter
            );
        }
    }
}

/// The twin-well oscillator ẍ + 0.3ẋ − x + x³ = γ cos 1.2t (the Jordan & Smith parameter set):
/// the period-1 orbit continued from γ = 0.2 loses stability at a located period doubling;
/// brute-force runs see period 1 just below it, and above it a period-2 splitting whose square,
/// extrapolated linearly to zero (supercritical: d² ∝ γ − γ_PD), vanishes at the located γ.
/// The branch switched onto at the doubling holds the brute-force period-2 orbit.
#[test]
fn twin_well_period_doubling_is_where_brute_force_doubles() {
    let family = FnFamily {
        system: ForcedDuffing::twin_well,
        period: |_| TAU / 1.2,
    };
    let steps = 400;
    let shooting = ShootingSettings::new(steps);
    let guess = brute_force(&family, 0.2, [1.0, 0.0], steps, 300).unwrap();
    let mut settings = ContinuationSettings::new(0.2, 0.3);
    settings.max_step = 0.005;
    let branch = continue_orbit(&family, guess, &shooting, &settings);
    let labels: Vec<_> = branch
        .bifurcations()
        .map(|p| (p.label, p.orbit.parameter))
        .collect();
    eprintln!("twin well: {labels:?}, stop {:?}", branch.stop);
    let pd = branch
        .bifurcations()
        .find(|p| p.label == Some(Bifurcation::PeriodDoubling))
        .expect("a period doubling");
    let g = pd.orbit.parameter;
    let minus_one = pd
        .orbit
        .multipliers
        .iter()
        .any(|m| m.is_real() && (m.re + 1.0).abs() < 1e-6);
    assert!(minus_one, "{:?}", pd.orbit.multipliers);
    let distance = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    // The steady state after 4000 periods and its splittings over one and two periods.
    let steady = |gamma: f64| {
        let x = brute_force(&family, gamma, pd.orbit.state, steps, 4000).unwrap();
        let y = brute_force(&family, gamma, x, steps, 1).unwrap();
        let z = brute_force(&family, gamma, y, steps, 1).unwrap();
        (x, distance(x, y), distance(x, z))
    };
    let (_, below, _) = steady(g - 0.002);
    assert!(below < 1e-8, "period 1 below: split {below:e}");
    let (d1, d2) = (0.002, 0.004);
    let (x1, s1, back1) = steady(g + d1);
    let (_, s2, back2) = steady(g + d2);
    assert!(
        s1 > 1e-3 && back1 < 1e-8 && back2 < 1e-8,
        "{s1} {back1} {back2}"
    );
    let g0 = ((g + d1) * s2 * s2 - (g + d2) * s1 * s1) / (s2 * s2 - s1 * s1);
    eprintln!("period doubling located at γ = {g:.7}, brute force extrapolates to {g0:.7}");
    assert!((g0 - g).abs() < 2e-4);
    let doubled = switch_to_doubled(
        &family,
        pd,
        &shooting,
        &ContinuationSettings::new(g, g + 0.006),
        0.02,
    );
    assert!(matches!(doubled.stop, Stop::Reached), "{:?}", doubled.stop);
    let near = doubled
        .points
        .iter()
        .min_by(|a, b| {
            (a.orbit.parameter - g - d1)
                .abs()
                .total_cmp(&(b.orbit.parameter - g - d1).abs())
        })
        .unwrap();
    assert!(doubled
        .points
        .iter()
        .all(|p| p.orbit.periods == 2 && p.orbit.parameter >= g - 1e-9));
    let orbit = shoot(&family, g + d1, near.orbit.state, &shooting.with_periods(2)).unwrap();
    let other = brute_force(&family, g + d1, orbit.state, steps, 1).unwrap();
    let err = distance(orbit.state, x1).min(distance(other, x1));
    eprintln!("doubled orbit vs brute force at γ_PD + {d1}: {err:.2e}");
    assert!(orbit.stable && err < 1e-8);
    assert!(
        distance(orbit.state, other) > 1e-3,
        "a genuine period-2 orbit"
    );
}

fn largest_relative_error(computed: &[Complex], expected: &[Complex]) -> f64 {
    let scale = expected.iter().map(Complex::modulus).fold(0.0, f64::max);
    spectrum_error(computed, expected) / scale
}

/// ẍ + 0.1ẋ + k(x)x = cos 1.3t with k = 1 (x < 0), 4 (x ≥ 0): the shot orbit and multipliers
/// against the closed-form piecewise solution (the force is continuous at x = 0, so the
/// saltation is the identity), and Liouville det M = exp(−cT). The orbit is fourth-order
/// accurate; the monodromy first-order, since the fixed RK4 steps evaluate the Jacobian's jump
/// at x = 0 at stage times, not at the crossing: its error is low order in the step.
#[test]
fn bilinear_oscillator_matches_the_closed_form() {
    let problem = PiecewiseOscillator::bilinear(0.1, 1.0, 4.0, 1.0, 1.3);
    let family = fixed(problem, problem.period());
    let guess = brute_force(&family, 0.0, [0.5, 0.0], 1000, 300).unwrap();
    let exact = problem.closed_form_orbit(guess);
    let mut errors = Vec::new();
    for steps in [4000, 16000] {
        let orbit = shoot(&family, 0.0, guess, &ShootingSettings::new(steps)).unwrap();
        let state_err = (orbit.state[0] - exact.state[0]).hypot(orbit.state[1] - exact.state[1])
            / exact.state[0].hypot(exact.state[1]);
        let mult_err = largest_relative_error(&orbit.multipliers, &exact.multipliers);
        eprintln!("bilinear, {steps} steps: state error {state_err:.2e}, multiplier error {mult_err:.2e}, multipliers {:?}", exact.multipliers);
        assert!(state_err < 1e-6 && orbit.stable);
        errors.push(mult_err);
    }
    assert!(
        errors[1] < 1e-4 && errors[1] < 0.5 * errors[0],
        "{errors:?}"
    );
    let det = exact.monodromy[0][0] * exact.monodromy[1][1]
        - exact.monodromy[0][1] * exact.monodromy[1][0];
    assert!((det / (-0.1 * problem.period()).exp() - 1.0).abs() < 1e-7);
}

/// The oscillator of `force_jump` without its saltation: the same flow, the smooth default
/// saltation.
#[derive(Clone)]
struct WithoutSaltation(PiecewiseOscillator);
impl crate::solver::OdeSystem<2> for WithoutSaltation {
    type Fault = std::convert::Infallible;
    fn rhs(&mut self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) -> Result<(), Self::Fault> {
        self.0.rhs(t, y, d)
    }
}
impl crate::solver::Variational<2> for WithoutSaltation {
    crate::solver::rhs_jacobian_fn!(self, t, y, d, j; 2, Self::Fault {
        self.0.rhs_jacobian(t, y, d, j)
    });
}

/// ẍ + 0.1ẋ + x + 0.3 sgn x = cos 0.8t: the restoring force jumps by 0.6 at x = 0, so the
/// monodromy needs the saltation. Fixed RK4 steps make the stroboscopic map jump by
/// O(h·Δf) wherever a stage time crosses x = 0, so Newton can only reach a residual of that
/// size (tolerance 1e-3 here), and orbit and multipliers converge at first order in the step
/// to the closed-form ones (from central differences of the exact piecewise map, no saltation
/// formula). Without the saltation the multipliers are off by far more.
#[test]
fn force_jump_saltation_gives_the_closed_form_multipliers() {
    let problem = PiecewiseOscillator::force_jump(0.1, 1.0, 0.3, 1.0, 0.8);
    let family = fixed(problem, problem.period());
    let guess = brute_force(&family, 0.0, [0.5, 0.0], 1000, 300).unwrap();
    let exact = problem.closed_form_orbit(guess);
    let shooting = |steps| ShootingSettings {
        tolerance: 1e-3,
        ..ShootingSettings::new(steps)
    };
    let mut errors = Vec::new();
    for steps in [2000, 8000] {
        let start = [exact.state[0] + 0.05, exact.state[1] - 0.05];
        let orbit = shoot(&family, 0.0, start, &shooting(steps)).unwrap();
        assert!(orbit.iterations > 0);
        let state_err = (orbit.state[0] - exact.state[0]).hypot(orbit.state[1] - exact.state[1]);
        let mult_err = largest_relative_error(&orbit.multipliers, &exact.multipliers);
        eprintln!("force jump, {steps} steps: residual {:.1e}, state error {state_err:.2e}, multiplier error {mult_err:.2e}; {:?} vs {:?}", orbit.residual, orbit.multipliers, exact.multipliers);
        errors.push(mult_err);
        assert!(state_err < 2e-3);
    }
    assert!(
        errors[1] < 2e-3 && errors[1] < 0.5 * errors[0],
        "{errors:?}"
    );
    let plain = fixed(WithoutSaltation(problem), problem.period());
    let start = [exact.state[0] + 0.05, exact.state[1] - 0.05];
    let orbit = shoot(&plain, 0.0, start, &shooting(8000)).unwrap();
    let without = largest_relative_error(&orbit.multipliers, &exact.multipliers);
    eprintln!("force jump without saltation: multiplier error {without:.2e}");
    assert!(without > 20.0 * errors[1]);
    // Liouville with saltations of determinant 1.
    let product: f64 = exact.multipliers.iter().map(Complex::modulus).product();
    assert!((product / (-0.1 * problem.period()).exp() - 1.0).abs() < 1e-7);
}

/// A family whose system fails (NaN damping) past λ = 0.5: the branch stops there with the
/// typed error and keeps every point computed before.
#[test]
fn a_branch_keeps_its_points_when_the_system_fails() {
    let family = FnFamily {
        system: |forcing: f64| ForcedDuffing {
            damping: if forcing > 0.5 { f64::NAN } else { 0.1 },
            linear: 1.0,
            cubic: 1.0,
            forcing,
            omega: 0.8,
        },
        period: |_| TAU / 0.8,
    };
    let branch = continue_orbit(
        &family,
        [0.0, 0.0],
        &ShootingSettings::new(200),
        &ContinuationSettings::new(0.1, 1.0),
    );
    match &branch.stop {
        Stop::StepTooSmall {
            parameter,
            error:
                OrbitError::NonFiniteMonodromy {
                    parameter: failed, ..
                },
            ..
        } => assert!(
            *parameter > 0.499 && *parameter <= 0.5 && *failed > 0.5,
            "{:?}",
            branch.stop
        ),
        other => panic!("{other:?}"),
    }
    assert!(branch.points.len() > 5);
    assert!(branch
        .points
        .iter()
        .all(|p| p.orbit.parameter <= 0.5 && p.orbit.stable));
}

#[test]
fn rotor_cases_without_a_period_are_refused_with_the_reason() {
    use super::rotor::{forcing_period, NoPeriodicOrbit};
    let mut case = crate::case::Case::builtin("paper-6804").unwrap();
    assert!(matches!(
        forcing_period(&case),
        Err(NoPeriodicOrbit::Incommensurate { shaft_hz, ball_pass_hz })
            if (shaft_hz - 2500.0 / 60.0).abs() < 1e-9 && (ball_pass_hz - 198.6).abs() < 0.1
    ));
    case.set("bearing.cage_kinematics", "gamma-zero").unwrap();
    // 11 balls: BPF/1X = 11/2, so the common period is two revolutions.
    let t = forcing_period(&case).unwrap();
    assert!((t - 2.0 * 60.0 / 2500.0).abs() < 1e-15);
    case.set("bearing.cage_kinematics", "pitch-diameter")
        .unwrap();
    case.set("rotor.unbalance_eccentricity", "0").unwrap();
    let t = forcing_period(&case).unwrap();
    assert!((1.0 / t - 198.6).abs() < 0.1);
    case.set("contact.unloading", "true").unwrap();
    assert_eq!(forcing_period(&case), Err(NoPeriodicOrbit::ContactHistory));
}

/// The balanced paper rotor (damping 100 N·s/m) over one ball passage: the shot orbit is the
/// steady state of a brute-force run of 800 ball passages from rest (peak-to-peak of x to 1e-6
/// relative), stable, with |∏μ| = exp(−2cT/M) (Liouville: the contact force depends on the
/// position only, each saltation has determinant 1).
#[test]
fn balanced_paper_rotor_orbit_is_the_brute_force_steady_state() {
    use super::rotor::RotorFamily;
    let mut case = crate::case::Case::builtin("paper-6804").unwrap();
    case.set("rotor.unbalance_eccentricity", "0").unwrap();
    case.set("rotor.damping", "100").unwrap();
    let family = RotorFamily::fixed(&case).unwrap();
    let steps = 400;
    let guess = brute_force(&family, 0.0, [0.0; 4], steps, 400).unwrap();
    let mut shooting = ShootingSettings::new(steps);
    shooting.scale = [1e-6, 1e-3, 1e-6, 1e-3];
    shooting.tolerance = 1e-9;
    let orbit = shoot(&family, 0.0, guess, &shooting).unwrap();
    let x_pp = |w: &[[f64; 4]]| {
        let (lo, hi) = w
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s[0]), hi.max(s[0]))
            });
        hi - lo
    };
    let shot = x_pp(&waveform(&family, &orbit, &shooting, 100).unwrap());
    // Brute force from rest for 800 periods, sampled on the same grid.
    let settled = brute_force(&family, 0.0, [0.0; 4], steps, 800).unwrap();
    let steady = PeriodicOrbit {
        state: settled,
        ..orbit.clone()
    };
    let brute = x_pp(&waveform(&family, &steady, &shooting, 100).unwrap());
    let rel = (shot / brute - 1.0).abs();
    let mean_x = orbit.state[0];
    eprintln!("balanced rotor: x0 = {mean_x:.6e} m, x_pp {shot:.6e} m vs brute force {brute:.6e} m (rel {rel:.1e}); multipliers {:?}", orbit.multipliers);
    assert!(rel < 1e-6 && shot > 0.0);
    assert!(orbit.stable && orbit.multipliers.len() == 4);
    let product: f64 = orbit.multipliers.iter().map(Complex::modulus).product();
    let liouville = (-2.0 * 100.0 * orbit.period / case.rotor.mass).exp();
    eprintln!("Liouville: {product:.12e} vs {liouville:.12e}");
    assert!((product / liouville - 1.0).abs() < 1e-9);
}

/// The balanced, damped paper rotor continued in `speed.rpm` over 2500–2700 rpm: every point
/// obeys Liouville (|∏μ| = exp(−2cT/M) with T = 1/BPF there) and is stable, and the last one is
/// the steady state of a brute-force run from rest.
#[test]
fn balanced_paper_rotor_continues_in_speed() {
    use super::rotor::RotorFamily;
    let mut case = crate::case::Case::builtin("paper-6804").unwrap();
    case.set("rotor.unbalance_eccentricity", "0").unwrap();
    case.set("rotor.damping", "100").unwrap();
    let family = RotorFamily::along(&case, "speed.rpm", 2500.0).unwrap();
    let steps = 400;
    let mut shooting = ShootingSettings::new(steps);
    shooting.scale = [1e-6, 1e-3, 1e-6, 1e-3];
    shooting.tolerance = 1e-9;
    let guess = brute_force(&family, 2500.0, [0.0; 4], steps, 400).unwrap();
    let settings = ContinuationSettings::new(2500.0, 2700.0).with_parameter_scale(1000.0);
    let branch = continue_orbit(&family, guess, &shooting, &settings);
    assert!(matches!(branch.stop, Stop::Reached), "{:?}", branch.stop);
    assert!(branch.points.len() >= 10 && branch.bifurcations().count() == 0);
    let mut worst: f64 = 0.0;
    for p in &branch.points {
        let product: f64 = p.orbit.multipliers.iter().map(Complex::modulus).product();
        let liouville = (-2.0 * 100.0 * p.orbit.period / case.rotor.mass).exp();
        worst = worst.max((product / liouville - 1.0).abs());
        assert!(p.orbit.stable, "{} rpm", p.orbit.parameter);
    }
    eprintln!(
        "rotor branch: {} points, worst Liouville error {worst:.1e}",
        branch.points.len()
    );
    assert!(worst < 1e-9);
    let last = &branch.points.last().unwrap().orbit;
    let settled = brute_force(&family, last.parameter, [0.0; 4], steps, 800).unwrap();
    let err = shooting.scaled_norm(&super::shooting::sub(&settled, &last.state));
    eprintln!(
        "rotor at {:.3} rpm: orbit vs brute force (scaled) {err:.1e}",
        last.parameter
    );
    assert!(err < 1e-6);
}

/// ẍ + cẋ + 4x = cos 1.3t continued in c from 0.1 to −0.1: the complex pair
/// exp((−c/2 ± iω_d)T) leaves the unit circle at c = 0 exactly, a Neimark–Sacker point.
#[test]
fn negative_damping_is_a_located_neimark_sacker_point() {
    let family = FnFamily {
        system: |c: f64| ForcedDuffing::linear(c, 4.0, 1.0, 1.3),
        period: |_| TAU / 1.3,
    };
    let shooting = ShootingSettings::new(1000);
    let branch = continue_orbit(
        &family,
        [0.0, 0.0],
        &shooting,
        &ContinuationSettings::new(0.1, -0.1),
    );
    assert!(matches!(branch.stop, Stop::Reached), "{:?}", branch.stop);
    let located: Vec<_> = branch.bifurcations().collect();
    assert_eq!(located.len(), 1);
    let ns = located[0];
    eprintln!("Neimark-Sacker at c = {:.2e}", ns.orbit.parameter);
    assert_eq!(ns.label, Some(Bifurcation::NeimarkSacker));
    assert!(ns.orbit.parameter.abs() < 1e-9);
    assert!(ns
        .orbit
        .multipliers
        .iter()
        .all(|m| !m.is_real() && (m.modulus() - 1.0).abs() < 1e-9));
    for p in branch.points.iter().filter(|p| p.label.is_none()) {
        assert_eq!(
            p.orbit.stable,
            p.orbit.parameter > 0.0,
            "c = {}",
            p.orbit.parameter
        );
    }
}

/// The Duffing response of `duffing_frequency_response_…` continued from its small-amplitude
/// orbit at Ω = 1.03 towards Ω = 1.0 turns back at the jump-up fold (1.026) and leaves the range
/// past its start: the branch says so and keeps the fold.
#[test]
fn a_branch_folding_back_past_its_start_says_so() {
    let family = FnFamily {
        system: hardening_duffing,
        period: |w: f64| TAU / w,
    };
    let shooting = ShootingSettings::new(400);
    // The smallest harmonic-balance amplitude at Ω = 1.03, above resonance: x ≈ −A cos Ωt.
    let hb = hardening_duffing(1.03);
    let small = (1..20_000)
        .map(|k| 1.2 * k as f64 / 20_000.0)
        .find(|&a| {
            hb.harmonic_balance_frequencies(a)
                .iter()
                .any(|w| (w - 1.03).abs() < 2e-4)
        })
        .unwrap();
    let mut settings = ContinuationSettings::new(1.03, 1.0);
    settings.max_step = 0.005;
    let branch = continue_orbit(&family, [-small, 0.0], &shooting, &settings);
    assert!(matches!(branch.stop, Stop::FoldedBack), "{:?}", branch.stop);
    let labels: Vec<_> = branch
        .bifurcations()
        .map(|p| (p.label, p.orbit.parameter))
        .collect();
    assert_eq!(labels.len(), 1, "{labels:?}");
    assert_eq!(labels[0].0, Some(Bifurcation::Fold));
    assert!((labels[0].1 - 1.026012).abs() < 0.01 * 1.026012);
}

/// The unbalanced paper rotor with `gamma-zero` cage kinematics (damping 100 N·s/m): period
/// two revolutions (11 balls); the orbit is the brute-force steady state and obeys Liouville
/// (reported with the largest Q it reaches, to show which contact regimes it crosses).
#[test]
fn gamma_zero_paper_rotor_orbit_over_two_revolutions() {
    use super::rotor::RotorFamily;
    use crate::solver::OdeSystem;
    let mut case = crate::case::Case::builtin("paper-6804").unwrap();
    case.set("bearing.cage_kinematics", "gamma-zero").unwrap();
    case.set("rotor.damping", "100").unwrap();
    let family = RotorFamily::fixed(&case).unwrap();
    let steps = 8000; // per two revolutions (48 ms)
    let mut shooting = ShootingSettings::new(steps);
    shooting.scale = [1e-6, 1e-3, 1e-6, 1e-3];
    shooting.tolerance = 1e-9;
    let guess = brute_force(&family, 0.0, [0.0; 4], steps, 40).unwrap();
    let orbit = shoot(&family, 0.0, guess, &shooting).unwrap();
    assert!((orbit.period - 2.0 * 60.0 / 2500.0).abs() < 1e-15);
    let settled = brute_force(&family, 0.0, [0.0; 4], steps, 120).unwrap();
    let err = shooting.scaled_norm(&super::shooting::sub(&settled, &orbit.state));
    let product: f64 = orbit.multipliers.iter().map(Complex::modulus).product();
    let liouville = (-2.0 * 100.0 * orbit.period / case.rotor.mass).exp();
    let mut model = family.system(0.0).unwrap();
    let mut q_max: f64 = 0.0;
    for (k, y) in waveform(&family, &orbit, &shooting, 2000)
        .unwrap()
        .iter()
        .enumerate()
    {
        let mut d = [0.0; 4];
        model
            .rhs(k as f64 * orbit.period / 2000.0, y, &mut d)
            .unwrap();
        q_max = q_max.max(model.max_q());
    }
    eprintln!(
        "gamma-zero rotor: brute force {err:.1e}, Liouville {:.1e}, max Q {q_max:.3}, stable {}",
        product / liouville - 1.0,
        orbit.stable
    );
    assert!(err < 1e-6 && orbit.stable);
    assert!((product / liouville - 1.0).abs() < 1e-9);
}

/// The balanced paper rotor at 5 kg (damping 100 N·s/m) reaches Q ≈ 2 > 1.78: its balls
/// enter the Komvopoulos–Ye elastoplastic regime every passage, so the monodromy carries
/// saltations. Newton from a state 20 nm off the brute-force steady state returns to it, and
/// Liouville holds (the saltations have determinant 1).
#[test]
fn heavy_paper_rotor_orbit_crosses_the_elastoplastic_boundary() {
    use super::rotor::RotorFamily;
    use crate::solver::OdeSystem;
    let mut case = crate::case::Case::builtin("paper-6804").unwrap();
    case.set("rotor.unbalance_eccentricity", "0").unwrap();
    case.set("rotor.damping", "100").unwrap();
    case.set("rotor.mass", "5").unwrap();
    let family = RotorFamily::fixed(&case).unwrap();
    let steps = 400;
    let mut shooting = ShootingSettings::new(steps);
    shooting.scale = [1e-6, 1e-3, 1e-6, 1e-3];
    shooting.tolerance = 1e-9;
    let settled = brute_force(&family, 0.0, [0.0; 4], steps, 1000).unwrap();
    let start = [settled[0] + 2e-8, settled[1], settled[2] - 2e-8, settled[3]];
    let orbit = shoot(&family, 0.0, start, &shooting).unwrap();
    let err = shooting.scaled_norm(&super::shooting::sub(&settled, &orbit.state));
    let product: f64 = orbit.multipliers.iter().map(Complex::modulus).product();
    let liouville = (-2.0 * 100.0 * orbit.period / case.rotor.mass).exp();
    let mut model = family.system(0.0).unwrap();
    let mut q_max: f64 = 0.0;
    for (k, y) in waveform(&family, &orbit, &shooting, 400)
        .unwrap()
        .iter()
        .enumerate()
    {
        let mut d = [0.0; 4];
        model
            .rhs(k as f64 * orbit.period / 400.0, y, &mut d)
            .unwrap();
        q_max = q_max.max(model.max_q());
    }
    eprintln!("5 kg rotor: {} Newton iterations, residual {:.1e}, vs brute force {err:.1e}, Liouville {:.1e}, max Q {q_max:.3}", orbit.iterations, orbit.residual, product / liouville - 1.0);
    assert!(q_max > 1.78, "the orbit enters the elastoplastic regime");
    assert!(orbit.iterations > 0 && err < 1e-6 && orbit.stable);
    assert!((product / liouville - 1.0).abs() < 1e-9);
}
