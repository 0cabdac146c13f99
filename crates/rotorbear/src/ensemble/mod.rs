//! Many runs of one case family integrated together in SIMD lanes.
//!
//! A sweep is hundreds of independent runs of the same equations. [`run`] advances up to
//! [`LANES`] of them at once: the state, the per-lane parameters (mass, damping, gravity,
//! unbalance, clearance, contact constants, speeds) and the per-ball contact state are stored
//! as structure of arrays, and the ball loop evaluates the contact for all lanes in vector
//! registers: written out in AVX intrinsics where the CPU has AVX2 (detected at run time) — the
//! elastic branch and the elastoplastic Komvopoulos–Ye regimes, Eqs. 7–10 —, else the elastic
//! branch in plain per-lane loops the compiler vectorises (the `multiversion` crate compiles
//! them for AVX-512 and the baseline; AVX-512 is used only when forced, it ran slower here).
//!
//! **Each lane computes exactly what the scalar path computes.** The lane arithmetic repeats
//! [`crate::model::RotorBearing`]'s right-hand side and the contact laws in the same order
//! (IEEE `+ − × ÷ √` round the same in a vector lane, and no multiply–add is fused); each lane
//! keeps the scalar [`crate::bearing::PhaseClock`] of its speeds; the Komvopoulos–Ye law's
//! logarithm is `libm::log` (FreeBSD's `e_log.c`), which the lanes repeat operation for
//! operation, not the platform's; and everything else off the elastic branch — interference
//! beyond the law's range, NaN, and the elastoplastic regimes on the AVX-512 and portable
//! forms — is evaluated, for the lanes that need it only, by the scalar law's own code (its
//! branches with the lane's Q where it has them, its whole evaluation otherwise). So a run's samples, report and error are the same bits whatever runs share its
//! lanes, and a sweep's tables the same bytes whatever the thread count, shard split or
//! grouping (tested against [`crate::simulate::run_model`] on every path this CPU has).
//!
//! A *family* ([`family`]) is what lanes must share: RK4 with the same `solver.dt` and
//! `simulation.duration`, the same number of balls, and one contact form with a lane
//! form — sphere-on-flat Komvopoulos–Ye or Hertz (split or whole deflection), or the groove
//! geometry with Hertz contacts. Everything else (DOPRI5, unloading histories, the other
//! elastoplastic laws, the groove geometry with an elastoplastic law, whose series split is an
//! iteration) runs on the scalar path; [`run`] routes each run by itself.
//!
//! ```
//! use rotorbear::{case::Case, ensemble, simulate};
//! let mut case = Case::builtin("paper-6804").unwrap();
//! case.set("simulation.duration", "0.02").unwrap();
//! let cases: Vec<Case> = [1.0, 1.5, 2.0]
//!     .iter()
//!     .map(|m| {
//!         let mut c = case.clone();
//!         c.set("rotor.mass", &m.to_string()).unwrap();
//!         c
//!     })
//!     .collect();
//! let mut nothing: Vec<simulate::Recorder> =
//!     cases.iter().map(|_| simulate::Recorder::new(f64::INFINITY, 1)).collect();
//! let mut runs: Vec<ensemble::Run> = cases
//!     .iter()
//!     .zip(nothing.iter_mut())
//!     .map(|(c, o)| ensemble::Run::new(c, o))
//!     .collect();
//! let reports = ensemble::run(&mut runs);
//! let scalar = simulate::run(&cases[2], &mut simulate::Recorder::new(f64::INFINITY, 1)).unwrap();
//! assert_eq!(reports[2].as_ref().unwrap().final_state, scalar.final_state);
//! ```

mod alignment_runs;
mod contact_forms;
mod kernel;
mod lane_contact;
#[cfg(target_arch = "x86_64")]
mod log;
#[cfg(target_arch = "x86_64")]
mod rhs_avx512;
mod rotor_rhs;
mod simd;
mod tangent;
#[cfg(test)]
mod tests;

pub(crate) use alignment_runs::alignment_all_kept;
pub use alignment_runs::analyze_all;
#[cfg(feature = "bench-internals")]
pub use kernel::Isa;
#[cfg(not(feature = "bench-internals"))]
use kernel::Isa;
pub(crate) use tangent::{alignment, KeptWindow, TangentRun};

