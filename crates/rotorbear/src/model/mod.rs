//! Equations of motion of the 2-DOF rigid rotor on a ball bearing (Eqs. 15–18).

mod race;
pub use race::{RaceMemory, RaceProfile, RaceSummary};

use crate::bearing::{Kinematics, PhaseClock};
use crate::case::{Case, ContactGeometry, ContactLawKind, DeflectionSharing, SpeedRamp};
use crate::contact::{
    effective_modulus, BallContact, ContactFault, ContactMemory, GrooveContact, Hertz,
    JacksonGreen, KogutEtsion, KomvopoulosYe, Law, Race, Regime, Thornton,
};
use crate::solver::{OdeSystem, Variational};
use crate::{Error, Result};

mod ball_loop;
mod blend;
pub mod defects;
mod events;

/// Contact state of one ball at the last right-hand-side evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BallState {
    /// Total interference δ_j = x cos θ_j + y sin θ_j − clearance (m); ≤ 0 means no contact.
    pub interference: f64,
    /// The more plastic regime of the ball's two contacts.
    pub regime: Regime,
    /// The larger Q of its two contacts.
    pub q: f64,
    /// Contact force (N).
    pub force: f64,
}

/// A right-hand-side failure: which ball, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorFault {
    /// 1-based ball number.
    pub ball: usize,
    /// The contact law's fault.
    pub fault: ContactFault,
}

/// The rotor–bearing system: state `[x, ẋ, y, ẏ]` (m, m/s), x along gravity.
///
/// ```text
/// M ẍ = M g + M e ω² cos ωt − Σ_j F_j cos θ_j − c ẋ      (Eqs. 15, 17)
/// M ÿ =       M e ω² sin ωt − Σ_j F_j sin θ_j − c ẏ      (Eqs. 16, 18)
/// θ_j = ω_c t + 2π(j−1)/n,  δ_j = x cos θ_j + y sin θ_j − clearance,  F_j = F(δ_j) for δ_j > 0
/// ```
///
/// The ball angles come from a [`PhaseClock`] and fixed per-ball offset rotations, so no
/// per-ball `sin`/`cos` is evaluated; nothing is allocated per call.
#[derive(Debug, Clone)]
pub struct RotorBearing {
    /// Rotor mass M (kg).
    pub mass: f64,
    /// Viscous damping c (N·s/m).
    pub damping: f64,
    /// Gravity g along +x (m/s²).
    pub gravity: f64,
    /// Unbalance acceleration amplitude e ω² (m/s²).
    pub unbalance_acceleration: f64,
    /// Radial clearance (m).
    pub clearance: f64,
    /// Speeds and frequencies.
    pub kinematics: Kinematics,
    /// Ball contact model (both races).
    pub contact: BallContact,
    /// (cos, sin) of 2π(j−1)/n.
    ball_offsets: Vec<(f64, f64)>,
    clock: PhaseClock,
    balls: Vec<BallState>,
    /// Per-ball (interference, regime) at the last [`Variational::saltation`] call.
    saltation_balls: Vec<(f64, Regime)>,
    /// With `contact.unloading` (sphere-on-flat only): the one race-contact law and each
    /// ball's unloading history of its per-race contact δ/2.
    memory: Option<(Law, Vec<ContactMemory>)>,
    /// The interference levels of the switching functions (see `events.rs`), found on first use.
    switch_levels: std::sync::OnceLock<Vec<f64>>,
    /// With `contact.race_memory` (sphere-on-flat, split): the races' residual-depth profiles.
    race: Option<RaceMemory>,
    /// `bearing.defects` and `bearing.waviness`; `None` without any.
    faults: Option<defects::Faults>,
    /// With `speed.profile = "ramp"`: the time-varying speed; `None` at constant speed.
    ramp: Option<RampForcing>,
    /// With `contact.jump_width` > 0: the check that every step resolves the blend.
    blend: Option<blend::BlendWatch>,
}

/// The speed ramp of a run and what the right-hand side needs from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampForcing {
    /// The shaft-speed profile.
    pub ramp: SpeedRamp,
    /// Unbalance eccentricity e_u (m).
    pub eccentricity: f64,
    /// Cage angle per shaft angle ω_c/ω.
    pub cage_ratio: f64,
}

