//! Thornton elastic–perfectly plastic sphere contact.

use super::{
    hertz_sphere_force, plasticity_index, regime_of_ratio, when_loaded, ContactEval, ContactFault,
    ContactLaw, Unloading,
};
use std::f64::consts::PI;

/// Thornton, "Coefficient of restitution for collinear collisions of elastic–perfectly plastic
/// spheres", *J. Appl. Mech.* 64 (1997) 383–386: the Hertz pressure is truncated at a limiting
/// pressure p_y, so past yield the load grows linearly.
///
/// ```text
/// δ_y = (π p_y / (2E'))² R,   F_y = (4/3) E' √R δ_y^{3/2} = π³ p_y³ R² / (6 E'²),   p_y = f S_y
/// F = (4/3) E' √R δ^{3/2}                δ ≤ δ_y
/// F = F_y + π p_y R (δ − δ_y)            δ > δ_y          (continuous, with continuous slope)
/// ```
///
/// (f = `contact.limiting_pressure_factor`, 1.6). Unloading from F_max > F_y is Hertzian with
/// the enlarged radius of curvature R_p of the flattened contact:
///
/// ```text
/// R_p = (4E'/(3F_max)) ((2F_max + F_y)/(2π p_y))^{3/2},   δ_max − δ_res = (3F_max/(4E'√R_p))^{2/3}
/// F = (4/3) E' √R_p (δ − δ_res)^{3/2}
/// ```
///
/// (R_p = R and δ_res = 0 at F_max = F_y). Regimes follow Kogut–Etsion's stage limits in
/// δ/δ_y, as labels only.
#[derive(Debug, Clone, PartialEq)]
pub struct Thornton {
    /// Sphere radius R (m).
    pub radius: f64,
    /// Effective modulus E' (Pa).
    pub modulus: f64,
    /// Yield stress S_y (Pa), for the diagnostic Q.
    pub yield_stress: f64,
    /// Limiting contact pressure p_y (Pa).
    pub limiting_pressure: f64,
    /// Yield interference δ_y (m).
    pub yield_interference: f64,
    /// Yield force F_y (N).
    pub yield_force: f64,
}

impl Thornton {
    /// Sphere of radius `radius` (m), E' `modulus` (Pa), S_y `yield_stress` (Pa) and the
    /// limiting pressure `limiting_pressure_factor` · S_y.
    pub fn new(
        radius: f64,
        modulus: f64,
        yield_stress: f64,
        limiting_pressure_factor: f64,
    ) -> Self {
        let p_y = limiting_pressure_factor * yield_stress;
        let yield_interference = (PI * p_y / (2.0 * modulus)).powi(2) * radius;
        Thornton {
            radius,
            modulus,
            yield_stress,
            limiting_pressure: p_y,
            yield_interference,
            yield_force: 4.0 / 3.0 * modulus * radius.sqrt() * yield_interference.powf(1.5),
        }
    }

    /// Plastic radius of curvature R_p (m) after loading to `max_force` > F_y (N).
    pub fn plastic_radius(&self, max_force: f64) -> f64 {
        4.0 * self.modulus / (3.0 * max_force)
            * ((2.0 * max_force + self.yield_force) / (2.0 * PI * self.limiting_pressure)).powf(1.5)
    }
}

impl ContactLaw for Thornton {
    #[inline]
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault> {
        when_loaded(delta, self.radius, |delta| {
            let force = if delta <= self.yield_interference {
                hertz_sphere_force(self.modulus, self.radius, delta)
            } else {
                self.yield_force
                    + PI * self.limiting_pressure * self.radius * (delta - self.yield_interference)
            };
            Ok(ContactEval {
                force,
                regime: regime_of_ratio(delta / self.yield_interference),
                q: plasticity_index(delta, self.radius, self.modulus / self.yield_stress),
            })
        })
    }

    fn max_interference(&self) -> f64 {
        self.radius
    }

    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault> {
        let f_max = self.evaluate(delta_max)?.force;
        if delta_max <= self.yield_interference {
            return Ok(Unloading::elastic(delta_max, f_max));
        }
        let r_p = self.plastic_radius(f_max);
        let recovery = (3.0 * f_max / (4.0 * self.modulus * r_p.sqrt())).powf(2.0 / 3.0);
        Ok(Unloading::plastic(
            delta_max,
            f_max,
            delta_max - recovery,
            1.5,
        ))
    }
}
