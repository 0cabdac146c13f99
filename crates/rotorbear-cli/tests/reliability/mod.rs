//! Reliability (issue 16): kills at seeded moments, damaged tables on `--resume`, full and
//! read-only disks, concurrent sweeps and their lock, resource bounds, a cancelled Slurm array
//! task, and a sample of fuzzed case files through the binary. The figures of
//! docs/reliability.md come from these tests.

use super::util::{rotorbear, stderr};
use super::{assert_same_tables, slurm_or_skip, sweep_args, wait_for_job};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "../../../rotorbear/tests/fuzz/cases.rs"]
#[allow(dead_code)]
mod cases;

/// Four points, short runs: a sweep of well under a second.
fn quick_sweep(out: &Path) -> Vec<String> {
    sweep_args(out, "rotor.mass=1.0:1.3:0.1", "simulation.duration=0.1")
}

/// Durable steps of `quick_sweep` (the checkpoints of `sweep::durable`): the manifest, then per
/// task five table appends and its `.progress` entry, then five Parquet conversions, ten
/// renames and the removal of `.progress`.
const TASKS: u64 = 4;
const TASK_STEPS_END: u64 = 1 + TASKS * 6;
const DURABLE_STEPS: u64 = TASK_STEPS_END + 5 + 10 + 1;

fn with_resume(mut args: Vec<String>) -> Vec<String> {
    args.push("--resume".into());
    args
}

fn run(args: &[String], kill_at: Option<u64>) -> Output {
    let mut c = rotorbear("").args(args).env("RAYON_NUM_THREADS", "2");
    if let Some(k) = kill_at {
        c = c.env("ROTORBEAR_FAULT_KILL_AT", k.to_string());
    }
    c.output()
}

fn assert_ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what}: {:?} {}", o.status, stderr(o));
}

fn assert_killed(o: &Output, what: &str) {
    assert_eq!(
        o.status.signal(),
        Some(9),
        "{what}: {:?} {}",
        o.status,
        stderr(o)
    );
}

/// xorshift64*: the seeded moments.
struct Rng(u64);
impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) % n
    }
}

#[test]
fn sigkill_at_twenty_seeded_moments_then_resume_gives_byte_identical_tables() {
    let dir = tempfile::tempdir().unwrap();
    let reference = reference_sweep(dir.path());
    // the step count is right: a kill at the last step interrupts the run, one later does not
    assert_killed(
        &run(&quick_sweep(&dir.path().join("last")), Some(DURABLE_STEPS)),
        "last step",
    );
    assert_ok(
        &run(
            &quick_sweep(&dir.path().join("past")),
            Some(DURABLE_STEPS + 1),
        ),
        "past the last step",
    );
    let mut rng = Rng(0x5eed_0016_2026);
    let mut finishing = 0;
    for i in 0..20 {
        // every third moment falls in the finishing phase (Parquet conversion, renames)
        let moment = if i % 3 == 2 {
            TASK_STEPS_END + 1 + rng.below(DURABLE_STEPS - TASK_STEPS_END)
        } else {
            1 + rng.below(TASK_STEPS_END)
        };
        finishing += u32::from(moment > TASK_STEPS_END);
        let out = dir.path().join(format!("kill-{i}"));
        assert_killed(
            &run(&quick_sweep(&out), Some(moment)),
            &format!("moment {moment}"),
        );
        if i % 2 == 1 {
            // kill the resumed run as well
            let again = 1 + rng.below(8);
            let o = run(&with_resume(quick_sweep(&out)), Some(again));
            assert!(
                o.status.success() || o.status.signal() == Some(9),
                "moment {moment}, then {again}: {:?} {}",
                o.status,
                stderr(&o)
            );
        }
        let o = run(&with_resume(quick_sweep(&out)), None);
        assert_ok(&o, &format!("resume after moment {moment}"));
        assert_same_tables(&reference, &out);
        assert!(!out.join(".progress").exists() && !out.join(".lock").exists());
    }
    assert!(finishing >= 6, "{finishing} kills during finalisation");
}

