//! Whole-model checks against answers that do not come from the simulator: an independent
//! static-equilibrium solve, energy conservation of the conservative system, and the
//! ball-pass line found by a plain DFT.

use rotorbear::case::Case;
use rotorbear::simulate::{self, Observer, Recorder, Sample};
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
    let mut case = paper();
    for (k, v) in [
        ("contact.law", "hertz"),
        ("speed.rpm", "0"),
        ("simulation.duration", "1"),
        ("simulation.initial_state", "[1e-9, 0.0, 3e-6, 0.0]"),
    ] {
        case.set(k, v).unwrap();
    }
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

#[test]
fn groove_geometry_runs_and_is_stiffer_than_sphere_on_flat() {
    // A conforming groove spreads the load: less deflection than the paper's sphere-on-flat.
    let mut flat = paper();
    flat.set("rotor.damping", "100").unwrap();
    flat.set("simulation.duration", "0.5").unwrap();
    let mut groove = flat.clone();
    groove.set("contact.geometry", "groove").unwrap();
    let a = simulate::run(&flat, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    let b = simulate::run(&groove, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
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
    let mut rk4 = paper();
    rk4.set("rotor.damping", "100").unwrap();
    rk4.set("simulation.duration", "0.5").unwrap();
    let mut dp = rk4.clone();
    dp.set("solver.method", "dopri5").unwrap();
    dp.set("solver.tolerance", "1e-9").unwrap();
    let a = simulate::run(&rk4, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    let b = simulate::run(&dp, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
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
    let mut base = paper();
    base.set("rotor.damping", "100").unwrap();
    base.set("simulation.duration", "0.5").unwrap();
    let mut loose = base.clone();
    loose.set("bearing.clearance", "5e-6").unwrap();
    let a = simulate::run(&base, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    let b = simulate::run(&loose, &mut Recorder::new(f64::INFINITY, 1)).unwrap();
    // With a clearance c the rotor must travel c further before the balls carry the load, and
    // fewer balls share it, so it sits lower by more than c.
    assert!(
        b.steady.x_mean - a.steady.x_mean > 5e-6,
        "{} vs {}",
        b.steady.x_mean,
        a.steady.x_mean
    );
}
