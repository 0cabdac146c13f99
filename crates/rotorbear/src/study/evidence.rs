//! The numbers a claim's reason is drawn from (issue 31, items 4 and 6): what one detail run's
//! analysis.json says about its motion (classification, exponent, SALI, the spectrum's free
//! and forced lines, the fundamental frequencies and torus dimension when the analysis wrote
//! them, D₂ of the section), and what a variant's sweeps and modes say. Read, not judged: the
//! CLI's report turns them into sentences.

use crate::case::Case;
use serde_json::Value;
use std::path::Path;

/// The interference ratio Q = δ/δ_c above which a contact is elastoplastic (the
/// Komvopoulos–Ye law's elastic limit, Eq. 4): what the sweeps' `max_q` is compared with.
pub const Q_ELASTOPLASTIC: f64 = crate::contact::Q_ELASTIC_LIMIT;

/// One line of a run's spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Its name: a forcing combination (`1X`, `BPF`, `2BPF`, `BPF-1X`, …), a free basis
    /// frequency (`f1`, …) or a combination with one (`f1+1X`), or empty when unnamed.
    pub label: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Amplitude (m; the larger of x and y).
    pub amplitude_m: f64,
    /// Whether the line involves a free frequency (no combination of the forcing alone).
    pub free: bool,
}

/// What one detail run's analysis.json says (fields it lacks are `None`/empty/NaN).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunFacts {
    /// The classifier's label (`missing` when there is no analysis.json).
    pub label: String,
    /// Its confidence.
    pub confidence: f64,
    /// The methods that decided it.
    pub decided_by: String,
    /// The classifier's reason.
    pub reason: String,
    /// The steady window the classifier would need to decide (s), when it says.
    pub window_needed: Option<f64>,
    /// Length of the steady window (s).
    pub window_s: f64,
    /// Start of the steady window (s from the run's start).
    pub window_start_s: f64,
    /// The largest Lyapunov exponent (1/s) and the method that computed it.
    pub exponent: Option<(f64, String)>,
    /// Its batch-means uncertainty (1/s).
    pub exponent_uncertainty: Option<f64>,
    /// The convergence verdict on it (`regular-law`, `positive`, `negative`, …).
    pub exponent_verdict: String,
    /// SALI's trend (`plateau`, `exponential`, …) and its final value.
    pub sali: Option<(String, f64)>,
    /// The strongest spectrum lines, strongest first.
    pub lines: Vec<Line>,
    /// The torus dimension of the fundamental-frequency analysis, when it ran.
    pub torus_dimension: Option<usize>,
    /// Its basis (label, Hz), forcing first.
    pub basis: Vec<(String, f64)>,
    /// Relative frequency diffusion between the window's halves.
    pub diffusion: Option<f64>,
    /// D₂ of the section, its uncertainty and the section's clock.
    pub d2: Option<(f64, f64, String)>,
    /// Whether D₂ matches the torus dimension − 1 (the analysis's own test).
    pub d2_matches: Option<bool>,
    /// Peak-to-peak x and y (m).
    pub peak_to_peak: (f64, f64),
}

fn read_json(dir: &Path) -> Option<Value> {
    let text = std::fs::read_to_string(dir.join("analysis.json")).ok()?;
    serde_json::from_str(&text).ok()
}

impl RunFacts {
    /// The facts of the run in `dir` (label `missing` when it has no readable analysis.json).
    pub fn read(dir: &Path) -> RunFacts {
        match read_json(dir) {
            Some(v) => RunFacts::of(&v),
            None => RunFacts {
                label: "missing".into(),
                confidence: f64::NAN,
                window_s: f64::NAN,
                window_start_s: f64::NAN,
                peak_to_peak: (f64::NAN, f64::NAN),
                ..RunFacts::default()
            },
        }
    }

