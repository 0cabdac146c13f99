//! The lane-parallel contact laws and right-hand side: structure of arrays, one `f64` per lane.
//!
//! Every function here repeats, lane by lane, the arithmetic of the scalar model
//! ([`crate::model::RotorBearing`]'s right-hand side and the contact laws' `evaluate`) in the
//! same order, so that each lane's result has the same bits. Three forms of the same code:
//! [`Rotors::rhs`] and [`LaneContact::fast`] are plain `for l in 0..LANES` loops over arrays,
//! which the compiler vectorises for the target the caller was compiled for (the baseline
//! path, see [`super::kernel`]); [`Rotors::rhs_avx`] and [`LaneContact::fast_avx`] write the
//! same operations out in AVX intrinsics, two registers of four lanes per quantity (the AVX2
//! path); [`Rotors::rhs_avx512`] and [`LaneContact::fast_avx512`] in AVX-512 intrinsics, one
//! register of eight lanes ([`super::avx512`], the forced AVX-512 path). IEEE `+ − × ÷ √` give
//! the same bits in a vector lane as in a scalar register, and no form fuses a multiply and
//! an add. Only the elastic
//! branches run in lanes. Off them, a Komvopoulos–Ye contact inside the law's range takes the
//! law's own branch code (`KomvopoulosYe::area_force_at`, with the Q and truncated area the
//! vector code computed, [`LaneContact::off_branch`]) on the AVX path; everything else (NaN,
//! interference beyond the range, the portable path's elastoplastic contacts) is handed back
//! as a lane mask and evaluated by the scalar law itself.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]

use super::LANES;
use crate::bearing::{LaneClock, PhaseClock};
use crate::contact::{BallContact, ContactFault, Hertz, KomvopoulosYe, Law, Regime};
use crate::model::{BallState, RotorBearing, RotorFault};
use crate::solver::SolveError;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;
use std::f64::consts::PI;

/// The elastic branch's dF/dδ factor 2√2/3 (`KomvopoulosYe::elastic_force_stiffness`).
use crate::contact::ELASTIC_STIFFNESS_FACTOR as KY_STIFFNESS_FACTOR;
/// Eq. 4's factor and the upper bound of the elastic range of Q: the law's own constants.
pub(crate) use crate::contact::{ELASTIC_FORCE_FACTOR as KY_ELASTIC_FACTOR, Q_ELASTIC_LIMIT};
use crate::contact::{Q_MEDIUM_LIMIT as KY_MEDIUM_LIMIT, Q_SMALL_LIMIT as KY_SMALL_LIMIT};

/// One value per lane.
pub(crate) type V = [f64; LANES];

// the AVX form holds a quantity in two registers of four lanes and a lane mask in one byte
const _: () = assert!(LANES == 8);

/// The per-lane evaluation of one family of contacts at the total interference δ of one ball.
pub(crate) trait LaneContact {
    /// Writes force (N) and Q of the lanes whose contact is on the elastic branch (0 for
    /// unloaded lanes) and returns (lanes that need the scalar law, loaded elastic lanes) as
    /// bit masks. A lane in neither mask is unloaded.
    fn fast(&self, delta: &V, force: &mut V, q: &mut V) -> (u64, u64);

    /// [`LaneContact::fast`] on the four lanes `4·half..4·half + 4` in AVX registers, the same
    /// operations in the same order: (force, Q, needs-the-scalar-law mask, loaded-elastic mask,
    /// unmasked Q, the form's intermediate for [`LaneContact::off_branch`]), the masks all ones
    /// or all zeros per lane.
    ///
    /// # Safety
    /// Only where the CPU has AVX (the caller is compiled with it, see [`super::kernel`]), and
    /// `half` is 0 or 1.
    #[cfg(target_arch = "x86_64")]
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> [__m256d; 6];

