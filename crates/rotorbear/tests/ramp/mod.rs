//! Speed run-up and coast-down (`speed.profile = "ramp"`, issue 14): the shaft angle, the
//! unbalance force with angular acceleration, the constant-speed limit, and passage through the
//! first critical speed against the linearised modes and an independent linear oscillator.

use rotorbear::case::{Case, SpeedRamp};
use rotorbear::model::RampForcing;
use rotorbear::{modes, simulate, Error};
use std::f64::consts::PI;

fn ramp_case(start: f64, end: f64, duration: f64) -> Case {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("speed.profile", "ramp").unwrap();
    case.set("speed.rpm_start", &start.to_string()).unwrap();
    case.set("speed.rpm_end", &end.to_string()).unwrap();
    case.set("speed.ramp_duration", &duration.to_string())
        .unwrap();
    case
}

/// φ(t) of a linear ramp against φ = ω₀t + αt²/2 (then φ(T) + ω₁(t − T)), written out here from
/// the numbers, and its derivative against the speed profile.
#[test]
fn ramp_shaft_angle_matches_the_closed_form() {
    let ramp = SpeedRamp {
        start_speed: 100.0,
        end_speed: 400.0,
        duration: 0.5,
    };
    // α = 300/0.5 = 600 rad/s²
    for (t, expected) in [
        (0.0, 0.0),
        (0.1, 100.0 * 0.1 + 300.0 * 0.01),
        (0.25, 25.0 + 300.0 * 0.0625),
        (0.5, 50.0 + 300.0 * 0.25),
        (0.75, 125.0 + 400.0 * 0.25),
        (2.0, 125.0 + 400.0 * 1.5),
    ] {
        let phi = ramp.angle_at(t);
        assert!(
            (phi - expected).abs() <= 1e-12 * expected.max(1.0),
            "φ({t}) = {phi}, closed form {expected}"
        );
    }
    assert_eq!(ramp.acceleration_at(0.2), 600.0);
    assert_eq!(ramp.acceleration_at(0.6), 0.0);
    // dφ/dt by central differences = ω(t), on the ramp and after it
    for t in [0.05, 0.3, 0.49, 0.51, 1.2] {
        let h = 1e-6;
        let rate = (ramp.angle_at(t + h) - ramp.angle_at(t - h)) / (2.0 * h);
        let w = 100.0 + 600.0 * f64::min(t, 0.5);
        assert!((rate - w).abs() < 1e-5 * w, "t = {t}: {rate} vs {w}");
    }
}

/// The unbalance force per unit mass is minus the acceleration of the eccentric point
/// e(cos φ, sin φ), here by a fourth-order central difference of that position along the
/// closed-form φ(t); the model's force carries ω² and α.
#[test]
fn ramp_unbalance_force_includes_angular_acceleration() {
    let e = 1e-4;
    let ramp = SpeedRamp {
        start_speed: 50.0,
        end_speed: 650.0,
        duration: 0.2,
    };
    let forcing = RampForcing {
        ramp,
        eccentricity: e,
        cage_ratio: 0.43,
    };
    let alpha = 3000.0;
    let phi = |t: f64| 50.0 * t + 0.5 * alpha * t * t;
    let pos = |t: f64| (e * phi(t).cos(), e * phi(t).sin());
    for t in [0.01, 0.05, 0.13, 0.19] {
        let h = 1e-4;
        let d2 = |f: &dyn Fn(f64) -> f64| {
            (-f(t + 2.0 * h) + 16.0 * f(t + h) - 30.0 * f(t) + 16.0 * f(t - h) - f(t - 2.0 * h))
                / (12.0 * h * h)
        };
        let ax = d2(&|s| pos(s).0);
        let ay = d2(&|s| pos(s).1);
        let (s, c) = phi(t).sin_cos();
        let (fx, fy) = forcing.unbalance(t, c, s);
        let scale = e * (50.0 + alpha * t).powi(2);
        assert!((fx + ax).abs() < 1e-6 * scale, "t = {t}: {fx} vs {}", -ax);
        assert!((fy + ay).abs() < 1e-6 * scale, "t = {t}: {fy} vs {}", -ay);
        // and the α term matters at this rate: without it the error is e·α
        let w = 50.0 + alpha * t;
        assert!((e * w * w * c + ax).abs() > 0.5 * e * alpha * s.abs());
    }
    assert!((forcing.cage_speed_at(0.1) - 0.43 * 350.0).abs() < 1e-12);
}

