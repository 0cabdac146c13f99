//! Order-tracked waterfall of a speed ramp: amplitude spectra over short windows of shaft
//! revolutions, with the frequency axis in orders of the instantaneous shaft speed.
//!
//! Order tracking by angular resampling (computed order tracking, e.g. Fyfe & Munck, *Mech.
//! Syst. Signal Process.* 11 (1997) 187): the response is interpolated linearly at equal
//! increments of shaft angle (the trapezoidal integral of the speed column), so a component at
//! k × the shaft speed is a fixed line at order k however the speed changes; each window of
//! [`OrderWaterfall::WINDOW_REVOLUTIONS`] revolutions is Hann-weighted and transformed by a
//! direct DFT. A natural frequency f_n (fixed in Hz) lies at order 60 f_n / N, a hyperbola that
//! meets order 1 at the critical speed N = 60 f_n; both are drawn.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, LegendEntry, Panel};
use crate::style::{MARK, UM};
use crate::{Figure, PlotError};

/// Order spectra of x against the mean shaft speed of each window.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OrderWaterfall {
    /// Mean shaft speed of each window (rpm), in time order.
    pub speeds_rpm: Vec<f64>,
    /// Orders of the spectrum bins (multiples of the shaft speed).
    pub orders: Vec<f64>,
    /// Amplitude of x (m) per window and order bin (single-sided, Hann-corrected).
    pub amplitude_x: Vec<Vec<f64>>,
    /// Natural frequencies (Hz) with labels, drawn as order 60 f/N.
    pub natural_frequencies_hz: Vec<(f64, String)>,
}

impl OrderWaterfall {
    /// Samples per shaft revolution of the angular resampling (orders up to half of it).
    pub const SAMPLES_PER_REVOLUTION: usize = 32;
    /// Revolutions per spectrum window (order resolution 1/8).
    pub const WINDOW_REVOLUTIONS: usize = 8;
    /// Revolutions between window starts.
    pub const HOP_REVOLUTIONS: usize = 2;

    /// Order spectra of `x` (mean removed per window) from a time series with its
    /// instantaneous shaft speed (rpm).
    pub fn from_series(t: &[f64], x: &[f64], speed_rpm: &[f64]) -> Self {
        let n = t.len().min(x.len()).min(speed_rpm.len());
        let mut out = OrderWaterfall::default();
        if n < 2 {
            return out;
        }
        // shaft angle in revolutions at each sample
        let mut rev = vec![0.0; n];
        for i in 1..n {
            rev[i] =
                rev[i - 1] + 0.5 * (speed_rpm[i] + speed_rpm[i - 1]) / 60.0 * (t[i] - t[i - 1]);
        }
        let spr = Self::SAMPLES_PER_REVOLUTION;
        let total = (rev[n - 1] * spr as f64).floor() as usize;
        let (mut xs, mut ss) = (Vec::with_capacity(total), Vec::with_capacity(total));
        let mut j = 0;
        for k in 0..total {
            let r = k as f64 / spr as f64;
            while j + 2 < n && rev[j + 1] < r {
                j += 1;
            }
            let w = if rev[j + 1] > rev[j] {
                ((r - rev[j]) / (rev[j + 1] - rev[j])).clamp(0.0, 1.0)
            } else {
                0.0
            };
            xs.push(x[j] + w * (x[j + 1] - x[j]));
            ss.push(speed_rpm[j] + w * (speed_rpm[j + 1] - speed_rpm[j]));
        }
        let m = spr * Self::WINDOW_REVOLUTIONS;
        let hop = spr * Self::HOP_REVOLUTIONS;
        let bins = m / 2;
        out.orders = (0..=bins)
            .map(|b| b as f64 / Self::WINDOW_REVOLUTIONS as f64)
            .collect();
        let hann: Vec<f64> = (0..m)
            .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / m as f64).cos())
            .collect();
        let gain: f64 = hann.iter().sum::<f64>();
        let mut start = 0;
        while start + m <= xs.len() {
            let seg = &xs[start..start + m];
            let mean = seg.iter().sum::<f64>() / m as f64;
            let mut amp = Vec::with_capacity(bins + 1);
            for b in 0..=bins {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, (v, h)) in seg.iter().zip(&hann).enumerate() {
                    let a = -2.0 * std::f64::consts::PI * (b * i) as f64 / m as f64;
                    let (s, c) = a.sin_cos();
                    re += (v - mean) * h * c;
                    im += (v - mean) * h * s;
                }
                let scale = if b == 0 || b == bins { 1.0 } else { 2.0 };
                amp.push(scale * re.hypot(im) / gain);
            }
            out.amplitude_x.push(amp);
            out.speeds_rpm
                .push(ss[start..start + m].iter().sum::<f64>() / m as f64);
            start += hop;
        }
        out
    }
}

