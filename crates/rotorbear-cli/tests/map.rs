//! `rotorbear map`: bad input refused with exit 2 and nothing written; a map killed at any
//! durable step resumes to the bytes of an uninterrupted one; its figure and merge.

use super::util::{rotorbear, stderr};
use std::path::Path;

/// A 3 × 3 map of short runs, refined from a stride-2 lattice.
fn small_map(out: &Path) -> Vec<String> {
    [
        "map",
        "--set",
        "simulation.duration=0.05",
        "--param",
        "rotor.mass=1.3:1.7:0.2",
        "--param",
        "speed.rpm=2000:3000:500",
        "--refine",
        "--coarse",
        "2",
        "--csv",
        "--quiet",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

#[test]
fn map_refuses_bad_grids_with_exit_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    for (words, rule) in [
        (
            "map --param rotor.mass=1:2:0.1",
            "exactly two swept parameters",
        ),
        (
            "map --param contact.law=1,2 --param speed.rpm=0:100:10",
            "not a numeric case key",
        ),
        (
            "map --param rotor.mass=1:2:1e-4 --param speed.rpm=0:20000:1",
            "pass --force",
        ),
        (
            "map --param rotor.mass=1:2:0.5 --param speed.rpm=0:100:50 --refine --coarse 3",
            "power of two",
        ),
    ] {
        rotorbear(words).out(&out).fails(2, rule);
        assert!(!out.exists(), "{words}: wrote {}", out.display());
    }
}

#[test]
fn a_killed_map_resumes_to_the_bytes_of_an_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    rotorbear("")
        .args(small_map(&reference))
        .env("RAYON_NUM_THREADS", "2")
        .ok();
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert!(reference.join("figures/regime-map.png").is_file());
    assert!(reference.join("figures/regime-map.svg").is_file());
    let json: serde_json::Value = serde_json::from_slice(&read(&reference, "map.json")).unwrap();
    let s = &json["summary"];
    assert_eq!(s["cells"], 9);
    assert!(s["fraction_integrated"].as_f64().unwrap() > 0.0);
    let mut killed = 0;
    for k in 1..12 {
        let out = dir.path().join(format!("k{k}"));
        let o = rotorbear("")
            .args(small_map(&out))
            .env("RAYON_NUM_THREADS", "1")
            .env("ROTORBEAR_FAULT_KILL_AT", k.to_string())
            .output();
        if o.status.success() {
            continue; // past the last durable step
        }
        killed += 1;
        let mut args = small_map(&out);
        args.push("--resume".into());
        let r = rotorbear("")
            .args(&args)
            .env("RAYON_NUM_THREADS", "2")
            .output();
        assert!(r.status.success(), "resume after step {k}: {}", stderr(&r));
        assert_eq!(
            read(&out, "points.csv"),
            read(&reference, "points.csv"),
            "after step {k}"
        );
        assert_eq!(
            read(&out, "map.json"),
            read(&reference, "map.json"),
            "after step {k}"
        );
    }
    assert!(killed >= 5, "only {killed} kills");
    // the figure again, through `plot`
    rotorbear("plot --figure regime-map --format svg --quiet")
        .arg(&reference)
        .ok();
    rotorbear("plot --figure bifurcation")
        .arg(&reference)
        .fails(2, "draws only `regime-map`");
}
