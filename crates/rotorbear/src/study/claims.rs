//! The paper's claims of Section 3, judged on one variant's outputs (the directory its
//! [`super::VariantRuns`] filled), with fixed thresholds: none is tuned per variant.

use super::plan::detail_dir;
use crate::{Error, Result};
use std::path::Path;

/// Motion classes the paper reports at its detail masses (kg, 2500 rpm; Section 3;
/// "quasiperiodic-n" is compared as quasi-periodic).
pub const MASS_CLAIMS: &[(f64, &str)] = &[
    (1.0, "quasi-periodic"),
    (1.46, "chaotic"),
    (1.47, "quasi-periodic"),
    (1.48, "chaotic"),
    (1.63, "period-3"),
    (1.64, "chaotic"),
    (1.67, "period-3"),
    (1.69, "period-4"),
    (1.72, "quasi-periodic"),
    (2.5, "quasi-periodic"),
];

/// Motion classes the paper reports at its detail speeds (rpm, 1.42 kg).
pub const SPEED_CLAIMS: &[(f64, &str)] = &[
    (700.0, "period-4"),
    (1250.0, "period-3"),
    (2500.0, "period-2"),
    (3750.0, "quasi-periodic"),
    (4950.0, "quasi-periodic"),
    (5000.0, "chaotic"),
    (5050.0, "quasi-periodic"),
    (7500.0, "period-1"),
    (9600.0, "chaotic"),
    (10500.0, "period-1"),
    (12500.0, "quasi-periodic"),
    (15000.0, "quasi-periodic"),
    (17500.0, "quasi-periodic"),
];

/// One claim of the paper and what a variant's runs found.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// The claim, e.g. `elastoplastic onset mass (2500 rpm)`.
    pub statement: String,
    /// The paper's value, e.g. `1.46 kg`.
    pub paper: String,
    /// What the runs found, with its unit, e.g. `1.46 kg`.
    pub found: String,
    /// Whether the finding agrees with the paper within the claim's threshold.
    pub agrees: bool,
}

