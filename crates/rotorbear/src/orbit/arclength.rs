//! Pseudo-arclength machinery shared by [`super::continuation`] and [`super::curve`]: the
//! bordered Newton corrector and the tangent of a zero set `G(u) = 0`, `G: R^{m+1} → R^m`
//! (Keller 1977; Seydel 2010, §4.5; Allgower & Georg, *Introduction to Numerical Continuation
//! Methods*, 1990/2003, §2.2).

use super::{linalg, OrbitError};

/// One evaluation of `G` at `u`: the residual `G(u)` (m entries), its Jacobian (m × (m+1))
/// and whatever else the caller keeps of the evaluation.
pub(crate) struct Evaluation<T> {
    /// `G(u)`.
    pub residual: Vec<f64>,
    /// `∂G/∂u`.
    pub jacobian: Vec<Vec<f64>>,
    /// The caller's payload (monodromy, end state, …).
    pub payload: T,
}

/// A corrected point: `u`, its evaluation there and the Newton iterations used.
pub(crate) struct Corrected<T> {
    /// The point.
    pub u: Vec<f64>,
    /// `G` and its Jacobian at `u`.
    pub evaluation: Evaluation<T>,
    /// Newton iterations.
    pub iterations: usize,
}

/// Why a correction failed: the Newton matrix was singular at an iteration, or the residual
/// stayed above the tolerance; with the last point tried and its residual norm.
pub(crate) enum CorrectorFailure<E> {
    /// The evaluation itself failed.
    Evaluation(E),
    /// A singular bordered matrix at `iteration`, at `u`.
    Singular { iteration: usize, u: Vec<f64> },
    /// The residual norm `residual` at `u` after `iterations` iterations.
    NotConverged {
        iterations: usize,
        residual: f64,
        u: Vec<f64>,
    },
}

pub(crate) fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Newton on `[G(u); τ·(u − u_p)] = 0` from the predictor `u_p` (the point of the hyperplane
/// through `u_p` orthogonal to `tangent` where G vanishes), stopping once `max|G| ≤ tolerance`.
pub(crate) fn correct<T, E>(
    mut evaluate: impl FnMut(&[f64]) -> Result<Evaluation<T>, E>,
    predicted: &[f64],
    tangent: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<Corrected<T>, CorrectorFailure<E>> {
    let mut u = predicted.to_vec();
    for iteration in 0..=max_iterations {
        let evaluation = evaluate(&u).map_err(CorrectorFailure::Evaluation)?;
        let residual = max_norm(&evaluation.residual);
        if residual <= tolerance {
            return Ok(Corrected {
                u,
                evaluation,
                iterations: iteration,
            });
        }
        if iteration == max_iterations {
            return Err(CorrectorFailure::NotConverged {
                iterations: iteration,
                residual,
                u,
            });
        }
        let mut a = evaluation.jacobian.clone();
        a.push(tangent.to_vec());
        let mut b: Vec<f64> = evaluation.residual.iter().map(|r| -r).collect();
        b.push(
            -tangent
                .iter()
                .zip(u.iter().zip(predicted))
                .map(|(t, (x, p))| t * (x - p))
                .sum::<f64>(),
        );
        let Some(du) = linalg::solve(a, b) else {
            return Err(CorrectorFailure::Singular { iteration, u });
        };
        u.iter_mut().zip(&du).for_each(|(x, d)| *x += d);
    }
    unreachable!("the loop returns at iteration == max_iterations")
}

/// [`correct`], then the new unit tangent oriented along `tangent`, failures as
/// [`OrbitError`]s naming the parameter `parameter_of(u)` of the point they happened at.
pub(crate) fn correct_on_branch<T, F>(
    evaluate: impl FnMut(&[f64]) -> Result<Evaluation<T>, OrbitError<F>>,
    predicted: &[f64],
    previous: &[f64],
    (tolerance, max_iterations): (f64, usize),
    parameter_of: impl Fn(&[f64]) -> f64,
) -> Result<(Corrected<T>, Vec<f64>), OrbitError<F>> {
    let corrected =
        correct(evaluate, predicted, previous, tolerance, max_iterations).map_err(|failure| {
            match failure {
                CorrectorFailure::Evaluation(e) => e,
                CorrectorFailure::Singular { iteration, u } => OrbitError::SingularNewtonMatrix {
                    parameter: parameter_of(&u),
                    iteration,
                },
                CorrectorFailure::NotConverged {
                    iterations,
                    residual,
                    u,
                } => OrbitError::NewtonNotConverged {
                    parameter: parameter_of(&u),
                    iterations,
                    residual,
                    tolerance,
                },
            }
        })?;
    let next = tangent(&corrected.evaluation.jacobian, previous).ok_or(
        OrbitError::SingularNewtonMatrix {
            parameter: parameter_of(&corrected.u),
            iteration: corrected.iterations,
        },
    )?;
    Ok((corrected, next))
}

/// The unit tangent `τ` of the zero set at a point with Jacobian `jacobian`, oriented along
/// `previous` (`J τ = 0`, `previous·τ > 0`): the solution of `[J; previousᵀ] τ = e_{m+1}`,
/// normalised; `None` if that matrix is singular.
pub(crate) fn tangent(jacobian: &[Vec<f64>], previous: &[f64]) -> Option<Vec<f64>> {
    let mut a = jacobian.to_vec();
    a.push(previous.to_vec());
    let mut b = vec![0.0; previous.len()];
    *b.last_mut()? = 1.0;
    let t = linalg::solve(a, b)?;
    let norm = t.iter().map(|x| x * x).sum::<f64>().sqrt();
    (norm > 0.0).then(|| t.iter().map(|x| x / norm).collect())
}

/// Step-size control after a successful correction: grow by 1.5 after at most 2 Newton
/// iterations, shrink by 0.6 after 5 or more, within `[min, max]`.
pub(crate) fn adapt_step(step: f64, iterations: usize, min: f64, max: f64) -> f64 {
    let next = if iterations <= 2 {
        step * 1.5
    } else if iterations >= 5 {
        step * 0.6
    } else {
        step
    };
    next.clamp(min, max)
}
