//! Linearised modes: the static equilibrium under gravity, the bearing stiffness matrix at it,
//! and the rotor's natural frequencies.
//!
//! For a cage angle φ the bearing force is `F(x, y) = Σ_j F(δ_j) (cos θ_j, sin θ_j)` with
//! `θ_j = φ + 2πj/n` and `δ_j = x cos θ_j + y sin θ_j − clearance` (Eqs. 11, 15–18). The static
//! equilibrium solves `F(x, y) = (M g, 0)`; the stiffness is its Jacobian,
//!
//! ```text
//! K = Σ_{δ_j > 0} k_j [cos²θ_j, cos θ_j sin θ_j; cos θ_j sin θ_j, sin²θ_j],  k_j = dF/dδ at δ_j,
//! ```
//!
//! symmetric because the ball forces derive from a potential. As the cage turns, the loaded
//! balls move and `K` varies with the ball-pass period `2π/(n ω_c)`: the equilibrium and `K` are
//! computed at `positions` cage angles evenly spread over one ball spacing `2π/n`, their means
//! reported with their ranges. The natural frequencies are `√λ/2π` for the eigenvalues λ of
//! `K/M` of the mean stiffness (undamped; damping as light as the paper's variants shifts them by
//! under 0.5 %); the x frequency belongs to the eigenvector nearer the x axis.
//!
//! In this model (rigid rotor, massless balls, no gyroscopic or centrifugal terms) neither the
//! equilibrium nor `K` depends on speed, so a Campbell diagram has horizontal mode lines, and the
//! critical speeds are where the excitation lines (1X, BPF, 2BPF) cross them
//! ([`crossings`]). Across rotor mass the gravity load and with it `K` grow, so the natural
//! frequencies fall past the fixed ball-pass line at the resonance masses.
//!
//! `k_j` is a central difference of the contact law (relative step 1e-6); where the
//! Komvopoulos–Ye law changes regime within that step the difference is taken on the side of
//! δ_j's own regime, so `K` is the tangent of the branch the ball is on.
//!
//! ```
//! use rotorbear::{case::Case, modes};
//! let mut case = Case::builtin("paper-6804").unwrap();
//! case.set("rotor.mass", "1.42").unwrap();
//! let m = modes::linear_modes(&case, 16).unwrap();
//! assert!(m.natural_frequencies_hz.x > m.natural_frequencies_hz.y);
//! assert!(m.stiffness_n_per_m.xx > 1e5);
//! ```

use crate::bearing::Kinematics;
use crate::case::Case;
use crate::contact::BallContact;
use crate::model::RotorBearing;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A value in x and in y.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Pair {
    /// x component (along gravity).
    pub x: f64,
    /// y component.
    pub y: f64,
}

/// A 2×2 stiffness matrix (N/m): `[xx, xy; yx, yy]`, force per displacement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Stiffness {
    /// ∂F_x/∂x (N/m).
    pub xx: f64,
    /// ∂F_x/∂y (N/m).
    pub xy: f64,
    /// ∂F_y/∂x (N/m).
    pub yx: f64,
    /// ∂F_y/∂y (N/m).
    pub yy: f64,
}

impl Stiffness {
    fn entries(&self) -> [f64; 4] {
        [self.xx, self.xy, self.yx, self.yy]
    }

    fn from_entries(e: [f64; 4]) -> Self {
        Stiffness {
            xx: e[0],
            xy: e[1],
            yx: e[2],
            yy: e[3],
        }
    }

    /// Natural frequencies (Hz) of a rotor of `mass` (kg) on this stiffness: `√λ/2π` for the
    /// eigenvalues λ of the symmetric part of `K/M`; x is the mode nearer the x axis. NaN for a
    /// negative eigenvalue (no oscillation).
    pub fn natural_frequencies(&self, mass: f64) -> Pair {
        let (a, d) = (self.xx, self.yy);
        let b = 0.5 * (self.xy + self.yx);
        let mean = 0.5 * (a + d);
        let r = (0.25 * (a - d) * (a - d) + b * b).sqrt();
        let (l_hi, l_lo) = (mean + r, mean - r);
        let f = |l: f64| {
            if l >= 0.0 {
                (l / mass).sqrt() / (2.0 * PI)
            } else {
                f64::NAN
            }
        };
        // The larger eigenvalue's eigenvector lies within 45° of x exactly when k_xx ≥ k_yy
        // (tan 2θ = 2 k_xy/(k_xx − k_yy)); testing its components instead fails to round-off
        // when k_xy is ~1e-16 of the diagonal.
        let hi_is_x = a >= d;
        if hi_is_x {
            Pair {
                x: f(l_hi),
                y: f(l_lo),
            }
        } else {
            Pair {
                x: f(l_lo),
                y: f(l_hi),
            }
        }
    }
}

