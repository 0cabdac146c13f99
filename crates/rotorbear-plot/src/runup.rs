//! Run-up / coast-down: per-revolution response amplitude against the instantaneous shaft
//! speed, with the 1X crossings of the linearised natural frequencies marked.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, LegendEntry, Panel};
use crate::style::{min_max, padded, MARK, UM, X_COLOR, Y_COLOR};
use crate::{Figure, PlotError};

/// One revolution of a ramp run: its mean shaft speed and half its peak-to-peak in x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunUpPoint {
    /// Mean shaft speed over the revolution (rpm).
    pub speed_rpm: f64,
    /// Half the peak-to-peak of x over the revolution (m).
    pub amplitude_x: f64,
    /// Half the peak-to-peak of y over the revolution (m).
    pub amplitude_y: f64,
}

/// The response of a speed ramp, revolution by revolution, and the predicted critical speeds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunUp {
    /// One point per shaft revolution, in time order.
    pub points: Vec<RunUpPoint>,
    /// Critical speeds (rpm) with labels, e.g. where 1X crosses the x mode of `modes`.
    pub critical_speeds: Vec<(f64, String)>,
}

impl RunUp {
    /// Per-revolution amplitudes from a time series with its instantaneous shaft speed (rpm);
    /// the shaft angle is the trapezoidal integral of the speed column, so revolutions are
    /// counted from the data alone.
    pub fn from_series(t: &[f64], x: &[f64], y: &[f64], speed_rpm: &[f64]) -> Self {
        let mut points = Vec::new();
        let n = t.len().min(x.len()).min(y.len()).min(speed_rpm.len());
        let (mut angle, mut start) = (0.0_f64, 0);
        let mut push = |a: usize, b: usize| {
            if b > a + 1 {
                let (xl, xh) = min_max(x[a..b].iter().copied());
                let (yl, yh) = min_max(y[a..b].iter().copied());
                let speed = speed_rpm[a..b].iter().sum::<f64>() / (b - a) as f64;
                points.push(RunUpPoint {
                    speed_rpm: speed,
                    amplitude_x: 0.5 * (xh - xl),
                    amplitude_y: 0.5 * (yh - yl),
                });
            }
        };
        for i in 1..n {
            // rpm → revolutions per second is /60
            angle += 0.5 * (speed_rpm[i] + speed_rpm[i - 1]) / 60.0 * (t[i] - t[i - 1]);
            if angle >= 1.0 {
                push(start, i);
                angle -= 1.0;
                start = i;
            }
        }
        RunUp {
            points,
            critical_speeds: Vec::new(),
        }
    }
}

pub(crate) struct RunUpFig<'a>(pub(crate) &'a RunUp);

impl ChartSpec for RunUpFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(
            Figure::RunUp,
            "Run-up: response amplitude against shaft speed",
        )
    }
    fn legend(&self) -> Vec<LegendEntry> {
        let mut items = vec![
            LegendEntry::line("x, per revolution", X_COLOR),
            LegendEntry::line("y, per revolution", Y_COLOR),
        ];
        for (rpm, label) in &self.0.critical_speeds {
            items.push(LegendEntry::dashed(format!("{label}: {rpm:.0} rpm"), MARK));
        }
        items
    }
    fn check(&self) -> Result<(), Rejected> {
        if self.0.points.len() < 2 {
            return Err(Rejected::invalid(
                "points",
                "needs at least two shaft revolutions",
            ));
        }
        Ok(())
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let p = &self.0.points;
        let x = match ctx.opts.xlim {
            Some((a, b)) => a..b,
            None => {
                let (lo, hi) = min_max(p.iter().map(|q| q.speed_rpm));
                lo..hi.max(lo + 1.0)
            }
        };
        let (_, a_hi) = min_max(
            p.iter()
                .flat_map(|q| [q.amplitude_x * UM, q.amplitude_y * UM]),
        );
        let y_hi = if a_hi > 0.0 {
            padded(0.0, a_hi, 0.06).1
        } else {
            1.0
        };
        let mut ch = Panel::new(x.clone(), 0.0..y_hi, "Shaft speed (rpm)", "Amplitude (µm)")
            .caption("half peak-to-peak over each shaft revolution; dashed: 1X crosses a linearised natural frequency (modes)")
            .on(area, th)?;
        for (pick, col) in [
            (
                (|q: &RunUpPoint| q.amplitude_x) as fn(&RunUpPoint) -> f64,
                X_COLOR,
            ),
            (|q: &RunUpPoint| q.amplitude_y, Y_COLOR),
        ] {
            ch.draw_series(LineSeries::new(
                p.iter().map(|q| (q.speed_rpm, pick(q) * UM)),
                col.stroke_width(th.line),
            ))
            .map_err(de)?;
        }
        for (rpm, _) in &self.0.critical_speeds {
            if x.contains(rpm) {
                ch.draw_series(std::iter::once(DashedPathElement::new(
                    vec![(*rpm, 0.0), (*rpm, y_hi)],
                    8,
                    6,
                    MARK.stroke_width(th.line),
                )))
                .map_err(de)?;
            }
        }
        close_box(&ch, th)
    }
}
