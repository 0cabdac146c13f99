//! Inner and outer contacts of one ball in series (Eq. 11).

use super::{when_loaded, ContactEval, ContactFault, ContactLaw, Law};
use crate::solver::Illinois;

/// The two contacts of one ball, loaded in series: `δ = δ_i + δ_o` (Eq. 11) with equal force.
///
/// - `Symmetric`: identical inner and outer contacts (the paper's sphere-on-flat of the ball
///   radius on both races), so `δ_i = δ_o = δ/2` exactly.
/// - `Whole`: the whole δ on one contact (the paper's procedure read literally, see
///   [`crate::case::DeflectionSharing::Whole`]); both races report that one contact.
/// - `Series`: different contacts (groove geometry). Two Hertz contacts split δ in the fixed
///   ratio `δ_i/δ_o = (K_o/K_i)^{2/3}`; any other pair is solved by a bracketed Illinois
///   iteration on `F_i(δ_i) = F_o(δ − δ_i)`, which converges even where the
///   Komvopoulos–Ye force jumps. Where one race's force jumps up (Q = 21, 400) the iteration
///   closes on the jump over a whole interval of δ: that race stays at its jump (in its lower
///   regime) and the pair carries the other race's force, so F(δ) stays continuous there, with
///   a kink at each end of the interval. Where it drops (Q = 1.78) the series force drops too.
#[derive(Debug, Clone, PartialEq)]
pub enum BallContact {
    /// Identical contacts on both races.
    Symmetric(Law),
    /// One contact takes the whole interference.
    Whole(Law),
    /// Different contacts on the inner and outer races.
    Series {
        /// Inner-race contact.
        inner: Law,
        /// Outer-race contact.
        outer: Law,
    },
}

/// Evaluation of both contacts of one ball.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallEval {
    /// The common normal force (N).
    pub force: f64,
    /// Inner-race contact.
    pub inner: ContactEval,
    /// Outer-race contact.
    pub outer: ContactEval,
    /// Inner-race share of the interference δ_i (m); the whole δ for [`BallContact::Whole`].
    pub inner_interference: f64,
}

impl BallEval {
    /// The more plastic of the two regimes.
    #[inline]
    pub fn regime(&self) -> super::Regime {
        self.inner.regime.max(self.outer.regime)
    }

    /// The larger of the two Q values.
    #[inline]
    pub fn q(&self) -> f64 {
        self.inner.q.max(self.outer.q)
    }
}

impl BallContact {
    /// Largest total interference δ (m) both contacts together accept.
    pub fn max_interference(&self) -> f64 {
        match self {
            BallContact::Symmetric(l) => 2.0 * l.max_interference(),
            BallContact::Whole(l) => l.max_interference(),
            BallContact::Series { inner, outer } => {
                inner.max_interference() + outer.max_interference()
            }
        }
    }

    /// (force, dF/dδ) at total interference `delta` when a Komvopoulos–Ye or Hertz contact of
    /// one law has it on its elastic branch (the laws' `elastic_force_stiffness`: the force the
    /// bits of [`Self::evaluate_summary`], regime `Elastic`; the symmetric contact's law sees
    /// δ/2, so its dF/dδ is half the law's); None otherwise.
    #[inline]
    pub(crate) fn elastic_force_stiffness(&self, delta: f64) -> Option<(f64, f64)> {
        let half = |(f, k): (f64, f64)| (f, 0.5 * k);
        match self {
            BallContact::Symmetric(super::Law::KomvopoulosYe(k)) => {
                k.elastic_force_stiffness(0.5 * delta).map(half)
            }
            BallContact::Whole(super::Law::KomvopoulosYe(k)) => k.elastic_force_stiffness(delta),
            BallContact::Symmetric(super::Law::Hertz(h)) => {
                h.elastic_force_stiffness(0.5 * delta).map(half)
            }
            BallContact::Whole(super::Law::Hertz(h)) => h.elastic_force_stiffness(delta),
            _ => None,
        }
    }

