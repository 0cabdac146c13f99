//! The reproduction's report: Markdown (`report.md`) and the same content as an HTML page
//! (`report.html`), written from the study's results — the study itself is
//! [`rotorbear::study`], driven by [`crate::reproduce`].

mod assumptions;
mod chaos;
mod html;
mod layout;
mod sections;
mod summary;
mod why;

use crate::CliError;
use rotorbear::case::{Case, DeflectionSharing};
use rotorbear::study::assumptions::StudyRow;
use rotorbear::study::{Claim, Plan, Status};
use std::fmt::Write as _;
use std::path::Path;

pub(crate) use html::THUMBNAIL_WIDTH;

/// What the report says: the study's results and how they were made.
pub(crate) struct Report<'a> {
    /// The grids and run lengths.
    pub(crate) plan: &'a Plan,
    /// The `paper` variant's case (the `damped` one adds `damping`).
    pub(crate) base: &'a Case,
    /// Damping of the `damped` variant (N·s/m).
    pub(crate) damping: f64,
    /// Wall time of the reproduction so far (s).
    pub(crate) elapsed_seconds: f64,
    /// The claims judged on the `paper` variant.
    pub(crate) paper: Vec<Claim>,
    /// The same claims judged on the `damped` variant.
    pub(crate) damped: Vec<Claim>,
    /// The assumption study's rows, ranked, when it has run with these grids.
    pub(crate) study: Option<Vec<StudyRow>>,
    /// The claims judged on the study's best variant (its name first).
    pub(crate) best: Option<(String, Vec<Claim>)>,
    /// The figures' file names in `figures/`, in order.
    pub(crate) figures: Vec<String>,
    /// The force-jump artefact table of the `paper` variant at the lead case (1.48 kg), or
    /// why it could not be computed.
    pub(crate) artefact: Option<Result<rotorbear::study::artefact::ArtefactTable, String>>,
}

/// One line of the claims table: the claim, the paper's value, per column (paper model,
/// damped, best study variant) what was found and its status, and why the columns that do
/// not agree differ.
struct ClaimLine {
    statement: String,
    paper: String,
    values: Vec<(String, Status)>,
    why: String,
}

/// What a column found: the cell text, with the checks that did not confirm it.
fn found_cell(c: &Claim) -> String {
    match &c.robustness {
        Some(r) if !r.confirmed_by_all() => {
            let checks: Vec<String> = r
                .checks
                .iter()
                .map(|k| format!("{}: {}", k.change, k.label))
                .collect();
            format!("{}; checks: {}", c.found, checks.join(", "))
        }
        _ => c.found.clone(),
    }
}

/// The why cell of a line: each column's reason, named when more than one column has one
/// (the damped column's only when it differs from the paper model's).
fn why_cell(columns: &[(&str, &Claim)]) -> String {
    let reasons: Vec<(&str, String)> = columns
        .iter()
        .filter_map(|(name, c)| why::why(c).map(|w| (*name, w)))
        .collect();
    match reasons.as_slice() {
        [] => String::new(),
        [(_, a), (_, b)] if a == b => a.clone(),
        _ => reasons
            .iter()
            .map(|(n, w)| format!("{n}: {w}"))
            .collect::<Vec<_>>()
            .join(" — "),
    }
}

