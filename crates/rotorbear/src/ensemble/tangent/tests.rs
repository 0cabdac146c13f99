//! The lanes' variational integration against the scalar path, bit for bit.

#[cfg(target_arch = "x86_64")]
use super::integration::advance_deviations;
use super::jacobian::LaneJacobian;
use super::state::saltation_flags;
use super::*;
use crate::analysis::{self, lyapunov::RenormalisationSchedule};
use crate::contact::Regime;
use crate::model::needs_saltation;
use crate::simulate::{self, Recorder};

fn case(duration: f64, sets: &[(&str, &str)]) -> Case {
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("simulation.duration", &duration.to_string()).unwrap();
    for (k, v) in sets {
        c.set(k, v).unwrap();
    }
    c
}

/// The paper case at 1.5 kg over 0.3 s and its plan, or None where the lanes do not run.
fn paper_plan() -> Option<(Case, TangentPlan)> {
    if !lanes_run() {
        return None;
    }
    let c = case(0.3, &[("rotor.mass", "1.5")]);
    let (good, _) = plans(std::slice::from_ref(&c))[0];
    Some((c, good))
}

/// The runs of `cases` with their plans, none with a kept window.
fn unkept_runs<'a>(cases: &'a [Case], planned: &[(TangentPlan, u32)]) -> Vec<TangentRun<'a>> {
    cases
        .iter()
        .zip(planned)
        .map(|(case, (plan, _))| TangentRun {
            case,
            plan: *plan,
            kept: None,
        })
        .collect()
}

/// Each case's plan as the sweep makes it (from a scalar run's steady window), with the
/// largest number of elastoplastic balls the run's window saw.
fn plans(cases: &[Case]) -> Vec<(TangentPlan, u32)> {
    cases
        .iter()
        .map(|c| {
            let mut rec = Recorder::new(analysis::window_start(c), 1);
            let report = simulate::run(c, &mut rec).unwrap();
            let plan = analysis::tangent_plan(c, &rec.samples)
                .expect("the case asks for the tangent indices")
                .unwrap();
            (plan, report.steady.max_elastoplastic_balls)
        })
        .collect()
}

/// Every field of a result or an error, every bit (Debug prints the shortest round-trip
/// form of each number).
fn text<T: std::fmt::Debug>(r: &Result<T>) -> String {
    format!("{r:?}")
}

/// Whether the lanes run on this CPU; the tests comparing them with the scalar path say
/// so and stop where they do not (the scalar path would be compared with itself).
fn lanes_run() -> bool {
    let on = crate::ensemble::Isa::Avx2.is_available();
    if !on {
        eprintln!("no AVX2 on this CPU: the variational lanes do not run, test skipped");
    }
    on
}

/// `cases` simulated by [`crate::ensemble::run_keeping`], each recording its steady window:
/// (the recorders, the reports, the kept windows).
#[allow(clippy::type_complexity)]
fn simulate_keeping(
    cases: &[Case],
) -> (
    Vec<Recorder>,
    Vec<Result<simulate::RunReport>>,
    Vec<Option<KeptWindow>>,
) {
    let mut recorders: Vec<Recorder> = cases
        .iter()
        .map(|c| Recorder::new(analysis::window_start(c), 1))
        .collect();
    let mut runs: Vec<crate::ensemble::Run> = cases
        .iter()
        .zip(recorders.iter_mut())
        .map(|(c, r)| crate::ensemble::Run::new(c, r))
        .collect();
    let (reports, kept) = crate::ensemble::run_keeping(&mut runs);
    drop(runs);
    (recorders, reports, kept)
}

/// Lane groups of the other contact forms: Hertz, the groove geometry with Hertz (three
/// runs), the whole deflection on one race.
fn other_form_groups() -> Vec<Vec<Case>> {
    let group = |masses: &[&str], sets: &[(&str, &str)]| -> Vec<Case> {
        masses
            .iter()
            .map(|m| {
                let mut all = sets.to_vec();
                all.push(("rotor.mass", m));
                case(0.2, &all)
            })
            .collect()
    };
    vec![
        group(&["1.2", "2.8"], &[("contact.law", "hertz")]),
        group(
            &["1.2", "2.8", "2.0"],
            &[("contact.law", "hertz"), ("contact.geometry", "groove")],
        ),
        group(&["1.5", "2.4"], &[("contact.deflection_sharing", "whole")]),
    ]
}

