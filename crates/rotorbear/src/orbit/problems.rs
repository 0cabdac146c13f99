//! Forced systems with known periodic orbits and multipliers, for the orbit tools' tests and
//! benchmarks (in the style of `crate::test_problems`: each problem comes with its exact or
//! published answer, computed here without the shooting code).

use super::linalg::Complex;
use crate::solver::{rhs_jacobian_fn, second_order_jacobian, OdeSystem, Variational};
use std::convert::Infallible;
use std::f64::consts::{PI, TAU};

/// The forced Duffing oscillator `ẍ + c ẋ + α x + β x³ = F cos Ω t`, state `[x, ẋ]`.
///
/// With β = 0 it is the damped linear oscillator, whose monodromy over the period T = 2π/Ω is
/// `exp(A T)` with eigenvalues exp((−ζω ± iω_d)T) ([`ForcedDuffing::linear_multipliers`]).
/// With α = 1 and small β its first-order harmonic balance `x ≈ A cos(Ωt − φ)` gives
/// `[(α − Ω² + ¾βA²)² + (cΩ)²] A² = F²` (Nayfeh & Mook, *Nonlinear Oscillations*, 1979,
/// §4.1.1; Kovacic & Brennan, *The Duffing Equation*, 2011, §4.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedDuffing {
    /// Damping c (per unit mass, 1/s).
    pub damping: f64,
    /// Linear stiffness α (per unit mass, 1/s²).
    pub linear: f64,
    /// Cubic stiffness β (per unit mass, 1/(m²·s²)).
    pub cubic: f64,
    /// Forcing amplitude F (per unit mass, m/s²).
    pub forcing: f64,
    /// Forcing angular frequency Ω (rad/s).
    pub omega: f64,
}

impl ForcedDuffing {
    /// The damped linear oscillator `ẍ + c ẋ + k x = F cos Ω t`.
    pub fn linear(damping: f64, stiffness: f64, forcing: f64, omega: f64) -> Self {
        ForcedDuffing {
            damping,
            linear: stiffness,
            cubic: 0.0,
            forcing,
            omega,
        }
    }

    /// The twin-well oscillator `ẍ + 0.3 ẋ − x + x³ = γ cos 1.2 t`: the parameter set of the
    /// period-doubling route in Jordan & Smith (*Nonlinear Ordinary Differential Equations*,
    /// 4th ed., 2007, ch. 13), as Wikipedia's "Duffing equation" shows it: period 1 in one well
    /// at γ = 0.20, period 2 at γ = 0.28, period 4 at γ = 0.29.
    pub fn twin_well(gamma: f64) -> Self {
        ForcedDuffing {
            damping: 0.3,
            linear: -1.0,
            cubic: 1.0,
            forcing: gamma,
            omega: 1.2,
        }
    }

    /// Forcing period 2π/Ω (s).
    pub fn period(&self) -> f64 {
        TAU / self.omega
    }

    /// The multipliers `exp((−c/2 ± i·√(α − c²/4)) T)` of the underdamped linear oscillator
    /// (β = 0, c² < 4α) over one forcing period: the eigenvalues of `exp(A T)`,
    /// `A = [[0, 1], [−α, −c]]`.
    pub fn linear_multipliers(&self) -> [Complex; 2] {
        let t = self.period();
        let decay = (-0.5 * self.damping * t).exp();
        let wd = (self.linear - 0.25 * self.damping * self.damping).sqrt();
        let (s, c) = (wd * t).sin_cos();
        [
            Complex::new(decay * c, decay * s),
            Complex::new(decay * c, -decay * s),
        ]
    }

    /// The forcing frequencies Ω > 0 at which the first-order harmonic balance has amplitude
    /// `amplitude` (A): the positive roots u = Ω² of `(κ − u)² + c²u = F²/A²`, κ = α + ¾βA²,
    /// in increasing order.
    pub fn harmonic_balance_frequencies(&self, amplitude: f64) -> Vec<f64> {
        let kappa = self.linear + 0.75 * self.cubic * amplitude * amplitude;
        let c2 = self.damping * self.damping;
        let b = 2.0 * kappa - c2;
        let disc = b * b - 4.0 * (kappa * kappa - (self.forcing / amplitude).powi(2));
        if disc < 0.0 {
            return Vec::new();
        }
        let root = disc.sqrt();
        [0.5 * (b - root), 0.5 * (b + root)]
            .into_iter()
            .filter(|u| *u > 0.0)
            .map(f64::sqrt)
            .collect()
    }

