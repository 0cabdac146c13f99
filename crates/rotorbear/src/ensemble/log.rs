//! The natural logarithm of four lanes in AVX registers, bit for bit the scalar
//! Komvopoulos–Ye law's `ln` (`libm::log`, FreeBSD's `e_log.c`): its argument
//! reduction x = 2^k·(1 + f), √2/2 < 1 + f < √2, done on the integer bits, and its polynomial
//! in s = f/(2 + f), the same operations in the same order (no fused multiply–adds, as Rust
//! does not contract the scalar ones either).
//!
//! Only the main path is written out: x must be a positive normal number (the special cases
//! of `libm::log` — zero, negative, subnormal, infinite and NaN arguments — are not
//! reproduced). The Komvopoulos–Ye lanes take it for Q > 1.78 only.

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// `libm::log`'s constants (`e_log.c`, by their bits as its comments give them): ln 2 split so
/// that k·LN2_HI is exact, and the coefficients of the polynomial R(s²).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
const LG1: f64 = f64::from_bits(0x3fe5_5555_5555_5593);
const LG2: f64 = f64::from_bits(0x3fd9_9999_9997_fa04);
const LG3: f64 = f64::from_bits(0x3fd2_4924_9422_9359);
const LG4: f64 = f64::from_bits(0x3fcc_71c5_1d8e_78af);
const LG5: f64 = f64::from_bits(0x3fc7_4664_96cb_03de);
const LG6: f64 = f64::from_bits(0x3fc3_9a09_d078_c69f);
const LG7: f64 = f64::from_bits(0x3fc2_f112_df3e_5244);

