//! `rotorbear plot DIR`: figures from a `simulate` or `sweep` output directory ([`run`] or
//! [`sweep`]).

mod branch;
mod map;
mod run;
mod sweep;

pub(crate) use map::draw_map;

pub(crate) use run::{plot_run_with, RunInMemory};

use crate::args::PlotArgs;
use crate::CliError;
use rotorbear::case::Case;
use rotorbear_plot::{Figure, FigureOptions, Format, PlotError};
use std::path::{Path, PathBuf};

/// Options shared by `plot`, `simulate --plot` and `sweep --plot`.
#[derive(Debug, Clone, Default)]
pub struct PlotRequest {
    /// Figures to draw; empty for the default set of the directory's kind.
    pub figures: Vec<Figure>,
    /// Formats to write.
    pub formats: Vec<Format>,
    /// Size and range overrides.
    pub options: FigureOptions,
}

impl PlotRequest {
    /// The request of `rotorbear plot`'s flags.
    pub fn from_args(a: &PlotArgs) -> Result<Self, CliError> {
        let figures = a
            .figure
            .iter()
            .map(|f| f.parse::<Figure>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(CliError::Plot)?;
        if figures.contains(&Figure::Contact) {
            return Err(CliError::Usage(
                "figure `contact` is drawn by `rotorbear contact --law L --max-interference D --out DIR`, not from a run or sweep directory".into(),
            ));
        }
        let formats = match a.format.as_str() {
            "png" => vec![Format::Png],
            "svg" => vec![Format::Svg],
            "both" => vec![Format::Png, Format::Svg],
            other => {
                return Err(CliError::Usage(format!(
                    "--format {other}: expected png, svg or both"
                )))
            }
        };
        let xlim = a
            .xlim
            .as_deref()
            .map(|s| {
                let bad =
                    || CliError::Usage(format!("--xlim {s}: expected LOW:HIGH, e.g. --xlim 0:500"));
                let (lo, hi) = s
                    .split_once(':')
                    .or_else(|| s.split_once(','))
                    .ok_or_else(bad)?;
                Ok::<_, CliError>((
                    lo.trim().parse().map_err(|_| bad())?,
                    hi.trim().parse().map_err(|_| bad())?,
                ))
            })
            .transpose()?;
        Ok(PlotRequest {
            figures,
            formats,
            options: FigureOptions {
                width: a.width,
                height: a.height,
                fmax: a.fmax,
                xlim,
                orbit_aspect: a.orbit_aspect.parse().map_err(|_| {
                    CliError::Usage(format!(
                        "--orbit-aspect {}: expected free or equal",
                        a.orbit_aspect
                    ))
                })?,
                ..FigureOptions::default()
            },
        })
    }
}

pub fn plot(a: PlotArgs) -> Result<(), CliError> {
    let req = PlotRequest::from_args(&a)?;
    let written = match &a.branch {
        Some(branch) => branch::plot_branch(&a.dir, branch, &req)?,
        None => plot_dir(&a.dir, &req)?,
    };
    if !a.quiet {
        for p in &written {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

fn missing(figure: Figure, dir: &Path, what: &str) -> CliError {
    CliError::Plot(PlotError::missing(
        figure.name(),
        format!("{} in {}", what, dir.display()),
    ))
}

fn read_csv(path: &Path) -> Option<(Vec<String>, Vec<Vec<String>>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let header: Vec<String> = lines.next()?.split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| {
            rotorbear::tables::split_csv(l)
                .into_iter()
                .map(rotorbear::tables::unquote)
                .collect()
        })
        .collect();
    Some((header, rows))
}

/// Column `name` of a CSV table, or the missing-data error naming it.
fn column(header: &[String], name: &str, figure: Figure, file: &Path) -> Result<usize, CliError> {
    header.iter().position(|h| h == name).ok_or_else(|| {
        CliError::Plot(PlotError::missing(
            figure.name(),
            format!("column `{name}` of {}", file.display()),
        ))
    })
}

/// Columns `names` of a CSV table, in order.
fn columns(
    header: &[String],
    names: &[&str],
    figure: Figure,
    file: &Path,
) -> Result<Vec<usize>, CliError> {
    names
        .iter()
        .map(|n| column(header, n, figure, file))
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or(f64::NAN)
}

/// Draws the requested figures of `dir` into `dir/figures/`; returns the files written.
pub fn plot_dir(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    if dir.join("summary.json").exists() {
        run::plot_run(dir, req)
    } else if dir.join("sweep.json").exists() {
        sweep::plot_sweep(dir, req)
    } else if dir.join("map.json").exists() {
        let mut req = req.clone();
        if req.formats.is_empty() {
            req.formats = vec![Format::Png];
        }
        map::draw_map(dir, &req)
    } else {
        Err(CliError::Usage(format!(
            "{}: neither summary.json (a `rotorbear simulate --out` directory) nor sweep.json (a `rotorbear sweep --out` directory)",
            dir.display()
        )))
    }
}

fn write(
    figure: Figure,
    dir: &Path,
    req: &PlotRequest,
    title: &str,
    draw: &dyn Fn(&FigureOptions, &Path) -> Result<(), PlotError>,
) -> Result<Vec<PathBuf>, CliError> {
    let mut out = Vec::new();
    for &format in &req.formats {
        let path = dir.join("figures").join(figure.file_name(format));
        let opts = FigureOptions {
            format,
            title: Some(title.to_string()),
            ..req.options.clone()
        };
        draw(&opts, &path).map_err(CliError::Plot)?;
        out.push(path);
    }
    Ok(out)
}

fn rpm(case: &Case) -> String {
    match (case.speed.profile, case.speed.rpm_start, case.speed.rpm_end) {
        (rotorbear::case::SpeedProfile::Ramp, Some(a), Some(b)) => format!("{a} → {b} rpm"),
        _ => format!("{} rpm", case.speed.rpm),
    }
}
