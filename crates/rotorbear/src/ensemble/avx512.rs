//! The lanes' right-hand side in AVX-512 registers: all eight lanes of a quantity in one
//! 512-bit register and a lane mask in one `__mmask8` ([`Rotors::rhs_avx512`]).
//!
//! The same operations in the same order as [`Rotors::rhs_avx`] (and so as the scalar model):
//! IEEE `+ − × ÷ √` give the same bits in any lane of any register width, and nothing here
//! fuses a multiply and an add. What changes is only how many instructions a step takes: one
//! per quantity instead of two, and the lane masks come straight out of the compares
//! (`vcmppd` into a mask register) instead of `vmovmskpd`. Division and square root do not get
//! faster per lane (a 512-bit `vdivpd` takes about twice a 256-bit one's cycles on the cores
//! this was measured on, docs/performance.md); everything around them does.
//!
//! Contact forms with their own AVX-512 code ([`LaneContact::fast_avx512`]: Komvopoulos–Ye,
//! the paper's law) evaluate all eight lanes at once; the others run their two AVX halves
//! ([`from_halves`]) and give the same values.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]

use super::lanes::{
    KyLanes, LaneContact, Rotors, BYTE_MASKS, KY_ELASTIC_FACTOR, Q_ELASTIC_LIMIT, V,
};
use super::LANES;
use std::arch::x86_64::*;
use std::f64::consts::PI;

/// [`LaneContact::fast_avx512`]'s values of eight lanes, as [`LaneContact::fast_avx`]'s of
/// four: force (0 off the fast branch), Q (likewise), the lanes that need the scalar law, the
/// loaded elastic lanes, the unmasked Q and the form's intermediate for
/// [`LaneContact::off_branch`].
#[derive(Clone, Copy)]
pub(crate) struct Fast8 {
    pub force: __m512d,
    pub q: __m512d,
    pub slow: __mmask8,
    pub loaded: __mmask8,
    pub q_raw: __m512d,
    pub aux: __m512d,
}

/// All eight lanes of `v`.
///
/// # Safety
/// AVX-512F.
#[inline(always)]
pub(super) unsafe fn load8(v: &V) -> __m512d {
    _mm512_loadu_pd(v.as_ptr())
}

/// Stores all eight lanes into `v`.
///
/// # Safety
/// AVX-512F.
#[inline(always)]
pub(super) unsafe fn store8(v: &mut V, x: __m512d) {
    _mm512_storeu_pd(v.as_mut_ptr(), x)
}

/// Two four-lane registers as one of eight (`lo` in lanes 0–3).
///
/// # Safety
/// AVX-512F.
#[inline(always)]
unsafe fn join(lo: __m256d, hi: __m256d) -> __m512d {
    _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo), hi)
}

/// A lane mask of two AVX compare results (all ones or all zeros per lane).
///
/// # Safety
/// AVX.
#[inline(always)]
unsafe fn join_mask(lo: __m256d, hi: __m256d) -> __mmask8 {
    (_mm256_movemask_pd(lo) | (_mm256_movemask_pd(hi) << 4)) as __mmask8
}

/// [`LaneContact::fast_avx512`] of a form without its own AVX-512 code: its
/// [`LaneContact::fast_avx`] on both halves, joined (the same values).
///
/// # Safety
/// AVX-512F.
#[inline(always)]
pub(super) unsafe fn from_halves<C: LaneContact + ?Sized>(law: &C, delta: __m512d) -> Fast8 {
    let lo = law.fast_avx(0, _mm512_castpd512_pd256(delta));
    let hi = law.fast_avx(1, _mm512_extractf64x4_pd::<1>(delta));
    Fast8 {
        force: join(lo[0], hi[0]),
        q: join(lo[1], hi[1]),
        slow: join_mask(lo[2], hi[2]),
        loaded: join_mask(lo[3], hi[3]),
        q_raw: join(lo[4], hi[4]),
        aux: join(lo[5], hi[5]),
    }
}

/// `settle` of eight lanes from lane masks: a lane on the fast branch keeps the force and Q
/// bits, the others get +0.0 (as `settle_avx`'s `and` with an all-zeros mask).
///
/// # Safety
/// AVX-512F.
#[inline(always)]
unsafe fn settle8(
    nan: __mmask8,
    contact: __mmask8,
    inside: __mmask8,
    f: __m512d,
    q: __m512d,
    aux: __m512d,
) -> Fast8 {
    let fast = contact & inside;
    Fast8 {
        force: _mm512_maskz_mov_pd(fast, f),
        q: _mm512_maskz_mov_pd(fast, q),
        slow: nan | (contact & !inside),
        loaded: fast,
        q_raw: q,
        aux,
    }
}

