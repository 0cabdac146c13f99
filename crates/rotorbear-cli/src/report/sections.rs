//! The report's figure sections (one per paper figure, the paper model and the damped model
//! side by side, the claims each figure supports linked both ways) and the links the claims
//! table gains to them.

use super::layout::{claim_id, figure_id, figures_of_claim, group_figures, FigureRow};
use rotorbear::study::Claim;
use std::fmt::Write as _;

/// The variants the figures are drawn for, in column order, with the words the report uses.
pub(crate) const COLUMNS: [(&str, &str); 2] = [("paper", "paper model"), ("damped", "damped")];

/// `table` (the claims section's Markdown) with each claim's row anchored (`claim-N`, N in
/// the order of `claims`) and its statement followed by links to the figures it is read
/// from. A row is found by its first cell, the claim's statement; other lines pass as they are.
pub(crate) fn link_claims(table: &str, claims: &[Claim]) -> String {
    let mut next = 0;
    let mut out = String::with_capacity(table.len() + 64 * claims.len());
    for line in table.lines() {
        let first = line
            .strip_prefix("| ")
            .and_then(|l| l.split(" | ").next())
            .map(str::trim);
        match (first, claims.get(next)) {
            (Some(cell), Some(c)) if cell == c.statement => {
                let figs: Vec<String> = figures_of_claim(&c.statement)
                    .into_iter()
                    .map(|n| format!("[Fig. {n}](#{})", figure_id(n)))
                    .collect();
                let see = if figs.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", figs.join(", "))
                };
                let rest = &line[2 + cell.len()..];
                let _ = writeln!(
                    out,
                    "| <a id=\"{}\"></a>{}{see}{rest}",
                    claim_id(next),
                    c.statement
                );
                next += 1;
            }
            _ => {
                let _ = writeln!(out, "{line}");
            }
        }
    }
    out
}

/// What the confidence of a motion cell means, written under the claims table.
pub(crate) fn confidence_legend(md: &mut String) {
    let _ = writeln!(
        md,
        "\n**Reading the motion rows.** Each cell is the class the classifier gave the detail run at that mass or speed, then in brackets its confidence, the methods that decided it and the checks. The classifier's own confidence is the share of its votes (SALI trend, the largest finite-time Lyapunov exponent and its convergence, the 0–1 test, the Poincaré section's shape, the spectrum's line power) cast for the winning class at that one run; the confidence shown is that share times the share of the point's checks (its parameter 0.2 % lower and higher, and a second initial state) that give the same class, so 1.00 says every method and every check agreed. A claim whose run and checks split on the paper's class is *fragile*: counted neither as agreeing nor as differing. 0.00 marks `undetermined` (no verdict). A claim agrees when the class is the paper's (quasiperiodic-n counted as quasi-periodic) at the point and at its checks.\n"
    );
}

/// The figure sections: one per paper figure with figures in `files`, in the paper's order,
/// then the figures beyond the paper. `claims` are the paper model's and the damped model's
/// judged claims (the order of the claims table).
pub(crate) fn figure_sections(md: &mut String, files: &[String], claims: [&[Claim]; 2]) {
    let variants = COLUMNS.map(|(v, _)| v);
    let (sections, beyond) = group_figures(files, &variants);
    for (fig, rows) in sections {
        let _ = writeln!(md, "\n## Fig. {} — {}\n", fig.number, fig.title);
        let _ = writeln!(md, "*{}*\n", fig.caption);
        claims_of_figure(md, fig.number, claims);
        for r in &rows {
            figure_row(md, r, claims, rows.len() > 1);
        }
    }
    if !beyond.is_empty() {
        let _ = writeln!(md, "\n## Beyond the paper\n");
        let _ = writeln!(
            md,
            "*Figures the paper does not have: other views of the same runs.*\n"
        );
        for r in &beyond {
            figure_row(md, r, claims, true);
        }
    }
}

/// The list of the claims read from Fig. `n`, each linked to its row of the claims table,
/// with what each variant found.
fn claims_of_figure(md: &mut String, n: u32, [paper, damped]: [&[Claim]; 2]) {
    let mut any = false;
    for (i, (p, d)) in paper.iter().zip(damped).enumerate() {
        if !figures_of_claim(&p.statement).contains(&n) || p.statement.starts_with("motion at ") {
            continue;
        }
        if !any {
            let _ = writeln!(md, "Claims read from this figure:\n");
            any = true;
        }
        let _ = writeln!(md, "- {}", claim_line(i, p, d));
    }
    if any {
        let _ = writeln!(md);
    }
}

