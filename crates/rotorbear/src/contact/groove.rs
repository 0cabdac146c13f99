//! Real groove geometry of a ball on its raceway (Harris), as an alternative to the paper's
//! sphere-on-flat idealisation.

use std::f64::consts::PI;

/// Which raceway a ball touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Race {
    /// Inner raceway (convex in the rolling direction).
    Inner,
    /// Outer raceway (concave in the rolling direction).
    Outer,
}

/// Hertz elliptical-contact quantities of one ball–raceway contact.
///
/// Curvature sum and difference after Harris & Kotzalas, *Rolling Bearing Analysis* (5th ed.,
/// Vol. 1, Eqs. 2.27–2.33), with `γ = D cos α / d_m` and groove conformity `f = r/D`:
///
/// - inner: `Σρ = (4 − 1/f + 2γ/(1−γ))/D`, `F(ρ) = (1/f + 2γ/(1−γ)) / (4 − 1/f + 2γ/(1−γ))`
/// - outer: `Σρ = (4 − 1/f − 2γ/(1+γ))/D`, `F(ρ) = (1/f − 2γ/(1+γ)) / (4 − 1/f − 2γ/(1+γ))`
///
/// The ellipticity κ = a/b solves `F(ρ) = ((κ²+1)ℰ − 2ℱ) / ((κ²−1)ℰ)` with the complete elliptic
/// integrals ℱ = K(e), ℰ = E(e), e² = 1 − 1/κ² (Harris Eq. 6.22–6.24), and the deflection is
/// `δ = δ* (3Q / (2Σρ E'))^{2/3} Σρ/2` with `δ* = (2ℱ/π)(π/(2κ²ℰ))^{1/3}` (Eq. 6.43), so
/// `Q = K δ^{3/2}` with the constant K returned by [`GrooveContact::stiffness`].
#[derive(Debug, Clone, PartialEq)]
pub struct GrooveContact {
    /// Which race.
    pub race: Race,
    /// Curvature sum Σρ (1/m).
    pub curvature_sum: f64,
    /// Curvature difference F(ρ) (dimensionless).
    pub curvature_difference: f64,
    /// Ellipticity κ = a/b of the contact ellipse.
    pub ellipticity: f64,
    /// Complete elliptic integral of the first kind ℱ at e² = 1 − 1/κ².
    pub elliptic_k: f64,
    /// Complete elliptic integral of the second kind ℰ.
    pub elliptic_e: f64,
    /// Dimensionless deflection factor δ*.
    pub deflection_factor: f64,
    /// Load–deflection constant K (N/m^{3/2}) at effective modulus E'.
    pub stiffness: f64,
}

impl GrooveContact {
    /// Geometry of a ball of diameter `ball_diameter` (m) on the `race` raceway of a bearing of
    /// pitch diameter `pitch_diameter` (m), groove radius `groove_radius` (m), contact angle
    /// `contact_angle` (rad), effective modulus `modulus` (Pa, Eq. 3).
    pub fn new(
        race: Race,
        ball_diameter: f64,
        pitch_diameter: f64,
        groove_radius: f64,
        contact_angle: f64,
        modulus: f64,
    ) -> Self {
        let d = ball_diameter;
        let gamma = d * contact_angle.cos() / pitch_diameter;
        let f = groove_radius / d;
        let rolling = match race {
            Race::Inner => 2.0 * gamma / (1.0 - gamma),
            Race::Outer => -2.0 * gamma / (1.0 + gamma),
        };
        let sum = 4.0 - 1.0 / f + rolling;
        let curvature_sum = sum / d;
        let curvature_difference = (1.0 / f + rolling) / sum;
        let ellipticity = ellipticity_from_curvature_difference(curvature_difference);
        let (elliptic_k, elliptic_e) =
            complete_elliptic_integrals(1.0 - 1.0 / (ellipticity * ellipticity));
        let deflection_factor =
            2.0 * elliptic_k / PI * (PI / (2.0 * ellipticity * ellipticity * elliptic_e)).cbrt();
        let stiffness = 2.0 * curvature_sum * modulus / 3.0
            * (2.0 / (deflection_factor * curvature_sum)).powf(1.5);
        GrooveContact {
            race,
            curvature_sum,
            curvature_difference,
            ellipticity,
            elliptic_k,
            elliptic_e,
            deflection_factor,
            stiffness,
        }
    }
}

