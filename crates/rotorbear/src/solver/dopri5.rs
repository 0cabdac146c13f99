//! Adaptive Dormand–Prince 5(4) with dense output.

use super::{
    Illinois, Integrator, Interpolant, OdeSystem, SolveError, SolverStats, StepSink, StepView,
};

/// Dormand–Prince 5(4) ("DOPRI5") with Hairer's step-size control and fourth-order dense output.
///
/// Written here rather than taken from a crate because the hot path must propagate the contact
/// law's typed faults with the failing time, allocate nothing per step, hand each accepted step's
/// interpolant to our own samplers and event locators, and stay bit-for-bit deterministic.
///
/// Error norm: RMS over components of `err_i / (atol + rtol·max(|y_i|, |y1_i|))`; a step is
/// accepted when the norm ≤ 1. Step control is Hairer's stabilised (PI) controller of DOPRI5,
/// `h·0.9·err^{-(1/5 − 0.75β)}·err_old^{β}` with β = 0.04, bounded to [0.2, 5] (no growth right
/// after a rejection), and between two plain steps no larger than Gustafsson's predictive step
/// `0.9·h·(h/h_old)·(err_old/err²)^{1/5}` (as in RADAU5), which shrinks the step ahead of a
/// steadily growing error. The first step is Hairer's automatic guess unless `initial_step` is
/// set. `max_step` bounds every step; `max_steps` bounds their number.
///
/// **Switches** (systems with [`OdeSystem::switch_count`] > 0, e.g. a contact closing or a
/// contact law changing branch, where the right-hand side jumps or loses smoothness): a step is
/// only accepted if no switching function changed band over it, so every step integrates one
/// smooth piece, as Hairer, Nørsett & Wanner recommend for discontinuous equations (§II.6,
/// "Discontinuous equations"). Before each step the system's second-order Taylor prediction
/// ([`OdeSystem::predict_switch`]) shortens the step to end just short of the next switch (by a
/// relative 10⁻³); a step that still crosses one is rejected and the switch located on its
/// dense output (Illinois iteration), then aimed at. Once the switch is within reach of a
/// second-order Taylor move `y + d f + d² ḟ/2` (ḟ and y⃛ from the last step's interpolant;
/// reach such that `d³|y⃛|/6` ≤ 10⁻³ of the tolerance, at most a tenth of that step), the
/// integrator restarts across it: it moves there, evaluates the right-hand side on the new
/// branch, and hands the move to the sink as a step (counted in [`SolverStats::events`]).
/// Shortened steps do not shrink the controller's step. After a restart the first step is at
/// most the one accepted after the previous restart of the same direction, and its rejections
/// shrink the step with exponent 1/2.5 (a contact closing starts like F ∝ s^{3/2}, local error
/// ∝ h^{5/2}); without this memory every contact closing would cost a rejection.
///
/// Reference: Dormand & Prince, *J. Comp. Appl. Math.* 6 (1980); Hairer, Nørsett & Wanner,
/// *Solving ODEs I*, §II.4–II.6 (Table 5.2, dense output of §II.6, code DOPRI5).
#[derive(Debug, Clone, Copy)]
pub struct Dopri5 {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state units).
    pub atol: f64,
    /// Largest step (s).
    pub max_step: f64,
    /// First step (s); 0 picks one automatically.
    pub initial_step: f64,
    /// Most steps, accepted and rejected (restarts at switches included), one integration may
    /// take before it stops with [`SolveError::StepBudget`]; 0 means no limit.
    pub max_steps: u64,
    /// Locate the system's switches (true by default; false integrates across them like a
    /// system without switching functions, for comparison).
    pub locate_switches: bool,
}

