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

use crate::analysis::convergence::{self, ExponentVerdict, CONVERGENCE_MARGIN};
use crate::analysis::lyapunov::{self, LyapunovEstimate, RotorLyapunovSettings};
use crate::analysis::{rotor_alignment_indices, state_ranges, window_start};
use crate::case::{Case, ContactLawKind, SolverMethod};
use crate::contact::{JUMPS, MAX_JUMP_WIDTH};
use crate::simulate::{self, Observer, Recorder, Sample, StoredSample};
use crate::{Error, Result};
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
    /// Every blended exponent lies within [`AGREEMENT_SIGMAS`] combined uncertainties of the
    /// tangent one, and the paper-step exponent does not: once the blend is resolved, the
    /// artefact is gone at every width.
    AtTangent,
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

/// Combined standard errors within which two exponents count as agreeing ([`Convergence`]).
pub const AGREEMENT_SIGMAS: f64 = 2.0;

/// Steps per blend crossing the blended runs aim at, at the fastest crossing of the widest
/// region seen in the paper-law run: twice what the rule of `contact.jump_width` demands (two
/// steps per crossing, at most w/2 in Q per step).
pub const STEPS_PER_CROSSING: f64 = 4.0;

/// Times a blended run is retried at half the step when its trajectory crosses a region
/// faster than the paper-law run did (the rule's error); then the error is returned.
const RETRIES: usize = 3;

/// The artefact table of `case` (the paper's Komvopoulos–Ye law, `contact.jump_width = 0`):
/// one run of `settings.duration` to the steady window, then the exponents of the module docs
/// from its first sample over the window. Each blended run takes the RK4 step `solver.dt / n`,
/// n the smallest whole number that gives [`STEPS_PER_CROSSING`] steps across the region at
/// the fastest crossing of Q_j the paper-law run made (halved again, up to three times, where
/// the blended trajectory crosses faster and breaks the rule of `contact.jump_width`).
///
/// Errors: the case's own (validation, a run that fails), a law without jumps (`contact.law`
/// other than `komvopoulos-ye`), a case that already blends its jumps, a width outside
/// (0, [`MAX_JUMP_WIDTH`]), a duration that is not positive, and an exponent that cannot be
/// computed (too short a window for the renormalisation interval, an equilibrium).
pub fn artefact_table(case: &Case, settings: &ArtefactSettings) -> Result<ArtefactTable> {
    check_inputs(case, settings)?;
    let mut run_case = case.clone();
    run_case.simulation.duration = settings.duration;
    run_case.validate()?;
    let widest = settings.widths.iter().cloned().fold(0.0, f64::max);
    let (samples, fastest) = window_run(&run_case, 0.5 * widest)?;
    if samples.len() < 2 {
        return Err(Error::WindowTooShort {
            samples: samples.len(),
            needed: 2,
        });
    }
    let s0 = samples[0];
    let span = samples[samples.len() - 1].t - s0.t;
    let scale = state_ranges(&samples);
    let dt = case.solver.dt;
    let lyap = RotorLyapunovSettings {
        duration: span,
        interval: case.analysis.lyapunov_interval,
        perturbation: case.analysis.lyapunov_perturbation,
        transient_fraction: 0.1,
    };
    let on_grid = case.solver.method == SolverMethod::Rk4;
    let states: Vec<[f64; 4]> = samples.iter().map(|s| s.state).collect();
    let paper = lyapunov::rotor_largest_exponent(
        &run_case,
        s0.state,
        s0.t,
        scale,
        lyap,
        on_grid.then_some(states.as_slice()),
    )?;
    drop(states);
    let indices = rotor_alignment_indices(&run_case, s0.state, s0.t, scale, span)?;
    let tangent = tangent_exponent(&indices.lyapunov, dt)?;
    let mut blended = Vec::with_capacity(settings.widths.len());
    for &w in &settings.widths {
        let mut n = ((fastest * STEPS_PER_CROSSING / w).ceil()).max(1.0) as u64;
        let mut tries = 0;
        let estimate = loop {
            let mut c = run_case.clone();
            c.contact.jump_width = w;
            c.solver.method = SolverMethod::Rk4;
            c.solver.dt = dt / n as f64;
            match lyapunov::rotor_largest_exponent(&c, s0.state, s0.t, scale, lyap, None) {
                Err(Error::InvalidCase { ref field, .. })
                    if field == "contact.jump_width" && tries < RETRIES =>
                {
                    tries += 1;
                    n *= 2;
                }
                other => break other?,
            }
        };
        blended.push(two_trajectory(&estimate, w, dt / n as f64));
    }
    let paper_step = two_trajectory(&paper, 0.0, dt);
    let convergence = convergence_of(&blended, &paper_step, &tangent);
    Ok(ArtefactTable {
        duration_s: settings.duration,
        window_start_s: s0.t,
        window_span_s: span,
        paper_step,
        tangent,
        blended,
        convergence,
    })
}

