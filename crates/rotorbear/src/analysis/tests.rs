//! Validation of the analyses against answers that did not come from this code.

use super::classify::{classify_map_orbit, ClassifySettings, Motion};
use super::lyapunov::{
    benettin_flow, benettin_map, tangent_flow, tangent_map, RenormalisationSchedule,
};
use super::spectrum::Spectrum;
use super::zero_one::{zero_one_test, ZeroOneSettings};
use super::*;
use crate::case::Case;
use crate::simulate::{run, Recorder, StoredSample};
use crate::solver::{Integrator, Rk4, Sampler};
use crate::test_problems::{paper_6804_with, Henon, LinearOscillator, Logistic, Lorenz, TwoTone};

fn within(value: f64, reference: f64, rel: f64) -> bool {
    (value - reference).abs() <= rel * reference.abs()
}

/// Fails unless `value` is within `rel` of `reference`.
#[track_caller]
fn assert_within(value: f64, reference: f64, rel: f64) {
    assert!(
        within(value, reference, rel),
        "{value} is not within {rel} of {reference}"
    );
}

#[test]
fn lorenz_largest_exponent_benettin_and_tangent() {
    let s = RenormalisationSchedule {
        step: 0.005,
        steps_per_renormalisation: 20,
        transient_renormalisations: 100,
        renormalisations: 20_000, // 2000 time units
    };
    let sys = Lorenz::classical();
    let b = benettin_flow(&sys, 0.0, [1.0, 1.0, 20.0], [1.0; 3], 1e-8, s).unwrap();
    let t = tangent_flow(&sys, 0.0, [1.0, 1.0, 20.0], s).unwrap();
    eprintln!("Lorenz: Benettin {} tangent {}", b.exponent, t.exponent);
    assert_within(b.exponent, Lorenz::LARGEST_LYAPUNOV, 0.03);
    assert_within(t.exponent, Lorenz::LARGEST_LYAPUNOV, 0.03);
    assert!(b.history.len() <= 202 && b.history.last().unwrap().1 == b.exponent);
}

#[test]
fn henon_largest_exponent() {
    let h = Henon::classical();
    let b = benettin_map(|p| h.map(p), [0.1, 0.1], [1.0, 1.0], 1e-9, 1000, 200_000).unwrap();
    let t = tangent_map(|p| h.map(p), |p| h.jacobian(p), [0.1, 0.1], 1000, 200_000).unwrap();
    eprintln!("Hénon: Benettin {} tangent {}", b.exponent, t.exponent);
    assert_within(b.exponent, Henon::LARGEST_LYAPUNOV, 0.03);
    assert_within(t.exponent, Henon::LARGEST_LYAPUNOV, 0.03);
}

fn logistic_orbit(r: f64, n: usize) -> Vec<[f64; 1]> {
    let m = Logistic { r };
    let mut x = 0.3141;
    for _ in 0..10_000 {
        x = m.map(x);
    }
    (0..n)
        .map(|_| {
            x = m.map(x);
            [x]
        })
        .collect()
}

fn logistic_exponent(r: f64) -> super::lyapunov::LyapunovEstimate {
    let m = Logistic { r };
    benettin_map(|p| [m.map(p[0])], [0.3141], [1.0], 1e-10, 10_000, 200_000).unwrap()
}

#[test]
fn logistic_map_periods_chaos_and_zero_one() {
    let settings = ClassifySettings::default();
    for (r, motion, period) in [
        (3.2, Motion::Periodic, Some(2)),
        (3.5, Motion::Periodic, Some(4)),
        (4.0, Motion::Chaotic, None),
    ] {
        let orbit = logistic_orbit(r, 2000);
        let l = logistic_exponent(r);
        let c = classify_map_orbit(&orbit, Some(&l), None, 1e-3, 12, &settings).unwrap();
        eprintln!(
            "logistic r = {r}: {} λ = {} K = {:?}",
            c.label, l.exponent, c.evidence.zero_one_k
        );
        assert_eq!((c.motion, c.period), (motion, period), "r = {r}: {c:?}");
    }
    let l4 = logistic_exponent(4.0).exponent;
    assert!(within(l4, Logistic::LARGEST_LYAPUNOV_AT_4, 0.03), "{l4}");
    let phi = |r| -> Vec<f64> { logistic_orbit(r, 2000).iter().map(|p| p[0]).collect() };
    let k4 = zero_one_test(&phi(4.0), ZeroOneSettings::default())
        .unwrap()
        .k;
    let k35 = zero_one_test(&phi(3.5), ZeroOneSettings::default())
        .unwrap()
        .k;
    eprintln!("0–1 test: K(4) = {k4}, K(3.5) = {k35}");
    assert!(k4 > 0.9, "{k4}");
    assert!(k35 < 0.1, "{k35}");
}

