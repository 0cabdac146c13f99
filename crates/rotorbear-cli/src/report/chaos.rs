//! The report's section "Why the paper saw chaos" and its one-paragraph finding
//! ([`Report::finding`], for the summary box), led by the 1.48 kg case of the paper model:
//! the spectrum's lines as combinations of 1X, BPF and the free frequencies, the torus
//! dimension, SALI, the exponents by the methods that ran, D₂ of the section against the
//! torus dimension − 1, and the section figure.

use super::Report;
use rotorbear::study::evidence::{PointEvidence, RunFacts};
use rotorbear::study::{Claim, Status};
use std::fmt::Write as _;

/// The paper model's claim that leads the section.
const LEAD: &str = "motion at 1.48 kg, 2500 rpm";

fn lead(claims: &[Claim]) -> Option<&PointEvidence> {
    claims
        .iter()
        .find(|c| c.statement == LEAD)
        .and_then(|c| c.detail.as_deref())
        .filter(|e| e.run.label != "missing")
}

fn exponent(r: &RunFacts) -> Option<String> {
    let (x, _) = r.exponent.as_ref()?;
    let u = r
        .exponent_uncertainty
        .map(|u| format!(" ± {u:.2}"))
        .unwrap_or_default();
    Some(format!("{x:.2}{u} 1/s ({})", r.exponent_verdict))
}

