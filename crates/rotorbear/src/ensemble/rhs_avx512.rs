//! The lanes' right-hand side in AVX-512 registers: all eight lanes of a quantity in one
//! 512-bit register and a lane mask in one `__mmask8` ([`LaneRotors::rhs_avx512`]).
//!
//! The same operations in the same order as [`LaneRotors::rhs_avx`] (and so as the scalar model):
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
use super::lane_contact::{Fast8, LaneContact};
use super::rotor_rhs::LaneRotors;
use super::simd::{load8, store8, PerLane, BYTE_MASKS};
use super::LANES;
use std::arch::x86_64::*;

impl LaneRotors {
    /// [`LaneRotors::rhs_avx`] with each quantity of all eight lanes in one AVX-512 register, the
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
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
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
