//! Komvopoulos–Ye elastoplastic sphere-on-flat contact, as the source paper states it.

use super::{
    plasticity_index, when_loaded, ContactEval, ContactFault, ContactLaw, Regime, Unloading,
};
use std::f64::consts::{PI, SQRT_2};

/// Upper bound of the elastic range of Q (Eq. 4).
pub const Q_ELASTIC_LIMIT: f64 = 1.78;
/// Eq. 4's factor 4√2/(3π) (force = A · factor · Q · S_y on the elastic branch).
pub(crate) const ELASTIC_FORCE_FACTOR: f64 = 4.0 * SQRT_2 / (3.0 * PI);
/// (π/2) × [`ELASTIC_FORCE_FACTOR`] = 2√2/3: the factor of the elastic branch's dF/dδ
/// ([`KomvopoulosYe::elastic_force_stiffness`]).
pub(crate) const ELASTIC_STIFFNESS_FACTOR: f64 = 2.0 * SQRT_2 / 3.0;
/// Upper bound of the small elastic–plastic range of Q (Eqs. 7–8).
pub const Q_SMALL_LIMIT: f64 = 21.0;
/// Upper bound of the medium elastic–plastic range of Q (Eq. 9).
pub const Q_MEDIUM_LIMIT: f64 = 400.0;

/// Komvopoulos–Ye elastoplastic contact of a sphere (radius R) on a flat, Eqs. 1–10 of the
/// source paper (after Komvopoulos & Ye, *J. Tribology* 123, 2001).
///
/// With `a' = √(R² − (R − δ)²)` (Eq. 2), `A' = π a'²` (Eq. 6) and `Q = (E'/S_y)(δ/a')` (Eq. 1):
///
/// | Q | area A | force |
/// |---|---|---|
/// | Q ≤ 1.78 | A'/2 (Eq. 5) | `A (4√2/3π) Q S_y` (Eq. 4) |
/// | 1.78 < Q ≤ 21 | A'/(0.05 ln²Q − 0.57 ln Q + 2.41) (Eq. 8) | `A (0.7 ln Q + 0.66) S_y` (Eq. 7) |
/// | 21 < Q ≤ 400 | Eq. 8 | `2.9 A S_y` (Eq. 9) |
/// | Q > 400 | A'/0.71 (Eq. 10) | `p A S_y`, p = `large_mean_pressure_ratio` |
///
/// The paper gives no force for Q > 400; the default keeps Eq. 9's mean pressure (p = 2.9). The
/// branches are not continuous: the force drops ≈5 % at Q = 1.78 and jumps at Q = 21 and 400, as
/// the published fits do ([`KomvopoulosYe::with_jump_width`] blends them over a width in Q). Interference beyond the ball radius is rejected (Eq. 2 would shrink a').
///
/// ```
/// use rotorbear::contact::{ContactLaw, KomvopoulosYe, Regime};
/// let law = KomvopoulosYe::new(1.7325e-3, 3.126e9, 100e6, 2.9);
/// let e = law.evaluate(1e-6).unwrap();
/// assert_eq!(e.regime, Regime::Elastic);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KomvopoulosYe {
    /// Sphere radius R (m).
    pub radius: f64,
    /// Effective modulus E' (Pa, Eq. 3).
    pub modulus: f64,
    /// Yield stress S_y of the softer body (Pa).
    pub yield_stress: f64,
    /// Mean contact pressure over S_y for Q > 400 (2.9 keeps Eq. 9's value).
    pub large_mean_pressure_ratio: f64,
    /// Width w in Q (dimensionless, ≥ 0) over which each jump is blended by a smoothstep
    /// (`contact.jump_width`, see `ky_blend.rs`); 0, the paper's law, keeps the jumps.
    pub jump_width: f64,
}

