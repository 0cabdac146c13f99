//! Synthetic but realistic inputs for every figure, shaped like the paper's 6804
//! bearing case (shaft 2500 rpm → 1X = 41.67 Hz, ball pass 198.6 Hz). They drive the
//! tests, the benchmark and the sample renders; none of it is simulator output.

use std::f64::consts::TAU;

use crate::{
    Axis, Bifurcation, BifurcationPoint, ClassAt, Crossing, ElastoplasticBalls, ElastoplasticPoint,
    Excitation, Line, ModeLine, ModePoint, MotionClass, NaturalFrequencies, PeakToPeak,
    PeakToPeakPoint, PoincareSet, RegimeCell, RegimeMap, ResonanceCurve, Spectrum, StatePoint,
    SweepParameter, TimeSeries, Waterfall, WaterfallSlice,
};

/// Shaft frequency at 2500 rpm, Hz.
pub const SHAFT_HZ: f64 = 2500.0 / 60.0;
/// Ball-pass frequency of the fixture bearing, Hz.
pub const BALL_PASS_HZ: f64 = 198.6;

/// Deterministic xorshift noise in [0, 1).
struct Noise(u64);
impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Harmonic terms (amplitude m, frequency Hz, phase rad) of the steady response.
fn terms(axis: Axis) -> [(f64, f64, f64); 4] {
    match axis {
        Axis::X => [
            (0.9e-6, BALL_PASS_HZ, 0.0),
            (0.25e-6, 2.0 * BALL_PASS_HZ, 0.7),
            (0.08e-6, 3.0 * BALL_PASS_HZ, 1.9),
            (0.12e-6, SHAFT_HZ, 0.3),
        ],
        Axis::Y => [
            (1.3e-6, BALL_PASS_HZ, 1.2),
            (0.3e-6, 2.0 * BALL_PASS_HZ, 0.1),
            (0.1e-6, 3.0 * BALL_PASS_HZ, 2.5),
            (0.15e-6, SHAFT_HZ, 1.4),
        ],
    }
}

/// Static offset of x (gravity sag), m.
const X_STATIC: f64 = -6.0e-6;

fn state(t: f64) -> StatePoint {
    // Transient: a damped 170 Hz oscillation from the release.
    let (wn, tau) = (TAU * 170.0, 0.05);
    let env = (-t / tau).exp();
    let tr = |a: f64| {
        (
            a * env * (wn * t).cos(),
            a * env * (-(wn * t).cos() / tau - wn * (wn * t).sin()),
        )
    };
    let steady = |axis| {
        terms(axis).iter().fold((0.0, 0.0), |(p, v), (a, f, ph)| {
            let w = TAU * f;
            (p + a * (w * t + ph).sin(), v + a * w * (w * t + ph).cos())
        })
    };
    let (sx, svx) = steady(Axis::X);
    let (sy, svy) = steady(Axis::Y);
    let (tx, tvx) = tr(-6.0e-6);
    let (ty, tvy) = tr(4.0e-6);
    // Sag settles like the transient.
    StatePoint {
        x: X_STATIC * (1.0 - env) + sx + tx,
        vx: X_STATIC * env / tau + svx + tvx,
        y: sy + ty,
        vy: svy + tvy,
    }
}

/// A 0.6 s response sampled at 50 kHz, steady from 0.3 s.
pub fn timeseries() -> TimeSeries {
    let n = 30_000;
    let dt = 2e-5;
    let mut ts = TimeSeries {
        steady_start: Some(0.3),
        ..Default::default()
    };
    for i in 0..n {
        let t = i as f64 * dt;
        let s = state(t);
        ts.t.push(t);
        ts.x.push(s.x);
        ts.vx.push(s.vx);
        ts.y.push(s.y);
        ts.vy.push(s.vy);
    }
    ts
}

