//! `[analysis]`: the post-processing settings and their rules.

use super::{finite, non_negative, positive};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Post-processing settings (see [`crate::analysis`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// Share of the run, at its end, treated as steady state (0 < f ≤ 1).
    #[serde(default = "default_steady")]
    pub steady_fraction: f64,
    /// Number of shaft revolutions at the end of the run treated as steady state (revolutions,
    /// ≥ 0); 0 uses `steady_fraction` instead.
    #[serde(default)]
    pub steady_revolutions: f64,
    /// Compute the largest Lyapunov exponent and, with the `tangent` method, the SALI/GALI
    /// alignment indices over the steady window (about three times the window's integration
    /// cost).
    #[serde(default = "default_true")]
    pub lyapunov: bool,
    /// `tangent`: variational equations with the saltations of the contact-law force jumps
    /// (also gives SALI/GALI); `two-trajectory`: Benettin's reference/perturbed pair, which
    /// needs only the right-hand side (exponent only; always used with `contact.unloading`,
    /// whose history the variational equations do not follow).
    #[serde(default)]
    pub lyapunov_method: LyapunovMethod,
    /// Lyapunov renormalisation interval (s), rounded to whole solver steps.
    #[serde(default = "default_lyapunov_interval")]
    pub lyapunov_interval: f64,
    /// Initial separation of the `two-trajectory` method, relative to the attractor size
    /// (dimensionless, 0 < d₀ < 1).
    #[serde(default = "default_lyapunov_perturbation")]
    pub lyapunov_perturbation: f64,
    /// Run the 0–1 test for chaos on the stroboscopic samples.
    #[serde(default = "default_true")]
    pub zero_one: bool,
    /// Period-n tolerance: rms distance of section points to their class, relative to the
    /// attractor size per component (dimensionless, 0 < tol < 1).
    #[serde(default = "default_period_tolerance")]
    pub period_tolerance: f64,
    /// Largest n tested for period-n (1 … 64).
    #[serde(default = "default_max_period")]
    pub max_period: u32,
    /// Spectral lines below this share of the largest line are ignored (dimensionless, 0 < r < 1).
    #[serde(default = "default_line_threshold")]
    pub line_threshold: f64,
    /// Pass band [low, high] of the envelope spectrum (Hz); [0, 0] (the default) centres it on
    /// the contact resonance (see [`crate::analysis::envelope::case_band`]).
    #[serde(default)]
    pub envelope_band: [f64; 2],
    /// Compute the envelope spectrum (band-pass, Hilbert envelope, FFT: four FFTs of the window
    /// and a linearisation of the bearing for the default band). The characteristic
    /// frequencies and their lines in the raw spectrum are reported either way.
    #[serde(default = "default_true")]
    pub envelope: bool,
    /// Lines per coordinate (x, y) of the fundamental-frequency analysis (NAFF, see
    /// [`crate::analysis::frequencies_report`]): its strongest lines written as integer
    /// combinations of 1X, BPF and the free frequencies, the torus dimension and the frequency
    /// diffusion (0 … 200; 0 skips the analysis).
    #[serde(default = "default_frequency_lines")]
    pub frequency_lines: usize,
}

fn default_frequency_lines() -> usize {
    DEFAULT_FREQUENCY_LINES
}

/// Default of `analysis.frequency_lines`: the 30 strongest lines per coordinate.
pub const DEFAULT_FREQUENCY_LINES: usize = 30;

/// Most lines per coordinate `analysis.frequency_lines` takes (the analysis's cost grows with
/// the lines, and a torus of [`crate::analysis::frequencies::MAX_BASIS`] frequencies has
/// fewer low-order lines than this).
pub const MAX_FREQUENCY_LINES: usize = 200;

fn default_steady() -> f64 {
    0.5
}
fn default_true() -> bool {
    true
}
fn default_lyapunov_interval() -> f64 {
    1e-3
}
fn default_lyapunov_perturbation() -> f64 {
    1e-8
}
/// How the largest Lyapunov exponent is computed (`analysis.lyapunov_method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LyapunovMethod {
    /// Variational equations with saltations; also SALI/GALI.
    #[default]
    Tangent,
    /// Benettin's two-trajectory method.
    TwoTrajectory,
}
fn default_period_tolerance() -> f64 {
    1e-3
}
fn default_max_period() -> u32 {
    12
}
fn default_line_threshold() -> f64 {
    1e-3
}

