//! Criterion benchmarks of the hot path (issue 7): `cargo bench -p rotorbear --bench core`.
//!
//! - `contact/*`: one Komvopoulos–Ye evaluation per regime (a low-yield law reaches them all);
//! - `rhs/paper`: one right-hand side of the paper case in its loaded steady state;
//! - `simulate/paper-rk4-60000`: the paper case, 2 s at dt = 1/30000 (60 000 RK4 steps),
//!   summary only; `simulate/minimal-rk4-60000` the same model in the hand-written kernel of
//!   `minimal/kernel.rs`, so the general/minimal ratio is measured in one run;
//! - `simulate/paper-dopri5`: the same 2 s with DOPRI5 at rtol = 1e-8, atol = 1e-14 m,
//!   max step 1e-4 s (the case file's values), samples still on the 1/30000 grid;
//! - `sweep/mass-231`: the paper's mass sweep, M = 0.20..=2.50 kg step 0.01, 2 s each, end to
//!   end through `sweep::run` (simulation, every analysis including the Lyapunov exponent,
//!   tables and Parquet written to a temporary directory);
//! - `sweep/mass-231-simulate-only`: the same points as bare `simulate::run` calls in parallel,
//!   the floor the sweep machinery adds to.
//! - `ensemble/paper-8-lanes-rk4-60000`: eight paper-case masses (1.0..=2.4 kg) as one
//!   `ensemble::run` lane group on one thread, summary only; divide by 8 for the cost per
//!   trajectory (compare `simulate/paper-rk4-60000`). `-baseline`/`-avx2`/`-avx512` force the kernel
//!   onto those instruction sets.
//! - `ensemble/sweep-mass-64-point`: a 64-point mass sweep (1.0..=2.26 kg) through
//!   `sweep::run_in_memory` on a one-thread pool with every analysis but the Lyapunov exponent
//!   and the 0–1 test; divide by 64 for the cost per point. `-scalar` is the same sweep with
//!   the lanes off.
//! - `faults/*`: the shipped bearing-faults case with and without its five faults.
//! - `race-memory/*`: the paper case at M = 2.5 kg (elastoplastic contacts every ball pass),
//!   2 s, with `contact.race_memory` off and on (issue 13 asks for ≤ 1.5×).
//! - `orbit/*` (issue 33): the balanced paper rotor (e = 0, damping 0), 400 RK4 steps per ball
//!   passage: `period-4-deviations` one forcing period with four deviation vectors;
//!   `shoot-converged` shooting from the orbit (one flow and the multipliers) and
//!   `shoot-20nm-off` from 20 nm off it (its extra time over `shoot-converged`, divided by its
//!   extra iterations, is one Newton iteration; issue 33 asks ≤ 1.3× `period-4-deviations`);
//!   `continuation-200` a 200-point continuation over speed from 2000 rpm (≤ 10 s).
//! - `analysis/naff-12s`: the fundamental-frequency analysis (NAFF of x and y, their window
//!   halves, the decomposition) of the steady window 6–12 s of a 12 s paper-case run at
//!   1.48 kg, undamped; `analysis/simulate-12s` that run's simulation (summary only), so the
//!   ratio (issue 31 asks for ≤ 0.3) is measured in one run.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rayon::prelude::*;
use rotorbear::case::Case;
use rotorbear::contact::{ContactLaw, KomvopoulosYe};
use rotorbear::model::RotorBearing;
use rotorbear::simulate::{self, Recorder};
use rotorbear::solver::OdeSystem;
use std::hint::black_box;
use std::time::Duration;

#[path = "minimal/kernel.rs"]
#[allow(dead_code)]
mod kernel;

fn paper() -> Case {
    Case::builtin("paper-6804").expect("built-in case")
}

fn summary_only(case: &Case) -> simulate::RunReport {
    let mut nothing = Recorder::new(f64::INFINITY, 1);
    simulate::run(case, &mut nothing).expect("the paper case runs")
}

