//! Hertz point contact.

use super::{plasticity_index, ContactEval, ContactFault, ContactLaw, Regime, Unloading};

/// Hertz point contact `F = K δ^{3/2}` (purely elastic; the regime is always `elastic`).
///
/// For a sphere of radius R on a flat, `K = (4/3) E' √R` (Johnson, *Contact Mechanics*, Eq. 4.23,
/// with E' of Eq. 3). For the real groove geometry K comes from Harris's curvature sums and
/// elliptic integrals ([`super::GrooveContact`]). `Q` is reported as a diagnostic with the
/// equivalent sphere radius `R_eq = (3K / 4E')²`, so a Hertz run shows where the
/// Komvopoulos–Ye law would have left the elastic range.
#[derive(Debug, Clone, PartialEq)]
pub struct Hertz {
    /// Load–deflection constant K (N/m^{3/2}).
    pub stiffness: f64,
    /// Radius (m) of the sphere-on-flat contact with the same K; bounds the interference.
    pub equivalent_radius: f64,
    /// E'/S_y, for the diagnostic Q (0 disables it).
    pub modulus_over_yield: f64,
}

impl Hertz {
    /// Sphere of radius `radius` (m) on a flat, effective modulus `modulus` (Pa, Eq. 3).
    pub fn sphere_on_flat(radius: f64, modulus: f64, yield_stress: f64) -> Self {
        Hertz {
            stiffness: 4.0 / 3.0 * modulus * radius.sqrt(),
            equivalent_radius: radius,
            modulus_over_yield: modulus / yield_stress,
        }
    }

    /// Contact with a given K (N/m^{3/2}); `R_eq = (3K/4E')²`.
    pub fn with_stiffness(stiffness: f64, modulus: f64, yield_stress: f64) -> Self {
        let r = (0.75 * stiffness / modulus).powi(2);
        Hertz {
            stiffness,
            equivalent_radius: r,
            modulus_over_yield: modulus / yield_stress,
        }
    }
}

impl Hertz {
    /// The forces of [`ContactLaw::evaluate`] at two interferences `d` (the same expression, so
    /// the same bits; its Q, which a force difference does not need, is not computed); None
    /// unless both are in 0 < δ ≤ R_eq, for `evaluate` to decide.
    #[inline]
    pub(crate) fn elastic_pair(&self, d: [f64; 2]) -> Option<[f64; 2]> {
        let inside = |x: f64| x > 0.0 && x <= self.equivalent_radius;
        (inside(d[0]) && inside(d[1])).then(|| d.map(|x| self.force_at(x)))
    }

    /// K δ^{3/2} as `evaluate` computes it.
    #[inline]
    fn force_at(&self, delta: f64) -> f64 {
        self.stiffness * delta * delta.sqrt()
    }
}

impl ContactLaw for Hertz {
    #[inline]
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault> {
        if !delta.is_finite() {
            return Err(ContactFault::NonFinite);
        }
        if delta <= 0.0 {
            return Ok(ContactEval::default());
        }
        if delta > self.equivalent_radius {
            return Err(ContactFault::InterferenceTooLarge {
                interference: delta,
                limit: self.equivalent_radius,
            });
        }
        Ok(ContactEval {
            force: self.force_at(delta),
            regime: Regime::Elastic,
            q: plasticity_index(delta, self.equivalent_radius, self.modulus_over_yield),
        })
    }

    fn max_interference(&self) -> f64 {
        self.equivalent_radius
    }

    /// Hertz contact is elastic: it unloads along its loading curve.
    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault> {
        Ok(Unloading::elastic(
            delta_max,
            self.evaluate(delta_max)?.force,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_elastic_pair_is_two_evaluations_bit_for_bit_or_none() {
        let h = Hertz::sphere_on_flat(1.7325e-3, 3.126e9, 100e6);
        let r = h.equivalent_radius;
        let ds: Vec<f64> = (0..300)
            .map(|k| r * (-0.05 + 1.1 * k as f64 / 299.0))
            .chain([0.0, r, f64::from_bits(r.to_bits() + 1), f64::NAN])
            .collect();
        let (mut some, mut none) = (0, 0);
        for &a in &ds {
            for b in [a, a * (1.0 + 1e-6), 0.3 * r] {
                let ok = |d: f64| d > 0.0 && h.evaluate(d).is_ok();
                match h.elastic_pair([a, b]) {
                    Some([fa, fb]) => {
                        assert!(ok(a) && ok(b), "δ = {a:e}, {b:e}");
                        assert_eq!(fa.to_bits(), h.evaluate(a).unwrap().force.to_bits());
                        assert_eq!(fb.to_bits(), h.evaluate(b).unwrap().force.to_bits());
                        some += 1;
                    }
                    None => {
                        assert!(!(ok(a) && ok(b)), "δ = {a:e}, {b:e}");
                        none += 1;
                    }
                }
            }
        }
        assert!(some > 500 && none > 50, "{some} pairs, {none} refused");
    }
}
