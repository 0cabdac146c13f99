//! Checks of the blended Komvopoulos–Ye law (`contact.jump_width`) against the paper's
//! equations written out here, the law as it was before the width existed, and finite
//! differences.

use super::*;
use crate::model::force_and_stiffness;
use std::f64::consts::{PI, SQRT_2};

/// A law with every jump below δ = R (S_y low) and the paper's contact.
fn laws() -> [KomvopoulosYe; 2] {
    [
        KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9),
        KomvopoulosYe::new(1.7325e-3, 3.126e9, 130e6, 2.9),
    ]
}

/// The branches of `KomvopoulosYe::area_force_at` as they were before `jump_width` (the code
/// of commit 7bc34b1, operation for operation): the bits the width 0 must keep.
fn paper_force(law: &KomvopoulosYe, delta: f64) -> (f64, Regime) {
    let r = law.radius;
    let truncated_area = PI * (delta * (2.0 * r - delta));
    let q = (law.modulus / law.yield_stress) * (delta / (2.0 * r - delta)).sqrt();
    let sy = law.yield_stress;
    let div = |l: f64| 0.05 * l * l - 0.57 * l + 2.41;
    if q <= 1.78 {
        let area = truncated_area / 2.0;
        (area * (4.0 * SQRT_2 / (3.0 * PI)) * q * sy, Regime::Elastic)
    } else if q <= 21.0 {
        let l = libm::log(q);
        let area = truncated_area / div(l);
        (area * (0.7 * l + 0.66) * sy, Regime::ElastoplasticSmall)
    } else if q <= 400.0 {
        let area = truncated_area / div(libm::log(q));
        (area * 2.9 * sy, Regime::ElastoplasticMedium)
    } else {
        let area = truncated_area / 0.71;
        (
            area * law.large_mean_pressure_ratio * sy,
            Regime::ElastoplasticLarge,
        )
    }
}

/// Branch `b`'s force written from the paper (Eqs. 4–10), continued at any Q.
fn branch_force(law: &KomvopoulosYe, b: usize, delta: f64) -> f64 {
    let r = law.radius;
    let a = PI * (2.0 * r * delta - delta * delta);
    let q = law.modulus / law.yield_stress * (delta / (2.0 * r - delta)).sqrt();
    let l = q.ln();
    let d = 0.05 * l * l - 0.57 * l + 2.41;
    law.yield_stress
        * match b {
            0 => a / 2.0 * 4.0 * SQRT_2 / (3.0 * PI) * q,
            1 => a / d * (0.7 * l + 0.66),
            2 => a / d * 2.9,
            _ => a / 0.71 * law.large_mean_pressure_ratio,
        }
}

/// Interferences whose Q runs densely over [0.5, 1000] (and, for the paper's law, up to R).
fn dense_grid(law: &KomvopoulosYe) -> Vec<f64> {
    let mut ds: Vec<f64> = (0..6000)
        .map(|k| law.interference_at_q(0.5 * 2000f64.powf(k as f64 / 5999.0)))
        .filter(|d| *d <= law.radius)
        .collect();
    for qj in JUMPS {
        let d = law.interference_at_q(qj);
        let mut x = d;
        for _ in 0..50 {
            ds.extend([x, f64::from_bits(d.to_bits() + (d.to_bits() - x.to_bits()))]);
            x = f64::from_bits(x.to_bits() - 1);
        }
    }
    // (the stiffness's difference steps 10⁻⁶ δ past δ must stay within the ball radius)
    ds.retain(|d| *d > 0.0 && *d <= law.radius * (1.0 - 1e-5));
    ds
}

