//! Running one operating point: the integrator, the model and streaming observers.

use crate::case::{Case, SolverMethod};
use crate::model::{BallState, RotorBearing};
use crate::solver::{Dopri5, Integrator, Rk4, Sampler, SolveError, SolverStats};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::path::Path;

/// One output sample of a run: time, state, acceleration and per-ball contact state.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Sample number, 0 at t = 0.
    pub index: u64,
    /// Time (s).
    pub time: f64,
    /// State [x, ẋ, y, ẏ] (m, m/s).
    pub state: [f64; 4],
    /// Acceleration [ẍ, ÿ] (m/s²).
    pub acceleration: [f64; 2],
    /// Per-ball contact state; empty when the observer said it does not read it
    /// ([`Observer::reads_balls`]).
    pub balls: &'a [BallState],
    /// The balls' summary, whether or not `balls` is filled.
    pub summary: BallSummary,
}

/// What a sample's balls come to, computed once by whoever produces the sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallSummary {
    /// Number of balls past the elastic regime on either race.
    pub elastoplastic_balls: u32,
    /// Largest Q over the balls.
    pub max_q: f64,
}

impl BallSummary {
    /// The summary of `balls` in one pass.
    #[inline]
    pub fn of(balls: &[BallState]) -> Self {
        let (elastoplastic_balls, max_q) = balls.iter().fold((0, 0.0), |(n, q): (u32, f64), b| {
            (n + b.regime.is_elastoplastic() as u32, q.max(b.q))
        });
        BallSummary {
            elastoplastic_balls,
            max_q,
        }
    }
}

impl Sample<'_> {
    /// Number of balls past the elastic regime on either race.
    pub fn elastoplastic_balls(&self) -> u32 {
        self.summary.elastoplastic_balls
    }

    /// Largest Q over the balls.
    pub fn max_q(&self) -> f64 {
        self.summary.max_q
    }
}

/// Receives every sample of a run as it is produced.
pub trait Observer {
    /// Handles one sample; an error stops the run.
    fn observe(&mut self, sample: &Sample<'_>) -> Result<()>;

    /// Whether [`Sample::balls`] is read (true unless the observer says otherwise). A producer
    /// that must assemble the per-ball states (the SIMD lanes of [`crate::ensemble`] keep them
    /// by lane) hands an observer that does not read them an empty slice; the summary is
    /// always there.
    fn reads_balls(&self) -> bool {
        true
    }

    /// The time (s) before which [`Observer::observe`] does nothing with a sample (returns
    /// `Ok(())` and changes nothing), so a producer may leave those samples out: the start of
    /// a [`Recorder`]'s or [`SteadyStats`]' window. −∞ (the default): every sample counts.
    fn ignores_before(&self) -> f64 {
        f64::NEG_INFINITY
    }
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn observe(&mut self, sample: &Sample<'_>) -> Result<()> {
        (**self).observe(sample)
    }

    fn reads_balls(&self) -> bool {
        (**self).reads_balls()
    }

    fn ignores_before(&self) -> f64 {
        (**self).ignores_before()
    }
}

/// Feeds several observers in turn.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl Observer for Observers<'_> {
    fn observe(&mut self, sample: &Sample<'_>) -> Result<()> {
        for o in self.0.iter_mut() {
            o.observe(sample)?;
        }
        Ok(())
    }

    fn reads_balls(&self) -> bool {
        self.0.iter().any(|o| o.reads_balls())
    }

    fn ignores_before(&self) -> f64 {
        self.0
            .iter()
            .map(|o| o.ignores_before())
            .fold(f64::INFINITY, f64::min)
    }
}

/// Streaming statistics over the steady-state window `t ≥ start`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SteadyStats {
    /// Window start (s).
    pub start: f64,
    /// Samples in the window.
    pub samples: u64,
    /// Mean x (m).
    pub x_mean: f64,
    /// Peak-to-peak x (m).
    pub x_pp: f64,
    /// Mean y (m).
    pub y_mean: f64,
    /// Peak-to-peak y (m).
    pub y_pp: f64,
    /// Largest number of balls in elastoplastic contact at one instant.
    pub max_elastoplastic_balls: u32,
    /// Largest Q.
    pub max_q: f64,
    #[serde(skip)]
    sums: [f64; 2],
    #[serde(skip)]
    extremes: [f64; 4],
}

