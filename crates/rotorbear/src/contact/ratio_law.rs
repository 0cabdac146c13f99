//! What the finite-element-fit laws written in ω* = δ/δ_c (Kogut–Etsion, Jackson–Green) share:
//! Hertz below a limit of ω*, the fit's P/P_c above it, and a Hertz-shaped unloading curve to the
//! fit's residual interference.

use super::{
    hertz_sphere_force, plasticity_index, regime_of_ratio, when_loaded, ContactEval, ContactFault,
    ContactLaw, Unloading,
};

/// A sphere-on-flat law given by its fits in ω* = δ/δ_c; every such law is a [`ContactLaw`].
pub(super) trait InterferenceRatioLaw {
    /// ω* up to which the load is Hertz's.
    const HERTZ_LIMIT: f64;
    /// (sphere radius R (m), effective modulus E' (Pa), yield stress S_y (Pa)).
    fn sphere(&self) -> (f64, f64, f64);
    /// (critical interference δ_c (m), critical load P_c (N)).
    fn critical(&self) -> (f64, f64);
    /// P/P_c at ω* above [`Self::HERTZ_LIMIT`].
    fn dimensionless_load(&self, ratio: f64) -> f64;
    /// δ_res/δ_max after unloading from ω*_max > 1.
    fn residual_ratio(ratio_max: f64) -> f64;
    /// Exponent n of the unloading curve `P = P_max ((δ − δ_res)/(δ_max − δ_res))^n` from
    /// ω*_max > 1.
    fn unloading_exponent(ratio_max: f64) -> f64;
}

/// The [`InterferenceRatioLaw`] methods every fit law writes alike, inside its `impl
/// InterferenceRatioLaw for $law` block: the sphere and critical values from the law's fields
/// (`radius`, `modulus`, `yield_stress`, `critical_interference`, `critical_load`) and the fit's
/// own `dimensionless_load` and `residual_ratio`.
macro_rules! fit_law_accessors {
    ($law:ident) => {
        #[inline(always)]
        fn sphere(&self) -> (f64, f64, f64) {
            (self.radius, self.modulus, self.yield_stress)
        }

        #[inline(always)]
        fn critical(&self) -> (f64, f64) {
            (self.critical_interference, self.critical_load)
        }

        #[inline(always)]
        fn dimensionless_load(&self, ratio: f64) -> f64 {
            $law::dimensionless_load(self, ratio)
        }

        fn residual_ratio(ratio_max: f64) -> f64 {
            $law::residual_ratio(ratio_max)
        }
    };
}
pub(super) use fit_law_accessors;

impl<L: InterferenceRatioLaw> ContactLaw for L {
    #[inline]
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault> {
        let (radius, modulus, yield_stress) = self.sphere();
        let (critical_interference, critical_load) = self.critical();
        when_loaded(delta, radius, |delta| {
            let ratio = delta / critical_interference;
            let force = if ratio <= L::HERTZ_LIMIT {
                // Hertz written directly, so it is exact far below yield.
                hertz_sphere_force(modulus, radius, delta)
            } else {
                critical_load * self.dimensionless_load(ratio)
            };
            Ok(ContactEval {
                force,
                regime: regime_of_ratio(ratio),
                q: plasticity_index(delta, radius, modulus / yield_stress),
            })
        })
    }

    fn max_interference(&self) -> f64 {
        self.sphere().0
    }

    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault> {
        let f_max = self.evaluate(delta_max)?.force;
        let ratio = delta_max / self.critical().0;
        if ratio <= 1.0 {
            return Ok(Unloading::elastic(delta_max, f_max));
        }
        Ok(Unloading::plastic(
            delta_max,
            f_max,
            delta_max * L::residual_ratio(ratio),
            L::unloading_exponent(ratio),
        ))
    }
}
