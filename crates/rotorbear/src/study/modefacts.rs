//! What the linearised modes of a variant predict: the natural frequencies at the paper's
//! masses, the critical speeds (f = 1X) and the resonance masses (f = BPF) — the linear-mode
//! facts the resonance and critical-speed claims are compared with.

use crate::case::Case;
use crate::modes;
use crate::Result;

/// What the linearised modes of a variant predict.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ModeFacts {
    /// f_x, f_y at 1.42 kg (Hz).
    pub f_142: (f64, f64),
    /// f_x at 1.66 kg and f_y at 0.92 kg (Hz): the paper's resonance masses.
    pub f_paper_masses: (f64, f64),
    /// Ball-pass frequency at 2500 rpm (Hz).
    pub bpf: f64,
    /// f = 1X crossings at 1.42 kg (rpm; NaN: none in 0–20 000 rpm).
    pub critical_1x: (f64, f64),
    /// f = BPF crossings at 2500 rpm (kg; NaN: none in 0.2–2.5 kg).
    pub resonance_bpf: (f64, f64),
}

/// The linearised modes' predictions for `case` (its mass and speed replaced).
pub fn mode_facts(case: &Case) -> Result<ModeFacts> {
    let positions = 8;
    let mut at = case.clone();
    at.set("rotor.mass", "1.42")?;
    at.set("speed.rpm", "2500")?;
    let m142 = modes::linear_modes(&at, positions)?;
    let speeds: Vec<f64> = (0..=200).map(|i| i as f64 * 100.0).collect();
    // Modes do not depend on speed here; the scan still evaluates every speed, so a model
    // that one day makes them depend on it is predicted right.
    let speed_scan = modes::scan(&at, "speed.rpm", &speeds, positions)?;
    let speed_pred = modes::predictions("speed.rpm", &speeds, &speed_scan);
    let masses: Vec<f64> = (0..=230).map(|i| 0.2 + i as f64 * 0.01).collect();
    let mass_scan = modes::scan(&at, "rotor.mass", &masses, positions)?;
    let mass_pred = modes::predictions("rotor.mass", &masses, &mass_scan);
    let pick = |p: &[modes::Prediction], mode: &str, line: &str| {
        p.iter()
            .find(|q| q.mode == mode && q.line == line)
            .map(|q| q.parameter)
            .unwrap_or(f64::NAN)
    };
    let mut m = at.clone();
    m.set("rotor.mass", "1.66")?;
    let f166 = modes::linear_modes(&m, positions)?.natural_frequencies_hz.x;
    m.set("rotor.mass", "0.92")?;
    let f092 = modes::linear_modes(&m, positions)?.natural_frequencies_hz.y;
    Ok(ModeFacts {
        f_142: (m142.natural_frequencies_hz.x, m142.natural_frequencies_hz.y),
        f_paper_masses: (f166, f092),
        bpf: m142.ball_pass_frequency_hz,
        critical_1x: (pick(&speed_pred, "x", "1X"), pick(&speed_pred, "y", "1X")),
        resonance_bpf: (pick(&mass_pred, "x", "BPF"), pick(&mass_pred, "y", "BPF")),
    })
}