impl SteadyStats {
    /// Statistics of the window starting at `start` (s).
    pub fn new(start: f64) -> Self {
        SteadyStats {
            start,
            samples: 0,
            x_mean: f64::NAN,
            x_pp: f64::NAN,
            y_mean: f64::NAN,
            y_pp: f64::NAN,
            max_elastoplastic_balls: 0,
            max_q: 0.0,
            sums: [0.0; 2],
            extremes: [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ],
        }
    }

    pub(crate) fn finish(&mut self) {
        if self.samples > 0 {
            let n = self.samples as f64;
            self.x_mean = self.sums[0] / n;
            self.y_mean = self.sums[1] / n;
            self.x_pp = self.extremes[1] - self.extremes[0];
            self.y_pp = self.extremes[3] - self.extremes[2];
        }
    }
}

impl SteadyStats {
    /// `observe` with the sample's elastoplastic-ball count and largest Q already known.
    #[inline]
    pub(crate) fn observe_with(&mut self, s: &Sample<'_>, elastoplastic_balls: u32, max_q: f64) {
        if s.time < self.start {
            return;
        }
        let (x, y) = (s.state[0], s.state[2]);
        self.samples += 1;
        self.sums[0] += x;
        self.sums[1] += y;
        let e = &mut self.extremes;
        e[0] = e[0].min(x);
        e[1] = e[1].max(x);
        e[2] = e[2].min(y);
        e[3] = e[3].max(y);
        self.max_elastoplastic_balls = self.max_elastoplastic_balls.max(elastoplastic_balls);
        self.max_q = self.max_q.max(max_q);
    }
}

impl Observer for SteadyStats {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        self.observe_with(s, s.elastoplastic_balls(), s.max_q());
        Ok(())
    }

    fn reads_balls(&self) -> bool {
        false
    }

    fn ignores_before(&self) -> f64 {
        self.start
    }
}

/// What a finished run reports.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunReport {
    /// Statistics over the steady window.
    pub steady: SteadyStats,
    /// Largest Q over the whole run.
    pub max_q_overall: f64,
    /// State at the end [x, ẋ, y, ẏ].
    pub final_state: [f64; 4],
    /// Time at the end (s).
    pub final_time: f64,
    /// Integrator counts.
    pub solver: SolverStats,
    /// Samples produced.
    pub samples: u64,
    /// Shaft frequency 1X (Hz).
    pub shaft_frequency_hz: f64,
    /// Cage frequency (Hz).
    pub cage_frequency_hz: f64,
    /// Ball-pass frequency (Hz).
    pub ball_pass_frequency_hz: f64,
    /// Largest residual depths and dented arcs at the end, with `contact.race_memory`.
    #[serde(default)]
    pub race: Option<crate::model::RaceSummary>,
    /// The races' residual-depth profiles at the end, with `contact.race_memory` (not
    /// serialised).
    #[serde(skip)]
    pub race_profiles: Option<crate::model::RaceMemory>,
}

/// Start (s) of the steady window of a case: the last `analysis.steady_revolutions` shaft
/// revolutions when that is > 0 (and the shaft turns), else the last `analysis.steady_fraction`
/// of the run. Summary statistics and the analyses use this one window.
pub fn steady_start(case: &Case) -> f64 {
    let a = &case.analysis;
    if a.steady_revolutions > 0.0 && case.speed.rpm > 0.0 {
        (case.simulation.duration - a.steady_revolutions * 60.0 / case.speed.rpm).max(0.0)
    } else {
        case.simulation.duration * (1.0 - a.steady_fraction)
    }
}

/// Runs `case`, handing every sample to `observer`. The case is validated first.
///
/// Samples fall every `solver.dt`: each RK4 step, or the adaptive method's dense output on that
/// grid.
pub fn run(case: &Case, observer: &mut dyn Observer) -> Result<RunReport> {
    let mut model = RotorBearing::from_case(case)?;
    run_model(case, &mut model, case.simulation.initial_state, observer)
}

