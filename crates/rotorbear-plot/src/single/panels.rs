//! The panels single-run figures are made of: time history, orbit, phase portrait,
//! Poincaré section and spectrum of one direction, each on its own drawing area.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::input::steady_index;
use crate::render::{close_box, de, decimate_minmax, draw_dots, thin, Chart, Panel};
use crate::style::{min_max, padded, Theme, FONT, INK, MARK, SHADE, UM};
use crate::{Axis, Line, OrbitAspect, PlotError, PoincareSet, Spectrum, TimeSeries};

/// One direction's displacement against time over `r`, the steady window shaded.
pub(super) fn time_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    caption: &str,
    ts: &TimeSeries,
    axis: Axis,
    r: &Range<f64>,
) -> Result<(), PlotError> {
    let v = ts.displacement(axis);
    let i0 = ts.t.partition_point(|&t| t < r.start);
    let i1 = ts.t.partition_point(|&t| t <= r.end);
    let (lo, hi) = min_max(v[i0..i1.max(i0)].iter().map(|v| v * UM));
    let (lo, hi) = padded(lo, hi, 0.06);
    let mut ch = Panel::new(r.clone(), lo..hi, "Time t (s)", axis.position_label())
        .caption(caption)
        .on(area, th)?;
    if let Some(s) = ts.steady_start {
        if s < r.end {
            ch.draw_series(std::iter::once(Rectangle::new(
                [(s.max(r.start), lo), (r.end, hi)],
                SHADE.filled(),
            )))
            .map_err(de)?;
            ch.draw_series(std::iter::once(PathElement::new(
                vec![(s.max(r.start), lo), (s.max(r.start), hi)],
                MARK.stroke_width(th.line),
            )))
            .map_err(de)?;
        }
    }
    let (w, _) = ch.plotting_area().dim_in_pixel();
    let um: Vec<f64> = v.iter().map(|v| v * UM).collect();
    let pts = decimate_minmax(&ts.t, &um, r, w as usize);
    ch.draw_series(LineSeries::new(
        pts,
        axis.color().stroke_width(th.line.div_ceil(2)),
    ))
    .map_err(de)?;
    close_box(&ch, th)
}

/// Equal-aspect ranges for an orbit in an area of `aw`×`ah` px.
fn equal_aspect(xs: (f64, f64), ys: (f64, f64), aw: f64, ah: f64) -> (Range<f64>, Range<f64>) {
    let (x0, x1) = padded(xs.0, xs.1, 0.06);
    let (y0, y1) = padded(ys.0, ys.1, 0.06);
    let (sx, sy) = (x1 - x0, y1 - y0);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let ratio = aw.max(1.0) / ah.max(1.0);
    if sx / sy > ratio {
        let h = sx / ratio;
        (x0..x1, cy - h / 2.0..cy + h / 2.0)
    } else {
        let w = sy * ratio;
        (cx - w / 2.0..cx + w / 2.0, y0..y1)
    }
}

/// The rotor centre's orbit over the steady window: each axis over its own range
/// ([`OrbitAspect::Free`]) or equal scales ([`OrbitAspect::Equal`]).
pub(super) fn orbit_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    caption: &str,
    ts: &TimeSeries,
    aspect: OrbitAspect,
) -> Result<(), PlotError> {
    let i0 = steady_index(ts);
    let xs = min_max(ts.x[i0..].iter().map(|v| v * UM));
    let ys = min_max(ts.y[i0..].iter().map(|v| v * UM));
    let (xr, yr) = match aspect {
        OrbitAspect::Free => {
            let ((x0, x1), (y0, y1)) = (padded(xs.0, xs.1, 0.06), padded(ys.0, ys.1, 0.06));
            (x0..x1, y0..y1)
        }
        OrbitAspect::Equal => {
            let (aw, ah) = area.dim_in_pixel();
            // Estimated plot box: area less label areas, caption and margins (see `chart`).
            let pw = aw as f64 - (7.0 * th.tick * 0.62 + th.label * 1.9) - th.tick * 1.2;
            let ph =
                ah as f64 - (th.tick * 1.5 + th.label * 1.6) - th.caption * 1.6 - th.tick * 0.6;
            equal_aspect(xs, ys, pw, ph)
        }
    };
    let mut ch = Panel::new(xr.clone(), yr.clone(), "x (µm)", "y (µm)")
        .caption(caption)
        .on(area, th)?;
    let px = ch.plotting_area().dim_in_pixel();
    let pts = thin(
        ts.x[i0..]
            .iter()
            .zip(&ts.y[i0..])
            .map(|(x, y)| (x * UM, y * UM)),
        &xr,
        &yr,
        px,
    );
    path_or_dot(&mut ch, th, pts, INK)?;
    close_box(&ch, th)
}

