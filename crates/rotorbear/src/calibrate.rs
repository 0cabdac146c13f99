//! Calibration of a case parameter against a published observation, by bracketing and
//! bisection over repeated simulations.
//!
//! The one target so far is the **elastoplastic onset mass**: the smallest rotor mass at which
//! any ball leaves the elastic range in the steady window (the paper: 1.46 kg at 2500 rpm).
//! For a trial parameter value the onset mass is found by bisection over `rotor.mass` to
//! `mass_resolution`, assuming that above the onset the contact stays elastoplastic; the
//! parameter is then bisected until its onset mass is the smallest one at or above the target
//! (onset mass grows with the yield stress).

use crate::case::Case;
use crate::simulate::{self, Recorder};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// What to search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OnsetCalibration {
    /// The case key searched, e.g. `contact.yield_stress`.
    pub parameter: String,
    /// Initial bracket for the parameter (expanded ×2 / ÷2 until it brackets the target).
    pub bracket: (f64, f64),
    /// Target onset mass (kg).
    pub target_mass: f64,
    /// Mass range scanned for the onset (kg).
    pub mass_range: (f64, f64),
    /// Resolution of the onset mass (kg).
    pub mass_resolution: f64,
    /// Relative resolution of the parameter.
    pub parameter_resolution: f64,
}

/// One trial of the search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trial {
    /// Parameter value.
    pub value: f64,
    /// Onset mass found (kg), or None when no mass in the range is elastoplastic.
    pub onset_mass: Option<f64>,
}

/// The result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Calibrated {
    /// The calibrated value: the smallest tried value whose onset mass is at or above the target.
    pub value: f64,
    /// Its onset mass (kg).
    pub onset_mass: f64,
    /// Final bracket (low value's onset is below the target, high value's at or above).
    pub bracket: (f64, f64),
    /// Every trial, in order.
    pub trials: Vec<Trial>,
    /// Simulations run.
    pub simulations: u64,
}

fn elastoplastic_at(case: &Case, mass: f64, sims: &mut u64) -> Result<bool> {
    let mut c = case.clone();
    c.set("rotor.mass", &format!("{mass:?}"))?;
    c.validate()?;
    *sims += 1;
    let r = simulate::run(&c, &mut Recorder::new(f64::INFINITY, 1))?;
    Ok(r.steady.max_elastoplastic_balls > 0)
}

