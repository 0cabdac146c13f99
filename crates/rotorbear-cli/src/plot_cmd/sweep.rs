//! The figures of a sweep's directory (`rotorbear sweep --out`).

use super::{column, columns, missing, rpm, write, PlotRequest};
use crate::CliError;
use rotorbear::sweep::Manifest;
use rotorbear::tables::Cell;
use rotorbear_plot::{
    self as plot, case_title, Axis, Bifurcation, BifurcationPoint, ClassAt, ElastoplasticBalls,
    ElastoplasticPoint, Figure, MotionClass, PeakToPeak, PeakToPeakPoint, RegimeCell, RegimeMap,
    Spectrum, SweepParameter, Waterfall, WaterfallSlice,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A sweep table `STEM.csv`, or its Parquet copy when there is no CSV (`sweep
/// --parquet-only`, `reproduce` without `--keep`), typed either way
/// ([`rotorbear::sweep::read_table`]): (the file named in messages, header, rows of cells).
/// `Ok(None)` when neither exists; a file that cannot be read is an error naming it.
type Rows = (PathBuf, Vec<String>, Vec<Vec<Cell>>);
pub(super) fn read_table(dir: &Path, stem: &str) -> Result<Option<Rows>, CliError> {
    let Some(table) = rotorbear::sweep::read_table(dir, stem)? else {
        return Ok(None);
    };
    let csv = dir.join(format!("{stem}.csv"));
    let file = if csv.is_file() {
        csv
    } else {
        dir.join(format!("{stem}.parquet"))
    };
    let rows = (0..table.rows())
        .map(|i| table.columns.iter().map(|c| c.cell(i)).collect())
        .collect();
    Ok(Some((file, table.header(), rows)))
}

/// Display name and unit of a swept case key.
pub(super) fn parameter(key: &str) -> SweepParameter {
    match key {
        "rotor.mass" => SweepParameter::rotor_mass(),
        "speed.rpm" => SweepParameter::rotational_speed(),
        "rotor.damping" => SweepParameter::new("Damping c", "N·s/m"),
        "bearing.clearance" => SweepParameter::new("Radial clearance", "m"),
        "contact.yield_stress" => SweepParameter::new("Yield stress S_y", "Pa"),
        "rotor.unbalance_eccentricity" => SweepParameter::new("Unbalance eccentricity", "m"),
        other => SweepParameter::new(other, ""),
    }
}

fn class_of(label: &str) -> MotionClass {
    label.parse().unwrap_or(MotionClass::Undetermined)
}

pub(super) fn plot_sweep(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| CliError::io(&path, e))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| CliError::Usage(format!("{}/sweep.json: {e}", dir.display())))?;
    let axes = &manifest.spec.grid.axes;
    let two_d = axes.len() == 2;
    let figures = if !req.figures.is_empty() {
        req.figures.clone()
    } else if two_d {
        vec![Figure::RegimeMap]
    } else {
        Figure::SWEEP_1D.to_vec()
    };
    let case = &manifest.spec.case;
    let swept: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut fixed: Vec<(&str, String)> = Vec::new();
    if !swept.contains(&"rotor.mass") {
        fixed.push(("M", format!("{} kg", case.rotor.mass)));
    }
    if !swept.contains(&"speed.rpm") {
        fixed.push(("N", rpm(case)));
    }
    let fixed_ref: Vec<(&str, &str)> = fixed.iter().map(|(a, b)| (*a, b.as_str())).collect();
    let title = case_title(&case.name, &fixed_ref);
    let points_path = dir.join("points.csv");
    let keep = on_main_branch;
    let mut written = Vec::new();
    let mut waterfall: Option<Waterfall> = None;
    for f in figures {
        let need_1d = || -> Result<(), CliError> {
            if two_d {
                Err(CliError::Usage(format!(
                    "figure `{}` needs a 1-D sweep; {} sweeps {} and {} (draw `regime-map`)",
                    f.name(),
                    dir.display(),
                    axes[0].key,
                    axes[1].key
                )))
            } else {
                Ok(())
            }
        };
        let points = || -> Result<(Vec<String>, Vec<Vec<Cell>>), CliError> {
            let table = read_table(dir, "points")?;
            table.map(|(_, h, rows)| (h, rows)).ok_or_else(|| {
                missing(
                    f,
                    dir,
                    "points.csv (the sweep has not finished: --resume it)",
                )
            })
        };
        let param = parameter(&axes[0].key);
        let files = match f {
            Figure::Bifurcation => {
                need_1d()?;
                let pts = bifurcation_points(dir, f, &axes[0].values)?;
                let (ph, prow) = points()?;
                let (pb, pm, pk) = (column(&ph, "branch", f, &points_path)?, column(&ph, "motion", f, &points_path)?, column(&ph, &axes[0].key, f, &points_path)?);
                let classes = prow
                    .iter()
                    .filter(|r| keep(&r[pb].text()))
                    .map(|r| ClassAt { parameter: r[pk].number(), class: class_of(&r[pm].text()) })
                    .collect();
                let b = Bifurcation { parameter: param, points: pts, classes };
                write(f, dir, req, &title, &|o, p| plot::render_bifurcation(&b, o, p))?
            }
            Figure::Waterfall | Figure::WaterfallHeatmap => {
                need_1d()?;
                // the two waterfall figures draw the same spectra: read them once
                if waterfall.is_none() {
                    waterfall = Some(read_waterfall(dir, f, param, &axes[0].values)?);
                }
                let w = waterfall.as_ref().expect("read above");
                if f == Figure::Waterfall {
                    write(f, dir, req, &title, &|o, p| plot::render_waterfall(w, o, p))?
                } else {
                    write(f, dir, req, &title, &|o, p| plot::render_waterfall_heatmap(w, o, p))?
                }
            }
            Figure::PeakToPeak => {
                need_1d()?;
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), "x_pp", "y_pp"], f, &points_path)?;
                let pp = PeakToPeak {
                    parameter: param,
                    points: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]].text()))
                        .map(|r| PeakToPeakPoint { parameter: r[c[1]].number(), x: r[c[2]].number(), y: r[c[3]].number() })
                        .collect(),
                };
                write(f, dir, req, &title, &|o, p| plot::render_peak_to_peak(&pp, o, p))?
            }
            Figure::ElastoplasticBalls => {
                need_1d()?;
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), "max_elastoplastic_balls"], f, &points_path)?;
                let e = ElastoplasticBalls {
                    parameter: param,
                    points: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]].text()))
                        .map(|r| ElastoplasticPoint { parameter: r[c[1]].number(), balls: r[c[2]].text().parse().unwrap_or(0) })
                        .collect(),
                    ball_count: Some(case.bearing.ball_count),
                };
                write(f, dir, req, &title, &|o, p| plot::render_elastoplastic_balls(&e, o, p))?
            }
            Figure::RegimeMap => {
                if !two_d {
                    return Err(CliError::Usage(format!(
                        "figure `regime-map` needs a 2-D sweep; {} sweeps only {}",
                        dir.display(),
                        axes[0].key
                    )));
                }
                let (h, rows) = points()?;
                let c = columns(&h, &["branch", axes[0].key.as_str(), axes[1].key.as_str(), "motion", "max_elastoplastic_balls", "x_pp"], f, &points_path)?;
                let map = rotorbear::sweep::map::MapSpec { sweep: manifest.spec.clone(), coarse_stride: 1 };
                let m = RegimeMap {
                    parameter_a: parameter(&axes[0].key),
                    parameter_b: parameter(&axes[1].key),
                    cells: rows
                        .iter()
                        .filter(|r| keep(&r[c[0]].text()))
                        .map(|r| RegimeCell { a: r[c[1]].number(), b: r[c[2]].number(), class: class_of(&r[c[3]].text()), elastoplastic: r[c[4]].number() > 0.0, x_pp: r[c[5]].number() })
                        .collect(),
                    curves: super::map::plot_curves(&map).unwrap_or_default(),
                    note: None,
                };
                write(f, dir, req, &title, &|o, p| plot::render_regime_map(&m, o, p))?
            }
            other => {
                return Err(CliError::Usage(format!(
                    "figure `{}` is drawn from a single run (`rotorbear simulate --out`); {} is a sweep",
                    other.name(),
                    dir.display()
                )))
            }
        };
        written.extend(files);
    }
    Ok(written)
}

