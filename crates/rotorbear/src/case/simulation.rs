//! `[simulation]`: the run length and the initial state, and their rules.

use super::{finite, positive};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Run length and initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time (s).
    pub duration: f64,
    /// Initial state [x (m), ẋ (m/s), y (m), ẏ (m/s)].
    pub initial_state: [f64; 4],
}

impl Simulation {
    /// The rules of `[simulation]`: a positive duration of at least one and at most 10¹⁰
    /// solver steps of `solver_dt` (s), a finite initial state.
    pub(super) fn validate(&self, solver_dt: f64) -> Result<()> {
        positive("simulation.duration", self.duration)?;
        if solver_dt > self.duration {
            return Err(Error::invalid(
                "solver.dt",
                solver_dt,
                format!("must not exceed simulation.duration = {}", self.duration),
            ));
        }
        let steps = self.duration / solver_dt;
        if steps > 1e10 {
            return Err(Error::invalid(
                "solver.dt",
                solver_dt,
                format!("gives {steps:.3e} steps; at most 1e10 are allowed"),
            ));
        }
        for (i, v) in self.initial_state.iter().enumerate() {
            finite(&format!("simulation.initial_state[{i}]"), *v)?;
        }
        Ok(())
    }
}
