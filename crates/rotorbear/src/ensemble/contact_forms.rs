//! The lane forms of the contact laws ([`super::lane_contact::LaneContact`]): Komvopoulos–Ye
//! on a sphere-on-flat contact ([`KyLanes`], with its own AVX-512 code), Hertz ([`HertzLanes`])
//! and two Hertz contacts in series ([`HertzSeriesLanes`]), each the scalar law's arithmetic in
//! the same order on the elastic branch; and [`lane_law`], which builds the form of a lane
//! group's contacts.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]

use super::lane_contact::LaneContact;
#[cfg(target_arch = "x86_64")]
use super::lane_contact::{Fast8, FastAvx};
#[cfg(target_arch = "x86_64")]
use super::simd::{gt_avx, le_avx, load, load8};
use super::simd::{mask, PerLane};
use super::LANES;
use crate::contact::{BallContact, Hertz, KomvopoulosYe, Law, Regime};
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;
use std::f64::consts::PI;

/// The elastic branch's dF/dδ factor 2√2/3 (`KomvopoulosYe::elastic_force_stiffness`).
use crate::contact::ELASTIC_STIFFNESS_FACTOR as KY_STIFFNESS_FACTOR;
/// Eq. 4's factor and the upper bound of the elastic range of Q: the law's own constants.
pub(crate) use crate::contact::{ELASTIC_FORCE_FACTOR as KY_ELASTIC_FACTOR, Q_ELASTIC_LIMIT};
use crate::contact::{Q_MEDIUM_LIMIT as KY_MEDIUM_LIMIT, Q_SMALL_LIMIT as KY_SMALL_LIMIT};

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
) -> FastAvx {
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

/// No intermediate for [`LaneContact::off_branch`].
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn zero_aux() -> __m256d {
    _mm256_setzero_pd()
}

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

/// `settle` of eight lanes from lane masks: a lane on the fast branch keeps the force and Q
/// bits, the others get +0.0 (as `settle_avx`'s `and` with an all-zeros mask).
///
/// # Safety
/// AVX-512F.
#[cfg(target_arch = "x86_64")]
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

/// Komvopoulos–Ye on one sphere-on-flat contact at `scale · δ` (½ for the symmetric ball, 1 for
/// the whole δ): Eqs. 1, 2, 4, 5, 6 of `KomvopoulosYe::area_force`, elastic branch only.
pub(crate) struct KyLanes {
    /// Each lane's law (for the contacts past the elastic range).
    pub laws: [KomvopoulosYe; LANES],
    pub scale: f64,
    pub radius: PerLane,
    pub modulus_over_yield: PerLane,
    pub yield_stress: PerLane,
    /// Eq. 10's mean pressure over S_y (`large_mean_pressure_ratio`).
    pub large_mean_pressure_ratio: PerLane,
}

impl LaneContact for KyLanes {
    #[inline(always)]
    fn fast(&self, delta: &PerLane, force: &mut PerLane, q: &mut PerLane) -> (u64, u64) {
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
    unsafe fn stiffness_at_avx(&self, half: usize, delta: __m256d, at: &FastAvx) -> [__m256d; 2] {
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
        [_mm256_mul_pd(_mm256_set1_pd(self.scale), law), at[3]]
    }

    /// Eqs. 1, 2, 4, 5, 6 on all eight lanes: [`Self::fast_avx`]'s operations.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx512(&self, delta: __m512d) -> Fast8 {
        let d = _mm512_mul_pd(_mm512_set1_pd(self.scale), delta);
        let r = load8(&self.radius);
        let sy = load8(&self.yield_stress);
        // 2·R is exact, so this is the scalar `2.0 * r - d`
        let two_r_minus_d = _mm512_sub_pd(_mm512_add_pd(r, r), d);
        let a_prime_sq = _mm512_mul_pd(d, two_r_minus_d); // Eq. 2
        let truncated_area = _mm512_mul_pd(_mm512_set1_pd(PI), a_prime_sq); // Eq. 6
        let ql = _mm512_mul_pd(
            load8(&self.modulus_over_yield),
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

    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> FastAvx {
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
    pub stiffness: PerLane,
    pub equivalent_radius: PerLane,
    pub modulus_over_yield: PerLane,
}

impl LaneContact for HertzLanes {
    #[inline(always)]
    fn fast(&self, delta: &PerLane, force: &mut PerLane, q: &mut PerLane) -> (u64, u64) {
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
    unsafe fn fast_avx(&self, half: usize, delta: __m256d) -> FastAvx {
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
    unsafe fn stiffness_at_avx(&self, half: usize, delta: __m256d, at: &FastAvx) -> [__m256d; 2] {
        let d = _mm256_mul_pd(_mm256_set1_pd(self.scale), delta);
        let law = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_set1_pd(1.5), load(&self.stiffness, half)),
            _mm256_sqrt_pd(d),
        );
        [_mm256_mul_pd(_mm256_set1_pd(self.scale), law), at[3]]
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
    pub ci: PerLane,
    /// c_i + c_o.
    pub c_sum: PerLane,
    /// Largest total interference R_eq,i + R_eq,o (m).
    pub limit: PerLane,
}

impl LaneContact for HertzSeriesLanes {
    #[inline(always)]
    fn fast(&self, delta: &PerLane, force: &mut PerLane, q: &mut PerLane) -> (u64, u64) {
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
    unsafe fn fast_avx(&self, half: usize, d: __m256d) -> FastAvx {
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

/// The lane form of a family of contacts.
// Built once per lane group and matched once per run: the size does not matter.
#[allow(clippy::large_enum_variant)]
pub(crate) enum LaneLaw {
    Ky(KyLanes),
    Hertz(HertzLanes),
    HertzSeries(HertzSeriesLanes),
}

/// Which lane form a model's contact takes (None: scalar only). A Komvopoulos–Ye contact with
/// blended jumps (`contact.jump_width` > 0) runs on the scalar path: the lanes' elastic branch
/// and their vector Eqs. 7–10 know the paper's sharp branches only, and the blended runs (the
/// artefact study's few) do not pay for a blend in every lane's arithmetic.
pub(crate) fn contact_kind(contact: &BallContact) -> Option<u8> {
    if contact.jump_width() > 0.0 {
        return None;
    }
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
        let p = |f: &dyn Fn(&KomvopoulosYe) -> f64| -> PerLane {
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
            let ci: PerLane = std::array::from_fn(|l| inner.stiffness[l].powf(-2.0 / 3.0));
            let co: PerLane = std::array::from_fn(|l| outer.stiffness[l].powf(-2.0 / 3.0));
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
