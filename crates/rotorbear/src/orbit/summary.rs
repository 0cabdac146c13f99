//! The rotor's periodic orbits as the command line and the Python package use them: one orbit
//! of a case ([`rotor_orbit`]) or a branch over a case key ([`rotor_branch`]), each point
//! summarised by its amplitudes, multipliers and contact switches ([`OrbitSummary`]), and the
//! branch as a table ([`branch_table`], `branch.csv`).
//!
//! The first guess is the static equilibrium at t = 0 (cage angle 0, zero velocity; from
//! [`crate::modes::linear_modes`]), optionally followed by a brute-force run of
//! [`RotorSettings::settle_periods`] forcing periods on the shooting grid. The state is scaled by
//! 1 µm and 1 mm/s in the Newton residual and the arclength.
//!
//! Grazing: between two neighbouring points of a branch the number of contact-regime switches
//! per orbit (all balls; a loss or gain of contact, or a Q = 1.78 / 21 / 400 crossing, sampled
//! at every integration step) can only change where a switching function touches its level
//! tangentially — a ball reaching contact onset or a regime boundary with zero normal velocity,
//! a grazing bifurcation of the non-smooth system (Leine & Nijmeijer 2004, ch. 8). Such an
//! interval is labelled `grazing` on its second point.

use super::rotor::{forcing_period, RotorFamily};
use super::{
    continue_orbit, shoot, waveform, Bifurcation, ContinuationSettings, FamilyError, OrbitError,
    PeriodicFamily, PeriodicOrbit, ShootingSettings, Stop,
};
use crate::bearing::Kinematics;
use crate::case::Case;
use crate::contact::Regime;
use crate::model::{RotorBearing, RotorFault};
use crate::solver::OdeSystem;
use crate::tables::{Cell, ColumnType, Table, TableSchema};
use thiserror::Error;

/// How the rotor's orbits are shot and continued.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSettings {
    /// RK4 steps per ball passage 1/BPF (the forcing period holds a whole number of them).
    pub steps_per_passage: u64,
    /// Forcing periods per orbit (1: period-1; 2: period-2; …).
    pub periods: u32,
    /// Brute-force forcing periods from the static equilibrium before Newton starts.
    pub settle_periods: u32,
    /// Newton tolerance on the scaled residual (units 1 µm, 1 mm/s).
    pub tolerance: f64,
    /// Most points on a branch.
    pub max_points: usize,
}

impl Default for RotorSettings {
    /// 400 steps per ball passage, period 1, no settling, tolerance 1e-9, 2000 points.
    fn default() -> Self {
        RotorSettings {
            steps_per_passage: 400,
            periods: 1,
            settle_periods: 0,
            tolerance: 1e-9,
            max_points: 2000,
        }
    }
}

/// The state scales (m, m/s, m, m/s) of the rotor's Newton residual and arclength.
pub const STATE_SCALE: [f64; 4] = [1e-6, 1e-3, 1e-6, 1e-3];

/// One periodic orbit of the rotor, summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitSummary {
    /// The orbit (state at t = 0, monodromy, multipliers by decreasing modulus, stability).
    pub orbit: PeriodicOrbit<4>,
    /// Mean of x over the orbit (m).
    pub x_mean: f64,
    /// Mean of y over the orbit (m).
    pub y_mean: f64,
    /// Smallest and largest x over the orbit (m).
    pub x_range: (f64, f64),
    /// Smallest and largest y over the orbit (m).
    pub y_range: (f64, f64),
    /// Largest Q of any ball over the orbit.
    pub max_q: f64,
    /// Contact-regime switches per orbit, all balls (see the module docs).
    pub regime_switches: u64,
    /// Of those, contact gains and losses.
    pub contact_switches: u64,
}

impl OrbitSummary {
    /// Peak-to-peak of x (m).
    pub fn x_pp(&self) -> f64 {
        self.x_range.1 - self.x_range.0
    }

    /// Peak-to-peak of y (m).
    pub fn y_pp(&self) -> f64 {
        self.y_range.1 - self.y_range.0
    }

    /// Whether every multiplier lies on the unit circle to 1e-9 (an undamped rotor: neither
    /// attracting nor repelling, Liouville's |∏μ| = 1).
    pub fn neutral(&self) -> bool {
        self.orbit
            .multipliers
            .iter()
            .all(|m| (m.modulus() - 1.0).abs() < 1e-9)
    }

    /// Asymptotically stable: every |μ| < 1 and not [`OrbitSummary::neutral`] (an undamped
    /// rotor's multipliers sit on the unit circle; the integrator's own dissipation, ~1e-12
    /// per period, must not make it "stable").
    pub fn stable(&self) -> bool {
        self.orbit.stable && !self.neutral()
    }

