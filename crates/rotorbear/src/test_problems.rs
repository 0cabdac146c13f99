//! Small problems with known answers, shared by the tests and the benchmarks.
//!
//! Behind the cargo feature `test-problems` (and the crate's own `cfg(test)`): fixtures, not
//! part of the default public API.
//!
//! Each returns the problem together with its exact or published solution, after diffsol's
//! `test_models`: a linear oscillator with a closed-form solution, a forced damped oscillator
//! with its analytic steady state, the Lorenz system and the Hénon and logistic maps with their
//! published largest Lyapunov exponents.

use crate::case::Case;
use crate::solver::OdeSystem;
use std::convert::Infallible;

/// The built-in case `paper-6804` with `settings` applied in order, each a key and its TOML
/// value as [`Case::set`] takes them.
///
/// # Panics
/// If a key or value is refused: a fixture's settings are fixed in the test that uses them.
pub fn paper_6804_with(settings: &[(&str, &str)]) -> Case {
    let mut case = Case::builtin("paper-6804").unwrap();
    for (key, value) in settings {
        case.set(key, value).unwrap();
    }
    case
}

/// Implements [`Variational`](crate::solver::Variational) for a smooth problem of dimension
/// `$n` from its `jacobian(&self, state)` method and its [`OdeSystem::rhs`].
macro_rules! variational_from_jacobian {
    ($problem:ty, $n:literal) => {
        impl crate::solver::Variational<$n> for $problem {
            fn rhs_jacobian(
                &mut self,
                t: f64,
                y: &[f64; $n],
                d: &mut [f64; $n],
                j: &mut [[f64; $n]; $n],
            ) -> Result<(), Infallible> {
                *j = self.jacobian(y);
                self.rhs(t, y, d)
            }
        }
    };
}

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
    /// Jacobian of the map at p.
    pub fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 2] {
        [[-2.0 * self.a * p[0], 1.0], [self.b, 0.0]]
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

impl Lorenz {
    /// Jacobian ∂f_i/∂y_j of the right-hand side at state y.
    pub fn jacobian(&self, y: &[f64; 3]) -> [[f64; 3]; 3] {
        [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - y[2], -1.0, -y[0]],
            [y[1], y[0], -self.beta],
        ]
    }
}

variational_from_jacobian!(Lorenz, 3);

/// Chirikov's standard map on the torus,
/// `p' = p + K sin θ (mod 2π)`, `θ' = θ + p' (mod 2π)`, state `[θ, p]`.
///
/// For K = 0.5 the golden-mean rotational KAM torus (rotation number (√5 − 1)/2, destroyed only
/// at K ≈ 0.9716, Greene 1979) runs near p = 2π·0.618; for K = 5 almost all orbits are chaotic
/// and SALI falls below 1e-8 within a few hundred iterations (Skokos 2001, Fig. 2).
#[derive(Debug, Clone, Copy)]
pub struct StandardMap {
    /// K.
    pub k: f64,
}

impl StandardMap {
    /// One iteration.
    pub fn map(&self, s: [f64; 2]) -> [f64; 2] {
        let tau = std::f64::consts::TAU;
        let p = (s[1] + self.k * s[0].sin()).rem_euclid(tau);
        [(s[0] + p).rem_euclid(tau), p]
    }
    /// Jacobian ∂(θ', p')/∂(θ, p) at s.
    pub fn jacobian(&self, s: [f64; 2]) -> [[f64; 2]; 2] {
        let c = self.k * s[0].cos();
        [[1.0 + c, 1.0], [c, 1.0]]
    }
}

/// The Hénon–Heiles system `H = (p_x² + p_y²)/2 + (x² + y²)/2 + x²y − y³/3`, state
/// `[x, y, p_x, p_y]`.
///
/// At E = 1/8 Skokos, Bountis & Antonopoulos (*Physica D* 231 (2007) 30) and Skokos 2001
/// (*J. Phys. A* 34, 10029) use the chaotic orbit [`HenonHeiles::CHAOTIC_AT_EIGHTH`] and the
/// regular orbit [`HenonHeiles::REGULAR_AT_EIGHTH`].
#[derive(Debug, Clone, Copy, Default)]
pub struct HenonHeiles;

impl HenonHeiles {
    /// Chaotic orbit at E = 1/8: (x, y, p_x, p_y) = (0, −0.25, 0.42081, 0).
    pub const CHAOTIC_AT_EIGHTH: [f64; 4] = [0.0, -0.25, 0.42081, 0.0];
    /// Regular orbit at E = 1/8: (x, y, p_x, p_y) = (0, 0.55, 0.2417, 0).
    pub const REGULAR_AT_EIGHTH: [f64; 4] = [0.0, 0.55, 0.2417, 0.0];
    /// The energy H at a state.
    pub fn energy(s: &[f64; 4]) -> f64 {
        let [x, y, px, py] = *s;
        0.5 * (px * px + py * py) + 0.5 * (x * x + y * y) + x * x * y - y * y * y / 3.0
    }
}