/// The static state at one cage angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Position {
    /// Cage angle φ of ball 1 (rad), in `[0, 2π/n)`.
    pub cage_angle: f64,
    /// Static displacement of the rotor centre (m).
    pub displacement_m: Pair,
    /// Bearing stiffness at it (N/m).
    pub stiffness_n_per_m: Stiffness,
    /// Natural frequencies on this stiffness (Hz).
    pub natural_frequencies_hz: Pair,
    /// Balls in contact.
    pub loaded_balls: u32,
    /// Balls past the elastic range.
    pub elastoplastic_balls: u32,
    /// Largest Q of the loaded balls.
    pub max_q: f64,
}

/// Linearised modes of one case (its mass, gravity, bearing and contact law; speed only sets
/// the excitation lines).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Modes {
    /// Mean static displacement over the cage positions (m).
    pub static_displacement_m: Pair,
    /// Mean stiffness over the cage positions (N/m).
    pub stiffness_n_per_m: Stiffness,
    /// Natural frequencies of the mean stiffness (Hz).
    pub natural_frequencies_hz: Pair,
    /// Entry-wise smallest stiffness over the positions (N/m).
    pub stiffness_min_n_per_m: Stiffness,
    /// Entry-wise largest stiffness over the positions (N/m).
    pub stiffness_max_n_per_m: Stiffness,
    /// Smallest natural frequencies over the positions (Hz).
    pub natural_frequencies_min_hz: Pair,
    /// Largest natural frequencies over the positions (Hz).
    pub natural_frequencies_max_hz: Pair,
    /// Rotor mass M (kg).
    pub mass_kg: f64,
    /// Shaft speed (rpm).
    pub rpm: f64,
    /// Shaft frequency 1X (Hz).
    pub shaft_frequency_hz: f64,
    /// Ball-pass frequency BPF (Hz).
    pub ball_pass_frequency_hz: f64,
    /// BPF per shaft frequency (dimensionless): `n (1 − γ)/2`.
    pub ball_pass_ratio: f64,
    /// Most balls in elastoplastic contact at any position (static load only).
    pub elastoplastic_balls: u32,
    /// Each cage position.
    pub positions: Vec<Position>,
}

fn tangent(contact: &BallContact, delta: f64) -> std::result::Result<(f64, f64, u8, f64), Error> {
    let map = |f| Error::ContactLaw {
        interference: delta,
        fault: f,
    };
    let e0 = contact.evaluate(delta).map_err(map)?;
    let h = 1e-6 * delta;
    let lo = contact.evaluate(delta - h).map_err(map)?;
    let hi = contact.evaluate(delta + h).map_err(map)?;
    let (r0, rl, rh) = (e0.regime(), lo.regime(), hi.regime());
    let k = if rl == r0 && rh == r0 {
        (hi.force - lo.force) / (2.0 * h)
    } else if rh == r0 {
        (hi.force - e0.force) / h
    } else {
        (e0.force - lo.force) / h
    };
    Ok((e0.force, k, r0 as u8, e0.q()))
}

struct Eval {
    force: Pair,
    k: Stiffness,
    loaded: u32,
    elastoplastic: u32,
    max_q: f64,
}

fn evaluate(model: &RotorBearing, angles: &[(f64, f64)], x: f64, y: f64) -> Result<Eval> {
    let mut e = Eval {
        force: Pair::default(),
        k: Stiffness::default(),
        loaded: 0,
        elastoplastic: 0,
        max_q: 0.0,
    };
    for &(c, s) in angles {
        let delta = x * c + y * s - model.clearance;
        if delta > 0.0 {
            let (f, k, regime, q) = tangent(&model.contact, delta)?;
            e.force.x += f * c;
            e.force.y += f * s;
            e.k.xx += k * c * c;
            e.k.xy += k * c * s;
            e.k.yy += k * s * s;
            e.loaded += 1;
            if regime >= crate::contact::Regime::ElastoplasticSmall as u8 {
                e.elastoplastic += 1;
            }
            e.max_q = e.max_q.max(q);
        }
    }
    e.k.yx = e.k.xy;
    Ok(e)
}

