//! The fundamental-frequency analysis of a steady window (x and y), as `analysis.json`'s
//! `frequencies` reports it: each coordinate's strongest NAFF lines ([`super::frequencies`])
//! on the record decimated below [`PASS_ORDER`] times the largest forcing frequency ([`super::frequencies_decimate`]), one shared
//! basis (the forcing frequencies, then the free ones in order of discovery), each line's
//! integer combination with its residual and tolerance, the torus dimension, the frequency
//! diffusion of the free frequencies, and the section dimension the torus implies.
//!
//! **Tolerance of a line.** The window's two halves are analysed as well. A line's frequency
//! error over the whole window is far below its error over a half (with the Hann window the
//! error of a quasi-periodic line falls as T⁻⁴, Laskar 1993, so 16× from a half to the whole),
//! so the larger distance of the two halves' frequencies from the whole window's bounds the
//! whole window's error from above: that distance is the line's tolerance (never below
//! [`RELATIVE_FLOOR`]·f, the method's own accuracy on a synthetic signal). A line that is
//! not found in a half within one bin of the half (2/T) is not resolved by the window (two
//! lines closer than the window separates, a line whose frequency drifts, or a line too weak
//! for a half): its tolerance is the window's bin 1/T, the resolution of a Fourier analysis
//! over T. A combination k·b explains a line when |f − k·b| is within the line's tolerance
//! plus Σ|k_i|·(tolerance of b_i) (the forcing frequencies are exact); its order |k|₁ is
//! bounded by [`ORDER_BOUND`]. A line no combination explains joins the basis as a free
//! frequency only if it is resolved; an unresolved line (or one beyond [`MAX_BASIS`]) keeps
//! its nearest combination with a residual above its tolerance.
//!
//! **Order bound.** A chance match needs a combination within the tolerance: with d basis
//! frequencies there are about (2K)^d/d! combinations of order ≤ K spread over ±K·f_max, so
//! for d = 4, K = 6 and f_max ≈ 200 Hz (BPF) about 0.5 per Hz: a resolved line with a tolerance
//! of 10⁻³ Hz is matched by chance with a probability ≈ 10⁻³. K = 6 admits the third-order
//! tones of the paper case (BPF − 2f₁, BPF − f₁ − f₂) with room.

use super::frequencies::{self, nearest_combination_within, RealLine, MAX_BASIS};
use super::frequencies_decimate::Decimator;
use super::geometry::SectionGeometry;
use crate::tables::{Cell, ColumnType, Table, TableSchema};
use crate::Result;
use serde::{Deserialize, Serialize};

/// The band analysed, in multiples of the largest forcing frequency: lines above
/// `PASS_ORDER`·max(1X, BPF) are not reported (the paper's case at 2500 rpm: 993 Hz, the 30
/// strongest lines of its runs lie below 400 Hz). Without a forcing frequency the record is
/// analysed whole.
pub const PASS_ORDER: f64 = 5.0;
/// The bound K on a combination's order |k|₁ (see the module docs).
pub const ORDER_BOUND: i32 = 6;
/// Smallest tolerance, relative to the line's frequency: NAFF's accuracy on a synthetic
/// quasi-periodic signal over 1000 periods is 1.3·10⁻¹² (frequencies_tests.rs).
pub const RELATIVE_FLOOR: f64 = 1e-10;
/// Lines weaker than this share of their coordinate's strongest are not analysed: the floor
/// of the fixed-step integration's noise. In the damped paper case (1.46 kg, c = 100 N·s/m,
/// 12 s run), where the free vibration has decayed by e^(−c t/2M) = e^(−205) and every line
/// must be a combination of 1X and BPF, lines that are none appear at ≤ 5·10⁻⁶ of the
/// strongest; the floor lies above them.
pub const AMPLITUDE_FLOOR: f64 = 1e-5;
/// Default lines per coordinate (`analysis.frequency_lines`).
pub const DEFAULT_LINES: usize = crate::case::DEFAULT_FREQUENCY_LINES;

