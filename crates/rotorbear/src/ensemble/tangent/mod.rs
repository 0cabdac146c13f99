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
//! lane contact forms of [`super::contact_forms`] and their closed-form stiffness on the elastic
//! branch (nearly always; [`super::lane_contact::LaneContact::stiffness_at_avx`]) — the same bits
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
//! [`LaneRotors::set_time_grid_walked`]), one walk for all renormalisation intervals, so each lane
//! integrates its run's sampled trajectory bit for bit.
//!
//! A sweep's lane group need not integrate its window twice: [`WindowKeeper`] rides along the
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

mod integration;
mod jacobian;
mod state;
mod store;
#[cfg(test)]
mod tests;

#[cfg(target_arch = "x86_64")]
pub(crate) use store::rk4_keeping;
pub(crate) use store::{KeptWindow, WindowKeeper, WindowStore};

use super::contact_forms::lane_law;
use super::rotor_rhs::LaneRotors;
use super::{family, Family, LANES};
use crate::analysis::alignment::AlignmentIndices;
use crate::analysis::{run_tangent_plan, TangentPlan};
use crate::case::Case;
use crate::model::RotorBearing;
use crate::Result;
use integration::{integrate_avx2, replay_avx2};
use state::LaneTangent;

/// One run's variational integration for [`alignment`].
pub(crate) struct TangentRun<'a> {
    /// The case (its model is built from it).
    pub case: &'a Case,
    /// What to integrate ([`crate::analysis::tangent_plan`]).
    pub plan: TangentPlan,
    /// The simulation's kept window, if its lanes kept one ([`crate::ensemble::run_keeping`]).
    pub kept: Option<KeptWindow>,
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
    let rotors = LaneRotors::new(&models);
    let law = lane_law(&rotors.contacts);
    let mut lanes = LaneTangent::new(rotors, models, &plans);
    // SAFETY: the caller checked that the CPU has AVX2.
    unsafe { integrate_avx2(&mut lanes, &law, &plans[0]) };
    lanes.finish(&plans[0], k)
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
    let mut lanes = LaneTangent::new(LaneRotors::new(&models), models, &plans);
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