impl KomvopoulosYe {
    /// A law for sphere radius `radius` (m), E' `modulus` (Pa), S_y `yield_stress` (Pa) and the
    /// mean-pressure ratio used above Q = 400.
    pub fn new(
        radius: f64,
        modulus: f64,
        yield_stress: f64,
        large_mean_pressure_ratio: f64,
    ) -> Self {
        KomvopoulosYe {
            radius,
            modulus,
            yield_stress,
            large_mean_pressure_ratio,
            jump_width: 0.0,
        }
    }

    /// The law with its jumps at Q = 1.78, 21 and 400 blended over `width` in Q (≥ 0, below
    /// [`super::MAX_JUMP_WIDTH`]; 0 keeps the paper's jumps): for |Q − Q_j| < w/2 the force is
    /// F_below + s(u)(F_above − F_below), u = (Q − Q_j)/w + ½, s(u) = u²(3 − 2u), the two
    /// branches continued across Q_j; elsewhere the paper's branches, bit for bit.
    pub fn with_jump_width(mut self, width: f64) -> Self {
        self.jump_width = width;
        self
    }

    /// The interference δ (m) at which Q reaches `q`: inverts Eq. 1, δ = 2R q²/(q² + (E'/S_y)²).
    pub fn interference_at_q(&self, q: f64) -> f64 {
        let m = self.modulus / self.yield_stress;
        2.0 * self.radius * q * q / (q * q + m * m)
    }
}

/// The natural logarithm of Eqs. 7–9: FreeBSD's `e_log.c` as the `libm` crate writes it
/// (error below 1 ulp), not the platform's `ln`, whose last bit differs between C libraries and
/// which SIMD code cannot reproduce; the ensemble lanes compute the same operations four at a
/// time (`ensemble::log`), so a lane's elastoplastic contact gives the scalar law's bits.
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Eq. 8's area ratio A'/A for the elastic–plastic branches.
#[inline]
pub(super) fn eq8_area_divisor(ln_q: f64) -> f64 {
    0.05 * ln_q * ln_q - 0.57 * ln_q + 2.41
}

impl ContactLaw for KomvopoulosYe {
    #[inline]
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault> {
        when_loaded(delta, self.radius, |delta| {
            let (_, force, regime, q) = self.area_force(delta);
            Ok(ContactEval { force, regime, q })
        })
    }

    fn max_interference(&self) -> f64 {
        self.radius
    }

    /// An extension of the paper, which states loading only: from an elastic maximum
    /// (Q ≤ 1.78) the contact unloads along Eq. 4; from an elastoplastic maximum with force
    /// F_max and contact area A_max (Eqs. 8, 10) it unloads elastically, Hertz-like, as a sphere
    /// of the plastic radius R_p that carries F_max on the contact radius a_max = √(A_max/π):
    ///
    /// ```text
    /// R_p = 4 E' a_max³ / (3 F_max),   δ_max − δ_res = a_max²/R_p = 3 F_max / (4 E' a_max)
    /// F = F_max ((δ − δ_res)/(δ_max − δ_res))^{3/2}
    /// ```
    ///
    /// (for a Hertz contact this gives R_p = R and δ_res = 0). Just past Q = 1.78, where
    /// Eq. 8's area is smaller than the elastic A'/2, the recovery can exceed δ_max; the
    /// residual is then 0.
    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault> {
        let f = self.evaluate(delta_max)?;
        if f.regime <= Regime::Elastic {
            return Ok(Unloading::elastic(delta_max, f.force));
        }
        let (area, force, _, _) = self.area_force(delta_max);
        let a_max = (area / PI).sqrt();
        let recovery = 3.0 * force / (4.0 * self.modulus * a_max);
        Ok(Unloading::plastic(
            delta_max,
            force,
            delta_max - recovery,
            1.5,
        ))
    }
}

