//! The rotor's switching functions, for event-located adaptive integration
//! ([`crate::solver::Dopri5`]).
//!
//! Switching function `j` is ball `j`'s total interference
//! `δ_j(t, y) = x cos θ_j(t) + y sin θ_j(t) − clearance` (computed exactly as the right-hand
//! side computes it), and its levels are the interferences at which the ball's force law
//! changes piece: δ = 0 (contact gain and loss, where F ∝ δ^{3/2} is not smooth) and every
//! regime boundary of the ball contact — for the Komvopoulos–Ye law Q = 1.78, 21 and 400, that
//! is `2 · KomvopoulosYe::interference_at_q(Q)` for the symmetric sphere-on-flat contact, and
//! for a pair of different race contacts the boundaries of each race, plus, where a race's law
//! jumps up (Q = 21, 400), the δ at which that race reaches its jump: from there the pair sits
//! on the jump and the force follows the other race, with a kink at both ends (see
//! [`crate::contact::BallContact`]). The boundaries are found once, by bisection on the
//! contact's own regime or race interference (exact to the last bit), so every law and every
//! contact arrangement gets its own.
//!
//! With `contact.unloading` the force also depends on each ball's history (it unloads along a
//! curve that ends at a residual interference, not at δ = 0), so the model then reports no
//! switching functions and the step controller handles the kinks as before.

use super::RotorBearing;
use crate::contact::{BallContact, ContactLaw, Regime};

impl RotorBearing {
    /// The interference levels (m) at which a ball's force changes piece, ascending: 0 (contact)
    /// and each regime boundary δ* below [`BallContact::max_interference`] (a ball with δ > δ*
    /// is in the upper regime).
    pub fn switch_levels(&self) -> &[f64] {
        self.switch_levels
            .get_or_init(|| regime_levels(&self.contact))
    }

    pub(super) fn switching_count(&self) -> usize {
        // the levels below are those of the plain contact law at δ_j
        if self.modifies_interference() {
            0
        } else {
            self.ball_offsets.len()
        }
    }

    /// (cos θ_j, sin θ_j) of ball `j` at time `t`, as the right-hand side computes it.
    #[inline]
    fn ball_direction(offset: (f64, f64), (cc, sc): (f64, f64)) -> (f64, f64) {
        let (co, so) = offset;
        (cc * co - sc * so, sc * co + cc * so)
    }

    pub(super) fn switching_bands(&mut self, t: f64, y: &[f64; 4], bands: &mut [u8]) {
        let [_, _, cc, sc] = self.clock.at(t);
        let levels = self
            .switch_levels
            .get_or_init(|| regime_levels(&self.contact));
        for (band, &offset) in bands.iter_mut().zip(&self.ball_offsets) {
            let (ct, st) = Self::ball_direction(offset, (cc, sc));
            let delta = y[0] * ct + y[2] * st - self.clearance;
            *band = levels.iter().filter(|&&l| delta > l).count() as u8;
        }
    }

    pub(super) fn switching_distance(
        &mut self,
        ball: usize,
        level: u8,
        t: f64,
        y: &[f64; 4],
    ) -> f64 {
        let [_, _, cc, sc] = self.clock.at(t);
        let levels = self
            .switch_levels
            .get_or_init(|| regime_levels(&self.contact));
        let (ct, st) = Self::ball_direction(self.ball_offsets[ball], (cc, sc));
        y[0] * ct + y[2] * st - self.clearance - levels[level as usize]
    }