/// Runs an already built model from `initial_state` over the case's duration.
pub fn run_model(
    case: &Case,
    model: &mut RotorBearing,
    initial_state: [f64; 4],
    observer: &mut dyn Observer,
) -> Result<RunReport> {
    let mut steady = SteadyStats::new(steady_start(case));
    let mut max_q_overall = 0.0_f64;
    let callback =
        |sys: &RotorBearing, index: u64, t: f64, y: &[f64; 4], f: &[f64; 4]| -> Result<()> {
            // one pass over the balls per sample
            let summary = BallSummary::of(sys.balls());
            let sample = Sample {
                index,
                time: t,
                state: *y,
                acceleration: [f[1], f[3]],
                balls: sys.balls(),
                summary,
            };
            max_q_overall = max_q_overall.max(summary.max_q);
            steady.observe_with(&sample, summary.elastoplastic_balls, summary.max_q);
            if crate::interrupt::is_requested() {
                return Err(Error::Interrupted);
            }
            observer.observe(&sample)
        };
    let dt = case.solver.dt;
    let t_end = case.simulation.duration;
    let mut sampler = Sampler::new(0.0, dt, callback);
    let result = match case.solver.method {
        SolverMethod::Rk4 => Rk4::new(dt).integrate(model, 0.0, initial_state, t_end, &mut sampler),
        SolverMethod::Dopri5 => Dopri5 {
            max_steps: case.step_budget(t_end),
            ..Dopri5::new(
                case.solver.tolerance,
                case.solver.absolute_tolerance,
                case.solver.max_step,
            )
        }
        .integrate(model, 0.0, initial_state, t_end, &mut sampler),
    };
    // the sampler (and its borrows of `steady`) ends here: it has no Drop
    let samples = sampler.samples();
    let (final_state, stats) = result.map_err(|e| solve_error(model, e))?;
    steady.finish();
    let k = model.kinematics;
    Ok(RunReport {
        steady,
        max_q_overall,
        final_state,
        final_time: (t_end / dt).round() * dt,
        solver: stats,
        samples,
        shaft_frequency_hz: k.shaft_frequency(),
        cage_frequency_hz: k.cage_frequency(),
        ball_pass_frequency_hz: k.ball_pass_frequency(),
        race: model.race_memory().map(crate::model::RaceMemory::summary),
        race_profiles: model.race_memory().cloned(),
    })
}

/// The column a ramp run's time series appends after `t, x, vx, y, vy, elastoplastic_balls`:
/// the instantaneous shaft speed (rpm).
pub const SPEED_COLUMN: &str = "shaft_speed_rpm";

/// The summary of a run as `rotorbear simulate` writes it to `summary.json` (and the Python
/// package returns as `Run.summary`): one flat record, lengths in m, frequencies in Hz.
///
/// [`Summary::new`] borrows the case it summarises; [`Summary::read`] reads a run
/// directory's `summary.json` back into an owned `Summary<'static>` (JSON `null`, a NaN when
/// written, reads back as NaN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary<'a> {
    /// Version of rotorbear that ran the case.
    pub rotorbear_version: String,
    /// Mean x over the steady window (m).
    #[serde(deserialize_with = "nan_if_null")]
    pub x_mean: f64,
    /// Peak-to-peak x over the steady window (m).
    #[serde(deserialize_with = "nan_if_null")]
    pub x_pp: f64,
    /// Mean y over the steady window (m).
    #[serde(deserialize_with = "nan_if_null")]
    pub y_mean: f64,
    /// Peak-to-peak y over the steady window (m).
    #[serde(deserialize_with = "nan_if_null")]
    pub y_pp: f64,
    /// Most balls in elastoplastic contact at one instant of the steady window.
    pub max_elastoplastic_balls: u32,
    /// Largest Q in the steady window.
    #[serde(deserialize_with = "nan_if_null")]
    pub max_q: f64,
    /// Largest Q over the whole run.
    #[serde(deserialize_with = "nan_if_null")]
    pub max_q_overall: f64,
    /// Shaft frequency 1X (Hz).
    pub shaft_frequency_hz: f64,
    /// Cage frequency (Hz).
    pub cage_frequency_hz: f64,
    /// Ball-pass frequency (Hz).
    pub ball_pass_frequency_hz: f64,
    /// FTF, BPFO, BPFI, BSF and 2×BSF at the case's speed (Hz), from the kinematic formulas.
    pub characteristic_frequencies: crate::bearing::CharacteristicFrequencies,
    /// Start of the steady window (s).
    pub steady_window_start: f64,
    /// Samples in the steady window.
    pub steady_samples: u64,
    /// Time at the end (s).
    pub final_time: f64,
    /// State at the end [x, ẋ, y, ẏ] (m, m/s).
    pub final_state: [f64; 4],
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive methods).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Switches (contact gain/loss, contact-law regime changes) DOPRI5 located and restarted
    /// at; 0 for RK4.
    pub events: u64,
    /// Wall time of the run (s), measured by the caller.
    pub wall_seconds: f64,
    /// Largest residual depths and dented arcs of the races, with `contact.race_memory`
    /// (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub race: Option<crate::model::RaceSummary>,
    /// The speed ramp, with `speed.profile = "ramp"` (absent at constant speed); the
    /// frequencies above are at the held speed `speed.rpm` = `rpm_end`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_profile: Option<SpeedProfileSummary>,
    /// The resolved case, so that the run can be repeated.
    pub case: Cow<'a, Case>,
}