    /// `stable`, `unstable`, or `neutral` (every |μ| = 1 to 1e-9).
    pub fn stability(&self) -> &'static str {
        if self.stable() {
            "stable"
        } else if self.neutral() {
            "neutral"
        } else {
            "unstable"
        }
    }
}

/// Why the rotor's orbit or branch could not be computed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RotorOrbitError {
    /// The case has no periodic orbit, or does not build a model (an input error).
    #[error("{0}")]
    Refused(#[from] FamilyError),
    /// The orbit could not be computed; `tried` says from where and how.
    #[error("{source}; tried: {tried}")]
    Orbit {
        /// The shooting or continuation failure (it names the parameter value).
        source: OrbitError<RotorFault>,
        /// What was tried.
        tried: String,
    },
    /// The branch turned back and left the range past its start.
    #[error("the branch in {key} folded back and left the range past its start {start} (last point {key} = {parameter}); continue from the other end or widen the range")]
    FoldedBack {
        /// The continued key.
        key: String,
        /// Its value at the last point kept.
        parameter: f64,
        /// The start of the range.
        start: f64,
    },
    /// The branch filled its points before reaching the end of the range.
    #[error("the branch in {key} holds {max_points} points (the most allowed) at {key} = {parameter}, short of the end {end}")]
    MaxPoints {
        /// The continued key.
        key: String,
        /// Its value at the last point kept.
        parameter: f64,
        /// The most points allowed.
        max_points: usize,
        /// The end of the range.
        end: f64,
    },
}

/// The steps per forcing period: `steps_per_passage` times the ball passages in it.
fn shooting_settings(case: &Case, s: &RotorSettings) -> Result<ShootingSettings<4>, FamilyError> {
    let period = forcing_period(case)?;
    let k = Kinematics::new(&case.bearing, case.speed.rpm);
    let passages = (period * k.ball_pass_frequency()).round().max(1.0) as u64;
    let mut shooting =
        ShootingSettings::new(s.steps_per_passage * passages).with_periods(s.periods);
    shooting.scale = STATE_SCALE;
    shooting.tolerance = s.tolerance;
    Ok(shooting)
}

/// The static equilibrium of `case` at t = 0 (cage angle 0) with zero velocity, or the origin
/// when the case has no gravity load to find one under.
pub fn static_state(case: &Case) -> [f64; 4] {
    match crate::modes::linear_modes(case, 1) {
        Ok(m) => {
            let d = m.positions[0].displacement_m;
            [d.x, 0.0, d.y, 0.0]
        }
        Err(_) => [0.0; 4],
    }
}

/// The first guess at `parameter` and a description of it.
fn first_guess<F: PeriodicFamily<4>>(
    family: &F,
    case: &Case,
    parameter: f64,
    shooting: &ShootingSettings<4>,
    s: &RotorSettings,
) -> Result<([f64; 4], String), OrbitError<super::shooting::FaultOf<4, F>>> {
    let x0 = static_state(case);
    let mut tried = format!(
        "Newton from the static equilibrium (x {:.4e} m, y {:.4e} m)",
        x0[0], x0[2]
    );
    if s.settle_periods == 0 {
        return Ok((x0, tried));
    }
    let settled = super::brute_force(
        family,
        parameter,
        x0,
        shooting.steps_per_period,
        s.settle_periods * shooting.periods,
    )?;
    tried.push_str(&format!(
        " after {} brute-force forcing periods",
        s.settle_periods * shooting.periods
    ));
    Ok((settled, tried))
}

/// The advice appended to a failure's `tried`.
fn advice(s: &RotorSettings) -> String {
    format!(
        "{} RK4 steps per ball passage, tolerance {:.1e}; with damping, --settle N (brute-force periods first) may bring the guess into Newton's reach",
        s.steps_per_passage, s.tolerance
    )
}

/// The periodic orbit of `case` (validated), from its static equilibrium (see the module docs).
pub fn rotor_orbit(case: &Case, s: &RotorSettings) -> Result<OrbitSummary, RotorOrbitError> {
    let family = RotorFamily::fixed(case)?;
    let shooting = shooting_settings(case, s)?;
    let failed = |source, tried: &str| RotorOrbitError::Orbit {
        source,
        tried: format!("{tried}; {}", advice(s)),
    };
    let (guess, tried) = first_guess(&family, case, 0.0, &shooting, s)
        .map_err(|e| failed(e, "brute-force settling"))?;
    let orbit = shoot(&family, 0.0, guess, &shooting).map_err(|e| failed(e, &tried))?;
    summarise(&family, orbit, &shooting).map_err(|e| failed(e, "the orbit's waveform"))
}

