//! Periodic orbits of the rotor–bearing model: which cases have one, and the model as a
//! [`PeriodicFamily`].
//!
//! The rotor's right-hand side depends on time through the unbalance (period 1/1X) and the ball
//! angles θ_j = ω_c t + 2π(j−1)/n, whose pattern repeats after one ball passage, 1/BPF (the
//! balls are identical). A periodic orbit needs one common period:
//!
//! * a balanced rotor (`rotor.unbalance_eccentricity = 0`): T = 1/BPF, the classic
//!   varying-compliance problem (Sunnersjö, *J. Sound Vib.* 58 (1978) 363);
//! * `bearing.cage_kinematics = "gamma-zero"` (ω_c = ω/2, BPF/1X = n/2): T = 1/1X for an even
//!   ball count, 2/1X for an odd one.
//!
//! Any other unbalanced case has two incommensurate frequencies (a torus, not an orbit), and
//! speed ramps, bearing faults and contact histories (unloading, race memory) break the
//! periodicity or the state: such cases are refused with the reason ([`NoPeriodicOrbit`]).

use super::{FamilyError, PeriodicFamily};
use crate::bearing::Kinematics;
use crate::case::{CageKinematics, Case};
use crate::model::RotorBearing;
use thiserror::Error;

/// Why a case has no periodic forcing (or no state that a periodic orbit could describe).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum NoPeriodicOrbit {
    /// Unbalance at 1X and ball passage at BPF with an irrational ratio (pitch-diameter cage
    /// kinematics): the steady response is a torus.
    #[error(
        "unbalance (1X = {shaft_hz:.4} Hz) and ball passage (BPF = {ball_pass_hz:.4} Hz) are incommensurate: set rotor.unbalance_eccentricity = 0 or bearing.cage_kinematics = \"gamma-zero\""
    )]
    Incommensurate {
        /// Shaft frequency 1X (Hz).
        shaft_hz: f64,
        /// Ball-pass frequency (Hz).
        ball_pass_hz: f64,
    },
    /// The shaft speed is zero: nothing forces the rotor periodically.
    #[error("speed.rpm = 0: the forcing has no period (the rotor has a static equilibrium)")]
    Stationary,
    /// `speed.profile = "ramp"`: the forcing frequency changes with time.
    #[error("a speed ramp changes the forcing frequency: no periodic orbit")]
    SpeedRamp,
    /// Defects or waviness add their own frequencies.
    #[error("bearing.defects / bearing.waviness add their own frequencies: no common period")]
    BearingFaults,
    /// Unloading histories or race memory make the force depend on the past, not on the state.
    #[error("contact.unloading / contact.race_memory keep a history outside the state")]
    ContactHistory,
}

/// The forcing period (s) of a case, or why it has none (see the module docs).
pub fn forcing_period(case: &Case) -> Result<f64, NoPeriodicOrbit> {
    if case.speed_ramp().is_some() {
        return Err(NoPeriodicOrbit::SpeedRamp);
    }
    if case.bearing.has_faults() {
        return Err(NoPeriodicOrbit::BearingFaults);
    }
    if case.contact.unloading || case.contact.race_memory {
        return Err(NoPeriodicOrbit::ContactHistory);
    }
    let k = Kinematics::new(&case.bearing, case.speed.rpm);
    if k.shaft_speed == 0.0 {
        return Err(NoPeriodicOrbit::Stationary);
    }
    if case.rotor.unbalance_eccentricity == 0.0 {
        return Ok(1.0 / k.ball_pass_frequency());
    }
    match case.bearing.cage_kinematics {
        CageKinematics::GammaZero => {
            let revolutions = if k.ball_count.is_multiple_of(2) {
                1.0
            } else {
                2.0
            };
            Ok(revolutions / k.shaft_frequency())
        }
        CageKinematics::PitchDiameter => Err(NoPeriodicOrbit::Incommensurate {
            shaft_hz: k.shaft_frequency(),
            ball_pass_hz: k.ball_pass_frequency(),
        }),
    }
}

/// The rotor model of a case as a [`PeriodicFamily`]: with a key, the case with that numeric
/// key set to each parameter value (`speed.rpm`, `rotor.mass`, `rotor.damping`,
/// `bearing.clearance`, `contact.yield_stress`, …); without one, the case itself at every value.
/// The model is rebuilt (and the case validated) at every value.
#[derive(Debug, Clone)]
pub struct RotorFamily {
    case: Case,
    key: Option<String>,
}

impl RotorFamily {
    /// The case itself at every parameter value, refused when it has no periodic orbit or does
    /// not build a model.
    pub fn fixed(case: &Case) -> Result<Self, FamilyError> {
        forcing_period(case)?;
        RotorBearing::from_case(case)?;
        Ok(RotorFamily {
            case: case.clone(),
            key: None,
        })
    }

    /// The case with `key` set to the parameter; checked at `at` (a value in the range of
    /// interest): refused when the key is not numeric, or the case there has no periodic orbit.
    pub fn along(case: &Case, key: &str, at: f64) -> Result<Self, FamilyError> {
        let family = RotorFamily {
            case: case.clone(),
            key: Some(key.to_string()),
        };
        let there = family.case_at(at)?;
        forcing_period(&there)?;
        RotorBearing::from_case(&there)?;
        Ok(family)
    }

    /// The case at parameter value `parameter`.
    pub fn case_at(&self, parameter: f64) -> Result<Case, FamilyError> {
        let mut case = self.case.clone();
        if let Some(key) = &self.key {
            // `{}` of an f64 is its shortest round-trip decimal: the case holds `parameter`.
            case.set(key, &format!("{parameter}"))?;
        }
        Ok(case)
    }
}

impl PeriodicFamily<4> for RotorFamily {
    type System = RotorBearing;
    fn system(&self, parameter: f64) -> Result<RotorBearing, FamilyError> {
        Ok(RotorBearing::from_case(&self.case_at(parameter)?)?)
    }
    fn period(&self, parameter: f64) -> Result<f64, FamilyError> {
        Ok(forcing_period(&self.case_at(parameter)?)?)
    }
}
