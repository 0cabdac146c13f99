//! Raw command-line flags (stage one); `resolve_case` turns them into a validated case.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Nonlinear dynamics of rotors on rolling bearings with elastoplastic ball–race contacts.
#[derive(Debug, Parser)]
#[command(name = "rotorbear", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate one operating point and write its time series, summary and analysis.
    Simulate(SimulateArgs),
    /// Recompute the analysis of a stored `simulate` output directory.
    Analyze(AnalyzeArgs),
    /// Run a 1-D or 2-D parameter sweep (parallel, resumable, shardable).
    Sweep(SweepArgs),
    /// Merge the shard directories of a sweep into one.
    Merge(MergeArgs),
    /// Write (and optionally submit) Slurm batch scripts that run a sweep as a job array.
    Slurm(SlurmArgs),
    /// Draw figures of a `simulate` or `sweep` output directory into DIR/figures/.
    Plot(PlotArgs),
    /// Find the value of a case key at which elastoplastic contact first appears at a target mass.
    Calibrate(CalibrateArgs),
    /// Reproduce the source paper's whole study (both sweeps, detail points, figures, report).
    Reproduce(ReproduceArgs),
    /// Linearised modes: static equilibrium, bearing stiffness, natural frequencies; over a
    /// --param, the Campbell diagram (speed) or the frequencies against mass.
    Modes(ModesArgs),
    /// Write the loading–unloading curve of one or more contact laws (CSV and a figure).
    Contact(ContactArgs),
    /// List every case key with the case's value, its unit, meaning and rule.
    Keys(KeysArgs),
    /// Regime map over two parameters (e.g. mass × speed): motion class, elastoplastic
    /// contact, x peak-to-peak, with adaptive refinement where the regime changes.
    Map(MapArgs),
    /// One periodic orbit (shooting) and its Floquet multipliers; needs a case with one forcing
    /// period (balanced rotor, or gamma-zero cage kinematics).
    Orbit(OrbitArgs),
    /// Continue a periodic orbit over a case key (pseudo-arclength), locating folds, period
    /// doublings, Neimark–Sacker points and grazings.
    Continue(ContinueArgs),
}

