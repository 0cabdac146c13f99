//! `[contact]`: the ball–race contact law, its geometry and options, and their rules.

use super::{non_negative, positive};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Contact law selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactLawKind {
    /// Komvopoulos–Ye elastoplastic law (Eqs. 1–10).
    KomvopoulosYe,
    /// Hertz point contact.
    Hertz,
    /// Kogut & Etsion (2002) finite-element fits, with the Chang–Etsion–Bogy critical
    /// interference; unloading after Etsion, Kligerman & Kadin (2005).
    KogutEtsion,
    /// Jackson & Green (2005) finite-element fits; unloading after Jackson, Chusoipin & Green
    /// (2005).
    JacksonGreen,
    /// Thornton (1997) elastic–perfectly plastic contact with its elastic unloading.
    Thornton,
}

impl ContactLawKind {
    /// Every law, as `contact.law` spells it.
    pub const ALL: [(ContactLawKind, &'static str); 5] = [
        (ContactLawKind::KomvopoulosYe, "komvopoulos-ye"),
        (ContactLawKind::Hertz, "hertz"),
        (ContactLawKind::KogutEtsion, "kogut-etsion"),
        (ContactLawKind::JacksonGreen, "jackson-green"),
        (ContactLawKind::Thornton, "thornton"),
    ];

    /// The `contact.law` spelling.
    pub fn key(self) -> &'static str {
        ContactLawKind::ALL
            .iter()
            .find(|(k, _)| *k == self)
            .map(|(_, s)| *s)
            .expect("every law is listed")
    }

    /// The law's name as printed in reports.
    pub fn display_name(self) -> &'static str {
        match self {
            ContactLawKind::KomvopoulosYe => "Komvopoulos–Ye",
            ContactLawKind::Hertz => "Hertz",
            ContactLawKind::KogutEtsion => "Kogut–Etsion",
            ContactLawKind::JacksonGreen => "Jackson–Green",
            ContactLawKind::Thornton => "Thornton",
        }
    }
}

/// Contact geometry selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactGeometry {
    /// Sphere of the ball radius on a flat, on both races (the paper's choice).
    SphereOnFlat,
    /// The ball in its groove (Harris curvature sums); Komvopoulos–Ye then acts on the
    /// sphere with the same Hertz stiffness as each groove contact.
    Groove,
}

/// Ball–race contact model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// Which law.
    pub law: ContactLawKind,
    /// Which geometry.
    pub geometry: ContactGeometry,
    /// Yield stress S_y of the race material (Pa).
    pub yield_stress: f64,
    /// Mean pressure over S_y above Q = 400, where the paper states no law (2.9 = Eq. 9).
    #[serde(default = "default_large_ratio")]
    pub large_mean_pressure_ratio: f64,
    /// Hardness over yield stress H/S_y of the `kogut-etsion` law (dimensionless). 2.8 is the
    /// value Chang, Etsion & Bogy (1987) and Kogut & Etsion (2002) use (Tabor's H ≈ 2.8 Y).
    #[serde(default = "default_hardness_factor")]
    pub hardness_factor: f64,
    /// Limiting contact pressure over yield stress p_y/S_y of the `thornton` law
    /// (dimensionless). 1.6 is the Hertz peak pressure at first yield, p₀ = 1.60 S_y (von Mises,
    /// ν ≈ 0.3; Johnson, *Contact Mechanics*, Sec. 6.2).
    #[serde(default = "default_limiting_pressure_factor")]
    pub limiting_pressure_factor: f64,
    /// Track each ball's largest interference and unload along the law's unloading curve to a
    /// residual interference (hysteresis). `false` (the paper, the default) uses the loading
    /// curve both ways. Sphere-on-flat geometry only.
    #[serde(default)]
    pub unloading: bool,
    /// Give both races a residual-depth profile that plastic contacts dent and later balls meet
    /// (see `rotorbear::model::RaceMemory`). `false` (the paper, the default): the races stay
    /// round. Sphere-on-flat, `split` sharing and `unloading = false` only.
    #[serde(default)]
    pub race_memory: bool,
    /// Cells of each race's residual-depth profile (count, ≥ 36; 3600 = 0.1° cells). Used with
    /// `race_memory` only.
    #[serde(default = "default_race_cells")]
    pub race_cells: u32,
    /// How the ball's interference δ of Eq. 11 reaches the contact law (sphere-on-flat only).
    #[serde(default)]
    pub deflection_sharing: DeflectionSharing,
    /// Width w in Q (dimensionless, 0 ≤ w < 2.78) over which the `komvopoulos-ye` law's force
    /// jumps at Q = 1.78, 21 and 400 are blended by the smoothstep s(u) = u²(3 − 2u),
    /// u = (Q − Q_j)/w + ½ clipped to [0, 1], between the branch below and the branch above,
    /// each continued across Q_j. 0 (the default) is the paper's law with its jumps. Other laws
    /// refuse a width > 0. A run with a width must resolve it: a step that moves a ball's Q by
    /// more than w/2 where it meets a blend region stops the run with an error naming this key.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub jump_width: f64,
}

/// The Q below which Eq. 7 continued below its range, (0.7 ln Q + 0.66), is negative:
/// exp(−0.66/0.7) = 0.3895.
pub const EQ7_ZERO: f64 = 0.389_513_348_710_861_7;

