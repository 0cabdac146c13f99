//! The documentation of every case key: its unit, meaning and rule, in one table.
//!
//! [`KEYS`] is the one source of what a key means: `rotorbear keys` prints it with a case's
//! values, and the README's table of case keys is its Markdown rendering
//! ([`markdown_table`]; a CLI test compares the two). The tests of this module check that it
//! lists exactly the keys [`Case::set`] accepts, and that each key's `probe` — a value that
//! breaks its rule — is refused by [`Case::set`] or [`Case::validate`] with the key named, so
//! the rules written here are the rules enforced.

use super::overrides::dotted_keys;
use super::speed::OPTIONAL_SPEED_KEYS;
use super::Case;

/// The documentation of one dotted case key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyDoc {
    /// The dotted key, e.g. `rotor.mass`.
    pub key: &'static str,
    /// Its unit (`kg`, `m`, `rpm`, …), `1` for a dimensionless number, `—` for text, flags
    /// and counts.
    pub unit: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// What a value must satisfy (with the rules that join it to other keys).
    pub rule: &'static str,
    /// A value (TOML text) that breaks the rule in a case where the key is set, or None where
    /// the rule only binds in combination with other keys; the tests check it is refused.
    pub probe: Option<&'static str>,
}

const fn k(
    key: &'static str,
    unit: &'static str,
    meaning: &'static str,
    rule: &'static str,
    probe: Option<&'static str>,
) -> KeyDoc {
    KeyDoc {
        key,
        unit,
        meaning,
        rule,
        probe,
    }
}

const POS: &str = "a finite number > 0";
const NON_NEG: &str = "a finite number ≥ 0";
const BAD_DEFECT: &str =
    r#"[{race = "outer", angle = 0.0, width = -1.0, depth = 0.0, profile = "rectangular"}]"#;
const BAD_WAVINESS: &str =
    r#"[{race = "inner", order = 0, amplitude = 0.0, phase = 0.0, angle = 0.0}]"#;

