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
    /// An analysis could not be computed from the data given.
    #[error("analysis: {0}")]
    Analysis(String),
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
                | Error::MissingColumn { .. }
                | Error::ForeignTable { .. }
        )
    }
}

/// Result alias used throughout the library.
pub type Result<T> = std::result::Result<T, Error>;
