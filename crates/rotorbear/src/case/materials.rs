//! `[materials]`: the elastic properties of the balls and the races, and their rules.

use super::{finite, positive};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Elastic properties of one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
}

/// Ball and race materials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Materials {
    /// Ball material (E_1, ν_1).
    pub ball: Material,
    /// Race material (E_2, ν_2).
    pub race: Material,
}

impl Materials {
    /// The rules of `[materials]`: a positive Young's modulus and a Poisson's ratio in
    /// [0, 0.5) for each body.
    pub(super) fn validate(&self) -> Result<()> {
        for (f, m) in [
            ("materials.ball", &self.ball),
            ("materials.race", &self.race),
        ] {
            positive(&format!("{f}.youngs_modulus"), m.youngs_modulus)?;
            finite(&format!("{f}.poisson_ratio"), m.poisson_ratio)?;
            if !(0.0..0.5).contains(&m.poisson_ratio) {
                return Err(Error::invalid(
                    &format!("{f}.poisson_ratio"),
                    m.poisson_ratio,
                    "must lie in [0, 0.5)",
                ));
            }
        }
        Ok(())
    }
}
