//! `rotorbear calibrate`.

use crate::args::{resolve_case, CalibrateArgs};
use crate::CliError;
use rotorbear::calibrate::{calibrate_onset, OnsetCalibration};

fn pair(flag: &str, s: &str) -> Result<(f64, f64), CliError> {
    let bad = || CliError::Usage(format!("{flag} {s}: expected LOW:HIGH"));
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    Ok((
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ))
}

pub fn calibrate(a: CalibrateArgs) -> Result<(), CliError> {
    let mut case = resolve_case(&a.case)?;
    for kv in &a.at {
        let (k, v) = kv.split_once('=').ok_or_else(|| {
            CliError::Usage(format!(
                "--at {kv}: expected KEY=VALUE, e.g. --at speed.rpm=2500"
            ))
        })?;
        case.set(k.trim(), v.trim())?;
    }
    case.validate()?;
    let (kind, value) = a
        .target
        .split_once('=')
        .ok_or_else(|| CliError::Usage(format!("--target {}: expected onset-mass=KG", a.target)))?;
    if kind != "onset-mass" {
        return Err(CliError::Usage(format!(
            "--target {kind}: the only target is onset-mass=KG"
        )));
    }
    let target_mass: f64 = value
        .parse()
        .map_err(|_| CliError::Usage(format!("--target onset-mass={value}: not a number of kg")))?;
    let spec = OnsetCalibration {
        parameter: a.param.clone(),
        bracket: pair("--bracket", &a.bracket)?,
        target_mass,
        mass_range: pair("--mass-range", &a.mass_range)?,
        mass_resolution: a.mass_resolution,
        parameter_resolution: a.resolution,
    };
    let r = calibrate_onset(&case, &spec)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).expect("serialisable")
        );
        return Ok(());
    }
    for t in &r.trials {
        match t.onset_mass {
            Some(m) => println!(
                "  {} = {:.6e}: elastoplastic onset at {m:.3} kg",
                a.param, t.value
            ),
            None => println!(
                "  {} = {:.6e}: no elastoplastic contact up to {} kg",
                a.param, t.value, spec.mass_range.1
            ),
        }
    }
    println!(
        "{} = {:.6e} (onset mass {:.3} kg; target {} kg; bracket searched [{:.6e}, {:.6e}]; {} simulations)",
        a.param, r.value, r.onset_mass, target_mass, r.bracket.0, r.bracket.1, r.simulations
    );
    Ok(())
}