/// [`KyLanes`]' `fast_avx` on all eight lanes: Eqs. 1, 2, 4, 5, 6, the same operations.
///
/// # Safety
/// AVX-512F.
#[inline(always)]
pub(super) unsafe fn ky_fast(law: &KyLanes, delta: __m512d) -> Fast8 {
    let d = _mm512_mul_pd(_mm512_set1_pd(law.scale), delta);
    let r = load8(&law.radius);
    let sy = load8(&law.yield_stress);
    // 2·R is exact, so this is the scalar `2.0 * r - d`
    let two_r_minus_d = _mm512_sub_pd(_mm512_add_pd(r, r), d);
    let a_prime_sq = _mm512_mul_pd(d, two_r_minus_d); // Eq. 2
    let truncated_area = _mm512_mul_pd(_mm512_set1_pd(PI), a_prime_sq); // Eq. 6
    let ql = _mm512_mul_pd(
        load8(&law.modulus_over_yield),
        _mm512_sqrt_pd(_mm512_div_pd(d, two_r_minus_d)),
    ); // Eq. 1
    let area = _mm512_mul_pd(truncated_area, _mm512_set1_pd(0.5)); // Eq. 5
    let f = _mm512_mul_pd(
        _mm512_mul_pd(_mm512_mul_pd(area, _mm512_set1_pd(KY_ELASTIC_FACTOR)), ql),
        sy,
    ); // Eq. 4
    let elastic = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(d, r)
        & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(ql, _mm512_set1_pd(Q_ELASTIC_LIMIT));
    settle8(
        _mm512_cmp_pd_mask::<_CMP_UNORD_Q>(delta, delta),
        _mm512_cmp_pd_mask::<_CMP_GT_OQ>(d, _mm512_setzero_pd()),
        elastic,
        f,
        ql,
        truncated_area,
    )
}

impl Rotors {
    /// [`Rotors::rhs_avx`] with each quantity of all eight lanes in one AVX-512 register, the
    /// same operations in the same order (so the same bits).
    ///
    /// # Safety
    /// Only where the CPU has AVX-512F (the caller is compiled with it, see
    /// [`super::kernel`]).
    #[inline(always)]
    pub(super) unsafe fn rhs_avx512<C: LaneContact>(
        &mut self,
        law: &C,
        t: f64,
        y: &[V; 4],
        dydt: &mut [V; 4],
        record: bool,
    ) {
        let [cw, sw, cc, sc] = self.phases(t);
        let (cc, sc) = (load8(&cc), load8(&sc));
        let (x, yy) = (load8(&y[0]), load8(&y[2]));
        let clearance = load8(&self.clearance);
        let zero = _mm512_setzero_pd();
        let (mut fx, mut fy) = (zero, zero);
        for j in 0..self.offsets.len() {
            // `ball_geometry_avx`'s expressions
            let (co, so) = self.offsets[j];
            let (co, so) = (_mm512_set1_pd(co), _mm512_set1_pd(so));
            let ct = _mm512_sub_pd(_mm512_mul_pd(cc, co), _mm512_mul_pd(sc, so));
            let st = _mm512_add_pd(_mm512_mul_pd(sc, co), _mm512_mul_pd(cc, so));
            let delta = _mm512_sub_pd(
                _mm512_add_pd(_mm512_mul_pd(x, ct), _mm512_mul_pd(yy, st)),
                clearance,
            );
            // δ > 0 or NaN: not δ ≤ 0
            let touching = _mm512_cmp_pd_mask::<_CMP_NLE_UQ>(delta, zero);
            // no lane touches: no force, and its divisions are skipped (an untouched lane's
            // values are the zeros the law gives it anyway)
            let fast = if touching != 0 {
                law.fast_avx512(delta)
            } else {
                Fast8 {
                    force: zero,
                    q: zero,
                    slow: 0,
                    loaded: 0,
                    q_raw: zero,
                    aux: zero,
                }
            };
            let (mut force, mut q) = (fast.force, fast.q);
            let (slow, loaded) = (
                BYTE_MASKS[fast.slow as usize],
                BYTE_MASKS[fast.loaded as usize],
            );
            if record {
                // Regime::Elastic is 1, Regime::NoContact 0: the loaded flags are the codes
                self.regime[j] = loaded.to_ne_bytes();
            }
            let slow = slow & self.alive;
            if slow != 0 {
                // the slow lanes' inputs read from memory, their results put into the
                // registers lane by lane (a vector load of scalar stores would wait for them
                // to reach the cache)
                let mut a = [[0.0; LANES]; 3];
                store8(&mut a[0], delta);
                store8(&mut a[1], fast.q_raw);
                store8(&mut a[2], fast.aux);
                let [da, qr, xa] = &a;
                for l in Self::lanes_of(slow) {
                    let (mut fl, mut ql) = (0.0, 0.0);
                    self.slow_lane(law, j, l, t, [da[l], qr[l], xa[l]], &mut fl, &mut ql);
                    let lane: __mmask8 = 1 << l;
                    force = _mm512_mask_mov_pd(force, lane, _mm512_set1_pd(fl));
                    q = _mm512_mask_mov_pd(q, lane, _mm512_set1_pd(ql));
                }
            }
            fx = _mm512_add_pd(fx, _mm512_mul_pd(force, ct));
            fy = _mm512_add_pd(fy, _mm512_mul_pd(force, st));
            if record {
                store8(&mut self.interference[j], delta);
                store8(&mut self.q[j], q);
                store8(&mut self.force[j], force);
            }
        }
        let inv_m = load8(&self.inv_mass);
        let a_u = load8(&self.unbalance_acceleration);
        let c = load8(&self.damping);
        let (vx, vy) = (load8(&y[1]), load8(&y[3]));
        store8(&mut dydt[0], vx);
        store8(
            &mut dydt[1],
            _mm512_sub_pd(
                _mm512_add_pd(load8(&self.gravity), _mm512_mul_pd(a_u, load8(&cw))),
                _mm512_mul_pd(_mm512_add_pd(fx, _mm512_mul_pd(c, vx)), inv_m),
            ),
        );
        store8(&mut dydt[2], vy);
        store8(
            &mut dydt[3],
            _mm512_sub_pd(
                _mm512_mul_pd(a_u, load8(&sw)),
                _mm512_mul_pd(_mm512_add_pd(fy, _mm512_mul_pd(c, vy)), inv_m),
            ),
        );
    }
}