#[derive(Debug, Args, Clone)]
pub struct MapArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Mapped key and values: KEY=START:STOP:STEP (STOP included) or KEY=V1,V2,…; exactly two.
    #[arg(long, value_name = "KEY=RANGE", required = true)]
    pub param: Vec<String>,
    /// Output directory (points.parquet, map.json, figures/regime-map.png and .svg).
    #[arg(long)]
    pub out: PathBuf,
    /// Integrate a coarse lattice first and refine only the cells whose corners disagree on
    /// the motion class or on elastoplastic contact, down to the full resolution.
    #[arg(long)]
    pub refine: bool,
    /// With --refine: stride of the coarse lattice in grid steps (a power of two; default:
    /// the largest leaving 8 coarse cells along the shorter axis).
    #[arg(long, requires = "refine")]
    pub coarse: Option<u64>,
    /// Write points.csv instead of points.parquet.
    #[arg(long)]
    pub csv: bool,
    /// Run only shard K of N: a strip of coarse cells along the first --param (merge the
    /// shards with `rotorbear merge`).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Continue an interrupted map in --out.
    #[arg(long)]
    pub resume: bool,
    /// Allow maps of more than 10 million cells.
    #[arg(long)]
    pub force: bool,
    /// No progress bar or summary line.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Scan a numeric key: KEY=START:STOP:STEP or KEY=V1,V2,… (speed.rpm draws a Campbell
    /// diagram, any other key the natural frequencies against it).
    #[arg(long, value_name = "KEY=RANGE")]
    pub param: Option<String>,
    /// Cage positions over one ball spacing at which the equilibrium and stiffness are solved.
    #[arg(long, default_value_t = 32, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub positions: u32,
    /// Print JSON (one object for a point, an object with `points` and `crossings` for a scan).
    #[arg(long)]
    pub json: bool,
    /// With --param: write modes.csv, crossings.csv and figures/(campbell|natural-frequencies).png here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ContactArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Contact law(s) to draw: komvopoulos-ye, hertz, kogut-etsion, jackson-green, thornton
    /// (repeatable or comma-separated).
    #[arg(long, required = true)]
    pub law: Vec<String>,
    /// Contact geometry: sphere-on-flat or groove (default: the case's).
    #[arg(long)]
    pub geometry: Option<String>,
    /// With the groove geometry, the race whose contact is drawn: inner or outer.
    #[arg(long, default_value = "inner")]
    pub race: String,
    /// Largest interference of the one ball–race contact (m), where loading turns to unloading.
    #[arg(long, allow_hyphen_values = true)]
    pub max_interference: f64,
    /// Points on each branch.
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Output directory (contact.csv, figures/contact.png). Without it, the CSV goes to stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Figure format: png or svg.
    #[arg(long, default_value = "png")]
    pub format: String,
    /// Print nothing but errors (and the CSV when there is no --out).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory (report.html, report.md, figures/, and every run and sweep).
    #[arg(long, default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Coarse grids and short runs (under a minute): a smoke test of the whole pipeline.
    #[arg(long)]
    pub quick: bool,
    /// Viscous damping of the second, damped variant (N·s/m).
    #[arg(long, default_value_t = 100.0)]
    pub damping: f64,
    /// Override a key of the paper case for both variants (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Also run the assumption study: deflection sharing × damping {0, 30, 100, 300} × cage
    /// kinematics (16 variants, S_y recalibrated in each) into OUT/assumptions/ and
    /// OUT/assumptions.csv, with a ranked section in the report.
    #[arg(long)]
    pub assumptions: bool,
    /// Testing: run only these variants of the study (comma-separated names).
    #[arg(long, value_delimiter = ',', hide = true, requires = "assumptions")]
    pub assumption_variants: Vec<String>,
    /// With --keep: write the detail runs' time series as CSV (timeseries.csv) instead of
    /// Parquet.
    #[arg(long, requires = "keep")]
    pub csv: bool,
    /// Also write the bulky intermediates: the detail runs' time series, spectrum.csv and
    /// poincare.csv, and the sweeps' CSV journals of their companion tables (a cut-short sweep
    /// then resumes). By default the detail runs draw their figures from memory and write only
    /// summary.json and analysis.json, and the sweeps write their companion tables only as
    /// Parquet.
    #[arg(long)]
    pub keep: bool,
    /// Inline every figure at full resolution into report.html (one file to send; shown
    /// over the page when its thumbnail is clicked). By default report.html inlines the
    /// thumbnails and links the full-resolution figures in figures/ (copy the two together).
    #[arg(long)]
    pub self_contained: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// The numeric case key to calibrate.
    #[arg(long, default_value = "contact.yield_stress")]
    pub param: String,
    /// What to match: onset-mass=KG (the smallest rotor mass with an elastoplastic ball).
    #[arg(long)]
    pub target: String,
    /// Operating point, e.g. --at speed.rpm=2500 (repeatable; like --set).
    #[arg(long, value_name = "KEY=VALUE")]
    pub at: Vec<String>,
    /// Initial bracket LOW:HIGH of the parameter (widened until it brackets the target).
    #[arg(long, default_value = "50e6:200e6")]
    pub bracket: String,
    /// Rotor masses scanned for the onset, LOW:HIGH (kg).
    #[arg(long, default_value = "0.2:2.5")]
    pub mass_range: String,
    /// Resolution of the onset mass (kg).
    #[arg(long, default_value_t = 0.01)]
    pub mass_resolution: f64,
    /// Relative resolution of the calibrated value.
    #[arg(long, default_value_t = 1e-3)]
    pub resolution: f64,
    /// Print the result and every trial as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A directory written by `rotorbear simulate --out` or `rotorbear sweep --out`.
    pub dir: PathBuf,
    /// Figure to draw (repeatable): timeseries, orbit, phase, poincare, spectrum, panel, envelope
    /// (bearing faults), race (race memory), run-up, order-waterfall (speed ramp) for a run; bifurcation, waterfall, waterfall-heatmap, peak-to-peak, elastoplastic-balls, regime-map for a sweep.
    /// Default: every figure of the directory's kind.
    #[arg(long, value_name = "NAME")]
    pub figure: Vec<String>,
    /// png, svg or both.
    #[arg(long, default_value = "png")]
    pub format: String,
    /// Width in px (default per figure, at least 1600).
    #[arg(long)]
    pub width: Option<u32>,
    /// Height in px.
    #[arg(long)]
    pub height: Option<u32>,
    /// Highest frequency of spectra and waterfalls (Hz).
    #[arg(long)]
    pub fmax: Option<f64>,
    /// Horizontal range LOW:HIGH in the figure's unit (s, Hz, or the swept parameter's unit).
    #[arg(long, value_name = "LOW:HIGH", allow_hyphen_values = true)]
    pub xlim: Option<String>,
    /// Axes of the orbit (orbit figure, orbit panels): free (each axis over its own range) or
    /// equal (one µm as long on both axes, the orbit's true shape).
    #[arg(long, value_name = "free|equal", default_value = "free")]
    pub orbit_aspect: String,
    /// Draw only `figures/bifurcation-branch`: the sweep's brute-force peaks (every branch of a
    /// --follow sweep) with this `rotorbear continue --out` directory's branch over them.
    #[arg(long, value_name = "DIR")]
    pub branch: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// A directory written by `rotorbear simulate --out` (needs timeseries.csv undecimated and summary.json).
    pub dir: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args, Clone)]