impl RampForcing {
    /// Unbalance acceleration (m/s²) at time `t` with (cos φ, sin φ) of the shaft angle there:
    /// the eccentric mass at e(cos φ, sin φ) accelerates by
    /// e(−ω² cos φ − α sin φ, −ω² sin φ + α cos φ), so the rotor feels
    /// `e (ω² cos φ + α sin φ, ω² sin φ − α cos φ)` per unit mass (Eqs. 15–16 with ω = ω(t),
    /// α = dω/dt).
    #[inline]
    pub fn unbalance(&self, t: f64, cos_phi: f64, sin_phi: f64) -> (f64, f64) {
        let w = self.ramp.speed_at(t);
        let a = self.ramp.acceleration_at(t);
        let (w2, e) = (w * w, self.eccentricity);
        (
            e * (w2 * cos_phi + a * sin_phi),
            e * (w2 * sin_phi - a * cos_phi),
        )
    }

    /// Cage speed ω_c(t) (rad/s).
    #[inline]
    pub fn cage_speed_at(&self, t: f64) -> f64 {
        self.cage_ratio * self.ramp.speed_at(t)
    }
}

/// The law of one sphere-on-flat contact of radius `radius` (m) for an elastoplastic
/// `contact.law`, with the case's constants (Poisson ratio of the race, the deforming body).
fn sphere_law(case: &Case, kind: ContactLawKind, radius: f64, modulus: f64) -> Law {
    let c = &case.contact;
    let (sy, nu) = (c.yield_stress, case.materials.race.poisson_ratio);
    match kind {
        ContactLawKind::KomvopoulosYe => Law::KomvopoulosYe(
            KomvopoulosYe::new(radius, modulus, sy, c.large_mean_pressure_ratio)
                .with_jump_width(c.jump_width),
        ),
        ContactLawKind::Hertz => Law::Hertz(Hertz::sphere_on_flat(radius, modulus, sy)),
        ContactLawKind::KogutEtsion => {
            Law::KogutEtsion(KogutEtsion::new(radius, modulus, sy, nu, c.hardness_factor))
        }
        ContactLawKind::JacksonGreen => {
            Law::JacksonGreen(JacksonGreen::new(radius, modulus, sy, nu))
        }
        ContactLawKind::Thornton => Law::Thornton(Thornton::new(
            radius,
            modulus,
            sy,
            c.limiting_pressure_factor,
        )),
    }
}