/// The rules of [`artefact_table`]'s inputs.
fn check_inputs(case: &Case, settings: &ArtefactSettings) -> Result<()> {
    if case.contact.law != ContactLawKind::KomvopoulosYe {
        return Err(Error::invalid(
            "contact.law",
            case.contact.law.key(),
            "the force-jump artefact table measures the jumps of \"komvopoulos-ye\"; other laws have none to blend",
        ));
    }
    if case.contact.jump_width != 0.0 {
        return Err(Error::invalid(
            "contact.jump_width",
            case.contact.jump_width,
            "the artefact table compares the paper's law (0) with blended ones: give it the case with 0",
        ));
    }
    if !(settings.duration > 0.0 && settings.duration.is_finite()) {
        return Err(Error::invalid(
            "duration",
            settings.duration,
            "the artefact run's simulated time must be a finite number > 0 (s)",
        ));
    }
    match settings
        .widths
        .iter()
        .find(|w| !(**w > 0.0 && **w < MAX_JUMP_WIDTH))
    {
        Some(w) => Err(Error::invalid(
            "widths",
            w,
            format!("each blend width must lie in (0, {MAX_JUMP_WIDTH:.4}) (contact.jump_width)"),
        )),
        None => Ok(()),
    }
}

/// The steady-window samples of a run of `case` and the largest change of a ball's Q over one
/// sample step of the window among the steps that meet |Q − Q_j| ≤ `margin` (0 when none
/// does).
fn window_run(case: &Case, margin: f64) -> Result<(Vec<StoredSample>, f64)> {
    struct Crossings {
        recorder: Recorder,
        last: Vec<f64>,
        margin: f64,
        fastest: f64,
    }
    impl Observer for Crossings {
        fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
            self.recorder.observe(s)?;
            if s.time < self.recorder.start {
                return Ok(());
            }
            if self.last.len() != s.balls.len() {
                self.last = vec![f64::NAN; s.balls.len()];
            }
            for (last, ball) in self.last.iter_mut().zip(s.balls) {
                let from = std::mem::replace(last, ball.q);
                let (lo, hi) = (from.min(ball.q), from.max(ball.q));
                if JUMPS
                    .iter()
                    .any(|qj| hi >= qj - self.margin && lo <= qj + self.margin)
                {
                    self.fastest = self.fastest.max(hi - lo);
                }
            }
            Ok(())
        }
    }
    let start = window_start(case);
    let mut watch = Crossings {
        recorder: Recorder::for_run(case, start, 1),
        last: Vec::new(),
        margin,
        fastest: 0.0,
    };
    simulate::run(case, &mut watch)?;
    Ok((watch.recorder.samples, watch.fastest))
}

/// The law a history's two fits give ([`convergence::significance`]).
fn history_law(s: &convergence::ExponentSignificance) -> HistoryLaw {
    if s.rss_constant_rate * CONVERGENCE_MARGIN <= s.rss_log_law {
        HistoryLaw::ConstantRate
    } else if s.rss_log_law <= s.rss_constant_rate {
        HistoryLaw::LogOverT
    } else {
        HistoryLaw::Undecided
    }
}

