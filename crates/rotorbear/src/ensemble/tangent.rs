//! The variational equations of several runs in SIMD lanes: the alignment indices (SALI,
//! GALI_2, GALI_3) and the tangent largest exponent of up to [`LANES`] sweep points at once.
//!
//! [`crate::analysis::alignment::flow_indices`] integrates a rotor's state with K deviation
//! vectors by [`crate::solver::TangentRk4`]: four right-hand sides with the bearing stiffness
//! matrix per step (each ball's stiffness dF/dδ from `model::force_and_stiffness`: the closed
//! form on the elastic branch, a one-sided difference of the force off it), the
//! Komvopoulos–Ye saltations after each step
//! (`Variational::saltation`), a renormalisation every `steps_per_renormalisation` steps. Here
//! the lanes of one [`super::Family`] do the same together, and **each lane computes exactly
//! what the scalar path computes**: the ball loop is written out in AVX intrinsics with the
//! lane contact forms of [`super::lanes`] and their closed-form stiffness on the elastic
//! branch (nearly always; [`super::lanes::LaneContact::stiffness_at_avx`]) — the same bits
//! as the scalar law's `elastic_force_stiffness`; a lane off it takes the law's own
//! elastoplastic branch at δ and δ + 10⁻⁶ δ or the scalar `force_and_stiffness` itself. The
//! Jacobian–vector products and RK4 stages repeat
//! `TangentRk4`'s arithmetic operation for operation (plain lane loops the compiler vectorises);
//! the saltations and the renormalisations (rare, and per lane) are the scalar code's.
//!
//! One change of order, none of result: the scalar path evaluates each step's end state twice
//! — the saltation's regimes, then the next step's first stage at the same time and state —
//! and the lanes once, keeping the saltation's faults (which come first) apart from the
//! stage's (which the scalar path meets only if a next step in the same interval follows; the
//! next interval evaluates its first stage afresh, as the scalar path does).
//!
//! Like [`crate::analysis::alignment::flow_indices_from_step`], the lanes walk their runs'
//! step grid from the window's first step ([`TangentPlan`]'s `grid_origin` and `first_step`:
//! the step times `n·dt` and the phase clocks as the simulation left them,
//! [`Rotors::set_time_grid_walked`]), one walk for all renormalisation intervals, so each lane
//! integrates its run's sampled trajectory bit for bit.
//!
//! A sweep's lane group need not integrate its window twice: [`Keeper`] rides along the
//! simulation's RK4 lanes from the window's first step, hands every ball of every evaluation to
//! [`tangent_ball`] from the force's own lane-form values (the stiffness the variational
//! equations need, the records of the saltations), and keeps the bearing stiffness sums, the
//! saltation candidates and each lane's first stage fault in a [`WindowStore`]. Since the
//! simulation's trajectory is the one the variational equations follow, [`replay`] then
//! integrates only the deviation vectors from the store, with [`integrate`]'s arithmetic, checks
//! and saltations, and gives its results bit for bit. A store is capped at
//! [`WindowStore::MAX_BYTES`]; beyond it, and wherever the store does not cover a run's plan,
//! the separate integration runs.
//!
//! Lanes run where the CPU has AVX2; elsewhere every run takes the scalar path.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]
// The lane integration is x86-64 only; elsewhere every run takes the scalar path.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use super::lanes::{LaneContact, LaneLaw, Rotors, V};
use super::{family, Family, LANES};
use crate::analysis::alignment::{initial_deviations, vector_count, AlignmentIndices, Tracker};
use crate::analysis::{run_tangent_plan, TangentPlan};
use crate::case::Case;
use crate::contact::{ContactFault, Regime};
use crate::model::{force_and_stiffness, needs_saltation, RotorBearing, RotorFault};
use crate::solver::SolveError;
use crate::Result;

/// One run's variational integration for [`alignment`].
pub(crate) struct TangentRun<'a> {
    /// The case (its model is built from it).
    pub case: &'a Case,
    /// What to integrate ([`crate::analysis::tangent_plan`]).
    pub plan: TangentPlan,
    /// The simulation's kept window, if its lanes kept one ([`crate::ensemble::run_keeping`]).
    pub kept: Option<Kept>,
}

/// What runs sharing lanes must have in common: the model family and the schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Key {
    family: Family,
    start_time_bits: u64,
    step_bits: u64,
    steps_per_renormalisation: u64,
    transient: usize,
    renormalisations: usize,
    /// The kept window's address (0: none): the runs of one kept group replay together.
    store: usize,
}

fn key(run: &TangentRun<'_>, model: &RotorBearing) -> Option<Key> {
    let s = run.plan.settings;
    Some(Key {
        store: run
            .kept
            .as_ref()
            .map_or(0, |k| std::rc::Rc::as_ptr(&k.store) as usize),
        family: family(run.case, model)?,
        start_time_bits: run.plan.start_time.to_bits(),
        step_bits: s.step.to_bits(),
        steps_per_renormalisation: s.steps_per_renormalisation.max(1),
        transient: s.transient_renormalisations,
        renormalisations: s.renormalisations,
    })
}

