//! The figures of a reproduction: which file each one is, from which directory, and drawing
//! them into the report's figure directory.

use crate::plot_cmd::{plot_dir, PlotRequest};
use crate::CliError;
use rayon::prelude::*;
use rotorbear::study::plan::{detail_dir, fig4_dir};
use rotorbear::study::Plan;
use rotorbear_plot::{Figure, Format};
use std::path::{Path, PathBuf};

/// Whether `figure` is one a detail run draws from memory (the rest read sweep tables).
pub(crate) fn is_detail_figure(figure: Figure) -> bool {
    matches!(figure, Figure::Timeseries | Figure::Panel)
}

/// Draws the sweep figures of every variant under `out` into `out/figures/` (the detail runs
/// drew theirs, from memory, when they ran); returns every figure's file name in plan order.
pub(crate) fn draw_sweep_figures(
    out: &Path,
    variants: &[&str],
    plan: &Plan,
) -> Result<Vec<String>, CliError> {
    // every figure reads its own inputs and writes its own file: drawn in parallel, listed
    // in plan order
    let jobs: Vec<(String, PathBuf, Figure)> = variants
        .iter()
        .flat_map(|name| {
            figure_plan(&out.join(name), plan)
                .into_iter()
                .map(move |(file, dir, fig)| (format!("{file}-{name}.png"), dir, fig))
        })
        .collect();
    let drawn: Vec<Result<(), CliError>> = jobs
        .par_iter()
        .map(|(file, dir, fig)| {
            if is_detail_figure(*fig) {
                return Ok(());
            }
            draw_into(*fig, &out.join("figures").join(file), |r| plot_dir(dir, r))
        })
        .collect();
    remove_empty_figure_dirs(
        jobs.iter()
            .filter(|(_, _, fig)| !is_detail_figure(*fig))
            .map(|(_, dir, _)| dir.as_path()),
    );
    let mut figures: Vec<String> = Vec::new();
    for (r, (file, _, _)) in drawn.into_iter().zip(&jobs) {
        r?;
        figures.push(file.clone());
    }
    Ok(figures)
}

/// Draws `figure` as PNG with `draw` (into its run's or sweep's `figures/`) and moves it to
/// `target` — moved, not copied: one full-resolution file per figure. The `figures/` it leaves
/// empty is removed by [`remove_empty_figure_dirs`] once every figure drawing into it is done
/// (figures of one sweep are drawn in parallel: removing it here could pull it from under
/// another one's write).
pub(crate) fn draw_into(
    figure: Figure,
    target: &Path,
    draw: impl FnOnce(&PlotRequest) -> Result<Vec<PathBuf>, CliError>,
) -> Result<(), CliError> {
    let req = PlotRequest {
        figures: vec![figure],
        formats: vec![Format::Png],
        ..Default::default()
    };
    let drawn = draw(&req)?;
    std::fs::rename(&drawn[0], target).map_err(|e| CliError::io(target, e))?;
    rotorbear_plot::move_thumbnail(&drawn[0], target);
    Ok(())
}

/// Removes the `figures/` of each of `dirs` where [`draw_into`] left it empty.
pub(crate) fn remove_empty_figure_dirs<'a>(dirs: impl IntoIterator<Item = &'a Path>) {
    for d in dirs {
        // not empty (a figure the user drew there) or absent: left as it is
        let _ = std::fs::remove_dir(d.join("figures"));
    }
}

