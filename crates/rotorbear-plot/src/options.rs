//! Figure options and the catalogue of figures.

use std::fmt;
use std::str::FromStr;

use crate::PlotError;

/// Output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Format {
    /// Raster PNG (8-bit RGB).
    #[default]
    Png,
    /// Vector SVG (text kept as `<text>`).
    Svg,
}

impl Format {
    /// File extension without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

impl FromStr for Format {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "png" => Ok(Format::Png),
            "svg" => Ok(Format::Svg),
            other => Err(PlotError::InvalidOption {
                option: "format".into(),
                value: other.into(),
                reason: "expected png or svg".into(),
            }),
        }
    }
}

/// How to draw a figure. `Default` gives each figure its own readable size.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FigureOptions {
    /// Width, px (PNG pixels, SVG user units); `None` for the figure's default (≥ 1600).
    pub width: Option<u32>,
    /// Height, px; `None` for the figure's default.
    pub height: Option<u32>,
    /// Output format.
    pub format: Format,
    /// Highest frequency shown on spectra and waterfalls, Hz; `None` for the data's range
    /// (or a range that shows all labelled lines).
    pub fmax: Option<f64>,
    /// Horizontal range in the figure's display unit (s for time histories, Hz for spectra,
    /// the sweep unit for sweeps); `None` for the data's range. Ignored by orbit, phase and
    /// Poincaré plots.
    pub xlim: Option<(f64, f64)>,
    /// Case description put after the figure name in the title, e.g.
    /// `6804 bearing, M = 1.5 kg, N = 2500 rpm` (see [`case_title`]).
    pub title: Option<String>,
    /// Scales of the orbit's axes (orbit figure and the orbit panels of the panel figures).
    pub orbit_aspect: OrbitAspect,
}

/// How an orbit (y against x) fills its plot box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OrbitAspect {
    /// Each axis spans its own data range: an orbit of 33 µm in x and 1.2 µm in y fills the
    /// box instead of being drawn as a line.
    #[default]
    Free,
    /// One µm is as long on both axes, the orbit's true shape (the box's spare direction is
    /// widened around the data).
    Equal,
}

impl FromStr for OrbitAspect {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "free" => Ok(OrbitAspect::Free),
            "equal" => Ok(OrbitAspect::Equal),
            other => Err(PlotError::InvalidOption {
                option: "orbit_aspect".into(),
                value: other.into(),
                reason: "expected free or equal".into(),
            }),
        }
    }
}

impl FigureOptions {
    pub(crate) fn validate(&self) -> Result<(), PlotError> {
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if let Some(v) = v {
                if !(200..=20_000).contains(&v) {
                    return Err(PlotError::InvalidOption {
                        option: name.into(),
                        value: v.to_string(),
                        reason: "must be between 200 and 20000 px".into(),
                    });
                }
            }
        }
        if let Some(f) = self.fmax {
            if !(f.is_finite() && f > 0.0) {
                return Err(PlotError::InvalidOption {
                    option: "fmax".into(),
                    value: f.to_string(),
                    reason: "must be a positive frequency in Hz".into(),
                });
            }
        }
        if let Some((a, b)) = self.xlim {
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(PlotError::InvalidOption {
                    option: "xlim".into(),
                    value: format!("{a},{b}"),
                    reason: "must be two finite numbers, low < high".into(),
                });
            }
        }
        Ok(())
    }
}

/// A title suffix naming the case and its fixed parameters, e.g.
/// `case_title("6804 bearing", &[("N", "2500 rpm")])` → `6804 bearing, N = 2500 rpm`.
pub fn case_title(case: &str, fixed: &[(&str, &str)]) -> String {
    let mut s = case.to_string();
    for (name, value) in fixed {
        if !s.is_empty() {
            s.push_str(", ");
        }
        s.push_str(name);
        s.push_str(" = ");
        s.push_str(value);
    }
    s
}

