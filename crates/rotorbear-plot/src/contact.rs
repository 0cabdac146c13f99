//! Load–unload curves of contact laws (`rotorbear contact`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{
    chart, close_box, de, legend_row, render, titled, Ctx, Draw, LegendMark, Panel,
};
use crate::style::{min_max, padded, UM};
use crate::{Figure, FigureOptions, PlotError};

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

struct ContactFig<'a>(&'a [ContactCurve]);

impl Draw for ContactFig<'_> {
    fn grid(&self) -> (u32, u32) {
        (1, 1)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let area = titled(root, ctx, "Contact law: loading and unloading")?;
        let color = |i: usize| LAW_COLORS[i % LAW_COLORS.len()];
        let legend: Vec<(String, RGBColor, LegendMark)> = self
            .0
            .iter()
            .enumerate()
            .map(|(i, c)| (c.label.clone(), color(i), LegendMark::Line))
            .collect();
        let area = legend_row(&area, th, &legend)?;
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
        let mut ch = chart(
            &area,
            th,
            &Panel {
                caption: Some("solid: loading; thin: unloading to the residual interference"),
                x,
                y,
                xdesc: "Interference δ (µm)",
                ydesc: "Normal force F (N)",
                y_integer: false,
            },
        )?;
        for (i, c) in self.0.iter().enumerate() {
            let col = color(i);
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

/// Force against interference of one or more contact laws, loading and unloading.
pub fn render_contact_curves(
    curves: &[ContactCurve],
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    if curves.is_empty() || curves.iter().all(|c| c.loading.is_empty()) {
        return Err(PlotError::invalid(
            Figure::Contact.name(),
            "curves",
            "is empty",
        ));
    }
    render(&ContactFig(curves), Figure::Contact, opts, path.as_ref())
}
