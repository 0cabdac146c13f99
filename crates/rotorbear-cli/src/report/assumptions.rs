//! The report's section on the assumption study ([`rotorbear::study::assumptions`]): the
//! variants ranked, the variant × claim matrix, and why the best variant misses what it misses.

use rotorbear::study::assumptions::StudyRow;
use rotorbear::study::Claim;
use std::fmt::Write as _;

fn short(r: &StudyRow) -> String {
    let cage = if r.cage_kinematics == "pitch-diameter" {
        "γ=d/D"
    } else {
        "γ=0"
    };
    format!("{} c={} {cage}", r.deflection_sharing, r.damping)
}

/// The report section (Markdown) for the ranked rows, and the best variant's name.
pub(super) fn section(rows: &[StudyRow], best_claims: &[Claim]) -> String {
    let mut md = String::new();
    let Some(best) = rows.first() else {
        return md;
    };
    let _ = writeln!(
        md,
        "## Which unstated choices reproduce the paper: the assumption study\n"
    );
    let _ = writeln!(md, "A factorial over the choices the paper leaves open — deflection sharing (`split`: δ/2 on each of two identical contacts; `whole`: the whole δ on one contact, the paper's procedure read literally) × damping (0, 30, 100, 300 N·s/m) × cage kinematics (γ = d_b/d_m, or γ = 0 as the text says) — {} variants. Each recalibrates S_y with `calibrate` so that elastoplastic contact first appears at 1.46 kg (2500 rpm) before its claims are judged, with the same thresholds as above; none is tuned per variant. `f_x`, `f_y` are the linearised natural frequencies at 1.42 kg (`rotorbear modes`); the predicted critical speeds are where they meet 1X, the predicted resonance masses where they meet the ball-pass line at 2500 rpm. Every row is in `assumptions.csv`.\n", rows.len());
    let _ = writeln!(
        md,
        "**Best-matching variant: `{}`** — {} of {} claims agree, {} fragile (S_y = {:.2} MPa, f_x = {:.1} Hz, f_y = {:.1} Hz at 1.42 kg).\n",
        best.variant,
        best.agreed(),
        best.verdicts.len(),
        best.fragile(),
        best.yield_stress / 1e6,
        best.facts.f_142.0,
        best.facts.f_142.1
    );
    let _ = writeln!(md, "| rank | variant | S_y | claims agreed | f_x / f_y at 1.42 kg | critical speeds x / y (f = 1X) | resonance masses x / y (f = BPF) | note |\n| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (i, r) in rows.iter().enumerate() {
        // A missing crossing (none in the scanned range) prints as "none", without a unit.
        let or_none = |v: f64, digits: usize, unit: &str| {
            if v.is_finite() {
                format!("{v:.digits$} {unit}")
            } else {
                "none".to_string()
            }
        };
        let _ = writeln!(
            md,
            "| {} | `{}` | {:.2} MPa | {} of {} | {:.1} / {:.1} Hz | {} / {} | {} / {} | {} |",
            i + 1,
            r.variant,
            r.yield_stress / 1e6,
            r.agreed(),
            r.verdicts.len(),
            r.facts.f_142.0,
            r.facts.f_142.1,
            or_none(r.facts.critical_1x.0, 0, "rpm"),
            or_none(r.facts.critical_1x.1, 0, "rpm"),
            or_none(r.facts.resonance_bpf.0, 2, "kg"),
            or_none(r.facts.resonance_bpf.1, 2, "kg"),
            r.note
        );
    }
    let _ = writeln!(md, "\nCrossings are searched over 0–20 000 rpm and 0.2–2.5 kg (\"none\": the mode stays below the ball-pass line over the whole mass range). Paper: critical speeds 12 000 / 10 050 rpm at 1.42 kg (f_x = 200 Hz, f_y = 167.5 Hz if they are 1X resonances), resonance masses 1.66 / 0.92 kg at 2500 rpm.\n");
    let _ = writeln!(md, "### Variant × claim matrix (ranked, best first)\n");
    let mut head = String::from("| claim |");
    let mut rule = String::from("| --- |");
    for r in rows {
        let _ = write!(head, " {} |", short(r));
        rule.push_str(" --- |");
    }
    let _ = writeln!(md, "{head}\n{rule}");
    for (k, claim) in best.verdicts.iter().map(|v| &v.statement).enumerate() {
        let mut line = format!("| {claim} |");
        for r in rows {
            let v = r.verdicts.get(k).map_or("—", |c| c.status.label());
            let _ = write!(line, " {v} |");
        }
        let _ = writeln!(md, "{line}");
    }
    let _ = writeln!(
        md,
        "\n### What the best variant still misses, and what the numbers say\n"
    );
    for c in best_claims {
        if let Some(why) = super::why::why(c) {
            let _ = writeln!(
                md,
                "- {} (paper {}, found {}, {}): {why}",
                c.statement,
                c.paper,
                c.found,
                c.status.label()
            );
        }
    }
    md
}
