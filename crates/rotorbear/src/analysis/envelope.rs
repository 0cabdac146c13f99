//! Envelope spectrum (the demodulation that diagnoses bearing defects) and the characteristic
//! defect lines in a spectrum.
//!
//! Method (Randall & Antoni, *Mech. Syst. Signal Process.* 25 (2011) 485, Sec. 3): the record
//! is band-pass filtered around a resonance the impacts excite (an ideal FFT filter: bins
//! outside `[f_lo, f_hi]` set to zero), its analytic signal `x_b + i H{x_b}` formed with the
//! Hilbert transform (`H` multiplies bin k > 0 by −i), and the magnitude — the envelope — is
//! analysed like any record by [`Spectrum::of`] (the Hann-window amplitude spectrum, mean
//! removed). Impacts at a defect frequency f_d modulate the resonance, so the envelope
//! spectrum shows f_d and its harmonics however high the carrier is.

use super::spectrum::{Line, Spectrum};
use super::{fft_failed, require_samples};
use crate::bearing::CharacteristicFrequencies;
use crate::{Error, Result};
use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// The envelope |x_b + i H{x_b}| of `signal` (sampled at `dt`, s) band-passed to
/// `[band.0, band.1]` Hz.
pub fn envelope(signal: &[f64], dt: f64, band: (f64, f64)) -> Result<Vec<f64>> {
    let n = signal.len();
    require_samples("an envelope", n, 8)?;
    let nyquist = 0.5 / dt;
    if !(band.0 >= 0.0 && band.0 < band.1 && band.1 <= nyquist) {
        return Err(Error::EnvelopeBand {
            low_hz: band.0,
            high_hz: band.1,
            nyquist_hz: nyquist,
        });
    }
    // this thread's plans for n (built once per length; a plan is the same whoever builds it)
    let (forward, inverse) = super::fft_cache::plans(n);
    let mut input = signal.to_vec();
    let mut spectrum = forward.make_output_vec();
    forward
        .process(&mut input, &mut spectrum)
        .map_err(fft_failed("FFT"))?;
    let df = 1.0 / (n as f64 * dt);
    let last = spectrum.len() - 1;
    for (k, c) in spectrum.iter_mut().enumerate() {
        let f = k as f64 * df;
        // DC and Nyquist have no analytic-signal counterpart: drop them with the stop band
        if f < band.0 || f > band.1 || k == 0 || (n.is_multiple_of(2) && k == last) {
            *c = Complex::new(0.0, 0.0);
        }
    }
    let mut hilbert: Vec<Complex<f64>> =
        spectrum.iter().map(|c| Complex::new(c.im, -c.re)).collect();
    let mut band_passed = inverse.make_output_vec();
    let mut quadrature = inverse.make_output_vec();
    inverse
        .process(&mut spectrum, &mut band_passed)
        .map_err(fft_failed("inverse FFT"))?;
    inverse
        .process(&mut hilbert, &mut quadrature)
        .map_err(fft_failed("inverse FFT"))?;
    let scale = 1.0 / n as f64;
    Ok(band_passed
        .iter()
        .zip(&quadrature)
        .map(|(a, b)| scale * super::spectrum::magnitude(*a, *b))
        .collect())
}

/// Envelope spectra of x and y (amplitudes in m per bin) with the band `band` (Hz).
pub fn envelope_spectrum(x: &[f64], y: &[f64], dt: f64, band: (f64, f64)) -> Result<Spectrum> {
    Spectrum::of(&envelope(x, dt, band)?, &envelope(y, dt, band)?, dt)
}

/// A characteristic frequency found (or not) in a spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CharacteristicLine {
    /// `FTF`, `BPFO`, `BPFI`, `BSF` or `2×BSF`.
    pub name: String,
    /// The kinematic frequency (Hz).
    pub frequency_hz: f64,
    /// √(A_x² + A_y²) of the spectrum line within the tolerance of it (m), 0 when none.
    pub amplitude: f64,
    /// Rank of that line among the spectrum's lines (1 = largest), if present.
    pub rank: Option<usize>,
}