impl Report<'_> {
    fn lines(&self) -> Vec<ClaimLine> {
        let mut lines: Vec<ClaimLine> = self
            .paper
            .iter()
            .zip(&self.damped)
            .map(|(p, d)| ClaimLine {
                statement: p.statement.clone(),
                paper: p.paper.clone(),
                values: vec![(found_cell(p), p.status), (found_cell(d), d.status)],
                why: why_cell(&[("undamped", p), ("damped", d)]),
            })
            .collect();
        if let Some((_, c)) = &self.best {
            for (r, b) in lines.iter_mut().zip(c) {
                r.values.push((found_cell(b), b.status));
            }
        }
        lines
    }

    /// How many claims there are, and how many agree (robustly) in the paper model and damped.
    pub(crate) fn agreements(&self) -> (usize, usize, usize) {
        let agree = |c: &[Claim]| c.iter().filter(|c| c.status == Status::Agrees).count();
        let n = self.paper.len().min(self.damped.len());
        (n, agree(&self.paper[..n]), agree(&self.damped[..n]))
    }

    /// The report as Markdown: the title, the summary box and the contents first, then the
    /// sections, the claims table linked to the figures' sections.
    pub(crate) fn markdown(&self) -> String {
        let lines = self.lines();
        let mut body = String::new();
        self.case_section(&mut body);
        let mut claims = String::new();
        claims_section(
            &mut claims,
            &lines,
            self.best.as_ref().map(|(n, _)| n.as_str()),
        );
        body.push_str(&sections::link_claims(&claims, &self.paper));
        sections::confidence_legend(&mut body);
        damping_section(&mut body, &lines);
        chaos::section(&mut body, self);
        if let (Some(study), Some((_, c))) = (&self.study, &self.best) {
            let _ = writeln!(body);
            body.push_str(&assumptions::section(study, c));
        }
        sections::figure_sections(&mut body, &self.figures, [&self.paper, &self.damped]);
        let mut md = String::new();
        self.title(&mut md);
        summary::summary(&mut md, &summary::of_report(self));
        md.push_str(&summary::contents(&body));
        md.push_str(&body);
        md
    }

    /// The title and how the report was made.
    fn title(&self, md: &mut String) {
        let plan = self.plan;
        let _ = writeln!(
            md,
            "# rotorbear reproduction of the hybrid polymer ball bearing study\n"
        );
        let _ = writeln!(
            md,
            "{} grids (mass {}, speed {}), {} s per sweep run and {} s per detail run (the motion claims are judged on the detail runs, whose steady window is long enough for the classifier to settle or to say it cannot); generated by rotorbear {} in {:.0} s.\n",
            if plan.name == "quick" { "Quick (coarse)" } else { "Full" },
            plan.mass_range,
            plan.speed_range,
            plan.duration,
            plan.detail_duration,
            env!("CARGO_PKG_VERSION"),
            self.elapsed_seconds
        );
    }

    /// The case and the assumptions the paper leaves open.
    fn case_section(&self, md: &mut String) {
        let base = self.base;
        let _ = writeln!(
            md,
            "## The case and the assumptions the paper leaves open\n"
        );
        let _ = writeln!(md, "Built-in case `paper-6804` (Table 1: 11 steel balls of 3.465 mm, polymer races E = 2.5 GPa, ν = 0.46, pitch diameter 26 mm, e_u = 1e-7 m, RK4 at dt = 1/30000 s, x₀ = 1e-9 m).\n");
        let _ = writeln!(
            md,
            "| open point | paper | this reproduction |\n| --- | --- | --- |"
        );
        let _ = writeln!(md, "| yield stress S_y | not given | {:.1} MPa, calibrated to the onset mass 1.46 kg (`rotorbear calibrate --target onset-mass=1.46 --at speed.rpm=2500`) |", base.contact.yield_stress / 1e6);
        let _ = writeln!(md, "| damping | none | none in the `paper` variant; {} N·s/m (≈3 % of critical at the contact resonance) in the `damped` variant |", self.damping);
        let _ = writeln!(md, "| cage speed γ | \"taken as zero\" | γ = d_b/d_m = 0.133, which gives the paper's own 198 Hz ball-pass line |");
        let _ = writeln!(md, "| Q > 400 | A = A'/0.71, no force | mean pressure 2.9 S_y of Eq. 9 (not reached: Q ≤ E'/S_y ≈ 24) |");
        let _ = writeln!(
            md,
            "| inner/outer split | δ = δ_i + δ_o; Q “from Eq. 1 for the … displacement” | contact.deflection_sharing = `{}`: {}; the other reading is one factor of the assumption study (`reproduce --assumptions`) |",
            base.contact.deflection_sharing.label(),
            match base.contact.deflection_sharing {
                DeflectionSharing::Split => "identical sphere-on-flat contacts, δ/2 each",
                DeflectionSharing::Whole => "the whole δ on one sphere-on-flat contact",
            }
        );
        let _ = writeln!(
            md,
            "| steady state | not stated | last {} % of each run |\n",
            base.analysis.steady_fraction * 100.0
        );
    }
}