/// `((κ²+1)ℰ − 2ℱ)/((κ²−1)ℰ)`, the curvature difference implied by an ellipticity κ > 1.
fn curvature_difference_of(kappa: f64) -> f64 {
    let k2 = kappa * kappa;
    let (kk, ee) = complete_elliptic_integrals(1.0 - 1.0 / k2);
    ((k2 + 1.0) * ee - 2.0 * kk) / ((k2 - 1.0) * ee)
}

/// Inverts [`curvature_difference_of`] by bisection on ln κ (it increases monotonically from
/// 0 at κ = 1 towards 1 as κ → ∞).
fn ellipticity_from_curvature_difference(f_rho: f64) -> f64 {
    if f_rho <= 1e-14 {
        return 1.0;
    }
    let (mut lo, mut hi) = (1e-9_f64, 1000.0_f64.ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if curvature_difference_of(mid.exp()) < f_rho {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Complete elliptic integrals (K(m), E(m)) of parameter m = k² ∈ [0, 1), by the
/// arithmetic–geometric mean (Abramowitz & Stegun 17.6).
pub fn complete_elliptic_integrals(m: f64) -> (f64, f64) {
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut c = m.sqrt();
    let mut sum = 0.5 * c * c; // 2^{n−1} c_n² at n = 0
    let mut pow = 1.0;
    for _ in 0..40 {
        if c.abs() < 1e-17 {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        a = an;
        b = bn;
        sum += pow * c * c;
        pow *= 2.0;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_match_tabulated_values() {
        // Abramowitz & Stegun Table 17.1: K(0.5) = 1.854074677, E(0.5) = 1.350643881.
        let (k, e) = complete_elliptic_integrals(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-12);
        assert!((e - 1.350_643_881_047_675).abs() < 1e-12);
        let (k0, e0) = complete_elliptic_integrals(0.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        // m = 0.9: K = 2.578092113, E = 1.104774732.
        let (k9, e9) = complete_elliptic_integrals(0.9);
        assert!((k9 - 2.578_092_113_348_173).abs() < 1e-11);
        assert!((e9 - 1.104_774_732_704_073).abs() < 1e-11);
    }

    #[test]
    fn a_flat_groove_sphere_reduces_to_sphere_on_flat_hertz() {
        // Infinite groove radius and pitch diameter: a ball on a flat. Σρ = 4/D, κ = 1, δ* = 1.
        let e = 3.126e9;
        let d = 3.465e-3;
        let c = GrooveContact::new(Race::Inner, d, 1e12, 1e12, 0.0, e);
        assert!((c.ellipticity - 1.0).abs() < 1e-6);
        assert!((c.deflection_factor - 1.0).abs() < 1e-6);
        let hertz = 4.0 / 3.0 * e * (d / 2.0).sqrt();
        assert!(
            (c.stiffness / hertz - 1.0).abs() < 1e-6,
            "{} vs {hertz}",
            c.stiffness
        );
    }

    #[test]
    fn ellipticity_agrees_with_hamrock_brewe_approximation() {
        // Hamrock & Brewe (1983): κ ≈ 1.0339 (R_y/R_x)^0.636, ℰ ≈ 1.0003 + 0.5968 R_x/R_y,
        // accurate to about 3 % for the conformities of ball bearings.
        let (d, dm, e) = (3.465e-3, 26e-3, 3.126e9);
        for (race, r) in [(Race::Inner, 2.138e-3), (Race::Outer, 2.183e-3)] {
            let c = GrooveContact::new(race, d, dm, r, 0.0, e);
            let gamma = d / dm;
            let rolling_curv = match race {
                Race::Inner => 2.0 / d + 2.0 / d * gamma / (1.0 - gamma),
                Race::Outer => 2.0 / d - 2.0 / d * gamma / (1.0 + gamma),
            };
            let transverse_curv = 2.0 / d - 1.0 / r;
            let ratio = rolling_curv / transverse_curv; // R_y / R_x
            let kappa = 1.0339 * ratio.powf(0.636);
            let ee = 1.0003 + 0.5968 / ratio;
            assert!(
                (c.ellipticity / kappa - 1.0).abs() < 0.03,
                "{race:?}: κ {} vs {kappa}",
                c.ellipticity
            );
            assert!(
                (c.elliptic_e / ee - 1.0).abs() < 0.03,
                "{race:?}: ℰ {} vs {ee}",
                c.elliptic_e
            );
            // Σρ is the sum of the four principal curvatures.
            assert!(
                (c.curvature_sum - (rolling_curv + transverse_curv)).abs() < 1e-9 * c.curvature_sum
            );
        }
    }
}
