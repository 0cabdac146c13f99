//! Single shooting: a periodic orbit of a forced system as a fixed point of its stroboscopic map.
//!
//! Newton's method on `H(x₀) = φ_{nT}(x₀) − x₀ = 0` with the exact derivative of the discrete
//! flow, `∂H/∂x₀ = M − I`, where the monodromy matrix M comes from integrating the variational
//! equations alongside the state (N deviation vectors started at the unit vectors, with the
//! system's saltations at its discontinuities; Seydel 2010, §7.3; Leine & Nijmeijer 2004, §7.2).
//! The integrator is fixed-step RK4 started at t = 0 (the forcing's phase origin), so the map is
//! a smooth function of x₀ for a smooth system and Newton converges quadratically.

use super::linalg::{self, Complex};
use super::{OrbitError, PeriodicFamily};
use crate::solver::{OdeSystem, SolveError, TangentRk4, Variational};

/// How a periodic orbit is shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings<const N: usize> {
    /// RK4 steps per forcing period.
    pub steps_per_period: u64,
    /// Forcing periods per orbit: 1 for a period-1 orbit, 2 for period-2, ….
    pub periods: u32,
    /// Newton stops when max_i |φ_i(x₀) − x₀,i| / `scale`_i is at most this.
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Typical size of each state component (its unit): residuals and continuation steps are
    /// measured in these units.
    pub scale: [f64; N],
}

impl<const N: usize> ShootingSettings<N> {
    /// `steps_per_period` RK4 steps per period, period 1, tolerance 1e-10, 20 iterations, unit
    /// scales.
    pub fn new(steps_per_period: u64) -> Self {
        ShootingSettings {
            steps_per_period,
            periods: 1,
            tolerance: 1e-10,
            max_iterations: 20,
            scale: [1.0; N],
        }
    }

    /// The same settings for `periods` forcing periods per orbit.
    pub fn with_periods(self, periods: u32) -> Self {
        ShootingSettings { periods, ..self }
    }

    pub(crate) fn scaled_norm(&self, r: &[f64; N]) -> f64 {
        r.iter()
            .zip(&self.scale)
            .map(|(v, s)| (v / s).abs())
            .fold(0.0, f64::max)
    }
}

/// A periodic orbit and its stability.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit<const N: usize> {
    /// The parameter value.
    pub parameter: f64,
    /// The orbit's period n·T (s).
    pub period: f64,
    /// Forcing periods n per orbit.
    pub periods: u32,
    /// The state x₀ at t = 0 (and at every multiple of the orbit's period).
    pub state: [f64; N],
    /// Monodromy matrix ∂φ_{nT}/∂x₀ at `state`: `monodromy[i][j] = ∂φ_i/∂x₀,j`.
    pub monodromy: [[f64; N]; N],
    /// Floquet multipliers (eigenvalues of `monodromy`) by decreasing modulus.
    pub multipliers: Vec<Complex>,
    /// Whether every multiplier lies strictly inside the unit circle.
    pub stable: bool,
    /// Newton iterations used (0 when the guess already met the tolerance).
    pub iterations: usize,
    /// Final scaled residual.
    pub residual: f64,
}

impl<const N: usize> PeriodicOrbit<N> {
    /// The orbit from a state and its monodromy matrix (computes the multipliers).
    pub(crate) fn from_parts<F>(
        parameter: f64,
        period: f64,
        periods: u32,
        state: [f64; N],
        monodromy: [[f64; N]; N],
        (iterations, residual): (usize, f64),
    ) -> Result<Self, OrbitError<F>> {
        let multipliers = linalg::eigenvalues(&monodromy)
            .map_err(|source| OrbitError::Multipliers { parameter, source })?;
        let stable = multipliers.iter().all(|m| m.modulus() < 1.0);
        Ok(PeriodicOrbit {
            parameter,
            period,
            periods,
            state,
            monodromy,
            multipliers,
            stable,
            iterations,
            residual,
        })
    }
}

/// The end state of `x0` after the orbit's n·T and its monodromy matrix.
pub type FlowEnd<const N: usize> = ([f64; N], [[f64; N]; N]);

/// The end state and `K` deviation vectors (columns of the monodromy when `K = N`).
pub(crate) type FlowEndK<const N: usize, const K: usize> = ([f64; N], [[f64; N]; K]);

/// The fault type of a family's systems.
pub(crate) type FaultOf<const N: usize, F> =
    <<F as PeriodicFamily<N>>::System as OdeSystem<N>>::Fault;