/// Every key of a case file, in the order of the file's sections.
#[rustfmt::skip]
pub const KEYS: &[KeyDoc] = &[
    k("name", "—", "short name, used in reports and figure titles", "text", Some("1")),
    k("description", "—", "one-line description", "text (may be left out)", Some("1")),
    k("bearing.designation", "—", "bearing designation, e.g. `6804`", "text (may be left out)", Some("1")),
    k("bearing.ball_count", "—", "number of balls n", "a whole number ≥ 3; the balls must fit around the pitch circle: d_m sin(π/n) > d_b", Some("2")),
    k("bearing.ball_diameter", "m", "ball diameter d_b", POS, Some("0")),
    k("bearing.pitch_diameter", "m", "pitch diameter d_m", POS, Some("0")),
    k("bearing.bore_diameter", "m", "bore (inner race) diameter D_i", "> 0 and below the inner groove bottom d_m − d_b", Some("0")),
    k("bearing.outer_diameter", "m", "outer race diameter D_o", "> 0 and beyond the outer groove bottom d_m + d_b", Some("0")),
    k("bearing.inner_land_diameter", "m", "inner raceway (land) diameter d_i of Table 1", "between the inner groove bottom d_m − d_b and d_m", Some("0")),
    k("bearing.outer_land_diameter", "m", "outer raceway (land) diameter d_o of Table 1", "between d_m and the outer groove bottom d_m + d_b", Some("0")),
    k("bearing.inner_groove_radius", "m", "inner groove radius r_i", "larger than the ball radius d_b/2", Some("1e-4")),
    k("bearing.outer_groove_radius", "m", "outer groove radius r_o", "larger than the ball radius d_b/2", Some("1e-4")),
    k("bearing.width", "m", "bearing width w", POS, Some("0")),
    k("bearing.contact_angle", "rad", "contact angle α", "≥ 0 and below π/2 (may be left out: 0)", Some("2.0")),
    k("bearing.clearance", "m", "radial clearance: a ball carries load only where x cos θ + y sin θ exceeds it", "≥ 0 and below the ball radius (may be left out: 0)", Some("-1e-6")),
    k("bearing.cage_kinematics", "—", "cage speed of Eq. 13: `pitch-diameter` (γ = d_b cos α / d_m) or `gamma-zero` (γ = 0, the paper's text)", "`pitch-diameter` or `gamma-zero` (may be left out: `pitch-diameter`)", Some("\"x\"")),
    k("bearing.defects", "—", "localized defects `[[bearing.defects]]`: `race` (`outer`, `inner`, `ball`), `angle` (rad), `width` (m), `depth` (m), `profile` (`rectangular`, `half-sine`); see \"Bearing faults\"", "width in (0, d_b], depth in [0, d_b/2), a finite angle; not with contact.unloading, contact.race_memory or a speed ramp (may be left out: none)", Some(BAD_DEFECT)),
    k("bearing.waviness", "—", "waviness harmonics `[[bearing.waviness]]`: `race`, `order` (lobes), `amplitude` (m), `phase` (rad), `angle` (rad, a ball's); see \"Bearing faults\"", "order in 1 … 1000, amplitude in [0, d_b/20), finite phase and angle; not with contact.unloading, contact.race_memory or a speed ramp (may be left out: none)", Some(BAD_WAVINESS)),
    k("materials.ball.youngs_modulus", "Pa", "Young's modulus E_1 of the balls", POS, Some("0")),
    k("materials.ball.poisson_ratio", "1", "Poisson's ratio ν_1 of the balls", "in [0, 0.5)", Some("0.5")),
    k("materials.race.youngs_modulus", "Pa", "Young's modulus E_2 of the races", POS, Some("0")),
    k("materials.race.poisson_ratio", "1", "Poisson's ratio ν_2 of the races", "in [0, 0.5)", Some("0.5")),
    k("rotor.mass", "kg", "rotor mass M", POS, Some("0")),
    k("rotor.damping", "N·s/m", "viscous damping c, both axes", "≥ 0 (may be left out: 0)", Some("-1")),
    k("rotor.unbalance_eccentricity", "m", "unbalance eccentricity e_u", NON_NEG, Some("-1e-7")),
    k("rotor.gravity", "m/s²", "gravitational acceleration g along +x", "a finite number", Some("inf")),
    k("speed.rpm", "rpm", "shaft speed N; with `profile = \"ramp\"` the speed held after the ramp", "≥ 0; with a ramp equal to speed.rpm_end (or left out)", Some("-1")),
    k("speed.profile", "—", "`constant` or `ramp` (see \"Speed run-up and coast-down\")", "`constant` or `ramp` (may be left out: `constant`)", Some("\"x\"")),
    k("speed.rpm_start", "rpm", "ramp only: shaft speed at t = 0", "with a ramp: required, finite, ≥ 0; refused with a constant speed", Some("-1")),
    k("speed.rpm_end", "rpm", "ramp only: shaft speed at the end of the ramp, held after it", "with a ramp: required, finite, ≥ 0, not 0 when rpm_start is 0; refused with a constant speed", Some("-1")),
    k("speed.ramp_duration", "s", "ramp only: length of the linear speed change from t = 0", "with a ramp: > 0 and ≤ simulation.duration (may be left out: simulation.duration); refused with a constant speed", Some("-1")),
    k("contact.law", "—", "contact law: `komvopoulos-ye`, `hertz`, `kogut-etsion`, `jackson-green` or `thornton` (see \"Contact laws\")", "one of the five laws", Some("\"x\"")),
    k("contact.geometry", "—", "`sphere-on-flat` (R = ball radius) or `groove` (Harris curvature sums)", "`sphere-on-flat` or `groove`", Some("\"x\"")),
    k("contact.yield_stress", "Pa", "yield stress S_y of the race material", POS, Some("0")),
    k("contact.large_mean_pressure_ratio", "1", "mean pressure over S_y for Q > 400, where the paper states no law (2.9 = Eq. 9)", "> 0 (may be left out: 2.9)", Some("0")),
    k("contact.hardness_factor", "1", "H/S_y of `kogut-etsion` (Chang–Etsion–Bogy's H = 2.8 Y)", "> 0 (may be left out: 2.8)", Some("0")),
    k("contact.limiting_pressure_factor", "1", "p_y/S_y of `thornton` (Hertz peak pressure at first yield, 1.60 Y)", "> 0 (may be left out: 1.6)", Some("0")),
    k("contact.unloading", "—", "per-ball unloading along the law's unloading curve (hysteresis)", "true or false; true needs sphere-on-flat, `split` sharing, no race memory and no bearing faults (may be left out: false)", Some("1")),
    k("contact.race_memory", "—", "residual-depth profiles of both races, dented by plastic contacts (see \"Race memory\")", "true or false; true needs sphere-on-flat, `split` sharing, no unloading, no bearing faults and a constant speed (may be left out: false)", Some("1")),
    k("contact.race_cells", "—", "cells per race profile (3600 = 0.1° cells); used with race_memory only", "a whole number in 36 … 3 600 000 when race_memory is on (may be left out: 3600)", None),
    k("contact.deflection_sharing", "—", "how the ball's interference δ reaches the law: `split`, δ/2 on each of two identical sphere-on-flat contacts; `whole`, the whole δ on one contact", "`split` or `whole`; `whole` with sphere-on-flat only (may be left out: `split`)", Some("\"x\"")),
    k("contact.jump_width", "1", "width in Q over which the komvopoulos-ye law's force jumps at Q = 1.78, 21 and 400 are blended by the C¹ smoothstep u²(3 − 2u); 0 is the paper's law with its jumps; a run must resolve it (a step moving a ball's Q by more than w/2 in a blend region stops with an error)", "≥ 0 and below 2.781; > 0 with contact.law = \"komvopoulos-ye\" only (may be left out: 0)", Some("-1")),
    k("solver.method", "—", "`rk4` (fixed step, the paper's) or `dopri5` (adaptive Dormand–Prince 5(4))", "`rk4` or `dopri5`", Some("\"x\"")),
    k("solver.dt", "s", "RK4 step; adaptive: the output interval", "> 0, at most simulation.duration, at most 10¹⁰ steps", Some("0")),
    k("solver.tolerance", "1", "relative tolerance (adaptive only)", "> 0 and < 1 (may be left out: 1e-8)", Some("1")),
    k("solver.absolute_tolerance", "m, m/s", "absolute tolerance (adaptive only), in state units", "> 0 (may be left out: 1e-14)", Some("0")),
    k("solver.max_step", "s", "largest adaptive step", "> 0 (may be left out: 1e-4)", Some("0")),
    k("solver.max_steps", "—", "adaptive only: most steps (accepted, rejected, restarts at switches) one integration may take before it stops with an error naming the time and the step size", "a whole number ≥ 0; 0 = 100 × duration / solver.max_step, at least 10⁵ (may be left out: 0)", Some("-1")),
    k("simulation.duration", "s", "simulated time", POS, Some("0")),
    k("simulation.initial_state", "m, m/s", "initial state [x, ẋ, y, ẏ]", "four finite numbers", Some("[nan, 0.0, 0.0, 0.0]")),
    k("analysis.steady_fraction", "1", "share of the run, at its end, treated as steady", "in (0, 1] (may be left out: 0.5)", Some("0")),
    k("analysis.steady_revolutions", "rev", "shaft revolutions at the end of the run treated as steady; 0 uses steady_fraction", "≥ 0, not longer than the run (may be left out: 0)", Some("-1")),
    k("analysis.lyapunov", "—", "compute the largest Lyapunov exponent and, with `tangent`, the SALI/GALI indices (about three times the window's integration cost)", "true or false (may be left out: true)", Some("1")),
    k("analysis.lyapunov_method", "—", "`tangent` (variational equations with saltations; also SALI/GALI) or `two-trajectory` (Benettin's pair; always used with unloading, race memory or faults)", "`tangent` or `two-trajectory` (may be left out: `tangent`)", Some("\"x\"")),
    k("analysis.lyapunov_interval", "s", "renormalisation interval of the exponent, rounded to whole solver steps", "> 0 and at least solver.dt (may be left out: 1e-3)", Some("1e-9")),
    k("analysis.lyapunov_perturbation", "1", "initial separation of `two-trajectory`, relative to the attractor size", "in (0, 1) (may be left out: 1e-8)", Some("1")),
    k("analysis.zero_one", "—", "run the 0–1 test for chaos on the stroboscopic samples", "true or false (may be left out: true)", Some("1")),
    k("analysis.period_tolerance", "1", "period-n tolerance: rms distance of section points to their class, relative to the attractor size", "in (0, 1) (may be left out: 1e-3)", Some("0")),
    k("analysis.max_period", "—", "largest n tested for period-n", "a whole number in 1 … 64 (may be left out: 12)", Some("0")),
    k("analysis.line_threshold", "1", "spectral lines below this share of the largest are ignored", "in (0, 1) (may be left out: 1e-3)", Some("1")),
    k("analysis.envelope_band", "Hz", "envelope-spectrum pass band [low, high]; [0, 0] centres it on the contact resonance", "[0, 0], or 0 ≤ low < high ≤ the Nyquist frequency 1/(2 solver.dt) (may be left out: [0, 0])", Some("[5.0, 1.0]")),
    k("analysis.envelope", "—", "compute the envelope spectrum (four FFTs and a linearisation per run; the characteristic frequencies are reported either way)", "true or false (may be left out: true)", Some("1")),
    k("analysis.frequency_lines", "—", "lines per coordinate (x, y) of the fundamental-frequency analysis (NAFF): the strongest lines as integer combinations of 1X, BPF and the free frequencies, the torus dimension and the frequency diffusion; 0 skips it", "a whole number in 0 … 200 (may be left out: 30)", Some("201")),
];

