//! The regime map: (a) the motion class over two parameters, elastoplastic cells hatched, the
//! elastoplastic onset as a line, resonance curves overlaid and labelled; (b) the x
//! peak-to-peak on a log colour scale.

use std::collections::BTreeSet;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, Chart, LegendEntry, Panel};
use crate::style::{class_color, Theme, FONT, INK};
use crate::waterfall::{log_colour_bar, ColourBar};
use crate::{Figure, MotionClass, PlotError, RegimeCell, RegimeMap};

/// The figure's classes: every period-n (n > 1) is one class.
fn map_class(c: MotionClass) -> MotionClass {
    match c {
        MotionClass::Period(n) if n > 1 => MotionClass::Period(2),
        other => other,
    }
}

fn class_name(c: MotionClass) -> String {
    match c {
        MotionClass::Period(n) if n > 1 => "period-n".into(),
        other => other.to_string(),
    }
}

/// Cell edges around sorted values (midpoints, extended by half a step at the ends).
pub(crate) fn edges(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    if n == 1 {
        let d = if values[0] != 0.0 {
            values[0].abs() * 0.05
        } else {
            0.5
        };
        return vec![values[0] - d, values[0] + d];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(values[0] - 0.5 * (values[1] - values[0]));
    for i in 1..n {
        e.push(0.5 * (values[i - 1] + values[i]));
    }
    e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
    e
}

fn unique_sorted(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300));
    v
}

/// The cells on their grid: `grid[i][j]` is the cell at the i-th a value and j-th b value.
struct Layout<'a> {
    av: Vec<f64>,
    bv: Vec<f64>,
    ae: Vec<f64>,
    be: Vec<f64>,
    grid: Vec<Vec<Option<&'a RegimeCell>>>,
}

impl<'a> Layout<'a> {
    fn new(cells: &'a [RegimeCell]) -> Self {
        let av = unique_sorted(cells.iter().map(|c| c.a));
        let bv = unique_sorted(cells.iter().map(|c| c.b));
        let locate =
            |v: &[f64], x: f64| v.partition_point(|&q| q < x - 1e-12 * x.abs().max(1e-300));
        let mut grid = vec![vec![None; bv.len()]; av.len()];
        for c in cells {
            let (i, j) = (locate(&av, c.a), locate(&bv, c.b));
            if i < av.len() && j < bv.len() {
                grid[i][j] = Some(c);
            }
        }
        Layout {
            ae: edges(&av),
            be: edges(&bv),
            av,
            bv,
            grid,
        }
    }

    /// Runs of equal `key` along b in each a column: (i, j0, j1 exclusive, key).
    fn runs<K: PartialEq + Copy>(
        &self,
        key: impl Fn(&RegimeCell) -> Option<K>,
    ) -> Vec<(usize, usize, usize, K)> {
        let mut out = Vec::new();
        for (i, col) in self.grid.iter().enumerate() {
            let mut j = 0;
            while j < col.len() {
                let Some(k) = col[j].and_then(&key) else {
                    j += 1;
                    continue;
                };
                let start = j;
                while j < col.len() && col[j].and_then(&key) == Some(k) {
                    j += 1;
                }
                out.push((i, start, j, k));
            }
        }
        out
    }

    fn elastoplastic(&self, i: usize, j: usize) -> Option<bool> {
        self.grid.get(i)?.get(j)?.map(|c| c.elastoplastic)
    }

    /// The cell index holding the value `x` of sorted edges `e`.
    fn find(e: &[f64], x: f64) -> Option<usize> {
        if x < e[0] || x > e[e.len() - 1] {
            return None;
        }
        Some(
            e.partition_point(|&q| q <= x)
                .saturating_sub(1)
                .min(e.len() - 2),
        )
    }
}

pub(crate) struct RegimeFig<'a>(pub(crate) &'a RegimeMap);

