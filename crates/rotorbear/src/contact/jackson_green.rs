//! Jackson–Green elasto-plastic hemispherical contact with the Jackson–Chusoipin–Green residual.

use super::ratio_law::{fit_law_accessors, InterferenceRatioLaw};
use std::f64::consts::PI;

/// Interference ratio ω* below which Jackson–Green's load is Hertz's.
pub const JG_HERTZ_LIMIT: f64 = 1.9;

/// Jackson & Green, "A finite element study of elasto-plastic hemispherical contact against a
/// rigid flat", *J. Tribol.* 127 (2005) 343–354, in ω* = δ/δ_c:
///
/// ```text
/// δ_c = (π C S_y / (2E'))² R,   C = 1.295 exp(0.736 ν)                        (Eqs. 9, 12)
/// P_c = (4/3)(R/E')² (C π S_y / 2)³                                           (Eq. 11)
/// P/P_c = ω*^{3/2}                                            0 ≤ ω* ≤ 1.9
/// P/P_c = exp(−ω*^{5/12}/4) ω*^{3/2}
///       + (4 H_G/(C S_y)) (1 − exp(−ω*^{5/9}/25)) ω*          ω* > 1.9          (Eq. 19)
/// H_G/S_y = 2.84 (1 − exp(−0.82 (a/R)^{−0.7})),   a = √(R δ) (ω*/1.9)^{B/2},
/// B = 0.14 exp(23 S_y/E')                                                       (Eqs. 17, 20)
/// ```
///
/// The two branches meet at ω* = 1.9 to within the fit (the jump is reported by the tests).
/// Regimes follow Kogut–Etsion's stage limits in ω* (`elastic` ≤ 1, small ≤ 6, medium ≤ 110,
/// large beyond) as labels only. ν is the Poisson ratio of the deforming (race) body.
///
/// Unloading (Jackson, Chusoipin & Green, "A finite element study of the residual stress and
/// deformation in hemispherical contacts", *J. Tribol.* 127 (2005) 484–493) from ω*_max > 1:
///
/// ```text
/// δ_res/δ_max = 1.02 (1 − ((ω*_max + 5.9)/6.9)^{−0.54})
/// P = P_max ((δ − δ_res)/(δ_max − δ_res))^{3/2}
/// ```
///
/// the Hertz-shaped elastic recovery that Jackson, Green & Marghitu (*Nonlinear Dyn.* 60, 2010)
/// use with this residual.
#[derive(Debug, Clone, PartialEq)]
pub struct JacksonGreen {
    /// Sphere radius R (m).
    pub radius: f64,
    /// Effective modulus E' (Pa).
    pub modulus: f64,
    /// Yield stress S_y (Pa).
    pub yield_stress: f64,
    /// C = 1.295 exp(0.736 ν).
    pub c_factor: f64,
    /// B = 0.14 exp(23 S_y/E').
    pub b_exponent: f64,
    /// Critical interference δ_c (m).
    pub critical_interference: f64,
    /// Critical load P_c (N).
    pub critical_load: f64,
}

impl JacksonGreen {
    /// Sphere of radius `radius` (m), E' `modulus` (Pa), S_y `yield_stress` (Pa) and the Poisson
    /// ratio `poisson_ratio` of the deforming body.
    pub fn new(radius: f64, modulus: f64, yield_stress: f64, poisson_ratio: f64) -> Self {
        let c_factor = 1.295 * (0.736 * poisson_ratio).exp();
        let critical_interference =
            (PI * c_factor * yield_stress / (2.0 * modulus)).powi(2) * radius;
        let critical_load =
            4.0 / 3.0 * (radius / modulus).powi(2) * (c_factor * PI * yield_stress / 2.0).powi(3);
        JacksonGreen {
            radius,
            modulus,
            yield_stress,
            c_factor,
            b_exponent: 0.14 * (23.0 * yield_stress / modulus).exp(),
            critical_interference,
            critical_load,
        }
    }

    /// Geometric hardness over yield stress H_G/S_y at ω* (Eq. 17 with Eq. 20's contact radius).
    pub fn hardness_ratio(&self, ratio: f64) -> f64 {
        let delta = ratio * self.critical_interference;
        let a_over_r =
            (delta / self.radius).sqrt() * (ratio / JG_HERTZ_LIMIT).powf(0.5 * self.b_exponent);
        2.84 * (1.0 - (-0.82 * a_over_r.powf(-0.7)).exp())
    }

    /// Dimensionless load P/P_c at ω* (Eq. 19 above 1.9).
    pub fn dimensionless_load(&self, ratio: f64) -> f64 {
        if ratio <= JG_HERTZ_LIMIT {
            ratio * ratio.sqrt()
        } else {
            (-0.25 * ratio.powf(5.0 / 12.0)).exp() * ratio.powf(1.5)
                + 4.0 * self.hardness_ratio(ratio) / self.c_factor
                    * (1.0 - (-ratio.powf(5.0 / 9.0) / 25.0).exp())
                    * ratio
        }
    }

    /// Residual interference ratio δ_res/δ_max after unloading from ω*_max (0 for ω*_max ≤ 1).
    pub fn residual_ratio(ratio_max: f64) -> f64 {
        if ratio_max <= 1.0 {
            0.0
        } else {
            1.02 * (1.0 - ((ratio_max + 5.9) / 6.9).powf(-0.54))
        }
    }
}

impl InterferenceRatioLaw for JacksonGreen {
    const HERTZ_LIMIT: f64 = JG_HERTZ_LIMIT;

    fit_law_accessors!(JacksonGreen);

    fn unloading_exponent(_ratio_max: f64) -> f64 {
        1.5
    }
}
