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

pub use report::{AnalysisReport, PeakToPeak, Section, SpectrumSummary, Window};
pub use rotor::{analyze, analyze_without_envelope, rotor_alignment_indices};
pub(crate) use rotor::{
    analyze_given, run_tangent_plan, tangent_first_step, tangent_plan, TangentPlan,
};
pub use series::{analyze_series, state_ranges, MIN_ZERO_ONE_POINTS};
pub use writers::{write_envelope_csv, write_orbit_csv, write_poincare_csv, write_spectrum_csv};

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
        })
    }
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
