//! The rotor's right-hand side in every lane ([`LaneRotors`]): the lanes' parameters, phase
//! clocks, per-ball records and faults, and `RotorBearing::rhs` in two forms — plain lane loops
//! ([`LaneRotors::rhs`], vectorised by the compiler for the target of its caller, see
//! [`super::kernel`]) and AVX intrinsics, two registers of four lanes per quantity
//! ([`LaneRotors::rhs_avx`]); the AVX-512 form is [`super::rhs_avx512`].
//!
//! Every form repeats, lane by lane, the arithmetic of the scalar model
//! ([`crate::model::RotorBearing`]'s right-hand side and the contact laws' `evaluate`) in the
//! same order, so that each lane's result has the same bits: IEEE `+ − × ÷ √` give the same
//! bits in a vector lane as in a scalar register, and no form fuses a multiply and an add.
//! Only the elastic branches run in lanes. Off them, a Komvopoulos–Ye contact inside the law's
//! range takes the law's own branch code (`KomvopoulosYe::area_force_at`, with the Q and
//! truncated area the vector code computed, [`LaneContact::off_branch`]) on the AVX path;
//! everything else (NaN, interference beyond the range, the portable path's elastoplastic
//! contacts) is handed back as a lane mask and evaluated by the scalar law itself.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]

#[cfg(target_arch = "x86_64")]
use super::lane_contact::FastAvx;
use super::lane_contact::LaneContact;
#[cfg(target_arch = "x86_64")]
use super::simd::{lane_bits, load, store, BYTE_MASKS, HALF_MASKS, LANE_MASKS};
use super::simd::{mask, PerLane};
use super::LANES;
use crate::bearing::{LaneClock, PhaseClock};
use crate::contact::{BallContact, ContactFault, Regime};
use crate::model::{BallState, RotorBearing, RotorFault};
use crate::solver::SolveError;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// What an AVX evaluation of the right-hand side ([`LaneRotors::rhs_avx_with`]) hands on per
/// ball besides its forces: the variational equations' stiffness
/// ([`super::tangent`]), or nothing ([`NoHook`]).
#[cfg(target_arch = "x86_64")]
pub(super) trait BallHook {
    /// Whether the evaluation calls the hook at all (false: the plain right-hand side).
    const ON: bool;

    /// The evaluation begins: (cos, sin) of each lane's cage angle.
    fn begin(&mut self, cage_phase: [PerLane; 2]);

    /// One ball of the evaluation ([`AvxBall`]).
    ///
    /// # Safety
    /// AVX.
    unsafe fn ball<C: LaneContact>(&mut self, rotors: &LaneRotors, law: &C, ball: AvxBall<'_>);
}

/// Ball `index` of an AVX evaluation, for [`BallHook::ball`]: its [cos θ, sin θ, δ, touching
/// mask] and the lane form's [`LaneContact::fast_avx`] values at δ of the halves where a lane
/// touches (`touched`; the others' values are zeros, never read).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(super) struct AvxBall<'b> {
    pub index: usize,
    pub geometry: &'b [[__m256d; 2]; 4],
    pub values: &'b [FastAvx; 2],
    pub touched: [bool; 2],
}

/// The plain right-hand side: no hook.
#[cfg(target_arch = "x86_64")]
pub(super) struct NoHook;

#[cfg(target_arch = "x86_64")]
impl BallHook for NoHook {
    const ON: bool = false;
    #[inline(always)]
    fn begin(&mut self, _: [PerLane; 2]) {}
    #[inline(always)]
    unsafe fn ball<C: LaneContact>(&mut self, _: &LaneRotors, _: &C, _: AvxBall<'_>) {}
}

/// What the AVX ball loop reads of every lane at one evaluation, each in two halves of four
/// lanes: the cage phase (cos, sin), the displacements (x, y) and the clearance.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(super) struct BallInputsAvx {
    cage: [[__m256d; 2]; 2],
    xy: [[__m256d; 2]; 2],
    clearance: [__m256d; 2],
}

