//! Chart helpers shared by all figures: panels, ticks, legends, thinned curves and dots.

use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::{decimals_for, fmt_tick, step_decimals, Theme, FONT, GRID, INK};
use crate::PlotError;

/// A 2-D chart over f64 axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Maps a plotters error into ours; the figure name is filled in by
/// [`crate::figure::ChartSpec::render`].
pub(crate) fn de<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Drawing {
        figure: String::new(),
        message: e.to_string(),
    }
}

/// Axis labels and ranges of one 2-D panel.
pub(crate) struct Panel<'s> {
    pub caption: Option<&'s str>,
    pub x: Range<f64>,
    pub y: Range<f64>,
    pub xdesc: &'s str,
    pub ydesc: &'s str,
    /// Integer-valued y axis (counts): only whole-number ticks are labelled.
    pub y_integer: bool,
}

impl<'s> Panel<'s> {
    /// A panel over `x` × `y` with these axis titles, no caption, a real-valued y axis.
    pub fn new(x: Range<f64>, y: Range<f64>, xdesc: &'s str, ydesc: &'s str) -> Self {
        Panel {
            caption: None,
            x,
            y,
            xdesc,
            ydesc,
            y_integer: false,
        }
    }

    /// The same panel with a caption above it.
    pub fn caption(self, caption: &'s str) -> Self {
        Panel {
            caption: Some(caption),
            ..self
        }
    }

    /// The same panel with an integer-valued y axis when `yes` (counts).
    pub fn integer_y(self, yes: bool) -> Self {
        Panel {
            y_integer: yes,
            ..self
        }
    }

    /// Builds the panel's chart on `area` (see [`chart`]).
    pub fn on<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        th: &Theme,
    ) -> Result<Chart<'a, DB>, PlotError> {
        chart(area, th, self)
    }
}

/// Formatter for ticks of `r` drawn with about `n` labels.
/// Uses the ticks plotters will draw, so the decimals match their step.
pub(crate) fn tick_formatter(r: &Range<f64>, n: usize) -> impl Fn(&f64) -> String {
    let kp = RangedCoordf64::from(r.clone()).key_points(n);
    let d = if kp.len() >= 2 {
        step_decimals(kp[1] - kp[0])
    } else {
        decimals_for(r.start, r.end, n)
    };
    move |v: &f64| fmt_tick(*v, d)
}

/// Builds a boxed, gridded 2-D chart with readable ticks and labels.
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    th: &Theme,
    p: &Panel,
) -> Result<Chart<'a, DB>, PlotError> {
    let (aw, ah) = area.dim_in_pixel();
    let nx = ((aw as f64 / (th.tick * 5.5)) as usize).clamp(3, 10);
    let ny = ((ah as f64 / (th.tick * 2.4)) as usize).clamp(3, 10);
    let fx = tick_formatter(&p.x, nx);
    let ny = if p.y_integer {
        ((p.y.end - p.y.start).round() as usize + 1).clamp(2, ny.max(2))
    } else {
        ny
    };
    let fy0 = tick_formatter(&p.y, ny);
    let y_integer = p.y_integer;
    let fy = move |v: &f64| {
        if y_integer {
            if (v - v.round()).abs() < 1e-6 {
                format!("{}", v.round() as i64)
            } else {
                String::new()
            }
        } else {
            fy0(v)
        }
    };
    // The y label area fits the widest tick label plus the rotated axis title.
    let widest = [p.y.start, p.y.end, 0.5 * (p.y.start + p.y.end)]
        .iter()
        .map(|v| fy(v).chars().count())
        .max()
        .unwrap_or(4)
        .max(5) as f64;
    let y_area = (widest * th.tick * 0.62 + th.label * 1.9) as u32;
    let x_area = (th.tick * 1.5 + th.label * 1.6) as u32;
    let mut b = ChartBuilder::on(area);
    b.margin_right((th.tick * 1.2) as u32)
        .margin_top((th.tick * 0.6) as u32)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area);
    if let Some(c) = p.caption {
        b.caption(c, (FONT, th.caption).into_font().color(&INK));
    }
    let mut ch = b.build_cartesian_2d(p.x.clone(), p.y.clone()).map_err(de)?;
    ch.configure_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(INK.stroke_width(th.line.max(2) / 2 + 1))
        .label_style((FONT, th.tick).into_font().color(&INK))
        .axis_desc_style((FONT, th.label).into_font().color(&INK))
        .x_desc(p.xdesc)
        .y_desc(p.ydesc)
        .set_all_tick_mark_size((th.tick * 0.35) as u32)
        .draw()
        .map_err(de)?;
    Ok(ch)
}

