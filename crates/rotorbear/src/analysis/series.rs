//! The analysis of a uniformly sampled record: spectrum, sections, period test, 0–1 test,
//! section geometry and the classification from their evidence.

use super::classify::{self, ClockEvidence, Evidence};
use super::frequencies_report::{analyze_frequencies, FrequencySettings};
use super::lyapunov::LyapunovEstimate;
use super::peaks::Peaks;
use super::spectrum::{self, Spectrum};
use super::zero_one::{self, ZeroOneSettings};
use super::{alignment::AlignmentIndices, convergence, geometry, poincare, FrequencyReport};
use super::{AnalysisReport, AnalysisSettings, PeakToPeak, Section, SpectrumSummary, Window};
use crate::simulate::StoredSample;
use crate::{Error, Result};

/// Range max − min of each state component over the samples.
pub fn state_ranges(samples: &[StoredSample]) -> [f64; 4] {
    // one pass, no copies: the same min/max folds as peaks::peak_to_peak on each component
    if samples.is_empty() {
        return [f64::NAN; 4];
    }
    let (lo, hi) = samples.iter().fold(
        ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]),
        |(mut lo, mut hi), s| {
            for i in 0..4 {
                lo[i] = lo[i].min(s.state[i]);
                hi[i] = hi[i].max(s.state[i]);
            }
            (lo, hi)
        },
    );
    std::array::from_fn(|i| hi[i] - lo[i])
}

/// Analyses a uniformly sampled record of `[x, ẋ, y, ẏ]` with accelerations, given the clocks,
/// an optional precomputed Lyapunov exponent (1/s) and optional alignment indices.
pub fn analyze_series(
    samples: &[StoredSample],
    settings: &AnalysisSettings,
    lyapunov: Option<LyapunovEstimate>,
    alignment: Option<AlignmentIndices>,
) -> Result<AnalysisReport> {
    let dt = uniform_step(samples)?;
    let n = samples.len();
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let x: Vec<f64> = samples.iter().map(|s| s.state[0]).collect();
    let y: Vec<f64> = samples.iter().map(|s| s.state[2]).collect();
    let scale = state_ranges(samples);
    let relative_fluctuation = relative_fluctuation(&x, &y, scale);

    // spectrum, of the window's last `record_len(n)` samples (an FFT-friendly length)
    let record = n - spectrum::record_len(n);
    let spec = Spectrum::of(&x[record..], &y[record..], dt)?;
    let (mut lines, line_power_fraction) = spec.lines_and_power_fraction(settings.line_threshold);
    for l in &mut lines {
        spectrum::label_line(
            l,
            settings.shaft_hz,
            settings.ball_pass_hz,
            0.25 * spec.resolution_hz,
        );
    }

    // a stop request ([`crate::interrupt`]) ends the analysis between its stages
    crate::interrupt::check()?;
    let (mut sections, hyper) = sections(samples, settings);
    let clock_evidence = clock_evidence(&sections, &hyper, settings, scale);
    crate::interrupt::check()?;
    let window_s = samples[n - 1].t - samples[0].t;
    let zero_one = if settings.zero_one {
        zero_one_on_sections(&sections, &hyper, window_s)?
    } else {
        ZeroOneOutcome::default()
    };
    crate::interrupt::check()?;
    // geometry of the clock section with the most points (not needed once a section repeats)
    let periodic = clock_evidence.iter().any(|c| c.period.is_some());
    let geometry = sections
        .iter()
        .filter(|_| !periodic)
        .max_by_key(|s| s.points.len())
        .and_then(|sec| {
            let pts: Vec<[f64; 4]> = sec.points.iter().map(|p| p.state).collect();
            geometry::section_geometry(&sec.clock, &pts, scale)
        });
    crate::interrupt::check()?;
    let significance = lyapunov
        .as_ref()
        .and_then(|l| convergence::significance(&l.history, l.exponent));
    let evidence = Evidence {
        relative_fluctuation,
        clocks: clock_evidence,
        window: window_s,
        forcing_clocks: settings.clocks.len(),
        lyapunov_exponent: lyapunov.as_ref().map(|l| l.exponent),
        lyapunov_significance: significance,
        reference_period: lyapunov.as_ref().map(|_| settings.reference_period),
        lyapunov_per_period: lyapunov
            .as_ref()
            .map(|l| l.exponent * settings.reference_period),
        sali: alignment.as_ref().and_then(|a| a.sali_trend.clone()),
        gali3: alignment.as_ref().and_then(|a| a.gali3_trend.clone()),
        zero_one_k: zero_one.result.as_ref().map(|z| z.k),
        zero_one_window_needed: zero_one.window_needed,
        geometry,
        line_count: Some(lines.len()),
        line_power_fraction: Some(line_power_fraction),
        votes: Vec::new(),
        notes: zero_one.notes,
    };
    let classification = classify::decide(evidence, &settings.classify);
    let frequencies = match &settings.frequencies {
        // a window too short for the (decimated) frequency analysis leaves it out, as a
        // window too short for the 0–1 test leaves that out; the rest of the analysis stands
        Some(f) => match frequencies_of(&x, &y, dt, f, &sections, scale) {
            Ok(report) => Some(report),
            Err(Error::TooFewSamples { .. }) => None,
            Err(e) => return Err(e),
        },
        None => None,
    };
    sections.push(hyper);
    Ok(AnalysisReport {
        window: Window {
            start: samples[0].t,
            end: samples[n - 1].t,
            samples: n,
            dt,
        },
        classification,
        lyapunov,
        alignment,
        zero_one: zero_one.result,
        zero_one_clock: zero_one.clock,
        peaks: Peaks::of(&t, &x, &y),
        peak_to_peak: PeakToPeak {
            x: scale[0],
            y: scale[2],
        },
        spectrum: SpectrumSummary {
            resolution_hz: spec.resolution_hz,
            samples: n - record,
            window: "hann".into(),
            line_count: lines.len(),
            line_power_fraction,
            dominant_lines: lines.into_iter().take(20).collect(),
        },
        characteristic: None,
        envelope: None,
        frequencies,
        sections,
        spectrum_bins: spec,
    })
}

