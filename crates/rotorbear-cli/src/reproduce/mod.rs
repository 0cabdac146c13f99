//! `rotorbear reproduce`: the source paper's whole study, figures and an honest report.
//!
//! The study's plan, claims and assumption factorial are the library's
//! ([`rotorbear::study`]); here are the arguments, the runs that write files and draw figures
//! ([`runs`]), the figures ([`figures`]), and the hand-over to the report writer
//! ([`crate::report`]).

mod figures;
mod runs;

use crate::args::{ReproduceArgs, TimeseriesArg};
use crate::report::{Report, THUMBNAIL_WIDTH};
use crate::CliError;
use rotorbear::case::Case;
use rotorbear::study::assumptions::{self, variant_root};
use rotorbear::study::{claims, Plan};
use runs::{clean_variant, run_variant, RunOutputs};
use std::path::Path;

fn say(quiet: bool, s: &str) {
    if !quiet {
        eprintln!("{s}");
    }
}

/// Rejects unknown names given to the hidden `--assumption-variants` option.
fn check_variant_names(only: &[String]) -> Result<(), CliError> {
    let known: Vec<String> = assumptions::all_variants()
        .iter()
        .map(assumptions::Variant::name)
        .collect();
    for o in only {
        if !known.contains(o) {
            return Err(CliError::Usage(format!(
                "--assumption-variants {o}: no such variant (variants: {})",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// `rotorbear reproduce`.
pub fn reproduce(a: ReproduceArgs) -> Result<(), CliError> {
    check_variant_names(&a.assumption_variants)?;
    let started = std::time::Instant::now();
    // the report embeds a thumbnail of every figure this run draws: made from the rendered
    // pixels as it draws them (figures left from an earlier run are decoded)
    rotorbear_plot::keep_thumbnails(Some(THUMBNAIL_WIDTH));
    let result = reproduce_in(a, started);
    rotorbear_plot::keep_thumbnails(None);
    result
}

/// The `paper` case (`paper-6804` with the `--set` overrides) and its `damped` twin.
fn variant_cases(a: &ReproduceArgs) -> Result<[(&'static str, Case); 2], CliError> {
    let mut base = Case::builtin("paper-6804")?;
    for kv in &a.set {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("--set {kv}: expected KEY=VALUE")))?;
        base.set(k.trim(), v.trim())?;
    }
    base.validate()?;
    let mut damped = base.clone();
    damped.set("rotor.damping", &format!("{:?}", a.damping))?;
    damped.validate()?;
    Ok([("paper", base), ("damped", damped)])
}

fn reproduce_in(a: ReproduceArgs, started: std::time::Instant) -> Result<(), CliError> {
    let plan = Plan::of(a.quick);
    let out = a.out.clone();
    let variants = variant_cases(&a)?;
    let base = &variants[0].1;
    // nothing is written before the cases are known to be valid
    let figure_dir = out.join("figures");
    std::fs::create_dir_all(&figure_dir).map_err(|e| CliError::io(&out, e))?;
    let outputs = RunOutputs {
        timeseries: if a.csv {
            TimeseriesArg::Csv
        } else {
            TimeseriesArg::Parquet
        },
        figures: Some(&figure_dir),
        keep: a.keep,
    };
    for (name, case) in &variants {
        let root = out.join(name);
        std::fs::create_dir_all(&root).map_err(|e| CliError::io(&root, e))?;
        let file = root.join("case.toml");
        std::fs::write(&file, case.to_toml()).map_err(|e| CliError::io(&file, e))?;
        run_variant(name, &file, &root, plan, outputs, a.quiet)?;
    }
    if a.assumptions {
        run_assumption_study(base, &out, plan, &a)?;
    }
    say(a.quiet, "figures");
    let names = variants.each_ref().map(|(name, _)| *name);
    let figures = figures::draw_sweep_figures(&out, &names, plan)?;
    say(a.quiet, "report");
    let paper = claims(&out.join("paper"))?;
    let damped = claims(&out.join("damped"))?;
    // The study's best variant, once it has run with these grids, is the third column.
    let study = assumptions::read_study(&out, plan)?;
    let best = match study.as_ref().and_then(|rows| rows.first()) {
        Some(r) => Some((r.variant.clone(), claims(&variant_root(&out, &r.variant))?)),
        None => None,
    };
    let report = Report {
        plan,
        base,
        damping: a.damping,
        paper,
        damped,
        elapsed_seconds: started.elapsed().as_secs_f64(),
        study,
        best,
        figures,
        artefact: Some(lead_artefact(base)),
    };
    crate::report::write(&out, &report.markdown(), a.self_contained)?;
    if !a.keep {
        clean_variants(&out, &names, a.assumptions)?;
    }
    if !a.quiet {
        let (n, paper, damped) = report.agreements();
        println!(
            "{n} claims: {paper} agree (paper model), {damped} agree (damped); report in {}/report.html and report.md ({:.0} s)",
            out.display(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Simulated time of the artefact table's run (s): its window (the last half) gives the
/// exponents by the three methods in about half a CPU-second (issue 31: 20 1/s at the paper's
/// step against ≈ 3 1/s tangent and blended at 1.55 kg already over a 2 s run).
const ARTEFACT_DURATION: f64 = 2.0;

/// The force-jump artefact table of the `paper` variant at the report's lead case (1.48 kg,
/// 2500 rpm), or the reason it could not be computed.
fn lead_artefact(base: &Case) -> Result<rotorbear::study::artefact::ArtefactTable, String> {
    use rotorbear::study::artefact::{artefact_table, ArtefactSettings};
    let mut case = base.clone();
    case.set("rotor.mass", "1.48").map_err(|e| e.to_string())?;
    case.set("speed.rpm", "2500").map_err(|e| e.to_string())?;
    artefact_table(&case, &ArtefactSettings::new(ARTEFACT_DURATION)).map_err(|e| e.to_string())
}

/// Runs the assumption study's variants (without figures) into `out/assumptions/`.
fn run_assumption_study(
    base: &Case,
    out: &Path,
    plan: &Plan,
    a: &ReproduceArgs,
) -> Result<(), CliError> {
    let outputs = RunOutputs {
        timeseries: TimeseriesArg::Parquet,
        figures: None,
        keep: a.keep,
    };
    assumptions::run_study(
        base,
        out,
        plan,
        &assumptions::select(&a.assumption_variants),
        &|line| say(a.quiet, line),
        |name, file, root| run_variant(name, file, root, plan, outputs, a.quiet),
    )
}

/// Removes the bulky intermediates of the report's variants and, after an assumption study,
/// of its variants.
fn clean_variants(out: &Path, names: &[&str], study_ran: bool) -> Result<(), CliError> {
    for name in names {
        clean_variant(&out.join(name))?;
    }
    if study_ran {
        for v in assumptions::all_variants() {
            let root = variant_root(out, &v.name());
            if root.is_dir() {
                clean_variant(&root)?;
            }
        }
    }
    Ok(())
}
