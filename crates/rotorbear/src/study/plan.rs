//! Grids and run lengths of one reproduction, and the runs one variant of the model needs.

use std::path::{Path, PathBuf};

/// Grids and run lengths of one reproduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// `quick` or `full`: the name of the grids, kept in the assumption table.
    pub name: &'static str,
    /// The mass sweep at 2500 rpm, as a `--param` range (kg).
    pub mass_range: &'static str,
    /// The speed sweep at 1.42 kg, as a `--param` range (rpm).
    pub speed_range: &'static str,
    /// Simulated time of a sweep run (s).
    pub duration: f64,
    /// Simulated time of a detail run (s; Figs. 8/9/13–15 and the motion claims): longer, so
    /// that the classification can settle (`undetermined` on the 2 s sweep runs of the
    /// undamped model).
    pub detail_duration: f64,
    /// Masses of the detail runs at 2500 rpm (kg; Figs. 8–9, the mass motion claims).
    pub mass_details: &'static [f64],
    /// Speeds of the detail runs at 1.42 kg (rpm; Figs. 13–15, the speed motion claims).
    pub speed_details: &'static [f64],
    /// Speeds of Fig. 4's time series at 1.5 kg (rpm).
    pub fig4_speeds: &'static [f64],
    /// Masses of Fig. 3's time series at 2500 rpm (kg).
    pub fig3_masses: &'static [f64],
}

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

const MASS_DETAILS: &[f64] = &[1.0, 1.46, 1.47, 1.48, 1.63, 1.64, 1.67, 1.69, 1.72, 2.5];
const SPEED_DETAILS: &[f64] = &[
    700.0, 1250.0, 2500.0, 3750.0, 4950.0, 5000.0, 5050.0, 7500.0, 9600.0, 10500.0, 12500.0,
    15000.0, 17500.0,
];

impl Plan {
    /// The paper's grids: 0.01 kg and 50 rpm steps, 2 s sweep runs, 12 s detail runs.
    pub const FULL: Plan = Plan {
        name: "full",
        mass_range: "rotor.mass=0.2:2.5:0.01",
        speed_range: "speed.rpm=0:20000:50",
        duration: 2.0,
        detail_duration: 12.0,
        mass_details: MASS_DETAILS,
        speed_details: SPEED_DETAILS,
        fig4_speeds: &[1000.0, 2500.0, 5000.0, 10000.0],
        fig3_masses: &[0.5, 1.0, 1.5, 2.0],
    };

    /// Coarse grids and 0.4 s runs: the whole study in seconds, for trying things out.
    pub const QUICK: Plan = Plan {
        name: "quick",
        mass_range: "rotor.mass=0.2:2.5:0.1",
        speed_range: "speed.rpm=0:20000:1000",
        duration: 0.4,
        detail_duration: 0.4,
        mass_details: MASS_DETAILS,
        speed_details: SPEED_DETAILS,
        fig4_speeds: &[1000.0, 5000.0],
        fig3_masses: &[1.0, 2.0],
    };

    /// [`Plan::QUICK`] when `quick`, else [`Plan::FULL`].
    pub fn of(quick: bool) -> &'static Plan {
        if quick {
            &Plan::QUICK
        } else {
            &Plan::FULL
        }
    }
}

/// Directory of a detail run under a variant's `root`: `details/<kind>-<value>`, `kind` being
/// `mass` (kg, at 2500 rpm) or `speed` (rpm, at 1.42 kg).
pub fn detail_dir(root: &Path, kind: &str, value: f64) -> PathBuf {
    root.join("details").join(format!("{kind}-{value}"))
}

/// Directory of one of Fig. 4's time series (1.5 kg at `rpm`) under a variant's `root`.
pub fn fig4_dir(root: &Path, rpm: f64) -> PathBuf {
    root.join("details").join(format!("fig4-{rpm}"))
}

/// Time-series decimation of the detail runs without figures (the assumption study): every
/// 1000th solver step, 30 samples per second at the paper's dt — enough to look at, nothing
/// to draw.
pub const STUDY_DECIMATION: u64 = 1000;

/// Neither the report, its claims nor a figure reads an envelope spectrum (the paper's bearing
/// has no defect for one to find): the runs skip it, and each detail run's analysis.json says
/// so (`characteristic.envelope_skipped`).
pub const NO_ENVELOPE: &str = "analysis.envelope=false";

