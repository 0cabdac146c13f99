//! The report's opening: the summary box (the claim counts, the mass study's bifurcation
//! diagrams of both variants side by side, the finding) and the table of contents.

use super::layout::{figure_id, BEYOND_ID};
use super::sections::COLUMNS;
use super::Report;
use rotorbear::study::{Claim, Status};
use std::fmt::Write as _;

/// The claim counts of one column of the claims table.
pub(crate) struct Count {
    /// The column, e.g. `paper model (undamped)`.
    pub(crate) name: String,
    /// Claims that agree with the paper.
    pub(crate) agree: usize,
    /// Claims that differ.
    pub(crate) differ: usize,
    /// Claims whose verdict changes at a neighbouring grid point, when the claims say so.
    pub(crate) fragile: Option<usize>,
}

/// What the summary box shows.
pub(crate) struct Summary<'a> {
    /// The counts, one line per column of the claims table.
    pub(crate) counts: Vec<Count>,
    /// The mass study's bifurcation diagram of each variant (figure file names), in the
    /// counts' order; the box shows the ones drawn.
    pub(crate) diagrams: Vec<(&'a str, String)>,
    /// The one-paragraph finding (why the paper saw chaos), when the report has one.
    pub(crate) finding: Option<String>,
}

/// The summary box of `r`: the counts of each column of its claims table, the mass study's
/// bifurcation diagrams, the fragile counts and the finding paragraph ([`Report::finding`]).
pub(crate) fn of_report<'a>(r: &'a Report) -> Summary<'a> {
    let count = |name: String, claims: &[Claim]| Count {
        name,
        agree: claims.iter().filter(|c| c.status == Status::Agrees).count(),
        differ: claims
            .iter()
            .filter(|c| c.status == Status::Differs)
            .count(),
        fragile: Some(
            claims
                .iter()
                .filter(|c| c.status == Status::Fragile)
                .count(),
        ),
    };
    let mut counts = vec![
        count("paper model (undamped)".into(), &r.paper),
        count(format!("damped model ({} N·s/m)", r.damping), &r.damped),
    ];
    if let Some((name, c)) = &r.best {
        counts.push(count(
            format!("assumption study's best variant `{name}`"),
            c,
        ));
    }
    let diagrams = COLUMNS
        .iter()
        .filter_map(|(v, name)| {
            let f = format!("fig07-bifurcation-mass-{v}.png");
            r.figures.contains(&f).then_some((*name, f))
        })
        .collect();
    Summary {
        counts,
        diagrams,
        finding: r.finding(),
    }
}

/// The anchor of the summary box (the browser test looks for it).
pub(crate) const SUMMARY_ID: &str = "summary";

/// Writes the summary box.
pub(crate) fn summary(md: &mut String, s: &Summary) {
    let _ = writeln!(md, "<div id=\"{SUMMARY_ID}\" class=\"summary\">\n");
    if let Some(first) = s.counts.first() {
        // every claim is agreeing, differing or fragile
        let total = first.agree + first.differ + first.fragile.unwrap_or(0);
        let said: Vec<String> = s
            .counts
            .iter()
            .map(|c| {
                let fragile = match c.fragile {
                    Some(f) if f > 0 => format!(" ({f} fragile)"),
                    _ => String::new(),
                };
                format!("{} of {total} agree in the {}{fragile}", c.agree, c.name)
            })
            .collect();
        let _ = writeln!(
            md,
            "**Result.** Of the paper's {total} claims of Section 3, {}.\n",
            said.join(", ")
        );
        let fragile = s.counts.iter().any(|c| c.fragile.is_some());
        let _ = writeln!(
            md,
            "| claims | agree | differ |{}\n| --- | --- | --- |{}",
            if fragile { " fragile |" } else { "" },
            if fragile { " --- |" } else { "" }
        );
        for c in &s.counts {
            let f = match (fragile, c.fragile) {
                (false, _) => String::new(),
                (true, Some(n)) => format!(" {n} |"),
                (true, None) => " – |".into(),
            };
            let _ = writeln!(md, "| {} | {} | {} |{f}", c.name, c.agree, c.differ);
        }
        let _ = writeln!(md);
    }
    if !s.diagrams.is_empty() {
        let imgs: Vec<String> = s
            .diagrams
            .iter()
            .map(|(variant, f)| {
                format!("![{variant}: bifurcation diagram against rotor mass, 2500 rpm (Fig. 7)](figures/{f})")
            })
            .collect();
        let _ = writeln!(md, "{}\n", imgs.join(" "));
    }
    if let Some(f) = &s.finding {
        let _ = writeln!(md, "{}\n", f.trim());
    }
    let _ = writeln!(
        md,
        "The claims table says which figure each claim is read from; every figure of the paper has its section below, the paper model on the left and the damped model on the right ([Fig. 7](#{}) is the diagram above).\n",
        figure_id(7)
    );
    let _ = writeln!(md, "</div>\n");
}