/// A JSON number, or NaN for the `null` serde_json writes for a NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl<'a> Summary<'a> {
    /// The summary of `report`, a run of `case` that took `wall_seconds`.
    pub fn new(case: &'a Case, report: &RunReport, wall_seconds: f64) -> Self {
        let s = &report.steady;
        Summary {
            rotorbear_version: env!("CARGO_PKG_VERSION").to_string(),
            x_mean: s.x_mean,
            x_pp: s.x_pp,
            y_mean: s.y_mean,
            y_pp: s.y_pp,
            max_elastoplastic_balls: s.max_elastoplastic_balls,
            max_q: s.max_q,
            max_q_overall: report.max_q_overall,
            shaft_frequency_hz: report.shaft_frequency_hz,
            cage_frequency_hz: report.cage_frequency_hz,
            ball_pass_frequency_hz: report.ball_pass_frequency_hz,
            characteristic_frequencies: crate::bearing::CharacteristicFrequencies::at_rpm(
                &case.bearing,
                case.speed.rpm,
            ),
            steady_window_start: s.start,
            steady_samples: s.samples,
            final_time: report.final_time,
            final_state: report.final_state,
            steps: report.solver.steps,
            rejected_steps: report.solver.rejected_steps,
            rhs_evaluations: report.solver.rhs_evaluations,
            events: report.solver.events,
            wall_seconds,
            race: report.race,
            speed_profile: case.speed_ramp().map(|r| SpeedProfileSummary {
                profile: "ramp".to_string(),
                rpm_start: case.speed.rpm_start.unwrap_or(f64::NAN),
                rpm_end: case.speed.rpm_end.unwrap_or(f64::NAN),
                ramp_duration_s: r.duration,
                angular_acceleration_rad_per_s2: r.acceleration(),
                timeseries_speed_column: SPEED_COLUMN.to_string(),
            }),
            case: Cow::Borrowed(case),
        }
    }

    /// The text of `summary.json`: pretty-printed JSON and a final newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary always serialises") + "\n"
    }

    /// The summary `text` holds (the text of a `summary.json`); `path` names it in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<Summary<'static>> {
        serde_json::from_str(text).map_err(|e| {
            crate::tables::invalid_data(path, format!("not a rotorbear summary.json: {e}"))
        })
    }

    /// Reads the `summary.json` of the run directory `dir` (written by `rotorbear simulate
    /// --out`): an I/O error naming the file when it is missing or unreadable, or when it is
    /// not a summary (its case included).
    pub fn read(dir: &Path) -> Result<Summary<'static>> {
        let path = dir.join(SUMMARY_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| crate::tables::io(&path, e))?;
        Summary::from_json(&text, &path)
    }
}