    /// The two folds (Ω, A) of the harmonic-balance frequency response of a hardening
    /// oscillator (β > 0): the local minimum (jump up) and maximum (jump down) of the upper
    /// root Ω₊(A), located by a scan and golden-section refinement.
    pub fn harmonic_balance_folds(&self) -> [(f64, f64); 2] {
        let upper = |a: f64| {
            let roots = self.harmonic_balance_frequencies(a);
            if roots.len() == 2 {
                roots[1]
            } else {
                f64::NAN
            }
        };
        // The largest amplitude: where the two roots merge, A ≈ F/(cΩ).
        let a_max = (self.forcing / self.damping) * 1.5;
        let n = 20_000;
        let grid: Vec<(f64, f64)> = (1..n)
            .map(|k| {
                let a = a_max * k as f64 / n as f64;
                (a, upper(a))
            })
            .filter(|(_, w)| w.is_finite())
            .collect();
        let mut folds = Vec::new();
        for win in grid.windows(3) {
            let (d1, d2) = (win[1].1 - win[0].1, win[2].1 - win[1].1);
            if d1 * d2 < 0.0 {
                let sign = if d1 < 0.0 { 1.0 } else { -1.0 };
                let a = golden_minimum(|a| sign * upper(a), win[0].0, win[2].0);
                folds.push((upper(a), a));
            }
        }
        assert_eq!(folds.len(), 2, "harmonic balance has no hysteresis here");
        [folds[0], folds[1]]
    }
}

/// The minimum of a unimodal `f` on `[a, b]` by golden-section search.
fn golden_minimum(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

impl OdeSystem<2> for ForcedDuffing {
    type Fault = Infallible;
    fn rhs(&mut self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) -> Result<(), Infallible> {
        let x = y[0];
        d[0] = y[1];
        d[1] = self.forcing * (self.omega * t).cos()
            - self.damping * y[1]
            - self.linear * x
            - self.cubic * x * x * x;
        Ok(())
    }
}

impl Variational<2> for ForcedDuffing {
    rhs_jacobian_fn!(self, t, y, d, j; 2, Infallible {
        let x = y[0];
        *j = second_order_jacobian(-self.linear - 3.0 * self.cubic * x * x, -self.damping);
        self.rhs(t, y, d)
    });
}

/// The Mathieu equation `ẍ + (a − 2q cos 2t) x = 0`, state `[x, ẋ]`, period π.
///
/// x = 0 is a periodic orbit for all (q, a); it is unstable inside the tongues of the (q, a)
/// plane, whose boundaries carry the periodic Mathieu functions. The first tongue (period 2π,
/// multiplier −1 over π) lies between b₁(q) and a₁(q) ([`Mathieu::first_tongue`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mathieu {
    /// a.
    pub a: f64,
    /// q.
    pub q: f64,
}

impl Mathieu {
    /// The period π of the coefficient.
    pub const PERIOD: f64 = PI;

    /// The series `(b₁, a₁) = 1 ∓ q − q²/8 ± q³/64 − q⁴/1536` of the first tongue's boundaries
    /// (Abramowitz & Stegun, *Handbook of Mathematical Functions*, 1964, 20.2.25; DLMF 28.6.1).
    /// The first omitted terms are ∓11q⁵/36864.
    pub fn first_tongue(q: f64) -> (f64, f64) {
        let (q2, q3, q4) = (q * q, q * q * q, q * q * q * q);
        let even = 1.0 - q2 / 8.0 - q4 / 1536.0;
        let odd = q - q3 / 64.0;
        (even - odd, even + odd)
    }

    /// The size `11q⁵/36864` of the first omitted term of [`Mathieu::first_tongue`].
    pub fn first_tongue_truncation(q: f64) -> f64 {
        11.0 * q.powi(5) / 36864.0
    }
}

impl OdeSystem<2> for Mathieu {
    type Fault = Infallible;
    fn rhs(&mut self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) -> Result<(), Infallible> {
        d[0] = y[1];
        d[1] = -(self.a - 2.0 * self.q * (2.0 * t).cos()) * y[0];
        Ok(())
    }
}

impl Variational<2> for Mathieu {
    rhs_jacobian_fn!(self, t, y, d, j; 2, Infallible {
        *j = second_order_jacobian(-(self.a - 2.0 * self.q * (2.0 * t).cos()), 0.0);
        self.rhs(t, y, d)
    });
}

