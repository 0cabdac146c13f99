//! Every lane against the scalar path, bit for bit, on every instruction set this CPU has.

use super::*;
use crate::contact::{ContactLaw, KomvopoulosYe, Regime};
use crate::simulate::Sample;

/// Every bit of every sample: index, time, state, acceleration and each ball's state.
#[derive(Default)]
struct Bits(Vec<u64>);

impl Observer for Bits {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        self.0.push(s.index);
        self.0.push(s.time.to_bits());
        self.0.extend(s.state.iter().map(|v| v.to_bits()));
        self.0.extend(s.acceleration.iter().map(|v| v.to_bits()));
        for b in s.balls {
            self.0.extend([
                b.interference.to_bits(),
                b.q.to_bits(),
                b.force.to_bits(),
                b.regime as u64,
            ]);
        }
        Ok(())
    }
}

fn report_bits(r: &RunReport) -> Vec<u64> {
    let s = &r.steady;
    let mut v: Vec<u64> = [
        s.start,
        s.x_mean,
        s.x_pp,
        s.y_mean,
        s.y_pp,
        s.max_q,
        r.max_q_overall,
        r.final_time,
    ]
    .iter()
    .chain(&r.final_state)
    .map(|x| x.to_bits())
    .collect();
    v.extend([
        s.samples,
        s.max_elastoplastic_balls as u64,
        r.solver.steps,
        r.solver.rejected_steps,
        r.solver.rhs_evaluations,
        r.samples,
    ]);
    v
}

fn case(duration: f64, sets: &[(&str, &str)]) -> Case {
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("simulation.duration", &duration.to_string()).unwrap();
    for (k, v) in sets {
        c.set(k, v).unwrap();
    }
    c
}

/// (report bits or error text, sample bits) of one run.
type Outcome = (std::result::Result<Vec<u64>, String>, Vec<u64>);

/// The scalar result of each case.
fn scalar(cases: &[Case]) -> Vec<Outcome> {
    cases
        .iter()
        .map(|c| {
            let mut bits = Bits::default();
            let r = simulate::run(c, &mut bits)
                .map(|r| report_bits(&r))
                .map_err(|e| e.to_string());
            (r, bits.0)
        })
        .collect()
}

/// `cases` through the ensemble on every instruction set this CPU has, each run observed by an
/// observer of its own (`observer` of its index): (the set, the results, the observers).
fn on_every_isa<O: Observer>(
    cases: &[Case],
    mut observer: impl FnMut(usize) -> O,
) -> Vec<(Isa, Vec<Result<RunReport>>, Vec<O>)> {
    let mut out = Vec::new();
    for isa in [Isa::Auto, Isa::Baseline, Isa::Avx2, Isa::Avx512] {
        if !isa.is_available() {
            eprintln!("{isa:?} not available on this CPU: skipped");
            continue;
        }
        let mut observers: Vec<O> = (0..cases.len()).map(&mut observer).collect();
        let mut runs: Vec<Run> = cases
            .iter()
            .zip(observers.iter_mut())
            .map(|(c, o)| Run::new(c, o))
            .collect();
        let got = run_on(isa, &mut runs);
        drop(runs);
        out.push((isa, got, observers));
    }
    out
}

/// Runs `cases` through the ensemble on every available instruction set and asserts that each
/// lane's samples, report and error equal the scalar path's; returns the scalar results.
fn assert_lanes_match(cases: &[Case]) -> Vec<Outcome> {
    let expected = scalar(cases);
    for (isa, got, bits) in on_every_isa(cases, |_| Bits::default()) {
        for (i, ((g, b), (e, eb))) in got.iter().zip(&bits).zip(&expected).enumerate() {
            let g = g.as_ref().map(report_bits).map_err(|e| e.to_string());
            assert_eq!(&g, e, "{isa:?}: run {i}: report differs");
            assert_eq!(b.0.len(), eb.len(), "{isa:?}: run {i}: sample count");
            if let Some(k) = b.0.iter().zip(eb).position(|(a, b)| a != b) {
                panic!(
                    "{isa:?}: run {i}: sample word {k} differs: {:#x} vs {:#x}",
                    b.0[k], eb[k]
                );
            }
        }
    }
    expected
}

