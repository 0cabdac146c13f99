//! Time integrators behind one trait.
//!
//! [`Integrator::integrate`] advances an [`OdeSystem`] and hands every accepted step to a
//! [`StepSink`] as a [`StepView`]: both end points, their derivatives, and an interpolant over
//! the step (cubic Hermite for RK4, the fourth-order continuous extension for DOPRI5).
//! [`Sampler`] turns steps into samples on a uniform time grid; [`locate_crossing`] finds
//! hyperplane crossings on the interpolant.

// Index loops over several fixed-size state arrays read more clearly than zipped iterators.
#![allow(clippy::needless_range_loop)]

mod dopri5;
mod illinois;
mod rk4;
mod variational;

pub use dopri5::Dopri5;
pub(crate) use illinois::Illinois;
pub use rk4::Rk4;
pub(crate) use variational::{mat_vec, rhs_jacobian_fn, second_order_jacobian};
pub use variational::{TangentRk4, Variational};

/// A first-order system `dy/dt = f(t, y)` with a fixed state dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// Why the right-hand side could not be evaluated.
    type Fault: std::fmt::Debug;

    /// Writes `f(t, y)` into `dydt`.
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) -> Result<(), Self::Fault>;

    /// Announces that the following calls fall on the grid `t0 + k·half_step` (fixed-step
    /// integrators), so a system may advance time-periodic terms by rotation instead of
    /// evaluating trigonometric functions. The default ignores it.
    fn set_time_grid(&mut self, _t0: f64, _half_step: f64) {}

    /// [`OdeSystem::set_time_grid`], then whatever the system keeps of the grid (rotated
    /// phases) where a classical RK4 walk of step `2·half_step` from `t0` leaves it at grid
    /// point `index` (time `t0 + (index/2)·h`), so an integration resumed there from a walk's
    /// state repeats the walk's evaluations bit for bit. The default (a system that keeps
    /// nothing of the grid) only declares it.
    fn set_time_grid_walked(&mut self, t0: f64, half_step: f64, _index: u64) {
        self.set_time_grid(t0, half_step);
    }

    /// Called once per accepted step, right after the right-hand side was evaluated at the
    /// step's end, so a system with history (contact unloading) advances it only on accepted
    /// states and every stage of a step sees the same history. The default does nothing.
    fn commit_step(&mut self) -> Result<(), Self::Fault> {
        Ok(())
    }

    /// Number of switching functions: scalar functions `s_i(t, y)` whose level crossings
    /// separate the smooth pieces of the right-hand side (a contact closing, a contact law
    /// changing branch). 0, the default, declares the right-hand side smooth; [`Dopri5`] then
    /// locates nothing. See [`Dopri5`] for how the crossings are used.
    fn switch_count(&self) -> usize {
        0
    }

    /// Writes into `bands[i]` the smooth piece of switching function `i` at `(t, y)`: the number
    /// of its levels that `s_i(t, y)` exceeds (strictly), so that the piece is constant exactly
    /// while the right-hand side stays on one smooth branch.
    fn switch_bands(&mut self, _t: f64, _y: &[f64; N], _bands: &mut [u8]) {}

    /// `s_i(t, y) − L_i[level]`: the signed distance of switching function `i` from its level
    /// number `level` (0-based, increasing); the band rises past the level where this turns
    /// positive.
    fn switch_distance(&mut self, _i: usize, _level: u8, _t: f64, _y: &[f64; N]) -> f64 {
        0.0
    }

    /// The earliest time `τ ∈ (0, h]` after `t` at which a second-order Taylor model of the
    /// switching functions from `(t, y, dydt)` reaches a level, if any (a guess that lets an
    /// adaptive integrator aim its step at the switch instead of stepping over it).
    fn predict_switch(&mut self, _t: f64, _y: &[f64; N], _dydt: &[f64; N], _h: f64) -> Option<f64> {
        None
    }
}

/// How a step was interpolated.
#[derive(Debug, Clone, Copy)]
pub enum Interpolant<const N: usize> {
    /// Cubic Hermite from the end values and derivatives (third order).
    Hermite,
    /// Hairer's continuous extension of DOPRI5 (fourth order): coefficients `rcont1..5`.
    Dopri5([[f64; N]; 5]),
}

/// One accepted step.
#[derive(Debug, Clone, Copy)]
pub struct StepView<const N: usize> {
    /// Start time (s).
    pub t0: f64,
    /// State at `t0`.
    pub y0: [f64; N],
    /// `f(t0, y0)`.
    pub f0: [f64; N],
    /// End time (s).
    pub t1: f64,
    /// State at `t1`.
    pub y1: [f64; N],
    /// `f(t1, y1)`; the system's last right-hand-side call was at `(t1, y1)`.
    pub f1: [f64; N],
    /// Interpolant over `[t0, t1]`.
    pub interpolant: Interpolant<N>,
}

