//! `[solver]`: the time integrator, its step and tolerances, and their rules.

use super::{positive, Case};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Integrator selection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverMethod {
    /// Classical fixed-step RK4 (the paper's method).
    Rk4,
    /// Adaptive Dormand–Prince 5(4).
    Dopri5,
}

/// Time integration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    /// Method.
    pub method: SolverMethod,
    /// RK4 step (s); for adaptive methods, the output sampling interval.
    pub dt: f64,
    /// Relative tolerance (adaptive only).
    #[serde(default = "default_rtol")]
    pub tolerance: f64,
    /// Absolute tolerance (adaptive only), in state units (m, m/s).
    #[serde(default = "default_atol")]
    pub absolute_tolerance: f64,
    /// Largest adaptive step (s).
    #[serde(default = "default_max_step")]
    pub max_step: f64,
    /// Most steps (accepted, rejected, restarts at switches) one adaptive integration may take
    /// (count); the run then stops with an error naming the time and the step size. 0 (the
    /// default) allows 100 × `simulation.duration` / `max_step`, at least 10⁵ (see
    /// [`Case::step_budget`]).
    #[serde(default)]
    pub max_steps: u64,
}

impl Case {
    /// The DOPRI5 step budget of an integration over `duration` (s): `solver.max_steps`, or
    /// when that is 0, `max(10⁵, 100 · duration / solver.max_step)` — a hundred times the
    /// fewest steps `solver.max_step` allows, so only a case whose steps collapse reaches it.
    pub fn step_budget(&self, duration: f64) -> u64 {
        if self.solver.max_steps > 0 {
            return self.solver.max_steps;
        }
        let auto = 100.0 * duration / self.solver.max_step;
        if auto.is_finite() {
            (auto.ceil() as u64).max(100_000)
        } else {
            u64::MAX
        }
    }
}

fn default_rtol() -> f64 {
    1e-8
}
fn default_atol() -> f64 {
    1e-14
}
fn default_max_step() -> f64 {
    1e-4
}

impl Solver {
    /// The rules of `[solver]`: a positive step, tolerances and largest step, a relative
    /// tolerance below 1.
    pub(super) fn validate(&self) -> Result<()> {
        positive("solver.dt", self.dt)?;
        positive("solver.tolerance", self.tolerance)?;
        if self.tolerance >= 1.0 {
            return Err(Error::invalid(
                "solver.tolerance",
                self.tolerance,
                "a relative tolerance must be < 1",
            ));
        }
        positive("solver.absolute_tolerance", self.absolute_tolerance)?;
        positive("solver.max_step", self.max_step)?;
        Ok(())
    }
}