impl ChartSpec for RegimeFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::RegimeMap, "Regime map").grid(2, 1)
    }
    fn legend(&self) -> Vec<LegendEntry> {
        let classes: BTreeSet<MotionClass> =
            self.0.cells.iter().map(|c| map_class(c.class)).collect();
        let mut v: Vec<LegendEntry> = classes
            .iter()
            .map(|c| LegendEntry::dot(class_name(*c), class_color(*c)))
            .collect();
        if self.0.cells.iter().any(|c| c.elastoplastic) {
            v.push(LegendEntry::line(
                "elastoplastic onset (hatched: elastoplastic)",
                INK,
            ));
        }
        v
    }
    fn check(&self) -> Result<(), Rejected> {
        Rejected::if_empty(self.0.cells.is_empty(), "cells")?;
        if self
            .0
            .cells
            .iter()
            .any(|c| !(c.a.is_finite() && c.b.is_finite()))
        {
            return Err(Rejected::invalid(
                "cells",
                "a cell's parameters are not finite",
            ));
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let l = Layout::new(&self.0.cells);
        let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
        class_panel(&left, ctx, self.0, &l)?;
        pp_panel(&right, ctx, self.0, &l)
    }
}

fn panel_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    ctx: &Ctx,
    r: &RegimeMap,
    l: &Layout,
    caption: &str,
) -> Result<Chart<'a, DB>, PlotError> {
    let xr = match ctx.opts.xlim {
        Some((a, b)) => a..b,
        None => l.ae[0]..l.ae[l.ae.len() - 1],
    };
    let (xdesc, ydesc) = (r.parameter_a.label(), r.parameter_b.label());
    Panel::new(xr, l.be[0]..l.be[l.be.len() - 1], &xdesc, &ydesc)
        .caption(caption)
        .on(area, &ctx.theme)
}

fn class_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    ctx: &Ctx,
    r: &RegimeMap,
    l: &Layout,
) -> Result<(), PlotError> {
    let th = &ctx.theme;
    let caption = match &r.note {
        Some(n) => format!("(a) Motion class — {n}"),
        None => "(a) Motion class".to_string(),
    };
    let mut ch = panel_chart(area, ctx, r, l, &caption)?;
    let runs = l.runs(|c| Some(map_class(c.class)));
    ch.draw_series(runs.iter().map(|&(i, j0, j1, k)| {
        Rectangle::new(
            [(l.ae[i], l.be[j0]), (l.ae[i + 1], l.be[j1])],
            class_color(k).filled(),
        )
    }))
    .map_err(de)?;
    hatch(&mut ch, th, l)?;
    onset_line(&mut ch, th, l)?;
    curves(&mut ch, th, r, true)?;
    close_box(&ch, th)
}

/// Diagonal hatching over the elastoplastic cells: lines at 45° on screen, 14 px apart at
/// 1800 px, cut where they leave the elastoplastic region (walked a pixel at a time).
fn hatch<DB: DrawingBackend>(ch: &mut Chart<DB>, th: &Theme, l: &Layout) -> Result<(), PlotError> {
    let (pw, ph) = ch.plotting_area().dim_in_pixel();
    let (xr, yr) = (ch.x_range(), ch.y_range());
    let (pw, ph) = (pw as f64, ph as f64);
    let to_data = |u: f64, v: f64| {
        (
            xr.start + u / pw * (xr.end - xr.start),
            yr.end - v / ph * (yr.end - yr.start),
        )
    };
    let ep = |u: f64, v: f64| {
        let (a, b) = to_data(u, v);
        match (Layout::find(&l.ae, a), Layout::find(&l.be, b)) {
            (Some(i), Some(j)) => l.elastoplastic(i, j).unwrap_or(false),
            _ => false,
        }
    };
    let spacing = (th.line as f64 * 6.0).max(8.0);
    let mut segments: Vec<[(f64, f64); 2]> = Vec::new();
    let mut c = spacing / 2.0;
    while c < pw + ph {
        // the line u + v = c, u from max(0, c − ph) to min(pw, c)
        let (u0, u1) = ((c - ph).max(0.0), c.min(pw));
        let mut start: Option<f64> = None;
        let mut u = u0;
        while u <= u1 {
            let inside = ep(u, c - u);
            match (inside, start) {
                (true, None) => start = Some(u),
                (false, Some(s)) => {
                    segments.push([to_data(s, c - s), to_data(u - 1.0, c - u + 1.0)]);
                    start = None;
                }
                _ => {}
            }
            u += 1.0;
        }
        if let Some(s) = start {
            segments.push([to_data(s, c - s), to_data(u1, c - u1)]);
        }
        c += spacing;
    }
    let style = RGBColor(0, 0, 0).mix(0.7).stroke_width(th.line / 2 + 1);
    ch.draw_series(
        segments
            .into_iter()
            .map(|s| PathElement::new(s.to_vec(), style)),
    )
    .map_err(de)?;
    Ok(())
}

