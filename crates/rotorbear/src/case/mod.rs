//! Case files: the TOML schema, built-in cases, `KEY=VALUE` overrides and validation.
//!
//! Every quantity is in SI units (m, kg, s, Pa, N·s/m, rad); shaft speed is the one exception,
//! in rpm as the paper gives it. Unknown keys are errors. One module per section of the file
//! (`[bearing]`, `[materials]`, `[rotor]`, `[speed]`, `[contact]`, `[solver]`, `[simulation]`,
//! `[analysis]`), each with the rules of its section; [`Case::validate`] calls them in that
//! order and adds the rules that join two sections.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

mod analysis;
mod bearing;
mod contact;
mod faults;
pub mod keys;
mod materials;
mod overrides;
mod rotor;
mod simulation;
mod solver;
mod speed;

pub use analysis::{Analysis, LyapunovMethod, DEFAULT_FREQUENCY_LINES};
pub use bearing::{Bearing, CageKinematics};
pub use contact::{
    Contact, ContactGeometry, ContactLawKind, DeflectionSharing, EQ7_ZERO, MAX_JUMP_WIDTH,
};
pub use faults::{Defect, DefectProfile, FaultBody, Waviness};
pub use materials::{Material, Materials};
pub use overrides::dotted_keys;
pub use rotor::Rotor;
pub use simulation::Simulation;
pub use solver::{Solver, SolverMethod};
pub use speed::{Speed, SpeedProfile, SpeedRamp};

/// A complete simulation case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name, used in reports and figure titles.
    pub name: String,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// Bearing geometry.
    pub bearing: Bearing,
    /// Ball and race materials.
    pub materials: Materials,
    /// The rigid rotor.
    pub rotor: Rotor,
    /// Shaft speed.
    pub speed: Speed,
    /// Ball–race contact model.
    pub contact: Contact,
    /// Time integration.
    pub solver: Solver,
    /// Run length and initial state.
    pub simulation: Simulation,
    /// Post-processing settings.
    #[serde(default)]
    pub analysis: Analysis,
}

/// `field` must be a finite number.
fn finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "must be a finite number"))
    }
}

/// `field` must be a finite number > 0.
fn positive(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "must be > 0"))
    }
}

/// `field` must be a finite number ≥ 0.
fn non_negative(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "must be ≥ 0"))
    }
}

/// Shortens every line of a parser message to `max` characters, so that a 1 MB line of a
/// damaged file does not flood the terminal.
fn clip_lines(message: &str, max: usize) -> String {
    message
        .lines()
        .map(|l| match l.char_indices().nth(max) {
            Some((cut, _)) => format!("{}…", &l[..cut]),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Names and TOML texts of the built-in cases.
pub const BUILTIN_CASES: &[(&str, &str)] = &[(
    "paper-6804",
    include_str!("../../../../cases/paper-6804.toml"),
)];

impl Case {
    /// The built-in case `name`.
    pub fn builtin(name: &str) -> Result<Case> {
        let (_, text) = BUILTIN_CASES
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| Error::UnknownBuiltin {
                name: name.to_string(),
                known: BUILTIN_CASES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        Case::from_toml(text, &format!("built-in `{name}`"))
    }

    /// Parses a case from TOML text; `source_name` appears in error messages. Not validated.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Case> {
        let mut case: Case = toml::from_str(text).map_err(|e| Error::CaseFormat {
            source_name: source_name.to_string(),
            message: clip_lines(e.to_string().trim_end(), 160),
        })?;
        case.resolve_speed(false);
        Ok(case)
    }

    /// Loads a built-in name or a path to a `.toml` file.
    pub fn load(name_or_path: &str) -> Result<Case> {
        if BUILTIN_CASES.iter().any(|(n, _)| *n == name_or_path) {
            return Case::builtin(name_or_path);
        }
        let path = std::path::Path::new(name_or_path);
        if !path.exists() && !name_or_path.ends_with(".toml") {
            return Case::builtin(name_or_path);
        }
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: name_or_path.to_string(),
            source,
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let before = &e.as_bytes()[..at];
            let line = before.iter().filter(|b| **b == b'\n').count() + 1;
            let column = at - before.iter().rposition(|b| *b == b'\n').map_or(0, |p| p + 1) + 1;
            Error::CaseFormat {
                source_name: name_or_path.to_string(),
                message: format!(
                    "not UTF-8 text: invalid byte 0x{:02x} at line {line}, column {column} (byte {at}); TOML case files are UTF-8",
                    e.as_bytes()[at]
                ),
            }
        })?;
        Case::from_toml(&text, name_or_path)
    }

    /// The case as TOML text (every field, defaults resolved).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a case always serialises")
    }
}

impl Case {
    /// Checks every rule of the model; the first broken rule is returned as
    /// [`Error::InvalidCase`] naming the field, the value and the rule.
    pub fn validate(&self) -> Result<()> {
        self.bearing.validate()?;
        if self.bearing.has_faults() {
            if self.contact.unloading {
                return Err(Error::invalid(
                    "contact.unloading",
                    true,
                    "is not implemented with bearing.defects or bearing.waviness",
                ));
            }
            if self.contact.race_memory {
                return Err(Error::invalid(
                    "contact.race_memory",
                    true,
                    "is not implemented with bearing.defects or bearing.waviness",
                ));
            }
        }
        self.materials.validate()?;
        self.rotor.validate()?;
        self.speed.validate(self.simulation.duration)?;
        if self.speed.profile == SpeedProfile::Ramp {
            if self.bearing.has_faults() {
                return Err(Error::invalid(
                "speed.profile",
                "ramp",
                "is not implemented with bearing.defects or bearing.waviness (their angles are built for a constant speed); remove them or use speed.profile = \"constant\"",
            ));
            }
            if self.contact.race_memory {
                return Err(Error::invalid(
                "speed.profile",
                "ramp",
                "is not implemented with contact.race_memory = true (the races' dent cells advance at a constant speed)",
            ));
            }
        }
        self.contact.validate()?;
        self.solver.validate()?;
        self.simulation.validate(self.solver.dt)?;
        self.analysis
            .validate(self.speed.rpm, self.simulation.duration, self.solver.dt)
    }
}

#[cfg(test)]
mod tests;
