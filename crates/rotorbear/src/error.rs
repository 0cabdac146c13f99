//! The library's error type.

use thiserror::Error;

/// Everything that can go wrong in rotorbear's library.
///
/// Variants carry the offending values so that a message alone tells a user what to change.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// A case field holds a value that breaks a rule of the model.
    #[error("invalid case: `{field}` = {value}: {rule}")]
    InvalidCase {
        /// Dotted key of the field, e.g. `rotor.mass`.
        field: String,
        /// The offending value, as the user wrote it.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// The case text could not be parsed or does not match the schema.
    #[error("case {source_name}: {message}")]
    CaseFormat {
        /// Where the case came from (file path, built-in name or `--set`).
        source_name: String,
        /// The parser's message (names the key).
        message: String,
    },
    /// A `--set KEY=VALUE` override names no field of the case schema.
    #[error("unknown case key `{key}`{hint}")]
    UnknownKey {
        /// The dotted key as given.
        key: String,
        /// Suggestion listing valid keys at that level.
        hint: String,
    },
    /// No built-in case has this name.
    #[error("no built-in case named `{name}` (built-in cases: {known})")]
    UnknownBuiltin {
        /// Requested name.
        name: String,
        /// Comma-separated list of the built-in names.
        known: String,
    },
    /// A ball–race interference left the range the contact law covers: the run diverged or the
    /// load exceeds what the bearing model can describe.
    #[error(
        "contact out of range at t = {time:.6e} s, ball {ball}: {quantity} = {value:.6e} exceeds {limit:.6e} ({hint})"
    )]
    ContactOutOfRange {
        /// Simulated time of the failing evaluation (s).
        time: f64,
        /// Ball number, 1-based as in the paper (θ_j = ω_c t + 2π(j−1)/n).
        ball: usize,
        /// Name of the quantity, e.g. `interference (m)`.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The limit it broke.
        limit: f64,
        /// What usually causes it.
        hint: &'static str,
    },
    /// The integrated state stopped being finite.
    #[error("state became non-finite at t = {time:.6e} s (the run diverged; reduce solver.dt or tighten solver.tolerance)")]
    Diverged {
        /// Simulated time (s).
        time: f64,
    },
    /// The adaptive step controller could not meet the tolerance.
    #[error("step size underflow at t = {time:.6e} s: step {step:.3e} s is below the minimum; the tolerance cannot be met")]
    StepSizeUnderflow {
        /// Simulated time (s).
        time: f64,
        /// Rejected step (s).
        step: f64,
    },
    /// The adaptive integrator used up its step budget (`solver.max_steps`) before the end of
    /// the run: the case needs absurdly small steps.
    #[error("DOPRI5 used up its step budget at t = {time:.6e} s: {steps} steps (accepted, rejected and restarts; `solver.max_steps`), the last of {step:.3e} s; the case needs absurdly small steps (a very light or very stiff rotor?). Raise `solver.max_steps`, loosen `solver.tolerance`, or use `solver.method = \"rk4\"` with a small `solver.dt`")]
    StepBudget {
        /// Simulated time reached (s).
        time: f64,
        /// The step size being tried (s).
        step: f64,
        /// Steps taken (the budget).
        steps: u64,
    },
    /// The steady window holds too few samples for the analysis of a run.
    #[error("analysis: the steady window holds {samples} samples; at least {needed} are needed (lengthen simulation.duration or raise analysis.steady_fraction)")]
    WindowTooShort {
        /// Samples in the window.
        samples: usize,
        /// Fewest samples the analysis takes.
        needed: usize,
    },
    /// A record is too short for one analysis of it.
    #[error("analysis: {analysis} needs at least {needed} samples, got {samples}")]
    TooFewSamples {
        /// The analysis, as a sentence names it: `a spectrum`, `an envelope`, `the 0–1 test`.
        analysis: &'static str,
        /// Samples given.
        samples: usize,
        /// Fewest samples it takes.
        needed: usize,
    },
    /// The samples of a record are not uniformly spaced (to 1e-6 of the mean spacing).
    #[error("analysis: samples are not uniformly spaced: step {step:e} s at t = {time:e} s, mean {mean_step:e} s")]
    NonUniformSamples {
        /// Time of the sample the uneven step starts from (s).
        time: f64,
        /// That step (s).
        step: f64,
        /// The mean spacing of the record (s).
        mean_step: f64,
    },
    /// A sample's state or acceleration is not finite.
    #[error("analysis: non-finite sample at t = {time:e} s")]
    NonFiniteSample {
        /// Time of the sample (s).
        time: f64,
    },
    /// A record's sampling interval is not a positive finite number.
    #[error("analysis: sampling interval must be > 0, got {dt}")]
    SamplingInterval {
        /// The interval given (s).
        dt: f64,
    },
    /// The x and y records of a spectrum differ in length.
    #[error("analysis: a spectrum needs x and y of the same length, got {x} and {y}")]
    RecordLengths {
        /// Samples of x.
        x: usize,
        /// Samples of y.
        y: usize,
    },
    /// A Fourier transform refused its buffers (a defect of rotorbear, not of the input).
    #[error("analysis: {transform} failed: {source}")]
    Fft {
        /// The transform: `FFT`, `inverse FFT`, `0–1 test autocorrelation FFT`.
        transform: &'static str,
        /// The transform's error.
        #[source]
        source: realfft::FftError,
    },
    /// An envelope's pass band is not inside [0, Nyquist].
    #[error("analysis: envelope band [{low_hz}, {high_hz}] Hz must satisfy 0 ≤ low < high ≤ the Nyquist frequency {nyquist_hz} Hz")]
    EnvelopeBand {
        /// Lower edge (Hz).
        low_hz: f64,
        /// Upper edge (Hz).
        high_hz: f64,
        /// Half the sampling rate (Hz).
        nyquist_hz: f64,
    },
    /// No envelope band forms about the contact resonance of a rotor case.
    #[error("analysis: no envelope band: the contact resonance {resonance_hz} Hz gives [{low_hz}, {high_hz}] Hz; set analysis.envelope_band")]
    NoEnvelopeBand {
        /// The larger natural frequency of the linearised bearing (Hz).
        resonance_hz: f64,
        /// Lower edge of the band it gives (Hz).
        low_hz: f64,
        /// Upper edge (Hz).
        high_hz: f64,
    },
    /// An optional analysis was not computed, for the reason given.
    #[error("analysis: not computed ({reason})")]
    NotComputed {
        /// Why, e.g. `analysis.envelope = false`.
        reason: &'static str,
    },
    /// The shaft does not turn, so there are no bearing frequencies to analyse.
    #[error("analysis: the shaft does not turn")]
    ShaftAtRest,
    /// The motion has zero size (an equilibrium): deviations have no scale to be measured in.
    #[error("analysis: {analysis}: the motion has zero size (an equilibrium)")]
    Equilibrium {
        /// The analysis: `Lyapunov exponent`, `alignment indices`.
        analysis: &'static str,
    },
    /// A deviation of a map's exponent or alignment indices became zero or not finite.
    #[error("analysis: {method}: {quantity} {value} at iteration {iteration} (orbit escaped or collapsed)")]
    DeviationLost {
        /// The method: `Benettin map`, `tangent map`, `alignment indices`.
        method: &'static str,
        /// What was measured: `separation`, `tangent norm`, `deviation norm`.
        quantity: &'static str,
        /// Its value (0, infinite or NaN).
        value: f64,
        /// Iteration of the map, from 0 after the transient.
        iteration: usize,
    },
    /// The 0–1 test was given no frequencies c to average over.
    #[error("analysis: the 0–1 test needs c_count ≥ 1")]
    ZeroOneWithoutFrequencies,
    /// A contact law could not be evaluated where the bearing is linearised.
    #[error("analysis: contact law at δ = {interference:e} m: {fault:?}")]
    ContactLaw {
        /// The interference (m).
        interference: f64,
        /// Why the law failed.
        fault: crate::contact::ContactFault,
    },
    /// A row of a table has another number of cells than its header or schema.
    #[error("{table}: a row has {cells} cells, the {expected_from} {expected}")]
    RowLength {
        /// The table: its file, or `table <name>`.
        table: String,
        /// Cells of the row.
        cells: usize,
        /// `header` or `schema`.
        expected_from: &'static str,
        /// Cells the header or schema has.
        expected: usize,
    },
    /// A cell of a table does not parse as its column's type.
    #[error("{table}: line {line}, column `{column}`: {cell:?} is not {expected:?}")]
    BadCell {
        /// The table's file.
        table: String,
        /// The line (1-based).
        line: usize,
        /// The column's name.
        column: String,
        /// The cell's text.
        cell: String,
        /// The column's type.
        expected: crate::tables::ColumnType,
    },
    /// The computation panicked (a defect of rotorbear); the Python bindings report it so.
    #[error("internal error: the computation panicked")]
    Panicked,
    /// The caller asked the computation to stop ([`crate::interrupt::request`], e.g. on Ctrl-C).
    #[error("interrupted")]
    Interrupted,
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file involved.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A table of a run directory lacks a column this version reads.
    #[error("{path}: no column {column}")]
    MissingColumn {
        /// The table.
        path: String,
        /// The column's header.
        column: String,
    },
    /// A table of a run directory was written by another version: its columns differ.
    #[error("{path}: not {kind} of this version (columns {columns})")]
    ForeignTable {
        /// The table.
        path: String,
        /// What it should be, e.g. `an assumptions table`.
        kind: &'static str,
        /// The columns this version writes, comma-separated.
        columns: String,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidCase`].
    pub fn invalid(field: &str, value: impl std::fmt::Display, rule: impl Into<String>) -> Self {
        Error::InvalidCase {
            field: field.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// True for errors caused by the input (case, overrides, or a run that the input made
    /// diverge), which the CLI reports with exit code 2.
    pub fn is_input_error(&self) -> bool {
        !matches!(
            self,
            Error::Io { .. }
                | Error::Interrupted
                | Error::Panicked
                | Error::Fft { .. }
                | Error::MissingColumn { .. }
                | Error::ForeignTable { .. }
        )
    }
}

/// Result alias used throughout the library.
pub type Result<T> = std::result::Result<T, Error>;
