//! What an analysis computes: [`AnalysisReport`] and its parts.

use super::alignment::AlignmentIndices;
use super::classify::Classification;
use super::envelope::{DefectFrequencies, EnvelopeSummary};
use super::lyapunov::LyapunovEstimate;
use super::peaks::Peaks;
use super::poincare::SectionPoint;
use super::spectrum::{Line, Spectrum};
use super::zero_one::ZeroOne;
use serde::{Deserialize, Serialize};

/// The analysis window.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Window {
    /// First sample time (s).
    pub start: f64,
    /// Last sample time (s).
    pub end: f64,
    /// Samples.
    pub samples: usize,
    /// Sample spacing (s).
    pub dt: f64,
}

/// Peak-to-peak amplitudes.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PeakToPeak {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
}

/// Spectrum summary for `analysis.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SpectrumSummary {
    /// Frequency resolution (Hz): 1/(`samples` · dt).
    pub resolution_hz: f64,
    /// Samples the FFT transforms: the last [`super::spectrum::record_len`] of the window's (the
    /// largest count ≤ the window's with prime factors 2, 3, 5 and 7 only). Absent (0) in
    /// results written before this field existed, which transformed the whole window.
    #[serde(default)]
    pub samples: usize,
    /// Window function.
    pub window: String,
    /// Lines above the threshold.
    pub line_count: usize,
    /// Share of the AC power within ±3 bins of those lines.
    pub line_power_fraction: f64,
    /// The (up to 20) largest lines, labelled.
    pub dominant_lines: Vec<Line>,
}

/// A named Poincaré section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// `shaft`, `ball-pass` or `section-vx0` (ẋ = 0, ẍ < 0).
    pub clock: String,
    /// The points.
    pub points: Vec<SectionPoint>,
}

/// Everything [`super::analyze`] computes; what `analysis.json` holds (the bulky section points and
/// spectrum bins are skipped there and written by the CSV writers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisReport {
    /// The window analysed.
    pub window: Window,
    /// Motion classification with its evidence.
    pub classification: Classification,
    /// Largest Lyapunov exponent with its convergence history, if computed.
    pub lyapunov: Option<LyapunovEstimate>,
    /// SALI, GALI_2 and GALI_3 histories and trends, if computed.
    pub alignment: Option<AlignmentIndices>,
    /// 0–1 test, if computed.
    pub zero_one: Option<ZeroOne>,
    /// Section the 0–1 test ran on.
    pub zero_one_clock: Option<String>,
    /// Local maxima of x and y.
    pub peaks: Peaks,
    /// Peak-to-peak amplitudes.
    pub peak_to_peak: PeakToPeak,
    /// Spectrum summary.
    pub spectrum: SpectrumSummary,
    /// FTF, BPFO, BPFI, BSF, 2×BSF and their lines in the spectrum (rotor runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub characteristic: Option<DefectFrequencies>,
    /// Envelope spectrum (rotor runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope: Option<EnvelopeSummary>,
    /// Fundamental frequencies (NAFF lines, basis, torus dimension, diffusion); None when
    /// `analysis.frequency_lines = 0`, for a speed ramp, and in results written before it
    /// existed. `frequencies.csv` holds its lines as a table.
    #[serde(default)]
    pub frequencies: Option<super::FrequencyReport>,
    /// Poincaré sections (not serialised; see [`super::write_poincare_csv`]).
    #[serde(skip)]
    pub sections: Vec<Section>,
    /// Full spectrum (not serialised; see [`super::write_spectrum_csv`]).
    #[serde(skip)]
    pub spectrum_bins: Spectrum,
}