    /// (force, regime, dF/dδ) at total interference `delta` of a sphere-on-flat
    /// Komvopoulos–Ye contact whose jumps are blended (`contact.jump_width` > 0): the law's
    /// closed form (`KomvopoulosYe::blended_force_stiffness`; the symmetric contact's law sees
    /// δ/2, so its dF/dδ is half the law's); None otherwise.
    #[inline]
    pub(crate) fn blended_force_stiffness(&self, delta: f64) -> Option<(f64, super::Regime, f64)> {
        match self {
            BallContact::Symmetric(Law::KomvopoulosYe(k)) => k
                .blended_force_stiffness(0.5 * delta)
                .map(|(f, r, s)| (f, r, 0.5 * s)),
            BallContact::Whole(Law::KomvopoulosYe(k)) => k.blended_force_stiffness(delta),
            _ => None,
        }
    }

    /// The `contact.jump_width` of this contact's Komvopoulos–Ye law(s) (Q; 0 for the paper's
    /// law and for every other law). A contact with a width > 0 has no force jumps (no
    /// saltations) and its steps must resolve the blend.
    pub fn jump_width(&self) -> f64 {
        let of = |l: &Law| match l {
            Law::KomvopoulosYe(k) => k.jump_width,
            _ => 0.0,
        };
        match self {
            BallContact::Symmetric(l) | BallContact::Whole(l) => of(l),
            BallContact::Series { inner, outer } => of(inner).max(of(outer)),
        }
    }

    /// (force, more plastic regime, larger Q) at total interference `delta` (m): what the
    /// rotor's right-hand side keeps, without building both races' evaluations for the
    /// symmetric contact (where both are the same value). Same numbers as [`Self::evaluate`].
    #[inline]
    pub(crate) fn evaluate_summary(
        &self,
        delta: f64,
    ) -> Result<(f64, super::Regime, f64), ContactFault> {
        match self {
            BallContact::Symmetric(law) => {
                let e = law.evaluate(0.5 * delta)?;
                Ok((e.force, e.regime, e.q))
            }
            BallContact::Whole(law) => {
                let e = law.evaluate(delta)?;
                Ok((e.force, e.regime, e.q))
            }
            BallContact::Series { .. } => {
                let e = self.evaluate(delta)?;
                Ok((e.force, e.regime(), e.q()))
            }
        }
    }

    /// Force and regimes at total interference `delta` (m).
    #[inline]
    pub fn evaluate(&self, delta: f64) -> Result<BallEval, ContactFault> {
        match self {
            BallContact::Symmetric(law) => {
                let e = law.evaluate(0.5 * delta)?;
                Ok(BallEval {
                    force: e.force,
                    inner: e,
                    outer: e,
                    inner_interference: 0.5 * delta,
                })
            }
            BallContact::Whole(law) => {
                let e = law.evaluate(delta)?;
                Ok(BallEval {
                    force: e.force,
                    inner: e,
                    outer: e,
                    inner_interference: delta,
                })
            }
            BallContact::Series { inner, outer } => evaluate_series(inner, outer, delta),
        }
    }
}

fn evaluate_series(inner: &Law, outer: &Law, delta: f64) -> Result<BallEval, ContactFault> {
    let (ri, ro) = (inner.max_interference(), outer.max_interference());
    when_loaded(delta, ri + ro, |delta| {
        solve_series(inner, outer, delta, ri, ro)
    })
}

