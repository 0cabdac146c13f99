//! Integration tests: every figure renders, is not blank, carries its labels; errors are clear.

use std::path::{Path, PathBuf};

use rotorbear_plot::*;

fn out_dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("rotorbear-plot")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Small fixtures for every figure.
struct Fixture {
    ts: TimeSeries,
    spectrum: Spectrum,
    poincare: Vec<PoincareSet>,
    bifurcation: Bifurcation,
    waterfall: Waterfall,
    p2p: PeakToPeak,
    balls: ElastoplasticBalls,
    regime: RegimeMap,
    campbell: NaturalFrequencies,
    contact: Vec<ContactCurve>,
    race: RaceProfiles,
    run_up: RunUp,
    order: OrderWaterfall,
    branch: ContinuationBranch,
}

/// A Hertz-like loading and a shifted unloading curve, two laws.
fn contact_curves() -> Vec<ContactCurve> {
    (1..=2)
        .map(|k| {
            let c = 1e9 * k as f64;
            let loading: Vec<(f64, f64)> = (0..=50)
                .map(|i| {
                    let d = 2e-6 * i as f64;
                    (d, c * d.powf(1.5))
                })
                .collect();
            let (dm, fm) = loading[50];
            let r = 0.4 * dm;
            let unloading = (0..=50)
                .map(|i| {
                    let d = dm - (dm - r) * i as f64 / 50.0;
                    (d, fm * ((d - r) / (dm - r)).powf(1.5))
                })
                .collect();
            ContactCurve {
                label: format!("law {k}"),
                loading,
                unloading,
            }
        })
        .collect()
}

fn fixture() -> Fixture {
    Fixture {
        ts: fixtures::timeseries(),
        spectrum: fixtures::spectrum(),
        poincare: fixtures::poincare(),
        bifurcation: fixtures::bifurcation(120, 24),
        waterfall: fixtures::waterfall(12),
        p2p: fixtures::peak_to_peak(40),
        balls: fixtures::elastoplastic_balls(40),
        regime: fixtures::regime_map(12, 9),
        campbell: fixtures::campbell(),
        contact: contact_curves(),
        race: race_profiles(),
        run_up: run_up(),
        order: order_waterfall(),
        branch: continuation_branch(),
    }
}

/// An S-shaped branch: parameter p(a) = 1 + 0.1(a − 1)³ − 0.1(a − 1) against the amplitude a
/// (µm), unstable between its two folds at a = 1 ± 1/√3.
fn continuation_branch() -> ContinuationBranch {
    let fold = 1.0 / 3f64.sqrt();
    let mut points = Vec::new();
    for k in 0..=80 {
        let a = 0.2 + 1.6 * k as f64 / 80.0;
        let u = a - 1.0;
        points.push(BranchSample {
            parameter: 1.0 + 0.1 * u * u * u - 0.1 * u,
            x_range: (-0.5 * a * 1e-6, 0.5 * a * 1e-6),
            y_range: (-0.25 * a * 1e-6, 0.25 * a * 1e-6),
            stable: u.abs() > fold,
            label: None,
        });
        // The folds, inserted where the sampling passes them.
        let next = a + 1.6 / 80.0 - 1.0;
        for f in [-fold, fold] {
            if u < f && next >= f {
                let af = 1.0 + f;
                points.push(BranchSample {
                    parameter: 1.0 + 0.1 * f * f * f - 0.1 * f,
                    x_range: (-0.5 * af * 1e-6, 0.5 * af * 1e-6),
                    y_range: (-0.25 * af * 1e-6, 0.25 * af * 1e-6),
                    stable: f > 0.0,
                    label: Some("fold".into()),
                });
            }
        }
    }
    ContinuationBranch {
        parameter: SweepParameter::rotational_speed(),
        points,
    }
}

/// The series of [`run_up`]'s x through the order tracker, plus a 3X component.
fn order_waterfall() -> OrderWaterfall {
    let (t, x, s) = run_up_series();
    let mut w = OrderWaterfall::from_series(&t, &x, &s);
    w.natural_frequencies_hz = vec![(135.0, "f_x".into())];
    w
}