/// Integrates the oscillator with RK4 and keeps `[x, ẋ, 0, 0]` samples from `t_start`.
fn oscillator_samples(
    osc: LinearOscillator,
    dt: f64,
    t_start: f64,
    t_end: f64,
) -> Vec<StoredSample> {
    let mut out = Vec::new();
    let mut osc = osc;
    {
        let mut sampler = Sampler::new(
            0.0,
            dt,
            |_: &LinearOscillator, _i: u64, t: f64, y: &[f64; 2], f: &[f64; 2]| {
                if t >= t_start - 1e-9 * dt {
                    out.push(StoredSample {
                        t,
                        state: [y[0], y[1], 0.0, 0.0],
                        acceleration: [f[1], 0.0],
                        elastoplastic_balls: 0,
                    });
                }
                Ok(())
            },
        );
        Rk4::new(dt)
            .integrate(&mut osc, 0.0, [0.0, 0.0], t_end, &mut sampler)
            .unwrap();
    }
    out
}

fn forcing_settings(period: f64) -> AnalysisSettings {
    AnalysisSettings {
        clocks: vec![Clock {
            name: "forcing".into(),
            period,
        }],
        shaft_hz: 1.0 / period,
        ball_pass_hz: 0.0,
        reference_period: period,
        period_tolerance: 1e-3,
        max_period: 12,
        line_threshold: 1e-3,
        zero_one: true,
        classify: ClassifySettings::default(),
        frequencies: None,
    }
}

/// A 5 Hz oscillator (ζ = 0.05) forced at 3.7 Hz, and the forcing's angular frequency.
fn oscillator_at_3_7_hz() -> (LinearOscillator, f64) {
    let w = 2.0 * std::f64::consts::PI * 3.7;
    let osc = LinearOscillator {
        natural_frequency: 2.0 * std::f64::consts::PI * 5.0,
        damping_ratio: 0.05,
        forcing: 40.0,
        forcing_frequency: w,
    };
    (osc, w)
}

#[test]
fn linear_oscillator_strobe_fixed_point_and_spectrum_amplitude() {
    let (osc, w) = oscillator_at_3_7_hz();
    let samples = oscillator_samples(osc, 1e-3, 20.0, 60.0);
    let period = 2.0 * std::f64::consts::PI / w;
    let r = analyze_series(&samples, &forcing_settings(period), None, None).unwrap();
    // 40 001 = 13·17·181 samples: the spectrum is that of the last 40 000 = 2⁶·5⁴, 0.025 Hz bins
    assert_eq!((r.window.samples, r.spectrum.samples), (40_001, 40_000));
    assert!(within(
        r.spectrum.resolution_hz,
        1.0 / (40_000.0 * 1e-3),
        1e-12
    ));
    let last: Vec<&StoredSample> = samples[1..].iter().collect();
    let (x, y): (Vec<f64>, Vec<f64>) = last.iter().map(|s| (s.state[0], s.state[2])).unzip();
    let dt = (samples[40_000].t - samples[0].t) / 40_000.0;
    assert_eq!(r.spectrum_bins, Spectrum::of(&x, &y, dt).unwrap());
    let (amp, _) = osc.steady_amplitude_phase();
    let strobe = &r.sections[0];
    assert_eq!(r.classification.evidence.clocks[0].clusters, 1);
    assert_eq!(
        (r.classification.motion, r.classification.period),
        (Motion::Periodic, Some(1))
    );
    let mut worst = 0.0_f64;
    for p in &strobe.points {
        let exact = osc.steady_state(p.t);
        worst = worst
            .max((p.state[0] - exact[0]).abs() / amp)
            .max((p.state[1] - exact[1]).abs() / (amp * w));
    }
    let line = &r.spectrum.dominant_lines[0];
    eprintln!(
        "oscillator: {} strobe points, worst relative deviation {worst:e}; line {} Hz amplitude {} vs {amp} ({:+e})",
        strobe.points.len(),
        line.frequency_hz,
        line.amplitude_x,
        line.amplitude_x / amp - 1.0
    );
    assert!(worst < 1e-6, "{worst}");
    assert!(within(line.amplitude_x, amp, 0.01), "{line:?} vs {amp}");
    assert_eq!(line.label, "1X");
    assert!((line.frequency_hz - 3.7).abs() < 0.25 * r.spectrum.resolution_hz);
}