/// The boundary of the elastoplastic region: every cell edge between an elastoplastic cell
/// and one that is not, merged into straight runs.
fn onset_line<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    l: &Layout,
) -> Result<(), PlotError> {
    let (na, nb) = (l.av.len(), l.bv.len());
    let mut segs: Vec<[(f64, f64); 2]> = Vec::new();
    // edges between columns i−1 and i (vertical in the plot), merged along b
    for i in 1..na {
        let mut j = 0;
        while j < nb {
            let differs = |j: usize| match (l.elastoplastic(i - 1, j), l.elastoplastic(i, j)) {
                (Some(p), Some(q)) => p != q,
                _ => false,
            };
            if !differs(j) {
                j += 1;
                continue;
            }
            let s = j;
            while j < nb && differs(j) {
                j += 1;
            }
            segs.push([(l.ae[i], l.be[s]), (l.ae[i], l.be[j])]);
        }
    }
    // edges between rows j−1 and j (horizontal), merged along a
    for j in 1..nb {
        let mut i = 0;
        while i < na {
            let differs = |i: usize| match (l.elastoplastic(i, j - 1), l.elastoplastic(i, j)) {
                (Some(p), Some(q)) => p != q,
                _ => false,
            };
            if !differs(i) {
                i += 1;
                continue;
            }
            let s = i;
            while i < na && differs(i) {
                i += 1;
            }
            segs.push([(l.ae[s], l.be[j]), (l.ae[i], l.be[j])]);
        }
    }
    let style = INK.stroke_width(th.line + 1);
    ch.draw_series(
        segs.into_iter()
            .map(|s| PathElement::new(s.to_vec(), style)),
    )
    .map_err(de)?;
    Ok(())
}

/// The resonance curves, clipped to the panel, labelled at their last visible point (on the
/// class panel) or drawn thin and unlabelled (on the peak-to-peak panel).
fn curves<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    r: &RegimeMap,
    labelled: bool,
) -> Result<(), PlotError> {
    let (xr, yr) = (ch.x_range(), ch.y_range());
    let inside = |p: &(f64, f64)| {
        p.0.is_finite() && p.1.is_finite() && xr.contains(&p.0) && yr.contains(&p.1)
    };
    let mut label_boxes: Vec<(i32, i32)> = Vec::new();
    for c in &r.curves {
        // x modes black on a white casing, y modes white on a black one: legible over every
        // class colour and the whole colour scale
        let (color, casing) = match c.axis {
            crate::Axis::X => (INK, WHITE),
            crate::Axis::Y => (WHITE, INK),
        };
        let width = if labelled { th.line + 1 } else { th.line };
        let mut pieces: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for p in &c.points {
            if inside(p) {
                pieces.last_mut().expect("one piece").push(*p);
            } else if !pieces.last().expect("one piece").is_empty() {
                pieces.push(Vec::new());
            }
        }
        for piece in pieces.iter().filter(|p| p.len() >= 2) {
            ch.draw_series(std::iter::once(PathElement::new(
                piece.clone(),
                casing.stroke_width(width + 3),
            )))
            .map_err(de)?;
            if c.dashed {
                let dash = (th.line * 5).max(6);
                ch.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                    piece.clone(),
                    dash,
                    dash * 2 / 3 + 1,
                    color.stroke_width(width),
                )))
                .map_err(de)?;
            } else {
                ch.draw_series(std::iter::once(PathElement::new(
                    piece.clone(),
                    color.stroke_width(width),
                )))
                .map_err(de)?;
            }
        }
        if !labelled {
            continue;
        }
        let Some(last) = c.points.iter().rev().find(|p| inside(p)).copied() else {
            continue;
        };
        let (px, py) = ch.backend_coord(&last);
        let py = py - 4;
        // keep labels apart: move down while one is within a line of another
        let mut y = py;
        let step = (th.tick * 1.2) as i32;
        while label_boxes
            .iter()
            .any(|&(x, ly)| (x - px).abs() < (th.tick * 7.0) as i32 && (ly - y).abs() < step)
        {
            y += step;
        }
        label_boxes.push((px, y));
        let (pxr, _) = ch.plotting_area().get_pixel_range();
        let right_room = pxr.end - px;
        let left = right_room > (th.tick * 6.5) as i32;
        let (hpos, dx) = if left {
            (HPos::Left, 6)
        } else {
            (HPos::Right, -6)
        };
        let font = (FONT, th.tick)
            .into_font()
            .color(&color)
            .pos(Pos::new(hpos, VPos::Bottom));
        let root = ch.plotting_area().strip_coord_spec();
        let base = root.get_base_pixel();
        for (ox, oy) in [(-2, 0), (2, 0), (0, -2), (0, 2)] {
            root.draw(&Text::new(
                c.label.clone(),
                (px - base.0 + dx + ox, y - base.1 + oy),
                (FONT, th.tick)
                    .into_font()
                    .color(&casing)
                    .pos(Pos::new(hpos, VPos::Bottom)),
            ))
            .map_err(de)?;
        }
        root.draw(&Text::new(
            c.label.clone(),
            (px - base.0 + dx, y - base.1),
            font,
        ))
        .map_err(de)?;
    }
    Ok(())
}