/// A pure 1X and a 3X component land in the order bins 1 and 3 of every window, with their
/// amplitudes (Hann-corrected), however fast the speed changes.
#[test]
fn order_tracking_puts_shaft_harmonics_at_fixed_orders() {
    let n = 40_000;
    let (mut t, mut x, mut s) = (vec![], vec![], vec![]);
    for i in 0..n {
        let ti = 0.8 * i as f64 / n as f64;
        let phi = 2.0 * std::f64::consts::PI / 60.0 * (5000.0 * ti + 3750.0 * ti * ti);
        t.push(ti);
        x.push(1e-6 * phi.cos() + 0.2e-6 * (3.0 * phi + 0.4).cos());
        s.push(5000.0 + 7500.0 * ti);
    }
    let w = OrderWaterfall::from_series(&t, &x, &s);
    assert!(w.amplitude_x.len() > 40, "{}", w.amplitude_x.len());
    let k1 = w.orders.iter().position(|&o| o == 1.0).unwrap();
    let k3 = w.orders.iter().position(|&o| o == 3.0).unwrap();
    for a in &w.amplitude_x {
        assert!((a[k1] - 1e-6).abs() < 0.02e-6, "{}", a[k1]);
        assert!((a[k3] - 0.2e-6).abs() < 0.01e-6, "{}", a[k3]);
        assert!(a[k1 + 2] < 0.01e-6);
    }
    // the first window's 8 revolutions end where (5000 t + 3750 t²)/60 = 8, at 5674.5 rpm; its
    // samples are equal in angle, so its mean speed is ∫ω²dt/∫ω dt = ⅔(ω₁³ − ω₀³)/(ω₁² − ω₀²)
    let w1 = 5000.0 + 7500.0 * (-5000.0 + (25e6_f64 + 4.0 * 3750.0 * 480.0).sqrt()) / 7500.0;
    let expected = 2.0 / 3.0 * (w1.powi(3) - 5000.0_f64.powi(3)) / (w1 * w1 - 25e6);
    assert!(
        (w.speeds_rpm[0] - expected).abs() < 5.0,
        "{} vs {expected}",
        w.speeds_rpm[0]
    );
}

/// A synthetic run-up 5000 → 11000 rpm in 0.8 s, x and y at 1X of a linear oscillator's
/// steady-state amplitude e r²/√((1 − r²)² + (2ζr)²) (ζ = 2 %) about 8100 and 6600 rpm.
fn run_up() -> RunUp {
    let (t, x, s) = run_up_series();
    let y: Vec<f64> = x.iter().map(|v| 0.5 * (v - 3e-6)).collect();
    let mut r = RunUp::from_series(&t, &x, &y, &s);
    r.critical_speeds = vec![(8100.0, "1X = f_x".into()), (6600.0, "1X = f_y".into())];
    r
}

fn run_up_series() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = 40_000;
    let (mut t, mut x, mut s) = (vec![], vec![], vec![]);
    for i in 0..n {
        let ti = 0.8 * i as f64 / n as f64;
        let rpm = 5000.0 + 6000.0 * ti / 0.8;
        let phi = 2.0 * std::f64::consts::PI / 60.0 * (5000.0 * ti + 3750.0 * ti * ti);
        let amp = |crit: f64| {
            let r: f64 = rpm / crit;
            2e-8 * r * r / ((1.0 - r * r).powi(2) + (0.04 * r).powi(2)).sqrt()
        };
        t.push(ti);
        x.push(3e-6 + amp(8100.0) * phi.cos());
        s.push(rpm);
    }
    (t, x, s)
}

/// Per-revolution amplitudes count revolutions from the speed column: 5000 → 11000 rpm over
/// 0.8 s is 0.8 · 8000/60 = 106.7 revolutions, and the peak sits at the resonance.
#[test]
fn run_up_points_follow_the_revolutions_and_peak_at_resonance() {
    let r = run_up();
    assert_eq!(r.points.len(), 106);
    let top = r
        .points
        .iter()
        .max_by(|a, b| a.amplitude_x.total_cmp(&b.amplitude_x))
        .unwrap();
    assert!((top.speed_rpm - 8100.0).abs() < 60.0, "{top:?}");
    let full = 2e-8 * 1.0 / 0.04;
    assert!((top.amplitude_x - full).abs() < 0.1 * full, "{top:?}");
}

/// A dented outer race (load zone ±60°) and an inner race dented all round, 0.5° cells.
fn race_profiles() -> RaceProfiles {
    let angles = (0..720).map(|k| 0.25 + 0.5 * k as f64);
    RaceProfiles {
        inner: angles
            .clone()
            .map(|a| (a, 3e-6 + 0.3e-6 * (a.to_radians() * 11.0).sin().abs()))
            .collect(),
        outer: angles
            .map(|a| {
                let off = a.min(360.0 - a);
                (
                    a,
                    if off < 60.0 {
                        3.5e-6 * (1.0 - off / 60.0)
                    } else {
                        0.0
                    },
                )
            })
            .collect(),
    }
}