fn two_tone_samples(scale: f64) -> Vec<StoredSample> {
    let tt = TwoTone::sqrt2();
    let dt = 1e-3;
    (0..100_000)
        .map(|i| {
            let t = i as f64 * dt;
            let (s, a) = tt.at(t);
            StoredSample {
                t,
                state: s.map(|v| v * scale),
                acceleration: a.map(|v| v * scale),
                elastoplastic_balls: 0,
            }
        })
        .collect()
}

#[test]
fn two_incommensurate_tones_are_quasi_periodic_with_two_lines() {
    let r = analyze_series(&two_tone_samples(1.0), &forcing_settings(0.1), None, None).unwrap();
    let c = &r.classification;
    eprintln!(
        "two tones: {} K = {:?} lines {} residuals {:?}",
        c.label, c.evidence.zero_one_k, r.spectrum.line_count, c.evidence.clocks[0].residuals
    );
    assert_eq!(c.motion, Motion::QuasiPeriodic, "{c:?}");
    assert_eq!(r.spectrum.line_count, 2, "{:?}", r.spectrum.dominant_lines);
    let f: Vec<f64> = r
        .spectrum
        .dominant_lines
        .iter()
        .map(|l| l.frequency_hz)
        .collect();
    assert!(
        (f[0] - 10.0).abs() < 0.01 && (f[1] - 10.0 * 2f64.sqrt()).abs() < 0.01,
        "{f:?}"
    );
    assert!(c.evidence.zero_one_k.unwrap() < 0.1);
}

#[test]
fn classification_is_invariant_to_scaling_the_signal() {
    for scale in [1e6, 1e-6] {
        let a = analyze_series(&two_tone_samples(1.0), &forcing_settings(0.1), None, None).unwrap();
        let b =
            analyze_series(&two_tone_samples(scale), &forcing_settings(0.1), None, None).unwrap();
        assert_eq!(a.classification.label, b.classification.label);
        assert_eq!(a.spectrum.line_count, b.spectrum.line_count);
        let ka = a.classification.evidence.zero_one_k.unwrap();
        let kb = b.classification.evidence.zero_one_k.unwrap();
        assert!((ka - kb).abs() < 1e-9, "{ka} {kb}");
    }
    let (osc, w) = oscillator_at_3_7_hz();
    let s = oscillator_samples(osc, 1e-3, 20.0, 40.0);
    let big: Vec<StoredSample> = s
        .iter()
        .map(|p| StoredSample {
            state: p.state.map(|v| v * 1e6),
            acceleration: p.acceleration.map(|v| v * 1e6),
            ..*p
        })
        .collect();
    let period = 2.0 * std::f64::consts::PI / w;
    let a = analyze_series(&s, &forcing_settings(period), None, None).unwrap();
    let b = analyze_series(&big, &forcing_settings(period), None, None).unwrap();
    assert_eq!(a.classification.label, "period-1");
    assert_eq!(a.classification.label, b.classification.label);
}

fn paper_run(damping: f64, method: &str) -> (Case, Vec<StoredSample>) {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("rotor.damping", &damping.to_string()).unwrap();
    case.set("solver.method", method).unwrap();
    let mut rec = Recorder::new(window_start(&case), 1);
    run(&case, &mut rec).unwrap();
    (case, rec.samples)
}

/// Period-1 on the shaft clock with both integrators at the calibrated S_y = 130 MPa. (With a
/// softer S_y = 95 MPa the contact keeps switching regime, RK4 then carries a step-size
/// artefact near 113 Hz and neither clock is period-n at the 1e-3 tolerance.)
#[test]
fn damped_paper_case_is_period_1_with_a_dominant_ball_pass_line_and_1x() {
    let (case, samples) = paper_run(100.0, "dopri5");
    let r = analyze(&case, &samples).unwrap();
    let c = &r.classification;
    eprintln!(
        "damped paper case (DOPRI5): {}",
        serde_json::to_string_pretty(&c).unwrap()
    );
    assert_eq!((c.motion, c.period), (Motion::Periodic, Some(1)), "{c:?}");
    assert_eq!(c.period_clock.as_deref(), Some("shaft"));
    assert_eq!(
        r.spectrum.dominant_lines[0].label, "BPF",
        "{:?}",
        r.spectrum.dominant_lines
    );
    assert!(r.spectrum.dominant_lines.iter().any(|l| l.label == "1X"));
    let l = r.lyapunov.unwrap();
    // linear damping alone gives −c/(2M) = −34.2 1/s
    assert!(l.exponent < -10.0, "{l:?}");

    let (case, samples) = paper_run(100.0, "rk4");
    let r = analyze(&case, &samples).unwrap();
    let c = &r.classification;
    eprintln!(
        "damped paper case (RK4): {} residuals {:?}",
        c.label,
        c.evidence
            .clocks
            .iter()
            .map(|c| c.residuals[0])
            .collect::<Vec<_>>()
    );
    assert_eq!((c.motion, c.period), (Motion::Periodic, Some(1)), "{c:?}");
    assert_eq!(c.period_clock.as_deref(), Some("shaft"));
    assert_eq!(r.spectrum.dominant_lines[0].label, "BPF");
    assert!(r.spectrum.dominant_lines.iter().any(|l| l.label == "1X"));
    assert!(r.lyapunov.unwrap().exponent < -10.0);
}