/// Runs the quick sweep uninterrupted into `<dir>/reference`: the tables an interrupted or
/// damaged run must end with.
fn reference_sweep(dir: &Path) -> PathBuf {
    let reference = dir.join("reference");
    assert_ok(&run(&quick_sweep(&reference), None), "reference");
    reference
}

/// Appends `bytes` to the file at `path`.
fn append_to(path: &Path, bytes: &[u8]) {
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new().append(true).open(path).unwrap();
    f.write_all(bytes).unwrap();
}

/// Overwrites one digit in the rows of `task` (0-based data line) of a CSV.
fn change_a_digit(path: &Path, line: usize) {
    let mut bytes = std::fs::read(path).unwrap();
    let start = bytes
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(line)
        .unwrap()
        .0
        + 1;
    let i = start
        + bytes[start..]
            .iter()
            .position(|b| b.is_ascii_digit())
            .unwrap();
    bytes[i] = if bytes[i] == b'9' { b'1' } else { bytes[i] + 1 };
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn damaged_rows_found_on_resume_are_re_run_never_merged() {
    let dir = tempfile::tempdir().unwrap();
    let reference = reference_sweep(dir.path());
    // killed once tasks 0–2 are recorded and task 3's points row is written
    let stop = 1 + 3 * 6 + 1;
    type Damage = fn(&Path);
    let damages: [(&str, Damage, Option<&str>); 5] = [
        (
            "a points row cut in half",
            |d| {
                let p = d.join(".points.csv.partial");
                let text = std::fs::read_to_string(&p).unwrap();
                let second = text.match_indices('\n').nth(1).unwrap().0;
                let f = std::fs::OpenOptions::new().write(true).open(&p).unwrap();
                f.set_len(second as u64 + 30).unwrap();
            },
            Some("rows of task 1 are truncated or changed"),
        ),
        (
            "a changed digit in a spectra row of task 0",
            |d| change_a_digit(&d.join(".spectra.csv.partial"), 1),
            Some("rows of task 0 are truncated or changed"),
        ),
        (
            "a changed digit in a peaks row of task 2",
            |d| {
                let p = d.join(".peaks.csv.partial");
                let text = std::fs::read_to_string(&p).unwrap();
                let line = text.lines().position(|l| l.starts_with("2,")).unwrap();
                change_a_digit(&p, line);
            },
            Some("rows of task 2"),
        ),
        (
            "a torn .progress entry",
            |d| append_to(&d.join(".progress"), b"3 4096 81"),
            None,
        ),
        (
            "a garbage .progress entry",
            |d| append_to(&d.join(".progress"), b"3 1 2 3 4 5 zz zz zz zz zz\n"),
            Some("an entry is unreadable"),
        ),
    ];
    for (k, (what, damage, notice)) in damages.into_iter().enumerate() {
        let out = dir.path().join(format!("damaged-{k}"));
        assert_killed(&run(&quick_sweep(&out), Some(stop)), what);
        damage(&out);
        let o = run(&with_resume(quick_sweep(&out)), None);
        assert_ok(&o, what);
        if let Some(n) = notice {
            assert!(stderr(&o).contains(n), "{what}: {}", stderr(&o));
        }
        assert_same_tables(&reference, &out);
    }
}

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .to_string()
}

fn start_time(pid: u32) -> String {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let rest = &stat[stat.rfind(')').unwrap() + 2..];
    rest.split(' ').nth(19).unwrap().to_string()
}

