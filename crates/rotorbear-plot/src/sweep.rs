//! Sweep figures: bifurcation diagram, peak-to-peak curves, elastoplastic balls (the regime
//! map is in `regime_map`).

use std::collections::BTreeSet;
use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, draw_dots, LegendEntry, Panel};
use crate::style::{class_color, min_max, padded, BOTH_AXES, INK, UM};
use crate::{
    Axis, Bifurcation, ClassAt, ElastoplasticBalls, Figure, FigureOptions, MotionClass, PeakToPeak,
    PlotError, SweepParameter,
};

fn param_range(values: impl Iterator<Item = f64>, opts: &FigureOptions) -> Range<f64> {
    if let Some((a, b)) = opts.xlim {
        return a..b;
    }
    let (lo, hi) = min_max(values);
    let (lo, hi) = padded(lo, hi, 0.015);
    lo..hi
}

fn class_legend(classes: &BTreeSet<MotionClass>) -> Vec<LegendEntry> {
    classes
        .iter()
        .map(|c| LegendEntry::dot(c.to_string(), class_color(*c)))
        .collect()
}

/// Class of the sweep value nearest `p` (classes sorted by parameter).
fn class_near(classes: &[ClassAt], p: f64) -> MotionClass {
    if classes.is_empty() {
        return MotionClass::Undetermined;
    }
    let i = classes.partition_point(|c| c.parameter < p);
    let cand = [i.saturating_sub(1), i.min(classes.len() - 1)];
    let best = cand
        .iter()
        .min_by(|&&a, &&b| {
            (classes[a].parameter - p)
                .abs()
                .total_cmp(&(classes[b].parameter - p).abs())
        })
        .copied()
        .unwrap_or(0);
    classes[best].class
}

// ---------------------------------------------------------------- bifurcation

pub(crate) struct BifurcationFig<'a> {
    b: &'a Bifurcation,
    /// `b.classes` sorted by parameter.
    classes: Vec<ClassAt>,
}

impl<'a> BifurcationFig<'a> {
    /// The figure of `b`, its classes sorted by parameter.
    pub(crate) fn new(b: &'a Bifurcation) -> Self {
        let mut classes = b.classes.clone();
        classes.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
        BifurcationFig { b, classes }
    }

    fn present(&self) -> BTreeSet<MotionClass> {
        self.classes.iter().map(|c| c.class).collect()
    }
}