/// The alignment indices of every run: result `i` is what
/// [`crate::analysis::rotor_alignment_indices`] returns for run `i`, bit for bit. Consecutive
/// runs of one family and schedule share lanes (groups of up to [`LANES`]) where the CPU has
/// AVX2; the rest run one by one on the scalar path.
pub(crate) fn alignment(runs: &[TangentRun<'_>]) -> Vec<Result<AlignmentIndices>> {
    let lanes_available = super::Isa::Avx2.is_available();
    let mut models: Vec<Option<Result<RotorBearing>>> = runs
        .iter()
        .map(|r| Some(RotorBearing::from_case(r.case)))
        .collect();
    let keys: Vec<Option<Key>> = runs
        .iter()
        .zip(&models)
        .map(|(r, m)| match m {
            Some(Ok(m)) if lanes_available => key(r, m),
            _ => None,
        })
        .collect();
    let mut out: Vec<Result<AlignmentIndices>> = Vec::with_capacity(runs.len());
    for group in super::lane_groups(&keys) {
        let group_runs = &runs[group.clone()];
        let store = group_runs[0].kept.as_ref().map(|k| &k.store);
        let replayable = store.is_some_and(|store| {
            keys[group.start].is_some()
                && group_runs.iter().all(|r| {
                    r.kept
                        .as_ref()
                        .is_some_and(|k| std::rc::Rc::ptr_eq(&k.store, store))
                        && store.covers(&r.plan)
                })
        });
        if !replayable && group.len() == 1 {
            out.push(run_tangent_plan(
                runs[group.start].case,
                &runs[group.start].plan,
            ));
            continue;
        }
        let lane_models: Vec<RotorBearing> = models[group.clone()]
            .iter_mut()
            .map(|m| match m.take() {
                Some(Ok(m)) => m,
                _ => unreachable!("runs with a key have a model"),
            })
            .collect();
        if replayable {
            let lanes_of: Vec<usize> = group_runs
                .iter()
                .map(|r| r.kept.as_ref().expect("checked").lane)
                .collect();
            let store = store.expect("checked");
            out.extend(replay_group(group_runs, &lanes_of, store, lane_models));
        } else {
            out.extend(run_group(&runs[group], lane_models));
        }
    }
    out
}

/// 2 ≤ runs.len() ≤ LANES runs of one [`Key`], with their models.
fn run_group(runs: &[TangentRun<'_>], models: Vec<RotorBearing>) -> Vec<Result<AlignmentIndices>> {
    let k = runs.len();
    debug_assert!((2..=LANES).contains(&k));
    // padding lanes repeat the first run; their results are dropped
    let pick = |l: usize| if l < k { l } else { 0 };
    let models: Vec<RotorBearing> = (0..LANES).map(|l| models[pick(l)].clone()).collect();
    let plans: [TangentPlan; LANES] = std::array::from_fn(|l| runs[pick(l)].plan);
    let rotors = Rotors::new(&models);
    let law = super::lanes::lane_law(&rotors.contacts);
    let mut lanes = LaneTangent::new(rotors, models, &plans);
    // SAFETY: the caller checked that the CPU has AVX2.
    unsafe { integrate_avx2(&mut lanes, &law, &plans[0]) };
    lanes.finish(&plans[0], k)
}

/// The ball records of an evaluation at a step's end, for the saltations.
struct StepEnd {
    /// Interference of each ball and lane.
    delta: Vec<V>,
    /// `Regime as u8` of each ball and lane.
    regime: Vec<[u8; LANES]>,
    /// cos and sin of the cage angle of each lane.
    cage_phase: [V; 2],
    /// The first ball (index, fault) whose regime could not be evaluated: the saltation fails.
    saltation_fault: [Option<(usize, ContactFault)>; LANES],
    /// The first ball whose force and stiffness could not be evaluated: the next step's first
    /// stage fails.
    stage_fault: [Option<(usize, ContactFault)>; LANES],
}

impl StepEnd {
    /// An evaluation with the cage phase (cos, sin) of each lane begins: no faults yet.
    fn begin(&mut self, cage_phase: [V; 2]) {
        self.cage_phase = cage_phase;
        self.saltation_fault = [None; LANES];
        self.stage_fault = [None; LANES];
    }

    fn new(balls: usize) -> Self {
        StepEnd {
            delta: vec![[0.0; LANES]; balls],
            regime: vec![[0; LANES]; balls],
            cage_phase: [[0.0; LANES]; 2],
            saltation_fault: [None; LANES],
            stage_fault: [None; LANES],
        }
    }
}

/// The lanes' state, deviation vectors and records.
struct LaneTangent {
    rotors: Rotors,
    /// Each lane's model (saltation kicks, error messages).
    models: Vec<RotorBearing>,
    y: [V; 4],
    /// Deviation vector v, component i, lane l: `w[v][i][l]`.
    w: [[V; 4]; 3],
    /// Vectors each lane integrates (2 or 3, `vector_count`).
    vectors: [usize; LANES],
    trackers: Vec<Tracker<4>>,
    end: StepEnd,
    /// The records of the evaluations inside a step (their stage faults stop a lane).
    scratch: StepEnd,
    /// The saltation's record of the previous step end (`RotorBearing::saltation_balls`).
    previous_delta: Vec<V>,
    previous_regime: Vec<[u8; LANES]>,
}

impl LaneTangent {
    /// The lanes of `rotors` (built from `models`) at the start of `plans`.
    fn new(rotors: Rotors, models: Vec<RotorBearing>, plans: &[TangentPlan; LANES]) -> Self {
        let n = rotors.offsets.len();
        let mut lanes = LaneTangent {
            rotors,
            models,
            y: std::array::from_fn(|i| std::array::from_fn(|l| plans[l].start_state[i])),
            w: [[[0.0; LANES]; 4]; 3],
            vectors: std::array::from_fn(|l| vector_count(&plans[l].metric)),
            trackers: plans.iter().map(|p| Tracker::new(p.metric)).collect(),
            end: StepEnd::new(n),
            scratch: StepEnd::new(n),
            previous_delta: vec![[0.0; LANES]; n],
            previous_regime: vec![[Regime::NoContact as u8; LANES]; n],
        };
        for l in 0..LANES {
            let w: [[f64; 4]; 3] = if lanes.vectors[l] == 3 {
                initial_deviations::<4, 3>(&plans[l].metric)
            } else {
                let [a, b] = initial_deviations::<4, 2>(&plans[l].metric);
                // a third vector of zeros stays zero and is never read
                [a, b, [0.0; 4]]
            };
            lanes.set_deviations(l, &w);
        }
        lanes
    }

    /// The results of the first `k` lanes after `plan`'s integration: the indices, or the
    /// error that stopped the lane.
    fn finish(self, plan: &TangentPlan, k: usize) -> Vec<Result<AlignmentIndices>> {
        let s = plan.settings;
        let span = s.renormalisations as f64 * (s.steps_per_renormalisation.max(1) as f64 * s.step);
        let LaneTangent {
            mut rotors,
            models,
            trackers,
            ..
        } = self;
        trackers
            .into_iter()
            .take(k)
            .enumerate()
            .map(|(l, tracker)| match rotors.faults[l].take() {
                Some(fault) => Err(crate::simulate::solve_error(&models[l], fault)),
                None => Ok(tracker.finish(span)),
            })
            .collect()
    }

    fn deviations(&self, l: usize) -> [[f64; 4]; 3] {
        std::array::from_fn(|v| std::array::from_fn(|i| self.w[v][i][l]))
    }

    fn set_deviations(&mut self, l: usize, w: &[[f64; 4]; 3]) {
        for v in 0..3 {
            for i in 0..4 {
                self.w[v][i][l] = w[v][i];
            }
        }
    }

    /// `Variational::saltation` of lane `l` at the step end `(t, y)` from the records in
    /// `self.end` (the first call only records); a fault stops the lane.
    fn saltation(&mut self, l: usize, t: f64, first: bool) {
        let y = [self.y[0][l], self.y[1][l], self.y[2][l], self.y[3][l]];
        let mut w = self.deviations(l);
        let k = self.vectors[l];
        let (cc, sc) = (self.end.cage_phase[0][l], self.end.cage_phase[1][l]);
        let fault_ball = self.end.saltation_fault[l].map(|(j, _)| j);
        for j in 0..self.rotors.offsets.len() {
            if fault_ball == Some(j) {
                let (_, fault) = self.end.saltation_fault[l].expect("a fault at this ball");
                self.rotors.fail(
                    l,
                    SolveError::Rhs {
                        time: t,
                        fault: RotorFault { ball: j + 1, fault },
                    },
                );
                return;
            }
            let (previous, regime) = (
                Regime::ALL[self.previous_regime[j][l] as usize],
                Regime::ALL[self.end.regime[j][l] as usize],
            );
            if first || !needs_saltation(previous, regime) {
                continue;
            }
            let (co, so) = self.rotors.offsets[j];
            let ct = cc * co - sc * so;
            let st = sc * co + cc * so;
            let deltas = (self.previous_delta[j][l], self.end.delta[j][l]);
            if let Err(fault) = self.models[l].kick_ball(j, (ct, st), deltas, t, &y, &mut w[..k]) {
                self.rotors.fail(l, SolveError::Rhs { time: t, fault });
                return;
            }
        }
        self.set_deviations(l, &w);
    }

    /// Whether any running lane needs [`LaneTangent::saltation`] at this step end: a regime
    /// fault, or a ball whose regime changed to or from an elastoplastic one (codes ≥ 2,
    /// eight lanes at a time in one word).
    fn saltation_lanes(&self) -> u64 {
        let mut lanes = 0u64;
        for (now, before) in self.end.regime.iter().zip(&self.previous_regime) {
            lanes |= saltation_flags(*now, *before);
        }
        for l in 0..LANES {
            if self.end.saltation_fault[l].is_some() {
                lanes |= 1 << (8 * l);
            }
        }
        lanes & self.rotors.alive
    }
}

/// Byte l is 1 where lane l's ball went from regime code `before[l]` to `now[l]` with a force
/// jump (`needs_saltation`: changed, to or from an elastoplastic regime, codes ≥ 2), eight
/// lanes at a time in one word.
#[inline(always)]
fn saltation_flags(now: [u8; LANES], before: [u8; LANES]) -> u64 {
    const ONES: u64 = u64::from_ne_bytes([1; LANES]);
    let (now, before) = (u64::from_ne_bytes(now), u64::from_ne_bytes(before));
    // codes are 0..=4: three bits a byte
    let changed = now ^ before;
    let changed = (changed | (changed >> 1) | (changed >> 2)) & ONES;
    let either = now | before;
    let plastic = ((either >> 1) | (either >> 2)) & ONES;
    changed & plastic
}

/// The rotor's `∂f/∂y` in every lane, by its two rows that are not constant. For the state
/// (x, ẋ, y, ẏ) it is
///
/// ```text
/// [    0       1       0      0  ]
/// [ −kxx/m   −c/m   −kxy/m    0  ]    x: the row of ẍ
/// [    0       0       0      1  ]
/// [ −kxy/m     0    −kyy/m  −c/m ]    y: the row of ÿ
/// ```
///
/// with the bearing stiffness sums k (N/m), the mass m and the damping c.
#[derive(Clone, Copy)]
struct LaneJacobian {
    /// ∂ẍ/∂(x, ẋ, y).
    x: [V; 3],
    /// ∂ÿ/∂(x, y, ẏ).
    y: [V; 3],
}

impl LaneJacobian {
    const ZERO: LaneJacobian = LaneJacobian {
        x: [[0.0; LANES]; 3],
        y: [[0.0; LANES]; 3],
    };
}

/// `out = y + a·k` in every lane.
#[inline(always)]
fn stage(out: &mut [V; 4], y: &[V; 4], a: f64, k: &[V; 4]) {
    for i in 0..4 {
        for l in 0..LANES {
            out[i][l] = y[i][l] + a * k[i][l];
        }
    }
}

/// The group's integration compiled for AVX2.
///
/// # Safety
/// The CPU has AVX2.
#[cfg(target_arch = "x86_64")]
#[multiversion::target("x86_64+avx2")]
unsafe fn integrate_avx2(lanes: &mut LaneTangent, law: &LaneLaw, plan: &TangentPlan) {
    match law {
        LaneLaw::Ky(c) => integrate(lanes, c, plan),
        LaneLaw::Hertz(c) => integrate(lanes, c, plan),
        LaneLaw::HertzSeries(c) => integrate(lanes, c, plan),
    }
}

#[cfg(not(target_arch = "x86_64"))]
unsafe fn integrate_avx2(_: &mut LaneTangent, _: &LaneLaw, _: &TangentPlan) {
    unreachable!("lanes run only where the CPU has AVX2")
}

/// `flow_indices_k` over the lanes: intervals of `TangentRk4::integrate` with the saltations,
/// each followed by the trackers' renormalisation.
///
/// # Safety
/// AVX2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn integrate<C: LaneContact>(lanes: &mut LaneTangent, law: &C, plan: &TangentPlan) {
    let s = plan.settings;
    let (origin, first, h) = (plan.grid_origin, plan.first_step, s.step);
    let m = s.steps_per_renormalisation.max(1);
    let total = s.transient_renormalisations + s.renormalisations;
    let zero = [[0.0; LANES]; 4];
    let mut jac = LaneJacobian::ZERO;
    let (mut jac2, mut jac3, mut jac4) = (jac, jac, jac);
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (zero, zero, zero, zero, zero);
    let mut first_end = true;
    // one walk of the run's step grid, from its step `first` (`flow_indices_from_step`)
    lanes
        .rotors
        .set_time_grid_walked(origin, 0.5 * h, 2 * first);
    for k in 0..total {
        if lanes.rotors.alive == 0 {
            return;
        }
        let start = first + k as u64 * m;
        let ta = origin + start as f64 * h;
        lanes.rotors.rhs_jacobian_avx(
            law,
            ta,
            &lanes.y,
            &mut k1,
            &mut jac,
            &mut lanes.scratch,
            false,
        );
        for step in 0..m {
            let t = origin + (start + step) as f64 * h;
            let t_mid = t + 0.5 * h;
            let t_next = origin + (start + step + 1) as f64 * h;
            let scratch = &mut lanes.scratch;
            stage(&mut tmp, &lanes.y, 0.5 * h, &k1);
            lanes
                .rotors
                .rhs_jacobian_avx(law, t_mid, &tmp, &mut k2, &mut jac2, scratch, false);
            stage(&mut tmp, &lanes.y, 0.5 * h, &k2);
            lanes
                .rotors
                .rhs_jacobian_avx(law, t_mid, &tmp, &mut k3, &mut jac3, scratch, false);
            stage(&mut tmp, &lanes.y, h, &k3);
            lanes
                .rotors
                .rhs_jacobian_avx(law, t_next, &tmp, &mut k4, &mut jac4, scratch, false);
            let sixth = h / 6.0;
            for i in 0..4 {
                for l in 0..LANES {
                    lanes.y[i][l] += sixth * (k1[i][l] + 2.0 * (k2[i][l] + k3[i][l]) + k4[i][l]);
                }
            }
            advance_deviations(&mut lanes.w, [&jac, &jac2, &jac3, &jac4], h);
            // `TangentRk4::integrate`'s check, on the vectors the lane integrates
            let mut infinite = infinite_deviations(&lanes.w, &lanes.vectors);
            for l in 0..LANES {
                for i in 0..4 {
                    infinite[l] |= !lanes.y[i][l].is_finite();
                }
            }
            for l in 0..LANES {
                if infinite[l] {
                    lanes.rotors.fail(l, SolveError::NonFinite { time: t_next });
                }
            }
            // the step end: the saltations' regimes and the next step's first stage at once
            let LaneTangent { rotors, y, end, .. } = &mut *lanes;
            rotors.rhs_jacobian_avx(law, t_next, y, &mut k1, &mut jac, end, true);
            for l in Rotors::lanes_of(lanes.saltation_lanes()) {
                lanes.saltation(l, t_next, first_end);
            }
            first_end = false;
            std::mem::swap(&mut lanes.previous_delta, &mut lanes.end.delta);
            std::mem::swap(&mut lanes.previous_regime, &mut lanes.end.regime);
            if step + 1 < m {
                for l in 0..LANES {
                    if let Some((j, fault)) = lanes.end.stage_fault[l] {
                        lanes.rotors.fail(
                            l,
                            SolveError::Rhs {
                                time: t_next,
                                fault: RotorFault { ball: j + 1, fault },
                            },
                        );
                    }
                }
            }
            if lanes.rotors.alive == 0 {
                return;
            }
        }
        lanes.renormalise(k, &s, origin + (start + m) as f64 * h);
    }
}

/// One RK4 step of `h` of the deviation vectors `w` of every lane, with the Jacobians of the
/// step's four stages: `TangentRk4`'s arithmetic, operation for operation, in AVX registers
/// (four lanes at a time, one vector's stages without leaving them).
///
/// The products `J·v` leave out the terms of the Jacobian's constant zeros and ones
/// ([`LaneJacobian`]): `mat_vec`'s sum in its order without them is the same number whenever
/// it is not zero (adding ±0 to a non-zero sum or multiplying by 1 changes nothing), so only
/// the sign of an exact zero can differ, which no norm, product or sum of the deviation
/// vectors sees.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn advance_deviations(w: &mut [[V; 4]; 3], jac: [&LaneJacobian; 4], h: f64) {
    use super::lanes::{load, store};
    let (half_h, full_h) = (_mm256_set1_pd(0.5 * h), _mm256_set1_pd(h));
    let (sixth, two) = (_mm256_set1_pd(h / 6.0), _mm256_set1_pd(2.0));
    let zero = _mm256_setzero_pd();
    for half in 0..2 {
        let mut rows = [[[zero; 3]; 2]; 4];
        for (r, j) in rows.iter_mut().zip(jac) {
            for c in 0..3 {
                r[0][c] = load(&j.x[c], half);
                r[1][c] = load(&j.y[c], half);
            }
        }
        for wv in w.iter_mut() {
            let mut w0 = [zero; 4];
            for i in 0..4 {
                w0[i] = load(&wv[i], half);
            }
            let k1 = jacobian_times(&rows[0], &w0);
            let k2 = jacobian_times(&rows[1], &stage_avx(&w0, half_h, &k1));
            let k3 = jacobian_times(&rows[2], &stage_avx(&w0, half_h, &k2));
            let k4 = jacobian_times(&rows[3], &stage_avx(&w0, full_h, &k3));
            for i in 0..4 {
                let sum = _mm256_add_pd(
                    _mm256_add_pd(k1[i], _mm256_mul_pd(two, _mm256_add_pd(k2[i], k3[i]))),
                    k4[i],
                );
                store(
                    &mut wv[i],
                    half,
                    _mm256_add_pd(w0[i], _mm256_mul_pd(sixth, sum)),
                );
            }
        }
    }
}