/// The file name of a run directory's summary.
pub const SUMMARY_FILE: &str = "summary.json";

/// The speed profile of a ramp run, as `summary.json` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfileSummary {
    /// `"ramp"`.
    pub profile: String,
    /// Shaft speed at t = 0 (rpm).
    #[serde(deserialize_with = "nan_if_null")]
    pub rpm_start: f64,
    /// Shaft speed at the end of the ramp and after it (rpm).
    #[serde(deserialize_with = "nan_if_null")]
    pub rpm_end: f64,
    /// Ramp duration (s).
    pub ramp_duration_s: f64,
    /// Angular acceleration during the ramp, dω/dt (rad/s²; negative on coast-down).
    pub angular_acceleration_rad_per_s2: f64,
    /// The time-series column with the instantaneous shaft speed (rpm).
    pub timeseries_speed_column: String,
}

/// A sample kept in memory (for analyses of the steady window).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StoredSample {
    /// Time (s).
    pub t: f64,
    /// State [x, ẋ, y, ẏ].
    pub state: [f64; 4],
    /// Acceleration [ẍ, ÿ].
    pub acceleration: [f64; 2],
    /// Balls in elastoplastic contact.
    pub elastoplastic_balls: u32,
}

/// Keeps the samples at `t ≥ start`, every `stride`-th one.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    /// Window start (s).
    pub start: f64,
    /// Keep every `stride`-th sample.
    pub stride: u64,
    /// The kept samples.
    pub samples: Vec<StoredSample>,
}

impl Recorder {
    /// Records from `start` (s), every `stride`-th sample.
    pub fn new(start: f64, stride: u64) -> Self {
        Recorder {
            start,
            stride: stride.max(1),
            samples: Vec::new(),
        }
    }

    /// [`Recorder::new`] with room for every sample a run of `case` keeps: a fixed-step run's
    /// samples are known in advance (steps n·dt, n = 0..=duration/dt), so they are recorded
    /// without the vector growing and moving them on the way. An adaptive run's are not;
    /// its recorder grows as it goes.
    pub fn for_run(case: &Case, start: f64, stride: u64) -> Self {
        let mut recorder = Recorder::new(start, stride);
        if case.solver.method == SolverMethod::Rk4 && start < f64::INFINITY {
            let h = case.solver.dt;
            let steps = (case.simulation.duration / h).round().max(0.0);
            // the first step at or after `start`, give or take one
            let first = (start / h).floor().clamp(0.0, steps);
            let kept = ((steps - first) / recorder.stride as f64).floor() + 2.0;
            if kept.is_finite() && kept < MAX_RESERVED_SAMPLES {
                recorder.samples.reserve_exact(kept as usize);
            }
        }
        recorder
    }
}

/// [`Recorder::for_run`] reserves at most this many samples (1.3 GB); a longer record grows.
const MAX_RESERVED_SAMPLES: f64 = 2e7;

impl Observer for Recorder {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        if s.time >= self.start && s.index.is_multiple_of(self.stride) {
            self.samples.push(StoredSample {
                t: s.time,
                state: s.state,
                acceleration: s.acceleration,
                elastoplastic_balls: s.elastoplastic_balls(),
            });
        }
        Ok(())
    }

    fn reads_balls(&self) -> bool {
        false
    }

    fn ignores_before(&self) -> f64 {
        self.start
    }
}

/// The library error for an integration of the rotor model that stopped early.
pub(crate) fn solve_error(
    model: &crate::model::RotorBearing,
    e: SolveError<crate::model::RotorFault>,
) -> Error {
    match e {
        SolveError::Rhs { time, fault } => model.fault_error(time, fault),
        SolveError::NonFinite { time } => Error::Diverged { time },
        SolveError::StepSizeUnderflow { time, step } => Error::StepSizeUnderflow { time, step },
        SolveError::StepBudget { time, step, steps } => Error::StepBudget { time, step, steps },
        SolveError::Sink(e) => e,
    }
}

