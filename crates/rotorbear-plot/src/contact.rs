//! Load–unload curves of contact laws (`rotorbear contact`).

use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, LegendEntry, Panel};
use crate::style::{min_max, padded, UM};
use crate::{Figure, PlotError};

/// The loading and unloading curve of one contact law.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactCurve {
    /// Legend label (the law's name).
    pub label: String,
    /// (interference m, force N) while loading, increasing interference.
    pub loading: Vec<(f64, f64)>,
    /// (interference m, force N) while unloading, from the largest interference down to the
    /// residual.
    pub unloading: Vec<(f64, f64)>,
}

/// Okabe–Ito colours, one per law.
const LAW_COLORS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
];

pub(crate) struct ContactFig<'a>(pub(crate) &'a [ContactCurve]);

fn law_color(i: usize) -> RGBColor {
    LAW_COLORS[i % LAW_COLORS.len()]
}

impl ChartSpec for ContactFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Contact, "Contact law: loading and unloading")
    }
    fn legend(&self) -> Vec<LegendEntry> {
        self.0
            .iter()
            .enumerate()
            .map(|(i, c)| LegendEntry::line(c.label.clone(), law_color(i)))
            .collect()
    }
    fn check(&self) -> Result<(), Rejected> {
        Rejected::if_empty(self.0.iter().all(|c| c.loading.is_empty()), "curves")
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let all = || {
            self.0
                .iter()
                .flat_map(|c| c.loading.iter().chain(c.unloading.iter()))
        };
        let (_, x_hi) = min_max(all().map(|p| p.0 * UM));
        let (_, f_hi) = min_max(all().map(|p| p.1));
        let x = match ctx.opts.xlim {
            Some((a, b)) => a..b,
            None => 0.0..padded(0.0, x_hi, 0.03).1,
        };
        let y = 0.0..padded(0.0, f_hi, 0.06).1;
        let mut ch = Panel::new(x, y, "Interference δ (µm)", "Normal force F (N)")
            .caption("solid: loading; thin: unloading to the residual interference")
            .on(area, th)?;
        for (i, c) in self.0.iter().enumerate() {
            let col = law_color(i);
            ch.draw_series(LineSeries::new(
                c.loading.iter().map(|p| (p.0 * UM, p.1)),
                col.stroke_width(th.line),
            ))
            .map_err(de)?;
            ch.draw_series(LineSeries::new(
                c.unloading.iter().map(|p| (p.0 * UM, p.1)),
                col.stroke_width((th.line / 2).max(1)),
            ))
            .map_err(de)?;
        }
        close_box(&ch, th)
    }
}
