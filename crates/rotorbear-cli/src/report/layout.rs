//! Where things go in the report: the paper's figures (Figs. 3–16) with their captions, which
//! of the reproduction's figure files belong to which, and which claims each figure supports.
//!
//! The figure files are named by [`crate::reproduce`]'s plan: `figNN…-<variant>.png`, one
//! per variant (`paper`, `damped`); a pair of them is one row of a section, the paper model on
//! the left.

/// One figure of the paper: its number, title, and a one-line caption saying what it shows
/// and what the paper claims from it.
pub(crate) struct PaperFigure {
    /// Fig. number in the paper.
    pub(crate) number: u32,
    /// What the figure is, e.g. `Bifurcation diagram against rotor mass`.
    pub(crate) title: &'static str,
    /// What it shows and what the paper reads from it.
    pub(crate) caption: &'static str,
}

/// The paper's figures of results, in its order (Figs. 1–2 are the model's sketches).
pub(crate) const PAPER_FIGURES: &[PaperFigure] = &[
    PaperFigure {
        number: 3,
        title: "Time histories against rotor mass (2500 rpm)",
        caption: "x and y of the rotor centre for masses 0.5–2 kg. The paper: the x equilibrium moves away from the centre and its peak-to-peak grows with mass, and the response goes from periodic to chaotic as the contact turns elastoplastic.",
    },
    PaperFigure {
        number: 4,
        title: "Time histories against shaft speed (M = 1.5 kg)",
        caption: "x and y for 1000–10 000 rpm. The paper: the peak-to-peak amplitude is higher at low speed and the character of the response changes with speed through the unbalance.",
    },
    PaperFigure {
        number: 5,
        title: "Waterfall of spectra against rotor mass (2500 rpm)",
        caption: "Spectra of x and y for 0.2–2.5 kg. The paper: the ball-pass line at 198 Hz dominates with its superharmonics 396 and 594 Hz and a small 1X at 41.6 Hz; from 1.5 to 2.25 kg the spectrum sprawls.",
    },
    PaperFigure {
        number: 6,
        title: "Peak-to-peak amplitude against rotor mass (2500 rpm)",
        caption: "x and y peak-to-peak for 0.2–2.5 kg. The paper: resonances at 0.92 kg (y) and 1.66 kg (x), complex behaviour around 1.5 kg, smooth elsewhere.",
    },
    PaperFigure {
        number: 7,
        title: "Bifurcation diagram against rotor mass (2500 rpm)",
        caption: "Peaks of the steady x and y against mass. The paper: periodic below 1.5 kg, chaos from the elastoplastic onset near 1.46–1.5 kg up to about 1.7 kg, quasi-periodic above.",
    },
    PaperFigure {
        number: 8,
        title: "Orbit, phase portrait, Poincaré map and spectrum at 1–1.63 kg (2500 rpm)",
        caption: "The four panels at 1, 1.46, 1.47, 1.48 and 1.63 kg. The paper: quasi-periodic at 1 kg, chaotic at 1.46 kg, quasi-periodic at 1.47 kg, chaotic at 1.48 kg (and throughout 1.48–1.62 kg), period-3 at 1.63 kg.",
    },
    PaperFigure {
        number: 9,
        title: "Orbit, phase portrait, Poincaré map and spectrum at 1.64–2.5 kg (2500 rpm)",
        caption: "The four panels at 1.64, 1.67, 1.69, 1.72 and 2.5 kg. The paper: chaotic, period-3, period-4, then quasi-periodic at 1.72 and 2.5 kg.",
    },
    PaperFigure {
        number: 10,
        title: "Waterfall of spectra against shaft speed (M = 1.42 kg)",
        caption: "Spectra of x and y for 0–20 000 rpm. The paper: 1X and its superharmonics dominate, resonance at 200 Hz in x and 170 Hz in y, sprawled peaks between 2500 and 5000 rpm.",
    },
    PaperFigure {
        number: 11,
        title: "Peak-to-peak amplitude against shaft speed (M = 1.42 kg)",
        caption: "x and y peak-to-peak for 0–20 000 rpm. The paper: critical speeds 12 000 rpm (x) and 10 050 rpm (y), complex behaviour beyond them.",
    },
    PaperFigure {
        number: 12,
        title: "Bifurcation diagram against shaft speed (M = 1.42 kg)",
        caption: "Peaks of the steady x and y against speed. The paper: chaos near 5000 rpm, quasi-periodic to 7500 rpm, period-1, chaos at 9550–9800 rpm, period-1 after 10 500 rpm, quasi-periodic above 12 500 rpm.",
    },
    PaperFigure {
        number: 13,
        title: "Orbit, phase portrait, Poincaré map and spectrum at 700–4950 rpm (M = 1.42 kg)",
        caption: "The four panels at 700, 1250, 2500, 3750 and 4950 rpm. The paper: period-4, period-3, period-2, then quasi-periodic at 3750 and 4950 rpm.",
    },
    PaperFigure {
        number: 14,
        title: "Orbit, phase portrait, Poincaré map and spectrum at 5000–10 500 rpm (M = 1.42 kg)",
        caption: "The four panels at 5000, 5050, 7500, 9600 and 10 500 rpm. The paper: chaotic, quasi-periodic, period-1, chaotic, period-1.",
    },
    PaperFigure {
        number: 15,
        title: "Orbit, phase portrait, Poincaré map and spectrum at 12 500–17 500 rpm (M = 1.42 kg)",
        caption: "The four panels at 12 500, 15 000 and 17 500 rpm. The paper: quasi-periodic at all three.",
    },
    PaperFigure {
        number: 16,
        title: "Balls in elastoplastic contact against mass and speed",
        caption: "The largest number of balls in elastoplastic contact over the steady window. The paper: none up to 1.45 kg and two from 1.46 kg (2500 rpm); at 1.42 kg the first at 4950 rpm and at least one from 9600 rpm on.",
    },
];

