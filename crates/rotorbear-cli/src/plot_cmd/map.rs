//! The regime map's figure: a finished `rotorbear map` directory ([`rotorbear::sweep::map_run`])
//! drawn by `plot` and by `map` itself, and the resonance curves a 2-D sweep's regime figure
//! shares with it.

use super::PlotRequest;
use crate::CliError;
use rotorbear::sweep::map::{MapClass, MapSpec};
use rotorbear::sweep::map_curves::resonance_curves;
use rotorbear::sweep::map_run;
use rotorbear_plot::{
    self as plot, case_title, Axis, Figure, FigureOptions, Format, MotionClass, RegimeCell,
    RegimeMap, ResonanceCurve, SweepParameter,
};
use std::path::{Path, PathBuf};

fn motion_of(c: MapClass) -> MotionClass {
    match c {
        MapClass::Period1 => MotionClass::Period(1),
        MapClass::PeriodN => MotionClass::Period(2),
        MapClass::QuasiPeriodic => MotionClass::QuasiPeriodic,
        MapClass::Chaotic => MotionClass::Chaotic,
        MapClass::Equilibrium => MotionClass::Equilibrium,
        MapClass::Undetermined | MapClass::Error => MotionClass::Undetermined,
    }
}

/// Display name and unit of a mapped key.
pub(crate) fn parameter(key: &str) -> SweepParameter {
    match key {
        "rotor.mass" => SweepParameter::rotor_mass(),
        "speed.rpm" => SweepParameter::rotational_speed(),
        other => SweepParameter::new(other, ""),
    }
}

/// The resonance curves of a map as the plot crate draws them.
pub(crate) fn plot_curves(spec: &MapSpec) -> Result<Vec<ResonanceCurve>, CliError> {
    Ok(resonance_curves(spec)?
        .into_iter()
        .map(|r| ResonanceCurve {
            label: r.label,
            axis: if r.mode == 'x' { Axis::X } else { Axis::Y },
            dashed: r.line != "1X",
            points: r.points,
        })
        .collect())
}

/// The figure's input of the finished map directory `dir`.
pub(crate) fn regime_map_of(dir: &Path) -> Result<(RegimeMap, String), CliError> {
    let (m, f, _) = map_run::read_map(dir)?;
    let axes = &m.spec.sweep.grid.axes;
    let mut cells = Vec::with_capacity(f.verdicts.len());
    for i in 0..f.na {
        for j in 0..f.nb {
            let k = i * f.nb + j;
            cells.push(RegimeCell {
                a: axes[0].values[i],
                b: axes[1].values[j],
                class: motion_of(f.verdicts[k].class),
                elastoplastic: f.verdicts[k].elastoplastic,
                x_pp: f.x_pp[k],
            });
        }
    }
    let integrated = f.integrated.iter().filter(|x| **x).count();
    let note = if integrated == cells.len() {
        format!("{} × {} cells, all integrated", f.na, f.nb)
    } else {
        format!(
            "{} × {} cells, {:.1} % integrated (adaptive)",
            f.na,
            f.nb,
            100.0 * integrated as f64 / cells.len() as f64
        )
    };
    let case = &m.spec.sweep.case;
    let swept: Vec<&str> = axes.iter().map(|a| a.key.as_str()).collect();
    let mut fixed: Vec<(&str, String)> = Vec::new();
    if !swept.contains(&"rotor.mass") {
        fixed.push(("M", format!("{} kg", case.rotor.mass)));
    }
    if !swept.contains(&"speed.rpm") {
        fixed.push(("N", format!("{} rpm", case.speed.rpm)));
    }
    if case.rotor.damping != 0.0 {
        fixed.push(("c", format!("{} N·s/m", case.rotor.damping)));
    }
    let fixed_ref: Vec<(&str, &str)> = fixed.iter().map(|(a, b)| (*a, b.as_str())).collect();
    let title = case_title(&case.name, &fixed_ref);
    let r = RegimeMap {
        parameter_a: parameter(&axes[0].key),
        parameter_b: parameter(&axes[1].key),
        cells,
        curves: plot_curves(&m.spec)?,
        note: Some(note),
    };
    Ok((r, title))
}

/// Draws the regime map of the map directory `dir` into `dir/figures/` (PNG and SVG unless
/// `req` names formats); returns the files written.
pub fn draw_map(dir: &Path, req: &PlotRequest) -> Result<Vec<PathBuf>, CliError> {
    if let Some(f) = req.figures.iter().find(|f| **f != Figure::RegimeMap) {
        return Err(CliError::Usage(format!(
            "figure `{}`: a map directory ({}) draws only `regime-map`",
            f.name(),
            dir.display()
        )));
    }
    let (r, title) = regime_map_of(dir)?;
    let formats = if req.formats.is_empty() {
        vec![Format::Png, Format::Svg]
    } else {
        req.formats.clone()
    };
    let mut out = Vec::new();
    for format in formats {
        let path = dir
            .join("figures")
            .join(Figure::RegimeMap.file_name(format));
        let opts = FigureOptions {
            format,
            title: Some(title.clone()),
            ..req.options.clone()
        };
        plot::render_regime_map(&r, &opts, &path)?;
        out.push(path);
    }
    Ok(out)
}