/// Colour scale of panel (b): log10 of x peak-to-peak (µm) over at most four decades below
/// the largest.
fn pp_range(cells: &[RegimeCell]) -> (f64, f64) {
    let logs = cells
        .iter()
        .map(|c| c.x_pp * 1e6)
        .filter(|v| v.is_finite() && *v > 0.0)
        .map(f64::log10);
    let (lo, hi) = logs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let lo = lo.max(hi - 4.0);
    let (lo, hi) = (lo.floor(), hi.ceil());
    if hi > lo {
        (lo, hi)
    } else {
        (lo, lo + 1.0)
    }
}

fn pp_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    ctx: &Ctx,
    r: &RegimeMap,
    l: &Layout,
) -> Result<(), PlotError> {
    let th = &ctx.theme;
    let (aw, _) = area.dim_in_pixel();
    let (main, bar) = area.split_horizontally(aw - (th.tick * 6.5) as u32);
    let mut ch = panel_chart(&main, ctx, r, l, "(b) Peak-to-peak x (log scale)")?;
    let (lo, hi) = pp_range(&r.cells);
    let levels = 96usize;
    let level = |c: &RegimeCell| -> Option<usize> {
        let v = c.x_pp * 1e6;
        if !(v.is_finite() && v > 0.0) {
            return None;
        }
        let t = ((v.log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
        Some(((t * (levels - 1) as f64).round()) as usize)
    };
    let cmap = ViridisRGB;
    let runs = l.runs(level);
    ch.draw_series(runs.iter().map(|&(i, j0, j1, k)| {
        Rectangle::new(
            [(l.ae[i], l.be[j0]), (l.ae[i + 1], l.be[j1])],
            cmap.get_color(k as f32 / (levels - 1) as f32).filled(),
        )
    }))
    .map_err(de)?;
    onset_line(&mut ch, th, l)?;
    curves(&mut ch, th, r, false)?;
    close_box(&ch, th)?;
    let style = ColourBar {
        caption: "Peak-to-peak x (µm)".into(),
        gap: 0.6,
        label_width: 3.6,
        decades: (hi - lo).round() as usize,
    };
    log_colour_bar(&main, &bar, &ch, th, &style, lo..hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_bracket_values() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(Layout::find(&[0.0, 1.0, 2.0], 1.5), Some(1));
        assert_eq!(Layout::find(&[0.0, 1.0, 2.0], 2.0), Some(1));
        assert_eq!(Layout::find(&[0.0, 1.0, 2.0], 2.5), None);
    }

    #[test]
    fn the_colour_scale_spans_whole_decades_at_most_four() {
        let cell = |x_pp| RegimeCell {
            a: 0.0,
            b: 0.0,
            class: MotionClass::Chaotic,
            elastoplastic: false,
            x_pp,
        };
        assert_eq!(pp_range(&[cell(2e-6), cell(30e-6)]), (0.0, 2.0));
        assert_eq!(pp_range(&[cell(1e-12), cell(30e-6)]), (-3.0, 2.0));
        assert_eq!(pp_range(&[cell(f64::NAN)]), (0.0, 1.0));
    }
}