#[test]
fn a_second_sweep_into_the_same_out_is_refused_and_a_stale_lock_is_taken_over() {
    let dir = tempfile::tempdir().unwrap();
    // a live holder on this host
    let mut sleeper = Command::new("sleep").arg("60").spawn().unwrap();
    let held = dir.path().join("held");
    std::fs::create_dir_all(&held).unwrap();
    let lock = format!(
        "pid {} host {} start {}\n",
        sleeper.id(),
        host(),
        start_time(sleeper.id())
    );
    std::fs::write(held.join(".lock"), &lock).unwrap();
    for args in [quick_sweep(&held), with_resume(quick_sweep(&held))] {
        let o = run(&args, None);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("another sweep is running")
                && e.contains(&format!("pid {}", sleeper.id()))
                && e.contains(&host()),
            "{e}"
        );
    }
    assert_eq!(std::fs::read_to_string(held.join(".lock")).unwrap(), lock);
    assert!(!held.join("sweep.json").exists());
    sleeper.kill().unwrap();
    sleeper.wait().unwrap();
    // the holder is gone: the lock is stale and the sweep takes it over
    let o = run(&quick_sweep(&held), None);
    assert_ok(&o, "stale lock");
    assert!(stderr(&o).contains("stale lock"), "{}", stderr(&o));
    assert!(!held.join(".lock").exists());
    // a holder on another host cannot be checked from here: refused
    let remote = dir.path().join("remote");
    std::fs::create_dir_all(&remote).unwrap();
    std::fs::write(remote.join(".lock"), "pid 1 host node-elsewhere start 5\n").unwrap();
    let o = run(&quick_sweep(&remote), None);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("node-elsewhere"), "{}", stderr(&o));

    // two real sweeps into one --out: the second refuses, the first is unharmed
    let mk = |out: &Path| {
        let mut a = quick_sweep(out);
        a[3] = "rotor.mass=0.5:2.4:0.1".into(); // 20 points
        a[5] = "simulation.duration=0.3".into();
        a
    };
    let reference = dir.path().join("reference");
    assert_ok(&run(&mk(&reference), None), "reference");
    let shared = dir.path().join("shared");
    let mut first = rotorbear("")
        .args(mk(&shared))
        .env("RAYON_NUM_THREADS", "1")
        .command()
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !shared.join(".lock").exists() {
        assert!(
            std::time::Instant::now() < deadline,
            "the first sweep never locked"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    for args in [mk(&shared), with_resume(mk(&shared))] {
        let o = run(&args, None);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("pid {}", first.id())),
            "{}",
            stderr(&o)
        );
    }
    assert!(first.wait().unwrap().success());
    assert_same_tables(&reference, &shared);
}

/// A tmpfs mounted for one test; unmounted (lazily, so even with files open) when dropped,
/// also when the test fails.
struct Tmpfs {
    dir: tempfile::TempDir,
}

impl Tmpfs {
    fn mount(size: &str) -> Result<Tmpfs, String> {
        let uid = Command::new("id")
            .arg("-u")
            .output()
            .map_err(|e| e.to_string())?;
        if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
            return Err("not root (mounting a tmpfs needs root)".into());
        }
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .output()
            .map_err(|e| e.to_string())?;
        if !o.status.success() {
            return Err(format!(
                "mount failed: {}",
                String::from_utf8_lossy(&o.stderr)
            ));
        }
        Ok(Tmpfs { dir })
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn remount(&self, options: &str) {
        let o = Command::new("mount")
            .args(["-o", &format!("remount,{options}")])
            .arg(self.dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "remount {options}: {}", stderr(&o));
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount")
            .arg("-l")
            .arg(self.dir.path())
            .status();
    }
}

fn tmpfs_or_skip(size: &str) -> Option<Tmpfs> {
    match Tmpfs::mount(size) {
        Ok(t) => Some(t),
        Err(why) => {
            if std::env::var_os("CI").is_some()
                && Command::new("id")
                    .arg("-u")
                    .output()
                    .is_ok_and(|o| o.stdout.starts_with(b"0"))
            {
                panic!("CI runs as root and must be able to mount a tmpfs: {why}");
            }
            eprintln!("SKIPPED: {why}");
            None
        }
    }
}

fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let b = std::fs::read(&p).unwrap_or_default();
            (p, b)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn a_full_disk_stops_the_sweep_cleanly_and_it_resumes_to_identical_tables() {
    let Some(fs) = tmpfs_or_skip("4m") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let reference = reference_sweep(dir.path());
    let tables: u64 = std::fs::read_dir(&reference)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    let out = fs.path().join("sweep");
    // started (the up-front estimate fits), then the disk fills up behind its back
    assert_killed(&run(&quick_sweep(&out), Some(1)), "start");
    let free = 4 << 20;
    let filler = fs.path().join("filler");
    let leave = tables / 3;
    std::fs::write(&filler, vec![0u8; (free - leave) as usize]).ok();
    let o = run(&with_resume(quick_sweep(&out)), None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("No space left on device"),
        "{}",
        stderr(&o)
    );
    assert!(
        !out.join("points.csv").exists(),
        "a half-written table became visible"
    );
    assert!(!out.join(".lock").exists(), "the lock outlived the run");
    // space freed: resume finishes with the uninterrupted run's tables
    std::fs::remove_file(&filler).unwrap();
    assert_ok(&run(&with_resume(quick_sweep(&out)), None), "resume");
    assert_same_tables(&reference, &out);
}

#[test]
fn a_read_only_output_directory_is_a_clear_error_that_touches_nothing() {
    let Some(fs) = tmpfs_or_skip("16m") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let reference = reference_sweep(dir.path());
    let out = fs.path().join("sweep");
    assert_killed(&run(&quick_sweep(&out), Some(14)), "midway");
    let before = snapshot(&out);
    fs.remount("ro");
    let o = run(&with_resume(quick_sweep(&out)), None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("Read-only file system"),
        "{}",
        stderr(&o)
    );
    let fresh = fs.path().join("fresh");
    let o = run(&quick_sweep(&fresh), None);
    assert_ne!(o.status.code(), Some(0));
    assert!(
        stderr(&o).contains("Read-only file system"),
        "{}",
        stderr(&o)
    );
    assert!(!fresh.exists());
    fs.remount("rw");
    assert_eq!(
        snapshot(&out),
        before,
        "the failed resume changed the directory"
    );
    assert_ok(&run(&with_resume(quick_sweep(&out)), None), "resume");
    assert_same_tables(&reference, &out);
}

#[test]
fn runs_that_cannot_fit_are_refused_up_front_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    // memory: the analysis window of 5e9 samples
    let out = dir.path().join("mem");
    let o = rotorbear("simulate")
        .out(&out)
        .words("--decimate 100000000 --set simulation.duration=1e5 --set solver.dt=1e-5")
        .fails(2, "5000000001 samples");
    assert!(stderr(&o).contains("of memory"), "{}", stderr(&o));
    assert!(!out.exists());
    // a 1e8-point grid without --force: the estimate is quoted
    let o = rotorbear("sweep")
        .out(dir.path().join("big"))
        .words("--param rotor.mass=0.5:1.4999:1e-4 --param speed.rpm=1:10000:1")
        .exits(2);
    let e = stderr(&o);
    assert!(
        e.contains("1.000e8 points") && e.contains("TB of tables") && e.contains("--force"),
        "{e}"
    );
    // disk: needs a small file system
    let Some(fs) = tmpfs_or_skip("8m") else {
        return;
    };
    let out = fs.path().join("long");
    let o = rotorbear("simulate")
        .out(&out)
        .words("--set simulation.duration=1000")
        .exits(2);
    let e = stderr(&o);
    // 3e7 rows of 110 B
    assert!(
        e.contains("30000001 rows") && e.contains("3.30 GB") && e.contains("--decimate"),
        "{e}"
    );
    assert!(!out.exists());
    let out = fs.path().join("wide");
    rotorbear("sweep --quiet")
        .out(&out)
        .words("--param rotor.mass=0.5:2.5:0.01")
        .fails(2, "tables need up to");
    assert!(!out.exists());
}

