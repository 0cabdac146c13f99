//! Automatic motion classification with its evidence.
//!
//! The source paper (Section 3) tells period-n, quasi-periodic and chaotic motion apart by eye
//! from Poincaré maps and spectra. [`decide`] makes the same call from numbers, in this order:
//!
//! 1. **equilibrium** — the state's fluctuation is at round-off level relative to its size;
//! 2. **period-n** — the first clock whose stroboscopic section passes the period-n test
//!    ([`super::poincare::period_test`], tolerance relative to the attractor size);
//! 3. **chaotic** — the largest Lyapunov exponent per reference period exceeds its threshold,
//!    and (when available) the 0–1 test agrees (K > 0.5); when the two disagree the exponent,
//!    computed on the model itself, decides and a note says so;
//! 4. **quasi-periodic** — otherwise: no finite set of section points, no positive exponent.
//!
//! Every quantity used is kept in [`Evidence`], so a user can see why.

use serde::{Deserialize, Serialize};

/// Kind of motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Motion {
    /// A fixed point.
    #[serde(rename = "equilibrium")]
    Equilibrium,
    /// Period-n on a clock (n in [`Classification::period`]).
    #[serde(rename = "period-n")]
    Periodic,
    /// Quasi-periodic: a torus, a closed curve on the section.
    #[serde(rename = "quasi-periodic")]
    QuasiPeriodic,
    /// Chaotic: positive largest exponent.
    #[serde(rename = "chaotic")]
    Chaotic,
}

/// What one section says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClockEvidence {
    /// `shaft`, `ball-pass`, `forcing`, `iterate` or `section-vx0`.
    pub clock: String,
    /// Clock period (s), or 0 for a hyperplane section or map iterates.
    pub period_s: f64,
    /// Section points.
    pub points: usize,
    /// Clusters of points (leader clustering at the period tolerance, no conditioning).
    pub clusters: usize,
    /// Period n found on this clock, if any.
    pub period: Option<u32>,
    /// The other clock whose phase the test conditioned on, if any.
    pub conditioned_on: Option<String>,
    /// Fourier harmonics of that phase used (n = 1).
    pub harmonics: usize,
    /// Relative residual of the period test for n = 1, 2, …
    pub residuals: Vec<f64>,
}

/// Everything the classification looked at.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// Largest fluctuation range of a displacement over (|mean| + range): 0 at an equilibrium.
    pub relative_fluctuation: f64,
    /// Per-clock section results, primary clock first.
    pub clocks: Vec<ClockEvidence>,
    /// Largest Lyapunov exponent (1/s, or per iteration for maps).
    pub lyapunov_exponent: Option<f64>,
    /// Reference period (s, or 1 iteration) the exponent is compared in.
    pub reference_period: Option<f64>,
    /// Exponent × reference period (growth per forcing period).
    pub lyapunov_per_period: Option<f64>,
    /// 0–1 test K.
    pub zero_one_k: Option<f64>,
    /// Spectral lines above the line threshold.
    pub line_count: Option<usize>,
    /// Share of the AC power near the lines.
    pub line_power_fraction: Option<f64>,
    /// Plain-language notes on the decision.
    pub notes: Vec<String>,
}

/// Thresholds of [`decide`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifySettings {
    /// Relative fluctuation at or below which the motion is an equilibrium.
    pub equilibrium_tolerance: f64,
    /// Exponent per reference period above which the motion is chaotic.
    pub lyapunov_threshold: f64,
    /// K above which the 0–1 test calls the motion chaotic.
    pub zero_one_threshold: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        ClassifySettings {
            equilibrium_tolerance: 1e-9,
            lyapunov_threshold: 0.02,
            zero_one_threshold: 0.5,
        }
    }
}

/// The verdict and its evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    /// Kind of motion.
    pub motion: Motion,
    /// n for period-n.
    pub period: Option<u32>,
    /// The clock n refers to.
    pub period_clock: Option<String>,
    /// `equilibrium`, `period-3`, `quasi-periodic` or `chaotic`.
    pub label: String,
    /// Why.
    pub evidence: Evidence,
}