/// The amplitudes, Q and regime switches of `orbit` from its waveform at every step.
pub fn summarise<F: PeriodicFamily<4, System = RotorBearing>>(
    family: &F,
    orbit: PeriodicOrbit<4>,
    shooting: &ShootingSettings<4>,
) -> Result<OrbitSummary, OrbitError<RotorFault>> {
    let samples = shooting.steps_per_period * u64::from(orbit.periods);
    let states = waveform(family, &orbit, shooting, samples)?;
    let mut model = super::shooting::family_system(family, orbit.parameter)?;
    let (mut xr, mut yr) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    let (mut sx, mut sy, mut max_q) = (0.0, 0.0, 0.0f64);
    let (mut regime_switches, mut contact_switches) = (0, 0);
    let mut first: Vec<Regime> = Vec::new();
    let mut previous: Vec<Regime> = Vec::new();
    let mut d = [0.0; 4];
    let dt = orbit.period / samples as f64;
    let mut count = |a: &[Regime], b: &[Regime]| {
        for (p, q) in a.iter().zip(b) {
            if p != q {
                regime_switches += 1;
                if (*p == Regime::NoContact) != (*q == Regime::NoContact) {
                    contact_switches += 1;
                }
            }
        }
    };
    for (k, y) in states.iter().enumerate() {
        let t = k as f64 * dt;
        model.rhs(t, y, &mut d).map_err(|fault| OrbitError::Rhs {
            parameter: orbit.parameter,
            time: t,
            fault,
        })?;
        let regimes: Vec<Regime> = model.balls().iter().map(|b| b.regime).collect();
        max_q = max_q.max(model.max_q());
        if k == 0 {
            first.clone_from(&regimes);
        } else {
            count(&previous, &regimes);
        }
        previous = regimes;
        (sx, sy) = (sx + y[0], sy + y[2]);
        xr = (xr.0.min(y[0]), xr.1.max(y[0]));
        yr = (yr.0.min(y[2]), yr.1.max(y[2]));
    }
    count(&previous, &first);
    let n = states.len() as f64;
    Ok(OrbitSummary {
        orbit,
        x_mean: sx / n,
        y_mean: sy / n,
        x_range: xr,
        y_range: yr,
        max_q,
        regime_switches,
        contact_switches,
    })
}

/// A label on a point of a rotor branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BranchLabel {
    /// A located bifurcation of the smooth test functions.
    Bifurcation(Bifurcation),
    /// The regime-switch count changed since the previous point: a grazing in between.
    Grazing,
}

impl BranchLabel {
    /// `fold`, `period-doubling`, …, or `grazing`.
    pub fn label(&self) -> &'static str {
        match self {
            BranchLabel::Bifurcation(b) => b.label(),
            BranchLabel::Grazing => "grazing",
        }
    }
}

/// A continued branch of the rotor, each point summarised.
#[derive(Debug)]
pub struct RotorBranch {
    /// The continued case key.
    pub key: String,
    /// The points in the order of travel, with their labels.
    pub points: Vec<(OrbitSummary, Option<BranchLabel>)>,
    /// Why the branch ended before the end of the range (`None`: it reached it); the points
    /// computed up to there are kept.
    pub error: Option<RotorOrbitError>,
    /// What the first guess was.
    pub tried: String,
}

/// The branch of `case`'s periodic orbit over `key` from `start` to `end` (see the module
/// docs). `Err` only when the case is refused at `start`; a failure on the way ends the branch
/// with [`RotorBranch::error`] set and the points so far kept.
pub fn rotor_branch(
    case: &Case,
    key: &str,
    (start, end): (f64, f64),
    s: &RotorSettings,
) -> Result<RotorBranch, RotorOrbitError> {
    let family = RotorFamily::along(case, key, start)?;
    let at_start = family.case_at(start)?;
    let shooting = shooting_settings(&at_start, s)?;
    let failed = |source, tried: &str| RotorOrbitError::Orbit {
        source,
        tried: format!("{tried}; {}", advice(s)),
    };
    let (guess, tried) = first_guess(&family, &at_start, start, &shooting, s)
        .map_err(|e| failed(e, "brute-force settling"))?;
    let scale = start.abs().max(end.abs()).max((end - start).abs());
    let mut settings = ContinuationSettings::new(start, end).with_parameter_scale(scale);
    settings.max_points = s.max_points;
    let branch = continue_orbit(&family, guess, &shooting, &settings);
    let continuing = format!("pseudo-arclength continuation in {key} from {start} to {end}");
    let mut error = match branch.stop {
        Stop::Reached => None,
        Stop::Failed(e) => Some(failed(e, &tried)),
        Stop::StepTooSmall {
            parameter,
            step,
            error,
        } => Some(failed(
            error,
            &format!("{continuing}: last point {key} = {parameter}, the correction failed down to the smallest step {step:.2e} (scaled arclength)"),
        )),
        Stop::FoldedBack => Some(RotorOrbitError::FoldedBack {
            key: key.to_string(),
            parameter: branch.points.last().map_or(start, |p| p.orbit.parameter),
            start,
        }),
        Stop::MaxPoints => Some(RotorOrbitError::MaxPoints {
            key: key.to_string(),
            parameter: branch.points.last().map_or(start, |p| p.orbit.parameter),
            max_points: s.max_points,
            end,
        }),
    };
    let mut points: Vec<(OrbitSummary, Option<BranchLabel>)> = Vec::new();
    for p in branch.points {
        let label = p.label.map(BranchLabel::Bifurcation);
        let parameter = p.orbit.parameter;
        match summarise(&family, p.orbit, &shooting) {
            Ok(summary) => {
                let grazing = points
                    .last()
                    .is_some_and(|(prev, _)| prev.regime_switches != summary.regime_switches);
                let label = label.or(grazing.then_some(BranchLabel::Grazing));
                points.push((summary, label));
            }
            Err(e) => {
                error = Some(failed(e, &format!("the waveform at {key} = {parameter}")));
                break;
            }
        }
    }
    Ok(RotorBranch {
        key: key.to_string(),
        points,
        error,
        tried,
    })
}