impl ChartSpec for BifurcationFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Bifurcation, "Bifurcation diagram").grid(1, 2)
    }
    fn legend(&self) -> Vec<LegendEntry> {
        class_legend(&self.present())
    }
    fn check(&self) -> Result<(), Rejected> {
        for axis in BOTH_AXES {
            if !self.b.points.iter().any(|p| p.axis == axis) {
                return Err(Rejected::invalid(
                    "points",
                    format!("has no {}-peaks", axis.name()),
                ));
            }
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let (b, th) = (self.b, &ctx.theme);
        let present = self.present();
        let palette: Vec<RGBColor> = if self.classes.is_empty() {
            vec![INK]
        } else {
            present.iter().map(|c| class_color(*c)).collect()
        };
        let index_of = |c: MotionClass| present.iter().position(|p| *p == c).unwrap_or(0) as u8;
        let xr = param_range(b.points.iter().map(|p| p.parameter), ctx.opts);
        let parts = area.split_evenly((2, 1));
        let xdesc = b.parameter.label();
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            let (lo, hi) = min_max(
                b.points
                    .iter()
                    .filter(|p| p.axis == axis && p.parameter >= xr.start && p.parameter <= xr.end)
                    .map(|p| p.value * UM),
            );
            let (lo, hi) = padded(lo, hi, 0.05);
            let ydesc = format!("Peaks of {} (µm)", axis.name());
            let ch = Panel::new(xr.clone(), lo..hi, &xdesc, &ydesc)
                .caption(axis.panel_caption())
                .on(part, th)?;
            // Consecutive points usually share a parameter: look its class up once.
            let mut last = (f64::NAN, 0u8);
            let pts = b.points.iter().filter(|p| p.axis == axis).map(|p| {
                let c = if self.classes.is_empty() {
                    0
                } else if p.parameter == last.0 {
                    last.1
                } else {
                    let c = index_of(class_near(&self.classes, p.parameter));
                    last = (p.parameter, c);
                    c
                };
                (p.parameter, p.value * UM, c)
            });
            // 2 px at least: the 1 px dots of a small figure (a report's thumbnail) fade out
            draw_dots(&ch, pts, &palette, th.dot.max(2))?;
            close_box(&ch, th)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------- peak-to-peak

pub(crate) struct PeakToPeakFig<'a>(pub(crate) &'a PeakToPeak);

// Panel helpers take the panel's data and labels flat; a struct would only rename them.
#[allow(clippy::too_many_arguments)]
fn curve_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    caption: &str,
    param: &SweepParameter,
    pts: &[(f64, f64)],
    color: RGBColor,
    ydesc: &str,
    y_integer: Option<f64>,
) -> Result<(), PlotError> {
    let th = &ctx.theme;
    let xr = param_range(pts.iter().map(|p| p.0), ctx.opts);
    let (lo, hi) = min_max(
        pts.iter()
            .filter(|p| p.0 >= xr.start && p.0 <= xr.end)
            .map(|p| p.1),
    );
    let yr = match y_integer {
        Some(top) => -0.3..(hi.max(top).max(1.0) + 0.5),
        None => {
            let (_, hi) = padded(lo.min(0.0), hi, 0.06);
            0.0f64.min(lo)..hi
        }
    };
    let xdesc = param.label();
    let mut ch = Panel::new(xr, yr, &xdesc, ydesc)
        .caption(caption)
        .integer_y(y_integer.is_some())
        .on(area, th)?;
    let (pw, _) = ch.plotting_area().dim_in_pixel();
    let line = color.stroke_width(th.line);
    if y_integer.is_some() {
        // Counts hold between sweep values: draw steps.
        let mut step = Vec::with_capacity(pts.len() * 2);
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                step.push((p.0, pts[i - 1].1));
            }
            step.push(*p);
        }
        ch.draw_series(LineSeries::new(step, line)).map_err(de)?;
    } else {
        ch.draw_series(LineSeries::new(pts.iter().copied(), line))
            .map_err(de)?;
    }
    // Markers only while they stay apart.
    if (pts.len() as u32) * 6 < pw {
        let r = (th.dot * 2 + 1) as u32;
        ch.draw_series(pts.iter().map(|p| Circle::new(*p, r, color.filled())))
            .map_err(de)?;
    }
    close_box(&ch, th)
}

impl ChartSpec for PeakToPeakFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::PeakToPeak, "Peak-to-peak response").grid(1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        Rejected::if_empty(self.0.points.is_empty(), "points")
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let p = self.0;
        let parts = area.split_evenly((2, 1));
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            let mut pts: Vec<(f64, f64)> = p
                .points
                .iter()
                .map(|q| match axis {
                    Axis::X => (q.parameter, q.x * UM),
                    Axis::Y => (q.parameter, q.y * UM),
                })
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            curve_panel(
                part,
                ctx,
                axis.panel_caption(),
                &p.parameter,
                &pts,
                axis.color(),
                &format!("Peak-to-peak {} (µm)", axis.name()),
                None,
            )?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------- elastoplastic balls

pub(crate) struct BallsFig<'a>(pub(crate) &'a ElastoplasticBalls);

impl ChartSpec for BallsFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::ElastoplasticBalls, "Balls in elastoplastic contact")
    }
    fn check(&self) -> Result<(), Rejected> {
        Rejected::if_empty(self.0.points.is_empty(), "points")
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let e = self.0;
        let mut pts: Vec<(f64, f64)> = e
            .points
            .iter()
            .map(|q| (q.parameter, q.balls as f64))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let top = pts.iter().map(|p| p.1).fold(1.0f64, f64::max);
        let caption = match e.ball_count {
            Some(n) => format!("Maximum number over the steady window (bearing of {n} balls)"),
            None => "Maximum number over the steady window".to_string(),
        };
        curve_panel(
            area,
            ctx,
            &caption,
            &e.parameter,
            &pts,
            INK,
            "Balls in elastoplastic contact",
            Some(top),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_lookup_takes_nearest() {
        let c = [
            ClassAt {
                parameter: 1.0,
                class: MotionClass::Period(1),
            },
            ClassAt {
                parameter: 2.0,
                class: MotionClass::Chaotic,
            },
        ];
        assert_eq!(class_near(&c, 1.4), MotionClass::Period(1));
        assert_eq!(class_near(&c, 1.6), MotionClass::Chaotic);
        assert_eq!(class_near(&c, 9.0), MotionClass::Chaotic);
    }
}
