//! The contact of one ball in every lane: [`LaneContact`], the interface each lane form of a
//! contact law implements (the forms themselves are in [`super::contact_forms`]) in its three
//! widths — plain lane loops ([`LaneContact::fast`]), two AVX halves
//! ([`LaneContact::fast_avx`]) and one AVX-512 register ([`LaneContact::fast_avx512`], whose
//! values are [`Fast8`]; a form without its own AVX-512 code joins its AVX halves,
//! [`from_halves`]).

use super::simd::PerLane;
#[cfg(target_arch = "x86_64")]
use super::simd::{join, join_mask};
use crate::contact::Regime;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// [`LaneContact::fast_avx`]'s values on four lanes: (force, Q, needs-the-scalar-law mask,
/// loaded-elastic mask, unmasked Q, the form's intermediate for [`LaneContact::off_branch`]).
#[cfg(target_arch = "x86_64")]
pub(crate) type FastAvx = [__m256d; 6];

/// The per-lane evaluation of one family of contacts at the total interference δ of one ball.
pub(crate) trait LaneContact {
    /// Writes force (N) and Q of the lanes whose contact is on the elastic branch (0 for
    /// unloaded lanes) and returns (lanes that need the scalar law, loaded elastic lanes) as
    /// bit masks. A lane in neither mask is unloaded.
    fn fast(&self, delta: &PerLane, force: &mut PerLane, q: &mut PerLane) -> (u64, u64);

    /// [`LaneContact::fast`] on the four lanes `4·half..4·half + 4` in AVX registers, the same
    /// operations in the same order: (force, Q, needs-the-scalar-law mask, loaded-elastic mask,
    /// unmasked Q, the form's intermediate for [`LaneContact::off_branch`]), the masks all ones
    /// or all zeros per lane.
    ///
    /// # Safety
    /// Only where the CPU has AVX (the caller is compiled with it, see [`super::kernel`]), and
    /// `half` is 0 or 1.
    #[cfg(target_arch = "x86_64")]
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> FastAvx;

    /// [`LaneContact::fast_avx`] on all eight lanes in one AVX-512 register, the same
    /// operations (so the same values). This default runs both AVX halves
    /// ([`from_halves`]); the Komvopoulos–Ye form has its own.
    ///
    /// # Safety
    /// Only where the CPU has AVX-512F (the caller is compiled with it, see [`super::kernel`]).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx512(&self, delta: __m512d) -> Fast8 {
        from_halves(self, delta)
    }

    /// The ball stiffness dF/dδ the scalar `force_and_stiffness` gives at δ, from `at`, the
    /// [`LaneContact::fast_avx`] values there (so an evaluation of the right-hand side adds
    /// the stiffness without evaluating the force again): (the stiffness, the mask of the
    /// lanes where both are the elastic branch's). This default takes the one-sided
    /// difference between δ and δ + h, h = 10⁻⁶ δ, and masks the lanes with both on the
    /// elastic branch (`force_and_stiffness` for a contact without a closed-form elastic
    /// stiffness); the Komvopoulos–Ye and Hertz forms give the closed form
    /// (`elastic_force_stiffness`).
    ///
    /// # Safety
    /// As [`LaneContact::fast_avx`].
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn stiffness_at_avx(&self, half: usize, delta: __m256d, at: &FastAvx) -> [__m256d; 2] {
        let dh = _mm256_mul_pd(_mm256_set1_pd(crate::model::STIFFNESS_STEP), delta);
        let above = self.fast_avx(half, _mm256_add_pd(delta, dh));
        let both = _mm256_and_pd(at[3], above[3]);
        let stiffness = _mm256_div_pd(_mm256_sub_pd(above[0], at[0]), dh);
        [stiffness, both]
    }

    /// Lane `l`'s unmasked Q and intermediate at δ, as [`LaneContact::fast_avx`] computes them,
    /// for [`LaneContact::off_branch`] (forms without it: unused).
    #[inline(always)]
    fn raw_at(&self, _l: usize, _delta: f64) -> (f64, f64) {
        (f64::NAN, f64::NAN)
    }

    /// (force, regime, Q) of lane `l`'s contact at δ off the fast branch, where this form can
    /// evaluate it straight with the scalar law's own arithmetic, given the lane's unmasked Q
    /// and intermediate from the fast branch; None sends it through the scalar law's full
    /// evaluation (faults, NaN, other laws).
    #[inline(always)]
    fn off_branch(&self, _l: usize, _delta: f64, _q: f64, _aux: f64) -> Option<(f64, Regime, f64)> {
        None
    }

    /// [`LaneContact::off_branch`] on the four lanes `4·half..4·half + 4` in AVX registers, the
    /// same operations in the same order, from δ and [`LaneContact::fast_avx`]'s unmasked Q and
    /// intermediate there: (force, Q, the lanes it evaluates — all ones or all zeros —, and the
    /// regime codes' increments past `ElastoplasticSmall`: the masks Q > 21 and Q > 400), or
    /// `None` where the form has no such branch (every lane off the fast branch then takes the
    /// scalar law). A lane it does not evaluate takes [`LaneContact::off_branch`] or the scalar
    /// law.
    ///
    /// # Safety
    /// As [`LaneContact::fast_avx`]; the CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn off_branch_avx(
        &self,
        _half: usize,
        _delta: __m256d,
        _q: __m256d,
        _aux: __m256d,
    ) -> Option<[__m256d; 5]> {
        None
    }
}

/// [`LaneContact::fast_avx512`]'s values of eight lanes, as [`LaneContact::fast_avx`]'s of
/// four: force (0 off the fast branch), Q (likewise), the lanes that need the scalar law, the
/// loaded elastic lanes, the unmasked Q and the form's intermediate for
/// [`LaneContact::off_branch`].
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(crate) struct Fast8 {
    pub force: __m512d,
    pub q: __m512d,
    pub slow: __mmask8,
    pub loaded: __mmask8,
    pub q_raw: __m512d,
    pub aux: __m512d,
}

/// [`LaneContact::fast_avx512`] of a form without its own AVX-512 code: its
/// [`LaneContact::fast_avx`] on both halves, joined (the same values).
///
/// # Safety
/// AVX-512F.
#[cfg(target_arch = "x86_64")]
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