/// The built-in `paper-6804` case cut to `duration` (s, as a case file writes it): the tests'
/// short run.
#[cfg(test)]
pub(crate) fn short_paper_case(duration: &str) -> Case {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("simulation.duration", duration).unwrap();
    case
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `a` and `b` are the same JSON, numbers to a relative 1e-15.
    fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
        use serde_json::Value::{Array, Number, Object};
        match (a, b) {
            (Number(x), Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                x == y || (x - y).abs() <= 1e-15 * x.abs().max(y.abs())
            }
            (Array(x), Array(y)) => {
                x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_json(p, q))
            }
            (Object(x), Object(y)) => {
                x.len() == y.len()
                    && x.iter()
                        .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
            }
            _ => a == b,
        }
    }

    /// `summary.json` reads back as the summary that was written, NaN cells (JSON `null`)
    /// and the ramp's profile included; a file that is not a summary is an error naming it.
    #[test]
    fn a_summary_reads_back_as_it_was_written() {
        let dir = std::env::temp_dir().join(format!("rotorbear-summary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut case = short_paper_case("0.02");
        for ramp in [false, true] {
            if ramp {
                case.set("speed.profile", "\"ramp\"").unwrap();
                case.set("speed.rpm_start", "1000").unwrap();
                case.set("speed.rpm_end", "2000").unwrap();
                case.set("speed.ramp_duration", "0.01").unwrap();
            }
            let mut nothing = Recorder::new(f64::INFINITY, 1);
            let mut report = run(&case, &mut nothing).unwrap();
            report.steady.x_mean = f64::NAN;
            let summary = Summary::new(&case, &report, 1.25);
            std::fs::write(dir.join(SUMMARY_FILE), summary.to_json()).unwrap();
            let back = Summary::read(&dir).unwrap();
            assert!(back.x_mean.is_nan());
            // serde_json's default parser may miss the nearest double by an ulp (its
            // `float_roundtrip` feature is off): numbers to 1e-15, all else exactly
            let json = |s: &Summary<'_>| serde_json::to_value(s).unwrap();
            assert!(
                same_json(&json(&back), &json(&summary)),
                "{}\nvs\n{}",
                back.to_json(),
                summary.to_json()
            );
            assert_eq!(back.case.rotor.mass, 1.46);
            assert_eq!(back.speed_profile.is_some(), ramp);
            assert_eq!(back.steps, summary.steps);
        }
        std::fs::write(dir.join(SUMMARY_FILE), "{\"x_mean\": 1}").unwrap();
        let e = Summary::read(&dir).unwrap_err().to_string();
        let missing = Summary::read(&dir.join("nowhere")).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            e.contains("summary.json") && e.contains("not a rotorbear summary"),
            "{e}"
        );
        assert!(missing.contains("nowhere"), "{missing}");
    }

    /// A fixed-step run fills the room `Recorder::for_run` reserved, to within the two
    /// samples it allows for rounding, without growing it; an adaptive run reserves none.
    #[test]
    fn a_fixed_step_recorder_is_reserved_for_its_run() {
        let mut case = short_paper_case("0.05");
        for (start, stride) in [(0.0, 1), (0.02, 1), (0.0175, 3), (f64::NEG_INFINITY, 4)] {
            let mut rec = Recorder::for_run(&case, start, stride);
            let reserved = rec.samples.capacity();
            run(&case, &mut rec).unwrap();
            // steps n·dt, n = 0..=1500, from `start` on, every `stride`-th
            let dt = case.solver.dt;
            let expected = (0..=1500u64)
                .filter(|n| *n as f64 * dt >= start && n % stride == 0)
                .count();
            assert_eq!(
                rec.samples.len(),
                expected,
                "start {start}, stride {stride}"
            );
            assert_eq!(
                rec.samples.capacity(),
                reserved,
                "start {start}, stride {stride}"
            );
            assert!(
                reserved <= expected + 2,
                "{reserved} reserved for {expected}"
            );
        }
        assert_eq!(
            Recorder::for_run(&case, f64::INFINITY, 1)
                .samples
                .capacity(),
            0
        );
        case.set("solver.method", "\"dopri5\"").unwrap();
        assert_eq!(Recorder::for_run(&case, 0.0, 1).samples.capacity(), 0);
    }
}
