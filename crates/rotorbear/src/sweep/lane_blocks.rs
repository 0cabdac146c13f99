//! Sweep points simulated together in SIMD lanes ([`crate::ensemble`]).
//!
//! Points without continuation are independent, so a worker takes a block of up to
//! [`LANES`] consecutive tasks, simulates the points of one family together and analyses each
//! on its own. A lane computes exactly what the scalar path computes, so the rows are the same
//! bytes as [`super::evaluate_point`]'s whatever the block boundaries, the thread count or the
//! shard split; only the `timing` table (wall time, which is never reproducible) differs: a
//! point's wall time there is its share of the block's simulation and variational integration
//! plus its own analyses.
//!
//! The alignment indices and tangent exponent (the variational equations over the steady
//! window, where the analysis asks for them) are integrated in lanes as well
//! ([`crate::ensemble::alignment`], the same bits as the scalar integration); the other
//! analyses (spectrum, sections, period test, classification, computed by
//! [`crate::analysis::analyze`] exactly as for a scalar run) stay per point and scalar.

use super::point::{reduce_point, PointResult};
use super::SweepSpec;
use crate::analysis;
use crate::case::Case;
use crate::ensemble::{self, LANES};
use crate::simulate::Recorder;
use std::sync::atomic::{AtomicBool, Ordering};

static LANES_ON: AtomicBool = AtomicBool::new(true);

/// Turns the lane path of sweeps on or off for this process (on by default). The tables are
/// the same bytes either way; this exists to measure the two paths against each other (the
/// crate's benchmarks), so it is there only with the `bench-internals` feature.
#[cfg(feature = "bench-internals")]
pub fn set_lanes_enabled(on: bool) {
    LANES_ON.store(on, Ordering::Relaxed);
}

/// Whether sweeps simulate points in lanes (`set_lanes_enabled`).
fn lanes_enabled() -> bool {
    LANES_ON.load(Ordering::Relaxed)
}

/// Tasks a worker takes at once: up to [`LANES`] when the points can share lanes, but no more
/// than an even share of `remaining` tasks over `threads`, so small sweeps still use every
/// thread.
pub(crate) fn block_size(spec: &SweepSpec, remaining: u64, threads: usize) -> u64 {
    if spec.follow != super::Follow::None || !lanes_enabled() {
        return 1;
    }
    remaining
        .div_ceil(threads.max(1) as u64)
        .clamp(1, LANES as u64)
}

/// The rows of tasks `first..end` of a sweep without continuation (one point per task).
pub(crate) fn run_point_block(spec: &SweepSpec, first: u64, end: u64) -> Vec<Vec<PointResult>> {
    let indices: Vec<u64> = (first..end).collect();
    run_point_list(spec, &indices)
}

/// The rows of the grid points `indices` of a sweep without continuation, simulated together
/// in lanes (the rows of [`SweepSpec::run_task`] at those points, whatever the list).
pub(crate) fn run_point_list(spec: &SweepSpec, indices: &[u64]) -> Vec<Vec<PointResult>> {
    let started = std::time::Instant::now();
    let cases: Vec<crate::Result<Case>> = indices
        .iter()
        .map(|&i| spec.grid.case_at(&spec.case, i))
        .collect();
    let ok: Vec<&Case> = cases.iter().filter_map(|c| c.as_ref().ok()).collect();
    let mut recorders: Vec<Recorder> = ok
        .iter()
        .map(|c| Recorder::for_run(c, analysis::window_start(c), 1))
        .collect();
    let mut runs = ensemble::Run::each(ok.iter().copied(), &mut recorders);
    let (reports, kept) = ensemble::run_keeping(&mut runs);
    drop(runs);
    // the variational equations of the points whose analyses integrate them, in lanes too
    // (the failed runs' empty records ask for none)
    let windows: Vec<(&Case, &[crate::simulate::StoredSample])> = ok
        .iter()
        .zip(&reports)
        .zip(&recorders)
        .map(|((&case, report), rec)| match report {
            Ok(_) => (case, &rec.samples[..]),
            Err(_) => (case, &[][..]),
        })
        .collect();
    let mut given = ensemble::alignment_all_kept(&windows, &kept).into_iter();
    drop(kept);
    drop(windows);
    let simulation_share = started.elapsed().as_secs_f64() / indices.len() as f64;
    let mut reports = reports.into_iter();
    let mut recorders = recorders.into_iter();
    indices
        .iter()
        .zip(&cases)
        .map(|(&index, case)| {
            let started = std::time::Instant::now();
            let outcome = case.as_ref().map_err(|e| e.to_string()).and_then(|case| {
                let report = reports.next().expect("one report per run");
                let rec = recorders.next().expect("one recorder per run");
                let indices = given.next().expect("one entry per run");
                report
                    .and_then(|r| reduce_point(case, &r, &rec.samples, &spec.point, indices))
                    .map_err(|e| e.to_string())
            });
            let mut r = outcome.unwrap_or_else(PointResult::failed);
            r.point = index;
            r.branch = "single".into();
            r.params = spec.grid.point(index);
            r.wall_seconds = simulation_share + started.elapsed().as_secs_f64();
            vec![r]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_blocks_give_the_rows_of_the_scalar_points_whatever_the_block_split() {
        let mut case = crate::simulate::short_paper_case("0.3");
        case.set("rotor.damping", "30").unwrap();
        // 0.0 kg fails validation: an error row inside a block
        let spec = SweepSpec::one_axis(case, "rotor.mass=1.2,0.0,1.5,1.8,2.1,2.4").unwrap();
        // the timing table (index 4) holds wall times
        let text = |rows: Vec<Vec<PointResult>>| -> Vec<String> {
            let rows: Vec<PointResult> = rows.into_iter().flatten().collect();
            let tables = PointResult::tables(&rows, &spec.schemas());
            tables[..4]
                .iter()
                .map(crate::tables::Table::csv_rows)
                .collect()
        };
        let scalar_rows: Vec<Vec<PointResult>> = (0..6).map(|t| spec.run_task(t)).collect();
        // the exponent is computed (from the lane trajectory, as from a scalar one)
        let ok: Vec<&PointResult> = scalar_rows
            .iter()
            .flatten()
            .filter(|r| r.status == "ok")
            .collect();
        assert_eq!(ok.len(), 5);
        assert!(ok.iter().all(|r| r.lyapunov_exponent.is_finite()));
        let scalar = text(scalar_rows);
        let whole = text(run_point_block(&spec, 0, 6));
        let mut split = run_point_block(&spec, 0, 2);
        split.extend(run_point_block(&spec, 2, 6));
        assert_eq!(whole, scalar);
        assert_eq!(text(split), scalar);
    }
}
