//! The SIMD primitives the lanes are written in: one `f64` per lane ([`PerLane`]), loads and
//! stores of a quantity's two AVX halves (four lanes each) or its one AVX-512 register (all
//! eight), lane compares, and the tables between lane masks of bits, bytes and registers.

use super::LANES;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// One value per lane.
pub(crate) type PerLane = [f64; LANES];

// the AVX form holds a quantity in two registers of four lanes and a lane mask in one byte
const _: () = assert!(LANES == 8);

/// Four lanes of `v` from lane `4·half`.
///
/// # Safety
/// AVX; `half` is 0 or 1.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn load(v: &PerLane, half: usize) -> __m256d {
    _mm256_loadu_pd(v.as_ptr().add(4 * half))
}

/// Stores four lanes into `v` from lane `4·half`.
///
/// # Safety
/// AVX; `half` is 0 or 1.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn store(v: &mut PerLane, half: usize, x: __m256d) {
    _mm256_storeu_pd(v.as_mut_ptr().add(4 * half), x)
}

/// `a ≤ b` per lane (ordered: false for NaN).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn le_avx(a: __m256d, b: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_LE_OQ>(a, b)
}

/// `a > b` per lane (ordered: false for NaN).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn gt_avx(a: __m256d, b: __m256d) -> __m256d {
    _mm256_cmp_pd::<_CMP_GT_OQ>(a, b)
}

/// The all-ones mask of lane `l` of four (`_mm256_blendv_pd` reads the sign bits).
#[cfg(target_arch = "x86_64")]
pub(super) const LANE_MASKS: [__m256i; 4] = {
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
pub(super) const HALF_MASKS: [__m256i; 16] = {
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
pub(super) fn lane_bits(bytes: u64) -> u64 {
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

/// One flag byte per lane as a bit mask with a byte per lane (lane l in byte l).
#[inline(always)]
pub(super) fn mask(bytes: [u8; LANES]) -> u64 {
    u64::from_ne_bytes(bytes)
}

/// All eight lanes of `v`.
///
/// # Safety
/// AVX-512F.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn load8(v: &PerLane) -> __m512d {
    _mm512_loadu_pd(v.as_ptr())
}

/// Stores all eight lanes into `v`.
///
/// # Safety
/// AVX-512F.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn store8(v: &mut PerLane, x: __m512d) {
    _mm512_storeu_pd(v.as_mut_ptr(), x)
}

/// Two four-lane registers as one of eight (`lo` in lanes 0–3).
///
/// # Safety
/// AVX-512F.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn join(lo: __m256d, hi: __m256d) -> __m512d {
    _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(lo), hi)
}

/// A lane mask of two AVX compare results (all ones or all zeros per lane).
///
/// # Safety
/// AVX.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn join_mask(lo: __m256d, hi: __m256d) -> __mmask8 {
    (_mm256_movemask_pd(lo) | (_mm256_movemask_pd(hi) << 4)) as __mmask8
}