impl RotorBearing {
    /// Builds the model of a case; the case is validated first.
    pub fn from_case(case: &Case) -> Result<Self> {
        case.validate()?;
        let b = &case.bearing;
        let m = &case.materials;
        let modulus = effective_modulus(
            m.ball.youngs_modulus,
            m.ball.poisson_ratio,
            m.race.youngs_modulus,
            m.race.poisson_ratio,
        );
        let sy = case.contact.yield_stress;
        let radius = 0.5 * b.ball_diameter;
        let sphere = |law: Law| match case.contact.deflection_sharing {
            DeflectionSharing::Split => BallContact::Symmetric(law),
            DeflectionSharing::Whole => BallContact::Whole(law),
        };
        let contact = match (case.contact.geometry, case.contact.law) {
            (ContactGeometry::SphereOnFlat, law) => sphere(sphere_law(case, law, radius, modulus)),
            (ContactGeometry::Groove, law) => {
                let groove = |race, r| {
                    GrooveContact::new(
                        race,
                        b.ball_diameter,
                        b.pitch_diameter,
                        r,
                        b.contact_angle,
                        modulus,
                    )
                };
                let gi = groove(Race::Inner, b.inner_groove_radius);
                let go = groove(Race::Outer, b.outer_groove_radius);
                let make = |g: &GrooveContact| {
                    let h = Hertz::with_stiffness(g.stiffness, modulus, sy);
                    match law {
                        ContactLawKind::Hertz => Law::Hertz(h),
                        // The elastoplastic laws act on the sphere with the groove
                        // contact's Hertz stiffness.
                        law => sphere_law(case, law, h.equivalent_radius, modulus),
                    }
                };
                BallContact::Series {
                    inner: make(&gi),
                    outer: make(&go),
                }
            }
        };
        let kinematics = Kinematics::new(b, case.speed.rpm);
        let n = b.ball_count as usize;
        let ball_offsets = (0..n)
            .map(|j| {
                let (s, c) = (2.0 * std::f64::consts::PI * j as f64 / n as f64).sin_cos();
                (c, s)
            })
            .collect();
        // validation allows contact.unloading with the (symmetric) sphere-on-flat contact only
        let memory = match (&contact, case.contact.unloading) {
            (BallContact::Symmetric(law), true) => {
                Some((law.clone(), vec![ContactMemory::default(); n]))
            }
            _ => None,
        };
        // validation allows contact.race_memory with the symmetric contact only
        let race = match (&contact, case.contact.race_memory) {
            (BallContact::Symmetric(law), true) => {
                let along = 0.5 * b.ball_diameter * b.contact_angle.cos();
                Some(RaceMemory::new(
                    law.clone(),
                    radius,
                    case.contact.race_cells as usize,
                    n,
                    (
                        0.5 * b.pitch_diameter - along,
                        0.5 * b.pitch_diameter + along,
                    ),
                    kinematics.shaft_speed,
                    kinematics.cage_speed,
                ))
            }
            _ => None,
        };
        let ramp = case.speed_ramp().map(|ramp| RampForcing {
            ramp,
            eccentricity: case.rotor.unbalance_eccentricity,
            cage_ratio: kinematics.cage_ratio(),
        });
        let width = contact.jump_width();
        let blend = (width > 0.0).then(|| blend::BlendWatch::new(width, n));
        let clock = match &ramp {
            None => PhaseClock::new(kinematics.shaft_speed, kinematics.cage_speed),
            Some(r) => PhaseClock::ramped(r.ramp, r.cage_ratio),
        };
        Ok(RotorBearing {
            mass: case.rotor.mass,
            damping: case.rotor.damping,
            gravity: case.rotor.gravity,
            unbalance_acceleration: case.rotor.unbalance_eccentricity
                * kinematics.shaft_speed.powi(2),
            clearance: b.clearance,
            kinematics,
            contact,
            ball_offsets,
            clock,
            balls: vec![BallState::default(); n],
            saltation_balls: Vec::new(),
            memory,
            switch_levels: std::sync::OnceLock::new(),
            race,
            faults: defects::Faults::new(b, &kinematics),
            ramp,
            blend,
        })
    }

    /// The speed ramp, with `speed.profile = "ramp"`.
    pub fn ramp(&self) -> Option<&RampForcing> {
        self.ramp.as_ref()
    }

    /// Unbalance acceleration (m/s²) at `t` given (cos, sin) of the shaft angle there.
    #[inline(always)]
    fn unbalance(&self, t: f64, cos_phi: f64, sin_phi: f64) -> (f64, f64) {
        match &self.ramp {
            None => {
                let a_u = self.unbalance_acceleration;
                (a_u * cos_phi, a_u * sin_phi)
            }
            Some(r) => r.unbalance(t, cos_phi, sin_phi),
        }
    }

    /// The equations of motion: `dydt` of the state `y` at `t` under the bearing force
    /// `force` = (F_x, F_y) (N), with the shaft phase `phase` = (cos φ, sin φ); returns 1/M.
    #[inline(always)]
    fn equations_of_motion(
        &self,
        t: f64,
        phase: (f64, f64),
        y: &[f64; 4],
        force: (f64, f64),
        dydt: &mut [f64; 4],
    ) -> f64 {
        let ((cw, sw), (fx, fy)) = (phase, force);
        let inv_m = 1.0 / self.mass;
        let (ux, uy) = self.unbalance(t, cw, sw);
        dydt[0] = y[1];
        dydt[1] = self.gravity + ux - (fx + self.damping * y[1]) * inv_m;
        dydt[2] = y[3];
        dydt[3] = uy - (fy + self.damping * y[3]) * inv_m;
        inv_m
    }