/// One line of `frequencies.lines`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyLine {
    /// `x` or `y`.
    pub coordinate: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Amplitude A of A cos(2πft + φ) (m).
    pub amplitude_m: f64,
    /// Phase φ at the window's first sample (rad).
    pub phase_rad: f64,
    /// The integers k, one per basis frequency.
    pub combination: Vec<i32>,
    /// f − k·b (Hz); above `tolerance_hz` in magnitude when no combination explains the line.
    pub residual_hz: f64,
    /// The tolerance the decision used: the line's own plus Σ|k_i| times the basis
    /// frequencies' (Hz).
    pub tolerance_hz: f64,
}

/// `analysis.json`'s `frequencies`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyReport {
    /// The basis: the forcing frequencies, then the free ones in order of discovery (Hz).
    pub basis_hz: Vec<f64>,
    /// `1X`, `BPF` (or `1X/2` for a gamma-zero cage with an odd ball count), then `f1`, `f2`, ….
    pub basis_labels: Vec<String>,
    /// The basis size.
    pub torus_dimension: usize,
    /// The largest relative change of a free frequency between the window's halves; None when
    /// there is no free frequency.
    pub diffusion: Option<f64>,
    /// The bound K on |k|₁.
    pub order_bound: i32,
    /// The dimension of a stroboscopic section of a torus of `torus_dimension`: one less.
    pub section_dimension_expected: usize,
    /// Whether D₂ of the shaft section lies within two standard errors of
    /// `section_dimension_expected`; None without a section geometry.
    pub d2_matches: Option<bool>,
    /// The lines, x's then y's, each strongest first.
    pub lines: Vec<FrequencyLine>,
}

/// What [`analyze_frequencies`] needs besides the record.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencySettings {
    /// The forcing frequencies with their labels (Hz).
    pub forcing: Vec<(String, f64)>,
    /// Lines per coordinate.
    pub lines: usize,
}

/// A line found over the whole window, with its tolerance.
struct Found {
    coordinate: &'static str,
    line: RealLine,
    tolerance: f64,
    resolved: bool,
}

/// The lines of one coordinate: NAFF on the decimated record and on its halves.
struct Coordinate {
    lines: Vec<Found>,
    halves: [Vec<f64>; 2],
}

fn coordinate(
    name: &'static str,
    x: &[f64],
    dt: f64,
    lines: usize,
    decimator: Option<&Decimator>,
) -> Result<Coordinate> {
    let (record, step, shift, top) = match decimator {
        Some(d) => (
            d.apply(x),
            d.output_dt(),
            d.half_length() as f64 * dt,
            d.pass_hz,
        ),
        None => (x.to_vec(), dt, 0.0, f64::INFINITY),
    };
    let keep = |l: &RealLine| l.frequency_hz <= top;
    let whole: Vec<RealLine> =
        frequencies::real_lines_above(&record, step, lines, AMPLITUDE_FLOOR)?
            .into_iter()
            .filter(keep)
            .collect();
    let half = record.len() / 2;
    let halves = [&record[..half], &record[half..2 * half]].map(|h| {
        frequencies::real_lines_above(h, step, lines, AMPLITUDE_FLOOR).map(|ls| {
            ls.iter()
                .filter(|l| keep(l))
                .map(|l| l.frequency_hz)
                .collect::<Vec<f64>>()
        })
    });
    let [first, second] = halves;
    let halves = [first?, second?];
    let span = record.len() as f64 * step;
    let lines = whole
        .into_iter()
        .map(|mut line| {
            if let Some(d) = decimator {
                line.amplitude /= d.gain(line.frequency_hz);
                let phase = line.phase_rad - std::f64::consts::TAU * line.frequency_hz * shift;
                line.phase_rad = wrap(phase);
            }
            let f = line.frequency_hz;
            let deviation = halves
                .iter()
                .map(|h| nearest(h, f).map(|g| (g - f).abs()))
                .try_fold(0f64, |sum, d| {
                    d.filter(|d| *d <= 1.0 / span).map(|d| sum + d)
                });
            Found {
                coordinate: name,
                line,
                tolerance: deviation
                    .unwrap_or(1.0 / span)
                    .max(RELATIVE_FLOOR * f.abs()),
                resolved: deviation.is_some_and(|d| d <= 0.5 / span),
            }
        })
        .collect();
    Ok(Coordinate { lines, halves })
}

