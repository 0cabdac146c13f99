//! The cost of the shooting method on the balanced paper rotor (issue 33's benchmarks, timed
//! outside criterion on a release build):
//!
//! ```text
//! cargo build --release -p rotorbear --example orbit_cost
//! target/release/examples/orbit_cost [REPEATS]
//! ```
//!
//! 1. one forcing period (1/BPF, 400 RK4 steps) integrated with four deviation vectors
//!    ([`rotorbear::orbit::monodromy`]);
//! 2. one Newton iteration: (shoot from a state 20 nm off the orbit − shoot from the orbit
//!    itself) / the extra iterations taken (each iteration is a flow with four deviation
//!    vectors, a 4×4 solve and the residual; the converged call's flow and multipliers cancel);
//! 3. a 200-point pseudo-arclength continuation of the balanced paper rotor (damping 0, as the
//!    paper) over speed from 2000 rpm, max step 1/250 of 2000..3000 rpm, stopping at 200 points.
//!
//! Prints each time (best of REPEATS, default 5) and the ratio 2/1.

use rotorbear::case::Case;
use rotorbear::orbit::summary::{static_state, STATE_SCALE};
use rotorbear::orbit::{
    continue_orbit, monodromy, shoot, ContinuationSettings, RotorFamily, ShootingSettings, Stop,
};
use std::time::Instant;

fn best<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut out = None;
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.expect("at least one repeat"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats: usize = std::env::args().nth(1).map_or(Ok(5), |s| s.parse())?;
    let mut case = Case::builtin("paper-6804")?;
    case.set("rotor.unbalance_eccentricity", "0")?;
    let family = RotorFamily::fixed(&case)?;
    let mut shooting = ShootingSettings::new(400);
    shooting.scale = STATE_SCALE;
    shooting.tolerance = 1e-9;
    let orbit = shoot(&family, 0.0, static_state(&case), &shooting)?;
    let (t_flow, _) = best(repeats, || monodromy(&family, 0.0, orbit.state, &shooting));
    let (t_done, _) = best(repeats, || shoot(&family, 0.0, orbit.state, &shooting));
    let mut off = orbit.state;
    off[0] += 2e-8;
    off[2] -= 2e-8;
    let (t_newton, o) = best(repeats, || shoot(&family, 0.0, off, &shooting));
    let o = o?;
    let per_iteration = (t_newton - t_done) / o.iterations as f64;
    println!(
        "one period with 4 deviation vectors: {:.3} ms",
        t_flow * 1e3
    );
    println!(
        "one Newton iteration: {:.3} ms ({} iterations from 20 nm off; ratio {:.3})",
        per_iteration * 1e3,
        o.iterations,
        per_iteration / t_flow
    );
    let family = RotorFamily::along(&case, "speed.rpm", 2000.0)?;
    let mut settings = ContinuationSettings::new(2000.0, 3000.0).with_parameter_scale(3000.0);
    settings.max_step /= 25.0;
    settings.initial_step = settings.max_step;
    settings.max_points = 200;
    let (t_branch, branch) = best(repeats.min(3), || {
        continue_orbit(&family, static_state(&case), &shooting, &settings)
    });
    let last = branch.points.last().map_or(f64::NAN, |p| p.orbit.parameter);
    println!(
        "continuation: {} points to {last:.2} rpm in {t_branch:.3} s (stop: {})",
        branch.points.len(),
        match branch.stop {
            Stop::MaxPoints => "200 points".to_string(),
            other => format!("{other:?}"),
        }
    );
    Ok(())
}