    /// [`LaneContact::fast_avx`] on all eight lanes in one AVX-512 register, the same
    /// operations (so the same values). This default runs both AVX halves
    /// ([`super::avx512::from_halves`]); the Komvopoulos–Ye form has its own.
    ///
    /// # Safety
    /// Only where the CPU has AVX-512F (the caller is compiled with it, see [`super::kernel`]).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx512(&self, delta: __m512d) -> super::avx512::Fast8 {
        super::avx512::from_halves(self, delta)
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
    unsafe fn stiffness_at_avx(
        &self,
        half: usize,
        delta: __m256d,
        at: &[__m256d; 6],
    ) -> (__m256d, __m256d) {
        let dh = _mm256_mul_pd(_mm256_set1_pd(crate::model::STIFFNESS_STEP), delta);
        let above = self.fast_avx(half, _mm256_add_pd(delta, dh));
        let both = _mm256_and_pd(at[3], above[3]);
        let stiffness = _mm256_div_pd(_mm256_sub_pd(above[0], at[0]), dh);
        (stiffness, both)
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

/// What an AVX evaluation of the right-hand side ([`Rotors::rhs_avx_with`]) hands on per
/// ball besides its forces: the variational equations' stiffness
/// ([`super::tangent`]), or nothing ([`NoHook`]).
#[cfg(target_arch = "x86_64")]
pub(super) trait BallHook {
    /// Whether the evaluation calls the hook at all (false: the plain right-hand side).
    const ON: bool;

    /// The evaluation begins: (cos, sin) of each lane's cage angle.
    fn begin(&mut self, cage_phase: [V; 2]);

    /// Ball `j` at time `t`: its [cos θ, sin θ, δ, touching mask] and the lane form's
    /// [`LaneContact::fast_avx`] values at δ of the halves where a lane touches (`touched`;
    /// the others' values are zeros, never read).
    ///
    /// # Safety
    /// AVX.
    #[allow(clippy::too_many_arguments)]
    unsafe fn ball<C: LaneContact>(
        &mut self,
        rotors: &Rotors,
        law: &C,
        t: f64,
        j: usize,
        geometry: &[[__m256d; 2]; 4],
        values: &[[__m256d; 6]; 2],
        touched: [bool; 2],
    );
}

/// The plain right-hand side: no hook.
#[cfg(target_arch = "x86_64")]
pub(super) struct NoHook;

#[cfg(target_arch = "x86_64")]
impl BallHook for NoHook {
    const ON: bool = false;
    #[inline(always)]
    fn begin(&mut self, _: [V; 2]) {}
    #[inline(always)]
    unsafe fn ball<C: LaneContact>(
        &mut self,
        _: &Rotors,
        _: &C,
        _: f64,
        _: usize,
        _: &[[__m256d; 2]; 4],
        _: &[[__m256d; 6]; 2],
        _: [bool; 2],
    ) {
    }
}

/// Four lanes of `v` from lane `4·half`.
///
/// # Safety
/// AVX; `half` is 0 or 1.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn load(v: &V, half: usize) -> __m256d {
    _mm256_loadu_pd(v.as_ptr().add(4 * half))
}

/// Stores four lanes into `v` from lane `4·half`.
///
/// # Safety
/// AVX; `half` is 0 or 1.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn store(v: &mut V, half: usize, x: __m256d) {
    _mm256_storeu_pd(v.as_mut_ptr().add(4 * half), x)
}

/// `settle` on four lanes: (force, Q, slow, loaded, unmasked Q, `aux`) from the NaN test of δ,
/// the contact test, the elastic-range test and the branch's force and Q.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn settle_avx(
    nan: __m256d,
    contact: __m256d,
    inside: __m256d,
    f: __m256d,
    q: __m256d,
    aux: __m256d,
) -> [__m256d; 6] {
    let fast = _mm256_and_pd(contact, inside);
    [
        // an all-ones lane keeps the value's bits, an all-zeros one gives +0.0
        _mm256_and_pd(fast, f),
        _mm256_and_pd(fast, q),
        _mm256_or_pd(nan, _mm256_andnot_pd(inside, contact)),
        fast,
        q,
        aux,
    ]
}

/// `a ≤ b` per lane (ordered: false for NaN).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn le_avx(a: __m256d, b: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_LE_OQ>(a, b)
}

/// `a > b` per lane (ordered: false for NaN).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn gt_avx(a: __m256d, b: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_GT_OQ>(a, b)
}

