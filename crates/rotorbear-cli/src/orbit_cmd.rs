//! `rotorbear orbit` (one periodic orbit and its Floquet multipliers) and `rotorbear continue`
//! (a branch of them over a case key: `branch.csv`, `figures/continuation.png|svg`).

use crate::args::{resolve_case, ContinueArgs, OrbitArgs};
use crate::output::OutputDir;
use crate::CliError;
use rotorbear::orbit::summary::{
    self, branch_table, orbit_json, rotor_branch, rotor_orbit, OrbitSummary, RotorBranch,
    RotorSettings,
};
use rotorbear_plot::{
    self as plot, BranchSample, ContinuationBranch, FigureOptions, Format, SweepParameter,
};
use std::fmt::Write as _;
use std::path::Path;

fn orbit_error(source: summary::RotorOrbitError) -> CliError {
    CliError::Orbit {
        source: Box::new(source),
        kept: String::new(),
    }
}

pub fn orbit(a: OrbitArgs) -> Result<(), CliError> {
    let case = resolve_case(&a.case)?;
    let settings = RotorSettings {
        steps_per_passage: a.steps,
        periods: a.periods,
        settle_periods: a.settle,
        ..RotorSettings::default()
    };
    let s = rotor_orbit(&case, &settings).map_err(orbit_error)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&orbit_json(&s)).expect("serialisable")
        );
    } else {
        print!("{}", describe(&case.name, &s));
    }
    Ok(())
}

/// The terminal description of one orbit.
fn describe(name: &str, s: &OrbitSummary) -> String {
    let o = &s.orbit;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{name}: periodic orbit of period {:.6e} s ({} forcing period(s)), {} Newton iteration(s), residual {:.1e}",
        o.period, o.periods, o.iterations, o.residual
    );
    let _ = writeln!(
        t,
        "  x0 = [{:.6e} m, {:.6e} m/s, {:.6e} m, {:.6e} m/s]",
        o.state[0], o.state[1], o.state[2], o.state[3]
    );
    let _ = writeln!(
        t,
        "  x mean {:.4} µm, peak-to-peak {:.4e} µm; y mean {:.4} µm, peak-to-peak {:.4e} µm; max Q {:.3}, {} regime switches per orbit",
        s.x_mean * 1e6,
        s.x_pp() * 1e6,
        s.y_mean * 1e6,
        s.y_pp() * 1e6,
        s.max_q,
        s.regime_switches
    );
    let _ = writeln!(t, "  Floquet multipliers (|μ|, arg):");
    for m in &o.multipliers {
        let _ = writeln!(
            t,
            "    {:.9}  {:+.3}°",
            m.modulus(),
            m.argument().to_degrees()
        );
    }
    let _ = writeln!(t, "  {}", s.stability());
    t
}

/// `KEY=START:END` of `--param`.
fn parse_param(spec: &str) -> Result<(String, f64, f64), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "--param {spec}: expected KEY=START:END with numbers, e.g. --param speed.rpm=2000:3000"
        ))
    };
    let (key, range) = spec.split_once('=').ok_or_else(bad)?;
    let (a, b) = range.split_once(':').ok_or_else(bad)?;
    let start: f64 = a.trim().parse().map_err(|_| bad())?;
    let end: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(start.is_finite() && end.is_finite()) || start == end {
        return Err(CliError::Usage(format!(
            "--param {spec}: START and END must be finite and different"
        )));
    }
    Ok((key.trim().to_string(), start, end))
}

pub fn continue_branch(a: ContinueArgs) -> Result<(), CliError> {
    let case = resolve_case(&a.case)?;
    let (key, start, end) = parse_param(&a.param)?;
    let settings = RotorSettings {
        steps_per_passage: a.steps,
        periods: a.periods,
        settle_periods: a.settle,
        max_points: usize::try_from(a.max_points).unwrap_or(usize::MAX),
        ..RotorSettings::default()
    };
    let mut branch = rotor_branch(&case, &key, (start, end), &settings).map_err(orbit_error)?;
    let mut kept = String::new();
    if let Some(dir) = &a.out {
        if !branch.points.is_empty() {
            write_branch(dir, &case.name, &branch)?;
            kept = format!(
                " ({} point(s) computed up to there written to {}/branch.csv)",
                branch.points.len(),
                dir.display()
            );
        }
    }
    if !a.quiet {
        print!("{}", branch_summary(&case.name, &branch));
        if let (Some(dir), true) = (&a.out, !branch.points.is_empty()) {
            println!(
                "  wrote {}/branch.csv, figures/continuation.png",
                dir.display()
            );
        }
    }
    match branch.error.take() {
        None => Ok(()),
        Some(source) => Err(CliError::Orbit {
            source: Box::new(source),
            kept,
        }),
    }
}

