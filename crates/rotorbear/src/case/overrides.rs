//! `KEY=VALUE` overrides of a case (`--set rotor.mass=2`) and the list of its numeric keys.

use super::speed::OPTIONAL_SPEED_KEYS;
use super::Case;
use crate::{Error, Result};

/// The dotted keys (`rotor.mass`) of the leaves of a tree of tables that `keep` accepts,
/// depth first in each table's order. `entries` gives a node's (name, child) pairs, or `None`
/// for a leaf.
pub fn dotted_keys<'a, V>(
    root: &'a V,
    entries: &dyn Fn(&'a V) -> Option<Vec<(&'a String, &'a V)>>,
    keep: &dyn Fn(&V) -> bool,
) -> Vec<String> {
    fn walk<'a, V>(
        prefix: &str,
        v: &'a V,
        entries: &dyn Fn(&'a V) -> Option<Vec<(&'a String, &'a V)>>,
        keep: &dyn Fn(&V) -> bool,
        out: &mut Vec<String>,
    ) {
        match entries(v) {
            Some(children) => {
                for (k, v) in children {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&p, v, entries, keep, out);
                }
            }
            None if keep(v) => out.push(prefix.to_string()),
            None => {}
        }
    }
    let mut out = Vec::new();
    walk("", root, entries, keep, &mut out);
    out
}

/// The keys a case does not write while they hold their default (`contact.jump_width` = 0),
/// put back into the case's TOML `root` so that overrides and the key list find them.
pub(super) fn with_unwritten_defaults(root: &mut toml::Value) {
    if let Some(toml::Value::Table(contact)) = root.get_mut("contact") {
        contact
            .entry("jump_width")
            .or_insert(toml::Value::Float(0.0));
    }
}

impl Case {
    /// Every dotted key of the schema whose value is a number, e.g. `rotor.mass`.
    pub fn numeric_keys(&self) -> Vec<String> {
        let mut root = toml::Value::try_from(self).expect("serialisable");
        with_unwritten_defaults(&mut root);
        dotted_keys(&root, &|v| v.as_table().map(|t| t.iter().collect()), &|v| {
            v.is_float() || v.is_integer()
        })
    }

    /// Applies one `KEY=VALUE` override; VALUE is read as a TOML value (a number, `true`, a
    /// quoted or bare string, an array). The key must exist in the schema and the value's type
    /// must match. The result is not validated: call [`Case::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<()> {
        let mut root = toml::Value::try_from(&*self).expect("serialisable");
        with_unwritten_defaults(&mut root);
        let parsed = parse_override_value(value);
        if let Some((name, placeholder)) = key
            .strip_prefix("speed.")
            .and_then(|k| OPTIONAL_SPEED_KEYS.iter().find(|(n, _)| *n == k))
        {
            if let Some(toml::Value::Table(speed)) = root.get_mut("speed") {
                if !speed.contains_key(*name) {
                    let v = if placeholder.is_empty() {
                        toml::Value::Float(0.0)
                    } else {
                        toml::Value::String(placeholder.to_string())
                    };
                    speed.insert(name.to_string(), v);
                }
            }
        }
        {
            let parts: Vec<&str> = key.split('.').collect();
            let mut node = &mut root;
            for (i, part) in parts.iter().enumerate() {
                let table = match node {
                    toml::Value::Table(t) => t,
                    _ => {
                        return Err(Error::UnknownKey {
                            key: key.to_string(),
                            hint: format!(": `{}` is not a table", parts[..i].join(".")),
                        })
                    }
                };
                if !table.contains_key(*part) {
                    let known: Vec<&str> = table.keys().map(|k| k.as_str()).collect();
                    let level = if i == 0 {
                        "top level".to_string()
                    } else {
                        format!("`{}`", parts[..i].join("."))
                    };
                    return Err(Error::UnknownKey {
                        key: key.to_string(),
                        hint: format!(" (keys at {level}: {})", known.join(", ")),
                    });
                }
                node = table.get_mut(*part).expect("checked");
            }
            let new = coerce(node, parsed)
                .map_err(|expected| Error::invalid(key, value, format!("expected {expected}")))?;
            *node = new;
        }
        *self = root
            .try_into()
            .map_err(|e: toml::de::Error| Error::CaseFormat {
                source_name: format!("--set {key}={value}"),
                message: e.to_string().trim_end().to_string(),
            })?;
        self.resolve_speed(key == "speed.rpm_end" || key == "speed.profile");
        Ok(())
    }
}

fn parse_override_value(value: &str) -> toml::Value {
    let wrapped = format!("v = {value}");
    match toml::from_str::<toml::Table>(&wrapped) {
        Ok(mut t) => t.remove("v").expect("parsed"),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// Converts `new` to the type of `old` where that is lossless (integer → float), or names the
/// type that was expected.
fn coerce(old: &toml::Value, new: toml::Value) -> std::result::Result<toml::Value, &'static str> {
    use toml::Value as V;
    match (old, new) {
        (V::Float(_), V::Integer(i)) => Ok(V::Float(i as f64)),
        (V::Float(_), v @ V::Float(_)) => Ok(v),
        (V::Integer(_), v @ V::Integer(_)) => Ok(v),
        (V::Integer(_), V::Float(f)) if f.fract() == 0.0 && f.abs() < 9e15 => {
            Ok(V::Integer(f as i64))
        }
        (V::String(_), v @ V::String(_)) => Ok(v),
        (V::Boolean(_), v @ V::Boolean(_)) => Ok(v),
        (V::Array(_), v @ V::Array(_)) => Ok(v),
        (V::Float(_), _) => Err("a number"),
        (V::Integer(_), _) => Err("an integer"),
        (V::String(_), _) => Err("a string"),
        (V::Boolean(_), _) => Err("true or false"),
        (V::Array(_), _) => Err("an array"),
        (V::Table(_), _) => Err("a table (set its keys one by one)"),
        (V::Datetime(_), _) => Err("a date-time"),
    }
}
