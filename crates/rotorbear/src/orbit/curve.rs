//! Two-parameter continuation of a fold or period-doubling point of a periodic orbit.
//!
//! The curve is the zero set of the minimally extended system
//! `G(x₀, p₁, p₂) = [φ_{nT}(x₀; p₁, p₂) − x₀; det(M(x₀; p₁, p₂) − σ I)]` with σ = +1 (fold) or
//! σ = −1 (period doubling): N + 1 equations in N + 2 unknowns, followed by the same
//! pseudo-arclength predictor–corrector as branches (the determinant as the defining test
//! function: Seydel 2010, §5.4 and §7.6; Govaerts, *Numerical Methods for Bifurcations of
//! Dynamical Equilibria*, 2000, §4.4). The determinant's derivatives and those in the two
//! parameters are forward differences, each costing one more integration with the monodromy.

use super::arclength::{self, Evaluation};
use super::linalg;
use super::shooting::{family_period, flow_with_monodromy, FaultOf};
use super::{OrbitError, PeriodicFamily, PeriodicOrbit, ShootingSettings};

/// Which multiplier the curve keeps on the unit circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// A real multiplier +1.
    Fold,
    /// A real multiplier −1.
    PeriodDoubling,
}

impl CurveKind {
    fn sigma(self) -> f64 {
        match self {
            CurveKind::Fold => 1.0,
            CurveKind::PeriodDoubling => -1.0,
        }
    }
}

/// How a curve is continued: the range of the first parameter p₁, the parameters' scales and
/// the steps (scaled arclength).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSettings {
    /// p₁ where the curve starts.
    pub start: f64,
    /// p₁ where it stops.
    pub end: f64,
    /// Typical sizes of p₁ and p₂.
    pub parameter_scales: [f64; 2],
    /// First step.
    pub initial_step: f64,
    /// Smallest step.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most points.
    pub max_points: usize,
    /// Newton iterations per correction.
    pub corrector_iterations: usize,
}

impl CurveSettings {
    /// From p₁ = `start` to `end`, unit scales, steps |end − start|/20 (initial), /10 (max),
    /// ·1e-5 (min), 1000 points, 10 corrector iterations.
    pub fn new(start: f64, end: f64) -> Self {
        let span = (end - start).abs();
        CurveSettings {
            start,
            end,
            parameter_scales: [1.0, 1.0],
            initial_step: span / 20.0,
            min_step: span * 1e-5,
            max_step: span / 10.0,
            max_points: 1000,
            corrector_iterations: 10,
        }
    }
}

/// One point of a curve: the two parameters and the orbit there.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint<const N: usize> {
    /// (p₁, p₂).
    pub parameters: [f64; 2],
    /// The orbit at (p₁, p₂); its `parameter` is p₂.
    pub orbit: PeriodicOrbit<N>,
}

/// A continued curve and why it ended (`None`: it passed the end of the range).
#[derive(Debug)]
pub struct Curve<const N: usize, F> {
    /// The points in the order of travel.
    pub points: Vec<CurvePoint<N>>,
    /// The failure that ended it early, if any.
    pub error: Option<OrbitError<F>>,
}

struct Tracer<'a, const N: usize, M> {
    family_of: &'a M,
    sigma: f64,
    shooting: ShootingSettings<N>,
    settings: CurveSettings,
}

