//! Robust verdicts (issue 31, item 5): a detail point's motion verdict checked at the
//! neighbouring values of its parameter and from a second initial state.
//!
//! Each detail point of the study is run three more times with everything else unchanged:
//! its parameter (mass or speed) × (1 − [`CHECK_STEP`]) and × (1 + [`CHECK_STEP`]), and from
//! the initial state [`SECOND_START`]. The runs' labels are compared with the point's own:
//!
//! * the verdict is **confirmed** by the checks that give its label; its confidence becomes
//!   c₀ · k / n, c₀ the classifier's confidence at the point, k the confirming checks, n the
//!   checks that ran (a verdict all checks confirm keeps c₀; one no check confirms gets 0);
//! * the claim's **status**: it agrees when the point and every check give the paper's class,
//!   differs when none of them does, and is **fragile** otherwise — its agreement with the
//!   paper turns on a 0.2 % change or on the start, so it counts neither as agreeing nor as
//!   differing. (A verdict whose label changes between two classes that both differ from the
//!   paper's is unconfirmed — its confidence drops — but the claim robustly differs.)

use std::path::{Path, PathBuf};

/// Relative step of the neighbouring parameter values: ± 0.2 %.
pub const CHECK_STEP: f64 = 0.002;

/// The second initial state [x, ẋ, y, ẏ] (m, m/s): x₀ = 1e-7 m, the case's unbalance
/// eccentricity e_u, 100 × the paper's x₀ = 1e-9 m and about 1/60 of the static drop under
/// gravity at 1.46 kg (≈ 6 µm): a different start of the same physical size as the forcing,
/// small against the motion.
pub const SECOND_START: [f64; 4] = [1e-7, 0.0, 0.0, 0.0];

/// A claim's standing against the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The finding agrees with the paper (at the point and at every check that ran).
    Agrees,
    /// The finding differs from the paper (at the point and at every check that ran).
    Differs,
    /// The point and its checks split on the paper's class: neither agreeing nor differing.
    Fragile,
}

impl Status {
    /// `agrees`, `differs` or `fragile`.
    pub fn label(self) -> &'static str {
        match self {
            Status::Agrees => "agrees",
            Status::Differs => "differs",
            Status::Fragile => "fragile",
        }
    }

    /// The status a label of [`Status::label`] names (anything else: `None`).
    pub fn parse(s: &str) -> Option<Status> {
        match s {
            "agrees" => Some(Status::Agrees),
            "differs" => Some(Status::Differs),
            "fragile" => Some(Status::Fragile),
            _ => None,
        }
    }

    /// [`Status::Agrees`] when `agrees`, else [`Status::Differs`]: a claim without checks.
    pub fn of(agrees: bool) -> Status {
        if agrees {
            Status::Agrees
        } else {
            Status::Differs
        }
    }
}

/// One check run of a detail point.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What was changed, e.g. `M − 0.2 %` or `x₀ = 1e-7 m`.
    pub change: String,
    /// The classifier's label there (`missing` when the run left no analysis).
    pub label: String,
    /// The classifier's confidence there.
    pub confidence: f64,
}

/// A verdict and its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Robustness {
    /// The checks, in the order [`check_runs`] lists them.
    pub checks: Vec<Check>,
    /// How many checks gave the point's own label.
    pub confirmed: usize,
    /// The point's confidence times the confirming share (c₀ · k / n).
    pub confidence: f64,
}

impl Robustness {
    /// Whether every check gave the point's label.
    pub fn confirmed_by_all(&self) -> bool {
        self.confirmed == self.checks.len()
    }
}

/// Whether a label is the paper's class (`quasiperiodic-n` counted as quasi-periodic).
pub fn matches_paper(label: &str, class: &str) -> bool {
    label == class || (class == "quasi-periodic" && label.starts_with("quasiperiodic"))
}

/// The status of a motion claim (the paper says `class`) whose point gave `label` with
/// `confidence`, and the robustness of that verdict, from the `checks` that ran (missing
/// ones left out: with none, the status is the point's own and the robustness `None`).
pub fn judge(
    class: &str,
    label: &str,
    confidence: f64,
    checks: Vec<Check>,
) -> (Status, Option<Robustness>) {
    let own = Status::of(matches_paper(label, class));
    let checks: Vec<Check> = checks
        .into_iter()
        .filter(|c| c.label != "missing")
        .collect();
    if checks.is_empty() {
        return (own, None);
    }
    let confirmed = checks.iter().filter(|c| c.label == label).count();
    let agreeing = checks
        .iter()
        .filter(|c| matches_paper(&c.label, class))
        .count();
    let status = match (own, agreeing) {
        (Status::Agrees, a) if a == checks.len() => Status::Agrees,
        (Status::Differs, 0) => Status::Differs,
        _ => Status::Fragile,
    };
    let share = confirmed as f64 / checks.len() as f64;
    let confidence = if confidence.is_finite() {
        confidence * share
    } else {
        confidence
    };
    (
        status,
        Some(Robustness {
            checks,
            confirmed,
            confidence,
        }),
    )
}

