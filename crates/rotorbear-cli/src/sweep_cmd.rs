//! `rotorbear sweep`, `rotorbear merge` and `rotorbear slurm`.

use crate::args::{resolve_case, MergeArgs, SlurmArgs, SweepArgs};
use crate::CliError;
use rotorbear::sweep::{self, Axis, Grid, PointOptions, RunOptions, Shard, SweepSpec};
use std::path::Path;

/// The sweep a set of arguments describes.
pub fn spec_of(a: &SweepArgs) -> Result<SweepSpec, CliError> {
    let case = resolve_case(&a.case)?;
    if a.param.is_empty() {
        return Err(CliError::Usage(
            "give at least one --param KEY=START:STOP:STEP (or KEY=V1,V2,…), e.g. --param rotor.mass=0.2:2.5:0.01".into(),
        ));
    }
    let axes = a
        .param
        .iter()
        .map(|p| Axis::parse(p, &case))
        .collect::<rotorbear::Result<Vec<_>>>()?;
    let points: f64 = axes.iter().map(|x| x.values.len() as f64).product();
    let point = PointOptions {
        spectrum_fmax: a.spectrum_fmax,
        spectrum_bins: a.spectrum_bins as usize,
        max_peaks: a.max_peaks as usize,
        max_poincare: a.max_poincare as usize,
    };
    if points > sweep::grid::MAX_POINTS_WITHOUT_FORCE as f64 && !a.force {
        let per = crate::bounds::sweep_bytes_per_point(&SweepSpec {
            case: case.clone(),
            grid: Grid { axes: Vec::new() },
            follow: a.follow.into(),
            point: point.clone(),
        });
        return Err(CliError::Usage(format!(
            "--param: the grid has {points:.3e} points, more than {}: {}; pass --force to run it anyway",
            sweep::grid::MAX_POINTS_WITHOUT_FORCE,
            crate::bounds::sweep_estimate(points, per, &case)
        )));
    }
    let grid = Grid::new(axes, a.force)?;
    // Every point's case must be valid: check the corners before starting.
    let last = grid.len() - 1;
    for i in [0, last] {
        grid.case_at(&case, i)?;
    }
    if a.spectrum_fmax.is_nan() || a.spectrum_fmax <= 0.0 {
        return Err(CliError::Usage(format!(
            "--spectrum-fmax {}: must be > 0 Hz",
            a.spectrum_fmax
        )));
    }
    Ok(SweepSpec {
        case,
        grid,
        follow: a.follow.into(),
        point,
    })
}

pub fn sweep(a: SweepArgs) -> Result<(), CliError> {
    let spec = spec_of(&a)?;
    let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
    let out = &a.out;
    let created = !out.exists();
    if !a.resume {
        let (first, end) = shard
            .map(|s| s.range(spec.tasks()))
            .unwrap_or((0, spec.tasks()));
        let per_task = spec.grid.len() / spec.tasks().max(1)
            * if spec.follow == sweep::Follow::Both {
                2
            } else {
                1
            };
        crate::bounds::check_sweep(&spec, out, (end - first) * per_task, a.parquet_only)?;
    }
    let bar = crate::output::progress_bar(
        a.quiet,
        "{spinner} {pos}/{len} tasks [{elapsed_precise} < {eta_precise}] {wide_bar}",
    );
    let progress = |done: u64, total: u64| {
        bar.set_length(total);
        bar.set_position(done);
    };
    let started = std::time::Instant::now();
    let result = sweep::run(
        &spec,
        out,
        &RunOptions {
            shard,
            resume: a.resume,
            companions_in_memory: a.parquet_only,
        },
        &progress,
    );
    bar.finish_and_clear();
    match result {
        Ok(done) => {
            for n in &done.notices {
                eprintln!("note: {n}");
            }
            let ran = done.ran;
            if !a.quiet {
                println!(
                    "{} points ({} tasks run now) in {:.1} s; tables in {}",
                    spec.grid.len(),
                    ran,
                    started.elapsed().as_secs_f64(),
                    out.display()
                );
            }
            if a.plot {
                let req = crate::plot_cmd::PlotRequest {
                    formats: vec![rotorbear_plot::Format::Png],
                    ..Default::default()
                };
                let figures = crate::plot_cmd::plot_dir(out, &req)?;
                if !a.quiet {
                    println!(
                        "drew {} figures in {}/figures",
                        figures.len(),
                        out.display()
                    );
                }
            }
            Ok(())
        }
        Err(e) => {
            // Input errors found before anything was computed leave nothing behind.
            if created && !out.join(".progress").exists() {
                let _ = std::fs::remove_dir_all(out);
            }
            Err(e.into())
        }
    }
}

pub fn merge(a: MergeArgs) -> Result<(), CliError> {
    if let Some(r) = crate::map_cmd::merge_if_map(&a.shards, &a.out, a.quiet) {
        return r;
    }
    sweep::merge(&a.shards, &a.out)?;
    if !a.quiet {
        println!("merged {} shards into {}", a.shards.len(), a.out.display());
    }
    Ok(())
}