#[test]
#[ignore = "measurement for the report, not a check"]
fn undamped_paper_case_measurement() {
    let (case, samples) = paper_run(0.0, "rk4");
    let r = analyze(&case, &samples).unwrap();
    eprintln!(
        "undamped: {}",
        serde_json::to_string_pretty(&r.classification).unwrap()
    );
    eprintln!(
        "lines: {:?}",
        &r.spectrum.dominant_lines[..r.spectrum.dominant_lines.len().min(8)]
    );
    eprintln!(
        "lyapunov: {:?}",
        r.lyapunov.as_ref().map(|l| (
            l.exponent,
            l.spread_last_half,
            &l.history[l.history.len() - 5..]
        ))
    );
    eprintln!("K {:?} pp {:?}", r.zero_one, r.peak_to_peak);
}

#[test]
fn csv_writers_write_headers_and_rows() {
    let r = analyze_series(&two_tone_samples(1.0), &forcing_settings(0.1), None, None).unwrap();
    let mut p = Vec::new();
    write_poincare_csv(&mut p, &r, "poincare.csv").unwrap();
    let p = String::from_utf8(p).unwrap();
    assert!(p.starts_with("clock,index,t,x,vx,y,vy\nforcing,0,0,"));
    assert!(p.contains("\nsection-vx0,0,"));
    let mut s = Vec::new();
    write_spectrum_csv(&mut s, &r, "spectrum.csv").unwrap();
    let s = String::from_utf8(s).unwrap();
    assert!(s.starts_with("frequency_hz,amplitude_x,amplitude_y\n0,"));
    assert_eq!(s.lines().count(), 1 + 50_001);
    let json = serde_json::to_string(&r).unwrap();
    let back: AnalysisReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back.classification.label, r.classification.label);
    assert_eq!(back.spectrum.line_count, r.spectrum.line_count);
    assert_eq!(back.peaks.x.len(), r.peaks.x.len());
}

// --- alignment indices, exponent significance and the verdicts built on them -----------------

use super::alignment::{flow_indices, map_indices, TrendKind};
use super::convergence::ExponentVerdict;
use crate::test_problems::{Duffing, HenonHeiles, StandardMap};

fn standard_map_orbit(k: f64, x0: [f64; 2], n: usize) -> Vec<[f64; 2]> {
    let m = StandardMap { k };
    let mut x = x0;
    (0..n)
        .map(|_| {
            x = m.map(x);
            x
        })
        .collect()
}

#[test]
fn standard_map_kam_torus_is_regular_and_k5_is_chaotic_by_sali() {
    let tau = std::f64::consts::TAU;
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for (k, x0, motion) in [
        (0.5, [0.0, tau * golden], Motion::QuasiPeriodic),
        (5.0, [0.5, 1.0], Motion::Chaotic),
    ] {
        let m = StandardMap { k };
        let n = 2000;
        let ind = map_indices(|s| m.map(s), |s| m.jacobian(s), x0, [tau, tau], 0, n).unwrap();
        // [p, θ]: the 0–1 test reads component 0, and θ wraps every iteration on a rotational
        // torus
        let orbit: Vec<[f64; 2]> = standard_map_orbit(k, x0, n)
            .into_iter()
            .map(|s| [s[1], s[0]])
            .collect();
        let c = classify_map_orbit(
            &orbit,
            Some(&ind.lyapunov),
            Some(&ind),
            1e-3,
            12,
            &ClassifySettings::default(),
        )
        .unwrap();
        let t = ind.sali_trend.clone().unwrap();
        eprintln!(
            "standard map K = {k}: {} ({:.2}, {}), SALI trend {t:?}",
            c.label, c.confidence, c.decided_by
        );
        assert_eq!(c.motion, motion, "K = {k}: {:?}", c.evidence.votes);
        if k == 5.0 {
            // Skokos 2001: SALI of a chaotic standard-map orbit reaches 1e-8 within a few
            // hundred iterations
            let first = ind.sali.iter().find(|p| p.1 < 1e-8).map(|p| p.0).unwrap();
            assert!(first <= 300.0, "SALI < 1e-8 only after {first} iterations");
            assert_eq!(t.kind, TrendKind::ExponentialDecay);
        } else {
            assert!(t.final_value > 1e-8 && t.kind != TrendKind::ExponentialDecay);
        }
    }
}