    /// The facts of a parsed analysis.json.
    pub fn of(v: &Value) -> RunFacts {
        let c = &v["classification"];
        let e = &c["evidence"];
        let text = |v: &Value| v.as_str().unwrap_or("").to_string();
        let num = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
        let significance = &e["lyapunov_significance"];
        let exponent = v["lyapunov"]["exponent"]
            .as_f64()
            .map(|x| (x, text(&v["lyapunov"]["method"])));
        let geometry = &e["geometry"];
        let d2 = geometry["correlation_dimension"].as_f64().map(|d| {
            (
                d,
                num(&geometry["dimension_uncertainty"]),
                text(&geometry["clock"]),
            )
        });
        let f = &v["frequencies"];
        let basis: Vec<(String, f64)> = f["basis_labels"]
            .as_array()
            .into_iter()
            .flatten()
            .zip(f["basis_hz"].as_array().into_iter().flatten())
            .map(|(l, h)| (text(l), num(h)))
            .collect();
        RunFacts {
            label: c["label"].as_str().unwrap_or("missing").to_string(),
            confidence: num(&c["confidence"]),
            decided_by: text(&c["decided_by"]),
            reason: text(&c["reason"]),
            window_needed: c["window_needed"].as_f64(),
            window_s: num(&v["window"]["end"]) - num(&v["window"]["start"]),
            window_start_s: num(&v["window"]["start"]),
            exponent,
            exponent_uncertainty: significance["uncertainty"].as_f64(),
            exponent_verdict: text(&significance["verdict"]),
            sali: e["sali"]["kind"]
                .as_str()
                .map(|k| (k.to_string(), num(&e["sali"]["final_value"]))),
            lines: lines(v, &basis),
            torus_dimension: f["torus_dimension"].as_u64().map(|d| d as usize),
            diffusion: f["diffusion"].as_f64(),
            d2,
            d2_matches: f["d2_matches"].as_bool(),
            basis,
            peak_to_peak: (num(&v["peak_to_peak"]["x"]), num(&v["peak_to_peak"]["y"])),
        }
    }

    /// The strongest line that involves a free frequency.
    pub fn strongest_free(&self) -> Option<&Line> {
        self.lines.iter().find(|l| l.free)
    }

    /// The strongest line of the forcing alone.
    pub fn strongest_forced(&self) -> Option<&Line> {
        self.lines.iter().find(|l| !l.free)
    }

    /// The basis frequencies that are free (not forcing), with their labels.
    pub fn free_basis(&self) -> Vec<(String, f64)> {
        self.basis
            .iter()
            .filter(|(l, _)| is_free_label(l))
            .cloned()
            .collect()
    }
}

/// A basis label of a free frequency (`f1`, `f2`, …).
fn is_free_label(l: &str) -> bool {
    l.starts_with('f') && l[1..].chars().all(|c| c.is_ascii_digit()) && l.len() > 1
}

/// The label of the combination `k` of the basis `labels`, e.g. `BPF-2f1`.
pub fn combination_label(k: &[i64], labels: &[String]) -> String {
    let mut s = String::new();
    for (k, l) in k.iter().zip(labels) {
        if *k == 0 {
            continue;
        }
        let sign = if *k < 0 {
            "-"
        } else if s.is_empty() {
            ""
        } else {
            "+"
        };
        let n = k.unsigned_abs();
        let n = if n == 1 { String::new() } else { n.to_string() };
        s.push_str(&format!("{sign}{n}{l}"));
    }
    s
}

/// The run's lines: from the fundamental-frequency analysis when it ran (each line named by
/// its combination; free when it involves a free basis frequency or no combination explains
/// it), else from the spectrum's dominant lines (free when the spectrum names no forcing
/// harmonic or combination for it). Strongest first.
fn lines(v: &Value, basis: &[(String, f64)]) -> Vec<Line> {
    let labels: Vec<String> = basis.iter().map(|b| b.0.clone()).collect();
    let num = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    let mut out: Vec<Line> = match v["frequencies"]["lines"].as_array() {
        Some(ls) if !labels.is_empty() => ls
            .iter()
            .map(|l| {
                let k: Vec<i64> = l["combination"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .map(|k| k.as_i64().unwrap_or(0))
                    .collect();
                let explained = num(&l["residual_hz"]).abs() <= num(&l["tolerance_hz"]);
                let free_k = k
                    .iter()
                    .zip(&labels)
                    .any(|(k, l)| *k != 0 && is_free_label(l));
                Line {
                    label: if explained {
                        combination_label(&k, &labels)
                    } else {
                        String::new()
                    },
                    frequency_hz: num(&l["frequency_hz"]),
                    amplitude_m: num(&l["amplitude_m"]),
                    free: free_k || !explained,
                }
            })
            .collect(),
        _ => v["spectrum"]["dominant_lines"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|l| {
                let label = l["label"].as_str().unwrap_or("").to_string();
                Line {
                    free: label.is_empty(),
                    label,
                    frequency_hz: num(&l["frequency_hz"]),
                    amplitude_m: num(&l["amplitude_x"]).max(num(&l["amplitude_y"])),
                }
            })
            .collect(),
    };
    out.sort_by(|a, b| b.amplitude_m.total_cmp(&a.amplitude_m));
    out
}

/// The evidence of one detail point: its run, its checks, and (for a period-n claim) its
/// γ = 0 run.
#[derive(Debug, Clone, PartialEq)]
pub struct PointEvidence {
    /// `mass` (kg, 2500 rpm) or `speed` (rpm, 1.42 kg).
    pub kind: String,
    /// The point's mass or speed.
    pub value: f64,
    /// The paper's class there.
    pub paper: String,
    /// The point's own run.
    pub run: RunFacts,
    /// The γ = 0 run (`bearing.cage_kinematics = "gamma-zero"`), when one ran.
    pub gamma_zero: Option<RunFacts>,
    /// The two-trajectory run at the paper's step, when one ran.
    pub two_trajectory: Option<RunFacts>,
    /// The rotor's mass (kg) and damping (N·s/m) of the run: the free vibration decays as
    /// e^{−t/τ}, τ = 2M/c (infinite undamped).
    pub mass_kg: f64,
    /// Rotor damping c (N·s/m).
    pub damping: f64,
}

impl PointEvidence {
    /// The decay time τ = 2M/c of the free vibration (s; infinite without damping).
    pub fn decay_time(&self) -> f64 {
        2.0 * self.mass_kg / self.damping
    }
}

/// What a variant's case and modes say, for the claims that are linear-mode facts.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantFacts {
    /// The variant's case (its `case.toml`), when it reads.
    pub case: Option<Case>,
    /// The linearised modes' predictions ([`super::modefacts::mode_facts`]), when they
    /// compute.
    pub modes: Option<super::modefacts::ModeFacts>,
}

