//! Tests of regime maps: the quadtree against a known field, and real maps against the sweep.

use super::map::{fill, MapClass, MapSpec, Refinement, Sample, Verdict};
use super::map_run::{merge_maps, read_map_manifest, run_map, MapRunOptions};
use super::Shard;
use std::collections::BTreeMap;
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotorbear-map-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Integrates a map whose verdicts come from `truth` (no simulation): the points each level
/// plans, as the runner integrates them.
fn refine_with(spec: &MapSpec, truth: &dyn Fn(usize, usize) -> Verdict) -> BTreeMap<u64, Sample> {
    let (_, nb) = spec.dims();
    let mut known = BTreeMap::new();
    let (mut tree, mut level) = Refinement::start(spec, spec.strip(None).unwrap());
    loop {
        for p in level {
            let (i, j) = (p as usize / nb, p as usize % nb);
            known.insert(
                p,
                Sample {
                    verdict: truth(i, j),
                    x_pp: 1e-5,
                    level: tree.level(),
                },
            );
        }
        let get = |p: u64| known.get(&p).map(|s: &Sample| s.verdict);
        match tree.advance(&get, &mut |_, _| {}).unwrap() {
            Some(next) => level = next,
            None => return known,
        }
    }
}

fn map_spec(params: [&str; 2], refine: bool, coarse: Option<u64>) -> MapSpec {
    let case = crate::simulate::short_paper_case("0.05");
    let params: Vec<String> = params.iter().map(|s| s.to_string()).collect();
    MapSpec::new(case, &params, refine, coarse, false).unwrap()
}

/// On a 64 × 64 map whose regions (a band, a disc, an elastoplastic half-plane) are wider than
/// the coarse cells, the refined map equals the full grid cell for cell, integrating a
/// fraction of the points.
#[test]
fn the_adaptive_map_equals_the_full_grid_on_a_64_by_64_field() {
    let spec = map_spec(
        ["rotor.mass=1:1.63:0.01", "speed.rpm=1000:7300:100"],
        true,
        Some(8),
    );
    assert_eq!(spec.dims(), (64, 64));
    let truth = |i: usize, j: usize| {
        let (x, y) = (i as f64, j as f64);
        let class = if (x - 40.0).powi(2) + (y - 20.0).powi(2) < 120.0 {
            MapClass::Chaotic
        } else if (y - 0.5 * x - 30.0).abs() < 6.0 {
            MapClass::QuasiPeriodic
        } else {
            MapClass::Period1
        };
        Verdict {
            class,
            elastoplastic: x + 0.3 * y > 45.0,
        }
    };
    let known = refine_with(&spec, &truth);
    let f = fill(&spec, &known).unwrap();
    for i in 0..64 {
        for j in 0..64 {
            assert_eq!(f.verdicts[i * 64 + j], truth(i, j), "cell ({i}, {j})");
        }
    }
    let fraction = known.len() as f64 / 4096.0;
    assert!(fraction < 0.6, "integrated {fraction}");
    assert!(f.integrated.iter().filter(|x| **x).count() == known.len());
    // without refinement every point is integrated
    let full = map_spec(
        ["rotor.mass=1:1.63:0.01", "speed.rpm=1000:7300:100"],
        false,
        None,
    );
    assert_eq!(refine_with(&full, &truth).len(), 4096);
}

