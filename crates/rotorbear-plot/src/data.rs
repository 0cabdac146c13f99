//! Plain input data for the figures, independent of any file format.
//!
//! All physical values are SI (m, m/s, s, Hz); the figures convert to display
//! units (µm, µm/s) only for their axes. Sweep parameters are shown as given,
//! with their [`SweepParameter::unit`] (rotor mass in kg, speed in rpm).

use std::fmt;
use std::str::FromStr;

use crate::PlotError;

/// A simulated response: rotor-centre displacement and velocity against time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Time, s, strictly increasing.
    pub t: Vec<f64>,
    /// Horizontal displacement x, m.
    pub x: Vec<f64>,
    /// Horizontal velocity ẋ, m/s.
    pub vx: Vec<f64>,
    /// Vertical displacement y, m.
    pub y: Vec<f64>,
    /// Vertical velocity ẏ, m/s.
    pub vy: Vec<f64>,
    /// Start of the steady-state window, s; `None` when it is not known.
    pub steady_start: Option<f64>,
}

impl TimeSeries {
    /// Displacement in one direction, m.
    pub(crate) fn displacement(&self, axis: Axis) -> &[f64] {
        match axis {
            Axis::X => &self.x,
            Axis::Y => &self.y,
        }
    }

    /// Velocity in one direction, m/s.
    pub(crate) fn velocity(&self, axis: Axis) -> &[f64] {
        match axis {
            Axis::X => &self.vx,
            Axis::Y => &self.vy,
        }
    }
}

/// A labelled frequency (1X, ball-pass, harmonics) marked on spectra.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Short label, e.g. `1X`, `BPF`, `2 BPF`.
    pub label: String,
}

impl Line {
    /// A labelled line at `frequency_hz` Hz.
    pub fn new(frequency_hz: f64, label: impl Into<String>) -> Self {
        Line {
            frequency_hz,
            label: label.into(),
        }
    }
}

/// One-sided amplitude spectrum of the steady response in x and y.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Spectrum {
    /// Frequency bins, Hz, increasing.
    pub frequency_hz: Vec<f64>,
    /// Amplitude of x at each bin, m.
    pub amplitude_x: Vec<f64>,
    /// Amplitude of y at each bin, m.
    pub amplitude_y: Vec<f64>,
    /// Frequencies to mark and label.
    pub lines: Vec<Line>,
}

impl Spectrum {
    /// Amplitudes in one direction, m.
    pub(crate) fn amplitude(&self, axis: Axis) -> &[f64] {
        match axis {
            Axis::X => &self.amplitude_x,
            Axis::Y => &self.amplitude_y,
        }
    }
}

/// One point of a Poincaré section: the state at a clock tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StatePoint {
    /// x, m.
    pub x: f64,
    /// ẋ, m/s.
    pub vx: f64,
    /// y, m.
    pub y: f64,
    /// ẏ, m/s.
    pub vy: f64,
}

impl StatePoint {
    /// (displacement m, velocity m/s) in one direction.
    pub(crate) fn phase(&self, axis: Axis) -> (f64, f64) {
        match axis {
            Axis::X => (self.x, self.vx),
            Axis::Y => (self.y, self.vy),
        }
    }
}

/// A Poincaré section sampled by one clock (shaft revolution, cage revolution, ball pass…).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoincareSet {
    /// Name of the clock, e.g. `shaft` or `ball-pass`; shown in the panel caption.
    pub clock: String,
    /// Section points, in time order.
    pub points: Vec<StatePoint>,
}

/// The parameter a sweep varies, as it should read on an axis.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepParameter {
    /// Display name, e.g. `Rotor mass M` or `Rotational speed N`.
    pub name: String,
    /// Display unit, e.g. `kg` or `rpm`; values are plotted as given, in this unit.
    pub unit: String,
}

impl SweepParameter {
    /// A parameter named `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        SweepParameter {
            name: name.into(),
            unit: unit.into(),
        }
    }

    /// Rotor mass M, kg.
    pub fn rotor_mass() -> Self {
        Self::new("Rotor mass M", "kg")
    }

    /// Rotational speed N, rpm.
    pub fn rotational_speed() -> Self {
        Self::new("Rotational speed N", "rpm")
    }

    /// Axis label, `name (unit)`.
    pub fn label(&self) -> String {
        if self.unit.is_empty() {
            self.name.clone()
        } else {
            format!("{} ({})", self.name, self.unit)
        }
    }
}