/// The angle in (−π, π].
fn wrap(phase: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let p = phase.rem_euclid(TAU);
    if p > PI {
        p - TAU
    } else {
        p
    }
}

/// The frequency of `lines` nearest to `f`.
fn nearest(lines: &[f64], f: f64) -> Option<f64> {
    lines
        .iter()
        .copied()
        .min_by(|a, b| (a - f).abs().total_cmp(&(b - f).abs()))
}

/// The factor (≥ 1) by which the halves' tolerances are scaled so that they cover the error
/// of the lines at the forcing frequencies, which are known exactly: for each forcing
/// frequency the resolved line nearest to it (in either coordinate, taken as the forcing's line
/// when within [`RECOGNISED`] of its tolerances), |f − f_forcing| over its tolerance. A modulation the window does not resolve
/// biases both halves alike, which the halves' spread alone would miss.
fn forcing_calibration(x: &[Found], y: &[Found], forcing: &[(String, f64)]) -> f64 {
    forcing
        .iter()
        .filter_map(|(_, b)| {
            x.iter()
                .chain(y)
                .filter(|l| l.resolved)
                .min_by(|p, q| {
                    (p.line.frequency_hz - b)
                        .abs()
                        .total_cmp(&(q.line.frequency_hz - b).abs())
                })
                .map(|l| (l.line.frequency_hz - b).abs() / l.tolerance)
                .filter(|r| *r <= RECOGNISED)
        })
        .fold(1.0, f64::max)
}

/// A line within this many of its tolerances of a forcing frequency is taken as that
/// forcing's line in [`forcing_calibration`] (farther, it is another line).
const RECOGNISED: f64 = 10.0;

/// The frequency analysis of the window's `x` and `y` (sampled every `dt`, s), the forcing
/// frequencies given, with the geometry of the shaft section when there is one.
pub fn analyze_frequencies(
    x: &[f64],
    y: &[f64],
    dt: f64,
    settings: &FrequencySettings,
    shaft_section: Option<&SectionGeometry>,
) -> Result<FrequencyReport> {
    let largest = settings.forcing.iter().map(|f| f.1).fold(0.0, f64::max);
    let decimator = (largest > 0.0)
        .then(|| Decimator::for_band(dt, PASS_ORDER * largest))
        .flatten();
    let cx = coordinate("x", x, dt, settings.lines, decimator.as_ref())?;
    let mut cy = coordinate("y", y, dt, settings.lines, decimator.as_ref())?;
    let mut cx = cx;
    let scale = forcing_calibration(&cx.lines, &cy.lines, &settings.forcing);
    for found in cx.lines.iter_mut().chain(cy.lines.iter_mut()) {
        found.tolerance *= scale;
    }
    // one basis for both coordinates, built from the strongest line down
    let mut order: Vec<&Found> = cx.lines.iter().chain(&cy.lines).collect();
    order.sort_by(|a, b| b.line.amplitude.total_cmp(&a.line.amplitude));
    let mut basis: Vec<f64> = settings.forcing.iter().map(|f| f.1).collect();
    let mut basis_tolerance = vec![0.0; basis.len()];
    let mut labels: Vec<String> = settings.forcing.iter().map(|f| f.0.clone()).collect();
    let max_basis = MAX_BASIS.max(basis.len());
    for found in &order {
        let f = found.line.frequency_hz;
        let explained =
            nearest_combination_within(f, &basis, &basis_tolerance, ORDER_BOUND, found.tolerance)
                .is_some();
        if !explained && found.resolved && basis.len() < max_basis {
            basis.push(f);
            basis_tolerance.push(found.tolerance);
            labels.push(format!("f{}", basis.len() - settings.forcing.len()));
        }
    }
    let lines = cx
        .lines
        .iter()
        .chain(&cy.lines)
        .map(|found| line_of(found, &basis, &basis_tolerance))
        .collect();
    let free = &basis[settings.forcing.len()..];
    let diffusion = (!free.is_empty())
        .then(|| {
            let halves = |i: usize| [cx.halves[i].clone(), cy.halves[i].clone()].concat();
            frequencies::diffusion(free, &halves(0), &halves(1)).relative_change
        })
        .filter(|d| d.is_finite());
    let n = basis.len();
    let expected = n.saturating_sub(1);
    Ok(FrequencyReport {
        torus_dimension: n,
        basis_hz: basis,
        basis_labels: labels,
        diffusion,
        order_bound: ORDER_BOUND,
        section_dimension_expected: expected,
        d2_matches: shaft_section.map(|g| {
            (g.correlation_dimension - expected as f64).abs() <= 2.0 * g.dimension_uncertainty
        }),
        lines,
    })
}