/// The inner share of a loaded ball's interference `delta` (m), `0 < delta ≤ ri + ro`, at which
/// both contacts carry the same force (`ri`, `ro`: their largest interferences, m).
fn solve_series(
    inner: &Law,
    outer: &Law,
    delta: f64,
    ri: f64,
    ro: f64,
) -> Result<BallEval, ContactFault> {
    if let (Law::Hertz(hi), Law::Hertz(ho)) = (inner, outer) {
        // F = K_i δ_i^{3/2} = K_o δ_o^{3/2} ⇒ δ_i/δ = K_i^{-2/3} / (K_i^{-2/3} + K_o^{-2/3}).
        let ci = hi.stiffness.powf(-2.0 / 3.0);
        let co = ho.stiffness.powf(-2.0 / 3.0);
        let di = delta * ci / (ci + co);
        return finish(inner.evaluate(di)?, outer.evaluate(delta - di)?, di);
    }
    // g(s) = F_i(s) − F_o(δ − s) rises from ≤ 0 to ≥ 0 over the admissible s.
    let lo = (delta - ro).max(0.0);
    let hi = delta.min(ri);
    let g = |s: f64| -> Result<(f64, ContactEval, ContactEval), ContactFault> {
        let ei = inner.evaluate(s)?;
        let eo = outer.evaluate(delta - s)?;
        Ok((ei.force - eo.force, ei, eo))
    };
    let (g_lo, ei, eo) = g(lo)?;
    if g_lo >= 0.0 {
        return finish(ei, eo, lo);
    }
    let (g_hi, ei, eo) = g(hi)?;
    if g_hi <= 0.0 {
        return finish(ei, eo, hi);
    }
    let mut bracket = Illinois::new(lo, g_lo, hi, g_hi);
    let mut best = (lo, ei, eo);
    let mut balanced = false;
    for iteration in 0..200 {
        // Illinois false position, with a bisection every fourth step to guarantee shrinking.
        let s = if iteration % 4 == 3 {
            bracket.midpoint()
        } else {
            bracket.secant()
        };
        let (gs, ei, eo) = g(s)?;
        best = (s, ei, eo);
        let scale = ei.force.max(eo.force).max(f64::MIN_POSITIVE);
        if gs.abs() <= 1e-13 * scale {
            balanced = true;
            break;
        }
        if bracket.b - bracket.a <= 1e-15 * delta {
            break;
        }
        bracket.shrink(s, gs, gs < 0.0);
    }
    let (lo, hi) = (bracket.a, bracket.b);
    if balanced {
        return finish(best.1, best.2, best.0);
    }
    // The bracket closed on a sign change of g that is not a root: an upward jump of one law
    // (Komvopoulos–Ye at Q = 21 and 400). Over a whole interval of δ the jumping contact then
    // sits on its jump s* while the force lies between its two branch values there, so the
    // pair carries the force of the other, continuous contact: F = F_o(δ − s*) for an inner
    // jump (the vertical segment that completes a law with an upward jump, as for a rigid
    // stop). Taking that force, and the jumping contact's lower branch, from fixed ends of the
    // bracket makes the result a continuous function of δ (kinks at the two ends of the
    // interval) instead of the last iterate's side, which flips with the last bits of δ: the
    // averaged force then jumped by up to half the law's jump (≈ 2 %) and the regime flickered,
    // which stalled DOPRI5 (issue 16).
    let (_, ei_lo, eo_lo) = g(lo)?;
    let (_, ei_hi, eo_hi) = g(hi)?;
    let inner_jump = (ei_hi.force - ei_lo.force).abs();
    let outer_jump = (eo_hi.force - eo_lo.force).abs();
    Ok(if inner_jump >= outer_jump {
        // inner at the lower end of its jump: lower regime, the outer's force
        BallEval {
            force: eo_lo.force,
            inner: ContactEval {
                force: eo_lo.force,
                ..ei_lo
            },
            outer: eo_lo,
            inner_interference: lo,
        }
    } else {
        // the outer contact's interference δ − s is smaller at s = hi: its lower branch
        BallEval {
            force: ei_hi.force,
            inner: ei_hi,
            outer: ContactEval {
                force: ei_hi.force,
                ..eo_hi
            },
            inner_interference: hi,
        }
    })
}

#[inline]
fn finish(
    inner: ContactEval,
    outer: ContactEval,
    inner_interference: f64,
) -> Result<BallEval, ContactFault> {
    Ok(BallEval {
        force: 0.5 * (inner.force + outer.force),
        inner,
        outer,
        inner_interference,
    })
}