/// Labelled lines of the fixture bearing: 1X, 2X, ball pass and its harmonics.
pub fn lines() -> Vec<Line> {
    vec![
        Line::new(SHAFT_HZ, "1X"),
        Line::new(2.0 * SHAFT_HZ, "2X"),
        Line::new(BALL_PASS_HZ, "BPF"),
        Line::new(2.0 * BALL_PASS_HZ, "2 BPF"),
        Line::new(3.0 * BALL_PASS_HZ, "3 BPF"),
    ]
}

fn lorentz(f: f64, f0: f64, a: f64, width: f64) -> f64 {
    a / (1.0 + ((f - f0) / width).powi(2))
}

/// Spectrum of the steady response: the harmonic terms as 1.5 Hz-wide peaks over a floor,
/// 0–2000 Hz at 0.5 Hz.
pub fn spectrum() -> Spectrum {
    spectrum_scaled(1.0, 1.0, 0.0, 7)
}

fn spectrum_scaled(sx: f64, sy: f64, broadband: f64, seed: u64) -> Spectrum {
    let mut noise = Noise(0x9E37_79B9_7F4A_7C15 ^ seed.wrapping_mul(0x2545_F491_4F6C_DD1D));
    let f: Vec<f64> = (0..4000).map(|i| i as f64 * 0.5).collect();
    let amp = |axis: Axis, s: f64, noise: &mut Noise| -> Vec<f64> {
        f.iter()
            .map(|&f| {
                let peaks: f64 = terms(axis)
                    .iter()
                    .map(|(a, f0, _)| lorentz(f, *f0, *a * s, 1.5))
                    .sum();
                let floor = 2e-10 * (1.0 + noise.next());
                let bb = broadband * s * 0.12e-6 * noise.next() * (-f / 600.0).exp();
                peaks + floor + bb
            })
            .collect()
    };
    Spectrum {
        amplitude_x: amp(Axis::X, sx, &mut noise),
        amplitude_y: amp(Axis::Y, sy, &mut noise),
        frequency_hz: f,
        lines: lines(),
    }
}

/// Poincaré sections of the steady fixture response on the shaft and ball-pass clocks
/// (both closed curves: the two frequencies are incommensurate).
pub fn poincare() -> Vec<PoincareSet> {
    let section = |clock: &str, hz: f64, n: usize| PoincareSet {
        clock: clock.to_string(),
        points: (0..n).map(|k| state(0.6 + k as f64 / hz)).collect(),
    };
    vec![
        section("shaft", SHAFT_HZ, 400),
        section("ball-pass", BALL_PASS_HZ, 400),
    ]
}

/// Motion class of the fixture mass sweep (after the paper's Fig. 7 narrative).
pub fn class_for_mass(m: f64) -> MotionClass {
    match m {
        m if m < 0.25 => MotionClass::Equilibrium,
        m if m < 1.46 => MotionClass::Period(1),
        m if m < 1.62 => MotionClass::Chaotic,
        m if m < 1.69 => MotionClass::Period(3),
        m if m < 1.72 => MotionClass::Period(4),
        m if m < 2.3 => MotionClass::QuasiPeriodic,
        m if m < 2.4 => MotionClass::Period(2),
        _ => MotionClass::Undetermined,
    }
}

/// Rotor mass parameter, kg.
pub fn mass() -> SweepParameter {
    SweepParameter::rotor_mass()
}

fn mass_at(i: usize, n: usize) -> f64 {
    0.2 + 2.3 * i as f64 / (n.max(2) - 1) as f64
}

/// Resonant amplitude of axis at mass m, m.
fn resonance(axis: Axis, m: f64) -> f64 {
    let (m0, a) = match axis {
        Axis::X => (1.66, 1.0e-6),
        Axis::Y => (0.92, 1.4e-6),
    };
    a / (((1.0 - (m / m0).powi(2)).powi(2) + 0.04).sqrt())
}

