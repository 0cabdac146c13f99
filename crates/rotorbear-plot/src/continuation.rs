//! Continuation figures: a branch of periodic orbits against its parameter (stable solid,
//! unstable dashed, located bifurcations marked), alone or over a brute-force bifurcation
//! diagram.

use std::ops::Range;

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, draw_dots, Chart, LegendEntry, Panel};
use crate::style::{min_max, padded, Theme, BOTH_AXES, FONT, INK, MARK, UM};
use crate::{Axis, Bifurcation, Figure, FigureOptions, PlotError, SweepParameter};

/// One periodic orbit of a continued branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchSample {
    /// Parameter value, in the [`SweepParameter`]'s unit.
    pub parameter: f64,
    /// Smallest and largest x over the orbit, m.
    pub x_range: (f64, f64),
    /// Smallest and largest y over the orbit, m.
    pub y_range: (f64, f64),
    /// Whether all its Floquet multipliers lie inside the unit circle.
    pub stable: bool,
    /// The bifurcation located here (`fold`, `period-doubling`, …), if any.
    pub label: Option<String>,
}

/// A branch of periodic orbits (`branch.csv` of `rotorbear continue`), in the order of travel.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationBranch {
    /// The continued parameter.
    pub parameter: SweepParameter,
    /// The orbits.
    pub points: Vec<BranchSample>,
}

impl ContinuationBranch {
    fn range(&self, p: &BranchSample, axis: Axis) -> (f64, f64) {
        match axis {
            Axis::X => p.x_range,
            Axis::Y => p.y_range,
        }
    }
}

/// Peak-to-peak amplitude against the parameter ([`crate::render_continuation`]).
pub(crate) struct ContinuationFig<'a>(pub(crate) &'a ContinuationBranch);

/// The brute-force peaks with the branch's extremes over them
/// ([`crate::render_bifurcation_branch`]).
pub(crate) struct BranchOverlayFig<'a> {
    pub(crate) sweep: &'a Bifurcation,
    pub(crate) branch: &'a ContinuationBranch,
}

fn param_range(values: impl Iterator<Item = f64>, opts: &FigureOptions) -> Range<f64> {
    if let Some((a, b)) = opts.xlim {
        return a..b;
    }
    let (lo, hi) = min_max(values);
    let (lo, hi) = padded(lo, hi, 0.015);
    lo..hi
}

fn check_branch(b: &ContinuationBranch) -> Result<(), Rejected> {
    Rejected::if_empty(b.points.is_empty(), "points")?;
    if b.points.iter().any(|p| {
        !(p.parameter.is_finite()
            && p.x_range.0.is_finite()
            && p.x_range.1.is_finite()
            && p.y_range.0.is_finite()
            && p.y_range.1.is_finite())
    }) {
        return Err(Rejected::invalid("points", "hold a non-finite value"));
    }
    Ok(())
}

fn branch_legend(b: &ContinuationBranch) -> Vec<LegendEntry> {
    let mut legend = vec![
        LegendEntry::line("stable orbit", INK),
        LegendEntry::dashed("unstable orbit", INK),
    ];
    if b.points.iter().any(|p| p.label.is_some()) {
        legend.push(LegendEntry::dot("located bifurcation", INK));
    }
    legend
}

/// Draws `value(point)` along the branch: runs of equal stability as one path, solid when
/// stable, dashed when not (a run ends on the first point of the next one, so the curve is
/// unbroken).
fn draw_curve<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    b: &ContinuationBranch,
    value: &dyn Fn(&BranchSample) -> f64,
    color: RGBColor,
) -> Result<(), PlotError> {
    let style = color.stroke_width(th.line);
    let mut start = 0;
    while start < b.points.len() {
        let stable = b.points[start].stable;
        let mut end = start;
        while end + 1 < b.points.len() && b.points[end + 1].stable == stable {
            end += 1;
        }
        let last = (end + 1).min(b.points.len() - 1);
        let pts: Vec<(f64, f64)> = b.points[start..=last]
            .iter()
            .map(|p| (p.parameter, value(p) * UM))
            .collect();
        if stable {
            ch.draw_series(std::iter::once(PathElement::new(pts, style)))
                .map_err(de)?;
        } else {
            ch.draw_series(std::iter::once(DashedPathElement::new(
                pts,
                th.line * 5,
                th.line * 4,
                style,
            )))
            .map_err(de)?;
        }
        start = end + 1;
    }
    Ok(())
}