/// Static equilibrium `F(x, y) = (load, 0)` at the ball angles `angles` (cos, sin): bisection in
/// x with y = 0, then Newton in (x, y) with a backtracking line search.
fn equilibrium(model: &RotorBearing, angles: &[(f64, f64)], load: f64) -> Result<(f64, f64)> {
    let limit = model.contact.max_interference();
    let c0 = model.clearance;
    let fx = |x: f64| evaluate(model, angles, x, 0.0).map(|e| e.force.x);
    let (mut lo, mut hi) = (c0, c0 + 1e-9);
    while fx(hi)? < load {
        lo = hi;
        hi = c0 + 2.0 * (hi - c0);
        if hi - c0 > limit {
            return Err(Error::invalid(
                "rotor.mass",
                model.mass,
                format!(
                    "the static load {load:.4e} N exceeds what the contact law covers (interference up to {limit:.4e} m)"
                ),
            ));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if fx(mid)? < load {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-9 * (hi - c0) {
            break;
        }
    }
    let (mut x, mut y) = (0.5 * (lo + hi), 0.0);
    let norm = |e: &Eval| (e.force.x - load).hypot(e.force.y);
    let mut cur = evaluate(model, angles, x, y)?;
    for _ in 0..60 {
        let r = norm(&cur);
        if r <= 1e-13 * load {
            break;
        }
        let k = &cur.k;
        let det = k.xx * k.yy - k.xy * k.yx;
        if det.abs() < f64::MIN_POSITIVE || !det.is_finite() {
            break;
        }
        let (rx, ry) = (cur.force.x - load, cur.force.y);
        let dx = -(k.yy * rx - k.xy * ry) / det;
        let dy = -(-k.yx * rx + k.xx * ry) / det;
        let mut t = 1.0;
        let mut moved = false;
        for _ in 0..40 {
            let (nx, ny) = (x + t * dx, y + t * dy);
            let next = evaluate(model, angles, nx, ny)?;
            if norm(&next) < r {
                x = nx;
                y = ny;
                cur = next;
                moved = true;
                break;
            }
            t *= 0.5;
        }
        // Stuck on a force jump of the law: the equilibrium lies on it, to round-off.
        if !moved || (t * dx).hypot(t * dy) <= 1e-15 * (x - c0).abs().max(1e-30) {
            break;
        }
    }
    Ok((x, y))
}

/// Linearised modes of `case` at `positions` cage angles over one ball spacing (≥ 1).
pub fn linear_modes(case: &Case, positions: usize) -> Result<Modes> {
    let model = RotorBearing::from_case(case)?;
    if positions == 0 {
        return Err(Error::invalid(
            "positions",
            positions,
            "needs at least one cage position",
        ));
    }
    let load = model.mass * model.gravity;
    if load.is_nan() || load <= 0.0 {
        return Err(Error::invalid(
            "rotor.gravity",
            model.gravity,
            "modes linearise about the static equilibrium under gravity along +x, so they need rotor.gravity > 0 (an unloaded Hertz contact has no stiffness)",
        ));
    }
    let n = case.bearing.ball_count as usize;
    let mut out = Vec::with_capacity(positions);
    let mut angles = vec![(0.0, 0.0); n];
    for p in 0..positions {
        let phi = 2.0 * PI / n as f64 * p as f64 / positions as f64;
        for (j, a) in angles.iter_mut().enumerate() {
            let (s, c) = (phi + 2.0 * PI * j as f64 / n as f64).sin_cos();
            *a = (c, s);
        }
        let (x, y) = equilibrium(&model, &angles, load)?;
        let e = evaluate(&model, &angles, x, y)?;
        out.push(Position {
            cage_angle: phi,
            displacement_m: Pair { x, y },
            stiffness_n_per_m: e.k,
            natural_frequencies_hz: e.k.natural_frequencies(model.mass),
            loaded_balls: e.loaded,
            elastoplastic_balls: e.elastoplastic,
            max_q: e.max_q,
        });
    }
    let np = positions as f64;
    let mean = |f: &dyn Fn(&Position) -> f64| out.iter().map(f).sum::<f64>() / np;
    let fold = |f: &dyn Fn(&Position) -> f64, pick: fn(f64, f64) -> f64| {
        out.iter().map(f).fold(f(&out[0]), pick)
    };
    let k_of = |i: usize| move |p: &Position| p.stiffness_n_per_m.entries()[i];
    let stiffness = Stiffness::from_entries(std::array::from_fn(|i| mean(&k_of(i))));
    let stiffness_min = Stiffness::from_entries(std::array::from_fn(|i| fold(&k_of(i), f64::min)));
    let stiffness_max = Stiffness::from_entries(std::array::from_fn(|i| fold(&k_of(i), f64::max)));
    let fx = |p: &Position| p.natural_frequencies_hz.x;
    let fy = |p: &Position| p.natural_frequencies_hz.y;
    let kin = Kinematics::new(&case.bearing, case.speed.rpm);
    Ok(Modes {
        static_displacement_m: Pair {
            x: mean(&|p| p.displacement_m.x),
            y: mean(&|p| p.displacement_m.y),
        },
        stiffness_n_per_m: stiffness,
        natural_frequencies_hz: stiffness.natural_frequencies(model.mass),
        stiffness_min_n_per_m: stiffness_min,
        stiffness_max_n_per_m: stiffness_max,
        natural_frequencies_min_hz: Pair {
            x: fold(&fx, f64::min),
            y: fold(&fy, f64::min),
        },
        natural_frequencies_max_hz: Pair {
            x: fold(&fx, f64::max),
            y: fold(&fy, f64::max),
        },
        mass_kg: model.mass,
        rpm: case.speed.rpm,
        shaft_frequency_hz: kin.shaft_frequency(),
        ball_pass_frequency_hz: kin.ball_pass_frequency(),
        ball_pass_ratio: n as f64 * 0.5 * (1.0 - kin.gamma),
        elastoplastic_balls: out.iter().map(|p| p.elastoplastic_balls).max().unwrap_or(0),
        positions: out,
    })
}

/// Parameter values where two sampled curves `a(p)` and `b(p)` cross, by linear interpolation
/// between neighbouring samples whose differences have opposite signs (a touch counts once).
/// `p` must be increasing; NaN samples break the curve.
pub fn crossings(p: &[f64], a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    let d: Vec<f64> = a.iter().zip(b).map(|(a, b)| a - b).collect();
    for i in 0..d.len().min(p.len()) {
        if d[i] == 0.0 {
            if out.last() != Some(&p[i]) {
                out.push(p[i]);
            }
            continue;
        }
        if i + 1 < d.len().min(p.len()) && d[i] * d[i + 1] < 0.0 {
            let t = d[i] / (d[i] - d[i + 1]);
            out.push(p[i] + t * (p[i + 1] - p[i]));
        }
    }
    out
}

/// A predicted resonance: where a mode's natural frequency meets an excitation line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// `x` or `y`.
    pub mode: String,
    /// `1X`, `BPF` or `2BPF`.
    pub line: String,
    /// Value of the scanned key there (its unit: rpm, kg, …).
    pub parameter: f64,
    /// Frequency of the crossing (Hz).
    pub frequency_hz: f64,
}

/// The excitation lines of a scan over `key`: 1X, BPF and 2BPF over speed, BPF otherwise
/// (at a fixed speed only the ball-pass excitation of the varying compliance matters).
pub fn excitation_lines(key: &str) -> &'static [&'static str] {
    if key == "speed.rpm" {
        &["1X", "BPF", "2BPF"]
    } else {
        &["BPF"]
    }
}