/// One direction's phase portrait (velocity against displacement) over the steady window.
pub(super) fn phase_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    caption: &str,
    ts: &TimeSeries,
    axis: Axis,
) -> Result<(), PlotError> {
    let i0 = steady_index(ts);
    let (pos, vel) = (&ts.displacement(axis)[i0..], &ts.velocity(axis)[i0..]);
    let (x0, x1) = padded_mm(pos);
    let (y0, y1) = padded_mm(vel);
    let (xdesc, ydesc) = (axis.position_label(), axis.velocity_label());
    let mut ch = Panel::new(x0..x1, y0..y1, xdesc, ydesc)
        .caption(caption)
        .on(area, th)?;
    let px = ch.plotting_area().dim_in_pixel();
    let pts = thin(
        pos.iter().zip(vel).map(|(p, v)| (p * UM, v * UM)),
        &(x0..x1),
        &(y0..y1),
        px,
    );
    path_or_dot(&mut ch, th, pts, axis.color())?;
    close_box(&ch, th)
}

/// A trajectory; one that never moves a pixel (equilibrium) is drawn as a disc.
fn path_or_dot<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    th: &Theme,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
) -> Result<(), PlotError> {
    if pts.len() <= 2 {
        if let Some(p) = pts.first() {
            let r = (th.dot * 4).max(4) as u32;
            ch.draw_series(std::iter::once(Circle::new(*p, r, color.filled())))
                .map_err(de)?;
        }
        return Ok(());
    }
    ch.draw_series(LineSeries::new(
        pts,
        color.stroke_width(th.line.div_ceil(2)),
    ))
    .map_err(de)?;
    Ok(())
}

fn padded_mm(v: &[f64]) -> (f64, f64) {
    let (a, b) = min_max(v.iter().map(|v| v * UM));
    padded(a, b, 0.06)
}

/// One direction's Poincaré section: few distinct points as discs, clouds as dots.
pub(super) fn poincare_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    caption: &str,
    set: &PoincareSet,
    axis: Axis,
) -> Result<(), PlotError> {
    let pts: Vec<(f64, f64)> = set.points.iter().map(|p| p.phase(axis)).collect();
    let color = axis.color();
    let (x0, x1) = min_max(pts.iter().map(|p| p.0 * UM));
    let (y0, y1) = min_max(pts.iter().map(|p| p.1 * UM));
    let (x0, x1) = padded(x0, x1, 0.1);
    let (y0, y1) = padded(y0, y1, 0.1);
    let (xdesc, ydesc) = (axis.position_label(), axis.velocity_label());
    let mut ch = Panel::new(x0..x1, y0..y1, xdesc, ydesc)
        .caption(caption)
        .on(area, th)?;
    // Few distinct points (periodic motion) get big dots; clouds get small ones.
    // Periodic motion visits a few points many times: draw each once, as a large disc.
    let q = |v: f64, lo: f64, hi: f64| ((v * UM - lo) / (hi - lo) * 400.0).round() as i64;
    let mut cells: Vec<((i64, i64), (f64, f64))> = pts
        .iter()
        .map(|p| ((q(p.0, x0, x1), q(p.1, y0, y1)), (p.0 * UM, p.1 * UM)))
        .collect();
    cells.sort_unstable_by_key(|c| c.0);
    cells.dedup_by_key(|c| c.0);
    if cells.len() < 64 {
        let r = (th.dot * 4).max(4) as u32;
        ch.draw_series(cells.iter().map(|c| Circle::new(c.1, r, color.filled())))
            .map_err(de)?;
    } else {
        let dot = if cells.len() < 2000 {
            th.dot * 2
        } else {
            th.dot + 1
        };
        draw_dots(
            &ch,
            pts.iter().map(|p| (p.0 * UM, p.1 * UM, 0u8)),
            &[color],
            dot,
        )?;
    }
    close_box(&ch, th)
}

