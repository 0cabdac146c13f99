use super::*;
use crate::test_problems::{LinearOscillator, Lorenz};

struct FinalOnly;
impl<const N: usize, S: OdeSystem<N>> StepSink<N, S> for FinalOnly {
    fn start(
        &mut self,
        _: &mut S,
        _: f64,
        _: &[f64; N],
        _: &[f64; N],
    ) -> Result<(), SolveError<S::Fault>> {
        Ok(())
    }
    fn step(&mut self, _: &mut S, _: &StepView<N>) -> Result<(), SolveError<S::Fault>> {
        Ok(())
    }
}

fn rk4_error(h: f64) -> f64 {
    let mut sys = LinearOscillator::free(2.0 * std::f64::consts::PI);
    let (y, _) = Rk4::new(h)
        .integrate(&mut sys, 0.0, [1.0, 0.5], 2.0, &mut FinalOnly)
        .unwrap();
    let exact = sys.free_solution(1.0, 0.5, 2.0);
    ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt()
}

#[test]
fn rk4_converges_at_fourth_order_on_the_linear_oscillator() {
    let hs = [1.0 / 50.0, 1.0 / 100.0, 1.0 / 200.0, 1.0 / 400.0];
    let errs: Vec<f64> = hs.iter().map(|&h| rk4_error(h)).collect();
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (order - 4.0).abs() < 0.1,
            "observed order {order} from errors {errs:?}"
        );
    }
}

#[test]
fn dopri5_meets_its_tolerance_on_the_linear_oscillator() {
    for rtol in [1e-4, 1e-7, 1e-10] {
        let mut sys = LinearOscillator::free(2.0 * std::f64::consts::PI);
        let mut solver = Dopri5::new(rtol, rtol * 1e-3, 1.0);
        let (y, stats) = solver
            .integrate(&mut sys, 0.0, [1.0, 0.0], 3.0, &mut FinalOnly)
            .unwrap();
        let exact = sys.free_solution(1.0, 0.0, 3.0);
        let err = (y[0] - exact[0])
            .abs()
            .max((y[1] - exact[1]).abs() / (2.0 * std::f64::consts::PI));
        // global error over three periods stays within a small multiple of the local tolerance
        assert!(err < 30.0 * rtol, "rtol {rtol}: error {err}, {stats:?}");
        assert!(stats.steps > 3);
    }
}

#[test]
fn dopri5_step_counts_are_pinned() {
    // A silent change to the step controller shows up here (cf. diffsol's pinned statistics).
    let mut sys = LinearOscillator::free(2.0 * std::f64::consts::PI);
    let (_, stats) = Dopri5::new(1e-6, 1e-9, 1.0)
        .integrate(&mut sys, 0.0, [1.0, 0.0], 1.0, &mut FinalOnly)
        .unwrap();
    assert_eq!((stats.steps, stats.rejected_steps), (35, 5), "{stats:?}");
}

#[test]
fn dense_output_is_accurate_between_steps() {
    let mut sys = LinearOscillator::free(3.0);
    let mut worst = 0.0_f64;
    let mut sink = Sampler::new(
        0.0,
        0.01,
        |_: &LinearOscillator, _, t: f64, y: &[f64; 2], _: &[f64; 2]| {
            let e = LinearOscillator::free(3.0).free_solution(1.0, 0.0, t);
            worst = worst.max((y[0] - e[0]).abs());
            Ok(())
        },
    );
    Dopri5::new(1e-9, 1e-12, 0.5)
        .integrate(&mut sys, 0.0, [1.0, 0.0], 5.0, &mut sink)
        .unwrap();
    assert_eq!(sink.samples(), 501);
    assert!(worst < 1e-7, "worst interpolation error {worst}");
}

#[test]
fn crossings_are_located_on_the_interpolant() {
    // x = cos(2πt) crosses zero falling at t = 1/4 + k.
    struct Crossings(Vec<f64>);
    impl StepSink<2, LinearOscillator> for Crossings {
        fn start(
            &mut self,
            _: &mut LinearOscillator,
            _: f64,
            _: &[f64; 2],
            _: &[f64; 2],
        ) -> Result<(), SolveError<std::convert::Infallible>> {
            Ok(())
        }
        fn step(
            &mut self,
            _: &mut LinearOscillator,
            s: &StepView<2>,
        ) -> Result<(), SolveError<std::convert::Infallible>> {
            if let Some((t, _)) = locate_crossing(s, |_, y| y[0], false) {
                self.0.push(t);
            }
            Ok(())
        }
    }
    let mut sys = LinearOscillator::free(2.0 * std::f64::consts::PI);
    let mut c = Crossings(vec![]);
    Dopri5::new(1e-10, 1e-13, 0.05)
        .integrate(&mut sys, 0.0, [1.0, 0.0], 3.0, &mut c)
        .unwrap();
    assert_eq!(c.0.len(), 3);
    for (k, t) in c.0.iter().enumerate() {
        assert!((t - (0.25 + k as f64)).abs() < 1e-8, "{t}");
    }
    // Same with RK4's Hermite interpolant, to its (third-order) accuracy.
    let mut c = Crossings(vec![]);
    Rk4::new(1e-3)
        .integrate(&mut sys, 0.0, [1.0, 0.0], 3.0, &mut c)
        .unwrap();
    assert_eq!(c.0.len(), 3);
    for (k, t) in c.0.iter().enumerate() {
        assert!((t - (0.25 + k as f64)).abs() < 1e-9, "{t}");
    }
}

#[test]
fn rk4_and_dopri5_agree_on_lorenz_over_a_short_horizon() {
    let mut a = Lorenz::classical();
    let (ya, _) = Rk4::new(1e-4)
        .integrate(&mut a, 0.0, [1.0, 1.0, 1.0], 1.0, &mut FinalOnly)
        .unwrap();
    let (yb, _) = Dopri5::new(1e-11, 1e-11, 0.1)
        .integrate(&mut a, 0.0, [1.0, 1.0, 1.0], 1.0, &mut FinalOnly)
        .unwrap();
    for i in 0..3 {
        assert!((ya[i] - yb[i]).abs() < 1e-6, "{ya:?} vs {yb:?}");
    }
}
