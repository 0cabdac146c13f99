//! `rotorbear modes`: linearised modes of a case, at one point or over a parameter.

use crate::args::{resolve_case, ModesArgs};
use crate::output::OutputDir;
use crate::CliError;
use rotorbear::case::Case;
use rotorbear::modes::{self, point_json, Modes, Pair, Prediction, Stiffness};
use rotorbear_plot::{
    self as plot, Axis, Crossing, Excitation, FigureOptions, Format, ModeLine, ModePoint,
    NaturalFrequencies, SweepParameter,
};
use std::fmt::Write as _;
use std::path::Path;

fn unit_of(key: &str) -> &'static str {
    match key {
        "speed.rpm" => "rpm",
        "rotor.mass" => "kg",
        "rotor.damping" => "N·s/m",
        "contact.yield_stress" => "Pa",
        _ => "",
    }
}

pub fn modes(a: ModesArgs) -> Result<(), CliError> {
    let case = resolve_case(&a.case)?;
    let positions = a.positions as usize;
    let Some(spec) = &a.param else {
        if a.out.is_some() {
            return Err(CliError::Usage(
                "--out needs --param: a single point is printed, not written".into(),
            ));
        }
        let m = modes::linear_modes(&case, positions)?;
        if a.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&point_json(&m)).expect("serialisable")
            );
        } else {
            print!("{}", describe(&case, &m));
        }
        return Ok(());
    };
    let axis = rotorbear::sweep::grid::Axis::parse(spec, &case)?;
    let mut values = axis.values.clone();
    values.sort_by(f64::total_cmp);
    values.dedup();
    let scan = modes::scan(&case, &axis.key, &values, positions)?;
    let predictions = modes::predictions(&axis.key, &values, &scan);
    let unit = unit_of(&axis.key);
    if a.json {
        let points: Vec<serde_json::Value> = values
            .iter()
            .zip(&scan)
            .map(|(v, m)| {
                let mut o = point_json(m);
                o[axis.key.as_str()] = serde_json::json!(v);
                o
            })
            .collect();
        let v =
            serde_json::json!({"parameter": axis.key, "points": points, "crossings": predictions});
        println!(
            "{}",
            serde_json::to_string_pretty(&v).expect("serialisable")
        );
    }
    if let Some(dir) = &a.out {
        write_scan(dir, &case, &axis.key, &values, &scan, &predictions)?;
    }
    if !a.json {
        println!(
            "{} ({} deflection): natural frequencies over {} = {} … {} {unit} ({} points, {positions} cage positions each)",
            case.name,
            case.contact.deflection_sharing.label(),
            axis.key,
            values[0],
            values[values.len() - 1],
            values.len()
        );
        let (f0, f1) = (&scan[0], &scan[scan.len() - 1]);
        println!(
            "  f_x {:.2} … {:.2} Hz, f_y {:.2} … {:.2} Hz",
            f0.natural_frequencies_hz.x,
            f1.natural_frequencies_hz.x,
            f0.natural_frequencies_hz.y,
            f1.natural_frequencies_hz.y
        );
        let what = if axis.key == "speed.rpm" {
            "predicted critical speeds"
        } else {
            "predicted resonances"
        };
        if predictions.is_empty() {
            println!("  {what}: none in the range");
        }
        for p in &predictions {
            println!(
                "  {what}: f_{} = {} at {} = {} {unit} ({:.2} Hz)",
                p.mode,
                p.line,
                axis.key,
                fmt_param(p.parameter),
                p.frequency_hz
            );
        }
        if let Some(dir) = &a.out {
            println!(
                "  wrote {}/modes.csv, crossings.csv, figures/",
                dir.display()
            );
        }
    }
    Ok(())
}

/// Writes a scan's `modes.csv`, `crossings.csv` and its figure (a Campbell diagram over speed,
/// natural frequencies over anything else) into `dir`.
fn write_scan(
    dir: &Path,
    case: &Case,
    key: &str,
    values: &[f64],
    scan: &[Modes],
    predictions: &[Prediction],
) -> Result<(), CliError> {
    let mut out = OutputDir::create(dir)?;
    let mut csv = format!(
        "{},x_static_m,y_static_m,k_xx_n_per_m,k_xy_n_per_m,k_yy_n_per_m,k_xx_min_n_per_m,k_xx_max_n_per_m,k_yy_min_n_per_m,k_yy_max_n_per_m,f_x_hz,f_x_min_hz,f_x_max_hz,f_y_hz,f_y_min_hz,f_y_max_hz,shaft_hz,ball_pass_hz,elastoplastic_balls\n",
        key
    );
    for (v, m) in values.iter().zip(scan) {
        let ((k, lo, hi), (f, fl, fh)) = mean_and_range(m);
        let _ = writeln!(
            csv,
            "{v:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
            m.static_displacement_m.x,
            m.static_displacement_m.y,
            k.xx,
            k.xy,
            k.yy,
            lo.xx,
            hi.xx,
            lo.yy,
            hi.yy,
            f.x,
            fl.x,
            fh.x,
            f.y,
            fl.y,
            fh.y,
            m.shaft_frequency_hz,
            m.ball_pass_frequency_hz,
            m.elastoplastic_balls
        );
    }
    out.write("modes.csv", csv.as_bytes())?;
    let mut cx = format!("mode,line,{},frequency_hz\n", key);
    for p in predictions {
        let _ = writeln!(
            cx,
            "{},{},{:?},{:?}",
            p.mode, p.line, p.parameter, p.frequency_hz
        );
    }
    out.write("crossings.csv", cx.as_bytes())?;
    let data = figure_data(key, values, scan, predictions);
    let fig_dir = dir.join("figures");
    let speed = key == "speed.rpm";
    let name = if speed {
        "campbell"
    } else {
        "natural-frequencies"
    };
    let path = fig_dir.join(format!("{name}.png"));
    let mut fixed: Vec<(&str, String)> = Vec::new();
    if key != "rotor.mass" {
        fixed.push(("M", format!("{} kg", case.rotor.mass)));
    }
    if !speed {
        fixed.push(("N", format!("{} rpm", case.speed.rpm)));
    }
    fixed.push((
        "deflection",
        case.contact.deflection_sharing.label().to_string(),
    ));
    let fixed_ref: Vec<(&str, &str)> = fixed.iter().map(|(k, v)| (*k, v.as_str())).collect();
    let opts = FigureOptions {
        format: Format::Png,
        title: Some(plot::case_title(&case.name, &fixed_ref)),
        ..Default::default()
    };
    let drawn = if speed {
        plot::render_campbell(&data, &opts, &path)
    } else {
        plot::render_natural_frequencies(&data, &opts, &path)
    };
    drawn.map_err(CliError::Plot)?;
    out.commit()
}