fn draw(f: &Fixture, fig: Figure, opts: &FigureOptions, path: &Path) -> Result<(), PlotError> {
    match fig {
        Figure::Timeseries => render_timeseries(&f.ts, opts, path),
        Figure::Orbit => render_orbit(&f.ts, opts, path),
        Figure::Phase => render_phase(&f.ts, opts, path),
        Figure::Poincare => render_poincare(&f.poincare, opts, path),
        Figure::Spectrum => render_spectrum(&f.spectrum, opts, path),
        Figure::Envelope => render_envelope_spectrum(&f.spectrum, opts, path),
        Figure::Panel => render_panel(&f.ts, &f.poincare[0], &f.spectrum, opts, path),
        Figure::PanelCases => {
            let case = |label, poincare| PanelCase {
                label,
                timeseries: &f.ts,
                poincare,
                spectrum: &f.spectrum,
            };
            let cases = [
                case("M = 1 kg", &f.poincare[0]),
                case("M = 1.46 kg", &f.poincare[1]),
            ];
            render_panel_cases(&cases, Axis::Y, opts, path)
        }
        Figure::Bifurcation => render_bifurcation(&f.bifurcation, opts, path),
        Figure::Waterfall => render_waterfall(&f.waterfall, opts, path),
        Figure::WaterfallHeatmap => render_waterfall_heatmap(&f.waterfall, opts, path),
        Figure::PeakToPeak => render_peak_to_peak(&f.p2p, opts, path),
        Figure::ElastoplasticBalls => render_elastoplastic_balls(&f.balls, opts, path),
        Figure::RegimeMap => render_regime_map(&f.regime, opts, path),
        Figure::Campbell => render_campbell(&f.campbell, opts, path),
        Figure::NaturalFrequencies => render_natural_frequencies(&f.campbell, opts, path),
        Figure::Contact => render_contact_curves(&f.contact, opts, path),
        Figure::Race => render_race_profiles(&f.race, opts, path),
        Figure::RunUp => render_run_up(&f.run_up, opts, path),
        Figure::OrderWaterfall => render_order_waterfall(&f.order, opts, path),
        Figure::Continuation => render_continuation(&f.branch, opts, path),
    }
}

struct Rgb {
    w: usize,
    h: usize,
    data: Vec<u8>,
}

fn read_png(path: &Path) -> Rgb {
    decode_rgb(&std::fs::read(path).unwrap())
}

/// Luminance variance and distinct colours inside the central region (where the plots are).
fn centre_stats(img: &Rgb) -> (f64, usize) {
    let (x0, x1) = (img.w / 5, img.w * 4 / 5);
    let (y0, y1) = (img.h / 5, img.h * 4 / 5);
    let mut sum = 0.0;
    let mut sum2 = 0.0;
    let mut n = 0.0;
    let mut colours = std::collections::HashSet::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let i = 3 * (y * img.w + x);
            let px = [img.data[i], img.data[i + 1], img.data[i + 2]];
            let l = 0.299 * px[0] as f64 + 0.587 * px[1] as f64 + 0.114 * px[2] as f64;
            sum += l;
            sum2 += l * l;
            n += 1.0;
            colours.insert(px);
        }
    }
    let mean = sum / n;
    (sum2 / n - mean * mean, colours.len())
}

#[test]
fn every_figure_renders_a_non_blank_png_at_least_1600_wide() {
    let f = fixture();
    let dir = out_dir("png");
    let opts = FigureOptions {
        title: Some(case_title("fixture", &[("N", "2500 rpm")])),
        ..Default::default()
    };
    for fig in Figure::ALL {
        let path = dir.join(fig.file_name(Format::Png));
        draw(&f, fig, &opts, &path).unwrap_or_else(|e| panic!("{fig}: {e}"));
        let img = read_png(&path);
        assert!(img.w >= 1600, "{fig}: {} px wide", img.w);
        let (var, colours) = centre_stats(&img);
        assert!(var > 50.0, "{fig}: luminance variance {var} looks blank");
        assert!(colours >= 2, "{fig}: {colours} colours in the plot area");
        // Data, not just black and grey axes: some saturated pixel is drawn.
        let coloured = img.data.chunks(3).any(|p| {
            let (mx, mn) = (p.iter().max().unwrap(), p.iter().min().unwrap());
            mx - mn > 60
        });
        let ink_only = [Figure::Orbit, Figure::ElastoplasticBalls];
        assert!(
            coloured || ink_only.contains(&fig),
            "{fig}: no coloured pixel"
        );
    }
}

