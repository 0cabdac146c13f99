//! A hand-written minimal kernel of the paper case: plain `f64` arrays, RK4, the same equations
//! as `RotorBearing` with the symmetric Komvopoulos–Ye contact, no traits, no observers, no
//! fault handling. It is the floor the general code is measured against (issue 7), not a
//! second implementation to use: it is shared by `benches/core.rs` (timed) and
//! `tests/tests.rs` (checked against the library, untimed).

use std::f64::consts::{PI, SQRT_2};

/// Parameters of the paper model, all SI.
#[derive(Debug, Clone, Copy)]
pub struct Params {
    pub mass: f64,
    pub damping: f64,
    pub gravity: f64,
    /// e ω² (m/s²).
    pub unbalance_acceleration: f64,
    pub shaft_speed: f64,
    pub cage_speed: f64,
    pub clearance: f64,
    /// Sphere radius R = d_b/2 (m).
    pub radius: f64,
    /// E'/S_y.
    pub modulus_over_yield: f64,
    pub yield_stress: f64,
    pub large_mean_pressure_ratio: f64,
    pub balls: usize,
}

impl Params {
    /// The paper case (cases/paper-6804.toml) at rotor mass `mass` (kg).
    pub fn paper(mass: f64) -> Self {
        let e_eff = 1.0 / ((1.0 - 0.3 * 0.3) / 200e9 + (1.0 - 0.46 * 0.46) / 2.5e9);
        let (db, dm) = (3.465e-3, 26.0e-3);
        let w = 2500.0 * 2.0 * PI / 60.0;
        let sy = 130.0e6; // contact.yield_stress of cases/paper-6804.toml
        Params {
            mass,
            damping: 0.0,
            gravity: 9.81,
            unbalance_acceleration: 1.0e-7 * w * w,
            shaft_speed: w,
            cage_speed: 0.5 * w * (1.0 - db / dm),
            clearance: 0.0,
            radius: 0.5 * db,
            modulus_over_yield: e_eff / sy,
            yield_stress: sy,
            large_mean_pressure_ratio: 2.9,
            balls: 11,
        }
    }
}

/// Komvopoulos–Ye force of one contact at interference `d` > 0 (Eqs. 1–10).
#[inline(always)]
fn ky_force(p: &Params, d: f64) -> f64 {
    let r = p.radius;
    let area = PI * d * (2.0 * r - d);
    let q = p.modulus_over_yield * (d / (2.0 * r - d)).sqrt();
    let sy = p.yield_stress;
    if q <= 1.78 {
        area / 2.0 * (4.0 * SQRT_2 / (3.0 * PI)) * q * sy
    } else if q <= 21.0 {
        let l = q.ln();
        area / (0.05 * l * l - 0.57 * l + 2.41) * (0.7 * l + 0.66) * sy
    } else if q <= 400.0 {
        let l = q.ln();
        area / (0.05 * l * l - 0.57 * l + 2.41) * 2.9 * sy
    } else {
        area / 0.71 * p.large_mean_pressure_ratio * sy
    }
}

/// The kernel: parameters plus the per-ball offset rotations.
pub struct Kernel {
    pub p: Params,
    offsets: [(f64, f64); 32],
}

impl Kernel {
    pub fn new(p: Params) -> Self {
        assert!(p.balls <= 32);
        let mut offsets = [(1.0, 0.0); 32];
        for (j, o) in offsets.iter_mut().enumerate().take(p.balls) {
            let (s, c) = (2.0 * PI * j as f64 / p.balls as f64).sin_cos();
            *o = (c, s);
        }
        Kernel { p, offsets }
    }

    /// dy/dt at (t, y); two `sin_cos` per call, ball angles by rotation of the cage angle.
    #[inline(always)]
    pub fn rhs(&self, t: f64, y: &[f64; 4]) -> [f64; 4] {
        let p = &self.p;
        let (sw, cw) = (p.shaft_speed * t).sin_cos();
        let (sc, cc) = (p.cage_speed * t).sin_cos();
        let (mut fx, mut fy) = (0.0, 0.0);
        for &(co, so) in &self.offsets[..p.balls] {
            let ct = cc * co - sc * so;
            let st = sc * co + cc * so;
            let delta = y[0] * ct + y[2] * st - p.clearance;
            if delta > 0.0 {
                let f = ky_force(p, 0.5 * delta);
                fx += f * ct;
                fy += f * st;
            }
        }
        let inv_m = 1.0 / p.mass;
        let a_u = p.unbalance_acceleration;
        [
            y[1],
            p.gravity + a_u * cw - (fx + p.damping * y[1]) * inv_m,
            y[3],
            a_u * sw - (fy + p.damping * y[3]) * inv_m,
        ]
    }

    /// `steps` classical RK4 steps of `h` from (0, y0); returns the final state.
    pub fn run(&self, y0: [f64; 4], h: f64, steps: u64) -> [f64; 4] {
        let mut y = y0;
        for k in 0..steps {
            let t = k as f64 * h;
            let tm = t + 0.5 * h;
            let tn = (k + 1) as f64 * h;
            let k1 = self.rhs(t, &y);
            let k2 = self.rhs(tm, &add(&y, 0.5 * h, &k1));
            let k3 = self.rhs(tm, &add(&y, 0.5 * h, &k2));
            let k4 = self.rhs(tn, &add(&y, h, &k3));
            for i in 0..4 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        y
    }
}

#[inline(always)]
fn add(y: &[f64; 4], s: f64, k: &[f64; 4]) -> [f64; 4] {
    [
        y[0] + s * k[0],
        y[1] + s * k[1],
        y[2] + s * k[2],
        y[3] + s * k[3],
    ]
}
