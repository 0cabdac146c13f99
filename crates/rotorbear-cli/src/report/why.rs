//! Why a claim differs (issue 31, item 6): one sentence with the numbers that decide it,
//! drawn from the claim's evidence ([`rotorbear::study::evidence`]): the detail run's
//! classification, exponent, SALI and lines (free lines left in the window, the forced
//! lines), the γ = 0 run, the damping's decay time 2M/c, the checks at the neighbours, the
//! sweep's Q and classes, and the linearised modes. Where the numbers do not decide a
//! difference the sentence says what they show and that they do not decide it.

use rotorbear::study::claims::SweepFacts;
use rotorbear::study::evidence::{PointEvidence, RunFacts};
use rotorbear::study::modefacts::ModeFacts;
use rotorbear::study::{Claim, Status};

fn pct(a: f64, b: f64) -> String {
    format!("{:+.1} %", (a / b - 1.0) * 100.0)
}

/// The reason a claim that does not agree differs (or is fragile); `None` for one that
/// agrees.
pub(crate) fn why(c: &Claim) -> Option<String> {
    if c.status == Status::Agrees {
        return None;
    }
    if let Some(s) = fragile(c) {
        return Some(s);
    }
    let s = &c.statement;
    let found = &c.found;
    let text = if s.starts_with("spectral line") {
        c.detail.as_deref().map(|e| spectral(s, found, &e.run))
    } else if s.contains("resonance") || s.contains("critical speed") {
        c.modes.as_ref().map(|m| modes(s, found, m))
    } else if s.starts_with("chaotic window") {
        c.sweep.as_ref().map(|w| window(w, c.detail.as_deref()))
    } else if s.starts_with("motion at") {
        c.detail.as_deref().map(motion)
    } else {
        c.sweep.as_ref().map(|w| contact(s, found, w))
    };
    Some(text.unwrap_or_else(|| {
        format!("found {found}; the run this claim reads left no evidence to say why (no analysis.json or case.toml)")
    }))
}

/// The sentence of a motion claim whose checks split on the paper's class.
fn fragile(c: &Claim) -> Option<String> {
    let r = c.robustness.as_ref()?;
    if c.status != Status::Fragile {
        return None;
    }
    let own = c.detail.as_ref().map_or("?", |e| e.run.label.as_str());
    let checks: Vec<String> = r
        .checks
        .iter()
        .filter(|k| k.label != own)
        .map(|k| format!("{} gives {}", k.change, k.label))
        .collect();
    Some(format!(
        "fragile: the point gives {own} but {} — {} of {} checks confirm it (confidence {:.2}), so the agreement with the paper's {} turns on a 0.2 % change or the start and is counted neither way",
        checks.join(", "),
        r.confirmed,
        r.checks.len(),
        r.confidence,
        c.paper
    ))
}

/// `955×` or `1/12×` (a ratio below 1 as a fraction).
fn ratio(r: f64) -> String {
    if r >= 1.0 {
        format!("{r:.1}×")
    } else {
        format!("1/{:.0} of", 1.0 / r)
    }
}

fn amp(a: f64) -> String {
    format!("{a:.2e} m")
}

/// `f1 = 127.69 Hz (1.91e-5 m)`: a line with its name.
fn line_text(l: &rotorbear::study::evidence::Line) -> String {
    if l.label.is_empty() {
        format!("{:.2} Hz ({})", l.frequency_hz, amp(l.amplitude_m))
    } else {
        format!(
            "{} at {:.2} Hz ({})",
            l.label,
            l.frequency_hz,
            amp(l.amplitude_m)
        )
    }
}

