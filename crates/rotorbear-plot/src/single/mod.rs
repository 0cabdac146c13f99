//! Single-run figures: time history, orbit, phase portrait, Poincaré map, spectrum; the
//! paper's panels of them are in [`paper_panel`]. Each figure is a [`ChartSpec`] laying out
//! the panels of [`panels`] for x and y; [`input`] holds what they require of their input.

mod input;
mod panels;
mod paper_panel;

use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::style::BOTH_AXES;
use crate::{Figure, PlotError, PoincareSet, Spectrum, TimeSeries};
use input::{check_poincare, check_series, check_spectrum, freq_range, letter, time_range};
use panels::{orbit_panel, phase_panel, poincare_panel, spectrum_panel, time_panel};
pub use paper_panel::PanelCase;
pub(crate) use paper_panel::{PanelCasesFig, PanelFig};

pub(crate) struct TimeFig<'a>(pub(crate) &'a TimeSeries);

impl ChartSpec for TimeFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Timeseries, "Time history").grid(1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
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

pub(crate) struct OrbitFig<'a>(pub(crate) &'a TimeSeries);

impl ChartSpec for OrbitFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Orbit, "Orbit")
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        orbit_panel(
            area,
            &ctx.theme,
            "Rotor centre, steady state",
            self.0,
            ctx.opts.orbit_aspect,
        )
    }
}

pub(crate) struct PhaseFig<'a>(pub(crate) &'a TimeSeries);

impl ChartSpec for PhaseFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Phase, "Phase portrait").grid(2, 1)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let parts = area.split_evenly((1, 2));
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            phase_panel(part, &ctx.theme, axis.panel_caption(), self.0, axis)?;
        }
        Ok(())
    }
}

pub(crate) struct PoincareFig<'a>(pub(crate) &'a [PoincareSet]);

impl ChartSpec for PoincareFig<'_> {
    fn sheet(&self) -> Sheet {
        let clocks = self.0.len() as u32;
        Sheet::new(Figure::Poincare, "Poincaré map")
            .grid(2, clocks)
            .default_height((clocks > 1).then_some(700 * clocks))
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.0.is_empty() {
            return Err(Rejected::missing("at least one Poincaré section (clock)"));
        }
        self.0.iter().try_for_each(check_poincare)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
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

pub(crate) struct SpectrumFig<'a> {
    pub(crate) spectrum: &'a Spectrum,
    /// [`Figure::Spectrum`] or [`Figure::Envelope`].
    pub(crate) figure: Figure,
}

impl ChartSpec for SpectrumFig<'_> {
    fn sheet(&self) -> Sheet {
        let title = match self.figure {
            Figure::Envelope => "Envelope spectrum",
            _ => "Amplitude spectrum",
        };
        Sheet::new(self.figure, title).grid(1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_spectrum(self.spectrum)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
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
