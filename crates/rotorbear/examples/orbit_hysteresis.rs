//! Hysteresis of the balanced paper rotor at the y-mode ball-pass resonance (damping
//! 20 N·s/m): the continued branch folds at two speeds, and brute-force runs stepped up and down
//! in speed, each started from the previous run's state at a whole number of forcing periods
//! (so that the forcing phase carries over), jump there.
//!
//! ```text
//! cargo build --release -p rotorbear --example orbit_hysteresis
//! target/release/examples/orbit_hysteresis [FROM TO STEP PERIODS]   # default 1380 1398 0.25 400
//! ```
//!
//! Prints the located folds, then per speed and direction the brute-force y peak-to-peak (over
//! the last period, 400 samples) and the branch's stable values there.

use rotorbear::case::Case;
use rotorbear::orbit::summary::{
    rotor_branch, static_state, summarise, RotorSettings, STATE_SCALE,
};
use rotorbear::orbit::{brute_force, PeriodicOrbit, RotorFamily, ShootingSettings};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse())
        .collect::<Result<_, _>>()?;
    let (from, to, step, periods) = match a.as_slice() {
        [f, t, s, p] => (*f, *t, *s, *p as u32),
        _ => (1380.0, 1398.0, 0.25, 400),
    };
    let mut case = Case::builtin("paper-6804")?;
    case.set("rotor.unbalance_eccentricity", "0")?;
    case.set("rotor.damping", "20")?;
    let branch = rotor_branch(
        &case,
        "speed.rpm",
        (1000.0, 2000.0),
        &RotorSettings::default(),
    )?;
    for (p, label) in &branch.points {
        if let Some(l) = label.filter(|l| l.label() == "fold") {
            println!(
                "{} at {:.4} rpm, y_pp {:.4} µm",
                l.label(),
                p.orbit.parameter,
                p.y_pp() * 1e6
            );
        }
    }
    let family = RotorFamily::along(&case, "speed.rpm", from)?;
    let mut shooting = ShootingSettings::new(400);
    shooting.scale = STATE_SCALE;
    let n = ((to - from) / step).round() as usize;
    let speeds: Vec<f64> = (0..=n).map(|k| from + step * k as f64).collect();
    for (direction, order) in [
        ("up", speeds.clone()),
        ("down", speeds.iter().rev().copied().collect()),
    ] {
        let mut x = static_state(&case);
        for (k, &rpm) in order.iter().enumerate() {
            let settle = if k == 0 { 4 * periods } else { periods };
            x = brute_force(&family, rpm, x, 400, settle)?;
            let period = rotorbear::orbit::forcing_period(&family.case_at(rpm)?)?;
            let probe = PeriodicOrbit {
                parameter: rpm,
                period,
                periods: 1,
                state: x,
                monodromy: [[0.0; 4]; 4],
                multipliers: Vec::new(),
                stable: false,
                iterations: 0,
                residual: 0.0,
            };
            let s = summarise(&family, probe, &shooting)?;
            let on_branch: Vec<String> = branch
                .points
                .windows(2)
                .filter(|w| (w[0].0.orbit.parameter - rpm) * (w[1].0.orbit.parameter - rpm) <= 0.0)
                .filter(|w| w[0].0.stable() && w[1].0.stable())
                .map(|w| {
                    let (p0, p1) = (w[0].0.orbit.parameter, w[1].0.orbit.parameter);
                    let f = (rpm - p0) / (p1 - p0);
                    format!(
                        "{:.4}",
                        (w[0].0.y_pp() + f * (w[1].0.y_pp() - w[0].0.y_pp())) * 1e6
                    )
                })
                .collect();
            println!(
                "{direction:>4} {rpm:8.2} rpm: brute force y_pp {:.4} µm; stable branch {}",
                s.y_pp() * 1e6,
                on_branch.join(", ")
            );
        }
    }
    Ok(())
}
