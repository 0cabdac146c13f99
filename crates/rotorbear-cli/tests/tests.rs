//! Integration tests of the `rotorbear` binary (one test binary, as in ripgrep).

mod browser;
mod keys;
mod map;
mod orbit;
mod reliability;
mod util;

use std::path::{Path, PathBuf};
use std::process::Command;
use util::{rotorbear, stderr, stdout, Cmd};

#[test]
fn simulate_writes_timeseries_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    rotorbear("simulate --case paper-6804 --set simulation.duration=0.1 --set rotor.mass=1.5 --decimate 10").out(&out).ok();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "x_mean",
        "x_pp",
        "y_mean",
        "y_pp",
        "max_elastoplastic_balls",
        "max_q",
        "shaft_frequency_hz",
        "cage_frequency_hz",
        "ball_pass_frequency_hz",
        "final_state",
        "steps",
        "wall_seconds",
        "case",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["steps"], 3000);
    assert_eq!(summary["case"]["rotor"]["mass"], 1.5);
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = ts.lines();
    assert_eq!(lines.next().unwrap(), "t,x,vx,y,vy,elastoplastic_balls");
    assert_eq!(lines.count(), 301, "every 10th of 3001 samples");
    // No partial files left behind.
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.ends_with(".partial"), "{name}");
    }
}

/// `--timeseries parquet` holds the CSV's values; `analyze` and `plot` read either file, and
/// re-analysing the two gives the same bytes.
#[test]
fn parquet_time_series_hold_the_csv_values_and_analyze_and_plot_read_them() {
    let dir = tempfile::tempdir().unwrap();
    let run = |format: &str| {
        let out = dir.path().join(format);
        let o =
            rotorbear("simulate --set simulation.duration=0.3 --set rotor.mass=1.6 --timeseries")
                .arg(format)
                .out(&out)
                .ok();
        assert!(stdout(&o).contains(&format!("timeseries.{format}")));
        out
    };
    let (csv, pq) = (run("csv"), run("parquet"));
    assert!(!pq.join("timeseries.csv").exists());
    let a = rotorbear::timeseries::read_csv(&csv.join("timeseries.csv")).unwrap();
    let b = rotorbear::timeseries::read_parquet(&pq.join("timeseries.parquet")).unwrap();
    assert_eq!(a.len(), 9001);
    assert_eq!(a, b);
    let size = |p: PathBuf| std::fs::metadata(p).unwrap().len();
    assert!(
        size(pq.join("timeseries.parquet")) * 2 < size(csv.join("timeseries.csv")),
        "Parquet should be well under half the CSV"
    );
    for d in [&csv, &pq] {
        rotorbear("analyze").arg(d).words("--quiet").ok();
    }
    assert_eq!(
        std::fs::read(csv.join("analysis.json")).unwrap(),
        std::fs::read(pq.join("analysis.json")).unwrap()
    );
    rotorbear("plot").arg(&pq).words("--figure timeseries").ok();
    assert!(png_width(&pq.join("figures/timeseries.png")) >= 1600);
    // a file that is not a time series: a clear error naming it
    std::fs::write(pq.join("timeseries.parquet"), b"not parquet").unwrap();
    rotorbear("analyze").arg(&pq).fails(2, "timeseries.parquet");
    rotorbear("simulate --timeseries hdf5").exits(2);
}

#[test]
fn the_summary_repeats_the_resolved_case_so_a_run_can_be_repeated() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    rotorbear("simulate --set simulation.duration=0.05 --set speed.rpm=3000 --summary-only")
        .out(&a)
        .ok();
    assert!(!a.join("timeseries.csv").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    let case: rotorbear::case::Case = serde_json::from_value(summary["case"].clone()).unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, case.to_toml()).unwrap();
    let b = dir.path().join("b");
    rotorbear("simulate --case")
        .arg(&file)
        .words("--summary-only")
        .out(&b)
        .ok();
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["final_state"], again["final_state"]);
}

fn assert_input_error(args: &[&str], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut full: Vec<&str> = args.to_vec();
    full.extend(["--out", out.to_str().unwrap()]);
    let o = rotorbear("").args(&full).exits(2);
    let msg = stderr(&o);
    assert!(
        msg.contains(needle),
        "{args:?}: message `{msg}` lacks `{needle}`"
    );
    assert!(!out.exists(), "{args:?} left an output directory behind");
}

#[test]
fn bad_input_is_a_clear_error_with_exit_code_2_and_no_output() {
    let s = |kv: &'static str| vec!["simulate", "--set", kv];
    assert_input_error(&s("rotor.mass=0"), "rotor.mass");
    assert_input_error(&s("rotor.mass=-1"), "must be > 0");
    assert_input_error(&s("bearing.ball_count=2"), "at least 3 balls");
    assert_input_error(&s("bearing.ball_diameter=0.008"), "do not fit");
    assert_input_error(&s("bearing.ball_count=30"), "do not fit");
    assert_input_error(&s("rotor.damping=nan"), "finite");
    assert_input_error(&s("speed.rpm=inf"), "speed.rpm");
    assert_input_error(&s("rotor.colour=3"), "unknown case key `rotor.colour`");
    assert_input_error(&s("contact.law=plastic"), "plastic");
    assert_input_error(&s("rotor.mass"), "KEY=VALUE");
    assert_input_error(&["simulate", "--case", "paper-6805"], "no built-in case");
    // the whole study too: an invalid override stops it before it writes anything
    assert_input_error(
        &["reproduce", "--quick", "--quiet", "--set", "rotor.mass=-1"],
        "must be > 0",
    );
    assert_input_error(
        &["reproduce", "--quick", "--quiet", "--damping=-5"],
        "rotor.damping",
    );
    // RK4 far beyond its stability limit: the interference outgrows the ball radius.
    assert_input_error(
        &[
            "simulate",
            "--set",
            "solver.dt=5e-3",
            "--set",
            "analysis.lyapunov_interval=1e-2",
            "--set",
            "simulation.duration=1",
        ],
        "exceeds the ball radius",
    );
}

