//! The analysis files of a run (`analysis.json`, `poincare.csv`, `spectrum.csv`, and
//! `envelope.csv` for cases with bearing faults or an `analysis.envelope_band`) and
//! `rotorbear analyze DIR`.

use crate::args::AnalyzeArgs;
use crate::output::OutputDir;
use crate::CliError;
use rotorbear::analysis::alignment::{TrendKind, SALI_CHAOS_THRESHOLD};
use rotorbear::analysis::classify::{Classification, Motion};
use rotorbear::analysis::convergence::{
    ExponentVerdict, CONVERGENCE_MARGIN, MIN_EFOLDS, SIGNIFICANCE_SIGMAS,
};
use rotorbear::analysis::{self, AnalysisReport};
use rotorbear::case::Case;
use rotorbear::model::RotorBearing;
use rotorbear::simulate::StoredSample;
use rotorbear::solver::OdeSystem;

/// Analyses `samples` (the steady window) and writes analysis.json into `out`, with `tables`
/// also its bulky tables poincare.csv and spectrum.csv (the full band; `reproduce` draws its
/// detail runs' figures from the report in memory and writes them only with `--keep`).
pub fn write_analysis(
    out: &mut OutputDir,
    case: &Case,
    samples: &[StoredSample],
    tables: bool,
) -> Result<AnalysisReport, CliError> {
    write_analysis_report(out, case, analysis::analyze(case, samples)?, tables)
}

/// Writes what [`write_analysis`] writes for an analysis already made.
pub fn write_analysis_report(
    out: &mut OutputDir,
    case: &Case,
    report: AnalysisReport,
    tables: bool,
) -> Result<AnalysisReport, CliError> {
    let json = serde_json::to_string_pretty(&report).expect("analysis serialises") + "\n";
    out.write("analysis.json", json.as_bytes())?;
    if tables {
        analysis::write_poincare_csv(out.file("poincare.csv")?, &report, "poincare.csv")?;
        analysis::write_spectrum_csv(out.file("spectrum.csv")?, &report, "spectrum.csv")?;
        if report.frequencies.is_some() {
            let file = out.file("frequencies.csv")?;
            analysis::write_frequencies_csv(file, &report, "frequencies.csv")?;
        }
    }
    // the envelope spectrum is how bearing faults are diagnosed: kept as a table (and drawn)
    // for cases with faults or an explicit pass band, not for every run
    if report.envelope.is_some()
        && (case.bearing.has_faults() || case.analysis.envelope_band != [0.0, 0.0])
    {
        analysis::write_envelope_csv(out.file("envelope.csv")?, &report, "envelope.csv")?;
    }
    Ok(report)
}

/// One line on the classification for the terminal.
pub fn describe(report: &AnalysisReport) -> String {
    let c = &report.classification;
    let mut s = format!("  motion: {} (confidence {:.2}", c.label, c.confidence);
    if !c.decided_by.is_empty() {
        s.push_str(&format!(", by {}", c.decided_by));
    }
    s.push_str(&format!("): {}", c.reason));
    if let Some(w) = c.window_needed {
        s.push_str(&format!(
            " — a steady window of about {w:.1} s would settle it"
        ));
    }
    if let Some(l) = &report.lyapunov {
        match &c.evidence.lyapunov_significance {
            Some(sig) => s.push_str(&format!(
                "\n  largest Lyapunov exponent {:.3} ± {:.3} 1/s",
                l.exponent, sig.uncertainty
            )),
            None => s.push_str(&format!(
                "\n  largest Lyapunov exponent {:.3} 1/s",
                l.exponent
            )),
        }
    }
    if let Some(t) = &c.evidence.sali {
        s.push_str(&format!("; SALI {:.2e}", t.final_value));
    }
    if let Some(z) = &report.zero_one {
        s.push_str(&format!("; 0–1 test K = {:.3}", z.k));
    }
    if let Some(line) = report.spectrum.dominant_lines.first() {
        s.push_str(&format!(
            "; dominant line {:.2} Hz{}",
            line.frequency_hz,
            if line.label.is_empty() {
                String::new()
            } else {
                format!(" ({})", line.label)
            }
        ));
    }
    s.push_str(&format!("\n  {}", confidence_meaning(c)));
    if let Some(note) = positive_exponent_note(report) {
        s.push_str(&format!("\n  {note}"));
    }
    s
}

/// What the verdict's confidence means (the classifier's vote, `analysis::classify`).
fn confidence_meaning(c: &Classification) -> String {
    let what = match c.motion {
        Motion::Undetermined => {
            return "confidence 0: no verdict — the methods that could tell disagree, or none could on this window".into()
        }
        Motion::Equilibrium => "the fluctuation test is decisive",
        Motion::Periodic => "the section repeats: the period test is decisive",
        Motion::QuasiPeriodic | Motion::Chaotic => "",
    };
    let share = format!(
        "confidence {:.2}: the share of the methods' vote weight (SALI, exponent, 0–1 test, section geometry, spectrum) cast for this verdict",
        c.confidence
    );
    let rest = "it measures how well the methods agree on this window, not how robust the verdict is to the case's values or the window's length";
    if what.is_empty() {
        let agree = if c.confidence >= 1.0 {
            "; 1.00 = no method voted against it"
        } else {
            ""
        };
        format!("{share}{agree}; {rest}")
    } else {
        format!("confidence {:.2}: {what}; {rest}", c.confidence)
    }
}

