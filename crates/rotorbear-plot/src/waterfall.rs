//! Waterfalls (Figs. 5, 10): stacked spectra as a 3-D line plot, and as a heat map.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, Chart, Panel};
use crate::style::{fmt_tick, min_max, step_decimals, Theme, BOTH_AXES, FONT, INK, UM};
use crate::{Axis, Figure, FigureOptions, Format, PlotError, Waterfall, WaterfallSlice};

fn check(w: &Waterfall) -> Result<(), Rejected> {
    if w.slices.len() < 2 {
        return Err(Rejected::invalid(
            "slices",
            format!("has {} spectra, needs at least 2", w.slices.len()),
        ));
    }
    for (i, s) in w.slices.iter().enumerate() {
        let n = s.spectrum.frequency_hz.len();
        if n < 2 || s.spectrum.amplitude_x.len() != n || s.spectrum.amplitude_y.len() != n {
            return Err(Rejected::invalid(
                format!("slices[{i}].spectrum"),
                "needs ≥ 2 bins and as many x and y amplitudes as frequencies",
            ));
        }
    }
    Ok(())
}

/// Frequency range: `fmax`, else the common data range.
fn freq_range(w: &Waterfall, opts: &FigureOptions) -> Range<f64> {
    let (_, f1) = min_max(
        w.slices
            .iter()
            .flat_map(|s| s.spectrum.frequency_hz.last().copied()),
    );
    let hi = opts.fmax.unwrap_or(f1);
    0.0..if hi > 0.0 { hi } else { 1.0 }
}

/// Max amplitude of each of `bins` equal frequency bins over `fr`, µm.
fn binned(s: &WaterfallSlice, axis: Axis, fr: &Range<f64>, bins: usize) -> Vec<f64> {
    let mut out = vec![0.0f64; bins];
    let w = (fr.end - fr.start) / bins as f64;
    for (f, a) in s
        .spectrum
        .frequency_hz
        .iter()
        .zip(s.spectrum.amplitude(axis))
    {
        if *f < fr.start || *f > fr.end || !a.is_finite() {
            continue;
        }
        let k = (((f - fr.start) / w) as usize).min(bins - 1);
        out[k] = out[k].max(a * UM);
    }
    out
}