fn spectral(statement: &str, found: &str, run: &RunFacts) -> String {
    let label = statement
        .trim_start_matches("spectral line ")
        .split(' ')
        .next()
        .unwrap_or("");
    match (run.strongest_free(), run.strongest_forced()) {
        (Some(free), Some(forced)) if free.amplitude_m > forced.amplitude_m => {
            let own = run
                .lines
                .iter()
                .find(|l| l.label == label)
                .map(|l| format!("; {label} itself has {}", amp(l.amplitude_m)))
                .unwrap_or_default();
            format!(
                "the free vibration dominates the spectrum: its strongest line, {}, is {:.0}× the strongest forced line ({}){own}, so the free lines and their combinations take the dominant places",
                line_text(free),
                free.amplitude_m / forced.amplitude_m,
                line_text(forced)
            )
        }
        _ => format!(
            "found {found}; the run's strongest lines are {}, which does not decide why {label} is missing",
            run.lines.iter().take(3).map(line_text).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// A resonance or critical-speed claim, from the linearised modes.
fn modes(statement: &str, found: &str, m: &ModeFacts) -> String {
    let (fx, fy) = m.f_142;
    let (cx, cy) = m.critical_1x;
    let (rx, ry) = m.resonance_bpf;
    let bpf = m.bpf;
    if statement.starts_with("critical speed, x") {
        format!("the linearised x mode is {fx:.1} Hz at 1.42 kg and meets 1X at {cx:.0} rpm; the paper's 12 000 rpm needs f_x = 200.0 Hz ({} from this model's); the response peak was at {found}", pct(200.0, fx))
    } else if statement.starts_with("critical speed, y") {
        format!("the linearised y mode is {fy:.1} Hz at 1.42 kg and meets 1X at {cy:.0} rpm; the paper's 10 050 rpm needs f_y = 167.5 Hz ({}); the response peak was at {found}", pct(167.5, fy))
    } else if statement.starts_with("y resonance") {
        format!("the y mode meets the ball-pass line ({bpf:.1} Hz) at {ry:.2} kg; the paper's 0.92 kg needs f_y(0.92 kg) = {bpf:.1} Hz, this model has {:.1} Hz there ({}); the peak-to-peak maximum was at {found}", m.f_paper_masses.1, pct(bpf, m.f_paper_masses.1))
    } else {
        format!("the x mode meets the ball-pass line ({bpf:.1} Hz) at {rx:.2} kg; the paper's 1.66 kg needs f_x(1.66 kg) = {bpf:.1} Hz, this model has {:.1} Hz there ({}); the peak-to-peak maximum was at {found}", m.f_paper_masses.0, pct(bpf, m.f_paper_masses.0))
    }
}

/// An elastoplastic-contact claim, from the sweep's Q.
fn contact(statement: &str, found: &str, w: &SweepFacts) -> String {
    let limit = rotorbear::study::evidence::Q_ELASTOPLASTIC;
    let q = w
        .q_at_paper
        .map(|(at, q)| {
            let side = if q > limit { "above" } else { "below" };
            format!(
                "the largest Q at the grid point {at} is {q:.3}, {:.1} % {side} the elastoplastic limit Q = {limit}",
                (q / limit - 1.0).abs() * 100.0
            )
        })
        .unwrap_or_else(|| "the sweep has no Q column".into());
    let (k, n) = w.elastoplastic_from_paper;
    if statement.contains("onset") || statement.contains("elastic for") {
        format!("{q}; found {found} on a grid of {:.2} kg: the onset is where Q first passes {limit}, which S_y sets (calibrated on the undamped paper model, whose free vibration adds to the peak interference)", w.step)
    } else if k == 0 {
        format!("{q}; none of the {n} grid points from the paper's value on has an elastoplastic ball (found {found})")
    } else {
        format!("{q}; {k} of the {n} grid points from the paper's value on have an elastoplastic ball (found {found}), so the contact turns elastoplastic and back as the speed changes")
    }
}

/// The chaotic-window claim: the sweep's classes and the 1.48 kg detail run.
fn window(w: &SweepFacts, detail: Option<&PointEvidence>) -> String {
    let classes: Vec<String> = w.motions.iter().map(|(m, n)| format!("{n} {m}")).collect();
    let at = detail
        .map(|e| {
            let length = e.run.window_start_s + e.run.window_s;
            format!("; the {length:.1} s detail run at 1.48 kg: {}", chaos(e))
        })
        .unwrap_or_default();
    format!(
        "the sweep runs classify the window's {} grid masses as {}{at}",
        w.motions.iter().map(|m| m.1).sum::<usize>(),
        classes.join(", ")
    )
}

/// Exponent and SALI of a run: `tangent exponent 0.21 ± 0.38 1/s (regular-law), SALI plateau at 9.9e-2`.
fn exponent_text(r: &RunFacts) -> String {
    let mut parts = Vec::new();
    if let Some((x, method)) = &r.exponent {
        let u = r
            .exponent_uncertainty
            .map(|u| format!(" ± {u:.2}"))
            .unwrap_or_default();
        parts.push(format!(
            "{method} exponent {x:.2}{u} 1/s ({})",
            r.exponent_verdict
        ));
    }
    if let Some((kind, v)) = &r.sali {
        parts.push(format!("SALI {kind} at {v:.1e}"));
    }
    parts.join(", ")
}

/// The torus: `lines combinations of 1X, BPF, f1 = 127.69 Hz (torus dimension 3)`.
fn torus_text(r: &RunFacts) -> Option<String> {
    let d = r.torus_dimension?;
    let free: Vec<String> = r
        .free_basis()
        .iter()
        .map(|(l, f)| format!("{l} = {f:.2} Hz"))
        .collect();
    let forced: Vec<String> = r
        .basis
        .iter()
        .filter(|(l, _)| !free.iter().any(|f| f.starts_with(&format!("{l} "))))
        .map(|(l, _)| l.clone())
        .collect();
    Some(format!(
        "its lines are combinations of {} (torus dimension {d})",
        forced
            .into_iter()
            .chain(free)
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// Why a point the paper calls chaotic is not: no exponential divergence, and what the lines
/// are.
fn chaos(e: &PointEvidence) -> String {
    let r = &e.run;
    let by = if r.decided_by.is_empty() {
        String::new()
    } else {
        format!(" ({})", r.decided_by)
    };
    let mut s = format!("{}{by}: {}", r.label, exponent_text(r));
    if let Some(t) = torus_text(r) {
        s.push_str(&format!("; {t}"));
    }
    if let Some(tt) = &e.two_trajectory {
        if let Some((x, _)) = tt.exponent {
            s.push_str(&format!(
                "; the two-trajectory exponent at the paper's step is {x:.2} 1/s"
            ));
        }
    }
    s
}

/// `2M/c = 29 ms`, or `no damping (2M/c infinite)`.
fn decay_text(e: &PointEvidence) -> String {
    let tau = e.decay_time();
    if tau.is_finite() {
        format!(
            "the free vibration decays with 2M/c = {:.1} ms ({:.0} decay times before the window starts)",
            tau * 1e3,
            e.run.window_start_s / tau
        )
    } else {
        "without damping the free vibration never decays (2M/c infinite)".to_string()
    }
}

/// A motion claim that differs.
fn motion(e: &PointEvidence) -> String {
    let r = &e.run;
    let class = e.paper.as_str();
    if r.label == "missing" {
        return "the detail run left no analysis".into();
    }
    if r.label == "undetermined" {
        let need = r
            .window_needed
            .map(|w| format!(", it would need a {w:.1} s window"))
            .unwrap_or_default();
        return format!(
            "no verdict in the {:.1} s window: {}{need} ({})",
            r.window_s,
            r.reason,
            exponent_text(r)
        );
    }
    let free = r
        .strongest_free()
        .map(|l| {
            let forced = r
                .strongest_forced()
                .map(|f| {
                    format!(
                        ", {} the strongest forced line {}",
                        ratio(l.amplitude_m / f.amplitude_m),
                        f.label
                    )
                })
                .unwrap_or_default();
            format!(
                "the free line {} is left in the window{forced}",
                line_text(l)
            )
        })
        .unwrap_or_else(|| "no free line is left in the window".into());
    let gamma = e
        .gamma_zero
        .as_ref()
        .map(|g| {
            format!(
                "; with γ = 0 (one forcing frequency) the point gives {} ({})",
                g.label,
                exponent_text(g)
            )
        })
        .unwrap_or_default();
    if class == "chaotic" {
        format!("the classifier finds {}; {free}", chaos(e))
    } else if class.starts_with("period-") {
        format!("a {class} motion needs every free frequency decayed: {free}; {}; this run gives {} ({}){gamma}", decay_text(e), r.label, r.decided_by)
    } else if r.label.starts_with("period-") {
        format!("{}: the motion left is locked to the forcing, {} ({}), while the paper's {class} needs the free vibration that only an undamped model keeps; {free}", decay_text(e), r.label, r.decided_by)
    } else {
        format!(
            "the classifier gives {} ({}): {}; {free}",
            r.label,
            r.decided_by,
            exponent_text(r)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorbear::study::evidence::Line;
    use rotorbear::study::robust::{judge, Check};

    fn line(label: &str, f: f64, a: f64, free: bool) -> Line {
        Line {
            label: label.into(),
            frequency_hz: f,
            amplitude_m: a,
            free,
        }
    }

    fn point(paper: &str, label: &str, damping: f64) -> PointEvidence {
        PointEvidence {
            kind: "mass".into(),
            value: 1.63,
            paper: paper.into(),
            run: RunFacts {
                label: label.into(),
                confidence: 1.0,
                decided_by: "zero-one".into(),
                window_s: 6.0,
                window_start_s: 6.0,
                exponent: Some((0.21, "tangent".into())),
                exponent_uncertainty: Some(0.38),
                exponent_verdict: "regular-law".into(),
                lines: vec![
                    line("f1", 127.69, 1.91e-5, true),
                    line("BPF", 198.63, 2.0e-8, false),
                ],
                ..RunFacts::default()
            },
            gamma_zero: None,
            two_trajectory: None,
            mass_kg: 1.63,
            damping,
        }
    }

    fn motion_claim(e: PointEvidence, status: Status) -> Claim {
        let mut c = Claim::new(
            "motion at 1.63 kg, 2500 rpm",
            &e.paper.clone(),
            "x".into(),
            false,
        );
        c.status = status;
        c.detail = Some(Box::new(e));
        c
    }

    #[test]
    fn a_period_n_claim_undamped_names_the_free_line_and_its_ratio() {
        let c = motion_claim(point("period-3", "quasi-periodic", 0.0), Status::Differs);
        let w = why(&c).unwrap();
        // 1.91e-5 / 2.0e-8 = 955
        assert!(w.contains("f1 at 127.69 Hz (1.91e-5 m)"), "{w}");
        assert!(w.contains("955.0× the strongest forced line BPF"), "{w}");
        assert!(ratio(0.01) == "1/100 of");
        assert!(w.contains("never decays"), "{w}");
    }

    #[test]
    fn a_damped_period_n_claim_gives_the_decay_time_and_the_gamma_zero_run() {
        let mut e = point("period-3", "period-1", 100.0);
        e.gamma_zero = Some(RunFacts {
            label: "period-1".into(),
            ..RunFacts::default()
        });
        let w = why(&motion_claim(e, Status::Differs)).unwrap();
        // 2M/c = 2 · 1.63 / 100 s = 32.6 ms; the 6 s before the window are 184 of them
        assert!(w.contains("2M/c = 32.6 ms (184 decay times"), "{w}");
        assert!(
            w.contains("with γ = 0 (one forcing frequency) the point gives period-1"),
            "{w}"
        );
    }

    #[test]
    fn a_fragile_claim_shows_its_checks() {
        let checks = vec![
            Check {
                change: "M − 0.2 %".into(),
                label: "undetermined".into(),
                confidence: 0.0,
            },
            Check {
                change: "M + 0.2 %".into(),
                label: "quasi-periodic".into(),
                confidence: 1.0,
            },
            Check {
                change: "x₀ = 1e-7 m".into(),
                label: "quasi-periodic".into(),
                confidence: 1.0,
            },
        ];
        let (status, robustness) = judge("quasi-periodic", "quasi-periodic", 1.0, checks);
        let mut c = motion_claim(point("quasi-periodic", "quasi-periodic", 0.0), status);
        c.robustness = robustness;
        let w = why(&c).unwrap();
        assert!(
            w.starts_with(
                "fragile: the point gives quasi-periodic but M − 0.2 % gives undetermined —"
            ),
            "{w}"
        );
        assert!(
            w.contains("2 of 3 checks confirm it (confidence 0.67)"),
            "{w}"
        );
    }

    #[test]
    fn a_chaotic_claim_gives_the_exponents_and_an_agreeing_claim_no_reason() {
        let mut e = point("chaotic", "quasi-periodic", 0.0);
        e.two_trajectory = Some(RunFacts {
            exponent: Some((20.4, "two-trajectory".into())),
            ..RunFacts::default()
        });
        let w = why(&motion_claim(e.clone(), Status::Differs)).unwrap();
        assert!(w.starts_with("the classifier finds quasi-periodic (zero-one): tangent exponent 0.21 ± 0.38 1/s (regular-law)"), "{w}");
        assert!(
            w.contains("two-trajectory exponent at the paper's step is 20.40 1/s"),
            "{w}"
        );
        assert!(why(&motion_claim(e, Status::Agrees)).is_none());
    }

    #[test]
    fn a_critical_speed_claim_gives_the_mode_it_needs() {
        let mut c = Claim::new(
            "critical speed, x (peak of x peak-to-peak, 1.42 kg)",
            "12 000 rpm",
            "7500 rpm".into(),
            false,
        );
        c.modes = Some(ModeFacts {
            f_142: (160.0, 130.0),
            critical_1x: (9600.0, 7800.0),
            ..ModeFacts::default()
        });
        let w = why(&c).unwrap();
        // 200/160 − 1 = +25.0 %
        assert!(
            w.contains("160.0 Hz at 1.42 kg and meets 1X at 9600 rpm"),
            "{w}"
        );
        assert!(w.contains("(+25.0 % from this model's)"), "{w}");
        assert!(!w.contains("left open"));
    }
}
