//! The rule that a step resolves the blend of `contact.jump_width`: [`BlendWatch`].
//!
//! A blended jump is smooth only if the integrator sees it: a step that carries a ball's Q
//! over a blend region in one go integrates the paper's jump again. The rule, checked at every
//! accepted step end (`commit_step` of RK4 and DOPRI5, the saltation hook of the variational
//! RK4): a step whose Q interval [min(Q₀, Q₁), max(Q₀, Q₁)] meets a blend region
//! [Q_j − w/2, Q_j + w/2] may move Q by at most w/2 — so every crossing of a region takes at
//! least two steps, with a step end inside it. Q is the larger Q of the ball's two contacts
//! (`BallState::q`; 0 without contact). A step that breaks it stops the run with
//! [`ContactFault::UnresolvedBlend`], reported as an invalid `contact.jump_width`.

use crate::contact::{ContactFault, JUMPS};

/// Each ball's Q at the last accepted step end, and the width it is checked against.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BlendWatch {
    /// `contact.jump_width` (Q), > 0.
    pub width: f64,
    /// Q per ball at the last step end (NaN before the first).
    last: Vec<f64>,
}

impl BlendWatch {
    /// A watch of `balls` balls for width `width` > 0.
    pub fn new(width: f64, balls: usize) -> Self {
        BlendWatch {
            width,
            last: vec![f64::NAN; balls],
        }
    }

