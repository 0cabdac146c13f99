//! The paper's panels (Figs. 8, 9, 13–15): orbit, phase portrait, Poincaré map and spectrum of
//! one run, or of several runs in rows.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::input::{check_poincare, check_series, check_spectrum, freq_range};
use super::panels::{orbit_panel, phase_panel, poincare_panel, spectrum_panel};
use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::style::BOTH_AXES;
use crate::{Axis, Figure, PlotError, PoincareSet, Spectrum, TimeSeries};

/// One row of a multi-case panel: a labelled run.
#[derive(Debug, Clone, Copy)]
pub struct PanelCase<'a> {
    /// Row label naming what differs, e.g. `M = 1.46 kg`.
    pub label: &'a str,
    /// The run's response (orbit and phase portrait use its steady window).
    pub timeseries: &'a TimeSeries,
    /// One Poincaré section of the run.
    pub poincare: &'a PoincareSet,
    /// The run's spectrum.
    pub spectrum: &'a Spectrum,
}

impl PanelCase<'_> {
    fn check(&self) -> Result<(), Rejected> {
        check_series(self.timeseries)?;
        check_poincare(self.poincare)?;
        check_spectrum(self.spectrum)
    }

    /// Phase portrait, Poincaré map and spectrum of one direction in three cells, with
    /// the captions `captions`.
    fn draw_direction<DB: DrawingBackend>(
        &self,
        cells: &[DrawingArea<DB, Shift>],
        ctx: &Ctx,
        axis: Axis,
        captions: [String; 3],
    ) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let [phase, section, spectrum] = &captions;
        phase_panel(&cells[0], th, phase, self.timeseries, axis)?;
        poincare_panel(&cells[1], th, section, self.poincare, axis)?;
        let fr = freq_range(self.spectrum, ctx.opts);
        spectrum_panel(
            &cells[2],
            th,
            spectrum,
            self.spectrum,
            axis,
            &fr,
            "Amplitude (µm)",
        )
    }
}

pub(crate) struct PanelFig<'a>(pub(crate) PanelCase<'a>);

impl ChartSpec for PanelFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(
            Figure::Panel,
            "Orbit, phase portrait, Poincaré map and spectrum",
        )
        .grid(4, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        self.0.check()
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let run = &self.0;
        let (w, _) = area.dim_in_pixel();
        let (left, right) = area.split_horizontally(w / 4);
        // The orbit gets the middle of the left column, square-ish.
        let (_, h) = left.dim_in_pixel();
        let pad = h.saturating_sub(w / 4 + w / 40) / 2;
        let orbit_area = left.margin(pad, pad, 0, 0);
        let aspect = ctx.opts.orbit_aspect;
        orbit_panel(&orbit_area, &ctx.theme, "(a) Orbit", run.timeseries, aspect)?;
        let cells = right.split_evenly((2, 3));
        let clock = &run.poincare.clock;
        // the long captions where they fit (about 0.6 em a character), else the short ones
        let cell_w = cells[0].dim_in_pixel().0 as f64;
        let long = 0.6 * ctx.theme.caption * 30.0 <= cell_w;
        for (row, axis) in BOTH_AXES.into_iter().enumerate() {
            let (k, a) = (row + 1, axis.name());
            let captions = if long {
                [
                    format!("(b{k}) Phase portrait, {a}"),
                    format!("(c{k}) Poincaré map, {a} ({clock})"),
                    format!("(d{k}) Spectrum, {a}"),
                ]
            } else {
                [
                    format!("(b{k}) phase, {a}"),
                    format!("(c{k}) Poincaré, {a}"),
                    format!("(d{k}) spectrum, {a}"),
                ]
            };
            run.draw_direction(&cells[3 * row..3 * row + 3], ctx, axis, captions)?;
        }
        Ok(())
    }
}

pub(crate) struct PanelCasesFig<'a> {
    pub(crate) cases: &'a [PanelCase<'a>],
    pub(crate) axis: Axis,
}

impl ChartSpec for PanelCasesFig<'_> {
    fn sheet(&self) -> Sheet {
        let (a, rows) = (self.axis.name(), self.cases.len() as u32);
        let title = format!("Orbit, phase portrait, Poincaré map and spectrum, {a}-direction");
        Sheet::new(Figure::PanelCases, title)
            .grid(4, rows)
            .default_height(Some(120 + 560 * rows))
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.cases.is_empty() {
            return Err(Rejected::missing("at least one case"));
        }
        self.cases.iter().try_for_each(PanelCase::check)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let cells = area.split_evenly((self.cases.len(), 4));
        for (r, case) in self.cases.iter().enumerate() {
            let (k, l) = (r + 1, case.label);
            let c = &cells[4 * r..4 * r + 4];
            let orbit = format!("(a{k}) {l}, orbit");
            orbit_panel(
                &c[0],
                &ctx.theme,
                &orbit,
                case.timeseries,
                ctx.opts.orbit_aspect,
            )?;
            let captions = [
                format!("(b{k}) phase portrait"),
                format!("(c{k}) Poincaré map ({})", case.poincare.clock),
                format!("(d{k}) spectrum"),
            ];
            case.draw_direction(&c[1..], ctx, self.axis, captions)?;
        }
        Ok(())
    }
}