/// The fundamental-frequency analysis of the window's `x` and `y`, with the geometry of the
/// shaft section (else of the first clock's) for the section-dimension check.
fn frequencies_of(
    x: &[f64],
    y: &[f64],
    dt: f64,
    settings: &FrequencySettings,
    sections: &[Section],
    scale: [f64; 4],
) -> Result<FrequencyReport> {
    let section = sections
        .iter()
        .find(|s| s.clock == "shaft")
        .or(sections.first());
    let geometry = section.and_then(|sec| {
        let pts: Vec<[f64; 4]> = sec.points.iter().map(|p| p.state).collect();
        geometry::section_geometry(&sec.clock, &pts, scale)
    });
    analyze_frequencies(x, y, dt, settings, geometry.as_ref())
}

/// The mean sample spacing (s) of a record [`analyze_series`] can analyse: at least 16
/// samples, uniformly spaced (to 1e-6 of the spacing), every state and acceleration finite.
fn uniform_step(samples: &[StoredSample]) -> Result<f64> {
    let n = samples.len();
    if n < 16 {
        return Err(Error::WindowTooShort {
            samples: n,
            needed: 16,
        });
    }
    let dt = (samples[n - 1].t - samples[0].t) / (n - 1) as f64;
    if let Some(w) = samples
        .windows(2)
        .find(|w| ((w[1].t - w[0].t) - dt).abs() > 1e-6 * dt)
    {
        return Err(Error::NonUniformSamples {
            time: w[0].t,
            step: w[1].t - w[0].t,
            mean_step: dt,
        });
    }
    if let Some(s) = samples.iter().find(|s| {
        !(s.state.iter().all(|v| v.is_finite()) && s.acceleration.iter().all(|v| v.is_finite()))
    }) {
        return Err(Error::NonFiniteSample { time: s.t });
    }
    Ok(dt)
}

/// The larger of x's and y's range over |mean| + range (0 for a constant component).
fn relative_fluctuation(x: &[f64], y: &[f64], scale: [f64; 4]) -> f64 {
    let n = x.len();
    [(0usize, x), (2, y)]
        .iter()
        .map(|(i, v)| {
            let mean = v.iter().sum::<f64>() / n as f64;
            let r = scale[*i];
            if r == 0.0 {
                0.0
            } else {
                r / (mean.abs() + r)
            }
        })
        .fold(0.0_f64, f64::max)
}

/// The stroboscopic section of each clock, and the hyperplane section ẋ = 0 (ẍ < 0).
fn sections(samples: &[StoredSample], settings: &AnalysisSettings) -> (Vec<Section>, Section) {
    let sections = settings
        .clocks
        .iter()
        .map(|c| Section {
            clock: c.name.clone(),
            points: poincare::stroboscopic(samples, c.period),
        })
        .collect();
    let hyper = Section {
        clock: "section-vx0".into(),
        points: poincare::hyperplane(samples, 1, true),
    };
    (sections, hyper)
}

