//! `[speed]`: the shaft speed, constant or a linear ramp, and its rules.

use super::{non_negative, Case};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Shaft speed: constant, or a linear ramp (run-up or coast-down) that then holds.
///
/// With `profile = "ramp"` the shaft turns at `rpm_start` at t = 0, its speed changes linearly
/// to `rpm_end` at t = `ramp_duration` (default: the whole `simulation.duration`) and holds at
/// `rpm_end` after that. `rpm` is then the speed *held after the ramp*: it may be omitted (it is
/// filled in from `rpm_end`) and, when given, must equal `rpm_end`. Everything that needs one
/// speed — the steady window, the analysis clocks, the characteristic frequencies in
/// `summary.json` — uses `rpm`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Speed {
    /// Shaft (inner race) speed N (rpm); with a ramp, the speed held after it (= `rpm_end`).
    #[serde(default = "unset")]
    pub rpm: f64,
    /// `"constant"` (default) or `"ramp"`.
    #[serde(default, skip_serializing_if = "SpeedProfile::is_constant")]
    pub profile: SpeedProfile,
    /// Ramp: shaft speed at t = 0 (rpm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm_start: Option<f64>,
    /// Ramp: shaft speed at the end of the ramp, held after it (rpm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm_end: Option<f64>,
    /// Ramp: duration of the linear speed change from t = 0 (s); default `simulation.duration`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_duration: Option<f64>,
}

fn unset() -> f64 {
    f64::NAN
}

/// How the shaft speed varies in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedProfile {
    /// `speed.rpm` throughout (the paper).
    #[default]
    Constant,
    /// Linear from `speed.rpm_start` to `speed.rpm_end` over `speed.ramp_duration`, then held.
    Ramp,
}

impl SpeedProfile {
    /// Whether this is the constant profile.
    pub fn is_constant(&self) -> bool {
        *self == SpeedProfile::Constant
    }

    /// The label used in case files.
    pub fn label(self) -> &'static str {
        match self {
            SpeedProfile::Constant => "constant",
            SpeedProfile::Ramp => "ramp",
        }
    }
}

/// The keys of `[speed]` a case file may leave out: [`Case::set`] accepts them even when absent.
pub(super) const OPTIONAL_SPEED_KEYS: [(&str, &str); 4] = [
    ("profile", "constant"),
    ("rpm_start", ""),
    ("rpm_end", ""),
    ("ramp_duration", ""),
];

/// A validated linear speed ramp in SI units (see [`Speed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedRamp {
    /// Shaft speed at t = 0 (rad/s).
    pub start_speed: f64,
    /// Shaft speed at the end of the ramp and after it (rad/s).
    pub end_speed: f64,
    /// Ramp duration (s).
    pub duration: f64,
}

impl SpeedRamp {
    /// Angular acceleration during the ramp (rad/s²).
    pub fn acceleration(&self) -> f64 {
        (self.end_speed - self.start_speed) / self.duration
    }

    /// Shaft speed ω(t) (rad/s).
    #[inline]
    pub fn speed_at(&self, t: f64) -> f64 {
        if t < self.duration {
            self.start_speed + self.acceleration() * t
        } else {
            self.end_speed
        }
    }

    /// Angular acceleration α(t) = dω/dt (rad/s²): constant during the ramp, 0 after.
    #[inline]
    pub fn acceleration_at(&self, t: f64) -> f64 {
        if t < self.duration {
            self.acceleration()
        } else {
            0.0
        }
    }

    /// Shaft angle φ(t) = ∫₀ᵗ ω dt (rad): ω₀t + αt²/2 during the ramp, then
    /// φ(T) + ω₁(t − T).
    #[inline]
    pub fn angle_at(&self, t: f64) -> f64 {
        if t < self.duration {
            t * (self.start_speed + 0.5 * self.acceleration() * t)
        } else {
            0.5 * (self.start_speed + self.end_speed) * self.duration
                + self.end_speed * (t - self.duration)
        }
    }
}