impl KomvopoulosYe {
    /// (contact area A (m²), force (N), regime, Q) at 0 < δ ≤ R, Eqs. 1–10.
    #[inline]
    pub(super) fn area_force(&self, delta: f64) -> (f64, f64, Regime, f64) {
        let r = self.radius;
        let a_prime_sq = delta * (2.0 * r - delta); // Eq. 2, a'² = R² − (R − δ)²
        let truncated_area = PI * a_prime_sq; // Eq. 6
        let q = plasticity_index(delta, r, self.modulus / self.yield_stress); // Eq. 1
        self.area_force_at(truncated_area, q)
    }

    /// Eq. 4's force at δ (the bits of [`ContactLaw::evaluate`]) and its derivative dF/dδ (N/m)
    /// where δ is on the elastic branch (0 < δ ≤ R, Q ≤ 1.78); None elsewhere, for `evaluate`
    /// to decide. With Eqs. 1, 2, 5, F = (2√2/3) S_y (E'/S_y) δ^{3/2} (2R − δ)^{1/2}, so
    ///
    /// ```text
    /// dF/dδ = (2√2/3) S_y Q (3R − 2δ)
    /// ```
    ///
    /// from the Q the force itself uses: no root or division beyond the force's own. The
    /// rotor's variational equations take it for the ball stiffness.
    #[inline]
    pub(crate) fn elastic_force_stiffness(&self, delta: f64) -> Option<(f64, f64)> {
        let r = self.radius;
        // a blended law has its own closed form for every branch (`blended_force_stiffness`)
        if !(delta > 0.0 && delta <= r) || self.jump_width > 0.0 {
            return None;
        }
        let (_, force, regime, q) = self.area_force(delta);
        (regime == Regime::Elastic).then_some((
            force,
            ELASTIC_STIFFNESS_FACTOR * self.yield_stress * q * (3.0 * r - 2.0 * delta),
        ))
    }

