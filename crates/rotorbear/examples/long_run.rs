//! One summary-only run of the paper case, for timing and peak-memory measurements.
//!
//! ```text
//! cargo run --release -p rotorbear --example long_run -- [DURATION_S] [rk4|dopri5] [REPEATS]
//! ```
//! Prints one JSON line per repeat: wall seconds, ns per RK4 step, final state.

use rotorbear::{case::Case, simulate};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let duration = args.first().map_or("100", String::as_str);
    let method = args.get(1).map_or("rk4", String::as_str);
    let repeats: u32 = args.get(2).map_or(Ok(1), |s| s.parse())?;
    let mut case = Case::builtin("paper-6804")?;
    case.set("simulation.duration", duration)?;
    case.set("solver.method", method)?;
    for _ in 0..repeats {
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        let start = Instant::now();
        let report = simulate::run(&case, &mut nothing)?;
        let wall = start.elapsed().as_secs_f64();
        let s = report.final_state;
        println!(
            "{{\"method\":\"{method}\",\"duration_s\":{duration},\"wall_s\":{wall:.6},\"steps\":{},\"rejected\":{},\"rhs_evaluations\":{},\"ns_per_step\":{:.2},\"final_state\":[{:e},{:e},{:e},{:e}]}}",
            report.solver.steps,
            report.solver.rejected_steps,
            report.solver.rhs_evaluations,
            wall * 1e9 / report.solver.steps.max(1) as f64,
            s[0], s[1], s[2], s[3]
        );
    }
    Ok(())
}
