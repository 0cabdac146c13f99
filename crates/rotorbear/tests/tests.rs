//! Integration tests of the library crate (one binary, after ripgrep's `tests/tests.rs`).

/// The bench's hand-written minimal kernel, checked here so its timing is an honest floor.
#[path = "../benches/minimal/kernel.rs"]
#[allow(dead_code)]
mod kernel;

mod faults;
mod fuzz;
mod layering;
mod ramp;

use rotorbear::{case::Case, simulate};

/// The minimal kernel and the library integrate the same model: same final state of a short
/// paper-case run to ~1e-12 relative (the kernel takes fresh `sin_cos` where the library
/// rotates its phases, so the last bits differ).
#[test]
fn minimal_bench_kernel_matches_the_library() {
    for mass in [0.5, 1.46, 2.5] {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", &mass.to_string()).unwrap();
        case.set("simulation.duration", "0.05").unwrap();
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        let report = simulate::run(&case, &mut nothing).unwrap();
        let k = kernel::Kernel::new(kernel::Params::paper(mass));
        let y = k.run(
            case.simulation.initial_state,
            case.solver.dt,
            report.solver.steps,
        );
        for (i, (&a, &b)) in report.final_state.iter().zip(y.iter()).enumerate() {
            let rel = (a - b).abs() / a.abs().max(b.abs());
            assert!(
                rel < 1e-12,
                "M = {mass}, component {i}: {a:e} vs {b:e} (rel {rel:e})"
            );
        }
    }
}

/// The paper's case and its default law are bit-identical to the results recorded on main
/// (commit 844882f) before the elastoplastic-contact extensions of issue 13: final state, largest
/// Q and most elastoplastic balls of 0.1 s runs below, at and above the elastoplastic onset.
///
/// Except for one change: since issue 15 (session 14) the Komvopoulos–Ye logarithm (Eqs. 7–9)
/// is `libm::log`, not the platform's `ln` (the SIMD lanes repeat it bit for bit). The run at
/// 2.2 kg, with elastoplastic balls in every ball pass, takes different last bits from it; it is
/// pinned to its new bits and held within 2·10⁻¹³ relative of the bits recorded with glibc's
/// `ln` (the runs at 1.0 and 1.46 kg are unchanged).
#[test]
fn paper_case_results_are_pinned_to_the_pre_issue_13_bits() {
    #[rustfmt::skip]
    let pinned: [(f64, &str, [u64; 4], u64, u32); 4] = [
        (1.0, "komvopoulos-ye", [4538866659593987918, 13797356938964256068, 13722560797095418982, 13767114532931278478], 0x3ff91b633751094a, 0),
        (1.46, "komvopoulos-ye", [4530705123465486835, 13801314682475519428, 4509676157061943958, 4548300741443806602], 0x3ffc7eb050a27089, 1),
        (2.2, "komvopoulos-ye", [13734235664886488268, 13783358363241640010, 13731507203462579200, 13790593730387620172], 0x40007fb99684f4be, 3),
        (1.46, "hertz", [4529561012665728060, 13800906776867954975, 4509161520081229141, 4547795602518033197], 0x3ffc7ad28de18f3c, 0),
    ];
    // 2.2 kg as recorded at 844882f, with glibc's ln
    #[rustfmt::skip]
    let with_platform_ln: ([u64; 4], u64) = ([13734235664886486898, 13783358363241639780, 13731507203462579273, 13790593730387620178], 0x40007fb99684f4be);
    for (mass, law, state, max_q, balls) in pinned {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", &mass.to_string()).unwrap();
        case.set("contact.law", law).unwrap();
        case.set("simulation.duration", "0.1").unwrap();
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        let report = simulate::run(&case, &mut nothing).unwrap();
        let bits: Vec<u64> = report.final_state.iter().map(|v| v.to_bits()).collect();
        assert_eq!(bits, state, "M = {mass}, {law}: final state");
        assert_eq!(
            report.max_q_overall.to_bits(),
            max_q,
            "M = {mass}, {law}: max Q"
        );
        assert_eq!(report.steady.max_elastoplastic_balls, balls);
        assert_eq!(report.solver.steps, 3000);
        if mass == 2.2 {
            let (old_state, old_q) = with_platform_ln;
            let near = |a: f64, b: u64| {
                let b = f64::from_bits(b);
                (a - b).abs() <= 2e-13 * b.abs()
            };
            for (i, (&a, &b)) in report.final_state.iter().zip(&old_state).enumerate() {
                assert!(
                    near(a, b),
                    "component {i}: {a:e} against {:e}",
                    f64::from_bits(b)
                );
            }
            assert!(near(report.max_q_overall, old_q));
        }
    }
}

