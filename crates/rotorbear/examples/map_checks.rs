//! The regime map's heavy checks against answers that do not come from the map:
//!
//! 1. the elastoplastic onset of a refined paper-case map at 5 speeds against an independent
//!    1-D bisection of the onset mass with `simulate` at each speed (within one grid step);
//! 2. the x peak-to-peak ridge of the damped variant (c = 100 N·s/m, full grid) against the
//!    f_x = 1X curve of `modes` (within two grid steps), at masses away from the
//!    elastoplastic region.
//!
//! ```text
//! cargo run --release -p rotorbear --example map_checks [OUT_DIR]
//! ```
//! Exits non-zero when a check fails.

use rotorbear::case::Case;
use rotorbear::simulate::{self, Recorder};
use rotorbear::sweep::map::{onset_indices, MapSpec};
use rotorbear::sweep::map_run::{read_map, run_map, MapRunOptions};
use std::path::PathBuf;

fn elastoplastic(case: &Case, mass: f64) -> Result<bool, rotorbear::Error> {
    let mut c = case.clone();
    c.set("rotor.mass", &format!("{mass:?}"))?;
    let mut nothing = Recorder::new(f64::INFINITY, 1);
    Ok(simulate::run(&c, &mut nothing)?
        .steady
        .max_elastoplastic_balls
        > 0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/map-checks".into()),
    );
    let _ = std::fs::remove_dir_all(&out);
    let started = std::time::Instant::now();
    let mut failed = 0;

    // 1. onset against bisection
    let case = Case::builtin("paper-6804")?;
    let speeds = "speed.rpm=1000,2500,5000,10000,15000";
    let spec = MapSpec::new(
        case.clone(),
        &["rotor.mass=1.0:2.0:0.01".into(), speeds.into()],
        true,
        Some(16),
        false,
    )?;
    let dir = out.join("onset");
    run_map(&spec, &dir, &MapRunOptions::default(), &|_, _| {})?;
    let (m, filled, _) = read_map(&dir)?;
    let s = m.summary.expect("complete");
    println!(
        "onset map {} cells, {} integrated ({:.1} %)",
        s.cells,
        s.integrated,
        100.0 * s.fraction_integrated
    );
    let masses = &spec.sweep.grid.axes[0].values;
    let rpms = &spec.sweep.grid.axes[1].values;
    for (j, onset) in onset_indices(&filled).into_iter().enumerate() {
        let mut c = case.clone();
        c.set("speed.rpm", &format!("{:?}", rpms[j]))?;
        // bisection on [1.0, 2.0] kg to 0.005 kg, assuming one onset in the bracket
        let (mut lo, mut hi) = (1.0, 2.0);
        if elastoplastic(&c, lo)? || !elastoplastic(&c, hi)? {
            println!(
                "{} rpm: the onset is not inside 1.0–2.0 kg; map says {:?}",
                rpms[j],
                onset.map(|i| masses[i])
            );
            continue;
        }
        while hi - lo > 0.005 {
            let mid = 0.5 * (lo + hi);
            if elastoplastic(&c, mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let map_onset = onset.map(|i| masses[i]).unwrap_or(f64::NAN);
        let ok = (map_onset - hi).abs() <= 0.01 + 0.005 + 1e-9;
        failed += usize::from(!ok);
        println!(
            "{:>6} rpm: map onset {map_onset:.2} kg, bisection {lo:.3}–{hi:.3} kg: {}",
            rpms[j],
            if ok { "ok" } else { "FAILED" }
        );
    }

    // 2. the damped ridge against f_x = 1X
    let mut damped = case.clone();
    damped.set("rotor.damping", "100")?;
    let spec = MapSpec::new(
        damped,
        &[
            "rotor.mass=0.4:1.0:0.1".into(),
            "speed.rpm=9000:20000:250".into(),
        ],
        false,
        None,
        false,
    )?;
    let dir = out.join("ridge");
    run_map(&spec, &dir, &MapRunOptions::default(), &|_, _| {})?;
    let (_, filled, _) = read_map(&dir)?;
    let curves = rotorbear::sweep::map_curves::resonance_curves(&spec)?;
    let fx = &curves[0];
    let rpms = &spec.sweep.grid.axes[1].values;
    let step = rpms[1] - rpms[0];
    for i in 0..filled.na {
        let row = &filled.x_pp[i * filled.nb..(i + 1) * filled.nb];
        let ep = (0..filled.nb).any(|j| filled.verdicts[i * filled.nb + j].elastoplastic);
        let best = (0..filled.nb)
            .max_by(|&a, &b| row[a].total_cmp(&row[b]))
            .expect("values");
        let (mass, predicted) = fx.points[i];
        let inside = predicted >= rpms[0] && predicted <= *rpms.last().expect("values");
        let ok = !inside || ep || (rpms[best] - predicted).abs() <= 2.0 * step;
        failed += usize::from(!ok);
        println!(
            "{mass:.1} kg: p-p ridge at {} rpm, 60·f_x = {predicted:.0} rpm{}: {}",
            rpms[best],
            if ep {
                " (elastoplastic: not checked)"
            } else {
                ""
            },
            if ok { "ok" } else { "FAILED" }
        );
    }
    println!("{:.1} s", started.elapsed().as_secs_f64());
    if failed > 0 {
        return Err(format!("{failed} checks failed").into());
    }
    Ok(())
}