/// (cos θ_j, sin θ_j, δ_j, touching) of one ball with offset (cos, sin) `offset` in the two
/// halves of the lanes: `θ_j = ω_c t + offset` from the cage phase (cos, sin) `cage`, the
/// interference `x cos θ + y sin θ − clearance` from the displacements `xy`, and the lanes
/// where δ > 0 or NaN (not δ ≤ 0) — the scalar right-hand side's expressions in its order.
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn ball_geometry_avx(
    (co, so): (f64, f64),
    [cc, sc]: [[__m256d; 2]; 2],
    [x, yy]: [[__m256d; 2]; 2],
    clearance: [__m256d; 2],
) -> [[__m256d; 2]; 4] {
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

/// No intermediate for [`LaneContact::off_branch`].
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn zero_aux() -> __m256d {
    _mm256_setzero_pd()
}

/// The all-ones mask of lane `l` of four (`_mm256_blendv_pd` reads the sign bits).
#[cfg(target_arch = "x86_64")]
const LANE_MASKS: [__m256i; 4] = {
    let mut t = [[0i64; 4]; 4];
    let mut l = 0;
    while l < 4 {
        t[l][l] = -1;
        l += 1;
    }
    // SAFETY: [i64; 4] and __m256i have the same size, and every bit pattern is valid for both
    unsafe { std::mem::transmute::<[[i64; 4]; 4], [__m256i; 4]>(t) }
};

/// The all-ones masks of the lanes of a 4-bit lane mask (lane l of four in bit l).
#[cfg(target_arch = "x86_64")]
const HALF_MASKS: [__m256i; 16] = {
    let mut t = [[0i64; 4]; 16];
    let mut b = 0;
    while b < 16 {
        let mut l = 0;
        while l < 4 {
            if b & (1 << l) != 0 {
                t[b][l] = -1;
            }
            l += 1;
        }
        b += 1;
    }
    // SAFETY: [i64; 4] and __m256i have the same size, and every bit pattern is valid for both
    unsafe { std::mem::transmute::<[[i64; 4]; 16], [__m256i; 16]>(t) }
};

/// The 8-bit lane mask (lane l in bit l) of a byte mask of 0s and 1s (lane l in byte l): the
/// multiplication gathers bit 0 of every byte into the top byte.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn lane_bits(bytes: u64) -> u64 {
    (bytes & 0x0101_0101_0101_0101).wrapping_mul(0x0102_0408_1020_4080) >> 56
}

/// The byte mask (lane l in byte l) of a 8-bit lane mask (lane l in bit l).
#[cfg(target_arch = "x86_64")]
pub(super) const BYTE_MASKS: [u64; 256] = {
    let mut t = [0u64; 256];
    let mut b = 0;
    while b < 256 {
        let mut l = 0;
        while l < LANES {
            if b & (1 << l) != 0 {
                t[b] |= 1 << (8 * l);
            }
            l += 1;
        }
        b += 1;
    }
    t
};

/// (needs the scalar law, loaded on the fast branch, force, Q) of one lane: the scalar law
/// takes NaN and every contact off the fast branch (`inside`), unloaded lanes give zeros.
/// Non-short-circuit `&`/`|` and byte flags keep the lane loop free of branches, so it
/// compiles to vector compares and blends.
#[inline(always)]
fn settle(nan: bool, contact: bool, inside: bool, f: f64, q: f64) -> (u8, u8, f64, f64) {
    let fast = contact & inside;
    (
        (nan | (contact & !inside)) as u8,
        fast as u8,
        if fast { f } else { 0.0 },
        if fast { q } else { 0.0 },
    )
}

/// One flag byte per lane as a bit mask with a byte per lane (lane l in byte l).
#[inline(always)]
fn mask(bytes: [u8; LANES]) -> u64 {
    u64::from_ne_bytes(bytes)
}

/// Komvopoulos–Ye on one sphere-on-flat contact at `scale · δ` (½ for the symmetric ball, 1 for
/// the whole δ): Eqs. 1, 2, 4, 5, 6 of `KomvopoulosYe::area_force`, elastic branch only.
pub(crate) struct KyLanes {
    /// Each lane's law (for the contacts past the elastic range).
    pub laws: [KomvopoulosYe; LANES],
    pub scale: f64,
    pub radius: V,
    pub modulus_over_yield: V,
    pub yield_stress: V,
    /// Eq. 10's mean pressure over S_y (`large_mean_pressure_ratio`).
    pub large_mean_pressure_ratio: V,
}