#[test]
fn size_options_are_honoured() {
    let f = fixture();
    let dir = out_dir("size");
    let path = dir.join("spectrum.png");
    let opts = FigureOptions {
        width: Some(2400),
        height: Some(900),
        fmax: Some(300.0),
        ..Default::default()
    };
    render_spectrum(&f.spectrum, &opts, &path).unwrap();
    let img = read_png(&path);
    assert_eq!((img.w, img.h), (2400, 900));
}

/// Text nodes of an SVG, in document order.
fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let open_end = rest.find('>').unwrap();
        let close = rest.find("</text>").unwrap();
        out.push(rest[open_end + 1..close].trim().to_string());
        rest = &rest[close + 7..];
    }
    out
}

/// Element counts of an SVG by tag, sorted.
fn svg_tags(svg: &str) -> Vec<(String, usize)> {
    let mut m = std::collections::BTreeMap::new();
    for part in svg.split('<').skip(1) {
        let tag: String = part
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        if !tag.is_empty() {
            *m.entry(tag).or_insert(0) += 1;
        }
    }
    m.into_iter().collect()
}

/// The SVG text of `fig` drawn from `f` with `opts` (as SVG) into `dir`.
fn svg_of(f: &Fixture, fig: Figure, opts: FigureOptions, dir: &Path) -> String {
    let path = dir.join(fig.file_name(Format::Svg));
    let opts = FigureOptions {
        format: Format::Svg,
        ..opts
    };
    draw(f, fig, &opts, &path).unwrap_or_else(|e| panic!("{fig}: {e}"));
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{fig}");
    svg
}

#[test]
fn every_svg_carries_its_axis_labels_and_units() {
    let f = fixture();
    let dir = out_dir("svg");
    let expect: &[(Figure, &[&str])] = &[
        (Figure::Timeseries, &["Time t (s)", "x (µm)", "y (µm)"]),
        (Figure::Orbit, &["x (µm)", "y (µm)"]),
        (Figure::Phase, &["x (µm)", "ẋ (µm/s)", "y (µm)", "ẏ (µm/s)"]),
        (
            Figure::Poincare,
            &["x (µm)", "ẋ (µm/s)", "ẏ (µm/s)", "shaft", "ball-pass"],
        ),
        (
            Figure::Spectrum,
            &[
                "Frequency f (Hz)",
                "Amplitude of x (µm)",
                "1X",
                "BPF",
                "2 BPF",
            ],
        ),
        (
            Figure::Envelope,
            &[
                "Envelope spectrum",
                "Frequency f (Hz)",
                "Envelope amplitude of y (µm)",
            ],
        ),
        (
            Figure::Panel,
            &["x (µm)", "ẋ (µm/s)", "Frequency f (Hz)", "Amplitude (µm)"],
        ),
        (
            Figure::Bifurcation,
            &[
                "Rotor mass M (kg)",
                "Peaks of x (µm)",
                "Peaks of y (µm)",
                "chaotic",
                "period-3",
                "quasi-periodic",
            ],
        ),
        (
            Figure::Waterfall,
            &[
                "Frequency f (Hz)",
                "Rotor mass M (kg)",
                "Amplitude of x (µm)",
            ],
        ),
        (
            Figure::WaterfallHeatmap,
            &["Frequency f (Hz)", "Rotor mass M (kg)", "µm"],
        ),
        (
            Figure::PeakToPeak,
            &[
                "Rotor mass M (kg)",
                "Peak-to-peak x (µm)",
                "Peak-to-peak y (µm)",
            ],
        ),
        (
            Figure::ElastoplasticBalls,
            &["Rotor mass M (kg)", "Balls in elastoplastic contact"],
        ),
        (
            Figure::RegimeMap,
            &[
                "Rotor mass M (kg)",
                "Rotational speed N (rpm)",
                "period-1",
                "(a) Motion class — fixture",
                "(b) Peak-to-peak x (log scale)",
                "Peak-to-peak x (µm)",
                "elastoplastic onset (hatched: elastoplastic)",
                "f_x = 1X",
                "f_y = 1X",
                "f_x = BPF",
                "f_y = BPF",
            ],
        ),
        (
            Figure::Campbell,
            &[
                "Campbell diagram",
                "Rotational speed N (rpm)",
                "Frequency f (Hz)",
                "2BPF",
                "x × BPF",
            ],
        ),
        (
            Figure::NaturalFrequencies,
            &["Natural frequencies", "f_x", "f_y", "predicted crossing"],
        ),
        (
            Figure::PanelCases,
            &[
                "(a1) M = 1 kg, orbit",
                "(c2) Poincaré map (ball-pass)",
                "ẏ (µm/s)",
                "Frequency f (Hz)",
            ],
        ),
        (
            Figure::Contact,
            &["Interference δ (µm)", "Normal force F (N)", "law 2"],
        ),
        (
            Figure::Race,
            &[
                "Race angle (deg)",
                "Residual depth (µm)",
                "outer race (stationary)",
            ],
        ),
        (
            Figure::RunUp,
            &["Shaft speed (rpm)", "Amplitude (µm)", "1X = f_x: 8100 rpm"],
        ),
        (
            Figure::OrderWaterfall,
            &[
                "Order (× shaft speed)",
                "Shaft speed (rpm)",
                "f_x = 135.0 Hz",
            ],
        ),
        (
            Figure::Continuation,
            &[
                "Continued periodic orbits",
                "Peak-to-peak x (µm)",
                "unstable orbit",
                "fold",
            ],
        ),
    ];
    assert_eq!(expect.len(), Figure::ALL.len());
    for (fig, labels) in expect {
        let texts = svg_texts(&svg_of(&f, *fig, FigureOptions::default(), &dir));
        for l in *labels {
            assert!(
                texts.iter().any(|t| t.contains(l)),
                "{fig}: no text `{l}` in {texts:?}"
            );
        }
    }
}