fn solve_error<F>(parameter: f64, e: SolveError<F>) -> OrbitError<F> {
    match e {
        SolveError::Rhs { time, fault } => OrbitError::Rhs {
            parameter,
            time,
            fault,
        },
        SolveError::NonFinite { time } => OrbitError::NonFiniteMonodromy { parameter, time },
        SolveError::StepSizeUnderflow { .. }
        | SolveError::StepBudget { .. }
        | SolveError::Sink(_) => {
            unreachable!("fixed-step TangentRk4 without a sink reports only Rhs and NonFinite")
        }
    }
}

/// `φ_{nT}(x0)` at `parameter` and, with `K = N`, the monodromy matrix; with `K = 0` the state
/// only. RK4 from t = 0 with `steps_per_period · periods` steps; the system's saltation hook is
/// primed at `(0, x0)` so that a crossing in the first step is seen.
pub(crate) fn flow<const N: usize, const K: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
    x0: [f64; N],
    settings: &ShootingSettings<N>,
) -> Result<FlowEndK<N, K>, OrbitError<FaultOf<N, F>>> {
    let mut sys = family_system(family, parameter)?;
    let steps = settings.steps_per_period * u64::from(settings.periods);
    let span = family_period(family, parameter)? * f64::from(settings.periods);
    let h = span / steps as f64;
    let mut deviations = [[0.0; N]; K];
    for (k, d) in deviations.iter_mut().enumerate() {
        d[k] = 1.0;
    }
    sys.set_time_grid(0.0, 0.5 * h);
    sys.saltation(0.0, &x0, &mut [])
        .map_err(|fault| solve_error(parameter, SolveError::Rhs { time: 0.0, fault }))?;
    let end = TangentRk4::new(h)
        .integrate_on_grid(&mut sys, 0.0, 0, x0, &mut deviations, steps)
        .map_err(|e| solve_error(parameter, e))?;
    Ok((end, deviations))
}

/// `φ_{nT}(x0)` and the monodromy matrix `M[i][j] = ∂φ_i/∂x0_j`.
pub(crate) fn flow_with_monodromy<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
    x0: [f64; N],
    settings: &ShootingSettings<N>,
) -> Result<FlowEnd<N>, OrbitError<FaultOf<N, F>>> {
    let (end, columns) = flow::<N, N, F>(family, parameter, x0, settings)?;
    let mut m = [[0.0; N]; N];
    for (j, column) in columns.iter().enumerate() {
        for i in 0..N {
            m[i][j] = column[i];
        }
    }
    Ok((end, m))
}

/// The periodic orbit of `family` at `parameter` near `guess`, by Newton's method on
/// `φ_{nT}(x₀) − x₀ = 0` (see the module docs), with its Floquet multipliers.
///
/// A Newton step that raises the residual is halved (up to 8 times) before it is taken.
///
/// ```
/// use rotorbear::orbit::{shoot, problems::ForcedDuffing, FnFamily, ShootingSettings};
/// // The damped linear oscillator x'' + 0.2 x' + x = cos t: the orbit is its steady state.
/// let family = FnFamily {
///     system: |_| ForcedDuffing::linear(0.2, 1.0, 1.0, 1.0),
///     period: |_| std::f64::consts::TAU,
/// };
/// let orbit = shoot(&family, 0.0, [0.0, 0.0], &ShootingSettings::new(400)).unwrap();
/// // x = X cos(t − φ) with X = 1/|1 − Ω² + 0.2iΩ| = 5 and φ = π/2: x₀ = 0, ẋ₀ = 5.
/// assert!(orbit.state[0].abs() < 1e-7 && (orbit.state[1] - 5.0).abs() < 1e-7);
/// assert!(orbit.stable);
/// ```
pub fn shoot<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
    guess: [f64; N],
    settings: &ShootingSettings<N>,
) -> Result<PeriodicOrbit<N>, OrbitError<FaultOf<N, F>>> {
    let period = family_period(family, parameter)? * f64::from(settings.periods);
    let mut x = guess;
    let (mut end, mut m) = flow_with_monodromy(family, parameter, x, settings)?;
    let mut residual = settings.scaled_norm(&sub(&end, &x));
    for iteration in 0..settings.max_iterations {
        if residual <= settings.tolerance {
            return PeriodicOrbit::from_parts(
                parameter,
                period,
                settings.periods,
                x,
                m,
                (iteration, residual),
            );
        }
        let mut a: Vec<Vec<f64>> = m.iter().map(|r| r.to_vec()).collect();
        for (i, row) in a.iter_mut().enumerate() {
            row[i] -= 1.0;
        }
        let rhs: Vec<f64> = x.iter().zip(&end).map(|(xi, ei)| xi - ei).collect();
        let step = linalg::solve(a, rhs).ok_or(OrbitError::SingularNewtonMatrix {
            parameter,
            iteration,
        })?;
        let mut fraction = 1.0;
        loop {
            let mut trial = x;
            for i in 0..N {
                trial[i] += fraction * step[i];
            }
            let (trial_end, trial_m) = flow_with_monodromy(family, parameter, trial, settings)?;
            let trial_residual = settings.scaled_norm(&sub(&trial_end, &trial));
            if trial_residual < residual || fraction < 1.0 / 256.0 {
                (x, end, m, residual) = (trial, trial_end, trial_m, trial_residual);
                break;
            }
            fraction *= 0.5;
        }
    }
    if residual <= settings.tolerance {
        return PeriodicOrbit::from_parts(
            parameter,
            period,
            settings.periods,
            x,
            m,
            (settings.max_iterations, residual),
        );
    }
    Err(OrbitError::NewtonNotConverged {
        parameter,
        iterations: settings.max_iterations,
        residual,
        tolerance: settings.tolerance,
    })
}