/// Samples `[x, ẋ, y, ẏ]` every `dt` from `t_start` to `t_end` of a 4-state flow whose state is
/// `[x, ẋ, y, ẏ]` after `order` (indices of x, ẋ, y, ẏ in the system's state).
fn flow_samples<S: crate::solver::OdeSystem<4>>(
    sys: &mut S,
    y0: [f64; 4],
    dt: f64,
    t_start: f64,
    t_end: f64,
    order: [usize; 4],
) -> Vec<StoredSample> {
    let mut out = Vec::new();
    {
        let mut sampler = Sampler::new(
            0.0,
            dt,
            |_: &S, _i: u64, t: f64, y: &[f64; 4], f: &[f64; 4]| {
                if t >= t_start - 1e-9 * dt {
                    out.push(StoredSample {
                        t,
                        state: order.map(|i| y[i]),
                        acceleration: [f[order[1]], f[order[3]]],
                        elastoplastic_balls: 0,
                    });
                }
                Ok(())
            },
        );
        Rk4::new(dt)
            .integrate(sys, 0.0, y0, t_end, &mut sampler)
            .unwrap();
    }
    out
}

/// The alignment indices of the flow `sys` from `(t0, y0)` (deviations scaled by `metric`, on
/// `schedule`) and the analysis of `samples` under `settings` given them.
fn analyze_with_indices<S: crate::solver::Variational<4>>(
    sys: &mut S,
    (t0, y0): (f64, [f64; 4]),
    metric: [f64; 4],
    schedule: RenormalisationSchedule,
    samples: &[StoredSample],
    settings: &AnalysisSettings,
) -> (super::alignment::AlignmentIndices, AnalysisReport)
where
    S::Fault: std::fmt::Debug,
{
    let ind = flow_indices(sys, t0, y0, metric, schedule).unwrap();
    let r = analyze_series(
        samples,
        settings,
        Some(ind.lyapunov.clone()),
        Some(ind.clone()),
    )
    .unwrap();
    (ind, r)
}

fn autonomous_settings() -> AnalysisSettings {
    AnalysisSettings {
        clocks: Vec::new(),
        shaft_hz: 0.0,
        ..forcing_settings(1.0)
    }
}

#[test]
fn henon_heiles_regular_and_chaotic_orbits_at_one_eighth() {
    for (x0, motion) in [
        (HenonHeiles::REGULAR_AT_EIGHTH, Motion::QuasiPeriodic),
        (HenonHeiles::CHAOTIC_AT_EIGHTH, Motion::Chaotic),
    ] {
        assert!((HenonHeiles::energy(&x0) - 0.125).abs() < 1e-4);
        let (dt, t_end) = (0.01, 2000.0);
        let samples = flow_samples(&mut HenonHeiles, x0, 0.05, 0.0, t_end, [0, 2, 1, 3]);
        let schedule = RenormalisationSchedule::new(dt, 10, 2000, 18_000);
        let (ind, r) = analyze_with_indices(
            &mut HenonHeiles,
            (0.0, x0),
            [1.0; 4],
            schedule,
            &samples,
            &autonomous_settings(),
        );
        let c = &r.classification;
        let t = ind.sali_trend.clone().unwrap();
        eprintln!(
            "Hénon–Heiles {x0:?}: {} ({:.2}, {}), λ = {:.4}, SALI {:?} final {:.2e}",
            c.label, c.confidence, c.decided_by, ind.lyapunov.exponent, t.kind, t.final_value
        );
        assert_eq!(c.motion, motion, "{:?}", c.evidence.votes);
        if motion == Motion::Chaotic {
            assert_eq!(t.kind, TrendKind::ExponentialDecay);
        } else {
            assert!(t.final_value > 1e-3, "{t:?}");
        }
    }
}