impl<const N: usize, G: PeriodicFamily<N>, M: Fn(f64) -> G> Tracer<'_, N, M> {
    fn unscale(&self, u: &[f64]) -> ([f64; N], [f64; 2]) {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = u[i] * self.shooting.scale[i];
        }
        let ps = self.settings.parameter_scales;
        (x, [u[N] * ps[0], u[N + 1] * ps[1]])
    }

    /// `φ − x` (scaled), the test function and M at `(x, p)`.
    #[allow(clippy::type_complexity)]
    fn raw(
        &self,
        x: [f64; N],
        p: [f64; 2],
    ) -> Result<([f64; N], f64, [[f64; N]; N]), OrbitError<FaultOf<N, G>>> {
        let family = (self.family_of)(p[0]);
        let (end, m) = flow_with_monodromy(&family, p[1], x, &self.shooting)?;
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = (end[i] - x[i]) / self.shooting.scale[i];
        }
        Ok((r, linalg::shifted_determinant(&m, self.sigma), m))
    }

    fn evaluate(&self, u: &[f64]) -> Result<Evaluation<[[f64; N]; N]>, OrbitError<FaultOf<N, G>>> {
        let (x, p) = self.unscale(u);
        let (r, psi, m) = self.raw(x, p)?;
        let s = &self.shooting.scale;
        let mut jacobian: Vec<Vec<f64>> = (0..N)
            .map(|i| {
                (0..N)
                    .map(|j| (m[i][j] - if i == j { 1.0 } else { 0.0 }) * s[j] / s[i])
                    .collect()
            })
            .collect();
        let mut psi_row = Vec::with_capacity(N + 2);
        for j in 0..N {
            let h = 1e-6 * s[j];
            let mut xs = x;
            xs[j] += h;
            let (_, psi_j, _) = self.raw(xs, p)?;
            psi_row.push((psi_j - psi) / h * s[j]);
        }
        for k in 0..2 {
            let scale = self.settings.parameter_scales[k];
            let h = 1e-6 * p[k].abs().max(scale);
            let mut ps = p;
            ps[k] += h;
            let (rk, psi_k, _) = self.raw(x, ps)?;
            for i in 0..N {
                jacobian[i].push((rk[i] - r[i]) / h * scale);
            }
            psi_row.push((psi_k - psi) / h * scale);
        }
        jacobian.push(psi_row);
        let mut residual = r.to_vec();
        residual.push(psi);
        Ok(Evaluation {
            residual,
            jacobian,
            payload: m,
        })
    }

    fn correct(
        &self,
        predicted: &[f64],
        tangent: &[f64],
    ) -> Result<(CurvePoint<N>, Vec<f64>, usize), OrbitError<FaultOf<N, G>>> {
        let (corrected, next) = arclength::correct_on_branch(
            |u| self.evaluate(u),
            predicted,
            tangent,
            (self.shooting.tolerance, self.settings.corrector_iterations),
            |u| self.unscale(u).1[1],
        )?;
        let (x, p) = self.unscale(&corrected.u);
        let period =
            family_period(&(self.family_of)(p[0]), p[1])? * f64::from(self.shooting.periods);
        let orbit = PeriodicOrbit::from_parts(
            p[1],
            period,
            self.shooting.periods,
            x,
            corrected.evaluation.payload,
            (
                corrected.iterations,
                arclength::max_norm(&corrected.evaluation.residual),
            ),
        )?;
        Ok((
            CurvePoint {
                parameters: p,
                orbit,
            },
            next,
            corrected.iterations,
        ))
    }
}

/// Continues the fold or period-doubling point of the periodic orbit through `state` at
/// p₂ = `second` and p₁ = `settings.start` (a point located on a branch in p₂ at that p₁, say)
/// in both parameters, up to p₁ = `settings.end`. The first point is corrected at
/// p₁ = `settings.start`. `family_of(p₁)` is the family in p₂ at that p₁.
pub fn continue_curve<const N: usize, G: PeriodicFamily<N>, M: Fn(f64) -> G>(
    family_of: &M,
    kind: CurveKind,
    state: [f64; N],
    second: f64,
    shooting: &ShootingSettings<N>,
    settings: &CurveSettings,
) -> Curve<N, FaultOf<N, G>> {
    let tracer = Tracer {
        family_of,
        sigma: kind.sigma(),
        shooting: *shooting,
        settings: *settings,
    };
    let ps = settings.parameter_scales;
    let mut u: Vec<f64> = state
        .iter()
        .zip(&shooting.scale)
        .map(|(v, s)| v / s)
        .collect();
    u.push(settings.start / ps[0]);
    u.push(second / ps[1]);
    let mut direction = vec![0.0; N + 2];
    direction[N] = if settings.end >= settings.start {
        1.0
    } else {
        -1.0
    };
    let (mut point, mut tangent, _) = match tracer.correct(&u, &direction) {
        Ok(first) => first,
        Err(e) => {
            return Curve {
                points: Vec::new(),
                error: Some(e),
            }
        }
    };
    let (lo, hi) = (
        settings.start.min(settings.end),
        settings.start.max(settings.end),
    );
    let mut points = Vec::new();
    let mut step = settings.initial_step;
    let error = loop {
        let (x, p) = (point.orbit.state, point.parameters);
        points.push(point.clone());
        if points.len() >= settings.max_points {
            break None;
        }
        let mut u: Vec<f64> = x.iter().zip(&shooting.scale).map(|(v, s)| v / s).collect();
        u.push(p[0] / ps[0]);
        u.push(p[1] / ps[1]);
        let next = loop {
            let predicted: Vec<f64> = u.iter().zip(&tangent).map(|(a, t)| a + step * t).collect();
            match tracer.correct(&predicted, &tangent) {
                Ok(next) => break Ok(next),
                Err(e) if step <= settings.min_step => break Err(e),
                Err(_) => step = (0.5 * step).max(settings.min_step),
            }
        };
        match next {
            Ok((next_point, next_tangent, iterations)) => {
                let p1 = next_point.parameters[0];
                if p1 < lo || p1 > hi {
                    break None;
                }
                (point, tangent) = (next_point, next_tangent);
                step =
                    arclength::adapt_step(step, iterations, settings.min_step, settings.max_step);
            }
            Err(e) => break Some(e),
        }
    };
    Curve { points, error }
}
