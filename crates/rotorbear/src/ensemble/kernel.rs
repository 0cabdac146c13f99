//! Classical RK4 over all lanes at once. [`Isa::Auto`] takes, where the CPU has AVX2, the
//! kernel whose right-hand side is written out in AVX intrinsics ([`LaneRotors::rhs_avx`], two
//! 256-bit registers of four lanes per quantity); elsewhere, and when [`Isa::Baseline`] is
//! forced, the plain per-lane loops of [`LaneRotors::rhs`], which the compiler vectorises for the
//! target the kernel is compiled for (via [`multiversion`]). [`Isa::Avx512`], forced only,
//! writes the right-hand side in AVX-512 intrinsics ([`LaneRotors::rhs_avx512`]).
//!
//! The step is [`crate::solver::Rk4`]'s, operation for operation (the same stage times
//! `t0 + k·h`, `t + h/2`, the same `y + (h/2)·k₁` and `y + (h/6)·(k₁ + 2(k₂ + k₃) + k₄)`), so a
//! lane reproduces a scalar run bit for bit; the samples fall on every step end, as the scalar
//! [`crate::solver::Sampler`] with interval `h` hands them out.

// One lane index across several per-lane arrays reads as the scalar formula it repeats.
#![allow(clippy::needless_range_loop)]

use super::contact_forms::LaneLaw;
use super::lane_contact::LaneContact;
use super::rotor_rhs::LaneRotors;
use super::simd::PerLane;
use super::LANES;
use crate::simulate::BallSummary;
use crate::solver::SolveError;

/// One lane's sample for [`LaneSink::sample`].
#[derive(Clone, Copy)]
pub(crate) struct LaneSample {
    /// Its index (the step it ends).
    pub index: u64,
    /// Its time (s).
    pub time: f64,
    /// The state [x, ẋ, y, ẏ] (m, m/s).
    pub state: [f64; 4],
    /// [ẍ, ÿ] (m/s²).
    pub acceleration: [f64; 2],
    /// The ball summary of the rotors' ball records.
    pub summary: BallSummary,
}

/// Receives the samples of the running lanes.
pub(crate) trait LaneSink {
    /// `sample` of lane `lane`; the rotors' ball records belong to it. An error stops the lane.
    fn sample(&mut self, rotors: &LaneRotors, lane: usize, sample: LaneSample)
        -> crate::Result<()>;

    /// The time (s) before which the samples of every lane count only for their largest Q:
    /// [`LaneSink::quiet`] then takes them instead of [`LaneSink::sample`].
    fn quiet_until(&self) -> f64;

    /// The samples of the running lanes (`alive`, a byte per lane) at a time before
    /// [`LaneSink::quiet_until`], of which only each lane's largest Q over the balls (`max_q`)
    /// counts. Returns whether a stop was requested ([`crate::interrupt`]): every running lane
    /// then stops, as [`LaneSink::sample`] would stop each.
    fn quiet(&mut self, alive: u64, max_q: &PerLane) -> bool;
}

/// An instruction set the kernel can be forced onto (tests and benchmarks compare them;
/// public only with the `bench-internals` feature).
// Without the feature only the crate's tests force the paths other than `Auto`.
#[cfg_attr(not(feature = "bench-internals"), allow(dead_code))]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// [`Isa::Avx2`] when this CPU has it (detected at run time), else the baseline. AVX-512 is
    /// not chosen: on this project's machine its kernel is 3–11 % faster alone, but a sweep
    /// with its analyses ran 2–14 % slower with it (docs/performance.md, session 13).
    Auto,
    /// The plain lane loops in the baseline x86-64 build (SSE2, two lanes per register) or the
    /// target's default.
    Baseline,
    /// The right-hand side in AVX intrinsics (four lanes per register), x86-64 only.
    Avx2,
    /// The right-hand side in AVX-512 intrinsics (eight lanes per register), x86-64 only.
    Avx512,
}