impl OdeSystem<4> for HenonHeiles {
    type Fault = Infallible;
    fn rhs(&mut self, _t: f64, s: &[f64; 4], d: &mut [f64; 4]) -> Result<(), Infallible> {
        let [x, y, px, py] = *s;
        d[0] = px;
        d[1] = py;
        d[2] = -x - 2.0 * x * y;
        d[3] = -y - x * x + y * y;
        Ok(())
    }
}

impl HenonHeiles {
    /// Jacobian ∂f_i/∂s_j of the right-hand side at state s.
    pub fn jacobian(&self, s: &[f64; 4]) -> [[f64; 4]; 4] {
        let [x, y, _, _] = *s;
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-1.0 - 2.0 * y, -2.0 * x, 0.0, 0.0],
            [-2.0 * x, -1.0 + 2.0 * y, 0.0, 0.0],
        ]
    }
}

variational_from_jacobian!(HenonHeiles, 4);

/// Two forced Duffing oscillators (uncoupled),
/// `ẍ + c ẋ + a x + b x³ = F cos(Ω t)` per axis, state `[x, ẋ, y, ẏ]`.
///
/// * Ueda's attractor: one axis with c = 0.05, a = 0, b = 1, F = 7.5, Ω = 1 is chaotic with
///   largest exponent ≈ 0.10 per unit time (Ueda 1979; Parlitz & Lauterborn 1985 report
///   0.1033, Sprott 2003 lists ≈ 0.10); at F = 1.0 the response is period-1 (Ueda 1980's
///   bifurcation chart).
/// * With c = 0 and F = 0 each axis is an integrable anharmonic oscillator whose frequency
///   depends on its amplitude: two axes make a two-frequency torus with shear, regular however
///   long it runs.
#[derive(Debug, Clone, Copy)]
pub struct Duffing {
    /// Damping c (per axis).
    pub damping: [f64; 2],
    /// Linear stiffness a (per axis).
    pub linear: [f64; 2],
    /// Cubic stiffness b (per axis).
    pub cubic: [f64; 2],
    /// Forcing amplitude F (per axis).
    pub forcing: [f64; 2],
    /// Forcing frequency Ω (rad per unit time).
    pub omega: f64,
}

impl Duffing {
    /// Ueda's oscillator `ẍ + 0.05 ẋ + x³ = F cos t` on the x axis (y at rest).
    pub fn ueda(forcing: f64) -> Self {
        Duffing {
            damping: [0.05, 0.05],
            linear: [0.0, 1.0],
            cubic: [1.0, 0.0],
            forcing: [forcing, 0.0],
            omega: 1.0,
        }
    }
    /// Published largest exponent of Ueda's attractor (F = 7.5), per unit time.
    pub const UEDA_LARGEST_LYAPUNOV: f64 = 0.10;

    /// Two free undamped anharmonic oscillators `ẍ + x + x³ = 0`, `ÿ + 2y + y³ = 0` (the
    /// forcing clock `omega` only sets the stroboscopic section).
    pub fn sheared_torus(omega: f64) -> Self {
        Duffing {
            damping: [0.0, 0.0],
            linear: [1.0, 2.0],
            cubic: [1.0, 1.0],
            forcing: [0.0, 0.0],
            omega,
        }
    }
}

impl OdeSystem<4> for Duffing {
    type Fault = Infallible;
    fn rhs(&mut self, t: f64, s: &[f64; 4], d: &mut [f64; 4]) -> Result<(), Infallible> {
        let c = (self.omega * t).cos();
        for k in 0..2 {
            let (x, v) = (s[2 * k], s[2 * k + 1]);
            d[2 * k] = v;
            d[2 * k + 1] = self.forcing[k] * c
                - self.damping[k] * v
                - self.linear[k] * x
                - self.cubic[k] * x * x * x;
        }
        Ok(())
    }
}

impl Duffing {
    /// Jacobian ∂f_i/∂s_j of the right-hand side at state s (independent of the time).
    pub fn jacobian(&self, s: &[f64; 4]) -> [[f64; 4]; 4] {
        let mut j = [[0.0; 4]; 4];
        for k in 0..2 {
            let x = s[2 * k];
            j[2 * k][2 * k + 1] = 1.0;
            j[2 * k + 1][2 * k] = -self.linear[k] - 3.0 * self.cubic[k] * x * x;
            j[2 * k + 1][2 * k + 1] = -self.damping[k];
        }
        j
    }
}

variational_from_jacobian!(Duffing, 4);