impl Dopri5 {
    /// DOPRI5 with relative tolerance `rtol`, absolute tolerance `atol` and step bound `max_step`.
    pub fn new(rtol: f64, atol: f64, max_step: f64) -> Self {
        Dopri5 {
            rtol,
            atol,
            max_step,
            initial_step: 0.0,
            max_steps: 0,
            locate_switches: true,
        }
    }
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl Dopri5 {
    fn error_weight(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    fn initial_step<const N: usize, S: OdeSystem<N>>(
        &self,
        sys: &mut S,
        t0: f64,
        y0: &[f64; N],
        f0: &[f64; N],
        span: f64,
    ) -> Result<f64, SolveError<S::Fault>> {
        // Hairer, Nørsett & Wanner §II.4, "starting step size".
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..N {
            let sk = self.error_weight(y0[i], y0[i]);
            d0 += (y0[i] / sk).powi(2);
            d1 += (f0[i] / sk).powi(2);
        }
        let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.max_step).min(span);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y0[i] + h0 * f0[i];
        }
        let mut f1 = [0.0; N];
        sys.rhs(t0 + h0, &y1, &mut f1)
            .map_err(|fault| SolveError::Rhs {
                time: t0 + h0,
                fault,
            })?;
        let mut d2 = 0.0;
        for i in 0..N {
            let sk = self.error_weight(y0[i], y0[i]);
            d2 += ((f1[i] - f0[i]) / sk).powi(2);
        }
        let d2 = (d2 / N as f64).sqrt() / h0;
        let h1 = if d1.max(d2) <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.2)
        };
        Ok((100.0 * h0).min(h1).min(self.max_step).min(span))
    }
}

/// Stabilisation exponent of the step controller (Hairer's DOPRI5 default).
const BETA: f64 = 0.04;
/// A predicted switch is aimed at this fraction short of its estimate, so that the step ends
/// on the old branch (its last stages and its error estimate then see one smooth piece); the
/// rest is crossed by the restart's Taylor move or one more aimed step.
const AIM_SHORT: f64 = 1e-3;
/// Without derivative estimates for a Taylor move (first step, right after a restart), a switch
/// closer than this fraction of the planned step is crossed by an Euler move.
const EULER_REACH: f64 = 1e-10;

/// Scratch space of the switch handling: the bands of every switching function at the step
/// start and at a trial point (allocated once per integration).
struct Switches {
    at_start: Vec<u8>,
    trial: Vec<u8>,
}

impl Switches {
    /// Band buffers for the switching functions of `sys`, the start's bands those at `(t, y)`
    /// when `switching`.
    fn at<const N: usize, S: OdeSystem<N>>(
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        switching: bool,
    ) -> Self {
        let mut sw = Switches {
            at_start: vec![0; sys.switch_count()],
            trial: vec![0; sys.switch_count()],
        };
        if switching {
            sys.switch_bands(t, y, &mut sw.at_start);
        }
        sw
    }

    fn changed(&self) -> bool {
        self.at_start != self.trial
    }
}

impl Dopri5 {
    /// The time at which the band of the first switching function to change over `step`
    /// changes: `(a, b)` with `a` still in the start's band and `b − a` tiny, by Illinois
    /// iteration on the interpolant.
    fn locate_switch<const N: usize, S: OdeSystem<N>>(
        sys: &mut S,
        step: &StepView<N>,
        sw: &Switches,
    ) -> (f64, f64) {
        let mut first = (step.t1, step.t1);
        let tol = 1e-3 * EULER_REACH * (step.t1 - step.t0);
        for (i, (&b0, &b1)) in sw.at_start.iter().zip(&sw.trial).enumerate() {
            if b0 == b1 {
                continue;
            }
            // Rising: the level just above the start's band; falling: the one just below.
            let (level, sign) = if b1 > b0 { (b0, 1.0) } else { (b0 - 1, -1.0) };
            let mut g = |t: f64| sign * sys.switch_distance(i, level, t, &step.interpolate(t));
            let (a, b) = (step.t0, step.t1);
            let (ga, gb) = (g(a), g(b));
            let mut bracket = if ga <= 0.0 && gb > 0.0 {
                Illinois::new(a, ga, b, gb)
            } else {
                // the interpolant misses this crossing (a band skipped over): bisect on time
                Illinois::new(a, -1.0, b, 1.0)
            };
            for _ in 0..200 {
                if bracket.b - bracket.a <= tol || bracket.a >= first.0 {
                    break;
                }
                let t = bracket.secant();
                let gt = g(t);
                bracket.shrink(t, gt, gt <= 0.0);
            }
            if bracket.a < first.0 {
                first = (bracket.a, bracket.b);
            }
        }
        first
    }