/// Frequency (Hz) of excitation line `line` for one point.
pub fn line_frequency(m: &Modes, line: &str) -> f64 {
    match line {
        "1X" => m.shaft_frequency_hz,
        "BPF" => m.ball_pass_frequency_hz,
        "2BPF" => 2.0 * m.ball_pass_frequency_hz,
        _ => f64::NAN,
    }
}

/// Linearised modes of `base` at each value of the numeric key `key` (see [`linear_modes`]).
pub fn scan(base: &Case, key: &str, values: &[f64], positions: usize) -> Result<Vec<Modes>> {
    values
        .iter()
        .map(|v| {
            let mut c = base.clone();
            c.set(key, &format!("{v:?}"))?;
            c.validate()?;
            linear_modes(&c, positions)
        })
        .collect()
}

/// Crossings of the x and y natural frequencies of a scan (parameter values `values`,
/// increasing) with its [`excitation_lines`]: the predicted critical speeds over speed, the
/// predicted resonance masses over mass.
pub fn predictions(key: &str, values: &[f64], scan: &[Modes]) -> Vec<Prediction> {
    let mut out = Vec::new();
    for line in excitation_lines(key) {
        let lf: Vec<f64> = scan.iter().map(|m| line_frequency(m, line)).collect();
        for mode in ["x", "y"] {
            let f: Vec<f64> = scan
                .iter()
                .map(|m| {
                    if mode == "x" {
                        m.natural_frequencies_hz.x
                    } else {
                        m.natural_frequencies_hz.y
                    }
                })
                .collect();
            for p in crossings(values, &f, &lf) {
                let i = values.partition_point(|v| *v < p).min(values.len() - 1);
                let j = i.saturating_sub(1);
                let freq = if i == j || values[i] == values[j] {
                    lf[i]
                } else {
                    lf[j] + (p - values[j]) / (values[i] - values[j]) * (lf[i] - lf[j])
                };
                out.push(Prediction {
                    mode: mode.to_string(),
                    line: line.to_string(),
                    parameter: p,
                    frequency_hz: freq,
                });
            }
        }
    }
    out
}