/// The period test of each clock's section, conditioned on the phase of the other clock when
/// there is one; for an autonomous record (no clocks), of the hyperplane section.
fn clock_evidence(
    sections: &[Section],
    hyper: &Section,
    settings: &AnalysisSettings,
    scale: [f64; 4],
) -> Vec<ClockEvidence> {
    let mut clock_evidence = Vec::new();
    for (i, sec) in sections.iter().enumerate() {
        let pts: Vec<[f64; 4]> = sec.points.iter().map(|p| p.state).collect();
        let other = settings
            .clocks
            .iter()
            .enumerate()
            .find(|(j, _)| *j != i)
            .map(|(_, c)| c);
        let phases: Option<Vec<f64>> = other.map(|c| {
            sec.points
                .iter()
                .map(|p| (p.t / c.period).rem_euclid(1.0))
                .collect()
        });
        let test = poincare::period_test(
            &pts,
            phases.as_deref(),
            scale,
            settings.period_tolerance,
            settings.max_period,
        );
        clock_evidence.push(ClockEvidence {
            clock: sec.clock.clone(),
            period_s: settings.clocks[i].period,
            points: pts.len(),
            clusters: poincare::cluster_count(&pts, scale, settings.period_tolerance),
            period: test.period,
            conditioned_on: other.map(|c| c.name.clone()),
            harmonics: test.harmonics,
            residuals: test.residuals,
        });
    }
    if settings.clocks.is_empty() {
        // autonomous: the hyperplane section carries the period test
        let pts: Vec<[f64; 4]> = hyper.points.iter().map(|p| p.state).collect();
        let test = poincare::period_test(
            &pts,
            None,
            scale,
            settings.period_tolerance,
            settings.max_period,
        );
        clock_evidence.push(ClockEvidence {
            clock: hyper.clock.clone(),
            period_s: 0.0,
            points: pts.len(),
            clusters: poincare::cluster_count(&pts, scale, settings.period_tolerance),
            period: test.period,
            conditioned_on: None,
            harmonics: 0,
            residuals: test.residuals,
        });
    }
    clock_evidence
}

/// What [`zero_one_on_sections`] found.
#[derive(Default)]
struct ZeroOneOutcome {
    /// The test's result, when a section had enough points.
    result: Option<zero_one::ZeroOne>,
    /// The section it ran on.
    clock: Option<String>,
    /// When no section had enough points: the steady window (s) the densest would need.
    window_needed: Option<f64>,
    /// Why the test did not run.
    notes: Vec<String>,
}

/// The 0–1 test on strobe samples (the oversampling guard): on the first section with
/// [`MIN_ZERO_ONE_POINTS`] points, else a note of what each gives over the `window_s` (s).
fn zero_one_on_sections(
    sections: &[Section],
    hyper: &Section,
    window_s: f64,
) -> Result<ZeroOneOutcome> {
    let mut outcome = ZeroOneOutcome::default();
    let candidates = sections.iter().chain(std::iter::once(hyper));
    match candidates
        .clone()
        .find(|s| s.points.len() >= MIN_ZERO_ONE_POINTS)
    {
        Some(sec) => {
            let phi: Vec<f64> = sec.points.iter().map(|p| p.state[0]).collect();
            outcome.result = Some(zero_one::zero_one_test(&phi, ZeroOneSettings::default())?);
            outcome.clock = Some(sec.clock.clone());
        }
        None => {
            let densest = candidates
                .clone()
                .map(|s| s.points.len())
                .max()
                .unwrap_or(0);
            let needed =
                (densest > 0).then(|| window_s * MIN_ZERO_ONE_POINTS as f64 / densest as f64);
            outcome.window_needed = needed;
            outcome.notes.push(format!(
                "0–1 test not run: it needs {MIN_ZERO_ONE_POINTS} section points and the window gives {}{}",
                candidates
                    .map(|s| format!("{} {}", s.clock, s.points.len()))
                    .collect::<Vec<_>>()
                    .join(", "),
                needed
                    .map(|w| format!("; a steady window of {w:.2} s would"))
                    .unwrap_or_default()
            ));
        }
    }
    Ok(outcome)
}

/// Fewest section points the 0–1 test is run on (Gottwald & Melbourne 2009 use ≥ 1000).
pub const MIN_ZERO_ONE_POINTS: usize = 1000;
