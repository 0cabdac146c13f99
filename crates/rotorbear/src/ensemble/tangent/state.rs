//! The lanes' variational state: the rotor state and deviation vectors of every lane, the
//! trackers of the alignment indices, the ball records of the step ends ([`StepEnd`]), and the
//! per-lane steps the scalar code takes between RK4 steps — saltations and renormalisations.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]
// The lane integration is x86-64 only; elsewhere every run takes the scalar path.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use crate::analysis::alignment::{initial_deviations, vector_count, AlignmentIndices, Tracker};
use crate::analysis::TangentPlan;
use crate::contact::{ContactFault, Regime};
use crate::ensemble::rotor_rhs::LaneRotors;
use crate::ensemble::simd::PerLane;
use crate::ensemble::LANES;
use crate::model::{needs_saltation, RotorBearing, RotorFault};
use crate::solver::SolveError;
use crate::Result;

/// The ball records of an evaluation at a step's end, for the saltations.
pub(super) struct StepEnd {
    /// Interference of each ball and lane.
    pub(super) delta: Vec<PerLane>,
    /// `Regime as u8` of each ball and lane.
    pub(super) regime: Vec<[u8; LANES]>,
    /// cos and sin of the cage angle of each lane.
    pub(super) cage_phase: [PerLane; 2],
    /// The first ball (index, fault) whose regime could not be evaluated: the saltation fails.
    pub(super) saltation_fault: [Option<(usize, ContactFault)>; LANES],
    /// The first ball whose force and stiffness could not be evaluated: the next step's first
    /// stage fails.
    pub(super) stage_fault: [Option<(usize, ContactFault)>; LANES],
}

impl StepEnd {
    /// An evaluation with the cage phase (cos, sin) of each lane begins: no faults yet.
    pub(super) fn begin(&mut self, cage_phase: [PerLane; 2]) {
        self.cage_phase = cage_phase;
        self.saltation_fault = [None; LANES];
        self.stage_fault = [None; LANES];
    }

    pub(super) fn new(balls: usize) -> Self {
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
pub(super) struct LaneTangent {
    pub(super) rotors: LaneRotors,
    /// Each lane's model (saltation kicks, error messages).
    pub(super) models: Vec<RotorBearing>,
    pub(super) y: [PerLane; 4],
    /// Deviation vector v, component i, lane l: `w[v][i][l]`.
    pub(super) w: [[PerLane; 4]; 3],
    /// Vectors each lane integrates (2 or 3, `vector_count`).
    pub(super) vectors: [usize; LANES],
    pub(super) trackers: Vec<Tracker<4>>,
    pub(super) end: StepEnd,
    /// The records of the evaluations inside a step (their stage faults stop a lane).
    pub(super) scratch: StepEnd,
    /// The saltation's record of the previous step end (`RotorBearing::saltation_balls`).
    pub(super) previous_delta: Vec<PerLane>,
    pub(super) previous_regime: Vec<[u8; LANES]>,
}

impl LaneTangent {
    /// The lanes of `rotors` (built from `models`) at the start of `plans`.
    pub(super) fn new(
        rotors: LaneRotors,
        models: Vec<RotorBearing>,
        plans: &[TangentPlan; LANES],
    ) -> Self {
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
    pub(super) fn finish(self, plan: &TangentPlan, k: usize) -> Vec<Result<AlignmentIndices>> {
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

    pub(super) fn deviations(&self, l: usize) -> [[f64; 4]; 3] {
        std::array::from_fn(|v| std::array::from_fn(|i| self.w[v][i][l]))
    }

    pub(super) fn set_deviations(&mut self, l: usize, w: &[[f64; 4]; 3]) {
        for v in 0..3 {
            for i in 0..4 {
                self.w[v][i][l] = w[v][i];
            }
        }
    }

    /// `Variational::saltation` of lane `l` at the step end `(t, y)` from the records in
    /// `self.end` (the first call only records); a fault stops the lane.
    pub(super) fn saltation(&mut self, l: usize, t: f64, first: bool) {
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
    pub(super) fn saltation_lanes(&self) -> u64 {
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
pub(super) fn saltation_flags(now: [u8; LANES], before: [u8; LANES]) -> u64 {
    const ONES: u64 = u64::from_ne_bytes([1; LANES]);
    let (now, before) = (u64::from_ne_bytes(now), u64::from_ne_bytes(before));
    // codes are 0..=4: three bits a byte
    let changed = now ^ before;
    let changed = (changed | (changed >> 1) | (changed >> 2)) & ONES;
    let either = now | before;
    let plastic = ((either >> 1) | (either >> 2)) & ONES;
    changed & plastic
}

impl LaneTangent {
    /// `flow_indices_k`'s renormalisation and records after interval `k` of the schedule `s`,
    /// which ends at `time` (the error time of a lane whose vectors cannot be normalised).
    pub(super) fn renormalise(
        &mut self,
        k: usize,
        s: &crate::analysis::lyapunov::RenormalisationSchedule,
        time: f64,
    ) {
        let interval = s.steps_per_renormalisation.max(1) as f64 * s.step;
        let averaging = k >= s.transient_renormalisations;
        let j = (k + 1).saturating_sub(s.transient_renormalisations);
        for l in LaneRotors::lanes_of(self.rotors.alive) {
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