/// Bifurcation data of a mass sweep 0.2–2.5 kg with `n` values and `peaks` peaks each, with
/// equilibrium, period-1/2/3/4, chaotic, quasi-periodic and unknown stretches.
pub fn bifurcation(n: usize, peaks: usize) -> Bifurcation {
    let mut noise = Noise(42);
    let mut points = Vec::with_capacity(2 * n * peaks);
    let mut classes = Vec::with_capacity(n);
    for i in 0..n {
        let m = mass_at(i, n);
        let class = class_for_mass(m);
        classes.push(ClassAt {
            parameter: m,
            class,
        });
        for axis in [Axis::X, Axis::Y] {
            let centre = match axis {
                Axis::X => -4.0e-6 * m,
                Axis::Y => 0.0,
            };
            let a = resonance(axis, m);
            let mut logistic = 0.3 + 0.4 * noise.next();
            for k in 0..peaks {
                let v = match class {
                    MotionClass::Equilibrium => centre,
                    MotionClass::Period(p) => {
                        let j = (k % p as usize) as f64;
                        centre + a * (1.0 - 0.18 * j) + 1e-9 * noise.next()
                    }
                    MotionClass::QuasiPeriodic => {
                        let phase = (k as f64 * 0.618_034).fract();
                        centre + a * (0.85 + 0.12 * (TAU * phase).sin())
                    }
                    MotionClass::Chaotic => {
                        logistic = 3.92 * logistic * (1.0 - logistic);
                        centre + a * (0.4 + 0.7 * logistic)
                    }
                    MotionClass::Undetermined => centre + a * (0.7 + 0.3 * noise.next()),
                };
                points.push(BifurcationPoint {
                    parameter: m,
                    axis,
                    value: v,
                });
            }
        }
    }
    Bifurcation {
        parameter: mass(),
        points,
        classes,
    }
}

/// `value()` inside the chaotic stretch of the mass sweep, 0 elsewhere (`value` is called only
/// there, so a noise source advances as before).
fn in_chaos(m: f64, value: impl FnOnce() -> f64) -> f64 {
    if class_for_mass(m) == MotionClass::Chaotic {
        value()
    } else {
        0.0
    }
}

/// Spectra of a mass sweep with `n` values; broadband content in the chaotic stretch.
pub fn waterfall(n: usize) -> Waterfall {
    Waterfall {
        parameter: mass(),
        slices: (0..n)
            .map(|i| {
                let m = mass_at(i, n);
                let bb = in_chaos(m, || 1.0);
                let sx = resonance(Axis::X, m) / 1.0e-6 * 0.5;
                let sy = resonance(Axis::Y, m) / 1.4e-6 * 0.5;
                WaterfallSlice {
                    parameter: m,
                    spectrum: spectrum_scaled(sx, sy, bb, i as u64),
                }
            })
            .collect(),
    }
}

/// Peak-to-peak amplitudes of a mass sweep with `n` values.
pub fn peak_to_peak(n: usize) -> PeakToPeak {
    let mut noise = Noise(7);
    PeakToPeak {
        parameter: mass(),
        points: (0..n)
            .map(|i| {
                let m = mass_at(i, n);
                let rough = in_chaos(m, || 0.6 * noise.next());
                PeakToPeakPoint {
                    parameter: m,
                    x: 2.0 * resonance(Axis::X, m) * (1.0 + rough),
                    y: 2.0 * resonance(Axis::Y, m) * (1.0 + rough),
                }
            })
            .collect(),
    }
}

/// Maximum balls in elastoplastic contact over a mass sweep with `n` values (Fig. 16a shape).
pub fn elastoplastic_balls(n: usize) -> ElastoplasticBalls {
    ElastoplasticBalls {
        parameter: mass(),
        points: (0..n)
            .map(|i| {
                let m = mass_at(i, n);
                let balls = match m {
                    m if m < 1.46 => 0,
                    m if m < 1.62 => 2,
                    m if m < 1.7 => 3,
                    m if m < 2.0 => 2,
                    _ => 3,
                };
                ElastoplasticPoint {
                    parameter: m,
                    balls,
                }
            })
            .collect(),
        ball_count: Some(8),
    }
}

