//! Whole-model checks against answers that do not come from the simulator: an independent
//! static-equilibrium solve, energy conservation of the conservative system, and the
//! ball-pass line found by a plain DFT.

use rotorbear::case::Case;
use rotorbear::simulate::{self, Observer, Recorder, Sample};
use rotorbear::test_problems::paper_6804_with;
use std::f64::consts::PI;

fn paper() -> Case {
    Case::builtin("paper-6804").unwrap()
}

/// Independent static solve: the x at which the bearing force, averaged over the cage angle
/// across one ball spacing, balances M g. Uses the closed-form elastic Komvopoulos–Ye force
/// (Hertz times √(1 − d/2R), d = δ/2 per contact) written out here, and bisection.
fn static_equilibrium_x(case: &Case) -> (f64, f64) {
    let b = &case.bearing;
    let m = &case.materials;
    let e = 1.0
        / ((1.0 - m.ball.poisson_ratio.powi(2)) / m.ball.youngs_modulus
            + (1.0 - m.race.poisson_ratio.powi(2)) / m.race.youngs_modulus);
    let r = b.ball_diameter / 2.0;
    let n = b.ball_count as usize;
    let force = |delta: f64| {
        let d = delta / 2.0;
        4.0 / 3.0 * e * r.sqrt() * d.powf(1.5) * (1.0 - d / (2.0 * r)).sqrt()
    };
    let q_of = |delta: f64| {
        let d = delta / 2.0;
        e / case.contact.yield_stress * (d / (2.0 * r - d)).sqrt()
    };
    let averaged = |x: f64| {
        let quad = 256;
        let mut total = 0.0;
        for k in 0..quad {
            let phi = (k as f64 + 0.5) / quad as f64 * 2.0 * PI / n as f64;
            for j in 0..n {
                let th = phi + 2.0 * PI * j as f64 / n as f64;
                let delta = x * th.cos();
                if delta > 0.0 {
                    total += force(delta) * th.cos();
                }
            }
        }
        total / quad as f64
    };
    let target = case.rotor.mass * case.rotor.gravity;
    let (mut lo, mut hi) = (0.0, 1e-3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if averaged(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let x = 0.5 * (lo + hi);
    (x, q_of(x))
}

#[test]
fn damped_mean_position_equals_the_static_equilibrium() {
    let mut case = paper();
    case.set("rotor.damping", "100").unwrap();
    for mass in ["0.5", "1.46", "2.5"] {
        case.set("rotor.mass", mass).unwrap();
        let report = simulate::run(&case, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
        let (x_static, q) = static_equilibrium_x(&case);
        assert!(
            q < 1.78,
            "the static solve assumes elastic contact (Q = {q})"
        );
        let rel = (report.steady.x_mean - x_static).abs() / x_static;
        assert!(
            rel < 0.005,
            "M = {mass}: mean x {} vs static {} (rel {rel:.2e})",
            report.steady.x_mean,
            x_static
        );
        assert!(
            report.steady.y_mean.abs() < 0.005 * x_static,
            "y mean {}",
            report.steady.y_mean
        );
    }
}

struct Energy {
    mass: f64,
    gravity: f64,
    stiffness: f64,
    angles: Vec<f64>,
    first: Option<f64>,
    worst: f64,
    scale: f64,
}

impl Observer for Energy {
    fn observe(&mut self, s: &Sample<'_>) -> rotorbear::Result<()> {
        let [x, vx, y, vy] = s.state;
        let mut potential = -self.mass * self.gravity * x;
        for th in &self.angles {
            let delta = x * th.cos() + y * th.sin();
            if delta > 0.0 {
                // F = K (δ/2)^{3/2} ⇒ V = ∫F dδ = (4/5) K (δ/2)^{5/2}
                potential += 0.8 * self.stiffness * (delta / 2.0).powf(2.5);
            }
        }
        let energy = 0.5 * self.mass * (vx * vx + vy * vy) + potential;
        let e0 = *self.first.get_or_insert(energy);
        self.worst = self.worst.max((energy - e0).abs());
        self.scale = self.scale.max(0.5 * self.mass * (vx * vx + vy * vy));
        Ok(())
    }
}

#[test]
fn undamped_hertz_rotor_at_rest_conserves_energy() {
    let case = paper_6804_with(&[
        ("contact.law", "hertz"),
        ("speed.rpm", "0"),
        ("simulation.duration", "1"),
        ("simulation.initial_state", "[1e-9, 0.0, 3e-6, 0.0]"),
    ]);
    let n = case.bearing.ball_count as usize;
    let e = 1.0 / ((1.0 - 0.09) / 200e9 + (1.0 - 0.46f64.powi(2)) / 2.5e9);
    let mut obs = Energy {
        mass: case.rotor.mass,
        gravity: case.rotor.gravity,
        stiffness: 4.0 / 3.0 * e * (case.bearing.ball_diameter / 2.0).sqrt(),
        angles: (0..n).map(|j| 2.0 * PI * j as f64 / n as f64).collect(),
        first: None,
        worst: 0.0,
        scale: 0.0,
    };
    simulate::run(&case, &mut obs).unwrap();
    let drift = obs.worst / obs.scale;
    // RK4 on an oscillation of angular frequency ω loses a fraction ≈ (hω)^6/72 of its energy
    // per step; with hω ≈ 0.05 over 30 000 steps that is ≈ 6e-6. The contact also switches on
    // and off (a non-smooth potential), which RK4 resolves to a similar order.
    assert!(obs.scale > 0.0);
    assert!(
        drift < 1e-5,
        "energy drift {drift:.3e} of the peak kinetic energy"
    );
}

/// Amplitude of the Hann-windowed DFT of `x` (sampled at `dt`) at frequency `f`.
fn dft_amplitude(x: &[f64], dt: f64, f: f64) -> f64 {
    let n = x.len();
    let (mut re, mut im) = (0.0, 0.0);
    let w = 2.0 * PI * f * dt;
    for (k, v) in x.iter().enumerate() {
        let hann = 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos();
        let (s, c) = (w * k as f64).sin_cos();
        re += hann * v * c;
        im -= hann * v * s;
    }
    (re * re + im * im).sqrt()
}

#[test]
fn damped_spectrum_at_2500_rpm_peaks_at_the_ball_pass_frequency() {
    let mut case = paper();
    case.set("rotor.damping", "100").unwrap();
    case.set("simulation.duration", "3").unwrap();
    let mut rec = Recorder::new(1.0, 1);
    let report = simulate::run(&case, &mut rec).unwrap();
    let mean = rec.samples.iter().map(|s| s.state[0]).sum::<f64>() / rec.samples.len() as f64;
    let x: Vec<f64> = rec.samples.iter().map(|s| s.state[0] - mean).collect();
    let dt = case.solver.dt;
    let argmax = |lo: f64, hi: f64, step: f64| {
        let mut best = (lo, 0.0);
        let mut f = lo;
        while f <= hi {
            let a = dft_amplitude(&x, dt, f);
            if a > best.1 {
                best = (f, a);
            }
            f += step;
        }
        best
    };
    let (coarse, _) = argmax(5.0, 1000.0, 0.5);
    let (fine, _) = argmax(coarse - 1.0, coarse + 1.0, 0.02);
    // Independent expectation: n·ω_c/2π with ω_c = ω(1 − d_b/d_m)/2 (Eqs. 12–14).
    let expected = 11.0 * 0.5 * (1.0 - 3.465 / 26.0) * 2500.0 / 60.0;
    assert!((report.ball_pass_frequency_hz - expected).abs() < 1e-9);
    assert!(
        (fine - expected).abs() <= 1.0,
        "peak at {fine} Hz, ball pass {expected} Hz"
    );
}

/// The runs (nothing recorded) of the paper case damped at 100 N·s/m over 0.5 s and of the
/// same case with `variant` (keys and values as [`Case::set`] takes them) applied.
fn damped_and_variant(variant: &[(&str, &str)]) -> (simulate::RunReport, simulate::RunReport) {
    let base = paper_6804_with(&[("rotor.damping", "100"), ("simulation.duration", "0.5")]);
    let mut other = base.clone();
    for (k, v) in variant {
        other.set(k, v).unwrap();
    }
    let a = simulate::run(&base, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    let b = simulate::run(&other, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    (a, b)
}

#[test]
fn groove_geometry_runs_and_is_stiffer_than_sphere_on_flat() {
    // A conforming groove spreads the load: less deflection than the paper's sphere-on-flat.
    let (a, b) = damped_and_variant(&[("contact.geometry", "groove")]);
    assert!(
        b.steady.x_mean < a.steady.x_mean,
        "{} vs {}",
        b.steady.x_mean,
        a.steady.x_mean
    );
    assert!(b.steady.x_mean > 0.0);
}

#[test]
fn adaptive_and_fixed_step_runs_agree_on_the_damped_paper_case() {
    // a: fixed-step RK4, b: DOPRI5
    let (a, b) = damped_and_variant(&[("solver.method", "dopri5"), ("solver.tolerance", "1e-9")]);
    let rel = (a.steady.x_mean - b.steady.x_mean).abs() / a.steady.x_mean;
    assert!(
        rel < 1e-7,
        "mean x {} vs {}",
        a.steady.x_mean,
        b.steady.x_mean
    );
    assert_eq!(a.samples, b.samples);
    assert!(
        b.solver.steps < a.solver.steps,
        "adaptive took {} steps",
        b.solver.steps
    );
}

#[test]
fn clearance_unloads_the_upper_balls_and_lowers_the_rotor() {
    let (a, b) = damped_and_variant(&[("bearing.clearance", "5e-6")]);
    // With a clearance c the rotor must travel c further before the balls carry the load, and
    // fewer balls share it, so it sits lower by more than c.
    assert!(
        b.steady.x_mean - a.steady.x_mean > 5e-6,
        "{} vs {}",
        b.steady.x_mean,
        a.steady.x_mean
    );
}

// ---------------------------------------------------------------- linearised modes

/// ∫_{−π/2}^{π/2} cos^{1/2}ψ dψ = √π Γ(3/4)/Γ(5/4) = 4√π Γ(3/4)/Γ(1/4), with the tabulated
/// Γ(3/4) = 1.2254167024651776 and Γ(1/4) = 3.6256099082219083 (Abramowitz & Stegun 6.1).
fn cos_half_integral() -> f64 {
    4.0 * PI.sqrt() * 1.225_416_702_465_177_6 / 3.625_609_908_221_908
}

/// Jones/Harris load-distribution integral for a radially loaded bearing with zero clearance
/// and n Hertz balls of F = K_b δ^{3/2}, averaged over the ball positions (n/2π ∫ … dψ):
/// W = n K_b δ_r^{3/2} J_r with J_r = (1/2π)∫cos^{5/2} = (0.6/2π)∫cos^{1/2} (the reduction
/// ∫cos^m = (m−1)/m ∫cos^{m−2}); K_xx = (3/2) n K_b δ_r^{1/2} J_r and
/// K_yy = (3/2) n K_b δ_r^{1/2} (1/2π)(∫cos^{1/2} − ∫cos^{5/2}) = (2/3) K_xx.
/// Returns (δ_r, K_xx, K_yy).
fn jones(load: f64, n: f64, kb: f64) -> (f64, f64, f64) {
    let i_half = cos_half_integral();
    let jr = 0.6 * i_half / (2.0 * PI);
    let jy = 0.4 * i_half / (2.0 * PI);
    let delta = (load / (n * kb * jr)).powf(2.0 / 3.0);
    let kxx = 1.5 * n * kb * delta.sqrt() * jr;
    let kyy = 1.5 * n * kb * delta.sqrt() * jy;
    (delta, kxx, kyy)
}

fn modulus(case: &Case) -> f64 {
    let m = &case.materials;
    1.0 / ((1.0 - m.ball.poisson_ratio.powi(2)) / m.ball.youngs_modulus
        + (1.0 - m.race.poisson_ratio.powi(2)) / m.race.youngs_modulus)
}

#[test]
fn hertz_modes_match_the_jones_load_distribution_integral() {
    for sharing in ["split", "whole"] {
        for mass in [0.5, 1.42, 2.5] {
            let mut case = paper();
            case.set("contact.law", "hertz").unwrap();
            case.set("contact.deflection_sharing", sharing).unwrap();
            case.set("rotor.mass", &mass.to_string()).unwrap();
            let m = rotorbear::modes::linear_modes(&case, 24).unwrap();
            // Per ball: sphere-on-flat K = (4/3)E'√R on δ (whole) or on δ/2 (split).
            let k_contact = 4.0 / 3.0 * modulus(&case) * (case.bearing.ball_diameter / 2.0).sqrt();
            let kb = if sharing == "whole" {
                k_contact
            } else {
                k_contact / 2f64.powf(1.5)
            };
            let (delta, kxx, kyy) = jones(mass * 9.81, 11.0, kb);
            let fx = (kxx / mass).sqrt() / (2.0 * PI);
            let fy = (kyy / mass).sqrt() / (2.0 * PI);
            let rel = |a: f64, b: f64| (a - b).abs() / b;
            let got = &m;
            for (what, a, b) in [
                ("x_static", got.static_displacement_m.x, delta),
                ("k_xx", got.stiffness_n_per_m.xx, kxx),
                ("k_yy", got.stiffness_n_per_m.yy, kyy),
                ("f_x", got.natural_frequencies_hz.x, fx),
                ("f_y", got.natural_frequencies_hz.y, fy),
            ] {
                assert!(
                    rel(a, b) < 0.005,
                    "{sharing} {mass} kg {what}: modes {a:e} vs Jones {b:e}"
                );
            }
            assert!(got.stiffness_n_per_m.xy.abs() < 1e-3 * kxx);
            assert!(got.static_displacement_m.y.abs() < 1e-3 * delta);
        }
    }
}

/// Independent solve for `whole` with the Komvopoulos–Ye law: the elastic branch written out
/// here (F = (2√2/3) E' a' δ with a' = √(2Rδ − δ²), Eqs. 1–5 combined, the whole δ on one
/// contact), the bearing force averaged over the cage angle, x from bisection, and the
/// stiffness as a finite difference of that averaged force.
fn whole_reference(case: &Case) -> (f64, f64, f64, f64) {
    let e = modulus(case);
    let r = case.bearing.ball_diameter / 2.0;
    let n = case.bearing.ball_count as usize;
    let force = |d: f64| {
        if d <= 0.0 {
            0.0
        } else {
            2.0 * 2f64.sqrt() / 3.0 * e * (2.0 * r * d - d * d).sqrt() * d
        }
    };
    let averaged = |x: f64, y: f64| {
        let quad = 128;
        let (mut fx, mut fy) = (0.0, 0.0);
        for k in 0..quad {
            let phi = (k as f64 + 0.5) / quad as f64 * 2.0 * PI / n as f64;
            for j in 0..n {
                let (s, c) = (phi + 2.0 * PI * j as f64 / n as f64).sin_cos();
                let f = force(x * c + y * s);
                fx += f * c;
                fy += f * s;
            }
        }
        (fx / quad as f64, fy / quad as f64)
    };
    let load = case.rotor.mass * case.rotor.gravity;
    let (mut lo, mut hi) = (0.0, 1e-3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if averaged(mid, 0.0).0 < load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let x = 0.5 * (lo + hi);
    let h = 1e-4 * x;
    let kxx = (averaged(x + h, 0.0).0 - averaged(x - h, 0.0).0) / (2.0 * h);
    let kyy = (averaged(x, h).1 - averaged(x, -h).1) / (2.0 * h);
    let m = case.rotor.mass;
    let q = e / case.contact.yield_stress * (x / (2.0 * r - x)).sqrt();
    assert!(q < 1.78, "the reference assumes elastic contact (Q = {q})");
    (
        x,
        (kxx / m).sqrt() / (2.0 * PI),
        (kyy / m).sqrt() / (2.0 * PI),
        kxx,
    )
}

#[test]
fn whole_sharing_matches_an_independent_static_and_modal_solve() {
    for mass in [0.5, 1.42, 2.5] {
        let mut case = paper();
        case.set("contact.deflection_sharing", "whole").unwrap();
        case.set("rotor.mass", &mass.to_string()).unwrap();
        let m = rotorbear::modes::linear_modes(&case, 24).unwrap();
        let (x, fx, fy, _) = whole_reference(&case);
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(m.static_displacement_m.x, x) < 0.005,
            "{mass}: x {m:?} vs {x}"
        );
        assert!(
            rel(m.natural_frequencies_hz.x, fx) < 0.005,
            "{mass}: f_x {} vs {fx}",
            m.natural_frequencies_hz.x
        );
        assert!(
            rel(m.natural_frequencies_hz.y, fy) < 0.005,
            "{mass}: f_y {} vs {fy}",
            m.natural_frequencies_hz.y
        );
        // Whole against split at the same load: per ball the same force on half the
        // deflection, so twice the stiffness and √2 the frequency (exact for Hertz balls; the
        // elastic Komvopoulos–Ye branch is Hertz to O(δ/R)).
        case.set("contact.deflection_sharing", "split").unwrap();
        let s = rotorbear::modes::linear_modes(&case, 24).unwrap();
        let ratio = m.natural_frequencies_hz.x / s.natural_frequencies_hz.x;
        assert!(
            (ratio - 2f64.sqrt()).abs() < 0.005 * 2f64.sqrt(),
            "{mass}: ratio {ratio}"
        );
        let dx = s.static_displacement_m.x / m.static_displacement_m.x;
        assert!((dx - 2.0).abs() < 0.01, "{mass}: displacement ratio {dx}");
    }
}

/// Highest Hann-windowed DFT amplitude of `x` between `lo` and `hi` Hz: a 0.5 Hz scan, then
/// 0.01 Hz around the best.
fn spectral_peak(x: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
    let scan = |a: f64, b: f64, step: f64| {
        let mut best = (a, 0.0);
        let mut f = a;
        while f <= b {
            let v = dft_amplitude(x, dt, f);
            if v > best.1 {
                best = (f, v);
            }
            f += step;
        }
        best.0
    };
    let c = scan(lo, hi, 0.5);
    scan(c - 0.6, c + 0.6, 0.01)
}

#[test]
fn modes_frequencies_match_the_free_decay_of_a_lightly_damped_rotor() {
    // Split at 2500 rpm (its modes lie well below the ball-pass line) against the mean over
    // the cage positions; whole at rest against the one cage position it sits at.
    for (sharing, rpm, positions) in [("split", "2500", 24), ("whole", "0", 1)] {
        let mut case = paper_6804_with(&[
            ("contact.deflection_sharing", sharing),
            ("speed.rpm", rpm),
            ("rotor.mass", "1.42"),
            ("rotor.unbalance_eccentricity", "0"),
            ("rotor.damping", "3"),
            ("simulation.duration", "1.2"),
        ]);
        let m = rotorbear::modes::linear_modes(&case, positions).unwrap();
        let x0 = m.static_displacement_m.x;
        // Start 2 % off the equilibrium in x and y: small against the static deflection (the
        // Hertz frequency shift goes with the amplitude squared), large against the
        // varying-compliance response at the ball-pass frequency.
        case.set(
            "simulation.initial_state",
            &format!("[{:?}, 0.0, {:?}, 0.0]", 1.02 * x0, 0.02 * x0),
        )
        .unwrap();
        let mut rec = Recorder::new(0.0, 1);
        simulate::run(&case, &mut rec).unwrap();
        let dt = case.solver.dt;
        for (i, expected) in [
            (0, m.natural_frequencies_hz.x),
            (2, m.natural_frequencies_hz.y),
        ] {
            let v: Vec<f64> = rec.samples.iter().map(|s| s.state[i]).collect();
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let v: Vec<f64> = v.iter().map(|a| a - mean).collect();
            let peak = spectral_peak(&v, dt, 20.0, 600.0);
            assert!(
                (peak - expected).abs() <= 0.01 * expected,
                "{sharing}: free-decay peak {peak} Hz vs modes {expected} Hz (component {i})"
            );
        }
    }
}

/// The steady window 6–12 s of a 12 s paper-case run (no exponent: not needed here).
fn frequencies_of(mass: &str, damping: &str) -> (rotorbear::analysis::FrequencyReport, f64) {
    let mut case = paper();
    for (k, v) in [
        ("rotor.mass", mass),
        ("rotor.damping", damping),
        ("simulation.duration", "12"),
        ("analysis.lyapunov", "false"),
        ("analysis.zero_one", "false"),
    ] {
        case.set(k, v).unwrap();
    }
    let mut window = Recorder::new(rotorbear::analysis::window_start(&case), 1);
    simulate::run(&case, &mut window).unwrap();
    let report = rotorbear::analysis::analyze_without_envelope(&case, &window.samples).unwrap();
    (report.frequencies.unwrap(), report.peak_to_peak.x)
}

/// The paper case's fundamental frequencies. Undamped at 1.48 kg: the basis is 1X, BPF and the
/// free vibrations of x and y (torus dimension ≥ 3), each below its linearised frequency
/// (`modes`: f_x = 134.1 Hz, f_y = 109.8 Hz; measured 127.68 and 96.87 Hz), the x line's
/// amplitude half the peak-to-peak of x (the bounce of the rotor at its static sag). Damped at
/// 1.46 kg (c = 100 N·s/m): torus dimension 2, and every line lies at its combination of the
/// exactly known 1X and BPF within its reported tolerance.
#[test]
fn paper_case_fundamental_frequencies() {
    let (undamped, x_pp) = frequencies_of("1.48", "0");
    assert_eq!(undamped.basis_labels[..2], ["1X", "BPF"]);
    assert!(undamped.torus_dimension >= 3, "{undamped:?}");
    let mut case = paper();
    case.set("rotor.mass", "1.48").unwrap();
    let linear = rotorbear::modes::linear_modes(&case, 16)
        .unwrap()
        .natural_frequencies_hz;
    let free = &undamped.basis_hz[2..];
    for f in [linear.x, linear.y] {
        let nearest = free
            .iter()
            .copied()
            .min_by(|a, b| (a - f).abs().total_cmp(&(b - f).abs()))
            .unwrap();
        assert!(nearest < f && nearest > 0.85 * f, "{f} Hz: {free:?}");
    }
    let strongest = &undamped.lines[0];
    assert_eq!(strongest.coordinate, "x");
    assert!(
        (strongest.amplitude_m / (0.5 * x_pp) - 1.0).abs() < 0.05,
        "{strongest:?}, x p-p {x_pp:e}"
    );
    let (damped, _) = frequencies_of("1.46", "100");
    assert_eq!(damped.torus_dimension, 2, "{damped:?}");
    assert_eq!(damped.diffusion, None);
    for l in &damped.lines {
        let exact: f64 = (l.combination.iter().zip(&damped.basis_hz))
            .map(|(&k, &b)| k as f64 * b)
            .sum();
        assert!((l.frequency_hz - exact).abs() <= l.tolerance_hz, "{l:?}");
    }
}
