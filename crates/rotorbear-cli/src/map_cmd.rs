//! `rotorbear map`: the regime map over two parameters ([`rotorbear::sweep::map`]), its
//! figure, and the map side of `plot` and `merge`.

use crate::args::{resolve_case, MapArgs};
use crate::plot_cmd::PlotRequest;
use crate::CliError;
use rotorbear::sweep::map::{MapClass, MapSpec};
use rotorbear::sweep::map_curves::resonance_curves;
use rotorbear::sweep::map_run::{self, MapRunOptions};
use rotorbear::sweep::Shard;
use rotorbear_plot::{
    self as plot, case_title, Axis, Figure, FigureOptions, Format, MotionClass, RegimeCell,
    RegimeMap, ResonanceCurve, SweepParameter,
};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The map a set of arguments describes (every rule checked before anything is written).
pub fn spec_of(a: &MapArgs) -> Result<MapSpec, CliError> {
    let case = resolve_case(&a.case)?;
    Ok(MapSpec::new(case, &a.param, a.refine, a.coarse, a.force)?)
}

/// `rotorbear map`.
pub fn map(a: MapArgs) -> Result<(), CliError> {
    let spec = spec_of(&a)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    spec.strip(shard)?;
    let out = &a.out;
    let created = !out.exists();
    let show = !a.quiet && std::io::stderr().is_terminal();
    let bar = indicatif::ProgressBar::hidden();
    if show {
        bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {pos}/{len} points planned so far [{elapsed_precise}] {wide_bar}",
            )
            .expect("valid template"),
        );
    }
    let progress = |done: u64, total: u64| {
        bar.set_length(total);
        bar.set_position(done);
    };
    let started = std::time::Instant::now();
    let options = MapRunOptions {
        shard,
        resume: a.resume,
        csv: a.csv,
    };
    let result = map_run::run_map(&spec, out, &options, &progress);
    bar.finish_and_clear();
    let done = match result {
        Ok(d) => d,
        Err(e) => {
            // input errors found before anything was integrated leave nothing behind
            if created && !out.join(".progress").exists() {
                let _ = std::fs::remove_dir_all(out);
            }
            return Err(e.into());
        }
    };
    for n in &done.notices {
        eprintln!("note: {n}");
    }
    let (na, nb) = spec.dims();
    let seconds = started.elapsed().as_secs_f64();
    match &done.summary {
        Some(s) => {
            let figures = draw_map(out, &PlotRequest::default())?;
            if !a.quiet {
                println!(
                    "map {na} × {nb} = {} cells: {} integrated ({:.1} %, {} now) in {seconds:.1} s; {} and {} figures in {}",
                    s.cells,
                    s.integrated,
                    100.0 * s.fraction_integrated,
                    done.ran,
                    if a.csv { "points.csv" } else { "points.parquet" },
                    figures.len(),
                    out.display()
                );
            }
        }
        None => {
            if !a.quiet {
                println!(
                    "map shard: {} points ({} now) in {seconds:.1} s in {}; merge the shards with `rotorbear merge`",
                    done.points,
                    done.ran,
                    out.display()
                );
            }
        }
    }
    Ok(())
}

/// `rotorbear merge` of map shards (directories holding `map.json`); `None` when the first
/// shard is not a map.
pub fn merge_if_map(shards: &[PathBuf], out: &Path, quiet: bool) -> Option<Result<(), CliError>> {
    if !shards.first()?.join("map.json").exists() {
        return None;
    }
    Some((|| {
        let s = map_run::merge_maps(shards, out)?;
        draw_map(out, &PlotRequest::default())?;
        if !quiet {
            println!(
                "merged {} map shards into {}: {} of {} cells integrated ({:.1} %)",
                shards.len(),
                out.display(),
                s.integrated,
                s.cells,
                100.0 * s.fraction_integrated
            );
        }
        Ok(())
    })())
}

fn motion_of(c: MapClass) -> MotionClass {
    match c {
        MapClass::Period1 => MotionClass::Period(1),
        MapClass::PeriodN => MotionClass::Period(2),
        MapClass::QuasiPeriodic => MotionClass::QuasiPeriodic,
        MapClass::Chaotic => MotionClass::Chaotic,
        MapClass::Equilibrium => MotionClass::Equilibrium,
        MapClass::Undetermined | MapClass::Error => MotionClass::Undetermined,
    }
}

/// Display name and unit of a mapped key.
pub(crate) fn parameter(key: &str) -> SweepParameter {
    match key {
        "rotor.mass" => SweepParameter::rotor_mass(),
        "speed.rpm" => SweepParameter::rotational_speed(),
        other => SweepParameter::new(other, ""),
    }
}