/// The columns of `branch.csv`.
pub fn branch_schema(key: &str) -> TableSchema {
    let mut columns: Vec<(String, ColumnType)> = vec![(key.to_string(), ColumnType::Float)];
    for c in [
        "x_mean_m", "y_mean_m", "x_pp_m", "y_pp_m", "x_min_m", "x_max_m", "y_min_m", "y_max_m",
        "period_s",
    ] {
        columns.push((c.to_string(), ColumnType::Float));
    }
    columns.push(("stable".to_string(), ColumnType::Int));
    for i in 1..=4 {
        columns.push((format!("mu{i}_abs"), ColumnType::Float));
        columns.push((format!("mu{i}_arg_deg"), ColumnType::Float));
    }
    columns.push(("max_q".to_string(), ColumnType::Float));
    columns.push(("regime_switches".to_string(), ColumnType::Int));
    columns.push(("bifurcation".to_string(), ColumnType::Text));
    TableSchema {
        name: "branch".to_string(),
        columns,
    }
}

/// The branch as a table ([`branch_schema`]): one row per point, multipliers by decreasing
/// modulus, `stable` 1 or 0 ([`OrbitSummary::stable`]), the label empty where none was located.
pub fn branch_table(branch: &RotorBranch) -> Table {
    let mut table = Table::new(branch_schema(&branch.key));
    for (p, label) in &branch.points {
        let mut row = vec![
            Cell::Float(p.orbit.parameter),
            Cell::Float(p.x_mean),
            Cell::Float(p.y_mean),
            Cell::Float(p.x_pp()),
            Cell::Float(p.y_pp()),
            Cell::Float(p.x_range.0),
            Cell::Float(p.x_range.1),
            Cell::Float(p.y_range.0),
            Cell::Float(p.y_range.1),
            Cell::Float(p.orbit.period),
            Cell::Int(i64::from(p.stable())),
        ];
        for m in &p.orbit.multipliers {
            row.push(Cell::Float(m.modulus()));
            row.push(Cell::Float(m.argument().to_degrees()));
        }
        row.push(Cell::Float(p.max_q));
        row.push(Cell::Int(p.regime_switches as i64));
        row.push(Cell::Text(
            label.map_or(String::new(), |l| l.label().to_string()),
        ));
        table.push_row(row);
    }
    table
}

/// The orbit as the JSON object of `rotorbear orbit --json`: `period_s`, `state`, `x_mean`,
/// `x_pp`, `y_pp`, `stable`, `stability`, `multipliers` [{`abs`, `arg_deg`}] by decreasing
/// modulus, and `y_mean`, `max_q`, `regime_switches`, `newton_iterations`, `residual`.
pub fn orbit_json(s: &OrbitSummary) -> serde_json::Value {
    let multipliers: Vec<serde_json::Value> = s
        .orbit
        .multipliers
        .iter()
        .map(|m| serde_json::json!({"abs": m.modulus(), "arg_deg": m.argument().to_degrees()}))
        .collect();
    serde_json::json!({
        "period_s": s.orbit.period,
        "state": s.orbit.state,
        "x_mean": s.x_mean,
        "y_mean": s.y_mean,
        "x_pp": s.x_pp(),
        "y_pp": s.y_pp(),
        "stable": s.stable(),
        "stability": s.stability(),
        "multipliers": multipliers,
        "max_q": s.max_q,
        "regime_switches": s.regime_switches,
        "newton_iterations": s.orbit.iterations,
        "residual": s.orbit.residual,
    })
}