/// Lanes against the scalar integration of each run; returns the scalar results.
fn assert_lanes_match(runs: &[TangentRun<'_>]) -> Vec<Result<AlignmentIndices>> {
    let lanes = alignment(runs);
    let scalar: Vec<Result<AlignmentIndices>> = runs
        .iter()
        .map(|r| run_tangent_plan(r.case, &r.plan))
        .collect();
    assert_eq!(lanes.len(), runs.len());
    for (i, (a, b)) in lanes.iter().zip(&scalar).enumerate() {
        assert_eq!(text(a), text(b), "run {i} differs");
    }
    scalar
}

#[test]
fn the_saltation_flags_are_needs_saltation_of_every_pair_of_regimes() {
    for now in Regime::ALL {
        for before in Regime::ALL {
            let mut n = [0u8; LANES];
            let mut b = [0u8; LANES];
            // the pair in lane 5, other pairs elsewhere
            n[5] = now as u8;
            b[5] = before as u8;
            let flags = saltation_flags(n, b);
            assert_eq!(
                (flags >> 40) & 0xff,
                needs_saltation(before, now) as u64,
                "{before:?} -> {now:?}"
            );
            assert_eq!(flags & !(0xff << 40), 0);
        }
    }
    // every lane at once
    let n = [0, 1, 2, 3, 4, 4, 1, 2];
    let b = [4, 2, 1, 3, 0, 2, 0, 2];
    let flags = saltation_flags(n, b).to_ne_bytes();
    for l in 0..LANES {
        let expected = needs_saltation(Regime::ALL[b[l] as usize], Regime::ALL[n[l] as usize]);
        assert_eq!(flags[l], expected as u8, "lane {l}");
    }
}

#[test]
fn lane_alignment_indices_through_the_elastoplastic_onset_equal_the_scalar_ones() {
    if !lanes_run() {
        return;
    }
    // undamped masses around the onset: elastic lanes, and lanes whose balls cross the
    // Q = 1.78 and 21 boundaries (saltations) in the window; ten runs make a full group
    // of eight and a second group of two
    let cases: Vec<Case> = [1.0, 1.2, 1.46, 1.6, 1.8, 2.0, 2.2, 2.3, 2.45, 2.6]
        .iter()
        .map(|m| case(0.3, &[("rotor.mass", &m.to_string())]))
        .collect();
    let planned = plans(&cases);
    assert!(planned.iter().any(|(_, n)| *n == 0));
    assert!(planned.iter().any(|(_, n)| *n > 0), "no elastoplastic lane");
    let runs = unkept_runs(&cases, &planned);
    let scalar = assert_lanes_match(&runs);
    assert!(scalar.iter().all(|r| r.is_ok()));
}

#[test]
fn lanes_with_their_own_speed_damping_law_and_geometry_equal_the_scalar_ones() {
    if !lanes_run() {
        return;
    }
    let mut groups: Vec<Vec<Case>> = vec![vec![
        case(0.2, &[("rotor.damping", "0"), ("speed.rpm", "2500")]),
        case(0.2, &[("rotor.damping", "40"), ("speed.rpm", "3100")]),
        case(0.2, &[("bearing.clearance", "2e-6"), ("rotor.mass", "2.2")]),
        case(
            0.2,
            &[("contact.yield_stress", "60e6"), ("rotor.mass", "1.9")],
        ),
    ]];
    groups.extend(other_form_groups());
    for cases in &groups {
        let planned = plans(cases);
        let runs = unkept_runs(cases, &planned);
        assert!(assert_lanes_match(&runs).iter().all(|r| r.is_ok()));
    }
}

#[test]
fn failing_lanes_two_vector_lanes_and_other_schedules_give_the_scalar_results_in_order() {
    let Some((c, good)) = paper_plan() else {
        return;
    };
    let with = |f: &dyn Fn(&mut TangentPlan)| {
        let mut p = good;
        f(&mut p);
        p
    };
    let other = case(0.3, &[("solver.method", "dopri5")]);
    let runs = [
        // two deviation vectors: the velocity components of the metric are zero
        with(&|p| p.metric = [p.metric[0], 0.0, p.metric[2], 0.0]),
        good,
        // a rotor thrown at the race at 20 m/s: the interference passes the ball radius
        with(&|p| p.start_state = [0.0, 20.0, 0.0, 0.0]),
        // a start beyond the ball radius: the first evaluation faults
        with(&|p| p.start_state = [4e-3, 0.0, 0.0, 0.0]),
        // a state that overflows: a non-finite deviation vector
        with(&|p| p.start_state = [0.0, 1e300, 0.0, 1e300]),
        with(&|p| p.metric = [p.metric[0], 1e-300, p.metric[2], 0.0]),
    ]
    .map(|plan| TangentRun {
        case: &c,
        plan,
        kept: None,
    })
    .into_iter()
    .chain([
        // another schedule and a scalar-only case split the lane groups
        TangentRun {
            kept: None,
            case: &c,
            plan: with(&|p| {
                p.settings = RenormalisationSchedule {
                    steps_per_renormalisation: p.settings.steps_per_renormalisation / 2,
                    ..p.settings
                }
            }),
        },
        TangentRun {
            case: &other,
            plan: good,
            kept: None,
        },
        TangentRun {
            case: &c,
            plan: good,
            kept: None,
        },
    ])
    .collect::<Vec<_>>();
    let scalar = assert_lanes_match(&runs);
    let errors: Vec<String> = scalar
        .iter()
        .filter_map(|r| r.as_ref().err().map(|e| e.to_string()))
        .collect();
    assert!(errors.len() >= 2, "{errors:?}");
    assert_eq!(
        scalar[0].as_ref().unwrap().gali3,
        Vec::new(),
        "two vectors give no GALI_3"
    );
}

/// Rotors thrown at the race at speeds and renormalisation intervals chosen so that the
/// first fault falls at every kind of evaluation: RK4 stages, step ends inside an interval
/// and at its end; each lane's error is the scalar one, its time to the bit.
#[test]
fn lanes_fault_where_and_when_the_scalar_path_faults() {
    let Some((c, good)) = paper_plan() else {
        return;
    };
    let h = good.settings.step;
    let mut kinds = std::collections::BTreeSet::new();
    for m in [1, 3] {
        let plans: Vec<TangentPlan> = (0..16)
            .map(|i| {
                let mut p = good;
                let v = 6.0 + 2.3 * i as f64;
                p.start_state = [0.0, v * (i as f64).cos(), 0.0, v * (i as f64).sin()];
                p.settings.steps_per_renormalisation = m;
                p
            })
            .collect();
        let runs: Vec<TangentRun> = plans
            .iter()
            .map(|&plan| TangentRun {
                case: &c,
                plan,
                kept: None,
            })
            .collect();
        for r in assert_lanes_match(&runs) {
            let time = match r {
                Err(crate::Error::ContactOutOfRange { time, .. }) => time,
                other => panic!("expected a contact fault: {other:?}"),
            };
            let steps = (time - good.start_time) / h;
            kinds.insert(
                if steps.fract().abs() > 1e-6 && (1.0 - steps.fract()).abs() > 1e-6 {
                    "mid-step"
                } else if (steps.round() as u64).is_multiple_of(m) {
                    "interval end"
                } else {
                    "step end"
                },
            );
        }
    }
    assert_eq!(kinds.len(), 3, "{kinds:?}");
}

#[test]
fn analyze_all_gives_what_analyze_gives_for_each_run() {
    if !lanes_run() {
        return;
    }
    let cases = [
        case(0.3, &[("rotor.mass", "1.2")]),
        case(0.3, &[("rotor.mass", "2.0"), ("analysis.envelope", "true")]),
        case(0.3, &[("rotor.mass", "2.4")]),
        // the scalar path: DOPRI5 (whose indices are still RK4's), no exponent, the
        // two-trajectory exponent
        case(0.3, &[("solver.method", "dopri5")]),
        case(0.3, &[("analysis.lyapunov", "false")]),
        case(0.3, &[("contact.unloading", "true"), ("rotor.mass", "2.0")]),
        case(0.3, &[("rotor.mass", "1.6")]),
        // too short a window for the indices: the analysis's own error
        case(0.02, &[("rotor.mass", "1.6")]),
    ];
    let windows: Vec<Vec<simulate::StoredSample>> = cases
        .iter()
        .map(|c| {
            let mut rec = Recorder::new(analysis::window_start(c), 1);
            simulate::run(c, &mut rec).unwrap();
            rec.samples
        })
        .collect();
    let runs: Vec<(&Case, &[simulate::StoredSample])> = cases
        .iter()
        .zip(&windows)
        .map(|(c, w)| (c, &w[..]))
        .collect();
    let all = crate::ensemble::analyze_all(&runs);
    for (i, ((c, w), got)) in runs.iter().zip(&all).enumerate() {
        assert_eq!(text(got), text(&analysis::analyze(c, w)), "run {i}");
    }
    assert!(all[7].is_err() && all[..7].iter().all(|r| r.is_ok()));
    assert!(all[1].as_ref().unwrap().envelope.is_some());
    // no exponent; the two-trajectory exponent
    assert!(all[4].as_ref().unwrap().lyapunov.is_none());
    let two = all[5].as_ref().unwrap();
    assert!(two.alignment.is_none() && two.lyapunov.is_some());
}

/// Lane groups simulated with their window kept ([`crate::ensemble::run_keeping`]) give,
/// from the kept window alone, the alignment indices and exponents of the separate
/// integration of the variational equations (scalar and lanes), bit for bit: undamped
/// lanes whose balls cross the Komvopoulos–Ye boundaries (saltations, elastic lanes
/// beside them), own speeds and damping, Hertz, groove and whole-deflection forms, a lane
/// that fails in the simulation, a group of one and a partial group.
#[test]
fn kept_windows_replay_the_separate_integration_bit_for_bit() {
    if !lanes_run() {
        return;
    }
    let mut groups: Vec<Vec<Case>> = vec![
        [1.0, 1.46, 1.6, 1.8, 2.0, 2.2, 2.45, 2.6, 1.5, 1.7]
            .iter()
            .map(|m| case(0.3, &[("rotor.mass", &m.to_string())]))
            .collect(),
        vec![
            case(0.2, &[("rotor.damping", "0"), ("speed.rpm", "2500")]),
            case(0.2, &[("rotor.damping", "40"), ("speed.rpm", "3100")]),
            case(0.2, &[("bearing.clearance", "2e-6"), ("rotor.mass", "2.2")]),
            // thrown at the race: the interference passes the ball radius, the run fails
            {
                let mut c = case(0.2, &[("rotor.mass", "1.9")]);
                c.simulation.initial_state = [0.0, 40.0, 0.0, 0.0];
                c
            },
            case(
                0.2,
                &[("contact.yield_stress", "60e6"), ("rotor.mass", "1.9")],
            ),
        ],
    ];
    groups.extend(other_form_groups());
    let mut replayed = 0;
    for cases in &groups {
        let (recorders, reports, kept) = simulate_keeping(cases);
        let windows: Vec<(&Case, &[simulate::StoredSample])> = cases
            .iter()
            .zip(&reports)
            .zip(&recorders)
            .map(|((c, report), rec)| match report {
                Ok(_) => (c, &rec.samples[..]),
                Err(_) => (c, &[][..]),
            })
            .collect();
        // a group of one and a partial group replay from the same store
        for (lo, hi) in [(0, windows.len()), (1, 2), (0, windows.len().min(3))] {
            let (w, k) = (&windows[lo..hi], &kept[lo..hi]);
            let from_store = crate::ensemble::alignment_all_kept(w, k);
            let separate = crate::ensemble::alignment_runs::alignment_all(w);
            for (i, (a, b)) in from_store.iter().zip(&separate).enumerate() {
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "run {}", lo + i);
            }
            for ((case, samples), k) in w.iter().zip(k) {
                if let Some(k) = k {
                    let plan = analysis::tangent_plan(case, samples).unwrap().unwrap();
                    assert!(k.store.covers(&plan), "the store covers the plan");
                    replayed += 1;
                }
            }
            // and each is the scalar integration's
            for ((case, samples), b) in w.iter().zip(&separate) {
                if let Some(Ok(plan)) = analysis::tangent_plan(case, samples) {
                    let scalar = run_tangent_plan(case, &plan);
                    assert_eq!(format!("{:?}", b.as_ref().unwrap()), format!("{scalar:?}"));
                }
            }
        }
        let failed = reports.iter().filter(|r| r.is_err()).count();
        assert_eq!(kept.iter().filter(|k| k.is_none()).count(), failed);
    }
    assert!(replayed > 0);
}