use crate::case::{Case, SolverMethod};
use crate::model::{BallState, RotorBearing};
use crate::simulate::{self, Observer, RunReport, Sample, SteadyStats};
use crate::solver::SolverStats;
use crate::{Error, Result};
use rotor_rhs::LaneRotors;
use simd::PerLane;

/// Runs per lane group: eight `f64` lanes fill one AVX-512 register (two AVX2 registers).
pub const LANES: usize = 8;

/// What the runs sharing lanes have in common (see the module docs); two runs of equal
/// families can share lanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Family {
    step_bits: u64,
    duration_bits: u64,
    balls: usize,
    contact: u8,
}

/// The family of `case` (whose model is `model`), or None when it runs on the scalar path only.
pub fn family(case: &Case, model: &RotorBearing) -> Option<Family> {
    let (offsets, _, memory) = model.lane_parts();
    if case.solver.method != SolverMethod::Rk4 || memory {
        return None;
    }
    Some(Family {
        step_bits: case.solver.dt.to_bits(),
        duration_bits: case.simulation.duration.to_bits(),
        balls: offsets.len(),
        contact: contact_forms::contact_kind(&model.contact)?,
    })
}

/// The lane groups of runs with the lane keys `keys` (None: scalar only), in order: maximal
/// stretches of consecutive equal keys, at most [`LANES`] long; a run without a key, or alone
/// with its key, is a group of one.
pub(crate) fn lane_groups<K: PartialEq>(keys: &[Option<K>]) -> Vec<std::ops::Range<usize>> {
    let mut groups = Vec::new();
    let mut i = 0;
    while i < keys.len() {
        let mut end = i + 1;
        if keys[i].is_some() {
            while end < keys.len() && end - i < LANES && keys[end] == keys[i] {
                end += 1;
            }
        }
        groups.push(i..end);
        i = end;
    }
    groups
}

/// One run for [`run`]: what [`simulate::run_model`] takes.
pub struct Run<'a> {
    /// The case (validated by [`run`]).
    pub case: &'a Case,
    /// Initial state [x, ẋ, y, ẏ] (m, m/s).
    pub initial_state: [f64; 4],
    /// Receives every sample.
    pub observer: &'a mut dyn Observer,
}

impl<'a> Run<'a> {
    /// A run of `case` from its own initial state.
    pub fn new(case: &'a Case, observer: &'a mut dyn Observer) -> Self {
        Run {
            case,
            initial_state: case.simulation.initial_state,
            observer,
        }
    }

    /// One run per case, each from its own initial state and seen by the observer at its
    /// index.
    pub fn each<O: Observer>(
        cases: impl IntoIterator<Item = &'a Case>,
        observers: &'a mut [O],
    ) -> Vec<Run<'a>> {
        cases
            .into_iter()
            .zip(observers.iter_mut())
            .map(|(c, o)| Run::new(c, o))
            .collect()
    }
}