#[test]
fn width_zero_is_the_paper_law_bit_for_bit_in_force_and_stiffness() {
    for law in laws() {
        let zero = law.clone().with_jump_width(0.0);
        assert_eq!(zero, law);
        let ball = BallContact::Symmetric(Law::KomvopoulosYe(zero.clone()));
        for d in dense_grid(&law) {
            let e = zero.evaluate(d).unwrap();
            let (f, regime) = paper_force(&law, d);
            assert_eq!(e.force.to_bits(), f.to_bits(), "δ = {d:e}, Q = {}", e.q);
            assert_eq!(e.regime, regime, "δ = {d:e}");
            // the stiffness of the variational equations: the elastic closed form, else the
            // one-sided difference of the paper's force inside the regime (as before the width)
            let (fb, _, k) = force_and_stiffness(&ball, 2.0 * d).unwrap();
            assert_eq!(fb.to_bits(), f.to_bits());
            let expected = if regime == Regime::Elastic {
                0.5 * (2.0 * SQRT_2 / 3.0 * law.yield_stress * e.q * (3.0 * law.radius - 2.0 * d))
            } else {
                let h = crate::model::STIFFNESS_STEP * (2.0 * d);
                let (fu, ru) = paper_force(&law, 0.5 * (2.0 * d + h));
                if ru == regime {
                    (fu - f) / h
                } else {
                    (f - paper_force(&law, 0.5 * (2.0 * d - h)).0) / h
                }
            };
            assert_eq!(k.to_bits(), expected.to_bits(), "δ = {d:e}, Q = {}", e.q);
        }
    }
}

#[test]
fn outside_the_blend_regions_the_force_is_each_sides_formula() {
    for law in laws() {
        for w in [0.02, 0.5, 2.7] {
            let blended = law.clone().with_jump_width(w);
            let mut inside = 0;
            for d in dense_grid(&law) {
                let e = blended.evaluate(d).unwrap();
                let (f, regime) = paper_force(&law, d);
                assert_eq!(e.regime, regime, "the regime label stays the paper's");
                let near = JUMPS.iter().position(|qj| (e.q - qj).abs() < 0.5 * w);
                match near {
                    None => assert_eq!(e.force.to_bits(), f.to_bits(), "w {w}, Q = {}", e.q),
                    Some(j) => {
                        inside += 1;
                        // between the two branches continued, F_lo + s (F_hi − F_lo)
                        let (lo, hi) = (branch_force(&law, j, d), branch_force(&law, j + 1, d));
                        let u = (e.q - JUMPS[j]) / w + 0.5;
                        let expected = lo + u * u * (3.0 - 2.0 * u) * (hi - lo);
                        assert!(
                            (e.force / expected - 1.0).abs() < 1e-12,
                            "w {w}, Q = {}: {} vs {expected}",
                            e.q,
                            e.force
                        );
                    }
                }
            }
            assert!(inside > 20, "w {w}: {inside} points inside the regions");
        }
    }
}

#[test]
fn at_the_jump_the_blend_is_halfway_and_the_force_is_continuous() {
    let law = laws()[0].clone();
    let w = 0.01;
    let blended = law.clone().with_jump_width(w);
    for (j, qj) in JUMPS.into_iter().enumerate() {
        let d = law.interference_at_q(qj);
        let mid = 0.5 * (branch_force(&law, j, d) + branch_force(&law, j + 1, d));
        let f = blended.evaluate(d).unwrap().force;
        assert!((f / mid - 1.0).abs() < 1e-9, "Q = {qj}: {f} vs {mid}");
        // across the jump the paper's law jumps, the blended law does not
        let (lo, hi) = (d * (1.0 - 1e-12), d * (1.0 + 1e-12));
        let paper = (law.evaluate(hi).unwrap().force / law.evaluate(lo).unwrap().force - 1.0).abs();
        let smooth =
            (blended.evaluate(hi).unwrap().force / blended.evaluate(lo).unwrap().force - 1.0).abs();
        // (over 2·10⁻¹² of δ the blend's steep slope moves F by at most ~10⁻⁸)
        assert!(
            paper > 1e-2 && smooth < 1e-6 * paper,
            "Q = {qj}: {paper:e} vs {smooth:e}"
        );
    }
}

/// dF/dδ of the blended ball contact by a Richardson-extrapolated central difference.
fn difference_slope(ball: &BallContact, d: f64) -> f64 {
    let f = |x: f64| ball.evaluate(x).unwrap().force;
    let cd = |h: f64| (f(d + h) - f(d - h)) / (2.0 * h);
    let h = 1e-7 * d;
    (4.0 * cd(h / 2.0) - cd(h)) / 3.0
}

