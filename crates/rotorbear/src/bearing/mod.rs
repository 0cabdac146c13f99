//! Bearing kinematics: cage speed, ball angles, characteristic frequencies.

use crate::case::{Bearing, CageKinematics, SpeedRamp};
use std::f64::consts::PI;

mod frequencies;
pub use frequencies::CharacteristicFrequencies;

/// Rotational speeds of a bearing with a stationary outer race (Eqs. 12–14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Shaft (inner race) angular speed ω (rad/s).
    pub shaft_speed: f64,
    /// γ of Eq. 14 as used.
    pub gamma: f64,
    /// Cage angular speed ω_c = ω (1 − γ)/2 (Eq. 13 with ω_o = 0), rad/s.
    pub cage_speed: f64,
    /// Number of balls.
    pub ball_count: u32,
}

impl Kinematics {
    /// Kinematics of `bearing` at `rpm`.
    pub fn new(bearing: &Bearing, rpm: f64) -> Self {
        let shaft_speed = rpm * 2.0 * PI / 60.0;
        let gamma = match bearing.cage_kinematics {
            CageKinematics::PitchDiameter => {
                bearing.ball_diameter / bearing.pitch_diameter * bearing.contact_angle.cos()
            }
            CageKinematics::GammaZero => 0.0,
        };
        Kinematics {
            shaft_speed,
            gamma,
            cage_speed: 0.5 * shaft_speed * (1.0 - gamma),
            ball_count: bearing.ball_count,
        }
    }

    /// Shaft rotation frequency 1X (Hz).
    pub fn shaft_frequency(&self) -> f64 {
        self.shaft_speed / (2.0 * PI)
    }

    /// Cage rotation frequency (Hz).
    pub fn cage_frequency(&self) -> f64 {
        self.cage_speed / (2.0 * PI)
    }

    /// Ball-pass frequency n·ω_c/2π (Hz) (Eq. 12).
    pub fn ball_pass_frequency(&self) -> f64 {
        self.ball_count as f64 * self.cage_frequency()
    }

    /// Cage angle per shaft angle, ω_c/ω = (1 − γ)/2 (Eq. 13 with ω_o = 0).
    pub fn cage_ratio(&self) -> f64 {
        0.5 * (1.0 - self.gamma)
    }

    /// Angular position of ball j (0-based) at time t: θ_j = ω_c t + 2πj/n.
    pub fn ball_angle(&self, j: usize, t: f64) -> f64 {
        self.cage_speed * t + 2.0 * PI * j as f64 / self.ball_count as f64
    }
}

/// Cosine and sine of the shaft angle ωt and the cage angle ω_c t at one time, advanced by exact
/// rotations along a fixed-step grid so that the hot loop evaluates no trigonometric functions.
///
/// Off the grid (or every [`PhaseClock::RESYNC`] grid points, to bound round-off growth) it falls
/// back to `sin_cos`. The difference between the two paths is a few ulps.
///
/// A clock built with [`PhaseClock::ramped`] follows a speed ramp instead: shaft angle
/// φ(t) = ∫ω dt in closed form ([`SpeedRamp::angle_at`]), cage angle (ω_c/ω)·φ, both by `sin_cos`
/// at every call (it ignores the grid: the rotations are not constant).
#[derive(Debug, Clone)]
pub struct PhaseClock {
    shaft_speed: f64,
    cage_speed: f64,
    /// With a speed ramp: the ramp and the cage ratio ω_c/ω.
    ramp: Option<(SpeedRamp, f64)>,
    grid: Option<Grid>,
    index: i64,
    time: f64,
    /// (cos ωt, sin ωt, cos ω_c t, sin ω_c t) at `time`.
    phases: [f64; 4],
}

#[derive(Debug, Clone, Copy)]
struct Grid {
    t0: f64,
    spacing: f64,
    inv_spacing: f64,
    shaft_rotation: (f64, f64),
    cage_rotation: (f64, f64),
}

