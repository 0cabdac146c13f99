//! `[rotor]`: the rigid rotor's mass, damping, unbalance and gravity, and their rules.

use super::{finite, non_negative, positive};
use crate::Result;
use serde::{Deserialize, Serialize};

/// The rigid rotor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Rotor mass M (kg).
    pub mass: f64,
    /// Viscous damping c (N·s/m), both axes.
    #[serde(default)]
    pub damping: f64,
    /// Unbalance eccentricity e_u (m).
    pub unbalance_eccentricity: f64,
    /// Gravitational acceleration g along +x (m/s²).
    pub gravity: f64,
}

impl Rotor {
    /// The rules of `[rotor]`: a positive mass, non-negative damping and unbalance, a finite
    /// gravity.
    pub(super) fn validate(&self) -> Result<()> {
        positive("rotor.mass", self.mass)?;
        non_negative("rotor.damping", self.damping)?;
        non_negative("rotor.unbalance_eccentricity", self.unbalance_eccentricity)?;
        finite("rotor.gravity", self.gravity)
    }
}