/// DOPRI5 reports its located switches in summary.json, rejects few steps on the damped paper
/// case, and a run beyond its step budget stops with exit 2 naming the key, the time and the
/// step, leaving no output behind.
#[test]
fn dopri5_reports_its_switches_and_stops_at_its_step_budget() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    rotorbear("simulate --summary-only --quiet --set solver.method=dopri5 --set rotor.damping=100 --set simulation.duration=0.5").out(&out).exits(0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let n = |k: &str| {
        summary[k]
            .as_u64()
            .unwrap_or_else(|| panic!("{k}: {summary}"))
    };
    // every ball closes and opens its contact about once per cage turn (16.9 Hz at 2500 rpm)
    assert!(n("events") > 100, "{summary}");
    let tried = n("steps") + n("rejected_steps");
    assert!(
        n("rejected_steps") * 20 < tried,
        "{} of {tried} rejected",
        n("rejected_steps")
    );
    assert_input_error(
        &[
            "simulate",
            "--set",
            "solver.method=dopri5",
            "--set",
            "solver.max_steps=300",
            "--set",
            "simulation.duration=0.1",
        ],
        "300 steps (accepted, rejected and restarts; `solver.max_steps`), the last of",
    );
}

#[test]
fn a_case_file_with_an_unknown_field_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let text = rotorbear::case::Case::builtin("paper-6804")
        .unwrap()
        .to_toml()
        .replace("[speed]", "[speed]\nrmp = 3");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).unwrap();
    assert_input_error(&["simulate", "--case", file.to_str().unwrap()], "rmp");
    assert!(Path::new(&file).exists());
}

#[test]
fn unknown_flags_exit_with_code_2() {
    rotorbear("simulate --speed 3").exits(2);
    rotorbear("frobnicate").exits(2);
}

const DETERMINISTIC_TABLES: [&str; 8] = [
    "points.csv",
    "peaks.csv",
    "poincare.csv",
    "spectra.csv",
    "points.parquet",
    "peaks.parquet",
    "poincare.parquet",
    "spectra.parquet",
];

/// The arguments of a quiet, damped sweep over `masses` (a `--param` range) with runs of
/// `duration` (a `--set`) into `out`: the range at index 3, the duration at 5.
fn sweep_args(out: &Path, masses: &str, duration: &str) -> Vec<String> {
    let mut args: Vec<String> = ["sweep", "--quiet", "--param", masses, "--set", duration]
        .map(String::from)
        .into();
    args.extend(["--set", "rotor.damping=50", "--out"].map(String::from));
    args.push(out.to_str().unwrap().to_string());
    args
}

/// A small, quick sweep: 8 masses, short runs.
fn small_sweep_args(out: &Path) -> Vec<String> {
    sweep_args(out, "rotor.mass=1.0:1.7:0.1", "simulation.duration=0.3")
}

fn with_threads(args: &[String], threads: &str) -> Cmd {
    rotorbear("").args(args).env("RAYON_NUM_THREADS", threads)
}

fn assert_same_tables(a: &Path, b: &Path) {
    for t in DETERMINISTIC_TABLES {
        let x = std::fs::read(a.join(t)).unwrap_or_else(|e| panic!("{}: {e}", a.join(t).display()));
        let y = std::fs::read(b.join(t)).unwrap_or_else(|e| panic!("{}: {e}", b.join(t).display()));
        assert!(
            x == y,
            "{t} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn sweeps_are_byte_identical_on_one_thread_and_many() {
    let dir = tempfile::tempdir().unwrap();
    let (one, many) = (dir.path().join("one"), dir.path().join("many"));
    with_threads(&small_sweep_args(&one), "1").ok();
    with_threads(&small_sweep_args(&many), "4").ok();
    assert_same_tables(&one, &many);
    let points = std::fs::read_to_string(one.join("points.csv")).unwrap();
    let mut lines = points.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("point,branch,rotor.mass,x_mean,x_pp"),
        "{header}"
    );
    assert_eq!(lines.clone().count(), 8);
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    // an integral mass is written as a person writes it (issue 30), not `1e0`
    assert_eq!(first[2], "1");
    assert!(points.contains(",ok,"), "every point succeeded");
    assert!(one.join("timing.csv").exists());
}

#[test]
fn shards_merge_into_the_single_machine_tables() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    rotorbear("").args(small_sweep_args(&whole)).ok();
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("shard-{k}"));
        let mut args = small_sweep_args(&d);
        args.extend(["--shard".into(), format!("{k}/3")]);
        rotorbear("").args(&args).ok();
        shard_dirs.push(d);
    }
    let merged = dir.path().join("merged");
    let mut args = vec![
        "merge".to_string(),
        "--out".into(),
        merged.to_str().unwrap().into(),
    ];
    args.extend(
        shard_dirs
            .iter()
            .rev()
            .map(|d| d.to_str().unwrap().to_string()),
    );
    rotorbear("").args(&args).ok();
    assert_same_tables(&whole, &merged);
    // Missing shard, and a shard of another sweep, are refused.
    rotorbear("merge")
        .out(dir.path().join("m2"))
        .arg(&shard_dirs[0])
        .arg(&shard_dirs[2])
        .fails(2, "missing");
    let other = dir.path().join("other");
    let mut args = small_sweep_args(&other);
    args.extend([
        "--set".into(),
        "speed.rpm=3000".into(),
        "--shard".into(),
        "2/3".into(),
    ]);
    rotorbear("").args(&args).ok();
    rotorbear("merge")
        .out(dir.path().join("m3"))
        .arg(&shard_dirs[0])
        .arg(&other)
        .arg(&shard_dirs[2])
        .fails(2, "different sweep");
}