/// The JSON object of one point, as `rotorbear modes --json` prints it and the Python
/// `rotorbear.modes()` returns it: the static displacement, mean stiffness and natural
/// frequencies first, then their ranges over the cage positions and the operating point.
pub fn point_json(m: &Modes) -> serde_json::Value {
    serde_json::json!({
        "static_displacement_m": m.static_displacement_m,
        "stiffness_n_per_m": m.stiffness_n_per_m,
        "natural_frequencies_hz": m.natural_frequencies_hz,
        "stiffness_min_n_per_m": m.stiffness_min_n_per_m,
        "stiffness_max_n_per_m": m.stiffness_max_n_per_m,
        "natural_frequencies_min_hz": m.natural_frequencies_min_hz,
        "natural_frequencies_max_hz": m.natural_frequencies_max_hz,
        "mass_kg": m.mass_kg,
        "rpm": m.rpm,
        "shaft_frequency_hz": m.shaft_frequency_hz,
        "ball_pass_frequency_hz": m.ball_pass_frequency_hz,
        "cage_positions": m.positions,
        "elastoplastic_balls": m.elastoplastic_balls,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_interpolate_sign_changes() {
        let p = [0.0, 1.0, 2.0, 3.0];
        let a = [1.0, 1.0, 1.0, 1.0];
        let b = [0.0, 0.5, 1.5, 2.5];
        assert_eq!(crossings(&p, &a, &b), vec![1.5]);
        assert!(crossings(&p, &a, &[2.0; 4]).is_empty());
        assert_eq!(crossings(&p, &a, &[0.0, 1.0, 2.0, 3.0]), vec![1.0]);
    }

    #[test]
    fn critical_speeds_of_speed_independent_modes_are_where_the_lines_reach_them() {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", "1.42").unwrap();
        let values: Vec<f64> = (0..=40).map(|i| i as f64 * 500.0).collect();
        let s = scan(&case, "speed.rpm", &values, 4).unwrap();
        // Modes do not depend on speed in this model.
        assert!(s
            .iter()
            .all(|m| m.natural_frequencies_hz == s[0].natural_frequencies_hz));
        let f = s[0].natural_frequencies_hz;
        let p = predictions("speed.rpm", &values, &s);
        let find = |mode: &str, line: &str| {
            p.iter()
                .find(|q| q.mode == mode && q.line == line)
                .unwrap()
                .parameter
        };
        // 1X = rpm/60, BPF = n (1 − γ)/2 · rpm/60 (Eqs. 12–14).
        let gamma = 3.465 / 26.0;
        let bpf_per_rpm = 11.0 * 0.5 * (1.0 - gamma) / 60.0;
        assert!((find("x", "1X") / (60.0 * f.x) - 1.0).abs() < 1e-9);
        assert!((find("y", "1X") / (60.0 * f.y) - 1.0).abs() < 1e-9);
        assert!((find("x", "BPF") / (f.x / bpf_per_rpm) - 1.0).abs() < 1e-9);
        assert!((find("y", "2BPF") / (f.y / (2.0 * bpf_per_rpm)) - 1.0).abs() < 1e-9);
        assert_eq!(p.len(), 6);
    }

    #[test]
    fn eigen_frequencies_of_a_diagonal_and_a_rotated_stiffness() {
        let k = Stiffness {
            xx: 4.0e6,
            xy: 0.0,
            yx: 0.0,
            yy: 1.0e6,
        };
        let f = k.natural_frequencies(1.0);
        assert!((f.x - 2000.0 / (2.0 * PI)).abs() < 1e-9);
        assert!((f.y - 1000.0 / (2.0 * PI)).abs() < 1e-9);
        // Rotate by 10°: same eigenvalues, x still the stiffer one.
        let (s, c) = 10f64.to_radians().sin_cos();
        let r = Stiffness {
            xx: 4e6 * c * c + 1e6 * s * s,
            xy: 3e6 * c * s,
            yx: 3e6 * c * s,
            yy: 4e6 * s * s + 1e6 * c * c,
        };
        let g = r.natural_frequencies(1.0);
        assert!(
            (g.x - f.x).abs() < 1e-6 && (g.y - f.y).abs() < 1e-6,
            "{g:?}"
        );
        // A round-off coupling must not swap the modes.
        let t = Stiffness {
            xy: 5.8e-11,
            yx: 5.8e-11,
            ..k
        };
        assert_eq!(t.natural_frequencies(1.0).x, f.x);
    }
}