impl LaneContact for KyLanes {
    #[inline(always)]
    fn fast(&self, delta: &V, force: &mut V, q: &mut V) -> (u64, u64) {
        let mut slow = [0u8; LANES];
        let mut loaded = [0u8; LANES];
        for l in 0..LANES {
            let d = self.scale * delta[l];
            let r = self.radius[l];
            let sy = self.yield_stress[l];
            let a_prime_sq = d * (2.0 * r - d); // Eq. 2
            let truncated_area = PI * a_prime_sq; // Eq. 6
            let ql = self.modulus_over_yield[l] * (d / (2.0 * r - d)).sqrt(); // Eq. 1
            let area = truncated_area / 2.0; // Eq. 5
            let f = area * KY_ELASTIC_FACTOR * ql * sy; // Eq. 4
            let elastic = (d <= r) & (ql <= Q_ELASTIC_LIMIT);
            (slow[l], loaded[l], force[l], q[l]) =
                settle(delta[l].is_nan(), d > 0.0, elastic, f, ql);
        }
        (mask(slow), mask(loaded))
    }

    /// `BallContact::evaluate_summary` → `KomvopoulosYe::evaluate` at `scale · δ` for
    /// 0 < scale·δ ≤ R: the law's own branches (the elastoplastic ones, Eqs. 7–10).
    /// Its Q (Eq. 1) and truncated area A' (Eq. 6) are the fast branch's.
    #[inline(always)]
    fn off_branch(&self, l: usize, delta: f64, q: f64, aux: f64) -> Option<(f64, Regime, f64)> {
        let d = self.scale * delta;
        (d > 0.0 && d <= self.laws[l].radius).then(|| {
            let (_, force, regime, q) = self.laws[l].area_force_at(aux, q);
            (force, regime, q)
        })
    }

    /// `KomvopoulosYe::area_force_at` on the lanes with 0 < scale·δ ≤ R and Q > 1.78 (those
    /// [`Self::off_branch`] takes off the elastic branch): Eqs. 7–10, the same operations per
    /// lane (ln as [`super::log::log_avx`], which is the law's `libm::log`), the branch's
    /// divisor and factor chosen per lane so that one division serves all three.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn off_branch_avx(
        &self,
        half: usize,
        delta: __m256d,
        q: __m256d,
        truncated_area: __m256d,
    ) -> Option<[__m256d; 5]> {
        let c = |v: f64| _mm256_set1_pd(v);
        let d = _mm256_mul_pd(c(self.scale), delta);
        let covered = _mm256_and_pd(
            _mm256_and_pd(
                gt_avx(d, _mm256_setzero_pd()),
                le_avx(d, load(&self.radius, half)),
            ),
            gt_avx(q, c(Q_ELASTIC_LIMIT)),
        );
        let ln_q = super::log::log_avx(q);
        let small = le_avx(q, c(KY_SMALL_LIMIT));
        let medium = le_avx(q, c(KY_MEDIUM_LIMIT));
        // Eq. 8: 0.05·ln²Q − 0.57·ln Q + 2.41 (`eq8_area_divisor`), Eq. 10: 0.71
        let eq8 = _mm256_add_pd(
            _mm256_sub_pd(
                _mm256_mul_pd(_mm256_mul_pd(c(0.05), ln_q), ln_q),
                _mm256_mul_pd(c(0.57), ln_q),
            ),
            c(2.41),
        );
        let area = _mm256_div_pd(truncated_area, _mm256_blendv_pd(c(0.71), eq8, medium));
        // the mean pressure over S_y: Eq. 7's 0.7·ln Q + 0.66, Eq. 9's 2.9, Eq. 10's own
        let pressure = _mm256_blendv_pd(
            _mm256_blendv_pd(load(&self.large_mean_pressure_ratio, half), c(2.9), medium),
            _mm256_add_pd(_mm256_mul_pd(c(0.7), ln_q), c(0.66)),
            small,
        );
        let force = _mm256_mul_pd(
            _mm256_mul_pd(area, pressure),
            load(&self.yield_stress, half),
        );
        Some([
            force,
            q,
            covered,
            _mm256_andnot_pd(small, covered),
            _mm256_andnot_pd(medium, covered),
        ])
    }

    /// Q (Eq. 1) and the truncated area A' (Eq. 6) at `scale · δ`: [`Self::fast_avx`]'s
    /// operations on one lane.
    #[inline(always)]
    fn raw_at(&self, l: usize, delta: f64) -> (f64, f64) {
        let d = self.scale * delta;
        let r = self.radius[l];
        let two_r_minus_d = (r + r) - d;
        let truncated_area = PI * (d * two_r_minus_d);
        let q = self.modulus_over_yield[l] * (d / two_r_minus_d).sqrt();
        (q, truncated_area)
    }

    /// `KomvopoulosYe::elastic_force_stiffness` at `scale · δ`, times `scale`
    /// (`BallContact::elastic_force_stiffness`): dF/dδ = scale · (2√2/3) S_y Q (3R − 2d) from the
    /// Q of the force.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn stiffness_at_avx(
        &self,
        half: usize,
        delta: __m256d,
        at: &[__m256d; 6],
    ) -> (__m256d, __m256d) {
        let d = _mm256_mul_pd(_mm256_set1_pd(self.scale), delta);
        let r = load(&self.radius, half);
        // 2·d is exact, so this is the scalar `3.0 * r - 2.0 * d`
        let lever = _mm256_sub_pd(_mm256_mul_pd(_mm256_set1_pd(3.0), r), _mm256_add_pd(d, d));
        let law = _mm256_mul_pd(
            _mm256_mul_pd(
                _mm256_mul_pd(
                    _mm256_set1_pd(KY_STIFFNESS_FACTOR),
                    load(&self.yield_stress, half),
                ),
                at[4],
            ),
            lever,
        );
        (_mm256_mul_pd(_mm256_set1_pd(self.scale), law), at[3])
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx512(&self, delta: __m512d) -> super::avx512::Fast8 {
        super::avx512::ky_fast(self, delta)
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> [__m256d; 6] {
        let d = _mm256_mul_pd(_mm256_set1_pd(self.scale), delta);
        let r = load(&self.radius, half);
        let sy = load(&self.yield_stress, half);
        // 2·R is exact, so this is the scalar `2.0 * r - d`
        let two_r_minus_d = _mm256_sub_pd(_mm256_add_pd(r, r), d);
        let a_prime_sq = _mm256_mul_pd(d, two_r_minus_d); // Eq. 2
        let truncated_area = _mm256_mul_pd(_mm256_set1_pd(PI), a_prime_sq); // Eq. 6
        let ql = _mm256_mul_pd(
            load(&self.modulus_over_yield, half),
            _mm256_sqrt_pd(_mm256_div_pd(d, two_r_minus_d)),
        ); // Eq. 1
           // x/2 and x·½ are the same correctly rounded value
        let area = _mm256_mul_pd(truncated_area, _mm256_set1_pd(0.5)); // Eq. 5
        let f = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_mul_pd(area, _mm256_set1_pd(KY_ELASTIC_FACTOR)), ql),
            sy,
        ); // Eq. 4
        let zero = _mm256_setzero_pd();
        let elastic = _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_LE_OQ>(d, r),
            _mm256_cmp_pd::<_CMP_LE_OQ>(ql, _mm256_set1_pd(Q_ELASTIC_LIMIT)),
        );
        settle_avx(
            _mm256_cmp_pd::<_CMP_UNORD_Q>(delta, delta),
            _mm256_cmp_pd::<_CMP_GT_OQ>(d, zero),
            elastic,
            f,
            ql,
            truncated_area,
        )
    }
}

