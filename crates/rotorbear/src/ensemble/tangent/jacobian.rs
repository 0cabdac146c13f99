//! The variational equations' Jacobian in every lane: each ball's force and stiffness dF/dδ
//! from the lane contact forms ([`tangent_ball`]), the bearing stiffness sums, and
//! `Variational::rhs_jacobian`'s right-hand side and `∂f/∂y` ([`LaneJacobian`]).

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]
// The lane integration is x86-64 only; elsewhere every run takes the scalar path.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

use super::state::StepEnd;
use crate::contact::{ContactFault, Regime};
use crate::ensemble::lane_contact::LaneContact;
#[cfg(target_arch = "x86_64")]
use crate::ensemble::rotor_rhs::BallInputsAvx;
use crate::ensemble::rotor_rhs::LaneRotors;
use crate::ensemble::simd::PerLane;
#[cfg(target_arch = "x86_64")]
use crate::ensemble::simd::{load, store, BYTE_MASKS};
use crate::ensemble::LANES;
use crate::model::{force_and_stiffness, RotorFault};
use crate::solver::SolveError;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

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
pub(super) struct LaneJacobian {
    /// ∂ẍ/∂(x, ẋ, y).
    pub(super) x: [PerLane; 3],
    /// ∂ÿ/∂(x, y, ẏ).
    pub(super) y: [PerLane; 3],
}

impl LaneJacobian {
    pub(super) const ZERO: LaneJacobian = LaneJacobian {
        x: [[0.0; LANES]; 3],
        y: [[0.0; LANES]; 3],
    };
}

/// `sum + term` in the lanes of `mask`, `sum` in the others.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn masked_add(sum: __m256d, term: __m256d, mask: __m256d) -> __m256d {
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
pub(super) unsafe fn tangent_ball<C: LaneContact>(
    rotors: &LaneRotors,
    law: &C,
    j: usize,
    delta: &[__m256d; 2],
    touching: &[__m256d; 2],
    values: &[[__m256d; 6]; 2],
    touched: [bool; 2],
    rec: &mut StepEnd,
) -> ([__m256d; 2], [__m256d; 2]) {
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
            let [k, elastic] = law.stiffness_at_avx(h, delta[h], at);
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
        for l in LaneRotors::lanes_of(slow) {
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
pub(super) unsafe fn add_stiffness(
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
pub(super) fn slow_stiffness<C: LaneContact>(
    rotors: &LaneRotors,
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

impl LaneRotors {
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
    pub(super) unsafe fn rhs_jacobian_avx<C: LaneContact>(
        &mut self,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        jac: &mut LaneJacobian,
        rec: &mut StepEnd,
        at_end: bool,
    ) {
        let [cw, sw, cc, sc] = self.phases(t);
        rec.begin([cc, sc]);
        let inputs = BallInputsAvx::load([&cc, &sc], y, &self.clearance);
        let zero = _mm256_setzero_pd();
        let (mut fx, mut fy) = ([zero; 2], [zero; 2]);
        let mut k_sums = [[zero; 2]; 3];
        for j in 0..self.offsets.len() {
            let [ct, st, delta, touching] = inputs.ball(self.offsets[j]);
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
        self.accelerations([&cw, &sw], [&fx, &fy], y, dydt);
        self.jacobian(&[kxx, kxy, kyy], jac);
    }

    /// `∂f/∂y` of every lane from the bearing stiffness sums [kxx, kxy, kyy] (N/m) with the
    /// mass and damping terms: `RotorBearing::rhs_jacobian`'s entries.
    #[inline(always)]
    pub(super) fn jacobian(&self, [kxx, kxy, kyy]: &[PerLane; 3], jac: &mut LaneJacobian) {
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
    pub(super) fn fail_stage_faults(&mut self, rec: &StepEnd, t: f64) {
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
