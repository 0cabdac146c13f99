//! Renders every figure from the fixtures: `cargo run -p rotorbear-plot --example samples -- DIR`.

use std::path::PathBuf;

use rotorbear_plot::*;

/// The inputs and titles the samples are drawn from, and which figures to draw.
struct Samples {
    dir: PathBuf,
    /// Title of single-run figures.
    run: String,
    /// Title of sweep figures.
    sweep: String,
    ts: TimeSeries,
    sp: Spectrum,
    pc: Vec<PoincareSet>,
    /// `ONLY=name,name`: the figures to draw (all when unset).
    only: Option<String>,
}

impl Samples {
    fn want(&self, f: Figure) -> bool {
        self.only
            .as_deref()
            .is_none_or(|o| o.split(',').any(|n| n == f.name()))
    }

    /// Every single-run and sweep figure in `format`, at the default size.
    fn catalogue(&self, format: Format) -> Result<(), PlotError> {
        let (ts, sp, pc) = (&self.ts, &self.sp, &self.pc);
        let (run, sweep) = (&self.run, &self.sweep);
        let want = |f: Figure| self.want(f);
        let o = |t: &str| FigureOptions {
            format,
            title: Some(t.to_string()),
            ..Default::default()
        };
        // Draws figure `f` with the options `opts` when it is wanted.
        let draw =
            |f: Figure,
             opts: &FigureOptions,
             render: &dyn Fn(&FigureOptions, PathBuf) -> Result<(), PlotError>| {
                if want(f) {
                    render(opts, self.dir.join(f.file_name(format)))
                } else {
                    Ok(())
                }
            };
        draw(Figure::Timeseries, &o(run), &|o, p| {
            render_timeseries(ts, o, p)
        })?;
        draw(Figure::Orbit, &o(run), &|o, p| render_orbit(ts, o, p))?;
        draw(Figure::Phase, &o(run), &|o, p| render_phase(ts, o, p))?;
        draw(Figure::Poincare, &o(run), &|o, p| render_poincare(pc, o, p))?;
        draw(Figure::Spectrum, &o(run), &|o, p| render_spectrum(sp, o, p))?;
        draw(Figure::Panel, &o(run), &|o, p| {
            render_panel(ts, &pc[0], sp, o, p)
        })?;
        draw(Figure::Bifurcation, &o(sweep), &|o, p| {
            render_bifurcation(&fixtures::bifurcation(400, 60), o, p)
        })?;
        let wf = fixtures::waterfall(47);
        let wf_opts = FigureOptions {
            fmax: Some(800.0),
            ..o(sweep)
        };
        draw(Figure::Waterfall, &wf_opts, &|o, p| {
            render_waterfall(&wf, o, p)
        })?;
        draw(Figure::WaterfallHeatmap, &wf_opts, &|o, p| {
            render_waterfall_heatmap(&wf, o, p)
        })?;
        draw(Figure::PeakToPeak, &o(sweep), &|o, p| {
            render_peak_to_peak(&fixtures::peak_to_peak(93), o, p)
        })?;
        draw(Figure::ElastoplasticBalls, &o(sweep), &|o, p| {
            render_elastoplastic_balls(&fixtures::elastoplastic_balls(93), o, p)
        })?;
        draw(Figure::RegimeMap, &o("6804 polymer bearing"), &|o, p| {
            render_regime_map(&fixtures::regime_map(40, 30), o, p)
        })?;
        Ok(())
    }

    /// Poincaré sections of period-3 and chaotic motion (dot sizes), the multi-case panel
    /// and two figures at 800 × 600.
    fn variants(&self) -> Result<(), PlotError> {
        let Samples {
            dir,
            run,
            sweep,
            ts,
            sp,
            pc,
            ..
        } = self;
        let want = |f: Figure| self.want(f);
        // A period-3 section (three points, many visits) and a chaotic cloud, to check dot sizes.
        let p3 = PoincareSet {
            clock: "shaft".into(),
            points: (0..300)
                .map(|k| {
                    let j = (k % 3) as f64;
                    StatePoint {
                        x: -6.0e-6 + 0.5e-6 * j,
                        vx: -800e-6 + 700e-6 * j,
                        y: 0.4e-6 * j,
                        vy: 500e-6 - 600e-6 * j,
                    }
                })
                .collect(),
        };
        let mut z = 0.31f64;
        let chaos = PoincareSet {
            clock: "shaft".into(),
            points: (0..3000)
                .map(|_| {
                    z = 3.93 * z * (1.0 - z);
                    let w = (z * 7.3).fract();
                    StatePoint {
                        x: -6.0e-6 + 1.5e-6 * z,
                        vx: (w - 0.5) * 2500e-6,
                        y: 1.2e-6 * (w - 0.5),
                        vy: (z - 0.5) * 2000e-6,
                    }
                })
                .collect(),
        };
        let o = FigureOptions {
            title: Some(run.clone()),
            ..Default::default()
        };
        if want(Figure::Poincare) {
            render_poincare(
                &[p3.clone(), chaos.clone()],
                &o,
                dir.join("poincare-period3-chaotic.png"),
            )?;
        }
        if want(Figure::PanelCases) {
            let sweep_title = FigureOptions {
                title: Some(sweep.clone()),
                ..Default::default()
            };
            let case = |label, poincare| PanelCase {
                label,
                timeseries: ts,
                poincare,
                spectrum: sp,
            };
            let cases = [
                case("M = 1 kg", &pc[0]),
                case("M = 1.46 kg", &chaos),
                case("M = 1.63 kg", &p3),
            ];
            render_panel_cases(&cases, Axis::X, &sweep_title, dir.join("panel-cases.png"))?;
        }
        if want(Figure::Spectrum) {
            let small = FigureOptions {
                width: Some(800),
                height: Some(600),
                title: Some(run.clone()),
                ..Default::default()
            };
            render_spectrum(sp, &small, dir.join("spectrum-800x600.png"))?;
            render_bifurcation(
                &fixtures::bifurcation(400, 60),
                &small,
                dir.join("bifurcation-800x600.png"),
            )?;
        }
        Ok(())
    }
}

fn main() -> Result<(), PlotError> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "plot-samples".into()),
    );
    let samples = Samples {
        run: case_title(
            "6804 polymer bearing",
            &[("M", "1.5 kg"), ("N", "2500 rpm")],
        ),
        sweep: case_title("6804 polymer bearing", &[("N", "2500 rpm")]),
        ts: fixtures::timeseries(),
        sp: fixtures::spectrum(),
        pc: fixtures::poincare(),
        only: std::env::var("ONLY").ok(),
        dir,
    };
    for format in [Format::Png, Format::Svg] {
        samples.catalogue(format)?;
    }
    samples.variants()?;
    println!("wrote {}", samples.dir.display());
    Ok(())
}