#[cfg(target_arch = "x86_64")]
impl BallInputsAvx {
    /// From the cage phase (cos, sin) `[cc, sc]` of every lane, the state `y` and the clearance.
    ///
    /// # Safety
    /// AVX.
    #[inline(always)]
    pub(super) unsafe fn load(
        [cc, sc]: [&PerLane; 2],
        y: &[PerLane; 4],
        clearance: &PerLane,
    ) -> Self {
        BallInputsAvx {
            cage: [[load(cc, 0), load(cc, 1)], [load(sc, 0), load(sc, 1)]],
            xy: [
                [load(&y[0], 0), load(&y[0], 1)],
                [load(&y[2], 0), load(&y[2], 1)],
            ],
            clearance: [load(clearance, 0), load(clearance, 1)],
        }
    }

    /// (cos θ_j, sin θ_j, δ_j, touching) of one ball with offset (cos, sin) `(co, so)` in the
    /// two halves of the lanes: `θ_j = ω_c t + offset` from the cage phase, the interference
    /// `x cos θ + y sin θ − clearance`, and the lanes where δ > 0 or NaN (not δ ≤ 0) — the
    /// scalar right-hand side's expressions in its order.
    ///
    /// # Safety
    /// AVX.
    #[inline(always)]
    pub(super) unsafe fn ball(&self, (co, so): (f64, f64)) -> [[__m256d; 2]; 4] {
        let ([cc, sc], [x, yy], clearance) = (self.cage, self.xy, self.clearance);
        let (co, so) = (_mm256_set1_pd(co), _mm256_set1_pd(so));
        let zero = _mm256_setzero_pd();
        let mut out = [[zero; 2]; 4];
        for h in 0..2 {
            let ct = _mm256_sub_pd(_mm256_mul_pd(cc[h], co), _mm256_mul_pd(sc[h], so));
            let st = _mm256_add_pd(_mm256_mul_pd(sc[h], co), _mm256_mul_pd(cc[h], so));
            let delta = _mm256_sub_pd(
                _mm256_add_pd(_mm256_mul_pd(x[h], ct), _mm256_mul_pd(yy[h], st)),
                clearance[h],
            );
            out[0][h] = ct;
            out[1][h] = st;
            out[2][h] = delta;
            out[3][h] = _mm256_cmp_pd::<_CMP_NLE_UQ>(delta, zero);
        }
        out
    }
}

/// The scalar model's per-ball branch (`ball_forces`): the law for δ > 0, a fault for NaN, no
/// contact otherwise.
fn scalar_ball(
    contact: &BallContact,
    delta: f64,
) -> std::result::Result<(f64, Regime, f64), ContactFault> {
    if delta > 0.0 {
        contact.evaluate_summary(delta)
    } else if delta.is_nan() {
        Err(ContactFault::NonFinite)
    } else {
        Ok((0.0, Regime::NoContact, 0.0))
    }
}

/// The phase clock of a lane group.
// One per lane group, read at every evaluation: kept inline, not boxed.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Clocks {
    /// Every lane turns at the same speeds.
    One(PhaseClock),
    /// Each lane at its own.
    Lanes(LaneClock<LANES>),
}

/// The rotor of every lane: parameters, phase clocks, per-ball records and lane faults.
pub(crate) struct LaneRotors {
    pub contacts: [BallContact; LANES],
    pub clearance: PerLane,
    pub inv_mass: PerLane,
    pub damping: PerLane,
    pub gravity: PerLane,
    pub unbalance_acceleration: PerLane,
    pub offsets: Vec<(f64, f64)>,
    /// One clock when every lane turns at the same speeds, else the lanes' clocks as one.
    pub clocks: Clocks,
    /// Ball records of the last recorded right-hand side, ball-major.
    pub interference: Vec<PerLane>,
    pub q: Vec<PerLane>,
    pub force: Vec<PerLane>,
    /// `Regime as u8` of each ball and lane.
    pub regime: Vec<[u8; LANES]>,
    /// Lanes still running (byte l is 1).
    pub alive: u64,
    /// Why a lane stopped.
    pub faults: [Option<SolveError<RotorFault>>; LANES],
}