/// The anchor of Fig. `n`'s section.
pub(crate) fn figure_id(n: u32) -> String {
    format!("fig-{n}")
}

/// The anchor of the claims table's row `i` (0-based).
pub(crate) fn claim_id(i: usize) -> String {
    format!("claim-{}", i + 1)
}

/// The section anchor of the figures beyond the paper.
pub(crate) const BEYOND_ID: &str = "beyond-the-paper";

/// The paper figures (numbers) the claim `statement` is read from; empty for a claim this
/// layout does not know (it stays in the table, unlinked).
pub(crate) fn figures_of_claim(statement: &str) -> Vec<u32> {
    let s = statement;
    if let Some(rest) = s.strip_prefix("motion at ") {
        let value: Option<f64> = rest.split_whitespace().next().and_then(|v| v.parse().ok());
        return match (value, rest.contains("kg, 2500 rpm")) {
            (Some(m), true) => vec![if m < 1.635 { 8 } else { 9 }],
            (Some(n), false) if rest.contains("rpm, 1.42 kg") => vec![match n {
                n if n < 4975.0 => 13,
                n if n < 11_000.0 => 14,
                _ => 15,
            }],
            _ => Vec::new(),
        };
    }
    let known: &[(&str, &[u32])] = &[
        ("spectral line", &[5, 8]),
        ("elastoplastic onset mass", &[16, 7]),
        ("all balls elastic", &[16]),
        ("chaotic window", &[7, 8]),
        ("y resonance", &[6, 7]),
        ("x resonance", &[6, 7]),
        ("critical speed", &[11]),
        ("first elastoplastic ball", &[16]),
        ("elastoplastic contact at every speed", &[16]),
    ];
    known
        .iter()
        .find(|(prefix, _)| s.starts_with(prefix))
        .map(|(_, f)| f.to_vec())
        .unwrap_or_default()
}

/// One row of a figure section: a figure file of the paper model and, when drawn, its
/// damped twin.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FigureRow {
    /// The file name without its variant, e.g. `fig08-panel-mass-1.46kg`.
    pub(crate) stem: String,
    /// The file of each variant, in `variants` order (`None` where not drawn).
    pub(crate) files: Vec<Option<String>>,
}

impl FigureRow {
    /// What differs between the rows of one section, e.g. `M = 1.46 kg`, `N = 700 rpm`,
    /// `against rotor mass`; `None` when the section has one row and needs no label.
    pub(crate) fn label(&self) -> Option<String> {
        let s = &self.stem;
        let last = s.rsplit('-').next().unwrap_or("");
        if let Some(m) = last.strip_suffix("kg") {
            return Some(format!("M = {m} kg"));
        }
        if let Some(n) = last.strip_suffix("rpm") {
            return Some(format!("N = {n} rpm"));
        }
        if s.contains("heatmap") && s.ends_with("-mass") {
            return Some("waterfall against rotor mass as a heat map (Fig. 5 from above)".into());
        }
        if s.contains("heatmap") && s.ends_with("-speed") {
            return Some("waterfall against shaft speed as a heat map (Fig. 10 from above)".into());
        }
        if s.ends_with("-mass") {
            return Some("(a) against rotor mass, 2500 rpm".into());
        }
        if s.ends_with("-speed") {
            return Some("(b) against shaft speed, 1.42 kg".into());
        }
        None
    }
}