fn fmt_param(v: f64) -> String {
    if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

fn figure_data(
    key: &str,
    values: &[f64],
    scan: &[Modes],
    predictions: &[Prediction],
) -> NaturalFrequencies {
    let parameter = match key {
        "speed.rpm" => SweepParameter::rotational_speed(),
        "rotor.mass" => SweepParameter::rotor_mass(),
        other => SweepParameter::new(other, unit_of(other)),
    };
    let mode = |axis: Axis| ModeLine {
        label: format!("f_{}", axis.name()),
        axis,
        points: values
            .iter()
            .zip(scan)
            .map(|(v, m)| {
                let (f, lo, hi) = match axis {
                    Axis::X => (
                        m.natural_frequencies_hz.x,
                        m.natural_frequencies_min_hz.x,
                        m.natural_frequencies_max_hz.x,
                    ),
                    Axis::Y => (
                        m.natural_frequencies_hz.y,
                        m.natural_frequencies_min_hz.y,
                        m.natural_frequencies_max_hz.y,
                    ),
                };
                ModePoint {
                    parameter: *v,
                    frequency_hz: f,
                    min_hz: lo,
                    max_hz: hi,
                }
            })
            .collect(),
    };
    NaturalFrequencies {
        parameter,
        modes: vec![mode(Axis::X), mode(Axis::Y)],
        excitations: modes::excitation_lines(key)
            .iter()
            .map(|line| Excitation {
                label: line.to_string(),
                points: values
                    .iter()
                    .zip(scan)
                    .map(|(v, m)| (*v, modes::line_frequency(m, line)))
                    .collect(),
            })
            .collect(),
        crossings: predictions
            .iter()
            .map(|p| Crossing {
                parameter: p.parameter,
                frequency_hz: p.frequency_hz,
                label: format!(
                    " {} × {}: {} {}",
                    p.mode,
                    p.line,
                    fmt_param(p.parameter),
                    unit_of(key)
                ),
            })
            .collect(),
    }
}

/// The mean, smallest and largest stiffness and natural frequencies of one point over its
/// cage positions: `((k, k_min, k_max), (f, f_min, f_max))`.
fn mean_and_range(m: &Modes) -> ((Stiffness, Stiffness, Stiffness), (Pair, Pair, Pair)) {
    (
        (
            m.stiffness_n_per_m,
            m.stiffness_min_n_per_m,
            m.stiffness_max_n_per_m,
        ),
        (
            m.natural_frequencies_hz,
            m.natural_frequencies_min_hz,
            m.natural_frequencies_max_hz,
        ),
    )
}

/// The terminal description of one point.
fn describe(case: &rotorbear::case::Case, m: &Modes) -> String {
    let mut s = String::new();
    let ((k, lo, hi), (f, fl, fh)) = mean_and_range(m);
    let _ = writeln!(
        s,
        "{} ({} deflection, {:?} law): M = {} kg, {} rpm; mean over {} cage positions across one ball spacing (range)",
        case.name,
        case.contact.deflection_sharing.label(),
        case.contact.law,
        case.rotor.mass,
        case.speed.rpm,
        m.positions.len()
    );
    let _ = writeln!(
        s,
        "  static displacement x {:.4} µm, y {:.4} µm",
        m.static_displacement_m.x * 1e6,
        m.static_displacement_m.y * 1e6
    );
    let _ = writeln!(
        s,
        "  stiffness k_xx {:.4e} N/m ({:.4e} … {:.4e}), k_yy {:.4e} N/m ({:.4e} … {:.4e}), k_xy {:.3e} N/m",
        k.xx, lo.xx, hi.xx, k.yy, lo.yy, hi.yy, k.xy
    );
    let _ = writeln!(
        s,
        "  natural frequencies f_x {:.2} Hz ({:.2} … {:.2}), f_y {:.2} Hz ({:.2} … {:.2})",
        f.x, fl.x, fh.x, f.y, fl.y, fh.y
    );
    let ratio = m.ball_pass_ratio;
    let _ = writeln!(
        s,
        "  1X {:.2} Hz, BPF {:.2} Hz; these modes meet 1X at x {:.0} rpm, y {:.0} rpm; BPF at x {:.0} rpm, y {:.0} rpm",
        m.shaft_frequency_hz,
        m.ball_pass_frequency_hz,
        60.0 * f.x,
        60.0 * f.y,
        60.0 * f.x / ratio,
        60.0 * f.y / ratio
    );
    if m.elastoplastic_balls > 0 {
        let _ = writeln!(
            s,
            "  {} ball(s) already elastoplastic under the static load",
            m.elastoplastic_balls
        );
    }
    s
}
