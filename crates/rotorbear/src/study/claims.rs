//! The paper's claims of Section 3, judged on one variant's outputs (the directory its
//! [`super::VariantRuns`] filled), with fixed thresholds: none is tuned per variant.

use super::evidence::{PointEvidence, RunFacts, VariantFacts};
use super::modefacts::ModeFacts;
use super::plan::detail_dir;
use super::robust::{self, Check, Robustness, Status};
use crate::{Error, Result};
use std::path::Path;

pub use super::plan::{MASS_CLAIMS, SPEED_CLAIMS};

/// One claim of the paper and what a variant's runs found.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// The claim, e.g. `elastoplastic onset mass (2500 rpm)`.
    pub statement: String,
    /// The paper's value, e.g. `1.46 kg`.
    pub paper: String,
    /// What the runs found, with its unit, e.g. `1.46 kg`.
    pub found: String,
    /// Whether the finding agrees with the paper within the claim's threshold (and, for a
    /// motion claim, at every check: `status == Status::Agrees`).
    pub agrees: bool,
    /// Agrees, differs, or (a motion claim whose checks split on the paper's class) fragile.
    pub status: Status,
    /// A motion claim's checks ([`robust`]), when they ran.
    pub robustness: Option<Robustness>,
    /// The evidence a reason is drawn from: the detail run the claim reads (motion claims;
    /// the 1.46 kg run for the spectral lines; the 1.48 kg run for the chaotic window).
    pub detail: Option<Box<PointEvidence>>,
    /// What the sweep the claim reads says (grid step, the classes of the window, Q).
    pub sweep: Option<SweepFacts>,
    /// The linearised modes of the variant (resonance and critical-speed claims).
    pub modes: Option<ModeFacts>,
}

/// What a sweep says about a claim read from it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepFacts {
    /// The grid step of the swept parameter.
    pub step: f64,
    /// The classes of the grid points the claim reads, with their counts (most first).
    pub motions: Vec<(String, usize)>,
    /// The largest Q (interference over the elastic limit; elastoplastic above 1) at the
    /// grid point nearest the paper's value: (that grid value, Q).
    pub q_at_paper: Option<(f64, f64)>,
    /// How many grid points from the paper's value on have an elastoplastic ball, of how many.
    pub elastoplastic_from_paper: (usize, usize),
    /// The peak-to-peak (x, y) maximum the claim found, m.
    pub peak_to_peak: Option<f64>,
}

impl Claim {
    /// A claim judged without checks or evidence.
    pub fn new(statement: &str, paper: &str, found: String, agrees: bool) -> Claim {
        Claim {
            statement: statement.to_string(),
            paper: paper.to_string(),
            found,
            agrees,
            status: Status::of(agrees),
            robustness: None,
            detail: None,
            sweep: None,
            modes: None,
        }
    }
}

/// One row of a sweep's points table, the columns the claims read.
#[derive(Debug, Clone)]
struct Point {
    param: f64,
    x_pp: f64,
    y_pp: f64,
    balls: u32,
    max_q: f64,
    motion: String,
}

fn read_points(dir: &Path, key: &str) -> Result<Vec<Point>> {
    let table = crate::sweep::read_points(dir)?;
    let missing = |column: &str| Error::MissingColumn {
        path: dir.join("points.csv").display().to_string(),
        column: column.to_string(),
    };
    let floats = |n: &str| table.floats(n).ok_or_else(|| missing(n));
    let (param, x_pp, y_pp) = (floats(key)?, floats("x_pp")?, floats("y_pp")?);
    let balls = table
        .ints("max_elastoplastic_balls")
        .ok_or_else(|| missing("max_elastoplastic_balls"))?;
    let motion = table.texts("motion").ok_or_else(|| missing("motion"))?;
    let max_q = table
        .floats("max_q")
        .map(<[f64]>::to_vec)
        .unwrap_or_else(|| vec![f64::NAN; table.rows()]);
    Ok((0..table.rows())
        .map(|i| Point {
            param: param[i],
            x_pp: x_pp[i],
            y_pp: y_pp[i],
            balls: u32::try_from(balls[i]).unwrap_or(0),
            max_q: max_q[i],
            motion: motion[i].clone(),
        })
        .collect())
}