/// One direction's amplitude spectrum over `fr` with the labelled lines of `s` dashed.
pub(super) fn spectrum_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    caption: &str,
    s: &Spectrum,
    axis: Axis,
    fr: &Range<f64>,
    ydesc: &str,
) -> Result<(), PlotError> {
    let (f, a, lines) = (&s.frequency_hz[..], s.amplitude(axis), &s.lines[..]);
    let amax = f
        .iter()
        .zip(a)
        .filter(|(f, _)| **f >= fr.start && **f <= fr.end)
        .map(|(_, a)| a * UM)
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let amax = if amax > 0.0 { amax } else { 1.0 };
    let visible: Vec<&Line> = lines
        .iter()
        .filter(|l| l.frequency_hz >= fr.start && l.frequency_hz <= fr.end)
        .collect();
    // Head room for staggered line labels.
    let levels = label_levels(&visible, fr, area.dim_in_pixel().0 as f64 * 0.8, th);
    let nlev = levels.iter().copied().max().map_or(0, |m| m + 1);
    let top = amax * (1.08 + 0.1 * nlev as f64);
    let mut ch = Panel::new(fr.clone(), 0.0..top, "Frequency f (Hz)", ydesc)
        .caption(caption)
        .on(area, th)?;
    let (pw, ph) = ch.plotting_area().dim_in_pixel();
    // Lines first so the spectrum is drawn over them.
    let plot = ch.plotting_area().strip_coord_spec();
    let spec = ch.as_coord_spec().clone();
    let (xr, yr) = ch.plotting_area().get_pixel_range();
    let font = (FONT, th.tick).into_font().color(&MARK);
    let row = (th.tick * 1.25) as i32;
    for (l, lev) in visible.iter().zip(&levels) {
        let (px, _) = spec.translate(&(l.frequency_hz, 0.0));
        let u = px - xr.start;
        let label_y = (th.tick * 0.3) as i32 + row * *lev as i32;
        plot.draw(&DashedPathElement::new(
            vec![(u, label_y + row), (u, ph as i32)],
            (th.tick * 0.4) as u32,
            (th.tick * 0.3) as u32,
            MARK.stroke_width(th.line.div_ceil(2)),
        ))
        .map_err(de)?;
        plot.draw(&Text::new(
            l.label.clone(),
            (u, label_y),
            font.clone().pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(de)?;
    }
    let _ = yr;
    let i0 = f.partition_point(|&x| x < fr.start).saturating_sub(1);
    let i1 = (f.partition_point(|&x| x <= fr.end) + 1).min(f.len());
    let um: Vec<f64> = a[i0..i1].iter().map(|v| v * UM).collect();
    let pts = decimate_minmax(&f[i0..i1], &um, fr, pw as usize);
    ch.draw_series(LineSeries::new(
        pts,
        axis.color().stroke_width(th.line.div_ceil(2)),
    ))
    .map_err(de)?;
    close_box(&ch, th)
}

/// Stagger level for each label so neighbours do not overlap (greedy, left to right).
fn label_levels(lines: &[&Line], fr: &Range<f64>, width_px: f64, th: &Theme) -> Vec<usize> {
    let mut order: Vec<usize> = (0..lines.len()).collect();
    order.sort_by(|&a, &b| lines[a].frequency_hz.total_cmp(&lines[b].frequency_hz));
    let mut ends: Vec<f64> = Vec::new();
    let mut levels = vec![0; lines.len()];
    let s = width_px / (fr.end - fr.start);
    for i in order {
        let x = (lines[i].frequency_hz - fr.start) * s;
        let half = lines[i].label.chars().count() as f64 * th.tick * 0.33 + th.tick * 0.3;
        let lev = ends
            .iter()
            .position(|&e| e < x - half)
            .unwrap_or(ends.len());
        if lev == ends.len() {
            ends.push(x + half);
        } else {
            ends[lev] = x + half;
        }
        levels[i] = lev;
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_labels_are_staggered() {
        let a = Line::new(198.6, "BPF");
        let b = Line::new(200.0, "1X");
        let c = Line::new(600.0, "3 BPF");
        let th = Theme::new(1800, 1200, 1, 2);
        let lv = label_levels(&[&a, &b, &c], &(0.0..800.0), 1400.0, &th);
        assert_eq!(lv, vec![0, 1, 0]);
    }

    #[test]
    fn equal_aspect_matches_box() {
        let (x, y) = equal_aspect((0.0, 10.0), (0.0, 1.0), 1000.0, 500.0);
        let r = (x.end - x.start) / (y.end - y.start);
        assert!((r - 2.0).abs() < 1e-9, "{r}");
    }
}