/// Classifies from the evidence (see the module docs for the rules).
pub fn decide(mut evidence: Evidence, settings: &ClassifySettings) -> Classification {
    let lyap_positive = evidence
        .lyapunov_per_period
        .map(|l| l > settings.lyapunov_threshold);
    let k_chaotic = evidence.zero_one_k.map(|k| k > settings.zero_one_threshold);
    let verdict = |motion, period: Option<u32>, clock: Option<String>, evidence| Classification {
        motion,
        period,
        period_clock: clock,
        label: match motion {
            Motion::Equilibrium => "equilibrium".into(),
            Motion::Periodic => format!("period-{}", period.unwrap_or(0)),
            Motion::QuasiPeriodic => "quasi-periodic".into(),
            Motion::Chaotic => "chaotic".into(),
        },
        evidence,
    };
    if evidence.relative_fluctuation <= settings.equilibrium_tolerance {
        evidence
            .notes
            .push("the state does not fluctuate beyond round-off: equilibrium".into());
        return verdict(Motion::Equilibrium, None, None, evidence);
    }
    if let Some(c) = evidence.clocks.iter().find(|c| c.period.is_some()).cloned() {
        let n = c.period.expect("found");
        evidence.notes.push(format!(
            "the {} section repeats every {n} point(s) within the tolerance{}",
            c.clock,
            c.conditioned_on
                .as_ref()
                .map(|o| format!(" (as a function of the {o} phase)"))
                .unwrap_or_default()
        ));
        if lyap_positive == Some(true) {
            evidence.notes.push(
                "the Lyapunov exponent is above its threshold although the section is periodic: check its convergence history".into(),
            );
        }
        return verdict(Motion::Periodic, Some(n), Some(c.clock), evidence);
    }
    evidence
        .notes
        .push("no section repeats within the tolerance: not period-n".into());
    let chaotic = match (lyap_positive, k_chaotic) {
        (Some(l), Some(k)) => {
            if l != k {
                evidence.notes.push(format!(
                    "the Lyapunov exponent ({}) and the 0–1 test ({}) disagree; the exponent decides",
                    if l { "positive" } else { "not positive" },
                    if k { "chaotic" } else { "regular" }
                ));
            }
            l
        }
        (Some(l), None) => l,
        (None, Some(k)) => k,
        (None, None) => {
            let broadband = evidence.line_power_fraction.is_some_and(|f| f < 0.9);
            evidence.notes.push(
                "neither a Lyapunov exponent nor a 0–1 test is available: decided by the share of spectral power in lines (weak evidence)".into(),
            );
            broadband
        }
    };
    if chaotic {
        verdict(Motion::Chaotic, None, None, evidence)
    } else {
        verdict(Motion::QuasiPeriodic, None, None, evidence)
    }
}

/// Classifies an orbit of a map (its iterates, transient already dropped): the period test on
/// the iterates themselves (tolerance relative to the orbit's range per component), the 0–1
/// test on component 0 (when there are ≥ 100 iterates), and the given exponent per
/// iteration. For maps the reference period is one iteration.
pub fn classify_map_orbit<const D: usize>(
    orbit: &[[f64; D]],
    exponent: Option<f64>,
    period_tolerance: f64,
    max_period: u32,
    settings: &ClassifySettings,
) -> crate::Result<Classification> {
    let mut scale = [0.0; D];
    let mut fluct = 0.0_f64;
    for (i, s) in scale.iter_mut().enumerate() {
        let v: Vec<f64> = orbit.iter().map(|p| p[i]).collect();
        *s = super::peaks::peak_to_peak(&v);
        let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
        if *s > 0.0 {
            fluct = fluct.max(*s / (mean.abs() + *s));
        }
    }
    let test = super::poincare::period_test(orbit, None, scale, period_tolerance, max_period);
    let k = if orbit.len() >= super::MIN_ZERO_ONE_POINTS {
        let phi: Vec<f64> = orbit.iter().map(|p| p[0]).collect();
        Some(super::zero_one::zero_one_test(&phi, Default::default())?.k)
    } else {
        None
    };
    let evidence = Evidence {
        relative_fluctuation: fluct,
        clocks: vec![ClockEvidence {
            clock: "iterate".into(),
            period_s: 0.0,
            points: orbit.len(),
            clusters: super::poincare::cluster_count(orbit, scale, period_tolerance),
            period: test.period,
            conditioned_on: None,
            harmonics: 0,
            residuals: test.residuals,
        }],
        lyapunov_exponent: exponent,
        reference_period: exponent.map(|_| 1.0),
        lyapunov_per_period: exponent,
        zero_one_k: k,
        line_count: None,
        line_power_fraction: None,
        notes: Vec::new(),
    };
    Ok(decide(evidence, settings))
}