#[test]
fn displacements_are_drawn_in_micrometres() {
    // The fixture's x sits near -6 µm: its ticks must read like -6, not -6e-6 or -0.000006.
    let svg = svg_of(
        &fixture(),
        Figure::Timeseries,
        FigureOptions::default(),
        &out_dir("units"),
    );
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "\u{2212}6"), "{texts:?}");
    assert!(!texts.iter().any(|t| t.contains("e-")), "{texts:?}");
}

/// The texts and element counts of `fig`'s SVG (titled, `fmax`) match the stored snapshots
/// `{name}_texts` and `{name}_tags`.
fn assert_svg_structure(fig: Figure, fmax: Option<f64>, name: &str) {
    let opts = FigureOptions {
        title: Some("fixture, N = 2500 rpm".into()),
        fmax,
        ..Default::default()
    };
    let svg = svg_of(&fixture(), fig, opts, &out_dir(&format!("snap-{name}")));
    insta::assert_debug_snapshot!(format!("{name}_texts"), svg_texts(&svg));
    insta::assert_debug_snapshot!(format!("{name}_tags"), svg_tags(&svg));
}

#[test]
fn snapshot_spectrum_svg_structure() {
    assert_svg_structure(Figure::Spectrum, Some(800.0), "spectrum");
}

#[test]
fn snapshot_peak_to_peak_svg_structure() {
    assert_svg_structure(Figure::PeakToPeak, None, "peak_to_peak");
}