/// A ramp from 2500 to 2500 rpm is the constant-speed run. Not bit for bit: the ramped clock
/// takes `sin_cos` of φ at every call where the constant one rotates its phases on the step
/// grid (a few ulps apart, `bearing::PhaseClock`), and e(ω² cos φ + 0·sin φ) rounds differently
/// from (eω²) cos φ; over a 0.1 s damped run the states agree to 1e-9 of their size.
#[test]
fn ramp_with_equal_speeds_reproduces_the_constant_run() {
    let mut constant = Case::builtin("paper-6804").unwrap();
    constant.set("rotor.damping", "100").unwrap();
    constant.set("simulation.duration", "0.1").unwrap();
    let mut ramp = constant.clone();
    ramp.set("speed.profile", "ramp").unwrap();
    ramp.set("speed.rpm_start", "2500").unwrap();
    ramp.set("speed.rpm_end", "2500").unwrap();
    ramp.validate().unwrap();
    assert_eq!(ramp.speed.rpm, 2500.0);
    let run = |c: &Case| {
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        simulate::run(c, &mut nothing).unwrap()
    };
    let (a, b) = (run(&constant), run(&ramp));
    assert_eq!(a.solver.steps, b.solver.steps);
    for i in [0, 2] {
        let (u, v) = (a.final_state[i], b.final_state[i]);
        assert!((u - v).abs() <= 1e-9 * u.abs(), "state {i}: {u:e} vs {v:e}");
    }
    for i in [1, 3] {
        let (u, v) = (a.final_state[i], b.final_state[i]);
        let scale = a.final_state[1].abs().max(a.final_state[3].abs());
        assert!((u - v).abs() <= 1e-9 * scale, "state {i}: {u:e} vs {v:e}");
    }
    assert!((a.max_q_overall - b.max_q_overall).abs() <= 1e-9 * a.max_q_overall);
}

/// Every ramp key is checked, and combinations that make no sense are refused by name.
#[test]
fn ramp_keys_are_validated() {
    let expect = |c: &Case, field: &str| match c.validate() {
        Err(Error::InvalidCase { field: f, .. }) => assert_eq!(f, field),
        other => panic!("expected an error on {field}, got {other:?}"),
    };
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("speed.rpm_start", "1000").unwrap();
    expect(&c, "speed.rpm_start");
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("speed.profile", "ramp").unwrap();
    expect(&c, "speed.rpm_start");
    c.set("speed.rpm_start", "1000").unwrap();
    expect(&c, "speed.rpm_end");
    c.set("speed.rpm_end", "3000").unwrap();
    c.validate().unwrap();
    assert_eq!(c.speed.rpm, 3000.0);
    assert_eq!(c.speed_ramp().unwrap().duration, c.simulation.duration);
    for (key, value, field) in [
        ("speed.rpm_start", "-1", "speed.rpm_start"),
        ("speed.rpm_end", "nan", "speed.rpm_end"),
        ("speed.ramp_duration", "0", "speed.ramp_duration"),
        ("speed.ramp_duration", "5", "speed.ramp_duration"),
        ("speed.rpm", "2000", "speed.rpm"),
        ("contact.race_memory", "true", "speed.profile"),
    ] {
        let mut d = c.clone();
        d.set(key, value).unwrap();
        expect(&d, field);
    }
    let mut d = c.clone();
    d.set("speed.rpm_start", "0").unwrap();
    d.set("speed.rpm_end", "0").unwrap();
    expect(&d, "speed.rpm_end");
    let faults = Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../cases/bearing-faults-6804.toml"
    ))
    .unwrap();
    let mut d = faults.clone();
    d.set("speed.profile", "ramp").unwrap();
    d.set("speed.rpm_start", "1000").unwrap();
    d.set("speed.rpm_end", "2000").unwrap();
    expect(&d, "speed.profile");
    // a ramp case file round-trips through its TOML, and `rpm` may be left out of it
    let text = c.to_toml().replace("rpm = 3000.0\n", "");
    assert!(!text.contains("rpm = 3000"), "{text}");
    let back = Case::from_toml(&text, "t").unwrap();
    assert_eq!(back, c);
}

