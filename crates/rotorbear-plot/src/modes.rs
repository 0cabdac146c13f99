//! Linearised-mode figures: the Campbell diagram (natural frequencies and excitation lines
//! against speed) and natural frequencies against rotor mass, crossings marked.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::render::{
    chart, close_box, de, legend_row, render, titled, Ctx, Draw, LegendMark, Panel,
};
use crate::style::{min_max, padded, FONT, INK, MARK, X_COLOR, Y_COLOR};
use crate::{Axis, Figure, FigureOptions, NaturalFrequencies, PlotError};

struct ModesFig<'a> {
    d: &'a NaturalFrequencies,
    title: &'static str,
}

fn axis_color(a: Axis) -> RGBColor {
    match a {
        Axis::X => X_COLOR,
        Axis::Y => Y_COLOR,
    }
}

impl Draw for ModesFig<'_> {
    fn grid(&self) -> (u32, u32) {
        (1, 1)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let (d, th) = (self.d, &ctx.theme);
        let area = titled(root, ctx, self.title)?;
        let mut legend: Vec<(String, RGBColor, LegendMark)> = d
            .modes
            .iter()
            .map(|m| (m.label.clone(), axis_color(m.axis), LegendMark::Line))
            .collect();
        if !d.excitations.is_empty() {
            legend.push(("excitation lines".into(), MARK, LegendMark::Line));
        }
        if !d.crossings.is_empty() {
            legend.push(("predicted crossing".into(), INK, LegendMark::Dot));
        }
        let area = legend_row(&area, th, &legend)?;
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
        let mut ch = chart(
            &area,
            th,
            &Panel {
                caption: None,
                x: xr.clone(),
                y: 0.0..top,
                xdesc: &d.parameter.label(),
                ydesc: "Frequency f (Hz)",
                y_integer: false,
            },
        )?;
        let clip = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
            // Cut each segment at the top edge so that no line runs over the frame.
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
        };
        let font = (FONT, th.tick).into_font().color(&MARK);
        for e in &d.excitations {
            let pts = clip(&e.points);
            ch.draw_series(
                pts.chunks(2)
                    .map(|s| PathElement::new(s.to_vec(), MARK.stroke_width(th.line.div_ceil(2)))),
            )
            .map_err(de)?;
            // Label where the line leaves the plot, or at its right end.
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
        for m in &d.modes {
            let c = axis_color(m.axis);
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
        let r = (th.dot * 3 + 2) as u32;
        let label_font = (FONT, th.tick).into_font().color(&INK);
        // Labels of crossings at about the same frequency stack: the highest group upwards
        // from its line, the others downwards, so that neighbours do not overprint.
        let mut groups: Vec<f64> = Vec::new();
        for c in &d.crossings {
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
        for c in &d.crossings {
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
        close_box(&ch, th)
    }
}

fn check(d: &NaturalFrequencies, fig: Figure) -> Result<(), PlotError> {
    if d.modes.iter().all(|m| m.points.is_empty()) {
        return Err(PlotError::invalid(fig.name(), "modes", "has no points"));
    }
    Ok(())
}

/// Campbell diagram: natural frequencies (with their range over the ball positions shaded)
/// against shaft speed, the excitation lines (1X, BPF, 2BPF) and their crossings, the
/// predicted critical speeds.
pub fn render_campbell(
    d: &NaturalFrequencies,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    check(d, Figure::Campbell)?;
    let fig = ModesFig {
        d,
        title: "Campbell diagram",
    };
    render(&fig, Figure::Campbell, opts, path.as_ref())
}

/// Natural frequencies against rotor mass with the ball-pass line and the predicted resonance
/// masses where they cross.
pub fn render_natural_frequencies(
    d: &NaturalFrequencies,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    check(d, Figure::NaturalFrequencies)?;
    let fig = ModesFig {
        d,
        title: "Natural frequencies",
    };
    render(&fig, Figure::NaturalFrequencies, opts, path.as_ref())
}