    /// Records ball `j`'s Q `q` at an accepted step end; the rule's fault when the step from
    /// the last one broke it.
    #[inline]
    pub fn step(&mut self, j: usize, q: f64) -> Result<(), ContactFault> {
        let from = std::mem::replace(&mut self.last[j], q);
        if from.is_nan() {
            return Ok(());
        }
        let (lo, hi) = (from.min(q), from.max(q));
        let half = 0.5 * self.width;
        if hi - lo <= half {
            return Ok(());
        }
        match JUMPS.iter().find(|&&qj| hi >= qj - half && lo <= qj + half) {
            Some(&jump_q) => Err(ContactFault::UnresolvedBlend {
                from_q: from,
                to_q: q,
                jump_q,
                width: self.width,
            }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::contact::{BallContact, Law};
    use crate::model::RotorBearing;
    use crate::solver::Variational;
    use crate::Error;

    /// The paper's case at `mass` (kg) with `jump_width`, cut to `duration` (s).
    fn case(mass: f64, width: f64, duration: f64) -> Case {
        let mut c = Case::builtin("paper-6804").unwrap();
        c.rotor.mass = mass;
        c.contact.jump_width = width;
        c.simulation.duration = duration;
        c
    }

    /// A state at t = 0 whose ball 1 (θ = 0) has its race contacts at Q = `q`.
    fn state_at_q(model: &RotorBearing, q: f64) -> [f64; 4] {
        let BallContact::Symmetric(Law::KomvopoulosYe(law)) = &model.contact else {
            panic!("the paper's contact")
        };
        [2.0 * law.interference_at_q(q), 0.05, 1e-7, -0.02]
    }

    #[test]
    fn the_jacobian_inside_a_blend_region_is_the_difference_jacobian() {
        // Q = 1.78 + w/4 and 1.78 − w/3 on ball 1: inside the region, where the blend's
        // s′(u)(F_above − F_below)/w term dominates the stiffness
        for q in [1.78 + 0.005, 1.78 - 0.02 / 3.0] {
            let mut model = RotorBearing::from_case(&case(1.55, 0.02, 1.0)).unwrap();
            let y = state_at_q(&model, q);
            let (mut d, mut jac) = ([0.0; 4], [[0.0; 4]; 4]);
            model.rhs_jacobian(0.0, &y, &mut d, &mut jac).unwrap();
            let fd = super::super::tests::difference_jacobian(&mut model, 0.0, y);
            for (i, k) in [(1, 0), (1, 2), (3, 0), (3, 2)] {
                let rel = (jac[i][k] / fd[i][k] - 1.0).abs();
                assert!(
                    rel < 1e-6,
                    "Q = {q}: J[{i}][{k}] {} vs {} ({rel:e})",
                    jac[i][k],
                    fd[i][k]
                );
            }
            // and the paper's law at the same state has another stiffness altogether
            let mut paper = RotorBearing::from_case(&case(1.55, 0.0, 1.0)).unwrap();
            let mut jp = [[0.0; 4]; 4];
            paper.rhs_jacobian(0.0, &y, &mut d, &mut jp).unwrap();
            assert!(
                (jp[1][0] / jac[1][0] - 1.0).abs() > 0.1,
                "{} vs {}",
                jp[1][0],
                jac[1][0]
            );
        }
    }

    #[test]
    fn a_blended_law_gets_no_saltation_where_the_paper_law_gets_one() {
        // ball 1 steps from Q = 1.775 to 1.785 (inside [1.77, 1.79], by w/2 = 0.01)
        let kick = |width: f64| {
            let mut model = RotorBearing::from_case(&case(1.55, width, 1.0)).unwrap();
            let (y0, y1) = (state_at_q(&model, 1.775), state_at_q(&model, 1.785));
            let mut w = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
            model.saltation(0.0, &y0, &mut w).unwrap();
            model.saltation(0.0, &y1, &mut w).unwrap();
            w
        };
        let unchanged = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
        assert_eq!(kick(0.02), unchanged);
        assert_ne!(kick(0.0), unchanged, "the paper's law kicks at its drop");
    }

    #[test]
    fn width_zero_runs_give_the_bits_of_the_law_before_the_width_existed() {
        // `rotorbear simulate --set rotor.mass=2.5 --set simulation.duration=0.1` of commit
        // 7bc34b1 (before contact.jump_width; max Q 2.15, so the drop at 1.78 is crossed):
        // summary.json's final_state and analysis.json's lyapunov.exponent, tangent and
        // (`analysis.lyapunov_method = "two-trajectory"`) Benettin
        let final_state = [
            5.511450145401566e-05,
            -0.0011425088035195595,
            7.347228288169047e-08,
            0.0008630311541598624,
        ];
        for (method, exponent) in [
            ("tangent", 34.66435154668617),
            ("two-trajectory", 18.368464835389855),
        ] {
            let mut c = case(2.5, 0.0, 0.1);
            c.set("analysis.lyapunov_method", method).unwrap();
            let mut rec = crate::simulate::Recorder::new(0.0, 1);
            let r = crate::simulate::run(&c, &mut rec).unwrap();
            assert_eq!(
                r.final_state.map(f64::to_bits),
                final_state.map(f64::to_bits)
            );
            let a = crate::analysis::analyze(&c, &rec.samples).unwrap();
            let got = a.lyapunov.unwrap().exponent;
            assert_eq!(got.to_bits(), f64::to_bits(exponent), "{method}: {got}");
        }
    }

    #[test]
    fn a_run_whose_steps_leap_over_a_blend_region_is_refused_naming_the_key() {
        // 2.5 kg reaches Q ≈ 2.15 within 0.1 s; at the paper's step Q moves by far more than
        // 5·10⁻⁵ per step through the region around 1.78
        let c = case(2.5, 1e-4, 0.1);
        let e = crate::simulate::run(&c, &mut crate::simulate::Recorder::new(0.0, 1)).unwrap_err();
        match e {
            Error::InvalidCase { field, value, rule } => {
                assert_eq!(field, "contact.jump_width");
                assert_eq!(value, "0.0001");
                assert!(
                    rule.contains("1.78") && rule.contains("solver.dt"),
                    "{rule}"
                );
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn a_step_may_cross_a_region_only_in_half_widths() {
        let mut w = BlendWatch::new(0.02, 1);
        // far from every jump, any step is allowed
        for q in [0.0, 1.0, 1.5, 1.76] {
            w.step(0, q).unwrap();
        }
        // 1.76 → 1.771: 0.011 > w/2 = 0.01 and ends in [1.77, 1.79]
        assert!(matches!(
            w.step(0, 1.771),
            Err(ContactFault::UnresolvedBlend { jump_q, .. }) if jump_q == 1.78
        ));
        // from 1.771: steps of 0.009 through the region are resolved
        for q in [1.78, 1.789, 1.798, 2.5, 20.0] {
            w.step(0, q).unwrap();
        }
        // a leap over the region at 21 (never inside it) is the artefact itself
        assert!(matches!(
            w.step(0, 22.0),
            Err(ContactFault::UnresolvedBlend { from_q, to_q, jump_q, width })
                if from_q == 20.0 && to_q == 22.0 && jump_q == 21.0 && width == 0.02
        ));
        // and back down, too
        let mut w = BlendWatch::new(0.02, 2);
        w.step(1, 1.8).unwrap();
        assert!(w.step(1, 1.75).is_err());
        assert!(
            w.step(0, 5.0).is_ok(),
            "the first record of a ball is no step"
        );
    }
}