fn contact(c: &mut Criterion) {
    // S_y = 1 MPa puts Q = 1.78, 21 and 400 all below δ = R (as in the law's own tests).
    let law = KomvopoulosYe::new(1e-3, 3e9, 1e6, 2.9);
    let mut g = c.benchmark_group("contact");
    for (name, q) in [
        ("elastic", 1.0),
        ("elastoplastic-small", 5.0),
        ("elastoplastic-medium", 100.0),
        ("elastoplastic-large", 1000.0),
    ] {
        let delta = law.interference_at_q(q);
        g.bench_function(name, |b| b.iter(|| law.evaluate(black_box(delta))));
    }
    g.finish();
}

fn rhs(c: &mut Criterion) {
    let case = paper();
    // A loaded state: the end of a 0.5 s run (several balls in contact).
    let mut short = case.clone();
    short.set("simulation.duration", "0.5").unwrap();
    let y = summary_only(&short).final_state;
    let mut model = RotorBearing::from_case(&case).unwrap();
    let h = case.solver.dt;
    model.set_time_grid(0.0, 0.5 * h);
    let mut k = 0u64;
    c.bench_function("rhs/paper", |b| {
        b.iter(|| {
            // advance on the half-step grid, as inside RK4, so the phase clock does its work
            k += 1;
            let mut f = [0.0; 4];
            model
                .rhs(black_box(k as f64 * 0.5 * h), black_box(&y), &mut f)
                .unwrap();
            f
        })
    });
}

fn simulation(c: &mut Criterion) {
    let case = paper();
    let steps = summary_only(&case).solver.steps;
    assert_eq!(steps, 60_000);
    let p = kernel::Params::paper(case.rotor.mass);
    let minimal = kernel::Kernel::new(p);
    let (y0, h) = (case.simulation.initial_state, case.solver.dt);

    let mut g = c.benchmark_group("simulate");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    g.bench_function("paper-rk4-60000", |b| {
        b.iter(|| summary_only(black_box(&case)))
    });
    // contact.unloading (per-ball unloading history, issue 13) against the same run without it
    let mut unloading = case.clone();
    unloading.set("contact.unloading", "true").unwrap();
    g.bench_function("paper-rk4-60000-unloading", |b| {
        b.iter(|| summary_only(black_box(&unloading)))
    });
    g.bench_function("minimal-rk4-60000", |b| {
        b.iter(|| minimal.run(black_box(y0), black_box(h), black_box(steps)))
    });
    let mut dopri = case.clone();
    dopri.set("solver.method", "dopri5").unwrap();
    let r = summary_only(&dopri);
    eprintln!(
        "paper-dopri5 (rtol {:e}, atol {:e}): {} steps, {} rejected, {} rhs",
        dopri.solver.tolerance,
        dopri.solver.absolute_tolerance,
        r.solver.steps,
        r.solver.rejected_steps,
        r.solver.rhs_evaluations
    );
    g.bench_function("paper-dopri5", |b| {
        b.iter(|| summary_only(black_box(&dopri)))
    });
    g.finish();
}

fn sweep(c: &mut Criterion) {
    let base = paper();
    let cases: Vec<Case> = (20..=250)
        .map(|k| {
            let mut case = base.clone();
            case.set("rotor.mass", &format!("{}", k as f64 / 100.0))
                .unwrap();
            case
        })
        .collect();
    assert_eq!(cases.len(), 231);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    let spec =
        rotorbear::sweep::SweepSpec::one_axis(base.clone(), "rotor.mass=0.2:2.5:0.01").unwrap();
    assert_eq!(spec.grid.len(), 231);
    let scratch =
        std::env::temp_dir().join(format!("rotorbear-bench-sweep-{}", std::process::id()));
    g.bench_function("mass-231", |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_dir_all(&scratch);
            },
            |()| rotorbear::sweep::run(&spec, &scratch, &Default::default(), &|_, _| {}).unwrap(),
            BatchSize::PerIteration,
        )
    });
    let _ = std::fs::remove_dir_all(&scratch);
    g.bench_function("mass-231-simulate-only", |b| {
        b.iter_batched(
            || (),
            |()| {
                cases
                    .par_iter()
                    .map(|case| summary_only(case).steady.x_pp)
                    .collect::<Vec<f64>>()
            },
            BatchSize::PerIteration,
        )
    });
    g.finish();
}