/// Hertz on one contact at `scale · δ` (`Hertz::evaluate`).
pub(crate) struct HertzLanes {
    pub scale: f64,
    pub stiffness: V,
    pub equivalent_radius: V,
    pub modulus_over_yield: V,
}

impl LaneContact for HertzLanes {
    #[inline(always)]
    fn fast(&self, delta: &V, force: &mut V, q: &mut V) -> (u64, u64) {
        let mut slow = [0u8; LANES];
        let mut loaded = [0u8; LANES];
        for l in 0..LANES {
            let d = self.scale * delta[l];
            let r = self.equivalent_radius[l];
            let f = self.stiffness[l] * d * d.sqrt();
            let ql = self.modulus_over_yield[l] * (d / (2.0 * r - d)).sqrt();
            (slow[l], loaded[l], force[l], q[l]) =
                settle(delta[l].is_nan(), d > 0.0, d <= r, f, ql);
        }
        (mask(slow), mask(loaded))
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> [__m256d; 6] {
        let d = _mm256_mul_pd(_mm256_set1_pd(self.scale), delta);
        let (f, ql) = self.force_q_avx(half, d);
        settle_avx(
            _mm256_cmp_pd::<_CMP_UNORD_Q>(delta, delta),
            _mm256_cmp_pd::<_CMP_GT_OQ>(d, _mm256_setzero_pd()),
            _mm256_cmp_pd::<_CMP_LE_OQ>(d, load(&self.equivalent_radius, half)),
            f,
            ql,
            zero_aux(),
        )
    }

    /// `Hertz::elastic_force_stiffness` at `scale · δ`, times `scale`: (3/2) K √d.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn stiffness_at_avx(
        &self,
        half: usize,
        delta: __m256d,
        at: &[__m256d; 6],
    ) -> (__m256d, __m256d) {
        let d = _mm256_mul_pd(_mm256_set1_pd(self.scale), delta);
        let law = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_set1_pd(1.5), load(&self.stiffness, half)),
            _mm256_sqrt_pd(d),
        );
        (_mm256_mul_pd(_mm256_set1_pd(self.scale), law), at[3])
    }
}