    /// Cage speed ω_c at `t` (rad/s).
    #[inline]
    fn cage_speed_at(&self, t: f64) -> f64 {
        match &self.ramp {
            None => self.kinematics.cage_speed,
            Some(r) => r.cage_speed_at(t),
        }
    }

    /// The races' residual-depth profiles, with `contact.race_memory`.
    pub fn race_memory(&self) -> Option<&RaceMemory> {
        self.race.as_ref()
    }

    /// Per-ball contact state at the last right-hand-side evaluation.
    pub fn balls(&self) -> &[BallState] {
        &self.balls
    }

    /// Number of balls in elastoplastic contact at the last evaluation.
    pub fn elastoplastic_balls(&self) -> u32 {
        self.balls
            .iter()
            .filter(|b| b.regime.is_elastoplastic())
            .count() as u32
    }

    /// Largest Q at the last evaluation (0 when no ball is loaded).
    pub fn max_q(&self) -> f64 {
        self.balls.iter().fold(0.0, |m, b| m.max(b.q))
    }

    /// Resultant bearing force (Σ F_j cos θ_j, Σ F_j sin θ_j) (N) on a rotor displaced to
    /// (x, y) with the cage at angle `cage_angle` (rad); evaluates no state.
    pub fn bearing_force(
        &self,
        x: f64,
        y: f64,
        cage_angle: f64,
    ) -> std::result::Result<(f64, f64), RotorFault> {
        let (s, c) = cage_angle.sin_cos();
        let (mut fx, mut fy) = (0.0, 0.0);
        for (j, &(co, so)) in self.ball_offsets.iter().enumerate() {
            let (ct, st) = (c * co - s * so, s * co + c * so);
            let delta = x * ct + y * st - self.clearance;
            if delta > 0.0 {
                let e = self
                    .contact
                    .evaluate(delta)
                    .map_err(|fault| RotorFault { ball: j + 1, fault })?;
                fx += e.force * ct;
                fy += e.force * st;
            }
        }
        Ok((fx, fy))
    }

    /// Converts a fault at time `time` into the library error.
    pub fn fault_error(&self, time: f64, fault: RotorFault) -> Error {
        match fault.fault {
            ContactFault::InterferenceTooLarge { interference, limit } => Error::ContactOutOfRange {
                time,
                ball: fault.ball,
                quantity: "ball–race interference (m)",
                value: interference,
                limit,
                hint: "the interference exceeds the ball radius: the run diverged (try a smaller solver.dt) or the load is beyond the contact model",
            },
            ContactFault::NonFinite => Error::Diverged { time },
            ContactFault::UnresolvedBlend {
                from_q,
                to_q,
                jump_q,
                width,
            } => Error::invalid(
                "contact.jump_width",
                width,
                format!(
                    "the step ending at t = {time:.6e} s moved ball {}'s Q from {from_q} to {to_q}, more than half the width ({}) where it meets the blend region around Q = {jump_q}; a width needs steps that resolve it (at most w/2 in Q per step there, so two or more steps per crossing): lower solver.dt, use solver.method = \"dopri5\", or widen contact.jump_width",
                    fault.ball,
                    0.5 * width
                ),
            ),
        }
    }
}

impl OdeSystem<4> for RotorBearing {
    type Fault = RotorFault;

    #[inline]
    fn rhs(
        &mut self,
        t: f64,
        y: &[f64; 4],
        dydt: &mut [f64; 4],
    ) -> std::result::Result<(), RotorFault> {
        let [cw, sw, cc, sc] = self.clock.at(t);
        let (px, py) = (y[0], y[2]);
        let (phase, position) = ((cc, sc), (px, py));
        let (offsets, balls) = (&self.ball_offsets, &mut self.balls);
        let (contact, clearance) = (&self.contact, self.clearance);
        // validation allows at most one of race memory, faults and unloading histories
        let (fx, fy) = if let Some(race) = &mut self.race {
            let hook = &mut race.hook(t);
            ball_loop::forces_any(offsets, balls, contact, clearance, phase, position, hook)?
        } else if let Some(faults) = &mut self.faults {
            let k = &self.kinematics;
            faults.prepare(t, (k.shaft_speed * t, k.cage_speed * t));
            let reduction = faults.reduction();
            ball_loop::forces_reduced(
                offsets, balls, contact, reduction, clearance, phase, position,
            )?
        } else if let Some((law, memory)) = &self.memory {
            ball_loop::forces_with_memory(
                offsets, balls, contact, memory, law, clearance, phase, position,
            )?
        } else {
            ball_loop::forces(offsets, balls, contact, clearance, phase, position)?
        };
        self.equations_of_motion(t, (cw, sw), y, (fx, fy), dydt);
        Ok(())
    }

