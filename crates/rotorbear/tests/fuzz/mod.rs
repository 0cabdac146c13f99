//! Fuzzing the inputs and the physics (issue 16). Counts come from the environment so that the
//! same tests are the long runs of docs/reliability.md:
//! `ROTORBEAR_FUZZ_CASES` (case files, default 1000) and `ROTORBEAR_FUZZ_PHYSICS`
//! (physical cases, default 60). Both are seeded: the same count gives the same cases.

pub mod cases;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use rotorbear::case::Case;
use rotorbear::test_problems::paper_6804_with;
use rotorbear::Error;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

fn count(var: &str, default: u32) -> u32 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn runner(cases: u32, seed: u8) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 32,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// CPU time (s) consumed so far by the thread whose CPU-time clock is `clock`.
fn thread_cpu_seconds(clock: libc::clockid_t) -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid out-pointer; a clock of a thread that has exited is refused
    // (EINVAL), not undefined.
    let rc = unsafe { libc::clock_gettime(clock, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64)
}

/// Runs `f` on its own thread; a hang is a failure, not a stuck test. The bound is on the
/// worker thread's own CPU time (`CLOCK_THREAD_CPUTIME_ID` via `pthread_getcpuclockid`), not
/// on wall time: a machine that is loaded (or a test process that is SIGSTOPped and resumed)
/// slows a case down without bringing it nearer the bound, while a loop that never ends burns
/// CPU and reaches it. The simulation and the analysis are single-threaded, so the worker's
/// clock counts all their work. A worker that blocks without using CPU (a deadlock) is caught
/// separately: no CPU at all over `STALL` of wall time during which this watcher itself kept
/// running (gaps between its polls longer than a few seconds, a stop or heavy starvation, are
/// not counted).
fn within<T: Send + 'static>(
    cpu_limit: Duration,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    use std::sync::mpsc::RecvTimeoutError;
    use std::time::Instant;
    const POLL: Duration = Duration::from_millis(200);
    const STALL: Duration = Duration::from_secs(600);
    let (tx, rx) = std::sync::mpsc::channel();
    let (clock_tx, clock_rx) = std::sync::mpsc::channel();
    let worker = std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            // the thread's own CPU clock, taken while it surely lives (glibc refuses the id of
            // a thread that has exited)
            let mut clock: libc::clockid_t = 0;
            // SAFETY: this thread's own pthread_t and a valid out-pointer.
            let rc = unsafe { libc::pthread_getcpuclockid(libc::pthread_self(), &mut clock) };
            let _ = clock_tx.send((rc == 0).then_some(clock));
            let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)));
        })
        .unwrap();
    let clock = clock_rx
        .recv()
        .expect("worker started")
        .expect("pthread_getcpuclockid of the worker");
    let (mut last_cpu, mut stalled) = (0.0f64, Duration::ZERO);
    let mut last_poll = Instant::now();
    let outcome = loop {
        match rx.recv_timeout(POLL) {
            Ok(v) => break Ok(v),
            Err(RecvTimeoutError::Disconnected) => break Err("worker vanished".to_string()),
            Err(RecvTimeoutError::Timeout) => {}
        }
        let now = Instant::now();
        let gap = now - last_poll;
        last_poll = now;
        let Some(cpu) = thread_cpu_seconds(clock) else {
            continue;
        };
        if cpu > cpu_limit.as_secs_f64() {
            break Err(format!(
                "no answer within {cpu_limit:?} of CPU time (hang; {:.1} s of CPU used)",
                cpu
            ));
        }
        if cpu > last_cpu {
            stalled = Duration::ZERO;
        } else if gap < Duration::from_secs(5) {
            stalled += gap;
            if stalled > STALL {
                break Err(format!(
                    "no CPU used for {STALL:?} while the process ran (blocked: deadlock?)"
                ));
            }
        }
        last_cpu = cpu;
    };
    match outcome {
        Ok(r) => {
            let _ = worker.join();
            match r {
                Ok(v) => Ok(v),
                Err(p) => Err(format!(
                    "panicked: {}",
                    p.downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default()
                )),
            }
        }
        // the hung worker is left running (detached); the test fails with the message
        Err(e) => Err(e),
    }
}