    /// Earliest crossing of a level within (0, h] by the Taylor model
    /// `δ_j(t + s) ≈ δ + δ̇ s + δ̈ s²/2`, with (θ̇ = ω_c)
    /// `δ̇ = ẋ cos θ + ẏ sin θ + ω_c(−x sin θ + y cos θ)` and
    /// `δ̈ = ẍ cos θ + ÿ sin θ + 2ω_c(−ẋ sin θ + ẏ cos θ) − ω_c²(x cos θ + y sin θ)`.
    pub(super) fn switching_prediction(
        &mut self,
        t: f64,
        y: &[f64; 4],
        dydt: &[f64; 4],
        h: f64,
    ) -> Option<f64> {
        let [_, _, cc, sc] = self.clock.at(t);
        let levels = self
            .switch_levels
            .get_or_init(|| regime_levels(&self.contact));
        // with a speed ramp the cage also accelerates: θ̈ = α_c adds α_c(−x sin θ + y cos θ)
        let w = self.cage_speed_at(t);
        let alpha_c = self
            .ramp
            .map_or(0.0, |r| r.cage_ratio * r.ramp.acceleration_at(t));
        let mut first: Option<f64> = None;
        for &offset in &self.ball_offsets {
            let (ct, st) = Self::ball_direction(offset, (cc, sc));
            let along = y[0] * ct + y[2] * st;
            let delta = along - self.clearance;
            let across = -y[0] * st + y[2] * ct;
            let rate = y[1] * ct + y[3] * st + w * across;
            let mut accel =
                dydt[1] * ct + dydt[3] * st + 2.0 * w * (-y[1] * st + y[3] * ct) - w * w * along;
            if alpha_c != 0.0 {
                accel += alpha_c * across;
            }
            let band = levels.iter().filter(|&&l| delta > l).count();
            let mut consider = |s: Option<f64>| {
                if let Some(s) = s {
                    first = Some(first.map_or(s, |f| f.min(s)));
                }
            };
            if let Some(&up) = levels.get(band) {
                consider(first_rise(delta - up, rate, 0.5 * accel, h));
            }
            if band > 0 {
                let down = levels[band - 1];
                consider(first_rise(down - delta, -rate, -0.5 * accel, h));
            }
        }
        first
    }
}