/// The report's figure files grouped: per paper figure (in [`PAPER_FIGURES`] order) its
/// rows, and the rows beyond the paper (the heat-map views of the waterfalls and any figure
/// the paper has no number for). `files` are `STEM-VARIANT.png` names; `variants` the
/// variants in column order.
pub(crate) fn group_figures(
    files: &[String],
    variants: &[&str],
) -> (Vec<(&'static PaperFigure, Vec<FigureRow>)>, Vec<FigureRow>) {
    let mut rows: Vec<FigureRow> = Vec::new();
    for f in files {
        let Some((stem, k)) = variants.iter().enumerate().find_map(|(k, v)| {
            f.strip_suffix(&format!("-{v}.png"))
                .map(|stem| (stem.to_string(), k))
        }) else {
            rows.push(FigureRow {
                stem: f.trim_end_matches(".png").to_string(),
                files: vec![Some(f.clone())],
            });
            continue;
        };
        let row = match rows.iter_mut().position(|r| r.stem == stem) {
            Some(i) => &mut rows[i],
            None => {
                rows.push(FigureRow {
                    stem,
                    files: vec![None; variants.len()],
                });
                rows.last_mut().expect("just pushed")
            }
        };
        if row.files.len() == variants.len() {
            row.files[k] = Some(f.clone());
        }
    }
    let number = |stem: &str| -> Option<u32> {
        let digits: String = stem
            .strip_prefix("fig")?
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        digits.parse().ok()
    };
    let mut sections: Vec<(&'static PaperFigure, Vec<FigureRow>)> =
        PAPER_FIGURES.iter().map(|p| (p, Vec::new())).collect();
    let mut beyond = Vec::new();
    for r in rows {
        let section = number(&r.stem)
            .filter(|_| !r.stem.contains("heatmap"))
            .and_then(|n| sections.iter_mut().find(|(p, _)| p.number == n));
        match section {
            Some((_, v)) => v.push(r),
            None => beyond.push(r),
        }
    }
    sections.retain(|(_, v)| !v.is_empty());
    (sections, beyond)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorbear::study::claims::{MASS_CLAIMS, SPEED_CLAIMS};

    /// Each detail mass and speed of the paper's figure captions lands in that figure
    /// (Fig. 8: 1, 1.46, 1.47, 1.48, 1.63 kg; Fig. 9: 1.64 … 2.5 kg; Fig. 13: 700 … 4950 rpm;
    /// Fig. 14: 5000 … 10 500 rpm; Fig. 15: 12 500 … 17 500 rpm).
    #[test]
    fn motion_claims_belong_to_the_paper_figure_of_their_run() {
        let fig8 = [1.0, 1.46, 1.47, 1.48, 1.63];
        for (m, _) in MASS_CLAIMS {
            let want = if fig8.contains(m) { 8 } else { 9 };
            let s = format!("motion at {m} kg, 2500 rpm");
            assert_eq!(figures_of_claim(&s), vec![want], "{s}");
        }
        let (fig13, fig14) = (
            [700.0, 1250.0, 2500.0, 3750.0, 4950.0],
            [5000.0, 5050.0, 7500.0, 9600.0, 10500.0],
        );
        for (n, _) in SPEED_CLAIMS {
            let want = if fig13.contains(n) {
                13
            } else if fig14.contains(n) {
                14
            } else {
                15
            };
            let s = format!("motion at {n} rpm, 1.42 kg");
            assert_eq!(figures_of_claim(&s), vec![want], "{s}");
        }
        assert_eq!(figures_of_claim("critical speed, y (peak …)"), vec![11]);
        assert!(figures_of_claim("something new").is_empty());
    }

    #[test]
    fn figure_files_pair_by_variant_and_fall_into_their_paper_figure() {
        let files: Vec<String> = [
            "fig05-waterfall-mass-paper.png",
            "fig05-waterfall-heatmap-mass-paper.png",
            "fig07-bifurcation-mass-paper.png",
            "fig16a-elastoplastic-balls-mass-paper.png",
            "fig05-waterfall-mass-damped.png",
            "fig05-waterfall-heatmap-mass-damped.png",
            "fig07-bifurcation-mass-damped.png",
            "fig16a-elastoplastic-balls-mass-damped.png",
            "campbell.png",
        ]
        .map(String::from)
        .to_vec();
        let (sections, beyond) = group_figures(&files, &["paper", "damped"]);
        let numbers: Vec<u32> = sections.iter().map(|(p, _)| p.number).collect();
        assert_eq!(numbers, [5, 7, 16]);
        let fig7 = &sections[1].1;
        assert_eq!(
            fig7,
            &[FigureRow {
                stem: "fig07-bifurcation-mass".into(),
                files: vec![
                    Some("fig07-bifurcation-mass-paper.png".into()),
                    Some("fig07-bifurcation-mass-damped.png".into())
                ],
            }]
        );
        let stems: Vec<&str> = beyond.iter().map(|r| r.stem.as_str()).collect();
        assert_eq!(stems, ["fig05-waterfall-heatmap-mass", "campbell"]);
        assert_eq!(
            FigureRow {
                stem: "fig13-panel-speed-700rpm".into(),
                files: vec![]
            }
            .label()
            .as_deref(),
            Some("N = 700 rpm")
        );
    }

    #[test]
    fn the_paper_figures_are_in_the_papers_order() {
        let n: Vec<u32> = PAPER_FIGURES.iter().map(|p| p.number).collect();
        assert_eq!(n, (3..=16).collect::<Vec<_>>());
    }
}