fn ensemble(c: &mut Criterion) {
    use rotorbear::ensemble::{self, Isa};
    let cases: Vec<Case> = (0..8)
        .map(|k| {
            let mut case = paper();
            case.set("rotor.mass", &format!("{}", 1.0 + 0.2 * k as f64))
                .unwrap();
            case
        })
        .collect();
    let run = |isa: Isa| {
        let mut nothing: Vec<Recorder> = cases
            .iter()
            .map(|_| Recorder::new(f64::INFINITY, 1))
            .collect();
        let mut runs = ensemble::Run::each(&cases, &mut nothing);
        ensemble::run_on(isa, &mut runs)
            .into_iter()
            .map(|r| r.unwrap().final_state[0])
            .sum::<f64>()
    };
    let mut g = c.benchmark_group("ensemble");
    g.sample_size(10);
    for (name, isa) in [
        ("paper-8-lanes-rk4-60000", Isa::Auto),
        ("paper-8-lanes-rk4-60000-avx2", Isa::Avx2),
        ("paper-8-lanes-rk4-60000-avx512", Isa::Avx512),
        ("paper-8-lanes-rk4-60000-baseline", Isa::Baseline),
    ] {
        if isa.is_available() {
            g.bench_function(name, |b| b.iter(|| run(black_box(isa))));
        }
    }
    let mut base = paper();
    base.set("analysis.lyapunov", "false").unwrap();
    base.set("analysis.zero_one", "false").unwrap();
    let spec =
        rotorbear::sweep::SweepSpec::one_axis(base.clone(), "rotor.mass=1.0:2.26:0.02").unwrap();
    assert_eq!(spec.grid.len(), 64);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for (name, lanes) in [
        ("sweep-mass-64-point", true),
        ("sweep-mass-64-point-scalar", false),
    ] {
        g.bench_function(name, |b| {
            rotorbear::sweep::set_lanes_enabled(lanes);
            b.iter(|| {
                one.install(|| rotorbear::sweep::memory::run_in_memory(&spec, &|_, _| {}).unwrap())
            })
        });
    }
    rotorbear::sweep::set_lanes_enabled(true);
    g.finish();
}

/// Issue 14: `cases/bearing-faults-6804.toml` (three defects, two waviness orders) against the
/// same case without its faults, 2 s at dt = 1/30000 each; the issue asks for ≤ 1.3×.
fn faults(c: &mut Criterion) {
    let text = include_str!("../../../cases/bearing-faults-6804.toml");
    let mut faulty = Case::from_toml(text, "bearing-faults-6804").unwrap();
    faulty.set("simulation.duration", "2").unwrap();
    let mut clean = faulty.clone();
    clean.bearing.defects.clear();
    clean.bearing.waviness.clear();
    summary_only_group(
        c,
        "faults",
        [
            ("defect-free-rk4-60000", &clean),
            ("three-defects-two-waviness-rk4-60000", &faulty),
        ],
    );
}

/// Issue 13: the paper case at 2.5 kg (its balls yield the races on every pass, so the races
/// dent) with race memory off and on, 2 s at dt = 1/30000 each; the issue asks for ≤ 1.5×.
fn race_memory(c: &mut Criterion) {
    let mut off = paper();
    off.set("rotor.mass", "2.5").unwrap();
    let mut on = off.clone();
    on.set("contact.race_memory", "true").unwrap();
    summary_only_group(
        c,
        "race-memory",
        [("off-m2.5-rk4-60000", &off), ("on-m2.5-rk4-60000", &on)],
    );
}

