//! Integration tests of the `rotorbear` binary (one test binary, as in ripgrep).

use std::path::Path;
use std::process::{Command, Output};

fn rotorbear(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorbear"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_writes_timeseries_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = rotorbear(&[
        "simulate",
        "--case",
        "paper-6804",
        "--set",
        "simulation.duration=0.1",
        "--set",
        "rotor.mass=1.5",
        "--decimate",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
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

#[test]
fn the_summary_repeats_the_resolved_case_so_a_run_can_be_repeated() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    let o = rotorbear(&[
        "simulate",
        "--set",
        "simulation.duration=0.05",
        "--set",
        "speed.rpm=3000",
        "--summary-only",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!a.join("timeseries.csv").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    let case: rotorbear::case::Case = serde_json::from_value(summary["case"].clone()).unwrap();
    let file = dir.path().join("case.toml");
    std::fs::write(&file, case.to_toml()).unwrap();
    let b = dir.path().join("b");
    let o = rotorbear(&[
        "simulate",
        "--case",
        file.to_str().unwrap(),
        "--summary-only",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["final_state"], again["final_state"]);
}

fn assert_input_error(args: &[&str], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut full: Vec<&str> = args.to_vec();
    full.extend(["--out", out.to_str().unwrap()]);
    let o = rotorbear(&full);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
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
    // RK4 far beyond its stability limit: the interference outgrows the ball radius.
    assert_input_error(
        &[
            "simulate",
            "--set",
            "solver.dt=5e-3",
            "--set",
            "simulation.duration=1",
        ],
        "exceeds the ball radius",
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
    let o = rotorbear(&["simulate", "--speed", "3"]);
    assert_eq!(o.status.code(), Some(2));
    let o = rotorbear(&["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
}