/// (figure file in the report, source directory, figure) for one variant.
pub(crate) fn figure_plan(root: &Path, plan: &Plan) -> Vec<(String, PathBuf, Figure)> {
    let mut v = Vec::new();
    for m in plan.fig3_masses {
        v.push((
            format!("fig03-timeseries-mass-{m}kg"),
            detail_dir(root, "mass", *m),
            Figure::Timeseries,
        ));
    }
    for n in plan.fig4_speeds {
        v.push((
            format!("fig04-timeseries-1.5kg-{n}rpm"),
            fig4_dir(root, *n),
            Figure::Timeseries,
        ));
    }
    let mass = root.join("mass");
    v.push((
        "fig05-waterfall-mass".into(),
        mass.clone(),
        Figure::Waterfall,
    ));
    v.push((
        "fig05-waterfall-heatmap-mass".into(),
        mass.clone(),
        Figure::WaterfallHeatmap,
    ));
    v.push((
        "fig06-peak-to-peak-mass".into(),
        mass.clone(),
        Figure::PeakToPeak,
    ));
    v.push((
        "fig07-bifurcation-mass".into(),
        mass.clone(),
        Figure::Bifurcation,
    ));
    for (i, m) in plan.mass_details.iter().enumerate() {
        let fig = if i < 5 { "fig08" } else { "fig09" };
        v.push((
            format!("{fig}-panel-mass-{m}kg"),
            detail_dir(root, "mass", *m),
            Figure::Panel,
        ));
    }
    let speed = root.join("speed");
    v.push((
        "fig10-waterfall-speed".into(),
        speed.clone(),
        Figure::Waterfall,
    ));
    v.push((
        "fig10-waterfall-heatmap-speed".into(),
        speed.clone(),
        Figure::WaterfallHeatmap,
    ));
    v.push((
        "fig11-peak-to-peak-speed".into(),
        speed.clone(),
        Figure::PeakToPeak,
    ));
    v.push((
        "fig12-bifurcation-speed".into(),
        speed.clone(),
        Figure::Bifurcation,
    ));
    for (i, n) in plan.speed_details.iter().enumerate() {
        let fig = match i {
            0..=4 => "fig13",
            5..=9 => "fig14",
            _ => "fig15",
        };
        v.push((
            format!("{fig}-panel-speed-{n}rpm"),
            detail_dir(root, "speed", *n),
            Figure::Panel,
        ));
    }
    v.push((
        "fig16a-elastoplastic-balls-mass".into(),
        mass,
        Figure::ElastoplasticBalls,
    ));
    v.push((
        "fig16b-elastoplastic-balls-speed".into(),
        speed,
        Figure::ElastoplasticBalls,
    ));
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in for a figure drawing: writes `name` into `dir/figures/` (creating it, as
    /// the plot writer does) and returns its path.
    fn draw_file(dir: &Path, name: &str) -> Result<Vec<PathBuf>, CliError> {
        let figures = dir.join("figures");
        std::fs::create_dir_all(&figures).unwrap();
        let f = figures.join(name);
        std::fs::write(&f, name).unwrap();
        Ok(vec![f])
    }

    /// The regression of a race seen once: `draw_into` used to remove the `figures/` it had
    /// emptied, while another figure of the same sweep, drawn in parallel, could be writing
    /// there. It must leave the directory to [`remove_empty_figure_dirs`], which runs after
    /// all drawing and removes only what is empty.
    #[test]
    fn moving_a_figure_out_leaves_its_directory_until_all_drawing_is_done() {
        let tmp = tempfile::tempdir().unwrap();
        let (sweep, other, report) = (
            tmp.path().join("sweep"),
            tmp.path().join("other"),
            tmp.path().join("report"),
        );
        std::fs::create_dir_all(&report).unwrap();
        draw_into(Figure::Bifurcation, &report.join("a.png"), |_| {
            draw_file(&sweep, "a.png")
        })
        .unwrap();
        assert_eq!(std::fs::read(report.join("a.png")).unwrap(), b"a.png");
        // emptied, still there: a figure of the same sweep drawn now writes into it
        assert!(sweep.join("figures").is_dir());
        assert_eq!(std::fs::read_dir(sweep.join("figures")).unwrap().count(), 0);
        // a directory holding a user's own figure is not emptied, nor removed
        draw_file(&other, "mine.png").unwrap();
        remove_empty_figure_dirs([sweep.as_path(), other.as_path(), report.as_path()]);
        assert!(!sweep.join("figures").exists());
        assert!(other.join("figures").join("mine.png").is_file());
        assert!(report.join("a.png").is_file());
    }

    #[test]
    fn a_failed_drawing_moves_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("b.png");
        let e = draw_into(Figure::Waterfall, &target, |_| {
            Err(CliError::Usage("no data".into()))
        })
        .unwrap_err();
        assert!(e.to_string().contains("no data"), "{e}");
        assert!(!target.exists());
    }
}