impl PhaseClock {
    /// Grid points between exact re-evaluations.
    pub const RESYNC: i64 = 64;

    /// A clock for shaft speed ω and cage speed ω_c (rad/s).
    pub fn new(shaft_speed: f64, cage_speed: f64) -> Self {
        PhaseClock {
            shaft_speed,
            cage_speed,
            ramp: None,
            grid: None,
            index: i64::MIN,
            time: f64::NAN,
            phases: [1.0, 0.0, 1.0, 0.0],
        }
    }

    /// A clock whose shaft angle follows `ramp` and whose cage angle is `cage_ratio` (ω_c/ω)
    /// times it.
    pub fn ramped(ramp: SpeedRamp, cage_ratio: f64) -> Self {
        PhaseClock {
            ramp: Some((ramp, cage_ratio)),
            ..PhaseClock::new(f64::NAN, f64::NAN)
        }
    }

    /// Declares the grid `t0 + k·spacing` that subsequent calls will mostly fall on (ignored by
    /// a ramped clock).
    pub fn set_grid(&mut self, t0: f64, spacing: f64) {
        if self.ramp.is_some() {
            self.time = f64::NAN;
            return;
        }
        let (ss, cs) = (self.shaft_speed * spacing).sin_cos();
        let (sc, cc) = (self.cage_speed * spacing).sin_cos();
        self.grid = Some(Grid {
            t0,
            spacing,
            inv_spacing: 1.0 / spacing,
            shaft_rotation: (cs, ss),
            cage_rotation: (cc, sc),
        });
        self.index = i64::MIN;
        self.time = f64::NAN;
    }

    /// [`PhaseClock::set_grid`]`(t0, half_step)`, then the phases where a classical RK4 walk
    /// from `t0` with step `2·half_step` leaves them at grid point `index` (the walk's calls:
    /// `t0 + n·h` at index 2n, `(t0 + n·h) + h/2` at index 2n + 1): exact at the last multiple
    /// of [`PhaseClock::RESYNC`] at or before `index`, rotated from there, the same calls in
    /// the same order. A run's variational equations from step n of its simulation then see
    /// the simulation's phases bit for bit (`index` = 2n).
    pub fn set_grid_walked(&mut self, t0: f64, half_step: f64, index: u64) {
        self.set_grid(t0, half_step);
        for t in rk4_walk_times(t0, half_step, index) {
            self.at(t);
        }
    }

    /// (cos ωt, sin ωt, cos ω_c t, sin ω_c t).
    #[inline]
    pub fn at(&mut self, t: f64) -> [f64; 4] {
        let grid = self.grid.map(|g| (g.t0, g.spacing, g.inv_spacing));
        match tick(grid, self.index, self.time, t) {
            Tick::Cached => {}
            Tick::SameIndex => self.time = t,
            Tick::Rotate(k) => {
                let g = self.grid.expect("a rotation is on the grid");
                self.rotate(&g);
                self.index = k;
                self.time = t;
            }
            Tick::Exact(k) => {
                self.exact(t);
                self.index = k;
            }
        }
        self.phases
    }

    /// Advances the phases by one grid spacing.
    #[inline]
    fn rotate(&mut self, g: &Grid) {
        let [cw, sw, cc, sc] = self.phases;
        let (rw, rsw) = g.shaft_rotation;
        let (rc, rsc) = g.cage_rotation;
        self.phases = [
            cw * rw - sw * rsw,
            sw * rw + cw * rsw,
            cc * rc - sc * rsc,
            sc * rc + cc * rsc,
        ];
    }

    fn exact(&mut self, t: f64) {
        let (shaft_angle, cage_angle) = match &self.ramp {
            None => (self.shaft_speed * t, self.cage_speed * t),
            Some((ramp, cage_ratio)) => {
                let phi = ramp.angle_at(t);
                (phi, cage_ratio * phi)
            }
        };
        let (sw, cw) = shaft_angle.sin_cos();
        let (sc, cc) = cage_angle.sin_cos();
        self.phases = [cw, sw, cc, sc];
        self.time = t;
    }
}

