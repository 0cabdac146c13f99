//! Kogut–Etsion elastic–plastic sphere-on-flat contact with Etsion–Kligerman–Kadin unloading.

use super::ratio_law::{fit_law_accessors, InterferenceRatioLaw};
use std::f64::consts::PI;

/// Kogut & Etsion, "Elastic–plastic contact analysis of a sphere and a rigid flat",
/// *J. Appl. Mech.* 69 (2002) 657–662, finite-element fits in the interference
/// ω* = δ/δ_c, with the critical interference of Chang, Etsion & Bogy, *J. Tribol.* 109 (1987)
/// 257–263:
///
/// ```text
/// δ_c = (π K H / (2E'))² R,   K = 0.454 + 0.41 ν,   H = h S_y (h = contact.hardness_factor, 2.8)
/// P_c = (4/3) E' √R δ_c^{3/2} = (4/3)(R/E')² (π K H / 2)³
/// P/P_c = ω*^{3/2}            0 ≤ ω* ≤ 1     (Hertz)
///       = 1.03 ω*^{1.425}     1 < ω* ≤ 6
///       = 1.40 ω*^{1.263}     6 < ω* ≤ 110
/// P     = 2π R δ H            ω* > 110      (fully plastic, Abbott–Firestone truncation)
/// ```
///
/// The fits jump where the paper's do: +3 % at ω* = 1, +1.7 % at 6; at 110 the fully plastic
/// load differs from the 1.40 fit by `3/(K·1.40·110^{0.263})` − 1 (−3 % at ν = 0.46).
/// Regimes: `elastic` ω* ≤ 1, `elastoplastic-small` ≤ 6, `-medium` ≤ 110, `-large` beyond
/// (Kogut–Etsion's three stages). ν is the Poisson ratio of the deforming (race) body.
///
/// Unloading (Etsion, Kligerman & Kadin, "Unloading of an elastic–plastic loaded spherical
/// contact", *Int. J. Solids Struct.* 42 (2005) 3716–3729), from ω*_max = δ_max/δ_c > 1:
///
/// ```text
/// δ_res/δ_max = (1 − ω*_max^{−0.28}) (1 − ω*_max^{−0.69})
/// P = P_max ((δ − δ_res)/(δ_max − δ_res))^n,   n = 1.5 ω*_max^{−0.0331}
/// ```
///
/// fitted for 1 < ω*_max ≤ 110 and used unchanged beyond (an extrapolation).
#[derive(Debug, Clone, PartialEq)]
pub struct KogutEtsion {
    /// Sphere radius R (m).
    pub radius: f64,
    /// Effective modulus E' (Pa, Eq. 3).
    pub modulus: f64,
    /// Yield stress S_y (Pa).
    pub yield_stress: f64,
    /// Hardness H = h S_y (Pa).
    pub hardness: f64,
    /// Chang–Etsion–Bogy factor K = 0.454 + 0.41 ν.
    pub k_factor: f64,
    /// Critical interference δ_c (m).
    pub critical_interference: f64,
    /// Critical load P_c (N).
    pub critical_load: f64,
}

impl KogutEtsion {
    /// Sphere of radius `radius` (m), effective modulus `modulus` (Pa), yield stress
    /// `yield_stress` (Pa), Poisson ratio `poisson_ratio` of the deforming body and hardness
    /// factor `hardness_factor` = H/S_y.
    pub fn new(
        radius: f64,
        modulus: f64,
        yield_stress: f64,
        poisson_ratio: f64,
        hardness_factor: f64,
    ) -> Self {
        let k_factor = 0.454 + 0.41 * poisson_ratio;
        let hardness = hardness_factor * yield_stress;
        let critical_interference = (PI * k_factor * hardness / (2.0 * modulus)).powi(2) * radius;
        let critical_load = 4.0 / 3.0 * modulus * radius.sqrt() * critical_interference.powf(1.5);
        KogutEtsion {
            radius,
            modulus,
            yield_stress,
            hardness,
            k_factor,
            critical_interference,
            critical_load,
        }
    }

    /// Dimensionless load P/P_c at ω* = δ/δ_c.
    pub fn dimensionless_load(&self, ratio: f64) -> f64 {
        if ratio <= 1.0 {
            ratio * ratio.sqrt()
        } else if ratio <= 6.0 {
            1.03 * ratio.powf(1.425)
        } else if ratio <= 110.0 {
            1.40 * ratio.powf(1.263)
        } else {
            2.0 * PI * self.radius * ratio * self.critical_interference * self.hardness
                / self.critical_load
        }
    }

    /// Residual interference ratio δ_res/δ_max after unloading from ω*_max (0 for ω*_max ≤ 1).
    pub fn residual_ratio(ratio_max: f64) -> f64 {
        if ratio_max <= 1.0 {
            0.0
        } else {
            (1.0 - ratio_max.powf(-0.28)) * (1.0 - ratio_max.powf(-0.69))
        }
    }
}

impl InterferenceRatioLaw for KogutEtsion {
    const HERTZ_LIMIT: f64 = 1.0;

    fit_law_accessors!(KogutEtsion);

    fn unloading_exponent(ratio_max: f64) -> f64 {
        1.5 * ratio_max.powf(-0.0331)
    }
}
