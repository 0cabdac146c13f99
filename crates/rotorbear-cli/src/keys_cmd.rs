//! `rotorbear keys`: every case key with the case's value, its unit, meaning and rule, from the
//! library's table of keys (`rotorbear::case::keys::KEYS`, the README's table of case keys).

use crate::args::{resolve_case, KeysArgs};
use crate::CliError;
use rotorbear::case::keys::{markdown_table, value_text, KEYS};
use rotorbear::case::Case;

pub fn keys(a: KeysArgs) -> Result<(), CliError> {
    let case = resolve_case(&a.case)?;
    if a.markdown {
        print!("{}", markdown_table(&case));
    } else {
        print!("{}", text(&case));
    }
    Ok(())
}

/// The listing: one entry of three lines per key.
fn text(case: &Case) -> String {
    let mut out = format!(
        "{}: {} keys (SI units, speed in rpm; set one with --set KEY=VALUE)\n",
        case.name,
        KEYS.len()
    );
    for d in KEYS {
        let value = value_text(case, d.key).unwrap_or_else(|| "(not set)".into());
        let unit = match d.unit {
            "—" => String::new(),
            "1" => " (dimensionless)".into(),
            u => format!(" ({u})"),
        };
        out.push_str(&format!(
            "{} = {value}{unit}\n    {}\n    rule: {}\n",
            d.key, d.meaning, d.rule
        ));
    }
    out
}