/// `J·v` of four lanes with `J`'s rows of ẍ and ÿ ([`LaneJacobian`]).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn jacobian_times(rows: &[[__m256d; 3]; 2], v: &[__m256d; 4]) -> [__m256d; 4] {
    let [[a, b, c], [d, e, f]] = *rows;
    [
        v[1],
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(a, v[0]), _mm256_mul_pd(b, v[1])),
            _mm256_mul_pd(c, v[2]),
        ),
        v[3],
        _mm256_add_pd(
            _mm256_add_pd(_mm256_mul_pd(d, v[0]), _mm256_mul_pd(e, v[2])),
            _mm256_mul_pd(f, v[3]),
        ),
    ]
}

/// `y + a·k` of four lanes.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn stage_avx(y: &[__m256d; 4], a: __m256d, k: &[__m256d; 4]) -> [__m256d; 4] {
    let mut out = *y;
    for i in 0..4 {
        out[i] = _mm256_add_pd(y[i], _mm256_mul_pd(a, k[i]));
    }
    out
}

/// The lanes with a non-finite component in one of the deviation vectors they integrate.
#[inline(always)]
fn infinite_deviations(w: &[[V; 4]; 3], vectors: &[usize; LANES]) -> [bool; LANES] {
    let mut infinite = [false; LANES];
    for l in 0..LANES {
        for i in 0..4 {
            for v in 0..3 {
                infinite[l] |= (v < vectors[l]) & !w[v][i][l].is_finite();
            }
        }
    }
    infinite
}

