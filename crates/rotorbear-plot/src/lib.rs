//! Publication figures for rotorbear runs and sweeps.
//!
//! Every figure of the paper's Figs. 3–16 — time histories, orbits, phase portraits,
//! Poincaré maps, spectra, the four-panel layout, bifurcation diagrams, waterfalls,
//! peak-to-peak curves, counts of balls in elastoplastic contact — plus a regime map for
//! 2-D sweeps. The crate knows nothing of the simulator's files: callers fill the plain
//! types of [`data`] (SI units) and call a `render_*` function with [`FigureOptions`].
//!
//! Drawing uses `plotters` on its pure-Rust bitmap and SVG backends with a bundled
//! DejaVu Sans (registered through `ab_glyph`), so no system font library is needed.
//!
//! | [`Figure`] name | function | input | paper |
//! |---|---|---|---|
//! | `timeseries` | [`render_timeseries`] | [`TimeSeries`] | Figs. 3, 4 |
//! | `orbit` | [`render_orbit`] | [`TimeSeries`] | a-panels of Figs. 8, 9, 13–15 |
//! | `phase` | [`render_phase`] | [`TimeSeries`] | b-panels |
//! | `poincare` | [`render_poincare`] | [`PoincareSet`]s, one per clock | c-panels |
//! | `spectrum` | [`render_spectrum`] | [`Spectrum`] | d-panels |
//! | `envelope` | [`render_envelope_spectrum`] | [`Spectrum`] (envelope) | `envelope.csv` (bearing faults) |
//! | `panel` | [`render_panel`] | one run | Figs. 8, 9, 13–15, one case |
//! | `panel-cases` | [`render_panel_cases`] | several runs ([`PanelCase`]) | Figs. 8, 9, 13–15 |
//! | `bifurcation` | [`render_bifurcation`] | [`Bifurcation`] | Figs. 7, 12 |
//! | `waterfall` | [`render_waterfall`] | [`Waterfall`] | Figs. 5, 10 |
//! | `waterfall-heatmap` | [`render_waterfall_heatmap`] | [`Waterfall`] | Figs. 5, 10 as a map |
//! | `peak-to-peak` | [`render_peak_to_peak`] | [`PeakToPeak`] | Figs. 6, 11 |
//! | `elastoplastic-balls` | [`render_elastoplastic_balls`] | [`ElastoplasticBalls`] | Fig. 16 |
//! | `regime-map` | [`render_regime_map`] | [`RegimeMap`] | (2-D sweeps) |
//! | `campbell` | [`render_campbell`] | [`NaturalFrequencies`] over speed | (linearised modes) |
//! | `natural-frequencies` | [`render_natural_frequencies`] | [`NaturalFrequencies`] over mass | (linearised modes) |
//! | `contact` | [`render_contact_curves`] | [`ContactCurve`]s | (`rotorbear contact`) |
//! | `race` | [`render_race_profiles`] | [`RaceProfiles`] | `race.csv` (`contact.race_memory`) |
//! | `continuation` | [`render_continuation`], [`render_bifurcation_branch`] | [`ContinuationBranch`] | `branch.csv` (`rotorbear continue`) |
//!
//! Every `render_*` writes exactly the file it is given (through a `.partial` file renamed
//! on success, so a failure leaves nothing behind) in [`FigureOptions::format`], and returns
//! a [`PlotError`]. Callers that find an input missing report it with
//! [`PlotError::missing`]. Output is deterministic: the same input gives the same bytes.
//!
//! Synthetic inputs for every figure (the `fixtures` module, used by the crate's tests,
//! benchmark and sample renders) are behind the cargo feature `fixtures`.
//!
//! ```no_run
//! use rotorbear_plot::{render_spectrum, FigureOptions, Format, Line, Spectrum};
//! let s = Spectrum {
//!     frequency_hz: (0..1000).map(|i| i as f64).collect(),
//!     amplitude_x: vec![1e-7; 1000],
//!     amplitude_y: vec![1e-7; 1000],
//!     lines: vec![Line::new(41.67, "1X"), Line::new(198.6, "BPF")],
//! };
//! let opts = FigureOptions { format: Format::Svg, ..Default::default() };
//! render_spectrum(&s, &opts, "figures/spectrum.svg")?;
//! # Ok::<(), rotorbear_plot::PlotError>(())
//! ```
#![deny(missing_docs)]

mod api;
mod contact;
mod continuation;
pub mod data;
mod error;
mod figure;
#[cfg(feature = "fixtures")]
pub mod fixtures;
mod modes;
mod options;
mod order;
mod race;
mod regime_map;
mod render;
mod runup;
mod single;
mod style;
mod sweep;
mod thumbnail;
mod waterfall;

pub use api::*;
pub use contact::ContactCurve;
pub use continuation::{BranchSample, ContinuationBranch};
pub use data::*;
pub use error::PlotError;
pub use options::{case_title, Figure, FigureOptions, Format, OrbitAspect};
pub use order::OrderWaterfall;
pub use race::RaceProfiles;
pub use runup::{RunUp, RunUpPoint};
pub use single::PanelCase;
pub use style::class_color;
pub use thumbnail::{keep_thumbnails, move_thumbnail, png_thumbnail, take_thumbnail};