#[test]
fn a_sweep_killed_midway_resumes_to_the_uninterrupted_tables() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    let mk = |out: &Path| {
        let mut a = small_sweep_args(out);
        a[3] = "rotor.mass=0.5:2.4:0.1".into(); // 20 points
        a
    };
    rotorbear("").args(mk(&reference)).ok();
    let killed = dir.path().join("killed");
    let mut child = with_threads(&mk(&killed), "2").command().spawn().unwrap();
    // Wait until a few tasks are on disk, then SIGKILL.
    let progress = killed.join(".progress");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let done = std::fs::read_to_string(&progress)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if done >= 3 || std::time::Instant::now() > deadline {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !killed.join("points.csv").exists(),
        "the run was killed before it finished"
    );
    // Resuming with other arguments is refused; with the same ones it completes.
    let mut wrong = mk(&killed);
    wrong.extend(["--resume".into(), "--set".into(), "speed.rpm=3000".into()]);
    rotorbear("").args(&wrong).exits(2);
    let mut args = mk(&killed);
    args.push("--resume".into());
    rotorbear("").args(&args).ok();
    assert_same_tables(&reference, &killed);
    assert!(!progress.exists());
}

#[test]
fn continuation_both_ways_marks_every_point() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("both");
    let mut args = small_sweep_args(&out);
    args.extend(["--follow".into(), "both".into()]);
    rotorbear("").args(&args).ok();
    let points = std::fs::read_to_string(out.join("points.csv")).unwrap();
    let rows: Vec<&str> = points.lines().skip(1).collect();
    assert_eq!(rows.len(), 16, "8 points, two branches");
    assert_eq!(rows.iter().filter(|r| r.contains(",up,")).count(), 8);
    assert!(
        rows.iter()
            .all(|r| r.contains(",true,") || r.contains(",false,")),
        "{points}"
    );
}

#[test]
fn bad_sweep_input_is_refused_with_exit_code_2_and_nothing_written() {
    for (param, needle) in [
        ("rotor.mass=2:1:0.1", "inverted"),
        ("rotor.mass=1:2:0", "STEP must be > 0"),
        ("rotor.mass=", "not a number"),
        ("rotor.colour=1:2:0.5", "unknown case key"),
        ("contact.law=1,2", "not a numeric case key"),
        ("rotor.mass=-1,1", "rotor.mass"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("s");
        let o = rotorbear("sweep --param").arg(param).out(&out).exits(2);
        assert!(stderr(&o).contains(needle), "{param}: {}", stderr(&o));
        assert!(!out.exists(), "{param} left output behind");
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big");
    rotorbear("sweep --param rotor.mass=0:1:1e-4 --param speed.rpm=0:10000:1")
        .out(&out)
        .fails(2, "--force");
    assert!(!out.exists());
}

/// Held by a test for as long as it uses the cluster: scripts/slurm-local.sh restarts the
/// daemons, so two Slurm tests must not overlap.
static SLURM: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts the one-node Slurm of scripts/slurm-local.sh and returns the guard that keeps other
/// Slurm tests out until the caller drops it; or why it cannot, outside CI.
fn slurm_available() -> Result<std::sync::MutexGuard<'static, ()>, String> {
    let guard = SLURM
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/slurm-local.sh");
    let o = Command::new("bash")
        .arg(&script)
        .output()
        .map_err(|e| format!("cannot run bash: {e}"))?;
    match o.status.code() {
        Some(0) => Ok(guard),
        code => Err(format!(
            "scripts/slurm-local.sh exited with {code:?}: {}{}",
            stdout(&o),
            String::from_utf8_lossy(&o.stderr)
        )),
    }
}

/// [`slurm_available`] for a test: the guard, or `None` after printing why the test is skipped
/// (outside CI only: in CI a missing Slurm fails the test).
fn slurm_or_skip() -> Option<std::sync::MutexGuard<'static, ()>> {
    match slurm_available() {
        Ok(guard) => Some(guard),
        Err(why) => {
            if std::env::var_os("CI").is_some() {
                panic!("Slurm must run in CI: {why}");
            }
            eprintln!("SKIPPED: Slurm cannot be started here: {why}");
            None
        }
    }
}

fn wait_for_job(id: &str) -> String {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(600);
    loop {
        let o = Command::new("scontrol")
            .args(["show", "job", "-o", id])
            .output()
            .unwrap();
        let text = stdout(&o);
        let active = [
            "PENDING",
            "RUNNING",
            "CONFIGURING",
            "COMPLETING",
            "REQUEUED",
        ]
        .iter()
        .any(|s| text.contains(&format!("JobState={s}")));
        if !active {
            return text;
        }
        assert!(
            std::time::Instant::now() < deadline,
            "job {id} did not finish: {text}"
        );
        std::thread::sleep(std::time::Duration::from_millis(500));
    }
}

#[test]
fn a_sweep_runs_through_a_real_slurm_job_array_and_merges_like_a_local_run() {
    let Some(_cluster) = slurm_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let local = dir.path().join("local");
    rotorbear("").args(small_sweep_args(&local)).ok();
    let cluster = dir.path().join("cluster");
    let mut args = small_sweep_args(&cluster);
    args[0] = "slurm".into();
    args.extend(["--tasks".into(), "3".into(), "--submit".into()]);
    let o = rotorbear("").args(&args).ok();
    let stdout = stdout(&o);
    let id = |key: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("no {key} in {stdout}"))
            .to_string()
    };
    let (array, merge) = (id("array_job_id="), id("merge_job_id="));
    let a = wait_for_job(&array);
    assert_eq!(a.matches("JobState=COMPLETED").count(), 3, "{a}");
    let m = wait_for_job(&merge);
    assert!(
        m.contains("JobState=COMPLETED") && m.contains("ExitCode=0:0"),
        "{m}"
    );
    // The merge ran only after every array task had ended (afterok).
    let field = |text: &str, key: &str| -> Vec<String> {
        text.split_whitespace()
            .filter_map(|w| w.strip_prefix(key))
            .map(str::to_string)
            .collect()
    };
    let last_end = field(&a, "EndTime=").into_iter().max().unwrap();
    let merge_start = field(&m, "StartTime=").into_iter().next().unwrap();
    assert!(
        merge_start >= last_end,
        "merge started {merge_start}, array ended {last_end}"
    );
    for k in 1..=3 {
        assert!(cluster
            .join(format!("shards/shard-{k}/points.csv"))
            .exists());
    }
    assert_same_tables(&local, &cluster);
}

