//! Hertz point contact.

use super::{
    plasticity_index, when_loaded, ContactEval, ContactFault, ContactLaw, Regime, Unloading,
};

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
    /// K δ^{3/2} at δ (the bits of [`ContactLaw::evaluate`]) and its derivative
    /// dF/dδ = (3/2) K δ^{1/2} (N/m) for 0 < δ ≤ R_eq; None elsewhere, for `evaluate` to decide.
    /// The rotor's variational equations take it for the ball stiffness.
    #[inline]
    pub(crate) fn elastic_force_stiffness(&self, delta: f64) -> Option<(f64, f64)> {
        (delta > 0.0 && delta <= self.equivalent_radius)
            .then(|| (self.force_at(delta), 1.5 * self.stiffness * delta.sqrt()))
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
        when_loaded(delta, self.equivalent_radius, |delta| {
            Ok(ContactEval {
                force: self.force_at(delta),
                regime: Regime::Elastic,
                q: plasticity_index(delta, self.equivalent_radius, self.modulus_over_yield),
            })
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
    fn the_elastic_force_is_what_evaluate_gives_and_the_stiffness_its_derivative() {
        let h = Hertz::sphere_on_flat(1.7325e-3, 3.126e9, 100e6);
        let r = h.equivalent_radius;
        let ds: Vec<f64> = (0..300)
            .map(|k| r * (-0.05 + 1.1 * k as f64 / 299.0))
            .chain([0.0, -0.0, r, f64::from_bits(r.to_bits() + 1), f64::NAN])
            .collect();
        let (mut some, mut none) = (0, 0);
        for &d in &ds {
            let ok = d > 0.0 && h.evaluate(d).is_ok();
            match h.elastic_force_stiffness(d) {
                Some((f, k)) => {
                    assert!(ok, "δ = {d:e}");
                    assert_eq!(f.to_bits(), h.evaluate(d).unwrap().force.to_bits());
                    // the central difference of K δ^{3/2}, Richardson-extrapolated
                    let force = |x: f64| h.stiffness * x.powf(1.5);
                    let cd = |s: f64| (force(d + s) - force(d - s)) / (2.0 * s);
                    let s = 1e-3 * d;
                    let richardson = (4.0 * cd(s / 2.0) - cd(s)) / 3.0;
                    assert!(
                        (k / richardson - 1.0).abs() < 1e-9,
                        "δ = {d:e}: {k} vs {richardson}"
                    );
                    some += 1;
                }
                None => {
                    assert!(!ok, "δ = {d:e}");
                    none += 1;
                }
            }
        }
        assert!(some > 250 && none > 15, "{some} elastic, {none} refused");
    }
}