#[cfg(test)]
impl BallContact {
    /// A test's series contact of two Komvopoulos–Ye laws.
    pub(crate) fn komvopoulos_ye_series(
        inner: &super::KomvopoulosYe,
        outer: &super::KomvopoulosYe,
    ) -> Self {
        BallContact::Series {
            inner: Law::KomvopoulosYe(inner.clone()),
            outer: Law::KomvopoulosYe(outer.clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::komvopoulos_ye::Q_SMALL_LIMIT;
    use crate::contact::{Hertz, KomvopoulosYe, Regime};

    #[test]
    fn symmetric_contacts_split_the_interference_in_half() {
        let law = Law::Hertz(Hertz::sphere_on_flat(1.7e-3, 3e9, 1e8));
        let b = BallContact::Symmetric(law.clone());
        let e = b.evaluate(4e-6).unwrap();
        assert_eq!(e.inner_interference, 2e-6);
        assert_eq!(e.force, law.evaluate(2e-6).unwrap().force);
    }

    #[test]
    fn the_whole_interference_on_one_hertz_contact_is_two_to_the_three_halves_stiffer() {
        // F = K (δ/2)^{3/2} split against F = K δ^{3/2} whole: ratio 2^{3/2} at every δ.
        let law = Law::Hertz(Hertz::sphere_on_flat(1.7325e-3, 3.126e9, 1.3e8));
        let split = BallContact::Symmetric(law.clone());
        let whole = BallContact::Whole(law.clone());
        for d in [1e-7, 4e-6, 3e-5] {
            let r = whole.evaluate(d).unwrap().force / split.evaluate(d).unwrap().force;
            assert!((r - 2f64.powf(1.5)).abs() < 1e-12, "{r}");
            assert_eq!(
                whole.evaluate_summary(d).unwrap().0,
                whole.evaluate(d).unwrap().force
            );
        }
        assert_eq!(whole.max_interference(), 0.5 * split.max_interference());
    }

    #[test]
    fn two_hertz_contacts_combine_into_the_closed_form_series_stiffness() {
        let (ki, ko) = (2.0e8, 3.5e8);
        let hi = Law::Hertz(Hertz::with_stiffness(ki, 3e9, 1e8));
        let ho = Law::Hertz(Hertz::with_stiffness(ko, 3e9, 1e8));
        let b = BallContact::Series {
            inner: hi,
            outer: ho,
        };
        // K = (K_i^{-2/3} + K_o^{-2/3})^{-3/2} (e.g. Harris Eq. 7.7).
        let k = (ki.powf(-2.0 / 3.0) + ko.powf(-2.0 / 3.0)).powf(-1.5);
        for d in [1e-7, 3e-6, 2e-5] {
            let f = b.evaluate(d).unwrap().force;
            let expected = k * d.powf(1.5);
            assert!((f / expected - 1.0).abs() < 1e-12, "{f} vs {expected}");
        }
    }

    /// The smallest u in (0, R] with `law.evaluate(u).force >= force` (bisection on one law
    /// alone, which rises where it does not jump up).
    fn interference_for_force(law: &KomvopoulosYe, force: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, law.radius);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if law.evaluate(mid).unwrap().force >= force {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    #[test]
    fn across_an_upward_jump_of_one_law_the_series_force_is_continuous_and_follows_the_other() {
        // The groove case of the paper's materials at S_y = 20 MPa: the inner contact (smaller
        // equivalent sphere) jumps up by ≈ 4 % at Q = 21 (Eq. 7 → Eq. 9). Independent answer:
        // while the inner sits on its jump s* (closed form, Eq. 1 inverted), F = F_o(δ − s*)
        // for δ from s* + u_a to s* + u_b, F_o(u_a) = F_i(s*⁻), F_o(u_b) = F_i(s*⁺), u solved
        // on the outer law alone. Before the fix the force there was the average of the last
        // iterate's two forces and flipped by ≈ 2 % with the last bits of δ.
        let li = KomvopoulosYe::new(1.5e-3, 3.126e9, 2e7, 2.9);
        let lo = KomvopoulosYe::new(2.5e-3, 3.126e9, 2e7, 2.9);
        let b = BallContact::komvopoulos_ye_series(&li, &lo);
        let s_star = li.interference_at_q(Q_SMALL_LIMIT);
        let f_below = li.evaluate(s_star * (1.0 - 1e-12)).unwrap().force;
        let f_above = li.evaluate(s_star * (1.0 + 1e-12)).unwrap().force;
        assert!(f_above > 1.03 * f_below, "{f_below} {f_above}");
        let (u_a, u_b) = (
            interference_for_force(&lo, f_below),
            interference_for_force(&lo, f_above),
        );
        let (d_a, d_b) = (s_star + u_a, s_star + u_b);
        let n = 20_000;
        let mut previous: Option<(f64, f64)> = None;
        let mut regime_changes = 0;
        let mut previous_regime = None;
        for k in 0..=n {
            // from 1 % below the interval to 1 % above it
            let d = d_a - 0.01 * (d_b - d_a) + 1.02 * (d_b - d_a) * k as f64 / n as f64;
            let e = b.evaluate(d).unwrap();
            if d > d_a * (1.0 + 1e-9) && d < d_b * (1.0 - 1e-9) {
                let expected = lo.evaluate(d - s_star).unwrap().force;
                assert!(
                    (e.force / expected - 1.0).abs() < 1e-9,
                    "δ = {d:e}: {} vs F_o(δ − s*) = {expected}",
                    e.force
                );
                assert!((e.inner_interference / s_star - 1.0).abs() < 1e-12);
            }
            // continuous: no step larger than the outer law's slope allows (F ∝ u^{3/2} with a
            // slowly varying area factor: dF/du < 2 F/u)
            if let Some((dp, fp)) = previous {
                let bound = 2.0 * e.force / (d - s_star).max(u_a) * (d - dp);
                assert!(
                    (e.force - fp).abs() <= bound,
                    "δ = {d:e}: F jumps {fp} → {}",
                    e.force
                );
            }
            previous = Some((d, e.force));
            if previous_regime.is_some_and(|r| r != e.inner.regime) {
                regime_changes += 1;
            }
            previous_regime = Some(e.inner.regime);
        }
        // the inner regime switches once, at the end of the interval (no flicker)
        assert_eq!(regime_changes, 1);
        assert_eq!(
            b.evaluate(d_a + 0.5 * (d_b - d_a)).unwrap().inner.regime,
            Regime::ElastoplasticSmall
        );
        assert_eq!(
            b.evaluate(d_b * (1.0 + 1e-6)).unwrap().inner.regime,
            Regime::ElastoplasticMedium
        );
        // the derivative inside the interval is that of the outer law alone (central
        // differences of each, at the midpoint)
        let (dm, h) = (0.5 * (d_a + d_b), 1e-4 * (d_b - d_a));
        let series_slope =
            (b.evaluate(dm + h).unwrap().force - b.evaluate(dm - h).unwrap().force) / (2.0 * h);
        let outer_slope = (lo.evaluate(dm - s_star + h).unwrap().force
            - lo.evaluate(dm - s_star - h).unwrap().force)
            / (2.0 * h);
        assert!(
            (series_slope / outer_slope - 1.0).abs() < 1e-6,
            "{series_slope} vs {outer_slope}"
        );
    }

    #[test]
    fn the_bracketed_solve_balances_forces_for_unequal_komvopoulos_ye_contacts() {
        let li = KomvopoulosYe::new(1.5e-3, 3.126e9, 1.0e8, 2.9);
        let lo = KomvopoulosYe::new(2.5e-3, 3.126e9, 1.0e8, 2.9);
        let b = BallContact::komvopoulos_ye_series(&li, &lo);
        for d in [1e-7, 5e-6, 4e-5, 1e-4] {
            let e = b.evaluate(d).unwrap();
            let fi = li.evaluate(e.inner_interference).unwrap().force;
            let fo = lo.evaluate(d - e.inner_interference).unwrap().force;
            // Either the forces balance, or the split sits on a jump of the law.
            let balanced = (fi - fo).abs() <= 1e-10 * fi.max(fo);
            let on_jump = {
                let s = e.inner_interference;
                let eps = 1e-9 * d;
                li.evaluate(s - eps).unwrap().regime != li.evaluate(s + eps).unwrap().regime
                    || lo.evaluate(d - s - eps).unwrap().regime
                        != lo.evaluate(d - s + eps).unwrap().regime
            };
            assert!(balanced || on_jump, "δ = {d}: {fi} vs {fo}");
        }
        // Large enough interference reaches elastoplastic contact on the smaller sphere first.
        let e = b.evaluate(1e-4).unwrap();
        assert!(e.inner.regime >= e.outer.regime);
        assert!(e.regime() >= Regime::Elastic);
    }
}