/// A real map (short runs): its integrated rows are the 2-D sweep's rows at those points;
/// the same bytes on one and two threads; two shards merge into the single run's bytes.
#[test]
fn a_real_map_is_the_sweeps_rows_deterministic_and_merges_bit_identically() {
    let spec = map_spec(
        ["rotor.mass=1.3:1.62:0.04", "speed.rpm=2000:3000:250"],
        true,
        Some(2),
    );
    let on = |threads: usize, dir: &PathBuf, shard: Option<Shard>| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                run_map(
                    &spec,
                    dir,
                    &MapRunOptions {
                        shard,
                        resume: false,
                        csv: true,
                    },
                    &|_, _| {},
                )
            })
            .unwrap()
    };
    let (one, two) = (temp("one"), temp("two"));
    let s1 = on(1, &one, None).summary.unwrap();
    on(2, &two, None);
    let bytes = |d: &PathBuf, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(bytes(&one, "points.csv"), bytes(&two, "points.csv"));
    assert_eq!(bytes(&one, "map.json"), bytes(&two, "map.json"));
    assert_eq!(s1.cells, 45);
    assert!(s1.integrated <= 45 && s1.integrated >= 15);
    // the rows are the sweep's (same point options) at the same grid points
    let text = String::from_utf8(bytes(&one, "points.csv")).unwrap();
    let mut indices = Vec::new();
    for line in text.lines().skip(1) {
        indices.push(line.split(',').next().unwrap().parse::<u64>().unwrap());
    }
    let rows = super::lane_blocks::run_point_list(&spec.sweep, &indices);
    let flat: Vec<super::PointResult> = rows.into_iter().flatten().collect();
    let sweep_text = super::PointResult::tables(&flat, &spec.sweep.schemas())[0].csv_rows();
    let map_rows: Vec<&str> = text.lines().skip(1).collect();
    for (m, s) in map_rows.iter().zip(sweep_text.lines()) {
        assert!(m.starts_with(s), "{m}\n{s}");
    }
    // two strips, merged
    let (a, b, merged) = (temp("a"), temp("b"), temp("merged"));
    on(2, &a, Some(Shard { index: 1, count: 2 }));
    on(1, &b, Some(Shard { index: 2, count: 2 }));
    assert!(read_map_manifest(&a).unwrap().summary.is_none());
    merge_maps(&[b.clone(), a.clone()], &merged).unwrap();
    assert_eq!(bytes(&one, "points.csv"), bytes(&merged, "points.csv"));
    assert_eq!(bytes(&one, "map.json"), bytes(&merged, "map.json"));
    assert!(merge_maps(std::slice::from_ref(&a), &temp("half"))
        .unwrap_err()
        .to_string()
        .contains("shard 2/2 is missing"));
    for d in [one, two, a, b, merged] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

/// The drawn resonance curves are `modes` at the map's masses: N = 60 f on 1X, N = 60 f / r on
/// the ball-pass line, from an independent `linear_modes` call at each mass.
#[test]
fn the_resonance_curves_are_the_modes_at_the_grid_masses() {
    let spec = map_spec(
        ["rotor.mass=0.5:2.5:1", "speed.rpm=0:20000:10000"],
        false,
        None,
    );
    let curves = super::map_curves::resonance_curves(&spec).unwrap();
    let labels: Vec<&str> = curves.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(labels, ["f_x = 1X", "f_y = 1X", "f_x = BPF", "f_y = BPF"]);
    for (k, m) in [0.5, 1.5, 2.5].into_iter().enumerate() {
        let mut case = spec.sweep.case.clone();
        case.set("rotor.mass", &m.to_string()).unwrap();
        let modes = crate::modes::linear_modes(&case, 32).unwrap();
        let f = modes.natural_frequencies_hz;
        let r = modes.ball_pass_frequency_hz / modes.shaft_frequency_hz;
        let expect = [60.0 * f.x, 60.0 * f.y, 60.0 * f.x / r, 60.0 * f.y / r];
        for (c, e) in curves.iter().zip(expect) {
            assert_eq!(c.points[k].0, m);
            let got = c.points[k].1;
            assert!(
                (got - e).abs() <= 1e-9 * e,
                "{} at {m} kg: {got} vs {e}",
                c.label
            );
        }
    }
}

#[test]
fn bad_maps_are_refused_naming_the_rule() {
    let case = crate::simulate::short_paper_case("0.05");
    let msg = |p: &[&str], force: bool| {
        let p: Vec<String> = p.iter().map(|s| s.to_string()).collect();
        MapSpec::new(case.clone(), &p, true, None, force)
            .unwrap_err()
            .to_string()
    };
    assert!(msg(&["rotor.mass=1:2:0.1"], false).contains("exactly two swept parameters"));
    assert!(
        msg(&["contact.law=1,2", "speed.rpm=0:100:10"], false).contains("not a numeric case key")
    );
    assert!(msg(&["rotor.mass=1:2:1e-4", "speed.rpm=0:20000:1"], false).contains("--force"));
    assert!(msg(&["rotor.mass=1", "speed.rpm=0:100:10"], false).contains("at least two values"));
    assert!(msg(&["rotor.mass=2,1", "speed.rpm=0:100:10"], false).contains("must increase"));
    let p: Vec<String> = vec!["rotor.mass=1:2:0.1".into(), "speed.rpm=0:100:10".into()];
    assert!(MapSpec::new(case.clone(), &p, true, Some(3), false)
        .unwrap_err()
        .to_string()
        .contains("power of two"));
    let s = MapSpec::new(case, &p, true, Some(4), false).unwrap();
    assert!(s
        .strip(Some(Shard { index: 1, count: 4 }))
        .unwrap_err()
        .to_string()
        .contains("at most that many shards"));
}
