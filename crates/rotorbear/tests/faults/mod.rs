//! Bearing faults (issue 14): localized defects and waviness show at the frequencies the
//! closed-form kinematics give, and zero-size faults change nothing.
//!
//! The reference numbers are the issue's: at 2500 rpm with γ = d_b/d_m, BPFO = 198.6 Hz,
//! BPFI = 259.7 Hz, 2×BSF = 307.1 Hz (hand arithmetic in `bearing::frequencies`), 1X =
//! 41.667 Hz, FTF = 18.06 Hz. Runs are 0.6 s with damping 100 N·s/m (the drop transient
//! decays in ~0.1 s), the last 0.3 s analysed (3.3 Hz resolution).

use rotorbear::analysis::{self, spectrum::Spectrum, AnalysisReport};
use rotorbear::case::{Case, Defect, DefectProfile, FaultBody, Waviness};
use rotorbear::simulate;
use rotorbear::test_problems::paper_6804_with;

const SHAFT: f64 = 2500.0 / 60.0;
const BPFO: f64 = 198.6;
const BPFI: f64 = 259.7;
const TWO_BSF: f64 = 307.1;
const FTF: f64 = 18.06;

fn base() -> Case {
    paper_6804_with(&[
        ("rotor.damping", "100"),
        ("simulation.duration", "0.6"),
        ("analysis.lyapunov", "false"),
        ("analysis.zero_one", "false"),
        // above every defect frequency: the impacts' broadband content is demodulated
        ("analysis.envelope_band", "[600, 3000]"),
    ])
}

fn defect(race: FaultBody) -> Defect {
    Defect {
        race,
        angle: 0.0,
        width: 0.5e-3,
        depth: 2e-6,
        profile: DefectProfile::Rectangular,
    }
}

fn wave(race: FaultBody, order: u32) -> Waviness {
    Waviness {
        race,
        order,
        amplitude: 0.2e-6,
        phase: 0.0,
        angle: 0.0,
    }
}

fn analyse(case: &Case) -> AnalysisReport {
    let mut rec = simulate::Recorder::new(analysis::window_start(case), 1);
    simulate::run(case, &mut rec).unwrap();
    analysis::analyze(case, &rec.samples).unwrap()
}

/// Largest √(A_x² + A_y²) within ±2 bins of `f` (m).
fn amplitude_near(s: &Spectrum, f: f64) -> f64 {
    let k = (f / s.resolution_hz).round() as usize;
    (k - 2..=k + 2)
        .map(|j| s.amplitude_x[j].hypot(s.amplitude_y[j]))
        .fold(0.0, f64::max)
}

/// The frequencies of the `n` largest envelope lines (Hz).
fn top_envelope(r: &AnalysisReport, n: usize) -> Vec<f64> {
    let e = r.envelope.as_ref().unwrap();
    e.dominant_lines
        .iter()
        .take(n)
        .map(|l| l.frequency_hz)
        .collect()
}

fn near(f: f64, target: f64, r: &AnalysisReport) -> bool {
    (f - target).abs() <= r.spectrum.resolution_hz
}

/// The analyses of the healthy base case and of the base case with one defect on `race`.
fn healthy_and_defective(race: FaultBody) -> (AnalysisReport, AnalysisReport) {
    let mut case = base();
    case.bearing.defects.push(defect(race));
    (analyse(&base()), analyse(&case))
}

/// The raw amplitudes near `f` (m) of the healthy run and of the faulty run `r`.
fn raw_amplitudes(healthy: &AnalysisReport, r: &AnalysisReport, f: f64) -> (f64, f64) {
    (
        amplitude_near(&healthy.spectrum_bins, f),
        amplitude_near(&r.spectrum_bins, f),
    )
}

/// Asserts that every frequency of `lines` is one of the three largest envelope lines of `r`.
fn assert_envelope_leads(r: &AnalysisReport, lines: [f64; 3]) {
    let env = top_envelope(r, 3);
    for f in lines {
        assert!(env.iter().any(|&e| near(e, f, r)), "{f} Hz not in {env:?}");
    }
}

#[test]
fn zero_size_faults_reproduce_the_fault_free_run_bit_for_bit() {
    let mut case = Case::builtin("paper-6804").unwrap();
    case.set("simulation.duration", "0.05").unwrap();
    let run = |case: &Case| {
        let mut rec = simulate::Recorder::new(0.0, 1);
        let r = simulate::run(case, &mut rec).unwrap();
        (r.final_state, rec.samples)
    };
    let (clean, clean_samples) = run(&case);
    let mut faulty = case.clone();
    for race in [FaultBody::Outer, FaultBody::Inner, FaultBody::Ball] {
        faulty.bearing.defects.push(Defect {
            depth: 0.0,
            ..defect(race)
        });
    }
    for (race, order) in [
        (FaultBody::Inner, 12),
        (FaultBody::Outer, 10),
        (FaultBody::Ball, 4),
    ] {
        faulty.bearing.waviness.push(Waviness {
            amplitude: 0.0,
            ..wave(race, order)
        });
    }
    let (same, same_samples) = run(&faulty);
    assert_eq!(clean.map(f64::to_bits), same.map(f64::to_bits));
    assert_eq!(clean_samples, same_samples);
    // and a real defect does change the run
    faulty.bearing.defects[0].depth = 1e-6;
    assert_ne!(run(&faulty).0, clean);
}