/// The documentation of `key`, if it is a case key.
pub fn key_doc(key: &str) -> Option<&'static KeyDoc> {
    KEYS.iter().find(|d| d.key == key)
}

/// The keys [`Case::set`] accepts on `case`: its leaves (arrays such as `bearing.defects`
/// are one key) and the optional `speed.*` keys, whether the case sets them or not.
pub fn settable_keys(case: &Case) -> Vec<String> {
    let mut root = toml::Value::try_from(case).expect("a case serialises");
    super::overrides::with_unwritten_defaults(&mut root);
    let mut keys = dotted_keys(
        &root,
        &|v| v.as_table().map(|t| t.iter().collect()),
        &|_| true,
    );
    for (name, _) in OPTIONAL_SPEED_KEYS {
        let key = format!("speed.{name}");
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys
}

/// The value of `key` in `case` as TOML text, or None when the case leaves it out (an unset
/// ramp key, no defects).
pub fn value_text(case: &Case, key: &str) -> Option<String> {
    let mut root = toml::Value::try_from(case).expect("a case serialises");
    super::overrides::with_unwritten_defaults(&mut root);
    let mut node = &root;
    for part in key.split('.') {
        node = node.get(part)?;
    }
    Some(match node {
        toml::Value::Array(items) if items.iter().any(|v| v.is_table()) => {
            format!("{} entries", items.len())
        }
        v => v.to_string(),
    })
}

/// [`KEYS`] as a Markdown table with the values of `case` (the README's table of case keys,
/// with `paper-6804`).
pub fn markdown_table(case: &Case) -> String {
    let mut out = format!("| key | unit | meaning | rule | {} |\n", case.name);
    out.push_str("| --- | --- | --- | --- | --- |\n");
    for d in KEYS {
        let value = value_text(case, d.key).unwrap_or_else(|| "—".into());
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            d.key,
            d.unit,
            d.meaning,
            d.rule,
            value.replace('|', "\\|")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    fn cases() -> Vec<Case> {
        ["paper-6804", "run-up-6804", "bearing-faults-6804"]
            .iter()
            .map(|n| {
                let path = format!("{}/../../cases/{n}.toml", env!("CARGO_MANIFEST_DIR"));
                Case::load(&path).expect("a shipped case loads")
            })
            .collect()
    }

    #[test]
    fn every_settable_key_is_documented_and_every_documented_key_is_settable() {
        let documented: BTreeSet<&str> = KEYS.iter().map(|d| d.key).collect();
        assert_eq!(documented.len(), KEYS.len(), "a key is documented twice");
        let mut settable = BTreeSet::new();
        for case in cases() {
            for key in settable_keys(&case) {
                assert!(
                    documented.contains(key.as_str()),
                    "`{key}` ({}) is accepted by Case::set but not in case::keys::KEYS",
                    case.name
                );
                settable.insert(key);
            }
        }
        for d in KEYS {
            assert!(
                settable.contains(d.key),
                "`{}` is documented but no shipped case accepts it",
                d.key
            );
        }
        // and a key that is not in the table is refused
        let mut paper = Case::builtin("paper-6804").unwrap();
        assert!(paper.set("rotor.masss", "1").is_err());
    }

    #[test]
    fn every_probe_breaks_the_documented_rule_and_is_refused_naming_its_key() {
        let cases = cases();
        for d in KEYS {
            let Some(probe) = d.probe else { continue };
            let case = cases
                .iter()
                .find(|c| value_text(c, d.key).is_some())
                .expect("a shipped case sets every probed key");
            // the case's own value is accepted: the probe, not the key, is refused
            let mut fine = case.clone();
            let mut current = toml::Value::try_from(case).unwrap();
            super::super::overrides::with_unwritten_defaults(&mut current);
            let mut node = &current;
            for part in d.key.split('.') {
                node = &node[part];
            }
            fine.set(d.key, &node.to_string()).unwrap();
            fine.validate().unwrap();
            let mut c = case.clone();
            let err = c
                .set(d.key, probe)
                .and_then(|()| c.validate())
                .expect_err(&format!("`{} = {probe}` was accepted", d.key));
            assert!(
                err.to_string().contains(d.key),
                "`{} = {probe}`: the error does not name the key: {err}",
                d.key
            );
        }
    }

    #[test]
    fn the_markdown_table_has_one_row_per_key_with_the_case_values() {
        let paper = Case::builtin("paper-6804").unwrap();
        let table = markdown_table(&paper);
        assert_eq!(table.lines().count(), KEYS.len() + 2);
        assert!(table.contains("| `rotor.mass` | kg | rotor mass M | a finite number > 0 | 1.46 |"));
        assert!(table.contains("| `speed.rpm_start` | rpm |"));
        assert!(table
            .lines()
            .any(|l| l.starts_with("| `speed.rpm_start`") && l.ends_with("| — |")));
    }
}
