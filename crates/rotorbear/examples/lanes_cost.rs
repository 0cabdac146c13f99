//! Eight paper-case masses (FIRST, FIRST + STEP, …; default 1.0..=2.4 kg), summary only, on the scalar path or in one ensemble
//! lane group: for instruction counts (callgrind counts are independent of the machine's load).
//!
//! ```text
//! cargo build --profile bench -p rotorbear --example lanes_cost
//! valgrind --tool=callgrind target/release/examples/lanes_cost scalar|auto|avx2|baseline [DURATION_S] [FIRST STEP]
//! ```
//! Prints the sum of the final x (m), so the work cannot be optimised away.

use rotorbear::ensemble::{self, Isa};
use rotorbear::{case::Case, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map_or("auto", String::as_str);
    let duration = args.get(1).map_or("2", String::as_str);
    let first: f64 = args.get(2).map_or(Ok(1.0), |s| s.parse())?;
    let step: f64 = args.get(3).map_or(Ok(0.2), |s| s.parse())?;
    let cases: Vec<Case> = (0..8)
        .map(|k| {
            let mut case = Case::builtin("paper-6804")?;
            case.set("simulation.duration", duration)?;
            case.set("rotor.mass", &format!("{}", first + step * k as f64))?;
            Ok(case)
        })
        .collect::<Result<_, rotorbear::Error>>()?;
    let mut nothing: Vec<simulate::Recorder> = cases
        .iter()
        .map(|_| simulate::Recorder::new(f64::INFINITY, 1))
        .collect();
    let isa = match mode {
        "scalar" => None,
        "auto" => Some(Isa::Auto),
        "avx2" => Some(Isa::Avx2),
        "avx512" => Some(Isa::Avx512),
        "baseline" => Some(Isa::Baseline),
        other => {
            return Err(
                format!("mode `{other}`: expected scalar, auto, avx512, avx2 or baseline").into(),
            )
        }
    };
    if let Some(isa) = isa.filter(|i| !i.is_available()) {
        return Err(format!("{isa:?} is not available on this CPU").into());
    }
    let reports: Vec<simulate::RunReport> = match isa {
        None => cases
            .iter()
            .zip(nothing.iter_mut())
            .map(|(c, o)| simulate::run(c, o))
            .collect::<Result<_, _>>()?,
        Some(isa) => {
            let mut runs = ensemble::Run::each(&cases, &mut nothing);
            ensemble::run_on(isa, &mut runs)
                .into_iter()
                .collect::<Result<_, _>>()?
        }
    };
    let sum: f64 = reports.iter().map(|r| r.final_state[0]).sum();
    println!("{sum:e}");
    Ok(())
}