#[test]
fn an_outer_race_defect_puts_bpfo_on_top_of_the_raw_and_envelope_spectra() {
    let (healthy, r) = healthy_and_defective(FaultBody::Outer);
    let raw = &r.spectrum.dominant_lines[0];
    assert!(
        near(raw.frequency_hz, BPFO, &r),
        "raw: {:?}",
        r.spectrum.dominant_lines
    );
    let env = top_envelope(&r, 3);
    assert!(near(env[0], BPFO, &r), "envelope: {env:?}");
    assert!(near(env[1], 2.0 * BPFO, &r), "envelope: {env:?}");
    // the healthy bearing's varying compliance also has a BPF line; the defect's impacts add
    // its harmonics: 2·BPFO grows several-fold
    let (h2, d2) = raw_amplitudes(&healthy, &r, 2.0 * BPFO);
    assert!(d2 > 3.0 * h2, "2·BPFO {d2:e} vs healthy {h2:e}");
    let label = &r.envelope.as_ref().unwrap().dominant_lines[0].label;
    assert_eq!(label, "BPFO");
}

#[test]
fn an_inner_race_defect_shows_bpfi_with_shaft_sidebands() {
    let (healthy, r) = healthy_and_defective(FaultBody::Inner);
    // raw: BPFI and both ±1X sidebands appear where the healthy bearing has none
    for f in [BPFI - SHAFT, BPFI, BPFI + SHAFT] {
        let (h, d) = raw_amplitudes(&healthy, &r, f);
        assert!(d > 20.0 * h, "{f} Hz: {d:e} vs healthy {h:e}");
    }
    // envelope: the load zone modulates the impacts once per revolution, so 1X, BPFI and
    // BPFI − 1X lead
    assert_envelope_leads(&r, [SHAFT, BPFI, BPFI - SHAFT]);
}

#[test]
fn a_ball_defect_shows_twice_the_ball_spin_frequency_with_cage_sidebands() {
    let (healthy, r) = healthy_and_defective(FaultBody::Ball);
    let (h, d) = raw_amplitudes(&healthy, &r, TWO_BSF);
    assert!(d > 20.0 * h, "2×BSF {d:e} vs healthy {h:e}");
    // envelope: the ball carries its defect round the load zone once per cage revolution
    assert_envelope_leads(&r, [FTF, TWO_BSF, TWO_BSF - FTF]);
}

#[test]
fn inner_race_waviness_excites_the_orders_of_the_linear_theory() {
    // Linearised, Σ_j cos(k(θ_j − ωt)) n_j over n equally spaced balls vanishes unless
    // k ≡ ±1 (mod n): order k = qn − 1 gives a radial force at q·BPFI − 1X, k = qn + 1 at
    // q·BPFI + 1X (Wardle 1988, inner-race waviness, radial vibration).
    let healthy = analyse(&base());
    for (order, f, other) in [
        (10, BPFI - SHAFT, BPFI + SHAFT),
        (12, BPFI + SHAFT, BPFI - SHAFT),
    ] {
        let mut case = base();
        case.bearing.waviness.push(wave(FaultBody::Inner, order));
        let r = analyse(&case);
        let (h, d) = raw_amplitudes(&healthy, &r, f);
        let o = amplitude_near(&r.spectrum_bins, other);
        assert!(d > 20.0 * h, "order {order}: {f} Hz {d:e} vs healthy {h:e}");
        assert!(
            d > 10.0 * o,
            "order {order}: {f} Hz {d:e} vs {other} Hz {o:e}"
        );
        // (the largest line it adds can be a combination with BPF near a natural frequency:
        // order 12 puts 6.2e-8 m at BPFI + 1X − BPFO = 102.7 Hz, next to f_y = 110 Hz)
    }
}

#[test]
fn the_shipped_fault_case_validates_and_bad_faults_name_field_value_and_rule() {
    let text = include_str!("../../../../cases/bearing-faults-6804.toml");
    let case = Case::from_toml(text, "bearing-faults-6804.toml").unwrap();
    case.validate().unwrap();
    assert_eq!(
        (case.bearing.defects.len(), case.bearing.waviness.len()),
        (3, 2)
    );
    // a fault-free case serialises without the fault tables
    let paper = Case::builtin("paper-6804").unwrap();
    assert!(!paper.to_toml().contains("defects"));
    assert_eq!(
        Case::from_toml(&case.to_toml(), "round trip").unwrap(),
        case
    );
    // each edit breaks the rule of its field
    type Edit = fn(&mut Case);
    let broken: [(Edit, &str); 9] = [
        (
            |c| c.bearing.defects[1].width = 0.0,
            "bearing.defects[1].width",
        ),
        (
            |c| c.bearing.defects[0].width = 4e-3,
            "bearing.defects[0].width",
        ),
        (
            |c| c.bearing.defects[2].depth = -1e-6,
            "bearing.defects[2].depth",
        ),
        (
            |c| c.bearing.defects[0].angle = f64::NAN,
            "bearing.defects[0].angle",
        ),
        (
            |c| c.bearing.waviness[0].order = 0,
            "bearing.waviness[0].order",
        ),
        (
            |c| c.bearing.waviness[1].amplitude = 1e-3,
            "bearing.waviness[1].amplitude",
        ),
        (|c| c.contact.unloading = true, "contact.unloading"),
        (
            |c| c.analysis.envelope_band = [500.0, 100.0],
            "analysis.envelope_band",
        ),
        (
            |c| c.analysis.envelope_band = [0.0, 1e5],
            "analysis.envelope_band",
        ),
    ];
    for (edit, field) in broken {
        let mut c = case.clone();
        edit(&mut c);
        let e = c.validate().unwrap_err();
        match &e {
            rotorbear::Error::InvalidCase { field: f, .. } => assert_eq!(f, field, "{e}"),
            other => panic!("{other}"),
        }
    }
    let bad = text.replace("profile = \"half-sine\"", "profile = \"square\"");
    let e = Case::from_toml(&bad, "f.toml").unwrap_err().to_string();
    assert!(e.contains("square"), "{e}");
}