#[test]
fn within_fails_a_busy_hang_but_not_a_slow_or_idle_worker() {
    // a worker that waits (as a starved or stopped one does) longer than the CPU bound passes
    let v = within(Duration::from_millis(300), || {
        std::thread::sleep(Duration::from_millis(900));
        7
    });
    assert_eq!(v, Ok(7));
    // a worker that spins without end is stopped at the CPU bound, named a hang
    let started = std::time::Instant::now();
    let e = within(Duration::from_millis(300), || loop {
        std::hint::black_box(0u64);
    })
    .unwrap_err();
    assert!(e.contains("CPU time (hang"), "{e}");
    assert!(started.elapsed() < Duration::from_secs(120));
    // a panic is reported as one
    let p = within(Duration::from_secs(5), || -> u8 { panic!("boom") }).unwrap_err();
    assert!(p.contains("panicked: boom"), "{p}");
}

#[test]
fn case_files_never_panic_or_hang_and_refusals_name_a_key_or_a_place() {
    let n = count("ROTORBEAR_FUZZ_CASES", 1000);
    let dir = tempfile_dir("fuzz-cases");
    let (ok, refused) = (AtomicU64::new(0), AtomicU64::new(0));
    let path = dir.join("case.toml");
    let path_str = path.to_str().unwrap().to_string();
    runner(n, 16)
        .run(&cases::any_case(), |c| {
            std::fs::write(&path, &c.bytes).unwrap();
            let p = path_str.clone();
            let outcome = within(Duration::from_secs(60), move || {
                Case::load(&p).and_then(|case| case.validate().map(|()| case))
            })
            .map_err(|e| TestCaseError::fail(format!("{}: {e}", c.recipe)))?;
            match outcome {
                Ok(_) => {
                    ok.fetch_add(1, Ordering::Relaxed);
                }
                Err(e) => {
                    refused.fetch_add(1, Ordering::Relaxed);
                    prop_assert!(!c.valid, "{}: a valid case was refused: {e}", c.recipe);
                    prop_assert!(e.is_input_error(), "{}: not an input error: {e}", c.recipe);
                    let msg = e.to_string();
                    if let Error::InvalidCase { field, .. } = &e {
                        // a legal type with a value breaking a rule: the rule names its field
                        // (which may be another one, e.g. the bore for too large a ball)
                        prop_assert!(
                            cases::is_schema_field(field),
                            "{}: names `{field}`, not a key of the schema: {msg}",
                            c.recipe
                        );
                    } else if let Err(why) = cases::message_is_useful(&msg, &c) {
                        return Err(TestCaseError::fail(format!("{}: {why}: {msg}", c.recipe)));
                    }
                    prop_assert!(msg.len() < 4000, "{}: a {} B message", c.recipe, msg.len());
                }
            }
            Ok(())
        })
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "fuzzed case files: {n} generated, {} parsed and valid, {} refused with a message naming a key or a place",
        ok.load(Ordering::Relaxed),
        refused.load(Ordering::Relaxed)
    );
    assert!(ok.load(Ordering::Relaxed) > 0 && refused.load(Ordering::Relaxed) > 0);
}