    fn set_time_grid(&mut self, t0: f64, half_step: f64) {
        self.clock.set_grid(t0, half_step);
        if let Some(faults) = &mut self.faults {
            faults.set_time_grid(t0, half_step);
        }
    }

    fn set_time_grid_walked(&mut self, t0: f64, half_step: f64, index: u64) {
        self.clock.set_grid_walked(t0, half_step, index);
        if let Some(faults) = &mut self.faults {
            // the waves' phasors advance as the clock's phases do (`Faults::prepare`, called
            // by `rhs` at each new time)
            faults.set_time_grid(t0, half_step);
            let k = &self.kinematics;
            for t in crate::bearing::rk4_walk_times(t0, half_step, index) {
                faults.prepare(t, (k.shaft_speed * t, k.cage_speed * t));
            }
        }
    }

    /// One switching function per ball, its interference (see `model/events.rs`).
    fn switch_count(&self) -> usize {
        self.switching_count()
    }

    fn switch_bands(&mut self, t: f64, y: &[f64; 4], bands: &mut [u8]) {
        self.switching_bands(t, y, bands)
    }

    fn switch_distance(&mut self, i: usize, level: u8, t: f64, y: &[f64; 4]) -> f64 {
        self.switching_distance(i, level, t, y)
    }

    fn predict_switch(&mut self, t: f64, y: &[f64; 4], dydt: &[f64; 4], h: f64) -> Option<f64> {
        self.switching_prediction(t, y, dydt, h)
    }

    /// With `contact.unloading`, records each ball's interference at the accepted step end (the
    /// last right-hand side was evaluated there) in its unloading history.
    #[inline]
    fn commit_step(&mut self) -> std::result::Result<(), RotorFault> {
        if self.blend.is_some() {
            self.watch_blend()?;
        }
        if self.race.is_some() {
            return self.commit_race();
        }
        let Some((law, memory)) = &mut self.memory else {
            return Ok(());
        };
        for (j, (m, ball)) in memory.iter_mut().zip(&self.balls).enumerate() {
            m.commit(law, 0.5 * ball.interference)
                .map_err(|fault| RotorFault { ball: j + 1, fault })?;
        }
        Ok(())
    }
}

impl RotorBearing {
    /// [`blend::BlendWatch::step`] of every ball's Q of the last right-hand side (a step end).
    #[inline(never)]
    fn watch_blend(&mut self) -> std::result::Result<(), RotorFault> {
        if let Some(watch) = &mut self.blend {
            for (j, ball) in self.balls.iter().enumerate() {
                watch
                    .step(j, ball.q)
                    .map_err(|fault| RotorFault { ball: j + 1, fault })?;
            }
        }
        Ok(())
    }

    /// Grows the race-memory profiles from the ball states of the last right-hand side
    /// ([`RaceMemory::commit_states`]). Out of line and taking `self` only, so that
    /// `commit_step` stays small enough to inline into the solver's loop on every path.
    #[inline(never)]
    fn commit_race(&mut self) -> std::result::Result<(), RotorFault> {
        match &mut self.race {
            Some(race) => race.commit_states(&self.balls),
            None => Ok(()),
        }
    }
}

/// Relative interference step of the one-sided difference that gives a contact's stiffness
/// dF/dδ inside an elastoplastic regime (truncation error ≈ step/4 for F ∝ δ^{3/2}).
pub(crate) const STIFFNESS_STEP: f64 = 1e-6;