/// Indices of at most `n` slices, evenly spread, always keeping the first and last.
fn pick(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..n)
        .map(|k| ((k as f64) * (len - 1) as f64 / (n - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

fn param_range(w: &Waterfall, opts: &FigureOptions) -> Range<f64> {
    match opts.xlim {
        Some((a, b)) => a..b,
        None => {
            let (a, b) = min_max(w.slices.iter().map(|s| s.parameter));
            a..if b > a { b } else { a + 1.0 }
        }
    }
}

// ---------------------------------------------------------------- 3-D

pub(crate) struct Waterfall3d<'a>(pub(crate) &'a Waterfall);

/// Oblique projection of (frequency, amplitude, parameter), each normalised to [0, 1],
/// onto the panel: frequency to the right, parameter receding up-right, amplitude up.
#[derive(Clone, Copy)]
struct Oblique {
    origin: (f64, f64),
    width: f64,
    height: f64,
    depth: (f64, f64),
}

impl Oblique {
    fn at(&self, f: f64, a: f64, p: f64) -> (i32, i32) {
        (
            (self.origin.0 + f * self.width + p * self.depth.0).round() as i32,
            (self.origin.1 - a * self.height - p * self.depth.1).round() as i32,
        )
    }
}

fn nice_ticks(r: &Range<f64>, n: usize) -> Vec<f64> {
    let span = r.end - r.start;
    if span.is_nan() || span <= 0.0 {
        return vec![r.start];
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (r.start / step).ceil() as i64;
    let last = (r.end / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn ticks_formatter(ticks: &[f64]) -> impl Fn(&f64) -> String {
    let d = if ticks.len() >= 2 {
        step_decimals(ticks[1] - ticks[0])
    } else {
        2
    };
    move |v: &f64| fmt_tick(*v, d)
}

/// The slices of `w` inside the parameter range `pr`, sorted by parameter; an error when
/// `xlim` leaves none.
fn slices_in<'w>(w: &'w Waterfall, pr: &Range<f64>) -> Result<Vec<&'w WaterfallSlice>, PlotError> {
    let mut slices: Vec<&WaterfallSlice> = w
        .slices
        .iter()
        .filter(|s| s.parameter >= pr.start && s.parameter <= pr.end)
        .collect();
    slices.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
    if slices.is_empty() {
        return Err(PlotError::InvalidOption {
            option: "xlim".into(),
            value: format!("{},{}", pr.start, pr.end),
            reason: "leaves no spectrum to draw".into(),
        });
    }
    Ok(slices)
}

/// The ticks of one axis of the oblique box: a short line and a label at each tick.
struct ObliqueTicks {
    /// The tick line, as offsets from the tick's point (drawn in this order).
    line: [(i32, i32); 2],
    /// Where the label sits, as an offset from the tick's point.
    label: (i32, i32),
    /// How the label is anchored there.
    anchor: Pos,
}

impl ObliqueTicks {
    /// Draws the axis from `from` to `to` and a tick at each of `ticks` (panel pixel, label).
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (from, to): ((i32, i32), (i32, i32)),
        ticks: impl Iterator<Item = ((i32, i32), String)>,
        style: ShapeStyle,
        font: &TextStyle,
    ) -> Result<(), PlotError> {
        area.draw(&PathElement::new(vec![from, to], style))
            .map_err(de)?;
        let shift = |(x, y): (i32, i32), (dx, dy): (i32, i32)| (x + dx, y + dy);
        for (at, label) in ticks {
            area.draw(&PathElement::new(
                vec![shift(at, self.line[0]), shift(at, self.line[1])],
                style,
            ))
            .map_err(de)?;
            area.draw(&Text::new(
                label,
                shift(at, self.label),
                font.clone().pos(self.anchor),
            ))
            .map_err(de)?;
        }
        Ok(())
    }
}

/// One direction's 3-D waterfall: the oblique box, slices back to front, three axes.
struct Waterfall3dPanel<'a> {
    w: &'a Waterfall,
    axis: Axis,
    /// Shown frequency and parameter ranges.
    fr: Range<f64>,
    pr: Range<f64>,
    /// The projection onto the panel.
    pj: Oblique,
    /// Largest amplitude shown (µm), the top of the box.
    amax: f64,
}

impl Waterfall3dPanel<'_> {
    fn fnorm(&self, f: f64) -> f64 {
        (f - self.fr.start) / (self.fr.end - self.fr.start)
    }

    fn pnorm(&self, p: f64) -> f64 {
        (p - self.pr.start) / (self.pr.end - self.pr.start)
    }

    /// Back wall and side wall, with the amplitude and frequency grid lines.
    fn draw_walls<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        aticks: &[f64],
        fticks: &[f64],
    ) -> Result<(), PlotError> {
        let pj = &self.pj;
        let grid = RGBColor(215, 215, 215);
        // The back wall (parameter 1) and the left side wall (frequency 0), as (f, a, p) corners.
        let back = [
            (0.0, 0.0, 1.0),
            (1.0, 0.0, 1.0),
            (1.0, 1.0, 1.0),
            (0.0, 1.0, 1.0),
        ];
        let left = [
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 1.0),
            (0.0, 1.0, 1.0),
            (0.0, 1.0, 0.0),
        ];
        for (corners, grey) in [(back, 247), (left, 250)] {
            let pts: Vec<(i32, i32)> = corners.iter().map(|&(f, a, p)| pj.at(f, a, p)).collect();
            area.draw(&Polygon::new(pts, RGBColor(grey, grey, grey).filled()))
                .map_err(de)?;
        }
        for a in aticks {
            let an = a / self.amax;
            area.draw(&PathElement::new(
                vec![
                    pj.at(0.0, an, 0.0),
                    pj.at(0.0, an, 1.0),
                    pj.at(1.0, an, 1.0),
                ],
                grid.stroke_width(1),
            ))
            .map_err(de)?;
        }
        for f in fticks {
            area.draw(&PathElement::new(
                vec![
                    pj.at(self.fnorm(*f), 0.0, 1.0),
                    pj.at(self.fnorm(*f), 1.0, 1.0),
                ],
                grid.stroke_width(1),
            ))
            .map_err(de)?;
        }
        Ok(())
    }

    /// Slices back to front; each white curtain hides what lies behind it.
    fn draw_slices<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        curves: &[(f64, Vec<f64>)],
        bins: usize,
        line: ShapeStyle,
    ) -> Result<(), PlotError> {
        let pj = &self.pj;
        for (p, a) in curves.iter().rev() {
            let pn = self.pnorm(*p);
            let mut pts: Vec<(i32, i32)> = Vec::with_capacity(bins + 2);
            pts.push(pj.at(0.0, 0.0, pn));
            pts.extend(
                a.iter()
                    .enumerate()
                    .map(|(k, v)| pj.at((k as f64 + 0.5) / bins as f64, v / self.amax, pn)),
            );
            pts.push(pj.at(1.0, 0.0, pn));
            area.draw(&Polygon::new(pts.clone(), WHITE.filled()))
                .map_err(de)?;
            area.draw(&PathElement::new(pts, line)).map_err(de)?;
        }
        Ok(())
    }

    /// Axes: frequency along the front, parameter along the right, amplitude at the front left.
    fn draw_axes<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        th: &Theme,
        aticks: &[f64],
        fticks: &[f64],
    ) -> Result<(), PlotError> {
        let pj = &self.pj;
        let aw = area.dim_in_pixel().0 as f64;
        let tick_font: TextStyle = (FONT, th.tick).into_font().color(&INK);
        let label_font = (FONT, th.label).into_font().color(&INK);
        let axis_style = INK.stroke_width(th.line.div_ceil(2).max(1));
        let tk = (th.tick * 0.4) as i32;
        let ff = ticks_formatter(fticks);
        ObliqueTicks {
            line: [(0, 0), (0, tk)],
            label: (0, tk + 2),
            anchor: Pos::new(HPos::Center, VPos::Top),
        }
        .draw(
            area,
            (pj.at(0.0, 0.0, 0.0), pj.at(1.0, 0.0, 0.0)),
            fticks
                .iter()
                .map(|f| (pj.at(self.fnorm(*f), 0.0, 0.0), ff(f))),
            axis_style,
            &tick_font,
        )?;
        let (mx, my) = pj.at(0.5, 0.0, 0.0);
        area.draw(&Text::new(
            "Frequency f (Hz)",
            (mx, my + tk + (th.tick * 1.6) as i32),
            label_font.clone().pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(de)?;

        let pticks = nice_ticks(&self.pr, 5);
        let fp = ticks_formatter(&pticks);
        ObliqueTicks {
            line: [(0, 0), (tk, 0)],
            label: (tk + 3, 0),
            anchor: Pos::new(HPos::Left, VPos::Center),
        }
        .draw(
            area,
            (pj.at(1.0, 0.0, 0.0), pj.at(1.0, 0.0, 1.0)),
            pticks
                .iter()
                .map(|p| (pj.at(1.0, 0.0, self.pnorm(*p)), fp(p))),
            axis_style,
            &tick_font,
        )?;
        let (_, my) = pj.at(1.0, 0.0, 0.5);
        area.draw(&Text::new(
            self.w.parameter.label(),
            ((aw - th.label * 1.5) as i32, my),
            label_font
                .clone()
                .transform(FontTransform::Rotate90)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(de)?;

        let fa = ticks_formatter(aticks);
        ObliqueTicks {
            line: [(-tk, 0), (0, 0)],
            label: (-tk - 3, 0),
            anchor: Pos::new(HPos::Right, VPos::Center),
        }
        .draw(
            area,
            (pj.at(0.0, 0.0, 0.0), pj.at(0.0, 1.0, 0.0)),
            aticks
                .iter()
                .map(|a| (pj.at(0.0, a / self.amax, 0.0), fa(a))),
            axis_style,
            &tick_font,
        )?;
        let (x0, y0) = pj.at(0.0, 0.5, 0.0);
        area.draw(&Text::new(
            format!("Amplitude of {} (µm)", self.axis.name()),
            (
                x0 - tk - (th.tick * 2.4) as i32 - (th.label * 1.3) as i32,
                y0,
            ),
            label_font
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(de)?;
        Ok(())
    }
}

fn waterfall_3d_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    th: &Theme,
    w: &Waterfall,
    axis: Axis,
    opts: &FigureOptions,
) -> Result<(), PlotError> {
    let fr = freq_range(w, opts);
    let pr = param_range(w, opts);
    let slices = slices_in(w, &pr)?;
    let idx = pick(slices.len(), 60);
    let area = area
        .titled(
            axis.panel_caption(),
            (FONT, th.caption).into_font().color(&INK),
        )
        .map_err(de)?;
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as f64, ah as f64);
    let left = th.tick * 3.0 + th.label * 1.6;
    let bottom = th.tick * 1.8 + th.label * 2.2;
    let top = th.tick * 1.0;
    let avail_w = aw - left - th.tick * 1.0;
    let depth_x = 0.24 * avail_w;
    let right = th.tick * 3.2 + th.label * 1.6;
    let width = aw - left - right - depth_x;
    let depth_y = 0.24 * (ah - top - bottom);
    let height = ah - top - bottom - depth_y;
    let pj = Oblique {
        origin: (left, ah - bottom),
        width,
        height,
        depth: (depth_x, depth_y),
    };
    let bins = (width as usize / 2).clamp(50, 1000);
    let curves: Vec<(f64, Vec<f64>)> = idx
        .iter()
        .map(|&i| (slices[i].parameter, binned(slices[i], axis, &fr, bins)))
        .collect();
    let amax = curves
        .iter()
        .flat_map(|c| c.1.iter().copied())
        .fold(0.0f64, f64::max);
    let amax = if amax > 0.0 { amax * 1.05 } else { 1.0 };
    let fticks = nice_ticks(&fr, ((width / (th.tick * 3.5)) as usize).clamp(4, 10));
    let panel = Waterfall3dPanel {
        w,
        axis,
        fr,
        pr,
        pj,
        amax,
    };
    let aticks = nice_ticks(&(0.0..amax), 4);
    panel.draw_walls(&area, &aticks, &fticks)?;
    let line = axis.color().stroke_width(th.line.div_ceil(2));
    panel.draw_slices(&area, &curves, bins, line)?;
    panel.draw_axes(&area, th, &aticks, &fticks)
}

impl ChartSpec for Waterfall3d<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Waterfall, "Waterfall diagram").grid(2, 1)
    }
    fn check(&self) -> Result<(), Rejected> {
        check(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let parts = area.split_evenly((1, 2));
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            waterfall_3d_panel(part, &ctx.theme, self.0, axis, ctx.opts)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------- heat map

/// Decades of amplitude the colour scale spans below the maximum.
const DECADES: f64 = 4.0;

pub(crate) struct Heatmap<'a>(pub(crate) &'a Waterfall);

fn heatmap_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    ctx: &Ctx,
    w: &Waterfall,
    axis: Axis,
) -> Result<(), PlotError> {
    let (th, opts) = (&ctx.theme, ctx.opts);
    let fr = freq_range(w, opts);
    let pr = param_range(w, opts);
    let (aw, _) = area.dim_in_pixel();
    let (main, bar) = area.split_horizontally(aw - (th.tick * 8.5) as u32);
    let xdesc = w.parameter.label();
    let mut ch = Panel::new(pr.clone(), fr.clone(), &xdesc, "Frequency f (Hz)")
        .caption(axis.panel_caption())
        .on(&main, th)?;
    let (pw, ph) = ch.plotting_area().dim_in_pixel();
    let (max_cols, max_rows) = match opts.format {
        Format::Png => (pw as usize, (ph as usize / 2).max(1)),
        Format::Svg => (400.min(pw as usize), 200.min(ph as usize)),
    };
    let slices = slices_in(w, &pr)?;
    let rows = max_rows;
    // Columns: one per slice when they fit, else slices merged by max.
    let pars: Vec<f64> = slices.iter().map(|s| s.parameter).collect();
    let n = pars.len();
    let half = |i: usize, j: usize| 0.5 * (pars[j] - pars[i]).abs();
    let (h0, h1) = if n > 1 {
        (half(0, 1), half(n - 2, n - 1))
    } else {
        let d = 0.5 * (pr.end - pr.start);
        (d, d)
    };
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(pars[0] - h0);
    for i in 1..n {
        edges.push(0.5 * (pars[i - 1] + pars[i]));
    }
    edges.push(pars[n - 1] + h1);
    let group = n.div_ceil(max_cols.max(1)).max(1);
    let mut cols: Vec<(f64, f64, Vec<f64>)> = Vec::new();
    for g in (0..n).step_by(group) {
        let end = (g + group).min(n);
        let mut m = vec![0.0f64; rows];
        for s in &slices[g..end] {
            for (k, v) in binned(s, axis, &fr, rows).into_iter().enumerate() {
                m[k] = m[k].max(v);
            }
        }
        cols.push((edges[g], edges[end], m));
    }
    let amax = cols
        .iter()
        .flat_map(|c| c.2.iter().copied())
        .fold(0.0f64, f64::max);
    let hi = if amax > 0.0 { amax.log10() } else { 0.0 };
    let lo = hi - DECADES;
    let cmap = ViridisRGB;
    let color = |v: f64| {
        let l = if v > 0.0 { v.log10() } else { lo };
        let h = ((l - lo) / (hi - lo)).clamp(0.0, 1.0);
        cmap.get_color(h as f32)
    };
    let df = (fr.end - fr.start) / rows as f64;
    ch.draw_series(cols.iter().flat_map(|(a, b, m)| {
        m.iter().enumerate().map(move |(k, v)| {
            Rectangle::new(
                [
                    (*a, fr.start + k as f64 * df),
                    (*b, fr.start + (k + 1) as f64 * df),
                ],
                color(*v).filled(),
            )
        })
    }))
    .map_err(de)?;
    close_box(&ch, th)?;

    let style = ColourBar {
        caption: format!("Amplitude of {} (µm)", axis.name()),
        gap: 0.8,
        label_width: 4.6,
        decades: DECADES as usize,
    };
    log_colour_bar(&main, &bar, &ch, th, &style, lo..hi)
}

/// How a log colour bar is laid out and labelled ([`log_colour_bar`]).
pub(crate) struct ColourBar {
    /// The caption along the bar, e.g. `Amplitude of x (µm)`.
    pub(crate) caption: String,
    /// Gap between the plot and the bar, in tick-font sizes.
    pub(crate) gap: f64,
    /// Width of the tick-label area right of the bar, in tick-font sizes.
    pub(crate) label_width: f64,
    /// Decades the ticks span (one labelled tick per decade).
    pub(crate) decades: usize,
}

/// The viridis colour bar right of a heat map's `main` area, log ticks in µm, aligned with the
/// plot box of `ch`; `log_range` is the log10 range of the colour scale. Shared by the
/// waterfall heat maps and the regime map's p-p panel.
pub(crate) fn log_colour_bar<DB: DrawingBackend>(
    main: &DrawingArea<DB, Shift>,
    bar: &DrawingArea<DB, Shift>,
    ch: &Chart<DB>,
    th: &Theme,
    style: &ColourBar,
    log_range: Range<f64>,
) -> Result<(), PlotError> {
    let (lo, hi) = (log_range.start, log_range.end);
    let cmap = ViridisRGB;
    let (_, yr) = ch.plotting_area().get_pixel_range();
    let base = main.get_base_pixel();
    let (top, bottom) = (
        yr.start - base.1,
        main.dim_in_pixel().1 as i32 - (yr.end - base.1),
    );
    let bar = bar.margin(
        top.max(0) as u32,
        bottom.max(0) as u32,
        (th.tick * style.gap) as u32,
        0,
    );
    let mut cb = ChartBuilder::on(&bar)
        .y_label_area_size(0)
        .right_y_label_area_size((th.tick * style.label_width) as u32)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(de)?;
    let steps = 128;
    cb.draw_series((0..steps).map(|k| {
        let a = lo + (hi - lo) * k as f64 / steps as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            cmap.get_color(((a - lo) / (hi - lo)) as f32).filled(),
        )
    }))
    .map_err(de)?;
    let fmt_pow = |v: &f64| {
        let e = v.round();
        if (v - e).abs() > 1e-6 {
            return String::new();
        }
        let d = if e < 0.0 { (-e) as usize } else { 0 };
        fmt_tick(10f64.powf(e), d)
    };
    let n_ticks = (style.decades + 1).max(2);
    cb.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_labels(n_ticks * 4)
        .y_label_formatter(&fmt_pow)
        .label_style((FONT, th.tick * 0.9).into_font().color(&INK))
        .axis_style(INK.stroke_width(1))
        .draw()
        .map_err(de)?;
    let cap = bar.strip_coord_spec();
    let (bw, bh) = cap.dim_in_pixel();
    cap.draw(&Text::new(
        style.caption.as_str(),
        (bw as i32, bh as i32 / 2),
        (FONT, th.tick * 0.9)
            .into_font()
            .color(&INK)
            .transform(FontTransform::Rotate90)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(de)?;
    Ok(())
}

impl ChartSpec for Heatmap<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(
            Figure::WaterfallHeatmap,
            "Waterfall heat map (amplitude, log scale)",
        )
        .grid(1, 2)
    }
    fn check(&self) -> Result<(), Rejected> {
        check(self.0)
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let parts = area.split_evenly((2, 1));
        for (part, axis) in parts.iter().zip(BOTH_AXES) {
            heatmap_panel(part, ctx, self.0, axis)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pick_keeps_ends() {
        assert_eq!(pick(5, 10), vec![0, 1, 2, 3, 4]);
        let p = pick(1000, 60);
        assert_eq!((p[0], *p.last().unwrap(), p.len()), (0, 999, 60));
    }
}