fn tempfile_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("rotorbear-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Physical cases within the validated ranges, short runs (≈ 2000–4000 steps).
fn physical_case() -> impl Strategy<Value = (Case, String)> {
    let scale = |lo: f64, hi: f64| (0.0f64..1.0).prop_map(move |u| lo * (hi / lo).powf(u));
    (
        (scale(0.01, 20.0), 0.0f64..60000.0, scale(1e10, 4e11), scale(5e8, 4e11)),
        (scale(1e7, 5e9), 0.0f64..50e-6, 0.0f64..2000.0, 0.0f64..1e-4),
        (scale(1e-6, 2e-4), 2000u32..4000, 0u8..8, scale(1e-10, 1e-5)),
    )
        .prop_map(
            |((mass, rpm, e_ball, e_race), (sy, clearance, damping, ecc), (dt, steps, flags, tol))| {
                let mut c = Case::builtin("paper-6804").unwrap();
                let mut set = |k: &str, v: String| c.set(k, &v).unwrap();
                set("rotor.mass", format!("{mass:e}"));
                set("speed.rpm", format!("{rpm:e}"));
                set("materials.ball.youngs_modulus", format!("{e_ball:e}"));
                set("materials.race.youngs_modulus", format!("{e_race:e}"));
                set("contact.yield_stress", format!("{sy:e}"));
                set("bearing.clearance", format!("{clearance:e}"));
                set("rotor.damping", format!("{damping:e}"));
                set("rotor.unbalance_eccentricity", format!("{ecc:e}"));
                set("solver.dt", format!("{dt:e}"));
                set("simulation.duration", format!("{:e}", dt * steps as f64));
                // the Lyapunov estimate needs a few renormalisations in the window (a window
                // shorter than that is refused by the analysis: see docs/reliability.md)
                set("analysis.lyapunov_interval", format!("{:e}", (dt * steps as f64 / 40.0).max(dt)));
                if flags & 1 == 1 {
                    set("contact.law", "\"hertz\"".into());
                }
                if flags & 2 == 2 {
                    set("contact.geometry", "\"groove\"".into());
                }
                if flags & 4 == 4 {
                    // adaptive: dt is the output interval; keep the span short, the
                    // controller's own steps on stiff contacts are many
                    set("simulation.duration", format!("{:e}", 1e-6 * steps as f64));
                    set("solver.dt", "1e-6".into());
                    set("analysis.lyapunov_interval", format!("{:e}", 1e-6 * steps as f64 / 40.0));
                    set("solver.method", "\"dopri5\"".into());
                    set("solver.tolerance", format!("{tol:e}"));
                    set("solver.absolute_tolerance", format!("{:e}", tol * 1e-6));
                }
                let recipe = format!(
                    "M={mass:e} rpm={rpm:e} E={e_ball:e}/{e_race:e} Sy={sy:e} clearance={clearance:e} c={damping:e} e_u={ecc:e} dt={dt:e} steps={steps} flags={flags} tol={tol:e}"
                );
                (c, recipe)
            },
        )
}

/// Every float of a serialisable value (Options that are None are absent), with its path.
fn non_finite(v: &toml::Value, path: &str, out: &mut Vec<String>) {
    match v {
        toml::Value::Float(f) if !f.is_finite() => out.push(format!("{path} = {f}")),
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                non_finite(x, &format!("{path}[{i}]"), out);
            }
        }
        toml::Value::Table(t) => {
            for (k, x) in t {
                non_finite(x, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn physical_cases_finish_finite_everywhere_or_stop_with_a_typed_error() {
    let n = count("ROTORBEAR_FUZZ_PHYSICS", 60);
    // ROTORBEAR_FUZZ_PHYSICS_SKIP=k: generate but do not run cases 1..=k (to resume a long
    // run, or to rerun case #k+1 alone with ROTORBEAR_FUZZ_PHYSICS=k+1)
    let skip = count("ROTORBEAR_FUZZ_PHYSICS_SKIP", 0) as u64;
    // ROTORBEAR_FUZZ_PHYSICS_ONLY=groove-komvopoulos-ye: run only the cases of that contact
    // (the others are generated and skipped), to re-run the cases a change of the series
    // contact solve can affect
    let only_groove_ky = match std::env::var("ROTORBEAR_FUZZ_PHYSICS_ONLY") {
        Ok(v) if v == "groove-komvopoulos-ye" => true,
        Ok(v) => {
            panic!("ROTORBEAR_FUZZ_PHYSICS_ONLY = {v:?}: the one filter is groove-komvopoulos-ye")
        }
        Err(_) => false,
    };
    let skipped = AtomicU64::new(0);
    let tallies: std::sync::Mutex<std::collections::BTreeMap<String, u64>> = Default::default();
    let tried = AtomicU64::new(0);
    runner(n, 61)
        .run(&physical_case(), |(case, recipe)| {
            case.validate().map_err(|e| {
                TestCaseError::fail(format!("{recipe}: generator left the validated range: {e}"))
            })?;
            let c = case.clone();
            let k = tried.fetch_add(1, Ordering::Relaxed) + 1;
            let filtered_out = only_groove_ky
                && !(case.contact.geometry == rotorbear::case::ContactGeometry::Groove
                    && case.contact.law == rotorbear::case::ContactLawKind::KomvopoulosYe);
            if k <= skip || filtered_out {
                // generated (so the numbering and the cases after stay the same), not run
                skipped.fetch_add(1, Ordering::Relaxed);
                return Ok(());
            }
            let started = std::time::Instant::now();
            let outcome = within(Duration::from_secs(300), move || {
                let mut rec =
                    rotorbear::simulate::Recorder::new(rotorbear::analysis::window_start(&c), 1);
                rotorbear::simulate::run(&c, &mut rec).and_then(|report| {
                    let analysis = rotorbear::analysis::analyze(&c, &rec.samples)?;
                    Ok((report, analysis))
                })
            })
            .map_err(|e| TestCaseError::fail(format!("case #{k}: {recipe}: {e}")))?;
            if started.elapsed() > Duration::from_secs(5) {
                eprintln!(
                    "slow case #{k} ({:.1} s): {recipe}",
                    started.elapsed().as_secs_f64()
                );
            }
            let key = match outcome {
                Ok((report, analysis)) => {
                    let mut bad = Vec::new();
                    let r = toml::Value::try_from(&report)
                        .map_err(|e| TestCaseError::fail(format!("report: {e}")))?;
                    non_finite(&r, "run", &mut bad);
                    let a = toml::Value::try_from(&analysis)
                        .map_err(|e| TestCaseError::fail(format!("analysis: {e}")))?;
                    non_finite(&a, "analysis", &mut bad);
                    prop_assert!(
                        bad.is_empty(),
                        "{recipe}: non-finite outputs: {}",
                        bad.join(", ")
                    );
                    "finished, finite".to_string()
                }
                Err(Error::ContactOutOfRange {
                    time,
                    ball,
                    quantity,
                    value,
                    limit,
                    ..
                }) => {
                    prop_assert!(
                        time.is_finite()
                            && (0.0..=case.simulation.duration * (1.0 + 1e-9)).contains(&time),
                        "{recipe}: time {time}"
                    );
                    prop_assert!(
                        (1..=case.bearing.ball_count as usize).contains(&ball),
                        "{recipe}: ball {ball}"
                    );
                    prop_assert!(
                        !quantity.is_empty()
                            && limit.is_finite()
                            && (value > limit || value.is_nan()),
                        "{recipe}: {quantity} {value} vs {limit}"
                    );
                    format!("stopped: contact out of range ({quantity})")
                }
                Err(Error::Diverged { time }) => {
                    prop_assert!(time.is_finite(), "{recipe}: time {time}");
                    "stopped: diverged".into()
                }
                Err(Error::StepSizeUnderflow { time, step }) => {
                    prop_assert!(time.is_finite() && step.is_finite(), "{recipe}");
                    eprintln!("step size underflow, case #{k} at t = {time:e} s, step {step:e} s: {recipe}");
                    "stopped: step size underflow".into()
                }
                Err(Error::StepBudget { time, step, steps }) => {
                    prop_assert!(
                        time.is_finite()
                            && (0.0..=case.simulation.duration).contains(&time)
                            && step.is_finite()
                            && steps == case.step_budget(case.simulation.duration),
                        "{recipe}: {time} {step} {steps}"
                    );
                    eprintln!(
                        "step budget, case #{k} at t = {time:e} s, step {step:e} s: {recipe}"
                    );
                    "stopped: DOPRI5 step budget".into()
                }
                Err(e) => {
                    return Err(TestCaseError::fail(format!(
                        "{recipe}: untyped or unexpected error: {e}"
                    )))
                }
            };
            let mut t = tallies.lock().unwrap();
            *t.entry(key).or_default() += 1;
            if k.is_multiple_of(250) {
                // progress of a long run (proptest stops at the first failure)
                eprintln!("physical cases: {k} tried: {t:?}");
            }
            Ok(())
        })
        .unwrap();
    let t = tallies.into_inner().unwrap();
    eprintln!(
        "fuzzed physical cases: {n} generated, {} run: {t:?}",
        u64::from(n) - skipped.load(Ordering::Relaxed)
    );
    assert!(t.get("finished, finite").copied().unwrap_or(0) > 0, "{t:?}");
}

/// A sink that keeps nothing (the final state is the integrator's answer).
struct Discard;
impl<S: rotorbear::solver::OdeSystem<4>> rotorbear::solver::StepSink<4, S> for Discard {}

/// Physical case #113 of the long run (seed 61): groove geometry, Komvopoulos–Ye, DOPRI5. Its
/// inner contacts cross Q = 21, where Eq. 9's force is ≈ 4 % above Eq. 7's; the series solve
/// returned a force that flipped between the two sides of that jump with the last bits of δ,
/// and DOPRI5 stalled at t = 1.724 ms with steps of 2·10⁻¹¹ s (77 315 accepted and 18 546
/// rejected steps to get there) until the step budget stopped it.
fn groove_komvopoulos_ye_case_113() -> Case {
    paper_6804_with(&[
        ("rotor.mass", "1.0972755509203322"),
        ("speed.rpm", "3.0889441245495025e4"),
        ("materials.ball.youngs_modulus", "4.9201436796696815e10"),
        ("materials.race.youngs_modulus", "3.899871689412801e11"),
        ("contact.yield_stress", "1.6474853021897313e8"),
        ("bearing.clearance", "4.12279025261549e-5"),
        ("rotor.damping", "1.477446508368555e2"),
        ("rotor.unbalance_eccentricity", "4.6027619962437735e-5"),
        ("contact.geometry", "\"groove\""),
        ("solver.method", "\"dopri5\""),
        ("solver.dt", "1e-6"),
        ("simulation.duration", "2.081e-3"),
        ("solver.tolerance", "3.9123272033699837e-10"),
        ("solver.absolute_tolerance", "3.9123272033699837e-16"),
    ])
}

/// DOPRI5 with the tolerances and largest step of case `c` and its step budget for `t_end`.
fn case_dopri5(c: &Case, t_end: f64) -> rotorbear::solver::Dopri5 {
    let mut dopri = rotorbear::solver::Dopri5::new(
        c.solver.tolerance,
        c.solver.absolute_tolerance,
        c.solver.max_step,
    );
    dopri.max_steps = c.step_budget(t_end);
    dopri
}

#[test]
fn groove_komvopoulos_ye_case_113_reaches_the_end_and_agrees_with_fine_rk4() {
    use rotorbear::model::RotorBearing;
    use rotorbear::solver::{Integrator, Rk4};
    let c = groove_komvopoulos_ye_case_113();
    let t_end = c.simulation.duration;
    let y0 = c.simulation.initial_state;
    let mut model = RotorBearing::from_case(&c).unwrap();
    let mut dopri = case_dopri5(&c, t_end);
    let (y, stats) = dopri
        .integrate(&mut model, 0.0, y0, t_end, &mut Discard)
        .expect("DOPRI5 reaches the end");
    // Independent answer: RK4 at fixed steps, which needs no switch handling; two step sizes
    // bound its own error (fourth order between jumps, first order across each of the force's
    // jumps at Q = 1.78, which it steps over blindly).
    let rk4 = |dt: f64| {
        let mut m = RotorBearing::from_case(&c).unwrap();
        Rk4::new(dt)
            .integrate(&mut m, 0.0, y0, t_end, &mut Discard)
            .unwrap()
            .0
    };
    let (fine, finer) = (rk4(4e-9), rk4(2e-9));
    let dist = |a: &[f64; 4], b: &[f64; 4]| ((a[0] - b[0]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    let rk4_error = dist(&fine, &finer);
    let dopri_error = dist(&y, &finer);
    let scale = (finer[0].powi(2) + finer[2].powi(2)).sqrt();
    eprintln!(
        "case 113: DOPRI5 {} accepted, {} rejected, {} events; |x| = {scale:e} m, DOPRI5 − RK4(2 ns) = {dopri_error:e} m, RK4(4 ns) − RK4(2 ns) = {rk4_error:e} m",
        stats.steps, stats.rejected_steps, stats.events
    );
    // a bounded number of steps: before the fix 96 000 did not reach 1.73 ms
    assert!(stats.steps + stats.rejected_steps < 5_000, "{stats:?}");
    // the reference is converged far below the comparison (measured 5e-15 m at 2 ns vs 1 ns)
    assert!(
        rk4_error < 1e-10 * scale,
        "RK4 {rk4_error:e} m of {scale:e} m"
    );
    // DOPRI5 at rtol 3.9e-10 per step: the end state to 1e-8 relative (measured 6.6e-10)
    assert!(
        dopri_error < 1e-8 * scale,
        "{dopri_error:e} m of {scale:e} m"
    );
}

/// Physical case #1968 of the long run (seed 61), groove, Komvopoulos–Ye, DOPRI5: at Q = 400
/// both races reach their upward jumps at once, so the series force jumps at δ = s*_i + u*_o.
/// The first version of the fix also put a level where the outer race reaches u*, 360 ulps
/// below that jump, and DOPRI5 stopped there with a step-size underflow (2.7·10⁻¹⁷ s).
#[test]
fn groove_komvopoulos_ye_case_1968_has_separate_levels_and_reaches_the_end() {
    use rotorbear::model::RotorBearing;
    use rotorbear::solver::Integrator;
    let c = paper_6804_with(&[
        ("rotor.mass", "5.603900212274638e-1"),
        ("speed.rpm", "1.863827319719344e4"),
        ("materials.ball.youngs_modulus", "1.6848686780038306e11"),
        ("materials.race.youngs_modulus", "2.923475258275554e11"),
        ("contact.yield_stress", "2.3094548562281057e7"),
        ("bearing.clearance", "1.2137041997562672e-5"),
        ("rotor.damping", "4.1694935797428747e2"),
        ("rotor.unbalance_eccentricity", "8.903896777710922e-5"),
        ("contact.geometry", "\"groove\""),
        ("solver.method", "\"dopri5\""),
        ("solver.dt", "1e-6"),
        ("simulation.duration", "3.771e-3"),
        ("solver.tolerance", "8.285781089157472e-7"),
        ("solver.absolute_tolerance", "8.285781089157472e-13"),
    ]);
    let mut model = RotorBearing::from_case(&c).unwrap();
    let levels = model.switch_levels().to_vec();
    for pair in levels.windows(2) {
        assert!(
            pair[1] - pair[0] > 1e-9 * pair[1],
            "levels {} and {} nearly coincide: {levels:?}",
            pair[0],
            pair[1]
        );
    }
    let t_end = c.simulation.duration;
    let mut dopri = case_dopri5(&c, t_end);
    let (_, stats) = dopri
        .integrate(
            &mut model,
            0.0,
            c.simulation.initial_state,
            t_end,
            &mut Discard,
        )
        .expect("DOPRI5 reaches the end");
    assert!(stats.steps + stats.rejected_steps < 5_000, "{stats:?}");
}