/// A window longer than [`WindowStore::MAX_BYTES`] allows is not kept: the runs take the
/// separate integration (the same results), so a long window costs no more memory than
/// before.
#[test]
fn windows_beyond_the_store_limit_are_not_kept() {
    if !lanes_run() {
        return;
    }
    let cases: Vec<Case> = ["1.5", "2.0"]
        .iter()
        .map(|m| case(6.0, &[("rotor.damping", "30"), ("rotor.mass", m)]))
        .collect();
    let first = analysis::tangent_first_step(&cases[0]).unwrap();
    let steps = (6.0 / cases[0].solver.dt).round() as u64;
    assert!(!WindowStore::fits(first, steps));
    assert!(WindowStore::fits(first, first + 80_000));
    let (_, reports, kept) = simulate_keeping(&cases);
    assert!(reports.iter().all(|r| r.is_ok()));
    assert!(kept.iter().all(|k| k.is_none()));
}

proptest::proptest! {
    /// One step of the deviation vectors in AVX with the Jacobian's two rows equals
    /// `TangentRk4`'s step with the full 4 × 4 Jacobian and `solver::mat_vec` (its sums
    /// in order, the constant zeros and ones included), bit for bit but for the sign of
    /// an exact zero.
    #[test]
    fn the_deviation_step_is_tangent_rk4s_with_the_full_jacobian(
        seed in proptest::prelude::any::<u64>(),
        h in 1e-6f64..1e-3,
        zeros in 0u32..4,
    ) {
        if !lanes_run() {
            return Ok(());
        }
        // a simple generator: the values of stiffness sums, masses and deviations span
        // several decades and both signs; with `zeros`, some are exact zeros
        let mut state = seed | 1;
        let mut next = |scale: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            if zeros > 0 && state % 7 < zeros as u64 {
                0.0
            } else {
                scale * (2.0 * u - 1.0) * 10f64.powf(4.0 * u - 2.0)
            }
        };
        let stage_jacs: Vec<[[[f64; 4]; 4]; LANES]> = (0..4)
            .map(|_| {
                std::array::from_fn(|_| {
                    let (kxx, kxy, kyy) = (next(1e7), next(1e6), next(1e7));
                    let (inv_m, c) = (1.0 / (1.0 + next(1.0).abs()), next(50.0));
                    [
                        [0.0, 1.0, 0.0, 0.0],
                        [-kxx * inv_m, -c, -kxy * inv_m, 0.0],
                        [0.0, 0.0, 0.0, 1.0],
                        [-kxy * inv_m, 0.0, -kyy * inv_m, -c],
                    ]
                })
            })
            .collect();
        let mut w = [[[0.0; LANES]; 4]; 3];
        for v in w.iter_mut().flatten().flatten() {
            *v = next(1.0);
        }
        // TangentRk4's arithmetic, lane by lane
        let expected: Vec<[[f64; 4]; 3]> = (0..LANES)
            .map(|l| {
                let j = |s: usize| stage_jacs[s][l];
                std::array::from_fn(|v| {
                    let w0: [f64; 4] = std::array::from_fn(|i| w[v][i][l]);
                    let at = |a: f64, k: &[f64; 4]| std::array::from_fn(|i| w0[i] + a * k[i]);
                    let k1 = crate::solver::mat_vec(&j(0), &w0);
                    let k2 = crate::solver::mat_vec(&j(1), &at(0.5 * h, &k1));
                    let k3 = crate::solver::mat_vec(&j(2), &at(0.5 * h, &k2));
                    let k4 = crate::solver::mat_vec(&j(3), &at(h, &k3));
                    std::array::from_fn(|i| {
                        w0[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
                    })
                })
            })
            .collect();
        let rows: Vec<LaneJacobian> = stage_jacs
            .iter()
            .map(|lanes| {
                let mut jac = LaneJacobian::ZERO;
                for (l, full) in lanes.iter().enumerate() {
                    for c in 0..3 {
                        jac.x[c][l] = full[1][[0, 1, 2][c]];
                        jac.y[c][l] = full[3][[0, 2, 3][c]];
                    }
                }
                jac
            })
            .collect();
        // SAFETY: lanes_run() checked AVX2.
        unsafe { advance_deviations(&mut w, [&rows[0], &rows[1], &rows[2], &rows[3]], h) };
        for l in 0..LANES {
            for v in 0..3 {
                for i in 0..4 {
                    let (got, want) = (w[v][i][l], expected[l][v][i]);
                    proptest::prop_assert!(
                        got.to_bits() == want.to_bits() || (got == 0.0 && want == 0.0),
                        "lane {l}, vector {v}, component {i}: {got:e} against {want:e}"
                    );
                }
            }
        }
    }
}