/// Labels `line` with the simplest `h·F ± m·1X` or `h·F ± m·FTF` (F one of the characteristic
/// frequencies, h = 1 … 3, m = 0 … 2) within `tolerance_hz`; returns false (label unchanged)
/// when none matches.
pub fn label_characteristic(
    line: &mut Line,
    freqs: &CharacteristicFrequencies,
    tolerance_hz: f64,
) -> bool {
    let mut best: Option<(u32, f64, String)> = None;
    for (name, f) in freqs.labelled() {
        if f <= 0.0 {
            continue;
        }
        for h in 1..=3u32 {
            for (side, fm) in [("X", freqs.shaft_hz), ("FTF", freqs.ftf_hz)] {
                for m in -2i32..=2 {
                    if m != 0 && (fm <= 0.0 || name == "FTF") {
                        continue;
                    }
                    if m == 0 && side == "FTF" {
                        continue;
                    }
                    let target = h as f64 * f + m as f64 * fm;
                    let err = (line.frequency_hz - target).abs();
                    let cost = h + m.unsigned_abs();
                    if target > 0.0
                        && err <= tolerance_hz
                        && best.as_ref().is_none_or(|(c, e, _)| (cost, err) < (*c, *e))
                    {
                        let head = if h == 1 {
                            name.to_string()
                        } else {
                            format!("{h}·{name}")
                        };
                        let label = match (m, side) {
                            (0, _) => head,
                            (m, "X") => format!("{head}{m:+}X"),
                            (m, _) if m.abs() == 1 => {
                                format!("{head}{}FTF", if m > 0 { "+" } else { "-" })
                            }
                            (m, _) => format!("{head}{m:+}FTF"),
                        };
                        best = Some((cost, err, label));
                    }
                }
            }
        }
    }
    match best {
        Some((_, _, label)) => {
            line.label = label;
            true
        }
        None => false,
    }
}

/// Where each characteristic frequency stands among `lines` (largest first), matched within
/// `tolerance_hz`.
pub fn characteristic_lines(
    lines: &[Line],
    freqs: &CharacteristicFrequencies,
    tolerance_hz: f64,
) -> Vec<CharacteristicLine> {
    freqs
        .labelled()
        .iter()
        .map(|&(name, f)| {
            let hit = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| (l.frequency_hz - f).abs() <= tolerance_hz)
                .min_by(|a, b| {
                    (a.1.frequency_hz - f)
                        .abs()
                        .total_cmp(&(b.1.frequency_hz - f).abs())
                });
            CharacteristicLine {
                name: name.to_string(),
                frequency_hz: f,
                amplitude: hit.map_or(0.0, |(_, l)| {
                    super::spectrum::magnitude(l.amplitude_x, l.amplitude_y)
                }),
                rank: hit.map(|(i, _)| i + 1),
            }
        })
        .collect()
}

/// The envelope analysis in `analysis.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeSummary {
    /// Pass band [low, high] (Hz).
    pub band_hz: [f64; 2],
    /// Where the band came from: `analysis.envelope_band` or `contact resonance f_x = … Hz`.
    pub band_source: String,
    /// Frequency resolution (Hz).
    pub resolution_hz: f64,
    /// The (up to 20) largest envelope lines, labelled with the characteristic frequencies.
    pub dominant_lines: Vec<Line>,
    /// Each characteristic frequency's line in the envelope spectrum.
    pub characteristic: Vec<CharacteristicLine>,
    /// The envelope spectrum's bins (not serialised).
    #[serde(skip)]
    pub bins: Spectrum,
}