/// Rows of one branch: "single" or the upward branch of a continuation.
fn on_main_branch(branch: &str) -> bool {
    branch == "single" || branch == "up"
}

/// The main branch's bifurcation points of the sweep in `dir` (its peaks table), at the swept
/// `values`.
fn bifurcation_points(
    dir: &Path,
    f: Figure,
    values: &[f64],
) -> Result<Vec<BifurcationPoint>, CliError> {
    let (p, h, rows) =
        read_table(dir, "peaks")?.ok_or_else(|| missing(f, dir, "peaks.csv or peaks.parquet"))?;
    let c = columns(&h, &["point", "branch", "axis", "value"], f, &p)?;
    Ok(rows
        .iter()
        .filter(|r| on_main_branch(&r[c[1]].text()))
        .filter_map(|r| {
            let i = r[c[0]].index()?;
            Some(BifurcationPoint {
                parameter: *values.get(i)?,
                axis: r[c[2]].text().parse::<Axis>().ok()?,
                value: r[c[3]].number(),
            })
        })
        .collect())
}

/// The main branch's spectra of the sweep in `dir` (its spectra table), one slice per swept
/// value.
fn read_waterfall(
    dir: &Path,
    f: Figure,
    parameter: SweepParameter,
    values: &[f64],
) -> Result<Waterfall, CliError> {
    let (p, h, rows) = read_table(dir, "spectra")?
        .ok_or_else(|| missing(f, dir, "spectra.csv or spectra.parquet"))?;
    let c = columns(
        &h,
        &[
            "point",
            "branch",
            "frequency_hz",
            "amplitude_x",
            "amplitude_y",
        ],
        f,
        &p,
    )?;
    let mut by_point: BTreeMap<usize, Spectrum> = BTreeMap::new();
    for r in rows.iter().filter(|r| on_main_branch(&r[c[1]].text())) {
        let Some(i) = r[c[0]].index() else { continue };
        let s = by_point.entry(i).or_default();
        s.frequency_hz.push(r[c[2]].number());
        s.amplitude_x.push(r[c[3]].number());
        s.amplitude_y.push(r[c[4]].number());
    }
    Ok(Waterfall {
        parameter,
        slices: by_point
            .into_iter()
            .filter_map(|(i, spectrum)| {
                Some(WaterfallSlice {
                    parameter: *values.get(i)?,
                    spectrum,
                })
            })
            .collect(),
    })
}