/// Standard base64 (RFC 4648) decoding, for the images inlined in report.html.
fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    } as u32;
    let bytes: Vec<u8> = s.bytes().filter(|c| *c != b'=').collect();
    let mut out = Vec::new();
    for chunk in bytes.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0, |n, (i, c)| n | val(*c) << (18 - 6 * i));
        out.extend(&n.to_be_bytes()[1..chunk.len()]);
    }
    out
}

/// Every one of `figures` is a PNG in `dir/figures/` at least 1600 px wide.
fn assert_full_size_figures(dir: &Path, figures: &[&str]) {
    for f in figures {
        assert!(
            png_width(&dir.join(format!("figures/{f}.png"))) >= 1600,
            "{f}"
        );
    }
}

fn png_width(path: &Path) -> u32 {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[1..4], b"PNG", "{} is not a PNG", path.display());
    u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]])
}

#[test]
fn plot_draws_every_figure_of_a_run_and_names_missing_data() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    rotorbear("simulate --set simulation.duration=0.4 --set rotor.damping=100")
        .out(&run)
        .words("--plot")
        .ok();
    assert_full_size_figures(
        &run,
        &[
            "timeseries",
            "orbit",
            "phase",
            "poincare",
            "spectrum",
            "panel",
        ],
    );
    rotorbear("plot")
        .arg(&run)
        .words("--figure spectrum --format both --fmax 500")
        .ok();
    let svg = std::fs::read_to_string(run.join("figures/spectrum.svg")).unwrap();
    assert!(
        svg.contains("Frequency") && svg.contains("µm"),
        "axis labels with units"
    );
    // A run without its analysis files: the error names the missing file, exit 2.
    std::fs::remove_file(run.join("spectrum.csv")).unwrap();
    rotorbear("plot")
        .arg(&run)
        .words("--figure spectrum")
        .fails(2, "spectrum.csv");
    rotorbear("plot")
        .arg(&run)
        .words("--figure bifurcation")
        .fails(2, "sweep");
    rotorbear("plot")
        .arg(&run)
        .words("--figure histogram")
        .exits(2);
    rotorbear("plot").arg(dir.path()).fails(2, "summary.json");
}

#[test]
fn a_faulty_bearing_gets_its_envelope_spectrum_as_a_table_and_a_figure() {
    // the shipped outer-race defect case at 2500 rpm: the envelope's largest line is BPFO,
    // 198.6 Hz from the closed-form kinematics (n/2 · f_shaft · (1 − γ), issue 14)
    let dir = tempfile::tempdir().unwrap();
    let run = simulate_shipped_case("bearing-faults-6804.toml", &dir.path().join("faults"));
    let table = std::fs::read_to_string(run.join("envelope.csv")).unwrap();
    let mut lines = table.lines();
    assert_eq!(lines.next(), Some("frequency_hz,amplitude_x,amplitude_y"));
    let rows: Vec<[f64; 3]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let df = rows[1][0] - rows[0][0];
    // the table stops at the pass band's width (600–3000 Hz in the case file)
    let top = rows.last().unwrap()[0];
    assert!(top <= 2400.0 && top > 2400.0 - 2.0 * df, "{top}");
    let peak = rows
        .iter()
        .filter(|r| r[0] > 20.0)
        .max_by(|a, b| a[1].total_cmp(&b[1]))
        .unwrap();
    assert!(
        (peak[0] - 198.6).abs() <= df,
        "peak {peak:?}, resolution {df}"
    );
    assert!(png_width(&run.join("figures/envelope.png")) >= 1600);
    // a run without faults writes no envelope table, and the figure names what it needs
    let plain = short_paper_run(&dir.path().join("plain"));
    assert!(!plain.join("envelope.csv").exists());
    rotorbear("plot")
        .arg(&plain)
        .words("--figure envelope")
        .fails(2, "envelope.csv");
}

#[test]
fn plot_draws_the_sweep_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let mut args = small_sweep_args(&out);
    args.push("--plot".into());
    rotorbear("").args(&args).ok();
    assert_full_size_figures(
        &out,
        &[
            "bifurcation",
            "waterfall",
            "waterfall-heatmap",
            "peak-to-peak",
            "elastoplastic-balls",
        ],
    );
    rotorbear("plot")
        .arg(&out)
        .words("--figure regime-map")
        .fails(2, "2-D");
}