impl Default for Analysis {
    fn default() -> Self {
        Analysis {
            steady_fraction: default_steady(),
            steady_revolutions: 0.0,
            lyapunov: true,
            lyapunov_interval: default_lyapunov_interval(),
            lyapunov_perturbation: default_lyapunov_perturbation(),
            lyapunov_method: LyapunovMethod::Tangent,
            zero_one: true,
            period_tolerance: default_period_tolerance(),
            max_period: default_max_period(),
            line_threshold: default_line_threshold(),
            envelope_band: [0.0, 0.0],
            envelope: true,
            frequency_lines: default_frequency_lines(),
        }
    }
}

impl Analysis {
    /// The rules of `[analysis]`, with the run they analyse: the shaft speed `rpm`, the run
    /// length `run_duration` (s) and the solver step `solver_dt` (s) bound the steady window,
    /// the Lyapunov interval and the envelope band.
    pub(super) fn validate(&self, rpm: f64, run_duration: f64, solver_dt: f64) -> Result<()> {
        let f = self.steady_fraction;
        finite("analysis.steady_fraction", f)?;
        if !(f > 0.0 && f <= 1.0) {
            return Err(Error::invalid(
                "analysis.steady_fraction",
                f,
                "must lie in (0, 1]",
            ));
        }
        let a = self;
        non_negative("analysis.steady_revolutions", a.steady_revolutions)?;
        if a.steady_revolutions > 0.0 && rpm > 0.0 {
            let span = a.steady_revolutions * 60.0 / rpm;
            if span > run_duration {
                return Err(Error::invalid(
                    "analysis.steady_revolutions",
                    a.steady_revolutions,
                    format!(
                        "{span:e} s of revolutions exceed simulation.duration = {}",
                        run_duration
                    ),
                ));
            }
        }
        positive("analysis.lyapunov_interval", a.lyapunov_interval)?;
        if a.lyapunov_interval < solver_dt {
            return Err(Error::invalid(
                "analysis.lyapunov_interval",
                a.lyapunov_interval,
                format!(
                    "must be at least one solver step, solver.dt = {}",
                    solver_dt
                ),
            ));
        }
        for (f, v) in [
            ("analysis.lyapunov_perturbation", a.lyapunov_perturbation),
            ("analysis.period_tolerance", a.period_tolerance),
            ("analysis.line_threshold", a.line_threshold),
        ] {
            positive(f, v)?;
            if v >= 1.0 {
                return Err(Error::invalid(f, v, "must lie in (0, 1)"));
            }
        }
        let [lo, hi] = a.envelope_band;
        if !(lo.is_finite()
            && hi.is_finite()
            && ((lo == 0.0 && hi == 0.0) || (0.0 <= lo && lo < hi)))
        {
            return Err(Error::invalid(
                "analysis.envelope_band",
                format!("[{lo}, {hi}]"),
                "must be [low, high] Hz with 0 ≤ low < high, or [0, 0] for the contact resonance",
            ));
        }
        if hi > 0.5 / solver_dt {
            return Err(Error::invalid(
                "analysis.envelope_band",
                format!("[{lo}, {hi}]"),
                format!(
                    "the high edge exceeds the Nyquist frequency {} Hz of solver.dt",
                    0.5 / solver_dt
                ),
            ));
        }
        if !(1..=64).contains(&a.max_period) {
            return Err(Error::invalid(
                "analysis.max_period",
                a.max_period,
                "must lie in 1 … 64",
            ));
        }
        if a.frequency_lines > MAX_FREQUENCY_LINES {
            return Err(Error::invalid(
                "analysis.frequency_lines",
                a.frequency_lines,
                format!("must lie in 0 … {MAX_FREQUENCY_LINES}"),
            ));
        }
        Ok(())
    }
}
