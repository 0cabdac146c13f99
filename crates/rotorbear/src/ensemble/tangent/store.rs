//! What a sweep's lane group keeps of its simulation for the variational equations: the
//! [`WindowStore`] of the steady window, filled by the [`WindowKeeper`] that rides along the
//! simulation's RK4 lanes, and each run's [`KeptWindow`] (its lane of the store).

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]
// The lane integration is x86-64 only; elsewhere every run takes the scalar path.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use super::jacobian::{add_stiffness, tangent_ball};
use super::state::{saltation_flags, StepEnd};
use crate::analysis::TangentPlan;
use crate::contact::ContactFault;
use crate::ensemble::contact_forms::LaneLaw;
use crate::ensemble::kernel::{self, Evaluator, LaneSink, Schedule};
use crate::ensemble::lane_contact::LaneContact;
#[cfg(target_arch = "x86_64")]
use crate::ensemble::rotor_rhs::AvxBall;
use crate::ensemble::rotor_rhs::{BallHook, LaneRotors};
#[cfg(target_arch = "x86_64")]
use crate::ensemble::simd::store;
use crate::ensemble::simd::PerLane;
use crate::ensemble::LANES;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// What the variational equations need of a lane group's simulation over the steady window,
/// kept by [`WindowKeeper`] as the simulation evaluates it, so that [`alignment`] integrates the
/// deviation vectors without integrating the state again ([`replay`]): the bearing stiffness
/// sums of every RK4 evaluation, the step ends where a saltation may apply, and each lane's
/// first stage fault. The sums are those [`LaneRotors::rhs_jacobian_avx`] computes at the same
/// times and states (the simulation's trajectory is the one the variational equations
/// follow, bit for bit, `flow_indices_from_step`), so the replay gives the separate
/// integration's results bit for bit.
pub(crate) struct WindowStore {
    /// Step of the first kept evaluation (the window's first step).
    pub(super) first_step: u64,
    /// The simulation's RK4 step (s).
    pub(super) step: f64,
    /// [kxx, kxy, kyy] of each lane at stages 1–4 of step `first_step + s`, index s (a step's
    /// entry is pushed at its first stage, the end of the step before).
    pub(super) jacobians: Vec<[[PerLane; 3]; 4]>,
    /// Step ends with a saltation candidate (a regime change with a force jump, or a regime
    /// fault), in step order.
    pub(super) events: Vec<SaltationEvent>,
    /// (previous δ, δ, previous regime, regime) of each ball of each event, `balls` per event.
    pub(super) ball_records: Vec<(f64, f64, u8, u8)>,
    pub(super) balls: usize,
    /// Each lane's first stage fault: (step, time, ball index, fault).
    pub(super) stage_faults: [Option<(u64, f64, usize, ContactFault)>; LANES],
}

/// One lane's step end for [`LaneTangent::saltation`].
pub(super) struct SaltationEvent {
    /// The step it ends.
    pub(super) step: u64,
    pub(super) lane: usize,
    /// State at the step end.
    pub(super) y: [f64; 4],
    /// (cos, sin) of the cage angle there.
    pub(super) cage_phase: (f64, f64),
    /// The first ball whose regime could not be evaluated.
    pub(super) fault: Option<(usize, ContactFault)>,
    /// Index of its first ball record.
    pub(super) first_record: usize,
}

/// The kept window of one lane of a group, for [`alignment`].
#[derive(Clone)]
pub(crate) struct KeptWindow {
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
        entries.saturating_mul(std::mem::size_of::<[[PerLane; 3]; 4]>() as u64) <= Self::MAX_BYTES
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
    pub(super) fn covers(&self, plan: &TangentPlan) -> bool {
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
    pub(super) fn keep(&mut self, step: u64, stage: u8, sums: [PerLane; 3]) {
        if stage == 1 {
            let zero = [[0.0; LANES]; 3];
            self.jacobians.push([sums, zero, zero, zero]);
        } else {
            let i = (step - self.first_step) as usize;
            self.jacobians[i][stage as usize - 1] = sums;
        }
    }
}

/// The [`kernel::Evaluator`] that keeps a [`WindowStore`] from the window's first step
/// on: those evaluations hand each ball to [`TangentBalls`] (the stiffness the variational
/// equations need, computed from the force's own intermediates), the others are the plain
/// right-hand side.
pub(crate) struct WindowKeeper {
    pub store: WindowStore,
    /// The records of the evaluation in progress and of the last step end.
    pub(super) current: StepEnd,
    pub(super) previous: StepEnd,
}

impl WindowKeeper {
    pub(crate) fn new(store: WindowStore) -> Self {
        let n = store.balls;
        WindowKeeper {
            store,
            current: StepEnd::new(n),
            previous: StepEnd::new(n),
        }
    }

    /// After a kept evaluation of stage `stage` of step `n` at `t` (stage 1 at the state `y`
    /// that ends step n − 1): the saltation candidates of that step end, the stage faults.
    pub(super) fn harvest(
        &mut self,
        rotors: &LaneRotors,
        n: u64,
        stage: u8,
        t: f64,
        y: &[PerLane; 4],
    ) {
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
            for l in LaneRotors::lanes_of(lanes & rotors.alive) {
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
        for l in LaneRotors::lanes_of(rotors.alive) {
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
impl Evaluator for WindowKeeper {
    kernel::evaluator_rhs_fn!(self, rotors, law, t, y, dydt, record, step, stage {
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
                store(out, h, sum[h]);
            }
        }
        self.store.keep(step, stage, sums);
        self.harvest(rotors, step, stage, t, y);
    });
}

/// The stiffness part of [`LaneRotors::rhs_jacobian_avx`] as a [`BallHook`]: each
/// ball's [`tangent_ball`] into the bearing stiffness sums, its records into `rec`.
#[cfg(target_arch = "x86_64")]
pub(super) struct TangentBalls<'a> {
    pub(super) rec: &'a mut StepEnd,
    pub(super) sums: [[__m256d; 2]; 3],
}

#[cfg(target_arch = "x86_64")]
impl BallHook for TangentBalls<'_> {
    const ON: bool = true;

    #[inline(always)]
    fn begin(&mut self, cage_phase: [PerLane; 2]) {
        self.rec.begin(cage_phase);
    }

    #[inline(always)]
    unsafe fn ball<C: LaneContact>(&mut self, rotors: &LaneRotors, law: &C, ball: AvxBall<'_>) {
        let [ct, st, delta, touching] = ball.geometry;
        let (j, values, touched) = (ball.index, ball.values, ball.touched);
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
pub(crate) unsafe fn rk4_keeping(
    rotors: &mut LaneRotors,
    law: &LaneLaw,
    schedule: Schedule,
    sink: &mut dyn LaneSink,
    keeper: &mut WindowKeeper,
) -> [PerLane; 4] {
    kernel::rk4_law_with::<kernel::Avx, _>(rotors, law, schedule, sink, keeper)
}
