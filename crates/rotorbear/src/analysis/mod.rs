//! Nonlinear-dynamics analysis of a steady-state window: peaks for bifurcation diagrams,
//! peak-to-peak amplitudes, labelled spectra, Poincaré sections, the largest Lyapunov
//! exponent, the 0–1 test for chaos, and an automatic motion classification with its evidence.
//!
//! Entry points:
//! * [`analyze`] — everything for a rotor run, from the case and the samples a
//!   [`crate::simulate::Recorder`] kept from [`window_start`] on; when `analysis.lyapunov` is
//!   on it integrates the model's variational equations over the window (with the saltations
//!   of the contact-law force jumps) for the largest exponent and the SALI/GALI alignment
//!   indices, about three times the window's own cost.
//! * [`analyze_series`] — the same on any uniformly sampled `[x, ẋ, y, ẏ]` record with given
//!   clocks (test signals, stored runs), with an optional precomputed exponent and indices.
//! * [`write_poincare_csv`], [`write_spectrum_csv`], [`write_orbit_csv`] — the tables.
//!
//! Tolerances are relative to the attractor's size (per-component ranges of the window), so
//! the verdict does not change when the signal is rescaled.

// index loops read like the formulas they implement
#![allow(clippy::needless_range_loop)]

pub mod alignment;
pub mod classify;
pub mod convergence;
pub mod envelope;
mod fft_cache;
pub mod frequencies;
pub mod frequencies_decimate;
pub mod frequencies_report;
pub mod geometry;
pub mod lyapunov;
pub mod peaks;
pub mod poincare;
mod report;
mod rotor;
mod series;
pub mod spectrum;
mod writers;
pub mod zero_one;

pub use frequencies_report::{FrequencyLine, FrequencyReport};
pub use report::{AnalysisReport, PeakToPeak, Section, SpectrumSummary, Window};
pub use rotor::{analyze, analyze_without_envelope, rotor_alignment_indices};
pub(crate) use rotor::{
    analyze_given, run_tangent_plan, tangent_first_step, tangent_plan, TangentPlan,
};
pub use series::{analyze_series, state_ranges, MIN_ZERO_ONE_POINTS};
pub use writers::{
    write_envelope_csv, write_frequencies_csv, write_orbit_csv, write_poincare_csv,
    write_spectrum_csv,
};

use crate::case::Case;
use crate::{Error, Result};
use classify::ClassifySettings;
use serde::{Deserialize, Serialize};

/// A stroboscopic clock: a name and a period.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// `shaft`, `ball-pass`, …
    pub name: String,
    /// Period (s).
    pub period: f64,
}

/// Settings of [`analyze_series`] (from the case's `analysis.*` keys by
/// [`AnalysisSettings::from_case`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSettings {
    /// Forcing clocks, primary first; stroboscopic sections are taken on each.
    pub clocks: Vec<Clock>,
    /// Shaft frequency for line labels (Hz; 0: none).
    pub shaft_hz: f64,
    /// Ball-pass frequency for line labels (Hz; 0: none).
    pub ball_pass_hz: f64,
    /// Period the Lyapunov exponent is compared in (s).
    pub reference_period: f64,
    /// Period-n tolerance relative to the attractor size.
    pub period_tolerance: f64,
    /// Largest n tested.
    pub max_period: u32,
    /// Relative line threshold.
    pub line_threshold: f64,
    /// Run the 0–1 test.
    pub zero_one: bool,
    /// Classification thresholds.
    pub classify: ClassifySettings,
    /// The fundamental-frequency analysis's forcing frequencies and line count; None skips it.
    pub frequencies: Option<frequencies_report::FrequencySettings>,
}

impl AnalysisSettings {
    /// Settings of a rotor case: clocks `shaft` (1/f_shaft) and `ball-pass` (1/f_bp).
    pub fn from_case(case: &Case) -> Result<Self> {
        let k = crate::bearing::Kinematics::new(&case.bearing, case.speed.rpm);
        let (fs, fb) = (k.shaft_frequency(), k.ball_pass_frequency());
        let mut clocks = Vec::new();
        if fs > 0.0 {
            clocks.push(Clock {
                name: "shaft".into(),
                period: 1.0 / fs,
            });
        }
        if fb > 0.0 {
            clocks.push(Clock {
                name: "ball-pass".into(),
                period: 1.0 / fb,
            });
        }
        let a = &case.analysis;
        Ok(AnalysisSettings {
            clocks,
            shaft_hz: fs,
            ball_pass_hz: fb,
            reference_period: if fs > 0.0 { 1.0 / fs } else { 1.0 },
            period_tolerance: a.period_tolerance,
            max_period: a.max_period,
            line_threshold: a.line_threshold,
            zero_one: a.zero_one,
            classify: ClassifySettings::default(),
            frequencies: (a.frequency_lines > 0 && case.speed_ramp().is_none()).then(|| {
                frequencies_report::FrequencySettings {
                    forcing: forcing_frequencies(case, fs, fb),
                    lines: a.frequency_lines,
                }
            }),
        })
    }
}

/// The forcing frequencies of a rotor case with their labels: 1X (unbalance) and BPF (ball
/// passage); a balanced rotor has BPF alone; a `gamma-zero` cage has BPF = (n/2)·1X, so one
/// clock: 1X for an even ball count n, 1X/2 for an odd one; a rotor at rest has none.
fn forcing_frequencies(case: &Case, fs: f64, fb: f64) -> Vec<(String, f64)> {
    let unbalanced = case.rotor.unbalance_eccentricity != 0.0 && fs > 0.0;
    let mut forcing = Vec::new();
    if case.bearing.cage_kinematics == crate::case::CageKinematics::GammaZero && unbalanced {
        if case.bearing.ball_count.is_multiple_of(2) {
            forcing.push(("1X".to_string(), fs));
        } else {
            forcing.push(("1X/2".to_string(), 0.5 * fs));
        }
        return forcing;
    }
    if unbalanced {
        forcing.push(("1X".to_string(), fs));
    }
    if fb > 0.0 {
        forcing.push(("BPF".to_string(), fb));
    }
    forcing
}

pub use crate::simulate::steady_start as window_start;

/// `Ok` when a record of `samples` is long enough for `analysis` (at least `needed`).
fn require_samples(analysis: &'static str, samples: usize, needed: usize) -> Result<()> {
    if samples < needed {
        return Err(Error::TooFewSamples {
            analysis,
            samples,
            needed,
        });
    }
    Ok(())
}

/// The error of a failed `transform` (`FFT`, `inverse FFT`, …).
fn fft_failed(transform: &'static str) -> impl FnOnce(realfft::FftError) -> Error {
    move |source| Error::Fft { transform, source }
}

#[cfg(test)]
mod tests;
