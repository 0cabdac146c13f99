//! The lanes' RK4 integration of the variational equations: [`integrate`] (the state and the
//! deviation vectors together, `TangentRk4::integrate` with the saltations and
//! renormalisations) and [`replay`] (the deviation vectors alone, from a [`WindowStore`]).

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]
// The lane integration is x86-64 only; elsewhere every run takes the scalar path.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use super::jacobian::LaneJacobian;
use super::state::LaneTangent;
use super::store::{SaltationEvent, WindowStore};
use crate::analysis::TangentPlan;
use crate::ensemble::contact_forms::LaneLaw;
use crate::ensemble::lane_contact::LaneContact;
use crate::ensemble::rotor_rhs::LaneRotors;
use crate::ensemble::simd::PerLane;
#[cfg(target_arch = "x86_64")]
use crate::ensemble::simd::{load, store};
use crate::ensemble::LANES;
use crate::model::RotorFault;
use crate::solver::SolveError;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// `out = y + a·k` in every lane.
#[inline(always)]
pub(super) fn stage(out: &mut [PerLane; 4], y: &[PerLane; 4], a: f64, k: &[PerLane; 4]) {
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
pub(super) unsafe fn integrate_avx2(lanes: &mut LaneTangent, law: &LaneLaw, plan: &TangentPlan) {
    match law {
        LaneLaw::Ky(c) => integrate(lanes, c, plan),
        LaneLaw::Hertz(c) => integrate(lanes, c, plan),
        LaneLaw::HertzSeries(c) => integrate(lanes, c, plan),
    }
}

#[cfg(not(target_arch = "x86_64"))]
pub(super) unsafe fn integrate_avx2(_: &mut LaneTangent, _: &LaneLaw, _: &TangentPlan) {
    unreachable!("lanes run only where the CPU has AVX2")
}

/// `flow_indices_k` over the lanes: intervals of `TangentRk4::integrate` with the saltations,
/// each followed by the trackers' renormalisation.
///
/// # Safety
/// AVX2.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn integrate<C: LaneContact>(
    lanes: &mut LaneTangent,
    law: &C,
    plan: &TangentPlan,
) {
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
            for l in LaneRotors::lanes_of(lanes.saltation_lanes()) {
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
pub(super) unsafe fn advance_deviations(
    w: &mut [[PerLane; 4]; 3],
    jac: [&LaneJacobian; 4],
    h: f64,
) {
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
pub(super) unsafe fn jacobian_times(rows: &[[__m256d; 3]; 2], v: &[__m256d; 4]) -> [__m256d; 4] {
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
pub(super) unsafe fn stage_avx(y: &[__m256d; 4], a: __m256d, k: &[__m256d; 4]) -> [__m256d; 4] {
    let mut out = *y;
    for i in 0..4 {
        out[i] = _mm256_add_pd(y[i], _mm256_mul_pd(a, k[i]));
    }
    out
}

/// The lanes with a non-finite component in one of the deviation vectors they integrate.
#[inline(always)]
pub(super) fn infinite_deviations(
    w: &[[PerLane; 4]; 3],
    vectors: &[usize; LANES],
) -> [bool; LANES] {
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

/// [`replay`] compiled for AVX2 (its lane loops vectorise).
///
/// # Safety
/// The CPU has AVX2.
#[cfg(target_arch = "x86_64")]
#[multiversion::target("x86_64+avx2")]
pub(super) unsafe fn replay_avx2(lanes: &mut LaneTangent, store: &WindowStore, plan: &TangentPlan) {
    replay(lanes, store, plan)
}

#[cfg(not(target_arch = "x86_64"))]
pub(super) unsafe fn replay_avx2(_: &mut LaneTangent, _: &WindowStore, _: &TangentPlan) {
    unreachable!("stores are kept only where the CPU has AVX2")
}

/// [`integrate`] from a [`WindowStore`]: the same deviation-vector arithmetic with the kept
/// stiffness sums, the same checks, saltations and renormalisations in the same order; no
/// state integration (the kept evaluations were at the run's own states).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn replay(lanes: &mut LaneTangent, store: &WindowStore, plan: &TangentPlan) {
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
    pub(super) fn load_event(&mut self, store: &WindowStore, event: &SaltationEvent) {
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