/// 2⁵²: a double whose low mantissa bits hold a small integer n is 2⁵² + n.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// ln x on four lanes: `libm::log(x)` for every positive normal x, bit for bit.
///
/// # Safety
/// AVX2 (64-bit integer lane shifts and adds).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) unsafe fn log_avx(x: __m256d) -> __m256d {
    let bits = _mm256_castpd_si256(x);
    // hx, the high word, moved so that its exponent field is k + 0x3ff
    let hx = _mm256_add_epi64(
        _mm256_srli_epi64::<32>(bits),
        _mm256_set1_epi64x(0x3ff0_0000 - 0x3fe6_a09e),
    );
    // k = (hx >> 20) − 0x3ff exactly: the integer (hx >> 20) < 2¹² in a mantissa, less 2⁵² + 0x3ff
    let k = _mm256_sub_pd(
        _mm256_castsi256_pd(_mm256_or_si256(
            _mm256_srli_epi64::<20>(hx),
            _mm256_castpd_si256(_mm256_set1_pd(TWO_52)),
        )),
        _mm256_set1_pd(TWO_52 + 1023.0),
    );
    // 1 + f: the mantissa of x with the exponent that puts it in [√2/2, √2)
    let hx = _mm256_add_epi64(
        _mm256_and_si256(hx, _mm256_set1_epi64x(0x000f_ffff)),
        _mm256_set1_epi64x(0x3fe6_a09e),
    );
    let reduced = _mm256_castsi256_pd(_mm256_or_si256(
        _mm256_slli_epi64::<32>(hx),
        _mm256_and_si256(bits, _mm256_set1_epi64x(0xffff_ffff)),
    ));
    let c = |v: f64| _mm256_set1_pd(v);
    let f = _mm256_sub_pd(reduced, c(1.0));
    let hfsq = _mm256_mul_pd(_mm256_mul_pd(c(0.5), f), f);
    let s = _mm256_div_pd(f, _mm256_add_pd(c(2.0), f));
    let z = _mm256_mul_pd(s, s);
    let w = _mm256_mul_pd(z, z);
    let t1 = _mm256_mul_pd(
        w,
        _mm256_add_pd(
            c(LG2),
            _mm256_mul_pd(w, _mm256_add_pd(c(LG4), _mm256_mul_pd(w, c(LG6)))),
        ),
    );
    let t2 = _mm256_mul_pd(
        z,
        _mm256_add_pd(
            c(LG1),
            _mm256_mul_pd(
                w,
                _mm256_add_pd(
                    c(LG3),
                    _mm256_mul_pd(w, _mm256_add_pd(c(LG5), _mm256_mul_pd(w, c(LG7)))),
                ),
            ),
        ),
    );
    let r = _mm256_add_pd(t2, t1);
    // s·(hfsq + R) + k·LN2_LO − hfsq + f + k·LN2_HI, left to right
    let sum = _mm256_add_pd(
        _mm256_mul_pd(s, _mm256_add_pd(hfsq, r)),
        _mm256_mul_pd(k, c(LN2_LO)),
    );
    _mm256_add_pd(
        _mm256_add_pd(_mm256_sub_pd(sum, hfsq), f),
        _mm256_mul_pd(k, c(LN2_HI)),
    )
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::contact::komvopoulos_ye_ln as ln;

    /// `log_avx` of `xs`, four at a time.
    #[target_feature(enable = "avx2")]
    unsafe fn logs(xs: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; xs.len()];
        for (x, o) in xs.chunks_exact(4).zip(out.chunks_exact_mut(4)) {
            _mm256_storeu_pd(o.as_mut_ptr(), log_avx(_mm256_loadu_pd(x.as_ptr())));
        }
        out
    }

    fn lanes_equal_the_laws_ln(xs: &mut Vec<f64>) -> usize {
        while !xs.len().is_multiple_of(4) {
            xs.push(2.0);
        }
        // SAFETY: the caller checked AVX2
        let got = unsafe { logs(xs) };
        for (x, g) in xs.iter().zip(&got) {
            assert_eq!(
                g.to_bits(),
                ln(*x).to_bits(),
                "ln {x:e} ({:#x}): {g:e} against the law's {:e}",
                x.to_bits(),
                ln(*x)
            );
        }
        xs.len()
    }

    #[test]
    fn four_lanes_give_libms_bits_across_the_normal_range() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: skipped");
            return;
        }
        // a deterministic spread over every binade of the normal numbers (uniform mantissa
        // bits, every exponent), then the Komvopoulos–Ye range 1.78 < Q ≤ 10⁴ densely
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut xs: Vec<f64> = (0..400_000)
            .map(|_| {
                let b = next();
                let exponent = 1 + (b >> 52) % 2046;
                f64::from_bits((exponent << 52) | (b & ((1 << 52) - 1)))
            })
            .collect();
        xs.extend((0..400_000).map(|_| {
            1.78 * (10_000.0f64 / 1.78).powf((next() >> 11) as f64 / (1u64 << 53) as f64)
        }));
        // the reduction's edges: each side of √2·2^k and of the powers of two, 1 itself, the
        // regime limits, the extremes of the normal range
        for k in -1022..1024 {
            for base in [
                std::f64::consts::SQRT_2,
                1.0,
                std::f64::consts::FRAC_1_SQRT_2,
            ] {
                let x = base * 2f64.powi(k);
                if x.is_normal() {
                    for u in -3i64..=3 {
                        let y = f64::from_bits((x.to_bits() as i64 + u) as u64);
                        if y.is_normal() && y > 0.0 {
                            xs.push(y);
                        }
                    }
                }
            }
        }
        for q in [1.78, 21.0, 400.0, f64::MIN_POSITIVE, f64::MAX, 1.0] {
            for u in -2i64..=2 {
                let y = f64::from_bits((q.to_bits() as i64 + u) as u64);
                if y.is_normal() && y > 0.0 {
                    xs.push(y);
                }
            }
        }
        assert!(lanes_equal_the_laws_ln(&mut xs) > 820_000);
    }

    #[test]
    fn the_law_logarithm_is_within_one_ulp_of_the_platforms_and_exact_at_powers_of_e() {
        // an independent answer: the C library's ln (correctly rounded in practice) and the
        // closed forms ln 1 = 0, ln e^k = k, ln 2^k = k ln 2
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut worst = 0;
        for i in 0..200_000 {
            let x = 1.78 * 1.0001f64.powi(i / 2) + i as f64 * 1e-7;
            worst = worst.max(ulps(ln(x), x.ln()));
        }
        assert!(
            worst <= 1,
            "the law's ln is {worst} ulp from the platform's"
        );
        assert_eq!(ln(1.0), 0.0);
        for k in 1..=6 {
            let x = (k as f64).exp();
            assert!((ln(x) - k as f64).abs() <= 2.0 * f64::EPSILON * k as f64);
        }
        for k in [-1000, -3, 1, 7, 1000] {
            let exact = k as f64 * std::f64::consts::LN_2;
            assert!((ln(2f64.powi(k)) - exact).abs() <= f64::EPSILON * exact.abs());
        }
    }
}