/// Contact force F(δ) and stiffness dF/dδ of one ball of `contact` at total interference
/// `delta > 0`, the derivative of the smooth branch the ball is on: on the elastic branch of
/// a Komvopoulos–Ye or Hertz contact the closed form (`elastic_force_stiffness`); for a
/// sphere-on-flat Komvopoulos–Ye contact with blended jumps the blended law's closed form
/// everywhere (`blended_force_stiffness`, with the smoothstep's s′(u)(F_above − F_below)/w
/// term); elsewhere a difference inside the regime of δ (one-sided where the neighbour lies in
/// another regime).
pub(crate) fn force_and_stiffness(
    contact: &BallContact,
    delta: f64,
) -> std::result::Result<(f64, Regime, f64), ContactFault> {
    // on the elastic branch (nearly always): the law's own derivative
    if let Some((f, k)) = contact.elastic_force_stiffness(delta) {
        return Ok((f, Regime::Elastic, k));
    }
    if let Some(blended) = contact.blended_force_stiffness(delta) {
        return Ok(blended);
    }
    let h = STIFFNESS_STEP * delta;
    let (f, regime, _) = contact.evaluate_summary(delta)?;
    let (fu, ru, _) = contact.evaluate_summary(delta + h)?;
    if ru == regime {
        return Ok((f, regime, (fu - f) / h));
    }
    let (fd, _, _) = contact.evaluate_summary(delta - h)?;
    Ok((f, regime, (f - fd) / h))
}

/// Whether a ball whose regime went from `previous` to `regime` over a step receives a
/// saltation (a force jump between them: not from or to the elastic branch or no contact only).
#[inline(always)]
pub(crate) fn needs_saltation(previous: Regime, regime: Regime) -> bool {
    regime != previous && regime.max(previous) != Regime::Elastic
}

impl RotorBearing {
    /// Sum of the force jumps F(δ*⁺) − F(δ*⁻) at every regime boundary δ* between the
    /// interferences `a` and `b` (N). Boundaries from no contact are continuous (F(0⁺) = 0).
    fn force_jump_between(&self, a: f64, b: f64) -> std::result::Result<f64, ContactFault> {
        let regime = |d: f64| -> std::result::Result<Regime, ContactFault> {
            Ok(if d > 0.0 {
                self.contact.evaluate_summary(d)?.1
            } else {
                Regime::NoContact
            })
        };
        let (mut lo, hi) = (a.min(b).max(0.0), a.max(b));
        let top = regime(hi)?;
        let mut jump = 0.0;
        let mut guard = 0;
        while regime(lo)? != top && guard < Regime::ALL.len() {
            guard += 1;
            let base = regime(lo)?;
            let (mut l, mut u) = (lo, hi);
            for _ in 0..80 {
                let m = 0.5 * (l + u);
                if m <= l || m >= u {
                    break;
                }
                if regime(m)? == base {
                    l = m;
                } else {
                    u = m;
                }
            }
            if base != Regime::NoContact {
                jump += self.contact.evaluate_summary(u)?.0 - self.contact.evaluate_summary(l)?.0;
            }
            lo = u;
        }
        Ok(jump)
    }
}