#[test]
fn ueda_attractor_is_chaotic_with_exponent_0_10_and_weak_forcing_is_period_1() {
    let period = std::f64::consts::TAU;
    let dt = period / 200.0;
    for (forcing, motion) in [(7.5, Motion::Chaotic), (1.0, Motion::Periodic)] {
        let mut sys = Duffing::ueda(forcing);
        let (t_start, t_end) = (200.0 * period, 1200.0 * period);
        let x0 = [2.5, 0.0, 0.0, 0.0];
        let samples = flow_samples(&mut sys, x0, dt, t_start, t_end, [0, 1, 2, 3]);
        let s0 = samples[0];
        let scale = state_ranges(&samples);
        let schedule = RenormalisationSchedule::new(dt, 20, 1000, 9000);
        let (ind, r) = analyze_with_indices(
            &mut sys,
            (s0.t, s0.state),
            scale,
            schedule,
            &samples,
            &forcing_settings(period),
        );
        let c = &r.classification;
        eprintln!(
            "Ueda F = {forcing}: {} ({:.2}, {}), λ = {:.4}, votes {:?}",
            c.label,
            c.confidence,
            c.decided_by,
            ind.lyapunov.exponent,
            c.evidence
                .votes
                .iter()
                .map(|v| format!("{}:{}", v.method, v.says))
                .collect::<Vec<_>>()
        );
        assert_eq!(c.motion, motion, "{:?}", c.evidence.votes);
        if motion == Motion::Chaotic {
            assert!(
                (ind.lyapunov.exponent - Duffing::UEDA_LARGEST_LYAPUNOV).abs() < 0.02,
                "λ = {}",
                ind.lyapunov.exponent
            );
            let sig = c.evidence.lyapunov_significance.as_ref().unwrap();
            assert_eq!(sig.verdict, ExponentVerdict::Positive, "{sig:?}");
        } else {
            assert_eq!(c.period, Some(1));
            assert!(ind.lyapunov.exponent < 0.0);
        }
    }
}

#[test]
fn sheared_torus_is_quasi_periodic_on_a_window_as_short_as_the_papers() {
    // the paper's steady window is 1 s of a ~150 Hz motion: ~150 oscillations
    let omega = std::f64::consts::SQRT_2;
    let mut sys = Duffing::sheared_torus(omega);
    let x0 = [1.2, 0.0, 0.0, 0.9];
    let dt = 0.01;
    let t_end = 150.0 * std::f64::consts::TAU / 1.6;
    let samples = flow_samples(&mut sys, x0, dt, 0.0, t_end, [0, 1, 2, 3]);
    let scale = state_ranges(&samples);
    let intervals = (t_end / (10.0 * dt)) as usize;
    let schedule = RenormalisationSchedule::new(dt, 10, intervals / 10, intervals - intervals / 10);
    let (ind, r) = analyze_with_indices(
        &mut sys,
        (0.0, x0),
        scale,
        schedule,
        &samples,
        &forcing_settings(std::f64::consts::TAU / omega),
    );
    let c = &r.classification;
    eprintln!(
        "sheared torus: {} ({:.2}, {}), finite-time λ = {:.4}, votes {:?}",
        c.label, c.confidence, c.decided_by, ind.lyapunov.exponent, c.evidence.votes
    );
    // the finite-time exponent is positive (ln t / t), yet the verdict is regular
    assert!(ind.lyapunov.exponent > 0.0);
    assert_eq!(c.motion, Motion::QuasiPeriodic, "{:?}", c.evidence.votes);
}