/// One claim as a line: linked statement, the paper's value, each variant's finding and
/// verdict.
fn claim_line(i: usize, p: &Claim, d: &Claim) -> String {
    let v = |c: &Claim| if c.agrees { "agrees" } else { "differs" };
    format!(
        "[{}](#{}): paper {}; {} {} ({}); {} {} ({})",
        p.statement,
        claim_id(i),
        p.paper,
        COLUMNS[0].1,
        p.found,
        v(p),
        COLUMNS[1].1,
        d.found,
        v(d)
    )
}

/// One row of a section: its label (and the motion claim of its run, when there is one),
/// then the variants' figures on one line (side by side).
fn figure_row(md: &mut String, r: &FigureRow, [paper, damped]: [&[Claim]; 2], labelled: bool) {
    let label = r.label();
    // the motion claim of this run: `motion at 1.46 kg, 2500 rpm` for `…-1.46kg`
    let run = r.stem.rsplit('-').next().unwrap_or("");
    let motion = run
        .strip_suffix("kg")
        .map(|m| format!("motion at {m} kg, 2500 rpm"))
        .or_else(|| {
            run.strip_suffix("rpm")
                .map(|n| format!("motion at {n} rpm, 1.42 kg"))
        })
        .filter(|_| r.stem.contains("-panel-"));
    let claim = motion.and_then(|s| paper.iter().position(|c| c.statement == s));
    match (&label, claim) {
        (Some(l), Some(i)) if labelled => {
            let _ = writeln!(md, "**{l}** — {}\n", claim_line(i, &paper[i], &damped[i]));
        }
        (Some(l), _) if labelled => {
            let _ = writeln!(md, "**{l}**\n");
        }
        _ => {}
    }
    let what = label.map(|l| format!(", {l}")).unwrap_or_default();
    let imgs: Vec<String> = r
        .files
        .iter()
        .zip(COLUMNS)
        .filter_map(|(f, (_, name))| f.as_ref().map(|f| format!("![{name}{what}](figures/{f})")))
        .collect();
    let _ = writeln!(md, "{}\n", imgs.join(" "));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(statement: &str, agrees: bool) -> Claim {
        Claim::new(statement, "p", "f".into(), agrees)
    }

    #[test]
    fn claims_rows_gain_an_anchor_and_their_figures() {
        let claims = [
            claim("critical speed, x (peak)", true),
            claim("motion at 1.46 kg, 2500 rpm", false),
        ];
        let table = "| claim | paper | a |\n| --- | --- | --- |\n| critical speed, x (peak) | 12 000 rpm | x |\n| motion at 1.46 kg, 2500 rpm | chaotic | y |\n";
        let t = link_claims(table, &claims);
        assert!(t.contains("| <a id=\"claim-1\"></a>critical speed, x (peak) ([Fig. 11](#fig-11)) | 12 000 rpm | x |"), "{t}");
        assert!(t.contains("| <a id=\"claim-2\"></a>motion at 1.46 kg, 2500 rpm ([Fig. 8](#fig-8)) | chaotic | y |"), "{t}");
        assert!(t.starts_with("| claim | paper | a |\n| --- |"), "{t}");
    }

    #[test]
    fn a_section_shows_both_variants_side_by_side_and_links_back_to_its_claims() {
        let files: Vec<String> = [
            "fig08-panel-mass-1.46kg-paper.png",
            "fig08-panel-mass-1.46kg-damped.png",
            "fig08-panel-mass-1.47kg-paper.png",
            "fig08-panel-mass-1.47kg-damped.png",
        ]
        .map(String::from)
        .to_vec();
        let paper = [
            claim("chaotic window 1.48–1.62 kg", false),
            claim("motion at 1.46 kg, 2500 rpm", true),
        ];
        let damped = [
            claim("chaotic window 1.48–1.62 kg", false),
            claim("motion at 1.46 kg, 2500 rpm", false),
        ];
        let mut md = String::new();
        figure_sections(&mut md, &files, [&paper, &damped]);
        assert!(md.contains("## Fig. 8 — "), "{md}");
        assert!(
            md.contains("- [chaotic window 1.48–1.62 kg](#claim-1): paper p;"),
            "{md}"
        );
        assert!(md.contains("**M = 1.46 kg** — [motion at 1.46 kg, 2500 rpm](#claim-2): paper p; paper model f (agrees); damped f (differs)"), "{md}");
        assert!(md.contains("![paper model, M = 1.46 kg](figures/fig08-panel-mass-1.46kg-paper.png) ![damped, M = 1.46 kg](figures/fig08-panel-mass-1.46kg-damped.png)\n"), "{md}");
        assert!(md.contains("**M = 1.47 kg**\n"), "{md}");
    }
}
