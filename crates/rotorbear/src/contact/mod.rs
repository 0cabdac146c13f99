//! Ball–race contact laws.
//!
//! Every law maps the interference `δ` (m) of one ball–race contact to a normal force (N), a
//! regime label and the Komvopoulos–Ye plasticity index `Q` (Eq. 1), behind [`ContactLaw`].
//! [`BallContact`] combines the inner and outer contacts of one ball in series (Eq. 11).

mod groove;
mod hertz;
mod jackson_green;
mod kogut_etsion;
mod komvopoulos_ye;
mod ky_blend;
#[cfg(test)]
mod ky_blend_tests;
#[cfg(test)]
mod law_tests;
mod ratio_law;
mod series;
mod thornton;
mod unloading;

pub use groove::{complete_elliptic_integrals, GrooveContact, Race};
pub use hertz::Hertz;
pub use jackson_green::{JacksonGreen, JG_HERTZ_LIMIT};
pub use kogut_etsion::KogutEtsion;
pub use komvopoulos_ye::KomvopoulosYe;
pub use ky_blend::{EQ7_ZERO, JUMPS, MAX_JUMP_WIDTH};
// for the SIMD lanes (`ensemble::lanes`), which repeat the elastic branch
/// The law's logarithm, which the SIMD lanes' `ensemble::log` is tested against.
#[cfg(test)]
pub(crate) use komvopoulos_ye::ln as komvopoulos_ye_ln;
pub(crate) use komvopoulos_ye::{
    ELASTIC_FORCE_FACTOR, ELASTIC_STIFFNESS_FACTOR, Q_ELASTIC_LIMIT, Q_MEDIUM_LIMIT, Q_SMALL_LIMIT,
};
pub use series::{BallContact, BallEval};
pub use thornton::Thornton;
pub use unloading::{load_unload_cycle, ContactMemory, CyclePoint, Unloading};

use serde::{Deserialize, Serialize};

/// Contact regime of one ball–race contact (Komvopoulos–Ye's four phases, plus no contact).
///
/// Ordered from least to most plastic, so the regime of a ball is the larger of its two races.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, Default,
)]
#[serde(rename_all = "kebab-case")]
#[repr(u8)]
pub enum Regime {
    /// Interference ≤ 0: the ball is unloaded.
    #[default]
    NoContact = 0,
    /// Q ≤ 1.78 (Eq. 4).
    Elastic = 1,
    /// 1.78 < Q ≤ 21 (Eqs. 7–8).
    ElastoplasticSmall = 2,
    /// 21 < Q ≤ 400 (Eq. 9).
    ElastoplasticMedium = 3,
    /// Q > 400 (Eq. 10).
    ElastoplasticLarge = 4,
}

impl Regime {
    /// All regimes, least plastic first.
    pub const ALL: [Regime; 5] = [
        Regime::NoContact,
        Regime::Elastic,
        Regime::ElastoplasticSmall,
        Regime::ElastoplasticMedium,
        Regime::ElastoplasticLarge,
    ];

    /// The label used in files and reports.
    pub fn label(self) -> &'static str {
        match self {
            Regime::NoContact => "no-contact",
            Regime::Elastic => "elastic",
            Regime::ElastoplasticSmall => "elastoplastic-small",
            Regime::ElastoplasticMedium => "elastoplastic-medium",
            Regime::ElastoplasticLarge => "elastoplastic-large",
        }
    }

    /// True for any regime past `elastic`.
    pub fn is_elastoplastic(self) -> bool {
        self >= Regime::ElastoplasticSmall
    }
}

/// Result of evaluating a contact law at one interference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactEval {
    /// Normal contact force (N), ≥ 0.
    pub force: f64,
    /// Contact regime.
    pub regime: Regime,
    /// Komvopoulos–Ye index Q = (E'/S_y)(δ/a') (Eq. 1); a diagnostic for laws that do not use it.
    pub q: f64,
}

/// Why a law could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactFault {
    /// The interference exceeds what the law's geometry allows (the ball radius).
    InterferenceTooLarge {
        /// Interference of the failing contact (m).
        interference: f64,
        /// The largest interference the law covers (m).
        limit: f64,
    },
    /// The interference was not a finite number.
    NonFinite,
    /// A step moved a ball's Q across a blend region of `contact.jump_width` by more than the
    /// rule allows (the step does not resolve the blend; see `RotorBearing::commit_step`).
    UnresolvedBlend {
        /// Q at the step's start.
        from_q: f64,
        /// Q at the step's end.
        to_q: f64,
        /// The jump whose region it crossed (Q).
        jump_q: f64,
        /// The width (Q).
        width: f64,
    },
}

/// A normal-contact law for one ball–race contact.
pub trait ContactLaw {
    /// Force, regime and Q at interference `delta` (m). `delta ≤ 0` gives no contact.
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault>;

    /// Largest interference (m) the law accepts.
    fn max_interference(&self) -> f64;

    /// The unloading curve from the largest interference `delta_max` > 0 (m) reached.
    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault>;
}