/// Closes the plot box (top and right edges) after the series are drawn.
pub(crate) fn close_box<DB: DrawingBackend>(ch: &Chart<DB>, th: &Theme) -> Result<(), PlotError> {
    let (xr, yr) = ch.plotting_area().get_pixel_range();
    let area = ch.plotting_area().strip_coord_spec();
    let (w, h) = (xr.end - xr.start - 1, yr.end - yr.start - 1);
    let _ = th;
    area.draw(&Rectangle::new([(0, 0), (w, h)], INK.stroke_width(1)))
        .map_err(de)
}

/// Reduces a densely sampled curve to what a plot of `px_x`×`px_y` pixels can show:
/// a point is kept once it moves a pixel (in x or y) from the last one kept, so no kept
/// segment is shorter than a pixel and none of the points left out lies a pixel or more
/// from the polyline's last kept point (1-px-wide anti-aliased lines show no finer detail).
pub(crate) fn thin(
    pts: impl Iterator<Item = (f64, f64)>,
    x: &Range<f64>,
    y: &Range<f64>,
    px: (u32, u32),
) -> Vec<(f64, f64)> {
    let sx = px.0 as f64 / (x.end - x.start).abs().max(f64::MIN_POSITIVE);
    let sy = px.1 as f64 / (y.end - y.start).abs().max(f64::MIN_POSITIVE);
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        match out.last() {
            Some(q) if ((p.0 - q.0) * sx).abs() < 1.0 && ((p.1 - q.1) * sy).abs() < 1.0 => {}
            _ => out.push(p),
        }
    }
    out
}

/// Min/max decimation of `v(t)` to `cols` columns over `t ∈ r`: each column keeps its
/// first, min, max and last samples in time order, so peaks survive.
pub(crate) fn decimate_minmax(
    t: &[f64],
    v: &[f64],
    r: &Range<f64>,
    cols: usize,
) -> Vec<(f64, f64)> {
    let cols = cols.max(1);
    let n = t.len().min(v.len());
    if n <= cols * 4 {
        return (0..n)
            .filter(|&i| t[i] >= r.start && t[i] <= r.end)
            .map(|i| (t[i], v[i]))
            .collect();
    }
    let w = (r.end - r.start) / cols as f64;
    let mut out = Vec::with_capacity(cols * 4);
    let mut i = 0;
    while i < n && t[i] < r.start {
        i += 1;
    }
    while i < n && t[i] <= r.end {
        let col = ((t[i] - r.start) / w) as usize;
        let start = i;
        let (mut imin, mut imax) = (i, i);
        while i < n && t[i] <= r.end && ((t[i] - r.start) / w) as usize == col {
            if v[i] < v[imin] {
                imin = i;
            }
            if v[i] > v[imax] {
                imax = i;
            }
            i += 1;
        }
        let last = i - 1;
        let mut idx = [start, imin, imax, last];
        idx.sort_unstable();
        let mut prev = usize::MAX;
        for k in idx {
            if k != prev {
                out.push((t[k], v[k]));
                prev = k;
            }
        }
    }
    out
}

/// Draws dots at data points, at most one per pixel per colour, so 10⁵–10⁶ points
/// stay fast and SVG stays small. `pts` yields (x, y, palette index).
pub(crate) fn draw_dots<DB: DrawingBackend>(
    ch: &Chart<DB>,
    pts: impl Iterator<Item = (f64, f64, u8)>,
    palette: &[RGBColor],
    dot: i32,
) -> Result<(), PlotError> {
    let (xr, yr) = ch.plotting_area().get_pixel_range();
    let (w, h) = ((xr.end - xr.start).max(1), (yr.end - yr.start).max(1));
    let mut grid = vec![0u8; (w * h) as usize];
    let spec = ch.as_coord_spec();
    for (x, y, c) in pts {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let (px, py) = spec.translate(&(x, y));
        let (u, v) = (px - xr.start, py - yr.start);
        if u >= 0 && u < w && v >= 0 && v < h {
            grid[(v * w + u) as usize] = c.saturating_add(1);
        }
    }
    let area = ch.plotting_area().strip_coord_spec();
    let r0 = dot / 2;
    let r1 = dot - r0;
    // One rectangle per horizontal run of equal colour keeps SVGs small.
    for v in 0..h {
        let row = &grid[(v * w) as usize..((v + 1) * w) as usize];
        let mut u = 0;
        while u < w {
            let c = row[u as usize];
            if c == 0 {
                u += 1;
                continue;
            }
            let start = u;
            while u < w && row[u as usize] == c {
                u += 1;
            }
            let color = palette[(c - 1) as usize % palette.len()];
            area.draw(&Rectangle::new(
                [(start - r0, v - r0), (u - 1 + r1, v + r1)],
                color.filled(),
            ))
            .map_err(de)?;
        }
    }
    Ok(())
}

/// How a legend entry is marked.
#[derive(Debug, Clone, Copy)]
enum LegendMark {
    /// A square dot.
    Dot,
    /// A short solid line (a curve).
    Line,
    /// A short dashed line (a marker line or curve drawn dashed).
    Dashed,
}

