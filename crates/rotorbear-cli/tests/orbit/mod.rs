//! `rotorbear orbit`, `rotorbear continue` and `rotorbear plot --branch` (issue 33).

use super::util::{rotorbear, stderr, stdout};

const BALANCED: &str = "--set rotor.unbalance_eccentricity=0 --set rotor.damping=100";

/// The ball-pass period of the paper's 6804 at `rpm`: 1/BPF with BPF = n ω (1 − γ)/(4π),
/// γ = d/D (Eq. 12–14 of the source paper, contact angle 0).
fn ball_pass_period(rpm: f64) -> f64 {
    let gamma = 3.465e-3 / 26.0e-3;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    1.0 / (11.0 * omega * (1.0 - gamma) / (4.0 * std::f64::consts::PI))
}

fn multipliers(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (m["abs"].as_f64().unwrap(), m["arg_deg"].as_f64().unwrap()))
        .collect()
}

/// The balanced, damped rotor's orbit: period 1/BPF from the bearing's geometry, four
/// multipliers by decreasing modulus with |∏μ| = exp(−2cT/M) (Liouville), stable; undamped,
/// the multipliers sit on the unit circle and the orbit is called neutral, not stable.
#[test]
fn orbit_json_has_the_ball_pass_period_and_obeys_liouville() {
    let o = rotorbear("orbit --json").words(BALANCED).ok();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let period = v["period_s"].as_f64().unwrap();
    assert!(
        (period / ball_pass_period(2500.0) - 1.0).abs() < 1e-12,
        "{v}"
    );
    let mu = multipliers(&v);
    assert_eq!(mu.len(), 4);
    assert!(mu.windows(2).all(|w| w[0].0 >= w[1].0), "{mu:?}");
    let product: f64 = mu.iter().map(|m| m.0).product();
    let liouville = (-2.0 * 100.0 * period / 1.46).exp();
    assert!(
        (product / liouville - 1.0).abs() < 1e-9,
        "{product} vs {liouville}"
    );
    assert_eq!(v["stable"], true);
    assert_eq!(v["state"].as_array().unwrap().len(), 4);
    let x_mean = v["x_mean"].as_f64().unwrap();
    // Gravity along +x holds the rotor down by about 20 µm; the orbit is a small vibration.
    assert!(
        x_mean > 1e-5 && v["x_pp"].as_f64().unwrap() < 0.01 * x_mean,
        "{v}"
    );
    assert!(v["y_pp"].as_f64().unwrap() > 0.0);

    let o = rotorbear("orbit --json --set rotor.unbalance_eccentricity=0").ok();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        multipliers(&v).iter().all(|m| (m.0 - 1.0).abs() < 1e-9),
        "{v}"
    );
    assert_eq!(v["stable"], false);
    assert_eq!(v["stability"], "neutral");
    let text = stdout(&rotorbear("orbit").words(BALANCED).ok());
    assert!(
        text.contains("Floquet multipliers") && text.contains("stable"),
        "{text}"
    );
}

/// A case without one forcing period, or with a bad range, is refused with exit code 2 and a
/// message naming the keys to set; nothing is written.
#[test]
fn orbit_and_continue_refuse_cases_without_a_period() {
    rotorbear("orbit").fails(
        2,
        "rotor.unbalance_eccentricity = 0 or bearing.cage_kinematics",
    );
    rotorbear("orbit --set speed.rpm=0 --set rotor.unbalance_eccentricity=0").fails(2, "speed.rpm");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    rotorbear("continue --param speed.rpm=2000:2500")
        .out(&out)
        .fails(2, "bearing.cage_kinematics");
    assert!(!out.exists());
    for (param, needle) in [
        ("speed.rpm=2000", "KEY=START:END"),
        ("speed.rpm=2000:2000", "different"),
        ("rotor.nothing=1:2", "rotor.nothing"),
    ] {
        rotorbear("continue")
            .words(BALANCED)
            .arg("--param")
            .arg(param)
            .out(&out)
            .fails(2, needle);
        assert!(!out.exists(), "{param}");
    }
}

/// `continue` over speed writes branch.csv (every point on Liouville, its period 1/BPF there,
/// from exactly START to exactly END) and the figure; a branch stopped short keeps its points and
/// the error says so; `plot --branch` overlays it on a sweep.
#[test]
fn continue_writes_the_branch_and_keeps_it_when_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("branch");
    let o = rotorbear("continue --param speed.rpm=2400:2600")
        .words(BALANCED)
        .out(&out)
        .ok();
    assert!(
        stdout(&o).contains("branch in speed.rpm from 2400 to 2600"),
        "{}",
        stdout(&o)
    );
    assert!(out.join("figures/continuation.png").is_file());
    let csv = std::fs::read_to_string(out.join("branch.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "speed.rpm",
        "x_mean_m",
        "x_pp_m",
        "y_pp_m",
        "period_s",
        "stable",
        "mu4_arg_deg",
        "bifurcation",
    ] {
        assert!(header.contains(&c), "{c} missing from {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() >= 5, "{csv}");
    for r in &rows {
        let num = |name: &str| r[col(name)].parse::<f64>().unwrap();
        let period = num("period_s");
        assert!((period / ball_pass_period(num("speed.rpm")) - 1.0).abs() < 1e-12);
        let product: f64 = (1..=4).map(|i| num(&format!("mu{i}_abs"))).product();
        assert!((product / (-200.0 * period / 1.46).exp() - 1.0).abs() < 1e-9);
        assert_eq!(r[col("stable")], "1");
    }
    assert_eq!(rows[0][0], "2400");
    assert_eq!(rows[rows.len() - 1][0], "2600");

    let short = dir.path().join("short");
    let o = rotorbear("continue --param speed.rpm=2400:2600 --max-points 3")
        .words(BALANCED)
        .out(&short)
        .fails(1, "3 point(s) computed up to there written to");
    assert!(stderr(&o).contains("the most allowed"), "{}", stderr(&o));
    let kept = std::fs::read_to_string(short.join("branch.csv")).unwrap();
    assert_eq!(kept.lines().count(), 4, "{kept}");

    let sweep = dir.path().join("sweep");
    rotorbear("sweep --quiet --param speed.rpm=2400:2600:100 --set simulation.duration=0.3")
        .words(BALANCED)
        .out(&sweep)
        .ok();
    rotorbear("plot --format both --branch")
        .arg(&out)
        .arg(&sweep)
        .ok();
    for ext in ["png", "svg"] {
        assert!(sweep
            .join(format!("figures/bifurcation-branch.{ext}"))
            .is_file());
    }
    let svg = std::fs::read_to_string(sweep.join("figures/bifurcation-branch.svg")).unwrap();
    assert!(svg.contains("brute-force peaks") && svg.contains("stable orbit"));
    rotorbear("plot --branch")
        .arg(&short)
        .arg(&out)
        .fails(2, "sweep.json");
}