/// Runs every run of `runs`, consecutive runs of one [`family`] together in lanes (groups of
/// up to [`LANES`]), the rest one by one on the scalar path; result `i` is what
/// [`simulate::run_model`] returns for run `i`, bit for bit.
pub fn run(runs: &mut [Run<'_>]) -> Vec<Result<RunReport>> {
    run_all(Isa::Auto, runs, false).0
}

/// [`run`] with the lane kernel on the instruction set `isa` (tests and benchmarks compare
/// them; [`Isa::Auto`] is the fastest this CPU has). Panics if the CPU lacks `isa`. Only with
/// the `bench-internals` feature (the crate's benchmarks and examples) and in the crate's tests.
#[cfg(any(test, feature = "bench-internals"))]
pub fn run_on(isa: Isa, runs: &mut [Run<'_>]) -> Vec<Result<RunReport>> {
    run_all(isa, runs, false).0
}

/// [`run`], and for each run simulated in lanes whose analysis integrates the variational
/// equations (every run of its lane group does, from the same window step,
/// [`crate::analysis::tangent_first_step`]), what they need of its steady window, kept as the
/// lanes evaluate it ([`tangent::WindowStore`]): [`alignment_all_kept`] then
/// integrates only the deviation vectors. The reports are [`run`]'s, bit for bit.
pub(crate) fn run_keeping(
    runs: &mut [Run<'_>],
) -> (Vec<Result<RunReport>>, Vec<Option<KeptWindow>>) {
    run_all(Isa::Auto, runs, true)
}

fn run_all(
    isa: Isa,
    runs: &mut [Run<'_>],
    keep: bool,
) -> (Vec<Result<RunReport>>, Vec<Option<KeptWindow>>) {
    let mut models: Vec<Option<Result<RotorBearing>>> = runs
        .iter()
        .map(|r| Some(RotorBearing::from_case(r.case)))
        .collect();
    let families: Vec<Option<Family>> = runs
        .iter()
        .zip(&models)
        .map(|(r, m)| match m {
            Some(Ok(m)) => family(r.case, m),
            _ => None,
        })
        .collect();
    let mut out: Vec<Option<Result<RunReport>>> = (0..runs.len()).map(|_| None).collect();
    let mut kept: Vec<Option<KeptWindow>> = vec![None; runs.len()];
    for std::ops::Range { start: i, end } in lane_groups(&families) {
        if end - i == 1 {
            let r = &mut runs[i];
            out[i] = Some(match models[i].take().expect("each model is taken once") {
                Ok(mut model) => {
                    simulate::run_model(r.case, &mut model, r.initial_state, r.observer)
                }
                Err(e) => Err(e),
            });
        } else {
            let group: Vec<RotorBearing> = models[i..end]
                .iter_mut()
                .map(|m| match m.take() {
                    Some(Ok(m)) => m,
                    _ => unreachable!("runs with a family have a model"),
                })
                .collect();
            // the window the variational equations of every run start from, if they share one
            let window = keep
                .then(|| {
                    let first = crate::analysis::tangent_first_step(runs[i].case)?;
                    runs[i + 1..end]
                        .iter()
                        .all(|r| crate::analysis::tangent_first_step(r.case) == Some(first))
                        .then_some(first)
                })
                .flatten();
            let (reports, store) = run_group(isa, &mut runs[i..end], group, window);
            let store = store.map(std::rc::Rc::new);
            for (k, r) in reports.into_iter().enumerate() {
                if let Some(store) = &store {
                    kept[i + k] = r.is_ok().then(|| KeptWindow {
                        store: store.clone(),
                        lane: k,
                    });
                }
                out[i + k] = Some(r);
            }
        }
    }
    let out = out
        .into_iter()
        .map(|r| r.expect("every run has a result"))
        .collect();
    (out, kept)
}

/// The per-lane half of [`simulate::run_model`]'s sampler callback.
struct LaneState<'r, 'a> {
    run: &'r mut Run<'a>,
    steady: SteadyStats,
    max_q_overall: f64,
    /// Before this time (s) neither the steady statistics nor the observer use a sample.
    quiet_until: f64,
    /// Whether the observer reads the ball states (else `balls` stays empty).
    reads_balls: bool,
    balls: Vec<BallState>,
}

struct Sinks<'s, 'r, 'a>(&'s mut [LaneState<'r, 'a>]);

impl kernel::LaneSink for Sinks<'_, '_, '_> {
    fn sample(&mut self, rotors: &LaneRotors, lane: usize, at: kernel::LaneSample) -> Result<()> {
        let summary = at.summary;
        // lanes past the group are padding
        let Some(s) = self.0.get_mut(lane) else {
            return Ok(());
        };
        if s.reads_balls {
            rotors.balls_of(lane, &mut s.balls);
        }
        let sample = Sample {
            index: at.index,
            time: at.time,
            state: at.state,
            acceleration: at.acceleration,
            balls: &s.balls,
            summary,
        };
        s.max_q_overall = s.max_q_overall.max(summary.max_q);
        s.steady
            .observe_with(&sample, summary.elastoplastic_balls, summary.max_q);
        if crate::interrupt::is_requested() {
            return Err(Error::Interrupted);
        }
        s.run.observer.observe(&sample)
    }

    fn quiet_until(&self) -> f64 {
        self.0
            .iter()
            .map(|s| s.quiet_until)
            .fold(f64::INFINITY, f64::min)
    }

    fn quiet(&mut self, alive: u64, max_q: &PerLane) -> bool {
        // lanes past the group are padding
        let group = self.0.len();
        for l in LaneRotors::lanes_of(alive).take_while(|&l| l < group) {
            let s = &mut self.0[l];
            s.max_q_overall = s.max_q_overall.max(max_q[l]);
        }
        crate::interrupt::is_requested()
    }
}

/// 2 ≤ runs.len() ≤ LANES runs of one family, with their models; with `window` (a step),
/// what their variational equations need from that step on is kept where the lanes run on
/// AVX2 ([`tangent::WindowKeeper`]).
fn run_group(
    isa: Isa,
    runs: &mut [Run<'_>],
    models: Vec<RotorBearing>,
    window: Option<u64>,
) -> (Vec<Result<RunReport>>, Option<tangent::WindowStore>) {
    let k = runs.len();
    debug_assert!((2..=LANES).contains(&k));
    // padding lanes repeat the first run; their samples are dropped
    let padded: Vec<RotorBearing> = (0..LANES)
        .map(|l| models[if l < k { l } else { 0 }].clone())
        .collect();
    let mut rotors = LaneRotors::new(&padded);
    let law = contact_forms::lane_law(&rotors.contacts);
    let start = |l: usize| runs[if l < k { l } else { 0 }].initial_state;
    let mut y0 = [[0.0; LANES]; 4];
    for (l, s) in (0..LANES).map(start).enumerate() {
        for (row, v) in y0.iter_mut().zip(s) {
            row[l] = v;
        }
    }
    let case = runs[0].case;
    let (h, t_end) = (case.solver.dt, case.simulation.duration);
    let steps = (t_end / h).round().max(0.0) as u64;
    let mut states: Vec<LaneState> = runs
        .iter_mut()
        .map(|run| LaneState {
            steady: SteadyStats::new(simulate::steady_start(run.case)),
            max_q_overall: 0.0,
            quiet_until: simulate::steady_start(run.case).min(run.observer.ignores_before()),
            reads_balls: run.observer.reads_balls(),
            balls: Vec::with_capacity(rotors.offsets.len()),
            run,
        })
        .collect();
    let keeps = window.filter(|&first| {
        isa == Isa::Auto && Isa::Avx2.is_available() && tangent::WindowStore::fits(first, steps)
    });
    let schedule = kernel::Schedule {
        t0: 0.0,
        y0,
        h,
        steps,
    };
    let sinks = &mut Sinks(&mut states);
    let (y, store) = match keeps {
        #[cfg(target_arch = "x86_64")]
        Some(first) => {
            let store = tangent::WindowStore::new(first, steps, h, rotors.offsets.len());
            let mut keeper = tangent::WindowKeeper::new(store);
            // SAFETY: the CPU has AVX2 (checked).
            let y =
                unsafe { tangent::rk4_keeping(&mut rotors, &law, schedule, sinks, &mut keeper) };
            (y, Some(keeper.store))
        }
        _ => (kernel::rk4(isa, &mut rotors, &law, schedule, sinks), None),
    };
    let reports = states
        .into_iter()
        .enumerate()
        .map(|(l, mut s)| {
            let model = &models[l];
            if let Some(fault) = rotors.faults[l].take() {
                return Err(crate::simulate::solve_error(model, fault));
            }
            s.steady.finish();
            let kin = model.kinematics;
            Ok(RunReport {
                steady: s.steady,
                max_q_overall: s.max_q_overall,
                final_state: [y[0][l], y[1][l], y[2][l], y[3][l]],
                final_time: (t_end / h).round() * h,
                solver: SolverStats {
                    steps,
                    rejected_steps: 0,
                    rhs_evaluations: 1 + 4 * steps,
                    events: 0,
                },
                samples: steps + 1,
                shaft_frequency_hz: kin.shaft_frequency(),
                cage_frequency_hz: kin.cage_frequency(),
                ball_pass_frequency_hz: kin.ball_pass_frequency(),
                // (race memory runs on the scalar path, see `family`)
                race: None,
                race_profiles: None,
            })
        })
        .collect();
    (reports, store)
}