/// One entry of a figure's legend strip.
#[derive(Debug, Clone)]
pub(crate) struct LegendEntry {
    /// What the mark stands for.
    label: String,
    /// Colour of the mark.
    color: RGBColor,
    /// How it is marked.
    mark: LegendMark,
}

impl LegendEntry {
    /// An entry marked by a short solid line.
    pub fn line(label: impl Into<String>, color: RGBColor) -> Self {
        Self::new(label, color, LegendMark::Line)
    }

    /// An entry marked by a short dashed line.
    pub fn dashed(label: impl Into<String>, color: RGBColor) -> Self {
        Self::new(label, color, LegendMark::Dashed)
    }

    /// An entry marked by a square dot.
    pub fn dot(label: impl Into<String>, color: RGBColor) -> Self {
        Self::new(label, color, LegendMark::Dot)
    }

    fn new(label: impl Into<String>, color: RGBColor, mark: LegendMark) -> Self {
        LegendEntry {
            label: label.into(),
            color,
            mark,
        }
    }
}

/// A one-line legend strip (for dense plots, where an inset box would hide data);
/// returns the area below it.
pub(crate) fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    items: &[LegendEntry],
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    if items.is_empty() {
        return Ok(area.clone());
    }
    let row = (th.legend * 1.6) as u32;
    let (top, rest) = area.split_vertically(row);
    let font = (FONT, th.legend).into_font().color(&INK);
    let mark = (th.legend * 1.2) as i32;
    let gap = (th.legend * 1.2) as i32;
    let widths: Vec<i32> = items
        .iter()
        .map(|e| {
            top.estimate_text_size(&e.label, &font)
                .map(|s| s.0 as i32)
                .unwrap_or(80)
        })
        .collect();
    let total: i32 = widths.iter().map(|w| w + mark + gap / 2 + gap).sum::<i32>() - gap;
    let (w, _) = top.dim_in_pixel();
    let mut x = (w as i32 - total).max(0) / 2;
    let cy = row as i32 / 2;
    for (
        LegendEntry {
            label,
            color,
            mark: kind,
        },
        tw,
    ) in items.iter().zip(widths)
    {
        match kind {
            LegendMark::Dot => {
                let r = (th.legend * 0.32) as i32;
                top.draw(&Rectangle::new(
                    [(x + mark / 2 - r, cy - r), (x + mark / 2 + r, cy + r)],
                    color.filled(),
                ))
                .map_err(de)?
            }
            LegendMark::Line => top
                .draw(&PathElement::new(
                    vec![(x, cy), (x + mark, cy)],
                    color.stroke_width(th.line),
                ))
                .map_err(de)?,
            LegendMark::Dashed => {
                let dash = (mark / 4).max(2) as u32;
                top.draw(&plotters::element::DashedPathElement::new(
                    vec![(x, cy), (x + mark, cy)],
                    dash,
                    dash * 2 / 3 + 1,
                    color.stroke_width(th.line),
                ))
                .map_err(de)?
            }
        }
        top.draw(&Text::new(
            label.clone(),
            (x + mark + gap / 2, cy),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(de)?;
        x += mark + gap / 2 + tw + gap;
    }
    Ok(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius 100 px sampled 100 000 times: the kept points are a pixel or more
    /// apart (in x or y), every sample lies within a pixel of the last point kept before it,
    /// and their number is the circle's length in the max-norm over a pixel, 4√2·R = 565.7
    /// (closed form: ∫ max(|sin θ|, |cos θ|) dθ over a turn is 4√2), less the overshoot of
    /// the last step of each.
    #[test]
    fn thinning_keeps_a_point_a_pixel() {
        let (r, n) = (100.0, 100_000);
        let circle: Vec<(f64, f64)> = (0..=n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                (r * a.cos(), r * a.sin())
            })
            .chain([(f64::NAN, 0.0), (0.0, f64::INFINITY)])
            .collect();
        // 1 data unit = 1 px on a 400 × 400 plot
        let range = -200.0..200.0;
        let kept = thin(circle.iter().copied(), &range, &range, (400, 400));
        let far = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).abs().max((p.1 - q.1).abs());
        assert!(kept.windows(2).all(|w| far(w[0], w[1]) >= 1.0));
        // the kept points are a subsequence of the samples: follow it
        let mut last = 0;
        for p in circle.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
            if last + 1 < kept.len() && *p == kept[last + 1] {
                last += 1;
            }
            assert!(
                far(*p, kept[last]) < 1.0,
                "{p:?} is a pixel from {:?}",
                kept[last]
            );
        }
        assert_eq!(last, kept.len() - 1);
        let expected = 4.0 * 2f64.sqrt() * r;
        let count = kept.len() as f64;
        assert!(
            count <= expected + 2.0 && count >= 0.98 * expected,
            "{count} points for a max-norm length of {expected}"
        );
    }
}