/// The smallest `s ∈ [0, h]` at which `c + b s + a s²` (with `c ≤ 0`) turns positive.
fn first_rise(c: f64, b: f64, a: f64, h: f64) -> Option<f64> {
    if c > 0.0 || !c.is_finite() || !b.is_finite() || !a.is_finite() {
        return None;
    }
    if c == 0.0 && (b > 0.0 || (b == 0.0 && a > 0.0)) {
        return Some(0.0);
    }
    let rising = |s: f64| s > 0.0 && s <= h && b + 2.0 * a * s >= 0.0;
    if a == 0.0 {
        return (b > 0.0).then(|| -c / b).filter(|&s| s <= h);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    // the cancellation-free pair of roots
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let roots = [q / a, if q != 0.0 { c / q } else { q / a }];
    roots
        .into_iter()
        .filter(|&s| rising(s))
        .min_by(|x, y| x.total_cmp(y))
}

/// The contact's switch levels: 0 and, for each race contact, the largest total interference
/// below each of its elastoplastic regimes (bisection over the bit patterns of positive f64,
/// which order like the values; the race regimes rise with δ).
fn regime_levels(contact: &BallContact) -> Vec<f64> {
    let top = contact.max_interference();
    let mut levels = vec![0.0];
    let races: &[fn(&crate::contact::BallEval) -> Regime] = match contact {
        BallContact::Series { .. } => &[|e| e.inner.regime, |e| e.outer.regime],
        _ => &[|e| e.inner.regime],
    };
    for race in races {
        for regime in [
            Regime::ElastoplasticSmall,
            Regime::ElastoplasticMedium,
            Regime::ElastoplasticLarge,
        ] {
            // out-of-range evaluations count as beyond every boundary
            let above = |d: f64| contact.evaluate(d).map_or(true, |e| race(&e) >= regime);
            if let Some(level) = last_below(top, above) {
                levels.push(level);
            }
        }
    }
    if let BallContact::Series { inner, outer } = contact {
        // Where a race law jumps up (Komvopoulos–Ye at Q = 21, 400), the pair sits on the jump
        // over an interval of δ (see `contact::series`): the force there follows the other race
        // and kinks where that interval begins, when the race's own interference reaches its
        // boundary s*. (For a downward jump the interval is empty and this is the level above.)
        // each race's own interference at total δ
        type Share = fn(f64, &crate::contact::BallEval) -> f64;
        let shares: [(&crate::contact::Law, Share); 2] = [
            (inner, |_, e| e.inner_interference),
            (outer, |d, e| d - e.inner_interference),
        ];
        for (law, share) in shares {
            for regime in [
                Regime::ElastoplasticSmall,
                Regime::ElastoplasticMedium,
                Regime::ElastoplasticLarge,
            ] {
                let Some(s_star) = last_below(law.max_interference(), |s| {
                    law.evaluate(s).map_or(true, |e| e.regime >= regime)
                }) else {
                    continue;
                };
                // on the jump the series solve leaves the race just below s* (its bracket
                // closes to 10⁻¹⁵ δ), so "reached" is "within 10⁻¹³ of s*"
                let reach = s_star * (1.0 - 1e-13);
                let reached = |d: f64| contact.evaluate(d).map_or(true, |e| share(d, &e) > reach);
                // Not where it meets a regime level (a downward jump, or both races on their
                // jumps at once, where the force jumps there): two levels a few hundred ulps
                // apart leave the restart at a switch no room between them (DOPRI5 stopped with
                // a step-size underflow on such a pair, fuzz case #1968 of the long run).
                if let Some(level) = last_below(top, reached) {
                    if !levels.iter().any(|&l| (level - l).abs() <= 1e-9 * l) {
                        levels.push(level);
                    }
                }
            }
        }
    }
    levels.sort_by(|a, b| a.total_cmp(b));
    levels.dedup();
    levels
}

/// The largest positive x ≤ `top` with `above(x)` false, for a predicate that turns true once
/// (bisection over the bit patterns of positive f64); None if it is true already at the
/// smallest positive value or still false at `top`.
fn last_below(top: f64, above: impl Fn(f64) -> bool) -> Option<f64> {
    if !above(top) || above(f64::MIN_POSITIVE) {
        return None;
    }
    let (mut lo, mut hi) = (f64::MIN_POSITIVE.to_bits(), top.to_bits());
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if above(f64::from_bits(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(f64::from_bits(lo))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::contact::{KomvopoulosYe, Law};
    const Q_ELASTIC: f64 = 1.78;

    #[test]
    fn komvopoulos_ye_levels_are_the_closed_form_boundaries() {
        // S_y = 1 MPa puts all three boundaries below δ = R (the law's own tests do the same).
        let law = KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9);
        // the paper's regime limits, Q = 1.78, 21, 400 (Eqs. 4, 7–9)
        let expected: Vec<f64> = [1.78, 21.0, 400.0]
            .iter()
            .map(|&q| law.interference_at_q(q))
            .collect();
        for (contact, scale) in [
            (BallContact::Symmetric(Law::KomvopoulosYe(law.clone())), 2.0),
            (BallContact::Whole(Law::KomvopoulosYe(law.clone())), 1.0),
        ] {
            let levels = regime_levels(&contact);
            assert_eq!(levels.len(), 4, "{levels:?}");
            assert_eq!(levels[0], 0.0);
            for (l, e) in levels[1..].iter().zip(&expected) {
                let rel = (l - scale * e).abs() / (scale * e);
                assert!(rel < 1e-12, "level {l} vs closed form {}", scale * e);
            }
            // the levels are the last δ of the lower regime: one ulp up is the upper one
            for &l in &levels[1..] {
                let below = contact.evaluate(l).unwrap().regime();
                let above = contact
                    .evaluate(f64::from_bits(l.to_bits() + 1))
                    .unwrap()
                    .regime();
                assert!(above > below, "{l}: {below:?} → {above:?}");
            }
        }
        // a Hertz contact has one piece besides no contact
        let hertz = BallContact::Symmetric(Law::Hertz(crate::contact::Hertz::sphere_on_flat(
            1e-3, 3e9, 1e6,
        )));
        assert_eq!(regime_levels(&hertz), vec![0.0]);
        let _ = law.evaluate(1e-6).unwrap();
    }

    #[test]
    fn series_levels_hold_each_race_boundary() {
        let inner = KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9);
        let outer = KomvopoulosYe::new(2e-3, 3e9, 1e6, 2.9);
        let contact = BallContact::komvopoulos_ye_series(&inner, &outer);
        let levels = regime_levels(&contact);
        // every level is a change of one race's regime, or (the upward jumps of Eq. 9 at
        // Q = 21 and of Eq. 10 at Q = 400) the δ at which a race's own interference reaches its
        // boundary, closed form (Eq. 1 inverted), and the force begins to follow the other race
        let boundaries = |law: &KomvopoulosYe| {
            [Q_ELASTIC, 21.0, 400.0]
                .map(|q| law.interference_at_q(q))
                .into_iter()
                .filter(|&s| s < law.radius)
                .collect::<Vec<_>>()
        };
        let (bi, bo) = (boundaries(&inner), boundaries(&outer));
        let (mut changes, mut reaches) = (0, 0);
        for &l in &levels[1..] {
            let (a, b) = (
                contact.evaluate(l).unwrap(),
                contact.evaluate(f64::from_bits(l.to_bits() + 1)).unwrap(),
            );
            if b.inner.regime > a.inner.regime || b.outer.regime > a.outer.regime {
                changes += 1;
            } else {
                let near = |s: f64, list: &[f64]| list.iter().any(|&x| (s / x - 1.0).abs() < 1e-9);
                assert!(
                    near(b.inner_interference, &bi) || near(l - b.inner_interference, &bo),
                    "{l}: neither a regime change nor a race reaching its boundary"
                );
                reaches += 1;
            }
        }
        assert_eq!(changes, 6, "{levels:?}");
        // the upward jumps of both races below the contact's largest interference
        assert!(reaches >= 2, "{levels:?}");
    }

    #[test]
    fn first_rise_finds_the_first_upward_root() {
        // (s − 1)(s − 3) − … : c + b s + a s² = −(s − 1)(3 − s)·… written out
        // p(s) = −3 + 4s − s²: rises through 0 at s = 1, falls at s = 3.
        assert_eq!(first_rise(-3.0, 4.0, -1.0, 10.0), Some(1.0));
        assert_eq!(first_rise(-3.0, 4.0, -1.0, 0.5), None);
        // p(s) = −1 + s²: s = 1
        assert_eq!(first_rise(-1.0, 0.0, 1.0, 2.0), Some(1.0));
        // never reaches 0
        assert_eq!(first_rise(-1.0, 0.0, -1.0, 2.0), None);
        // linear
        assert_eq!(first_rise(-2.0, 4.0, 0.0, 1.0), Some(0.5));
        // at the level and rising
        assert_eq!(first_rise(0.0, 1.0, 0.0, 1.0), Some(0.0));
        // at the level, leaving it downwards, back at s = 2: p = −2s + s²
        assert_eq!(first_rise(0.0, -2.0, 1.0, 3.0), Some(2.0));
    }

    #[test]
    fn bands_follow_the_contact_regimes() {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("contact.yield_stress", "1e6").unwrap();
        let mut model = RotorBearing::from_case(&case).unwrap();
        let levels = model.switch_levels().to_vec();
        assert!(levels.len() >= 2, "{levels:?}");
        let n = model.ball_offsets.len();
        // rotor pushed along +x (ball 1 at θ = 0 at t = 0), to just above each level
        let mut bands = vec![0u8; n];
        for (k, &l) in levels.iter().enumerate() {
            let x = model.clearance + l + 1e-12;
            model.switching_bands(0.0, &[x, 0.0, 0.0, 0.0], &mut bands);
            assert_eq!(bands[0] as usize, k + 1);
            let mut f = [0.0; 4];
            crate::solver::OdeSystem::rhs(&mut model, 0.0, &[x, 0.0, 0.0, 0.0], &mut f).unwrap();
            let regime = model.balls()[0].regime;
            assert_eq!(regime, Regime::ALL[k + 1], "level {k}");
            assert!(model.switching_distance(0, k as u8, 0.0, &[x, 0.0, 0.0, 0.0]) > 0.0);
        }
    }
}