impl Case {
    /// The speed ramp of a case with `speed.profile = "ramp"` (rpm converted to rad/s), or
    /// `None` for a constant speed. The case should be validated.
    pub fn speed_ramp(&self) -> Option<SpeedRamp> {
        let s = &self.speed;
        if s.profile.is_constant() {
            return None;
        }
        let rad = std::f64::consts::PI / 30.0;
        Some(SpeedRamp {
            start_speed: s.rpm_start.unwrap_or(f64::NAN) * rad,
            end_speed: s.rpm_end.unwrap_or(f64::NAN) * rad,
            duration: s.ramp_duration.unwrap_or(self.simulation.duration),
        })
    }

    /// Fills `speed.rpm` of a ramp from `speed.rpm_end` when it is unset, or always with
    /// `overridden` (an override of `speed.rpm_end` or `speed.profile` moves the held speed).
    pub(super) fn resolve_speed(&mut self, overridden: bool) {
        let s = &mut self.speed;
        if s.profile == SpeedProfile::Ramp {
            if let Some(end) = s.rpm_end {
                if s.rpm.is_nan() || overridden {
                    s.rpm = end;
                }
            }
        }
    }
}

impl Speed {
    /// The rules of `[speed]`: a finite constant speed, or a ramp with its start and end
    /// speeds, a duration that ends within the run (`run_duration`, s) and `rpm = rpm_end`.
    pub(super) fn validate(&self, run_duration: f64) -> Result<()> {
        let s = self;
        let ramp_keys = [
            ("speed.rpm_start", s.rpm_start),
            ("speed.rpm_end", s.rpm_end),
            ("speed.ramp_duration", s.ramp_duration),
        ];
        match s.profile {
            SpeedProfile::Constant => {
                if s.rpm.is_nan() {
                    // a missing key and an explicit NaN both arrive here as NaN
                    return Err(Error::invalid(
                        "speed.rpm",
                        "NaN or missing",
                        "must be a finite number; it is required with speed.profile = \"constant\"",
                    ));
                }
                if let Some((key, Some(v))) = ramp_keys.iter().find(|(_, v)| v.is_some()) {
                    return Err(Error::invalid(
                        key,
                        v,
                        "applies to speed.profile = \"ramp\" only; set speed.profile = \"ramp\" or remove the key",
                    ));
                }
            }
            SpeedProfile::Ramp => {
                for (key, v) in &ramp_keys[..2] {
                    let Some(v) = v else {
                        return Err(Error::invalid(
                            key,
                            "(missing)",
                            "is required with speed.profile = \"ramp\"",
                        ));
                    };
                    if !(v.is_finite() && *v >= 0.0) {
                        return Err(Error::invalid(key, v, "must be a finite speed ≥ 0 rpm"));
                    }
                }
                let (start, end) = (s.rpm_start.expect("checked"), s.rpm_end.expect("checked"));
                if let Some(d) = s.ramp_duration {
                    if !(d.is_finite() && d > 0.0) {
                        return Err(Error::invalid(
                            "speed.ramp_duration",
                            d,
                            "must be a finite duration > 0 s",
                        ));
                    }
                    if d > run_duration {
                        return Err(Error::invalid(
                            "speed.ramp_duration",
                            d,
                            format!(
                                "must not exceed simulation.duration = {} s (the run would end before the ramp does; shorten the ramp or lengthen the run)",
                                run_duration
                            ),
                        ));
                    }
                }
                if s.rpm != end {
                    return Err(Error::invalid(
                        "speed.rpm",
                        s.rpm,
                        format!("with speed.profile = \"ramp\", speed.rpm is the speed held after the ramp and must equal speed.rpm_end = {end} (or be left out)"),
                    ));
                }
                if start == 0.0 && end == 0.0 {
                    return Err(Error::invalid(
                        "speed.rpm_end",
                        end,
                        "a ramp from 0 rpm to 0 rpm never turns the shaft; give speed.rpm_start or speed.rpm_end > 0",
                    ));
                }
            }
        }
        non_negative("speed.rpm", s.rpm)
    }
}