impl LaneRotors {
    /// The lanes of `models` (exactly [`LANES`] of one family).
    pub fn new(models: &[RotorBearing]) -> Self {
        debug_assert_eq!(models.len(), LANES);
        let p = |f: &dyn Fn(&RotorBearing) -> f64| -> PerLane {
            std::array::from_fn(|l| f(&models[l]))
        };
        let (offsets, _, _) = models[0].lane_parts();
        let n = offsets.len();
        let same_speed = models.iter().all(|m| {
            m.kinematics.shaft_speed.to_bits() == models[0].kinematics.shaft_speed.to_bits()
                && m.kinematics.cage_speed.to_bits() == models[0].kinematics.cage_speed.to_bits()
        });
        let clocks = if same_speed {
            Clocks::One(models[0].lane_parts().1)
        } else {
            let own: Vec<PhaseClock> = models.iter().map(|m| m.lane_parts().1).collect();
            Clocks::Lanes(LaneClock::new(&own).expect("lane families turn at constant speeds"))
        };
        LaneRotors {
            contacts: std::array::from_fn(|l| models[l].contact.clone()),
            clearance: p(&|m| m.clearance),
            // the scalar right-hand side computes this quotient at every call
            inv_mass: p(&|m| 1.0 / m.mass),
            damping: p(&|m| m.damping),
            gravity: p(&|m| m.gravity),
            unbalance_acceleration: p(&|m| m.unbalance_acceleration),
            offsets: offsets.to_vec(),
            clocks,
            interference: vec![[0.0; LANES]; n],
            q: vec![[0.0; LANES]; n],
            force: vec![[0.0; LANES]; n],
            regime: vec![[Regime::NoContact as u8; LANES]; n],
            alive: mask([1; LANES]),
            faults: std::array::from_fn(|_| None),
        }
    }

    /// Announces the half-step grid to every clock (`OdeSystem::set_time_grid`).
    pub fn set_time_grid(&mut self, t0: f64, half_step: f64) {
        match &mut self.clocks {
            Clocks::One(c) => c.set_grid(t0, half_step),
            Clocks::Lanes(c) => c.set_grid(t0, half_step),
        }
    }

    /// [`crate::solver::OdeSystem::set_time_grid_walked`] of every lane's model
    /// ([`crate::bearing::PhaseClock::set_grid_walked`]).
    pub fn set_time_grid_walked(&mut self, t0: f64, half_step: f64, index: u64) {
        match &mut self.clocks {
            Clocks::One(c) => c.set_grid_walked(t0, half_step, index),
            Clocks::Lanes(c) => c.set_grid_walked(t0, half_step, index),
        }
    }

    /// Stops lane `l` with `error`.
    pub fn fail(&mut self, l: usize, error: SolveError<RotorFault>) {
        if self.is_alive(l) {
            self.alive &= !(0xff << (8 * l));
            self.faults[l] = Some(error);
        }
    }

    /// Whether lane `l` is still running.
    pub fn is_alive(&self, l: usize) -> bool {
        (self.alive >> (8 * l)) & 0xff != 0
    }

    /// The lanes of a byte mask, lowest first.
    pub fn lanes_of(mut m: u64) -> impl Iterator<Item = usize> {
        std::iter::from_fn(move || {
            (m != 0).then(|| {
                let l = (m.trailing_zeros() / 8) as usize;
                m &= !(0xff << (8 * l));
                l
            })
        })
    }

    /// (balls past the elastic range, largest Q) of every lane at the last recorded
    /// evaluation: `simulate`'s one-pass ball summary ([`crate::simulate::BallSummary::of`]),
    /// the balls in the same order. The regime codes are counted eight lanes at a time in one
    /// word (codes 2–4 are the elastoplastic ones: bit 1 or 2 set); the largest Q is
    /// `f64::max`'s, written as a compare so that it vectorises (the Q of a running lane is
    /// never NaN or −0).
    #[inline(always)]
    pub fn summaries(&self) -> ([u32; LANES], PerLane) {
        (self.elastoplastic_counts(), self.max_q())
    }

    /// The largest Q of every lane at the last recorded evaluation ([`LaneRotors::summaries`]).
    #[inline(always)]
    pub fn max_q(&self) -> PerLane {
        let mut q = [0.0f64; LANES];
        for qj in &self.q {
            for l in 0..LANES {
                q[l] = if qj[l] > q[l] { qj[l] } else { q[l] };
            }
        }
        q
    }

