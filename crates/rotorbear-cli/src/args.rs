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
    /// Simulate one operating point and write its time series and summary.
    Simulate(SimulateArgs),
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
    /// Keep every N-th sample in timeseries.csv.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub decimate: u64,
    /// Write summary.json only (no timeseries.csv).
    #[arg(long)]
    pub summary_only: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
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