impl HertzLanes {
    /// (K·d·√d, Q) of four lanes (`Hertz::evaluate`).
    ///
    /// # Safety
    /// AVX; `half` is 0 or 1.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn force_q_avx(&self, half: usize, d: __m256d) -> (__m256d, __m256d) {
        let r = load(&self.equivalent_radius, half);
        let f = _mm256_mul_pd(
            _mm256_mul_pd(load(&self.stiffness, half), d),
            _mm256_sqrt_pd(d),
        );
        let ql = _mm256_mul_pd(
            load(&self.modulus_over_yield, half),
            _mm256_sqrt_pd(_mm256_div_pd(d, _mm256_sub_pd(_mm256_add_pd(r, r), d))),
        );
        (f, ql)
    }
}

/// Two Hertz contacts in series (the groove geometry with `contact.law = "hertz"`): the fixed
/// split `δ_i = δ c_i/(c_i + c_o)`, `c = K^{-2/3}`, of `BallContact::evaluate`.
pub(crate) struct HertzSeriesLanes {
    pub inner: HertzLanes,
    pub outer: HertzLanes,
    /// c_i = K_i^{-2/3}.
    pub ci: V,
    /// c_i + c_o.
    pub c_sum: V,
    /// Largest total interference R_eq,i + R_eq,o (m).
    pub limit: V,
}