    /// The balls past the elastic range of every lane at the last recorded evaluation
    /// ([`LaneRotors::summaries`]).
    #[inline(always)]
    fn elastoplastic_counts(&self) -> [u32; LANES] {
        const ONES: u64 = u64::from_ne_bytes([1; LANES]);
        debug_assert!(Regime::ALL[2..].iter().all(|r| *r as u8 & 6 != 0));
        debug_assert!(Regime::ALL[..2].iter().all(|r| *r as u8 & 6 == 0));
        // at most 255 balls fit a byte's count; more are counted one lane at a time
        if self.offsets.len() <= u8::MAX as usize {
            let mut counts = 0u64;
            for r in &self.regime {
                let r = u64::from_ne_bytes(*r);
                counts += ((r >> 1) | (r >> 2)) & ONES;
            }
            counts.to_ne_bytes().map(u32::from)
        } else {
            std::array::from_fn(|l| {
                (0..self.offsets.len())
                    .filter(|&j| self.regime[j][l] >= Regime::ElastoplasticSmall as u8)
                    .count() as u32
            })
        }
    }

    /// The ball states of lane `l` at the last recorded evaluation, into `out`.
    pub fn balls_of(&self, l: usize, out: &mut Vec<BallState>) {
        out.clear();
        out.extend((0..self.offsets.len()).map(|j| BallState {
            interference: self.interference[j][l],
            regime: Regime::ALL[self.regime[j][l] as usize],
            q: self.q[j][l],
            force: self.force[j][l],
        }));
    }

    /// (cos ωt, sin ωt, cos ω_c t, sin ω_c t) of every lane.
    #[inline(always)]
    pub(super) fn phases(&mut self, t: f64) -> [PerLane; 4] {
        match &mut self.clocks {
            Clocks::One(c) => c.at(t).map(|v| [v; LANES]),
            Clocks::Lanes(c) => c.at(t),
        }
    }