#[test]
fn mismatched_lengths_name_the_field_and_leave_no_file() {
    let mut ts = fixtures::timeseries();
    ts.vy.pop();
    let path = out_dir("bad").join("t.png");
    let err = render_timeseries(&ts, &FigureOptions::default(), &path).unwrap_err();
    match &err {
        PlotError::InvalidData { figure, field, .. } => {
            assert_eq!((figure.as_str(), field.as_str()), ("timeseries", "vy"));
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("vy"), "{err}");
    assert!(!path.exists());
}

#[test]
fn missing_poincare_sections_are_missing_data() {
    let err = render_poincare(
        &[],
        &FigureOptions::default(),
        out_dir("none").join("p.png"),
    )
    .unwrap_err();
    assert!(
        matches!(err, PlotError::MissingData { ref figure, .. } if figure == "poincare"),
        "{err:?}"
    );
    let e = PlotError::missing("bifurcation", "peaks.csv (per-point peaks of the sweep)");
    assert_eq!(
        e.to_string(),
        "figure `bifurcation` needs peaks.csv (per-point peaks of the sweep), which is missing"
    );
}

#[test]
fn bad_options_are_rejected_before_drawing() {
    let f = fixture();
    let path = out_dir("opts").join("s.png");
    for (opts, option) in [
        (
            FigureOptions {
                width: Some(10),
                ..Default::default()
            },
            "width",
        ),
        (
            FigureOptions {
                fmax: Some(-1.0),
                ..Default::default()
            },
            "fmax",
        ),
        (
            FigureOptions {
                xlim: Some((5.0, 1.0)),
                ..Default::default()
            },
            "xlim",
        ),
    ] {
        let err = render_spectrum(&f.spectrum, &opts, &path).unwrap_err();
        assert!(
            matches!(&err, PlotError::InvalidOption { option: o, .. } if o == option),
            "{err:?}"
        );
    }
    assert!(!path.exists());
}

#[test]
fn names_parse_back() {
    for fig in Figure::ALL {
        assert_eq!(fig.name().parse::<Figure>().unwrap(), fig);
    }
    assert!(matches!(
        "orbits".parse::<Figure>(),
        Err(PlotError::UnknownFigure { .. })
    ));
    for c in [
        MotionClass::Equilibrium,
        MotionClass::Period(1),
        MotionClass::Period(7),
        MotionClass::QuasiPeriodic,
        MotionClass::Chaotic,
        MotionClass::Undetermined,
    ] {
        assert_eq!(c.to_string().parse::<MotionClass>().unwrap(), c);
    }
    assert!("period-0".parse::<MotionClass>().is_err());
    assert!("periodic".parse::<MotionClass>().is_err());
    assert_eq!("svg".parse::<Format>().unwrap(), Format::Svg);
}

#[test]
fn classes_get_distinct_colours() {
    let classes = [
        MotionClass::Equilibrium,
        MotionClass::Period(1),
        MotionClass::Period(2),
        MotionClass::Period(3),
        MotionClass::Period(4),
        MotionClass::Period(5),
        MotionClass::QuasiPeriodic,
        MotionClass::Chaotic,
        MotionClass::Undetermined,
    ];
    let colours: std::collections::HashSet<_> = classes
        .iter()
        .map(|c| {
            let k = class_color(*c);
            (k.0, k.1, k.2)
        })
        .collect();
    assert_eq!(colours.len(), classes.len());
}

#[test]
fn output_is_deterministic() {
    let f = fixture();
    let dir = out_dir("determinism");
    for format in [Format::Png, Format::Svg] {
        let opts = FigureOptions {
            format,
            ..Default::default()
        };
        let a = dir.join(format!("a.{}", format.extension()));
        let b = dir.join(format!("b.{}", format.extension()));
        render_bifurcation(&f.bifurcation, &opts, &a).unwrap();
        render_bifurcation(&f.bifurcation, &opts, &b).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    }
}

#[test]
fn xlim_and_fmax_narrow_the_axes() {
    let opts = FigureOptions {
        xlim: Some((150.0, 250.0)),
        ..Default::default()
    };
    let svg = svg_of(&fixture(), Figure::Spectrum, opts, &out_dir("ranges"));
    let texts = svg_texts(&svg);
    // Only the ball-pass line lies in 150–250 Hz; 1X and the harmonics are not labelled.
    assert!(texts.iter().any(|t| t == "BPF"), "{texts:?}");
    assert!(
        !texts.iter().any(|t| t == "1X" || t == "2 BPF"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "200"), "{texts:?}");
    assert!(!texts.iter().any(|t| t == "400"), "{texts:?}");
}

#[test]
fn degenerate_inputs_draw_without_panicking() {
    let dir = out_dir("degenerate");
    let opts = FigureOptions::default();
    let p = |n: &str| dir.join(n);
    // Equilibrium: a constant response, a flat spectrum, one repeated section point.
    let n = 1000;
    let mut ts = TimeSeries {
        t: (0..n).map(|i| i as f64 * 1e-4).collect(),
        x: vec![-3e-6; n],
        vx: vec![0.0; n],
        y: vec![0.0; n],
        vy: vec![0.0; n],
        steady_start: Some(0.05),
    };
    ts.x[500] = f64::NAN;
    let sp = Spectrum {
        frequency_hz: (0..100).map(|i| i as f64).collect(),
        amplitude_x: vec![0.0; 100],
        amplitude_y: vec![0.0; 100],
        lines: vec![Line::new(41.67, "1X"), Line::new(5000.0, "far")],
    };
    let pc = PoincareSet {
        clock: "shaft".into(),
        points: vec![StatePoint::default(); 50],
    };
    render_timeseries(&ts, &opts, p("t.png")).unwrap();
    render_orbit(&ts, &opts, p("o.png")).unwrap();
    render_phase(&ts, &opts, p("ph.png")).unwrap();
    render_spectrum(&sp, &opts, p("s.png")).unwrap();
    render_panel(&ts, &pc, &sp, &opts, p("panel.png")).unwrap();
    let one = |v: f64| BifurcationPoint {
        parameter: 1.0,
        axis: if v > 0.0 { Axis::X } else { Axis::Y },
        value: v,
    };
    let b = Bifurcation {
        parameter: SweepParameter::rotor_mass(),
        points: vec![one(1e-6), one(-1e-6)],
        classes: vec![ClassAt {
            parameter: 1.0,
            class: MotionClass::Equilibrium,
        }],
    };
    render_bifurcation(&b, &opts, p("b.png")).unwrap();
    let pp = PeakToPeak {
        parameter: SweepParameter::rotational_speed(),
        points: vec![PeakToPeakPoint {
            parameter: 2500.0,
            x: 0.0,
            y: 0.0,
        }],
    };
    render_peak_to_peak(&pp, &opts, p("pp.png")).unwrap();
    let e = ElastoplasticBalls {
        parameter: SweepParameter::rotational_speed(),
        points: vec![ElastoplasticPoint {
            parameter: 2500.0,
            balls: 0,
        }],
        ball_count: None,
    };
    render_elastoplastic_balls(&e, &opts, p("e.png")).unwrap();
    let r = RegimeMap {
        parameter_a: SweepParameter::rotor_mass(),
        parameter_b: SweepParameter::rotational_speed(),
        cells: vec![RegimeCell {
            a: 1.0,
            b: 2500.0,
            class: MotionClass::Period(2),
            elastoplastic: true,
            x_pp: 1e-5,
        }],
        curves: Vec::new(),
        note: None,
    };
    render_regime_map(&r, &opts, p("r.png")).unwrap();
    let w = fixtures::waterfall(3);
    let narrow = FigureOptions {
        xlim: Some((5.0, 6.0)),
        ..Default::default()
    };
    assert!(matches!(
        render_waterfall_heatmap(&w, &narrow, p("wh.png")),
        Err(PlotError::InvalidOption { .. })
    ));
    assert!(!p("wh.png").exists());
}

fn encode_rgb(w: u32, h: u32, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc.write_header().unwrap();
    wr.write_image_data(data).unwrap();
    wr.finish().unwrap();
    out
}

fn decode_rgb(bytes: &[u8]) -> Rgb {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    Rgb {
        w: info.width as usize,
        h: info.height as usize,
        data: buf,
    }
}

#[test]
fn thumbnails_average_pixel_blocks_by_the_smallest_fitting_factor() {
    // 5 × 4 pixels, red = 10·x + y, green = 200 − 40·y, blue = 7; max width 2 → factor 3,
    // a 2 × 2 thumbnail of the blocks x ∈ {0..3, 3..5}, y ∈ {0..3, 3..4}
    let (w, h) = (5u32, 4u32);
    let mut data = Vec::new();
    for y in 0..h {
        for x in 0..w {
            data.extend([(10 * x + y) as u8, (200 - 40 * y) as u8, 7]);
        }
    }
    let src = Path::new("test.png");
    let t = decode_rgb(&png_thumbnail(&encode_rgb(w, h, &data), 2, src).unwrap());
    assert_eq!((t.w, t.h), (2, 2));
    // block means by hand: red 10·(mean x) + (mean y), green 200 − 40·(mean y)
    let expected: [[u8; 3]; 4] = [
        [11, 160, 7], // x 0..3 (mean 1), y 0..3 (mean 1)
        [36, 160, 7], // x 3..5 (mean 3.5), y 0..3
        [13, 80, 7],  // x 0..3, y = 3
        [38, 80, 7],  // x 3..5, y = 3
    ];
    for (i, e) in expected.iter().enumerate() {
        assert_eq!(&t.data[3 * i..3 * i + 3], e, "thumbnail pixel {i}");
    }
    // narrow enough already: the same pixels, re-encoded
    let same = decode_rgb(&png_thumbnail(&encode_rgb(w, h, &data), 5, src).unwrap());
    assert_eq!((same.w, same.h, &same.data), (5, 4, &data));
    // not a PNG: an error naming the source
    let e = png_thumbnail(b"GIF89a", 100, src).unwrap_err().to_string();
    assert!(e.contains("test.png"), "{e}");
}

/// A kept thumbnail is the figure drawn anew at the thumbnail's width (the same pixels as
/// the figure drawn at that size), not a shrunk copy of the full one: its text keeps the
/// sizes of a figure that small.
#[test]
fn kept_thumbnails_are_the_figure_drawn_at_their_size() {
    let f = fixture();
    let dir = out_dir("kept_thumbnails");
    let (a, b, moved) = (dir.join("a.png"), dir.join("b.png"), dir.join("moved.png"));
    let opts = FigureOptions::default();
    rotorbear_plot::keep_thumbnails(Some(300));
    draw(&f, Figure::Orbit, &opts, &a).unwrap();
    draw(&f, Figure::Spectrum, &opts, &b).unwrap();
    rotorbear_plot::move_thumbnail(&b, &moved);
    // the figure drawn at 300 px wide and its default height scaled alike, rounded
    let at_300 = |fig: Figure, name: &str| {
        let (w, h) = fig.default_size();
        let small = FigureOptions {
            width: Some(300),
            height: Some((h * 300 + w / 2) / w),
            ..FigureOptions::default()
        };
        let p = dir.join(name);
        draw(&f, fig, &small, &p).unwrap();
        decode_rgb(&std::fs::read(p).unwrap())
    };
    // another width is not the one kept; the kept one is taken once
    assert_eq!(rotorbear_plot::take_thumbnail(&a, 299), None);
    let kept = rotorbear_plot::take_thumbnail(&a, 300).expect("kept while drawing");
    let (k, o) = (decode_rgb(&kept), at_300(Figure::Orbit, "orbit-300.png"));
    assert_eq!((k.w, k.h), (300, 263));
    assert!(
        k.data == o.data,
        "the orbit's thumbnail is not the orbit drawn at 300 px"
    );
    assert_eq!(rotorbear_plot::take_thumbnail(&a, 300), None);
    assert_eq!(rotorbear_plot::take_thumbnail(&b, 300), None, "moved");
    let kept = rotorbear_plot::take_thumbnail(&moved, 300).expect("kept under its new path");
    assert!(decode_rgb(&kept).data == at_300(Figure::Spectrum, "spectrum-300.png").data);
    rotorbear_plot::keep_thumbnails(None);
    draw(&f, Figure::Orbit, &opts, &a).unwrap();
    assert_eq!(
        rotorbear_plot::take_thumbnail(&a, 300),
        None,
        "no longer kept"
    );
}

/// An orbit of 33 µm in x and 1.2 µm in y (as at 1.46 kg, 2500 rpm): with free axes (the
/// default) the y ticks read tenths of a µm, the orbit fills the box; with equal axes one µm
/// is as long on both, so the y axis spans about as many µm as x and its ticks are whole µm.
#[test]
fn the_orbit_fills_its_box_unless_equal_axes_are_asked_for() {
    let mut ts = TimeSeries {
        steady_start: Some(0.0),
        ..Default::default()
    };
    for i in 0..2000 {
        let (t, w) = (i as f64 * 1e-4, 2.0 * std::f64::consts::PI * 40.0);
        ts.t.push(t);
        ts.x.push(16.5e-6 * (1.0 + (w * t).cos()));
        ts.vx.push(-16.5e-6 * w * (w * t).sin());
        ts.y.push(0.6e-6 * (w * t).sin());
        ts.vy.push(0.6e-6 * w * (w * t).cos());
    }
    let dir = out_dir("orbit_aspect");
    let small_ticks = |aspect: OrbitAspect| {
        let path = dir.join(format!("{aspect:?}.svg"));
        let opts = FigureOptions {
            format: Format::Svg,
            orbit_aspect: aspect,
            ..Default::default()
        };
        render_orbit(&ts, &opts, &path).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        svg_texts(&svg)
            .iter()
            .filter_map(|t| t.replace('\u{2212}', "-").parse::<f64>().ok())
            .filter(|v| *v != 0.0 && v.abs() < 1.0)
            .count()
    };
    assert!(small_ticks(OrbitAspect::default()) >= 2, "free axes");
    assert_eq!(small_ticks(OrbitAspect::Equal), 0, "equal axes");
    assert_eq!("equal".parse::<OrbitAspect>().unwrap(), OrbitAspect::Equal);
    let e = "square".parse::<OrbitAspect>().unwrap_err().to_string();
    assert!(e.contains("square") && e.contains("free or equal"), "{e}");
}

/// The branch over a bifurcation diagram: renders, names the brute-force peaks and the branch,
/// and refuses an empty branch naming the field.
#[test]
fn a_branch_overlays_the_bifurcation_diagram() {
    let f = fixture();
    let dir = out_dir("branch-overlay");
    let path = dir.join("bifurcation-branch.svg");
    let opts = FigureOptions {
        format: Format::Svg,
        ..Default::default()
    };
    let mut bifurcation = f.bifurcation.clone();
    bifurcation.parameter = SweepParameter::rotational_speed();
    render_bifurcation_branch(&bifurcation, &f.branch, &opts, &path).unwrap();
    let texts = svg_texts(&std::fs::read_to_string(&path).unwrap());
    for l in [
        "brute-force peaks",
        "stable orbit",
        "unstable orbit",
        "fold",
    ] {
        assert!(texts.iter().any(|t| t == l), "{l} missing from {texts:?}");
    }
    let empty = ContinuationBranch {
        points: Vec::new(),
        ..f.branch.clone()
    };
    let err =
        render_bifurcation_branch(&bifurcation, &empty, &opts, dir.join("e.svg")).unwrap_err();
    assert!(matches!(&err, PlotError::InvalidData { .. }), "{err:?}");
    assert!(err.to_string().contains("points"), "{err}");
}