/// The rotor's variational equations with saltations against finite differences of the flow.
///
/// Three balls, one at θ = 0, no shaft speed: the rotor drops onto that ball from x = 0 (the
/// others stay unloaded) and oscillates
/// through the Komvopoulos–Ye force jump at Q = 1.78 twice a cycle. The reference derivative of
/// the state after 30 ms with respect to x₀ comes from central differences of two
/// event-located RK4 runs (each step that crosses the jump's interference δ* is cut at the
/// crossing by bisection, so no stage straddles the jump), and is compared with the deviation
/// vector of [`crate::solver::TangentRk4`] at the case's step, with and without saltations.
#[test]
fn rotor_saltation_matches_finite_differences_across_the_force_jump() {
    use crate::model::RotorBearing;
    use crate::solver::{OdeSystem, TangentRk4, Variational};
    let case = paper_6804_with(&[
        ("bearing.ball_count", "3"),
        ("speed.rpm", "0"),
        ("rotor.mass", "1.0"),
    ]);
    let dt = case.solver.dt;
    let t_end = 900.0 * dt; // 30 ms
    let model = RotorBearing::from_case(&case).unwrap();
    // δ* of Q = 1.78 on each of the two identical contacts (δ/2 each): Eq. 1 with Eq. 2
    let modulus = crate::contact::effective_modulus(200e9, 0.3, 2.5e9, 0.46);
    let radius = 0.5 * case.bearing.ball_diameter;
    let q = 1.78 * case.contact.yield_stress / modulus;
    let jump_at = 2.0 * (2.0 * radius * q * q / (1.0 + q * q));
    let rk4 = |m: &mut RotorBearing, t: f64, y: [f64; 4], h: f64| -> [f64; 4] {
        let mut k = [[0.0; 4]; 4];
        m.rhs(t, &y, &mut k[0]).unwrap();
        let mut tmp = [0.0; 4];
        for (s, c) in [(1, 0.5), (2, 0.5), (3, 1.0)] {
            for i in 0..4 {
                tmp[i] = y[i] + c * h * k[s - 1][i];
            }
            m.rhs(t + c * h, &tmp, &mut k[s]).unwrap();
        }
        let mut out = y;
        for i in 0..4 {
            out[i] += h / 6.0 * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
        }
        out
    };
    let crossings = std::cell::Cell::new(0);
    let located = |m: &mut RotorBearing, x0: f64| -> [f64; 4] {
        let h = dt / 16.0;
        let (mut t, mut y) = (0.0, [x0, 0.0, 0.0, 0.0]);
        while t < t_end - 1e-12 * dt {
            let step = h.min(t_end - t);
            let next = rk4(m, t, y, step);
            if (y[0] - jump_at) * (next[0] - jump_at) < 0.0 {
                // cut the step at the crossing
                let (mut lo, mut hi) = (0.0, step);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if (rk4(m, t, y, mid)[0] - jump_at) * (y[0] - jump_at) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                y = rk4(m, t, y, hi);
                t += hi;
                crossings.set(crossings.get() + 1);
            } else {
                y = next;
                t += step;
            }
        }
        y
    };
    let eps = 1e-10; // m, against an amplitude of ~10 µm
    let plus = located(&mut model.clone(), eps);
    let minus = located(&mut model.clone(), -eps);
    assert!(
        crossings.get() >= 8,
        "the drop must cross the jump ({} crossings)",
        crossings.get()
    );
    let reference: Vec<f64> = (0..4).map(|i| (plus[i] - minus[i]) / (2.0 * eps)).collect();

    /// The rotor without its saltations.
    #[derive(Clone)]
    struct Smooth(RotorBearing);
    impl OdeSystem<4> for Smooth {
        type Fault = crate::model::RotorFault;
        fn rhs(
            &mut self,
            t: f64,
            y: &[f64; 4],
            d: &mut [f64; 4],
        ) -> std::result::Result<(), Self::Fault> {
            self.0.rhs(t, y, d)
        }
    }
    impl Variational<4> for Smooth {
        fn rhs_jacobian(
            &mut self,
            t: f64,
            y: &[f64; 4],
            d: &mut [f64; 4],
            j: &mut [[f64; 4]; 4],
        ) -> std::result::Result<(), Self::Fault> {
            self.0.rhs_jacobian(t, y, d, j)
        }
    }
    let rk = TangentRk4::new(dt);
    let mut w = [[1.0, 0.0, 0.0, 0.0]];
    rk.integrate(&mut model.clone(), 0.0, [0.0; 4], &mut w, 900)
        .unwrap();
    let mut w_smooth = [[1.0, 0.0, 0.0, 0.0]];
    rk.integrate(&mut Smooth(model), 0.0, [0.0; 4], &mut w_smooth, 900)
        .unwrap();
    // error in the displacement and velocity parts, each relative to the reference's size
    let rel = |a: &[f64]| {
        let dx = (a[0] - reference[0]).abs() / reference[0].abs().max(1e-300);
        let dv = (a[1] - reference[1]).abs() / reference[1].abs().max(1e-300);
        dx.max(dv)
    };
    let (with, without) = (rel(&w[0]), rel(&w_smooth[0]));
    eprintln!(
        "{} crossings; finite differences {reference:?}\ntangent + saltation {:?} (rel. error {with:.2e})\ntangent, no saltation {:?} (rel. error {without:.2e})",
        crossings.get(), w[0], w_smooth[0]
    );
    assert!(with < 0.03, "tangent with saltations off by {with}");
    assert!(without > 3.0 * with, "the saltations should matter here");
}

/// A steady window too short for the Lyapunov intervals is refused with a typed error that
/// names `analysis.lyapunov_interval`, its value and the largest interval that would fit.
#[test]
fn too_short_lyapunov_window_names_the_interval_key() {
    for method in ["\"tangent\"", "\"two-trajectory\""] {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("simulation.duration", "0.05").unwrap();
        case.set("analysis.lyapunov_method", method).unwrap();
        case.set("analysis.lyapunov_interval", "0.02").unwrap();
        let mut rec = Recorder::new(window_start(&case), 1);
        run(&case, &mut rec).unwrap();
        match analyze(&case, &rec.samples) {
            Err(crate::Error::InvalidCase { field, value, rule }) => {
                assert_eq!(field, "analysis.lyapunov_interval", "{method}");
                assert_eq!(value, "0.02");
                // the advised interval is accepted
                let advised = rule
                    .split("at most ")
                    .nth(1)
                    .and_then(|r| r.split(' ').next())
                    .unwrap_or_else(|| panic!("{rule}"));
                case.set("analysis.lyapunov_interval", advised).unwrap();
                analyze(&case, &rec.samples)
                    .unwrap_or_else(|e| panic!("{method} at {advised}: {e}"));
            }
            other => panic!("{method}: {other:?}"),
        }
    }
}