fn shell_quote(s: &str) -> String {
    if s.chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

pub fn slurm(a: SlurmArgs) -> Result<(), CliError> {
    let spec = spec_of(&a.sweep)?;
    if a.sweep.parquet_only {
        return Err(CliError::Usage(
            "--parquet-only: Slurm array tasks are shards, merged from their CSV tables; drop --parquet-only".into(),
        ));
    }
    if a.tasks == 0 {
        return Err(CliError::Usage("--tasks must be ≥ 1".into()));
    }
    let other = |e: std::io::Error, p: &Path| CliError::io(p, e);
    let out = std::path::absolute(&a.sweep.out).map_err(|e| other(e, &a.sweep.out))?;
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir).map_err(|e| other(e, &dir))?;
    let exe = std::env::current_exe().map_err(CliError::CurrentExe)?;
    let case_path = dir.join("case.toml");
    std::fs::write(&case_path, spec.case.to_toml()).map_err(|e| other(e, &case_path))?;
    let mut common = vec![
        shell_quote(&exe.display().to_string()),
        "sweep".into(),
        "--quiet".into(),
        "--case".into(),
        shell_quote(&case_path.display().to_string()),
    ];
    for p in &a.sweep.param {
        common.push("--param".into());
        common.push(shell_quote(p));
    }
    if a.map {
        let extra = crate::map_cmd::slurm_words(&a, &mut common)?;
        common.extend(extra);
    }
    let follow = match a.sweep.follow {
        crate::args::FollowArg::None => "none",
        crate::args::FollowArg::Up => "up",
        crate::args::FollowArg::Down => "down",
        crate::args::FollowArg::Both => "both",
    };
    if !a.map {
        common.extend([
            "--follow".into(),
            follow.into(),
            "--spectrum-fmax".into(),
            format!("{:?}", a.sweep.spectrum_fmax),
            "--spectrum-bins".into(),
            a.sweep.spectrum_bins.to_string(),
            "--max-peaks".into(),
            a.sweep.max_peaks.to_string(),
            "--max-poincare".into(),
            a.sweep.max_poincare.to_string(),
        ]);
        if a.sweep.force {
            common.push("--force".into());
        }
    }
    let n = a.tasks;
    let partition = a
        .partition
        .as_ref()
        .map(|p| format!("#SBATCH --partition={p}\n"))
        .unwrap_or_default();
    let shards = out.join("shards");
    let sweep_script = format!(
        "#!/bin/bash\n\
         # rotorbear sweep shard K of {n}; written by `rotorbear slurm`.\n\
         #SBATCH --job-name=rotorbear-sweep\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={log}/shard-%a.log\n\
         {partition}\
         set -euo pipefail\n\
         shard={shards}/shard-$SLURM_ARRAY_TASK_ID\n\
         resume=()\n\
         if [ -f \"$shard/sweep.json\" ] || [ -f \"$shard/map.json\" ]; then resume=(--resume); fi\n\
         export RAYON_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-1}}\n\
         exec {cmd} --shard $SLURM_ARRAY_TASK_ID/{n} --out \"$shard\" \"${{resume[@]}}\"\n",
        cpus = a.cpus_per_task,
        log = dir.display(),
        shards = shell_quote(&shards.display().to_string()),
        cmd = common.join(" "),
    );
    let merge_script = format!(
        "#!/bin/bash\n\
         # Merges the {n} shards of the sweep; written by `rotorbear slurm`.\n\
         #SBATCH --job-name=rotorbear-merge\n\
         #SBATCH --output={log}/merge.log\n\
         {partition}\
         set -euo pipefail\n\
         {exe} merge --quiet --out {out} {shards}/shard-*\n\
         {plot}",
        log = dir.display(),
        exe = shell_quote(&exe.display().to_string()),
        out = shell_quote(&out.display().to_string()),
        shards = shell_quote(&shards.display().to_string()),
        plot = if a.sweep.plot {
            format!(
                "{} plot --quiet {}\n",
                shell_quote(&exe.display().to_string()),
                shell_quote(&out.display().to_string())
            )
        } else {
            String::new()
        },
    );
    let submit = format!(
        "#!/bin/bash\n\
         # Submits the shard array and the merge job that waits for it.\n\
         set -euo pipefail\n\
         cd {dir}\n\
         array=$(sbatch --parsable sweep.sbatch)\n\
         merge=$(sbatch --parsable --dependency=afterok:${{array%%;*}} merge.sbatch)\n\
         echo \"sweep array job ${{array%%;*}}, merge job ${{merge%%;*}}\"\n",
        dir = shell_quote(&dir.display().to_string()),
    );
    for (name, text) in [
        ("sweep.sbatch", &sweep_script),
        ("merge.sbatch", &merge_script),
        ("submit.sh", &submit),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| other(e, &p))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755))
                .map_err(|e| other(e, &p))?;
        }
    }
    println!(
        "wrote {0}/sweep.sbatch ({n} array tasks), {0}/merge.sbatch and {0}/submit.sh",
        dir.display()
    );
    if a.submit {
        submit_jobs(&dir)?;
    }
    Ok(())
}

/// Submits the shard array and the merge job that waits for it (`sbatch` in `dir`), and prints
/// their job ids.
fn submit_jobs(dir: &Path) -> Result<(), CliError> {
    let run = |args: &[&str]| -> Result<String, CliError> {
        let o = std::process::Command::new("sbatch")
            .args(args)
            .current_dir(dir)
            .output()
            .map_err(CliError::SbatchMissing)?;
        if !o.status.success() {
            return Err(CliError::SbatchFailed {
                args: args.join(" "),
                stderr: String::from_utf8_lossy(&o.stderr).trim().to_string(),
            });
        }
        let id = String::from_utf8_lossy(&o.stdout).trim().to_string();
        Ok(id.split(';').next().unwrap_or("").to_string())
    };
    let array = run(&["--parsable", "sweep.sbatch"])?;
    let merge = run(&[
        "--parsable",
        &format!("--dependency=afterok:{array}"),
        "merge.sbatch",
    ])?;
    println!("submitted: sweep array job {array}, merge job {merge}");
    println!("array_job_id={array}");
    println!("merge_job_id={merge}");
    Ok(())
}