    /// [`LaneRotors::rhs`] in AVX registers (two of four lanes each), the same operations in the
    /// same order.
    ///
    /// # Safety
    /// Only where the CPU has AVX (the caller is compiled with it, see [`super::kernel`]).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub unsafe fn rhs_avx<C: LaneContact>(
        &mut self,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        record: bool,
    ) {
        self.rhs_avx_with(law, t, y, dydt, record, &mut NoHook)
    }

    /// [`LaneRotors::rhs_avx`], handing each ball's geometry and lane-form values to `hook` as
    /// they are computed (nothing of the right-hand side changes).
    ///
    /// # Safety
    /// As [`LaneRotors::rhs_avx`].
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) unsafe fn rhs_avx_with<C: LaneContact, B: BallHook>(
        &mut self,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        record: bool,
        hook: &mut B,
    ) {
        let [cw, sw, cc, sc] = self.phases(t);
        if B::ON {
            hook.begin([cc, sc]);
        }
        let inputs = BallInputsAvx::load([&cc, &sc], y, &self.clearance);
        let zero = _mm256_setzero_pd();
        let mut fx = [zero; 2];
        let mut fy = [zero; 2];
        for j in 0..self.offsets.len() {
            let geometry = inputs.ball(self.offsets[j]);
            let [ct, st, delta, touching] = geometry;
            let mut force = [zero; 2];
            let mut q = [zero; 2];
            let mut q_raw = [zero; 2];
            let mut aux = [zero; 2];
            let (mut slow_bits, mut loaded_bits) = (0, 0);
            let mut values = [[zero; 6]; 2];
            let mut touched = [false; 2];
            for h in 0..2 {
                // a half no lane of which touches has no force: its divisions are skipped
                if _mm256_movemask_pd(touching[h]) != 0 {
                    let r = law.fast_avx(h, delta[h]);
                    (force[h], q[h], q_raw[h], aux[h]) = (r[0], r[1], r[4], r[5]);
                    slow_bits |= _mm256_movemask_pd(r[2]) << (4 * h);
                    loaded_bits |= _mm256_movemask_pd(r[3]) << (4 * h);
                    if B::ON {
                        (values[h], touched[h]) = (r, true);
                    }
                }
            }
            if B::ON {
                let ball = AvxBall {
                    index: j,
                    geometry: &geometry,
                    values: &values,
                    touched,
                };
                hook.ball(self, law, ball);
            }
            let (slow, loaded) = (
                BYTE_MASKS[slow_bits as usize],
                BYTE_MASKS[loaded_bits as usize],
            );
            if record {
                // Regime::Elastic is 1, Regime::NoContact 0: the loaded flags are the codes
                self.regime[j] = loaded.to_ne_bytes();
            }
            let slow = slow & self.alive;
            if slow != 0 {
                let mut rest = slow;
                for h in 0..2 {
                    // the half's lanes off the fast branch the form evaluates in registers
                    if (slow >> (32 * h)) as u32 == 0 {
                        continue;
                    }
                    let Some([f, ql, covered, above_21, above_400]) =
                        law.off_branch_avx(h, delta[h], q_raw[h], aux[h])
                    else {
                        break;
                    };
                    let bytes =
                        |m: __m256d| BYTE_MASKS[(_mm256_movemask_pd(m) << (4 * h)) as usize];
                    let took = bytes(covered) & slow;
                    if took != 0 {
                        let lanes =
                            _mm256_castsi256_pd(HALF_MASKS[(lane_bits(took) >> (4 * h)) as usize]);
                        force[h] = _mm256_blendv_pd(force[h], f, lanes);
                        q[h] = _mm256_blendv_pd(q[h], ql, lanes);
                        rest &= !took;
                        if record {
                            // ElastoplasticSmall is 2, Medium 3, Large 4; these lanes' codes
                            // are 0 (not loaded on the fast branch)
                            let codes =
                                2 * took + (bytes(above_21) & took) + (bytes(above_400) & took);
                            self.regime[j] =
                                (u64::from_ne_bytes(self.regime[j]) + codes).to_ne_bytes();
                        }
                    }
                }
                self.slow_lanes(law, j, t, rest, [delta, q_raw, aux], &mut force, &mut q);
            }
            for h in 0..2 {
                fx[h] = _mm256_add_pd(fx[h], _mm256_mul_pd(force[h], ct[h]));
                fy[h] = _mm256_add_pd(fy[h], _mm256_mul_pd(force[h], st[h]));
            }
            if record {
                for h in 0..2 {
                    store(&mut self.interference[j], h, delta[h]);
                    store(&mut self.q[j], h, q[h]);
                    store(&mut self.force[j], h, force[h]);
                }
            }
        }
        for h in 0..2 {
            let inv_m = load(&self.inv_mass, h);
            let a_u = load(&self.unbalance_acceleration, h);
            let c = load(&self.damping, h);
            let (vx, vy) = (load(&y[1], h), load(&y[3], h));
            store(&mut dydt[0], h, vx);
            store(
                &mut dydt[1],
                h,
                _mm256_sub_pd(
                    _mm256_add_pd(load(&self.gravity, h), _mm256_mul_pd(a_u, load(&cw, h))),
                    _mm256_mul_pd(_mm256_add_pd(fx[h], _mm256_mul_pd(c, vx)), inv_m),
                ),
            );
            store(&mut dydt[2], h, vy);
            store(
                &mut dydt[3],
                h,
                _mm256_sub_pd(
                    _mm256_mul_pd(a_u, load(&sw, h)),
                    _mm256_mul_pd(_mm256_add_pd(fy[h], _mm256_mul_pd(c, vy)), inv_m),
                ),
            );
        }
    }

    /// Ball `j`'s lanes `lanes` (a byte mask) off the fast branch, one at a time
    /// ([`LaneRotors::slow_lane`]): their inputs read from memory, their results blended into the
    /// registers `force` and `q` lane by lane (a vector load of scalar stores would wait for
    /// them to reach the cache).
    ///
    /// # Safety
    /// AVX.
    #[allow(clippy::too_many_arguments)]
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn slow_lanes<C: LaneContact>(
        &mut self,
        law: &C,
        j: usize,
        t: f64,
        lanes: u64,
        [delta, q_raw, aux]: [[__m256d; 2]; 3],
        force: &mut [__m256d; 2],
        q: &mut [__m256d; 2],
    ) {
        if lanes == 0 {
            return;
        }
        let mut a = [[0.0; LANES]; 3];
        for h in 0..2 {
            store(&mut a[0], h, delta[h]);
            store(&mut a[1], h, q_raw[h]);
            store(&mut a[2], h, aux[h]);
        }
        let [da, qr, xa] = &a;
        for l in Self::lanes_of(lanes) {
            let (mut fl, mut ql) = (0.0, 0.0);
            self.slow_lane(law, j, l, t, [da[l], qr[l], xa[l]], &mut fl, &mut ql);
            let (h, lane) = (l / 4, _mm256_castsi256_pd(LANE_MASKS[l % 4]));
            force[h] = _mm256_blendv_pd(force[h], _mm256_set1_pd(fl), lane);
            q[h] = _mm256_blendv_pd(q[h], _mm256_set1_pd(ql), lane);
        }
    }

    /// Ball `j` of lane `l` off the fast branch: [`LaneContact::off_branch`] where it applies,
    /// else [`LaneRotors::scalar_lane`].
    #[allow(clippy::too_many_arguments)]
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) fn slow_lane<C: LaneContact>(
        &mut self,
        law: &C,
        j: usize,
        l: usize,
        t: f64,
        [delta, q_raw, aux]: [f64; 3],
        force: &mut f64,
        q: &mut f64,
    ) {
        match law.off_branch(l, delta, q_raw, aux) {
            Some((f, regime, ql)) => {
                *force = f;
                *q = ql;
                self.regime[j][l] = regime as u8;
            }
            None => self.scalar_lane(j, l, t, delta, force, q),
        }
    }

    /// Ball `j` of lane `l` off the fast branch: the scalar law's force and Q into `force` and
    /// `q`, its regime recorded; a fault stops the lane (zero force).
    #[inline(never)]
    fn scalar_lane(
        &mut self,
        j: usize,
        l: usize,
        t: f64,
        delta: f64,
        force: &mut f64,
        q: &mut f64,
    ) {
        match scalar_ball(&self.contacts[l], delta) {
            Ok((f, regime, ql)) => {
                *force = f;
                *q = ql;
                self.regime[j][l] = regime as u8;
            }
            Err(fault) => {
                *force = 0.0;
                *q = 0.0;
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

    /// The right-hand side of every lane at time `t` (`RotorBearing::rhs`); with `record`, the
    /// ball states are kept for the samples. A lane whose contact faults is stopped.
    #[inline(always)]
    pub fn rhs<C: LaneContact>(
        &mut self,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        record: bool,
    ) {
        let [cw, sw, cc, sc] = self.phases(t);
        let mut fx = [0.0; LANES];
        let mut fy = [0.0; LANES];
        for j in 0..self.offsets.len() {
            let (co, so) = self.offsets[j];
            let mut ct = [0.0; LANES];
            let mut st = [0.0; LANES];
            let mut delta = [0.0; LANES];
            let mut touching = [0u8; LANES];
            for l in 0..LANES {
                ct[l] = cc[l] * co - sc[l] * so;
                st[l] = sc[l] * co + cc[l] * so;
                delta[l] = y[0][l] * ct[l] + y[2][l] * st[l] - self.clearance[l];
                touching[l] = ((delta[l] > 0.0) | delta[l].is_nan()) as u8;
            }
            let mut force = [0.0; LANES];
            let mut q = [0.0; LANES];
            let (slow, loaded) = if mask(touching) == 0 {
                (0, 0)
            } else {
                law.fast(&delta, &mut force, &mut q)
            };
            if record {
                // Regime::Elastic is 1, Regime::NoContact 0: the loaded flags are the codes
                self.regime[j] = loaded.to_ne_bytes();
            }
            for l in Self::lanes_of(slow & self.alive) {
                self.scalar_lane(j, l, t, delta[l], &mut force[l], &mut q[l]);
            }
            for l in 0..LANES {
                fx[l] += force[l] * ct[l];
                fy[l] += force[l] * st[l];
            }
            if record {
                self.interference[j] = delta;
                self.q[j] = q;
                self.force[j] = force;
            }
        }
        self.accelerations([&cw, &sw], [&fx, &fy], y, dydt);
    }

    /// `RotorBearing::rhs`'s derivatives of every lane from the bearing forces [fx, fy] (N) and
    /// (cos ωt, sin ωt) `[cw, sw]` of the unbalance.
    #[inline(always)]
    pub(super) fn accelerations(
        &self,
        [cw, sw]: [&PerLane; 2],
        [fx, fy]: [&PerLane; 2],
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
    ) {
        for l in 0..LANES {
            let inv_m = self.inv_mass[l];
            let a_u = self.unbalance_acceleration[l];
            let c = self.damping[l];
            dydt[0][l] = y[1][l];
            dydt[1][l] = self.gravity[l] + a_u * cw[l] - (fx[l] + c * y[1][l]) * inv_m;
            dydt[2][l] = y[3][l];
            dydt[3][l] = a_u * sw[l] - (fy[l] + c * y[3][l]) * inv_m;
        }
    }
}
