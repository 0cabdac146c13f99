//! The resonance curves a regime map over rotor mass and speed is read against: where the
//! linearised natural frequencies ([`crate::modes`]) meet the shaft (1X) and ball-pass (BPF)
//! excitations.
//!
//! The natural frequencies f_x(M), f_y(M) of this model do not depend on speed (see
//! [`crate::modes`]), and 1X = N/60, BPF = r·N/60 with the ball-pass ratio r, so each curve
//! is a speed per mass: `N = 60 f(M)` on `f = 1X`, `N = 60 f(M)/r` on `f = BPF`, one point per
//! mass value of the map.

use super::map::MapSpec;
use crate::modes;
use crate::Result;

/// One resonance curve in the map's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Resonance {
    /// The mode: `x` or `y`.
    pub mode: char,
    /// The excitation line: `1X` or `BPF`.
    pub line: &'static str,
    /// `f_x = 1X`, …
    pub label: String,
    /// Points `(a, b)` in the map's axis order, one per mass value.
    pub points: Vec<(f64, f64)>,
}

/// Cage positions the modes are averaged over (as `rotorbear modes` by default).
pub const MODE_POSITIONS: usize = 32;

/// The curves f_x = 1X, f_y = 1X, f_x = BPF, f_y = BPF of a map over `rotor.mass` and
/// `speed.rpm` (in either order); none for a map over other keys.
pub fn resonance_curves(spec: &MapSpec) -> Result<Vec<Resonance>> {
    let axes = &spec.sweep.grid.axes;
    let mass_first = match (axes[0].key.as_str(), axes[1].key.as_str()) {
        ("rotor.mass", "speed.rpm") => true,
        ("speed.rpm", "rotor.mass") => false,
        _ => return Ok(Vec::new()),
    };
    let masses = &axes[if mass_first { 0 } else { 1 }].values;
    let scan = modes::scan(&spec.sweep.case, "rotor.mass", masses, MODE_POSITIONS)?;
    let mut out = Vec::new();
    for line in ["1X", "BPF"] {
        for mode in ['x', 'y'] {
            let points = masses
                .iter()
                .zip(&scan)
                .map(|(&m, s)| {
                    let f = if mode == 'x' {
                        s.natural_frequencies_hz.x
                    } else {
                        s.natural_frequencies_hz.y
                    };
                    let rpm = if line == "1X" {
                        60.0 * f
                    } else {
                        60.0 * f / s.ball_pass_ratio
                    };
                    if mass_first {
                        (m, rpm)
                    } else {
                        (rpm, m)
                    }
                })
                .collect();
            out.push(Resonance {
                mode,
                line,
                label: format!("f_{mode} = {line}"),
                points,
            });
        }
    }
    Ok(out)
}