pub(crate) struct OrderFig<'a>(pub(crate) &'a OrderWaterfall);

impl ChartSpec for OrderFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::OrderWaterfall, "Order-tracked waterfall of x")
    }
    fn legend(&self) -> Vec<LegendEntry> {
        self.0
            .natural_frequencies_hz
            .iter()
            .map(|(f, l)| LegendEntry::dashed(format!("{l} = {f:.1} Hz at order 60·f/N"), MARK))
            .collect()
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.0.amplitude_x.len() < 2 {
            return Err(Rejected::invalid(
                "windows",
                format!(
                    "needs at least two windows of {} revolutions",
                    OrderWaterfall::WINDOW_REVOLUTIONS
                ),
            ));
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let w = self.0;
        let (s0, s1) = w
            .speeds_rpm
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
                (a.min(s), b.max(s))
            });
        let x = match ctx.opts.xlim {
            Some((a, b)) => a..b,
            None => s0..s1.max(s0 + 1.0),
        };
        let o_hi = w.orders.last().copied().unwrap_or(1.0).min(6.0);
        let mut ch = Panel::new(
            x.clone(),
            0.0..o_hi,
            "Shaft speed (rpm)",
            "Order (× shaft speed)",
        )
        .caption("colour: amplitude, log scale over 3 decades; dashed: natural frequencies (modes)")
        .on(area, th)?;
        let amax = w
            .amplitude_x
            .iter()
            .flatten()
            .fold(0.0f64, |a, &v| a.max(v * UM));
        let hi = if amax > 0.0 { amax.log10() } else { 0.0 };
        let lo = hi - 3.0;
        let cmap = ViridisRGB;
        let n = w.speeds_rpm.len();
        let edge = |i: usize| -> f64 {
            if n < 2 {
                return w.speeds_rpm[0];
            }
            if i == 0 {
                1.5 * w.speeds_rpm[0] - 0.5 * w.speeds_rpm[1]
            } else if i == n {
                1.5 * w.speeds_rpm[n - 1] - 0.5 * w.speeds_rpm[n - 2]
            } else {
                0.5 * (w.speeds_rpm[i - 1] + w.speeds_rpm[i])
            }
        };
        let dor = if w.orders.len() > 1 {
            w.orders[1] - w.orders[0]
        } else {
            1.0
        };
        let mut cells = Vec::new();
        for (i, spec) in w.amplitude_x.iter().enumerate() {
            let (a, b) = (edge(i), edge(i + 1));
            for (k, v) in spec.iter().enumerate() {
                let o = w.orders[k];
                if o > o_hi {
                    break;
                }
                let v = v * UM;
                let l = if v > 0.0 { v.log10() } else { lo };
                let h = ((l - lo) / (hi - lo)).clamp(0.0, 1.0);
                cells.push(Rectangle::new(
                    [(a.min(b), o - 0.5 * dor), (a.max(b), o + 0.5 * dor)],
                    cmap.get_color(h as f32).filled(),
                ));
            }
        }
        ch.draw_series(cells).map_err(de)?;
        for (f, _) in &w.natural_frequencies_hz {
            let pts: Vec<(f64, f64)> = (0..=200)
                .map(|k| x.start + (x.end - x.start) * k as f64 / 200.0)
                .map(|s| (s, 60.0 * f / s))
                .filter(|p| p.1 <= o_hi)
                .collect();
            ch.draw_series(std::iter::once(DashedPathElement::new(
                pts,
                8,
                6,
                WHITE.stroke_width(th.line),
            )))
            .map_err(de)?;
            let crit = 60.0 * f;
            if x.contains(&crit) {
                ch.draw_series(std::iter::once(Circle::new(
                    (crit, 1.0),
                    (th.line * 4) as i32,
                    WHITE.stroke_width(th.line),
                )))
                .map_err(de)?;
            }
        }
        close_box(&ch, th)
    }
}
