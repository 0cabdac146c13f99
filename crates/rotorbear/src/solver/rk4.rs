//! Classical fixed-step Runge–Kutta.

use super::{Integrator, Interpolant, OdeSystem, SolveError, SolverStats, StepSink, StepView};

/// Classical fourth-order Runge–Kutta with a fixed step — the source paper's method.
///
/// Four right-hand-side calls per step; the last one, `f(t+h, y_{n+1})`, is reused as the next
/// step's first stage, so the sink sees the derivative at each step end at no extra cost. Step
/// times are `t0 + k·h` (no accumulated round-off). The number of steps is
/// `round((t_end − t0)/h)`, so the run ends on the grid nearest `t_end`.
///
/// Reference: Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.1, Table 1.2 (left).
#[derive(Debug, Clone, Copy)]
pub struct Rk4 {
    /// Step (s).
    pub step: f64,
}

impl Rk4 {
    /// RK4 with step `step` (s).
    pub fn new(step: f64) -> Self {
        Rk4 { step }
    }
}

impl<const N: usize> Integrator<N> for Rk4 {
    super::integrate_fn!(self, sys, t0, y0, t_end, sink {
        let h = self.step;
        let n = ((t_end - t0) / h).round().max(0.0) as u64;
        sys.set_time_grid(t0, 0.5 * h);
        let mut stats = SolverStats::default();
        let mut y = y0;
        let mut k1 = [0.0; N];
        sys.rhs(t0, &y, &mut k1)
            .map_err(|fault| SolveError::Rhs { time: t0, fault })?;
        stats.rhs_evaluations += 1;
        sink.start(sys, t0, &y, &k1)?;
        let (mut k2, mut k3, mut k4, mut tmp) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let t_mid = t + 0.5 * h;
            let t_next = t0 + (k + 1) as f64 * h;
            let err = |time| move |fault| SolveError::Rhs { time, fault };
            for i in 0..N {
                tmp[i] = y[i] + 0.5 * h * k1[i];
            }
            sys.rhs(t_mid, &tmp, &mut k2).map_err(err(t_mid))?;
            for i in 0..N {
                tmp[i] = y[i] + 0.5 * h * k2[i];
            }
            sys.rhs(t_mid, &tmp, &mut k3).map_err(err(t_mid))?;
            for i in 0..N {
                tmp[i] = y[i] + h * k3[i];
            }
            sys.rhs(t_next, &tmp, &mut k4).map_err(err(t_next))?;
            let mut y1 = [0.0; N];
            for i in 0..N {
                y1[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            if !y1.iter().all(|v| v.is_finite()) {
                return Err(SolveError::NonFinite { time: t_next });
            }
            let mut f1 = [0.0; N];
            sys.rhs(t_next, &y1, &mut f1).map_err(err(t_next))?;
            sys.commit_step().map_err(err(t_next))?;
            stats.rhs_evaluations += 4;
            stats.steps += 1;
            sink.step(
                sys,
                &StepView {
                    t0: t,
                    y0: y,
                    f0: k1,
                    t1: t_next,
                    y1,
                    f1,
                    interpolant: Interpolant::Hermite,
                },
            )?;
            y = y1;
            k1 = f1;
        }
        Ok((y, stats))
    });
}