/// The resonance curves of a map as the plot crate draws them.
pub(crate) fn plot_curves(spec: &MapSpec) -> Result<Vec<ResonanceCurve>, CliError> {
    Ok(resonance_curves(spec)?
        .into_iter()
        .map(|r| ResonanceCurve {
            label: r.label,
            axis: if r.mode == 'x' { Axis::X } else { Axis::Y },
            dashed: r.line != "1X",
            points: r.points,
        })
        .collect())
}

/// The figure's input of the finished map directory `dir`.
pub(crate) fn regime_map_of(dir: &Path) -> Result<(RegimeMap, String), CliError> {
    let (m, f, _) = map_run::read_map(dir)?;
    let axes = &m.spec.sweep.grid.axes;
    let mut cells = Vec::with_capacity(f.verdicts.len());
    for i in 0..f.na {
        for j in 0..f.nb {
            let k = i * f.nb + j;
            cells.push(RegimeCell {
                a: axes[0].values[i],
                b: axes[1].values[j],
                class: motion_of(f.verdicts[k].class),
                elastoplastic: f.verdicts[k].elastoplastic,
                x_pp: f.x_pp[k],
            });
        }
    }
    let integrated = f.integrated.iter().filter(|x| **x).count();
    let note = if integrated == cells.len() {
        format!("{} × {} cells, all integrated", f.na, f.nb)
    } else {
        format!(
            "{} × {} cells, {:.1} % integrated (adaptive)",
            f.na,
            f.nb,
            100.0 * integrated as f64 / cells.len() as f64
        )
    };
    let case = &m.spec.sweep.case;
    let swept: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut fixed: Vec<(&str, String)> = Vec::new();
    if !swept.contains(&"rotor.mass") {
        fixed.push(("M", format!("{} kg", case.rotor.mass)));
    }
    if !swept.contains(&"speed.rpm") {
        fixed.push(("N", format!("{} rpm", case.speed.rpm)));
    }
    if case.rotor.damping != 0.0 {
        fixed.push(("c", format!("{} N·s/m", case.rotor.damping)));
    }
    let fixed_ref: Vec<(&str, &str)> = fixed.iter().map(|(a, b)| (*a, b.as_str())).collect();
    let title = case_title(&case.name, &fixed_ref);
    let r = RegimeMap {
        parameter_a: parameter(&axes[0].key),
        parameter_b: parameter(&axes[1].key),
        cells,
        curves: plot_curves(&m.spec)?,
        note: Some(note),
    };
    Ok((r, title))
}

/// Draws the regime map of the map directory `dir` into `dir/figures/` (PNG and SVG unless
/// `req` names formats); returns the files written.
pub fn draw_map(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    if let Some(f) = req.figures.iter().find(|f| **f != Figure::RegimeMap) {
        return Err(CliError::Usage(format!(
            "figure `{}`: a map directory ({}) draws only `regime-map`",
            f.name(),
            dir.display()
        )));
    }
    let (r, title) = regime_map_of(dir)?;
    let formats = if req.formats.is_empty() {
        vec![Format::Png, Format::Svg]
    } else {
        req.formats.clone()
    };
    let mut out = Vec::new();
    for format in formats {
        let path = dir
            .join("figures")
            .join(Figure::RegimeMap.file_name(format));
        let opts = FigureOptions {
            format,
            title: Some(title.clone()),
            ..req.options.clone()
        };
        plot::render_regime_map(&r, &opts, &path)?;
        out.push(path);
    }
    Ok(out)
}

/// The words of a `rotorbear slurm --map` array task: `common` (the binary, `sweep`, the case
/// and the parameters) turned into a `rotorbear map` command, after checking the map and
/// that it has a strip for every array task.
pub fn slurm_words(
    a: &crate::args::SlurmArgs,
    common: &mut [String],
) -> Result<Vec<String>, CliError> {
    let map_args = MapArgs {
        case: a.sweep.case.clone(),
        param: a.sweep.param.clone(),
        out: a.sweep.out.clone(),
        refine: a.refine,
        coarse: a.coarse,
        csv: false,
        shard: None,
        resume: false,
        force: a.sweep.force,
        quiet: true,
    };
    let map = spec_of(&map_args)?;
    map.strip(Some(Shard {
        index: 1,
        count: a.tasks,
    }))?;
    common[1] = "map".into();
    let mut extra = Vec::new();
    if a.refine {
        extra.push("--refine".into());
        if let Some(c) = a.coarse {
            extra.extend(["--coarse".into(), c.to_string()]);
        }
    }
    if a.sweep.force {
        extra.push("--force".into());
    }
    Ok(extra)
}