fn argmax(rows: &[Point], f: impl Fn(&Point) -> f64) -> f64 {
    rows.iter()
        .filter(|r| f(r).is_finite())
        .max_by(|a, b| f(a).total_cmp(&f(b)))
        .map(|r| r.param)
        .unwrap_or(f64::NAN)
}

fn dominant_lines(dir: &Path) -> Vec<(f64, String)> {
    std::fs::read_to_string(dir.join("analysis.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| {
            v["spectrum"]["dominant_lines"].as_array().map(|a| {
                a.iter()
                    .map(|l| {
                        (
                            l["frequency_hz"].as_f64().unwrap_or(f64::NAN),
                            l["label"].as_str().unwrap_or("").to_string(),
                        )
                    })
                    .collect()
            })
        })
        .unwrap_or_default()
}

/// How a motion cell reads: `label (confidence c, methods)`.
fn motion_text(f: &RunFacts, confidence: f64) -> String {
    if f.decided_by.is_empty() {
        format!("{} (confidence {confidence:.2})", f.label)
    } else {
        format!("{} (confidence {confidence:.2}, {})", f.label, f.decided_by)
    }
}

/// The evidence of the detail point `kind`-`value` of the variant under `root`.
fn point_evidence(
    root: &Path,
    kind: &str,
    value: f64,
    paper: &str,
    facts: &VariantFacts,
) -> PointEvidence {
    let (mass_kg, damping) = match &facts.case {
        Some(c) => (
            if kind == "mass" { value } else { c.rotor.mass },
            c.rotor.damping,
        ),
        None => (f64::NAN, f64::NAN),
    };
    let optional = |dir: std::path::PathBuf| {
        let f = RunFacts::read(&dir);
        (f.label != "missing").then_some(f)
    };
    PointEvidence {
        kind: kind.to_string(),
        value,
        paper: paper.to_string(),
        run: RunFacts::read(&detail_dir(root, kind, value)),
        gamma_zero: optional(robust::gamma_zero_dir(root, kind, value)),
        two_trajectory: optional(robust::two_trajectory_dir(root, kind, value)),
        mass_kg,
        damping,
    }
}

/// The motion claim at the detail point `kind`-`value` (the paper says `class`), judged with
/// its checks.
fn motion_claim(
    root: &Path,
    kind: &str,
    value: f64,
    class: &str,
    at: &str,
    facts: &VariantFacts,
) -> Claim {
    let e = point_evidence(root, kind, value, class, facts);
    let checks = robust::check_runs(root, kind, value)
        .into_iter()
        .map(|(dir, change, _)| {
            let f = RunFacts::read(&dir);
            Check {
                change,
                label: f.label,
                confidence: f.confidence,
            }
        })
        .collect();
    let (status, robustness) = robust::judge(class, &e.run.label, e.run.confidence, checks);
    let confidence = robustness
        .as_ref()
        .map_or(e.run.confidence, |r| r.confidence);
    let mut c = Claim::new(
        &format!("motion at {value} {at}"),
        class,
        motion_text(&e.run, confidence),
        status == Status::Agrees,
    );
    c.status = status;
    c.robustness = robustness;
    c.detail = Some(Box::new(e));
    c
}

/// The claims, evaluated on one variant's outputs under `root` (its `mass/` and `speed/`
/// sweeps, `details/` runs and, where they ran, the `checks/`, `gamma-zero/` and
/// `two-trajectory/` runs), in the report's order. Each carries the evidence its reason is
/// drawn from; the variant's `case.toml` gives the modes and the damping.
pub fn claims(root: &Path) -> Result<Vec<Claim>> {
    let mass = read_points(&root.join("mass"), "rotor.mass")?;
    let speed = read_points(&root.join("speed"), "speed.rpm")?;
    let facts = VariantFacts::read(root);
    let mut out = Vec::new();
    spectral_claims(root, &facts, &mut out);
    mass_claims(root, &mass, &facts, &mut out);
    speed_claims(&speed, &mut out);
    for c in out
        .iter_mut()
        .filter(|c| c.statement.contains("resonance") || c.statement.contains("critical speed"))
    {
        c.modes = facts.modes;
    }
    for (sweep, claims, at) in [
        ("mass", MASS_CLAIMS, "kg, 2500 rpm"),
        ("speed", SPEED_CLAIMS, "rpm, 1.42 kg"),
    ] {
        for (value, class) in claims {
            out.push(motion_claim(root, sweep, *value, class, at, &facts));
        }
    }
    Ok(out)
}