pub struct SweepArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Swept key and values: KEY=START:STOP:STEP (STOP included) or KEY=V1,V2,…; give one or two.
    #[arg(long, value_name = "KEY=RANGE", required = true)]
    pub param: Vec<String>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Continuation along the last --param: each point starts from the previous one's final state.
    #[arg(long, value_enum, default_value = "none")]
    pub follow: FollowArg,
    /// Run only shard K of N (a deterministic, contiguous 1/N of the points).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Continue an interrupted sweep in --out.
    #[arg(long)]
    pub resume: bool,
    /// Write the companion tables (peaks, poincare, spectra) only as Parquet, held in memory
    /// until the sweep ends instead of journaled as CSV: a fraction of the bytes written, but
    /// a killed run cannot be resumed (points.csv and timing.csv are written as always).
    #[arg(long, conflicts_with_all = ["resume", "shard"])]
    pub parquet_only: bool,
    /// Allow grids of more than 10 million points.
    #[arg(long)]
    pub force: bool,
    /// Highest frequency kept in spectra.csv (Hz).
    #[arg(long, default_value_t = 1000.0)]
    pub spectrum_fmax: f64,
    /// Spectrum bins kept per point in spectra.csv.
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..))]
    pub spectrum_bins: u64,
    /// Peaks of x and of y kept per point in peaks.csv (the last ones of the window).
    #[arg(long, default_value_t = 200)]
    pub max_peaks: u64,
    /// Stroboscopic points of each clock kept per point in poincare.csv (the last ones).
    #[arg(long, default_value_t = 200)]
    pub max_poincare: u64,
    /// No progress bar or summary line.
    #[arg(long, short)]
    pub quiet: bool,
    /// Draw the default figures into OUT/figures/ at the end (PNG).
    #[arg(long)]
    pub plot: bool,
}

/// File format of a run's time series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TimeseriesArg {
    Csv,
    Parquet,
}

