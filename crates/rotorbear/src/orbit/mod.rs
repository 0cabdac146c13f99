//! Periodic orbits of periodically forced systems and their stability (issue 33).
//!
//! A system `ẏ = f(t, y)` forced with period T has periodic orbits where the stroboscopic
//! (Poincaré) map `P(x₀) = φ_{nT}(x₀)` has a fixed point. [`shooting`] finds one by Newton's
//! method on `P(x₀) − x₀ = 0`, with the monodromy matrix `M = ∂φ_{nT}/∂x₀` integrated along by
//! the variational equations ([`crate::solver::TangentRk4`], saltations included), and gives
//! its Floquet multipliers (the eigenvalues of M, [`linalg::eigenvalues`]): the orbit is
//! asymptotically stable iff all |μ| < 1 (Floquet theory; Seydel, *Practical Bifurcation and
//! Stability Analysis*, 3rd ed., 2010, §7.1–7.2). A forced system has no trivial multiplier +1.
//!
//! [`continuation`] follows the orbit in a parameter by pseudo-arclength continuation and
//! locates folds, period doublings and Neimark–Sacker points on the way; [`curve`] follows a
//! fold or period-doubling point in two parameters. [`problems`] holds the small forced
//! systems with known answers that the tests check all this against.

mod arclength;
pub mod continuation;
pub mod curve;
pub mod linalg;
pub mod problems;
pub mod rotor;
pub mod shooting;
pub mod summary;

#[cfg(test)]
mod tests;

pub use continuation::{
    continue_orbit, switch_to_doubled, Bifurcation, Branch, BranchPoint, ContinuationSettings, Stop,
};
pub use curve::{continue_curve, Curve, CurveKind, CurvePoint, CurveSettings};
pub use linalg::Complex;
pub use rotor::{forcing_period, NoPeriodicOrbit, RotorFamily};
pub use shooting::{brute_force, monodromy, shoot, waveform, PeriodicOrbit, ShootingSettings};

use crate::solver::Variational;
use thiserror::Error;

/// A one-parameter family of periodically forced systems: the system and its forcing period at
/// each value of the parameter λ.
pub trait PeriodicFamily<const N: usize> {
    /// The system at one parameter value.
    type System: Variational<N>;

    /// The system at parameter value `parameter`.
    fn system(&self, parameter: f64) -> Result<Self::System, FamilyError>;

    /// The forcing period T (s) at `parameter`: `f(t + T, y) = f(t, y)` for all t, y.
    fn period(&self, parameter: f64) -> Result<f64, FamilyError>;
}

/// Why a family has no system or no period at a parameter value.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FamilyError {
    /// The case at that value does not build a model (a broken rule, an unknown key).
    #[error(transparent)]
    Model(#[from] crate::Error),
    /// The case at that value has no periodic forcing.
    #[error(transparent)]
    NoPeriodicOrbit(#[from] rotor::NoPeriodicOrbit),
}

/// A [`PeriodicFamily`] from two closures: `system(λ)` and `period(λ)`.
#[derive(Debug, Clone, Copy)]
pub struct FnFamily<S, P> {
    /// Builds the system at a parameter value.
    pub system: S,
    /// The forcing period (s) at a parameter value.
    pub period: P,
}

impl<const N: usize, V, S, P> PeriodicFamily<N> for FnFamily<S, P>
where
    V: Variational<N>,
    S: Fn(f64) -> V,
    P: Fn(f64) -> f64,
{
    type System = V;
    fn system(&self, parameter: f64) -> Result<V, FamilyError> {
        Ok((self.system)(parameter))
    }
    fn period(&self, parameter: f64) -> Result<f64, FamilyError> {
        Ok((self.period)(parameter))
    }
}

/// Why a periodic orbit could not be computed; `F` is the system's right-hand-side fault.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum OrbitError<F> {
    /// Newton's method on `φ_{nT}(x₀) − x₀ = 0` did not reach the tolerance.
    #[error(
        "Newton did not converge at parameter {parameter}: scaled residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    NewtonNotConverged {
        /// The parameter value.
        parameter: f64,
        /// Newton iterations made.
        iterations: usize,
        /// The last scaled residual max_i |φ_i − x_i| / scale_i.
        residual: f64,
        /// The tolerance it had to reach.
        tolerance: f64,
    },
    /// The Newton matrix (`M − I`, or the bordered continuation matrix) is singular.
    #[error("singular Newton matrix at parameter {parameter} (iteration {iteration})")]
    SingularNewtonMatrix {
        /// The parameter value.
        parameter: f64,
        /// The Newton iteration (0-based).
        iteration: usize,
    },
    /// The state or a deviation vector (a column of the monodromy matrix) became NaN or infinite.
    #[error("non-finite state or monodromy at parameter {parameter}, t = {time:.6e} s")]
    NonFiniteMonodromy {
        /// The parameter value.
        parameter: f64,
        /// The time of the step that produced it (s).
        time: f64,
    },
    /// The system's right-hand side failed.
    #[error("right-hand side failed at parameter {parameter}, t = {time:.6e} s: {fault:?}")]
    Rhs {
        /// The parameter value.
        parameter: f64,
        /// Time of the failing call (s).
        time: f64,
        /// The system's fault.
        fault: F,
    },
    /// The family has no system or period at this parameter value.
    #[error("no orbit problem at parameter {parameter}: {source}")]
    Family {
        /// The parameter value.
        parameter: f64,
        /// Why.
        source: FamilyError,
    },
    /// The Floquet multipliers could not be computed.
    #[error("Floquet multipliers at parameter {parameter}: {source}")]
    Multipliers {
        /// The parameter value.
        parameter: f64,
        /// The eigenvalue routine's error.
        source: linalg::EigenError,
    },
}
