//! The `rotorbear` command-line tool: parse, validate, call the library, write files.
//!
//! `main` only maps the result of [`run`] to an exit code: 0 on success, 2 for bad input
//! (arguments, case files, values, or a run the input made diverge), 1 for anything else.

mod analyze_cmd;
mod args;
mod bounds;
mod calibrate_cmd;
mod contact_cmd;
mod keys_cmd;
mod map_cmd;
mod modes_cmd;
mod orbit_cmd;
mod output;
mod plot_cmd;
mod report;
mod reproduce;
mod simulate_cmd;
mod sweep_cmd;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_default_sigpipe();
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Rust ignores SIGPIPE, so `rotorbear … | head` would panic in `println!` once `head` has
/// gone; like other Unix tools, end quietly instead. Only standard output and error can raise
/// it (files are not pipes), and an interrupted sweep resumes from what it already wrote.
fn restore_default_sigpipe() {
    // SAFETY: called first thing in `main`, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn run() -> Result<(), CliError> {
    let cli = <args::Cli as clap::Parser>::parse();
    match cli.command {
        args::Command::Simulate(a) => simulate_cmd::simulate(a),
        args::Command::Analyze(a) => analyze_cmd::analyze(a),
        args::Command::Sweep(a) => sweep_cmd::sweep(a),
        args::Command::Merge(a) => sweep_cmd::merge(a),
        args::Command::Slurm(a) => sweep_cmd::slurm(a),
        args::Command::Plot(a) => plot_cmd::plot(a),
        args::Command::Calibrate(a) => calibrate_cmd::calibrate(a),
        args::Command::Reproduce(a) => reproduce::reproduce(a),
        args::Command::Modes(a) => modes_cmd::modes(a),
        args::Command::Contact(a) => contact_cmd::contact(a),
        args::Command::Keys(a) => keys_cmd::keys(a),
        args::Command::Map(a) => map_cmd::map(a),
        args::Command::Orbit(a) => orbit_cmd::orbit(a),
        args::Command::Continue(a) => orbit_cmd::continue_branch(a),
    }
}

/// An error that ends the program.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// From the library.
    #[error("{0}")]
    Library(#[from] rotorbear::Error),
    /// Bad command-line usage that clap could not catch: the message names the flag, the value
    /// and the rule.
    #[error("{0}")]
    Usage(String),
    /// From the figure library.
    #[error("{0}")]
    Plot(#[from] rotorbear_plot::PlotError),
    /// Reading or writing a file (or directory) failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// `rotorbear orbit` / `continue` failed; `kept` says what was written before it did.
    #[error("{source}{kept}")]
    Orbit {
        /// Why.
        source: Box<rotorbear::orbit::summary::RotorOrbitError>,
        /// What was kept (empty when nothing was written).
        kept: String,
    },
    /// `rotorbear slurm` could not find its own binary to write into the job scripts.
    #[error("cannot locate the rotorbear binary: {0}")]
    CurrentExe(#[source] std::io::Error),
    /// `rotorbear slurm --submit` could not start `sbatch`.
    #[error("cannot run sbatch: {0} (is Slurm installed?)")]
    SbatchMissing(#[source] std::io::Error),
    /// `sbatch` refused a job.
    #[error("sbatch {args}: {stderr}")]
    SbatchFailed {
        /// The arguments given to sbatch, space-separated.
        args: String,
        /// What sbatch wrote to standard error, trimmed.
        stderr: String,
    },
}

impl CliError {
    /// A failed read or write of `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        CliError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    fn exit_code(&self) -> u8 {
        match self {
            CliError::Library(e) if e.is_input_error() => 2,
            CliError::Usage(_) => 2,
            CliError::Orbit { source, .. }
                if matches!(
                    **source,
                    rotorbear::orbit::summary::RotorOrbitError::Refused(_)
                ) =>
            {
                2
            }
            CliError::Plot(
                rotorbear_plot::PlotError::MissingData { .. }
                | rotorbear_plot::PlotError::InvalidData { .. }
                | rotorbear_plot::PlotError::InvalidOption { .. }
                | rotorbear_plot::PlotError::UnknownFigure { .. }
                | rotorbear_plot::PlotError::UnknownMotionClass { .. },
            ) => 2,
            _ => 1,
        }
    }
}