impl LaneContact for HertzSeriesLanes {
    #[inline(always)]
    fn fast(&self, delta: &V, force: &mut V, q: &mut V) -> (u64, u64) {
        let mut slow = [0u8; LANES];
        let mut loaded = [0u8; LANES];
        for l in 0..LANES {
            let d = delta[l];
            let di = d * self.ci[l] / self.c_sum[l];
            let d_o = d - di;
            let (ri, ro) = (
                self.inner.equivalent_radius[l],
                self.outer.equivalent_radius[l],
            );
            let fi = self.inner.stiffness[l] * di * di.sqrt();
            let fo = self.outer.stiffness[l] * d_o * d_o.sqrt();
            let qi = self.inner.modulus_over_yield[l] * (di / (2.0 * ri - di)).sqrt();
            let qo = self.outer.modulus_over_yield[l] * (d_o / (2.0 * ro - d_o)).sqrt();
            let inside = (d <= self.limit[l]) & (di > 0.0) & (di <= ri) & (d_o > 0.0) & (d_o <= ro);
            let (f, ql) = (0.5 * (fi + fo), qi.max(qo));
            (slow[l], loaded[l], force[l], q[l]) = settle(d.is_nan(), d > 0.0, inside, f, ql);
        }
        (mask(slow), mask(loaded))
    }

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx(&self, half: usize, d: __m256d) -> [__m256d; 6] {
        let di = _mm256_div_pd(
            _mm256_mul_pd(d, load(&self.ci, half)),
            load(&self.c_sum, half),
        );
        let d_o = _mm256_sub_pd(d, di);
        let (fi, qi) = self.inner.force_q_avx(half, di);
        let (fo, qo) = self.outer.force_q_avx(half, d_o);
        let zero = _mm256_setzero_pd();
        let le = le_avx;
        let gt = gt_avx;
        let inside = _mm256_and_pd(
            _mm256_and_pd(
                _mm256_and_pd(le(d, load(&self.limit, half)), gt(di, zero)),
                _mm256_and_pd(
                    le(di, load(&self.inner.equivalent_radius, half)),
                    gt(d_o, zero),
                ),
            ),
            le(d_o, load(&self.outer.equivalent_radius, half)),
        );
        // Q of a loaded elastic lane: 0 < di ≤ R_i and 0 < d_o ≤ R_o with the validated
        // (finite, positive) E'/S_y make both Q finite and positive, so `max` is `f64::max`
        let f = _mm256_mul_pd(_mm256_set1_pd(0.5), _mm256_add_pd(fi, fo));
        settle_avx(
            _mm256_cmp_pd::<_CMP_UNORD_Q>(d, d),
            gt(d, zero),
            inside,
            f,
            _mm256_max_pd(qi, qo),
            zero_aux(),
        )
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

/// The lane form of a family of contacts.
// Built once per lane group and matched once per run: the size does not matter.
#[allow(clippy::large_enum_variant)]
pub(crate) enum LaneLaw {
    Ky(KyLanes),
    Hertz(HertzLanes),
    HertzSeries(HertzSeriesLanes),
}

/// Which lane form a model's contact takes (None: scalar only).
pub(crate) fn contact_kind(contact: &BallContact) -> Option<u8> {
    Some(match contact {
        BallContact::Symmetric(Law::KomvopoulosYe(_)) => 0,
        BallContact::Whole(Law::KomvopoulosYe(_)) => 1,
        BallContact::Symmetric(Law::Hertz(_)) => 2,
        BallContact::Whole(Law::Hertz(_)) => 3,
        BallContact::Series {
            inner: Law::Hertz(_),
            outer: Law::Hertz(_),
        } => 4,
        _ => return None,
    })
}

fn whole_or_symmetric(c: &BallContact) -> &Hertz {
    match c {
        BallContact::Symmetric(Law::Hertz(h)) | BallContact::Whole(Law::Hertz(h)) => h,
        _ => unreachable!("lanes of one contact kind"),
    }
}

fn series(c: &BallContact, inner: bool) -> &Hertz {
    match c {
        BallContact::Series {
            inner: Law::Hertz(i),
            outer: Law::Hertz(o),
        } => {
            if inner {
                i
            } else {
                o
            }
        }
        _ => unreachable!("lanes of one contact kind"),
    }
}

/// Builds the lane form of `contacts` (one per lane, all of one [`contact_kind`]).
pub(crate) fn lane_law(contacts: &[BallContact; LANES]) -> LaneLaw {
    let ky = |scale: f64| {
        let p = |f: &dyn Fn(&KomvopoulosYe) -> f64| -> V {
            std::array::from_fn(|l| match &contacts[l] {
                BallContact::Symmetric(Law::KomvopoulosYe(k))
                | BallContact::Whole(Law::KomvopoulosYe(k)) => f(k),
                _ => unreachable!("lanes of one contact kind"),
            })
        };
        KyLanes {
            laws: std::array::from_fn(|l| match &contacts[l] {
                BallContact::Symmetric(Law::KomvopoulosYe(k))
                | BallContact::Whole(Law::KomvopoulosYe(k)) => k.clone(),
                _ => unreachable!("lanes of one contact kind"),
            }),
            scale,
            radius: p(&|k| k.radius),
            // the same quotient `plasticity_index` receives
            modulus_over_yield: p(&|k| k.modulus / k.yield_stress),
            yield_stress: p(&|k| k.yield_stress),
            large_mean_pressure_ratio: p(&|k| k.large_mean_pressure_ratio),
        }
    };
    let hertz = |scale: f64, pick: &dyn for<'c> Fn(&'c BallContact) -> &'c Hertz| HertzLanes {
        scale,
        stiffness: std::array::from_fn(|l| pick(&contacts[l]).stiffness),
        equivalent_radius: std::array::from_fn(|l| pick(&contacts[l]).equivalent_radius),
        modulus_over_yield: std::array::from_fn(|l| pick(&contacts[l]).modulus_over_yield),
    };
    match &contacts[0] {
        BallContact::Symmetric(Law::KomvopoulosYe(_)) => LaneLaw::Ky(ky(0.5)),
        BallContact::Whole(Law::KomvopoulosYe(_)) => LaneLaw::Ky(ky(1.0)),
        BallContact::Symmetric(Law::Hertz(_)) => LaneLaw::Hertz(hertz(0.5, &whole_or_symmetric)),
        BallContact::Whole(Law::Hertz(_)) => LaneLaw::Hertz(hertz(1.0, &whole_or_symmetric)),
        _ => {
            let inner = hertz(1.0, &|c| series(c, true));
            let outer = hertz(1.0, &|c| series(c, false));
            // the same expressions as `evaluate_series`
            let ci: V = std::array::from_fn(|l| inner.stiffness[l].powf(-2.0 / 3.0));
            let co: V = std::array::from_fn(|l| outer.stiffness[l].powf(-2.0 / 3.0));
            let c_sum = std::array::from_fn(|l| ci[l] + co[l]);
            let limit =
                std::array::from_fn(|l| inner.equivalent_radius[l] + outer.equivalent_radius[l]);
            LaneLaw::HertzSeries(HertzSeriesLanes {
                inner,
                outer,
                ci,
                c_sum,
                limit,
            })
        }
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
pub(crate) struct Rotors {
    pub contacts: [BallContact; LANES],
    pub clearance: V,
    pub inv_mass: V,
    pub damping: V,
    pub gravity: V,
    pub unbalance_acceleration: V,
    pub offsets: Vec<(f64, f64)>,
    /// One clock when every lane turns at the same speeds, else the lanes' clocks as one.
    pub clocks: Clocks,
    /// Ball records of the last recorded right-hand side, ball-major.
    pub interference: Vec<V>,
    pub q: Vec<V>,
    pub force: Vec<V>,
    /// `Regime as u8` of each ball and lane.
    pub regime: Vec<[u8; LANES]>,
    /// Lanes still running (byte l is 1).
    pub alive: u64,
    /// Why a lane stopped.
    pub faults: [Option<SolveError<RotorFault>>; LANES],
}

impl Rotors {
    /// The lanes of `models` (exactly [`LANES`] of one family).
    pub fn new(models: &[RotorBearing]) -> Self {
        debug_assert_eq!(models.len(), LANES);
        let p = |f: &dyn Fn(&RotorBearing) -> f64| -> V { std::array::from_fn(|l| f(&models[l])) };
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
        Rotors {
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
    pub fn summaries(&self) -> ([u32; LANES], V) {
        (self.elastoplastic_counts(), self.max_q())
    }

    /// The largest Q of every lane at the last recorded evaluation ([`Rotors::summaries`]).
    #[inline(always)]
    pub fn max_q(&self) -> V {
        let mut q = [0.0f64; LANES];
        for qj in &self.q {
            for l in 0..LANES {
                q[l] = if qj[l] > q[l] { qj[l] } else { q[l] };
            }
        }
        q
    }

    /// The balls past the elastic range of every lane at the last recorded evaluation
    /// ([`Rotors::summaries`]).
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
    pub(super) fn phases(&mut self, t: f64) -> [V; 4] {
        match &mut self.clocks {
            Clocks::One(c) => c.at(t).map(|v| [v; LANES]),
            Clocks::Lanes(c) => c.at(t),
        }
    }

    /// [`Rotors::rhs`] in AVX registers (two of four lanes each), the same operations in the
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
        y: &[V; 4],
        dydt: &mut [V; 4],
        record: bool,
    ) {
        self.rhs_avx_with(law, t, y, dydt, record, &mut NoHook)
    }

    /// [`Rotors::rhs_avx`], handing each ball's geometry and lane-form values to `hook` as
    /// they are computed (nothing of the right-hand side changes).
    ///
    /// # Safety
    /// As [`Rotors::rhs_avx`].
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) unsafe fn rhs_avx_with<C: LaneContact, B: BallHook>(
        &mut self,
        law: &C,
        t: f64,
        y: &[V; 4],
        dydt: &mut [V; 4],
        record: bool,
        hook: &mut B,
    ) {
        let [cw, sw, cc, sc] = self.phases(t);
        if B::ON {
            hook.begin([cc, sc]);
        }
        let (cc, sc) = ([load(&cc, 0), load(&cc, 1)], [load(&sc, 0), load(&sc, 1)]);
        let x = [load(&y[0], 0), load(&y[0], 1)];
        let yy = [load(&y[2], 0), load(&y[2], 1)];
        let clearance = [load(&self.clearance, 0), load(&self.clearance, 1)];
        let zero = _mm256_setzero_pd();
        let mut fx = [zero; 2];
        let mut fy = [zero; 2];
        for j in 0..self.offsets.len() {
            let geometry = ball_geometry_avx(self.offsets[j], [cc, sc], [x, yy], clearance);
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
                hook.ball(self, law, t, j, &geometry, &values, touched);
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
    /// ([`Rotors::slow_lane`]): their inputs read from memory, their results blended into the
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
    /// else [`Rotors::scalar_lane`].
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
        y: &[V; 4],
        dydt: &mut [V; 4],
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