impl LaneTangent {
    /// `flow_indices_k`'s renormalisation and records after interval `k` of the schedule `s`,
    /// which ends at `time` (the error time of a lane whose vectors cannot be normalised).
    fn renormalise(
        &mut self,
        k: usize,
        s: &crate::analysis::lyapunov::RenormalisationSchedule,
        time: f64,
    ) {
        let interval = s.steps_per_renormalisation.max(1) as f64 * s.step;
        let averaging = k >= s.transient_renormalisations;
        let j = (k + 1).saturating_sub(s.transient_renormalisations);
        for l in Rotors::lanes_of(self.rotors.alive) {
            let mut w = self.deviations(l);
            let at = (k + 1) as f64 * interval;
            let averaging_time = j as f64 * interval;
            let ok = if self.vectors[l] == 3 {
                self.trackers[l].record(&mut w, at, averaging, averaging_time)
            } else {
                let mut two = [w[0], w[1]];
                let ok = self.trackers[l].record(&mut two, at, averaging, averaging_time);
                [w[0], w[1]] = two;
                ok
            };
            if ok {
                self.set_deviations(l, &w);
            } else {
                self.rotors.fail(l, SolveError::NonFinite { time });
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// `sum + term` in the lanes of `mask`, `sum` in the others.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn masked_add(sum: __m256d, term: __m256d, mask: __m256d) -> __m256d {
    _mm256_blendv_pd(sum, _mm256_add_pd(sum, term), mask)
}

/// Ball `j`'s part of the variational equations, from its geometry (δ, touching
/// mask) and the lane form's values at δ on the halves where a lane touches: (force,
/// stiffness) per half, as `force_and_stiffness` gives them — the closed form on the elastic
/// branch ([`LaneContact::stiffness_at_avx`]), [`slow_stiffness`] for the lanes off it. Its
/// interference and regime go to `rec`, and so does the first fault of each kind (the
/// caller decides what a fault stops).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn tangent_ball<C: LaneContact>(
    rotors: &Rotors,
    law: &C,
    j: usize,
    delta: &[__m256d; 2],
    touching: &[__m256d; 2],
    values: &[[__m256d; 6]; 2],
    touched: [bool; 2],
    rec: &mut StepEnd,
) -> ([__m256d; 2], [__m256d; 2]) {
    use super::lanes::{load, store, BYTE_MASKS};
    let zero = _mm256_setzero_pd();
    let mut force = [zero; 2];
    let mut stiffness = [zero; 2];
    // the form's unmasked Q and intermediate at δ, for `off_branch`
    let mut raw = [[zero; 2]; 2];
    let (mut slow_bits, mut elastic_bits) = (0, 0);
    for h in 0..2 {
        // a half no lane of which touches has no force: its divisions are skipped
        if touched[h] {
            // `force_and_stiffness` on the elastic branch
            let at = &values[h];
            let (k, elastic) = law.stiffness_at_avx(h, delta[h], at);
            raw[0][h] = at[4];
            raw[1][h] = at[5];
            force[h] = _mm256_and_pd(elastic, at[0]);
            stiffness[h] = _mm256_and_pd(elastic, k);
            slow_bits |= _mm256_movemask_pd(_mm256_andnot_pd(elastic, touching[h])) << (4 * h);
            elastic_bits |= _mm256_movemask_pd(elastic) << (4 * h);
        }
    }
    let slow = BYTE_MASKS[slow_bits as usize] & rotors.alive;
    // Regime::Elastic is 1, Regime::NoContact 0
    rec.regime[j] = BYTE_MASKS[elastic_bits as usize].to_ne_bytes();
    for h in 0..2 {
        store(&mut rec.delta[j], h, delta[h]);
    }
    if slow != 0 {
        let (mut fa, mut ka, mut da) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut ra = [[0.0; LANES]; 2];
        for h in 0..2 {
            store(&mut fa, h, force[h]);
            store(&mut ka, h, stiffness[h]);
            store(&mut da, h, delta[h]);
            for (r, x) in ra.iter_mut().zip(&raw) {
                store(r, h, x[h]);
            }
        }
        for l in Rotors::lanes_of(slow) {
            let raw = [ra[0][l], ra[1][l]];
            let (f, regime, k) = slow_stiffness(rotors, law, (j, l), da[l], raw, rec);
            (fa[l], ka[l]) = (f, k);
            rec.regime[j][l] = regime as u8;
        }
        force = [load(&fa, 0), load(&fa, 1)];
        stiffness = [load(&ka, 0), load(&ka, 1)];
    }
    (force, stiffness)
}

/// Adds ball stiffness `k` at angle (cos θ, sin θ) = (`ct`, `st`) to the bearing stiffness sums
/// [kxx, kxy, kyy] of the lanes where the ball is loaded (δ > 0, as in the scalar loop).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn add_stiffness(
    sums: &mut [[__m256d; 2]; 3],
    delta: &[__m256d; 2],
    ct: &[__m256d; 2],
    st: &[__m256d; 2],
    k: &[__m256d; 2],
) {
    let zero = _mm256_setzero_pd();
    for h in 0..2 {
        let loaded = _mm256_cmp_pd::<_CMP_GT_OQ>(delta[h], zero);
        let k = k[h];
        sums[0][h] = masked_add(
            sums[0][h],
            _mm256_mul_pd(_mm256_mul_pd(k, ct[h]), ct[h]),
            loaded,
        );
        sums[1][h] = masked_add(
            sums[1][h],
            _mm256_mul_pd(_mm256_mul_pd(k, ct[h]), st[h]),
            loaded,
        );
        sums[2][h] = masked_add(
            sums[2][h],
            _mm256_mul_pd(_mm256_mul_pd(k, st[h]), st[h]),
            loaded,
        );
    }
}

/// (force, regime, stiffness) of ball `j` of lane `l` at `delta` off the elastic branch:
/// `force_and_stiffness`'s difference straight from the lane form's values at δ and
/// δ + h (`raw`: unmasked Q and intermediate at δ, [`LaneContact::off_branch`]; those at
/// δ + h from [`LaneContact::raw_at`]) when both lie in one regime the form evaluates
/// itself, else the scalar `force_and_stiffness`
/// (a NaN interference is a non-finite fault). A fault is recorded in `rec` (the first of
/// each kind: the regime's, which stops a saltation, and the stiffness's, which stops a
/// stage); a faulting ball contributes nothing.
#[inline(never)]
fn slow_stiffness<C: LaneContact>(
    rotors: &Rotors,
    law: &C,
    (j, l): (usize, usize),
    delta: f64,
    raw: [f64; 2],
    rec: &mut StepEnd,
) -> (f64, Regime, f64) {
    let h = crate::model::STIFFNESS_STEP * delta;
    if let Some((f, regime, _)) = law.off_branch(l, delta, raw[0], raw[1]) {
        let (q_above, aux_above) = law.raw_at(l, delta + h);
        // δ is not elastic (else the lane were not here), so `elastic_force_stiffness` is
        // None and `force_and_stiffness` compares the two regimes
        if let Some((fu, regime_above, _)) = law.off_branch(l, delta + h, q_above, aux_above) {
            if regime == regime_above {
                return (f, regime, (fu - f) / h);
            }
        }
    }
    let contact = &rotors.contacts[l];
    let result = if delta > 0.0 {
        force_and_stiffness(contact, delta)
    } else {
        Err(ContactFault::NonFinite)
    };
    match result {
        Ok(r) => r,
        Err(fault) => {
            // the saltation evaluates the regime of δ > 0 only (NaN: no contact)
            let regime = if delta > 0.0 {
                contact.evaluate_summary(delta).map(|r| r.1)
            } else {
                Ok(Regime::NoContact)
            };
            let regime = match regime {
                Ok(r) => r,
                Err(f) => {
                    rec.saltation_fault[l].get_or_insert((j, f));
                    Regime::NoContact
                }
            };
            rec.stage_fault[l].get_or_insert((j, fault));
            (0.0, regime, 0.0)
        }
    }
}

impl Rotors {
    /// `Variational::rhs_jacobian` of [`RotorBearing`] in every lane: `f(t, y)` into `dydt`,
    /// `∂f/∂y` into `jac` (its constant entries too). The ball loop in AVX registers (two of
    /// four lanes per quantity) with the lane contact's force and stiffness at δ
    /// ([`tangent_ball`]). The balls' interference and regime and the first faults go to
    /// `rec` (see [`StepEnd`]); at a step end (`at_end`) they stay there for the saltations
    /// and the next stage, elsewhere a stage fault stops its lane.
    ///
    /// # Safety
    /// AVX.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    unsafe fn rhs_jacobian_avx<C: LaneContact>(
        &mut self,
        law: &C,
        t: f64,
        y: &[V; 4],
        dydt: &mut [V; 4],
        jac: &mut LaneJacobian,
        rec: &mut StepEnd,
        at_end: bool,
    ) {
        use super::lanes::{ball_geometry_avx, load, store};
        let [cw, sw, cc, sc] = self.phases(t);
        rec.begin([cc, sc]);
        let (cc, sc) = ([load(&cc, 0), load(&cc, 1)], [load(&sc, 0), load(&sc, 1)]);
        let x = [load(&y[0], 0), load(&y[0], 1)];
        let yy = [load(&y[2], 0), load(&y[2], 1)];
        let clearance = [load(&self.clearance, 0), load(&self.clearance, 1)];
        let zero = _mm256_setzero_pd();
        let (mut fx, mut fy) = ([zero; 2], [zero; 2]);
        let mut k_sums = [[zero; 2]; 3];
        for j in 0..self.offsets.len() {
            let [ct, st, delta, touching] =
                ball_geometry_avx(self.offsets[j], [cc, sc], [x, yy], clearance);
            let mut values = [[zero; 6]; 2];
            let mut touched = [false; 2];
            for h in 0..2 {
                if _mm256_movemask_pd(touching[h]) != 0 {
                    (values[h], touched[h]) = (law.fast_avx(h, delta[h]), true);
                }
            }
            let (force, stiffness) =
                tangent_ball(self, law, j, &delta, &touching, &values, touched, rec);
            for h in 0..2 {
                // only balls with δ > 0 add to the sums, as in the scalar loop
                let loaded = _mm256_cmp_pd::<_CMP_GT_OQ>(delta[h], zero);
                fx[h] = masked_add(fx[h], _mm256_mul_pd(force[h], ct[h]), loaded);
                fy[h] = masked_add(fy[h], _mm256_mul_pd(force[h], st[h]), loaded);
            }
            add_stiffness(&mut k_sums, &delta, &ct, &st, &stiffness);
        }
        if !at_end {
            self.fail_stage_faults(rec, t);
        }
        let mut sums = [[0.0; LANES]; 5];
        for h in 0..2 {
            store(&mut sums[0], h, fx[h]);
            store(&mut sums[1], h, fy[h]);
            store(&mut sums[2], h, k_sums[0][h]);
            store(&mut sums[3], h, k_sums[1][h]);
            store(&mut sums[4], h, k_sums[2][h]);
        }
        let [fx, fy, kxx, kxy, kyy] = sums;
        for l in 0..LANES {
            let inv_m = self.inv_mass[l];
            let a_u = self.unbalance_acceleration[l];
            let damping = self.damping[l];
            dydt[0][l] = y[1][l];
            dydt[1][l] = self.gravity[l] + a_u * cw[l] - (fx[l] + damping * y[1][l]) * inv_m;
            dydt[2][l] = y[3][l];
            dydt[3][l] = a_u * sw[l] - (fy[l] + damping * y[3][l]) * inv_m;
        }
        self.jacobian(&[kxx, kxy, kyy], jac);
    }