/// The state after `periods` forcing periods from `x0` at `parameter` by the shooting
/// integrator (RK4, `steps_per_period` steps per period, from t = 0): a brute-force run whose
/// steps match the shooting's, for guesses and checks.
pub fn brute_force<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
    x0: [f64; N],
    steps_per_period: u64,
    periods: u32,
) -> Result<[f64; N], OrbitError<FaultOf<N, F>>> {
    let mut settings = ShootingSettings::new(steps_per_period);
    settings.periods = periods;
    flow::<N, 0, F>(family, parameter, x0, &settings).map(|(end, _)| end)
}

/// The states at the `samples` equally spaced times `k·nT/samples`, k = 0‥samples−1, of the
/// orbit through `orbit.state` (RK4 with `settings.steps_per_period` steps per period;
/// `samples` must divide the orbit's step count): the orbit's waveform, for amplitudes and
/// spectra.
pub fn waveform<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    orbit: &PeriodicOrbit<N>,
    settings: &ShootingSettings<N>,
    samples: u64,
) -> Result<Vec<[f64; N]>, OrbitError<FaultOf<N, F>>> {
    let steps = settings.steps_per_period * u64::from(orbit.periods);
    assert!(
        samples > 0 && steps.is_multiple_of(samples),
        "{samples} samples must divide {steps} steps"
    );
    let per_sample = steps / samples;
    let h = orbit.period / steps as f64;
    let mut sys = family_system(family, orbit.parameter)?;
    sys.set_time_grid(0.0, 0.5 * h);
    let mut y = orbit.state;
    let mut out = Vec::with_capacity(samples as usize);
    for k in 0..samples {
        out.push(y);
        y = TangentRk4::new(h)
            .integrate_on_grid::<N, 0, _>(&mut sys, 0.0, k * per_sample, y, &mut [], per_sample)
            .map_err(|e| solve_error(orbit.parameter, e))?;
    }
    Ok(out)
}

/// The family's system at `parameter`, its failure as an [`OrbitError`].
pub(crate) fn family_system<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
) -> Result<F::System, OrbitError<FaultOf<N, F>>> {
    family
        .system(parameter)
        .map_err(|source| OrbitError::Family { parameter, source })
}

/// The family's forcing period at `parameter`, its failure as an [`OrbitError`].
pub(crate) fn family_period<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
) -> Result<f64, OrbitError<FaultOf<N, F>>> {
    family
        .period(parameter)
        .map_err(|source| OrbitError::Family { parameter, source })
}

pub(crate) fn sub<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = a[i] - b[i];
    }
    out
}

/// `φ_{nT}(x0)` at `parameter` and the monodromy matrix `M[i][j] = ∂φ_i/∂x0_j` there: one
/// integration of the orbit's n·T with N deviation vectors (saltations included), the cost
/// unit of a Newton iteration.
pub fn monodromy<const N: usize, F: PeriodicFamily<N>>(
    family: &F,
    parameter: f64,
    x0: [f64; N],
    settings: &ShootingSettings<N>,
) -> Result<FlowEnd<N>, OrbitError<FaultOf<N, F>>> {
    flow_with_monodromy(family, parameter, x0, settings)
}
