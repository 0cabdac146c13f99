//! Variational (tangent) equations: a trajectory and deviation vectors integrated together.
//!
//! For `ẏ = f(t, y)` a deviation vector `w` obeys `ẇ = J(t, y) w` with `J = ∂f/∂y` (Benettin,
//! Galgani, Giorgilli & Strelcyn, *Meccanica* 15 (1980) 9, part 2). [`TangentRk4`] advances the
//! state and K deviation vectors with one classical RK4 step, each stage evaluating `f` and `J`
//! at the stage state, so the deviation vectors see exactly the trajectory the state follows.
//!
//! Piecewise-smooth systems — the Komvopoulos–Ye force jumps at Q = 1.78, 21 and 400 — add a
//! **saltation** at each crossing of a discontinuity surface `g(t, y) = 0` (Müller, *Chaos,
//! Solitons & Fractals* 5 (1995) 1671; Leine & Nijmeijer, *Dynamics and Bifurcations of
//! Non-Smooth Mechanical Systems*, 2004, §7.2):
//!
//! ```text
//! w⁺ = w⁻ + (f⁺ − f⁻) (∇g · w⁻) / (∇g · f⁻ + ∂g/∂t)
//! ```
//!
//! A system applies it in [`Variational::saltation`], called after every step with the state at
//! the step's end (so a crossing is placed at the end of the step it happened in: an O(h) error in
//! its time, none in its size). Smooth systems keep the default, which does nothing.

use super::{OdeSystem, SolveError};

/// A system whose Jacobian is known, for the variational equations.
pub trait Variational<const N: usize>: OdeSystem<N> {
    /// Writes `f(t, y)` into `dydt` and `∂f_i/∂y_j` into `jacobian[i][j]`.
    fn rhs_jacobian(
        &mut self,
        t: f64,
        y: &[f64; N],
        dydt: &mut [f64; N],
        jacobian: &mut [[f64; N]; N],
    ) -> Result<(), Self::Fault>;

    /// Applies the saltation of every discontinuity crossed since the previous call to the
    /// deviation vectors; `(t, y)` is the state at the end of the step. The default (a smooth
    /// system) does nothing.
    fn saltation(
        &mut self,
        _t: f64,
        _y: &[f64; N],
        _deviations: &mut [[f64; N]],
    ) -> Result<(), Self::Fault> {
        Ok(())
    }
}

/// Writes the signature of [`Variational::rhs_jacobian`] around a body, inside an
/// `impl Variational<N> for …` block: `rhs_jacobian_fn!(self, t, y, dydt, jacobian; N, Fault {
/// … })` (`self` and the argument names come from the caller, so the body can use them).
macro_rules! rhs_jacobian_fn {
    ($this:ident, $t:ident, $y:ident, $d:ident, $j:ident; $n:literal, $fault:ty $body:block) => {
        fn rhs_jacobian(
            &mut $this,
            $t: f64,
            $y: &[f64; $n],
            $d: &mut [f64; $n],
            $j: &mut [[f64; $n]; $n],
        ) -> ::std::result::Result<(), $fault> $body
    };
}
pub(crate) use rhs_jacobian_fn;

/// The Jacobian of a second-order system in the state `[x, ẋ]`: `[[0, 1], [∂ẍ/∂x, ∂ẍ/∂ẋ]]`.
pub(crate) fn second_order_jacobian(dacc_dx: f64, dacc_dv: f64) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [dacc_dx, dacc_dv]]
}

/// Fixed-step classical RK4 on a state and `K` deviation vectors.
#[derive(Debug, Clone, Copy)]
pub struct TangentRk4 {
    /// Step (s).
    pub step: f64,
}

#[allow(clippy::needless_range_loop)] // one index across several arrays reads as the formula
pub(crate) fn mat_vec<const N: usize>(j: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for i in 0..N {
        let mut s = 0.0;
        for k in 0..N {
            s += j[i][k] * v[k];
        }
        out[i] = s;
    }
    out
}

/// `out[v] = J·vs[v]` for every deviation vector.
#[inline(always)]
fn mat_vecs<const N: usize, const K: usize>(
    j: &[[f64; N]; N],
    vs: &[[f64; N]; K],
    out: &mut [[f64; N]; K],
) {
    for (o, v) in out.iter_mut().zip(vs) {
        *o = mat_vec(j, v);
    }
}

/// The point of an RK4 stage: `tmp = y + a·k` and `wtmp[v] = deviations[v] + a·w[v]`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // one index across several arrays reads as the formula
fn stage_point<const N: usize, const K: usize>(
    y: &[f64; N],
    k: &[f64; N],
    deviations: &[[f64; N]; K],
    w: &[[f64; N]; K],
    a: f64,
    tmp: &mut [f64; N],
    wtmp: &mut [[f64; N]; K],
) {
    for i in 0..N {
        tmp[i] = y[i] + a * k[i];
    }
    for v in 0..K {
        for i in 0..N {
            wtmp[v][i] = deviations[v][i] + a * w[v][i];
        }
    }
}

impl TangentRk4 {
    /// RK4 with step `step` (s).
    pub fn new(step: f64) -> Self {
        TangentRk4 { step }
    }

