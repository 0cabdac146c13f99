//! The analysis's CSV tables: Poincaré sections, spectra and orbits.

use super::spectrum::Spectrum;
use super::AnalysisReport;
use crate::simulate::StoredSample;
use crate::{Error, Result};

fn io_err(path: &str) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_string(),
        source,
    }
}

/// Writes `poincare.csv`: `clock,index,t,x,vx,y,vy` (s, m, m/s), every section in turn.
/// `path` names the destination in errors.
pub fn write_poincare_csv(
    mut w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<()> {
    writeln!(w, "clock,index,t,x,vx,y,vy").map_err(io_err(path))?;
    for s in &report.sections {
        for p in &s.points {
            let [x, vx, y, vy] = p.state;
            writeln!(
                w,
                "{},{},{},{x:e},{vx:e},{y:e},{vy:e}",
                s.clock, p.index, p.t
            )
            .map_err(io_err(path))?;
        }
    }
    w.flush().map_err(io_err(path))
}

/// Writes `frequencies.csv`, the table [`super::FrequencyReport::table`] of the report's
/// fundamental-frequency lines (header and one row per line). `Ok(false)` and nothing written
/// when the report has no frequency analysis.
pub fn write_frequencies_csv(
    mut w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<bool> {
    let Some(f) = &report.frequencies else {
        return Ok(false);
    };
    let table = f.table();
    let mut text = table.schema.header();
    text.push('\n');
    table.push_csv(&mut text);
    w.write_all(text.as_bytes()).map_err(io_err(path))?;
    w.flush().map_err(io_err(path))?;
    Ok(true)
}

/// Writes `spectrum.csv`: `frequency_hz,amplitude_x,amplitude_y` (Hz, m, m).
pub fn write_spectrum_csv(
    w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<()> {
    write_bins(w, &report.spectrum_bins, f64::INFINITY, path)
}

/// Writes the envelope spectrum `frequency_hz,amplitude_x,amplitude_y` (m) from 0 to the pass
/// band's width — the range a demodulated envelope can carry (its content above that is the
/// band-pass's leakage). `Ok(false)` and nothing written when the report has no envelope.
pub fn write_envelope_csv(
    w: impl std::io::Write,
    report: &AnalysisReport,
    path: &str,
) -> Result<bool> {
    let Some(env) = &report.envelope else {
        return Ok(false);
    };
    write_bins(w, &env.bins, env.band_hz[1] - env.band_hz[0], path)?;
    Ok(true)
}

/// Writes `frequency_hz,amplitude_x,amplitude_y` of the bins of `s` up to `top` (Hz). A stop
/// request ([`crate::interrupt`]) ends it between two blocks of 65 536 bins (a long run's
/// spectrum has millions).
fn write_bins(mut w: impl std::io::Write, s: &Spectrum, top: f64, path: &str) -> Result<()> {
    writeln!(w, "frequency_hz,amplitude_x,amplitude_y").map_err(io_err(path))?;
    let bins = s.frequencies.iter().zip(&s.amplitude_x).zip(&s.amplitude_y);
    for (i, ((f, ax), ay)) in bins.enumerate() {
        if i % 65_536 == 0 {
            crate::interrupt::check()?;
        }
        if *f > top {
            break;
        }
        writeln!(w, "{f},{ax:e},{ay:e}").map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))
}

/// Writes orbit and phase-portrait data `t,x,vx,y,vy` (x–y orbit, x–ẋ and y–ẏ portraits),
/// every `stride`-th sample of the window.
pub fn write_orbit_csv(
    mut w: impl std::io::Write,
    samples: &[StoredSample],
    stride: usize,
    path: &str,
) -> Result<()> {
    writeln!(w, "t,x,vx,y,vy").map_err(io_err(path))?;
    for s in samples.iter().step_by(stride.max(1)) {
        let [x, vx, y, vy] = s.state;
        writeln!(w, "{},{x:e},{vx:e},{y:e},{vy:e}", s.t).map_err(io_err(path))?;
    }
    w.flush().map_err(io_err(path))
}