    /// [`KomvopoulosYe::area_force`] from its truncated area A' (Eq. 6) and Q (Eq. 1): the
    /// branches of Eqs. 4–10 (the SIMD lanes, which have both already, call it for the
    /// contacts past the elastic range, `ensemble::lanes`).
    #[inline]
    pub(crate) fn area_force_at(&self, truncated_area: f64, q: f64) -> (f64, f64, Regime, f64) {
        if self.jump_width > 0.0 {
            if let Some(blended) = self.blended_area_force(truncated_area, q) {
                return blended;
            }
        }
        let sy = self.yield_stress;
        if q <= Q_ELASTIC_LIMIT {
            let area = truncated_area / 2.0; // Eq. 5
            (
                area,
                area * ELASTIC_FORCE_FACTOR * q * sy,
                Regime::Elastic,
                q,
            ) // Eq. 4
        } else if q <= Q_SMALL_LIMIT {
            let ln_q = ln(q);
            let area = truncated_area / eq8_area_divisor(ln_q); // Eq. 8
            (
                area,
                area * (0.7 * ln_q + 0.66) * sy,
                Regime::ElastoplasticSmall,
                q,
            ) // Eq. 7
        } else if q <= Q_MEDIUM_LIMIT {
            let area = truncated_area / eq8_area_divisor(ln(q)); // Eq. 8
            (area, area * 2.9 * sy, Regime::ElastoplasticMedium, q) // Eq. 9
        } else {
            let area = truncated_area / 0.71; // Eq. 10
            (
                area,
                area * self.large_mean_pressure_ratio * sy,
                Regime::ElastoplasticLarge,
                q,
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{effective_modulus, Hertz};

    fn paper_law() -> KomvopoulosYe {
        let e = effective_modulus(200e9, 0.3, 2.5e9, 0.46);
        KomvopoulosYe::new(3.465e-3 / 2.0, e, 120e6, 2.9)
    }

    #[test]
    fn the_elastic_force_is_what_evaluate_gives_exactly_where_it_is_elastic() {
        let ky = paper_law();
        let limit = ky.interference_at_q(Q_ELASTIC_LIMIT);
        // δ from below zero to past R, dense around the elastic limit (both sides of Q = 1.78)
        let mut ds: Vec<f64> = (0..400)
            .map(|k| limit * (-0.1 + 1.4 * k as f64 / 399.0))
            .collect();
        let mut x = limit;
        for _ in 0..20 {
            ds.extend([x, f64::from_bits(x.to_bits() + 1)]);
            x = f64::from_bits(x.to_bits() - 1);
        }
        ds.extend([0.0, -0.0, 1e-300, ky.radius, ky.radius * 1.0001, f64::NAN]);
        let (mut some, mut none) = (0, 0);
        for &d in &ds {
            let e = ky.evaluate(d);
            let elastic = matches!(e, Ok(v) if v.regime == Regime::Elastic && d > 0.0);
            match ky.elastic_force_stiffness(d) {
                Some((f, k)) => {
                    assert!(
                        elastic,
                        "δ = {d:e}: elastic force where evaluate is not elastic"
                    );
                    assert_eq!(f.to_bits(), e.unwrap().force.to_bits(), "δ = {d:e}");
                    assert!(k > 0.0 && k.is_finite(), "δ = {d:e}: stiffness {k}");
                    some += 1;
                }
                None => {
                    assert!(!elastic, "δ = {d:e}: none where evaluate is elastic");
                    none += 1;
                }
            }
        }
        assert!(some > 300 && none > 50, "{some} elastic, {none} refused");
    }

    #[test]
    fn the_elastic_stiffness_is_the_derivative_of_hertz_times_the_truncation_factor() {
        // F = F_H √(1 − δ/2R), F_H = (4/3) E' √R δ^{3/2} (Eq. 2's a' = √(2Rδ) √(1 − δ/2R)):
        // dF/dδ = 2 E' √R √δ √(1 − δ/2R) − F_H / (4R √(1 − δ/2R)), a closed form of its own
        let ky = paper_law();
        let (r, e) = (ky.radius, ky.modulus);
        let limit = ky.interference_at_q(Q_ELASTIC_LIMIT);
        let (mut worst, mut worst_fd) = (0.0f64, 0.0f64);
        for k in 1..=200 {
            let d = limit * k as f64 / 200.0;
            let (_, stiffness) = ky.elastic_force_stiffness(d).expect("elastic");
            let c = (1.0 - d / (2.0 * r)).sqrt();
            let hertz = 4.0 / 3.0 * e * r.sqrt() * d.powf(1.5);
            let expected = 2.0 * e * r.sqrt() * d.sqrt() * c - hertz / (4.0 * r * c);
            worst = worst.max((stiffness / expected - 1.0).abs());
            // and the central difference of the force evaluate gives, Richardson-extrapolated
            if k < 200 {
                let f = |x: f64| ky.evaluate(x).unwrap().force;
                let cd = |h: f64| (f(d + h) - f(d - h)) / (2.0 * h);
                let h = 1e-3 * d;
                let richardson = (4.0 * cd(h / 2.0) - cd(h)) / 3.0;
                worst_fd = worst_fd.max((stiffness / richardson - 1.0).abs());
            }
        }
        assert!(
            worst < 1e-13,
            "closed form: worst relative difference {worst:e}"
        );
        assert!(
            worst_fd < 1e-9,
            "central difference: worst relative difference {worst_fd:e}"
        );
    }

    #[test]
    fn elastic_branch_is_hertz_times_exact_truncation_factor() {
        let ky = paper_law();
        let hz = Hertz::sphere_on_flat(ky.radius, ky.modulus, ky.yield_stress);
        let limit = ky.interference_at_q(Q_ELASTIC_LIMIT);
        for k in 1..=200 {
            let delta = limit * k as f64 / 200.0;
            let e = ky.evaluate(delta).unwrap();
            assert_eq!(e.regime, Regime::Elastic, "δ = {delta}");
            // Hertz: (4/3) E' √R δ^{3/2}; Eq. 2 gives a' = √(2Rδ) √(1 − δ/2R).
            let expected =
                hz.evaluate(delta).unwrap().force * (1.0 - delta / (2.0 * ky.radius)).sqrt();
            let rel = (e.force - expected).abs() / expected;
            assert!(
                rel < 1e-12,
                "δ = {delta}: {} vs {expected} (rel {rel:e})",
                e.force
            );
        }
        // and the ratio to Hertz tends to one as δ → 0
        let d = 1e-12;
        let ratio = ky.evaluate(d).unwrap().force / hz.evaluate(d).unwrap().force;
        assert!((ratio - 1.0).abs() < 1e-9);
    }

    #[test]
    fn each_regime_boundary_selects_the_right_branch() {
        // A low yield stress puts all three boundaries below δ = R (with the paper's materials
        // at S_y ≈ 100 MPa, Q never exceeds E'/S_y ≈ 31).
        let ky = KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9);
        let cases = [
            (Q_ELASTIC_LIMIT, Regime::Elastic, Regime::ElastoplasticSmall),
            (
                Q_SMALL_LIMIT,
                Regime::ElastoplasticSmall,
                Regime::ElastoplasticMedium,
            ),
            (
                Q_MEDIUM_LIMIT,
                Regime::ElastoplasticMedium,
                Regime::ElastoplasticLarge,
            ),
        ];
        for (q_limit, below, above) in cases {
            let d = ky.interference_at_q(q_limit);
            assert!(d < ky.radius);
            let lo = ky.evaluate(d * (1.0 - 1e-9)).unwrap();
            let hi = ky.evaluate(d * (1.0 + 1e-9)).unwrap();
            assert_eq!(lo.regime, below, "just below Q = {q_limit} (Q = {})", lo.q);
            assert_eq!(hi.regime, above, "just above Q = {q_limit} (Q = {})", hi.q);
        }
    }

    #[test]
    fn branch_forces_match_hand_computed_formulas() {
        // S_y chosen low so every branch is reachable before δ = R.
        let ky = KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9);
        let s = 1e6;
        for q in [5.0_f64, 100.0, 1000.0] {
            let d = ky.interference_at_q(q);
            let e = ky.evaluate(d).unwrap();
            assert!((e.q - q).abs() < 1e-9 * q);
            let a_trunc = std::f64::consts::PI * (1e-6 - (1e-3 - d).powi(2));
            let l = q.ln();
            let expected = if q < 21.0 {
                a_trunc / (0.05 * l * l - 0.57 * l + 2.41) * (0.7 * l + 0.66) * s
            } else if q < 400.0 {
                a_trunc / (0.05 * l * l - 0.57 * l + 2.41) * 2.9 * s
            } else {
                a_trunc / 0.71 * 2.9 * s
            };
            assert!((e.force - expected).abs() < 1e-9 * expected, "Q = {q}");
        }
    }

    #[test]
    fn the_documented_discontinuities_are_reproduced() {
        // README of the reference: the force drops ≈5 % across Q = 1.78.
        let ky = paper_law();
        let d = ky.interference_at_q(Q_ELASTIC_LIMIT);
        let lo = ky.evaluate(d * (1.0 - 1e-12)).unwrap().force;
        let hi = ky.evaluate(d * (1.0 + 1e-12)).unwrap().force;
        let drop = 1.0 - hi / lo;
        assert!((0.04..0.06).contains(&drop), "drop {drop}");
    }

    #[test]
    fn interference_beyond_the_ball_radius_is_a_fault_not_a_nan() {
        let ky = paper_law();
        assert!(matches!(
            ky.evaluate(ky.radius * 1.01),
            Err(ContactFault::InterferenceTooLarge { .. })
        ));
        assert!(matches!(
            ky.evaluate(f64::NAN),
            Err(ContactFault::NonFinite)
        ));
        assert_eq!(ky.evaluate(-1e-6).unwrap().force, 0.0);
    }
}
