//! The public entry points, one `render_*` function per figure (the table in the crate
//! docs). Each states its figure's spec and hands it to [`ChartSpec::render`]; the spec
//! (title, legend, input check, panels) lives in the figure's module.

use std::path::Path;

use crate::contact::ContactFig;
use crate::figure::ChartSpec;
use crate::modes::ModesFig;
use crate::order::OrderFig;
use crate::race::RaceFig;
use crate::runup::RunUpFig;
use crate::single::{
    OrbitFig, PanelCasesFig, PanelFig, PhaseFig, PoincareFig, SpectrumFig, TimeFig,
};
use crate::sweep::{BallsFig, BifurcationFig, PeakToPeakFig, RegimeFig};
use crate::waterfall::{Heatmap, Waterfall3d};
use crate::{
    Axis, Bifurcation, ContactCurve, ElastoplasticBalls, Figure, FigureOptions, NaturalFrequencies,
    OrderWaterfall, PanelCase, PeakToPeak, PlotError, PoincareSet, RaceProfiles, RegimeMap, RunUp,
    Spectrum, TimeSeries, Waterfall,
};

/// Time history: x and y against time in two panels, steady window shaded (Figs. 3, 4).
pub fn render_timeseries(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    TimeFig(ts).render(opts, path)
}

/// Orbit: y against x over the steady window, equal scales.
pub fn render_orbit(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    OrbitFig(ts).render(opts, path)
}

/// Phase portraits x–ẋ and y–ẏ over the steady window, side by side.
pub fn render_phase(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PhaseFig(ts).render(opts, path)
}

/// Poincaré maps: x–ẋ and y–ẏ section points, one row per clock.
pub fn render_poincare(
    sets: &[PoincareSet],
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PoincareFig(sets).render(opts, path)
}

/// Amplitude spectra of x and y with labelled lines (1X, ball pass, harmonics).
pub fn render_spectrum(
    s: &Spectrum,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    let figure = Figure::Spectrum;
    SpectrumFig {
        spectrum: s,
        figure,
    }
    .render(opts, path)
}

/// Envelope spectra of x and y (band-pass, Hilbert envelope, FFT: `envelope.csv`) with the
/// bearing's characteristic frequencies (FTF, BPFO, BPFI, BSF, 2×BSF) as labelled lines.
pub fn render_envelope_spectrum(
    s: &Spectrum,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    let figure = Figure::Envelope;
    SpectrumFig {
        spectrum: s,
        figure,
    }
    .render(opts, path)
}

/// The paper's panel (Figs. 8, 9, 13–15): (a) orbit; (b) phase portraits, (c) Poincaré maps
/// of one clock and (d) spectra, for x (top row) and y (bottom row).
pub fn render_panel(
    ts: &TimeSeries,
    poincare: &PoincareSet,
    spectrum: &Spectrum,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    let run = PanelCase {
        label: "",
        timeseries: ts,
        poincare,
        spectrum,
    };
    PanelFig(run).render(opts, path)
}

/// The paper's multi-case panels (Figs. 8, 9, 13–15): one row per case with (a) orbit,
/// (b) phase portrait, (c) Poincaré map and (d) spectrum of one direction.
/// The default height grows by 560 px per row.
pub fn render_panel_cases(
    cases: &[PanelCase],
    axis: Axis,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PanelCasesFig { cases, axis }.render(opts, path)
}

/// Bifurcation diagram (Figs. 7, 12): peak dots of x and y against the sweep parameter,
/// coloured by motion class when `b.classes` is given. Dots are merged per pixel, so a
/// 2000-value sweep with 200 peaks each draws in well under a second.
pub fn render_bifurcation(
    b: &Bifurcation,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    BifurcationFig::new(b).render(opts, path)
}

/// Waterfall diagram (Figs. 5, 10): amplitude spectra of x and y stacked along the sweep
/// parameter as 3-D lines with hidden parts removed; at most 60 slices are drawn, evenly
/// spread. `opts.xlim` limits the parameter, `opts.fmax` the frequency.
pub fn render_waterfall(
    w: &Waterfall,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    Waterfall3d(w).render(opts, path)
}

/// Waterfall as a heat map: frequency against the sweep parameter, colour = amplitude
/// on a log scale spanning four decades below the maximum (viridis).
pub fn render_waterfall_heatmap(
    w: &Waterfall,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    Heatmap(w).render(opts, path)
}

/// Peak-to-peak amplitude of x and y against the sweep parameter (Figs. 6, 11).
pub fn render_peak_to_peak(
    p: &PeakToPeak,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PeakToPeakFig(p).render(opts, path)
}

/// Largest number of balls in elastoplastic contact against the sweep parameter (Fig. 16).
pub fn render_elastoplastic_balls(
    e: &ElastoplasticBalls,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    BallsFig(e).render(opts, path)
}

/// Motion class over two swept parameters, one coloured cell per grid point.
pub fn render_regime_map(
    r: &RegimeMap,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    RegimeFig(r).render(opts, path)
}

/// Campbell diagram: natural frequencies (with their range over the ball positions shaded)
/// against shaft speed, the excitation lines (1X, BPF, 2BPF) and their crossings, the
/// predicted critical speeds.
pub fn render_campbell(
    d: &NaturalFrequencies,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    let figure = Figure::Campbell;
    ModesFig { d, figure }.render(opts, path)
}

/// Natural frequencies against rotor mass with the ball-pass line and the predicted resonance
/// masses where they cross.
pub fn render_natural_frequencies(
    d: &NaturalFrequencies,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    let figure = Figure::NaturalFrequencies;
    ModesFig { d, figure }.render(opts, path)
}

/// Force against interference of one or more contact laws, loading and unloading.
pub fn render_contact_curves(
    curves: &[ContactCurve],
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    ContactFig(curves).render(opts, path)
}

/// Residual depth against angle of the inner and outer race.
pub fn render_race_profiles(
    profiles: &RaceProfiles,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    RaceFig(profiles).render(opts, path)
}

/// Run-up (or coast-down) figure: per-revolution amplitude of x and y against the
/// instantaneous shaft speed, critical speeds dashed.
pub fn render_run_up(
    run_up: &RunUp,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    RunUpFig(run_up).render(opts, path)
}

/// Order-tracked waterfall: x spectra over windows of shaft revolutions, orders against speed,
/// natural frequencies as the curves order = 60 f/N (circles where they cross 1X).
pub fn render_order_waterfall(
    w: &OrderWaterfall,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    OrderFig(w).render(opts, path)
}