/// The times at which a classical RK4 walk of step `2·half_step` from `t0` calls a clock on the
/// grid `t0 + k·half_step`, from the last multiple of [`PhaseClock::RESYNC`] at or before
/// grid point `index` to it (see [`PhaseClock::set_grid_walked`]).
pub(crate) fn rk4_walk_times(t0: f64, half_step: f64, index: u64) -> impl Iterator<Item = f64> {
    let h = 2.0 * half_step;
    let first = index - index % PhaseClock::RESYNC as u64;
    (first..=index).map(move |k| {
        // the integrators' stage times: t = t0 + n·h, t_mid = t + h/2 (0.5·h = half_step)
        let t = t0 + (k / 2) as f64 * h;
        if k % 2 == 0 {
            t
        } else {
            t + half_step
        }
    })
}

/// What a clock does when called at `t`.
enum Tick {
    /// `t` is the time of the phases held.
    Cached,
    /// The grid point of the phases held, reached at another `t`: keep them.
    SameIndex,
    /// The next grid point (index k): rotate the phases by one spacing.
    Rotate(i64),
    /// Evaluate `sin_cos` at `t`; k is its grid index (`i64::MIN` off the grid).
    Exact(i64),
}

/// [`PhaseClock::at`]'s decision for a call at `t` with the phases held at grid index `index`
/// and time `time`, on `grid` = (t0, spacing, 1/spacing): a function of the times and the grid
/// only, never of the speeds (so [`LaneClock`]'s lanes share it).
#[inline(always)]
fn tick(grid: Option<(f64, f64, f64)>, index: i64, time: f64, t: f64) -> Tick {
    if t == time {
        return Tick::Cached;
    }
    if let Some((t0, spacing, inv_spacing)) = grid {
        // Fast path: the next grid point (RK4 walks the grid in order). The test is the one
        // below with k = index + 1, so the outcome is identical; it skips `round`, a libm
        // call on baseline x86-64.
        if index != i64::MIN {
            let k = index + 1;
            if (t - (t0 + k as f64 * spacing)).abs() <= 1e-6 * spacing {
                return if k % PhaseClock::RESYNC != 0 {
                    Tick::Rotate(k)
                } else {
                    Tick::Exact(k)
                };
            }
        }
        let k = ((t - t0) * inv_spacing).round();
        if (t - (t0 + k * spacing)).abs() <= 1e-6 * spacing {
            let k = k as i64;
            if k == index {
                return Tick::SameIndex;
            }
            if k == index.wrapping_add(1) && k % PhaseClock::RESYNC != 0 {
                return Tick::Rotate(k);
            }
            return Tick::Exact(k);
        }
    }
    Tick::Exact(i64::MIN)
}

/// `L` constant-speed [`PhaseClock`]s of different speeds called at the same times, as one:
/// the SIMD lanes of runs with their own speeds ([`crate::ensemble`]). A clock's decisions
/// (cached, rotated, re-evaluated) depend only on the call times and the grid, never on the
/// speeds, so the lanes share them; each lane's phases are then exactly what its own
/// `PhaseClock` gives (the same rotation products, the same `sin_cos`), computed lane by lane
/// in loops the compiler vectorises.
#[derive(Debug, Clone)]
pub(crate) struct LaneClock<const L: usize> {
    shaft_speed: [f64; L],
    cage_speed: [f64; L],
    grid: Option<LaneGrid<L>>,
    index: i64,
    time: f64,
    /// (cos ωt, sin ωt, cos ω_c t, sin ω_c t) of each lane at `time`.
    phases: [[f64; L]; 4],
}

#[derive(Debug, Clone, Copy)]
struct LaneGrid<const L: usize> {
    t0: f64,
    spacing: f64,
    inv_spacing: f64,
    /// (cos, sin) of the shaft and cage rotations per spacing, per lane.
    rotation: [[f64; L]; 4],
}

