//! Small problems with known answers, shared by the tests and the benchmarks.
//!
//! Each returns the problem together with its exact or published solution, after diffsol's
//! `test_models`: a linear oscillator with a closed-form solution, a forced damped oscillator
//! with its analytic steady state, the Lorenz system and the Hénon and logistic maps with their
//! published largest Lyapunov exponents.

use crate::solver::OdeSystem;
use std::convert::Infallible;

/// Damped, harmonically forced linear oscillator
/// `ẍ + 2ζω_n ẋ + ω_n² x = (F/m) cos(Ω t)`, state `[x, ẋ]`.
#[derive(Debug, Clone, Copy)]
pub struct LinearOscillator {
    /// Natural angular frequency ω_n (rad/s).
    pub natural_frequency: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
    /// Forcing amplitude per unit mass F/m (m/s²).
    pub forcing: f64,
    /// Forcing angular frequency Ω (rad/s).
    pub forcing_frequency: f64,
}

impl LinearOscillator {
    /// The undamped, unforced oscillator.
    pub fn free(natural_frequency: f64) -> Self {
        LinearOscillator {
            natural_frequency,
            damping_ratio: 0.0,
            forcing: 0.0,
            forcing_frequency: 0.0,
        }
    }

    /// Exact solution of the undamped, unforced case from `[x0, v0]` at t = 0.
    pub fn free_solution(&self, x0: f64, v0: f64, t: f64) -> [f64; 2] {
        let w = self.natural_frequency;
        let (s, c) = (w * t).sin_cos();
        [x0 * c + v0 / w * s, -x0 * w * s + v0 * c]
    }

    /// Analytic steady state `x(t) = X cos(Ωt − φ)`: returns (X, φ).
    pub fn steady_amplitude_phase(&self) -> (f64, f64) {
        let (wn, z, w) = (
            self.natural_frequency,
            self.damping_ratio,
            self.forcing_frequency,
        );
        let re = wn * wn - w * w;
        let im = 2.0 * z * wn * w;
        (self.forcing / (re * re + im * im).sqrt(), im.atan2(re))
    }

    /// Analytic steady-state `[x, ẋ]` at time t.
    pub fn steady_state(&self, t: f64) -> [f64; 2] {
        let (amp, phase) = self.steady_amplitude_phase();
        let arg = self.forcing_frequency * t - phase;
        [amp * arg.cos(), -amp * self.forcing_frequency * arg.sin()]
    }
}

impl OdeSystem<2> for LinearOscillator {
    type Fault = Infallible;
    fn rhs(&mut self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) -> Result<(), Infallible> {
        let wn = self.natural_frequency;
        dydt[0] = y[1];
        dydt[1] = -2.0 * self.damping_ratio * wn * y[1] - wn * wn * y[0]
            + self.forcing * (self.forcing_frequency * t).cos();
        Ok(())
    }
}

/// The Lorenz system with the classical parameters σ = 10, ρ = 28, β = 8/3.
#[derive(Debug, Clone, Copy)]
pub struct Lorenz {
    /// σ.
    pub sigma: f64,
    /// ρ.
    pub rho: f64,
    /// β.
    pub beta: f64,
}

impl Lorenz {
    /// σ = 10, ρ = 28, β = 8/3.
    pub fn classical() -> Self {
        Lorenz {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }

    /// Published largest Lyapunov exponent of the classical Lorenz attractor, 0.9056 (1/s)
    /// (Sprott, *Chaos and Time-Series Analysis*, 2003, Table A.1).
    pub const LARGEST_LYAPUNOV: f64 = 0.9056;
}

impl OdeSystem<3> for Lorenz {
    type Fault = Infallible;
    fn rhs(&mut self, _t: f64, y: &[f64; 3], d: &mut [f64; 3]) -> Result<(), Infallible> {
        d[0] = self.sigma * (y[1] - y[0]);
        d[1] = y[0] * (self.rho - y[2]) - y[1];
        d[2] = y[0] * y[1] - self.beta * y[2];
        Ok(())
    }
}

/// The Hénon map `(x, y) ↦ (1 − a x² + y, b x)`.
#[derive(Debug, Clone, Copy)]
pub struct Henon {
    /// a.
    pub a: f64,
    /// b.
    pub b: f64,
}

impl Henon {
    /// a = 1.4, b = 0.3.
    pub fn classical() -> Self {
        Henon { a: 1.4, b: 0.3 }
    }
    /// Published largest Lyapunov exponent at a = 1.4, b = 0.3: 0.41922 per iteration (Sprott 2003).
    pub const LARGEST_LYAPUNOV: f64 = 0.41922;
    /// One iteration.
    pub fn map(&self, p: [f64; 2]) -> [f64; 2] {
        [1.0 - self.a * p[0] * p[0] + p[1], self.b * p[0]]
    }
}

/// The logistic map `x ↦ r x (1 − x)`.
#[derive(Debug, Clone, Copy)]
pub struct Logistic {
    /// r.
    pub r: f64,
}

impl Logistic {
    /// One iteration.
    pub fn map(&self, x: f64) -> f64 {
        self.r * x * (1.0 - x)
    }
    /// Largest Lyapunov exponent at r = 4 is exactly ln 2 (conjugacy to the tent map).
    pub const LARGEST_LYAPUNOV_AT_4: f64 = std::f64::consts::LN_2;
}

/// Two sinusoidal tones per axis, with an incommensurate frequency ratio √2 by default: a
/// quasi-periodic (2-torus) signal with an exact spectrum of two lines.
#[derive(Debug, Clone, Copy)]
pub struct TwoTone {
    /// First frequency f₁ (Hz).
    pub f1: f64,
    /// Second frequency f₂ (Hz).
    pub f2: f64,
    /// Amplitudes of x at f₁ and f₂ (m).
    pub x_amplitudes: [f64; 2],
    /// Amplitudes of y at f₁ and f₂ (m).
    pub y_amplitudes: [f64; 2],
}

impl TwoTone {
    /// f₁ = 10 Hz, f₂ = 10√2 Hz.
    pub fn sqrt2() -> Self {
        TwoTone {
            f1: 10.0,
            f2: 10.0 * std::f64::consts::SQRT_2,
            x_amplitudes: [1.0, 0.6],
            y_amplitudes: [0.8, 0.3],
        }
    }

    /// `([x, ẋ, y, ẏ], [ẍ, ÿ])` at time t (s): x = Σ a cos(2πf t + φ), y = Σ b sin(2πf t).
    pub fn at(&self, t: f64) -> ([f64; 4], [f64; 2]) {
        let mut s = [0.0; 4];
        let mut a = [0.0; 2];
        for (i, (f, phase)) in [(self.f1, 0.0), (self.f2, 0.4)].into_iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * f;
            let (sx, cx) = (w * t + phase).sin_cos();
            let (sy, cy) = (w * t).sin_cos();
            let (ax, ay) = (self.x_amplitudes[i], self.y_amplitudes[i]);
            s[0] += ax * cx;
            s[1] -= ax * w * sx;
            s[2] += ay * sy;
            s[3] += ay * w * cy;
            a[0] -= ax * w * w * cx;
            a[1] -= ay * w * w * sy;
        }
        (s, a)
    }
}