/// Direction of the response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    /// Horizontal.
    X,
    /// Vertical.
    Y,
}

impl Axis {
    /// `x` or `y`.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
        }
    }
}

impl FromStr for Axis {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "x" | "X" => Ok(Axis::X),
            "y" | "Y" => Ok(Axis::Y),
            other => Err(PlotError::invalid(
                "bifurcation",
                "axis",
                format!("is `{other}`, expected x or y"),
            )),
        }
    }
}

/// A linearised natural frequency at one parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModePoint {
    /// Parameter value, in the [`SweepParameter`]'s unit.
    pub parameter: f64,
    /// Natural frequency of the mean stiffness, Hz.
    pub frequency_hz: f64,
    /// Lowest value over the ball positions, Hz.
    pub min_hz: f64,
    /// Highest value over the ball positions, Hz.
    pub max_hz: f64,
}

/// One mode's natural frequency against the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeLine {
    /// Legend label, e.g. `f_x`.
    pub label: String,
    /// Direction of the mode (sets its colour).
    pub axis: Axis,
    /// Points, increasing parameter.
    pub points: Vec<ModePoint>,
}

/// An excitation line (1X, BPF, 2BPF): frequency against the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Label, e.g. `BPF`.
    pub label: String,
    /// (parameter, Hz) points, increasing parameter.
    pub points: Vec<(f64, f64)>,
}

/// A marked crossing of a mode and an excitation line.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Parameter value.
    pub parameter: f64,
    /// Frequency there, Hz.
    pub frequency_hz: f64,
    /// Text next to the mark, e.g. `x × BPF 1.30 kg`.
    pub label: String,
}

/// Input of the Campbell diagram and the frequency-against-mass figure.
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalFrequencies {
    /// The swept parameter (speed or mass).
    pub parameter: SweepParameter,
    /// Mode lines (x and y).
    pub modes: Vec<ModeLine>,
    /// Excitation lines.
    pub excitations: Vec<Excitation>,
    /// Crossings to mark.
    pub crossings: Vec<Crossing>,
}

/// The motion class a classifier gave a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MotionClass {
    /// At rest (no oscillation in the steady window).
    Equilibrium,
    /// Periodic with `n` clock periods per period (`n ≥ 1`).
    Period(u32),
    /// Quasi-periodic (torus).
    QuasiPeriodic,
    /// Chaotic.
    Chaotic,
    /// Classified, but the evidence disagreed or the window was too short (drawn grey).
    Undetermined,
}

impl fmt::Display for MotionClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MotionClass::Equilibrium => f.write_str("equilibrium"),
            MotionClass::Period(n) => write!(f, "period-{n}"),
            MotionClass::QuasiPeriodic => f.write_str("quasi-periodic"),
            MotionClass::Chaotic => f.write_str("chaotic"),
            MotionClass::Undetermined => f.write_str("undetermined"),
        }
    }
}

impl FromStr for MotionClass {
    type Err = PlotError;
    /// Parses the labels the classifier writes: `equilibrium`, `period-N`,
    /// `quasi-periodic`, `chaotic`, `undetermined` (or the older `unknown`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        let bad = || PlotError::UnknownMotionClass {
            label: s.to_string(),
        };
        match t.as_str() {
            "equilibrium" => Ok(MotionClass::Equilibrium),
            "quasi-periodic" | "quasiperiodic" => Ok(MotionClass::QuasiPeriodic),
            "chaotic" => Ok(MotionClass::Chaotic),
            "undetermined" | "unknown" => Ok(MotionClass::Undetermined),
            _ => {
                let n = t.strip_prefix("period-").ok_or_else(bad)?;
                match n.parse::<u32>() {
                    Ok(n) if n >= 1 => Ok(MotionClass::Period(n)),
                    _ => Err(bad()),
                }
            }
        }
    }
}

/// A peak of the steady response at one sweep value (one dot of a bifurcation diagram).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BifurcationPoint {
    /// Sweep parameter value, in [`SweepParameter::unit`].
    pub parameter: f64,
    /// Which displacement the peak belongs to.
    pub axis: Axis,
    /// Peak displacement, m.
    pub value: f64,
}

/// The motion class of one sweep value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassAt {
    /// Sweep parameter value, in [`SweepParameter::unit`].
    pub parameter: f64,
    /// Motion class there.
    pub class: MotionClass,
}