/// Circles and labels at the branch's located bifurcations.
fn mark_labels<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    b: &ContinuationBranch,
    value: &dyn Fn(&BranchSample) -> f64,
) -> Result<(), PlotError> {
    let r = (th.dot * 3 + 2) as u32;
    let font = (FONT, th.tick).into_font().color(&INK);
    for p in &b.points {
        let Some(label) = &p.label else { continue };
        let at = (p.parameter, value(p) * UM);
        ch.draw_series(std::iter::once(Circle::new(
            at,
            r,
            INK.stroke_width(th.line.max(2)),
        )))
        .map_err(de)?;
        ch.draw_series(std::iter::once(
            EmptyElement::at(at)
                + Text::new(
                    format!(" {label}"),
                    (r as i32, r as i32),
                    font.clone().pos(Pos::new(HPos::Left, VPos::Top)),
                ),
        ))
        .map_err(de)?;
    }
    Ok(())
}

impl ChartSpec for ContinuationFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Continuation, "Continued periodic orbits").grid(1, 2)
    }
    fn legend(&self) -> Vec<LegendEntry> {
        branch_legend(self.0)
    }
    fn check(&self) -> Result<(), Rejected> {
        check_branch(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let (b, th) = (self.0, &ctx.theme);
        let xr = param_range(b.points.iter().map(|p| p.parameter), ctx.opts);
        let xdesc = b.parameter.label();
        for (part, axis) in area.split_evenly((2, 1)).iter().zip(BOTH_AXES) {
            let pp = move |p: &BranchSample| {
                let (lo, hi) = b.range(p, axis);
                hi - lo
            };
            let (_, hi) = min_max(b.points.iter().map(|p| pp(p) * UM));
            let (_, hi) = padded(0.0, hi.max(1e-9), 0.06);
            let ydesc = format!("Peak-to-peak {} (µm)", axis.name());
            let mut ch = Panel::new(xr.clone(), 0.0..hi, &xdesc, &ydesc)
                .caption(axis.panel_caption())
                .on(part, th)?;
            draw_curve(&mut ch, th, b, &pp, axis.color())?;
            mark_labels(&mut ch, th, b, &pp)?;
            close_box(&ch, th)?;
        }
        Ok(())
    }
}

impl ChartSpec for BranchOverlayFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(
            Figure::Bifurcation,
            "Bifurcation diagram with the continued branch",
        )
        .grid(1, 2)
    }
    fn legend(&self) -> Vec<LegendEntry> {
        let mut legend = vec![LegendEntry::dot("brute-force peaks", MARK)];
        legend.extend(branch_legend(self.branch));
        legend
    }
    fn check(&self) -> Result<(), Rejected> {
        check_branch(self.branch)?;
        for axis in BOTH_AXES {
            if !self.sweep.points.iter().any(|p| p.axis == axis) {
                return Err(Rejected::invalid(
                    "points",
                    format!("has no {}-peaks", axis.name()),
                ));
            }
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let (s, b, th) = (self.sweep, self.branch, &ctx.theme);
        let xr = param_range(
            s.points
                .iter()
                .map(|p| p.parameter)
                .chain(b.points.iter().map(|p| p.parameter)),
            ctx.opts,
        );
        let xdesc = s.parameter.label();
        for (part, axis) in area.split_evenly((2, 1)).iter().zip(BOTH_AXES) {
            let inside = |x: f64| x >= xr.start && x <= xr.end;
            let (lo, hi) = min_max(
                s.points
                    .iter()
                    .filter(|p| p.axis == axis && inside(p.parameter))
                    .map(|p| p.value * UM)
                    .chain(
                        b.points
                            .iter()
                            .filter(|p| inside(p.parameter))
                            .flat_map(|p| {
                                let (lo, hi) = b.range(p, axis);
                                [lo * UM, hi * UM]
                            }),
                    ),
            );
            let (lo, hi) = padded(lo, hi, 0.05);
            let ydesc = format!("Peaks of {} (µm)", axis.name());
            let mut ch = Panel::new(xr.clone(), lo..hi, &xdesc, &ydesc)
                .caption(axis.panel_caption())
                .on(part, th)?;
            let dots = s
                .points
                .iter()
                .filter(|p| p.axis == axis)
                .map(|p| (p.parameter, p.value * UM, 0u8));
            draw_dots(&ch, dots, &[MARK], th.dot)?;
            let low = move |p: &BranchSample| b.range(p, axis).0;
            let high = move |p: &BranchSample| b.range(p, axis).1;
            draw_curve(&mut ch, th, b, &low, axis.color())?;
            draw_curve(&mut ch, th, b, &high, axis.color())?;
            mark_labels(&mut ch, th, b, &high)?;
            close_box(&ch, th)?;
        }
        Ok(())
    }
}
