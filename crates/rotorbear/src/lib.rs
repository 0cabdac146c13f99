//! # rotorbear
//!
//! Nonlinear dynamics of a rigid rotor on a rolling bearing whose ball–race contacts may leave
//! the elastic range — polymer ("hybrid") ball bearings first.
//!
//! The model is the one of Kalkan & co. (see `shared/reference`): a 2-DOF rigid rotor on a
//! deep-groove ball bearing, massless balls on a rotating cage, Komvopoulos–Ye elastoplastic
//! ball–race contact, unbalance and gravity. Data flows one way:
//! [`case::Case`] (TOML) → [`model::RotorBearing`] → [`solver`] + observers
//! ([`simulate`]) → analyses.
//!
//! ```
//! use rotorbear::{case::Case, simulate};
//! let mut case = Case::builtin("paper-6804").unwrap();
//! case.set("simulation.duration", "0.01").unwrap();
//! let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
//! let report = simulate::run(&case, &mut nothing).unwrap();
//! assert_eq!(report.solver.steps, 300);
//! assert!((report.ball_pass_frequency_hz - 198.6).abs() < 0.1);
//! ```
#![deny(missing_docs)]

pub mod analysis;
pub mod bearing;
pub mod calibrate;
pub mod case;
pub mod contact;
pub mod ensemble;
mod error;
pub mod interrupt;
pub mod model;
pub mod modes;
pub mod orbit;
pub mod simulate;
pub mod solver;
pub mod study;
pub mod sweep;
pub mod tables;
#[cfg(any(test, feature = "test-problems"))]
pub mod test_problems;
pub mod timeseries;

pub use error::{Error, Result};
