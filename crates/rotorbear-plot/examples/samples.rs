//! Renders every figure from the fixtures: `cargo run -p rotorbear-plot --example samples -- DIR`.

use std::path::PathBuf;

use rotorbear_plot::*;

fn main() -> Result<(), PlotError> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "plot-samples".into()));
    let run = case_title("6804 polymer bearing", &[("M", "1.5 kg"), ("N", "2500 rpm")]);
    let sweep = case_title("6804 polymer bearing", &[("N", "2500 rpm")]);
    let ts = fixtures::timeseries();
    let sp = fixtures::spectrum();
    let pc = fixtures::poincare();
    for format in [Format::Png, Format::Svg] {
        let o = |t: &str| FigureOptions {
            format,
            title: Some(t.to_string()),
            ..Default::default()
        };
        let p = |f: Figure| dir.join(f.file_name(format));
        render_timeseries(&ts, &o(&run), p(Figure::Timeseries))?;
        render_orbit(&ts, &o(&run), p(Figure::Orbit))?;
        render_phase(&ts, &o(&run), p(Figure::Phase))?;
        render_poincare(&pc, &o(&run), p(Figure::Poincare))?;
        render_spectrum(&sp, &o(&run), p(Figure::Spectrum))?;
        render_panel(&ts, &pc[0], &sp, &o(&run), p(Figure::Panel))?;
        render_bifurcation(&fixtures::bifurcation(400, 60), &o(&sweep), p(Figure::Bifurcation))?;
        let wf = fixtures::waterfall(47);
        render_waterfall(&wf, &FigureOptions { fmax: Some(800.0), ..o(&sweep) }, p(Figure::Waterfall))?;
        render_waterfall_heatmap(&wf, &FigureOptions { fmax: Some(800.0), ..o(&sweep) }, p(Figure::WaterfallHeatmap))?;
        render_peak_to_peak(&fixtures::peak_to_peak(93), &o(&sweep), p(Figure::PeakToPeak))?;
        render_elastoplastic_balls(&fixtures::elastoplastic_balls(93), &o(&sweep), p(Figure::ElastoplasticBalls))?;
        render_regime_map(&fixtures::regime_map(40, 30), &o("6804 polymer bearing"), p(Figure::RegimeMap))?;
    }
    println!("wrote {}", dir.display());
    Ok(())
}