/// The rotor's variational equations. The Jacobian holds the bearing stiffness matrix
/// `K = Σ_j (dF_j/dδ_j) n_j n_jᵀ`, `n_j = (cos θ_j, sin θ_j)`, of the branch each ball is on;
/// the Komvopoulos–Ye force jumps enter as saltations: a ball whose regime changed over the
/// step moved its force by ΔF across δ*, and a deviation w whose interference component
/// `n·w_pos` made it cross `n·w_pos/|δ̇|` earlier (or later) receives the velocity kick
/// `−ΔF/(M|δ̇|) n (n·w_pos)`, with `δ̇ = n·v + ω_c (−x sin θ + y cos θ)` (the saltation matrix of
/// [`crate::solver::TangentRk4`]'s module docs with `g = δ_j − δ*`). With a positive
/// `contact.jump_width` the law has no jumps: the blend's stiffness carries them, there is no
/// saltation, and the hook checks instead that each step resolves the blend (`blend.rs`).
impl Variational<4> for RotorBearing {
    crate::solver::rhs_jacobian_fn!(self, t, y, dydt, jacobian; 4, RotorFault {
        let [cw, sw, cc, sc] = self.clock.at(t);
        let (mut fx, mut fy) = (0.0, 0.0);
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        for (j, &(co, so)) in self.ball_offsets.iter().enumerate() {
            let ct = cc * co - sc * so;
            let st = sc * co + cc * so;
            let delta = y[0] * ct + y[2] * st - self.clearance;
            if delta > 0.0 {
                let (f, _, k) = force_and_stiffness(&self.contact, delta)
                    .map_err(|fault| RotorFault { ball: j + 1, fault })?;
                fx += f * ct;
                fy += f * st;
                kxx += k * ct * ct;
                kxy += k * ct * st;
                kyy += k * st * st;
            } else if delta.is_nan() {
                return Err(RotorFault {
                    ball: j + 1,
                    fault: ContactFault::NonFinite,
                });
            }
        }
        let inv_m = self.equations_of_motion(t, (cw, sw), y, (fx, fy), dydt);
        let c = self.damping * inv_m;
        *jacobian = [
            [0.0, 1.0, 0.0, 0.0],
            [-kxx * inv_m, -c, -kxy * inv_m, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [-kxy * inv_m, 0.0, -kyy * inv_m, -c],
        ];
        Ok(())
    });

    fn saltation(
        &mut self,
        t: f64,
        y: &[f64; 4],
        deviations: &mut [[f64; 4]],
    ) -> std::result::Result<(), RotorFault> {
        let [_, _, cc, sc] = self.clock.at(t);
        let first = self.saltation_balls.is_empty();
        if first {
            self.saltation_balls = vec![(0.0, Regime::NoContact); self.ball_offsets.len()];
        }
        for j in 0..self.ball_offsets.len() {
            let (co, so) = self.ball_offsets[j];
            let ct = cc * co - sc * so;
            let st = sc * co + cc * so;
            let delta = y[0] * ct + y[2] * st - self.clearance;
            let (regime, q) = if delta > 0.0 {
                let (_, r, q) = self
                    .contact
                    .evaluate_summary(delta)
                    .map_err(|fault| RotorFault { ball: j + 1, fault })?;
                (r, q)
            } else {
                (Regime::NoContact, 0.0)
            };
            let (previous_delta, previous_regime) = self.saltation_balls[j];
            self.saltation_balls[j] = (delta, regime);
            if let Some(watch) = &mut self.blend {
                // a blended law has no force jumps: no saltation, but steps that resolve it
                watch
                    .step(j, q)
                    .map_err(|fault| RotorFault { ball: j + 1, fault })?;
                continue;
            }
            if first || !needs_saltation(previous_regime, regime) {
                continue;
            }
            self.kick_ball(j, (ct, st), (previous_delta, delta), t, y, deviations)?;
        }
        Ok(())
    }
}

impl RotorBearing {
    /// The saltation of ball `j` (direction (cos θ, sin θ) = `ct_st`) whose interference went
    /// from `previous_delta` to `delta` across a regime boundary over the step ending at
    /// `(t, y)`: [`Variational::saltation`]'s kick, applied to every deviation vector.
    pub(crate) fn kick_ball(
        &self,
        j: usize,
        (ct, st): (f64, f64),
        (previous_delta, delta): (f64, f64),
        t: f64,
        y: &[f64; 4],
        deviations: &mut [[f64; 4]],
    ) -> std::result::Result<(), RotorFault> {
        let inv_m = 1.0 / self.mass;
        let wc = self.cage_speed_at(t);
        let jump = self
            .force_jump_between(previous_delta, delta)
            .map_err(|fault| RotorFault { ball: j + 1, fault })?;
        let rate = (y[1] * ct + y[3] * st + wc * (-y[0] * st + y[2] * ct)).abs();
        if jump == 0.0 || rate == 0.0 {
            return Ok(());
        }
        let gain = -jump * inv_m / rate;
        for w in deviations.iter_mut() {
            let along = ct * w[0] + st * w[2];
            w[1] += gain * ct * along;
            w[3] += gain * st * along;
        }
        Ok(())
    }
}

/// What [`crate::ensemble`] needs to replicate this model's right-hand side lane by lane.
impl RotorBearing {
    /// (cos, sin) of each ball's offset angle 2π(j−1)/n, the phase clock as built (before any
    /// grid is set), and whether the model must run on the scalar path: the lane kernel
    /// replicates the plain contact at a constant speed only, so [`Self::modifies_interference`]
    /// or a speed ramp send it there.
    pub(crate) fn lane_parts(&self) -> (&[(f64, f64)], PhaseClock, bool) {
        (
            &self.ball_offsets,
            self.clock.clone(),
            self.modifies_interference() || self.ramp.is_some(),
        )
    }

