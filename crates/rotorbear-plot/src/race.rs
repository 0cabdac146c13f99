//! Residual-depth profiles of the races (`contact.race_memory`, `race.csv`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{
    chart, close_box, de, legend_row, render, titled, Ctx, Draw, LegendMark, Panel,
};
use crate::style::{min_max, padded, UM};
use crate::{Figure, FigureOptions, PlotError};

/// Residual depth against angle of both races.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RaceProfiles {
    /// Inner race (its own, rotating frame): (angle deg, residual depth m).
    pub inner: Vec<(f64, f64)>,
    /// Outer race (stationary): (angle deg, residual depth m).
    pub outer: Vec<(f64, f64)>,
}

const INNER: RGBColor = RGBColor(0, 114, 178);
const OUTER: RGBColor = RGBColor(213, 94, 0);

struct RaceFig<'a>(&'a RaceProfiles);

impl Draw for RaceFig<'_> {
    fn grid(&self) -> (u32, u32) {
        (1, 1)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        ctx: &Ctx,
    ) -> Result<(), PlotError> {
        let th = &ctx.theme;
        let area = titled(root, ctx, "Race memory: residual depth of the races")?;
        let area = legend_row(
            &area,
            th,
            &[
                (
                    "inner race (rotating frame)".to_string(),
                    INNER,
                    LegendMark::Line,
                ),
                (
                    "outer race (stationary)".to_string(),
                    OUTER,
                    LegendMark::Line,
                ),
            ],
        )?;
        let all = || self.0.inner.iter().chain(self.0.outer.iter());
        let (_, d_hi) = min_max(all().map(|p| p.1 * UM));
        let y_hi = if d_hi > 0.0 {
            padded(0.0, d_hi, 0.06).1
        } else {
            1.0
        };
        let x = match ctx.opts.xlim {
            Some((a, b)) => a..b,
            None => 0.0..360.0,
        };
        let mut ch = chart(
            &area,
            th,
            &Panel {
                caption: Some("depth a plastic contact left; later balls meet δ reduced by it"),
                x,
                y: 0.0..y_hi,
                xdesc: "Race angle (deg)",
                ydesc: "Residual depth (µm)",
                y_integer: false,
            },
        )?;
        for (profile, col) in [(&self.0.inner, INNER), (&self.0.outer, OUTER)] {
            ch.draw_series(LineSeries::new(
                profile.iter().map(|p| (p.0, p.1 * UM)),
                col.stroke_width(th.line),
            ))
            .map_err(de)?;
        }
        close_box(&ch, th)
    }
}

/// Residual depth against angle of the inner and outer race.
pub fn render_race_profiles(
    profiles: &RaceProfiles,
    opts: &FigureOptions,
    path: impl AsRef<Path>,
) -> Result<(), PlotError> {
    if profiles.inner.is_empty() && profiles.outer.is_empty() {
        return Err(PlotError::invalid(
            Figure::Race.name(),
            "profiles",
            "is empty",
        ));
    }
    render(&RaceFig(profiles), Figure::Race, opts, path.as_ref())
}