    /// Restarts across a switch that lies `tau` after `t`: moves the state by the second-order
    /// Taylor step `y + d f + d² ḟ/2` (ḟ from the last step's interpolant) to `d = tau +
    /// margin`, the margin growing from 10⁻⁹·tau until the switching bands change; evaluates the
    /// right-hand side on the new branch there and hands the move to the sink as a (Hermite)
    /// step. Returns the direction of the switch (1 if a band rose), or None, changing
    /// nothing, when no margin up to 2²³ times the first works.
    #[allow(clippy::too_many_arguments)]
    fn restart_across<const N: usize, S: OdeSystem<N>, K: StepSink<N, S>>(
        sys: &mut S,
        sink: &mut K,
        state: (&mut f64, &mut [f64; N], &mut [f64; N]),
        fdot: &[f64; N],
        tau: f64,
        t_end: f64,
        sw: &mut Switches,
        stats: &mut SolverStats,
    ) -> Result<Option<usize>, SolveError<S::Fault>> {
        let (t, y, f) = state;
        // past the switch the move follows the old branch; keep that overshoot tiny
        let ulps = 8.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE);
        let mut margin = (1e-9 * tau).max(ulps);
        let moved = |d: f64| {
            let mut yr = [0.0; N];
            for i in 0..N {
                yr[i] = y[i] + d * (f[i] + 0.5 * d * fdot[i]);
            }
            yr
        };
        for _ in 0..24 {
            let mut d = tau + margin;
            if *t + d >= t_end {
                break;
            }
            sys.switch_bands(*t + d, &moved(d), &mut sw.trial);
            if sw.changed() {
                // `tau` may come from an interpolant that stepped over the switch: find the
                // first band change on the move's own path, so the move overshoots the
                // switch by no more than the margin
                let (mut lo, mut hi) = (0.0, d);
                while hi - lo > ulps {
                    let mid = 0.5 * (lo + hi);
                    sys.switch_bands(*t + mid, &moved(mid), &mut sw.trial);
                    if sw.changed() {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                d = hi;
                let tr = *t + d;
                let yr = moved(d);
                sys.switch_bands(tr, &yr, &mut sw.trial);
                if sw.changed() {
                    let mut fr = [0.0; N];
                    sys.rhs(tr, &yr, &mut fr)
                        .map_err(|fault| SolveError::Rhs { time: tr, fault })?;
                    sys.commit_step()
                        .map_err(|fault| SolveError::Rhs { time: tr, fault })?;
                    stats.rhs_evaluations += 1;
                    stats.events += 1;
                    sink.step(
                        sys,
                        &StepView {
                            t0: *t,
                            y0: *y,
                            f0: *f,
                            t1: tr,
                            y1: yr,
                            f1: fr,
                            interpolant: Interpolant::Hermite,
                        },
                    )?;
                    *t = tr;
                    *y = yr;
                    *f = fr;
                    let rising = sw.trial.iter().zip(&sw.at_start).any(|(n, o)| n > o);
                    std::mem::swap(&mut sw.at_start, &mut sw.trial);
                    return Ok(Some(usize::from(rising)));
                }
            }
            margin *= 2.0;
        }
        Ok(None)
    }
}

impl Dopri5 {
    /// The start of an integration from `(t0, y0)` over `span` (s): `f(t0, y0)` into `k1`,
    /// handed to the sink, and the first step (None for an empty span).
    fn start<const N: usize, S: OdeSystem<N>, K: StepSink<N, S>>(
        &self,
        sys: &mut S,
        sink: &mut K,
        (t0, y0): (f64, &[f64; N]),
        span: f64,
        stats: &mut SolverStats,
        k1: &mut [f64; N],
    ) -> Result<Option<f64>, SolveError<S::Fault>> {
        sys.rhs(t0, y0, k1)
            .map_err(|fault| SolveError::Rhs { time: t0, fault })?;
        stats.rhs_evaluations += 1;
        sink.start(sys, t0, y0, k1)?;
        if span <= 0.0 {
            return Ok(None);
        }
        let h = if self.initial_step > 0.0 {
            self.initial_step.min(span)
        } else {
            stats.rhs_evaluations += 1;
            self.initial_step(sys, t0, y0, k1, span)?
        };
        Ok(Some(h))
    }