impl<const N: usize> StepView<N> {
    /// State at `t ∈ [t0, t1]` from the step's interpolant.
    #[allow(clippy::needless_range_loop)] // one index across four arrays reads as the formula
    pub fn interpolate(&self, t: f64) -> [f64; N] {
        let h = self.t1 - self.t0;
        let s = if h > 0.0 { (t - self.t0) / h } else { 1.0 };
        let mut out = [0.0; N];
        match &self.interpolant {
            Interpolant::Hermite => {
                let (h00, h10, h01, h11) = hermite_basis(s);
                for i in 0..N {
                    out[i] = h00 * self.y0[i]
                        + h10 * h * self.f0[i]
                        + h01 * self.y1[i]
                        + h11 * h * self.f1[i];
                }
            }
            Interpolant::Dopri5(r) => {
                let s1 = 1.0 - s;
                for i in 0..N {
                    out[i] =
                        r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
                }
            }
        }
        out
    }
}

/// Cubic Hermite basis functions (h00, h10, h01, h11) at `s ∈ [0, 1]`.
#[inline]
pub fn hermite_basis(s: f64) -> (f64, f64, f64, f64) {
    let s2 = s * s;
    let s3 = s2 * s;
    (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    )
}

/// Counts of what an integration did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations made by the integrator (samples add their own).
    pub rhs_evaluations: u64,
    /// Switches located and restarted at (adaptive methods with switching functions, see
    /// [`OdeSystem::switch_count`]).
    #[serde(default)]
    pub events: u64,
}

/// Why an integration stopped early.
#[derive(Debug)]
pub enum SolveError<F> {
    /// The right-hand side failed at time `time`.
    Rhs {
        /// Time of the failing call (s).
        time: f64,
        /// The system's fault.
        fault: F,
    },
    /// The state became NaN or infinite.
    NonFinite {
        /// Time (s).
        time: f64,
    },
    /// The adaptive controller shrank the step below its minimum.
    StepSizeUnderflow {
        /// Time (s).
        time: f64,
        /// Step (s).
        step: f64,
    },
    /// The adaptive integrator used up its step budget before the end time.
    StepBudget {
        /// Time reached (s).
        time: f64,
        /// The step size it was trying (s).
        step: f64,
        /// Steps taken, accepted, rejected and restarts at switches (the budget).
        steps: u64,
    },
    /// The sink asked to stop with an error.
    Sink(crate::Error),
}

/// A library error (an interrupt request, [`crate::interrupt`]) stops the integration as a
/// sink's error does.
impl<F> From<crate::Error> for SolveError<F> {
    fn from(e: crate::Error) -> Self {
        SolveError::Sink(e)
    }
}

/// Receives the accepted steps of an integration.
///
/// Both methods default to doing nothing, so a sink states only what it uses: `impl StepSink<N,
/// S> for Discard {}` keeps nothing (the integrator's final state is the answer).
pub trait StepSink<const N: usize, S: OdeSystem<N>> {
    /// Called once with the initial point and `f(t0, y0)` (the system's last call). The default
    /// does nothing.
    fn start(
        &mut self,
        _sys: &mut S,
        _t0: f64,
        _y0: &[f64; N],
        _f0: &[f64; N],
    ) -> Result<(), SolveError<S::Fault>> {
        Ok(())
    }

    /// Called after each accepted step. The default does nothing.
    fn step(&mut self, _sys: &mut S, _step: &StepView<N>) -> Result<(), SolveError<S::Fault>> {
        Ok(())
    }
}

/// Writes the signature of [`Integrator::integrate`] around a body, inside an
/// `impl<const N: usize> Integrator<N> for …` block: `integrate_fn!(self, sys, t0, y0, t_end,
/// sink { … })` (`self` and the argument names come from the caller, so the body can use them).
macro_rules! integrate_fn {
    ($this:ident, $sys:ident, $t0:ident, $y0:ident, $t_end:ident, $sink:ident $body:block) => {
        fn integrate<S: OdeSystem<N>, K: StepSink<N, S>>(
            &mut $this,
            $sys: &mut S,
            $t0: f64,
            $y0: [f64; N],
            $t_end: f64,
            $sink: &mut K,
        ) -> Result<([f64; N], SolverStats), SolveError<S::Fault>> $body
    };
}
use integrate_fn;

/// A time integrator.
pub trait Integrator<const N: usize> {
    /// Integrates `sys` from `(t0, y0)` to `t_end`, handing each accepted step to `sink`;
    /// returns the final state.
    fn integrate<S: OdeSystem<N>, K: StepSink<N, S>>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: [f64; N],
        t_end: f64,
        sink: &mut K,
    ) -> Result<([f64; N], SolverStats), SolveError<S::Fault>>;
}