/// The envelope analysis of x and y (sampled at `dt`, s) in `band` (Hz), its lines labelled
/// with `freqs`, keeping lines above `line_threshold` of the largest.
pub fn analyse(
    x: &[f64],
    y: &[f64],
    dt: f64,
    band: (f64, f64),
    band_source: String,
    freqs: &CharacteristicFrequencies,
    line_threshold: f64,
) -> Result<EnvelopeSummary> {
    let bins = envelope_spectrum(x, y, dt, band)?;
    let tol = 0.5 * bins.resolution_hz;
    let mut lines = bins.lines(line_threshold);
    for l in &mut lines {
        if !label_characteristic(l, freqs, tol) {
            super::spectrum::label_line(
                l,
                freqs.shaft_hz,
                freqs.bpfo_hz,
                0.25 * bins.resolution_hz,
            );
        }
    }
    let characteristic = characteristic_lines(&lines, freqs, tol.max(1.5 * bins.resolution_hz));
    lines.truncate(20);
    Ok(EnvelopeSummary {
        band_hz: [band.0, band.1],
        band_source,
        resolution_hz: bins.resolution_hz,
        dominant_lines: lines,
        characteristic,
        bins,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_envelope_of_an_amplitude_modulated_carrier_is_its_modulation() {
        // x = (1 + m cos 2π f_m t) cos 2π f_c t: the envelope is 1 + m cos 2π f_m t (closed
        // form), so the envelope spectrum has one line m at f_m.
        let (dt, n) = (1e-4, 20000);
        let (fc, fm, m) = (1500.0, 37.0, 0.4);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                (1.0 + m * (2.0 * PI * fm * t).cos()) * (2.0 * PI * fc * t).cos()
            })
            .collect();
        let e = envelope(&x, dt, (1000.0, 2000.0)).unwrap();
        let worst = e[2000..18000]
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let t = (i + 2000) as f64 * dt;
                (v - (1.0 + m * (2.0 * PI * fm * t).cos())).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-3, "worst envelope error {worst}");
        let s = envelope_spectrum(&x, &x, dt, (1000.0, 2000.0)).unwrap();
        let lines = s.lines(1e-2);
        assert!((lines[0].frequency_hz - fm).abs() < 0.05, "{lines:?}");
        assert!((lines[0].amplitude_x - m).abs() < 0.01, "{lines:?}");
        // a band that misses the carrier sees nothing
        let quiet = envelope(&x, dt, (3000.0, 4000.0)).unwrap();
        assert!(quiet.iter().all(|v| *v < 1e-9));
        assert!(envelope(&x, dt, (2000.0, 1000.0)).is_err());
    }

    #[test]
    fn reused_plans_give_the_envelope_of_freshly_built_ones() {
        // 15 001 samples (3²·1667: Rader's algorithm inside) and an even length; each thread
        // starts with an empty planner, so its first call plans afresh
        let signal = |n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let t = i as f64 * 1e-4;
                    (1.0 + 0.3 * (2.0 * PI * 41.6 * t).cos()) * (2.0 * PI * 1300.0 * t).cos()
                })
                .collect()
        };
        for n in [15001, 4096] {
            let x = signal(n);
            let (fresh, reused) = std::thread::spawn({
                let x = x.clone();
                move || {
                    let a = envelope(&x, 1e-4, (900.0, 1700.0)).unwrap();
                    (a, envelope(&x, 1e-4, (900.0, 1700.0)).unwrap())
                }
            })
            .join()
            .unwrap();
            // a thread whose planner already holds other lengths' plans
            let after_others = std::thread::spawn(move || {
                envelope(&signal(3001), 1e-4, (900.0, 1700.0)).unwrap();
                envelope(&x, 1e-4, (900.0, 1700.0)).unwrap()
            })
            .join()
            .unwrap();
            let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<u64>>();
            assert_eq!(bits(&fresh), bits(&reused), "n = {n}");
            assert_eq!(bits(&fresh), bits(&after_others), "n = {n}");
        }
    }

    #[test]
    fn characteristic_labels_name_harmonics_and_sidebands() {
        let case = crate::case::Case::builtin("paper-6804").unwrap();
        let f = CharacteristicFrequencies::at_rpm(&case.bearing, 2500.0);
        let mut l = Line {
            frequency_hz: f.bpfi_hz + f.shaft_hz,
            amplitude_x: 1.0,
            amplitude_y: 0.0,
            label: String::new(),
            shaft_order: None,
            ball_pass_order: None,
        };
        assert!(label_characteristic(&mut l, &f, 0.1));
        assert_eq!(l.label, "BPFI+1X");
        l.frequency_hz = f.two_bsf_hz - f.ftf_hz;
        assert!(label_characteristic(&mut l, &f, 0.1));
        assert_eq!(l.label, "2×BSF-FTF");
        l.frequency_hz = 2.0 * f.bpfo_hz;
        assert!(label_characteristic(&mut l, &f, 0.1));
        assert_eq!(l.label, "2·BPFO");
        l.frequency_hz = 1.0;
        assert!(!label_characteristic(&mut l, &f, 0.1));
    }
}

