//! The Komvopoulos–Ye jumps blended over a width in Q (`contact.jump_width`, issue 31).
//!
//! The law's branches (Eqs. 4, 7, 9, 10) meet with a jump in force at Q_j = 1.78, 21 and 400.
//! With a width w > 0 each jump is replaced, for |Q − Q_j| < w/2, by the C¹ smoothstep
//!
//! ```text
//! u = (Q − Q_j)/w + ½,   s(u) = u²(3 − 2u),   F = F_below(Q) + s(u) (F_above(Q) − F_below(Q))
//! ```
//!
//! between the branch below the jump and the branch above it, each continued across Q_j (the
//! contact area A is blended the same way, for the unloading curve of Eqs. 8/10). Outside the
//! blend regions the force is the paper's law, bit for bit; as w → 0 it is the paper's law
//! everywhere. Its derivative is
//!
//! ```text
//! dF/dδ = F′_below + s (F′_above − F′_below) + s′(u) (F_above − F_below) (dQ/dδ)/w,
//! s′(u) = 6u(1 − u),   dQ/dδ = Q R / (δ (2R − δ))   (Eq. 1 with Eq. 2)
//! ```
//!
//! with each branch's F′ = S_y (dA′/dδ g + A′ g′(Q) dQ/dδ), F = S_y A′ g(Q), dA′/dδ = 2π(R − δ)
//! (Eq. 6), and g = (4√2/3π) Q/2 (Eqs. 4–5), (0.7 ln Q + 0.66)/D (Eqs. 7–8), 2.9/D (Eqs. 8–9),
//! p/0.71 (Eq. 10), D = 0.05 ln²Q − 0.57 ln Q + 2.41.

use super::komvopoulos_ye::{eq8_area_divisor, ln, KomvopoulosYe};
use super::Regime;
use super::{ELASTIC_FORCE_FACTOR, Q_ELASTIC_LIMIT, Q_MEDIUM_LIMIT, Q_SMALL_LIMIT};
use std::f64::consts::PI;

/// The Q of the law's three jumps, in increasing order (Eq. 4 → 7, 7 → 9, 9 → 10).
pub const JUMPS: [f64; 3] = [Q_ELASTIC_LIMIT, Q_SMALL_LIMIT, Q_MEDIUM_LIMIT];

/// The limits of a width, with the case's rules (`case::contact`, a layer below).
pub use crate::case::{EQ7_ZERO, MAX_JUMP_WIDTH};

/// `(s(u), s′(u))` of the smoothstep at u ∈ [0, 1].
#[inline]
pub(crate) fn smoothstep(u: f64) -> (f64, f64) {
    (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u))
}

/// Branch `b` (0: Eq. 4, 1: Eq. 7, 2: Eq. 9, 3: Eq. 10) at truncated area A′ and Q, continued
/// beyond its range: (area A, force F, g(Q), g′(Q)) with F = S_y A′ g(Q).
#[inline]
fn branch(law: &KomvopoulosYe, b: usize, truncated_area: f64, q: f64) -> (f64, f64, f64, f64) {
    let sy = law.yield_stress;
    match b {
        0 => {
            let area = truncated_area / 2.0; // Eq. 5
            let g = 0.5 * ELASTIC_FORCE_FACTOR * q;
            (
                area,
                area * ELASTIC_FORCE_FACTOR * q * sy,
                g,
                0.5 * ELASTIC_FORCE_FACTOR,
            )
        }
        1 | 2 => {
            let l = ln(q);
            let d = eq8_area_divisor(l);
            let dd = 0.1 * l - 0.57; // dD/d(ln Q)
            let area = truncated_area / d; // Eq. 8
            if b == 1 {
                let p = 0.7 * l + 0.66; // Eq. 7
                (area, area * p * sy, p / d, (0.7 * d - p * dd) / (q * d * d))
            } else {
                (area, area * 2.9 * sy, 2.9 / d, -2.9 * dd / (q * d * d)) // Eq. 9
            }
        }
        _ => {
            let p = law.large_mean_pressure_ratio;
            let area = truncated_area / 0.71; // Eq. 10
            (area, area * p * sy, p / 0.71, 0.0)
        }
    }
}

/// The sharp law's branch index and regime at Q.
#[inline]
fn sharp_branch(q: f64) -> (usize, Regime) {
    if q <= Q_ELASTIC_LIMIT {
        (0, Regime::Elastic)
    } else if q <= Q_SMALL_LIMIT {
        (1, Regime::ElastoplasticSmall)
    } else if q <= Q_MEDIUM_LIMIT {
        (2, Regime::ElastoplasticMedium)
    } else {
        (3, Regime::ElastoplasticLarge)
    }
}

impl KomvopoulosYe {
    /// The blend region Q lies strictly inside: (jump index j, u ∈ (0, 1)); None outside every
    /// region (and always with `jump_width` = 0).
    #[inline]
    fn blend_region(&self, q: f64) -> Option<(usize, f64)> {
        let w = self.jump_width;
        JUMPS.iter().enumerate().find_map(|(j, &qj)| {
            let u = (q - qj) / w + 0.5;
            (u > 0.0 && u < 1.0).then_some((j, u))
        })
    }

    /// (area, force, regime, Q) of the blended law inside a blend region; None outside (where
    /// the paper's branches apply unchanged). The regime is the paper's, by Q against Q_j.
    #[inline(never)]
    pub(crate) fn blended_area_force(
        &self,
        truncated_area: f64,
        q: f64,
    ) -> Option<(f64, f64, Regime, f64)> {
        let (j, u) = self.blend_region(q)?;
        let (s, _) = smoothstep(u);
        let (a_lo, f_lo, _, _) = branch(self, j, truncated_area, q);
        let (a_hi, f_hi, _, _) = branch(self, j + 1, truncated_area, q);
        Some((
            a_lo + s * (a_hi - a_lo),
            f_lo + s * (f_hi - f_lo),
            sharp_branch(q).1,
            q,
        ))
    }

    /// (force, regime, dF/dδ) of the law with `jump_width` > 0 at 0 < δ ≤ R: the force the
    /// bits of [`super::ContactLaw::evaluate`], its derivative in closed form (module docs),
    /// in and outside the blend regions. None with `jump_width` = 0 or δ outside (0, R].
    pub(crate) fn blended_force_stiffness(&self, delta: f64) -> Option<(f64, Regime, f64)> {
        let r = self.radius;
        if !(self.jump_width > 0.0 && delta > 0.0 && delta <= r) {
            return None;
        }
        let (_, force, regime, q) = self.area_force(delta);
        let truncated_area = PI * (delta * (2.0 * r - delta)); // Eqs. 2, 6
        let da_dd = 2.0 * PI * (r - delta);
        let dq_dd = q * r / (delta * (2.0 * r - delta));
        let sy = self.yield_stress;
        let slope = |b: usize| {
            let (_, f, g, dg) = branch(self, b, truncated_area, q);
            (f, sy * (da_dd * g + truncated_area * dg * dq_dd))
        };
        let stiffness = match self.blend_region(q) {
            Some((j, u)) => {
                let (s, ds) = smoothstep(u);
                let ((f_lo, k_lo), (f_hi, k_hi)) = (slope(j), slope(j + 1));
                k_lo + s * (k_hi - k_lo) + ds * (f_hi - f_lo) * dq_dd / self.jump_width
            }
            None => slope(sharp_branch(q).0).1,
        };
        Some((force, regime, stiffness))
    }
}