/// Turns steps into samples on the uniform grid `t0 + k·interval`, k = 0, 1, …
///
/// A grid point that coincides with a step end uses that step's end values (no extra work);
/// others are interpolated and get a fresh `f(t, y)` call, so the system's diagnostics (e.g.
/// contact regimes) always belong to the sample handed out.
pub struct Sampler<C> {
    t0: f64,
    interval: f64,
    next_index: u64,
    callback: C,
}

impl<C> Sampler<C> {
    /// A sampler with grid spacing `interval` (s) starting at `t0`.
    pub fn new(t0: f64, interval: f64, callback: C) -> Self {
        Sampler {
            t0,
            interval,
            next_index: 0,
            callback,
        }
    }

    /// Number of samples handed out.
    pub fn samples(&self) -> u64 {
        self.next_index
    }

    /// The wrapped callback.
    pub fn into_inner(self) -> C {
        self.callback
    }

    fn grid_time(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.interval
    }
}

/// Callback type of [`Sampler`]: `(system, index, t, y, f(t, y))`.
pub trait SampleFn<const N: usize, S: OdeSystem<N>> {
    /// Handles one sample.
    fn sample(
        &mut self,
        sys: &S,
        index: u64,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
    ) -> crate::Result<()>;
}

impl<const N: usize, S: OdeSystem<N>, F> SampleFn<N, S> for F
where
    F: FnMut(&S, u64, f64, &[f64; N], &[f64; N]) -> crate::Result<()>,
{
    fn sample(
        &mut self,
        sys: &S,
        index: u64,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
    ) -> crate::Result<()> {
        self(sys, index, t, y, dydt)
    }
}

impl<const N: usize, S: OdeSystem<N>, C: SampleFn<N, S>> StepSink<N, S> for Sampler<C> {
    fn start(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        f0: &[f64; N],
    ) -> Result<(), SolveError<S::Fault>> {
        self.callback
            .sample(sys, 0, t0, y0, f0)
            .map_err(SolveError::Sink)?;
        self.next_index = 1;
        Ok(())
    }

    fn step(&mut self, sys: &mut S, step: &StepView<N>) -> Result<(), SolveError<S::Fault>> {
        let tol = 1e-9 * self.interval;
        // True once an interpolated sample has moved the system's diagnostics off (t1, y1).
        let mut moved = false;
        loop {
            let k = self.next_index;
            let t = self.grid_time(k);
            if t > step.t1 + tol {
                return Ok(());
            }
            if (t - step.t1).abs() <= tol {
                if moved {
                    let mut g = [0.0; N];
                    sys.rhs(step.t1, &step.y1, &mut g)
                        .map_err(|fault| SolveError::Rhs {
                            time: step.t1,
                            fault,
                        })?;
                }
                self.callback
                    .sample(sys, k, step.t1, &step.y1, &step.f1)
                    .map_err(SolveError::Sink)?;
            } else {
                let y = step.interpolate(t);
                let mut f = [0.0; N];
                sys.rhs(t, &y, &mut f)
                    .map_err(|fault| SolveError::Rhs { time: t, fault })?;
                moved = true;
                self.callback
                    .sample(sys, k, t, &y, &f)
                    .map_err(SolveError::Sink)?;
            }
            self.next_index += 1;
        }
    }
}

/// Locates the first crossing of `g(t, y) = 0` inside a step, in the direction `rising`
/// (g goes from negative to non-negative) or falling, by Illinois iteration on the step's
/// interpolant. `g0`, `g1` are g at the step ends. Returns the time and state.
pub fn locate_crossing<const N: usize>(
    step: &StepView<N>,
    g: impl Fn(f64, &[f64; N]) -> f64,
    rising: bool,
) -> Option<(f64, [f64; N])> {
    let sign = if rising { 1.0 } else { -1.0 };
    let (g0, g1) = (sign * g(step.t0, &step.y0), sign * g(step.t1, &step.y1));
    if !(g0 < 0.0 && g1 >= 0.0) {
        return None;
    }
    let mut bracket = Illinois::new(step.t0, g0, step.t1, g1);
    let tol = 1e-14 * (step.t1 - step.t0).abs().max(f64::MIN_POSITIVE)
        + 4.0 * f64::EPSILON * step.t1.abs();
    for _ in 0..100 {
        let t = bracket.secant();
        let y = step.interpolate(t);
        let gt = sign * g(t, &y);
        bracket.shrink(t, gt, gt < 0.0);
        if bracket.b - bracket.a <= tol || gt == 0.0 {
            break;
        }
    }
    Some((bracket.b, step.interpolate(bracket.b)))
}

#[cfg(test)]
mod tests;
