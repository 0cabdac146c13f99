//! DOPRI5 with and without switch location against RK4, on the damped paper case, all measured
//! against an RK4 reference at dt/8 (issue 15).
//!
//! ```text
//! cargo run --release -p rotorbear --example dopri_events -- [DAMPING] [DURATION_S] [TOL…]
//! ```
//!
//! Defaults: damping 100 N·s/m (the `damped` variant of `reproduce`), 2 s, tolerance 1e-8 (the
//! case file's absolute tolerance 1e-14 and max step 1e-4 s are kept). Every run samples the
//! state on the case's grid dt = 1/30000 s; the error of a run is the largest |Δx|, |Δy| over
//! all samples against the reference. RK4 runs at dt, dt/2 and dt/4 bracket the DOPRI5 errors,
//! so their right-hand-side counts can be compared at equal accuracy. Right-hand-side calls are
//! the integrator's own (DOPRI5's samples between steps add two each; not counted).

use rotorbear::case::Case;
use rotorbear::model::RotorBearing;
use rotorbear::solver::{Dopri5, Integrator, Rk4, Sampler, SolverStats};
use std::time::Instant;

enum Method {
    Rk4(u32),
    Dopri5 { tolerance: f64, switches: bool },
}

/// Positions (x, y) on the grid t = k·dt, and the integrator's statistics.
fn run(case: &Case, method: &Method) -> (Vec<[f64; 2]>, SolverStats, f64) {
    let dt = case.solver.dt;
    let mut model = RotorBearing::from_case(case).expect("valid case");
    let y0 = case.simulation.initial_state;
    let t_end = case.simulation.duration;
    let mut out = Vec::new();
    let mut sampler = Sampler::new(
        0.0,
        dt,
        |_: &RotorBearing, _, _, y: &[f64; 4], _: &[f64; 4]| {
            out.push([y[0], y[2]]);
            Ok(())
        },
    );
    let start = Instant::now();
    let stats = match method {
        Method::Rk4(sub) => {
            Rk4::new(dt / *sub as f64)
                .integrate(&mut model, 0.0, y0, t_end, &mut sampler)
                .expect("RK4 run")
                .1
        }
        Method::Dopri5 {
            tolerance,
            switches,
        } => {
            let mut d = Dopri5::new(
                *tolerance,
                case.solver.absolute_tolerance,
                case.solver.max_step,
            );
            d.locate_switches = *switches;
            d.integrate(&mut model, 0.0, y0, t_end, &mut sampler)
                .expect("DOPRI5 run")
                .1
        }
    };
    (out, stats, start.elapsed().as_secs_f64())
}

fn max_error(a: &[[f64; 2]], reference: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), reference.len(), "same sample grid");
    a.iter()
        .zip(reference)
        .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
        .fold(0.0, f64::max)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let damping = args.first().map_or("100", String::as_str);
    let duration = args.get(1).map_or("2", String::as_str);
    let tolerances: Vec<f64> = if args.len() > 2 {
        args[2..]
            .iter()
            .map(|s| s.parse())
            .collect::<Result<_, _>>()?
    } else {
        vec![1e-8]
    };
    let mut case = Case::builtin("paper-6804")?;
    case.set("rotor.damping", damping)?;
    case.set("simulation.duration", duration)?;
    let (reference, rs, _) = run(&case, &Method::Rk4(8));
    println!(
        "paper-6804, damping {damping} N·s/m, {duration} s, grid dt = {:e} s, reference RK4 dt/8: {} steps",
        case.solver.dt, rs.steps
    );
    println!("| run | accepted | rejected | rejected % | events | rhs calls | max position error (m) | wall (s) |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut methods: Vec<(String, Method)> = [1, 2, 4]
        .into_iter()
        .map(|k| {
            let name = if k == 1 {
                "RK4 dt".to_string()
            } else {
                format!("RK4 dt/{k}")
            };
            (name, Method::Rk4(k))
        })
        .collect();
    for &tolerance in &tolerances {
        for switches in [false, true] {
            let name = format!(
                "DOPRI5 rtol {tolerance:e}{}",
                if switches {
                    ", switches located"
                } else {
                    ", plain"
                }
            );
            methods.push((
                name,
                Method::Dopri5 {
                    tolerance,
                    switches,
                },
            ));
        }
    }
    for (name, method) in &methods {
        let (samples, s, wall) = run(&case, method);
        let total = s.steps + s.rejected_steps;
        println!(
            "| {name} | {} | {} | {:.2} | {} | {} | {:.3e} | {wall:.3} |",
            s.steps,
            s.rejected_steps,
            100.0 * s.rejected_steps as f64 / total.max(1) as f64,
            s.events,
            s.rhs_evaluations,
            max_error(&samples, &reference)
        );
    }
    Ok(())
}