#[test]
fn a_cancelled_slurm_array_task_is_named_by_the_merge_and_its_rerun_completes_the_set() {
    let Some(_cluster) = slurm_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let local = dir.path().join("local");
    assert_ok(&run(&quick_sweep(&local), None), "local");
    let cluster = dir.path().join("cluster");
    let mut args = quick_sweep(&cluster);
    args[0] = "slurm".into();
    args.extend(["--tasks".into(), "3".into()]);
    assert_ok(&run(&args, None), "slurm scripts");
    let slurm = cluster.join("slurm");
    let sbatch = |extra: &[&str]| -> String {
        let o = Command::new("sbatch")
            .arg("--parsable")
            .args(extra)
            .arg("sweep.sbatch")
            .current_dir(&slurm)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8_lossy(&o.stdout)
            .trim()
            .split(';')
            .next()
            .unwrap()
            .to_string()
    };
    // held, so that task 2 is cancelled before it can start
    let array = sbatch(&["--hold"]);
    let cancel = Command::new("scancel")
        .arg(format!("{array}_2"))
        .output()
        .unwrap();
    assert!(cancel.status.success(), "{}", stderr(&cancel));
    let release = Command::new("scontrol")
        .args(["release", &array])
        .output()
        .unwrap();
    assert!(release.status.success(), "{}", stderr(&release));
    let a = wait_for_job(&array);
    assert_eq!(a.matches("JobState=COMPLETED").count(), 2, "{a}");
    let shards = cluster.join("shards");
    assert!(!shards.join("shard-2").exists(), "the cancelled task ran");
    let merge = || {
        let mut given: Vec<PathBuf> = std::fs::read_dir(&shards)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        given.sort();
        rotorbear("merge --quiet")
            .out(&cluster)
            .args(given)
            .output()
    };
    let o = merge();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("run shard 2/3") && e.contains("sbatch --array=2"),
        "{e}"
    );
    assert!(!cluster.join("points.csv").exists());
    // rerun the cancelled task as the message says; then the merge equals the local run
    let rerun = sbatch(&["--array=2"]);
    let r = wait_for_job(&rerun);
    assert!(r.contains("JobState=COMPLETED"), "{r}");
    assert_ok(&merge(), "merge");
    assert_same_tables(&local, &cluster);
}

#[test]
fn fuzzed_case_files_through_the_binary_run_or_exit_2_naming_a_key() {
    use proptest::strategy::{Strategy, ValueTree};
    let n: u32 = std::env::var("ROTORBEAR_FUZZ_CLI")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let dir = tempfile::tempdir().unwrap();
    let mut runner = proptest::test_runner::TestRunner::new_with_rng(
        Default::default(),
        proptest::test_runner::TestRng::from_seed(
            proptest::test_runner::RngAlgorithm::ChaCha,
            &[7; 32],
        ),
    );
    let strategy = cases::any_case();
    let (mut ran, mut refused) = (0, 0);
    for i in 0..n {
        let c = strategy.new_tree(&mut runner).unwrap().current();
        let path = dir.path().join(format!("case-{i}.toml"));
        std::fs::write(&path, &c.bytes).unwrap();
        // a short run of whatever the file holds: the overrides keep it to 1000 RK4 steps
        // (an adaptive run of an extreme case may take up to its step budget, ≥ 1e5 steps)
        let mut child = rotorbear("simulate --summary-only --case")
            .arg(&path)
            .words("--set simulation.duration=1e-2 --set solver.dt=1e-5")
            .words("--set solver.method=rk4 --set analysis.lyapunov_interval=1e-3")
            .command()
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if std::time::Instant::now() > deadline {
                child.kill().unwrap();
                panic!("{}: no answer within 120 s (hang)", c.recipe);
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        match status.code() {
            Some(0) => ran += 1,
            Some(2) => {
                refused += 1;
                let msg = err.trim_start_matches("error: ");
                let field_ok = msg
                    .strip_prefix("invalid case: `")
                    .and_then(|m| m.split('`').next())
                    .is_some_and(cases::is_schema_field);
                assert!(
                    field_ok
                        || cases::message_is_useful(msg, &c).is_ok()
                        || msg.contains("unknown case key"),
                    "{}: {msg}",
                    c.recipe
                );
            }
            _ => panic!("{}: {status:?}: {err}", c.recipe),
        }
    }
    eprintln!(
        "fuzzed case files through the binary: {n}: {ran} ran, {refused} refused with exit 2"
    );
    assert!(ran > 0 && refused > 0);
}
