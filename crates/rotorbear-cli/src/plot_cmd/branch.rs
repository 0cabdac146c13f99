//! `rotorbear plot SWEEP_DIR --branch BRANCH_DIR`: a continued branch of periodic orbits over
//! a 1-D sweep's brute-force bifurcation diagram (`figures/bifurcation-branch.png|svg`).

use super::sweep::{parameter, read_table};
use super::{columns, missing, PlotRequest};
use crate::CliError;
use rotorbear::sweep::Manifest;
use rotorbear_plot::{self as plot, case_title, Axis, Bifurcation, BifurcationPoint, Figure};
use std::path::{Path, PathBuf};

/// Draws the overlay into `dir/figures/`; returns the files written.
pub(super) fn plot_branch(
    dir: &Path,
    branch_dir: &Path,
    req: &PlotRequest,
) -> Result<Vec<PathBuf>, CliError> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|_| {
        CliError::Usage(format!(
            "--branch needs a 1-D sweep directory: {} has no sweep.json (a `rotorbear sweep --out` directory)",
            dir.display()
        ))
    })?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| CliError::Usage(format!("{}/sweep.json: {e}", dir.display())))?;
    let axes = &manifest.spec.grid.axes;
    if axes.len() != 1 {
        return Err(CliError::Usage(format!(
            "--branch needs a 1-D sweep; {} sweeps {} keys",
            dir.display(),
            axes.len()
        )));
    }
    let (branch_key, branch) = crate::orbit_cmd::read_branch(branch_dir)?;
    let key = &axes[0].key;
    if &branch_key != key {
        return Err(CliError::Usage(format!(
            "--branch {}: the branch is continued in {branch_key}, the sweep {} sweeps {key}",
            branch_dir.display(),
            dir.display()
        )));
    }
    let f = Figure::Bifurcation;
    let (p, h, rows) =
        read_table(dir, "peaks")?.ok_or_else(|| missing(f, dir, "peaks.csv or peaks.parquet"))?;
    let c = columns(&h, &["point", "axis", "value"], f, &p)?;
    let values = &axes[0].values;
    // Every branch of the sweep (single, or up and down of a --follow sweep): hysteresis shows
    // as two sets of peaks over one parameter range.
    let points: Vec<BifurcationPoint> = rows
        .iter()
        .filter_map(|r| {
            Some(BifurcationPoint {
                parameter: *values.get(r[c[0]].index()?)?,
                axis: r[c[1]].text().parse::<Axis>().ok()?,
                value: r[c[2]].number(),
            })
        })
        .collect();
    let sweep = Bifurcation {
        parameter: parameter(key),
        points,
        classes: Vec::new(),
    };
    let title = case_title(&manifest.spec.case.name, &[]);
    let mut written = Vec::new();
    for &format in &req.formats {
        let out = dir
            .join("figures")
            .join(format!("bifurcation-branch.{}", format.extension()));
        let opts = plot::FigureOptions {
            format,
            title: Some(title.clone()),
            ..req.options.clone()
        };
        plot::render_bifurcation_branch(&sweep, &branch, &opts, &out).map_err(CliError::Plot)?;
        written.push(out);
    }
    Ok(written)
}