/// Bifurcation diagram data: peaks of x and y against the sweep parameter (Figs. 7, 12).
#[derive(Debug, Clone, PartialEq)]
pub struct Bifurcation {
    /// The swept parameter.
    pub parameter: SweepParameter,
    /// Every peak of every sweep value, x and y mixed, any order.
    pub points: Vec<BifurcationPoint>,
    /// Motion class per sweep value; when non-empty the dots are coloured by class.
    pub classes: Vec<ClassAt>,
}

/// The spectrum at one sweep value.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallSlice {
    /// Sweep parameter value, in [`SweepParameter::unit`].
    pub parameter: f64,
    /// Spectrum there (its `lines` are ignored).
    pub spectrum: Spectrum,
}

/// Spectra stacked against the sweep parameter (Figs. 5, 10).
#[derive(Debug, Clone, PartialEq)]
pub struct Waterfall {
    /// The swept parameter.
    pub parameter: SweepParameter,
    /// One spectrum per sweep value, increasing parameter.
    pub slices: Vec<WaterfallSlice>,
}

/// Peak-to-peak amplitude at one sweep value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakToPeakPoint {
    /// Sweep parameter value, in [`SweepParameter::unit`].
    pub parameter: f64,
    /// Peak-to-peak x over the steady window, m.
    pub x: f64,
    /// Peak-to-peak y over the steady window, m.
    pub y: f64,
}

/// Peak-to-peak response against the sweep parameter (Figs. 6, 11).
#[derive(Debug, Clone, PartialEq)]
pub struct PeakToPeak {
    /// The swept parameter.
    pub parameter: SweepParameter,
    /// One point per sweep value.
    pub points: Vec<PeakToPeakPoint>,
}

/// Largest number of balls in elastoplastic contact at one sweep value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElastoplasticPoint {
    /// Sweep parameter value, in [`SweepParameter::unit`].
    pub parameter: f64,
    /// Maximum number of balls in elastoplastic contact over the steady window.
    pub balls: u32,
}

/// Balls in elastoplastic contact against the sweep parameter (Fig. 16).
#[derive(Debug, Clone, PartialEq)]
pub struct ElastoplasticBalls {
    /// The swept parameter.
    pub parameter: SweepParameter,
    /// One point per sweep value.
    pub points: Vec<ElastoplasticPoint>,
    /// Number of balls in the bearing, if known (named in the caption).
    pub ball_count: Option<u32>,
}

/// The motion class at one point of a 2-D sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegimeCell {
    /// First parameter value (horizontal axis).
    pub a: f64,
    /// Second parameter value (vertical axis).
    pub b: f64,
    /// Motion class there.
    pub class: MotionClass,
    /// Whether a ball was in elastoplastic contact there (hatched).
    pub elastoplastic: bool,
    /// Peak-to-peak x there (m); NaN where unknown (drawn blank in panel (b)).
    pub x_pp: f64,
}

/// A resonance curve over the map: where a natural frequency meets an excitation line
/// (`f_x = 1X`, …), as points in the map's parameters (a, b).
#[derive(Debug, Clone, PartialEq)]
pub struct ResonanceCurve {
    /// Its label, e.g. `f_x = 1X`.
    pub label: String,
    /// The mode's direction (its colour).
    pub axis: Axis,
    /// Drawn dashed (the ball-pass curves) rather than solid (1X).
    pub dashed: bool,
    /// Points (a, b) in order along the curve; NaN breaks it.
    pub points: Vec<(f64, f64)>,
}

/// Motion class over two swept parameters: panel (a) the class (elastoplastic cells hatched,
/// the elastoplastic onset as a line, resonance curves overlaid), panel (b) the x
/// peak-to-peak on a log colour scale.
#[derive(Debug, Clone, PartialEq)]
pub struct RegimeMap {
    /// Horizontal parameter.
    pub parameter_a: SweepParameter,
    /// Vertical parameter.
    pub parameter_b: SweepParameter,
    /// One cell per grid point (a full or partial grid).
    pub cells: Vec<RegimeCell>,
    /// Resonance curves drawn over panel (a) (and as thin lines over (b)).
    pub curves: Vec<ResonanceCurve>,
    /// A note under the title of panel (a), e.g. how many cells were integrated.
    pub note: Option<String>,
}