impl VariantFacts {
    /// The facts of the variant under `root` (its `case.toml`; modes of that case).
    pub fn read(root: &Path) -> VariantFacts {
        let case = std::fs::read_to_string(root.join("case.toml"))
            .ok()
            .and_then(|t| Case::from_toml(&t, "case.toml").ok());
        let modes = case
            .as_ref()
            .and_then(|c| super::modefacts::mode_facts(c).ok());
        VariantFacts { case, modes }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combinations_are_named_from_the_basis() {
        let labels: Vec<String> = ["1X", "BPF", "f1"].map(String::from).to_vec();
        assert_eq!(combination_label(&[0, 1, -2], &labels), "BPF-2f1");
        assert_eq!(combination_label(&[2, 0, 1], &labels), "21X+f1");
        assert_eq!(combination_label(&[0, 0, 1], &labels), "f1");
        assert!(is_free_label("f12") && !is_free_label("f") && !is_free_label("1X"));
    }

    #[test]
    fn the_frequency_analysis_names_free_and_forced_lines() {
        let v: Value = serde_json::from_str(
            r#"{"classification": {"label": "quasi-periodic", "confidence": 1.0, "evidence": {}},
                "window": {"start": 6.0, "end": 12.0},
                "frequencies": {"basis_hz": [41.6, 198.6, 127.7], "basis_labels": ["1X", "BPF", "f1"],
                  "torus_dimension": 3, "diffusion": 1e-7, "d2_matches": false,
                  "lines": [
                    {"frequency_hz": 198.6, "amplitude_m": 2e-8, "combination": [0, 1, 0], "residual_hz": 0.0, "tolerance_hz": 1e-6},
                    {"frequency_hz": 127.7, "amplitude_m": 1.9e-5, "combination": [0, 0, 1], "residual_hz": 0.0, "tolerance_hz": 1e-6},
                    {"frequency_hz": 70.9, "amplitude_m": 3e-7, "combination": [0, 1, -1], "residual_hz": 0.0, "tolerance_hz": 1e-6},
                    {"frequency_hz": 13.0, "amplitude_m": 1e-9, "combination": [0, 0, 0], "residual_hz": 13.0, "tolerance_hz": 1e-3}]}}"#,
        )
        .unwrap();
        let f = RunFacts::of(&v);
        assert_eq!(f.torus_dimension, Some(3));
        assert_eq!(f.window_s, 6.0);
        assert_eq!(f.free_basis(), vec![("f1".to_string(), 127.7)]);
        let free = f.strongest_free().unwrap();
        assert_eq!((free.label.as_str(), free.amplitude_m), ("f1", 1.9e-5));
        assert_eq!(f.strongest_forced().unwrap().label, "BPF");
        assert_eq!(f.lines[1].label, "BPF-f1");
        // no combination explains 13 Hz: unnamed and free
        assert!(f.lines[3].free && f.lines[3].label.is_empty());
        assert_eq!(RunFacts::read(Path::new("/nonexistent")).label, "missing");
    }
}