/// The terminal summary of a branch: its extent, stability changes and labelled points.
fn branch_summary(name: &str, b: &RotorBranch) -> String {
    let mut t = String::new();
    let (Some(first), Some(last)) = (b.points.first(), b.points.last()) else {
        return format!("{name}: no point on the branch\n");
    };
    let stable = b.points.iter().filter(|p| p.0.stable()).count();
    let _ = writeln!(
        t,
        "{name}: branch in {} from {} to {} ({} points, {} stable); x_pp {:.4e} … {:.4e} µm",
        b.key,
        first.0.orbit.parameter,
        last.0.orbit.parameter,
        b.points.len(),
        stable,
        first.0.x_pp() * 1e6,
        last.0.x_pp() * 1e6
    );
    let _ = writeln!(t, "  started by {}", b.tried);
    for (p, label) in &b.points {
        if let Some(l) = label {
            let m = &p.orbit.multipliers[0];
            let _ = writeln!(
                t,
                "  {} at {} = {:.6}: x_pp {:.4e} µm, largest |μ| {:.6} ({:+.2}°)",
                l.label(),
                b.key,
                p.orbit.parameter,
                p.x_pp() * 1e6,
                m.modulus(),
                m.argument().to_degrees()
            );
        }
    }
    if b.points.iter().all(|p| p.1.is_none()) {
        let _ = writeln!(t, "  no bifurcation or grazing located");
    }
    t
}

fn parameter_of(key: &str) -> SweepParameter {
    match key {
        "speed.rpm" => SweepParameter::rotational_speed(),
        "rotor.mass" => SweepParameter::rotor_mass(),
        "rotor.damping" => SweepParameter::new(key, "N·s/m"),
        "contact.yield_stress" => SweepParameter::new(key, "Pa"),
        "bearing.clearance" => SweepParameter::new(key, "m"),
        other => SweepParameter::new(other, ""),
    }
}

/// The figure input of a branch.
fn figure_branch(key: &str, points: impl Iterator<Item = BranchSample>) -> ContinuationBranch {
    ContinuationBranch {
        parameter: parameter_of(key),
        points: points.collect(),
    }
}

/// Writes `branch.csv` and `figures/continuation.png` into `dir`.
fn write_branch(dir: &Path, name: &str, b: &RotorBranch) -> Result<(), CliError> {
    let mut out = OutputDir::create(dir)?;
    let table = branch_table(b);
    let mut csv = table.schema.header();
    csv.push('\n');
    table.push_csv(&mut csv);
    out.write("branch.csv", csv.as_bytes())?;
    let data = figure_branch(
        &b.key,
        b.points.iter().map(|(p, label)| BranchSample {
            parameter: p.orbit.parameter,
            x_range: p.x_range,
            y_range: p.y_range,
            stable: p.stable(),
            label: label.map(|l| l.label().to_string()),
        }),
    );
    let opts = FigureOptions {
        format: Format::Png,
        title: Some(plot::case_title(name, &[])),
        ..Default::default()
    };
    plot::render_continuation(&data, &opts, dir.join("figures").join("continuation.png"))
        .map_err(CliError::Plot)?;
    out.commit()
}

/// The branch of a `rotorbear continue --out` directory (its `branch.csv`, read strictly by
/// the table model), for the figures.
pub fn read_branch(dir: &Path) -> Result<(String, ContinuationBranch), CliError> {
    let path = dir.join("branch.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| CliError::io(&path, e))?;
    let key = text
        .lines()
        .next()
        .and_then(|h| h.split(',').next())
        .unwrap_or("")
        .to_string();
    let table = rotorbear::tables::Table::read_csv(summary::branch_schema(&key), &path)?;
    let f = |name: &str| table.floats(name).expect("a column of the schema");
    let (p, x0, x1, y0, y1) = (
        f(&key),
        f("x_min_m"),
        f("x_max_m"),
        f("y_min_m"),
        f("y_max_m"),
    );
    let stable = table.ints("stable").expect("a column of the schema");
    let labels = table.texts("bifurcation").expect("a column of the schema");
    let branch = figure_branch(
        &key,
        (0..table.rows()).map(|i| BranchSample {
            parameter: p[i],
            x_range: (x0[i], x1[i]),
            y_range: (y0[i], y1[i]),
            stable: stable[i] == 1,
            label: (!labels[i].is_empty()).then(|| labels[i].clone()),
        }),
    );
    Ok((key, branch))
}
