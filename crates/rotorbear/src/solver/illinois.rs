//! The Illinois variant of false position, shared by the root searches of the solver (switch
//! and crossing location) and of the series contact solve.

/// A bracket `[a, b]` of a sign change of some g, with `ga` = g(a) and `gb` = g(b), narrowed by
/// the Illinois variant of false position (Dowell & Jarratt, *BIT* 11, 1971): the end that
/// stays put twice in a row has its value halved, so the bracket shrinks from both sides.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Illinois {
    /// Lower end.
    pub(crate) a: f64,
    /// Upper end.
    pub(crate) b: f64,
    /// g at the lower end (after any halving).
    pub(crate) ga: f64,
    /// g at the upper end (after any halving).
    pub(crate) gb: f64,
    /// −1 when the lower end moved last, 1 when the upper end did, 0 before the first move.
    side: i8,
}

impl Illinois {
    /// The bracket `[a, b]` with g(a) = `ga`, g(b) = `gb`.
    #[inline]
    pub(crate) fn new(a: f64, ga: f64, b: f64, gb: f64) -> Self {
        Illinois {
            a,
            b,
            ga,
            gb,
            side: 0,
        }
    }

    /// The middle of the bracket.
    #[inline]
    pub(crate) fn midpoint(&self) -> f64 {
        0.5 * (self.a + self.b)
    }

    /// The false-position point of the bracket, or its middle where that point is not strictly
    /// inside (or not a number).
    #[inline]
    pub(crate) fn secant(&self) -> f64 {
        let t = (self.a * self.gb - self.b * self.ga) / (self.gb - self.ga);
        if t > self.a && t < self.b {
            t
        } else {
            self.midpoint()
        }
    }

    /// Moves the lower end (`lower`) or the upper end to `t`, where g is `gt`; halves the other
    /// end's value when the same end moved the time before.
    #[inline]
    pub(crate) fn shrink(&mut self, t: f64, gt: f64, lower: bool) {
        if lower {
            self.a = t;
            self.ga = gt;
            if self.side == -1 {
                self.gb *= 0.5;
            }
            self.side = -1;
        } else {
            self.b = t;
            self.gb = gt;
            if self.side == 1 {
                self.ga *= 0.5;
            }
            self.side = 1;
        }
    }
}