/// The check runs of the detail point `kind`-`value` (`mass`: `rotor.mass`, kg; `speed`:
/// `speed.rpm`): (directory under the variant's `root`, what changes, its `KEY=VALUE`
/// overrides, applied after the point's own).
pub fn check_runs(root: &Path, kind: &str, value: f64) -> Vec<(PathBuf, String, Vec<String>)> {
    let (key, symbol) = if kind == "mass" {
        ("rotor.mass", "M")
    } else {
        ("speed.rpm", "n")
    };
    let dir = root.join("checks").join(format!("{kind}-{value}"));
    let pct = CHECK_STEP * 100.0;
    // to nine decimals, so that 1.5 × 0.998 reads 1.497 (not 1.4969999999999999)
    let near = |f: f64| format!("{key}={:?}", (value * f * 1e9).round() / 1e9);
    let [x, vx, y, vy] = SECOND_START;
    vec![
        (
            dir.join("lower"),
            format!("{symbol} − {pct} %"),
            vec![near(1.0 - CHECK_STEP)],
        ),
        (
            dir.join("upper"),
            format!("{symbol} + {pct} %"),
            vec![near(1.0 + CHECK_STEP)],
        ),
        (
            dir.join("start"),
            format!("x₀ = {x:e} m"),
            vec![format!(
                "simulation.initial_state=[{x:?}, {vx:?}, {y:?}, {vy:?}]"
            )],
        ),
    ]
}

/// Directory of the γ = 0 run (`bearing.cage_kinematics = "gamma-zero"`, a single forcing
/// frequency) of the detail point `kind`-`value` under a variant's `root`.
pub fn gamma_zero_dir(root: &Path, kind: &str, value: f64) -> PathBuf {
    root.join("gamma-zero").join(format!("{kind}-{value}"))
}

/// Directory of the two-trajectory run (`analysis.lyapunov_method = "two-trajectory"`, the
/// exponent a researcher with the paper's integrator computes) of a detail point.
pub fn two_trajectory_dir(root: &Path, kind: &str, value: f64) -> PathBuf {
    root.join("two-trajectory").join(format!("{kind}-{value}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(label: &str) -> Check {
        Check {
            change: "c".into(),
            label: label.into(),
            confidence: 1.0,
        }
    }

    #[test]
    fn a_verdict_every_check_confirms_keeps_its_status_and_confidence() {
        let (s, r) = judge(
            "quasi-periodic",
            "quasi-periodic",
            0.8,
            vec![check("quasi-periodic"); 3],
        );
        assert_eq!(s, Status::Agrees);
        let r = r.unwrap();
        assert_eq!((r.confirmed, r.confidence), (3, 0.8));
        assert!(r.confirmed_by_all());
        let (s, _) = judge(
            "chaotic",
            "quasi-periodic",
            1.0,
            vec![check("quasi-periodic"); 3],
        );
        assert_eq!(s, Status::Differs);
    }

    #[test]
    fn a_check_that_changes_the_agreement_makes_the_claim_fragile() {
        // issue 31: 1.72 kg, quasi-periodic (1.00) at the point, undetermined next to it
        let checks = vec![
            check("undetermined"),
            check("quasi-periodic"),
            check("quasi-periodic"),
        ];
        let (s, r) = judge("quasi-periodic", "quasi-periodic", 1.0, checks);
        assert_eq!(s, Status::Fragile);
        let r = r.unwrap();
        // two of three confirm: 1.00 · 2/3
        assert_eq!(r.confirmed, 2);
        assert!((r.confidence - 2.0 / 3.0).abs() < 1e-15);
        // the other way round: the point differs, one check agrees
        let (s, r) = judge(
            "chaotic",
            "quasi-periodic",
            0.9,
            vec![
                check("chaotic"),
                check("quasi-periodic"),
                check("quasi-periodic"),
            ],
        );
        assert_eq!(s, Status::Fragile);
        assert!((r.unwrap().confidence - 0.6).abs() < 1e-15);
    }

    #[test]
    fn a_label_that_changes_between_two_differing_classes_still_differs() {
        let checks = vec![check("undetermined"); 3];
        let (s, r) = judge("chaotic", "quasi-periodic", 1.0, checks);
        assert_eq!(s, Status::Differs);
        let r = r.unwrap();
        assert_eq!((r.confirmed, r.confidence), (0, 0.0));
        assert!(!r.confirmed_by_all());
    }

    #[test]
    fn missing_checks_are_left_out_and_none_leaves_the_point_alone() {
        let (s, r) = judge("period-3", "period-3", 1.0, vec![check("missing"); 3]);
        assert_eq!((s, r), (Status::Agrees, None));
        let (s, r) = judge(
            "period-3",
            "period-3",
            1.0,
            vec![check("missing"), check("period-3")],
        );
        assert_eq!(s, Status::Agrees);
        assert_eq!(r.unwrap().checks.len(), 1);
        // quasiperiodic-n counts as the paper's quasi-periodic
        assert!(matches_paper("quasiperiodic-2", "quasi-periodic"));
        assert!(!matches_paper("period-2", "period-3"));
    }

    #[test]
    fn the_checks_change_one_thing_each() {
        let runs = check_runs(Path::new("/r"), "mass", 1.5);
        assert_eq!(runs.len(), 3);
        assert_eq!(runs[0].0, Path::new("/r/checks/mass-1.5/lower"));
        assert_eq!(runs[0].2, ["rotor.mass=1.497"]);
        assert_eq!(runs[1].2, ["rotor.mass=1.503"]);
        assert_eq!(runs[1].1, "M + 0.2 %");
        assert_eq!(
            runs[2].2,
            ["simulation.initial_state=[1e-7, 0.0, 0.0, 0.0]"]
        );
        let speed = check_runs(Path::new("/r"), "speed", 5000.0);
        assert_eq!(speed[0].2, ["speed.rpm=4990.0"]);
        assert_eq!(
            Status::parse(Status::Fragile.label()),
            Some(Status::Fragile)
        );
    }
}