    /// Advances `y` and `deviations` by `steps` steps from `t0` (times `t0 + k·step`), applying
    /// the system's saltation after each step. Returns the final state.
    pub fn integrate<const N: usize, const K: usize, S: Variational<N>>(
        &self,
        sys: &mut S,
        t0: f64,
        y0: [f64; N],
        deviations: &mut [[f64; N]; K],
        steps: u64,
    ) -> Result<[f64; N], SolveError<S::Fault>> {
        sys.set_time_grid(t0, 0.5 * self.step);
        self.integrate_on_grid(sys, t0, 0, y0, deviations, steps)
    }

    /// [`TangentRk4::integrate`] of `steps` steps from step `first` of the grid `t0 + n·step`
    /// (times `t0 + (first + k)·step`, as [`super::Rk4`] computes them on a run from `t0`), on
    /// the time grid the system was given before ([`OdeSystem::set_time_grid`] or
    /// [`OdeSystem::set_time_grid_walked`]): integrations resumed interval by interval walk
    /// one grid, and from a run's state at its step `first` they follow the run bit for bit.
    #[allow(clippy::needless_range_loop)] // one index across several arrays reads as the formula
    pub fn integrate_on_grid<const N: usize, const K: usize, S: Variational<N>>(
        &self,
        sys: &mut S,
        t0: f64,
        first: u64,
        y0: [f64; N],
        deviations: &mut [[f64; N]; K],
        steps: u64,
    ) -> Result<[f64; N], SolveError<S::Fault>> {
        let h = self.step;
        let mut y = y0;
        let mut jac = [[0.0; N]; N];
        let (mut k1, mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut tmp = [0.0; N];
        let mut wtmp = [[0.0; N]; K];
        let (mut w1, mut w2, mut w3, mut w4) =
            ([[0.0; N]; K], [[0.0; N]; K], [[0.0; N]; K], [[0.0; N]; K]);
        for k in first..first + steps {
            let t = t0 + k as f64 * h;
            let t_mid = t + 0.5 * h;
            let t_next = t0 + (k + 1) as f64 * h;
            let err = |time| move |fault| SolveError::Rhs { time, fault };
            sys.rhs_jacobian(t, &y, &mut k1, &mut jac).map_err(err(t))?;
            mat_vecs(&jac, deviations, &mut w1);
            stage_point(&y, &k1, deviations, &w1, 0.5 * h, &mut tmp, &mut wtmp);
            sys.rhs_jacobian(t_mid, &tmp, &mut k2, &mut jac)
                .map_err(err(t_mid))?;
            mat_vecs(&jac, &wtmp, &mut w2);
            stage_point(&y, &k2, deviations, &w2, 0.5 * h, &mut tmp, &mut wtmp);
            sys.rhs_jacobian(t_mid, &tmp, &mut k3, &mut jac)
                .map_err(err(t_mid))?;
            mat_vecs(&jac, &wtmp, &mut w3);
            stage_point(&y, &k3, deviations, &w3, h, &mut tmp, &mut wtmp);
            sys.rhs_jacobian(t_next, &tmp, &mut k4, &mut jac)
                .map_err(err(t_next))?;
            mat_vecs(&jac, &wtmp, &mut w4);
            for i in 0..N {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            for v in 0..K {
                for i in 0..N {
                    deviations[v][i] +=
                        h / 6.0 * (w1[v][i] + 2.0 * (w2[v][i] + w3[v][i]) + w4[v][i]);
                }
            }
            if !y.iter().all(|v| v.is_finite())
                || !deviations.iter().flatten().all(|v| v.is_finite())
            {
                return Err(SolveError::NonFinite { time: t_next });
            }
            sys.saltation(t_next, &y, deviations).map_err(err(t_next))?;
        }
        Ok(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẍ = −ω² x: the deviation vector obeys the same linear equation, so after time t a unit
    /// deviation (1, 0) becomes (cos ωt, −ω sin ωt) exactly.
    #[derive(Clone)]
    struct Harmonic(f64);
    impl OdeSystem<2> for Harmonic {
        type Fault = ();
        fn rhs(&mut self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) -> Result<(), ()> {
            d[0] = y[1];
            d[1] = -self.0 * self.0 * y[0];
            Ok(())
        }
    }
    impl Variational<2> for Harmonic {
        rhs_jacobian_fn!(self, t, y, d, j; 2, () {
            *j = second_order_jacobian(-self.0 * self.0, 0.0);
            self.rhs(t, y, d)
        });
    }

    #[test]
    fn linear_oscillator_deviation_follows_the_closed_form() {
        let w = 3.0;
        let mut devs = [[1.0, 0.0], [0.0, 1.0]];
        let h = 1e-3;
        let y = TangentRk4::new(h)
            .integrate(&mut Harmonic(w), 0.0, [0.5, 0.0], &mut devs, 2000)
            .unwrap();
        let t = 2.0;
        assert!((y[0] - 0.5 * (w * t).cos()).abs() < 1e-9);
        assert!((devs[0][0] - (w * t).cos()).abs() < 1e-9);
        assert!((devs[0][1] + w * (w * t).sin()).abs() < 1e-8);
        assert!((devs[1][0] - (w * t).sin() / w).abs() < 1e-9);
        assert!((devs[1][1] - (w * t).cos()).abs() < 1e-9);
    }
}
