//! Stopping a long computation from outside: a process-wide request flag.
//!
//! Like the SIGINT it usually stands for, the request is process-wide: [`request`] stops every
//! simulation running in the process at its next sample (within microseconds), including the
//! points of a sweep, the lanes of an ensemble and the trials of a calibration, which then fail
//! with [`Error::Interrupted`](crate::Error::Interrupted). The caller that requested the stop
//! [`clear`]s the flag once its computation has returned.
//!
//! It is public for a host that keeps its process alive across a Ctrl-C: the Python package
//! (`rotorbear-py`) calls [`request`] when Python's signal check raises `KeyboardInterrupt`
//! and [`clear`] after the worker returned. The command-line tool does not use it: SIGINT's
//! default action ends the process, and an interrupted sweep resumes from the rows it wrote.
//! Only the library reads the flag.
//!
//! ```
//! use rotorbear::{case::Case, interrupt, simulate, Error};
//! let case = Case::builtin("paper-6804").unwrap();
//! interrupt::request();
//! let r = simulate::run(&case, &mut simulate::Recorder::new(f64::INFINITY, 1));
//! interrupt::clear();
//! assert!(matches!(r, Err(Error::Interrupted)));
//! ```
//!
//! The analysis of a finished run stops the same way:
//!
//! ```
//! use rotorbear::{analysis, case::Case, interrupt, simulate, Error};
//! let mut case = Case::builtin("paper-6804").unwrap();
//! case.set("simulation.duration", "0.2").unwrap();
//! let mut recorder = simulate::Recorder::new(analysis::window_start(&case), 1);
//! simulate::run(&case, &mut recorder).unwrap();
//! assert!(analysis::analyze(&case, &recorder.samples).is_ok());
//! interrupt::request();
//! let r = analysis::analyze(&case, &recorder.samples);
//! interrupt::clear();
//! assert!(matches!(r, Err(Error::Interrupted)));
//! ```

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every running computation to stop at its next sample.
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Withdraws the request (call it after the interrupted computation has returned).
pub fn clear() {
    REQUESTED.store(false, Ordering::Relaxed);
}

/// `Err(Error::Interrupted)` once a stop has been requested: the check of the long loops of
/// the analysis (one atomic load; put it where a loop's pass takes well under 0.1 s).
#[inline]
pub(crate) fn check() -> crate::Result<()> {
    if is_requested() {
        Err(crate::Error::Interrupted)
    } else {
        Ok(())
    }
}

/// Whether a stop has been requested.
#[inline]
pub(crate) fn is_requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