// One lane index across the per-lane arrays reads as PhaseClock's formulas it repeats.
#[allow(clippy::needless_range_loop)]
impl<const L: usize> LaneClock<L> {
    /// The lanes of `clocks` as built ([`PhaseClock::new`], before any grid); None if one
    /// follows a speed ramp.
    pub(crate) fn new(clocks: &[PhaseClock]) -> Option<Self> {
        if clocks.len() != L || clocks.iter().any(|c| c.ramp.is_some()) {
            return None;
        }
        Some(LaneClock {
            shaft_speed: std::array::from_fn(|l| clocks[l].shaft_speed),
            cage_speed: std::array::from_fn(|l| clocks[l].cage_speed),
            grid: None,
            index: i64::MIN,
            time: f64::NAN,
            phases: [[1.0; L], [0.0; L], [1.0; L], [0.0; L]],
        })
    }

    /// [`PhaseClock::set_grid`] of every lane.
    pub(crate) fn set_grid(&mut self, t0: f64, spacing: f64) {
        let mut rotation = [[0.0; L]; 4];
        for l in 0..L {
            let (ss, cs) = (self.shaft_speed[l] * spacing).sin_cos();
            let (sc, cc) = (self.cage_speed[l] * spacing).sin_cos();
            rotation[0][l] = cs;
            rotation[1][l] = ss;
            rotation[2][l] = cc;
            rotation[3][l] = sc;
        }
        self.grid = Some(LaneGrid {
            t0,
            spacing,
            inv_spacing: 1.0 / spacing,
            rotation,
        });
        self.index = i64::MIN;
        self.time = f64::NAN;
    }

    /// [`PhaseClock::set_grid_walked`] of every lane.
    pub(crate) fn set_grid_walked(&mut self, t0: f64, half_step: f64, index: u64) {
        self.set_grid(t0, half_step);
        for t in rk4_walk_times(t0, half_step, index) {
            self.at(t);
        }
    }

    /// [`PhaseClock::at`] of every lane.
    #[inline]
    pub(crate) fn at(&mut self, t: f64) -> [[f64; L]; 4] {
        let grid = self.grid.map(|g| (g.t0, g.spacing, g.inv_spacing));
        match tick(grid, self.index, self.time, t) {
            Tick::Cached => {}
            Tick::SameIndex => self.time = t,
            Tick::Rotate(k) => {
                let g = self.grid.expect("a rotation is on the grid");
                self.rotate(&g);
                self.index = k;
                self.time = t;
            }
            Tick::Exact(k) => {
                self.exact(t);
                self.index = k;
            }
        }
        self.phases
    }

    #[inline(always)]
    fn rotate(&mut self, g: &LaneGrid<L>) {
        let [cw, sw, cc, sc] = &mut self.phases;
        let [rw, rsw, rc, rsc] = &g.rotation;
        for l in 0..L {
            let (w, s) = (cw[l], sw[l]);
            cw[l] = w * rw[l] - s * rsw[l];
            sw[l] = s * rw[l] + w * rsw[l];
            let (c, s) = (cc[l], sc[l]);
            cc[l] = c * rc[l] - s * rsc[l];
            sc[l] = s * rc[l] + c * rsc[l];
        }
    }

