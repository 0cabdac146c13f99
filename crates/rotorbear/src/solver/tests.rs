use super::*;
use crate::test_problems::{LinearOscillator, Lorenz};

struct FinalOnly;
impl<const N: usize, S: OdeSystem<N>> StepSink<N, S> for FinalOnly {}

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
    // (35, 5) before the stabilised (β = 0.04) and predictive (Gustafsson) control
    assert_eq!((stats.steps, stats.rejected_steps), (38, 0), "{stats:?}");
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

/// `ẍ = −sign(x)`: a force that jumps at x = 0. From (1, 0) the motion is parabolic pieces,
/// x = 1 − t²/2 up to t = √2, then x = −1 + (t − 2√2)²/2 up to 3√2, period 4√2.
struct SignForce {
    /// Report the switch at x = 0, and predict it from the Taylor model.
    switches: bool,
    predict: bool,
}

impl SignForce {
    fn exact(t: f64) -> [f64; 2] {
        let q = std::f64::consts::SQRT_2;
        let tau = t.rem_euclid(4.0 * q);
        if tau <= q {
            [1.0 - tau * tau / 2.0, -tau]
        } else if tau <= 3.0 * q {
            let s = tau - 2.0 * q;
            [-1.0 + s * s / 2.0, s]
        } else {
            let s = tau - 4.0 * q;
            [1.0 - s * s / 2.0, -s]
        }
    }
}

impl OdeSystem<2> for SignForce {
    type Fault = ();
    fn rhs(&mut self, _: f64, y: &[f64; 2], dydt: &mut [f64; 2]) -> Result<(), ()> {
        dydt[0] = y[1];
        dydt[1] = if y[0] > 0.0 { -1.0 } else { 1.0 };
        Ok(())
    }
    fn switch_count(&self) -> usize {
        usize::from(self.switches)
    }
    fn switch_bands(&mut self, _: f64, y: &[f64; 2], bands: &mut [u8]) {
        bands[0] = u8::from(y[0] > 0.0);
    }
    fn switch_distance(&mut self, _: usize, _: u8, _: f64, y: &[f64; 2]) -> f64 {
        y[0]
    }
    fn predict_switch(&mut self, _: f64, y: &[f64; 2], f: &[f64; 2], h: f64) -> Option<f64> {
        if !self.predict {
            return None;
        }
        // x + v s + a s²/2 = 0, first positive root (a = ∓1 never vanishes here)
        let (x, v, a) = (y[0], y[1], 0.5 * f[1]);
        let disc = v * v - 4.0 * a * x;
        if disc < 0.0 {
            return None;
        }
        [
            (-v + disc.sqrt()) / (2.0 * a),
            (-v - disc.sqrt()) / (2.0 * a),
        ]
        .into_iter()
        .filter(|&s| s > 0.0 && s <= h)
        .min_by(|p, q| p.total_cmp(q))
    }
}

#[test]
fn dopri5_lands_on_force_jumps_and_restarts_there() {
    // crossings at √2 (1 + 2k): four before t = 10
    let t_end = 10.0;
    let exact = SignForce::exact(t_end);
    let run = |switches, predict| {
        let mut sys = SignForce { switches, predict };
        Dopri5::new(1e-8, 1e-12, 1.0)
            .integrate(&mut sys, 0.0, [1.0, 0.0], t_end, &mut FinalOnly)
            .unwrap()
    };
    let error = |y: [f64; 2]| (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs());
    let (plain, plain_stats) = run(false, false);
    for predict in [false, true] {
        let (y, stats) = run(true, predict);
        eprintln!(
            "predict {predict}: {stats:?}, error {:e}; plain {plain_stats:?}, error {:e}",
            error(y),
            error(plain)
        );
        assert_eq!(stats.events, 4, "{stats:?}");
        // each piece is a parabola, which DOPRI5 integrates exactly: only round-off and the
        // restart moves remain
        assert!(error(y) < 1e-10, "error {:e}", error(y));
        assert!(
            stats.rejected_steps < plain_stats.rejected_steps,
            "{stats:?} vs {plain_stats:?}"
        );
        if predict {
            // aimed steps: no step is rejected at a switch
            assert!(stats.rejected_steps <= 4, "{stats:?}");
        }
    }
    // integrating across the jumps leaves errors of the tolerance's order
    assert!(
        error(plain) > 100.0 * 1e-10,
        "plain error {:e}",
        error(plain)
    );
    assert_eq!(plain_stats.events, 0);
}

#[test]
fn dopri5_stops_at_its_step_budget_with_time_and_step() {
    let mut sys = LinearOscillator::free(2.0 * std::f64::consts::PI);
    let mut d = Dopri5::new(1e-6, 1e-9, 1.0);
    d.max_steps = 10;
    match d.integrate(&mut sys, 0.0, [1.0, 0.0], 1.0, &mut FinalOnly) {
        Err(SolveError::StepBudget { time, step, steps }) => {
            assert_eq!(steps, 10);
            assert!(time > 0.0 && time < 1.0 && step > 0.0, "{time} {step}");
        }
        other => panic!("{other:?}"),
    }
}