/// Per-revolution peak of |x − x_static| against the mean shaft speed (rpm) of that revolution.
fn per_revolution_peaks(ramp: &SpeedRamp, t: &[f64], x: &[f64], x_static: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let (mut rev, mut peak, mut t0) = (0_i64, 0.0_f64, 0.0);
    for (&ti, &xi) in t.iter().zip(x) {
        let r = (ramp.angle_at(ti) / (2.0 * PI)).floor() as i64;
        if r != rev {
            let tm = 0.5 * (t0 + ti);
            out.push((ramp.speed_at(tm) * 30.0 / PI, peak));
            (rev, peak, t0) = (r, 0.0, ti);
        }
        peak = peak.max((xi - x_static).abs());
    }
    out
}

/// The speed (rpm) of the largest per-revolution peak.
fn peak_speed(peaks: &[(f64, f64)]) -> f64 {
    peaks
        .iter()
        .fold(
            (f64::NAN, 0.0),
            |(s, p), &(si, pi)| {
                if pi > p {
                    (si, pi)
                } else {
                    (s, p)
                }
            },
        )
        .0
}

/// The linear 1-DOF oscillator M ẍ + c ẋ + k x = M e (ω² cos φ + α sin φ) with φ, ω, α of the
/// ramp written out here, integrated by classical RK4 (this test's own code), sampled every `h`.
fn linear_oscillator(
    mass: f64,
    damping: f64,
    stiffness: f64,
    e: f64,
    ramp: &SpeedRamp,
    h: f64,
    end: f64,
) -> (Vec<f64>, Vec<f64>) {
    let (w0, w1, tr) = (ramp.start_speed, ramp.end_speed, ramp.duration);
    let alpha = (w1 - w0) / tr;
    let force = |t: f64| {
        let (phi, w, a) = if t < tr {
            (w0 * t + 0.5 * alpha * t * t, w0 + alpha * t, alpha)
        } else {
            (0.5 * (w0 + w1) * tr + w1 * (t - tr), w1, 0.0)
        };
        e * (w * w * phi.cos() + a * phi.sin())
    };
    let f = |t: f64, x: f64, v: f64| (v, force(t) - (damping * v + stiffness * x) / mass);
    let (mut x, mut v) = (0.0, 0.0);
    let steps = (end / h).round() as usize;
    let (mut ts, mut xs) = (Vec::with_capacity(steps + 1), Vec::with_capacity(steps + 1));
    for i in 0..=steps {
        let t = i as f64 * h;
        ts.push(t);
        xs.push(x);
        let (k1x, k1v) = f(t, x, v);
        let (k2x, k2v) = f(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        let (k3x, k3v) = f(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        let (k4x, k4v) = f(t + h, x + h * k3x, v + h * k3v);
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    (ts, xs)
}

/// Issue 14's check: a run-up through the first (x) critical speed with light damping peaks
/// near where 1X crosses the linearised x mode of `modes`, later on run-up and earlier on
/// coast-down, the more so the faster the ramp; the shift agrees with an independent linear
/// 1-DOF oscillator on the modes' k_xx, and its growth with rate follows √α (the classical
/// passage-through-resonance scaling, e.g. Markert & Seidler, *Int. J. Mech. Sci.* 43 (2001)).
#[test]
fn run_up_peaks_past_the_critical_speed_and_coast_down_before_it() {
    let mut base = Case::builtin("paper-6804").unwrap();
    base.set("contact.law", "hertz").unwrap();
    base.set("rotor.damping", "30").unwrap();
    base.set("rotor.unbalance_eccentricity", "1e-8").unwrap();
    let m = modes::linear_modes(&base, 8).unwrap();
    let fx = m.natural_frequencies_hz.x;
    let critical_rpm = 60.0 * fx;
    let x_static = m.static_displacement_m.x;
    let kxx = m.stiffness_n_per_m.xx;
    let (lo, hi) = (0.7 * critical_rpm, 1.3 * critical_rpm);
    let mut rows = Vec::new();
    for (start, end, ramp_time) in [(lo, hi, 0.6), (lo, hi, 0.15), (hi, lo, 0.6)] {
        let mut case = base.clone();
        case.set("speed.profile", "ramp").unwrap();
        case.set("speed.rpm_start", &start.to_string()).unwrap();
        case.set("speed.rpm_end", &end.to_string()).unwrap();
        case.set("simulation.duration", &ramp_time.to_string())
            .unwrap();
        case.simulation.initial_state = [x_static, 0.0, m.static_displacement_m.y, 0.0];
        case.validate().unwrap();
        let ramp = case.speed_ramp().unwrap();
        let mut rec = simulate::Recorder::new(0.0, 1);
        simulate::run(&case, &mut rec).unwrap();
        let t: Vec<f64> = rec.samples.iter().map(|s| s.t).collect();
        let x: Vec<f64> = rec.samples.iter().map(|s| s.state[0]).collect();
        let model_peak = peak_speed(&per_revolution_peaks(&ramp, &t, &x, x_static));
        let (lt, lx) = linear_oscillator(
            case.rotor.mass,
            case.rotor.damping,
            kxx,
            case.rotor.unbalance_eccentricity,
            &ramp,
            case.solver.dt,
            ramp_time,
        );
        let linear_peak = peak_speed(&per_revolution_peaks(&ramp, &lt, &lx, 0.0));
        eprintln!(
            "{start:.0} → {end:.0} rpm in {ramp_time} s: peak at {model_peak:.0} rpm (linear 1-DOF {linear_peak:.0}), critical {critical_rpm:.0}"
        );
        rows.push((model_peak - critical_rpm, linear_peak - critical_rpm));
    }
    let (slow_up, fast_up, slow_down) = (rows[0], rows[1], rows[2]);
    // near the crossing: the slow ramps within 7 % of it, the 4× faster one within 15 %
    // (measured: +5.8 %, −6.1 %, +13.6 % at 1.6e4 and 6.5e4 rad/s², λ = α/ω_n² ≈ 5e-3, 2e-2)
    for (i, (shift, _)) in rows.iter().enumerate() {
        let bound = if i == 1 { 0.15 } else { 0.07 };
        assert!(shift.abs() < bound * critical_rpm, "{rows:?}");
    }
    assert!(slow_up.0 > 0.0 && fast_up.0 > slow_up.0, "{rows:?}");
    assert!(slow_down.0 < 0.0, "{rows:?}");
    // the model's shifts against the linear oscillator's
    for (model, linear) in &rows {
        assert!(
            (model - linear).abs() < 0.25 * linear.abs() + 0.005 * critical_rpm,
            "{rows:?}"
        );
    }
    // rate ×4 → shift ×√4 = 2 (within a quarter)
    let ratio = fast_up.1 / slow_up.1;
    assert!((ratio - 2.0).abs() < 0.5, "linear shift ratio {ratio}");
    // The published fit of the peak shift of a linear oscillator swept at a constant rate ḟ
    // (Zhi et al., Measurement 201 (2022) 111681, as implemented in Bladesight's
    // `btt/infer/sdof_sweep.py`): Δf/f_n = 0.518 η^0.576 / Q with η = Q² ḟ / f_n² (ḟ in Hz/s,
    // f_n in Hz; Q = 1/(2ζ)), valid for η < 54. Both the model and the linear oscillator lie
    // within the fit's accuracy (15 % of the shift: its agreement with an independent RK4 of
    // a linear oscillator over η = 0.3…10) plus one per-revolution bin (the speed changes by
    // ḟ/f_n² of f_n between two revolutions' peaks).
    let zeta = case_damping_ratio(&base, kxx);
    let q = 1.0 / (2.0 * zeta);
    for ((model, linear), ramp_time) in rows.iter().zip([0.6, 0.15, 0.6]) {
        let rate_hz_per_s = 0.6 * fx / ramp_time;
        let eta = q * q * rate_hz_per_s / (fx * fx);
        assert!(eta < 54.0, "η = {eta} outside the fit");
        let predicted = 0.518 * eta.powf(0.576) / q * critical_rpm;
        let bin = rate_hz_per_s / (fx * fx) * critical_rpm;
        for (what, shift) in [("model", model), ("linear 1-DOF", linear)] {
            assert!(
                (shift.abs() - predicted).abs() < 0.15 * predicted + bin,
                "{what}: |shift| {:.0} rpm vs Zhi et al. {predicted:.0} rpm (η = {eta:.1}, Q = {q:.1}, bin {bin:.0} rpm)",
                shift.abs()
            );
        }
    }
}

/// Damping ratio of the x mode: c / (2 √(k m)).
fn case_damping_ratio(case: &Case, stiffness: f64) -> f64 {
    case.rotor.damping / (2.0 * (stiffness * case.rotor.mass).sqrt())
}

/// A ramp run's time series carries `shaft_speed_rpm`, the closed-form ω(t) in rpm, in both
/// formats; summary.json records the profile.
#[test]
fn ramp_timeseries_has_a_speed_column() {
    use rotorbear::simulate::Observers;
    use rotorbear::timeseries::{self, TimeseriesCsv, TimeseriesParquet};
    let mut case = ramp_case(1000.0, 4000.0, 0.02);
    case.set("simulation.duration", "0.03").unwrap();
    case.validate().unwrap();
    let ramp = case.speed_ramp();
    let dir = std::env::temp_dir().join(format!("rotorbear-ramp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv_path, pq_path) = (dir.join("ts.csv"), dir.join("ts.parquet"));
    let mut csv =
        TimeseriesCsv::with_speed(std::fs::File::create(&csv_path).unwrap(), 3, "ts.csv", ramp)
            .unwrap();
    let mut pq = TimeseriesParquet::with_speed(
        std::fs::File::create(&pq_path).unwrap(),
        3,
        "ts.parquet",
        ramp,
    )
    .unwrap();
    let report = simulate::run(&case, &mut Observers(vec![&mut csv, &mut pq])).unwrap();
    csv.finish().unwrap();
    pq.finish().unwrap();
    let a = timeseries::read_csv(&csv_path).unwrap();
    let b = timeseries::read_parquet(&pq_path).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.shaft_speed_rpm.len(), a.len());
    for (t, rpm) in a.t.iter().zip(&a.shaft_speed_rpm) {
        let expected = if *t < 0.02 {
            1000.0 + 3000.0 * t / 0.02
        } else {
            4000.0
        };
        assert!((rpm - expected).abs() < 1e-9 * expected, "t = {t}: {rpm}");
    }
    let header = std::fs::read_to_string(&csv_path).unwrap();
    assert!(header.starts_with("t,x,vx,y,vy,elastoplastic_balls,shaft_speed_rpm\n"));
    let json = simulate::Summary::new(&case, &report, 0.0).to_json();
    assert!(json.contains("\"speed_profile\""), "{json}");
    assert!(json.contains("\"rpm_start\": 1000.0"), "{json}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shipped run-up case validates and ramps through the first critical speed that the
/// linearised modes predict, with the steady window in the hold after the ramp.
#[test]
fn shipped_run_up_case_crosses_the_first_critical_speed() {
    let case = Case::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../cases/run-up-6804.toml"
    ))
    .unwrap();
    case.validate().unwrap();
    assert_eq!(case.speed.rpm, 11000.0);
    let m = modes::linear_modes(&case, 8).unwrap();
    let critical = 60.0 * m.natural_frequencies_hz.x;
    let (start, end) = (case.speed.rpm_start.unwrap(), case.speed.rpm_end.unwrap());
    assert!(start < 0.8 * critical && 1.2 * critical < end, "{critical}");
    let ramp = case.speed_ramp().unwrap();
    assert!(simulate::steady_start(&case) >= ramp.duration - 1e-12);
}

/// The SIMD ensemble cannot replicate a ramp: a ramp run has no lane family and, run through
/// the ensemble beside constant-speed runs, gives the scalar run's bits.
#[test]
fn ramp_runs_take_the_scalar_path_of_the_ensemble() {
    use rotorbear::ensemble;
    use rotorbear::model::RotorBearing;
    let mut ramp = ramp_case(2000.0, 3000.0, 0.02);
    ramp.set("simulation.duration", "0.02").unwrap();
    let constant = {
        let mut c = Case::builtin("paper-6804").unwrap();
        c.set("simulation.duration", "0.02").unwrap();
        c
    };
    let model = RotorBearing::from_case(&ramp).unwrap();
    assert!(ensemble::family(&ramp, &model).is_none());
    let scalar = simulate::run(&ramp, &mut simulate::Recorder::new(f64::INFINITY, 1)).unwrap();
    let mut sinks: Vec<simulate::Recorder> = (0..3)
        .map(|_| simulate::Recorder::new(f64::INFINITY, 1))
        .collect();
    let cases = [&constant, &ramp, &constant];
    let mut runs: Vec<ensemble::Run> = cases
        .iter()
        .zip(sinks.iter_mut())
        .map(|(c, s)| ensemble::Run::new(c, s))
        .collect();
    let reports = ensemble::run(&mut runs);
    let r = reports[1].as_ref().unwrap();
    let bits = |s: &[f64; 4]| s.map(f64::to_bits);
    assert_eq!(bits(&r.final_state), bits(&scalar.final_state));
}