impl Isa {
    /// Whether this CPU can run it.
    pub fn is_available(self) -> bool {
        match self {
            Isa::Auto | Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx512dq")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// Hands the running lanes' samples at `(t, y)` with `f(t, y)` to `sink`: each on its own
/// ([`LaneSink::sample`]) from `quiet_until` on, before it only their largest Q, all lanes at
/// once ([`LaneSink::quiet`]).
#[allow(clippy::too_many_arguments)]
fn emit(
    rotors: &mut LaneRotors,
    sink: &mut dyn LaneSink,
    index: u64,
    t: f64,
    y: &[PerLane; 4],
    f: &[PerLane; 4],
    quiet_until: f64,
) {
    if t < quiet_until {
        if sink.quiet(rotors.alive, &rotors.max_q()) {
            for l in LaneRotors::lanes_of(rotors.alive) {
                rotors.fail(l, SolveError::Sink(crate::Error::Interrupted));
            }
        }
        return;
    }
    let (elastoplastic, max_q) = rotors.summaries();
    for l in LaneRotors::lanes_of(rotors.alive) {
        let sample = LaneSample {
            index,
            time: t,
            state: [y[0][l], y[1][l], y[2][l], y[3][l]],
            acceleration: [f[1][l], f[3][l]],
            summary: BallSummary {
                elastoplastic_balls: elastoplastic[l],
                max_q: max_q[l],
            },
        };
        if let Err(e) = sink.sample(rotors, l, sample) {
            rotors.fail(l, SolveError::Sink(e));
        }
    }
}

/// What a lane group integrates: `steps` RK4 steps of `h` (s) from `(t0, y0)`.
#[derive(Clone, Copy)]
pub(crate) struct Schedule {
    /// Start time (s).
    pub t0: f64,
    /// Start state [x, ẋ, y, ẏ] of every lane.
    pub y0: [PerLane; 4],
    /// The step (s).
    pub h: f64,
    /// How many steps.
    pub steps: u64,
}

/// How a kernel evaluates the lanes' right-hand side.
pub(super) trait Eval {
    /// [`LaneRotors::rhs`].
    ///
    /// # Safety
    /// The CPU has what the evaluator is written for.
    unsafe fn rhs<C: LaneContact>(
        rotors: &mut LaneRotors,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        record: bool,
    );
}

/// What the RK4 lanes evaluate at each stage: the right-hand side ([`Plain`]), or the
/// right-hand side with what the variational equations need of it kept for later
/// ([`super::tangent::WindowKeeper`]).
pub(super) trait Evaluator {
    /// The right-hand side at `(t, y)` into `dydt` (with `record`, the ball states for the
    /// samples): evaluation `stage` (1–4) of step `step`; stage 1 of step k + 1 is the end of
    /// step k, and of step 0 the start.
    ///
    /// # Safety
    /// The CPU has what `E` and the evaluator are written for.
    #[allow(clippy::too_many_arguments)]
    unsafe fn rhs<E: Eval, C: LaneContact>(
        &mut self,
        rotors: &mut LaneRotors,
        law: &C,
        t: f64,
        y: &[PerLane; 4],
        dydt: &mut [PerLane; 4],
        record: bool,
        step: u64,
        stage: u8,
    );
}

/// Writes the signature of [`Evaluator::rhs`] (always inlined) around a body, inside an `impl
/// Evaluator for …` block: `evaluator_rhs_fn!(self, rotors, law, t, y, dydt, record, step, stage
/// { … })` (`self` and the argument names, or `_`, come from the caller, so the body can use
/// them).
macro_rules! evaluator_rhs_fn {
    (
        $this:ident, $rotors:ident, $law:ident, $t:ident, $y:ident, $dydt:ident, $record:ident,
        $step:tt, $stage:tt $body:block
    ) => {
        #[inline(always)]
        unsafe fn rhs<
            E: $crate::ensemble::kernel::Eval,
            C: $crate::ensemble::lane_contact::LaneContact,
        >(
            &mut $this,
            $rotors: &mut $crate::ensemble::rotor_rhs::LaneRotors,
            $law: &C,
            $t: f64,
            $y: &[$crate::ensemble::simd::PerLane; 4],
            $dydt: &mut [$crate::ensemble::simd::PerLane; 4],
            $record: bool,
            $step: u64,
            $stage: u8,
        ) $body
    };
}
pub(super) use evaluator_rhs_fn;

/// The right-hand side and nothing else.
pub(super) struct Plain;

impl Evaluator for Plain {
    evaluator_rhs_fn!(self, rotors, law, t, y, dydt, record, _, _ {
        E::rhs(rotors, law, t, y, dydt, record)
    });
}

/// An [`Eval`] that calls one form of [`LaneRotors`]' right-hand side.
macro_rules! eval {
    ($(#[$attr:meta])* $name:ident => $method:ident) => {
        $(#[$attr])*
        pub(super) struct $name;

        $(#[$attr])*
        impl Eval for $name {
            #[inline(always)]
            unsafe fn rhs<C: LaneContact>(
                rotors: &mut LaneRotors,
                law: &C,
                t: f64,
                y: &[PerLane; 4],
                dydt: &mut [PerLane; 4],
                record: bool,
            ) {
                rotors.$method(law, t, y, dydt, record)
            }
        }
    };
}

eval!(
    /// Plain loops over the lanes, vectorised by the compiler for the target of the function
    /// they are compiled into ([`LaneRotors::rhs`]).
    Portable => rhs
);
eval!(
    /// Written out in AVX intrinsics ([`LaneRotors::rhs_avx`]).
    #[cfg(target_arch = "x86_64")]
    Avx => rhs_avx
);
eval!(
    /// Written out in AVX-512 intrinsics ([`LaneRotors::rhs_avx512`]).
    #[cfg(target_arch = "x86_64")]
    Avx512 => rhs_avx512
);

/// `out = y + a·k`, every quantity of every lane (one flat loop, so it vectorises whole).
#[inline(always)]
fn stage(out: &mut [PerLane; 4], y: &[PerLane; 4], a: f64, k: &[PerLane; 4]) {
    for (o, (y, k)) in out
        .as_flattened_mut()
        .iter_mut()
        .zip(y.as_flattened().iter().zip(k.as_flattened()))
    {
        *o = y + a * k;
    }
}

/// `schedule`'s RK4 steps; returns the final state of every lane (stopped
/// lanes hold garbage; their fault is in `rotors.faults`).
///
/// # Safety
/// The CPU has what `E` is written for.
#[inline(always)]
unsafe fn rk4_body<E: Eval, C: LaneContact, H: Evaluator>(
    rotors: &mut LaneRotors,
    law: &C,
    schedule: Schedule,
    sink: &mut dyn LaneSink,
    evaluator: &mut H,
) -> [PerLane; 4] {
    let Schedule { t0, y0, h, steps } = schedule;
    rotors.set_time_grid(t0, 0.5 * h);
    let quiet_until = sink.quiet_until();
    let mut y = y0;
    let mut k1 = [[0.0; LANES]; 4];
    evaluator.rhs::<E, C>(rotors, law, t0, &y, &mut k1, true, 0, 1);
    emit(rotors, sink, 0, t0, &y, &k1, quiet_until);
    let (mut k2, mut k3, mut k4, mut tmp) = (k1, k1, k1, k1);
    for k in 0..steps {
        if rotors.alive == 0 {
            break;
        }
        let t = t0 + k as f64 * h;
        let t_mid = t + 0.5 * h;
        let t_next = t0 + (k + 1) as f64 * h;
        stage(&mut tmp, &y, 0.5 * h, &k1);
        evaluator.rhs::<E, C>(rotors, law, t_mid, &tmp, &mut k2, false, k, 2);
        stage(&mut tmp, &y, 0.5 * h, &k2);
        evaluator.rhs::<E, C>(rotors, law, t_mid, &tmp, &mut k3, false, k, 3);
        stage(&mut tmp, &y, h, &k3);
        evaluator.rhs::<E, C>(rotors, law, t_next, &tmp, &mut k4, false, k, 4);
        let mut y1 = [[0.0; LANES]; 4];
        let sixth = h / 6.0;
        for ((o, y), (((k1, k2), k3), k4)) in
            y1.as_flattened_mut().iter_mut().zip(y.as_flattened()).zip(
                k1.as_flattened()
                    .iter()
                    .zip(k2.as_flattened())
                    .zip(k3.as_flattened())
                    .zip(k4.as_flattened()),
            )
        {
            *o = y + sixth * (k1 + 2.0 * (k2 + k3) + k4);
        }
        let mut infinite = [0u8; LANES];
        for row in &y1 {
            for l in 0..LANES {
                infinite[l] |= !row[l].is_finite() as u8;
            }
        }
        for l in LaneRotors::lanes_of(u64::from_ne_bytes(infinite)) {
            rotors.fail(l, SolveError::NonFinite { time: t_next });
        }
        let mut f1 = [[0.0; LANES]; 4];
        evaluator.rhs::<E, C>(rotors, law, t_next, &y1, &mut f1, true, k + 1, 1);
        emit(rotors, sink, k + 1, t_next, &y1, &f1, quiet_until);
        y = y1;
        k1 = f1;
    }
    y
}

/// # Safety
/// The CPU has what `E` is written for.
#[inline(always)]
unsafe fn rk4_law<E: Eval>(
    rotors: &mut LaneRotors,
    law: &LaneLaw,
    schedule: Schedule,
    sink: &mut dyn LaneSink,
) -> [PerLane; 4] {
    rk4_law_with::<E, _>(rotors, law, schedule, sink, &mut Plain)
}

/// [`rk4_law`] with `evaluator`.
///
/// # Safety
/// The CPU has what `E` and the evaluator are written for.
#[inline(always)]
pub(super) unsafe fn rk4_law_with<E: Eval, H: Evaluator>(
    rotors: &mut LaneRotors,
    law: &LaneLaw,
    schedule: Schedule,
    sink: &mut dyn LaneSink,
    evaluator: &mut H,
) -> [PerLane; 4] {
    match law {
        LaneLaw::Ky(c) => rk4_body::<E, _, _>(rotors, c, schedule, sink, evaluator),
        LaneLaw::Hertz(c) => rk4_body::<E, _, _>(rotors, c, schedule, sink, evaluator),
        LaneLaw::HertzSeries(c) => rk4_body::<E, _, _>(rotors, c, schedule, sink, evaluator),
    }
}

/// The kernel compiled for one target with one evaluator, to force a path (tests, benchmarks).
// No "+fma" in any target: Rust does not contract `a * b + c` on its own, and leaving the
// feature off keeps that true of every intrinsic the compiler might pick.
macro_rules! forced {
    ($name:ident, $target:literal, $eval:ty) => {
        #[cfg(target_arch = "x86_64")]
        #[multiversion::target($target)]
        unsafe fn $name(
            rotors: &mut LaneRotors,
            law: &LaneLaw,
            schedule: Schedule,
            sink: &mut dyn LaneSink,
        ) -> [PerLane; 4] {
            rk4_law::<$eval>(rotors, law, schedule, sink)
        }
    };
}
forced!(rk4_avx2, "x86_64+avx2", Avx);
forced!(rk4_avx512, "x86_64+avx512f+avx512vl+avx512dq", Avx512);

/// Runs the RK4 lanes on `isa` (which must be available, see [`Isa::is_available`]).
pub(crate) fn rk4(
    isa: Isa,
    rotors: &mut LaneRotors,
    law: &LaneLaw,
    schedule: Schedule,
    sink: &mut dyn LaneSink,
) -> [PerLane; 4] {
    assert!(isa.is_available(), "{isa:?} is not available on this CPU");
    match isa {
        // SAFETY: the CPU has AVX2 (checked).
        #[cfg(target_arch = "x86_64")]
        Isa::Auto if Isa::Avx2.is_available() => unsafe { rk4_avx2(rotors, law, schedule, sink) },
        // SAFETY: the portable loops need nothing.
        Isa::Auto | Isa::Baseline => unsafe { rk4_law::<Portable>(rotors, law, schedule, sink) },
        // SAFETY: the CPU has the features (checked above).
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { rk4_avx2(rotors, law, schedule, sink) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { rk4_avx512(rotors, law, schedule, sink) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => unreachable!("checked by is_available"),
    }
}
