//! Bifurcation diagram of a 2000-point sweep with 200 peaks per point and axis
//! (800 000 dots), rendered to PNG and to SVG at the default size.

use criterion::{criterion_group, criterion_main, Criterion};
use rotorbear_plot::{fixtures, render_bifurcation, FigureOptions, Format};

fn bifurcation(c: &mut Criterion) {
    let data = fixtures::bifurcation(2000, 200);
    let dir = std::env::temp_dir().join("rotorbear-plot-bench");
    std::fs::create_dir_all(&dir).unwrap();
    let mut g = c.benchmark_group("bifurcation_2000x200");
    g.sample_size(10);
    for format in [Format::Png, Format::Svg] {
        let opts = FigureOptions {
            format,
            title: Some("bench".into()),
            ..Default::default()
        };
        let path = dir.join(format!("bifurcation.{}", format.extension()));
        g.bench_function(format.extension(), |b| {
            b.iter(|| render_bifurcation(&data, &opts, &path).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bifurcation);
criterion_main!(benches);