/// The claims table; `best` names the study's best variant when it is the third column.
fn claims_section(md: &mut String, lines: &[ClaimLine], best: Option<&str>) {
    let count = |k: usize, s: Status| lines.iter().filter(|r| r.values[k].1 == s).count();
    let counts = |k: usize| {
        format!(
            "{} agree, {} differ, {} fragile",
            count(k, Status::Agrees),
            count(k, Status::Differs),
            count(k, Status::Fragile)
        )
    };
    let _ = writeln!(md, "## Claims of Section 3\n");
    let _ = writeln!(
        md,
        "The `paper` column is the model as the paper states it (undamped); the `damped` column is the same study once the free vibration of the initial drop can decay. Of {} claims, undamped {}; damped {}. Differences are reported as found, not tuned away; the `why` column gives, for every row that does not agree, the numbers that decide it.\n",
        lines.len(),
        counts(0),
        counts(1)
    );
    let _ = writeln!(md, "{}", robustness_text());
    if let Some(name) = best {
        let _ = writeln!(
            md,
            "The third column is the best-matching variant of the assumption study below, `{name}` (its own calibrated S_y): of {} claims, {}.\n",
            lines.len(),
            counts(2)
        );
    }
    let third = if let Some(name) = best {
        format!(" rotorbear (best variant `{name}`) | verdict |")
    } else {
        String::new()
    };
    let _ = writeln!(
        md,
        "| claim | paper | rotorbear (paper model) | verdict | rotorbear (damped) | verdict |{third} why |\n| --- | --- | --- | --- | --- | --- |{} --- |",
        if best.is_some() { " --- | --- |" } else { "" }
    );
    for r in lines {
        let mut line = format!("| {} | {} |", r.statement, r.paper);
        for (v, status) in &r.values {
            let _ = write!(line, " {} | {} |", v, status.label());
        }
        let why = if r.why.is_empty() { "—" } else { &r.why };
        let _ = writeln!(md, "{line} {why} |");
    }
}

/// How the motion verdicts were checked, for the report.
fn robustness_text() -> String {
    use rotorbear::study::robust::{CHECK_STEP, SECOND_START};
    format!(
        "**Checked verdicts.** Every motion verdict is checked by three more runs of its detail point: its mass or speed × (1 ∓ {} %), and the start x₀ = {:e} m (the unbalance eccentricity e_u; the paper's is 1e-9 m) instead of the paper's. The confidence shown is the classifier's at the point times the share of the checks that give the same class (1.00 · 2/3 = 0.67 when one of three does not); the checks that do not confirm it are listed in the cell. A claim is **fragile** when the point and its checks split on the paper's class — its agreement turns on a 0.2 % change or on the start — and is counted neither as agreeing nor as differing; one whose checks give other classes that all differ from the paper's still differs.\n",
        CHECK_STEP * 100.0,
        SECOND_START[0]
    )
}

/// Which of the claims the undamped model reproduces still hold with damping.
fn damping_section(md: &mut String, lines: &[ClaimLine]) {
    let _ = writeln!(md, "\n## Which conclusions survive damping\n");
    let agrees = |r: &ClaimLine, k: usize| r.values[k].1 == Status::Agrees;
    let survive = lines
        .iter()
        .filter(|r| agrees(r, 0) && agrees(r, 1))
        .count();
    let lost: Vec<&ClaimLine> = lines
        .iter()
        .filter(|r| agrees(r, 0) && !agrees(r, 1))
        .collect();
    let _ = writeln!(
        md,
        "Of the claims the undamped model reproduces, {} still hold with damping and {} do not.\n",
        survive,
        lost.len()
    );
    for r in &lost {
        let _ = writeln!(
            md,
            "- lost with damping: {} (paper {}, damped {})",
            r.statement, r.paper, r.values[1].0
        );
    }
}

/// Writes `report.md` and `report.html` into `out` (each as a partial file renamed into place);
/// `self_contained` inlines the full-resolution figures into report.html too.
pub(crate) fn write(out: &Path, md: &str, self_contained: bool) -> Result<(), CliError> {
    let write = |name: &str, text: &str| -> Result<(), CliError> {
        let p = out.join(name);
        let tmp = out.join(format!(".{name}.partial"));
        std::fs::write(&tmp, text).map_err(|e| CliError::io(&tmp, e))?;
        std::fs::rename(&tmp, &p).map_err(|e| CliError::io(&p, e))
    };
    write("report.md", md)?;
    write("report.html", &html::html(out, md, self_contained)?)
}