/// Motion class over rotor mass × speed, `na` × `nb` cells.
pub fn regime_map(na: usize, nb: usize) -> RegimeMap {
    let mut cells = Vec::with_capacity(na * nb);
    for j in 0..nb {
        let n_rpm = 500.0 + 19_500.0 * j as f64 / (nb.max(2) - 1) as f64;
        for i in 0..na {
            let m = mass_at(i, na);
            // The fixture's class bands move with speed.
            let shifted = m * (2500.0 / n_rpm).powf(0.15);
            // elastoplastic above an onset mass falling with speed; a resonance ridge in x_pp
            let onset = 1.46 - 0.3 * n_rpm / 20_000.0;
            let ridge = n_rpm - 9_000.0 * (m / 1.42).powf(-0.5);
            cells.push(RegimeCell {
                a: m,
                b: n_rpm,
                class: class_for_mass(shifted.max(0.26)),
                elastoplastic: m >= onset,
                x_pp: 20e-6 * (1.0 + 30.0 / (1.0 + (ridge / 600.0).powi(2))),
            });
        }
    }
    let masses: Vec<f64> = (0..=40).map(|k| 0.2 + 2.3 * k as f64 / 40.0).collect();
    let curve = |label: &str, axis, dashed, rpm_at: &dyn Fn(f64) -> f64| ResonanceCurve {
        label: label.into(),
        axis,
        dashed,
        points: masses.iter().map(|&m| (m, rpm_at(m))).collect(),
    };
    RegimeMap {
        parameter_a: mass(),
        parameter_b: SweepParameter::rotational_speed(),
        cells,
        curves: vec![
            curve("f_x = 1X", Axis::X, false, &|m| {
                9_000.0 * (m / 1.42).powf(-0.5)
            }),
            curve("f_y = 1X", Axis::Y, false, &|m| {
                7_300.0 * (m / 1.42).powf(-0.5)
            }),
            curve("f_x = BPF", Axis::X, true, &|m| {
                2_400.0 * (m / 1.42).powf(-0.5)
            }),
            curve("f_y = BPF", Axis::Y, true, &|m| {
                1_950.0 * (m / 1.42).powf(-0.5)
            }),
        ],
        note: Some("fixture".into()),
    }
}

/// Natural frequencies against speed, shaped like the paper's bearing at 1.42 kg (horizontal
/// modes at 190 / 155 Hz, ±1 % over the ball positions) with 1X, BPF and 2BPF lines.
pub fn campbell() -> NaturalFrequencies {
    let speeds: Vec<f64> = (0..=40).map(|i| i as f64 * 500.0).collect();
    let mode = |label: &str, axis, f: f64| ModeLine {
        label: label.into(),
        axis,
        points: speeds
            .iter()
            .map(|&s| ModePoint {
                parameter: s,
                frequency_hz: f,
                min_hz: 0.99 * f,
                max_hz: 1.01 * f,
            })
            .collect(),
    };
    let line = |label: &str, per_rpm: f64| Excitation {
        label: label.into(),
        points: speeds.iter().map(|&s| (s, s * per_rpm)).collect(),
    };
    let bpf = BALL_PASS_HZ / 2500.0;
    NaturalFrequencies {
        parameter: SweepParameter::rotational_speed(),
        modes: vec![mode("f_x", Axis::X, 190.0), mode("f_y", Axis::Y, 155.0)],
        excitations: vec![
            line("1X", 1.0 / 60.0),
            line("BPF", bpf),
            line("2BPF", 2.0 * bpf),
        ],
        crossings: vec![
            Crossing {
                parameter: 190.0 / bpf,
                frequency_hz: 190.0,
                label: "x × BPF".into(),
            },
            Crossing {
                parameter: 155.0 * 60.0,
                frequency_hz: 155.0,
                label: "y × 1X".into(),
            },
        ],
    }
}