/// A claim about a value the study may not find: shown by `show`, or as `none` when not
/// found; it holds when found and `holds` of it.
fn found_claim(
    claim: &str,
    paper: &str,
    found: Option<f64>,
    show: impl Fn(f64) -> String,
    none: &str,
    holds: impl Fn(f64) -> bool,
) -> Claim {
    Claim::new(
        claim,
        paper,
        found.map(show).unwrap_or_else(|| none.into()),
        found.is_some_and(holds),
    )
}

fn spectral_claims(root: &Path, facts: &VariantFacts, out: &mut Vec<Claim>) {
    let dir = detail_dir(root, "mass", 1.46);
    let lines = dominant_lines(&dir);
    let evidence = point_evidence(root, "mass", 1.46, "chaotic", facts);
    for (label, paper) in [
        ("BPF", 198.0),
        ("2BPF", 396.0),
        ("3BPF", 594.0),
        ("1X", 41.6),
    ] {
        let f = lines.iter().find(|(_, l)| l == label).map(|(f, _)| *f);
        let mut c = found_claim(
            &format!("spectral line {label} at 2500 rpm (M = 1.46 kg)"),
            &format!("{paper} Hz"),
            f,
            |f| format!("{f:.2} Hz"),
            "not among the dominant lines",
            |f| (f - paper).abs() <= 0.01 * paper,
        );
        c.detail = Some(Box::new(evidence.clone()));
        out.push(c);
    }
}

/// The step of a sweep's grid (NaN with fewer than two points).
fn grid_step(rows: &[Point]) -> f64 {
    match rows {
        [a, b, ..] => b.param - a.param,
        _ => f64::NAN,
    }
}

/// The sweep facts of an elastoplastic-contact claim with the paper's value `paper`.
fn contact_facts(rows: &[Point], paper: f64) -> SweepFacts {
    let near = rows
        .iter()
        .min_by(|a, b| (a.param - paper).abs().total_cmp(&(b.param - paper).abs()));
    let from: Vec<&Point> = rows.iter().filter(|r| r.param >= paper - 1e-9).collect();
    SweepFacts {
        step: grid_step(rows),
        q_at_paper: near.map(|r| (r.param, r.max_q)),
        elastoplastic_from_paper: (from.iter().filter(|r| r.balls > 0).count(), from.len()),
        ..SweepFacts::default()
    }
}