/// The characteristic frequencies of a run and where each stands in its (raw) spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DefectFrequencies {
    /// FTF, BPFO, BPFI, BSF and 2×BSF (Hz).
    pub frequencies: CharacteristicFrequencies,
    /// Each one's line in the amplitude spectrum of x and y.
    pub spectrum_lines: Vec<CharacteristicLine>,
    /// Why there is no envelope spectrum, when there is none (a shaft at rest, no band).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_skipped: Option<String>,
}

/// The pass band of a case's envelope analysis (Hz) and where it came from:
/// `analysis.envelope_band` when set, otherwise centred on the contact resonance (the higher
/// linearised natural frequency of [`crate::modes::linear_modes`]) and
/// `2 × max(BPFI, 2×BSF)` wide, so that a defect's impacts and sidebands fall inside; the low
/// edge is kept at ≥ 1.5 × 1X to leave out the unbalance line, the high edge at ≤ Nyquist.
pub fn case_band(
    case: &crate::case::Case,
    freqs: &CharacteristicFrequencies,
    dt: f64,
) -> Result<((f64, f64), String)> {
    let nyquist = 0.5 / dt;
    let [lo, hi] = case.analysis.envelope_band;
    if hi > 0.0 {
        return Ok(((lo, hi.min(nyquist)), "analysis.envelope_band".into()));
    }
    let modes = crate::modes::linear_modes(case, 8)?;
    let fr = modes
        .natural_frequencies_hz
        .x
        .max(modes.natural_frequencies_hz.y);
    let half = freqs.bpfi_hz.max(freqs.two_bsf_hz);
    let lo = (fr - half).max(1.5 * freqs.shaft_hz);
    let hi = (fr + half).min(nyquist);
    if !(fr.is_finite() && lo < hi) {
        return Err(Error::NoEnvelopeBand {
            resonance_hz: fr,
            low_hz: lo,
            high_hz: hi,
        });
    }
    Ok((
        (lo, hi),
        format!("contact resonance {fr:.2} Hz ± {half:.2} Hz"),
    ))
}

/// The characteristic lines of the spectrum in `report` and, when a band can be formed, the
/// envelope analysis of the samples' x and y, for a rotor run of `case`. An envelope that
/// cannot be computed is skipped with its reason, never an error: the rest of the analysis
/// stands without it.
pub fn for_case(
    case: &crate::case::Case,
    report: &super::AnalysisReport,
    x: &[f64],
    y: &[f64],
    with_envelope: bool,
) -> (DefectFrequencies, Option<EnvelopeSummary>) {
    let freqs = CharacteristicFrequencies::at_rpm(&case.bearing, case.speed.rpm);
    let spec = &report.spectrum_bins;
    let lines = spec.lines(case.analysis.line_threshold);
    let tol = 1.5 * spec.resolution_hz;
    let dt = report.window.dt;
    let envelope = if !case.analysis.envelope {
        Err(Error::NotComputed {
            reason: "analysis.envelope = false",
        })
    } else if !with_envelope {
        Err(Error::NotComputed {
            reason: "a sweep point: its tables hold no envelope",
        })
    } else if freqs.shaft_hz > 0.0 {
        case_band(case, &freqs, dt).and_then(|(band, source)| {
            analyse(x, y, dt, band, source, &freqs, case.analysis.line_threshold)
        })
    } else {
        Err(Error::ShaftAtRest)
    };
    let (envelope, skipped) = match envelope {
        Ok(e) => (Some(e), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let defect = DefectFrequencies {
        frequencies: freqs,
        spectrum_lines: characteristic_lines(&lines, &freqs, tol),
        envelope_skipped: skipped,
    };
    (defect, envelope)
}