#[test]
fn the_blended_law_is_c1_its_slope_is_the_closed_form_and_continuous_at_the_edges() {
    for law in laws() {
        let w = 0.02;
        let blended = law.clone().with_jump_width(w);
        for ball in [
            BallContact::Symmetric(Law::KomvopoulosYe(blended.clone())),
            BallContact::Whole(Law::KomvopoulosYe(blended.clone())),
        ] {
            let scale = if matches!(ball, BallContact::Symmetric(_)) {
                2.0
            } else {
                1.0
            };
            for qj in JUMPS {
                if law.interference_at_q(qj + w) > law.radius {
                    continue;
                }
                // Q across the region and a little beyond, the edges excluded (a kink in F″)
                let mut worst = 0.0f64;
                for k in 0..=60 {
                    let q = qj - w + 2.0 * w * k as f64 / 60.0;
                    if ((q - qj).abs() - 0.5 * w).abs() < 0.02 * w {
                        continue;
                    }
                    let d = scale * law.interference_at_q(q);
                    let (_, _, k) = force_and_stiffness(&ball, d).unwrap();
                    let fd = difference_slope(&ball, d);
                    worst = worst.max((k / fd - 1.0).abs());
                }
                assert!(
                    worst < 1e-6,
                    "Q_j = {qj}: slope vs difference, worst {worst:e}"
                );
                // the slope on both sides of each edge: the gap closes with the offset (F″
                // jumps there, F′ does not), where the paper's slope jumps by O(1)
                for edge in [qj - 0.5 * w, qj + 0.5 * w] {
                    let d = scale * law.interference_at_q(edge);
                    let k = |x: f64| force_and_stiffness(&ball, x).unwrap().2;
                    let gap = |e: f64| (k(d * (1.0 - e)) / k(d * (1.0 + e)) - 1.0).abs();
                    let (g13, g14) = (gap(1e-13), gap(1e-14));
                    // a gap that shrinks ∝ the offset (F′ continuous, F″ not); a jump in F′ would not
                    assert!(
                        g14 < 1e-5 && (g14 < 0.2 * g13 || g14 < 1e-12),
                        "Q = {edge}: {g13:e}, {g14:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_blend_term_is_what_makes_the_slope_large_inside_a_narrow_region() {
    // F′ at Q_j is the branches' mean slope plus s′(½) (F_hi − F_lo) (dQ/dδ)/w, s′(½) = 3/2:
    // the drop at 1.78 gives a negative stiffness ∝ 1/w
    let law = laws()[1].clone();
    let d = law.interference_at_q(JUMPS[0]);
    let r = law.radius;
    let dq = JUMPS[0] * r / (d * (2.0 * r - d));
    let jump = branch_force(&law, 1, d) - branch_force(&law, 0, d);
    for w in [0.02, 0.005] {
        let (_, _, k) = law
            .clone()
            .with_jump_width(w)
            .blended_force_stiffness(d)
            .unwrap();
        let (_, _, k0) = law
            .clone()
            .with_jump_width(1.0)
            .blended_force_stiffness(d)
            .unwrap();
        // the branches' part does not depend on w: k − k0 = 1.5 ΔF dQ/dδ (1/w − 1/1)
        let expected = 1.5 * jump * dq * (1.0 / w - 1.0);
        assert!(jump < 0.0 && k < 0.0, "a drop: {jump}, stiffness {k}");
        assert!(
            ((k - k0) / expected - 1.0).abs() < 1e-9,
            "w {w}: {} vs {expected}",
            k - k0
        );
    }
}

#[test]
fn the_width_limit_is_where_eq7_continued_turns_negative_below_the_elastic_limit() {
    // written in the case layer (below this one): the law's own constants give the same
    assert_eq!(MAX_JUMP_WIDTH, 2.0 * (Q_ELASTIC_LIMIT - EQ7_ZERO));
    assert!((0.7 * EQ7_ZERO.ln() + 0.66).abs() < 1e-15);
}