/// A forced oscillator linear on each side of x = 0:
/// `ẍ + c ẋ + k_± x + s_± = F cos Ω t` (the + side for x ≥ 0), state `[x, ẋ]`.
///
/// * Bilinear (`s_± = 0`, `k₋ ≠ k₊`): the force is continuous at x = 0, so the saltation there
///   is the identity.
/// * Force jump (`k₋ = k₊`, `s_± = ±f₀`): the force jumps by 2f₀, and a deviation `w` crossing
///   with velocity v gets the saltation `w_v ← w_v − 2f₀ w_x/|v|` (Leine & Nijmeijer 2004, §7.2).
///
/// [`PiecewiseOscillator::closed_form_orbit`] gives the periodic orbit from the closed-form
/// solution on each side, independently of the variational equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseOscillator {
    /// Damping c (1/s).
    pub damping: f64,
    /// Stiffness per unit mass on the x < 0 and x ≥ 0 sides (1/s²).
    pub stiffness: [f64; 2],
    /// Constant force per unit mass on the x < 0 and x ≥ 0 sides (m/s²).
    pub offset: [f64; 2],
    /// Forcing amplitude F (m/s²).
    pub forcing: f64,
    /// Forcing angular frequency Ω (rad/s).
    pub omega: f64,
    /// The side at the last saltation call.
    last_side: Option<usize>,
}

/// A periodic orbit from a closed-form computation: its state at t = 0, the monodromy matrix
/// (central differences of the closed-form stroboscopic map) and its two multipliers (the roots
/// of the characteristic quadratic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedFormOrbit {
    /// The state at t = 0.
    pub state: [f64; 2],
    /// The monodromy matrix.
    pub monodromy: [[f64; 2]; 2],
    /// The multipliers, larger modulus first.
    pub multipliers: [Complex; 2],
}

impl PiecewiseOscillator {
    /// The bilinear oscillator with stiffness `k_neg` for x < 0 and `k_pos` for x ≥ 0.
    pub fn bilinear(damping: f64, k_neg: f64, k_pos: f64, forcing: f64, omega: f64) -> Self {
        PiecewiseOscillator {
            damping,
            stiffness: [k_neg, k_pos],
            offset: [0.0, 0.0],
            forcing,
            omega,
            last_side: None,
        }
    }

    /// The linear oscillator with a restoring force jump `f₀ sgn x`.
    pub fn force_jump(damping: f64, stiffness: f64, jump: f64, forcing: f64, omega: f64) -> Self {
        PiecewiseOscillator {
            damping,
            stiffness: [stiffness, stiffness],
            offset: [-jump, jump],
            forcing,
            omega,
            last_side: None,
        }
    }

    /// Forcing period 2π/Ω (s).
    pub fn period(&self) -> f64 {
        TAU / self.omega
    }

    fn side(x: f64) -> usize {
        usize::from(x >= 0.0)
    }

    /// The closed-form solution on side `side` from `(t0, x0, v0)`, as `t ↦ (x, v)`:
    /// the steady state `P cos Ωt + Q sin Ωt − s/k` plus the damped free motion.
    fn side_solution(&self, side: usize, t0: f64, x0: f64, v0: f64) -> impl Fn(f64) -> (f64, f64) {
        let (k, s, c, w, f) = (
            self.stiffness[side],
            self.offset[side],
            self.damping,
            self.omega,
            self.forcing,
        );
        let d = (k - w * w).powi(2) + (c * w).powi(2);
        let (p, q) = (f * (k - w * w) / d, f * c * w / d);
        let xp = move |t: f64| {
            let (sn, cs) = (w * t).sin_cos();
            (p * cs + q * sn - s / k, w * (q * cs - p * sn))
        };
        let wd = (k - 0.25 * c * c).sqrt();
        let (xp0, vp0) = xp(t0);
        let c1 = x0 - xp0;
        let c2 = (v0 - vp0 + 0.5 * c * c1) / wd;
        move |t: f64| {
            let tau = t - t0;
            let e = (-0.5 * c * tau).exp();
            let (sn, cs) = (wd * tau).sin_cos();
            let (x, v) = xp(t);
            let h = e * (c1 * cs + c2 * sn);
            let hd = e * ((-0.5 * c * c1 + wd * c2) * cs + (-0.5 * c * c2 - wd * c1) * sn);
            (x + h, v + hd)
        }
    }