/// A row of the table from a two-trajectory estimate.
fn two_trajectory(e: &LyapunovEstimate, jump_width: f64, dt: f64) -> TwoTrajectoryExponent {
    let sig = convergence::significance(&e.history, e.exponent);
    TwoTrajectoryExponent {
        jump_width,
        dt,
        exponent_per_s: e.exponent,
        uncertainty_per_s: sig.as_ref().map(|s| s.uncertainty),
        law: sig.as_ref().map(history_law),
    }
}

/// The tangent row from the alignment run's exponent.
fn tangent_exponent(e: &LyapunovEstimate, dt: f64) -> Result<TangentExponent> {
    let sig = convergence::significance(&e.history, e.exponent).ok_or(Error::TooFewSamples {
        analysis: "the tangent exponent's significance",
        samples: e.history.len(),
        needed: 2 * convergence::BATCHES,
    })?;
    Ok(TangentExponent {
        dt,
        exponent_per_s: e.exponent,
        uncertainty_per_s: sig.uncertainty,
        law: history_law(&sig),
        rss_constant_rate: sig.rss_constant_rate,
        rss_log_law: sig.rss_log_law,
        verdict: sig.verdict,
    })
}

/// Which way the blended exponents go as the width shrinks ([`Convergence`]).
fn convergence_of(
    blended: &[TwoTrajectoryExponent],
    paper: &TwoTrajectoryExponent,
    tangent: &TangentExponent,
) -> Convergence {
    let agrees = |e: f64, u: Option<f64>| {
        let sigma = (u.unwrap_or(f64::INFINITY).powi(2) + tangent.uncertainty_per_s.powi(2)).sqrt();
        (e - tangent.exponent_per_s).abs() <= AGREEMENT_SIGMAS * sigma
    };
    if !blended.is_empty()
        && blended
            .iter()
            .all(|b| agrees(b.exponent_per_s, b.uncertainty_per_s))
        && !agrees(paper.exponent_per_s, paper.uncertainty_per_s)
    {
        return Convergence::AtTangent;
    }
    let mut rows: Vec<&TwoTrajectoryExponent> = blended.iter().collect();
    rows.sort_by(|a, b| b.jump_width.total_cmp(&a.jump_width));
    if rows.len() < 2 {
        return Convergence::Mixed;
    }
    let closer = |target: f64| {
        rows.windows(2)
            .all(|p| (p[1].exponent_per_s - target).abs() < (p[0].exponent_per_s - target).abs())
    };
    if closer(tangent.exponent_per_s) {
        Convergence::TowardsTangent
    } else if closer(paper.exponent_per_s) {
        Convergence::TowardsPaperStep
    } else {
        Convergence::Mixed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(w: f64, e: f64, u: f64) -> TwoTrajectoryExponent {
        TwoTrajectoryExponent {
            jump_width: w,
            dt: 1e-5,
            exponent_per_s: e,
            uncertainty_per_s: Some(u),
            law: None,
        }
    }

    fn tangent(e: f64, u: f64) -> TangentExponent {
        TangentExponent {
            dt: 1e-5,
            exponent_per_s: e,
            uncertainty_per_s: u,
            law: HistoryLaw::Undecided,
            rss_constant_rate: 1.0,
            rss_log_law: 1.0,
            verdict: ExponentVerdict::Inconclusive,
        }
    }

    #[test]
    fn the_convergence_says_which_way_the_blended_exponents_go() {
        let (paper, t) = (row(0.0, 20.0, 0.8), tangent(3.0, 0.8));
        let at = [
            row(0.02, 2.4, 1.4),
            row(0.01, 2.8, 1.3),
            row(0.005, 2.6, 1.2),
        ];
        assert_eq!(convergence_of(&at, &paper, &t), Convergence::AtTangent);
        // listed in any order, sorted by width
        let towards = [
            row(0.005, 6.0, 0.1),
            row(0.02, 15.0, 0.1),
            row(0.01, 9.0, 0.1),
        ];
        assert_eq!(
            convergence_of(&towards, &paper, &t),
            Convergence::TowardsTangent
        );
        let away = [
            row(0.02, 6.0, 0.1),
            row(0.01, 9.0, 0.1),
            row(0.005, 15.0, 0.1),
        ];
        assert_eq!(
            convergence_of(&away, &paper, &t),
            Convergence::TowardsPaperStep
        );
        let mixed = [
            row(0.02, 6.0, 0.1),
            row(0.01, 15.0, 0.1),
            row(0.005, 9.0, 0.1),
        ];
        assert_eq!(convergence_of(&mixed, &paper, &t), Convergence::Mixed);
        // a paper-step exponent that agrees with the tangent one leaves no artefact to see
        let no_artefact = row(0.0, 3.5, 0.8);
        assert_ne!(
            convergence_of(&at, &no_artefact, &t),
            Convergence::AtTangent
        );
    }

    #[test]
    fn at_1_55_kg_the_resolved_blend_gives_the_tangent_exponent() {
        // issue 31: at 1.55 kg undamped the paper-step two-trajectory exponent is ≈ 20 1/s and
        // the tangent one ≈ 1; a 1 s run (0.5 s window) keeps the contrast (release: 0.24 s)
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", "1.55").unwrap();
        let settings = ArtefactSettings {
            duration: 1.0,
            widths: vec![0.02, 0.005],
        };
        let t = artefact_table(&case, &settings).unwrap();
        let (paper, tangent) = (&t.paper_step, &t.tangent);
        eprintln!("{}", serde_json::to_string(&t).unwrap());
        assert_eq!(paper.dt, case.solver.dt);
        assert!(
            paper.exponent_per_s > 15.0,
            "paper step {}",
            paper.exponent_per_s
        );
        let gap = paper.exponent_per_s - tangent.exponent_per_s;
        assert!(
            gap > 3.0 * tangent.uncertainty_per_s,
            "{gap} vs ± {}",
            tangent.uncertainty_per_s
        );
        for b in &t.blended {
            assert!(b.dt < case.solver.dt, "w {}: step {}", b.jump_width, b.dt);
            let off = (b.exponent_per_s - tangent.exponent_per_s).abs();
            assert!(
                off < gap / 4.0,
                "w {}: {} vs tangent {}",
                b.jump_width,
                b.exponent_per_s,
                tangent.exponent_per_s
            );
        }
        assert_eq!(t.convergence, Convergence::AtTangent);
        assert!((t.window_start_s - 0.5).abs() < 1e-9 && (t.window_span_s - 0.5).abs() < 1e-9);
    }

    #[test]
    fn the_inputs_are_refused_naming_what_breaks_which_rule() {
        let paper = Case::builtin("paper-6804").unwrap();
        let field = |c: &Case, s: &ArtefactSettings| match check_inputs(c, s) {
            Err(Error::InvalidCase { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let ok = ArtefactSettings::new(2.0);
        check_inputs(&paper, &ok).unwrap();
        let mut hertz = paper.clone();
        hertz.set("contact.law", "hertz").unwrap();
        assert_eq!(field(&hertz, &ok), "contact.law");
        let mut blended = paper.clone();
        blended.set("contact.jump_width", "0.01").unwrap();
        assert_eq!(field(&blended, &ok), "contact.jump_width");
        assert_eq!(field(&paper, &ArtefactSettings::new(0.0)), "duration");
        for w in [0.0, -0.01, 3.0, f64::NAN] {
            let s = ArtefactSettings {
                duration: 2.0,
                widths: vec![0.01, w],
            };
            assert_eq!(field(&paper, &s), "widths");
        }
    }
}
