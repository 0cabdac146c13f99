//! `rotorbear contact`: the loading–unloading curve of contact laws, as CSV and a figure.

use crate::args::{resolve_case, ContactArgs};
use crate::output::OutputDir;
use crate::CliError;
use rotorbear::case::{Case, ContactLawKind};
use rotorbear::contact::{
    load_unload_cycle, BallContact, ContactFault, ContactLaw, CyclePoint, Law,
};
use rotorbear::model::RotorBearing;
use rotorbear_plot::{self as plot, ContactCurve, FigureOptions, Format};
use std::fmt::Write as _;
use std::str::FromStr;

fn usage(s: String) -> CliError {
    CliError::Usage(s)
}

/// The contact law of the race `race` for `case` with `contact.law = kind`.
fn race_law(case: &Case, kind: ContactLawKind, race: &str) -> Result<Law, CliError> {
    let mut c = case.clone();
    c.contact.law = kind;
    c.contact.unloading = false;
    // contact.jump_width blends the komvopoulos-ye jumps; the other laws compared with it
    // have none to blend
    if kind != ContactLawKind::KomvopoulosYe {
        c.contact.jump_width = 0.0;
    }
    let model = RotorBearing::from_case(&c)?;
    Ok(match (model.contact, race) {
        (BallContact::Symmetric(l), _) | (BallContact::Whole(l), _) => l,
        (BallContact::Series { inner, .. }, "inner") => inner,
        (BallContact::Series { outer, .. }, _) => outer,
    })
}

fn parse_laws(items: &[String]) -> Result<Vec<ContactLawKind>, CliError> {
    let known = || {
        ContactLawKind::ALL
            .iter()
            .map(|(_, s)| *s)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut laws = Vec::new();
    for name in items.iter().flat_map(|s| s.split(',')).map(str::trim) {
        let kind = ContactLawKind::ALL
            .iter()
            .find(|(_, s)| *s == name)
            .map(|(k, _)| *k)
            .ok_or_else(|| usage(format!("--law {name}: unknown law (known: {})", known())))?;
        if !laws.contains(&kind) {
            laws.push(kind);
        }
    }
    if laws.is_empty() {
        return Err(usage(format!("--law: name at least one law ({})", known())));
    }
    Ok(laws)
}

pub fn contact(a: ContactArgs) -> Result<(), CliError> {
    let mut case_args = a.case.clone();
    if let Some(g) = &a.geometry {
        case_args.set.push(format!("contact.geometry={g}"));
    }
    let case = resolve_case(&case_args)?;
    let laws = parse_laws(&a.law)?;
    if a.race != "inner" && a.race != "outer" {
        return Err(usage(format!("--race {}: must be inner or outer", a.race)));
    }
    let d_max = a.max_interference;
    if !(d_max.is_finite() && d_max > 0.0) {
        return Err(usage(format!(
            "--max-interference {d_max}: must be a positive interference in m"
        )));
    }
    if a.points < 2 {
        return Err(usage(format!("--points {}: must be at least 2", a.points)));
    }
    let format = Format::from_str(&a.format).map_err(CliError::Plot)?;
    let mut csv = String::from("law,branch,interference_m,force_n,regime,residual_m\n");
    let mut curves = Vec::new();
    for kind in laws {
        let law = race_law(&case, kind, &a.race)?;
        let (points, u) = load_unload_cycle(&law, d_max, a.points).map_err(|f| match f {
            ContactFault::InterferenceTooLarge { limit, .. } => usage(format!(
                "--max-interference {d_max}: exceeds the largest interference of the {} law, {limit} m (the ball radius)",
                kind.key()
            )),
            ContactFault::NonFinite => usage(format!("--max-interference {d_max}: not finite")),
            ContactFault::UnresolvedBlend { .. } => {
                unreachable!("a load-unload cycle evaluates the law; it takes no time steps")
            }
        })?;
        for p in &points {
            let _ = writeln!(
                csv,
                "{},{},{:e},{:e},{},{:e}",
                kind.key(),
                if p.unloading { "unloading" } else { "loading" },
                p.interference,
                p.force,
                p.regime.label(),
                p.residual
            );
        }
        let energy = u.hysteresis_energy(&law, 2000).map_err(|_| {
            usage(format!(
                "--max-interference {d_max}: outside the law's range"
            ))
        })?;
        if !a.quiet {
            println!(
                "{:<15} F(δ_max) = {:.6e} N, regime {}, residual δ_res = {:.6e} m ({:.2} % of δ_max), unloading exponent {:.4}, dissipated {:.6e} J",
                kind.key(),
                u.max_force,
                law.evaluate(d_max).map(|e| e.regime.label()).unwrap_or("-"),
                u.residual,
                100.0 * u.residual / d_max,
                if u.elastic { 1.5 } else { u.exponent },
                energy
            );
        }
        let (load, unload): (Vec<&CyclePoint>, Vec<&CyclePoint>) =
            points.iter().partition(|p| !p.unloading);
        curves.push(ContactCurve {
            label: kind.display_name().to_string(),
            loading: load.iter().map(|p| (p.interference, p.force)).collect(),
            unloading: unload.iter().map(|p| (p.interference, p.force)).collect(),
        });
    }
    let Some(dir) = &a.out else {
        print!("{csv}");
        return Ok(());
    };
    let mut out = OutputDir::create(dir)?;
    out.write("contact.csv", csv.as_bytes())?;
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| CliError::io(&figures, e))?;
    let opts = FigureOptions {
        format,
        title: Some(plot::case_title(
            &case.name,
            &[
                (
                    "R",
                    &format!("{:.4} mm", 0.5e3 * case.bearing.ball_diameter),
                ),
                ("S_y", &format!("{} MPa", case.contact.yield_stress / 1e6)),
                ("race", &a.race),
            ],
        )),
        ..Default::default()
    };
    let fig = figures.join(plot::Figure::Contact.file_name(format));
    plot::render_contact_curves(&curves, &opts, &fig).map_err(CliError::Plot)?;
    out.commit()?;
    if !a.quiet {
        println!("wrote {}/contact.csv and {}", dir.display(), fig.display());
    }
    Ok(())
}