impl From<TimeseriesArg> for rotorbear::timeseries::Format {
    fn from(f: TimeseriesArg) -> Self {
        match f {
            TimeseriesArg::Csv => rotorbear::timeseries::Format::Csv,
            TimeseriesArg::Parquet => rotorbear::timeseries::Format::Parquet,
        }
    }
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum FollowArg {
    None,
    Up,
    Down,
    Both,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard directories written by `rotorbear sweep --shard`.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output directory of the merged tables.
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct SlurmArgs {
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Number of array tasks (shards).
    #[arg(long)]
    pub tasks: u64,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// CPUs per array task.
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: u32,
    /// Submit the scripts with sbatch and print the job ids.
    #[arg(long)]
    pub submit: bool,
    /// The array tasks run `rotorbear map` shards (strips of the first --param) instead of
    /// sweep shards; the merge job merges them into the map.
    #[arg(long)]
    pub map: bool,
    /// With --map: refine the map (`rotorbear map --refine`).
    #[arg(long, requires = "map")]
    pub refine: bool,
    /// With --map --refine: the coarse stride (`rotorbear map --coarse`).
    #[arg(long, requires = "refine")]
    pub coarse: Option<u64>,
}

/// Which case to run, and overrides.
#[derive(Debug, Args, Clone)]
pub struct CaseArgs {
    /// Built-in case name (`paper-6804`) or path to a case TOML file.
    #[arg(long, default_value = "paper-6804")]
    pub case: String,
    /// Override a case key, e.g. `--set rotor.mass=1.5` (repeatable; SI units, speed in rpm).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Output directory (created if missing). Without it, only the summary is printed.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Keep every N-th sample in the time series.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub decimate: u64,
    /// File format of the time series: timeseries.csv (text) or timeseries.parquet (snappy
    /// Parquet, the same columns and values, ≈ 28 % of the bytes).
    #[arg(long, value_enum, default_value_t = TimeseriesArg::Csv)]
    pub timeseries: TimeseriesArg,
    /// Write summary.json only (no timeseries.csv, no analysis): constant memory for long runs.
    #[arg(long)]
    pub summary_only: bool,
    /// Skip the analysis (analysis.json, poincare.csv, spectrum.csv).
    #[arg(long)]
    pub no_analysis: bool,
    /// Draw the default figures into OUT/figures/ at the end (PNG).
    #[arg(long)]
    pub plot: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Flags of `rotorbear keys`.
#[derive(Debug, Args)]
pub struct KeysArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Print the Markdown table of the README's "Case files" section instead.
    #[arg(long)]
    pub markdown: bool,
}

/// Loads the case, applies the overrides in order and validates the result.
pub fn resolve_case(a: &CaseArgs) -> Result<rotorbear::case::Case, crate::CliError> {
    let mut case = rotorbear::case::Case::load(&a.case)?;
    for kv in &a.set {
        let (k, v) = kv.split_once('=').ok_or_else(|| {
            crate::CliError::Usage(format!(
                "--set {kv}: expected KEY=VALUE, e.g. --set rotor.mass=1.5"
            ))
        })?;
        case.set(k.trim(), v.trim())?;
    }
    case.validate()?;
    Ok(case)
}

impl From<FollowArg> for rotorbear::sweep::Follow {
    fn from(f: FollowArg) -> Self {
        match f {
            FollowArg::None => rotorbear::sweep::Follow::None,
            FollowArg::Up => rotorbear::sweep::Follow::Up,
            FollowArg::Down => rotorbear::sweep::Follow::Down,
            FollowArg::Both => rotorbear::sweep::Follow::Both,
        }
    }
}

/// `rotorbear orbit`: one periodic orbit.
#[derive(Debug, Args)]
pub struct OrbitArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Forcing periods per orbit (1: period-1, 2: the period-doubled orbit, …).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub periods: u32,
    /// RK4 steps per ball passage 1/BPF.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u64).range(8..=100_000))]
    pub steps: u64,
    /// Brute-force forcing periods from the static equilibrium before Newton starts.
    #[arg(long, default_value_t = 0)]
    pub settle: u32,
    /// Print JSON: period_s, state, x_mean, x_pp, y_pp, stable, multipliers [{abs, arg_deg}].
    #[arg(long)]
    pub json: bool,
}

/// `rotorbear continue`: a branch of periodic orbits over a case key.
#[derive(Debug, Args)]
pub struct ContinueArgs {
    #[command(flatten)]
    pub case: CaseArgs,
    /// The continued key and range: KEY=START:END (e.g. speed.rpm=2000:3000).
    #[arg(long, value_name = "KEY=START:END", allow_hyphen_values = true)]
    pub param: String,
    /// Forcing periods per orbit.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub periods: u32,
    /// RK4 steps per ball passage 1/BPF.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u64).range(8..=100_000))]
    pub steps: u64,
    /// Brute-force forcing periods from the static equilibrium before Newton starts.
    #[arg(long, default_value_t = 0)]
    pub settle: u32,
    /// Most points on the branch (located bifurcations included).
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(2..=1_000_000))]
    pub max_points: u64,
    /// Write branch.csv and figures/continuation.(png|svg) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}
