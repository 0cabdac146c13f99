//! `[bearing]`: the geometry of the bearing (Table 1 of the paper for the 6804) and its rules.

use super::{faults, non_negative, positive, Defect, Waviness};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Bearing geometry (Table 1 of the paper for the 6804).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearing {
    /// Designation, e.g. `6804`.
    #[serde(default)]
    pub designation: String,
    /// Number of balls n.
    pub ball_count: u32,
    /// Ball diameter d_b (m).
    pub ball_diameter: f64,
    /// Pitch diameter d_m (m).
    pub pitch_diameter: f64,
    /// Bore (inner race) diameter D_i (m).
    pub bore_diameter: f64,
    /// Outer race diameter D_o (m).
    pub outer_diameter: f64,
    /// Inner raceway (land) diameter d_i (m), Table 1.
    pub inner_land_diameter: f64,
    /// Outer raceway (land) diameter d_o (m), Table 1.
    pub outer_land_diameter: f64,
    /// Inner groove radius r_i (m).
    pub inner_groove_radius: f64,
    /// Outer groove radius r_o (m).
    pub outer_groove_radius: f64,
    /// Bearing width w (m).
    pub width: f64,
    /// Contact angle α (rad).
    #[serde(default)]
    pub contact_angle: f64,
    /// Radial clearance (m); a ball carries load only where `x cos θ + y sin θ` exceeds it.
    #[serde(default)]
    pub clearance: f64,
    /// How the cage speed of Eq. 13 is computed.
    #[serde(default)]
    pub cage_kinematics: CageKinematics,
    /// Localized defects on the races or balls (`[[bearing.defects]]`); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub defects: Vec<Defect>,
    /// Waviness harmonics of the races or balls (`[[bearing.waviness]]`); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub waviness: Vec<Waviness>,
}

impl Bearing {
    /// True when the bearing has any defect or waviness entry (even of zero size).
    pub fn has_faults(&self) -> bool {
        !(self.defects.is_empty() && self.waviness.is_empty())
    }

    /// The rules of `[bearing]`: positive finite dimensions, balls that fit between the races
    /// and around the pitch circle, lands between the groove bottoms and the pitch circle,
    /// grooves wider than the ball, and the rules of its defects and waviness.
    pub(super) fn validate(&self) -> Result<()> {
        let b = self;
        if b.ball_count < 3 {
            return Err(Error::invalid(
                "bearing.ball_count",
                b.ball_count,
                "a bearing needs at least 3 balls",
            ));
        }
        for (f, v) in [
            ("bearing.ball_diameter", b.ball_diameter),
            ("bearing.pitch_diameter", b.pitch_diameter),
            ("bearing.bore_diameter", b.bore_diameter),
            ("bearing.outer_diameter", b.outer_diameter),
            ("bearing.inner_land_diameter", b.inner_land_diameter),
            ("bearing.outer_land_diameter", b.outer_land_diameter),
            ("bearing.inner_groove_radius", b.inner_groove_radius),
            ("bearing.outer_groove_radius", b.outer_groove_radius),
            ("bearing.width", b.width),
        ] {
            positive(f, v)?;
        }
        non_negative("bearing.contact_angle", b.contact_angle)?;
        if b.contact_angle >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::invalid(
                "bearing.contact_angle",
                b.contact_angle,
                "must be below π/2 rad",
            ));
        }
        non_negative("bearing.clearance", b.clearance)?;
        let (db, dm) = (b.ball_diameter, b.pitch_diameter);
        if b.bore_diameter >= dm - db {
            return Err(Error::invalid(
                "bearing.bore_diameter",
                b.bore_diameter,
                format!("the balls do not fit: the inner groove bottom d_m − d_b = {:.6e} m must exceed the bore", dm - db),
            ));
        }
        if b.outer_diameter <= dm + db {
            return Err(Error::invalid(
                "bearing.outer_diameter",
                b.outer_diameter,
                format!("the balls do not fit: the outer groove bottom d_m + d_b = {:.6e} m must lie inside the outer diameter", dm + db),
            ));
        }
        let n = b.ball_count as f64;
        if dm * (std::f64::consts::PI / n).sin() <= db {
            return Err(Error::invalid(
                "bearing.ball_count",
                b.ball_count,
                format!(
                    "{} balls of {db:e} m do not fit around a pitch circle of {dm:e} m",
                    b.ball_count
                ),
            ));
        }
        if !(b.inner_land_diameter > dm - db && b.inner_land_diameter < dm) {
            return Err(Error::invalid(
                "bearing.inner_land_diameter",
                b.inner_land_diameter,
                format!("must lie between the inner groove bottom {:.6e} m and the pitch diameter {dm:e} m", dm - db),
            ));
        }
        if !(b.outer_land_diameter > dm && b.outer_land_diameter < dm + db) {
            return Err(Error::invalid(
                "bearing.outer_land_diameter",
                b.outer_land_diameter,
                format!("must lie between the pitch diameter {dm:e} m and the outer groove bottom {:.6e} m", dm + db),
            ));
        }
        for (f, r) in [
            ("bearing.inner_groove_radius", b.inner_groove_radius),
            ("bearing.outer_groove_radius", b.outer_groove_radius),
        ] {
            if r <= 0.5 * db {
                return Err(Error::invalid(
                    f,
                    r,
                    format!(
                        "a groove radius must exceed the ball radius {:e} m",
                        0.5 * db
                    ),
                ));
            }
        }
        if b.clearance >= 0.5 * db {
            return Err(Error::invalid(
                "bearing.clearance",
                b.clearance,
                "must be smaller than the ball radius",
            ));
        }
        faults::validate(b)?;
        Ok(())
    }
}

/// Cage-speed model for Eq. 13, `ω_c = ω_i (1 − γ)/2` with a stationary outer race.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CageKinematics {
    /// γ = (d_b/d_m) cos α (Eq. 14): gives the paper's 198 Hz ball-pass line at 2500 rpm.
    #[default]
    PitchDiameter,
    /// γ = 0, as the paper's text states (ball-pass frequency n·f_shaft/2).
    GammaZero,
}
