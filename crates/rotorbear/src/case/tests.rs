use super::*;

#[test]
fn the_builtin_case_holds_table_1_and_validates() {
    let c = Case::builtin("paper-6804").unwrap();
    c.validate().unwrap();
    assert_eq!(c.bearing.ball_count, 11);
    assert_eq!(c.bearing.ball_diameter, 3.465e-3);
    assert_eq!(c.materials.race.youngs_modulus, 2.5e9);
    assert_eq!(c.solver.dt, 1.0 / 30000.0);
    assert_eq!(c.simulation.initial_state, [1e-9, 0.0, 0.0, 0.0]);
    assert_eq!(c.rotor.damping, 0.0);
    assert_eq!(c.bearing.clearance, 0.0);
}

#[test]
fn overrides_change_values_and_reject_unknown_keys_and_wrong_types() {
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("rotor.mass", "2").unwrap();
    assert_eq!(c.rotor.mass, 2.0);
    c.set("contact.law", "hertz").unwrap();
    assert_eq!(c.contact.law, ContactLawKind::Hertz);
    c.set("solver.method", "\"dopri5\"").unwrap();
    assert_eq!(c.solver.method, SolverMethod::Dopri5);
    let e = c.set("rotor.masss", "2").unwrap_err().to_string();
    assert!(e.contains("rotor.masss") && e.contains("mass"), "{e}");
    let e = c.set("rotor.mass", "heavy").unwrap_err().to_string();
    assert!(e.contains("rotor.mass") && e.contains("number"), "{e}");
    let e = c.set("contact.law", "plastic").unwrap_err().to_string();
    assert!(e.contains("plastic"), "{e}");
}

#[test]
fn a_case_round_trips_through_toml() {
    let c = Case::builtin("paper-6804").unwrap();
    let back = Case::from_toml(&c.to_toml(), "round trip").unwrap();
    assert_eq!(c, back);
}

#[test]
fn unknown_fields_in_a_file_are_rejected() {
    let text = Case::builtin("paper-6804")
        .unwrap()
        .to_toml()
        .replace("[rotor]", "[rotor]\ncolour = 3");
    let e = Case::from_toml(&text, "f.toml").unwrap_err().to_string();
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn race_memory_rejects_what_it_does_not_model() {
    for (key, value, field) in [
        ("contact.geometry", "groove", "contact.geometry"),
        (
            "contact.deflection_sharing",
            "whole",
            "contact.deflection_sharing",
        ),
        ("contact.unloading", "true", "contact.unloading"),
        ("contact.race_cells", "10", "contact.race_cells"),
    ] {
        let mut c = Case::builtin("paper-6804").unwrap();
        c.set("contact.race_memory", "true").unwrap();
        c.set(key, value).unwrap();
        let e = c.validate().unwrap_err();
        assert!(
            matches!(&e, Error::InvalidCase { field: f, value: v, .. } if f == field && v == value),
            "{key} = {value}: {e}"
        );
    }
    let mut c = Case::builtin("paper-6804").unwrap();
    c.set("contact.race_memory", "true").unwrap();
    c.validate().unwrap();
    assert_eq!(c.contact.race_cells, 3600);
}

#[test]
fn validation_names_field_value_and_rule() {
    let base = Case::builtin("paper-6804").unwrap();
    let check = |key: &str, value: &str, field: &str| {
        let mut c = base.clone();
        c.set(key, value).unwrap();
        let e = c.validate().unwrap_err();
        match &e {
            Error::InvalidCase { field: f, .. } => assert_eq!(f, field, "{e}"),
            other => panic!("{other}"),
        }
    };
    check("rotor.mass", "0", "rotor.mass");
    {
        let mut c = base.clone();
        c.set("contact.geometry", "groove").unwrap();
        c.set("contact.deflection_sharing", "whole").unwrap();
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("contact.deflection_sharing") && e.contains("groove"),
            "{e}"
        );
        c.set("contact.geometry", "sphere-on-flat").unwrap();
        c.validate().unwrap();
    }
    for (key, value, field) in [
        ("rotor.mass", "-1", "rotor.mass"),
        ("rotor.mass", "nan", "rotor.mass"),
        ("bearing.ball_count", "2", "bearing.ball_count"),
        ("bearing.ball_count", "40", "bearing.ball_count"),
        ("bearing.ball_diameter", "7e-3", "bearing.bore_diameter"),
        ("speed.rpm", "inf", "speed.rpm"),
        (
            "analysis.steady_fraction",
            "1.5",
            "analysis.steady_fraction",
        ),
        ("solver.dt", "5", "solver.dt"),
        ("analysis.max_period", "0", "analysis.max_period"),
        (
            "analysis.period_tolerance",
            "2",
            "analysis.period_tolerance",
        ),
        (
            "analysis.lyapunov_interval",
            "1e-6",
            "analysis.lyapunov_interval",
        ),
        (
            "analysis.steady_revolutions",
            "1e5",
            "analysis.steady_revolutions",
        ),
    ] {
        check(key, value, field);
    }
}

#[test]
fn jump_width_is_refused_where_it_breaks_a_rule_and_the_default_is_not_written() {
    let refused = |sets: &[(&str, &str)]| {
        let mut c = Case::builtin("paper-6804").unwrap();
        for (k, v) in sets {
            c.set(k, v).unwrap();
        }
        match c.validate() {
            Err(Error::InvalidCase { field, value, rule }) => (field, value, rule),
            other => panic!("{sets:?}: {other:?}"),
        }
    };
    for (w, needle) in [("-0.01", "≥ 0"), ("nan", "finite"), ("2.79", "2.7810")] {
        let (field, value, rule) = refused(&[("contact.jump_width", w)]);
        assert_eq!(field, "contact.jump_width");
        assert!(
            value.to_lowercase() == w || value.parse::<f64>().unwrap() == w.parse::<f64>().unwrap()
        );
        assert!(rule.contains(needle), "{w}: {rule}");
    }
    for law in ["hertz", "kogut-etsion", "jackson-green", "thornton"] {
        let (field, value, rule) = refused(&[("contact.law", law), ("contact.jump_width", "0.01")]);
        assert_eq!(
            (field.as_str(), value.as_str()),
            ("contact.jump_width", "0.01")
        );
        assert!(
            rule.contains("komvopoulos-ye") && rule.contains(law),
            "{rule}"
        );
    }
    let mut c = Case::builtin("paper-6804").unwrap();
    assert!(
        !c.to_toml().contains("jump_width"),
        "the default 0 is not written"
    );
    c.set("contact.jump_width", "2.78").unwrap();
    c.validate().unwrap();
    c.set("contact.jump_width", "0.005").unwrap();
    c.validate().unwrap();
    let back = Case::from_toml(&c.to_toml(), "round trip").unwrap();
    assert_eq!(back.contact.jump_width, 0.005);
}
