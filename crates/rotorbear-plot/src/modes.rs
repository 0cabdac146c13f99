//! Linearised-mode figures: the Campbell diagram (natural frequencies and excitation lines
//! against speed) and natural frequencies against rotor mass, crossings marked.

use std::ops::Range;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, Chart, LegendEntry, Panel};
use crate::style::{min_max, padded, Theme, FONT, INK, MARK};
use crate::{Crossing, Excitation, Figure, ModeLine, NaturalFrequencies, PlotError};

pub(crate) struct ModesFig<'a> {
    pub(crate) d: &'a NaturalFrequencies,
    /// [`Figure::Campbell`] or [`Figure::NaturalFrequencies`].
    pub(crate) figure: Figure,
}

impl ChartSpec for ModesFig<'_> {
    fn sheet(&self) -> Sheet {
        let title = match self.figure {
            Figure::Campbell => "Campbell diagram",
            _ => "Natural frequencies",
        };
        Sheet::new(self.figure, title)
    }
    fn legend(&self) -> Vec<LegendEntry> {
        let d = self.d;
        let mut legend: Vec<LegendEntry> = d
            .modes
            .iter()
            .map(|m| LegendEntry::line(m.label.clone(), m.axis.color()))
            .collect();
        if !d.excitations.is_empty() {
            legend.push(LegendEntry::line("excitation lines", MARK));
        }
        if !d.crossings.is_empty() {
            legend.push(LegendEntry::dot("predicted crossing", INK));
        }
        legend
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.d.modes.iter().all(|m| m.points.is_empty()) {
            return Err(Rejected::invalid("modes", "has no points"));
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let (d, th) = (self.d, &ctx.theme);
        let xr = match ctx.opts.xlim {
            Some((a, b)) => a..b,
            None => {
                let (lo, hi) = min_max(
                    d.modes
                        .iter()
                        .flat_map(|m| m.points.iter().map(|p| p.parameter)),
                );
                let (lo, hi) = padded(lo, hi, 0.015);
                lo..hi
            }
        };
        // The mode lines set the scale; excitation lines leave the plot above it.
        let (_, top) = min_max(
            d.modes
                .iter()
                .flat_map(|m| m.points.iter().map(|p| p.max_hz.max(p.frequency_hz))),
        );
        let top = ctx.opts.fmax.unwrap_or(1.6 * top);
        let xdesc = d.parameter.label();
        let mut ch = Panel::new(xr.clone(), 0.0..top, &xdesc, "Frequency f (Hz)").on(area, th)?;
        draw_excitations(&mut ch, th, &d.excitations, top)?;
        draw_modes(&mut ch, th, &d.modes)?;
        mark_crossings(&mut ch, th, &d.crossings, &xr, top)?;
        close_box(&ch, th)
    }
}

/// Cuts each segment of `pts` at the frequency `top` so that no line runs over the frame;
/// returns the kept segments as pairs of points.
fn clip_below(pts: &[(f64, f64)], top: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in pts.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if y0 > top && y1 > top {
            continue;
        }
        let cut = |xa: f64, ya: f64, xb: f64, yb: f64| {
            if ya <= top {
                (xa, ya)
            } else {
                (xa + (top - ya) / (yb - ya) * (xb - xa), top)
            }
        };
        out.push(cut(x0, y0, x1, y1));
        out.push(cut(x1, y1, x0, y0));
    }
    out
}

/// Excitation lines (1X, BPF, …), clipped at `top`, each labelled where it leaves the plot
/// or at its right end.
fn draw_excitations<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    excitations: &[Excitation],
    top: f64,
) -> Result<(), PlotError> {
    let font = (FONT, th.tick).into_font().color(&MARK);
    for e in excitations {
        let pts = clip_below(&e.points, top);
        ch.draw_series(
            pts.chunks(2)
                .map(|s| PathElement::new(s.to_vec(), MARK.stroke_width(th.line.div_ceil(2)))),
        )
        .map_err(de)?;
        if let Some(&(x, y)) = pts.last() {
            let pos = if y >= top * 0.999 {
                Pos::new(HPos::Right, VPos::Top)
            } else {
                Pos::new(HPos::Right, VPos::Bottom)
            };
            ch.plotting_area()
                .draw(&Text::new(e.label.clone(), (x, y), font.clone().pos(pos)))
                .map_err(de)?;
        }
    }
    Ok(())
}

/// Each mode's frequency line over the band of its range over the ball positions.
fn draw_modes<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    modes: &[ModeLine],
) -> Result<(), PlotError> {
    for m in modes {
        let c = m.axis.color();
        let band: Vec<(f64, f64)> = m
            .points
            .iter()
            .map(|p| (p.parameter, p.max_hz))
            .chain(m.points.iter().rev().map(|p| (p.parameter, p.min_hz)))
            .filter(|p| p.1.is_finite())
            .collect();
        if band.len() > 2 {
            ch.draw_series(std::iter::once(Polygon::new(band, c.mix(0.18).filled())))
                .map_err(de)?;
        }
        ch.draw_series(LineSeries::new(
            m.points
                .iter()
                .filter(|p| p.frequency_hz.is_finite())
                .map(|p| (p.parameter, p.frequency_hz)),
            c.stroke_width(th.line),
        ))
        .map_err(de)?;
    }
    Ok(())
}

/// Circles and labels at the predicted crossings inside the plot.
fn mark_crossings<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    crossings: &[Crossing],
    xr: &Range<f64>,
    top: f64,
) -> Result<(), PlotError> {
    let r = (th.dot * 3 + 2) as u32;
    let label_font = (FONT, th.tick).into_font().color(&INK);
    // Labels of crossings at about the same frequency stack: the highest group upwards
    // from its line, the others downwards, so that neighbours do not overprint.
    let mut groups: Vec<f64> = Vec::new();
    for c in crossings {
        if !groups
            .iter()
            .any(|g| (g - c.frequency_hz).abs() <= 0.02 * g.abs())
        {
            groups.push(c.frequency_hz);
        }
    }
    groups.sort_by(|a, b| b.total_cmp(a));
    let mut used = vec![0i32; groups.len()];
    let step = (th.tick * 1.3) as i32;
    for c in crossings {
        if !(c.frequency_hz <= top && xr.start <= c.parameter && c.parameter <= xr.end) {
            continue;
        }
        let g = groups
            .iter()
            .position(|g| (g - c.frequency_hz).abs() <= 0.02 * g.abs())
            .unwrap_or(0);
        let k = used[g];
        used[g] += 1;
        let dy = if g == 0 {
            -(step * (k + 1)) + step / 4
        } else {
            step / 4 + step * k
        };
        let at = (c.parameter, c.frequency_hz);
        ch.draw_series(std::iter::once(Circle::new(
            at,
            r,
            INK.stroke_width(th.line.max(2)),
        )))
        .map_err(de)?;
        ch.draw_series(std::iter::once(
            EmptyElement::at(at)
                + Text::new(
                    c.label.clone(),
                    (r as i32, dy),
                    label_font.clone().pos(Pos::new(HPos::Left, VPos::Top)),
                ),
        ))
        .map_err(de)?;
    }
    Ok(())
}