/// One row of a sweep's points table, the columns the claims read.
#[derive(Debug, Clone)]
struct Point {
    param: f64,
    x_pp: f64,
    y_pp: f64,
    balls: u32,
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
    Ok((0..table.rows())
        .map(|i| Point {
            param: param[i],
            x_pp: x_pp[i],
            y_pp: y_pp[i],
            balls: u32::try_from(balls[i]).unwrap_or(0),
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

/// A detail run's classification as its analysis.json holds it.
struct Motion {
    label: String,
    confidence: f64,
    decided_by: String,
}

impl Motion {
    fn of(dir: &Path) -> Motion {
        std::fs::read_to_string(dir.join("analysis.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| {
                let c = &v["classification"];
                Some(Motion {
                    label: c["label"].as_str()?.to_string(),
                    confidence: c["confidence"].as_f64().unwrap_or(f64::NAN),
                    decided_by: c["decided_by"].as_str().unwrap_or("").to_string(),
                })
            })
            .unwrap_or_else(|| Motion {
                label: "missing".into(),
                confidence: f64::NAN,
                decided_by: String::new(),
            })
    }

    fn text(&self) -> String {
        let (label, confidence) = (&self.label, self.confidence);
        if self.decided_by.is_empty() {
            format!("{label} (confidence {confidence:.2})")
        } else {
            format!("{label} (confidence {confidence:.2}, {})", self.decided_by)
        }
    }
}

/// The claims, evaluated on one variant's outputs under `root` (its `mass/` and `speed/`
/// sweeps and `details/` runs), in the report's order.
pub fn claims(root: &Path) -> Result<Vec<Claim>> {
    let mass = read_points(&root.join("mass"), "rotor.mass")?;
    let speed = read_points(&root.join("speed"), "speed.rpm")?;
    let mut out = Vec::new();
    let mut push = |statement: &str, paper: &str, found: String, agrees: bool| {
        out.push(Claim {
            statement: statement.to_string(),
            paper: paper.to_string(),
            found,
            agrees,
        })
    };
    spectral_claims(root, &mut push);
    mass_claims(&mass, &mut push);
    speed_claims(&speed, &mut push);
    for (sweep, claims, at) in [
        ("mass", MASS_CLAIMS, "kg, 2500 rpm"),
        ("speed", SPEED_CLAIMS, "rpm, 1.42 kg"),
    ] {
        for (value, class) in claims {
            let got = Motion::of(&detail_dir(root, sweep, *value));
            push(
                &format!("motion at {value} {at}"),
                class,
                got.text(),
                got.label == *class,
            );
        }
    }
    Ok(out)
}

/// A judged claim handed to the list: (claim, paper's value, found, agrees).
type Push<'a> = dyn FnMut(&str, &str, String, bool) + 'a;

/// Pushes the claim `claim` (the paper says `paper`) about a value the study may not find:
/// shown by `show`, or as `none` when not found; it holds when found and `holds` of it.
fn push_found(
    push: &mut Push,
    claim: &str,
    paper: &str,
    found: Option<f64>,
    show: impl Fn(f64) -> String,
    none: &str,
    holds: impl Fn(f64) -> bool,
) {
    push(
        claim,
        paper,
        found.map(show).unwrap_or_else(|| none.into()),
        found.is_some_and(holds),
    );
}

fn spectral_claims(root: &Path, push: &mut Push) {
    let lines = dominant_lines(&detail_dir(root, "mass", 1.46));
    for (label, paper) in [
        ("BPF", 198.0),
        ("2BPF", 396.0),
        ("3BPF", 594.0),
        ("1X", 41.6),
    ] {
        let f = lines.iter().find(|(_, l)| l == label).map(|(f, _)| *f);
        push_found(
            push,
            &format!("spectral line {label} at 2500 rpm (M = 1.46 kg)"),
            &format!("{paper} Hz"),
            f,
            |f| format!("{f:.2} Hz"),
            "not among the dominant lines",
            |f| (f - paper).abs() <= 0.01 * paper,
        );
    }
}

fn mass_claims(mass: &[Point], push: &mut Push) {
    let onset = mass.iter().find(|r| r.balls > 0).map(|r| r.param);
    push_found(
        push,
        "elastoplastic onset mass (2500 rpm)",
        "1.46 kg",
        onset,
        |m| format!("{m:.2} kg"),
        "none up to 2.5 kg",
        |m| (m - 1.46).abs() <= 0.011,
    );
    let elastic_below = mass
        .iter()
        .filter(|r| r.param < 1.455)
        .all(|r| r.balls == 0);
    push(
        "all balls elastic for 0.2–1.45 kg",
        "yes",
        if elastic_below {
            "yes".into()
        } else {
            "no".into()
        },
        elastic_below,
    );
    let window: Vec<&Point> = mass
        .iter()
        .filter(|r| (1.475..=1.625).contains(&r.param))
        .collect();
    let chaotic = window.iter().filter(|r| r.motion == "chaotic").count();
    push(
        "chaotic window 1.48–1.62 kg",
        "chaotic throughout",
        format!("{chaotic} of {} grid masses chaotic", window.len()),
        !window.is_empty() && chaotic * 10 >= window.len() * 8,
    );
    let ry = argmax(
        &mass
            .iter()
            .filter(|r| r.param <= 1.3)
            .cloned()
            .collect::<Vec<_>>(),
        |r| r.y_pp,
    );
    push(
        "y resonance (peak of y peak-to-peak, masses ≤ 1.3 kg)",
        "0.92 kg",
        format!("{ry:.2} kg"),
        (ry - 0.92).abs() <= 0.05,
    );
    let rx = argmax(mass, |r| r.x_pp);
    push(
        "x resonance (peak of x peak-to-peak)",
        "1.66 kg",
        format!("{rx:.2} kg"),
        (rx - 1.66).abs() <= 0.05,
    );
}

fn speed_claims(speed: &[Point], push: &mut Push) {
    let cx = argmax(speed, |r| r.x_pp);
    let cy = argmax(speed, |r| r.y_pp);
    push(
        "critical speed, x (peak of x peak-to-peak, 1.42 kg)",
        "12 000 rpm",
        format!("{cx:.0} rpm"),
        (cx - 12000.0).abs() <= 250.0,
    );
    push(
        "critical speed, y (peak of y peak-to-peak, 1.42 kg)",
        "10 050 rpm",
        format!("{cy:.0} rpm"),
        (cy - 10050.0).abs() <= 250.0,
    );
    let first = speed.iter().find(|r| r.balls > 0).map(|r| r.param);
    push_found(
        push,
        "first elastoplastic ball (1.42 kg)",
        "4950 rpm",
        first,
        |s| format!("{s:.0} rpm"),
        "none up to 20 000 rpm",
        |s| (s - 4950.0).abs() <= 50.0,
    );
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
    push_found(
        push,
        "elastoplastic contact at every speed from",
        "9600 rpm",
        from,
        |s| format!("{s:.0} rpm"),
        "never",
        |s| (s - 9600.0).abs() <= 100.0,
    );
}