/// The basis in words: `1X = 41.67 Hz, BPF = 198.63 Hz, f1 = 127.69 Hz`.
fn basis_text(r: &RunFacts) -> String {
    r.basis
        .iter()
        .map(|(l, f)| format!("{l} = {f:.2} Hz"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What D₂ says against the torus: the sentence of issue 31, item 3.
fn d2_text(r: &RunFacts) -> String {
    let Some((d2, u, clock)) = &r.d2 else {
        return "The section has too few points for a correlation dimension D₂.".into();
    };
    let torus = match r.torus_dimension {
        Some(d) => {
            let verdict = match r.d2_matches {
                Some(true) => "matches it",
                Some(false) => "does not match it within two standard errors",
                None => "is not compared with it by the analysis",
            };
            format!(
                " A torus of dimension {d} has a stroboscopic section of dimension {}; D₂ {verdict}.",
                d.saturating_sub(1)
            )
        }
        None => " (The frequency analysis did not run, so no torus dimension is compared.)".into(),
    };
    format!(
        "D₂ of the {clock} section is {d2:.2} ± {u:.2}.{torus} A torus of dimension 3 has a section of dimension 2 — a filled region by eye, which a reader of a Poincaré map calls chaos; a regular motion on it has no positive exponent."
    )
}

/// Writes the section (nothing when the 1.48 kg run left no analysis).
pub(super) fn section(md: &mut String, r: &Report) {
    let Some(e) = lead(&r.paper) else {
        return;
    };
    let run = &e.run;
    let _ = writeln!(md, "\n## Why the paper saw chaos\n");
    if let Some(finding) = r.finding() {
        let _ = writeln!(md, "{finding}\n");
    }
    let _ = writeln!(md, "### The 1.48 kg case (2500 rpm, undamped)\n");
    let _ = writeln!(
        md,
        "The classifier gives **{}** (confidence {:.2}, {}): {}.\n",
        run.label, run.confidence, run.decided_by, run.reason
    );
    if run.torus_dimension.is_some() {
        let _ = writeln!(
            md,
            "Fundamental frequencies (NAFF over the {:.1} s window): basis {}; torus dimension {}; frequency diffusion between the window's halves {}.\n",
            run.window_s,
            basis_text(run),
            run.torus_dimension.unwrap_or(0),
            run.diffusion
                .map(|d| format!("{d:.1e}"))
                .unwrap_or_else(|| "— (no free frequency)".into())
        );
    }
    let _ = writeln!(
        md,
        "| line | frequency | amplitude | free |\n| --- | --- | --- | --- |"
    );
    for l in run.lines.iter().take(10) {
        let name = if l.label.is_empty() { "—" } else { &l.label };
        let _ = writeln!(
            md,
            "| {name} | {:.3} Hz | {:.2e} m | {} |",
            l.frequency_hz,
            l.amplitude_m,
            if l.free { "yes" } else { "no" }
        );
    }
    let sali = run
        .sali
        .as_ref()
        .map(|(k, v)| format!("SALI: {k}, {v:.2e} at the end of the window (chaos drives it to 0 exponentially; a regular orbit keeps it away from 0 or lets it fall as a power law)."))
        .unwrap_or_else(|| "SALI: not computed.".into());
    let _ = writeln!(md, "\n{sali}\n");
    let _ = writeln!(md, "| exponent | value |\n| --- | --- |");
    let _ = writeln!(
        md,
        "| tangent (variational equations with the jumps' saltations) | {} |",
        exponent(run).unwrap_or_else(|| "not computed".into())
    );
    let two = e
        .two_trajectory
        .as_ref()
        .and_then(exponent)
        .unwrap_or_else(|| "not run".into());
    let _ = writeln!(
        md,
        "| two-trajectory at the paper's step (dt = 1/30 000 s) | {two} |"
    );
    let _ = writeln!(md);
    artefact_rows(md, r.artefact.as_ref());
    let _ = writeln!(md, "{}\n", d2_text(run));
    let figure = "fig08-panel-mass-1.48kg-paper.png";
    if r.figures.iter().any(|f| f == figure) {
        let _ = writeln!(md, "![the 1.48 kg detail run: time series, orbit, spectrum and section](figures/{figure})\n");
    }
    others(md, &r.paper);
}

/// One line per other chaotic claim of the paper.
fn others(md: &mut String, claims: &[Claim]) {
    let rest: Vec<&Claim> = claims
        .iter()
        .filter(|c| {
            c.paper == "chaotic" && c.statement != LEAD && c.statement.starts_with("motion at")
        })
        .collect();
    if rest.is_empty() {
        return;
    }
    let _ = writeln!(md, "### The paper's other chaotic points (undamped)\n");
    for c in rest {
        let reason = super::why::why(c).unwrap_or_else(|| "agrees with the paper".into());
        let status = match c.status {
            Status::Agrees => "agrees",
            Status::Differs => "differs",
            Status::Fragile => "fragile",
        };
        let _ = writeln!(md, "- {} — {} ({status}): {reason}", c.statement, c.found);
    }
}

/// The finding paragraph of the lead case.
fn finding_of(e: &PointEvidence) -> String {
    let run = &e.run;
    let lines = match run.torus_dimension {
        Some(d) => format!(
            "its lines are integer combinations of {} — a torus of dimension {d}",
            basis_text(run)
        ),
        None => {
            let free: Vec<String> = run
                .lines
                .iter()
                .filter(|l| l.free)
                .take(3)
                .map(|l| format!("{:.2} Hz", l.frequency_hz))
                .collect();
            format!(
                "besides 1X and BPF its strongest lines are free ones ({})",
                free.join(", ")
            )
        }
    };
    let free = run
        .strongest_free()
        .map(|l| format!(" The strongest free line, {:.2} Hz at {:.2e} m, is the free vibration of the initial drop, which the undamped model never loses.", l.frequency_hz, l.amplitude_m))
        .unwrap_or_default();
    let tangent = exponent(run).unwrap_or_else(|| "not computed".into());
    let two = e
        .two_trajectory
        .as_ref()
        .and_then(exponent)
        .map(|x| format!(" A fixed-step two-trajectory exponent — what the paper's integrator gives — reads {x}: that difference from the tangent exponent is the number to watch, since the two-trajectory estimate also registers the force law's jumps as growth."))
        .unwrap_or_default();
    let d2 = run
        .d2
        .as_ref()
        .map(|(d, _, _)| format!(" and its Poincaré section is a filled cloud (D₂ = {d:.2}), which reads as chaos by eye"))
        .unwrap_or_default();
    format!(
        "**Finding.** At 1.48 kg, where the paper sees chaos, the undamped model's motion is {}: the tangent exponent with saltations is {tangent}{}; {lines}{d2}.{free}{two}",
        run.label,
        run.sali
            .as_ref()
            .map(|(k, v)| format!(" and SALI ends at {v:.2e} ({k})"))
            .unwrap_or_default()
    )
}

impl Report<'_> {
    /// The one-paragraph finding — why the paper saw chaos — for the summary box: `None` when
    /// the paper model's 1.48 kg run left no analysis.
    pub(crate) fn finding(&self) -> Option<String> {
        lead(&self.paper).map(finding_of)
    }
}

/// The force-jump artefact table of the lead case: the two-trajectory exponent at the paper's
/// step, the tangent one and the two-trajectory one with the jump blended, over one run.
fn artefact_rows(
    md: &mut String,
    table: Option<&Result<rotorbear::study::artefact::ArtefactTable, String>>,
) {
    use rotorbear::study::artefact::{Convergence, HistoryLaw};
    let t = match table {
        None => return,
        Some(Err(e)) => {
            let _ = writeln!(
                md,
                "The force-jump artefact table could not be computed: {e}.\n"
            );
            return;
        }
        Some(Ok(t)) => t,
    };
    let pm = |v: f64, u: Option<f64>| match u {
        Some(u) => format!("{v:.2} ± {u:.2} 1/s"),
        None => format!("{v:.2} 1/s"),
    };
    let law = |l: HistoryLaw| match l {
        HistoryLaw::ConstantRate => "constant-rate law",
        HistoryLaw::LogOverT => "ln t / t law of a regular orbit",
        HistoryLaw::Undecided => "law undecided",
    };
    let _ = writeln!(
        md,
        "The force jump measured (`study::artefact`, one {:.0} s run, exponents over its window from {:.1} s):\n",
        t.duration_s, t.window_start_s
    );
    let _ = writeln!(
        md,
        "| exponent over the same window | step | value |\n| --- | --- | --- |"
    );
    let _ = writeln!(
        md,
        "| two-trajectory, the paper's law | {:.3e} s | {} |",
        t.paper_step.dt,
        pm(t.paper_step.exponent_per_s, t.paper_step.uncertainty_per_s)
    );
    let _ = writeln!(
        md,
        "| tangent with saltations | {:.3e} s | {} ({}) |",
        t.tangent.dt,
        pm(t.tangent.exponent_per_s, Some(t.tangent.uncertainty_per_s)),
        law(t.tangent.law)
    );
    for b in &t.blended {
        let _ = writeln!(
            md,
            "| two-trajectory, jump blended over w = {} (`contact.jump_width`) | {:.3e} s | {} |",
            b.jump_width,
            b.dt,
            pm(b.exponent_per_s, b.uncertainty_per_s)
        );
    }
    let way = match t.convergence {
        Convergence::AtTangent => "every blended exponent agrees with the tangent one within two combined uncertainties and the paper-step one does not: the positive two-trajectory exponent is the pair straddling the force jump inside one step, not chaos",
        Convergence::TowardsTangent => "the blended exponents approach the tangent one as the width shrinks",
        Convergence::TowardsPaperStep => "the blended exponents approach the paper-step one as the width shrinks: the jump is not the whole story here",
        Convergence::Mixed => "the blended exponents follow neither the tangent one nor the paper-step one as the width shrinks; these numbers do not decide the artefact",
    };
    let _ = writeln!(md, "\nAs the width shrinks, {way}.\n");
}
