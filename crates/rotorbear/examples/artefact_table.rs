//! The force-jump artefact table of one case (issue 31, item 2; `study::artefact`).
//!
//! ```text
//! cargo run --release -p rotorbear --example artefact_table -- [MASS_KG] [DURATION_S] [WIDTHS] [KEY=VALUE ...]
//! ```
//! The paper's case at MASS_KG (default 1.55, undamped, 2500 rpm), one run of DURATION_S
//! (default 12) to the steady window, then the two-trajectory exponent at the paper's step, the
//! tangent exponent with saltations and the two-trajectory exponents with the jumps blended
//! over WIDTHS (comma-separated, default 0.02,0.01,0.005). Further KEY=VALUE arguments override
//! case keys. Prints the table as JSON and the wall time.

use rotorbear::case::Case;
use rotorbear::study::artefact::{artefact_table, ArtefactSettings};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mass = args.first().map_or("1.55", String::as_str);
    let duration: f64 = args.get(1).map_or(Ok(12.0), |s| s.parse())?;
    let mut case = Case::builtin("paper-6804")?;
    case.set("rotor.mass", mass)?;
    for kv in args.iter().skip(3) {
        let (k, v) = kv.split_once('=').ok_or("KEY=VALUE")?;
        case.set(k, v)?;
    }
    let mut settings = ArtefactSettings::new(duration);
    if let Some(w) = args.get(2) {
        settings.widths = w.split(',').map(str::parse).collect::<Result<_, _>>()?;
    }
    let start = Instant::now();
    let table = artefact_table(&case, &settings)?;
    let wall = start.elapsed().as_secs_f64();
    println!("{}", serde_json::to_string_pretty(&table)?);
    eprintln!("wall {wall:.2} s");
    Ok(())
}