/// Every figure the crate draws, by its CLI name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Figure {
    /// x and y against time, steady window shaded ([`crate::render_timeseries`]).
    Timeseries,
    /// y against x ([`crate::render_orbit`]).
    Orbit,
    /// x–ẋ and y–ẏ ([`crate::render_phase`]).
    Phase,
    /// Poincaré sections, each clock ([`crate::render_poincare`]).
    Poincare,
    /// Amplitude spectra with labelled lines ([`crate::render_spectrum`]).
    Spectrum,
    /// Envelope spectra with the bearing's characteristic frequencies
    /// ([`crate::render_envelope_spectrum`]).
    Envelope,
    /// Orbit, phase, Poincaré, spectrum in the paper's layout ([`crate::render_panel`]).
    Panel,
    /// The same four panels for several cases, one row each ([`crate::render_panel_cases`]).
    PanelCases,
    /// Peaks against the sweep parameter ([`crate::render_bifurcation`]).
    Bifurcation,
    /// Stacked spectra in 3-D ([`crate::render_waterfall`]).
    Waterfall,
    /// Spectra against the parameter as a heat map ([`crate::render_waterfall_heatmap`]).
    WaterfallHeatmap,
    /// Peak-to-peak amplitude against the parameter ([`crate::render_peak_to_peak`]).
    PeakToPeak,
    /// Balls in elastoplastic contact against the parameter ([`crate::render_elastoplastic_balls`]).
    ElastoplasticBalls,
    /// Motion class over two parameters ([`crate::render_regime_map`]).
    RegimeMap,
    /// Natural frequencies and excitation lines against speed ([`crate::render_campbell`]).
    Campbell,
    /// Natural frequencies against rotor mass ([`crate::render_natural_frequencies`]).
    NaturalFrequencies,
    /// Force against interference of contact laws ([`crate::render_contact_curves`]).
    Contact,
    /// Residual depth of both races, `contact.race_memory` ([`crate::render_race_profiles`]).
    Race,
    /// Per-revolution amplitude against shaft speed of a speed ramp ([`crate::render_run_up`]).
    RunUp,
    /// Order spectra of a speed ramp against speed ([`crate::render_order_waterfall`]).
    OrderWaterfall,
    /// A continued branch of periodic orbits against its parameter ([`crate::render_continuation`]).
    Continuation,
}

impl Figure {
    /// All figures, single-run ones first.
    pub const ALL: [Figure; 21] = [
        Figure::Timeseries,
        Figure::Orbit,
        Figure::Phase,
        Figure::Poincare,
        Figure::Spectrum,
        Figure::Envelope,
        Figure::Panel,
        Figure::PanelCases,
        Figure::Bifurcation,
        Figure::Waterfall,
        Figure::WaterfallHeatmap,
        Figure::PeakToPeak,
        Figure::ElastoplasticBalls,
        Figure::RegimeMap,
        Figure::Campbell,
        Figure::NaturalFrequencies,
        Figure::Contact,
        Figure::Race,
        Figure::RunUp,
        Figure::OrderWaterfall,
        Figure::Continuation,
    ];
    /// Figures drawn from one run.
    pub const SINGLE_RUN: [Figure; 6] = [
        Figure::Timeseries,
        Figure::Orbit,
        Figure::Phase,
        Figure::Poincare,
        Figure::Spectrum,
        Figure::Panel,
    ];
    /// Figures drawn from a 1-D sweep ([`Figure::PanelCases`] needs chosen runs of it).
    pub const SWEEP_1D: [Figure; 5] = [
        Figure::Bifurcation,
        Figure::Waterfall,
        Figure::WaterfallHeatmap,
        Figure::PeakToPeak,
        Figure::ElastoplasticBalls,
    ];

    /// CLI name, also the output file stem (`DIR/figures/NAME.png`).
    pub fn name(self) -> &'static str {
        match self {
            Figure::Timeseries => "timeseries",
            Figure::Orbit => "orbit",
            Figure::Phase => "phase",
            Figure::Poincare => "poincare",
            Figure::Spectrum => "spectrum",
            Figure::Envelope => "envelope",
            Figure::Panel => "panel",
            Figure::PanelCases => "panel-cases",
            Figure::Bifurcation => "bifurcation",
            Figure::Waterfall => "waterfall",
            Figure::WaterfallHeatmap => "waterfall-heatmap",
            Figure::PeakToPeak => "peak-to-peak",
            Figure::ElastoplasticBalls => "elastoplastic-balls",
            Figure::RegimeMap => "regime-map",
            Figure::Campbell => "campbell",
            Figure::NaturalFrequencies => "natural-frequencies",
            Figure::Contact => "contact",
            Figure::Race => "race",
            Figure::RunUp => "run-up",
            Figure::OrderWaterfall => "order-waterfall",
            Figure::Continuation => "continuation",
        }
    }

    /// File name for `format`, e.g. `peak-to-peak.svg`.
    pub fn file_name(self, format: Format) -> String {
        format!("{}.{}", self.name(), format.extension())
    }

    /// Default (width, height) in px.
    pub fn default_size(self) -> (u32, u32) {
        match self {
            Figure::Orbit => (1600, 1400),
            Figure::RegimeMap => (2600, 1150),
            Figure::Panel => (2400, 1250),
            Figure::PanelCases => (2400, 1800),
            Figure::Waterfall => (2000, 1300),
            Figure::ElastoplasticBalls => (1800, 1000),
            _ => (1800, 1300),
        }
    }
}

impl fmt::Display for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Figure {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        Figure::ALL
            .into_iter()
            .find(|f| f.name() == t)
            .ok_or_else(|| PlotError::UnknownFigure {
                name: t.to_string(),
                known: Figure::ALL.map(Figure::name).join(", "),
            })
    }
}