/// `contact.unloading`: a run that never leaves the elastic range is bit-identical to the run
/// without it; above the onset, the unloading hysteresis dissipates energy, so the undamped
/// free vibration left by the initial drop decays (x peak-to-peak falls), while the run
/// without unloading keeps it.
#[test]
fn unloading_memory_changes_nothing_elastic_and_dissipates_when_plastic() {
    let run = |mass: f64, law: &str, unloading: bool| {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", &mass.to_string()).unwrap();
        case.set("contact.law", law).unwrap();
        case.set("contact.unloading", &unloading.to_string())
            .unwrap();
        case.set("simulation.duration", "0.3").unwrap();
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        simulate::run(&case, &mut nothing).unwrap()
    };
    let (a, b) = (
        run(1.0, "komvopoulos-ye", false),
        run(1.0, "komvopoulos-ye", true),
    );
    assert_eq!(a.final_state, b.final_state);
    // (Kogut–Etsion and Jackson–Green yield at δ_c ≈ 24 µm per contact, which 2.5 kg barely
    // exceeds: their hysteresis is small here, x p-p −1 % and −5 %.)
    for law in ["komvopoulos-ye", "thornton"] {
        let (plain, hyst) = (run(2.5, law, false), run(2.5, law, true));
        assert!(
            plain.steady.max_elastoplastic_balls > 0,
            "{law}: the run must yield"
        );
        assert!(
            hyst.steady.x_pp < 0.9 * plain.steady.x_pp,
            "{law}: x p-p {} with unloading vs {} without",
            hyst.steady.x_pp,
            plain.steady.x_pp
        );
    }
}

/// `contact.race_memory`: a run that never leaves the elastic range leaves both races round
/// (all-zero profiles) and is bit-identical to the run without race memory; above the onset
/// the races are dented (the outer race only in its load zone, the inner all round).
#[test]
fn race_memory_leaves_elastic_runs_alone_and_dents_plastic_ones() {
    let run = |mass: f64, race: bool| {
        let mut case = Case::builtin("paper-6804").unwrap();
        case.set("rotor.mass", &mass.to_string()).unwrap();
        case.set("contact.race_memory", &race.to_string()).unwrap();
        case.set("simulation.duration", "0.3").unwrap();
        let mut nothing = simulate::Recorder::new(f64::INFINITY, 1);
        simulate::run(&case, &mut nothing).unwrap()
    };
    let (plain, race) = (run(1.0, false), run(1.0, true));
    assert_eq!(plain.steady.max_elastoplastic_balls, 0);
    assert_eq!(plain.final_state, race.final_state);
    let profiles = race.race_profiles.expect("race memory on");
    assert!(profiles.inner.depth.iter().all(|&d| d == 0.0));
    assert!(profiles.outer.depth.iter().all(|&d| d == 0.0));
    assert_eq!(profiles.inner.depth.len(), 3600);
    assert!(plain.race.is_none() && plain.race_profiles.is_none());

    let dented = run(2.5, true).race.expect("race memory on");
    assert!(dented.max_residual_depth > 0.0);
    assert!(dented.outer_dented_arc_deg > 0.0 && dented.outer_dented_arc_deg < 180.0);
    assert_eq!(dented.inner_dented_arc_deg, 360.0);
}