/// One sweep of a variant.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Its directory under the variant's root (`mass` or `speed`).
    pub dir: &'static str,
    /// What it is, for progress messages, e.g. `mass study rotor.mass=0.2:2.5:0.1 at 2500 rpm`.
    pub description: String,
    /// The swept parameter as a `--param` range.
    pub parameter: &'static str,
    /// `KEY=VALUE` overrides of the variant's case, applied in order.
    pub settings: Vec<String>,
}

/// One detail run (a single simulation, analysed) of a variant.
#[derive(Debug, Clone, PartialEq)]
pub struct DetailRun {
    /// Its output directory.
    pub dir: PathBuf,
    /// `KEY=VALUE` overrides of the variant's case, applied in order.
    pub settings: Vec<String>,
}

/// The runs one variant of the study needs, in the order they run.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantRuns {
    /// The mass sweep, then the speed sweep.
    pub sweeps: Vec<SweepRun>,
    /// The detail runs, each directory once.
    pub details: Vec<DetailRun>,
    /// The runs that check and explain the detail points' verdicts, without figures: each
    /// point's neighbours and second start ([`super::robust::check_runs`]), the γ = 0 run of
    /// each period-n claim's point, and (with figures) the two-trajectory run of each chaotic
    /// claim's point.
    pub checks: Vec<DetailRun>,
    /// Every how many solver steps a detail run's time series keeps a sample.
    pub decimate: u64,
}

impl VariantRuns {
    /// The runs of the variant under `root`. With `figures` it also runs the figure-only detail
    /// runs (Figs. 3 and 4) and the speed sweep's exponent and 0–1 test; without (the
    /// assumption study) only what the claims read (no claim reads the speed sweep's motion
    /// column; the mass sweep keeps them for the chaotic-window claim).
    pub fn new(root: &Path, plan: &Plan, figures: bool) -> VariantRuns {
        let duration = format!("simulation.duration={}", plan.duration);
        let settings = |extra: &[String]| [&[duration.clone()][..], extra].concat();
        let strings = |s: &[&str]| s.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let speed_at: &[&str] = if figures {
            &["rotor.mass=1.42"]
        } else {
            &[
                "rotor.mass=1.42",
                "analysis.lyapunov=false",
                "analysis.zero_one=false",
                NO_ENVELOPE,
            ]
        };
        let sweeps = vec![
            SweepRun {
                dir: "mass",
                description: format!("mass study {} at 2500 rpm", plan.mass_range),
                parameter: plan.mass_range,
                settings: settings(&strings(&["speed.rpm=2500", NO_ENVELOPE])),
            },
            SweepRun {
                dir: "speed",
                description: format!("speed study {} at 1.42 kg", plan.speed_range),
                parameter: plan.speed_range,
                settings: settings(&strings(speed_at)),
            },
        ];
        let (fig3, fig4) = if figures {
            (plan.fig3_masses, plan.fig4_speeds)
        } else {
            (&[][..], &[][..])
        };
        let mut runs: Vec<(PathBuf, Vec<String>)> = Vec::new();
        for m in plan.mass_details.iter().chain(fig3) {
            runs.push((
                detail_dir(root, "mass", *m),
                vec![format!("rotor.mass={m}"), "speed.rpm=2500".into()],
            ));
        }
        for n in plan.speed_details {
            runs.push((
                detail_dir(root, "speed", *n),
                vec![format!("speed.rpm={n}"), "rotor.mass=1.42".into()],
            ));
        }
        for n in fig4 {
            runs.push((
                fig4_dir(root, *n),
                vec![format!("speed.rpm={n}"), "rotor.mass=1.5".into()],
            ));
        }
        // a mass of Fig. 3 that is also a detail point of Figs. 8–9 is one run (one directory)
        let mut seen = std::collections::HashSet::new();
        runs.retain(|(dir, _)| seen.insert(dir.clone()));
        let detail_duration = format!("simulation.duration={}", plan.detail_duration);
        let details: Vec<DetailRun> = runs
            .into_iter()
            .map(|(dir, at)| {
                let mut s = settings(&at);
                s.push(detail_duration.clone());
                s.push(NO_ENVELOPE.to_string());
                DetailRun { dir, settings: s }
            })
            .collect();
        // the time series of a long detail run is kept at a quarter of the solver rate
        // (7.5 kHz, ≥ 25 samples per period of the contact resonance) for the figures; the
        // study draws none: its claims read analysis.json, which the analysis computes from
        // every solver step whatever the decimation, so with --keep it writes a sparse series
        let decimate = if figures {
            (plan.detail_duration / plan.duration)
                .round()
                .clamp(1.0, 4.0) as u64
        } else {
            STUDY_DECIMATION
        };
        VariantRuns {
            sweeps,
            checks: check_runs(root, plan, &details, figures),
            details,
            decimate,
        }
    }
}