    /// `∂f/∂y` of every lane from the bearing stiffness sums [kxx, kxy, kyy] (N/m) with the
    /// mass and damping terms: `RotorBearing::rhs_jacobian`'s entries.
    #[inline(always)]
    fn jacobian(&self, [kxx, kxy, kyy]: &[V; 3], jac: &mut LaneJacobian) {
        for l in 0..LANES {
            let inv_m = self.inv_mass[l];
            let c = self.damping[l] * inv_m;
            jac.x[0][l] = -kxx[l] * inv_m;
            jac.x[1][l] = -c;
            jac.x[2][l] = -kxy[l] * inv_m;
            jac.y[0][l] = -kxy[l] * inv_m;
            jac.y[1][l] = -kyy[l] * inv_m;
            jac.y[2][l] = -c;
        }
    }

    /// Stops each running lane whose evaluation at `t` recorded a stage fault in `rec`.
    fn fail_stage_faults(&mut self, rec: &StepEnd, t: f64) {
        for l in 0..LANES {
            if let Some((j, fault)) = rec.stage_fault[l] {
                self.fail(
                    l,
                    SolveError::Rhs {
                        time: t,
                        fault: RotorFault { ball: j + 1, fault },
                    },
                );
            }
        }
    }
}

/// What the variational equations need of a lane group's simulation over the steady window,
/// kept by [`Keeper`] as the simulation evaluates it, so that [`alignment`] integrates the
/// deviation vectors without integrating the state again ([`replay`]): the bearing stiffness
/// sums of every RK4 evaluation, the step ends where a saltation may apply, and each lane's
/// first stage fault. The sums are those [`Rotors::rhs_jacobian_avx`] computes at the same
/// times and states (the simulation's trajectory is the one the variational equations
/// follow, bit for bit, `flow_indices_from_step`), so the replay gives the separate
/// integration's results bit for bit.
pub(crate) struct WindowStore {
    /// Step of the first kept evaluation (the window's first step).
    first_step: u64,
    /// The simulation's RK4 step (s).
    step: f64,
    /// [kxx, kxy, kyy] of each lane at stages 1–4 of step `first_step + s`, index s (a step's
    /// entry is pushed at its first stage, the end of the step before).
    jacobians: Vec<[[V; 3]; 4]>,
    /// Step ends with a saltation candidate (a regime change with a force jump, or a regime
    /// fault), in step order.
    events: Vec<SaltationEvent>,
    /// (previous δ, δ, previous regime, regime) of each ball of each event, `balls` per event.
    ball_records: Vec<(f64, f64, u8, u8)>,
    balls: usize,
    /// Each lane's first stage fault: (step, time, ball index, fault).
    stage_faults: [Option<(u64, f64, usize, ContactFault)>; LANES],
}

/// One lane's step end for [`LaneTangent::saltation`].
struct SaltationEvent {
    /// The step it ends.
    step: u64,
    lane: usize,
    /// State at the step end.
    y: [f64; 4],
    /// (cos, sin) of the cage angle there.
    cage_phase: (f64, f64),
    /// The first ball whose regime could not be evaluated.
    fault: Option<(usize, ContactFault)>,
    /// Index of its first ball record.
    first_record: usize,
}

/// The kept window of one lane of a group, for [`alignment`].
#[derive(Clone)]
pub(crate) struct Kept {
    pub store: std::rc::Rc<WindowStore>,
    pub lane: usize,
}

impl WindowStore {
    /// The largest store a lane group keeps (bytes of stiffness sums, 768 a step): 87 381
    /// window steps, 2.9 s at `solver.dt` = 1/30 000 s. Longer windows take the separate
    /// integration, so a sweep worker never holds more than this on top of its samples.
    pub(crate) const MAX_BYTES: u64 = 64 << 20;

    /// Whether the store of a simulation of `steps` steps kept from step `first_step` stays
    /// within [`WindowStore::MAX_BYTES`].
    pub(crate) fn fits(first_step: u64, steps: u64) -> bool {
        let entries = steps.saturating_sub(first_step) + 1;
        entries.saturating_mul(std::mem::size_of::<[[V; 3]; 4]>() as u64) <= Self::MAX_BYTES
    }

    /// An empty store for evaluations from step `first_step` to the end of a simulation of
    /// `steps` steps of `step` with `balls` balls.
    pub(crate) fn new(first_step: u64, steps: u64, step: f64, balls: usize) -> Self {
        let len = steps.saturating_sub(first_step) as usize + 1;
        WindowStore {
            first_step,
            step,
            jacobians: Vec::with_capacity(len),
            events: Vec::new(),
            ball_records: Vec::new(),
            balls,
            stage_faults: [None; LANES],
        }
    }

    /// Whether `plan`'s integration lies inside what was kept.
    fn covers(&self, plan: &TangentPlan) -> bool {
        let s = plan.settings;
        let steps = (s.transient_renormalisations + s.renormalisations) as u64
            * s.steps_per_renormalisation.max(1);
        plan.grid_origin == 0.0
            && s.step.to_bits() == self.step.to_bits()
            && plan.first_step == self.first_step
            && steps < self.jacobians.len() as u64
    }

    /// Keeps the sums of evaluation `stage` (1–4) of step `step` (stage 1 starts its entry).
    #[inline(always)]
    fn keep(&mut self, step: u64, stage: u8, sums: [V; 3]) {
        if stage == 1 {
            let zero = [[0.0; LANES]; 3];
            self.jacobians.push([sums, zero, zero, zero]);
        } else {
            let i = (step - self.first_step) as usize;
            self.jacobians[i][stage as usize - 1] = sums;
        }
    }
}

/// The [`super::kernel::Evaluator`] that keeps a [`WindowStore`] from the window's first step
/// on: those evaluations hand each ball to [`TangentBalls`] (the stiffness the variational
/// equations need, computed from the force's own intermediates), the others are the plain
/// right-hand side.
pub(crate) struct Keeper {
    pub store: WindowStore,
    /// The records of the evaluation in progress and of the last step end.
    current: StepEnd,
    previous: StepEnd,
}

impl Keeper {
    pub(crate) fn new(store: WindowStore) -> Self {
        let n = store.balls;
        Keeper {
            store,
            current: StepEnd::new(n),
            previous: StepEnd::new(n),
        }
    }

