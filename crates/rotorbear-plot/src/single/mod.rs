//! Single-run figures: time history, orbit, phase portrait, Poincaré map, spectrum; the
//! paper's panels of them are in [`paper_panel`]. Each figure is a [`ChartSpec`] laying out
//! the panels of [`panels`] for x and y; [`input`] holds what they require of their input.

mod input;
mod panels;
mod paper_panel;

use std::borrow::Cow;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{ChartSpec, Ctx, Rejected};
use crate::style::BOTH_AXES;
use crate::{Figure, FigureOptions, PlotError, PoincareSet, Spectrum, TimeSeries};
use input::{check_poincare, check_series, check_spectrum, freq_range, letter, time_range};
use panels::{orbit_panel, phase_panel, poincare_panel, spectrum_panel, time_panel};
pub use paper_panel::{render_panel, render_panel_cases, PanelCase};

struct TimeFig<'a>(&'a TimeSeries);

impl ChartSpec for TimeFig<'_> {
    fn figure(&self) -> Figure {
        Figure::Timeseries
    }
    fn title(&self) -> Cow<'static, str> {
        "Time history".into()
    }
    fn grid(&self) -> (u32, u32) {
        (1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let ts = self.0;
        let parts = area.split_evenly((2, 1));
        let r = time_range(ts, ctx.opts);
        let shaded = if ts.steady_start.is_some_and(|s| s < r.end) {
            " (shaded: steady window)"
        } else {
            ""
        };
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            let caption = format!("{}{shaded}", axis.panel_caption());
            time_panel(part, &ctx.theme, &caption, ts, axis, &r)?;
        }
        Ok(())
    }
}

/// Time history: x and y against time in two panels, steady window shaded (Figs. 3, 4).
pub fn render_timeseries(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    TimeFig(ts).render(opts, path)
}

struct OrbitFig<'a>(&'a TimeSeries);

impl ChartSpec for OrbitFig<'_> {
    fn figure(&self) -> Figure {
        Figure::Orbit
    }
    fn title(&self) -> Cow<'static, str> {
        "Orbit".into()
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        orbit_panel(area, &ctx.theme, "Rotor centre, steady state", self.0)
    }
}

/// Orbit: y against x over the steady window, equal scales.
pub fn render_orbit(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    OrbitFig(ts).render(opts, path)
}

struct PhaseFig<'a>(&'a TimeSeries);

impl ChartSpec for PhaseFig<'_> {
    fn figure(&self) -> Figure {
        Figure::Phase
    }
    fn title(&self) -> Cow<'static, str> {
        "Phase portrait".into()
    }
    fn grid(&self) -> (u32, u32) {
        (2, 1)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let parts = area.split_evenly((1, 2));
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            phase_panel(part, &ctx.theme, axis.panel_caption(), self.0, axis)?;
        }
        Ok(())
    }
}

/// Phase portraits x–ẋ and y–ẏ over the steady window, side by side.
pub fn render_phase(
    ts: &TimeSeries,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PhaseFig(ts).render(opts, path)
}

struct PoincareFig<'a>(&'a [PoincareSet]);

impl ChartSpec for PoincareFig<'_> {
    fn figure(&self) -> Figure {
        Figure::Poincare
    }
    fn title(&self) -> Cow<'static, str> {
        "Poincaré map".into()
    }
    fn grid(&self) -> (u32, u32) {
        (2, self.0.len() as u32)
    }
    fn default_height(&self) -> Option<u32> {
        (self.0.len() > 1).then(|| 700 * self.0.len() as u32)
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.0.is_empty() {
            return Err(Rejected::missing("at least one Poincaré section (clock)"));
        }
        self.0.iter().try_for_each(check_poincare)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let rows = area.split_evenly((self.0.len(), 2));
        for (k, set) in self.0.iter().enumerate() {
            let n = set.points.len();
            for (j, axis) in BOTH_AXES.into_iter().enumerate() {
                let (i, a) = (2 * k + j, axis.name());
                let caption = format!("({}) {a}, {} clock, {n} points", letter(i), set.clock);
                poincare_panel(&rows[i], &ctx.theme, &caption, set, axis)?;
            }
        }
        Ok(())
    }
}

/// Poincaré maps: x–ẋ and y–ẏ section points, one row per clock.
pub fn render_poincare(
    sets: &[PoincareSet],
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    PoincareFig(sets).render(opts, path)
}

struct SpectrumFig<'a> {
    spectrum: &'a Spectrum,
    /// [`Figure::Spectrum`] or [`Figure::Envelope`].
    figure: Figure,
}

impl ChartSpec for SpectrumFig<'_> {
    fn figure(&self) -> Figure {
        self.figure
    }
    fn title(&self) -> Cow<'static, str> {
        match self.figure {
            Figure::Envelope => "Envelope spectrum",
            _ => "Amplitude spectrum",
        }
        .into()
    }
    fn grid(&self) -> (u32, u32) {
        (1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_spectrum(self.spectrum)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let s = self.spectrum;
        // What the y axes show, before "of x (µm)".
        let quantity = match self.figure {
            Figure::Envelope => "Envelope amplitude",
            _ => "Amplitude",
        };
        let parts = area.split_evenly((2, 1));
        let fr = freq_range(s, ctx.opts);
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            let ydesc = format!("{quantity} of {} (µm)", axis.name());
            let caption = axis.panel_caption();
            spectrum_panel(part, &ctx.theme, caption, s, axis, &fr, &ydesc)?;
        }
        Ok(())
    }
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
