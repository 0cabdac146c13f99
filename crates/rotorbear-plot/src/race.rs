//! Residual-depth profiles of the races (`contact.race_memory`, `race.csv`).

use plotters::prelude::*;

use crate::figure::{Area, ChartSpec, Ctx, Rejected, Sheet};
use crate::render::{close_box, de, LegendEntry, Panel};
use crate::style::{min_max, padded, UM};
use crate::{Figure, PlotError};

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

pub(crate) struct RaceFig<'a>(pub(crate) &'a RaceProfiles);

impl ChartSpec for RaceFig<'_> {
    fn sheet(&self) -> Sheet {
        Sheet::new(Figure::Race, "Race memory: residual depth of the races")
    }
    fn legend(&self) -> Vec<LegendEntry> {
        vec![
            LegendEntry::line("inner race (rotating frame)", INNER),
            LegendEntry::line("outer race (stationary)", OUTER),
        ]
    }
    fn check(&self) -> Result<(), Rejected> {
        Rejected::if_empty(
            self.0.inner.is_empty() && self.0.outer.is_empty(),
            "profiles",
        )
    }
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, ctx: &Ctx) -> Result<(), PlotError> {
        let th = &ctx.theme;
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
        let mut ch = Panel::new(x, 0.0..y_hi, "Race angle (deg)", "Residual depth (µm)")
            .caption("depth a plastic contact left; later balls meet δ reduced by it")
            .on(area, th)?;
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