/// The guard every law applies before its formula: a non-finite interference `delta` (m) is a
/// fault, `delta ≤ 0` leaves the contact unloaded (`T::default()`: zero force, `no-contact`),
/// and beyond `limit` (m) it is too large; only `0 < delta ≤ limit` reaches `loaded`.
#[inline(always)]
pub(crate) fn when_loaded<T: Default>(
    delta: f64,
    limit: f64,
    loaded: impl FnOnce(f64) -> Result<T, ContactFault>,
) -> Result<T, ContactFault> {
    if !delta.is_finite() {
        return Err(ContactFault::NonFinite);
    }
    if delta <= 0.0 {
        return Ok(T::default());
    }
    if delta > limit {
        return Err(ContactFault::InterferenceTooLarge {
            interference: delta,
            limit,
        });
    }
    loaded(delta)
}

/// Hertz's force `(4/3) E' √R δ^{3/2}` (N) of a sphere of radius `radius` (m) on a flat at
/// interference `delta` (m), effective modulus `modulus` (Pa): the elastic branch of the laws
/// written in δ/δ_c (Johnson, *Contact Mechanics*, Eq. 4.23).
#[inline(always)]
pub(crate) fn hertz_sphere_force(modulus: f64, radius: f64, delta: f64) -> f64 {
    4.0 / 3.0 * modulus * radius.sqrt() * delta * delta.sqrt()
}

/// Regime label of the laws written in δ/δ_c (Kogut–Etsion's stages): `elastic` up to 1,
/// `elastoplastic-small` up to 6 (plastic zone still below the surface), `-medium` up to 110,
/// `-large` beyond (fully plastic).
#[inline]
pub fn regime_of_ratio(ratio: f64) -> Regime {
    if ratio <= 1.0 {
        Regime::Elastic
    } else if ratio <= 6.0 {
        Regime::ElastoplasticSmall
    } else if ratio <= 110.0 {
        Regime::ElastoplasticMedium
    } else {
        Regime::ElastoplasticLarge
    }
}

/// Effective elastic modulus of two bodies in contact, Eq. 3:
/// `1/E' = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂` (Pa).
pub fn effective_modulus(e1: f64, nu1: f64, e2: f64, nu2: f64) -> f64 {
    1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2)
}

/// Komvopoulos–Ye index Q = (E'/S_y)(δ/a') of Eq. 1 with the truncated radius of Eq. 2,
/// written `δ/a' = √(δ / (2R − δ))` to stay exact as δ → 0.
#[inline]
pub fn plasticity_index(delta: f64, radius: f64, modulus_over_yield: f64) -> f64 {
    modulus_over_yield * (delta / (2.0 * radius - delta)).sqrt()
}

/// One contact law, chosen at run time, dispatched without virtual calls in the hot loop.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// Komvopoulos–Ye elastoplastic sphere-on-flat law (Eqs. 1–10).
    KomvopoulosYe(KomvopoulosYe),
    /// Hertz point contact `F = K δ^{3/2}`.
    Hertz(Hertz),
    /// Kogut–Etsion (2002) with Etsion–Kligerman–Kadin unloading.
    KogutEtsion(KogutEtsion),
    /// Jackson–Green (2005) with Jackson–Chusoipin–Green unloading.
    JacksonGreen(JacksonGreen),
    /// Thornton (1997) elastic–perfectly plastic.
    Thornton(Thornton),
}

impl ContactLaw for Law {
    #[inline]
    fn evaluate(&self, delta: f64) -> Result<ContactEval, ContactFault> {
        match self {
            Law::KomvopoulosYe(l) => l.evaluate(delta),
            Law::Hertz(l) => l.evaluate(delta),
            Law::KogutEtsion(l) => l.evaluate(delta),
            Law::JacksonGreen(l) => l.evaluate(delta),
            Law::Thornton(l) => l.evaluate(delta),
        }
    }

    fn max_interference(&self) -> f64 {
        match self {
            Law::KomvopoulosYe(l) => l.max_interference(),
            Law::Hertz(l) => l.max_interference(),
            Law::KogutEtsion(l) => l.max_interference(),
            Law::JacksonGreen(l) => l.max_interference(),
            Law::Thornton(l) => l.max_interference(),
        }
    }

    fn unloading(&self, delta_max: f64) -> Result<Unloading, ContactFault> {
        match self {
            Law::KomvopoulosYe(l) => l.unloading(delta_max),
            Law::Hertz(l) => l.unloading(delta_max),
            Law::KogutEtsion(l) => l.unloading(delta_max),
            Law::JacksonGreen(l) => l.unloading(delta_max),
            Law::Thornton(l) => l.unloading(delta_max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_modulus_of_the_paper_materials_is_3_126_gpa() {
        // Steel balls 200 GPa / 0.3 on polymer races 2.5 GPa / 0.46 (Table 1).
        let e = effective_modulus(200e9, 0.3, 2.5e9, 0.46);
        // Hand computation: 1/(0.91/200e9 + 0.7884/2.5e9) = 3.1259e9 Pa.
        assert!((e / 1e9 - 3.126).abs() < 5e-4, "E' = {e}");
    }

    #[test]
    fn regimes_are_ordered_by_plasticity() {
        assert!(Regime::Elastic > Regime::NoContact);
        assert!(!Regime::Elastic.is_elastoplastic());
        assert!(Regime::ElastoplasticSmall.is_elastoplastic());
        assert!(Regime::ElastoplasticLarge > Regime::ElastoplasticMedium);
        assert_eq!(
            serde_json::to_string(&Regime::ElastoplasticMedium).unwrap(),
            "\"elastoplastic-medium\""
        );
    }
}