/// The anchor of a heading of the report: `fig-N` for `Fig. N — …`, the figures beyond the
/// paper's own anchor, else its words in lower case joined by `-`.
pub(crate) fn heading_id(heading: &str) -> String {
    if let Some(n) = heading
        .strip_prefix("Fig. ")
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
    {
        return figure_id(n);
    }
    if heading.starts_with("Beyond the paper") {
        return BEYOND_ID.into();
    }
    let mut id = String::new();
    for w in heading
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
    {
        if !id.is_empty() {
            id.push('-');
        }
        id.push_str(&w.to_lowercase());
    }
    id
}

/// The table of contents of `body`: a link to each of its `## ` headings (by
/// [`heading_id`]), the figures' sections in one line.
pub(crate) fn contents(body: &str) -> String {
    let mut md = String::from("<nav class=\"toc\">\n\n**Contents**\n\n");
    let mut figures = Vec::new();
    for h in body.lines().filter_map(|l| l.strip_prefix("## ")) {
        let id = heading_id(h);
        if let Some(n) = h.strip_prefix("Fig. ").and_then(|r| r.split(' ').next()) {
            figures.push(format!("[{n}](#{id})"));
            continue;
        }
        if !figures.is_empty() {
            let _ = writeln!(md, "- Figures of the paper: Fig. {}", figures.join(" · "));
            figures.clear();
        }
        let _ = writeln!(md, "- [{h}](#{id})");
    }
    if !figures.is_empty() {
        let _ = writeln!(md, "- Figures of the paper: Fig. {}", figures.join(" · "));
    }
    md.push_str("\n</nav>\n\n");
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contents_link_every_heading_by_its_anchor() {
        let body = "## Claims of Section 3\n\ntext\n## Fig. 3 — Time histories\n## Fig. 16 — Balls\n## Beyond the paper\n";
        let toc = contents(body);
        assert!(
            toc.contains("- [Claims of Section 3](#claims-of-section-3)"),
            "{toc}"
        );
        assert!(toc.contains("Fig. [3](#fig-3) · [16](#fig-16)"), "{toc}");
        assert!(
            toc.contains("- [Beyond the paper](#beyond-the-paper)"),
            "{toc}"
        );
    }

    #[test]
    fn the_summary_states_each_count_and_omits_what_it_lacks() {
        let mut md = String::new();
        // 36 claims, each agreeing, differing or fragile
        let count = |name: &str, agree, fragile: Option<usize>| Count {
            name: name.into(),
            agree,
            differ: 36 - agree - fragile.unwrap_or(0),
            fragile,
        };
        summary(
            &mut md,
            &Summary {
                counts: vec![
                    count("paper model", 7, None),
                    count("damped model", 14, None),
                ],
                diagrams: vec![("paper model", "a-paper.png".into())],
                finding: None,
            },
        );
        assert!(
            md.contains("7 of 36 agree in the paper model, 14 of 36 agree in the damped model"),
            "{md}"
        );
        assert!(md.contains("| damped model | 14 | 22 |"), "{md}");
        assert!(!md.contains("fragile"), "{md}");
        assert!(md.contains("](figures/a-paper.png)"), "{md}");
        let mut md = String::new();
        summary(
            &mut md,
            &Summary {
                counts: vec![count("paper model", 7, Some(3))],
                diagrams: vec![],
                finding: Some("Because.".into()),
            },
        );
        assert!(md.contains("| paper model | 7 | 26 | 3 |"), "{md}");
        assert!(
            md.contains("Of the paper's 36 claims of Section 3, 7 of 36 agree in the paper model (3 fragile)."),
            "{md}"
        );
        assert!(md.contains("\nBecause.\n"), "{md}");
    }
}
