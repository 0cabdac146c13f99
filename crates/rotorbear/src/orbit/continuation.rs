//! Pseudo-arclength continuation of a periodic orbit in one parameter, with bifurcation
//! detection and location.
//!
//! The branch is the zero set of `H(x₀, λ) = φ_{nT}(x₀; λ) − x₀` in the scaled unknowns
//! `u = (x₀/scale, λ/parameter_scale)`. Each step predicts along the unit tangent and corrects
//! by Newton on H bordered with the hyperplane orthogonal to the tangent (Keller's
//! pseudo-arclength; Seydel 2010, §4.5), so the branch is followed around folds. `∂H/∂x₀ = M − I`
//! comes from the variational equations, `∂H/∂λ` from a forward difference.
//!
//! Between consecutive points four test functions are watched (Seydel 2010, §7.4–7.6;
//! Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., 2004, §10.2):
//!
//! | test function                      | sign change means                                   |
//! |------------------------------------|-----------------------------------------------------|
//! | dλ/ds, the tangent's λ component   | [`Bifurcation::Fold`]: the branch turns back        |
//! | det(M − I)                         | a real multiplier through +1: a fold, or else a     |
//! |                                    | [`Bifurcation::BranchPoint`] (symmetry breaking)    |
//! | det(M + I)                         | [`Bifurcation::PeriodDoubling`]: a real one via −1 |
//! | Re ∏_{i<j} (μ_i μ_j − 1)           | [`Bifurcation::NeimarkSacker`] when a complex pair  |
//! |                                    | sits on the unit circle there                       |
//!
//! A sign change is located by the Illinois variant of regula falsi on the arclength between
//! the two points, each trial point corrected onto the branch; the located point is inserted
//! into the branch with its label. [`switch_to_doubled`] starts the period-2n branch at a
//! located period doubling.

use super::arclength::{self, Evaluation};
use super::linalg::{self, Complex};
use super::shooting::{family_period, flow, flow_with_monodromy, FaultOf, FlowEnd};
use super::{OrbitError, PeriodicFamily, PeriodicOrbit, ShootingSettings};

/// A bifurcation of the periodic orbit located on a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Bifurcation {
    /// Saddle-node (limit point): a real multiplier through +1 where the branch turns back in λ.
    Fold,
    /// A real multiplier through +1 without a turn in λ: a branch point (symmetry-breaking
    /// pitchfork or transcritical).
    BranchPoint,
    /// A real multiplier through −1: a period-2n orbit branches off.
    PeriodDoubling,
    /// A complex pair of multipliers through the unit circle: a torus branches off.
    NeimarkSacker,
}

impl Bifurcation {
    /// A short label: `fold`, `branch-point`, `period-doubling`, `neimark-sacker`.
    pub fn label(&self) -> &'static str {
        match self {
            Bifurcation::Fold => "fold",
            Bifurcation::BranchPoint => "branch-point",
            Bifurcation::PeriodDoubling => "period-doubling",
            Bifurcation::NeimarkSacker => "neimark-sacker",
        }
    }
}

/// How a branch is continued. Steps are in the scaled arclength of
/// `(x₀/scale, λ/parameter_scale)` (the state scales are [`ShootingSettings::scale`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationSettings {
    /// First parameter value (the branch starts there).
    pub start: f64,
    /// Last parameter value: the continuation stops when the branch passes it.
    pub end: f64,
    /// The parameter's typical size (its unit in the arclength).
    pub parameter_scale: f64,
    /// First step (scaled arclength).
    pub initial_step: f64,
    /// Smallest step: a correction failing at this step stops the branch.
    pub min_step: f64,
    /// Largest step.
    pub max_step: f64,
    /// Most points on the branch (located bifurcations included).
    pub max_points: usize,
    /// Newton iterations per correction.
    pub corrector_iterations: usize,
    /// A test function must exceed this in size at both ends of a step for its sign change to
    /// count (a test function identically zero to round-off — det M − 1 of a conservative
    /// system — detects nothing).
    pub test_tolerance: f64,
}

