//! Fonts, colours, sizes and tick formatting shared by all figures.

use std::sync::OnceLock;

use plotters::style::{FontStyle, RGBColor};

use crate::{Axis, MotionClass, PlotError};

/// Font family name the bundled DejaVu Sans is registered under.
pub(crate) const FONT: &str = "sans-serif";

static REGULAR: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
static BOLD: &[u8] = include_bytes!("../fonts/DejaVuSans-Bold.ttf");

/// Registers the bundled font with plotters once per process.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, REGULAR).is_ok()
            && plotters::style::register_font(FONT, FontStyle::Bold, BOLD).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// Metres to micrometres.
pub(crate) const UM: f64 = 1e6;

/// Colour of x-direction curves (Okabe–Ito blue).
pub(crate) const X_COLOR: RGBColor = RGBColor(0, 114, 178);
/// Colour of y-direction curves (Okabe–Ito vermillion).
pub(crate) const Y_COLOR: RGBColor = RGBColor(213, 94, 0);
/// Near-black for single curves and dots.
pub(crate) const INK: RGBColor = RGBColor(20, 20, 20);
/// Grid lines.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);
/// Shading of the steady window.
pub(crate) const SHADE: RGBColor = RGBColor(232, 240, 250);
/// Labelled spectral lines.
pub(crate) const MARK: RGBColor = RGBColor(110, 110, 110);

/// Both directions, in panel order (x first).
pub(crate) const BOTH_AXES: [Axis; 2] = [Axis::X, Axis::Y];

impl Axis {
    /// Colour of this direction's curves.
    pub(crate) fn color(self) -> RGBColor {
        match self {
            Axis::X => X_COLOR,
            Axis::Y => Y_COLOR,
        }
    }

    /// Axis title of the displacement, `x (µm)`.
    pub(crate) fn position_label(self) -> &'static str {
        match self {
            Axis::X => "x (µm)",
            Axis::Y => "y (µm)",
        }
    }

    /// Axis title of the velocity, `ẋ (µm/s)`.
    pub(crate) fn velocity_label(self) -> &'static str {
        match self {
            Axis::X => "ẋ (µm/s)",
            Axis::Y => "ẏ (µm/s)",
        }
    }

    /// Caption of this direction's panel in a figure of an x and a y panel.
    pub(crate) fn panel_caption(self) -> &'static str {
        match self {
            Axis::X => "(a) x-direction",
            Axis::Y => "(b) y-direction",
        }
    }
}

/// Colour of a motion class (colour-blind-safe, Okabe–Ito based).
pub fn class_color(class: MotionClass) -> RGBColor {
    match class {
        MotionClass::Equilibrium => RGBColor(0, 0, 0),
        MotionClass::Period(1) => RGBColor(0, 114, 178),
        MotionClass::Period(2) => RGBColor(86, 180, 233),
        MotionClass::Period(3) => RGBColor(0, 158, 115),
        MotionClass::Period(4) => RGBColor(204, 121, 167),
        MotionClass::Period(_) => RGBColor(120, 94, 240),
        MotionClass::QuasiPeriodic => RGBColor(230, 159, 0),
        MotionClass::Chaotic => RGBColor(213, 0, 0),
        MotionClass::Undetermined => RGBColor(150, 150, 150),
    }
}

/// Sizes in px scaled to the figure.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Theme {
    pub title: f64,
    pub caption: f64,
    pub label: f64,
    pub tick: f64,
    pub legend: f64,
    pub line: u32,
    pub dot: i32,
    pub margin: u32,
}

impl Theme {
    /// Sizes for a figure `w`×`h` px holding `cols`×`rows` panels.
    pub fn new(w: u32, h: u32, cols: u32, rows: u32) -> Self {
        // Panels shrink fonts a little, never below legibility.
        let per_panel = ((w / cols.max(1)) as f64 / 900.0)
            .min((h / rows.max(1)) as f64 / 560.0)
            .clamp(0.55, 1.4);
        let s = (w as f64 / 1800.0).min(h as f64 / 1200.0).clamp(0.5, 4.0);
        let p = 0.5 * (s + per_panel);
        let caption = (32.0 * p).max(14.0);
        Theme {
            title: (40.0 * s).max(16.0).max(caption * 1.12),
            caption,
            label: (30.0 * p).max(13.0),
            tick: (25.0 * p).max(12.0),
            legend: (25.0 * p).max(12.0),
            line: ((2.2 * p).round() as u32).max(1),
            dot: ((2.0 * p).round() as i32).max(1),
            margin: (20.0 * s) as u32,
        }
    }
}

/// Decimals to print tick labels of a range drawn with about `n` ticks.
pub(crate) fn decimals_for(lo: f64, hi: f64, n: usize) -> usize {
    let span = (hi - lo).abs();
    if span.is_nan() || span <= 0.0 || span.is_infinite() {
        return 2;
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    // Nice steps of 2 or 5 × 10^k need no more digits than 10^k.
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(mag * 10.0);
    (-step.log10().floor()).max(0.0) as usize
}

/// Fewest decimals that print every multiple of `step` exactly (2.5 → 1, 0.25 → 2).
pub(crate) fn step_decimals(step: f64) -> usize {
    let step = step.abs();
    if step.is_nan() || step <= 0.0 || step.is_infinite() {
        return 2;
    }
    (0..12)
        .find(|&d| {
            let v = step * 10f64.powi(d as i32);
            (v - v.round()).abs() < 1e-6 * v.max(1.0)
        })
        .unwrap_or(12)
}

/// Formats a tick value with `decimals` places, a typographic minus (U+2212) and no `−0`.
pub(crate) fn fmt_tick(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    match s.strip_prefix('-') {
        Some(abs) if abs.chars().all(|c| c == '0' || c == '.') => abs.to_string(),
        Some(abs) => format!("\u{2212}{abs}"),
        None => s,
    }
}

/// Widens a degenerate or non-finite range so plotters can draw it, and pads it by `pad`.
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo.min(hi), lo.max(hi))
    };
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) * 16.0 {
        let d = if lo.abs() > 0.0 { lo.abs() * 0.05 } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - span * pad, hi + span * pad)
}

/// Min and max of the finite values.
pub(crate) fn min_max<I: IntoIterator<Item = f64>>(it: I) -> (f64, f64) {
    it.into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_follow_step() {
        assert_eq!(decimals_for(0.0, 2.5, 5), 1);
        assert_eq!(decimals_for(0.0, 20000.0, 8), 0);
        assert_eq!(decimals_for(1.46, 1.48, 4), 3);
        assert_eq!(fmt_tick(-0.0001, 2), "0.00");
        assert_eq!(fmt_tick(-2.5, 1), "\u{2212}2.5");
        assert_eq!(step_decimals(0.5), 1);
        assert_eq!(step_decimals(2.5), 1);
        assert_eq!(step_decimals(0.25), 2);
        assert_eq!(step_decimals(500.0), 0);
    }

    #[test]
    fn padded_handles_flat_ranges() {
        let (a, b) = padded(3.0, 3.0, 0.05);
        assert!(a < 3.0 && b > 3.0);
        let (a, b) = padded(0.0, 0.0, 0.05);
        assert_eq!((a, b), (-1.0, 1.0));
    }
}