/// Onset mass of `case` within `range`, to `resolution` (kg), or None if even the heaviest
/// rotor stays elastic.
pub fn onset_mass(
    case: &Case,
    range: (f64, f64),
    resolution: f64,
    sims: &mut u64,
) -> Result<Option<f64>> {
    let (mut lo, mut hi) = range;
    if elastoplastic_at(case, lo, sims)? {
        return Ok(Some(lo));
    }
    if !elastoplastic_at(case, hi, sims)? {
        return Ok(None);
    }
    while hi - lo > resolution {
        let mid = 0.5 * (lo + hi);
        if elastoplastic_at(case, mid, sims)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// Runs the calibration on `case` (whose other keys, e.g. `speed.rpm`, are already set).
pub fn calibrate_onset(case: &Case, spec: &OnsetCalibration) -> Result<Calibrated> {
    let field = "calibrate";
    let (m0, m1) = spec.mass_range;
    if !(m0 > 0.0 && m1 > m0) {
        return Err(Error::invalid(
            "--mass-range",
            format!("{m0}:{m1}"),
            "needs 0 < low < high (kg)",
        ));
    }
    if !(spec.target_mass > m0 && spec.target_mass < m1) {
        return Err(Error::invalid(
            "--target",
            spec.target_mass,
            format!("the onset mass must lie inside the scanned range {m0}..{m1} kg"),
        ));
    }
    if !case.numeric_keys().contains(&spec.parameter) {
        return Err(Error::invalid(
            "--param",
            &spec.parameter,
            "is not a numeric case key",
        ));
    }
    let (mut lo, mut hi) = spec.bracket;
    if !(lo > 0.0 && hi > lo) {
        return Err(Error::invalid(
            field,
            format!("{lo}:{hi}"),
            "the bracket needs 0 < low < high",
        ));
    }
    let mut sims = 0;
    let mut trials = Vec::new();
    let onset = |v: f64, trials: &mut Vec<Trial>, sims: &mut u64| -> Result<Option<f64>> {
        let mut c = case.clone();
        c.set(&spec.parameter, &format!("{v:?}"))?;
        c.validate()?;
        let m = onset_mass(&c, spec.mass_range, spec.mass_resolution, sims)?;
        trials.push(Trial {
            value: v,
            onset_mass: m,
        });
        Ok(m)
    };
    let below = |m: Option<f64>| m.is_some_and(|m| m < spec.target_mass);
    // Expand until onset(lo) < target ≤ onset(hi) (None = no onset in range = above).
    let mut m_lo = onset(lo, &mut trials, &mut sims)?;
    for _ in 0..30 {
        if below(m_lo) {
            break;
        }
        hi = lo;
        lo *= 0.5;
        m_lo = onset(lo, &mut trials, &mut sims)?;
    }
    let mut m_hi = onset(hi, &mut trials, &mut sims)?;
    for _ in 0..30 {
        if !below(m_hi) {
            break;
        }
        lo = hi;
        hi *= 2.0;
        m_hi = onset(hi, &mut trials, &mut sims)?;
    }
    if !below(m_lo) || below(m_hi) {
        return Err(Error::invalid(
            field,
            &spec.parameter,
            format!(
                "no bracket found between {lo:e} and {hi:e}: the onset mass does not cross {} kg",
                spec.target_mass
            ),
        ));
    }
    while (hi - lo) > spec.parameter_resolution * hi {
        let mid = 0.5 * (lo + hi);
        let m = onset(mid, &mut trials, &mut sims)?;
        if below(m) {
            lo = mid;
        } else {
            hi = mid;
            m_hi = m;
        }
    }
    Ok(Calibrated {
        value: hi,
        onset_mass: m_hi.unwrap_or(f64::NAN),
        bracket: (lo, hi),
        trials,
        simulations: sims,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's case over 0.4 s: short undamped runs.
    fn short_paper_case() -> Case {
        crate::test_problems::paper_6804_with(&[("simulation.duration", "0.4")])
    }

    #[test]
    fn the_onset_mass_found_is_the_first_elastoplastic_mass() {
        // Independent check by a plain scan on a 0.05 kg grid, short undamped runs.
        let case = short_paper_case();
        let mut sims = 0;
        let m = onset_mass(&case, (0.2, 2.5), 0.01, &mut sims)
            .unwrap()
            .unwrap();
        let mut n = 0;
        assert!(elastoplastic_at(&case, m, &mut n).unwrap());
        assert!(!elastoplastic_at(&case, m - 0.01, &mut n).unwrap());
        assert!(sims <= 12, "bisection, not a scan: {sims} runs");
    }

    #[test]
    fn calibration_brackets_and_hits_the_target() {
        let case = short_paper_case();
        let spec = OnsetCalibration {
            parameter: "contact.yield_stress".into(),
            bracket: (50e6, 60e6),
            target_mass: 1.0,
            mass_range: (0.2, 2.5),
            mass_resolution: 0.01,
            parameter_resolution: 1e-3,
        };
        let r = calibrate_onset(&case, &spec).unwrap();
        assert!(r.onset_mass >= 1.0 && r.onset_mass < 1.0 + 0.05, "{r:?}");
        // The low end of the final bracket has its onset below the target.
        let mut c = case.clone();
        c.set("contact.yield_stress", &format!("{:?}", r.bracket.0))
            .unwrap();
        let mut n = 0;
        assert!(
            onset_mass(&c, spec.mass_range, 0.01, &mut n)
                .unwrap()
                .unwrap()
                < 1.0
        );
        assert!(r.bracket.0 < r.value && r.value == r.bracket.1);
    }
}