/// The benchmark group `group` of summary-only runs of the named cases, 10 samples over 8 s
/// each.
fn summary_only_group(c: &mut Criterion, group: &str, runs: [(&str, &Case); 2]) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for (name, case) in runs {
        g.bench_function(name, |b| b.iter(|| summary_only(black_box(case))));
    }
    g.finish();
}

/// The shooting benchmarks of issue 33 (see the module docs; `examples/orbit_cost.rs` times
/// the same calls outside criterion).
fn orbit(c: &mut Criterion) {
    use rotorbear::orbit::summary::{static_state, STATE_SCALE};
    use rotorbear::orbit::{
        continue_orbit, monodromy, shoot, ContinuationSettings, RotorFamily, ShootingSettings,
    };
    let mut case = paper();
    case.set("rotor.unbalance_eccentricity", "0").unwrap();
    let family = RotorFamily::fixed(&case).unwrap();
    let mut shooting = ShootingSettings::new(400);
    shooting.scale = STATE_SCALE;
    shooting.tolerance = 1e-9;
    let orbit = shoot(&family, 0.0, static_state(&case), &shooting).unwrap();
    let mut off = orbit.state;
    off[0] += 2e-8;
    off[2] -= 2e-8;
    let mut g = c.benchmark_group("orbit");
    g.bench_function("period-4-deviations", |b| {
        b.iter(|| monodromy(&family, 0.0, black_box(orbit.state), &shooting).unwrap())
    });
    g.bench_function("shoot-converged", |b| {
        b.iter(|| shoot(&family, 0.0, black_box(orbit.state), &shooting).unwrap())
    });
    g.bench_function("shoot-20nm-off", |b| {
        b.iter(|| shoot(&family, 0.0, black_box(off), &shooting).unwrap())
    });
    let along = RotorFamily::along(&case, "speed.rpm", 2000.0).unwrap();
    let mut settings = ContinuationSettings::new(2000.0, 3000.0).with_parameter_scale(3000.0);
    settings.max_step /= 25.0;
    settings.initial_step = settings.max_step;
    settings.max_points = 200;
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.bench_function("continuation-200", |b| {
        b.iter(|| continue_orbit(&along, static_state(&case), &shooting, &settings))
    });
    g.finish();
}

fn frequencies(c: &mut Criterion) {
    use rotorbear::analysis::frequencies_report::{analyze_frequencies, FrequencySettings};
    let mut case = paper();
    case.set("rotor.mass", "1.48").unwrap();
    case.set("simulation.duration", "12").unwrap();
    let mut window = Recorder::new(6.0, 1);
    simulate::run(&case, &mut window).expect("the paper case runs");
    let x: Vec<f64> = window.samples.iter().map(|s| s.state[0]).collect();
    let y: Vec<f64> = window.samples.iter().map(|s| s.state[2]).collect();
    let k = rotorbear::bearing::Kinematics::new(&case.bearing, case.speed.rpm);
    let settings = FrequencySettings {
        forcing: vec![
            ("1X".into(), k.shaft_frequency()),
            ("BPF".into(), k.ball_pass_frequency()),
        ],
        lines: case.analysis.frequency_lines,
    };
    let mut g = c.benchmark_group("analysis");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("naff-12s", |b| {
        b.iter(|| analyze_frequencies(black_box(&x), &y, case.solver.dt, &settings, None))
    });
    g.bench_function("simulate-12s", |b| {
        b.iter(|| summary_only(black_box(&case)))
    });
    g.finish();
}

criterion_group!(
    benches,
    contact,
    rhs,
    simulation,
    sweep,
    ensemble,
    faults,
    race_memory,
    orbit,
    frequencies
);
criterion_main!(benches);
