//! A small regime map (paper case, 0.2 s runs, 9 × 9 cells refined from a stride-4 lattice),
//! run into a fresh directory: the cost of the quadtree, the lanes and the journal together.
//!
//! ```text
//! cargo bench -p rotorbear --bench map
//! ```

use criterion::{criterion_group, criterion_main, Criterion};
use rotorbear::case::Case;
use rotorbear::sweep::map::MapSpec;
use rotorbear::sweep::map_run::{run_map, MapRunOptions};

fn small_map(c: &mut Criterion) {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("simulation.duration", "0.2").unwrap();
    let params = [
        "rotor.mass=1.2:1.6:0.05".to_string(),
        "speed.rpm=1000:5000:500".to_string(),
    ];
    let spec = MapSpec::new(case, &params, true, Some(4), false).unwrap();
    let root = std::env::temp_dir().join(format!("rotorbear-bench-map-{}", std::process::id()));
    let mut k = 0;
    c.bench_function("map/9x9-refined", |b| {
        b.iter(|| {
            k += 1;
            let dir = root.join(k.to_string());
            let done = run_map(&spec, &dir, &MapRunOptions::default(), &|_, _| {}).unwrap();
            std::fs::remove_dir_all(&dir).unwrap();
            done.points
        })
    });
    let _ = std::fs::remove_dir_all(&root);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = small_map
}
criterion_main!(benches);