fn grouped_in_lanes(cases: &[Case]) -> bool {
    let f = |c: &Case| family(c, &RotorBearing::from_case(c).unwrap());
    f(&cases[0]).is_some() && cases.iter().all(|c| f(c) == f(&cases[0]))
}

/// Largest regime a run's samples reach (from the bit record).
fn regimes_seen(bits: &[u64], balls: usize) -> (u64, bool) {
    let per = 8 + 4 * balls;
    let (mut top, mut all_unloaded) = (0, false);
    for s in bits.chunks(per) {
        let regimes: Vec<u64> = s[8..].chunks(4).map(|b| b[3]).collect();
        top = top.max(*regimes.iter().max().unwrap());
        all_unloaded |= regimes.iter().all(|r| *r == Regime::NoContact as u64);
    }
    (top, all_unloaded)
}

/// [`Bits`] of the samples from `start` on, and says so ([`Observer::ignores_before`]): the
/// lanes hand it nothing before while no lane's observer or steady window needs a sample.
struct BitsFrom {
    start: f64,
    bits: Bits,
}

impl Observer for BitsFrom {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        if s.time >= self.start {
            self.bits.observe(s)
        } else {
            Ok(())
        }
    }

    fn ignores_before(&self) -> f64 {
        self.start
    }
}

#[test]
fn lanes_whose_observers_ignore_the_first_samples_equal_the_scalar_runs() {
    // the onset masses over 0.12 s (steady window from 0.06 s); each observer from its own
    // start, so the lanes' quiet span ends at the earliest of them
    let masses = [1.0, 1.3, 1.46, 1.6, 1.8, 2.0, 2.3, 2.6];
    let starts = [0.09, 0.05, 0.1, 0.11, 0.07, 0.08, 0.1, 0.09];
    let cases: Vec<Case> = masses
        .iter()
        .map(|m| case(0.12, &[("rotor.mass", &m.to_string())]))
        .collect();
    assert!(grouped_in_lanes(&cases));
    let observer = |i: usize| BitsFrom {
        start: starts[i],
        bits: Bits::default(),
    };
    let mut scalar_obs: Vec<BitsFrom> = (0..cases.len()).map(observer).collect();
    let expected: Vec<(Vec<u64>, Vec<u64>)> = cases
        .iter()
        .zip(scalar_obs.iter_mut())
        .map(|(c, o)| {
            let r = simulate::run(c, &mut *o).unwrap();
            (report_bits(&r), std::mem::take(&mut o.bits.0))
        })
        .collect();
    // the largest Q of some runs comes before their steady window: the quiet samples count
    let early_max = cases
        .iter()
        .map(|c| simulate::run(c, &mut Bits::default()).unwrap())
        .filter(|r| r.max_q_overall > r.steady.max_q)
        .count();
    assert!(
        early_max > 0,
        "every run's largest Q lies in its steady window"
    );
    for (isa, got, obs) in on_every_isa(&cases, observer) {
        let got: Vec<Vec<u64>> = got
            .iter()
            .map(|r| report_bits(r.as_ref().unwrap()))
            .collect();
        for (i, ((g, o), (e, eb))) in got.iter().zip(&obs).zip(&expected).enumerate() {
            assert_eq!(g, e, "{isa:?}: run {i}: report differs");
            assert!(!o.bits.0.is_empty());
            assert_eq!(&o.bits.0, eb, "{isa:?}: run {i}: samples differ");
        }
    }
}

#[test]
fn undamped_mass_lanes_through_the_elastoplastic_onset_equal_the_scalar_runs() {
    // 8 masses around the paper's onset (1.46 kg): elastic and elastoplastic lanes together
    let cases: Vec<Case> = [1.0, 1.3, 1.46, 1.6, 1.8, 2.0, 2.3, 2.6]
        .iter()
        .map(|m| case(0.12, &[("rotor.mass", &m.to_string())]))
        .collect();
    assert!(grouped_in_lanes(&cases));
    let expected = assert_lanes_match(&cases);
    let tops: Vec<u64> = expected
        .iter()
        .map(|(_, b)| regimes_seen(b, 11).0)
        .collect();
    assert!(tops.contains(&(Regime::Elastic as u64)), "{tops:?}");
    assert!(
        tops.iter().any(|t| *t >= Regime::ElastoplasticSmall as u64),
        "no lane reached the elastoplastic branches: {tops:?}"
    );
}

