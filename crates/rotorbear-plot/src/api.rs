//! The public entry points, one `render_*` function per figure (the table in the crate
//! docs). Each states its figure's spec and hands it to [`ChartSpec::render`]; the spec
//! (title, legend, input check, panels) lives in the figure's module.

use std::path::Path;

use crate::contact::ContactFig;
use crate::continuation::{BranchOverlayFig, ContinuationFig};
use crate::figure::ChartSpec;
use crate::modes::ModesFig;
use crate::order::OrderFig;
use crate::race::RaceFig;
use crate::regime_map::RegimeFig;
use crate::runup::RunUpFig;
use crate::single::{
    OrbitFig, PanelCasesFig, PanelFig, PhaseFig, PoincareFig, SpectrumFig, TimeFig,
};
use crate::sweep::{BallsFig, BifurcationFig, PeakToPeakFig};
use crate::waterfall::{Heatmap, Waterfall3d};
use crate::{
    Axis, Bifurcation, ContactCurve, ContinuationBranch, ElastoplasticBalls, Figure, FigureOptions,
    NaturalFrequencies, OrderWaterfall, PanelCase, PeakToPeak, PlotError, PoincareSet,
    RaceProfiles, RegimeMap, RunUp, Spectrum, TimeSeries, Waterfall,
};

/// Defines the public entry points that take one figure input: each item
/// `name(input: Type) => spec;` becomes `pub fn name(input, opts, path)` rendering `spec`.
macro_rules! render_fns {
    ($($(#[$doc:meta])* $name:ident($input:ident: $ty:ty) => $spec:expr;)+) => {
        $(
            $(#[$doc])*
            pub fn $name(
                $input: $ty,
                opts: &FigureOptions,
                path: impl AsRef<Path>,
            ) -> Result<(), PlotError> {
                $spec.render(opts, path)
            }
        )+
    };
}

render_fns! {
    /// Time history: x and y against time in two panels, steady window shaded (Figs. 3, 4).
    render_timeseries(ts: &TimeSeries) => TimeFig(ts);

    /// Orbit: y against x over the steady window, each axis over its own range (equal scales
    /// with [`FigureOptions::orbit_aspect`] = [`crate::OrbitAspect::Equal`]).
    render_orbit(ts: &TimeSeries) => OrbitFig(ts);

    /// Phase portraits x–ẋ and y–ẏ over the steady window, side by side.
    render_phase(ts: &TimeSeries) => PhaseFig(ts);

    /// Poincaré maps: x–ẋ and y–ẏ section points, one row per clock.
    render_poincare(sets: &[PoincareSet]) => PoincareFig(sets);

    /// Amplitude spectra of x and y with labelled lines (1X, ball pass, harmonics).
    render_spectrum(s: &Spectrum) => SpectrumFig { spectrum: s, figure: Figure::Spectrum };

    /// Envelope spectra of x and y (band-pass, Hilbert envelope, FFT: `envelope.csv`) with the
    /// bearing's characteristic frequencies (FTF, BPFO, BPFI, BSF, 2×BSF) as labelled lines.
    render_envelope_spectrum(s: &Spectrum) => SpectrumFig { spectrum: s, figure: Figure::Envelope };

    /// Bifurcation diagram (Figs. 7, 12): peak dots of x and y against the sweep parameter,
    /// coloured by motion class when `b.classes` is given. Dots are merged per pixel, so a
    /// 2000-value sweep with 200 peaks each draws in well under a second.
    render_bifurcation(b: &Bifurcation) => BifurcationFig::new(b);

    /// Waterfall diagram (Figs. 5, 10): amplitude spectra of x and y stacked along the sweep
    /// parameter as 3-D lines with hidden parts removed; at most 60 slices are drawn, evenly
    /// spread. `opts.xlim` limits the parameter, `opts.fmax` the frequency.
    render_waterfall(w: &Waterfall) => Waterfall3d(w);

    /// Waterfall as a heat map: frequency against the sweep parameter, colour = amplitude
    /// on a log scale spanning four decades below the maximum (viridis).
    render_waterfall_heatmap(w: &Waterfall) => Heatmap(w);

    /// Peak-to-peak amplitude of x and y against the sweep parameter (Figs. 6, 11).
    render_peak_to_peak(p: &PeakToPeak) => PeakToPeakFig(p);

    /// Largest number of balls in elastoplastic contact against the sweep parameter (Fig. 16).
    render_elastoplastic_balls(e: &ElastoplasticBalls) => BallsFig(e);

    /// Regime map over two swept parameters: (a) the motion class, one coloured cell per grid
    /// point, elastoplastic cells hatched, the elastoplastic onset as a line and the resonance
    /// curves labelled; (b) the x peak-to-peak on a log colour scale.
    render_regime_map(r: &RegimeMap) => RegimeFig(r);

    /// Campbell diagram: natural frequencies (with their range over the ball positions shaded)
    /// against shaft speed, the excitation lines (1X, BPF, 2BPF) and their crossings, the
    /// predicted critical speeds.
    render_campbell(d: &NaturalFrequencies) => ModesFig { d, figure: Figure::Campbell };

    /// Natural frequencies against rotor mass with the ball-pass line and the predicted resonance
    /// masses where they cross.
    render_natural_frequencies(d: &NaturalFrequencies) => ModesFig { d, figure: Figure::NaturalFrequencies };

    /// Force against interference of one or more contact laws, loading and unloading.
    render_contact_curves(curves: &[ContactCurve]) => ContactFig(curves);

    /// Residual depth against angle of the inner and outer race.
    render_race_profiles(profiles: &RaceProfiles) => RaceFig(profiles);

    /// Run-up (or coast-down) figure: per-revolution amplitude of x and y against the
    /// instantaneous shaft speed, critical speeds dashed.
    render_run_up(run_up: &RunUp) => RunUpFig(run_up);

    /// Order-tracked waterfall: x spectra over windows of shaft revolutions, orders against speed,
    /// natural frequencies as the curves order = 60 f/N (circles where they cross 1X).
    render_order_waterfall(w: &OrderWaterfall) => OrderFig(w);

    /// Continued periodic orbits: peak-to-peak x and y against the parameter, stable orbits
    /// solid, unstable dashed, located bifurcations circled and labelled.
    render_continuation(b: &ContinuationBranch) => ContinuationFig(b);
}

/// The bifurcation diagram's brute-force peaks (grey) with a continued branch's smallest and
/// largest x and y over them (stable solid, unstable dashed, bifurcations labelled).
pub fn render_bifurcation_branch(
    sweep: &Bifurcation,
    branch: &ContinuationBranch,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    BranchOverlayFig { sweep, branch }.render(opts, path)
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