#[test]
fn calibrate_finds_the_yield_stress_of_a_target_onset_mass() {
    let o = rotorbear("calibrate --set simulation.duration=0.4 --param contact.yield_stress --target onset-mass=1.0 --at speed.rpm=2500 --json").ok();
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let onset = r["onset_mass"].as_f64().unwrap();
    assert!((1.0..1.05).contains(&onset), "{r}");
    // Re-check independently: at the calibrated value a 1.0 kg rotor is elastoplastic, and at the
    // low end of the bracket a 0.99 kg rotor is not.
    let check = |sy: f64, mass: &str| -> u64 {
        let o = rotorbear("simulate --set simulation.duration=0.4 --set")
            .arg(format!("contact.yield_stress={sy:?}"))
            .words("--set")
            .arg(format!("rotor.mass={mass}"))
            .words("--summary-only")
            .out(
                tempfile::tempdir()
                    .unwrap()
                    .path()
                    .join("c")
                    .to_str()
                    .unwrap(),
            )
            .ok();
        let text = stdout(&o);
        text.split("max elastoplastic balls ")
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let value = r["value"].as_f64().unwrap();
    assert!(check(value, &format!("{onset}")) > 0);
    assert_eq!(
        check(
            r["bracket"][0].as_f64().unwrap(),
            &format!("{}", onset - 0.01)
        ),
        0
    );
    rotorbear("calibrate --target onset-weight=1").exits(2);
    let o = rotorbear("calibrate --target onset-mass=9 --set simulation.duration=0.1").exits(2);
    assert!(
        stderr(&o).contains("inside the scanned range"),
        "{}",
        stderr(&o)
    );
}

/// `reproduce --quick` with the assumption study restricted to one variant (the 16 of the
/// real `--assumptions --quick` take minutes in a test build): every figure, the claims table
/// with its third column, the study's section, and its rows the same bytes on 1 and 2 threads.
#[test]
fn reproduce_quick_writes_every_figure_and_a_complete_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("repro");
    // the study of one variant, into `out` on `threads`
    let reproduce = |out: &Path, threads: &str| {
        rotorbear("reproduce --quick --quiet --assumptions")
            .words("--assumption-variants whole-c30-pitch-diameter")
            .out(out)
            .env("RAYON_NUM_THREADS", threads)
    };
    reproduce(&out, "2").arg("--keep").ok();
    // --keep: the intermediates stay; detail time series are Parquet, figures were moved
    let detail = out.join("paper/details/mass-1.46");
    for f in [
        "timeseries.parquet",
        "spectrum.csv",
        "poincare.csv",
        "analysis.json",
    ] {
        assert!(detail.join(f).is_file(), "--keep lost {f}");
    }
    assert!(!detail.join("timeseries.csv").exists());
    assert!(
        !detail.join("figures").exists(),
        "figures are moved, not copied"
    );
    assert!(out.join("paper/mass/spectra.csv").is_file());
    let figures: Vec<String> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    // The detail runs draw their figures from memory, not from files: the same bytes as
    // `rotorbear plot` draws from the tables --keep left behind.
    let fig03 = figures
        .iter()
        .find(|f| f.starts_with("fig03-timeseries-mass-") && f.ends_with("kg-paper.png"))
        .unwrap();
    let m = &fig03["fig03-timeseries-mass-".len()..fig03.len() - "kg-paper.png".len()];
    let panel = figures
        .iter()
        .find(|f| f.ends_with("-panel-mass-1.46kg-paper.png"))
        .unwrap();
    for (run, figure, file) in [
        (
            out.join(format!("paper/details/mass-{m}")),
            "timeseries",
            fig03,
        ),
        (detail.clone(), "panel", panel),
    ] {
        rotorbear("plot")
            .arg(&run)
            .words("--figure")
            .arg(figure)
            .words("--quiet")
            .ok();
        let from_files = std::fs::read(run.join("figures").join(format!("{figure}.png"))).unwrap();
        assert!(
            std::fs::read(out.join("figures").join(file)).unwrap() == from_files,
            "{file} differs from `rotorbear plot {} --figure {figure}`",
            run.display()
        );
        std::fs::remove_dir_all(run.join("figures")).unwrap();
    }
    for prefix in [
        "fig03-timeseries",
        "fig04-timeseries",
        "fig05-waterfall-mass",
        "fig06-peak-to-peak-mass",
        "fig07-bifurcation-mass",
        "fig08-panel-mass",
        "fig09-panel-mass",
        "fig10-waterfall-speed",
        "fig11-peak-to-peak-speed",
        "fig12-bifurcation-speed",
        "fig13-panel-speed",
        "fig14-panel-speed",
        "fig15-panel-speed",
        "fig16a-elastoplastic-balls-mass",
        "fig16b-elastoplastic-balls-speed",
    ] {
        for variant in ["paper", "damped"] {
            assert!(
                figures
                    .iter()
                    .any(|f| f.starts_with(prefix) && f.ends_with(&format!("-{variant}.png"))),
                "no {prefix}…-{variant}.png among {figures:?}"
            );
        }
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let rows: Vec<&str> = md
        .lines()
        .skip_while(|l| !l.starts_with("| claim |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert!(rows.len() >= 30, "{} claim rows", rows.len());
    for r in &rows {
        let cells: Vec<&str> = r.trim_matches('|').split(" | ").map(str::trim).collect();
        assert_eq!(cells.len(), 9, "{r}");
        assert!(cells.iter().all(|c| !c.is_empty()), "empty cell in {r}");
        for i in [3, 5, 7] {
            assert!(["agrees", "differs", "fragile"].contains(&cells[i]), "{r}");
        }
        // every row that does not agree in the paper model or damped has a reason with a
        // number in it; a row that agrees in both has none
        let why = cells[8];
        if cells[3] == "agrees" && cells[5] == "agrees" {
            assert_eq!(why, "—", "{r}");
        } else {
            assert!(
                why.len() > 20 && why.chars().any(|c| c.is_ascii_digit()),
                "{r}"
            );
        }
    }
    assert!(
        !md.contains("left open"),
        "the report leaves something open"
    );
    assert!(
        md.contains("## Why the paper saw chaos"),
        "no chaos section"
    );
    // the force-jump artefact table of the lead case, one row per blend width
    for w in ["0.02", "0.01", "0.005"] {
        assert!(
            md.contains(&format!(
                "| two-trajectory, jump blended over w = {w} (`contact.jump_width`) |"
            )),
            "no artefact row for w = {w}"
        );
    }
    assert!(
        md.contains("As the width shrinks, "),
        "no convergence verdict"
    );
    // the counts say how many are fragile; the checks ran for every detail point
    assert!(md.contains(" fragile; damped "), "no fragile count");
    assert!(out
        .join("paper/checks/mass-1.48/lower/analysis.json")
        .is_file());
    assert!(out
        .join("damped/gamma-zero/mass-1.63/analysis.json")
        .is_file());
    // The damped ball-pass line is n·ω_c/2π = 11 · (1 − 3.465/26)/2 · 2500/60 Hz = 198.63 Hz.
    let bpf = rows
        .iter()
        .find(|r| r.contains("spectral line BPF"))
        .unwrap();
    assert!(bpf.contains("198.63 Hz | agrees |"), "{bpf}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let images: Vec<&str> = html.split("<img ").skip(1).collect();
    // every figure in its section, the two bifurcation diagrams again in the summary and the
    // 1.48 kg panel again in "Why the paper saw chaos"
    assert!(md.contains(
        "](figures/fig08-panel-mass-1.48kg-paper.png)\n\n### The paper's other chaotic points"
    ));
    assert_eq!(images.len(), figures.len() + 3, "every figure is inlined");
    for img in images {
        assert!(
            img.contains("src=\"data:image/png;base64,iVBORw0KGgo"),
            "broken image: {}",
            &img[..80.min(img.len())]
        );
    }
    assert!(
        !html.contains("src=\"figures/"),
        "no external image references"
    );
    // thumbnails, each linking to its full-resolution figure on disk
    let links: Vec<&str> = html
        .split("<figure><a href=\"")
        .skip(1)
        .map(|l| l.split('"').next().unwrap())
        .collect();
    assert_eq!(links.len(), figures.len() + 3);
    for l in &links {
        let full = png_width(&out.join(l));
        assert!(full >= 1600, "{l}: {full} px");
    }
    let thumb = html.split("base64,").nth(1).unwrap();
    let thumb = base64_decode(&thumb[..thumb.find('"').unwrap()]);
    let w = u32::from_be_bytes([thumb[16], thumb[17], thumb[18], thumb[19]]);
    assert!((600..=1100).contains(&w), "thumbnail {w} px wide");
    // the page as a browser shows it, from a copy with its figures/ folder
    browser::check_report_in_browser(&out);
    let csv = std::fs::read(out.join("assumptions.csv")).unwrap();
    // Again on one thread, without --keep, into an empty directory: the same figures and
    // study rows, and the bulky intermediates never written.
    let kept = out.clone();
    let out = dir.path().join("lean");
    reproduce(&out, "1").ok();
    assert_eq!(std::fs::read(out.join("assumptions.csv")).unwrap(), csv);
    for f in &figures {
        let a = std::fs::read(kept.join("figures").join(f)).unwrap();
        let b = std::fs::read(out.join("figures").join(f)).unwrap();
        assert!(
            a == b,
            "{f}: the default run's figure differs from the --keep run's"
        );
    }
    // the detail runs, simulated and analysed in lane blocks of another size on one thread,
    // give the same analyses
    for variant in ["paper", "damped"] {
        let details = kept.join(variant).join("details");
        let mut compared = 0;
        for e in std::fs::read_dir(&details).unwrap() {
            let name = e.unwrap().file_name();
            let a = std::fs::read(details.join(&name).join("analysis.json")).unwrap();
            let b = std::fs::read(
                out.join(variant)
                    .join("details")
                    .join(&name)
                    .join("analysis.json"),
            )
            .unwrap();
            assert!(a == b, "{variant}/details/{name:?}/analysis.json differs");
            compared += 1;
        }
        assert!(compared >= 10, "{compared} detail runs");
    }
    let detail = out.join("paper/details/mass-1.46");
    for f in ["timeseries.parquet", "spectrum.csv", "poincare.csv"] {
        assert!(!detail.join(f).exists(), "{f} written without --keep");
    }
    for f in ["analysis.json", "summary.json"] {
        assert!(detail.join(f).is_file(), "{f} missing");
    }
    for f in ["spectra.csv", "peaks.csv", "poincare.csv"] {
        assert!(
            !out.join("paper/mass").join(f).exists(),
            "{f} written without --keep"
        );
    }
    for f in [
        "points.csv",
        "spectra.parquet",
        "peaks.parquet",
        "sweep.json",
    ] {
        assert!(out.join("paper/mass").join(f).is_file(), "{f} missing");
    }
    assert_eq!(
        std::fs::read_to_string(out.join("report.md"))
            .unwrap()
            .lines()
            .count(),
        md.lines().count()
    );
    // a run cut short after a detail run's analysis but before its figure: that run is done
    // again (same figure), a sweep cut short is run again (same tables)
    std::fs::remove_file(out.join("figures").join(panel)).unwrap();
    let sweep = out.join("damped/speed");
    let points = std::fs::read(sweep.join("points.csv")).unwrap();
    std::fs::remove_file(sweep.join("points.csv")).unwrap();
    std::fs::write(sweep.join(".progress"), "").unwrap();
    reproduce(&out, "2").arg("--self-contained").ok();
    // --self-contained: one file, each figure's full resolution inlined once
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(browser::file_links(&html), Vec::<&str>::new());
    let full: Vec<&str> = html.split("<div class=\"full\" id=\"").skip(1).collect();
    assert_eq!(full.len(), figures.len());
    let first = full[0].split("base64,").nth(1).unwrap();
    let first = base64_decode(&first[..first.find('"').unwrap()]);
    let w = u32::from_be_bytes([first[16], first[17], first[18], first[19]]);
    assert!(w >= 1600, "inlined at {w} px");
    assert!(
        std::fs::read(out.join("figures").join(panel)).unwrap()
            == std::fs::read(kept.join("figures").join(panel)).unwrap()
    );
    assert_eq!(std::fs::read(sweep.join("points.csv")).unwrap(), points);
    assert!(!sweep.join(".progress").exists());
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    let header = rotorbear::tables::split_csv(lines[0]);
    let row = rotorbear::tables::split_csv(lines[1]);
    assert_eq!(header.len(), row.len());
    assert_eq!(row[0], "whole-c30-pitch-diameter");
    assert_eq!(row[2], "whole");
    let sy: f64 = row[5].parse().unwrap();
    assert!(sy > 1e7 && sy < 1e9, "calibrated S_y {sy}");
    let verdicts = &row[19..];
    assert!(verdicts.len() >= 30);
    assert!(verdicts
        .iter()
        .all(|v| *v == "agrees" || *v == "differs" || *v == "fragile"));
    let agreed = verdicts.iter().filter(|v| **v == "agrees").count();
    assert_eq!(row[7], agreed.to_string());
    assert!(md.contains("Best-matching variant: `whole-c30-pitch-diameter`"));
    assert!(md.contains("rotorbear (best variant `whole-c30-pitch-diameter`) | verdict |"));
    assert_eq!(rows.len(), verdicts.len());
}

#[test]
fn companion_tables_keep_at_most_the_requested_rows_per_point() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("caps");
    rotorbear("sweep --quiet --param rotor.mass=1,2 --set simulation.duration=0.3 --max-poincare 5 --max-peaks 3 --spectrum-bins 7").out(&out).ok();
    let rows = |t: &str| {
        std::fs::read_to_string(out.join(t))
            .unwrap()
            .lines()
            .count()
            - 1
    };
    assert_eq!(rows("poincare.csv"), 2 * 2 * 5, "2 points × 2 clocks × 5");
    assert_eq!(rows("peaks.csv"), 2 * 2 * 3, "2 points × 2 axes × 3");
    assert_eq!(rows("spectra.csv"), 2 * 7, "2 points × 7 bins");
}

#[test]
fn modes_prints_the_json_point_and_scans_write_tables_and_a_figure() {
    let o = rotorbear(
        "modes --set rotor.mass=1.42 --set contact.deflection_sharing=whole --positions 8 --json",
    )
    .ok();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["x", "y"] {
        assert!(v["static_displacement_m"][key].is_f64(), "{v}");
        assert!(v["natural_frequencies_hz"][key].as_f64().unwrap() > 0.0);
    }
    for key in ["xx", "xy", "yx", "yy"] {
        assert!(v["stiffness_n_per_m"][key].is_f64(), "{v}");
    }
    // Gravity along x: x is the stiffer, higher mode (the Jones integral gives k_yy = 2/3 k_xx).
    let f = &v["natural_frequencies_hz"];
    let ratio = f["y"].as_f64().unwrap() / f["x"].as_f64().unwrap();
    assert!((ratio - (2.0f64 / 3.0).sqrt()).abs() < 0.01, "{ratio}");
    assert_eq!(v["cage_positions"].as_array().unwrap().len(), 8);

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("campbell");
    let o = rotorbear("modes --set rotor.mass=1.42 --positions 4 --param speed.rpm=0:20000:1000")
        .out(&out)
        .ok();
    let text = stdout(&o);
    assert!(
        text.contains("predicted critical speeds: f_x = 1X"),
        "{text}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("modes.csv"))
            .unwrap()
            .lines()
            .count(),
        22
    );
    let crossings = std::fs::read_to_string(out.join("crossings.csv")).unwrap();
    assert!(crossings.starts_with("mode,line,speed.rpm,frequency_hz\n"));
    assert_eq!(crossings.lines().count(), 7, "x and y × 1X, BPF, 2BPF");
    assert!(out.join("figures/campbell.png").exists());
}

#[test]
fn modes_rejects_bad_input_with_exit_code_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("none");
    for (args, needle) in [
        (vec!["modes", "--set", "rotor.gravity=0"], "rotor.gravity"),
        (
            vec![
                "modes",
                "--set",
                "contact.geometry=groove",
                "--set",
                "contact.deflection_sharing=whole",
            ],
            "contact.deflection_sharing",
        ),
        (
            vec!["modes", "--set", "contact.deflection_sharing=half"],
            "half",
        ),
        (vec!["modes", "--positions", "0"], "positions"),
        (
            vec![
                "modes",
                "--param",
                "rotor.masss=1:2:0.5",
                "--out",
                out.to_str().unwrap(),
            ],
            "rotor.masss",
        ),
        (
            vec!["modes", "--out", out.to_str().unwrap()],
            "--out needs --param",
        ),
    ] {
        let o = rotorbear("").args(&args).exits(2);
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn contact_writes_the_load_unload_curve_with_the_closed_form_thornton_residual() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("contact");
    rotorbear("contact --law thornton,kogut-etsion --max-interference 1e-4 --points 50")
        .out(&out)
        .words("--quiet")
        .exits(0);
    assert!(out.join("figures/contact.png").is_file());
    let csv = std::fs::read_to_string(out.join("contact.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2 * 2 * 50);
    // Thornton (1997) written out: E' from Table 1, p_y = 1.6 S_y, R = d_b/2, δ_max = 100 µm.
    let e = 1.0 / ((1.0 - 0.09) / 200e9 + (1.0 - 0.46f64 * 0.46) / 2.5e9);
    let (r, py, d) = (3.465e-3 / 2.0, 1.6 * 130e6, 1e-4);
    let dy = (std::f64::consts::PI * py / (2.0 * e)).powi(2) * r;
    let fy = 4.0 / 3.0 * e * r.sqrt() * dy.powf(1.5);
    let f = fy + std::f64::consts::PI * py * r * (d - dy);
    let rp = 4.0 * e / (3.0 * f) * ((2.0 * f + fy) / (2.0 * std::f64::consts::PI * py)).powf(1.5);
    let residual = d - (3.0 * f / (4.0 * e * rp.sqrt())).powf(2.0 / 3.0);
    let last = rows.iter().rfind(|r| r[0] == "thornton").unwrap();
    assert_eq!(last[1], "unloading");
    let got: f64 = last[5].parse().unwrap();
    assert!((got / residual - 1.0).abs() < 1e-9, "{got} vs {residual}");
    assert_eq!(last[3].parse::<f64>().unwrap(), 0.0);
    let peak = rows
        .iter()
        .find(|r| r[0] == "thornton" && r[1] == "unloading")
        .unwrap();
    assert!((peak[3].parse::<f64>().unwrap() / f - 1.0).abs() < 1e-9);
    // bad input: exit 2, the flag named, nothing written
    assert_input_error(
        &["contact", "--law", "plastic", "--max-interference", "1e-5"],
        "--law plastic",
    );
    assert_input_error(
        &["contact", "--law", "hertz", "--max-interference", "-1e-5"],
        "--max-interference",
    );
    assert_input_error(
        &["contact", "--law", "thornton", "--max-interference", "0.01"],
        "ball radius",
    );
    assert_input_error(
        &[
            "contact",
            "--law",
            "thornton",
            "--max-interference",
            "1e-5",
            "--set",
            "contact.limiting_pressure_factor=0",
        ],
        "contact.limiting_pressure_factor",
    );
}

#[test]
fn output_into_a_closed_pipe_ends_quietly_instead_of_panicking() {
    // `rotorbear modes … | head -1`: the reader is gone before the first line is printed
    // (its end of the pipe is closed right after the spawn; the scan takes ~0.1 s).
    use std::os::unix::process::ExitStatusExt;
    let mut child = rotorbear("modes --param rotor.mass=0.2:2.5:0.01")
        .command()
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{:?}", out.status);
}

/// `sweep --parquet-only` writes the companion tables only as Parquet — the same bytes as the
/// journaled run's Parquet copies — and `plot` draws the same figures from them.
#[test]
fn parquet_only_sweep_writes_the_same_tables_without_their_csv_journal() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let mut args: Vec<String> = small_sweep_args(&out);
        args.extend(extra.iter().map(|s| s.to_string()));
        args.push("--plot".into());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        rotorbear("").args(&args).ok();
        out
    };
    let journaled = run("journaled", &[]);
    let lean = run("lean", &["--parquet-only"]);
    for t in ["peaks", "poincare", "spectra"] {
        assert!(journaled.join(format!("{t}.csv")).is_file());
        assert!(
            !lean.join(format!("{t}.csv")).exists(),
            "--parquet-only wrote {t}.csv"
        );
        let a = std::fs::read(journaled.join(format!("{t}.parquet"))).unwrap();
        let b = std::fs::read(lean.join(format!("{t}.parquet"))).unwrap();
        assert!(a == b, "{t}.parquet differs");
    }
    for f in ["points.csv", "points.parquet", "timing.parquet"] {
        assert!(lean.join(f).is_file(), "{f} missing");
    }
    assert_eq!(
        std::fs::read(journaled.join("points.csv")).unwrap(),
        std::fs::read(lean.join("points.csv")).unwrap()
    );
    // the figures read the Parquet tables when the CSVs are absent: same bytes
    let names: Vec<String> = std::fs::read_dir(journaled.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        names.iter().any(|n| n.starts_with("bifurcation")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.starts_with("waterfall")),
        "{names:?}"
    );
    for n in &names {
        let a = std::fs::read(journaled.join("figures").join(n)).unwrap();
        let b = std::fs::read(lean.join("figures").join(n)).unwrap();
        assert!(
            a == b,
            "figures/{n} differs between the CSV and the Parquet tables"
        );
    }
    // --resume of the finished run: nothing to do, nothing lost
    let points = std::fs::read(lean.join("points.csv")).unwrap();
    let mut again = small_sweep_args(&lean);
    again.push("--resume".into());
    let again: Vec<&str> = again.iter().map(String::as_str).collect();
    rotorbear("").args(&again).ok();
    assert_eq!(std::fs::read(lean.join("points.csv")).unwrap(), points);
    // cut short (its .progress still there): refused, naming why, and nothing touched
    std::fs::write(lean.join(".progress"), "").unwrap();
    let o = rotorbear("").args(&again).fails(2, "--parquet-only");
    assert!(stderr(&o).contains("cut short"), "{}", stderr(&o));
    assert_eq!(std::fs::read(lean.join("points.csv")).unwrap(), points);
    // shards are merged from CSV: --parquet-only with --shard or on Slurm is refused
    for extra in [&["--shard", "1/2"][..], &[][..]] {
        let out = dir.path().join("refused");
        let mut args: Vec<&str> = if extra.is_empty() {
            vec!["slurm", "--tasks", "2"]
        } else {
            vec!["sweep"]
        };
        args.extend(["--param", "rotor.mass=1,2", "--parquet-only", "--out"]);
        args.push(out.to_str().unwrap());
        args.extend(extra);
        rotorbear("").args(&args).fails(2, "--parquet-only");
        assert!(!out.join("sweep.json").exists());
    }
}

/// The shipped run-up case through `simulate --plot`: the run-up figure and the order-tracked
/// waterfall are drawn (from the time series' speed column), and a constant-speed run asked
/// for them says what is missing.
#[test]
fn a_run_up_draws_its_run_up_figure_and_order_waterfall() {
    let dir = tempfile::tempdir().unwrap();
    let run = simulate_shipped_case("run-up-6804.toml", &dir.path().join("run-up"));
    for f in [
        "run-up.png",
        "order-waterfall.png",
        "timeseries.png",
        "panel.png",
    ] {
        assert!(png_width(&run.join("figures").join(f)) >= 1600, "{f}");
    }
    let columns = rotorbear::timeseries::read(
        rotorbear::timeseries::Format::Csv,
        &run.join("timeseries.csv"),
    )
    .unwrap();
    // ω(t) of the ramp: 5000 rpm at t = 0, 11000 rpm from 0.8 s on
    let speed = &columns.shaft_speed_rpm;
    assert_eq!(speed.len(), columns.t.len());
    assert!((speed[0] - 5000.0).abs() < 1e-9, "{}", speed[0]);
    assert!((speed.last().unwrap() - 11000.0).abs() < 1e-9);
    let plain = short_paper_run(&dir.path().join("plain"));
    rotorbear("plot")
        .arg(&plain)
        .words("--figure run-up")
        .fails(2, "shaft_speed_rpm");
    assert!(!plain.join("figures/run-up.png").exists());
}

/// `simulate --case cases/FILE --out OUT --plot`, which must succeed; returns OUT.
fn simulate_shipped_case(file: &str, out: &Path) -> std::path::PathBuf {
    let case = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases")
        .join(file);
    rotorbear("simulate --case")
        .arg(&case)
        .out(out)
        .words("--plot")
        .ok();
    out.to_path_buf()
}

/// A 0.2 s run of the built-in paper case into `out` (constant speed, no faults); returns OUT.
fn short_paper_run(out: &Path) -> std::path::PathBuf {
    rotorbear("simulate --set simulation.duration=0.2")
        .out(out)
        .ok();
    out.to_path_buf()
}

#[test]
fn plot_refuses_an_unknown_orbit_aspect_before_reading_anything() {
    let o = rotorbear("plot no-such-dir --orbit-aspect square").exits(2);
    let msg = stderr(&o);
    assert!(
        msg.contains("--orbit-aspect square: expected free or equal"),
        "{msg}"
    );
}