/// A line of the report: its combination of the final basis (the nearest within the order
/// bound, whether or not it explains the line).
fn line_of(found: &Found, basis: &[f64], basis_tolerance: &[f64]) -> FrequencyLine {
    let f = found.line.frequency_hz;
    let own = found.tolerance;
    let (combination, residual) =
        nearest_combination_within(f, basis, basis_tolerance, ORDER_BOUND, own)
            .or_else(|| frequencies::closest_combination(f, basis, ORDER_BOUND))
            .unwrap_or_else(|| (vec![0; basis.len()], f));
    let tolerance = own
        + combination
            .iter()
            .zip(basis_tolerance)
            .map(|(k, t)| k.unsigned_abs() as f64 * t)
            .sum::<f64>();
    FrequencyLine {
        coordinate: found.coordinate.into(),
        frequency_hz: f,
        amplitude_m: found.line.amplitude,
        phase_rad: found.line.phase_rad,
        combination,
        residual_hz: residual,
        tolerance_hz: tolerance,
    }
}

impl FrequencyReport {
    /// The lines as the table `frequencies`: `coordinate`, `frequency_hz`, `amplitude_m`,
    /// `phase_rad`, `residual_hz`, `tolerance_hz`, then one integer column per basis
    /// frequency named after its label (`1X`, `BPF`, `f1`, …).
    pub fn table(&self) -> Table {
        let mut columns: Vec<(&str, ColumnType)> = vec![
            ("coordinate", ColumnType::Text),
            ("frequency_hz", ColumnType::Float),
            ("amplitude_m", ColumnType::Float),
            ("phase_rad", ColumnType::Float),
            ("residual_hz", ColumnType::Float),
            ("tolerance_hz", ColumnType::Float),
        ];
        columns.extend(
            self.basis_labels
                .iter()
                .map(|l| (l.as_str(), ColumnType::Int)),
        );
        let mut table = Table::new(TableSchema::new("frequencies", &columns));
        for l in &self.lines {
            let cells = [
                Cell::Text(l.coordinate.clone()),
                Cell::float(l.frequency_hz),
                Cell::float(l.amplitude_m),
                Cell::float(l.phase_rad),
                Cell::float(l.residual_hz),
                Cell::float(l.tolerance_hz),
            ];
            let integers = l.combination.iter().map(|&k| Cell::Int(i64::from(k)));
            table.push_row(cells.into_iter().chain(integers));
        }
        table
    }
}