    /// After a kept evaluation of stage `stage` of step `n` at `t` (stage 1 at the state `y`
    /// that ends step n − 1): the saltation candidates of that step end, the stage faults.
    fn harvest(&mut self, rotors: &Rotors, n: u64, stage: u8, t: f64, y: &[V; 4]) {
        let store = &mut self.store;
        if stage == 1 && n > store.first_step {
            let cur = &self.current;
            let mut lanes = 0u64;
            for (now, before) in cur.regime.iter().zip(&self.previous.regime) {
                lanes |= saltation_flags(*now, *before);
            }
            for l in 0..LANES {
                if cur.saltation_fault[l].is_some() {
                    lanes |= 1 << (8 * l);
                }
            }
            for l in Rotors::lanes_of(lanes & rotors.alive) {
                store.events.push(SaltationEvent {
                    step: n - 1,
                    lane: l,
                    y: [y[0][l], y[1][l], y[2][l], y[3][l]],
                    cage_phase: (cur.cage_phase[0][l], cur.cage_phase[1][l]),
                    fault: cur.saltation_fault[l],
                    first_record: store.ball_records.len(),
                });
                for j in 0..store.balls {
                    store.ball_records.push((
                        self.previous.delta[j][l],
                        cur.delta[j][l],
                        self.previous.regime[j][l],
                        cur.regime[j][l],
                    ));
                }
            }
        }
        for l in Rotors::lanes_of(rotors.alive) {
            if let Some((j, fault)) = self.current.stage_fault[l] {
                store.stage_faults[l].get_or_insert((n, t, j, fault));
            }
        }
        if stage == 1 {
            std::mem::swap(&mut self.previous, &mut self.current);
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl super::kernel::Evaluator for Keeper {
    #[inline(always)]
    unsafe fn rhs<E: super::kernel::Eval, C: LaneContact>(
        &mut self,
        rotors: &mut Rotors,
        law: &C,
        t: f64,
        y: &[V; 4],
        dydt: &mut [V; 4],
        record: bool,
        step: u64,
        stage: u8,
    ) {
        if step < self.store.first_step {
            return E::rhs(rotors, law, t, y, dydt, record);
        }
        let zero = _mm256_setzero_pd();
        let mut balls = TangentBalls {
            rec: &mut self.current,
            sums: [[zero; 2]; 3],
        };
        rotors.rhs_avx_with(law, t, y, dydt, record, &mut balls);
        let mut sums = [[0.0; LANES]; 3];
        for (out, sum) in sums.iter_mut().zip(&balls.sums) {
            for h in 0..2 {
                super::lanes::store(out, h, sum[h]);
            }
        }
        self.store.keep(step, stage, sums);
        self.harvest(rotors, step, stage, t, y);
    }
}

/// The stiffness part of [`Rotors::rhs_jacobian_avx`] as a [`super::lanes::BallHook`]: each
/// ball's [`tangent_ball`] into the bearing stiffness sums, its records into `rec`.
#[cfg(target_arch = "x86_64")]
struct TangentBalls<'a> {
    rec: &'a mut StepEnd,
    sums: [[__m256d; 2]; 3],
}

#[cfg(target_arch = "x86_64")]
impl super::lanes::BallHook for TangentBalls<'_> {
    const ON: bool = true;

    #[inline(always)]
    fn begin(&mut self, cage_phase: [V; 2]) {
        self.rec.begin(cage_phase);
    }

    #[inline(always)]
    unsafe fn ball<C: LaneContact>(
        &mut self,
        rotors: &Rotors,
        law: &C,
        _t: f64,
        j: usize,
        geometry: &[[__m256d; 2]; 4],
        values: &[[__m256d; 6]; 2],
        touched: [bool; 2],
    ) {
        let [ct, st, delta, touching] = geometry;
        let (_, stiffness) =
            tangent_ball(rotors, law, j, delta, touching, values, touched, self.rec);
        add_stiffness(&mut self.sums, delta, ct, st, &stiffness);
    }
}

/// The group's RK4 lanes on AVX2 with `keeper` keeping the window.
///
/// # Safety
/// The CPU has AVX2.
#[cfg(target_arch = "x86_64")]
#[multiversion::target("x86_64+avx2")]
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn rk4_keeping(
    rotors: &mut Rotors,
    law: &LaneLaw,
    t0: f64,
    y0: [V; 4],
    h: f64,
    steps: u64,
    sink: &mut dyn super::kernel::LaneSink,
    keeper: &mut Keeper,
) -> [V; 4] {
    super::kernel::rk4_law_with::<super::kernel::Avx, _>(
        rotors, law, t0, y0, h, steps, sink, keeper,
    )
}

/// The runs of one kept lane group (`kept[i]` is run i's lane) from their [`WindowStore`]:
/// result `i` is what [`run_tangent_plan`] gives for run `i`, bit for bit.
fn replay_group(
    runs: &[TangentRun<'_>],
    lanes_of: &[usize],
    store: &WindowStore,
    models: Vec<RotorBearing>,
) -> Vec<Result<AlignmentIndices>> {
    // lanes without a run here repeat the first run's model and plan and stay stopped
    let run_of: [Option<usize>; LANES] =
        std::array::from_fn(|l| lanes_of.iter().position(|&k| k == l));
    let pick = |l: usize| run_of[l].unwrap_or(0);
    let models: Vec<RotorBearing> = (0..LANES).map(|l| models[pick(l)].clone()).collect();
    let plans: [TangentPlan; LANES] = std::array::from_fn(|l| runs[pick(l)].plan);
    let mut lanes = LaneTangent::new(Rotors::new(&models), models, &plans);
    lanes.rotors.alive = run_of
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_some())
        .fold(0, |m, (l, _)| m | 0xff << (8 * l));
    // SAFETY: a store is kept only where the CPU has AVX2.
    unsafe { replay_avx2(&mut lanes, store, &plans[lanes_of[0]]) };
    let mut by_lane: Vec<Option<Result<AlignmentIndices>>> = lanes
        .finish(&plans[lanes_of[0]], LANES)
        .into_iter()
        .map(Some)
        .collect();
    lanes_of
        .iter()
        .map(|&l| by_lane[l].take().expect("one result per lane"))
        .collect()
}

/// [`replay`] compiled for AVX2 (its lane loops vectorise).
///
/// # Safety
/// The CPU has AVX2.
#[cfg(target_arch = "x86_64")]
#[multiversion::target("x86_64+avx2")]
unsafe fn replay_avx2(lanes: &mut LaneTangent, store: &WindowStore, plan: &TangentPlan) {
    replay(lanes, store, plan)
}

#[cfg(not(target_arch = "x86_64"))]
unsafe fn replay_avx2(_: &mut LaneTangent, _: &WindowStore, _: &TangentPlan) {
    unreachable!("stores are kept only where the CPU has AVX2")
}

/// [`integrate`] from a [`WindowStore`]: the same deviation-vector arithmetic with the kept
/// stiffness sums, the same checks, saltations and renormalisations in the same order; no
/// state integration (the kept evaluations were at the run's own states).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn replay(lanes: &mut LaneTangent, store: &WindowStore, plan: &TangentPlan) {
    let s = plan.settings;
    let (origin, first, h) = (plan.grid_origin, plan.first_step, s.step);
    let m = s.steps_per_renormalisation.max(1);
    let total = s.transient_renormalisations + s.renormalisations;
    let mut jac = [LaneJacobian::ZERO; 4];
    let mut events = store.events.iter().peekable();
    let mut first_end = true;
    for k in 0..total {
        if lanes.rotors.alive == 0 {
            return;
        }
        let start = first + k as u64 * m;
        for n in start..start + m {
            let t_next = origin + (n + 1) as f64 * h;
            // a stage of this step that could not be evaluated (the first fault of the lane)
            for l in 0..LANES {
                if let Some((step, time, j, fault)) = store.stage_faults[l] {
                    if step == n {
                        lanes.rotors.fail(
                            l,
                            SolveError::Rhs {
                                time,
                                fault: RotorFault { ball: j + 1, fault },
                            },
                        );
                    }
                }
            }
            let kept = &store.jacobians[(n - store.first_step) as usize];
            for (jac, sums) in jac.iter_mut().zip(kept) {
                lanes.rotors.jacobian(sums, jac);
            }
            advance_deviations(&mut lanes.w, [&jac[0], &jac[1], &jac[2], &jac[3]], h);
            let infinite = infinite_deviations(&lanes.w, &lanes.vectors);
            for l in 0..LANES {
                if infinite[l] {
                    lanes.rotors.fail(l, SolveError::NonFinite { time: t_next });
                }
            }
            while let Some(event) = events.next_if(|e| e.step <= n) {
                if event.step < n || !lanes.rotors.is_alive(event.lane) {
                    continue;
                }
                lanes.load_event(store, event);
                lanes.saltation(event.lane, t_next, first_end);
            }
            first_end = false;
            if lanes.rotors.alive == 0 {
                return;
            }
        }
        lanes.renormalise(k, &s, origin + (start + m) as f64 * h);
    }
}