/// The paper's class at a detail point (`None` for a point no motion claim reads).
fn paper_class(kind: &str, value: f64) -> Option<&'static str> {
    let claims = if kind == "mass" {
        MASS_CLAIMS
    } else {
        SPEED_CLAIMS
    };
    claims.iter().find(|(v, _)| *v == value).map(|(_, c)| *c)
}

/// The check runs of [`VariantRuns::checks`], each a detail run's settings with its changes
/// appended.
fn check_runs(root: &Path, plan: &Plan, details: &[DetailRun], figures: bool) -> Vec<DetailRun> {
    let mut out = Vec::new();
    let points = plan
        .mass_details
        .iter()
        .map(|m| ("mass", *m))
        .chain(plan.speed_details.iter().map(|n| ("speed", *n)));
    for (kind, value) in points {
        let dir = detail_dir(root, kind, value);
        let Some(base) = details.iter().find(|d| d.dir == dir) else {
            continue;
        };
        let with = |dir: PathBuf, extra: &[String]| DetailRun {
            dir,
            settings: [&base.settings[..], extra].concat(),
        };
        for (dir, _, extra) in super::robust::check_runs(root, kind, value) {
            out.push(with(dir, &extra));
        }
        let class = paper_class(kind, value).unwrap_or("");
        if class.starts_with("period-") {
            out.push(with(
                super::robust::gamma_zero_dir(root, kind, value),
                &["bearing.cage_kinematics=gamma-zero".to_string()],
            ));
        }
        if figures && class == "chaotic" {
            out.push(with(
                super::robust::two_trajectory_dir(root, kind, value),
                &["analysis.lyapunov_method=two-trajectory".to_string()],
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_mass_that_is_also_a_detail_point_runs_once() {
        let root = Path::new("/r");
        let runs = VariantRuns::new(root, &Plan::QUICK, true);
        // 10 mass details, Fig. 3's 1.0 kg among them and 2.0 kg not; 13 speeds; 2 of Fig. 4
        assert_eq!(runs.details.len(), 10 + 1 + 13 + 2);
        let study = VariantRuns::new(root, &Plan::QUICK, false);
        assert_eq!(study.details.len(), 23);
        // 3 checks of each of the 23 points, γ = 0 at the 8 period-n points (1.63, 1.67, 1.69
        // kg; 700, 1250, 2500, 7500, 10 500 rpm), two-trajectory at the 5 chaotic ones with
        // figures only
        assert_eq!(study.checks.len(), 23 * 3 + 8);
        assert_eq!(runs.checks.len(), 23 * 3 + 8 + 5);
        let g = runs
            .checks
            .iter()
            .find(|c| c.dir == Path::new("/r/gamma-zero/mass-1.63"))
            .unwrap();
        assert_eq!(
            g.settings.last().unwrap(),
            "bearing.cage_kinematics=gamma-zero"
        );
        assert!(g.settings.contains(&"rotor.mass=1.63".to_string()));
        let mass_1 = &runs.details[0];
        assert_eq!(mass_1.dir, Path::new("/r/details/mass-1"));
        assert_eq!(
            mass_1.settings,
            [
                "simulation.duration=0.4",
                "rotor.mass=1",
                "speed.rpm=2500",
                "simulation.duration=0.4",
                "analysis.envelope=false"
            ]
        );
    }

    #[test]
    fn the_study_keeps_a_sparse_series_and_the_report_a_quarter_rate_one() {
        let root = Path::new("/r");
        assert_eq!(VariantRuns::new(root, &Plan::FULL, true).decimate, 4);
        assert_eq!(VariantRuns::new(root, &Plan::QUICK, true).decimate, 1);
        assert_eq!(
            VariantRuns::new(root, &Plan::FULL, false).decimate,
            STUDY_DECIMATION
        );
    }
}
