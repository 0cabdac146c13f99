//! The analyses of several runs with their variational equations integrated together:
//! consecutive runs of one [`super::Family`] share SIMD lanes ([`super::alignment`]), the other
//! analyses run one after the other on the scalar path ([`crate::analysis`]).

use super::{alignment, KeptWindow, TangentRun};
use crate::analysis::alignment::AlignmentIndices;
use crate::analysis::{self, AnalysisReport, TangentPlan};
use crate::case::Case;
use crate::simulate::StoredSample;
use crate::Result;

/// [`analysis::analyze`] of several runs: result `i` is what `analyze(runs[i].0, runs[i].1)`
/// returns, bit for bit. The runs whose analyses integrate the variational equations (the
/// alignment indices and tangent exponent) integrate them together, consecutive runs of one
/// [`super::Family`] in SIMD lanes; the other analyses run one after the other.
pub fn analyze_all(runs: &[(&Case, &[StoredSample])]) -> Vec<Result<AnalysisReport>> {
    runs.iter()
        .zip(alignment_all(runs))
        .map(|((case, samples), given)| {
            analysis::analyze_given(case, samples, case.analysis.envelope, given)
        })
        .collect()
}

/// The alignment indices [`analysis::analyze`] would compute for each run (None where it
/// computes none by the variational equations, or fails before integrating them: it meets
/// that error again itself), integrated together, consecutive runs of one family in SIMD
/// lanes.
pub(crate) fn alignment_all(
    runs: &[(&Case, &[StoredSample])],
) -> Vec<Option<Result<AlignmentIndices>>> {
    alignment_all_kept(runs, &vec![None; runs.len()])
}

/// [`alignment_all`] of runs whose lane simulation kept what their variational equations need
/// (`kept[i]` for run i, [`super::run_keeping`]): those integrate only the deviation vectors,
/// from the kept window; the same results, bit for bit.
pub(crate) fn alignment_all_kept(
    runs: &[(&Case, &[StoredSample])],
    kept: &[Option<KeptWindow>],
) -> Vec<Option<Result<AlignmentIndices>>> {
    let plans: Vec<Option<TangentPlan>> = runs
        .iter()
        .map(|(case, samples)| analysis::tangent_plan(case, samples).and_then(|p| p.ok()))
        .collect();
    let tangent_runs: Vec<TangentRun> = runs
        .iter()
        .zip(&plans)
        .zip(kept)
        .filter_map(|(((case, _), plan), kept)| {
            plan.map(|plan| TangentRun {
                case,
                plan,
                kept: kept.clone(),
            })
        })
        .collect();
    let mut computed = alignment(&tangent_runs).into_iter();
    plans
        .iter()
        .map(|plan| plan.map(|_| computed.next().expect("one result per plan")))
        .collect()
}