/// `contact.jump_width` must stay below this: the blend region around Q = 1.78 (Eq. 4's upper
/// bound) must lie above [`EQ7_ZERO`], where Eq. 7 continued stays positive,
/// w < 2(1.78 − 0.3895) = 2.781 (which also keeps it far from the region around 21: the jumps
/// are ≥ 19.22 apart).
pub const MAX_JUMP_WIDTH: f64 = 2.0 * (1.78 - EQ7_ZERO);

/// Whether a key holds its default 0 (not written, so that existing cases serialise as before).
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// How the interference δ = x cos θ + y sin θ − clearance of one ball enters Eqs. 1–10.
///
/// The paper writes δ = δ_i + δ_o (Eq. 11) but its procedure (end of Section 2.3) computes Q
/// "from Eq. 1 for the material properties, displacement, and … a'", i.e. from the whole δ.
/// At the same ball force both readings load each contact alike; they differ in how far the
/// rotor moves for it: `whole` is 2^{3/2} times stiffer in F(δ) for Hertz contacts, so its
/// bearing stiffness is 2× and its natural frequencies √2× those of `split`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DeflectionSharing {
    /// Identical sphere-on-flat contacts on both races in series: δ/2 each.
    #[default]
    Split,
    /// The whole δ on one sphere-on-flat contact of the ball radius (the paper's procedure
    /// read literally).
    Whole,
}

impl DeflectionSharing {
    /// The label used in case files and reports.
    pub fn label(self) -> &'static str {
        match self {
            DeflectionSharing::Split => "split",
            DeflectionSharing::Whole => "whole",
        }
    }
}

fn default_large_ratio() -> f64 {
    2.9
}
fn default_hardness_factor() -> f64 {
    2.8
}
fn default_limiting_pressure_factor() -> f64 {
    1.6
}
fn default_race_cells() -> u32 {
    3600
}

impl Contact {
    /// The rules of `contact.jump_width`: finite, ≥ 0, below [`MAX_JUMP_WIDTH`],
    /// and > 0 only for the law whose jumps it blends.
    fn validate_jump_width(&self) -> Result<()> {
        let w = self.jump_width;
        non_negative("contact.jump_width", w)?;
        if w >= MAX_JUMP_WIDTH {
            return Err(Error::invalid(
                "contact.jump_width",
                w,
                format!(
                    "must be below {:.4}: the blend region around Q = 1.78 must stay above Q = {:.4}, where Eq. 7 continued below its range turns negative (the regions around 1.78, 21 and 400 then cannot overlap)",
                    MAX_JUMP_WIDTH,
                    EQ7_ZERO
                ),
            ));
        }
        if w > 0.0 && self.law != ContactLawKind::KomvopoulosYe {
            return Err(Error::invalid(
                "contact.jump_width",
                w,
                format!(
                    "blends the force jumps of contact.law = \"komvopoulos-ye\" at Q = 1.78, 21 and 400 only; contact.law = \"{}\" needs 0",
                    self.law.key()
                ),
            ));
        }
        Ok(())
    }

    /// The rules of `[contact]`: positive material factors, and only the combinations of
    /// geometry, deflection sharing, unloading and race memory that the model implements.
    pub(super) fn validate(&self) -> Result<()> {
        positive("contact.yield_stress", self.yield_stress)?;
        positive(
            "contact.large_mean_pressure_ratio",
            self.large_mean_pressure_ratio,
        )?;
        if self.deflection_sharing == DeflectionSharing::Whole
            && self.geometry == ContactGeometry::Groove
        {
            return Err(Error::invalid(
                "contact.deflection_sharing",
                "whole",
                "applies to contact.geometry = \"sphere-on-flat\" only; the groove geometry always solves its inner and outer contacts in series",
            ));
        }
        self.validate_jump_width()?;
        positive("contact.hardness_factor", self.hardness_factor)?;
        positive(
            "contact.limiting_pressure_factor",
            self.limiting_pressure_factor,
        )?;
        if self.unloading && self.deflection_sharing == DeflectionSharing::Whole {
            return Err(Error::invalid(
                "contact.unloading",
                true,
                "is implemented for contact.deflection_sharing = \"split\" only (the unloading history is kept per race contact)",
            ));
        }
        if self.unloading && self.geometry == ContactGeometry::Groove {
            return Err(Error::invalid(
                "contact.unloading",
                true,
                "is implemented for contact.geometry = \"sphere-on-flat\" only",
            ));
        }
        if self.race_memory {
            let rule = if self.geometry == ContactGeometry::Groove {
                Some(("contact.geometry", "groove".to_string(), "contact.race_memory = true needs contact.geometry = \"sphere-on-flat\" (the dent shares the ball's interference between two identical race contacts)"))
            } else if self.deflection_sharing == DeflectionSharing::Whole {
                Some(("contact.deflection_sharing", "whole".to_string(), "contact.race_memory = true needs contact.deflection_sharing = \"split\" (each race's dent reduces that race's contact)"))
            } else if self.unloading {
                Some(("contact.unloading", "true".to_string(), "cannot be combined with contact.race_memory = true: the dent is the race memory's unloading, a per-ball history would count it twice"))
            } else {
                None
            };
            if let Some((field, value, reason)) = rule {
                return Err(Error::invalid(field, value, reason));
            }
            if !(36..=3_600_000).contains(&self.race_cells) {
                return Err(Error::invalid(
                    "contact.race_cells",
                    self.race_cells,
                    "must be between 36 and 3600000 cells per race",
                ));
            }
        }
        Ok(())
    }
}