    fn exact(&mut self, t: f64) {
        for l in 0..L {
            let (sw, cw) = (self.shaft_speed[l] * t).sin_cos();
            let (sc, cc) = (self.cage_speed[l] * t).sin_cos();
            self.phases[0][l] = cw;
            self.phases[1][l] = sw;
            self.phases[2][l] = cc;
            self.phases[3][l] = sc;
        }
        self.time = t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    #[test]
    fn paper_case_frequencies_at_2500_rpm() {
        let case = Case::builtin("paper-6804").unwrap();
        let k = Kinematics::new(&case.bearing, 2500.0);
        // 1X = 2500/60 Hz; BPF = 11 · (1 − 3.465/26)/2 · 41.667 Hz.
        assert!((k.shaft_frequency() - 41.6667).abs() < 1e-3);
        let expected_bpf = 11.0 * 0.5 * (1.0 - 3.465 / 26.0) * 2500.0 / 60.0;
        assert!((k.ball_pass_frequency() - expected_bpf).abs() < 1e-9);
        assert!(
            (k.ball_pass_frequency() - 198.6).abs() < 0.1,
            "{}",
            k.ball_pass_frequency()
        );
        let mut b = case.bearing.clone();
        b.cage_kinematics = CageKinematics::GammaZero;
        let k0 = Kinematics::new(&b, 2500.0);
        assert!((k0.ball_pass_frequency() - 11.0 * 2500.0 / 120.0).abs() < 1e-9);
    }

    #[test]
    fn the_rotating_clock_tracks_exact_phases() {
        let (w, wc) = (261.8, 113.4);
        let mut clock = PhaseClock::new(w, wc);
        let h = 1.0 / 30000.0;
        clock.set_grid(0.0, 0.5 * h);
        let mut worst = 0.0_f64;
        for k in 0..200_000u64 {
            let t = k as f64 * 0.5 * h;
            let p = clock.at(t);
            let exact = [(w * t).cos(), (w * t).sin(), (wc * t).cos(), (wc * t).sin()];
            for i in 0..4 {
                worst = worst.max((p[i] - exact[i]).abs());
            }
        }
        assert!(worst < 1e-12, "worst phase error {worst}");
        // off-grid times fall back to exact evaluation
        let t = 0.123456789;
        assert_eq!(clock.at(t)[1], (w * t).sin());
    }

    /// Lane clocks against one `PhaseClock` per lane over a call sequence with every path:
    /// the grid walked in order (rotations, resyncs every 64), repeated and off-grid times,
    /// jumps back and forth, a new grid.
    #[test]
    fn a_lane_clock_gives_each_lanes_own_clock_bit_for_bit() {
        let speeds = [
            (0.0, 0.0),
            (261.8, 112.3),
            (2094.4, 898.7),
            (1.0e-3, 4.0e-4),
        ];
        let mut own: Vec<PhaseClock> = speeds.iter().map(|&(w, c)| PhaseClock::new(w, c)).collect();
        let mut lanes = LaneClock::<4>::new(&own).unwrap();
        let h = 1.0 / 60000.0;
        let mut times: Vec<f64> = Vec::new();
        times.extend((0..300).map(|k| 0.25 + k as f64 * h));
        times.extend([
            0.25 + 3.0 * h,
            0.25 + 3.0 * h,
            0.3 + 0.4 * h,
            0.1,
            0.25 + 299.0 * h,
        ]);
        times.extend(
            (0..200).map(|k| 0.25 + (299 + k) as f64 * h + if k % 7 == 0 { 1e-12 } else { 0.0 }),
        );
        let check = |lanes: &mut LaneClock<4>, own: &mut [PhaseClock], t: f64| {
            let got = lanes.at(t);
            for (l, c) in own.iter_mut().enumerate() {
                let want = c.at(t);
                for i in 0..4 {
                    assert_eq!(
                        got[i][l].to_bits(),
                        want[i].to_bits(),
                        "t = {t}, lane {l}, {i}"
                    );
                }
            }
        };
        for &t in &times {
            check(&mut lanes, &mut own, t);
        }
        lanes.set_grid(0.25, h);
        own.iter_mut().for_each(|c| c.set_grid(0.25, h));
        for &t in &times {
            check(&mut lanes, &mut own, t);
        }
        lanes.set_grid(0.5, 0.5 * h);
        own.iter_mut().for_each(|c| c.set_grid(0.5, 0.5 * h));
        for &t in times.iter().map(|t| t + 0.25).collect::<Vec<_>>().iter() {
            check(&mut lanes, &mut own, t);
        }
        assert!(LaneClock::<4>::new(&own[..3]).is_none());
    }
}
