//! `rotorbear map`: the regime map over two parameters ([`rotorbear::sweep::map`]) and the map
//! side of `merge` and `slurm`; its figure is drawn by [`crate::plot_cmd::draw_map`].

use crate::args::{resolve_case, MapArgs};
use crate::plot_cmd::{draw_map, PlotRequest};
use crate::CliError;
use rotorbear::sweep::map::MapSpec;
use rotorbear::sweep::map_run::{self, MapRunOptions};
use rotorbear::sweep::Shard;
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
    let bar = crate::output::progress_bar(
        a.quiet,
        "{spinner} {pos}/{len} points planned so far [{elapsed_precise}] {wide_bar}",
    );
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
