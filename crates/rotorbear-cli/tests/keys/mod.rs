//! `rotorbear keys`: every case key with its value, unit and rule; the README's table of case
//! keys is its `--markdown` output.

use super::util::{rotorbear, stdout};
use std::path::Path;

/// The keys the listing names, in order (each entry's first line is `KEY = VALUE …`).
fn listed_keys(text: &str) -> Vec<String> {
    text.lines()
        .skip(1)
        .filter(|l| !l.starts_with(' '))
        .map(|l| l.split(" = ").next().unwrap().to_string())
        .collect()
}

#[test]
fn keys_lists_every_key_with_its_value_unit_and_rule() {
    let out = stdout(&rotorbear("keys").ok());
    assert!(out.starts_with("paper-6804: "), "{out}");
    assert!(
        out.contains("rotor.mass = 1.46 (kg)\n    rotor mass M\n    rule: a finite number > 0\n"),
        "{out}"
    );
    assert!(out.contains("speed.rpm_start = (not set) (rpm)\n"), "{out}");
    let keys = listed_keys(&out);
    // every key the case file sets is listed, each once
    let toml = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/paper-6804.toml"),
    )
    .unwrap();
    let mut section = String::new();
    for line in toml
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        if let Some(s) = line.strip_prefix('[') {
            section = format!("{}.", s.trim_end_matches(']'));
        } else {
            let key = format!("{section}{}", line.split(" = ").next().unwrap());
            assert!(
                keys.contains(&key),
                "`{key}` of paper-6804.toml is not listed"
            );
        }
    }
    let mut unique = keys.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), keys.len());
}

#[test]
fn keys_shows_the_values_of_the_given_case_and_overrides() {
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/run-up-6804.toml");
    let out = stdout(
        &rotorbear("keys --case")
            .arg(&case)
            .words("--set rotor.mass=2")
            .ok(),
    );
    assert!(out.starts_with("run-up-6804: "), "{out}");
    assert!(out.contains("\nrotor.mass = 2.0 (kg)\n"), "{out}");
    assert!(out.contains("\nspeed.rpm_start = 5000.0 (rpm)\n"), "{out}");
    // a bad override is refused as everywhere else
    rotorbear("keys --set rotor.mass=-1").fails(2, "rotor.mass");
}

#[test]
fn the_readme_table_of_case_keys_is_the_markdown_listing() {
    let table = stdout(&rotorbear("keys --markdown").ok());
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"))
            .unwrap();
    assert!(
        readme.contains(&table),
        "README.md's table of case keys differs from `rotorbear keys --markdown`; paste its output into the \"Case files\" section:\n{table}"
    );
}

/// `simulate`'s text of the paper case at 2 s (README): an undetermined verdict next to a
/// positive finite-time exponent of 2.3 1/s.
#[test]
fn simulate_says_what_the_confidence_means_and_why_a_positive_exponent_is_not_chaos() {
    let dir = tempfile::tempdir().unwrap();
    let out = stdout(
        &rotorbear("simulate --decimate 100")
            .out(dir.path().join("run"))
            .ok(),
    );
    assert!(
        out.contains("\n  motion: undetermined (confidence 0.00"),
        "{out}"
    );
    assert!(out.contains("\n  confidence 0: no verdict"), "{out}");
    assert!(out.contains("\n  largest Lyapunov exponent 2."), "{out}");
    let why = out
        .lines()
        .find(|l| l.starts_with("  why the positive exponent is not taken for chaos: "))
        .unwrap_or_else(|| panic!("no reason for the positive exponent:\n{out}"));
    assert!(why.contains("λ(t) ≈ (a + ln t)/t"), "{why}");
    assert!(why.contains("SALI"), "{why}");
}

/// A quasi-periodic verdict (1.2 kg, 4 s) next to a positive exponent of 1.1 1/s: the text
/// gives the ln t / t law and the SALI plateau as the reason.
#[test]
fn simulate_gives_the_reason_for_a_positive_exponent_next_to_a_regular_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let out = stdout(
        &rotorbear("simulate --decimate 100 --set rotor.mass=1.2 --set simulation.duration=4")
            .out(dir.path().join("run"))
            .ok(),
    );
    assert!(
        out.contains("\n  motion: quasi-periodic (confidence 1.00"),
        "{out}"
    );
    assert!(
        out.contains("\n  confidence 1.00: the share of the methods' vote weight"),
        "{out}"
    );
    assert!(out.contains("1.00 = no method voted against it"), "{out}");
    let why = out
        .lines()
        .find(|l| {
            l.starts_with("  why the exponent is positive although the motion is quasi-periodic: ")
        })
        .unwrap_or_else(|| panic!("no reason for the positive exponent:\n{out}"));
    assert!(
        why.contains("follows that ln t / t law at least as well as a constant rate"),
        "{why}"
    );
    assert!(why.contains("SALI stays on a plateau"), "{why}");
}