    /// The controller's step after an accepted step of size `h` with factor `fac`, at most
    /// `max_step`: a step shortened to meet a switch (`aimed`) says nothing against the
    /// planned one `h_plan`.
    fn next_step(&self, h: f64, fac: f64, aimed: bool, h_plan: f64) -> f64 {
        if aimed && fac >= 1.0 {
            (h * fac).max(h_plan)
        } else {
            h * fac
        }
        .min(self.max_step)
    }

    /// The step budget: restarts count too, so that no sequence of them can run without bound.
    fn check_budget<F>(&self, stats: &SolverStats, t: f64, h: f64) -> Result<(), SolveError<F>> {
        let taken = stats.steps + stats.rejected_steps + stats.events;
        if self.max_steps > 0 && taken >= self.max_steps {
            return Err(SolveError::StepBudget {
                time: t,
                step: h,
                steps: taken,
            });
        }
        Ok(())
    }

    /// One trial step of size `h` from `(t, y)` with `k1 = f(t, y)`, ending at `t1`: the step
    /// (its end `f(t1, y1)` the system's last call), its dense output `rcont` and its error
    /// norm.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn trial_step<const N: usize, S: OdeSystem<N>>(
        &self,
        sys: &mut S,
        (t, y, k1): (f64, &[f64; N], &[f64; N]),
        h: f64,
        t1: f64,
    ) -> Result<(StepView<N>, [[f64; N]; 5], f64), SolveError<S::Fault>> {
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut tmp = [0.0; N];
        let mut y1 = [0.0; N];
        let err_at = |time| move |fault| SolveError::Rhs { time, fault };
        macro_rules! stage {
            ($out:ident, $c:expr, $($a:expr, $k:ident),+) => {{
                for i in 0..N {
                    tmp[i] = y[i] + h * (0.0 $(+ $a * $k[i])+);
                }
                let ts = t + $c * h;
                sys.rhs(ts, &tmp, &mut $out).map_err(err_at(ts))?;
            }};
        }
        stage!(k2, C2, A21, k1);
        stage!(k3, C3, A31, k1, A32, k2);
        stage!(k4, C4, A41, k1, A42, k2, A43, k3);
        stage!(k5, C5, A51, k1, A52, k2, A53, k3, A54, k4);
        stage!(k6, 1.0, A61, k1, A62, k2, A63, k3, A64, k4, A65, k5);
        for i in 0..N {
            y1[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs(t1, &y1, &mut k7).map_err(err_at(t1))?;
        let mut err = 0.0;
        for i in 0..N {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            err += (e / self.error_weight(y[i], y1[i])).powi(2);
        }
        let err = (err / N as f64).sqrt();
        let mut rcont = [[0.0; N]; 5];
        for i in 0..N {
            let ydiff = y1[i] - y[i];
            let bspl = h * k1[i] - ydiff;
            rcont[0][i] = y[i];
            rcont[1][i] = ydiff;
            rcont[2][i] = bspl;
            rcont[3][i] = ydiff - h * k7[i] - bspl;
            rcont[4][i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        let view = StepView {
            t0: t,
            y0: *y,
            f0: *k1,
            t1,
            y1,
            f1: k7,
            interpolant: Interpolant::Dopri5(rcont),
        };
        Ok((view, rcont, err))
    }

    /// ḟ at the end `y1` of an accepted step of size `h` (into `fdot`) from its dense output
    /// `rcont`, and how far (s) a second-order Taylor move may go from there: its error
    /// d³|y⃛|/6 stays below 10⁻³ of the tolerance, and at most a tenth of the step.
    fn taylor_reach<const N: usize>(
        &self,
        rcont: &[[f64; N]; 5],
        y1: &[f64; N],
        h: f64,
        fdot: &mut [f64; N],
    ) -> f64 {
        // ÿ(t1) = (−2 r2 − 4 r3 + 2 r4)/h² and y⃛(t1) = (−6 r3 + 12 r4)/h³, the
        // interpolant's second and third derivatives at s = 1
        let mut third = 0.0;
        for i in 0..N {
            fdot[i] = (-2.0 * rcont[2][i] - 4.0 * rcont[3][i] + 2.0 * rcont[4][i]) / (h * h);
            let y3 = (-6.0 * rcont[3][i] + 12.0 * rcont[4][i]) / (h * h * h);
            third += (y3 / self.error_weight(y1[i], y1[i])).powi(2);
        }
        let third = (third / N as f64).sqrt();
        if third > 0.0 {
            (6e-3 / third).cbrt().min(0.1 * h)
        } else {
            0.1 * h
        }
    }
}

/// The step after a rejected step of size `h` with error norm `err`: the error grows like
/// h^{5/2} after or towards a switch (`steep`; F ∝ δ^{3/2} at contact), like h^5 elsewhere.
fn rejected_step(h: f64, err: f64, steep: bool) -> f64 {
    let exponent = if steep { 1.0 / 2.5 } else { 0.2 - 0.75 * BETA };
    h * (0.9 * err.powf(-exponent)).max(0.2)
}

/// The factor of the next step after an accepted step of size `h` and error norm `err`:
/// Hairer's stabilised (PI) controller of DOPRI5, β = 0.04, with `err_old` the error of the
/// accepted step before; between two plain steps (`previous_plain`: the earlier one's step and
/// error) no larger than Gustafsson's predictive control (Hairer & Wanner, Solving ODEs II,
/// §IV.8, as in RADAU5), so a growing error, as on the approach to a contact loss where
/// F ∝ δ^{3/2} stiffens, shrinks the step before it fails; bounded to [0.2, 5], and ≤ 1 right
/// after a rejection.
fn accepted_factor(
    h: f64,
    err: f64,
    err_old: f64,
    previous_plain: Option<(f64, f64)>,
    last_rejected: bool,
) -> f64 {
    let mut fac = 0.9 * err.max(1e-10).powf(-(0.2 - 0.75 * BETA)) * err_old.powf(BETA);
    if let Some((h_acc, err_acc)) = previous_plain {
        let gustafsson = (h_acc / h) * (err * err / err_acc).powf(0.2) / 0.9;
        fac = fac.min(1.0 / gustafsson.clamp(0.2, 5.0));
    }
    fac = fac.clamp(0.2, 5.0);
    if last_rejected {
        fac = fac.min(1.0);
    }
    fac
}

impl<const N: usize> Integrator<N> for Dopri5 {
    super::integrate_fn!(self, sys, t0, y0, t_end, sink {
        let mut stats = SolverStats::default();
        let (mut t, mut y) = (t0, y0);
        let span = t_end - t0;
        let mut k1 = [0.0; N];
        let first_step = self.start(sys, sink, (t0, &y0), span, &mut stats, &mut k1)?;
        // the controller's step, kept across the shorter steps aimed at switches
        let Some(mut h_plan) = first_step else {
            return Ok((y, stats));
        };
        let mut h = h_plan;
        let h_min = 1e-14 * span.max(t_end.abs());
        let switching = self.locate_switches && sys.switch_count() > 0;
        let mut sw = Switches::at(sys, t, &y, switching);
        // end of the located switch a rejected step stepped over (aim there next)
        let mut located: Option<f64> = None;
        // set when a restart found no band change: the next step may then cross the switch
        let mut force_through = false;
        let mut last_rejected = false;
        // error of the last accepted step, for the controller's stabilisation
        let mut err_old: f64 = 1e-4;
        // ḟ at the current point from the last accepted step's interpolant, and how far (s) a
        // restart may move the state by the Taylor step with it (None: no such step yet)
        let mut fdot = [0.0; N];
        let mut move_reach: Option<f64> = None;
        // (h, err) of the last accepted step if it was a plain one (not aimed, not a restart)
        let mut previous_plain: Option<(f64, f64)> = None;
        // the first accepted step after the last restart across a falling / rising switch
        let mut first_after_restart: [Option<f64>; 2] = [None, None];
        let mut restart_direction: Option<usize> = None;
        // the current point is a switch (just restarted) or the step is aimed at one: the
        // local error may then grow like h^{5/2} (F ∝ δ^{3/2} at contact), not h^5
        let mut after_switch = false;
        while t < t_end {
            self.check_budget(&stats, t, h)?;
            h = h_plan;
            let mut aimed = false;
            if switching && !force_through {
                let mut target = sys.predict_switch(t, &y, &k1, h);
                if let Some(a) = located.take() {
                    let tau = a - t;
                    target = Some(target.map_or(tau, |p| p.min(tau)));
                }
                if let Some(tau) = target {
                    let reach = move_reach.map_or(EULER_REACH * h_plan, |r| r.min(0.5 * h_plan));
                    if tau <= reach {
                        let state = (&mut t, &mut y, &mut k1);
                        if let Some(direction) = Self::restart_across(
                            sys, sink, state, &fdot, tau, t_end, &mut sw, &mut stats,
                        )? {
                            // start the new piece with the step that worked after the last
                            // switch of this direction (a contact closing starts like
                            // F ∝ s^{3/2}, which the controller would otherwise learn by
                            // rejections every time)
                            if let Some(h_known) = first_after_restart[direction] {
                                h_plan = h_plan.min(h_known);
                            }
                            restart_direction = Some(direction);
                            move_reach = None;
                            after_switch = true;
                            previous_plain = None;
                            // the new branch starts a new smooth problem: restart the
                            // controller as at t0 (Hairer's starting step, one RHS call)
                            err_old = 1e-4;
                            continue;
                        }
                        force_through = true;
                    } else if tau < h {
                        h = tau * (1.0 - AIM_SHORT);
                        aimed = true;
                    }
                }
            }
            let last = t + h >= t_end - 1e-12 * span;
            if last {
                h = t_end - t;
            }
            let t1 = if last { t_end } else { t + h };
            let (view, rcont, err) = self.trial_step(sys, (t, &y, &k1), h, t1)?;
            stats.rhs_evaluations += 6;
            let (y1, k7) = (view.y1, view.f1);
            if !err.is_finite() || !y1.iter().all(|v| v.is_finite()) {
                // treat as a failed step; a system that keeps producing NaN ends in underflow
                stats.rejected_steps += 1;
                h_plan = h * 0.2;
                last_rejected = true;
                if h_plan < h_min {
                    return Err(SolveError::NonFinite { time: t });
                }
                continue;
            }
            if switching {
                sys.switch_bands(t1, &y1, &mut sw.trial);
                if sw.changed() && !force_through {
                    // The step crossed a switch: find it on the interpolant, land on it.
                    stats.rejected_steps += 1;
                    let (a, _) = Self::locate_switch(sys, &view, &sw);
                    located = Some(a);
                    if h_plan < h_min {
                        return Err(SolveError::StepSizeUnderflow { time: t, step: h });
                    }
                    continue;
                }
            }
            if err <= 1.0 {
                sys.commit_step()
                    .map_err(|fault| SolveError::Rhs { time: t1, fault })?;
                stats.steps += 1;
                sink.step(sys, &view)?;
                if force_through {
                    std::mem::swap(&mut sw.at_start, &mut sw.trial);
                    force_through = false;
                }
                move_reach = Some(self.taylor_reach(&rcont, &y1, h, &mut fdot));
                let plain = !aimed && !after_switch;
                if let Some(direction) = restart_direction.take() {
                    first_after_restart[direction] = Some(h);
                }
                after_switch = false;
                t = t1;
                y = y1;
                k1 = k7;
                let previous = previous_plain.filter(|_| plain);
                let fac = accepted_factor(h, err, err_old, previous, last_rejected);
                err_old = err.max(1e-4);
                previous_plain = plain.then_some((h, err.max(1e-2)));
                h_plan = self.next_step(h, fac, aimed, h_plan);
                last_rejected = false;
            } else {
                stats.rejected_steps += 1;
                h_plan = rejected_step(h, err, after_switch || aimed);
                last_rejected = true;
                if h_plan < h_min {
                    return Err(SolveError::StepSizeUnderflow {
                        time: t,
                        step: h_plan,
                    });
                }
            }
        }
        Ok((y, stats))
    });
}