/// The rotor model, recording the time and state of every right-hand side with Jacobian the
/// variational equations ask for (a step's first stage is every fourth call).
struct RecordingRotor {
    model: crate::model::RotorBearing,
    calls: Vec<(f64, [f64; 4])>,
}

impl crate::solver::OdeSystem<4> for RecordingRotor {
    type Fault = crate::model::RotorFault;
    fn rhs(
        &mut self,
        t: f64,
        y: &[f64; 4],
        d: &mut [f64; 4],
    ) -> std::result::Result<(), Self::Fault> {
        self.model.rhs(t, y, d)
    }
    fn set_time_grid(&mut self, t0: f64, half_step: f64) {
        self.model.set_time_grid(t0, half_step)
    }
    fn set_time_grid_walked(&mut self, t0: f64, half_step: f64, index: u64) {
        self.model.set_time_grid_walked(t0, half_step, index)
    }
    fn commit_step(&mut self) -> std::result::Result<(), Self::Fault> {
        self.model.commit_step()
    }
}

impl crate::solver::Variational<4> for RecordingRotor {
    fn rhs_jacobian(
        &mut self,
        t: f64,
        y: &[f64; 4],
        d: &mut [f64; 4],
        j: &mut [[f64; 4]; 4],
    ) -> std::result::Result<(), Self::Fault> {
        self.calls.push((t, *y));
        self.model.rhs_jacobian(t, y, d, j)
    }
    fn saltation(
        &mut self,
        t: f64,
        y: &[f64; 4],
        w: &mut [[f64; 4]],
    ) -> std::result::Result<(), Self::Fault> {
        self.model.saltation(t, y, w)
    }
}

/// The variational equations of a run's alignment indices and tangent exponent integrate the
/// run's own steady-window trajectory: every step they take starts at the time and state of
/// the simulation's sample there, bit for bit (the run's step times `n·dt` and its phase
/// clock, walked to the window's first step, which is not a resync point), so the exponent
/// belongs to the motion the other analyses see. An undamped, elastoplastic run: a neighbour
/// trajectory would have left it.
#[test]
fn the_variational_equations_follow_the_sampled_trajectory_bit_for_bit() {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("simulation.duration", "0.6").unwrap();
    case.set("rotor.mass", "1.6").unwrap();
    let mut rec = Recorder::new(window_start(&case), 1);
    let report = run(&case, &mut rec).unwrap();
    assert!(report.steady.max_elastoplastic_balls > 0);
    let plan = tangent_plan(&case, &rec.samples).unwrap().unwrap();
    assert_eq!((plan.grid_origin, plan.first_step), (0.0, 9000));
    assert_ne!(
        2 * plan.first_step % crate::bearing::PhaseClock::RESYNC as u64,
        0
    );
    let mut system = RecordingRotor {
        model: crate::model::RotorBearing::from_case(&case).unwrap(),
        calls: Vec::new(),
    };
    let indices = alignment::flow_indices_from_step(
        &mut system,
        plan.grid_origin,
        plan.first_step,
        plan.start_state,
        plan.metric,
        plan.settings,
    )
    .unwrap();
    let s = plan.settings;
    let steps =
        (s.transient_renormalisations + s.renormalisations) * s.steps_per_renormalisation as usize;
    assert!(steps >= 8900, "{steps} steps");
    assert_eq!(system.calls.len(), 4 * steps);
    let window = &rec.samples[rec.samples.len() - 9001..];
    assert_eq!(window[0].t, plan.start_time);
    for (n, (call, sample)) in system.calls.iter().step_by(4).zip(window).enumerate() {
        assert_eq!(call.0.to_bits(), sample.t.to_bits(), "time of step {n}");
        assert_eq!(
            call.1.map(f64::to_bits),
            sample.state.map(f64::to_bits),
            "state at step {n} (t = {} s)",
            sample.t
        );
    }
    // what `analyze` computes is this integration
    assert_eq!(
        format!("{:?}", run_tangent_plan(&case, &plan).unwrap()),
        format!("{indices:?}")
    );
}