#[test]
fn lanes_with_their_own_speed_damping_clearance_and_law_constants_equal_the_scalar_runs() {
    // five runs (three padding lanes), every per-lane parameter different, damped and undamped
    let cases = vec![
        case(0.08, &[("rotor.damping", "0"), ("speed.rpm", "2500")]),
        case(
            0.08,
            &[
                ("rotor.damping", "40"),
                ("speed.rpm", "3100"),
                ("rotor.mass", "2.2"),
            ],
        ),
        case(
            0.08,
            &[("bearing.clearance", "2e-6"), ("rotor.damping", "15")],
        ),
        case(
            0.08,
            &[("contact.yield_stress", "60e6"), ("rotor.mass", "1.9")],
        ),
        case(
            0.08,
            &[
                ("rotor.gravity", "0"),
                ("rotor.unbalance_eccentricity", "5e-6"),
                ("speed.rpm", "1800"),
            ],
        ),
    ];
    assert!(grouped_in_lanes(&cases));
    let expected = assert_lanes_match(&cases);
    assert!(expected.iter().all(|(r, _)| r.is_ok()));
}

#[test]
fn phases_with_no_ball_in_contact_equal_the_scalar_runs() {
    // a 20 µm clearance: the rotor falls freely from the centre before the first contact
    let cases: Vec<Case> = ["0.5", "1.0", "1.5"]
        .iter()
        .map(|m| {
            case(
                0.06,
                &[
                    ("bearing.clearance", "20e-6"),
                    ("rotor.mass", m),
                    ("rotor.damping", "20"),
                    ("simulation.initial_state", "[0.0, 0.0, 0.0, 0.0]"),
                ],
            )
        })
        .collect();
    let expected = assert_lanes_match(&cases);
    for (_, bits) in &expected {
        let (top, all_unloaded) = regimes_seen(bits, 11);
        assert!(all_unloaded && top >= Regime::Elastic as u64);
    }
}

#[test]
fn hertz_whole_deflection_and_groove_lanes_equal_the_scalar_runs() {
    for sets in [
        vec![("contact.law", "hertz")],
        vec![("contact.deflection_sharing", "whole")],
        vec![
            ("contact.law", "hertz"),
            ("contact.deflection_sharing", "whole"),
        ],
        vec![("contact.law", "hertz"), ("contact.geometry", "groove")],
    ] {
        let cases: Vec<Case> = ["1.2", "2.0", "2.8"]
            .iter()
            .map(|m| {
                let mut s = sets.clone();
                s.push(("rotor.mass", m));
                case(0.05, &s)
            })
            .collect();
        assert!(grouped_in_lanes(&cases), "{sets:?} has a lane form");
        assert_lanes_match(&cases);
    }
}

#[test]
fn a_failing_lane_reports_the_scalar_error_and_leaves_the_others_untouched() {
    // a yield stress this low drives the interference past the ball radius: ContactOutOfRange
    let mut cases: Vec<Case> = ["1.0", "1.5", "2.0"]
        .iter()
        .map(|m| case(0.05, &[("rotor.mass", m)]))
        .collect();
    cases.insert(
        1,
        case(
            0.05,
            &[
                ("rotor.unbalance_eccentricity", "3e-3"),
                ("speed.rpm", "9000"),
            ],
        ),
    );
    let expected = assert_lanes_match(&cases);
    let err = expected[1].0.as_ref().expect_err("the run fails");
    assert!(err.contains("t = "), "{err}");
    assert!(expected.iter().filter(|(r, _)| r.is_ok()).count() == 3);
}