/// Why a positive finite-time exponent stands next to a verdict other than chaos, or None.
fn positive_exponent_note(report: &AnalysisReport) -> Option<String> {
    let c = &report.classification;
    let l = report.lyapunov.as_ref()?;
    if l.exponent <= 0.0 || l.exponent.is_nan() || c.motion == Motion::Chaotic {
        return None;
    }
    let mut why = vec![format!(
        "a finite-time exponent of a regular orbit is positive too: shear makes a deviation grow linearly, so λ(t) ≈ (a + ln t)/t decays but stays > 0 over any finite window (averaged over {:.2} s here)",
        l.averaging_span
    )];
    match &c.evidence.lyapunov_significance {
        Some(sig) => why.push(match sig.verdict {
            ExponentVerdict::RegularLaw => format!(
                "this one's history follows that ln t / t law at least as well as a constant rate (residuals {:.3e} against {:.3e})",
                sig.rss_log_law, sig.rss_constant_rate
            ),
            ExponentVerdict::Inconclusive => format!(
                "this one has not converged: a constant rate must fit {CONVERGENCE_MARGIN}× better than the ln t law and exceed {SIGNIFICANCE_SIGMAS} standard errors ({:.3} 1/s) with ≥ {MIN_EFOLDS} e-folds, and it does not{}",
                sig.uncertainty,
                sig.span_needed
                    .map(|w| format!(" (a window of about {w:.0} s might)"))
                    .unwrap_or_default()
            ),
            ExponentVerdict::Positive => "this one has converged to a positive rate, but a strong regular vote stands against it (see the verdict)".into(),
            ExponentVerdict::Negative => return None,
        }),
        None => why.push("its history is too short to test the ln t / t law".into()),
    }
    if let Some(t) = &c.evidence.sali {
        let shape = match t.kind {
            TrendKind::Plateau => Some("stays on a plateau"),
            TrendKind::PowerLaw => Some("decays as a power law"),
            TrendKind::DecayingNotConverged => {
                Some("decays but has not reached the chaos threshold")
            }
            TrendKind::ExponentialDecay => None,
        };
        if let Some(shape) = shape {
            why.push(format!(
                "SALI {shape} (at {:.2e}), where chaos would drive it below {SALI_CHAOS_THRESHOLD:.0e} exponentially",
                t.final_value
            ));
        }
    }
    let head = if c.motion == Motion::Undetermined {
        "why the positive exponent is not taken for chaos".to_string()
    } else {
        format!(
            "why the exponent is positive although the motion is {}",
            c.label
        )
    };
    Some(format!("{head}: {}", why.join("; ")))
}

fn missing(dir: &std::path::Path, what: &str) -> CliError {
    CliError::Usage(format!("{}: {what}", dir.display()))
}

/// Reads the steady window of a stored run back, recomputing the accelerations from the model.
pub fn load_run(dir: &std::path::Path) -> Result<(Case, Vec<StoredSample>), CliError> {
    let summary_path = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path).map_err(|_| {
        missing(
            dir,
            "no summary.json: not a `rotorbear simulate --out` directory",
        )
    })?;
    let summary = rotorbear::simulate::Summary::from_json(&text, &summary_path)
        .map_err(|e| missing(dir, &format!("summary.json: {e}")))?;
    let case: Case = summary.case.into_owned();
    case.validate()?;
    let (format, ts_path) = rotorbear::timeseries::find(dir).ok_or_else(|| {
        missing(dir, "no timeseries.parquet or timeseries.csv (the run was made with --summary-only); re-run `rotorbear simulate` without it")
    })?;
    let name = format.file_name();
    let rows = rotorbear::timeseries::read(format, &ts_path)
        .map_err(|e| missing(dir, &format!("{name} is not a rotorbear time series: {e}")))?;
    let mut model = RotorBearing::from_case(&case)?;
    let start = analysis::window_start(&case);
    let dt = case.solver.dt;
    if rows.len() >= 2 && ((rows.t[1] - rows.t[0]) - dt).abs() > 1e-6 * dt {
        return Err(missing(
            dir,
            &format!(
                "{name} holds every {:.0}th sample (--decimate); the analysis needs every sample: re-run without --decimate",
                (rows.t[1] - rows.t[0]) / dt
            ),
        ));
    }
    let mut samples = Vec::new();
    for i in 0..rows.len() {
        let t = rows.t[i];
        if t < start - 1e-9 * dt {
            continue;
        }
        let state = [rows.x[i], rows.vx[i], rows.y[i], rows.vy[i]];
        let mut f = [0.0; 4];
        model
            .rhs(t, &state, &mut f)
            .map_err(|fault| CliError::Library(model.fault_error(t, fault)))?;
        samples.push(StoredSample {
            t,
            state,
            acceleration: [f[1], f[3]],
            elastoplastic_balls: rows.elastoplastic_balls[i],
        });
    }
    if samples.len() < 2 {
        return Err(missing(
            dir,
            &format!("{name} holds too few samples in the steady window"),
        ));
    }
    Ok((case, samples))
}

pub fn analyze(a: AnalyzeArgs) -> Result<(), CliError> {
    let (case, samples) = load_run(&a.dir)?;
    let mut out = OutputDir::create(&a.dir)?;
    let report = write_analysis(&mut out, &case, &samples, true)?;
    out.commit()?;
    if !a.quiet {
        println!("{}", describe(&report));
        println!(
            "wrote {0}/analysis.json, {0}/poincare.csv, {0}/spectrum.csv",
            a.dir.display()
        );
    }
    Ok(())
}