    /// The state at `t1` from `(t0, state)` by the closed-form solution on each side, switching
    /// sides at the zeros of x (found by a scan of step T/4000 and bisection to round-off).
    pub fn closed_form_flow(&self, t0: f64, state: [f64; 2], t1: f64) -> [f64; 2] {
        let scan = self.period() / 4000.0;
        let (mut t, [mut x, mut v]) = (t0, state);
        let mut side = if x == 0.0 {
            usize::from(v > 0.0)
        } else {
            Self::side(x)
        };
        loop {
            let sign = if side == 1 { 1.0 } else { -1.0 };
            let sol = self.side_solution(side, t, x, v);
            let mut a = t;
            let crossing = loop {
                let b = (a + scan).min(t1);
                if sign * sol(b).0 < 0.0 {
                    break Some((a, b));
                }
                if b >= t1 {
                    break None;
                }
                a = b;
            };
            let Some((mut lo, mut hi)) = crossing else {
                let (xe, ve) = sol(t1);
                return [xe, ve];
            };
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if sign * sol(mid).0 < 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            t = hi;
            (x, v) = (0.0, sol(hi).1);
            side = 1 - side;
        }
    }

    /// The periodic orbit near `guess`: Newton on the closed-form stroboscopic map with its
    /// Jacobian by central differences (step 1e-6 of the state's size), and the multipliers as
    /// the roots of `μ² − tr M μ + det M`.
    pub fn closed_form_orbit(&self, guess: [f64; 2]) -> ClosedFormOrbit {
        let t = self.period();
        let map = |s: [f64; 2]| self.closed_form_flow(0.0, s, t);
        let jacobian = |s: [f64; 2]| {
            let h = 1e-6 * (s[0].abs() + s[1].abs()).max(1e-3);
            let mut m = [[0.0; 2]; 2];
            for j in 0..2 {
                let (mut up, mut down) = (s, s);
                up[j] += h;
                down[j] -= h;
                let (pu, pd) = (map(up), map(down));
                for i in 0..2 {
                    m[i][j] = (pu[i] - pd[i]) / (2.0 * h);
                }
            }
            m
        };
        let mut s = guess;
        for _ in 0..50 {
            let p = map(s);
            let r = [p[0] - s[0], p[1] - s[1]];
            let m = jacobian(s);
            let a = [[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]];
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            let dx = [
                -(a[1][1] * r[0] - a[0][1] * r[1]) / det,
                -(-a[1][0] * r[0] + a[0][0] * r[1]) / det,
            ];
            s = [s[0] + dx[0], s[1] + dx[1]];
            if dx[0].abs() + dx[1].abs() < 1e-14 * (s[0].abs() + s[1].abs()) {
                break;
            }
        }
        let m = jacobian(s);
        let (tr, det) = (m[0][0] + m[1][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]);
        let disc = 0.25 * tr * tr - det;
        let multipliers = if disc >= 0.0 {
            let r = disc.sqrt();
            let big = 0.5 * tr + r.copysign(tr);
            [Complex::new(big, 0.0), Complex::new(det / big, 0.0)]
        } else {
            let r = (-disc).sqrt();
            [Complex::new(0.5 * tr, r), Complex::new(0.5 * tr, -r)]
        };
        ClosedFormOrbit {
            state: s,
            monodromy: m,
            multipliers,
        }
    }
}

impl OdeSystem<2> for PiecewiseOscillator {
    type Fault = Infallible;
    fn rhs(&mut self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) -> Result<(), Infallible> {
        let side = Self::side(y[0]);
        d[0] = y[1];
        d[1] = self.forcing * (self.omega * t).cos()
            - self.damping * y[1]
            - self.stiffness[side] * y[0]
            - self.offset[side];
        Ok(())
    }
}

impl Variational<2> for PiecewiseOscillator {
    rhs_jacobian_fn!(self, t, y, d, j; 2, Infallible {
        *j = second_order_jacobian(-self.stiffness[Self::side(y[0])], -self.damping);
        self.rhs(t, y, d)
    });

    /// A side change over the last step moved the acceleration at x = 0 by
    /// `Δ = −(s_new − s_old)` (the stiffness term vanishes there): `w_v += Δ w_x / v`.
    fn saltation(
        &mut self,
        _t: f64,
        y: &[f64; 2],
        deviations: &mut [[f64; 2]],
    ) -> Result<(), Infallible> {
        let side = Self::side(y[0]);
        if let Some(last) = self.last_side {
            if last != side && y[1] != 0.0 {
                let jump = -(self.offset[side] - self.offset[last]);
                for w in deviations.iter_mut() {
                    w[1] += jump * w[0] / y[1];
                }
            }
        }
        self.last_side = Some(side);
        Ok(())
    }
}
