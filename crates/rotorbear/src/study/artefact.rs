//! The force-jump artefact of one case, measured (issue 31, item 2).
//!
//! The Komvopoulos–Ye law's force drops ≈ 5 % at Q = 1.78 (and changes again at Q = 21 and
//! 400). A fixed-step two-trajectory (Benettin) exponent — what a researcher with the paper's
//! integrator computes — registers that jump as growth whenever the reference and the perturbed
//! trajectory straddle it inside one step. [`artefact_table`] puts three numbers side by side for
//! one case (a detail point of the study):
//!
//! * the two-trajectory exponent of the paper's law at the case's step (`solver.dt`);
//! * the tangent exponent with the saltations of the jumps, its batch-means uncertainty and
//!   the law its history follows (constant rate, i.e. chaos, or ln t / t, a regular orbit);
//! * the two-trajectory exponent with the jumps blended over `contact.jump_width` = w
//!   (0.02, 0.01, 0.005 by default), each at a step that resolves its blend.
//!
//! As w shrinks, the blended law's variational dynamics approach the saltation (the blend's
//! stiffness spike s′(u)·ΔF/w integrated across the region gives the jump's kick), so a
//! blended two-trajectory exponent that falls towards the tangent one as w shrinks says the
//! paper-step exponent measured the jump, not the motion.
//!
//! All exponents start from the first sample of the steady window of one run of the case (the
//! paper's law at its own step, cut to [`ArtefactSettings::duration`]) and average over that
//! window, the case's `analysis.lyapunov_interval` and `analysis.lyapunov_perturbation` as
//! the analysis pipeline uses them.

use crate::analysis::convergence::ExponentVerdict;
use crate::case::Case;
use crate::Result;
use serde::{Deserialize, Serialize};

/// The blend widths (in Q, dimensionless) of the table by default: issue 31's.
pub const DEFAULT_WIDTHS: [f64; 3] = [0.02, 0.01, 0.005];

/// How [`artefact_table`] computes a table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArtefactSettings {
    /// Simulated time (s) of the run of the case that reaches the steady window; the case's
    /// `analysis.steady_fraction` / `steady_revolutions` place the window in it, and every
    /// exponent averages over that window.
    pub duration: f64,
    /// Blend widths w (Q, dimensionless, each > 0), in the order the table lists them.
    pub widths: Vec<f64>,
}

impl ArtefactSettings {
    /// Runs of `duration` (s), the [`DEFAULT_WIDTHS`].
    pub fn new(duration: f64) -> Self {
        ArtefactSettings {
            duration,
            widths: DEFAULT_WIDTHS.to_vec(),
        }
    }
}

/// Which law a finite-time exponent's history follows
/// ([`crate::analysis::convergence::significance`]'s two fits of the log-stretch S(t) = t·λ(t)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HistoryLaw {
    /// `S = a + λ t` fits with at most 1/[`crate::analysis::convergence::CONVERGENCE_MARGIN`]
    /// of the logarithmic law's residual: a constant rate (chaos, if positive).
    ConstantRate,
    /// `S = a + b ln t` fits at least as well: λ(t) ≈ (a + b ln t)/t, a regular orbit's
    /// linear deviation growth.
    LogOverT,
    /// Neither fit wins by the margin.
    Undecided,
}

/// One two-trajectory (Benettin) exponent of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwoTrajectoryExponent {
    /// `contact.jump_width` of the run (Q; 0 = the paper's law).
    pub jump_width: f64,
    /// The RK4 step of both trajectories (s).
    pub dt: f64,
    /// The exponent (1/s).
    pub exponent_per_s: f64,
    /// Its batch-means uncertainty (1/s), when its history is long enough to have one.
    pub uncertainty_per_s: Option<f64>,
    /// The law its history follows, when it has one.
    pub law: Option<HistoryLaw>,
}

/// The tangent exponent of the table: variational equations with the jumps' saltations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TangentExponent {
    /// The RK4 step (s): the case's `solver.dt`.
    pub dt: f64,
    /// The exponent (1/s).
    pub exponent_per_s: f64,
    /// Its batch-means uncertainty (1/s).
    pub uncertainty_per_s: f64,
    /// The law its history follows.
    pub law: HistoryLaw,
    /// Residual of the constant-rate fit `S = a + λ t`.
    pub rss_constant_rate: f64,
    /// Residual of the logarithmic fit `S = a + b ln t`.
    pub rss_log_law: f64,
    /// The convergence verdict of the analysis pipeline on it.
    pub verdict: ExponentVerdict,
}

/// Which way the blended exponents go as the width shrinks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Convergence {
    /// Each narrower width's exponent is closer to the tangent one than the wider width's.
    TowardsTangent,
    /// Each narrower width's exponent is closer to the paper-step two-trajectory one.
    TowardsPaperStep,
    /// Neither ordering holds over all widths (or fewer than two widths).
    Mixed,
}

/// The artefact table of one case: every number and the step it was computed with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArtefactTable {
    /// Simulated time of the run that reached the window (s).
    pub duration_s: f64,
    /// Start of the steady window, where every exponent starts (s).
    pub window_start_s: f64,
    /// Span of the window each exponent integrates (s).
    pub window_span_s: f64,
    /// The two-trajectory exponent of the paper's law at the case's step.
    pub paper_step: TwoTrajectoryExponent,
    /// The tangent exponent with saltations.
    pub tangent: TangentExponent,
    /// The two-trajectory exponents with the jumps blended, in [`ArtefactSettings::widths`]'
    /// order, each at a step that resolves its blend.
    pub blended: Vec<TwoTrajectoryExponent>,
    /// Which way the blended exponents go as the width shrinks.
    pub convergence: Convergence,
}

/// The artefact table of `case` (the paper's Komvopoulos–Ye law, `contact.jump_width = 0`):
/// one run of `settings.duration` to the steady window, then the exponents of the module docs
/// from its first sample over the window. Errors: the case's own (validation, a run that
/// fails), a law without jumps (`contact.law` other than `komvopoulos-ye`), a case that
/// already blends its jumps, a bad width, and an exponent that cannot be computed (too short a
/// window for the renormalisation interval, an equilibrium).
pub fn artefact_table(case: &Case, settings: &ArtefactSettings) -> Result<ArtefactTable> {
    let _ = (case, settings);
    unimplemented!("issue 31 item 2: implemented in the next commit")
}