#[test]
fn runs_without_a_lane_form_take_the_scalar_path_in_order() {
    let cases = vec![
        case(0.03, &[("rotor.mass", "1.1")]),
        case(0.03, &[("solver.method", "dopri5")]),
        case(0.03, &[("rotor.mass", "1.7")]),
        case(
            0.03,
            &[("contact.unloading", "true"), ("rotor.mass", "2.0")],
        ),
        case(0.03, &[("contact.geometry", "groove")]),
        case(0.03, &[("rotor.mass", "1.9")]),
        case(
            0.03,
            &[("contact.race_memory", "true"), ("rotor.mass", "2.0")],
        ),
        {
            let text = include_str!("../../../../cases/bearing-faults-6804.toml");
            let mut c = Case::from_toml(text, "bearing-faults-6804.toml").unwrap();
            c.set("simulation.duration", "0.03").unwrap();
            c
        },
        case(0.03, &[("rotor.mass", "2.1")]),
        // a blended law runs on the scalar path; the width 0 (the paper's law) in lanes
        case(
            0.03,
            &[("contact.jump_width", "0.5"), ("rotor.mass", "2.0")],
        ),
        case(0.03, &[("contact.jump_width", "0"), ("rotor.mass", "2.0")]),
    ];
    let f = |c: &Case| family(c, &RotorBearing::from_case(c).unwrap());
    for scalar_only in [1, 3, 4, 6, 7, 9] {
        assert!(f(&cases[scalar_only]).is_none(), "case {scalar_only}");
    }
    assert!(f(&cases[10]).is_some() && f(&cases[10]) == f(&cases[8]));
    assert_lanes_match(&cases);
}

#[test]
fn the_lane_elastic_limit_is_the_laws_regime_boundary() {
    let law = KomvopoulosYe::new(1.7325e-3, 3.126e9, 1e8, 2.9);
    let d = law.interference_at_q(contact_forms::Q_ELASTIC_LIMIT);
    assert_eq!(
        law.evaluate(d * (1.0 - 1e-9)).unwrap().regime,
        Regime::Elastic
    );
    assert_eq!(
        law.evaluate(d * (1.0 + 1e-9)).unwrap().regime,
        Regime::ElastoplasticSmall
    );
}

#[test]
fn an_observer_error_stops_only_its_own_lane() {
    struct FailAt(u64);
    impl Observer for FailAt {
        fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
            if s.index == self.0 {
                return Err(Error::Io {
                    path: format!("stop at {}", s.index),
                    source: std::io::Error::other("the observer stops"),
                });
            }
            Ok(())
        }
    }
    let cases: Vec<Case> = ["1.0", "2.0"]
        .iter()
        .map(|m| case(0.01, &[("rotor.mass", m)]))
        .collect();
    let (mut a, mut b) = (FailAt(100), FailAt(u64::MAX));
    let mut runs = vec![Run::new(&cases[0], &mut a), Run::new(&cases[1], &mut b)];
    let got = run(&mut runs);
    assert_eq!(
        got[0].as_ref().unwrap_err().to_string(),
        "stop at 100: the observer stops"
    );
    let scalar = simulate::run(&cases[1], &mut FailAt(u64::MAX)).unwrap();
    assert_eq!(report_bits(got[1].as_ref().unwrap()), report_bits(&scalar));
}

/// The summary of each sample and the number of balls it was handed.
#[derive(Default)]
struct SummaryOnly(Vec<(u64, u32, u64, usize)>);

impl Observer for SummaryOnly {
    fn observe(&mut self, s: &Sample<'_>) -> Result<()> {
        self.0.push((
            s.index,
            s.elastoplastic_balls(),
            s.max_q().to_bits(),
            s.balls.len(),
        ));
        Ok(())
    }

    fn reads_balls(&self) -> bool {
        false
    }
}

#[test]
fn an_observer_that_reads_no_balls_gets_the_summary_of_the_balls_it_was_spared() {
    let cases: Vec<Case> = [1.2, 1.6, 2.0, 2.6]
        .iter()
        .map(|m| case(0.1, &[("rotor.mass", &m.to_string())]))
        .collect();
    assert!(grouped_in_lanes(&cases));
    // the summary computed from the balls themselves, on the scalar path (which hands them over)
    let expected: Vec<Vec<(u64, u32, u64)>> = cases
        .iter()
        .map(|c| {
            let mut bits = Bits::default();
            simulate::run(c, &mut bits).unwrap();
            let per = 8 + 4 * 11;
            bits.0
                .chunks(per)
                .map(|s| {
                    let balls: Vec<&[u64]> = s[8..].chunks(4).collect();
                    let n = balls
                        .iter()
                        .filter(|b| b[3] >= Regime::ElastoplasticSmall as u64)
                        .count() as u32;
                    let q = balls
                        .iter()
                        .map(|b| f64::from_bits(b[1]))
                        .fold(0.0, f64::max);
                    (s[0], n, q.to_bits())
                })
                .collect()
        })
        .collect();
    assert!(
        expected.iter().flatten().any(|s| s.1 > 0),
        "no elastoplastic sample"
    );
    for (isa, got, seen) in on_every_isa(&cases, |_| SummaryOnly::default()) {
        for r in got {
            r.unwrap();
        }
        for (got, want) in seen.iter().zip(&expected) {
            assert!(got.0.iter().all(|s| s.3 == 0), "{isa:?}: balls handed over");
            let got: Vec<(u64, u32, u64)> = got.0.iter().map(|s| (s.0, s.1, s.2)).collect();
            assert_eq!(&got, want, "{isa:?}");
        }
    }
}