    /// Whether a ball's force is more than the contact law at δ_j: unloading histories and race
    /// memory move the contact's zero, bearing faults change the interference.
    pub(crate) fn modifies_interference(&self) -> bool {
        self.memory.is_some() || self.race.is_some() || self.faults.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::solver::OdeSystem;

    /// ∂f/∂y of `rhs` by Richardson-extrapolated central differences in each state component.
    pub(super) fn difference_jacobian(
        model: &mut RotorBearing,
        t: f64,
        y: [f64; 4],
    ) -> [[f64; 4]; 4] {
        let mut jac = [[0.0; 4]; 4];
        for k in 0..4 {
            let step = 1e-4 * [1e-6, 1e-3, 1e-6, 1e-3][k];
            let mut f = |s: f64| {
                let mut z = y;
                z[k] += s;
                let mut d = [0.0; 4];
                model.rhs(t, &z, &mut d).unwrap();
                d
            };
            let cd = |f: &mut dyn FnMut(f64) -> [f64; 4], s: f64| {
                let (a, b) = (f(s), f(-s));
                std::array::from_fn::<f64, 4, _>(|i| (a[i] - b[i]) / (2.0 * s))
            };
            let (c1, c2) = (cd(&mut f, step), cd(&mut f, 0.5 * step));
            for i in 0..4 {
                jac[i][k] = (4.0 * c2[i] - c1[i]) / 3.0;
            }
        }
        jac
    }

    #[test]
    fn the_jacobian_on_the_elastic_branch_is_the_derivative_of_the_right_hand_side() {
        // states with several balls loaded, all on the elastic branch (a few µm into the race,
        // Q ≤ 1.78), for the paper's split Komvopoulos–Ye contact and a whole-δ Hertz one
        for sets in [
            vec![],
            vec![
                ("contact.law", "hertz"),
                ("contact.deflection_sharing", "whole"),
            ],
        ] {
            let mut case = Case::builtin("paper-6804").unwrap();
            for (k, v) in &sets {
                case.set(k, v).unwrap();
            }
            let mut model = RotorBearing::from_case(&case).unwrap();
            for (t, y) in [
                (0.0, [1.0e-6, 1e-3, 2.0e-7, -2e-3]),
                (1.3e-3, [-4.0e-7, 0.0, 1.1e-6, 5e-3]),
                (7.7e-3, [6.0e-7, -1e-2, -8.0e-7, 0.0]),
            ] {
                let (mut dydt, mut jac) = ([0.0; 4], [[0.0; 4]; 4]);
                model.rhs(t, &y, &mut dydt).unwrap();
                model.rhs_jacobian(t, &y, &mut dydt, &mut jac).unwrap();
                let loaded = model.balls.iter().filter(|b| b.force > 0.0).count();
                assert!(loaded >= 2, "{sets:?} t = {t}: {loaded} balls loaded");
                assert!(
                    model.balls.iter().all(|b| b.regime <= Regime::Elastic),
                    "{sets:?} t = {t}: a ball past the elastic range"
                );
                let reference = difference_jacobian(&mut model, t, y);
                let scale = reference[1][0].abs().max(reference[3][2].abs());
                for i in 0..4 {
                    for k in 0..4 {
                        let err = (jac[i][k] - reference[i][k]).abs();
                        assert!(
                            err <= 1e-7 * scale,
                            "{sets:?} t = {t}: J[{i}][{k}] = {:e} vs {:e}",
                            jac[i][k],
                            reference[i][k]
                        );
                    }
                }
            }
        }
    }
}
