//! What single-run figures require of their input, and the ranges they show.

use std::ops::Range;

use crate::figure::Rejected;
use crate::style::min_max;
use crate::{FigureOptions, PoincareSet, Spectrum, TimeSeries};

/// At least two samples, and as many of each state variable as of `t`.
pub(super) fn check_series(ts: &TimeSeries) -> Result<(), Rejected> {
    let columns = [("x", &ts.x), ("vx", &ts.vx), ("y", &ts.y), ("vy", &ts.vy)];
    check_columns(("t", &ts.t, "samples"), &columns, "samples")
}

/// At least two bins, and as many amplitudes of x and y as frequencies.
pub(super) fn check_spectrum(s: &Spectrum) -> Result<(), Rejected> {
    let columns = [
        ("amplitude_x", &s.amplitude_x),
        ("amplitude_y", &s.amplitude_y),
    ];
    check_columns(
        ("frequency_hz", &s.frequency_hz, "bins"),
        &columns,
        "values",
    )
}

/// The column `base` (name, values, what its values are called) holds at least two values,
/// and each of `columns` (called `unit`) as many.
fn check_columns(
    (base, values, base_unit): (&str, &[f64], &str),
    columns: &[(&str, &Vec<f64>)],
    unit: &str,
) -> Result<(), Rejected> {
    let n = values.len();
    if n < 2 {
        return Err(Rejected::invalid(
            base,
            format!("has {n} {base_unit}, needs at least 2"),
        ));
    }
    for (name, v) in columns {
        if v.len() != n {
            return Err(Rejected::invalid(
                *name,
                format!("has {} {unit} but {base} has {n}", v.len()),
            ));
        }
    }
    Ok(())
}

/// At least one section point.
pub(super) fn check_poincare(set: &PoincareSet) -> Result<(), Rejected> {
    if set.points.is_empty() {
        return Err(Rejected::invalid(
            "points",
            format!("of clock `{}` is empty", set.clock),
        ));
    }
    Ok(())
}

/// Index of the first steady sample (0 when the window is unknown or covers nothing).
pub(super) fn steady_index(ts: &TimeSeries) -> usize {
    match ts.steady_start {
        Some(s) => {
            let i = ts.t.partition_point(|&t| t < s);
            if i + 2 > ts.t.len() {
                0
            } else {
                i
            }
        }
        None => 0,
    }
}

/// Frequency range shown: `fmax` if given, else the data's, trimmed to 1.3× the highest
/// labelled line when lines are given and the data reach far beyond.
pub(super) fn freq_range(s: &Spectrum, opts: &FigureOptions) -> Range<f64> {
    let (f0, f1) = min_max(s.frequency_hz.iter().copied());
    let lo = opts.xlim.map(|l| l.0).unwrap_or(f0.max(0.0));
    let hi = if let Some(f) = opts.fmax {
        f
    } else if let Some((_, b)) = opts.xlim {
        b
    } else {
        let top_line = s
            .lines
            .iter()
            .map(|l| l.frequency_hz)
            .filter(|f| f.is_finite() && *f <= f1)
            .fold(0.0f64, f64::max);
        if top_line > 0.0 {
            (top_line * 1.3).min(f1)
        } else {
            f1
        }
    };
    let hi = if hi > lo { hi } else { lo + 1.0 };
    lo..hi
}

/// Time range shown: `xlim` if given, else the whole series.
pub(super) fn time_range(ts: &TimeSeries, opts: &FigureOptions) -> Range<f64> {
    match opts.xlim {
        Some((a, b)) => a..b,
        None => ts.t[0]..ts.t[ts.t.len() - 1],
    }
}

/// The `i`-th panel letter: a, b, c, …
pub(super) fn letter(i: usize) -> char {
    (b'a' + (i % 26) as u8) as char
}