impl ContinuationSettings {
    /// From `start` to `end` with parameter scale 1, initial step |end − start|/50, steps
    /// between 1e-5 and 1/10 of |end − start|, 2000 points, 8 corrector iterations, test
    /// tolerance 1e-10.
    pub fn new(start: f64, end: f64) -> Self {
        let span = (end - start).abs();
        ContinuationSettings {
            start,
            end,
            parameter_scale: 1.0,
            initial_step: span / 50.0,
            min_step: span * 1e-5,
            max_step: span / 10.0,
            max_points: 2000,
            corrector_iterations: 8,
            test_tolerance: 1e-10,
        }
    }

    /// The same range with parameter scale `scale`, the steps rescaled to keep their size in
    /// parameter units.
    pub fn with_parameter_scale(self, scale: f64) -> Self {
        let ratio = self.parameter_scale / scale;
        ContinuationSettings {
            parameter_scale: scale,
            initial_step: self.initial_step * ratio,
            min_step: self.min_step * ratio,
            max_step: self.max_step * ratio,
            ..self
        }
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint<const N: usize> {
    /// The orbit (its multipliers and stability).
    pub orbit: PeriodicOrbit<N>,
    /// The bifurcation located here, if any.
    pub label: Option<Bifurcation>,
    /// dλ/ds: the parameter component of the unit tangent (scaled), in the direction of travel.
    pub tangent_parameter: f64,
    /// The scaled unit tangent (x₀/scale, λ/parameter_scale).
    tangent: Vec<f64>,
    /// The test functions [dλ/ds, det(M − I), det(M + I), Re ∏(μ_i μ_j − 1)].
    tests: [f64; 4],
}

/// Why a branch ended.
#[derive(Debug)]
#[non_exhaustive]
pub enum Stop<F> {
    /// The branch passed the `end` of the range.
    Reached,
    /// The branch folded back and left the range past its `start`.
    FoldedBack,
    /// The branch holds `max_points` points.
    MaxPoints,
    /// A correction failed even at the smallest step; `error` is the last failure.
    StepTooSmall {
        /// The parameter value of the last point on the branch.
        parameter: f64,
        /// The step that failed (scaled arclength).
        step: f64,
        /// Why the last correction failed.
        error: OrbitError<F>,
    },
    /// The first orbit could not be computed.
    Failed(OrbitError<F>),
}

/// A continued branch: the points computed (in the order of travel) and why it stopped.
#[derive(Debug)]
pub struct Branch<const N: usize, F> {
    /// The points; located bifurcations carry a label.
    pub points: Vec<BranchPoint<N>>,
    /// Why the continuation ended; what was computed up to there is in `points`.
    pub stop: Stop<F>,
}

impl<const N: usize, F> Branch<N, F> {
    /// The labelled points.
    pub fn bifurcations(&self) -> impl Iterator<Item = &BranchPoint<N>> {
        self.points.iter().filter(|p| p.label.is_some())
    }
}

/// Evaluates H and its Jacobian in scaled unknowns.
struct Continuer<'a, const N: usize, Fam> {
    family: &'a Fam,
    shooting: ShootingSettings<N>,
    settings: ContinuationSettings,
}

type Eval<const N: usize> = Evaluation<FlowEnd<N>>;

impl<const N: usize, Fam: PeriodicFamily<N>> Continuer<'_, N, Fam> {
    fn unscale(&self, u: &[f64]) -> ([f64; N], f64) {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = u[i] * self.shooting.scale[i];
        }
        (x, u[N] * self.settings.parameter_scale)
    }

    fn scale(&self, x: &[f64; N], parameter: f64) -> Vec<f64> {
        let mut u: Vec<f64> = x
            .iter()
            .zip(&self.shooting.scale)
            .map(|(v, s)| v / s)
            .collect();
        u.push(parameter / self.settings.parameter_scale);
        u
    }

    fn evaluate(&self, u: &[f64]) -> Result<Eval<N>, OrbitError<FaultOf<N, Fam>>> {
        let (x, lambda) = self.unscale(u);
        let (end, m) = flow_with_monodromy(self.family, lambda, x, &self.shooting)?;
        let pscale = self.settings.parameter_scale;
        let d_lambda = 1e-7 * lambda.abs().max(pscale);
        let (shifted, _) = flow::<N, 0, Fam>(self.family, lambda + d_lambda, x, &self.shooting)?;
        let s = &self.shooting.scale;
        let residual = (0..N).map(|i| (end[i] - x[i]) / s[i]).collect();
        let jacobian = (0..N)
            .map(|i| {
                let mut row: Vec<f64> = (0..N)
                    .map(|j| (m[i][j] - if i == j { 1.0 } else { 0.0 }) * s[j] / s[i])
                    .collect();
                row.push((shifted[i] - end[i]) / d_lambda * pscale / s[i]);
                row
            })
            .collect();
        Ok(Evaluation {
            residual,
            jacobian,
            payload: (end, m),
        })
    }

    /// Corrects `predicted` along `tangent` and builds the branch point, its tangent oriented
    /// along `tangent`.
    fn correct(
        &self,
        predicted: &[f64],
        tangent: &[f64],
    ) -> Result<BranchPoint<N>, OrbitError<FaultOf<N, Fam>>> {
        let (corrected, next_tangent) = arclength::correct_on_branch(
            |u| self.evaluate(u),
            predicted,
            tangent,
            (self.shooting.tolerance, self.settings.corrector_iterations),
            |u| self.unscale(u).1,
        )?;
        let (x, parameter) = self.unscale(&corrected.u);
        let (_, m) = corrected.evaluation.payload;
        let period = family_period(self.family, parameter)? * f64::from(self.shooting.periods);
        let residual = arclength::max_norm(&corrected.evaluation.residual);
        let orbit = PeriodicOrbit::from_parts(
            parameter,
            period,
            self.shooting.periods,
            x,
            m,
            (corrected.iterations, residual),
        )?;
        let tests = [
            next_tangent[N],
            linalg::shifted_determinant(&m, 1.0),
            linalg::shifted_determinant(&m, -1.0),
            pair_product(&orbit.multipliers),
        ];
        Ok(BranchPoint {
            orbit,
            label: None,
            tangent_parameter: next_tangent[N],
            tangent: next_tangent,
            tests,
        })
    }

    /// The scaled point of a branch point.
    fn point_u(&self, p: &BranchPoint<N>) -> Vec<f64> {
        self.scale(&p.orbit.state, p.orbit.parameter)
    }

    /// Follows the branch from `first` (already on it, tangent oriented along the direction of
    /// travel) until it leaves the range, fails, or fills up.
    fn run(&self, first: BranchPoint<N>) -> Branch<N, FaultOf<N, Fam>> {
        let s = &self.settings;
        let (lo, hi) = (s.start.min(s.end), s.start.max(s.end));
        let mut points = vec![first];
        let mut step = s.initial_step;
        let stop = loop {
            if points.len() >= s.max_points {
                break Stop::MaxPoints;
            }
            let last = points.last().expect("a branch starts with a point");
            let u = self.point_u(last);
            let predicted: Vec<f64> = u
                .iter()
                .zip(&last.tangent)
                .map(|(x, t)| x + step * t)
                .collect();
            let next = match self.correct(&predicted, &last.tangent) {
                Ok(p) if dot(&p.tangent, &last.tangent) >= 0.8 || step <= 2.0 * s.min_step => p,
                Ok(_) | Err(_) if step > s.min_step => {
                    step = (0.5 * step).max(s.min_step);
                    continue;
                }
                Ok(_) => unreachable!("a sharp turn at the smallest step is accepted"),
                Err(error) => {
                    break Stop::StepTooSmall {
                        parameter: last.orbit.parameter,
                        step,
                        error,
                    }
                }
            };
            let parameter = next.orbit.parameter;
            if parameter < lo || parameter > hi {
                let beyond_end = (parameter - s.start).abs() > (parameter - s.end).abs();
                break if beyond_end {
                    // The last point exactly at `end`: corrected on the hyperplane λ = end
                    // from the linear interpolation between the two points.
                    let fraction = (s.end - parameter_of(last)) / (parameter - parameter_of(last));
                    let v = self.point_u(&next);
                    let mut predicted: Vec<f64> = u
                        .iter()
                        .zip(&v)
                        .map(|(a, b)| a + fraction * (b - a))
                        .collect();
                    predicted[N] = s.end / s.parameter_scale;
                    let mut e_lambda = vec![0.0; N + 1];
                    e_lambda[N] = if next.tangent[N] >= 0.0 { 1.0 } else { -1.0 };
                    if let Ok(mut at_end) = self.correct(&predicted, &e_lambda) {
                        at_end.tangent = next.tangent.clone();
                        at_end.tangent_parameter = next.tangent_parameter;
                        at_end.tests[0] = next.tests[0];
                        points.extend(self.locate_all(last, &at_end, fraction * step));
                        points.push(at_end);
                    }
                    Stop::Reached
                } else {
                    Stop::FoldedBack
                };
            }
            let located = self.locate_all(last, &next, step);
            step = arclength::adapt_step(step, next.orbit.iterations, s.min_step, s.max_step);
            points.extend(located);
            points.push(next);
        };
        Branch { points, stop }
    }

    /// The bifurcations between `a` and `b` (reached from `a` by the step `step`), located and
    /// labelled, in the order of travel.
    fn locate_all(&self, a: &BranchPoint<N>, b: &BranchPoint<N>, step: f64) -> Vec<BranchPoint<N>> {
        let tol = self.settings.test_tolerance;
        let changed = |k: usize| {
            a.tests[k].abs() > tol
                && b.tests[k].abs() > tol
                && (a.tests[k] < 0.0) != (b.tests[k] < 0.0)
        };
        let mut found = Vec::new();
        if changed(0) {
            found.extend(self.locate(a, b, step, 0).map(|p| (p, Bifurcation::Fold)));
        } else if changed(1) {
            found.extend(
                self.locate(a, b, step, 1)
                    .map(|p| (p, Bifurcation::BranchPoint)),
            );
        }
        if changed(2) {
            found.extend(
                self.locate(a, b, step, 2)
                    .map(|p| (p, Bifurcation::PeriodDoubling)),
            );
        }
        if changed(3) {
            found.extend(
                self.locate(a, b, step, 3)
                    .filter(|(p, _)| has_unit_pair(&p.orbit.multipliers))
                    .map(|p| (p, Bifurcation::NeimarkSacker)),
            );
        }
        found.sort_by(|x, y| x.0 .1.total_cmp(&y.0 .1));
        found
            .into_iter()
            .map(|((mut p, _), label)| {
                p.label = Some(label);
                p
            })
            .collect()
    }

    /// The zero of test function `k` between `a` (arclength 0) and `b` (arclength `step`), by
    /// Illinois iteration on the arclength, each trial corrected onto the branch; with its
    /// arclength from `a`. `None` if a correction fails.
    fn locate(
        &self,
        a: &BranchPoint<N>,
        b: &BranchPoint<N>,
        step: f64,
        k: usize,
    ) -> Option<(BranchPoint<N>, f64)> {
        let u = self.point_u(a);
        let at = |s: f64| {
            let predicted: Vec<f64> = u.iter().zip(&a.tangent).map(|(x, t)| x + s * t).collect();
            self.correct(&predicted, &a.tangent).ok()
        };
        let (mut lo, mut hi) = (0.0, step);
        let (mut f_lo, mut f_hi) = (a.tests[k], b.tests[k]);
        let mut best = None;
        let mut side = 0;
        for _ in 0..60 {
            let s = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
            let s = if s > lo && s < hi { s } else { 0.5 * (lo + hi) };
            let p = at(s)?;
            let f = p.tests[k];
            best = Some((p, s));
            if f == 0.0 || hi - lo <= 1e-12 * step {
                break;
            }
            if (f < 0.0) == (f_lo < 0.0) {
                (lo, f_lo) = (s, f);
                if side == -1 {
                    f_hi *= 0.5;
                }
                side = -1;
            } else {
                (hi, f_hi) = (s, f);
                if side == 1 {
                    f_lo *= 0.5;
                }
                side = 1;
            }
            if (hi - lo) <= 1e-10 * step {
                break;
            }
        }
        best
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `Re ∏_{i<j} (μ_i μ_j − 1)`: zero where two multipliers have product 1 (a complex pair on the
/// unit circle, or a real reciprocal pair); a symmetric polynomial of the multipliers, so a
/// continuous function of the monodromy matrix.
fn pair_product(m: &[Complex]) -> f64 {
    let (mut re, mut im) = (1.0, 0.0);
    for i in 0..m.len() {
        for j in i + 1..m.len() {
            let pr = m[i].re * m[j].re - m[i].im * m[j].im - 1.0;
            let pi = m[i].re * m[j].im + m[i].im * m[j].re;
            (re, im) = (re * pr - im * pi, re * pi + im * pr);
        }
    }
    re
}

/// Whether a complex (non-real) pair of multipliers lies within 1e-3 of the unit circle.
fn has_unit_pair(m: &[Complex]) -> bool {
    m.iter()
        .any(|z| !z.is_real() && (z.modulus() - 1.0).abs() < 1e-3)
}

/// Continues the periodic orbit of `family` from `settings.start` to `settings.end`, starting
/// from the orbit shot near `guess` (see the module docs). What was computed before a failure
/// stays in the branch; [`Branch::stop`] says why it ended.
pub fn continue_orbit<const N: usize, Fam: PeriodicFamily<N>>(
    family: &Fam,
    guess: [f64; N],
    shooting: &ShootingSettings<N>,
    settings: &ContinuationSettings,
) -> Branch<N, FaultOf<N, Fam>> {
    let continuer = Continuer {
        family,
        shooting: *shooting,
        settings: *settings,
    };
    let first = match super::shoot(family, settings.start, guess, shooting) {
        Ok(orbit) => orbit,
        Err(e) => {
            return Branch {
                points: Vec::new(),
                stop: Stop::Failed(e),
            }
        }
    };
    let mut direction = vec![0.0; N + 1];
    direction[N] = if settings.end >= settings.start {
        1.0
    } else {
        -1.0
    };
    let u = continuer.scale(&first.state, settings.start);
    match continuer.correct(&u, &direction) {
        Ok(point) => continuer.run(point),
        Err(e) => Branch {
            points: Vec::new(),
            stop: Stop::Failed(e),
        },
    }
}

/// The branch of period-2n orbits born at the period doubling `at` (a point of a period-n
/// branch continued with `shooting`), continued with `settings` (its range decides where it
/// stops). The first point is corrected from `at`'s state moved by `amplitude` (scaled) along
/// the eigenvector of the multiplier −1, on the hyperplane orthogonal to it: the doubled branch
/// crosses the period-n one there with that tangent (Seydel 2010, §7.6.2).
pub fn switch_to_doubled<const N: usize, Fam: PeriodicFamily<N>>(
    family: &Fam,
    at: &BranchPoint<N>,
    shooting: &ShootingSettings<N>,
    settings: &ContinuationSettings,
    amplitude: f64,
) -> Branch<N, FaultOf<N, Fam>> {
    let doubled = shooting.with_periods(2 * shooting.periods);
    let continuer = Continuer {
        family,
        shooting: doubled,
        settings: *settings,
    };
    let parameter = at.orbit.parameter;
    let Some(v) = linalg::real_eigenvector(&at.orbit.monodromy, -1.0) else {
        return Branch {
            points: Vec::new(),
            stop: Stop::Failed(OrbitError::SingularNewtonMatrix {
                parameter,
                iteration: 0,
            }),
        };
    };
    let mut tangent: Vec<f64> = v.iter().zip(&shooting.scale).map(|(x, s)| x / s).collect();
    let norm = tangent.iter().map(|x| x * x).sum::<f64>().sqrt();
    tangent.iter_mut().for_each(|x| *x /= norm);
    tangent.push(0.0);
    let u = continuer.scale(&at.orbit.state, parameter);
    let predicted: Vec<f64> = u
        .iter()
        .zip(&tangent)
        .map(|(x, t)| x + amplitude * t)
        .collect();
    match continuer.correct(&predicted, &tangent) {
        Ok(point) => continuer.run(point),
        Err(e) => Branch {
            points: Vec::new(),
            stop: Stop::Failed(e),
        },
    }
}

fn parameter_of<const N: usize>(p: &BranchPoint<N>) -> f64 {
    p.orbit.parameter
}