impl LaneTangent {
    /// The step end of `event` into lane `event.lane`'s state and records.
    fn load_event(&mut self, store: &WindowStore, event: &SaltationEvent) {
        let l = event.lane;
        for i in 0..4 {
            self.y[i][l] = event.y[i];
        }
        (self.end.cage_phase[0][l], self.end.cage_phase[1][l]) = event.cage_phase;
        self.end.saltation_fault[l] = event.fault;
        let records = &store.ball_records[event.first_record..event.first_record + store.balls];
        for (j, &(previous, now, previous_regime, regime)) in records.iter().enumerate() {
            self.previous_delta[j][l] = previous;
            self.end.delta[j][l] = now;
            self.previous_regime[j][l] = previous_regime;
            self.end.regime[j][l] = regime;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{self, lyapunov::RenormalisationSchedule};
    use crate::simulate::{self, Recorder};

    fn case(duration: f64, sets: &[(&str, &str)]) -> Case {
        let mut c = Case::builtin("paper-6804").unwrap();
        c.set("simulation.duration", &duration.to_string()).unwrap();
        for (k, v) in sets {
            c.set(k, v).unwrap();
        }
        c
    }

    /// Each case's plan as the sweep makes it (from a scalar run's steady window), with the
    /// largest number of elastoplastic balls the run's window saw.
    fn plans(cases: &[Case]) -> Vec<(TangentPlan, u32)> {
        cases
            .iter()
            .map(|c| {
                let mut rec = Recorder::new(analysis::window_start(c), 1);
                let report = simulate::run(c, &mut rec).unwrap();
                let plan = analysis::tangent_plan(c, &rec.samples)
                    .expect("the case asks for the tangent indices")
                    .unwrap();
                (plan, report.steady.max_elastoplastic_balls)
            })
            .collect()
    }

    /// Every field of a result or an error, every bit (Debug prints the shortest round-trip
    /// form of each number).
    fn text<T: std::fmt::Debug>(r: &Result<T>) -> String {
        format!("{r:?}")
    }

    /// Whether the lanes run on this CPU; the tests comparing them with the scalar path say
    /// so and stop where they do not (the scalar path would be compared with itself).
    fn lanes_run() -> bool {
        let on = super::super::Isa::Avx2.is_available();
        if !on {
            eprintln!("no AVX2 on this CPU: the variational lanes do not run, test skipped");
        }
        on
    }

    /// `cases` simulated by [`crate::ensemble::run_keeping`], each recording its steady window:
    /// (the recorders, the reports, the kept windows).
    #[allow(clippy::type_complexity)]
    fn simulate_keeping(
        cases: &[Case],
    ) -> (
        Vec<Recorder>,
        Vec<Result<simulate::RunReport>>,
        Vec<Option<Kept>>,
    ) {
        let mut recorders: Vec<Recorder> = cases
            .iter()
            .map(|c| Recorder::new(analysis::window_start(c), 1))
            .collect();
        let mut runs: Vec<super::super::Run> = cases
            .iter()
            .zip(recorders.iter_mut())
            .map(|(c, r)| super::super::Run::new(c, r))
            .collect();
        let (reports, kept) = super::super::run_keeping(&mut runs);
        drop(runs);
        (recorders, reports, kept)
    }

    /// Lane groups of the other contact forms: Hertz, the groove geometry with Hertz (three
    /// runs), the whole deflection on one race.
    fn other_form_groups() -> Vec<Vec<Case>> {
        let group = |masses: &[&str], sets: &[(&str, &str)]| -> Vec<Case> {
            masses
                .iter()
                .map(|m| {
                    let mut all = sets.to_vec();
                    all.push(("rotor.mass", m));
                    case(0.2, &all)
                })
                .collect()
        };
        vec![
            group(&["1.2", "2.8"], &[("contact.law", "hertz")]),
            group(
                &["1.2", "2.8", "2.0"],
                &[("contact.law", "hertz"), ("contact.geometry", "groove")],
            ),
            group(&["1.5", "2.4"], &[("contact.deflection_sharing", "whole")]),
        ]
    }

    /// Lanes against the scalar integration of each run; returns the scalar results.
    fn assert_lanes_match(runs: &[TangentRun<'_>]) -> Vec<Result<AlignmentIndices>> {
        let lanes = alignment(runs);
        let scalar: Vec<Result<AlignmentIndices>> = runs
            .iter()
            .map(|r| run_tangent_plan(r.case, &r.plan))
            .collect();
        assert_eq!(lanes.len(), runs.len());
        for (i, (a, b)) in lanes.iter().zip(&scalar).enumerate() {
            assert_eq!(text(a), text(b), "run {i} differs");
        }
        scalar
    }

    #[test]
    fn the_saltation_flags_are_needs_saltation_of_every_pair_of_regimes() {
        for now in Regime::ALL {
            for before in Regime::ALL {
                let mut n = [0u8; LANES];
                let mut b = [0u8; LANES];
                // the pair in lane 5, other pairs elsewhere
                n[5] = now as u8;
                b[5] = before as u8;
                let flags = saltation_flags(n, b);
                assert_eq!(
                    (flags >> 40) & 0xff,
                    needs_saltation(before, now) as u64,
                    "{before:?} -> {now:?}"
                );
                assert_eq!(flags & !(0xff << 40), 0);
            }
        }
        // every lane at once
        let n = [0, 1, 2, 3, 4, 4, 1, 2];
        let b = [4, 2, 1, 3, 0, 2, 0, 2];
        let flags = saltation_flags(n, b).to_ne_bytes();
        for l in 0..LANES {
            let expected = needs_saltation(Regime::ALL[b[l] as usize], Regime::ALL[n[l] as usize]);
            assert_eq!(flags[l], expected as u8, "lane {l}");
        }
    }

    #[test]
    fn lane_alignment_indices_through_the_elastoplastic_onset_equal_the_scalar_ones() {
        if !lanes_run() {
            return;
        }
        // undamped masses around the onset: elastic lanes, and lanes whose balls cross the
        // Q = 1.78 and 21 boundaries (saltations) in the window; ten runs make a full group
        // of eight and a second group of two
        let cases: Vec<Case> = [1.0, 1.2, 1.46, 1.6, 1.8, 2.0, 2.2, 2.3, 2.45, 2.6]
            .iter()
            .map(|m| case(0.3, &[("rotor.mass", &m.to_string())]))
            .collect();
        let planned = plans(&cases);
        assert!(planned.iter().any(|(_, n)| *n == 0));
        assert!(planned.iter().any(|(_, n)| *n > 0), "no elastoplastic lane");
        let runs: Vec<TangentRun> = cases
            .iter()
            .zip(&planned)
            .map(|(case, (plan, _))| TangentRun {
                case,
                plan: *plan,
                kept: None,
            })
            .collect();
        let scalar = assert_lanes_match(&runs);
        assert!(scalar.iter().all(|r| r.is_ok()));
    }

    #[test]
    fn lanes_with_their_own_speed_damping_law_and_geometry_equal_the_scalar_ones() {
        if !lanes_run() {
            return;
        }
        let mut groups: Vec<Vec<Case>> = vec![vec![
            case(0.2, &[("rotor.damping", "0"), ("speed.rpm", "2500")]),
            case(0.2, &[("rotor.damping", "40"), ("speed.rpm", "3100")]),
            case(0.2, &[("bearing.clearance", "2e-6"), ("rotor.mass", "2.2")]),
            case(
                0.2,
                &[("contact.yield_stress", "60e6"), ("rotor.mass", "1.9")],
            ),
        ]];
        groups.extend(other_form_groups());
        for cases in &groups {
            let planned = plans(cases);
            let runs: Vec<TangentRun> = cases
                .iter()
                .zip(&planned)
                .map(|(case, (plan, _))| TangentRun {
                    case,
                    plan: *plan,
                    kept: None,
                })
                .collect();
            assert!(assert_lanes_match(&runs).iter().all(|r| r.is_ok()));
        }
    }

    #[test]
    fn failing_lanes_two_vector_lanes_and_other_schedules_give_the_scalar_results_in_order() {
        if !lanes_run() {
            return;
        }
        let c = case(0.3, &[("rotor.mass", "1.5")]);
        let (good, _) = plans(std::slice::from_ref(&c))[0];
        let with = |f: &dyn Fn(&mut TangentPlan)| {
            let mut p = good;
            f(&mut p);
            p
        };
        let other = case(0.3, &[("solver.method", "dopri5")]);
        let runs = [
            // two deviation vectors: the velocity components of the metric are zero
            with(&|p| p.metric = [p.metric[0], 0.0, p.metric[2], 0.0]),
            good,
            // a rotor thrown at the race at 20 m/s: the interference passes the ball radius
            with(&|p| p.start_state = [0.0, 20.0, 0.0, 0.0]),
            // a start beyond the ball radius: the first evaluation faults
            with(&|p| p.start_state = [4e-3, 0.0, 0.0, 0.0]),
            // a state that overflows: a non-finite deviation vector
            with(&|p| p.start_state = [0.0, 1e300, 0.0, 1e300]),
            with(&|p| p.metric = [p.metric[0], 1e-300, p.metric[2], 0.0]),
        ]
        .map(|plan| TangentRun {
            case: &c,
            plan,
            kept: None,
        })
        .into_iter()
        .chain([
            // another schedule and a scalar-only case split the lane groups
            TangentRun {
                kept: None,
                case: &c,
                plan: with(&|p| {
                    p.settings = RenormalisationSchedule {
                        steps_per_renormalisation: p.settings.steps_per_renormalisation / 2,
                        ..p.settings
                    }
                }),
            },
            TangentRun {
                case: &other,
                plan: good,
                kept: None,
            },
            TangentRun {
                case: &c,
                plan: good,
                kept: None,
            },
        ])
        .collect::<Vec<_>>();
        let scalar = assert_lanes_match(&runs);
        let errors: Vec<String> = scalar
            .iter()
            .filter_map(|r| r.as_ref().err().map(|e| e.to_string()))
            .collect();
        assert!(errors.len() >= 2, "{errors:?}");
        assert_eq!(
            scalar[0].as_ref().unwrap().gali3,
            Vec::new(),
            "two vectors give no GALI_3"
        );
    }

    /// Rotors thrown at the race at speeds and renormalisation intervals chosen so that the
    /// first fault falls at every kind of evaluation: RK4 stages, step ends inside an interval
    /// and at its end; each lane's error is the scalar one, its time to the bit.
    #[test]
    fn lanes_fault_where_and_when_the_scalar_path_faults() {
        if !lanes_run() {
            return;
        }
        let c = case(0.3, &[("rotor.mass", "1.5")]);
        let (good, _) = plans(std::slice::from_ref(&c))[0];
        let h = good.settings.step;
        let mut kinds = std::collections::BTreeSet::new();
        for m in [1, 3] {
            let plans: Vec<TangentPlan> = (0..16)
                .map(|i| {
                    let mut p = good;
                    let v = 6.0 + 2.3 * i as f64;
                    p.start_state = [0.0, v * (i as f64).cos(), 0.0, v * (i as f64).sin()];
                    p.settings.steps_per_renormalisation = m;
                    p
                })
                .collect();
            let runs: Vec<TangentRun> = plans
                .iter()
                .map(|&plan| TangentRun {
                    case: &c,
                    plan,
                    kept: None,
                })
                .collect();
            for r in assert_lanes_match(&runs) {
                let time = match r {
                    Err(crate::Error::ContactOutOfRange { time, .. }) => time,
                    other => panic!("expected a contact fault: {other:?}"),
                };
                let steps = (time - good.start_time) / h;
                kinds.insert(
                    if steps.fract().abs() > 1e-6 && (1.0 - steps.fract()).abs() > 1e-6 {
                        "mid-step"
                    } else if (steps.round() as u64).is_multiple_of(m) {
                        "interval end"
                    } else {
                        "step end"
                    },
                );
            }
        }
        assert_eq!(kinds.len(), 3, "{kinds:?}");
    }

    #[test]
    fn analyze_all_gives_what_analyze_gives_for_each_run() {
        if !lanes_run() {
            return;
        }
        let cases = [
            case(0.3, &[("rotor.mass", "1.2")]),
            case(0.3, &[("rotor.mass", "2.0"), ("analysis.envelope", "true")]),
            case(0.3, &[("rotor.mass", "2.4")]),
            // the scalar path: DOPRI5 (whose indices are still RK4's), no exponent, the
            // two-trajectory exponent
            case(0.3, &[("solver.method", "dopri5")]),
            case(0.3, &[("analysis.lyapunov", "false")]),
            case(0.3, &[("contact.unloading", "true"), ("rotor.mass", "2.0")]),
            case(0.3, &[("rotor.mass", "1.6")]),
            // too short a window for the indices: the analysis's own error
            case(0.02, &[("rotor.mass", "1.6")]),
        ];
        let windows: Vec<Vec<simulate::StoredSample>> = cases
            .iter()
            .map(|c| {
                let mut rec = Recorder::new(analysis::window_start(c), 1);
                simulate::run(c, &mut rec).unwrap();
                rec.samples
            })
            .collect();
        let runs: Vec<(&Case, &[simulate::StoredSample])> = cases
            .iter()
            .zip(&windows)
            .map(|(c, w)| (c, &w[..]))
            .collect();
        let all = crate::ensemble::analyze_all(&runs);
        for (i, ((c, w), got)) in runs.iter().zip(&all).enumerate() {
            assert_eq!(text(got), text(&analysis::analyze(c, w)), "run {i}");
        }
        assert!(all[7].is_err() && all[..7].iter().all(|r| r.is_ok()));
        assert!(all[1].as_ref().unwrap().envelope.is_some());
        // no exponent; the two-trajectory exponent
        assert!(all[4].as_ref().unwrap().lyapunov.is_none());
        let two = all[5].as_ref().unwrap();
        assert!(two.alignment.is_none() && two.lyapunov.is_some());
    }

    /// Lane groups simulated with their window kept ([`crate::ensemble::run_keeping`]) give,
    /// from the kept window alone, the alignment indices and exponents of the separate
    /// integration of the variational equations (scalar and lanes), bit for bit: undamped
    /// lanes whose balls cross the Komvopoulos–Ye boundaries (saltations, elastic lanes
    /// beside them), own speeds and damping, Hertz, groove and whole-deflection forms, a lane
    /// that fails in the simulation, a group of one and a partial group.
    #[test]
    fn kept_windows_replay_the_separate_integration_bit_for_bit() {
        if !lanes_run() {
            return;
        }
        let mut groups: Vec<Vec<Case>> = vec![
            [1.0, 1.46, 1.6, 1.8, 2.0, 2.2, 2.45, 2.6, 1.5, 1.7]
                .iter()
                .map(|m| case(0.3, &[("rotor.mass", &m.to_string())]))
                .collect(),
            vec![
                case(0.2, &[("rotor.damping", "0"), ("speed.rpm", "2500")]),
                case(0.2, &[("rotor.damping", "40"), ("speed.rpm", "3100")]),
                case(0.2, &[("bearing.clearance", "2e-6"), ("rotor.mass", "2.2")]),
                // thrown at the race: the interference passes the ball radius, the run fails
                {
                    let mut c = case(0.2, &[("rotor.mass", "1.9")]);
                    c.simulation.initial_state = [0.0, 40.0, 0.0, 0.0];
                    c
                },
                case(
                    0.2,
                    &[("contact.yield_stress", "60e6"), ("rotor.mass", "1.9")],
                ),
            ],
        ];
        groups.extend(other_form_groups());
        let mut replayed = 0;
        for cases in &groups {
            let (recorders, reports, kept) = simulate_keeping(cases);
            let windows: Vec<(&Case, &[simulate::StoredSample])> = cases
                .iter()
                .zip(&reports)
                .zip(&recorders)
                .map(|((c, report), rec)| match report {
                    Ok(_) => (c, &rec.samples[..]),
                    Err(_) => (c, &[][..]),
                })
                .collect();
            // a group of one and a partial group replay from the same store
            for (lo, hi) in [(0, windows.len()), (1, 2), (0, windows.len().min(3))] {
                let (w, k) = (&windows[lo..hi], &kept[lo..hi]);
                let from_store = crate::ensemble::alignment_all_kept(w, k);
                let separate = crate::ensemble::alignment_runs::alignment_all(w);
                for (i, (a, b)) in from_store.iter().zip(&separate).enumerate() {
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "run {}", lo + i);
                }
                for ((case, samples), k) in w.iter().zip(k) {
                    if let Some(k) = k {
                        let plan = analysis::tangent_plan(case, samples).unwrap().unwrap();
                        assert!(k.store.covers(&plan), "the store covers the plan");
                        replayed += 1;
                    }
                }
                // and each is the scalar integration's
                for ((case, samples), b) in w.iter().zip(&separate) {
                    if let Some(Ok(plan)) = analysis::tangent_plan(case, samples) {
                        let scalar = run_tangent_plan(case, &plan);
                        assert_eq!(format!("{:?}", b.as_ref().unwrap()), format!("{scalar:?}"));
                    }
                }
            }
            let failed = reports.iter().filter(|r| r.is_err()).count();
            assert_eq!(kept.iter().filter(|k| k.is_none()).count(), failed);
        }
        assert!(replayed > 0);
    }

    /// A window longer than [`WindowStore::MAX_BYTES`] allows is not kept: the runs take the
    /// separate integration (the same results), so a long window costs no more memory than
    /// before.
    #[test]
    fn windows_beyond_the_store_limit_are_not_kept() {
        if !lanes_run() {
            return;
        }
        let cases: Vec<Case> = ["1.5", "2.0"]
            .iter()
            .map(|m| case(6.0, &[("rotor.damping", "30"), ("rotor.mass", m)]))
            .collect();
        let first = analysis::tangent_first_step(&cases[0]).unwrap();
        let steps = (6.0 / cases[0].solver.dt).round() as u64;
        assert!(!WindowStore::fits(first, steps));
        assert!(WindowStore::fits(first, first + 80_000));
        let (_, reports, kept) = simulate_keeping(&cases);
        assert!(reports.iter().all(|r| r.is_ok()));
        assert!(kept.iter().all(|k| k.is_none()));
    }

    proptest::proptest! {
        /// One step of the deviation vectors in AVX with the Jacobian's two rows equals
        /// `TangentRk4`'s step with the full 4 × 4 Jacobian and `solver::mat_vec` (its sums
        /// in order, the constant zeros and ones included), bit for bit but for the sign of
        /// an exact zero.
        #[test]
        fn the_deviation_step_is_tangent_rk4s_with_the_full_jacobian(
            seed in proptest::prelude::any::<u64>(),
            h in 1e-6f64..1e-3,
            zeros in 0u32..4,
        ) {
            if !lanes_run() {
                return Ok(());
            }
            // a simple generator: the values of stiffness sums, masses and deviations span
            // several decades and both signs; with `zeros`, some are exact zeros
            let mut state = seed | 1;
            let mut next = |scale: f64| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                if zeros > 0 && state % 7 < zeros as u64 {
                    0.0
                } else {
                    scale * (2.0 * u - 1.0) * 10f64.powf(4.0 * u - 2.0)
                }
            };
            let stage_jacs: Vec<[[[f64; 4]; 4]; LANES]> = (0..4)
                .map(|_| {
                    std::array::from_fn(|_| {
                        let (kxx, kxy, kyy) = (next(1e7), next(1e6), next(1e7));
                        let (inv_m, c) = (1.0 / (1.0 + next(1.0).abs()), next(50.0));
                        [
                            [0.0, 1.0, 0.0, 0.0],
                            [-kxx * inv_m, -c, -kxy * inv_m, 0.0],
                            [0.0, 0.0, 0.0, 1.0],
                            [-kxy * inv_m, 0.0, -kyy * inv_m, -c],
                        ]
                    })
                })
                .collect();
            let mut w = [[[0.0; LANES]; 4]; 3];
            for v in w.iter_mut().flatten().flatten() {
                *v = next(1.0);
            }
            // TangentRk4's arithmetic, lane by lane
            let expected: Vec<[[f64; 4]; 3]> = (0..LANES)
                .map(|l| {
                    let j = |s: usize| stage_jacs[s][l];
                    std::array::from_fn(|v| {
                        let w0: [f64; 4] = std::array::from_fn(|i| w[v][i][l]);
                        let at = |a: f64, k: &[f64; 4]| std::array::from_fn(|i| w0[i] + a * k[i]);
                        let k1 = crate::solver::mat_vec(&j(0), &w0);
                        let k2 = crate::solver::mat_vec(&j(1), &at(0.5 * h, &k1));
                        let k3 = crate::solver::mat_vec(&j(2), &at(0.5 * h, &k2));
                        let k4 = crate::solver::mat_vec(&j(3), &at(h, &k3));
                        std::array::from_fn(|i| {
                            w0[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
                        })
                    })
                })
                .collect();
            let rows: Vec<LaneJacobian> = stage_jacs
                .iter()
                .map(|lanes| {
                    let mut jac = LaneJacobian::ZERO;
                    for (l, full) in lanes.iter().enumerate() {
                        for c in 0..3 {
                            jac.x[c][l] = full[1][[0, 1, 2][c]];
                            jac.y[c][l] = full[3][[0, 2, 3][c]];
                        }
                    }
                    jac
                })
                .collect();
            // SAFETY: lanes_run() checked AVX2.
            unsafe { advance_deviations(&mut w, [&rows[0], &rows[1], &rows[2], &rows[3]], h) };
            for l in 0..LANES {
                for v in 0..3 {
                    for i in 0..4 {
                        let (got, want) = (w[v][i][l], expected[l][v][i]);
                        proptest::prop_assert!(
                            got.to_bits() == want.to_bits() || (got == 0.0 && want == 0.0),
                            "lane {l}, vector {v}, component {i}: {got:e} against {want:e}"
                        );
                    }
                }
            }
        }
    }
}