/// One right-hand side of every form on the same rotors and state (the portable loops, the
/// AVX form and, where the CPU has AVX-512F, the AVX-512 form; else the portable result
/// again): the alive mask, dydt and the recorded ball arrays of the alive lanes as bits, and
/// every lane's fault as text.
#[cfg(target_arch = "x86_64")]
fn all_forms(models: &[RotorBearing], t: f64, y: &[PerLane; 4]) -> [(Vec<u64>, Vec<String>); 3] {
    let mut out: [(Vec<u64>, Vec<String>); 3] = Default::default();
    for (form, (bits, faults)) in out.iter_mut().enumerate() {
        let mut r = LaneRotors::new(models);
        let law = contact_forms::lane_law(&r.contacts);
        let contact_forms::LaneLaw::Ky(ky) = &law else {
            panic!("the paper case is Komvopoulos–Ye")
        };
        let mut dydt = [[0.0; LANES]; 4];
        if form == 1 {
            // SAFETY: the caller checked AVX2
            unsafe { r.rhs_avx(ky, t, y, &mut dydt, true) };
        } else if form == 2 && Isa::Avx512.is_available() {
            // SAFETY: the CPU has AVX-512F (checked); `rhs_avx512` is inlined into a function
            // compiled for it
            unsafe { rhs_avx512(&mut r, ky, t, y, &mut dydt) };
        } else {
            r.rhs(ky, t, y, &mut dydt, true);
        }
        bits.push(r.alive);
        for l in 0..LANES {
            faults.push(format!("{:?}", r.faults[l]));
            if !r.is_alive(l) {
                continue;
            }
            bits.extend(dydt.iter().map(|d| d[l].to_bits()));
            for j in 0..r.offsets.len() {
                bits.extend([
                    r.interference[j][l].to_bits(),
                    r.q[j][l].to_bits(),
                    r.force[j][l].to_bits(),
                    r.regime[j][l] as u64,
                ]);
            }
        }
    }
    out
}

/// [`LaneRotors::rhs_avx512`] compiled for AVX-512F, recording the ball states.
///
/// # Safety
/// The CPU has AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn rhs_avx512(
    r: &mut LaneRotors,
    law: &contact_forms::KyLanes,
    t: f64,
    y: &[PerLane; 4],
    dydt: &mut [PerLane; 4],
) {
    r.rhs_avx512(law, t, y, dydt, true)
}

#[cfg(target_arch = "x86_64")]
#[test]
fn the_avx_right_hand_sides_equal_the_portable_one_on_edge_states() {
    if !Isa::Avx2.is_available() {
        eprintln!("no AVX2 on this CPU: skipped");
        return;
    }
    // the paper's yield stress (Q ≤ E'/S_y ≈ 26 up to δ/2 = R: Q = 400 lies past the range)
    // and one 60 times lower, where all four Komvopoulos–Ye regimes lie inside it
    for (yield_stress, top) in [
        ("130e6", Regime::ElastoplasticMedium),
        ("2e6", Regime::ElastoplasticLarge),
    ] {
        let seen = edge_states(yield_stress);
        assert_eq!(
            seen, top as u8,
            "S_y = {yield_stress}: the highest regime recorded"
        );
    }
}

