//! Cost of the 0–1 test and of a whole sweep-point analysis at high shaft speed (issue 15),
//! made for instruction counts under callgrind.
//!
//! ```text
//! cargo build --release -p rotorbear --example zero_one_cost
//! valgrind --tool=callgrind --toggle-collect='zero_one_cost::measured_*' \
//!     target/release/examples/zero_one_cost [REVOLUTIONS] [RPM]
//! ```
//! Simulates the paper case at RPM (default 20 000) with a steady window of REVOLUTIONS shaft
//! revolutions (default 333, a 1 s window at 20 000 rpm), then runs, each in its own
//! `measured_*` function: the analysis a sweep point runs with the 0–1 test but no exponent
//! (`measured_analysis`), the 0–1 test alone on x at the points of the run's first section
//! (`measured_zero_one_section`) and on a logistic-map (r = 4) series of the same length
//! (`measured_zero_one_logistic`). Prints the section lengths, the 0–1 test's N and K, and the
//! wall time of each (meaningless under callgrind: read its instruction counts). The two
//! `measured_zero_one_*` functions are the same code, which the release build folds into one
//! symbol: callgrind then reports both calls under `measured_zero_one_section`.

use rotorbear::analysis::zero_one::{zero_one_test, ZeroOne, ZeroOneSettings};
use rotorbear::{analysis, case::Case, simulate};
use std::time::Instant;

#[inline(never)]
fn measured_analysis(
    case: &Case,
    samples: &[simulate::StoredSample],
) -> Result<analysis::AnalysisReport, rotorbear::Error> {
    analysis::analyze_without_envelope(case, samples)
}

#[inline(never)]
fn measured_zero_one_section(phi: &[f64]) -> Result<ZeroOne, rotorbear::Error> {
    zero_one_test(phi, ZeroOneSettings::default())
}

#[inline(never)]
fn measured_zero_one_logistic(phi: &[f64]) -> Result<ZeroOne, rotorbear::Error> {
    zero_one_test(phi, ZeroOneSettings::default())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let revolutions: f64 = args.first().map_or(Ok(333.0), |s| s.parse())?;
    let rpm: f64 = args.get(1).map_or(Ok(20_000.0), |s| s.parse())?;
    let mut case = Case::builtin("paper-6804")?;
    case.set("speed.rpm", &format!("{rpm}"))?;
    // a 0.5 s transient before the window
    let window_s = revolutions * 60.0 / rpm;
    case.set("simulation.duration", &format!("{}", window_s + 0.5))?;
    case.set("analysis.steady_revolutions", &format!("{revolutions}"))?;
    case.analysis.lyapunov = false;
    case.analysis.zero_one = true;
    let mut rec = simulate::Recorder::new(analysis::window_start(&case), 1);
    simulate::run(&case, &mut rec)?;

    let start = Instant::now();
    let report = measured_analysis(&case, &rec.samples)?;
    let analysis_s = start.elapsed().as_secs_f64();
    let sections: Vec<String> = report
        .sections
        .iter()
        .map(|s| format!("\"{}\":{}", s.clock, s.points.len()))
        .collect();

    let phi: Vec<f64> = report.sections[0]
        .points
        .iter()
        .map(|p| p.state[0])
        .collect();
    let start = Instant::now();
    let z_section = measured_zero_one_section(&phi)?;
    let section_s = start.elapsed().as_secs_f64();

    let mut x = 0.3141_f64;
    let logistic: Vec<f64> = (0..phi.len())
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .collect();
    let start = Instant::now();
    let z_logistic = measured_zero_one_logistic(&logistic)?;
    let logistic_s = start.elapsed().as_secs_f64();

    println!(
        "{{\"rpm\":{rpm},\"revolutions\":{revolutions},\"sections\":{{{}}},\"analysis_zero_one\":{},\"analysis_s\":{analysis_s:.6},\"section_n\":{},\"section_k\":{},\"section_s\":{section_s:.6},\"logistic_k\":{},\"logistic_s\":{logistic_s:.6}}}",
        sections.join(","),
        report
            .zero_one
            .as_ref()
            .map_or("null".to_string(), |z| format!("{{\"n\":{},\"k\":{}}}", z.points, z.k)),
        z_section.points,
        z_section.k,
        z_logistic.k,
    );
    Ok(())
}