fn mass_claims(root: &Path, mass: &[Point], facts: &VariantFacts, out: &mut Vec<Claim>) {
    let onset = mass.iter().find(|r| r.balls > 0).map(|r| r.param);
    let mut c = found_claim(
        "elastoplastic onset mass (2500 rpm)",
        "1.46 kg",
        onset,
        |m| format!("{m:.2} kg"),
        "none up to 2.5 kg",
        |m| (m - 1.46).abs() <= 0.011,
    );
    c.sweep = Some(contact_facts(mass, 1.46));
    out.push(c);
    let elastic_below = mass
        .iter()
        .filter(|r| r.param < 1.455)
        .all(|r| r.balls == 0);
    let mut c = Claim::new(
        "all balls elastic for 0.2–1.45 kg",
        "yes",
        if elastic_below { "yes" } else { "no" }.into(),
        elastic_below,
    );
    c.sweep = Some(contact_facts(mass, 1.45));
    out.push(c);
    let window: Vec<&Point> = mass
        .iter()
        .filter(|r| (1.475..=1.625).contains(&r.param))
        .collect();
    let chaotic = window.iter().filter(|r| r.motion == "chaotic").count();
    let mut c = Claim::new(
        "chaotic window 1.48–1.62 kg",
        "chaotic throughout",
        format!("{chaotic} of {} grid masses chaotic", window.len()),
        !window.is_empty() && chaotic * 10 >= window.len() * 8,
    );
    let mut motions: Vec<(String, usize)> = Vec::new();
    for r in &window {
        match motions.iter_mut().find(|(m, _)| *m == r.motion) {
            Some((_, n)) => *n += 1,
            None => motions.push((r.motion.clone(), 1)),
        }
    }
    motions.sort_by_key(|m| std::cmp::Reverse(m.1));
    c.sweep = Some(SweepFacts {
        step: grid_step(mass),
        motions,
        ..SweepFacts::default()
    });
    c.detail = Some(Box::new(point_evidence(
        root, "mass", 1.48, "chaotic", facts,
    )));
    out.push(c);
    let low: Vec<Point> = mass.iter().filter(|r| r.param <= 1.3).cloned().collect();
    let ry = argmax(&low, |r| r.y_pp);
    let mut c = Claim::new(
        "y resonance (peak of y peak-to-peak, masses ≤ 1.3 kg)",
        "0.92 kg",
        format!("{ry:.2} kg"),
        (ry - 0.92).abs() <= 0.05,
    );
    c.sweep = Some(peak_facts(&low, |r| r.y_pp));
    out.push(c);
    let rx = argmax(mass, |r| r.x_pp);
    let mut c = Claim::new(
        "x resonance (peak of x peak-to-peak)",
        "1.66 kg",
        format!("{rx:.2} kg"),
        (rx - 1.66).abs() <= 0.05,
    );
    c.sweep = Some(peak_facts(mass, |r| r.x_pp));
    out.push(c);
}

/// The sweep facts of a peak-to-peak maximum.
fn peak_facts(rows: &[Point], f: impl Fn(&Point) -> f64) -> SweepFacts {
    SweepFacts {
        step: grid_step(rows),
        peak_to_peak: rows
            .iter()
            .map(&f)
            .filter(|v| v.is_finite())
            .reduce(f64::max),
        ..SweepFacts::default()
    }
}

fn speed_claims(speed: &[Point], out: &mut Vec<Claim>) {
    let cx = argmax(speed, |r| r.x_pp);
    let cy = argmax(speed, |r| r.y_pp);
    let mut c = Claim::new(
        "critical speed, x (peak of x peak-to-peak, 1.42 kg)",
        "12 000 rpm",
        format!("{cx:.0} rpm"),
        (cx - 12000.0).abs() <= 250.0,
    );
    c.sweep = Some(peak_facts(speed, |r| r.x_pp));
    out.push(c);
    let mut c = Claim::new(
        "critical speed, y (peak of y peak-to-peak, 1.42 kg)",
        "10 050 rpm",
        format!("{cy:.0} rpm"),
        (cy - 10050.0).abs() <= 250.0,
    );
    c.sweep = Some(peak_facts(speed, |r| r.y_pp));
    out.push(c);
    let first = speed.iter().find(|r| r.balls > 0).map(|r| r.param);
    let mut c = found_claim(
        "first elastoplastic ball (1.42 kg)",
        "4950 rpm",
        first,
        |s| format!("{s:.0} rpm"),
        "none up to 20 000 rpm",
        |s| (s - 4950.0).abs() <= 50.0,
    );
    c.sweep = Some(contact_facts(speed, 4950.0));
    out.push(c);
    // the smallest speed from which every grid speed has an elastoplastic ball
    let from = match speed.last() {
        Some(last) if last.balls > 0 => {
            let i = speed
                .iter()
                .rposition(|r| r.balls == 0)
                .map(|i| i + 1)
                .unwrap_or(0);
            Some(speed[i].param)
        }
        _ => None,
    };
    let mut c = found_claim(
        "elastoplastic contact at every speed from",
        "9600 rpm",
        from,
        |s| format!("{s:.0} rpm"),
        "never",
        |s| (s - 9600.0).abs() <= 100.0,
    );
    c.sweep = Some(contact_facts(speed, 9600.0));
    out.push(c);
}