/// [`the_avx_right_hand_sides_equal_the_portable_one_on_edge_states`] at one yield stress:
/// returns the highest regime code the portable form recorded.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::needless_range_loop)] // one lane index across the state's rows
fn edge_states(yield_stress: &str) -> u8 {
    let models: Vec<RotorBearing> = (0..LANES)
        .map(|l| {
            let m = format!("{}", 1.0 + 0.1 * l as f64);
            let sets = [
                ("rotor.mass", m.as_str()),
                ("contact.yield_stress", yield_stress),
            ];
            RotorBearing::from_case(&case(0.01, &sets)).unwrap()
        })
        .collect();
    let ky = match &models[0].contact {
        crate::contact::BallContact::Symmetric(crate::contact::Law::KomvopoulosYe(k)) => k.clone(),
        _ => panic!("the paper contact"),
    };
    // ball 1's direction at t = 0: its interference at x = 1 m, y = 0, plus the clearance
    let probe = {
        let mut r = LaneRotors::new(&models);
        let contact_forms::LaneLaw::Ky(law) = contact_forms::lane_law(&r.contacts) else {
            unreachable!()
        };
        let mut d = [[0.0; LANES]; 4];
        let mut y = [[0.0; LANES]; 4];
        y[0] = [1e-9; LANES];
        r.rhs(&law, 0.0, &y, &mut d, true);
        (r.interference[0][0] + models[0].clearance) / 1e-9
    };
    // total interferences (m) that straddle the law's edges: the elastic limit Q = 1.78
    // (Eq. 4 → 7), Q = 21 and 400, and the range δ/2 ≤ R
    let edges = [
        2.0 * ky.interference_at_q(contact_forms::Q_ELASTIC_LIMIT),
        2.0 * ky.interference_at_q(21.0),
        2.0 * ky.interference_at_q(400.0),
        2.0 * ky.radius,
        1e-9,
    ];
    let x_at = |delta: f64| (delta + models[0].clearance) / probe;
    let (mut compared, mut top) = (0, 0);
    for (e, &edge) in edges.iter().enumerate() {
        for ulps in -24i64..=24 {
            let mut y = [[0.0; LANES]; 4];
            for l in 0..LANES {
                let x = x_at(edge);
                // lanes 0–3: at the origin (no ball touches: every half-register of the low
                // lanes is skipped) on odd ulps, else one lane (e % 4) on the edge and the rest
                // pushed the other way; lanes 4–7: every lane on the edge, a few ulps apart
                y[0][l] = if l < 4 {
                    if ulps % 2 != 0 {
                        0.0
                    } else if l == e % 4 {
                        x
                    } else {
                        -1e-3
                    }
                } else {
                    f64::from_bits((x.to_bits() as i64 + ulps * (l as i64 - 3)) as u64)
                };
                y[1][l] = 0.01 * l as f64;
                y[3][l] = -0.02;
            }
            // a NaN lane and a lane at rest at the origin
            if ulps == 0 {
                y[0][2] = f64::NAN;
                y[0][3] = 0.0;
            }
            let [portable, avx, avx512] = all_forms(&models, 0.0, &y);
            assert_eq!(portable, avx, "AVX: edge {e} ({edge:e} m), {ulps} ulps");
            assert_eq!(
                portable, avx512,
                "AVX-512: edge {e} ({edge:e} m), {ulps} ulps"
            );
            let mut r = LaneRotors::new(&models);
            let law = contact_forms::lane_law(&r.contacts);
            let contact_forms::LaneLaw::Ky(ky) = &law else {
                unreachable!()
            };
            r.rhs(ky, 0.0, &y, &mut [[0.0; LANES]; 4], true);
            top = r.regime.iter().flatten().fold(top, |a, b| a.max(*b));
            compared += 1;
        }
    }
    assert_eq!(compared, edges.len() * 49);
    top
}

#[test]
fn lane_groups_are_stretches_of_equal_keys_at_most_eight_long() {
    let keys: Vec<Option<u8>> = [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
        .map(Some)
        .into_iter()
        .chain([None, Some(2), Some(1), Some(1), None, None, Some(3)])
        .collect();
    assert_eq!(
        lane_groups(&keys),
        vec![0..8, 8..10, 10..11, 11..12, 12..14, 14..15, 15..16, 16..17]
    );
    assert!(lane_groups::<u8>(&[]).is_empty());
}
